//! End-to-end import of the IPC-2008 PARC printer benchmark: the committed
//! `fixtures/ipc/*.ron` are what the importer writes (each domain with the
//! output `facing` its problems' `Sideup` goals set), they validate, every
//! problem's sheets, images and order come out as a plain reading of the
//! problem file says, every sheet has a route that prints its sides, and
//! `paperpath check` accepts every imported scenario.
//! `PAPERPATH_BLESS=1 cargo test --test ipc_import` rewrites the fixtures
//! instead of comparing.
//!
//! The PDDL lives outside the repository: `$PAPERPATH_IPC_DIR`, else
//! `../shared/ipc2008-parcprinter-temporal` next to the workspace; without
//! it the tests say so and pass.

#[path = "support/ipc.rs"]
mod support;
use support::{ipc_dir, machine_of};

use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::process::Command;
use topology::{Ink, Mark, ModuleKind, PaperPath, Route, RouteRequest, Side};

const MACHINES: [&str; 3] = ["upp", "etipp-4engine", "etipp-2engine"];

fn read(path: &Path) -> String {
    std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

fn committed(machine: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("fixtures/ipc")
        .join(format!("{machine}.ron"))
}

fn import(dir: &Path, machine: &str) -> ipc::FixtureImport {
    ipc::import_domain(
        &read(&dir.join(format!("{machine}.pddl"))),
        machine,
        &ipc::Options::default(),
    )
    .expect("the domain imports")
}

/// The machine's fixture as committed: the domain, with the output `facing`
/// that the `Sideup` goals of its instances require (they all agree).
fn machine_fixture(dir: &Path, machine: &str) -> ipc::FixtureImport {
    let mut fixture = import(dir, machine);
    for n in (1..=30).filter(|&n| machine_of(n) == machine) {
        let text = read(&dir.join(format!("instances/instance-{n}.pddl")));
        let s = ipc::import_problem(&text, "p", &fixture, "f.ron").expect("the problem imports");
        fixture.set_facing(&s.facing).expect("the instances agree");
    }
    fixture
}

#[test]
fn committed_fixtures_are_current_and_valid() {
    let Some(dir) = ipc_dir() else { return };
    let bless = std::env::var("PAPERPATH_BLESS").is_ok_and(|v| v == "1");
    let mut stale = Vec::new();
    for m in MACHINES {
        let imported = machine_fixture(&dir, m);
        topology::PaperPath::build(&imported.fixture).unwrap_or_else(|e| panic!("{m}: {e}"));
        let text = imported.to_ron(&format!("{m}.pddl")).expect("serialises");
        let path = committed(m);
        if bless {
            std::fs::create_dir_all(path.parent().unwrap()).unwrap();
            std::fs::write(&path, &text).unwrap();
        } else if std::fs::read_to_string(&path).ok().as_deref() != Some(text.as_str()) {
            stale.push(path.display().to_string());
        }
        scenario::load(&path, &[]).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    }
    assert!(
        stale.is_empty(),
        "stale (regenerate with PAPERPATH_BLESS=1 cargo test --test ipc_import): {stale:?}"
    );
}

/// Flat facts `(pred a b ...)` of a PDDL text, lowercased: enough for these
/// files, whose facts never nest except inside `and`/`not`.
fn facts(text: &str) -> Vec<Vec<String>> {
    let spaced = text
        .lines()
        .map(|l| l.split(';').next().unwrap_or(""))
        .collect::<Vec<_>>()
        .join("\n");
    let spaced = spaced
        .replace('(', " ( ")
        .replace(')', " ) ")
        .to_lowercase();
    let tokens: Vec<&str> = spaced.split_whitespace().collect();
    let mut out = Vec::new();
    for (i, t) in tokens.iter().enumerate() {
        if *t == "(" {
            let fact: Vec<String> = tokens[i + 1..]
                .iter()
                .take_while(|t| **t != "(" && **t != ")")
                .map(|t| t.to_string())
                .collect();
            if tokens.get(i + 1 + fact.len()) == Some(&")") && !fact.is_empty() {
                out.push(fact);
            }
        }
    }
    out
}

/// A sheet as the problem file states it: name, front and back colour.
type Expected = (String, Option<String>, Option<String>);

/// What the problem file says, read without the importer: the number of
/// sheets to print, the sheets in stacking order, and the goal tray.
fn plain_reading(text: &str) -> (usize, Vec<Expected>, String) {
    let lower = text.to_lowercase();
    let objects = &lower[lower.find("(:objects").unwrap()..];
    let objects = &objects[..objects.find(')').unwrap()];
    let tokens: Vec<&str> = objects.split_whitespace().skip(1).collect();
    let sheet_objects = tokens
        .iter()
        .position(|t| *t == "sheet_t")
        .map_or(0, |p| p - 1);
    let facts = facts(text);
    let of = |pred: &'static str| facts.iter().filter(move |f| f[0] == pred);
    let colour: HashMap<&str, &str> = of("imagecolor")
        .map(|f| (f[1].as_str(), f[2].as_str()))
        .collect();
    let prev: HashMap<&str, &str> = of("prevsheet")
        .map(|f| (f[1].as_str(), f[2].as_str()))
        .collect();
    let trays: Vec<&str> = of("stackedin").map(|f| f[2].as_str()).collect();
    let in_finisher: Vec<&str> = of("location")
        .filter(|f| f[2] == "some_finisher_tray")
        .map(|f| f[1].as_str())
        .collect();
    let mut order = Vec::new();
    let mut at = in_finisher[0];
    while let Some((s, _)) = prev.iter().find(|(_, p)| **p == at) {
        order.push(s.to_string());
        at = s;
    }
    let side = |s: &str, side: &str| {
        of("hasimage")
            .find(|f| f[1] == s && f[2] == side)
            .map(|f| colour[f[3].as_str()].to_string())
    };
    let sheets = order
        .iter()
        .map(|s| (s.clone(), side(s, "front"), side(s, "back")))
        .collect();
    assert!(
        trays.windows(2).all(|w| w[0] == w[1]),
        "one tray per problem"
    );
    (
        sheet_objects - in_finisher.len(),
        sheets,
        trays[0].to_string(),
    )
}

fn ink_name(ink: Ink) -> &'static str {
    match ink {
        Ink::Mono => "black",
        Ink::Colour => "color",
    }
}

