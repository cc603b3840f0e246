//! The grid of a cycle started mid-job: anchored past the sheets in flight,
//! every sheet of the job from the cycle's first page on is planned exactly
//! on it (none pushed off, which would drag the rest off in page order).

use crate::builtin::{BuiltinPlanner, plan_stream};
use crate::request::{PlannerConfig, SheetId, SheetRequest};
use topology::{Ink, Mark, PaperPath, Side};

fn job(j: usize, n: usize, start_ms: u64, marks: &[Mark]) -> Vec<SheetRequest> {
    (0..n)
        .map(|page| SheetRequest {
            id: SheetId { job: j, page },
            marks: marks.to_vec(),
            feeder: None,
            output: None,
            release_ns: (start_ms + 100 * page as u64) * 1_000_000,
            length_m: 0.2794,
            job_sheets: n,
        })
        .collect()
}

#[test]
fn a_cycle_started_mid_job_keeps_every_later_sheet_on_its_grid() {
    let spec = topology::parc::builtin("parc-hypermodular").expect("built-in fixture");
    let path = PaperPath::build(&spec).expect("valid fixture");
    let mark = |side, ink| Mark { side, ink };
    let duplex = [mark(Side::Front, Ink::Mono), mark(Side::Back, Ink::Mono)];
    let mut reqs = job(0, 48, 0, &duplex);
    reqs.extend(job(1, 8, 200, &[mark(Side::Front, Ink::Colour)]));
    let mut planner = BuiltinPlanner::new(&path, PlannerConfig::default());
    for r in plan_stream(&mut planner, &reqs) {
        r.expect("every sheet planned");
    }
    let cycle = planner.cycles.get(&0).expect("job 0 goes on a cycle");
    assert!(cycle.start > 0, "job 1 overlaps job 0's start");
    let on_cycle: Vec<_> = planner
        .committed
        .iter()
        .filter(|c| c.request.id.job == 0 && c.request.id.page >= cycle.start)
        .collect();
    assert_eq!(on_cycle.len(), 48 - cycle.start);
    for c in on_cycle {
        let (r, plan) = (&c.request, &c.plan);
        let grid = cycle.grid(r.id.page).expect("anchored grid");
        assert_eq!(plan.feed_ns, grid[0], "page {} fed off its grid", r.id.page);
    }
}

/// Four duplex sheets (colour front, mono back) on the 64 fastest
/// candidates of each slot: at
/// the shortest of the 1 % steps over the bound at which the depth-first
/// search places them, the greedy placement (each slot at its earliest
/// fit) meets the gates or engines an earlier slot took and fails; the
/// search's cycle collides neither with itself nor with its copies.
#[test]
fn the_search_places_a_duplex_cycle_where_the_greedy_cannot() {
    let spec = topology::parc::builtin("parc-hypermodular").expect("built-in fixture");
    let path = PaperPath::build(&spec).expect("valid fixture");
    let mark = |side, ink| Mark { side, ink };
    let duplex = [mark(Side::Front, Ink::Colour), mark(Side::Back, Ink::Mono)];
    let reqs = job(0, 4, 0, &duplex);
    let mut planner = BuiltinPlanner::new(&path, PlannerConfig::default());
    let output = planner.allowed_outputs(&reqs[0])[0];
    let cands: Vec<_> = reqs
        .iter()
        .map(|r| planner.candidates(r, output).into_iter().take(64).collect())
        .collect();
    let bound = crate::bound::throughput_bound(&path, &reqs, 0.02, &[]);
    let t_bound = (4.0 * 60e9 / bound.sheets_per_min) as u64;
    let deadline = super::Deadline::start(None);
    let period = (0..=super::STEPS)
        .map(|k| t_bound + t_bound * k / 100)
        .find(|&t| planner.search_cycle(&cands, t, deadline).is_some())
        .expect("the search places a cycle");
    assert!(
        planner
            .place_cycle(&cands, period, deadline, &mut usize::MAX.clone())
            .is_none()
    );
    let cycle = planner
        .search_cycle(&cands, period, deadline)
        .expect("the search places the cycle");
    assert_eq!(cycle.period, period);
    // Independently of the modulo table: every pair of holds of the cycle's
    // slots, each repeated every period, is apart on a shared resource.
    let mut holds = Vec::new();
    for (slot, (c, rel)) in cycle.slots.iter().enumerate() {
        // The shape's holds, each in the segment of its start and of its
        // end (after every wait before it).
        let waits = crate::builtin::fit::Waits::of(c);
        for h in planner.holds(&c.shape) {
            let (a, b) = waits.segments((h.start, h.end));
            let (s, e) = (h.start as i64 + rel[a], h.end as i64 + rel[b]);
            holds.push((slot, h.clone(), s, e));
        }
    }
    let p = period as i64;
    for (i, (k1, h1, s1, e1)) in holds.iter().enumerate() {
        for (k2, h2, s2, e2) in &holds[i..] {
            if !h1.conflicts().contains(&h2.resource) {
                continue;
            }
            // A sheet's own holds are not a collision: only other sheets'.
            for q in (-8..=8).filter(|&q| q != 0 || k1 != k2) {
                let (a, b) = (s2 + q * p, e2 + q * p);
                assert!(
                    *e1 <= a || b <= *s1,
                    "{:?} [{s1}, {e1}) meets {:?} [{a}, {b})",
                    h1.resource,
                    h2.resource
                );
            }
        }
    }
}

