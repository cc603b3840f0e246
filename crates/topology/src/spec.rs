//! The fixture as users write it (RON, via serde): modules, their lanes,
//! nips and placement. Lengths in millimetres, speeds in m/s, accelerations
//! in m/s², durations in milliseconds; every default is documented on its
//! field. [`crate::PaperPath::build`] turns a spec into the validated model.

use serde::{Deserialize, Serialize};

/// A printer's paper path: the top level of a fixture file.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, rename = "Fixture")]
pub struct FixtureSpec {
    /// Short name, e.g. `"parc-hypermodular"`.
    pub name: String,
    /// Free text. Default: empty.
    #[serde(default, skip_serializing_if = "String::is_empty")]
    pub description: String,
    /// Sheet sizes the printer handles. Default: Letter and A4.
    #[serde(default = "default_sheet_sizes")]
    pub sheet_sizes: Vec<SheetSize>,
    /// The modules, in any order; lanes join them at named ports.
    pub modules: Vec<ModuleSpec>,
}

/// A sheet size; `length_mm` is the length along the paper path.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SheetSize {
    /// Name used by jobs, e.g. `"Letter"`.
    pub name: String,
    /// Length along the path, mm (Letter fed short edge first: 279.4).
    pub length_mm: f64,
    /// Width across the path, mm.
    pub width_mm: f64,
}

impl SheetSize {
    /// US Letter, 215.9 × 279.4 mm, fed short edge first.
    pub fn letter() -> Self {
        SheetSize {
            name: "Letter".into(),
            length_mm: 279.4,
            width_mm: 215.9,
        }
    }

    /// ISO A4, 210 × 297 mm, fed short edge first.
    pub fn a4() -> Self {
        SheetSize {
            name: "A4".into(),
            length_mm: 297.0,
            width_mm: 210.0,
        }
    }
}

/// The default sheet sizes: Letter and A4.
pub fn default_sheet_sizes() -> Vec<SheetSize> {
    vec![SheetSize::letter(), SheetSize::a4()]
}

/// One module (hypermodule) of the paper path.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ModuleSpec {
    /// Unique id, e.g. `"hw1-07"`.
    pub id: String,
    /// What the module does.
    pub kind: ModuleKind,
    /// Group for drawing and reports, e.g. `"highway-1"`. Default: none.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub group: Option<String>,
    /// The module's lanes: paths a sheet can take through it.
    pub lanes: Vec<LaneSpec>,
}

/// Module kinds.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub enum ModuleKind {
    /// Paper feeder: its lanes start at the tray (no `from` port).
    Feeder {
        /// Shortest time between two feeds, ms. Default: 0 (limited by the nips).
        #[serde(default)]
        feed_interval_ms: f64,
        /// Side of the sheet facing the engines as it leaves. Default: `Front`.
        #[serde(default, skip_serializing_if = "Side::is_front")]
        presents: Side,
    },
    /// Straight or curved transport (highway segments, connectors).
    Nip,
    /// Switches sheets between lanes: off-ramp (split), on-ramp (merge),
    /// cross-connection. Its gate switches only between sheets, and guards
    /// the port where its lanes meet ([`crate::Junction`]) and the half of
    /// each lane next to it.
    Director {
        /// Which way it joins lanes.
        role: DirectorRole,
        /// Time to switch between two sheets, ms. Default: 0.
        #[serde(default)]
        switch_time_ms: f64,
    },
    /// Turns the sheet over: every lane flips the side facing the engines.
    Inverter {
        /// Extra time the sheet stops to reverse, ms. Default: 0.
        #[serde(default)]
        dwell_ms: f64,
    },
    /// Image marking engine: every lane marks the side facing it.
    MarkingEngine {
        /// Colour engines print colour and mono; mono engines only mono.
        ink: Ink,
        /// Speed of the sheet through the engine while imaging, m/s.
        process_speed_mps: f64,
        /// Shortest time between two images, ms.
        image_time_ms: f64,
    },
    /// Finisher: lanes without `to` end in its tray; lanes with `to` pass
    /// sheets on (to a further finisher).
    Output {
        /// Sheets the tray holds. Default: 0 (unlimited).
        #[serde(default)]
        capacity_sheets: u32,
        /// Side that must face the engines' side when a sheet is stacked
        /// (face-down stacking). Default: none, either.
        #[serde(default, skip_serializing_if = "Option::is_none")]
        facing: Option<Side>,
    },
}

