//! The curves of a sweep study: every case's free rotation pair along the sweep
//! (from the rows already run), the zero crossing of λ² refined by running the case
//! at new parameter values, and the line fit of |Re λ|. One mechanism for the
//! paper's Figs. 6–7 and any user study with a `[sweep]`.

use super::{run_point, CaseRun, PointOutputs, RunError};
use crate::analysis::sweep::{find_crossing, lambda_squared, linear_fit, pair};
use crate::analysis::AnalysisOptions;
use crate::linearize::Formulation;
use crate::model::beam_euler::KgLength;
use crate::results::{Complex2, SweepResult, SweepVariant};
use crate::study::build::options_for_case;
use crate::study::description::{StudyError, StudySpec};
use faer::c64;
use rayon::prelude::*;

/// The formulation of case `index` as a curve label.
pub fn variant(study: &StudySpec, index: usize, base: &AnalysisOptions) -> SweepVariant {
    let o = options_for_case(study, index, base);
    match (o.linearize.formulation, o.linearize.kg_length) {
        (Formulation::Consistent, _) => SweepVariant::Consistent,
        (Formulation::Paper, KgLength::Reference) => SweepVariant::Reference,
        (Formulation::Paper, KgLength::Current) => SweepVariant::Current,
    }
}

fn c(z: &Complex2) -> c64 {
    c64::new(z.0[0], z.0[1])
}

/// The free rotation pair of a run, or an error naming the case that asked for a
/// curve of a mode with fewer than two values.
fn run_pair(run: &CaseRun, index: usize) -> Result<[c64; 2], RunError> {
    let values: Vec<c64> = run.result.free_rotation.iter().map(c).collect();
    pair(&values).ok_or_else(|| {
        RunError::Study(StudyError::Invalid {
            field: format!("case[{index}]"),
            rule: format!(
                "a sweep curve needs a free rotation pair; the case has {} free rotation value(s)",
                values.len()
            ),
        })
    })
}

/// The curve of case `index` from its rows (in sweep order), with the crossing
/// search and the line fit the study asks for.
fn curve(
    study: &StudySpec,
    index: usize,
    rows: &[&CaseRun],
    opts: &AnalysisOptions,
) -> Result<SweepResult, RunError> {
    let sweep = study.sweep.as_ref().expect("curves need a sweep");
    let xs = sweep.values();
    let pairs: Vec<[c64; 2]> = rows
        .iter()
        .map(|r| run_pair(r, index))
        .collect::<Result<_, _>>()?;
    let searched = study.finds_crossing(index);
    let crossing = if searched {
        let f: Vec<f64> = pairs.iter().map(lambda_squared).collect();
        let eval = |x: f64| -> Result<f64, RunError> {
            let r = run_point(study, index, Some(x), opts, PointOutputs::default())?;
            Ok(lambda_squared(&run_pair(&r, index)?))
        };
        find_crossing(&xs, &f, &eval)?
    } else {
        None
    };
    let (slope, r_squared) = if study.fits_real_part(index) {
        let ys: Vec<f64> = pairs
            .iter()
            .map(|p| p[0].re.abs().max(p[1].re.abs()))
            .collect();
        let (s, r) = linear_fit(&xs, &ys);
        (Some(s), Some(r))
    } else {
        (None, None)
    };
    Ok(SweepResult {
        figure: study.figure,
        parameter: sweep.parameter.curve_name(),
        variant: variant(study, index, opts),
        values: xs,
        eigenvalues: pairs
            .iter()
            .map(|p| [Complex2::from(&p[0]), Complex2::from(&p[1])])
            .collect(),
        crossing,
        slope,
        r_squared,
        case: index,
        subcase: study.cases[index].subcase.clone(),
        find_crossing: searched,
    })
}

/// The curves of a sweep study, one per case in case order (cases in parallel), from
/// its runs (`(case index, run)`, case-major then sweep order, as
/// [`super::study::run`] returns them: the rows that worked); empty without a sweep.
/// A case with a failed row has no curve: its entry is an error naming the missing
/// rows. A case without a free rotation mode (a locked hub, `free = "locked"`: d = 0,
/// e.g. the clamped-blade Campbell diagram) has no curve to draw: its entry is `None`.
pub fn curves(
    study: &StudySpec,
    runs: &[(usize, CaseRun)],
    opts: &AnalysisOptions,
) -> Vec<Option<Result<SweepResult, RunError>>> {
    let Some(sweep) = &study.sweep else {
        return vec![];
    };
    (0..study.cases.len())
        .into_par_iter()
        .map(|i| {
            let rows: Vec<&CaseRun> = runs
                .iter()
                .filter(|(c, _)| *c == i)
                .map(|(_, r)| r)
                .collect();
            if !rows.is_empty()
                && rows
                    .iter()
                    .all(|r| r.result.free == "locked" && r.result.free_rotation.is_empty())
            {
                return None;
            }
            if rows.len() != sweep.count {
                return Some(Err(RunError::Study(StudyError::Invalid {
                    field: format!("case[{i}]"),
                    rule: format!(
                        "no sweep curve: {} of its {} rows failed (see their errors)",
                        sweep.count - rows.len(),
                        sweep.count
                    ),
                })));
            }
            Some(curve(study, i, &rows, opts))
        })
        .collect()
}
