//! The operating point: the steady spin of the rotor about its axis with the hub
//! locked, solved for the quasi-static deformation in the rotating floating frame by
//! Newton's method, and the joint reactions (Lagrange multipliers) of that state.
//! The root joint C_R is then released: its constrained components keep their
//! multipliers, the released components' reactions (e.g. the driving torque of
//! in-plane loads) are reported, not used.

use crate::dynamics::constraint::Constraints;
use crate::dynamics::residual::residual;
use crate::dynamics::{beam, inertia, load, spring};
use crate::kinematics::floating_frame::{FloatingFrame, State};
use crate::kinematics::motion::{Motion, SpinUp};
use crate::linalg::row_basis::{Added, RowBasis};
use crate::linalg::sparse_lu::{SparseLu, SymbolicReuse};
use crate::linalg::{CscPattern, Triplets};
use crate::model::joint::DofMask;
use crate::model::Model;

pub mod cache;
mod checks;
pub use cache::OperatingPointCache;
use checks::check_strain;
pub use checks::{check_independent, COMPONENT_LABELS, MAX_STRAIN};

/// Newton parameters.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct NewtonParams {
    /// Relative tolerance on the residual, scaled by the largest applied or
    /// inertial force component.
    pub tolerance: f64,
    pub max_iterations: usize,
}

impl Default for NewtonParams {
    fn default() -> Self {
        Self {
            tolerance: 1e-10,
            max_iterations: 60,
        }
    }
}

/// Errors of the operating-point solve.
#[derive(Debug, thiserror::Error)]
pub enum OperatingPointError {
    #[error("Newton {} in {iterations} iterations: residual {residual:.3e} (relative {relative:.3e}, tolerance {tolerance:.1e}); relative residual by iteration: {history}", if *diverged { "diverged" } else { "did not converge" })]
    NotConverged {
        iterations: usize,
        residual: f64,
        relative: f64,
        tolerance: f64,
        /// The relative residual of the first and last iterations, as text.
        history: String,
        /// The residual grew (≥ 10× its smallest value): the iteration diverges, a
        /// larger iteration limit would not help.
        diverged: bool,
    },
    #[error("singular operating-point Jacobian: {0}")]
    Singular(String),
    #[error("{field}: a steady rotating operating point needs constant-direction loads and gravity parallel to the spin axis (perpendicular part {value:.3e})")]
    UnsteadyLoad { field: String, value: f64 },
    #[error("non-finite value ({0}): a force or stiffness of the model overflows")]
    NonFinite(String),
    #[error("the operating point stretches beam element {element} (between {bodies}) by {strain} (axial strain), more than the small-strain beam allows ({limit}): the speed or the loads are too large for the blade's axial stiffness")]
    LargeStrain {
        element: usize,
        bodies: String,
        strain: String,
        limit: f64,
    },
    #[error("joint `{joint}` (component {component}) is redundant with or conflicts with the joints before it{context}: the first {rows} rows of the constraint Jacobian C_q have rank {rank}, so the multipliers are not unique and the descriptor pencil is singular")]
    RedundantJoints {
        joint: String,
        component: String,
        /// Extra explanation (e.g. the temporary hub lock of the operating point).
        context: String,
        rank: usize,
        rows: usize,
    },
}

/// Convergence record of the Newton solve.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct NewtonReport {
    pub iterations: usize,
    /// Final residual ∞-norm [N or N·m].
    pub residual: f64,
    /// Final residual relative to the force scale.
    pub relative_residual: f64,
    /// Final constraint violation ∞-norm.
    pub constraint_violation: f64,
    /// Load increments used (1: Newton from the reference with the full loads; see
    /// [`solve`]).
    pub load_steps: usize,
    /// The point was reached from the state with every joint fixed
    /// ([`solve`]'s first fallback).
    pub from_fixed_joints: bool,
}

/// A reaction of a released root-joint component at the operating point.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct ReleasedReaction {
    pub joint: String,
    /// Component label: "tx", "ty", "tz" (force, N) or "rx", "ry", "rz" (torque, N·m).
    pub component: String,
    pub value: f64,
}

