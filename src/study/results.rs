//! Typed results of a study (serialized as `report/results.json`) and the comparison
//! with the paper's printed values.

use super::description::Tolerance;
use super::paper_value::Printed;
use crate::operating_point::ReleasedReaction;
use faer::c64;
use serde::Serialize;

/// A complex number as `[re, im]`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Complex2(pub [f64; 2]);

impl From<&c64> for Complex2 {
    fn from(z: &c64) -> Self {
        Complex2([z.re, z.im])
    }
}

/// How one computed value compares with the paper's.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Status {
    /// Equal to the paper's printed digits.
    Exact,
    /// Both below the zero/noise threshold.
    Noise,
    /// Within the relative tolerance.
    Within,
    /// Outside tolerance.
    Deviation,
}

impl Status {
    pub fn mark(&self) -> &'static str {
        match self {
            Status::Exact => "✓",
            Status::Noise => "✓ (noise)",
            Status::Within => "≈",
            Status::Deviation => "✗",
        }
    }
}

/// Comparison of a row.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Comparison {
    /// Our value matched to each paper value (same order as `paper`).
    pub matched: Vec<Complex2>,
    /// |ours − paper| per value.
    pub deviation: Vec<f64>,
    pub status: Vec<Status>,
    /// Worst status of the row.
    pub row_status: Status,
}

/// Compares computed values with printed ones (best one-to-one matching).
pub fn compare(ours: &[c64], paper: &[Printed], tol: &Tolerance) -> Comparison {
    let n = paper.len().min(ours.len());
    let mut idx: Vec<usize> = (0..ours.len()).collect();
    let mut best: Option<(f64, Vec<usize>)> = None;
    // Injective assignments of the n paper values to ours: k!/(k−n)! of them.
    let k = ours.len();
    let assignments = (k - n + 1..=k).try_fold(1usize, |acc, f| acc.checked_mul(f));
    let perm = if assignments.is_some_and(|a| a <= 200_000) {
        permute(&mut idx, 0, n, &mut |perm| {
            let cost: f64 = (0..n)
                .map(|i| (ours[perm[i]] - paper[i].value).norm())
                .sum();
            if best.as_ref().is_none_or(|b| cost < b.0 - 1e-15) {
                best = Some((cost, perm[..n].to_vec()));
            }
        });
        best.map(|b| b.1).unwrap_or_default()
    } else {
        // too many: greedy nearest match, paper value by paper value
        let mut free: Vec<usize> = (0..k).collect();
        (0..n)
            .map(|i| {
                let (pos, _) = free
                    .iter()
                    .enumerate()
                    .min_by(|a, b| {
                        (ours[*a.1] - paper[i].value)
                            .norm()
                            .total_cmp(&(ours[*b.1] - paper[i].value).norm())
                    })
                    .unwrap_or((0, &0));
                free.remove(pos)
            })
            .collect()
    };
    let mut matched = vec![];
    let mut deviation = vec![];
    let mut status = vec![];
    for (i, p) in paper.iter().enumerate().take(n) {
        let o = ours[perm[i]];
        let d = (o - p.value).norm();
        let s = if p.value.norm() < tol.zero {
            if o.norm() < tol.zero {
                if p.value.norm() == 0.0 && d <= p.half_ulp.max(1e-300) {
                    Status::Exact
                } else {
                    Status::Noise
                }
            } else {
                Status::Deviation
            }
        } else if d <= p.half_ulp + 1e-9 * p.value.norm() {
            Status::Exact
        } else if d <= tol.relative * p.value.norm() {
            Status::Within
        } else {
            Status::Deviation
        };
        matched.push(Complex2::from(&o));
        deviation.push(d);
        status.push(s);
    }
    if paper.len() > ours.len() {
        status.push(Status::Deviation);
    }
    let row_status = status.iter().copied().max().unwrap_or(Status::Deviation);
    Comparison {
        matched,
        deviation,
        status,
        row_status,
    }
}

/// Visits the arrangements of the first `depth` entries of `v` (swap recursion; the
/// same first-visit order as the full permutation enumeration, whose deeper levels
/// leave the prefix unchanged).
fn permute(v: &mut Vec<usize>, k: usize, depth: usize, f: &mut dyn FnMut(&[usize])) {
    if k >= depth || k == v.len() {
        f(v);
        return;
    }
    for i in k..v.len() {
        v.swap(k, i);
        permute(v, k + 1, depth, f);
        v.swap(k, i);
    }
}

/// Tip deflection of blade 1 [m], blade-frame components.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct TipDeflection {
    pub out_of_plane: f64,
    pub in_plane: f64,
    pub radial: f64,
}

