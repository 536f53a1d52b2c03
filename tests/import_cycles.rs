//! No import circle between the modules of `c3d-cut` (crates/cut/src) and of the Python
//! package (crates/python/src): the graph of their `use crate::` imports has no cycle, so
//! each module can be read, tested and moved knowing only the modules below it.
//!
//! The graph is read from the source as text. A file's imports are the paths of its code
//! (comments, string literals and `#[cfg(test)]` items left out: tests may use anything)
//! that start with `crate::` (in a `use` or inline), `super::` or `self::`, and its `use`
//! of a submodule of its own (`pub use detect::Detection` in `events/mod.rs`); each path goes
//! to the file of its longest module prefix, and an item of the crate root to the module
//! the root re-exports it from (`crate::CutReport` is `report.rs`), or to the root itself.
//! A `mod` declaration is not an import. On a cycle the test prints every circle of files,
//! each import with the path that makes it.

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

/// The crates whose modules must not import each other in a circle.
const CRATES: &[&str] = &["crates/cut/src", "crates/python/src"];

/// The source without comments and string literals (each replaced by a space, so that
/// nothing inside them reads as a path).
fn strip_comments_and_strings(source: &str) -> String {
    let chars: Vec<char> = source.chars().collect();
    let mut out = String::with_capacity(source.len());
    let mut i = 0;
    while i < chars.len() {
        let rest = &chars[i..];
        match rest {
            ['/', '/', ..] => {
                while i < chars.len() && chars[i] != '\n' {
                    i += 1;
                }
            }
            ['/', '*', ..] => {
                let mut depth = 0;
                while i < chars.len() {
                    if chars[i..].starts_with(&['/', '*']) {
                        depth += 1;
                        i += 2;
                    } else if chars[i..].starts_with(&['*', '/']) {
                        depth -= 1;
                        i += 2;
                        if depth == 0 {
                            break;
                        }
                    } else {
                        i += 1;
                    }
                }
                out.push(' ');
            }
            ['r', '#' | '"', ..] if !ident_before(&chars, i) => {
                let hashes = rest[1..].iter().take_while(|&&c| c == '#').count();
                if rest.get(1 + hashes) != Some(&'"') {
                    out.push('r');
                    i += 1;
                    continue;
                }
                let close: Vec<char> = std::iter::once('"')
                    .chain(std::iter::repeat_n('#', hashes))
                    .collect();
                i += 2 + hashes;
                while i < chars.len() && !chars[i..].starts_with(&close) {
                    i += 1;
                }
                i += close.len();
                out.push(' ');
            }
            ['"', ..] => {
                i += 1;
                while i < chars.len() && chars[i] != '"' {
                    i += if chars[i] == '\\' { 2 } else { 1 };
                }
                i += 1;
                out.push(' ');
            }
            // A char literal (`'{'`), not a lifetime (`'a`): its brace must not count.
            ['\'', c, '\'', ..] if *c != '\\' => {
                i += 3;
                out.push(' ');
            }
            ['\'', '\\', ..] => {
                i += 2;
                while i < chars.len() && chars[i] != '\'' {
                    i += 1;
                }
                i += 1;
                out.push(' ');
            }
            [c, ..] => {
                out.push(*c);
                i += 1;
            }
            [] => break,
        }
    }
    out
}

/// Whether the character before `i` continues an identifier (`for"` is not a raw string).
fn ident_before(chars: &[char], i: usize) -> bool {
    i > 0 && (chars[i - 1].is_alphanumeric() || chars[i - 1] == '_')
}

/// The code without its `#[cfg(test)]` items (from the attribute to the item's `;` or the
/// brace that closes it). `code` has no comments or strings left.
fn without_test_items(code: &str) -> String {
    let mut out = String::new();
    let mut rest = code;
    while let Some(at) = rest.find("#[cfg(test)]") {
        out.push_str(&rest[..at]);
        let item = &rest[at..];
        let end = match (item.find('{'), item.find(';')) {
            (Some(open), semi) if semi.is_none_or(|s| open < s) => {
                let mut depth = 0usize;
                let mut end = item.len();
                for (k, c) in item[open..].char_indices() {
                    match c {
                        '{' => depth += 1,
                        '}' => {
                            depth -= 1;
                            if depth == 0 {
                                end = open + k + 1;
                                break;
                            }
                        }
                        _ => {}
                    }
                }
                end
            }
            (_, Some(semi)) => semi + 1,
            _ => item.len(),
        };
        rest = &item[end..];
    }
    out.push_str(rest);
    out
}

