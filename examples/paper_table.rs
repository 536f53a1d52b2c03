//! The paper's table for the bundled sample, through the two crates: the README's crate
//! example (a test keeps the two the same). `cargo run --example paper_table`.

use c3d::{C3dFile, FileData};
use motion_phases::{detect, signal, Config};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let data = FileData::open("samples/rowing.c3d")?;
    let file: C3dFile<'_> = data.parse()?;
    // The f32 trajectories as the file holds them (None where a marker is invalid).
    let track = |label: &str| file.trajectory(file.point_index(label).expect("marker exists"));
    let d = signal::distance(&track("LFIN"), &track("ERGO"))?;
    let seg = detect(&d, file.point_info().rate, &Config::paper())?;
    let first = file.first_frame();
    for p in &seg.phases {
        println!(
            "{:>3} {:>4} frames  {:.2} {:.2} {:.2}  {}..{}",
            p.phase,
            p.frames,
            p.max,
            p.min,
            p.mean,
            first + p.start as i64,
            first + p.end as i64
        );
    }
    Ok(())
}
