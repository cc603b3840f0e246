//! Cyclic plans of repeating jobs on the PARC fixture: verified by the
//! independent checker, in order, and (deterministically) at the figures
//! the issue notes report; and the modulo self-collision test against a
//! brute-force check.

mod common;

use common::{Job, MIXED, plan_every, requests, steady_ppm};
use planner::reserve::{Hold, Reservations, Resource};
use planner::verify::verify;
use planner::{
    BuiltinPlanner, Planner, PlannerConfig, SheetPlan, SheetRequest, plan_stream, throughput_bound,
};
use proptest::prelude::*;
use topology::{Ink, PaperPath};

fn parc() -> PaperPath {
    let spec = topology::parc::builtin("parc-hypermodular").expect("built-in fixture");
    PaperPath::build(&spec).expect("valid fixture")
}

/// Plans one job of `sheets` released 10 per second; returns the plans,
/// the verifier's findings and the steady throughput against the bound.
fn plan_job(sheets: Vec<(Ink, Option<Ink>)>) -> (Vec<SheetPlan>, Vec<String>, f64, f64) {
    let cfg = PlannerConfig {
        max_evaluations: 16,
        ..PlannerConfig::default()
    };
    plan_job_with(sheets, cfg)
}

fn plan_job_with(
    sheets: Vec<(Ink, Option<Ink>)>,
    cfg: PlannerConfig,
) -> (Vec<SheetPlan>, Vec<String>, f64, f64) {
    let path = parc();
    let job = Job {
        sheets,
        start_ms: 0.0,
        spacing_ms: 100.0,
    };
    let reqs = requests(&[job], 0.2794);
    let mut planner = BuiltinPlanner::new(&path, cfg.clone());
    let plans: Vec<SheetPlan> = plan_every(&mut planner, &reqs);
    let findings = verify(&path, &reqs, &plans, cfg.min_gap_m, cfg.forward_only);
    let bound = throughput_bound(&path, &reqs, cfg.min_gap_m, &cfg.avoid).sheets_per_min;
    (plans.clone(), findings, steady_ppm(&plans), bound)
}

fn in_page_order(plans: &[SheetPlan]) -> bool {
    let mut by_page: Vec<&SheetPlan> = plans.iter().collect();
    by_page.sort_by_key(|p| p.id.page);
    by_page.windows(2).all(|w| w[0].done_ns < w[1].done_ns)
}

/// Cycles of a planner: (job, sheets per cycle, period ns, first page).
type Cycles = Vec<(usize, usize, u64, usize)>;

/// Plans `reqs` with `cfg`: every sheet planned, none of the verifier's
/// findings, every job in page order; the plans and the cycles used.
fn plan_checked(
    path: &PaperPath,
    reqs: &[SheetRequest],
    cfg: &PlannerConfig,
) -> (Vec<SheetPlan>, Cycles) {
    let mut planner = BuiltinPlanner::new(path, cfg.clone());
    let plans: Vec<SheetPlan> = plan_stream(&mut planner, reqs)
        .into_iter()
        .map(|p| p.expect("every sheet planned"))
        .collect();
    let findings = verify(path, reqs, &plans, cfg.min_gap_m, cfg.forward_only);
    assert!(findings.is_empty(), "{findings:?}");
    let jobs = reqs.iter().map(|r| r.id.job + 1).max().unwrap_or(0);
    for job in 0..jobs {
        let mine: Vec<SheetPlan> = plans.iter().filter(|p| p.id.job == job).cloned().collect();
        assert!(in_page_order(&mine), "job {job}");
    }
    (plans, planner.cycles())
}

/// Turned over at the engines (front in the left column of engines, back
/// in the right), duplex sheets need not take the return path, whose one
/// inverter would bound the job at 88.3 ppm. Each engine's inverting exit stops the
/// sheet and holds it about 1.08 s (in at the process speed until the trail
/// has left the engine, stop, dwell, out), so those exits bind: 111 ppm on
/// 96 sheets (the engines' bound, 175 ppm, ignores them).
#[test]
fn a_duplex_job_is_turned_over_at_the_engines() {
    let (plans, findings, ppm, bound) = plan_job(vec![(Ink::Mono, Some(Ink::Mono)); 96]);
    assert!(findings.is_empty(), "{findings:?}");
    assert!(in_page_order(&plans));
    // Round the return path alone, its one inverter would bound the job.
    let path = parc();
    let exits: Vec<usize> = (1..=4)
        .map(|e| path.module(&format!("engine-{e}-to-hw2")).expect("fixture"))
        .collect();
    let eight = requests(
        &[Job {
            sheets: vec![(Ink::Mono, Some(Ink::Mono)); 8],
            start_ms: 0.0,
            spacing_ms: 100.0,
        }],
        0.2794,
    );
    let return_only = throughput_bound(&path, &eight, 0.02, &exits).sheets_per_min;
    assert!(
        ppm >= 1.2 * return_only,
        "{ppm:.1} ppm; round the return path at most {return_only:.1} (bound {bound:.1})"
    );
    let inverter = path.module("inverter").expect("fixture");
    let by_return = plans
        .iter()
        .filter(|p| {
            p.route
                .lanes
                .iter()
                .any(|&l| path.lanes[l].module == inverter)
        })
        .count();
    // The cycle also sends some round the return path, a third inverter
    // (its engine assignments, `cycle/assign.rs`), but at most half.
    assert!(
        by_return <= plans.len() / 2,
        "{by_return} of {} round the return path",
        plans.len()
    );
}

