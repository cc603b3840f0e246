//! Scenario validation against its fixture: ids, sizes, releases, and that
//! every kind of sheet has a route through the printer.

use crate::spec::{Job, Release, Scenario};
use topology::{Ink, Mark, ModuleKind, PaperPath, RouteRequest};

/// `(field path, message)` for every problem found.
pub fn check(scenario: &Scenario, path: &PaperPath) -> Vec<(String, String)> {
    let mut errors = Vec::new();
    let c = &scenario.control;
    if !(c.sample_rate_hz.is_finite() && c.sample_rate_hz > 0.0) {
        errors.push((
            "control.sample_rate_hz".into(),
            format!("must be a finite number > 0, got {}", c.sample_rate_hz),
        ));
    }
    let d = &scenario.disturbances;
    for (field, p) in [
        ("slip_probability", d.slip_probability),
        ("jam_probability", d.jam_probability),
    ] {
        if !(0.0..=1.0).contains(&p) {
            errors.push((
                format!("disturbances.{field}"),
                format!("a probability must be in [0, 1], got {p}"),
            ));
        }
    }
    if !(d.accel_noise_mps2.is_finite() && d.accel_noise_mps2 >= 0.0) {
        errors.push((
            "disturbances.accel_noise_mps2".into(),
            format!("must be ≥ 0, got {}", d.accel_noise_mps2),
        ));
    }
    let (lo, hi) = d.can_latency_us;
    if !(lo.is_finite() && hi.is_finite() && 0.0 <= lo && lo <= hi) {
        errors.push((
            "disturbances.can_latency_us".into(),
            format!("needs 0 ≤ min ≤ max, got ({lo}, {hi})"),
        ));
    }
    for (i, m) in d.failed_modules.iter().enumerate() {
        if path.module(m).is_none() {
            errors.push((
                format!("disturbances.failed_modules[{i}]"),
                format!("no module '{m}' in fixture '{}'", path.name),
            ));
        }
    }
    check_planner(&scenario.planner, &mut errors);
    // Routes must avoid the failed modules (unknown ids are reported above).
    let failed: Vec<usize> = d
        .failed_modules
        .iter()
        .filter_map(|m| path.module(m))
        .collect();
    let mut seen = std::collections::HashMap::new();
    for (j, job) in scenario.jobs.iter().enumerate() {
        if let Some(first) = seen.insert(job.id.as_str(), j) {
            seen.insert(job.id.as_str(), first);
            errors.push((
                format!("jobs[{j}].id"),
                format!("duplicate job id '{}' (first at jobs[{first}])", job.id),
            ));
        }
        check_job(j, job, path, &failed, &mut errors);
    }
    if scenario.jobs.is_empty() {
        errors.push(("jobs".into(), "a scenario needs at least one job".into()));
    }
    errors
}

/// Latest release time accepted, ms (about 31 years): beyond it the
/// planner's integer nanoseconds would overflow.
const MAX_RELEASE_MS: f64 = 1e12;

/// Largest gap between sheets accepted, mm: a metre, several sheet lengths
/// (more is a unit mistake, and would overflow the planner's times).
const MAX_GAP_MM: f64 = 1000.0;

/// Longest planning deadline accepted, µs (1000 s; 0 means none).
const MAX_DEADLINE_US: u64 = 1_000_000_000;

/// Most sheets accepted in one job (each is planned and kept in memory).
const MAX_SHEETS: usize = 1_000_000;

fn check_planner(p: &crate::spec::PlannerSection, errors: &mut Vec<(String, String)>) {
    if !(p.min_gap_mm.is_finite() && (0.0..=MAX_GAP_MM).contains(&p.min_gap_mm)) {
        errors.push((
            "planner.min_gap_mm".into(),
            format!("must be in [0, {MAX_GAP_MM}] mm, got {}", p.min_gap_mm),
        ));
    }
    if p.deadline_us > MAX_DEADLINE_US {
        errors.push((
            "planner.deadline_us".into(),
            format!(
                "at most {MAX_DEADLINE_US} µs (1000 s; 0: no deadline), got {}",
                p.deadline_us
            ),
        ));
    }
}

