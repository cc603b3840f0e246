//! `paperpath plan --svg`: a chart of the plan, to see where time goes.
//!
//! Top: a Gantt chart of the scarce modules (feeders, marking engines,
//! inverters, outputs), one row each, a bar per sheet from its lead edge's
//! entry to its trail edge's exit (the verifier's closed-loop measurement,
//! [`planner::verify::stays`]), coloured by job; a duplex sheet crosses an
//! engine twice. Bars overlap where a module holds two sheets at once
//! (an output: the next lead arrives before the last trail leaves). Idle
//! stretches in the row that sets the bound are the throughput lost.
//! Bottom: sheets delivered against time, with the bound's slope from the
//! first delivery for comparison.

use crate::cmd_plan::Outcome;
use plot::{Area, Bounds, Color, Dash, Figure, LegendPos, Panel, Series, Stroke};
use scenario::LoadedScenario;
use topology::ModuleKind;

/// Job colours, in job order (cycled).
const PALETTE: [Color; 6] = [
    Color::BLUE,
    Color::ORANGE,
    Color::GREEN,
    Color::RED,
    Color::PURPLE,
    Color::CYAN,
];

/// Half the height of a bar, in rows.
const HALF_BAR: f64 = 0.35;

/// The chart of `outcome`, as an SVG document.
pub fn svg(s: &LoadedScenario, outcome: &Outcome, bound_ppm: f64) -> String {
    let path = &s.fixture.paper_path;
    let plans = outcome.planned();
    let stays = planner::verify::stays(
        path,
        &outcome.requests,
        &plans,
        s.scenario.planner.forward_only,
    );
    let rows = rows(path);
    let n = rows.len() as f64;
    // Row k (top first) at y = n − k.
    let y_of = |m: usize| rows.iter().position(|&r| r == m).map(|k| n - k as f64);
    let mut gantt = Panel::new("module")
        .y_bounds(Bounds::Fixed(0.4, n + 0.6))
        .y_categories(
            rows.iter()
                .enumerate()
                .map(|(k, &m)| (n - k as f64, path.modules[m].id.clone()))
                .collect(),
        )
        .legend(LegendPos::Outside)
        .weight((n / 6.0).max(1.0));
    let mut labelled = vec![false; s.scenario.jobs.len()];
    for stay in &stays {
        let Some(y) = y_of(stay.module) else { continue };
        let job = stay.sheet.job;
        let color = PALETTE[job % PALETTE.len()];
        let (a, b) = (stay.enter_s, stay.leave_s.max(stay.enter_s));
        let mut bar = Area::new([
            (a, y - HALF_BAR),
            (b, y - HALF_BAR),
            (b, y + HALF_BAR),
            (a, y + HALF_BAR),
        ])
        .fill(Some(color), 0.55)
        .outline(Some(Stroke::new(color, 0.6)));
        if let Some(seen) = labelled.get_mut(job)
            && !*seen
        {
            *seen = true;
            bar = bar.label(s.scenario.jobs[job].id.clone());
        }
        gantt = gantt.area(bar);
    }
    let t_end = stays.iter().map(|s| s.leave_s).fold(0.0, f64::max);
    let title = format!(
        "{}: {} sheets on {}",
        s.scenario.name,
        plans.len(),
        s.fixture.origin
    );
    Figure::new("time (s)")
        .title(title)
        .x_bounds(Bounds::Fixed(0.0, t_end.max(1e-3)))
        .size((t_end * 40.0).clamp(900.0, 4000.0), 150.0)
        .panel(gantt)
        .panel(delivered(&plans, bound_ppm))
        .to_svg()
}

/// The modules charted, top first: feeders, engines, inverters, outputs.
fn rows(path: &topology::PaperPath) -> Vec<usize> {
    let rank = |k: &ModuleKind| match k {
        ModuleKind::Feeder { .. } => Some(0),
        ModuleKind::MarkingEngine { .. } => Some(1),
        ModuleKind::Inverter { .. } => Some(2),
        ModuleKind::Output { .. } => Some(3),
        _ => None,
    };
    let mut rows: Vec<(u8, usize)> = path
        .modules
        .iter()
        .enumerate()
        .filter_map(|(i, m)| rank(&m.kind).map(|r| (r, i)))
        .collect();
    rows.sort_unstable();
    rows.into_iter().map(|(_, i)| i).collect()
}

/// Sheets delivered (lead edge in a tray) against time, and the bound.
fn delivered(plans: &[planner::SheetPlan], bound_ppm: f64) -> Panel {
    let mut done: Vec<f64> = plans.iter().map(|p| p.done_ns as f64 * 1e-9).collect();
    done.sort_by(f64::total_cmp);
    let steps = std::iter::once((0.0, 0.0))
        .chain(done.iter().enumerate().map(|(k, &t)| (t, (k + 1) as f64)));
    let mut panel = Panel::new("sheets delivered")
        .series(Series::steps(steps).color(Color::BLACK).label("plan"))
        .legend(LegendPos::Outside);
    if let Some(&first) = done.first()
        && bound_ppm.is_finite()
        && bound_ppm > 0.0
    {
        // From the first delivery at the bound's rate, up to the plan's count.
        let rate = bound_ppm / 60.0;
        let t_full = first + (done.len() as f64 - 1.0) / rate;
        panel = panel.series(
            Series::new([(first, 1.0), (t_full, done.len() as f64)])
                .color(Color::GREY)
                .dash(Dash::Dashed)
                .label(format!("bound {bound_ppm:.1} sheets/min")),
        );
    }
    panel
}