/// The linearization point.
#[derive(Clone, Debug)]
pub struct OperatingPoint {
    pub state: State,
    /// Multipliers of `constraints` (the model's joints, root joint released).
    pub gamma: Vec<f64>,
    pub constraints: Constraints,
    pub newton: NewtonReport,
    pub released: Vec<ReleasedReaction>,
}

/// One Newton step: solves the saddle-point system
///
/// ```text
/// ┌ K   C_qᵀ ┐ ┌ δq ┐     ┌ r ┐
/// └ C_q  0   ┘ └ δγ ┘ = − └ c ┘
/// ```
///
/// (K: tangent stiffness [N/m, N·m/rad], C_q: constraint Jacobian, r: residual
/// [N, N·m], c: constraint values [m, rad]) with the sparse LU of
/// [`crate::linalg::sparse_lu::SparseLu`] (faer's sparse LU, bordered by the dense hub rows
/// and columns of the floating-frame formulation); the cost grows about linearly
/// with the number of blade elements, against the cubic cost of a dense LU.
///
/// Singularity (a body neither constrained nor elastically connected, redundant
/// joints) is detected through the quality of the solution: a structurally
/// singular matrix, non-finite values, or a normwise backward error above 1e-9 (after
/// up to three steps of iterative refinement) all give
/// [`OperatingPointError::Singular`].
///
/// `reuse` keeps the CSC structure and the symbolic analysis of the LU between the
/// iterations of one solve (the sparsity of the Newton matrix does not change; the
/// numbers are those of a fresh conversion and factorization, bitwise).
fn solve_sparse(
    k: &Triplets,
    cq: &Triplets,
    r: &[f64],
    c: &[f64],
    reuse: &mut NewtonReuse,
) -> Result<(Vec<f64>, Vec<f64>), OperatingPointError> {
    let n = k.nrows;
    let m = cq.nrows;
    let mut a = Triplets::new(n + m, n + m);
    a.entries.reserve(k.entries.len() + 2 * cq.entries.len());
    a.entries.extend(k.entries.iter().copied());
    for &(i, j, v) in &cq.entries {
        a.push(n + i, j, v);
        a.push(j, n + i, v);
    }
    let b: Vec<f64> = r.iter().chain(c).map(|v| -v).collect();
    let singular = |detail: String| {
        OperatingPointError::Singular(format!(
            "the locked system [K Cqᵀ; Cq 0] cannot be solved ({detail})"
        ))
    };
    if !a.entries.iter().all(|e| e.2.is_finite()) {
        // as with a dense LU, non-finite data shows up as a non-finite residual
        return Err(singular(format!("residual {:.2e}", f64::NAN)));
    }
    // equilibrated system (D_r A D_c) y = D_r b, x = D_c y
    let (dr, dc) = a.ruiz(&Triplets::new(n + m, n + m), 8);
    let sp = a.scaled(&dr, &dc).to_sparse_reusing(&mut reuse.csc);
    let lu = SparseLu::new_reusing(sp.as_ref(), &mut reuse.lu)
        .map_err(|e| singular(format!("sparse LU: {e}")))?;
    let solve = |rhs: &[f64]| -> Vec<f64> {
        let mut y: Vec<f64> = rhs.iter().zip(&dr).map(|(v, d)| v * d).collect();
        lu.solve_in_place(faer::MatMut::from_column_major_slice_mut(&mut y, n + m, 1));
        y.iter_mut().zip(&dc).for_each(|(v, d)| *v *= d);
        y
    };
    let residual_of = |x: &[f64]| -> (Vec<f64>, f64) {
        let ax = a.mul_vec(x);
        let d: Vec<f64> = b.iter().zip(&ax).map(|(q, p)| q - p).collect();
        let rn = norm_inf(&d);
        (d, rn)
    };
    let mut x = solve(&b);
    let (mut d, mut rn) = residual_of(&x);
    let bn = norm_inf(&b);
    // Iterative refinement (at most 3 steps): fine meshes (mm-long elements,
    // EA/L ~ 1e13) leave the first LU solve at ~1e-5 relative.
    for _ in 0..3 {
        if !(rn.is_finite() && rn > 1e-12 * bn) {
            break;
        }
        let dx = solve(&d);
        let x2: Vec<f64> = x.iter().zip(&dx).map(|(p, q)| p + q).collect();
        let (d2, rn2) = residual_of(&x2);
        if !(rn2 < rn) {
            break;
        }
        x = x2;
        d = d2;
        rn = rn2;
    }
    // Normwise backward error η = ‖b − Ax‖ / (‖A‖‖x‖ + ‖b‖): a backward-stable solve
    // of a well-posed system gives η ≈ ε even when the system is ill-conditioned
    // (mm-long elements: ‖A‖‖x‖ ≫ ‖b‖), a singular one gives a large η or a
    // non-finite x.
    let a_norm = {
        let mut rows = vec![0.0; n + m];
        for &(i, _, v) in &a.entries {
            rows[i] += v.abs();
        }
        rows.into_iter().fold(0.0, f64::max)
    };
    let eta = rn / (a_norm * norm_inf(&x) + bn).max(f64::MIN_POSITIVE);
    if !rn.is_finite() || !eta.is_finite() || eta > 1e-9 && bn > 0.0 {
        return Err(singular(format!(
            "residual {rn:.2e}, backward error {eta:.2e}"
        )));
    }
    let g = x.split_off(n);
    Ok((x, g))
}

