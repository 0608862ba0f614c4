//! The free rotation mode in the time domain: Tables 4–5, the speed-controller pole
//! and two points of the Fig. 6 sweep, each linear prediction against the nonlinear
//! model started at the operating point and perturbed along the predicted mode.
//!
//! Starts: the consistent formulation's checks start along its eigenvector (an
//! eigenvector of the nonlinear model's own tangent, normalized to speed ε, the rigid
//! rotor angle removed). The paper formulation's eigenvectors, taken as they are,
//! start stiff torsion and bending transients (10³ rad/s²: their blade components
//! belong to an inexact linearization); its checks start from the rotor angle and
//! speed (θ₀, ε) of its mode, realized as the model's relative equilibrium at
//! Ω₀ ± ε turned by ±θ₀ ([`neighbour_start`]). Every prediction is drawn from the
//! measured (θ₀, Ω₀).
//!
//! What is measured: the rotor angle θ = ψ − Ω₀t and speed Ω = ω_Hx − Ω₀ relative to
//! the steady spin (rotating hub frame), from which the pair `Ω̇ = kθ + dΩ` is
//! identified ([`fit::rotor_pair`]); its eigenvalues are the measured free-rotation
//! pair. Responses are the odd part `(run(+ε) − run(−ε))/2`, free of the even
//! nonlinear terms and of any drift of the unperturbed state. The predicted curves are
//! the 2×2 responses `θ = A e^{λ₁t} + B e^{λ₂t}` of each formulation's pair from the
//! same initial (θ, Ω).

use super::{check_options, prepare_cached, Check, CheckError, History, Identified, Prepared};
use crate::analysis::{driving_torque, hub_stiffness};
use crate::integrate::experiment::{steady, Amplitude, Kinematics, Record, Run};
use crate::integrate::fit;
use crate::integrate::probe::Signal;
use crate::integrate::{Equations, StepParams};
use crate::linearize::{Formulation, Include};
use crate::model::beam_euler::KgLength;
use crate::model::rotor::RootFreedom;
use crate::model::samples::{paper_flexible_rotor, PaperLoads};
use crate::model::Model;
use crate::operating_point::OperatingPointCache;
use crate::transform::rotation_symmetry::rigid_rotation_mode;
use faer::c64;

/// Time step [s], duration [s], ε [rad/s] and ρ∞ of the free-rotation experiments.
///
/// ρ∞ = 0.5 damps within a few steps the stiff transients (torsion and axial modes,
/// 10³–10⁴ rad/s) that a start along an eigenvector of the paper's linearization
/// excites (it is not an eigenvector of the nonlinear model's tangent), and the
/// hub-against-blades oscillation of an unbalanced release; the free-rotation pair
/// (|λ|h ≤ 0.01) is unaffected (algorithmic damping O((λh)³)).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FreeRotationSettings {
    pub step: f64,
    pub duration: f64,
    /// Speed perturbation ε [rad/s].
    pub epsilon: f64,
    pub rho_inf: f64,
    /// Duration [s] and time step [s] of the unbalanced run: the released hub
    /// first accelerates at ~1.3e4 rad/s² against the blades' edgewise stiffness,
    /// which Newton follows only with h ≲ 2 ms.
    pub unbalanced_duration: f64,
    pub unbalanced_step: f64,
}

impl Default for FreeRotationSettings {
    fn default() -> Self {
        Self {
            step: 1e-2,
            duration: 20.0,
            epsilon: 1e-3,
            rho_inf: 0.5,
            unbalanced_duration: 2.0,
            unbalanced_step: 2e-3,
        }
    }
}

/// Fraction of the duration left out at the start of the pair's fit.
pub const SETTLE: f64 = 0.05;

fn kinematics_of(f: Formulation) -> Kinematics {
    match f {
        Formulation::Paper => Kinematics::VelocityLevel,
        Formulation::Consistent => Kinematics::RotatingReference,
    }
}

/// The free-rotation pair of an analysis, the non-negative one first (`[λ₊, λ₋]`).
fn pair(p: &Prepared) -> [c64; 2] {
    let mut f = p.analysis.free_rotation.clone();
    f.sort_by(|a, b| (b.re + b.im).total_cmp(&(a.re + a.im)));
    [f[0], f[f.len() - 1]]
}

/// The identified pair and the run it came from.
struct Measured {
    run: Run,
    fit: fit::PairFit,
    /// The fit window [s].
    window: [f64; 2],
    theta0: f64,
    omega0: f64,
}