/// The identifiers of a path at the start of `text`, up to its end or to a group: `a::b::{`
/// gives `[a, b]` and the rest from the brace.
fn path_at(text: &str) -> (Vec<String>, &str) {
    let mut segments = Vec::new();
    let mut rest = text.trim_start();
    loop {
        let end = rest
            .find(|c: char| !(c.is_alphanumeric() || c == '_'))
            .unwrap_or(rest.len());
        if end == 0 {
            return (segments, rest);
        }
        segments.push(rest[..end].to_string());
        match rest[end..].trim_start().strip_prefix("::") {
            Some(more) => rest = more.trim_start(),
            None => return (segments, &rest[end..]),
        }
    }
}

/// Every path a `use` tree or an inline path starting at `text` names: `a::{b::C, d}` gives
/// `[a, b, C]` and `[a, d]`.
fn paths_at(text: &str) -> Vec<Vec<String>> {
    let (head, rest) = path_at(text);
    let Some(group) = rest.strip_prefix('{') else {
        return vec![head];
    };
    let mut items = Vec::new();
    let (mut depth, mut start) = (0usize, 0);
    for (k, c) in group.char_indices() {
        match c {
            '{' => depth += 1,
            '}' if depth == 0 => {
                items.push(&group[start..k]);
                break;
            }
            '}' => depth -= 1,
            ',' if depth == 0 => {
                items.push(&group[start..k]);
                start = k + 1;
            }
            _ => {}
        }
    }
    let mut out = Vec::new();
    for item in items.into_iter().filter(|i| !i.trim().is_empty()) {
        for tail in paths_at(item) {
            out.push(head.iter().cloned().chain(tail).collect());
        }
    }
    if out.is_empty() {
        out.push(head);
    }
    out
}

/// The module path of a file below `src/`: `events/mod.rs` and `events.rs` are `events`.
fn module_of(file: &str) -> Vec<String> {
    let mut parts: Vec<String> = file
        .trim_end_matches(".rs")
        .split('/')
        .map(str::to_string)
        .collect();
    if matches!(parts.last().map(String::as_str), Some("mod" | "lib")) {
        parts.pop();
    }
    parts
}

/// One crate's files, their modules and what its root re-exports.
struct Crate {
    /// The `.rs` files below `src/`, relative, with `/`.
    files: Vec<String>,
    /// Each module path's file.
    modules: BTreeMap<Vec<String>, String>,
    /// Each item the root re-exports (`pub use report::CutReport`): the file it is from.
    reexports: BTreeMap<String, String>,
    /// Each file's code, without comments, strings and test items.
    code: BTreeMap<String, String>,
}

impl Crate {
    fn read(src: &Path) -> Crate {
        let mut files = Vec::new();
        let mut dirs = vec![src.to_path_buf()];
        while let Some(dir) = dirs.pop() {
            for entry in std::fs::read_dir(&dir).expect("src/ reads") {
                let path = entry.expect("an entry").path();
                if path.is_dir() {
                    dirs.push(path);
                } else if path.extension().is_some_and(|e| e == "rs") {
                    let name = path.strip_prefix(src).expect("below src/");
                    files.push(name.to_string_lossy().replace('\\', "/"));
                }
            }
        }
        files.sort();
        let modules = files.iter().map(|f| (module_of(f), f.clone())).collect();
        let code: BTreeMap<String, String> = files
            .iter()
            .map(|f| {
                let source = std::fs::read_to_string(src.join(f)).expect("source reads");
                (
                    f.clone(),
                    without_test_items(&strip_comments_and_strings(&source)),
                )
            })
            .collect();
        let mut krate = Crate {
            files,
            modules,
            reexports: BTreeMap::new(),
            code,
        };
        let root = krate.code.get("lib.rs").cloned().unwrap_or_default();
        for (at, _) in root.match_indices("pub use ") {
            for path in paths_at(&root[at + "pub use ".len()..]) {
                let (Some(item), Some(target)) = (path.last(), krate.module_file(&path)) else {
                    continue;
                };
                if target != "lib.rs" {
                    krate.reexports.insert(item.clone(), target);
                }
            }
        }
        krate
    }

    /// The file of the longest module prefix of `path` (absolute, from the root), an item
    /// of the root going to the module it is re-exported from.
    fn module_file(&self, path: &[String]) -> Option<String> {
        let n = (0..=path.len())
            .rev()
            .find(|&n| self.modules.contains_key(&path[..n]))?;
        let file = self.modules.get(&path[..n])?.clone();
        if n == 0 {
            if let Some(target) = path.first().and_then(|item| self.reexports.get(item)) {
                return Some(target.clone());
            }
        }
        Some(file)
    }

