//! Fitting a candidate into the committed schedule: the feed time and,
//! when the sheet may wait in an inverter, the shift of every later segment.

use super::{BuiltinPlanner, Candidate};
use crate::reserve::Reservations;

/// How far before the earliest start of its last segment (its tray bound
/// less the route time) a sheet's fit looks, per wait, ns (5 s; for all its
/// waits together, this many times): a sheet fed earlier would rest longer
/// in an inverter or before a merge, holding it. Without the bound, a job
/// released all at once had each fit walk back through every sheet planned
/// before it to the release (1 200 random sheets: p99 2.1 ms, 0.59 s in
/// all; with it 0.44 ms, 0.15 s, and every plan of the benches and
/// scenarios unchanged; a few sheets of such jobs round the return path
/// are fed up to 42 ms later, done at the same time).
const REST_LOOKBACK_NS: u64 = 5_000_000_000;

impl BuiltinPlanner<'_> {
    /// Feed time and the shift of every later segment (after each wait):
    /// segment by segment, each at its earliest fit after the previous one;
    /// a hold spanning a wait (the inverter holding the resting sheet) that
    /// meets a committed interval restarts the fit after that interval.
    /// The last segment also respects the output order (`t_min`); the feed
    /// is at most [`REST_LOOKBACK_NS`] per wait before it.
    pub(super) fn fit(&self, c: &Candidate, release: u64, t_min: u64) -> Vec<u64> {
        let waits = c.segments.len().saturating_sub(1) as u64;
        let floor = t_min.saturating_sub(waits.saturating_mul(REST_LOOKBACK_NS));
        Self::fit_in(&self.reservations, c, release.max(floor), t_min)
    }

    /// [`Self::fit`] against the reservations `res`, without its look-back
    /// bound: the feed from `release`.
    pub(super) fn fit_in(res: &Reservations, c: &Candidate, release: u64, t_min: u64) -> Vec<u64> {
        // With no limit a fit always exists (every conflict moves past an
        // interval, and there are finitely many).
        Self::fit_until(res, c, release, t_min, u64::MAX).unwrap_or_else(|| vec![u64::MAX])
    }

    /// A fit with the last segment's shift at most `t_max`, or `None`
    /// (given up as soon as it would pass `t_max`). With one wait or none it
    /// is [`Self::fit_in`]'s fit whenever that one is within `t_max` (the
    /// backward fit's bases are lower bounds of any fit's last shift). With
    /// two or more, when the backward fit passes `t_max`, the forward one
    /// may still find a fit within it, earlier than `fit_in`'s; every fit
    /// returned is free of conflicts either way.
    pub(super) fn fit_until(
        res: &Reservations,
        c: &Candidate,
        release: u64,
        t_min: u64,
        t_max: u64,
    ) -> Option<Vec<u64>> {
        let n = c.segments.len();
        if n == 1 {
            return res
                .earliest_until(c.segment(0), t_min, t_max)
                .map(|t| vec![t]);
        }
        Self::fit_backward(res, c, release, t_min, t_max)
            .or_else(|| Self::fit_forward(res, c, release, t_min, t_max))
    }

    /// Backwards from the last segment: it as early as it fits, the ones
    /// before it as late as they fit before it (so the sheet waits in the
    /// inverter as little as possible), then the holds spanning each wait.
    /// Gives up after a few conflicts.
    fn fit_backward(
        res: &Reservations,
        c: &Candidate,
        release: u64,
        t_min: u64,
        t_max: u64,
    ) -> Option<Vec<u64>> {
        let n = c.segments.len();
        let mut base = t_min.max(release);
        for _ in 0..8 {
            let mut shifts = vec![0u64; n];
            shifts[n - 1] = res.earliest_until(c.segment(n - 1), base, t_max)?;
            let mut ok = true;
            for k in (0..n - 1).rev() {
                match res.latest(c.segment(k), release, shifts[k + 1]) {
                    Some(t) => shifts[k] = t,
                    None => {
                        // Segment k fits no earlier than its earliest fit:
                        // the segments after it cannot start before that.
                        let early = res.earliest(c.segment(k), release);
                        base = (shifts[n - 1] + 1).max(early);
                        ok = false;
                        break;
                    }
                }
            }
            if !ok {
                continue;
            }
            let clash = c.bridging().find_map(|(h, a, b)| {
                res.conflict_split(h, shifts[a], shifts[b])
                    .map(|end| (Reservations::span(h).0, end))
            });
            match clash {
                Some((s, end)) => base = (shifts[n - 1] + 1).max(end.saturating_sub(s)),
                None => return Some(shifts),
            }
        }
        None
    }

    /// Forwards: each segment at its earliest fit after the previous one; a
    /// hold spanning a wait that meets a committed interval restarts the fit
    /// after that interval. Always ends (every restart moves past an interval).
    fn fit_forward(
        res: &Reservations,
        c: &Candidate,
        release: u64,
        t_min: u64,
        t_max: u64,
    ) -> Option<Vec<u64>> {
        let n = c.segments.len();
        let mut start = release;
        'restart: loop {
            // Every later shift is at least the first.
            let mut shifts = vec![res.earliest_until(c.segment(0), start, t_max)?];
            for k in 1..n {
                let base = if k == n - 1 {
                    shifts[k - 1].max(t_min)
                } else {
                    shifts[k - 1]
                };
                shifts.push(res.earliest_until(c.segment(k), base, t_max)?);
                for (h, a, _) in c.bridging().filter(|x| x.2 == k) {
                    if let Some(end) = res.conflict_split(h, shifts[a], shifts[k]) {
                        let (s, _) = Reservations::span(h);
                        start = shifts[0] + end.saturating_sub(s + shifts[a]).max(1);
                        continue 'restart;
                    }
                }
            }
            return Some(shifts);
        }
    }
}