impl Measured {
    fn nearest(&self, target: c64) -> (c64, [f64; 2]) {
        let e = &self.fit.eigenvalues;
        let (a, b) = (c64::new(e[0][0], e[0][1]), c64::new(e[1][0], e[1][1]));
        if (a - target).norm() <= (b - target).norm() {
            (a, self.fit.std_error[0])
        } else {
            (b, self.fit.std_error[1])
        }
    }
}

/// The start of a free-rotation experiment: the rotor in steady spin at Ω₀ + δΩ —
/// its relative equilibrium at that speed (the operating point solved with the hub
/// locked, the hub torque law kept centred on Ω₀), released — and turned rigidly by
/// δθ about X (an exact symmetry). The blades start in their quasi-static shape for
/// the new speed, so the start lies on the slow manifold of every formulation's
/// model: no blade vibration is excited beyond the O(λ/ω_blade) lag. State and
/// velocities.
fn neighbour_start(
    p: &Prepared,
    dtheta: f64,
    domega: f64,
) -> Result<(crate::kinematics::floating_frame::State, Vec<f64>), CheckError> {
    let mut m = p.model.clone();
    let omega = m.spin.x;
    m.hub_torque.reference_speed = Some(m.hub_torque.reference_speed.unwrap_or(omega));
    m.spin.x = omega + domega;
    let newton = crate::operating_point::NewtonParams {
        tolerance: 1e-13,
        ..Default::default()
    };
    let op =
        crate::operating_point::solve(&m, &newton).map_err(|e| CheckError::Integrate(e.into()))?;
    let (state, v) = steady(&m, &op);
    let phi0 = rigid_rotation_mode(&m, &op);
    let eq = Equations::new(&p.model, op.constraints.clone());
    let dq: Vec<f64> = phi0.iter().map(|x| x * dtheta).collect();
    Ok((eq.advance(&state, &dq), v))
}

/// Runs the free-rotation experiment of a mode, its eigenvector normalized to speed ε,
/// as `(run(+) − run(−))/2`, sampled every step (no blade vibration aliases into the
/// slow pair), and identifies the pair. With `remove_rotor_angle` (the consistent
/// formulation) the start is ε × the eigenvector with the rigid rotor angle removed;
/// otherwise (the paper formulation) the mode's rotor angle and speed (θ₀, ε) on the
/// relative equilibrium at the neighbouring speed ([`neighbour_start`]).
fn excite(
    p: &Prepared,
    target: c64,
    formulation: Formulation,
    remove_rotor_angle: bool,
    s: &FreeRotationSettings,
) -> Result<Measured, CheckError> {
    let i = p.nearest(target)?;
    let dof = 6 * p.model.hub + 3;
    let m = p.perturbation(
        i,
        s.epsilon,
        Amplitude::Velocity { dof },
        kinematics_of(formulation),
        remove_rotor_angle,
    );
    let (theta0, omega0) = (m.dq[dof], m.dv[dof]);
    let record = Record {
        duration: s.duration,
        every: 1,
        signals: vec![Signal::RotorAngle, Signal::RotorSpeed],
        invariants: false,
    };
    let params = StepParams {
        step: s.step,
        rho_inf: s.rho_inf,
        ..StepParams::default()
    };
    // the two runs are independent: in parallel (each on one worker, the same
    // numbers for any thread count)
    let (plus, minus) = if remove_rotor_angle {
        // the consistent formulation: along its eigenvector (of the model's own
        // tangent: no release transient)
        let neg = |x: &[f64]| x.iter().map(|v| -v).collect::<Vec<f64>>();
        let (a, b) = rayon::join(
            || p.run(&m.dq, &m.dv, params, &record),
            || p.run(&neg(&m.dq), &neg(&m.dv), params, &record),
        );
        (a?, b?)
    } else {
        let side = |sign: f64| -> Result<Run, CheckError> {
            let (st, v) = neighbour_start(p, sign * theta0, sign * omega0)?;
            p.run_from(&st, &v, sign * theta0, params, &record)
        };
        let (a, b) = rayon::join(|| side(1.0), || side(-1.0));
        (a?, b?)
    };
    let mut run = plus.clone();
    for ((_, a), (_, b)) in run.signals.iter_mut().zip(&minus.signals) {
        a.iter_mut().zip(b).for_each(|(x, y)| *x = 0.5 * (*x - y));
    }
    run.stats.steps += minus.stats.steps;
    run.stats.iterations += minus.stats.iterations;
    run.stats.factorizations += minus.stats.factorizations;
    let th = run.signal(&Signal::RotorAngle).expect("recorded");
    let om = run.signal(&Signal::RotorSpeed).expect("recorded");
    // the release's transient (a step torque on the hub's small own inertia, damped
    // by ρ∞ within a few tenths of a second) is left out of the fit
    let i0 = run
        .time
        .iter()
        .position(|&t| t >= SETTLE * s.duration)
        .unwrap_or(0);
    let fit = fit::rotor_pair(&run.time[i0..], &th[i0..], &om[i0..])?;
    let window = [run.time[i0], run.time[run.time.len() - 1]];
    Ok(Measured {
        window,
        theta0: th[0],
        omega0: om[0],
        fit,
        run,
    })
}

