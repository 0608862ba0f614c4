//! Meshing a spanwise blade ([`BladeStructure`]) into Euler–Bernoulli elements and
//! lumped nodal masses.
//!
//! # The mesh
//! Independent of the stations: a number of equal elements, or the nodes' span
//! fractions ([`Mesh`]). Each element takes the *element averages* of the stations'
//! properties (linear between stations, [`BladeStructure::at`]), integrated exactly
//! over the element (station breaks inside an element included):
//!
//! ```text
//! p_e = (1/h) ∫_e p(s) ds            for EA, GJ, EI_flap, EI_edge, ρA, ρI_flap, ρI_edge, twist
//! c_e = ∫_e ρA(s) c(s) ds / ∫_e ρA(s) ds    (mass-weighted: the element's mass centre offset)
//! ```
//! so the blade's total mass and its first moment about the pitch axis are exact on
//! every mesh.
//!
//! # Lumped mass (the paper's: each end receives half of the element)
//! Each element end receives `ρA_e h/2` with the offset `c_e` and the rotary inertia
//! about the node's reference point
//!
//! ```text
//! J = T (h/2) [ diag(ρI_flap + ρI_edge, ρI_flap, ρI_edge) + ρA_e (|c_e|² I − c_e c_eᵀ) ] Tᵀ
//! ```
//! (section frame → node frame by the element twist `T = R_x(θ_e)`; the first term is
//! about the section's mass centre, the second the parallel-axis term). The nodal
//! [`MassProperties`] sum the contributions: Eq. (9) then carries `c` and `J`.
//!
//! # What the element models, and what it does not
//! * Structural twist: the element's section frame is the node frame turned by the
//!   element's twist about the span axis (`BeamElement::offset_a = offset_b =
//!   R_x(θ_e)`), so `EI_flap`/`EI_edge` act about the element's principal axes; the
//!   twist is constant over an element (a pretwisted blade is a staircase of turned
//!   elements; the bending–bending coupling of pretwist converges with refinement).
//! * Mass-centre offset: through `c` of the lumped masses (inertial coupling of
//!   bending, torsion and extension; centrifugal moments).
//! * Shear-centre and tension-centre offsets: **not modelled** — the element's
//!   elastic and shear axes are the pitch axis (the node line), so the elastic
//!   bending–torsion and extension–bending couplings of offset axes are absent.
//!   A non-zero offset is an error unless [`CentreOffsets::Neglect`] is chosen.

use super::beam_euler::BeamSection;
use super::blade_structure::{BladeStructure, Station};
use super::rigid_body::MassProperties;
use super::ModelError;
use crate::math::rot_x;
use nalgebra::{Matrix3, Vector3};

/// Node layout of a blade mesh.
#[derive(Clone, Debug, PartialEq)]
pub enum Mesh {
    /// `n` equal elements.
    Elements(usize),
    /// Node span fractions, strictly ascending from 0 (root) to 1 (tip).
    Nodes(Vec<f64>),
}

/// What to do with shear-centre and tension-centre offsets, which the
/// Euler–Bernoulli element does not model.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum CentreOffsets {
    /// A non-zero offset is an error naming the station (default).
    #[default]
    Reject,
    /// Offsets are dropped: the elastic and shear axes are the pitch axis.
    Neglect,
}

/// A blade given by its spanwise structure and a mesh.
#[derive(Clone, Debug, PartialEq)]
pub struct SpanwiseBlade {
    pub structure: BladeStructure,
    pub mesh: Mesh,
    pub centre_offsets: CentreOffsets,
}

impl SpanwiseBlade {
    /// `structure` meshed by `elements` equal elements, offsets rejected.
    pub fn new(structure: BladeStructure, elements: usize) -> Self {
        Self {
            structure,
            mesh: Mesh::Elements(elements),
            centre_offsets: CentreOffsets::Reject,
        }
    }
}

/// One element of a meshed blade.
#[derive(Clone, Debug, PartialEq)]
pub struct MeshedElement {
    /// Distance of its first node from the blade root [m], along the pitch axis.
    pub start: f64,
    /// Unstretched length L₀ [m].
    pub length: f64,
    /// Element-averaged section (principal axes of the section frame).
    pub section: BeamSection,
    /// Element-averaged structural twist θ_e [rad] about +x (span).
    pub twist: f64,
    /// Mass-centre offset c_e [m] in the section frame, `[0, edgewise y, flapwise z]`.
    pub mass_offset: Vector3<f64>,
}

