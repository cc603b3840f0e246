//! A lower bound on an engine assignment's period from its engine
//! complexes: each engine with the inverting exit a sheet takes straight
//! after imaging there.
//!
//! An engine images one sheet per `τ` (its image time). A sheet that leaves
//! it through its inverting exit (a duplex page turned over after its front,
//! a *D* image; an *S* image leaves the other way) reaches that inverter at
//! a fixed time after its image (no wait between: only directors lie
//! between), and the inverter holds it `h`, one sheet at a time. So in the
//! engine's cyclic image order the gap after a D image is at least
//! `max(h, τ)`, and with `s` S images before the next D, at least
//! `max(h, (s + 1) τ)`. With `n_D` D and `n_S` S images the period is at
//! least the sum over the `n_D` gaps, least when the S images are spread
//! evenly: `r` gaps with `q + 1` of them and `n_D − r` with `q`
//! (`n_S = q n_D + r`). Without D images it is `n τ`, the engine's imaging.
//!
//! On the PARC fixture's mixed job the search's own assignment has engine-1
//! image both colour-front duplex pages (D, `h` = 1.07 s) and a colour
//! simplex page (S): `0.8 + 0.8 + 1.07 = 2.67 s`, which its cycle of
//! 2.683 s meets. The assignment of 2.659 s moves a front to engine-4 round
//! the return path.

use crate::builtin::Candidate;
use crate::reserve::{Reservations, Resource};
use topology::{ModuleIx, ModuleKind, PaperPath};

/// An engine image of a candidate: the engine, and the inverting exit it
/// leaves through with that exit's hold (ns), if it does.
pub(super) type Image = (ModuleIx, Option<(ModuleIx, u64)>);

/// The images of `c` in order, each with its inverting exit if the route
/// goes straight from the engine into an inverter (past directors only),
/// and how long `c` holds that inverter (its holds compiled in `index`).
pub(super) fn images(path: &PaperPath, index: &Reservations, c: &Candidate) -> Vec<Image> {
    let modules: Vec<ModuleIx> = c
        .route
        .lanes
        .iter()
        .map(|&l| path.lanes[l].module)
        .collect();
    let mut out = Vec::with_capacity(c.engines.len());
    let mut next = c.engines.iter().peekable();
    for (i, &m) in modules.iter().enumerate() {
        let leaves = modules.get(i + 1).is_none_or(|&n| n != m);
        if !(leaves && next.peek() == Some(&&m)) {
            continue;
        }
        next.next();
        let exit = modules[i + 1..]
            .iter()
            .copied()
            .find(|&n| !matches!(path.modules[n].kind, ModuleKind::Director { .. }))
            .filter(|&n| matches!(path.modules[n].kind, ModuleKind::Inverter { .. }));
        let hold = exit.map(|inv| {
            let id = index.index_of(&Resource::Module(inv));
            (
                inv,
                id.and_then(|id| Reservations::held_on(&c.compiled, id))
                    .unwrap_or(0),
            )
        });
        out.push((m, hold));
    }
    out
}

/// The least period of a cycle whose images are `images` (engine, and the
/// hold of the inverting exit after it, if taken): the longest any engine's
/// images take ([`engine_period`]).
pub(super) fn period_bound(
    path: &PaperPath,
    images: impl IntoIterator<Item = (ModuleIx, Option<u64>)>,
) -> u64 {
    let mut per_engine: Vec<(ModuleIx, Vec<Option<u64>>)> = Vec::new();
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
                engine_period(topology::ms_to_ns(image_time_ms), holds)
            }
            _ => 0,
        })
        .max()
        .unwrap_or(0)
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

    /// The least period of one cyclic order of images (`true` = D): each
    /// D image to the next D image, `s` S images between, takes
    /// `max(h, (s + 1) τ)`.
    fn period_of(order: &[bool], tau: u64, h: u64) -> u64 {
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
                h.max((s + 1) * tau)
            })
            .sum()
    }

    /// Against every cyclic order of up to 4 D and 4 S images, with
    /// inverter holds below, between and above one and two image times.
    #[test]
    fn the_even_spread_is_the_least_over_all_orders() {
        let tau = 800;
        for h in [500, 1071, 1700, 2500] {
            for n_d in 0..=4usize {
                for n_s in 0..=4usize {
                    let n = n_d + n_s;
                    if n == 0 {
                        continue;
                    }
                    let best = (0u32..1 << n)
                        .filter(|b| b.count_ones() as usize == n_d)
                        .map(|b| {
                            let order: Vec<bool> = (0..n).map(|i| b >> i & 1 == 1).collect();
                            period_of(&order, tau, h)
                        })
                        .min()
                        .unwrap_or(0);
                    let holds: Vec<Option<u64>> = (0..n).map(|i| (i < n_d).then_some(h)).collect();
                    assert_eq!(engine_period(tau, &holds), best, "{n_d} D, {n_s} S, h {h}");
                }
            }
        }
    }
}
