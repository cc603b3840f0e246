//! Axes: ranges (auto, tight or fixed), nice tick values, linear mapping.

/// How an axis chooses its data range.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub enum Bounds {
    /// The data's extent plus a 4 % margin on each side.
    #[default]
    Auto,
    /// Exactly the data's extent (good for a time axis).
    Tight,
    /// A fixed range `(lo, hi)`; an invalid one (non-finite or empty) falls
    /// back to [`Bounds::Auto`].
    Fixed(f64, f64),
}

/// One data axis: label (with units) and range policy.
#[derive(Clone, Debug, PartialEq)]
pub struct Axis {
    /// Label, e.g. `"time (s)"`.
    pub label: String,
    /// Range policy.
    pub bounds: Bounds,
    /// Desired number of tick intervals (the actual count is near it).
    pub ticks: usize,
    /// Named ticks (a category axis: rows of a Gantt chart) instead of
    /// nice numbers, when not empty: (value, name).
    pub categories: Vec<(f64, String)>,
}

impl Axis {
    /// An auto-ranged axis with about five tick intervals.
    pub fn new(label: impl Into<String>) -> Self {
        Axis {
            label: label.into(),
            bounds: Bounds::Auto,
            ticks: 5,
            categories: Vec::new(),
        }
    }

    /// The same axis with named ticks (see [`Axis::categories`]).
    pub fn categories(mut self, categories: Vec<(f64, String)>) -> Self {
        self.categories = categories;
        self
    }

    /// Its ticks over `[lo, hi]`: the named ones inside it, else about
    /// `target` nice ones.
    pub fn ticks_in(&self, lo: f64, hi: f64, target: usize) -> Ticks {
        if self.categories.is_empty() {
            return nice_ticks(lo, hi, target);
        }
        let mut named: Vec<&(f64, String)> = self
            .categories
            .iter()
            .filter(|(v, _)| v.is_finite() && *v >= lo && *v <= hi)
            .collect();
        named.sort_by(|a, b| a.0.total_cmp(&b.0));
        Ticks {
            values: named.iter().map(|c| c.0).collect(),
            step: 1.0,
            decimals: 0,
            names: named.iter().map(|c| c.1.clone()).collect(),
        }
    }

    /// The same axis with another range policy.
    pub fn bounds(mut self, bounds: Bounds) -> Self {
        self.bounds = bounds;
        self
    }
}

/// Running min/max of the finite values seen.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Extent {
    /// Smallest finite value seen (`+∞` when none).
    pub lo: f64,
    /// Largest finite value seen (`−∞` when none).
    pub hi: f64,
}

impl Default for Extent {
    fn default() -> Self {
        Extent {
            lo: f64::INFINITY,
            hi: f64::NEG_INFINITY,
        }
    }
}

impl Extent {
    /// Adds a value; NaN and infinities are ignored.
    pub fn add(&mut self, v: f64) {
        if v.is_finite() {
            self.lo = self.lo.min(v);
            self.hi = self.hi.max(v);
        }
    }

    /// Whether no finite value was added.
    pub fn is_empty(&self) -> bool {
        self.lo > self.hi
    }
}

/// The range an axis shows for data `extent` under `bounds`: always finite
/// with `lo < hi` (no data gives `[0, 1]`, constant data a band around it).
pub fn resolve(bounds: Bounds, extent: Extent) -> (f64, f64) {
    if let Bounds::Fixed(a, b) = bounds
        && a.is_finite()
        && b.is_finite()
        && a != b
    {
        return (a.min(b), a.max(b));
    }
    if extent.is_empty() {
        return (0.0, 1.0);
    }
    let (lo, hi) = (extent.lo, extent.hi);
    let span = hi - lo;
    if !(span.is_finite() && span > f64::EPSILON * lo.abs().max(hi.abs())) {
        let mid = 0.5 * lo + 0.5 * hi;
        let d = if mid.abs() > 0.0 {
            mid.abs() * 0.1
        } else {
            1.0
        };
        return (mid - d, mid + d);
    }
    match bounds {
        Bounds::Tight => (lo, hi),
        _ => (lo - 0.04 * span, hi + 0.04 * span),
    }
}

/// Tick positions and how to print them.
#[derive(Clone, Debug, PartialEq)]
pub struct Ticks {
    /// Tick values, increasing, all inside the range.
    pub values: Vec<f64>,
    /// Tick spacing.
    pub step: f64,
    /// Decimals needed to print every value exactly.
    pub decimals: usize,
    /// Names of the values (a category axis), or empty: print the numbers.
    pub names: Vec<String>,
}

impl Ticks {
    /// Label of tick value `v` (no `-0`).
    pub fn label(&self, v: f64) -> String {
        if let Some(k) = self.values.iter().position(|&t| t == v)
            && let Some(name) = self.names.get(k)
        {
            return name.clone();
        }
        let big = self.values.iter().any(|t| t.abs() >= 1e7);
        let s = if big || self.decimals > 7 {
            format!("{v:e}")
        } else {
            format!("{v:.*}", self.decimals)
        };
        if s.starts_with('-') && s[1..].chars().all(|c| c == '0' || c == '.') {
            s[1..].to_owned()
        } else {
            s
        }
    }
}

