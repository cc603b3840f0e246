//! Candidates: the ways to serve a kind of sheet (route, engines, shape,
//! holds), built once per kind and output and cached; for cycles also,
//! built when a cycle first asks, the routes that enter or leave an engine
//! by its other ramp and the shapes that rest after the last image.

use super::{BuiltinPlanner, Candidate, Key, split_segments};
use crate::request::SheetRequest;
use crate::reserve::{Hold, Resource};
use crate::shape::{Rest, Shape};
use std::sync::Arc;
use topology::{Ink, Mark, ModuleIx, ModuleKind, Route, RouteRequest};

impl BuiltinPlanner<'_> {
    /// Candidates for a sheet kind towards `output`, built once and cached,
    /// quickest first (by time from feed to tray).
    pub(super) fn candidates(&mut self, r: &SheetRequest, output: ModuleIx) -> Vec<Arc<Candidate>> {
        self.candidates_with(r, output, true)
    }

    /// [`Self::candidates`], without those for cycles only unless `cycles`.
    pub(super) fn candidates_with(
        &mut self,
        r: &SheetRequest,
        output: ModuleIx,
        cycles: bool,
    ) -> Vec<Arc<Candidate>> {
        let key_marks: Vec<(bool, bool)> = r
            .marks
            .iter()
            .map(|m| (m.side == topology::Side::Back, m.ink == Ink::Colour))
            .collect();
        let merged: Key = (
            key_marks.clone(),
            r.feeder,
            output,
            r.length_m.to_bits(),
            cycles,
        );
        if let Some(out) = self.merged.get(&merged) {
            return out.clone();
        }
        let mut out = Vec::new();
        for feeder in self.feeders(r) {
            let mut mine = Vec::new();
            // For cycles only, built when a cycle first asks: routes into
            // or out of an engine by its other ramp ([`Self::side_variants`];
            // sheet by sheet, the fastest route per assignment is what the
            // budget should go to) and rests after the last image
            // ([`Rest::Tail`]: a sheet planned alone gains nothing by
            // waiting before the tray).
            let parts: &[bool] = if cycles { &[false, true] } else { &[false] };
            for &extras in parts {
                let key: Key = (
                    key_marks.clone(),
                    feeder,
                    output,
                    r.length_m.to_bits(),
                    extras,
                );
                if !self.cache.contains_key(&key) {
                    let built = self.build_candidates(&r.marks, feeder, output, r.length_m, extras);
                    let compiled = built
                        .into_iter()
                        .map(|(mut c, holds)| {
                            c.compiled = self.reservations.compile(&holds);
                            split_segments(&mut c);
                            Arc::new(c)
                        })
                        .collect();
                    self.cache.insert(key.clone(), compiled);
                }
                // The extras' other order of images may repeat a plain one.
                let fresh: Vec<Arc<Candidate>> = self.cache[&key]
                    .iter()
                    .filter(|c| {
                        !extras
                            || !mine.iter().any(|o: &Arc<Candidate>| {
                                o.route.lanes == c.route.lanes && o.shape.buffers == c.shape.buffers
                            })
                    })
                    .cloned()
                    .collect();
                mine.extend(fresh);
            }
            mine.sort_by_key(|c| c.tray_ns);
            out.extend(mine);
        }
        // Quickest first over all feeders (stable: ties keep the feeders'
        // order): a cycle takes the first `CANDIDATES` of each slot, which
        // were all the first feeder's while each feeder's were sorted on
        // their own (the mixed job: 162.8 ppm then, 166.9 now).
        out.sort_by_key(|c| c.tray_ns);
        self.merged.insert(merged, out.clone());
        out
    }

    /// Candidates for every order of the images (a duplex sheet may be
    /// imaged back first when its feeder presents the back): those for
    /// cycles only if `extras`, else the others.
    fn build_candidates(
        &self,
        marks: &[Mark],
        feeder: Option<ModuleIx>,
        output: ModuleIx,
        sheet_m: f64,
        extras: bool,
    ) -> Vec<(Candidate, Vec<Hold>)> {
        let mut out = self.build_ordered(marks, feeder, output, sheet_m, extras);
        if marks.len() == 2 && marks[0].side != marks[1].side {
            let reversed = [marks[1], marks[0]];
            for c in self.build_ordered(&reversed, feeder, output, sheet_m, extras) {
                // The same lanes in the other order of images is the same plan.
                let same = |o: &(Candidate, Vec<Hold>)| {
                    o.0.route.lanes == c.0.route.lanes && o.0.shape.buffers == c.0.shape.buffers
                };
                if !out.iter().any(same) {
                    out.push(c);
                }
            }
            out.sort_by_key(|c| c.0.tray_ns);
        }
        out
    }

    fn build_ordered(
        &self,
        marks: &[Mark],
        feeder: Option<ModuleIx>,
        output: ModuleIx,
        sheet_m: f64,
        extras: bool,
    ) -> Vec<(Candidate, Vec<Hold>)> {
        let engines = self
            .path
            .modules_where(|k| matches!(k, ModuleKind::MarkingEngine { .. }));
        let mut combos: Vec<Vec<ModuleIx>> = vec![Vec::new()];
        for mark in marks {
            let able: Vec<ModuleIx> = engines
                .iter()
                .copied()
                .filter(|&e| matches!(self.path.modules[e].kind, ModuleKind::MarkingEngine { ink, .. } if ink.can_print(mark.ink)))
                .collect();
            combos = combos
                .iter()
                .flat_map(|c| able.iter().map(move |&e| [c.clone(), vec![e]].concat()))
                .collect();
        }
        let mut seen: Vec<Vec<usize>> = Vec::new();
        let mut out = Vec::new();
        for combo in combos {
            let request = RouteRequest {
                feeder,
                output: Some(output),
                marks: marks.to_vec(),
                engines: combo.clone(),
                avoid: self.avoid.clone(),
            };
            let rules = self.config.imported.as_deref();
            let request = crate::imported::route_request(rules, self.path, request);
            let Some(first) = self.path.fastest_route(&request) else {
                continue;
            };
            let variants = if extras {
                self.side_variants(&request, &first)
            } else {
                Vec::new()
            };
            let sided =
                std::iter::once((first, false)).chain(variants.into_iter().map(|r| (r, true)));
            for (route, side) in sided {
                if !crate::imported::route_allowed(rules, self.path, &route) {
                    continue;
                }
                if seen.contains(&route.lanes) {
                    continue;
                }
                seen.push(route.lanes.clone());
                let laws = |m: usize| self.config.law(m);
                // Never resting, or resting in an inverter or before rejoining.
                let rests = Shape::rests(self.path, &route, sheet_m);
                for rest in std::iter::once(None).chain(rests.into_iter().map(Some)) {
                    // For cycles only: the side variants and the tail rests.
                    if (side || rest == Some(Rest::Tail)) != extras {
                        continue;
                    }
                    let forward_only = self.config.forward_only;
                    let Some(shape) =
                        Shape::with_rest(self.path, &route, sheet_m, &laws, forward_only, rest)
                    else {
                        continue;
                    };
                    let mut holds = self.holds(&shape);
                    scarce_first(&mut holds);
                    let tray_ns = *shape.port_ns.last().unwrap_or(&0);
                    let waste = self.waste(marks, &combo);
                    let candidate = Candidate {
                        route: route.clone(),
                        marks: marks.to_vec(),
                        engines: combo.clone(),
                        output,
                        shape,
                        compiled: Vec::new(),
                        segments: Vec::new(),
                        bridging: Vec::new(),
                        hold_segs: Vec::new(),
                        tray_ns,
                        waste,
                        tail: rest == Some(Rest::Tail),
                    };
                    out.push((candidate, holds));
                }
            }
        }
        out.sort_by_key(|c| c.0.tray_ns);
        out
    }

    /// Other ways into and out of the engines of `route`: for each image,
    /// the fastest route avoiding the plain nip module two lanes before the
    /// engine (the ramp the sheet came down or up) or two lanes after it
    /// (the ramp it leaves by). An engine's merge and split gates are held
    /// while a sheet passes half their lane at the process speed and switch
    /// only between sheets, so entering or leaving from the other side is often what
    /// lets two sheets share an engine.
    fn side_variants(&self, request: &RouteRequest, route: &Route) -> Vec<Route> {
        let mut out = Vec::new();
        for &(k, _) in &route.marks {
            for j in [k.checked_sub(2), Some(k + 2)].into_iter().flatten() {
                let Some(&l) = route.lanes.get(j) else {
                    continue;
                };
                let m = self.path.lanes[l].module;
                if !matches!(
                    self.path.modules[m].kind,
                    ModuleKind::Nip | ModuleKind::Inverter { .. }
                ) || request.avoid.contains(&m)
                {
                    continue;
                }
                let mut other = request.clone();
                other.avoid.push(m);
                out.extend(self.path.fastest_route(&other));
            }
        }
        out
    }

    /// Mono images that `engines` would make on colour engines.
    fn waste(&self, marks: &[Mark], engines: &[ModuleIx]) -> u32 {
        let colour = |e: ModuleIx| {
            matches!(
                self.path.modules[e].kind,
                ModuleKind::MarkingEngine {
                    ink: Ink::Colour,
                    ..
                }
            )
        };
        let n = marks
            .iter()
            .zip(engines)
            .filter(|&(m, &e)| m.ink == Ink::Mono && colour(e))
            .count();
        n as u32
    }
}

/// Scarce resources first (a stable sort): a conflict there restarts a fit
/// before the many nip holds are scanned.
pub(super) fn scarce_first(holds: &mut [Hold]) {
    holds.sort_by_key(|h| {
        !matches!(
            h.resource,
            Resource::Imaging(_)
                | Resource::Module(_)
                | Resource::DirectorLane(..)
                | Resource::Feed(_)
        )
    });
}
