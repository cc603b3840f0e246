//! Field-level checks of a fixture: value ranges, ids, lane ends per
//! module kind (before the graph is assembled).

use super::Errors;
use crate::error::push;
use crate::spec::{FixtureSpec, LaneSpec, ModuleKind, ModuleSpec};
use std::collections::HashMap;

/// Longest length accepted (sheets, lanes), mm: a kilometre.
const MAX_LENGTH_MM: f64 = 1e6;
/// Longest duration accepted (image, dwell, switch, feed, transit), ms:
/// about 2.8 hours.
const MAX_DURATION_MS: f64 = 1e7;
/// Speeds accepted (nips, process), m/s.
const SPEED_MPS: (f64, f64) = (1e-3, 1e3);
/// Accelerations accepted (nips), m/s².
const ACCEL_MPS2: (f64, f64) = (1e-3, 1e6);
// Within these ranges one lane takes at most 1e6 s (a kilometre at a
// millimetre a second), so a route of thousands of lanes stays far inside
// the planner's integer nanoseconds (u64: 584 years, 18 000 such lanes).

fn positive(errors: &mut Errors, path: String, what: &str, x: f64, max: f64) {
    if !(x.is_finite() && x > 0.0) {
        push(
            errors,
            path,
            format!("{what} must be a finite number > 0, got {x}"),
        );
    } else if x > max {
        push(
            errors,
            path,
            format!("{what} must be at most {max:e}, got {x}"),
        );
    }
}

fn non_negative(errors: &mut Errors, path: String, what: &str, x: f64, max: f64) {
    if !(x.is_finite() && x >= 0.0) {
        push(
            errors,
            path,
            format!("{what} must be a finite number ≥ 0, got {x}"),
        );
    } else if x > max {
        push(
            errors,
            path,
            format!("{what} must be at most {max:e}, got {x}"),
        );
    }
}

/// A finite number in `[lo, hi]` (and > 0).
fn within(errors: &mut Errors, path: String, what: &str, x: f64, (lo, hi): (f64, f64)) {
    if x.is_finite() && x > 0.0 && x < lo {
        push(
            errors,
            path,
            format!("{what} must be at least {lo:e}, got {x}"),
        );
    } else {
        positive(errors, path, what, x, hi);
    }
}

/// Field-level checks: values, ids, lane ends per module kind.
pub(crate) fn check_spec(spec: &FixtureSpec, errors: &mut Errors) {
    if spec.sheet_sizes.is_empty() {
        push(errors, "sheet_sizes", "at least one sheet size is needed");
    }
    let mut sizes = HashMap::new();
    for (i, s) in spec.sheet_sizes.iter().enumerate() {
        if let Some(j) = sizes.insert(s.name.as_str(), i) {
            push(
                errors,
                format!("sheet_sizes[{i}].name"),
                format!("duplicate sheet size '{}' (also sheet_sizes[{j}])", s.name),
            );
        }
        positive(
            errors,
            format!("sheet_sizes[{i}].length_mm"),
            "length_mm",
            s.length_mm,
            MAX_LENGTH_MM,
        );
        positive(
            errors,
            format!("sheet_sizes[{i}].width_mm"),
            "width_mm",
            s.width_mm,
            MAX_LENGTH_MM,
        );
    }
    if spec.modules.is_empty() {
        push(errors, "modules", "a fixture needs at least one module");
    }
    let mut ids: HashMap<&str, usize> = HashMap::new();
    for (m, module) in spec.modules.iter().enumerate() {
        if module.id.trim().is_empty() {
            push(errors, format!("modules[{m}].id"), "module id is empty");
        }
        if let Some(first) = ids.insert(module.id.as_str(), m) {
            ids.insert(module.id.as_str(), first);
            push(
                errors,
                format!("modules[{m}].id"),
                format!(
                    "duplicate module id '{}' (first at modules[{first}])",
                    module.id
                ),
            );
        }
        check_kind(errors, m, module);
        check_lanes(errors, m, module);
    }
    let has = |f: fn(&ModuleKind) -> bool| spec.modules.iter().any(|m| f(&m.kind));
    if !spec.modules.is_empty() && !has(|k| matches!(k, ModuleKind::Feeder { .. })) {
        push(errors, "modules", "no feeder: sheets have nowhere to start");
    }
    if !spec.modules.is_empty() && !has(|k| matches!(k, ModuleKind::Output { .. })) {
        push(errors, "modules", "no output: sheets have nowhere to go");
    }
}

