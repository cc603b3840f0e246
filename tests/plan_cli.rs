//! End-to-end tests of `paperpath plan`.

use std::process::{Command, Output};

fn paperpath(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_paperpath"))
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .args(args)
        .output()
        .expect("run paperpath")
}

/// A fresh directory for one test's output files.
fn scratch(name: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("paperpath-plan-{name}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    dir
}

fn plan_json(args: &[&str]) -> serde_json::Value {
    let mut all = vec!["plan", "--json"];
    all.extend_from_slice(args);
    let out = paperpath(&all);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).expect("one JSON object")
}

#[test]
fn default_scenario_plans_every_sheet_in_order_without_violations() {
    let v = plan_json(&[]);
    assert_eq!(v["sheets"], 64);
    assert_eq!(v["violations"], 0, "{}", v["violation_list"]);
    assert_eq!(v["in_order"], true);
    assert!(v["unplanned"].as_array().unwrap().is_empty());
    let ppm = v["throughput_ppm"].as_f64().unwrap();
    let bound = v["throughput_bound_ppm"].as_f64().unwrap();
    assert!(ppm > 0.0 && ppm <= bound * 1.0001, "{ppm} vs bound {bound}");
    for key in ["p50", "p99", "max"] {
        assert!(v["planning_time_us"][key].as_f64().is_some(), "{key}");
    }
    // The duplex report goes on a cycle once the other two jobs are planned.
    let cycles = v["cycles"].as_array().unwrap();
    assert_eq!(cycles.len(), 1, "{cycles:?}");
    assert_eq!(cycles[0]["job"], "report");
    let from = cycles[0]["from_page"].as_u64().unwrap();
    assert!(from > 0 && from < 40, "{from}");
    // The slowest sheet is the max of the times, and includes a cycle
    // search exactly when it is a cycled job's first page or its cycle's.
    let slowest = &v["slowest_sheet"];
    assert_eq!(slowest["planning_time_us"], v["planning_time_us"]["max"]);
    let page = slowest["page"].as_u64().unwrap();
    let searched = slowest["job"] == "report" && (page == 0 || page == from);
    assert_eq!(slowest["cycle_search"], searched, "{slowest}");
    let sheet = &v["per_sheet"][0];
    let route = sheet["route"].as_array().unwrap();
    assert!(
        route
            .first()
            .unwrap()
            .as_str()
            .unwrap()
            .starts_with("feeder")
    );
    assert!(
        route
            .last()
            .unwrap()
            .as_str()
            .unwrap()
            .starts_with("output")
    );
    assert_eq!(
        sheet["waypoints"].as_array().unwrap().len(),
        route.len() + 1
    );
    assert_eq!(sheet["law"].as_array().unwrap().len(), route.len());
}

#[test]
fn plans_are_deterministic() {
    let strip = |mut v: serde_json::Value| {
        let o = v.as_object_mut().unwrap();
        o.remove("planning_time_us");
        o.remove("slowest_sheet");
        v
    };
    let a = strip(plan_json(&["scenarios/mixed-long.ron"]));
    let b = strip(plan_json(&["scenarios/mixed-long.ron"]));
    assert_eq!(a, b);
}

#[test]
fn failed_engines_lower_throughput_and_the_bound() {
    let all = plan_json(&["scenarios/line-simplex.ron"]);
    let path = "scenarios/default.ron";
    let four = plan_json(&[path]);
    let one = plan_json(&[
        path,
        "--set",
        r#"disturbances.failed_modules=["engine-2","engine-3","engine-4"]"#,
    ]);
    assert_eq!(one["violations"], 0);
    assert!(one["throughput_bound_ppm"].as_f64() < four["throughput_bound_ppm"].as_f64());
    for s in one["per_sheet"].as_array().unwrap() {
        assert_eq!(
            s["engines"]
                .as_array()
                .unwrap()
                .iter()
                .filter(|e| *e != "engine-1")
                .count(),
            0
        );
    }
    assert_eq!(all["violations"], 0);
}

