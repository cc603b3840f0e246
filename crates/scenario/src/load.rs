//! Loading fixture and scenario files: read, override, parse, validate.

use crate::error::{ErrorKind, LoadError, Problem, line_col};
use crate::fixture_ref::{FixtureError, resolve_fixture};
use crate::overrides::{ApplyError, Override, apply};
use crate::parse::{DocKind, at_path, detect, from_str};
use crate::spans::{ShapeError, SpanIndex};
use crate::spec::Scenario;
use std::path::{Path, PathBuf};
use topology::{FixtureSpec, PaperPath};

/// A loaded fixture: as written, and as the validated model.
#[derive(Clone, Debug)]
pub struct LoadedFixture {
    /// The fixture as written.
    pub spec: FixtureSpec,
    /// The validated model.
    pub paper_path: PaperPath,
    /// Where it came from: a file path or `builtin:<name>`.
    pub origin: String,
}

/// A loaded scenario with its fixture resolved and validated.
#[derive(Clone, Debug)]
pub struct LoadedScenario {
    /// The scenario, overrides applied.
    pub scenario: Scenario,
    /// Its fixture.
    pub fixture: LoadedFixture,
}

/// A loaded document of either kind.
#[derive(Clone, Debug)]
pub enum Document {
    /// A fixture file.
    Fixture(Box<LoadedFixture>),
    /// A scenario file.
    Scenario(Box<LoadedScenario>),
}

/// Loads `file`, a fixture or a scenario (told apart by its struct name),
/// applying `overrides` first.
pub fn load(file: &Path, overrides: &[Override]) -> Result<Document, LoadError> {
    let text = read(file)?;
    load_str(file, &text, overrides)
}

/// Loads a document from `text` as if read from `file` (relative fixture
/// paths resolve against `file`'s directory).
pub fn load_str(file: &Path, text: &str, overrides: &[Override]) -> Result<Document, LoadError> {
    let applied = match apply(text, overrides) {
        Ok(applied) => applied,
        Err(e) => {
            if matches!(e, ApplyError::Unindexable(_)) {
                // The file's own error says more than "cannot apply".
                load_str(file, text, &[])?;
            }
            return Err(LoadError {
                file: file.to_path_buf(),
                text: text.to_string(),
                kind: ErrorKind::Override,
                problems: vec![Problem {
                    span: None,
                    line_col: None,
                    path: String::new(),
                    message: e.to_string(),
                }],
            });
        }
    };
    let fail = |kind, problems: Vec<Problem>| LoadError {
        file: file.to_path_buf(),
        text: text.to_string(),
        kind,
        problems: applied.blame(text, problems, overrides),
    };
    let edited = applied.text.as_str();
    let index = index_of(edited).map_err(|p| fail(ErrorKind::Syntax, vec![p]))?;
    match detect(edited, index.as_ref()) {
        Some(DocKind::Fixture) => {
            let fixture =
                fixture_from(file, edited, index.as_ref()).map_err(|(k, p)| fail(k, p))?;
            Ok(Document::Fixture(Box::new(fixture)))
        }
        Some(DocKind::Scenario) => {
            let scenario: Scenario =
                from_str(edited).map_err(|p| fail(ErrorKind::Syntax, vec![p]))?;
            let fixture = resolve_fixture(file, &scenario.fixture, edited, index.as_ref())
                .map_err(|e| match e {
                    FixtureError::Here(kind, problems) => fail(kind, problems),
                    FixtureError::File(e) => *e,
                })?;
            let mut found = crate::check::check(&scenario, &fixture.paper_path);
            found.extend(crate::study::check(&scenario.study, edited));
            let problems: Vec<Problem> = found
                .into_iter()
                .map(|(path, message)| at_path(edited, index.as_ref(), &path, message))
                .collect();
            if !problems.is_empty() {
                return Err(fail(ErrorKind::Invalid, problems));
            }
            Ok(Document::Scenario(Box::new(LoadedScenario {
                scenario,
                fixture,
            })))
        }
        None => Err(fail(ErrorKind::Syntax, vec![not_a_document(edited)])),
    }
}

