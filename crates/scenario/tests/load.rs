//! Loading: positions and field paths on errors, overrides, round trips.

use scenario::{Document, ErrorKind, LoadError, Override, load_str, to_ron};
use std::path::Path;

const FIXTURE: &str = r#"// a tiny line
Fixture(
    name: "tiny",
    modules: [
        (id: "feed", kind: Feeder(), lanes: [
            (to: "p0", length_mm: 140, nips: [(at_mm: 40, a_max_mps2: 10, v_max_mps: 1.5), (at_mm: 110, a_max_mps2: 10, v_max_mps: 1.5)]),
        ]),
        (id: "n1", kind: Nip, lanes: [
            (from: "p0", to: "p1", length_mm: 140, nips: [(at_mm: 30, a_max_mps2: 10, v_max_mps: 1.5), (at_mm: 100, a_max_mps2: 10, v_max_mps: 1.5)]),
        ]),
        (id: "out", kind: Output(), lanes: [
            (from: "p1", length_mm: 140, nips: [(at_mm: 30, a_max_mps2: 10, v_max_mps: 1.5)]),
        ]),
    ],
)
"#;

fn err(text: &str, overrides: &[&str]) -> LoadError {
    let o: Vec<Override> = overrides
        .iter()
        .map(|s| Override::parse(s).unwrap())
        .collect();
    load_str(Path::new("t.ron"), text, &o).expect_err("must fail")
}

#[test]
fn fixture_loads_and_round_trips() {
    let Document::Fixture(f) = load_str(Path::new("t.ron"), FIXTURE, &[]).expect("valid") else {
        panic!("fixture expected")
    };
    assert_eq!(f.paper_path.modules.len(), 3);
    let text = to_ron(&f.spec, &["round trip"]).unwrap();
    let Document::Fixture(g) = load_str(Path::new("u.ron"), &text, &[]).expect("reloads") else {
        panic!()
    };
    assert_eq!(f.spec, g.spec);
}

#[test]
fn unknown_field_has_line_column_and_path() {
    let text = FIXTURE.replace(
        "(at_mm: 100, a_max_mps2: 10, v_max_mps: 1.5)",
        "(at_mm: 100, a_max_mps2: 10, v_max_mps: 1.5, colour: 3)",
    );
    let e = err(&text, &[]);
    assert_eq!(e.kind, ErrorKind::Syntax);
    let p = &e.problems[0];
    assert_eq!(p.path, "modules[1].lanes[0].nips[1].colour");
    assert!(p.message.contains("colour"), "{p:?}");
    assert_eq!(p.line_col.unwrap().0, 9, "{p:?}");
}

#[test]
fn validation_errors_point_at_the_field() {
    let text = FIXTURE.replace("(at_mm: 110, a_max_mps2: 10", "(at_mm: 110, a_max_mps2: -1");
    let e = err(&text, &[]);
    assert_eq!(e.kind, ErrorKind::Invalid);
    let p = &e.problems[0];
    assert_eq!(p.path, "modules[0].lanes[0].nips[1].a_max_mps2");
    let (s, n) = p.span.unwrap();
    assert_eq!(&text[s..s + n], "-1");
    assert_eq!(p.line_col.unwrap().0, 6);
}

#[test]
fn overrides_set_fields_and_name_bad_paths() {
    let Document::Fixture(f) = load_str(
        Path::new("t.ron"),
        FIXTURE,
        &[Override::parse("modules[1].lanes[0].length_mm=150").unwrap()],
    )
    .unwrap() else {
        panic!()
    };
    assert_eq!(f.spec.modules[1].lanes[0].length_mm, Some(150.0));
    let e = err(FIXTURE, &["modules[7].id=\"x\""]);
    assert_eq!(e.kind, ErrorKind::Override);
    assert!(
        e.problems[0].message.contains("'modules' has 3 element(s)"),
        "{e}"
    );
    let e = err(FIXTURE, &["nosuch=1"]);
    assert!(e.problems[0].message.starts_with("--set nosuch=1:"), "{e}");
}