/// What the Newton iterations of one solve keep of each other's sparse work.
#[derive(Default)]
struct NewtonReuse {
    csc: CscPattern,
    lu: SymbolicReuse,
}

/// A singular Newton system, explained: a mechanism (a DOF with neither stiffness
/// nor constraint, named by body), a badly scaled model (the ratio of the largest
/// to the smallest stiffness on the diagonal), or else redundant joints or a
/// stiffness that cancels at this state.
fn diagnose(
    model: &Model,
    k: &Triplets,
    cq: &Triplets,
    e: OperatingPointError,
) -> OperatingPointError {
    let OperatingPointError::Singular(what) = e else {
        return e;
    };
    let n = k.nrows;
    let mut row_abs = vec![0.0_f64; n];
    let mut diag = vec![0.0_f64; n];
    for &(i, j, v) in &k.entries {
        row_abs[i] += v.abs();
        if i == j {
            diag[i] += v;
        }
    }
    let mut constrained = vec![false; n];
    for &(_, j, v) in &cq.entries {
        if v != 0.0 {
            constrained[j] = true;
        }
    }
    let label = |i: usize| {
        let b = i / 6;
        format!(
            "`{}` {}",
            model.bodies.get(b).map_or("?", |x| x.name.as_str()),
            COMPONENT_LABELS[i % 6]
        )
    };
    let free: Vec<usize> = (0..n)
        .filter(|&i| row_abs[i] == 0.0 && !constrained[i])
        .collect();
    let cause = if !free.is_empty() {
        format!(
            "a mechanism: {} has neither stiffness nor a joint (an unconstrained body or DOF){}",
            free.iter()
                .take(3)
                .map(|&i| label(i))
                .collect::<Vec<_>>()
                .join(", "),
            if free.len() > 3 {
                format!(" and {} more", free.len() - 3)
            } else {
                String::new()
            }
        )
    } else {
        let (mut hi, mut lo) = ((0usize, 0.0_f64), (0usize, f64::INFINITY));
        for (i, d) in diag.iter().map(|d| d.abs()).enumerate() {
            if d > hi.1 {
                hi = (i, d);
            }
            if d > 0.0 && d < lo.1 {
                lo = (i, d);
            }
        }
        let ratio = hi.1 / lo.1;
        if ratio > 1e12 {
            format!(
                "a badly scaled model: the largest stiffness on the diagonal ({} N/m or N·m/rad at {}) is {} times the smallest ({} at {}); give stiffnesses and loads of physical magnitude",
                crate::math::short(hi.1),
                label(hi.0),
                crate::math::short(ratio),
                crate::math::short(lo.1),
                label(lo.0)
            )
        } else {
            "redundant or conflicting joints, or stiffnesses that cancel at this state (e.g. compressive loads at buckling)".into()
        }
    };
    OperatingPointError::Singular(format!("{what}: likely {cause}"))
}

