//! Structural checks of the built-in fixtures: port rules, geometry that
//! closes, nip gaps, counts of the PARC layout, and the validated model.

use super::build::length;
use super::*;
use crate::spec::{DirectorRole, Geometry, Ink, ModuleKind};
use std::collections::BTreeMap;

/// First and last point and the unit tangents there.
type Ends = ((f64, f64), (f64, f64), (f64, f64), (f64, f64));

fn ends(g: &Geometry) -> Ends {
    let unit = |a: (f64, f64), b: (f64, f64)| {
        let d = (b.0 - a.0).hypot(b.1 - a.1);
        ((b.0 - a.0) / d, (b.1 - a.1) / d)
    };
    match g {
        Geometry::Line { from, to } => (*from, *to, unit(*from, *to), unit(*from, *to)),
        Geometry::Polyline(p) => {
            let n = p.len();
            (p[0], p[n - 1], unit(p[0], p[1]), unit(p[n - 2], p[n - 1]))
        }
        Geometry::Arc {
            center,
            radius_mm,
            start_deg,
            sweep_deg,
        } => {
            let at = |deg: f64| {
                let (s, c) = deg.to_radians().sin_cos();
                let sign = sweep_deg.signum();
                (
                    (center.0 + radius_mm * c, center.1 + radius_mm * s),
                    (-s * sign, c * sign),
                )
            };
            let (p0, t0) = at(*start_deg);
            let (p1, t1) = at(start_deg + sweep_deg);
            (p0, p1, t0, t1)
        }
    }
}

fn close(a: (f64, f64), b: (f64, f64)) -> bool {
    (a.0 - b.0).abs() < 1e-9 && (a.1 - b.1).abs() < 1e-9
}

/// A lane end at a port: module id, point, tangent, distance to the
/// lane's nearest nip.
type LaneEnd = (String, (f64, f64), (f64, f64), f64);

/// Every port: which modules enter and leave it, and the geometry there.
#[derive(Default)]
struct PortUse {
    entering: Vec<LaneEnd>,
    leaving: Vec<LaneEnd>,
}

fn ports(spec: &FixtureSpec) -> BTreeMap<String, PortUse> {
    let mut out: BTreeMap<String, PortUse> = BTreeMap::new();
    for m in &spec.modules {
        for l in &m.lanes {
            let g = l.path.as_ref().expect("built-ins have geometry");
            let len = length(g);
            let (p0, p1, t0, t1) = ends(g);
            let first = l.nips.first().map_or(f64::NAN, |n| n.at_mm);
            let last = l.nips.last().map_or(f64::NAN, |n| len - n.at_mm);
            if let Some(f) = &l.from {
                let e = out.entry(f.clone()).or_default();
                e.leaving.push((m.id.clone(), p0, t0, first));
            }
            if let Some(t) = &l.to {
                let e = out.entry(t.clone()).or_default();
                e.entering.push((m.id.clone(), p1, t1, last));
            }
        }
    }
    out
}

fn check_structure(spec: &FixtureSpec) {
    let mut ids = std::collections::BTreeSet::new();
    for m in &spec.modules {
        assert!(ids.insert(m.id.clone()), "duplicate id {}", m.id);
        let director = matches!(m.kind, ModuleKind::Director { .. });
        assert!(
            director || m.lanes.len() == 1,
            "{}: one lane unless a director",
            m.id
        );
        for l in &m.lanes {
            let feeder = matches!(m.kind, ModuleKind::Feeder { .. });
            let output = matches!(m.kind, ModuleKind::Output { .. });
            assert_eq!(
                l.from.is_none(),
                feeder,
                "{}: only feeders lack `from`",
                m.id
            );
            assert_eq!(l.to.is_none(), output, "{}: only outputs lack `to`", m.id);
            let len = length(l.path.as_ref().unwrap());
            assert!(l.length_mm.is_none());
            assert!(
                (2..=4).contains(&l.nips.len()),
                "{}: {} nips",
                m.id,
                l.nips.len()
            );
            for w in l.nips.windows(2) {
                assert!(w[1].at_mm > w[0].at_mm && w[1].at_mm - w[0].at_mm <= MAX_NIP_GAP_MM);
            }
            assert!(l.nips[0].at_mm > 0.0 && l.nips.last().unwrap().at_mm < len);
        }
    }
    for (name, p) in ports(spec) {
        assert!(
            !p.entering.is_empty() && !p.leaving.is_empty(),
            "port {name} dangles"
        );
        let one = |v: &[LaneEnd]| v.iter().all(|e| e.0 == v[0].0);
        assert!(one(&p.entering), "port {name} entered by several modules");
        assert!(one(&p.leaving), "port {name} left by several modules");
        for (a, pa, ta, tail) in &p.entering {
            for (b, pb, tb, head) in &p.leaving {
                assert!(close(*pa, *pb), "{a} -> {name} -> {b}: {pa:?} vs {pb:?}");
                assert!(
                    close(*ta, *tb),
                    "{a} -> {name} -> {b}: kink {ta:?} vs {tb:?}"
                );
                assert!(
                    tail + head <= MAX_NIP_GAP_MM,
                    "{a} -> {b}: gap {}",
                    tail + head
                );
            }
        }
    }
}

