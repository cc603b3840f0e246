//! Small fixtures for tests and demos: one module, a straight line, a line
//! through one engine. All lie on y = 0 with the feeder's entry at
//! x = −140 mm and use the limits of the PARC fixture.

use super::build::{ENGINE_NIPS, HIGHWAY_NIPS, MODULE_MM, Modules, TRANSPORT_NIPS, lane, line};
use super::hyper::{ENGINE_MM, MONO_IMAGE_MS, PROCESS_SPEED_MPS};
use crate::spec::{FixtureSpec, Ink, ModuleKind, Side, default_sheet_sizes};

/// Length of the single transport module of [`one_module`], mm: the
/// Δs = 0.10 m of the paper's Fig. 5/9 example transfer.
pub const ONE_MODULE_MM: f64 = 100.0;

/// Transport modules of [`straight_line`] (our choice).
const LINE_MODULES: usize = 6;
/// Transport modules before and after the engine of [`line_with_engine`].
const ENGINE_LINE_MODULES: usize = 3;

/// Builds feeder → `parts` → output along y = 0; each part is
/// `(id, kind, length mm)`; the ports are `"{id}.out"`.
fn line_fixture(
    name: &str,
    description: &str,
    parts: Vec<(String, ModuleKind, f64)>,
) -> FixtureSpec {
    let mut m = Modules::default();
    let feeder = ModuleKind::Feeder {
        feed_interval_ms: 0.0,
        presents: Side::Front,
    };
    let l = lane(
        None,
        Some("feeder.out"),
        line((-MODULE_MM, 0.0), (0.0, 0.0)),
        TRANSPORT_NIPS,
    );
    m.push("feeder", feeder, None, vec![l]);
    let mut entry = "feeder.out".to_owned();
    let mut x = 0.0;
    for (id, kind, len) in parts {
        let exit = format!("{id}.out");
        let limits = match kind {
            ModuleKind::MarkingEngine { .. } => ENGINE_NIPS,
            _ => HIGHWAY_NIPS,
        };
        let l = lane(
            Some(&entry),
            Some(&exit),
            line((x, 0.0), (x + len, 0.0)),
            limits,
        );
        m.push(&id, kind, None, vec![l]);
        entry = exit;
        x += len;
    }
    let l = lane(
        Some(&entry),
        None,
        line((x, 0.0), (x + MODULE_MM, 0.0)),
        TRANSPORT_NIPS,
    );
    m.push(
        "output",
        ModuleKind::Output {
            capacity_sheets: 0,
            facing: None,
        },
        None,
        vec![l],
    );
    FixtureSpec {
        name: name.into(),
        description: description.into(),
        sheet_sizes: default_sheet_sizes(),
        modules: m.0,
    }
}

fn nips(from: usize, n: usize) -> Vec<(String, ModuleKind, f64)> {
    (from..from + n)
        .map(|i| (format!("nip-{i}"), ModuleKind::Nip, MODULE_MM))
        .collect()
}

/// One transport module of [`ONE_MODULE_MM`] (the paper's single-module
/// waypoint tracking, Fig. 2), between a feeder and an output so the path
/// has ends: modules `feeder`, `module`, `output`.
pub fn one_module() -> FixtureSpec {
    line_fixture(
        "one-module",
        "One 100 mm transport module between a feeder and an output (Fig. 2).",
        vec![("module".into(), ModuleKind::Nip, ONE_MODULE_MM)],
    )
}

/// A feeder, six straight 140 mm transport modules `nip-1` … `nip-6`, an
/// output.
pub fn straight_line() -> FixtureSpec {
    line_fixture(
        "straight-line",
        "A feeder, six straight transport modules, an output.",
        nips(1, LINE_MODULES),
    )
}

/// A feeder, `nip-1` … `nip-3`, one mono marking engine `engine`,
/// `nip-4` … `nip-6`, an output; the engine is the PARC fixture's.
pub fn line_with_engine() -> FixtureSpec {
    let mut parts = nips(1, ENGINE_LINE_MODULES);
    let engine = ModuleKind::MarkingEngine {
        ink: Ink::Mono,
        process_speed_mps: PROCESS_SPEED_MPS,
        image_time_ms: MONO_IMAGE_MS,
    };
    parts.push(("engine".into(), engine, ENGINE_MM));
    parts.extend(nips(ENGINE_LINE_MODULES + 1, ENGINE_LINE_MODULES));
    line_fixture(
        "line-with-engine",
        "A feeder, three transport modules, one mono marking engine, three more, an output.",
        parts,
    )
}

/// Header lines of the small fixtures' files.
pub(super) fn header(name: &str) -> Vec<String> {
    let mut h: Vec<String> = match name {
        "one-module" => vec![
            "one-module: a single transport module (the paper's Fig. 2 setting) between".into(),
            "a feeder and an output, so that the path has ends.".into(),
        ],
        "straight-line" => vec![format!(
            "straight-line: a feeder, {LINE_MODULES} straight transport modules, an output."
        )],
        _ => vec![
            format!(
                "line-with-engine: a feeder, {ENGINE_LINE_MODULES} transport modules, one mono"
            ),
            format!("marking engine, {ENGINE_LINE_MODULES} more transport modules, an output."),
        ],
    };
    h.push(String::new());
    h.push("Every number is OUR CHOICE (the same as in parc-hypermodular.ron):".into());
    h.push("- all on y = 0 mm, left to right from x = -140 mm.".into());
    h.push(format!(
        "- feeder and output lanes {MODULE_MM} mm, nips v_max {} m/s, a_max {} m/s².",
        TRANSPORT_NIPS.v_max_mps, TRANSPORT_NIPS.a_max_mps2
    ));
    let module = if name == "one-module" {
        format!("{ONE_MODULE_MM} mm (the 0.10 m module of the Fig. 5/9 example transfer)")
    } else {
        format!("{MODULE_MM} mm (a Letter sheet spans two)")
    };
    h.push(format!("- transport modules {module},"));
    h.push(format!(
        "  nips v_max {} m/s, a_max {} m/s² (the PARC highway nips).",
        HIGHWAY_NIPS.v_max_mps, HIGHWAY_NIPS.a_max_mps2
    ));
    if name == "line-with-engine" {
        h.push(format!(
            "- engine: mono, imaging path {ENGINE_MM} mm, process speed {PROCESS_SPEED_MPS} m/s,"
        ));
        h.push(format!(
            "  image time {MONO_IMAGE_MS} ms, nips v_max {} m/s, a_max {} m/s².",
            ENGINE_NIPS.v_max_mps, ENGINE_NIPS.a_max_mps2
        ));
    }
    h.push(
        "- nips: 2 per lane up to 200 mm, 3 up to 280, 4 beyond, evenly spaced (first at half a spacing)."
            .into(),
    );
    h.push(
        "- feeder interval 0 (the nips limit), output capacity 0 (unlimited); Letter and A4."
            .into(),
    );
    h
}
