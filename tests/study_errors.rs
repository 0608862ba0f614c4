//! Bad study input gets a clear error, never a panic: one test per rule of the
//! study schema (issue 7). Each test asserts that the input is rejected and that the
//! message names the field path and the rule.
//!
//! Sketch: a small three-bladed flexible rotor (2 elements per blade) written as a
//! study file, with one field broken per test; parse errors come from
//! `StudySpec::parse`, pipeline errors (redundant joints, Newton) from running it.

use rotorfrm::analysis::AnalysisOptions;
use rotorfrm::run::study::{parse, run, StudyRunError};
use rotorfrm::run::PointOutputs;
use rotorfrm::study::description::StudySpec;

const BASE: &str = r#"
title = "error test rotor"

[model]
kind = "rotor"
blades = 3
hub = { mass = 629.0 }
bearing = { mass = 2222.0 }
bearing_radius = 0.2
root = "x-axis"
speed = 0.0

[model.blade]
length = 6.0
elements = 2
section = { kind = "rectangle", chord = 0.6, thickness = 0.2 }
material = { young = 2.1e11, poisson = 0.3, density = 7800.0 }

[[case]]
subcase = "rest"

[[case]]
subcase = "spinning"
model = { speed = 3.0 }

[[case]]
subcase = "third"
model = { speed = 1.0 }
"#;

/// `BASE` with `from` replaced by `to` (which must occur).
fn edit(from: &str, to: &str) -> String {
    assert!(BASE.contains(from), "test bug: {from:?} not in BASE");
    BASE.replacen(from, to, 1)
}

/// The parse error message of `text` (which must fail).
fn parse_err(text: &str) -> String {
    match StudySpec::parse(text, "test.toml") {
        Ok(_) => panic!("accepted a bad study:\n{text}"),
        Err(e) => e.to_string(),
    }
}

/// The error of parsing and running `text` (which must fail somewhere).
fn run_err(text: &str) -> String {
    let spec = match parse(text, "test.toml") {
        Ok(s) => s,
        Err(e) => return e.to_string(),
    };
    match run(
        spec,
        "test.toml",
        &AnalysisOptions::default(),
        PointOutputs::default(),
    ) {
        Ok(_) => panic!("ran a bad study:\n{text}"),
        Err(e @ StudyRunError::Case { .. }) => e.to_string(),
        Err(e) => e.to_string(),
    }
}

fn assert_names(msg: &str, field: &str, rule: &str) {
    assert!(
        msg.contains(field),
        "message does not name the field `{field}`: {msg}"
    );
    assert!(
        msg.contains(rule),
        "message does not state the rule `{rule}`: {msg}"
    );
}

#[test]
fn the_base_file_is_valid_and_runs() {
    let spec = parse(BASE, "base.toml").unwrap();
    let r = run(
        spec,
        "base.toml",
        &AnalysisOptions::default(),
        PointOutputs::default(),
    )
    .unwrap();
    assert_eq!(r.runs.len(), 3);
}

#[test]
fn toml_syntax_error_names_the_file_and_line() {
    let m = parse_err(&edit("blades = 3", "blades = = 3"));
    assert_names(&m, "test.toml", "line");
}

#[test]
fn unknown_top_level_field() {
    let m = parse_err(&format!("colour = \"red\"\n{BASE}"));
    assert_names(&m, "colour", "unknown field");
}

#[test]
fn unknown_nested_field_in_the_shared_model() {
    let m = parse_err(&edit("length = 6.0", "length = 6.0\nlenght = 7.0"));
    assert_names(&m, "model.blade.lenght", "unknown field");
}

#[test]
fn unknown_field_inside_a_tagged_section() {
    let m = parse_err(&edit("thickness = 0.2 }", "thickness = 0.2, width = 1.0 }"));
    assert_names(&m, "model.blade.section.width", "unknown field");
}

#[test]
fn unknown_field_in_a_case_override() {
    let m = parse_err(&edit("model = { speed = 3.0 }", "model = { sped = 3.0 }"));
    assert_names(&m, "case[1].model.sped", "unknown field");
}

