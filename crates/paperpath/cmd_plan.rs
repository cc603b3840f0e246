//! `paperpath plan`: route and schedule every sheet of a scenario.

use crate::error::CliError;
use clap::Args;
use planner::{BuiltinPlanner, ImportedRules, PlanError, SheetPlan, SheetRequest};
use scenario::{LoadedScenario, Override};
use serde::Serialize;
use std::fmt::Write as _;
use std::path::PathBuf;
use std::sync::Arc;
use std::time::Instant;

/// The scenario `plan` and `run` use when given none.
pub const DEFAULT_SCENARIO: &str = include_str!("../../scenarios/default.ron");

/// Flags of `paperpath plan`.
#[derive(Debug, Args)]
pub struct PlanArgs {
    /// Scenario file (RON); default: the embedded scenarios/default.ron.
    pub scenario: Option<PathBuf>,
    /// Override a field first: path.to.field=RON_VALUE (repeatable).
    #[arg(long = "set", value_name = "PATH=VALUE", value_parser = crate::cmd_check::parse_override)]
    pub set: Vec<Override>,
    /// Print one JSON object for scripts (fields in README.md; every
    /// sheet's route, engines and waypoints under `per_sheet`).
    #[arg(long)]
    pub json: bool,
    /// Also write the plan as a PDDL2.1 temporal plan over the actions of
    /// the IPC-2008 domain the scenario was imported from (`import-ipc`
    /// records its domain and problem files), for a validator such as VAL:
    /// `Validate DOMAIN.pddl PROBLEM.pddl FILE`.
    #[arg(long, value_name = "FILE")]
    pub pddl_plan: Option<PathBuf>,
    /// Plan with an external planner: a command (run by the shell) speaking
    /// the JSON-lines protocol of scenarios/external-planner.md on its
    /// stdin/stdout, e.g. "python3 scenarios/example_planner.py".
    #[arg(long, value_name = "CMD")]
    pub planner: Option<String>,
    /// Also write a chart of the plan (SVG): a Gantt chart of the feeders,
    /// engines, inverters and outputs (a bar per sheet, coloured by job)
    /// over sheets delivered against the bound's rate.
    #[arg(long, value_name = "FILE.svg")]
    pub svg: Option<PathBuf>,
}

/// Loads the scenario named by the flags, or the embedded default.
pub fn load(scenario: &Option<PathBuf>, set: &[Override]) -> Result<LoadedScenario, CliError> {
    let loaded = match scenario {
        Some(path) => scenario::load_scenario(path, set),
        None => {
            scenario::scenario_from_str("scenarios/default.ron (embedded)", DEFAULT_SCENARIO, set)
        }
    };
    loaded.map_err(CliError::from)
}

/// Everything `plan` reports.
pub struct Outcome {
    /// The requests.
    pub requests: Vec<SheetRequest>,
    /// Plans, in request order (errors for sheets that could not be planned).
    pub plans: Vec<Result<SheetPlan, PlanError>>,
    /// Planning time per sheet, µs.
    pub times_us: Vec<f64>,
    /// Jobs planned on a cycle: (job, sheets per cycle, period ns, first
    /// page on the cycle).
    pub cycles: Vec<(usize, usize, u64, usize)>,
}

impl Outcome {
    /// The sheets that were planned, in request order.
    pub fn planned(&self) -> Vec<SheetPlan> {
        self.plans
            .iter()
            .filter_map(|p| p.as_ref().ok().cloned())
            .collect()
    }
}

/// Plans every sheet of `s`, timing each, under the rules of the machine
/// it was imported from, if any.
pub fn plan_all(s: &LoadedScenario, rules: Option<Arc<ImportedRules>>) -> Outcome {
    let requests = crate::jobs::requests(s);
    let mut config = crate::jobs::config(s);
    config.imported = rules;
    let mut planner = BuiltinPlanner::new(&s.fixture.paper_path, config);
    let started = Instant::now();
    let clock = || started.elapsed().as_nanos() as u64;
    let (plans, times) = planner::plan_stream_timed(&mut planner, &requests, clock);
    let times_us = times.iter().map(|&t| t as f64 * 1e-3).collect();
    Outcome {
        requests,
        plans,
        times_us,
        cycles: planner.cycles(),
    }
}

