//! Building blocks of the built-in fixtures: nip limits, nip placement,
//! lane geometry and a module list builder.

use crate::spec::{DirectorRole, FixtureSpec, Geometry, LaneSpec, ModuleKind, ModuleSpec, NipSpec};
use std::collections::HashMap;

/// Length of a straight module along the path, mm (our choice: a Letter
/// sheet, 279.4 mm, spans two modules as in Fig. 1).
pub const MODULE_MM: f64 = 140.0;

/// Largest distance between consecutive nips along any path of the built-in
/// fixtures, mm (a design bound the tests check; it is well under the
/// shortest sheet, so a sheet is always held by a nip).
pub const MAX_NIP_GAP_MM: f64 = 100.0;

/// Lanes up to this length get two nips, mm.
const TWO_NIP_MAX_MM: f64 = 200.0;
/// Longest lane with three nips, mm (two modules); four beyond.
const THREE_NIP_MAX_MM: f64 = 280.0;

/// Time a director needs to switch between two sheets, ms (our choice).
pub const DIRECTOR_SWITCH_MS: f64 = 20.0;

/// Stepper limits shared by the nips of a class of lanes.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct NipLimits {
    /// Peak acceleration, m/s².
    pub a_max_mps2: f64,
    /// Peak speed, m/s.
    pub v_max_mps: f64,
}

/// Nips of the highway modules, ramps included (our choice).
pub const HIGHWAY_NIPS: NipLimits = NipLimits {
    a_max_mps2: 10.0,
    v_max_mps: 1.5,
};

/// Nips of connectors, engine ramps, the return path, feeders and outputs
/// (our choice).
pub const TRANSPORT_NIPS: NipLimits = NipLimits {
    a_max_mps2: 10.0,
    v_max_mps: 1.0,
};

/// Nips inside the marking engines (our choice).
pub const ENGINE_NIPS: NipLimits = NipLimits {
    a_max_mps2: 5.0,
    v_max_mps: 1.0,
};

/// Evenly spaced nips along a lane of `len` mm: two up to 200 mm, three
/// beyond; the spacing is `len / n` and the first nip sits half a spacing
/// from the entry, so nips of consecutive lanes are also about one spacing
/// apart. Positions are rounded to 0.1 mm.
pub fn nips(len: f64, limits: NipLimits) -> Vec<NipSpec> {
    let n = if len <= TWO_NIP_MAX_MM {
        2
    } else if len <= THREE_NIP_MAX_MM {
        3
    } else {
        4
    };
    (0..n)
        .map(|i| NipSpec {
            at_mm: round1((i as f64 + 0.5) * len / n as f64),
            a_max_mps2: limits.a_max_mps2,
            v_max_mps: limits.v_max_mps,
            microstep_um: None,
        })
        .collect()
}

fn round1(x: f64) -> f64 {
    (x * 10.0).round() / 10.0
}

/// A straight segment.
pub fn line(from: (f64, f64), to: (f64, f64)) -> Geometry {
    Geometry::Line { from, to }
}

/// A circular arc (angles in degrees, counter-clockwise positive).
pub fn arc(center: (f64, f64), radius_mm: f64, start_deg: f64, sweep_deg: f64) -> Geometry {
    Geometry::Arc {
        center,
        radius_mm,
        start_deg,
        sweep_deg,
    }
}

/// Length of a geometry, mm.
pub fn length(g: &Geometry) -> f64 {
    match g {
        Geometry::Line { from, to } => dist(*from, *to),
        Geometry::Polyline(p) => p.windows(2).map(|w| dist(w[0], w[1])).sum(),
        Geometry::Arc {
            radius_mm,
            sweep_deg,
            ..
        } => radius_mm * sweep_deg.abs().to_radians(),
    }
}

fn dist(a: (f64, f64), b: (f64, f64)) -> f64 {
    (b.0 - a.0).hypot(b.1 - a.1)
}

