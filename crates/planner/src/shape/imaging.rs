//! Where a marking engine sets the sheet's speed, and the boundary speeds
//! that follow.
//!
//! An engine images at its process speed, so while any part of the sheet is
//! in an engine (its lead from the engine's entry to the exit plus a sheet
//! length) the sheet moves at that speed — all along, not merely at the
//! ports. So:
//! * a port the lead passes in that stretch is fixed at the process speed
//!   ([`Imaging::fixed`]), and a leg between two such ports is crossed at
//!   the process speed throughout (a constant-speed transfer);
//! * the leg in which the trail leaves the engine first coasts at the
//!   process speed until it has ([`Imaging::coast`]), then may change speed:
//!   a CAIF transfer (eq. 8 of the paper: coast, one ramp, coast) whose
//!   first coast is long enough ([`coast_duration`]).
//!
//! A sheet that would be in two engines of different process speeds at once
//! has no motion at all: [`imaging`] gives `None`.

use control::{Limits, Transfer, Waypoint};
use topology::{ModuleKind, PaperPath, Route};

/// The process speeds a route imposes on a sheet.
#[derive(Clone, Debug, PartialEq)]
pub(super) struct Imaging {
    /// Per port: the process speed the lead passes it at, if imposed.
    pub fixed: Vec<Option<f64>>,
    /// Per leg: `(process speed, distance)` when the trail leaves an engine
    /// inside the leg, that distance after the leg's start.
    pub coast: Vec<Option<(f64, f64)>>,
}

/// The process speeds on `route` (ports at `port_m`) for a sheet of
/// `sheet_m`, or `None` if the sheet would be in two engines of different
/// process speeds at once.
pub(super) fn imaging(
    path: &PaperPath,
    route: &Route,
    port_m: &[f64],
    sheet_m: f64,
) -> Option<Imaging> {
    const EPS: f64 = 1e-12;
    let n = route.lanes.len();
    let mut fixed: Vec<Option<f64>> = vec![None; port_m.len()];
    let mut coast: Vec<Option<(f64, f64)>> = vec![None; n];
    for (i, &lane) in route.lanes.iter().enumerate() {
        let ModuleKind::MarkingEngine {
            process_speed_mps: v,
            ..
        } = path.modules[path.lanes[lane].module].kind
        else {
            continue;
        };
        let (z0, z1) = (port_m[i], port_m[i + 1] + sheet_m);
        for (j, &x) in port_m.iter().enumerate() {
            if x >= z0 - EPS && x <= z1 + EPS {
                if fixed[j].is_some_and(|f| f != v) {
                    return None;
                }
                fixed[j] = Some(v);
            }
        }
        // The leg in which the trail leaves, if it leaves inside one.
        if let Some(k) = (i + 1..n).find(|&k| port_m[k] < z1 - EPS && port_m[k + 1] > z1 + EPS) {
            if coast[k].is_some_and(|(f, _)| f != v) {
                return None;
            }
            coast[k] = Some((v, z1 - port_m[k]));
        }
    }
    Some(Imaging { fixed, coast })
}

/// The shortest duration of a CAIF transfer over `ds` from `v0` to `vf`
/// that coasts at `v0` for the first `d` metres (until the trail has left
/// an engine), or `None` if no such CAIF transfer exists.
///
/// With `τ0` the first coast and a ramp of `|Δv|/a_max`, `Δs = v0 τ0 +
/// (v0 + vf)|Δv|/(2 a_max) + vf τ1` (the area under the speed curve, as in
/// `control::caif`). Speeding up, the ramp moves later as `Δt` grows:
/// `τ0 ≥ d/v0` holds from `Δt = (Δs + δ + Δv d/v0)/vf` on (`δ = Δv²/2a_max`),
/// and `Δt ≤ (Δs − δ)/v0` keeps the ramp inside the leg. Slowing down, the
/// shortest CAIF transfer coasts at `v0` first, for `Δs − (v0 + vf)|Δv|/2a_max`.
pub(super) fn coast_duration(v0: f64, vf: f64, ds: f64, d: f64, limits: &Limits) -> Option<f64> {
    let a = limits.a_max;
    let dv = vf - v0;
    if v0 <= 0.0 || d > ds {
        return None;
    }
    if dv.abs() <= 1e-12 * v0.max(1.0) {
        return Some(ds / v0);
    }
    let delta = dv * dv / (2.0 * a);
    if dv > 0.0 {
        let t = (ds + delta).max(ds + delta + dv * d / v0) / vf;
        (v0 * t + delta <= ds * (1.0 + 1e-12)).then_some(t)
    } else {
        let ramp_m = (v0 + vf) * -dv / (2.0 * a);
        (ds - ramp_m >= d - 1e-12 * ds).then_some((ds + delta) / v0)
    }
}

