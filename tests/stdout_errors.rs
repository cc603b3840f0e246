//! A failure to write standard output fails the command (exit 1, a message
//! on stderr), except a closed pipe (`paperpath … | head`), which ends the
//! output quietly.

#[path = "support/fig5.rs"]
mod fig5;
use fig5::FIG5;
use std::process::{Command, Output, Stdio};

fn paperpath(args: &[&str]) -> Command {
    let mut cmd = Command::new(env!("CARGO_BIN_EXE_paperpath"));
    cmd.current_dir(env!("CARGO_MANIFEST_DIR")).args(args);
    cmd
}

/// `paperpath ARGS > /dev/full`; `None` (saying so) where there is no
/// /dev/full to write to.
fn to_dev_full(args: &[&str]) -> Option<Output> {
    let Ok(full) = std::fs::OpenOptions::new().write(true).open("/dev/full") else {
        eprintln!("skipping: no /dev/full");
        return None;
    };
    let out = paperpath(args)
        .stdout(Stdio::from(full))
        .stderr(Stdio::piped())
        .output()
        .expect("runs");
    Some(out)
}

fn assert_write_failure(args: &[&str]) {
    let Some(out) = to_dev_full(args) else { return };
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{args:?}: {err}");
    assert!(
        err.contains("cannot write to standard output") && err.contains("No space left"),
        "{args:?}: {err}"
    );
}

#[test]
fn check_to_a_full_device_fails() {
    assert_write_failure(&["check", "fixtures/one-module.ron", "--json"]);
    assert_write_failure(&["check", "fixtures/one-module.ron"]);
}

#[test]
fn plan_to_a_full_device_fails() {
    assert_write_failure(&["plan", "scenarios/line-simplex.ron", "--json"]);
    assert_write_failure(&["plan", "scenarios/line-simplex.ron"]);
}

#[test]
fn feasibility_and_transfer_to_a_full_device_fail() {
    let dir = std::env::temp_dir().join(format!("paperpath-stdout-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let pairs = dir.join("pairs.csv");
    std::fs::write(
        &pairs,
        "t0,s0,v0,tf,sf,vf,a_max\n0,0,0.25,0.18,0.10,1.0,10\n",
    )
    .unwrap();
    assert_write_failure(&["feasibility", "-i", pairs.to_str().unwrap()]);
    let mut args = vec!["transfer"];
    args.extend(FIG5);
    assert_write_failure(&args);
    args.push("--json");
    assert_write_failure(&args);
    std::fs::remove_dir_all(&dir).ok();
}

/// A reader that goes away (`| head -0`) is no error: exit 0, nothing on
/// stderr.
#[test]
fn a_closed_pipe_ends_the_output_quietly() {
    let mut child = paperpath(&["plan", "scenarios/mixed-long.ron", "--json"])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("runs");
    drop(child.stdout.take());
    let out = child.wait_with_output().expect("waits");
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(0), "{err}");
    assert!(err.is_empty(), "{err}");
}