#[test]
fn colour_on_a_mono_printer_is_bad_input() {
    let out = paperpath(&[
        "plan",
        "scenarios/line-simplex.ron",
        "--set",
        "jobs[0].sheets=Uniform(count: 2, front: Colour)",
    ]);
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("no colour engine"), "{err}");
}

#[test]
fn svg_chart_has_a_bar_for_every_stay_in_a_charted_module() {
    let dir = scratch("svg");
    let file = dir.join("plan.svg");
    let file_s = file.to_str().unwrap();
    let v = plan_json(&["--svg", file_s]);
    let svg = std::fs::read_to_string(&file).expect("chart written");
    assert!(svg.starts_with("<?xml") && svg.ends_with("</svg>\n"));
    for label in [
        "feeder-1", "engine-4", "inverter", "output-3", "report", "letters",
    ] {
        assert!(svg.contains(&format!(">{label}<")), "{label} missing");
    }
    // One filled bar per visit of a feeder, engine, inverter (the return
    // path's, or an engine's exit towards highway-2) or output, counted
    // independently from the JSON routes (a duplex sheet visits an engine
    // twice).
    let charted = |m: &str| {
        let engine = m
            .strip_prefix("engine-")
            .is_some_and(|n| n.chars().all(|c| c.is_ascii_digit()));
        engine
            || m == "inverter"
            || (m.starts_with("engine-") && m.ends_with("-to-hw2"))
            || m.starts_with("feeder-")
            || m.starts_with("output-")
    };
    let visits: usize = v["per_sheet"]
        .as_array()
        .unwrap()
        .iter()
        .flat_map(|s| s["route"].as_array().unwrap())
        .filter(|m| charted(m.as_str().unwrap()))
        .count();
    assert_eq!(svg.matches("<path ").count(), visits);
    // The same plan draws the same bytes.
    let again = dir.join("again.svg");
    let out = paperpath(&["plan", "--svg", again.to_str().unwrap()]);
    assert!(out.status.success());
    assert!(
        std::fs::read(&again).unwrap() == svg.as_bytes(),
        "chart differs between runs"
    );
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn svg_chart_into_a_missing_directory_fails_at_runtime_and_writes_nothing() {
    let out = paperpath(&["plan", "--svg", "no-such-dir/plan.svg"]);
    assert_eq!(out.status.code(), Some(1));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("no-such-dir/plan.svg"), "{err}");
    // The cause once, in the message (not again as a miette cause).
    assert_eq!(err.matches("No such file or directory").count(), 1, "{err}");
    assert!(!std::path::Path::new("no-such-dir").exists());
}

/// The busiest module's load (from the verifier's stays) against the
/// throughput measured at the trays: the same figure two ways.
#[test]
fn utilization_of_the_binding_module_matches_the_throughput() {
    let busy = |v: &serde_json::Value, m: &str| {
        v["utilization"]
            .as_array()
            .unwrap()
            .iter()
            .find(|u| u["module"] == m)
            .and_then(|u| u["busy"].as_f64())
            .unwrap_or_else(|| panic!("{m} not in {}", v["utilization"]))
    };
    // Simplex: one output takes every sheet, a pitch (Letter + 20 mm at
    // 1 m/s) each.
    let v = plan_json(&[
        "scenarios/mixed-long.ron",
        "--set",
        "jobs[0].sheets=Uniform(count: 64, front: Mono)",
    ]);
    let ppm = v["throughput_ppm"].as_f64().unwrap();
    let expected = ppm / 60.0 * (0.2794 + 0.020) / 1.0;
    let got = busy(&v, "output-1");
    assert!((got - expected).abs() < 0.01, "{got} vs {expected}");
    // Every sheet crosses it: it is among the busiest (an engine may tie).
    let top = v["utilization"][0]["busy"].as_f64().unwrap();
    assert!(got >= top - 0.01, "output-1 {got}, busiest {top}");
    // Duplex round the return path (the engines' inverting exits failed):
    // every sheet passes its inverter once, which sets the bound, so the
    // inverter's load is the throughput's share of the bound.
    let v = plan_json(&[
        "scenarios/mixed-long.ron",
        "--set",
        "jobs[0].sheets=Uniform(count: 64, front: Mono, back: Mono)",
        "--set",
        r#"disturbances.failed_modules=["engine-1-to-hw2","engine-2-to-hw2","engine-3-to-hw2","engine-4-to-hw2"]"#,
    ]);
    assert_eq!(v["bound_limited_by"], "duplex path (inverter) flow");
    let share = v["throughput_ppm"].as_f64().unwrap() / v["throughput_bound_ppm"].as_f64().unwrap();
    assert!(
        (busy(&v, "inverter") - share).abs() < 0.01,
        "{} vs {share}",
        v["utilization"]
    );
}

