//! From a loaded scenario to planner requests and configuration.

use planner::{LawChoice, PlannerConfig, SheetId, SheetRequest};
use scenario::{LawChoice as ScenarioLaw, LoadedScenario, Release};
use topology::ModuleKind;

/// One request per sheet of every job, in job and page order.
pub fn requests(s: &LoadedScenario) -> Vec<SheetRequest> {
    let path = &s.fixture.paper_path;
    let mut out = Vec::new();
    for (j, job) in s.scenario.jobs.iter().enumerate() {
        let sheets = job.sheets.expand();
        let length_m = path
            .sheet_size(&job.sheet_size)
            .map_or(0.2794, |z| z.length_mm * 1e-3);
        for (page, sheet) in sheets.iter().enumerate() {
            let marks = topology::Mark::sheet(sheet.front, sheet.back);
            let release_ms = match &job.release {
                Release::At { t_ms } => *t_ms,
                Release::Rate {
                    sheets_per_min,
                    start_ms,
                } => start_ms + page as f64 * 60_000.0 / sheets_per_min,
                Release::Times(times) => times.get(page).copied().unwrap_or(0.0),
            };
            out.push(SheetRequest {
                id: SheetId { job: j, page },
                marks,
                feeder: job.feeder.as_deref().and_then(|id| path.module(id)),
                output: job.output.as_deref().and_then(|id| path.module(id)),
                release_ns: topology::ms_to_ns(release_ms),
                length_m,
                job_sheets: sheets.len(),
            });
        }
    }
    out
}

fn now_ns() -> u64 {
    use std::sync::OnceLock;
    static START: OnceLock<std::time::Instant> = OnceLock::new();
    START
        .get_or_init(std::time::Instant::now)
        .elapsed()
        .as_nanos() as u64
}

/// The planner configuration of a scenario.
pub fn config(s: &LoadedScenario) -> PlannerConfig {
    let p = &s.scenario.planner;
    let laws = &s.scenario.control.laws;
    let map = |l: ScenarioLaw| match l {
        ScenarioLaw::Auto => LawChoice::Auto,
        ScenarioLaw::Toc => LawChoice::Toc,
        ScenarioLaw::Caif => LawChoice::Caif,
        ScenarioLaw::Forward => LawChoice::Forward,
    };
    let per_module = s
        .fixture
        .paper_path
        .modules
        .iter()
        .map(|m| {
            map(match m.kind {
                ModuleKind::Feeder { .. } => laws.feeder,
                ModuleKind::Nip => laws.nip,
                ModuleKind::Director { .. } => laws.director,
                ModuleKind::Inverter { .. } => laws.inverter,
                ModuleKind::MarkingEngine { .. } => laws.marking_engine,
                ModuleKind::Output { .. } => laws.output,
            })
        })
        .collect();
    PlannerConfig {
        min_gap_m: p.min_gap_mm * 1e-3,
        forward_only: p.forward_only,
        max_evaluations: p.max_evaluations as usize,
        laws: per_module,
        deadline: (p.deadline_us > 0)
            .then_some((now_ns as fn() -> u64, p.deadline_us.saturating_mul(1000))),
        imported: None,
        cycles: p.cycles,
        cycle_search: p.cycle_search as usize,
        cycle_assignments: p.cycle_assignments as usize,
        avoid: s
            .scenario
            .disturbances
            .failed_modules
            .iter()
            .filter_map(|id| s.fixture.paper_path.module(id))
            .collect(),
    }
}
