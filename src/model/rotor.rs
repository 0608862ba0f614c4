//! Rotor builder: hub H at the rotating centre, N ≥ 3 bearings (N ≥ 1 with the hub locked) P_i at radius r₀ fixed
//! to the hub (joints C_i), optional flexible blades (Euler–Bernoulli elements) fixed
//! or hinged ([`Hinge`]) to the bearings, an optional drivetrain ([`Drivetrain`]),
//! and the hub–ground joint C_R.
//!
//! Frames: the rotor axis is the inertial/hub X axis. Blade i sits at azimuth
//! `ψ_i = 2π i / N` (0-based i) in the rotor plane Y–Z; its frame H_i has local
//! x = span (radial `e_r = R_X(ψ_i) e_Y`), local y = in-plane chord direction
//! (`e_X × e_r`, the direction of positive rotor torque), local z = `e_X`
//! (out of plane, along the rotor axis).
//!
//! Precone β turns the blade (bearing, pitch axis, nodes) about H_i's y axis so that
//! the span leans towards +X: span `cos β e_r + sin β e_X` (the *coned* frame
//! `H_i R_y(−β)`). Blade pitch θ_p turns the blade nodes (and so every section, its
//! tip mass and its loads' local components) about the coned span axis: node frame
//! `H_i R_y(−β) R_x(θ_p)`. The bearing and the hinge axes are coned, not pitched. The
//! root sits at r₀ along the coned span axis (ElastoDyn's HubRad convention); r₀ = 0
//! puts the blade roots on the rotor axis.
//!
//! Mass model: lumped (the paper's, and the only one implemented): each element end
//! receives half the element's mass and rotary inertia ([`blade_mesh`]).

use super::beam_euler::{BeamElement, BeamForce, BeamSection};
use super::blade_mesh::{self, MeshedElement, SpanwiseBlade};
use super::blade_structure::TipMass;
use super::drivetrain::Drivetrain;
use super::hinge::Hinge;
use super::joint::{Endpoint, Joint, JointFrame};
use super::load::{Load, LoadKind};
use super::rigid_body::{Body, BodyRole, MassProperties};
use super::spring_damper::SpringDamper;
use super::{Model, ModelError};
use crate::math::{frame_from_axes, rot_x};
use nalgebra::{Matrix3, Vector3};

/// Which hub motions the root joint C_R leaves free.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum RootFreedom {
    /// Spherical joint: all three rotations free.
    ThreeAxes,
    /// Revolute joint about the rotor axis X.
    XAxis,
    /// Fixed joint: the hub turns at the prescribed speed and nothing else (the
    /// clamped-blade spectrum, each blade mode N-fold); no free rotation mode.
    Locked,
}

impl RootFreedom {
    /// The study-file spelling.
    pub fn label(&self) -> &'static str {
        match self {
            RootFreedom::ThreeAxes => "three-axes",
            RootFreedom::XAxis => "x-axis",
            RootFreedom::Locked => "locked",
        }
    }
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

/// A flexible blade: uniform, or given by spanwise stations and a mesh.
#[derive(Clone, Debug, PartialEq)]
pub enum Blade {
    Uniform(BladeParams),
    Spanwise(SpanwiseBlade),
}

impl From<BladeParams> for Blade {
    fn from(b: BladeParams) -> Self {
        Blade::Uniform(b)
    }
}

impl From<SpanwiseBlade> for Blade {
    fn from(b: SpanwiseBlade) -> Self {
        Blade::Spanwise(b)
    }
}

/// Rotor parameters; `Default` is the paper's rigid rotor (no blades).
#[derive(Clone, Debug, PartialEq)]
pub struct RotorParams {
    /// Number of blades N (≥ 3 for the MBC transformation; ≥ 1 with
    /// [`RootFreedom::Locked`], where the blades are decoupled: N = 1 is one clamped blade).
    pub blades: usize,
    /// Hub mass [kg] and principal inertias (Jxx, Jyy, Jzz) [kg·m²], hub frame.
    pub hub_mass: f64,
    pub hub_inertia: [f64; 3],
    /// Bearing mass [kg] and principal inertias in the (coned) bearing frame [kg·m²].
    pub bearing_mass: f64,
    pub bearing_inertia: [f64; 3],
    /// Radius of the bearings r₀ [m] (= blade root radius, hinge offset), ≥ 0.
    pub bearing_radius: f64,
    pub blade: Option<Blade>,
    pub root: RootFreedom,
    /// Rotor speed Ω [rad/s] about X.
    pub speed: f64,
    pub loads: BladeLoads,
    /// Precone β [rad] (span towards +X), |β| < π/2.
    pub precone: f64,
    /// Blade pitch θ_p [rad] about the coned span axis.
    pub pitch: f64,
    /// A tip mass on every blade (in addition to none in the blade structure).
    pub tip_mass: Option<TipMass>,
    /// Blade-root hinge (articulated rotor); `None`: blades fixed to their bearings.
    pub hinge: Option<Hinge>,
    pub drivetrain: Option<Drivetrain>,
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
            precone: 0.0,
            pitch: 0.0,
            tip_mass: None,
            hinge: None,
            drivetrain: None,
        }
    }
}

