//! A director's gate guards the junction of its lanes (the port they share)
//! and the half of each lane next to it. On the PARC fixture, checked
//! against the drawing: lanes meet at their junction and are more than
//! 10 mm apart beyond that half, so two sheets on different lanes can only
//! touch where the gate keeps them apart.

use topology::{Junction, ModuleKind, PaperPath};

fn parc() -> PaperPath {
    let spec = topology::parc::builtin("parc-hypermodular").expect("built-in fixture");
    PaperPath::build(&spec).expect("valid fixture")
}

fn distance(a: (f64, f64), b: (f64, f64)) -> f64 {
    ((a.0 - b.0).powi(2) + (a.1 - b.1).powi(2)).sqrt()
}

#[test]
fn splits_meet_at_their_entry_merges_at_their_exit_crossings_within() {
    let path = parc();
    let mut seen = [0usize; 3];
    for m in path.modules_where(|k| matches!(k, ModuleKind::Director { .. })) {
        let lanes = &path.modules[m].lanes;
        for &l in lanes {
            let lane = &path.lanes[l];
            let others = lanes.iter().filter(|&&o| o != l).map(|&o| &path.lanes[o]);
            let junction = path.junction(l);
            match junction {
                Junction::Entry => assert!(others.clone().all(|o| o.from == lane.from)),
                Junction::Exit => assert!(others.clone().all(|o| o.to == lane.to)),
                Junction::Within => assert!(
                    others.clone().any(|o| o.from != lane.from)
                        && others.clone().any(|o| o.to != lane.to),
                    "{}: a lane sharing one port with all others is not a crossing",
                    path.modules[m].id
                ),
            }
            seen[junction as usize] += 1;
        }
    }
    // 15 two-lane and 2 three-lane splits, as many merges, 6 four-lane crossings.
    assert_eq!(seen, [36, 36, 24]);
}

/// Points every millimetre along a lane's drawing, with their distance
/// from its junction end.
fn samples(g: &topology::Geometry, from_end: bool) -> Vec<((f64, f64), f64)> {
    let len = g.length_mm();
    let n = len.ceil() as usize;
    (0..=n)
        .map(|k| {
            let d = len * k as f64 / n as f64;
            let f = if from_end { 1.0 - d / len } else { d / len };
            (g.point_at(f), d)
        })
        .collect()
}

#[test]
fn lanes_of_a_split_or_merge_are_drawn_apart_but_at_their_junction() {
    let path = parc();
    let mut pairs = 0;
    for m in path.modules_where(|k| matches!(k, ModuleKind::Director { .. })) {
        let lanes = &path.modules[m].lanes;
        for (i, &a) in lanes.iter().enumerate() {
            for &b in &lanes[i + 1..] {
                let j = path.junction(a);
                if j == Junction::Within {
                    continue;
                }
                assert_eq!(j, path.junction(b));
                let drawn = |l: usize| path.lanes[l].geometry.as_ref().expect("drawn");
                let at_end = j == Junction::Exit;
                let (sa, sb) = (samples(drawn(a), at_end), samples(drawn(b), at_end));
                let meet = distance(sa[0].0, sb[0].0);
                assert!(
                    meet < 1e-6,
                    "{}: lanes {meet} mm apart at their junction",
                    path.modules[m].id
                );
                // The gate guards the half of each lane next to the
                // junction: beyond it, each lane is more than 10 mm from
                // the other (a sheet there cannot touch one passing it).
                for (sx, sy) in [(&sa, &sb), (&sb, &sa)] {
                    let half = 0.5 * sx.last().map_or(0.0, |s| s.1);
                    for &(p, d) in sx.iter().filter(|s| s.1 >= half) {
                        let near = sy
                            .iter()
                            .map(|q| distance(p, q.0))
                            .fold(f64::INFINITY, f64::min);
                        assert!(
                            near > 10.0,
                            "{}: {d} mm from the junction, {near} mm from the other lane",
                            path.modules[m].id
                        );
                    }
                }
                pairs += 1;
            }
        }
    }
    assert_eq!(pairs, 15 + 15 + 2 * 3 + 2 * 3);
}