#[test]
fn every_builtin_is_well_formed_and_validates() {
    for name in BUILTINS {
        let spec = builtin(name).unwrap();
        assert_eq!(spec.name, *name);
        check_structure(&spec);
        if let Err(e) = crate::PaperPath::build(&spec) {
            panic!("{name}: {:#?}", e.0);
        }
        assert!(header(name).unwrap().len() > 3);
    }
    assert!(builtin("nope").is_none() && header("nope").is_none());
}

#[test]
fn pure_functions() {
    for name in BUILTINS {
        assert_eq!(builtin(name), builtin(name));
    }
}

#[test]
fn hypermodular_matches_fig1() {
    let spec = hypermodular();
    let count =
        |f: &dyn Fn(&ModuleKind) -> bool| spec.modules.iter().filter(|m| f(&m.kind)).count();
    let role = |r: DirectorRole| move |k: &ModuleKind| matches!(k, ModuleKind::Director { role, .. } if *role == r);
    assert_eq!(spec.modules.len(), 162);
    assert_eq!(count(&|k| matches!(k, ModuleKind::Feeder { .. })), 3);
    assert_eq!(count(&|k| matches!(k, ModuleKind::Output { .. })), 3);
    // The return path's inverter and each engine's exit towards highway-2.
    assert_eq!(count(&|k| matches!(k, ModuleKind::Inverter { .. })), 5);
    for e in 1..=4 {
        let kind = |id: String| &spec.modules.iter().find(|m| m.id == id).unwrap().kind;
        let (hw2, other) = if e <= 2 { (2, 1) } else { (2, 3) };
        assert!(matches!(
            kind(format!("engine-{e}-to-hw{hw2}")),
            ModuleKind::Inverter { .. }
        ));
        assert!(matches!(
            kind(format!("engine-{e}-to-hw{other}")),
            ModuleKind::Nip
        ));
    }
    let engines: Vec<Ink> = spec
        .modules
        .iter()
        .filter_map(|m| match m.kind {
            ModuleKind::MarkingEngine { ink, .. } => Some(ink),
            _ => None,
        })
        .collect();
    assert_eq!(engines, [Ink::Colour, Ink::Mono, Ink::Mono, Ink::Colour]);
    assert_eq!(count(&role(DirectorRole::Cross)), 6);
    assert!(count(&role(DirectorRole::OffRamp)) >= 10);
    assert!(count(&role(DirectorRole::OnRamp)) >= 10);
    for k in 1..=3 {
        let g = format!("highway-{k}");
        let n = spec
            .modules
            .iter()
            .filter(|m| m.group.as_deref() == Some(&g))
            .count();
        assert_eq!(n, HIGHWAY_COLUMNS);
    }
    // Feeders on the left, outputs on the right.
    let xs = |pred: fn(&ModuleKind) -> bool| -> Vec<f64> {
        let mut v = Vec::new();
        for m in spec.modules.iter().filter(|m| pred(&m.kind)) {
            let (p0, p1, ..) = ends(m.lanes[0].path.as_ref().unwrap());
            v.extend([p0.0, p1.0]);
        }
        v
    };
    let all = xs(|_| true);
    let (lo, hi) = all
        .iter()
        .fold((f64::MAX, f64::MIN), |(a, b), &x| (a.min(x), b.max(x)));
    assert!(
        xs(|k| matches!(k, ModuleKind::Feeder { .. }))
            .iter()
            .all(|&x| x <= 0.0 && x >= lo)
    );
    assert!(
        xs(|k| matches!(k, ModuleKind::Output { .. }))
            .iter()
            .all(|&x| x >= hi - MODULE_MM)
    );
    // Highway nips are the fast ones.
    for m in &spec.modules {
        let highway = m.group.as_deref().is_some_and(|g| g.starts_with("highway"));
        for n in m.lanes.iter().flat_map(|l| &l.nips) {
            assert_eq!(n.v_max_mps == HIGHWAY_NIPS.v_max_mps, highway, "{}", m.id);
        }
    }
}

#[test]
fn letter_is_about_two_modules() {
    let ratio = crate::spec::SheetSize::letter().length_mm / MODULE_MM;
    assert!((1.9..2.1).contains(&ratio));
}

