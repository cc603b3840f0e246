//! Validation of a fixture: field values first ([`check_spec`]), then the
//! assembled graph ([`check_model`]): ports, reachability, nip gaps, speeds.

use crate::error::{TopologyError, push};
use crate::model::{LaneIx, PaperPath, PortKind};
use crate::spec::{FixtureSpec, LaneSpec, ModuleKind, ModuleSpec};
use std::collections::{HashMap, VecDeque};

type Errors = Vec<TopologyError>;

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

/// Graph-level checks on the assembled model.
pub(crate) fn check_model(path: &PaperPath, spec: &FixtureSpec, errors: &mut Errors) {
    check_ports(path, errors);
    check_reachability(path, errors);
    check_nip_gaps(path, errors);
    check_engine_speeds(path, spec, errors);
}

fn check_ports(path: &PaperPath, errors: &mut Errors) {
    for port in &path.ports {
        if port.kind != PortKind::Boundary {
            continue;
        }
        let first_lane = port
            .entering
            .first()
            .or(port.leaving.first())
            .copied()
            .unwrap_or(0);
        let at = path.lane_path(first_lane);
        if port.leaving.is_empty() {
            push(
                errors,
                at,
                format!(
                    "port '{}' is dangling: sheets arrive there but no lane leaves it",
                    port.name
                ),
            );
            continue;
        }
        if port.entering.is_empty() {
            push(
                errors,
                path.lane_path(port.leaving[0]),
                format!(
                    "port '{}' is dangling: lanes leave it but no lane arrives there",
                    port.name
                ),
            );
            continue;
        }
        for (side, lanes) in [("entered", &port.entering), ("left", &port.leaving)] {
            let modules: Vec<&str> = lanes
                .iter()
                .map(|&l| path.modules[path.lanes[l].module].id.as_str())
                .collect();
            if let Some(other) = modules.iter().find(|m| **m != modules[0]) {
                let kind = if side == "entered" { "merge" } else { "split" };
                push(
                    errors,
                    path.lane_path(lanes[0]),
                    format!(
                        "port '{}' is {side} by lanes of '{}' and '{other}': a {kind} must happen inside one director module",
                        port.name, modules[0]
                    ),
                );
            }
        }
    }
}

/// Every output reachable from a feeder; every lane able to reach an output.
fn check_reachability(path: &PaperPath, errors: &mut Errors) {
    let n = path.ports.len();
    let sources: Vec<usize> = (0..n)
        .filter(|&p| path.ports[p].kind == PortKind::Source)
        .collect();
    let trays: Vec<usize> = (0..n)
        .filter(|&p| path.ports[p].kind == PortKind::Tray)
        .collect();
    let forward = flood(path, &sources, true);
    let backward = flood(path, &trays, false);
    for (m, module) in path.modules.iter().enumerate() {
        // Only lanes into the tray count: a pass-through lane may be reached
        // while the tray itself is not.
        let tray = |l: &&usize| path.ports[path.lanes[**l].to].kind == PortKind::Tray;
        if matches!(module.kind, ModuleKind::Output { .. })
            && module
                .lanes
                .iter()
                .filter(tray)
                .all(|&l| !forward[path.lanes[l].to])
        {
            push(
                errors,
                format!("modules[{m}]"),
                format!("output '{}' is unreachable from every feeder", module.id),
            );
        }
    }
    let mut reported = vec![false; path.modules.len()];
    for (l, lane) in path.lanes.iter().enumerate() {
        if !backward[lane.to] && !reported[lane.module] {
            reported[lane.module] = true;
            push(
                errors,
                path.lane_path(l),
                format!(
                    "sheets in '{}' can reach no output (a loop without exit?)",
                    path.modules[lane.module].id
                ),
            );
        }
    }
}

/// Ports reached from `starts`, along lanes (`forward`) or against them.
fn flood(path: &PaperPath, starts: &[usize], forward: bool) -> Vec<bool> {
    let mut seen = vec![false; path.ports.len()];
    let mut queue: VecDeque<usize> = starts.iter().copied().collect();
    for &s in starts {
        seen[s] = true;
    }
    while let Some(p) = queue.pop_front() {
        let lanes = if forward {
            &path.ports[p].leaving
        } else {
            &path.ports[p].entering
        };
        for &l in lanes {
            let next = if forward {
                path.lanes[l].to
            } else {
                path.lanes[l].from
            };
            if !seen[next] {
                seen[next] = true;
                queue.push_back(next);
            }
        }
    }
    seen
}

