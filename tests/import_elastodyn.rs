//! The ElastoDyn reader on the vendored NREL 5-MW onshore deck
//! (`studies/turbines/nrel-5mw/`), against the published blade data of Jonkman,
//! Butterfield, Musial and Scott, *Definition of a 5-MW Reference Wind Turbine for
//! Offshore System Development*, NREL/TP-500-38060 (2009), Table 2-1 (blade mass
//! 17 740 kg, second mass moment of inertia about the root 11 776 047 kg·m², first mass
//! moment 363 231 kg·m, mass centre 20.475 m from the root) and Tables 5-1/6-1 (hub,
//! drivetrain); and bad files: each error names the file, the line and the field.

#[path = "common/import.rs"]
mod helpers;

use helpers::{edited_copy, line_of, mass_moment, replace_line, turbine};
use rotorfrm::import::{read_elastodyn, ElastoDynOptions, ImportError, TorsionAxial};
use std::f64::consts::PI;
use std::path::Path;

const MAIN: &str = "NRELOffshrBsline5MW_Onshore_ElastoDyn.dat";
const BLADE: &str = "NRELOffshrBsline5MW_Blade.dat";

fn pybmodes_factors() -> ElastoDynOptions {
    ElastoDynOptions {
        torsion_axial: TorsionAxial::PYBMODES,
    }
}

fn read(
    dir: &Path,
) -> Result<
    (
        rotorfrm::model::blade_structure::BladeStructure,
        rotorfrm::import::RotorDeck,
    ),
    ImportError,
> {
    read_elastodyn(&dir.join(MAIN), &pybmodes_factors())
}

#[test]
fn nrel_5mw_deck_parses_with_the_published_blade_totals() {
    let (blade, deck) = read(&turbine("nrel-5mw")).unwrap();
    assert_eq!(blade.stations.len(), 49);
    assert_eq!(blade.length, 61.5);
    assert_eq!(deck.blades, Some(3));
    assert_eq!((deck.hub_radius, deck.tip_radius), (1.5, 63.0));
    assert!((deck.precone - (-2.5 * PI / 180.0)).abs() < 1e-15);
    assert_eq!(deck.pitch, 0.0);
    assert!((deck.rotor_speed.unwrap() - 12.1 * PI / 30.0).abs() < 1e-14);
    let hub = deck.hub.as_ref().unwrap();
    assert_eq!(
        (hub.mass, hub.axial_inertia, hub.cm_offset),
        (56_780.0, 115_926.0, Some(0.0))
    );
    let dt = deck.drivetrain.as_ref().unwrap();
    assert_eq!(dt.gearbox_ratio, 97.0);
    assert_eq!(dt.gearbox_efficiency, 1.0);
    assert_eq!(dt.generator_inertia, 534.116);
    assert_eq!(
        (dt.shaft_stiffness, dt.shaft_damping),
        (867_637_000.0, 6_215_000.0)
    );
    assert_eq!(
        (dt.generator_free, dt.shaft_flexible),
        (Some(true), Some(true))
    );
    assert!(blade.tip_mass.is_none());

    // Unit and sign conversions at the root station: StrcTwst 13.308° toward feather,
    // BMassDen 678.935 kg/m × AdjBlMs 1.04536.
    let root = blade.stations[0];
    assert!((root.twist - (-13.308 * PI / 180.0)).abs() < 1e-15);
    assert!((root.mass_per_length - 678.935 * 1.04536).abs() < 1e-9);
    assert_eq!((root.ei_flap, root.ei_edge), (1.811e10, 1.81136e10));
    assert_eq!((root.gj, root.ea), (100.0 * 1.81136e10, 1.0e6 * 1.81136e10));
    assert_eq!((root.flap_inertia, root.edge_inertia), (0.0, 0.0));

    // Totals against Jonkman et al. (2009), Table 2-1. The report's values are FAST's:
    // ElastoDyn integrates at the 17 AeroDyn v14 blade nodes of Table 3-1 (RNodes from
    // the rotor centre, DRNodes the element lengths), properties linear between the
    // stations; AdjBlMs = 1.04536 was tuned for that quadrature ("value for AD14" in
    // the file). We evaluate the same quadrature on the imported blade; the exact
    // integral of the piecewise-linear mass is printed beside it.
    let r_nodes = [
        2.8667, 5.6000, 8.3333, 11.7500, 15.8500, 19.9500, 24.0500, 28.1500, 32.2500, 36.3500,
        40.4500, 44.5500, 48.6500, 52.7500, 56.1667, 58.9000, 61.6333,
    ];
    let dr_nodes = [
        2.7333, 2.7333, 2.7333, 4.1, 4.1, 4.1, 4.1, 4.1, 4.1, 4.1, 4.1, 4.1, 4.1, 4.1, 2.7333,
        2.7333, 2.7333,
    ];
    let nodes: Vec<(f64, f64, f64)> = r_nodes
        .iter()
        .zip(dr_nodes)
        .map(|(rn, dr)| {
            let r = rn - deck.hub_radius;
            (r, dr, blade.at(r / blade.length).mass_per_length)
        })
        .collect();
    let m: f64 = nodes.iter().map(|(_, dr, mu)| mu * dr).sum();
    let s1: f64 = nodes.iter().map(|(r, dr, mu)| mu * r * dr).sum();
    let s2: f64 = nodes.iter().map(|(r, dr, mu)| mu * r * r * dr).sum();
    let rel = |x: f64, y: f64| (x - y).abs() / y;
    println!(
        "NREL 5-MW blade, FAST/AD14 quadrature: mass {m:.1} kg (published 17 740), first moment {s1:.0} kg·m (363 231), \
         second moment {s2:.0} kg·m² (11 776 047), CM {:.3} m (20.475); exact piecewise-linear: mass {:.1} kg, \
         second moment {:.0} kg·m²",
        s1 / m,
        mass_moment(&blade, 0),
        mass_moment(&blade, 2)
    );
    assert!(rel(m, 17_740.0) < 1e-5, "mass {m}");
    assert!(rel(s1, 363_231.0) < 1e-5, "first moment {s1}");
    assert!(rel(s2, 11_776_047.0) < 1e-5, "second moment {s2}");
    assert!((s1 / m - 20.475).abs() < 1e-3, "CM {}", s1 / m);
    assert!(rel(mass_moment(&blade, 0), 17_740.0) < 1e-2);
    assert!(
        deck.notes.iter().any(|n| n.contains("rigidity factors")),
        "{:?}",
        deck.notes
    );
}

