//! The planner's targets of issue #4 on the 4-engine PARC fixture, side by
//! side in one run: steady-state throughput against the topology's bound
//! for long jobs (the mixed job of `scenarios/mixed-long.ron`, and the same
//! 240 sheets all mono duplex or all mono simplex), each on four engines and
//! on one (engines 2–4 failed), the four-to-one ratio, and planning time per
//! sheet (p50, p99, max; the max includes a cycled job's cycle search).
//! Also the mixed job's sheets in an order that does not repeat (each
//! block of 8 shuffled), planned sheet by sheet, and in a pattern of 16
//! (every other block's seventh sheet colour), which repeats only up to
//! inks and goes on a cycle of its covering pattern of 8. Also the mixed and duplex jobs turned over only on the return path (the
//! engines' inverting exits failed), the embedded default scenario
//! (three overlapping jobs), and 1 200 shuffled sheets released at once
//! (each sheet's fit looks back from its output-order bound, not from the
//! release that every planned sheet lies after).
//!
//! Every figure is what `paperpath plan --json` reports (this runs the
//! binary). Throughput is deterministic; planning times depend on the
//! machine, so compare them within one run.
//!
//! `cargo bench --bench plan_targets`.

use serde_json::Value;
use std::path::Path;
use std::process::Command;

const ONE_ENGINE: &str = r#"disturbances.failed_modules=["engine-2","engine-3","engine-4"]"#;

const RETURN_ONLY: &str = r#"disturbances.failed_modules=["engine-1-to-hw2","engine-2-to-hw2","engine-3-to-hw2","engine-4-to-hw2"]"#;

/// The job's sheets as a `--set` override (`None`: the scenario's own).
const MIXES: [(&str, Option<&str>); 3] = [
    ("mixed", None),
    (
        "mono duplex",
        Some("jobs[0].sheets=Uniform(count: 240, front: Mono, back: Mono)"),
    ),
    (
        "mono simplex",
        Some("jobs[0].sheets=Uniform(count: 240, front: Mono)"),
    ),
];

/// The mixed job's 8 kinds, as in `scenarios/mixed-long.ron`.
const KINDS: [&str; 8] = [
    "(front: Mono)",
    "(front: Colour)",
    "(front: Mono, back: Mono)",
    "(front: Colour, back: Mono)",
    "(front: Mono)",
    "(front: Colour, back: Colour)",
    "(front: Mono)",
    "(front: Mono, back: Colour)",
];

/// 240 sheets as a `--set` override: block `b` of 8 is `block(b)`.
fn sheets(block: impl Fn(usize) -> Vec<&'static str>) -> String {
    sheets_of(30, block)
}

/// `8 · blocks` sheets as a `--set` override: block `b` is `block(b)`.
fn sheets_of(blocks: usize, block: impl Fn(usize) -> Vec<&'static str>) -> String {
    let list: Vec<&str> = (0..blocks).flat_map(block).collect();
    format!("jobs[0].sheets=List([{}])", list.join(", "))
}

/// The mixed job with each block of 8 shuffled (a fixed xorshift stream):
/// the same sheets per block, no repeating pattern.
fn shuffled() -> String {
    shuffled_of(30)
}

/// [`shuffled`] with `n` blocks.
fn shuffled_of(n: usize) -> String {
    let mut x: u64 = 0x9e37_79b9_7f4a_7c15;
    let mut next = move || {
        x ^= x << 13;
        x ^= x >> 7;
        x ^= x << 17;
        x
    };
    let blocks: Vec<Vec<&str>> = (0..n)
        .map(|_| {
            let mut b = KINDS.to_vec();
            for i in (1..b.len()).rev() {
                b.swap(i, (next() % (i as u64 + 1)) as usize);
            }
            b
        })
        .collect();
    sheets_of(n, |k| blocks[k].clone())
}

/// The mixed job with the seventh sheet of every other block colour:
/// a pattern of 16.
fn pattern16() -> String {
    sheets(|k| {
        let mut b = KINDS.to_vec();
        if k % 2 == 1 {
            b[6] = "(front: Colour)";
        }
        b
    })
}

