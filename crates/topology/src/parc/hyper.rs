//! The PARC hypermodular printer fixture of Fig. 1 ([`hypermodular`]).

use super::build::{
    DIRECTOR_SWITCH_MS, ENGINE_NIPS, HIGHWAY_NIPS, MODULE_MM, Modules, NipLimits, TRANSPORT_NIPS,
    arc, director, lane, line, max_nip_gap, vertical,
};
use crate::spec::{
    DirectorRole, FixtureSpec, Geometry, Ink, LaneSpec, ModuleKind, Side, default_sheet_sizes,
};

/// Modules per highway (our choice).
pub const HIGHWAY_COLUMNS: usize = 20;
/// Vertical distance between neighbouring highways, mm (our choice).
pub const HIGHWAY_PITCH_MM: f64 = 700.0;
/// Radius of every ramp and turn, mm: half a module, so ramps line up.
pub const RAMP_RADIUS_MM: f64 = MODULE_MM / 2.0;
/// Length of an engine's imaging path, mm (two modules; our choice).
pub const ENGINE_MM: f64 = 2.0 * MODULE_MM;
/// Process speed of every engine while imaging, m/s (our choice).
pub const PROCESS_SPEED_MPS: f64 = 0.5;
/// Shortest time between two images of a mono engine, ms (our choice).
pub const MONO_IMAGE_MS: f64 = 600.0;
/// Shortest time between two images of a colour engine, ms (our choice).
pub const COLOUR_IMAGE_MS: f64 = 800.0;
/// Length of the return path's inverter, mm (two modules; our choice).
pub const INVERTER_MM: f64 = 2.0 * MODULE_MM;
/// Length of an engine's inverting exit, mm: longer than an A4 sheet
/// (our choice; a pocket beside the 210 mm vertical run).
pub const ENGINE_INVERTER_MM: f64 = 300.0;
/// Extra stop of a sheet in every inverter, ms (our choice).
pub const INVERTER_DWELL_MS: f64 = 100.0;

const L: f64 = MODULE_MM;
const R: f64 = RAMP_RADIUS_MM;
const DOWN_CROSS: [usize; 3] = [2, 9, 16];
const UP_CROSS: [usize; 3] = [1, 8, 15];
const ENGINE_COLS: [usize; 2] = [4, 11];
const RETURN_OFF: usize = 18;
/// First column the inverter spans (it spans two).
const INVERTER_COL: usize = 9;
const RETURN_Y: f64 = -HIGHWAY_PITCH_MM / 2.0;

/// The engines: number, ink, first column of the complex, highway above.
const ENGINES: [(usize, Ink, usize, usize); 4] = [
    (1, Ink::Colour, 4, 1),
    (2, Ink::Mono, 11, 1),
    (3, Ink::Mono, 4, 2),
    (4, Ink::Colour, 11, 2),
];

fn x(c: usize) -> f64 {
    c as f64 * L
}

fn hy(k: usize) -> f64 {
    (3 - k) as f64 * HIGHWAY_PITCH_MM
}

fn port(k: usize, c: usize) -> String {
    format!("h{k}:{c:02}")
}

fn hw_id(k: usize, c: usize) -> String {
    format!("hw{k}-{c:02}")
}

// Ramp arcs of a director whose column starts at `xc`, on a level `y`.
fn out_up(xc: f64, y: f64) -> Geometry {
    arc((xc, y + R), R, -90.0, 90.0)
}
fn out_down(xc: f64, y: f64) -> Geometry {
    arc((xc, y - R), R, 90.0, -90.0)
}
fn in_above(xc: f64, y: f64) -> Geometry {
    arc((xc + L, y + R), R, 180.0, 90.0)
}
fn in_below(xc: f64, y: f64) -> Geometry {
    arc((xc + L, y - R), R, 180.0, -90.0)
}

/// The ramps of highway `k`'s module in column `c`.
#[derive(Clone, Copy, Default)]
struct Ramps {
    out_up: bool,
    out_down: bool,
    in_above: bool,
    in_below: bool,
}

fn ramps(k: usize, c: usize) -> Ramps {
    let down = DOWN_CROSS.contains(&c);
    let up = UP_CROSS.contains(&c);
    let eng_in = ENGINE_COLS.contains(&c);
    let eng_out = ENGINE_COLS.iter().any(|&a| a + 3 == c);
    match k {
        1 => Ramps {
            out_down: down || eng_in,
            in_below: up || eng_out,
            ..Ramps::default()
        },
        2 => Ramps {
            out_up: up || eng_in,
            out_down: down || eng_in,
            in_above: down || eng_out,
            in_below: up || eng_out,
        },
        _ => Ramps {
            out_up: up || eng_in,
            out_down: c == RETURN_OFF,
            in_above: down || eng_out,
            in_below: c == 0,
        },
    }
}

