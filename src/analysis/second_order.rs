//! Stage 3, the linearized second-order system (Eq. 10): the named terms of
//! [`crate::linearize::Terms`] summed as the included switches say,
//! `M z̈ + R ż + K z + C_qᵀ γ = 0`, `C_q z = 0`.

use super::AnalysisError;
use crate::linearize::{Include, Terms};
use crate::system::SecondOrder;

/// Input: the named terms and the switches. Output: `(M, R, K, C_q)` with
/// `R = R_Q + R_s + [R_i]` and `K = K_m + K_s + [K_g (+ K_sm)] + [K_i] + [K_c] + [K_f]`
/// ([`Terms::damping`], [`Terms::stiffness`]); a non-finite entry is an error naming
/// the matrix (the model data overflow).
pub fn second_order(terms: &Terms, include: &Include) -> Result<SecondOrder, AnalysisError> {
    let so = SecondOrder {
        mass: terms.mass.clone(),
        damping: terms.damping(include),
        stiffness: terms.stiffness(include),
        cq: terms.cq.clone(),
    };
    for (name, t) in [
        ("M", &so.mass),
        ("R", &so.damping),
        ("K", &so.stiffness),
        ("C_q", &so.cq),
    ] {
        if t.entries.iter().any(|e| !e.2.is_finite()) {
            return Err(AnalysisError::NonFinite(name.into()));
        }
    }
    Ok(so)
}