/// `θ(t) = A e^{λ₁t} + B e^{λ₂t}` (and Ω = θ̇) of the pair from (θ₀, Ω₀).
fn pair_curves(l: [c64; 2], theta0: f64, omega0: f64, time: &[f64]) -> (Vec<f64>, Vec<f64>) {
    let (l1, l2) = (l[0], l[1]);
    let one = c64::new(1.0, 0.0);
    if (l1 - l2).norm() <= 1e-12 * (one + l1.norm()).norm() {
        // double root: θ = (θ₀ + (Ω₀ − λθ₀)t) e^{λt}
        let th = time
            .iter()
            .map(|&t| ((one * theta0 + (one * omega0 - l1 * theta0) * t) * (l1 * t).exp()).re)
            .collect();
        let om = time
            .iter()
            .map(|&t| {
                let c = one * omega0 - l1 * theta0;
                ((c + l1 * (one * theta0 + c * t)) * (l1 * t).exp()).re
            })
            .collect();
        return (th, om);
    }
    let b = (one * omega0 - l1 * theta0) / (l2 - l1);
    let a = one * theta0 - b;
    let th = time
        .iter()
        .map(|&t| (a * (l1 * t).exp() + b * (l2 * t).exp()).re)
        .collect();
    let om = time
        .iter()
        .map(|&t| (a * l1 * (l1 * t).exp() + b * l2 * (l2 * t).exp()).re)
        .collect();
    (th, om)
}

/// The speed history with each labelled pair's prediction.
fn speed_history(m: &Measured, predictions: &[(String, [c64; 2])], log_scale: bool) -> History {
    pair_history(
        m,
        predictions,
        log_scale,
        Signal::RotorSpeed,
        "rotor speed deviation Ω − Ω₀ (rad/s, hub frame)",
    )
}

/// The rotor-angle history with each labelled pair's prediction.
fn angle_history(m: &Measured, predictions: &[(String, [c64; 2])], log_scale: bool) -> History {
    pair_history(
        m,
        predictions,
        log_scale,
        Signal::RotorAngle,
        "rotor angle deviation ψ − Ω₀t (rad, hub frame)",
    )
}

/// The recorded `signal` (rotor angle or speed) with the same quantity of each
/// labelled pair's prediction ([`pair_curves`]).
fn pair_history(
    m: &Measured,
    predictions: &[(String, [c64; 2])],
    log_scale: bool,
    signal: Signal,
    label: &str,
) -> History {
    let time = m.run.time.clone();
    let speed = matches!(signal, Signal::RotorSpeed);
    History {
        label: label.into(),
        measured: m.run.signal(&signal).expect("recorded").to_vec(),
        predicted: predictions
            .iter()
            .map(|(name, l)| {
                let (angle, omega) = pair_curves(*l, m.theta0, m.omega0, &time);
                (name.clone(), if speed { omega } else { angle })
            })
            .collect(),
        log_scale,
        time,
    }
}

/// A pair for a legend: four decimals, small parts in scientific notation, parts
/// below 1e-6 of the value left out.
fn fmt_pair(l: [c64; 2]) -> String {
    let r = |x: f64| {
        if x.abs() >= 0.01 {
            format!("{x:.4}")
        } else {
            format!("{x:.3e}")
        }
    };
    let one = |z: c64| {
        let tiny = 1e-6 * z.norm();
        match (z.re.abs() <= tiny, z.im.abs() <= tiny) {
            (true, true) => "0".to_string(),
            (false, true) => r(z.re),
            (true, false) => format!("{}i", r(z.im)),
            (false, false) => format!(
                "{}{}{}i",
                r(z.re),
                if z.im < 0.0 { "−" } else { "+" },
                r(z.im.abs())
            ),
        }
    };
    format!("{}, {}", one(l[0]), one(l[1]))
}

