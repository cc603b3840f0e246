//! Values the planner's integer nanoseconds or memory could not take, and
//! plans the failed modules make impossible, are bad input: each reported
//! at its field.

use scenario::{ErrorKind, Override, load_str};
use std::path::Path;
use topology::Ink;

const SCENARIO: &str = r#"Scenario(
    name: "s",
    fixture: Builtin("parc-hypermodular"),
    jobs: [(id: "a", release: Rate(sheets_per_min: 60), sheets: Uniform(count: 4, front: Mono, back: Mono))],
)"#;

const FIXTURE: &str = r#"Fixture(
    name: "tiny",
    modules: [
        (id: "feed", kind: Feeder(), lanes: [
            (to: "p0", length_mm: 140, nips: [(at_mm: 40, a_max_mps2: 10, v_max_mps: 1.5), (at_mm: 110, a_max_mps2: 10, v_max_mps: 1.5)]),
        ]),
        (id: "out", kind: Output(), lanes: [
            (from: "p0", length_mm: 140, nips: [(at_mm: 30, a_max_mps2: 10, v_max_mps: 1.5)]),
        ]),
    ],
)"#;

/// The problems (field path, message) of `text` with `set`, which must fail
/// validation.
fn problems(text: &str, set: &[&str]) -> Vec<(String, String)> {
    let o: Vec<Override> = set.iter().map(|s| Override::parse(s).unwrap()).collect();
    let e = load_str(Path::new("t.ron"), text, &o).expect_err("must fail");
    assert_eq!(e.kind, ErrorKind::Invalid, "{e}");
    e.problems
        .into_iter()
        .map(|p| (p.path, p.message))
        .collect()
}

fn has(found: &[(String, String)], path: &str, words: &str) -> bool {
    found.iter().any(|(p, m)| p == path && m.contains(words))
}

#[test]
fn the_scenario_loads_as_given() {
    assert!(load_str(Path::new("t.ron"), SCENARIO, &[]).is_ok());
    assert!(load_str(Path::new("t.ron"), FIXTURE, &[]).is_ok());
}

#[test]
fn planner_values_out_of_range_are_reported_at_their_field() {
    for gap in ["inf", "-1", "1e6"] {
        let found = problems(SCENARIO, &[&format!("planner.min_gap_mm={gap}")]);
        assert!(has(&found, "planner.min_gap_mm", "must be in"), "{found:?}");
    }
    let found = problems(SCENARIO, &["planner.deadline_us=18446744073709552"]);
    assert!(has(&found, "planner.deadline_us", "at most"), "{found:?}");
}

#[test]
fn a_release_rate_so_low_that_releases_run_to_infinity_is_refused() {
    let found = problems(SCENARIO, &["jobs[0].release=Rate(sheets_per_min: 1e-310)"]);
    assert!(has(&found, "jobs[0].release", "at most"), "{found:?}");
}

#[test]
fn a_job_of_billions_of_sheets_is_refused_without_listing_them() {
    let set = "jobs[0].sheets=Uniform(count: 4294967295, front: Mono)";
    let found = problems(SCENARIO, &[set]);
    assert!(has(&found, "jobs[0].sheets", "at most"), "{found:?}");
}

#[test]
fn a_pattern_repeated_past_the_sheet_limit_is_refused_without_listing_it() {
    let set = "jobs[0].sheets=Repeat(times: 4294967295, sheets: [(front: Mono), (front: Colour)])";
    let found = problems(SCENARIO, &[set]);
    assert!(
        has(&found, "jobs[0].sheets", "8589934590 sheets"),
        "{found:?}"
    );
    for empty in [
        "Repeat(times: 0, sheets: [(front: Mono)])",
        "Repeat(times: 3, sheets: [])",
    ] {
        let found = problems(SCENARIO, &[&format!("jobs[0].sheets={empty}")]);
        assert!(
            has(&found, "jobs[0].sheets", "at least one sheet"),
            "{found:?}"
        );
    }
}

#[test]
fn a_repeated_pattern_is_its_sheets_in_turn() {
    let set =
        "jobs[0].sheets=Repeat(times: 3, sheets: [(front: Mono), (front: Colour, back: Mono)])";
    let o = [Override::parse(set).unwrap()];
    let Ok(scenario::Document::Scenario(s)) = load_str(Path::new("t.ron"), SCENARIO, &o) else {
        panic!("loads");
    };
    let sheets = &s.scenario.jobs[0].sheets;
    let all = sheets.expand();
    assert_eq!(sheets.count(), 6);
    assert_eq!(all.len(), 6);
    for (i, sheet) in all.iter().enumerate() {
        let want = if i % 2 == 0 {
            (Ink::Mono, None)
        } else {
            (Ink::Colour, Some(Ink::Mono))
        };
        assert_eq!((sheet.front, sheet.back), want, "sheet {i}");
    }
    assert_eq!(
        sheets.kinds(),
        vec![(Ink::Mono, None), (Ink::Colour, Some(Ink::Mono))]
    );
}

#[test]
fn sheets_no_route_can_print_without_the_failed_modules_are_reported() {
    let engines = r#"disturbances.failed_modules=["engine-1", "engine-2", "engine-3", "engine-4"]"#;
    let found = problems(SCENARIO, &[engines]);
    assert!(has(&found, "jobs[0].sheets", "failed modules"), "{found:?}");
    // One engine left: the job can still be printed.
    let three = r#"disturbances.failed_modules=["engine-2", "engine-3", "engine-4"]"#;
    let o = [Override::parse(three).unwrap()];
    assert!(load_str(Path::new("t.ron"), SCENARIO, &o).is_ok());
}

#[test]
fn fixture_values_beyond_the_planners_range_are_reported_at_their_field() {
    let cases = [
        (
            "modules[1].lanes[0].length_mm=1e7",
            "modules[1].lanes[0].length_mm",
            "at most",
        ),
        (
            "modules[0].lanes[0].nips[0].v_max_mps=1e-6",
            "modules[0].lanes[0].nips[0].v_max_mps",
            "at least",
        ),
        (
            "modules[0].lanes[0].nips[1].a_max_mps2=1e9",
            "modules[0].lanes[0].nips[1].a_max_mps2",
            "at most",
        ),
    ];
    for (set, path, words) in cases {
        let found = problems(FIXTURE, &[set]);
        assert!(has(&found, path, words), "{set}: {found:?}");
    }
}
