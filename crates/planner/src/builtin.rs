//! The built-in planner: best-first search over candidate routes and
//! engine choices, each scheduled at its earliest conflict-free feed time.

use crate::plan::{PlanError, SheetPlan};
use crate::request::{PlannerConfig, SheetRequest};
use crate::reserve::{CompiledHold, Hold, Reservations, Resource};
use crate::shape::Shape;
use std::collections::HashMap;
use std::sync::Arc;

mod candidates;
mod cycle;
mod fit;
mod replan;
mod stream;
#[cfg(test)]
mod tests;
use fit::split_segments;
pub use stream::{plan_stream, plan_stream_timed};
use topology::{Junction, Mark, ModuleIx, ModuleKind, PaperPath, Route};

/// One way to serve a kind of sheet: route, engines, shape and holds.
#[derive(Clone, Debug)]
struct Candidate {
    route: Route,
    marks: Vec<Mark>,
    engines: Vec<ModuleIx>,
    output: ModuleIx,
    shape: Shape,
    /// The shape's holds (scarce resources first), compiled against the
    /// planner's resource index: the `Hold`s themselves are not kept.
    compiled: Vec<CompiledHold>,
    /// Holds within one segment (between waits), by segment: ranges of
    /// `compiled`, which [`split_segments`] orders segment by segment.
    segments: Vec<std::ops::Range<usize>>,
    /// Holds spanning waits: (index in `compiled`, segment of its start,
    /// segment of its end); they follow the segments' holds.
    bridging: Vec<(usize, usize, usize)>,
    /// Segment of each hold's start and end, parallel to `compiled`.
    hold_segs: Vec<(usize, usize)>,
    tray_ns: u64,
    /// Images made on an engine able to print more than they need (mono on
    /// a colour engine): they spend the scarcer capability, so among plans
    /// that complete at the same time the planner takes the one with fewer.
    waste: u32,
    /// Whether the sheet rests after its last image ([`crate::shape::Rest::Tail`]).
    tail: bool,
}

impl Candidate {
    /// The holds of segment `k` (between waits).
    fn segment(&self, k: usize) -> &[CompiledHold] {
        &self.compiled[self.segments[k].clone()]
    }

    /// The holds spanning waits, with the segments of their start and end.
    fn bridging(&self) -> impl Iterator<Item = (&CompiledHold, usize, usize)> {
        self.bridging
            .iter()
            .map(|&(i, a, b)| (&self.compiled[i], a, b))
    }
}

/// A sheet kind's candidates: (sides and colour of its images, feeder,
/// output, sheet length bits, the cycle-only ones).
type Key = (Vec<(bool, bool)>, Option<ModuleIx>, ModuleIx, u64, bool);

/// The built-in planner (see the crate docs for the algorithm).
pub struct BuiltinPlanner<'p> {
    path: &'p PaperPath,
    config: PlannerConfig,
    reservations: Reservations,
    last_arrival: HashMap<ModuleIx, u64>,
    lock: HashMap<ModuleIx, usize>,
    job_output: HashMap<usize, ModuleIx>,
    planned: HashMap<usize, usize>,
    cache: HashMap<Key, Vec<Arc<Candidate>>>,
    /// The candidates of a request's kind over all its feeders, quickest
    /// first, as [`BuiltinPlanner::candidates_with`] returns them (keyed by
    /// the request's own feeder, `None` for any, and whether cycles' are in).
    merged: HashMap<Key, Vec<Arc<Candidate>>>,
    committed: Vec<Committed>,
    /// The last end of a committed hold, ns (past the tray: nip gaps, trail).
    horizon: Option<u64>,
    avoid: Vec<ModuleIx>,
    cycles: HashMap<usize, cycle::Cycle>,
}