/// One row of the results contract (see the README).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct CaseResult {
    pub table: Option<u32>,
    pub subcase: String,
    pub model: String,
    pub free: String,
    pub include: Vec<String>,
    pub loads: String,
    /// Angular velocity [rad/s] (rigid body: body-local; rotor: about X).
    pub omega: [f64; 3],
    #[serde(skip_serializing_if = "Option::is_none")]
    pub inertia: Option<[f64; 3]>,
    /// The computed counterparts of the values the paper's row lists.
    pub eigenvalues: Vec<Complex2>,
    /// The paper's printed values of the row.
    pub paper: Vec<Complex2>,
    /// A user study's reference values (`case.reference`), if any.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub reference: Vec<Complex2>,
    /// All free-rotation eigenvalues (the 2·d smallest).
    pub free_rotation: Vec<Complex2>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub closed_form: Option<Vec<Complex2>>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub comparison: Option<Comparison>,
    /// Largest residual ‖(A−λE)x‖/((‖A‖+|λ|‖E‖)‖x‖) over all eigenpairs.
    pub max_residual: f64,
    /// Attainable accuracy of the free rotation values [1/s]: with Krylov–Schur the
    /// worst of its per-value estimates (condition number × backward error, or
    /// √(ε‖A‖/‖E‖) where the pair is defective); on the dense path √(ε‖A‖/‖E‖), the
    /// accuracy of a defective (Jordan) eigenvalue.
    pub attainable_accuracy: f64,
    pub finite_eigenvalues: usize,
    pub infinite_eigenvalues: usize,
    pub blocks: usize,
    pub newton_iterations: usize,
    pub newton_relative_residual: f64,
    /// Final Newton residual ∞-norm [N or N·m].
    pub newton_residual: f64,
    pub released: Vec<ReleasedReaction>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub tip_deflection: Option<TipDeflection>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub qz_deviation: Option<f64>,
    pub formulation: String,
    /// Eigensolver that produced the free rotation values: "krylov-schur" or "dense".
    pub solver: String,
    /// Rotors: the stiffness of each term along the rigid rotation about X, φᵀKφ
    /// [N·m/rad] (φ: hub rotation about X with every body turning rigidly with it).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub hub_stiffness: Option<HubStiffness>,
    /// `study --check-speed-mode`: the speed pole against its closed form.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub speed_mode: Option<SpeedModeCheck>,
    /// Rotors free about X: how exactly the rigid rotation about X is a null vector
    /// of the linearization, and whether its zero was deflated.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub rotation_symmetry: Option<crate::transform::rotation_symmetry::RotationSymmetry>,
    /// The sweep value of this row, for studies with a `[sweep]`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub sweep: Option<SweepPoint>,
    /// Every finite eigenvalue with its modal data (`study` binary only).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub modes: Option<Vec<ModeResult>>,
}

/// The computed speed pole of a row against its closed form from quasi-static
/// snapshots of the nonlinear model.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct SpeedModeCheck {
    /// The computed pole: the free rotation value of largest magnitude [1/s].
    pub pole: f64,
    /// The closed form and its ingredients.
    pub closed_form: crate::study::open_question::SpeedMode,
    /// |pole − closed form| / |closed form|; `None` where the closed form is 0.
    pub relative_deviation: Option<f64>,
}

/// The swept parameter and its value at one row.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct SweepPoint {
    /// The `sweep.parameter` name (e.g. "speed-rpm").
    pub parameter: String,
    /// Its value, in the parameter's unit.
    pub value: f64,
}

/// What a mode mainly moves.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum ModeClass {
    /// One of the 2·d smallest-magnitude eigenvalues (the free rotation mode).
    FreeRotation,
    /// The hub (rigid-body coordinates of the rotor) carries most of the modal mass.
    Hub,
    /// Dominated by the collective blade coordinates (all blades in phase).
    Collective,
    /// Dominated by the first cyclic pair (1c/1s), which couples to hub tilt and
    /// in-plane hub motion.
    Cyclic,
    /// Dominated by reactionless blade coordinates (cyclic k ≥ 2, differential): the
    /// blades vibrate against each other and the hub does not move.
    BladeLocal,
}

impl ModeClass {
    pub fn label(&self) -> &'static str {
        match self {
            ModeClass::FreeRotation => "free rotation",
            ModeClass::Hub => "hub",
            ModeClass::Collective => "collective",
            ModeClass::Cyclic => "cyclic",
            ModeClass::BladeLocal => "blade-local",
        }
    }
}

/// Fractions of a mode's kinetic-energy weight `Σ M_ii |z_i|²` by coordinate group.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Default)]
pub struct Participation {
    /// Hub (non-blade) coordinates.
    pub hub: f64,
    /// Collective blade coordinates.
    pub collective: f64,
    /// First cyclic pair (1c, 1s).
    pub cyclic: f64,
    /// Cyclic k ≥ 2 and differential coordinates.
    pub reactionless: f64,
}

/// One finite eigenvalue of a case.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ModeResult {
    /// Index in the spectrum (sorted by |λ|).
    pub index: usize,
    /// Eigenvalue λ [1/s], `[re, im]`.
    pub lambda: Complex2,
    /// Frequency |Im λ|/2π [Hz].
    pub frequency_hz: f64,
    /// Damping ratio −Re λ/|λ| [−]; `null` for λ = 0.
    pub damping_ratio: Option<f64>,
    pub class: ModeClass,
    /// The single MBC harmonic with the largest weight ("hub", "collective",
    /// "cyclic 1c", "differential", …).
    pub harmonic: String,
    pub participation: Participation,
    /// Residual of the eigenpair on the full pencil.
    pub residual: f64,
}

/// Stiffness of each named term along the rigid rotation about the rotor axis,
/// `φᵀKφ` [N·m/rad], and the rotor inertia `φᵀMφ` [kg·m²]. For a mode that stays
/// rigid, λ² ≈ −Σ(included terms)/J.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
#[serde(rename_all = "PascalCase")]
pub struct HubStiffness {
    pub km: f64,
    pub kg: f64,
    pub ki: f64,
    pub kc: f64,
    pub kf: f64,
    /// Consistent formulation: rotation of shear forces and bending moments.
    #[serde(rename = "shear_moment")]
    pub shear_moment: f64,
    /// φᵀMφ [kg·m²].
    #[serde(rename = "inertia")]
    pub inertia: f64,
}
