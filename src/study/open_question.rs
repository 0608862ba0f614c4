//! "The paper's open question": when are the free-rotation eigenvalues zero with all
//! of K_g, K_i, K_c kept? The all-four rows of Tables 4–6 are rerun with the
//! consistent formulation (follower cases balanced by a hub torque, so the freed rotor
//! is a relative equilibrium), and a speed-dependent hub torque Q(Ω) shows the pole a
//! speed controller is tuned on, (dQ/dΩ)/J.

use super::description::StudySpec;
use super::results::CaseResult;
use super::runner::{
    analyze, balance_hub_torque, driving_torque, hub_stiffness, model_for, rigid_rotation_mode,
    run_case, AnalysisError, AnalysisOptions,
};
use crate::linearize::inertia::{self, Motion};
use crate::linearize::{Formulation, Include};
use crate::model::rotor::RootFreedom;
use crate::model::samples::{paper_flexible_rotor, PaperLoads};
use crate::model::Model;
use crate::operating_point::solve;
use crate::transform::floating_frame::FloatingFrame;
use rayon::prelude::*;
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
    /// (dQ/dΩ)/J with J = φᵀMφ [1/s] (the hub torque law's slope only).
    pub closed_form: f64,
    /// Relative deviation from `closed_form`; `None` where that is zero (no slope).
    pub relative_deviation: Option<f64>,
    /// (dQ/dΩ)/(dH/dΩ) along the family of relative equilibria ([`speed_mode`]) [1/s].
    pub quasi_static: f64,
    pub quasi_static_deviation: f64,
    /// Ω dJ/dΩ / J: how much the deformation's growth with speed adds to the inertia.
    pub inertia_growth: f64,
}

/// The free-rotation speed mode of a rotor in closed form, from the family of its
/// relative equilibria: with the rotor speed Ω perturbed, the quasi-static operating
/// point moves along q(Ω), the hub torque changes by
/// `dQ/dΩ = (hub torque slope) + dQ_loads/dΩ` (the loads' torque about X changes with
/// the deformation) and the angular momentum about X, `H = J(Ω) Ω`, by
/// `dH/dΩ = J + Ω dJ/dΩ` (J = φᵀMφ of the deformed rotor). The pole of the speed
/// mode is `λ = (dQ/dΩ) / (dH/dΩ)`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct SpeedMode {
    /// Rotor speed Ω [rad/s].
    pub speed: f64,
    /// The hub torque law's slope [N·m·s/rad].
    pub slope: f64,
    /// dQ_loads/dΩ of the applied loads' torque about X [N·m·s/rad].
    pub load_torque_slope: f64,
    /// J = φᵀMφ [kg·m²].
    pub inertia: f64,
    /// dJ/dΩ [kg·m²·s/rad].
    pub inertia_slope: f64,
    /// dH/dΩ = J + Ω dJ/dΩ [kg·m²].
    pub momentum_slope: f64,
    /// (dQ/dΩ)/(dH/dΩ) [1/s].
    pub pole: f64,
}

/// [`SpeedMode`] of `model` (speed `model.spin.x`) by central differences of its
/// operating points at Ω ± h and Ω ± h/2, Richardson-extrapolated (error O(h⁴)),
/// h = 0.1 rad/s, Newton tolerance 1e-13 (the loads' torque changes by only
/// ~1e-7 of itself over 2h). The operating points are solved as in the analysis (hub locked).
pub fn speed_mode(model: &Model, opts: &AnalysisOptions) -> Result<SpeedMode, AnalysisError> {
    let model = &model_for(model, opts);
    let omega = model.spin.x;
    let at = |w: f64| -> Result<(f64, f64), AnalysisError> {
        let mut m = model.as_ref().clone();
        m.spin.x = w;
        let mut newton = opts.newton;
        newton.tolerance = newton.tolerance.min(1e-13);
        let op = solve(&m, &newton)?;
        // only the mass matrix is needed: J = φᵀMφ
        let ff = FloatingFrame::new(&m, &op.state, opts.linearize.blade_frames);
        let (mass, _, _) = inertia::matrices(&m, &ff, &op.state, &Motion::steady(&m, &op.state));
        let phi = rigid_rotation_mode(&m, &op);
        let mphi = mass.mul_vec(&phi);
        let j: f64 = phi.iter().zip(&mphi).map(|(a, b)| a * b).sum();
        // the lock's reaction about X balances the applied torque about X
        Ok((driving_torque(&op), j))
    };
    let h = 0.1;
    let d = |h: f64| -> Result<(f64, f64), AnalysisError> {
        let (qp, jp) = at(omega + h)?;
        let (qm, jm) = at(omega - h)?;
        Ok(((qp - qm) / (2.0 * h), (jp - jm) / (2.0 * h)))
    };
    let (q1, j1) = d(h)?;
    let (q2, j2) = d(h / 2.0)?;
    let dq = (4.0 * q2 - q1) / 3.0;
    let dj = (4.0 * j2 - j1) / 3.0;
    let (_, j) = at(omega)?;
    let dh = j + omega * dj;
    let slope = model.hub_torque.slope;
    Ok(SpeedMode {
        speed: omega,
        slope,
        load_torque_slope: dq,
        inertia: j,
        inertia_slope: dj,
        momentum_slope: dh,
        pole: (slope + dq) / dh,
    })
}

/// The speed-mode eigenvalue of a free-about-X analysis: the free rotation value of
/// largest magnitude (its partner is the rotor angle's zero) [1/s].
pub fn speed_pole(a: &crate::study::runner::Analysis) -> faer::c64 {
    a.free_rotation
        .iter()
        .copied()
        .max_by(|x, y| x.norm().total_cmp(&y.norm()))
        .unwrap_or_default()
}

/// The consistent reruns of the all-four rows of the flexible-rotor tables.
pub fn consistent_rows(
    studies: &[(String, StudySpec)],
    opts: &AnalysisOptions,
) -> Result<Vec<CaseResult>, AnalysisError> {
    let jobs: Vec<(&StudySpec, usize)> = studies
        .iter()
        .filter(|(_, s)| matches!(s.table, Some(4..=6)))
        .flat_map(|(_, s)| {
            s.cases
                .iter()
                .enumerate()
                .filter(|(_, c)| c.include.len() >= 4)
                .map(move |(i, _)| (s, i))
        })
        .collect();
    // independent cases in parallel, results in table/case order
    jobs.par_iter()
        .map(|&(s, i)| {
            let mut o = *opts;
            o.linearize.formulation = Formulation::Consistent;
            o.balance_hub_torque = true;
            run_case(s, i, &o)
        })
        .collect()
}

/// Q(Ω) poles for a few slopes on the unloaded and the axially loaded rotor at π rad/s.
pub fn torque_poles() -> Result<Vec<TorquePole>, AnalysisError> {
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
fn torque_pole(loads: PaperLoads, slope: f64) -> Result<TorquePole, AnalysisError> {
    let speed = std::f64::consts::PI;
    let mut m = paper_flexible_rotor(RootFreedom::XAxis, speed, loads.blade_loads(1.0))?;
    m.hub_torque.slope = slope;
    let mut o = AnalysisOptions {
        eigen_stall_limit_s: f64::INFINITY,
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
        quasi_static: sm.pole,
        quasi_static_deviation: (pole.re - sm.pole).abs() / sm.pole.abs(),
        inertia_growth: speed * sm.inertia_slope / sm.inertia,
    })
}
