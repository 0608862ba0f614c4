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