#[test]
fn current_blade_files_need_an_explicit_torsion_and_axial_source() {
    let main = turbine("nrel-5mw").join(MAIN);
    let e = read_elastodyn(&main, &ElastoDynOptions::default()).unwrap_err();
    let msg = e.to_string();
    assert!(matches!(e, ImportError::Missing { .. }), "{msg}");
    assert!(
        msg.contains(BLADE) && msg.contains("GJStff") && msg.contains("line 15"),
        "{msg}"
    );
}

#[test]
fn gj_and_ea_from_a_paired_bmodes_deck() {
    // The uniform BModes blade is not the NREL blade; the test only checks that GJ and EA
    // come from the named deck (1e5 N·m², 1e10 N at every station).
    let bmi = turbine("bmodes-uniform-blade").join("uniform_blade.bmi");
    let options = ElastoDynOptions {
        torsion_axial: TorsionAxial::Bmodes { path: bmi },
    };
    let (blade, deck) = read_elastodyn(&turbine("nrel-5mw").join(MAIN), &options).unwrap();
    assert!(blade
        .stations
        .iter()
        .all(|s| s.gj == 1.0e5 && s.ea == 1.0e10));
    assert!(deck.notes.iter().any(|n| n.contains("uniform_blade.bmi")));
}

/// Reads an edited copy of the deck; returns the error and the edited directory.
fn error_with(
    tag: &str,
    main_edit: impl Fn(String) -> String,
    blade_edit: impl Fn(String) -> String,
) -> (String, std::path::PathBuf) {
    let dir = edited_copy("nrel-5mw", &[MAIN, BLADE], tag, |name, text| {
        if name == MAIN {
            main_edit(text)
        } else {
            blade_edit(text)
        }
    });
    let e = read(&dir).expect_err("the edited deck must be refused");
    (e.to_string(), dir)
}

