//! Cyclic plans for repeating jobs (modulo scheduling).
//!
//! A job's sheets are known when it arrives. When their kinds repeat with a
//! short period, the planner first finds a *cycle*: one candidate per slot
//! of `m` consecutive sheets and their feed offsets, such that the cycle
//! repeated every `T` collides neither with itself nor with its own copies,
//! and its sheets leave in page order, cycle after cycle. `T` starts at the
//! throughput bound's period of `m` sheets and grows (1 % steps, to 64 %
//! over it) until a greedy placement of the slots in a modulo reservation
//! table succeeds, from any slot in page order or the slowest kinds first. The grid is anchored so
//! that no sheet of the first cycle is due before its release, nor the first
//! sheet at the tray before the sheets already planned to its output, nor
//! any sheet of the first cycles on a resource a planned sheet still holds
//! (a cycle may start mid-job, once the job has the printer to itself).
//!
//! Sheet-by-sheet greedy planning packs each sheet as early as it can and so
//! over-fills resources that later passes of the same route need (a duplex
//! sheet's second pass meets the first passes of the sheets fed after it):
//! the stream then stalls for seconds. The cycle is a steady state chosen
//! with those later passes in view. Planning a sheet of the job then fits
//! its slot's candidate no earlier than its place on the cycle's grid
//! (still against the real reservations, so nothing is ever double-booked).

mod anchor;
mod assign;
mod complex;
mod kinds;
mod layout;
mod search;
#[cfg(test)]
mod tests;

use super::{BuiltinPlanner, Candidate, Choice};
use crate::request::SheetRequest;
use layout::Layout;
use std::sync::Arc;
use topology::ModuleIx;

/// Origin of the modulo table, ns: far from zero so that copies of the
/// cycle shifted back by several periods stay positive.
const ORIGIN: u64 = 1_000_000_000_000;

/// Longest period tried: `T = T_bound · (1 + STEPS / 100)`.
const STEPS: u64 = 64;

/// Fits the greedy period scan of one cycle size may try: past it no
/// longer period is tried (a 16-sheet pattern otherwise spent 5.9 s on its
/// job's first sheet; the mixed job's scan takes 136 000). Counted, not
/// timed, so the cycle is the same on every machine.
const GREEDY_FITS: usize = 250_000;

/// Candidates per slot considered for the cycle.
const CANDIDATES: usize = 64;

/// Longest route time of a cycle's candidates, as a multiple of the
/// slot's fastest (numerator, denominator): 1.5.
const LONGEST: (u64, u64) = (3, 2);

/// The wall-clock planning deadline, if the configuration sets one: the
/// cycle search at a job's arrival counts as that sheet's planning, so past
/// the deadline it takes the best cycle found so far, or none.
#[derive(Clone, Copy)]
pub(super) struct Deadline(Option<Started>);

/// A clock (ns), the time read at the start, and the budget (ns).
#[derive(Clone, Copy)]
struct Started {
    clock: fn() -> u64,
    t0: u64,
    budget: u64,
}

impl Deadline {
    fn start(deadline: Option<(fn() -> u64, u64)>) -> Self {
        Deadline(deadline.map(|(clock, budget)| Started {
            clock,
            t0: clock(),
            budget,
        }))
    }

    fn passed(&self) -> bool {
        self.0
            .is_some_and(|s| (s.clock)().saturating_sub(s.t0) > s.budget)
    }
}

/// A slot placed in the modulo table: candidate, segment shifts, tray time.
type Placed = (Arc<Candidate>, Vec<u64>, u64);

/// A cycle of a job: candidate and relative feed per slot, and the period.
#[derive(Clone, Debug)]
pub(super) struct Cycle {
    /// Period of `slots.len()` sheets, ns.
    pub period: u64,
    /// Per slot: the candidate and its segment shifts relative to slot 0's
    /// feed (signed: a duplex slot may be fed before slot 0).
    pub slots: Vec<(Arc<Candidate>, Vec<i64>)>,
    /// Feed of slot 0 in cycle 0: set so that no sheet of the first cycle
    /// is due before its release. The grid never moves: a sheet that cannot
    /// be placed on it is fitted as early as it can after it.
    pub base: Option<i64>,
    /// The job's first page on the cycle (slot 0 of cycle 0): 0, or the
    /// page from which the job has the printer to itself.
    pub start: usize,
}

