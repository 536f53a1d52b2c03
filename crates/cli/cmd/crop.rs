//! `c3dcut crop`: keep a frame range, byte for byte.

use std::io::Write;

use crate::cli::CropArgs;
use crate::output::{diag, save_c3d, CliError};

pub fn run(args: &CropArgs, out: &mut dyn Write, err: &mut dyn Write) -> Result<u8, CliError> {
    let data = c3d::FileData::open(&args.file)?;
    let file = data.parse()?;
    super::print_warnings(err, &args.file, &file);
    let first = args.frames.first.map_or(file.first_frame(), i64::from);
    let last = args.frames.last.map_or(file.last_frame(), i64::from);
    let mut editor = c3d::Editor::new(&file);
    editor
        .crop(first..=last)
        .map_err(|e| CliError::msg(format!("{}: {e}", args.file.display())))?;
    let target = &args.out.output;
    if target.as_os_str() == "-" {
        let bytes = editor
            .to_vec()
            .map_err(|e| CliError::msg(format!("{}: {e}", args.file.display())))?;
        out.write_all(&bytes)?;
        out.flush()?;
    } else {
        // The library's save: a temporary file beside the target, renamed into place.
        let (force, inputs) = (args.out.force, [args.file.as_path()]);
        save_c3d(&editor, target, force, &inputs, true, &args.file.display())?;
        diag(
            err,
            format_args!(
                "{}: frames {first}..{last} ({})",
                args.out.output.display(),
                crate::numbers::count((last - first + 1) as usize, "frame", "frames")
            ),
        );
    }
    Ok(0)
}