#[test]
fn nip_gaps_are_short() {
    for name in BUILTINS {
        let gap = max_nip_gap(&builtin(name).unwrap());
        assert!(gap > 0.0 && gap <= MAX_NIP_GAP_MM, "{name}: {gap}");
    }
    assert!((max_nip_gap(&hypermodular()) - ENGINE_MM / 3.0).abs() < 0.2);
}

/// Ports reachable from `start` along lanes (lanes' `from` → `to`).
fn reachable(spec: &FixtureSpec, start: &str) -> std::collections::BTreeSet<String> {
    let mut seen = std::collections::BTreeSet::from([start.to_owned()]);
    let mut todo = vec![start.to_owned()];
    while let Some(p) = todo.pop() {
        for l in spec.modules.iter().flat_map(|m| &m.lanes) {
            if let (Some(f), Some(t)) = (&l.from, &l.to)
                && *f == p
                && seen.insert(t.clone())
            {
                todo.push(t.clone());
            }
        }
    }
    seen
}

#[test]
fn every_engine_is_reachable_from_every_feeder_and_reaches_every_output() {
    let spec = hypermodular();
    let lane0 = |id: &str| &spec.modules.iter().find(|m| m.id == id).unwrap().lanes[0];
    let outputs: Vec<String> = (1..=3)
        .map(|k| lane0(&format!("output-{k}")).from.clone().unwrap())
        .collect();
    for k in 1..=3 {
        let from_feeder = reachable(&spec, lane0(&format!("feeder-{k}")).to.as_deref().unwrap());
        for e in 1..=4 {
            assert!(
                from_feeder.contains(&format!("engine-{e}.in")),
                "feeder-{k} -> engine-{e}"
            );
            let after = reachable(&spec, &format!("engine-{e}.out"));
            for o in &outputs {
                assert!(after.contains(o), "engine-{e} -> {o}");
            }
            // Duplex: back round through the inverter to every engine.
            assert!(after.contains("inverter.out"), "engine-{e} -> inverter");
        }
    }
    let after_inverter = reachable(&spec, "inverter.out");
    for e in 1..=4 {
        assert!(
            after_inverter.contains(&format!("engine-{e}.in")),
            "inverter -> engine-{e}"
        );
    }
}

#[test]
fn duplex_routes_exist_between_every_feeder_and_output() {
    use crate::{Mark, RouteRequest, Side};
    let path = crate::PaperPath::build(&hypermodular()).unwrap();
    let marks = vec![
        Mark {
            side: Side::Front,
            ink: Ink::Colour,
        },
        Mark {
            side: Side::Back,
            ink: Ink::Mono,
        },
    ];
    for k in 1..=3 {
        for o in 1..=3 {
            let request = RouteRequest {
                feeder: path.module(&format!("feeder-{k}")),
                output: path.module(&format!("output-{o}")),
                marks: marks.clone(),
                ..Default::default()
            };
            let route = path.fastest_route(&request);
            let route = route.unwrap_or_else(|| panic!("no duplex route feeder-{k} -> output-{o}"));
            // Turned over an odd number of times between the two images.
            let (front, back) = (route.marks[0].0, route.marks[1].0);
            let inverts = route.lanes[front..back]
                .iter()
                .filter(|&&l| path.lanes[l].inverts)
                .count();
            assert_eq!(inverts % 2, 1, "feeder-{k} -> output-{o}");
        }
    }
}

#[test]
fn a_duplex_sheet_is_turned_over_between_the_engine_columns() {
    use crate::{Mark, RouteRequest, Side};
    let path = crate::PaperPath::build(&hypermodular()).unwrap();
    let mark = |side, ink| Mark { side, ink };
    let id = |m: &str| path.module(m).unwrap();
    // Front in the left column, back in the right: no return path.
    for (front, back) in [(1, 2), (1, 4), (3, 2), (3, 4)] {
        let request = RouteRequest {
            feeder: path.module("feeder-1"),
            output: path.module("output-1"),
            marks: vec![mark(Side::Front, Ink::Mono), mark(Side::Back, Ink::Mono)],
            engines: vec![
                id(&format!("engine-{front}")),
                id(&format!("engine-{back}")),
            ],
            ..Default::default()
        };
        let route = path.fastest_route(&request).unwrap();
        let modules: Vec<usize> = route.lanes.iter().map(|&l| path.lanes[l].module).collect();
        assert!(
            !modules.contains(&id("inverter")),
            "engine-{front} -> engine-{back}"
        );
        assert!(modules.contains(&id(&format!("engine-{front}-to-hw2"))));
    }
}
