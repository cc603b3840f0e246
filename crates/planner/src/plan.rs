//! Plans and the planner interface.

use crate::request::SheetId;
use control::Law;
use topology::{ModuleIx, Route};

/// A lead-edge waypoint at a port of the route.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PortWaypoint {
    /// Absolute time, ns.
    pub t_ns: u64,
    /// Position along the route, m.
    pub s_m: f64,
    /// Speed, m/s.
    pub v: f64,
}

/// One single-module transfer of a plan (between two consecutive waypoints).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TransferCheck {
    /// Lane crossed by the lead edge.
    pub lane: usize,
    /// Law executing it.
    pub law: Law,
    /// Peak acceleration allowed (the weakest gripping nip), m/s².
    pub a_max: f64,
    /// Peak speed allowed, m/s.
    pub v_max: f64,
}

/// The plan of one sheet.
#[derive(Clone, Debug, PartialEq)]
pub struct SheetPlan {
    /// Which sheet.
    pub id: SheetId,
    /// Its route.
    pub route: Route,
    /// Its images in the order they are made (a permutation of the request's).
    pub marks: Vec<topology::Mark>,
    /// Engines that make them, in the same order.
    pub engines: Vec<ModuleIx>,
    /// Output module.
    pub output: ModuleIx,
    /// Waypoints at every port, from the feeder to the tray.
    pub waypoints: Vec<PortWaypoint>,
    /// One transfer per lane, between consecutive waypoints.
    pub transfers: Vec<TransferCheck>,
    /// Feed time, ns.
    pub feed_ns: u64,
    /// Arrival of the lead edge in the output tray, ns.
    pub done_ns: u64,
    /// Whether the candidate search was cut short (by `max_evaluations` or
    /// the deadline), keeping the best candidate found so far.
    pub fallback: bool,
    /// Candidate routes evaluated.
    pub evaluations: usize,
}

/// Why a sheet cannot be planned.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub enum PlanError {
    /// No route makes the sheet's images and reaches an allowed output.
    #[error("sheet {job}.{page}: no route makes its images and reaches an output ({why})")]
    NoRoute {
        /// Job index.
        job: usize,
        /// Page index.
        page: usize,
        /// Why, in words.
        why: String,
    },
}

/// A planner: plans sheets one at a time, online, against what it has
/// already committed to.
pub trait Planner {
    /// Plans (and commits) one sheet.
    fn plan(&mut self, request: &crate::request::SheetRequest) -> Result<SheetPlan, PlanError>;

    /// Re-plans every committed sheet not yet fed at `now_ns`, avoiding
    /// `failed` modules. Sheets already fed keep their plans; those whose
    /// remaining route crosses a failed module are reported unserved. (The
    /// built-in planner also keeps the plan of a sheet not yet fed when a
    /// later page of its job is fed already, so that page order holds.)
    fn replan(&mut self, now_ns: u64, failed: &[ModuleIx]) -> Replan;
}

/// Result of a re-plan.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Replan {
    /// New plans of the sheets re-planned.
    pub replanned: Vec<SheetPlan>,
    /// Sheets that cannot be served, with the reason.
    pub unserved: Vec<(SheetId, String)>,
}
