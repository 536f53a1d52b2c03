#!/usr/bin/env bash
# Whole-process timings: c3dcut's `cut`, `export` and `info` against `cp` of the same file and,
# where the interop venv exists, against ezc3d + numpy doing the same job
# (benches/ezc3d/jobs.py).
#
#   benches/compare.sh [ROUNDS]
#
# Builds the release binary and the big trial (examples/make_trial.rs: 65,000 frames of 90
# markers and 16 analog channels, 135 MB, 318 strokes) and the gait trial (`make_trial --gait`:
# an hour of treadmill walking at 200 Hz, 720,000 frames, 2 force plates at 1000 Hz, 253 MB)
# into target/bench/, then times each pair
# in rounds: one hyperfine run per round with the two commands one after the other (in
# alternating order), so both see the same machine; one warm-up round, then ROUNDS counted
# ones (default 11). It prints
# the median wall time of each command and the median of the per-round ratios (both ways), as
# a Markdown table (also in target/bench/results.md).
#
# Environment:
#   BASELINE=PATH   another c3dcut build (today's main, say): adds `cut` and `export` against it
#   VENV=DIR        the Python with ezc3d + numpy (default target/interop-venv, which
#                   tests/interop/run.sh creates); skipped when absent
#   EZC3D_ROUNDS=N  counted rounds for the slow ezc3d jobs (default 3)
#   ONLY=REGEX      time only the pairs whose name matches (e.g. ONLY=jobs)
#
# Output goes to target/bench/out (page cache warm: the inputs are read once first). Phase
# files and copies are removed before each timed command (hyperfine --prepare, not timed), so
# every run writes new files, as a first cut does. Needs hyperfine and python3.
set -euo pipefail
cd "$(dirname "$0")/.."

rounds=${1:-11}
ez_rounds=${EZC3D_ROUNDS:-3}
command -v hyperfine >/dev/null || {
    echo "compare: needs hyperfine (apt-get install hyperfine, or cargo install hyperfine)" >&2
    exit 2
}
command -v python3 >/dev/null || { echo "compare: needs python3" >&2; exit 2; }

cargo build --release --quiet --bin c3dcut --example make_trial
bin=$PWD/target/release/c3dcut
dir=$PWD/target/bench
out=$dir/out
mkdir -p "$out"
big=$dir/trial.c3d
small=$dir/trial1k.c3d
[ -f "$big" ] || target/release/examples/make_trial "$big"
[ -f "$small" ] || target/release/examples/make_trial "$small" 1000
# The same trial with 12 of its 16 channels described as two type-2 force plates.
plates=$dir/trial-plates.c3d
[ -f "$plates" ] || target/release/examples/make_trial --plates "$plates"
# An hour of treadmill walking at 200 Hz (720,000 frames, 2 plates) for `events`.
gait=$dir/gait.c3d
[ -f "$gait" ] || target/release/examples/make_trial --gait "$gait"
cat "$big" "$small" "$plates" "$gait" >/dev/null # into the page cache

cut_args="--marker HAND --reference POST --method paper"
times=$dir/times.tsv
: >"$times"

# pair NAME ROUNDS PREPARE A B: ROUNDS + 1 rounds of A and B (the first is a warm-up). The
# order alternates (A B, then B A), because the first command after the prepare step runs
# measurably slower (by about a quarter for millisecond commands).
pair() {
    local name=$1 n=$2 prep=$3 a=$4 b=$5 i
    if [ -n "${ONLY:-}" ] && ! grep -qE -- "$ONLY" <<<"$name"; then return; fi
    echo "compare: $name ($n rounds)" >&2
    for ((i = 0; i <= n; i++)); do
        if ((i % 2 == 0)); then
            hyperfine -N --runs 1 --warmup 0 --style none --prepare "$prep" \
                --export-json "$dir/round.json" "$a" "$b" >/dev/null
        else
            hyperfine -N --runs 1 --warmup 0 --style none --prepare "$prep" \
                --export-json "$dir/round.json" "$b" "$a" >/dev/null
        fi
        if ((i > 0)); then
            python3 - "$dir/round.json" "$name" "$((i % 2))" >>"$times" <<'EOF'
import json, sys
r = [x["times"][0] for x in json.load(open(sys.argv[1]))["results"]]
if sys.argv[3] == "1":
    r.reverse()
print(sys.argv[2], r[0], r[1], sep="\t")
EOF
        fi
    done
}

clean="rm -rf $out/phases $out/copy.c3d $out/points.csv $out/batch $out/forces.csv $out/analog.csv"

