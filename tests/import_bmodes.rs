//! The BModes reader on the vendored uniform-blade deck (`studies/turbines/
//! bmodes-uniform-blade/`, pyBModes' case 01: L = 31.623 m, m = 100 kg/m,
//! EI_flap = 1e8 N·m², EI_edge = 1e9 N·m², GJ = 1e5 N·m², EA = 1e10 N, the Wright et al.
//! (1982) / Bir (2009) Ω = 0 cantilever), a tip mass, and bad files naming file, line
//! and field.

#[path = "common/import.rs"]
mod helpers;

use helpers::{edited_copy, line_of, mass_moment, replace_line, turbine};
use rotorfrm::import::read_bmodes;

const BMI: &str = "uniform_blade.bmi";
const SEC: &str = "uniform_blade_sec_props.dat";

#[test]
fn uniform_blade_deck_parses() {
    let (blade, deck) = read_bmodes(&turbine("bmodes-uniform-blade").join(BMI)).unwrap();
    assert_eq!(blade.length, 31.623);
    assert_eq!(blade.stations.len(), 2);
    let s = blade.stations[1];
    assert_eq!(
        (s.mass_per_length, s.ei_flap, s.ei_edge, s.gj, s.ea),
        (100.0, 1e8, 1e9, 1e5, 1e10)
    );
    assert_eq!((s.flap_inertia, s.edge_inertia, s.twist), (1e-3, 1e-3, 0.0));
    assert_eq!(
        (deck.hub_radius, deck.tip_radius, deck.precone, deck.pitch),
        (0.0, 31.623, 0.0, 0.0)
    );
    assert_eq!(deck.rotor_speed, Some(0.0));
    let el = deck.element_boundaries.as_ref().unwrap();
    assert_eq!(el.len(), 21);
    assert!((el[7] - 0.35).abs() < 1e-15);
    assert!((mass_moment(&blade, 0) - 3162.3).abs() < 1e-9);
    assert!(blade.tip_mass.is_none());
    // The deck's design point: EI_flap/(m L⁴) = 1 s⁻², so the clamped flap frequencies
    // are (βL)² rad/s; check the data that sets it.
    let scale = s.ei_flap / (s.mass_per_length * blade.length.powi(4));
    assert!((scale - 1.0).abs() < 1e-4, "{scale}");
}

#[test]
fn tip_mass_moves_to_its_own_centre() {
    let dir = edited_copy("bmodes-uniform-blade", &[BMI, SEC], "tip", |name, t| {
        if name != BMI {
            return t;
        }
        let t = replace_line(&t, "tip_mass ", "50.       tip_mass    blade-tip mass (kg)");
        let t = replace_line(&t, "cm_loc", "0.2       cm_loc      offset (m)");
        let t = replace_line(&t, "ixx_tip", "10.       ixx_tip     lag inertia (kg-m^2)");
        let t = replace_line(&t, "iyy_tip", "8.        iyy_tip     flap inertia (kg-m^2)");
        replace_line(
            &t,
            "izz_tip",
            "6.        izz_tip     torsion inertia (kg-m^2)",
        )
    });
    let (blade, _) = read_bmodes(&dir.join(BMI)).unwrap();
    let tip = blade.tip_mass.unwrap();
    assert_eq!(tip.mass, 50.0);
    // About its own centre, 0.2 m chordwise (toward the trailing edge, our −y):
    // span 6 − 50·0.04, chordwise axis 8, flapwise axis 10 − 50·0.04.
    let want = [4.0, 8.0, 8.0];
    for (g, w) in tip.inertia.iter().zip(want) {
        assert!((g - w).abs() < 1e-12, "{:?}", tip.inertia);
    }
    assert_eq!(tip.offset, [0.0, -0.2, 0.0]);
}

fn error_with(
    tag: &str,
    bmi_edit: impl Fn(String) -> String,
    sec_edit: impl Fn(String) -> String,
) -> (String, std::path::PathBuf) {
    let dir = edited_copy("bmodes-uniform-blade", &[BMI, SEC], tag, |name, t| {
        if name == BMI {
            bmi_edit(t)
        } else {
            sec_edit(t)
        }
    });
    let e = read_bmodes(&dir.join(BMI)).expect_err("the edited deck must be refused");
    (e.to_string(), dir)
}

