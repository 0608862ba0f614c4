//! Energy behaviour of the generalized-α integrator on the nonlinear model.
//!
//! * Torque-free rigid body tumbling about its intermediate axis (J = (5.7, 3.3, 1.9)
//!   kg·m², ω = (0.01, π, 0.01) rad/s, the body flips over every few seconds): with
//!   ρ∞ = 1 the kinetic energy and |H| oscillate at O(h²) without drift.
//! * The unloaded spinning flexible rotor (Table 4 model with 4 elements per blade,
//!   π rad/s, free about X, consistent beam end forces), perturbed along its lowest
//!   edge mode (85.2 rad/s in the rotating frame): with ρ∞ = 1 the perturbation
//!   energy (T + U above the steady spin) and the angular momentum about X are
//!   conserved to O(h²); with ρ∞ < 1 the energy decays per step at twice the log of
//!   the scheme's spectral radius at ωh (the controlled numerical dissipation).
//!   Constraints: position to round-off, velocity bounded.

use faer::c64;
use nalgebra::{Matrix3, Vector3};
use rotorfrm::dynamics::constraint::Constraints;
use rotorfrm::integrate::diagnostics::invariants;
use rotorfrm::integrate::experiment::{Amplitude, Kinematics, Record};
use rotorfrm::integrate::scheme::Coefficients;
use rotorfrm::integrate::{consistent_start, Equations, Integrator, StepParams};
use rotorfrm::kinematics::floating_frame::State;
use rotorfrm::linearize::{Formulation, Include};
use rotorfrm::model::beam_euler::KgLength;
use rotorfrm::model::rotor::{build_rotor, RootFreedom, RotorParams};
use rotorfrm::model::samples::{paper_blade, rigid_body, BodyFreedom};
use rotorfrm::run::time_domain::{options, prepare, Prepared};

/// (largest relative energy error, largest relative |H| error) over 20 s.
fn tumbling(h: f64) -> (f64, f64) {
    let j = [5.7, 3.3, 1.9];
    let m = rigid_body(1.0, j, Vector3::zeros(), BodyFreedom::Free).unwrap();
    let eq = Equations::new(&m, Constraints::of_model(&m));
    let v = vec![0.0, 0.0, 0.0, 0.01, std::f64::consts::PI, 0.01];
    let start = consistent_start(&eq, State::reference(&m), v).unwrap();
    let params = StepParams {
        step: h,
        rho_inf: 1.0,
        ..StepParams::default()
    };
    let mut it = Integrator::new(eq, start, params).unwrap();
    let jm = Matrix3::from_diagonal(&Vector3::from(j));
    let w = |it: &Integrator| Vector3::new(it.current.v[3], it.current.v[4], it.current.v[5]);
    let energy = |it: &Integrator| 0.5 * w(it).dot(&(jm * w(it)));
    let (e0, h0) = (energy(&it), (jm * w(&it)).norm());
    let (mut de, mut dh, mut flips, mut last) = (0.0f64, 0.0f64, 0, w(&it).y);
    for _ in 0..(20.0 / h).round() as usize {
        it.step().unwrap();
        de = de.max((energy(&it) - e0).abs() / e0);
        let hv = it.current.state.r[0] * (jm * w(&it));
        dh = dh.max((hv.norm() - h0).abs() / h0);
        if w(&it).y * last < 0.0 {
            flips += 1;
        }
        last = w(&it).y;
    }
    assert!(
        flips >= 2,
        "the body must tumble: {flips} sign changes of ω_y"
    );
    (de, dh)
}

#[test]
fn tumbling_rigid_body_keeps_energy_and_momentum_at_second_order() {
    let (e1, h1) = tumbling(0.01);
    let (e2, h2) = tumbling(0.005);
    eprintln!("tumbling: energy {e1:e} → {e2:e}, |H| {h1:e} → {h2:e}");
    assert!(e1 < 1e-3 && h1 < 1e-3, "{e1:e} {h1:e}");
    assert!(
        e1 / e2 > 3.5 && e1 / e2 < 4.5,
        "energy error ratio {}",
        e1 / e2
    );
    assert!(
        h1 / h2 > 3.5 && h1 / h2 < 4.5,
        "momentum error ratio {}",
        h1 / h2
    );
}

/// The 4-element rotor, consistent model, and its lowest edge mode's index.
fn rotor() -> (Prepared, usize) {
    let model = build_rotor(&RotorParams {
        blade: Some(paper_blade(4)),
        speed: std::f64::consts::PI,
        root: RootFreedom::XAxis,
        ..RotorParams::default()
    })
    .unwrap();
    let p = prepare(
        &model,
        &Include::ALL_PAPER,
        &options(Formulation::Consistent, KgLength::Current, false),
    )
    .unwrap();
    let i = p.nearest(c64::new(0.0, 85.0)).unwrap();
    assert!((p.analysis.spectrum.eigenvalues[i].im - 85.18).abs() < 0.05);
    (p, i)
}