/// A lane along `path` (its length is the path's) with evenly spaced nips.
pub fn lane(from: Option<&str>, to: Option<&str>, path: Geometry, limits: NipLimits) -> LaneSpec {
    LaneSpec {
        from: from.map(Into::into),
        to: to.map(Into::into),
        nips: nips(length(&path), limits),
        path: Some(path),
        ..LaneSpec::default()
    }
}

/// A director of `role` with the default switch time.
pub fn director(role: DirectorRole) -> ModuleKind {
    ModuleKind::Director {
        role,
        switch_time_ms: DIRECTOR_SWITCH_MS,
    }
}

/// Modules being collected, in the order they are pushed.
#[derive(Default)]
pub struct Modules(pub Vec<ModuleSpec>);

impl Modules {
    /// Adds a module.
    pub fn push(&mut self, id: &str, kind: ModuleKind, group: Option<&str>, lanes: Vec<LaneSpec>) {
        self.0.push(ModuleSpec {
            id: id.into(),
            kind,
            group: group.map(Into::into),
            lanes,
        });
    }

    /// Adds a chain of one-lane `Nip` modules along `segments`, from port
    /// `from` to port `to`; module `i` (from 1) is `"{prefix}-{i}"` (just
    /// `prefix` for a single segment) and the ports between them are
    /// `"{id}.out"`.
    pub fn chain(
        &mut self,
        prefix: &str,
        group: &str,
        from: &str,
        to: &str,
        segments: Vec<Geometry>,
        limits: NipLimits,
    ) {
        let n = segments.len();
        let mut entry = from.to_owned();
        for (i, g) in segments.into_iter().enumerate() {
            let id = if n == 1 {
                prefix.to_owned()
            } else {
                format!("{prefix}-{}", i + 1)
            };
            let exit = if i + 1 == n {
                to.to_owned()
            } else {
                format!("{id}.out")
            };
            let l = lane(Some(&entry), Some(&exit), g, limits);
            self.push(&id, ModuleKind::Nip, Some(group), vec![l]);
            entry = exit;
        }
    }
}

/// A vertical run at `x` from `y0` to `y1` cut into `n` equal segments.
pub fn vertical(x: f64, y0: f64, y1: f64, n: usize) -> Vec<Geometry> {
    (0..n)
        .map(|i| {
            let a = y0 + (y1 - y0) * i as f64 / n as f64;
            let b = y0 + (y1 - y0) * (i + 1) as f64 / n as f64;
            line((x, a), (x, b))
        })
        .collect()
}

/// Largest distance between consecutive nips along any path of `spec`
/// (inside a lane, and from the last nip of a lane entering a port to the
/// first nip of a lane leaving it), mm; lanes need a `path` or a
/// `length_mm`.
pub fn max_nip_gap(spec: &FixtureSpec) -> f64 {
    let mut worst: f64 = 0.0;
    let mut tails: HashMap<&str, f64> = HashMap::new();
    let mut heads: HashMap<&str, f64> = HashMap::new();
    for l in spec.modules.iter().flat_map(|m| &m.lanes) {
        let len = l
            .length_mm
            .or_else(|| l.path.as_ref().map(length))
            .unwrap_or(0.0);
        for w in l.nips.windows(2) {
            worst = worst.max(w[1].at_mm - w[0].at_mm);
        }
        let (Some(first), Some(last)) = (l.nips.first(), l.nips.last()) else {
            continue;
        };
        if let Some(p) = &l.from {
            let h = heads.entry(p).or_insert(0.0);
            *h = h.max(first.at_mm);
        }
        if let Some(p) = &l.to {
            let t = tails.entry(p).or_insert(0.0);
            *t = t.max(len - last.at_mm);
        }
    }
    for (p, t) in &tails {
        if let Some(h) = heads.get(p) {
            worst = worst.max(t + h);
        }
    }
    worst
}
