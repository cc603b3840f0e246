//! The model and its validation on small hand-built fixtures.

use proptest::prelude::*;
use topology::*;

fn nip(at_mm: f64) -> NipSpec {
    NipSpec {
        at_mm,
        a_max_mps2: 10.0,
        v_max_mps: 1.5,
        microstep_um: None,
    }
}

fn lane(from: Option<&str>, to: Option<&str>, length_mm: f64, nips: &[f64]) -> LaneSpec {
    LaneSpec {
        from: from.map(str::to_string),
        to: to.map(str::to_string),
        path: None,
        length_mm: Some(length_mm),
        nips: nips.iter().map(|&a| nip(a)).collect(),
        ..LaneSpec::default()
    }
}

fn module(id: &str, kind: ModuleKind, lanes: Vec<LaneSpec>) -> ModuleSpec {
    ModuleSpec {
        id: id.into(),
        kind,
        group: None,
        lanes,
    }
}

fn feeder(id: &str, to: &str) -> ModuleSpec {
    module(
        id,
        ModuleKind::Feeder {
            feed_interval_ms: 0.0,
            presents: Side::Front,
        },
        vec![lane(None, Some(to), 140.0, &[40.0, 110.0])],
    )
}

fn output(id: &str, from: &str) -> ModuleSpec {
    module(
        id,
        ModuleKind::Output {
            capacity_sheets: 0,
            facing: None,
        },
        vec![lane(Some(from), None, 140.0, &[30.0, 100.0])],
    )
}

fn nipm(id: &str, from: &str, to: &str) -> ModuleSpec {
    module(
        id,
        ModuleKind::Nip,
        vec![lane(Some(from), Some(to), 140.0, &[30.0, 100.0])],
    )
}

fn engine(id: &str, ink: Ink, from: &str, to: &str) -> ModuleSpec {
    let kind = ModuleKind::MarkingEngine {
        ink,
        process_speed_mps: 0.5,
        image_time_ms: 300.0,
    };
    module(
        id,
        kind,
        vec![lane(Some(from), Some(to), 280.0, &[30.0, 140.0, 250.0])],
    )
}

fn fixture(modules: Vec<ModuleSpec>) -> FixtureSpec {
    FixtureSpec {
        name: "test".into(),
        description: String::new(),
        sheet_sizes: default_sheet_sizes(),
        modules,
    }
}

/// feeder → engine (mono) → split: straight to output, or through an
/// inverter and a colour engine back to a merge before the output.
fn duplex_fixture() -> FixtureSpec {
    let split = module(
        "split",
        ModuleKind::Director {
            role: DirectorRole::OffRamp,
            switch_time_ms: 5.0,
        },
        vec![
            lane(Some("p2"), Some("p3"), 140.0, &[30.0, 100.0]),
            lane(Some("p2"), Some("q0"), 140.0, &[30.0, 100.0]),
        ],
    );
    let inverter = module(
        "inv",
        ModuleKind::Inverter { dwell_ms: 50.0 },
        vec![lane(Some("q0"), Some("q1"), 200.0, &[30.0, 100.0, 170.0])],
    );
    let merge = module(
        "merge",
        ModuleKind::Director {
            role: DirectorRole::OnRamp,
            switch_time_ms: 5.0,
        },
        vec![
            lane(Some("p3"), Some("p4"), 140.0, &[30.0, 100.0]),
            lane(Some("q2"), Some("p4"), 140.0, &[30.0, 100.0]),
        ],
    );
    fixture(vec![
        feeder("feed", "p0"),
        nipm("n1", "p0", "p1"),
        engine("mono", Ink::Mono, "p1", "p2"),
        split,
        inverter,
        engine("colour", Ink::Colour, "q1", "q2"),
        merge,
        output("out", "p4"),
    ])
}

/// The module `id` of `spec`, to change it.
fn module_mut<'a>(spec: &'a mut FixtureSpec, id: &str) -> &'a mut ModuleSpec {
    spec.modules.iter_mut().find(|m| m.id == id).expect(id)
}

fn errors(spec: &FixtureSpec) -> Vec<TopologyError> {
    PaperPath::build(spec).expect_err("invalid").0
}

fn has(errs: &[TopologyError], path: &str, words: &str) -> bool {
    errs.iter()
        .any(|e| e.path == path && e.message.contains(words))
}

#[test]
fn duplex_fixture_builds_with_counts() {
    let p = PaperPath::build(&duplex_fixture()).expect("valid");
    assert_eq!(p.modules.len(), 8);
    assert_eq!(p.lanes.len(), 10);
    assert_eq!(p.nip_count(), 2 * 7 + 3 * 3);
    // Boundary ports p0..p4, q0..q2; plus one source and one tray.
    assert_eq!(p.sensors.len(), 8);
    assert_eq!(p.ports.len(), 10);
    assert_eq!(p.graph.edge_count(), 10);
}

