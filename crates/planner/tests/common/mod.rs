//! Fixtures and oracles shared by the planner's integration tests: small
//! paper paths built in code, and an independent search for whether a
//! sheet's images can be made at all.

#![allow(dead_code)]

use planner::{SheetId, SheetPlan, SheetRequest};
use std::collections::HashSet;
use topology::{
    DirectorRole, FixtureSpec, Ink, LaneSpec, Mark, ModuleKind, ModuleSpec, NipSpec, PaperPath,
    PortKind, SheetSize, Side,
};

/// A lane of `len` mm with nips every `len/n` (the first at half a step).
pub fn lane(from: Option<&str>, to: Option<&str>, len: f64, n: usize, a: f64, v: f64) -> LaneSpec {
    let nips = (0..n)
        .map(|k| NipSpec {
            at_mm: len * (k as f64 + 0.5) / n as f64,
            a_max_mps2: a,
            v_max_mps: v,
            microstep_um: None,
        })
        .collect();
    LaneSpec {
        from: from.map(Into::into),
        to: to.map(Into::into),
        length_mm: Some(len),
        nips,
        ..Default::default()
    }
}

pub fn module(id: &str, kind: ModuleKind, lanes: Vec<LaneSpec>) -> ModuleSpec {
    ModuleSpec {
        id: id.into(),
        kind,
        group: None,
        lanes,
    }
}

pub fn transport(id: &str, from: &str, to: &str, len: f64, a: f64, v: f64) -> ModuleSpec {
    module(
        id,
        ModuleKind::Nip,
        vec![lane(Some(from), Some(to), len, 2, a, v)],
    )
}

pub fn engine(id: &str, from: &str, to: &str, e: &Engine, a: f64, v: f64) -> ModuleSpec {
    let kind = ModuleKind::MarkingEngine {
        ink: e.ink,
        process_speed_mps: e.speed,
        image_time_ms: e.image_ms,
    };
    module(id, kind, vec![lane(Some(from), Some(to), e.len, 3, a, v)])
}

pub fn build(sheet_mm: f64, modules: Vec<ModuleSpec>) -> PaperPath {
    let spec = FixtureSpec {
        name: "random".into(),
        description: String::new(),
        sheet_sizes: vec![SheetSize {
            name: "S".into(),
            length_mm: sheet_mm,
            width_mm: 210.0,
        }],
        modules,
    };
    PaperPath::build(&spec).unwrap_or_else(|e| panic!("{e}"))
}

#[derive(Clone, Debug)]
pub struct Engine {
    pub ink: Ink,
    pub speed: f64,
    pub image_ms: f64,
    pub len: f64,
}

/// A line fixture: feeder, [on-ramp], transport, engines each followed by
/// two transports (≥ 340 mm: a sheet leaves one engine's process speed
/// before reaching the next), [off-ramp, inverter, return path], output.
#[derive(Clone, Debug)]
pub struct Line {
    pub engines: Vec<Engine>,
    /// Transport lengths, mm, used in turn.
    pub lengths: Vec<f64>,
    pub a_max: f64,
    pub v_max: f64,
    pub feed_interval_ms: f64,
    /// Inverter dwell and director switch time, ms.
    pub duplex: Option<(f64, f64)>,
    pub sheet_mm: f64,
}

