//! OpenFAST ElastoDyn decks: the main file (rotor, hub, drivetrain) and the blade file
//! (distributed properties).
//!
//! # Blade file → [`Station`]
//! | column | unit | our field | conversion |
//! |---|---|---|---|
//! | `BlFract` | − | `span` | as is |
//! | `StrcTwst` | deg, + toward feather | `twist` | −StrcTwst·π/180 |
//! | `BMassDen` | kg/m | `mass_per_length` | × `AdjBlMs` |
//! | `FlpStff` | N·m² | `ei_flap` | × `AdjFlSt` |
//! | `EdgStff` | N·m² | `ei_edge` | × `AdjEdSt` |
//! | `GJStff`, `EAStff` (older files) | N·m², N | `gj`, `ea` | see [`TorsionAxial`] |
//! | `FlpIner`, `EdgIner` (older files) | kg·m | `flap_inertia`, `edge_inertia` | as is; 0 when absent |
//! | `FlpcgOf`, `EdgcgOf` (older files) | m | `mass_offset` | `[−EdgcgOf, FlpcgOf]` (edgewise + toward the trailing edge) |
//! | `FlpEAOf`, `EdgEAOf` (older files) | m | `tension_centre_offset` | `[−EdgEAOf, FlpEAOf]` |
//! | `PitchAxis`, `AeroCent` | − | — | aerodynamic only, ignored |
//! | `Alpha`, `PrecrvRef`, `PreswpRef` | −, m, m | — | must be 0 (bend–twist coupling, prebend, sweep are not modelled) |
//!
//! ElastoDyn's blade carries neither torsion nor axial stretch, nor rotary inertia:
//! current blade files have no GJ, EA, FlpIner or EdgIner. The rotary inertias are then
//! 0 (what ElastoDyn itself uses); GJ and EA are never invented: they come from the
//! file, from a BModes deck of the same blade, or from explicit rigidity factors the
//! caller chooses ([`TorsionAxial`]). The modal stiffness tuners `FlStTunr` and the
//! damping ratios have no finite-element equivalent; they are reported in the notes.
//!
//! # Main file → [`RotorDeck`]
//! | field | unit | our field |
//! |---|---|---|
//! | `NumBl` | − | `blades` |
//! | `TipRad`, `HubRad` | m | `tip_radius`, `hub_radius`; blade length TipRad − HubRad |
//! | `PreCone(i)` | deg, + tip downwind | `precone` (rad); all blades equal |
//! | `BlPitch(i)` | deg, + toward feather | `pitch` = −BlPitch (rad); all blades equal |
//! | `RotSpeed` | rpm | `rotor_speed` (rad/s) |
//! | `HubMass`, `HubIner`, `HubCM` | kg, kg·m², m (+ downwind) | `hub` |
//! | `GBRatio`, `GBoxEff` (%), `GenIner` (HSS), `DTTorSpr`, `DTTorDmp`, `GenDOF`, `DrTrDOF` | | `drivetrain` |
//! | `TipMass(i)` | kg | the blade's point tip mass |
//! | `BldFile(i)` | path | the blade file, relative to the main file; all blades equal |
//! | `FlapDOF1` … `PtfmYDOF` | flag | `dofs`: applied, ignored or refused by a rotor-level import, see [`super::elastodyn_dofs`] |

use super::bmodes;
use super::elastodyn_dofs::DofSwitches;
use super::text::{unit_key, Entry, Keywords, Table, TextFile};
use super::{checked, sibling, DrivetrainDeck, HubDeck, ImportError, RotorDeck, DEG, RPM};
use crate::model::blade_structure::{BladeStructure, Station, TipMass};
use std::path::{Path, PathBuf};

