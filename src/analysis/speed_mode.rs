//! The free-rotation speed mode in closed form, from quasi-static snapshots of the
//! nonlinear model: the reference the computed speed pole is checked against
//! (`study --check-speed-mode`, the report's open-question section).

use super::{model_for, AnalysisError, AnalysisOptions};
use crate::dynamics::{inertia, load};
use crate::kinematics::floating_frame::{FloatingFrame, State};
use crate::kinematics::motion::{Motion, SpinUp};
use crate::math::log_so3;
use crate::model::Model;
use crate::operating_point::solve_spinning_up;
use crate::transform::rotation_symmetry::rigid_rotation_mode;
use nalgebra::Vector3;
use serde::Serialize;

/// The free-rotation speed mode of a rotor in closed form, from its quasi-static
/// operating points. With the rotor speed perturbed, `Ω = Ω₀ + δΩ e^{λt}`, the blades
/// follow the slow motion quasi-statically: along the family of relative equilibria
/// q(Ω), lagging under the Euler forces of the angular acceleration `Ω̇ = λ δΩ` and
/// the Coriolis forces of their own stretching, and so on with the jerk `Ω̈ = λ² δΩ`.
/// The loads' torque about X and the angular momentum about X of each snapshot,
///
/// ```text
/// δQ = (Q_Ω + Q_Ω̇ λ + Q_Ω̈ λ²) δΩ,     δH = (H_Ω + H_Ω̇ λ + H_Ω̈ λ²) δΩ
/// ```
///
/// (Q_Ω includes the hub torque law's slope; H_Ω = J + Ω dJ/dΩ with J = φᵀMφ of the
/// deformed rotor), in `dH/dt = Q` give the pole as the root of
///
/// ```text
/// H_Ω̈ λ³ + (H_Ω̇ − Q_Ω̈) λ² + (H_Ω − Q_Ω̇) λ − Q_Ω = 0
/// ```
///
/// nearest `λ₁ = Q_Ω/(H_Ω − Q_Ω̇)`. The first-order value λ₁ holds to relative order
/// λ/ω_blade; the cubic to (λ/ω_blade)³. Q_Ω̇ matters for loads that turn with the
/// blades (follower loads, whose torque changes with the lag): the rotor then
/// behaves as if its inertia were `H_Ω − Q_Ω̇`. H_Ω̈ is mostly the angular momentum
/// of the lag rate.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct SpeedMode {
    /// Rotor speed Ω [rad/s].
    pub speed: f64,
    /// The hub torque law's slope [N·m·s/rad].
    pub slope: f64,
    /// dQ_loads/dΩ of the applied loads' torque about X [N·m·s/rad].
    pub load_torque_slope: f64,
    /// Q_Ω̇ = dQ_loads/dΩ̇: the loads' torque per unit angular acceleration [kg·m²].
    pub lag_torque_slope: f64,
    /// Q_Ω̈: the loads' torque per unit angular jerk [kg·m²·s].
    pub jerk_torque_slope: f64,
    /// J = φᵀMφ [kg·m²].
    pub inertia: f64,
    /// dJ/dΩ [kg·m²·s/rad].
    pub inertia_slope: f64,
    /// H_Ω = dH/dΩ = J + Ω dJ/dΩ [kg·m²].
    pub momentum_slope: f64,
    /// H_Ω̇ [kg·m²·s].
    pub momentum_lag_slope: f64,
    /// H_Ω̈ [kg·m²·s²].
    pub momentum_jerk_slope: f64,
    /// H_Ω − Q_Ω̇ [kg·m²].
    pub effective_inertia: f64,
    /// The first-order pole λ₁ = Q_Ω/(H_Ω − Q_Ω̇) [1/s].
    pub first_order_pole: f64,
    /// The root of the cubic [1/s].
    pub pole: f64,
}

/// One quasi-static snapshot of [`speed_mode`].
struct Snapshot {
    /// Loads' torque about X [N·m].
    torque: f64,
    /// J = φᵀMφ [kg·m²].
    inertia: f64,
    /// H = φᵀM v, v = Ω φ + the relative velocities [kg·m²/s].
    momentum: f64,
    state: State,
}

