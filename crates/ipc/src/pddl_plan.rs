//! A paperpath plan as a PDDL2.1 temporal plan over the domain's own
//! actions (`time: (action args) [duration]`), for a plan validator (VAL).
//!
//! Each lane a sheet crosses is one of the lane's action groups
//! ([`crate::actions`]): the one printing the image of the side up in the
//! ink it needs on an engine lane, else the one that does not print. Every
//! part of the group is written, `initialize` and the resource-release
//! parts (`X-1`, ...) included, with its parameters bound from the sheet's
//! state (`Sideup`, `Oppositeside`, the problem's `Hasimage` goals,
//! `Prevsheet`) — except a release part that nothing after it needs (the
//! last holder's release of a resource: the goal does not ask for free
//! resources), which would only stretch the makespan.
//!
//! ## Timing
//!
//! A part starts at the latest of: its planned time (the lead edge entering
//! the lane, plus the part's offset in the group), and `epsilon` after every
//! happening it depends on — the parts of its group whose link facts it
//! needs, the previous lane's arrival (`Location`), the release of each
//! resource it takes by the sheet holding it before (in planned order), the
//! previous sheet's stacking (`Prevsheet`), and the sheet's last pass through
//! the same group. PDDL2.1 requires dependent happenings to be apart
//! (VAL's default tolerance is 0.01); waiting is allowed (a sheet waits at a
//! location, or for a resource between the parts of a group), so the result
//! is a valid plan for the planned routes whatever the times. How far it
//! lags the planned times ([`PddlPlan::max_lag`]) says whether the planner's
//! schedule itself was valid: a few `epsilon` per lane if so.
//!
//! Times are computed in thousandths of a tick and printed exactly.

use crate::actions::ActionTable;
use crate::bind::{bind, choose, fail, sheets};
use crate::domain::When;
use crate::error::ImportError;
use crate::problem::parse_problem;
use crate::sexpr::eq_name;
use std::collections::HashMap;

/// Time unit of the computation: a thousandth of a tick.
const UNIT: f64 = 1000.0;

/// One lane a sheet's lead edge crosses.
#[derive(Clone, Debug, PartialEq)]
pub struct Step {
    /// Module id.
    pub module: String,
    /// Lane index within the module.
    pub lane: usize,
    /// Planned time the lead edge enters the lane, ticks.
    pub enter: f64,
    /// Whether the sheet is imaged on this lane.
    pub marks: bool,
}

/// One sheet's planned route.
#[derive(Clone, Debug, PartialEq)]
pub struct SheetRun {
    /// Job index (the problem's `Prevsheet` chains, in import order).
    pub job: usize,
    /// Position in the job.
    pub page: usize,
    /// Lanes crossed, in order.
    pub steps: Vec<Step>,
}

/// A written plan.
#[derive(Clone, Debug, PartialEq)]
pub struct PddlPlan {
    /// The plan text, one action per line.
    pub text: String,
    /// Number of actions.
    pub actions: usize,
    /// End of the last action, ticks.
    pub makespan: f64,
    /// Longest delay of a lane's entry part behind its planned time, ticks.
    pub max_lag: f64,
}

/// One action occurrence of the plan.
struct Node {
    action: usize,
    args: Vec<String>,
    earliest: i64,
    duration: i64,
    after: Vec<(usize, When)>,
    start: i64,
}

impl Node {
    fn at(&self, w: When) -> i64 {
        match w {
            When::End => self.start + self.duration,
            _ => self.start,
        }
    }
}

fn units(ticks: f64) -> i64 {
    (ticks * UNIT).round() as i64
}

