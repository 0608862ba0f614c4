//! Imported decks in study files: `blade = { elastodyn | windio | bmodes = "…" }` and
//! the rotor-level `model.elastodyn`; paths relative to the study file; the deck's
//! values as defaults under the study's own fields; errors naming the study field and
//! the deck's file, line and field.

#[path = "common/import.rs"]
mod import;

use import::{edited_copy, line_of, replace_line, turbine};
use rotorfrm::import::{read_elastodyn, ElastoDynOptions, TorsionAxial};
use rotorfrm::model::blade_mesh::{CentreOffsets, Mesh};
use rotorfrm::model::rotor::{Blade, RootFreedom, RotorParams};
use rotorfrm::study::description::StudySpec;
use std::path::{Path, PathBuf};

const ED_MAIN: &str = "NRELOffshrBsline5MW_Onshore_ElastoDyn.dat";
const ED_BLADE: &str = "NRELOffshrBsline5MW_Blade.dat";

/// A study file path inside `studies/examples/` (it need not exist: only its
/// directory matters to the imports).
fn example_path() -> String {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("studies/examples/imports_test.toml")
        .display()
        .to_string()
}

/// A study of a rotor whose `[model]` table is `model` (TOML lines).
fn study(model: &str) -> String {
    format!("title = \"imports\"\n[model]\nkind = \"rotor\"\n{model}\n[[case]]\nsubcase = \"a\"\n")
}

const RIGID_PARTS: &str = "blades = 3\nhub = { mass = 1000.0 }\nbearing = { mass = 10.0 }\nbearing_radius = 1.5\nroot = \"locked\"\nspeed_rpm = 12.1";

fn params(text: &str, path: &str) -> RotorParams {
    let spec = StudySpec::parse(text, path).unwrap_or_else(|e| panic!("{e}"));
    spec.case_model(0).unwrap().rotor_params().unwrap().unwrap()
}

fn err(text: &str, path: &str) -> String {
    match StudySpec::parse(text, path) {
        Ok(_) => panic!("accepted:\n{text}"),
        Err(e) => e.to_string(),
    }
}

fn spanwise(p: &RotorParams) -> &rotorfrm::model::blade_mesh::SpanwiseBlade {
    match &p.blade {
        Some(Blade::Spanwise(b)) => b,
        other => panic!("not a spanwise blade: {other:?}"),
    }
}

#[test]
fn elastodyn_blade_file_relative_to_the_study() {
    let text = study(&format!(
        "{RIGID_PARTS}\nblade = {{ elastodyn = \"../turbines/nrel-5mw/{ED_BLADE}\", length = 61.5, elements = 12, torsion_axial = \"pybmodes\" }}"
    ));
    let p = params(&text, &example_path());
    let b = spanwise(&p);
    // the same stations as the reader gives through the main file
    let (direct, _) = read_elastodyn(
        &turbine("nrel-5mw").join(ED_MAIN),
        &ElastoDynOptions {
            torsion_axial: TorsionAxial::PYBMODES,
        },
    )
    .unwrap();
    assert_eq!(b.structure.stations, direct.stations);
    assert_eq!(b.structure.length, 61.5);
    assert_eq!(b.mesh, Mesh::Elements(12));
    assert_eq!(b.centre_offsets, CentreOffsets::Neglect);
    assert_eq!(p.bearing_radius, 1.5); // the study's, not a deck's
                                       // relative to the study file, not to the working directory
    let m = err(&text, "elsewhere/imports_test.toml");
    assert!(m.contains("model.blade.elastodyn"), "{m}");
    assert!(m.contains("cannot read the file"), "{m}");
}

#[test]
fn elastodyn_main_file_gives_the_rotor() {
    let text = study(&format!(
        "elastodyn = \"../turbines/nrel-5mw/{ED_MAIN}\"\nblade = {{ elements = 10, torsion_axial = \"pybmodes\" }}\ndrivetrain = {{ brake = true }}"
    ));
    let p = params(&text, &example_path());
    assert_eq!(p.blades, 3);
    assert_eq!(p.hub_mass, 56780.0);
    assert_eq!(p.hub_inertia, [115926.0, 0.0, 0.0]);
    assert_eq!(p.bearing_mass, 0.0);
    assert_eq!(p.bearing_radius, 1.5);
    assert!((p.precone + 2.5f64.to_radians()).abs() < 1e-15);
    assert!((p.speed - 12.1 * std::f64::consts::PI / 30.0).abs() < 1e-12);
    assert_eq!(p.root, RootFreedom::XAxis);
    let d = p.drivetrain.unwrap();
    assert_eq!(d.shaft_stiffness, Some(867_637_000.0));
    assert_eq!(d.gearbox_ratio, 97.0);
    assert_eq!(d.generator_inertia, 534.116);
    assert!(
        d.brake,
        "the study's field merged over the deck's drivetrain"
    );
    let b = spanwise(&p);
    assert!((b.structure.length - 61.5).abs() < 1e-12);
    assert_eq!(b.mesh, Mesh::Elements(10));
    // the study's own fields win over the deck's
    let text = text.replace(
        "drivetrain = { brake = true }",
        "blades = 4\nroot = \"locked\"\nbearing_radius = 2.0\nspeed_rpm = 5.0",
    );
    let p = params(&text, &example_path());
    assert_eq!(
        (p.blades, p.root, p.bearing_radius),
        (4, RootFreedom::Locked, 2.0)
    );
    assert!((p.speed - 5.0 * std::f64::consts::PI / 30.0).abs() < 1e-12);
}

