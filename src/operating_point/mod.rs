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
use crate::linalg::sparse_lu::SymbolicReuse;
use crate::linalg::Triplets;
use crate::model::Model;

pub mod cache;
mod checks;
mod diagnose;
mod lock;
mod newton_system;
pub use cache::OperatingPointCache;
use checks::check_strain;
pub use checks::{check_independent, COMPONENT_LABELS, MAX_STRAIN};
use diagnose::diagnose;
use lock::reduced_lock;
use newton_system::{factor, Factored};

/// Newton parameters.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct NewtonParams {
    /// Relative tolerance on the residual, scaled by the largest applied or
    /// inertial force component: converged when `‖r‖∞ ≤ tolerance · (1 +
    /// max(‖f_inertial‖∞, ‖f_load‖∞))` at the reference state [N, N·m]. Below the
    /// residual's own round-off floor `64 ε · L · max|K|` (L: largest displacement or
    /// element length; on ElastoDyn decks with EA ≈ 1e16 N it is ~1e3 N, far above
    /// `tolerance ·` the loads) the iteration also stops once Newton no longer
    /// contracts the residual quadratically or its last step was below 1e-12 · L
    /// (see [`solve`]).
    pub tolerance: f64,
    pub max_iterations: usize,
    /// Cheaper intermediate load increments of a continuation ([`solve`]): each is
    /// solved only to [`INTERMEDIATE_TOLERANCE`] (it is the next increment's start,
    /// not a result) with modified-Newton steps (the last factorized tangent kept
    /// while each step contracts the residual by more than 10×), and every later
    /// increment's first step is the tangent predictor, solved with the
    /// factorization of the increment before. The final increment (after that
    /// predictor) and a direct solve take exact Newton steps to `tolerance`, so the
    /// converged point meets the same test either way (off: exact Newton steps
    /// throughout).
    pub fast_continuation: bool,
}