#[test]
fn unknown_field_in_a_case() {
    let m = parse_err(&edit(
        "subcase = \"third\"",
        "subcase = \"third\"\nlsited = 2",
    ));
    assert_names(&m, "case[2].lsited", "unknown field");
}

#[test]
fn missing_field_of_the_model() {
    let m = parse_err(&edit("blades = 3\n", ""));
    assert_names(&m, "model.blades", "required field is missing");
}

#[test]
fn missing_field_of_a_case() {
    let m = parse_err(&edit("subcase = \"spinning\"\n", ""));
    assert_names(&m, "case[1].subcase", "required field is missing");
}

#[test]
fn missing_speed() {
    let m = parse_err(&edit("speed = 0.0\n", ""));
    assert_names(&m, "model.speed", "required field is missing");
}

#[test]
fn conflicting_speed_units() {
    let m = parse_err(&edit(
        "model = { speed = 3.0 }",
        "model = { speed_rpm = 30.0 }",
    ));
    assert_names(&m, "speed", "only one of `speed`");
}

#[test]
fn missing_cases() {
    let cut = BASE.find("[[case]]").unwrap();
    let m = parse_err(&BASE[..cut]);
    assert_names(&m, "case", "at least one [[case]]");
}

#[test]
fn unknown_model_kind() {
    let m = parse_err(&edit("kind = \"rotor\"", "kind = \"helicopter\""));
    assert_names(&m, "model.kind", "unknown model kind");
}

#[test]
fn wrong_type() {
    let m = parse_err(&edit("bearing_radius = 0.2", "bearing_radius = \"0.2\""));
    assert_names(
        &m,
        "bearing_radius",
        "must be a number, got a string (\"0.2\")",
    );
}

#[test]
fn non_positive_length_in_a_case_names_the_case() {
    let m = parse_err(&edit(
        "model = { speed = 1.0 }",
        "model = { speed = 1.0, blade = { length = -6 } }",
    ));
    assert_eq!(
        m,
        "case[2].model.blade.length: blade length must be > 0 m, got -6"
    );
}

#[test]
fn non_positive_length_in_the_shared_model() {
    let m = parse_err(&edit("length = 6.0", "length = 0.0"));
    assert_names(
        &m,
        "model.blade.length",
        "blade length must be > 0 m, got 0",
    );
}

#[test]
fn non_positive_bearing_radius() {
    let m = parse_err(&edit("bearing_radius = 0.2", "bearing_radius = -0.2"));
    assert_names(&m, "model.bearing_radius", "bearing radius must be ≥ 0 m");
}

#[test]
fn non_positive_section_dimension() {
    let m = parse_err(&edit("chord = 0.6", "chord = 0.0"));
    assert_names(&m, "model.blade.section.chord", "must be > 0 m");
}

#[test]
fn non_positive_explicit_section_stiffness() {
    let m = parse_err(&edit(
        "section = { kind = \"rectangle\", chord = 0.6, thickness = 0.2 }",
        "section = { kind = \"explicit\", ea = 1e10, gj = -1e8, ei_flap = 4e7, ei_edge = 3e8, rho_a = 700.0, rho_i_flap = 0.1, rho_i_edge = 1.0 }",
    ));
    assert_names(&m, "model.blade.section.gj", "must be > 0 N·m²");
}

#[test]
fn non_positive_mass() {
    let m = parse_err(&edit("hub = { mass = 629.0 }", "hub = { mass = 0.0 }"));
    assert_names(&m, "model.hub.mass", "mass must be > 0 kg, got 0");
}

#[test]
fn negative_inertia() {
    let m = parse_err(&edit(
        "bearing = { mass = 2222.0 }",
        "bearing = { mass = 2222.0, inertia = [1.0, -1.0, 1.0] }",
    ));
    assert_names(&m, "model.bearing.inertia[1]", "≥ 0 kg·m²");
}