fn finish(mut c: Check, m: &Measured, s: &FreeRotationSettings, history: History) -> Check {
    c.time_step = s.step;
    c.duration = s.duration;
    c.epsilon = s.epsilon;
    c.epsilon_unit = "rad/s (speed), ±ε runs".into();
    c.identified = Some(Identified {
        k: m.fit.k,
        std_error_k: m.fit.std_error_k,
        d: m.fit.d,
        std_error_d: m.fit.std_error_d,
        window: m.window,
    });
    c.history = history;
    c
}

/// Table 5 at π rad/s (follower loads): the paper formulation's ±0.7598 against the
/// balanced paper model, the consistent formulation's rotor-angle zero and speed pole
/// against the balanced consistent model, and the unbalanced paper model's angular
/// acceleration against Q/J.
pub fn table5(s: &FreeRotationSettings) -> Result<Vec<Check>, CheckError> {
    table5_with(s, &OperatingPointCache::new())
}

/// [`table5`] with its operating points from `cache` (bitwise the same checks).
pub fn table5_with(
    s: &FreeRotationSettings,
    cache: &OperatingPointCache,
) -> Result<Vec<Check>, CheckError> {
    let omega = std::f64::consts::PI;
    let model = paper_flexible_rotor(
        RootFreedom::XAxis,
        omega,
        PaperLoads::Follower.blade_loads(1.0),
    )?;
    let prep = |f: Formulation, kg: KgLength| {
        prepare_cached(
            &model,
            &Include::ALL_PAPER,
            &check_options(f, kg, true),
            Some(cache),
        )
    };
    // the unbalanced run is independent of the balanced ones
    let ((paper, consistent), unbalanced) = rayon::join(
        || {
            rayon::join(
                || prep(Formulation::Paper, KgLength::Reference),
                || prep(Formulation::Consistent, KgLength::Current),
            )
        },
        || unbalanced(&model, s, cache),
    );
    let (paper, consistent) = (paper?, consistent?);
    let (lp, lc) = (pair(&paper), pair(&consistent));
    let case =
        "Table 5, follower loads, π rad/s, free about X, all four terms, driving torque balanced";
    let preds = |lp: [c64; 2], lc: [c64; 2]| {
        vec![
            (format!("paper formulation: {}", fmt_pair(lp)), lp),
            (format!("consistent: {}", fmt_pair(lc)), lc),
        ]
    };
    let mut out = vec![];
    let (mp, mc) = rayon::join(
        || excite(&paper, lp[0], Formulation::Paper, false, s),
        || excite(&consistent, lc[0], Formulation::Consistent, true, s),
    );
    let (mp, mc) = (mp?, mc?);
    // the paper's pair on the paper model
    let (meas, err) = mp.nearest(lp[0]);
    let c = Check::new(
        "5",
        case,
        Formulation::Paper,
        "free-rotation pair (rotor angle and speed, hub frame), the growing eigenvalue",
        lp[0],
        meas,
        err,
        0.01,
    );
    out.push(finish(c, &mp, s, angle_history(&mp, &preds(lp, lc), true)));
    // the consistent pair on the consistent model
    let (meas, err) = mc.nearest(lc[0]);
    let c = Check::new(
        "5",
        case,
        Formulation::Consistent,
        "speed pole of the free-rotation pair (rotor speed, hub frame)",
        lc[0],
        meas,
        err,
        0.01,
    );
    out.push(finish(c, &mc, s, speed_history(&mc, &preds(lp, lc), false)));
    let (meas, err) = mc.nearest(lc[1]);
    // a zero is checked against an absolute bound: 1 % of the paper's value
    let c = Check::new(
        "5",
        case,
        Formulation::Consistent,
        "rotor-angle eigenvalue of the free-rotation pair (hub frame)",
        lc[1],
        meas,
        err,
        0.01 * lp[0].norm(),
    );
    out.push(finish(c, &mc, s, angle_history(&mc, &preds(lp, lc), false)));
    out.push(unbalanced?);
    Ok(out)
}

