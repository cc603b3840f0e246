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