/// A committed sheet: its request and plan, and the candidate and segment
/// shifts it was placed at, from which a re-plan commits its holds again
/// (a copy of a sheet's few hundred holds, each with the lanes it
/// excludes, cost some 5 kB a sheet).
struct Committed {
    request: SheetRequest,
    plan: SheetPlan,
    candidate: Arc<Candidate>,
    shifts: Vec<u64>,
}

impl Committed {
    /// Commits the sheet's holds again into `res` (sharing the resource
    /// index its candidate was compiled against); the last end of its holds.
    fn commit_into(&self, res: &mut Reservations) -> Option<u64> {
        let c = &self.candidate;
        let mut last = None;
        for (h, &(a, b)) in c.compiled.iter().zip(&c.hold_segs) {
            res.commit_split(h, self.shifts[a], self.shifts[b]);
            last = last.max(Some(Reservations::span(h).1 + self.shifts[b]));
        }
        last
    }
}

/// A way to schedule one sheet: candidate, segment shifts and the search
/// effort spent.
struct Choice {
    candidate: Arc<Candidate>,
    shifts: Vec<u64>,
    evaluations: usize,
    cut: bool,
}

impl<'p> BuiltinPlanner<'p> {
    /// A planner for `path` with nothing committed.
    pub fn new(path: &'p PaperPath, config: PlannerConfig) -> Self {
        BuiltinPlanner {
            path,
            reservations: Reservations::default(),
            last_arrival: HashMap::new(),
            lock: HashMap::new(),
            job_output: HashMap::new(),
            planned: HashMap::new(),
            cache: HashMap::new(),
            merged: HashMap::new(),
            committed: Vec::new(),
            horizon: None,
            avoid: config.avoid.clone(),
            cycles: HashMap::new(),
            config,
        }
    }

    /// Builds the candidate routes of every kind of sheet in `requests`
    /// ahead of time (each kind once), so per-sheet planning only schedules.
    /// Those for cycles only are built when a cycle asks, for its output
    /// alone: built here for every output, they were two thirds of the
    /// planner's memory (the default scenario: 251 MB then).
    pub fn prepare(&mut self, requests: &[SheetRequest]) {
        for r in requests {
            let outputs = match (r.output, self.job_output.get(&r.id.job)) {
                (_, Some(&o)) => vec![o],
                (Some(o), None) => vec![o],
                (None, None) => self.outputs(),
            };
            for o in outputs {
                let _ = self.candidates_with(r, o, false);
            }
        }
    }

    /// Turns cycle planning on or off from now on (for jobs not yet on a
    /// cycle and for re-plans); see `PlannerConfig::cycles`.
    pub fn set_cycles(&mut self, on: bool) {
        self.config.cycles = on;
    }

    /// Plans committed so far, in planning order.
    pub fn plans(&self) -> impl Iterator<Item = &SheetPlan> {
        self.committed.iter().map(|c| &c.plan)
    }

    /// Whether the sheet's output is free for its job now (else it must
    /// wait until the job holding the output has all its sheets planned).
    pub fn output_free(&self, request: &SheetRequest) -> bool {
        !self.allowed_outputs(request).is_empty()
    }

    /// Whether some route and shape serves `request` at all (ignoring what
    /// is committed): a route that makes its images and reaches an output,
    /// on which every transfer passes its law's closed-form test. A kind of
    /// sheet that fails it can never be planned (for instance on a fixture
    /// whose lanes are too short for the sheet's speed changes).
    pub fn servable(&mut self, request: &SheetRequest) -> bool {
        let outputs = match request.output {
            Some(o) => vec![o],
            None => self.outputs(),
        };
        outputs
            .into_iter()
            .any(|o| !self.candidates_with(request, o, false).is_empty())
    }

    fn allowed_outputs(&self, r: &SheetRequest) -> Vec<ModuleIx> {
        let job = r.id.job;
        if let Some(&o) = self.job_output.get(&job) {
            return vec![o];
        }
        let free = |o: &ModuleIx| self.lock.get(o).is_none_or(|&j| j == job);
        match r.output {
            Some(o) if !self.avoid.contains(&o) => [o].into_iter().filter(free).collect(),
            Some(_) => Vec::new(),
            None => self.outputs().into_iter().filter(free).collect(),
        }
    }

