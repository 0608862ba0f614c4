//! The study-file fields of real rotors (spanwise blades, meshes, tip mass, hinges,
//! drivetrain, precone, pitch, locked hub): a file gives the same model as the Rust
//! API, and every bad value is refused with the field's path and the rule.

use rotorfrm::analysis::AnalysisOptions;
use rotorfrm::model::blade_mesh::{CentreOffsets, Mesh, SpanwiseBlade};
use rotorfrm::model::blade_structure::{BladeStructure, Station, TipMass};
use rotorfrm::model::drivetrain::Drivetrain;
use rotorfrm::model::hinge::{Hinge, HingeKind, HingeSpring};
use rotorfrm::model::rotor::{build_rotor, RootFreedom, RotorParams};
use rotorfrm::run::study::{parse, run};
use rotorfrm::run::PointOutputs;
use rotorfrm::study::build::build_model;

const BASE: &str = r#"
title = "real rotor"
[model]
kind = "rotor"
blades = 3
hub = { mass = 629.0 }
bearing = { mass = 2222.0 }
bearing_radius = 0.3
root = "x-axis"
speed = 2.0
precone_deg = 4.0
pitch = 0.1
tip_mass = { mass = 40.0, inertia = [0.5, 2.0, 2.5], offset = [0.1, 0.0, 0.0] }
hinge = { kind = "flap-lag", flap = { stiffness = 2.0e6, damping = 3.0e4 }, lag = { stiffness = 5.0e6 } }
drivetrain = { shaft_stiffness = 4.0e7, shaft_damping = 2.0e5, gearbox_ratio = 50.0, generator_inertia = 2.0 }
[model.blade]
length = 6.0
nodes = [0.0, 0.3, 0.7, 1.0]
stations = [
  { span = 0.0, mass_per_length = 900.0, flap_inertia = 18.0, edge_inertia = 90.0, ei_flap = 8.0e7, ei_edge = 6.0e8, gj = 1.0e8, ea = 2.5e10, twist = 0.3, mass_offset = [0.05, 0.01] },
  { span = 1.0, mass_per_length = 300.0, flap_inertia = 6.0, edge_inertia = 30.0, ei_flap = 2.7e7, ei_edge = 2.0e8, gj = 3.3e7, ea = 8.3e9, twist = -0.1, mass_offset = [0.02, 0.03] },
]
[[case]]
subcase = "a"
"#;

fn edit(from: &str, to: &str) -> String {
    assert!(BASE.contains(from), "test bug: {from:?} not in BASE");
    BASE.replacen(from, to, 1)
}

fn run_err(text: &str) -> String {
    let spec = match parse(text, "t.toml") {
        Ok(s) => s,
        Err(e) => return e.to_string(),
    };
    match run(
        spec,
        "t.toml",
        &AnalysisOptions::default(),
        PointOutputs::default(),
    ) {
        Ok(_) => panic!("ran a bad study:\n{text}"),
        Err(e) => e.to_string(),
    }
}

fn assert_names(msg: &str, field: &str, rule: &str) {
    assert!(msg.contains(field), "does not name `{field}`: {msg}");
    assert!(msg.contains(rule), "does not state `{rule}`: {msg}");
}

fn station(span: f64, m: f64, twist: f64, c: [f64; 2]) -> Station {
    Station {
        span,
        mass_per_length: m,
        flap_inertia: 0.02 * m,
        edge_inertia: 0.1 * m,
        ei_flap: 8.0e7 * m / 900.0,
        ei_edge: 6.0e8 * m / 900.0,
        gj: 1.0e8 * m / 900.0,
        ea: 2.5e10 * m / 900.0,
        twist,
        mass_offset: c,
        shear_centre_offset: [0.0; 2],
        tension_centre_offset: [0.0; 2],
    }
}

