//! A span index of a RON document: for every value, its field path (as
//! `serde_path_to_error` prints it: `modules[3].lanes[0].nips[1].at_mm`)
//! and its byte range. Semantic errors found after deserialisation are
//! located with it, and `--set` overrides edit the text through it.
//!
//! Only the shape of the syntax is read (brackets, fields, literals); the
//! real parse is `ron`'s. A document `ron` accepts is always indexed.
//!
//! Values nest at most [`MAX_DEPTH`] levels deep: deeper text is reported
//! ([`ShapeError::TooDeep`]) instead of overflowing the stack.

use std::ops::Range;

/// Deepest nesting of values indexed: 128 (the document's top value is
/// level 1, each `(`, `[` or `{` opens one more). `ron`'s own limit (128
/// recursion steps, at least one per level) is reached first on any
/// document it could read, so every document `ron` accepts is indexed.
pub const MAX_DEPTH: usize = 128;

/// Why a text cannot be indexed.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub enum ShapeError {
    /// Its shape cannot be followed (`ron` reports the syntax error itself).
    #[error("not a well-formed RON value")]
    Unfollowable,
    /// Values nest deeper than [`MAX_DEPTH`].
    #[error("values nested more than {MAX_DEPTH} levels deep")]
    TooDeep {
        /// Byte offset of the value that crosses the limit.
        offset: usize,
        /// Field path of the innermost enclosing value with a short path
        /// (a path through 128 lists is no help to read).
        path: String,
    },
}

/// One indexed value.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Entry {
    /// Field path; `""` for the document's top value.
    pub path: String,
    /// Byte range of the value.
    pub span: Range<usize>,
    /// For struct values: byte offset of the closing `)`.
    pub struct_close: Option<usize>,
}

/// All values of a document, in text order.
#[derive(Clone, Debug, Default)]
pub struct SpanIndex {
    /// The entries.
    pub entries: Vec<Entry>,
}

impl SpanIndex {
    /// Indexes `text`; `None` if its shape cannot be followed (then `ron`
    /// reports the syntax error itself).
    pub fn new(text: &str) -> Option<SpanIndex> {
        SpanIndex::build(text).ok()
    }

    /// Indexes `text`, telling why it cannot be.
    pub fn build(text: &str) -> Result<SpanIndex, ShapeError> {
        let mut p = Scanner::new(text);
        p.skip_trivia();
        p.top(String::new(), true)?;
        Ok(SpanIndex { entries: p.out })
    }

    /// The entry at exactly `path`.
    pub fn get(&self, path: &str) -> Option<&Entry> {
        self.entries.iter().find(|e| e.path == path)
    }

    /// The entry at `path` or, failing that, at its longest indexed prefix.
    pub fn nearest(&self, path: &str) -> Option<&Entry> {
        let mut p = path.to_string();
        loop {
            if let Some(e) = self.get(&p) {
                return Some(e);
            }
            let cut = p.rfind(['.', '['])?;
            p.truncate(cut);
        }
    }

    /// Number of elements of the list at `path`, if it is indexed.
    pub fn list_len(&self, path: &str) -> usize {
        let prefix = format!("{path}[");
        self.entries
            .iter()
            .filter(|e| e.path.starts_with(&prefix) && !e.path[prefix.len()..].contains(['.', '[']))
            .count()
    }
}

/// Checks that `text` is one value (e.g. a `--set` value): its shape is
/// followed to the end, no deeper than [`MAX_DEPTH`]. Offsets in the error
/// are in `text`.
pub fn check_value(text: &str) -> Result<(), ShapeError> {
    let mut p = Scanner::new(text);
    p.skip_trivia();
    p.top(String::new(), false)?;
    p.skip_trivia();
    if p.i < p.s.len() {
        return Err(ShapeError::Unfollowable);
    }
    Ok(())
}

/// Longest path named by [`ShapeError::TooDeep`].
const SHORT_PATH: usize = 60;

struct Scanner<'a> {
    s: &'a [u8],
    i: usize,
    out: Vec<Entry>,
    /// Entries (indices in `out`) of the values being read, outermost first.
    open: Vec<usize>,
    /// Set when the nesting crosses [`MAX_DEPTH`].
    too_deep: Option<ShapeError>,
}

impl<'a> Scanner<'a> {
    fn new(text: &'a str) -> Self {
        Scanner {
            s: text.as_bytes(),
            i: 0,
            out: Vec::new(),
            open: Vec::new(),
            too_deep: None,
        }
    }

    /// The top value, with the reason for a failure.
    fn top(&mut self, path: String, root: bool) -> Result<(), ShapeError> {
        match self.value(path, root) {
            Some(()) => Ok(()),
            None => Err(self.too_deep.take().unwrap_or(ShapeError::Unfollowable)),
        }
    }
    fn peek(&self) -> Option<u8> {
        self.s.get(self.i).copied()
    }