#[test]
fn a_missing_field_is_named() {
    let (msg, _) = error_with("missing", |t| replace_line(&t, "HubIner ", ""), |t| t);
    assert!(
        msg.contains(MAIN) && msg.contains("missing field `HubIner`"),
        "{msg}"
    );
}

#[test]
fn a_non_number_names_line_and_field() {
    let (msg, dir) = error_with(
        "nonnumber",
        |t| replace_line(&t, "TipRad", "  sixty-three   TipRad      - tip"),
        |t| t,
    );
    let line = line_of(&dir.join(MAIN), "TipRad");
    assert!(
        msg.contains(&format!("{MAIN}:{line}:"))
            && msg.contains("`TipRad`")
            && msg.contains("sixty-three"),
        "{msg}"
    );
}

#[test]
fn a_truncated_table_row_names_its_line() {
    let row = "3.577000000000000E-02";
    let (msg, dir) = error_with(
        "truncated",
        |t| t,
        |t| {
            replace_line(
                &t,
                row,
                &format!(" {row}  1.330800000000000E+01  7.405500000000000E+02"),
            )
        },
    );
    let line = line_of(&dir.join(BLADE), row);
    assert!(
        msg.contains(&format!("{BLADE}:{line}:"))
            && msg.contains("table row 4")
            && msg.contains("found 3"),
        "{msg}"
    );
}

#[test]
fn a_wrong_station_count_names_the_count_field() {
    let (msg, _) = error_with(
        "count",
        |t| t,
        |t| replace_line(&t, "NBlInpSt", "         50   NBlInpSt    - Number"),
    );
    assert!(
        msg.contains(BLADE) && msg.contains("NBlInpSt") && msg.contains("50 table rows"),
        "{msg}"
    );
}

#[test]
fn a_duplicated_field_names_both_lines() {
    let (msg, dir) = error_with(
        "duplicate",
        |t| {
            replace_line(
                &t,
                "HubCM",
                "          0   HubCM\n    56780   HubMass     - again",
            )
        },
        |t| t,
    );
    let first = line_of(&dir.join(MAIN), "HubMass");
    assert!(
        msg.contains("`HubMass` is given twice") && msg.contains(&format!("first on line {first}")),
        "{msg}"
    );
}

#[test]
fn out_of_range_and_unit_errors_name_the_rule() {
    let (msg, _) = error_with(
        "hubrad",
        |t| replace_line(&t, "HubRad", "        70   HubRad      - root"),
        |t| t,
    );
    assert!(
        msg.contains("`HubRad` = 70") && msg.contains("< TipRad"),
        "{msg}"
    );
    let (msg, _) = error_with(
        "precone",
        |t| replace_line(&t, "PreCone(2)", "   -3.0   PreCone(2)  - cone"),
        |t| t,
    );
    assert!(
        msg.contains("`PreCone(2)`") && msg.contains("identical blades"),
        "{msg}"
    );
    let (msg, dir) = error_with(
        "unit",
        |t| t,
        |t| {
            replace_line(&t, "(deg)", "          (-)                   (rad)                 (kg/m)                 (Nm^2)                  (Nm^2)")
        },
    );
    let line = line_of(&dir.join(BLADE), "(rad)");
    assert!(
        msg.contains(&format!("{BLADE}:{line}:"))
            && msg.contains("`StrcTwst` = (rad)")
            && msg.contains("(deg)"),
        "{msg}"
    );
}

/// A station that breaks a rule of the blade (here the span order) names the line of
/// its table row, not only the station index.
#[test]
fn a_bad_station_names_its_row_line() {
    // station 5 (the 6th row) moved inboard of station 4 (span 0.05203)
    let row = "   0.0300000    13.3080000   592.4960000   1.078240E+10   1.485850E+10";
    let (msg, dir) = error_with(
        "fract",
        |t| t,
        |t| {
            let sixth = t.lines().nth(21).unwrap().to_string();
            assert!(sixth.trim_start().starts_with("6.829"), "{sixth}");
            replace_line(&t, &sixth, row)
        },
    );
    let line = line_of(&dir.join(BLADE), row);
    assert_eq!(
        msg,
        format!(
            "{}:{line}: the imported blade is invalid: blade.stations[5].span: stations must be in strictly ascending span order, got 0.03",
            dir.join(BLADE).display()
        )
    );
}