/// ∞-norm; NaN if any entry is NaN (`f64::max` would silently drop it).
fn norm_inf(v: &[f64]) -> f64 {
    v.iter().fold(0.0, |a: f64, b| {
        if a.is_nan() || b.is_nan() {
            f64::NAN
        } else {
            a.max(b.abs())
        }
    })
}

/// The temporary hub lock of a model without root joint fixes only the hub
/// components the model's own joints leave free (its rows independent of theirs, in
/// the order tx … rz): a joint between the hub and ground then constrains the
/// operating point once, not twice.
fn reduced_lock(model: &Model, locked: Constraints, state: &State) -> Constraints {
    let Some(lock) = locked.list.iter().position(|a| a.temporary) else {
        return locked;
    };
    let n = model.dof_count();
    let ff = FloatingFrame::new(model, state, true);
    let cq = locked.jacobian(&ff, state, n);
    let mut rows: Vec<Vec<(usize, f64)>> = vec![vec![]; cq.nrows];
    for &(r, c, v) in &cq.entries {
        rows[r].push((c, v));
    }
    let hub: Vec<usize> = (6 * model.hub..6 * model.hub + 6).collect();
    let mut basis = RowBasis::new(n, &hub);
    for (k, aj) in locked.list.iter().enumerate() {
        if k != lock {
            for i in 0..aj.mask.count() {
                basis.add(&rows[aj.offset + i]);
            }
        }
    }
    let aj = &locked.list[lock];
    let mut mask = DofMask {
        translation: [false; 3],
        rotation: [false; 3],
    };
    for (i, comp) in aj.mask.components().into_iter().enumerate() {
        if basis.add(&rows[aj.offset + i]) == Added::Independent {
            if comp < 3 {
                mask.translation[comp] = true;
            } else {
                mask.rotation[comp - 3] = true;
            }
        }
    }
    if mask == aj.mask {
        return locked;
    }
    locked.with_mask(lock, mask)
}

/// Force scale of the convergence test: `1 + max(‖inertial‖∞, ‖load‖∞)` at the
/// reference state.
fn force_scale(model: &Model, locked: &Constraints) -> f64 {
    let state = State::reference(model);
    let ff = FloatingFrame::new(model, &state, true);
    let gamma = vec![0.0; locked.count];
    let r = residual(
        model,
        &ff,
        &state,
        &Motion::steady(model, &state),
        locked,
        &gamma,
    );
    1.0 + norm_inf(&r.inertial).max(norm_inf(&r.load))
}

/// Newton on `setup` with the loads, gravity and centrifugal field applied in `steps`
/// equal increments from `(start, gamma)`, each solved by Newton from the previous
/// one; the last increment uses the force scale of the full model.
fn stepped(
    model: &Model,
    setup: &Setup,
    start: &State,
    gamma: &[f64],
    scale: f64,
    steps: usize,
) -> Result<(State, Vec<f64>, NewtonReport), OperatingPointError> {
    let (mut state, mut gamma, mut total) = (start.clone(), gamma.to_vec(), 0);
    for k in 1..=steps {
        let f = k as f64 / steps as f64;
        let mk = with_load_factor(model, f);
        let sk = if k == steps {
            scale
        } else {
            force_scale(&mk, setup.locked)
        };
        let (s, g, rep) =
            newton(&mk, setup, state, gamma, sk, false, k == steps).map_err(|(e, _)| e)?;
        total += rep.iterations;
        if k == steps {
            return Ok((
                s,
                g,
                NewtonReport {
                    iterations: total,
                    load_steps: steps,
                    ..rep
                },
            ));
        }
        state = s;
        gamma = g;
    }
    unreachable!("the loop returns at k == steps ≥ 1")
}

