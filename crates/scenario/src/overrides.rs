//! `--set path.to.field=VALUE`: overrides applied to the RON text through
//! the span index, so that any field (enums included) can be set with RON
//! syntax and every later error still has a position.

use crate::error::{Problem, line_col};
use crate::spans::{ShapeError, SpanIndex, check_value};

/// One `--set` override.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Override {
    /// Field path, e.g. `jobs[0].sheets.Uniform.count` or `seed`.
    pub path: String,
    /// RON value text, e.g. `12` or `Colour` or `(t_ms: 5.0)`.
    pub value: String,
}

impl Override {
    /// Parses `path=VALUE`.
    pub fn parse(text: &str) -> Result<Override, String> {
        let (path, value) = text
            .split_once('=')
            .ok_or_else(|| format!("'{text}' is not of the form path.to.field=VALUE"))?;
        let (path, value) = (path.trim(), value.trim());
        let valid = !path.is_empty()
            && path.split('.').all(|seg| {
                let name = seg.split('[').next().unwrap_or("");
                !name.is_empty() && name.chars().all(|c| c.is_ascii_alphanumeric() || c == '_')
            });
        if !valid {
            return Err(format!(
                "'{path}' is not a field path like jobs[0].release or seed"
            ));
        }
        if value.is_empty() {
            return Err(format!("--set {path}= has no value"));
        }
        Ok(Override {
            path: path.to_string(),
            value: value.to_string(),
        })
    }
}

/// Longest value shown in messages; longer ones are cut with `…`.
const SHOWN_VALUE: usize = 40;

impl std::fmt::Display for Override {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}={}", self.path, shown(&self.value))
    }
}

/// `value` for a message: cut to [`SHOWN_VALUE`] characters with `…`.
pub(crate) fn shown(value: &str) -> std::borrow::Cow<'_, str> {
    match value.char_indices().nth(SHOWN_VALUE) {
        Some((cut, _)) => format!("{}…", &value[..cut]).into(),
        None => value.into(),
    }
}

/// Why overrides cannot be applied.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub enum ApplyError {
    /// The text does not parse, so the override cannot be placed: the
    /// file's own error is the one to report.
    #[error("--set {0}: the file does not parse, fix it first")]
    Unindexable(Override),
    /// An override cannot apply; the message names it.
    #[error("{0}")]
    Bad(String),
}

/// One applied edit: at byte `at` of the text before it, `removed` bytes
/// replaced by `inserted` bytes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
struct Edit {
    at: usize,
    removed: usize,
    inserted: usize,
}

/// Text with overrides applied, and the edits that map its offsets back to
/// the file's.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Applied {
    /// The text after every override.
    pub text: String,
    edits: Vec<Edit>,
}

/// Applies `overrides` in order.
pub fn apply(text: &str, overrides: &[Override]) -> Result<Applied, ApplyError> {
    let mut text = text.to_string();
    let mut edits = Vec::new();
    for o in overrides {
        check_value(&o.value)
            .map_err(|e| ApplyError::Bad(format!("--set {o}: {}", value_error(&e))))?;
        let index = SpanIndex::new(&text).ok_or_else(|| ApplyError::Unindexable(o.clone()))?;
        let plan = edit(&index, &text, &o.path, &o.value)
            .map_err(|m| ApplyError::Bad(format!("--set {o}: {m}")))?;
        text.replace_range(plan.at..plan.at + plan.remove, &plan.insert);
        edits.push(Edit {
            at: plan.at,
            removed: plan.remove,
            inserted: plan.insert.len(),
        });
    }
    Ok(Applied { text, edits })
}

/// What is wrong with a `--set` value, in words.
pub(crate) fn value_error(e: &ShapeError) -> String {
    match e {
        ShapeError::Unfollowable => {
            "the value is not one RON value (unbalanced brackets or quotes, or text after it?)"
                .into()
        }
        ShapeError::TooDeep { .. } => e.to_string(),
    }
}

/// `text` with `path` set to `value` as `--set` would set it (the value
/// must be one RON value), and the byte range of the value in it; or why
/// the path cannot be set.
pub(crate) fn try_set(
    text: &str,
    path: &str,
    value: &str,
) -> Result<(String, std::ops::Range<usize>), String> {
    let index = SpanIndex::new(text).ok_or("the file does not parse")?;
    let plan = edit(&index, text, path, value)?;
    let mut out = text.to_string();
    out.replace_range(plan.at..plan.at + plan.remove, &plan.insert);
    let start = plan.at + plan.value_at;
    Ok((out, start..start + value.len()))
}

