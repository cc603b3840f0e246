//! `paperpath import-ipc`: an IPC-2008 PARC printer domain (and problem) as
//! a fixture (and scenario) file.

use crate::error::CliError;
use crate::output::Outputs;
use std::path::{Path, PathBuf};

/// Flags of `paperpath import-ipc`.
///
/// Reads a temporal PDDL domain of the IPC-2008 PARC printer benchmark
/// (`upp`, `etipp-4engine`, `etipp-2engine`, or the `domain-N.pddl` copies
/// of the instances) and writes `<DOMAIN-STEM>.ron`, a fixture: every
/// component (action-name prefix) becomes a module, every sheet move a lane
/// between ports named after the PDDL locations, with the action's duration
/// as `transit_ms`, its longest resource hold as `min_spacing_ms`, its
/// `Sideup` flip as `inverts` and its most shared PDDL resource as
/// `resource`; feeders present the side the PDDL puts up. Lengths assume
/// 1 m/s; synthetic nips (10 m/s², 2 m/s) are spaced at most a third of a
/// Letter sheet apart. With a problem file it also writes
/// `<PROBLEM-STEM>.ron`, a scenario with one job per `Prevsheet` chain
/// (sheets in stacking order, ink of each printed side, the goal tray's
/// output), and the fixture's outputs get the `facing` the problem's
/// `Sideup` goals require. What the fixture cannot represent is listed in
/// its header comments and description.
#[derive(clap::Args, Debug)]
#[command(after_help = "Example:\n  \
paperpath import-ipc upp.pddl instances/instance-3.pddl -o imported/\n\n\
Exit status: 0 success, 2 unreadable or invalid PDDL, 1 output not written.")]
pub struct ImportArgs {
    /// The PDDL domain file (durative actions).
    #[arg(value_name = "DOMAIN.pddl")]
    pub domain: PathBuf,
    /// A PDDL problem file of that domain (optional).
    #[arg(value_name = "PROBLEM.pddl")]
    pub problem: Option<PathBuf>,
    /// Directory to write the .ron files to (created if missing).
    #[arg(short, long, value_name = "DIR")]
    pub output: PathBuf,
    /// Length of one PDDL time unit, ms (> 0). The files state no unit; at
    /// 0.1 ms their nip holds correspond to Letter sheets passing at
    /// 1.1–1.3 m/s and their drum holds to 20–150 pages per minute per
    /// engine, which a 1 ms or 0.01 ms tick would put far off.
    #[arg(long, value_name = "MS", default_value_t = ipc::DEFAULT_TICK_MS)]
    pub tick_ms: f64,
}

fn read(path: &Path) -> Result<String, CliError> {
    std::fs::read_to_string(path).map_err(|cause| CliError::Read {
        path: path.to_path_buf(),
        cause,
    })
}

fn bad_pddl(path: &Path, err: ipc::ImportError) -> CliError {
    let line = err.line();
    let message = match err.pos {
        Some(p) => format!("{} (column {})", err.message, p.column),
        None => err.message,
    };
    CliError::BadRow {
        path: path.to_path_buf(),
        line,
        message,
    }
}

fn stem(path: &Path) -> String {
    path.file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_else(|| "imported".into())
}

fn file_name(path: &Path) -> String {
    path.file_name()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default()
}