/// A side of a sheet.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum Side {
    /// The front (first printed) side.
    #[default]
    Front,
    /// The back.
    Back,
}

impl Side {
    /// Whether this is the front (serde's skip test).
    pub fn is_front(&self) -> bool {
        *self == Side::Front
    }

    /// The other side.
    pub fn flip(self) -> Side {
        match self {
            Side::Front => Side::Back,
            Side::Back => Side::Front,
        }
    }
}

/// How a director joins lanes.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum DirectorRole {
    /// One entry, several exits (leaves a highway).
    OffRamp,
    /// Several entries, one exit (joins a highway).
    OnRamp,
    /// Several entries and exits (between highways).
    Cross,
}

/// Ink of an image or capability of an engine.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
pub enum Ink {
    /// Black only.
    Mono,
    /// Colour (a colour engine also prints mono).
    Colour,
}

impl Ink {
    /// Whether an engine with this ink can print an image of `image` ink.
    pub fn can_print(self, image: Ink) -> bool {
        self == Ink::Colour || image == Ink::Mono
    }
}

/// One path through a module, from an entry port to an exit port.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LaneSpec {
    /// Entry port; absent only for feeders.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub from: Option<String>,
    /// Exit port; absent only for outputs.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub to: Option<String>,
    /// Placement for drawing, in mm; also the length unless `length_mm` is given.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub path: Option<Geometry>,
    /// Length along the path, mm. Default: the length of `path` (one of the
    /// two is required).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub length_mm: Option<f64>,
    /// The rollers along the lane.
    #[serde(default)]
    pub nips: Vec<NipSpec>,
    /// Shortest transit time, ms (imported fixtures carry the IPC action
    /// durations here). Default: none, the nips' limits decide.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub transit_ms: Option<f64>,
    /// Shortest time between two sheets entering the lane, ms (IPC resource
    /// holds). Default: none, sheet length and speed decide.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub min_spacing_ms: Option<f64>,
    /// Whether the lane turns the sheet over (always true in an inverter;
    /// imported diverters flip too). Default: false.
    #[serde(default, skip_serializing_if = "is_false")]
    pub inverts: bool,
    /// A resource the lane holds while a sheet passes; lanes naming the same
    /// resource exclude each other (a shared gate or drum). Default: none.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub resource: Option<String>,
}

fn is_false(b: &bool) -> bool {
    !*b
}

/// A nip (pair of rollers on a stepper) at a position along a lane.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct NipSpec {
    /// Position along the lane from its entry, mm.
    pub at_mm: f64,
    /// Peak acceleration of the stepper, m/s².
    pub a_max_mps2: f64,
    /// Peak speed of the stepper, m/s.
    pub v_max_mps: f64,
    /// Microstep size, µm. Default: none (continuous).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub microstep_um: Option<f64>,
}

/// Where a lane lies on the drawing, in mm.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub enum Geometry {
    /// Straight segment.
    Line {
        /// Start point (x, y), mm.
        from: (f64, f64),
        /// End point (x, y), mm.
        to: (f64, f64),
    },
    /// Polyline through the points, mm.
    Polyline(Vec<(f64, f64)>),
    /// Circular arc: centre, radius, start angle and signed sweep (degrees,
    /// counter-clockwise positive).
    Arc {
        /// Centre (x, y), mm.
        center: (f64, f64),
        /// Radius, mm.
        radius_mm: f64,
        /// Angle of the start point, degrees.
        start_deg: f64,
        /// Signed sweep, degrees.
        sweep_deg: f64,
    },
}