#[test]
fn routes_follow_the_marks() {
    let p = PaperPath::build(&duplex_fixture()).unwrap();
    let mono_simplex = RouteRequest {
        marks: vec![Mark {
            side: Side::Front,
            ink: Ink::Mono,
        }],
        ..Default::default()
    };
    let r = p.fastest_route(&mono_simplex).expect("route");
    let ids: Vec<&str> = r
        .lanes
        .iter()
        .map(|&l| p.modules[p.lanes[l].module].id.as_str())
        .collect();
    assert_eq!(ids, ["feed", "n1", "mono", "split", "merge", "out"]);
    assert_eq!(r.marks.len(), 1);
    // Duplex, colour back: through the inverter to the colour engine.
    let duplex = RouteRequest {
        marks: vec![
            Mark {
                side: Side::Front,
                ink: Ink::Mono,
            },
            Mark {
                side: Side::Back,
                ink: Ink::Colour,
            },
        ],
        ..Default::default()
    };
    let r = p.fastest_route(&duplex).expect("duplex route");
    let ids: Vec<&str> = r
        .lanes
        .iter()
        .map(|&l| p.modules[p.lanes[l].module].id.as_str())
        .collect();
    assert_eq!(
        ids,
        [
            "feed", "n1", "mono", "split", "inv", "colour", "merge", "out"
        ]
    );
    let total: f64 = r.lanes.iter().map(|&l| p.lanes[l].length_m).sum();
    assert!((r.length_m - total).abs() < 1e-12);
    // Colour front is impossible: the only colour engine sees the back.
    let colour_front = RouteRequest {
        marks: vec![Mark {
            side: Side::Front,
            ink: Ink::Colour,
        }],
        ..Default::default()
    };
    assert!(p.fastest_route(&colour_front).is_none());
}

#[test]
fn gripping_nips_lie_under_the_sheet() {
    let p = PaperPath::build(&duplex_fixture()).unwrap();
    let r = p
        .fastest_route(&RouteRequest {
            marks: vec![Mark {
                side: Side::Front,
                ink: Ink::Mono,
            }],
            ..Default::default()
        })
        .unwrap();
    let sheet = 0.2794;
    for step in 0..200 {
        let lead = r.length_m * step as f64 / 200.0;
        let under = r.gripping(&p, lead, sheet);
        for n in &under {
            assert!(n.at_m <= lead && n.at_m >= lead - sheet);
        }
        if lead > 0.05 {
            assert!(!under.is_empty(), "lead at {lead}: no nip grips the sheet");
        }
        if let Some((i, s)) = r.locate(lead) {
            assert!(s >= 0.0 && s <= p.lanes[r.lanes[i]].length_m + 1e-12);
        }
    }
}

#[test]
fn duplicate_ids_and_bad_values() {
    let mut spec = duplex_fixture();
    spec.modules[1].id = "feed".into();
    spec.modules[2].lanes[0].nips[0].a_max_mps2 = 0.0;
    spec.modules[2].lanes[0].nips[1].at_mm = 900.0;
    let errs = errors(&spec);
    assert!(
        has(&errs, "modules[1].id", "duplicate module id 'feed'"),
        "{errs:?}"
    );
    assert!(has(
        &errs,
        "modules[2].lanes[0].nips[0].a_max_mps2",
        "must be a finite number > 0"
    ));
    assert!(has(
        &errs,
        "modules[2].lanes[0].nips[1].at_mm",
        "outside the lane"
    ));
}

#[test]
fn dangling_and_unreachable() {
    let mut spec = duplex_fixture();
    spec.modules[7].lanes[0].from = Some("p9".into());
    let errs = errors(&spec);
    assert!(
        errs.iter()
            .any(|e| e.message.contains("port 'p4' is dangling")),
        "{errs:?}"
    );
    assert!(
        errs.iter()
            .any(|e| e.message.contains("port 'p9' is dangling"))
    );
    assert!(has(&errs, "modules[7]", "output 'out' is unreachable"));
}

#[test]
fn merge_outside_a_director() {
    let mut spec = duplex_fixture();
    spec.modules.push(nipm("rogue", "q0", "p4"));
    let errs = errors(&spec);
    assert!(
        errs.iter().any(|e| e
            .message
            .contains("a merge must happen inside one director")),
        "{errs:?}"
    );
}

