//! # paperpath-ipc: the IPC-2008 PARC printer domains as fixtures
//!
//! Reads the public temporal PDDL domains of the IPC-2008 *PARC printer*
//! benchmark (Rong Zhou's compilation of PARC's modular printers: `upp`, the
//! four- and two-engine `eTipp`) and their problems, and turns a domain into
//! a [`topology::FixtureSpec`] and a problem into a [`scenario::Scenario`].
//! No I/O: functions take the file text and return data ([`import_domain`],
//! [`import_problem`], [`FixtureImport::to_ron`], [`ScenarioImport::to_ron`]).
//!
//! The reader is a real s-expression parser ([`sexpr`]; `;` comments, nested
//! lists, positions in errors); PDDL names (predicates, constants, keywords)
//! compare case-insensitively. The importer relies on the domains'
//! vocabulary: `Location`, `Available`, `Sideup`, `Hasimage`, `Imagecolor`,
//! `Notprintedwith`, `Stackedin`, `Prevsheet`, `Sheetsize`, and the per-sheet
//! link facts `Timepoint`/`Hasallrsrcs`.
//!
//! ## Mapping
//!
//! | PDDL | fixture |
//! |---|---|
//! | action group `X-0`, `X-1`, ... (one physical operation) | one lane |
//! | component: group name before its first `-` (`ColorContainer`, `hw1`) | one module (id = component) |
//! | location `A` the sheet leaves, location `B` it reaches | lane `from: A`, `to: B` (locations are port names) |
//! | entry no action produces (`Some_Feeder_Tray`) | feeder lane without `from`; module `Feeder` |
//! | feeding with `(Sideup ?sheet S)` | the feeder's `presents: S` (PDDL `Front`/`Back` are our sides: engines image the `Sideup` side, as ours image the side facing them) |
//! | `Stackedin ?sheet TRAY` | output lane without `to`; module `Output` (its other lanes pass sheets on, `upp`'s `Finisher1-PassThrough`); the job's `output` |
//! | a problem's `Sideup` goals, one side for every sheet stacked in a tray | that output's `facing` ([`FixtureImport::set_facing`]) |
//! | `Hasimage` effect with `Imagecolor` `Color` / `Black` | module `MarkingEngine`, ink `Colour` if any lane prints colour, else `Mono` |
//! | `Sideup ?sheet ?a` deleted, `Sideup ?sheet ?b` added | lane `inverts` (in any module); module `Inverter` (`dwell_ms` 0) if every lane flips and none prints or stacks |
//! | lanes sharing an entry / an exit / both | `Director` `OffRamp` / `OnRamp` / `Cross` (`switch_time_ms` 0) |
//! | one lane, or lanes sharing no port | `Nip` |
//! | time from leaving `A` to reaching `B` | `transit_ms` = ticks × `tick_ms`; `length_mm` = `transit_ms` × 1 m/s |
//! | longest hold of a unary resource (`Available`) | `min_spacing_ms` (a feeder's also `feed_interval_ms`) |
//! | the unary resource the operation shares with the most others (ties: longest hold) | lane `resource`, its PDDL name |
//! | hold of the resources taken when imaging starts (the drum) | `image_time_ms` |
//! | process speed | length / transit = the nominal 1 m/s |
//!
//! The parts of a group are chained by per-sheet facts (`Timepoint ?sheet
//! X-T1` at the end of one part, `Hasallrsrcs ?sheet X` at the start of
//! another); every part starts as soon as what it needs from earlier parts
//! holds, and all times are measured from the start of the part that takes
//! the sheet off its entry. A resource is held from the effect
//! `(not (Available R))` to the effect `(Available R)` of the part releasing
//! it; in `upp`, `ColorContainer-ToIME-Letter-0` takes the roller for the
//! 8000-tick move and `-1`, started with it, frees it after 9999 ticks: the
//! lane's next sheet may enter 9999 ticks after the previous one.
//! Operations with the same component, ends, timing and inversion are one
//! lane (an engine's `Simplex` colour and `SimplexMono` black actions).
//!
//! ## Import choices
//!
//! - **Tick** ([`DEFAULT_TICK_MS`] = 0.1 ms). The files state no unit. At
//!   0.1 ms the exit-nip holds (2158–2458 ticks in `upp`, 2259 in the
//!   two-engine `eTipp`), which last while a Letter sheet (279.4 mm) passes
//!   the nip, give paper speeds of 1.1–1.3 m/s, the range of the PARC
//!   hypermodular paper path (Hindi et al.'s examples run at 0.25–1 m/s);
//!   the drum holds give 0.4–3 s per image (20–150 pages per minute per
//!   engine), and durations like 2999, 9999 read as 0.3 s and 1 s less one
//!   tick (the planner of Ruml et al., JAIR 2011, converts times to integers
//!   of a chosen precision). A 1 ms tick would mean 0.12 m/s and 2–15 ppm, a
//!   0.01 ms tick 12 m/s: neither is a production printer.
//! - **Lengths**: `length_mm` = `transit_ms` × [`NOMINAL_SPEED_MPS`] (1 m/s
//!   = 1 mm/ms); no drawing geometry (`path: None`).
//! - **Nips**: synthetic, the fewest equally spaced ones with no gap over a
//!   third of a Letter sheet ([`LETTER_THIRD_MM`]), at segment centres (so
//!   the gap across a port is no longer either), each with
//!   [`NIP_A_MAX_MPS2`] = 100 m/s² and [`NIP_V_MAX_MPS`] = 2 m/s. The
//!   domains have no acceleration: a feed action delivers the sheet in its
//!   fixed time. A sheet fed from rest at 100 m/s² reaches the nominal 1 m/s
//!   in 10 ms over 5 mm and so arrives 5 ms (50 ticks) after the domain's
//!   time; at 10 m/s² it would be 50 ms late, more than the difference
//!   between the domains' feed actions (500 and 899 ticks).
//! - **Sheet size**: the domain's one `size_t` constant (`Letter`).
//!
//! ## What is lost (each import lists its own cases in `notes` and in the
//! fixture's description)
//!
//! - Exclusions over a second resource: a lane names one `resource`, but a
//!   PDDL operation may hold several (`im1-MoveUpper` takes the feed gate
//!   and the top nip; the `eTipp` `fMove` lanes an input and an output
//!   roller). Two lanes sharing a resource exclude each other only if both
//!   name it (or another they share); the pairs that no longer do are
//!   listed.
//! - When a lane takes its resource and how long it holds it: PDDL takes
//!   each at a fixed time after the sheet enters and holds it for a fixed
//!   time, often past the lane's end (the exit nip while the tail passes);
//!   the lane has one `min_spacing_ms`, its longest hold.
//! - Waiting: PDDL lets a sheet wait between the parts of a group (for the
//!   exit nip of `Down-MoveBottom`, the merge nips of the `eTipp` highway);
//!   the lane has the earliest (shortest) transit only.
//! - Dead ends no sheet can leave (`Finisher2-PassThrough` to
//!   `Finisher2_Exit`) and what only they lead to.
//! - The side up in a tray when no imported problem sets it: the domains
//!   put no `Sideup` condition on stacking, so a domain alone leaves every
//!   output's `facing` free (`upp`'s `Finisher2`, which no instance uses).
//! - `initialize` and other actions that move no sheet; `Notprintedwith`
//!   goals (implied: each side gets exactly its image). In PDDL every pass
//!   through an engine prints (no engine action lets a sheet through
//!   blank), while a marking-engine lane here may be crossed without a mark.
//! - The stacking order: `Prevsheet` lets a sheet start stacking only once
//!   the previous one is in the tray (a whole stacking action apart).
//!
//! ## Plans over the domain's own actions
//!
//! What the fixture loses, a planner can get back from the domain text:
//! [`action_table`] recomputes the importer's lanes with the action groups
//! each one stands for, every part timed, and the exact intervals of every
//! resource a lane holds, plus the stacking order as a pseudo-resource
//! ([`ActionTable::lane_holds`], [`actions::ORDER_RESOURCE`]); `paperpath
//! plan` hands them to the planner for imported scenarios, with the rule
//! that every engine pass prints. [`write_plan`] turns the planned routes
//! and lane entry times into a PDDL2.1 plan over the domain's actions,
//! `initialize` and every release part included, each part `epsilon` after
//! what it depends on ([`pddl_plan`]); VAL accepts it against the original
//! domain and problem (`tests/ipc_val.rs`).