    /// The imports of `file`: each file it imports, with the first path that does.
    fn imports(&self, file: &str) -> BTreeMap<String, String> {
        let me = module_of(file);
        let code = self.code.get(file).map_or("", String::as_str);
        let mut out = BTreeMap::new();
        let mut add = |path: Vec<String>, shown: String| {
            if let Some(target) = self.module_file(&path) {
                if target != file {
                    // `crate::lookup::{self, NameKind}` imports `crate::lookup`.
                    let shown = shown.strip_suffix("::self").unwrap_or(&shown).to_string();
                    out.entry(target).or_insert(shown);
                }
            }
        };
        for (at, _) in code.match_indices("crate::") {
            if code[..at].ends_with(|c: char| c.is_alphanumeric() || c == '_' || c == '$') {
                continue;
            }
            for path in paths_at(&code[at + "crate::".len()..]) {
                let shown = format!("crate::{}", path.join("::"));
                add(path, shown);
            }
        }
        for (at, _) in code.match_indices("super::") {
            let before = &code[..at];
            if before.ends_with("super::")
                || before.ends_with(|c: char| c.is_alphanumeric() || c == '_')
            {
                continue;
            }
            let mut up = 1;
            let mut rest = &code[at + "super::".len()..];
            while let Some(more) = rest.trim_start().strip_prefix("super::") {
                up += 1;
                rest = more;
            }
            let base = me[..me.len().saturating_sub(up)].to_vec();
            for path in paths_at(rest) {
                let shown = format!("{}{}", "super::".repeat(up), path.join("::"));
                add(base.iter().cloned().chain(path).collect(), shown);
            }
        }
        for (at, _) in code.match_indices("use ") {
            if code[..at].ends_with(|c: char| c.is_alphanumeric() || c == '_') {
                continue;
            }
            let rest = &code[at + "use ".len()..];
            let rest = rest.trim_start().strip_prefix("self::").unwrap_or(rest);
            for path in paths_at(rest) {
                let child: Vec<String> = me.iter().cloned().chain(path.clone()).collect();
                let is_child = path.first().is_some_and(|p| {
                    self.modules
                        .contains_key(&[me.clone(), vec![p.clone()]].concat())
                });
                if is_child {
                    add(child, format!("use {}", path.join("::")));
                }
            }
        }
        out
    }

    /// Every import: file → (imported file → the path that imports it).
    fn graph(&self) -> BTreeMap<String, BTreeMap<String, String>> {
        self.files
            .iter()
            .map(|f| (f.clone(), self.imports(f)))
            .collect()
    }
}

/// The strongly connected components of more than one file (Tarjan's algorithm): each is a
/// set of files that import each other in a circle.
fn circles(graph: &BTreeMap<String, BTreeMap<String, String>>) -> Vec<Vec<String>> {
    struct State<'g> {
        graph: &'g BTreeMap<String, BTreeMap<String, String>>,
        index: BTreeMap<&'g str, usize>,
        low: BTreeMap<&'g str, usize>,
        stack: Vec<&'g str>,
        on_stack: BTreeSet<&'g str>,
        found: Vec<Vec<String>>,
    }
    fn visit<'g>(s: &mut State<'g>, v: &'g str) {
        let n = s.index.len();
        s.index.insert(v, n);
        s.low.insert(v, n);
        s.stack.push(v);
        s.on_stack.insert(v);
        let targets: Vec<&'g str> = s
            .graph
            .get(v)
            .into_iter()
            .flat_map(|t| t.keys())
            .map(String::as_str)
            .collect();
        for w in targets {
            if !s.index.contains_key(w) {
                visit(s, w);
                let low = s.low[v].min(s.low[w]);
                s.low.insert(v, low);
            } else if s.on_stack.contains(w) {
                let low = s.low[v].min(s.index[w]);
                s.low.insert(v, low);
            }
        }
        if s.low[v] == s.index[v] {
            let mut component = Vec::new();
            while let Some(w) = s.stack.pop() {
                s.on_stack.remove(w);
                component.push(w.to_string());
                if w == v {
                    break;
                }
            }
            if component.len() > 1 {
                component.sort();
                s.found.push(component);
            }
        }
    }
    let mut s = State {
        graph,
        index: BTreeMap::new(),
        low: BTreeMap::new(),
        stack: Vec::new(),
        on_stack: BTreeSet::new(),
        found: Vec::new(),
    };
    for v in graph.keys() {
        if !s.index.contains_key(v.as_str()) {
            visit(&mut s, v);
        }
    }
    s.found.sort();
    s.found
}

