//! Newton's load continuation on a finely meshed blade (600 elements per blade: the
//! full-load Newton from the reference state diverges there, see
//! `operating_point::solve`): the fast continuation (intermediate increments to a
//! loose tolerance with modified-Newton steps) and the exact one reach the same
//! operating point, each to the full tolerance.

use rotorfrm::model::rotor::{build_rotor, RootFreedom, RotorParams};
use rotorfrm::model::samples::{paper_blade, PaperLoads};
use rotorfrm::operating_point::{solve, NewtonParams};

#[test]
fn fast_and_exact_continuation_reach_the_same_point() {
    let model = build_rotor(&RotorParams {
        root: RootFreedom::XAxis,
        speed: std::f64::consts::PI,
        loads: PaperLoads::Follower.blade_loads(1.0),
        blade: Some(paper_blade(600)),
        ..RotorParams::default()
    })
    .unwrap();
    let exact = NewtonParams {
        fast_continuation: false,
        ..NewtonParams::default()
    };
    let fast = NewtonParams::default();
    assert!(fast.fast_continuation, "the default");
    let a = solve(&model, &exact).unwrap();
    let b = solve(&model, &fast).unwrap();
    for op in [&a, &b] {
        assert!(op.newton.load_steps > 1, "a continuation: {:?}", op.newton);
        eprintln!("{:?}", op.newton);
    }
    // the same point: displacements agree far below their size
    let umax = a.state.u.iter().map(|u| u.norm()).fold(0.0, f64::max);
    let du = a
        .state
        .u
        .iter()
        .zip(&b.state.u)
        .map(|(p, q)| (p - q).norm())
        .fold(0.0, f64::max);
    eprintln!("max |u| {umax:.3e} m, largest difference {du:.3e} m");
    assert!(umax > 1e-3, "the blades deform: {umax}");
    assert!(du <= 1e-9 * umax, "{du} vs {umax}");
}
