//! Drawing a fixture's paper path as an SVG (`paperpath draw`).
//!
//! With geometry on every lane the drawing is to scale (equal axes, mm);
//! otherwise (imported fixtures carry only lengths) the ports are laid out
//! automatically in layers by their distance from the feeders.

use plot::{Anchor, Area, Aspect, Color, LegendPos, Note, Series, Stroke, XyPlot};
use topology::{FixtureSpec, Ink, ModuleKind, ModuleSpec};

mod layout;
#[cfg(test)]
mod tests;

use layout::{LAYER_DY, Pt, place, point_at, poly_len};

/// How a module is drawn.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Class {
    Feeder,
    Highway,
    Nip,
    Director,
    Inverter,
    Mono,
    Colour,
    Output,
}

impl Class {
    const ALL: [Class; 8] = [
        Class::Feeder,
        Class::Highway,
        Class::Nip,
        Class::Director,
        Class::Inverter,
        Class::Mono,
        Class::Colour,
        Class::Output,
    ];

    fn of(m: &ModuleSpec) -> Class {
        match &m.kind {
            ModuleKind::Feeder { .. } => Class::Feeder,
            ModuleKind::Nip if is_highway(m) => Class::Highway,
            ModuleKind::Nip => Class::Nip,
            ModuleKind::Director { .. } => Class::Director,
            ModuleKind::Inverter { .. } => Class::Inverter,
            ModuleKind::MarkingEngine { ink: Ink::Mono, .. } => Class::Mono,
            ModuleKind::MarkingEngine { .. } => Class::Colour,
            ModuleKind::Output { .. } => Class::Output,
        }
    }

    fn label(self) -> &'static str {
        match self {
            Class::Feeder => "feeder",
            Class::Highway => "highway nip module",
            Class::Nip => "nip module",
            Class::Director => "director (ramp, cross)",
            Class::Inverter => "inverter",
            Class::Mono => "mono engine",
            Class::Colour => "colour engine",
            Class::Output => "output",
        }
    }

    fn color(self) -> Color {
        match self {
            Class::Feeder => Color::GREEN,
            Class::Highway => Color::BLUE,
            Class::Nip => Color::rgb(110, 110, 110),
            Class::Director => Color::ORANGE,
            Class::Inverter => Color::PURPLE,
            Class::Mono => Color::rgb(90, 90, 90),
            Class::Colour => Color::rgb(200, 40, 150),
            Class::Output => Color::rgb(140, 86, 75),
        }
    }

    /// Whether modules of the class get a box (and a legend patch).
    fn boxed(self) -> bool {
        matches!(
            self,
            Class::Feeder | Class::Inverter | Class::Mono | Class::Colour | Class::Output
        )
    }

    fn engine(self) -> bool {
        matches!(self, Class::Mono | Class::Colour)
    }
}

fn is_highway(m: &ModuleSpec) -> bool {
    m.group.as_deref().is_some_and(|g| g.starts_with("highway"))
}

/// Sizes of the decorations in drawing units.
struct Style {
    /// Half length of a module-boundary tick.
    tick: f64,
    /// Engine box padding (x, y) around the engine's lanes.
    engine_pad: Pt,
    /// Padding of feeder, output and inverter boxes.
    pad: f64,
}

fn bbox(points: impl IntoIterator<Item = Pt>) -> Option<(Pt, Pt)> {
    let mut it = points.into_iter();
    let first = it.next()?;
    Some(it.fold((first, first), |(lo, hi), p| {
        (
            (lo.0.min(p.0), lo.1.min(p.1)),
            (hi.0.max(p.0), hi.1.max(p.1)),
        )
    }))
}

fn rect(lo: Pt, hi: Pt, pad: Pt) -> Vec<Pt> {
    let (a, b) = ((lo.0 - pad.0, lo.1 - pad.1), (hi.0 + pad.0, hi.1 + pad.1));
    vec![a, (b.0, a.1), b, (a.0, b.1)]
}

/// Appends `run` to a NaN-separated multi-line.
fn push_run(out: &mut Vec<Pt>, run: &[Pt]) {
    if !out.is_empty() {
        out.push((f64::NAN, f64::NAN));
    }
    out.extend_from_slice(run);
}

