//! The `[simulate]` option of a study file ([`crate::study::simulate`]): every case's
//! nonlinear model integrated in time from its operating point (the case's analysis,
//! with physical eigenvectors), perturbed along the eigenvector nearest `mode` (its
//! largest DOF component ε) or by the velocity ε on `dof`; the recorded signals as
//! CSV text (`time_s` then one column per signal, SI units in the headers). The
//! analysis uses the dense solver (physical eigenvectors, at most 3000 DOFs).

use super::{options, prepare, CheckError, Prepared};
use crate::integrate::experiment::{Amplitude, Kinematics, Record, Run};
use crate::integrate::probe::Signal;
use crate::integrate::StepParams;
use crate::linearize::Formulation;
use crate::study::build::{build_model, options_for_case, BuildError};
use crate::study::description::StudySpec;
use crate::study::file::include_of;
use crate::study::simulate::{Output, SimulateSpec};
use faer::c64;
use rayon::prelude::*;

/// Errors of a case's simulation; every message names the case and, where the
/// input is the cause, the field.
#[derive(Debug, thiserror::Error)]
pub enum SimulateError {
    #[error("case[{case}] ({subcase}): {field}: {rule}")]
    Invalid {
        case: usize,
        subcase: String,
        field: String,
        rule: String,
    },
    #[error("case[{case}] ({subcase}): simulate: {source}")]
    Run {
        case: usize,
        subcase: String,
        source: Box<CheckError>,
    },
    #[error("case[{case}] ({subcase}): {source}")]
    Build {
        case: usize,
        subcase: String,
        source: Box<BuildError>,
    },
}

/// One case's simulation.
pub struct Simulation {
    /// Case index in the study file.
    pub case: usize,
    pub subcase: String,
    /// The excited eigenvalue [re, im] [1/s] (with `mode`).
    pub eigenvalue: Option<[f64; 2]>,
    pub run: Run,
}

/// The signals of `outputs` on `p`'s model.
fn signals(p: &Prepared, outputs: &[Output]) -> Result<Vec<Signal>, String> {
    let blades = p.reference().tips.len();
    let mut out = vec![];
    for o in outputs {
        match o {
            Output::RotorAngle => out.push(Signal::RotorAngle),
            Output::RotorSpeed => out.push(Signal::RotorSpeed),
            Output::TipFlap | Output::TipEdge => {
                if blades == 0 {
                    return Err(format!("{o:?}: the model has no blades"));
                }
                let axis = if *o == Output::TipFlap { 2 } else { 1 };
                out.extend((0..blades).map(|blade| Signal::Tip { blade, axis }));
            }
            Output::HubAngularVelocity => out.extend((0..3).map(|axis| Signal::AngularVelocity {
                body: p.model.hub,
                axis,
            })),
        }
    }
    Ok(out)
}

/// Simulates case `case` of `spec` as its `[simulate]` table says.
pub fn simulate_case(
    spec: &StudySpec,
    case: usize,
    sim: &SimulateSpec,
) -> Result<Simulation, SimulateError> {
    let subcase = spec.cases[case].subcase.clone();
    let invalid = |field: &str, rule: String| SimulateError::Invalid {
        case,
        subcase: subcase.clone(),
        field: field.into(),
        rule,
    };
    let failed = |source: CheckError| SimulateError::Run {
        case,
        subcase: subcase.clone(),
        source: Box::new(source),
    };
    let model = spec
        .case_model(case)
        .map_err(BuildError::from)
        .and_then(|m| build_model(&m))
        .map_err(|source| SimulateError::Build {
            case,
            subcase: subcase.clone(),
            source: Box::new(source),
        })?;
    let base = options_for_case(spec, case, &Default::default());
    let formulation = base.linearize.formulation;
    let opts = options(
        formulation,
        base.linearize.kg_length,
        base.balance_hub_torque,
    );
    let p = prepare(&model, &include_of(&spec.cases[case].include), &opts).map_err(failed)?;
    let n = p.model.dof_count();
    let (dq, dv, eigenvalue) = match (sim.mode, sim.dof) {
        (Some(target), _) => {
            let i = p
                .nearest(c64::new(target[0], target[1]))
                .map_err(|e| invalid("simulate.mode", e.to_string()))?;
            let kinematics = match formulation {
                Formulation::Paper => Kinematics::VelocityLevel,
                Formulation::Consistent => Kinematics::RotatingReference,
            };
            let m = p.perturbation(
                i,
                sim.epsilon,
                Amplitude::LargestPosition,
                kinematics,
                false,
            );
            let l = p.analysis.spectrum.eigenvalues[i];
            (m.dq, m.dv, Some([l.re, l.im]))
        }
        (None, Some(d)) if d < n => {
            let mut dv = vec![0.0; n];
            dv[d] = sim.epsilon;
            (vec![0.0; n], dv, None)
        }
        (None, Some(d)) => {
            return Err(invalid(
                "simulate.dof",
                format!(
                    "{d} is past the model's {n} structural DOFs (0 to {})",
                    n - 1
                ),
            ))
        }
        (None, None) => return Err(invalid("simulate", "give `mode` or `dof`".into())),
    };
    let record = Record {
        duration: sim.duration,
        every: 1,
        signals: signals(&p, &sim.outputs).map_err(|r| invalid("simulate.outputs", r))?,
        invariants: false,
    };
    let params = StepParams {
        step: sim.step,
        rho_inf: sim.rho_inf,
        ..StepParams::default()
    };
    let run = p.run(&dq, &dv, params, &record).map_err(failed)?;
    Ok(Simulation {
        case,
        subcase,
        eigenvalue,
        run,
    })
}

/// Every case's simulation (none without `[simulate]`), in case order; the cases run
/// in parallel and nothing depends on the thread count.
pub fn simulate_study(spec: &StudySpec) -> Result<Vec<Simulation>, SimulateError> {
    let Some(sim) = &spec.simulate else {
        return Ok(vec![]);
    };
    (0..spec.cases.len())
        .into_par_iter()
        .map(|i| simulate_case(spec, i, sim))
        .collect()
}

/// The CSV text of a simulation: `time_s` and one column per signal.
pub fn csv(s: &Simulation) -> String {
    let mut out = String::from("time_s");
    for (sig, _) in &s.run.signals {
        out.push(',');
        out.push_str(&sig.label());
    }
    out.push('\n');
    for (k, t) in s.run.time.iter().enumerate() {
        out.push_str(&t.to_string());
        for (_, v) in &s.run.signals {
            out.push(',');
            out.push_str(&v[k].to_string());
        }
        out.push('\n');
    }
    out
}

/// The file name of case `case`'s time histories.
pub fn csv_name(case: usize) -> String {
    format!("simulation_case{case}.csv")
}
