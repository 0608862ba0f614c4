//! BModes blade decks: the `.bmi` main file and its section-property file
//! (Bir, *User's Guide to BModes*, NREL, 2007; the format pyBModes reads too).
//!
//! # Section-property file → [`Station`]
//! | column | unit | our field | conversion |
//! |---|---|---|---|
//! | `sec_loc` | − | `span` | as is |
//! | `str_tw` | deg, + toward feather | `twist` | −str_tw·π/180 |
//! | `tw_iner` | deg | — | the rotary inertias are turned from the inertia axes (tw_iner) to the structural axes (str_tw); their product is dropped and its size noted |
//! | `mass_den` | kg/m | `mass_per_length` | × `sec_mass_mult` |
//! | `flp_iner`, `edge_iner` | kg·m | `flap_inertia`, `edge_inertia` | × `flp_iner_mult`, `lag_iner_mult` |
//! | `flp_stff`, `edge_stff`, `tor_stff` | N·m² | `ei_flap`, `ei_edge`, `gj` | × the stiffness multipliers |
//! | `axial_stff` | N | `ea` | × `axial_stff_mult` |
//! | `cg_offst`, `sc_offst`, `tc_offst` | m, chordwise, + toward the trailing edge | `mass_offset`, `shear_centre_offset`, `tension_centre_offset` | `[−offset·mult, 0]` |
//!
//! The offsets are chordwise only in BModes. We take them positive toward the trailing
//! edge: BModes negates the wind-turbine-blade offsets and twist into its internal
//! (UMARC, helicopter) convention, and pyBModes writes windIO's chordwise mass offset
//! into `cg_offst` unchanged. The vendored deck has zero offsets, so no test exercises
//! this sign.
//!
//! # Main file → [`RotorDeck`] and tip mass
//! `rot_rpm` (or `romg`) × `rpm_mult` [rpm] → `rotor_speed`; `radius`, `hub_rad` [m]
//! (along the coned blade axis) → `tip_radius`, `hub_radius`, blade length the
//! difference; `precone` [deg, + tip downwind] → `precone`; `bl_thp` [deg, + toward
//! feather] → `pitch` = −bl_thp; `el_loc` → `element_boundaries`. Only blades
//! (`beam_type = 1`) with a cantilevered root (`hub_conn = 1`) and isotropic sections
//! (`id_mat = 1`) are read. The tip mass `tip_mass` at `cm_loc` (chordwise, + toward the
//! trailing edge) and `cm_axial` (spanwise) with inertias `ixx_tip` (lag, about the
//! flapwise axis), `iyy_tip` (flap, about the chordwise axis), `izz_tip` (torsion) about
//! the tip-section axes becomes a [`TipMass`] whose inertias are moved to its own mass
//! centre by the parallel-axis theorem; products of inertia are not supported.

use super::text::{tokens, unit_key, Keywords, Table, TextFile};
use super::{checked, sibling, ImportError, RotorDeck, DEG, RPM};
use crate::model::blade_structure::{BladeStructure, Station, TipMass};
use std::path::Path;

/// The section-property columns in BModes' fixed order with their units (reduced by
/// [`unit_key`]).
const COLUMNS: [(&str, &str); 13] = [
    ("sec_loc", "(-)"),
    ("str_tw", "(deg)"),
    ("tw_iner", "(deg)"),
    ("mass_den", "(kg/m)"),
    ("flp_iner", "(kgm)"),
    ("edge_iner", "(kgm)"),
    ("flp_stff", "(nm^2)"),
    ("edge_stff", "(nm^2)"),
    ("tor_stff", "(nm^2)"),
    ("axial_stff", "(n)"),
    ("cg_offst", "(m)"),
    ("sc_offst", "(m)"),
    ("tc_offst", "(m)"),
];

/// The property multipliers of the main file, in [`COLUMNS`] order from `mass_den`
/// (the offsets share one multiplier each).
const MULTIPLIERS: [&str; 10] = [
    "sec_mass_mult",
    "flp_iner_mult",
    "lag_iner_mult",
    "flp_stff_mult",
    "edge_stff_mult",
    "tor_stff_mult",
    "axial_stff_mult",
    "cg_offst_mult",
    "sc_offst_mult",
    "tc_offst_mult",
];

