//! The report of `paperpath plan`: one JSON object (`--json`, fields in
//! README.md) and its human-readable form.

use crate::cmd_plan::Outcome;
use planner::{SheetPlan, SheetRequest};
use scenario::LoadedScenario;
use serde::Serialize;
use std::fmt::Write as _;

/// What a value that cannot be given reads in the human report.
const NONE: &str = "–";

#[derive(Serialize)]
pub struct Quantiles {
    pub p50: f64,
    pub p99: f64,
    pub max: f64,
    pub total: f64,
}

/// The sheet that took longest to plan.
#[derive(Serialize)]
pub struct SlowestJson {
    pub job: String,
    pub page: usize,
    pub planning_time_us: f64,
    /// Whether its time includes its job's cycle search (the job's first
    /// page on a cycle, planned when the job was looked ahead at).
    pub cycle_search: bool,
}

#[derive(Serialize)]
pub struct SheetJson {
    pub job: String,
    pub page: usize,
    pub route: Vec<String>,
    pub engines: Vec<String>,
    pub output: String,
    pub feed_s: f64,
    pub done_s: f64,
    pub waypoints: Vec<[f64; 3]>,
    pub law: Vec<&'static str>,
    pub fallback: bool,
}

#[derive(Serialize)]
pub struct CycleJson {
    pub job: String,
    pub sheets: usize,
    pub period_s: f64,
    pub ppm: f64,
    /// The job's first page planned on the cycle (0-based, as `per_sheet`'s
    /// `page`): 0, or where the job came to have the printer to itself.
    pub from_page: usize,
}

#[derive(Serialize)]
pub struct PlanJson {
    pub scenario: String,
    pub sheets: usize,
    pub unplanned: Vec<String>,
    /// When the last planned sheet reaches its tray; `None` (null) with
    /// none planned.
    pub makespan_s: Option<f64>,
    /// `makespan_s` in the PDDL's ticks, for IPC imports only (absent
    /// otherwise, null with no sheet planned).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub makespan_ticks: Option<Option<f64>>,
    /// `None` (null) where it cannot be measured: fewer than 2 sheets.
    pub throughput_ppm: Option<f64>,
    pub throughput_bound_ppm: f64,
    pub bound_limited_by: String,
    pub planning_time_us: Quantiles,
    /// `None` (null) with no sheet.
    pub slowest_sheet: Option<SlowestJson>,
    pub in_order: bool,
    pub violations: usize,
    pub violation_list: Vec<String>,
    pub fallbacks: usize,
    pub cycles: Vec<CycleJson>,
    pub utilization: Vec<UtilJson>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub pddl_plan: Option<PddlJson>,
    pub per_sheet: Vec<SheetJson>,
}

/// Steady-state share of time a scarce module holds a sheet.
#[derive(Serialize)]
pub struct UtilJson {
    pub module: String,
    pub busy: f64,
}

#[derive(Serialize)]
pub struct PddlJson {
    pub file: String,
    pub actions: usize,
    pub makespan_ticks: f64,
    pub max_lag_ticks: f64,
}

