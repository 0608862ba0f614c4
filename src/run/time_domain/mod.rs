//! "What the nonlinear model does": every linear prediction checked against the
//! simulated nonlinear model ([`crate::integrate`]). This module holds the shared
//! machinery — an analysis with physical eigenvectors beside the model it simulates
//! ([`Prepared`]), mode-shape starts, ±ε runs, the [`Check`] record (a `time_domain`
//! entry of `report/results.json`); [`single_mode`] the checks of single modes (the
//! rigid body of Table 1, the blade modes of the flexible rotor); [`free_rotation`]
//! the free-rotation checks (Tables 4–5, the speed controller, Fig. 6).

pub mod free_rotation;
pub mod simulate;
pub mod single_mode;
pub mod suite;

use crate::analysis::{analyze_cached, model_for, Analysis, AnalysisError, AnalysisOptions};
use crate::eigen::dense::Refine;
use crate::eigen::sparse::Solver;
use crate::integrate::experiment::{
    mode_perturbation, perturbed_start, simulate, steady, Amplitude, Kinematics, ModePerturbation,
    Record, Run,
};
use crate::integrate::fit::{self, FitError};
use crate::integrate::probe::Reference;
use crate::integrate::{Equations, IntegrateError, StepParams};
use crate::linearize::{Formulation, Include};
use crate::model::beam_euler::KgLength;
use crate::model::Model;
use crate::operating_point::OperatingPointCache;
use faer::c64;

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

/// The same measurement with one parameter changed.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct Variation {
    /// `"epsilon"` or `"time_step"`.
    pub parameter: String,
    /// Its value (ε in the check's unit, or h [s]).
    pub value: f64,
    /// The measured value [re, im].
    pub measured: [f64; 2],
}

/// The rotor-angle/speed pair identified from a free-rotation run,
/// `Ω̇ = k θ + d Ω` ([`crate::integrate::fit::rotor_pair`]).
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct Identified {
    /// k [1/s²] and its standard error.
    pub k: f64,
    pub std_error_k: f64,
    /// d [1/s] and its standard error.
    pub d: f64,
    pub std_error_d: f64,
    /// Fit window start [s] (the release transient left out) and end [s].
    pub window: [f64; 2],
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
    /// Measured values of the same quantity at other ε (linearity) or other time
    /// steps (convergence).
    pub variations: Vec<Variation>,
    /// Free-rotation rows: the identified pair `Ω̇ = kθ + dΩ`.
    pub identified: Option<Identified>,
    #[serde(skip)]
    pub history: History,
}

impl Check {
    /// `"paper"` or `"consistent"`.
    pub fn formulation_name(&self) -> &'static str {
        match self.formulation {
            Formulation::Paper => "paper",
            Formulation::Consistent => "consistent",
        }
    }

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
            identified: None,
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

/// Pairs of smallest |λ| per block that the checks' analyses refine and check
/// ([`Refine::Lowest`]): the checks use only the free rotation pair and the lowest
/// flap and edge modes of the three blades (2 + 4·3 values), all among these; the
/// stiff torsion and axial pairs, which the dense path refines by inverse iteration
/// at one sparse LU per step, are not used.
pub const CHECKED_PAIRS: usize = 48;

/// [`options`] refining and checking only the [`CHECKED_PAIRS`] lowest pairs (the
/// same values of those pairs to round-off): the options of the report's checks.
pub fn check_options(
    formulation: Formulation,
    kg_length: KgLength,
    balance: bool,
) -> AnalysisOptions {
    AnalysisOptions {
        dense_refine: Refine::Lowest(CHECKED_PAIRS),
        ..options(formulation, kg_length, balance)
    }
}

/// Analyses `model` and keeps the simulated model beside it.
pub fn prepare(
    model: &Model,
    include: &Include,
    opts: &AnalysisOptions,
) -> Result<Prepared, CheckError> {
    prepare_cached(model, include, opts, None)
}

/// [`prepare`] with the operating points from `cache` when given (the same
/// analysis, bitwise: see [`OperatingPointCache`]).
pub fn prepare_cached(
    model: &Model,
    include: &Include,
    opts: &AnalysisOptions,
    cache: Option<&OperatingPointCache>,
) -> Result<Prepared, CheckError> {
    let analysis = analyze_cached(model, include, opts, cache)?;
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
        state: &crate::kinematics::floating_frame::State,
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
pub fn nearest_component(f: &fit::ModalFit, target: c64) -> &fit::Component {
    f.components
        .iter()
        .min_by(|a, b| {
            (a.lambda() - target)
                .norm()
                .total_cmp(&(b.lambda() - target).norm())
        })
        .expect("a fit has at least one component")
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::eigen::inverse_iteration::BACKWARD_ERROR_TOL;
    use crate::model::rotor::RootFreedom;
    use crate::model::samples::{paper_flexible_rotor, PaperLoads};

    /// The checks' analysis (only the lowest pairs refined) has the low pairs of the
    /// fully refined one (to round-off), and every pair it reports passes the residual
    /// check.
    #[test]
    fn check_options_keep_the_low_pairs() {
        let model = paper_flexible_rotor(
            RootFreedom::XAxis,
            std::f64::consts::PI,
            PaperLoads::Follower.blade_loads(1.0),
        )
        .unwrap();
        let (f, kg) = (Formulation::Paper, KgLength::Reference);
        let all = prepare(&model, &Include::ALL_PAPER, &options(f, kg, true)).unwrap();
        let low = prepare(&model, &Include::ALL_PAPER, &check_options(f, kg, true)).unwrap();
        let (a, l) = (&all.analysis.spectrum, &low.analysis.spectrum);
        assert_eq!(all.analysis.free_rotation, low.analysis.free_rotation);
        // to round-off, not bitwise: the two-sided certificate projects a cluster
        // of near-multiple values as a whole, and the fully refined run's cluster at
        // the edge of the checked pairs holds pairs the checks' run leaves
        // unrefined (measured: pair 44, 5e-17·|λ| apart)
        for i in 0..CHECKED_PAIRS.min(a.eigenvalues.len()) {
            let d = (a.eigenvalues[i] - l.eigenvalues[i]).norm();
            assert!(d <= 1e-14 * a.eigenvalues[i].norm(), "pair {i}: {d:e}");
            let dv: f64 = a.vectors[i]
                .iter()
                .zip(&l.vectors[i])
                .map(|(x, y)| (x - y).norm_sqr())
                .sum::<f64>()
                .sqrt();
            let nv: f64 = a.vectors[i]
                .iter()
                .map(|x| x.norm_sqr())
                .sum::<f64>()
                .sqrt();
            assert!(dv <= 1e-8 * nv, "pair {i} vector: {dv:e}");
        }
        assert!(l.residuals.iter().all(|&r| r <= BACKWARD_ERROR_TOL));
    }
}
