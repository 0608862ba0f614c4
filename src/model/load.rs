//! External loads applied at a body's reference point.
//!
//! * Follower loads keep their direction in the body's local frame: `F = R f_local`.
//!   Their load stiffness `K_f = −∂F/∂θ = R f̃_local` (mixed basis, translation rows,
//!   rotation columns) is its own switchable term; the paper does not include it.
//! * Constant-direction loads keep their inertial direction. At a steady rotating
//!   operating point only components along the spin axis are steady; the operating
//!   point rejects others.

use nalgebra::Vector3;

/// How a load's direction behaves when the body rotates.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum LoadKind {
    /// Turns with the body (force and torque given in body-local components).
    Follower,
    /// Fixed in the inertial frame (force and torque given in inertial components).
    ConstantDirection,
}

/// A force [N] and torque [N·m] applied at a body's reference point.
#[derive(Clone, Debug)]
pub struct Load {
    pub body: usize,
    pub kind: LoadKind,
    /// Force [N]: body-local components for follower loads, inertial otherwise.
    pub force: Vector3<f64>,
    /// Torque [N·m]: body-local for follower loads, inertial otherwise.
    pub torque: Vector3<f64>,
}