#[test]
fn windio_and_bmodes_blades() {
    let text = study(&format!(
        "{RIGID_PARTS}\nblade = {{ windio = \"../turbines/iea-15-240-rwt/IEA-15-240-RWT.yaml\", elements = 8 }}"
    ));
    let p = params(&text, &example_path());
    let b = spanwise(&p);
    assert!(
        (b.structure.length - 117.0).abs() < 1.0,
        "{}",
        b.structure.length
    );
    assert!(b.structure.stations.len() > 10);
    // BModes: the deck's el_loc is the mesh when the study gives none
    let text = study(&format!(
        "{RIGID_PARTS}\nblade = {{ bmodes = \"../turbines/bmodes-uniform-blade/uniform_blade.bmi\" }}"
    ));
    let p = params(&text, &example_path());
    match &spanwise(&p).mesh {
        Mesh::Nodes(n) => assert_eq!(n.len(), 21),
        m => panic!("{m:?}"),
    }
    let text = text.replace(".bmi\" }", ".bmi\", elements = 4 }");
    assert_eq!(
        spanwise(&params(&text, &example_path())).mesh,
        Mesh::Elements(4)
    );
}

#[test]
fn case_overrides_merge_with_the_imported_blade() {
    let text = format!(
        "title = \"t\"\n[model]\nkind = \"rotor\"\n{RIGID_PARTS}\nblade = {{ windio = \"../turbines/iea-15-240-rwt/IEA-15-240-RWT.yaml\", elements = 8 }}\n[[case]]\nsubcase = \"a\"\n[[case]]\nsubcase = \"b\"\nmodel = {{ blade = {{ elements = 5 }} }}\n[[case]]\nsubcase = \"c\"\nmodel = {{ blade = {{ windio = \"none.yaml\" }} }}\n"
    );
    let m = err(&text, &example_path());
    assert!(m.contains("case[2].model.blade.windio"), "{m}");
    let ok = text[..text.find("[[case]]\nsubcase = \"c\"").unwrap()].to_string();
    let spec = StudySpec::parse(&ok, &example_path()).unwrap();
    let p = spec.case_model(1).unwrap().rotor_params().unwrap().unwrap();
    assert_eq!(spanwise(&p).mesh, Mesh::Elements(5));
}

#[test]
fn bad_study_fields_name_the_field() {
    let blade = |fields: &str| study(&format!("{RIGID_PARTS}\nblade = {{ {fields} }}"));
    let ed = format!("\"../turbines/nrel-5mw/{ED_BLADE}\"");
    let cases = [
        (
            blade(&format!("elastodyn = {ed}, elements = 4")),
            "model.blade.length",
            "holds no blade length",
        ),
        (
            blade(&format!(
                "elastodyn = {ed}, length = 61.5, elements = 4, torsion_axial = \"guess\""
            )),
            "model.blade.torsion_axial",
            "unknown choice `guess`",
        ),
        (
            blade(&format!(
                "elastodyn = {ed}, length = 61.5, elements = 4, torsion_axial = {{ gj_factor = 100.0 }}"
            )),
            "model.blade.torsion_axial.ea_factor",
            "required field is missing",
        ),
        (
            blade(&format!(
                "elastodyn = {ed}, windio = \"x.yaml\", length = 61.5, elements = 4"
            )),
            "model.blade.windio",
            "give one deck",
        ),
        (
            blade("windio = \"../turbines/iea-15-240-rwt/IEA-15-240-RWT.yaml\", elements = 4, torsion_axial = \"pybmodes\""),
            "model.blade.torsion_axial",
            "applies to ElastoDyn blades",
        ),
        (
            blade("windio = \"../turbines/iea-15-240-rwt/IEA-15-240-RWT.yaml\", elements = 4, section = { kind = \"rectangle\", chord = 1.0, thickness = 0.1 }"),
            "model.blade.section",
            "not both",
        ),
        (
            blade("windio = 3, elements = 4"),
            "model.blade.windio",
            "must be a path",
        ),
        (
            blade("length = 5.0, elements = 4, torsion_axial = \"pybmodes\", section = { kind = \"rectangle\", chord = 1.0, thickness = 0.1 }"),
            "model.blade.torsion_axial",
            "applies to an imported ElastoDyn blade",
        ),
        (
            // the 5-MW blade file has no GJ/EA columns: the default `from-file` says so
            blade(&format!("elastodyn = {ed}, length = 61.5, elements = 4")),
            "model.blade.elastodyn",
            "GJStff",
        ),
        (
            // a device is refused before anything is read
            blade("windio = \"/dev/zero\", elements = 4"),
            "model.blade.windio",
            "not a regular file",
        ),
        (
            study("elastodyn = \"/dev/zero\""),
            "model.elastodyn",
            "not a regular file",
        ),
        (
            blade("bmodes = \"../turbines/none.bmi\", elements = 4"),
            "model.blade.bmodes",
            "none.bmi: cannot read the file",
        ),
    ];
    for (text, field, rule) in cases {
        let m = err(&text, &example_path());
        assert!(
            m.starts_with(&format!("{field}: ")) && m.contains(rule),
            "want `{field}` … `{rule}`, got: {m}"
        );
    }
}

