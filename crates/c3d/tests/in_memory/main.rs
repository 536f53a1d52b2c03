//! The c3d crate's integration tests, corpus-free: files built here in every encoding
//! (`synthetic`), the writer's derived values (`writer_consistency`), the write → parse →
//! write property (`model_props`) and the replay of every committed fuzz input
//! (`fuzz_replay`, inputs in the workspace's `tests/data/fuzz/`). `cargo test -p c3d` runs
//! them; the corpus and CLI tests live in the workspace's root `tests/`.

mod convert;
mod forces;
mod fuzz_replay;
mod layers;
mod model_props;
mod synthetic;
mod writer_consistency;
