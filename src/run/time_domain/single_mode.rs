//! Checks of single modes against the nonlinear simulation: the rigid body of
//! Table 1 (Euler equations) and the lowest flap and edge modes of the flexible rotor.

use super::{
    check_options, modal_curve, nearest_component, prepare, Check, CheckError, History, Variation,
};
use crate::integrate::experiment::{Amplitude, Kinematics, ModePerturbation, Record, Run};
use crate::integrate::fit;
use crate::integrate::probe::Signal;
use crate::integrate::StepParams;
use crate::linearize::{Formulation, Include};
use crate::model::beam_euler::KgLength;
use crate::model::rotor::RootFreedom;
use crate::model::samples::{paper_flexible_rotor, rigid_body, BodyFreedom, PaperLoads};
use crate::model::Model;
use faer::c64;
use nalgebra::Vector3;

/// The single rigid body of Table 1 (J = (5.7, 3.3, 1.9) kg·m², |ω| = π rad/s about
/// `axis`): the nonzero eigenvalue pair from the Euler equations, measured on the
/// body-frame angular velocity after an ε-perturbation along the eigenvector
/// (velocity-level rotations, the paper's formulation, R_i only).
pub fn rigid_body_check(axis: usize) -> Result<Check, CheckError> {
    let mut w = Vector3::zeros();
    w[axis] = std::f64::consts::PI;
    let model = rigid_body(1.0, [5.7, 3.3, 1.9], w, BodyFreedom::Free)?;
    let p = prepare(
        &model,
        &Include::RI,
        &check_options(Formulation::Paper, KgLength::Reference, false),
    )?;
    // the non-zero pair: largest |λ| among the free-rotation values, Im ≥ 0, Re ≥ 0
    let s = &p.analysis.spectrum;
    let i = (0..s.eigenvalues.len())
        .filter(|&i| s.eigenvalues[i].im >= 0.0 && s.eigenvalues[i].re >= -1e-12)
        .max_by(|&a, &b| s.eigenvalues[a].norm().total_cmp(&s.eigenvalues[b].norm()))
        .ok_or_else(|| CheckError::NoMode("rigid-body pair".into()))?;
    let lambda = s.eigenvalues[i];
    let real = lambda.im.abs() < 1e-9 * lambda.norm();
    let params = StepParams {
        step: 5e-3,
        ..StepParams::default()
    };
    let duration = if real { 6.0 } else { 8.0 };
    // ε on the largest angular-velocity component of the mode
    let base = p.perturbation(
        i,
        1.0,
        Amplitude::LargestPosition,
        Kinematics::VelocityLevel,
        false,
    );
    let comp = (3..6)
        .max_by(|&a, &b| base.w[a].norm().total_cmp(&base.w[b].norm()))
        .expect("three components");
    let signal = Signal::AngularVelocity {
        body: 0,
        axis: comp - 3,
    };
    let measure = |eps: f64| -> Result<(Run, ModePerturbation, fit::Component), CheckError> {
        let m = p.perturbation(
            i,
            eps,
            Amplitude::Velocity { dof: comp },
            Kinematics::VelocityLevel,
            false,
        );
        let record = Record {
            duration,
            every: 2,
            signals: vec![signal],
            invariants: false,
        };
        let run = p.run(&m.dq, &m.dv, params, &record)?;
        let y = run.signal(&signal).expect("recorded");
        let f = fit::modal(&run.time, y, 2)?;
        let c = *nearest_component(&f, lambda);
        Ok((run, m, c))
    };
    // the growing mode reaches e^{10.5} ε in 6 s: ε = 1e-8 rad/s stays linear
    let eps = 1e-8;
    let (run, m, c) = measure(eps)?;
    let (_, _, c10) = measure(10.0 * eps)?;
    let names = ["x", "y", "z"];
    let mut check = Check::new(
        "1",
        &format!(
            "rigid body, J = (5.7, 3.3, 1.9) kg·m², spin π rad/s about {}",
            names[axis]
        ),
        Formulation::Paper,
        &format!(
            "{} of the body-frame angular velocity ω_{}",
            if real {
                "growth rate"
            } else {
                "precession frequency"
            },
            names[comp - 3]
        ),
        lambda,
        c.lambda(),
        c.std_error,
        if real { 0.01 } else { 0.001 },
    );
    check.time_step = params.step;
    check.duration = duration;
    check.epsilon = eps;
    check.epsilon_unit = "rad/s".into();
    check.variations = vec![Variation {
        parameter: "epsilon".into(),
        value: 10.0 * eps,
        measured: c10.lambda,
    }];
    let reference = p.reference();
    let cm = reference.linear(&p.model, &signal, &m.z, &m.w);
    check.history = History {
        label: format!("ω_{} − ω₀ (rad/s, body frame)", names[comp - 3]),
        measured: run.signal(&signal).expect("recorded").to_vec(),
        predicted: vec![(
            format!("linear, λ = {:.4}{:+.4}i", lambda.re, lambda.im),
            modal_curve(cm, lambda, &run.time),
        )],
        log_scale: real,
        time: run.time,
    };
    Ok(check)
}

/// Which blade mode.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum BladeMode {
    /// The lowest mode whose blade translations are mostly out of plane (along X).
    Flap,
    /// The lowest mode whose blade translations are mostly in plane (chordwise).
    Edge,
}