#[test]
fn a_bad_deck_names_the_study_field_and_the_decks_line() {
    let dir: PathBuf = edited_copy(
        "nrel-5mw",
        &[ED_MAIN, ED_BLADE],
        "study-bad-deck",
        |n, t| {
            if n == ED_MAIN {
                replace_line(&t, "TipRad", "      sixty   TipRad      - broken")
            } else {
                t
            }
        },
    );
    let main = dir.join(ED_MAIN);
    let line = line_of(&main, "TipRad");
    let text = study(&format!(
        "elastodyn = \"{}\"\nblade = {{ elements = 4, torsion_axial = \"pybmodes\" }}",
        main.display()
    ));
    let m = err(&text, "anywhere.toml");
    assert!(m.starts_with("model.elastodyn: "), "{m}");
    assert!(
        m.contains(&format!("{}:{line}: field `TipRad`", main.display())),
        "{m}"
    );
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn example_studies_run_coarse() {
    use rotorfrm::analysis::AnalysisOptions;
    use rotorfrm::run::study::{parse, run};
    use rotorfrm::run::PointOutputs;
    for (file, fine, count) in [
        ("nrel5mw_campbell.toml", "elements = 20", "count = 16"),
        ("iea15_campbell.toml", "elements = 30", "count = 8"),
    ] {
        let path = Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("studies/examples")
            .join(file);
        let text = std::fs::read_to_string(&path).unwrap();
        assert!(text.contains(fine) && text.contains(count), "{file}");
        let coarse = text
            .replace(fine, "elements = 4")
            .replace(count, "count = 2");
        let name = path.display().to_string();
        let spec = parse(&coarse, &name).unwrap_or_else(|e| panic!("{e}"));
        let r = run(
            spec,
            &name,
            &AnalysisOptions::default(),
            PointOutputs::default(),
        )
        .unwrap_or_else(|e| panic!("{e}"));
        // two cases × two speeds; free generator: the free rotation pair is zero;
        // braked: it is the drivetrain torsion mode, an oscillation
        assert_eq!(r.runs.len(), 4);
        // every row says what the deck readers did (results.json `import_notes`)
        let want: &[&str] = if file.starts_with("nrel") {
            &[
                "NRELOffshrBsline5MW_Onshore_ElastoDyn.dat: FlapDOF1 = True, FlapDOF2 = True, EdgeDOF = True ignored: they select ElastoDyn's assumed blade mode shapes; the finite-element blade has all its bending modes",
                "NRELOffshrBsline5MW_Onshore_ElastoDyn.dat: YawDOF, TwFADOF1, TwFADOF2, TwSSDOF1, TwSSDOF2 ignored: no nacelle, tower or platform is modelled; the rotor turns on a fixed support",
                "NRELOffshrBsline5MW_Onshore_ElastoDyn.dat: GenDOF = True (the deck): the generator turns freely (a study's `drivetrain.brake = true` still brakes it)",
            ]
        } else {
            &["IEA-15-240-RWT.yaml: elastic couplings dropped"]
        };
        for (case, run) in &r.runs {
            let notes = &run.result.import_notes;
            for w in want {
                assert!(
                    notes.iter().any(|n| n.starts_with(w)),
                    "{file} case {case}: no note `{w}` in {notes:#?}"
                );
            }
        }
        for (case, run) in &r.runs {
            let fr = &run.result.free_rotation;
            assert_eq!(fr.len(), 2, "{file} case {case}");
            let im = fr.iter().map(|z| z.0[1].abs()).fold(0.0, f64::max);
            if *case == 0 {
                assert!(im < 1e-6, "{file}: free generator {fr:?}");
            } else {
                assert!(im > 1.0, "{file}: braked {fr:?}");
            }
        }
    }
}

#[test]
fn the_strain_check_follows_the_imported_span() {
    // the IEA-15 blade at rated speed is fine (its tip EA is 100× below the root's, so
    // a check with the root's ρA against the tip's EA would refuse it) ...
    let text = study(&format!(
        "{RIGID_PARTS}\nblade = {{ windio = \"../turbines/iea-15-240-rwt/IEA-15-240-RWT.yaml\", elements = 8 }}"
    ))
    .replace("speed_rpm = 12.1", "speed_rpm = 7.56");
    params(&text, &example_path());
    // ... and at 1000 rpm it is stretched beyond the small-strain beam
    let m = err(
        &text.replace("speed_rpm = 7.56", "speed_rpm = 1000.0"),
        &example_path(),
    );
    assert!(m.contains("would stretch the blade by ε = N/EA"), "{m}");
}