fn highway_module(m: &mut Modules, k: usize, c: usize) {
    let id = hw_id(k, c);
    let (xc, y) = (x(c), hy(k));
    let r = ramps(k, c);
    let (entry, exit) = (port(k, c), port(k, c + 1));
    let p = |suffix: &str| format!("{id}.{suffix}");
    let hl = |from: &str, to: &str, g| lane(Some(from), Some(to), g, HIGHWAY_NIPS);
    let mut lanes = vec![hl(&entry, &exit, line((xc, y), (xc + L, y)))];
    if r.out_up {
        lanes.push(hl(&entry, &p("out-up"), out_up(xc, y)));
    }
    if r.out_down {
        lanes.push(hl(&entry, &p("out-down"), out_down(xc, y)));
    }
    if r.in_above {
        lanes.push(hl(&p("in-above"), &exit, in_above(xc, y)));
        if r.out_down {
            let g = line((xc + R, y + R), (xc + R, y - R));
            lanes.push(hl(&p("in-above"), &p("out-down"), g));
        }
    }
    if r.in_below {
        lanes.push(hl(&p("in-below"), &exit, in_below(xc, y)));
        if r.out_up {
            let g = line((xc + R, y - R), (xc + R, y + R));
            lanes.push(hl(&p("in-below"), &p("out-up"), g));
        }
    }
    let outs = r.out_up || r.out_down;
    let ins = r.in_above || r.in_below;
    let kind = match (ins, outs) {
        (true, true) => director(DirectorRole::Cross),
        (false, true) => director(DirectorRole::OffRamp),
        (true, false) => director(DirectorRole::OnRamp),
        (false, false) => ModuleKind::Nip,
    };
    m.push(&id, kind, Some(&format!("highway-{k}")), lanes);
}

/// Engine `e` of `ink` in the complex starting at column `a`, between
/// highway `k` (above) and `k + 1`.
fn engine(m: &mut Modules, e: usize, ink: Ink, a: usize, k: usize) {
    let id = format!("engine-{e}");
    let group = id.clone();
    let y = hy(k) - HIGHWAY_PITCH_MM / 2.0;
    let (xin, xout) = (x(a), x(a + 3));
    let (merge, split) = (format!("{id}-merge"), format!("{id}-split"));
    let (e_in, e_out) = (format!("{id}.in"), format!("{id}.out"));
    // Feeds from the highway above (down) and below (up).
    let top = hy(k) - R;
    let bottom = hy(k + 1) + R;
    m.chain(
        &format!("{id}-from-hw{k}"),
        &group,
        &format!("{}.out-down", hw_id(k, a)),
        &format!("{merge}.in-above"),
        vertical(xin + R, top, y + R, 1),
        TRANSPORT_NIPS,
    );
    m.chain(
        &format!("{id}-from-hw{}", k + 1),
        &group,
        &format!("{}.out-up", hw_id(k + 1, a)),
        &format!("{merge}.in-below"),
        vertical(xin + R, bottom, y - R, 1),
        TRANSPORT_NIPS,
    );
    let tl = |from: &str, to: &str, g| lane(Some(from), Some(to), g, TRANSPORT_NIPS);
    let lanes = vec![
        tl(&format!("{merge}.in-above"), &e_in, in_above(xin, y)),
        tl(&format!("{merge}.in-below"), &e_in, in_below(xin, y)),
    ];
    m.push(&merge, director(DirectorRole::OnRamp), Some(&group), lanes);
    let image_time_ms = match ink {
        Ink::Mono => MONO_IMAGE_MS,
        Ink::Colour => COLOUR_IMAGE_MS,
    };
    let kind = ModuleKind::MarkingEngine {
        ink,
        process_speed_mps: PROCESS_SPEED_MPS,
        image_time_ms,
    };
    let g = line((x(a + 1), y), (xout, y));
    let lanes = vec![lane(Some(&e_in), Some(&e_out), g, ENGINE_NIPS)];
    m.push(&id, kind, Some(&group), lanes);
    let lanes = vec![
        tl(&e_out, &format!("{split}.out-up"), out_up(xout, y)),
        tl(&e_out, &format!("{split}.out-down"), out_down(xout, y)),
    ];
    m.push(&split, director(DirectorRole::OffRamp), Some(&group), lanes);
    // The exit towards highway-2 turns the sheet over (PARC's MergeInvert).
    let exits = [
        (k, "out-up", "in-below", vertical(xout + R, y + R, top, 1)),
        (
            k + 1,
            "out-down",
            "in-above",
            vertical(xout + R, y - R, bottom, 1),
        ),
    ];
    for (to, out, inn, segments) in exits {
        let (from, into) = (
            format!("{split}.{out}"),
            format!("{}.{inn}", hw_id(to, a + 3)),
        );
        let exit_id = format!("{id}-to-hw{to}");
        if to == 2 {
            let inverter = ModuleKind::Inverter {
                dwell_ms: INVERTER_DWELL_MS,
            };
            let (y0, y1) = if k == 2 {
                (y + R, top)
            } else {
                (y - R, bottom)
            };
            let lanes = vec![tl(&from, &into, pocket(xout + R, y0, y1))];
            m.push(&exit_id, inverter, Some(&group), lanes);
        } else {
            m.chain(&exit_id, &group, &from, &into, segments, TRANSPORT_NIPS);
        }
    }
}