impl MeshedElement {
    /// The element's section frame in the node frame, `R_x(θ_e)` (identity without
    /// twist, exactly).
    pub fn section_frame(&self) -> Matrix3<f64> {
        if self.twist == 0.0 {
            Matrix3::identity()
        } else {
            rot_x(self.twist)
        }
    }

    /// The lumped mass of one element end in the node frame (module docs).
    pub fn lumped_end_mass(&self) -> MassProperties {
        let h = 0.5 * self.length;
        let s = &self.section;
        let m = s.rho_a * h;
        let c = self.mass_offset;
        let j_cm =
            Matrix3::from_diagonal(&Vector3::new(s.rho_iy + s.rho_iz, s.rho_iy, s.rho_iz)) * h;
        let j = j_cm + parallel_axis(m, &c);
        let t = self.section_frame();
        MassProperties {
            mass: m,
            offset: t * c,
            inertia: t * j * t.transpose(),
        }
    }
}

/// `m (|c|² I − c cᵀ)` [kg·m²]: the inertia of a point mass `m` at `c` about the origin.
pub fn parallel_axis(m: f64, c: &Vector3<f64>) -> Matrix3<f64> {
    (Matrix3::identity() * c.dot(c) - c * c.transpose()) * m
}

/// Adds `add` to `to` (both about the same reference point, same frame): masses and
/// inertias add, the offset is the combined mass centre.
pub fn combine(to: &mut MassProperties, add: &MassProperties) {
    let m = to.mass + add.mass;
    if m > 0.0 {
        to.offset = (to.offset * to.mass + add.offset * add.mass) / m;
    }
    to.mass = m;
    to.inertia += add.inertia;
}

/// The node span fractions of a mesh; `field` names it in errors.
pub fn node_fractions(mesh: &Mesh, field: &str) -> Result<Vec<f64>, ModelError> {
    match mesh {
        Mesh::Elements(n) => {
            if *n == 0 {
                return Err(ModelError::Invalid {
                    field: format!("{field}.elements"),
                    rule: "elements per blade must be ≥ 1".into(),
                    value: "0".into(),
                });
            }
            Ok((0..=*n).map(|k| k as f64 / *n as f64).collect())
        }
        Mesh::Nodes(f) => {
            let bad = |rule: &str, value: String| {
                Err(ModelError::Invalid {
                    field: format!("{field}.nodes"),
                    rule: rule.into(),
                    value,
                })
            };
            if f.len() < 2 {
                return bad(
                    "a mesh needs at least two nodes (root and tip)",
                    format!("{} nodes", f.len()),
                );
            }
            if f[0] != 0.0 || f[f.len() - 1] != 1.0 {
                return bad(
                    "node span fractions must start at 0 and end at 1",
                    format!("{:?}", [f[0], f[f.len() - 1]]),
                );
            }
            if let Some(k) = (1..f.len()).find(|&k| !(f[k] > f[k - 1])) {
                return bad(
                    "node span fractions must be strictly ascending",
                    format!("nodes[{k}] = {}", f[k]),
                );
            }
            Ok(f.clone())
        }
    }
}

/// `∫_a^b` of a function linear on each station interval, given by its value at a
/// span fraction, and of the product of two such functions (exact: trapezoid and
/// Simpson on every piece). Returns `(∫f, ∫f·g)` over span fractions.
fn integrate(
    blade: &BladeStructure,
    a: f64,
    b: f64,
    f: impl Fn(&Station) -> f64,
    g: impl Fn(&Station) -> f64,
) -> (f64, f64) {
    let mut cuts = vec![a];
    cuts.extend(
        blade
            .stations
            .iter()
            .map(|s| s.span)
            .filter(|&s| s > a && s < b),
    );
    cuts.push(b);
    let (mut i1, mut i2) = (0.0, 0.0);
    for w in cuts.windows(2) {
        let (u, v) = (w[0], w[1]);
        let (su, sm, sv) = (blade.at(u), blade.at(0.5 * (u + v)), blade.at(v));
        i1 += (v - u) * 0.5 * (f(&su) + f(&sv));
        i2 += (v - u) / 6.0 * (f(&su) * g(&su) + 4.0 * f(&sm) * g(&sm) + f(&sv) * g(&sv));
    }
    (i1, i2)
}