#[test]
fn run_is_the_readme_main_job_and_plans_like_plan() {
    let strip = |mut v: serde_json::Value| {
        let o = v.as_object_mut().unwrap();
        o.remove("planning_time_us");
        o.remove("slowest_sheet");
        v
    };
    let out = paperpath(&["run", "--json"]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let run: serde_json::Value = serde_json::from_slice(&out.stdout).expect("one JSON object");
    assert_eq!(strip(run), strip(plan_json(&[])));
    let human = paperpath(&["run"]);
    assert!(human.status.success());
    let text = String::from_utf8_lossy(&human.stdout);
    assert!(text.contains("plan of 'default'"));
    // The sheets whose search `max_evaluations` cut short (no deadline set).
    let fallbacks = run_fallbacks(&text);
    assert!(fallbacks > 0, "{text}");
    assert_eq!(Some(fallbacks), strip(plan_json(&[]))["fallbacks"].as_u64());
}

#[test]
fn one_sheet_has_no_steady_state_load_but_still_a_chart() {
    let dir = scratch("one");
    let file = dir.join("one.svg");
    let v = plan_json(&[
        "scenarios/line-simplex.ron",
        "--set",
        "jobs[0].sheets=Uniform(count: 1, front: Mono)",
        "--svg",
        file.to_str().unwrap(),
    ]);
    assert_eq!(v["sheets"], 1);
    assert_eq!(v["utilization"], serde_json::json!([]));
    // One sheet measures no rate: null, "n/a" (not 0.0).
    assert_eq!(v["throughput_ppm"], serde_json::Value::Null);
    assert!(v["makespan_s"].as_f64().is_some_and(|m| m > 0.0));
    let out = paperpath(&[
        "plan",
        "scenarios/line-simplex.ron",
        "--set",
        "jobs[0].sheets=Uniform(count: 1, front: Mono)",
    ]);
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(text.contains("throughput      n/a"), "{text}");
    let row = text
        .lines()
        .find(|l| l.trim_start().starts_with("ten "))
        .unwrap();
    assert!(row.trim_end().ends_with("n/a"), "{row}");
    let svg = std::fs::read_to_string(&file).expect("chart written");
    assert!(svg.contains(">engine<") && svg.ends_with("</svg>\n"));
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn sheets_the_failed_modules_leave_unprintable_are_bad_input_and_nothing_is_written() {
    let dir = scratch("all-engines-failed");
    let svg = dir.join("plan.svg");
    let failed = r#"disturbances.failed_modules=["engine-1","engine-2","engine-3","engine-4"]"#;
    let out = paperpath(&["plan", "--set", failed, "--svg", svg.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("failed_modules"), "{err}");
    assert!(!svg.exists(), "a chart of an impossible plan was written");
    let out = paperpath(&["check", "scenarios/default.ron", "--set", failed]);
    assert_eq!(out.status.code(), Some(2), "check let it pass");
}

/// The count on the human report's `fallbacks` line.
fn run_fallbacks(text: &str) -> u64 {
    text.lines()
        .find_map(|l| l.trim_start().strip_prefix("fallbacks"))
        .and_then(|rest| rest.split_whitespace().next())
        .and_then(|n| n.parse().ok())
        .unwrap_or(0)
}
