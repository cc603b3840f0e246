//! # paperpath-topology: the paper path as a typed graph
//!
//! A fixture ([`FixtureSpec`], what users write in RON) lists modules —
//! feeders, nips, directors, inverters, marking engines, outputs — each with
//! lanes between named ports, nips along the lanes and a drawing placement.
//! [`PaperPath::build`] validates it (dangling ports, unreachable outputs,
//! loops without exit, nip gaps longer than a sheet, unusable speeds,
//! duplicate ids) and builds the port graph that [`route`] searches.
//!
//! No I/O: the `scenario` crate reads files.

mod error;
mod geometry;
mod model;
pub mod parc;
pub mod route;
pub mod spec;
mod validate;

pub use error::{TopologyError, ValidationErrors};
pub use model::{
    Junction, Lane, LaneIx, Module, ModuleIx, Nip, PaperPath, Port, PortIx, PortKind, Sensor,
    ms_to_ns,
};
pub use route::{Mark, NipOnRoute, Route, RouteRequest};
pub use spec::*;
