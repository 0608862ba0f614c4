//! Body velocities and accelerations in system coordinates: the steady spin of the
//! rotor and one instant of a spin-up (the motion the inertial forces of
//! [`crate::dynamics::inertia`] are evaluated at).

use crate::kinematics::floating_frame::State;
use crate::model::Model;
use nalgebra::Vector3;

/// Velocities or accelerations in system coordinates, 6 per body: hub
/// `[v_H (inertial), ω_H (local)]`, other bodies `[ṗ (blade frame), ω (local)]`.
#[derive(Clone, Debug)]
pub struct Motion {
    pub vel: Vec<[Vector3<f64>; 2]>,
    pub acc: Vec<[Vector3<f64>; 2]>,
}

/// One instant of a rotor spinning up uniformly, for quasi-static operating points
/// away from a relative equilibrium (the speed mode's closed form): the hub's
/// angular acceleration and the deformation rate of the blades. The default is the
/// steady spin.
#[derive(Clone, Debug, Default)]
pub struct SpinUp {
    /// Angular acceleration of the hub Ω̇_H [rad/s²], hub-local components (the Euler
    /// forces `−ν Ω̇ × r`).
    pub acceleration: Vector3<f64>,
    /// Relative velocity of each body (index = body; missing = at rest in the
    /// rotating frame): `[ṗ (blade frame) [m/s], θ̇ (local) [rad/s]]` (the Coriolis
    /// forces of the deforming blades).
    pub relative: Vec<[Vector3<f64>; 2]>,
    /// Relative acceleration of each body (as `relative`): `[p̈ [m/s²], θ̈ [rad/s²]]`.
    pub relative_acceleration: Vec<[Vector3<f64>; 2]>,
}

impl Motion {
    /// The steady spin: hub at Ω_H, every body rotating rigidly with it.
    pub fn steady(model: &Model, state: &State) -> Self {
        Self::spinning_up(model, state, &SpinUp::default())
    }
    /// One instant of a spin-up ([`SpinUp`]): the steady spin plus the hub's angular
    /// acceleration (carried by every body) and the bodies' relative velocities
    /// and accelerations (a body turning at θ̇ relative to the spin also sees its
    /// local spin components turn, `ω̇ = Ω̇ + ω₀ × θ̇ + θ̈`).
    pub fn spinning_up(model: &Model, state: &State, s: &SpinUp) -> Self {
        let h = model.hub;
        let rh = state.r[h];
        // hub-local vector → every body's local components
        let carried = |k: usize, v: &Vector3<f64>| {
            if k == h {
                *v
            } else {
                state.r[k].transpose() * (rh * v)
            }
        };
        let zero = [Vector3::zeros(); 2];
        let rel = |k: usize| s.relative.get(k).unwrap_or(&zero);
        let rel_acc = |k: usize| s.relative_acceleration.get(k).unwrap_or(&zero);
        let n = model.bodies.len();
        Self {
            vel: (0..n)
                .map(|k| [rel(k)[0], carried(k, &model.spin) + rel(k)[1]])
                .collect(),
            // ω = R_kᵀ w + θ̇ with R_k turning at θ̇: ω̇ = carried Ω̇_H + ω₀ × θ̇
            acc: (0..n)
                .map(|k| {
                    let w0 = carried(k, &model.spin);
                    [
                        rel_acc(k)[0],
                        carried(k, &s.acceleration) + w0.cross(&rel(k)[1]) + rel_acc(k)[1],
                    ]
                })
                .collect(),
        }
    }
    /// Adds a system-coordinate increment to the velocities (`which = 0`) or
    /// accelerations (`which = 1`).
    pub fn perturbed(&self, which: usize, d: &[f64]) -> Self {
        let mut m = self.clone();
        let target = if which == 0 { &mut m.vel } else { &mut m.acc };
        for (k, v) in target.iter_mut().enumerate() {
            v[0] += Vector3::new(d[6 * k], d[6 * k + 1], d[6 * k + 2]);
            v[1] += Vector3::new(d[6 * k + 3], d[6 * k + 4], d[6 * k + 5]);
        }
        m
    }
}
