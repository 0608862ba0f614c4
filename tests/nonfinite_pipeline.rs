//! Non-finite or out-of-range values anywhere in the pipeline are errors naming the
//! stage, never results (issue 13, item 5). The study file's plausibility checks
//! catch such inputs first; these tests build the models in code, past those checks,
//! so the pipeline's own guards are what is tested.
//!
//! Sketch: the paper's 3-bladed rotor (6 m steel blades, 10 elements) at 2 rad/s,
//! with the density raised to 1e300 kg/m³ (before: exit 0 with NaN residuals and a
//! −7.4 m tip deflection of a 7 m blade), and with a hub inertia of 1e300 kg·m².

use rotorfrm::analysis::{analyze, AnalysisOptions};
use rotorfrm::linearize::Include;
use rotorfrm::model::beam_euler::{BeamSection, Material};
use rotorfrm::model::rotor::{build_rotor, Blade, BladeParams, RotorParams};

fn rotor(density: f64, hub_inertia: f64) -> rotorfrm::model::Model {
    let material = Material {
        density,
        ..Material::steel()
    };
    build_rotor(&RotorParams {
        speed: 2.0,
        hub_inertia: [hub_inertia; 3],
        blade: Some(Blade::Uniform(BladeParams {
            length: 6.0,
            section: BeamSection::rectangle(0.6, 0.2, &material),
            elements: 10,
        })),
        ..RotorParams::default()
    })
    .unwrap()
}

/// The analysis error's message; the test fails if the analysis gave results.
fn error_of(model: &rotorfrm::model::Model, what: &str) -> String {
    match analyze(model, &Include::ALL_PAPER, &AnalysisOptions::default()) {
        Ok(_) => panic!("{what} must not give results"),
        Err(e) => e.to_string(),
    }
}

#[test]
fn an_overflowing_density_is_an_operating_point_error() {
    let m = error_of(&rotor(1e300, 0.0), "a density of 1e300 kg/m³");
    assert!(m.starts_with("operating point:"), "{m}");
    assert!(
        m.contains("stretches beam element") || m.contains("non-finite"),
        "{m}"
    );
}

#[test]
fn a_badly_scaled_mass_matrix_is_named_as_such() {
    let m = error_of(&rotor(7800.0, 1e300), "a hub inertia of 1e300 kg·m²");
    assert!(m.contains("badly scaled") && m.contains("`hub` rx"), "{m}");
    assert!(!m.contains("massless unconstrained"), "{m}");
}

#[test]
fn the_plain_rotor_runs() {
    let a = analyze(
        &rotor(7800.0, 0.0),
        &Include::ALL_PAPER,
        &AnalysisOptions::default(),
    )
    .unwrap();
    assert!(a.spectrum.residuals.iter().all(|r| r.is_finite()));
}
