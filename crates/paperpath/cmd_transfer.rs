//! `paperpath transfer`: check and simulate one single-module transfer.

use crate::assess::Assessment;
use crate::cli::{FeedbackArg, LawArg, TransferArgs};
use crate::error::CliError;
use crate::output::Outputs;
use control::{
    BangBang, ClosedLoop, Controller, DiscreteToc, Feedback, Law, Limits, Ptos, Sample, Summary,
    TocLaw, Transfer,
};
use serde::Serialize;
use std::fmt::Write as _;

/// Most samples one simulation may hold in memory.
const MAX_SAMPLES: f64 = 5e7;

#[derive(Serialize)]
struct ErrorJson {
    s: f64,
    v: f64,
}

#[derive(Serialize)]
struct SimJson {
    rate_hz: f64,
    feedback: &'static str,
    samples: u64,
    final_error: ErrorJson,
    min_speed: f64,
    max_speed: f64,
    max_abs_u: f64,
    accel_sign_changes: u32,
    chatter_flips: u32,
}

#[derive(Serialize)]
struct TransferJson {
    law: &'static str,
    feasible: bool,
    reason: Option<String>,
    t_toc: f64,
    toc: crate::assess::TocJson,
    caif: crate::assess::CaifJson,
    forward: crate::assess::ForwardJson,
    simulated: SimJson,
}

/// Runs the subcommand.
pub fn run(args: &TransferArgs) -> Result<(), CliError> {
    let transfer = Transfer::new(args.from, args.to)
        .map_err(|e| CliError::flag("--from/--to", e.to_string()))?;
    let limits = Limits::new(args.amax, args.vmax)
        .map_err(|e| CliError::flag("--amax/--vmax", e.to_string()))?;
    let samples_needed = transfer.dt() * args.rate;
    if samples_needed > MAX_SAMPLES {
        return Err(CliError::flag(
            "--from/--to, --rate",
            format!(
                "the transfer lasts {:.6} s: at {} Hz that is {samples_needed:.0} samples, at most \
                 {MAX_SAMPLES:.0} (shorten the transfer or lower --rate)",
                transfer.dt(),
                args.rate
            ),
        ));
    }
    let assessment = Assessment::new(transfer, limits);
    let law = match args.law {
        LawArg::Auto => assessment.auto_law(),
        LawArg::Toc => Law::Toc,
        LawArg::Caif => Law::Caif,
        LawArg::Forward => Law::Forward,
    };
    let h = 1.0 / args.rate;
    let (samples, summary) = simulate(&transfer, law, &limits, args.feedback, h);
    // The CSV and the SVG are written both or neither.
    let mut outputs = Outputs::new();
    if let Some(path) = &args.csv {
        outputs.add(path, trajectory_csv(&samples, law));
    }
    if let Some(path) = &args.svg {
        let title = format!(
            "{} transfer ({}, {}, {}) → ({}, {}, {}), a_max = {} m/s²",
            law.name().to_uppercase(),
            transfer.from.t,
            transfer.from.s,
            transfer.from.v,
            transfer.to.t,
            transfer.to.s,
            transfer.to.v,
            limits.a_max
        );
        outputs.add(path, crate::figures::transfer_svg(&samples, &title));
    }
    outputs.commit()?;
    let report = TransferJson {
        law: law.name(),
        feasible: assessment.feasible(law),
        reason: assessment.reason(law),
        t_toc: assessment.toc.t_toc,
        toc: assessment.toc_json(),
        caif: assessment.caif_json(),
        forward: assessment.forward_json(),
        simulated: sim_json(&summary, args, feedback_name(args.feedback)),
    };
    if args.json {
        outln!(
            "{}",
            serde_json::to_string_pretty(&report).unwrap_or_default()
        )
    } else {
        out!("{}", human(&report, &assessment))
    }
}

fn feedback_name(f: FeedbackArg) -> &'static str {
    match f {
        FeedbackArg::DiscreteToc => "discrete-toc",
        FeedbackArg::Ptos => "ptos",
        FeedbackArg::BangBang => "bang-bang",
    }
}

/// Simulates `law` with the chosen feedback; returns samples and summary.
pub fn simulate(
    transfer: &Transfer,
    law: Law,
    limits: &Limits,
    feedback: FeedbackArg,
    h: f64,
) -> (Vec<Sample>, Summary) {
    let a = limits.a_max;
    match feedback {
        FeedbackArg::DiscreteToc => run_loop(transfer, law, limits, DiscreteToc::new(a, h), h),
        FeedbackArg::Ptos => run_loop(transfer, law, limits, Ptos::for_period(a, h), h),
        FeedbackArg::BangBang => run_loop(transfer, law, limits, BangBang(TocLaw::new(a)), h),
    }
}

