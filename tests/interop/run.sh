#!/usr/bin/env bash
# Interoperability check: do ezc3d and py-c3d read our files as we say they are?
#
#   bash tests/interop/run.sh target/debug/c3dcut
#
# Installs the pinned readers into target/interop-venv (reused on later runs), writes synthetic
# files with `cargo run --example interop_files`, makes crops and conversions with the given
# c3dcut binary from the corpus ($C3D_CORPUS, default ../shared/c3d-corpus beside the repo) and
# runs check.py on all of them; check.py then converts every corpus file that ezc3d or py-c3d
# reads into the six encodings, crops it, and checks those too. Exit status 0 when every check
# passed. See README.md here.
set -euo pipefail

if [ $# -ne 1 ]; then
    echo "usage: $0 PATH/TO/c3dcut" >&2
    exit 2
fi
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
root="$(cd "$here/../.." && pwd)"
bin="$(cd "$(dirname "$1")" && pwd)/$(basename "$1")"
[ -x "$bin" ] || { echo "interop: $1 is not an executable" >&2; exit 2; }
corpus="${C3D_CORPUS:-$root/../shared/c3d-corpus}"
[ -d "$corpus" ] || { echo "interop: no corpus at $corpus (set C3D_CORPUS)" >&2; exit 2; }
corpus="$(cd "$corpus" && pwd)"

EZC3D_VERSION=1.7.2
PYC3D_VERSION=0.6.0

# --- the peer readers, in a virtual environment (or a --target directory without venv) -------
venv="$root/target/interop-venv"
pinned() {
    "$1" - <<EOF 2>/dev/null
import importlib.metadata as m, sys
sys.exit(0 if m.version("ezc3d") == "$EZC3D_VERSION" and m.version("c3d") == "$PYC3D_VERSION" else 1)
EOF
}
py=""
if [ -x "$venv/bin/python" ] && pinned "$venv/bin/python"; then
    py="$venv/bin/python"
elif python3 -m venv "$venv" >/dev/null 2>&1 || { rm -rf "$venv"; false; }; then
    "$venv/bin/python" -m pip install --quiet --disable-pip-version-check \
        "ezc3d==$EZC3D_VERSION" "c3d==$PYC3D_VERSION"
    py="$venv/bin/python"
else
    # No venv module: install into a plain directory and put it on PYTHONPATH.
    lib="$root/target/interop-pylib"
    export PYTHONPATH="$lib${PYTHONPATH:+:$PYTHONPATH}"
    if ! pinned python3; then
        python3 -m pip install --quiet --disable-pip-version-check --upgrade --target "$lib" \
            "ezc3d==$EZC3D_VERSION" "c3d==$PYC3D_VERSION"
    fi
    py=python3
fi
pinned "$py" || { echo "interop: ezc3d $EZC3D_VERSION / c3d $PYC3D_VERSION not importable" >&2; exit 1; }

# --- the files ---------------------------------------------------------------------------------
work="$(mktemp -d "${TMPDIR:-/tmp}/c3dcut-interop.XXXXXX")"
trap 'rm -rf "$work"' EXIT
(cd "$root" && cargo run --quiet --example interop_files -- "$work")

run_c3dcut() { "$bin" "$@" >/dev/null; }
# Crops and conversions of corpus files: expected values come from our own reader.
run_c3dcut crop "$corpus/c3dorg-s01-Eb015pi.c3d" --frames 100..200 -o "$work/crop-Eb015pi-100-200.c3d"
run_c3dcut convert "$corpus/c3dorg-s01-Eb015vr.c3d" --processor intel --storage float32 \
    -o "$work/conv-Eb015vr-intel-float32.c3d"
run_c3dcut convert "$corpus/c3dorg-s01-Eb015vr.c3d" --processor mips --storage int16 \
    -o "$work/conv-Eb015vr-mips-int16.c3d"
run_c3dcut convert "$corpus/c3dorg-s01-Eb015pi.c3d" --processor dec --storage float32 \
    -o "$work/conv-Eb015pi-dec-float32.c3d"
run_c3dcut crop "$corpus/c3dorg-s00-Vicon-pyCGM2_CGM24_Walking01.c3d" --frames 200..400 \
    -o "$work/crop-vicon-walking-200-400.c3d"
run_c3dcut convert "$corpus/c3dorg-s00-Vicon-pyCGM2_CGM24_Walking01.c3d" --processor dec \
    --storage int16 -o "$work/conv-vicon-walking-dec-int16.c3d"
# Crops and conversions of our synthetic files.
run_c3dcut convert "$work/labels2-300.c3d" --processor dec --storage int16 \
    -o "$work/conv-labels2-300-dec-int16.c3d"
# Expected values for this one are in expected.json, from the model.
run_c3dcut crop "$work/long-70000.c3d" --frames 1000..69000 -o "$work/long-70000-crop.c3d"

# Events written by `c3dcut events`: check.py compares each with its source through both
# readers (points and analog unchanged, the events read back). events-NAME.json names the
# source and lists the events written (from the --json output).
write_events() {
    local name="$1" source="$2"
    shift 2
    "$bin" events "$source" "$@" --json -o "$work/events-$name.c3d" >"$work/events-$name.out"
    "$py" -c 'import json, sys
doc = json.load(open(sys.argv[2]))
json.dump({"source": sys.argv[1], "events": doc["events"]}, sys.stdout)' \
        "$source" "$work/events-$name.out" >"$work/events-$name.json"
    rm "$work/events-$name.out"
}
write_events rowing "$root/samples/rowing.c3d" -m LFIN -r ERGO --label Stroke --finish Finish
write_events vicon-walking "$corpus/c3dorg-s00-Vicon-pyCGM2_CGM24_Walking01.c3d" \
    -m LHEE --signal z --label "Heel Low" --finish "Heel High"
# Gait events, from the plates and the markers, into files without events of their own.
write_events opensim-walking2 "$corpus/opensim-walking2.c3d"
write_events mac-gait "$corpus/btkdata-MAC_Gait.c3d"

# Then every corpus file a peer reader reads, in the six encodings and cropped (--corpus).
# numpy's thread pools only cost time on files this small.
export OMP_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1
"$py" "$here/check.py" --c3dcut "$bin" --corpus "$corpus" "$work"
