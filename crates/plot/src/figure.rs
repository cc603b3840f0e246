//! Vertically stacked panels sharing one x axis.

use crate::data::{Area, LegendPos, Note, Rule, Series};
use crate::geom::Rect;
use crate::render::{self, Frame, Layers, TICK_FONT};
use crate::scale::{Axis, Bounds, Extent, Scale, nice_ticks, resolve};
use crate::svg::{Anchor, Writer, text_width};

/// One plot area of a [`Figure`]: its own y axis, content and legend.
#[derive(Clone, Debug, PartialEq)]
pub struct Panel {
    /// Title written above the panel.
    pub title: Option<String>,
    /// The y axis.
    pub y: Axis,
    /// Lines, drawn in order over the areas.
    pub series: Vec<Series>,
    /// Filled or outlined regions, drawn first.
    pub areas: Vec<Area>,
    /// Reference lines, drawn between areas and series.
    pub rules: Vec<Rule>,
    /// Text annotations, drawn last.
    pub notes: Vec<Note>,
    /// Legend placement.
    pub legend: LegendPos,
    /// Relative height (1 = the figure's panel height).
    pub weight: f64,
}

impl Panel {
    /// An empty panel with the y label `y_label` (include units).
    pub fn new(y_label: impl Into<String>) -> Self {
        Panel {
            title: None,
            y: Axis::new(y_label),
            series: Vec::new(),
            areas: Vec::new(),
            rules: Vec::new(),
            notes: Vec::new(),
            legend: LegendPos::Auto,
            weight: 1.0,
        }
    }

    /// Sets the title.
    pub fn title(mut self, title: impl Into<String>) -> Self {
        self.title = Some(title.into());
        self
    }

    /// Sets the y range policy.
    pub fn y_bounds(mut self, bounds: Bounds) -> Self {
        self.y.bounds = bounds;
        self
    }

    /// Names the y axis's ticks (a category axis; see [`Axis::categories`]).
    pub fn y_categories(mut self, categories: Vec<(f64, String)>) -> Self {
        self.y.categories = categories;
        self
    }

    /// Adds a line series.
    pub fn series(mut self, s: Series) -> Self {
        self.series.push(s);
        self
    }

    /// Adds a region.
    pub fn area(mut self, a: Area) -> Self {
        self.areas.push(a);
        self
    }

    /// Adds a reference line.
    pub fn rule(mut self, r: Rule) -> Self {
        self.rules.push(r);
        self
    }

    /// Adds a text annotation.
    pub fn note(mut self, n: Note) -> Self {
        self.notes.push(n);
        self
    }

    /// Sets the legend placement.
    pub fn legend(mut self, pos: LegendPos) -> Self {
        self.legend = pos;
        self
    }

    /// Sets the relative height (non-finite or non-positive counts as 1).
    pub fn weight(mut self, weight: f64) -> Self {
        self.weight = weight;
        self
    }

    fn layers(&self) -> Layers<'_> {
        Layers {
            series: &self.series,
            areas: &self.areas,
            rules: &self.rules,
            notes: &self.notes,
        }
    }

    /// Extents of all drawn data (series and areas; rules do not count).
    pub(crate) fn extents(&self) -> (Extent, Extent) {
        let (mut ex, mut ey) = (Extent::default(), Extent::default());
        let points = self
            .series
            .iter()
            .flat_map(|s| s.points.iter())
            .chain(self.areas.iter().flat_map(|a| a.rings.iter().flatten()));
        for &(x, y) in points {
            if x.is_finite() && y.is_finite() {
                ex.add(x);
                ey.add(y);
            }
        }
        (ex, ey)
    }

    fn height_weight(&self) -> f64 {
        if self.weight.is_finite() && self.weight > 0.0 {
            self.weight.min(20.0)
        } else {
            1.0
        }
    }
}

/// A figure: an optional title, panels stacked top to bottom, one shared
/// x axis labelled under the bottom panel.
#[derive(Clone, Debug, PartialEq)]
pub struct Figure {
    /// Title centred at the top.
    pub title: Option<String>,
    /// The shared x axis.
    pub x: Axis,
    /// Panels, top to bottom.
    pub panels: Vec<Panel>,
    /// Total width, px.
    pub width: f64,
    /// Height of a weight-1 panel's plot area, px.
    pub panel_height: f64,
}

impl Figure {
    /// An empty 760 px wide figure with 180 px panels and x label `x_label`.
    pub fn new(x_label: impl Into<String>) -> Self {
        Figure {
            title: None,
            x: Axis::new(x_label).bounds(Bounds::Tight),
            panels: Vec::new(),
            width: 760.0,
            panel_height: 180.0,
        }
    }

    /// Sets the title.
    pub fn title(mut self, title: impl Into<String>) -> Self {
        self.title = Some(title.into());
        self
    }

    /// Sets the x range policy (default [`Bounds::Tight`]).
    pub fn x_bounds(mut self, bounds: Bounds) -> Self {
        self.x.bounds = bounds;
        self
    }

    /// Sets the width and the height of a weight-1 panel, px.
    pub fn size(mut self, width: f64, panel_height: f64) -> Self {
        self.width = width;
        self.panel_height = panel_height;
        self
    }

    /// Adds a panel below the others.
    pub fn panel(mut self, p: Panel) -> Self {
        self.panels.push(p);
        self
    }

    /// Adds the same vertical rule to every panel (an event marker); only
    /// the top panel keeps its label.
    pub fn mark_x(mut self, rule: Rule) -> Self {
        for (i, p) in self.panels.iter_mut().enumerate() {
            let mut r = rule.clone();
            if i > 0 {
                r.label = None;
            }
            p.rules.push(r);
        }
        self
    }

