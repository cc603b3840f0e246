//! Anchoring a cycle's grid: later, if need be, so that its first sheet
//! reaches the tray after the sheets already planned to its output, and
//! its first cycles fit the real reservations exactly.

use crate::builtin::BuiltinPlanner;
use crate::reserve::Reservations;

impl BuiltinPlanner<'_> {
    /// Moves the grid of `job` later, if need be, so that its first sheet
    /// reaches the tray after the sheets already planned to its output.
    pub(super) fn anchor_after_tray(&mut self, job: usize) {
        let Some(cycle) = self.cycles.get(&job) else {
            return;
        };
        let (c0, rel0) = &cycle.slots[0];
        let order = self
            .last_arrival
            .get(&c0.output)
            .map_or(0, |&l| (l + 1).saturating_sub(c0.tray_ns)) as i64;
        let need = order - rel0.last().copied().unwrap_or(0);
        if let Some(cycle) = self.cycles.get_mut(&job) {
            cycle.base = cycle.base.map(|b| b.max(need));
        }
    }
}

/// Moves of the grid tried by [`BuiltinPlanner::anchor_clear`].
const CLEAR_MOVES: usize = 512;

impl BuiltinPlanner<'_> {
    /// Moves the grid of `job` later, if need be, until its first cycles
    /// (those that could meet a sheet already planned) fit the real
    /// reservations exactly: a cycle started mid-job would otherwise meet
    /// the sheets still in flight, and every sheet after the first one
    /// pushed off the grid would follow it off (the tray keeps page order).
    pub(super) fn anchor_clear(&mut self, job: usize) {
        let Some(cycle) = self.cycles.get(&job) else {
            return;
        };
        let Some(mut base) = cycle.base else { return };
        let Some(horizon) = self.horizon else { return };
        let period = cycle.period.max(1) as i64;
        // The earliest segment of a cycle, relative to slot 0's feed.
        let first = cycle
            .slots
            .iter()
            .flat_map(|(_, rel)| rel.iter().copied())
            .min()
            .unwrap_or(0);
        'moves: for _ in 0..CLEAR_MOVES {
            // Cycles starting before the last committed hold ends.
            let cycles = ((horizon as i64 - base - first).max(0) / period + 1).min(64);
            for q in 0..cycles {
                for (c, rel) in &cycle.slots {
                    let at = |k: usize| u64::try_from(base + q * period + rel[k]).ok();
                    // A segment before time zero first, whatever the order
                    // of the holds: then a period later.
                    if (0..rel.len()).any(|k| at(k).is_none()) {
                        base += period;
                        continue 'moves;
                    }
                    for (h, &(a, b)) in c.compiled.iter().zip(&c.hold_segs) {
                        let (Some(sa), Some(sb)) = (at(a), at(b)) else {
                            continue;
                        };
                        if let Some(end) = self.reservations.conflict_split(h, sa, sb) {
                            let (start, _) = Reservations::span(h);
                            base += (end as i64 - (start + sa) as i64).max(1);
                            continue 'moves;
                        }
                    }
                }
            }
            break;
        }
        if let Some(cycle) = self.cycles.get_mut(&job) {
            cycle.base = Some(base);
        }
    }
}
