//! # paperpath-scenario: fixture and scenario files
//!
//! The only crate that reads RON. [`load()`] reads a fixture or a scenario,
//! applies `--set` [`Override`]s, deserialises with `deny_unknown_fields`,
//! validates (the fixture through `topology`, the scenario's jobs against
//! its fixture) and reports every problem with its file, line, column and
//! field path ([`LoadError`]); the binary renders them like a compiler.

mod check;
mod error;
mod fixture_ref;
mod load;
mod overrides;
mod parse;
pub mod spans;
pub mod spec;
mod study;
pub mod write;

pub use error::{ErrorKind, LoadError, Problem};
pub use load::{
    Document, LoadedFixture, LoadedScenario, load, load_scenario, load_str, position, problems_at,
    scenario_from_str,
};
pub use overrides::Override;
pub use spec::*;
pub use write::to_ron;
