//! The `study` section is checked when the scenario loads: runs, and each
//! sweep's path and values as `--set` would set them.

use scenario::{ErrorKind, load_str};
use std::path::Path;

fn with_study(study: &str) -> String {
    format!(
        r#"Scenario(
    name: "s",
    fixture: Builtin("line-with-engine"),
    jobs: [(id: "a", release: At(t_ms: 0), sheets: Uniform(count: 3, front: Mono))],
    study: {study},
)"#
    )
}

/// `(path, message, line)` of every problem.
fn problems(study: &str) -> Vec<(String, String, usize)> {
    let e = load_str(Path::new("t.ron"), &with_study(study), &[]).expect_err("must fail");
    assert_eq!(e.kind, ErrorKind::Invalid, "{e}");
    e.problems
        .into_iter()
        .map(|p| (p.path, p.message, p.line_col.expect("located").0))
        .collect()
}

fn only(study: &str, path: &str, words: &str) {
    let found = problems(study);
    assert_eq!(found.len(), 1, "{found:?}");
    let (p, m, line) = &found[0];
    assert_eq!(p, path, "{found:?}");
    assert!(m.contains(words), "{found:?}");
    assert_eq!(*line, 5, "{found:?}");
}

#[test]
fn a_valid_study_loads() {
    let study = r#"(runs: 3, sweeps: [
        (path: "disturbances.accel_noise_mps2", values: ["0.0", "0.5"]),
        (path: "jobs[0].release", values: ["At(t_ms: 5)", "Rate(sheets_per_min: 60)"]),
        (path: "planner.forward_only", values: ["true", "false"]),
        (path: "jobs[0].sheets.Uniform.back", values: ["Mono"]),
    ])"#;
    assert!(load_str(Path::new("t.ron"), &with_study(study), &[]).is_ok());
}

#[test]
fn zero_runs_are_refused() {
    only("(runs: 0)", "study.runs", "at least one run");
}

#[test]
fn a_sweep_path_no_override_can_set_is_refused() {
    only(
        r#"(sweeps: [(path: "no.such.path", values: ["1"])])"#,
        "study.sweeps[0].path",
        "Unexpected field named `no`",
    );
    only(
        r#"(sweeps: [(path: "planner.zz", values: ["1"])])"#,
        "study.sweeps[0].path",
        "`zz`",
    );
    only(
        r#"(sweeps: [(path: "jobs[4].id", values: ["\"b\""])])"#,
        "study.sweeps[0].path",
        "'jobs' has 1 element(s)",
    );
    only(
        r#"(sweeps: [(path: "a..b", values: ["1"])])"#,
        "study.sweeps[0].path",
        "not a field path",
    );
}

#[test]
fn sweep_values_that_are_not_ron_or_not_of_the_fields_type_are_refused() {
    only(
        r#"(sweeps: [(path: "seed", values: ["1", "zz"])])"#,
        "study.sweeps[0].values[1]",
        "`zz` cannot be set at seed",
    );
    only(
        r#"(sweeps: [(path: "disturbances.accel_noise_mps2", values: ["[1,"])])"#,
        "study.sweeps[0].values[0]",
        "not one RON value",
    );
    only(
        r#"(sweeps: [(path: "jobs[0].release", values: ["Soon(t_ms: 1)"])])"#,
        "study.sweeps[0].values[0]",
        "Soon",
    );
    only(
        r#"(sweeps: [(path: "seed", values: [])])"#,
        "study.sweeps[0].values",
        "at least one value",
    );
}

#[test]
fn the_reviewers_study_reports_every_problem() {
    let found = problems(r#"(runs: 0, sweeps: [(path: "no.such.path", values: ["1","zz"])])"#);
    let paths: Vec<&str> = found.iter().map(|(p, _, _)| p.as_str()).collect();
    assert_eq!(paths, ["study.runs", "study.sweeps[0].path"], "{found:?}");
}

#[test]
fn a_deeply_nested_sweep_value_is_refused_without_overflow() {
    let deep = format!("{}{}", "(".repeat(100_000), ")".repeat(100_000));
    only(
        &format!(r#"(sweeps: [(path: "seed", values: ["{deep}"])])"#),
        "study.sweeps[0].values[0]",
        "nested more than 128 levels deep",
    );
}
