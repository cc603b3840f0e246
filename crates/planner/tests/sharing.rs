//! `verify_sharing`: under the fixture's rules two sheets on the same nips
//! at once are a violation; under an imported domain's rules nips are left
//! to the domain's validator, and everything else is still checked.

mod common;

use common::{Engine, Job, Line, requests};
use planner::verify::{Sharing, verify_sharing};
use planner::{BuiltinPlanner, Planner, PlannerConfig, SheetId};
use topology::Ink;

#[test]
fn a_second_sheet_on_the_same_nips_breaks_only_the_fixtures_rules() {
    let line = Line {
        engines: vec![Engine {
            ink: Ink::Mono,
            speed: 0.5,
            image_ms: 50.0,
            len: 200.0,
        }],
        lengths: vec![170.0, 170.0],
        a_max: 10.0,
        v_max: 1.0,
        feed_interval_ms: 0.0,
        duplex: None,
        sheet_mm: 200.0,
    };
    let path = line.build();
    let job = Job {
        sheets: vec![(Ink::Mono, None)],
        start_ms: 0.0,
        spacing_ms: 0.0,
    };
    let r = requests(&[job.clone(), job], 0.2);
    let cfg = PlannerConfig::default();
    let first = BuiltinPlanner::new(&path, cfg.clone())
        .plan(&r[0])
        .expect("planned");
    // The same plan again, for the other job's sheet: same nips, same times.
    let mut second = first.clone();
    second.id = SheetId { job: 1, page: 0 };
    second.output = first.output;
    let plans = [first, second];
    let check =
        |sharing| verify_sharing(&path, &r, &plans, cfg.min_gap_m, cfg.forward_only, sharing);
    let fixture = check(Sharing::Fixture);
    let domain = check(Sharing::Domain);
    assert!(fixture.iter().any(|v| v.contains("nip")), "{fixture:?}");
    assert!(!domain.iter().any(|v| v.contains("nip")), "{domain:?}");
    // Transfers, routes and images are checked either way: the domain run
    // reports no more than the fixture run.
    assert!(
        domain.iter().all(|v| fixture.contains(v)),
        "{domain:?} ⊄ {fixture:?}"
    );
}
