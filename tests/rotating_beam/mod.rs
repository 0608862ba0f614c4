//! Shared by the rotating-blade validation tests: the clamped-blade modes of a
//! finite-element rotor (Krylov–Schur on the collective MBC block), and an
//! independent reference — a shooting solution of the continuous rotating
//! Euler–Bernoulli flap equation.
#![allow(dead_code)]

use faer::c64;
use rotorfrm::eigen::pencil::SecondOrder;
use rotorfrm::eigen::sparse::{free_rotation_krylov_with, FreeRotationParams};
use rotorfrm::linearize::{linearize, Formulation, Include, LinearizeOptions};
use rotorfrm::model::beam_euler::BeamForce;
use rotorfrm::model::Model;
use rotorfrm::operating_point::{solve, NewtonParams};
use rotorfrm::transform::mbc::{Harmonic, Mbc};

/// The linearized rotor (operating point by Newton, the beam force that goes with
/// `formulation`) in MBC coordinates, with its MBC transformation.
fn mbc_pencil(model: &Model, include: &Include, formulation: Formulation) -> (Mbc, SecondOrder) {
    let force = match formulation {
        Formulation::Paper => BeamForce::Paper,
        Formulation::Consistent => BeamForce::Equilibrated,
    };
    let model = model.with_beam_force(force);
    let op = solve(&model, &NewtonParams::default()).expect("operating point");
    let opts = LinearizeOptions {
        formulation,
        ..LinearizeOptions::default()
    };
    let t = linearize(&model, &op, &opts);
    let so = SecondOrder {
        mass: t.mass.clone(),
        damping: t.damping(include),
        stiffness: t.stiffness(include),
        cq: t.cq.clone(),
    };
    let mbc = Mbc::new(&model, &op.constraints).expect("MBC");
    let z = mbc.transform(&so);
    (mbc, z)
}

/// The `count` eigenvalues of smallest |λ| of the collective block of a rotor whose
/// hub is locked (every blade mode once), by Krylov–Schur shift-invert.
pub fn collective_eigenvalues(
    model: &Model,
    include: &Include,
    formulation: Formulation,
    count: usize,
) -> Vec<c64> {
    let (mbc, z) = mbc_pencil(model, include, formulation);
    // every independent block of the collective harmonic (in-plane, out-of-plane,
    // torsion may separate), solved together
    let (mut dofs, mut rows) = (vec![], vec![]);
    for (d, r) in z.components(1e-13) {
        if d.iter()
            .any(|&c| mbc.dofs.harmonic[c] == Harmonic::Collective)
        {
            dofs.extend(d);
            rows.extend(r);
        }
    }
    dofs.sort_unstable();
    rows.sort_unstable();
    let sub = z.subsystem(&dofs, &rows);
    let k = free_rotation_krylov_with(&sub, count, &FreeRotationParams::default(), &[])
        .expect("Krylov–Schur");
    k.eigenvalues
}

/// Per blade harmonic (collective, cosine k, sine k, differential) of a rotor whose
/// hub is locked, the lowest `count` frequencies [Hz] of the MBC blocks of that
/// harmonic (all its independent components solved together, Krylov–Schur): with the
/// blades decoupled each harmonic carries the one blade's spectrum.
pub fn harmonic_block_frequencies(
    model: &Model,
    include: &Include,
    formulation: Formulation,
    count: usize,
) -> Vec<(String, Vec<f64>)> {
    let (mbc, z) = mbc_pencil(model, include, formulation);
    let mut groups: Vec<(Harmonic, Vec<usize>, Vec<usize>)> = vec![];
    for (d, r) in z.components(1e-13) {
        let Some(h) = d
            .iter()
            .map(|&c| mbc.dofs.harmonic[c])
            .find(|h| *h != Harmonic::NonBlade)
        else {
            continue;
        };
        // cosine and sine of one order are one family (coupled when spinning)
        let h = match h {
            Harmonic::Sine(k) => Harmonic::Cosine(k),
            h => h,
        };
        match groups.iter_mut().find(|g| g.0 == h) {
            Some(g) => {
                g.1.extend(d);
                g.2.extend(r);
            }
            None => groups.push((h, d, r)),
        }
    }
    groups
        .into_iter()
        .map(|(h, mut dofs, mut rows)| {
            dofs.sort_unstable();
            rows.sort_unstable();
            let sub = z.subsystem(&dofs, &rows);
            let k = free_rotation_krylov_with(&sub, 2 * count, &FreeRotationParams::default(), &[])
                .expect("Krylov–Schur");
            let mut f: Vec<f64> = k
                .eigenvalues
                .iter()
                .filter(|z| z.im > 0.0)
                .map(|z| z.im / (2.0 * std::f64::consts::PI))
                .collect();
            f.sort_by(f64::total_cmp);
            let label = match h {
                Harmonic::Cosine(k) => format!("cyclic {k}"),
                h => h.label(),
            };
            (label, f)
        })
        .collect()
}

/// The lowest `count` natural frequencies [rad/s] (positive imaginary parts of the
/// collective block's eigenvalues; 2·count eigenvalues are computed).
pub fn clamped_frequencies(
    model: &Model,
    include: &Include,
    formulation: Formulation,
    count: usize,
) -> Vec<f64> {
    let mut w: Vec<f64> = collective_eigenvalues(model, include, formulation, 2 * count)
        .iter()
        .filter(|z| z.im > 0.0)
        .map(|z| z.im)
        .collect();
    w.sort_by(f64::total_cmp);
    w
}

