//! # paperpath-planner: online routing and scheduling of every sheet
//!
//! In the spirit of PARC's on-line planner (Ruml, Do, Zhou, Fromherz, JAIR
//! 2011): sheets arrive on-line and each is planned, as it arrives, against
//! the resources already committed to earlier sheets; the sheets of a job
//! reach their output consecutively and in order; the objective is
//! throughput (each sheet's earliest completion).
//!
//! ## What a plan is
//!
//! For every sheet: a route (lanes from a feeder through the engines that
//! make its images to an output), and the lead edge's waypoints `(t, s, v)`
//! at every port. Each pair of consecutive waypoints is one single-module
//! transfer (the paper's decomposition, sec. II) with the law of its module
//! (CAIF where it fits, else the forward law; TOC only when backward motion
//! is allowed) and the limits of the weakest nip gripping the sheet, checked
//! by the control crate's closed forms.
//!
//! ## Algorithm
//!
//! 1. **Candidates.** For a kind of sheet (its images, feeder, output), one
//!    route per engine assignment (every engine able to print each image, in
//!    order), each the fastest route honouring that assignment
//!    (`topology::PaperPath::fastest_route`); for cycles also, for each
//!    image, the fastest routes that enter or leave that engine by its other
//!    ramp (an engine's merge and split gates are held while a sheet
//!    passes half their lane at the process speed, so sheets sharing an
//!    engine often need different sides; sheet by sheet the evaluation
//!    budget goes to the fastest routes). Built once, cached.
//! 2. **Shape.** On each route the sheet's timing shape is fixed: boundary
//!    speeds from nip limits, engine process speeds and acceleration passes;
//!    the shortest feasible duration per lane ([`shape`]). While any part of
//!    the sheet is in an engine it moves at the process speed all along
//!    (constant-speed legs, then a CAIF leg that coasts until the trail has
//!    left the engine). From it, the
//!    intervals (relative to the feed time) in which the sheet holds each
//!    nip and inverter (lead in → trail out, plus the minimum gap), each
//!    director's gate (while the sheet passes the half of its lane next to
//!    the lanes' junction, `topology::Junction`: a split's entry, a merge's
//!    exit; a cross director's whole lane; plus the gap and the switch
//!    time, against the other lanes), each engine's imaging (image time), feeders and shared
//!    or spaced lanes (imported resource holds) ([`reserve`]). With
//!    [`ImportedRules`] (a machine imported from PDDL) a lane holds the
//!    domain's exact resource intervals instead, and routes pass no
//!    marking engine without imaging ([`imported`]).
//! 3. **Search.** Best-first over candidates by a lower bound on completion:
//!    `max(release, output order) + route time`. Each candidate is scheduled
//!    at the earliest feed time at which none of its holds meets a committed
//!    interval (a candidate that rests on its way, feeding no more than 5 s
//!    per rest, in all, before its last segment's earliest start: fed
//!    earlier it would rest longer, holding what it rests in; without the
//!    bound a job released at once had every such fit search back to the
//!    release through every sheet planned before it); the search stops when
//!    the best completion found is no later than the next candidate's bound,
//!    so it returns the earliest completion over all candidates, among fits
//!    that rest no longer than that (the bound is admissible: scheduling
//!    only delays).
//! 4. **Deadline and fallback.** `max_evaluations` caps the candidates
//!    scheduled per sheet (a deadline in work, so plans stay deterministic);
//!    when it cuts the search, the best so far is kept — at least the
//!    candidate with the lowest bound, the shortest free route.
//! 5. **Order.** A job takes an output with its first sheet and keeps it
//!    until its last is planned; a sheet waits (is planned later) while its
//!    output is held by another job. Sheets of a job are planned in page
//!    order and reach the tray in that order.
//! 6. **Cycles for repeating jobs** (modulo scheduling, [`BuiltinPlanner::anticipate`]).
//!    A job's sheets are known when it arrives. When their kinds repeat
//!    (period `p ≤ 16`) and no other job's sheets are released meanwhile
//!    (or, mid-job, from the page at which every other job's sheets are
//!    planned: then for the rest of the job, its grid moved past the sheets
//!    still in flight), the planner first places a cycle of `m` slots, the
//!    smallest multiple of `p` that is at least 4, and then the one at least
//!    8 (each if the job has `2m` sheets; the shorter period per sheet wins),
//!    in a modulo reservation table, each slot at its earliest fit
//!    between its neighbours' tray times and never meeting its own copies one
//!    period on; the period starts at the throughput bound's and grows by 1 %
//!    steps until the placement succeeds (within a fixed count of fits per
//!    cycle size, so a 16-sheet pattern that places at no period gives up
//!    after about 2 s rather than 6). Then a depth-first search tries shorter periods, downwards
//!    from that one while they place (one step first, then 8 at a time,
//!    halved at each period that does not place): it keeps
//!    the slot orders and exit windows but backtracks over each slot's four
//!    earliest-finishing candidates, within a fixed count of slot visits
//!    (`PlannerConfig::cycle_search`, scenario `planner.cycle_search`; 0
//!    turns it off; deterministic on every machine; the mixed job of
//!    `scenarios/mixed-long.ron`, which the greedy placement cycles at 66 %
//!    of the bound, runs at 83 %). Then other *engine assignments* (the
//!    engines that make each slot's images), drawn from those of the slot's
//!    candidates up to 2.5 times its quickest route, each searched with its
//!    candidates alone one step below the best period so far: the search's
//!    earliest-finishing fits keep to the quickest routes, and slower ones
//!    through other engines relieve what those share (the mixed job: 90 %,
//!    `builtin/cycle/assign.rs`); an assignment that a lower bound from its
//!    engines' image times and the inverting exits straight after them
//!    rules out at that period is not searched (`builtin/cycle/complex.rs`). No
//!    guarantee of the shortest period: the search is cut by its budget,
//!    and a period that does not place ends it. Each sheet of the job then takes its
//!    slot's candidate exactly on the cycle's grid when the real
//!    reservations allow it, else at its earliest fit after the grid. Sheet
//!    by sheet, earliest completion over-fills what later passes of the same
//!    routes need (a duplex sheet's second pass meets the first passes of the
//!    sheets fed after it) and the stream stalls for seconds; the cycle is a
//!    steady state chosen with those passes in view. `PlannerConfig::cycles`
//!    (scenario `planner.cycles`) turns it off. When the kinds repeat only
//!    up to inks with a period of at most 8 (a page mono in one block,
//!    colour in the next), the planner also tries a cycle on the covering
//!    pattern, each slot with the most capable ink of its pages (a colour
//!    engine prints mono with the same holds), the shortest such pattern
//!    that keeps 95 % of the job's bound; the shorter period per sheet wins.
//!    A job whose kinds do not repeat is planned sheet by sheet: the mixed
//!    job's sheets shuffled within each block of 8 run at 54 % of the bound
//!    (`cargo bench --bench plan_targets`).
//! 7. **Replanning.** [`Planner::replan`] keeps the sheets already fed (and
//!    those not yet fed whose job has a later page fed already: planned
//!    again they could only follow it to the tray; reported unserved if
//!    their route enters a failed module), reports those in flight towards
//!    a failed module, and plans the rest
//!    again with the failed modules removed from every route. A job keeps
//!    its cycle when none of the cycle's routes enters a failed module (its
//!    grid goes on: the sheets re-planned, and those planned after, land
//!    where they would have); a job that loses its cycle gets a new one
//!    when the sheets to re-plan are all its own (found without the failed
//!    modules, its grid after the sheets in flight), else it goes on sheet
//!    by sheet.
//!
//! ## Guarantees and limits
//!
//! No resource is double-booked and every transfer is feasible by
//! construction; [`verify`] checks both independently. The shape leaves no
//! slack inside lanes: a sheet waits in its feeder and at most at one rest
//! ([`shape::Rest`]). On a duplex route through an inverter that a plain
//! nip module follows (PARC's return path) it may stop inside the inverter
//! (which stays held) or after it, one module before the director that
//! merges it back into traffic (only the nips gripping it are held), so
//! that its second pass can be placed apart from its first. On a cycle it
//! may also wait after its last image, at the first port where it lies
//! wholly on plain nip modules: sheets imaged last on different engines
//! reach the tray after different times, and with rigid routes an engine's
//! sheets could not be spaced at its image time while the tray takes them
//! in page order at the output's pace (mixed job: 146.4 ppm without these
//! rests, 162.8 with; 166.9 since each slot's candidates are the quickest
//! over all feeders). Each way (never resting, each rest) is its own
//! candidate. Among candidates that complete at the same
//! time the planner takes the one that makes fewer mono images on colour
//! engines (colour capacity is the scarcer). This keeps planning fast and
//! the plans simple, at a cost in throughput on congested paths: on the
//! PARC fixture a rigid pass through a shared director or engine resonates
//! with the sheets planned after it (see the issue notes for figures and
//! for experiments on what binds a mixed job's cycle).

pub mod bound;
mod builtin;
pub mod imported;
mod plan;
pub mod request;
pub mod reserve;
pub mod shape;
pub mod verify;

pub use bound::{Bound, throughput_bound};
pub use builtin::{BuiltinPlanner, plan_stream, plan_stream_timed};
pub use imported::{ImportedRules, LaneHold};
pub use plan::{PlanError, Planner, PortWaypoint, Replan, SheetPlan, TransferCheck};
pub use request::{LawChoice, PlannerConfig, SheetId, SheetRequest};
