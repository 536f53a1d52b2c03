//! The integration tests: one binary, a module per area.

mod util;

mod cli;
mod corpus;
mod encodings;
mod roundtrip;
mod truncation;