/// Meshes a spanwise blade: the elements root to tip (module docs). `field` names
/// the blade in errors.
pub fn mesh_blade(blade: &SpanwiseBlade, field: &str) -> Result<Vec<MeshedElement>, ModelError> {
    let s = &blade.structure;
    s.validate(field)?;
    if blade.centre_offsets == CentreOffsets::Reject {
        for (k, st) in s.stations.iter().enumerate() {
            for (name, v) in [
                ("shear_centre_offset", st.shear_centre_offset),
                ("tension_centre_offset", st.tension_centre_offset),
            ] {
                if v != [0.0, 0.0] {
                    return Err(ModelError::Invalid {
                        field: format!("{field}.stations[{k}].{name}"),
                        rule: "the Euler–Bernoulli element puts its elastic and shear axes on the pitch axis and does not model this offset; set `centre_offsets = \"neglect\"` to drop it knowingly".into(),
                        value: format!("{v:?}"),
                    });
                }
            }
        }
    }
    let nodes = node_fractions(&blade.mesh, field)?;
    let len = s.length;
    let mut out = Vec::with_capacity(nodes.len() - 1);
    for w in nodes.windows(2) {
        let (a, b) = (w[0], w[1]);
        let span = b - a;
        let avg = |f: fn(&Station) -> f64| integrate(s, a, b, f, |_| 1.0).0 / span;
        let (mass, my) = integrate(s, a, b, |x| x.mass_per_length, |x| x.mass_offset[0]);
        let (_, mz) = integrate(s, a, b, |x| x.mass_per_length, |x| x.mass_offset[1]);
        let rho_a = mass / span;
        let (rho_iy, rho_iz) = (avg(|x| x.flap_inertia), avg(|x| x.edge_inertia));
        out.push(MeshedElement {
            start: a * len,
            length: span * len,
            section: BeamSection {
                ea: avg(|x| x.ea),
                gj: avg(|x| x.gj),
                ei_y: avg(|x| x.ei_flap),
                ei_z: avg(|x| x.ei_edge),
                rho_a,
                rho_iy,
                rho_iz,
                polar_gyration2: (rho_iy + rho_iz) / rho_a,
            },
            twist: avg(|x| x.twist),
            mass_offset: Vector3::new(0.0, my / mass, mz / mass),
        });
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn station(span: f64, m: f64, twist: f64, c: [f64; 2]) -> Station {
        Station {
            span,
            mass_per_length: m,
            flap_inertia: 0.1 * m,
            edge_inertia: 0.3 * m,
            ei_flap: 1e7,
            ei_edge: 2e7,
            gj: 1e6,
            ea: 1e9,
            twist,
            mass_offset: c,
            shear_centre_offset: [0.0; 2],
            tension_centre_offset: [0.0; 2],
        }
    }

    fn tapered() -> BladeStructure {
        BladeStructure {
            length: 10.0,
            stations: vec![
                station(0.0, 100.0, 0.3, [0.1, 0.0]),
                station(0.37, 60.0, 0.1, [0.05, 0.02]),
                station(1.0, 20.0, -0.1, [0.0, 0.04]),
            ],
            tip_mass: None,
        }
    }

    /// Total mass, first moments of the offsets and twist integral are exact on any
    /// mesh (closed form of the piecewise-linear data).
    #[test]
    fn element_averages_conserve_mass_and_moments() {
        let b = tapered();
        // ∫ρA: trapezoids 0.37·(100+60)/2 + 0.63·(60+20)/2 = 29.6 + 25.2 = 54.8 (× L)
        let mass_exact = 54.8 * 10.0;
        // ∫ρA·c_y: Simpson per piece (quadratic)
        let my_exact = 10.0
            * (0.37 / 6.0 * (100.0 * 0.1 + 4.0 * 80.0 * 0.075 + 60.0 * 0.05)
                + 0.63 / 6.0 * (60.0 * 0.05 + 4.0 * 40.0 * 0.025));
        for mesh in [
            Mesh::Elements(1),
            Mesh::Elements(7),
            Mesh::Nodes(vec![0.0, 0.5, 1.0]),
        ] {
            let e = mesh_blade(
                &SpanwiseBlade {
                    structure: b.clone(),
                    mesh,
                    centre_offsets: CentreOffsets::Reject,
                },
                "blade",
            )
            .unwrap();
            let mass: f64 = e.iter().map(|x| x.section.rho_a * x.length).sum();
            let my: f64 = e
                .iter()
                .map(|x| x.section.rho_a * x.length * x.mass_offset.y)
                .sum();
            assert!((mass - mass_exact).abs() < 1e-12 * mass_exact, "{mass}");
            assert!((my - my_exact).abs() < 1e-12 * my_exact, "{my} {my_exact}");
            let lumped: f64 = e.iter().map(|x| 2.0 * x.lumped_end_mass().mass).sum();
            assert!((lumped - mass_exact).abs() < 1e-12 * mass_exact);
        }
    }

    /// A uniform blade meshes to the same section as the station, and the lumped end
    /// mass equals the uniform element's.
    #[test]
    fn uniform_blade_matches_the_uniform_element() {
        let st = station(0.0, 936.0, 0.0, [0.0; 2]);
        let b = SpanwiseBlade::new(BladeStructure::uniform(6.0, st), 10);
        let e = mesh_blade(&b, "blade").unwrap();
        assert_eq!(e.len(), 10);
        for x in &e {
            assert!((x.length - 0.6).abs() < 1e-15);
            assert!((x.section.rho_a - 936.0).abs() < 1e-12);
            assert_eq!(x.mass_offset, Vector3::zeros());
        }
        let m = e[3].lumped_end_mass();
        assert!((m.mass - 936.0 * 0.3).abs() < 1e-9);
        assert!((m.inertia[(0, 0)] - 0.4 * 936.0 * 0.3).abs() < 1e-9);
    }

    /// Offset and twist: the lumped inertia about the node is the parallel-axis
    /// inertia turned into the node frame; its mass centre is the turned offset.
    #[test]
    fn offset_mass_is_turned_and_carries_its_parallel_axis_inertia() {
        let e = MeshedElement {
            start: 0.0,
            length: 2.0,
            section: BeamSection {
                ea: 1.0,
                gj: 1.0,
                ei_y: 1.0,
                ei_z: 1.0,
                rho_a: 3.0,
                rho_iy: 0.0,
                rho_iz: 0.0,
                polar_gyration2: 0.0,
            },
            twist: std::f64::consts::FRAC_PI_2,
            mass_offset: Vector3::new(0.0, 0.5, 0.0),
        };
        let m = e.lumped_end_mass();
        // twist 90°: section y → node z
        assert!((m.offset - Vector3::new(0.0, 0.0, 0.5)).norm() < 1e-15);
        // point mass 3 kg at z = 0.5: J = 3·0.25·diag(1, 1, 0)
        let want = Matrix3::from_diagonal(&Vector3::new(0.75, 0.75, 0.0));
        assert!((m.inertia - want).norm() < 1e-14, "{}", m.inertia);
    }

    #[test]
    fn bad_meshes_and_unmodelled_offsets_name_the_field() {
        let mut b = SpanwiseBlade::new(tapered(), 4);
        b.mesh = Mesh::Nodes(vec![0.0, 0.6, 0.4, 1.0]);
        let e = mesh_blade(&b, "rotor.blade").unwrap_err().to_string();
        assert!(
            e.contains("rotor.blade.nodes") && e.contains("ascending"),
            "{e}"
        );
        b.mesh = Mesh::Elements(0);
        let e = mesh_blade(&b, "rotor.blade").unwrap_err().to_string();
        assert!(e.contains("rotor.blade.elements"), "{e}");
        b.mesh = Mesh::Elements(3);
        b.structure.stations[1].tension_centre_offset = [0.01, 0.0];
        let e = mesh_blade(&b, "rotor.blade").unwrap_err().to_string();
        assert!(
            e.contains("rotor.blade.stations[1].tension_centre_offset") && e.contains("neglect"),
            "{e}"
        );
        b.centre_offsets = CentreOffsets::Neglect;
        assert_eq!(mesh_blade(&b, "rotor.blade").unwrap().len(), 3);
    }
}
