//! The windIO v2 reader on the vendored IEA-15-240-RWT and IEA-22-280-RWT files:
//! rotor data, blade totals (IEA-15 blade mass ≈ 65 t: Gaertner et al., *Definition of
//! the IEA 15-Megawatt Offshore Reference Wind Turbine*, NREL/TP-5000-75698, 2020,
//! Table 1-1), the flap/edge identification of the 6×6 matrices, the size of the
//! couplings the Euler–Bernoulli reduction drops, and bad files naming file, line and
//! field.

#[path = "common/import.rs"]
mod helpers;

use helpers::{edited_copy, line_of, mass_moment, turbine};
use rotorfrm::import::windio;
use std::f64::consts::PI;

const IEA15: &str = "IEA-15-240-RWT.yaml";

#[test]
fn iea15_rotor_and_blade() {
    let (blade, deck, dropped) = windio::read(&turbine("iea-15-240-rwt").join(IEA15)).unwrap();
    assert_eq!(deck.blades, Some(3));
    assert!((deck.hub_radius - 3.97).abs() < 1e-12);
    // cone_angle 4° on an upwind rotor tilts the tips upwind: −4° in our convention.
    assert!((deck.precone + 4.0 * PI / 180.0).abs() < 1e-15);
    assert!((deck.rotor_speed.unwrap() * 30.0 / PI - 7.559987120819503).abs() < 1e-12);
    let hub = deck.hub.as_ref().unwrap();
    assert!((hub.mass - 73_758.112_248_996_27).abs() < 1e-6);
    let dt = deck.drivetrain.as_ref().unwrap();
    assert_eq!(dt.gearbox_ratio, 1.0);
    assert!((dt.generator_inertia - 1_836_783.845_600_648_6).abs() < 1e-6);
    assert!((dt.shaft_stiffness - 69_737_644_923.050_57).abs() < 1.0);
    // The 117 m blade: arc length of the prebent axis slightly above its z extent.
    assert!(
        dropped.z_length == 117.0 && blade.length > 117.0 && blade.length < 117.2,
        "{}",
        blade.length
    );
    assert!((deck.tip_radius - deck.hub_radius - blade.length).abs() < 1e-12);
    let m = mass_moment(&blade, 0);
    println!("IEA-15 blade mass {m:.0} kg (published 65 250 kg); dropped: {dropped:?}");
    // The windIO 2.1.1 file is a later revision of the blade than the 2020 report: its
    // mass is 2.7 % above the published 65 250 kg.
    assert!((m - 65_250.0).abs() / 65_250.0 < 0.03, "{m}");
    // Flap/edge: at mid-span the edgewise stiffness and rotary inertia are the larger.
    let mid = blade.at(0.5);
    assert!(mid.ei_edge > 2.0 * mid.ei_flap, "{mid:?}");
    assert!(mid.edge_inertia > 5.0 * mid.flap_inertia, "{mid:?}");
    // The mass centre sits aft of the axis (toward the trailing edge, −y), ~0.7 m.
    assert!(
        mid.mass_offset[0] < -0.5 && mid.mass_offset[1].abs() < 0.2,
        "{mid:?}"
    );
    // Root twist: 15.59° toward feather (−x) plus the principal-axis angle α of the root
    // bending block (K33, K34, K35, K44, K45, K55 of grid point 0).
    let mut k = [[0.0; 6]; 6];
    for (i, j, v) in [
        (0, 0, 1.0),
        (1, 1, 1.0),
        (5, 5, 87_489_183_048.032_88),
        (2, 2, 46_051_081_603.604_74),
        (2, 3, -1_092_494_742.142_223_4),
        (2, 4, 18_829_097.302_851_56),
        (3, 3, 149_629_012_637.965_94),
        (3, 4, -22_581_466.165_237_263),
        (4, 4, 149_729_095_916.414_6),
    ] {
        k[i][j] = v;
        k[j][i] = v;
    }
    let alpha = rotorfrm::import::reduce_section(&k)
        .unwrap()
        .principal_angle;
    let want = -15.594_553_019_711_718 * PI / 180.0 + alpha;
    assert!(
        (blade.stations[0].twist - want).abs() < 1e-12,
        "{} vs {want}",
        blade.stations[0].twist
    );
    // Correlation coefficients of a positive definite matrix are below 1.
    let c = dropped.couplings;
    assert!(
        c.axial_torsion < 1.0 && c.bending_torsion < 1.0 && c.shear_extension_bending < 1.0,
        "{c:?}"
    );
}

#[test]
fn iea22_parses() {
    let (blade, deck, dropped) =
        windio::read(&turbine("iea-22-280-rwt").join("IEA-22-280-RWT.yaml")).unwrap();
    assert_eq!(deck.blades, Some(3));
    assert!((deck.hub_radius - 4.2).abs() < 1e-12);
    let m = mass_moment(&blade, 0);
    println!(
        "IEA-22 blade: length {:.3} m, mass {m:.0} kg; dropped: {dropped:?}",
        blade.length
    );
    let mid = blade.at(0.5);
    assert!(
        mid.ei_edge > mid.ei_flap && mid.edge_inertia > mid.flap_inertia,
        "{mid:?}"
    );
    assert!(
        blade.length > 137.0 && blade.length < 138.5,
        "{}",
        blade.length
    );
}

fn error_of(tag: &str, edit: impl Fn(String) -> String) -> (String, std::path::PathBuf) {
    let dir = edited_copy("iea-15-240-rwt", &[IEA15], tag, |_, t| edit(t));
    let e = windio::read(&dir.join(IEA15)).expect_err("the edited file must be refused");
    (e.to_string(), dir)
}

#[test]
fn bad_files_name_file_line_and_field() {
    // A non-number inside K44.
    let (msg, dir) = error_of("nan", |t| {
        t.replacen("K44: [149629012637.96594", "K44: [stiff", 1)
    });
    let line = line_of(&dir.join(IEA15), "K44: [stiff");
    assert!(
        msg.contains(&format!("{IEA15}:{line}:"))
            && msg.contains("stiffness_matrix.K44[0]")
            && msg.contains("stiff"),
        "{msg}"
    );
    // A wrong count: one value fewer in K55.
    let (msg, dir) = error_of("count", |t| {
        t.replacen("K55: [149729095916.4146, ", "K55: [", 1)
    });
    let line = line_of(&dir.join(IEA15), "K55: [");
    assert!(
        msg.contains(&format!("{IEA15}:{line}:"))
            && msg.contains("K55")
            && msg.contains("expected 26 values"),
        "{msg}"
    );
    // A missing field.
    let (msg, _) = error_of("missing", |t| {
        t.replacen(
            "                    K66: [87489183048",
            "                    K6x: [87489183048",
            1,
        )
    });
    assert!(
        msg.contains(
            "missing field `components.blade.structure.elastic_properties.stiffness_matrix.K66`"
        ),
        "{msg}"
    );
    // A truncated file: a YAML syntax error with its line.
    let (msg, _) = error_of("truncated", |t| {
        let cut = t.find("K33: [").unwrap() + 20;
        t[..cut].to_string()
    });
    assert!(
        msg.contains(IEA15) && (msg.contains("YAML syntax error") || msg.contains("missing field")),
        "{msg}"
    );
}
