//! `paperpath feasibility`: batch-check waypoint pairs from a CSV file.

use crate::assess::Assessment;
use crate::cli::{FeasibilityArgs, PairFormat, parse_number};
use crate::error::CliError;
use crate::output::{num, write_atomic};
use control::{Law, Limits, Transfer, Waypoint};
use serde::Serialize;
use std::fmt::Write as _;
use std::path::Path;

const REQUIRED: [&str; 7] = ["t0", "s0", "v0", "tf", "sf", "vf", "a_max"];

/// One input row, parsed.
struct Pair {
    transfer: Transfer,
    limits: Limits,
}

/// One output record.
#[derive(Serialize)]
struct Record {
    line: usize,
    toc_feasible: bool,
    t_toc: f64,
    caif_feasible: bool,
    t_on: Option<f64>,
    t_off: Option<f64>,
    forward_feasible: bool,
}

/// Runs the subcommand.
pub fn run(args: &FeasibilityArgs) -> Result<(), CliError> {
    let text = std::fs::read_to_string(&args.input).map_err(|cause| CliError::Read {
        path: args.input.clone(),
        cause,
    })?;
    let pairs = parse(&args.input, &text)?;
    let records: Vec<Record> = pairs.iter().map(|(line, p)| record(*line, p)).collect();
    let body = match args.format {
        PairFormat::Csv => to_csv(&records),
        PairFormat::Jsonl => to_jsonl(&records),
    };
    match &args.output {
        Some(path) => write_atomic(path, body.as_bytes()),
        None => out!("{body}"),
    }
}

fn record(line: usize, p: &Pair) -> Record {
    let a = Assessment::new(p.transfer, p.limits);
    let (t_on, t_off) = a.switch_times();
    Record {
        line,
        toc_feasible: a.feasible(Law::Toc),
        t_toc: a.toc.t_toc,
        caif_feasible: a.feasible(Law::Caif),
        t_on,
        t_off,
        forward_feasible: a.feasible(Law::Forward),
    }
}

fn to_csv(records: &[Record]) -> String {
    let mut out =
        String::from("line,toc_feasible,t_toc,caif_feasible,t_on,t_off,forward_feasible\n");
    for r in records {
        let _ = writeln!(
            out,
            "{},{},{},{},{},{},{}",
            r.line,
            r.toc_feasible,
            r.t_toc,
            r.caif_feasible,
            num(r.t_on),
            num(r.t_off),
            r.forward_feasible
        );
    }
    out
}

fn to_jsonl(records: &[Record]) -> String {
    let mut out = String::new();
    for r in records {
        out.push_str(&serde_json::to_string(r).unwrap_or_default());
        out.push('\n');
    }
    out
}

/// Parses the whole file; the first malformed row is an error naming its line.
fn parse(path: &Path, text: &str) -> Result<Vec<(usize, Pair)>, CliError> {
    let bad = |line: usize, message: String| CliError::BadRow {
        path: path.to_path_buf(),
        line,
        message,
    };
    let mut lines = text
        .lines()
        .enumerate()
        .map(|(i, l)| (i + 1, l.trim()))
        .filter(|(_, l)| !l.is_empty() && !l.starts_with('#'));
    let (header_line, header) = lines.next().ok_or_else(|| {
        bad(
            1,
            "empty file: expected a header row t0,s0,v0,tf,sf,vf,a_max".into(),
        )
    })?;
    let columns = Columns::from_header(header).map_err(|m| bad(header_line, m))?;
    lines
        .map(|(line, row)| {
            columns
                .pair(row)
                .map(|p| (line, p))
                .map_err(|m| bad(line, m))
        })
        .collect()
}

/// Where each named column sits in a row.
struct Columns {
    index: [usize; 7],
    v_max: Option<usize>,
    width: usize,
}

impl Columns {
    fn from_header(header: &str) -> Result<Self, String> {
        let names: Vec<&str> = header.split(',').map(str::trim).collect();
        let find = |want: &str| names.iter().position(|n| *n == want);
        let mut index = [0; 7];
        for (slot, want) in index.iter_mut().zip(REQUIRED) {
            *slot = find(want).ok_or_else(|| {
                format!("header lacks column '{want}' (need {})", REQUIRED.join(","))
            })?;
        }
        for (i, n) in names.iter().enumerate() {
            if !REQUIRED.contains(n) && *n != "v_max" {
                return Err(format!("unknown column '{n}' in header"));
            }
            if names[..i].contains(n) {
                return Err(format!("column '{n}' appears twice in the header"));
            }
        }
        Ok(Columns {
            index,
            v_max: find("v_max"),
            width: names.len(),
        })
    }

    fn pair(&self, row: &str) -> Result<Pair, String> {
        let cells: Vec<&str> = row.split(',').map(str::trim).collect();
        if cells.len() != self.width {
            return Err(format!(
                "expected {} cells as in the header, found {}",
                self.width,
                cells.len()
            ));
        }
        let mut x = [0.0; 7];
        for (k, (&i, name)) in self.index.iter().zip(REQUIRED).enumerate() {
            x[k] = parse_number(cells[i]).map_err(|m| format!("column {name}: {m}"))?;
        }
        let v_max = match self.v_max.map(|i| cells[i]) {
            None | Some("") => None,
            Some(cell) => Some(parse_number(cell).map_err(|m| format!("column v_max: {m}"))?),
        };
        let transfer = Transfer::new(
            Waypoint::new(x[0], x[1], x[2]),
            Waypoint::new(x[3], x[4], x[5]),
        )
        .map_err(|e| e.to_string())?;
        let limits = Limits::new(x[6], v_max).map_err(|e| e.to_string())?;
        Ok(Pair { transfer, limits })
    }
}