fn check_job(
    j: usize,
    job: &Job,
    path: &PaperPath,
    failed: &[usize],
    errors: &mut Vec<(String, String)>,
) {
    let at = |f: &str| format!("jobs[{j}].{f}");
    if path.sheet_size(&job.sheet_size).is_none() {
        let known: Vec<&str> = path.sheet_sizes.iter().map(|s| s.name.as_str()).collect();
        errors.push((
            at("sheet_size"),
            format!(
                "unknown sheet size '{}' (the fixture has {})",
                job.sheet_size,
                known.join(", ")
            ),
        ));
    }
    let n = job.sheets.count();
    if n == 0 {
        errors.push((at("sheets"), "a job needs at least one sheet".into()));
    }
    if n > MAX_SHEETS {
        errors.push((
            at("sheets"),
            format!("{n} sheets; at most {MAX_SHEETS} in one job"),
        ));
    }
    let before = errors.len();
    match &job.release {
        Release::At { t_ms } if !(t_ms.is_finite() && *t_ms >= 0.0) => {
            errors.push((at("release.At.t_ms"), format!("must be ≥ 0, got {t_ms}")))
        }
        Release::Rate {
            sheets_per_min,
            start_ms,
        } => {
            if !(sheets_per_min.is_finite() && *sheets_per_min > 0.0) {
                errors.push((
                    at("release.Rate.sheets_per_min"),
                    format!("must be > 0, got {sheets_per_min}"),
                ));
            }
            if !(start_ms.is_finite() && *start_ms >= 0.0) {
                errors.push((
                    at("release.Rate.start_ms"),
                    format!("must be ≥ 0, got {start_ms}"),
                ));
            }
        }
        Release::Times(times) => {
            if times.len() != n {
                errors.push((
                    at("release.Times"),
                    format!("{} release time(s) for {n} sheet(s)", times.len()),
                ));
            }
            if times.iter().any(|t| !(t.is_finite() && *t >= 0.0))
                || times.windows(2).any(|w| w[1] < w[0])
            {
                errors.push((
                    at("release.Times"),
                    "release times must be ≥ 0 and non-decreasing".into(),
                ));
            }
        }
        Release::At { .. } => {}
    }
    let last_ms = match &job.release {
        Release::At { t_ms } => *t_ms,
        Release::Rate {
            sheets_per_min,
            start_ms,
        } => start_ms + n.saturating_sub(1) as f64 * 60_000.0 / sheets_per_min,
        Release::Times(times) => times.iter().copied().fold(0.0, f64::max),
    };
    // Also an infinite or undefined last release (a vanishing rate), unless
    // the release is reported wrong already.
    if errors.len() == before && (last_ms.is_nan() || last_ms > MAX_RELEASE_MS) {
        errors.push((
            at("release"),
            format!(
                "releases run to {last_ms:e} ms; at most {MAX_RELEASE_MS:e} ms (about 31 years)"
            ),
        ));
    }
    let feeder = endpoint(
        j,
        "feeder",
        job.feeder.as_deref(),
        path,
        |k| matches!(k, ModuleKind::Feeder { .. }),
        errors,
    );
    let output = endpoint(
        j,
        "output",
        job.output.as_deref(),
        path,
        |k| matches!(k, ModuleKind::Output { .. }),
        errors,
    );
    if feeder.is_err() || output.is_err() {
        return;
    }
    for (front, back) in job.sheets.kinds() {
        let marks = Mark::sheet(front, back);
        let request = RouteRequest {
            feeder: feeder.ok().flatten(),
            output: output.ok().flatten(),
            marks,
            ..Default::default()
        };
        // A duplex sheet may get its two images in either order.
        let mut reversed = request.clone();
        reversed.marks.reverse();
        let routes = |avoid: &[usize]| {
            [&request, &reversed].iter().any(|r| {
                let r = RouteRequest {
                    avoid: avoid.to_vec(),
                    ..(*r).clone()
                };
                path.fastest_route(&r).is_some()
            })
        };
        if !routes(&[]) {
            errors.push((at("sheets"), no_route_reason(front, back, path)));
        } else if !failed.is_empty() && !routes(failed) {
            errors.push((
                at("sheets"),
                format!(
                    "no route prints {} without the failed modules \
                     (disturbances.failed_modules)",
                    sides(front, back)
                ),
            ));
        }
    }
}

fn endpoint(
    j: usize,
    field: &str,
    id: Option<&str>,
    path: &PaperPath,
    kind: fn(&ModuleKind) -> bool,
    errors: &mut Vec<(String, String)>,
) -> Result<Option<usize>, ()> {
    let Some(id) = id else { return Ok(None) };
    match path.module(id) {
        Some(m) if kind(&path.modules[m].kind) => Ok(Some(m)),
        Some(_) => {
            errors.push((
                format!("jobs[{j}].{field}"),
                format!("module '{id}' is not a {field}"),
            ));
            Err(())
        }
        None => {
            errors.push((
                format!("jobs[{j}].{field}"),
                format!("no module '{id}' in fixture '{}'", path.name),
            ));
            Err(())
        }
    }
}

/// A kind of sheet in words: "front Mono, back Colour".
fn sides(front: Ink, back: Option<Ink>) -> String {
    match back {
        Some(b) => format!("front {front:?}, back {b:?}"),
        None => format!("front {front:?} (simplex)"),
    }
}

fn no_route_reason(front: Ink, back: Option<Ink>, path: &PaperPath) -> String {
    let sides = sides(front, back);
    let colour_engines = path
        .modules_where(|k| {
            matches!(
                k,
                ModuleKind::MarkingEngine {
                    ink: Ink::Colour,
                    ..
                }
            )
        })
        .len();
    let inverters = path.lanes.iter().filter(|l| l.inverts).count();
    let why = if (front == Ink::Colour || back == Some(Ink::Colour)) && colour_engines == 0 {
        format!("fixture '{}' has no colour engine", path.name)
    } else if back.is_some() && inverters == 0 {
        format!(
            "fixture '{}' has no inverting lane to print the back",
            path.name
        )
    } else {
        "no route makes both images and reaches the output with the side it wants facing"
            .to_string()
    };
    format!("no route prints {sides}: {why}")
}
