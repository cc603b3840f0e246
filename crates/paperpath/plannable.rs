//! Whether the planner can serve every kind of sheet of a scenario at all.
//!
//! The scenario crate checks that a route makes each kind's images and
//! reaches an output; the planner must also *time* one: every transfer on
//! it passing its law's closed-form test (an imported machine with a tick
//! far too short has lanes too short for any speed change). `check`, `plan`
//! and `import-ipc` run this before anything else, so a scenario `check`
//! accepts is one `plan` can plan, and a refusal names the job's `sheets`.

use crate::error::CliError;
use planner::{BuiltinPlanner, SheetId, SheetRequest};
use scenario::{LoadedScenario, Override};
use std::path::Path;
use topology::Mark;

/// The kinds of sheet no route the planner can time serves: (field path of
/// the job's sheets, message), one per job.
pub fn unservable(s: &LoadedScenario) -> Vec<(String, String)> {
    let path = &s.fixture.paper_path;
    let mut planner = BuiltinPlanner::new(path, crate::jobs::config(s));
    let mut out = Vec::new();
    for (j, job) in s.scenario.jobs.iter().enumerate() {
        let length_m = path
            .sheet_size(&job.sheet_size)
            .map_or(0.2794, |z| z.length_mm * 1e-3);
        let bad: Vec<String> = job
            .sheets
            .kinds()
            .into_iter()
            .filter(|&(front, back)| {
                let r = SheetRequest {
                    id: SheetId { job: j, page: 0 },
                    marks: Mark::sheet(front, back),
                    feeder: job.feeder.as_deref().and_then(|id| path.module(id)),
                    output: job.output.as_deref().and_then(|id| path.module(id)),
                    release_ns: 0,
                    length_m,
                    job_sheets: 1,
                };
                !planner.servable(&r)
            })
            .map(|(front, back)| match back {
                Some(b) => format!("{front:?}/{b:?} duplex"),
                None => format!("{front:?} simplex"),
            })
            .collect();
        if !bad.is_empty() {
            out.push((
                format!("jobs[{j}].sheets"),
                format!(
                    "the planner can time no route for {} sheets: on every route that makes \
                     the images some transfer fails its law's closed-form test (lanes too \
                     short for the speed changes, or speed limits that clash)",
                    bad.join(", ")
                ),
            ));
        }
    }
    out
}

/// [`unservable`] as bad input located in the scenario's text (`text` of
/// `file`, loaded with `set`), or `Ok`.
pub fn check(
    file: &Path,
    text: &str,
    set: &[Override],
    s: &LoadedScenario,
) -> Result<(), CliError> {
    let found = unservable(s);
    if found.is_empty() {
        return Ok(());
    }
    Err(CliError::from(scenario::problems_at(
        file, text, set, found,
    )))
}
