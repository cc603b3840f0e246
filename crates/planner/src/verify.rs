//! An independent check of a set of plans: every sheet planned once, routes
//! that make the images, transfers feasible by the control crate's closed
//! forms, no module or engine double-booked, outputs in job order.
//!
//! It shares no code with the search: occupancy is measured on the closed
//! loop the module controllers would run (`control::ClosedLoop`, sampled at
//! 2 kHz), not on the planner's own profile arithmetic.

use crate::plan::SheetPlan;
use crate::request::SheetRequest;
use control::{ClosedLoop, Controller, DiscreteToc, Law, Limits, Transfer, Waypoint};
use std::collections::{BTreeMap, HashMap};
use topology::{Junction, ModuleKind, PaperPath, PortKind};

/// What the verifier tracks occupancy of.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
enum Held {
    Nip(usize, usize),
    Module(usize),
}

/// Sample rate of the verifier's closed-loop reconstruction, Hz.
const VERIFY_RATE_HZ: f64 = 2000.0;

/// Whose rules say which sheets may share a lane.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Sharing {
    /// The fixture's: a nip grips one sheet at a time (plus the gap), a
    /// director's gate switches only between sheets passing the half of
    /// their lanes next to the junction (plus the gap and its switch time).
    Fixture,
    /// An imported machine's domain (its exact resource holds, checked by
    /// the domain's own validator, VAL): nips and directors are not checked.
    Domain,
}

/// Checks `plans` against `requests` under the fixture's sharing rules;
/// returns one line per violation.
pub fn verify(
    path: &PaperPath,
    requests: &[SheetRequest],
    plans: &[SheetPlan],
    min_gap_m: f64,
    forward_only: bool,
) -> Vec<String> {
    verify_sharing(
        path,
        requests,
        plans,
        min_gap_m,
        forward_only,
        Sharing::Fixture,
    )
}

/// [`verify`] under `sharing`'s rules for nips and directors.
pub fn verify_sharing(
    path: &PaperPath,
    requests: &[SheetRequest],
    plans: &[SheetPlan],
    min_gap_m: f64,
    forward_only: bool,
    sharing: Sharing,
) -> Vec<String> {
    audit(path, requests, plans, min_gap_m, forward_only, sharing).violations
}

/// What [`audit`] finds: the violations ([`verify_sharing`]'s) and every
/// sheet's stays ([`stays`]'), from one closed-loop reconstruction of each
/// transfer (the costly part of both).
#[derive(Clone, Debug, PartialEq)]
pub struct Audit {
    /// One line per violation.
    pub violations: Vec<String>,
    /// Every planned sheet's stay in every module of its route, sorted by
    /// module and entry time.
    pub stays: Vec<Stay>,
}