/// Steady-state load of each charted module against its capacity, busiest
/// first: over the visits of the sheets of the middle 80 % of tray arrivals
/// (the sheets `throughput_ppm` counts), the mean capacity a visit uses
/// ([`busy_s`], as the throughput bound counts it) times the visits per
/// second: visits per such sheet times their rate at the tray (from the
/// first's arrival to the last's), so that a module every sheet crosses
/// once is as busy as the throughput's share of what it can take, in
/// whatever order the sheets' routes reach it (on a cycle whose slots take
/// different routes, timing the visits' own first and last entries was off
/// by 4 %). 1.0 is a module taking sheets as fast as it can: it sets the
/// pace. Modules with fewer than two such visits are left out.
pub fn utilization(
    s: &LoadedScenario,
    requests: &[planner::SheetRequest],
    plans: &[planner::SheetPlan],
    stays: &[planner::verify::Stay],
) -> Vec<(String, f64)> {
    let path = &s.fixture.paper_path;
    let mut done: Vec<(u64, planner::SheetId)> = plans.iter().map(|p| (p.done_ns, p.id)).collect();
    done.sort_unstable();
    let n = done.len();
    let (a, b) = if n >= 10 {
        (n / 10, n - 1 - n / 10)
    } else {
        (0, n.saturating_sub(1))
    };
    let window = done.get(a..=b).unwrap_or(&[]);
    let (first, last) = (window.first().map(|d| d.0), window.last().map(|d| d.0));
    let tray_span_s = last
        .zip(first)
        .map_or(0.0, |(l, f)| l.saturating_sub(f) as f64 * 1e-9);
    let tray_rate = window.len().saturating_sub(1) as f64 / tray_span_s;
    let steady: std::collections::HashSet<planner::SheetId> = done
        .get(a..=b)
        .unwrap_or(&[])
        .iter()
        .map(|&(_, id)| id)
        .collect();
    let length: std::collections::HashMap<planner::SheetId, f64> =
        requests.iter().map(|r| (r.id, r.length_m)).collect();
    let gap_m = s.scenario.planner.min_gap_mm * 1e-3;
    let mut out: Vec<(String, f64)> = rows(path)
        .into_iter()
        .filter_map(|m| {
            // Sorted by module: this module's stays are one run of them.
            let (lo, hi) = (
                stays.partition_point(|st| st.module < m),
                stays.partition_point(|st| st.module <= m),
            );
            let visits: Vec<f64> = stays[lo..hi]
                .iter()
                .filter(|st| steady.contains(&st.sheet))
                .map(|st| {
                    let sheet_m = length.get(&st.sheet).copied().unwrap_or(0.0);
                    busy_s(path, m, st, sheet_m, gap_m)
                })
                .collect();
            let k = visits.len();
            (k >= 2 && tray_rate.is_finite() && tray_rate > 0.0).then(|| {
                let used: f64 = visits.iter().sum();
                let per_sheet = used / window.len() as f64;
                (path.modules[m].id.clone(), per_sheet * tray_rate)
            })
        })
        .collect();
    out.sort_by(|x, y| y.1.total_cmp(&x.1).then_with(|| x.0.cmp(&y.0)));
    out
}

/// Capacity one visit uses, s, as the throughput bound counts it: an
/// engine's image time or its process time for a sheet and gap, whichever
/// is longer; an inverter's stay plus the gap (it reverses one sheet at a
/// time); a feeder's or output's pitch (sheet plus gap at its lane's speed),
/// or its feed interval or lane spacing if longer.
fn busy_s(
    path: &topology::PaperPath,
    m: usize,
    stay: &planner::verify::Stay,
    sheet_m: f64,
    gap_m: f64,
) -> f64 {
    let v = lane_speed(path, m);
    let pitch = (sheet_m + gap_m) / v;
    let spacing = path.modules[m]
        .lanes
        .iter()
        .filter_map(|&l| path.lanes[l].min_spacing_ns)
        .max()
        .map_or(0.0, |ns| ns as f64 * 1e-9);
    match path.modules[m].kind {
        ModuleKind::MarkingEngine {
            image_time_ms,
            process_speed_mps,
            ..
        } => (image_time_ms * 1e-3).max((sheet_m + gap_m) / process_speed_mps),
        ModuleKind::Inverter { .. } => (stay.leave_s - stay.enter_s).max(0.0) + gap_m / v,
        ModuleKind::Feeder {
            feed_interval_ms, ..
        } => pitch.max(feed_interval_ms * 1e-3).max(spacing),
        _ => pitch.max(spacing),
    }
}

/// The slowest nominal speed of a module's lanes, m/s.
fn lane_speed(path: &topology::PaperPath, m: usize) -> f64 {
    path.modules[m]
        .lanes
        .iter()
        .map(|&l| path.nominal_speed(l))
        .fold(1e3, f64::min)
}
