//! Rotor builder: hub H at the rotating centre, N ≥ 3 bearings P_i at radius r₀ fixed
//! to the hub (joints C_i), optional flexible blades (Euler–Bernoulli elements) fixed
//! to the bearings, and the hub–ground joint C_R.
//!
//! Frames: the rotor axis is the inertial/hub X axis. Blade i sits at azimuth
//! `ψ_i = 2π i / N` (0-based i) in the rotor plane Y–Z; its frame H_i has local
//! x = span (radial `e_r = R_X(ψ_i) e_Y`), local y = in-plane chord direction
//! (`e_X × e_r`, the direction of positive rotor torque), local z = `e_X`
//! (out of plane, along the rotor axis).

use super::beam_euler::{BeamElement, BeamSection};
use super::joint::{Endpoint, Joint, JointFrame};
use super::load::{Load, LoadKind};
use super::rigid_body::{Body, BodyRole, MassProperties};
use super::{Model, ModelError};
use crate::math::{frame_from_axes, rot_x};
use nalgebra::{Matrix3, Vector3};

/// Which hub rotations the root joint C_R leaves free.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum RootFreedom {
    /// Spherical joint: all three rotations free.
    ThreeAxes,
    /// Revolute joint about the rotor axis X.
    XAxis,
}

/// External blade loads: per-blade totals split equally over all blade nodes (root
/// node included), or explicit per-node forces.
#[derive(Clone, Debug, PartialEq, Default)]
pub enum BladeLoads {
    #[default]
    None,
    /// Follower forces [N] per blade: `out_of_plane` along local z (rotor axis at rest),
    /// `in_plane` along local y (the torque direction).
    Follower { out_of_plane: f64, in_plane: f64 },
    /// Constant-direction force [N] per blade along the inertial rotor axis X.
    ConstantAxial { axial: f64 },
    /// Explicit force [N] at each blade node, root (k = 0) to tip (k = elements), the
    /// same on every blade. Follower loads: blade-local components (span, chord, axis);
    /// constant-direction loads: inertial components (X = rotor axis).
    Nodal {
        kind: LoadKind,
        forces: Vec<[f64; 3]>,
    },
}

/// A flexible blade: straight, uniform section.
#[derive(Clone, Debug, PartialEq)]
pub struct BladeParams {
    /// Blade length [m] from root (at the bearing) to tip.
    pub length: f64,
    pub section: BeamSection,
    /// Number of beam elements per blade.
    pub elements: usize,
}

/// Rotor parameters; `Default` is the paper's rigid rotor (no blades).
#[derive(Clone, Debug, PartialEq)]
pub struct RotorParams {
    /// Number of blades N (≥ 3 for the MBC transformation).
    pub blades: usize,
    /// Hub mass [kg] and principal inertias (Jxx, Jyy, Jzz) [kg·m²], hub frame.
    pub hub_mass: f64,
    pub hub_inertia: [f64; 3],
    /// Bearing mass [kg] and principal inertias in the blade frame [kg·m²].
    pub bearing_mass: f64,
    pub bearing_inertia: [f64; 3],
    /// Radius of the bearings r₀ [m] (= blade root radius).
    pub bearing_radius: f64,
    pub blade: Option<BladeParams>,
    pub root: RootFreedom,
    /// Rotor speed Ω [rad/s] about X.
    pub speed: f64,
    pub loads: BladeLoads,
}

impl Default for RotorParams {
    fn default() -> Self {
        Self {
            blades: 3,
            hub_mass: 629.0,
            hub_inertia: [0.0; 3],
            bearing_mass: 2222.0,
            bearing_inertia: [0.0; 3],
            bearing_radius: 0.2,
            blade: None,
            root: RootFreedom::XAxis,
            speed: 0.0,
            loads: BladeLoads::None,
        }
    }
}

/// The frame H_i of blade `i` of `n` (local → hub): columns span, chord, axis.
pub fn blade_frame(i: usize, n: usize) -> Matrix3<f64> {
    let psi = 2.0 * std::f64::consts::PI * i as f64 / n as f64;
    rot_x(psi) * frame_from_axes(Vector3::y(), Vector3::z(), Vector3::x())
}

fn check(field: &str, ok: bool, rule: &str, value: f64) -> Result<(), ModelError> {
    if ok {
        Ok(())
    } else {
        Err(ModelError::Invalid {
            field: field.into(),
            rule: rule.into(),
            value: format!("{value}"),
        })
    }
}