/// [`verify_sharing`] and [`stays`] at once.
pub fn audit(
    path: &PaperPath,
    requests: &[SheetRequest],
    plans: &[SheetPlan],
    min_gap_m: f64,
    forward_only: bool,
    sharing: Sharing,
) -> Audit {
    let fixture = sharing == Sharing::Fixture;
    let mut v = Vec::new();
    let mut stays = Vec::new();
    let by_id: HashMap<_, _> = plans.iter().map(|p| (p.id, p)).collect();
    if by_id.len() != plans.len() {
        v.push("a sheet is planned twice".into());
    }
    let mut occupancy: BTreeMap<Held, Vec<(f64, f64, String)>> = BTreeMap::new();
    let mut directors: BTreeMap<usize, Vec<(f64, f64, usize, String)>> = BTreeMap::new();
    let mut images: BTreeMap<usize, Vec<f64>> = BTreeMap::new();
    for r in requests {
        let Some(p) = by_id.get(&r.id) else {
            v.push(format!("sheet {}.{} has no plan", r.id.job, r.id.page));
            continue;
        };
        let name = format!("sheet {}.{}", r.id.job, r.id.page);
        check_route(path, r, p, &name, &mut v);
        if p.feed_ns < r.release_ns {
            v.push(format!(
                "{name}: fed at {} ns before its release {}",
                p.feed_ns, r.release_ns
            ));
        }
        let trajectory = check_transfers(p, &name, forward_only, &mut v);
        if fixture {
            check_process_speed(path, r, p, &trajectory, &name, &mut v);
        }
        for (i, &lane) in p.route.lanes.iter().enumerate() {
            let m = path.lanes[lane].module;
            let start = p.waypoints[i].s_m;
            let enter = p.waypoints[i].t_ns as f64 * 1e-9;
            let leave = time_at(&trajectory, p.waypoints[i + 1].s_m + r.length_m);
            stays.push(Stay {
                module: m,
                sheet: r.id,
                enter_s: enter,
                leave_s: leave,
            });
            // Half the planned gap: the reconstruction lands up to a sample
            // later than the plan's exact profile.
            let gap = 0.5 * min_gap_m / path.nominal_speed(lane);
            for (k, nip) in path.lanes[lane].nips.iter().enumerate().filter(|_| fixture) {
                let (a, b) = (
                    time_at(&trajectory, start + nip.at_m),
                    time_at(&trajectory, start + nip.at_m + r.length_m),
                );
                occupancy
                    .entry(Held::Nip(lane, k))
                    .or_default()
                    .push((a, b + gap, name.clone()));
            }
            match path.modules[m].kind {
                ModuleKind::MarkingEngine { .. } => images.entry(m).or_default().push(enter),
                ModuleKind::Inverter { .. } => occupancy
                    .entry(Held::Module(m))
                    .or_default()
                    .push((enter, leave, name.clone())),
                ModuleKind::Director { switch_time_ms, .. } if fixture => {
                    // The gate, at the lanes' junction: busy while the
                    // sheet passes the half of the lane next to it (plus
                    // the gap), then switching.
                    let passing = |from: f64, to: f64| {
                        (
                            time_at(&trajectory, from),
                            time_at(&trajectory, to + r.length_m) + gap,
                        )
                    };
                    let end = p.waypoints[i + 1].s_m;
                    let half = 0.5 * (end - start);
                    let (a, b) = match path.junction(lane) {
                        Junction::Entry => passing(start, start + half),
                        Junction::Exit => passing(end - half, end),
                        Junction::Within => (enter, leave),
                    };
                    directors.entry(m).or_default().push((
                        a,
                        b + switch_time_ms * 1e-3,
                        path.lanes[lane].index,
                        name.clone(),
                    ))
                }
                _ => {}
            }
        }
    }
    for (key, mut list) in occupancy {
        list.sort_by(|a, b| a.0.total_cmp(&b.0));
        for w in list.windows(2) {
            if w[1].0 < w[0].1 - 1.0 / VERIFY_RATE_HZ {
                let what = match key {
                    Held::Nip(l, k) => {
                        format!("nip {k} of '{}'", path.modules[path.lanes[l].module].id)
                    }
                    Held::Module(m) => format!("module '{}'", path.modules[m].id),
                };
                v.push(format!(
                    "{what}: {} arrives at {:.6} s while {} holds it until {:.6} s",
                    w[1].2, w[1].0, w[0].2, w[0].1
                ));
            }
        }
    }
    for (m, list) in directors {
        for (i, a) in list.iter().enumerate() {
            for b in &list[i + 1..] {
                if a.2 != b.2
                    && a.0 < b.1 - 1.0 / VERIFY_RATE_HZ
                    && b.0 < a.1 - 1.0 / VERIFY_RATE_HZ
                {
                    v.push(format!("director '{}' switched under a sheet: {} and {} on different lanes at once", path.modules[m].id, a.3, b.3));
                }
            }
        }
    }
    for (m, mut starts) in images {
        let ModuleKind::MarkingEngine { image_time_ms, .. } = path.modules[m].kind else {
            continue;
        };
        starts.sort_by(f64::total_cmp);
        for w in starts.windows(2) {
            if w[1] - w[0] < image_time_ms * 1e-3 - 1e-6 {
                v.push(format!(
                    "engine '{}': images {:.6} s apart, image time {} ms",
                    path.modules[m].id,
                    w[1] - w[0],
                    image_time_ms
                ));
            }
        }
    }
    check_order(path, plans, &mut v);
    sort_stays(&mut stays);
    Audit {
        violations: v,
        stays,
    }
}

