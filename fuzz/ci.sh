#!/usr/bin/env bash
# A bounded fuzzing session for CI, run by .ci/run when cargo-fuzz and a nightly toolchain are
# installed (nothing is downloaded for it). Every input ever found is replayed on stable by
# tests/fuzz_replay.rs in any case.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
if ! cargo +nightly fuzz --version >/dev/null 2>&1; then
    echo "fuzz: cargo +nightly fuzz is not installed here; skipping the fuzzing session"
    exit 0
fi
mkdir -p fuzz/corpus/parse
cargo +nightly fuzz run -O parse fuzz/corpus/parse tests/data/fuzz/seeds -- \
    -max_total_time=60 -dict=fuzz/c3d.dict -timeout=10 -rss_limit_mb=2048
