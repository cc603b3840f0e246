//! Properties of the built-in planner on random small fixtures
//! (`common::Line`: 1–3 engines, optional duplex loop, random lengths, nip
//! limits, process speeds and image times) and random job streams, and of
//! replanning around failed modules (`common::branches`). Whether a sheet
//! can be made at all is decided by an independent search over the port
//! graph (`common::makeable`), not by `topology`'s routing.

mod common;

use common::{Engine, Job, Line, branches, images_made, makeable, requests};
use planner::verify::verify;
use planner::{
    BuiltinPlanner, LawChoice, PlanError, Planner, PlannerConfig, SheetId, SheetPlan, SheetRequest,
    plan_stream,
};
use proptest::prelude::*;
use topology::{Ink, ModuleKind, PaperPath};

// ---------------------------------------------------------------- known issues
//
// Each is reproduced by an `#[ignore]`d test at the end of the file
// (`cargo test --test properties -- --ignored` shows them failing); set the
// constant to `false` once fixed, so the properties hold them to it again.

/// `verify` attributes image `j` to the *first* lane of `engines[j]` after
/// image `j − 1` and ignores `route.marks`; a route that passes an engine
/// facing the wrong side before imaging there on a later pass (duplex loop)
/// is reported as "cannot print ... on the ... side". The plans here are
/// then checked against `route.marks` instead ([`images_made`]).
const KNOWN_VERIFY_FIRST_LANE: bool = false;

/// `Shape::new` adds an inverter's dwell to the time of its lane without
/// lowering the speeds at its ports, so when its nips cannot slow the sheet
/// enough inside the lane (`a_max` 5 m/s², 170 mm, 100 ms) no transfer law
/// fits and a duplex sheet gets `NoRoute` on a valid fixture. Tolerated
/// only when the same fixture without the dwell plans the sheet.
const KNOWN_SHAPE_DWELL_AT_SPEED: bool = false;

/// `BuiltinPlanner::replan` re-plans a sheet not yet fed at `now` with its
/// original release as the lower bound, so it may be fed before `now`.
const KNOWN_REPLAN_FEEDS_IN_THE_PAST: bool = false;

fn ink() -> impl Strategy<Value = Ink> {
    prop_oneof![Just(Ink::Mono), Just(Ink::Colour)]
}

fn line() -> impl Strategy<Value = Line> {
    let engine = (ink(), 0.3..0.8f64, 50.0..900.0f64, 200.0..300.0f64).prop_map(
        |(ink, speed, image_ms, len)| Engine {
            ink,
            speed,
            image_ms,
            len,
        },
    );
    (
        prop::collection::vec(engine, 1..=3),
        prop::collection::vec(170.0..250.0f64, 1..6),
        (
            5.0..20.0f64,
            1.0..2.0f64,
            prop_oneof![Just(0.0), 0.0..400.0f64],
        ),
        prop::option::of((0.0..300.0f64, 0.0..30.0f64)),
        200.0..300.0f64,
    )
        .prop_map(
            |(engines, lengths, (a_max, v_max, feed_interval_ms), duplex, sheet_mm)| Line {
                engines,
                lengths,
                a_max,
                v_max,
                feed_interval_ms,
                duplex,
                sheet_mm,
            },
        )
}

fn jobs() -> impl Strategy<Value = Vec<Job>> {
    let sheet = (ink(), prop::option::of(ink()));
    let job = (
        prop::collection::vec(sheet, 1..=4),
        0.0..3000.0f64,
        0.0..1500.0f64,
    )
        .prop_map(|(sheets, start_ms, spacing_ms)| Job {
            sheets,
            start_ms,
            spacing_ms,
        });
    prop::collection::vec(job, 1..=3)
}

fn config(
    engine_law: LawChoice,
    toc: bool,
    max_evaluations: usize,
    path: &PaperPath,
) -> PlannerConfig {
    let laws = path
        .modules
        .iter()
        .map(|m| match m.kind {
            ModuleKind::MarkingEngine { .. } => engine_law,
            ModuleKind::Nip if toc => LawChoice::Toc,
            _ => LawChoice::Auto,
        })
        .collect();
    PlannerConfig {
        forward_only: !toc,
        max_evaluations,
        laws,
        ..PlannerConfig::default()
    }
}

