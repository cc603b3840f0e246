//! An external planner: [`planner::Planner`] implemented by a child process
//! that speaks JSON lines on its stdin and stdout. The protocol is
//! `scenarios/external-planner.md`; `scenarios/example_planner.py` is a
//! small planner in Python.
//!
//! The contract splits the work where the knowledge is: the external
//! planner makes the decisions (route, engines, feed time), paperpath the
//! physics. Each answer is turned into a plan with [`planner::shape::Shape`],
//! the timing the built-in planner uses, so every transfer is feasible for
//! the module's law and limits by construction; the timing goes back to the
//! planner in a `committed` message so it can schedule the next sheets.
//! Every answer is checked as it arrives (a real route from an allowed
//! feeder through engines that make the images to an allowed output,
//! avoiding failed modules, fed no earlier than its release) and the whole
//! plan is then checked by [`planner::verify::verify`]. A malformed answer,
//! a timeout or a child that exits is a runtime error (exit status 1).

mod link;
mod route;
#[cfg(test)]
mod tests;
mod wire;

use crate::cmd_plan::Outcome;
use crate::error::CliError;
use link::Link;
use planner::shape::Shape;
use planner::{PlanError, Planner, PlannerConfig, Replan, SheetId, SheetPlan, SheetRequest};
use route::{check_ends, images, lanes_through};
use scenario::LoadedScenario;
use serde_json::json;
use std::collections::HashMap;
use std::time::{Duration, Instant};
use topology::{ModuleIx, ModuleKind, PaperPath};
use wire::{NoRoute, Ready, RouteReply, body, ids, secs, typed};

/// How long paperpath waits for any one answer.
pub const TIMEOUT: Duration = Duration::from_secs(10);

/// Plans every sheet of `s` with the external planner `command` (run by
/// the shell), sending sheets in release order (each job's pages in page
/// order), then verifies the whole plan. A sheet the planner answers
/// `no_route` for is reported in the outcome like the built-in planner's;
/// a protocol failure or a plan with violations is an error (exit 1).
pub fn plan_external(s: &LoadedScenario, command: &str) -> Result<Outcome, CliError> {
    plan_external_with(s, command, TIMEOUT).map_err(|m| runtime_error(command, m))
}

/// [`plan_external`] with a chosen timeout; errors in words.
fn plan_external_with(
    s: &LoadedScenario,
    command: &str,
    timeout: Duration,
) -> Result<Outcome, String> {
    let path = &s.fixture.paper_path;
    let config = crate::jobs::config(s);
    let requests = crate::jobs::requests(s);
    let jobs = s.scenario.jobs.iter().map(|j| j.id.clone()).collect();
    let mut ext =
        ExternalPlanner::start(path, config.clone(), command, jobs, requests.len(), timeout)?;
    let mut plans = vec![None; requests.len()];
    let mut times_us = vec![0.0; requests.len()];
    let mut run = |i: usize, ext: &mut ExternalPlanner<'_>| {
        let started = Instant::now();
        let result = ext.plan(&requests[i]);
        times_us[i] = started.elapsed().as_secs_f64() * 1e6;
        plans[i] = Some(result);
        ext.fault().map_or(Ok(()), |f| Err(f.to_string()))
    };
    // As `planner::plan_stream`: a sheet waits while its output is held
    // by another job; whatever still waits at the end fails with the reason.
    let mut waiting: Vec<usize> = Vec::new();
    let mut next_page: HashMap<usize, usize> = HashMap::new();
    for i in online_order(&requests) {
        waiting.push(i);
        while let Some(k) = waiting.iter().position(|&w| {
            let id = requests[w].id;
            next_page.get(&id.job).copied().unwrap_or(0) == id.page && ext.output_free(&requests[w])
        }) {
            let w = waiting.remove(k);
            run(w, &mut ext)?;
            *next_page.entry(requests[w].id.job).or_insert(0) += 1;
        }
    }
    for w in waiting {
        run(w, &mut ext)?;
    }
    ext.finish();
    let plans: Vec<Result<SheetPlan, PlanError>> = plans.into_iter().flatten().collect();
    let planned: Vec<SheetPlan> = plans
        .iter()
        .filter_map(|p| p.as_ref().ok().cloned())
        .collect();
    let asked: Vec<SheetRequest> = requests
        .iter()
        .filter(|r| planned.iter().any(|p| p.id == r.id))
        .cloned()
        .collect();
    // An imported machine shares lanes by its domain's rules, as for the
    // built-in planner's plans (VAL checks the rest).
    let sharing = if s.scenario.ipc.is_some() {
        planner::verify::Sharing::Domain
    } else {
        planner::verify::Sharing::Fixture
    };
    let violations = planner::verify::verify_sharing(
        path,
        &asked,
        &planned,
        config.min_gap_m,
        config.forward_only,
        sharing,
    );
    if let Some(first) = violations.first() {
        return Err(format!(
            "its plan fails verification with {} violation(s); first: {first}",
            violations.len()
        ));
    }
    Ok(Outcome {
        requests,
        plans,
        times_us,
        cycles: Vec::new(),
    })
}

