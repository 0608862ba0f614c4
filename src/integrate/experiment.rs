//! Perturbation experiments: start at the operating point (steady spin, quasi-static
//! deformation, root joint released as the eigenanalysis releases it), add ε × a mode
//! shape or a given DOF, integrate, and record signals in the rotating frame.

use super::diagnostics::{invariants, Invariants};
use super::equations::{flat, Equations};
use super::probe::{Reference, Signal};
use super::stepper::{consistent_start, project, DynamicState, Integrator, Stats, StepParams};
use super::IntegrateError;
use crate::kinematics::floating_frame::State;
use crate::kinematics::motion::Motion;
use crate::model::Model;
use crate::operating_point::OperatingPoint;
use faer::c64;
use nalgebra::Vector3;

/// A recorded simulation.
#[derive(Clone, Debug)]
pub struct Run {
    /// Sample times [s].
    pub time: Vec<f64>,
    /// Each requested signal, sampled at `time`.
    pub signals: Vec<(Signal, Vec<f64>)>,
    /// Invariants at `time` (empty unless requested).
    pub invariants: Vec<Invariants>,
    pub stats: Stats,
    /// The time step h [s] and the spectral radius at infinity used.
    pub step: f64,
    pub rho_inf: f64,
}

impl Run {
    /// The samples of `signal`.
    pub fn signal(&self, signal: &Signal) -> Option<&[f64]> {
        self.signals
            .iter()
            .find(|(s, _)| s == signal)
            .map(|(_, v)| v.as_slice())
    }
}

/// What to record and how long.
#[derive(Clone, Debug)]
pub struct Record {
    /// Duration [s] (rounded to a whole number of steps).
    pub duration: f64,
    /// Record every `every`-th step (the start included).
    pub every: usize,
    pub signals: Vec<Signal>,
    /// Also record the invariants (energy, momentum, constraint drift).
    pub invariants: bool,
}

/// The steady spin at the operating point: its state and velocities (hub `[0, Ω_H]`,
/// every other body `[0, R_kᵀR_HΩ_H]`, at rest in the rotating frame).
pub fn steady(model: &Model, op: &OperatingPoint) -> (State, Vec<f64>) {
    let mo = Motion::steady(model, &op.state);
    (op.state.clone(), flat(&mo.vel))
}

/// A start `q = q₀ ∘ exp(dq)`, `v = v₀ + dv`, projected onto the constraints, with
/// its consistent accelerations and multipliers.
pub fn perturbed_start(
    eq: &Equations,
    state: &State,
    v: &[f64],
    dq: &[f64],
    dv: &[f64],
) -> Result<DynamicState, IntegrateError> {
    let q = eq.advance(state, dq);
    let v: Vec<f64> = v.iter().zip(dv).map(|(a, b)| a + b).collect();
    let (q, v) = project(eq, q, v)?;
    let mut start = consistent_start(eq, q, v)?;
    // the rotor angle counts the initial rotation of the hub about its X axis
    start.rotor_angle = dq[6 * eq.model.hub + 3];
    Ok(start)
}

/// How ε scales a mode shape.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Amplitude {
    /// ε is the largest component of the position perturbation [m or rad]; the phase
    /// of φ makes its largest component real.
    LargestPosition,
    /// ε is the velocity perturbation of system DOF `dof` [m/s or rad/s]; the phase
    /// of φ makes that component real.
    Velocity { dof: usize },
}

/// How an eigenvector's rotation coordinates map to the nonlinear body motion.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Kinematics {
    /// The paper's velocity-level rotations (Eq. 12, `δθ̇ = δω`): the angular
    /// velocity perturbation is `λ δθ`.
    VelocityLevel,
    /// True rotation increments relative to each body's steadily spinning reference
    /// (the consistent formulation): `R = R_ref(t) exp(δθ̃)` turns the local angular
    /// velocity to `ω₀ + δθ̇ + ω₀ × δθ`, i.e. `(λ + S) δθ` with `S = diag(0, ω̃₀)`.
    RotatingReference,
}

/// A mode-shape perturbation: the position increment (real), the velocity increment
/// (real), and the complex modal coordinates they are the real parts of
/// (`dq = Re z`, `dv = Re w`, the linear response being `Re(z e^{λt})`, `Re(w e^{λt})`).
#[derive(Clone, Debug)]
pub struct ModePerturbation {
    pub dq: Vec<f64>,
    pub dv: Vec<f64>,
    pub z: Vec<c64>,
    pub w: Vec<c64>,
}