/// Reads a BModes blade deck: the `.bmi` main file and the section-property file it
/// names (relative to the `.bmi`).
pub fn read(bmi: &Path) -> Result<(BladeStructure, RotorDeck), ImportError> {
    let file = TextFile::read(bmi)?;
    let end = file
        .find(0, "END of Main Input")
        .unwrap_or(file.lines.len());
    let kw = Keywords::scan(&file, 0..end);
    let mut deck = RotorDeck::new(bmi);

    for (name, want, what) in [
        ("beam_type", 1, "only blades (beam_type = 1) are read; towers are not rotor blades"),
        ("hub_conn", 1, "only cantilevered roots (hub_conn = 1) are read; hinges and free roots are modelled by the rotor"),
        ("id_mat", 1, "only isotropic sections (id_mat = 1) exist in BModes"),
    ] {
        let (v, e) = kw.real(&[name])?;
        if v != want as f64 {
            return Err(ImportError::Unsupported {
                file: bmi.to_path_buf(),
                line: e.line,
                field: e.key.clone(),
                reason: format!("= {v}: {what}"),
            });
        }
    }
    let rpm = kw.real(&["rot_rpm", "romg"])?.0 * kw.real(&["rpm_mult", "romg_mult"])?.0;
    deck.rotor_speed = Some(rpm * RPM);
    let radius = kw.real_checked(&["radius"], |v| v > 0.0, "must be > 0 m")?;
    let (hub, hub_e) = kw.real(&["hub_rad"])?;
    if !(hub >= 0.0 && hub < radius) {
        return Err(kw.out_of_range(hub_e, &format!("{hub}"), "must be ≥ 0 m and < radius"));
    }
    deck.tip_radius = radius;
    deck.hub_radius = hub;
    deck.precone = kw.real(&["precone"])?.0 * DEG;
    deck.pitch = -kw.real(&["bl_thp"])?.0 * DEG;

    let tip = tip_mass(&kw)?;
    let mut mult = [1.0; 10];
    for (m, name) in mult.iter_mut().zip(MULTIPLIERS) {
        *m = kw.real_checked(&[name], |v| v >= 0.0, "must be ≥ 0")?;
    }
    deck.element_boundaries = Some(element_boundaries(&kw, end)?);
    let (name, _) = kw.string(&["sec_props_file"])?;
    let sec_path = sibling(bmi, &name);
    let (stations, notes) = read_sections(&sec_path, &mult)?;
    deck.notes.extend(notes);
    deck.notes.push(format!(
        "blade length radius − hub_rad = {:.4} m (along the coned blade axis)",
        radius - hub
    ));
    let blade = BladeStructure {
        length: radius - hub,
        stations,
        tip_mass: tip,
    };
    Ok((checked(bmi, blade)?, deck))
}

/// The tip mass of the main file, its inertias moved to its own mass centre.
fn tip_mass(kw: &Keywords) -> Result<Option<TipMass>, ImportError> {
    let (m, m_e) = kw.real(&["tip_mass"])?;
    if m < 0.0 {
        return Err(kw.out_of_range(m_e, &format!("{m}"), "must be ≥ 0 kg"));
    }
    let chord = kw.real(&["cm_loc"])?.0;
    let axial = kw.real(&["cm_axial"])?.0;
    let [ixx, iyy, izz] = [
        kw.real(&["ixx_tip"])?.0,
        kw.real(&["iyy_tip"])?.0,
        kw.real(&["izz_tip"])?.0,
    ];
    for name in ["ixy_tip", "izx_tip", "iyz_tip"] {
        let (v, e) = kw.real(&[name])?;
        if v != 0.0 {
            return Err(ImportError::Unsupported {
                file: kw.file.path.clone(),
                line: e.line,
                field: e.key.clone(),
                reason: format!("= {v}: products of inertia of the tip mass are not supported"),
            });
        }
    }
    if m == 0.0 {
        if ixx != 0.0 || iyy != 0.0 || izz != 0.0 {
            return Err(kw.out_of_range(m_e, "0", "a tip mass of 0 kg cannot have inertia"));
        }
        return Ok(None);
    }
    if chord != 0.0 && axial != 0.0 {
        return Err(ImportError::Unsupported {
            file: kw.file.path.clone(),
            line: m_e.line,
            field: "cm_loc, cm_axial".into(),
            reason: "both offsets ≠ 0 give the tip mass a product of inertia, not supported".into(),
        });
    }
    // About the tip mass's own centre: [span (izz), chordwise (iyy), flapwise (ixx)].
    let own = [
        izz - m * chord * chord,
        iyy - m * axial * axial,
        ixx - m * (chord * chord + axial * axial),
    ];
    if own
        .iter()
        .any(|v| *v < -1e-12 * (1.0 + ixx.abs() + iyy.abs() + izz.abs()))
    {
        return Err(kw.out_of_range(
            m_e,
            &format!("{m} kg at cm_loc {chord} m, cm_axial {axial} m"),
            "the tip inertias about the tip-section axes are smaller than the parallel-axis terms m·d²",
        ));
    }
    Ok(Some(TipMass {
        mass: m,
        inertia: own.map(|v| v.max(0.0)),
        offset: [axial, -chord, 0.0],
    }))
}

