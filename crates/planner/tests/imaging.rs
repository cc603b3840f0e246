//! A marking engine images at its process speed: while any part of a sheet
//! is in an engine, the sheet moves at that speed (not merely passes the
//! engine's ends at it). Checked on the plans through the verifier's
//! closed-loop reconstruction against the closed form, and the verifier's
//! own check against a plan that speeds through an engine.

mod common;

use common::plan_job;
use control::Law;
use planner::verify::{stays, verify};
use planner::{SheetPlan, SheetRequest};
use topology::{Ink, ModuleKind, PaperPath};

fn fixture(name: &str) -> PaperPath {
    let spec = topology::parc::builtin(name).expect("built-in fixture");
    PaperPath::build(&spec).expect("valid fixture")
}

fn plan(path: &PaperPath, sheets: Vec<(Ink, Option<Ink>)>) -> (Vec<SheetRequest>, Vec<SheetPlan>) {
    plan_job(path, sheets, 150.0)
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

/// Feeder, transport, a 280 mm engine at 0.5 m/s, then `after` (modules
/// from port `p.e0` to port `p.after`), a transport and the output.
fn after_engine(after: Vec<topology::ModuleSpec>) -> PaperPath {
    use common::{Engine, build, engine, lane, module, transport};
    let (a, v) = (10.0, 1.5);
    let e = Engine {
        ink: Ink::Mono,
        speed: 0.5,
        image_ms: 600.0,
        len: 280.0,
    };
    let feeder = ModuleKind::Feeder {
        feed_interval_ms: 0.0,
        presents: topology::Side::Front,
    };
    let output = ModuleKind::Output {
        capacity_sheets: 0,
        facing: None,
    };
    let mut ms = vec![
        module(
            "feeder",
            feeder,
            vec![lane(None, Some("p.feed"), 200.0, 2, a, v)],
        ),
        transport("t0", "p.feed", "p.t0", 200.0, a, v),
        engine("e0", "p.t0", "p.e0", &e, a, v),
    ];
    ms.extend(after);
    ms.push(transport("t9", "p.after", "p.t9", 200.0, a, v));
    ms.push(module(
        "output",
        output,
        vec![lane(Some("p.t9"), None, 200.0, 2, a, v)],
    ));
    build(279.4, ms)
}

fn inverter(id: &str, from: &str, to: &str, len: f64, dwell_ms: f64) -> topology::ModuleSpec {
    let kind = ModuleKind::Inverter { dwell_ms };
    common::module(
        id,
        kind,
        vec![common::lane(Some(from), Some(to), len, 2, 10.0, 1.5)],
    )
}

/// Planned, and the verifier finds nothing (the process speed included).
fn plans_cleanly(path: &PaperPath) {
    let (reqs, plans) = plan(path, vec![(Ink::Mono, None), (Ink::Mono, None)]);
    let findings = verify(path, &reqs, &plans, 0.02, true);
    assert!(findings.is_empty(), "{findings:?}");
}

/// An inverter wholly inside the stretch the trail is still in the engine
/// (both its ports at the process speed): the sheet crosses it at that
/// speed and the dwell is the inverter's own time, not a slow-down.
#[test]
fn a_dwell_while_the_trail_is_in_the_engine_is_the_inverters_time() {
    let path = after_engine(vec![inverter("inv", "p.e0", "p.after", 140.0, 300.0)]);
    plans_cleanly(&path);
}

/// The trail leaves the engine inside an inverter with a dwell: the sheet
/// is still planned (the CAIF leg coasts, then spends the dwell), where the
/// first version of the fix gave up on the route.
#[test]
fn a_dwell_in_the_leg_where_the_trail_leaves_still_plans() {
    let path = after_engine(vec![
        common::transport("n1", "p.e0", "p.n1", 100.0, 10.0, 1.5),
        inverter("inv", "p.n1", "p.after", 250.0, 100.0),
    ]);
    plans_cleanly(&path);
}

/// A lane with its own transit time right after the engine keeps it; the
/// verifier does not hold it to the process speed.
#[test]
fn a_timed_lane_after_the_engine_keeps_its_transit_time() {
    let mut timed = common::transport("n1", "p.e0", "p.after", 200.0, 10.0, 1.5);
    timed.lanes[0].transit_ms = Some(700.0);
    let path = after_engine(vec![timed]);
    plans_cleanly(&path);
}
