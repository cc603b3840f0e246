//! The adapter against the example planner and against scripted children
//! that break the protocol in every way the adapter must catch.

use super::*;
use std::path::Path;

fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

fn scenario(name: &str) -> LoadedScenario {
    scenario::load_scenario(&root().join("scenarios").join(name), &[]).unwrap()
}

fn python() -> bool {
    let ok = std::process::Command::new("python3")
        .arg("--version")
        .output()
        .is_ok_and(|o| o.status.success());
    if !ok {
        eprintln!("skipped: python3 is not installed");
    }
    ok
}

fn example() -> String {
    format!(
        "python3 '{}'",
        root().join("scenarios/example_planner.py").display()
    )
}

const SHORT: Duration = Duration::from_millis(300);

#[test]
fn example_planner_plans_the_tutorial() {
    if !python() {
        return;
    }
    let s = scenario("line-simplex.ron");
    let o = plan_external_with(&s, &example(), TIMEOUT).unwrap();
    assert_eq!(o.plans.len(), 10);
    let plans: Vec<&SheetPlan> = o.plans.iter().map(|p| p.as_ref().unwrap()).collect();
    for w in plans.windows(2) {
        assert!(w[1].feed_ns > w[0].done_ns, "fed before the previous left");
    }
    // The route the built-in planner would take.
    let path = &s.fixture.paper_path;
    let mut builtin = planner::BuiltinPlanner::new(path, crate::jobs::config(&s));
    let first = builtin.plan(&o.requests[0]).unwrap();
    assert_eq!(plans[0].route, first.route);
    assert_eq!(plans[0].waypoints, first.waypoints);
}

#[test]
fn example_planner_serves_the_mixed_parc_scenario() {
    if !python() {
        return;
    }
    let s = scenario("default.ron");
    let o = plan_external_with(&s, &example(), TIMEOUT).unwrap();
    assert!(o.plans.iter().all(Result::is_ok));
    let duplex = o
        .plans
        .iter()
        .flatten()
        .filter(|p| p.marks.len() == 2)
        .count();
    assert!(duplex > 40, "{duplex} duplex sheets");
}

#[test]
fn replan_routes_around_a_failed_module_and_withdraws_the_rest() {
    if !python() {
        return;
    }
    let s = scenario("default.ron");
    let path = &s.fixture.paper_path;
    let requests = crate::jobs::requests(&s);
    let mut ext = ExternalPlanner::start(
        path,
        crate::jobs::config(&s),
        &example(),
        vec![],
        8,
        TIMEOUT,
    )
    .unwrap();
    let plans: Vec<SheetPlan> = requests[..8].iter().map(|r| ext.plan(r).unwrap()).collect();
    // Fail a transport module the third sheet crosses (one with a way
    // around it), before that sheet is fed; the first two have left by then.
    let now = plans[2].feed_ns - 1;
    let failed = bypassable(path, &plans[2], &requests[2]);
    let report = ext.replan(now, &[failed]);
    let used =
        |p: &SheetPlan, m: ModuleIx| p.route.lanes.iter().any(|&l| path.lanes[l].module == m);
    assert_eq!(report.replanned.len(), 6, "{:?}", report.unserved);
    for p in &report.replanned {
        assert!(!used(p, failed), "sheet {:?} still crosses it", p.id);
        assert!(p.feed_ns >= now);
    }
    assert_eq!(ext.plans().count(), 2 + report.replanned.len());
    assert!(ext.fault().is_none());
    ext.finish();
}

/// A transport module on `p`'s route that sheets like `r` can go around.
fn bypassable(path: &PaperPath, p: &SheetPlan, r: &SheetRequest) -> ModuleIx {
    p.route
        .lanes
        .iter()
        .map(|&l| path.lanes[l].module)
        .filter(|&m| matches!(path.modules[m].kind, ModuleKind::Nip))
        .find(|&m| {
            let around = topology::RouteRequest {
                marks: r.marks.clone(),
                avoid: vec![m],
                ..Default::default()
            };
            path.fastest_route(&around).is_some()
        })
        .expect("a transport module with a way around it")
}

