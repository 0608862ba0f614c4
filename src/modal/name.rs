//! Mode names from the eigenvector: the blade harmonic (collective, backward /
//! forward whirl, differential) or the hub, the drivetrain or the free rotation,
//! the dominant motion (flap, edge, torsion, axial; for the hub: axial, in-plane,
//! roll, tilt) and the order (1st, 2nd, … within the same harmonic and motion, by
//! frequency).
//!
//! Rules, in order, on the [`Participation`] of a mode:
//! 1. a free-rotation value (one of the 2·d smallest) → `free rotation`;
//! 2. the generator's share ≥ [`DRIVETRAIN_SHARE`] → `drivetrain`;
//! 3. the hub's share ≥ ½ → `hub <motion>` (its largest of axial, in-plane, roll, tilt);
//! 4. otherwise the blade harmonic with the largest share and the blade motion with
//!    the largest share: `collective`, `BW` / `FW` (order-1 whirl; `BW2`, `FW2`, … for
//!    k ≥ 2), `cyclic` / `cyclic2` … (a real root: no whirl direction),
//!    `differential`; motion `flap`, `edge`, `torsion` or `axial`.
//!
//! The name is `"<order> <harmonic> <motion>"`, e.g. `1st BW flap`, `2nd collective
//! edge`, `1st hub tilt`, `1st drivetrain`.

use super::participation::{Decomposition, Participation};
use serde::Serialize;

/// The generator's kinetic-energy share above which a mode is the drivetrain's.
pub const DRIVETRAIN_SHARE: f64 = 0.05;

/// What carries a mode (its harmonic column).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Harmonic {
    /// One of the 2·d smallest-magnitude eigenvalues.
    FreeRotation,
    /// The generator moves (shaft torsion).
    Drivetrain,
    /// The hub carries at least half the kinetic energy.
    Hub,
    /// All blades in phase.
    Collective,
    /// Blade pattern whirling against the rotation, order k.
    Backward(usize),
    /// Blade pattern whirling with the rotation, order k.
    Forward(usize),
    /// Cyclic pattern of order k of a real root (no whirl direction).
    Cyclic(usize),
    /// Neighbouring blades in antiphase (even N).
    Differential,
}

impl Harmonic {
    /// The label in names and tables.
    pub fn label(&self) -> String {
        match self {
            Harmonic::FreeRotation => "free rotation".into(),
            Harmonic::Drivetrain => "drivetrain".into(),
            Harmonic::Hub => "hub".into(),
            Harmonic::Collective => "collective".into(),
            Harmonic::Backward(1) => "BW".into(),
            Harmonic::Backward(k) => format!("BW{k}"),
            Harmonic::Forward(1) => "FW".into(),
            Harmonic::Forward(k) => format!("FW{k}"),
            Harmonic::Cyclic(1) => "cyclic".into(),
            Harmonic::Cyclic(k) => format!("cyclic{k}"),
            Harmonic::Differential => "differential".into(),
        }
    }

    /// The frame shift s: a rotating-frame frequency f is seen from the ground at
    /// `|f + s·Ω/2π|` (forward +k, backward −k, otherwise 0).
    pub fn shift(&self) -> i32 {
        match self {
            Harmonic::Forward(k) => *k as i32,
            Harmonic::Backward(k) => -(*k as i32),
            _ => 0,
        }
    }
}

/// The dominant motion of a mode.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Motion {
    /// Blade: out of the rotor plane.
    Flap,
    /// Blade: in the rotor plane.
    Edge,
    /// Blade: rotation about the span.
    Torsion,
    /// Blade: along the span; hub: along the rotor axis.
    Axial,
    /// Hub: translation in the rotor plane.
    InPlane,
    /// Hub: rotation about the rotor axis.
    Roll,
    /// Hub: rotation about an in-plane axis.
    Tilt,
    /// Free rotation and drivetrain modes: no motion label.
    None,
}

impl Motion {
    pub fn label(&self) -> &'static str {
        match self {
            Motion::Flap => "flap",
            Motion::Edge => "edge",
            Motion::Torsion => "torsion",
            Motion::Axial => "axial",
            Motion::InPlane => "in-plane",
            Motion::Roll => "roll",
            Motion::Tilt => "tilt",
            Motion::None => "",
        }
    }
}