    /// The outputs not failed (`PlannerConfig::avoid`): a sheet waits for
    /// a working one rather than being planned towards one it cannot reach.
    fn outputs(&self) -> Vec<ModuleIx> {
        let mut out = self
            .path
            .modules_where(|k| matches!(k, ModuleKind::Output { .. }));
        out.retain(|o| !self.avoid.contains(o));
        out
    }

    fn feeders(&self, r: &SheetRequest) -> Vec<Option<ModuleIx>> {
        match r.feeder {
            Some(f) => vec![Some(f)],
            None => self
                .path
                .modules_where(|k| matches!(k, ModuleKind::Feeder { .. }))
                .into_iter()
                .map(Some)
                .collect(),
        }
    }

    /// What a sheet holds, relative to its feed time: every nip from the
    /// lead reaching it until the trail passes it plus the gap; a director's
    /// gate (against its other lanes) while the sheet passes the half of the
    /// lane next to the lanes' junction ([`Junction`]: the entry of a split,
    /// the exit of a merge) plus the gap, or from lead in to trail out of a
    /// cross director, then the switch time; an inverter whole; an engine's imaging for its image time; the
    /// feeder for its feed interval; spaced or shared lanes (imports). On an
    /// imported machine its domain's exact holds replace nips and directors.
    fn holds(&self, shape: &Shape) -> Vec<Hold> {
        let mut holds = Vec::new();
        for (i, leg) in shape.legs.iter().enumerate() {
            let lane = &self.path.lanes[leg.lane];
            let m = lane.module;
            let gap_ns = |v: f64| (self.config.min_gap_m / v.max(0.05) * 1e9) as u64;
            // The gap at the lane's nominal speed (its slowest nip), not the
            // sheet's: a sheet coming to rest would otherwise make it huge.
            let nip_gap = gap_ns(self.path.nominal_speed(leg.lane));
            // An imported machine's exact holds say what its domain lets
            // lanes share: the fixture's nips and directors add nothing.
            let exact = self.config.imported.is_some();
            for (k, nip) in lane.nips.iter().enumerate().filter(|_| !exact) {
                let at = shape.port_m[i] + nip.at_m;
                let (s, e) = (shape.time_at(at), shape.time_at(at + shape.sheet_m));
                holds.push(Hold::new(
                    Resource::Nip(leg.lane, k),
                    s,
                    e.saturating_add(nip_gap),
                ));
            }
            let enter = shape.time_at(shape.port_m[i]);
            let leave = shape.time_at(shape.port_m[i + 1] + shape.sheet_m);
            match self.path.modules[m].kind {
                ModuleKind::Director { .. } if exact => {}
                ModuleKind::Director { switch_time_ms, .. } => {
                    let others = self.path.modules[m]
                        .lanes
                        .iter()
                        .map(|&l| self.path.lanes[l].index)
                        .filter(|&j| j != lane.index)
                        .map(|j| Resource::DirectorLane(m, j))
                        .collect();
                    // The gate guards the lanes' junction and the half of
                    // the lane next to it (where the lanes are close):
                    // held while the sheet passes that half, plus the gap,
                    // then the switch.
                    let passing = |from: f64, to: f64| {
                        let tail = shape.time_at(to + shape.sheet_m) + nip_gap;
                        (shape.time_at(from), tail)
                    };
                    let (a, b) = (shape.port_m[i], shape.port_m[i + 1]);
                    let half = 0.5 * (b - a);
                    let (start, end) = match self.path.junction(leg.lane) {
                        Junction::Entry => passing(a, a + half),
                        Junction::Exit => passing(b - half, b),
                        Junction::Within => (enter, leave),
                    };
                    holds.push(Hold {
                        resource: Resource::DirectorLane(m, lane.index),
                        start,
                        end: end + topology::ms_to_ns(switch_time_ms),
                        excludes: others,
                    });
                }
                ModuleKind::Inverter { .. } => {
                    // The dwell is in the shape already (in the lead's
                    // transfer across the inverter, or in the one after the
                    // sheet's rest): held from lead in to trail out, plus the gap.
                    let end = leave + nip_gap + leg.held_dwell_ns;
                    holds.push(Hold::new(Resource::Module(m), enter, end));
                }
                ModuleKind::MarkingEngine { image_time_ms, .. } => {
                    holds.push(Hold::new(
                        Resource::Imaging(m),
                        enter,
                        enter + topology::ms_to_ns(image_time_ms).max(1),
                    ));
                }
                ModuleKind::Feeder {
                    feed_interval_ms, ..
                } if i == 0 => {
                    holds.push(Hold::new(
                        Resource::Feed(m),
                        0,
                        topology::ms_to_ns(feed_interval_ms).max(1),
                    ));
                }
                _ => {}
            }
            let rules = self.config.imported.as_deref();
            if let Some(exact) = crate::imported::lane_holds(rules, leg.lane, enter) {
                holds.extend(exact);
            } else if let Some(spacing) = lane.min_spacing_ns {
                let key = lane
                    .resource
                    .clone()
                    .map_or(Resource::Lane(leg.lane), Resource::Shared);
                holds.push(Hold::new(key, enter, enter + spacing.max(1)));
            } else if let Some(r) = &lane.resource {
                holds.push(Hold::new(
                    Resource::Shared(r.clone()),
                    enter,
                    leave + gap_ns(leg.v_out),
                ));
            }
        }
        holds
    }

