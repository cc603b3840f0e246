//! `paperpath`: simulator of a modular printer's paper path, driven by the
//! time-optimal 2DOF hybrid controllers of Hindi et al.
//!
//! This binary wires the library crates into a command-line tool. Exit
//! status: 0 on success, 2 on bad input (flags, files), 1 on runtime failure.

/// `println!` that does not panic when stdout is closed (`paperpath … | head`)
/// and returns the failure to write it otherwise (`output::stdout`).
macro_rules! outln {
    ($($t:tt)*) => {
        $crate::output::stdout(format_args!("{}\n", format_args!($($t)*)))
    };
}

/// `print!` that does not panic when stdout is closed, and returns the
/// failure to write it otherwise.
macro_rules! out {
    ($($t:tt)*) => {
        $crate::output::stdout(format_args!($($t)*))
    };
}

/// `eprintln!` that does not panic when stderr is closed.
macro_rules! errln {
    ($($t:tt)*) => {{
        use std::io::Write as _;
        let _ = writeln!(std::io::stderr(), $($t)*);
    }};
}

mod assess;
mod cli;
mod cmd_check;
mod cmd_draw;
mod cmd_feasibility;
mod cmd_import;
mod cmd_plan;
mod cmd_regions;
mod cmd_transfer;
mod diagnostic;
mod draw;
mod error;
mod external;
mod figures;
mod jobs;
mod output;
mod pddl_plan;
mod plan_chart;
mod plan_report;
mod plannable;
mod regions;

use clap::Parser;
use std::process::ExitCode;

fn main() -> ExitCode {
    let cli = cli::Cli::parse();
    let result = match cli.command {
        cli::Command::Transfer(args) => cmd_transfer::run(&args),
        cli::Command::Feasibility(args) => cmd_feasibility::run(&args),
        cli::Command::Regions(args) => cmd_regions::run(&args),
        cli::Command::Check(args) => cmd_check::run(&args),
        cli::Command::Draw(args) => cmd_draw::run(&args),
        cli::Command::ImportIpc(args) => cmd_import::run(&args),
        cli::Command::Plan(args) | cli::Command::Run(args) => cmd_plan::run(&args),
    };
    // What is still buffered: a failure to write it fails the command too.
    let flushed = output::flush_stdout();
    match result.and(flushed) {
        Ok(()) => ExitCode::SUCCESS,
        Err(err) => {
            let code = err.exit_code();
            use std::io::Write as _;
            let _ = writeln!(std::io::stderr(), "{:?}", miette::Report::new(err));
            ExitCode::from(code)
        }
    }
}
