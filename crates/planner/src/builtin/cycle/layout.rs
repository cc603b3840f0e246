//! The modulo reservation table's layout for one period: exit windows
//! between placed slots, fits that keep page order and miss their own
//! copies, and commits of a slot with its copies.

use super::{Cycle, ORIGIN, Placed};
use crate::builtin::{BuiltinPlanner, Candidate};
use crate::reserve::Reservations;
use std::sync::Arc;

/// What a placement in the modulo table needs besides the slots: the
/// period, how many copies of each slot to commit either side, and the
/// shortest spacing at the tray.
pub(super) struct Layout {
    pub(super) period: u64,
    copies: i64,
    spacing: u64,
}

impl Layout {
    pub(super) fn of(cands: &[Vec<Arc<Candidate>>], period: u64) -> Self {
        let longest = cands.iter().flatten().map(|c| c.tray_ns).max().unwrap_or(0);
        let copies = (longest / period.max(1) + 2) as i64;
        // The shortest spacing at the tray: the output's last nip hold.
        let spacing = cands
            .iter()
            .flatten()
            .filter_map(|c| {
                let spans = c.compiled.iter().map(Reservations::span);
                spans.max_by_key(|&(s, _)| s).map(|(s, e)| e - s)
            })
            .min()
            .unwrap_or(1);
        Layout {
            period,
            copies,
            spacing,
        }
    }

    /// Exit window `[lo, hi)` of slot `j` from the nearest placed slots
    /// before and after it (cyclically, a copy one period away), keeping one
    /// output spacing per gap towards a placed slot `d ≥ 2` slots away (next
    /// to it, the output's holds keep the gap); `None` if none is left.
    pub(super) fn window(&self, placed: &[Option<Placed>], j: usize) -> Option<(u64, Option<u64>)> {
        let (m, period) = (placed.len(), self.period);
        let gaps = |d: usize| if d > 1 { d as u64 } else { 0 };
        let before = (1..m).find_map(|d| {
            let i = (j + m - d) % m;
            let shift = if i < j { 0 } else { period };
            placed[i].as_ref().map(|p| (p.2.checked_sub(shift), d))
        });
        let after = (1..m).find_map(|d| {
            let i = (j + d) % m;
            let shift = if i > j { 0 } else { period };
            placed[i].as_ref().map(|p| (p.2 + shift, d))
        });
        let lo = match before {
            Some((Some(e), d)) => e + 1 + gaps(d) * self.spacing,
            Some((None, _)) => return None,
            None => ORIGIN,
        };
        let hi = after.map(|(e, d)| e.saturating_sub(gaps(d) * self.spacing));
        if hi.is_some_and(|h| h <= lo) {
            return None;
        }
        Some((lo, hi))
    }

    /// Whether `c` at `shifts` meets its own copies one or more periods on.
    fn meets_own_copies(&self, c: &Candidate, shifts: &[u64]) -> bool {
        let at: Vec<(u64, u64)> = c
            .hold_segs
            .iter()
            .map(|&(a, b)| (shifts[a], shifts[b]))
            .collect();
        Reservations::meets_own_copies(&c.compiled, &at, self.period)
    }

    /// Commits `c` at `shifts` and its copies `copies` periods either side.
    pub(super) fn commit(&self, table: &mut Reservations, c: &Candidate, shifts: &[u64]) {
        for (h, &(a, b)) in c.compiled.iter().zip(&c.hold_segs) {
            for q in -self.copies..=self.copies {
                let d = q * self.period as i64;
                let (sa, sb) = (shifts[a] as i64 + d, shifts[b] as i64 + d);
                table.commit_split(h, sa as u64, sb as u64);
            }
        }
    }

    /// The fit of `c` that leaves the tray in the window `[lo, hi)` and no
    /// later than `tray_max`, not meeting its own copies: (tray time,
    /// segment shifts), or `None`. The fit gives up past the window (with
    /// two or more waits it may then find one the uncapped fit missed, see
    /// `fit_until`).
    pub(super) fn fit(
        &self,
        table: &Reservations,
        c: &Candidate,
        (lo, hi): (u64, Option<u64>),
        tray_max: u64,
    ) -> Option<(u64, Vec<u64>)> {
        // The tray strictly before `hi`: the last shift at most this.
        let cap = hi
            .map_or(u64::MAX, |h| h.saturating_sub(c.tray_ns + 1))
            .min(tray_max.saturating_sub(c.tray_ns));
        let t_min = lo.saturating_sub(c.tray_ns);
        // No wait lasts a period: the nips gripping the resting sheet would
        // be held over their own copy a period on. So the feed is at most
        // one period per wait before `t_min`, and the fit need not look
        // further back (a search from time zero walked every copy).
        let waits = c.segments.len().saturating_sub(1) as u64;
        let feed_min = t_min.saturating_sub(self.period.saturating_mul(waits));
        let shifts = BuiltinPlanner::fit_until(table, c, feed_min, t_min, cap)?;
        let done = shifts.last().copied().unwrap_or(0) + c.tray_ns;
        let inside = hi.is_none_or(|h| done < h) && done <= tray_max;
        (inside && !self.meets_own_copies(c, &shifts)).then_some((done, shifts))
    }

    /// Whether every slot is placed, in page order within the cycle and
    /// into the next one.
    pub(super) fn in_order(&self, placed: &[Option<Placed>]) -> bool {
        let exits: Option<Vec<u64>> = placed.iter().map(|p| p.as_ref().map(|p| p.2)).collect();
        exits.is_some_and(|e| {
            e.windows(2).all(|w| w[0] < w[1])
                && e.last()
                    .zip(e.first())
                    .is_some_and(|(l, f)| *l < f + self.period)
        })
    }

    /// The cycle of the slots placed, if all are, in page order within the
    /// cycle and into the next one.
    pub(super) fn cycle(&self, placed: Vec<Option<Placed>>) -> Option<Cycle> {
        if !self.in_order(&placed) {
            return None;
        }
        let placed: Vec<Placed> = placed.into_iter().collect::<Option<_>>()?;
        let feed0 = placed[0].1[0] as i64;
        let slots = placed
            .into_iter()
            .map(|(c, s, _)| (c, s.iter().map(|&x| x as i64 - feed0).collect()))
            .collect();
        Some(Cycle {
            period: self.period,
            slots,
            base: None,
            start: 0,
        })
    }
}