/// The mixed job's pattern: mono and colour, simplex and duplex.
fn mixed(n: usize) -> Vec<(Ink, Option<Ink>)> {
    MIXED.iter().copied().cycle().take(n).collect()
}

/// The first `n` sheets of the mixed job, released 10 per second.
fn mixed_job(n: usize) -> Vec<SheetRequest> {
    let job = Job {
        sheets: mixed(n),
        start_ms: 0.0,
        spacing_ms: 100.0,
    };
    requests(&[job], 0.2794)
}

/// With the search off, the mixed job keeps the greedy placement's cycle
/// (132 ppm on 240 sheets, 66 % of the bound; with the search: 83 %, see
/// below).
#[test]
fn the_cycle_search_can_be_turned_off() {
    let cfg = PlannerConfig {
        max_evaluations: 16,
        cycle_search: 0,
        ..PlannerConfig::default()
    };
    let (plans, findings, ppm, bound) = plan_job_with(mixed(96), cfg);
    assert!(findings.is_empty(), "{findings:?}");
    assert!(in_page_order(&plans));
    assert!(
        ppm < 0.72 * bound,
        "{ppm:.1} ppm against a bound of {bound:.1}: the search ran"
    );
}

#[test]
fn the_mixed_job_follows_its_cycle_without_violations() {
    let (plans, findings, ppm, bound) = plan_job(mixed(96));
    assert!(findings.is_empty(), "{findings:?}");
    assert!(in_page_order(&plans));
    // On its cycle the planner reaches 180.9 ppm on 240 such sheets (bound
    // 200.4, the output's; 131.6 with the greedy placement alone, 166.9
    // with the search but no other engine assignments, 83.3 %, and 178.8
    // when assignments with an engine imaging over 90 % of the period were
    // skipped unsearched). The floor fails with that rule.
    assert!(
        ppm >= 0.896 * bound,
        "{ppm:.1} ppm against a bound of {bound:.1}"
    );
}

/// The engine assignments tried after the search shorten the mixed job's
/// cycle (2.874 s without them, 2.651 s with the default 12); 0 keeps the
/// search's own.
#[test]
fn engine_assignments_after_the_search_shorten_the_mixed_cycle() {
    let path = parc();
    let reqs = mixed_job(32);
    let period = |cycle_assignments: usize| {
        let cfg = PlannerConfig {
            cycle_assignments,
            ..PlannerConfig::default()
        };
        let (_, cycles) = plan_checked(&path, &reqs, &cfg);
        assert_eq!(cycles.len(), 1, "the job goes on a cycle");
        (cycles[0].1, cycles[0].2)
    };
    let (none, some) = (
        period(0),
        period(PlannerConfig::default().cycle_assignments),
    );
    assert_eq!((none.0, some.0), (8, 8), "8 sheets a cycle");
    assert!(
        some.1 * 100 <= none.1 * 97,
        "{} ns with assignments, {} ns without",
        some.1,
        none.1
    );
}

/// Simplex sheets leave through one output: its lane's pitch bounds them
/// (200.4 ppm). Sheets from the four engines merge onto highway 1 through
/// its on-ramps, whose gates are held only while a sheet passes the half of
/// the ramp next to its exit, so the cycle interleaves them at nearly the
/// output's pace (97 %; 88.5 % with gates held over the whole module).
#[test]
fn a_simplex_job_runs_at_its_outputs_bound() {
    let (plans, findings, ppm, bound) = plan_job(vec![(Ink::Mono, None); 96]);
    assert!(findings.is_empty(), "{findings:?}");
    assert!(in_page_order(&plans));
    assert!(
        ppm >= 0.95 * bound,
        "{ppm:.1} ppm against a bound of {bound:.1}"
    );
}