/// The paper's procedure taken literally: the hub released without balancing the
/// in-plane loads' driving torque Q; the rotor accelerates at Q/J (J = φᵀMφ about X),
/// measured as the slope of a quadratic fit of the speed deviation.
fn unbalanced(
    model: &Model,
    s: &FreeRotationSettings,
    cache: &OperatingPointCache,
) -> Result<Check, CheckError> {
    let p = prepare_cached(
        model,
        &Include::ALL_PAPER,
        &check_options(Formulation::Paper, KgLength::Reference, false),
        Some(cache),
    )?;
    let q = driving_torque(&p.analysis.op);
    let j = hub_stiffness(&p.model, &p.analysis).inertia;
    let predicted = q / j;
    let n = p.model.dof_count();
    let record = Record {
        duration: s.unbalanced_duration,
        every: 2,
        signals: vec![Signal::RotorAngle, Signal::RotorSpeed],
        invariants: false,
    };
    let params = StepParams {
        step: s.unbalanced_step,
        rho_inf: s.rho_inf,
        ..StepParams::default()
    };
    let run = p.run(&vec![0.0; n], &vec![0.0; n], params, &record)?;
    let om = run.signal(&Signal::RotorSpeed).expect("recorded");
    let f = fit::polynomial(&run.time, om, 2)?;
    let mut c = Check::new(
        "5",
        "Table 5, follower loads, π rad/s, the paper's procedure: hub released with the driving torque unbalanced",
        Formulation::Paper,
        "angular acceleration of the rotor [rad/s²] (slope of the speed deviation), against Q/J",
        c64::new(predicted, 0.0),
        c64::new(f.coefficients[1], 0.0),
        [f.std_error[1], 0.0],
        0.01,
    );
    c.time_step = params.step;
    c.duration = s.unbalanced_duration;
    c.epsilon = 0.0;
    c.epsilon_unit = "none (the released operating point itself)".into();
    let time = run.time.clone();
    c.history = History {
        label: "rotor speed deviation Ω − Ω₀ (rad/s, hub frame)".into(),
        measured: om.to_vec(),
        predicted: vec![(
            format!("Q/J = {predicted:.3} rad/s²"),
            time.iter().map(|t| predicted * t).collect(),
        )],
        log_scale: false,
        time,
    };
    Ok(c)
}

/// Table 4 at π rad/s (no loads): the paper formulation's ±0.0072i (all four terms,
/// K_g on the reference length) against the paper model's rotor speed.
pub fn table4(s: &FreeRotationSettings) -> Result<Check, CheckError> {
    table4_with(s, &OperatingPointCache::new())
}

/// [`table4`] with its operating point from `cache` (bitwise the same check).
pub fn table4_with(
    s: &FreeRotationSettings,
    cache: &OperatingPointCache,
) -> Result<Check, CheckError> {
    let model = paper_flexible_rotor(
        RootFreedom::XAxis,
        std::f64::consts::PI,
        PaperLoads::None.blade_loads(1.0),
    )?;
    let paper = prepare_cached(
        &model,
        &Include::ALL_PAPER,
        &check_options(Formulation::Paper, KgLength::Reference, false),
        Some(cache),
    )?;
    let lp = pair(&paper);
    let m = excite(&paper, lp[0], Formulation::Paper, false, s)?;
    let (meas, err) = m.nearest(lp[0]);
    let c = Check::new(
        "4",
        "Table 4, no loads, π rad/s, free about X, all four terms",
        Formulation::Paper,
        "free-rotation pair (rotor angle and speed, hub frame), the eigenvalue of positive imaginary part",
        lp[0],
        meas,
        err,
        0.01,
    );
    let preds = vec![
        (format!("paper formulation: {}", fmt_pair(lp)), lp),
        ("neutral: 0, 0".to_string(), [c64::new(0.0, 0.0); 2]),
    ];
    Ok(finish(c, &m, s, speed_history(&m, &preds, false)))
}

/// The speed-controller pole: the paper's unloaded rotor at π rad/s with a hub torque
/// law of slope dQ/dΩ = `slope` [N·m·s/rad], consistent formulation.
pub fn speed_controller(slope: f64, s: &FreeRotationSettings) -> Result<Check, CheckError> {
    speed_controller_with(slope, s, &OperatingPointCache::new())
}