/// No stretch between consecutive nips longer than the shortest sheet.
fn check_nip_gaps(path: &PaperPath, errors: &mut Errors) {
    let limit = path.shortest_sheet_m();
    let mut reported = vec![false; path.lanes.len()];
    for (l, lane) in path.lanes.iter().enumerate() {
        for (k, w) in lane.nips.windows(2).enumerate() {
            let gap = w[1].at_m - w[0].at_m;
            if gap > limit {
                push(
                    errors,
                    format!("{}.nips[{}]", path.lane_path(l), k + 1),
                    format!(
                        "{:.1} mm between nips {k} and {} exceeds the shortest sheet ({:.1} mm): a sheet there is gripped by nothing",
                        gap * 1e3,
                        k + 1,
                        limit * 1e3
                    ),
                );
            }
        }
        // From the lane's last nip (or its entry when the lane is a feeder's)
        // to the next nip downstream along every path.
        let start = match lane.nips.last() {
            Some(nip) => lane.length_m - nip.at_m,
            None if path.ports[lane.from].kind == PortKind::Source => lane.length_m,
            None => continue,
        };
        let mut stack: Vec<(LaneIx, f64)> = path.ports[lane.to]
            .leaving
            .iter()
            .map(|&n| (n, start))
            .collect();
        while let Some((next, run)) = stack.pop() {
            let lane_n = &path.lanes[next];
            let reach = run + lane_n.nips.first().map_or(lane_n.length_m, |n| n.at_m);
            if reach > limit + 1e-12 {
                if !reported[next] {
                    reported[next] = true;
                    push(
                        errors,
                        path.lane_path(next),
                        format!(
                            "{:.1} mm from the last nip of '{}' to the next nip exceeds the shortest sheet ({:.1} mm): a sheet there is gripped by nothing",
                            reach * 1e3,
                            path.modules[lane.module].id,
                            limit * 1e3
                        ),
                    );
                }
            } else if lane_n.nips.is_empty() && path.ports[lane_n.to].kind != PortKind::Tray {
                stack.extend(path.ports[lane_n.to].leaving.iter().map(|&n| (n, reach)));
            }
        }
    }
}

/// An engine's process speed must be reachable by its own nips and by the
/// nips of the lanes next to it, which hold the sheet while it is imaged.
fn check_engine_speeds(path: &PaperPath, spec: &FixtureSpec, errors: &mut Errors) {
    for (l, lane) in path.lanes.iter().enumerate() {
        let ModuleKind::MarkingEngine {
            process_speed_mps: v,
            ..
        } = spec.modules[lane.module].kind
        else {
            continue;
        };
        let engine = &path.modules[lane.module].id;
        // The sheet crosses an engine at its process speed: a transit time
        // that says otherwise would have it slow down while imaging.
        if let Some(t) = lane.transit_ns {
            let implied = lane.length_m / (t.max(1) as f64 * 1e-9);
            if (implied - v).abs() > 0.01 * v {
                push(
                    errors,
                    format!("{}.transit_ms", path.lane_path(l)),
                    format!(
                        "transit {:.3} ms over {:.1} mm means {implied:.4} m/s, not engine '{engine}''s process speed {v} m/s",
                        t as f64 * 1e-6,
                        lane.length_m * 1e3
                    ),
                );
            }
        }
        for (k, nip) in lane.nips.iter().enumerate() {
            if nip.v_max < v {
                push(
                    errors,
                    format!("{}.nips[{k}].v_max_mps", path.lane_path(l)),
                    format!(
                        "nip reaches {} m/s, below the process speed {v} m/s of engine '{engine}': the lane is unusable",
                        nip.v_max
                    ),
                );
            }
        }
        let neighbours = path.ports[lane.from]
            .entering
            .iter()
            .chain(&path.ports[lane.to].leaving);
        for &n in neighbours {
            let slow = path.lanes[n]
                .nips
                .iter()
                .map(|x| x.v_max)
                .fold(f64::INFINITY, f64::min);
            if slow < v {
                let other = &path.modules[path.lanes[n].module].id;
                push(
                    errors,
                    path.lane_path(n),
                    format!(
                        "the edge between '{other}' and engine '{engine}' is unusable: '{other}' nips reach {slow} m/s, below the process speed {v} m/s"
                    ),
                );
            }
        }
    }
}