/// One override's edit: at byte `at`, `remove` bytes replaced by `insert`,
/// whose byte `value_at` starts the value.
struct Plan {
    at: usize,
    remove: usize,
    insert: String,
    value_at: usize,
}

impl Applied {
    /// Offset `o` of the text as it was in the file: `Ok` if the file has
    /// it, `Err((k, at))` if override `k` wrote it (`at`: where the edit
    /// is in the file).
    fn origin(&self, mut o: usize) -> Result<usize, (usize, usize)> {
        let mut written = None;
        for (k, e) in self.edits.iter().enumerate().rev() {
            if o >= e.at + e.inserted {
                o = o - e.inserted + e.removed;
            } else if o >= e.at {
                written.get_or_insert(k);
                o = e.at;
            }
        }
        match written {
            Some(k) => Err((k, o)),
            None => Ok(o),
        }
    }

    /// `(override, start, end)`: the byte ranges of [`Applied::text`] each
    /// override wrote (what later overrides left of it).
    fn written(&self) -> Vec<(usize, usize, usize)> {
        let mut ranges: Vec<(usize, usize, usize)> = Vec::new();
        for (k, m) in self.edits.iter().enumerate() {
            let grow = m.inserted as isize - m.removed as isize;
            let moved = |o: usize| (o as isize + grow) as usize;
            ranges.retain(|&(_, s, e)| !(m.at <= s && e <= m.at + m.removed));
            for r in &mut ranges {
                if m.at + m.removed <= r.1 {
                    (r.1, r.2) = (moved(r.1), moved(r.2));
                } else if m.at < r.2 {
                    (r.1, r.2) = (r.1.min(m.at), moved(r.2.max(m.at + m.removed)));
                }
            }
            ranges.push((k, m.at, m.at + m.inserted));
        }
        ranges
    }

    /// `problems` found in [`Applied::text`], located in the file's `text`:
    /// a problem in text a `--set` wrote is reported against the override,
    /// with no position in a file that never held that text; one whose
    /// value holds an override's text says so.
    pub fn blame(
        &self,
        text: &str,
        problems: Vec<Problem>,
        overrides: &[Override],
    ) -> Vec<Problem> {
        if self.edits.is_empty() {
            return problems;
        }
        let written = self.written();
        problems
            .into_iter()
            .map(|p| {
                let Some((start, len)) = p.span else { return p };
                // ron places some errors at the blank before the bad value.
                let rest = self.text.get(start..).unwrap_or("");
                let first = start + (rest.len() - rest.trim_start().len());
                let end = start + len;
                match self.origin(first) {
                    Err((k, _)) => Problem {
                        span: None,
                        line_col: None,
                        message: format!("--set {}: {}", overrides[k], p.message),
                        ..p
                    },
                    Ok(_) => {
                        let from = self.origin(start).unwrap_or_else(|(_, at)| at);
                        let to = self.origin(end).unwrap_or_else(|(_, at)| at).max(from + 1);
                        let inside = written
                            .iter()
                            .filter(|&&(_, s, e)| s < end && start < e)
                            .map(|&(k, _, _)| format!("--set {}", overrides[k]))
                            .collect::<Vec<_>>();
                        let message = if inside.is_empty() {
                            p.message
                        } else {
                            format!("{} (with {})", p.message, inside.join(", "))
                        };
                        Problem {
                            span: Some((from, (to - from).min(text.len().saturating_sub(from)))),
                            line_col: Some(line_col(text, from)),
                            message,
                            ..p
                        }
                    }
                }
            })
            .collect()
    }
}