    fn skip_trivia(&mut self) {
        loop {
            match (self.peek(), self.s.get(self.i + 1).copied()) {
                (Some(c), _) if c.is_ascii_whitespace() => self.i += 1,
                (Some(b'/'), Some(b'/')) => {
                    while self.peek().is_some_and(|c| c != b'\n') {
                        self.i += 1;
                    }
                }
                (Some(b'/'), Some(b'*')) => self.block_comment(),
                (Some(b'#'), Some(b'!')) => {
                    while self.peek().is_some_and(|c| c != b']') {
                        self.i += 1;
                    }
                    self.i += 1;
                }
                _ => return,
            }
        }
    }

    fn block_comment(&mut self) {
        let mut depth = 0;
        while self.i < self.s.len() {
            if self.s[self.i..].starts_with(b"/*") {
                depth += 1;
                self.i += 2;
            } else if self.s[self.i..].starts_with(b"*/") {
                depth -= 1;
                self.i += 2;
                if depth == 0 {
                    return;
                }
            } else {
                self.i += 1;
            }
        }
    }

    fn ident(&mut self) -> Option<&str> {
        let start = self.i;
        while self
            .peek()
            .is_some_and(|c| c.is_ascii_alphanumeric() || c == b'_')
        {
            self.i += 1;
        }
        (self.i > start).then(|| std::str::from_utf8(&self.s[start..self.i]).unwrap_or(""))
    }

    /// One value at `path`; `root` marks the document's top value.
    fn value(&mut self, path: String, root: bool) -> Option<()> {
        if self.open.len() >= MAX_DEPTH {
            let path = self.deep_path();
            self.too_deep = Some(ShapeError::TooDeep {
                offset: self.i,
                path,
            });
            return None;
        }
        let slot = self.out.len();
        self.open.push(slot);
        let read = self.value_at(slot, path, root);
        self.open.pop();
        read
    }

    /// A short path for the value nested too deep: the field holding the
    /// innermost values without their list or tuple indices, or else the
    /// innermost enclosing value with a short path.
    fn deep_path(&self) -> String {
        let open = |k: &usize| self.out[*k].path.as_str();
        let mut field = self.open.last().map_or("", open);
        while let Some(cut) = field.strip_suffix(']').and_then(|f| f.rfind('[')) {
            field = &field[..cut];
        }
        if field.len() <= SHORT_PATH {
            return field.to_string();
        }
        self.open
            .iter()
            .rev()
            .map(open)
            .find(|p| p.len() <= SHORT_PATH)
            .unwrap_or("")
            .to_string()
    }

    fn value_at(&mut self, slot: usize, path: String, root: bool) -> Option<()> {
        let start = self.i;
        self.out.push(Entry {
            path: path.clone(),
            span: start..start,
            struct_close: None,
        });
        let mut close = None;
        match self.peek()? {
            b'(' => close = self.parens(&path)?,
            b'[' => self.list(&path)?,
            b'{' => self.map(&path)?,
            b'"' => self.string()?,
            b'r' if matches!(self.s.get(self.i + 1), Some(b'"' | b'#')) => self.raw_string()?,
            b'\'' => self.char_lit()?,
            c if c.is_ascii_alphabetic() || c == b'_' => {
                let name = self.ident()?.to_string();
                self.skip_trivia();
                if self.peek() == Some(b'(') {
                    // `Some(x)` and struct names are transparent; an enum
                    // variant's name is a path segment, as serde_path_to_error has it.
                    let inner = if name == "Some" || root {
                        path.clone()
                    } else {
                        join(&path, &name)
                    };
                    close = self.parens(&inner)?;
                }
            }
            _ => self.number()?,
        }
        self.out[slot].span = start..self.i;
        self.out[slot].struct_close = close;
        Some(())
    }

    /// `( ... )`: struct fields or tuple elements. Returns the `)` offset for structs.
    fn parens(&mut self, path: &str) -> Option<Option<usize>> {
        self.i += 1;
        self.skip_trivia();
        let save = self.i;
        let is_struct = self.ident().is_some() && {
            self.skip_trivia();
            self.peek() == Some(b':')
        };
        self.i = save;
        let mut index = 0;
        loop {
            self.skip_trivia();
            if self.peek()? == b')' {
                let at = self.i;
                self.i += 1;
                return Some(is_struct.then_some(at));
            }
            if is_struct {
                let field = self.ident()?.to_string();
                self.skip_trivia();
                (self.peek()? == b':').then_some(())?;
                self.i += 1;
                self.skip_trivia();
                self.value(join(path, &field), false)?;
            } else {
                self.value(format!("{path}[{index}]"), false)?;
                index += 1;
            }
            self.separator(b')')?;
        }
    }