/// The first path of [`solve`] for models with joints that free rotations (hinges,
/// bearings): the operating point with every joint fixed (directly, else by
/// increments), then, from that state — the blades stretched, so that their
/// centrifugal stiffening is in the tangent — and its reactions, Newton with the
/// joints as they are. At the reference state a hinged blade's tangent lacks the
/// geometric stiffness of its not yet present axial force (and the joints' reactions),
/// so a Newton step about the hinge overshoots at any load increment (moment and
/// stiffness both scale with Ω²) and may run to another equilibrium (a coned blade
/// swinging to the rotor axis instead of back into the plane). `None` if the model
/// has no such joints or either stage fails (then [`solve`] tries the direct Newton
/// and the increments).
fn released_from_fixed(
    model: &Model,
    setup: &Setup,
    start: &State,
    scale: f64,
) -> Option<(State, Vec<f64>, NewtonReport)> {
    let fixed = Constraints::all_fixed(model);
    if fixed.count == setup.locked.count {
        return None;
    }
    let stage1 = Setup {
        locked: &fixed,
        ..*setup
    };
    let zero = vec![0.0; fixed.count];
    let (s1, g1, r1) = [1, LOAD_STEPS[0], LOAD_STEPS[1]]
        .into_iter()
        .find_map(|steps| stepped(model, &stage1, start, &zero, scale, steps).ok())?;
    // the reactions of the components that stay constrained
    let mut g = vec![0.0; setup.locked.count];
    for (af, al) in fixed.list.iter().zip(&setup.locked.list) {
        for (i, comp) in al.mask.components().iter().enumerate() {
            g[al.offset + i] = g1[af.offset + comp];
        }
    }
    let (s, g, r) = newton(model, setup, s1, g, scale, true, true).ok()?;
    Some((
        s,
        g,
        NewtonReport {
            iterations: r1.iterations + r.iterations,
            from_fixed_joints: true,
            ..r
        },
    ))
}

/// What stays fixed over the Newton iterations (and load steps) of one solve.
#[derive(Clone, Copy)]
struct Setup<'a> {
    /// The model's joints with the root joint replaced by a full lock.
    locked: &'a Constraints,
    params: &'a NewtonParams,
    spin_up: &'a SpinUp,
}

