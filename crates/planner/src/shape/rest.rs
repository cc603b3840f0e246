//! Where a sheet may rest on its route, waiting for as long as the
//! schedule needs ([`Rest`]).

use topology::{ModuleKind, PaperPath, Route};

/// Where a sheet may rest, waiting for as long as the schedule needs.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Rest {
    /// Wholly inside each inverter it crosses, lead at the inverter's exit
    /// (the inverter stays held while the sheet waits).
    Inverter,
    /// After an inverter, one module before the first director that merges
    /// it back into traffic, on plain nip modules (the inverter is free
    /// again; only the nips gripping the resting sheet are held).
    Rejoin,
    /// After the last image: at the first port past the last engine where
    /// the sheet lies wholly on plain nip modules (a highway or a
    /// connector) and leaves on a plain nip module or a merge. Waiting
    /// there puts its tray time off without holding an engine, an inverter
    /// or a gate, so sheets whose routes differ in length can still leave
    /// in page order at the output's pace.
    Tail,
}

/// Ports where the sheet rests for `rest`; never where a process speed is
/// imposed or a lane has a fixed (imported) transit time.
pub(super) fn rest_ports(
    path: &PaperPath,
    route: &Route,
    sheet_m: f64,
    fixed: &[Option<f64>],
    rest: Rest,
) -> Vec<usize> {
    let kind = |i: usize| &path.modules[path.lanes[route.lanes[i]].module].kind;
    let free = |i: usize| fixed[i].is_none() && path.lanes[route.lanes[i]].transit_ns.is_none();
    let n = route.lanes.len();
    let inverters = (0..n).filter(|&i| {
        matches!(kind(i), ModuleKind::Inverter { .. })
            && path.lanes[route.lanes[i]].length_m >= sheet_m
            && i + 1 < n
            && free(i + 1)
    });
    match rest {
        // Never with the lead at the entry of a module held as a whole (a
        // director right after the inverter): it would be held, and its
        // other lanes blocked, for the whole wait (a hold starting at a
        // rest's port spans the wait, as the verifier counts it).
        Rest::Inverter => inverters
            .filter(|&i| matches!(kind(i + 1), ModuleKind::Nip))
            .map(|i| i + 1)
            .collect(),
        Rest::Rejoin => inverters
            .filter_map(|i| {
                // The first director after the inverter; the sheet rests
                // one lane before it (so it is wholly out of the director),
                // on plain nip lanes holding at least a sheet length.
                let d = (i + 1..n).find(|&j| !matches!(kind(j), ModuleKind::Nip))?;
                let rest = d.checked_sub(1).filter(|&r| r > i + 1)?;
                let held: f64 = (i + 1..rest)
                    .map(|j| path.lanes[route.lanes[j]].length_m)
                    .sum();
                let director = matches!(kind(d), ModuleKind::Director { .. });
                (director && held >= sheet_m && free(rest) && free(rest - 1)).then_some(rest)
            })
            .collect(),
        Rest::Tail => {
            let engine = |i: usize| matches!(kind(i), ModuleKind::MarkingEngine { .. });
            let Some(last) = (0..n).rev().find(|&i| engine(i)) else {
                return Vec::new();
            };
            // Port `j` is the lead's position. The sheet lies on every lane
            // ending past `port_m[j] - sheet_m`: plain nip modules without a
            // fixed transit (the speed at their own start ports does not
            // matter: the sheet passed those at speed). It leaves from rest
            // on lane `j`, on which no speed is imposed: a plain nip module,
            // or a director merging it into traffic, whose gate is held only
            // over the half next to its exit (an inverter, a split's or a
            // cross director's gate entered there would be held for the
            // whole wait). Resting right before such a merge is what helps:
            // on the mixed job, only nip lanes there leave it at 146.4 ppm.
            let end_m = |i: usize| route.starts_m.get(i + 1).copied().unwrap_or(route.length_m);
            let nip = |i: usize| {
                matches!(kind(i), ModuleKind::Nip)
                    && path.lanes[route.lanes[i]].transit_ns.is_none()
            };
            let merge = |j: usize| {
                matches!(kind(j), ModuleKind::Director { .. })
                    && path.junction(route.lanes[j]) == topology::Junction::Exit
            };
            (last + 2..n)
                .find(|&j| {
                    let tail_m = route.starts_m[j] - sheet_m;
                    free(j)
                        && (nip(j) || merge(j))
                        && (0..j).filter(|&i| end_m(i) > tail_m).all(nip)
                })
                .into_iter()
                .collect()
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::shape::imaging::imaging;
    use topology::{Ink, Junction, Mark, RouteRequest, Side};

    /// On the fastest PARC route of every feeder, output and engine (or
    /// pair of engines, duplex), a tail rest lies past the last engine, the
    /// sheet wholly on plain nip modules, and leaves on a nip module or a
    /// merge; some leave on a merge (right before one is where resting
    /// helps the mixed job: 162.8 ppm, 146.4 with nip lanes only, both
    /// measured before the candidates' order was fixed; 166.9 now). No PARC
    /// route's first port with the sheet on nips leads into a split, a
    /// cross director or an inverter, so that exclusion is not exercised.
    #[test]
    fn a_tail_rest_leaves_on_a_nip_module_or_a_merge() {
        let spec = topology::parc::builtin("parc-hypermodular").expect("built-in fixture");
        let path = PaperPath::build(&spec).expect("valid fixture");
        let sheet_m = 0.2794;
        let kind = |l: usize| &path.modules[path.lanes[l].module].kind;
        let of = |f: fn(&ModuleKind) -> bool| path.modules_where(f);
        let mut merges = 0;
        let engines = of(|k| matches!(k, ModuleKind::MarkingEngine { .. }));
        let mark = |side| Mark {
            side,
            ink: Ink::Mono,
        };
        // One image on each engine, and duplex on each pair of engines.
        let mut jobs: Vec<(Vec<Mark>, Vec<usize>)> = Vec::new();
        for &a in &engines {
            jobs.push((vec![mark(Side::Front)], vec![a]));
            for &b in &engines {
                jobs.push((vec![mark(Side::Front), mark(Side::Back)], vec![a, b]));
            }
        }
        for f in of(|k| matches!(k, ModuleKind::Feeder { .. })) {
            for (marks, engines) in &jobs {
                for o in of(|k| matches!(k, ModuleKind::Output { .. })) {
                    let request = RouteRequest {
                        feeder: Some(f),
                        output: Some(o),
                        marks: marks.clone(),
                        engines: engines.clone(),
                        avoid: vec![],
                    };
                    let Some(route) = path.fastest_route(&request) else {
                        continue;
                    };
                    let mut port_m = route.starts_m.clone();
                    port_m.push(route.length_m);
                    let im = imaging(&path, &route, &port_m, sheet_m).expect("a shape");
                    let ports = rest_ports(&path, &route, sheet_m, &im.fixed, Rest::Tail);
                    let n = route.lanes.len();
                    let engine = |i: &usize| {
                        matches!(kind(route.lanes[*i]), ModuleKind::MarkingEngine { .. })
                    };
                    let last = (0..n).rev().find(engine).expect("an engine");
                    let on_nips = |j: usize| {
                        (0..j)
                            .filter(|&i| port_m[i + 1] > port_m[j] - sheet_m)
                            .all(|i| matches!(kind(route.lanes[i]), ModuleKind::Nip))
                    };
                    for &j in &ports {
                        assert!(j > last + 1 && on_nips(j), "port {j} of {:?}", route.lanes);
                        let l = route.lanes[j];
                        let merge = matches!(kind(l), ModuleKind::Director { .. })
                            && path.junction(l) == Junction::Exit;
                        let nip = matches!(kind(l), ModuleKind::Nip);
                        assert!(nip || merge, "leaves into {:?}", kind(l));
                        merges += usize::from(merge);
                    }
                }
            }
        }
        assert!(merges > 0, "no rest before a merge");
    }
}