/// Writes the plan of `runs` (planned sheets, in planning order) over the
/// actions of `table`'s domain for the problem text `problem_src`, with
/// dependent happenings `epsilon` ticks apart (more than VAL's tolerance).
pub fn write_plan(
    table: &ActionTable,
    problem_src: &str,
    runs: &[SheetRun],
    epsilon: f64,
) -> Result<PddlPlan, ImportError> {
    let problem = parse_problem(problem_src)?;
    let s = sheets(&problem)?;
    let eps = units(epsilon).max(1);
    let init = table
        .domain
        .actions
        .iter()
        .position(|a| eq_name(&a.name, "initialize") && a.parameters.is_empty());
    let floor = if init.is_some() { eps } else { 0 };
    let mut nodes: Vec<Node> = Vec::new();
    let mut entries: Vec<usize> = Vec::new();
    // Per sheet: where it reaches each location (node, when), for Prevsheet.
    let mut reached: HashMap<String, Vec<(String, usize, When)>> = HashMap::new();
    // (resource, planned take, take node, release node and when).
    let mut holds: Vec<(String, i64, usize, usize, When)> = Vec::new();
    let mut waits: Vec<(usize, String, String)> = Vec::new();
    for run in runs {
        let sheet = s
            .names
            .get(run.job)
            .and_then(|j| j.get(run.page))
            .ok_or_else(|| {
                fail(format!(
                    "no sheet {} of job {} in the problem",
                    run.page, run.job
                ))
            })?
            .clone();
        let mut side = String::new();
        let mut arrival: Option<(usize, When)> = None;
        let mut passes: HashMap<String, Vec<usize>> = HashMap::new();
        for step in &run.steps {
            let lane = table.lane(&step.module, step.lane).ok_or_else(|| {
                fail(format!(
                    "lane {} of `{}` is no lane of the domain",
                    step.lane, step.module
                ))
            })?;
            let g = choose(&lane.groups, step, &sheet, &side, &s)?;
            let base = nodes.len();
            let turned = if g.flips {
                s.opposite(&side)
            } else {
                side.clone()
            };
            for p in &g.parts {
                let a = table.action(p);
                let up = match g.flip_at {
                    Some(t) if p.offset > t => &turned,
                    _ => &side,
                };
                let mut after: Vec<(usize, When)> =
                    p.after.iter().map(|&(i, w)| (base + i, w)).collect();
                nodes.push(Node {
                    action: p.action,
                    args: bind(a, &sheet, up, &s)?,
                    earliest: (units(step.enter) + units(p.offset)).max(floor),
                    duration: units(a.duration),
                    after: std::mem::take(&mut after),
                    start: 0,
                });
            }
            let entry = base + g.entry;
            entries.push(entry);
            nodes[entry].after.extend(arrival);
            if let Some(before) = passes.get(&g.name) {
                let ends = before.iter().map(|&n| (n, When::End));
                nodes[entry].after.extend(ends.collect::<Vec<_>>());
            }
            passes.insert(g.name.clone(), (base..nodes.len()).collect());
            for h in &g.holds {
                let take = base + h.take;
                holds.push((
                    h.resource.to_ascii_lowercase(),
                    nodes[take].earliest,
                    take,
                    base + h.release.0,
                    h.release.1,
                ));
            }
            if let Some((p, loc)) = &g.after_previous {
                let prev = s.prev.get(&sheet).cloned().unwrap_or_default();
                waits.push((base + p, prev, loc.clone()));
            }
            let exit = (base + g.exit.0, g.exit.1);
            reached
                .entry(sheet.to_ascii_lowercase())
                .or_default()
                .push((g.exit_location.clone(), exit.0, exit.1));
            arrival = Some(exit);
            if let Some(up) = &g.sets_side {
                side = up.clone();
            } else if g.flips {
                side = s.opposite(&side);
            }
        }
    }
    // Each resource passes from holder to holder in planned order.
    holds.sort_by_key(|h| (h.0.clone(), h.1, h.2));
    for w in holds.windows(2) {
        if w[0].0 == w[1].0 {
            nodes[w[1].2].after.push((w[0].3, w[0].4));
        }
    }
    // Stacking waits for the previous sheet (none for the dummy sheet).
    for (n, prev, loc) in waits {
        let put = reached.get(&prev.to_ascii_lowercase()).and_then(|r| {
            r.iter()
                .find(|(l, _, _)| eq_name(l, &loc))
                .map(|&(_, m, w)| (m, w))
        });
        let planned = s.names.iter().flatten().any(|x| eq_name(x, &prev));
        match put {
            Some(dep) => nodes[n].after.push(dep),
            None if planned => {
                return Err(fail(format!("previous sheet `{prev}` has no plan")));
            }
            None => {}
        }
    }
    relax(&mut nodes, eps)?;
    let skip = idle_releases(table, &nodes, &holds);
    Ok(render(table, init, &nodes, &entries, &skip))
}

