//! Command-line interface definitions (clap).

use clap::{Args, Parser, Subcommand, ValueEnum};
use control::Waypoint;
use std::path::PathBuf;

/// Simulator of a modular printer's paper path and its time-optimal
/// waypoint-tracking controllers.
///
/// Each roller of the printer is a double integrator driven by a 2DOF
/// controller: a reference generator plus time-optimal feedback (Hindi et al.,
/// "Efficient Waypoint Tracking Hybrid Controllers for Double Integrators
/// using Classical Time Optimal Control"). Units are SI: s, m, m/s, m/s².
#[derive(Debug, Parser)]
#[command(
    name = "paperpath",
    version,
    about,
    long_about,
    propagate_version = true
)]
#[command(after_help = "Examples:\n  \
paperpath run                                   plan the embedded default scenario\n  \
paperpath plan scenarios/mixed-long.ron --json  plan a scenario, JSON for scripts\n  \
paperpath check scenarios/default.ron           validate a file, every problem located\n  \
paperpath draw fixtures/parc-hypermodular.ron -o parc.svg\n  \
paperpath import-ipc DOMAIN.pddl PROBLEM.pddl -o out/\n  \
paperpath transfer --from 0,0,0.25 --to 0.18,0.10,1.0 --amax 10 --law caif\n  \
paperpath feasibility --input pairs.csv --format jsonl\n  \
paperpath regions --ds 0.1 --amax 10 --dt 0.05,0.1,0.15 -o regions.svg\n\n\
Each subcommand's --help has its own examples. The scenario format is\n\
documented in scenarios/README.md.\n\n\
Exit status: 0 success, 2 bad input, 1 runtime failure.")]
pub struct Cli {
    /// What to do.
    #[command(subcommand)]
    pub command: Command,
}

/// Subcommands.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// Check and simulate one single-module transfer (paper Fig. 5 and 9).
    ///
    /// Checks the waypoint pair against the closed-form tests of every law
    /// (TOC: eq. 7; CAIF: eq. 10-12; forward: two ramps, never backwards),
    /// then simulates the chosen law's 2DOF controller at the DSP rate with
    /// an exact zero-order-hold plant and reports the result.
    #[command(after_help = "Example (the paper's Fig. 5/9 waypoints):\n  \
paperpath transfer --from 0,0,0.25 --to 0.18,0.10,1.0 --amax 10 --law caif --svg fig9.svg")]
    Transfer(TransferArgs),
    /// Batch-check waypoint pairs from a CSV file.
    ///
    /// Input: a header row naming the columns t0,s0,v0,tf,sf,vf,a_max (any
    /// order) and optionally v_max (an empty cell means no limit); one pair
    /// per row. Output: one record per input row, in order, with
    /// toc_feasible, t_toc, caif_feasible, t_on, t_off, forward_feasible.
    #[command(after_help = "Example input:\n  \
