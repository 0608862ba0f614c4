//! `[simulate]`: a time-domain simulation of every case's nonlinear model from its
//! operating point, perturbed along one predicted mode (`mode`) or by a velocity on
//! one DOF (`dof`), its time histories written as CSV beside `results.json`
//! ([`crate::run::time_domain::simulate`]).

use super::StudyError;
use serde::{Deserialize, Serialize};

/// Most time steps one simulation may take.
pub const MAX_STEPS: f64 = 200_000.0;

/// A recorded signal.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Output {
    /// Rotor angle relative to the steady spin ψ − Ω₀t [rad] (hub frame).
    RotorAngle,
    /// Rotor speed deviation ω_Hx − Ω₀ [rad/s] (hub frame).
    RotorSpeed,
    /// Out-of-plane tip deflection of every blade [m] (its blade frame).
    TipFlap,
    /// In-plane (edgewise) tip deflection of every blade [m] (its blade frame).
    TipEdge,
    /// Angular velocity of the hub (body 0 of a rigid-body model) relative to the
    /// start, its three body-frame components [rad/s].
    HubAngularVelocity,
}

/// The `[simulate]` table.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SimulateSpec {
    /// Simulated time [s].
    pub duration: f64,
    /// Time step h [s] (default 0.01 s).
    #[serde(default = "default_step")]
    pub step: f64,
    /// Amplitude ε: the largest DOF component of the mode [m or rad], or the velocity
    /// given to `dof` [m/s or rad/s] (default 1e-4).
    #[serde(default = "default_epsilon")]
    pub epsilon: f64,
    /// The mode to excite: the case's eigenvalue nearest `[re, im]` [1/s].
    #[serde(default)]
    pub mode: Option<[f64; 2]>,
    /// Or the structural DOF (0-based, 6 per body: translations then rotations) that
    /// starts with velocity ε.
    #[serde(default)]
    pub dof: Option<usize>,
    /// The signals written (default: rotor angle and speed).
    #[serde(default = "default_outputs")]
    pub outputs: Vec<Output>,
    /// Spectral radius at infinity ρ∞ of the generalized-α scheme (default 0.9;
    /// 1 keeps the energy, smaller values damp the stiff modes).
    #[serde(default = "default_rho_inf")]
    pub rho_inf: f64,
}

fn default_step() -> f64 {
    1e-2
}

fn default_epsilon() -> f64 {
    1e-4
}

fn default_outputs() -> Vec<Output> {
    vec![Output::RotorAngle, Output::RotorSpeed]
}

fn default_rho_inf() -> f64 {
    0.9
}

impl SimulateSpec {
    /// Checks the fields that need no model (the DOF range and the outputs' bodies
    /// are checked when the case's model is built).
    pub fn validate(&self, has_sweep: bool) -> Result<(), StudyError> {
        let bad = |field: &str, rule: String| {
            Err(StudyError::Invalid {
                field: format!("simulate.{field}"),
                rule,
            })
        };
        if has_sweep {
            return Err(StudyError::Invalid {
                field: "simulate".into(),
                rule: "applies to studies without a [sweep] (one simulation per case)".into(),
            });
        }
        if !(self.duration > 0.0) {
            return bad(
                "duration",
                format!("must be > 0 [s], got {}", self.duration),
            );
        }
        if !(self.step > 0.0) {
            return bad("step", format!("must be > 0 [s], got {}", self.step));
        }
        if self.duration / self.step > MAX_STEPS {
            return bad(
                "step",
                format!(
                    "duration / step = {:.0} steps; at most {MAX_STEPS:.0} (raise step or shorten duration)",
                    self.duration / self.step
                ),
            );
        }
        if !(self.epsilon > 0.0) {
            return bad("epsilon", format!("must be > 0, got {}", self.epsilon));
        }
        if !(0.0..=1.0).contains(&self.rho_inf) {
            return bad(
                "rho_inf",
                format!("must be in [0, 1], got {}", self.rho_inf),
            );
        }
        match (self.mode, self.dof) {
            (Some(_), Some(_)) => bad("dof", "give either `mode` or `dof`, not both".into()),
            (None, None) => Err(StudyError::Invalid {
                field: "simulate".into(),
                rule: "give `mode = [re, im]` (the eigenvalue to excite) or `dof` (the DOF that starts with velocity epsilon)".into(),
            }),
            _ if self.outputs.is_empty() => bad("outputs", "give at least one output".into()),
            _ => Ok(()),
        }
    }
}