/// An engine's inverting exit from `(x, y0)` to `(x, y1)`: a pocket that
/// bends right, [`ENGINE_INVERTER_MM`] long, so that it holds the longest
/// sheet (A4, 297 mm) wholly while turning it over.
/// It leaves and ends vertically (no kink at its ports): straight
/// [`POCKET_STUB_MM`] at each end, a V between.
fn pocket(x: f64, y0: f64, y1: f64) -> Geometry {
    let dir = (y1 - y0).signum();
    let (a, b) = (y0 + dir * POCKET_STUB_MM, y1 - dir * POCKET_STUB_MM);
    let half = (b - a).abs() / 2.0;
    let leg = (ENGINE_INVERTER_MM - 2.0 * POCKET_STUB_MM) / 2.0;
    let side = (leg * leg - half * half).sqrt();
    Geometry::Polyline(vec![
        (x, y0),
        (x, a),
        (x + side, (a + b) / 2.0),
        (x, b),
        (x, y1),
    ])
}

/// Straight run at each end of an engine's inverting pocket, mm.
const POCKET_STUB_MM: f64 = 20.0;

/// The crossover of column `c`: down from highway-1 to highway-3 or up from
/// highway-3 to highway-1, four connector modules on each side of
/// highway-2.
fn crossover(m: &mut Modules, c: usize, down: bool) {
    let xv = x(c) + R;
    let (first, mid, last) = if down { (1, 2, 3) } else { (3, 2, 1) };
    let (out, inn) = if down {
        ("out-down", "in-above")
    } else {
        ("out-up", "in-below")
    };
    for (k0, k1) in [(first, mid), (mid, last)] {
        let (y0, y1) = if down {
            (hy(k0) - R, hy(k1) + R)
        } else {
            (hy(k0) + R, hy(k1) - R)
        };
        let segments = vertical(xv, y0, y1, 4);
        m.chain(
            &format!("cross-{c:02}-{k0}{k1}"),
            "crossovers",
            &format!("{}.{out}", hw_id(k0, c)),
            &format!("{}.{inn}", hw_id(k1, c)),
            segments,
            TRANSPORT_NIPS,
        );
    }
}

/// The duplex return path: down from highway-3 in column 18, right to left
/// under it through the inverter, up into highway-3's column 0.
fn return_path(m: &mut Modules) {
    let xr = x(RETURN_OFF);
    let mut parts: Vec<(ModuleKind, Geometry)> = vec![
        (ModuleKind::Nip, line((xr + R, -R), (xr + R, RETURN_Y + R))),
        (ModuleKind::Nip, arc((xr, RETURN_Y + R), R, 0.0, -90.0)),
    ];
    let mut c = RETURN_OFF;
    while c > 1 {
        if c == INVERTER_COL + 2 {
            let kind = ModuleKind::Inverter {
                dwell_ms: INVERTER_DWELL_MS,
            };
            let g = line((x(c), RETURN_Y), (x(c) - INVERTER_MM, RETURN_Y));
            parts.push((kind, g));
            c -= 2;
        } else {
            let g = line((x(c), RETURN_Y), (x(c - 1), RETURN_Y));
            parts.push((ModuleKind::Nip, g));
            c -= 1;
        }
    }
    parts.push((ModuleKind::Nip, arc((x(1), RETURN_Y + R), R, -90.0, -90.0)));
    parts.push((
        ModuleKind::Nip,
        line((x(0) + R, RETURN_Y + R), (x(0) + R, -R)),
    ));
    let mut entry = format!("{}.out-down", hw_id(3, RETURN_OFF));
    let n = parts.len();
    let mut number = 0;
    for (i, (kind, g)) in parts.into_iter().enumerate() {
        let id = if matches!(kind, ModuleKind::Inverter { .. }) {
            "inverter".to_owned()
        } else {
            number += 1;
            format!("return-{number:02}")
        };
        let exit = if i + 1 == n {
            format!("{}.in-below", hw_id(3, 0))
        } else {
            format!("{id}.out")
        };
        let l = lane(Some(&entry), Some(&exit), g, TRANSPORT_NIPS);
        m.push(&id, kind, Some("return"), vec![l]);
        entry = exit;
    }
}