/// The largest of `(value, item)` pairs (the first on ties).
fn largest<T: Copy>(items: &[(f64, T)]) -> Option<T> {
    let mut best: Option<(f64, T)> = None;
    for &(v, t) in items {
        if best.is_none_or(|b| v > b.0) {
            best = Some((v, t));
        }
    }
    best.map(|b| b.1)
}

/// The harmonic and motion of a mode, `free_rotation` if it is one of the 2·d
/// smallest values, `real` for a real root (its cyclic patterns have no direction).
/// Returns the harmonic, the motion and, for hub modes, the frame shift of the hub's
/// whirl (±1 when in-plane motion or tilt dominates the hub's energy).
pub fn classify(d: &Decomposition, free_rotation: bool, real: bool) -> (Harmonic, Motion, i32) {
    let p: &Participation = &d.participation;
    if free_rotation {
        return (Harmonic::FreeRotation, Motion::None, 0);
    }
    if p.drivetrain >= DRIVETRAIN_SHARE {
        return (Harmonic::Drivetrain, Motion::None, 0);
    }
    if p.hub >= 0.5 {
        let h = &d.hub;
        let motion = largest(&[
            (h.axial, Motion::Axial),
            (h.in_plane_forward + h.in_plane_backward, Motion::InPlane),
            (h.roll, Motion::Roll),
            (h.tilt_forward + h.tilt_backward, Motion::Tilt),
        ])
        .unwrap_or(Motion::Axial);
        let (f, b) = (
            h.in_plane_forward + h.tilt_forward,
            h.in_plane_backward + h.tilt_backward,
        );
        let shift = if real || !matches!(motion, Motion::InPlane | Motion::Tilt) {
            0
        } else if f >= b {
            1
        } else {
            -1
        };
        return (Harmonic::Hub, motion, shift);
    }
    let mut families: Vec<(f64, Harmonic)> = vec![(p.collective, Harmonic::Collective)];
    for (k, (b, f)) in p.backward.iter().zip(&p.forward).enumerate() {
        if real {
            families.push((b + f, Harmonic::Cyclic(k + 1)));
        } else {
            families.push((*b, Harmonic::Backward(k + 1)));
            families.push((*f, Harmonic::Forward(k + 1)));
        }
    }
    families.push((p.differential, Harmonic::Differential));
    let harmonic = largest(&families).unwrap_or(Harmonic::Collective);
    let motion = largest(&[
        (p.flap, Motion::Flap),
        (p.edge, Motion::Edge),
        (p.torsion, Motion::Torsion),
        (p.axial, Motion::Axial),
    ])
    .unwrap_or(Motion::Flap);
    (harmonic, motion, harmonic.shift())
}

/// English ordinal: 1st, 2nd, 3rd, 4th, … 11th, 12th, 13th, 21st, …
pub fn ordinal(n: usize) -> String {
    let suffix = match (n % 10, n % 100) {
        (_, 11..=13) => "th",
        (1, _) => "st",
        (2, _) => "nd",
        (3, _) => "rd",
        _ => "th",
    };
    format!("{n}{suffix}")
}

/// The name of a mode of `harmonic` and `motion` that is the `order`-th of its kind.
pub fn name(harmonic: Harmonic, motion: Motion, order: usize) -> String {
    match harmonic {
        Harmonic::FreeRotation => "free rotation".into(),
        Harmonic::Drivetrain => format!("{} drivetrain", ordinal(order)),
        _ => format!("{} {} {}", ordinal(order), harmonic.label(), motion.label()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ordinals() {
        let got: Vec<String> = [1, 2, 3, 4, 11, 12, 13, 21, 22, 23, 101, 111]
            .iter()
            .map(|&n| ordinal(n))
            .collect();
        assert_eq!(
            got,
            [
                "1st", "2nd", "3rd", "4th", "11th", "12th", "13th", "21st", "22nd", "23rd",
                "101st", "111th"
            ]
        );
    }

    #[test]
    fn names() {
        assert_eq!(name(Harmonic::Backward(1), Motion::Flap, 1), "1st BW flap");
        assert_eq!(name(Harmonic::Forward(2), Motion::Edge, 3), "3rd FW2 edge");
        assert_eq!(
            name(Harmonic::Drivetrain, Motion::None, 1),
            "1st drivetrain"
        );
        assert_eq!(
            name(Harmonic::FreeRotation, Motion::None, 1),
            "free rotation"
        );
        assert_eq!(name(Harmonic::Hub, Motion::Tilt, 2), "2nd hub tilt");
    }
}
