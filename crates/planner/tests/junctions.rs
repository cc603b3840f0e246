//! A director's gate guards its lanes' junction (the join's exit here) and
//! the half of each lane next to it: two sheets may be inside the join at
//! once on different lanes, but not pass that half within a sheet's
//! passage, the gap and the switch time. Each sheet is planned alone, on
//! one branch, and the second one's release sets when it reaches the
//! junction.

mod common;

use common::{Engine, Job, branches, requests};
use planner::verify::verify;
use planner::{BuiltinPlanner, Planner, PlannerConfig, SheetId, SheetPlan, SheetRequest};
use topology::{Ink, Junction, PaperPath};

/// `r` planned alone on the branch that avoids `avoid`.
fn alone(path: &PaperPath, r: &SheetRequest, avoid: &str) -> SheetPlan {
    let cfg = PlannerConfig {
        avoid: vec![path.module(avoid).expect("module")],
        ..PlannerConfig::default()
    };
    BuiltinPlanner::new(path, cfg).plan(r).expect("planned")
}

/// Position of the join's lane on `p`'s route.
fn join_lane(path: &PaperPath, p: &SheetPlan) -> usize {
    let join = path.module("join").expect("join");
    p.route
        .lanes
        .iter()
        .position(|&l| path.lanes[l].module == join)
        .expect("through the join")
}

/// When the lead reaches the join's exit, and the speed there (s, m/s).
fn at_junction(path: &PaperPath, p: &SheetPlan) -> (f64, f64) {
    let i = join_lane(path, p);
    assert_eq!(path.junction(p.route.lanes[i]), Junction::Exit);
    let w = &p.waypoints[i + 1];
    (w.t_ns as f64 * 1e-9, w.v)
}

/// When the lead enters the join, s.
fn entry_time(path: &PaperPath, p: &SheetPlan) -> f64 {
    p.waypoints[join_lane(path, p)].t_ns as f64 * 1e-9
}

#[test]
fn sheets_share_a_merge_but_not_its_junction() {
    let e = Engine {
        ink: Ink::Mono,
        speed: 1.5,
        image_ms: 1.0,
        len: 300.0,
    };
    let path = branches(300.0, 300.0, &e, 200.0);
    let job = Job {
        sheets: vec![(Ink::Mono, None)],
        start_ms: 0.0,
        spacing_ms: 0.0,
    };
    let mut r = requests(&[job.clone(), job], 0.2);
    let first = alone(&path, &r[0], "b1");
    let probe = alone(&path, &r[1], "a1");
    let (t1, v1) = at_junction(&path, &first);
    let (t2, _) = at_junction(&path, &probe);
    // The gate guards the last half of each lane (75 mm). The first
    // sheet's tail passes the junction at t1 + 0.2/v1; with the gap (20 mm)
    // and the switch time (5 ms), the second lead may enter that half
    // 10 ms after that, while the first sheet is still in the module.
    let clear = t1 + (0.2 + 0.02 + 0.075) / v1 + 0.005 + 0.010;
    let overlap = t1 + 0.1 / v1;
    let mut verdict = |at: f64| {
        r[1].release_ns = ((at - t2).max(0.0) * 1e9) as u64 + probe.feed_ns;
        let second = alone(&path, &r[1], "a1");
        assert_eq!(second.feed_ns, r[1].release_ns, "fed at its release");
        let mut second = second;
        second.id = SheetId { job: 1, page: 0 };
        let entry = entry_time(&path, &second);
        (
            verify(&path, &r, &[first.clone(), second], 0.02, false),
            entry,
        )
    };
    let (apart, entry) = verdict(clear);
    assert!(apart.is_empty(), "{apart:?}");
    // Both inside the join at once, on different lanes.
    assert!(entry < t1 + 0.2 / v1, "{entry} ≥ {}", t1 + 0.2 / v1);
    let (met, _) = verdict(overlap);
    assert!(met.iter().any(|v| v.contains("director 'join'")), "{met:?}");
}