/// Checks `route` without the route search: it runs from a feeder to
/// `output`'s tray; the sheet starts with the feeder's `presents` side
/// facing the engines and turns over on every inverting lane; each mark is
/// made, in order, by an engine lane that can print its ink while the
/// marked side faces it; the tray takes the final side. Returns how many
/// engine lanes the sheet crosses without a mark (in PDDL every engine
/// action prints).
fn check_route(
    spec: &topology::FixtureSpec,
    path: &PaperPath,
    route: &Route,
    marks: &[Mark],
    output: usize,
) -> Result<usize, String> {
    let lane_spec = |l: usize| {
        let lane = &path.lanes[l];
        (
            &spec.modules[lane.module],
            &spec.modules[lane.module].lanes[lane.index],
        )
    };
    let (first, _) = lane_spec(route.lanes[0]);
    let ModuleKind::Feeder { presents, .. } = first.kind else {
        return Err(format!("starts in {}, not a feeder", first.id));
    };
    let mut side = presents;
    let mut made = 0;
    let mut unmarked = 0;
    for (i, &l) in route.lanes.iter().enumerate() {
        let (module, lane) = lane_spec(l);
        let marked: Vec<&Mark> = route
            .marks
            .iter()
            .filter(|(at, _)| *at == i)
            .map(|(_, m)| m)
            .collect();
        match (&module.kind, marked.as_slice()) {
            (ModuleKind::MarkingEngine { ink, .. }, [m]) => {
                if **m != marks[made] || m.side != side || !ink.can_print(m.ink) {
                    return Err(format!(
                        "lane {i} ({}) marks {m:?} with {side:?} facing it, ink {ink:?}; wanted {:?}",
                        module.id, marks[made]
                    ));
                }
                made += 1;
            }
            (ModuleKind::MarkingEngine { .. }, []) => unmarked += 1,
            (_, []) => {}
            _ => return Err(format!("lane {i} ({}) cannot mark {marked:?}", module.id)),
        }
        if lane.inverts || matches!(module.kind, ModuleKind::Inverter { .. }) {
            side = side.flip();
        }
    }
    let (last, lane) = lane_spec(*route.lanes.last().unwrap());
    match last.kind {
        ModuleKind::Output { facing, .. }
            if lane.to.is_none() && path.module(&last.id) == Some(output) =>
        {
            if facing.is_some_and(|f| f != side) {
                return Err(format!(
                    "stacked {side:?} up in {}, which wants {facing:?}",
                    last.id
                ));
            }
        }
        _ => {
            return Err(format!(
                "ends in {}, not the tray of the job's output",
                last.id
            ));
        }
    }
    if made != marks.len() {
        return Err(format!("{made} of {} marks made", marks.len()));
    }
    Ok(unmarked)
}

