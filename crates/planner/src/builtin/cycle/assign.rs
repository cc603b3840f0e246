//! Engine assignments tried after the depth-first search.
//!
//! The search branches over each slot's earliest-finishing fits, which are
//! nearly always its quickest routes, so a cycle keeps the engines those
//! routes take. On the PARC fixture that binds the mixed job of
//! `scenarios/mixed-long.ron`: its two colour-front duplex pages (two pages
//! apart) both image on engine-1 and turn over in engine-1's inverting exit,
//! which holds a sheet 1.07 s while the tray takes a page every 0.3 s, so
//! the cycle absorbs about half a second (2.874 s for 8 sheets). A slot's
//! slower routes through other engines (round the return path, turning the
//! sheet over there instead) relieve that inverter, but the search never
//! reaches them. So after it, the planner fixes an *engine assignment* per
//! slot (the engines that make its images, in order), one of the
//! assignments of the slot's candidates up to [`LONGEST`] times its
//! quickest, and searches that assignment's candidates one period step
//! below the best cycle so far, and further down while that places. Half
//! of `PlannerConfig::cycle_assignments` (default 12) go to a local search:
//! the best cycle's own assignment (first as it is, with all its
//! candidates up to [`LONGEST`]), then with one slot changed, slot by slot,
//! quicker alternatives first, the current one replaced by each that
//! places; the rest to draws from a fixed pseudo-random stream (biased to
//! quicker assignments). An assignment tried already, or whose engine
//! complexes cannot image it within the period tried (the lower bound of
//! [`complex`]: image times, and the inverting exits every candidate of a
//! group takes straight after an engine), is skipped unsearched. Counted,
//! so the cycle is the same on every machine. Last, periods 0.1 % of the
//! bound apart below the best are searched on its assignment while they
//! place (the 1 % steps are a grid, not a property of the printer). On the
//! mixed job: 180.9 ppm (2.651 s; 2.659 s on the 1 % grid), from 166.9
//! without assignments; its first sheet plans in about 6 s (each search
//! 0.1–0.5 s). Under the 90 % rule below, with 8
//! searches, the draws alone found 174.1 (and with other streams 166.9
//! four times in six), the local moves alone 178.8 but 162.5 on the
//! pattern of 16 that the draws take to 169.4. The bound
//! replaced a rule that skipped any assignment with an engine imaging over
//! 90 % of the period: every 8-sheet assignment of the mixed job has an
//! engine imaging 2.4 s (12 images on 4 engines), so below 2.667 s that
//! rule searched nothing, and 2.659 s was out of reach.

use super::complex::{self, Exit, Image};
use super::{Cycle, Deadline};
use crate::builtin::{BuiltinPlanner, Candidate};
use std::sync::Arc;
use topology::ModuleIx;

/// Draws before giving up (most draws of a busy job fail the bound and
/// cost microseconds).
const DRAWS: usize = 4096;

/// The finer period step below the best cycle, as a share of the bound's
/// period (numerator, denominator): 0.1 %.
const FINE: (u64, u64) = (1, 1000);

/// Finer steps tried at most (one short of a whole 1 % step).
const FINE_STEPS: usize = 9;

/// Longest route of an assignment's candidates, as a multiple of the
/// slot's quickest (numerator, denominator): 2.5.
pub(super) const LONGEST: (u64, u64) = (5, 2);

/// Candidates that image on the same engines, in order.
struct Group {
    /// The engines, in image order.
    engines: Vec<ModuleIx>,
    /// Per image: the inverting exit straight after the engine that every
    /// candidate of the group takes ([`complex::Exit::common`]), if any.
    exits: Vec<Option<Exit>>,
    /// The candidates, quickest first.
    cands: Vec<Arc<Candidate>>,
}

