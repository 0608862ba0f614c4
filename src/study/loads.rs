//! The `model.loads` table: follower or constant-direction blade loads in one of
//! three forms (per-blade components, a per-blade total along a direction, per-node
//! values), their rules, and the model-level loads they describe.

use super::blade::BladeSpec;
use super::fields::{join, serde_error, FieldError};
use crate::math::{Short, ShortList};
use crate::model::load::LoadKind;
use crate::model::rotor::BladeLoads;
use serde::{Deserialize, Serialize};
use toml::Value;

/// Blade loads. Three forms (exactly one per load): per-blade components split
/// equally over all blade nodes; a per-blade `total` along `direction`, split equally;
/// or `per_node` values [N] along `direction`, root node first. `fraction` scales all.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, Default)]
#[serde(tag = "kind", rename_all = "kebab-case", deny_unknown_fields)]
pub enum LoadSpec {
    #[default]
    None,
    /// Follower forces (turn with the blade node), blade-local components:
    /// `out_of_plane` (local z, the rotor axis at rest), `in_plane` (local y, the
    /// torque direction), `radial` (local x, along the span) [N per blade].
    Follower {
        #[serde(default)]
        out_of_plane: Option<f64>,
        #[serde(default)]
        in_plane: Option<f64>,
        #[serde(default)]
        radial: Option<f64>,
        /// Blade-local direction (span, chord, axis) of `total` / `per_node`; normalized.
        #[serde(default)]
        direction: Option<[f64; 3]>,
        /// Per-blade total [N] along `direction`.
        #[serde(default)]
        total: Option<f64>,
        /// Force [N] along `direction` at each node, root (node 0) to tip.
        #[serde(default)]
        per_node: Option<Vec<f64>>,
        #[serde(default = "one")]
        fraction: f64,
    },
    /// Constant-direction forces (fixed in the inertial frame).
    ConstantDirection {
        /// Per-blade total [N] along the rotor axis X.
        #[serde(default)]
        axial: Option<f64>,
        /// Inertial direction of `total` / `per_node` (default the rotor axis X).
        #[serde(default)]
        direction: Option<[f64; 3]>,
        #[serde(default)]
        total: Option<f64>,
        #[serde(default)]
        per_node: Option<Vec<f64>>,
        #[serde(default = "one")]
        fraction: f64,
    },
}

fn one() -> f64 {
    1.0
}

/// The fields of a `follower` table without its `kind`, as a plain struct: serde
/// reports a wrong value inside an internally tagged enum at the enum's path
/// (`loads`, the content is buffered), inside a struct at the field's own
/// (`loads.direction`).
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
#[allow(dead_code)] // read only for its errors
struct FollowerFields {
    out_of_plane: Option<f64>,
    in_plane: Option<f64>,
    radial: Option<f64>,
    direction: Option<[f64; 3]>,
    total: Option<f64>,
    per_node: Option<Vec<f64>>,
    fraction: Option<f64>,
}

/// The fields of a `constant-direction` table without its `kind` (see
/// [`FollowerFields`]).
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
#[allow(dead_code)] // read only for its errors
struct ConstantFields {
    axial: Option<f64>,
    direction: Option<[f64; 3]>,
    total: Option<f64>,
    per_node: Option<Vec<f64>>,
    fraction: Option<f64>,
}

/// The `loads` value `v` of a rotor model; an error's path is relative to the
/// model table and names the field the user wrote (`loads.direction`, not `loads`).
pub(super) fn parse_loads(v: Value) -> Result<LoadSpec, FieldError> {
    let e = match v.clone().try_into::<LoadSpec>() {
        Ok(l) => return Ok(l),
        Err(e) => e,
    };
    let at = |f: FieldError| FieldError {
        rel: join("loads", &f.rel),
        rule: f.rule,
    };
    // the tag is right but a field is not: the same fields again, with their paths
    if let Value::Table(t) = &v {
        let mut rest = t.clone();
        let kind = rest.remove("kind");
        let plain = match kind.as_ref().and_then(Value::as_str) {
            Some("follower") => Value::Table(rest).try_into::<FollowerFields>().err(),
            Some("constant-direction") => Value::Table(rest).try_into::<ConstantFields>().err(),
            _ => None,
        };
        if let Some(pe) = plain {
            let f = serde_error(&pe);
            if !f.rel.is_empty() {
                return Err(at(f));
            }
        }
    }
    Err(at(serde_error(&e)))
}