#[test]
fn every_instance_imports_with_its_sheets_images_and_order() {
    let Some(dir) = ipc_dir() else { return };
    let fixtures: HashMap<&str, ipc::FixtureImport> = MACHINES
        .iter()
        .map(|m| (*m, machine_fixture(&dir, m)))
        .collect();
    let paths: HashMap<&str, PaperPath> = fixtures
        .iter()
        .map(|(m, f)| (*m, PaperPath::build(&f.fixture).unwrap()))
        .collect();
    let (mut routed, mut duplex, mut unmarked) = (0, 0, Vec::new());
    for n in 1..=30 {
        let file = dir.join(format!("instances/instance-{n}.pddl"));
        let text = read(&file);
        let machine = machine_of(n);
        let fixture = &fixtures[machine];
        let name = format!("instance-{n}");
        let imported = ipc::import_problem(&text, &name, fixture, &format!("{machine}.ron"))
            .unwrap_or_else(|e| panic!("{name}: {e}"));
        let s = &imported.scenario;
        let (count, expected, tray) = plain_reading(&text);
        assert_eq!(s.jobs.len(), 1, "{name}: one Prevsheet chain");
        let job = &s.jobs[0];
        let sheets = job.sheets.expand();
        assert_eq!(sheets.len(), count, "{name}: sheet objects less the dummy");
        assert_eq!(
            sheets.len(),
            expected.len(),
            "{name}: sheets on the Prevsheet chain"
        );
        for (i, (sheet, (id, front, back))) in sheets.iter().zip(&expected).enumerate() {
            assert_eq!(
                Some(ink_name(sheet.front).to_string()),
                *front,
                "{name}: {id} (position {i}) front"
            );
            assert_eq!(
                sheet.back.map(|b| ink_name(b).to_string()),
                *back,
                "{name}: {id} (position {i}) back"
            );
        }
        let output = job.output.as_deref().expect("a goal tray");
        assert!(
            fixture
                .trays
                .iter()
                .any(|(t, m)| t.eq_ignore_ascii_case(&tray) && m == output),
            "{name}: tray {tray} → {output}"
        );
        // Every sheet wants Front up (`Sideup` goals): that is the output's facing.
        assert_eq!(
            imported.facing,
            vec![(output.to_string(), Side::Front)],
            "{name}"
        );
        assert!(
            imported.notes.iter().all(|n| !n.contains("Sideup")),
            "{name}"
        );
        let origin = s.ipc.as_ref().unwrap();
        assert_eq!(
            (origin.problem.as_str(), origin.tick_ms),
            ("PrintJob", ipc::DEFAULT_TICK_MS)
        );
        assert_eq!(
            s.fixture,
            scenario::FixtureRef::Path(format!("{machine}.ron"))
        );
        // Every sheet, simplex and duplex, has a route on its machine that
        // prints PDDL's Front image on our Front and its Back on our Back.
        let path = &paths[machine];
        let out = path.module(output).expect("the output is a module");
        for (i, sheet) in sheets.iter().enumerate() {
            let mut marks = vec![Mark {
                side: Side::Front,
                ink: sheet.front,
            }];
            marks.extend(sheet.back.map(|ink| Mark {
                side: Side::Back,
                ink,
            }));
            let request = RouteRequest {
                feeder: None,
                output: Some(out),
                marks: marks.clone(),
                ..RouteRequest::default()
            };
            let route = path
                .fastest_route(&request)
                .unwrap_or_else(|| panic!("{name}: no route for sheet {i} {sheet:?}"));
            let skipped = check_route(&fixture.fixture, path, &route, &marks, out)
                .unwrap_or_else(|e| panic!("{name}: sheet {i} {sheet:?}: {e}"));
            if skipped > 0 {
                unmarked.push(format!("{name} sheet {i}"));
            }
            routed += 1;
            duplex += usize::from(sheet.back.is_some());
        }
        // Domain copies next to the instances, if any, are one of the machines.
        let copy = dir.join(format!("instances/domain-{n}.pddl"));
        if copy.is_file() {
            let text = read(&copy);
            let same = MACHINES.iter().any(|m| {
                ipc::import_domain(&text, m, &ipc::Options::default())
                    .is_ok_and(|f| f.fixture == import(&dir, m).fixture)
            });
            assert!(same, "{} is none of the three machines", copy.display());
        }
    }
    assert_eq!(
        duplex, 8,
        "duplex sheets: instances 15, 19 (2), 20, 25, 29 (2), 30"
    );
    eprintln!("{routed} sheets routed ({duplex} duplex)");
    assert!(
        unmarked.is_empty(),
        "fastest routes crossing an engine without printing (no PDDL plan does): {unmarked:?}"
    );
}

