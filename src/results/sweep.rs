//! The curves of a sweep: one per case, the free rotation pair at every swept value,
//! with the optional zero crossing of λ² and the line fit of |Re λ| (the `sweeps`
//! entries of `results.json`).

use super::Complex2;
use serde::Serialize;

/// The formulation of a curve, from the case's options.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum SweepVariant {
    /// The paper's split, K_g on the unstretched length L₀ (the paper's choice).
    Reference,
    /// The paper's split, K_g on the current chord length.
    Current,
    /// The consistent formulation (exact beam tangent, K_f; in the paper's Fig. 6 the
    /// loads' driving torque balanced by a hub torque).
    Consistent,
}

/// One case along a sweep (a `results.json` `sweeps` entry).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct SweepResult {
    /// The paper figure the study reproduces (`figure` of the study file).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub figure: Option<u32>,
    /// The swept parameter, snake case
    /// ([`crate::study::sweep::SweepParameter::curve_name`]).
    pub parameter: &'static str,
    /// The curve's formulation.
    pub variant: SweepVariant,
    /// The swept values (the parameter's unit).
    pub values: Vec<f64>,
    /// The free-rotation pair at each value, ordered by Re λ + Im λ, descending.
    pub eigenvalues: Vec<[Complex2; 2]>,
    /// Parameter value where λ² changes sign from + (real pair) to − (imaginary
    /// pair), when searched (`find_crossing`) and found.
    pub crossing: Option<f64>,
    /// Least-squares slope of |Re λ| against the parameter [1/s per parameter unit]
    /// and its R², when fitted (`fit_real_part`).
    pub slope: Option<f64>,
    pub r_squared: Option<f64>,
    /// The case (index and subcase) of the curve.
    #[serde(skip)]
    pub case: usize,
    #[serde(skip)]
    pub subcase: String,
    /// The crossing was searched.
    #[serde(skip)]
    pub find_crossing: bool,
}

/// A curve with its case, as the `study` binary writes it.
#[derive(Serialize)]
pub struct CaseCurve<'a> {
    pub case: usize,
    pub subcase: &'a str,
    #[serde(flatten)]
    pub curve: &'a SweepResult,
}

impl SweepResult {
    /// The curve with its case, for output.
    pub fn with_case(&self) -> CaseCurve<'_> {
        CaseCurve {
            case: self.case,
            subcase: &self.subcase,
            curve: self,
        }
    }
}
