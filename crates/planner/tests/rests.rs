//! Where a sheet may rest. A rest with the lead at the entry of a module
//! held as a whole (a director, an inverter) would hold it, and block its
//! other lanes, for the whole wait. A rest tried with the lead at an
//! inverter's entry showed the danger: the fit then counted a hold starting
//! at a rest's port as starting after the wait, while the verifier counts
//! a module as held from the lead's arrival, and two sheets met in the
//! inverter. The fit now counts such a hold through the wait
//! (`builtin::tests::a_hold_starting_at_a_rest_spans_the_wait`), and the
//! rests stay off such doors.

mod common;

use common::{build, lane, module, transport};
use planner::shape::{Rest, Shape};
use topology::{DirectorRole, ModuleKind, PaperPath, RouteRequest, Side};

/// Feeder, `approach` (plain nips before the inverter), inverter, then
/// either a plain nip or a merge director (with a second feeder on its
/// other lane), transport, output.
fn line(approach: &[f64], director_after: bool) -> PaperPath {
    let (a, v) = (10.0, 1.0);
    let feeder = |id: &str, to: &str| {
        let kind = ModuleKind::Feeder {
            feed_interval_ms: 0.0,
            presents: Side::Front,
        };
        module(id, kind, vec![lane(None, Some(to), 200.0, 2, a, v)])
    };
    let mut ms = vec![feeder("feeder", "p.n0")];
    let mut at = "p.n0".to_string();
    for (k, &len) in approach.iter().enumerate() {
        let to = format!("p.a{k}");
        ms.push(transport(&format!("a{k}"), &at, &to, len, a, v));
        at = to;
    }
    let inv = ModuleKind::Inverter { dwell_ms: 100.0 };
    ms.push(module(
        "inv",
        inv,
        vec![lane(Some(&at), Some("p.inv"), 300.0, 3, a, v)],
    ));
    if director_after {
        ms.push(feeder("feeder-2", "p.f2"));
        let merge = ModuleKind::Director {
            role: DirectorRole::OnRamp,
            switch_time_ms: 20.0,
        };
        ms.push(module(
            "merge",
            merge,
            vec![
                lane(Some("p.inv"), Some("p.after"), 150.0, 2, a, v),
                lane(Some("p.f2"), Some("p.after"), 150.0, 2, a, v),
            ],
        ));
    } else {
        ms.push(transport("n1", "p.inv", "p.after", 150.0, a, v));
    }
    ms.push(transport("t9", "p.after", "p.t9", 200.0, a, v));
    let output = ModuleKind::Output {
        capacity_sheets: 0,
        facing: None,
    };
    ms.push(module(
        "output",
        output,
        vec![lane(Some("p.t9"), None, 200.0, 2, a, v)],
    ));
    build(279.4, ms)
}

/// The rest ports of every way to rest on the route from `feeder`, and
/// the modules whose lanes start there.
fn rest_modules(path: &PaperPath) -> Vec<(Rest, Vec<ModuleKind>)> {
    let feeder = path.modules.iter().position(|m| m.id == "feeder");
    let request = RouteRequest {
        feeder,
        output: None,
        marks: Vec::new(),
        engines: Vec::new(),
        avoid: Vec::new(),
    };
    let route = path.fastest_route(&request).expect("a route");
    let laws = |_| Default::default();
    Shape::rests(path, &route, 0.2794)
        .into_iter()
        .map(|rest| {
            let shape = Shape::with_rest(path, &route, 0.2794, &laws, false, Some(rest))
                .expect("a shape for every rest offered");
            let kinds = shape
                .buffers
                .iter()
                .map(|&b| path.modules[path.lanes[route.lanes[b]].module].kind.clone())
                .collect();
            (rest, kinds)
        })
        .collect()
}

#[test]
fn a_sheet_rests_only_where_the_next_module_is_a_plain_nip() {
    for director_after in [false, true] {
        for approach in [&[150.0, 150.0, 150.0][..], &[150.0]] {
            let path = line(approach, director_after);
            let found = rest_modules(&path);
            for (rest, kinds) in &found {
                for kind in kinds {
                    assert!(
                        matches!(kind, ModuleKind::Nip),
                        "{rest:?} rests at the entry of {kind:?} ({approach:?}, director after: {director_after})"
                    );
                }
            }
            // In the inverter, lead at its exit: only onto a plain nip.
            let offered = found.iter().any(|(r, _)| *r == Rest::Inverter);
            assert_eq!(offered, !director_after, "{approach:?}");
        }
    }
}
