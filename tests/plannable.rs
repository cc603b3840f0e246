//! A scenario whose every route the planner cannot time (here: nips that
//! accelerate at 1 mm/s², so no sheet reaches the engine's process speed
//! within its lanes) is bad input for `check` as for `plan`, located at the
//! job's `sheets`, and `plan` writes nothing.

use std::path::PathBuf;
use std::process::{Command, Output};

fn paperpath(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_paperpath"))
        .args(args)
        .output()
        .expect("the binary runs")
}

fn scratch() -> PathBuf {
    let dir = std::env::temp_dir().join(format!("paperpath-plannable-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    dir
}

#[test]
fn a_scenario_no_route_of_which_can_be_timed_is_refused_at_its_sheets() {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    let dir = scratch();
    let fixture = std::fs::read_to_string(root.join("fixtures/line-with-engine.ron"))
        .expect("fixture")
        .replace("a_max_mps2: 10.0", "a_max_mps2: 0.001");
    std::fs::write(dir.join("slow.ron"), fixture).expect("write fixture");
    let scenario = std::fs::read_to_string(root.join("scenarios/line-simplex.ron"))
        .expect("scenario")
        .replace("../fixtures/line-with-engine.ron", "slow.ron");
    let file = dir.join("slow-scenario.ron");
    std::fs::write(&file, scenario).expect("write scenario");
    let file = file.to_str().expect("utf-8 path");
    let svg = dir.join("never.svg");
    for args in [
        vec!["check", file],
        vec!["plan", file, "--svg", svg.to_str().expect("utf-8 path")],
    ] {
        let out = paperpath(&args);
        assert_eq!(out.status.code(), Some(2), "{args:?}");
        // miette wraps at 80 columns: compare the words.
        let err = String::from_utf8_lossy(&out.stderr).replace('│', " ");
        let err = err.split_whitespace().collect::<Vec<_>>().join(" ");
        assert!(
            err.contains("jobs[0].sheets: the planner can time no route for Mono simplex"),
            "{args:?}: {err}"
        );
        assert!(
            err.contains("slow-scenario.ron:"),
            "{args:?}: located: {err}"
        );
    }
    assert!(!svg.exists(), "plan wrote its chart");
    // The same scenario on the fixture as shipped checks and plans.
    let ok = root.join("scenarios/line-simplex.ron");
    assert_eq!(
        paperpath(&["check", ok.to_str().expect("path")])
            .status
            .code(),
        Some(0)
    );
    std::fs::remove_dir_all(&dir).ok();
}
