//! Tests of the sparse free-rotation solver on small pencils with known spectra.

use super::*;
use crate::linalg::Triplets;

/// Two decoupled oscillators `λ² = −k/m` plus a free mass (double zero).
fn oscillators() -> SecondOrder {
    let n = 3;
    let mut mass = Triplets::new(n, n);
    let mut stiffness = Triplets::new(n, n);
    for (i, (m, k)) in [(2.0, 8.0), (1.0, 9.0), (3.0, 0.0)].iter().enumerate() {
        mass.push(i, i, *m);
        stiffness.push(i, i, *k);
    }
    SecondOrder {
        mass,
        damping: Triplets::new(n, n),
        stiffness,
        cq: Triplets::new(0, n),
    }
}

#[test]
fn bad_input_is_a_typed_error() {
    let p = oscillators();
    let zero = FreeRotationParams {
        shift: 0.0,
        ..Default::default()
    };
    assert!(matches!(
        free_rotation_krylov(&p, 2, &zero),
        Err(SparseEigenError::Invalid { field: "shift", .. })
    ));
    assert!(matches!(
        free_rotation_krylov(&p, 0, &FreeRotationParams::default()),
        Err(SparseEigenError::Invalid { field: "count", .. })
    ));
    // order 6, 2 + 4 values: too small
    assert!(matches!(
        free_rotation_krylov(&p, 2, &FreeRotationParams::default()),
        Err(SparseEigenError::TooSmall { order: 6, .. })
    ));
}

/// The free mass (coordinate 2) is cyclic: its zero is exact and its partner (the
/// mass's speed) a simple zero, no longer half of a Jordan pair.
#[test]
fn cyclic_coordinate_gives_an_exact_zero_and_a_simple_partner() {
    let p = oscillators();
    let params = FreeRotationParams {
        extra: 1,
        ..Default::default()
    };
    let r = free_rotation_krylov_with(&p, 2, &params, &[2]).unwrap();
    assert_eq!(r.eigenvalues[0], c64::new(0.0, 0.0));
    assert_eq!(r.attainable_accuracy[0], 0.0);
    // the eigenvector of the exact zero is the cyclic coordinate
    assert_eq!(r.vectors[0][2], c64::new(1.0, 0.0));
    // the partner: simple, far better than the Jordan pair's √ε
    assert!(!r.jordan_limited[1]);
    assert!(r.eigenvalues[1].norm() <= 1e-14, "{}", r.eigenvalues[1]);
    assert!(r.attainable_accuracy[1] <= 1e-14);
    assert_eq!(r.order, 6);
    // a coordinate with stiffness is not cyclic; indices are checked
    for bad in [vec![0], vec![3], vec![2, 2]] {
        assert!(matches!(
            free_rotation_krylov_with(&p, 2, &params, &bad),
            Err(SparseEigenError::Invalid {
                field: "cyclic",
                ..
            })
        ));
    }
    assert!(matches!(
        free_rotation_krylov_with(&p, 1, &params, &[2]),
        Err(SparseEigenError::Invalid {
            field: "cyclic",
            ..
        })
    ));
}

#[test]
fn smallest_values_of_a_small_pencil() {
    let p = oscillators();
    let params = FreeRotationParams {
        extra: 1,
        ..Default::default()
    };
    let r = free_rotation_krylov(&p, 2, &params).unwrap();
    // the double zero of the free mass
    assert_eq!(r.eigenvalues.len(), 2);
    for (l, a) in r.eigenvalues.iter().zip(&r.attainable_accuracy) {
        assert!(l.norm() <= *a && *a < 1e-6, "{l} {a}");
    }
    assert!(r.jordan_limited.iter().all(|&j| j));
    // the next values (±2i) bound the rest
    assert!(r.separation > 1.5 && r.separation < 2.0);
    let s = r.spectrum(3, 0);
    assert_eq!((s.finite_count, s.infinite_count), (6, 0));
}