/// Runs the subcommand.
pub fn run(args: &ImportArgs) -> Result<(), CliError> {
    if !(args.tick_ms.is_finite() && args.tick_ms > 0.0) {
        return Err(CliError::flag(
            "--tick-ms",
            format!("must be a finite number > 0, got {}", args.tick_ms),
        ));
    }
    let options = ipc::Options {
        tick_ms: args.tick_ms,
    };
    let domain_src = read(&args.domain)?;
    let problem_src = match &args.problem {
        Some(p) => Some((p, read(p)?)),
        None => None,
    };
    let fixture_name = stem(&args.domain);
    let mut fixture = ipc::import_domain(&domain_src, &fixture_name, &options)
        .map_err(|e| bad_pddl(&args.domain, e))?;
    let fixture_file = format!("{fixture_name}.ron");
    let mut scenario = match &problem_src {
        Some((path, src)) => Some((
            *path,
            ipc::import_problem(src, &stem(path), &fixture, &fixture_file)
                .map_err(|e| bad_pddl(path, e))?,
        )),
        None => None,
    };
    if let Some((path, imported)) = &scenario {
        fixture
            .set_facing(&imported.facing)
            .map_err(|e| bad_pddl(path, e))?;
    }
    // Nothing written unless the fixture validates: a tick of over ~12 ms
    // makes lanes longer than the limits the planner's times allow.
    if let Err(errors) = topology::PaperPath::build(&fixture.fixture) {
        let first = errors.0.first();
        return Err(CliError::flag(
            "--tick-ms",
            format!(
                "at {} ms per tick the imported fixture is invalid: {}: {}",
                args.tick_ms,
                first.map_or("", |e| e.path.as_str()),
                first.map_or("", |e| e.message.as_str())
            ),
        ));
    }
    // Nor unless the planner can time a route for every kind of sheet: a
    // tick far too short leaves lanes too short for any speed change.
    if let (Some((_, imported)), Ok(paper_path)) =
        (&scenario, topology::PaperPath::build(&fixture.fixture))
    {
        let loaded = scenario::LoadedScenario {
            scenario: imported.scenario.clone(),
            fixture: scenario::LoadedFixture {
                spec: fixture.fixture.clone(),
                paper_path,
                origin: fixture_file.clone(),
            },
        };
        if let Some((_, why)) = crate::plannable::unservable(&loaded).first() {
            return Err(CliError::flag(
                "--tick-ms",
                format!("at {} ms per tick, {why}", args.tick_ms),
            ));
        }
    }
    let created = create_dir(&args.output)?;
    if let Some((path, imported)) = &mut scenario {
        let at = |p: &Path| crate::pddl_plan::source_path(&args.output, p);
        imported.set_sources(&at(&args.domain), &at(path));
    }
    let encode = |path: &Path, text: Result<String, String>| {
        text.map_err(|message| CliError::Write {
            path: path.to_path_buf(),
            cause: std::io::Error::other(message),
        })
    };
    // The fixture and the scenario are written both or neither (nor the
    // folder, if this made it).
    let mut outputs = Outputs::new();
    let fixture_path = args.output.join(&fixture_file);
    outputs.add(
        &fixture_path,
        encode(&fixture_path, fixture.to_ron(&file_name(&args.domain)))?,
    );
    let scenario_path = match &scenario {
        Some((path, imported)) => {
            let to = args.output.join(format!("{}.ron", stem(path)));
            outputs.add(&to, encode(&to, imported.to_ron(&file_name(path)))?);
            Some(to)
        }
        None => None,
    };
    if let Err(err) = outputs.commit() {
        for dir in created {
            let _ = std::fs::remove_dir(dir);
        }
        return Err(err);
    }
    let f = &fixture.fixture;
    outln!(
        "wrote {} (fixture '{}' of domain '{}': {} modules, {} lanes; {} thing(s) not represented, see its header)",
        fixture_path.display(),
        f.name,
        fixture.domain,
        f.modules.len(),
        f.modules.iter().map(|m| m.lanes.len()).sum::<usize>(),
        fixture.notes.len()
    )?;
    if let (Some((_, imported)), Some(scenario_path)) = (scenario, scenario_path) {
        let s = &imported.scenario;
        outln!(
            "wrote {} (scenario '{}': {} sheet(s) in {} job(s), fixture {})",
            scenario_path.display(),
            s.name,
            s.jobs.iter().map(|j| j.sheets.count()).sum::<usize>(),
            s.jobs.len(),
            fixture_file
        )?;
    }
    Ok(())
}

/// Creates the output folder `dir` and any missing parents; the folders it
/// created, innermost first (to remove again should nothing be written).
fn create_dir(dir: &Path) -> Result<Vec<PathBuf>, CliError> {
    if std::fs::metadata(dir).is_ok_and(|m| !m.is_dir()) {
        return Err(CliError::Write {
            path: dir.to_path_buf(),
            cause: std::io::Error::new(
                std::io::ErrorKind::NotADirectory,
                "it is a file, not a directory (-o names the folder to write to)",
            ),
        });
    }
    let created: Vec<PathBuf> = dir
        .ancestors()
        .filter(|d| !d.as_os_str().is_empty())
        .take_while(|d| std::fs::symlink_metadata(d).is_err())
        .map(Path::to_path_buf)
        .collect();
    std::fs::create_dir_all(dir).map_err(|cause| CliError::Write {
        path: dir.to_path_buf(),
        cause,
    })?;
    Ok(created)
}