/// Route continuity, ends, images on capable engines facing the right side.
fn check_route(path: &PaperPath, r: &SheetRequest, p: &SheetPlan, name: &str, v: &mut Vec<String>) {
    let lanes = &p.route.lanes;
    if lanes.is_empty() || p.waypoints.len() != lanes.len() + 1 || p.transfers.len() != lanes.len()
    {
        v.push(format!("{name}: malformed plan"));
        return;
    }
    if path.ports[path.lanes[lanes[0]].from].kind != PortKind::Source {
        v.push(format!("{name}: route does not start in a feeder"));
    }
    if path.ports[path.lanes[*lanes.last().unwrap_or(&0)].to].kind != PortKind::Tray {
        v.push(format!("{name}: route does not end in an output tray"));
    }
    if lanes
        .windows(2)
        .any(|w| path.lanes[w[0]].to != path.lanes[w[1]].from)
    {
        v.push(format!("{name}: route is not continuous"));
    }
    let mut facing = match path.modules[path.lanes[lanes[0]].module].kind {
        ModuleKind::Feeder { presents, .. } => presents,
        _ => topology::Side::Front,
    };
    // Images are made where the route says (`route.marks`: lane position),
    // which may be a later pass through an engine.
    let mut made: usize = 0;
    for (i, &l) in lanes.iter().enumerate() {
        let lane = &path.lanes[l];
        if let Some(&(_, mark)) = p.route.marks.iter().find(|(pos, _)| *pos == i) {
            match lane.marks {
                Some(ink) if mark.side == facing && ink.can_print(mark.ink) => made += 1,
                _ => v.push(format!(
                    "{name}: '{}' cannot print {:?} on the {:?} side",
                    path.modules[lane.module].id, mark.ink, mark.side
                )),
            }
            if p.engines.get(made.saturating_sub(1)) != Some(&lane.module) {
                v.push(format!(
                    "{name}: image {made} is made by '{}', not the engine listed",
                    path.modules[lane.module].id
                ));
            }
        }
        if lane.inverts {
            facing = facing.flip();
        }
    }
    if p.route.marks.iter().map(|(_, m)| *m).collect::<Vec<_>>() != p.marks {
        v.push(format!("{name}: the route's images differ from the plan's"));
    }
    let mut wanted = r.marks.clone();
    for m in &p.marks {
        if let Some(k) = wanted.iter().position(|w| w == m) {
            wanted.swap_remove(k);
        }
    }
    if !wanted.is_empty() || p.marks.len() != r.marks.len() {
        v.push(format!(
            "{name}: plans images {:?}, asked for {:?}",
            p.marks, r.marks
        ));
    }
    if made != r.marks.len() {
        v.push(format!("{name}: {made} of {} images made", r.marks.len()));
    }
}

