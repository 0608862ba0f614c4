//! The generalized eigenvalues `α/β` of a complex pencil `(A, B)` by faer's QZ,
//! without eigenvectors: the cross-check of [`super::qz_reduced`] needs only the
//! values.
//!
//! The values are bitwise those of `A.generalized_eigen(B)` (faer 0.24): the same QR
//! of `B` applied to `A`, the same Hessenberg–triangular reduction and the same QZ
//! sweeps over the full rows and columns, in the same order. What is left out only
//! accumulates transformations that the values never read: the right Schur vectors
//! `Z` during the QZ sweeps and the eigenvectors of the triangular pencil with their
//! back-transformation (about a third of the cost on the paper's pencils).
//!
//! Two of faer's shortcuts are avoided on purpose:
//! * its eigenvalues-only QZ (`ComputeEigenvectors::No`) updates only the active
//!   window, so its rounding (and on some pencils its values) differ;
//! * its Hessenberg–triangular reduction without `Z` zeroes the whole lower part of
//!   `A` after the first block column (faer 0.24, `gen_hessenberg`: the range
//!   `jcol..n − jcol − 2` where the block's `jcol..jcol + nb` is meant), which gave
//!   wrong values: `Z` is accumulated there (it costs a fraction of the reduction).

use super::EigenError;
use faer::dyn_stack::{MemBuffer, MemStack};
use faer::linalg::evd::ComputeEigenvectors;
use faer::linalg::gevd::{self, gen_hessenberg, qz_cplx, GevdParams};
use faer::linalg::householder;
use faer::linalg::qr::no_pivoting::factor as qr;
use faer::{c64, Col, Conj, Mat};

/// `(α_k, β_k)` of the pencil `(a, b)` (square, same order), λ_k = α_k/β_k; in
/// faer's order. Non-finite input is refused as faer refuses it.
pub fn generalized_values(mut a: Mat<c64>, mut b: Mat<c64>) -> Result<Vec<(c64, c64)>, EigenError> {
    let n = a.nrows();
    assert!(a.ncols() == n && b.nrows() == n && b.ncols() == n);
    if n == 0 {
        return Ok(vec![]);
    }
    let finite = |m: &Mat<c64>| {
        (0..n).all(|j| (0..n).all(|i| m[(i, j)].re.is_finite() && m[(i, j)].im.is_finite()))
    };
    if !(finite(&a) && finite(&b)) {
        return Err(EigenError::Decomposition("QZ: NoConvergence".into()));
    }
    let par = faer::get_global_parallelism();
    let params: GevdParams = <GevdParams as faer::Auto<c64>>::auto();
    let mut mem = MemBuffer::new(gevd::gevd_scratch::<c64>(
        n,
        ComputeEigenvectors::No,
        ComputeEigenvectors::Yes,
        par,
        Default::default(),
    ));
    let stack = MemStack::new(&mut mem);
    // B = Q R, A ← Qᴴ A
    let block = qr::recommended_block_size::<c64>(n, n);
    let mut householder = Mat::<c64>::zeros(block, n);
    qr::qr_in_place(
        b.as_mut(),
        householder.as_mut(),
        par,
        stack,
        Default::default(),
    );
    householder::apply_block_householder_sequence_transpose_on_the_left_in_place_with_conj(
        b.as_ref(),
        householder.as_ref(),
        Conj::Yes,
        a.as_mut(),
        par,
        stack,
    );
    for j in 0..n {
        for i in j + 1..n {
            b[(i, j)] = c64::new(0.0, 0.0);
        }
    }
    let mut z = Mat::<c64>::identity(n, n);
    gen_hessenberg::generalized_hessenberg(
        a.as_mut(),
        b.as_mut(),
        None,
        Some(z.as_mut()),
        par,
        stack,
        params.hessenberg,
    );
    let mut alpha = Col::<c64>::zeros(n);
    let mut beta = Col::<c64>::zeros(n);
    // the sweeps of the eigenvector path (whole rows and columns), no Q, Z
    qz_cplx::hessenberg_to_qz(
        a.as_mut(),
        b.as_mut(),
        None,
        None,
        alpha.as_mut(),
        beta.as_mut(),
        ComputeEigenvectors::Yes,
        par,
        params.schur,
        stack,
    );
    Ok((0..n).map(|k| (alpha[k], beta[k])).collect())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A seeded pseudo-random complex matrix (splitmix64).
    fn random(n: usize, seed: u64) -> Mat<c64> {
        let mut state = seed;
        let mut next = || crate::eigen::dense::splitmix_uniform(&mut state);
        Mat::from_fn(n, n, |_, _| c64::new(next(), next()))
    }

    /// Bitwise the values of faer's `generalized_eigen`, on orders below and above
    /// its blocking thresholds, with a singular `B` (infinite values) among them
    /// (order 1 is left out: faer's eigenvector step panics on it, a scratch size).
    #[test]
    fn values_are_bitwise_those_of_generalized_eigen() {
        for (n, seed) in [
            (2, 1),
            (5, 2),
            (14, 3),
            (33, 4),
            (96, 5),
            (161, 6),
            (250, 7),
        ] {
            let a = random(n, seed);
            let mut b = random(n, seed + 100);
            if n > 3 {
                for j in 0..n {
                    b[(n - 1, j)] = c64::new(0.0, 0.0);
                    b[(j, n - 1)] = c64::new(0.0, 0.0);
                }
            }
            let g = a.generalized_eigen(&b).unwrap();
            let v = generalized_values(a.clone(), b.clone()).unwrap();
            for (k, (al, be)) in v.iter().enumerate() {
                let (ga, gb) = (g.S_a()[k], g.S_b()[k]);
                let same = |x: c64, y: c64| {
                    x.re.to_bits() == y.re.to_bits() && x.im.to_bits() == y.im.to_bits()
                };
                assert!(same(*al, ga) && same(*be, gb), "n = {n}, k = {k}");
            }
        }
    }

    #[test]
    fn non_finite_input_is_an_error() {
        let mut a = random(4, 9);
        a[(1, 2)] = c64::new(f64::NAN, 0.0);
        assert!(generalized_values(a, random(4, 10)).is_err());
    }
}
