//! Jobs whose kinds repeat only up to their inks (a page that is mono in
//! one block and colour in the next: a pattern of 16, which places no
//! cycle) go on a cycle of the covering pattern of 8, each slot with the
//! most capable ink of its pages: a colour engine prints the mono pages
//! with the same holds. Verified by the independent checker, which also
//! checks that every sheet gets exactly the images it asked for.

mod common;

use common::{Job, MIXED, plan_every, requests, steady_ppm};
use planner::verify::verify;
use planner::{BuiltinPlanner, PlannerConfig, SheetPlan, throughput_bound};
use topology::{Ink, PaperPath};

/// The mixed job's pattern with its seventh sheet colour in every other
/// block of 8 (mono in the others).
fn pattern16(n: usize) -> Vec<(Ink, Option<Ink>)> {
    (0..n)
        .map(|i| match (i / 8 % 2, i % 8) {
            (1, 6) => (Ink::Colour, None),
            (_, k) => MIXED[k],
        })
        .collect()
}

#[test]
fn a_job_whose_inks_change_every_other_block_runs_on_an_8_sheet_cycle() {
    let spec = topology::parc::builtin("parc-hypermodular").expect("built-in fixture");
    let path = PaperPath::build(&spec).expect("valid fixture");
    let job = Job {
        sheets: pattern16(96),
        start_ms: 0.0,
        spacing_ms: 100.0,
    };
    let reqs = requests(&[job], 0.2794);
    let cfg = PlannerConfig::default();
    let mut planner = BuiltinPlanner::new(&path, cfg.clone());
    let plans: Vec<SheetPlan> = plan_every(&mut planner, &reqs);
    let findings = verify(&path, &reqs, &plans, cfg.min_gap_m, cfg.forward_only);
    assert!(findings.is_empty(), "{findings:?}");
    let cycles = planner.cycles();
    assert_eq!(cycles.len(), 1, "{cycles:?}");
    assert_eq!(cycles[0].1, 8, "an 8-sheet cycle: {cycles:?}");
    // Each plan prints its own sheet's inks (mono pages stay mono on the
    // slot chosen for colour).
    for (p, r) in plans.iter().zip(&reqs) {
        assert_eq!(p.id, r.id);
        let mut got = p.marks.clone();
        let mut want = r.marks.clone();
        got.sort_by_key(|m| (m.side as u8, m.ink));
        want.sort_by_key(|m| (m.side as u8, m.ink));
        assert_eq!(got, want, "page {}", r.id.page);
    }
    let mono_on_colour = plans
        .iter()
        .filter(|p| p.id.page % 16 == 6)
        .filter(|p| {
            p.engines
                .iter()
                .any(|&e| path.modules[e].id == "engine-1" || path.modules[e].id == "engine-4")
        })
        .count();
    assert!(
        mono_on_colour > 0,
        "the mono pages of the colour slot print on colour engines"
    );
    let bound = throughput_bound(&path, &reqs, cfg.min_gap_m, &cfg.avoid).sheets_per_min;
    let ppm = steady_ppm(&plans);
    // Sheet by sheet (no cycle) this job runs at 49 % of the bound; on 96
    // sheets its cycle gives 81 %.
    assert!(
        ppm >= 0.78 * bound,
        "{ppm:.1} ppm against a bound of {bound:.1}"
    );
}