    fn commit(
        &mut self,
        r: &SheetRequest,
        c: &Arc<Candidate>,
        shifts: Vec<u64>,
        evaluations: usize,
        fallback: bool,
    ) -> SheetPlan {
        let t0 = shifts[0];
        for (ch, &(a, b)) in c.compiled.iter().zip(&c.hold_segs) {
            self.reservations.commit_split(ch, shifts[a], shifts[b]);
        }
        let last_end = c.compiled.iter().zip(&c.hold_segs);
        let last_end = last_end.map(|(h, &(_, b))| Reservations::span(h).1 + shifts[b]);
        self.horizon = self.horizon.max(last_end.max());
        let done = shifts.last().copied().unwrap_or(t0) + c.tray_ns;
        self.last_arrival.insert(c.output, done);
        self.lock.insert(c.output, r.id.job);
        self.job_output.insert(r.id.job, c.output);
        let n = self.planned.entry(r.id.job).or_insert(0);
        *n += 1;
        if *n >= r.job_sheets {
            self.lock.remove(&c.output);
        }
        // Port j lies in the segment after every wait at a port before it.
        let seg = |j: usize| c.shape.buffers.iter().filter(|&&b| b < j).count();
        let waypoints = c.shape.port_waypoints(|j| shifts[seg(j)]);
        let transfers = c.shape.transfer_checks();
        // The sheet's own inks: a cycle's slot may print mono where its
        // candidate was chosen for colour (the same engines and holds).
        let mut route = c.route.clone();
        for (_, m) in &mut route.marks {
            if let Some(w) = r.marks.iter().find(|w| w.side == m.side) {
                m.ink = w.ink;
            }
        }
        let marks = route.marks.iter().map(|(_, m)| *m).collect();
        let plan = SheetPlan {
            id: r.id,
            route,
            marks,
            engines: c.engines.clone(),
            output: c.output,
            waypoints,
            transfers,
            feed_ns: t0,
            done_ns: done,
            fallback,
            evaluations,
        };
        self.committed.push(Committed {
            request: r.clone(),
            plan: plan.clone(),
            candidate: Arc::clone(c),
            shifts,
        });
        plan
    }

