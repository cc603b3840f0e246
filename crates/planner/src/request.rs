//! What the planner is asked to do: sheets, their images and constraints.

use topology::{Mark, ModuleIx};

/// Identity of a sheet: its job and its position in the job (output order).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct SheetId {
    /// Job index, in submission order.
    pub job: usize,
    /// Page index within the job (0-based); sheets leave in this order.
    pub page: usize,
}

/// One sheet to plan.
#[derive(Clone, Debug, PartialEq)]
pub struct SheetRequest {
    /// Which sheet.
    pub id: SheetId,
    /// Images, in order (front first).
    pub marks: Vec<Mark>,
    /// Required feeder, if any.
    pub feeder: Option<ModuleIx>,
    /// Required output, if any.
    pub output: Option<ModuleIx>,
    /// Earliest feed time, ns.
    pub release_ns: u64,
    /// Sheet length along the path, m.
    pub length_m: f64,
    /// Sheets in this sheet's job (the output is released after the last).
    pub job_sheets: usize,
}

/// Options of the built-in planner.
#[derive(Clone, Debug, PartialEq)]
pub struct PlannerConfig {
    /// Minimum gap between consecutive sheets on every module, m.
    pub min_gap_m: f64,
    /// Plan only transfers that never move backwards (CAIF or forward).
    pub forward_only: bool,
    /// Candidate evaluations per sheet before falling back (the planning
    /// deadline, in work rather than wall-clock time, so plans are
    /// deterministic). 0 means no limit.
    pub max_evaluations: usize,
    /// Law per module, chosen by the caller from the scenario.
    pub laws: Vec<LawChoice>,
    /// Wall-clock deadline per sheet: a clock (ns) and the budget (ns). When
    /// the budget passes, the best candidate so far is taken; a cycle search
    /// (at the sheet that starts a cycled job) stops at the next placement,
    /// with the best cycle so far or none. Plans then depend on machine
    /// speed, so it is off (`None`) unless asked for.
    pub deadline: Option<(fn() -> u64, u64)>,
    /// Modules out of service: no route enters them.
    pub avoid: Vec<usize>,
    /// Rules of an imported (PDDL) machine: exact resource holds per lane,
    /// engines that always print. `None` for native fixtures.
    pub imported: Option<std::sync::Arc<crate::imported::ImportedRules>>,
    /// Plan a job whose sheets repeat on a cycle (modulo scheduling, see the
    /// crate docs) when it has the printer to itself.
    pub cycles: bool,
    /// Budget of the depth-first cycle search that tries periods shorter
    /// than the greedy placement's: slot visits (each fits every candidate
    /// of one slot) per slot order and period. 0: the greedy placement
    /// only. Counted in work, so plans stay deterministic.
    pub cycle_search: usize,
    /// Engine assignments searched after the cycle search (each slot's
    /// engines fixed, see `builtin/cycle/assign.rs`); 0: none. Counted,
    /// so plans stay deterministic.
    pub cycle_assignments: usize,
}

/// The law a module's transfers use.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum LawChoice {
    /// CAIF where feasible, else forward, else TOC.
    #[default]
    Auto,
    /// Time-optimal tracking (may move backwards).
    Toc,
    /// Constant-acceleration inflection-free.
    Caif,
    /// Two ramps, never backwards.
    Forward,
}

impl Default for PlannerConfig {
    fn default() -> Self {
        PlannerConfig {
            min_gap_m: 0.02,
            forward_only: true,
            max_evaluations: 0,
            laws: Vec::new(),
            deadline: None,
            avoid: Vec::new(),
            imported: None,
            cycles: true,
            cycle_search: 150,
            cycle_assignments: 12,
        }
    }
}

impl PlannerConfig {
    /// The law of module `m` (Auto if unspecified).
    pub fn law(&self, m: ModuleIx) -> LawChoice {
        self.laws.get(m).copied().unwrap_or_default()
    }
}