/// Where the blade's torsional stiffness GJ and axial stiffness EA come from, since
/// current ElastoDyn blade files do not carry them.
#[derive(Clone, Debug, PartialEq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case", deny_unknown_fields)]
pub enum TorsionAxial {
    /// The `GJStff` and `EAStff` columns of the blade file (FAST v7-era files); an error
    /// naming the file when they are absent.
    #[default]
    FromFile,
    /// Explicit rigidity factors on the larger bending stiffness of each station:
    /// GJ = `gj_factor`·max(EI_flap, EI_edge) [N·m²] and
    /// EA = `ea_factor`·max(EI_flap, EI_edge) / (1 m²) [N]. pyBModes' ElastoDyn adapter
    /// uses 100 and 10⁶ ([`TorsionAxial::PYBMODES`]).
    Factors { gj_factor: f64, ea_factor: f64 },
    /// GJ and EA of a BModes deck of the same blade (its `.bmi` main file), linear in
    /// span between its stations.
    Bmodes { path: PathBuf },
}

impl TorsionAxial {
    /// pyBModes' (v1.19) ElastoDyn convention: GJ = 100·max EI, EA = 10⁶·max EI / m².
    pub const PYBMODES: TorsionAxial = TorsionAxial::Factors {
        gj_factor: 100.0,
        ea_factor: 1.0e6,
    };
}

/// Options of the ElastoDyn reader.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct ElastoDynOptions {
    pub torsion_axial: TorsionAxial,
}

/// Reads an ElastoDyn main file and the blade file it names.
pub fn read(
    main: &Path,
    options: &ElastoDynOptions,
) -> Result<(BladeStructure, RotorDeck), ImportError> {
    let file = TextFile::read(main)?;
    let kw = Keywords::scan(&file, 0..file.lines.len());
    let mut deck = RotorDeck::new(main);

    let (nb, nb_entry) = kw.count(&["NumBl"])?;
    if nb == 0 {
        return Err(kw.out_of_range(nb_entry, "0", "a rotor needs at least one blade"));
    }
    deck.blades = Some(nb);
    let tip = kw.real_checked(&["TipRad"], |v| v > 0.0, "must be > 0 m")?;
    let (hub_r, hub_entry) = kw.real(&["HubRad"])?;
    if !(hub_r >= 0.0 && hub_r < tip) {
        return Err(kw.out_of_range(hub_entry, &format!("{hub_r}"), "must be ≥ 0 m and < TipRad"));
    }
    deck.tip_radius = tip;
    deck.hub_radius = hub_r;
    deck.precone = same_for_blades(&kw, "PreCone", nb)? * DEG;
    deck.pitch = -same_for_blades(&kw, "BlPitch", nb)? * DEG;
    deck.rotor_speed = Some(kw.real(&["RotSpeed"])?.0 * RPM);

    let non_neg = |v: f64| v >= 0.0;
    deck.hub = Some(HubDeck {
        mass: kw.real_checked(&["HubMass"], non_neg, "must be ≥ 0 kg")?,
        axial_inertia: kw.real_checked(&["HubIner"], non_neg, "must be ≥ 0 kg·m²")?,
        cm_offset: Some(kw.real(&["HubCM"])?.0),
    });
    let efficiency = kw.real_checked(
        &["GBoxEff"],
        |v| v > 0.0 && v <= 100.0,
        "must be in (0, 100] %",
    )?;
    deck.drivetrain = Some(DrivetrainDeck {
        gearbox_ratio: kw.real_checked(&["GBRatio"], |v| v > 0.0, "must be > 0")?,
        gearbox_efficiency: efficiency / 100.0,
        generator_inertia: kw.real_checked(&["GenIner"], non_neg, "must be ≥ 0 kg·m²")?,
        shaft_stiffness: kw.real_checked(&["DTTorSpr"], non_neg, "must be ≥ 0 N·m/rad")?,
        shaft_damping: kw.real_checked(&["DTTorDmp"], non_neg, "must be ≥ 0 N·m·s/rad")?,
        generator_free: kw.flag(&["GenDOF"])?,
        shaft_flexible: kw.flag(&["DrTrDOF"])?,
    });
    deck.dofs = Some(DofSwitches::read(&kw)?);
    for name in ["PBrIner", "BlPIner"] {
        // Optional: newer ElastoDyn versions dropped them.
        if kw.entry(&[&format!("{name}(1)")])?.is_none() {
            continue;
        }
        let v = same_for_blades(&kw, name, nb)?;
        if v != 0.0 {
            deck.notes.push(format!(
                "{name} = {v} kg·m² (pitch-bearing / blade pitch inertia) is not in the blade structure"
            ));
        }
    }
    let tip_mass = same_for_blades(&kw, "TipMass", nb)?;

    let mut blade_name: Option<(String, &Entry)> = None;
    for i in 1..=nb {
        let key = format!("BldFile({i})");
        let (name, e) = kw.string(&[&key, &format!("BldFile{i}")])?;
        if let Some((first, _)) = &blade_name {
            if *first != name {
                return Err(ImportError::Unsupported {
                    file: main.to_path_buf(),
                    line: e.line,
                    field: e.key.clone(),
                    reason: format!(
                        "differs from BldFile(1) = {first:?}: the rotor model takes identical blades"
                    ),
                });
            }
        } else {
            blade_name = Some((name, e));
        }
    }
    let (name, _) = blade_name.expect("NumBl ≥ 1");
    let blade_path = sibling(main, &name);
    let (mut blade, notes) = read_blade(&blade_path, tip - hub_r, options)?;
    deck.notes.extend(notes);
    if tip_mass < 0.0 {
        return Err(ImportError::OutOfRange {
            file: main.to_path_buf(),
            line: kw.entry(&["TipMass(1)"])?.map_or(0, |e| e.line),
            field: "TipMass(1)".into(),
            value: format!("{tip_mass}"),
            rule: "must be ≥ 0 kg".into(),
        });
    }
    if tip_mass > 0.0 {
        blade.tip_mass = Some(TipMass {
            mass: tip_mass,
            ..TipMass::default()
        });
    }
    deck.notes.push(format!(
        "blade length TipRad − HubRad = {:.4} m (along the coned pitch axis)",
        tip - hub_r
    ));
    Ok((checked(main, blade)?, deck))
}

