//! The kinds of a job's cycle slots: its pattern of kinds, or one up to
//! inks (a colour engine prints mono with the same holds).

use crate::builtin::BuiltinPlanner;
use crate::request::SheetRequest;
use topology::{Mark, ModuleIx, Side};

/// Least ratio of the bound of a job printed on a covering pattern (see
/// [`coverings`]) to its own: the inks the pattern adds may cost no more.
const COVERING_LOSS: f64 = 0.95;

/// The smallest period `p ≤ 16` with which the kinds of `sheets` repeat.
fn pattern(sheets: &[SheetRequest]) -> Option<usize> {
    let kind = |r: &SheetRequest| (r.marks.clone(), r.feeder, r.output, r.length_m.to_bits());
    (1..=16.min(sheets.len() / 2))
        .find(|&p| (p..sheets.len()).all(|i| kind(&sheets[i]) == kind(&sheets[i - p])))
}

/// The sides, feeder, output and length of a sheet: what its routes depend
/// on besides the inks.
fn shape(r: &SheetRequest) -> (Vec<Side>, Option<ModuleIx>, Option<ModuleIx>, u64) {
    let sides = r.marks.iter().map(|m| m.side).collect();
    (sides, r.feeder, r.output, r.length_m.to_bits())
}

/// For each period `p ≤ 8` with which the sheets repeat up to their inks,
/// shortest first: its `p` slots, each with the most capable ink (colour
/// over mono) of every sheet on it, per side. A colour engine prints mono
/// with the same holds, so a cycle for these slots serves the sheets as
/// they are (a job whose one page in 16 changes ink otherwise has a pattern
/// of 16, which places no cycle).
fn coverings(sheets: &[SheetRequest]) -> impl Iterator<Item = Vec<SheetRequest>> + '_ {
    let n = sheets.len();
    (1..=8.min(n / 2))
        .filter(move |&p| (p..n).all(|i| shape(&sheets[i]) == shape(&sheets[i - p])))
        .map(move |p| covering(sheets, p))
}

/// The `p` slots of [`coverings`] for period `p`.
fn covering(sheets: &[SheetRequest], p: usize) -> Vec<SheetRequest> {
    (0..p)
        .map(|j| {
            let mut r = sheets[j].clone();
            for (k, m) in r.marks.iter_mut().enumerate() {
                let inks = sheets[j..].iter().step_by(p).map(|s| s.marks[k].ink);
                m.ink = inks.max().unwrap_or(m.ink);
            }
            r
        })
        .collect()
}

/// Whether the candidate's images (`of`) serve the sheet's (`marks`): the
/// same sides in order, each ink printable by the candidate's.
pub(super) fn serves(of: &[Mark], marks: &[Mark]) -> bool {
    of.len() == marks.len()
        && of
            .iter()
            .zip(marks)
            .all(|(c, m)| c.side == m.side && c.ink.can_print(m.ink))
}

/// The job's sheets with the inks of `kinds` (slot `j mod p` for sheet `j`).
pub(super) fn printed(job: &[SheetRequest], kinds: &[SheetRequest]) -> Vec<SheetRequest> {
    (0..job.len())
        .map(|j| SheetRequest {
            marks: kinds[j % kinds.len()].marks.clone(),
            ..job[j].clone()
        })
        .collect()
}

impl BuiltinPlanner<'_> {
    /// The kinds of a cycle's slots for `job`, to try in turn: its pattern,
    /// if any; and if that is none or longer than 8, the shortest covering
    /// one on which printing the job keeps [`COVERING_LOSS`] of its bound.
    pub(super) fn slot_kinds(&self, job: &[SheetRequest]) -> Vec<Vec<SheetRequest>> {
        let exact = pattern(job);
        let mut out: Vec<Vec<SheetRequest>> =
            exact.map(|p| job[..p].to_vec()).into_iter().collect();
        if exact.is_some_and(|p| p <= 8) {
            return out;
        }
        let bound = |reqs: &[SheetRequest]| {
            let b =
                crate::bound::throughput_bound(self.path, reqs, self.config.min_gap_m, &self.avoid);
            b.sheets_per_min
        };
        let own = bound(job);
        out.extend(coverings(job).find(|slots| bound(&printed(job, slots)) >= COVERING_LOSS * own));
        out
    }
}

#[cfg(test)]
mod tests {
    use crate::builtin::BuiltinPlanner;
    use crate::request::{PlannerConfig, SheetId, SheetRequest};
    use topology::{Ink, Mark, PaperPath, Side};

    fn simplex(n: usize, colour: impl Fn(usize) -> bool) -> Vec<SheetRequest> {
        (0..n)
            .map(|page| SheetRequest {
                id: SheetId { job: 0, page },
                marks: vec![Mark {
                    side: Side::Front,
                    ink: if colour(page) { Ink::Colour } else { Ink::Mono },
                }],
                feeder: None,
                output: None,
                release_ns: 0,
                length_m: 0.2794,
                job_sheets: n,
            })
            .collect()
    }

    fn inks(kinds: &[SheetRequest]) -> Vec<Ink> {
        kinds.iter().map(|r| r.marks[0].ink).collect()
    }

    /// Mono pages with every tenth colour: the pattern of 10, then the
    /// shortest covering one that keeps the bound. All colour (period 1)
    /// would leave the output's bound for the colour engines' and is
    /// passed over; period 2 puts every colour page on one slot.
    #[test]
    fn a_covering_pattern_that_costs_the_bound_is_passed_over() {
        let spec = topology::parc::builtin("parc-hypermodular").expect("built-in fixture");
        let path = PaperPath::build(&spec).expect("valid fixture");
        let planner = BuiltinPlanner::new(&path, PlannerConfig::default());
        let job = simplex(60, |k| k % 10 == 9);
        let kinds = planner.slot_kinds(&job);
        assert_eq!(kinds.len(), 2);
        assert_eq!(kinds[0].len(), 10);
        assert_eq!(inks(&kinds[1]), vec![Ink::Mono, Ink::Colour]);
        // A job of 8 repeating exactly gets its own pattern only.
        let job = simplex(64, |k| k % 8 == 3);
        let kinds = planner.slot_kinds(&job);
        assert_eq!(kinds.len(), 1);
        assert_eq!(inks(&kinds[0]).len(), 8);
    }
}