/// Share of the blade nodes' translation in ψ-rotated hub components
/// (0 = along X, out of plane; 2 = chordwise, in plane).
fn blade_share(model: &Model, z: &[c64], comp: usize) -> f64 {
    let (mut part, mut total) = (0.0, 0.0);
    for (k, b) in model.bodies.iter().enumerate() {
        if b.blade.is_some() {
            for j in 0..3 {
                let w = z[6 * k + j].norm_sqr();
                total += w;
                if j == comp {
                    part += w;
                }
            }
        }
    }
    part / total.max(f64::MIN_POSITIVE)
}

/// The flexible rotor of Table 4 (free about X, no loads, π rad/s): the lowest flap or
/// edge mode's rotating-frame frequency from the blade-frame tip deflection after an
/// ε-perturbation along its eigenvector, at three time steps (h, h/2, h/4: the
/// observed order and the Richardson extrapolation `(4 f(h/4) − f(h/2))/3`, which is
/// the measured value).
pub fn blade_mode_check(mode: BladeMode, formulation: Formulation) -> Result<Check, CheckError> {
    let model = paper_flexible_rotor(
        RootFreedom::XAxis,
        std::f64::consts::PI,
        PaperLoads::None.blade_loads(1.0),
    )?;
    let kinematics = match formulation {
        Formulation::Paper => Kinematics::VelocityLevel,
        Formulation::Consistent => Kinematics::RotatingReference,
    };
    let p = prepare(
        &model,
        &Include::ALL_PAPER,
        &check_options(formulation, KgLength::Reference, false),
    )?;
    let s = &p.analysis.spectrum;
    let comp = match mode {
        BladeMode::Flap => 0,
        BladeMode::Edge => 2,
    };
    let i = (0..s.eigenvalues.len())
        .filter(|&i| s.eigenvalues[i].im > 1.0 && s.vectors[i].len() == p.model.dof_count())
        .filter(|&i| blade_share(&p.model, &s.vectors[i], comp) > 0.5)
        .min_by(|&a, &b| s.eigenvalues[a].im.total_cmp(&s.eigenvalues[b].im))
        .ok_or_else(|| CheckError::NoMode(format!("{mode:?} blade mode")))?;
    let lambda = s.eigenvalues[i];
    let eps = 1e-4;
    let m = p.perturbation(i, eps, Amplitude::LargestPosition, kinematics, false);
    let reference = p.reference();
    // the blade whose tip moves most in this mode (cyclic pairs may leave one at rest)
    let axis = if mode == BladeMode::Flap { 2 } else { 1 };
    let blade = (0..reference.tips.len())
        .max_by(|&a, &b| {
            let c = |bl| reference.linear(&p.model, &Signal::Tip { blade: bl, axis }, &m.z, &m.w);
            c(a).norm().total_cmp(&c(b).norm())
        })
        .unwrap_or(0);
    let signal = Signal::Tip { blade, axis };
    let periods = 3.0;
    let duration = periods * 2.0 * std::f64::consts::PI / lambda.im;
    // ωh = 0.12 at the coarsest step
    let h0 = 0.12 / lambda.im;
    let mut values = vec![];
    let mut last: Option<Run> = None;
    for k in 0..3 {
        let h = h0 / f64::powi(2.0, k);
        let params = StepParams {
            step: h,
            ..StepParams::default()
        };
        let record = Record {
            duration: (duration / h).round() * h,
            every: 1,
            signals: vec![signal],
            invariants: false,
        };
        let run = p.run(&m.dq, &m.dv, params, &record)?;
        let f = fit::modal(&run.time, run.signal(&signal).expect("recorded"), 2)?;
        let c = *nearest_component(&f, lambda);
        values.push((h, c));
        last = Some(run);
    }
    let (hf, cf) = values[2];
    let (_, cm) = values[1];
    let extrapolated = (cf.lambda() * 4.0 - cm.lambda()) / 3.0;
    let name = match mode {
        BladeMode::Flap => "flap",
        BladeMode::Edge => "edge",
    };
    let mut check = Check::new(
        "blade modes",
        "flexible rotor of Table 4 (free about X, no loads), π rad/s",
        formulation,
        &format!(
            "lowest {name} mode, rotating-frame frequency of the blade-{} tip deflection ({}, blade frame)",
            blade + 1,
            if axis == 2 { "out of plane" } else { "in plane" }
        ),
        lambda,
        extrapolated,
        cf.std_error,
        0.001,
    );
    check.time_step = hf;
    check.duration = duration;
    check.epsilon = eps;
    check.epsilon_unit = "largest component of the mode (m or rad)".into();
    check.variations = values
        .iter()
        .map(|(h, c)| Variation {
            parameter: "time_step".into(),
            value: *h,
            measured: c.lambda,
        })
        .collect();
    let run = last.expect("three runs");
    let cm = reference.linear(&p.model, &signal, &m.z, &m.w);
    check.history = History {
        label: format!("blade {} tip {name} deflection (m, blade frame)", blade + 1),
        measured: run.signal(&signal).expect("recorded").to_vec(),
        predicted: vec![(
            format!("linear, λ = {:.5}i", lambda.im),
            modal_curve(cm, lambda, &run.time),
        )],
        log_scale: false,
        time: run.time,
    };
    Ok(check)
}