#[test]
fn modules_failed_from_the_start_are_avoided() {
    if !python() {
        return;
    }
    let mut s = scenario("default.ron");
    let first = plan_external_with(&s, &example(), TIMEOUT).unwrap();
    let p = first.plans[0].as_ref().unwrap();
    let path = &s.fixture.paper_path;
    let failed = bypassable(path, p, &first.requests[0]);
    s.scenario.disturbances.failed_modules = vec![path.modules[failed].id.clone()];
    let o = plan_external_with(&s, &example(), TIMEOUT).unwrap();
    assert!(o.plans.iter().filter(|p| p.is_ok()).count() > 40);
    for p in o.plans.iter().flatten() {
        assert!(
            !p.route
                .lanes
                .iter()
                .any(|&l| path.lanes[l].module == failed)
        );
    }
}

/// A planner answering hello, then the given lines, one per request.
#[cfg(unix)]
fn scripted(answers: &[&str]) -> String {
    let mut script = String::from("read l; echo '{\"type\":\"ready\",\"protocol\":1}'");
    for a in answers {
        script.push_str(&format!("; read l; echo '{a}'"));
    }
    script.push_str("; read l; read l; read l");
    script
}

#[cfg(unix)]
fn failure(command: &str) -> String {
    failure_on(&scenario("line-simplex.ron"), command)
}

fn failure_on(s: &LoadedScenario, command: &str) -> String {
    match plan_external_with(s, command, SHORT) {
        Ok(_) => panic!("`{command}` succeeded"),
        Err(e) => e,
    }
}

#[cfg(unix)]
#[test]
fn a_child_that_exits_or_stalls_is_an_error() {
    let e = failure("exit 3");
    assert!(
        e.contains("exited with status 3 before answering hello"),
        "{e}"
    );
    let e = failure("read l; sleep 5");
    assert!(e.contains("no answer to hello within 0.3 s"), "{e}");
    let e = failure("sleep 5");
    assert!(e.contains("no answer to hello"), "{e}");
    let e = failure(&scripted(&[]));
    assert!(e.contains("plan of sheet 0.0"), "{e}");
}

#[cfg(unix)]
#[test]
fn malformed_answers_are_errors() {
    let cases = [
        ("read l; echo 'hello there'", "answer to hello is not JSON"),
        ("read l; echo '[1]'", "not a JSON object"),
        (
            "read l; echo '{\"type\":\"ready\",\"protocol\":2}'",
            "protocol 2",
        ),
        ("read l; echo '{\"type\":\"plan\"}'", "expected ready"),
        (
            "read l; echo '{\"type\":\"error\",\"message\":\"no licence\"}'",
            "reported an error in answer to hello: no licence",
        ),
    ];
    for (command, wanted) in cases {
        let e = failure(command);
        assert!(e.contains(wanted), "{command}: {e}");
    }
}

#[cfg(unix)]
#[test]
fn answers_that_are_not_real_plans_are_errors() {
    let ok = "\"lanes\":[0,1,2,3,4,5,6,7,8]";
    let cases = [
        (
            format!("{{\"type\":\"plan\",{ok}}}"),
            "missing field `feed_s`",
        ),
        (
            format!("{{\"type\":\"plan\",{ok},\"feed_s\":0,\"feed_ms\":1}}"),
            "unknown field `feed_ms`",
        ),
        (
            "{\"type\":\"plan\",\"lanes\":[0,1,2,3,4,5,6,8],\"feed_s\":0}".into(),
            "does not start where lane 6",
        ),
        (
            "{\"type\":\"plan\",\"lanes\":[0,1,2,3],\"feed_s\":0}".into(),
            "not in the tray",
        ),
        (
            "{\"type\":\"plan\",\"lanes\":[0,99],\"feed_s\":0}".into(),
            "lane 99 does not exist",
        ),
        (
            format!("{{\"type\":\"plan\",{ok},\"feed_s\":-1}}"),
            "not a time",
        ),
        (
            format!("{{\"type\":\"plan\",{ok},\"feed_s\":0,\"job\":4}}"),
            "about job 4",
        ),
        (
            format!("{{\"type\":\"plan\",{ok},\"feed_s\":0,\"engines\":[\"nip-1\"]}}"),
            "not a marking engine",
        ),
        (
            "{\"type\":\"plan\",\"modules\":[\"feeder\",\"output\"],\"feed_s\":0}".into(),
            "no chain of lanes",
        ),
        (
            format!("{{\"type\":\"plan\",{ok},\"feed_s\":18446744070}}"),
            "not a time in [0, 1e9] s",
        ),
        (
            format!(
                "{{\"type\":\"plan\",\"modules\":[{}],\"feed_s\":0}}",
                vec!["\"feeder\""; 100].join(",")
            ),
            "the route lists 100 modules",
        ),
        (
            "{\"type\":\"ready\",\"protocol\":1}".into(),
            "expected plan or no_route",
        ),
    ];
    for (answer, wanted) in cases {
        let e = failure(&scripted(&[&answer]));
        assert!(e.contains(wanted), "{answer}: {e}");
    }
}

