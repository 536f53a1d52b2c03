//! The library's messages in Python's words. The Rust errors' `Display` speaks the CLI
//! (`--context Right`, `use --force`), for the CLI; Python names the keyword arguments
//! (`context="Right"`, `pass force=True`). Errors whose fields say everything are reworded
//! from the fields ([`cut_error`]); any other message has each CLI option it names replaced
//! by its keyword ([`python`]), so that no message raised to Python names a `--flag`.

use c3d_cut::CutError;
use motion_phases::Error as PhasesError;

/// The CLI's options and the keyword arguments that stand for them. An option of no Python
/// call (`--no-files`) becomes its bare name.
const KEYWORDS: &[(&str, &str)] = &[
    ("--marker", "marker="),
    ("--reference", "reference="),
    ("--signal", "signal="),
    ("--method", "method="),
    ("--boundary", "boundary="),
    ("--at-events", "at_events="),
    ("--context", "context="),
    ("--frames", "frames="),
    ("--lowpass", "lowpass="),
    ("--min-phase", "min_phase="),
    ("--hysteresis", "hysteresis="),
    ("--max-gap", "max_gap="),
    ("--skip-flagged", "skip_flagged=True"),
    ("--force", "force=True"),
    ("--output", "out_dir="),
    ("--processor", "processor="),
    ("--storage", "storage="),
    ("--threshold", "threshold="),
    ("--replace", "replace=True"),
];

/// How a value given in the CLI's form is given in Python's.
type Say = fn(&str) -> String;

/// The options whose value the messages show in the CLI's form (`--heel L=A,R=B`,
/// `--from markers`, `--pelvis A[,B]`), and how Python gives that value.
const VALUED: &[(&str, &str, Say)] = &[
    ("--heel", "heel", sides),
    ("--toe", "toe", sides),
    ("--pelvis", "pelvis", names),
    ("--from", "detector", quoted),
];

/// `L=A,R=B` as Python's `{"L": "A", "R": "B"}`.
fn sides(value: &str) -> String {
    let pairs: Vec<String> = value
        .split(',')
        .map(|pair| match pair.split_once('=') {
            Some((side, name)) => format!("{side:?}: {name:?}"),
            None => format!("{pair:?}"),
        })
        .collect();
    format!("{{{}}}", pairs.join(", "))
}

/// `A[,B]` (or `A,B`) as Python's `["A", "B"]`.
fn names(value: &str) -> String {
    let names: Vec<String> = value
        .split([',', '[', ']'])
        .filter(|n| !n.is_empty())
        .map(|n| format!("{n:?}"))
        .collect();
    format!("[{}]", names.join(", "))
}

/// A word as a Python string: `markers` as `"markers"`.
fn quoted(value: &str) -> String {
    format!("{value:?}")
}

/// `message` with "use --force" said as "pass force=True", an option shown with its value
/// (`--from markers`) as the keyword argument with that value (`detector="markers"`), and
/// every other `--option` as its keyword (an unknown one by its name in snake case).
pub fn python(message: &str) -> String {
    let message = message.replace("use --force", "pass force=True");
    let mut out = String::with_capacity(message.len());
    let mut rest = message.as_str();
    while let Some(at) = rest.find("--") {
        let (before, flag) = rest.split_at(at);
        out.push_str(before);
        let end = flag[2..]
            .find(|c: char| !(c.is_ascii_alphanumeric() || c == '-'))
            .map_or(flag.len(), |n| n + 2);
        let (option, after) = flag.split_at(end);
        rest = after;
        if option.len() <= 2 || !option.as_bytes()[2].is_ascii_alphabetic() {
            out.push_str(option);
            continue;
        }
        if let Some((_, keyword, say)) = VALUED.iter().find(|(cli, _, _)| *cli == option) {
            let value = after.strip_prefix(' ').unwrap_or_default();
            let len = value
                .find(|c: char| c.is_whitespace() || c == ')' || c == ';')
                .unwrap_or(value.len());
            let token = value[..len].trim_end_matches([',', '.']);
            if !token.is_empty() && !token.starts_with('-') {
                out.push_str(&format!("{keyword}={}", say(token)));
                rest = &after[1 + token.len()..];
                continue;
            }
            out.push_str(&format!("{keyword}="));
            continue;
        }
        match KEYWORDS.iter().find(|(cli, _)| *cli == option) {
            Some((_, keyword)) => out.push_str(keyword),
            None => out.push_str(&option[2..].replace('-', "_")),
        }
    }
    out.push_str(rest);
    out
}

