//! Candidates: besides the fastest route per engine assignment, routes that
//! enter or leave an engine by its other ramp; their order.

use super::BuiltinPlanner;
use crate::request::{PlannerConfig, SheetId, SheetRequest};
use topology::{Ink, Mark, ModuleKind, PaperPath, Side};

#[test]
fn an_engine_is_also_entered_and_left_by_its_other_ramps() {
    let spec = topology::parc::builtin("parc-hypermodular").expect("built-in fixture");
    let path = PaperPath::build(&spec).expect("valid fixture");
    let ix = |id: &str| path.modules.iter().position(|m| m.id == id).expect(id);
    let (engine, feeder, output) = (ix("engine-2"), ix("feeder-1"), ix("output-1"));
    let r = SheetRequest {
        id: SheetId { job: 0, page: 0 },
        marks: vec![Mark {
            side: Side::Front,
            ink: Ink::Mono,
        }],
        feeder: Some(feeder),
        output: Some(output),
        release_ns: 0,
        length_m: 0.2794,
        job_sheets: 1,
    };
    let mut planner = BuiltinPlanner::new(&path, PlannerConfig::default());
    let mine: Vec<_> = planner
        .candidates(&r, output)
        .into_iter()
        .filter(|c| c.engines == [engine])
        .collect();
    // The ramps into and out of the engine each route takes (the one-lane
    // modules next to its merge and split directors: plain nips, or the
    // inverter of the exit towards highway-2).
    let ramps = |c: &super::Candidate| {
        let at = c.route.marks[0].0;
        let module = |j: usize| path.lanes[c.route.lanes[j]].module;
        (module(at - 2), module(at + 2))
    };
    let mut sides: Vec<_> = mine.iter().map(|c| ramps(c)).collect();
    sides.sort_unstable();
    sides.dedup();
    for &(into, out_of) in &sides {
        assert!(matches!(path.modules[into].kind, ModuleKind::Nip));
        assert!(matches!(
            path.modules[out_of].kind,
            ModuleKind::Nip | ModuleKind::Inverter { .. }
        ));
    }
    // The fastest route enters from one highway and leaves to one; others
    // use the other ramp on at least one side.
    assert!(sides.len() >= 2, "{sides:?}");
    let fastest = ramps(&mine[0]);
    assert!(sides.iter().any(|s| s.0 != fastest.0), "{sides:?}");
    assert!(sides.iter().any(|s| s.1 != fastest.1), "{sides:?}");
}

/// A hold that starts where the sheet rests (here a nip right at the
/// inverter's exit, where the lead stops) spans the wait: the lead stands
/// there all the while, and the verifier counts the hold from its arrival.
#[test]
fn a_hold_starting_at_a_rest_spans_the_wait() {
    let mut spec = topology::parc::builtin("parc-hypermodular").expect("built-in fixture");
    let after = spec
        .modules
        .iter_mut()
        .find(|m| m.id == "return-10")
        .expect("the module after the inverter");
    after.lanes[0].nips[0].at_mm = 0.0;
    let path = PaperPath::build(&spec).expect("valid fixture");
    let output = ix(&path, "output-1");
    let r = mono_duplex(&path);
    let mut planner = BuiltinPlanner::new(&path, PlannerConfig::default());
    let mut seen = 0;
    for c in planner.candidates(&r, output) {
        for &b in &c.shape.buffers {
            let wait = c.shape.port_ns[b];
            for (h, &(s0, s1)) in c.compiled.iter().zip(&c.hold_segs) {
                let (start, end) = crate::reserve::Reservations::span(h);
                if start == wait && end > wait {
                    seen += 1;
                    assert!(
                        s0 < s1,
                        "a hold from the rest's port is not held through the wait"
                    );
                }
            }
        }
    }
    assert!(seen > 0, "no candidate rests where a hold starts");
}

/// A duplex sheet printed on its front by engine-1 and its back by engine-2
/// leaves engine-1 fastest through its inverting exit; the other ways out
/// include its plain exit (the sheet then turned over on the return path),
/// so a cycle may leave that inverter to another sheet.
#[test]
fn an_engine_is_also_left_past_its_inverting_exit() {
    let spec = topology::parc::builtin("parc-hypermodular").expect("built-in fixture");
    let path = PaperPath::build(&spec).expect("valid fixture");
    let at = |id: &str| ix(&path, id);
    let r = mono_duplex(&path);
    let mut planner = BuiltinPlanner::new(&path, PlannerConfig::default());
    let (e1, e2) = (at("engine-1"), at("engine-2"));
    let mine: Vec<_> = planner
        .candidates(&r, at("output-1"))
        .into_iter()
        .filter(|c| c.engines == [e1, e2])
        .collect();
    let exit = |c: &super::Candidate| path.lanes[c.route.lanes[c.route.marks[0].0 + 2]].module;
    assert_eq!(
        exit(&mine[0]),
        at("engine-1-to-hw2"),
        "fastest: turned over"
    );
    assert!(
        mine.iter().any(|c| exit(c) == at("engine-1-to-hw1")),
        "no way out past the inverter"
    );
}

