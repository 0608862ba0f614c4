//! Per-mode output (`modes` of a `results.json` row): one entry per mode (conjugate
//! pairs merged) with its name, frequencies (damped, per revolution, ground frame),
//! damping ratio against its resolvable bound, participation and residual; the
//! normalized blade shapes for the modes the report shows. See
//! [`crate::modal`] for the rules and `studies/README.md` for the keys.

use super::Complex2;
use crate::modal::{shape, ModalSet, Mode, ModeLimit, ModeShape, Participation};
use serde::Serialize;

/// A complex number as `[re, im]`, single precision (mode shapes).
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Complex1(pub [f32; 2]);

fn c1(z: &faer::c64) -> Complex1 {
    Complex1([z.re as f32, z.im as f32])
}

/// One blade's normalized deflections along the span.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct BladeShapeResult {
    pub flap: Vec<Complex1>,
    pub edge: Vec<Complex1>,
    pub torsion: Vec<Complex1>,
    pub axial: Vec<Complex1>,
}

/// A mode's shape (see [`crate::modal::shape`]).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ShapeResult {
    /// Stations: distance from the blade root along the coned span [m].
    pub span_m: Vec<f64>,
    /// `"translation"` (the largest flap / edge / axial deflection is 1) or
    /// `"torsion"` (the largest torsion angle is 1 rad).
    pub normalized_by: &'static str,
    /// Blade 1, 2, … (blade i at azimuth 2π(i−1)/N).
    pub blades: Vec<BladeShapeResult>,
    /// Hub translation X, Y, Z and rotation about X, Y, Z, same scale.
    pub hub: [Complex1; 6],
}

impl From<&ModeShape> for ShapeResult {
    fn from(s: &ModeShape) -> Self {
        let v = |x: &[faer::c64]| x.iter().map(c1).collect();
        ShapeResult {
            span_m: s.span.clone(),
            normalized_by: s.normalized_by,
            blades: s
                .blades
                .iter()
                .map(|b| BladeShapeResult {
                    flap: v(&b.flap),
                    edge: v(&b.edge),
                    torsion: v(&b.torsion),
                    axial: v(&b.axial),
                })
                .collect(),
            hub: std::array::from_fn(|j| c1(&s.hub[j])),
        }
    }
}

/// One mode of a case.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ModeResult {
    /// Row in the case's mode table (rows sorted by |λ|).
    pub index: usize,
    /// E.g. `1st BW flap`, `2nd collective edge`, `free rotation` (`studies/README.md`).
    pub name: String,
    /// `free-rotation`, `drivetrain`, `hub`, `collective`, `BW`, `FW`, `BW2`, …,
    /// `cyclic` (real roots), `differential`.
    pub harmonic: String,
    /// `flap`, `edge`, `torsion`, `axial` (blades); `axial`, `in-plane`, `roll`,
    /// `tilt` (hub); empty for the free rotation and the drivetrain.
    pub motion: &'static str,
    /// 1-based order among the modes of the same harmonic and motion.
    pub order: usize,
    /// λ [1/s], the representative with Im λ ≥ 0.
    pub lambda: Complex2,
    /// A real root (no oscillation): shown as `real (λ = …)`.
    pub real: bool,
    /// Damped frequency Im λ / 2π [Hz], rotating frame.
    pub frequency_hz: f64,
    /// f / (Ω/2π); absent at Ω = 0.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub per_rev: Option<f64>,
    /// Frequency seen from the ground [Hz]: f + kΩ/2π for a forward whirl of order
    /// k, |f − kΩ/2π| for a backward one, f otherwise.
    pub ground_frequency_hz: f64,
    /// Damping ratio −Re λ/|λ| [−], 0 where |Re λ| is below the accuracy bound
    /// (`damping_resolved = false`); `null` for λ = 0.
    pub damping_ratio: Option<f64>,
    /// The accuracy bound on the damping ratio, `accuracy / |λ|`.
    pub damping_bound: Option<f64>,
    pub damping_resolved: bool,
    /// Estimated bound on |δλ| [1/s].
    pub accuracy: f64,
    pub participation: Participation,
    /// Backward error of the eigenpair on the full pencil.
    pub residual: f64,
    /// The normalized blade shapes (only for the modes the report shows).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub shape: Option<ShapeResult>,
}

/// The output entry of mode `m` at rotor speed `speed` [rad/s].
pub fn mode_result(m: &Mode, speed: f64) -> ModeResult {
    let resolved = m.damping_resolved();
    ModeResult {
        index: m.index,
        name: m.name.clone(),
        harmonic: match m.harmonic {
            crate::modal::Harmonic::FreeRotation => "free-rotation".into(),
            h => h.label(),
        },
        motion: m.motion.label(),
        order: m.order,
        lambda: Complex2::from(&m.lambda),
        real: m.real,
        frequency_hz: m.frequency_hz(),
        per_rev: m.per_rev(speed),
        ground_frequency_hz: m.ground_frequency_hz(speed),
        damping_ratio: m.damping_ratio().map(|z| if resolved { z } else { 0.0 }),
        damping_bound: m.damping_bound(),
        damping_resolved: resolved,
        accuracy: m.accuracy,
        participation: m.participation.clone(),
        residual: m.residual,
        shape: None,
    }
}

/// The entries of the modes within `limit`, with their shapes if `shapes`.
pub fn mode_results(set: &ModalSet, limit: &ModeLimit, shapes: bool) -> Vec<ModeResult> {
    set.modes
        .iter()
        .filter(|m| limit.admits(m.index, m.frequency_hz()))
        .map(|m| {
            let mut r = mode_result(m, set.speed);
            if shapes {
                r.shape = shape(m, &set.layout).as_ref().map(ShapeResult::from);
            }
            r
        })
        .collect()
}