/// The frame H_i of blade `i` of `n` (local → hub): columns span, chord, axis.
pub fn blade_frame(i: usize, n: usize) -> Matrix3<f64> {
    let psi = 2.0 * std::f64::consts::PI * i as f64 / n as f64;
    rot_x(psi) * frame_from_axes(Vector3::y(), Vector3::z(), Vector3::x())
}

/// Rotation about the local y axis by `a` [rad].
fn rot_y(a: f64) -> Matrix3<f64> {
    let (s, c) = a.sin_cos();
    Matrix3::new(c, 0.0, s, 0.0, 1.0, 0.0, -s, 0.0, c)
}

/// `a · b`, exactly `a` when `b` is the identity (no rounding for the paper's cases).
fn turned(a: &Matrix3<f64>, b: Option<Matrix3<f64>>) -> Matrix3<f64> {
    match b {
        Some(b) => a * b,
        None => *a,
    }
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

/// Checks the parameters of `p`; each message names the field.
fn validate(p: &RotorParams) -> Result<(), ModelError> {
    validate_scalars(p)?;
    if let Some(Blade::Uniform(b)) = &p.blade {
        validate_uniform(b)?;
    }
    validate_parts(p)
}

/// The rotor's scalar parameters.
fn validate_scalars(p: &RotorParams) -> Result<(), ModelError> {
    // a locked hub decouples the blades (each clamped in the turning hub frame): N ≥ 1
    let (least, rule) = match p.root {
        RootFreedom::Locked => (1, "number of blades must be ≥ 1"),
        _ => (3, "number of blades must be ≥ 3 for the MBC transformation (a 2-bladed rotor with a free hub is periodic and needs a Floquet analysis, which this crate does not do; with `root = \"locked\"` any N ≥ 1 is allowed)"),
    };
    check("rotor.blades", p.blades >= least, rule, p.blades as f64)?;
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
        p.bearing_radius.is_finite() && p.bearing_radius >= 0.0,
        "bearing radius must be finite and ≥ 0 m",
        p.bearing_radius,
    )?;
    check(
        "rotor.speed",
        p.speed.is_finite(),
        "speed must be finite",
        p.speed,
    )?;
    check(
        "rotor.precone",
        p.precone.is_finite() && p.precone.abs() < 0.5 * std::f64::consts::PI,
        "precone must be finite and below 90° in magnitude",
        p.precone,
    )?;
    check(
        "rotor.pitch",
        p.pitch.is_finite(),
        "pitch must be finite",
        p.pitch,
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
    Ok(())
}

/// A uniform blade's length, element count and section.
fn validate_uniform(b: &BladeParams) -> Result<(), ModelError> {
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
    Ok(())
}

/// The tip mass, hinge and drivetrain.
fn validate_parts(p: &RotorParams) -> Result<(), ModelError> {
    let no_blade = |field: &str, what: &str| -> Result<(), ModelError> {
        check(
            field,
            p.blade.is_some(),
            &format!("{what} needs flexible blades (`rotor.blade`)"),
            f64::NAN,
        )
    };
    if p.hinge.is_some() {
        no_blade("rotor.hinge", "a blade-root hinge")?;
    }
    if let Some(t) = &p.tip_mass {
        no_blade("rotor.tip_mass", "a tip mass")?;
        if let Some(Blade::Spanwise(b)) = &p.blade {
            if b.structure.tip_mass.is_some() {
                return Err(ModelError::Invalid {
                    field: "rotor.tip_mass".into(),
                    rule: "the blade structure already has a tip mass (`rotor.blade.tip_mass`); give it once".into(),
                    value: format!("{t:?}"),
                });
            }
        }
    }
    if let Some(h) = &p.hinge {
        for (name, s) in [("flap", h.flap), ("lag", h.lag)] {
            check(
                &format!("rotor.hinge.{name}.stiffness"),
                s.stiffness.is_finite() && s.stiffness >= 0.0,
                "must be finite and ≥ 0 N·m/rad",
                s.stiffness,
            )?;
            check(
                &format!("rotor.hinge.{name}.damping"),
                s.damping.is_finite() && s.damping >= 0.0,
                "must be finite and ≥ 0 N·m·s/rad",
                s.damping,
            )?;
        }
    }
    if let Some(d) = &p.drivetrain {
        d.validate("rotor.drivetrain")?;
    }
    Ok(())
}

/// The elements of one blade, root to tip, and its tip mass.
fn blade_elements(blade: &Blade) -> Result<(Vec<MeshedElement>, Option<TipMass>), ModelError> {
    match blade {
        // the uniform blade keeps the exact arithmetic of the paper's model
        Blade::Uniform(b) => {
            let h = b.length / b.elements as f64;
            let elements = (0..b.elements)
                .map(|k| MeshedElement {
                    start: h * k as f64,
                    length: h,
                    section: b.section,
                    twist: 0.0,
                    mass_offset: Vector3::zeros(),
                })
                .collect();
            Ok((elements, None))
        }
        Blade::Spanwise(s) => Ok((
            blade_mesh::mesh_blade(s, "rotor.blade")?,
            s.structure.tip_mass,
        )),
    }
}

/// A tip mass as the nodal mass properties of the tip node (node frame).
fn tip_mass_properties(t: &TipMass, field: &str) -> Result<MassProperties, ModelError> {
    if !(t.mass.is_finite() && t.mass >= 0.0)
        || t.inertia.iter().any(|v| !(v.is_finite() && *v >= 0.0))
        || t.offset.iter().any(|v| !v.is_finite())
    {
        return Err(ModelError::Invalid {
            field: field.into(),
            rule: "tip mass and inertias must be finite and ≥ 0, offsets finite".into(),
            value: format!("{t:?}"),
        });
    }
    let c = Vector3::from(t.offset);
    Ok(MassProperties {
        mass: t.mass,
        offset: c,
        inertia: Matrix3::from_diagonal(&Vector3::from(t.inertia))
            + blade_mesh::parallel_axis(t.mass, &c),
    })
}

/// The parts of a model under construction.
#[derive(Default)]
struct Parts {
    bodies: Vec<Body>,
    beams: Vec<BeamElement>,
    joints: Vec<Joint>,
    loads: Vec<Load>,
    springs: Vec<SpringDamper>,
}

/// The frames of blade `i`: coned (bearing, hinge axes) and pitched (nodes), and the
/// pitch's inverse that the root node's joint frames undo.
struct BladeFrames {
    coned: Matrix3<f64>,
    nodes: Matrix3<f64>,
    unpitch: Option<Matrix3<f64>>,
}

impl BladeFrames {
    fn new(p: &RotorParams, i: usize) -> Self {
        let cone = (p.precone != 0.0).then(|| rot_y(-p.precone));
        let pitch = (p.pitch != 0.0).then(|| rot_x(p.pitch));
        let coned = turned(&blade_frame(i, p.blades), cone);
        Self {
            coned,
            nodes: turned(&coned, pitch),
            unpitch: pitch.map(|r| r.transpose()),
        }
    }
    /// A frame given in the bearing frame, expressed in the (pitched) node frame.
    fn on_node(&self, f: Matrix3<f64>) -> Matrix3<f64> {
        match self.unpitch {
            Some(t) => t * f,
            None => f,
        }
    }
}

/// Builds the rotor model.
pub fn build_rotor(p: &RotorParams) -> Result<Model, ModelError> {
    validate(p)?;
    let mut parts = Parts {
        bodies: vec![hub_body(p)],
        joints: vec![root_joint(p)],
        ..Parts::default()
    };
    let blade = match &p.blade {
        Some(b) => Some(blade_elements(b)?),
        None => None,
    };
    let tip = match (&blade, &p.tip_mass) {
        (Some((_, Some(t))), _) => Some(tip_mass_properties(t, "rotor.blade.tip_mass")?),
        (_, Some(t)) => Some(tip_mass_properties(t, "rotor.tip_mass")?),
        _ => None,
    };
    for i in 0..p.blades {
        let frames = BladeFrames::new(p, i);
        let bearing = add_bearing(p, i, &frames, &mut parts);
        if let Some((elements, _)) = &blade {
            let first = add_blade(p, i, &frames, elements, tip.as_ref(), &mut parts);
            add_root_joint(p, i, &frames, (first, bearing), &mut parts);
            push_loads(&p.loads, first, elements.len() + 1, &mut parts.loads)?;
        }
    }
    let torque_body = add_drivetrain(p, &mut parts);
    let model = Model {
        bodies: parts.bodies,
        beams: parts.beams,
        joints: parts.joints,
        loads: parts.loads,
        springs: parts.springs,
        hub: 0,
        spin: Vector3::new(p.speed, 0.0, 0.0),
        root_joint: Some(0),
        blade_count: p.blades,
        gravity: Vector3::zeros(),
        hub_torque: super::HubTorque::default(),
        torque_body,
    };
    model.validate()?;
    Ok(model)
}

/// The hub body (a rigid drivetrain's generator inertia added about X).
fn hub_body(p: &RotorParams) -> Body {
    let mut j = p.hub_inertia;
    if let Some(d) = p
        .drivetrain
        .as_ref()
        .filter(|d| d.shaft_stiffness.is_none())
    {
        j[0] += d.reflected_inertia();
    }
    Body {
        name: "hub".into(),
        role: BodyRole::Hub,
        mass: MassProperties::principal(p.hub_mass, j),
        position: Vector3::zeros(),
        orientation: Matrix3::identity(),
        blade: None,
    }
}

/// The root joint C_R (a braked rigid drivetrain locks it).
fn root_joint(p: &RotorParams) -> Joint {
    let braked_rigid = matches!(&p.drivetrain, Some(d) if d.brake && d.shaft_stiffness.is_none());
    let freedom = if braked_rigid {
        RootFreedom::Locked
    } else {
        p.root
    };
    let make = match freedom {
        RootFreedom::ThreeAxes => Joint::spherical,
        RootFreedom::XAxis => Joint::revolute,
        RootFreedom::Locked => Joint::fixed,
    };
    make(
        "C_R",
        Endpoint::Body(0),
        Endpoint::Ground,
        JointFrame::identity(),
        JointFrame::identity(),
    )
}

/// Bearing i at the root radius on the coned span axis, fixed to the hub (C_i);
/// returns its body index.
fn add_bearing(p: &RotorParams, i: usize, f: &BladeFrames, parts: &mut Parts) -> usize {
    let root_pos = f.coned.column(0) * p.bearing_radius;
    let bearing = parts.bodies.len();
    parts.bodies.push(Body {
        name: format!("bearing {}", i + 1),
        role: BodyRole::Bearing,
        mass: MassProperties::principal(p.bearing_mass, p.bearing_inertia),
        position: root_pos,
        orientation: f.coned,
        blade: Some(i),
    });
    parts.joints.push(Joint::fixed(
        &format!("C_{}", i + 1),
        Endpoint::Body(bearing),
        Endpoint::Body(0),
        JointFrame::identity(),
        JointFrame {
            offset: root_pos,
            orientation: f.coned,
        },
    ));
    bearing
}

/// The nodes, elements and lumped masses of blade i; returns its root node's index.
fn add_blade(
    p: &RotorParams,
    i: usize,
    f: &BladeFrames,
    elements: &[MeshedElement],
    tip: Option<&MassProperties>,
    parts: &mut Parts,
) -> usize {
    let er = f.coned.column(0).into_owned();
    let root_pos = er * p.bearing_radius;
    let first = parts.bodies.len();
    let mut distance: Vec<f64> = elements.iter().map(|e| e.start).collect();
    let uniform = match &p.blade {
        Some(Blade::Uniform(b)) => Some(b),
        _ => None,
    };
    distance.push(match (uniform, &p.blade) {
        // node k at h·k exactly as the paper's model
        (Some(b), _) => b.length / b.elements as f64 * b.elements as f64,
        (None, Some(Blade::Spanwise(s))) => s.structure.length,
        _ => unreachable!("elements come from a blade"),
    });
    for (k, d) in distance.iter().enumerate() {
        parts.bodies.push(Body {
            name: format!("blade {} node {}", i + 1, k),
            role: BodyRole::BeamNode,
            mass: MassProperties::default(),
            position: root_pos + er * *d,
            orientation: f.nodes,
            blade: Some(i),
        });
    }
    for (k, me) in elements.iter().enumerate() {
        let frame = me.section_frame();
        let e = BeamElement {
            a: first + k,
            b: first + k + 1,
            section: me.section,
            length: me.length,
            offset_a: frame,
            offset_b: frame,
            force: BeamForce::Paper,
        };
        let end = match uniform {
            Some(_) => e.lumped_end_mass(&frame),
            None => me.lumped_end_mass(),
        };
        for node in [e.a, e.b] {
            blade_mesh::combine(&mut parts.bodies[node].mass, &end);
        }
        parts.beams.push(e);
    }
    if let Some(t) = tip {
        blade_mesh::combine(&mut parts.bodies[first + elements.len()].mass, t);
    }
    first
}

/// The joint of blade i's root node to its bearing — fixed, or the hinge with its
/// springs and dampers.
fn add_root_joint(
    p: &RotorParams,
    i: usize,
    f: &BladeFrames,
    (root, bearing): (usize, usize),
    parts: &mut Parts,
) {
    let (hinge_frame, mask) = match &p.hinge {
        Some(h) => h.joint_frame(),
        None => (Matrix3::identity(), super::joint::DofMask::FIXED),
    };
    parts.joints.push(Joint {
        name: match &p.hinge {
            Some(_) => format!("blade {} hinge", i + 1),
            None => format!("blade {} root", i + 1),
        },
        a: Endpoint::Body(root),
        b: Endpoint::Body(bearing),
        frame_a: JointFrame {
            offset: Vector3::zeros(),
            orientation: f.on_node(hinge_frame),
        },
        frame_b: JointFrame {
            offset: Vector3::zeros(),
            orientation: hinge_frame,
        },
        mask,
    });
    let Some(h) = &p.hinge else { return };
    for (frame, s, label) in h.springs() {
        // the Hooke joint's lag axis is on the blade: measure about it
        let lag_on_blade = label == "lag" && h.kind == super::hinge::HingeKind::FlapLag;
        let (a, b, fa, fb) = if lag_on_blade {
            (bearing, root, frame, f.on_node(frame))
        } else {
            (root, bearing, f.on_node(frame), frame)
        };
        parts.springs.push(SpringDamper {
            name: format!("blade {} {label} hinge spring", i + 1),
            a,
            b: Endpoint::Body(b),
            frame_a: fa,
            frame_b: fb,
            stiffness: s.stiffness,
            damping: s.damping,
            rest_angle: 0.0,
        });
    }
}

/// The generator, its bearing and the low-speed shaft of a drivetrain with a
/// flexible shaft; returns the generator (the torque law's body).
fn add_drivetrain(p: &RotorParams, parts: &mut Parts) -> Option<usize> {
    let d = p.drivetrain.as_ref()?;
    let k = d.shaft_stiffness?;
    let g = parts.bodies.len();
    parts.bodies.push(Body {
        name: "generator".into(),
        role: BodyRole::Rigid,
        mass: MassProperties::principal(0.0, [d.reflected_inertia(), 0.0, 0.0]),
        position: Vector3::zeros(),
        orientation: Matrix3::identity(),
        blade: None,
    });
    let make = if d.brake {
        Joint::fixed
    } else {
        Joint::revolute
    };
    parts.joints.push(make(
        "generator bearing",
        Endpoint::Body(g),
        Endpoint::Ground,
        JointFrame::identity(),
        JointFrame::identity(),
    ));
    parts.springs.push(SpringDamper {
        name: "low-speed shaft".into(),
        a: 0,
        b: Endpoint::Body(g),
        frame_a: Matrix3::identity(),
        frame_b: Matrix3::identity(),
        stiffness: k,
        damping: d.shaft_damping,
        rest_angle: 0.0,
    });
    Some(g)
}

/// The external loads of one blade whose `nodes` nodes start at body `first`.
fn push_loads(
    blade_loads: &BladeLoads,
    first: usize,
    nodes: usize,
    loads: &mut Vec<Load>,
) -> Result<(), ModelError> {
    let share = 1.0 / nodes as f64;
    if let BladeLoads::Nodal { forces, .. } = blade_loads {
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
        match blade_loads {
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
    Ok(())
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
        // with the hub locked the blades are decoupled: one blade is allowed, none not
        for (blades, root, ok) in [
            (2, RootFreedom::XAxis, false),
            (1, RootFreedom::Locked, true),
            (2, RootFreedom::Locked, true),
            (0, RootFreedom::Locked, false),
        ] {
            let p = RotorParams::default();
            let r = build_rotor(&RotorParams { blades, root, ..p });
            assert_eq!(r.is_ok(), ok, "{blades} blades, {root:?}: {r:?}");
            if let Err(e) = r {
                assert!(e.to_string().contains("rotor.blades"), "{e}");
            }
        }
    }
}