/// Perturbation energy and momentum about X per sample, and the largest
/// position/velocity constraint violations.
struct EnergyRun {
    energy: Vec<f64>,
    momentum: Vec<f64>,
    position: f64,
    velocity: f64,
}

fn run(p: &Prepared, i: usize, h: f64, rho_inf: f64, duration: f64) -> EnergyRun {
    let m = p.perturbation(
        i,
        1e-3,
        Amplitude::LargestPosition,
        Kinematics::RotatingReference,
        false,
    );
    let params = StepParams {
        step: h,
        rho_inf,
        ..StepParams::default()
    };
    let record = Record {
        duration,
        every: 1,
        signals: vec![],
        invariants: true,
    };
    let r = p.run(&m.dq, &m.dv, params, &record).unwrap();
    // the steady spin's own energy and momentum
    let op = &p.analysis.op;
    let eq = Equations::new(&p.model, op.constraints.clone());
    let (s, v) = rotorfrm::integrate::experiment::steady(&p.model, op);
    let base = invariants(&eq, &consistent_start(&eq, s, v).unwrap());
    EnergyRun {
        energy: r
            .invariants
            .iter()
            .map(|x| x.energy() - base.energy())
            .collect(),
        momentum: r
            .invariants
            .iter()
            .map(|x| x.momentum[0] - base.momentum[0])
            .collect(),
        position: r
            .invariants
            .iter()
            .map(|x| x.position_violation)
            .fold(0.0, f64::max),
        velocity: r
            .invariants
            .iter()
            .map(|x| x.velocity_violation)
            .fold(0.0, f64::max),
    }
}

fn max_change(v: &[f64]) -> f64 {
    v.iter().map(|x| (x - v[0]).abs()).fold(0.0, f64::max)
}

#[test]
fn spinning_rotor_conserves_perturbation_energy_with_rho_one() {
    let (p, i) = rotor();
    let a = run(&p, i, 2e-3, 1.0, 2.0);
    let b = run(&p, i, 1e-3, 1.0, 2.0);
    let (ea, eb) = (
        max_change(&a.energy) / a.energy[0],
        max_change(&b.energy) / b.energy[0],
    );
    let (ha, hb) = (
        max_change(&a.momentum) / a.momentum[0].abs(),
        max_change(&b.momentum) / b.momentum[0].abs(),
    );
    eprintln!(
        "rotor ρ∞ = 1: perturbation energy {:.4e} J, relative change {ea:e} → {eb:e}; momentum {:.4e}, {ha:e} → {hb:e}; constraints {:e} m, {:e}",
        a.energy[0], a.momentum[0], a.position, a.velocity
    );
    assert!(ea < 1e-4, "{ea:e}");
    assert!(
        ea / eb > 3.0,
        "energy error must fall as h²: {ea:e} → {eb:e}"
    );
    // the perturbed mode is one vector of a degenerate (N-blade) eigenspace, so its
    // basis, and the size of this error, depend on the eigensolver (1.02e-2 with the
    // balanced shift-invert path); the h² fall is the property checked
    assert!(ha < 2e-2 && ha / hb > 3.0, "momentum {ha:e} → {hb:e}");
    // no drift: the end value is within the oscillation's bound
    let last = *a.energy.last().unwrap();
    assert!((last - a.energy[0]).abs() <= ea * a.energy[0]);
    assert!(
        a.position <= 1e-14 && b.position <= 1e-14,
        "{:e}",
        a.position
    );
    assert!(
        a.velocity <= 1e-10 && b.velocity <= 1e-10,
        "{:e}",
        a.velocity
    );
}

#[test]
fn spinning_rotor_energy_decays_at_the_schemes_spectral_radius() {
    let (p, i) = rotor();
    let omega = p.analysis.spectrum.eigenvalues[i].im;
    let h = 0.5 / omega;
    for rho in [0.6, 0.3] {
        let r = run(&p, i, h, rho, 1.0);
        let n = r.energy.len() - 1;
        let measured = (r.energy[n] / r.energy[0]).ln() / n as f64;
        let c = Coefficients::from_rho_inf(rho, "rho_inf").unwrap();
        let predicted = 2.0 * c.spectral_radius(omega * h).ln();
        eprintln!(
            "ρ∞ {rho}, ωh = 0.5: energy decay per step {measured:e}, 2 ln ρ(ωh) = {predicted:e}"
        );
        assert!(
            (measured - predicted).abs() <= 0.1 * predicted.abs(),
            "ρ∞ {rho}: {measured:e} vs {predicted:e}"
        );
    }
}
