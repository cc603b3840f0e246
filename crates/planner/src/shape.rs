//! The timing shape of a sheet on a route: boundary speeds, lane durations
//! and the lead edge's position as a function of time, relative to feeding.
//!
//! Speeds: at every port the sheet moves at the highest speed that (a) every
//! nip gripping it on both sides can reach, (b) equals an engine's process
//! speed while any part of the sheet is in that engine, and (c) is reachable
//! from the neighbouring ports within `a_max` (a forward and a backward pass,
//! as in velocity planning). The sheet starts from rest in the feeder.
//! Durations: the shortest feasible one for the lane's law (or the imported
//! `transit_ms`, when the fixture gives it), except while the sheet is in an
//! engine: it moves at the process speed throughout, not merely at the ports
//! (`shape/imaging.rs`: constant-speed legs, then a CAIF leg that coasts until the
//! trail has left the engine).

mod imaging;
mod rest;

use crate::request::LawChoice;
use control::{Law, Limits, Transfer, Waypoint};
use imaging::{Imaging, coast_duration, coasts, imaging, speed_profile};
pub use rest::Rest;
use rest::rest_ports;
use topology::{ModuleKind, PaperPath, Route};

/// One lane crossing of the lead edge.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Leg {
    /// Lane crossed.
    pub lane: usize,
    /// Speed at entry and exit, m/s.
    pub v_in: f64,
    /// Exit speed, m/s.
    pub v_out: f64,
    /// Lane length, m.
    pub length_m: f64,
    /// Duration, ns.
    pub duration_ns: u64,
    /// Limits of the nips gripping the sheet on this leg.
    pub limits: Limits,
    /// Law executing the transfer.
    pub law: Law,
    /// An inverter's dwell the sheet cannot spend in it (it moves at a
    /// process speed throughout): held by the inverter after the sheet.
    pub held_dwell_ns: u64,
}

/// A sheet's timing shape on one route.
#[derive(Clone, Debug, PartialEq)]
pub struct Shape {
    /// Legs, one per lane of the route.
    pub legs: Vec<Leg>,
    /// Offset of the lead edge's arrival at each port, ns (legs + 1 values).
    pub port_ns: Vec<u64>,
    /// Position of each port along the route, m.
    pub port_m: Vec<f64>,
    /// Sheet length, m.
    pub sheet_m: f64,
    /// Ports (indices into `port_m`) where the sheet may wait, at rest, for
    /// as long as the schedule needs ([`Rest`]): the lead stops at the port
    /// and the next transfer starts from rest (a CAIF transfer that holds
    /// still first).
    pub buffers: Vec<usize>,
}

impl Shape {
    /// Builds the shape, or `None` if the route's speed constraints clash.
    pub fn new(
        path: &PaperPath,
        route: &Route,
        sheet_m: f64,
        laws: &dyn Fn(usize) -> LawChoice,
        forward_only: bool,
    ) -> Option<Shape> {
        Self::with_rest(path, route, sheet_m, laws, forward_only, None)
    }

    /// The ways the sheet may rest on `route` (besides never resting).
    pub fn rests(path: &PaperPath, route: &Route, sheet_m: f64) -> Vec<Rest> {
        let mut port_m = route.starts_m.clone();
        port_m.push(route.length_m);
        let Some(Imaging { fixed, .. }) = imaging(path, route, &port_m, sheet_m) else {
            return Vec::new();
        };
        [Rest::Inverter, Rest::Rejoin, Rest::Tail]
            .into_iter()
            .filter(|&r| !rest_ports(path, route, sheet_m, &fixed, r).is_empty())
            .collect()
    }

