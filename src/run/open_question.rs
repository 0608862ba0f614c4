//! "The paper's open question": when are the free-rotation eigenvalues zero with all
//! of K_g, K_i, K_c kept? The all-four rows of Tables 4–6 are rerun with the
//! consistent formulation (follower cases balanced by a hub torque, so the freed rotor
//! is a relative equilibrium), and a speed-dependent hub torque Q(Ω) shows the pole a
//! speed controller is tuned on, (dQ/dΩ)/J.

use super::{run_point_memo, PointOutputs, RunError};
use crate::analysis::{
    analyze, balance_hub_torque, hub_stiffness, speed_mode, speed_pole, AnalysisOptions, QzMemo,
};
use crate::eigen::sparse::Solver;
use crate::linearize::{Formulation, Include};
use crate::model::rotor::RootFreedom;
use crate::model::samples::{paper_flexible_rotor, PaperLoads};
use crate::operating_point::OperatingPointCache;
use crate::results::{CaseResult, TorquePole};
use crate::study::description::{paper_terms, CaseSpec, StudySpec};
use rayon::prelude::*;

/// The consistent reruns of the flexible-rotor tables (4–6): every distinct
/// operating point (subcase and model overrides) with all four terms. Where a table
/// has an all-four row it is rerun; where it has none (Table 6 lists only R_i and
/// K_g + R_i), its first row of that operating point is rerun with all four terms, in
/// both formulations. Returns (consistent rows, paper-formulation rows computed for
/// the operating points the paper's tables do not list with all four terms).
pub fn consistent_rows(
    studies: &[(String, StudySpec)],
    opts: &AnalysisOptions,
) -> Result<(Vec<CaseResult>, Vec<CaseResult>), RunError> {
    consistent_rows_with(studies, opts, &OperatingPointCache::new(), None)
}

/// [`consistent_rows`] with the operating points from `cache` and, when given, the
/// QZ cross-checks from `qz` (shared with the other analyses of the report; bitwise
/// the same rows).
pub fn consistent_rows_with(
    studies: &[(String, StudySpec)],
    opts: &AnalysisOptions,
    cache: &OperatingPointCache,
    qz: Option<&QzMemo>,
) -> Result<(Vec<CaseResult>, Vec<CaseResult>), RunError> {
    let case = |s: &StudySpec, i: usize, o: &AnalysisOptions| {
        run_point_memo(s, i, None, o, PointOutputs::default(), Some(cache), qz).map(|r| r.result)
    };
    // (spec to run, case index, also rerun the paper formulation)
    let mut jobs: Vec<(StudySpec, usize, bool)> = vec![];
    for (_, s) in studies
        .iter()
        .filter(|(_, s)| matches!(s.table, Some(4..=6)))
    {
        let mut seen: Vec<(String, Option<toml::Table>)> = vec![];
        for (i, c) in s.cases.iter().enumerate() {
            let key = (c.subcase.clone(), c.model.clone());
            if seen.contains(&key) {
                continue;
            }
            let same = |d: &&CaseSpec| d.subcase == c.subcase && d.model == c.model;
            match s
                .cases
                .iter()
                .position(|d| same(&d) && d.include.len() >= 4)
            {
                Some(j) => jobs.push((s.clone(), j, false)),
                None => {
                    let mut all = s.clone();
                    all.cases[i].include = paper_terms();
                    jobs.push((all, i, true));
                }
            }
            seen.push(key);
        }
    }
    // independent cases in parallel, results in table/case order
    let done: Vec<(CaseResult, Option<CaseResult>)> = jobs
        .par_iter()
        .map(|(s, i, paper_too)| {
            let mut o = *opts;
            o.linearize.formulation = Formulation::Consistent;
            o.balance_hub_torque = true;
            let consistent = case(s, *i, &o)?;
            let paper = if *paper_too {
                Some(case(s, *i, opts)?)
            } else {
                None
            };
            Ok((consistent, paper))
        })
        .collect::<Result<_, RunError>>()?;
    let (consistent, paper): (Vec<_>, Vec<_>) = done.into_iter().unzip();
    Ok((consistent, paper.into_iter().flatten().collect()))
}

/// Q(Ω) poles for a few slopes on the unloaded and the axially loaded rotor at π rad/s.
pub fn torque_poles() -> Result<Vec<TorquePole>, RunError> {
    // the two loads whose torque about X does not depend on the speed, with three
    // slopes; and the balanced follower loads without a torque law, whose torque
    // grows with speed through the deformation
    let mut jobs: Vec<(PaperLoads, f64)> = [PaperLoads::None, PaperLoads::ConstantDirection]
        .into_iter()
        .flat_map(|l| [-2.0e4, -5.0e3, 3.0e3].map(|s| (l, s)))
        .collect();
    jobs.push((PaperLoads::Follower, 0.0));
    jobs.par_iter()
        .map(|&(loads, slope)| torque_pole(loads, slope))
        .collect()
}

/// One [`TorquePole`] at π rad/s.
fn torque_pole(loads: PaperLoads, slope: f64) -> Result<TorquePole, RunError> {
    let speed = std::f64::consts::PI;
    let mut m = paper_flexible_rotor(RootFreedom::XAxis, speed, loads.blade_loads(1.0))?;
    m.hub_torque.slope = slope;
    // Krylov–Schur with its two-sided refinement: the dense path resolves a small
    // eigenvalue only to ~1e-8 absolute (ε times the stiff axial modes' scale)
    let mut o = AnalysisOptions {
        solver: Solver::KrylovSchur,
        ..AnalysisOptions::default()
    };
    o.linearize.formulation = Formulation::Consistent;
    o.free_rotation_only = true;
    if loads == PaperLoads::Follower {
        let (balanced, _, _) = balance_hub_torque(&m, &o)?;
        m = balanced;
    }
    let a = analyze(&m, &Include::ALL_PAPER, &o)?;
    let j = hub_stiffness(&m, &a).inertia;
    let pole = speed_pole(&a);
    let cf = slope / j;
    let sm = speed_mode(&m, &o)?;
    Ok(TorquePole {
        slope,
        speed,
        loads: match loads {
            PaperLoads::None => "none".into(),
            PaperLoads::Follower => "follower, balanced".into(),
            PaperLoads::ConstantDirection => "constant-direction".into(),
        },
        pole: pole.re,
        pole_imag: pole.im,
        closed_form: cf,
        relative_deviation: (cf != 0.0).then(|| (pole.re - cf).abs() / cf.abs()),
        first_order: sm.first_order_pole,
        first_order_deviation: (pole.re - sm.first_order_pole).abs() / sm.first_order_pole.abs(),
        quasi_static: sm.pole,
        quasi_static_deviation: (pole.re - sm.pole).abs() / sm.pole.abs(),
        inertia_growth: speed * sm.inertia_slope / sm.inertia,
        lag_inertia: -sm.lag_torque_slope / sm.inertia,
    })
}
