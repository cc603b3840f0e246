//! An imported machine's plans from an external planner are verified by the
//! domain's rules, as the built-in planner's are: the built-in planner's own
//! plan of instance 25, replayed through `tests/support/replay_planner.py`,
//! passes (it failed the fixture's nip rules before, though VAL accepts it).
//! Needs the IPC-2008 PDDL (see `tests/ipc_import.rs`) and python3; without
//! either the test says so and passes.

#[path = "support/ipc.rs"]
mod support;
use std::process::Command;
use support::{ipc_dir, machine_of};

fn python() -> bool {
    Command::new("python3")
        .arg("--version")
        .output()
        .is_ok_and(|o| o.status.success())
}

#[test]
fn a_replayed_plan_of_an_imported_machine_verifies_as_the_built_in_one() {
    let Some(dir) = ipc_dir() else { return };
    if !python() {
        eprintln!("skipped: python3 is not installed");
        return;
    }
    let bin = env!("CARGO_BIN_EXE_paperpath");
    let out = std::env::temp_dir().join(format!("paperpath-ipc-ext-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&out);
    let imported = Command::new(bin)
        .arg("import-ipc")
        .arg(dir.join(format!("{}.pddl", machine_of(25))))
        .arg(dir.join("instances/instance-25.pddl"))
        .arg("-o")
        .arg(&out)
        .output()
        .expect("import runs");
    assert!(imported.status.success(), "{imported:?}");
    let scenario = out.join("instance-25.ron");
    let built_in = Command::new(bin)
        .arg("plan")
        .arg(&scenario)
        .arg("--json")
        .output()
        .expect("plan runs");
    assert!(built_in.status.success(), "{built_in:?}");
    let plan_json = out.join("plan.json");
    std::fs::write(&plan_json, &built_in.stdout).expect("write plan");
    let replay =
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/support/replay_planner.py");
    let planner = format!("python3 '{}' '{}'", replay.display(), plan_json.display());
    let replayed = Command::new(bin)
        .arg("plan")
        .arg(&scenario)
        .args(["--json", "--planner", &planner])
        .output()
        .expect("plan runs");
    let stderr = String::from_utf8_lossy(&replayed.stderr);
    assert!(replayed.status.success(), "{stderr}");
    let report: serde_json::Value =
        serde_json::from_slice(&replayed.stdout).expect("the report is JSON");
    assert_eq!(report["violations"], 0);
    assert_eq!(report["sheets"], 5);
    std::fs::remove_dir_all(&out).ok();
}