pub mod actions;
mod bind;
pub mod domain;
pub mod effects;
pub mod error;
pub mod import;
pub mod jobs;
pub mod machine;
mod module;
pub mod pddl_plan;
pub mod problem;
mod resources;
pub mod sexpr;
#[cfg(test)]
mod testdata;

pub use actions::{ActionTable, action_table};
pub use error::{ErrorKind, ImportError, Pos};
pub use import::{FixtureImport, import_domain};
pub use jobs::{ScenarioImport, import_problem};
pub use pddl_plan::{PddlPlan, SheetRun, Step, write_plan};

/// Default length of one PDDL time unit, ms (see the crate docs for why).
pub const DEFAULT_TICK_MS: f64 = 0.1;
/// Nominal sheet speed that turns transit times into lengths, m/s (= mm/ms).
pub const NOMINAL_SPEED_MPS: f64 = 1.0;
/// Peak acceleration of the synthetic nips, m/s² (high: the domains'
/// durations assume none; see the crate docs).
pub const NIP_A_MAX_MPS2: f64 = 100.0;
/// Peak speed of the synthetic nips, m/s.
pub const NIP_V_MAX_MPS: f64 = 2.0;
/// Longest gap between synthetic nips: a third of a Letter sheet, mm.
pub const LETTER_THIRD_MM: f64 = 279.4 / 3.0;

