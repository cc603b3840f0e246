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
//! of `PlannerConfig::cycle_assignments` (default 8) go to a local search:
//! the best cycle's own assignment (first as it is, with all its
//! candidates up to [`LONGEST`]), then with one slot changed, slot by slot,
//! quicker alternatives first, the current one replaced by each that
//! places; the rest to draws from a fixed pseudo-random stream (biased to
//! quicker assignments). An assignment tried already, or whose busiest
//! engine images for most of the period tried ([`BUSIEST`]), is skipped
//! unsearched. Counted, so the cycle is the same on every machine. On the
//! mixed job: 178.8 ppm (2.683 s), from 166.9, its first sheet in 3.2 s
//! rather than 2.1 (each search 0.2–0.5 s); the draws alone found 174.1
//! (and with other streams 166.9 four times in six), the local moves alone
//! 178.8 but 162.5 on the pattern of 16 that the draws take to 169.4.

use super::{Cycle, Deadline};
use crate::builtin::{BuiltinPlanner, Candidate};
use std::collections::HashMap;
use std::sync::Arc;
use topology::{ModuleIx, ModuleKind};

/// An assignment is searched only if no engine images for more than this
/// share of the period tried (numerator, denominator): 9/10. No cycle the
/// search has placed keeps an engine over 84 % busy.
const BUSIEST: (u64, u64) = (9, 10);

/// Draws before giving up (most draws of a busy job fail the imaging test
/// and cost microseconds).
const DRAWS: usize = 4096;

/// Longest route of an assignment's candidates, as a multiple of the
/// slot's quickest (numerator, denominator): 2.5.
pub(super) const LONGEST: (u64, u64) = (5, 2);

/// A slot's candidates grouped by engine assignment, quickest first.
type Groups = Vec<(Vec<ModuleIx>, Vec<Arc<Candidate>>)>;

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
        let groups: Vec<Groups> = all.iter().map(|cs| group(cs)).collect();
        let at = |k: u64| t_bound.saturating_add(t_bound.saturating_mul(k) / 100);
        let (mut best, mut best_k) = (best, best_k);
        // The best cycle's own assignment, and its single-slot changes in
        // slot order, quicker alternatives first.
        let mut current: Vec<usize> = best
            .slots
            .iter()
            .zip(&groups)
            .map(|((c, _), g)| g.iter().position(|x| x.0 == c.engines).unwrap_or(0))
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
            let step = if searched < local { moves.next() } else { None };
            let pick: Vec<usize> = match step {
                Some((j, a)) => {
                    let mut p = current.clone();
                    p[j] = a;
                    p
                }
                None => groups.iter().map(|g| stream.biased(g.len())).collect(),
            };
            let target = at(best_k - 1);
            let busy = self.busiest_engine(&groups, &pick) >= target / BUSIEST.1 * BUSIEST.0;
            if busy || tried.contains(&pick) {
                continue;
            }
            tried.push(pick.clone());
            searched += 1;
            let cands: Vec<Vec<Arc<Candidate>>> = groups
                .iter()
                .zip(&pick)
                .map(|(g, &p)| g[p].1.clone())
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
        best
    }

    /// The longest any engine images in one cycle of the assignment `pick`.
    fn busiest_engine(&self, groups: &[Groups], pick: &[usize]) -> u64 {
        let mut busy: HashMap<ModuleIx, u64> = HashMap::new();
        for (g, &p) in groups.iter().zip(pick) {
            for &e in &g[p].0 {
                if let ModuleKind::MarkingEngine { image_time_ms, .. } = self.path.modules[e].kind {
                    *busy.entry(e).or_insert(0) += topology::ms_to_ns(image_time_ms);
                }
            }
        }
        busy.into_values().max().unwrap_or(0)
    }
}

/// `cands` (quickest first) grouped by engine assignment, each group in
/// their order and at most [`super::CANDIDATES`] long.
fn group(cands: &[Arc<Candidate>]) -> Groups {
    let mut out: Groups = Vec::new();
    for c in cands {
        match out.iter_mut().find(|(e, _)| *e == c.engines) {
            Some((_, g)) if g.len() < super::CANDIDATES => g.push(Arc::clone(c)),
            Some(_) => {}
            None => out.push((c.engines.clone(), vec![Arc::clone(c)])),
        }
    }
    out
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