/// Builds the rotor model.
pub fn build_rotor(p: &RotorParams) -> Result<Model, ModelError> {
    check(
        "rotor.blades",
        p.blades >= 3,
        "number of blades must be ≥ 3 for the MBC transformation",
        p.blades as f64,
    )?;
    check(
        "rotor.hub.mass",
        p.hub_mass.is_finite() && p.hub_mass >= 0.0,
        "mass must be finite and ≥ 0 kg",
        p.hub_mass,
    )?;
    check(
        "rotor.bearing.mass",
        p.bearing_mass.is_finite() && p.bearing_mass >= 0.0,
        "mass must be finite and ≥ 0 kg",
        p.bearing_mass,
    )?;
    check(
        "rotor.bearing.radius",
        p.bearing_radius.is_finite() && p.bearing_radius > 0.0,
        "bearing radius must be > 0 m",
        p.bearing_radius,
    )?;
    check(
        "rotor.speed",
        p.speed.is_finite(),
        "speed must be finite",
        p.speed,
    )?;
    for (k, j) in p
        .hub_inertia
        .iter()
        .chain(p.bearing_inertia.iter())
        .enumerate()
    {
        check(
            if k < 3 {
                "rotor.hub.inertia"
            } else {
                "rotor.bearing.inertia"
            },
            j.is_finite() && *j >= 0.0,
            "principal inertias must be finite and ≥ 0 kg·m²",
            *j,
        )?;
    }
    if let Some(b) = &p.blade {
        check(
            "rotor.blade.length",
            b.length.is_finite() && b.length > 0.0,
            "blade length must be > 0 m",
            b.length,
        )?;
        check(
            "rotor.blade.elements",
            b.elements >= 1,
            "elements per blade must be ≥ 1",
            b.elements as f64,
        )?;
        let s = &b.section;
        for (name, v) in [
            ("ea", s.ea),
            ("gj", s.gj),
            ("ei_flap", s.ei_y),
            ("ei_edge", s.ei_z),
            ("rho_a", s.rho_a),
        ] {
            check(
                &format!("rotor.blade.section.{name}"),
                v.is_finite() && v > 0.0,
                "section property must be finite and > 0",
                v,
            )?;
        }
        for (name, v) in [("rho_iy", s.rho_iy), ("rho_iz", s.rho_iz)] {
            check(
                &format!("rotor.blade.section.{name}"),
                v.is_finite() && v >= 0.0,
                "rotary inertia must be finite and ≥ 0",
                v,
            )?;
        }
    }
    let n = p.blades;
    let mut bodies = vec![Body {
        name: "hub".into(),
        role: BodyRole::Hub,
        mass: MassProperties::principal(p.hub_mass, p.hub_inertia),
        position: Vector3::zeros(),
        orientation: Matrix3::identity(),
        blade: None,
    }];
    let mut joints = vec![];
    let root = match p.root {
        RootFreedom::ThreeAxes => Joint::spherical(
            "C_R",
            Endpoint::Body(0),
            Endpoint::Ground,
            JointFrame::identity(),
            JointFrame::identity(),
        ),
        RootFreedom::XAxis => Joint::revolute(
            "C_R",
            Endpoint::Body(0),
            Endpoint::Ground,
            JointFrame::identity(),
            JointFrame::identity(),
        ),
    };
    joints.push(root);
    let mut beams = vec![];
    let mut loads = vec![];
    for i in 0..n {
        let frame = blade_frame(i, n);
        let er = frame.column(0).into_owned();
        let root_pos = er * p.bearing_radius;
        let bearing = bodies.len();
        bodies.push(Body {
            name: format!("bearing {}", i + 1),
            role: BodyRole::Bearing,
            mass: MassProperties::principal(p.bearing_mass, p.bearing_inertia),
            position: root_pos,
            orientation: frame,
            blade: Some(i),
        });
        joints.push(Joint::fixed(
            &format!("C_{}", i + 1),
            Endpoint::Body(bearing),
            Endpoint::Body(0),
            JointFrame::identity(),
            JointFrame {
                offset: root_pos,
                orientation: frame,
            },
        ));
        if let Some(b) = &p.blade {
            let h = b.length / b.elements as f64;
            let first = bodies.len();
            for k in 0..=b.elements {
                bodies.push(Body {
                    name: format!("blade {} node {}", i + 1, k),
                    role: BodyRole::BeamNode,
                    mass: MassProperties::default(),
                    position: root_pos + er * (h * k as f64),
                    orientation: frame,
                    blade: Some(i),
                });
            }
            for k in 0..b.elements {
                let e = BeamElement {
                    a: first + k,
                    b: first + k + 1,
                    section: b.section,
                    length: h,
                    offset_a: Matrix3::identity(),
                    offset_b: Matrix3::identity(),
                    force: crate::model::beam_euler::BeamForce::Paper,
                };
                for (node, off) in [(e.a, e.offset_a), (e.b, e.offset_b)] {
                    let m = e.lumped_end_mass(&off);
                    let body = &mut bodies[node];
                    body.mass.mass += m.mass;
                    body.mass.inertia += m.inertia;
                }
                beams.push(e);
            }
            joints.push(Joint::fixed(
                &format!("blade {} root", i + 1),
                Endpoint::Body(first),
                Endpoint::Body(bearing),
                JointFrame::identity(),
                JointFrame::identity(),
            ));
            let nodes = b.elements + 1;
            let share = 1.0 / nodes as f64;
            if let BladeLoads::Nodal { forces, .. } = &p.loads {
                if forces.len() != nodes {
                    return Err(ModelError::Invalid {
                        field: "rotor.loads.per_node".into(),
                        rule: format!("needs one force per blade node (elements + 1 = {nodes})"),
                        value: format!("{} values", forces.len()),
                    });
                }
                if let Some(v) = forces.iter().flatten().find(|v| !v.is_finite()) {
                    return Err(ModelError::Invalid {
                        field: "rotor.loads.per_node".into(),
                        rule: "node forces must be finite".into(),
                        value: format!("{v}"),
                    });
                }
            }
            for k in 0..nodes {
                match &p.loads {
                    BladeLoads::None => {}
                    BladeLoads::Follower {
                        out_of_plane,
                        in_plane,
                    } => loads.push(Load {
                        body: first + k,
                        kind: LoadKind::Follower,
                        force: Vector3::new(0.0, in_plane * share, out_of_plane * share),
                        torque: Vector3::zeros(),
                    }),
                    BladeLoads::Nodal { kind, forces } => loads.push(Load {
                        body: first + k,
                        kind: *kind,
                        force: Vector3::from(forces[k]),
                        torque: Vector3::zeros(),
                    }),
                    BladeLoads::ConstantAxial { axial } => loads.push(Load {
                        body: first + k,
                        kind: LoadKind::ConstantDirection,
                        force: Vector3::new(axial * share, 0.0, 0.0),
                        torque: Vector3::zeros(),
                    }),
                }
            }
        }
    }
    let model = Model {
        bodies,
        beams,
        joints,
        loads,
        hub: 0,
        spin: Vector3::new(p.speed, 0.0, 0.0),
        root_joint: Some(0),
        blade_count: n,
        gravity: Vector3::zeros(),
        hub_torque: super::HubTorque::default(),
    };
    model.validate()?;
    Ok(model)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn paper_rigid_rotor_lumps_to_the_verified_inertia() {
        let m = build_rotor(&RotorParams::default()).unwrap();
        let mut j = Matrix3::zeros();
        let mut mass = 0.0;
        for b in &m.bodies {
            let r = crate::math::skew(&b.position);
            j += -(r * r) * b.mass.mass;
            mass += b.mass.mass;
        }
        assert!((mass - 7295.0).abs() < 1e-9);
        assert!((j[(0, 0)] - 266.64).abs() < 1e-9);
        assert!((j[(1, 1)] - 133.32).abs() < 1e-9 && (j[(2, 2)] - 133.32).abs() < 1e-9);
        assert!(j[(1, 2)].abs() < 1e-9);
    }

    #[test]
    fn blade_frames_are_right_handed_and_equally_spaced() {
        for n in 3..7 {
            for i in 0..n {
                let f = blade_frame(i, n);
                assert!((f.determinant() - 1.0).abs() < 1e-14);
                assert!((f.column(2) - Vector3::x()).norm() < 1e-14);
            }
        }
    }

    #[test]
    fn bad_blade_count_names_the_field() {
        let e = build_rotor(&RotorParams {
            blades: 2,
            ..RotorParams::default()
        })
        .unwrap_err();
        assert!(e.to_string().contains("rotor.blades"), "{e}");
    }
}