/// Verifies `plans` against the requests they serve.
fn violations(
    path: &PaperPath,
    reqs: &[SheetRequest],
    plans: &[SheetPlan],
    cfg: &PlannerConfig,
) -> Vec<String> {
    let asked: Vec<SheetRequest> = reqs
        .iter()
        .filter(|r| plans.iter().any(|p| p.id == r.id))
        .cloned()
        .collect();
    verify(path, &asked, plans, cfg.min_gap_m, cfg.forward_only)
}

/// Whether `r` can be planned alone on `fx` without its inverter's dwell.
fn dwell_blocks(fx: &Line, r: &SheetRequest, cfg: &PlannerConfig) -> bool {
    let Some((dwell, switch)) = fx.duplex else {
        return false;
    };
    let fx = Line {
        duplex: Some((0.0, switch)),
        ..fx.clone()
    };
    let path = fx.build();
    let alone = SheetRequest {
        job_sheets: 1,
        ..r.clone()
    };
    dwell > 0.0 && BuiltinPlanner::new(&path, cfg.clone()).plan(&alone).is_ok()
}

fn crosses(path: &PaperPath, p: &SheetPlan, m: usize) -> bool {
    p.route.lanes.iter().any(|&l| path.lanes[l].module == m)
}

proptest! {
    #![proptest_config(ProptestConfig { cases: std::env::var("PROPTEST_CASES").ok().and_then(|c| c.parse().ok()).unwrap_or(256), ..ProptestConfig::default() })]

    #[test]
    fn every_sheet_planned_feasibly_and_in_order(
        fx in line(),
        jobs in jobs(),
        engine_law in prop_oneof![Just(LawChoice::Auto), Just(LawChoice::Caif), Just(LawChoice::Forward)],
        toc in prop::bool::weighted(0.2),
        max_evaluations in prop_oneof![Just(0usize), 1..3usize],
    ) {
        let path = fx.build();
        let reqs = requests(&jobs, fx.sheet_mm * 1e-3);
        let cfg = config(engine_law, toc, max_evaluations, &path);
        let mut planner = BuiltinPlanner::new(&path, cfg.clone());
        let results = plan_stream(&mut planner, &reqs);
        let mut plans = Vec::new();
        for (r, res) in reqs.iter().zip(results) {
            let can = makeable(&path, &r.marks);
            match res {
                Ok(p) => {
                    prop_assert!(can, "sheet {:?} planned though no path makes {:?}", r.id, r.marks);
                    prop_assert_eq!(p.id, r.id);
                    prop_assert!(p.feed_ns >= r.release_ns);
                    prop_assert!(p.done_ns > p.feed_ns);
                    plans.push(p);
                }
                Err(PlanError::NoRoute { why, .. }) => {
                    if can && KNOWN_SHAPE_DWELL_AT_SPEED && dwell_blocks(&fx, r, &cfg) {
                        continue;
                    }
                    prop_assert!(!can, "sheet {:?} ({:?}) unplanned though a path makes it: {}", r.id, r.marks, why);
                }
            }
        }
        let gaps: Vec<usize> = reqs.iter().filter(|r| !plans.iter().any(|p| p.id == r.id)).map(|r| r.id.job).collect();
        let v: Vec<String> = violations(&path, &reqs, &plans, &cfg)
            .into_iter()
            // A job with an unplannable page has a gap in its output order.
            .filter(|v| !gaps.iter().any(|j| v.contains(&format!("job {j} page"))))
            .filter(|v| {
                !(KNOWN_VERIFY_FIRST_LANE && v.contains("cannot print"))
                    || plans.iter().any(|p| v.starts_with(&format!("sheet {}.{}:", p.id.job, p.id.page)) && !images_made(&path, p))
            })
            .collect();
        prop_assert!(v.is_empty(), "{v:#?}");
        for p in &plans {
            prop_assert!(images_made(&path, p), "sheet {:?}: images {:?} by {:?} at {:?}", p.id, p.marks, p.engines, p.route.marks);
        }
        for j in 0..jobs.len() {
            let mut mine: Vec<&SheetPlan> = plans.iter().filter(|p| p.id.job == j).collect();
            mine.sort_by_key(|p| p.id.page);
            for w in mine.windows(2) {
                prop_assert!(w[0].done_ns < w[1].done_ns, "job {j}: page {} after page {}", w[0].id.page, w[1].id.page);
                prop_assert_eq!(w[0].output, w[1].output);
            }
        }
    }
}

