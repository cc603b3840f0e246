//! The verifier: its findings do not depend on how far from time zero a
//! plan lies, and come in the same order on every call.

mod common;

use common::plan_job;
use planner::verify::verify;
use planner::{PlannerConfig, SheetPlan, SheetRequest};
use topology::{Ink, PaperPath};

fn parc() -> PaperPath {
    let spec = topology::parc::builtin("parc-hypermodular").expect("built-in fixture");
    PaperPath::build(&spec).expect("valid fixture")
}

/// Four sheets (simplex and duplex) planned on the PARC fixture.
fn planned(path: &PaperPath) -> (Vec<SheetRequest>, Vec<SheetPlan>) {
    let sheets = vec![
        (Ink::Mono, None),
        (Ink::Colour, Some(Ink::Mono)),
        (Ink::Mono, None),
        (Ink::Mono, Some(Ink::Mono)),
    ];
    plan_job(path, sheets, 100.0)
}

/// Requests and plans moved `d` ns later.
fn shifted(
    reqs: &[SheetRequest],
    plans: &[SheetPlan],
    d: u64,
) -> (Vec<SheetRequest>, Vec<SheetPlan>) {
    let reqs = reqs
        .iter()
        .map(|r| SheetRequest {
            release_ns: r.release_ns + d,
            ..r.clone()
        })
        .collect();
    let plans = plans
        .iter()
        .map(|p| {
            let mut p = p.clone();
            p.feed_ns += d;
            p.done_ns += d;
            for w in &mut p.waypoints {
                w.t_ns += d;
            }
            p
        })
        .collect();
    (reqs, plans)
}

/// A plan 115 days (1e16 ns) or 31 years (1e18 ns) on is as clean as at
/// time zero: the closed-form test takes each transfer in its own time (in
/// absolute f64 seconds its windows rounded off and it reported dozens of
/// infeasible transfers).
#[test]
fn a_plan_far_from_time_zero_verifies_as_at_zero() {
    let path = parc();
    let (reqs, plans) = planned(&path);
    let cfg = PlannerConfig::default();
    assert!(verify(&path, &reqs, &plans, cfg.min_gap_m, true).is_empty());
    for d in [10_000_000_000_000_000, 1_000_000_000_000_000_000] {
        let (r, p) = shifted(&reqs, &plans, d);
        let found = verify(&path, &r, &p, cfg.min_gap_m, true);
        assert!(found.is_empty(), "{d} ns on: {found:?}");
    }
}

/// Sheets planned on top of each other break rules on many nips, gates
/// and engines; the verifier lists them in the same order every time (it
/// walked hash maps, whose order changes from one map to the next).
#[test]
fn findings_come_in_the_same_order_on_every_call() {
    let path = parc();
    let (reqs, mut plans) = planned(&path);
    // Every sheet fed with the first: all on top of each other.
    let t0 = plans[0].feed_ns;
    for p in &mut plans[1..] {
        let d = p.feed_ns - t0;
        p.feed_ns -= d;
        p.done_ns -= d;
        for w in &mut p.waypoints {
            w.t_ns -= d;
        }
    }
    let cfg = PlannerConfig::default();
    let first = verify(&path, &reqs, &plans, cfg.min_gap_m, true);
    assert!(first.len() > 10, "{first:?}");
    for _ in 0..8 {
        assert_eq!(verify(&path, &reqs, &plans, cfg.min_gap_m, true), first);
    }
}

/// A page with no plan (reported unplanned) leaves a gap at the output,
/// not an order violation; pages that do leave out of order still are one.
#[test]
fn a_page_without_a_plan_is_a_gap_not_an_order_violation() {
    let path = parc();
    let (reqs, plans) = planned(&path);
    assert!(plans.len() >= 4);
    // Page 1 unplanned: its request and plan left out.
    let keep = |id: planner::SheetId| id.page != 1;
    let asked: Vec<SheetRequest> = reqs.iter().filter(|r| keep(r.id)).cloned().collect();
    let kept: Vec<SheetPlan> = plans.iter().filter(|p| keep(p.id)).cloned().collect();
    let findings = verify(&path, &asked, &kept, 0.02, true);
    assert!(findings.is_empty(), "{findings:?}");
    // Pages 2 and 3 swapped at the tray: out of order, gap or not.
    let mut swapped = kept.clone();
    let (i, k) = (
        swapped.iter().position(|p| p.id.page == 2).expect("page 2"),
        swapped.iter().position(|p| p.id.page == 3).expect("page 3"),
    );
    let (a, b) = (swapped[i].done_ns, swapped[k].done_ns);
    swapped[i].done_ns = b;
    swapped[k].done_ns = a;
    let findings = verify(&path, &asked, &swapped, 0.02, true);
    assert!(
        findings.iter().any(|f| f.contains("page 2 follows page 3")),
        "{findings:?}"
    );
}
