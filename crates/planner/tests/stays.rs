//! `verify::stays` (who holds which module when, for charts) against the
//! plans' own waypoints and, where a sheet runs at one speed, closed forms.

mod common;

use common::{Job, plan_every, requests};
use planner::verify::stays;
use planner::{BuiltinPlanner, PlannerConfig, SheetPlan};
use topology::{Ink, PaperPath};

#[test]
fn stays_start_at_the_waypoints_and_last_a_sheet_length_more() {
    let spec = topology::parc::builtin("parc-hypermodular").expect("built-in fixture");
    let path = PaperPath::build(&spec).expect("valid fixture");
    let sheets = [(Ink::Mono, Some(Ink::Colour)), (Ink::Colour, None)].repeat(4);
    let job = Job {
        sheets,
        start_ms: 0.0,
        spacing_ms: 200.0,
    };
    let sheet_m = 0.2794;
    let reqs = requests(&[job], sheet_m);
    let mut planner = BuiltinPlanner::new(&path, PlannerConfig::default());
    let plans: Vec<SheetPlan> = plan_every(&mut planner, &reqs);
    let all = stays(&path, &reqs, &plans, false);
    assert_eq!(
        all.len(),
        plans.iter().map(|p| p.route.lanes.len()).sum::<usize>()
    );
    assert!(
        all.windows(2)
            .all(|w| (w[0].module, w[0].enter_s) <= (w[1].module, w[1].enter_s))
    );
    let mut constant = 0;
    for p in &plans {
        let mine: Vec<_> = all.iter().filter(|s| s.sheet == p.id).collect();
        for (i, &lane) in p.route.lanes.iter().enumerate() {
            let m = path.lanes[lane].module;
            let (a, b) = (p.waypoints[i], p.waypoints[i + 1]);
            let stay = mine
                .iter()
                .find(|s| s.module == m && (s.enter_s - a.t_ns as f64 * 1e-9).abs() < 1e-9)
                .expect("a stay entering at the waypoint");
            assert!(stay.leave_s >= b.t_ns as f64 * 1e-9 - 1e-3);
            // Lead at one speed v from the entry to a sheet length past the
            // exit (every waypoint at v, every transfer capped at v and as
            // long as at v throughout): the stay lasts (lane + sheet) / v.
            let reach = b.s_m + sheet_m;
            let Some(last) = p.waypoints.iter().position(|w| w.s_m >= reach - 1e-9) else {
                continue;
            };
            let at_peak = (i..=last).all(|k| (p.waypoints[k].v - a.v).abs() < 1e-9)
                && (i..last).all(|k| {
                    let (w0, w1) = (p.waypoints[k], p.waypoints[k + 1]);
                    let dt = (w1.t_ns - w0.t_ns) as f64 * 1e-9;
                    (p.transfers[k].v_max - a.v).abs() < 1e-9
                        && (dt - (w1.s_m - w0.s_m) / a.v).abs() < 1e-6
                });
            if at_peak && a.v > 0.0 {
                let expected = (reach - a.s_m) / a.v;
                let got = stay.leave_s - stay.enter_s;
                assert!(
                    (got - expected).abs() < 1e-3,
                    "{}: {got} s vs {expected} s",
                    path.modules[m].id
                );
                constant += 1;
            }
        }
    }
    // Enough of them to mean something (32 on this plan, whose cycle
    // sends some sheets round slower routes).
    assert!(
        constant >= 24,
        "only {constant} constant-speed stays checked"
    );
}

/// `verify::audit`'s stays (from the reconstruction its violations come
/// from; `verify_sharing` is its violations) are `stays`', under either
/// sharing rule, on a clean plan and on one a sheet of which was moved onto
/// another's time; its violations are none, then some.
#[test]
fn an_audit_finds_what_the_verifier_and_the_stays_find_apart() {
    use planner::verify::{Sharing, audit};
    let spec = topology::parc::builtin("parc-hypermodular").expect("built-in fixture");
    let path = PaperPath::build(&spec).expect("valid fixture");
    let job = Job {
        sheets: [(Ink::Mono, None), (Ink::Colour, Some(Ink::Mono))].repeat(3),
        start_ms: 0.0,
        spacing_ms: 150.0,
    };
    let reqs = requests(&[job], 0.2794);
    let mut planner = BuiltinPlanner::new(&path, PlannerConfig::default());
    let clean: Vec<SheetPlan> = plan_every(&mut planner, &reqs);
    let mut clashing = clean.clone();
    let (t1, t0) = (clashing[1].feed_ns, clashing[0].feed_ns);
    for w in &mut clashing[1].waypoints {
        w.t_ns = w.t_ns - t1 + t0;
    }
    clashing[1].feed_ns = t0;
    for plans in [&clean, &clashing] {
        for sharing in [Sharing::Fixture, Sharing::Domain] {
            let a = audit(&path, &reqs, plans, 0.02, false, sharing);
            assert_eq!(a.stays, stays(&path, &reqs, plans, false));
        }
    }
    assert!(
        audit(&path, &reqs, &clean, 0.02, false, Sharing::Fixture)
            .violations
            .is_empty()
    );
    assert!(
        !audit(&path, &reqs, &clashing, 0.02, false, Sharing::Fixture)
            .violations
            .is_empty()
    );
}