#[test]
fn rigid_body_non_positive_mass() {
    let text = r#"
title = "body"
[model]
kind = "rigid-body"
mass = -1.3
inertia = [5.7, 3.3, 1.9]
spin = [3.0, 0.0, 0.0]
freedom = "free"
[[case]]
subcase = "a"
"#;
    assert_names(&parse_err(text), "model.mass", "mass must be > 0 kg");
}

#[test]
fn non_positive_modulus() {
    let m = parse_err(&edit("young = 2.1e11", "young = -2.1e11"));
    assert_names(
        &m,
        "model.blade.material.young",
        "Young's modulus must be > 0 Pa",
    );
}

#[test]
fn non_positive_density() {
    let m = parse_err(&edit("density = 7800.0", "density = 0.0"));
    assert_names(&m, "model.blade.material.density", "density must be > 0");
}

#[test]
fn zero_elements() {
    let m = parse_err(&edit("elements = 2", "elements = 0"));
    assert_names(&m, "model.blade.elements", "elements per blade must be ≥ 1");
}

#[test]
fn negative_elements() {
    let m = parse_err(&edit("elements = 2", "elements = -3"));
    assert_names(
        &m,
        "model.blade.elements",
        "must be a whole number ≥ 0, got an integer (-3)",
    );
}

#[test]
fn too_many_elements_for_the_dense_solver() {
    let m = parse_err(&edit("elements = 2", "elements = 100000"));
    assert_names(&m, "model.blade.elements", "at most 3000");
}

#[test]
fn krylov_schur_admits_large_models_but_not_unbounded_ones() {
    // 600 elements per blade (10 842 DOFs): too large for the dense path, fine for
    // Krylov–Schur; 100 000 elements per blade is too large for either
    let big = edit("elements = 2", "elements = 600");
    assert_names(&parse_err(&big), "model.blade.elements", "krylov-schur");
    let ks = format!("{big}\n[solver]\neigensolver = \"krylov-schur\"\n");
    assert!(StudySpec::parse(&ks, "test.toml").is_ok());
    let huge =
        edit("elements = 2", "elements = 100000") + "\n[solver]\neigensolver = \"krylov-schur\"\n";
    assert_names(&parse_err(&huge), "model.blade.elements", "at most 200000");
}

#[test]
fn unknown_eigensolver_and_deflation_names() {
    let m = parse_err(&(BASE.to_string() + "\n[solver]\neigensolver = \"qr\"\n"));
    assert_names(&m, "solver.eigensolver", "unknown choice \"");
    let m = parse_err(&(BASE.to_string() + "\n[solver]\nrotation_deflation = \"always\"\n"));
    assert_names(&m, "solver.rotation_deflation", "unknown choice \"");
}

#[test]
fn poisson_ratio_at_one_half() {
    let m = parse_err(&edit("poisson = 0.3", "poisson = 0.5"));
    assert_names(&m, "model.blade.material.poisson", "must be in (−1, 0.5)");
}

#[test]
fn poisson_ratio_below_minus_one() {
    let m = parse_err(&edit("poisson = 0.3", "poisson = -1.0"));
    assert_names(&m, "model.blade.material.poisson", "must be in (−1, 0.5)");
}

#[test]
fn fewer_than_three_blades() {
    let m = parse_err(&edit("blades = 3", "blades = 2"));
    assert_names(&m, "model.blades", "N must be ≥ 3");
}

#[test]
fn nan_is_rejected_with_its_path() {
    let m = parse_err(&edit("model = { speed = 3.0 }", "model = { speed = nan }"));
    assert_names(&m, "case[1].model.speed", "numbers must be finite");
}

#[test]
fn infinity_is_rejected_with_its_path() {
    let m = parse_err(&edit("young = 2.1e11", "young = inf"));
    assert_names(&m, "model.blade.material.young", "numbers must be finite");
}