/// Import options.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Options {
    /// Length of one PDDL time unit, ms (> 0).
    pub tick_ms: f64,
}

impl Default for Options {
    fn default() -> Self {
        Options {
            tick_ms: DEFAULT_TICK_MS,
        }
    }
}

fn header(
    kind: &str,
    source: &str,
    tick_ms: f64,
    notes: &[String],
    extra: &[String],
) -> Vec<String> {
    let mut lines = vec![
        format!("{kind} imported by `paperpath import-ipc` from {source}"),
        format!("(IPC-2008 PARC printer, temporal track), {tick_ms} ms per PDDL time unit."),
    ];
    lines.extend(extra.iter().cloned());
    if !notes.is_empty() {
        lines.push(String::new());
        lines.push("Not represented:".into());
        lines.extend(notes.iter().map(|n| format!("- {n}")));
    }
    lines
}

impl FixtureImport {
    /// The fixture as RON, headed by comments naming `source` (a file name)
    /// and listing what the import left out.
    pub fn to_ron(&self, source: &str) -> Result<String, String> {
        let faced: Vec<String> = self
            .fixture
            .modules
            .iter()
            .filter_map(|m| match m.kind {
                topology::ModuleKind::Output {
                    facing: Some(side), ..
                } => Some(format!("`{}` {side:?} up", m.id)),
                _ => None,
            })
            .collect();
        let extra = if faced.is_empty() {
            Vec::new()
        } else {
            vec![format!(
                "Output facing from the problems' `Sideup` goals: {}.",
                faced.join(", ")
            )]
        };
        let lines = header("Fixture", source, self.tick_ms, &self.notes, &extra);
        let refs: Vec<&str> = lines.iter().map(String::as_str).collect();
        scenario::to_ron(&self.fixture, &refs).map_err(|e| e.to_string())
    }
}

impl ScenarioImport {
    /// The scenario as RON, headed by comments naming `source` (a file name).
    pub fn to_ron(&self, source: &str) -> Result<String, String> {
        let tick = self
            .scenario
            .ipc
            .as_ref()
            .map_or(DEFAULT_TICK_MS, |o| o.tick_ms);
        let lines = header("Scenario", source, tick, &self.notes, &[]);
        let refs: Vec<&str> = lines.iter().map(String::as_str).collect();
        scenario::to_ron(&self.scenario, &refs).map_err(|e| e.to_string())
    }
}
