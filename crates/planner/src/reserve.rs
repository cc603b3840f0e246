//! Resource reservations: per resource, the committed busy intervals, and
//! the earliest shift of a set of relative intervals that fits them all.

use std::collections::HashMap;

/// A resource a sheet holds for an interval.
#[derive(Clone, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Resource {
    /// A whole module (an inverter reverses one sheet at a time).
    Module(usize),
    /// One nip (lane, index): it grips one sheet at a time.
    Nip(usize, usize),
    /// A director's lane (module, lane index in the module): a director
    /// switches only between sheets, so its lanes exclude each other.
    DirectorLane(usize, usize),
    /// A marking engine's imaging (one image per `image_time`).
    Imaging(usize),
    /// A feeder's feed mechanism.
    Feed(usize),
    /// A lane's own spacing (imported resource holds).
    Lane(usize),
    /// A named resource shared by several lanes.
    Shared(String),
}

/// A busy interval `[start, end)`, ns, relative to a sheet's feed time.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Hold {
    /// What is held.
    pub resource: Resource,
    /// Start offset, ns.
    pub start: u64,
    /// End offset, ns.
    pub end: u64,
    /// What it must not overlap: empty means its own resource; a director
    /// lane lists the module's other lanes instead.
    pub excludes: Vec<Resource>,
}

impl Hold {
    /// A hold that excludes other holds of the same resource.
    pub fn new(resource: Resource, start: u64, end: u64) -> Self {
        Hold {
            resource,
            start,
            end,
            excludes: Vec::new(),
        }
    }

    /// The resources whose committed intervals this hold must avoid.
    pub fn conflicts(&self) -> &[Resource] {
        if self.excludes.is_empty() {
            std::slice::from_ref(&self.resource)
        } else {
            &self.excludes
        }
    }
}

/// Committed intervals of one resource, sorted by start, with the running
/// maximum of their ends (director lanes may hold overlapping intervals).
#[derive(Clone, Debug, Default)]
struct Intervals {
    iv: Vec<(u64, u64)>,
    max_end: Vec<u64>,
}

impl Intervals {
    fn insert(&mut self, iv: (u64, u64)) {
        let at = self.iv.partition_point(|x| x.0 < iv.0);
        self.iv.insert(at, iv);
        self.max_end.truncate(at);
        let mut m = at.checked_sub(1).map_or(0, |k| self.max_end[k]);
        for x in &self.iv[at..] {
            m = m.max(x.1);
            self.max_end.push(m);
        }
    }

    /// Committed intervals meeting `[s, e)`. Scanning back from the last
    /// one starting before `e`, it stops once the running maximum of ends
    /// is at or before `s` (nothing earlier can reach `s`).
    fn overlapping(&self, s: u64, e: u64) -> impl Iterator<Item = (u64, u64)> + '_ {
        let i = self.iv.partition_point(|x| x.0 < e);
        (0..i)
            .rev()
            .take_while(move |&k| self.max_end[k] > s)
            .map(move |k| self.iv[k])
            .filter(move |&(cs, ce)| cs < e && s < ce)
    }

    /// The end of a committed interval meeting `[s, e)`, if any (the latest).
    fn conflict(&self, s: u64, e: u64) -> Option<u64> {
        self.overlapping(s, e).map(|(_, ce)| ce).max()
    }

    /// The earliest start of a committed interval meeting `[s, e)`, if any.
    fn first_start(&self, s: u64, e: u64) -> Option<u64> {
        self.overlapping(s, e).map(|(cs, _)| cs).min()
    }
}

/// A hold with its resources resolved to dense indices (see
/// [`Reservations::compile`]): checking it costs no hashing.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct CompiledHold {
    id: u32,
    /// The resources it must not overlap; empty for its own alone (most
    /// holds: no allocation for them, in candidates that hold millions).
    others: Box<[u32]>,
    start: u64,
    end: u64,
}

impl CompiledHold {
    /// The resources whose committed intervals this hold must avoid.
    fn conflicts(&self) -> &[u32] {
        if self.others.is_empty() {
            std::slice::from_ref(&self.id)
        } else {
            &self.others
        }
    }
}

/// Committed intervals, by resource.
#[derive(Clone, Debug, Default)]
pub struct Reservations {
    /// Shared between a table and its scratch copies (cloned on write):
    /// a search clones tables often, and the index only grows.
    index: std::sync::Arc<HashMap<Resource, u32>>,
    lists: Vec<Intervals>,
}

impl Reservations {
    fn id(&mut self, r: &Resource) -> u32 {
        if let Some(&i) = self.index.get(r) {
            return i;
        }
        let i = self.lists.len() as u32;
        std::sync::Arc::make_mut(&mut self.index).insert(r.clone(), i);
        self.lists.push(Intervals::default());
        i
    }