/// The paper path of `spec` as an SVG document: lanes coloured by module
/// kind, nips as dots, module boundaries as ticks, engines, feeders,
/// outputs and inverters as boxes, highways, the return path and engines
/// labelled, and a legend of the kinds. To scale (equal axes, mm) when every
/// lane has a `path`; otherwise an automatic layered layout. Deterministic.
pub fn draw_svg(spec: &FixtureSpec) -> String {
    let (placed, to_scale) = place(spec);
    let lens: Vec<f64> = placed.iter().flatten().map(|p| poly_len(p)).collect();
    let unit = if to_scale {
        let mut v = lens.clone();
        v.sort_by(f64::total_cmp);
        v.get(v.len() / 2)
            .copied()
            .filter(|u| *u > 0.0)
            .unwrap_or(100.0)
    } else {
        LAYER_DY
    };
    let style = Style {
        tick: 0.1 * unit,
        engine_pad: if to_scale {
            (0.15 * unit, 0.7 * unit)
        } else {
            (0.1 * unit, 0.3 * unit)
        },
        pad: 0.2 * unit,
    };
    let classes: Vec<Class> = spec.modules.iter().map(Class::of).collect();
    let mut areas = Vec::new();
    let mut notes = Vec::new();
    // Boxes, labelled in the legend once per class.
    let mut boxed_seen = Vec::new();
    for (m, module) in spec.modules.iter().enumerate() {
        let class = classes[m];
        let Some((lo, hi)) = bbox(placed[m].iter().flatten().copied()) else {
            continue;
        };
        if !class.boxed() {
            continue;
        }
        let pad = if class.engine() {
            style.engine_pad
        } else {
            (style.pad, style.pad)
        };
        let fill = class.color().mix(Color::WHITE, 0.75);
        let mut area = Area::new(rect(lo, hi, pad))
            .fill(Some(fill), 1.0)
            .outline(Some(Stroke::new(class.color(), 1.2)));
        if !boxed_seen.contains(&class) {
            boxed_seen.push(class);
            area = area.label(class.label());
        }
        areas.push(area);
        if class.engine() {
            let cx = 0.5 * (lo.0 + hi.0);
            let top = hi.1 + pad.1;
            let ink = if class == Class::Mono {
                "mono"
            } else {
                "colour"
            };
            let text = format!("{} ({ink})", module.id);
            notes.push(
                Note::new(cx, top - 0.3 * unit, text)
                    .anchor(Anchor::Middle)
                    .size(12.0),
            );
        }
    }
    // Lanes, one multi-line per class.
    let mut lines: Vec<(Class, Vec<Pt>)> = Class::ALL.iter().map(|&c| (c, Vec::new())).collect();
    for (m, lanes) in placed.iter().enumerate() {
        // `Class::ALL` lists every class, so every module's has a slot.
        let Some((_, slot)) = lines.iter_mut().find(|(c, _)| *c == classes[m]) else {
            continue;
        };
        for p in lanes {
            push_run(slot, p);
        }
    }
    let mut series = Vec::new();
    // Highways as a light band under their modules' lanes.
    let mut band = Vec::new();
    for (m, lanes) in placed.iter().enumerate() {
        if is_highway(&spec.modules[m]) {
            lanes.iter().for_each(|p| push_run(&mut band, p));
        }
    }
    if !band.is_empty() {
        let color = Class::Highway.color().mix(Color::WHITE, 0.65);
        series.push(Series::new(band).color(color).width(8.0).label("highway"));
    }
    for (class, points) in lines {
        if points.is_empty() {
            continue;
        }
        let (color, width) = match class {
            Class::Highway => (class.color(), 3.0),
            Class::Mono | Class::Colour => (Color::BLACK, 2.0),
            _ => (class.color(), 2.0),
        };
        let mut s = Series::new(points).color(color).width(width);
        if !class.boxed() {
            s = s.label(class.label());
        }
        series.push(s);
    }
    // Module boundaries (sensors) and nips.
    let mut ticks = Vec::new();
    let mut seen_ports = std::collections::HashSet::new();
    let mut dots = Vec::new();
    for (m, module) in spec.modules.iter().enumerate() {
        for (l, lane) in module.lanes.iter().enumerate() {
            let p = &placed[m][l];
            for (port, f) in [(&lane.from, 0.0), (&lane.to, 1.0)] {
                if let Some(name) = port
                    && seen_ports.insert(name.as_str())
                {
                    let (c, t) = point_at(p, f);
                    let (nx, ny) = (-t.1 * style.tick, t.0 * style.tick);
                    push_run(&mut ticks, &[(c.0 - nx, c.1 - ny), (c.0 + nx, c.1 + ny)]);
                }
            }
            let len = lane
                .length_mm
                .or_else(|| lane.path.as_ref().map(|_| poly_len(p)).filter(|_| to_scale))
                .unwrap_or(0.0);
            let count = lane.nips.len();
            for (k, nip) in lane.nips.iter().enumerate() {
                let f = if len > 0.0 {
                    nip.at_mm / len
                } else {
                    (k + 1) as f64 / (count + 1) as f64
                };
                push_run(&mut dots, &[point_at(p, f).0]);
            }
        }
    }
    if !ticks.is_empty() {
        let s = Series::new(ticks)
            .color(Color::BLACK)
            .width(1.2)
            .label("module boundary");
        series.push(s);
    }
    if !dots.is_empty() {
        series.push(
            Series::new(dots)
                .color(Color::BLACK)
                .width(2.2)
                .label("nip"),
        );
    }
    group_notes(spec, &placed, unit, &mut notes);
    let nips: usize = spec
        .modules
        .iter()
        .flat_map(|m| &m.lanes)
        .map(|l| l.nips.len())
        .sum();
    let mut title = format!(
        "{}: {} modules, {} nips",
        spec.name,
        spec.modules.len(),
        nips
    );
    let (xl, yl) = if to_scale {
        ("x (mm)", "y (mm)")
    } else {
        title.push_str(" (automatic layout, not to scale)");
        ("layer (distance from the feeders)", "row")
    };
    let mut plot = XyPlot::new(xl, yl)
        .title(title)
        .aspect(Aspect::Equal)
        .size(1600.0, 1000.0)
        .legend(LegendPos::Outside);
    for a in areas {
        plot = plot.area(a);
    }
    for s in series {
        plot = plot.series(s);
    }
    for n in notes {
        plot = plot.note(n);
    }
    plot.to_svg()
}

