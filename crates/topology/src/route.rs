//! Routes: from a feeder, through the marking a sheet needs, to an output.
//!
//! A sheet leaves its feeder with the side the feeder `presents` (default
//! front) facing the engines. Every inverting lane turns it over; every lane of a marking engine may image the
//! side facing it with an ink the engine can print. A [`RouteRequest`] lists
//! the images in order (front, then back for duplex); the search is Dijkstra
//! over `(port, images done, side facing)` with the lane's nominal transit
//! time as cost, so it returns the fastest route, deterministically (ties go
//! to the lower lane index).

use crate::model::{LaneIx, ModuleIx, PaperPath, PortKind};
use crate::spec::{Ink, ModuleKind, Side};
use std::cmp::Reverse;
use std::collections::BinaryHeap;

/// One image a sheet needs.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct Mark {
    /// Side to image.
    pub side: Side,
    /// Ink of the image.
    pub ink: Ink,
}

impl Mark {
    /// The images of a sheet: its front in `front`, then its back in
    /// `back` if it is duplex.
    pub fn sheet(front: Ink, back: Option<Ink>) -> Vec<Mark> {
        let front = Mark {
            side: Side::Front,
            ink: front,
        };
        let back = back.map(|ink| Mark {
            side: Side::Back,
            ink,
        });
        std::iter::once(front).chain(back).collect()
    }
}

/// What a route must do.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct RouteRequest {
    /// Start at this feeder (any feeder if `None`).
    pub feeder: Option<ModuleIx>,
    /// End in this output (any output if `None`).
    pub output: Option<ModuleIx>,
    /// Images to make, in order.
    pub marks: Vec<Mark>,
    /// If not empty, image `i` must be made by engine `engines[i]`.
    pub engines: Vec<ModuleIx>,
    /// Modules the route must not enter (failed or jammed).
    pub avoid: Vec<ModuleIx>,
}

/// A route through the paper path.
#[derive(Clone, Debug, PartialEq)]
pub struct Route {
    /// Lanes in order, from a feeder's lane to an output's lane.
    pub lanes: Vec<LaneIx>,
    /// Distance from the route's start to the entry of each lane, m.
    pub starts_m: Vec<f64>,
    /// Total length, m.
    pub length_m: f64,
    /// Which lanes (positions in `lanes`) make which image.
    pub marks: Vec<(usize, Mark)>,
    /// Nominal transit time, ns.
    pub nominal_ns: u64,
}

/// A nip as seen along a route.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct NipOnRoute {
    /// Lane holding the nip.
    pub lane: LaneIx,
    /// Index of the nip in its lane.
    pub nip: usize,
    /// Position along the route, m.
    pub at_m: f64,
}

impl PaperPath {
    /// Nominal time to cross a lane, ns: its `transit_ms` if given, else its
    /// length at the engine's process speed, else at the slowest nip's v_max.
    pub fn nominal_lane_ns(&self, lane: LaneIx) -> u64 {
        let l = &self.lanes[lane];
        if let Some(t) = l.transit_ns {
            return t;
        }
        let speed = match self.modules[l.module].kind {
            ModuleKind::MarkingEngine {
                process_speed_mps, ..
            } => process_speed_mps,
            _ => l.nips.iter().map(|n| n.v_max).fold(f64::INFINITY, f64::min),
        };
        let speed = if speed.is_finite() && speed > 0.0 {
            speed
        } else {
            1.0
        };
        (l.length_m / speed * 1e9).round() as u64
    }