    /// Resolves `holds` to dense resource indices.
    pub fn compile(&mut self, holds: &[Hold]) -> Vec<CompiledHold> {
        holds
            .iter()
            .map(|h| CompiledHold {
                id: self.id(&h.resource),
                others: if h.excludes.is_empty() {
                    Box::default()
                } else {
                    h.excludes.iter().map(|r| self.id(r)).collect()
                },
                start: h.start,
                end: h.end,
            })
            .collect()
    }

    /// Commits `holds` shifted by `t0`.
    pub fn commit(&mut self, holds: &[Hold], t0: u64) {
        let compiled = self.compile(holds);
        self.commit_compiled(&compiled, t0);
    }

    /// Commits one compiled hold with its start and end shifted separately
    /// (a hold that spans a wait, like a sheet resting in an inverter).
    pub fn commit_split(&mut self, h: &CompiledHold, start_shift: u64, end_shift: u64) {
        self.lists[h.id as usize].insert((h.start + start_shift, h.end + end_shift));
    }

    /// The latest end of a committed interval meeting `h` shifted as in
    /// [`Reservations::commit_split`], if any.
    pub fn conflict_split(
        &self,
        h: &CompiledHold,
        start_shift: u64,
        end_shift: u64,
    ) -> Option<u64> {
        let (s, e) = (h.start + start_shift, h.end + end_shift);
        h.conflicts()
            .iter()
            .filter_map(|&k| self.lists[k as usize].conflict(s, e))
            .max()
    }