impl Cycle {
    /// Slot and cycle number of the job's `k`-th sheet, if it is on the cycle.
    pub fn slot(&self, k: usize) -> Option<(usize, i64)> {
        let (m, k) = (self.slots.len(), k.checked_sub(self.start)?);
        Some((k % m, (k / m) as i64))
    }

    /// Grid times of the job's `k`-th sheet's segments (feed first), if the
    /// grid is anchored and they are not before time zero.
    pub fn grid(&self, k: usize) -> Option<Vec<u64>> {
        let (j, q) = self.slot(k)?;
        let feed0 = self.base? + q * self.period as i64;
        self.slots[j]
            .1
            .iter()
            .map(|&x| u64::try_from(feed0 + x).ok())
            .collect()
    }
}

impl BuiltinPlanner<'_> {
    /// The jobs planned on a cycle: (job, sheets per cycle, period ns, first
    /// page on the cycle).
    pub fn cycles(&self) -> Vec<(usize, usize, u64, usize)> {
        let mut out: Vec<_> = self
            .cycles
            .iter()
            .map(|(&job, c)| (job, c.slots.len(), c.period, c.start))
            .collect();
        out.sort_unstable();
        out
    }

    /// Finds a cycle for `slots` (one request per slot, in page order)
    /// towards `output`, its period searched from `t_bound` up.
    pub(super) fn find_cycle(
        &mut self,
        slots: &[SheetRequest],
        output: ModuleIx,
        t_bound: u64,
        deadline: Deadline,
    ) -> Option<Cycle> {
        // The quickest candidates of each slot (they are sorted by route
        // time), none over [`LONGEST`] times the fastest's time: a much
        // longer route (a duplex sheet round the return path when the
        // engines can turn it over) holds far more of the printer for the
        // same sheet, yet, fed early, it often finishes first and the
        // earliest-finishing fits take it (on the mixed job 3.281 s
        // without them, 3.329 s with).
        let cands: Vec<Vec<Arc<Candidate>>> = slots
            .iter()
            .map(|r| {
                let all = self.candidates(r, output);
                // No candidate at all: the slot stays empty (no cycle).
                let fastest = all.iter().map(|c| c.tray_ns).min().unwrap_or(0);
                all.into_iter()
                    .filter(|c| c.tray_ns <= fastest.saturating_mul(LONGEST.0) / LONGEST.1)
                    .take(CANDIDATES)
                    .collect()
            })
            .collect();
        if cands.iter().any(Vec::is_empty) {
            return None;
        }
        // The first period that places greedily, in 1 % steps over the
        // bound: every step, since placement is not monotone in the period
        // (a coarser scan refined below its first success missed periods 3 %
        // shorter, and with the search after it, 5 % on the one-engine mono
        // duplex job). Past the deadline no further placement is tried.
        let at = |k: u64| t_bound.saturating_add(t_bound.saturating_mul(k) / 100);
        // With the rests after the last image too: without them the mixed
        // job places greedily at 3.425 s rather than 3.641 s, but its search
        // ends at the same period and the mixed job with the engines'
        // inverting exits failed loses 7 % (130.6 against 141.1 ppm, measured
        // before the candidates came quickest first over all feeders).
        let mut fits = GREEDY_FITS;
        let mut greedy = None;
        for k in 0..=STEPS {
            if fits == 0 {
                break;
            }
            if let Some(c) = self.place_cycle(&cands, at(k), deadline, &mut fits) {
                greedy = Some((k, c));
                break;
            }
        }
        // Then the depth-first search, downwards from just below it.
        let top = greedy.as_ref().map_or(STEPS + 1, |(k, _)| *k);
        let mut best = greedy.map(|(_, c)| c);
        // One step below it first: if that does not place, the search
        // ends. Then strides of [`search::STRIDE`] steps while periods
        // place, halved at each that does not, down to one step.
        // The search is deterministic: a step that missed is not tried again.
        let (mut k, mut stride, mut missed) = (top, 1, None);
        while stride > 0 && k > 0 && !deadline.passed() && self.config.cycle_search > 0 {
            let next = k.saturating_sub(stride);
            if missed.is_some_and(|m| next <= m) {
                stride /= 2;
                continue;
            }
            match self.search_cycle(&cands, at(next), deadline) {
                Some(c) => {
                    best = Some(c);
                    (k, stride) = (next, if k == top { search::STRIDE } else { stride });
                }
                None => {
                    missed = Some(next);
                    stride = if k == top { 0 } else { stride / 2 };
                }
            }
        }
        // Then other engine assignments, round slower routes ([`assign`]),
        // for a cycle from the job's first page: one started mid-job is
        // anchored among sheets in flight, which slots fed far ahead on
        // long routes meet (the default scenario's duplex job: 102.9 ppm on
        // such a cycle 2.5 % shorter, against 123.1).
        let from_first_page = slots.first().is_some_and(|r| r.id.page == 0);
        let explore = self.config.cycle_search > 0 && self.config.cycle_assignments > 0;
        let best = match best {
            Some(c) if explore && from_first_page => {
                let wide = self.assignable(slots, output);
                Some(self.assign_engines(&wide, t_bound, (c, k), deadline))
            }
            other => other,
        };
        best.map(|c| self.without_tails(&cands, c, deadline))
    }

    /// Each slot's candidates up to [`assign::LONGEST`] times its quickest.
    fn assignable(&mut self, slots: &[SheetRequest], output: ModuleIx) -> Vec<Vec<Arc<Candidate>>> {
        let (num, den) = assign::LONGEST;
        slots
            .iter()
            .map(|r| {
                let all = self.candidates(r, output);
                let fastest = all.iter().map(|c| c.tray_ns).min().unwrap_or(0);
                let limit = fastest.saturating_mul(num) / den;
                all.into_iter().filter(|c| c.tray_ns <= limit).collect()
            })
            .collect()
    }

    /// `cycle`, or else one at its period in which no sheet waits after its
    /// last image, if one places. A job whose cycle starts mid-job (its grid
    /// moved past the sheets in flight) ran slower on such a cycle than on
    /// one of the same period without those waits (the default scenario's
    /// duplex job: 121.5 against 123.1 ppm).
    fn without_tails(
        &self,
        cands: &[Vec<Arc<Candidate>>],
        cycle: Cycle,
        deadline: Deadline,
    ) -> Cycle {
        if !cycle.slots.iter().any(|(c, _)| c.tail) {
            return cycle;
        }
        let Some(plain) = Self::without_tail_rests(cands) else {
            return cycle;
        };
        let searched = || {
            (self.config.cycle_search > 0)
                .then(|| self.search_cycle(&plain, cycle.period, deadline))
                .flatten()
        };
        self.place_cycle(&plain, cycle.period, deadline, &mut GREEDY_FITS.clone())
            .or_else(searched)
            .unwrap_or(cycle)
    }

    /// Each slot's candidates without the rests after the last image, or
    /// `None` if a slot would have none.
    fn without_tail_rests(cands: &[Vec<Arc<Candidate>>]) -> Option<Vec<Vec<Arc<Candidate>>>> {
        let plain: Vec<Vec<Arc<Candidate>>> = cands
            .iter()
            .map(|cs| cs.iter().filter(|c| !c.tail).cloned().collect())
            .collect();
        (!plain.iter().any(Vec::is_empty)).then_some(plain)
    }

    /// Page order from each slot in turn (a cycle has no first sheet), then
    /// the slowest kinds (duplex) first.
    fn orders(cands: &[Vec<Arc<Candidate>>]) -> Vec<Vec<usize>> {
        let m = cands.len();
        let mut orders: Vec<Vec<usize>> = (0..m)
            .map(|r| (0..m).map(|k| (r + k) % m).collect())
            .collect();
        let mut slow_first: Vec<usize> = (0..m).collect();
        slow_first.sort_by_key(|&j| std::cmp::Reverse(cands[j][0].tray_ns));
        orders.push(slow_first);
        orders
    }

    /// The depth-first search of [`search`] at `period`, in each slot order.
    fn search_cycle(
        &self,
        cands: &[Vec<Arc<Candidate>>],
        period: u64,
        deadline: Deadline,
    ) -> Option<Cycle> {
        let layout = Layout::of(cands, period);
        let empty = self.reservations.emptied();
        Self::orders(cands)
            .iter()
            .take_while(|_| !deadline.passed())
            .find_map(|order| {
                let mut placed = vec![None; cands.len()];
                let mut s = search::Search {
                    cands,
                    layout: &layout,
                    order,
                    budget: self.config.cycle_search,
                };
                s.place(&empty, &mut placed, 0)
                    .then(|| layout.cycle(placed))
                    .flatten()
            })
    }

    /// Places the slots in a modulo table of `period`, in page order from
    /// some slot or else with the slowest kinds (duplex) first, or `None`;
    /// each fit tried counts against `fits`, and none is tried past it.
    fn place_cycle(
        &self,
        cands: &[Vec<Arc<Candidate>>],
        period: u64,
        deadline: Deadline,
        fits: &mut usize,
    ) -> Option<Cycle> {
        Self::orders(cands)
            .iter()
            .take_while(|_| !deadline.passed())
            .find_map(|order| self.place_in_order(cands, period, order, fits))
    }

    /// Places slot after slot in `order`, each at its earliest fit that
    /// leaves the tray between its neighbours in page order (one output
    /// spacing per slot not yet placed between them).
    fn place_in_order(
        &self,
        cands: &[Vec<Arc<Candidate>>],
        period: u64,
        order: &[usize],
        fits: &mut usize,
    ) -> Option<Cycle> {
        let m = cands.len();
        let mut table = self.reservations.emptied();
        let layout = Layout::of(cands, period);
        let mut placed: Vec<Option<Placed>> = vec![None; m];
        for &j in order {
            let (lo, hi) = layout.window(&placed, j)?;
            let mut best: Option<(u64, u32, Vec<u64>, &Arc<Candidate>)> = None;
            for c in &cands[j] {
                // Finishing after the best so far it would be skipped: the
                // fit gives up there.
                let tray_max = best.as_ref().map_or(u64::MAX, |b| b.0);
                *fits = fits.checked_sub(1)?;
                let Some((done, shifts)) = layout.fit(&table, c, (lo, hi), tray_max) else {
                    continue;
                };
                if best.as_ref().is_some_and(|b| (b.0, b.1) <= (done, c.waste)) {
                    continue;
                }
                best = Some((done, c.waste, shifts, c));
            }
            let (done, _, shifts, c) = best?;
            layout.commit(&mut table, c, &shifts);
            placed[j] = Some((Arc::clone(c), shifts, done));
        }
        layout.cycle(placed)
    }
}