/// One circle through `component`, from its first file: `a.rs → b.rs → a.rs`, each step with
/// the path that makes it, found by a breadth-first search back to the start.
fn one_circle(graph: &BTreeMap<String, BTreeMap<String, String>>, component: &[String]) -> String {
    let start = &component[0];
    let inside = |f: &String| component.contains(f);
    let mut came_from: BTreeMap<&String, &String> = BTreeMap::new();
    let mut queue = std::collections::VecDeque::from([start]);
    let mut last = None;
    'search: while let Some(v) = queue.pop_front() {
        for w in graph[v].keys().filter(|w| inside(w)) {
            if w == start {
                last = Some(v);
                break 'search;
            }
            if !came_from.contains_key(w) {
                came_from.insert(w, v);
                queue.push_back(w);
            }
        }
    }
    let mut files = vec![start.clone()];
    let mut at = last.expect("a component has a circle");
    while at != start {
        files.push(at.clone());
        at = came_from[at];
    }
    files.push(start.clone());
    let n = files.len();
    files[1..n - 1].reverse();
    let steps: Vec<String> = files
        .windows(2)
        .map(|w| format!("{} → {} ({})", w[0], w[1], graph[&w[0]][&w[1]]))
        .collect();
    steps.join(", ")
}

/// The circles of one crate, in words (empty when there is none).
fn report_circles(dir: &str, krate: &Crate) -> Vec<String> {
    let graph = krate.graph();
    circles(&graph)
        .iter()
        .map(|component| {
            let edges: Vec<String> = component
                .iter()
                .flat_map(|f| {
                    graph[f]
                        .iter()
                        .filter(|(t, _)| component.contains(t))
                        .map(move |(t, why)| format!("      {f} imports {t} ({why})"))
                })
                .collect();
            format!(
                "{dir}: {} import each other in a circle: {}\n    its imports:\n{}",
                component.join(", "),
                one_circle(&graph, component),
                edges.join("\n")
            )
        })
        .collect()
}

#[test]
fn no_module_imports_one_that_imports_it_back() {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    let mut problems = Vec::new();
    for dir in CRATES {
        let krate = Crate::read(&root.join(dir));
        let edges: usize = krate.graph().values().map(BTreeMap::len).sum();
        // The scan sees imports at all: job.rs alone has five.
        assert!(edges >= 10, "{dir}: only {edges} imports found");
        problems.extend(report_circles(dir, &krate));
    }
    assert!(
        problems.is_empty(),
        "import circles between modules (move what both need into a module below them):\n{}",
        problems.join("\n")
    );
}

/// The scan on a made-up crate: what counts as an import, what does not, and the words of a
/// circle.
#[test]
fn the_scan_finds_the_imports_and_names_each_circle() {
    let sources = [
        ("lib.rs", "mod a; mod b; pub mod c; pub use b::Thing;\nuse crate::a::f;"),
        (
            "a.rs",
            "use crate::{b::g, c::{self, d::D}};\n// crate::quiet::x\nconst S: &str = \"crate::x::y\";\n\
             #[cfg(test)]\nmod tests { use crate::lib_only; }\nfn f() { let _ = '{'; }",
        ),
        ("b.rs", "pub struct Thing; fn g() -> crate::Thing { crate::a::f() }"),
        ("c/mod.rs", "pub mod d; mod e; pub use d::D;"),
        ("c/d.rs", "pub struct D;"),
        ("c/e.rs", "fn h() { super::super::b::g(); super::d::D; }"),
    ];
    let files: Vec<String> = sources.iter().map(|(f, _)| f.to_string()).collect();
    let code: BTreeMap<String, String> = sources
        .iter()
        .map(|(f, s)| {
            (
                f.to_string(),
                without_test_items(&strip_comments_and_strings(s)),
            )
        })
        .collect();
    let mut krate = Crate {
        modules: files.iter().map(|f| (module_of(f), f.clone())).collect(),
        files,
        reexports: BTreeMap::new(),
        code,
    };
    krate.reexports.insert("Thing".into(), "b.rs".into());
    let imports = |f: &str| -> Vec<String> { krate.imports(f).into_keys().collect() };
    assert_eq!(imports("a.rs"), ["b.rs", "c/d.rs", "c/mod.rs"]);
    assert_eq!(imports("b.rs"), ["a.rs"], "crate::Thing is b.rs itself");
    assert_eq!(imports("c/mod.rs"), ["c/d.rs"]);
    assert_eq!(imports("c/d.rs"), Vec::<String>::new());
    assert_eq!(imports("c/e.rs"), ["b.rs", "c/d.rs"]);
    assert_eq!(imports("lib.rs"), ["a.rs", "b.rs"]);
    let found = report_circles("x/src", &krate);
    assert_eq!(found.len(), 1, "{found:?}");
    assert!(
        found[0].starts_with(
            "x/src: a.rs, b.rs import each other in a circle: a.rs → b.rs (crate::b::g), \
             b.rs → a.rs (crate::a::f)"
        ),
        "{}",
        found[0]
    );
}
