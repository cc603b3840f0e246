//! RON to typed values, with field paths and positions on every error.

use crate::error::{Problem, line_col, offset_of};
use crate::spans::SpanIndex;
use serde::de::DeserializeOwned;

/// The RON dialect of paperpath files: `Some(..)` may be left out.
pub fn options() -> ron::Options {
    ron::Options::default().with_default_extension(ron::extensions::Extensions::IMPLICIT_SOME)
}

/// Deserialises `text` as `T`; on error, the problem names the field path.
pub fn from_str<T: DeserializeOwned>(text: &str) -> Result<T, Problem> {
    let opts = options();
    let mut de = ron::de::Deserializer::from_str_with_options(text, &opts)
        .map_err(|e| spanned(text, e, String::new()))?;
    match serde_path_to_error::deserialize::<_, T>(&mut de) {
        Ok(value) => match de.end() {
            Ok(()) => Ok(value),
            Err(e) => Err(spanned(text, de.span_error(e), String::new())),
        },
        Err(err) => {
            let path = clean_path(&err.path().to_string());
            let inner = err.into_inner();
            Err(spanned(text, de.span_error(inner), path))
        }
    }
}

/// serde_path_to_error prints `?` for positions it cannot name and `.` for the root.
fn clean_path(path: &str) -> String {
    if path == "." {
        String::new()
    } else {
        path.replace(".?", "").replace('?', "")
    }
}

fn spanned(text: &str, e: ron::error::SpannedError, path: String) -> Problem {
    let start = offset_of(text, e.span.start.line, e.span.start.col);
    let end = offset_of(text, e.span.end.line, e.span.end.col).max(start);
    Problem {
        span: Some((
            start,
            (end - start).max(1).min(text.len().saturating_sub(start)),
        )),
        line_col: Some((e.span.start.line, e.span.start.col)),
        path,
        message: message(&e.code),
    }
}

fn message(code: &ron::Error) -> String {
    if matches!(code, ron::Error::ExceededRecursionLimit) {
        // ron's own text advises on its Rust API.
        return "values nested too deeply (ron's limit: 128 recursion steps)".into();
    }
    let text = code.to_string();
    let suggestion = match code {
        ron::Error::NoSuchStructField {
            expected, found, ..
        } => closest(found, expected),
        ron::Error::NoSuchEnumVariant {
            expected, found, ..
        } => closest(found, expected),
        _ => None,
    };
    match suggestion {
        Some(s) => format!("{text}; did you mean `{s}`?"),
        None => text,
    }
}

/// The expected name a user most likely meant: one that extends `found`
/// with a unit suffix (`a_max` → `a_max_mps2`), or shares its name before
/// the unit (`length_m` → `length_mm`), or lies within edit distance 2.
fn closest(found: &str, expected: &[&str]) -> Option<String> {
    let stem = |s: &str| {
        s.rsplit_once('_')
            .map_or(s.to_string(), |(a, _)| a.to_string())
    };
    let rank = |e: &str| {
        if e.starts_with(&format!("{found}_")) {
            Some(0)
        } else if found.contains('_') && stem(found) == stem(e) {
            Some(1)
        } else if distance(found, e) <= 2 {
            Some(2 + distance(found, e))
        } else {
            None
        }
    };
    expected
        .iter()
        .filter_map(|e| rank(e).map(|r| (r, *e)))
        .min()
        .map(|(_, e)| e.to_string())
}

fn distance(a: &str, b: &str) -> usize {
    let b: Vec<char> = b.chars().collect();
    let mut row: Vec<usize> = (0..=b.len()).collect();
    for (i, ca) in a.chars().enumerate() {
        let mut prev = row[0];
        row[0] = i + 1;
        for (j, cb) in b.iter().enumerate() {
            let cur = row[j + 1];
            row[j + 1] = (prev + usize::from(ca != *cb)).min(row[j] + 1).min(cur + 1);
            prev = cur;
        }
    }
    row[b.len()]
}

/// A problem at field `path`, located with the span index (or at the
/// nearest indexed parent when the field is absent from the text).
pub fn at_path(text: &str, index: Option<&SpanIndex>, path: &str, message: String) -> Problem {
    let entry = index.and_then(|i| i.nearest(path));
    let span = entry.map(|e| (e.span.start, (e.span.end - e.span.start).max(1)));
    Problem {
        span,
        line_col: span.map(|(s, _)| line_col(text, s)),
        path: path.to_string(),
        message,
    }
}

/// Which top-level type a document holds, by its struct name or fields.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum DocKind {
    /// `Fixture(...)`.
    Fixture,
    /// `Scenario(...)`.
    Scenario,
}

/// Detects the document kind: the struct name if written, else the fields.
pub fn detect(text: &str, index: Option<&SpanIndex>) -> Option<DocKind> {
    let body = strip_trivia(text);
    if body.starts_with("Fixture") {
        return Some(DocKind::Fixture);
    }
    if body.starts_with("Scenario") {
        return Some(DocKind::Scenario);
    }
    let index = index?;
    if index.get("modules").is_some() {
        Some(DocKind::Fixture)
    } else if index.get("jobs").is_some() || index.get("fixture").is_some() {
        Some(DocKind::Scenario)
    } else {
        None
    }
}

fn strip_trivia(text: &str) -> &str {
    let mut t = text;
    loop {
        let trimmed = t.trim_start();
        if let Some(rest) = trimmed.strip_prefix("//") {
            t = rest.split_once('\n').map_or("", |(_, r)| r);
        } else if trimmed.starts_with("#!") {
            t = trimmed.split_once(']').map_or("", |(_, r)| r);
        } else if let Some(rest) = trimmed.strip_prefix("/*") {
            t = rest.split_once("*/").map_or("", |(_, r)| r);
        } else {
            return trimmed;
        }
    }
}