/// The perturbation `ε·(Re z, Re w)` of an eigenpair (λ, φ) of the linearization
/// about the steady spin, `z = c φ`, `w = (λ + S) z` or `λ z` by `kinematics`, with
/// the complex scale c fixed by `amplitude`. `spin` holds the steady velocities (the
/// local ω₀ of every body). With `rigid = Some((φ₀, dof))`, the rigid rotation about
/// X φ₀ is subtracted from `z` so that its component `dof` (the hub's rotation about
/// X) starts at zero: for a cyclic rotor angle this changes nothing but the angle's
/// constant offset (φ₀ has λ = 0 and S φ₀ = 0).
pub fn mode_perturbation(
    lambda: c64,
    phi: &[c64],
    spin: &[f64],
    epsilon: f64,
    amplitude: Amplitude,
    kinematics: Kinematics,
    rigid: Option<(&[f64], usize)>,
) -> ModePerturbation {
    let velocity = |z: &[c64]| -> Vec<c64> {
        let re: Vec<f64> = z.iter().map(|x| x.re).collect();
        let im: Vec<f64> = z.iter().map(|x| x.im).collect();
        let (sr, si) = match kinematics {
            Kinematics::VelocityLevel => (vec![0.0; z.len()], vec![0.0; z.len()]),
            Kinematics::RotatingReference => (spin_times(spin, &re), spin_times(spin, &im)),
        };
        z.iter()
            .enumerate()
            .map(|(i, x)| x * lambda + c64::new(sr[i], si[i]))
            .collect()
    };
    let mut z = phi.to_vec();
    // the velocity of the mode; φ₀ (λ = 0, Sφ₀ = 0) adds none
    let w = velocity(&z);
    if let Some((phi0, dof)) = rigid {
        let c = z[dof] / phi0[dof];
        z.iter_mut().zip(phi0).for_each(|(a, b)| *a -= c * b);
    }
    let pivot = match amplitude {
        Amplitude::LargestPosition => z
            .iter()
            .copied()
            .max_by(|a, b| a.norm().total_cmp(&b.norm()))
            .unwrap_or(c64::new(1.0, 0.0)),
        Amplitude::Velocity { dof } => w[dof],
    };
    let c = if pivot.norm() > 0.0 {
        pivot.conj() / (pivot.norm() * pivot.norm()) * epsilon
    } else {
        c64::new(0.0, 0.0)
    };
    let z: Vec<c64> = z.iter().map(|x| x * c).collect();
    let w: Vec<c64> = w.iter().map(|x| x * c).collect();
    ModePerturbation {
        dq: z.iter().map(|x| x.re).collect(),
        dv: w.iter().map(|x| x.re).collect(),
        z,
        w,
    }
}

/// `S z` with `S = diag(0, ω̃₀)` per body, ω₀ the local angular velocities in `spin`.
pub fn spin_times(spin: &[f64], z: &[f64]) -> Vec<f64> {
    let mut out = vec![0.0; z.len()];
    for (k, (w, zz)) in spin.chunks_exact(6).zip(z.chunks_exact(6)).enumerate() {
        let w0 = Vector3::new(w[3], w[4], w[5]);
        let r = w0.cross(&Vector3::new(zz[3], zz[4], zz[5]));
        for i in 0..3 {
            out[6 * k + 3 + i] = r[i];
        }
    }
    out
}

/// Integrates from `start` and records `what`, measured against `reference`.
pub fn simulate(
    eq: Equations,
    start: DynamicState,
    params: StepParams,
    reference: &Reference,
    what: &Record,
) -> Result<Run, IntegrateError> {
    for (i, s) in what.signals.iter().enumerate() {
        reference
            .check(s, &format!("signals[{i}]"))
            .map_err(|e| IntegrateError::Invalid {
                field: format!("signals[{i}]"),
                rule: e.to_string(),
                value: f64::NAN,
            })?;
    }
    if !(what.duration.is_finite() && what.duration > 0.0) {
        return Err(IntegrateError::Invalid {
            field: "duration".into(),
            rule: "the duration must be finite and > 0 s".into(),
            value: what.duration,
        });
    }
    let steps = (what.duration / params.step).round() as usize;
    let every = what.every.max(1);
    let model = eq.model;
    let mut it = Integrator::new(eq, start, params)?;
    let mut run = Run {
        time: vec![],
        signals: what.signals.iter().map(|s| (*s, vec![])).collect(),
        invariants: vec![],
        stats: Stats::default(),
        step: params.step,
        rho_inf: params.rho_inf,
    };
    let sample = |it: &Integrator, run: &mut Run| {
        run.time.push(it.current.t);
        for (s, v) in run.signals.iter_mut() {
            v.push(reference.value(model, &it.current, s));
        }
        if what.invariants {
            run.invariants.push(invariants(&it.eq, &it.current));
        }
    };
    sample(&it, &mut run);
    for k in 1..=steps {
        it.step()?;
        if k % every == 0 {
            sample(&it, &mut run);
        }
    }
    run.stats = it.stats;
    Ok(run)
}
