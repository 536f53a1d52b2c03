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