#[test]
fn infinity_in_an_array_is_rejected_with_its_index() {
    let m = parse_err(&edit(
        "bearing = { mass = 2222.0 }",
        "bearing = { mass = 2222.0, inertia = [0.0, -inf, 0.0] }",
    ));
    assert_names(&m, "model.bearing.inertia[1]", "numbers must be finite");
}

/// `BASE` with an extra top-level table appended (e.g. `[sweep]`, `[solver]`).
fn with_table(table: &str) -> String {
    format!("{BASE}\n{table}\n")
}

#[test]
fn sweep_with_reversed_range() {
    let m = parse_err(&with_table(
        "[sweep]\nparameter = \"speed\"\nfrom = 3.0\nto = 1.0\ncount = 3",
    ));
    assert_names(&m, "sweep.to", "must be > `from`");
}

#[test]
fn sweep_with_zero_count() {
    let m = parse_err(&with_table(
        "[sweep]\nparameter = \"speed\"\nfrom = 0.0\nto = 1.0\ncount = 0",
    ));
    assert_names(&m, "sweep.count", "between 1 and");
}

#[test]
fn sweep_single_point_with_a_range() {
    let m = parse_err(&with_table(
        "[sweep]\nparameter = \"speed\"\nfrom = 0.0\nto = 1.0\ncount = 1",
    ));
    assert_names(&m, "sweep.to", "single value");
}

#[test]
fn sweep_of_an_integer_parameter_with_a_fractional_step() {
    let m = parse_err(&with_table(
        "[sweep]\nparameter = \"elements\"\nfrom = 1\nto = 4\ncount = 3",
    ));
    assert_names(&m, "sweep.count", "whole");
}

#[test]
fn sweep_range_outside_the_parameter_domain() {
    let m = parse_err(&with_table(
        "[sweep]\nparameter = \"blade-length\"\nfrom = -1.0\nto = 6.0\ncount = 3",
    ));
    assert_names(&m, "sweep.from", "blade length must be > 0 m");
}

#[test]
fn sweep_of_an_unknown_parameter() {
    let m = parse_err(&with_table(
        "[sweep]\nparameter = \"colour\"\nfrom = 0.0\nto = 1.0\ncount = 2",
    ));
    assert_names(&m, "sweep.parameter", "unknown choice \"");
}

#[test]
fn sweep_parameter_that_the_model_lacks() {
    let text = r#"
title = "rigid rotor"
[model]
kind = "rotor"
blades = 3
hub = { mass = 629.0 }
bearing = { mass = 2222.0 }
bearing_radius = 0.2
root = "x-axis"
speed = 0.0
[[case]]
subcase = "a"
[sweep]
parameter = "blade-length"
from = 1.0
to = 2.0
count = 2
"#;
    assert_names(&parse_err(text), "sweep.parameter", "needs flexible blades");
}

#[test]
fn per_node_loads_of_the_wrong_length() {
    let m = parse_err(&edit(
        "speed = 0.0\n",
        "speed = 0.0\nloads = { kind = \"follower\", direction = [0.0, 0.0, 1.0], per_node = [1.0, 2.0] }\n",
    ));
    assert_names(&m, "model.loads.per_node", "elements + 1 = 3 values, got 2");
}

#[test]
fn conflicting_load_forms() {
    let m = parse_err(&edit(
        "speed = 0.0\n",
        "speed = 0.0\nloads = { kind = \"follower\", out_of_plane = 1e3, direction = [0.0, 0.0, 1.0], total = 1e3 }\n",
    ));
    assert_names(&m, "model.loads", "conflicting load forms");
}

#[test]
fn follower_total_without_direction() {
    let m = parse_err(&edit(
        "speed = 0.0\n",
        "speed = 0.0\nloads = { kind = \"follower\", total = 1e3 }\n",
    ));
    assert_names(&m, "model.loads.direction", "required field is missing");
}