/// Whether the CAIF transfer over `ds` from `v0` to `vf` in `dt` is
/// feasible and coasts at `v0` for at least its first `d` metres.
pub(super) fn coasts(v0: f64, vf: f64, ds: f64, d: f64, dt: f64, limits: &Limits) -> bool {
    let Ok(tr) = Transfer::new(Waypoint::new(0.0, 0.0, v0), Waypoint::new(dt, ds, vf)) else {
        return false;
    };
    let plan = tr.caif(limits);
    plan.feasible(limits) && plan.switch.is_none_or(|(on, _)| v0 * on >= d - 1e-12 * ds)
}

/// Boundary speeds: caps from the nips, fixed process speeds, rest at the
/// feeder, then forward and backward acceleration passes (a leg that first
/// coasts after an engine changes speed only over what is left of it).
pub(super) fn speed_profile(
    route: &Route,
    path: &PaperPath,
    grip: &[Limits],
    fixed: &[Option<f64>],
    coast: &[Option<(f64, f64)>],
) -> Option<Vec<f64>> {
    let n = route.lanes.len();
    let mut v: Vec<f64> = (0..=n)
        .map(|j| {
            let cap = |i: usize| {
                let lane = &path.lanes[route.lanes[i]];
                let nominal = lane
                    .transit_ns
                    .map_or(f64::INFINITY, |t| lane.length_m / (t.max(1) as f64 * 1e-9));
                grip[i].v_max.min(nominal)
            };
            let before = if j > 0 { cap(j - 1) } else { f64::INFINITY };
            let after = if j < n { cap(j) } else { f64::INFINITY };
            fixed[j].unwrap_or(before.min(after))
        })
        .collect();
    v[0] = 0.0;
    let reach = |v: f64, i: usize| {
        let free = path.lanes[route.lanes[i]].length_m - coast[i].map_or(0.0, |c| c.1);
        (v * v + 2.0 * grip[i].a_max * free.max(0.0)).sqrt()
    };
    for j in 1..=n {
        v[j] = v[j].min(reach(v[j - 1], j - 1));
    }
    for j in (0..n).rev() {
        v[j] = v[j].min(reach(v[j + 1], j));
    }
    for (j, f) in fixed.iter().enumerate() {
        if let Some(f) = f
            && (v[j] - f).abs() > 1e-9 * f.max(1.0)
        {
            return None;
        }
    }
    Some(v)
}

#[cfg(test)]
mod tests {
    use super::coast_duration;
    use control::{Limits, Transfer, Waypoint};

    /// The CAIF plan of the duration found coasts at least `d` first and is
    /// feasible; a duration 1 % shorter coasts less (speeding up) or is
    /// not a CAIF transfer at all.
    #[test]
    fn the_coast_covers_the_distance_and_no_less_time_does() {
        let limits = Limits {
            a_max: 10.0,
            v_max: 1.5,
        };
        for &(v0, vf, ds, d) in &[
            (0.5, 1.0, 0.21, 0.169),
            (0.5, 1.5, 0.30, 0.10),
            (0.5, 0.3, 0.25, 0.2),
            (0.7, 0.3, 0.20, 0.1),
        ] {
            let t = coast_duration(v0, vf, ds, d, &limits).expect("a CAIF transfer");
            let tr = Transfer::new(Waypoint::new(0.0, 0.0, v0), Waypoint::new(t, ds, vf))
                .expect("a transfer");
            let plan = tr.caif(&limits);
            assert!(plan.feasible(&limits), "{v0} -> {vf} over {ds} in {t}");
            let (on, _) = plan.switch.expect("a speed change");
            assert!(v0 * on >= d - 1e-9, "coasts {} m of {d}", v0 * on);
            if vf > v0 {
                let short =
                    Transfer::new(Waypoint::new(0.0, 0.0, v0), Waypoint::new(0.99 * t, ds, vf))
                        .expect("a transfer")
                        .caif(&limits);
                let coasts = short.switch.map_or(0.0, |(on, _)| v0 * on);
                assert!(coasts < d || !short.feasible(&limits));
            }
        }
        // No room left to reach the speed: no transfer.
        assert_eq!(coast_duration(0.5, 1.5, 0.21, 0.2, &limits), None);
        assert_eq!(coast_duration(0.9, 0.1, 0.1, 0.09, &limits), None);
    }
}