/// The error [`load_str`] gives for semantic problems, for `found` ((field
/// path, message) pairs) in the document `text` of `file` loaded with
/// `overrides`: each at its value's line and column, or blamed on the
/// override that wrote it. For checks that need more than this crate knows
/// (the binary's: can the planner time a route for every kind of sheet).
pub fn problems_at(
    file: &Path,
    text: &str,
    overrides: &[Override],
    found: Vec<(String, String)>,
) -> LoadError {
    let unlocated = |found: Vec<(String, String)>| {
        found
            .into_iter()
            .map(|(path, message)| Problem {
                span: None,
                line_col: None,
                path,
                message,
            })
            .collect()
    };
    let problems = match apply(text, overrides) {
        Ok(applied) => {
            let edited = applied.text.as_str();
            match index_of(edited) {
                Ok(index) => {
                    let located = found
                        .into_iter()
                        .map(|(path, message)| at_path(edited, index.as_ref(), &path, message))
                        .collect();
                    applied.blame(text, located, overrides)
                }
                Err(_) => unlocated(found),
            }
        }
        Err(_) => unlocated(found),
    };
    LoadError {
        file: file.to_path_buf(),
        text: text.to_string(),
        kind: ErrorKind::Invalid,
        problems,
    }
}

/// The fixture in `text`, parsed and validated; else the problems, in `text`.
pub(crate) fn fixture_from(
    file: &Path,
    text: &str,
    index: Option<&SpanIndex>,
) -> Result<LoadedFixture, (ErrorKind, Vec<Problem>)> {
    let spec: FixtureSpec = from_str(text).map_err(|p| (ErrorKind::Syntax, vec![p]))?;
    let paper_path = validate_fixture(&spec, text, index).map_err(|p| (ErrorKind::Invalid, p))?;
    Ok(LoadedFixture {
        spec,
        paper_path,
        origin: file.display().to_string(),
    })
}

/// The span index of `text`: `None` if its shape cannot be followed (`ron`
/// then reports the syntax error), a problem if it nests too deep.
pub(crate) fn index_of(text: &str) -> Result<Option<SpanIndex>, Problem> {
    match SpanIndex::build(text) {
        Ok(index) => Ok(Some(index)),
        Err(e) => match &e {
            ShapeError::Unfollowable => Ok(None),
            ShapeError::TooDeep { offset, path } => Err(Problem {
                span: Some((*offset, 1)),
                line_col: Some(line_col(text, *offset)),
                path: path.clone(),
                message: e.to_string(),
            }),
        },
    }
}

/// A document that is neither a fixture nor a scenario.
pub(crate) fn not_a_document(text: &str) -> Problem {
    Problem {
        span: Some((0, text.len().min(1))),
        line_col: Some((1, 1)),
        path: String::new(),
        message: "expected a `Fixture(...)` or a `Scenario(...)`".into(),
    }
}

/// Loads a scenario (an error if `file` holds a fixture).
pub fn load_scenario(file: &Path, overrides: &[Override]) -> Result<LoadedScenario, LoadError> {
    match load(file, overrides)? {
        Document::Scenario(s) => Ok(*s),
        Document::Fixture(_) => Err(LoadError {
            file: file.to_path_buf(),
            text: String::new(),
            kind: ErrorKind::Syntax,
            problems: vec![Problem {
                span: None,
                line_col: None,
                path: String::new(),
                message: "this is a fixture; a scenario (`Scenario(...)`) is needed here".into(),
            }],
        }),
    }
}

/// Loads a scenario from text (e.g. one embedded in the binary).
pub fn scenario_from_str(
    name: &str,
    text: &str,
    overrides: &[Override],
) -> Result<LoadedScenario, LoadError> {
    match load_str(Path::new(name), text, overrides)? {
        Document::Scenario(s) => Ok(*s),
        Document::Fixture(_) => Err(LoadError {
            file: PathBuf::from(name),
            text: text.to_string(),
            kind: ErrorKind::Syntax,
            problems: vec![Problem {
                span: None,
                line_col: None,
                path: String::new(),
                message: "expected a scenario".into(),
            }],
        }),
    }
}

pub(crate) fn read(file: &Path) -> Result<String, LoadError> {
    std::fs::read_to_string(file).map_err(|e| LoadError {
        file: file.to_path_buf(),
        text: String::new(),
        kind: ErrorKind::Io,
        problems: vec![Problem {
            span: None,
            line_col: None,
            path: String::new(),
            message: format!("cannot read: {e}"),
        }],
    })
}

pub(crate) fn validate_fixture(
    spec: &FixtureSpec,
    text: &str,
    index: Option<&SpanIndex>,
) -> Result<PaperPath, Vec<Problem>> {
    PaperPath::build(spec).map_err(|errs| {
        errs.0
            .into_iter()
            .map(|e| at_path(text, index, &e.path, e.message))
            .collect()
    })
}

/// 1-based line and column of a byte offset (re-exported for renderers).
pub fn position(text: &str, offset: usize) -> (usize, usize) {
    line_col(text, offset)
}