t0,s0,v0,tf,sf,vf,a_max,v_max\n  0,0,0.25,0.18,0.10,1.0,10,\n  0,0,1,0.2,0.2,1,5,1.5")]
    Feasibility(FeasibilityArgs),
    /// Draw the feasible (v0, vf) regions of each law (paper Fig. 4 and 8).
    ///
    /// For a module of length DS and acceleration limit A, draws for every
    /// duration in LIST the boundary of the set of (v0, vf) pairs that the
    /// TOC, CAIF and forward laws can serve.
    #[command(
        after_help = "Example (the paper's Fig. 8: a 0.1 m module at 10 m/s²):\n  \
paperpath regions --ds 0.1 --amax 10 --dt 0.05,0.1,0.15 -o regions.svg\n  \
paperpath regions --ds 0.14 --amax 10 --dt 0.1,0.2 --vmax 1.5 -o capped.svg"
    )]
    Regions(RegionsArgs),
    /// Validate a fixture or scenario file and summarise it.
    ///
    /// Reports every problem with file:line:column and the field path
    /// (exit 2). `--json` prints counts: modules, lanes, nips, sensors,
    /// ports, feeders, outputs, marking_engines, ... and, for a scenario,
    /// jobs and sheets.
    #[command(
        after_help = "Examples:\n  paperpath check fixtures/parc-hypermodular.ron --json\n  \
paperpath check scenarios/default.ron --set 'jobs[0].sheets=Uniform(count: 40, front: Colour)'"
    )]
    Check(crate::cmd_check::CheckArgs),
    /// Draw a fixture's paper path to scale (SVG).
    ///
    /// Modules, lanes with their nips, ports and sensors, marking engines
    /// and inverters; a scenario draws its fixture.
    #[command(
        after_help = "Examples:\n  paperpath draw fixtures/parc-hypermodular.ron -o parc.svg\n  \
paperpath draw scenarios/default.ron -o default.svg\n  \
paperpath draw fixtures/ipc/etipp-4engine.ron -o etipp.svg"
    )]
    Draw(crate::cmd_draw::DrawArgs),
    /// Route and schedule every sheet of a scenario (no simulation).
    ///
    /// Plans each sheet online at its release: route, engines, and the lead
    /// edge's waypoints (t, s, v) at every module boundary, each pair one
    /// single-module transfer checked by the closed-form tests. Reports
    /// makespan, steady-state throughput against the topology's bound,
    /// planning time per sheet, output order and violations (an
    /// independent check; must be 0). A job whose sheets repeat a pattern,
    /// released while no other job's are, is planned on a cycle found when
    /// it arrives, or from the page at which every other job is planned
    /// (reported as `cycle`, with that page; `--set planner.cycles=false`
    /// plans it sheet by sheet). `busiest` lists the scarce modules' loads
    /// against their capacity in the steady state: the one near 100 % sets
    /// the pace; `--svg` charts who holds them when.
    #[command(
        after_help = "Examples:\n  paperpath plan\n  paperpath plan scenarios/line-simplex.ron --json\n  \
paperpath plan --set 'jobs[0].sheets=Uniform(count: 200, front: Mono)'\n  \
paperpath plan scenarios/mixed-long.ron --set planner.cycles=false\n  \
paperpath plan scenarios/mixed-long.ron --svg plan.svg"
    )]
    Plan(crate::cmd_plan::PlanArgs),
    /// Run the main job on a scenario (the embedded default when none).
    ///
    /// Today this plans every sheet and reports, exactly as `plan` does
    /// (same flags and output): the discrete-event simulation of the sheets
    /// through the paper path, with sensors, CAN latency, disturbances and
    /// jams, is not built yet and will run here after the planner.
    #[command(
        after_help = "Examples:\n  paperpath run\n  paperpath run scenarios/mixed-long.ron --svg plan.svg"
    )]
    Run(crate::cmd_plan::PlanArgs),
    /// Import an IPC-2008 PARC printer domain (and problem) as fixture (and scenario).
    #[command(name = "import-ipc")]
    ImportIpc(crate::cmd_import::ImportArgs),
}

/// Which law executes a transfer.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum LawArg {
    /// The most conservative feasible law: caif, else forward, else toc.
    Auto,
    /// Time-optimal tracking (Prop. 3): may move backwards.
    Toc,
    /// Constant-acceleration inflection-free (Prop. 4).
    Caif,
    /// Two ramps, never backwards.
    Forward,
}

/// Discrete-time feedback law run at the sample rate.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum FeedbackArg {
    /// Sampled time-optimal law: exact landing, no chattering (default).
    DiscreteToc,
    /// Proximate time-optimal servo (Franklin, Powell, Workman).
    Ptos,
    /// Eq. (4) sampled as is: chatters; for comparison only.
    BangBang,
}

