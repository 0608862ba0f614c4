//! The blades of the pyBModes comparison, built the way pyBModes builds them
//! (validation/pybmodes/README.md), and the engineer's blade modal analysis on them:
//! **one clamped blade** (`blades = 1`, `root = locked`), solved stage by stage with
//! each stage timed. Shared by `tests/pybmodes_comparison.rs` and the timing program
//! `examples/pybmodes_timing.rs` (which `validation/pybmodes/run.sh` runs beside
//! pyBModes).
#![allow(dead_code)]

use rotorfrm::eigen::pencil::SecondOrder;
use rotorfrm::eigen::sparse::{free_rotation_krylov_with, FreeRotationParams};
use rotorfrm::import::{read_elastodyn, windio, ElastoDynOptions, TorsionAxial};
use rotorfrm::linearize::{linearize, Formulation, Include, LinearizeOptions};
use rotorfrm::model::beam_euler::BeamForce;
use rotorfrm::model::blade_mesh::{CentreOffsets, Mesh, SpanwiseBlade};
use rotorfrm::model::blade_structure::BladeStructure;
use rotorfrm::model::rotor::{build_rotor, RootFreedom, RotorParams};
use rotorfrm::model::Model;
use rotorfrm::operating_point::{solve, NewtonParams};
use std::f64::consts::PI;
use std::path::{Path, PathBuf};
use std::time::Instant;

pub fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).to_path_buf()
}

/// A blade and where it sits: root radius [m], precone and pitch [rad].
#[derive(Clone)]
pub struct Blade {
    pub structure: BladeStructure,
    pub mesh: Mesh,
    pub hub_radius: f64,
    pub precone: f64,
    pub pitch: f64,
}

/// NREL 5-MW: `read_elastodyn` with `TorsionAxial::PYBMODES` (GJ = 100·max EI,
/// EA = 10⁶·max EI), element boundaries at the 49 deck stations (pyBModes' mesh),
/// HubRad 1.5 m, PreCone −2.5°, structural twist kept.
pub fn nrel5mw() -> Blade {
    let (structure, deck) = read_elastodyn(
        &root().join("studies/turbines/nrel-5mw/NRELOffshrBsline5MW_Onshore_ElastoDyn.dat"),
        &ElastoDynOptions {
            torsion_axial: TorsionAxial::PYBMODES,
        },
    )
    .unwrap();
    let nodes = structure.stations.iter().map(|s| s.span).collect();
    Blade {
        structure,
        mesh: Mesh::Nodes(nodes),
        hub_radius: deck.hub_radius,
        precone: deck.precone,
        pitch: deck.pitch,
    }
}

/// The IEA-15 blade as our reader builds it: the principal bending axes at the
/// structural twist plus the principal angle α of the 6×6 reduction, the length the
/// arc length of the (prebent) reference axis.
pub fn iea15() -> Blade {
    iea15_with(false)
}

/// With `pybmodes_conventions`, the three modelling choices of pyBModes' windIO path
/// (its `io/windio_blade.py`): principal stiffnesses oriented at the aerodynamic twist
/// alone (α dropped), the blade length the straight z extent of the reference axis,
/// and the c.g. offset taken from the out-of-plane column. Hub radius 0 and precone 0
/// (pyBModes' windIO path clamps the blade at r = 0); 60 equal elements.
pub fn iea15_with(pybmodes_conventions: bool) -> Blade {
    let (mut structure, _, dropped) =
        windio::read(&root().join("studies/turbines/iea-15-240-rwt/IEA-15-240-RWT.yaml")).unwrap();
    if pybmodes_conventions {
        for (s, a) in structure.stations.iter_mut().zip(&dropped.principal_angles) {
            s.twist -= a;
            // its c.g. offset: windIO's out-of-plane `cm_x` less the tension centre's,
            // taken as the chordwise offset (ours: the data's chordwise `cm_y`)
            s.mass_offset = [s.mass_offset[1] - s.tension_centre_offset[1], 0.0];
        }
        structure.length = dropped.z_length;
    }
    Blade {
        structure,
        mesh: Mesh::Elements(60),
        hub_radius: 0.0,
        precone: 0.0,
        pitch: 0.0,
    }
}

