//! End-to-end tests of `paperpath transfer`.

use std::process::{Command, Output};

fn paperpath(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_paperpath"))
        .args(args)
        .output()
        .expect("run paperpath")
}

fn json(args: &[&str]) -> serde_json::Value {
    let out = paperpath(args);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).expect("stdout is one JSON object")
}

#[path = "support/fig5.rs"]
mod fig5;
use fig5::FIG5;

#[test]
fn fig9_caif_at_10khz_has_no_sign_change() {
    let mut args = vec!["transfer"];
    args.extend(FIG5);
    args.extend(["--law", "caif", "--json"]);
    let v = json(&args);
    assert_eq!(v["law"], "caif");
    assert_eq!(v["feasible"], true);
    assert_eq!(v["caif"]["feasible"], true);
    assert_eq!(v["forward"]["feasible"], true);
    let sim = &v["simulated"];
    assert_eq!(sim["rate_hz"], 10000.0);
    assert_eq!(sim["accel_sign_changes"], 0);
    assert!(sim["min_speed"].as_f64().unwrap() >= 0.25 - 1e-12);
    assert!(sim["final_error"]["s"].as_f64().unwrap().abs() < 1e-9);
    assert!(sim["final_error"]["v"].as_f64().unwrap().abs() < 1e-9);
    // Switch times of eq. (10): t'_0 = t0 + (vf Δt − Δs − δ)/Δv.
    let delta = 0.75f64 * 0.75 / 20.0;
    let t_on = (1.0 * 0.18 - 0.10 - delta) / 0.75;
    assert!((v["caif"]["t_on"].as_f64().unwrap() - t_on).abs() < 1e-12);
    assert!((v["caif"]["t_off"].as_f64().unwrap() - (t_on + 0.075)).abs() < 1e-12);
}

#[test]
fn fig5_toc_moves_backwards_and_bang_bang_chatters() {
    let mut args = vec!["transfer"];
    args.extend(FIG5);
    args.extend(["--law", "toc", "--json"]);
    let v = json(&args);
    // x̃(t0) = (0.08, −0.75): σ > 0, t_TOC = (−0.75 + 2√(0.8 + 0.28125))/10.
    let t_toc = (-0.75 + 2.0 * (0.8f64 + 0.28125).sqrt()) / 10.0;
    assert!((v["t_toc"].as_f64().unwrap() - t_toc).abs() < 1e-12);
    assert_eq!(v["toc"]["backward"], true);
    assert!(v["simulated"]["min_speed"].as_f64().unwrap() < 0.0);
    args.extend(["--feedback", "bang-bang"]);
    let naive = json(&args);
    assert!(naive["simulated"]["chatter_flips"].as_u64().unwrap() > 10);
}

#[test]
fn caif_switch_times_are_null_for_equal_speeds() {
    let v = json(&[
        "transfer",
        "--from",
        "0,0,0.5",
        "--to",
        "0.2,0.1,0.5",
        "--amax",
        "5",
        "--json",
    ]);
    assert!(v["caif"]["t_on"].is_null() && v["caif"]["t_off"].is_null());
    assert_eq!(v["caif"]["feasible"], true);
}

#[test]
fn csv_and_svg_outputs() {
    let dir = std::env::temp_dir().join(format!("paperpath-transfer-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let csv = dir.join("t.csv");
    let svg = dir.join("t.svg");
    let mut args = vec!["transfer"];
    args.extend(FIG5);
    let (csv_s, svg_s) = (csv.to_str().unwrap(), svg.to_str().unwrap());
    args.extend(["--law", "caif", "--csv", csv_s, "--svg", svg_s]);
    let out = paperpath(&args);
    assert!(out.status.success());
    let text = std::fs::read_to_string(&csv).unwrap();
    let mut lines = text.lines();
    assert_eq!(lines.next(), Some("t,s,v,u,s_ref,v_ref,mode"));
    let rows: Vec<Vec<&str>> = lines.map(|l| l.split(',').collect()).collect();
    assert_eq!(
        rows.len(),
        1801,
        "1800 samples at 10 kHz plus the one at tf"
    );
    assert!(rows.iter().all(|r| r.len() == 7));
    assert_eq!(rows[0][6], "caif-hold");
    assert_eq!(rows[1800][6], "caif-track");
    let last_s: f64 = rows[1800][1].parse().unwrap();
    assert!((last_s - 0.10).abs() < 1e-9);
    let picture = std::fs::read_to_string(&svg).unwrap();
    assert!(picture.starts_with("<svg") || picture.starts_with("<?xml"));
    assert!(picture.trim_end().ends_with("</svg>"));
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn bad_flags_exit_2_with_a_message() {
    let cases: [&[&str]; 7] = [
        &["transfer", "--from", "0,0", "--to", "1,1,1", "--amax", "1"],
        &[
            "transfer", "--from", "0,0,x", "--to", "1,1,1", "--amax", "1",
        ],
        &[
            "transfer", "--from", "0,0,NaN", "--to", "1,1,1", "--amax", "1",
        ],
        &[
            "transfer", "--from", "1,0,0", "--to", "1,1,1", "--amax", "1",
        ],
        &[
            "transfer", "--from", "0,0,0", "--to", "1,1,1", "--amax", "0",
        ],
        &[
            "transfer", "--from", "0,0,0", "--to", "1,1,1", "--amax", "-3",
        ],
        &[
            "transfer", "--from", "0,0,0", "--to", "1,1,1", "--amax", "1", "--law", "fast",
        ],
    ];
    for args in cases {
        let out = paperpath(args);
        assert_eq!(out.status.code(), Some(2), "{args:?}");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(
            !err.is_empty() && !err.contains("panicked"),
            "{args:?}: {err}"
        );
        assert!(out.stdout.is_empty());
    }
    let out = paperpath(&[
        "transfer", "--from", "1,0,0", "--to", "1,1,1", "--amax", "1",
    ]);
    assert!(String::from_utf8_lossy(&out.stderr).contains("tf must be greater than t0"));
}

#[test]
fn help_and_version() {
    let out = paperpath(&["--help"]);
    assert!(out.status.success());
    let help = String::from_utf8_lossy(&out.stdout);
    for cmd in ["transfer", "feasibility", "regions"] {
        assert!(help.contains(cmd), "{help}");
    }
    let out = paperpath(&["--version"]);
    assert!(String::from_utf8_lossy(&out.stdout).starts_with("paperpath "));
}
