//! Per-mode output: every finite eigenvalue with its frequency, damping ratio and a
//! classification from the modal participation of hub and blade coordinates.
//!
//! Participation: with `z` the structural eigenvector in multi-blade coordinates
//! (the solved coordinates when MBC was applied, otherwise `Tᵀz`) and `M` the mass
//! matrix in the same coordinates, coordinate `i` carries the weight
//! `w_i = |conj(z_i) (M z)_i|` (its share of the modal kinetic energy; `|z_i|²` if
//! the mode has no mass). The weights are summed by MBC harmonic:
//! hub (non-blade), collective, first cyclic pair (1c/1s), and the reactionless rest
//! (cyclic k ≥ 2 and differential, which exert no net force or moment on the hub).
//!
//! Classes, in order: `free rotation` (one of the 2·d smallest-magnitude
//! eigenvalues), `hub` (hub weight ≥ ½), else the largest of collective /
//! cyclic / reactionless (`blade-local`).

use super::{Complex2, ModeClass, ModeResult, Participation};
use crate::analysis::Analysis;
use crate::linalg::Triplets;
use crate::model::Model;
use crate::transform::mbc::{DofMbc, Harmonic};
use faer::c64;

fn mul(t: &Triplets, z: &[c64]) -> Vec<c64> {
    let mut y = vec![c64::new(0.0, 0.0); t.nrows];
    for &(r, c, v) in &t.entries {
        y[r] += z[c] * v;
    }
    y
}

/// Classifies every finite eigenvalue of an analysis of `model`.
pub fn classify(a: &Analysis, model: &Model) -> Vec<ModeResult> {
    let n = a.solved.n();
    // Harmonic of each coordinate, and the transformation to MBC coordinates when
    // the solved system is physical.
    let (harm, t): (Vec<Harmonic>, Option<DofMbc>) = match &a.harmonics {
        Some(h) => (h.clone(), None),
        None => match (model.blade_count >= 3)
            .then(|| DofMbc::new(model, &a.op.constraints).ok())
            .flatten()
        {
            Some(m) => (m.harmonic.clone(), Some(m)),
            None => (
                model
                    .bodies
                    .iter()
                    .flat_map(|b| {
                        let h = if b.blade.is_some() {
                            Harmonic::Cosine(2)
                        } else {
                            Harmonic::NonBlade
                        };
                        std::iter::repeat_n(h, 6)
                    })
                    .collect(),
                None,
            ),
        },
    };
    let two_d = 2 * a.rigid_dofs;
    let mut out = Vec::with_capacity(a.spectrum.eigenvalues.len());
    for (idx, (lam, z)) in a
        .spectrum
        .eigenvalues
        .iter()
        .zip(&a.spectrum.vectors)
        .enumerate()
    {
        let mz = mul(&a.solved.mass, z);
        let (zm, mzm) = match &t {
            Some(t) => (t.to_mbc_c(z), t.to_mbc_c(&mz)),
            None => (z.clone(), mz),
        };
        let mut w: Vec<f64> = (0..n.min(zm.len()))
            .map(|i| (zm[i].conj() * mzm[i]).norm())
            .collect();
        if !(w.iter().sum::<f64>() > 0.0) {
            w = zm.iter().map(|v| v.norm_sqr()).collect();
        }
        let total: f64 = w.iter().sum::<f64>().max(f64::MIN_POSITIVE);
        let mut p = Participation::default();
        let mut by_harmonic: Vec<(Harmonic, f64)> = vec![];
        for (i, wi) in w.iter().enumerate() {
            let h = harm.get(i).copied().unwrap_or(Harmonic::NonBlade);
            let f = wi / total;
            match h {
                Harmonic::NonBlade => p.hub += f,
                Harmonic::Collective => p.collective += f,
                Harmonic::Cosine(1) | Harmonic::Sine(1) => p.cyclic += f,
                _ => p.reactionless += f,
            }
            match by_harmonic.iter_mut().find(|(g, _)| *g == h) {
                Some(e) => e.1 += f,
                None => by_harmonic.push((h, f)),
            }
        }
        let harmonic = by_harmonic
            .iter()
            .max_by(|x, y| x.1.total_cmp(&y.1))
            .map(|(h, _)| h.label())
            .unwrap_or_else(|| "hub".into());
        let class = if idx < two_d {
            ModeClass::FreeRotation
        } else if p.hub >= 0.5 {
            ModeClass::Hub
        } else if p.collective >= p.cyclic && p.collective >= p.reactionless {
            ModeClass::Collective
        } else if p.cyclic >= p.reactionless {
            ModeClass::Cyclic
        } else {
            ModeClass::BladeLocal
        };
        let norm = lam.norm();
        out.push(ModeResult {
            index: idx,
            lambda: Complex2::from(lam),
            frequency_hz: lam.im.abs() / (2.0 * std::f64::consts::PI),
            damping_ratio: (norm > 0.0).then(|| -lam.re / norm),
            class,
            harmonic,
            participation: p,
            residual: a.spectrum.residuals.get(idx).copied().unwrap_or(0.0),
        });
    }
    out
}
