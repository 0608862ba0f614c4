//! The `model.blade` table: a straight blade, uniform (one cross-section and
//! material) or given by spanwise `stations`, meshed by a number of equal `elements`
//! or by node span fractions (`nodes`), and its rules.

use super::fields::FieldError;
use crate::math::Short;
use crate::model::beam_euler::{BeamSection, Material};
use crate::model::blade_mesh::{self, CentreOffsets, Mesh, SpanwiseBlade};
use crate::model::blade_structure::{BladeStructure, Station};
use crate::model::rotor::{Blade, BladeParams};
use crate::model::ModelError;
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

/// A blade: straight; uniform (`section`) or spanwise (`stations`), meshed by
/// `elements` equal elements or by node span fractions `nodes`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BladeSpec {
    /// Length from root to tip along the pitch axis [m].
    pub length: f64,
    /// Beam elements per blade (equal lengths); or give `nodes`.
    #[serde(default)]
    pub elements: Option<usize>,
    /// Node span fractions, strictly ascending from 0 (root) to 1 (tip); or give
    /// `elements`.
    #[serde(default)]
    pub nodes: Option<Vec<f64>>,
    /// A uniform cross-section; or give `stations`.
    #[serde(default)]
    pub section: Option<SectionSpec>,
    /// Spanwise structural properties ([`Station`], SI units, angles in rad), linear
    /// between stations; the first at span 0, the last at span 1.
    #[serde(default)]
    pub stations: Option<Vec<Station>>,
    /// Material (used by `rectangle` sections).
    #[serde(default = "Material::steel")]
    pub material: Material,
    /// `reject` (default) or `neglect` the stations' shear- and tension-centre
    /// offsets, which the Euler–Bernoulli element does not model.
    #[serde(default)]
    pub centre_offsets: CentreOffsets,
}

impl BladeSpec {
    /// Number of elements per blade (0 if neither `elements` nor `nodes` is given).
    pub fn element_count(&self) -> usize {
        match (&self.nodes, self.elements) {
            (Some(n), _) => n.len().saturating_sub(1),
            (None, Some(e)) => e,
            (None, None) => 0,
        }
    }

    /// The model's blade: uniform (the paper's exact arithmetic) when a section is
    /// meshed by equal elements, else spanwise ([`crate::model::blade_mesh`]).
    pub fn blade(&self) -> Blade {
        let mesh = match (&self.nodes, self.elements) {
            (Some(n), _) => Mesh::Nodes(n.clone()),
            (None, e) => Mesh::Elements(e.unwrap_or(0)),
        };
        match (&self.stations, &self.section, &mesh) {
            (None, Some(_), Mesh::Elements(e)) => Blade::Uniform(BladeParams {
                length: self.length,
                section: section_of(self),
                elements: *e,
            }),
            _ => Blade::Spanwise(SpanwiseBlade {
                structure: self.structure(),
                mesh,
                centre_offsets: self.centre_offsets,
            }),
        }
    }

    /// The spanwise structure: the stations, or the uniform section at both ends.
    fn structure(&self) -> BladeStructure {
        match &self.stations {
            Some(st) => BladeStructure {
                length: self.length,
                stations: st.clone(),
                tip_mass: None,
            },
            None => {
                let s = section_of(self);
                BladeStructure::uniform(
                    self.length,
                    Station {
                        span: 0.0,
                        mass_per_length: s.rho_a,
                        flap_inertia: s.rho_iy,
                        edge_inertia: s.rho_iz,
                        ei_flap: s.ei_y,
                        ei_edge: s.ei_z,
                        gj: s.gj,
                        ea: s.ea,
                        twist: 0.0,
                        mass_offset: [0.0; 2],
                        shear_centre_offset: [0.0; 2],
                        tension_centre_offset: [0.0; 2],
                    },
                )
            }
        }
    }
}

/// A model error of the blade as a study-file error: `blade.…` paths stay, the
/// value joins the rule.
fn from_model(e: ModelError) -> FieldError {
    let ModelError::Invalid { field, rule, value } = e;
    FieldError {
        rel: field,
        rule: format!("{rule}, got {value}"),
    }
}

