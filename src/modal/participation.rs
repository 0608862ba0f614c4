//! How a mode's kinetic energy splits: over the hub, the generator, other bodies and
//! the blades; the blades' share by blade harmonic (collective, backward / forward
//! whirl of order k, differential) and by motion (flap, edge, torsion, axial).
//!
//! Blade harmonics: with `u_i` one component of one body of blade i (blade i at
//! azimuth `ψ_i = 2πi/N`), the discrete Fourier coefficients over the blades
//!
//! ```text
//! c_k = (1/N) Σ_i u_i e^{+ikψ_i},   u_i = Σ_k c_k e^{−ikψ_i},   k = 0 … N−1
//! ```
//! split the blade motion into patterns. For the representative of a mode with
//! `Im λ = ω ≥ 0` (motion `Re(z e^{λt})`), `c_k e^{i(ωt − kψ)}` has its crest at
//! `kψ = ωt`: it travels with the rotation (ψ grows in the direction of rotation for
//! Ω > 0), a **forward whirl** (FW) of order k, seen from the ground at `ω + kΩ`;
//! `c_{N−k}` is the **backward whirl** (BW) of order k, seen at `|ω − kΩ|`; `c_0` is
//! the collective and, for even N, `c_{N/2}` the differential pattern (the same in
//! both frames). For Ω < 0 forward and backward swap; at Ω = 0 the labels follow
//! the +X convention. Energies use Parseval, `Σ_i w|u_i|² = N w Σ_k |c_k|²`, with
//! the blade-average weight `w` of the component.
//!
//! Hub in-plane motion (Y, Z translation; tilt about Y, Z; hub-frame components)
//! is a whirl of order 1 by the same convention: forward weight `|a_Y + i a_Z|²`,
//! backward `|a_Y − i a_Z|²`.

use super::layout::Layout;
use faer::c64;
use serde::Serialize;

/// Fractions of a mode's kinetic energy `Σ w_j |x_j|²` (see [`super::layout`]). The
/// body shares (`hub`, `drivetrain`, `other`, and the blade harmonics) sum to 1;
/// the motion shares (`flap`, `edge`, `torsion`, `axial`) sum to the blades' share.
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct Participation {
    /// Hub DOFs (the rigid-rotor motion: they carry every body).
    pub hub: f64,
    /// The drivetrain's generator.
    pub drivetrain: f64,
    /// Other non-blade bodies.
    pub other: f64,
    /// Blades, all in phase.
    pub collective: f64,
    /// Blades, backward whirl of order k = 1, 2, … (`backward[k − 1]`).
    pub backward: Vec<f64>,
    /// Blades, forward whirl of order k = 1, 2, … (`forward[k − 1]`).
    pub forward: Vec<f64>,
    /// Blades, alternating (even N only).
    pub differential: f64,
    /// Blade motion out of the rotor plane (deflection and slope).
    pub flap: f64,
    /// Blade motion in the rotor plane (deflection and slope).
    pub edge: f64,
    /// Blade rotation about the span.
    pub torsion: f64,
    /// Blade motion along the span.
    pub axial: f64,
}

/// Energies of the hub's motions (unnormalized): along the axis, in the rotor plane
/// (forward, backward), rotation about the axis, tilt (forward, backward).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct HubMotion {
    pub axial: f64,
    pub in_plane_forward: f64,
    pub in_plane_backward: f64,
    pub roll: f64,
    pub tilt_forward: f64,
    pub tilt_backward: f64,
}

impl HubMotion {
    pub fn total(&self) -> f64 {
        self.axial
            + self.in_plane_forward
            + self.in_plane_backward
            + self.roll
            + self.tilt_forward
            + self.tilt_backward
    }
}

/// A mode's decomposition: its participation and the hub's motion.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Decomposition {
    pub participation: Participation,
    pub hub: HubMotion,
    /// Total weight `Σ w_j |x_j|²` (the normalizer of the fractions).
    pub total: f64,
}

/// Weighted squared norm of six components.
fn energy6(z: &[c64], k: usize, w: &[f64; 6]) -> f64 {
    (0..6).map(|j| w[j] * z[k + j].norm_sqr()).sum()
}