/// Newton iteration from `(state, gamma)` on `model` with the hub locked; on failure
/// also returns the iteration at which it failed. With `abort_on_growth` (a fallback
/// exists) the iteration gives up as diverging when, after the second step, the
/// residual grows by more than [`DIVERGENCE_GROWTH`] in one step. With `polish`
/// (the final load step) it does not stop at the pessimistic round-off floor while
/// it still converges quadratically ([`STALL_RATIO`]); intermediate load steps stop
/// there.
fn newton(
    model: &Model,
    setup: &Setup,
    mut state: State,
    mut gamma: Vec<f64>,
    scale: f64,
    abort_on_growth: bool,
    polish: bool,
) -> Result<(State, Vec<f64>, NewtonReport), (OperatingPointError, usize)> {
    let Setup {
        locked,
        params,
        spin_up,
    } = *setup;
    let mut previous = f64::INFINITY;
    let n = model.dof_count();
    // Round-off floor of the residual evaluation: ε · (largest stiffness) · (largest
    // displacement or element length), re-estimated from the tangent at each
    // iteration (an upper bound: the largest entries are bending terms 12EI/L³).
    let xscale = state.x.iter().map(|x| x.norm()).fold(1.0, f64::max);
    let mut floor = 0.0;
    let mut history: Vec<f64> = vec![];
    let mut reuse = NewtonReuse::default();
    for it in 0..=params.max_iterations {
        let ff = FloatingFrame::new(model, &state, true);
        let mo = Motion::spinning_up(model, &state, spin_up);
        let parts = residual(model, &ff, &state, &mo, locked, &gamma);
        let r = parts.total();
        let c = locked.values(&state);
        let rn = norm_inf(&r);
        let cn = norm_inf(&c);
        if !rn.is_finite() || !cn.is_finite() {
            return Err((
                OperatingPointError::NonFinite(format!("residual at iteration {it}")),
                it,
            ));
        }
        // Converged: below the tolerance, or at the round-off floor once Newton no
        // longer converges quadratically (the floor bound is pessimistic on fine
        // meshes, where it would stop a still-converging iteration).
        // Intermediate load steps (`polish = false`) stop at the floor right away.
        let stalled = !polish || rn > STALL_RATIO * previous;
        if (rn <= params.tolerance * scale || (rn <= floor && stalled)) && cn <= 1e-12 * xscale {
            let report = NewtonReport {
                iterations: it,
                residual: rn,
                relative_residual: rn / scale,
                constraint_violation: cn,
                load_steps: 1,
                from_fixed_joints: false,
            };
            return Ok((state, gamma, report));
        }
        let diverging = abort_on_growth && it >= 2 && rn > DIVERGENCE_GROWTH * previous;
        previous = rn;
        history.push(rn / scale);
        if it == params.max_iterations || diverging {
            let smallest = history.iter().copied().fold(f64::INFINITY, f64::min);
            return Err((
                OperatingPointError::NotConverged {
                    iterations: it,
                    residual: rn,
                    relative: rn / scale,
                    tolerance: params.tolerance,
                    history: history_text(&history),
                    diverged: diverging || rn / scale > 10.0 * smallest,
                },
                it,
            ));
        }
        // the exact tangent of the steady residual: every body's local angular
        // velocity R_kᵀ(R_H Ω_H) turns with its rotation increment (K_w)
        let (_, ri, ki) = inertia::matrices(model, &ff, &state, &mo);
        let kw = inertia::times_spin(&mo, &ri);
        let mut k = beam::consistent_tangent(model, &ff, &state);
        k.add_scaled(&ki, 1.0);
        k.add_scaled(&kw, 1.0);
        k.add_scaled(&locked.kc(&ff, &state, &gamma, n), 1.0);
        k.add_scaled(&load::kf(model, &ff, &state, n), 1.0);
        if !model.springs.is_empty() {
            let (ks, rs) = spring::matrices(model, &ff, &state, &mo);
            k.add_scaled(&ks, 1.0);
            k.add_scaled(&inertia::times_spin(&mo, &rs), 1.0);
        }
        // elastic forces see positions through chords accumulated from the
        // displacements (`State::chord`), so they round at ε·max(|u|, |chord|), not
        // at ε|x|
        let uscale = state
            .u
            .iter()
            .map(|u| u.norm())
            .chain(model.beams.iter().map(|e| e.length))
            .fold(1e-6 * xscale, f64::max);
        floor =
            64.0 * f64::EPSILON * uscale * k.entries.iter().map(|e| e.2.abs()).fold(0.0, f64::max);
        let cq = locked.jacobian(&ff, &state, n);
        let (dq, dg) = solve_sparse(&k, &cq, &r, &c, &mut reuse)
            .map_err(|e| (diagnose(model, &k, &cq, e), it))?;
        state = ff.apply_increment(&state, &dq);
        for (g, d) in gamma.iter_mut().zip(dg) {
            *g += d;
        }
    }
    unreachable!("the loop returns at it == max_iterations")
}

/// The model with its external loads and gravity scaled by `f`, and its spin by
/// `√f` (the centrifugal loads by `f`).
fn with_load_factor(model: &Model, f: f64) -> Model {
    let mut m = model.clone();
    for l in &mut m.loads {
        l.force *= f;
        l.torque *= f;
    }
    m.gravity *= f;
    m.spin *= f.sqrt();
    m
}

/// The first three and the last three values of a residual history, short.
fn history_text(h: &[f64]) -> String {
    let f = |v: &[f64]| {
        v.iter()
            .map(|&x| crate::math::short(x))
            .collect::<Vec<_>>()
            .join(", ")
    };
    if h.len() <= 6 {
        f(h)
    } else {
        format!("{}, …, {}", f(&h[..3]), f(&h[h.len() - 3..]))
    }
}

/// Growth of the residual in one Newton step taken as divergence (see [`newton`]).
const DIVERGENCE_GROWTH: f64 = 100.0;

/// A Newton step that leaves more than this fraction of the residual no longer
/// converges quadratically: below the round-off floor, the iteration stops there.
const STALL_RATIO: f64 = 0.25;

/// Load increments tried, in order, when Newton from the reference state fails.
const LOAD_STEPS: [usize; 2] = [4, 16];