fn check_kind(errors: &mut Errors, m: usize, module: &ModuleSpec) {
    let at = |field: &str| format!("modules[{m}].kind.{field}");
    match &module.kind {
        ModuleKind::Feeder {
            feed_interval_ms, ..
        } => non_negative(
            errors,
            at("feed_interval_ms"),
            "feed_interval_ms",
            *feed_interval_ms,
            MAX_DURATION_MS,
        ),
        ModuleKind::Director { switch_time_ms, .. } => {
            non_negative(
                errors,
                at("switch_time_ms"),
                "switch_time_ms",
                *switch_time_ms,
                MAX_DURATION_MS,
            );
            if module.lanes.len() < 2 {
                push(
                    errors,
                    format!("modules[{m}].lanes"),
                    format!("director '{}' needs at least two lanes", module.id),
                );
            }
        }
        ModuleKind::Inverter { dwell_ms } => non_negative(
            errors,
            at("dwell_ms"),
            "dwell_ms",
            *dwell_ms,
            MAX_DURATION_MS,
        ),
        ModuleKind::MarkingEngine {
            process_speed_mps,
            image_time_ms,
            ..
        } => {
            within(
                errors,
                at("process_speed_mps"),
                "process_speed_mps",
                *process_speed_mps,
                SPEED_MPS,
            );
            non_negative(
                errors,
                at("image_time_ms"),
                "image_time_ms",
                *image_time_ms,
                MAX_DURATION_MS,
            );
        }
        ModuleKind::Nip | ModuleKind::Output { .. } => {}
    }
}

fn check_lanes(errors: &mut Errors, m: usize, module: &ModuleSpec) {
    if module.lanes.is_empty() {
        push(
            errors,
            format!("modules[{m}].lanes"),
            format!("module '{}' has no lanes", module.id),
        );
    }
    let feeder = matches!(module.kind, ModuleKind::Feeder { .. });
    let output = matches!(module.kind, ModuleKind::Output { .. });
    if output && !module.lanes.is_empty() && module.lanes.iter().all(|l| l.to.is_some()) {
        push(
            errors,
            format!("modules[{m}].lanes"),
            format!(
                "output '{}' has no lane into its tray (a lane without `to`)",
                module.id
            ),
        );
    }
    for (i, lane) in module.lanes.iter().enumerate() {
        let at = format!("modules[{m}].lanes[{i}]");
        match (&lane.from, feeder) {
            (Some(_), true) => push(
                errors,
                format!("{at}.from"),
                format!(
                    "feeder '{}' lanes start at the tray: remove `from`",
                    module.id
                ),
            ),
            (None, false) => push(
                errors,
                format!("{at}.from"),
                format!("lane of '{}' needs an entry port `from`", module.id),
            ),
            _ => {}
        }
        if lane.to.is_none() && !output {
            push(
                errors,
                format!("{at}.to"),
                format!("lane of '{}' needs an exit port `to`", module.id),
            );
        }
        if lane.from.is_some() && lane.from == lane.to {
            push(
                errors,
                at.clone(),
                format!(
                    "lane enters and leaves through the same port '{}'",
                    lane.from.as_deref().unwrap_or("")
                ),
            );
        }
        check_lane_values(errors, &at, lane);
    }
}

fn check_lane_values(errors: &mut Errors, at: &str, lane: &LaneSpec) {
    if let Some(g) = &lane.path
        && !g.is_finite()
    {
        push(
            errors,
            format!("{at}.path"),
            "path has a non-finite coordinate (or fewer than two points)",
        );
    }
    let length = match (lane.length_mm, &lane.path) {
        (Some(l), _) => {
            positive(
                errors,
                format!("{at}.length_mm"),
                "length_mm",
                l,
                MAX_LENGTH_MM,
            );
            l
        }
        (None, Some(g)) => {
            let l = g.length_mm();
            if !(l.is_finite() && l > 0.0) {
                push(
                    errors,
                    format!("{at}.path"),
                    format!("path has length {l} mm; give a longer path or `length_mm`"),
                );
            } else if l > MAX_LENGTH_MM {
                push(
                    errors,
                    format!("{at}.path"),
                    format!("path has length {l} mm; at most {MAX_LENGTH_MM:e}"),
                );
            }
            l
        }
        (None, None) => {
            push(
                errors,
                at.to_string(),
                "lane needs `path` or `length_mm` to have a length",
            );
            f64::NAN
        }
    };
    if let Some(t) = lane.transit_ms {
        non_negative(
            errors,
            format!("{at}.transit_ms"),
            "transit_ms",
            t,
            MAX_DURATION_MS,
        );
    }
    if let Some(t) = lane.min_spacing_ms {
        non_negative(
            errors,
            format!("{at}.min_spacing_ms"),
            "min_spacing_ms",
            t,
            MAX_DURATION_MS,
        );
    }
    for (k, nip) in lane.nips.iter().enumerate() {
        let np = format!("{at}.nips[{k}]");
        within(
            errors,
            format!("{np}.a_max_mps2"),
            "a_max_mps2",
            nip.a_max_mps2,
            ACCEL_MPS2,
        );
        within(
            errors,
            format!("{np}.v_max_mps"),
            "v_max_mps",
            nip.v_max_mps,
            SPEED_MPS,
        );
        if let Some(u) = nip.microstep_um {
            positive(
                errors,
                format!("{np}.microstep_um"),
                "microstep_um",
                u,
                MAX_LENGTH_MM * 1e3,
            );
        }
        let inside = nip.at_mm.is_finite()
            && nip.at_mm >= 0.0
            && (length.is_nan() || nip.at_mm <= length + 1e-9);
        if !inside {
            push(
                errors,
                format!("{np}.at_mm"),
                format!(
                    "nip at {} mm is outside the lane (0 to {length:.1} mm)",
                    nip.at_mm
                ),
            );
        }
    }
}
