//! The `model.blade` table: a straight, uniform blade (length, elements, cross-section,
//! material) and its rules.

use super::fields::FieldError;
use crate::math::Short;
use crate::model::beam_euler::{BeamSection, Material};
use serde::{Deserialize, Serialize};

/// Cross-section of a blade.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "kebab-case", deny_unknown_fields)]
pub enum SectionSpec {
    /// Solid rectangle: `chord` [m] in the rotor plane, `thickness` [m] along the rotor axis.
    Rectangle { chord: f64, thickness: f64 },
    /// Explicit properties: EA [N], GJ [N·m²], EI_flap (out of plane) and EI_edge (in
    /// plane) [N·m²], ρA [kg/m], rotary inertias per length ρI_flap, ρI_edge [kg·m].
    Explicit {
        ea: f64,
        gj: f64,
        ei_flap: f64,
        ei_edge: f64,
        rho_a: f64,
        rho_i_flap: f64,
        rho_i_edge: f64,
    },
}

/// A blade: straight, uniform.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BladeSpec {
    /// Length from root to tip [m].
    pub length: f64,
    /// Beam elements per blade.
    pub elements: usize,
    pub section: SectionSpec,
    /// Material (used by `rectangle` sections).
    #[serde(default = "Material::steel")]
    pub material: Material,
}

pub(super) fn section_of(b: &BladeSpec) -> BeamSection {
    match &b.section {
        SectionSpec::Rectangle { chord, thickness } => {
            BeamSection::rectangle(*chord, *thickness, &b.material)
        }
        SectionSpec::Explicit {
            ea,
            gj,
            ei_flap,
            ei_edge,
            rho_a,
            rho_i_flap,
            rho_i_edge,
        } => BeamSection {
            ea: *ea,
            gj: *gj,
            ei_y: *ei_flap,
            ei_z: *ei_edge,
            rho_a: *rho_a,
            rho_iy: *rho_i_flap,
            rho_iz: *rho_i_edge,
            polar_gyration2: if *rho_a > 0.0 {
                (rho_i_flap + rho_i_edge) / rho_a
            } else {
                0.0
            },
        },
    }
}

pub(super) fn validate_blade(b: &BladeSpec) -> Result<(), FieldError> {
    let err = |rel: &str, rule: String| {
        Err(FieldError {
            rel: format!("blade.{rel}"),
            rule,
        })
    };
    if !(b.length.is_finite() && b.length > 0.0) {
        return err(
            "length",
            format!("blade length must be > 0 m, got {}", Short(b.length)),
        );
    }
    if b.elements < 1 {
        return err(
            "elements",
            format!("elements per blade must be ≥ 1, got {}", b.elements),
        );
    }
    match &b.section {
        SectionSpec::Rectangle { chord, thickness } => {
            for (name, v) in [("chord", chord), ("thickness", thickness)] {
                if !(v.is_finite() && *v > 0.0) {
                    return err(
                        &format!("section.{name}"),
                        format!("section {name} must be > 0 m, got {}", Short(*v)),
                    );
                }
            }
            let m = &b.material;
            if !(m.young.is_finite() && m.young > 0.0) {
                return err(
                    "material.young",
                    format!("Young's modulus must be > 0 Pa, got {}", Short(m.young)),
                );
            }
            if !(m.poisson > -1.0 && m.poisson < 0.5) {
                return err(
                    "material.poisson",
                    format!(
                        "Poisson's ratio ν must be in (−1, 0.5), got {}",
                        Short(m.poisson)
                    ),
                );
            }
            if !(m.density.is_finite() && m.density > 0.0) {
                return err(
                    "material.density",
                    format!("density must be > 0 kg/m³, got {}", Short(m.density)),
                );
            }
        }
        SectionSpec::Explicit {
            ea,
            gj,
            ei_flap,
            ei_edge,
            rho_a,
            rho_i_flap,
            rho_i_edge,
        } => {
            for (name, v, unit) in [
                ("ea", ea, "N"),
                ("gj", gj, "N·m²"),
                ("ei_flap", ei_flap, "N·m²"),
                ("ei_edge", ei_edge, "N·m²"),
                ("rho_a", rho_a, "kg/m"),
            ] {
                if !(v.is_finite() && *v > 0.0) {
                    return err(
                        &format!("section.{name}"),
                        format!("section property must be > 0 {unit}, got {}", Short(*v)),
                    );
                }
            }
            for (name, v) in [("rho_i_flap", rho_i_flap), ("rho_i_edge", rho_i_edge)] {
                if !(v.is_finite() && *v >= 0.0) {
                    return err(
                        &format!("section.{name}"),
                        format!("rotary inertia must be ≥ 0 kg·m, got {}", Short(*v)),
                    );
                }
            }
        }
    }
    validate_derived(b)
}

/// The section properties the model is built from (EA, GJ, EI, ρA, ρI and the polar
/// radius of gyration) must be finite and positive: inputs of extreme magnitude
/// (a chord of 1e-300 m, a density of 1e300 kg/m³) underflow or overflow in their
/// products. The error names the inputs the user wrote.
fn validate_derived(b: &BladeSpec) -> Result<(), FieldError> {
    let s = section_of(b);
    let positive = [
        ("EA", s.ea, "N"),
        ("GJ", s.gj, "N·m²"),
        ("EI_flap", s.ei_y, "N·m²"),
        ("EI_edge", s.ei_z, "N·m²"),
        ("ρA", s.rho_a, "kg/m"),
    ];
    let bad = positive
        .iter()
        .find(|(_, v, _)| !(v.is_finite() && *v > 0.0))
        .map(|(n, v, u)| (*n, *v, *u))
        .or_else(|| {
            [
                ("ρI_flap", s.rho_iy, "kg·m"),
                ("ρI_edge", s.rho_iz, "kg·m"),
                (
                    "the polar radius of gyration² (ρI_flap + ρI_edge)/ρA",
                    s.polar_gyration2,
                    "m²",
                ),
            ]
            .into_iter()
            .find(|(_, v, _)| !(v.is_finite() && *v >= 0.0))
        });
    let Some((name, value, unit)) = bad else {
        return Ok(());
    };
    let inputs = match &b.section {
        SectionSpec::Rectangle { chord, thickness } => format!(
            "chord = {} m, thickness = {} m, young = {} Pa, density = {} kg/m³",
            Short(*chord),
            Short(*thickness),
            Short(b.material.young),
            Short(b.material.density)
        ),
        SectionSpec::Explicit { .. } => "the explicit section properties".into(),
    };
    Err(FieldError {
        rel: "blade.section".into(),
        rule: format!(
            "the section properties computed from {inputs} are not finite and positive ({name} = {} {unit}): a value of extreme magnitude underflows or overflows; give physical magnitudes",
            Short(value)
        ),
    })
}
