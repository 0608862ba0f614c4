//! Every linear prediction checked against the nonlinear model: the shared machinery
//! (a prepared analysis, mode-shape starts, ±ε runs, the [`Check`] record) and the
//! checks of single modes — the rigid body of Table 1 and the blade modes of the
//! flexible rotor. The free-rotation checks (Tables 4–5, the speed controller,
//! Fig. 6) are in [`super::free_rotation`].

use super::experiment::{
    mode_perturbation, perturbed_start, simulate, steady, Amplitude, Kinematics, ModePerturbation,
    Record, Run,
};
use super::fit::{self, FitError};
use super::probe::{Reference, Signal};
use super::{Equations, IntegrateError, StepParams};
use crate::eigen::sparse::Solver;
use crate::linearize::{Formulation, Include};
use crate::model::beam_euler::KgLength;
use crate::model::rotor::RootFreedom;
use crate::model::samples::{paper_flexible_rotor, rigid_body, BodyFreedom, PaperLoads};
use crate::model::Model;
use crate::study::runner::{analyze, model_for, Analysis, AnalysisError, AnalysisOptions};
use faer::c64;
use nalgebra::Vector3;

/// Errors of a check.
#[derive(Debug, thiserror::Error)]
pub enum CheckError {
    #[error("analysis: {0}")]
    Analysis(#[from] AnalysisError),
    #[error("simulation: {0}")]
    Integrate(#[from] IntegrateError),
    #[error("fit: {0}")]
    Fit(#[from] FitError),
    #[error("model: {0}")]
    Model(#[from] crate::model::ModelError),
    #[error("no eigenvalue matches: {0}")]
    NoMode(String),
}

/// A time history for the report's plots: the measured signal and the linear
/// predictions from the same initial condition.
#[derive(Clone, Debug, Default, PartialEq, serde::Serialize)]
pub struct History {
    pub time: Vec<f64>,
    /// Axis label with unit.
    pub label: String,
    pub measured: Vec<f64>,
    /// (legend, values) of each prediction.
    pub predicted: Vec<(String, Vec<f64>)>,
    /// Plot |values| on a log scale (growth rates compared).
    pub log_scale: bool,
}

/// One prediction checked against the nonlinear simulation (a `time_domain` entry of
/// results.json).
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct Check {
    /// Paper table or figure ("1", "4", "5", "fig6", "torque law", "blade modes").
    pub table: String,
    pub case: String,
    pub formulation: Formulation,
    /// What is compared, with its frame.
    pub quantity: String,
    /// Predicted eigenvalue [re, im] [1/s] (or the acceleration [rad/s², 0]).
    pub predicted: [f64; 2],
    /// Measured from the simulation, same units.
    pub measured: [f64; 2],
    /// Standard error of the measured value (the fit's, see [`super::fit`]).
    pub std_error: [f64; 2],
    /// `|measured − predicted| / |predicted|`; `None` where the prediction is 0.
    pub relative_error: Option<f64>,
    /// `|measured − predicted|`.
    pub absolute_error: f64,
    /// Agreement bound: relative where the prediction is non-zero, else absolute.
    pub tolerance: f64,
    /// Whether the measurement agrees with the prediction within `tolerance`.
    pub agrees: bool,
    /// Time step h [s] (the finest, where several were run) and duration [s].
    pub time_step: f64,
    pub duration: f64,
    /// Perturbation amplitude ε and its unit.
    pub epsilon: f64,
    pub epsilon_unit: String,
    /// Measured values of the same quantity at other ε (linearity) or other steps
    /// (convergence): `(ε or h, [re, im])`.
    pub variations: Vec<(String, f64, [f64; 2])>,
    #[serde(skip)]
    pub history: History,
}

impl Check {
    /// Fills the errors and the verdict.
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        table: &str,
        case: &str,
        formulation: Formulation,
        quantity: &str,
        predicted: c64,
        measured: c64,
        std_error: [f64; 2],
        tolerance: f64,
    ) -> Self {
        let abs = (measured - predicted).norm();
        let rel = (predicted.norm() > 0.0).then(|| abs / predicted.norm());
        let agrees = match rel {
            Some(r) => r <= tolerance,
            None => abs <= tolerance,
        };
        Self {
            table: table.into(),
            case: case.into(),
            formulation,
            quantity: quantity.into(),
            predicted: [predicted.re, predicted.im],
            measured: [measured.re, measured.im],
            std_error,
            relative_error: rel,
            absolute_error: abs,
            tolerance,
            agrees,
            time_step: 0.0,
            duration: 0.0,
            epsilon: 0.0,
            epsilon_unit: String::new(),
            variations: vec![],
            history: History::default(),
        }
    }
}

/// An analysis with physical eigenvectors and the model that is simulated with it.
pub struct Prepared {
    /// The model as the formulation sees it (its beam end forces), with the
    /// balancing hub torque if one was requested.
    pub model: Model,
    pub analysis: Analysis,
}

/// Analysis options with physical eigenvectors (no MBC) for `formulation`.
pub fn options(formulation: Formulation, kg_length: KgLength, balance: bool) -> AnalysisOptions {
    let mut o = AnalysisOptions {
        mbc: false,
        balance_hub_torque: balance,
        solver: Solver::Dense,
        ..AnalysisOptions::default()
    };
    o.linearize.formulation = formulation;
    o.linearize.kg_length = kg_length;
    o
}

/// Analyses `model` and keeps the simulated model beside it.
pub fn prepare(
    model: &Model,
    include: &Include,
    opts: &AnalysisOptions,
) -> Result<Prepared, CheckError> {
    let analysis = analyze(model, include, opts)?;
    let mut m = model_for(model, opts).into_owned();
    m.hub_torque = analysis.hub_torque;
    Ok(Prepared { model: m, analysis })
}

impl Prepared {
    /// Index of the eigenvalue nearest `target` (with a physical eigenvector).
    pub fn nearest(&self, target: c64) -> Result<usize, CheckError> {
        let s = &self.analysis.spectrum;
        (0..s.eigenvalues.len())
            .filter(|&i| s.vectors[i].len() == self.model.dof_count())
            .min_by(|&a, &b| {
                (s.eigenvalues[a] - target)
                    .norm()
                    .total_cmp(&(s.eigenvalues[b] - target).norm())
            })
            .ok_or_else(|| CheckError::NoMode(format!("near {target}")))
    }

    /// The eigenvector of index `i` as a mode perturbation.
    pub fn perturbation(
        &self,
        i: usize,
        epsilon: f64,
        amplitude: Amplitude,
        kinematics: Kinematics,
        remove_rotor_angle: bool,
    ) -> ModePerturbation {
        let (_, v) = steady(&self.model, &self.analysis.op);
        let phi0 = crate::transform::rotation_symmetry::rigid_rotation_mode(
            &self.model,
            &self.analysis.op,
        );
        let dof = 6 * self.model.hub + 3;
        mode_perturbation(
            self.analysis.spectrum.eigenvalues[i],
            &self.analysis.spectrum.vectors[i],
            &v,
            epsilon,
            amplitude,
            kinematics,
            remove_rotor_angle.then_some((phi0.as_slice(), dof)),
        )
    }

    /// Simulates from the operating point perturbed by `(dq, dv)`.
    pub fn run(
        &self,
        dq: &[f64],
        dv: &[f64],
        params: StepParams,
        record: &Record,
    ) -> Result<Run, CheckError> {
        let op = &self.analysis.op;
        let eq = Equations::new(&self.model, op.constraints.clone());
        let (s, v) = steady(&self.model, op);
        let reference = Reference::new(&self.model, &s, &v);
        let start = perturbed_start(&eq, &s, &v, dq, dv)?;
        Ok(simulate(eq, start, params, &reference, record)?)
    }

    /// Simulates from `(state, v)` (projected onto the constraints, with its rotor
    /// angle `rotor_angle` [rad]), measured against the unperturbed operating point.
    pub fn run_from(
        &self,
        state: &crate::transform::floating_frame::State,
        v: &[f64],
        rotor_angle: f64,
        params: StepParams,
        record: &Record,
    ) -> Result<Run, CheckError> {
        let op = &self.analysis.op;
        let eq = Equations::new(&self.model, op.constraints.clone());
        let reference = self.reference();
        let zero = vec![0.0; v.len()];
        let mut start = perturbed_start(&eq, state, v, &zero, &zero)?;
        start.rotor_angle = rotor_angle;
        Ok(simulate(eq, start, params, &reference, record)?)
    }

    /// `(run(+ε) − run(−ε))/2`: the odd part of the response, free of the even
    /// nonlinear terms and of any drift of the unperturbed state.
    pub fn run_antisymmetric(
        &self,
        p: &ModePerturbation,
        params: StepParams,
        record: &Record,
    ) -> Result<Run, CheckError> {
        let neg = |x: &[f64]| x.iter().map(|v| -v).collect::<Vec<f64>>();
        let plus = self.run(&p.dq, &p.dv, params, record)?;
        let minus = self.run(&neg(&p.dq), &neg(&p.dv), params, record)?;
        let mut out = plus.clone();
        for ((_, a), (_, b)) in out.signals.iter_mut().zip(&minus.signals) {
            a.iter_mut().zip(b).for_each(|(x, y)| *x = 0.5 * (*x - y));
        }
        out.stats.steps += minus.stats.steps;
        out.stats.iterations += minus.stats.iterations;
        out.stats.factorizations += minus.stats.factorizations;
        Ok(out)
    }

    /// The reference (steady spin) of the simulations.
    pub fn reference(&self) -> Reference {
        let (s, v) = steady(&self.model, &self.analysis.op);
        Reference::new(&self.model, &s, &v)
    }
}

/// `Re(c e^{λt})` at `time`.
pub fn modal_curve(c: c64, lambda: c64, time: &[f64]) -> Vec<f64> {
    time.iter().map(|&t| (c * (lambda * t).exp()).re).collect()
}

/// The component of `f` nearest `target`.
fn nearest_component(f: &fit::ModalFit, target: c64) -> &fit::Component {
    f.components
        .iter()
        .min_by(|a, b| {
            (a.lambda() - target)
                .norm()
                .total_cmp(&(b.lambda() - target).norm())
        })
        .expect("a fit has at least one component")
}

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
        &options(Formulation::Paper, KgLength::Reference, false),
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
    check.variations = vec![("epsilon".into(), 10.0 * eps, c10.lambda)];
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
        &options(formulation, KgLength::Reference, false),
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
        .map(|(h, c)| ("step".to_string(), *h, c.lambda))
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
