//! Issue 13, "free-rotation accuracy": on the flexible 4-blade paper rotor (free
//! about X, Ω = π rad/s, all four terms, follower loads; the scaling study's model,
//! `src/bin/bench.rs`) the reported ±0.745 and its attainable accuracy must not
//! depend on how the solver's rounding falls. Before the two-sided Rayleigh quotient
//! was evaluated in twice the working precision, the refined values from different
//! start vectors scattered by ~3e-6 at 300 elements per blade against a claimed
//! 1.1e-6, and the + and − values (a ±λ pair: they agree to 1e-10 on coarse meshes)
//! differed by 4.4e-6 (1.3e-7 at 100 elements). Measured now at 100 elements: the
//! reversed assembly moves +0.7464 by 3.3e-7 against accuracies 1.1e-6 / 5.2e-7.

use faer::c64;
use rotorfrm::eigen::sparse::{free_rotation_krylov, FreeRotationParams, KrylovResult};
use rotorfrm::linalg::Triplets;
use rotorfrm::linearize::{linearize, Include, LinearizeOptions};
use rotorfrm::model::rotor::{build_rotor, RootFreedom, RotorParams};
use rotorfrm::model::samples::{paper_blade, PaperLoads};
use rotorfrm::operating_point::{solve, NewtonParams};
use rotorfrm::system::SecondOrder;

fn rotor(elements: usize) -> SecondOrder {
    let model = build_rotor(&RotorParams {
        root: RootFreedom::XAxis,
        speed: std::f64::consts::PI,
        loads: PaperLoads::Follower.blade_loads(1.0),
        blade: Some(paper_blade(elements)),
        ..RotorParams::default()
    })
    .unwrap();
    let op = solve(&model, &NewtonParams::default()).unwrap();
    let terms = linearize(&model, &op, &LinearizeOptions::default());
    let inc = Include::ALL_PAPER;
    SecondOrder {
        mass: terms.mass.clone(),
        damping: terms.damping(&inc),
        stiffness: terms.stiffness(&inc),
        cq: terms.cq.clone(),
    }
}

/// The positive real value of the ± pair and its attainable accuracy.
fn positive(k: &KrylovResult) -> (c64, f64) {
    let i = (0..k.eigenvalues.len())
        .find(|&i| k.eigenvalues[i].re > 0.0)
        .expect("a positive real value");
    (k.eigenvalues[i], k.attainable_accuracy[i])
}

fn reversed(t: &Triplets) -> Triplets {
    let mut out = t.clone();
    out.entries.reverse();
    out
}

#[test]
fn free_rotation_values_do_not_depend_on_rounding_order() {
    let so = rotor(100);
    let d = FreeRotationParams::default();
    let base = free_rotation_krylov(&so, 2, &d).unwrap();
    assert_eq!(base.eigenvalues.len(), 2);
    let (l0, acc0) = positive(&base);
    assert!((l0.re - 0.7464).abs() < 1e-3 && l0.im == 0.0, "{l0}");
    // the ± pair: symmetric to far below its accuracy
    let minus = base.eigenvalues.iter().find(|l| l.re < 0.0).unwrap();
    assert!(
        (minus + l0).norm() <= 1e-3 * acc0,
        "{minus} vs {l0}, accuracy {acc0:e}"
    );
    // other start vectors, another shift, a tighter tolerance: the same value
    for p in [
        FreeRotationParams { seed: 2, ..d },
        FreeRotationParams { seed: 3, ..d },
        FreeRotationParams {
            shift: 0.3,
            seed: 7,
            ..d
        },
        FreeRotationParams { tol: 1e-12, ..d },
    ] {
        let (l, acc) = positive(&free_rotation_krylov(&so, 2, &p).unwrap());
        assert!(
            (l - l0).norm() <= 1e-3 * acc0.min(acc),
            "{l} vs {l0} ({p:?}), accuracy {acc0:e}"
        );
    }
    // the same triplets assembled in the reverse order (other rounding of every
    // sum): the value moves, within the reported accuracy of both
    let r = SecondOrder {
        mass: reversed(&so.mass),
        damping: reversed(&so.damping),
        stiffness: reversed(&so.stiffness),
        cq: reversed(&so.cq),
    };
    let (l, acc) = positive(&free_rotation_krylov(&r, 2, &d).unwrap());
    eprintln!(
        "base {l0} acc {acc0:e}; reversed {l} acc {acc:e}; moved {:e}",
        (l - l0).norm()
    );
    assert!(
        (l - l0).norm() <= acc0.min(acc),
        "reversed {l} vs {l0}, accuracy {acc0:e} / {acc:e}"
    );
}
