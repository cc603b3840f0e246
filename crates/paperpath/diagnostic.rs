//! Rendering `scenario::LoadError` like a compiler diagnostic (miette).

use miette::{Diagnostic, LabeledSpan, NamedSource, SourceCode};
use scenario::{ErrorKind, LoadError};
use std::fmt;

/// A load error as a miette diagnostic: file:line:col, the field path, the
/// offending text underlined, and every further problem as a related note.
#[derive(Debug)]
pub struct FileDiagnostic {
    headline: String,
    source: NamedSource<String>,
    labels: Vec<LabeledSpan>,
    related: Vec<Note>,
    help: Option<String>,
}

/// A further problem, shown after the first.
#[derive(Debug)]
struct Note(String);

impl fmt::Display for Note {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for Note {}
impl Diagnostic for Note {}

impl FileDiagnostic {
    /// Converts a load error.
    pub fn new(err: &LoadError) -> Self {
        let file = err.file.display().to_string();
        let located = |p: &scenario::Problem| {
            let mut s = file.clone();
            if let Some((l, c)) = p.line_col {
                s.push_str(&format!(":{l}:{c}"));
            }
            if !p.path.is_empty() {
                s.push_str(&format!(": {}", p.path));
            }
            format!("{s}: {}", p.message)
        };
        let first = err.problems.first();
        let headline = first.map(located).unwrap_or_else(|| file.clone());
        let labels = first
            .and_then(|p| {
                p.span
                    .filter(|&(s, _)| snippet_fits(&err.text, s))
                    .map(|(s, n)| LabeledSpan::new_with_span(Some(label(p)), (s, n)))
            })
            .into_iter()
            .collect();
        let related = err
            .problems
            .iter()
            .skip(1)
            .map(|p| Note(located(p)))
            .collect();
        let help = match err.kind {
            ErrorKind::Override => Some(
                "--set takes path.to.field=RON_VALUE, e.g. --set jobs[0].release=At(t_ms: 0)"
                    .into(),
            ),
            ErrorKind::Syntax => Some("the format is documented in scenarios/README.md".into()),
            _ => None,
        };
        FileDiagnostic {
            headline,
            source: NamedSource::new(file, err.text.clone()),
            labels,
            related,
            help,
        }
    }
}

/// Longest source line shown in a snippet, bytes: a generated file's line
/// of 100 000 brackets is not worth a screenful (the headline locates it).
const MAX_SNIPPET_LINE: usize = 1000;

/// Whether the line holding byte `at` of `text` is short enough to show.
fn snippet_fits(text: &str, at: usize) -> bool {
    let at = at.min(text.len());
    let start = text.as_bytes()[..at]
        .iter()
        .rposition(|&b| b == b'\n')
        .map_or(0, |i| i + 1);
    let end = text.as_bytes()[at..]
        .iter()
        .position(|&b| b == b'\n')
        .map_or(text.len(), |i| at + i);
    end - start <= MAX_SNIPPET_LINE
}

fn label(p: &scenario::Problem) -> String {
    if p.path.is_empty() {
        "here".into()
    } else {
        p.path.clone()
    }
}

impl fmt::Display for FileDiagnostic {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.headline)
    }
}

impl std::error::Error for FileDiagnostic {}

impl Diagnostic for FileDiagnostic {
    fn code<'a>(&'a self) -> Option<Box<dyn fmt::Display + 'a>> {
        None
    }

    fn source_code(&self) -> Option<&dyn SourceCode> {
        if self.labels.is_empty() {
            None
        } else {
            Some(&self.source)
        }
    }

    fn labels(&self) -> Option<Box<dyn Iterator<Item = LabeledSpan> + '_>> {
        Some(Box::new(self.labels.clone().into_iter()))
    }

    fn related<'a>(&'a self) -> Option<Box<dyn Iterator<Item = &'a dyn Diagnostic> + 'a>> {
        Some(Box::new(self.related.iter().map(|n| n as &dyn Diagnostic)))
    }

    fn help<'a>(&'a self) -> Option<Box<dyn fmt::Display + 'a>> {
        self.help
            .as_ref()
            .map(|h| Box::new(h) as Box<dyn fmt::Display>)
    }
}