/// Sorts a candidate's compiled holds into segments between waits. A hold
/// starting at a wait's nominal time spans the wait: the lead stands at
/// that port while the sheet waits, and a module held from the lead's
/// arrival at its entry (an inverter, a split's gate, a cross director) is
/// held meanwhile, as the verifier counts it. A hold ending at a wait's time ends before it.
pub(super) fn split_segments(c: &mut Candidate) {
    let waits = Waits::of(c);
    let segs: Vec<(usize, usize)> = c
        .compiled
        .iter()
        .map(|h| waits.segments(Reservations::span(h)))
        .collect();
    // Segment by segment, then the holds spanning waits, each in its order
    // (a stable sort: the scarcest holds stay first within a segment).
    let bridging = waits.0.len() + 1;
    let key = |&(a, b): &(usize, usize)| if a == b { a } else { bridging };
    let mut order: Vec<usize> = (0..segs.len()).collect();
    order.sort_by_key(|&i| key(&segs[i]));
    permute(&mut c.compiled, &order);
    c.hold_segs = order.iter().map(|&i| segs[i]).collect();
    c.segments = (0..=waits.0.len())
        .map(|k| {
            let lo = c.hold_segs.partition_point(|x| key(x) < k);
            let hi = c.hold_segs.partition_point(|x| key(x) <= k);
            lo..hi
        })
        .collect();
    c.bridging = (0..c.hold_segs.len())
        .filter(|&i| c.hold_segs[i].0 != c.hold_segs[i].1)
        .map(|i| (i, c.hold_segs[i].0, c.hold_segs[i].1))
        .collect();
}

/// `v` in the order `order` (a permutation of its indices).
fn permute<T>(v: &mut Vec<T>, order: &[usize]) {
    let mut taken: Vec<Option<T>> = std::mem::take(v).into_iter().map(Some).collect();
    *v = order.iter().filter_map(|&i| taken[i].take()).collect();
}

/// The nominal times of a candidate's waits (its shape's rest ports), ns.
pub(super) struct Waits(pub(super) Vec<u64>);

impl Waits {
    pub(super) fn of(c: &Candidate) -> Waits {
        Waits(
            c.shape
                .buffers
                .iter()
                .map(|&b| c.shape.port_ns[b])
                .collect(),
        )
    }

    /// The segments of a hold's start and end (after every wait strictly
    /// before each; an end in the start's segment or later).
    pub(super) fn segments(&self, (start, end): (u64, u64)) -> (usize, usize) {
        let seg = |t: u64| self.0.iter().filter(|&&w| w < t).count();
        (seg(start), seg(end).max(seg(start)))
    }
}