/// The report of `o`, the plan of `s`.
pub fn report(s: &LoadedScenario, o: &Outcome) -> PlanJson {
    let path = &s.fixture.paper_path;
    let ok = o.planned();
    // Named by job id (the planner knows jobs by index).
    let unplanned = o
        .plans
        .iter()
        .filter_map(|p| p.as_ref().err())
        .map(|planner::PlanError::NoRoute { job, page, why }| {
            let id = s.scenario.jobs.get(*job).map_or("?", |j| j.id.as_str());
            format!(
                "job '{id}' page {page}: no route makes its images and reaches an output ({why})"
            )
        })
        .collect();
    let cfg = &s.scenario.planner;
    // An imported machine shares lanes by its domain's rules (VAL checks them).
    let sharing = if s.scenario.ipc.is_some() {
        planner::verify::Sharing::Domain
    } else {
        planner::verify::Sharing::Fixture
    };
    // Only the planned sheets are checked: the others are `unplanned`, not
    // violations too.
    let asked: Vec<SheetRequest> = o
        .requests
        .iter()
        .zip(&o.plans)
        .filter(|(_, p)| p.is_ok())
        .map(|(r, _)| r.clone())
        .collect();
    // One reconstruction of every transfer: the violations and the stays
    // that the utilization measures.
    let audit = planner::verify::audit(
        path,
        &asked,
        &ok,
        cfg.min_gap_mm * 1e-3,
        cfg.forward_only,
        sharing,
    );
    let failed: Vec<usize> = s
        .scenario
        .disturbances
        .failed_modules
        .iter()
        .filter_map(|id| path.module(id))
        .collect();
    let bound = planner::throughput_bound(path, &o.requests, cfg.min_gap_mm * 1e-3, &failed);
    let makespan_s = ok.iter().map(|p| p.done_ns).max().map(|t| t as f64 * 1e-9);
    let name = |m: usize| path.modules[m].id.clone();
    let per_sheet = ok
        .iter()
        .map(|p| SheetJson {
            job: s.scenario.jobs[p.id.job].id.clone(),
            page: p.id.page,
            route: p
                .route
                .lanes
                .iter()
                .map(|&l| name(path.lanes[l].module))
                .collect(),
            engines: p.engines.iter().map(|&e| name(e)).collect(),
            output: name(p.output),
            feed_s: p.feed_ns as f64 * 1e-9,
            done_s: p.done_ns as f64 * 1e-9,
            waypoints: p
                .waypoints
                .iter()
                .map(|w| [w.t_ns as f64 * 1e-9, w.s_m, w.v])
                .collect(),
            law: p.transfers.iter().map(|t| t.law.name()).collect(),
            fallback: p.fallback,
        })
        .collect();
    PlanJson {
        scenario: s.scenario.name.clone(),
        sheets: ok.len(),
        unplanned,
        makespan_s,
        makespan_ticks: s
            .scenario
            .ipc
            .as_ref()
            .map(|i| makespan_s.map(|m| m * 1e3 / i.tick_ms)),
        throughput_ppm: steady_ppm(&ok),
        throughput_bound_ppm: bound.sheets_per_min,
        bound_limited_by: bound.limited_by,
        planning_time_us: quantiles(&o.times_us),
        slowest_sheet: slowest(s, o),
        in_order: !audit.violations.iter().any(|v| v.contains("output '")),
        violations: audit.violations.len(),
        violation_list: audit.violations.iter().take(20).cloned().collect(),
        fallbacks: ok.iter().filter(|p| p.fallback).count(),
        cycles: o
            .cycles
            .iter()
            .map(|&(job, sheets, period, from_page)| CycleJson {
                job: s
                    .scenario
                    .jobs
                    .get(job)
                    .map_or_else(|| job.to_string(), |j| j.id.clone()),
                sheets,
                period_s: period as f64 * 1e-9,
                ppm: sheets as f64 / (period as f64 * 1e-9) * 60.0,
                from_page,
            })
            .collect(),
        utilization: crate::plan_chart::utilization(s, &o.requests, &ok, &audit.stays)
            .into_iter()
            .map(|(module, busy)| UtilJson { module, busy })
            .collect(),
        pddl_plan: None,
        per_sheet,
    }
}

/// Sheets per minute leaving the outputs in steady state: over the middle
/// 80 % of arrivals (all of them for fewer than ten sheets); `None` for
/// fewer than two sheets (or all at once), which measure no rate.
pub fn steady_ppm(plans: &[SheetPlan]) -> Option<f64> {
    let mut done: Vec<u64> = plans.iter().map(|p| p.done_ns).collect();
    done.sort_unstable();
    let n = done.len();
    if n < 2 {
        return None;
    }
    let (a, b) = if n >= 10 {
        (n / 10, n - 1 - n / 10)
    } else {
        (0, n - 1)
    };
    let span = (done[b] - done[a]) as f64 * 1e-9;
    (span > 0.0).then(|| (b - a) as f64 / span * 60.0)
}

/// The request planned slowest, and whether that time includes its job's
/// cycle search: the search runs when the job's first sheet is planned, and
/// a cycle from mid-job is searched when its first page is.
fn slowest(s: &LoadedScenario, o: &Outcome) -> Option<SlowestJson> {
    let (i, &us) = o
        .times_us
        .iter()
        .enumerate()
        .max_by(|a, b| a.1.total_cmp(b.1))?;
    let id = o.requests.get(i)?.id;
    let cycle_search = o
        .cycles
        .iter()
        .any(|&(job, _, _, from)| job == id.job && (id.page == 0 || id.page == from));
    Some(SlowestJson {
        job: s
            .scenario
            .jobs
            .get(id.job)
            .map_or_else(|| id.job.to_string(), |j| j.id.clone()),
        page: id.page,
        planning_time_us: us,
        cycle_search,
    })
}

/// A duration given in µs, in the unit that reads best.
fn duration(us: f64) -> String {
    if us < 1e3 {
        format!("{us:.1} µs")
    } else if us < 1e6 {
        format!("{:.2} ms", us * 1e-3)
    } else {
        format!("{:.2} s", us * 1e-6)
    }
}

fn quantiles(xs: &[f64]) -> Quantiles {
    let mut v = xs.to_vec();
    v.sort_by(f64::total_cmp);
    let q = |p: f64| {
        v.get(((v.len() as f64 - 1.0) * p).round() as usize)
            .copied()
            .unwrap_or(0.0)
    };
    Quantiles {
        p50: q(0.5),
        p99: q(0.99),
        max: v.last().copied().unwrap_or(0.0),
        total: v.iter().sum(),
    }
}