/// On the PARC fixture the planner uses that freedom: simplex sheets from
/// the four engines merge onto highway 1 with two of them inside one
/// on-ramp at once, on its two lanes (each holding the gate only while it
/// passes the ramp's exit); the plans still verify.
#[test]
fn parc_sheets_share_on_ramps_on_different_lanes() {
    let spec = topology::parc::builtin("parc-hypermodular").expect("built-in fixture");
    let path = PaperPath::build(&spec).expect("valid fixture");
    let job = Job {
        sheets: vec![(Ink::Mono, None); 48],
        start_ms: 0.0,
        spacing_ms: 100.0,
    };
    let reqs = requests(&[job], 0.2794);
    let cfg = PlannerConfig::default();
    let mut planner = BuiltinPlanner::new(&path, cfg.clone());
    let plans: Vec<SheetPlan> = planner::plan_stream(&mut planner, &reqs)
        .into_iter()
        .map(|p| p.expect("planned"))
        .collect();
    let v = verify(&path, &reqs, &plans, cfg.min_gap_m, cfg.forward_only);
    assert!(v.is_empty(), "{v:?}");
    // (module, lane, lead in, trail out) of every director lane crossed,
    // measured on the closed loop.
    let lane_of = |id: SheetId, m: usize| {
        let p = plans.iter().find(|p| p.id == id).expect("plan");
        p.route
            .lanes
            .iter()
            .map(|&l| &path.lanes[l])
            .find(|l| l.module == m)
            .map(|l| l.index)
    };
    let stays: Vec<(usize, usize, f64, f64)> = planner::verify::stays(&path, &reqs, &plans, false)
        .into_iter()
        .filter(|s| {
            matches!(
                path.modules[s.module].kind,
                topology::ModuleKind::Director { .. }
            )
        })
        .filter_map(|s| Some((s.module, lane_of(s.sheet, s.module)?, s.enter_s, s.leave_s)))
        .collect();
    // Inside at once by more than the closed loop's sample (0.5 ms).
    let tol = 1e-3;
    let shared = stays.iter().enumerate().any(|(i, a)| {
        stays[i + 1..]
            .iter()
            .any(|b| a.0 == b.0 && a.1 != b.1 && a.2 < b.3 - tol && b.2 < a.3 - tol)
    });
    assert!(
        shared,
        "no two sheets inside one director on different lanes"
    );
}

/// A fork and a merge whose lanes have no nips (a sheet longer than them is
/// gripped before and after): the planner times the gap at the merge's gate at the lanes' nominal speed
/// (1000 m/s without nips: 20 µs for 20 mm), and so does the verifier. A
/// second sheet entering the guarded half 0.2 ms after the first trail
/// left it, plus the switch time, is not flagged; timed at 10 m/s, as the
/// verifier once did, the gap (1 ms) made them overlap.
#[test]
fn a_gate_on_lanes_without_nips_is_checked_at_the_planned_gap() {
    let e = Engine {
        ink: Ink::Mono,
        speed: 1.5,
        image_ms: 1.0,
        len: 300.0,
    };
    let mut path = branches(300.0, 300.0, &e, 300.0);
    for id in ["fork", "join"] {
        let m = path.module(id).expect("director");
        for l in path.modules[m].lanes.clone() {
            path.lanes[l].nips.clear();
        }
    }
    let job = Job {
        sheets: vec![(Ink::Mono, None)],
        start_ms: 0.0,
        spacing_ms: 0.0,
    };
    let mut r = requests(&[job.clone(), job], 0.3);
    let first = alone(&path, &r[0], "b1");
    let probe = alone(&path, &r[1], "a1");
    let (t1, v1) = at_junction(&path, &first);
    let (t2, _) = at_junction(&path, &probe);
    let clear = t1 + (0.3 + 0.075) / v1 + 0.005 + 0.000_2;
    r[1].release_ns = ((clear - t2).max(0.0) * 1e9) as u64 + probe.feed_ns;
    let mut second = alone(&path, &r[1], "a1");
    assert_eq!(second.feed_ns, r[1].release_ns, "fed at its release");
    second.id = SheetId { job: 1, page: 0 };
    let findings = verify(&path, &r, &[first, second], 0.02, false);
    assert!(findings.is_empty(), "{findings:?}");
}
