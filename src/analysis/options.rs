//! The options of one analysis (what each stage of [`super::analyze`] is told).

use crate::eigen::dense::Refine;
use crate::eigen::sparse::lowest::LowestRequest;
use crate::eigen::sparse::{FreeRotationParams, Solver};
use crate::linearize::LinearizeOptions;
use crate::operating_point::NewtonParams;
use crate::transform::rotation_symmetry::RotationDeflation;

/// Options of one analysis, by stage.
#[derive(Clone, Copy, Debug)]
pub struct AnalysisOptions {
    /// Linearization: K_g length, blade frames, formulation.
    pub linearize: LinearizeOptions,
    /// Operating point: Newton tolerance and iteration limit.
    pub newton: NewtonParams,
    /// Apply the MBC transformation (rotors with N ≥ 3) and solve harmonics separately
    /// (dense solver only: [`Solver::KrylovSchur`] works on the physical pencil, whose
    /// spectrum is the same and which has half the nonzeros).
    pub mbc: bool,
    /// Cross-check with QZ (on the reduced pencil) on every independent block with at
    /// most this many structural DOFs (0: no cross-check).
    pub qz_max_size: usize,
    /// Couplings below this fraction of a matrix's largest entry separate blocks.
    pub coupling_tol: f64,
    /// Solve only the independent blocks that contain the hub's free DOFs (where the
    /// free rotation mode lives); used by sweeps. The spectrum is then partial.
    pub free_rotation_only: bool,
    /// Balance the loads' driving torque with a hub torque before linearizing, so the
    /// freed rotor is at a relative equilibrium (not the paper's procedure).
    pub balance_hub_torque: bool,
    /// Eigensolver of the free rotation mode. [`Solver::Dense`] (default): all finite
    /// eigenvalues, block by block. [`Solver::KrylovSchur`]: only the eigenvalues
    /// nearest a small shift, sparse throughout (see [`super::Analysis::spectrum`]).
    pub solver: Solver,
    /// Parameters of the Krylov–Schur path.
    pub krylov: FreeRotationParams,
    /// Deflate the known zero of the rigid rotation about X when the linearization
    /// has that symmetry (consistent formulation; see
    /// [`crate::transform::rotation_symmetry`]).
    pub rotation_deflation: RotationDeflation,
    /// The lowest modes wanted from the sparse path ([`Solver::KrylovSchur`]):
    /// `None` (default): the free rotation values only; `Some`: also the lowest
    /// modes of [`crate::eigen::sparse::lowest::lowest_modes`], solved on the MBC
    /// blocks of rotors with 3 … [`MBC_MAX_BLADES`] blades. The dense path computes
    /// every finite eigenvalue either way.
    pub modes: Option<LowestRequest>,
    /// Which pairs the dense path refines and checks ([`Refine::All`] by default;
    /// [`Refine::Lowest`] for callers that use only the low modes).
    pub dense_refine: Refine,
}

/// [`Solver::Auto`] takes the dense path up to this many structural DOFs (a dense
/// solve of 1014 DOFs costs ~1.5 s of CPU, the sparse lowest-modes solve a fraction
/// of it), the sparse one above.
pub const AUTO_DENSE_MAX_DOFS: usize = 600;

/// Rotors with more blades than this are solved in physical coordinates on the
/// sparse path (the MBC transformation's cost grows as N³); there the sparse path
/// gives the free rotation values only, as without a modes request (the `N − 1`
/// copies of every blade mode would have to be found in one block).
pub const MBC_MAX_BLADES: usize = 16;

impl AnalysisOptions {
    /// These options with [`Solver::Auto`] resolved for a model of `dofs`
    /// structural DOFs and `blades` blades, and no modes request on the sparse path
    /// for rotors of more than [`MBC_MAX_BLADES`] blades.
    pub fn resolved(&self, dofs: usize, blades: usize) -> AnalysisOptions {
        let mut o = *self;
        if o.solver == Solver::Auto {
            o.solver = if dofs <= AUTO_DENSE_MAX_DOFS {
                Solver::Dense
            } else {
                Solver::KrylovSchur
            };
        }
        if o.solver == Solver::KrylovSchur && blades > MBC_MAX_BLADES {
            o.modes = None;
        }
        o
    }
}

impl Default for AnalysisOptions {
    fn default() -> Self {
        Self {
            linearize: LinearizeOptions::default(),
            newton: NewtonParams::default(),
            mbc: true,
            qz_max_size: 0,
            coupling_tol: 1e-13,
            free_rotation_only: false,
            balance_hub_torque: false,
            solver: Solver::Dense,
            krylov: FreeRotationParams::default(),
            rotation_deflation: RotationDeflation::default(),
            modes: None,
            dense_refine: Refine::All,
        }
    }
}
