//! Depth-first search for a cycle, below the period the greedy placement
//! found.
//!
//! The greedy placement
//! ([`place_in_order`](crate::builtin::BuiltinPlanner::place_in_order))
//! commits each slot to its earliest fit: the quickest candidate of one slot may take
//! the director lanes or the engine time that the next slots need (the
//! mixed job of `scenarios/mixed-long.ron` placed greedily repeats every
//! 3.641 s, searched every 2.874 s). The search keeps the slot order and the exit windows of the
//! greedy placement but backtracks: at each slot it tries the
//! [`BRANCHING`] earliest-finishing candidates in turn, within a budget of
//! slot visits (each fits every candidate of one slot) per slot order
//! (`PlannerConfig::cycle_search`, 150 by default; 0 turns the search off). Budgets count visits, not
//! time, so the cycle found is the same on every machine.
//!
//! The periods are tried downwards from the greedy's, in steps of 1 % of
//! the bound: first the next shorter, and if it does not place the search
//! ends; else [`STRIDE`] steps at a time while periods place, the stride
//! halved at each that does not, down to one step. Placement is not
//! monotone in the period, so a miss does not prove that nothing shorter
//! places. On the mixed job the periods that place run 30 steps down from
//! the greedy's; strides find the same cycle with a third of the searches
//! (with a rest after the last image each search fits twice the
//! candidates). Waiting for two misses in one-step descent found 3 %
//! shorter cycles on the mixed job (before those rests) but took three
//! times as long, and cost the default scenario 3 % (its cycle starts
//! mid-job, where a shorter grid meets more of the sheets in flight).

use super::{Layout, Placed};
use crate::builtin::Candidate;
use crate::reserve::Reservations;
use std::sync::Arc;

/// Candidates tried per slot, earliest-finishing first.
pub(super) const BRANCHING: usize = 4;

/// Steps (1 % of the bound each) between the first periods searched.
pub(super) const STRIDE: u64 = 8;

/// One slot order's search: the candidates, the layout, the order, and the
/// slot visits left in the budget.
pub(super) struct Search<'a> {
    pub cands: &'a [Vec<Arc<Candidate>>],
    pub layout: &'a Layout,
    pub order: &'a [usize],
    pub budget: usize,
}

impl<'a> Search<'a> {
    /// Places the slots of `order` from its `depth`-th on, backtracking.
    pub fn place(
        &mut self,
        table: &Reservations,
        placed: &mut [Option<Placed>],
        depth: usize,
    ) -> bool {
        let Some(&j) = self.order.get(depth) else {
            return self.layout.in_order(placed);
        };
        if self.budget == 0 {
            return false;
        }
        self.budget -= 1;
        let Some((lo, hi)) = self.layout.window(placed, j) else {
            return false;
        };
        for (done, shifts, c) in self.options(table, j, lo, hi) {
            // Spent: only a last slot (whose check costs nothing) may follow.
            if self.budget == 0 && depth + 1 < self.order.len() {
                break;
            }
            let mut next = table.clone();
            self.layout.commit(&mut next, c, &shifts);
            placed[j] = Some((Arc::clone(c), shifts, done));
            if self.place(&next, placed, depth + 1) {
                return true;
            }
            placed[j] = None;
        }
        false
    }

    /// The [`BRANCHING`] earliest-finishing fits of slot `j` that leave the
    /// tray in `[lo, hi)` and do not meet their own copies (ties: fewer
    /// wasted images, then the candidates' own order).
    fn options(
        &self,
        table: &Reservations,
        j: usize,
        lo: u64,
        hi: Option<u64>,
    ) -> Vec<(u64, Vec<u64>, &'a Arc<Candidate>)> {
        let mut opts: Vec<(u64, u32, Vec<u64>, &'a Arc<Candidate>)> = Vec::new();
        let cands: &'a [Vec<Arc<Candidate>>] = self.cands;
        for c in &cands[j] {
            if let Some((done, shifts)) = self.layout.fit(table, c, (lo, hi), u64::MAX) {
                opts.push((done, c.waste, shifts, c));
            }
        }
        opts.sort_by_key(|o| (o.0, o.1));
        opts.into_iter()
            .take(BRANCHING)
            .map(|(done, _, shifts, c)| (done, shifts, c))
            .collect()
    }
}
