//! The validated paper-path model: modules, lanes, ports, nips and sensors,
//! with the port graph (petgraph) that routes are searched on.
//!
//! Nodes of [`PaperPath::graph`] are ports (module boundaries, where the
//! sensors sit, plus one source port per feeder lane and one tray port per
//! output lane); edges are lanes. Lengths are in metres, durations in integer
//! nanoseconds, speeds in m/s.

use crate::error::{TopologyError, ValidationErrors};
use crate::spec::{FixtureSpec, Geometry, Ink, ModuleKind, SheetSize};
use petgraph::graph::{DiGraph, NodeIndex};
use std::collections::HashMap;

/// Index of a module in [`PaperPath::modules`].
pub type ModuleIx = usize;
/// Index of a lane in [`PaperPath::lanes`].
pub type LaneIx = usize;
/// Index of a port in [`PaperPath::ports`] (and of its graph node).
pub type PortIx = usize;

/// A module of the model.
#[derive(Clone, Debug, PartialEq)]
pub struct Module {
    /// Unique id from the fixture.
    pub id: String,
    /// Kind and kind parameters, as in the fixture.
    pub kind: ModuleKind,
    /// Group label (highway, return path...).
    pub group: Option<String>,
    /// The module's lanes.
    pub lanes: Vec<LaneIx>,
}

/// A lane: one path through a module between two ports.
#[derive(Clone, Debug, PartialEq)]
pub struct Lane {
    /// Owning module.
    pub module: ModuleIx,
    /// Position of the lane in its module's list.
    pub index: usize,
    /// Entry port.
    pub from: PortIx,
    /// Exit port.
    pub to: PortIx,
    /// Length along the path, m.
    pub length_m: f64,
    /// Nips sorted by position.
    pub nips: Vec<Nip>,
    /// Placement for drawing (mm), if given.
    pub geometry: Option<Geometry>,
    /// Shortest transit, ns, if the fixture gives one.
    pub transit_ns: Option<u64>,
    /// Shortest spacing of sheets entering the lane, ns, if given.
    pub min_spacing_ns: Option<u64>,
    /// Whether the lane turns the sheet over (inverters, flipping diverters).
    pub inverts: bool,
    /// Resource held while a sheet passes (shared with other lanes).
    pub resource: Option<String>,
    /// Ink the lane can mark with (marking engines).
    pub marks: Option<Ink>,
}

/// A nip on a lane.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Nip {
    /// Position from the lane's entry, m.
    pub at_m: f64,
    /// Peak acceleration, m/s².
    pub a_max: f64,
    /// Peak speed, m/s.
    pub v_max: f64,
    /// Microstep, m, if quantised.
    pub microstep_m: Option<f64>,
}

/// What a port is.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PortKind {
    /// A boundary between modules, with a sensor.
    Boundary,
    /// Where a feeder lane starts (the paper tray).
    Source,
    /// Where an output lane ends (the finisher tray).
    Tray,
}

/// A port: a module boundary, a feeder source or an output tray.
#[derive(Clone, Debug, PartialEq)]
pub struct Port {
    /// Name from the fixture (`"<module>:source"` / `"<module>:tray"` for
    /// the synthetic ends of feeders and outputs).
    pub name: String,
    /// Kind of port.
    pub kind: PortKind,
    /// Lanes ending here.
    pub entering: Vec<LaneIx>,
    /// Lanes starting here.
    pub leaving: Vec<LaneIx>,
}

/// A boundary sensor (one at each boundary port).
#[derive(Clone, Debug, PartialEq)]
pub struct Sensor {
    /// The port it watches.
    pub port: PortIx,
}

/// The validated paper path.
#[derive(Clone, Debug)]
pub struct PaperPath {
    /// Fixture name.
    pub name: String,
    /// Sheet sizes handled.
    pub sheet_sizes: Vec<SheetSize>,
    /// Modules, in fixture order.
    pub modules: Vec<Module>,
    /// Lanes, module by module.
    pub lanes: Vec<Lane>,
    /// Ports, in order of first mention.
    pub ports: Vec<Port>,
    /// Boundary sensors.
    pub sensors: Vec<Sensor>,
    /// Port graph: node `i` is port `i`, each edge's weight is its lane.
    pub graph: DiGraph<PortIx, LaneIx>,
    module_ix: HashMap<String, ModuleIx>,
}

