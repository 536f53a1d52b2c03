//! `c3dcut crop`: keep a frame range, byte for byte.

use std::io::Write;

use crate::cli::CropArgs;
use crate::output::{diag, CliError};

pub fn run(args: &CropArgs, out: &mut dyn Write, err: &mut dyn Write) -> Result<u8, CliError> {
    let data = c3d::FileData::open(&args.file)?;
    let file = data.parse()?;
    super::print_warnings(err, &args.file, &file);
    let first = args.frames.first.unwrap_or(file.first_frame());
    let last = args.frames.last.unwrap_or(file.last_frame());
    let mut editor = c3d::Editor::new(&file);
    editor
        .frames(first, last)
        .map_err(|e| CliError::msg(format!("{}: {e}", args.file.display())))?;
    let bytes = editor
        .to_vec()
        .map_err(|e| CliError::msg(format!("{}: {e}", args.file.display())))?;
    super::write_output(&args.out, &args.file, out, |w| Ok(w.write_all(&bytes)?))?;
    if args.out.output.as_os_str() != "-" {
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
