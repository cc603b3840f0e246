//! `paperpath plan`: route and schedule every sheet of a scenario.

use crate::error::CliError;
use crate::output::Outputs;
use crate::plan_report::{PddlJson, PlanJson, human, report};
use clap::Args;
use planner::{BuiltinPlanner, ImportedRules, PlanError, SheetPlan, SheetRequest};
use scenario::{LoadedScenario, Override};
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
/// A scenario must be one the planner can serve (see [`crate::plannable`]).
pub fn load(scenario: &Option<PathBuf>, set: &[Override]) -> Result<LoadedScenario, CliError> {
    let embedded = "scenarios/default.ron (embedded)";
    let loaded = match scenario {
        Some(path) => scenario::load_scenario(path, set),
        None => scenario::scenario_from_str(embedded, DEFAULT_SCENARIO, set),
    }
    .map_err(CliError::from)?;
    let (file, text) = match scenario {
        Some(path) => (
            path.clone(),
            std::fs::read_to_string(path).unwrap_or_default(),
        ),
        None => (PathBuf::from(embedded), DEFAULT_SCENARIO.to_string()),
    };
    crate::plannable::check(&file, &text, set, &loaded)?;
    Ok(loaded)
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

/// Runs the subcommand.
pub fn run(args: &PlanArgs) -> Result<(), CliError> {
    if args.planner.as_deref().is_some_and(|c| c.trim().is_empty()) {
        return Err(CliError::flag(
            "--planner",
            "is empty: give the command that runs the planner, e.g. \"python3 scenarios/example_planner.py\"",
        ));
    }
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
    let printed = if args.json {
        outln!(
            "{}",
            serde_json::to_string_pretty(&report).unwrap_or_default()
        )
    } else {
        out!("{}", human(&s, &report))
    };
    // Why the plan failed matters more than a report that could not be shown.
    failure.map_or(printed, Err)
}

/// `--pddl-plan` and `--svg`: both written whole, or neither.
fn write_files(
    args: &PlanArgs,
    s: &LoadedScenario,
    outcome: &Outcome,
    sources: Option<&crate::pddl_plan::Sources>,
    report: &mut PlanJson,
) -> Result<(), CliError> {
    let mut outputs = Outputs::new();
    if let Some(file) = &args.pddl_plan {
        let src = sources.ok_or_else(|| {
            CliError::flag(
                "--pddl-plan",
                "the scenario names no PDDL domain and problem files (an `ipc` origin with `domain_file` and `problem_file`; `paperpath import-ipc` writes them)",
            )
        })?;
        let (plan, text) = src.plan(s, outcome, file)?;
        outputs.add(file, text);
        report.pddl_plan = Some(PddlJson {
            file: file.display().to_string(),
            actions: plan.actions,
            makespan_ticks: plan.makespan,
            max_lag_ticks: plan.max_lag,
        });
    }
    if let Some(file) = &args.svg {
        let chart = crate::plan_chart::svg(s, outcome, report.throughput_bound_ppm);
        outputs.add(file, chart);
    }
    if let Err(err) = outputs.commit() {
        report.pddl_plan = None;
        return Err(err);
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
        return Some(CliError::Unplannable {
            message: format!(
                "{} sheet(s) cannot be planned{hint}; first: {first}",
                report.unplanned.len()
            ),
        });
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
