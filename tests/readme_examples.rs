//! The README's "Whole sessions" examples run as written: each `c3dcut` line of that block is
//! run in a fresh folder holding a copy of `samples/`, and must succeed and leave the files it
//! names. Every option issue 8 added has an example there.

use std::path::Path;
use std::process::Command;

use crate::util::TempDir;

const README: &str = include_str!("../README.md");

/// The commands of the block after the "Whole sessions" heading.
fn session_examples() -> Vec<String> {
    let section = README
        .split_once("## Whole sessions")
        .map(|(_, rest)| rest)
        .expect("the README has a Whole sessions section");
    let block = section
        .split_once("```sh\n")
        .and_then(|(_, rest)| rest.split_once("```"))
        .map(|(block, _)| block)
        .expect("a sh block");
    block
        .lines()
        .filter(|l| l.starts_with("c3dcut "))
        .map(str::to_string)
        .collect()
}

/// Splits a command line into words, honouring double quotes.
fn words(line: &str) -> Vec<String> {
    let mut out = Vec::new();
    let mut word = String::new();
    let (mut quoted, mut any) = (false, false);
    for c in line.chars() {
        match c {
            '"' => {
                quoted = !quoted;
                any = true;
            }
            c if c.is_whitespace() && !quoted => {
                if any {
                    out.push(std::mem::take(&mut word));
                    any = false;
                }
            }
            c => {
                word.push(c);
                any = true;
            }
        }
    }
    if any {
        out.push(word);
    }
    out
}

#[test]
fn every_new_option_has_a_readme_example() {
    let all = session_examples().join("\n");
    for option in [
        "--at-events",
        "--context",
        "--curves",
        "--jobs",
        "--summary",
        "--plot",
        "export samples/rowing.c3d --frames",
    ] {
        assert!(all.contains(option), "no README example uses {option}");
    }
}

#[test]
fn readme_session_examples_run() {
    let examples = session_examples();
    assert!(examples.len() >= 4, "{examples:?}");
    let dir = TempDir::new("readme-sessions");
    std::fs::create_dir_all(dir.path("samples")).expect("mkdir");
    std::fs::copy(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("samples/rowing.c3d"),
        dir.path("samples/rowing.c3d"),
    )
    .expect("copy the sample");
    for line in &examples {
        let w = words(line);
        let o = Command::new(env!("CARGO_BIN_EXE_c3dcut"))
            .args(&w[1..])
            .current_dir(&dir.0)
            .output()
            .expect("c3dcut runs");
        assert_eq!(
            o.status.code(),
            Some(0),
            "{line}: {}",
            String::from_utf8_lossy(&o.stderr)
        );
        // Each file the example names with -o, --curves, --summary or --plot is there.
        for (k, a) in w.iter().enumerate() {
            if ["-o", "--curves", "--summary"].contains(&a.as_str()) {
                let f = dir.path(&w[k + 1]);
                assert!(f.is_file(), "{line}: {} not written", f.display());
            }
            if a == "--plot" {
                let f = dir.path(&w[k + 1]).join("rowing.svg");
                assert!(f.is_file(), "{line}: {} not written", f.display());
            }
        }
        if line.contains("--at-events") {
            let text = String::from_utf8_lossy(&o.stdout);
            assert!(
                text.contains("2 phases between \"Catch\" (General) events"),
                "{text}"
            );
        }
    }
    let summary = std::fs::read_to_string(dir.path("strokes.csv")).expect("summary");
    assert_eq!(summary.lines().count(), 1 + 9, "{summary}");
    let part = std::fs::read_to_string(dir.path("part.csv")).expect("part");
    assert_eq!(part.lines().count(), 1 + 100);
}

/// "What the first command prints" is what it prints: every line shown (but the ellipsis) is a
/// line of the real output, the comparison's summary lines included.
#[test]
fn readme_shows_the_first_commands_real_output() {
    let shown = README
        .split_once("## What the first command prints")
        .and_then(|(_, rest)| rest.split_once("```\n"))
        .and_then(|(_, rest)| rest.split_once("```"))
        .map(|(block, _)| block)
        .expect("the printed block");
    let dir = TempDir::new("readme-first");
    std::fs::create_dir_all(dir.path("samples")).expect("mkdir");
    std::fs::copy(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("samples/rowing.c3d"),
        dir.path("samples/rowing.c3d"),
    )
    .expect("copy the sample");
    let o = Command::new(env!("CARGO_BIN_EXE_c3dcut"))
        .args(words(
            "cut samples/rowing.c3d --marker LFIN --reference ERGO -o target/rowing_phases --force",
        ))
        .current_dir(&dir.0)
        .output()
        .expect("c3dcut runs");
    assert_eq!(o.status.code(), Some(0));
    let text = String::from_utf8(o.stdout).expect("utf-8");
    let real: Vec<&str> = text.lines().collect();
    for line in shown.lines().filter(|l| l.trim() != "…") {
        assert!(
            real.contains(&line),
            "README shows {line:?}; the output is\n{text}"
        );
    }
    assert!(shown.contains("  comparison: ") && shown.contains("  spread: "));
}