impl LoadSpec {
    pub fn label(&self) -> &'static str {
        match self {
            LoadSpec::None => "none",
            LoadSpec::Follower { .. } => "follower",
            LoadSpec::ConstantDirection { .. } => "constant-direction",
        }
    }
}

/// `d` scaled by its largest component first, so that 1e300 or 1e-320 components
/// neither overflow nor underflow in the norm.
fn unit(d: &[f64; 3]) -> [f64; 3] {
    let s = d.iter().fold(0.0_f64, |m, x| m.max(x.abs()));
    let e = [d[0] / s, d[1] / s, d[2] / s];
    let n = (e[0] * e[0] + e[1] * e[1] + e[2] * e[2]).sqrt();
    [e[0] / n, e[1] / n, e[2] / n]
}

/// Per-node forces of the `total` / `per_node` forms.
fn nodal(
    direction: [f64; 3],
    total: Option<f64>,
    per_node: &Option<Vec<f64>>,
    fraction: f64,
    nodes: usize,
) -> Vec<[f64; 3]> {
    let d = unit(&direction);
    let values: Vec<f64> = match (total, per_node) {
        (_, Some(v)) => v.iter().map(|x| x * fraction).collect(),
        (Some(t), None) => vec![t * fraction / nodes as f64; nodes],
        (None, None) => vec![0.0; nodes],
    };
    values
        .iter()
        .map(|v| [d[0] * v, d[1] * v, d[2] * v])
        .collect()
}

/// The model-level loads of a (validated) load spec, for blades with `nodes` nodes.
pub(super) fn blade_loads(l: &LoadSpec, nodes: usize) -> BladeLoads {
    match l {
        LoadSpec::None => BladeLoads::None,
        LoadSpec::Follower {
            out_of_plane,
            in_plane,
            radial,
            direction,
            total,
            per_node,
            fraction,
        } => {
            if total.is_some() || per_node.is_some() {
                BladeLoads::Nodal {
                    kind: LoadKind::Follower,
                    forces: nodal(
                        direction.unwrap_or([0.0, 0.0, 1.0]),
                        *total,
                        per_node,
                        *fraction,
                        nodes,
                    ),
                }
            } else if radial.unwrap_or(0.0) != 0.0 {
                let share = 1.0 / nodes.max(1) as f64;
                let f = [
                    radial.unwrap_or(0.0) * fraction * share,
                    in_plane.unwrap_or(0.0) * fraction * share,
                    out_of_plane.unwrap_or(0.0) * fraction * share,
                ];
                BladeLoads::Nodal {
                    kind: LoadKind::Follower,
                    forces: vec![f; nodes],
                }
            } else {
                BladeLoads::Follower {
                    out_of_plane: out_of_plane.unwrap_or(0.0) * fraction,
                    in_plane: in_plane.unwrap_or(0.0) * fraction,
                }
            }
        }
        LoadSpec::ConstantDirection {
            axial,
            direction,
            total,
            per_node,
            fraction,
        } => {
            if total.is_some() || per_node.is_some() {
                BladeLoads::Nodal {
                    kind: LoadKind::ConstantDirection,
                    forces: nodal(
                        direction.unwrap_or([1.0, 0.0, 0.0]),
                        *total,
                        per_node,
                        *fraction,
                        nodes,
                    ),
                }
            } else {
                BladeLoads::ConstantAxial {
                    axial: axial.unwrap_or(0.0) * fraction,
                }
            }
        }
    }
}

/// The per-blade load magnitudes of a (validated) load spec for blades with `nodes`
/// nodes: `(bending, axial)` [N] — the sum over the nodes of the force components
/// across the span and along it (constant-direction loads, fixed in the inertial
/// frame, are counted as bending).
pub(super) fn load_magnitudes(l: &LoadSpec, nodes: usize) -> (f64, f64) {
    let hyp = |a: f64, b: f64| (a * a + b * b).sqrt();
    match blade_loads(l, nodes) {
        BladeLoads::None => (0.0, 0.0),
        BladeLoads::Follower {
            out_of_plane,
            in_plane,
        } => (hyp(out_of_plane, in_plane), 0.0),
        BladeLoads::ConstantAxial { axial } => (axial.abs(), 0.0),
        BladeLoads::Nodal { kind, forces } => {
            let along = matches!(kind, LoadKind::Follower);
            forces.iter().fold((0.0, 0.0), |(b, a), f| {
                if along {
                    (b + hyp(f[1], f[2]), a + f[0].abs())
                } else {
                    (b + hyp(hyp(f[0], f[1]), f[2]), a)
                }
            })
        }
    }
}

