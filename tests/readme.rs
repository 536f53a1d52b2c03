//! The README stays true: its crate example is `examples/paper_table.rs`, and its commands
//! name things that exist.

const README: &str = include_str!("../README.md");
const EXAMPLE: &str = include_str!("../examples/paper_table.rs");

#[test]
fn readme_crate_example_is_the_compiled_example() {
    let start = EXAMPLE
        .find("    let data = FileData::open")
        .expect("example body");
    let end = EXAMPLE.find("    Ok(())").expect("example end");
    for line in EXAMPLE[start..end].lines() {
        let line = line.strip_prefix("    ").unwrap_or(line);
        assert!(
            README.contains(line),
            "README lacks the example line {line:?}"
        );
    }
}

/// The root README shows the `c3d-cut` README's example (a doc-test there), run from the
/// checkout's root rather than from `crates/cut`.
#[test]
fn readme_shows_the_cut_crate_example() {
    let crate_readme = include_str!("../crates/cut/README.md");
    let start = crate_readme.find("```rust\n").expect("a rust block") + "```rust\n".len();
    let end = start + crate_readme[start..].find("```").expect("its end");
    let shown = crate_readme[start..end]
        .lines()
        .filter(|l| !l.starts_with('#') && !l.starts_with("assert"));
    let mut lines = 0;
    for line in shown {
        let line = line.replace("../../samples/", "samples/");
        assert!(README.contains(&line), "README lacks the line {line:?}");
        lines += 1;
    }
    assert!((10..=15).contains(&lines), "{lines} lines");
}

/// The `c3d-cut` README's example stays short: the cut of a signal, its phase files and the
/// cut at the sample's Catch events (context General) in at most 12 lines, blank lines and
/// `#`-hidden ones not counted.
#[test]
fn the_cut_crate_example_is_short_and_cuts_at_events_too() {
    let crate_readme = include_str!("../crates/cut/README.md");
    let start = crate_readme.find("```rust\n").expect("a rust block") + "```rust\n".len();
    let end = start + crate_readme[start..].find("```").expect("its end");
    let block = &crate_readme[start..end];
    let counted = block
        .lines()
        .filter(|l| !l.trim().is_empty() && !l.starts_with('#'))
        .count();
    assert!(counted <= 12, "{counted} lines");
    for wanted in [
        "CutOptions::between(\"LFIN\", \"ERGO\")",
        "CutOptions::at_events(\"Catch\").context(\"General\")",
        "write_phases(",
    ] {
        assert!(block.contains(wanted), "the example lacks {wanted}");
    }
}

#[test]
fn readme_commands_are_the_ci_commands() {
    let ci = include_str!("../.ci/run");
    for cmd in [
        "cargo run --release -- cut samples/rowing.c3d --marker LFIN --reference ERGO -o target/rowing_phases --force",
        "cargo test --workspace",
    ] {
        assert!(README.contains(cmd), "README lacks {cmd:?}");
        assert!(ci.contains(cmd), ".ci/run lacks {cmd:?}");
    }
}