    /// The latest `t0` in `[t_lo, t_hi]` at which no hold meets a committed
    /// interval, if any: each conflict moves `t0` to just before it.
    pub fn latest(&self, holds: &[CompiledHold], t_lo: u64, t_hi: u64) -> Option<u64> {
        let mut t0 = t_hi;
        'retry: loop {
            for h in holds {
                for &key in h.conflicts() {
                    if let Some(cs) = self.lists[key as usize].first_start(t0 + h.start, t0 + h.end)
                    {
                        // The shift that ends the hold where the interval starts.
                        let back = cs.checked_sub(h.end)?;
                        if back < t_lo || back >= t0 {
                            return None;
                        }
                        t0 = back;
                        continue 'retry;
                    }
                }
            }
            return Some(t0);
        }
    }

    /// Whether nothing is committed (then every hold fits anywhere).
    pub fn is_empty(&self) -> bool {
        self.lists.iter().all(|l| l.iv.is_empty())
    }

    /// The same resource indices with nothing committed: a scratch table
    /// for holds compiled against `self`.
    pub fn emptied(&self) -> Reservations {
        Reservations {
            index: std::sync::Arc::clone(&self.index),
            lists: vec![Intervals::default(); self.lists.len()],
        }
    }

    /// Whether holds placed at `(start shift, end shift)` each meet a copy
    /// of themselves moved `q · period` later, for some `q ≥ 1`: a stream
    /// of such sheets one `period` apart would collide with itself.
    pub fn meets_own_copies(holds: &[CompiledHold], shifts: &[(u64, u64)], period: u64) -> bool {
        // The intervals by resource: sorted by id, each resource a run.
        let mut by: Vec<(u32, i128, i128)> = holds
            .iter()
            .zip(shifts)
            .map(|(h, &(a, b))| (h.id, (h.start + a) as i128, (h.end + b) as i128))
            .collect();
        by.sort_unstable();
        let run = |k: u32| {
            let lo = by.partition_point(|x| x.0 < k);
            let hi = by.partition_point(|x| x.0 <= k);
            &by[lo..hi]
        };
        let p = period.max(1) as i128;
        holds.iter().zip(shifts).any(|(h, &(a, b))| {
            let (sa, ea) = ((h.start + a) as i128, (h.end + b) as i128);
            h.conflicts()
                .iter()
                .flat_map(|&k| run(k))
                .any(|&(_, sb, eb)| {
                    // Copy of b at +q p meets a iff sa − eb < q p < ea − sb.
                    let q = (sa - eb).div_euclid(p) + 1;
                    q.max(1) * p < ea - sb
                })
        })
    }

    /// The dense index of `r`, if a hold on it has been compiled.
    pub fn index_of(&self, r: &Resource) -> Option<u32> {
        self.index.get(r).copied()
    }

    /// The holds of `holds` on the resource of index `id`, unshifted (no
    /// wait): (start, end) ns, by start.
    pub fn holds_on(holds: &[CompiledHold], id: u32) -> Vec<(u64, u64)> {
        let mut on: Vec<(u64, u64)> = holds
            .iter()
            .filter(|h| h.id == id)
            .map(|h| (h.start, h.end))
            .collect();
        on.sort_unstable();
        on
    }

    /// Start and end offsets of a compiled hold, ns.
    pub fn span(h: &CompiledHold) -> (u64, u64) {
        (h.start, h.end)
    }

    /// Commits compiled holds shifted by `t0`.
    pub fn commit_compiled(&mut self, holds: &[CompiledHold], t0: u64) {
        for h in holds {
            self.lists[h.id as usize].insert((t0 + h.start, t0 + h.end));
        }
    }

    /// The moves [`Reservations::earliest`] makes: (new t0, resource) each.
    pub fn explain(&self, holds: &[CompiledHold], t_min: u64) -> Vec<(u64, Resource)> {
        let mut out = Vec::new();
        let mut t0 = t_min;
        'retry: loop {
            for h in holds {
                for &key in h.conflicts() {
                    if let Some(end) = self.lists[key as usize].conflict(t0 + h.start, t0 + h.end) {
                        t0 = end - h.start;
                        let name = self
                            .index
                            .iter()
                            .find(|(_, v)| **v == key)
                            .map(|(k, _)| k.clone());
                        out.push((t0, name.unwrap_or(Resource::Module(usize::MAX))));
                        continue 'retry;
                    }
                }
            }
            return out;
        }
    }

    /// The earliest `t0 ≥ t_min` at which no hold meets a committed interval
    /// of a resource it conflicts with. Each conflict moves `t0` just past the
    /// interval in the way, so the loop ends after finitely many moves.
    pub fn earliest(&self, holds: &[CompiledHold], t_min: u64) -> u64 {
        self.earliest_until(holds, t_min, u64::MAX)
            .unwrap_or(u64::MAX)
    }

    /// [`Reservations::earliest`], or `None` once it passes `t_max`.
    pub fn earliest_until(&self, holds: &[CompiledHold], t_min: u64, t_max: u64) -> Option<u64> {
        let mut t0 = t_min;
        'retry: loop {
            if t0 > t_max {
                return None;
            }
            for h in holds {
                for &key in h.conflicts() {
                    if let Some(end) = self.lists[key as usize].conflict(t0 + h.start, t0 + h.end) {
                        t0 = end - h.start;
                        continue 'retry;
                    }
                }
            }
            return Some(t0);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn overlapping_director_lanes_still_block_the_other_lane() {
        let mut r = Reservations::default();
        let (a, b) = (Resource::DirectorLane(0, 0), Resource::DirectorLane(0, 1));
        // Two sheets on lane 0, overlapping each other (allowed), one long.
        r.commit(&[Hold::new(a.clone(), 0, 100)], 0);
        r.commit(&[Hold::new(a.clone(), 0, 10)], 20);
        let other = r.compile(&[Hold {
            resource: b,
            start: 0,
            end: 5,
            excludes: vec![a],
        }]);
        assert_eq!(r.earliest(&other, 40), 100);
    }

    #[test]
    fn earliest_skips_every_conflict() {
        let mut r = Reservations::default();
        let m = Resource::Module(0);
        r.commit(&[Hold::new(m.clone(), 10, 20)], 0);
        r.commit(&[Hold::new(m.clone(), 0, 5)], 22);
        let holds = r.compile(&[Hold::new(m, 0, 5)]);
        assert_eq!(r.earliest(&holds, 0), 0);
        assert_eq!(r.earliest(&holds, 8), 27);
        assert_eq!(r.earliest(&holds, 14), 27);
    }

    #[test]
    fn latest_ends_the_hold_where_the_interval_in_the_way_starts() {
        let mut r = Reservations::default();
        let m = Resource::Module(0);
        r.commit(&[Hold::new(m.clone(), 100, 130)], 0);
        // A hold 10..20 after its shift: at 85 it would cover 95..105.
        let holds = r.compile(&[Hold::new(m, 10, 20)]);
        assert_eq!(r.latest(&holds, 0, 85), Some(80));
        assert_eq!(r.latest(&holds, 0, 115), Some(80));
        assert_eq!(r.latest(&holds, 0, 200), Some(200));
        assert_eq!(r.latest(&holds, 81, 115), None);
    }

    proptest::proptest! {
        /// `latest` against a scan down from `t_hi`, one nanosecond at a time.
        #[test]
        fn latest_is_the_last_free_shift(
            committed in proptest::collection::vec((0u64..300, 1u64..40, 0usize..2), 0..8),
            holds in proptest::collection::vec((0u64..60, 1u64..30, 0usize..2), 1..4),
            t_lo in 0u64..100,
            span in 0u64..300,
        ) {
            let mut r = Reservations::default();
            for &(s, d, k) in &committed {
                r.commit(&[Hold::new(Resource::Module(k), s, s + d)], 0);
            }
            let mine: Vec<Hold> = holds
                .iter()
                .map(|&(s, d, k)| Hold::new(Resource::Module(k), s, s + d))
                .collect();
            let compiled = r.compile(&mine);
            let t_hi = t_lo + span;
            let free = |t: u64| compiled.iter().all(|h| r.conflict_split(h, t, t).is_none());
            let scan = (t_lo..=t_hi).rev().find(|&t| free(t));
            proptest::prop_assert_eq!(r.latest(&compiled, t_lo, t_hi), scan);
        }
    }
}