    /// The fastest route meeting `request`, if any.
    pub fn fastest_route(&self, request: &RouteRequest) -> Option<Route> {
        let k = request.marks.len() + 1;
        let state = |port: usize, done: usize, side: Side| {
            (port * k + done) * 2 + (side == Side::Back) as usize
        };
        let n = self.ports.len() * k * 2;
        let mut best = vec![u64::MAX; n];
        let mut back: Vec<Option<(usize, LaneIx, bool)>> = vec![None; n];
        let mut heap = BinaryHeap::new();
        for (p, port) in self.ports.iter().enumerate() {
            let lane = port.leaving.first().copied();
            let feeder_ok = lane.is_some_and(|l| {
                let m = self.lanes[l].module;
                request.feeder.is_none_or(|f| m == f) && !request.avoid.contains(&m)
            });
            if port.kind == PortKind::Source && feeder_ok {
                let presents = match lane.map(|l| &self.modules[self.lanes[l].module].kind) {
                    Some(ModuleKind::Feeder { presents, .. }) => *presents,
                    _ => Side::Front,
                };
                let s = state(p, 0, presents);
                best[s] = 0;
                heap.push(Reverse((0u64, s)));
            }
        }
        while let Some(Reverse((cost, s))) = heap.pop() {
            if cost > best[s] {
                continue;
            }
            let (port, done, side) = (
                s / 2 / k,
                s / 2 % k,
                if s % 2 == 1 { Side::Back } else { Side::Front },
            );
            if self.ports[port].kind == PortKind::Tray
                && done == k - 1
                && self.tray_accepts(port, side)
            {
                return Some(self.unwind(request, s, &back));
            }
            for &l in &self.ports[port].leaving {
                let lane = &self.lanes[l];
                if request.avoid.contains(&lane.module) {
                    continue;
                }
                if self.ports[lane.to].kind == PortKind::Tray
                    && request.output.is_some_and(|o| o != lane.module)
                {
                    continue;
                }
                let c = cost + self.nominal_lane_ns(l);
                let after = if lane.inverts { side.flip() } else { side };
                let mut relax =
                    |next: usize, marked: bool, heap: &mut BinaryHeap<Reverse<(u64, usize)>>| {
                        if c < best[next] {
                            best[next] = c;
                            back[next] = Some((s, l, marked));
                            heap.push(Reverse((c, next)));
                        }
                    };
                relax(state(lane.to, done, after), false, &mut heap);
                if let (Some(ink), Some(mark)) = (lane.marks, request.marks.get(done))
                    && mark.side == side
                    && ink.can_print(mark.ink)
                    && request.engines.get(done).is_none_or(|&e| e == lane.module)
                {
                    relax(state(lane.to, done + 1, after), true, &mut heap);
                }
            }
        }
        None
    }

    /// Whether the output owning tray `port` takes a sheet facing `side`.
    fn tray_accepts(&self, port: usize, side: Side) -> bool {
        let lane = self.ports[port].entering[0];
        match &self.modules[self.lanes[lane].module].kind {
            ModuleKind::Output {
                facing: Some(want), ..
            } => *want == side,
            _ => true,
        }
    }

    fn unwind(
        &self,
        request: &RouteRequest,
        goal: usize,
        back: &[Option<(usize, LaneIx, bool)>],
    ) -> Route {
        let mut steps = Vec::new();
        let mut s = goal;
        while let Some((prev, lane, marked)) = back[s] {
            steps.push((lane, marked));
            s = prev;
        }
        steps.reverse();
        let lanes: Vec<LaneIx> = steps.iter().map(|(l, _)| *l).collect();
        let mut marks = Vec::new();
        for (i, (_, marked)) in steps.iter().enumerate() {
            if *marked {
                marks.push((i, request.marks[marks.len()]));
            }
        }
        self.route_from_lanes(lanes, marks)
    }

    /// A route along the given lanes (consecutive lanes must share a port).
    pub fn route_from_lanes(&self, lanes: Vec<LaneIx>, marks: Vec<(usize, Mark)>) -> Route {
        let mut starts_m = Vec::with_capacity(lanes.len());
        let mut at = 0.0;
        let mut nominal_ns = 0;
        for &l in &lanes {
            starts_m.push(at);
            at += self.lanes[l].length_m;
            nominal_ns += self.nominal_lane_ns(l);
        }
        Route {
            lanes,
            starts_m,
            length_m: at,
            marks,
            nominal_ns,
        }
    }
}

impl Route {
    /// Lane and position within it of route position `s` (m), if on the route.
    pub fn locate(&self, s: f64) -> Option<(usize, f64)> {
        if !(0.0..=self.length_m).contains(&s) {
            return None;
        }
        let i = self
            .starts_m
            .partition_point(|&start| start <= s)
            .saturating_sub(1);
        Some((i, s - self.starts_m[i]))
    }

    /// Distance from the route's start to the entry port of lane `i`
    /// (`i = lanes.len()` gives the length), m.
    pub fn port_position(&self, i: usize) -> f64 {
        self.starts_m.get(i).copied().unwrap_or(self.length_m)
    }

    /// Every nip along the route, in order.
    pub fn nips(&self, path: &PaperPath) -> Vec<NipOnRoute> {
        let mut out = Vec::new();
        for (i, &lane) in self.lanes.iter().enumerate() {
            for (k, nip) in path.lanes[lane].nips.iter().enumerate() {
                out.push(NipOnRoute {
                    lane,
                    nip: k,
                    at_m: self.starts_m[i] + nip.at_m,
                });
            }
        }
        out
    }

    /// Nips gripping a sheet of length `sheet_m` whose lead edge is at route
    /// position `lead_m`: those between its trail and lead edges.
    pub fn gripping(&self, path: &PaperPath, lead_m: f64, sheet_m: f64) -> Vec<NipOnRoute> {
        let trail = lead_m - sheet_m;
        self.nips(path)
            .into_iter()
            .filter(|n| n.at_m >= trail && n.at_m <= lead_m)
            .collect()
    }
}