/// A uniform rotating beam for the reference solution: flap bending (deflection
/// along the rotor axis, no centrifugal softening) of a blade clamped at radius
/// `hub_radius` from the axis, with a tip mass.
#[derive(Clone, Copy, Debug)]
pub struct RotatingBeam {
    /// Flap bending stiffness EI [N·m²].
    pub ei: f64,
    /// Mass per length ρA [kg/m].
    pub rho_a: f64,
    /// Length L [m].
    pub length: f64,
    /// Root radius r₀ [m].
    pub hub_radius: f64,
    /// Rotor speed Ω [rad/s].
    pub speed: f64,
    /// Tip point mass M [kg].
    pub tip_mass: f64,
    /// Tip mass inertias about its centre [span, edge, flap] [kg·m²].
    pub tip_inertia: [f64; 3],
}

impl RotatingBeam {
    /// The nondimensional uniform cantilever of Wright et al. (EI = ρA = L = 1, no
    /// hub radius, no tip mass) at speed Ω̄ = `speed`.
    pub fn uniform(speed: f64) -> RotatingBeam {
        RotatingBeam {
            ei: 1.0,
            rho_a: 1.0,
            length: 1.0,
            hub_radius: 0.0,
            speed,
            tip_mass: 0.0,
            tip_inertia: [0.0; 3],
        }
    }

    /// Centrifugal axial force N(x) [N] at distance x from the root.
    fn axial(&self, x: f64) -> f64 {
        let (l, r0, w2) = (self.length, self.hub_radius, self.speed * self.speed);
        self.rho_a * w2 * (r0 * (l - x) + 0.5 * (l * l - x * x)) + self.tip_mass * w2 * (r0 + l)
    }

    /// The 2×2 tip boundary residual of the two root-clamped solutions at frequency
    /// `omega`: state `[w, θ = w', M = EI w'', S = M' − Nθ]` with
    /// `w' = θ, θ' = M/EI, M' = S + Nθ, S' = ρA ω² w`, integrated by RK4 over `steps`
    /// steps; tip conditions `M = (J_y ω² − Ω²(J_z − J_x)) θ` and `S = −M_tip ω² w`
    /// (the variational boundary terms of the tip mass and its centrifugal moment).
    fn determinant(&self, omega: f64, steps: usize) -> f64 {
        let (ei, l) = (self.ei, self.length);
        let w2 = omega * omega;
        let rhs = |x: f64, y: [f64; 4]| -> [f64; 4] {
            [
                y[1],
                y[2] / ei,
                y[3] + self.axial(x) * y[1],
                self.rho_a * w2 * y[0],
            ]
        };
        let h = l / steps as f64;
        let mut cols = [[0.0; 4]; 2];
        for (k, col) in cols.iter_mut().enumerate() {
            let mut y = [0.0, 0.0, (k == 0) as u8 as f64, (k == 1) as u8 as f64];
            for i in 0..steps {
                let x = i as f64 * h;
                let add = |a: [f64; 4], b: [f64; 4], s: f64| {
                    [
                        a[0] + s * b[0],
                        a[1] + s * b[1],
                        a[2] + s * b[2],
                        a[3] + s * b[3],
                    ]
                };
                let k1 = rhs(x, y);
                let k2 = rhs(x + 0.5 * h, add(y, k1, 0.5 * h));
                let k3 = rhs(x + 0.5 * h, add(y, k2, 0.5 * h));
                let k4 = rhs(x + h, add(y, k3, h));
                for j in 0..4 {
                    y[j] += h / 6.0 * (k1[j] + 2.0 * k2[j] + 2.0 * k3[j] + k4[j]);
                }
            }
            *col = y;
        }
        let j = self.tip_inertia;
        let krot = j[1] * w2 - self.speed * self.speed * (j[2] - j[0]);
        let bc = |y: &[f64; 4]| [y[2] - krot * y[1], y[3] + self.tip_mass * w2 * y[0]];
        let (a, b) = (bc(&cols[0]), bc(&cols[1]));
        // scale-free: normalize each column
        let na = (a[0] * a[0] + a[1] * a[1]).sqrt().max(1e-300);
        let nb = (b[0] * b[0] + b[1] * b[1]).sqrt().max(1e-300);
        let (ya, yb) = (cols[0][0].hypot(cols[0][1]), cols[1][0].hypot(cols[1][1]));
        (a[0] * b[1] - a[1] * b[0]) / (na.max(ya) * nb.max(yb))
    }

    /// The lowest `count` flap frequencies [rad/s]: sign changes of the boundary
    /// determinant on a fine scan from `start`, refined by bisection.
    pub fn frequencies(&self, count: usize) -> Vec<f64> {
        let steps = 2000;
        let base = (self.ei / (self.rho_a * self.length.powi(4))).sqrt();
        let mut out = vec![];
        let dw = 0.01 * base;
        let mut w0 = 1e-3 * base;
        let mut d0 = self.determinant(w0, steps);
        while out.len() < count {
            let w1 = w0 + dw;
            let d1 = self.determinant(w1, steps);
            if d0 == 0.0 || d0.signum() != d1.signum() {
                let (mut a, mut b, mut da) = (w0, w1, d0);
                for _ in 0..80 {
                    let m = 0.5 * (a + b);
                    let dm = self.determinant(m, steps);
                    if dm.signum() == da.signum() {
                        a = m;
                        da = dm;
                    } else {
                        b = m;
                    }
                }
                out.push(0.5 * (a + b));
            }
            w0 = w1;
            d0 = d1;
            assert!(w0 < 1e4 * base, "no root found");
        }
        out
    }
}