impl Line {
    /// The fixture.
    pub fn build(&self) -> PaperPath {
        let (a, v) = (self.a_max, self.v_max);
        let mut lengths = self.lengths.iter().copied().cycle();
        let mut len = move || lengths.next().unwrap_or(200.0);
        let feeder = ModuleKind::Feeder {
            feed_interval_ms: self.feed_interval_ms,
            presents: Side::Front,
        };
        let mut ms = vec![module(
            "feeder",
            feeder,
            vec![lane(None, Some("p.feed"), len(), 2, a, v)],
        )];
        let mut at = "p.feed".to_string();
        if let Some((_, switch_time_ms)) = self.duplex {
            let kind = ModuleKind::Director {
                role: DirectorRole::OnRamp,
                switch_time_ms,
            };
            let lanes = vec![
                lane(Some("p.feed"), Some("p.merge"), len(), 2, a, v),
                lane(Some("p.ret"), Some("p.merge"), len(), 2, a, v),
            ];
            ms.push(module("merge", kind, lanes));
            at = "p.merge".into();
        }
        ms.push(transport("t0", &at, "p.t0", len(), a, v));
        at = "p.t0".into();
        for (k, e) in self.engines.iter().enumerate() {
            let out = format!("p.e{k}");
            ms.push(engine(&format!("e{k}"), &at, &out, e, a, v));
            ms.push(transport(
                &format!("t{k}a"),
                &out,
                &format!("{out}a"),
                len(),
                a,
                v,
            ));
            ms.push(transport(
                &format!("t{k}b"),
                &format!("{out}a"),
                &format!("{out}b"),
                len(),
                a,
                v,
            ));
            at = format!("{out}b");
        }
        if let Some((dwell_ms, switch_time_ms)) = self.duplex {
            let kind = ModuleKind::Director {
                role: DirectorRole::OffRamp,
                switch_time_ms,
            };
            let lanes = vec![
                lane(Some(&at), Some("p.exit"), len(), 2, a, v),
                lane(Some(&at), Some("p.loop"), len(), 2, a, v),
            ];
            ms.push(module("split", kind, lanes));
            let inverter = ModuleKind::Inverter { dwell_ms };
            ms.push(module(
                "inv",
                inverter,
                vec![lane(Some("p.loop"), Some("p.inv"), len(), 2, a, v)],
            ));
            ms.push(transport("r1", "p.inv", "p.r1", len(), a, v));
            ms.push(transport("r2", "p.r1", "p.ret", len(), a, v));
            at = "p.exit".into();
        }
        let output = ModuleKind::Output {
            capacity_sheets: 0,
            facing: None,
        };
        ms.push(module(
            "output",
            output,
            vec![lane(Some(&at), None, len(), 2, a, v)],
        ));
        build(self.sheet_mm, ms)
    }
}

/// Feeder, transport, a fork into branches `a` and `b` (two transports
/// each), a join, transport, one mono engine, two transports, output.
pub fn branches(a_mm: f64, b_mm: f64, e: &Engine, sheet_mm: f64) -> PaperPath {
    let (a, v) = (10.0, 1.5);
    let director = |role| ModuleKind::Director {
        role,
        switch_time_ms: 5.0,
    };
    let feeder = ModuleKind::Feeder {
        feed_interval_ms: 0.0,
        presents: Side::Front,
    };
    let output = ModuleKind::Output {
        capacity_sheets: 0,
        facing: None,
    };
    let two = |from: &str, to: &str, l: f64| {
        vec![
            lane(Some(from), Some(&format!("{to}.a")), l, 2, a, v),
            lane(Some(from), Some(&format!("{to}.b")), l, 2, a, v),
        ]
    };
    let ms = vec![
        module(
            "feeder",
            feeder,
            vec![lane(None, Some("p.feed"), 200.0, 2, a, v)],
        ),
        transport("t0", "p.feed", "p.t0", 200.0, a, v),
        module(
            "fork",
            director(DirectorRole::OffRamp),
            two("p.t0", "p.fork", 150.0),
        ),
        transport("a1", "p.fork.a", "p.a1", a_mm, a, v),
        transport("a2", "p.a1", "p.a2", a_mm, a, v),
        transport("b1", "p.fork.b", "p.b1", b_mm, a, v),
        transport("b2", "p.b1", "p.b2", b_mm, a, v),
        module(
            "join",
            director(DirectorRole::OnRamp),
            vec![
                lane(Some("p.a2"), Some("p.join"), 150.0, 2, a, v),
                lane(Some("p.b2"), Some("p.join"), 150.0, 2, a, v),
            ],
        ),
        transport("t1", "p.join", "p.t1", 200.0, a, v),
        engine("e0", "p.t1", "p.e0", e, a, v),
        transport("t2", "p.e0", "p.t2", 200.0, a, v),
        transport("t3", "p.t2", "p.t3", 200.0, a, v),
        module(
            "output",
            output,
            vec![lane(Some("p.t3"), None, 200.0, 2, a, v)],
        ),
    ];
    build(sheet_mm, ms)
}

#[derive(Clone, Debug)]
pub struct Job {
    pub sheets: Vec<(Ink, Option<Ink>)>,
    pub start_ms: f64,
    pub spacing_ms: f64,
}

pub fn requests(jobs: &[Job], length_m: f64) -> Vec<SheetRequest> {
    let mut out = Vec::new();
    for (j, job) in jobs.iter().enumerate() {
        for (page, &(front, back)) in job.sheets.iter().enumerate() {
            let marks = Mark::sheet(front, back);
            out.push(SheetRequest {
                id: SheetId { job: j, page },
                marks,
                feeder: None,
                output: None,
                release_ns: ((job.start_ms + page as f64 * job.spacing_ms) * 1e6) as u64,
                length_m,
                job_sheets: job.sheets.len(),
            });
        }
    }
    out
}

