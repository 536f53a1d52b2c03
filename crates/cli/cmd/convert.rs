//! `c3dcut convert`: another processor encoding or storage.

use std::io::Write;

use crate::cli::{ConvertArgs, ProcessorArg, StorageArg};
use crate::output::{diag, CliError};
use c3d::{Processor, Storage};

pub fn run(args: &ConvertArgs, out: &mut dyn Write, err: &mut dyn Write) -> Result<u8, CliError> {
    let data = c3d::FileData::open(&args.file)?;
    let file = data.parse()?;
    super::print_warnings(err, &args.file, &file);
    let ctx = |e: c3d::WriteError| CliError::msg(format!("{}: {e}", args.file.display()));
    let bytes = if args.processor.is_none() && args.storage.is_none() {
        // Nothing asked: the file as it is, through the byte-preserving path.
        c3d::Editor::new(&file).to_vec().map_err(ctx)?
    } else {
        let processor = match args.processor {
            Some(ProcessorArg::Intel) => Processor::Intel,
            Some(ProcessorArg::Dec) => Processor::Dec,
            Some(ProcessorArg::Mips) => Processor::Mips,
            None => file.processor(),
        };
        let storage = match args.storage {
            Some(StorageArg::Int16) => Storage::Int16,
            Some(StorageArg::Float32) => Storage::Float32,
            None => file.storage(),
        };
        let model = c3d::C3d::from_file(&file);
        c3d::write::to_vec(&model, &c3d::WriteOptions::new(processor, storage)).map_err(ctx)?
    };
    super::write_output(&args.out, &args.file, out, |w| Ok(w.write_all(&bytes)?))?;
    if args.out.output.as_os_str() != "-" {
        let check = c3d::C3dFile::parse(&bytes).map_err(|e| {
            CliError::msg(format!("internal error: the output does not parse: {e}"))
        })?;
        diag(
            err,
            format_args!(
                "{}: {} {}, {}",
                args.out.output.display(),
                check.processor(),
                check.storage(),
                crate::numbers::count(check.frame_count(), "frame", "frames")
            ),
        );
    }
    Ok(0)
}