/// The greedy placement counts every fit it tries against its budget and
/// tries none past it: with exactly the fits a successful placement used it
/// places the same cycle, with one fewer it gives up with the budget spent.
#[test]
fn the_greedy_placement_tries_no_fit_past_its_budget() {
    let spec = topology::parc::builtin("parc-hypermodular").expect("built-in fixture");
    let path = PaperPath::build(&spec).expect("valid fixture");
    let mark = |side, ink| Mark { side, ink };
    let reqs = job(
        0,
        4,
        0,
        &[mark(Side::Front, Ink::Mono), mark(Side::Back, Ink::Mono)],
    );
    let mut planner = BuiltinPlanner::new(&path, PlannerConfig::default());
    let output = planner.allowed_outputs(&reqs[0])[0];
    let cands: Vec<_> = reqs
        .iter()
        .map(|r| planner.candidates(r, output).into_iter().take(64).collect())
        .collect();
    let deadline = super::Deadline::start(None);
    // A period long enough for the greedy placement to succeed.
    let period = 30_000_000_000;
    let mut fits = usize::MAX;
    let cycle = planner
        .place_cycle(&cands, period, deadline, &mut fits)
        .expect("a long period places greedily");
    let used = usize::MAX - fits;
    assert!(used >= 4, "one fit per slot at least, {used} counted");
    let mut exact = used;
    let again = planner.place_cycle(&cands, period, deadline, &mut exact);
    assert_eq!(exact, 0);
    let slots = |c: &super::Cycle| {
        c.slots
            .iter()
            .map(|(_, rel)| rel.clone())
            .collect::<Vec<_>>()
    };
    assert_eq!(again.as_ref().map(slots), Some(slots(&cycle)));
    let mut short = used - 1;
    assert!(
        planner
            .place_cycle(&cands, period, deadline, &mut short)
            .is_none()
    );
    assert_eq!(short, 0);
}

/// The mixed job of `scenarios/mixed-long.ron`: `n` pages of its 8 kinds.
fn mixed_job(n: usize) -> Vec<SheetRequest> {
    use Ink::{Colour as C, Mono as M};
    let kinds: [&[Ink]; 8] = [&[M], &[C], &[M, M], &[C, M], &[M], &[C, C], &[M], &[M, C]];
    let mut reqs = job(0, n, 0, &[]);
    for r in &mut reqs {
        let sides = [Side::Front, Side::Back];
        r.marks = kinds[r.id.page % 8]
            .iter()
            .zip(sides)
            .map(|(&ink, side)| Mark { side, ink })
            .collect();
    }
    reqs
}