impl BuiltinPlanner<'_> {
    /// The cycle's candidate for `r` on its grid time (or fitted after it);
    /// `None` when `r`'s job has no cycle.
    pub(super) fn cyclic(&mut self, r: &SheetRequest) -> Option<Choice> {
        let start = self.cycles.get(&r.id.job)?.start;
        if r.id.page == start {
            self.anchor_after_tray(r.id.job);
            self.anchor_clear(r.id.job);
        }
        let cycle = self.cycles.get(&r.id.job)?;
        let (j, _) = cycle.slot(r.id.page)?;
        let c = Arc::clone(&cycle.slots[j].0);
        if !self.allowed_outputs(r).contains(&c.output) || !kinds::serves(&c.marks, &r.marks) {
            return None;
        }
        let order = self
            .last_arrival
            .get(&c.output)
            .map_or(0, |&l| (l + 1).saturating_sub(c.tray_ns));
        // On the grid exactly (every segment where the cycle put it) if the
        // real reservations allow it; else the earliest fit after the grid.
        let on_grid = cycle.grid(r.id.page);
        let grid_last = on_grid.as_ref().and_then(|sh| sh.last().copied());
        let exact = on_grid.filter(|sh| {
            sh[0] >= r.release_ns
                && sh[sh.len() - 1] >= order
                && c.compiled
                    .iter()
                    .zip(&c.hold_segs)
                    .all(|(h, &(a, b))| self.reservations.conflict_split(h, sh[a], sh[b]).is_none())
        });
        let shifts = match exact {
            Some(sh) => sh,
            None => {
                let t_min = r.release_ns.max(order).max(grid_last.unwrap_or(0));
                self.fit(&c, r.release_ns, t_min)
            }
        };
        let choice = Choice {
            candidate: c,
            shifts,
            evaluations: 1,
            cut: false,
        };
        Some(choice)
    }

    /// Looks ahead at a whole job (its requests in page order, known when
    /// it arrives), or at the rest of it from the page at which it has the
    /// printer to itself: when the kinds of these sheets repeat, plans them
    /// on a cycle (modulo scheduling; see the crate docs) instead of sheet by sheet.
    pub fn anticipate(&mut self, job: &[SheetRequest]) {
        let start = job[0].id.page;
        if !job.iter().enumerate().all(|(i, r)| r.id.page == start + i) {
            return;
        }
        let Some(&output) = self.allowed_outputs(&job[0]).first() else {
            return;
        };
        // The pattern of kinds, and one of at most 8 up to inks (see
        // [`kinds`]) when the kinds repeat with none or a longer one: the
        // shorter period per sheet wins.
        let patterns = self.slot_kinds(job);
        // Their candidates first (those for cycles only are built when a
        // cycle first asks): building them is not searching, so the
        // deadline starts after it. A cycle's slots are its first
        // `p · ⌈8/p⌉ < p + 8` sheets as printed.
        for kinds in &patterns {
            let first = &job[..job.len().min(kinds.len() + 8)];
            for r in &kinds::printed(first, kinds) {
                let _ = self.candidates(r, output);
            }
        }
        let deadline = Deadline::start(self.config.deadline);
        let mut best: Option<(f64, Cycle)> = None;
        for kinds in patterns {
            self.cycle_on(job, &kinds, output, deadline, &mut best);
        }
        if let Some((_, mut c)) = best {
            // Anchor the grid so that no sheet of the first cycle is due
            // before its release (a duplex slot is fed before slot 0).
            let base = (0..c.slots.len())
                .map(|j| job[j].release_ns as i64 - c.slots[j].1[0])
                .max();
            c.base = base;
            c.start = start;
            self.cycles.insert(job[0].id.job, c);
        }
    }

    /// The cycles of 4 and 8 slots or more (multiples of the pattern) for
    /// `job` on the slot kinds `kinds`: `best` (period per sheet, cycle)
    /// becomes the one with the shorter period per sheet.
    fn cycle_on(
        &mut self,
        job: &[SheetRequest],
        kinds: &[SheetRequest],
        output: ModuleIx,
        deadline: Deadline,
        best: &mut Option<(f64, Cycle)>,
    ) {
        // The job as its cycle prints it (itself when its kinds repeat
        // exactly): slot j of a cycle is its j-th sheet, with its slot's inks.
        let p = kinds.len();
        let printed = kinds::printed(job, kinds);
        let bound =
            crate::bound::throughput_bound(self.path, &printed, self.config.min_gap_m, &self.avoid);
        if !(bound.sheets_per_min.is_finite() && bound.sheets_per_min > 0.0) {
            return;
        }
        let per_sheet = 60e9 / bound.sheets_per_min;
        // Longer cycles leave more room to alternate engines and routes.
        let mut tried = Vec::new();
        for slots in [4_usize, 8] {
            let m = p * slots.div_ceil(p);
            // A pattern of more than 4 sheets gives the same size twice.
            if tried.contains(&m) {
                continue;
            }
            tried.push(m);
            // Done once a cycle runs at the bound.
            let at_bound = best
                .as_ref()
                .is_some_and(|(r, _)| *r <= per_sheet * 1.000_001);
            if job.len() < 2 * m || at_bound {
                continue;
            }
            let t_bound = (m as f64 * per_sheet) as u64;
            if let Some(c) = self.find_cycle(&printed[..m], output, t_bound, deadline) {
                let rate = c.period as f64 / m as f64;
                if best.as_ref().is_none_or(|(r, _)| rate < *r) {
                    *best = Some((rate, c));
                }
            }
        }
    }
}

impl BuiltinPlanner<'_> {
    /// After a re-plan: when every sheet to plan again is of one job (in
    /// page order from its first), looks ahead at them as at a job that has
    /// the printer to itself (see [`BuiltinPlanner::anticipate`]), with the
    /// failed modules left out; `pending` comes back in page order.
    pub(super) fn anticipate_pending(&mut self, pending: &mut [SheetRequest]) {
        let Some(job) = pending.first().map(|r| r.id.job) else {
            return;
        };
        if !self.config.cycles || pending.iter().any(|r| r.id.job != job) {
            return;
        }
        pending.sort_by_key(|r| r.id.page);
        self.anticipate(pending);
    }
}