/// The error of a failed external planner: exit status 1.
fn runtime_error(command: &str, message: String) -> CliError {
    CliError::Runtime {
        what: format!("external planner `{command}`"),
        message,
    }
}

/// Request indices in the order an online planner sees them: by release,
/// a page never before an earlier page of its job.
fn online_order(requests: &[SheetRequest]) -> Vec<usize> {
    let mut by_page: Vec<usize> = (0..requests.len()).collect();
    by_page.sort_by_key(|&i| requests[i].id);
    let mut ready = vec![0u64; requests.len()];
    let mut latest: HashMap<usize, u64> = HashMap::new();
    for i in by_page {
        let t = latest.entry(requests[i].id.job).or_insert(0);
        *t = (*t).max(requests[i].release_ns);
        ready[i] = *t;
    }
    let mut order: Vec<usize> = (0..requests.len()).collect();
    order.sort_by_key(|&i| (ready[i], requests[i].id));
    order
}

/// A planner in a child process (see the module docs).
pub struct ExternalPlanner<'p> {
    path: &'p PaperPath,
    config: PlannerConfig,
    jobs: Vec<String>,
    link: Link,
    committed: Vec<(SheetRequest, SheetPlan)>,
    answered: HashMap<usize, usize>,
    avoid: Vec<ModuleIx>,
    fault: Option<String>,
}

impl<'p> ExternalPlanner<'p> {
    /// Starts `command`, sends `hello` and waits for `ready`. `jobs` names
    /// the jobs by index (ids in messages); `sheets` is the number to come.
    pub fn start(
        path: &'p PaperPath,
        config: PlannerConfig,
        command: &str,
        jobs: Vec<String>,
        sheets: usize,
        timeout: Duration,
    ) -> Result<Self, String> {
        let mut link = Link::spawn(command, timeout)?;
        link.send(&wire::hello(path, &config, sheets));
        let (_, v) = typed(link.receive("hello")?, "hello", &["ready"])?;
        let ready: Ready = body(v, "hello")?;
        if ready.protocol != wire::PROTOCOL {
            return Err(format!(
                "it speaks protocol {}, paperpath speaks {}",
                ready.protocol,
                wire::PROTOCOL
            ));
        }
        let avoid = config.avoid.clone();
        Ok(ExternalPlanner {
            path,
            config,
            jobs,
            link,
            committed: Vec::new(),
            answered: HashMap::new(),
            avoid,
            fault: None,
        })
    }

    /// Why the planner stopped working, if it did; every call after a
    /// fault fails without contacting it.
    pub fn fault(&self) -> Option<&str> {
        self.fault.as_deref()
    }

