//! Stage 7, checks: the QZ cross-check of the free rotation values on the
//! constraint-free reduced pencil of every small block that holds them (the
//! residuals ‖(A − λE)x‖ of every pair are computed by the solvers themselves).

use super::reduce::Reduced;
use super::AnalysisOptions;
use crate::eigen::dense::{qz_reduced, EigenError, Spectrum};
use faer::c64;

/// Input: the reduced system and the free rotation values. Output: the largest
/// distance of a free rotation value to the nearest QZ eigenvalue of the blocks with
/// free hub DOFs and at most `opts.qz_max_size` structural DOFs; `None` when
/// `qz_max_size` is 0 or no block is that small.
pub fn qz_deviation(
    r: &Reduced,
    free_rotation: &[c64],
    opts: &AnalysisOptions,
) -> Result<Option<f64>, EigenError> {
    if opts.qz_max_size == 0 {
        return Ok(None);
    }
    let so = &r.system;
    let mut all = vec![];
    for (dofs, rows) in so.components(opts.coupling_tol) {
        // cross-check the blocks that hold the free rotation mode
        if dofs.len() <= opts.qz_max_size && dofs.iter().any(|x| r.hub_free.contains(x)) {
            let local: Vec<usize> = r
                .cyclic
                .iter()
                .filter_map(|c| dofs.iter().position(|d| d == c))
                .collect();
            all.extend(qz_reduced(&so.subsystem(&dofs, &rows), &local)?);
        }
    }
    if all.is_empty() {
        return Ok(None);
    }
    Ok(Some(
        free_rotation
            .iter()
            .map(|l| {
                all.iter()
                    .map(|q| (q - l).norm())
                    .fold(f64::INFINITY, f64::min)
            })
            .fold(0.0, f64::max),
    ))
}

/// Largest accepted [`qz_deviation`] [1/s]: `10·√(ε‖A‖/‖E‖) + 1e-10·max|λ|` over the
/// free rotation values — ten times the accuracy of a defective (Jordan) eigenvalue,
/// the worst either solver can attain on these values (measured on the paper's
/// tables: deviations up to 1.8e-4 1/s against a bound of 2.9e-4 1/s).
pub fn qz_tolerance(s: &Spectrum, free_rotation: &[c64]) -> f64 {
    let lmax = free_rotation.iter().map(|l| l.norm()).fold(0.0, f64::max);
    10.0 * s.jordan_accuracy() + 1e-10 * lmax
}
