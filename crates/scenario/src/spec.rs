//! The scenario as users write it: which printer, which jobs, which laws,
//! and the sections later stages fill (planner, disturbances, logging,
//! studies), each with documented defaults.

use serde::{Deserialize, Serialize};
use topology::{FixtureSpec, Ink};

/// A scenario file's top level.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, rename = "Scenario")]
pub struct Scenario {
    /// Short name.
    pub name: String,
    /// Free text. Default: empty.
    #[serde(default, skip_serializing_if = "String::is_empty")]
    pub description: String,
    /// The printer.
    pub fixture: FixtureRef,
    /// The print jobs, in submission order.
    pub jobs: Vec<Job>,
    /// Control laws and sample rate. Default: see [`ControlSection`].
    #[serde(default)]
    pub control: ControlSection,
    /// Planner options. Default: see [`PlannerSection`].
    #[serde(default)]
    pub planner: PlannerSection,
    /// Disturbance model. Default: none.
    #[serde(default)]
    pub disturbances: DisturbanceSection,
    /// Logging. Default: no log file.
    #[serde(default)]
    pub logging: LoggingSection,
    /// Monte Carlo study options. Default: one run, no sweep.
    #[serde(default)]
    pub study: StudySection,
    /// Seed of every random stream (streams derive from seed, run, entity). Default: 0.
    #[serde(default)]
    pub seed: u64,
    /// Where an imported scenario came from. Default: none.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub ipc: Option<IpcOrigin>,
}

/// Which fixture a scenario runs on.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub enum FixtureRef {
    /// A fixture built into paperpath, by name (`paperpath check --help` lists them).
    Builtin(String),
    /// A fixture file, relative to the scenario file.
    Path(String),
    /// The fixture written out in the scenario.
    Inline(Box<FixtureSpec>),
}

/// A print job: sheets that must reach one output consecutively and in order.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Job {
    /// Unique id.
    pub id: String,
    /// Sheet size name from the fixture. Default: `"Letter"`.
    #[serde(default = "letter")]
    pub sheet_size: String,
    /// Output module id. Default: none (the planner chooses).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub output: Option<String>,
    /// Feeder module id. Default: none (the planner chooses).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub feeder: Option<String>,
    /// When the sheets may be fed.
    pub release: Release,
    /// The sheets, in output order.
    pub sheets: Sheets,
}

fn letter() -> String {
    "Letter".into()
}

/// When a job's sheets become available to the planner.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub enum Release {
    /// Every sheet from `t_ms` on, ms after the start.
    At {
        /// Release time, ms.
        t_ms: f64,
    },
    /// Sheet `i` at `start_ms + i · 60000 / sheets_per_min`.
    Rate {
        /// Arrival rate, sheets per minute.
        sheets_per_min: f64,
        /// First arrival, ms. Default: 0.
        #[serde(default)]
        start_ms: f64,
    },
    /// One release time per sheet, ms.
    Times(Vec<f64>),
}

/// The sheets of a job.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub enum Sheets {
    /// `count` identical sheets.
    Uniform {
        /// Number of sheets.
        count: u32,
        /// Ink of the front image.
        front: Ink,
        /// Ink of the back image; none for simplex. Default: none.
        #[serde(default, skip_serializing_if = "Option::is_none")]
        back: Option<Ink>,
    },
    /// Sheet by sheet.
    List(Vec<SheetSpec>),
    /// A pattern of sheets, `times` over: `Repeat(times: 30, sheets:
    /// [(front: Mono), (front: Colour)])` is 60 sheets, mono and colour in turn.
    Repeat {
        /// How many times the pattern runs.
        times: u32,
        /// The pattern, sheet by sheet.
        sheets: Vec<SheetSpec>,
    },
}

/// One sheet: the ink of each printed side.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SheetSpec {
    /// Ink of the front image.
    pub front: Ink,
    /// Ink of the back image; none for simplex. Default: none.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub back: Option<Ink>,
}

impl Sheets {
    /// Every sheet, in order.
    pub fn expand(&self) -> Vec<SheetSpec> {
        match self {
            Sheets::Uniform { count, front, back } => (0..*count)
                .map(|_| SheetSpec {
                    front: *front,
                    back: *back,
                })
                .collect(),
            Sheets::List(list) => list.clone(),
            Sheets::Repeat { times, sheets } => (0..*times).flat_map(|_| sheets.clone()).collect(),
        }
    }

    /// The kinds of sheet (front ink, back ink), each once, without
    /// listing every sheet.
    pub fn kinds(&self) -> Vec<(Ink, Option<Ink>)> {
        let mut kinds: Vec<(Ink, Option<Ink>)> = match self {
            Sheets::Uniform { front, back, .. } => vec![(*front, *back)],
            Sheets::List(list) | Sheets::Repeat { sheets: list, .. } => {
                list.iter().map(|s| (s.front, s.back)).collect()
            }
        };
        kinds.sort();
        kinds.dedup();
        kinds
    }

    /// Number of sheets.
    pub fn count(&self) -> usize {
        match self {
            Sheets::Uniform { count, .. } => *count as usize,
            Sheets::List(list) => list.len(),
            Sheets::Repeat { times, sheets } => (*times as usize).saturating_mul(sheets.len()),
        }
    }
}

/// A transfer law choice.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub enum LawChoice {
    /// CAIF if feasible, else forward, else TOC.
    #[default]
    Auto,
    /// Time-optimal (Prop. 3); may move backwards.
    Toc,
    /// Constant-acceleration inflection-free (Prop. 4).
    Caif,
    /// Two ramps, never backwards.
    Forward,
}

