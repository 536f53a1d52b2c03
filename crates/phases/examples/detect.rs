//! Detect phases in a signal read from stdin (one value per line; an empty
//! line or `nan` is an invalid sample) and print the result as JSON.
//!
//! ```text
//! cargo run -p motion-phases --example detect -- --rate 100 --method robust < signal.csv
//! ```

use std::io::{self, BufRead, Write};
use std::process::ExitCode;

use motion_phases::{detect, Boundary, Comparison, Config, Method, RobustOptions, Segmentation};

/// The segmentation's fields, in order, plus the optional comparison.
#[derive(serde::Serialize)]
struct Output<'a> {
    #[serde(flatten)]
    segmentation: &'a Segmentation,
    #[serde(skip_serializing_if = "Option::is_none")]
    comparison: Option<Comparison>,
}

const USAGE: &str = "usage: detect [--rate HZ] [--method paper|robust] [--boundary min|max]
              [--hysteresis F] [--min-phase S] [--period S] [--window S]
              [--max-gap S] [--lowpass HZ] [--filter-order N] [--no-despike]
              [--compare] < signal.csv
reads one value per line (empty or nan = invalid sample), prints JSON";

struct Args {
    rate: f64,
    config: Config,
    compare: bool,
}

fn parse_args() -> Result<Args, String> {
    let mut args = Args {
        rate: 100.0,
        config: Config::default(),
        compare: false,
    };
    let mut paper = false;
    let mut robust = RobustOptions::default();
    // The first robust option given, refused with `--method paper`.
    let mut tuned: Option<String> = None;
    let mut it = std::env::args().skip(1);
    while let Some(flag) = it.next() {
        let mut value = |name: &str| it.next().ok_or(format!("{name} needs a value"));
        let mut number = |name: &str| -> Result<f64, String> {
            let v = value(name)?;
            v.parse::<f64>()
                .map_err(|_| format!("{name}: not a number: {v}"))
        };
        let r = &mut robust;
        match flag.as_str() {
            "--rate" | "--method" | "--boundary" | "--compare" | "-h" | "--help" => {}
            _ => {
                tuned.get_or_insert_with(|| flag.clone());
            }
        }
        match flag.as_str() {
            "--rate" => args.rate = number("--rate")?,
            "--method" => {
                paper = match value("--method")?.as_str() {
                    "paper" => true,
                    "robust" => false,
                    other => {
                        return Err(format!("--method: expected paper or robust, got {other}"))
                    }
                }
            }
            "--boundary" => {
                args.config.boundary = match value("--boundary")?.as_str() {
                    "min" => Boundary::Min,
                    "max" => Boundary::Max,
                    other => return Err(format!("--boundary: expected min or max, got {other}")),
                }
            }
            "--hysteresis" => r.hysteresis = number("--hysteresis")?,
            "--min-phase" => r.min_phase_s = Some(number("--min-phase")?),
            "--period" => r.period_s = Some(number("--period")?),
            "--window" => r.window_s = Some(number("--window")?),
            "--max-gap" => r.max_gap_s = number("--max-gap")?,
            "--lowpass" => r.lowpass_hz = Some(number("--lowpass")?),
            "--filter-order" => {
                let v = value("--filter-order")?;
                r.filter_order = v
                    .parse()
                    .map_err(|_| format!("--filter-order: not an integer: {v}"))?;
            }
            "--no-despike" => r.spike_fraction = None,
            "--compare" => args.compare = true,
            "-h" | "--help" => return Err(USAGE.to_string()),
            other => return Err(format!("unknown option {other}\n{USAGE}")),
        }
    }
    args.config.method = match (paper, tuned) {
        (false, _) => Method::Robust(robust),
        (true, None) => Method::Paper,
        (true, Some(flag)) => {
            return Err(format!(
                "{flag} tunes the robust method; the paper's method has no options"
            ))
        }
    };
    Ok(args)
}

fn read_signal(input: impl BufRead) -> Result<Vec<f64>, String> {
    let mut out = Vec::new();
    for (k, line) in input.lines().enumerate() {
        let line = line.map_err(|e| format!("reading stdin: {e}"))?;
        let t = line.trim();
        if t.is_empty() || t.eq_ignore_ascii_case("nan") {
            out.push(f64::NAN);
        } else {
            out.push(
                t.parse::<f64>()
                    .map_err(|_| format!("line {}: not a number: {t}", k + 1))?,
            );
        }
    }
    Ok(out)
}

fn run() -> Result<bool, String> {
    let args = parse_args()?;
    let d = read_signal(io::stdin().lock())?;
    let seg = detect(&d, args.rate, &args.config).map_err(|e| e.to_string())?;
    let comparison = if args.compare && !seg.phases.is_empty() {
        Some(seg.compare(&d).map_err(|e| e.to_string())?)
    } else {
        None
    };
    let json = Output {
        segmentation: &seg,
        comparison,
    };
    let mut out = io::stdout().lock();
    serde_json::to_writer_pretty(&mut out, &json).map_err(|e| e.to_string())?;
    writeln!(out).map_err(|e| e.to_string())?;
    for w in &seg.warnings {
        eprintln!("detect: warning: {w}");
    }
    Ok(!seg.phases.is_empty())
}

fn main() -> ExitCode {
    match run() {
        Ok(true) => ExitCode::SUCCESS,
        Ok(false) => ExitCode::from(1),
        Err(e) => {
            eprintln!("detect: {e}");
            ExitCode::from(2)
        }
    }
}
