//! Checks that an answer names a real route, and which of its lanes make
//! which image.

use super::wire::ids;
use topology::{Mark, ModuleIx, ModuleKind, PaperPath, PortKind, Side};

/// The lanes of a route given as module ids: the one chain of lanes, each
/// starting where the previous ends, from a feeder's source to a tray.
pub(super) fn lanes_through(path: &PaperPath, modules: &[String]) -> Result<Vec<usize>, String> {
    let ms = modules
        .iter()
        .map(|id| {
            path.module(id)
                .ok_or_else(|| format!("unknown module '{id}' in \"modules\""))
        })
        .collect::<Result<Vec<_>, _>>()?;
    if ms.is_empty() {
        return Err("the route is empty".into());
    }
    // A route crosses each lane at most once in practice; far more modules
    // than lanes is a loop, refused before the search (and not echoed).
    if ms.len() > 2 * path.lanes.len() {
        return Err(format!(
            "the route lists {} modules; the printer has {} lanes",
            ms.len(),
            path.lanes.len()
        ));
    }
    let mut found: Vec<Vec<usize>> = Vec::new();
    let mut stack: Vec<Vec<usize>> = path.modules[ms[0]]
        .lanes
        .iter()
        .filter(|&&l| path.ports[path.lanes[l].from].kind == PortKind::Source)
        .map(|&l| vec![l])
        .collect();
    let mut budget = 100_000;
    while let Some(chain) = stack.pop() {
        budget -= 1;
        if budget == 0 || found.len() > 1 {
            break;
        }
        let last = path.lanes[chain[chain.len() - 1]].to;
        let Some(&m) = ms.get(chain.len()) else {
            if path.ports[last].kind == PortKind::Tray {
                found.push(chain);
            }
            continue;
        };
        for &l in &path.modules[m].lanes {
            if path.lanes[l].from == last {
                stack.push([chain.as_slice(), &[l]].concat());
            }
        }
    }
    match found.len() {
        n if n > 1 => {
            Err("the modules name more than one chain of lanes: give \"lanes\" instead".into())
        }
        // Out of budget, one chain found is not proved the only one.
        _ if budget == 0 => Err(format!(
            "the search for the one chain of lanes through the {} modules ran out of budget: \
             give \"lanes\" instead",
            modules.len()
        )),
        0 => Err(format!(
            "no chain of lanes from a feeder to a tray crosses the modules {} in this order",
            super::link::clip(&format!("{modules:?}"))
        )),
        _ => Ok(found.remove(0)),
    }
}

/// A real route: continuous, from an allowed feeder's source to an allowed
/// output's tray, through no failed module.
pub(super) fn check_ends(
    path: &PaperPath,
    lanes: &[usize],
    feeders: &[ModuleIx],
    outputs: &[ModuleIx],
    avoid: &[ModuleIx],
) -> Result<(), String> {
    let (Some(&first), Some(&last)) = (lanes.first(), lanes.last()) else {
        return Err("the route is empty".into());
    };
    if let Some(&bad) = lanes.iter().find(|&&l| l >= path.lanes.len()) {
        return Err(format!(
            "lane {bad} does not exist (the fixture has {})",
            path.lanes.len()
        ));
    }
    if lanes.len() > 4 * path.lanes.len() {
        return Err(format!(
            "the route has {} lanes, more than four times the fixture's",
            lanes.len()
        ));
    }
    let name = |l: usize| &path.modules[path.lanes[l].module].id;
    if let Some(w) = lanes
        .windows(2)
        .find(|w| path.lanes[w[0]].to != path.lanes[w[1]].from)
    {
        return Err(format!(
            "lane {} ('{}') does not start where lane {} ('{}') ends",
            w[1],
            name(w[1]),
            w[0],
            name(w[0])
        ));
    }
    let (fm, om) = (path.lanes[first].module, path.lanes[last].module);
    if path.ports[path.lanes[first].from].kind != PortKind::Source || !feeders.contains(&fm) {
        return Err(format!(
            "the route starts at '{}', not at an allowed feeder {:?}",
            name(first),
            ids(path, feeders)
        ));
    }
    if path.ports[path.lanes[last].to].kind != PortKind::Tray || !outputs.contains(&om) {
        return Err(format!(
            "the route ends at '{}', not in the tray of an allowed output {:?}",
            name(last),
            ids(path, outputs)
        ));
    }
    if let Some(&l) = lanes
        .iter()
        .find(|&&l| avoid.contains(&path.lanes[l].module))
    {
        return Err(format!("the route crosses '{}', which has failed", name(l)));
    }
    Ok(())
}

/// Route positions of the images, and the engines in the order they image.
pub(super) type Images = (Vec<(usize, Mark)>, Vec<ModuleIx>);

/// Which lane makes which image, and the engines in the order they image.
/// Image `j` is made at the first lane of `engines[j]` after image `j − 1`
/// (the verifier's convention), which must face a side still needing an
/// image it can print. Without `engines`, every engine lane facing such a
/// side makes it. The tray's `facing` must match at the end.
pub(super) fn images(
    path: &PaperPath,
    lanes: &[usize],
    wanted: &[Mark],
    engines: Option<&[ModuleIx]>,
) -> Result<Images, String> {
    let mut facing = match path.modules[path.lanes[lanes[0]].module].kind {
        ModuleKind::Feeder { presents, .. } => presents,
        _ => Side::Front,
    };
    let mut todo = wanted.to_vec();
    let (mut made, mut by) = (Vec::new(), Vec::new());
    for (pos, &l) in lanes.iter().enumerate() {
        let lane = &path.lanes[l];
        if let Some(ink) = lane.marks {
            let next = engines.map(|e| e.get(by.len()) == Some(&lane.module));
            let k = todo
                .iter()
                .position(|m| m.side == facing && ink.can_print(m.ink));
            match (next, k) {
                (Some(true) | None, Some(k)) => {
                    made.push((pos, todo.remove(k)));
                    by.push(lane.module);
                }
                (Some(true), None) => {
                    return Err(format!(
                        "engine '{}' (lane {l}) faces the {facing:?} side, which needs no image it can print there",
                        path.modules[lane.module].id
                    ));
                }
                _ => {}
            }
        }
        if lane.inverts {
            facing = facing.flip();
        }
    }
    if let Some(e) = engines
        && e.len() != by.len()
    {
        return Err(format!(
            "{} engine(s) listed, {} image(s) made along the route",
            e.len(),
            by.len()
        ));
    }
    if !todo.is_empty() {
        return Err(format!("the route does not make the image(s) {todo:?}"));
    }
    if engines.is_none() {
        // The verifier attributes an image to the first lane of its engine.
        images(path, lanes, wanted, Some(&by))?;
    }
    let tray = path.lanes[lanes[lanes.len() - 1]].module;
    if let ModuleKind::Output {
        facing: Some(want), ..
    } = path.modules[tray].kind
        && want != facing
    {
        return Err(format!(
            "the sheet reaches '{}' with its {facing:?} side up, it takes {want:?}",
            path.modules[tray].id
        ));
    }
    Ok((made, by))
}
