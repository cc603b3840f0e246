//! The grid of a cycle started mid-job: anchored past the sheets in flight,
//! every sheet of the job from the cycle's first page on is planned exactly
//! on it (none pushed off, which would drag the rest off in page order).

use crate::builtin::{BuiltinPlanner, plan_stream};
use crate::request::{PlannerConfig, SheetId, SheetRequest};
use topology::{Ink, Mark, PaperPath, Side};

fn job(j: usize, n: usize, start_ms: u64, marks: &[Mark]) -> Vec<SheetRequest> {
    (0..n)
        .map(|page| SheetRequest {
            id: SheetId { job: j, page },
            marks: marks.to_vec(),
            feeder: None,
            output: None,
            release_ns: (start_ms + 100 * page as u64) * 1_000_000,
            length_m: 0.2794,
            job_sheets: n,
        })
        .collect()
}

#[test]
fn a_cycle_started_mid_job_keeps_every_later_sheet_on_its_grid() {
    let spec = topology::parc::builtin("parc-hypermodular").expect("built-in fixture");
    let path = PaperPath::build(&spec).expect("valid fixture");
    let mark = |side, ink| Mark { side, ink };
    let duplex = [mark(Side::Front, Ink::Mono), mark(Side::Back, Ink::Mono)];
    let mut reqs = job(0, 48, 0, &duplex);
    reqs.extend(job(1, 8, 200, &[mark(Side::Front, Ink::Colour)]));
    let mut planner = BuiltinPlanner::new(&path, PlannerConfig::default());
    for r in plan_stream(&mut planner, &reqs) {
        r.expect("every sheet planned");
    }
    let cycle = planner.cycles.get(&0).expect("job 0 goes on a cycle");
    assert!(cycle.start > 0, "job 1 overlaps job 0's start");
    let on_cycle: Vec<_> = planner
        .committed
        .iter()
        .filter(|(r, _, _)| r.id.job == 0 && r.id.page >= cycle.start)
        .collect();
    assert_eq!(on_cycle.len(), 48 - cycle.start);
    for (r, plan, _) in on_cycle {
        let grid = cycle.grid(r.id.page).expect("anchored grid");
        assert_eq!(plan.feed_ns, grid[0], "page {} fed off its grid", r.id.page);
    }
}