/// Brute force: some pair of holds on conflicting resources overlaps when
/// one of them is moved by `q · period`, `1 ≤ q ≤ 64`.
fn brute(holds: &[Hold], period: u64) -> bool {
    holds.iter().any(|a| {
        holds.iter().any(|b| {
            a.conflicts().contains(&b.resource)
                && (1..=64u64).any(|q| b.start + q * period < a.end && a.start < b.end + q * period)
        })
    })
}

proptest! {
    #[test]
    fn own_copies_meet_iff_brute_force_finds_an_overlap(
        raw in prop::collection::vec((0usize..3, 0u64..5_000, 1u64..3_000), 1..8),
        period in 200u64..4_000,
    ) {
        let holds: Vec<Hold> = raw
            .iter()
            .map(|&(r, s, len)| Hold::new(Resource::Nip(0, r), s, s + len))
            .collect();
        let mut res = Reservations::default();
        let compiled = res.compile(&holds);
        let zero = vec![(0, 0); holds.len()];
        prop_assert_eq!(
            Reservations::meets_own_copies(&compiled, &zero, period),
            brute(&holds, period)
        );
    }
}

#[test]
fn jobs_one_after_another_keep_their_order_on_cycles() {
    // Job 1's sheets are released after job 0's last: both are planned on
    // cycles, while job 0 is still printing when job 1 starts.
    let path = parc();
    let duplex = Job {
        sheets: vec![(Ink::Mono, Some(Ink::Mono)); 24],
        start_ms: 0.0,
        spacing_ms: 100.0,
    };
    let simplex = Job {
        sheets: vec![(Ink::Colour, None); 24],
        start_ms: 3_000.0,
        spacing_ms: 100.0,
    };
    let reqs = requests(&[duplex, simplex], 0.2794);
    let (_, cycles) = plan_checked(&path, &reqs, &PlannerConfig::default());
    assert_eq!(cycles.len(), 2, "both jobs repeat and run alone");
}

#[test]
fn a_job_goes_on_a_cycle_once_it_has_the_printer_to_itself() {
    // Job 1 (colour simplex) is released while job 0 (the mixed job) starts:
    // job 0 is planned sheet by sheet until job 1 is planned, then on a
    // cycle (162 ppm against 116 sheet by sheet, over the second half).
    let path = parc();
    let long = Job {
        sheets: mixed(64),
        start_ms: 0.0,
        spacing_ms: 100.0,
    };
    let simplex = Job {
        sheets: vec![(Ink::Colour, None); 8],
        start_ms: 200.0,
        spacing_ms: 100.0,
    };
    let reqs = requests(&[long, simplex], 0.2794);
    let run = |cycles: bool| {
        let cfg = PlannerConfig {
            cycles,
            ..PlannerConfig::default()
        };
        let (plans, cycles) = plan_checked(&path, &reqs, &cfg);
        let mixed: Vec<SheetPlan> = plans.iter().filter(|p| p.id.job == 0).cloned().collect();
        (cycles, steady_ppm(&mixed))
    };
    let (cycles, on_cycle) = run(true);
    assert_eq!(cycles.iter().map(|c| c.0).collect::<Vec<_>>(), [0]);
    let (_, sheet_by_sheet) = run(false);
    assert!(
        on_cycle > sheet_by_sheet,
        "{on_cycle:.1} ppm on the cycle, {sheet_by_sheet:.1} sheet by sheet"
    );
}

/// A clock that runs a second per reading: every deadline has passed.
fn racing_clock() -> u64 {
    use std::sync::atomic::{AtomicU64, Ordering};
    static NOW: AtomicU64 = AtomicU64::new(0);
    NOW.fetch_add(1_000_000_000, Ordering::Relaxed)
}

/// A clock that runs a second per reading twice, then stands still: only
/// the first search (at the job's first sheet) runs out of time.
fn tiring_clock() -> u64 {
    use std::sync::atomic::{AtomicU64, Ordering};
    static READS: AtomicU64 = AtomicU64::new(0);
    READS.fetch_add(1, Ordering::Relaxed).min(2) * 1_000_000_000
}