/// The edit for one override.
fn edit(index: &SpanIndex, text: &str, path: &str, value: &str) -> Result<Plan, String> {
    if let Some(e) = index.get(path) {
        return Ok(Plan {
            at: e.span.start,
            remove: e.span.end - e.span.start,
            insert: value.to_string(),
            value_at: 0,
        });
    }
    // Missing: the field is defaulted. Create it (and missing parents) in
    // the nearest struct that exists.
    let mut segments: Vec<&str> = Vec::new();
    let mut parent = path;
    loop {
        let (head, tail) = match parent.rfind(['.', '[']) {
            Some(cut) => parent.split_at(cut),
            None => ("", parent),
        };
        if let Some(index_text) = tail.strip_prefix('[') {
            let n = index.list_len(head);
            return Err(format!(
                "'{head}' has {n} element(s); there is no [{index_text}"
            ));
        }
        segments.push(tail.trim_start_matches('.'));
        parent = head;
        if let Some(e) = index.get(parent) {
            // `release.Rate.start_ms` under `release: Rate(...)`: the variant
            // name is a path segment but not a field to create.
            let variant = segments.last().copied().unwrap_or("");
            let here = &text[e.span.start..e.span.end];
            let written_variant: String = here
                .chars()
                .take_while(|c| c.is_ascii_alphanumeric() || *c == '_')
                .collect();
            let looks_like_variant = variant.starts_with(|c: char| c.is_ascii_uppercase());
            if segments.len() > 1 && looks_like_variant {
                if written_variant != variant {
                    return Err(format!(
                        "'{parent}' is written as `{written_variant}(...)`, not `{variant}`: set the whole value instead, e.g. --set {parent}={variant}(...)"
                    ));
                }
                segments.pop();
            }
            let name = if parent.is_empty() {
                "the document"
            } else {
                parent
            };
            let close = e
                .struct_close
                .ok_or_else(|| format!("'{name}' is not a struct with fields"))?;
            let before = text[..close].trim_end();
            let sep = if before.ends_with('(') || before.ends_with(',') {
                ""
            } else {
                ", "
            };
            let insert = format!("{sep}{}", nest(&segments, value));
            // `nest` closes one `(` per segment after the first.
            let value_at = insert.len() - value.len() - (segments.len() - 1);
            return Ok(Plan {
                at: close,
                remove: 0,
                insert,
                value_at,
            });
        }
        if parent.is_empty() {
            return Err(format!("'{path}' is not in the file"));
        }
    }
}

/// `segments` were collected from the leaf up: `[c, b]` for `a.b.c` under
/// an existing `a` gives `b: (c: VALUE)`.
fn nest(segments: &[&str], value: &str) -> String {
    let mut out = format!("{}: {value}", segments[0]);
    for seg in &segments[1..] {
        out = format!("{seg}: ({out})");
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn set(text: &str, o: &str) -> Result<String, String> {
        apply(text, &[Override::parse(o).unwrap()])
            .map(|a| a.text)
            .map_err(|e| e.to_string())
    }

    #[test]
    fn replaces_inserts_and_nests() {
        let text = "Scenario(name: \"x\", jobs: [(id: \"a\")], planner: (deadline_us: 5))";
        assert_eq!(
            set(text, "name=\"y\"").unwrap(),
            "Scenario(name: \"y\", jobs: [(id: \"a\")], planner: (deadline_us: 5))"
        );
        assert!(set(text, "seed=3").unwrap().ends_with(", seed: 3)"));
        assert!(
            set(text, "planner.forward_only=false")
                .unwrap()
                .contains("(deadline_us: 5, forward_only: false)")
        );
        assert!(
            set(text, "logging.mcap=\"a.mcap\"")
                .unwrap()
                .ends_with(", logging: (mcap: \"a.mcap\"))")
        );
        assert!(
            set(text, "jobs[0].output=\"out\"")
                .unwrap()
                .contains("(id: \"a\", output: \"out\")")
        );
        let rate = "Scenario(jobs: [(release: Rate(sheets_per_min: 6))])";
        assert!(
            set(rate, "jobs[0].release.Rate.start_ms=5")
                .unwrap()
                .contains("Rate(sheets_per_min: 6, start_ms: 5)")
        );
    }

    #[test]
    fn bad_paths_are_named() {
        let text = "Scenario(name: \"x\", jobs: [(id: \"a\")])";
        let err = set(text, "jobs[3].id=\"b\"").unwrap_err();
        assert!(err.contains("'jobs' has 1 element(s)"), "{err}");
        let err = set(text, "name.first=1").unwrap_err();
        assert!(err.contains("'name' is not a struct"), "{err}");
        assert!(Override::parse("no-equals").is_err());
        assert!(Override::parse("a..b=1").is_err());
    }
}