impl Default for NewtonParams {
    fn default() -> Self {
        Self {
            tolerance: 1e-10,
            max_iterations: 60,
            fast_continuation: true,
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
    /// Factorized Newton matrices (exact steps) of the passes that led to the
    /// point; the other iterations were modified-Newton steps.
    pub factorizations: usize,
}

impl NewtonReport {
    /// The record of one pass from its start: `iterations`, `factorizations`, the
    /// final residual `rn` against the force scale `scale`, the constraint
    /// violation `cn`.
    fn direct(iterations: usize, factorizations: usize, rn: f64, scale: f64, cn: f64) -> Self {
        Self {
            iterations,
            residual: rn,
            relative_residual: rn / scale,
            constraint_violation: cn,
            load_steps: 1,
            from_fixed_joints: false,
            factorizations,
        }
    }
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
/// `reuse` keeps the CSC structure (the union of the iterations' patterns,
/// [`newton_system::NewtonPattern`]) and the symbolic analysis of the LU between the
/// iterations and load increments of one operating point.
fn solve_sparse(
    k: &Triplets,
    cq: &Triplets,
    r: &[f64],
    c: &[f64],
    hub: usize,
    reuse: &mut NewtonReuse,
) -> Result<(Vec<f64>, Vec<f64>), OperatingPointError> {
    let f = factor(k, cq, hub, reuse)?;
    let x = f.solve(r, c);
    reuse.factored = Some(f);
    x
}

/// What the Newton iterations of one solve keep of each other's sparse work.
#[derive(Default)]
struct NewtonReuse {
    pattern: newton_system::NewtonPattern,
    lu: SymbolicReuse,
    /// The last iteration's factorized matrix (for modified-Newton steps).
    factored: Option<Factored>,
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
    let (mut state, mut gamma, mut total, mut lus) = (start.clone(), gamma.to_vec(), 0, 0);
    for k in 1..=steps {
        let f = k as f64 / steps as f64;
        let mk = with_load_factor(model, f);
        let sk = if k == steps {
            scale
        } else {
            force_scale(&mk, setup.locked)
        };
        let last = k == steps;
        let loose = NewtonParams {
            tolerance: setup.params.tolerance.max(INTERMEDIATE_TOLERANCE),
            ..*setup.params
        };
        let sub = Setup {
            params: if last || !setup.params.fast_continuation {
                setup.params
            } else {
                &loose
            },
            ..*setup
        };
        let pass = Pass {
            abort_on_growth: false,
            polish: last,
            carry: k > 1,
        };
        let (s, g, rep) = newton(&mk, &sub, state, gamma, sk, pass).map_err(|(e, _)| e)?;
        total += rep.iterations;
        lus += rep.factorizations;
        if k == steps {
            return Ok((
                s,
                g,
                NewtonReport {
                    iterations: total,
                    load_steps: steps,
                    factorizations: lus,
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
    let pass = Pass {
        abort_on_growth: true,
        polish: true,
        carry: false,
    };
    let (s, g, r) = newton(model, setup, s1, g, scale, pass).ok()?;
    Some((
        s,
        g,
        NewtonReport {
            iterations: r1.iterations + r.iterations,
            factorizations: r1.factorizations + r.factorizations,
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
    /// Sparse work kept between the Newton solves of one operating point.
    reuse: &'a std::cell::RefCell<NewtonReuse>,
}

/// How one [`newton`] pass runs.
#[derive(Clone, Copy)]
struct Pass {
    /// A fallback exists: give up as diverging when, after the second step, the
    /// residual grows by more than [`DIVERGENCE_GROWTH`] in one step.
    abort_on_growth: bool,
    /// The final load step (or a direct solve): do not stop at the pessimistic
    /// round-off floor while exact steps still converge quadratically
    /// ([`STALL_RATIO`]); intermediate load steps stop there.
    polish: bool,
    /// A later increment of a fast continuation: the first step is the tangent
    /// predictor, solved with the factorized tangent kept from the increment
    /// before (at its last exact step: the load level before, a nearby state).
    carry: bool,
}

/// Newton iteration from `(state, gamma)` on `model` with the hub locked; on failure
/// also returns the iteration at which it failed (see [`Pass`]).
///
/// With [`NewtonParams::fast_continuation`], modified-Newton steps in intermediate
/// load steps: while each step contracts the residual by more than
/// 1/[`MODIFIED_CONTRACTION`], the last factorized tangent is kept (no tangent
/// assembly, no LU); otherwise the exact tangent again. The final pass takes exact
/// steps only (after a carried predictor): on the NREL 5-MW blade, where the
/// residual jumps after a bending correction, modified steps there took 7
/// iterations with 5 factorizations against 5 exact ones. The round-off-floor stop
/// of the final pass ([`STALL_RATIO`]) judges the contraction of exact steps only
/// (a modified step contracts linearly by design).
fn newton(
    model: &Model,
    setup: &Setup,
    mut state: State,
    mut gamma: Vec<f64>,
    scale: f64,
    pass: Pass,
) -> Result<(State, Vec<f64>, NewtonReport), (OperatingPointError, usize)> {
    let Pass {
        abort_on_growth,
        polish,
        carry,
    } = pass;
    let Setup {
        locked,
        params,
        spin_up,
        reuse,
    } = *setup;
    let mut previous = f64::INFINITY;
    let n = model.dof_count();
    // Round-off floor of the residual evaluation: ε · (largest stiffness) · (largest
    // displacement or element length), re-estimated from the tangent at each
    // iteration (an upper bound: the largest entries are bending terms 12EI/L³).
    let xscale = state.x.iter().map(|x| x.norm()).fold(1.0, f64::max);
    let mut floor = 0.0;
    // ∞-norm of the last exact step [m, rad] and the length scale it is compared with
    let (mut last_step, mut step_scale) = (f64::INFINITY, 0.0);
    let mut history: Vec<f64> = vec![];
    // the sparse structure and symbolic analysis carry over from the solves before
    // (load increments of one model); the factorization only into the predictor
    let mut reuse = reuse.borrow_mut();
    let reuse = &mut *reuse;
    if !(carry && params.fast_continuation) {
        reuse.factored = None;
    }
    // the last step taken was exact (a fresh tangent), and the factorizations
    let (mut last_exact, mut factorizations) = (true, 0);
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
        // A last step below STEP_ROUND_OFF of the length scale moved the state by
        // round-off only: at the floor, the residual is round-off too (an unloaded
        // blade: its reference residual ~ ε·EA is removed in one step).
        let stalled = !polish
            || (last_exact && rn > STALL_RATIO * previous)
            || last_step <= STEP_ROUND_OFF * step_scale;
        if (rn <= params.tolerance * scale || (rn <= floor && stalled)) && cn <= 1e-12 * xscale {
            let report = NewtonReport::direct(it, factorizations, rn, scale, cn);
            return Ok((state, gamma, report));
        }
        let diverging = abort_on_growth && it >= 2 && diverges(&history, rn / scale);
        // modified Newton (see above); the predictor of a carried increment
        let keep_tangent = params.fast_continuation
            && ((!polish && rn <= MODIFIED_CONTRACTION * previous) || (it == 0 && carry));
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
        if keep_tangent {
            if let Some(Ok((dq, dg))) = reuse.factored.as_ref().map(|f| f.solve(&r, &c)) {
                state = ff.apply_increment(&state, &dq);
                for (g, d) in gamma.iter_mut().zip(dg) {
                    *g += d;
                }
                last_exact = false;
                continue;
            }
        }
        let k = tangent(model, &ff, &state, &mo, locked, &gamma);
        let uscale = length_scale(model, &state, xscale);
        floor =
            64.0 * f64::EPSILON * uscale * k.entries.iter().map(|e| e.2.abs()).fold(0.0, f64::max);
        let cq = locked.jacobian(&ff, &state, n);
        let (dq, dg) = solve_sparse(&k, &cq, &r, &c, 6 * model.hub, reuse)
            .map_err(|e| (diagnose(model, &k, &cq, e), it))?;
        last_step = norm_inf(&dq);
        step_scale = uscale;
        last_exact = true;
        factorizations += 1;
        state = ff.apply_increment(&state, &dq);
        for (g, d) in gamma.iter_mut().zip(dg) {
            *g += d;
        }
    }
    unreachable!("the loop returns at it == max_iterations")
}

/// The length scale of the residual's round-off [m]: elastic forces see positions
/// through chords accumulated from the displacements (`State::chord`), so they
/// round at ε·max(|u|, |chord|), not at ε|x| (`xscale`: the largest |x|).
fn length_scale(model: &Model, state: &State, xscale: f64) -> f64 {
    state
        .u
        .iter()
        .map(|u| u.norm())
        .chain(model.beams.iter().map(|e| e.length))
        .fold(1e-6 * xscale, f64::max)
}

/// The exact tangent of the steady residual (hub locked): beam, inertia (every
/// body's local angular velocity R_kᵀ(R_H Ω_H) turns with its rotation increment:
/// K_w), joint, follower-load and spring terms.
fn tangent(
    model: &Model,
    ff: &FloatingFrame,
    state: &State,
    mo: &Motion,
    locked: &Constraints,
    gamma: &[f64],
) -> Triplets {
    let n = model.dof_count();
    let (_, ri, ki) = inertia::matrices(model, ff, state, mo);
    let kw = inertia::times_spin(mo, &ri);
    let mut k = beam::consistent_tangent(model, ff, state);
    k.add_scaled(&ki, 1.0);
    k.add_scaled(&kw, 1.0);
    k.add_scaled(&locked.kc(ff, state, gamma, n), 1.0);
    k.add_scaled(&load::kf(model, ff, state, n), 1.0);
    if !model.springs.is_empty() {
        let (ks, rs) = spring::matrices(model, ff, state, mo);
        k.add_scaled(&ks, 1.0);
        k.add_scaled(&inertia::times_spin(mo, &rs), 1.0);
    }
    k
}

/// Divergence of a Newton iteration whose relative residuals so far are `history`
/// and now `rel`: growth by more than [`DIVERGENCE_GROWTH`] in one step, unless the
/// step before reached a new smallest residual. That single jump is not divergence:
/// on blades with a large axial stiffness (ElastoDyn decks: EA = 10⁶·max EI ≈ 1e16
/// N) a bending correction stretches the elements at second order (a jump by
/// 10²–10⁴ in force units, ~1e-8 m in displacement), and the next step removes it.
fn diverges(history: &[f64], rel: f64) -> bool {
    let Some((&last, before)) = history.split_last() else {
        return false;
    };
    let last_was_smallest = before.iter().all(|&h| last <= h);
    rel > DIVERGENCE_GROWTH * last && !last_was_smallest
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

/// A modified-Newton step (the previous tangent kept, intermediate load steps of
/// [`stepped`] only) is taken while the last step left at most this fraction of
/// the residual (see [`newton`]).
const MODIFIED_CONTRACTION: f64 = 0.1;

/// Relative residual to which [`NewtonParams::fast_continuation`] solves the
/// intermediate load increments: well inside the next increment's region of
/// quadratic convergence.
pub const INTERMEDIATE_TOLERANCE: f64 = 1e-6;

/// Growth of the residual in one Newton step taken as divergence (see [`newton`]).
const DIVERGENCE_GROWTH: f64 = 100.0;

/// A Newton step that leaves more than this fraction of the residual no longer
/// converges quadratically: below the round-off floor, the iteration stops there.
const STALL_RATIO: f64 = 0.25;

/// A Newton step whose ∞-norm is below this fraction of the length scale (largest
/// displacement or element length) moves the state by round-off (see [`newton`]).
const STEP_ROUND_OFF: f64 = 1e-12;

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
/// Divergence is residual growth by more than 100× over two successive steps: a
/// single jump right after a new smallest residual is the second-order stretch of
/// axially stiff elements by a bending correction, removed by the next step (the
/// NREL 5-MW blade of an ElastoDyn deck at rated speed converges directly in 5
/// iterations, where the increments took 4 + 17).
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
    solve_spinning_up_with(model, params, spin_up, &mut NewtonWorkspace::default())
}

/// The sparse work of Newton solves kept by the caller between operating points of
/// models of one structure (the points of a sweep): the CSC structure of the Newton
/// matrix and the symbolic analysis of its LU, computed by the first solve and
/// reused by the next ones (a new one only for a model whose structure differs).
/// No state is shared otherwise; a solve through a workspace gives the point a
/// fresh [`solve`] gives when the kept structure is the one the model would build
/// itself (the same mesh and joints), at round-off otherwise (a structure grown
/// by another model orders the LU differently). For results independent of the
/// thread count, one workspace serves one fixed sequence of solves (a sweep curve
/// in its order), not solves whose order depends on scheduling.
#[derive(Default)]
pub struct NewtonWorkspace {
    reuse: NewtonReuse,
}

impl NewtonWorkspace {
    /// Symbolic analyses of the Newton matrix's LU computed and reused so far.
    pub fn analyses(&self) -> (usize, usize) {
        (self.reuse.lu.analysed, self.reuse.lu.reused)
    }
}

/// [`solve`] through a caller-held [`NewtonWorkspace`].
pub fn solve_with(
    model: &Model,
    params: &NewtonParams,
    workspace: &mut NewtonWorkspace,
) -> Result<OperatingPoint, OperatingPointError> {
    solve_spinning_up_with(model, params, &SpinUp::default(), workspace)
}

/// [`solve_spinning_up`] through a caller-held [`NewtonWorkspace`].
pub fn solve_spinning_up_with(
    model: &Model,
    params: &NewtonParams,
    spin_up: &SpinUp,
    workspace: &mut NewtonWorkspace,
) -> Result<OperatingPoint, OperatingPointError> {
    let reuse = std::cell::RefCell::new(std::mem::take(&mut workspace.reuse));
    let out = solve_kept(model, params, spin_up, &reuse);
    workspace.reuse = reuse.into_inner();
    // a factorization is of one model: never carried into another solve
    workspace.reuse.factored = None;
    out
}

/// [`solve_spinning_up`] with the sparse work `reuse`.
fn solve_kept(
    model: &Model,
    params: &NewtonParams,
    spin_up: &SpinUp,
    reuse: &std::cell::RefCell<NewtonReuse>,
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
    // faer's sparse LU for the sparse block: the band LU (`SymbolicReuse::banded`, its
    // numeric factorization ~6× cheaper on the NREL 5-MW blade) left the stiff-shaft
    // limit of tests/elastodyn_dofs.rs at a ~1e-6 floor (it must converge, 1.3e-5 →
    // 1.3e-9), so it is not used yet
    let setup = Setup {
        locked: &locked,
        params,
        spin_up,
        reuse,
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
            Pass {
                abort_on_growth: loaded,
                polish: true,
                carry: false,
            },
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
