//! The nonlinear equations of motion, one file per physical part: each part's force
//! projected into floating-frame coordinates and the exact derivatives of that force
//! (the named tangent terms). Both the operating point (Newton on the residual) and
//! the linearization (the named terms at the operating point) sit on this layer.
//!
//! | part | force | tangent terms |
//! |---|---|---|
//! | inertia (Eq. 9) | [`inertia::force`] | M, R_i, K_i ([`inertia::matrices`]); rotation kinematics K_w, R_w |
//! | beams (Eq. 3) | [`beam::force`] | K_m, K_g ([`beam::matrices`]); exact tangent ([`beam::consistent_tangent`]) |
//! | loads | [`load::force`] | K_f ([`load::kf`]) |
//! | joints | [`constraint::Constraints::force`] | K_c, C_q ([`constraint::Constraints::kc`], [`constraint::Constraints::jacobian`]) |
//! | spring–dampers | [`spring::force`] | K_s, R_s ([`spring::matrices`]) |
//!
//! [`residual::residual`] sums the parts.
pub mod beam;
pub mod constraint;
pub mod inertia;
pub mod load;
pub mod residual;
pub mod spring;
