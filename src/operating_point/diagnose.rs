//! The explanation of a singular Newton system ([`diagnose`]).

use super::{OperatingPointError, COMPONENT_LABELS};
use crate::linalg::Triplets;
use crate::model::Model;

/// A singular Newton system, explained: a mechanism (a DOF with neither stiffness
/// nor constraint, named by body), a badly scaled model (the ratio of the largest
/// to the smallest stiffness on the diagonal), or else redundant joints or a
/// stiffness that cancels at this state.
pub(super) fn diagnose(
    model: &Model,
    k: &Triplets,
    cq: &Triplets,
    e: OperatingPointError,
) -> OperatingPointError {
    let OperatingPointError::Singular(what) = e else {
        return e;
    };
    let n = k.nrows;
    let mut row_abs = vec![0.0_f64; n];
    let mut diag = vec![0.0_f64; n];
    for &(i, j, v) in &k.entries {
        row_abs[i] += v.abs();
        if i == j {
            diag[i] += v;
        }
    }
    let mut constrained = vec![false; n];
    for &(_, j, v) in &cq.entries {
        if v != 0.0 {
            constrained[j] = true;
        }
    }
    let label = |i: usize| {
        let b = i / 6;
        format!(
            "`{}` {}",
            model.bodies.get(b).map_or("?", |x| x.name.as_str()),
            COMPONENT_LABELS[i % 6]
        )
    };
    let free: Vec<usize> = (0..n)
        .filter(|&i| row_abs[i] == 0.0 && !constrained[i])
        .collect();
    let cause = if !free.is_empty() {
        format!(
            "a mechanism: {} has neither stiffness nor a joint (an unconstrained body or DOF){}",
            free.iter()
                .take(3)
                .map(|&i| label(i))
                .collect::<Vec<_>>()
                .join(", "),
            if free.len() > 3 {
                format!(" and {} more", free.len() - 3)
            } else {
                String::new()
            }
        )
    } else {
        let (mut hi, mut lo) = ((0usize, 0.0_f64), (0usize, f64::INFINITY));
        for (i, d) in diag.iter().map(|d| d.abs()).enumerate() {
            if d > hi.1 {
                hi = (i, d);
            }
            if d > 0.0 && d < lo.1 {
                lo = (i, d);
            }
        }
        let ratio = hi.1 / lo.1;
        if ratio > 1e12 {
            format!(
                "a badly scaled model: the largest stiffness on the diagonal ({} N/m or N·m/rad at {}) is {} times the smallest ({} at {}); give stiffnesses and loads of physical magnitude",
                crate::math::short(hi.1),
                label(hi.0),
                crate::math::short(ratio),
                crate::math::short(lo.1),
                label(lo.0)
            )
        } else {
            "redundant or conflicting joints, or stiffnesses that cancel at this state (e.g. compressive loads at buckling)".into()
        }
    };
    OperatingPointError::Singular(format!("{what}: likely {cause}"))
}