    /// Plans committed so far, in planning order.
    #[cfg(test)]
    pub fn plans(&self) -> impl Iterator<Item = &SheetPlan> {
        self.committed.iter().map(|(_, p)| p)
    }

    /// Sends `bye`, closes its stdin and waits a moment for it to exit.
    pub fn finish(mut self) {
        self.link.send(&json!({"type": "bye"}));
        self.link.close(Duration::from_secs(2));
    }

    fn fail(&mut self, why: String) -> String {
        let why = self.fault.get_or_insert(why).clone();
        self.link.close(Duration::ZERO);
        why
    }

    fn job_id(&self, job: usize) -> String {
        self.jobs
            .get(job)
            .cloned()
            .unwrap_or_else(|| job.to_string())
    }

    /// Whether the sheet has an output to go to now (else it must wait
    /// until the job holding its output has all its sheets answered).
    pub fn output_free(&self, r: &SheetRequest) -> bool {
        !self.allowed(r).1.is_empty()
    }

    /// Feeders and outputs a sheet may use now: not failed, its job's
    /// output once it has one, no output held by another unfinished job.
    fn allowed(&self, r: &SheetRequest) -> (Vec<ModuleIx>, Vec<ModuleIx>) {
        let pick = |fixed: Option<ModuleIx>, k: fn(&ModuleKind) -> bool| match fixed {
            Some(m) => vec![m],
            None => self.path.modules_where(k),
        };
        let bound = self
            .committed
            .iter()
            .find(|(q, _)| q.id.job == r.id.job)
            .map(|(_, p)| p.output);
        let held = |o: &ModuleIx| {
            self.committed.iter().any(|(q, p)| {
                p.output == *o
                    && q.id.job != r.id.job
                    && self.answered.get(&q.id.job).copied().unwrap_or(0) < q.job_sheets
            })
        };
        let out = pick(bound.or(r.output), |k| {
            matches!(k, ModuleKind::Output { .. })
        });
        let feed = pick(r.feeder, |k| matches!(k, ModuleKind::Feeder { .. }));
        let ok = |m: &ModuleIx| !self.avoid.contains(m);
        (
            feed.into_iter().filter(ok).collect(),
            out.into_iter().filter(|o| ok(o) && !held(o)).collect(),
        )
    }

    /// Asks for one sheet's plan, fed no earlier than `earliest_ns`; the
    /// outer error is a protocol failure, the inner one a `no_route` answer.
    fn try_plan(
        &mut self,
        r: &SheetRequest,
        earliest_ns: u64,
    ) -> Result<Result<SheetPlan, PlanError>, String> {
        let what = format!("plan of sheet {}.{}", r.id.job, r.id.page);
        let (feeders, outputs) = self.allowed(r);
        if outputs.is_empty() || feeders.is_empty() {
            let why = if outputs.is_empty() {
                "its output is held by another unfinished job, or has failed"
            } else {
                "its feeder has failed"
            };
            return Ok(Err(no_route(r.id, why.into())));
        }
        let mut message = wire::sheet(self.path, r, &self.job_id(r.id.job), &feeders, &outputs);
        message["type"] = json!("plan");
        message["earliest_s"] = json!(secs(earliest_ns));
        self.link.send(&message);
        let (kind, v) = typed(self.link.receive(&what)?, &what, &["plan", "no_route"])?;
        if kind == "no_route" {
            let n: NoRoute = body(v, &what)?;
            same_sheet(r.id, n.job, n.page, &what)?;
            return Ok(Err(no_route(r.id, format!("external planner: {}", n.why))));
        }
        let reply: RouteReply = body(v, &what)?;
        same_sheet(r.id, reply.job, reply.page, &what)?;
        let (plan, shape) = self
            .accept(r, &reply, earliest_ns)
            .map_err(|e| format!("its {what}: {e}"))?;
        self.commit(r, &plan, &shape);
        Ok(Ok(plan))
    }