/// The Python keyword for one of the robust method's option names, as
/// `motion_phases::RobustOptions` spells them (`min_phase_s` → `min_phase`).
fn robust_keyword(name: &str) -> &str {
    match name {
        "lowpass_hz" => "lowpass",
        "min_phase_s" => "min_phase",
        "max_gap_s" => "max_gap",
        other => other,
    }
}

/// A cut's error in Python's words (without the input's path).
pub fn cut_error(e: &CutError) -> String {
    match e {
        CutError::Window {
            first,
            last,
            source,
        } => python(&format!("frames=({first}, {last}): {source}")),
        CutError::NeedsMarker { signal, what } => {
            let (keyword, role) = if what.contains("reference") {
                ("reference", "the static reference marker")
            } else {
                ("marker", "the moving marker")
            };
            format!("signal=\"{signal}\" needs {keyword}= ({role})")
        }
        CutError::ContextMismatch {
            label,
            named,
            given,
        } => format!("at_events={label:?} names the context {named:?}, but context={given:?}"),
        CutError::SeveralContexts { label, contexts } => several_contexts(label, contexts),
        CutError::Exists { path } => format!(
            "{}: already exists (pass force=True to overwrite)",
            path.display()
        ),
        CutError::Phases(PhasesError::InvalidParameter {
            name,
            value,
            expected,
        }) => format!(
            "{}={value} is invalid: expected {expected}",
            robust_keyword(name)
        ),
        CutError::NothingToCut => "nothing to cut: neither a signal nor events; pass marker= \
                                   (and reference=, for a distance) or at_events="
            .to_string(),
        CutError::Ambiguous(ambiguous) => {
            let how = if ambiguous.subjects_differ() {
                let first = ambiguous.matches.first().map_or("", |(_, l)| l.as_str());
                format!("give the subject, e.g. {first:?}, or pick one with index=k (0-based)")
            } else {
                "pick one with index=k (0-based), e.g. index=1 for the second".to_string()
            };
            ambiguous.message(Some(&how))
        }
        CutError::UnknownName(unknown) => {
            unknown.message(Some(&list_hint(unknown.kind.is_analog())))
        }
        other => python(&other.to_string()),
    }
}

/// How to list the labels from Python, after an unknown name's closest labels.
fn list_hint(analog: bool) -> String {
    let what = if analog {
        "analog_labels"
    } else {
        "point_labels"
    };
    format!("c3dcut.open(path).{what} lists them")
}

/// `the "Foot Strike" events have 2 contexts: Right ×2, Left ×2; choose one:
/// context="Right", or at_events="Right Foot Strike"`.
fn several_contexts(label: &str, contexts: &[(String, usize)]) -> String {
    let list: Vec<String> = contexts
        .iter()
        .map(|(c, n)| format!("{} ×{n}", if c.is_empty() { "(none)" } else { c }))
        .collect();
    let example = contexts
        .iter()
        .find(|(c, _)| !c.is_empty())
        .map_or_else(String::new, |(c, _)| {
            format!(": context={c:?}, or at_events=\"{c} {label}\"")
        });
    format!(
        "the {label:?} events have {} contexts: {}; choose one{example}",
        contexts.len(),
        list.join(", ")
    )
}