/// Whether any path from a feeder to a tray makes `marks` (in any order),
/// by exhaustive search over (port, images made, side facing the engines)
/// — never visiting a state twice, so over simple paths of that graph.
pub fn makeable(path: &PaperPath, marks: &[Mark]) -> bool {
    let full = (1u32 << marks.len()) - 1;
    let mut seen = HashSet::new();
    let mut stack: Vec<(usize, u32, Side)> = Vec::new();
    for (p, port) in path.ports.iter().enumerate() {
        if port.kind == PortKind::Source
            && let ModuleKind::Feeder { presents, .. } =
                path.modules[path.lanes[port.leaving[0]].module].kind
        {
            stack.push((p, 0, presents));
        }
    }
    while let Some((p, done, side)) = stack.pop() {
        if path.ports[p].kind == PortKind::Tray && done == full {
            let facing = match path.modules[path.lanes[path.ports[p].entering[0]].module].kind {
                ModuleKind::Output { facing, .. } => facing,
                _ => None,
            };
            if facing.is_none_or(|f| f == side) {
                return true;
            }
        }
        for &l in &path.ports[p].leaving {
            let lane = &path.lanes[l];
            let after = if lane.inverts { side.flip() } else { side };
            let mut next = vec![done];
            if let Some(ink) = lane.marks {
                for (k, m) in marks.iter().enumerate() {
                    if done >> k & 1 == 0 && m.side == side && ink.can_print(m.ink) {
                        next.push(done | 1 << k);
                    }
                }
            }
            for d in next {
                if seen.insert((lane.to, d, after)) {
                    stack.push((lane.to, d, after));
                }
            }
        }
    }
    false
}

/// The plan's images as `route.marks` records them: each made on a lane of
/// its engine that faces the image's side and can print its ink.
pub fn images_made(path: &PaperPath, p: &SheetPlan) -> bool {
    let mut facing = Side::Front;
    let mut made = Vec::new();
    for (pos, &l) in p.route.lanes.iter().enumerate() {
        let lane = &path.lanes[l];
        if let Some(&(_, mark)) = p.route.marks.iter().find(|(at, _)| *at == pos) {
            let ok = lane.marks.is_some_and(|ink| ink.can_print(mark.ink)) && mark.side == facing;
            if !ok || p.engines.get(made.len()) != Some(&lane.module) {
                return false;
            }
            made.push(mark);
        }
        if lane.inverts {
            facing = facing.flip();
        }
    }
    made == p.marks
}

/// One job of `sheets` (Letter, released `spacing_ms` apart from 0) planned
/// with the default configuration: the requests and every sheet's plan.
pub fn plan_job(
    path: &PaperPath,
    sheets: Vec<(Ink, Option<Ink>)>,
    spacing_ms: f64,
) -> (Vec<SheetRequest>, Vec<SheetPlan>) {
    let job = Job {
        sheets,
        start_ms: 0.0,
        spacing_ms,
    };
    let reqs = requests(&[job], 0.2794);
    let mut planner = planner::BuiltinPlanner::new(path, planner::PlannerConfig::default());
    let plans = planner::plan_stream(&mut planner, &reqs)
        .into_iter()
        .map(|p| p.expect("every sheet planned"))
        .collect();
    (reqs, plans)
}

/// The mixed job's block of 8 (`scenarios/mixed-long.ron`): mono and
/// colour, simplex and duplex.
pub const MIXED: [(Ink, Option<Ink>); 8] = [
    (Ink::Mono, None),
    (Ink::Colour, None),
    (Ink::Mono, Some(Ink::Mono)),
    (Ink::Colour, Some(Ink::Mono)),
    (Ink::Mono, None),
    (Ink::Colour, Some(Ink::Colour)),
    (Ink::Mono, None),
    (Ink::Mono, Some(Ink::Colour)),
];

/// Sheets per minute leaving the tray over the second half of the plans.
pub fn steady_ppm(plans: &[SheetPlan]) -> f64 {
    let mut done: Vec<u64> = plans.iter().map(|p| p.done_ns).collect();
    done.sort_unstable();
    let half = &done[done.len() / 2..];
    (half.len() - 1) as f64 / ((half[half.len() - 1] - half[0]) as f64 * 1e-9) * 60.0
}

/// Every sheet of `reqs` planned by `planner` in release order (each must
/// be planned).
pub fn plan_every(
    planner: &mut planner::BuiltinPlanner<'_>,
    reqs: &[SheetRequest],
) -> Vec<SheetPlan> {
    planner::plan_stream(planner, reqs)
        .into_iter()
        .map(|p| p.expect("every sheet planned"))
        .collect()
}