#[test]
fn bad_files_name_file_line_and_field() {
    // A station count the table does not hold.
    let (msg, _) = error_with(
        "count",
        |t| t,
        |t| replace_line(&t, "n_secs", "3         n_secs:     number of stations"),
    );
    assert!(
        msg.contains(SEC) && msg.contains("n_secs") && msg.contains("3 table rows"),
        "{msg}"
    );
    // A truncated row.
    let (msg, dir) = error_with(
        "trunc",
        |t| t,
        |t| replace_line(&t, "1.0      0.0", "1.0      0.0     0.0       100.0"),
    );
    let line = line_of(&dir.join(SEC), "1.0      0.0     0.0       100.0");
    assert!(
        msg.contains(&format!("{SEC}:{line}:"))
            && msg.contains("table row 2")
            && msg.contains("found 4"),
        "{msg}"
    );
    // A non-number in a row.
    let (msg, dir) = error_with(
        "nan",
        |t| t,
        |t| {
            t.replace(
                "1.0      0.0     0.0       100.0 ",
                "1.0      0.0     0.0       heavy ",
            )
        },
    );
    let line = line_of(&dir.join(SEC), "heavy");
    assert!(
        msg.contains(&format!("{SEC}:{line}:"))
            && msg.contains("`mass_den`")
            && msg.contains("heavy"),
        "{msg}"
    );
    // A missing field.
    let (msg, _) = error_with("missing", |t| replace_line(&t, "hub_rad:", ""), |t| t);
    assert!(
        msg.contains(BMI) && msg.contains("missing field `hub_rad`"),
        "{msg}"
    );
    // An unsupported root condition.
    let (msg, dir) = error_with(
        "hubconn",
        |t| replace_line(&t, "hub_conn:", "2         hub_conn:   free-free"),
        |t| t,
    );
    let line = line_of(&dir.join(BMI), "hub_conn:");
    assert!(
        msg.contains(&format!("{BMI}:{line}:"))
            && msg.contains("`hub_conn`")
            && msg.contains("cantilevered"),
        "{msg}"
    );
    // A value that is no number, in BModes' `value key: text` form: named with its
    // line (was reported as a missing field)
    let (msg, dir) = error_with(
        "rpmtext",
        |t| replace_line(&t, "rot_rpm:", "zero      rot_rpm:    rotor speed (rpm)"),
        |t| t,
    );
    let line = line_of(&dir.join(BMI), "rot_rpm:");
    assert_eq!(
        msg,
        format!(
            "{}:{line}: field `rot_rpm`: cannot read \"zero\" as a number",
            dir.join(BMI).display()
        )
    );
    // A wrong element-boundary count.
    let (msg, _) = error_with(
        "elloc",
        |t| replace_line(&t, "nselt:", "19        nselt:     number of beam elements"),
        |t| t,
    );
    assert!(
        msg.contains("el_loc") && msg.contains("20 element boundaries"),
        "{msg}"
    );
}

#[test]
fn deck_sources_resolve_relative_to_the_study_directory() {
    use rotorfrm::import::{DeckSource, ElastoDynOptions, TorsionAxial};
    let base = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("studies");
    let opts = ElastoDynOptions {
        torsion_axial: TorsionAxial::PYBMODES,
    };
    let (b, _) = DeckSource::Bmodes("turbines/bmodes-uniform-blade/uniform_blade.bmi".into())
        .read(&base, &opts)
        .unwrap();
    assert_eq!(b.length, 31.623);
    let (b, d) = DeckSource::ElastoDynBlade {
        path: "turbines/nrel-5mw/NRELOffshrBsline5MW_Blade.dat".into(),
        length: 61.5,
    }
    .read(&base, &opts)
    .unwrap();
    assert_eq!((b.stations.len(), d.hub_radius), (49, 0.0));
    let e = DeckSource::ElastoDynBlade {
        path: "turbines/nrel-5mw/NRELOffshrBsline5MW_Blade.dat".into(),
        length: 0.0,
    }
    .read(&base, &opts)
    .unwrap_err();
    assert!(e.to_string().contains("`length`"), "{e}");
    let e = DeckSource::Windio("turbines/none.yaml".into())
        .read(&base, &opts)
        .unwrap_err();
    assert!(
        e.to_string().contains("none.yaml") && e.to_string().contains("cannot read"),
        "{e}"
    );
}