// ---------------------------------------------------------------- replanning

proptest! {
    #![proptest_config(ProptestConfig { cases: std::env::var("PROPTEST_CASES").ok().and_then(|c| c.parse().ok()).unwrap_or(256), ..ProptestConfig::default() })]

    #[test]
    fn replanning_routes_around_a_failed_branch_or_reports_the_sheets(
        a_mm in 170.0..250.0f64,
        b_mm in 170.0..250.0f64,
        image_ms in 50.0..600.0f64,
        n in 2..7usize,
        spacing_ms in 0.0..800.0f64,
        at in 0.0..1.0f64,
        which in 0..3usize,
    ) {
        let e = Engine { ink: Ink::Mono, speed: 0.5, image_ms, len: 280.0 };
        let path = branches(a_mm, b_mm, &e, 250.0);
        let job = Job { sheets: vec![(Ink::Mono, None); n], start_ms: 0.0, spacing_ms };
        let reqs = requests(&[job], 0.25);
        let cfg = PlannerConfig::default();
        let mut planner = BuiltinPlanner::new(&path, cfg.clone());
        let before: Vec<SheetPlan> = plan_stream(&mut planner, &reqs).into_iter().map(Result::unwrap).collect();
        let end = before.iter().map(|p| p.done_ns).max().unwrap_or(0);
        let now = (at * end as f64) as u64;
        // The branch the first pending sheet takes (an alternative exists), or the engine (none).
        let pending: Vec<&SheetPlan> = before.iter().filter(|p| p.feed_ns > now).collect();
        let failed = match (which, pending.first()) {
            (0 | 1, Some(p)) if crosses(&path, p, path.module("a1").unwrap()) => path.module("a1").unwrap(),
            (0 | 1, _) => path.module("b1").unwrap(),
            _ => path.module("e0").unwrap(),
        };
        let bypass = failed != path.module("e0").unwrap();
        let in_flight: Vec<SheetId> = before
            .iter()
            .filter(|p| p.feed_ns <= now)
            .filter(|p| p.route.lanes.iter().zip(&p.waypoints[1..]).any(|(&l, w)| w.t_ns > now && path.lanes[l].module == failed))
            .map(|p| p.id)
            .collect();
        let report = planner.replan(now, &[failed]);
        let mut unserved: Vec<SheetId> = report.unserved.iter().map(|u| u.0).collect();
        unserved.sort();
        let mut expected = in_flight.clone();
        if !bypass {
            expected.extend(pending.iter().map(|p| p.id));
        }
        expected.sort();
        prop_assert_eq!(&unserved, &expected, "{:?}", report.unserved);
        prop_assert_eq!(report.replanned.len(), if bypass { pending.len() } else { 0 });
        for p in &report.replanned {
            prop_assert!(!crosses(&path, p, failed), "sheet {:?} still crosses the failed module", p.id);
            prop_assert!(
                KNOWN_REPLAN_FEEDS_IN_THE_PAST || p.feed_ns > now,
                "sheet {:?} not fed at {now} re-planned to be fed at {}", p.id, p.feed_ns
            );
        }
        let after: Vec<SheetPlan> = planner.plans().cloned().collect();
        let v = violations(&path, &reqs, &after, &cfg);
        prop_assert!(v.is_empty(), "{v:#?}");
    }
}

fn duplex_line(engines: Vec<Engine>, dwell_ms: f64) -> Line {
    Line {
        engines,
        lengths: vec![170.0],
        a_max: 5.0,
        v_max: 1.0,
        feed_interval_ms: 0.0,
        duplex: Some((dwell_ms, 0.0)),
        sheet_mm: 200.0,
    }
}

