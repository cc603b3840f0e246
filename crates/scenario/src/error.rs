//! Load errors: every problem carries the file, a position and a field path,
//! so the binary can render it like a compiler.

use std::path::PathBuf;

/// What kind of failure a [`LoadError`] is.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ErrorKind {
    /// The file cannot be read.
    Io,
    /// Not RON, or not the expected shape (unknown field, wrong type...).
    Syntax,
    /// Well-formed but invalid: the fixture or scenario fails validation.
    Invalid,
    /// A `--set` override names a path that does not exist or cannot be set.
    Override,
}

/// One problem, located in the file.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Problem {
    /// Byte range in [`LoadError::text`], if the problem has a place there.
    pub span: Option<(usize, usize)>,
    /// 1-based line and column of the span's start.
    pub line_col: Option<(usize, usize)>,
    /// Field path, e.g. `modules[3].lanes[0].nips[1].at_mm` (may be empty).
    pub path: String,
    /// What is wrong.
    pub message: String,
}

/// A file that could not be loaded, with everything needed to show why.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct LoadError {
    /// The file at fault.
    pub file: PathBuf,
    /// Its text as in the file (before `--set` overrides: spans of problems
    /// are mapped back to it), for rendering snippets.
    pub text: String,
    /// Kind of failure.
    pub kind: ErrorKind,
    /// The problems, first one first.
    pub problems: Vec<Problem>,
}

impl std::fmt::Display for LoadError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let first = self.problems.first();
        write!(f, "{}", self.file.display())?;
        if let Some((line, col)) = first.and_then(|p| p.line_col) {
            write!(f, ":{line}:{col}")?;
        }
        if let Some(p) = first {
            if !p.path.is_empty() {
                write!(f, ": {}", p.path)?;
            }
            write!(f, ": {}", p.message)?;
        }
        if self.problems.len() > 1 {
            write!(f, " (and {} more)", self.problems.len() - 1)?;
        }
        Ok(())
    }
}

impl std::error::Error for LoadError {}

/// 1-based (line, column) of byte `offset` in `text`; columns count characters.
pub fn line_col(text: &str, offset: usize) -> (usize, usize) {
    let offset = offset.min(text.len());
    let before = &text[..floor_char(text, offset)];
    let line = before.matches('\n').count() + 1;
    let col = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
    (line, col)
}

/// Byte offset of 1-based (line, column) in `text`.
pub fn offset_of(text: &str, line: usize, col: usize) -> usize {
    let mut start = 0;
    for _ in 1..line {
        match text[start..].find('\n') {
            Some(n) => start += n + 1,
            None => return text.len(),
        }
    }
    let rest = &text[start..];
    start
        + rest
            .char_indices()
            .nth(col.saturating_sub(1))
            .map_or(rest.len(), |(i, _)| i)
}

fn floor_char(text: &str, mut i: usize) -> usize {
    while !text.is_char_boundary(i) {
        i -= 1;
    }
    i
}
