//! The `model.joints` array: additional joints between bodies of the model
//! ([`crate::model::extra_joint`]) and their rules.

use super::fields::{finite_vec, FieldError};
use crate::model::extra_joint::{JointKind, JointSite};
use serde::{Deserialize, Serialize};

/// An additional joint (see [`crate::model::extra_joint`]).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct JointSpec {
    /// Name used in messages and the matrix map (per-blade copies get " 1", " 2", …).
    pub name: String,
    /// `hub`, `bearing`, `blade-root` or `blade-tip` (per-blade sites: every blade).
    pub body: JointSite,
    /// `ground` (default), `hub`, `bearing`, `blade-root` or `blade-tip`.
    #[serde(default)]
    pub to: JointSite,
    /// `fixed`, `spherical` or `revolute-x` (hinge along the local x axis of `body`).
    pub kind: JointKind,
    /// Joint origin in the local frame of `body` [m].
    #[serde(default)]
    pub offset: [f64; 3],
}

pub(super) fn validate_joint(
    j: &JointSpec,
    k: usize,
    rotor: bool,
    blade: bool,
) -> Result<(), FieldError> {
    let err = |rel: &str, rule: String| {
        Err(FieldError {
            rel: format!("joints[{k}].{rel}"),
            rule,
        })
    };
    if j.name.trim().is_empty() {
        return err("name", "joint name must not be empty".into());
    }
    if j.body == JointSite::Ground {
        return err(
            "body",
            "must be a body (`hub`, `bearing`, `blade-root`, `blade-tip`), not `ground`".into(),
        );
    }
    if j.body == j.to {
        return err(
            "to",
            format!("must differ from `body` (both are `{}`)", j.body.label()),
        );
    }
    for (f, s) in [("body", j.body), ("to", j.to)] {
        if s.per_blade() && !rotor {
            return err(
                f,
                format!(
                    "`{}` needs a rotor model; a rigid body has only `hub` and `ground`",
                    s.label()
                ),
            );
        }
        if matches!(s, JointSite::BladeRoot | JointSite::BladeTip) && !blade {
            return err(
                f,
                format!("`{}` needs flexible blades (`model.blade`)", s.label()),
            );
        }
    }
    if !finite_vec(&j.offset) {
        return err("offset", "offset must be finite".into());
    }
    Ok(())
}
