//! Plans of imported IPC-2008 scenarios over the PDDL domain's own actions:
//! the planner rules the domain implies (exact resource holds, engines that
//! always print) and `plan --pddl-plan FILE`.
//!
//! The scenario's `ipc` origin names the domain and problem files
//! (`import-ipc` records them relative to the scenario). The domain is
//! re-read to tell which PDDL action groups each fixture lane is
//! ([`ipc::action_table`]); the plan is written by [`ipc::write_plan`].

use crate::cmd_plan::Outcome;
use crate::error::CliError;
use planner::{ImportedRules, LaneHold};
use scenario::LoadedScenario;
use std::path::{Component, Path, PathBuf};
use std::sync::Arc;
use topology::PaperPath;

/// Ticks between dependent happenings of a written plan: VAL's default
/// tolerance, the separation the reference TAMER plans use too
/// (`benches/ipc_reference`); VAL accepts all 30 problems' plans with it
/// (checked in CI by `tests/ipc_val.rs`).
pub const EPSILON_TICKS: f64 = 0.01;

/// Ticks added to the end of every imported resource hold in the planner:
/// room for the written plan's `EPSILON_TICKS` steps, which delay a sheet's
/// later actions by a few epsilon per lane behind the planned times.
pub const MARGIN_TICKS: f64 = 2.0;

/// The PDDL behind an imported scenario.
pub struct Sources {
    /// Every lane's action groups.
    pub table: ipc::ActionTable,
    /// The problem file's text.
    pub problem: String,
    /// The problem file.
    pub problem_path: PathBuf,
    /// Length of a tick, ms.
    pub tick_ms: f64,
}

fn read(path: &Path) -> Result<String, CliError> {
    std::fs::read_to_string(path).map_err(|cause| CliError::Read {
        path: path.to_path_buf(),
        cause,
    })
}

fn bad_pddl(path: &Path, err: ipc::ImportError) -> CliError {
    CliError::BadRow {
        path: path.to_path_buf(),
        line: err.line(),
        message: err.message,
    }
}

/// The PDDL sources named by the scenario's `ipc` origin, resolved against
/// the folder of `scenario_file`; `None` for scenarios that name none.
pub fn sources(
    s: &LoadedScenario,
    scenario_file: Option<&Path>,
) -> Result<Option<Sources>, CliError> {
    let Some(origin) = &s.scenario.ipc else {
        return Ok(None);
    };
    let (Some(domain), Some(problem)) = (&origin.domain_file, &origin.problem_file) else {
        return Ok(None);
    };
    let base = scenario_file
        .and_then(Path::parent)
        .unwrap_or_else(|| Path::new(""));
    let (domain_path, problem_path) = (base.join(domain), base.join(problem));
    let table = ipc::action_table(&read(&domain_path)?).map_err(|e| bad_pddl(&domain_path, e))?;
    Ok(Some(Sources {
        table,
        problem: read(&problem_path)?,
        problem_path,
        tick_ms: origin.tick_ms,
    }))
}

impl Sources {
    fn ns(&self, ticks: f64) -> u64 {
        (ticks * self.tick_ms * 1e6).round().max(0.0) as u64
    }

    /// The planner rules of the domain on `path` (the scenario's fixture):
    /// each lane's exact resource holds (plus [`MARGIN_TICKS`]), and that
    /// every pass through an engine prints.
    pub fn rules(&self, path: &PaperPath) -> Result<Arc<ImportedRules>, CliError> {
        let mut lane_holds = Vec::with_capacity(path.lanes.len());
        for lane in &path.lanes {
            let module = &path.modules[lane.module].id;
            let actions = self.table.lane(module, lane.index).ok_or_else(|| {
                CliError::BadScenario {
                    message: format!(
                        "lane {} of `{module}` is not a lane of the PDDL domain `{}`: the fixture was not imported from it",
                        lane.index, self.table.domain.name
                    ),
                }
            })?;
            let holds = self
                .table
                .lane_holds(actions)
                .into_iter()
                .map(|(resource, from, to)| LaneHold {
                    resource,
                    start_ns: self.ns(from),
                    end_ns: self.ns(to + MARGIN_TICKS),
                })
                .collect();
            lane_holds.push(holds);
        }
        Ok(Arc::new(ImportedRules {
            lane_holds,
            engines_always_mark: true,
        }))
    }

    /// The plans of `outcome` as PDDL runs: each sheet's lanes with the
    /// planned entry times, in feeding order.
    pub fn runs(&self, path: &PaperPath, outcome: &Outcome) -> Vec<ipc::SheetRun> {
        let tick_ns = self.tick_ms * 1e6;
        let mut plans: Vec<&planner::SheetPlan> = outcome
            .plans
            .iter()
            .filter_map(|p| p.as_ref().ok())
            .collect();
        plans.sort_by_key(|p| (p.feed_ns, p.id));
        plans
            .into_iter()
            .map(|p| ipc::SheetRun {
                job: p.id.job,
                page: p.id.page,
                steps: p
                    .route
                    .lanes
                    .iter()
                    .zip(&p.waypoints)
                    .enumerate()
                    .map(|(i, (&l, w))| ipc::Step {
                        module: path.modules[path.lanes[l].module].id.clone(),
                        lane: path.lanes[l].index,
                        enter: w.t_ns as f64 / tick_ns,
                        marks: p.route.marks.iter().any(|(k, _)| *k == i),
                    })
                    .collect(),
            })
            .collect()
    }

    /// The PDDL plan of `outcome`, and the text to write to `file` (with a
    /// header comment).
    pub fn plan(
        &self,
        s: &LoadedScenario,
        outcome: &Outcome,
        file: &Path,
    ) -> Result<(ipc::PddlPlan, String), CliError> {
        let runs = self.runs(&s.fixture.paper_path, outcome);
        let plan =
            ipc::write_plan(&self.table, &self.problem, &runs, EPSILON_TICKS).map_err(|e| {
                CliError::Write {
                    path: file.to_path_buf(),
                    cause: std::io::Error::other(format!(
                        "no PDDL plan for {}: {}",
                        self.problem_path.display(),
                        e.message
                    )),
                }
            })?;
        let header = format!(
            "; PDDL2.1 plan of {} (domain {}) by paperpath plan: {} actions, makespan {} ticks\n",
            self.problem_path.display(),
            self.table.domain.name,
            plan.actions,
            plan.makespan
        );
        let text = format!("{header}{}", plan.text);
        Ok((plan, text))
    }
}

/// `file` as `import-ipc` records it in a scenario written to `out_dir`:
/// relative to that folder where both resolve, else as given.
pub fn source_path(out_dir: &Path, file: &Path) -> String {
    let (Ok(dir), Ok(target)) = (out_dir.canonicalize(), file.canonicalize()) else {
        return file.display().to_string();
    };
    let (a, b): (Vec<Component>, Vec<Component>) =
        (dir.components().collect(), target.components().collect());
    let common = a.iter().zip(&b).take_while(|(x, y)| x == y).count();
    if common <= 1 {
        return target.display().to_string();
    }
    let mut rel = PathBuf::new();
    for _ in common..a.len() {
        rel.push("..");
    }
    for c in &b[common..] {
        rel.push(c.as_os_str());
    }
    rel.display().to_string()
}
