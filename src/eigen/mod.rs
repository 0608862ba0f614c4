//! Eigenanalysis of the descriptor pencil: assembly (Eq. 12), solvers that take only
//! matrices (dense, Krylov–Schur), and the modal layer that knows which eigenvalues
//! are which.
pub mod dense;
pub mod inverse_iteration;
pub mod krylov_schur;
pub mod massless;
pub mod modes;
/// The second-order system and its pencil live in [`crate::system`]; re-exported so
/// `eigen::pencil::SecondOrder` keeps working.
pub use crate::system as pencil;
pub mod shift_invert;
pub mod sparse;

/// The order of every eigenvalue list: by |λ|, then Im λ, then Re λ (conjugate
/// pairs negative imaginary part first; deterministic for equal magnitudes).
pub fn by_magnitude(a: &faer::c64, b: &faer::c64) -> std::cmp::Ordering {
    a.norm()
        .total_cmp(&b.norm())
        .then(a.im.total_cmp(&b.im))
        .then(a.re.total_cmp(&b.re))
}

/// Index sets of the clusters among the values `idx` of `values`: chains of
/// neighbours closer than `tol`·max(|λ_a|, |λ_b|) (single linkage; a simple value is
/// a cluster of one; each set sorted). Used by the two-sided certificates of the
/// dense and the sparse paths.
pub(crate) fn chain_clusters(values: &[faer::c64], idx: &[usize], tol: f64) -> Vec<Vec<usize>> {
    let mut out: Vec<Vec<usize>> = vec![];
    let mut used = vec![false; values.len()];
    for &i in idx {
        if used[i] {
            continue;
        }
        used[i] = true;
        let mut c = vec![i];
        let mut grew = true;
        while grew {
            grew = false;
            for &j in idx {
                let near = || {
                    c.iter().any(|&q| {
                        (values[q] - values[j]).norm()
                            <= tol * values[q].norm().max(values[j].norm())
                    })
                };
                if !used[j] && near() {
                    used[j] = true;
                    c.push(j);
                    grew = true;
                }
            }
        }
        c.sort_unstable();
        out.push(c);
    }
    out
}