    /// The shape, stopping the sheet where `rest` says (else never).
    pub fn with_rest(
        path: &PaperPath,
        route: &Route,
        sheet_m: f64,
        laws: &dyn Fn(usize) -> LawChoice,
        forward_only: bool,
        rest: Option<Rest>,
    ) -> Option<Shape> {
        let n = route.lanes.len();
        let mut port_m = route.starts_m.clone();
        port_m.push(route.length_m);
        let Imaging { fixed, coast } = imaging(path, route, &port_m, sheet_m)?;
        let grip = gripping_limits(path, route, &port_m, sheet_m, &coast);
        let buffers = rest.map_or_else(Vec::new, |r| rest_ports(path, route, sheet_m, &fixed, r));
        // Ports where the sheet stops: its rests, and the exit of any
        // inverter whose dwell the sheet cannot spend there at speed.
        let mut stops = buffers.clone();
        let mut held_dwell = false;
        let fixed_process = fixed.clone();
        for _ in 0..=n {
            let mut fixed = fixed.clone();
            for &b in &stops {
                fixed[b] = Some(0.0);
            }
            let speeds = speed_profile(route, path, &grip, &fixed, &coast)?;
            let at = Along {
                grip: &grip,
                speeds: &speeds,
                process: &fixed_process,
                coast: &coast,
            };
            match legs(path, route, &at, &stops, laws, forward_only, held_dwell) {
                Ok((legs, port_ns)) => {
                    return Some(Shape {
                        legs,
                        port_ns,
                        port_m,
                        sheet_m,
                        buffers,
                    });
                }
                Err(Some(exit)) => {
                    // Stop at the exit, or else (a process speed there) at the entry.
                    let free =
                        |j: usize| j > 0 && j < n && fixed[j].is_none() && !stops.contains(&j);
                    match [exit, exit - 1].into_iter().find(|&j| free(j)) {
                        Some(j) => stops.push(j),
                        None => held_dwell = true,
                    }
                }
                // A stop for a dwell made the shape infeasible: no stops,
                // the dwell held by the inverter instead.
                Err(None) if stops.len() > buffers.len() && !held_dwell => {
                    stops.truncate(buffers.len());
                    held_dwell = true;
                }
                Err(_) => return None,
            }
        }
        None
    }

    /// Time offset, ns, at which the lead edge reaches route position `x`
    /// (beyond the end: extrapolated at the exit speed).
    pub fn time_at(&self, x: f64) -> u64 {
        let n = self.legs.len();
        if x >= self.port_m[n] {
            let v = self.legs[n - 1].v_out.max(0.05);
            return self.port_ns[n] + ((x - self.port_m[n]) / v * 1e9).round() as u64;
        }
        let i = self
            .port_m
            .partition_point(|&p| p <= x)
            .saturating_sub(1)
            .min(n - 1);
        let leg = &self.legs[i];
        let t = leg_time(leg, x - self.port_m[i]);
        self.port_ns[i] + (t * 1e9).round() as u64
    }

    /// Lead-edge waypoints at every port, absolute: port `j` at its nominal
    /// offset plus `shift(j)` (the feed time, plus any waits before `j`).
    pub fn port_waypoints(&self, shift: impl Fn(usize) -> u64) -> Vec<crate::plan::PortWaypoint> {
        self.port_ns
            .iter()
            .zip(&self.port_m)
            .enumerate()
            .map(|(j, (&t, &s))| crate::plan::PortWaypoint {
                t_ns: shift(j) + t,
                s_m: s,
                v: if j == 0 {
                    self.legs[0].v_in
                } else {
                    self.legs[j - 1].v_out
                },
            })
            .collect()
    }

    /// One transfer per leg: its lane, law and the limits it was checked with.
    pub fn transfer_checks(&self) -> Vec<crate::plan::TransferCheck> {
        self.legs
            .iter()
            .map(|l| crate::plan::TransferCheck {
                lane: l.lane,
                law: l.law,
                a_max: l.limits.a_max,
                v_max: l.limits.v_max,
            })
            .collect()
    }

    /// Lead-edge waypoints at every port, relative to feeding (s, m, m/s).
    pub fn waypoints(&self) -> Vec<Waypoint> {
        let mut out = vec![Waypoint::new(
            0.0,
            0.0,
            self.legs.first().map_or(0.0, |l| l.v_in),
        )];
        for (i, leg) in self.legs.iter().enumerate() {
            out.push(Waypoint::new(
                self.port_ns[i + 1] as f64 * 1e-9,
                self.port_m[i + 1],
                leg.v_out,
            ));
        }
        out
    }
}

