#!/usr/bin/env bash
# A bounded, reproducible fuzzing session for CI, run by .ci/run when cargo-fuzz and a nightly toolchain are
# installed (nothing is downloaded for it). Every input ever found is replayed on stable by
# crates/c3d/tests/in_memory/fuzz_replay.rs in any case.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
if ! cargo +nightly fuzz --version >/dev/null 2>&1; then
    echo "fuzz: cargo +nightly fuzz is not installed here; skipping the fuzzing session"
    exit 0
fi
# A fixed seed, a fixed number of runs (about 40 s here), and only the committed seeds as the
# starting corpus, in a fresh folder: each CI run explores much the same ground (libFuzzer is
# not bit-for-bit reproducible, so not exactly the same). Exploring
# further (a growing corpus, no seed, crashes minimised into tests/data/fuzz/regressions) is
# the developers' job: see fuzz/README.md. A crash is kept in fuzz/artifacts/parse/.
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cargo +nightly fuzz run -O parse "$work" tests/data/fuzz/seeds -- \
    -seed=1 -runs=400000 -dict=fuzz/c3d.dict -timeout=10 -rss_limit_mb=2048