fn run_loop<F: Feedback>(
    transfer: &Transfer,
    law: Law,
    limits: &Limits,
    feedback: F,
    h: f64,
) -> (Vec<Sample>, Summary) {
    let controller = Controller::new(&transfer.schedule(law, limits), feedback, h);
    let samples: Vec<Sample> =
        ClosedLoop::new(controller, transfer.from, transfer.to.t, h).collect();
    let summary = Summary::of(samples.iter().copied(), transfer.to);
    (samples, summary)
}

fn sim_json(s: &Summary, args: &TransferArgs, feedback: &'static str) -> SimJson {
    SimJson {
        rate_hz: args.rate,
        feedback,
        samples: s.samples,
        final_error: ErrorJson {
            s: s.final_error.s,
            v: s.final_error.v,
        },
        min_speed: s.min_speed,
        max_speed: s.max_speed,
        max_abs_u: s.max_abs_u,
        accel_sign_changes: s.accel_sign_changes,
        chatter_flips: s.chatter_flips,
    }
}

/// Name of the phase a sample is in, for the CSV's `mode` column.
pub fn mode_name(law: Law, segment: usize) -> &'static str {
    match (law, segment) {
        (Law::Toc, _) => "toc-track",
        (Law::Caif, 0) => "caif-hold",
        (Law::Caif, _) => "caif-track",
        (Law::Forward, 0) => "forward-cruise",
        (Law::Forward, _) => "forward-final",
    }
}

fn trajectory_csv(samples: &[Sample], law: Law) -> String {
    let mut out = String::from("t,s,v,u,s_ref,v_ref,mode\n");
    for s in samples {
        let _ = writeln!(
            out,
            "{},{},{},{},{},{},{}",
            s.t,
            s.x_p.s,
            s.x_p.v,
            s.u,
            s.x_r.s,
            s.x_r.v,
            mode_name(law, s.segment)
        );
    }
    out
}

fn yes_no(b: bool) -> &'static str {
    if b { "feasible" } else { "infeasible" }
}

fn human(r: &TransferJson, a: &Assessment) -> String {
    let mut o = String::new();
    let t = &a.transfer;
    let _ = writeln!(
        o,
        "transfer ({}, {}, {}) -> ({}, {}, {})  a_max = {} m/s²{}",
        t.from.t,
        t.from.s,
        t.from.v,
        t.to.t,
        t.to.s,
        t.to.v,
        a.limits.a_max,
        if a.limits.v_max.is_finite() {
            format!("  v_max = {} m/s", a.limits.v_max)
        } else {
            String::new()
        }
    );
    let _ = writeln!(o, "\nclosed form");
    for law in Law::ALL {
        let why = a.reason(law).map(|w| format!(": {w}")).unwrap_or_default();
        let _ = writeln!(o, "  {:<8} {}{}", law.name(), yes_no(a.feasible(law)), why);
    }
    let _ = writeln!(
        o,
        "  t_TOC = {:.6} s of {:.6} s; TOC speeds [{:.4}, {:.4}] m/s{}",
        a.toc.t_toc,
        t.dt(),
        a.toc.min_speed,
        a.toc.max_speed,
        if a.toc.min_speed < 0.0 {
            " (moves backwards)"
        } else {
            ""
        }
    );
    match a.caif.switch {
        _ if !a.feasible(Law::Caif) => {}
        Some((on, off)) => {
            let _ = writeln!(o, "  CAIF switch t'_0 = {on:.6} s, t'_f = {off:.6} s");
        }
        None => {
            let _ = writeln!(o, "  CAIF switch: none (v0 = vf)");
        }
    }
    if a.feasible(Law::Forward) {
        let _ = writeln!(
            o,
            "  forward cruise {:.6} m/s, ramps end {:.6} s / start {:.6} s",
            a.forward.v_cruise, a.forward.t_ramp1_end, a.forward.t_ramp2_start
        );
    }
    let s = &r.simulated;
    let _ = writeln!(
        o,
        "\nsimulated {} with {} at {} Hz ({} samples)",
        r.law, s.feedback, s.rate_hz, s.samples
    );
    let _ = writeln!(
        o,
        "  final error  s = {:.3e} m, v = {:.3e} m/s",
        s.final_error.s, s.final_error.v
    );
    if !r.feasible {
        let _ = writeln!(
            o,
            "  ({} is infeasible for this transfer: the simulation shows how far it misses)",
            r.law
        );
    }
    let _ = writeln!(
        o,
        "  speed        [{:.6}, {:.6}] m/s",
        s.min_speed, s.max_speed
    );
    let _ = writeln!(o, "  max |u|      {} m/s²", s.max_abs_u);
    let _ = writeln!(
        o,
        "  sign changes {} ({} of them chattering: within {} samples of the last)",
        s.accel_sign_changes,
        s.chatter_flips,
        control::sim::CHATTER_WINDOW
    );
    o
}
