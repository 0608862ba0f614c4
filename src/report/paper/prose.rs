//! The explanatory sections of the paper report: method, corrections to the paper,
//! the introduction of the sweeps and the open question (prose with the computed
//! numbers of the context).

use super::perf::grid;
use crate::report::context::{OpenQuestion, ReportContext};
use crate::report::document::{Block, Section};

/// "Method in brief".
pub(super) fn method(ctx: &ReportContext) -> Section {
    let mut s = Section::new(2, "Method in brief");
    s.markdown(format!("- **Bodies and nodes** in the mixed basis (Eq. 1): translations in the inertial frame, virtual rotations in the local frame; inertial forces by Eq. (9). Rotations are velocity-level (the identity kinematic block of Eq. 12).
- **Floating frame** (Eqs. 4–8): every body other than the hub is described by its position relative to the hub, in its blade frame H_i. Forces are computed in the original basis and projected with Bᵀ frozen at the operating point.
- **Terms**, each switchable: inertial damping R_i (gyroscopic), inertial stiffness K_i, tangent stiffness of constraints K_c = ∂(C_qᵀγ)/∂q, the Przemieniecki geometric stiffness K_g (built on the unstretched element length, the paper's choice), and the material stiffness K_m of the corotational Euler–Bernoulli elements (Eqs. 2–3).
- **Operating point**: steady spin with the hub locked; Newton iteration for the quasi-static deformation; the root joint is then released and its constrained components keep their multipliers.
- **MBC** (Sec. 2.4): orthonormal collective / cyclic / differential coordinates on the structural DOFs and the multipliers. The blade coordinates are already in the rotating blade frames, so the transformation is constant: every spectrum here is that of the rotor in its rotating hub frame. The harmonics decouple and are solved separately.
- **Eigenvalues**: the free rotation mode of every table row comes from Krylov–Schur on the shift-inverted sparse pencil (A − σE)⁻¹E of Eq. (12) (σ = {}, the 2·d + extra values nearest σ, true residuals, per-value attainable accuracy from the condition number), where d is the number of rigid-body DOFs the root joint leaves free. QZ on the constraint-reduced pencil cross-checks every row (the diagnostics below each table). The free rigid body of Table 1 is too small for Krylov–Schur and uses the dense path: an orthonormal null-space basis of C_q, and the reduced state matrix to faer's dense eigensolver. The full pencil has 2(n−r) finite and m+2r infinite eigenvalues.
- **Known zeros are deflated.** Where a rigid rotation φ of the whole model about a free hub axis is an exact null vector of the linearization (‖Kφ‖/(‖K‖‖φ‖) ≤ {} and the same for C_q; true for the consistent formulation and for the paper's at rest without loads), a change of coordinates makes its amplitude cyclic, and its zero eigenvalue is removed exactly before the eigensolve. The partner (the speed mode) is then a simple eigenvalue instead of half of a Jordan pair.", ctx.shift, ctx.symmetry_tol));
    s
}

/// "Corrections to the paper and accuracy limits".
pub(super) fn corrections() -> Section {
    let mut s = Section::new(2, "Corrections to the paper and accuracy limits");
    s.markdown("- **Eq. (14) typo.** The linearized gyroscopic matrix is G = ω̃J − (Jω)~. Taken literally, the printed ω̃J − Jω̃ gives real eigenvalues and does not reproduce Table 1.
- **Zero eigenvalues are Jordan blocks** (angle and rate). Round-off ε perturbs a defective pair to about √(ε‖A‖/‖E‖). Where Krylov–Schur flags a value as Jordan-limited, that bound is the *accuracy* column of the diagnostics; elsewhere the column is the condition-number estimate. For the flexible rotor, where ‖A‖ is dominated by the stiff axial beam modes, the bound is large (see the diagnostics of Tables 4–6), and the paper formulation's computed \"zeros\" sit at or below it. The paper's small values (±0.0063, ±0.0081, ±0.0002, …) are the same kind of noise, and it says so.");
    s
}

/// The introduction of "Parameter sweeps (Figures 6–7)".
pub(super) fn sweeps_intro() -> &'static str {
    "The sweeps keep all four terms K_g, K_i, R_i, K_c, with follower loads. Each point has its own quasi-static operating point.

**Which curve is physics.** Rigid rotation about X is an exact symmetry of this rotor. A consistent linearization gives a zero free-rotation pair at every speed, provided the operating point is an equilibrium. The paper's pair is non-zero because of how the terms are split. Its zero crossing near 290 rpm exists only because K_g is built on the unstretched element length while the axial force N comes from the stretched one. That mismatch grows like ω⁴, and near 290 rpm it cancels the softening of the follower loads. The crossing is therefore an artefact of that modelling choice, not a property of the rotor. Built on the current length, K_g gives a pair that stays real up to 600 rpm. Neither is the physics: the third curve, the consistent formulation with the loads' driving torque balanced by a hub torque, keeps the pair near zero over the whole range (the largest value is in the findings below): one exact zero (the rotor angle) and the small physical speed-mode pole of the follower loads' torque growing with speed."
}

/// "The paper's open question".
/// Length: two tables and the prose that explains them.
pub(super) fn open_question(o: &OpenQuestion) -> Section {
    let mut s = Section::new(
        2,
        "The paper's open question: zero free-rotation eigenvalues with every term kept",
    );
    s.markdown("The paper concludes that K_g, K_i and K_c must be discarded to get a zero free-rotation pair. They need not be. Rigid rotation about X is an exact symmetry of the rotor, so a **consistent** linearization keeps every term and still has a zero pair at every relative equilibrium. In the consistent formulation, the beams' end forces are self-equilibrated in the current configuration, and their tangent is the exact tangent of those corotational internal forces (forward-mode automatic differentiation, no finite differences): K_g on the current length plus K_sm, the rotation of shear forces and bending moments that the textbook K_g leaves out. The rotation increments are true increments of the orientation: at a spinning reference a body's angular velocity is ω = ω₀ + δθ̇ + ω₀ × δθ, so the inertial forces, which depend on ω and ω̇, also give a stiffness (∂F/∂ω)ω̃₀ and a damping M ω̃₀; the paper's velocity-level linearization (δθ̇ = δω, Eq. 12) leaves both out. The follower-load stiffness K_f is included, and the follower cases are balanced by a hub (generator) torque equal and opposite to the loads' driving torque.");
    let rows = o
        .rows
        .iter()
        .map(|r| {
            vec![
                r.table.to_string(),
                r.omega.clone(),
                r.loads.clone(),
                format!(
                    "{}{}",
                    r.paper_formulation,
                    if r.paper_row { "" } else { "*" }
                ),
                r.consistent.clone(),
                r.accuracy.clone(),
                r.balancing.clone(),
                r.kg.clone(),
                r.ksm.clone(),
                r.ki.clone(),
                r.kc.clone(),
                r.kf.clone(),
                r.sum.clone(),
                r.symmetry.clone(),
            ]
        })
        .collect();
    let mut t = grid(
        "Every operating point of Tables 4–6 with all four terms. The stiffness columns are φᵀKφ along the rigid rotation (N·m/rad), Σ their sum including K_m; the last column is ‖Kφ‖ relative to the largest single product K_ijφ_j and to the largest named term ‖K_tφ‖ (round-off is a few ε).",
        &["Table", "ω (rad/s)", "loads", "paper formulation λ", "consistent λ", "accuracy", "unbalanced torque left (N·m)", "K_g", "K_sm", "K_i", "K_c", "K_f", "Σ", "‖Kφ‖ rel. to largest product / largest term"],
        3,
        rows,
    );
    t.notes.push("* paper-formulation values computed here, for Table 6, whose published rows include only R_i and K_g + R_i.".into());
    s.push(Block::Table(t));
    s.markdown("With three free axes at speed, the consistent values are the rotor angle's exact zero, its simple partner, the gyroscopic precession pair, and ±iΩ. That last pair is kinematic: a tilt of the spin axis, fixed in inertial space, seen from the hub frame, which turns at Ω. The paper's velocity-level rotations (δθ̇ = δω) turn it into a spurious double zero.

**The balanced follower row at speed** keeps one small real eigenvalue beside the exact zero. It is not noise: it is the speed mode Q_Ω/(H_Ω − Q_Ω̇), the last row of the table below. The balancing torque is constant, but the follower loads' torque about X grows with the rotor speed through the blade deformation. The consistent curve of Fig. 6 shows this pole at every speed.

**The pole a speed controller is tuned on.** With a hub torque Q(Ω) that depends on the rotor speed, the pair becomes 0 (the rotor angle) and the pole (dQ/dΩ)/J_total (consistent formulation, all terms, ω = π rad/s):");
    let poles = o
        .poles
        .iter()
        .map(|p| {
            vec![
                p.loads.clone(),
                p.slope.clone(),
                p.pole.clone(),
                p.closed_form.clone(),
                p.deviation.clone(),
                p.inertia_growth.clone(),
                p.lag_inertia.clone(),
                p.first_order.clone(),
                p.first_order_deviation.clone(),
                p.quasi_static.clone(),
                p.quasi_static_deviation.clone(),
            ]
        })
        .collect();
    s.push(Block::Table(grid(
        "",
        &[
            "loads",
            "dQ/dΩ (N·m·s/rad)",
            "computed pole (1/s)",
            "(dQ/dΩ)/J (1/s)",
            "deviation",
            "Ω J′/J",
            "−Q_Ω̇/J",
            "first order Q_Ω/(H_Ω − Q_Ω̇) (1/s)",
            "deviation",
            "cubic (1/s)",
            "deviation",
        ],
        1,
        poles,
    )));
    s.push(Block::Details {
        summary: "How the closed forms are computed".into(),
        blocks: vec![Block::Markdown("The rotor angle is cyclic in the consistent formulation (‖Kφ‖ at round-off), so its zero is deflated exactly and the speed mode is computed as a simple eigenvalue, by Krylov–Schur with its two-sided refinement (the dense path resolves a value this small only to ε times the scale of the stiff axial modes). The closed forms use the nonlinear model alone: quasi-static snapshots with the hub locked, each derivative a Richardson-extrapolated central difference. J = φᵀMφ is the inertia of the deformed rotor. The blades stretch and bend with speed, so the angular momentum H = J(Ω)Ω grows faster than JΩ: H_Ω = J + Ω dJ/dΩ (column Ω J′/J). While the rotor accelerates, the blades lag under the Euler forces and under the Coriolis forces of their own stretching. Follower loads turn with the lag, so their torque changes by Q_Ω̇ per unit angular acceleration, which acts as an extra inertia −Q_Ω̇ (column −Q_Ω̇/J). The first-order pole is Q_Ω/(H_Ω − Q_Ω̇). The cubic adds the next terms of the slow motion: the angular momentum of the lag rate, and the loads' torque per unit jerk Q_Ω̈. What is left is of relative order (λ/ω_blade)³. The match needs two properties of the consistent formulation. First, beam end forces that are self-equilibrated in the current configuration: the paper's simplified corotational force balances the end moments over the unstretched length, its tangent is then not symmetric along φ (φᵀK ≠ 0, a torque from the deformation), and the pole would miss the closed form. Second, the rotation kinematics above: without them the linearized deformation under a change of speed misses the nonlinear one, and the follower row misses its closed form.".into())],
    });
    s.markdown("**For a controller designer.** Keep every term, linearize consistently, and linearize about a true equilibrium (balance the driving torque). The free rotation pole is then what the torque law says, (∂Q_aero/∂Ω − ∂Q_gen/∂Ω)/J_total. J_total = dH/dΩ = J + Ω dJ/dΩ is the inertia of the rotor including the growth of its deformation with speed; with loads that turn with the blades, minus their torque per unit angular acceleration. Non-zero free-rotation eigenvalues from a linearization with a constant torque are artefacts of an inconsistent split of the terms, or of an operating point that is not an equilibrium.");
    s
}
