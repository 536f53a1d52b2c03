//! The command line, as clap types. Doc comments are the help text.

use std::path::PathBuf;

use clap::{Args, Parser, Subcommand, ValueEnum};

const AFTER_HELP: &str = "\
Examples:
  c3dcut cut row.c3d --marker LFIN --reference ERGO    strokes into row_phases/
  c3dcut cut session/*.c3d -m LFIN -r ERGO --json      a whole folder, one JSON report
  c3dcut info trial.c3d                                summary of a file
  c3dcut info session/*.c3d --json                     one JSON document for a folder
  c3dcut params trial.c3d --group POINT                the POINT group's parameters
  c3dcut export trial.c3d --markers LFIN,RFIN -o hands.csv
  c3dcut export trial.c3d --analog --json              analog channels as JSON Lines
  c3dcut export trial.c3d --frames 120..480            frames 120 to 480 only
  c3dcut export walk.c3d --mot --y-up -o grf.mot       force plates for OpenSim
  c3dcut crop trial.c3d --frames 120..480 -o part.c3d
  c3dcut convert old_dec.c3d --processor intel --storage float32 -o new.c3d
  c3dcut events walk.c3d -o walk_events.c3d           gait events from plates and markers

Exit status: 0 success; 1 the command ran but found nothing (cut: no phase); 2 error (a bad
file, a missing marker, a usage error). Diagnostics go to stderr prefixed 'c3dcut:'; data
goes to stdout or the -o file";

/// Fast, correct tools for C3D motion-capture files.
///
/// Reads every processor type (Intel, DEC, MIPS) in int16 and float32 storage, with vendor
/// quirks reported as warnings instead of failures.
#[derive(Debug, Parser)]
#[command(name = "c3dcut", version, after_help = AFTER_HELP, propagate_version = true)]
pub struct Cli {
    /// The subcommand and its arguments.
    #[command(subcommand)]
    pub command: Command,
}

/// The subcommands.
// `cut` has many options; the value is parsed once per run, so its size does not matter.
#[allow(clippy::large_enum_variant)]
#[derive(Debug, Subcommand)]
pub enum Command {
    /// Find the repeating phases of a movement and write each to its own C3D file.
    ///
    /// The signal is the per-frame 3-D distance between a moving marker and a reference
    /// marker (or another signal, see --signal). The paper's method (--method paper) takes the
    /// midline (max + min) / 2, finds each run below it with a crossing on both sides, and cuts
    /// at the run's minimum; phase k runs from minimum k to minimum k+1 inclusive, so
    /// neighbouring phases share their boundary frame. The robust method (the default) finds
    /// the same phases on clean data and survives gaps, spikes, noise, rests and drift.
    ///
    /// Or cut at the file's own events (--at-events). Every report compares the phases: each
    /// resampled to 101 points, the mean and SD curves, each phase's RMS distance from the mean
    /// and whether it is an outlier, and the spread of durations and of max / min / mean.
    /// Several files (or folders) are cut in parallel and reported in input order.
    ///
    /// Frames are numbered as in the original file. Exit status 1 when no phase is found; 2
    /// when any file could not be cut (the others are still cut and reported).
    #[command(after_help = CUT_AFTER_HELP)]
    Cut(CutArgs),
    /// Summarise one or more C3D files: encoding, frames, rates, labels, events, warnings.
    #[command(
        after_help = "Examples:\n  c3dcut info trial.c3d\n  c3dcut info *.c3d --json > summary.json"
    )]
    Info(InfoArgs),
    /// Print the parameter section as the file holds it.
    #[command(
        after_help = "Examples:\n  c3dcut params trial.c3d\n  c3dcut params trial.c3d --group ANALOG --json"
    )]
    Params(ParamsArgs),
    /// Export 3-D points (default), analog channels or force plates as CSV or JSON Lines, or
    /// markers and plates as OpenSim's TRC and MOT files.
    ///
    /// `--forces`: each plate's force (N), moment about its centre (N × POINT:UNITS), centre
    /// of pressure (POINT:UNITS) and free moment at every analog sample, in the lab frame.
    /// `--trc`: the markers for OpenSim. `--mot`: the plates for OpenSim's ExternalLoads
    /// (the force at the COP with the free moment, in metres and N·m).
    #[command(
        after_help = "Examples:\n  c3dcut export trial.c3d > points.csv\n  c3dcut export trial.c3d --markers LFIN,RFIN --residuals -o hands.csv\n  c3dcut export trial.c3d --analog --json | head\n  c3dcut export walk.c3d --forces --plates 1,2 -o forces.csv\n  c3dcut export walk.c3d --trc --y-up -o walk.trc\n  c3dcut export walk.c3d --mot --y-up -o walk_grf.mot"
    )]
    Export(ExportArgs),
    /// Keep frames A..B (numbered as in the file, inclusive), copying their raw records.
    ///
    /// Everything else is kept byte for byte; the header, frame-count parameters and events are
    /// updated. The full range gives back an identical file.
    #[command(
        after_help = "Examples:\n  c3dcut crop trial.c3d --frames 120..480 -o part.c3d\n  c3dcut crop trial.c3d --frames 500.. -o tail.c3d --force"
    )]
    Crop(CropArgs),
    /// Rewrite a file in another processor encoding or storage.
    ///
    /// With neither --processor nor --storage the file is rewritten unchanged. int16 output
    /// picks a scale under which no coordinate overflows.
    #[command(
        after_help = "Examples:\n  c3dcut convert dec_file.c3d --processor intel -o intel.c3d\n  c3dcut convert trial.c3d --storage int16 -o small.c3d"
    )]
    Convert(ConvertArgs),
    /// Detect gait events (Foot Strike, Foot Off; Left, Right), or any movement's phase
    /// boundaries, and write them into the file's EVENT group.
    ///
    /// Gait (the default): from the force plates where a foot struck one (--from plates),
    /// from the heel, toe and pelvis markers elsewhere (--from markers); `auto` takes both.
    /// Any movement (-m MARKER --label L): the boundaries of the phases `cut` finds, with the
    /// same detection options, as events of context General, and with --finish each phase's
    /// opposite extreme; `cut --at-events L --context General` on the written file then
    /// cuts the same frames.
    ///
    /// stdout gets the events table (or JSON). -o OUT writes a copy with the events added to
    /// its EVENT group as Vicon writes it (--in-place: the file itself, through a temporary
    /// file and a rename); the file's own events are kept, and a detected event within 20 ms
    /// of one of them with the same label and context is left out. Every other byte is kept.
    #[command(after_help = EVENTS_AFTER_HELP)]
    Events(EventsArgs),
}

const EVENTS_AFTER_HELP: &str = "\
Examples:
  c3dcut events walk.c3d
      the gait events found, as a table (nothing is written)
  c3dcut events walk.c3d -o walk_events.c3d
      a copy with the events in its EVENT group; then
      c3dcut cut walk_events.c3d --at-events \"Left Foot Strike\" -m LHEE --signal z
  c3dcut events walk.c3d --from markers --heel L=LCAL,R=RCAL --toe L=LMT2,R=RMT2 --json
      from the markers only, naming the foot markers
  c3dcut events walk.c3d --in-place --replace
      rewrite the file's own Foot Strike / Foot Off events
  c3dcut events row.c3d -m LFIN -r ERGO --label Catch --finish Finish -o row_events.c3d
      each stroke's catch and finish as events

Markers tried by default (the first match wins; any `Subject:` prefix is forgiven; the right
side's start with R): the heel LHEE, LCAL, L.Heel, L.Heel.Bottom, L_FCC, L_HEEL, LHEEL; the toe
LTOE, LMT2, L.MT1, L_FM1, LMT1, L.MT2, L.Toe, L_TOE; the pelvis SACR, VSAC, SACRUM, S1, else the
mean of LPSI+RPSI, LPSIS+RPSIS, L.PSIS+R.PSIS or L_IPS+R_IPS.

Exit status: 0 events found (and written); 1 none found; 2 an error: a missing marker or,
with --from plates, no force plate (the message names the flag to pass), more than 255 events
for one EVENT group (use --frames), an existing OUT without --force, OUT equal to FILE.";

/// Output format shared by the reporting commands.
#[derive(Debug, Args, Clone, Copy)]
pub struct FormatArgs {
    /// Print JSON instead of text.
    #[arg(long, conflicts_with = "csv")]
    pub json: bool,
    /// Print CSV instead of text.
    #[arg(long)]
    pub csv: bool,
}

/// The arguments of `c3dcut info`.
#[derive(Debug, Args)]
pub struct InfoArgs {
    /// C3D files to describe.
    #[arg(required = true, value_name = "FILE")]
    pub files: Vec<PathBuf>,
    /// Print JSON: one object for one file, an array for several.
    #[arg(long)]
    pub json: bool,
}

/// The arguments of `c3dcut params`.
#[derive(Debug, Args)]
pub struct ParamsArgs {
    /// The C3D file.
    #[arg(value_name = "FILE")]
    pub file: PathBuf,
    /// Only this group (case ignored); `GROUP:NAME` is taken as `--param GROUP:NAME`.
    #[arg(long, short = 'g', value_name = "G")]
    pub group: Option<String>,
    /// Only this parameter (`GROUP:NAME`, case ignored), its values in full.
    #[arg(long, short = 'p', value_name = "GROUP:NAME", conflicts_with = "group")]
    pub param: Option<String>,
    /// Print JSON.
    #[arg(long)]
    pub json: bool,
}

/// The arguments of `c3dcut export`.
#[derive(Debug, Args)]
#[command(group(clap::ArgGroup::new("plate_output").args(["forces", "mot"]).multiple(true)))]
#[command(group(clap::ArgGroup::new("opensim_output").args(["trc", "mot"]).multiple(true)))]
pub struct ExportArgs {
    /// The C3D file.
    #[arg(value_name = "FILE")]
    pub file: PathBuf,
    /// Only these markers, comma-separated (case and a `Subject:` prefix are forgiven).
    #[arg(long, short = 'm', value_delimiter = ',', value_name = "A,B")]
    pub markers: Vec<String>,
    /// Add each marker's residual and camera mask columns.
    #[arg(long, conflicts_with = "analog")]
    pub residuals: bool,
    /// Export the analog channels instead of the points.
    #[arg(long)]
    pub analog: bool,
    /// With `--analog`, only these channels, comma-separated, in this order (matched as
    /// `--markers` are).
    #[arg(
        long,
        short = 'c',
        value_delimiter = ',',
        value_name = "A,B",
        requires = "analog"
    )]
    pub channels: Vec<String>,
    /// Export each force plate's force, moment, centre of pressure and free moment
    /// (FORCE_PLATFORM), in the lab frame at every analog sample, instead of the points.
    #[arg(long, conflicts_with_all = ["analog", "channels", "markers", "residuals"])]
    pub forces: bool,
    /// With `--forces` or `--mot`, only these plates: the file's plate numbers (1-based, as
    /// `c3dcut info` lists them), comma-separated.
    #[arg(
        long,
        value_delimiter = ',',
        value_name = "N,M",
        requires = "plate_output"
    )]
    pub plates: Vec<usize>,
    /// With `--forces` or `--mot`, subtract each plate channel's mean over the frames
    /// FORCE_PLATFORM:ZERO names (the first 10 frames, with a warning, when it names none).
    #[arg(long, requires = "plate_output")]
    pub baseline: bool,
    /// With `--forces` or `--mot`: the centre of pressure and free moment are undefined while
    /// the force is below N newtons, or below P % of the plate's largest force over the file.
    #[arg(
        long,
        value_name = "N|P%",
        default_value = "5%",
        value_parser = parse_cop_threshold,
        requires = "plate_output"
    )]
    pub cop_threshold: CopThreshold,
    /// With `--trc` or `--mot`: write OpenSim's Y-up frame from a Z-up lab, (x, y, z) →
    /// (x, z, −y), for positions, forces and moments.
    #[arg(long, requires = "opensim_output")]
    pub y_up: bool,
    /// Only frames A..B (numbered as in the file, inclusive; `A..` or `..B` leave that end
    /// open), as for `crop`.
    #[arg(long, short = 'f', value_name = "A..B", value_parser = parse_range)]
    pub frames: Option<FrameRange>,
    /// The output format (`--json`, `--csv`, `--trc`, `--mot`).
    #[command(flatten)]
    pub format: ExportFormat,
    /// Write to this file instead of stdout (`-` is stdout). Its extension does not choose
    /// the format.
    #[arg(long, short = 'o', value_name = "OUT")]
    pub output: Option<PathBuf>,
    /// Overwrite OUT if it exists.
    #[arg(long)]
    pub force: bool,
}

/// The output format of `export`: CSV unless one of the others is named.
#[derive(Debug, Args, Clone, Copy)]
pub struct ExportFormat {
    /// Print JSON Lines instead of CSV.
    #[arg(long, conflicts_with_all = ["csv", "trc", "mot"])]
    pub json: bool,
    /// Print CSV (the default).
    #[arg(long, conflicts_with_all = ["trc", "mot"])]
    pub csv: bool,
    /// Write the markers as OpenSim's TRC file (tab-separated, POINT:UNITS).
    #[arg(long, conflicts_with_all = ["mot", "analog", "forces", "residuals"])]
    pub trc: bool,
    /// Write the force plates as OpenSim's MOT storage file for ExternalLoads (implies
    /// `--forces`): each plate's force at its centre of pressure with the free moment, in
    /// metres and N·m.
    #[arg(long, conflicts_with_all = ["analog", "channels", "markers", "residuals"])]
    pub mot: bool,
}

pub use c3d::forces::CopThreshold;

/// Parses `--cop-threshold` as [`CopThreshold`]'s `FromStr` does: `20` (newtons) or `5%`.
fn parse_cop_threshold(s: &str) -> Result<CopThreshold, String> {
    s.parse()
}

const CUT_AFTER_HELP: &str = "\
Examples:
  c3dcut cut row.c3d --marker LFIN --reference ERGO
      phases of the left hand's distance to the erg post, written to row_phases/
  c3dcut cut row.c3d -m LFIN -r ERGO --method paper --no-files --csv
      the paper's table only, as CSV
  c3dcut cut walk.c3d -m LHEE --signal y --boundary max -o cycles --plot cycles/signal.svg
      gait cycles at the heel's most forward position, with a plot
  c3dcut cut session/ -m LFIN -r ERGO --summary strokes.csv --plot plots/ --plot-format png
      every file of a folder, in parallel; one CSV row per stroke, one PNG plot per file
  c3dcut cut walk.c3d --at-events \"Foot Strike\" --context Left -m LKneeAngles --signal x
      gait cycles at the lab's own Left Foot Strike events, knee flexion compared
  c3dcut cut row.c3d -m LFIN -r ERGO --curves curves.csv --no-files
      each stroke resampled to 0–100 %, one CSV row per stroke and percent

Every report compares the phases: each is resampled to 101 points, the mean and SD curves are
taken, and each phase's RMS distance from the mean is flagged as an outlier when it is above
median + 3 × 1.4826 × MAD of those distances and above 5% of the mean curve's range (with at
least 4 phases).

Signals (--signal): distance (3-D, default), planar:xy|xz|yz, x|y|z (a coordinate of
the marker, or of marker − reference when --reference is given), speed (of the marker),
analog:CHANNEL (an analog channel, every sample at its own rate: boundaries at the sample,
phase files in the whole frames holding them).";

/// `--method`.
#[derive(Debug, Clone, Copy, ValueEnum, PartialEq, Eq)]
pub enum MethodArg {
    /// The published method, exactly.
    Paper,
    /// Gap-, spike- and drift-proof (default).
    Robust,
}

/// `--plot-format`.
#[derive(Debug, Clone, Copy, ValueEnum, PartialEq, Eq)]
pub enum PlotFormatArg {
    /// SVG text (default).
    Svg,
    /// PNG images, rasterised with an embedded font.
    Png,
}

/// `--boundary`.
#[derive(Debug, Clone, Copy, ValueEnum, PartialEq, Eq)]
pub enum BoundaryArg {
    /// Cut at minima (rowing: the catch).
    Min,
    /// Cut at maxima (e.g. heel strike as the most forward heel position).
    Max,
}

/// The arguments of `c3dcut cut`.
#[derive(Debug, Args)]
pub struct CutArgs {
    /// C3D files to cut, or folders to search for them (`.c3d` in any case, recursively,
    /// leaving out the `<stem>_phases` folders this command writes).
    #[arg(required = true, value_name = "DIR_OR_FILES")]
    pub files: Vec<PathBuf>,
    /// The moving marker (case and a `Subject:` prefix are forgiven; a name that matches
    /// several labels, two subjects' or one held twice, is an error listing their positions).
    #[arg(long, short = 'm', value_name = "LABEL")]
    pub marker: Option<String>,
    /// The reference marker, e.g. on the ergometer post.
    #[arg(long, short = 'r', value_name = "LABEL")]
    pub reference: Option<String>,
    /// Cut at the file's own events with this label (header events and the EVENT group; case
    /// ignored) instead of a signal: phase k runs from event k to event k+1 inclusive.
    /// --marker is then optional; with it, the report gives the signal's statistics too.
    #[arg(long, value_name = "LABEL", conflicts_with_all = ["method", "lowpass", "min_phase", "hysteresis", "max_gap"])]
    pub at_events: Option<String>,
    /// With --at-events: only events of this context (e.g. Left; case ignored).
    #[arg(long, value_name = "C", requires = "at_events")]
    pub context: Option<String>,
    /// What to segment: distance, planar:xy|xz|yz, x|y|z, speed, analog:CHANNEL.
    #[arg(long, default_value = "distance", value_name = "SIGNAL", value_parser = parse_signal)]
    pub signal: SignalSpec,
    /// The detector.
    #[arg(long, value_enum, default_value = "robust")]
    pub method: MethodArg,
    /// Cut at minima or maxima.
    #[arg(long, value_enum, default_value = "min")]
    pub boundary: BoundaryArg,
    /// Robust: low-pass the signal at this cutoff (Hz) before detection; boundaries are then
    /// refined on the raw signal.
    #[arg(long, value_name = "HZ")]
    pub lowpass: Option<f64>,
    /// Robust: the shortest phase, in seconds (default: half the local period).
    #[arg(long, value_name = "S")]
    pub min_phase: Option<f64>,
    /// Robust: hysteresis half-band as a fraction of the local range (default 0.05).
    #[arg(long, value_name = "F")]
    pub hysteresis: Option<f64>,
    /// Robust: gaps up to this long (seconds) are interpolated for detection (default 0.25).
    #[arg(long, value_name = "S")]
    pub max_gap: Option<f64>,
    /// Cut only frames A..B (numbered as in the file, inclusive; `A..` or `..B` leave that end
    /// open), as for `crop`: the same phases as cropping to A..B first, then cutting.
    #[arg(long, short = 'f', value_name = "A..B", value_parser = parse_range)]
    pub frames: Option<FrameRange>,
    /// Folder for the phase files (default: `<file stem>_phases` beside each input).
    #[arg(long, short = 'o', value_name = "DIR")]
    pub out_dir: Option<PathBuf>,
    /// Report only; write no phase files.
    #[arg(long)]
    pub no_files: bool,
    /// Also write each phase's markers as OpenSim's TRC file, `<stem>_phaseNN.trc` beside
    /// its phase file (as `export --trc` writes them).
    #[arg(long, conflicts_with = "no_files")]
    pub trc: bool,
    /// Also write each phase's force plates as OpenSim's MOT file, `<stem>_phaseNN.mot`
    /// beside its phase file (as `export --mot` writes them); a file with no plates is an
    /// error.
    #[arg(long, conflicts_with = "no_files")]
    pub mot: bool,
    /// Write no file for a flagged phase (a rest, a long phase, a gap); it stays in the report.
    #[arg(long)]
    pub skip_flagged: bool,
    /// Overwrite existing phase files, plots and CSV files.
    #[arg(long)]
    pub force: bool,
    /// Draw the signal, the session (each phase's duration and max) and the normalised
    /// phases: this file for one input, SVG or PNG by its extension (`.svg`, `.png`); for
    /// several inputs, an existing folder or a path ending in `/`, this folder (created if
    /// missing), with one `<stem>.svg` per file (`--plot-format png` for PNGs). Missing
    /// parent folders are created.
    #[arg(long, value_name = "FILE.svg|FILE.png|DIR")]
    pub plot: Option<PathBuf>,
    /// The format of the plots written into a --plot folder (a --plot file's extension
    /// chooses its own).
    #[arg(long, value_enum, value_name = "FORMAT", requires = "plot")]
    pub plot_format: Option<PlotFormatArg>,
    /// Write every phase's time-normalised curve (0–100 %, 101 points) as CSV: one row per
    /// phase and percent, with the mean and SD curves.
    #[arg(long, value_name = "FILE.csv")]
    pub curves: Option<PathBuf>,
    /// Write one CSV row per phase of every file (file, phase, frames, duration, max, min,
    /// mean, rate, rms_from_mean, outlier, flags).
    #[arg(long, value_name = "FILE.csv")]
    pub summary: Option<PathBuf>,
    /// Worker threads (default: all cores): files are cut, and each file's phase files
    /// written, on that many at once. The output is the same for any N.
    #[arg(long, short = 'j', value_name = "N", value_parser = clap::value_parser!(u16).range(1..))]
    pub jobs: Option<u16>,
    /// The output format (`--json`, `--csv`).
    #[command(flatten)]
    pub format: FormatArgs,
}

/// `--from`: where gait events come from.
#[derive(Debug, Clone, Copy, ValueEnum, PartialEq, Eq)]
pub enum FromArg {
    /// The plates where a foot struck one, the markers elsewhere (default).
    Auto,
    /// The force plates only.
    Plates,
    /// The foot markers only.
    Markers,
}

/// The arguments of `c3dcut events`.
#[derive(Debug, Args)]
pub struct EventsArgs {
    /// The C3D file.
    #[arg(value_name = "FILE")]
    pub file: PathBuf,
    /// Write a copy of FILE with the events added (never FILE itself: see --in-place).
    #[arg(long, short = 'o', value_name = "OUT", conflicts_with = "in_place")]
    pub output: Option<PathBuf>,
    /// Write the events into FILE itself, through a temporary file and a rename.
    #[arg(long)]
    pub in_place: bool,
    /// Overwrite OUT if it exists.
    #[arg(long)]
    pub force: bool,
    /// Remove the file's events of the labels written first (EVENT group, any context, case
    /// ignored; and header events labelled with the label's first four characters).
    #[arg(long)]
    pub replace: bool,
    /// Print JSON: {"file", "events": [{"label", "context", "time_s", "frame", "detector",
    /// "plate"}], "warnings"}.
    #[arg(long)]
    pub json: bool,
    /// Gait: where the events come from.
    #[arg(long, value_enum, value_name = "SOURCE", conflicts_with = "marker")]
    pub from: Option<FromArg>,
    /// Gait: the plate force (N) a contact starts and ends at (default 20).
    #[arg(long, value_name = "N", conflicts_with = "marker")]
    pub threshold: Option<f64>,
    /// Gait: the heel markers, `L=LHEE,R=RHEE`.
    #[arg(long, value_name = "L=A,R=B", value_parser = parse_sides, conflicts_with = "marker")]
    pub heel: Option<[String; 2]>,
    /// Gait: the toe markers, `L=LTOE,R=RTOE`.
    #[arg(long, value_name = "L=A,R=B", value_parser = parse_sides, conflicts_with = "marker")]
    pub toe: Option<[String; 2]>,
    /// Gait: the pelvis marker, or several to average (`LPSI,RPSI`).
    #[arg(
        long,
        value_delimiter = ',',
        value_name = "A[,B]",
        conflicts_with = "marker"
    )]
    pub pelvis: Vec<String>,
    /// Any movement: the moving marker, as for `cut` (needs --label).
    #[arg(long, short = 'm', value_name = "LABEL", requires = "label")]
    pub marker: Option<String>,
    /// Any movement: the reference marker.
    #[arg(long, short = 'r', value_name = "LABEL", requires = "marker")]
    pub reference: Option<String>,
    /// Any movement: the label of the boundary events (e.g. Catch).
    #[arg(long, value_name = "LABEL", requires = "marker")]
    pub label: Option<String>,
    /// Any movement: the label of each phase's opposite extreme (e.g. Finish).
    #[arg(long, value_name = "LABEL", requires = "label")]
    pub finish: Option<String>,
    /// Any movement: what to segment, as for `cut` (default distance).
    #[arg(long, value_name = "SIGNAL", value_parser = parse_signal, requires = "marker")]
    pub signal: Option<SignalSpec>,
    /// Any movement: the detector, as for `cut` (default robust).
    #[arg(long, value_enum, requires = "marker")]
    pub method: Option<MethodArg>,
    /// Any movement: cut at minima or maxima (default min).
    #[arg(long, value_enum, requires = "marker")]
    pub boundary: Option<BoundaryArg>,
    /// Any movement, robust: low-pass cutoff (Hz), as for `cut`.
    #[arg(long, value_name = "HZ", requires = "marker")]
    pub lowpass: Option<f64>,
    /// Any movement, robust: the shortest phase (s).
    #[arg(long, value_name = "S", requires = "marker")]
    pub min_phase: Option<f64>,
    /// Any movement, robust: the hysteresis half-band (fraction of the local range).
    #[arg(long, value_name = "F", requires = "marker")]
    pub hysteresis: Option<f64>,
    /// Any movement, robust: the longest gap interpolated for detection (s).
    #[arg(long, value_name = "S", requires = "marker")]
    pub max_gap: Option<f64>,
    /// Detect only in frames A..B (numbered as in the file, inclusive; open ends allowed).
    #[arg(long, short = 'f', value_name = "A..B", value_parser = parse_range)]
    pub frames: Option<FrameRange>,
}

/// Parses `L=A,R=B` (either order, case of `L`/`R` ignored) into `[A, B]`.
fn parse_sides(s: &str) -> Result<[String; 2], String> {
    let mut sides: [Option<String>; 2] = [None, None];
    for part in s.split(',') {
        let (side, name) = part
            .split_once('=')
            .ok_or_else(|| format!("expected L=A,R=B, got {s:?}"))?;
        let k = match side.trim().to_ascii_uppercase().as_str() {
            "L" => 0,
            "R" => 1,
            other => return Err(format!("{other:?} is not a side: expected L=A,R=B")),
        };
        let name = name.trim();
        if name.is_empty() {
            return Err(format!("no marker named for {} in {s:?}", side.trim()));
        }
        sides[k] = Some(name.to_string());
    }
    match sides {
        [Some(l), Some(r)] => Ok([l, r]),
        _ => Err(format!("expected both sides, L=A,R=B, got {s:?}")),
    }
}

/// Where an output file goes, and whether it may replace one.
#[derive(Debug, Args)]
pub struct OutputArgs {
    /// The output file (`-` writes to stdout).
    #[arg(long, short = 'o', value_name = "OUT")]
    pub output: PathBuf,
    /// Overwrite OUT if it exists.
    #[arg(long)]
    pub force: bool,
}

/// The arguments of `c3dcut crop`.
#[derive(Debug, Args)]
pub struct CropArgs {
    /// The C3D file.
    #[arg(value_name = "FILE")]
    pub file: PathBuf,
    /// The frames to keep, `A..B` inclusive (`A..` or `..B` leave that end open).
    #[arg(long, short = 'f', value_name = "A..B", value_parser = parse_range)]
    pub frames: FrameRange,
    /// Where the output goes (`-o`, `--force`).
    #[command(flatten)]
    pub out: OutputArgs,
}

/// An inclusive frame range with open ends.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct FrameRange {
    /// The first frame (inclusive); `None` is the file's first.
    pub first: Option<u32>,
    /// The last frame (inclusive); `None` is the file's last.
    pub last: Option<u32>,
}

fn parse_range(s: &str) -> Result<FrameRange, String> {
    let (a, b) = s
        .split_once("..")
        .ok_or_else(|| format!("expected A..B, got {s:?}"))?;
    let num = |t: &str| -> Result<Option<u32>, String> {
        let t = t.trim().trim_start_matches('=');
        if t.is_empty() {
            Ok(None)
        } else {
            t.parse()
                .map(Some)
                .map_err(|_| format!("{t:?} is not a frame number"))
        }
    };
    let r = FrameRange {
        first: num(a)?,
        last: num(b)?,
    };
    if let (Some(a), Some(b)) = (r.first, r.last) {
        if a > b {
            return Err(format!("the range {a}..{b} is empty"));
        }
    }
    Ok(r)
}

pub use c3d_cut::SignalSpec;

/// Parses `--signal` as [`SignalSpec`]'s `FromStr` does: the names in any case; an analog
/// channel's label keeps its case.
fn parse_signal(s: &str) -> Result<SignalSpec, String> {
    s.parse()
}

/// `--processor`.
#[derive(Debug, Clone, Copy, ValueEnum)]
pub enum ProcessorArg {
    /// Little-endian IEEE (PC).
    Intel,
    /// VAX F-float (DEC).
    Dec,
    /// Big-endian IEEE (SGI/MIPS).
    Mips,
}

/// `--storage`.
#[derive(Debug, Clone, Copy, ValueEnum)]
pub enum StorageArg {
    /// 16-bit integers times POINT:SCALE.
    Int16,
    /// 32-bit floats.
    Float32,
}

/// The arguments of `c3dcut convert`.
#[derive(Debug, Args)]
pub struct ConvertArgs {
    /// The C3D file.
    #[arg(value_name = "FILE")]
    pub file: PathBuf,
    /// The processor encoding to write.
    #[arg(long, value_enum)]
    pub processor: Option<ProcessorArg>,
    /// The storage to write.
    #[arg(long, value_enum)]
    pub storage: Option<StorageArg>,
    /// Where the output goes (`-o`, `--force`).
    #[command(flatten)]
    pub out: OutputArgs,
}

#[cfg(test)]
mod tests {
    use super::*;
    use clap::CommandFactory;

    #[test]
    fn verify_cli() {
        Cli::command().debug_assert();
    }

    #[test]
    fn ranges_parse_with_open_ends() {
        assert_eq!(
            parse_range("10..20"),
            Ok(FrameRange {
                first: Some(10),
                last: Some(20)
            })
        );
        assert_eq!(
            parse_range("10.."),
            Ok(FrameRange {
                first: Some(10),
                last: None
            })
        );
        assert_eq!(
            parse_range("..=20"),
            Ok(FrameRange {
                first: None,
                last: Some(20)
            })
        );
        assert!(parse_range("20..10").is_err());
        assert!(parse_range("ten").is_err());
    }

    #[test]
    fn the_events_help_lists_the_names_the_detector_tries() {
        use c3d_cut::events::detect::{HEEL_NAMES, PELVIS_NAMES, PELVIS_PAIRS, TOE_NAMES};
        let pairs = PELVIS_PAIRS.map(|[l, r]| format!("{l}+{r}"));
        let names = HEEL_NAMES.iter().chain(&TOE_NAMES).chain(&PELVIS_NAMES);
        for name in names.map(|n| n.to_string()).chain(pairs) {
            assert!(EVENTS_AFTER_HELP.contains(&name), "{name}");
        }
    }

    #[test]
    fn sides_parse_in_either_order() {
        let want = ["LCAL".to_string(), "RCAL".to_string()];
        assert_eq!(parse_sides("L=LCAL,R=RCAL"), Ok(want.clone()));
        assert_eq!(parse_sides("r=RCAL, l=LCAL"), Ok(want));
        assert!(parse_sides("L=LCAL").is_err());
        assert!(parse_sides("LCAL,RCAL").is_err());
        assert!(parse_sides("X=A,R=B").is_err());
    }

    #[test]
    fn a_bad_signal_is_a_usage_error() {
        let e = Cli::try_parse_from(["c3dcut", "cut", "a.c3d", "--signal", "nope"]).unwrap_err();
        assert_eq!(e.kind(), clap::error::ErrorKind::ValueValidation);
        assert_eq!(e.exit_code(), 2);
    }
}