/// Release parts no later happening needs: every resource they release is
/// taken by no later holder, nothing waits for them, and their only
/// positive effects make resources `Available` (the goal asks for sheets
/// stacked and imaged, not for resources free). Left out of the plan, they
/// do not stretch its makespan past the last sheet's stacking.
fn idle_releases(
    table: &ActionTable,
    nodes: &[Node],
    holds: &[(String, i64, usize, usize, When)],
) -> Vec<bool> {
    let mut needed = vec![false; nodes.len()];
    for n in nodes {
        for &(m, _) in &n.after {
            needed[m] = true;
        }
    }
    // `holds` is sorted by resource, then planned take: a release is idle
    // only if it ends the last hold of every resource it releases.
    let mut last_of: HashMap<usize, bool> = HashMap::new();
    for (k, h) in holds.iter().enumerate() {
        let last = holds.get(k + 1).is_none_or(|next| next.0 != h.0);
        let e = last_of.entry(h.3).or_insert(true);
        *e = *e && last;
    }
    let pure = |n: &Node| {
        table.domain.actions[n.action]
            .effects
            .iter()
            .all(|(_, l)| !l.positive || eq_name(&l.predicate, "Available"))
    };
    (0..nodes.len())
        .map(|k| last_of.get(&k) == Some(&true) && !needed[k] && pure(&nodes[k]))
        .collect()
}

/// Starts every node at its earliest time after its dependencies, sweeping
/// in planned order until nothing moves (the dependencies form no cycle:
/// each points to an earlier planned happening or to a resource's previous
/// holder).
fn relax(nodes: &mut [Node], eps: i64) -> Result<(), ImportError> {
    let mut order: Vec<usize> = (0..nodes.len()).collect();
    order.sort_by_key(|&n| (nodes[n].earliest, n));
    for n in nodes.iter_mut() {
        n.start = n.earliest;
    }
    for _ in 0..=nodes.len() {
        let mut moved = false;
        for &n in &order {
            let t = nodes[n]
                .after
                .iter()
                .map(|&(m, w)| nodes[m].at(w) + eps)
                .fold(nodes[n].earliest, i64::max);
            if t > nodes[n].start {
                nodes[n].start = t;
                moved = true;
            }
        }
        if !moved {
            return Ok(());
        }
    }
    Err(fail(
        "the plan's actions wait for each other in a cycle".into(),
    ))
}

fn time(t: i64) -> String {
    format!("{}.{:03}", t / 1000, t % 1000)
}