/// "Nice" ticks (multiples of 1, 2, 2.5 or 5 × 10ⁿ) inside `[lo, hi]`, about
/// `target` intervals apart. Empty for an invalid range.
pub fn nice_ticks(lo: f64, hi: f64, target: usize) -> Ticks {
    let empty = Ticks {
        values: Vec::new(),
        step: 1.0,
        decimals: 0,
        names: Vec::new(),
    };
    let span = hi - lo;
    if !(span.is_finite() && span > 0.0) {
        return empty;
    }
    let raw = span / target.max(1) as f64;
    let mag = 10f64.powf(raw.log10().floor());
    let norm = raw / mag;
    let nice = [1.0, 2.0, 2.5, 5.0, 10.0]
        .into_iter()
        .find(|&n| n >= norm * (1.0 - 1e-9))
        .unwrap_or(10.0);
    let step = nice * mag;
    if !(step.is_finite() && step > 0.0) {
        return empty;
    }
    let first = (lo / step - 1e-9).ceil();
    let last = (hi / step + 1e-9).floor();
    if (last - first).is_nan() || last - first >= 1000.0 {
        return empty;
    }
    let mut values = Vec::new();
    let mut k = first;
    while k <= last {
        let v = k * step;
        values.push(if v.abs() < step * 1e-9 { 0.0 } else { v });
        k += 1.0;
    }
    let decimals = (0..=12)
        .find(|&d| {
            let x = step * 10f64.powi(d as i32);
            (x - x.round()).abs() < 1e-6 * x.max(1.0)
        })
        .unwrap_or(12);
    Ticks {
        values,
        step,
        decimals,
        names: Vec::new(),
    }
}

/// Linear map from data `[lo, hi]` to pixels `[p0, p1]` (`p1 < p0` flips).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Scale {
    /// Data value at `p0`.
    pub lo: f64,
    /// Data value at `p1`.
    pub hi: f64,
    /// Pixel of `lo`.
    pub p0: f64,
    /// Pixel of `hi`.
    pub p1: f64,
}

impl Scale {
    /// Pixel of data value `v` (may be non-finite for huge `v`).
    pub fn map(&self, v: f64) -> f64 {
        self.p0 + (v - self.lo) / (self.hi - self.lo) * (self.p1 - self.p0)
    }

    /// Pixels per data unit (absolute).
    pub fn px_per_unit(&self) -> f64 {
        ((self.p1 - self.p0) / (self.hi - self.lo)).abs()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn extent(values: &[f64]) -> Extent {
        let mut e = Extent::default();
        values.iter().for_each(|&v| e.add(v));
        e
    }

    #[test]
    fn degenerate_ranges_are_widened() {
        assert_eq!(resolve(Bounds::Auto, Extent::default()), (0.0, 1.0));
        assert_eq!(resolve(Bounds::Auto, extent(&[0.0, 0.0])), (-1.0, 1.0));
        let (lo, hi) = resolve(Bounds::Tight, extent(&[5.0, f64::NAN, 5.0]));
        assert!(lo < 5.0 && hi > 5.0);
        assert_eq!(
            resolve(Bounds::Fixed(2.0, 2.0), extent(&[0.0, 1.0])),
            (-0.04, 1.04)
        );
        assert_eq!(resolve(Bounds::Fixed(3.0, 1.0), extent(&[])), (1.0, 3.0));
    }

    #[test]
    fn ticks_are_round_and_inside() {
        let t = nice_ticks(0.0, 0.18, 5);
        assert_eq!(t.step, 0.05);
        assert_eq!(t.values.len(), 4);
        assert_eq!(t.label(t.values[3]), "0.15");
        let t = nice_ticks(-10.4, 10.4, 5);
        assert_eq!(t.values, vec![-10.0, -5.0, 0.0, 5.0, 10.0]);
        assert_eq!(t.label(0.0), "0");
        let t = nice_ticks(-0.1, 2.3, 5);
        assert_eq!(t.step, 0.5);
        assert_eq!(t.label(1.5), "1.5");
        let t = nice_ticks(0.0, 1.0, 4);
        assert_eq!(t.label(0.25), "0.25");
        assert!(nice_ticks(1.0, f64::INFINITY, 5).values.is_empty());
        assert!(nice_ticks(1.0, 1.0, 5).values.is_empty());
    }

    #[test]
    fn scale_maps_ends_to_pixels() {
        let s = Scale {
            lo: -1.0,
            hi: 1.0,
            p0: 300.0,
            p1: 100.0,
        };
        assert_eq!(s.map(-1.0), 300.0);
        assert_eq!(s.map(1.0), 100.0);
        assert_eq!(s.px_per_unit(), 100.0);
    }
}
