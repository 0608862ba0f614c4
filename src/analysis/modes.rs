//! Stage 8, the modes engineers read: the spectrum of an [`Analysis`] with its
//! eigenvectors mapped to physical floating-frame coordinates (undoing MBC where
//! the dense path applied it), an accuracy bound per eigenvalue, and the rows of
//! [`crate::modal::modes`] (conjugate pairs merged, names, participation).

use super::Analysis;
use crate::modal::{accuracy_bound, modes, ModalSet, SpectrumInput};
use crate::model::Model;
use crate::transform::mbc::DofMbc;
use faer::c64;

/// The accuracy |δλ| [1/s] of every eigenvalue of `a`:
///
/// * the dense path (and the Krylov–Schur option's dense fallback): the
///   condition-aware certificate of [`crate::eigen::dense::Spectrum::accuracy`] —
///   per value `|μ − μ'| + ε·Σ|w|(|A||x| + |λ||E||x|)/|wᵀEx|` from its right and
///   left eigenvectors after a two-sided refinement on the Ruiz-balanced full
///   pencil, or the cluster bound where that is smaller (nearly multiple values);
///   `max(normwise, √(ε‖A‖/‖E‖))` for values at the Jordan floor;
/// * the Krylov–Schur paths: [`accuracy_bound`] from the pair's backward error,
///   combined by max with the Krylov–Schur attainable accuracy where it computed
///   one (`KrylovResult::attainable_accuracy`, condition-based).
pub fn accuracies(a: &Analysis) -> Vec<f64> {
    let s = &a.spectrum;
    s.eigenvalues
        .iter()
        .enumerate()
        .map(|(i, l)| {
            let from_residual = match s.accuracy.get(i) {
                Some(&acc) => acc,
                None => accuracy_bound(
                    s.residuals.get(i).copied().unwrap_or(0.0),
                    *l,
                    s.norm_a,
                    s.norm_e,
                ),
            };
            match &a.krylov {
                Some(k) => k
                    .attainable_accuracy
                    .get(i)
                    .map_or(from_residual, |&x| x.max(from_residual)),
                None => from_residual,
            }
        })
        .collect()
}

/// The modes of an analysis of `model` (`blade_frames`: the linearization option the
/// analysis ran with).
pub fn modal_set(a: &Analysis, model: &Model, blade_frames: bool) -> ModalSet {
    let s = &a.spectrum;
    let t = a
        .harmonics
        .as_ref()
        .and_then(|_| DofMbc::new(model, &a.op.constraints).ok());
    let physical: Vec<Vec<c64>>;
    let vectors: &[Vec<c64>] = match &t {
        Some(t) => {
            physical = s
                .vectors
                .iter()
                .map(|v| {
                    if v.len() == t.len() {
                        t.to_physical_c(v)
                    } else {
                        v.clone()
                    }
                })
                .collect();
            &physical
        }
        None => &s.vectors,
    };
    let acc = accuracies(a);
    modes(
        model,
        &a.terms.mass,
        blade_frames,
        SpectrumInput {
            eigenvalues: &s.eigenvalues,
            vectors,
            residuals: &s.residuals,
            accuracy: &acc,
            free_rotation: a.free_rotation.len(),
        },
    )
}