/// The engine complexes' bound (`complex`) is a lower bound: on the mixed
/// job's cycles, with and without the engine assignments after the search,
/// each slot's images with the inverting exits its candidate takes, it is
/// at most the period (and at least the 2.4 s of imaging 12 images on 4
/// engines take). The search's own cycle images both colour-front duplex
/// pages and a colour simplex page on engine-1, so there the exits raise
/// the bound over the imaging alone. Every exit of every candidate the
/// assignments may take (routes round the return path included, some of
/// which pass an inverter twice) is held between the least an inverter can
/// take (a sheet in and out at the nips' 1 m/s, and the 100 ms dwell) and
/// two seconds. The search's own period lies on its grid of 1 % steps over
/// the bound; with the assignments it is refined off that grid.
#[test]
fn the_engine_complexes_bound_the_mixed_cycles_from_below() {
    let spec = topology::parc::builtin("parc-hypermodular").expect("built-in fixture");
    let path = PaperPath::build(&spec).expect("valid fixture");
    let reqs = mixed_job(24);
    let held = |exit: &super::complex::Exit| {
        assert!(
            (2.0 * 0.2794 + 0.1) * 1e9 < exit.hold as f64 && exit.hold < 2_000_000_000,
            "{exit:?}"
        );
    };
    for cycle_assignments in [0, PlannerConfig::default().cycle_assignments] {
        let config = PlannerConfig {
            cycle_assignments,
            ..PlannerConfig::default()
        };
        let mut planner = BuiltinPlanner::new(&path, config);
        for r in plan_stream(&mut planner, &reqs) {
            r.expect("every sheet planned");
        }
        let cycle = planner
            .cycles
            .get(&0)
            .expect("the mixed job goes on a cycle");
        let images: Vec<_> = cycle
            .slots
            .iter()
            .flat_map(|(c, _)| super::complex::images(&path, &planner.reservations, c))
            .collect();
        assert_eq!(images.len(), 12, "12 images per 8 pages");
        let bound = |exits: bool| {
            let images = images.iter().map(|i| (i.0, i.1.filter(|_| exits)));
            super::complex::period_bound(&path, images)
        };
        let (with, without) = (bound(true), bound(false));
        assert!(
            with <= cycle.period,
            "bound {with} over the period {}",
            cycle.period
        );
        assert!(without >= 2_400_000_000, "imaging {without}");
        // The search's periods are 1 % steps over the bound's; the
        // assignments' last searches refine below them in 0.1 % steps.
        let bound = crate::bound::throughput_bound(&path, &reqs[..8], 0.02, &[]);
        let t_bound = (8.0 * 60e9 / bound.sheets_per_min) as u64;
        let on_grid = (0..=super::STEPS).any(|k| t_bound + t_bound * k / 100 == cycle.period);
        if cycle_assignments == 0 {
            assert!(with > without, "the exits add nothing: {with}");
            assert!(
                on_grid,
                "{} ns is off the 1 % grid of {t_bound}",
                cycle.period
            );
        } else {
            assert!(
                !on_grid,
                "{} ns not refined below the 1 % grid",
                cycle.period
            );
        }
    }
    let mut planner = BuiltinPlanner::new(&path, PlannerConfig::default());
    let output = planner.allowed_outputs(&reqs[0])[0];
    let mut exits = 0;
    for cands in planner.assignable(&reqs[..8], output) {
        for c in &cands {
            let images = super::complex::images(&path, &planner.reservations, c);
            assert_eq!(images.len(), c.engines.len());
            for exit in images.iter().filter_map(|i| i.1.as_ref()) {
                held(exit);
                exits += 1;
            }
        }
    }
    assert!(exits > 100, "{exits} exits");
}