/// A blade body's coned components (axial, edge, flap, torsion, flap slope, edge
/// slope) from the mode vector `z`.
pub fn coned(z: &[c64], b: &super::layout::BladeBody) -> [c64; 6] {
    let mut out = [c64::new(0.0, 0.0); 6];
    for r in 0..3 {
        for c in 0..3 {
            out[r] += z[b.dof + c] * b.trans[(r, c)];
            out[3 + r] += z[b.dof + 3 + c] * b.rot[(r, c)];
        }
    }
    out
}

fn hub_motion(z: &[c64], l: &Layout, forward_sign: f64) -> HubMotion {
    let h = l.hub;
    let w = &l.hub_weight;
    let i = c64::new(0.0, forward_sign);
    let circ = |a: usize| {
        // forward |a_Y + i a_Z|², backward |a_Y − i a_Z|², each half the energy of a
        // pure circular motion (|a_Y|² + |a_Z|² = (F + B)/2)
        let (y, zc) = (z[h + a + 1], z[h + a + 2]);
        let wy = 0.5 * (w[a + 1] + w[a + 2]);
        (
            0.5 * wy * (y + i * zc).norm_sqr(),
            0.5 * wy * (y - i * zc).norm_sqr(),
        )
    };
    let (pf, pb) = circ(0);
    let (tf, tb) = circ(3);
    HubMotion {
        axial: w[0] * z[h].norm_sqr(),
        in_plane_forward: pf,
        in_plane_backward: pb,
        roll: w[3] * z[h + 3].norm_sqr(),
        tilt_forward: tf,
        tilt_backward: tb,
    }
}

/// The decomposition of mode vector `z` (physical floating-frame coordinates, any
/// scale) on `layout`.
pub fn decompose(z: &[c64], l: &Layout) -> Decomposition {
    let forward_sign = if l.speed < 0.0 { -1.0 } else { 1.0 };
    let hub = hub_motion(z, l, forward_sign);
    let e_hub = hub.total();
    let e_gen = l.generator.map_or(0.0, |(k, w)| energy6(z, k, &w));
    let e_other: f64 = l.others.iter().map(|(k, w)| energy6(z, *k, w)).sum();
    let n = l.blades;
    let per = l.bodies.first().map_or(0, |b| b.len());
    let mut by_k = vec![0.0; n];
    let (mut flap, mut edge, mut torsion, mut axial) = (0.0, 0.0, 0.0, 0.0);
    for slot in 0..per {
        let comps: Vec<[c64; 6]> = (0..n).map(|i| coned(z, &l.bodies[i][slot])).collect();
        for j in 0..6 {
            let w: f64 = (0..n).map(|i| l.bodies[i][slot].weight[j]).sum::<f64>() / n as f64;
            if w == 0.0 {
                continue;
            }
            let e: f64 = (0..n)
                .map(|i| l.bodies[i][slot].weight[j] * comps[i][j].norm_sqr())
                .sum();
            match j {
                0 => axial += e,
                1 | 5 => edge += e,
                2 | 4 => flap += e,
                _ => torsion += e,
            }
            for (k, acc) in by_k.iter_mut().enumerate() {
                let mut c = c64::new(0.0, 0.0);
                for (i, u) in comps.iter().enumerate() {
                    let a = 2.0 * std::f64::consts::PI * (k * i) as f64 / n as f64;
                    c += u[j] * c64::new(a.cos(), a.sin());
                }
                c /= n as f64;
                *acc += n as f64 * w * c.norm_sqr();
            }
        }
    }
    let total = e_hub + e_gen + e_other + by_k.iter().sum::<f64>();
    let t = if total > 0.0 { total } else { 1.0 };
    let mut p = Participation {
        hub: e_hub / t,
        drivetrain: e_gen / t,
        other: e_other / t,
        flap: flap / t,
        edge: edge / t,
        torsion: torsion / t,
        axial: axial / t,
        ..Participation::default()
    };
    if n > 0 {
        p.collective = by_k[0] / t;
        for k in 1..=(n - 1) / 2 {
            let (f, b) = (by_k[k] / t, by_k[n - k] / t);
            let (f, b) = if forward_sign > 0.0 { (f, b) } else { (b, f) };
            p.forward.push(f);
            p.backward.push(b);
        }
        if n.is_multiple_of(2) {
            p.differential = by_k[n / 2] / t;
        }
    }
    Decomposition {
        participation: p,
        hub,
        total,
    }
}