#[test]
fn verify_accepts_an_image_made_on_a_later_pass() {
    // e0 (mono) images the front, the sheet passes e1 (colour) front up,
    // turns over in the loop and e1 images the back on the second pass.
    let e = |ink| Engine {
        ink,
        speed: 0.3,
        image_ms: 50.0,
        len: 200.0,
    };
    let path = duplex_line(vec![e(Ink::Mono), e(Ink::Colour)], 0.0).build();
    let r = requests(
        &[Job {
            sheets: vec![(Ink::Mono, Some(Ink::Colour))],
            start_ms: 0.0,
            spacing_ms: 0.0,
        }],
        0.2,
    );
    let cfg = PlannerConfig::default();
    let p = BuiltinPlanner::new(&path, cfg.clone()).plan(&r[0]).unwrap();
    assert!(images_made(&path, &p), "{:?}", p.route.marks);
    assert_eq!(
        verify(&path, &r, &[p], cfg.min_gap_m, cfg.forward_only),
        Vec::<String>::new()
    );
}

#[test]
fn a_duplex_sheet_is_planned_through_an_inverter_with_dwell() {
    // Inverter lane 170 mm, nips 5 m/s², 1 m/s; dwell 100 ms (the PARC
    // fixture's). With dwell 0 the same sheet is planned.
    let e = Engine {
        ink: Ink::Mono,
        speed: 0.3,
        image_ms: 50.0,
        len: 200.0,
    };
    let path = duplex_line(vec![e], 100.0).build();
    let r = requests(
        &[Job {
            sheets: vec![(Ink::Mono, Some(Ink::Mono))],
            start_ms: 0.0,
            spacing_ms: 0.0,
        }],
        0.2,
    );
    assert!(makeable(&path, &r[0].marks));
    let planned = BuiltinPlanner::new(&path, PlannerConfig::default()).plan(&r[0]);
    assert!(planned.is_ok(), "{planned:?}");
}

#[test]
fn replan_never_feeds_a_sheet_in_the_past() {
    // Two sheets released at 0 on the two-branch fixture (branch `b` 2 × 80
    // mm longer). The second waits for the engine (its nips hold the first
    // for 250 mm / 0.5 m/s); by the other branch it would reach the engine
    // later, so it could be fed earlier. Its branch fails 1 ns before it is
    // fed: replanned by the other branch, it is fed before `now`.
    let e = Engine {
        ink: Ink::Mono,
        speed: 0.5,
        image_ms: 448.0,
        len: 280.0,
    };
    let path = branches(170.0, 250.0, &e, 250.0);
    let job = Job {
        sheets: vec![(Ink::Mono, None); 2],
        start_ms: 0.0,
        spacing_ms: 0.0,
    };
    let reqs = requests(&[job], 0.25);
    let mut planner = BuiltinPlanner::new(&path, PlannerConfig::default());
    let before: Vec<SheetPlan> = plan_stream(&mut planner, &reqs)
        .into_iter()
        .map(Result::unwrap)
        .collect();
    let now = before[1].feed_ns - 1;
    let (a1, b1) = (path.module("a1").unwrap(), path.module("b1").unwrap());
    let failed = if crosses(&path, &before[1], a1) {
        a1
    } else {
        b1
    };
    let report = planner.replan(now, &[failed]);
    assert_eq!(report.replanned.len(), 1, "{:?}", report.unserved);
    let p = &report.replanned[0];
    assert!(
        p.feed_ns > now,
        "sheet {:?} re-planned to be fed at {} ns, before now = {now} ns",
        p.id,
        p.feed_ns
    );
}

// ---------------------------------------------------------------- cycles

/// Jobs long enough and repeating enough to be planned on cycles: a
/// pattern of one to three kinds repeated to 8–24 sheets.
fn repeating_jobs() -> impl Strategy<Value = Vec<Job>> {
    let sheet = (ink(), prop::option::of(ink()));
    let job = (
        prop::collection::vec(sheet, 1..=3),
        8..=24usize,
        0.0..2000.0f64,
        0.0..600.0f64,
    )
        .prop_map(|(pattern, n, start_ms, spacing_ms)| Job {
            sheets: pattern.iter().copied().cycle().take(n).collect(),
            start_ms,
            spacing_ms,
        });
    prop::collection::vec(job, 1..=2)
}