/// Richardson-extrapolated central differences of a family of snapshots `at(e)`
/// (steps e = ±h, ±h/2): (dQ/de, dJ/de, dH/de) and the deformation rate per unit e of
/// every body, `[dp/de (blade frame), dθ/de (local, at `center`)]`.
struct FamilySlope {
    /// dQ/de [N·m per unit e].
    torque: f64,
    /// dJ/de [kg·m² per unit e].
    inertia: f64,
    /// dH/de [kg·m²/s per unit e].
    momentum: f64,
    /// Per body: [dp/de [m], dθ/de [rad]] per unit e.
    rate: Vec<[Vector3<f64>; 2]>,
}

fn family_slope(
    model: &Model,
    ff: &FloatingFrame,
    center: &State,
    h: f64,
    at: &dyn Fn(f64) -> Result<Snapshot, AnalysisError>,
) -> Result<FamilySlope, AnalysisError> {
    let (p1, m1, p2, m2) = (at(h)?, at(-h)?, at(h / 2.0)?, at(-h / 2.0)?);
    // (4 D(h/2) − D(h))/3 of the central differences D of any quantity
    fn richardson<T>(f: impl Fn(&Snapshot) -> T, s: [&Snapshot; 4], h: f64) -> T
    where
        T: std::ops::Sub<Output = T> + std::ops::Mul<f64, Output = T>,
    {
        let [p1, m1, p2, m2] = s;
        (f(p2) - f(m2)) * (4.0 / (3.0 * h)) - (f(p1) - f(m1)) * (1.0 / (6.0 * h))
    }
    let s = [&p1, &m1, &p2, &m2];
    let rh = center.r[model.hub];
    let rate = (0..model.bodies.len())
        .map(|k| {
            if k == model.hub {
                // locked
                return [Vector3::zeros(); 2];
            }
            let dx = richardson(|q| q.state.x[k], s, h);
            let dt = richardson(|q| log_so3(&(center.r[k].transpose() * q.state.r[k])), s, h);
            [ff.maps[k].blade_rot.transpose() * (rh.transpose() * dx), dt]
        })
        .collect();
    Ok(FamilySlope {
        torque: richardson(|q| q.torque, s, h),
        inertia: richardson(|q| q.inertia, s, h),
        momentum: richardson(|q| q.momentum, s, h),
        rate,
    })
}

