//! The c3d crate's integration tests, corpus-free: files built here in every encoding
//! (`synthetic`), the writer's derived values (`writer_consistency`) and the write → parse →
//! write property (`model_props`). `cargo test -p c3d` runs them; the corpus tests live in the
//! workspace's root `tests/`.

mod convert;
mod model_props;
mod synthetic;
mod writer_consistency;
