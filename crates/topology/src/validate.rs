//! Validation of a fixture: field values first ([`check_spec`], in
//! `fields`), then the assembled graph ([`check_model`]): ports,
//! reachability, nip gaps, speeds.

mod fields;

use crate::error::{TopologyError, push};
use crate::model::{LaneIx, PaperPath, PortKind};
use crate::spec::{FixtureSpec, ModuleKind};
use std::collections::VecDeque;

pub(crate) use fields::check_spec;

type Errors = Vec<TopologyError>;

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