#[cfg(unix)]
#[test]
fn conflicting_feed_times_fail_verification() {
    // Sheet 0.2 is released at 2 s; then all at 1 s, all fed at 1 s.
    let route = "\"modules\":[\"feeder\",\"nip-1\",\"nip-2\",\"nip-3\",\"engine\",\"nip-4\",\"nip-5\",\"nip-6\",\"output\"]";
    let a = format!("{{\"type\":\"plan\",{route},\"engines\":[\"engine\"],\"feed_s\":1}}");
    let mut answers = vec![a.as_str(); 3];
    let early = failure(&scripted(&answers));
    assert!(
        early.contains("before the earliest feed time 2 s"),
        "{early}"
    );
    let mut s = scenario("line-simplex.ron");
    s.scenario.jobs[0].release = scenario::Release::At { t_ms: 1000.0 };
    answers.resize(10, &a);
    let e = failure_on(&s, &scripted(&answers));
    assert!(e.contains("fails verification"), "{e}");
}

#[cfg(unix)]
#[test]
fn no_route_answers_leave_the_sheet_unplanned() {
    let answers = ["{\"type\":\"no_route\",\"why\":\"out of paper\"}"; 10];
    let o = plan_external_with(&scenario("line-simplex.ron"), &scripted(&answers), SHORT).unwrap();
    let e = o.plans[3].as_ref().unwrap_err().to_string();
    assert!(
        e.contains("sheet 0.3") && e.contains("external planner: out of paper"),
        "{e}"
    );
}

#[test]
fn online_order_keeps_pages_in_order() {
    let mut requests = crate::jobs::requests(&scenario("default.ron"));
    requests[1].release_ns = 0;
    requests[0].release_ns = 5_000_000_000;
    let order = online_order(&requests);
    let at = |i: usize| order.iter().position(|&k| k == i).unwrap();
    assert!(at(0) < at(1));
}

#[cfg(unix)]
#[test]
fn answers_too_long_or_not_utf8_are_errors() {
    let e = failure("read l; printf '\\377\\376\\n'; sleep 5");
    assert!(e.contains("answer to hello is not UTF-8"), "{e}");
    let e = failure("read l; head -c 17000000 /dev/zero | tr '\\0' a; sleep 5");
    assert!(e.contains("a line of more than 16 MiB"), "{e}");
}

/// A planner the shell forked (not exec'd) is killed with it: nothing of
/// the child's process group outlives the link.
#[cfg(target_os = "linux")]
#[test]
fn a_stalled_planner_is_killed_with_its_whole_process_group() {
    let pid_file = std::env::temp_dir().join(format!("pp-pgroup-{}", std::process::id()));
    let command = format!(
        "read l; sh -c 'echo $$ > {}; exec sleep 30' & wait",
        pid_file.display()
    );
    let e = failure(&command);
    assert!(e.contains("no answer to hello"), "{e}");
    let pid = std::fs::read_to_string(&pid_file).expect("the grandchild wrote its pid");
    std::fs::remove_file(&pid_file).ok();
    let proc_dir = Path::new("/proc").join(pid.trim());
    let gone = (0..200).any(|_| {
        // Gone, or a zombie not yet reaped by init.
        let state = std::fs::read_to_string(proc_dir.join("stat")).unwrap_or_default();
        let alive = !state.is_empty() && !state.contains(") Z");
        if alive {
            std::thread::sleep(Duration::from_millis(10));
        }
        !alive
    });
    assert!(gone, "process {} outlived the link", pid.trim());
}
