//! Hostile input on the command line: a scenario whose fixture is itself
//! (or a scenario naming it back), values nested 100 000 deep in a file or
//! through `--set`, and `--set` type errors. Each is bad input: a located
//! message, exit status 2, no panic, no stack overflow.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("paperpath-hostile-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn paperpath(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_paperpath"))
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .args(args)
        .output()
        .unwrap()
}

/// Exit 2, no panic, and stderr holding every one of `words` (stderr with
/// the lines miette wraps joined again).
fn bad_input(out: &Output, words: &[&str]) -> String {
    let raw = String::from_utf8_lossy(&out.stderr);
    let err = raw
        .split(|c: char| c.is_whitespace() || c == '│')
        .filter(|w| !w.is_empty())
        .collect::<Vec<_>>()
        .join(" ");
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(
        !err.contains("panicked") && !err.contains("overflow"),
        "{err}"
    );
    for w in words {
        assert!(err.contains(w), "{w:?} missing from: {err}");
    }
    err
}

fn scenario_on(fixture: &str, description: &str) -> String {
    format!(
        "Scenario(\n    name: \"s\",\n    fixture: Path(\"{fixture}\"),\n    description: {description},\n    \
         jobs: [(id: \"a\", release: At(t_ms: 0), sheets: Uniform(count: 3, front: Mono))],\n)\n"
    )
}

fn every_command(file: &Path, svg: &Path, words: &[&str]) {
    let file = file.to_str().unwrap();
    bad_input(&paperpath(&["check", file]), words);
    bad_input(&paperpath(&["plan", file]), words);
    bad_input(
        &paperpath(&["draw", file, "-o", svg.to_str().unwrap()]),
        words,
    );
    assert!(!svg.exists());
}

#[test]
fn scenarios_that_are_their_own_fixture_are_refused_by_every_command() {
    let dir = scratch("self");
    let me = dir.join("me.ron");
    std::fs::write(&me, scenario_on("me.ron", "\"\"")).unwrap();
    let svg = dir.join("out.svg");
    every_command(
        &me,
        &svg,
        &["me.ron:3:14: fixture:", "is a scenario, not a fixture"],
    );
    let (a, b) = (dir.join("a.ron"), dir.join("b.ron"));
    std::fs::write(&a, scenario_on("b.ron", "\"\"")).unwrap();
    std::fs::write(&b, scenario_on("a.ron", "\"\"")).unwrap();
    every_command(
        &a,
        &svg,
        &[
            "a.ron:3:14: fixture:",
            "b.ron' is a scenario, not a fixture",
        ],
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn values_nested_100000_deep_are_refused_in_a_file() {
    let dir = scratch("deep");
    let deep = format!("{}{}", "[".repeat(100_000), "]".repeat(100_000));
    let scenario = dir.join("s.ron");
    std::fs::write(&scenario, scenario_on("f.ron", &deep)).unwrap();
    let fixture = dir.join("f.ron");
    std::fs::write(
        &fixture,
        format!("Fixture(name: \"f\", description: {deep}, modules: [])"),
    )
    .unwrap();
    let svg = dir.join("out.svg");
    let too_deep = "description: values nested more than 128 levels deep";
    every_command(&scenario, &svg, &["s.ron:4:", too_deep]);
    let err = bad_input(
        &paperpath(&["check", fixture.to_str().unwrap()]),
        &["f.ron:1:", too_deep],
    );
    assert!(err.len() < 2000, "no snippet of a 200 kB line: {err}");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn values_nested_deep_are_refused_through_set() {
    // An argument is at most 128 KiB on Linux: 50 000 levels.
    let deep = format!("description={}{}", "[".repeat(50_000), "]".repeat(50_000));
    for file in ["fixtures/one-module.ron", "scenarios/default.ron"] {
        let out = paperpath(&["check", file, "--set", &deep]);
        let err = bad_input(
            &out,
            &["--set description=[[[", "nested more than 128 levels deep"],
        );
        assert!(err.len() < 2000, "the value is not repeated whole: {err}");
    }
}

#[test]
fn a_set_type_error_names_the_set_argument_not_a_file_line() {
    let out = paperpath(&["check", "fixtures/one-module.ron", "--set", "name=5"]);
    let err = bad_input(
        &out,
        &["fixtures/one-module.ron: name: --set name=5: Expected string"],
    );
    assert!(
        !err.contains("name: 5"),
        "no snippet of text the file does not hold: {err}"
    );
    assert!(!err.contains("one-module.ron:16"), "{err}");
}