#[test]
fn check_accepts_every_imported_scenario() {
    let Some(dir) = ipc_dir() else { return };
    let out = std::env::temp_dir().join(format!("paperpath-ipc-check-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&out);
    let expected: HashMap<&str, String> = MACHINES
        .iter()
        .map(|m| {
            let text = machine_fixture(&dir, m).to_ron(&format!("{m}.pddl"));
            (*m, text.unwrap())
        })
        .collect();
    for n in 1..=30 {
        let machine = machine_of(n);
        let to = out.join(machine);
        let run = Command::new(env!("CARGO_BIN_EXE_paperpath"))
            .arg("import-ipc")
            .arg(dir.join(format!("{machine}.pddl")))
            .arg(dir.join(format!("instances/instance-{n}.pddl")))
            .arg("-o")
            .arg(&to)
            .output()
            .expect("runs");
        assert!(
            run.status.success(),
            "instance-{n}: {}",
            String::from_utf8_lossy(&run.stderr)
        );
        // With any one of its problems, the machine's fixture is the committed one.
        assert!(
            read(&to.join(format!("{machine}.ron"))) == expected[machine],
            "instance-{n}: {machine}.ron is not the committed fixture"
        );
        let scenario = to.join(format!("instance-{n}.ron"));
        let stdout = String::from_utf8_lossy(&run.stdout);
        assert!(stdout.contains(&format!("instance-{n}.ron")), "{stdout}");
        let text = read(&dir.join(format!("instances/instance-{n}.pddl")));
        let fixture = import(&dir, machine);
        let name = format!("instance-{n}");
        let mut imported =
            ipc::import_problem(&text, &name, &fixture, &format!("{machine}.ron")).unwrap();
        // It records where its PDDL files are, relative to the scenario.
        let ron = read(&scenario);
        let source = |key: &str| {
            let line = ron.lines().find(|l| l.trim_start().starts_with(key));
            let value = line.and_then(|l| l.split('"').nth(1)).unwrap_or_default();
            value.to_string()
        };
        let (domain_file, problem_file) = (source("domain_file:"), source("problem_file:"));
        let same = |recorded: &str, file: PathBuf| {
            to.join(recorded).canonicalize().ok() == file.canonicalize().ok()
        };
        assert!(
            same(&domain_file, dir.join(format!("{machine}.pddl"))),
            "{name}: domain_file {domain_file:?}"
        );
        assert!(
            same(&problem_file, dir.join(format!("instances/{name}.pddl"))),
            "{name}: problem_file {problem_file:?}"
        );
        imported.set_sources(&domain_file, &problem_file);
        let written = imported.to_ron(&format!("{name}.pddl")).unwrap();
        assert!(ron == written, "{name}.ron is not what the importer writes");
        let run = Command::new(env!("CARGO_BIN_EXE_paperpath"))
            .arg("check")
            .arg(&scenario)
            .output()
            .expect("runs");
        assert!(
            run.status.success(),
            "paperpath check {}: {}{}",
            scenario.display(),
            String::from_utf8_lossy(&run.stdout),
            String::from_utf8_lossy(&run.stderr)
        );
    }
    let _ = std::fs::remove_dir_all(&out);
}

#[test]
fn the_binary_rejects_bad_pddl() {
    let out = std::env::temp_dir().join(format!("paperpath-ipc-import-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&out);
    std::fs::create_dir_all(&out).unwrap();
    // Bad PDDL: exit 2, naming file and line; nothing written.
    let broken = out.join("broken.pddl");
    std::fs::write(
        &broken,
        "(define (domain d)\n  (:durative-action a\n    :parameters ()\n",
    )
    .unwrap();
    let run = Command::new(env!("CARGO_BIN_EXE_paperpath"))
        .arg("import-ipc")
        .arg(&broken)
        .arg("-o")
        .arg(out.join("bad"))
        .output()
        .unwrap();
    assert_eq!(run.status.code(), Some(2));
    let stderr = String::from_utf8_lossy(&run.stderr);
    assert!(stderr.contains("broken.pddl:2"), "{stderr}");
    assert!(!out.join("bad/broken.ron").exists());
    let run = Command::new(env!("CARGO_BIN_EXE_paperpath"))
        .arg("import-ipc")
        .arg(out.join("missing.pddl"))
        .arg("-o")
        .arg(&out)
        .output()
        .unwrap();
    assert_eq!(run.status.code(), Some(2));
    let _ = std::fs::remove_dir_all(&out);
}

/// Runs `import-ipc` with `--tick-ms tick` on the 4-engine machine (and
/// `problem`, if given): it must be refused at `--tick-ms` with `words` in
/// the message, writing nothing.
fn tick_refused(dir: &Path, tick: &str, problem: Option<&str>, words: &str) {
    let out =
        std::env::temp_dir().join(format!("paperpath-ipc-tick-{tick}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&out);
    let mut cmd = Command::new(env!("CARGO_BIN_EXE_paperpath"));
    cmd.args(["import-ipc", "--tick-ms", tick])
        .arg(dir.join("etipp-4engine.pddl"));
    if let Some(p) = problem {
        cmd.arg(dir.join(p));
    }
    let run = cmd.arg("-o").arg(&out).output().unwrap();
    assert_eq!(run.status.code(), Some(2), "--tick-ms {tick}");
    let stderr = String::from_utf8_lossy(&run.stderr);
    assert!(
        stderr.contains("--tick-ms") && stderr.contains(words),
        "{stderr}"
    );
    assert!(!out.exists(), "the import wrote files");
}

/// A tick so long that the imported lanes pass the fixture limits (over a
/// kilometre) is refused before anything is written.
#[test]
fn a_tick_too_long_for_the_fixture_limits_writes_nothing() {
    let Some(dir) = ipc_dir() else { return };
    tick_refused(&dir, "13", None, "at most");
}

/// A tick far too short leaves lanes too short for any speed change: the
/// import refuses it at `--tick-ms` before writing anything (`check` passed
/// such a scenario, and `plan` then refused it without a location).
#[test]
fn a_tick_too_short_for_the_planner_to_time_a_route_writes_nothing() {
    let Some(dir) = ipc_dir() else { return };
    tick_refused(
        &dir,
        "0.0001",
        Some("instances/instance-15.pddl"),
        "can time no route",
    );
}