/// The PARC hypermodular printer fixture of the paper's Fig. 1: 3 feeders,
/// 3 highways of 20 modules, 4 marking engines (engine-1 top left and
/// engine-4 bottom right colour, engine-2 and engine-3 mono), 6 crossovers,
/// an inverter at each engine's exit towards highway-2, a duplex return
/// path with another, 3 outputs; 162 modules. The
/// numbers are listed by [`header`](super::header).
///
/// Three highways run left to right, [`HIGHWAY_PITCH_MM`] apart
/// (highway-1 on top at y = 1400 mm, highway-2 at 700, highway-3 at 0),
/// each [`HIGHWAY_COLUMNS`] modules of [`MODULE_MM`]; column `c` spans
/// x = 140 c … 140 (c + 1). Feeders sit left of column 0, outputs right of
/// the last column. The four engines sit between the highways in two
/// columns of engine complexes (columns 4–7 and 11–14), one engine above
/// highway-2 and one below: each engine is fed from the highway above and
/// the highway below it (off-ramps in column a, a merge director, the
/// engine, a split director, on-ramps in column a + 3). The on-ramp
/// towards highway-2 is an inverter: as in PARC's own model of the machine
/// (the IPC-2008 `etipp-4engine` domain, whose every engine complex has a
/// `MergeInvert` besides its `Merge`), a sheet leaving an engine may be
/// turned over on its way back into traffic, so a duplex sheet printed on
/// its front in the left column of engines has its back printed in the
/// right one without going round the return path. Crossovers go down
/// from highway-1 to highway-3 in columns 2, 9, 16 and up from highway-3 to
/// highway-1 in columns 1, 8, 15, passing highway-2 through cross directors.
/// The duplex return path leaves highway-3 downwards in column 18, runs
/// right to left 350 mm below it through an inverter, and rejoins
/// highway-3 in column 0. Ramps are quarter circles of
/// [`RAMP_RADIUS_MM`] = half a module, so every ramp's vertical run lies on
/// x = 140 c + 70 and the drawing closes exactly.
pub fn hypermodular() -> FixtureSpec {
    let mut m = Modules::default();
    let n = HIGHWAY_COLUMNS;
    for k in 1..=3 {
        let kind = ModuleKind::Feeder {
            feed_interval_ms: 0.0,
            presents: Side::Front,
        };
        let g = line((-L, hy(k)), (0.0, hy(k)));
        let l = lane(None, Some(&port(k, 0)), g, TRANSPORT_NIPS);
        m.push(&format!("feeder-{k}"), kind, Some("feeders"), vec![l]);
    }
    for k in 1..=3 {
        for c in 0..n {
            highway_module(&mut m, k, c);
        }
    }
    for (e, ink, a, k) in ENGINES {
        engine(&mut m, e, ink, a, k);
    }
    for c in 0..n {
        if DOWN_CROSS.contains(&c) || UP_CROSS.contains(&c) {
            crossover(&mut m, c, DOWN_CROSS.contains(&c));
        }
    }
    return_path(&mut m);
    for k in 1..=3 {
        let kind = ModuleKind::Output {
            capacity_sheets: 0,
            facing: None,
        };
        let g = line((x(n), hy(k)), (x(n) + L, hy(k)));
        let l: LaneSpec = lane(Some(&port(k, n)), None, g, TRANSPORT_NIPS);
        m.push(&format!("output-{k}"), kind, Some("outputs"), vec![l]);
    }
    FixtureSpec {
        name: "parc-hypermodular".into(),
        description: "The PARC hypermodular printer of Fig. 1 of Hindi et al.".into(),
        sheet_sizes: default_sheet_sizes(),
        modules: m.0,
    }
}