    /// [`Self::try_plan`], a protocol failure recorded as the fault.
    fn plan_from(&mut self, r: &SheetRequest, earliest_ns: u64) -> Result<SheetPlan, PlanError> {
        if let Some(f) = &self.fault {
            return Err(no_route(r.id, format!("external planner failed: {f}")));
        }
        match self.try_plan(r, earliest_ns) {
            Ok(result) => {
                *self.answered.entry(r.id.job).or_insert(0) += 1;
                result
            }
            Err(why) => {
                let why = self.fail(why);
                Err(no_route(r.id, format!("external planner failed: {why}")))
            }
        }
    }

    fn commit(&mut self, r: &SheetRequest, plan: &SheetPlan, shape: &Shape) {
        self.link.send(&wire::committed(self.path, plan, shape));
        self.committed.push((r.clone(), plan.clone()));
    }

    /// Checks an answer and times it: the plan and its shape.
    fn accept(
        &self,
        r: &SheetRequest,
        reply: &RouteReply,
        earliest_ns: u64,
    ) -> Result<(SheetPlan, Shape), String> {
        let path = self.path;
        let lanes = match (&reply.lanes, &reply.modules) {
            (Some(l), None) => l.clone(),
            (None, Some(m)) => lanes_through(path, m)?,
            _ => return Err("give the route as exactly one of \"lanes\" or \"modules\"".into()),
        };
        let engines = match &reply.engines {
            None => None,
            Some(list) => Some(
                list.iter()
                    .map(|id| match path.module(id) {
                        Some(m)
                            if matches!(path.modules[m].kind, ModuleKind::MarkingEngine { .. }) =>
                        {
                            Ok(m)
                        }
                        Some(_) => Err(format!("'{id}' in \"engines\" is not a marking engine")),
                        None => Err(format!("unknown module '{id}' in \"engines\"")),
                    })
                    .collect::<Result<Vec<_>, _>>()?,
            ),
        };
        let (feeders, outputs) = self.allowed(r);
        check_ends(path, &lanes, &feeders, &outputs, &self.avoid)?;
        let (marks, engines) = images(path, &lanes, &r.marks, engines.as_deref())?;
        let output = path.lanes[lanes[lanes.len() - 1]].module;
        let route = path.route_from_lanes(lanes, marks.clone());
        let laws = |m: usize| self.config.law(m);
        let shape = Shape::new(path, &route, r.length_m, &laws, self.config.forward_only)
            .ok_or("paperpath cannot time this route: its speed limits clash (an engine's process speed out of reach of the nips around it)")?;
        // At most 1e9 s (as a release, 1e12 ms): later times would overflow
        // the planner's u64 nanoseconds once a route's time is added.
        if !(reply.feed_s.is_finite() && (0.0..=1e9).contains(&reply.feed_s)) {
            return Err(format!(
                "feed_s {} is not a time in [0, 1e9] s",
                reply.feed_s
            ));
        }
        let feed_ns = (reply.feed_s * 1e9).round() as u64;
        if feed_ns < earliest_ns {
            return Err(format!(
                "feed_s {} is before the earliest feed time {} s",
                reply.feed_s,
                secs(earliest_ns)
            ));
        }
        let waypoints = shape.port_waypoints(|_| feed_ns);
        let transfers = shape.transfer_checks();
        let plan = SheetPlan {
            id: r.id,
            marks: marks.iter().map(|&(_, m)| m).collect(),
            engines,
            output,
            waypoints,
            transfers,
            feed_ns,
            done_ns: feed_ns + shape.port_ns.last().copied().unwrap_or(0),
            fallback: false,
            evaluations: 1,
            route,
        };
        Ok((plan, shape))
    }
}