proptest! {
    #![proptest_config(ProptestConfig { cases: std::env::var("PROPTEST_CASES").ok().and_then(|c| c.parse().ok()).unwrap_or(128), ..ProptestConfig::default() })]

    #[test]
    fn sheets_on_cycles_are_planned_feasibly_and_in_order(fx in line(), jobs in repeating_jobs()) {
        let path = fx.build();
        let reqs = requests(&jobs, fx.sheet_mm * 1e-3);
        let cfg = PlannerConfig::default();
        let mut planner = BuiltinPlanner::new(&path, cfg.clone());
        let mut plans = Vec::new();
        for (r, res) in reqs.iter().zip(plan_stream(&mut planner, &reqs)) {
            match res {
                Ok(p) => {
                    prop_assert!(p.feed_ns >= r.release_ns);
                    plans.push(p);
                }
                Err(e) => prop_assert!(!makeable(&path, &r.marks), "sheet {:?} unplanned: {e}", r.id),
            }
        }
        // A job with an unplannable page has a gap in its output order.
        let gaps: Vec<usize> = reqs.iter().filter(|r| !plans.iter().any(|p| p.id == r.id)).map(|r| r.id.job).collect();
        let v: Vec<String> = violations(&path, &reqs, &plans, &cfg)
            .into_iter()
            .filter(|v| !gaps.iter().any(|j| v.contains(&format!("job {j} page"))))
            .collect();
        prop_assert!(v.is_empty(), "cycles {:?}: {v:#?}", planner.cycles());
        for j in 0..jobs.len() {
            let mut mine: Vec<&SheetPlan> = plans.iter().filter(|p| p.id.job == j).collect();
            mine.sort_by_key(|p| p.id.page);
            for w in mine.windows(2) {
                prop_assert!(w[0].done_ns < w[1].done_ns, "job {j}: page {} after page {}", w[0].id.page, w[1].id.page);
            }
        }
    }
}

proptest! {
    // About half the random fixtures cannot make every sheet (rejected):
    // allow that many rejects for any `PROPTEST_CASES`.
    #![proptest_config(ProptestConfig { cases: std::env::var("PROPTEST_CASES").ok().and_then(|c| c.parse().ok()).unwrap_or(64), max_global_rejects: 1 << 20, ..ProptestConfig::default() })]

    #[test]
    fn a_replan_of_a_repeating_job_keeps_every_plan_valid(
        fx in line(),
        jobs in repeating_jobs(),
        at in 0.0..1.0f64,
    ) {
        let path = fx.build();
        let job = jobs.into_iter().take(1).collect::<Vec<_>>();
        let reqs = requests(&job, fx.sheet_mm * 1e-3);
        prop_assume!(reqs.iter().all(|r| makeable(&path, &r.marks)));
        let cfg = PlannerConfig::default();
        let mut planner = BuiltinPlanner::new(&path, cfg.clone());
        let before: Vec<SheetPlan> = plan_stream(&mut planner, &reqs).into_iter().map(Result::unwrap).collect();
        let end = before.iter().map(|p| p.feed_ns).max().unwrap_or(0);
        let now = (at * end as f64) as u64;
        // Nothing fails: every sheet not yet fed is planned again (on a
        // cycle when the job repeats, after the sheets in flight) or, when
        // a later page is fed already, keeps its plan.
        let report = planner.replan(now, &[]);
        prop_assert!(report.unserved.is_empty(), "{:?}", report.unserved);
        let after: Vec<SheetPlan> = planner.plans().cloned().collect();
        prop_assert_eq!(after.len(), reqs.len());
        let v = violations(&path, &reqs, &after, &cfg);
        prop_assert!(v.is_empty(), "cycles {:?}: {v:#?}", planner.cycles());
        let mut mine: Vec<&SheetPlan> = after.iter().collect();
        mine.sort_by_key(|p| p.id.page);
        for w in mine.windows(2) {
            prop_assert!(w[0].done_ns < w[1].done_ns, "page {} after page {}", w[0].id.page, w[1].id.page);
        }
    }
}