#[test]
fn the_file_builds_the_model_of_the_rust_api() {
    let spec = parse(BASE, "t.toml").unwrap();
    let from_file = build_model(&spec.case_model(0).unwrap()).unwrap();
    let mut s1 = station(1.0, 300.0, -0.1, [0.02, 0.03]);
    s1.ei_flap = 2.7e7;
    s1.ei_edge = 2.0e8;
    s1.gj = 3.3e7;
    s1.ea = 8.3e9;
    let api = build_rotor(&RotorParams {
        bearing_radius: 0.3,
        root: RootFreedom::XAxis,
        speed: 2.0,
        precone: 4f64.to_radians(),
        pitch: 0.1,
        tip_mass: Some(TipMass {
            mass: 40.0,
            inertia: [0.5, 2.0, 2.5],
            offset: [0.1, 0.0, 0.0],
        }),
        hinge: Some(Hinge {
            kind: HingeKind::FlapLag,
            flap: HingeSpring {
                stiffness: 2.0e6,
                damping: 3.0e4,
            },
            lag: HingeSpring {
                stiffness: 5.0e6,
                damping: 0.0,
            },
        }),
        drivetrain: Some(Drivetrain {
            shaft_stiffness: Some(4.0e7),
            shaft_damping: 2.0e5,
            gearbox_ratio: 50.0,
            generator_inertia: 2.0,
            brake: false,
        }),
        blade: Some(
            SpanwiseBlade {
                structure: BladeStructure {
                    length: 6.0,
                    stations: vec![station(0.0, 900.0, 0.3, [0.05, 0.01]), s1],
                    tip_mass: None,
                },
                mesh: Mesh::Nodes(vec![0.0, 0.3, 0.7, 1.0]),
                centre_offsets: CentreOffsets::Reject,
            }
            .into(),
        ),
        ..RotorParams::default()
    })
    .unwrap();
    assert_eq!(from_file.bodies.len(), api.bodies.len());
    for (a, b) in from_file.bodies.iter().zip(&api.bodies) {
        assert_eq!(a.position, b.position, "{}", a.name);
        assert_eq!(a.orientation, b.orientation, "{}", a.name);
        assert_eq!(a.mass, b.mass, "{}", a.name);
    }
    assert_eq!(from_file.springs, api.springs);
    assert_eq!(from_file.torque_body, api.torque_body);
    // and it runs
    run(
        spec,
        "t.toml",
        &AnalysisOptions::default(),
        PointOutputs::default(),
    )
    .unwrap();
}

#[test]
fn blade_mesh_and_station_errors_name_the_field() {
    assert_names(
        &run_err(&edit(
            "nodes = [0.0, 0.3, 0.7, 1.0]",
            "nodes = [0.0, 0.7, 0.3, 1.0]",
        )),
        "model.blade.nodes",
        "ascending",
    );
    assert_names(
        &run_err(&edit(
            "nodes = [0.0, 0.3, 0.7, 1.0]",
            "nodes = [0.0, 1.0]\nelements = 3",
        )),
        "model.blade.nodes",
        "not both",
    );
    assert_names(
        &run_err(&edit("nodes = [0.0, 0.3, 0.7, 1.0]", "")),
        "model.blade.elements",
        "required",
    );
    assert_names(
        &run_err(&edit("ei_edge = 2.0e8", "ei_edge = -2.0e8")),
        "model.blade.stations[1].ei_edge",
        "> 0",
    );
    assert_names(
        &run_err(&edit("span = 1.0", "span = 0.9")),
        "model.blade.stations[1].span",
        "last at span 1",
    );
    assert_names(
        &run_err(&edit(
            "length = 6.0\n",
            "length = 6.0\nsection = { kind = \"rectangle\", chord = 0.6, thickness = 0.2 }\n",
        )),
        "model.blade.stations",
        "not both",
    );
    let offset = edit(
        "twist = -0.1,",
        "twist = -0.1, tension_centre_offset = [0.01, 0.0],",
    );
    assert_names(
        &run_err(&offset),
        "model.blade.stations[1].tension_centre_offset",
        "centre_offsets = \"neglect\"",
    );
    // knowingly neglected: it runs
    let spec = parse(
        &offset.replace(
            "length = 6.0\n",
            "length = 6.0\ncentre_offsets = \"neglect\"\n",
        ),
        "t.toml",
    )
    .unwrap();
    build_model(&spec.case_model(0).unwrap()).unwrap();
    assert_names(
        &run_err(&edit(
            "flap_inertia = 6.0",
            "flap_inertia = 6.0, chord = 1.0",
        )),
        "chord",
        "unknown field",
    );
}

