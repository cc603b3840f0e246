//! `paperpath check`: validate a fixture or a scenario and summarise it.

use crate::error::CliError;
use clap::Args;
use scenario::{Document, LoadedFixture, Override};
use serde::Serialize;
use std::path::PathBuf;
use topology::{ModuleKind, PortKind};

/// Flags of `paperpath check`.
#[derive(Debug, Args)]
pub struct CheckArgs {
    /// Fixture or scenario file (RON).
    pub file: PathBuf,
    /// Override a field before checking: path.to.field=RON_VALUE (repeatable).
    #[arg(long = "set", value_name = "PATH=VALUE", value_parser = parse_override)]
    pub set: Vec<Override>,
    /// Print a JSON summary instead of text.
    #[arg(long)]
    pub json: bool,
}

/// Parses one `--set` flag.
pub fn parse_override(text: &str) -> Result<Override, String> {
    Override::parse(text)
}

/// Counts of a fixture (and, for a scenario, its jobs).
#[derive(Debug, Serialize)]
pub struct Summary {
    kind: &'static str,
    name: String,
    fixture: String,
    modules: usize,
    lanes: usize,
    nips: usize,
    sensors: usize,
    ports: usize,
    feeders: usize,
    outputs: usize,
    marking_engines: usize,
    colour_engines: usize,
    directors: usize,
    inverters: usize,
    #[serde(skip_serializing_if = "Option::is_none")]
    jobs: Option<usize>,
    #[serde(skip_serializing_if = "Option::is_none")]
    sheets: Option<usize>,
}

/// Runs the subcommand.
pub fn run(args: &CheckArgs) -> Result<(), CliError> {
    let doc = scenario::load(&args.file, &args.set).map_err(CliError::from)?;
    if let Document::Scenario(s) = &doc {
        let text = std::fs::read_to_string(&args.file).unwrap_or_default();
        crate::plannable::check(&args.file, &text, &args.set, s)?;
    }
    let summary = summarise(&doc);
    if args.json {
        outln!(
            "{}",
            serde_json::to_string_pretty(&summary).unwrap_or_default()
        )?;
    } else {
        outln!(
            "{}: ok, {} '{}'",
            args.file.display(),
            summary.kind,
            summary.name
        )?;
        outln!(
            "  {} modules ({} feeders, {} marking engines of which {} colour, {} directors, {} inverters, {} outputs)",
            summary.modules,
            summary.feeders,
            summary.marking_engines,
            summary.colour_engines,
            summary.directors,
            summary.inverters,
            summary.outputs
        )?;
        outln!(
            "  {} lanes, {} nips, {} ports with {} sensors",
            summary.lanes,
            summary.nips,
            summary.ports,
            summary.sensors
        )?;
        if let (Some(j), Some(s)) = (summary.jobs, summary.sheets) {
            outln!("  {j} jobs, {s} sheets on fixture {}", summary.fixture)?;
        }
    }
    Ok(())
}

/// The summary of a loaded document.
pub fn summarise(doc: &Document) -> Summary {
    let (kind, name, fixture, jobs, sheets) = match doc {
        Document::Fixture(f) => ("fixture", f.spec.name.clone(), &**f, None, None),
        Document::Scenario(s) => (
            "scenario",
            s.scenario.name.clone(),
            &s.fixture,
            Some(s.scenario.jobs.len()),
            Some(s.scenario.jobs.iter().map(|j| j.sheets.count()).sum()),
        ),
    };
    fixture_summary(kind, name, fixture, jobs, sheets)
}

fn fixture_summary(
    kind: &'static str,
    name: String,
    f: &LoadedFixture,
    jobs: Option<usize>,
    sheets: Option<usize>,
) -> Summary {
    let p = &f.paper_path;
    let count = |pred: fn(&ModuleKind) -> bool| p.modules_where(pred).len();
    Summary {
        kind,
        name,
        fixture: f.origin.clone(),
        modules: p.modules.len(),
        lanes: p.lanes.len(),
        nips: p.nip_count(),
        sensors: p.sensors.len(),
        ports: p
            .ports
            .iter()
            .filter(|x| x.kind == PortKind::Boundary)
            .count(),
        feeders: count(|k| matches!(k, ModuleKind::Feeder { .. })),
        outputs: count(|k| matches!(k, ModuleKind::Output { .. })),
        marking_engines: count(|k| matches!(k, ModuleKind::MarkingEngine { .. })),
        colour_engines: count(|k| {
            matches!(
                k,
                ModuleKind::MarkingEngine {
                    ink: topology::Ink::Colour,
                    ..
                }
            )
        }),
        directors: count(|k| matches!(k, ModuleKind::Director { .. })),
        inverters: count(|k| matches!(k, ModuleKind::Inverter { .. })),
        jobs,
        sheets,
    }
}
