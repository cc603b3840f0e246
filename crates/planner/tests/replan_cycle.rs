//! A re-plan keeps the cycles of jobs it does not stop: the sheets planned
//! after it land where they would have without it.

mod common;

use common::{Job, plan_every, requests};
use planner::verify::verify;
use planner::{BuiltinPlanner, Planner, PlannerConfig, SheetPlan, SheetRequest};
use topology::{Ink, PaperPath};

fn parc() -> PaperPath {
    let spec = topology::parc::builtin("parc-hypermodular").expect("built-in fixture");
    PaperPath::build(&spec).expect("valid fixture")
}

/// Plans a 48-sheet duplex job on its cycle sheet by sheet; after the
/// first 24 are fed, re-plans with `failed` (if any) and plans the rest.
fn plan_with_replan(path: &PaperPath, failed: Option<&str>) -> (Vec<SheetPlan>, usize, usize) {
    let job = Job {
        sheets: vec![(Ink::Mono, Some(Ink::Mono)); 48],
        start_ms: 0.0,
        spacing_ms: 100.0,
    };
    let reqs: Vec<SheetRequest> = requests(&[job], 0.2794);
    let mut planner = BuiltinPlanner::new(path, PlannerConfig::default());
    planner.prepare(&reqs);
    planner.anticipate(&reqs);
    assert_eq!(planner.cycles().len(), 1, "the job goes on a cycle");
    let first: Vec<SheetPlan> = reqs[..24]
        .iter()
        .map(|r| planner.plan(r).expect("planned"))
        .collect();
    let mut unserved = 0;
    if let Some(m) = failed {
        let now = first.iter().map(|p| p.feed_ns).max().unwrap_or(0) + 1;
        let m = path.module(m).expect("a module of the fixture");
        let report = planner.replan(now, &[m]);
        // Every sheet planned so far is fed: nothing to plan again.
        assert!(report.replanned.is_empty());
        unserved = report.unserved.len();
    }
    let cycles = planner.cycles().len();
    for r in &reqs[24..] {
        planner.plan(r).expect("planned");
    }
    let plans: Vec<SheetPlan> = planner.plans().cloned().collect();
    let cfg = PlannerConfig::default();
    let findings = verify(path, &reqs, &plans, cfg.min_gap_m, cfg.forward_only);
    assert!(findings.is_empty(), "{findings:?}");
    (plans, cycles, unserved)
}

#[test]
fn a_replan_elsewhere_leaves_a_job_on_its_cycle() {
    let path = parc();
    let (undisturbed, _, _) = plan_with_replan(&path, None);
    // The job leaves by output-1: output-3 failing changes none of its routes.
    let (replanned, cycles, unserved) = plan_with_replan(&path, Some("output-3"));
    assert_eq!(unserved, 0);
    assert_eq!(cycles, 1, "the cycle survives the re-plan");
    assert_eq!(replanned, undisturbed);
}

#[test]
fn a_replan_that_fails_a_module_on_the_cycle_drops_it_and_routes_around() {
    let path = parc();
    let (undisturbed, _, _) = plan_with_replan(&path, None);
    // An engine of the cycle's routes fails (sheets in flight to it are
    // lost): the rest is planned without it.
    let engine = undisturbed[30].engines[0];
    let id = path.modules[engine].id.clone();
    let (replanned, cycles, _) = plan_with_replan(&path, Some(&id));
    assert_eq!(cycles, 0, "the cycle used {id}");
    for p in &replanned[24..] {
        assert!(!p.engines.contains(&engine), "page {} uses {id}", p.id.page);
    }
}

