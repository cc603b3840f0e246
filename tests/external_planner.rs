//! End-to-end tests of `paperpath plan --planner CMD` (the external planner
//! protocol of `scenarios/external-planner.md`) with the example planner.
//!
//! Needs: the `--planner CMD` flag of `plan`, calling
//! `external::plan_external` (crates/paperpath/external.rs) instead of the
//! built-in planner; and `python3` on the PATH (the tests that run the
//! example planner skip, saying so, without it).

use serde_json::Value;
use std::process::{Command, Output};

fn paperpath(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_paperpath"))
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .args(args)
        .output()
        .expect("run paperpath")
}

fn python3() -> bool {
    let found = Command::new("python3")
        .arg("--version")
        .output()
        .is_ok_and(|o| o.status.success());
    if !found {
        eprintln!("skipped: python3 is not installed");
    }
    found
}

const EXAMPLE: &str = "python3 scenarios/example_planner.py";

fn plan_json(planner: &str, scenario: &str) -> Value {
    let out = paperpath(&["plan", "--planner", planner, scenario, "--json"]);
    assert!(
        out.status.success(),
        "status {:?}\n{}",
        out.status.code(),
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).expect("one JSON object")
}

#[test]
fn example_planner_plans_the_tutorial() {
    if !python3() {
        return;
    }
    let report = plan_json(EXAMPLE, "scenarios/line-simplex.ron");
    assert_eq!(report["sheets"], 10);
    assert_eq!(report["violations"], 0, "{}", report["violation_list"]);
    assert_eq!(report["unplanned"].as_array().map(Vec::len), Some(0));
    assert_eq!(report["in_order"], true);
    let sheets = report["per_sheet"].as_array().unwrap();
    assert_eq!(sheets.len(), 10);
    // It feeds each sheet once the one before has left.
    for w in sheets.windows(2) {
        let (done, feed) = (w[0]["done_s"].as_f64(), w[1]["feed_s"].as_f64());
        assert!(feed > done, "{feed:?} after {done:?}");
    }
    let route: Vec<&str> = sheets[0]["route"]
        .as_array()
        .unwrap()
        .iter()
        .map(|m| m.as_str().unwrap())
        .collect();
    assert_eq!(route.first(), Some(&"feeder"));
    assert!(route.contains(&"engine"));
    assert_eq!(route.last(), Some(&"output"));
    assert_eq!(sheets[0]["engines"][0], "engine");
}

#[test]
fn example_planner_serves_duplex_and_colour_on_the_parc_printer() {
    if !python3() {
        return;
    }
    let report = plan_json(EXAMPLE, "scenarios/default.ron");
    assert_eq!(report["violations"], 0, "{}", report["violation_list"]);
    assert_eq!(report["unplanned"].as_array().map(Vec::len), Some(0));
    assert_eq!(report["sheets"], 64);
}

#[cfg(unix)]
#[test]
fn a_planner_that_exits_is_a_runtime_error() {
    let out = paperpath(&["plan", "--planner", "exit 3", "scenarios/line-simplex.ron"]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{err}");
    assert!(err.contains("exited with status 3"), "{err}");
    assert!(out.stdout.is_empty());
}

#[cfg(unix)]
#[test]
fn a_malformed_answer_is_a_runtime_error() {
    let planner = r#"read l; echo '{"type":"ready","protocol":1}'; read l; echo '{"type":"plan","lanes":[0,1],"feed_s":0}'; read l"#;
    let out = paperpath(&["plan", "--planner", planner, "scenarios/line-simplex.ron"]);
    // Undo miette's wrapping (its gutter and line breaks) before matching.
    let err: String = String::from_utf8_lossy(&out.stderr)
        .replace('│', " ")
        .split_whitespace()
        .collect::<Vec<_>>()
        .join(" ");
    assert_eq!(out.status.code(), Some(1), "{err}");
    assert!(
        err.contains("plan of sheet 0.0") && err.contains("not in the tray"),
        "{err}"
    );
}

/// A planner that plans nothing: every sheet is reported unplanned (exit 2,
/// code `paperpath::unplannable`), none also as a violation, and what the
/// report cannot measure reads "–" / "n/a" (null in JSON), not inf or 0.
#[cfg(unix)]
#[test]
fn sheets_a_planner_leaves_unplanned_are_reported_only_as_unplanned() {
    let planner = r#"read l; echo '{"type":"ready","protocol":1}'; while read l; do case "$l" in *'"type":"plan"'*) echo '{"type":"no_route","why":"nope"}';; esac; done"#;
    let scenario = "scenarios/line-simplex.ron";
    let out = paperpath(&["plan", "--planner", planner, scenario, "--json"]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(err.contains("paperpath::unplannable"), "{err}");
    assert!(err.contains("10 sheet(s) cannot be planned"), "{err}");
    let v: Value = serde_json::from_slice(&out.stdout).expect("one JSON object");
    assert_eq!(v["sheets"], 0);
    assert_eq!(v["unplanned"].as_array().unwrap().len(), 10);
    assert_eq!(v["violations"], 0, "{}", v["violation_list"]);
    assert_eq!(v["makespan_s"], Value::Null);
    assert_eq!(v["throughput_ppm"], Value::Null);
    let out = paperpath(&["plan", "--planner", planner, scenario]);
    assert_eq!(out.status.code(), Some(2));
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(!text.contains("inf"), "{text}");
    let row = text
        .lines()
        .find(|l| l.trim_start().starts_with("ten "))
        .unwrap();
    assert_eq!(
        row.split_whitespace().collect::<Vec<_>>(),
        ["ten", "0", "–", "–", "–", "–"]
    );
    assert!(text.contains("throughput      n/a"), "{text}");
    assert!(text.contains("violations      0"), "{text}");
}

#[test]
fn an_empty_planner_command_is_bad_input() {
    for planner in ["", "  "] {
        let out = paperpath(&["plan", "--planner", planner, "scenarios/line-simplex.ron"]);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{err}");
        assert!(err.contains("--planner"), "{err}");
    }
}