impl PaperPath {
    /// Builds and validates the model; every problem found is reported.
    pub fn build(spec: &FixtureSpec) -> Result<PaperPath, ValidationErrors> {
        let mut errors = Vec::new();
        crate::validate::check_spec(spec, &mut errors);
        if !errors.is_empty() {
            return Err(ValidationErrors(errors));
        }
        let path = assemble(spec);
        crate::validate::check_model(&path, spec, &mut errors);
        if errors.is_empty() {
            Ok(path)
        } else {
            Err(ValidationErrors(errors))
        }
    }

    /// The module with `id`.
    pub fn module(&self, id: &str) -> Option<ModuleIx> {
        self.module_ix.get(id).copied()
    }

    /// Graph node of a port.
    pub fn node(&self, port: PortIx) -> NodeIndex {
        NodeIndex::new(port)
    }

    /// Modules of a kind matching `pred`.
    pub fn modules_where(&self, pred: impl Fn(&ModuleKind) -> bool) -> Vec<ModuleIx> {
        (0..self.modules.len())
            .filter(|&m| pred(&self.modules[m].kind))
            .collect()
    }

    /// Total number of nips.
    pub fn nip_count(&self) -> usize {
        self.lanes.iter().map(|l| l.nips.len()).sum()
    }

    /// Shortest sheet length, m.
    pub fn shortest_sheet_m(&self) -> f64 {
        self.sheet_sizes
            .iter()
            .map(|s| s.length_mm * 1e-3)
            .fold(f64::INFINITY, f64::min)
    }

    /// The sheet size called `name`.
    pub fn sheet_size(&self, name: &str) -> Option<&SheetSize> {
        self.sheet_sizes.iter().find(|s| s.name == name)
    }

    /// Field path of a lane in the fixture, e.g. `modules[3].lanes[1]`.
    pub fn lane_path(&self, lane: LaneIx) -> String {
        let l = &self.lanes[lane];
        format!("modules[{}].lanes[{}]", l.module, l.index)
    }
}

/// The point of a director's lane that its gate guards: where the lane
/// meets the module's other lanes. Lanes are separate tracks between their
/// ports (each has its own nips), so they meet only at a port they share.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Junction {
    /// Every other lane leaves from this lane's entry port (a split): the
    /// gate is at the entry.
    Entry,
    /// Every other lane ends at this lane's exit port (a merge): the gate
    /// is at the exit.
    Exit,
    /// Anything else (lanes that cross inside a cross director, or two
    /// lanes between the same ports): the whole lane is guarded.
    Within,
}

impl PaperPath {
    /// The junction of `lane` with the other lanes of its module.
    pub fn junction(&self, lane: LaneIx) -> Junction {
        let l = &self.lanes[lane];
        let others = || {
            self.modules[l.module]
                .lanes
                .iter()
                .filter(move |&&o| o != lane)
                .map(|&o| &self.lanes[o])
        };
        // Meeting every other lane at one port, and none at the other.
        let entry = others().all(|o| o.from == l.from && o.to != l.to);
        let exit = others().all(|o| o.to == l.to && o.from != l.from);
        match (entry, exit) {
            (true, false) => Junction::Entry,
            (false, true) => Junction::Exit,
            _ => Junction::Within,
        }
    }

    /// The speed at which gaps on `lane` are timed, m/s: its slowest nip's
    /// `v_max` (a sheet coming to rest would otherwise make a gap last for
    /// ever), clamped to `[0.05, 1000]` (a lane without nips: 1000).
    pub fn nominal_speed(&self, lane: LaneIx) -> f64 {
        self.lanes[lane]
            .nips
            .iter()
            .map(|n| n.v_max)
            .fold(f64::INFINITY, f64::min)
            .clamp(0.05, 1e3)
    }
}

