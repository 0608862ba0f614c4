//! "The paper's open question": when are the free-rotation eigenvalues zero with all
//! of K_g, K_i, K_c kept? The all-four rows of Tables 4–6 are rerun with the
//! consistent formulation (follower cases balanced by a hub torque, so the freed rotor
//! is a relative equilibrium), and a speed-dependent hub torque Q(Ω) shows the pole a
//! speed controller is tuned on, (dQ/dΩ)/J.

use super::description::StudySpec;
use super::results::CaseResult;
use super::runner::{analyze, hub_stiffness, run_case, AnalysisError, AnalysisOptions};
use crate::linearize::{Formulation, Include};
use crate::model::rotor::RootFreedom;
use crate::model::samples::{paper_flexible_rotor, PaperLoads};
use serde::Serialize;

/// One Q(Ω) experiment: the computed pole against its closed form.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct TorquePole {
    /// dQ/dΩ [N·m·s/rad].
    pub slope: f64,
    /// Rotor speed [rad/s].
    pub speed: f64,
    pub loads: String,
    /// Computed pole [1/s] (real part; imaginary part below).
    pub pole: f64,
    pub pole_imag: f64,
    /// (dQ/dΩ)/J with J = φᵀMφ [1/s].
    pub closed_form: f64,
    pub relative_deviation: f64,
}

/// The consistent reruns of the all-four rows of the flexible-rotor tables.
pub fn consistent_rows(
    studies: &[(String, StudySpec)],
    opts: &AnalysisOptions,
) -> Result<Vec<CaseResult>, AnalysisError> {
    let mut out = vec![];
    for (_, s) in studies {
        if !matches!(s.table, Some(4..=6)) {
            continue;
        }
        for (i, c) in s.cases.iter().enumerate() {
            if c.include.len() < 4 {
                continue;
            }
            let mut o = *opts;
            o.linearize.formulation = Formulation::Consistent;
            o.balance_hub_torque = true;
            out.push(run_case(s, i, &o)?);
        }
    }
    Ok(out)
}

/// Q(Ω) poles for a few slopes on the unloaded and the axially loaded rotor at π rad/s.
pub fn torque_poles() -> Result<Vec<TorquePole>, AnalysisError> {
    let mut out = vec![];
    for loads in [PaperLoads::None, PaperLoads::ConstantDirection] {
        for slope in [-2.0e4, -5.0e3, 3.0e3] {
            let speed = std::f64::consts::PI;
            let mut m = paper_flexible_rotor(RootFreedom::XAxis, speed, loads.blade_loads(1.0))?;
            m.hub_torque.slope = slope;
            let mut o = AnalysisOptions {
                eigen_stall_limit_s: f64::INFINITY,
                ..AnalysisOptions::default()
            };
            o.linearize.formulation = Formulation::Consistent;
            o.free_rotation_only = true;
            let a = analyze(&m, &Include::ALL_PAPER, &o)?;
            let j = hub_stiffness(&m, &a).inertia;
            let pole = a
                .free_rotation
                .iter()
                .copied()
                .max_by(|x, y| x.norm().total_cmp(&y.norm()))
                .unwrap_or_default();
            let cf = slope / j;
            out.push(TorquePole {
                slope,
                speed,
                loads: match loads {
                    PaperLoads::None => "none".into(),
                    PaperLoads::Follower => "follower".into(),
                    PaperLoads::ConstantDirection => "constant-direction".into(),
                },
                pole: pole.re,
                pole_imag: pole.im,
                closed_form: cf,
                relative_deviation: (pole.re - cf).abs() / cf.abs(),
            });
        }
    }
    Ok(out)
}