#[test]
fn rotor_part_errors_name_the_field() {
    for (from, to, field, rule) in [
        (
            "bearing_radius = 0.3",
            "bearing_radius = -0.3",
            "model.bearing_radius",
            "≥ 0",
        ),
        (
            "precone_deg = 4.0",
            "precone_deg = 4.0\nprecone = 0.1",
            "model.precone",
            "only one",
        ),
        (
            "precone_deg = 4.0",
            "precone_deg = 95.0",
            "model.precone_deg",
            "90°",
        ),
        (
            "pitch = 0.1",
            "pitch = 0.1\npitch_deg = 1.0",
            "model.pitch",
            "only one",
        ),
        (
            "mass = 40.0,",
            "mass = -40.0,",
            "model.tip_mass.mass",
            "≥ 0",
        ),
        (
            "inertia = [0.5, 2.0, 2.5]",
            "inertia = [0.5, -2.0, 2.5]",
            "model.tip_mass.inertia[1]",
            "≥ 0",
        ),
        (
            "kind = \"flap-lag\"",
            "kind = \"teeter\"",
            "model.hinge.kind",
            "unknown choice \"teeter\"",
        ),
        (
            "kind = \"flap-lag\"",
            "kind = \"flap\"",
            "model.hinge.lag",
            "no lag axis",
        ),
        (
            "damping = 3.0e4",
            "damping = -3.0e4",
            "model.hinge.flap.damping",
            "≥ 0",
        ),
        (
            "gearbox_ratio = 50.0",
            "gearbox_ratio = 0.0",
            "model.drivetrain.gearbox_ratio",
            "> 0",
        ),
        (
            "shaft_stiffness = 4.0e7",
            "shaft_stiffness = -4.0e7",
            "model.drivetrain.shaft_stiffness",
            "> 0",
        ),
        (
            "generator_inertia = 2.0",
            "generator_inertia = 0.0",
            "model.drivetrain.generator_inertia",
            "> 0",
        ),
        (
            "shaft_stiffness = 4.0e7, ",
            "",
            "model.drivetrain.shaft_damping",
            "rigid shaft",
        ),
        (
            "generator_inertia = 2.0",
            "generator_inertia = 2.0, gear = 1",
            "model.drivetrain.gear",
            "unknown field",
        ),
        (
            "tip_mass = { mass",
            "tip_mass = \"heavy\"\nx = { mass",
            "model.tip_mass",
            "number",
        ),
    ] {
        assert_names(&run_err(&edit(from, to)), field, rule);
    }
    // tip mass, hinge on a rigid rotor
    let rigid =
        BASE[..BASE.find("[model.blade]").unwrap()].to_string() + "[[case]]\nsubcase = \"a\"\n";
    assert_names(&run_err(&rigid), "model.tip_mass", "needs flexible blades");
    let rigid = rigid.replace(
        "tip_mass = { mass = 40.0, inertia = [0.5, 2.0, 2.5], offset = [0.1, 0.0, 0.0] }\n",
        "",
    );
    assert_names(&run_err(&rigid), "model.hinge", "needs flexible blades");
}

#[test]
fn locked_root_and_brake_run() {
    for (from, to) in [
        ("root = \"x-axis\"", "root = \"locked\""),
        (
            "generator_inertia = 2.0",
            "generator_inertia = 2.0, brake = true",
        ),
    ] {
        let spec = parse(&edit(from, to), "t.toml").unwrap();
        let r = run(
            spec,
            "t.toml",
            &AnalysisOptions::default(),
            PointOutputs::default(),
        )
        .unwrap();
        let row = &r.runs[0].1.result;
        if to.contains("locked") {
            assert!(row.free_rotation.is_empty());
        } else {
            // the braked generator: the free rotation pair is the torsion mode
            assert!(
                row.free_rotation.iter().all(|z| z.0[1].abs() > 1.0),
                "{:?}",
                row.free_rotation
            );
        }
    }
}
