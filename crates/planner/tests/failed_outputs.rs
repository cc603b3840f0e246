//! Failed outputs are not free: a job whose only working output another
//! job holds waits for it (found by review: both jobs' sheets were planned
//! towards the failed outputs at once, and the second job was dropped).

mod common;

use common::{Job, plan_every, requests};
use planner::verify::verify;
use planner::{BuiltinPlanner, PlannerConfig, SheetPlan};
use topology::{Ink, PaperPath};

#[test]
fn two_jobs_share_the_one_working_output_in_turn() {
    let spec = topology::parc::builtin("parc-hypermodular").expect("built-in fixture");
    let path = PaperPath::build(&spec).expect("valid fixture");
    let job = |start_ms| Job {
        sheets: vec![(Ink::Mono, None); 10],
        start_ms,
        spacing_ms: 250.0,
    };
    let reqs = requests(&[job(0.0), job(100.0)], 0.2794);
    let failed: Vec<usize> = ["output-2", "output-3"]
        .iter()
        .map(|o| path.module(o).expect("fixture"))
        .collect();
    let cfg = PlannerConfig {
        avoid: failed.clone(),
        ..PlannerConfig::default()
    };
    let mut planner = BuiltinPlanner::new(&path, cfg.clone());
    let plans: Vec<SheetPlan> = plan_every(&mut planner, &reqs);
    assert_eq!(plans.len(), 20);
    let findings = verify(&path, &reqs, &plans, cfg.min_gap_m, cfg.forward_only);
    assert!(findings.is_empty(), "{findings:?}");
    let one = path.module("output-1").expect("fixture");
    assert!(plans.iter().all(|p| p.output == one));
    // One job after the other at the one output.
    let last_a = plans
        .iter()
        .filter(|p| p.id.job == 0)
        .map(|p| p.done_ns)
        .max();
    let first_b = plans
        .iter()
        .filter(|p| p.id.job == 1)
        .map(|p| p.done_ns)
        .min();
    assert!(last_a < first_b, "{last_a:?} {first_b:?}");
}
