//! A scenario's `fixture`: a built-in, a fixture file or one written inline,
//! resolved and validated.

use crate::error::{ErrorKind, LoadError, Problem};
use crate::load::{LoadedFixture, fixture_from, index_of, not_a_document, validate_fixture};
use crate::parse::{DocKind, at_path, detect};
use crate::spans::SpanIndex;
use crate::spec::FixtureRef;
use std::path::Path;
use topology::PaperPath;

/// Why a scenario's fixture cannot be had.
pub(crate) enum FixtureError {
    /// Problems in the scenario's own text (kind, problems).
    Here(ErrorKind, Vec<Problem>),
    /// A problem in the fixture file.
    File(Box<LoadError>),
}

/// The fixture `fixture` names, for the scenario `file` whose (overridden)
/// text is `text`.
pub(crate) fn resolve_fixture(
    file: &Path,
    fixture: &FixtureRef,
    text: &str,
    index: Option<&SpanIndex>,
) -> Result<LoadedFixture, FixtureError> {
    let here = |message: String| {
        FixtureError::Here(
            ErrorKind::Invalid,
            vec![at_path(text, index, "fixture", message)],
        )
    };
    match fixture {
        FixtureRef::Builtin(name) => {
            let spec = topology::parc::builtin(name).ok_or_else(|| {
                here(format!(
                    "no built-in fixture '{name}' (built-ins: {})",
                    topology::parc::BUILTINS.join(", ")
                ))
            })?;
            let paper_path = PaperPath::build(&spec)
                .map_err(|e| here(format!("built-in fixture '{name}' is invalid: {e}")))?;
            Ok(LoadedFixture {
                spec,
                paper_path,
                origin: format!("builtin:{name}"),
            })
        }
        FixtureRef::Path(rel) => {
            let base = file.parent().unwrap_or(Path::new("."));
            let target = base.join(rel);
            if !target.exists() {
                return Err(here(format!(
                    "fixture file '{}' does not exist",
                    target.display()
                )));
            }
            let target_text = std::fs::read_to_string(&target).map_err(|e| {
                here(format!(
                    "fixture file '{}' cannot be read: {e}",
                    target.display()
                ))
            })?;
            fixture_file(&target, &target_text).map_err(|e| match e {
                Some(e) => FixtureError::File(Box::new(e)),
                None => here(format!(
                    "'{}' is a scenario, not a fixture",
                    target.display()
                )),
            })
        }
        FixtureRef::Inline(spec) => {
            let paper_path = validate_fixture(spec, text, None).map_err(|problems| {
                let prefix = inline_prefix(text, index);
                let problems = problems
                    .into_iter()
                    .map(|p| {
                        let relocated = at_path(text, index, &join(&prefix, &p.path), p.message);
                        Problem {
                            path: join("fixture.Inline", &p.path),
                            ..relocated
                        }
                    })
                    .collect();
                FixtureError::Here(ErrorKind::Invalid, problems)
            })?;
            Ok(LoadedFixture {
                spec: (**spec).clone(),
                paper_path,
                origin: format!("{} (inline)", file.display()),
            })
        }
    }
}

/// The fixture in file `target` (text `text`), loaded only as a fixture: a
/// scenario there is `Err(None)` at once, without resolving its own
/// fixture (which may be this scenario again).
fn fixture_file(target: &Path, text: &str) -> Result<LoadedFixture, Option<LoadError>> {
    let fail = |kind, problems| {
        Some(LoadError {
            file: target.to_path_buf(),
            text: text.to_string(),
            kind,
            problems,
        })
    };
    let index = index_of(text).map_err(|p| fail(ErrorKind::Syntax, vec![p]))?;
    match detect(text, index.as_ref()) {
        Some(DocKind::Fixture) => {
            fixture_from(target, text, index.as_ref()).map_err(|(kind, p)| fail(kind, p))
        }
        Some(DocKind::Scenario) => Err(None),
        None => Err(fail(ErrorKind::Syntax, vec![not_a_document(text)])),
    }
}

/// Where the span index has the fields of an inline fixture: under
/// `fixture.Inline[0]` (the variant's one element), and its struct name if
/// written (`Inline(Fixture(...))`).
fn inline_prefix(text: &str, index: Option<&SpanIndex>) -> String {
    let base = "fixture.Inline[0]";
    let name: String = index
        .and_then(|i| i.get(base))
        .and_then(|e| text.get(e.span.clone()))
        .map(|value| {
            value
                .chars()
                .take_while(|c| c.is_ascii_alphanumeric() || *c == '_')
                .collect()
        })
        .unwrap_or_default();
    join(base, &name)
}

fn join(path: &str, field: &str) -> String {
    match (path.is_empty(), field.is_empty()) {
        (_, true) => path.to_string(),
        (true, false) => field.to_string(),
        (false, false) => format!("{path}.{field}"),
    }
}
