//! Writing outputs so that a failure never leaves a half-written file (nor,
//! for a command with several outputs, some of them), and standard output
//! so that a failure to write it is not ignored.

use crate::error::CliError;
use std::fmt;
use std::io::{self, ErrorKind, Write};
use std::path::{Path, PathBuf};

/// Output files written all or nothing: each goes to a temporary file next
/// to its destination, and they are renamed into place only once every one
/// of them is complete; on any failure the temporary files are removed and
/// no destination is touched.
#[derive(Default)]
pub struct Outputs {
    files: Vec<(PathBuf, Vec<u8>)>,
}

impl Outputs {
    /// No outputs yet.
    pub fn new() -> Self {
        Self::default()
    }

    /// Adds `bytes` to be written to `path`.
    pub fn add(&mut self, path: impl Into<PathBuf>, bytes: impl Into<Vec<u8>>) {
        self.files.push((path.into(), bytes.into()));
    }

    /// Writes every output, or none.
    ///
    /// A rename can still fail after others went in (a destination changed
    /// under us); the destinations this call created are then removed again,
    /// those it replaced keep their new contents.
    pub fn commit(self) -> Result<(), CliError> {
        // A directory in the way would only fail at its rename, after the
        // outputs before it went in.
        for (path, _) in &self.files {
            if std::fs::symlink_metadata(path).is_ok_and(|m| m.is_dir()) {
                return Err(CliError::Write {
                    path: path.clone(),
                    cause: io::Error::new(ErrorKind::IsADirectory, "it is a directory"),
                });
            }
        }
        let mut staged: Vec<(PathBuf, &Path)> = Vec::with_capacity(self.files.len());
        let discard = |temps: &[(PathBuf, &Path)]| {
            for (tmp, _) in temps {
                let _ = std::fs::remove_file(tmp);
            }
        };
        for (i, (path, bytes)) in self.files.iter().enumerate() {
            match stage(path, bytes, i) {
                Ok(tmp) => staged.push((tmp, path)),
                Err(err) => {
                    discard(&staged);
                    return Err(err);
                }
            }
        }
        let mut created: Vec<&Path> = Vec::new();
        for (k, (tmp, path)) in staged.iter().enumerate() {
            let existed = std::fs::symlink_metadata(path).is_ok();
            if let Err(cause) = std::fs::rename(tmp, path) {
                discard(&staged[k..]);
                for p in created {
                    let _ = std::fs::remove_file(p);
                }
                return Err(CliError::Write {
                    path: path.to_path_buf(),
                    cause,
                });
            }
            if !existed {
                created.push(path);
            }
        }
        Ok(())
    }
}

/// Writes `bytes` to a temporary file next to `path` (the `i`-th of a
/// batch), synced; its name.
fn stage(path: &Path, bytes: &[u8], i: usize) -> Result<PathBuf, CliError> {
    let dir = match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
        _ => PathBuf::from("."),
    };
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_else(|| "output".into());
    let tmp = dir.join(format!(".{name}.{}.{i}.tmp", std::process::id()));
    let written = std::fs::File::create(&tmp)
        .and_then(|mut f| f.write_all(bytes).and_then(|()| f.sync_all()));
    match written {
        Ok(()) => Ok(tmp),
        Err(cause) => {
            let _ = std::fs::remove_file(&tmp);
            Err(CliError::Write {
                path: path.to_path_buf(),
                cause,
            })
        }
    }
}

/// Writes `bytes` to `path` through a temporary file in the same directory,
/// renamed into place only once complete.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), CliError> {
    let mut outputs = Outputs::new();
    outputs.add(path, bytes);
    outputs.commit()
}

/// Writes to standard output (`outln!` and `out!`): a closed pipe
/// (`paperpath … | head`) is no error, the rest of the output is dropped
/// quietly; any other failure is.
pub fn stdout(args: fmt::Arguments<'_>) -> Result<(), CliError> {
    checked(io::stdout().lock().write_fmt(args))
}

/// Flushes standard output, as [`stdout`] judges failures.
pub fn flush_stdout() -> Result<(), CliError> {
    checked(io::stdout().lock().flush())
}

fn checked(result: io::Result<()>) -> Result<(), CliError> {
    match result {
        Err(cause) if cause.kind() != ErrorKind::BrokenPipe => Err(CliError::Stdout { cause }),
        _ => Ok(()),
    }
}

/// Shortest round-trip decimal form of a float, `""` for `None`.
pub fn num(x: Option<f64>) -> String {
    match x {
        Some(v) => format!("{v}"),
        None => String::new(),
    }
}