/// With any feeder allowed, a kind's candidates come quickest first over
/// all feeders, not feeder after feeder: a cycle takes the first
/// `CANDIDATES` of each slot, and with each feeder's sorted on their own
/// those were all the first feeder's.
#[test]
fn candidates_come_quickest_first_over_every_feeder() {
    let spec = topology::parc::builtin("parc-hypermodular").expect("built-in fixture");
    let path = PaperPath::build(&spec).expect("valid fixture");
    let r = SheetRequest {
        feeder: None,
        ..mono_duplex(&path)
    };
    let mut planner = BuiltinPlanner::new(&path, PlannerConfig::default());
    let all = planner.candidates(&r, ix(&path, "output-1"));
    assert!(all.windows(2).all(|w| w[0].tray_ns <= w[1].tray_ns));
    let feeder = |c: &super::Candidate| path.lanes[c.route.lanes[0]].module;
    let first: Vec<usize> = all.iter().take(64).map(|c| feeder(c)).collect();
    assert!(
        first.iter().any(|&f| f != first[0]),
        "the 64 quickest all start at one feeder"
    );
}

/// The module `id` of `path`.
fn ix(path: &PaperPath, id: &str) -> usize {
    path.module(id).expect(id)
}

/// One mono duplex Letter sheet from feeder-1 to output-1, released at 0.
fn mono_duplex(path: &PaperPath) -> SheetRequest {
    let mark = |side| Mark {
        side,
        ink: Ink::Mono,
    };
    SheetRequest {
        id: SheetId { job: 0, page: 0 },
        marks: vec![mark(Side::Front), mark(Side::Back)],
        feeder: Some(ix(path, "feeder-1")),
        output: Some(ix(path, "output-1")),
        release_ns: 0,
        length_m: 0.2794,
        job_sheets: 1,
    }
}

/// A candidate's holds as `split_segments` lays them out: each segment's a
/// contiguous range of the compiled holds, in segment order, then those
/// spanning a wait; every hold in exactly one place, and in the segment its
/// own span says (the waits at the shape's rest ports); within each, in the
/// order the shape's holds have scarce resources first (the greedy's lower
/// bound reads a segment's first holds).
#[test]
fn a_candidates_holds_lie_segment_by_segment_then_across_waits() {
    let spec = topology::parc::builtin("parc-hypermodular").expect("built-in fixture");
    let path = PaperPath::build(&spec).expect("valid fixture");
    let mark = |side, ink| Mark { side, ink };
    let r = SheetRequest {
        id: SheetId { job: 0, page: 0 },
        marks: vec![mark(Side::Front, Ink::Colour), mark(Side::Back, Ink::Mono)],
        feeder: None,
        output: None,
        release_ns: 0,
        length_m: 0.2794,
        job_sheets: 1,
    };
    let mut planner = BuiltinPlanner::new(&path, PlannerConfig::default());
    let output = planner.allowed_outputs(&r)[0];
    let cands = planner.candidates(&r, output);
    let resting = cands.iter().filter(|c| c.segments.len() > 1).count();
    assert!(
        resting > 0,
        "some candidates rest (in an inverter, before rejoining)"
    );
    for c in &cands {
        let waits = super::fit::Waits::of(c);
        assert_eq!(c.segments.len(), waits.0.len() + 1);
        assert_eq!(c.hold_segs.len(), c.compiled.len());
        let mut next = 0;
        for (k, range) in c.segments.iter().enumerate() {
            assert_eq!(range.start, next, "segment {k} follows the one before");
            next = range.end;
            for h in c.segment(k) {
                let span = crate::reserve::Reservations::span(h);
                assert_eq!(waits.segments(span), (k, k));
            }
        }
        let mut holds = planner.holds(&c.shape);
        super::candidates::scarce_first(&mut holds);
        let original = planner.reservations.compile(&holds);
        assert_eq!(original.len(), c.compiled.len());
        let runs = c
            .segments
            .iter()
            .cloned()
            .chain(std::iter::once(next..c.compiled.len()));
        for range in runs {
            // A subsequence of the original order.
            let mut rest = original.iter();
            for h in &c.compiled[range] {
                assert!(rest.any(|o| o == h), "a hold out of its order");
            }
        }
        let across: Vec<usize> = c.bridging.iter().map(|&(i, _, _)| i).collect();
        assert_eq!(across, (next..c.compiled.len()).collect::<Vec<_>>());
        for (h, a, b) in c.bridging() {
            assert!(a < b);
            assert_eq!(
                waits.segments(crate::reserve::Reservations::span(h)),
                (a, b)
            );
        }
    }
}