/// Flags of `paperpath transfer`.
#[derive(Debug, Args)]
pub struct TransferArgs {
    /// Initial waypoint T0,S0,V0 (s, m, m/s).
    #[arg(long, value_name = "T0,S0,V0", value_parser = parse_waypoint, allow_hyphen_values = true)]
    pub from: Waypoint,
    /// Final waypoint TF,SF,VF (s, m, m/s); TF must exceed T0.
    #[arg(long, value_name = "TF,SF,VF", value_parser = parse_waypoint, allow_hyphen_values = true)]
    pub to: Waypoint,
    /// Peak acceleration a_max of the roller, m/s² (> 0).
    #[arg(long, value_name = "A", value_parser = parse_positive)]
    pub amax: f64,
    /// Peak speed v_max, m/s (> 0; default: unlimited).
    #[arg(long, value_name = "V", value_parser = parse_positive)]
    pub vmax: Option<f64>,
    /// Law that executes the transfer.
    #[arg(long, value_enum, default_value_t = LawArg::Auto)]
    pub law: LawArg,
    /// Controller sample rate, Hz.
    #[arg(long, value_name = "HZ", default_value_t = 10_000.0, value_parser = parse_positive)]
    pub rate: f64,
    /// Discrete-time feedback law.
    #[arg(long, value_enum, default_value_t = FeedbackArg::DiscreteToc)]
    pub feedback: FeedbackArg,
    /// Print one JSON object instead of the human report.
    #[arg(long)]
    pub json: bool,
    /// Write the sampled trajectory (t, s, v, u, s_ref, v_ref, mode) as CSV.
    #[arg(long, value_name = "FILE")]
    pub csv: Option<PathBuf>,
    /// Draw position, speed and acceleration like the paper's Fig. 5/9.
    #[arg(long, value_name = "FILE")]
    pub svg: Option<PathBuf>,
}

/// Output format of `paperpath feasibility`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum PairFormat {
    /// Comma-separated, with a header row.
    Csv,
    /// One JSON object per line.
    Jsonl,
}

/// Flags of `paperpath feasibility`.
#[derive(Debug, Args)]
pub struct FeasibilityArgs {
    /// CSV file of waypoint pairs (see above).
    #[arg(long, short, value_name = "PAIRS.csv")]
    pub input: PathBuf,
    /// Output file (default: standard output).
    #[arg(long, short, value_name = "FILE")]
    pub output: Option<PathBuf>,
    /// Output format.
    #[arg(long, value_enum, default_value_t = PairFormat::Csv)]
    pub format: PairFormat,
}

/// Flags of `paperpath regions`.
#[derive(Debug, Args)]
pub struct RegionsArgs {
    /// Module length Δs, m (> 0).
    #[arg(long, value_name = "M", value_parser = parse_positive)]
    pub ds: f64,
    /// Peak acceleration a_max, m/s² (> 0).
    #[arg(long, value_name = "A", value_parser = parse_positive)]
    pub amax: f64,
    /// Transfer durations Δt, s, comma-separated (each > 0).
    #[arg(long, value_name = "LIST", value_parser = parse_positive, value_delimiter = ',', required = true)]
    pub dt: Vec<f64>,
    /// Peak speed v_max, m/s (default: unlimited).
    #[arg(long, value_name = "V", value_parser = parse_positive)]
    pub vmax: Option<f64>,
    /// Output SVG file.
    #[arg(long, short, value_name = "FILE.svg")]
    pub output: PathBuf,
}

/// Parses a finite number.
pub fn parse_number(text: &str) -> Result<f64, String> {
    let x: f64 = text
        .trim()
        .parse()
        .map_err(|_| format!("'{}' is not a number", text.trim()))?;
    if x.is_finite() {
        Ok(x)
    } else {
        Err(format!("'{}' is not a finite number", text.trim()))
    }
}

fn parse_positive(text: &str) -> Result<f64, String> {
    let x = parse_number(text)?;
    if x > 0.0 {
        Ok(x)
    } else {
        Err(format!("{x} must be greater than 0"))
    }
}

fn parse_waypoint(text: &str) -> Result<Waypoint, String> {
    let cells: Vec<&str> = text.split(',').collect();
    if cells.len() != 3 {
        return Err(format!(
            "expected three comma-separated numbers T,S,V, got {} value(s)",
            cells.len()
        ));
    }
    let t = parse_number(cells[0])?;
    let s = parse_number(cells[1])?;
    let v = parse_number(cells[2])?;
    Ok(Waypoint::new(t, s, v))
}