    /// The sheet-by-sheet choice: the earliest completion over candidates
    /// (best-first, within the evaluation budget), fewer wasted images on ties.
    fn greedy(&mut self, r: &SheetRequest) -> Result<Choice, PlanError> {
        let outputs = self.allowed_outputs(r);
        if outputs.is_empty() {
            return Err(self.no_route(r, "its output is held by another unfinished job"));
        }
        let mut cands: Vec<(u64, Arc<Candidate>)> = Vec::new();
        for o in outputs {
            let last = self.last_arrival.get(&o).copied();
            for c in self.candidates_with(r, o, false) {
                let t_min = last.map_or(r.release_ns, |l| {
                    r.release_ns.max((l + 1).saturating_sub(c.tray_ns))
                });
                cands.push((t_min, c));
            }
        }
        if cands.is_empty() {
            // Count the sheet as done for its job so its output is not held forever.
            let n = self.planned.entry(r.id.job).or_insert(0);
            *n += 1;
            if *n >= r.job_sheets {
                self.lock.retain(|_, j| *j != r.id.job);
            }
            return Err(self.no_route(r, "no engine combination and output reachable"));
        }
        // Best-first by a lower bound on completion: the last segment cannot
        // start before t_min, nor before its scarcest holds (sorted first)
        // fit on their own; so stop once the best found beats the next bound.
        // With nothing committed the bound is `t_min` itself: skip reading
        // the candidates' holds (hundreds of them, cold in memory).
        let empty = self.reservations.is_empty();
        let mut cands: Vec<(u64, u64, Arc<Candidate>)> = cands
            .into_iter()
            .map(|(t_min, c)| {
                let last = c.segment(c.segments.len() - 1);
                let quick = if empty {
                    t_min
                } else {
                    self.reservations
                        .earliest(&last[..last.len().min(4)], t_min)
                };
                (quick + c.tray_ns, t_min, c)
            })
            .collect();
        cands.sort_by_key(|(lb, _, c)| (*lb, c.tray_ns));
        let budget = if self.config.max_evaluations == 0 {
            usize::MAX
        } else {
            self.config.max_evaluations
        };
        let mut best: Option<(u64, u32, Vec<u64>, usize)> = None;
        let mut evaluations = 0;
        let mut cut = false;
        let started = self
            .config
            .deadline
            .map(|(clock, budget)| (clock, clock(), budget));
        for (k, (lb, t_min, c)) in cands.iter().enumerate() {
            // Equal completions may still differ in waste: stop only past them.
            if best.as_ref().is_some_and(|(done, _, _, _)| *done < *lb) {
                break;
            }
            let late = started
                .is_some_and(|(clock, t, b)| evaluations > 0 && clock().saturating_sub(t) > b);
            if evaluations == budget || late {
                cut = true;
                break;
            }
            evaluations += 1;
            let shifts = self.fit(c, r.release_ns, *t_min);
            let done = shifts.last().copied().unwrap_or(0) + c.tray_ns;
            if best
                .as_ref()
                .is_none_or(|(d, w, _, _)| (done, c.waste) < (*d, *w))
            {
                best = Some((done, c.waste, shifts, k));
            }
        }
        // The first candidate is always evaluated (the budget is ≥ 1 and the
        // deadline only stops after one evaluation); should that ever change,
        // the sheet is reported unplanned rather than a panic.
        let Some((_, _, shifts, k)) = best else {
            return Err(self.no_route(r, "no candidate was evaluated"));
        };
        Ok(Choice {
            candidate: Arc::clone(&cands[k].2),
            shifts,
            evaluations,
            cut,
        })
    }

    fn no_route(&self, r: &SheetRequest, why: &str) -> PlanError {
        PlanError::NoRoute {
            job: r.id.job,
            page: r.id.page,
            why: why.to_string(),
        }
    }
}
