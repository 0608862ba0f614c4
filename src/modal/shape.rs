//! Mode shapes as engineers plot them: each blade's flap, edge, torsion and axial
//! deflection against the span (coned blade frame, [`super::layout`]), and the hub's
//! six components, from one mode's eigenvector.
//!
//! Normalization: the largest translation (flap, edge or axial, any blade, any
//! station) is 1 and real positive — for a mode whose dominant motion is torsion,
//! the largest torsion angle is 1 rad instead. The blades of a cyclic mode then show
//! their phase: blade i of a whirl of order k lags blade 0 by ±k·2πi/N.

use super::layout::Layout;
use super::modes::Mode;
use super::name::Motion;
use super::participation::coned;
use faer::c64;

/// One blade's deflections at its stations, root to tip.
#[derive(Clone, Debug, PartialEq)]
pub struct BladeShape {
    /// Out of the rotor plane [normalized].
    pub flap: Vec<c64>,
    /// In the rotor plane.
    pub edge: Vec<c64>,
    /// Rotation about the span [rad, normalized].
    pub torsion: Vec<c64>,
    /// Along the span.
    pub axial: Vec<c64>,
}

/// A mode's shape on the blades and the hub.
#[derive(Clone, Debug, PartialEq)]
pub struct ModeShape {
    /// Stations: distance from the blade root along the coned span [m].
    pub span: Vec<f64>,
    pub blades: Vec<BladeShape>,
    /// Hub: translation X, Y, Z, rotation about X, Y, Z (hub frame), same scale.
    pub hub: [c64; 6],
    /// What was set to 1: `"translation"` or `"torsion"`.
    pub normalized_by: &'static str,
}

/// The shape of `mode` on `layout`; `None` without its eigenvector or blades.
pub fn shape(mode: &Mode, layout: &Layout) -> Option<ModeShape> {
    let z = &mode.vector;
    if z.len() != layout.n || layout.blades == 0 {
        return None;
    }
    let span: Vec<f64> = layout.bodies[0].iter().map(|b| b.span).collect();
    let mut blades: Vec<BladeShape> = layout
        .bodies
        .iter()
        .map(|bodies| {
            let c: Vec<[c64; 6]> = bodies.iter().map(|b| coned(z, b)).collect();
            BladeShape {
                axial: c.iter().map(|x| x[0]).collect(),
                edge: c.iter().map(|x| x[1]).collect(),
                flap: c.iter().map(|x| x[2]).collect(),
                torsion: c.iter().map(|x| x[3]).collect(),
            }
        })
        .collect();
    let torsion = mode.motion == Motion::Torsion;
    let big = blades
        .iter()
        .flat_map(|b| {
            if torsion {
                b.torsion.iter().collect::<Vec<_>>()
            } else {
                b.flap.iter().chain(&b.edge).chain(&b.axial).collect()
            }
        })
        .copied()
        .max_by(|a, b| a.norm().total_cmp(&b.norm()))?;
    let s = if big.norm() > 0.0 {
        big.conj() / big.norm_sqr()
    } else {
        c64::new(1.0, 0.0)
    };
    for b in &mut blades {
        for v in [&mut b.flap, &mut b.edge, &mut b.torsion, &mut b.axial] {
            v.iter_mut().for_each(|x| *x *= s);
        }
    }
    let hub: [c64; 6] = std::array::from_fn(|j| z[layout.hub + j] * s);
    Some(ModeShape {
        span,
        blades,
        hub,
        normalized_by: if torsion { "torsion" } else { "translation" },
    })
}
