//! From the Ritz pairs of a certified solve to the reported eigenvalues: eigenvectors
//! back to the original coordinates with residuals on the original pencil, the left
//! eigenvectors (Krylov–Schur on the transposed pencil) giving condition numbers and
//! the two-sided Rayleigh quotient, the attainable accuracy of each value, and
//! complex-conjugate partners made exactly conjugate.

use super::ops::{bilinear_accurate, componentwise_numerator, norm2, pencil_residual};
use super::prepare::Prepared;
use super::{jordan_bound, JORDAN_FACTOR};
use crate::eigen::krylov_schur::{
    krylov_schur_with_operator, KrylovSchurParams, KrylovSchurResult, ShiftInvertOperator,
};
use faer::c64;

/// The computed pairs in the original coordinates, sorted by |λ|.
pub(super) struct BackMapped {
    pub(super) values: Vec<c64>,
    /// Residuals on the original (unbalanced, unreduced-norm) pencil.
    pub(super) residuals: Vec<f64>,
    /// Structural parts (unit 2-norm).
    pub(super) vectors: Vec<Vec<c64>>,
    /// Full reduced states `x = D_c x̂`.
    pub(super) full: Vec<Vec<c64>>,
}

/// The pairs of `res` in the order `idx`, mapped back (`x = D_c x̂`).
pub(super) fn back_map(
    prep: &Prepared,
    cyclic: &[usize],
    res: &KrylovSchurResult,
    idx: &[usize],
) -> BackMapped {
    let mut out = BackMapped {
        values: vec![],
        residuals: vec![],
        vectors: vec![],
        full: vec![],
    };
    for &k in idx {
        let l = res.eigenvalues[k];
        let x: Vec<c64> = res.vectors[k]
            .iter()
            .zip(&prep.dc)
            .map(|(v, d)| v * *d)
            .collect();
        out.values.push(l);
        out.residuals.push(pencil_residual(
            &prep.a_sp,
            &prep.e_sp,
            prep.norm_a,
            prep.norm_e,
            l,
            &x,
        ));
        let mut z = prep.structural(cyclic, &x, l);
        let zn = norm2(&z);
        if zn > 0.0 {
            z.iter_mut().for_each(|v| *v /= zn);
        }
        out.vectors.push(z);
        out.full.push(x);
    }
    out
}

/// What the left eigenvectors give for the `count` selected values.
pub(super) struct Left {
    /// `‖w‖‖x‖/|wᵀEx|`.
    pub(super) condition: Vec<Option<f64>>,
    /// `|w|ᵀ(|A| + |λ||E|)|x| / |wᵀEx|` [1/s].
    pub(super) componentwise: Vec<Option<f64>>,
    /// The two-sided Rayleigh quotients `wᵀAx / wᵀEx` (the Ritz values where no
    /// left vector was found).
    pub(super) refined: Vec<c64>,
    pub(super) operator_applications: usize,
}

/// Left eigenvectors by Krylov–Schur on the transposed balanced pencil with the
/// right solve's parameters `ks` and its factorization `op` (solved transposed: no
/// second LU), matched to the `count` first values of `b`.
pub(super) fn left_refinement<'a>(
    prep: &'a Prepared,
    ks: &KrylovSchurParams,
    op: ShiftInvertOperator<'a>,
    computed: usize,
    b: &BackMapped,
    count: usize,
) -> Left {
    let mut out = Left {
        condition: vec![None; count],
        componentwise: vec![None; count],
        refined: b.values[..count].to_vec(),
        operator_applications: 0,
    };
    let Some(ld) = &prep.left else {
        return out;
    };
    let ks_t = KrylovSchurParams {
        nev: computed,
        ..ks.clone()
    };
    let Ok(op_t) = op.into_transposed(ld.eb_t.as_ref()) else {
        return out;
    };
    let (at, et) = (ld.ab_t.as_ref(), ld.eb_t.as_ref());
    let (left, op_t) = krylov_schur_with_operator(at, et, op_t, &ks_t);
    // a small subspace that did not converge: once more with twice its size
    let left = match (left, ks_t.ncv) {
        (Ok(l), _) => Ok(l),
        (Err(_), Some(m)) if m + 1 < at.nrows() => {
            let wider = KrylovSchurParams {
                ncv: Some((2 * m).min(at.nrows() - 1)),
                ..ks_t
            };
            krylov_schur_with_operator(at, et, op_t, &wider).0
        }
        (Err(e), _) => Err(e),
    };
    let Ok(left) = left else {
        return out;
    };
    out.operator_applications = left.operator_applications;
    let mut used = vec![false; left.eigenvalues.len()];
    for k in 0..count {
        let l = b.values[k];
        let best = (0..left.eigenvalues.len())
            .filter(|&j| !used[j])
            .min_by(|&i, &j| {
                (left.eigenvalues[i] - l)
                    .norm()
                    .total_cmp(&(left.eigenvalues[j] - l).norm())
            });
        let Some(j) = best else { continue };
        used[j] = true;
        // w = D_r ŵ is a left eigenvector of (A, E): wᵀA = λ wᵀE
        let w: Vec<c64> = left.vectors[j]
            .iter()
            .zip(&prep.dr)
            .map(|(v, d)| v * *d)
            .collect();
        let x = &b.full[k];
        // in twice the working precision: the quotient's terms cancel (κ_c ≫ |λ|)
        let (wax, wex) = (
            bilinear_accurate(&prep.a_sp, &w, x),
            bilinear_accurate(&prep.e_sp, &w, x),
        );
        if wex.norm() > 0.0 {
            out.condition[k] = Some(norm2(&w) * norm2(x) / wex.norm());
            let num = componentwise_numerator(&ld.a_abs, &ld.e_abs, x, &w, l.norm());
            out.componentwise[k] = Some(num / wex.norm());
            let rq = wax / wex;
            if rq.re.is_finite() && rq.im.is_finite() {
                out.refined[k] = rq;
            }
        }
    }
    out
}

