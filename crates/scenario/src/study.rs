//! The `study` section, checked before any run: at least one run, and every
//! sweep a path `--set` can set, with values it can set there (each is set
//! in the scenario's text and read back as a scenario).

use crate::overrides::{Override, shown, try_set, value_error};
use crate::parse::from_str;
use crate::spans::check_value;
use crate::spec::{Scenario, StudySection};

/// `(field path, message)` for every problem of `study`, in the scenario
/// whose text is `text`.
pub fn check(study: &StudySection, text: &str) -> Vec<(String, String)> {
    let mut errors = Vec::new();
    if study.runs == 0 {
        errors.push((
            "study.runs".into(),
            "a study needs at least one run per sweep point, got 0".into(),
        ));
    }
    for (i, sweep) in study.sweeps.iter().enumerate() {
        let at = |f: &str| format!("study.sweeps[{i}].{f}");
        if let Err(m) = Override::parse(&format!("{}=0", sweep.path)) {
            errors.push((at("path"), m));
            continue;
        }
        if sweep.values.is_empty() {
            errors.push((at("values"), "a sweep needs at least one value".into()));
        }
        for (j, value) in sweep.values.iter().enumerate() {
            let here = at(&format!("values[{j}]"));
            if let Err(e) = check_value(value) {
                errors.push((here, format!("`{}`: {}", shown(value), value_error(&e))));
                continue;
            }
            let (swept, range) = match try_set(text, &sweep.path, value) {
                Ok(set) => set,
                Err(m) => {
                    errors.push((at("path"), format!("cannot set `{}`: {m}", sweep.path)));
                    break;
                }
            };
            let Err(p) = from_str::<Scenario>(&swept) else {
                continue;
            };
            // A problem inside the value is the value's; one elsewhere (an
            // unknown field the path names) is the path's.
            let start = p.span.map_or(0, |(s, _)| s);
            let rest = swept.get(start..).unwrap_or("");
            let first = start + (rest.len() - rest.trim_start().len());
            if range.contains(&first) {
                errors.push((
                    here,
                    format!(
                        "`{}` cannot be set at {}: {}",
                        shown(value),
                        sweep.path,
                        p.message
                    ),
                ));
            } else {
                errors.push((
                    at("path"),
                    format!("cannot set `{}`: {}", sweep.path, p.message),
                ));
                break;
            }
        }
    }
    errors
}
