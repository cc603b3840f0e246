//! A scenario's `fixture`: a file that is a scenario (itself, or one that
//! points back), a path that cannot be read, and an inline fixture's errors,
//! each reported at the value at fault.

use scenario::{ErrorKind, LoadError, load};
use std::path::{Path, PathBuf};

/// A fresh directory for one test's files.
fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!(
        "paperpath-scenario-refs-{name}-{}",
        std::process::id()
    ));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn scenario_on(name: &str, fixture: &str) -> String {
    format!(
        r#"Scenario(
    name: "{name}",
    fixture: {fixture},
    jobs: [(id: "a", release: At(t_ms: 0), sheets: Uniform(count: 3, front: Mono))],
)
"#
    )
}

fn fails(file: &Path) -> LoadError {
    load(file, &[]).expect_err("must fail")
}

/// The first problem is at the `fixture` field (line 3, column 14) of `file`.
fn at_fixture_field(e: &LoadError, file: &Path, words: &str) {
    assert_eq!(e.file, file, "{e}");
    let p = &e.problems[0];
    assert_eq!(p.path, "fixture", "{e}");
    assert_eq!(p.line_col, Some((3, 14)), "{e}");
    assert!(p.message.contains(words), "{e}");
}

#[test]
fn a_scenario_whose_fixture_is_itself_is_refused_at_its_fixture_field() {
    let dir = scratch("self");
    let file = dir.join("x.ron");
    std::fs::write(&file, scenario_on("x", r#"Path("x.ron")"#)).unwrap();
    let e = fails(&file);
    assert_eq!(e.kind, ErrorKind::Invalid);
    at_fixture_field(&e, &file, "is a scenario, not a fixture");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn two_scenarios_naming_each_other_are_refused_at_the_first() {
    let dir = scratch("mutual");
    let (a, b) = (dir.join("a.ron"), dir.join("b.ron"));
    std::fs::write(&a, scenario_on("a", r#"Path("b.ron")"#)).unwrap();
    std::fs::write(&b, scenario_on("b", r#"Path("a.ron")"#)).unwrap();
    at_fixture_field(&fails(&a), &a, "b.ron' is a scenario, not a fixture");
    at_fixture_field(&fails(&b), &b, "a.ron' is a scenario, not a fixture");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_scenario_file_with_a_broken_fixture_of_its_own_is_still_just_a_scenario() {
    // The target's own fixture is never looked at.
    let dir = scratch("nested");
    let (a, b) = (dir.join("a.ron"), dir.join("b.ron"));
    std::fs::write(&a, scenario_on("a", r#"Path("b.ron")"#)).unwrap();
    std::fs::write(&b, scenario_on("b", r#"Path("nowhere.ron")"#)).unwrap();
    at_fixture_field(&fails(&a), &a, "is a scenario, not a fixture");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_fixture_path_that_is_a_directory_is_reported_at_the_fixture_field() {
    let dir = scratch("dir");
    std::fs::create_dir_all(dir.join("sub")).unwrap();
    let file = dir.join("s.ron");
    std::fs::write(&file, scenario_on("s", r#"Path("sub")"#)).unwrap();
    let e = fails(&file);
    at_fixture_field(&e, &file, "cannot be read");
    assert!(
        e.to_string().contains("s.ron:3:14: fixture: fixture file"),
        "{e}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn errors_in_a_fixture_file_are_reported_in_that_file() {
    let dir = scratch("fixture");
    let file = dir.join("s.ron");
    std::fs::write(&file, scenario_on("s", r#"Path("f.ron")"#)).unwrap();
    std::fs::write(dir.join("f.ron"), "Fixture(name: 5, modules: [])\n").unwrap();
    let e = fails(&file);
    assert_eq!(e.file, dir.join("f.ron"), "{e}");
    assert_eq!(e.problems[0].path, "name", "{e}");
    let _ = std::fs::remove_dir_all(&dir);
}

const INLINE: &str = r#"Scenario(
    name: "inline",
    fixture: Inline(Fixture(
        name: "tiny",
        modules: [
            (id: "feed", kind: Feeder(), lanes: [
                (to: "p0", length_mm: 140, nips: [(at_mm: 40, a_max_mps2: 10, v_max_mps: 1.5), (at_mm: 110, a_max_mps2: 10, v_max_mps: 1.5)]),
            ]),
            (id: "out", kind: Output(), lanes: [
                (from: "p0", length_mm: 140, nips: [(at_mm: 30, a_max_mps2: -4, v_max_mps: 1.5)]),
            ]),
        ],
    )),
    jobs: [(id: "a", release: At(t_ms: 0), sheets: Uniform(count: 3, front: Mono))],
)"#;

#[test]
fn an_inline_fixture_error_points_at_the_bad_value() {
    for text in [
        INLINE.to_string(),
        INLINE.replace("Inline(Fixture(", "Inline(("),
    ] {
        let e = scenario::load_str(Path::new("t.ron"), &text, &[]).expect_err("must fail");
        assert_eq!(e.kind, ErrorKind::Invalid, "{e}");
        let p = &e.problems[0];
        assert_eq!(
            p.path, "fixture.Inline.modules[1].lanes[0].nips[0].a_max_mps2",
            "{e}"
        );
        let (s, n) = p.span.expect("located");
        assert_eq!(&text[s..s + n], "-4", "{e}");
        let col = text.lines().nth(9).unwrap().find("-4").unwrap() + 1;
        assert_eq!(p.line_col, Some((10, col)), "{e}");
    }
}

#[test]
fn an_inline_fixture_type_error_points_at_the_bad_value() {
    let text = INLINE.replace("a_max_mps2: -4", "a_max_mps2: \"fast\"");
    let e = scenario::load_str(Path::new("t.ron"), &text, &[]).expect_err("must fail");
    assert_eq!(e.kind, ErrorKind::Syntax, "{e}");
    let p = &e.problems[0];
    assert!(
        p.path.ends_with("modules[1].lanes[0].nips[0].a_max_mps2"),
        "{e}"
    );
    assert_eq!(p.line_col.map(|(l, _)| l), Some(10), "{e}");
}
