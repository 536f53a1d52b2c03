//! The integration tests: one binary, a module per area.

mod util;

mod bounded;
mod cli;
mod corpus;
mod cut_events;
mod cut_lib;
mod edit;
mod encodings;
mod events_cli;
mod events_write;
mod forces_corpus;
mod forces_mutants;
mod gait_events;
mod golden;
mod import_cycles;
mod numbering;
mod opensim;
mod phases_corpus;
mod plot;
mod readme;
mod readme_examples;
mod roundtrip;
mod sample;
mod sessions;
mod sessions_cli;
mod truncation;
