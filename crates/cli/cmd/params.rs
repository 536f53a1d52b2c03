//! `c3dcut params`: the parameter section as the file holds it.

use std::io::Write;

use serde::Serialize;

use crate::cli::ParamsArgs;
use crate::output::CliError;
use c3d::{DataType, Parameter, Parameters};

#[derive(Debug, Serialize)]
struct GroupOut {
    name: String,
    id: u8,
    locked: bool,
    description: String,
    offset: usize,
    parameters: Vec<ParamOut>,
}

#[derive(Debug, Serialize)]
struct ParamOut {
    name: String,
    #[serde(rename = "type")]
    data_type: &'static str,
    dims: Vec<usize>,
    locked: bool,
    description: String,
    offset: usize,
    values: serde_json::Value,
}

fn values(p: &Parameter<'_>) -> serde_json::Value {
    use serde_json::Value;
    match p.data_type {
        DataType::Char => match p.strings() {
            Some(v) if p.dims.len() >= 2 => Value::from(v),
            _ => Value::from(p.string().unwrap_or_default()),
        },
        DataType::Float => Value::from(
            p.f32s()
                .unwrap_or_default()
                .into_iter()
                .map(|v| {
                    serde_json::Number::from_f64(f64::from(v)).map_or(Value::Null, Value::Number)
                })
                .collect::<Vec<_>>(),
        ),
        DataType::Int16 => Value::from(p.i16s().unwrap_or_default()),
        DataType::Byte => Value::from(p.data.to_vec()),
    }
}

fn param_out(p: &Parameter<'_>) -> ParamOut {
    ParamOut {
        name: p.name_lossy(),
        data_type: p.data_type.name(),
        dims: p.dimensions(),
        locked: p.locked,
        description: p.description_lossy(),
        offset: p.span.start,
        values: values(p),
    }
}

fn groups_out(parameters: &Parameters<'_>, only: Option<&str>) -> Vec<GroupOut> {
    parameters
        .groups()
        .filter(|g| only.is_none_or(|name| g.name_lossy().eq_ignore_ascii_case(name)))
        .map(|g| GroupOut {
            name: g.name_lossy(),
            id: g.id,
            locked: g.locked,
            description: g.description_lossy(),
            offset: g.span.start,
            parameters: parameters.parameters_of(g.id).map(param_out).collect(),
        })
        .collect()
}

pub fn run(args: &ParamsArgs, out: &mut dyn Write, err: &mut dyn Write) -> Result<u8, CliError> {
    let data = c3d::FileData::open(&args.file)?;
    let file = data.parse()?;
    super::print_warnings(err, &args.file, &file);
    let parameters = file.parameters();
    let groups = groups_out(parameters, args.group.as_deref());
    if let Some(wanted) = &args.group {
        if groups.is_empty() {
            return Err(CliError::msg(format!(
                "{}: no group {wanted:?} (groups: {})",
                args.file.display(),
                parameters
                    .groups()
                    .map(|g| g.name_lossy())
                    .collect::<Vec<_>>()
                    .join(", ")
            )));
        }
    }
    if args.json {
        #[derive(Serialize)]
        struct Doc {
            file: String,
            processor: &'static str,
            block_count: u8,
            groups: Vec<GroupOut>,
        }
        let doc = Doc {
            file: args.file.display().to_string(),
            processor: file.processor().name(),
            block_count: parameters.block_count(),
            groups,
        };
        serde_json::to_writer_pretty(&mut *out, &doc)?;
        writeln!(out)?;
        return Ok(0);
    }
    for group in &groups {
        writeln!(
            out,
            "{}{}  {}",
            group.name,
            if group.locked { " (locked)" } else { "" },
            group.description
        )?;
        for parameter in &group.parameters {
            let dims = parameter
                .dims
                .iter()
                .map(|d| d.to_string())
                .collect::<Vec<_>>()
                .join("×");
            let mut values = parameter.values.to_string();
            if values.len() > 100 {
                let cut = (0..=100)
                    .rev()
                    .find(|&i| values.is_char_boundary(i))
                    .unwrap_or(0);
                values.truncate(cut);
                values.push('…');
            }
            writeln!(
                out,
                "  {}:{} {}[{}]{} = {}",
                group.name,
                parameter.name,
                parameter.data_type,
                dims,
                if parameter.locked { " locked" } else { "" },
                values
            )?;
        }
    }
    Ok(0)
}
