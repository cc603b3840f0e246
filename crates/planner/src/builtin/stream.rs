//! Planning a stream of requests online, in release order.

use super::BuiltinPlanner;
use crate::plan::{PlanError, Planner, SheetPlan};
use crate::request::SheetRequest;
use std::collections::HashMap;

/// Plans a stream of requests online, in release order; a sheet whose
/// output is held by another job waits until that job is fully planned.
pub fn plan_stream(
    planner: &mut BuiltinPlanner<'_>,
    requests: &[SheetRequest],
) -> Vec<Result<SheetPlan, PlanError>> {
    plan_stream_timed(planner, requests, || 0).0
}

/// [`plan_stream`], also returning each sheet's planning time (ns) as read
/// from `clock` (the caller's: this crate reads no clock of its own).
pub fn plan_stream_timed(
    planner: &mut BuiltinPlanner<'_>,
    requests: &[SheetRequest],
    clock: impl Fn() -> u64,
) -> (Vec<Result<SheetPlan, PlanError>>, Vec<u64>) {
    let mut times = vec![0u64; requests.len()];
    planner.prepare(requests);
    let mut order: Vec<usize> = (0..requests.len()).collect();
    order.sort_by_key(|&i| (requests[i].release_ns, requests[i].id));
    let mut results: Vec<Option<Result<SheetPlan, PlanError>>> = vec![None; requests.len()];
    let mut waiting: Vec<usize> = Vec::new();
    let mut job_next: HashMap<usize, usize> = HashMap::new();
    // Sheets not yet planned, per job and in all; jobs looked at mid-job.
    let mut unplanned: HashMap<usize, usize> = HashMap::new();
    for r in requests {
        *unplanned.entry(r.id.job).or_insert(0) += 1;
    }
    let mut unplanned_all = requests.len();
    let mut looked: Vec<usize> = Vec::new();
    let mut run = |i: usize,
                   planner: &mut BuiltinPlanner<'_>,
                   results: &mut Vec<Option<Result<SheetPlan, PlanError>>>| {
        let t = clock();
        let r = &requests[i];
        let mine = unplanned.get(&r.id.job).copied().unwrap_or(0);
        if r.id.page > 0
            && planner.config.cycles
            && unplanned_all == mine
            && !planner.cycles.contains_key(&r.id.job)
            && !looked.contains(&r.id.job)
        {
            // Every other job is planned: from this page on the job has
            // the printer to itself, so look ahead at the rest of it.
            looked.push(r.id.job);
            let mut rest: Vec<SheetRequest> = requests
                .iter()
                .filter(|q| q.id.job == r.id.job && q.id.page >= r.id.page)
                .cloned()
                .collect();
            rest.sort_by_key(|q| q.id.page);
            planner.anticipate(&rest);
        }
        if r.id.page == 0 && planner.config.cycles {
            // A job is known whole when it arrives: look ahead at it, if it
            // has the printer to itself (no other job's sheets released
            // while its own are).
            let mut job: Vec<SheetRequest> = requests
                .iter()
                .filter(|q| q.id.job == r.id.job)
                .cloned()
                .collect();
            job.sort_by_key(|q| q.id.page);
            let (first, last) = (job[0].release_ns, job[job.len() - 1].release_ns);
            let alone = requests
                .iter()
                .filter(|q| q.id.job != r.id.job)
                .all(|q| q.release_ns < first || q.release_ns > last);
            if alone {
                // Looked at whole: not again mid-job.
                looked.push(r.id.job);
                planner.anticipate(&job);
            }
        }
        results[i] = Some(planner.plan(r));
        times[i] = clock().saturating_sub(t);
        unplanned_all -= 1;
        if let Some(n) = unplanned.get_mut(&r.id.job) {
            *n -= 1;
        }
    };
    for i in order {
        waiting.push(i);
        loop {
            let ready = waiting.iter().position(|&w| {
                let r = &requests[w];
                job_next.get(&r.id.job).copied().unwrap_or(0) == r.id.page && planner.output_free(r)
            });
            let Some(k) = ready else { break };
            let w = waiting.remove(k);
            run(w, planner, &mut results);
            *job_next.entry(requests[w].id.job).or_insert(0) += 1;
        }
    }
    // Whatever still waits (its job's earlier pages failed, or its output
    // never came free) is planned now, and fails with the reason.
    for w in waiting {
        run(w, planner, &mut results);
    }
    (
        // Each index is run once above; a request somehow never run is
        // reported unplanned, not a panic.
        results
            .into_iter()
            .zip(requests)
            .map(|(r, q)| {
                r.unwrap_or_else(|| {
                    Err(PlanError::NoRoute {
                        job: q.id.job,
                        page: q.id.page,
                        why: "never planned".into(),
                    })
                })
            })
            .collect(),
        times,
    )
}