pub(super) fn validate_loads(
    l: &LoadSpec,
    blade: Option<&BladeSpec>,
    speed: f64,
) -> Result<(), FieldError> {
    let err = |rel: &str, rule: String| {
        Err(FieldError {
            rel: join("loads", rel),
            rule,
        })
    };
    let (components, direction, total, per_node, fraction, follower) = match l {
        LoadSpec::None => return Ok(()),
        LoadSpec::Follower {
            out_of_plane,
            in_plane,
            radial,
            direction,
            total,
            per_node,
            fraction,
        } => (
            [*out_of_plane, *in_plane, *radial],
            direction,
            total,
            per_node,
            *fraction,
            true,
        ),
        LoadSpec::ConstantDirection {
            axial,
            direction,
            total,
            per_node,
            fraction,
        } => (
            [*axial, None, None],
            direction,
            total,
            per_node,
            *fraction,
            false,
        ),
    };
    let Some(b) = blade else {
        return err(
            "",
            "loads act on the blade nodes: they need flexible blades (`model.blade`)".into(),
        );
    };
    if !fraction.is_finite() {
        return err(
            "fraction",
            format!("must be finite, got {}", Short(fraction)),
        );
    }
    let comp = components.iter().any(|c| c.is_some());
    let forms = comp as usize + total.is_some() as usize + per_node.is_some() as usize;
    let names = if follower {
        "per-blade components (`out_of_plane`, `in_plane`, `radial`)"
    } else {
        "the per-blade `axial` total"
    };
    if forms == 0 {
        return err(
            "",
            format!("give the load as {names}, as `total` with `direction`, or as `per_node` with `direction`"),
        );
    }
    if forms > 1 {
        return err(
            "",
            format!("conflicting load forms: give only one of {names}, `total`, `per_node`"),
        );
    }
    if comp && direction.is_some() {
        return err(
            "direction",
            format!("`direction` goes with `total` or `per_node`, not with {names}"),
        );
    }
    if !comp && follower && direction.is_none() {
        return err(
            "direction",
            "required field is missing: `total` and `per_node` follower loads need a blade-local `direction` (span, chord, axis)".into(),
        );
    }
    let d = direction.unwrap_or([1.0, 0.0, 0.0]);
    let dn = d.iter().fold(0.0_f64, |m, x| m.max(x.abs()));
    if !(dn > 0.0) {
        return err(
            "direction",
            format!("direction must be a non-zero vector, got {}", ShortList(&d)),
        );
    }
    if !follower && speed != 0.0 && (d[1].abs() + d[2].abs()) > 1e-12 * dn {
        return err(
            "direction",
            format!("a constant-direction load must be along the rotor axis X = [1, 0, 0] when the rotor spins (no steady operating point otherwise), got {}", ShortList(&d)),
        );
    }
    if let Some(v) = per_node {
        let nodes = b.element_count() + 1;
        if v.len() != nodes {
            return err(
                "per_node",
                format!(
                    "needs one value per blade node, root to tip: elements + 1 = {nodes} values, got {}",
                    v.len()
                ),
            );
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn huge_and_tiny_directions_normalize() {
        assert!((unit(&[1e308, 0.0, 1e308])[0] - 0.5_f64.sqrt()).abs() < 1e-15);
        assert_eq!(unit(&[0.0, 1e-320, 0.0]), [0.0, 1.0, 0.0]);
    }

    #[test]
    fn per_node_and_total_loads_become_nodal_forces() {
        let l = LoadSpec::Follower {
            out_of_plane: None,
            in_plane: None,
            radial: None,
            direction: Some([0.0, 0.0, 2.0]),
            total: Some(30.0),
            per_node: None,
            fraction: 0.5,
        };
        let BladeLoads::Nodal { kind, forces } = blade_loads(&l, 3) else {
            panic!("nodal expected")
        };
        assert_eq!(kind, LoadKind::Follower);
        assert_eq!(forces, vec![[0.0, 0.0, 5.0]; 3]);
        // the component form keeps the paper's per-blade totals
        let paper = LoadSpec::Follower {
            out_of_plane: Some(725630.0),
            in_plane: Some(439010.0),
            radial: None,
            direction: None,
            total: None,
            per_node: None,
            fraction: 1.0,
        };
        assert_eq!(
            blade_loads(&paper, 11),
            BladeLoads::Follower {
                out_of_plane: 725630.0,
                in_plane: 439010.0
            }
        );
    }
}