    fn list(&mut self, path: &str) -> Option<()> {
        self.i += 1;
        let mut index = 0;
        loop {
            self.skip_trivia();
            if self.peek()? == b']' {
                self.i += 1;
                return Some(());
            }
            self.value(format!("{path}[{index}]"), false)?;
            index += 1;
            self.separator(b']')?;
        }
    }

    fn map(&mut self, path: &str) -> Option<()> {
        self.i += 1;
        loop {
            self.skip_trivia();
            if self.peek()? == b'}' {
                self.i += 1;
                return Some(());
            }
            let key_start = self.i;
            self.value(format!("{path}.<key>"), false)?;
            let key = String::from_utf8_lossy(&self.s[key_start..self.i])
                .trim_matches('"')
                .to_string();
            self.out.pop();
            self.skip_trivia();
            (self.peek()? == b':').then_some(())?;
            self.i += 1;
            self.skip_trivia();
            self.value(join(path, &key), false)?;
            self.separator(b'}')?;
        }
    }

    fn separator(&mut self, close: u8) -> Option<()> {
        self.skip_trivia();
        match self.peek()? {
            b',' => {
                self.i += 1;
                Some(())
            }
            c if c == close => Some(()),
            _ => None,
        }
    }

    fn string(&mut self) -> Option<()> {
        self.i += 1;
        loop {
            match self.peek()? {
                b'\\' => self.i += 2,
                b'"' => {
                    self.i += 1;
                    return Some(());
                }
                _ => self.i += 1,
            }
        }
    }

    fn raw_string(&mut self) -> Option<()> {
        self.i += 1;
        let mut hashes = 0;
        while self.peek()? == b'#' {
            hashes += 1;
            self.i += 1;
        }
        (self.peek()? == b'"').then_some(())?;
        self.i += 1;
        let mut end = vec![b'"'];
        end.extend(std::iter::repeat_n(b'#', hashes));
        while !self.s[self.i..].starts_with(&end) {
            self.i += 1;
            self.peek()?;
        }
        self.i += end.len();
        Some(())
    }

    fn char_lit(&mut self) -> Option<()> {
        self.i += 1;
        if self.peek()? == b'\\' {
            self.i += 1;
        }
        while self.peek()? != b'\'' {
            self.i += 1;
        }
        self.i += 1;
        Some(())
    }

    fn number(&mut self) -> Option<()> {
        let start = self.i;
        while self
            .peek()
            .is_some_and(|c| c.is_ascii_alphanumeric() || matches!(c, b'.' | b'+' | b'-' | b'_'))
        {
            self.i += 1;
        }
        (self.i > start).then_some(())
    }
}

fn join(path: &str, field: &str) -> String {
    if path.is_empty() {
        field.to_string()
    } else {
        format!("{path}.{field}")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn indexes_fields_lists_and_variants() {
        let text = r#"// comment
Scenario(
    name: "x", /* block /* nested */ */
    jobs: [
        (id: "a", release: Rate(sheets_per_min: 60.0), sheets: Uniform(count: 3, front: Mono)),
        (id: "b", release: At(t_ms: 1e3), output: Some("out")),
    ],
    seed: 7,
)"#;
        let idx = SpanIndex::new(text).expect("indexed");
        let at = |p: &str| &text[idx.get(p).unwrap_or_else(|| panic!("{p}")).span.clone()];
        assert_eq!(at("name"), "\"x\"");
        assert_eq!(at("jobs[1].release.At.t_ms"), "1e3");
        assert_eq!(at("jobs[0].sheets.Uniform.count"), "3");
        assert_eq!(at("jobs[1].output"), "Some(\"out\")");
        assert_eq!(at("seed"), "7");
        assert_eq!(idx.list_len("jobs"), 2);
        assert_eq!(
            idx.nearest("jobs[1].release.At.nope").unwrap().path,
            "jobs[1].release"
        );
        assert!(idx.get("").unwrap().struct_close.is_some());
    }

    #[test]
    fn nesting_is_indexed_to_max_depth_and_refused_past_it() {
        let nest = |n: usize| format!("{}{}", "[".repeat(n), "]".repeat(n));
        assert_eq!(check_value(&nest(MAX_DEPTH)), Ok(()));
        let Err(ShapeError::TooDeep { offset, path }) = check_value(&nest(MAX_DEPTH + 1)) else {
            panic!("too deep")
        };
        assert_eq!((offset, path.as_str()), (MAX_DEPTH, ""));
        let text = format!("Scenario(jobs: [(id: {})])", nest(100_000));
        let Err(ShapeError::TooDeep { offset, path }) = SpanIndex::build(&text) else {
            panic!("too deep")
        };
        assert_eq!(path, "jobs[0].id");
        assert_eq!(offset, "Scenario(jobs: [(id: ".len() + MAX_DEPTH - 3);
        assert_eq!(check_value("1 2"), Err(ShapeError::Unfollowable));
    }
}