/// A wrong value inside a `loads` table is reported at its own field (serde's
/// tagged enum alone would name only `model.loads`).
#[test]
fn bad_load_directions_name_the_direction_field() {
    let cases = [
        (
            "[0.0, 0.0]",
            "must be an array of length 3, got an array of 2 values",
        ),
        (
            "[0.0, 0.0, 1.0, 2.0]",
            "has too many values: got an array of 4 values",
        ),
        ("[\"a\", 0.0, 1.0]", "must be a number, got a string"),
        ("\"z\"", "must be an array of length 3, got a string"),
        ("{ x = 1.0 }", "must be an array of length 3, got a table"),
        ("[0.0, 0.0, 0.0]", "non-zero vector"),
    ];
    for kind in ["follower", "constant-direction"] {
        for (d, rule) in cases {
            let m = parse_err(&edit(
                "speed = 0.0\n",
                &format!(
                    "speed = 0.0\nloads = {{ kind = \"{kind}\", direction = {d}, total = 1e3 }}\n"
                ),
            ));
            assert_names(&m, "model.loads.direction: ", rule);
        }
    }
    let m = parse_err(&edit(
        "speed = 0.0\n",
        "speed = 0.0\nloads = { kind = \"follower\", direction = [0.0, 0.0, 1.0], total = \"x\" }\n",
    ));
    assert_names(&m, "model.loads.total: ", "must be a number, got a string");
}

#[test]
fn constant_direction_load_off_the_axis_of_a_spinning_rotor() {
    let m = parse_err(&edit(
        "speed = 0.0\n",
        "speed = 0.0\nloads = { kind = \"constant-direction\", direction = [0.0, 1.0, 0.0], total = 1e3 }\n",
    ));
    assert_names(&m, "model.loads.direction", "along the rotor axis X");
    assert!(m.contains("case[1]") || m.contains("model.loads"), "{m}");
}

#[test]
fn loads_on_a_rigid_rotor() {
    let text = r#"
title = "rigid"
[model]
kind = "rotor"
blades = 3
hub = { mass = 629.0 }
bearing = { mass = 2222.0 }
bearing_radius = 0.2
root = "x-axis"
speed = 0.0
loads = { kind = "follower", out_of_plane = 1e3 }
[[case]]
subcase = "a"
"#;
    assert_names(&parse_err(text), "model.loads", "need flexible blades");
}

#[test]
fn joint_to_itself() {
    let m = parse_err(&edit(
        "speed = 0.0\n",
        "speed = 0.0\njoints = [{ name = \"loop\", body = \"hub\", to = \"hub\", kind = \"fixed\" }]\n",
    ));
    assert_names(&m, "model.joints[0].to", "must differ from `body`");
}

#[test]
fn redundant_joint_is_a_clear_error_not_a_panic() {
    // A second hub–ground joint duplicates the root joint C_R: refused up front,
    // saying how to lock the hub instead.
    let m = run_err(&edit(
        "speed = 0.0\n",
        "speed = 0.0\njoints = [{ name = \"extra pivot\", body = \"hub\", kind = \"spherical\" }]\n",
    ));
    assert_names(&m, "model.joints[0]", "root = \"locked\"");
    // Two pins at each blade tip: the second duplicates the first's translations,
    // C_q loses rank, the multipliers are not unique, the pencil is singular.
    let m = run_err(&edit(
        "speed = 0.0\n",
        "speed = 0.0\njoints = [{ name = \"pin\", body = \"blade-tip\", kind = \"spherical\" }, { name = \"extra pin\", body = \"blade-tip\", kind = \"spherical\" }]\n",
    ));
    assert_names(&m, "model.joints", "extra pin");
    assert_names(&m, "redundant", "singular");
}