#[test]
fn a_replan_frees_the_output_of_a_job_whose_sheets_are_all_kept() {
    // A short simplex job, then a duplex job on its cycle to the same
    // output; re-planned (nothing failed) once the first job is fed whole:
    // the second job goes on where it was, not sheet by sheet behind a
    // stale hold of the finished job on their output.
    let path = parc();
    let jobs = [
        Job {
            sheets: vec![(Ink::Mono, None); 10],
            start_ms: 0.0,
            spacing_ms: 100.0,
        },
        Job {
            sheets: vec![(Ink::Mono, Some(Ink::Mono)); 40],
            start_ms: 3000.0,
            spacing_ms: 100.0,
        },
    ];
    let reqs = requests(&jobs, 0.2794);
    let cfg = PlannerConfig::default();
    let mut planner = BuiltinPlanner::new(&path, cfg.clone());
    let before: Vec<SheetPlan> = plan_every(&mut planner, &reqs);
    assert!(
        planner.cycles().iter().any(|c| c.0 == 1),
        "the duplex job is on a cycle"
    );
    let fed_first = before
        .iter()
        .filter(|p| p.id.job == 0)
        .map(|p| p.feed_ns)
        .max();
    let now = fed_first.unwrap_or(0) + 1;
    let report = planner.replan(now, &[]);
    assert!(report.unserved.is_empty(), "{:?}", report.unserved);
    let after: Vec<SheetPlan> = planner.plans().cloned().collect();
    let findings = verify(&path, &reqs, &after, cfg.min_gap_m, cfg.forward_only);
    assert!(findings.is_empty(), "{findings:?}");
    let last = |ps: &[SheetPlan]| ps.iter().map(|p| p.done_ns).max().unwrap_or(0);
    assert_eq!(
        last(&after),
        last(&before),
        "re-planned {}",
        report.replanned.len()
    );
}

/// Two re-plans in a row, each with another engine failed: the second
/// planner inherits the first's resource index (which the first re-plan's
/// new routes grew), and the sheets each keeps — fed before it, on holds
/// compiled against the table of the planner that planned them — still
/// block the sheets planned after it: the whole verifies clean, and no
/// sheet planned after a re-plan enters an engine failed by then.
#[test]
fn two_replans_in_a_row_keep_every_earlier_sheet_in_the_way() {
    let path = parc();
    let sheets = [
        (Ink::Mono, Some(Ink::Colour)),
        (Ink::Colour, None),
        (Ink::Mono, None),
    ]
    .repeat(12);
    let job = Job {
        sheets,
        start_ms: 0.0,
        spacing_ms: 150.0,
    };
    let reqs: Vec<SheetRequest> = requests(&[job], 0.2794);
    let mut planner = BuiltinPlanner::new(&path, PlannerConfig::default());
    let mut plans: Vec<SheetPlan> = plan_every(&mut planner, &reqs);
    let mut failed = Vec::new();
    let mut unserved = Vec::new();
    for (k, engine) in ["engine-2", "engine-4"].into_iter().enumerate() {
        let done = plans.iter().map(|p| p.done_ns).max().unwrap_or(0);
        let now = done * (k as u64 + 1) / 4;
        failed.push(path.module(engine).expect("an engine of the fixture"));
        let report = planner.replan(now, &failed);
        assert!(
            !report.replanned.is_empty(),
            "re-plan {k} plans sheets again"
        );
        unserved.extend(report.unserved.iter().map(|u| u.0));
        for p in &report.replanned {
            let enters = |&l: &usize| failed.contains(&path.lanes[l].module);
            assert!(
                !p.route.lanes.iter().any(enters),
                "{:?} enters a failed engine",
                p.id
            );
        }
        plans = planner.plans().cloned().collect();
    }
    // Every sheet is kept, planned again, or reported unserved (fed
    // already towards an engine that failed), none twice.
    for r in &reqs {
        let planned = plans.iter().filter(|p| p.id == r.id).count();
        assert!(planned == 1 || unserved.contains(&r.id), "{:?} lost", r.id);
        assert!(planned <= 1, "{:?} planned twice", r.id);
    }
    let cfg = PlannerConfig::default();
    let kept: Vec<SheetRequest> = reqs
        .iter()
        .filter(|r| plans.iter().any(|p| p.id == r.id))
        .cloned()
        .collect();
    let findings = verify(&path, &kept, &plans, cfg.min_gap_m, cfg.forward_only);
    assert!(findings.is_empty(), "{findings:?}");
}
