//! The layering that `src/lib.rs` writes down holds: every module of the crate imports only
//! modules before it in [`ORDER`], so none imports a module that imports it back.
//!
//! The imports are read from the source as text: every `crate::a::b` path in code (comments
//! and `#[cfg(test)]` modules left out, since tests may use any layer), resolved to the file
//! of its longest module prefix, every `super::…` path likewise, and every `use child::…` of
//! a module's own submodule.

use std::collections::BTreeMap;
use std::path::Path;

/// The crate's files, each using only those before it.
const ORDER: &[&str] = &[
    "spec.rs",
    "text.rs",
    "encoding.rs",
    "error.rs",
    "limits.rs",
    "record.rs",
    "read/header.rs",
    "read/params.rs",
    "read/layout.rs",
    "read/frames.rs",
    "read/events.rs",
    "read/file.rs",
    "read/open.rs",
    "forces/math.rs",
    "forces/options.rs",
    "forces/plate.rs",
    "forces/pass.rs",
    "forces/compute.rs",
    "forces/mod.rs",
    "model.rs",
    "write/options.rs",
    "write/plan.rs",
    "write/atomic.rs",
    "write/mod.rs",
    "write/edit/new_event.rs",
    "write/edit/edits.rs",
    "write/edit/selection.rs",
    "write/edit/vectored.rs",
    "write/edit/header.rs",
    "write/edit/changes.rs",
    "write/edit/events.rs",
    "write/edit/plan.rs",
    "write/edit/mod.rs",
];

/// The files that only declare and re-export modules: the crate root and `read/mod.rs`.
const ROOTS: &[&str] = &["lib.rs", "read/mod.rs"];

/// The module path of a file below `src/`: `read/params.rs` is `read::params`.
fn module_of(file: &str) -> Vec<String> {
    let stem = file.trim_end_matches(".rs");
    let mut parts: Vec<String> = stem.split('/').map(str::to_string).collect();
    if matches!(parts.last().map(String::as_str), Some("mod" | "lib")) {
        parts.pop();
    }
    parts
}

/// The source without comments and without `#[cfg(test)]` items.
fn code_of(source: &str) -> String {
    let mut out = String::new();
    let mut lines = source.lines();
    while let Some(line) = lines.next() {
        if line.trim() == "#[cfg(test)]" {
            // Skip the item: up to its closing brace, or to its `;`.
            let mut depth = 0i32;
            let mut opened = false;
            for item in lines.by_ref() {
                depth += item.matches('{').count() as i32 - item.matches('}').count() as i32;
                opened |= item.contains('{');
                if (opened && depth <= 0) || (!opened && item.trim_end().ends_with(';')) {
                    break;
                }
            }
            continue;
        }
        let code = line.split("//").next().unwrap_or("");
        out.push_str(code);
        out.push('\n');
    }
    out
}

/// The identifiers of a `::` path starting at `text`.
fn path_at(text: &str) -> Vec<String> {
    let mut segments = Vec::new();
    let mut rest = text;
    loop {
        let end = rest
            .find(|c: char| !(c.is_alphanumeric() || c == '_'))
            .unwrap_or(rest.len());
        if end == 0 {
            break;
        }
        segments.push(rest[..end].to_string());
        match rest[end..].strip_prefix("::") {
            Some(more) => rest = more,
            None => break,
        }
    }
    segments
}

/// The files a file imports.
fn imports(file: &str, code: &str, modules: &BTreeMap<Vec<String>, String>) -> Vec<String> {
    let me = module_of(file);
    let resolve = |path: &[String]| {
        (0..=path.len())
            .rev()
            .find_map(|n| modules.get(&path[..n]).cloned())
    };
    // `super::` in an inline module (`mod records { … }` to the end of the file) is this
    // file's module; elsewhere it is the parent's.
    let code = match code
        .find(" mod ")
        .filter(|&at| code[at..].find('{') < code[at..].find(';'))
    {
        Some(at) => format!("{}{}", &code[..at], code[at..].replace("super::", "self::")),
        None => code.to_string(),
    };
    let mut out = Vec::new();
    for (at, _) in code.match_indices("super::") {
        let mut path = me[..me.len().saturating_sub(1)].to_vec();
        path.extend(path_at(&code[at + "super::".len()..]));
        if let Some(target) = resolve(&path) {
            out.push(target);
        }
    }
    for (at, _) in code.match_indices("crate::") {
        if code[..at].ends_with("pub(") {
            continue;
        }
        if let Some(target) = resolve(&path_at(&code[at + "crate::".len()..])) {
            out.push(target);
        }
    }
    for (at, _) in code.match_indices("use ") {
        let mut path = me.clone();
        path.extend(path_at(&code[at + "use ".len()..]));
        if path.len() > me.len() {
            if let Some(target) = modules.get(&path[..me.len() + 1]) {
                out.push(target.clone());
            }
        }
    }
    out.retain(|target| target != file);
    out.sort();
    out.dedup();
    out
}

#[test]
fn every_module_imports_only_the_layers_before_it() {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let mut files = Vec::new();
    let mut dirs = vec![src.clone()];
    while let Some(dir) = dirs.pop() {
        for entry in std::fs::read_dir(&dir).expect("src/ reads") {
            let path = entry.expect("an entry").path();
            if path.is_dir() {
                dirs.push(path);
            } else if path.extension().is_some_and(|e| e == "rs") {
                let name = path.strip_prefix(&src).expect("below src/");
                files.push(name.to_string_lossy().replace('\\', "/"));
            }
        }
    }
    files.sort();
    let mut listed: Vec<String> = ORDER.iter().chain(ROOTS).map(|f| f.to_string()).collect();
    listed.sort();
    assert_eq!(files, listed, "every file of src/ has its place in ORDER");

    let modules: BTreeMap<Vec<String>, String> =
        files.iter().map(|f| (module_of(f), f.clone())).collect();
    let rank = |f: &str| ORDER.iter().position(|o| *o == f);
    let mut wrong = Vec::new();
    let mut edges = 0;
    for file in ORDER {
        let source = std::fs::read_to_string(src.join(file)).expect("source reads");
        for target in imports(file, &code_of(&source), &modules) {
            edges += 1;
            if ROOTS.contains(&target.as_str()) || rank(&target) >= rank(file) {
                wrong.push(format!("{file} imports {target}"));
            }
        }
    }
    assert!(
        wrong.is_empty(),
        "imports against the layering:\n{}",
        wrong.join("\n")
    );
    // The scan sees imports at all (the reader's file alone has nine).
    assert!(edges > 40, "{edges} imports found");
}

#[test]
fn the_scan_sees_what_it_should() {
    let modules: BTreeMap<Vec<String>, String> = ["spec.rs", "read/params.rs", "write/mod.rs"]
        .iter()
        .map(|f| (module_of(f), f.to_string()))
        .chain(["write/plan.rs", "write/options.rs"].map(|f| (module_of(f), f.to_string())))
        .collect();
    let code = code_of(
        "use crate::read::params::{self, Record};\n\
         pub(crate) fn f() { crate::spec::KEY; } // crate::write::x\n\
         use plan::Plan;\n\
         pub use options::{LongFrames, WriteOptions};\n\
         #[cfg(test)]\nmod tests {\n    use crate::write::to_vec;\n}\n",
    );
    assert_eq!(
        imports("write/mod.rs", &code, &modules),
        [
            "read/params.rs",
            "spec.rs",
            "write/options.rs",
            "write/plan.rs"
        ]
    );
}