/// Each transfer against the control crate's closed-form test; returns the
/// reconstructed lead trajectory as (t s, s m, v m/s, transfer) samples of
/// the closed loop.
fn check_transfers(
    p: &SheetPlan,
    name: &str,
    forward_only: bool,
    v: &mut Vec<String>,
) -> Vec<(f64, f64, f64, usize)> {
    let mut samples = Vec::new();
    for (i, t) in p.transfers.iter().enumerate() {
        let (a, b) = (p.waypoints[i], p.waypoints[i + 1]);
        let from = Waypoint::new(a.t_ns as f64 * 1e-9, a.s_m, a.v);
        // The transfer in its own time and place, its duration from the
        // integer times: absolute times of months in f64 seconds would round
        // the closed-form test's windows and the closed loop's reference.
        let dt = b.t_ns.saturating_sub(a.t_ns) as f64 * 1e-9;
        let local = Transfer::new(
            Waypoint::new(0.0, 0.0, a.v),
            Waypoint::new(dt, b.s_m - a.s_m, b.v),
        );
        let Ok(local) = local else {
            v.push(format!("{name}: transfer {i} has no duration"));
            continue;
        };
        let limits = Limits {
            a_max: t.a_max,
            v_max: t.v_max,
        };
        if let Err(e) = local.check(t.law, &limits) {
            v.push(format!(
                "{name}: transfer {i} ({:?}) infeasible: {e}",
                t.law
            ));
        }
        if forward_only && t.law == Law::Toc {
            v.push(format!("{name}: transfer {i} may move backwards (TOC)"));
        }
        let h = 1.0 / VERIFY_RATE_HZ;
        let ctrl = Controller::new(
            &local.schedule(t.law, &limits),
            DiscreteToc::new(limits.a_max, h),
            h,
        );
        let run: Vec<control::Sample> = ClosedLoop::new(ctrl, local.from, local.to.t, h).collect();
        let sum = control::Summary::of(run.iter().copied(), local.to);
        // A sampled loop may land up to one sample after tf (the forward
        // law's last ramp ends at tf): forgive what one sample of a_max does.
        let (ts, tv) = (limits.a_max * h * h + 1e-9, limits.a_max * h + 1e-9);
        if sum.final_error.s.abs() > ts || sum.final_error.v.abs() > tv {
            v.push(format!(
                "{name}: transfer {i} ({:?}) misses its waypoint by {:.3e} m, {:.3e} m/s",
                t.law, sum.final_error.s, sum.final_error.v
            ));
        }
        if forward_only && sum.min_speed < -tv {
            v.push(format!(
                "{name}: transfer {i} moves backwards ({:.3e} m/s)",
                sum.min_speed
            ));
        }
        // The sampled loop may overshoot a speed by what one sample adds.
        if sum.max_speed > limits.v_max + tv {
            v.push(format!(
                "{name}: transfer {i} reaches {:.6} m/s above v_max {:.6}",
                sum.max_speed, limits.v_max
            ));
        }
        samples.extend(
            run.iter()
                .map(|s| (s.t + from.t, s.x_p.s + from.s, s.x_p.v, i)),
        );
    }
    samples
}

/// While any part of the sheet is in a marking engine (the lead from the
/// engine's entry to its exit plus a sheet length), the reconstructed lead
/// moves at the engine's process speed: an engine images at that speed,
/// whatever the waypoints at its ends say. Inside a transfer the loop tracks
/// a constant speed exactly (1 mm/s); its first and last samples may be a
/// sample of `a_max` off (the loop lands up to a sample late), and so may
/// the samples of the last two sample periods before the trail leaves: the
/// sampled loop takes a reference switch up to `h + gap/|w| ≤ 1.5 h` early
/// (`DiscreteToc::switch_threshold`), so a ramp planned to start as the trail
/// leaves starts up to that much sooner in discrete time. Lanes with an
/// imported transit time keep their own timing and are not checked.
fn check_process_speed(
    path: &PaperPath,
    r: &SheetRequest,
    p: &SheetPlan,
    trajectory: &[(f64, f64, f64, usize)],
    name: &str,
    v: &mut Vec<String>,
) {
    let edge = |k: usize, j: usize| {
        j == 0 || j + 1 == trajectory.len() || trajectory[j - 1].3 != k || trajectory[j + 1].3 != k
    };
    for (i, &lane) in p.route.lanes.iter().enumerate() {
        let m = path.lanes[lane].module;
        let ModuleKind::MarkingEngine {
            process_speed_mps, ..
        } = path.modules[m].kind
        else {
            continue;
        };
        let (s0, s1) = (p.waypoints[i].s_m, p.waypoints[i + 1].s_m + r.length_m);
        let off = trajectory.iter().enumerate().find(|&(j, x)| {
            let timed = path.lanes[p.route.lanes[x.3]].transit_ns.is_some();
            let leaving = x.1 > s1 - 2.0 * x.2.abs() / VERIFY_RATE_HZ;
            let tol = if edge(x.3, j) || leaving {
                2.0 * p.transfers[x.3].a_max / VERIFY_RATE_HZ + 1e-6
            } else {
                1e-3
            };
            !timed && x.1 > s0 + 1e-6 && x.1 < s1 - 1e-6 && (x.2 - process_speed_mps).abs() > tol
        });
        if let Some((_, &(t, s, speed, _))) = off {
            v.push(format!(
                "{name}: in engine '{}' at {t:.6} s ({:.4} m along it) at {speed:.4} m/s, process speed {process_speed_mps} m/s",
                path.modules[m].id,
                s - s0
            ));
        }
    }
}