pub(super) fn section_of(b: &BladeSpec) -> BeamSection {
    let Some(section) = &b.section else {
        // spanwise blades have no single section (never asked for one)
        return BeamSection {
            ea: 0.0,
            gj: 0.0,
            ei_y: 0.0,
            ei_z: 0.0,
            rho_a: 0.0,
            rho_iy: 0.0,
            rho_iz: 0.0,
            polar_gyration2: 0.0,
        };
    };
    match section {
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
    match (&b.nodes, b.elements) {
        (Some(_), Some(_)) => {
            return err(
                "nodes",
                "give either `elements` (equal elements) or `nodes` (span fractions), not both"
                    .into(),
            )
        }
        (None, None) => {
            return err(
                "elements",
                "required field is missing: give the number of `elements` per blade, or the node span fractions `nodes`".into(),
            )
        }
        (None, Some(e)) if e < 1 => {
            return err("elements", format!("elements per blade must be ≥ 1, got {e}"))
        }
        (Some(n), None) => {
            blade_mesh::node_fractions(&Mesh::Nodes(n.clone()), "blade").map_err(from_model)?;
        }
        _ => {}
    }
    let section = match (&b.section, &b.stations) {
        (Some(s), None) => s,
        (None, Some(_)) => {
            if let Blade::Spanwise(sb) = b.blade() {
                blade_mesh::mesh_blade(&sb, "blade").map_err(from_model)?;
            }
            return Ok(());
        }
        (Some(_), Some(_)) => {
            return err(
                "stations",
                "give either a uniform `section` or spanwise `stations`, not both".into(),
            )
        }
        (None, None) => {
            return err(
                "section",
                "required field is missing: give a uniform `section` or spanwise `stations`".into(),
            )
        }
    };
    validate_section(section, &b.material)?;
    validate_derived(b)
}

/// The rules of a uniform section (and of the material a `rectangle` uses); errors
/// relative to the model table (`blade.section.chord`, `blade.material.young`).
fn validate_section(section: &SectionSpec, m: &Material) -> Result<(), FieldError> {
    let err = |rel: &str, rule: String| {
        Err(FieldError {
            rel: format!("blade.{rel}"),
            rule,
        })
    };
    match section {
        SectionSpec::Rectangle { chord, thickness } => {
            for (name, v) in [("chord", chord), ("thickness", thickness)] {
                if !(v.is_finite() && *v > 0.0) {
                    return err(
                        &format!("section.{name}"),
                        format!("section {name} must be > 0 m, got {}", Short(*v)),
                    );
                }
            }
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
    Ok(())
}

/// Bounds of a (validated) blade's properties for plausibility estimates: the
/// largest mass per length ρA [kg/m], the smallest axial stiffness EA [N] and the
/// smallest bending stiffness EI [N·m²] along the span.
pub(super) fn property_bounds(b: &BladeSpec) -> (f64, f64, f64) {
    match &b.stations {
        Some(st) if !st.is_empty() => {
            st.iter()
                .fold((0.0_f64, f64::INFINITY, f64::INFINITY), |(m, ea, ei), s| {
                    (
                        m.max(s.mass_per_length),
                        ea.min(s.ea),
                        ei.min(s.ei_flap.min(s.ei_edge)),
                    )
                })
        }
        _ => {
            let s = section_of(b);
            (s.rho_a, s.ea, s.ei_y.min(s.ei_z))
        }
    }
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
        Some(SectionSpec::Rectangle { chord, thickness }) => format!(
            "chord = {} m, thickness = {} m, young = {} Pa, density = {} kg/m³",
            Short(*chord),
            Short(*thickness),
            Short(b.material.young),
            Short(b.material.density)
        ),
        _ => "the explicit section properties".into(),
    };
    Err(FieldError {
        rel: "blade.section".into(),
        rule: format!(
            "the section properties computed from {inputs} are not finite and positive ({name} = {} {unit}): a value of extreme magnitude underflows or overflows; give physical magnitudes",
            Short(value)
        ),
    })
}
