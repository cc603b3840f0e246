//! Values nested deeper than the span index follows (128 levels) are a
//! located syntax error, in a file or from `--set`, never a stack overflow.

use scenario::{ErrorKind, Override, load_str};
use std::path::Path;

const DEPTH: usize = 100_000;

fn nest(open: &str, close: &str) -> String {
    format!("{}{}", open.repeat(DEPTH), close.repeat(DEPTH))
}

#[test]
fn a_deep_value_in_a_scenario_is_reported_where_it_crosses_the_limit() {
    let text = format!(
        "Scenario(\n    name: \"x\",\n    description: {},\n)",
        nest("[", "]")
    );
    let e = load_str(Path::new("t.ron"), &text, &[]).expect_err("must fail");
    assert_eq!(e.kind, ErrorKind::Syntax, "{e}");
    let p = &e.problems[0];
    assert_eq!(p.path, "description");
    assert!(
        p.message.contains("nested more than 128 levels deep"),
        "{e}"
    );
    // The top value is level 1, `description`'s value level 2: the 128th
    // `[` opens level 129.
    let col = "    description: ".len() + 127 + 1;
    assert_eq!(p.line_col, Some((3, col)), "{e}");
}

#[test]
fn a_deep_value_in_a_fixture_is_reported_too() {
    let text = format!("Fixture(name: \"f\", modules: [(id: {})])", nest("(", ")"));
    let e = load_str(Path::new("t.ron"), &text, &[]).expect_err("must fail");
    assert_eq!(e.problems[0].path, "modules[0].id", "{e}");
    assert_eq!(e.problems[0].line_col.map(|(l, _)| l), Some(1), "{e}");
}

#[test]
fn a_deep_override_value_is_reported_against_the_override() {
    let text = "Scenario(name: \"x\", fixture: Builtin(\"one-module\"), jobs: [])";
    let o = Override::parse(&format!("description={}", nest("[", "]"))).unwrap();
    let e = load_str(Path::new("t.ron"), text, &[o]).expect_err("must fail");
    assert_eq!(e.kind, ErrorKind::Override, "{e}");
    let p = &e.problems[0];
    assert!(p.message.starts_with("--set description=[[[["), "{e}");
    assert!(
        p.message.contains("nested more than 128 levels deep"),
        "{e}"
    );
    assert!(p.message.len() < 200, "the value is cut: {e}");
    assert_eq!(p.line_col, None);
}

#[test]
fn an_override_that_is_shallow_alone_but_deep_where_it_lands_names_the_override() {
    // 126 levels set at level 3 (jobs[0].id) cross 128.
    let text = "Scenario(name: \"x\", fixture: Builtin(\"one-module\"), jobs: [(id: \"a\")])";
    let value = format!("{}{}", "[".repeat(126), "]".repeat(126));
    let o = Override::parse(&format!("jobs[0].id={value}")).unwrap();
    let e = load_str(Path::new("t.ron"), text, &[o]).expect_err("must fail");
    let p = &e.problems[0];
    assert!(p.message.starts_with("--set jobs[0].id=[[["), "{e}");
    assert!(
        p.message.contains("nested more than 128 levels deep"),
        "{e}"
    );
    assert_eq!(p.line_col, None, "{e}");
}