/// The `el_loc` list after `nselt`: nselt + 1 span fractions, ascending from 0 to 1.
fn element_boundaries(kw: &Keywords, end: usize) -> Result<Vec<f64>, ImportError> {
    let (n, e) = kw.count(&["nselt"])?;
    if n == 0 {
        return Err(kw.out_of_range(e, "0", "needs at least one element"));
    }
    let mut out = Vec::with_capacity(n + 1);
    let mut last_line = e.line;
    for i in e.line..end {
        let toks = tokens(&kw.file.lines[i]);
        let nums: Option<Vec<f64>> = toks
            .iter()
            .map(|t| super::text::parse_real(&t.text))
            .collect();
        match nums {
            Some(v) if !v.is_empty() => {
                out.extend(v);
                last_line = i + 1;
                if out.len() > n {
                    break;
                }
            }
            _ if !out.is_empty() => break,
            _ => {}
        }
    }
    let ascending = out.windows(2).all(|w| w[1] > w[0]);
    if out.len() != n + 1 {
        return Err(ImportError::Count {
            file: kw.file.path.clone(),
            line: last_line,
            field: "el_loc".into(),
            expected: format!("nselt + 1 = {} element boundaries", n + 1),
            found: format!("{}", out.len()),
        });
    }
    if out[0] != 0.0 || out[n] != 1.0 || !ascending {
        return Err(ImportError::OutOfRange {
            file: kw.file.path.clone(),
            line: last_line,
            field: "el_loc".into(),
            value: format!("{out:?}"),
            rule: "element boundaries must ascend from 0 to 1".into(),
        });
    }
    Ok(out)
}

/// Reads a BModes section-property file, applying the multipliers `mult`
/// ([`MULTIPLIERS`] order). Returns the stations and notes.
pub fn read_sections(
    path: &Path,
    mult: &[f64; 10],
) -> Result<(Vec<Station>, Vec<String>), ImportError> {
    let file = TextFile::read(path)?;
    let header = (0..file.lines.len())
        .find(|&i| {
            tokens(&file.lines[i])
                .first()
                .is_some_and(|t| t.text.eq_ignore_ascii_case("sec_loc"))
        })
        .ok_or_else(|| ImportError::Missing {
            file: path.to_path_buf(),
            field: "sec_loc".into(),
            hint: "; the column-name line of the section table".into(),
        })?;
    let kw = Keywords::scan(&file, 0..header);
    let (n, n_e) = kw.count(&["n_secs"])?;
    if n < 2 {
        return Err(kw.out_of_range(n_e, &n.to_string(), "a blade needs at least 2 stations"));
    }
    let table = Table::read(&file, header, n, "n_secs")?;
    for (k, (name, unit)) in COLUMNS.iter().enumerate() {
        match table.names.get(k) {
            Some(got) if got.eq_ignore_ascii_case(name) => {}
            got => {
                return Err(ImportError::Unsupported {
                    file: path.to_path_buf(),
                    line: header + 1,
                    field: got.cloned().unwrap_or_default(),
                    reason: format!(
                        "column {} must be `{name}` (BModes' fixed column order)",
                        k + 1
                    ),
                })
            }
        }
        if unit_key(&table.units[k]) != unit_key(unit) {
            return Err(ImportError::OutOfRange {
                file: path.to_path_buf(),
                line: header + 2,
                field: name.to_string(),
                value: table.units[k].clone(),
                rule: format!("unit must be {unit}"),
            });
        }
    }
    let mut notes = Vec::new();
    let mut worst_product = 0.0_f64;
    let mut stations = Vec::with_capacity(n);
    for (line, r) in &table.rows {
        for (k, (name, _)) in COLUMNS.iter().enumerate().skip(3).take(7) {
            let inertia = k == 4 || k == 5;
            let ok = if inertia { r[k] >= 0.0 } else { r[k] > 0.0 };
            if !ok {
                return Err(ImportError::OutOfRange {
                    file: path.to_path_buf(),
                    line: *line,
                    field: name.to_string(),
                    value: format!("{}", r[k]),
                    rule: if inertia {
                        "must be ≥ 0"
                    } else {
                        "must be > 0"
                    }
                    .into(),
                });
            }
        }
        // Rotary inertias from the inertia axes (tw_iner) to the structural ones (str_tw).
        let d = (r[2] - r[1]) * DEG;
        let (c, s) = (d.cos(), d.sin());
        let (i_f, i_e) = (r[4] * mult[1], r[5] * mult[2]);
        let product = (i_e - i_f) * s * c;
        if i_f + i_e > 0.0 {
            worst_product = worst_product.max(product.abs() / (i_f + i_e));
        }
        stations.push(Station {
            span: r[0],
            mass_per_length: r[3] * mult[0],
            flap_inertia: i_f * c * c + i_e * s * s,
            edge_inertia: i_f * s * s + i_e * c * c,
            ei_flap: r[6] * mult[3],
            ei_edge: r[7] * mult[4],
            gj: r[8] * mult[5],
            ea: r[9] * mult[6],
            twist: -r[1] * DEG,
            mass_offset: [-r[10] * mult[7], 0.0],
            shear_centre_offset: [-r[11] * mult[8], 0.0],
            tension_centre_offset: [-r[12] * mult[9], 0.0],
        });
    }
    if worst_product > 0.0 {
        notes.push(format!(
            "{}: tw_iner ≠ str_tw; the rotary-inertia product in the structural axes is dropped \
             (at most {:.2e} of flp_iner + edge_iner)",
            path.display(),
            worst_product
        ));
    }
    Ok((stations, notes))
}