/// The human-readable report.
pub fn human(s: &LoadedScenario, r: &PlanJson) -> String {
    let mut o = String::new();
    let _ = writeln!(
        o,
        "plan of '{}' on {}: {} sheets",
        r.scenario, s.fixture.origin, r.sheets
    );
    let _ = writeln!(
        o,
        "\n  {:<14} {:>6} {:<10} {:>10} {:>10} {:>8}",
        "job", "sheets", "output", "first (s)", "last (s)", "ppm"
    );
    for job in &s.scenario.jobs {
        let mine: Vec<&SheetJson> = r.per_sheet.iter().filter(|p| p.job == job.id).collect();
        let done = mine.iter().map(|p| p.done_s);
        let first = done.clone().reduce(f64::min);
        let last = done.reduce(f64::max);
        // A rate needs two sheets apart in time.
        let ppm = match (first, last) {
            (Some(a), Some(b)) if b > a => Some((mine.len() - 1) as f64 / (b - a) * 60.0),
            _ => None,
        };
        let (first, last, ppm) = match first {
            None => (NONE.into(), NONE.into(), NONE.into()),
            Some(first) => (
                format!("{first:.3}"),
                format!("{:.3}", last.unwrap_or(first)),
                ppm.map_or_else(|| "n/a".into(), |p| format!("{p:.1}")),
            ),
        };
        let output = mine.first().map_or(NONE, |p| p.output.as_str());
        let _ = writeln!(
            o,
            "  {:<14} {:>6} {:<10} {:>10} {:>10} {:>8}",
            job.id,
            mine.len(),
            output,
            first,
            last,
            ppm
        );
    }
    let _ = writeln!(
        o,
        "\n  makespan        {}",
        match r.makespan_s {
            None => format!("{NONE} (no sheet planned)"),
            Some(m) => format!(
                "{m:.3} s{}",
                r.makespan_ticks
                    .flatten()
                    .map(|t| format!(" ({t:.0} ticks)"))
                    .unwrap_or_default()
            ),
        }
    );
    let _ = writeln!(
        o,
        "  throughput      {}",
        match r.throughput_ppm {
            Some(ppm) => format!(
                "{ppm:.1} sheets/min (bound {:.1}, set by {}; {:.0} %)",
                r.throughput_bound_ppm,
                r.bound_limited_by,
                100.0 * ppm / r.throughput_bound_ppm.max(1e-9)
            ),
            None => format!(
                "n/a: fewer than 2 sheets planned (bound {:.1}, set by {})",
                r.throughput_bound_ppm, r.bound_limited_by
            ),
        }
    );
    for c in &r.cycles {
        let _ = writeln!(
            o,
            "  cycle           job '{}': {} sheets every {:.3} s ({:.1} sheets/min){}",
            c.job,
            c.sheets,
            c.period_s,
            c.ppm,
            match c.from_page {
                0 => String::new(),
                p => format!(", from page {p}"),
            }
        );
    }
    if !r.utilization.is_empty() {
        let busiest: Vec<String> = r
            .utilization
            .iter()
            .take(4)
            .map(|u| format!("{} {:.0} %", u.module, 100.0 * u.busy))
            .collect();
        let _ = writeln!(
            o,
            "  busiest         {} (steady state; --json: utilization)",
            busiest.join(", ")
        );
    }
    let slowest = r.slowest_sheet.as_ref().map_or_else(String::new, |w| {
        let search = if w.cycle_search {
            ", with its job's cycle search"
        } else {
            ""
        };
        format!(" (job '{}' page {}{search})", w.job, w.page)
    });
    let q = &r.planning_time_us;
    let _ = writeln!(
        o,
        "  planning time   p50 {}, p99 {}, max {} per sheet{slowest}",
        duration(q.p50),
        duration(q.p99),
        duration(q.max)
    );
    let _ = writeln!(
        o,
        "  in order        {}",
        if r.in_order { "yes" } else { "NO" }
    );
    if r.fallbacks > 0 {
        let _ = writeln!(
            o,
            "  fallbacks       {} (sheets whose search planner.max_evaluations or deadline_us cut short)",
            r.fallbacks
        );
    }
    let _ = writeln!(o, "  violations      {}", r.violations);
    for v in &r.violation_list {
        let _ = writeln!(o, "    {v}");
    }
    if let Some(p) = &r.pddl_plan {
        let _ = writeln!(
            o,
            "  pddl plan       {}: {} actions, makespan {:.3} ticks ({:.3} ticks behind the plan at most)",
            p.file, p.actions, p.makespan_ticks, p.max_lag_ticks
        );
    }
    o
}
