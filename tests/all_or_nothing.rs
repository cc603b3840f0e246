//! Commands with several output files write all of them or none: `plan
//! --svg --pddl-plan` (on an imported IPC scenario), `import-ipc` (fixture
//! and scenario) and `transfer --csv --svg`.
//!
//! The IPC tests need the PDDL (`$PAPERPATH_IPC_DIR`, else
//! `../shared/ipc2008-parcprinter-temporal`); without it they say so and pass.

#[path = "support/fig5.rs"]
mod fig5;
#[path = "support/ipc.rs"]
mod support;
use fig5::FIG5;
use support::ipc_dir;

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn paperpath(dir: &Path, args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_paperpath"))
        .current_dir(dir)
        .args(args)
        .output()
        .expect("run paperpath")
}

/// A fresh directory for one test's files.
fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("paperpath-aon-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("temp dir");
    dir
}

fn s(p: &Path) -> &str {
    p.to_str().expect("UTF-8 path")
}

/// stderr with miette's wrapping (its gutter and line breaks) undone.
fn flat(stderr: &[u8]) -> String {
    String::from_utf8_lossy(stderr)
        .replace('│', " ")
        .split_whitespace()
        .collect::<Vec<_>>()
        .join(" ")
}

/// The file names in `dir`, sorted (temporary files included).
fn listing(dir: &Path) -> Vec<String> {
    let mut names: Vec<String> = std::fs::read_dir(dir)
        .map(|d| {
            d.filter_map(Result::ok)
                .map(|e| e.file_name().to_string_lossy().into_owned())
                .collect()
        })
        .unwrap_or_default();
    names.sort();
    names
}

/// `import-ipc` of instance 15 (the 4-engine eTipp) into `out`.
fn import_15(ipc: &Path, dir: &Path, out: &Path) -> Output {
    paperpath(
        dir,
        &[
            "import-ipc",
            s(&ipc.join("etipp-4engine.pddl")),
            s(&ipc.join("instances/instance-15.pddl")),
            "-o",
            s(out),
        ],
    )
}

#[test]
fn import_writes_neither_file_when_one_cannot_be_written() {
    let Some(ipc) = ipc_dir() else { return };
    let dir = scratch("import");
    let out = dir.join("out");
    // The scenario's name is taken by a directory.
    std::fs::create_dir_all(out.join("instance-15.ron")).unwrap();
    let run = import_15(&ipc, &dir, &out);
    let err = flat(&run.stderr);
    assert_eq!(run.status.code(), Some(1), "{err}");
    assert!(
        err.contains("instance-15.ron") && err.contains("is a directory"),
        "{err}"
    );
    assert!(run.stdout.is_empty(), "it reported writing something");
    assert_eq!(listing(&out), ["instance-15.ron"], "files were left behind");
    // `-o` naming a file: said so, nothing written.
    let file = dir.join("a-file");
    std::fs::write(&file, "").unwrap();
    let run = import_15(&ipc, &dir, &file);
    let err = flat(&run.stderr);
    assert_eq!(run.status.code(), Some(1), "{err}");
    assert!(err.contains("not a directory"), "{err}");
    assert!(!err.contains("File exists"), "{err}");
    assert_eq!(listing(&dir), ["a-file", "out"]);
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn plan_writes_no_pddl_plan_when_its_chart_cannot_be_written() {
    let Some(ipc) = ipc_dir() else { return };
    let dir = scratch("plan");
    let out = dir.join("imported");
    let run = import_15(&ipc, &dir, &out);
    assert!(
        run.status.success(),
        "{}",
        String::from_utf8_lossy(&run.stderr)
    );
    let scenario = out.join("instance-15.ron");
    let run = paperpath(
        &dir,
        &[
            "plan",
            s(&scenario),
            "--svg",
            "no-such-dir/plan.svg",
            "--pddl-plan",
            "ok.plan",
        ],
    );
    let err = flat(&run.stderr);
    assert_eq!(run.status.code(), Some(1), "{err}");
    assert!(err.contains("no-such-dir/plan.svg"), "{err}");
    assert_eq!(listing(&dir), ["imported"], "files were left behind");
    let plan = |pddl: &str| {
        let args = [
            "plan",
            s(&scenario),
            "--svg",
            "plan.svg",
            "--pddl-plan",
            pddl,
        ];
        paperpath(&dir, &args)
    };
    // The other way round: the chart is not written either.
    let run = plan("no-such-dir/ok.plan");
    assert_eq!(run.status.code(), Some(1));
    assert_eq!(listing(&dir), ["imported"], "files were left behind");
    // Both writable: both written.
    let run = plan("ok.plan");
    assert!(
        run.status.success(),
        "{}",
        String::from_utf8_lossy(&run.stderr)
    );
    assert_eq!(listing(&dir), ["imported", "ok.plan", "plan.svg"]);
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn transfer_writes_no_csv_when_its_svg_cannot_be_written() {
    let dir = scratch("transfer");
    let mut args = vec!["transfer"];
    args.extend(FIG5);
    args.extend(["--csv", "t.csv", "--svg", "no-such-dir/t.svg"]);
    let run = paperpath(&dir, &args);
    let err = flat(&run.stderr);
    assert_eq!(run.status.code(), Some(1), "{err}");
    // The cause, once (not repeated as a miette cause below the message).
    assert_eq!(err.matches("No such file or directory").count(), 1, "{err}");
    assert!(listing(&dir).is_empty(), "files were left behind");
    // A directory where the CSV goes: refused before the SVG is written.
    std::fs::create_dir(dir.join("t.csv")).unwrap();
    args.pop();
    args.push("t.svg");
    let run = paperpath(&dir, &args);
    let err = flat(&run.stderr);
    assert_eq!(run.status.code(), Some(1), "{err}");
    assert!(err.contains("is a directory"), "{err}");
    assert_eq!(listing(&dir), ["t.csv"]);
    std::fs::remove_dir_all(&dir).ok();
}
