//! The `[solver]` table (and a case's `solver` table): overrides of the analysis
//! options, each optional, their rules, and how they apply to
//! [`AnalysisOptions`].

use super::file::MAX_DOFS;
use super::StudyError;
use crate::analysis::AnalysisOptions;
use crate::eigen::sparse::Solver;
use crate::linearize::Formulation;
use crate::math::Short;
use serde::{Deserialize, Serialize};

/// Solver options; every field is optional and overrides the caller's default.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub struct SolverSpec {
    /// Newton tolerance on the residual relative to the force scale [−] (default 1e-10).
    #[serde(default)]
    pub newton_tolerance: Option<f64>,
    /// Newton iteration limit (default 60).
    #[serde(default)]
    pub newton_max_iterations: Option<usize>,
    /// Apply the MBC transformation and solve the harmonics separately (default true).
    #[serde(default)]
    pub mbc: Option<bool>,
    /// QZ cross-check of every independent block with at most this many DOFs
    /// (default 0 = off for `study`, 400 for `report`).
    #[serde(default)]
    pub qz_check_max_size: Option<usize>,
    /// Couplings below this fraction of a matrix's largest entry separate blocks (default 1e-13).
    #[serde(default)]
    pub coupling_tolerance: Option<f64>,
    /// `paper` (default: textbook K_g, no K_f unless included) or `consistent` (exact
    /// corotational tangent, K_g on the current length, K_f always).
    #[serde(default)]
    pub formulation: Option<Formulation>,
    /// Balance the loads' driving torque with a hub torque before linearizing, so the
    /// freed rotor is at a relative equilibrium (not the paper's procedure; default false).
    #[serde(default)]
    pub balance_hub_torque: Option<bool>,
    /// `dense` (default: every finite eigenvalue, ≤ 3000 DOFs) or `krylov-schur`
    /// (the free rotation values nearest a small shift, sparse; ≤ 200 000 DOFs).
    #[serde(default)]
    pub eigensolver: Option<crate::eigen::sparse::Solver>,
    /// `when-symmetric` (default: deflate the exact zero of a rigid rotation that is a
    /// null vector of the linearization) or `off`.
    #[serde(default)]
    pub rotation_deflation: Option<crate::transform::rotation_symmetry::RotationDeflation>,
}

impl SolverSpec {
    /// Checks the given fields; errors name `{prefix}.{field}`.
    pub fn validate(&self, prefix: &str) -> Result<(), StudyError> {
        let bad = |f: &str, rule: String| {
            Err(StudyError::Invalid {
                field: format!("{prefix}.{f}"),
                rule,
            })
        };
        if let Some(x) = self.newton_tolerance {
            if !(x > 0.0 && x < 1.0) {
                return bad(
                    "newton_tolerance",
                    format!("must be in (0, 1), got {}", Short(x)),
                );
            }
        }
        if let Some(x) = self.newton_max_iterations {
            if !(1..=10_000).contains(&x) {
                return bad(
                    "newton_max_iterations",
                    format!("must be between 1 and 10000, got {x}"),
                );
            }
        }
        if let Some(x) = self.coupling_tolerance {
            if !(0.0..1.0).contains(&x) {
                return bad(
                    "coupling_tolerance",
                    format!("must be in [0, 1), got {}", Short(x)),
                );
            }
        }
        if let Some(x) = self.qz_check_max_size {
            if x > MAX_DOFS {
                return bad(
                    "qz_check_max_size",
                    format!("must be ≤ {MAX_DOFS}, got {x}"),
                );
            }
        }
        Ok(())
    }

    /// These options with every field that `over` gives replaced by its value.
    pub fn overridden_by(&self, over: &SolverSpec) -> SolverSpec {
        SolverSpec {
            newton_tolerance: over.newton_tolerance.or(self.newton_tolerance),
            newton_max_iterations: over.newton_max_iterations.or(self.newton_max_iterations),
            mbc: over.mbc.or(self.mbc),
            qz_check_max_size: over.qz_check_max_size.or(self.qz_check_max_size),
            coupling_tolerance: over.coupling_tolerance.or(self.coupling_tolerance),
            formulation: over.formulation.or(self.formulation),
            balance_hub_torque: over.balance_hub_torque.or(self.balance_hub_torque),
            eigensolver: over.eigensolver.or(self.eigensolver),
            rotation_deflation: over.rotation_deflation.or(self.rotation_deflation),
        }
    }

    /// `base` with every given field applied.
    pub fn apply(&self, base: &AnalysisOptions) -> AnalysisOptions {
        let mut o = *base;
        if let Some(x) = self.newton_tolerance {
            o.newton.tolerance = x;
        }
        if let Some(x) = self.newton_max_iterations {
            o.newton.max_iterations = x;
        }
        if let Some(x) = self.mbc {
            o.mbc = x;
        }
        if let Some(x) = self.eigensolver {
            o.solver = x;
            // an explicit Krylov–Schur solver gives the free rotation values only;
            // a `[modes]` table (applied after this) asks it for the lowest modes too
            if x == Solver::KrylovSchur {
                o.modes = None;
            }
        }
        if let Some(x) = self.rotation_deflation {
            o.rotation_deflation = x;
        }
        if let Some(x) = self.qz_check_max_size {
            o.qz_max_size = x;
        }
        if let Some(x) = self.coupling_tolerance {
            o.coupling_tol = x;
        }
        if let Some(x) = self.formulation {
            o.linearize.formulation = x;
        }
        if let Some(x) = self.balance_hub_torque {
            o.balance_hub_torque = x;
        }
        o
    }
}