/// Legs and port times for `speeds`, the sheet stopping at `stops` (an
/// inverter's dwell is spent in the leg after a stop at its exit, else in
/// the inverter's own leg). `Err(Some(j))`: an inverter ending at port `j`
/// cannot absorb its dwell at speed; `Err(None)`: no law fits.
fn legs(
    path: &PaperPath,
    route: &Route,
    at: &Along<'_>,
    stops: &[usize],
    laws: &dyn Fn(usize) -> LawChoice,
    forward_only: bool,
    held_dwell: bool,
) -> Result<(Vec<Leg>, Vec<u64>), Option<usize>> {
    let (grip, speeds) = (at.grip, at.speeds);
    let n = route.lanes.len();
    let mut legs = Vec::with_capacity(n);
    let mut port_ns = vec![0u64];
    let dwell_of = |lane: usize| match path.modules[path.lanes[lane].module].kind {
        ModuleKind::Inverter { dwell_ms } => dwell_ms * 1e-3,
        _ => 0.0,
    };
    for i in 0..n {
        let lane = route.lanes[i];
        let length_m = path.lanes[lane].length_m;
        let limits = grip[i];
        let module = path.lanes[lane].module;
        let mut held = 0;
        let dt_min = control::forward::min_duration(speeds[i], speeds[i + 1], length_m, &limits)
            .ok_or(None)?
            .max(1e-9);
        let after_stop = stops.contains(&i);
        // Stopped at an inverter's exit, or at its entry: its dwell follows.
        let dwell = if after_stop {
            dwell_of(route.lanes[i - 1]) + dwell_of(lane)
        } else if stops.contains(&(i + 1)) {
            0.0
        } else {
            dwell_of(lane)
        };
        if path.lanes[lane].transit_ns.is_none()
            && let Some(leg) =
                at.engine_leg(i, lane, length_m, dwell, dt_min, after_stop, held_dwell)?
        {
            port_ns.push(port_ns[i] + leg.duration_ns);
            legs.push(leg);
            continue;
        }
        let mut dt_ns = (((dt_min + dwell) * 1e9).ceil() as u64).max(1);
        if let Some(t) = path.lanes[lane].transit_ns
            && t > dt_ns
        {
            dt_ns = t;
        }
        let (law, dt_ns) = if after_stop {
            // From rest: CAIF (hold still, ramp, coast), so any extra wait
            // only moves its switch time t'_0.
            let t = caif_duration(speeds[i], speeds[i + 1], length_m, &limits).ok_or(None)? + dwell;
            (Law::Caif, ((t * 1e9).ceil() as u64).max(dt_ns))
        } else {
            let picked = choose(
                laws(module),
                forward_only,
                speeds[i],
                speeds[i + 1],
                length_m,
                dt_ns,
                dt_min,
                &limits,
            );
            // A dwell the lane cannot absorb at these speeds (the sheet
            // cannot slow enough to spend it there): stop at its exit; where
            // no stop is possible (a process speed on both sides), the dwell
            // is the inverter's own time (`Leg::held_dwell_ns`), not the sheet's.
            match picked {
                Some(p) => p,
                None if dwell > 0.0 && held_dwell => {
                    let at_speed = ((dt_min * 1e9).ceil() as u64).max(1);
                    let p = choose(
                        laws(module),
                        forward_only,
                        speeds[i],
                        speeds[i + 1],
                        length_m,
                        at_speed,
                        dt_min,
                        &limits,
                    )
                    .ok_or(None)?;
                    held = dt_ns.saturating_sub(p.1);
                    p
                }
                None => return Err(if dwell > 0.0 { Some(i + 1) } else { None }),
            }
        };
        legs.push(Leg {
            lane,
            v_in: speeds[i],
            v_out: speeds[i + 1],
            length_m,
            duration_ns: dt_ns,
            limits,
            law,
            held_dwell_ns: held,
        });
        port_ns.push(port_ns[i] + dt_ns);
    }
    Ok((legs, port_ns))
}