fn main() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let (shuffled, pattern16) = (shuffled(), pattern16());
    let mut mixes: Vec<(&str, Option<&str>)> = MIXES.to_vec();
    mixes.push(("mixed, shuffled", Some(&shuffled)));
    mixes.push(("mixed, pattern of 16", Some(&pattern16)));
    let long = root.join("scenarios/mixed-long.ron");
    println!(
        "{:<26} {:>7} {:>9} {:>9} {:>6} {:>16} {:>9} {:>9} {:>11}  busiest",
        "job", "engines", "ppm", "bound", "%", "cycle", "p50 µs", "p99 µs", "max µs"
    );
    for (name, sheets) in mixes {
        let mut ppm = [0.0; 2];
        for (k, engines) in [4, 1].into_iter().enumerate() {
            let mut sets: Vec<&str> = sheets.into_iter().collect();
            if engines == 1 {
                sets.push(ONE_ENGINE);
            }
            let Some(r) = plan(Some(&long), &sets) else {
                return;
            };
            ppm[k] = row(name, engines, &r);
        }
        println!(
            "{:<26} four engines / one: {:.2}×",
            "",
            ppm[0] / ppm[1].max(1e-9)
        );
    }
    // The same jobs turned over only on the return path: the engines'
    // inverting exits failed, which also takes one exit from each engine
    // (so not the fixture before them, where those exits were plain nips).
    for (name, sheets) in &MIXES[..2] {
        let mut sets: Vec<&str> = sheets.iter().copied().collect();
        sets.push(RETURN_ONLY);
        if let Some(r) = plan(Some(&long), &sets) {
            row(&format!("{name}, return only"), 4, &r);
        }
    }
    if let Some(r) = plan(None, &[]) {
        row("default scenario", 4, &r);
    }
    let at_once = shuffled_of(150);
    if let Some(r) = plan(Some(&long), &[&at_once, "jobs[0].release=At(t_ms: 0.0)"]) {
        row("shuffled 1200, at once", 4, &r);
    }
}

/// Runs `paperpath plan --json` on `scenario` (the embedded default when
/// `None`) with `sets`; prints why and gives `None` if it fails.
fn plan(scenario: Option<&Path>, sets: &[&str]) -> Option<Value> {
    let mut cmd = Command::new(env!("CARGO_BIN_EXE_paperpath"));
    cmd.arg("plan");
    if let Some(s) = scenario {
        cmd.arg(s);
    }
    cmd.arg("--json");
    for s in sets {
        cmd.args(["--set", s]);
    }
    let out = match cmd.output() {
        Ok(out) if out.status.success() => out,
        Ok(out) => {
            println!("plan failed: {}", String::from_utf8_lossy(&out.stderr));
            return None;
        }
        Err(e) => {
            println!("cannot run paperpath: {e}");
            return None;
        }
    };
    match serde_json::from_slice(&out.stdout) {
        Ok(v) => Some(v),
        Err(e) => {
            println!("plan --json printed no JSON: {e}");
            None
        }
    }
}

/// Prints one row and gives the throughput.
fn row(name: &str, engines: usize, r: &Value) -> f64 {
    let f = |v: &Value| v.as_f64().unwrap_or(f64::NAN);
    let (ppm, bound) = (f(&r["throughput_ppm"]), f(&r["throughput_bound_ppm"]));
    let t = &r["planning_time_us"];
    let cycle = r["cycles"]
        .as_array()
        .and_then(|c| c.first())
        .map_or("sheet by sheet".to_string(), |c| {
            format!("{} / {:.3} s", c["sheets"], f(&c["period_s"]))
        });
    let busiest = r["utilization"].as_array().map_or(String::new(), |u| {
        u.iter()
            .take(2)
            .map(|m| {
                format!(
                    "{} {:.0} %",
                    m["module"].as_str().unwrap_or("?"),
                    100.0 * f(&m["busy"])
                )
            })
            .collect::<Vec<_>>()
            .join(", ")
    });
    let checks = match (r["in_order"].as_bool(), r["violations"].as_u64()) {
        (Some(true), Some(0)) => "",
        _ => "  (NOT in order or violations!)",
    };
    println!(
        "{:<26} {:>7} {:>9.1} {:>9.1} {:>6.1} {:>16} {:>9.1} {:>9.1} {:>11.1}  {busiest}{checks}",
        name,
        engines,
        ppm,
        bound,
        100.0 * ppm / bound.max(1e-9),
        cycle,
        f(&t["p50"]),
        f(&t["p99"]),
        f(&t["max"]),
    );
    ppm
}