/// `name(1) … name(n)`, which must agree; returns the common value.
fn same_for_blades(kw: &Keywords, name: &str, n: usize) -> Result<f64, ImportError> {
    let (first, _) = kw.real(&[&format!("{name}(1)")])?;
    for i in 2..=n {
        let (v, e) = kw.real(&[&format!("{name}({i})")])?;
        if v != first {
            return Err(ImportError::Unsupported {
                file: kw.file.path.clone(),
                line: e.line,
                field: e.key.clone(),
                reason: format!(
                    "{v} differs from {name}(1) = {first}: the rotor model takes identical blades"
                ),
            });
        }
    }
    Ok(first)
}

/// One recognised blade-file column: its name, accepted units (reduced by
/// [`unit_key`]), whether it is required.
struct Column {
    name: &'static str,
    units: &'static [&'static str],
    required: bool,
}

const COLUMNS: &[Column] = &[
    Column {
        name: "BlFract",
        units: &["(-)", "()"],
        required: true,
    },
    Column {
        name: "PitchAxis",
        units: &["(-)", "()"],
        required: false,
    },
    Column {
        name: "AeroCent",
        units: &["(-)", "()"],
        required: false,
    },
    Column {
        name: "StrcTwst",
        units: &["(deg)"],
        required: true,
    },
    Column {
        name: "BMassDen",
        units: &["(kg/m)"],
        required: true,
    },
    Column {
        name: "FlpStff",
        units: &["(nm^2)", "(nm2)"],
        required: true,
    },
    Column {
        name: "EdgStff",
        units: &["(nm^2)", "(nm2)"],
        required: true,
    },
    Column {
        name: "GJStff",
        units: &["(nm^2)", "(nm2)"],
        required: false,
    },
    Column {
        name: "EAStff",
        units: &["(n)"],
        required: false,
    },
    Column {
        name: "Alpha",
        units: &["(-)", "()"],
        required: false,
    },
    Column {
        name: "FlpIner",
        units: &["(kgm)"],
        required: false,
    },
    Column {
        name: "EdgIner",
        units: &["(kgm)"],
        required: false,
    },
    Column {
        name: "PrecrvRef",
        units: &["(m)"],
        required: false,
    },
    Column {
        name: "PreswpRef",
        units: &["(m)"],
        required: false,
    },
    Column {
        name: "FlpcgOf",
        units: &["(m)"],
        required: false,
    },
    Column {
        name: "EdgcgOf",
        units: &["(m)"],
        required: false,
    },
    Column {
        name: "FlpEAOf",
        units: &["(m)"],
        required: false,
    },
    Column {
        name: "EdgEAOf",
        units: &["(m)"],
        required: false,
    },
];