    /// The SVG document (deterministic: equal figures give equal bytes).
    pub fn to_svg(&self) -> String {
        self.doc().svg
    }

    pub(crate) fn doc(&self) -> Doc {
        render_stack(
            self.title.as_deref(),
            &self.x,
            &self.panels,
            self.width,
            self.panel_height,
            false,
        )
    }
}

/// A rendered document and its size in px.
pub(crate) struct Doc {
    pub svg: String,
    pub width: f64,
    pub height: f64,
}

fn sane(v: f64, default: f64, lo: f64, hi: f64) -> f64 {
    if v.is_finite() {
        v.clamp(lo, hi)
    } else {
        default
    }
}

/// Lays out and draws `panels` stacked under one x axis. With `equal`, the
/// first panel's plot area is shrunk so both axes have the same px per unit.
pub(crate) fn render_stack(
    title: Option<&str>,
    x_axis: &Axis,
    panels: &[Panel],
    width: f64,
    panel_height: f64,
    equal: bool,
) -> Doc {
    let width = sane(width, 760.0, 120.0, 20_000.0);
    let panel_height = sane(panel_height, 180.0, 30.0, 20_000.0);
    let mut ex = Extent::default();
    let mut y_ranges = Vec::with_capacity(panels.len());
    for p in panels {
        let (px, py) = p.extents();
        ex.add(px.lo);
        ex.add(px.hi);
        y_ranges.push(resolve(p.y.bounds, py));
    }
    let (mut xlo, mut xhi) = resolve(x_axis.bounds, ex);
    let heights: Vec<f64> = panels
        .iter()
        .map(|p| panel_height * p.height_weight())
        .collect();
    // Tick labels decide the left margin, the outside legends the right one.
    let y_ticks: Vec<_> = panels
        .iter()
        .zip(&y_ranges)
        .zip(&heights)
        .map(|((p, &(lo, hi)), &h)| p.y.ticks_in(lo, hi, tick_target(p.y.ticks, h)))
        .collect();
    let label_w = y_ticks
        .iter()
        .flat_map(|t| {
            t.values
                .iter()
                .map(move |&v| text_width(&t.label(v), TICK_FONT))
        })
        .fold(0.0, f64::max);
    let left = 22.0 + 8.0 + label_w + 8.0;
    let legend_w = panels
        .iter()
        .filter(|p| p.legend == LegendPos::Outside)
        .map(|p| render::legend_size(&p.layers()).0 + 12.0)
        .fold(0.0, f64::max);
    let right = 18.0 + legend_w;
    let top = if title.is_some() { 36.0 } else { 12.0 };
    let bottom = 48.0;
    let mut plot_w = (width - left - right).max(40.0);
    let mut heights = heights;
    if equal && let (Some(&(ylo, yhi)), Some(h)) = (y_ranges.first(), heights.first_mut()) {
        let s = (plot_w / (xhi - xlo)).min(*h / (yhi - ylo));
        if s.is_finite() && s > 0.0 {
            plot_w = (xhi - xlo) * s;
            *h = (yhi - ylo) * s;
        }
    }
    // Titles of panels and the gaps between them.
    let mut y = top;
    let mut rects = Vec::with_capacity(panels.len());
    for (p, &h) in panels.iter().zip(&heights) {
        if p.title.is_some() {
            y += 20.0;
        }
        rects.push(Rect {
            x0: left,
            y0: y,
            x1: left + plot_w,
            y1: y + h,
        });
        y += h + 12.0;
    }
    let total_w = left + plot_w + right;
    let total_h = y - 12.0 + bottom;
    if xhi <= xlo {
        (xlo, xhi) = (0.0, 1.0);
    }
    let xticks = nice_ticks(xlo, xhi, tick_target(x_axis.ticks, plot_w * 0.5));
    let mut w = Writer::new(total_w, total_h.max(top + bottom));
    if let Some(t) = title {
        w.text(
            total_w * 0.5,
            23.0,
            t,
            Anchor::Middle,
            " font-size=\"15\" font-weight=\"bold\"",
            0.0,
        );
    }
    let last = panels.len().saturating_sub(1);
    for (i, p) in panels.iter().enumerate() {
        let r = rects[i];
        let (ylo, yhi) = y_ranges[i];
        let frame = Frame {
            rect: r,
            x: Scale {
                lo: xlo,
                hi: xhi,
                p0: r.x0,
                p1: r.x1,
            },
            y: Scale {
                lo: ylo,
                hi: yhi,
                p0: r.y1,
                p1: r.y0,
            },
            xticks: xticks.clone(),
            yticks: y_ticks[i].clone(),
        };
        w.open_group(" class=\"panel\"");
        if let Some(t) = &p.title {
            w.text(
                r.x0,
                r.y0 - 7.0,
                t,
                Anchor::Start,
                " font-weight=\"bold\"",
                0.0,
            );
        }
        let layers = p.layers();
        render::grid(&mut w, &frame);
        render::content(&mut w, &frame, &layers);
        let x_label = (i == last).then_some(x_axis.label.as_str());
        render::axes(&mut w, &frame, x_label, &p.y.label, 16.0);
        render::legend(&mut w, &frame, &layers, p.legend);
        w.close_group();
    }
    let (width, height) = w.size();
    Doc {
        svg: w.finish(),
        width,
        height,
    }
}

/// Tick intervals for an axis `len` px long: the requested count, but at
/// least ~40 px apart.
fn tick_target(requested: usize, len: f64) -> usize {
    let fit = (len / 40.0).floor().max(2.0) as usize;
    requested.clamp(2, 20).min(fit)
}