#[test]
fn conflicting_joints_are_a_clear_error() {
    // Root free about three axes and a revolute about X on the same hub: the two
    // joints prescribe the same translations twice; refused up front (the hub's
    // connection to ground is the root joint).
    let m = run_err(&edit(
        "root = \"x-axis\"",
        "root = \"three-axes\"\njoints = [{ name = \"hinge\", body = \"hub\", kind = \"revolute-x\" }]",
    ));
    assert_names(&m, "model.joints[0]", "root joint C_R");
    // a blade tip pinned to ground and hinged to the bearing: the rank check
    let m = run_err(&edit(
        "speed = 0.0\n",
        "speed = 0.0\njoints = [{ name = \"pin\", body = \"blade-tip\", kind = \"fixed\" }, { name = \"tip to root\", body = \"blade-tip\", to = \"blade-root\", kind = \"fixed\" }]\n",
    ));
    assert_names(&m, "model.joints", "tip to root");
    assert!(m.contains("rank"), "{m}");
}

#[test]
fn redundant_bearing_joint_is_a_clear_error() {
    // Each bearing is already fixed to the hub (C_i); a second joint is refused.
    let m = run_err(&edit(
        "speed = 0.0\n",
        "speed = 0.0\njoints = [{ name = \"double\", body = \"bearing\", to = \"hub\", kind = \"fixed\" }]\n",
    ));
    assert_names(&m, "model.joints[0]", "already fixed to the hub");
}

#[test]
fn newton_non_convergence_reports_the_residual() {
    let text = format!(
        "{}\n[solver]\nnewton_max_iterations = 1\n",
        edit(
            "speed = 0.0\n",
            "speed = 0.0\nloads = { kind = \"follower\", out_of_plane = 725630.0, in_plane = 439010.0 }\n",
        )
    );
    let m = run_err(&text);
    assert_names(&m, "solver.newton_max_iterations", "did not converge");
    assert!(m.contains("residual"), "{m}");
    assert!(m.contains("case[0]"), "{m}");
}

#[test]
fn bad_solver_option() {
    let m = parse_err(&with_table("[solver]\nnewton_tolerance = 0.0"));
    assert_names(&m, "solver.newton_tolerance", "must be in (0, 1)");
}

#[test]
fn bad_paper_value() {
    let m = parse_err(&edit(
        "subcase = \"rest\"",
        "subcase = \"rest\"\npaper = \"±x\"",
    ));
    assert_names(&m, "case[0].paper", "cannot read");
}

#[test]
fn paper_and_reference_together() {
    let m = parse_err(&edit(
        "subcase = \"rest\"",
        "subcase = \"rest\"\npaper = \"0, 0\"\nreference = \"0, 0\"",
    ));
    assert_names(&m, "case[0].reference", "not both");
}

#[test]
fn unknown_formulation() {
    let m = parse_err(&with_table("[solver]\nformulation = \"exact\""));
    assert_names(&m, "solver.formulation", "unknown choice \"");
}

#[test]
fn consistent_formulation_and_torque_balance_run() {
    let text = with_table("[solver]\nformulation = \"consistent\"\nbalance_hub_torque = true");
    let spec = parse(&text, "ok.toml").unwrap();
    let r = run(
        spec,
        "ok.toml",
        &AnalysisOptions::default(),
        PointOutputs::default(),
    )
    .unwrap();
    assert!(r
        .runs
        .iter()
        .all(|(_, c)| c.result.formulation == rotorfrm::linearize::Formulation::Consistent));
}

#[test]
fn non_finite_hub_torque_slope() {
    let m = parse_err(&edit(
        "bearing_radius = 0.2",
        "bearing_radius = 0.2\nhub_torque = { slope = nan }",
    ));
    assert_names(&m, "model.hub_torque.slope", "must be finite");
}

#[test]
fn unknown_field_of_the_hub_torque() {
    let m = parse_err(&edit(
        "bearing_radius = 0.2",
        "bearing_radius = 0.2\nhub_torque = { slop = -2000.0 }",
    ));
    assert_names(&m, "slop", "unknown field");
}

#[test]
fn non_finite_hub_torque_reference_speed() {
    let m = parse_err(&edit(
        "bearing_radius = 0.2",
        "bearing_radius = 0.2\nhub_torque = { slope = -1000.0, reference_speed = inf }",
    ));
    assert_names(&m, "model.hub_torque.reference_speed", "must be finite");
}