#[test]
fn a_passed_deadline_stops_the_cycle_search_and_plans_sheet_by_sheet() {
    let path = parc();
    let job = Job {
        sheets: vec![(Ink::Mono, Some(Ink::Mono)); 24],
        start_ms: 0.0,
        spacing_ms: 100.0,
    };
    let reqs = requests(&[job], 0.2794);
    let racing: fn() -> u64 = racing_clock;
    let tiring: fn() -> u64 = tiring_clock;
    // The job is looked at whole once: a search that ran out of time at its
    // first sheet is not run again at the next.
    for (deadline, cycles) in [(None, 1), (Some((racing, 1)), 0), (Some((tiring, 1)), 0)] {
        let cfg = PlannerConfig {
            deadline,
            ..PlannerConfig::default()
        };
        let (_, used) = plan_checked(&path, &reqs, &cfg);
        assert_eq!(used.len(), cycles, "deadline {:?}", deadline.is_some());
    }
}

#[test]
fn a_replan_puts_the_rest_of_a_job_back_on_a_cycle() {
    // Half-way through the mixed job on its cycle, a re-plan (nothing failed)
    // plans the sheets not yet fed again: on a new cycle, anchored after the
    // sheets in flight, and sooner done than sheet by sheet.
    let path = parc();
    let reqs = mixed_job(48);
    let last_done = |cycles: bool| {
        let cfg = PlannerConfig::default();
        let mut planner = BuiltinPlanner::new(&path, cfg.clone());
        let before: Vec<SheetPlan> = plan_every(&mut planner, &reqs);
        assert_eq!(planner.cycles().len(), 1);
        // Just before the first of pages 24 on is fed (a cycle feeds a
        // slot on a long route pages ahead of its place at the tray).
        let now = before[24..].iter().map(|p| p.feed_ns).min().unwrap_or(1) - 1;
        planner.set_cycles(cycles);
        let report = planner.replan(now, &[]);
        assert!(report.unserved.is_empty(), "{:?}", report.unserved);
        // Every sheet not fed yet, unless a later page is fed already.
        let unfed = |p: &SheetPlan| p.feed_ns > now;
        let expected = (0..before.len())
            .filter(|&k| before[k..].iter().all(unfed))
            .count();
        assert!(expected >= 12, "{expected}");
        assert_eq!(report.replanned.len(), expected);
        if cycles {
            assert_eq!(planner.cycles().len(), 1, "the re-plan found a cycle");
        }
        let after: Vec<SheetPlan> = planner.plans().cloned().collect();
        assert_eq!(after.len(), 48);
        let findings = verify(&path, &reqs, &after, cfg.min_gap_m, cfg.forward_only);
        assert!(findings.is_empty(), "{findings:?}");
        assert!(in_page_order(&after));
        after.iter().map(|p| p.done_ns).max().unwrap_or(0)
    };
    let (on_cycle, sheet_by_sheet) = (last_done(true), last_done(false));
    assert!(
        on_cycle < sheet_by_sheet,
        "last sheet done at {on_cycle} ns on a cycle, {sheet_by_sheet} ns sheet by sheet"
    );
}

#[test]
fn a_replan_loses_an_unfed_page_whose_later_page_is_fed_and_frees_the_output() {
    // On the mixed job's cycle a duplex page is fed seconds before the
    // simplex pages ahead of it. Its engine fails between the two feeds:
    // the earlier page cannot be planned again in page order, so it is
    // reported unserved, and the job's output is not held for it.
    let path = parc();
    let job = Job {
        sheets: mixed(32),
        start_ms: 0.0,
        spacing_ms: 100.0,
    };
    let reqs = requests(&[job], 0.2794);
    let mut planner = BuiltinPlanner::new(&path, PlannerConfig::default());
    let before: Vec<SheetPlan> = plan_every(&mut planner, &reqs);
    // The first page fed after a later one.
    let (early, late) = before
        .iter()
        .flat_map(|p| before.iter().map(move |q| (p, q)))
        .filter(|(p, q)| p.id.page < q.id.page && q.feed_ns < p.feed_ns)
        .min_by_key(|(p, q)| (p.id.page, q.feed_ns))
        .expect("a page fed after a later one");
    let now = late.feed_ns;
    let failed = early.engines[0];
    let report = planner.replan(now, &[failed]);
    assert!(
        report
            .unserved
            .iter()
            .any(|(id, why)| *id == early.id && why.contains("later page")),
        "{:?}",
        report.unserved
    );
    // Every other page is served: kept, or planned again around the engine.
    // A sheet in flight towards the failed engine keeps its plan (it is on
    // the paper path) and is reported unserved too: counted once.
    let lost: Vec<_> = report.unserved.iter().map(|u| u.0).collect();
    let after: Vec<SheetPlan> = planner.plans().cloned().collect();
    for (id, why) in &report.unserved {
        if after.iter().any(|p| p.id == *id) {
            assert!(why.contains("in flight"), "{id:?} kept and unserved: {why}");
        }
    }
    let mut ids: Vec<_> = after
        .iter()
        .map(|p| p.id)
        .chain(lost.iter().copied())
        .collect();
    ids.sort_by_key(|id| (id.job, id.page));
    ids.dedup();
    assert_eq!(ids.len(), 32, "{lost:?}");
    // The job's output is free for another job once the re-plan is done.
    let next = planner::SheetRequest {
        id: planner::SheetId { job: 1, page: 0 },
        output: Some(early.output),
        job_sheets: 1,
        ..reqs[0].clone()
    };
    assert!(
        planner.output_free(&next),
        "the output is held for a lost page"
    );
}