/// Nanoseconds in a duration given in milliseconds (negative → 0).
pub fn ms_to_ns(ms: f64) -> u64 {
    (ms * 1e6).round().max(0.0) as u64
}

/// Builds the model from a spec that passed `check_spec`.
fn assemble(spec: &FixtureSpec) -> PaperPath {
    let mut ports: Vec<Port> = Vec::new();
    let mut port_ix: HashMap<String, PortIx> = HashMap::new();
    let mut port = |name: String, kind: PortKind, ports: &mut Vec<Port>| -> PortIx {
        *port_ix.entry(name.clone()).or_insert_with(|| {
            ports.push(Port {
                name,
                kind,
                entering: Vec::new(),
                leaving: Vec::new(),
            });
            ports.len() - 1
        })
    };
    let mut modules = Vec::new();
    let mut lanes = Vec::new();
    let mut module_ix = HashMap::new();
    for (m, ms) in spec.modules.iter().enumerate() {
        module_ix.insert(ms.id.clone(), m);
        let mut own = Vec::new();
        for (i, ls) in ms.lanes.iter().enumerate() {
            let from = match &ls.from {
                Some(p) => port(p.clone(), PortKind::Boundary, &mut ports),
                None => port(
                    format!("{}:source.{i}", ms.id),
                    PortKind::Source,
                    &mut ports,
                ),
            };
            let to = match &ls.to {
                Some(p) => port(p.clone(), PortKind::Boundary, &mut ports),
                None => port(format!("{}:tray.{i}", ms.id), PortKind::Tray, &mut ports),
            };
            let length_mm = ls
                .length_mm
                .or_else(|| ls.path.as_ref().map(Geometry::length_mm))
                .unwrap_or(0.0);
            let mut nips: Vec<Nip> = ls
                .nips
                .iter()
                .map(|n| Nip {
                    at_m: n.at_mm * 1e-3,
                    a_max: n.a_max_mps2,
                    v_max: n.v_max_mps,
                    microstep_m: n.microstep_um.map(|u| u * 1e-6),
                })
                .collect();
            nips.sort_by(|a, b| a.at_m.total_cmp(&b.at_m));
            let lane = lanes.len();
            ports[from].leaving.push(lane);
            ports[to].entering.push(lane);
            lanes.push(Lane {
                module: m,
                index: i,
                from,
                to,
                length_m: length_mm * 1e-3,
                nips,
                geometry: ls.path.clone(),
                transit_ns: ls.transit_ms.map(ms_to_ns),
                min_spacing_ns: ls.min_spacing_ms.map(ms_to_ns),
                inverts: ls.inverts || matches!(ms.kind, ModuleKind::Inverter { .. }),
                resource: ls.resource.clone(),
                marks: match ms.kind {
                    ModuleKind::MarkingEngine { ink, .. } => Some(ink),
                    _ => None,
                },
            });
            own.push(lane);
        }
        modules.push(Module {
            id: ms.id.clone(),
            kind: ms.kind.clone(),
            group: ms.group.clone(),
            lanes: own,
        });
    }
    let mut graph = DiGraph::with_capacity(ports.len(), lanes.len());
    for p in 0..ports.len() {
        graph.add_node(p);
    }
    for (i, l) in lanes.iter().enumerate() {
        graph.add_edge(NodeIndex::new(l.from), NodeIndex::new(l.to), i);
    }
    let sensors = (0..ports.len())
        .filter(|&p| ports[p].kind == PortKind::Boundary)
        .map(|port| Sensor { port })
        .collect();
    PaperPath {
        name: spec.name.clone(),
        sheet_sizes: spec.sheet_sizes.clone(),
        modules,
        lanes,
        ports,
        sensors,
        graph,
        module_ix,
    }
}

impl From<(String, String)> for TopologyError {
    fn from((path, message): (String, String)) -> Self {
        TopologyError { path, message }
    }
}