/// Not an error: a torque law with a reference speed off the case's speed applies
/// slope·(Ω − Ω₀) at the operating point, which the locked hub's reaction carries.
#[test]
fn hub_torque_law_with_a_reference_speed_loads_the_hub() {
    use rotorfrm::analysis::{analyze, driving_torque};
    use rotorfrm::study::build::build_model;
    let text = edit(
        "bearing_radius = 0.2",
        "bearing_radius = 0.2\nhub_torque = { torque = 500.0, slope = -1000.0, reference_speed = 0.0 }",
    );
    let spec = StudySpec::parse(&text, "test.toml").unwrap();
    // case 1 spins at 3 rad/s: Q = 500 − 1000·3 N·m
    let model = build_model(&spec.case_model(1).unwrap()).unwrap();
    let a = analyze(
        &model,
        &rotorfrm::linearize::Include::ALL_PAPER,
        &AnalysisOptions::default(),
    )
    .unwrap();
    let q = driving_torque(&a.op);
    assert!(
        (q.abs() - 2500.0).abs() < 1e-6 * 2500.0,
        "released torque {q}"
    );
}

#[test]
fn sweep_analyses_need_a_sweep_with_two_values_and_a_continuous_parameter() {
    // a case's crossing search without a [sweep]
    let m = parse_err(&edit(
        "subcase = \"rest\"\n",
        "subcase = \"rest\"\nfind_crossing = true\n",
    ));
    assert_names(&m, "case[0].find_crossing", "the study has no [sweep]");
    // one sweep value cannot bracket a crossing or fit a line
    let m = parse_err(&with_table(
        "[sweep]\nparameter = \"speed\"\nfrom = 1.0\nto = 1.0\ncount = 1\nfit_real_part = true",
    ));
    assert_names(&m, "sweep.fit_real_part", "at least 2 sweep values");
    // whole-number parameters have no crossing between grid values
    let m = parse_err(&with_table(
        "[sweep]\nparameter = \"elements\"\nfrom = 2.0\nto = 4.0\ncount = 3\nfind_crossing = true",
    ));
    assert_names(&m, "sweep.find_crossing", "continuous parameter");
}

#[test]
fn case_solver_overrides_are_checked_like_the_study_solver() {
    let m = parse_err(&edit(
        "subcase = \"spinning\"\n",
        "subcase = \"spinning\"\nsolver = { newton_tolerance = 2.0 }\n",
    ));
    assert_names(&m, "case[1].solver.newton_tolerance", "must be in (0, 1)");
    let m = parse_err(&edit(
        "subcase = \"spinning\"\n",
        "subcase = \"spinning\"\nsolver = { eigensolve = \"dense\" }\n",
    ));
    assert_names(&m, "case[1].solver.eigensolve", "unknown field");
    let m = parse_err(&edit(
        "subcase = \"spinning\"\n",
        "subcase = \"spinning\"\nkg_length = \"stretched\"\n",
    ));
    assert_names(&m, "case[1].kg_length", "unknown choice \"");
}

/// Issue 13 item 6: serde's wording in the user's terms (a float spelled out in 300
/// digits, Rust type names) and articles that fit the kind.
#[test]
fn type_errors_use_short_numbers_and_toml_kinds() {
    assert_eq!(
        parse_err(&edit("title = \"error test rotor\"", "title = 1e300")),
        "title: must be a string, got a number (1e300)"
    );
    assert_eq!(
        parse_err(&edit("hub = { mass = 629.0 }", "hub = true")),
        "model.hub: must be a table, got a boolean (true)"
    );
    assert_eq!(
        parse_err(&edit("elements = 2", "elements = 2.5")),
        "model.blade.elements: must be a whole number ≥ 0, got a number (2.5)"
    );
    assert_eq!(
        parse_err(&edit("kind = \"rotor\"", "kind = 7")),
        "model.kind: must be a string, \"rigid-body\" or \"rotor\", got an integer"
    );
}
