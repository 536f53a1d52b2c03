//! Vectored output: the head, the borrowed frames and the tail in as few system calls as the
//! kernel allows.

use std::io::Write;

/// Writes every byte of `parts`, in order, with as few system calls as the kernel allows
/// (`Write::write_all_vectored` is not stable yet).
pub(super) fn write_all_vectored(
    out: &mut std::fs::File,
    mut parts: &mut [std::io::IoSlice<'_>],
) -> std::io::Result<()> {
    std::io::IoSlice::advance_slices(&mut parts, 0);
    while !parts.is_empty() {
        match out.write_vectored(parts) {
            Ok(0) => return Err(std::io::ErrorKind::WriteZero.into()),
            Ok(n) => std::io::IoSlice::advance_slices(&mut parts, n),
            Err(e) if e.kind() == std::io::ErrorKind::Interrupted => {}
            Err(e) => return Err(e),
        }
    }
    Ok(())
}
