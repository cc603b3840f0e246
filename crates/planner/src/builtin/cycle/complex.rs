//! A lower bound on an engine assignment's period from its engine
//! complexes: each engine with the inverting exit a sheet takes straight
//! after imaging there.
//!
//! An engine images one sheet per `τ` (its image time). A sheet that leaves
//! it through its inverting exit (a *D* image: a duplex page turned over
//! after its front, or any page the route turns over there; an *S* image
//! leaves the other way) reaches that inverter a fixed time after its image
//! starts (only directors lie between, and no wait), and the inverter holds
//! it `h`, one sheet at a time. So in the engine's cyclic image order the
//! gap after a D image is at least `max(h, τ)`, and with `s` S images
//! before the next D, at least `max(h, (s + 1) τ)`. With `n_D` D and `n_S`
//! S images the period is at least the sum over the `n_D` gaps, least when
//! the S images are spread evenly: `r` gaps with `q + 1` of them and
//! `n_D − r` with `q` (`n_S = q n_D + r`; the gap's cost is convex in `s`).
//! Without D images it is `n τ`, the engine's imaging. The argument needs
//! the D images of an engine to share one inverter at one offset from the
//! image: where they do not, the engine counts its imaging only.
//!
//! On the PARC fixture's mixed job the search's own cycle (2.874 s) has
//! engine-1 image both colour-front duplex pages (D, `h` = 1.07 s) and a
//! colour simplex page (S): `0.8 + 0.8 + 1.07 = 2.67 s`.

use crate::builtin::Candidate;
use crate::reserve::{Reservations, Resource};
use topology::{ModuleIx, ModuleKind, PaperPath};

/// Offsets of D images closer than this count as one, ns.
const SAME_OFFSET_NS: u64 = 1_000;

/// The inverting exit an image leaves through straight after its engine.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) struct Exit {
    /// The inverter.
    pub inverter: ModuleIx,
    /// From the start of the image's imaging hold to the start of the
    /// inverter's hold, ns.
    pub offset: u64,
    /// How long the inverter holds the sheet on that visit, ns.
    pub hold: u64,
}

impl Exit {
    /// The exit two candidates' images share: the same inverter at the same
    /// offset, with the shorter hold; `None` (an S image) otherwise.
    pub(super) fn common(a: Option<Exit>, b: Option<Exit>) -> Option<Exit> {
        let (a, b) = (a?, b?);
        (a.inverter == b.inverter && a.offset.abs_diff(b.offset) <= SAME_OFFSET_NS).then_some(
            Exit {
                hold: a.hold.min(b.hold),
                ..a
            },
        )
    }
}

/// An engine image of a candidate: the engine, and its inverting exit.
pub(super) type Image = (ModuleIx, Option<Exit>);

/// The images of `c` in order (its route's marks), each with its inverting
/// exit if the route goes straight from the engine into an inverter (past
/// directors only), timed by `c`'s holds (compiled in `index`): the image
/// is the engine's `k`-th imaging hold for its `k`-th image there, the
/// exit's visit the first hold of the inverter from that start on.
pub(super) fn images(path: &PaperPath, index: &Reservations, c: &Candidate) -> Vec<Image> {
    let module = |i: usize| path.lanes[c.route.lanes[i]].module;
    let mut out: Vec<Image> = Vec::with_capacity(c.route.marks.len());
    for &(at, _) in &c.route.marks {
        let engine = module(at);
        let k = out.iter().filter(|x| x.0 == engine).count();
        let inverter = (at + 1..c.route.lanes.len())
            .map(module)
            .skip_while(|&m| m == engine)
            .find(|&m| !matches!(path.modules[m].kind, ModuleKind::Director { .. }))
            .filter(|&m| matches!(path.modules[m].kind, ModuleKind::Inverter { .. }));
        let exit = inverter.and_then(|inv| {
            let imaging =
                Reservations::holds_on(&c.compiled, index.index_of(&Resource::Imaging(engine))?);
            let &(start, _) = imaging.get(k)?;
            let visits =
                Reservations::holds_on(&c.compiled, index.index_of(&Resource::Module(inv))?);
            let &(s, e) = visits.iter().find(|v| v.0 >= start)?;
            Some(Exit {
                inverter: inv,
                offset: s - start,
                hold: e - s,
            })
        });
        out.push((engine, exit));
    }
    out
}