/// The reported values of the `count` selected pairs, their attainable accuracy and
/// whether each is Jordan-limited (see the module docs of [`super`]).
pub(super) struct Accuracy {
    pub(super) values: Vec<c64>,
    pub(super) attainable: Vec<f64>,
    pub(super) jordan_limited: Vec<bool>,
}

/// Accepts the refined value where first-order perturbation theory holds, else
/// keeps the Ritz value with the Jordan bound.
pub(super) fn accuracy(
    prep: &Prepared,
    cyclic: &[usize],
    b: &BackMapped,
    left: &Left,
    count: usize,
) -> Accuracy {
    let (values, residuals) = (&b.values, &b.residuals);
    let (norm_a, norm_e) = (prep.norm_a, prep.norm_e);
    let mut final_values = values[..count].to_vec();
    let mut attainable = vec![0.0; count];
    let mut jordan_limited = vec![false; count];
    let jb = jordan_bound(norm_a, norm_e);
    for k in 0..count {
        let l = values[k].norm();
        let scale = norm_a + l * norm_e;
        match left.componentwise[k] {
            Some(kc) => {
                // first-order error under relative perturbations ε of the entries
                let data = f64::EPSILON * kc;
                // a refinement that moves the value by more than 1% means that
                // first-order theory does not hold: a (near-)defective value
                let moved = (left.refined[k] - values[k]).norm();
                // With cyclic states removed, the partners of their zeros are
                // simple even at |λ| ≈ 0: first-order theory is then judged against
                // the Jordan bound instead of |λ| itself.
                let scale_l = if cyclic.is_empty() { l } else { l.max(jb) };
                let beyond_jordan = !cyclic.is_empty() || l > JORDAN_FACTOR * jb;
                if beyond_jordan && moved <= 0.01 * scale_l && data < 0.25 * scale_l {
                    final_values[k] = left.refined[k];
                    // data error, or the solver's: the refinement step is an
                    // estimate of the Ritz value's error, which bounds the
                    // refined value's in practice (fine meshes: it dominates)
                    attainable[k] = data.max(moved);
                } else {
                    jordan_limited[k] = true;
                    attainable[k] = jb.max((2.0 * l * data).sqrt()).max(moved);
                }
            }
            None => {
                let eta = residuals[k].max(f64::EPSILON);
                let dmu = eta * scale / norm_e.max(f64::MIN_POSITIVE);
                jordan_limited[k] = l <= JORDAN_FACTOR * jb;
                attainable[k] =
                    (dmu / (l + dmu.sqrt())).max(if jordan_limited[k] { jb } else { 0.0 });
            }
        }
    }
    Accuracy {
        values: final_values,
        attainable,
        jordan_limited,
    }
}

/// Complex-conjugate partners among the `count` first Ritz values `values` (the
/// pencil is real) get the worse classification and accuracy, and exactly
/// conjugate reported values.
pub(super) fn pair_conjugates(values: &[c64], acc: &mut Accuracy, count: usize) {
    let Accuracy {
        values: final_values,
        attainable,
        jordan_limited,
    } = acc;
    let mut partner = vec![None; count];
    for k in 0..count {
        if values[k].im == 0.0 || partner[k].is_some() {
            continue;
        }
        let tol = 1e-6 * values[k].norm();
        let j = (0..count)
            .filter(|&j| j != k && partner[j].is_none() && values[j].im * values[k].im < 0.0)
            .min_by(|&i, &j| {
                (values[i] - values[k].conj())
                    .norm()
                    .total_cmp(&(values[j] - values[k].conj()).norm())
            });
        let Some(j) = j else { continue };
        if (values[j] - values[k].conj()).norm() > tol {
            continue;
        }
        partner[k] = Some(j);
        partner[j] = Some(k);
        let limited = jordan_limited[k] || jordan_limited[j];
        let a = attainable[k].max(attainable[j]);
        let (vk, vj) = if limited {
            (values[k], values[j])
        } else {
            (final_values[k], final_values[j])
        };
        let mean = 0.5 * (vk + vj.conj());
        final_values[k] = mean;
        final_values[j] = mean.conj();
        jordan_limited[k] = limited;
        jordan_limited[j] = limited;
        attainable[k] = a;
        attainable[j] = a;
    }
}