/// A rotor of `blades` copies of `b` with the hub locked (`root = locked`: each blade
/// clamped in the hub frame turning at `rpm`), hub mass 1 kg (irrelevant: locked).
pub fn rotor(b: &Blade, blades: usize, rpm: f64) -> Model {
    build_rotor(&RotorParams {
        blades,
        hub_mass: 1.0,
        bearing_mass: 0.0,
        bearing_radius: b.hub_radius,
        root: RootFreedom::Locked,
        speed: rpm * PI / 30.0,
        precone: b.precone,
        pitch: b.pitch,
        blade: Some(
            SpanwiseBlade {
                structure: b.structure.clone(),
                mesh: b.mesh.clone(),
                centre_offsets: CentreOffsets::Neglect,
            }
            .into(),
        ),
        ..RotorParams::default()
    })
    .unwrap()
}

/// Wall time [s] of each stage of one modal analysis.
#[derive(Clone, Copy, Debug, Default)]
pub struct Stages {
    /// Building the model from the (already read) blade.
    pub build: f64,
    /// The operating point (Newton on the nonlinear model).
    pub operating_point: f64,
    pub newton_iterations: usize,
    /// The tangent matrices (consistent formulation, Eq. 21 terms).
    pub linearize: f64,
    /// Krylov–Schur shift-invert for the lowest pairs.
    pub eigen: f64,
}

impl Stages {
    pub fn total(&self) -> f64 {
        self.build + self.operating_point + self.linearize + self.eigen
    }
}

/// The consistent second-order system of `model` at its operating point (the
/// operating point with its equilibrated beam forces), timed into `t`.
pub fn second_order(model: &Model, t: &mut Stages) -> SecondOrder {
    let model = model.with_beam_force(BeamForce::Equilibrated);
    let t0 = Instant::now();
    let op = solve(&model, &NewtonParams::default()).expect("operating point");
    t.operating_point = t0.elapsed().as_secs_f64();
    t.newton_iterations = op.newton.iterations;
    let t1 = Instant::now();
    let opts = LinearizeOptions {
        formulation: Formulation::Consistent,
        ..LinearizeOptions::default()
    };
    let lin = linearize(&model, &op, &opts);
    let include = Include::ALL_PAPER;
    let so = SecondOrder {
        mass: lin.mass.clone(),
        damping: lin.damping(&include),
        stiffness: lin.stiffness(&include),
        cq: lin.cq.clone(),
    };
    t.linearize = t1.elapsed().as_secs_f64();
    so
}

/// The lowest `count` natural frequencies [Hz] of `so` (positive imaginary parts of
/// its 2·count eigenvalues of smallest |λ|, Krylov–Schur shift-invert), ascending.
/// Right eigenvectors only (`condition: false`): a clamped blade's frequencies are
/// well conditioned, the left vectors (a second factorization and Krylov–Schur run,
/// for condition numbers and two-sided refinement) buy nothing at 1 % agreement.
pub fn lowest_frequencies(so: &SecondOrder, count: usize) -> Vec<f64> {
    let params = FreeRotationParams {
        condition: false,
        ..FreeRotationParams::default()
    };
    let k = free_rotation_krylov_with(so, 2 * count, &params, &[]).expect("Krylov–Schur");
    let mut f: Vec<f64> = k
        .eigenvalues
        .iter()
        .filter(|z| z.im > 0.0)
        .map(|z| z.im / (2.0 * PI))
        .collect();
    f.sort_by(f64::total_cmp);
    f
}

/// The engineer's blade modal analysis: one clamped blade `b` at `rpm`, its lowest
/// `count` frequencies [Hz] and the time of each stage.
pub fn blade_modes(b: &Blade, rpm: f64, count: usize) -> (Vec<f64>, Stages) {
    let mut t = Stages::default();
    let t0 = Instant::now();
    let m = rotor(b, 1, rpm);
    t.build = t0.elapsed().as_secs_f64();
    let so = second_order(&m, &mut t);
    let t1 = Instant::now();
    let f = lowest_frequencies(&so, count);
    t.eigen = t1.elapsed().as_secs_f64();
    (f, t)
}
