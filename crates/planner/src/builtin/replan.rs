//! The built-in planner as a [`Planner`]: planning one sheet (on its job's
//! cycle, else sheet by sheet) and re-planning after modules fail.

use super::{BuiltinPlanner, Choice};
use crate::plan::{PlanError, Planner, Replan, SheetPlan};
use crate::request::SheetRequest;
use std::collections::HashMap;
use topology::ModuleIx;

impl Planner for BuiltinPlanner<'_> {
    fn plan(&mut self, r: &SheetRequest) -> Result<SheetPlan, PlanError> {
        let choice = match self.cyclic(r) {
            Some(c) => c,
            None => self.greedy(r)?,
        };
        let Choice {
            candidate,
            shifts,
            evaluations,
            cut,
            ..
        } = choice;
        Ok(self.commit(r, &candidate, shifts, evaluations, cut))
    }

    fn replan(&mut self, now_ns: u64, failed: &[ModuleIx]) -> Replan {
        let committed = std::mem::take(&mut self.committed);
        let mut config = self.config.clone();
        config.avoid.extend_from_slice(failed);
        let mut fresh = BuiltinPlanner::new(self.path, config);
        // The same resource index: the kept sheets' and cycles' compiled
        // holds stay valid in the fresh table.
        fresh.reservations = self.reservations.emptied();
        let mut report = Replan::default();
        let mut pending = Vec::new();
        // A sheet not yet fed keeps its plan when a later page of its job is
        // fed already: planned again, it could only reach the tray after
        // that page (page order would break).
        let mut last_fed: HashMap<usize, usize> = HashMap::new();
        for plan in committed
            .iter()
            .map(|c| &c.plan)
            .filter(|p| p.feed_ns <= now_ns)
        {
            let page = last_fed.entry(plan.id.job).or_insert(plan.id.page);
            *page = (*page).max(plan.id.page);
        }
        let mut sheets: HashMap<usize, usize> = HashMap::new();
        for kept in committed {
            let (r, plan) = (&kept.request, &kept.plan);
            let before_fed = last_fed.get(&r.id.job).is_some_and(|&p| r.id.page < p);
            if plan.feed_ns > now_ns && !before_fed {
                pending.push(r.clone());
                continue;
            }
            let enters = |&l: &usize| failed.contains(&self.path.lanes[l].module);
            if plan.feed_ns > now_ns && plan.route.lanes.iter().any(enters) {
                let why = "its route enters a failed module and a later page is fed already";
                report.unserved.push((plan.id, why.into()));
                // Done for its job: the job's output is not held for it.
                *fresh.planned.entry(plan.id.job).or_insert(0) += 1;
                sheets.insert(plan.id.job, r.job_sheets);
                continue;
            }
            let crosses = plan
                .route
                .lanes
                .iter()
                .zip(&plan.waypoints[1..])
                .any(|(&l, w)| w.t_ns > now_ns && failed.contains(&self.path.lanes[l].module));
            if crosses {
                report
                    .unserved
                    .push((plan.id, "in flight towards a failed module".into()));
            }
            let last = kept.commit_into(&mut fresh.reservations);
            fresh.horizon = fresh.horizon.max(last);
            let last = fresh.last_arrival.entry(plan.output).or_insert(0);
            *last = (*last).max(plan.done_ns);
            fresh.job_output.insert(plan.id.job, plan.output);
            *fresh.planned.entry(plan.id.job).or_insert(0) += 1;
            sheets.insert(plan.id.job, r.job_sheets);
            if fresh.planned[&plan.id.job] < r.job_sheets {
                fresh.lock.insert(plan.output, plan.id.job);
            }
            fresh.committed.push(kept);
        }
        // A job whose sheets are all kept (or lost) holds no output.
        let done = |j: &usize| fresh.planned.get(j) >= sheets.get(j);
        let finished: Vec<usize> = sheets.keys().copied().filter(done).collect();
        fresh.lock.retain(|_, j| !finished.contains(j));
        for r in &mut pending {
            // Nothing not yet fed can be fed before now.
            r.release_ns = r.release_ns.max(now_ns + 1);
        }
        // A job's cycle stays (its grid goes on from the sheets it keeps)
        // unless one of its routes enters a failed module; a job without
        // one may get a new one.
        if fresh.config.cycles {
            for (&job, cycle) in &self.cycles {
                let enters = cycle.slots.iter().any(|(c, _)| {
                    c.route
                        .lanes
                        .iter()
                        .any(|&l| failed.contains(&self.path.lanes[l].module))
                });
                if !enters {
                    fresh.cycles.insert(job, cycle.clone());
                }
            }
        }
        if !pending.iter().any(|r| fresh.cycles.contains_key(&r.id.job)) {
            fresh.anticipate_pending(&mut pending);
        }
        for r in pending {
            match fresh.plan(&r) {
                Ok(p) => report.replanned.push(p),
                Err(e) => report.unserved.push((r.id, e.to_string())),
            }
        }
        *self = fresh;
        report
    }
}