#[test]
fn loop_without_exit() {
    let mut spec = fixture(vec![
        feeder("feed", "p0"),
        nipm("n1", "p0", "p1"),
        output("out", "p1"),
    ]);
    let split = module(
        "split",
        ModuleKind::Director {
            role: DirectorRole::OffRamp,
            switch_time_ms: 0.0,
        },
        vec![
            lane(Some("p1"), Some("p2"), 140.0, &[30.0, 100.0]),
            lane(Some("p1"), Some("r0"), 140.0, &[30.0, 100.0]),
        ],
    );
    spec.modules[2].lanes[0].from = Some("p2".into());
    spec.modules.push(split);
    spec.modules.push(nipm("r1", "r0", "r1"));
    spec.modules.push(nipm("r2", "r1", "r0"));
    let errs = errors(&spec);
    assert!(
        errs.iter()
            .any(|e| e.message.contains("can reach no output")),
        "{errs:?}"
    );
}

#[test]
fn engine_faster_than_its_neighbours() {
    let mut spec = duplex_fixture();
    for n in &mut spec.modules[1].lanes[0].nips {
        n.v_max_mps = 0.4;
    }
    let errs = errors(&spec);
    assert!(
        has(
            &errs,
            "modules[1].lanes[0]",
            "edge between 'n1' and engine 'mono' is unusable"
        ),
        "{errs:?}"
    );
}

proptest! {
    /// A straight line with random nip positions: the gap check fires iff
    /// some stretch between consecutive nips (across module boundaries)
    /// exceeds the shortest sheet, computed here independently.
    #[test]
    fn nip_gap_check_matches_an_independent_scan(
        lengths in prop::collection::vec(60.0f64..300.0, 1..6),
        fractions in prop::collection::vec(prop::collection::vec(0.0f64..1.0, 0..3), 6),
    ) {
        let mut modules = vec![feeder("feed", "p0")];
        let mut all = vec![40.0, 110.0];
        let mut offset = 140.0;
        for (i, len) in lengths.iter().enumerate() {
            let mut at: Vec<f64> = fractions[i].iter().map(|f| f * len).collect();
            at.sort_by(f64::total_cmp);
            all.extend(at.iter().map(|a| offset + a));
            offset += len;
            let mut m = nipm(&format!("n{i}"), &format!("p{i}"), &format!("p{}", i + 1));
            m.lanes[0].length_mm = Some(*len);
            m.lanes[0].nips = at.iter().map(|&a| nip(a)).collect();
            modules.push(m);
        }
        modules.push(output("out", &format!("p{}", lengths.len())));
        all.extend([offset + 30.0, offset + 100.0]);
        let max_gap = all.windows(2).map(|w| w[1] - w[0]).fold(0.0, f64::max);
        let result = PaperPath::build(&fixture(modules));
        let gap_error = result.as_ref().err().is_some_and(|e| e.0.iter().any(|x| x.message.contains("gripped by nothing")));
        prop_assume!((max_gap - 279.4).abs() > 1e-6);
        prop_assert_eq!(gap_error, max_gap > 279.4, "max gap {} result {:?}", max_gap, result.err());
    }
}

/// A split's lanes meet at its entry, a merge's at its exit; two lanes
/// between the same ports are guarded along their whole length (a third
/// lane still meets them at the entry only).
#[test]
fn junctions_of_splits_merges_and_parallel_lanes() {
    let path = PaperPath::build(&duplex_fixture()).expect("valid");
    let lanes_of = |id: &str| path.modules[path.module(id).expect("module")].lanes.clone();
    for l in lanes_of("split") {
        assert_eq!(path.junction(l), Junction::Entry);
    }
    for l in lanes_of("merge") {
        assert_eq!(path.junction(l), Junction::Exit);
    }
    let mut spec = duplex_fixture();
    let split = module_mut(&mut spec, "split");
    let twin = split.lanes[0].clone();
    split.lanes.push(twin);
    let path = PaperPath::build(&spec).expect("valid with a twin lane");
    let split = path.module("split").expect("split");
    let kinds: Vec<Junction> = path.modules[split]
        .lanes
        .iter()
        .map(|&l| path.junction(l))
        .collect();
    // Lanes 0 and 2 run p2 → p3 both; lane 1 (p2 → q0) meets them at p2 only.
    assert_eq!(kinds, [Junction::Within, Junction::Entry, Junction::Within]);
}

#[test]
fn nominal_speed_is_the_slowest_nip_or_a_thousand_without_nips() {
    let mut spec = duplex_fixture();
    let split = module_mut(&mut spec, "split");
    split.lanes[0].nips[0].v_max_mps = 0.7;
    split.lanes[1].nips.clear();
    let path = PaperPath::build(&spec).expect("valid without nips on a short lane");
    let lanes = &path.modules[path.module("split").expect("split")].lanes;
    assert_eq!(path.nominal_speed(lanes[0]), 0.7);
    assert_eq!(path.nominal_speed(lanes[1]), 1e3);
    let merge = &path.modules[path.module("merge").expect("merge")].lanes;
    assert_eq!(path.nominal_speed(merge[0]), 1.5);
}
