//! The binary's error type: what went wrong, and which exit status it earns.

use miette::Diagnostic;
use std::path::PathBuf;
use thiserror::Error;

/// Every failure a subcommand can report.
#[derive(Debug, Error, Diagnostic)]
pub enum CliError {
    /// A flag's value makes no sense (exit 2).
    #[error("invalid {flag}: {message}")]
    #[diagnostic(code(paperpath::bad_flag))]
    BadFlag {
        /// The flag, e.g. `--from`.
        flag: &'static str,
        /// What is wrong with it.
        message: String,
    },
    /// A row of an input file is malformed (exit 2).
    #[error("{}:{line}: {message}", path.display())]
    #[diagnostic(code(paperpath::bad_input))]
    BadRow {
        /// The input file.
        path: PathBuf,
        /// 1-based line number.
        line: usize,
        /// What is wrong with it.
        message: String,
    },
    /// An input file cannot be read (exit 2).
    #[error("cannot read {}: {cause}", path.display())]
    #[diagnostic(code(paperpath::unreadable))]
    Read {
        /// The file.
        path: PathBuf,
        /// The I/O error (in the message, not a miette cause: shown once).
        cause: std::io::Error,
    },
    /// A scenario that is valid field by field but cannot be planned as
    /// given: sheets no route prints (exit 2).
    #[error("invalid scenario: {message}")]
    #[diagnostic(code(paperpath::unplannable))]
    Unplannable {
        /// What cannot be planned.
        message: String,
    },
    /// A scenario that does not fit the files it names (exit 2).
    #[error("invalid scenario: {message}")]
    #[diagnostic(code(paperpath::bad_input))]
    BadScenario {
        /// What is wrong with it.
        message: String,
    },
    /// A fixture or scenario file is unreadable or invalid (exit 2).
    #[error(transparent)]
    #[diagnostic(transparent)]
    File(Box<crate::diagnostic::FileDiagnostic>),
    /// Something failed while running (exit 1): an external planner that
    /// broke the protocol, a plan with violations.
    #[error("{what}: {message}")]
    #[diagnostic(code(paperpath::runtime))]
    Runtime {
        /// What was running.
        what: String,
        /// What went wrong.
        message: String,
    },
    /// An output cannot be written (exit 1).
    #[error("cannot write {}: {cause}", path.display())]
    #[diagnostic(code(paperpath::write_failed))]
    Write {
        /// The file.
        path: PathBuf,
        /// The I/O error (in the message, not a miette cause: shown once).
        cause: std::io::Error,
    },
    /// Standard output cannot be written, other than by a closed pipe
    /// (exit 1): a full disk, `> /dev/full`.
    #[error("cannot write to standard output: {cause}")]
    #[diagnostic(code(paperpath::write_failed))]
    Stdout {
        /// The I/O error.
        cause: std::io::Error,
    },
}

impl CliError {
    /// Exit status: 2 for bad input, 1 for runtime failures.
    pub fn exit_code(&self) -> u8 {
        match self {
            CliError::BadFlag { .. }
            | CliError::BadRow { .. }
            | CliError::Read { .. }
            | CliError::Unplannable { .. }
            | CliError::BadScenario { .. }
            | CliError::File(_) => 2,
            CliError::Write { .. } | CliError::Stdout { .. } | CliError::Runtime { .. } => 1,
        }
    }

    /// A bad-flag error.
    pub fn flag(flag: &'static str, message: impl Into<String>) -> Self {
        CliError::BadFlag {
            flag,
            message: message.into(),
        }
    }
}

impl From<scenario::LoadError> for CliError {
    fn from(err: scenario::LoadError) -> Self {
        CliError::File(Box::new(crate::diagnostic::FileDiagnostic::new(&err)))
    }
}
