//! End-to-end tests of `paperpath feasibility` and `paperpath regions`.

use std::path::PathBuf;
use std::process::{Command, Output};

fn paperpath(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_paperpath"))
        .args(args)
        .output()
        .expect("run paperpath")
}

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("paperpath-feas-{}-{name}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn write(dir: &std::path::Path, name: &str, text: &str) -> String {
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p.to_str().unwrap().to_string()
}

const PAIRS: &str = "t0,s0,v0,tf,sf,vf,a_max,v_max
0,0,0.25,0.18,0.10,1.0,10,
0,0,0.5,0.2,0.1,0.5,5,
0,0,0.5,0.2,0.15,0.5,10,2
0,0,1.0,0.1,0.01,1.0,50,
";

#[test]
fn csv_records_in_input_order() {
    let dir = scratch("csv");
    let input = write(&dir, "pairs.csv", PAIRS);
    let out = paperpath(&["feasibility", "--input", &input]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = String::from_utf8(out.stdout).unwrap();
    let rows: Vec<Vec<&str>> = text.lines().map(|l| l.split(',').collect()).collect();
    assert_eq!(
        rows[0],
        [
            "line",
            "toc_feasible",
            "t_toc",
            "caif_feasible",
            "t_on",
            "t_off",
            "forward_feasible"
        ]
    );
    assert_eq!(rows.len(), 5);
    // Fig. 5/9 pair: every law feasible.
    assert_eq!(
        (rows[1][1], rows[1][3], rows[1][6]),
        ("true", "true", "true")
    );
    // v0 = vf at exactly v0 Δt: CAIF feasible, no switch times.
    assert_eq!((rows[2][3], rows[2][4], rows[2][5]), ("true", "", ""));
    // 0.15 m in 0.2 s at 0.5 m/s both ends, 10 m/s²: x̃0 = (−0.05, 0) so
    // t_TOC = 2√(0.05/10) < 0.2; CAIF needs Δs = v0 Δt; forward ramps up and down.
    assert_eq!(
        (rows[3][1], rows[3][3], rows[3][6]),
        ("true", "false", "true")
    );
    let t_toc: f64 = rows[3][2].parse().unwrap();
    assert!((t_toc - 2.0 * 0.005f64.sqrt()).abs() < 1e-12);
    // 0.01 m in 0.1 s at 1 m/s, 50 m/s²: only TOC, by moving backwards
    // (forward needs at least D(0) = 2 · 1²/(2 · 50) = 0.02 m).
    assert_eq!(
        (rows[4][1], rows[4][3], rows[4][6]),
        ("true", "false", "false")
    );
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn jsonl_to_a_file() {
    let dir = scratch("jsonl");
    let input = write(&dir, "pairs.csv", PAIRS);
    let output = dir.join("out.jsonl");
    let out = paperpath(&[
        "feasibility",
        "--input",
        &input,
        "--format",
        "jsonl",
        "--output",
        output.to_str().unwrap(),
    ]);
    assert!(out.status.success());
    let text = std::fs::read_to_string(&output).unwrap();
    let records: Vec<serde_json::Value> = text
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
    assert_eq!(records.len(), 4);
    assert_eq!(records[0]["line"], 2);
    assert!(records[1]["t_on"].is_null());
    assert!(records[0]["t_on"].as_f64().unwrap() > 0.069);
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn malformed_rows_name_their_line() {
    let dir = scratch("bad");
    let cases = [
        (
            "too few cells",
            "t0,s0,v0,tf,sf,vf,a_max\n0,0,0,1,1,1,1\n0,0,0,1,1\n",
            ":3:",
        ),
        (
            "not a number",
            "t0,s0,v0,tf,sf,vf,a_max\n0,0,zero,1,1,1,1\n",
            ":2:",
        ),
        (
            "NaN",
            "t0,s0,v0,tf,sf,vf,a_max\n0,0,0,1,1,1,1\n0,0,0,1,NaN,1,1\n",
            ":3:",
        ),
        (
            "tf <= t0",
            "t0,s0,v0,tf,sf,vf,a_max\n1,0,0,1,1,1,1\n",
            ":2:",
        ),
        (
            "a_max <= 0",
            "t0,s0,v0,tf,sf,vf,a_max\n0,0,0,1,1,1,0\n",
            ":2:",
        ),
        ("missing column", "t0,s0,v0,tf,sf,vf\n0,0,0,1,1,1\n", ":1:"),
        (
            "duplicate column",
            "t0,s0,v0,tf,sf,vf,a_max,t0\n0,0,0,1,1,1,1,5\n",
            ":1:",
        ),
        ("empty", "", ":1:"),
    ];
    for (what, text, at) in cases {
        let input = write(&dir, "bad.csv", text);
        let output = dir.join("never.csv");
        let out = paperpath(&[
            "feasibility",
            "--input",
            &input,
            "-o",
            output.to_str().unwrap(),
        ]);
        assert_eq!(out.status.code(), Some(2), "{what}");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(err.contains(&format!("bad.csv{at}")), "{what}: {err}");
        assert!(!output.exists(), "{what}: no output file on error");
    }
    let out = paperpath(&["feasibility", "--input", "/nonexistent/pairs.csv"]);
    assert_eq!(out.status.code(), Some(2));
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn regions_svg() {
    let dir = scratch("regions");
    let svg = dir.join("r.svg");
    let out = paperpath(&[
        "regions",
        "--ds",
        "0.1",
        "--amax",
        "10",
        "--dt",
        "0.05,0.1,0.15",
        "-o",
        svg.to_str().unwrap(),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = std::fs::read_to_string(&svg).unwrap();
    assert!(text.trim_end().ends_with("</svg>"));
    for label in ["TOC", "CAIF", "forward", "m/s"] {
        assert!(text.contains(label), "legend/axes mention {label}");
    }
    let out = paperpath(&[
        "regions", "--ds", "0.1", "--amax", "10", "--dt", "0.05,-1", "-o", "x.svg",
    ]);
    assert_eq!(out.status.code(), Some(2));
    std::fs::remove_dir_all(&dir).ok();
}
