//! A marking engine images at its process speed: while any part of a sheet
//! is in an engine, the sheet moves at that speed (not merely passes the
//! engine's ends at it). Checked on the plans through the verifier's
//! closed-loop reconstruction against the closed form, and the verifier's
//! own check against a plan that speeds through an engine.

mod common;

use common::{Job, requests};
use control::Law;
use planner::verify::{stays, verify};
use planner::{BuiltinPlanner, PlannerConfig, SheetPlan, SheetRequest, plan_stream};
use topology::{Ink, ModuleKind, PaperPath};

fn fixture(name: &str) -> PaperPath {
    let spec = topology::parc::builtin(name).expect("built-in fixture");
    PaperPath::build(&spec).expect("valid fixture")
}

fn plan(path: &PaperPath, sheets: Vec<(Ink, Option<Ink>)>) -> (Vec<SheetRequest>, Vec<SheetPlan>) {
    let job = Job {
        sheets,
        start_ms: 0.0,
        spacing_ms: 150.0,
    };
    let reqs = requests(&[job], 0.2794);
    let mut planner = BuiltinPlanner::new(path, PlannerConfig::default());
    let plans = plan_stream(&mut planner, &reqs)
        .into_iter()
        .map(|p| p.expect("every sheet planned"))
        .collect();
    (reqs, plans)
}

/// From the lead's entry into an engine until the trail leaves it, the
/// reconstructed sheet covers the engine's lane plus a sheet length at the
/// process speed: (lane + sheet) / v, to a millisecond.
#[test]
fn every_engine_stay_lasts_lane_plus_sheet_at_the_process_speed() {
    let path = fixture("parc-hypermodular");
    let sheets = [
        (Ink::Mono, Some(Ink::Mono)),
        (Ink::Colour, None),
        (Ink::Colour, Some(Ink::Mono)),
        (Ink::Mono, None),
    ]
    .repeat(3);
    let (reqs, plans) = plan(&path, sheets);
    let mut engine_stays = 0;
    for s in stays(&path, &reqs, &plans, true) {
        let ModuleKind::MarkingEngine {
            process_speed_mps, ..
        } = path.modules[s.module].kind
        else {
            continue;
        };
        let lane = path
            .lanes
            .iter()
            .find(|l| l.module == s.module)
            .expect("an engine lane");
        let expected = (lane.length_m + 0.2794) / process_speed_mps;
        let got = s.leave_s - s.enter_s;
        assert!(
            (got - expected).abs() < 1e-3,
            "sheet {:?} in '{}' for {got:.4} s, at the process speed {expected:.4} s",
            s.sheet,
            path.modules[s.module].id
        );
        engine_stays += 1;
    }
    // 6 duplex and 6 simplex sheets: 18 engine passes.
    assert_eq!(engine_stays, 18);
}

/// A plan that crosses the engine in 60 % of the time (a feasible forward
/// transfer, so only the process speed is broken) is reported, and the
/// planner's own plan is not.
#[test]
fn the_verifier_reports_a_sheet_that_speeds_through_an_engine() {
    let path = fixture("line-with-engine");
    let (reqs, plans) = plan(&path, vec![(Ink::Mono, None)]);
    let findings = verify(&path, &reqs, &plans, 0.02, true);
    assert!(findings.is_empty(), "{findings:?}");
    let mut fast = plans[0].clone();
    let i = fast
        .route
        .lanes
        .iter()
        .position(|&l| {
            matches!(
                path.modules[path.lanes[l].module].kind,
                ModuleKind::MarkingEngine { .. }
            )
        })
        .expect("the route crosses the engine");
    let dt = fast.waypoints[i + 1].t_ns - fast.waypoints[i].t_ns;
    let saved = dt - dt * 6 / 10;
    for w in &mut fast.waypoints[i + 1..] {
        w.t_ns -= saved;
    }
    fast.done_ns -= saved;
    fast.transfers[i].law = Law::Forward;
    let findings = verify(&path, &reqs, &[fast], 0.02, true);
    assert!(
        findings.iter().any(|f| f.contains("in engine 'engine'")),
        "{findings:?}"
    );
    assert!(
        !findings.iter().any(|f| f.contains("infeasible")),
        "{findings:?}"
    );
}