/// Discrete-time feedback run by every nip's controller.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub enum FeedbackChoice {
    /// Sampled time-optimal law (exact landing, no chattering).
    #[default]
    DiscreteToc,
    /// Proximate time-optimal servo.
    Ptos,
    /// Eq. (4) sampled as printed (chatters).
    BangBang,
}

/// Control options.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ControlSection {
    /// Controller sample rate, Hz. Default: 10000.
    pub sample_rate_hz: f64,
    /// Feedback law. Default: `DiscreteToc`.
    pub feedback: FeedbackChoice,
    /// Law per module class. Default: `Auto` everywhere.
    pub laws: LawsByClass,
}

impl Default for ControlSection {
    fn default() -> Self {
        ControlSection {
            sample_rate_hz: 10_000.0,
            feedback: FeedbackChoice::default(),
            laws: LawsByClass::default(),
        }
    }
}

/// Transfer law for each module class.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct LawsByClass {
    /// Feeders. Default: `Auto`.
    pub feeder: LawChoice,
    /// Transport nips and highways. Default: `Auto`.
    pub nip: LawChoice,
    /// Directors. Default: `Auto`.
    pub director: LawChoice,
    /// Inverters. Default: `Auto`.
    pub inverter: LawChoice,
    /// Marking engines. Default: `Auto`.
    pub marking_engine: LawChoice,
    /// Outputs. Default: `Auto`.
    pub output: LawChoice,
}

/// Planner options (issue #4 uses them).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct PlannerSection {
    /// Wall-clock planning deadline per sheet, µs; past it the best route
    /// found so far is taken (and a job's cycle search, counted in its first
    /// sheet, stops with the best cycle so far or none). Plans then depend
    /// on machine speed, so it is
    /// off by default (0); `max_evaluations` is the deterministic deadline.
    /// Default: 0.
    pub deadline_us: u64,
    /// Candidate routes scheduled per sheet at most, best lower bound first
    /// (a deterministic deadline; past it the best so far is taken). 0: no
    /// limit. Default: 16 (on the PARC fixture it keeps p99 planning time
    /// under 1 ms; no limit plans at most 4 % more sheets per minute on the
    /// example scenarios, at up to 20 times the time).
    pub max_evaluations: u32,
    /// Never plan backward motion (CAIF or forward transfers only). Default: true.
    pub forward_only: bool,
    /// Minimum gap between consecutive sheets, mm. Default: 20.
    pub min_gap_mm: f64,
    /// Plan a job whose sheets repeat a pattern on a cycle found when it
    /// arrives (modulo scheduling), when no other job's sheets are released
    /// meanwhile; else sheet by sheet. Default: true.
    pub cycles: bool,
    /// Effort of the search for a shorter cycle than the greedy placement
    /// finds: slot visits per slot order and period (0: greedy only). More
    /// finds shorter cycles on some jobs, at the cost of the job's first
    /// sheet's planning time. Default: 150.
    pub cycle_search: u32,
    /// Engine assignments searched after that search (each slot's engines
    /// fixed, from its candidates up to 2.5 times its quickest route; 0:
    /// none). Each costs a search; more can find shorter cycles (the mixed
    /// job of `mixed-long.ron`: 166.9 ppm with none, 180.9 with 12).
    /// Default: 12.
    pub cycle_assignments: u32,
}

impl Default for PlannerSection {
    fn default() -> Self {
        PlannerSection {
            deadline_us: 0,
            max_evaluations: 16,
            forward_only: true,
            min_gap_mm: 20.0,
            cycles: true,
            cycle_search: 150,
            cycle_assignments: 12,
        }
    }
}

/// Disturbance model (issue #5 uses it). Default: a perfect machine.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct DisturbanceSection {
    /// Standard deviation of an additive acceleration disturbance, m/s². Default: 0.
    pub accel_noise_mps2: f64,
    /// Probability that a nip slips on a sheet. Default: 0.
    pub slip_probability: f64,
    /// Probability that a sheet jams in a module it crosses. Default: 0.
    pub jam_probability: f64,
    /// CAN message latency range (min, max), µs. Default: (0, 0).
    pub can_latency_us: (f64, f64),
    /// Modules out of service from the start. Default: none.
    pub failed_modules: Vec<String>,
}

/// Logging options (issue on MCAP uses them).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct LoggingSection {
    /// MCAP file to write, relative to the working directory. Default: none.
    pub mcap: Option<String>,
    /// Also log every controller sample (large). Default: false.
    pub samples: bool,
}

/// Monte Carlo study options.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct StudySection {
    /// Runs per sweep point. Default: 1.
    pub runs: u32,
    /// Parameters to sweep: a field path and the RON values it takes.
    pub sweeps: Vec<Sweep>,
}

impl Default for StudySection {
    fn default() -> Self {
        StudySection {
            runs: 1,
            sweeps: Vec::new(),
        }
    }
}

/// One swept parameter: `path` as in `--set`, with each of `values`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Sweep {
    /// Field path, e.g. `"disturbances.accel_noise_mps2"`.
    pub path: String,
    /// RON values, e.g. `["0.0", "0.1"]`.
    pub values: Vec<String>,
}

/// Provenance of a scenario imported from the IPC-2008 PARC printer domains.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct IpcOrigin {
    /// Domain name in the PDDL file, e.g. `"etipp-4engine"`.
    pub domain: String,
    /// Problem name in the PDDL file.
    pub problem: String,
    /// Length of one PDDL time unit, ms.
    pub tick_ms: f64,
    /// The PDDL domain file, relative to the scenario file (or absolute),
    /// for writing plans over its actions (`paperpath plan --pddl-plan`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub domain_file: Option<String>,
    /// The PDDL problem file, relative to the scenario file (or absolute).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub problem_file: Option<String>,
}