/// Turning a sheet over costs it time: through an engine's inverting exit
/// (300 mm, longer than A4) every sheet comes to rest at the exit, wholly
/// inside, and spends the dwell there; none passes at speed.
#[test]
fn a_sheet_stops_in_an_engines_inverter() {
    let (plans, findings, _, _) = plan_job(vec![(Ink::Mono, Some(Ink::Mono)); 16]);
    assert!(findings.is_empty(), "{findings:?}");
    let path = parc();
    let mut seen = 0;
    for p in &plans {
        for (i, &l) in p.route.lanes.iter().enumerate() {
            let m = path.lanes[l].module;
            let topology::ModuleKind::Inverter { dwell_ms } = path.modules[m].kind else {
                continue;
            };
            if !path.modules[m].id.starts_with("engine-") {
                continue;
            }
            seen += 1;
            assert!(path.lanes[l].length_m > 0.297, "{}", path.modules[m].id);
            let (exit, next) = (&p.waypoints[i + 1], &p.waypoints[i + 2]);
            assert_eq!(exit.v, 0.0, "{} passed at speed", path.modules[m].id);
            // From rest, out over the next lane: at least the dwell longer
            // than the fastest start from rest (a_max 10 m/s², v_max 1.5).
            let out = (next.t_ns - exit.t_ns) as f64 * 1e-9;
            let ds = next.s_m - exit.s_m;
            let quickest = (2.0 * ds / 10.0).sqrt().max(ds / 1.5);
            assert!(
                out >= quickest + dwell_ms * 1e-3 - 1e-6,
                "{out} s out of the inverter"
            );
        }
    }
    // At least half the sheets turn over there (the cycle sends the others
    // round the return path).
    assert!(2 * seen >= plans.len(), "{seen} passes");
}

/// Sheets whose last images are made on different engines reach the
/// output after different times; to leave in page order at the output's
/// pace, some wait after their last image, at rest wholly on plain nip
/// modules (a highway or a connector, never an engine, inverter or gate),
/// leaving on a nip module or a merge: on the mixed job's cycle, at least
/// one sheet a cycle.
#[test]
fn a_sheet_waits_after_its_last_image_to_leave_in_page_order() {
    let (plans, findings, _, _) = plan_job(mixed(96));
    assert!(findings.is_empty(), "{findings:?}");
    let path = parc();
    let kind = |l: usize| &path.modules[path.lanes[l].module].kind;
    let mut waits = 0;
    for p in &plans {
        let lanes = &p.route.lanes;
        let engine = |&l: &usize| matches!(kind(l), topology::ModuleKind::MarkingEngine { .. });
        let last = lanes.iter().rposition(engine).expect("an engine");
        for j in last + 1..lanes.len() {
            let (at, next) = (&p.waypoints[j], &p.waypoints[j + 1]);
            // The lanes under the sheet: every one ending past its trail.
            let trail = at.s_m - 0.2794;
            let under = (0..j).filter(|&i| p.waypoints[i + 1].s_m > trail + 1e-9);
            if at.v != 0.0
                || !under
                    .into_iter()
                    .all(|i| matches!(kind(lanes[i]), topology::ModuleKind::Nip))
            {
                continue;
            }
            let out = (next.t_ns - at.t_ns) as f64 * 1e-9;
            let ds = next.s_m - at.s_m;
            let quickest = (2.0 * ds / 10.0).sqrt().max(ds / 1.5);
            if out > quickest + 1e-3 {
                waits += 1;
                // It leaves on a nip module or a merge, whose gate is not
                // held while it waits.
                let leaves = lanes[j];
                let merge = path.junction(leaves) == topology::Junction::Exit;
                match kind(leaves) {
                    topology::ModuleKind::Nip => {}
                    topology::ModuleKind::Director { .. } if merge => {}
                    other => panic!("page {} leaves its rest into {other:?}", p.id.page),
                }
            }
        }
    }
    assert!(
        waits >= plans.len() / 8,
        "{waits} waits after the last image"
    );
}