/// What [`legs`] needs along the route: the nips' limits per lane, the
/// speed at each port, the process speed imposed at each port and, per leg,
/// the coast at a process speed that must open it (see [`mod@imaging`]).
struct Along<'a> {
    grip: &'a [Limits],
    speeds: &'a [f64],
    process: &'a [Option<f64>],
    coast: &'a [Option<(f64, f64)>],
}

impl Along<'_> {
    /// The leg `i` of a sheet partly in an engine (see [`mod@imaging`]), or
    /// `None` if no engine sets its speed. Both ends at one process speed:
    /// that speed throughout (an inverter's dwell there is the inverter's
    /// own time: the sheet cannot slow). The trail leaving an engine inside
    /// it: the shortest CAIF transfer that coasts until it has, longer by a
    /// dwell where the coast still holds; else `Err(Some(exit))`, so that
    /// the sheet stops at the exit and spends the dwell there (only where
    /// no stop is possible, `held_dwell`, is the dwell the inverter's own time).
    #[allow(clippy::too_many_arguments)]
    fn engine_leg(
        &self,
        i: usize,
        lane: usize,
        length_m: f64,
        dwell: f64,
        dt_min: f64,
        after_stop: bool,
        held_dwell: bool,
    ) -> Result<Option<Leg>, Option<usize>> {
        let (v0, vf, limits) = (self.speeds[i], self.speeds[i + 1], self.grip[i]);
        let ns = |t: f64| ((t * 1e9).ceil() as u64).max(1);
        let dwell_ns = if dwell > 0.0 { ns(dwell) } else { 0 };
        let (duration_ns, held) = match (self.process[i], self.process[i + 1], self.coast[i]) {
            (Some(a), Some(b), _) if a == b => (ns(length_m / a), dwell_ns),
            (_, _, Some((_, d))) => {
                if after_stop {
                    return Err(None);
                }
                let t = coast_duration(v0, vf, length_m, d, &limits).ok_or(None)?;
                let longer = t.max(dt_min + dwell);
                if longer > t && coasts(v0, vf, length_m, d, longer, &limits) {
                    (ns(longer), 0)
                } else if dwell_ns > 0 && !held_dwell {
                    return Err(Some(i + 1));
                } else {
                    (ns(t), dwell_ns)
                }
            }
            _ => return Ok(None),
        };
        Ok(Some(Leg {
            lane,
            v_in: v0,
            v_out: vf,
            length_m,
            duration_ns,
            limits,
            law: Law::Caif,
            held_dwell_ns: held,
        }))
    }
}

/// The law of one transfer of duration `dt_ns` (the shortest forward one,
/// or longer for a dwell or an imported transit), honouring the module's
/// choice: CAIF where it fits, else forward, else TOC if allowed; a module
/// that asks for CAIF gets CAIF's own shortest duration if `dt_ns` does not fit.
#[allow(clippy::too_many_arguments)]
fn choose(
    choice: LawChoice,
    forward_only: bool,
    v0: f64,
    vf: f64,
    ds: f64,
    dt_ns: u64,
    dt_min: f64,
    limits: &Limits,
) -> Option<(Law, u64)> {
    let dt = dt_ns as f64 * 1e-9;
    let tr = Transfer::new(Waypoint::new(0.0, 0.0, v0), Waypoint::new(dt, ds, vf)).ok()?;
    let caif = tr.caif(limits).feasible(limits);
    let forward = tr.forward(limits).feasible(limits);
    let toc = !forward_only && tr.toc(limits).feasible(limits);
    match choice {
        LawChoice::Caif if caif => Some((Law::Caif, dt_ns)),
        LawChoice::Caif => caif_duration(v0, vf, ds, limits)
            .filter(|&t| t >= dt_min)
            .map(|t| (Law::Caif, (t * 1e9).ceil() as u64)),
        LawChoice::Toc if toc => Some((Law::Toc, dt_ns)),
        LawChoice::Auto if caif => Some((Law::Caif, dt_ns)),
        _ if forward => Some((Law::Forward, dt_ns)),
        _ if toc => Some((Law::Toc, dt_ns)),
        _ => None,
    }
}