/// Reads an ElastoDyn blade file for a blade of `length` [m] (TipRad − HubRad of the
/// main file). Returns the blade (no tip mass: that is in the main file) and notes.
pub fn read_blade(
    path: &Path,
    length: f64,
    options: &ElastoDynOptions,
) -> Result<(BladeStructure, Vec<String>), ImportError> {
    let file = TextFile::read(path)?;
    let marker = file
        .find(0, "DISTRIBUTED BLADE PROPERTIES")
        .ok_or_else(|| ImportError::Missing {
            file: path.to_path_buf(),
            field: "DISTRIBUTED BLADE PROPERTIES".into(),
            hint: "; the section rule that precedes the property table".into(),
        })?;
    let kw = Keywords::scan(&file, 0..marker);
    let (n, n_entry) = kw.count(&["NBlInpSt"])?;
    if n < 2 {
        return Err(kw.out_of_range(n_entry, &n.to_string(), "a blade needs at least 2 stations"));
    }
    let positive = |v: f64| v > 0.0;
    let adj_m = kw.real_checked(&["AdjBlMs"], positive, "must be > 0")?;
    let adj_f = kw.real_checked(&["AdjFlSt"], positive, "must be > 0")?;
    let adj_e = kw.real_checked(&["AdjEdSt"], positive, "must be > 0")?;
    let mut notes = vec![format!(
        "{}: BMassDen × AdjBlMs = {adj_m}, FlpStff × AdjFlSt = {adj_f}, EdgStff × AdjEdSt = {adj_e}",
        path.display()
    )];
    for name in ["FlStTunr(1)", "FlStTunr(2)"] {
        if let Some(e) = kw.entry(&[name])? {
            if let Ok((v, _)) = kw.real(&[name]) {
                if v != 1.0 {
                    notes.push(format!(
                        "{name} = {v} (line {}) ignored: ElastoDyn's modal stiffness tuner has no finite-element equivalent",
                        e.line
                    ));
                }
            }
        }
    }
    let header = (marker + 1..file.lines.len())
        .find(|&i| !file.lines[i].trim().is_empty())
        .ok_or_else(|| ImportError::Missing {
            file: path.to_path_buf(),
            field: "BlFract".into(),
            hint: "; the column-name line of the property table".into(),
        })?;
    let table = Table::read(&file, header, n, "NBlInpSt")?;
    let col = |name: &str| table.column(name);
    for (k, name) in table.names.iter().enumerate() {
        let Some(c) = COLUMNS.iter().find(|c| c.name.eq_ignore_ascii_case(name)) else {
            return Err(ImportError::Unsupported {
                file: path.to_path_buf(),
                line: header + 1,
                field: name.clone(),
                reason: "unknown blade-property column (its physics would be dropped)".into(),
            });
        };
        if !c
            .units
            .iter()
            .any(|u| unit_key(u) == unit_key(&table.units[k]))
        {
            return Err(ImportError::OutOfRange {
                file: path.to_path_buf(),
                line: header + 2,
                field: name.clone(),
                value: table.units[k].clone(),
                rule: format!("unit must be {}", c.units[0]),
            });
        }
    }
    for c in COLUMNS.iter().filter(|c| c.required) {
        if col(c.name).is_none() {
            return Err(ImportError::Missing {
                file: path.to_path_buf(),
                field: c.name.into(),
                hint: format!("; a column of the property table (line {})", header + 1),
            });
        }
    }
    for name in ["Alpha", "PrecrvRef", "PreswpRef"] {
        if let Some(k) = col(name) {
            if let Some((line, row)) = table.rows.iter().find(|(_, r)| r[k] != 0.0) {
                return Err(ImportError::Unsupported {
                    file: path.to_path_buf(),
                    line: *line,
                    field: name.into(),
                    reason: format!(
                        "{} ≠ 0: bend–twist coupling, prebend and sweep are not modelled by the straight Euler–Bernoulli blade",
                        row[k]
                    ),
                });
            }
        }
    }
    let get = |row: &[f64], name: &str| col(name).map_or(0.0, |k| row[k]);
    let mut stations = Vec::with_capacity(n);
    for (line, row) in &table.rows {
        let s = Station {
            span: get(row, "BlFract"),
            mass_per_length: get(row, "BMassDen") * adj_m,
            flap_inertia: get(row, "FlpIner"),
            edge_inertia: get(row, "EdgIner"),
            ei_flap: get(row, "FlpStff") * adj_f,
            ei_edge: get(row, "EdgStff") * adj_e,
            gj: get(row, "GJStff"),
            ea: get(row, "EAStff"),
            twist: -get(row, "StrcTwst") * DEG,
            mass_offset: [-get(row, "EdgcgOf"), get(row, "FlpcgOf")],
            shear_centre_offset: [0.0; 2],
            tension_centre_offset: [-get(row, "EdgEAOf"), get(row, "FlpEAOf")],
        };
        for (name, v) in [
            ("BMassDen", s.mass_per_length),
            ("FlpStff", s.ei_flap),
            ("EdgStff", s.ei_edge),
        ] {
            if !(v > 0.0) {
                return Err(ImportError::OutOfRange {
                    file: path.to_path_buf(),
                    line: *line,
                    field: name.into(),
                    value: format!("{v}"),
                    rule: "must be > 0".into(),
                });
            }
        }
        stations.push(s);
    }
    if col("FlpIner").is_none() && col("EdgIner").is_none() {
        notes.push("no FlpIner/EdgIner columns: rotary inertia 0, as in ElastoDyn".into());
    }
    torsion_axial(path, header, &table, &mut stations, options, &mut notes)?;
    let blade = BladeStructure {
        length,
        stations,
        tip_mass: None,
    };
    Ok((checked(path, blade)?, notes))
}