#[test]
fn paths_inside_enum_variants() {
    let text = r#"Scenario(name: "s", fixture: Builtin("one-module"), jobs: [(id: "a", release: Rate(sheets_per_min: "x"), sheets: Uniform(count: 1, front: Mono))])"#;
    let e = err(text, &[]);
    assert_eq!(
        e.problems[0].path, "jobs[0].release.Rate.sheets_per_min",
        "{e}"
    );
}

const ONE_LINE: &str = r#"Scenario(name: "s", fixture: Builtin("one-module"), jobs: [(id: "a", release: At(t_ms: -1), sheets: Uniform(count: 3, front: Mono))])"#;

#[test]
fn a_type_error_in_an_override_names_the_override_not_a_file_line() {
    let e = err(FIXTURE, &["name=5"]);
    let p = &e.problems[0];
    assert_eq!(p.path, "name", "{e}");
    assert!(p.message.starts_with("--set name=5: "), "{e}");
    assert_eq!((p.span, p.line_col), (None, None), "{e}");
    assert!(
        e.to_string().starts_with("t.ron: name: --set name=5: "),
        "{e}"
    );
    // The text kept for snippets is the file's, without the override.
    assert_eq!(e.text, FIXTURE);
}

#[test]
fn override_errors_are_blamed_on_the_override_whether_set_or_inserted() {
    for set in [
        "jobs[0].release=At(t_ms: \"soon\")",
        "seed=-1",
        "planner.zz=1",
    ] {
        let e = err(ONE_LINE, &[set]);
        let p = &e.problems[0];
        assert!(p.message.starts_with(&format!("--set {set}: ")), "{e}");
        assert_eq!(p.line_col, None, "{e}");
    }
    let e = err(ONE_LINE, &["jobs[0].release.At.t_ms=-5"]);
    assert!(
        e.problems[0]
            .message
            .starts_with("--set jobs[0].release.At.t_ms=-5: must be"),
        "{e}"
    );
}

#[test]
fn errors_after_an_override_are_located_in_the_file_as_written() {
    // A longer name shifts the rest of the line; a newline in a value would
    // shift later lines: positions are still the file's.
    let long = "name=\"a much longer name than the file has\"";
    let newline = "description=\"two\nlines\"";
    for set in [vec![long], vec![newline], vec![long, newline]] {
        let e = err(ONE_LINE, &set);
        let p = &e.problems[0];
        assert_eq!(p.path, "jobs[0].release.At.t_ms", "{e}");
        let (s, n) = p.span.expect("located");
        assert_eq!(&ONE_LINE[s..s + n], "-1", "{e}");
        let col = ONE_LINE.find("-1").unwrap() + 1;
        assert_eq!(p.line_col, Some((1, col)), "{e}");
        assert_eq!(e.text, ONE_LINE);
    }
}

#[test]
fn an_error_at_a_value_an_override_changed_inside_says_so() {
    let text = ONE_LINE.replace("t_ms: -1", "t_ms: 0");
    let e = err(&text, &["jobs[0].sheets.Uniform.count=0"]);
    let p = &e.problems[0];
    assert_eq!(p.path, "jobs[0].sheets", "{e}");
    assert!(
        p.message
            .ends_with("(with --set jobs[0].sheets.Uniform.count=0)"),
        "{e}"
    );
    let (s, n) = p.span.unwrap();
    assert!(text[s..s + n].starts_with("Uniform(count: 3"), "{e}");
}

#[test]
fn an_override_value_that_is_not_one_ron_value_is_refused_before_it_is_applied() {
    for bad in ["name=\"open", "name=5)", "jobs[0].release=At(t_ms: 0"] {
        let e = err(ONE_LINE, &[bad]);
        assert_eq!(e.kind, ErrorKind::Override, "{e}");
        assert!(e.problems[0].message.contains("not one RON value"), "{e}");
    }
}

#[test]
fn a_set_on_a_file_that_does_not_parse_reports_the_files_own_error() {
    let broken = FIXTURE.replace("kind: Nip, lanes: [", "kind: Nip, lanes: [[");
    let e = err(&broken, &["name=\"x\""]);
    assert_eq!(e.kind, ErrorKind::Syntax, "{e}");
    assert!(e.problems[0].line_col.is_some(), "{e}");
}