/// The least period of a cycle whose images are `images` (engine, and the
/// hold of the inverting exit after it, if taken): the longest any engine's
/// images take ([`engine_period`]).
pub(super) fn period_bound(path: &PaperPath, images: impl IntoIterator<Item = Image>) -> u64 {
    let mut per_engine: Vec<(ModuleIx, Vec<Option<Exit>>)> = Vec::new();
    for (e, h) in images {
        match per_engine.iter_mut().find(|x| x.0 == e) {
            Some(x) => x.1.push(h),
            None => per_engine.push((e, vec![h])),
        }
    }
    per_engine
        .iter()
        .map(|(e, holds)| match path.modules[*e].kind {
            ModuleKind::MarkingEngine { image_time_ms, .. } => {
                engine_period(topology::ms_to_ns(image_time_ms), &shared(holds))
            }
            _ => 0,
        })
        .max()
        .unwrap_or(0)
}

/// Each image's inverter hold, if it is a D image: all of the engine's
/// exits on one inverter at one offset, else every image S.
fn shared(exits: &[Option<Exit>]) -> Vec<Option<u64>> {
    let mut d = exits.iter().flatten();
    let first = d.next().copied();
    let one = first.is_some_and(|f| d.all(|x| Exit::common(Some(f), Some(*x)).is_some()));
    exits
        .iter()
        .map(|x| x.filter(|_| one).map(|x| x.hold))
        .collect()
}

/// The least period of one engine's images (`tau` ns each), given each
/// image's inverting-exit hold if it has one (module docs).
pub(super) fn engine_period(tau: u64, holds: &[Option<u64>]) -> u64 {
    let d: Vec<u64> = holds.iter().flatten().copied().collect();
    let (n_d, n_s) = (d.len() as u64, (holds.len() - d.len()) as u64);
    if n_d == 0 {
        return n_s * tau;
    }
    let h = d.iter().copied().min().unwrap_or(0);
    let (q, r) = (n_s / n_d, n_s % n_d);
    r * h.max((q + 2) * tau) + (n_d - r) * h.max((q + 1) * tau)
}

#[cfg(test)]
mod tests {
    use super::engine_period;

    /// The least period of one cyclic order of images (`true` = D): the
    /// `k`-th D image to the next D image, `s` S images between, takes
    /// `max(holds[k], (s + 1) τ)`.
    fn period_of(order: &[bool], tau: u64, holds: &[u64]) -> u64 {
        let n = order.len();
        let ds: Vec<usize> = (0..n).filter(|&i| order[i]).collect();
        if ds.is_empty() {
            return n as u64 * tau;
        }
        (0..ds.len())
            .map(|k| {
                let next = if k + 1 < ds.len() {
                    ds[k + 1]
                } else {
                    ds[0] + n
                };
                let s = (next - ds[k] - 1) as u64;
                holds[k].max((s + 1) * tau)
            })
            .sum()
    }

    /// The least over every cyclic order (`true` = D) of D holds `holds`
    /// (in that order of the D images) and S images.
    fn least(n_d: usize, n_s: usize, tau: u64, holds: &[u64]) -> u64 {
        let n = n_d + n_s;
        (0u32..1 << n)
            .filter(|b| b.count_ones() as usize == n_d)
            .flat_map(|b| {
                let order: Vec<bool> = (0..n).map(|i| b >> i & 1 == 1).collect();
                // Every rotation of the holds over the D positions.
                (0..n_d.max(1)).map(move |r| (order.clone(), r))
            })
            .map(|(order, r)| {
                period_of(
                    &order,
                    tau,
                    &holds[r..]
                        .iter()
                        .chain(&holds[..r])
                        .copied()
                        .collect::<Vec<_>>(),
                )
            })
            .min()
            .unwrap_or(0)
    }

    /// Against every cyclic order of up to 4 D and 4 S images, with
    /// inverter holds below, between and above one and two image times: the
    /// even spread is exact for equal holds and a lower bound for unequal ones.
    #[test]
    fn the_even_spread_is_the_least_over_all_orders() {
        let tau = 800;
        for h in [500, 1071, 1700, 2500] {
            for n_d in 0..=4usize {
                for n_s in 0..=4usize {
                    if n_d + n_s == 0 {
                        continue;
                    }
                    let equal = vec![h; n_d];
                    let holds: Vec<Option<u64>> =
                        (0..n_d + n_s).map(|i| (i < n_d).then_some(h)).collect();
                    let best = least(n_d, n_s, tau, &equal);
                    assert_eq!(engine_period(tau, &holds), best, "{n_d} D, {n_s} S, h {h}");
                    let unequal: Vec<u64> = (0..n_d as u64).map(|i| h + 300 * i).collect();
                    let holds: Vec<Option<u64>> =
                        (0..n_d + n_s).map(|i| unequal.get(i).copied()).collect();
                    let best = least(n_d, n_s, tau, &unequal);
                    assert!(
                        engine_period(tau, &holds) <= best,
                        "{n_d} D, {n_s} S, from {h}"
                    );
                }
            }
        }
    }
}