/// [`speed_controller`] with its operating point from `cache` (bitwise the same
/// check).
pub fn speed_controller_with(
    slope: f64,
    s: &FreeRotationSettings,
    cache: &OperatingPointCache,
) -> Result<Check, CheckError> {
    let mut model = paper_flexible_rotor(
        RootFreedom::XAxis,
        std::f64::consts::PI,
        PaperLoads::None.blade_loads(1.0),
    )?;
    model.hub_torque.slope = slope;
    let p = prepare_cached(
        &model,
        &Include::ALL_PAPER,
        &check_options(Formulation::Consistent, KgLength::Current, false),
        Some(cache),
    )?;
    let l = pair(&p);
    // the pole is the non-zero value
    let pole = if l[0].norm() >= l[1].norm() {
        l[0]
    } else {
        l[1]
    };
    let m = excite(&p, pole, Formulation::Consistent, true, s)?;
    let (meas, err) = m.nearest(pole);
    let j = hub_stiffness(&p.model, &p.analysis).inertia;
    let c = Check::new(
        "torque law",
        &format!(
            "unloaded rotor, π rad/s, hub torque law dQ/dΩ = {slope} N·m·s/rad ((dQ/dΩ)/J = {:.5} 1/s)",
            slope / j
        ),
        Formulation::Consistent,
        "speed pole (rotor speed, hub frame)",
        pole,
        meas,
        err,
        0.01,
    );
    let preds = vec![(format!("consistent: {}", fmt_pair(l)), l)];
    Ok(finish(c, &m, s, speed_history(&m, &preds, true)))
}

/// A Fig. 6 sweep point (follower loads, all four terms) at `rpm`: the paper model's
/// free-rotation pair against the paper formulation with K_g on the reference and on
/// the current length, and the consistent model's speed pole against the consistent
/// formulation. The driving torque is balanced in both models.
pub fn figure6_point(rpm: f64, s: &FreeRotationSettings) -> Result<Vec<Check>, CheckError> {
    figure6_point_with(rpm, s, &OperatingPointCache::new())
}

/// [`figure6_point`] with its operating points from `cache` (bitwise the same
/// checks).
pub fn figure6_point_with(
    rpm: f64,
    s: &FreeRotationSettings,
    cache: &OperatingPointCache,
) -> Result<Vec<Check>, CheckError> {
    let omega = rpm * std::f64::consts::PI / 30.0;
    let model = paper_flexible_rotor(
        RootFreedom::XAxis,
        omega,
        PaperLoads::Follower.blade_loads(1.0),
    )?;
    let inc = Include::ALL_PAPER;
    // the two K_g lengths linearize the same operating points (shared through the
    // cache); the three analyses are independent and run in parallel
    let prep = |f: Formulation, kg: KgLength| {
        prepare_cached(&model, &inc, &check_options(f, kg, true), Some(cache))
    };
    let (reference, (current, consistent)) = rayon::join(
        || prep(Formulation::Paper, KgLength::Reference),
        || {
            rayon::join(
                || prep(Formulation::Paper, KgLength::Current),
                || prep(Formulation::Consistent, KgLength::Current),
            )
        },
    );
    let (reference, current, consistent) = (reference?, current?, consistent?);
    let (lr, lcur, lc) = (pair(&reference), pair(&current), pair(&consistent));
    let case = format!(
        "Fig. 6 sweep point, {rpm} rpm, follower loads, all four terms, driving torque balanced"
    );
    let preds = vec![
        (format!("paper, K_g on L₀: {}", fmt_pair(lr)), lr),
        (format!("paper, K_g on l: {}", fmt_pair(lcur)), lcur),
        (format!("consistent: {}", fmt_pair(lc)), lc),
    ];
    let (mp, mc) = rayon::join(
        || excite(&reference, lr[0], Formulation::Paper, false, s),
        || excite(&consistent, lc[0], Formulation::Consistent, true, s),
    );
    let (mp, mc) = (mp?, mc?);
    let mut out = vec![];
    for (name, l) in [("reference length L₀", lr), ("current length l", lcur)] {
        let (meas, err) = mp.nearest(l[0]);
        let c = Check::new(
            "fig6",
            &case,
            Formulation::Paper,
            &format!("free-rotation pair (hub frame), K_g on the {name}"),
            l[0],
            meas,
            err,
            0.01,
        );
        out.push(finish(c, &mp, s, speed_history(&mp, &preds, true)));
    }
    let (meas, err) = mc.nearest(lc[0]);
    let c = Check::new(
        "fig6",
        &case,
        Formulation::Consistent,
        "speed pole of the free-rotation pair (rotor speed, hub frame)",
        lc[0],
        meas,
        err,
        0.01,
    );
    out.push(finish(c, &mc, s, speed_history(&mc, &preds, false)));
    Ok(out)
}