/// Labels for the highways (at their left end, above) and the return path
/// (under its middle).
fn group_notes(spec: &FixtureSpec, placed: &[Vec<Vec<Pt>>], unit: f64, notes: &mut Vec<Note>) {
    let mut groups: Vec<&str> = Vec::new();
    for m in &spec.modules {
        if let Some(g) = m.group.as_deref()
            && (g.starts_with("highway") || g == "return")
            && !groups.contains(&g)
        {
            groups.push(g);
        }
    }
    for g in groups {
        let points: Vec<Pt> = spec
            .modules
            .iter()
            .zip(placed)
            .filter(|(m, _)| m.group.as_deref() == Some(g))
            .flat_map(|(_, p)| p.iter().flatten().copied())
            .collect();
        let Some((lo, hi)) = bbox(points.iter().copied()) else {
            continue;
        };
        let note = if g == "return" {
            let text = "return path (duplex)";
            Note::new(0.5 * (lo.0 + hi.0), lo.1 - 0.55 * unit, text).anchor(Anchor::Middle)
        } else {
            let left = points
                .iter()
                .copied()
                .fold(points[0], |a, p| if p.0 < a.0 { p } else { a });
            // Over the feeder when the highway starts at one (what lies
            // left of the highway's first point), else over that point.
            let feeder = spec
                .modules
                .iter()
                .zip(placed)
                .filter(|(m, _)| matches!(m.kind, ModuleKind::Feeder { .. }))
                .flat_map(|(_, p)| p.iter())
                .filter_map(|p| p.last().copied().zip(p.first().copied()))
                .find(|(end, _)| (end.0 - left.0).hypot(end.1 - left.1) < 1e-6 * unit);
            let at = feeder.map_or(left, |(_, start)| start);
            Note::new(at.0, at.1 + 0.4 * unit, g)
        };
        notes.push(note.size(12.0).color(Color::rgb(20, 20, 20)));
    }
}