fn render(
    table: &ActionTable,
    init: Option<usize>,
    nodes: &[Node],
    entries: &[usize],
    skip: &[bool],
) -> PddlPlan {
    let mut lines: Vec<(i64, usize, String)> = Vec::new();
    if let Some(i) = init {
        let d = units(table.domain.actions[i].duration);
        lines.push((
            0,
            0,
            format!("0.000: ({}) [{}]", table.domain.actions[i].name, time(d)),
        ));
    }
    for (k, n) in nodes.iter().enumerate().filter(|&(k, _)| !skip[k]) {
        let a = &table.domain.actions[n.action];
        let call = std::iter::once(a.name.as_str())
            .chain(n.args.iter().map(String::as_str))
            .collect::<Vec<_>>()
            .join(" ");
        let line = format!("{}: ({call}) [{}]", time(n.start), time(n.duration));
        lines.push((n.start, k + 1, line));
    }
    lines.sort_by_key(|l| (l.0, l.1));
    let end = nodes
        .iter()
        .zip(skip)
        .filter(|&(_, &s)| !s)
        .map(|(n, _)| n.at(When::End))
        .chain(init.map(|i| units(table.domain.actions[i].duration)))
        .max()
        .unwrap_or(0);
    let lag = entries
        .iter()
        .map(|&e| nodes[e].start - nodes[e].earliest)
        .max()
        .unwrap_or(0);
    let mut text = String::new();
    for (_, _, l) in &lines {
        text.push_str(l);
        text.push('\n');
    }
    PddlPlan {
        text,
        actions: lines.len(),
        makespan: end as f64 / UNIT,
        max_lag: lag as f64 / UNIT,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::actions::action_table;
    use crate::testdata::{TINY_DOMAIN, TINY_PROBLEM};

    /// Feed, Split to the engine, Eng (imaging), Join, Out: planned from `t0`.
    fn run(job: usize, page: usize, t0: f64, marks: bool) -> SheetRun {
        let lanes = [
            ("Feed", 80.0),
            ("Split", 200.0),
            ("Eng", 3000.0),
            ("Join", 100.0),
            ("Out", 800.0),
        ];
        let mut at = t0;
        let steps = lanes
            .iter()
            .map(|&(module, d)| {
                let s = Step {
                    module: module.into(),
                    lane: 0,
                    enter: at,
                    marks: marks && module == "Eng",
                };
                at += d;
                s
            })
            .collect();
        SheetRun { job, page, steps }
    }

    /// `(start, action with arguments)` of every line.
    fn lines(text: &str) -> Vec<(f64, String)> {
        text.lines()
            .map(|l| {
                let (t, rest) = l.split_once(": (").unwrap();
                let call = rest.split_once(')').unwrap().0;
                (t.parse().unwrap(), call.to_string())
            })
            .collect()
    }

    fn start(all: &[(f64, String)], call: &str) -> f64 {
        all.iter()
            .find(|(_, c)| c == call)
            .unwrap_or_else(|| panic!("no {call}"))
            .0
    }

    #[test]
    fn every_part_is_written_bound_and_apart() {
        let t = action_table(TINY_DOMAIN).unwrap();
        // s1 (black front) at 0, s2 (colour front) 50 ticks later: the drum
        // (held 500 ticks) makes s2 wait at the engine's entry.
        let runs = [run(0, 0, 0.0, true), run(0, 1, 50.0, true)];
        let plan = write_plan(&t, TINY_PROBLEM, &runs, 0.02).unwrap();
        let all = lines(&plan.text);
        assert_eq!(all[0], (0.0, "initialize".to_string()));
        // Seven parts per sheet, but the last sheet's releases of the feed
        // and the drum free them for nobody: left out.
        assert_eq!(plan.actions, 1 + 2 * 7 - 2, "{}", plan.text);
        let calls: Vec<&str> = all.iter().map(|(_, c)| c.as_str()).collect();
        assert!(
            calls.contains(&"Feed-Feed-Letter-1 s1")
                && calls.contains(&"Eng-SimplexMono-Letter-1 s1")
        );
        assert!(
            !calls.contains(&"Feed-Feed-Letter-1 s2")
                && !calls.contains(&"Eng-Simplex-Letter-1 s2")
        );
        assert_eq!(
            start(&all, "Feed-Feed-Letter-0 s1"),
            0.02,
            "after initialize"
        );
        assert_eq!(
            start(&all, "Feed-Feed-Letter-1 s1"),
            0.04,
            "after its Hasallrsrcs"
        );
        let mono = start(&all, "Eng-SimplexMono-Letter-0 s1 Front i1");
        assert_eq!(
            mono, 280.06,
            "Feed ends at 80.02, Split starts at 80.04 and ends 200 later"
        );
        let colour = start(&all, "Eng-Simplex-Letter-0 s2 Front i3");
        assert!(
            (colour - (mono + 0.02 + 500.0 + 0.02)).abs() < 1e-9,
            "{colour}: after s1 frees the drum"
        );
        let stack1 = start(&all, "Out-Stack-Letter s1 dummy");
        let stack2 = start(&all, "Out-Stack-Letter s2 s1");
        assert!(stack2 >= stack1 + 800.02 - 1e-9, "s2 is stacked after s1");
        assert!(
            (plan.max_lag - (stack2 - 3430.0)).abs() < 1e-9,
            "{}",
            plan.max_lag
        );
        assert!((plan.makespan - (stack2 + 800.0)).abs() < 1e-9);
    }

    #[test]
    fn what_pddl_cannot_say_is_an_error() {
        let t = action_table(TINY_DOMAIN).unwrap();
        let err = write_plan(&t, TINY_PROBLEM, &[run(0, 0, 0.0, false)], 0.02).unwrap_err();
        assert!(err.message.contains("without being imaged"), "{err}");
        // s4 has no `Prevsheet`: it can never be stacked.
        let err = write_plan(&t, TINY_PROBLEM, &[run(1, 0, 0.0, true)], 0.02).unwrap_err();
        assert!(err.message.contains("?prevsheet"), "{err}");
        let err = write_plan(&t, TINY_PROBLEM, &[run(0, 7, 0.0, true)], 0.02).unwrap_err();
        assert!(err.message.contains("no sheet 7"), "{err}");
    }
}