#[derive(Serialize)]
struct Quantiles {
    p50: f64,
    p99: f64,
    max: f64,
    total: f64,
}

#[derive(Serialize)]
struct SheetJson {
    job: String,
    page: usize,
    route: Vec<String>,
    engines: Vec<String>,
    output: String,
    feed_s: f64,
    done_s: f64,
    waypoints: Vec<[f64; 3]>,
    law: Vec<&'static str>,
    fallback: bool,
}

#[derive(Serialize)]
struct CycleJson {
    job: String,
    sheets: usize,
    period_s: f64,
    ppm: f64,
    /// The job's first page planned on the cycle (0-based, as `per_sheet`'s
    /// `page`): 0, or where the job came to have the printer to itself.
    from_page: usize,
}

#[derive(Serialize)]
struct PlanJson {
    scenario: String,
    sheets: usize,
    unplanned: Vec<String>,
    makespan_s: f64,
    #[serde(skip_serializing_if = "Option::is_none")]
    makespan_ticks: Option<f64>,
    throughput_ppm: f64,
    throughput_bound_ppm: f64,
    bound_limited_by: String,
    planning_time_us: Quantiles,
    in_order: bool,
    violations: usize,
    violation_list: Vec<String>,
    fallbacks: usize,
    cycles: Vec<CycleJson>,
    utilization: Vec<UtilJson>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pddl_plan: Option<PddlJson>,
    per_sheet: Vec<SheetJson>,
}

/// Steady-state share of time a scarce module holds a sheet.
#[derive(Serialize)]
struct UtilJson {
    module: String,
    busy: f64,
}

#[derive(Serialize)]
struct PddlJson {
    file: String,
    actions: usize,
    makespan_ticks: f64,
    max_lag_ticks: f64,
}

/// Runs the subcommand.
pub fn run(args: &PlanArgs) -> Result<(), CliError> {
    let s = load(&args.scenario, &args.set)?;
    let sources = match crate::pddl_plan::sources(&s, args.scenario.as_deref()) {
        Ok(found) => found,
        Err(e) if args.pddl_plan.is_none() => {
            errln!("warning: planning without the PDDL domain's resource holds: {e}");
            None
        }
        Err(e) => return Err(e),
    };
    let rules = match &sources {
        Some(src) => Some(src.rules(&s.fixture.paper_path)?),
        None => None,
    };
    let outcome = match &args.planner {
        Some(command) => crate::external::plan_external(&s, command)?,
        None => plan_all(&s, rules),
    };
    let mut report = report(&s, &outcome);
    // No output file for a plan that is incomplete or breaks a rule: the
    // report (stdout) says what is wrong, the status how (2 or 1).
    let failure = failure(&s, &report, args.planner.is_some());
    if failure.is_none() {
        write_files(args, &s, &outcome, sources.as_ref(), &mut report)?;
    }
    if args.json {
        outln!(
            "{}",
            serde_json::to_string_pretty(&report).unwrap_or_default()
        );
    } else {
        out!("{}", human(&s, &report));
    }
    failure.map_or(Ok(()), Err)
}

/// `--pddl-plan` and `--svg`, each written whole or not at all.
fn write_files(
    args: &PlanArgs,
    s: &LoadedScenario,
    outcome: &Outcome,
    sources: Option<&crate::pddl_plan::Sources>,
    report: &mut PlanJson,
) -> Result<(), CliError> {
    if let Some(file) = &args.pddl_plan {
        let src = sources.ok_or_else(|| {
            CliError::flag(
                "--pddl-plan",
                "the scenario names no PDDL domain and problem files (an `ipc` origin with `domain_file` and `problem_file`; `paperpath import-ipc` writes them)",
            )
        })?;
        let written = src.write(s, outcome, file)?;
        report.pddl_plan = Some(PddlJson {
            file: file.display().to_string(),
            actions: written.actions,
            makespan_ticks: written.makespan,
            max_lag_ticks: written.max_lag,
        });
    }
    if let Some(file) = &args.svg {
        let chart = crate::plan_chart::svg(s, outcome, report.throughput_bound_ppm);
        crate::output::write_atomic(file, chart.as_bytes())?;
    }
    Ok(())
}