/// Solves the quasi-static operating point (hub locked) and releases the root joint.
///
/// A model whose joints free rotations (hinges, a generator bearing) is solved first
/// with every joint fixed and then released ([`released_from_fixed`]). Otherwise, or
/// if that fails: Newton's method from the reference configuration with the full
/// loads. If that
/// diverges after a first successful step (large follower loads on finely meshed
/// blades, or flexible blades whose centrifugal stiffening is absent from the first
/// tangent: the first full step overshoots), the loads, gravity and the centrifugal
/// field (Ω²) are applied in `k` equal increments (k = 4, then 16), each solved by
/// Newton from the previous
/// one with the same tolerance; the last increment uses the force scale of the full
/// model, so the converged point satisfies the same test as a direct solve.
/// [`NewtonReport::load_steps`] records which was used, `iterations` the total.
pub fn solve(model: &Model, params: &NewtonParams) -> Result<OperatingPoint, OperatingPointError> {
    solve_spinning_up(model, params, &SpinUp::default())
}

/// [`solve`] at one instant of a spin-up ([`SpinUp`]): the quasi-static deformation
/// under the Euler and Coriolis forces of a uniformly accelerating rotor (hub locked;
/// its reaction then also carries the inertial torque).
pub fn solve_spinning_up(
    model: &Model,
    params: &NewtonParams,
    spin_up: &SpinUp,
) -> Result<OperatingPoint, OperatingPointError> {
    if let Some((field, value)) = load::unsteady_load(model) {
        return Err(OperatingPointError::UnsteadyLoad { field, value });
    }
    let start = State::reference(model);
    let locked = reduced_lock(model, Constraints::locked(model), &start);
    check_independent(model, &locked, &start)?;
    let scale = force_scale(model, &locked);
    let zero = vec![0.0; locked.count];
    // loads, gravity or the centrifugal field: a fallback by increments exists
    let loaded = !model.loads.is_empty() || model.gravity.norm() > 0.0 || model.spin.norm() > 0.0;
    let setup = Setup {
        locked: &locked,
        params,
        spin_up,
    };
    // Joints that free rotations (hinges, bearings): from the state with every joint
    // fixed first (see `released_from_fixed`: the direct Newton's first step about a
    // hinge may run to another equilibrium, e.g. a coned blade swinging to the axis).
    let from_fixed = if loaded {
        released_from_fixed(model, &setup, &start, scale)
    } else {
        None
    };
    let direct = match from_fixed {
        Some(x) => Ok(x),
        None => newton(
            model,
            &setup,
            start.clone(),
            zero.clone(),
            scale,
            loaded,
            true,
        ),
    };
    let (state, gamma, newton) = match direct {
        Ok(x) => x,
        Err((e, it)) if it == 0 || !loaded => return Err(e),
        Err((first, _)) => {
            let mut out = Err(first);
            for steps in LOAD_STEPS {
                out = stepped(model, &setup, &start, &zero, scale, steps);
                if out.is_ok() {
                    break;
                }
            }
            out?
        }
    };
    // Release the root joint: map the lock's multipliers onto the model's joints.
    let released_set = Constraints::of_model(model);
    let mut g = vec![0.0; released_set.count];
    let mut released = vec![];
    let labels = COMPONENT_LABELS;
    for (aj_l, aj) in locked.list.iter().zip(released_set.list.iter()) {
        let comps_l = aj_l.mask.components();
        for (i, comp) in comps_l.iter().enumerate() {
            let val = gamma[aj_l.offset + i];
            match aj.mask.components().iter().position(|c| c == comp) {
                Some(p) => g[aj.offset + p] = val,
                None => released.push(ReleasedReaction {
                    joint: aj.joint.name.clone(),
                    component: labels[*comp].into(),
                    value: val,
                }),
            }
        }
    }
    for aj_l in locked.list.iter().skip(released_set.list.len()) {
        debug_assert!(aj_l.temporary);
        for (i, comp) in aj_l.mask.components().iter().enumerate() {
            released.push(ReleasedReaction {
                joint: aj_l.joint.name.clone(),
                component: labels[*comp].into(),
                value: gamma[aj_l.offset + i],
            });
        }
    }
    check_strain(model, &state)?;
    Ok(OperatingPoint {
        state,
        gamma: g,
        constraints: released_set,
        newton,
        released,
    })
}