/// First time the lead reaches `x` (extrapolated past the last sample).
fn time_at(samples: &[(f64, f64, f64, usize)], x: f64) -> f64 {
    let k = samples.partition_point(|s| s.1 < x);
    if k == 0 {
        return samples.first().map_or(0.0, |s| s.0);
    }
    if k < samples.len() {
        let (a, b) = (samples[k - 1], samples[k]);
        return a.0 + (b.0 - a.0) * (x - a.1) / (b.1 - a.1).max(1e-12);
    }
    let n = samples.len();
    let (a, b) = (samples[n.saturating_sub(2)], samples[n - 1]);
    let v = ((b.1 - a.1) / (b.0 - a.0).max(1e-12)).max(0.05);
    b.0 + (x - b.1) / v
}

/// Per output: jobs in contiguous blocks, pages in order.
fn check_order(path: &PaperPath, plans: &[SheetPlan], v: &mut Vec<String>) {
    let mut output_of: HashMap<usize, usize> = HashMap::new();
    for p in plans {
        if let Some(&o) = output_of.get(&p.id.job) {
            if o != p.output {
                v.push(format!(
                    "job {}: sheets leave through '{}' and '{}'",
                    p.id.job, path.modules[o].id, path.modules[p.output].id
                ));
            }
        } else {
            output_of.insert(p.id.job, p.output);
        }
    }
    let planned: std::collections::BTreeSet<(usize, usize)> =
        plans.iter().map(|p| (p.id.job, p.id.page)).collect();
    let mut by_output: BTreeMap<usize, Vec<&SheetPlan>> = BTreeMap::new();
    for p in plans {
        by_output.entry(p.output).or_default().push(p);
    }
    for (o, mut list) in by_output {
        list.sort_by_key(|p| p.done_ns);
        let mut finished: Vec<usize> = Vec::new();
        for w in list.windows(2) {
            let (a, b) = (w[0].id, w[1].id);
            // The next page planned (a page with no plan, reported
            // unplanned, leaves a gap, not a violation).
            let skipped = |k: usize| planned.contains(&(a.job, k));
            if a.job == b.job && (b.page <= a.page || (a.page + 1..b.page).any(skipped)) {
                v.push(format!(
                    "output '{}': job {} page {} follows page {}",
                    path.modules[o].id, b.job, b.page, a.page
                ));
            }
            if a.job != b.job {
                finished.push(a.job);
                if finished.contains(&b.job) {
                    v.push(format!(
                        "output '{}': job {} interleaved with job {}",
                        path.modules[o].id, b.job, a.job
                    ));
                }
            }
        }
    }
}

/// One sheet's stay in one module: from its lead edge's entry to its trail
/// edge's exit, s, measured like the checks above on the closed loop the
/// module controllers run (for charts of a plan: who holds what, when).
#[derive(Clone, Debug, PartialEq)]
pub struct Stay {
    /// Module index.
    pub module: usize,
    /// Which sheet.
    pub sheet: crate::request::SheetId,
    /// Lead edge in, s.
    pub enter_s: f64,
    /// Trail edge out, s.
    pub leave_s: f64,
}

/// Every sheet's stay in every module of its route, sorted by module and
/// entry time. Sheets without a plan have none.
pub fn stays(
    path: &PaperPath,
    requests: &[SheetRequest],
    plans: &[SheetPlan],
    forward_only: bool,
) -> Vec<Stay> {
    let by_id: HashMap<_, _> = plans.iter().map(|p| (p.id, p)).collect();
    let mut out = Vec::new();
    for r in requests {
        let Some(p) = by_id.get(&r.id) else { continue };
        let trajectory = check_transfers(p, "", forward_only, &mut Vec::new());
        for (i, &lane) in p.route.lanes.iter().enumerate() {
            out.push(Stay {
                module: path.lanes[lane].module,
                sheet: r.id,
                enter_s: p.waypoints[i].t_ns as f64 * 1e-9,
                leave_s: time_at(&trajectory, p.waypoints[i + 1].s_m + r.length_m),
            });
        }
    }
    sort_stays(&mut out);
    out
}

/// By module, then entry time.
fn sort_stays(stays: &mut [Stay]) {
    stays.sort_by(|a, b| {
        a.module
            .cmp(&b.module)
            .then(a.enter_s.total_cmp(&b.enter_s))
    });
}