/// [`SpeedMode`] of `model` (speed `model.spin.x`) from quasi-static snapshots (hub
/// locked, as in the analysis; Newton tolerance 1e-13, the loads' torque changes by
/// only ~1e-7 of itself over the steps), each a central difference with steps ±h,
/// ±h/2, Richardson-extrapolated (error O(h⁴)):
/// * the relative equilibria at Ω ± 0.1 rad/s: Q_Ω, dJ/dΩ, H_Ω and the deformation
///   rate per unit Ω̇, y₀ = dq/dΩ;
/// * spin-ups ([`SpinUp`]) at Ω̇ = ±0.1 rad/s², the blades deforming at y₀Ω̇:
///   Q_Ω̇, H_Ω̇ and the lag per unit Ω̇, y₁ = dq/dΩ̇;
/// * jerks Ω̈ = ±0.1 rad/s³ (at Ω̇ = 0: deformation rate y₁Ω̈, acceleration y₀Ω̈):
///   Q_Ω̈, H_Ω̈.
///
/// The loads' torque about X is the generalized force of the applied loads along the
/// rigid rotation φ, each snapshot in its own floating frame.
pub fn speed_mode(model: &Model, opts: &AnalysisOptions) -> Result<SpeedMode, AnalysisError> {
    let omega = model.spin.x;
    // the torque law stays centred on this operating speed while the snapshots'
    // speeds change, so that Q_Ω picks up its slope from the nonlinear model
    let mut pinned = model_for(model, opts).into_owned();
    pinned.hub_torque.reference_speed = Some(model.hub_torque.reference_speed.unwrap_or(omega));
    let model = &pinned;
    let mut newton = opts.newton;
    newton.tolerance = newton.tolerance.min(1e-13);
    let snapshot = |w: f64, spin_up: &SpinUp| -> Result<Snapshot, AnalysisError> {
        let mut m = model.clone();
        m.spin.x = w;
        let op = solve_spinning_up(&m, &newton, spin_up)?;
        let ff = FloatingFrame::new(&m, &op.state, opts.linearize.blade_frames);
        let mo = Motion::spinning_up(&m, &op.state, spin_up);
        let (mass, _, _) = inertia::matrices(&m, &ff, &op.state, &mo);
        let phi = rigid_rotation_mode(&m, &op);
        let dot = |a: &[f64], b: &[f64]| a.iter().zip(b).map(|(x, y)| x * y).sum::<f64>();
        // the system velocities of the snapshot: the spin Ω φ plus the relative ones
        let v: Vec<f64> = mo
            .vel
            .iter()
            .flat_map(|[p, w]| [p.x, p.y, p.z, w.x, w.y, w.z])
            .collect();
        let mphi = mass.mul_vec(&phi);
        // the load part of the residual is −Bᵀ F_ext
        let mut f = vec![0.0; m.dof_count()];
        load::force(&m, &ff, &op.state, &mut f);
        Ok(Snapshot {
            torque: -dot(&phi, &f),
            inertia: dot(&phi, &mphi),
            momentum: dot(&mphi, &v),
            state: op.state,
        })
    };
    let steady = SpinUp::default();
    let center = snapshot(omega, &steady)?;
    let ff = FloatingFrame::new(model, &center.state, opts.linearize.blade_frames);
    let scaled = |r: &[[Vector3<f64>; 2]], e: f64| r.iter().map(|x| [x[0] * e, x[1] * e]).collect();
    let fam = |h: f64, at: &dyn Fn(f64) -> Result<Snapshot, AnalysisError>| {
        family_slope(model, &ff, &center.state, h, at)
    };
    let speed = fam(0.1, &|e| snapshot(omega + e, &steady))?;
    let lag = fam(0.1, &|e| {
        snapshot(
            omega,
            &SpinUp {
                acceleration: Vector3::new(e, 0.0, 0.0),
                relative: scaled(&speed.rate, e),
                ..SpinUp::default()
            },
        )
    })?;
    let jerk = fam(0.1, &|e| {
        snapshot(
            omega,
            &SpinUp {
                relative: scaled(&lag.rate, e),
                relative_acceleration: scaled(&speed.rate, e),
                ..SpinUp::default()
            },
        )
    })?;
    let slope = model.hub_torque.slope;
    // the law's slope and the loads' torque change, both from the snapshots
    let q_w = speed.torque;
    let b = speed.momentum - lag.torque;
    let first = q_w / b;
    // Newton on the cubic from the first-order root
    let c2 = lag.momentum - jerk.torque;
    let c3 = jerk.momentum;
    let mut pole = first;
    for _ in 0..20 {
        let f = ((c3 * pole + c2) * pole + b) * pole - q_w;
        let df = (3.0 * c3 * pole + 2.0 * c2) * pole + b;
        let step = f / df;
        pole -= step;
        if step.abs() <= 1e-15 * pole.abs() {
            break;
        }
    }
    Ok(SpeedMode {
        speed: omega,
        slope,
        load_torque_slope: speed.torque - slope,
        lag_torque_slope: lag.torque,
        jerk_torque_slope: jerk.torque,
        inertia: center.inertia,
        inertia_slope: speed.inertia,
        momentum_slope: speed.momentum,
        momentum_lag_slope: lag.momentum,
        momentum_jerk_slope: jerk.momentum,
        effective_inertia: b,
        first_order_pole: first,
        pole,
    })
}

/// The speed-mode eigenvalue of a free-about-X analysis: the free rotation value of
/// largest magnitude (its partner is the rotor angle's zero) [1/s].
pub fn speed_pole(a: &super::Analysis) -> faer::c64 {
    a.free_rotation
        .iter()
        .copied()
        .max_by(|x, y| x.norm().total_cmp(&y.norm()))
        .unwrap_or_default()
}