/// Shortest CAIF duration: Δs = v_hi Δt − δ (ramp first, then coast at the higher speed).
fn caif_duration(v0: f64, vf: f64, ds: f64, limits: &Limits) -> Option<f64> {
    let hi = v0.max(vf);
    let delta = (vf - v0).powi(2) / (2.0 * limits.a_max);
    (hi > 0.0 && ds >= delta).then(|| (ds + delta) / hi)
}

/// Time within a leg at which the lead edge has covered `s` (the leg's law
/// profile: forward two-ramp profile, also exact for CAIF and constant speed).
fn leg_time(leg: &Leg, s: f64) -> f64 {
    let dt = leg.duration_ns as f64 * 1e-9;
    let tr = match Transfer::new(
        Waypoint::new(0.0, 0.0, leg.v_in),
        Waypoint::new(dt, leg.length_m, leg.v_out),
    ) {
        Ok(t) => t,
        Err(_) => return 0.0,
    };
    let a = leg.limits.a_max;
    if leg.law == Law::Caif {
        let plan = tr.caif(&leg.limits);
        if let Some((on, off)) = plan.switch {
            let s_on = leg.v_in * on;
            if s <= s_on {
                return s / leg.v_in.max(1e-9);
            }
            let s_off = s_on + 0.5 * (leg.v_in + leg.v_out) * (off - on);
            if s <= s_off {
                return on + ramp_time(leg.v_in, plan.accel, s - s_on);
            }
            return (off + (s - s_off) / leg.v_out.max(1e-9)).min(dt);
        }
        return (s / leg.v_in.max(1e-9)).min(dt);
    }
    let p = tr.forward(&leg.limits);
    let (v0, vc) = (leg.v_in, p.v_cruise);
    let d1 = p.t_ramp1_end;
    let s1 = 0.5 * (v0 + vc) * d1;
    let tc = p.t_ramp2_start - p.t_ramp1_end;
    let sc = vc * tc;
    if s <= s1 {
        return ramp_time(v0, if vc >= v0 { a } else { -a }, s);
    }
    if s <= s1 + sc {
        return d1 + (s - s1) / vc.max(1e-9);
    }
    let acc = if leg.v_out >= vc { a } else { -a };
    (p.t_ramp2_start + ramp_time(vc, acc, s - s1 - sc)).min(dt)
}

/// Time to cover `s` from speed `v` under constant acceleration `a`.
fn ramp_time(v: f64, a: f64, s: f64) -> f64 {
    let disc = (v * v + 2.0 * a * s).max(0.0);
    if a.abs() < 1e-12 {
        s / v.max(1e-9)
    } else {
        (disc.sqrt() - v) / a
    }
}

/// Limits of the nips gripping the sheet while its lead crosses each lane:
/// the lane's own and those within one sheet length behind it.
fn gripping_limits(
    path: &PaperPath,
    route: &Route,
    port_m: &[f64],
    sheet_m: f64,
    coast: &[Option<(f64, f64)>],
) -> Vec<Limits> {
    let nips = route.nips(path);
    let over = |from: f64, to: f64| {
        let (mut a, mut v) = (f64::INFINITY, f64::INFINITY);
        for n in nips.iter().filter(|n| n.at_m >= from && n.at_m <= to) {
            let nip = &path.lanes[n.lane].nips[n.nip];
            a = a.min(nip.a_max);
            v = v.min(nip.v_max);
        }
        (if a.is_finite() { a } else { 1.0 }, v)
    };
    (0..route.lanes.len())
        .map(|i| {
            let (a, v) = over(port_m[i] - sheet_m, port_m[i + 1]);
            // A leg that first coasts after an engine changes speed only
            // once the trail has left it: the engine's nips, which grip the
            // sheet during the coast, never accelerate it.
            let a = coast[i].map_or(a, |(_, d)| over(port_m[i] + d - sheet_m, port_m[i + 1]).0);
            Limits { a_max: a, v_max: v }
        })
        .collect()
}