/// Why the plan fails, if it does: sheets that cannot be planned (bad
/// input: exit 2), or the built-in planner's plan breaking a rule the
/// verifier checks (a runtime failure, exit 1; an external planner's
/// violations are reported as it runs).
fn failure(s: &LoadedScenario, report: &PlanJson, external: bool) -> Option<CliError> {
    if let Some(first) = report.unplanned.first() {
        let failed = &s.scenario.disturbances.failed_modules;
        let hint = if failed.is_empty() {
            String::new()
        } else {
            format!(" (with disturbances.failed_modules = {failed:?})")
        };
        return Some(CliError::flag(
            "scenario",
            format!(
                "{} sheet(s) cannot be planned{hint}; first: {first}",
                report.unplanned.len()
            ),
        ));
    }
    (report.violations > 0 && !external).then(|| CliError::Runtime {
        what: "plan".into(),
        message: format!(
            "the plan breaks {} rule(s) the verifier checks; first: {}",
            report.violations,
            report.violation_list.first().map_or("", String::as_str)
        ),
    })
}

fn report(s: &LoadedScenario, o: &Outcome) -> PlanJson {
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
    let violations = planner::verify::verify_sharing(
        path,
        &o.requests,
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
    let makespan_s = ok.iter().map(|p| p.done_ns).max().unwrap_or(0) as f64 * 1e-9;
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
            .map(|i| makespan_s * 1e3 / i.tick_ms),
        throughput_ppm: steady_ppm(&ok),
        throughput_bound_ppm: bound.sheets_per_min,
        bound_limited_by: bound.limited_by,
        planning_time_us: quantiles(&o.times_us),
        in_order: !violations.iter().any(|v| v.contains("output '")),
        violations: violations.len(),
        violation_list: violations.into_iter().take(20).collect(),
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
        utilization: crate::plan_chart::utilization(s, &o.requests, &ok)
            .into_iter()
            .map(|(module, busy)| UtilJson { module, busy })
            .collect(),
        pddl_plan: None,
        per_sheet,
    }
}

/// Sheets per minute leaving the outputs in steady state: over the middle
/// 80 % of arrivals (all of them for fewer than ten sheets).
pub fn steady_ppm(plans: &[SheetPlan]) -> f64 {
    let mut done: Vec<u64> = plans.iter().map(|p| p.done_ns).collect();
    done.sort_unstable();
    let n = done.len();
    if n < 2 {
        return 0.0;
    }
    let (a, b) = if n >= 10 {
        (n / 10, n - 1 - n / 10)
    } else {
        (0, n - 1)
    };
    let span = (done[b] - done[a]) as f64 * 1e-9;
    if span <= 0.0 {
        0.0
    } else {
        (b - a) as f64 / span * 60.0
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

fn human(s: &LoadedScenario, r: &PlanJson) -> String {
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
        let first = mine.iter().map(|p| p.done_s).fold(f64::INFINITY, f64::min);
        let last = mine.iter().map(|p| p.done_s).fold(0.0, f64::max);
        let ppm = if mine.len() > 1 && last > first {
            (mine.len() - 1) as f64 / (last - first) * 60.0
        } else {
            0.0
        };
        let output = mine.first().map_or("-", |p| p.output.as_str());
        let _ = writeln!(
            o,
            "  {:<14} {:>6} {:<10} {:>10.3} {:>10.3} {:>8.1}",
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
        "\n  makespan        {:.3} s{}",
        r.makespan_s,
        r.makespan_ticks
            .map(|t| format!(" ({t:.0} ticks)"))
            .unwrap_or_default()
    );
    let _ = writeln!(
        o,
        "  throughput      {:.1} sheets/min (bound {:.1}, set by {}; {:.0} %)",
        r.throughput_ppm,
        r.throughput_bound_ppm,
        r.bound_limited_by,
        100.0 * r.throughput_ppm / r.throughput_bound_ppm.max(1e-9)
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
    let _ = writeln!(
        o,
        "  planning time   p50 {:.1} µs, p99 {:.1} µs, max {:.1} µs per sheet",
        r.planning_time_us.p50, r.planning_time_us.p99, r.planning_time_us.max
    );
    let _ = writeln!(
        o,
        "  in order        {}",
        if r.in_order { "yes" } else { "NO" }
    );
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
