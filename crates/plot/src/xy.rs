//! A standalone plot with two data axes (phase planes, region plots).

use crate::data::{Area, LegendPos, Note, Rule, Series};
use crate::figure::{Doc, Panel, render_stack};
use crate::scale::{Axis, Bounds};

/// How the two axes of an [`XyPlot`] relate.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Aspect {
    /// Each axis fills its side of the plot area.
    #[default]
    Free,
    /// One data unit is as long on both axes: the plot area shrinks (inside
    /// the requested size) to the data's proportions.
    Equal,
}

/// A single plot area with an x and a y data axis.
#[derive(Clone, Debug, PartialEq)]
pub struct XyPlot {
    /// Title centred at the top.
    pub title: Option<String>,
    /// The x axis.
    pub x: Axis,
    /// The plot area: y axis, content, legend.
    pub panel: Panel,
    /// Axis proportions.
    pub aspect: Aspect,
    /// Largest total width, px.
    pub width: f64,
    /// Largest plot-area height, px.
    pub height: f64,
}

impl XyPlot {
    /// An empty 640 × 480 plot with the given axis labels (include units).
    pub fn new(x_label: impl Into<String>, y_label: impl Into<String>) -> Self {
        XyPlot {
            title: None,
            x: Axis::new(x_label),
            panel: Panel::new(y_label),
            aspect: Aspect::Free,
            width: 640.0,
            height: 480.0,
        }
    }

    /// Sets the title.
    pub fn title(mut self, title: impl Into<String>) -> Self {
        self.title = Some(title.into());
        self
    }

    /// Sets the x range policy.
    pub fn x_bounds(mut self, bounds: Bounds) -> Self {
        self.x.bounds = bounds;
        self
    }

    /// Sets the y range policy.
    pub fn y_bounds(mut self, bounds: Bounds) -> Self {
        self.panel.y.bounds = bounds;
        self
    }

    /// Names the y axis's ticks (a category axis; see [`Axis::categories`]).
    pub fn y_categories(mut self, categories: Vec<(f64, String)>) -> Self {
        self.panel.y.categories = categories;
        self
    }

    /// Sets the axis proportions.
    pub fn aspect(mut self, aspect: Aspect) -> Self {
        self.aspect = aspect;
        self
    }

    /// Sets the largest total width and plot-area height, px.
    pub fn size(mut self, width: f64, height: f64) -> Self {
        self.width = width;
        self.height = height;
        self
    }

    /// Adds a line series.
    pub fn series(mut self, s: Series) -> Self {
        self.panel.series.push(s);
        self
    }

    /// Adds a region.
    pub fn area(mut self, a: Area) -> Self {
        self.panel.areas.push(a);
        self
    }

    /// Adds a reference line.
    pub fn rule(mut self, r: Rule) -> Self {
        self.panel.rules.push(r);
        self
    }

    /// Adds a text annotation.
    pub fn note(mut self, n: Note) -> Self {
        self.panel.notes.push(n);
        self
    }

    /// Sets the legend placement.
    pub fn legend(mut self, pos: LegendPos) -> Self {
        self.panel.legend = pos;
        self
    }

    /// The SVG document (deterministic: equal plots give equal bytes).
    pub fn to_svg(&self) -> String {
        self.doc().svg
    }

    pub(crate) fn doc(&self) -> Doc {
        render_stack(
            self.title.as_deref(),
            &self.x,
            core::slice::from_ref(&self.panel),
            self.width,
            self.height,
            self.aspect == Aspect::Equal,
        )
    }
}