pair "cut --method paper (318 phase files) | cp" "$rounds" "$clean" \
    "$bin cut $big $cut_args -o $out/phases" "cp $big $out/copy.c3d"
pair "export (points CSV) | cp" "$rounds" "$clean" \
    "$bin export $big -o $out/points.csv" "cp $big $out/copy.c3d"
pair "info | cp" "$rounds" "$clean" "$bin info $big" "cp $big $out/copy.c3d"
# Each plate's force, moment, COP and free moment at every analog sample (650,000 rows of 24
# values) against the 16 scaled channels they come from (650,000 rows of 16).
pair "export --forces (2 plates) | export --analog" "$rounds" "$clean" \
    "$bin export $plates --forces -o $out/forces.csv" "$bin export $plates --analog -o $out/analog.csv"
# Gait events from the plates and the markers of an hour's walk (issue 23: under 1 s, median
# of 5).
pair "events --json, an hour at 200 Hz | cp" 5 "$clean" \
    "$bin events $gait --json" "cp $gait $out/copy.c3d"
# Milliseconds each, where one round is mostly noise: five times the rounds.
pair "info, 135 MB | info, 1,000 frames" "$((5 * rounds))" "$clean" "$bin info $big" "$bin info $small"

if [ -n "${BASELINE:-}" ]; then
    pair "cut --method paper | the same, BASELINE build" "$rounds" "$clean" \
        "$bin cut $big $cut_args -o $out/phases" "$BASELINE cut $big $cut_args -o $out/phases"
    pair "export (points CSV) | the same, BASELINE build" "$rounds" "$clean" \
        "$bin export $big -o $out/points.csv" "$BASELINE export $big -o $out/points.csv"
fi

venv=${VENV:-$PWD/target/interop-venv}
if [ -x "$venv/bin/python" ] && "$venv/bin/python" -c "import ezc3d, numpy" 2>/dev/null; then
    jobs="$venv/bin/python $PWD/benches/ezc3d/jobs.py"
    pair "cut --method paper | ezc3d + numpy" "$ez_rounds" "$clean" \
        "$bin cut $big $cut_args -o $out/phases" "$jobs cut $big HAND POST $out/phases"
    pair "export (points CSV) | ezc3d + numpy" "$ez_rounds" "$clean" \
        "$bin export $big -o $out/points.csv" "$jobs export $big $out/points.csv"
    pair "info | ezc3d" "$ez_rounds" "$clean" "$bin info $big" "$jobs info $big"
else
    echo "compare: no ezc3d + numpy at $venv (run tests/interop/run.sh); skipping those" >&2
fi

# Batches on every core, once `cut` has --jobs: 8 files (hard links to the trial).
if "$bin" cut --help | grep -q -- '--jobs'; then
    files=()
    for k in 1 2 3 4 5 6 7 8; do
        ln -f "$big" "$dir/batch$k.c3d"
        files+=("$dir/batch$k.c3d")
    done
    pair "cut --jobs 2, 8 files | cut --jobs 1" "$rounds" "$clean" \
        "$bin cut --jobs 2 ${files[*]} $cut_args -o $out/batch" \
        "$bin cut --jobs 1 ${files[*]} $cut_args -o $out/batch"
fi
eval "$clean"

python3 - "$times" >"$dir/results.md" <<'EOF'
import os, platform, statistics, sys
rows = {}
for line in open(sys.argv[1]):
    name, a, b = line.rstrip("\n").split("\t")
    rows.setdefault(name, []).append((float(a), float(b)))
cpu = next(
    (l.split(":", 1)[1].strip() for l in open("/proc/cpuinfo") if l.startswith("model name")), "?"
)
print(f"Machine: {cpu}, {os.cpu_count()} cores, {platform.system()} {platform.release()}")
print()
def t(s):
    return f"{s * 1000:.1f} ms" if s < 1 else f"{s:.2f} s"
print("| c3dcut | against | c3dcut | other | c3dcut / other | other / c3dcut | rounds |")
print("|---|---|---:|---:|---:|---:|---:|")
for name, pairs in rows.items():
    a, b = name.split(" | ")
    ta = statistics.median(p[0] for p in pairs)
    tb = statistics.median(p[1] for p in pairs)
    r = statistics.median(p[0] / p[1] for p in pairs)
    print(f"| {a} | {b} | {t(ta)} | {t(tb)} | {r:.2f} | {1 / r:.1f} | {len(pairs)} |")
EOF
cat "$dir/results.md"