impl BuiltinPlanner<'_> {
    /// A cycle shorter than `best` (at `best_k` steps of 1 % over
    /// `t_bound`) on some engine assignment of `all` (each slot's
    /// candidates, quickest first), or `best`.
    pub(super) fn assign_engines(
        &self,
        all: &[Vec<Arc<Candidate>>],
        t_bound: u64,
        (best, best_k): (Cycle, u64),
        deadline: Deadline,
    ) -> Cycle {
        let groups: Vec<Vec<Group>> = all.iter().map(|cs| self.group(cs)).collect();
        let at = |k: u64| t_bound.saturating_add(t_bound.saturating_mul(k) / 100);
        let (mut best, mut best_k) = (best, best_k);
        // The best cycle's own assignment, the start of the local search.
        let mut current: Vec<usize> = best
            .slots
            .iter()
            .zip(&groups)
            .map(|((c, _), g)| g.iter().position(|x| x.engines == c.engines).unwrap_or(0))
            .collect();
        let moves: Vec<(usize, usize)> = (0..groups.len())
            .flat_map(|j| (0..groups[j].len()).map(move |a| (j, a)))
            .collect();
        let mut moves = moves.into_iter();
        let local = self.config.cycle_assignments / 2;
        let mut stream = Stream(0x2545_f491_4f6c_dd1d);
        let mut searched = 0;
        let mut tried: Vec<Vec<usize>> = Vec::new();
        for _ in 0..DRAWS {
            if searched == self.config.cycle_assignments || best_k == 0 || deadline.passed() {
                break;
            }
            let target = at(best_k - 1);
            let step = if searched < local { moves.next() } else { None };
            let pick: Vec<usize> = match step {
                Some((j, a)) => {
                    let mut p = current.clone();
                    p[j] = a;
                    p
                }
                None => groups.iter().map(|g| stream.biased(g.len())).collect(),
            };
            if tried.contains(&pick) || self.period_bound(&groups, &pick) > target {
                continue;
            }
            tried.push(pick.clone());
            searched += 1;
            let cands: Vec<Vec<Arc<Candidate>>> = groups
                .iter()
                .zip(&pick)
                .map(|(g, &p)| g[p].cands.clone())
                .collect();
            while best_k > 0 {
                match self.search_cycle(&cands, at(best_k - 1), deadline) {
                    Some(c) => {
                        (best, best_k) = (c, best_k - 1);
                        current.clone_from(&pick);
                    }
                    None => break,
                }
            }
        }
        self.refine(&groups, &current, t_bound, best, deadline)
    }

    /// `best` (on the assignment `current`), or a shorter cycle on it:
    /// periods [`FINE`] of the bound apart below it, while they place, at
    /// most [`FINE_STEPS`] of them (the 1 % steps above are a grid, not a
    /// property of the printer).
    fn refine(
        &self,
        groups: &[Vec<Group>],
        current: &[usize],
        t_bound: u64,
        mut best: Cycle,
        deadline: Deadline,
    ) -> Cycle {
        let cands: Vec<Vec<Arc<Candidate>>> = groups
            .iter()
            .zip(current)
            .map(|(g, &p)| g[p].cands.clone())
            .collect();
        let step = t_bound / FINE.1 * FINE.0;
        for _ in 0..FINE_STEPS {
            let next = best.period.saturating_sub(step);
            match self.search_cycle(&cands, next, deadline) {
                Some(c) => best = c,
                None => break,
            }
        }
        best
    }

    /// The least period the assignment `pick` allows by its engine
    /// complexes ([`complex`]): the longest any engine takes for its images.
    fn period_bound(&self, groups: &[Vec<Group>], pick: &[usize]) -> u64 {
        let images = groups
            .iter()
            .zip(pick)
            .flat_map(|(g, &p)| g[p].engines.iter().copied().zip(g[p].exits.iter().copied()));
        complex::period_bound(self.path, images)
    }

    fn images(&self, c: &Candidate) -> Vec<Image> {
        complex::images(self.path, &self.reservations, c)
    }

    /// `cands` (quickest first) grouped by engines, each group in their
    /// order and at most [`super::CANDIDATES`] long.
    fn group(&self, cands: &[Arc<Candidate>]) -> Vec<Group> {
        let mut out: Vec<Group> = Vec::new();
        for c in cands {
            let exits = self.images(c).into_iter().map(|(_, x)| x);
            match out.iter_mut().find(|g| g.engines == c.engines) {
                Some(g) if g.cands.len() < super::CANDIDATES => {
                    for (a, b) in g.exits.iter_mut().zip(exits) {
                        *a = Exit::common(*a, b);
                    }
                    g.cands.push(Arc::clone(c));
                }
                Some(_) => {}
                None => out.push(Group {
                    engines: c.engines.clone(),
                    exits: exits.collect(),
                    cands: vec![Arc::clone(c)],
                }),
            }
        }
        out
    }
}

/// A fixed pseudo-random stream (64-bit LCG, high bits).
struct Stream(u64);

impl Stream {
    fn next(&mut self) -> usize {
        self.0 = self
            .0
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1_442_695_040_888_963_407);
        (self.0 >> 33) as usize
    }

    /// An index below `n`, the smaller of two draws (quicker assignments,
    /// which come first, more often); 0 when `n` is 0.
    fn biased(&mut self, n: usize) -> usize {
        let n = n.max(1);
        (self.next() % n).min(self.next() % n)
    }
}