/// Fills GJ and EA of `stations` according to the options.
fn torsion_axial(
    path: &Path,
    header: usize,
    table: &Table,
    stations: &mut [Station],
    options: &ElastoDynOptions,
    notes: &mut Vec<String>,
) -> Result<(), ImportError> {
    match &options.torsion_axial {
        TorsionAxial::FromFile => {
            if table.column("GJStff").is_none() || table.column("EAStff").is_none() {
                return Err(ImportError::Missing {
                    file: path.to_path_buf(),
                    field: "GJStff/EAStff".into(),
                    hint: format!(
                        "; the property table (line {}) has no torsion/axial columns (ElastoDyn models neither): \
                         give GJ and EA by rigidity factors or a BModes deck of the same blade",
                        header + 1
                    ),
                });
            }
        }
        TorsionAxial::Factors {
            gj_factor,
            ea_factor,
        } => {
            if !(gj_factor.is_finite()
                && *gj_factor > 0.0
                && ea_factor.is_finite()
                && *ea_factor > 0.0)
            {
                return Err(ImportError::OutOfRange {
                    file: path.to_path_buf(),
                    line: header + 1,
                    field: "torsion_axial".into(),
                    value: format!("gj_factor = {gj_factor}, ea_factor = {ea_factor}"),
                    rule: "rigidity factors must be finite and > 0".into(),
                });
            }
            for s in stations.iter_mut() {
                let ei = s.ei_flap.max(s.ei_edge);
                s.gj = gj_factor * ei;
                s.ea = ea_factor * ei;
            }
            notes.push(format!(
                "GJ = {gj_factor}·max(EI_flap, EI_edge), EA = {ea_factor}·max(EI)/m² (rigidity factors chosen by the caller; \
                 not in the ElastoDyn file)"
            ));
        }
        TorsionAxial::Bmodes { path: bmi } => {
            let (other, _) = bmodes::read(bmi)?;
            for s in stations.iter_mut() {
                let p = other.at(s.span);
                s.gj = p.gj;
                s.ea = p.ea;
            }
            notes.push(format!(
                "GJ and EA from the BModes deck {} (linear in span between its stations)",
                bmi.display()
            ));
        }
    }
    Ok(())
}
