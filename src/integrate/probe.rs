//! Measured signals of a simulation, each in the frame the eigenanalysis uses.

use super::stepper::DynamicState;
use crate::kinematics::floating_frame::{FloatingFrame, State};
use crate::model::rigid_body::BodyRole;
use crate::model::Model;
use faer::c64;
use nalgebra::Vector3;

/// What a signal measures, relative to the steady spin of the start.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case", tag = "kind")]
pub enum Signal {
    /// Rotor angle relative to the steady spin, `ψ − Ω₀t` [rad]: ψ is the hub's
    /// accumulated rotation about its own X axis (rotating hub frame).
    RotorAngle,
    /// Rotor speed deviation `ω_Hx − Ω₀` [rad/s], hub-local X.
    RotorSpeed,
    /// Tip deflection of blade `blade` (0-based) relative to the start, component
    /// `axis` of its blade frame H_i (0 span, 1 in-plane/edgewise, 2 out-of-plane/
    /// flapwise) [m] — the rotating frame.
    Tip { blade: usize, axis: usize },
    /// Angular velocity of body `body` relative to the start, body-local component
    /// `axis` [rad/s].
    AngularVelocity { body: usize, axis: usize },
}

impl Signal {
    /// Column header with the unit.
    pub fn label(&self) -> String {
        let axes = ["x", "y", "z"];
        match self {
            Signal::RotorAngle => "rotor_angle_rad".into(),
            Signal::RotorSpeed => "rotor_speed_rad_s".into(),
            Signal::Tip { blade, axis } => {
                let a = ["span", "edge", "flap"].get(*axis).copied().unwrap_or("?");
                format!("blade{}_tip_{a}_m", blade + 1)
            }
            Signal::AngularVelocity { body, axis } => {
                format!(
                    "body{body}_omega_{}_rad_s",
                    axes.get(*axis).copied().unwrap_or("?")
                )
            }
        }
    }
}

/// Errors of a probe definition.
#[derive(Debug, thiserror::Error, PartialEq)]
pub enum ProbeError {
    #[error("{field}: {rule}")]
    Invalid { field: String, rule: String },
}

/// The steady reference every signal is measured against.
#[derive(Clone, Debug)]
pub struct Reference {
    /// Steady spin Ω₀ [rad/s] about the hub X axis.
    pub spin: f64,
    /// Blade-frame positions p relative to the hub at the start [m].
    pub positions: Vec<Vector3<f64>>,
    /// Local angular velocities at the start [rad/s].
    pub angular_velocities: Vec<Vector3<f64>>,
    /// Tip body of each blade.
    pub tips: Vec<usize>,
    /// Per tip: the map from the ψ-rotated hub components of `p` to the blade
    /// frame H_i (the tip's reference orientation, transposed, times R_ψ).
    to_blade: Vec<nalgebra::Matrix3<f64>>,
    blade_rot: Vec<nalgebra::Matrix3<f64>>,
}

/// Blade-frame position of body `k` relative to the hub [m].
fn relative(
    model: &Model,
    rot: &[nalgebra::Matrix3<f64>],
    state: &State,
    k: usize,
) -> Vector3<f64> {
    let h = model.hub;
    rot[k].transpose() * (state.r[h].transpose() * (state.x[k] - state.x[h]))
}

impl Reference {
    /// The reference of `model` at `state` with velocities `v` (the unperturbed start).
    pub fn new(model: &Model, state: &State, v: &[f64]) -> Self {
        let ff = FloatingFrame::new(model, state, true);
        let blade_rot: Vec<_> = ff.maps.iter().map(|m| m.blade_rot).collect();
        let tips: Vec<usize> = (0..model.blade_count)
            .filter_map(|b| {
                model
                    .bodies
                    .iter()
                    .rposition(|x| x.blade == Some(b) && x.role == BodyRole::BeamNode)
            })
            .collect();
        let to_blade = tips
            .iter()
            .map(|&k: &usize| model.bodies[k].orientation.transpose() * blade_rot[k])
            .collect();
        Self {
            to_blade,
            spin: model.spin.x,
            positions: (0..model.bodies.len())
                .map(|k| relative(model, &blade_rot, state, k))
                .collect(),
            angular_velocities: v
                .chunks_exact(6)
                .map(|c| Vector3::new(c[3], c[4], c[5]))
                .collect(),
            tips,
            blade_rot,
        }
    }

    /// Checks that `signal` exists on this model; `field` names it in the error.
    pub fn check(&self, signal: &Signal, field: &str) -> Result<(), ProbeError> {
        let bad = |rule: String| {
            Err(ProbeError::Invalid {
                field: field.into(),
                rule,
            })
        };
        match *signal {
            Signal::Tip { blade, axis } => {
                if blade >= self.tips.len() {
                    return bad(format!(
                        "blade {blade} does not exist (the model has {} flexible blades, 0-based)",
                        self.tips.len()
                    ));
                }
                if axis > 2 {
                    return bad(format!("axis must be 0, 1 or 2, got {axis}"));
                }
            }
            Signal::AngularVelocity { body, axis } => {
                if body >= self.positions.len() {
                    return bad(format!(
                        "body {body} does not exist (the model has {} bodies)",
                        self.positions.len()
                    ));
                }
                if axis > 2 {
                    return bad(format!("axis must be 0, 1 or 2, got {axis}"));
                }
            }
            Signal::RotorAngle | Signal::RotorSpeed => {}
        }
        Ok(())
    }

    /// The complex coordinate of `signal` in a linear response `Re(z e^{λt})`,
    /// `Re(w e^{λt})` of positions z and velocities w (system coordinates, see
    /// [`super::experiment::ModePerturbation`]): the signal follows `Re(c e^{λt})`.
    pub fn linear(&self, model: &Model, signal: &Signal, z: &[c64], w: &[c64]) -> c64 {
        let h = model.hub;
        match *signal {
            Signal::RotorAngle => z[6 * h + 3],
            Signal::RotorSpeed => w[6 * h + 3],
            Signal::Tip { blade, axis } => {
                let k = self.tips[blade];
                let m = &self.to_blade[blade];
                (0..3).map(|j| z[6 * k + j] * m[(axis, j)]).sum()
            }
            Signal::AngularVelocity { body, axis } => w[6 * body + 3 + axis],
        }
    }

    /// The value of `signal` at `s` (see [`Signal`]); `signal` must have passed
    /// [`Reference::check`].
    pub fn value(&self, model: &Model, s: &DynamicState, signal: &Signal) -> f64 {
        let h = model.hub;
        match *signal {
            Signal::RotorAngle => s.rotor_angle - self.spin * s.t,
            Signal::RotorSpeed => s.v[6 * h + 3] - self.spin,
            Signal::Tip { blade, axis } => {
                let k = self.tips[blade];
                let d = relative(model, &self.blade_rot, &s.state, k) - self.positions[k];
                (self.to_blade[blade] * d)[axis]
            }
            Signal::AngularVelocity { body, axis } => {
                s.v[6 * body + 3 + axis] - self.angular_velocities[body][axis]
            }
        }
    }
}