impl Planner for ExternalPlanner<'_> {
    fn plan(&mut self, r: &SheetRequest) -> Result<SheetPlan, PlanError> {
        self.plan_from(r, r.release_ns)
    }

    /// Keeps the sheets fed by `now_ns` (reporting those in flight towards
    /// a failed module), withdraws the others with a `replan` message and
    /// asks for each of them again, in their planning order, fed no
    /// earlier than `now_ns`; a `no_route` answer leaves a sheet unserved.
    fn replan(&mut self, now_ns: u64, failed: &[ModuleIx]) -> Replan {
        let mut report = Replan::default();
        // As the built-in planner: a sheet not yet fed keeps its plan when a
        // later page of its job is fed already (page order), unless its
        // route enters a failed module.
        let mut last_fed: HashMap<usize, usize> = HashMap::new();
        for (_, p) in self.committed.iter().filter(|(_, p)| p.feed_ns <= now_ns) {
            let page = last_fed.entry(p.id.job).or_insert(p.id.page);
            *page = (*page).max(p.id.page);
        }
        let before_fed = |p: &SheetPlan| last_fed.get(&p.id.job).is_some_and(|&l| p.id.page < l);
        let (kept, pending): (Vec<_>, Vec<_>) = std::mem::take(&mut self.committed)
            .into_iter()
            .partition(|(_, p)| p.feed_ns <= now_ns || before_fed(p));
        let enters = |p: &SheetPlan| {
            p.route
                .lanes
                .iter()
                .any(|&l| failed.contains(&self.path.lanes[l].module))
        };
        let (kept, lost): (Vec<_>, Vec<_>) = kept
            .into_iter()
            .partition(|(_, p)| p.feed_ns <= now_ns || !enters(p));
        for (_, p) in &lost {
            let why = "its route enters a failed module and a later page is fed already";
            report.unserved.push((p.id, why.into()));
        }
        for (_, p) in &kept {
            let crosses = p
                .route
                .lanes
                .iter()
                .zip(&p.waypoints[1..])
                .any(|(&l, w)| w.t_ns > now_ns && failed.contains(&self.path.lanes[l].module));
            if crosses {
                report
                    .unserved
                    .push((p.id, "in flight towards a failed module".into()));
            }
        }
        self.committed = kept;
        for &m in failed {
            if !self.avoid.contains(&m) {
                self.avoid.push(m);
            }
        }
        for (r, _) in &pending {
            if let Some(n) = self.answered.get_mut(&r.id.job) {
                *n = n.saturating_sub(1);
            }
        }
        // Withdrawn: the sheets to plan again, and those lost (their
        // planner forgets both; only the first are asked for again).
        let withdrawn: Vec<_> = pending
            .iter()
            .chain(&lost)
            .map(|(r, _)| json!({"job": r.id.job, "page": r.id.page}))
            .collect();
        self.link
            .send(&json!({"type": "replan", "now_s": secs(now_ns),
            "failed": ids(self.path, &self.avoid), "withdrawn": withdrawn}));
        for (r, _) in pending {
            // After `now` (as the built-in planner): a sheet fed at `now`
            // counts as fed by a later re-plan at the same time.
            match self.plan_from(&r, r.release_ns.max(now_ns.saturating_add(1))) {
                Ok(p) => report.replanned.push(p),
                Err(e) => report.unserved.push((r.id, e.to_string())),
            }
        }
        report
    }
}

fn no_route(id: SheetId, why: String) -> PlanError {
    PlanError::NoRoute {
        job: id.job,
        page: id.page,
        why,
    }
}

/// An answer that names a sheet must name the one asked about.
fn same_sheet(
    id: SheetId,
    job: Option<usize>,
    page: Option<usize>,
    what: &str,
) -> Result<(), String> {
    match (job, page) {
        (Some(j), _) if j != id.job => Err(format!("its answer to {what} is about job {j}")),
        (_, Some(p)) if p != id.page => Err(format!("its answer to {what} is about page {p}")),
        _ => Ok(()),
    }
}
