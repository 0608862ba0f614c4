//! The caller-held Newton workspace (`operating_point::solve_with`): the symbolic
//! analysis of the Newton matrix is computed once and reused by later solves of the
//! same structure (the points of a sweep), and every point is bitwise the one a
//! fresh `solve` computes; the fast continuation (`fast_continuation`, the default:
//! modified-Newton steps and a carried tangent predictor) takes fewer
//! factorizations than exact Newton and reaches its point.

use rotorfrm::model::rotor::{build_rotor, RootFreedom, RotorParams};
use rotorfrm::model::samples::{paper_blade, PaperLoads};
use rotorfrm::model::Model;
use rotorfrm::operating_point::{solve, solve_with, NewtonParams, NewtonWorkspace};

fn rotor(elements: usize, speed: f64) -> Model {
    build_rotor(&RotorParams {
        root: RootFreedom::XAxis,
        speed,
        loads: PaperLoads::Follower.blade_loads(1.0),
        blade: Some(paper_blade(elements)),
        ..RotorParams::default()
    })
    .unwrap()
}

#[test]
fn a_workspace_reuses_the_analysis_and_gives_the_fresh_points() {
    let params = NewtonParams::default();
    let mut ws = NewtonWorkspace::default();
    let speeds = [0.5, 1.0, 2.0, std::f64::consts::PI];
    for (k, &speed) in speeds.iter().enumerate() {
        let model = rotor(20, speed);
        let fresh = solve(&model, &params).unwrap();
        let kept = solve_with(&model, &params, &mut ws).unwrap();
        assert_eq!(fresh.newton, kept.newton, "speed {speed}");
        assert_eq!(fresh.gamma, kept.gamma, "speed {speed}");
        for (a, b) in fresh.state.u.iter().zip(&kept.state.u) {
            assert_eq!(a, b, "speed {speed}");
        }
        for (a, b) in fresh.state.r.iter().zip(&kept.state.r) {
            assert_eq!(a, b, "speed {speed}");
        }
        // one analysis for the whole sweep: the first point's
        let (analysed, reused) = ws.analyses();
        assert_eq!(analysed, 1, "point {k}");
        assert!(reused >= k, "point {k}: {reused}");
    }
}

#[test]
fn modified_newton_reaches_the_exact_newton_point() {
    let exact = NewtonParams {
        fast_continuation: false,
        ..NewtonParams::default()
    };
    let fast = NewtonParams::default();
    // 600 elements per blade: the full-load Newton diverges, load increments
    for elements in [600] {
        let model = rotor(elements, std::f64::consts::PI);
        let a = solve(&model, &exact).unwrap();
        let b = solve(&model, &fast).unwrap();
        for op in [&a, &b] {
            assert!(
                op.newton.factorizations <= op.newton.iterations,
                "{:?}",
                op.newton
            );
            assert!(op.newton.load_steps > 1, "{:?}", op.newton);
        }
        assert!(
            b.newton.factorizations < a.newton.factorizations,
            "{:?} vs {:?}",
            b.newton,
            a.newton
        );
        // exact Newton factorizes at every step
        assert_eq!(
            a.newton.factorizations, a.newton.iterations,
            "{:?}",
            a.newton
        );
        let umax = a.state.u.iter().map(|u| u.norm()).fold(0.0, f64::max);
        let du = a
            .state
            .u
            .iter()
            .zip(&b.state.u)
            .map(|(p, q)| (p - q).norm())
            .fold(0.0, f64::max);
        assert!(umax > 1e-3, "the blades deform: {umax}");
        assert!(du <= 1e-9 * umax, "{elements} elements: {du} vs {umax}");
    }
}
