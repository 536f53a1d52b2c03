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
    // `-g POINT:LABELS` means the parameter.
    let param = args
        .param
        .as_deref()
        .or_else(|| args.group.as_deref().filter(|g| g.contains(':')));
    if let Some(wanted) = param {
        return one_parameter(&file, wanted, args, out);
    }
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
            param_line(out, &group.name, parameter, Some(100))?;
        }
    }
    Ok(0)
}

/// One parameter's line: `  GROUP:NAME type[dims] locked = values`, the values cut to
/// `limit` bytes (with `…`) when a limit is given.
fn param_line(
    out: &mut dyn Write,
    group: &str,
    parameter: &ParamOut,
    limit: Option<usize>,
) -> Result<(), CliError> {
    let dims = parameter
        .dims
        .iter()
        .map(|d| d.to_string())
        .collect::<Vec<_>>()
        .join("×");
    let mut values = parameter.values.to_string();
    if let Some(limit) = limit.filter(|&l| values.len() > l) {
        let cut = (0..=limit)
            .rev()
            .find(|&i| values.is_char_boundary(i))
            .unwrap_or(0);
        values.truncate(cut);
        values.push('…');
    }
    writeln!(
        out,
        "  {}:{} {}[{}]{} = {}",
        group,
        parameter.name,
        parameter.data_type,
        dims,
        if parameter.locked { " locked" } else { "" },
        values
    )?;
    Ok(())
}

/// `--param GROUP:NAME`: every parameter of that name (a file may hold duplicates), in
/// full: the text line uncut, then the description; JSON, the parameter objects of
/// `--json` with the group's name.
fn one_parameter(
    file: &c3d::C3dFile<'_>,
    wanted: &str,
    args: &ParamsArgs,
    out: &mut dyn Write,
) -> Result<u8, CliError> {
    let path = args.file.display();
    let Some((group, name)) = wanted.split_once(':') else {
        return Err(CliError::msg(format!(
            "{path}: --param takes GROUP:NAME, e.g. POINT:LABELS (got {wanted:?})"
        )));
    };
    let parameters = file.parameters();
    let Some(g) = parameters
        .groups()
        .find(|g| g.name_lossy().eq_ignore_ascii_case(group.trim()))
    else {
        return Err(CliError::msg(format!(
            "{path}: no group {group:?} (groups: {})",
            parameters
                .groups()
                .map(|g| g.name_lossy())
                .collect::<Vec<_>>()
                .join(", ")
        )));
    };
    let group_name = g.name_lossy();
    let found: Vec<ParamOut> = parameters
        .parameters_of(g.id)
        .filter(|p| p.name_lossy().eq_ignore_ascii_case(name.trim()))
        .map(param_out)
        .collect();
    if found.is_empty() {
        return Err(CliError::msg(format!(
            "{path}: no parameter {name:?} in group {group_name} (its parameters: {})",
            parameters
                .parameters_of(g.id)
                .map(|p| p.name_lossy())
                .collect::<Vec<_>>()
                .join(", ")
        )));
    }
    if args.json {
        #[derive(Serialize)]
        struct One<'p> {
            group: &'p str,
            #[serde(flatten)]
            parameter: &'p ParamOut,
        }
        let doc: Vec<One<'_>> = found
            .iter()
            .map(|parameter| One {
                group: &group_name,
                parameter,
            })
            .collect();
        serde_json::to_writer_pretty(&mut *out, &doc)?;
        writeln!(out)?;
        return Ok(0);
    }
    for parameter in &found {
        param_line(out, &group_name, parameter, None)?;
        if !parameter.description.is_empty() {
            writeln!(out, "    {}", parameter.description)?;
        }
    }
    Ok(0)
}