fn limits(l: NipLimits) -> String {
    format!("v_max {} m/s, a_max {} m/s²", l.v_max_mps, l.a_max_mps2)
}

fn cols(c: &[usize]) -> String {
    let v: Vec<String> = c.iter().map(ToString::to_string).collect();
    v.join(", ")
}

/// Header lines of `fixtures/parc-hypermodular.ron`.
pub(super) fn header() -> Vec<String> {
    let pitch = HIGHWAY_PITCH_MM;
    vec![
        "parc-hypermodular: the PARC hypermodular high-speed parallel printer fixture".into(),
        "of Fig. 1 of Hindi et al. (paper feeders on the left, outputs on the right,".into(),
        "four marking engines, three highways with off- and on-ramps to the engines,".into(),
        "cross-connections between the highways, a duplex return path).".into(),
        String::new(),
        "Fig. 1 is qualitative (\"letterhead paper is about 2 modules in length\",".into(),
        "\"two or three ... rollers\" per module). Every number below is OUR CHOICE:".into(),
        format!(
            "- 3 highways of {HIGHWAY_COLUMNS} modules, {pitch} mm apart: highway-1 y = {} mm,",
            2.0 * pitch
        ),
        format!("  highway-2 y = {pitch} mm, highway-3 y = 0; x grows left to right, y upwards."),
        format!("- module length {MODULE_MM} mm (a Letter sheet, 279.4 mm, spans two modules);"),
        format!("  column c spans x = {MODULE_MM} c .. {MODULE_MM} (c + 1) mm."),
        format!(
            "- ramps and turns: quarter circles of radius {RAMP_RADIUS_MM} mm (half a module)."
        ),
        format!(
            "- 3 feeders and 3 outputs, one at each end of each highway; {} modules in all.",
            hypermodular().modules.len()
        ),
        "- 4 marking engines: engine-1 (top left, colour), engine-2 (top right, mono),".into(),
        "  engine-3 (bottom left, mono), engine-4 (bottom right, colour); engine-1/2".into(),
        format!(
            "  at y = {} mm between highway-1 and -2, engine-3/4 at y = {} mm between",
            1.5 * pitch,
            0.5 * pitch
        ),
        format!(
            "  highway-2 and -3; complexes in columns {}..{} and {}..{}, each engine fed",
            ENGINE_COLS[0],
            ENGINE_COLS[0] + 3,
            ENGINE_COLS[1],
            ENGINE_COLS[1] + 3
        ),
        "  from and returning to both neighbouring highways; the exit towards highway-2".into(),
        format!(
            "  is an inverter ({ENGINE_INVERTER_MM} mm pocket, dwell {INVERTER_DWELL_MS} ms; PARC's MergeInvert"
        ),
        "  of etipp-4engine), the other a plain nip module.".into(),
        format!("- engines: imaging path {ENGINE_MM} mm, process speed {PROCESS_SPEED_MPS} m/s,"),
        format!("  image time {MONO_IMAGE_MS} ms (mono) and {COLOUR_IMAGE_MS} ms (colour)."),
        format!(
            "- crossovers highway-1 -> 3 (down) in columns {}, highway-3 -> 1 (up) in {},",
            cols(&DOWN_CROSS),
            cols(&UP_CROSS)
        ),
        "  through cross directors on highway-2; 4 connector modules between highways.".into(),
        format!(
            "- duplex return: off highway-3 in column {RETURN_OFF}, {} mm below it right to left,",
            -RETURN_Y
        ),
        format!(
            "  inverter ({INVERTER_MM} mm, dwell {INVERTER_DWELL_MS} ms) in columns {}..{}, back onto highway-3 in column 0.",
            INVERTER_COL,
            INVERTER_COL + 1
        ),
        "- nips: 2 per lane up to 200 mm, 3 up to 280, 4 beyond, evenly spaced (spacing = length / n,".into(),
        format!(
            "  first at half a spacing): at most {:.1} mm between nips along any path.",
            max_nip_gap(&hypermodular())
        ),
        format!("- highway nips (ramps included): {}.", limits(HIGHWAY_NIPS)),
        format!(
            "- connector, engine-ramp, return, feeder and output nips: {}.",
            limits(TRANSPORT_NIPS)
        ),
        format!("- engine nips: {}.", limits(ENGINE_NIPS)),
        format!(
            "- directors switch in {DIRECTOR_SWITCH_MS} ms; feeders: feed interval 0 (the nips limit);"
        ),
        "  outputs: capacity 0 (unlimited); sheet sizes Letter and A4 (the defaults).".into(),
    ]
}
