//! Imported blades and rotors in a study file: `blade = { elastodyn = "…_Blade.dat",
//! elements = 40 }`, `blade = { windio = "….yaml" }`, `blade = { bmodes = "….bmi" }`
//! and, at the rotor level, `model = { kind = "rotor", elastodyn = "…_ElastoDyn.dat" }`
//! (also `windio`, `bmodes`). Paths are relative to the study file's directory.
//!
//! An import is an *expansion* of the model table before it is read: the deck's values
//! become defaults of the fields they describe (`blade.length`, `blade.stations`,
//! `blade.nodes` from a BModes `el_loc`, `tip_mass`; at the rotor level also `blades`,
//! `hub`, `bearing`, `bearing_radius`, `precone`, `pitch`, `drivetrain`, `speed`), and
//! every field the study gives itself wins over the deck's. Decks are read once per
//! study ([`DeckCache`]); a deck's errors name the study field and the deck's file,
//! line and field.
//!
//! ```toml
//! [model]
//! kind = "rotor"
//! elastodyn = "../turbines/nrel-5mw/NRELOffshrBsline5MW_Onshore_ElastoDyn.dat"
//! root = "x-axis"
//! blade = { elements = 30, torsion_axial = "pybmodes" }
//! drivetrain = { brake = true }          # merged over the deck's drivetrain
//! elastodyn_dofs = { DrTrDOF = false }   # overrides the deck's switch
//! ```
//!
//! ElastoDyn's degree-of-freedom switches are applied by a rotor-level import
//! ([`crate::import::elastodyn_dofs`]): `DrTrDOF False` drops the shaft spring (a rigid
//! shaft), `GenDOF False` sets `drivetrain.brake`; `elastodyn_dofs` overrides the deck's
//! switches, and the study's own `drivetrain` fields win over both.

use super::fields::{merge, type_name, FieldError};
use crate::import::elastodyn_dofs::{switch_name, switch_names};
use crate::import::{AppliedDofs, DeckSource, ElastoDynOptions, RotorDeck, TorsionAxial};
use crate::model::blade_structure::BladeStructure;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::sync::{Arc, Mutex};
use toml::{Table, Value};

/// The import keys of a blade or rotor table, in the order they are checked.
const KEYS: [&str; 3] = ["elastodyn", "windio", "bmodes"];

/// A deck read: its blade and its rotor-level data.
type Deck = (BladeStructure, RotorDeck);

/// Decks already read by a study (key: format, resolved path, torsion/axial choice).
/// Derived data: two caches always compare equal.
#[derive(Clone, Default)]
pub struct DeckCache(Arc<Mutex<BTreeMap<String, Arc<Deck>>>>);

impl PartialEq for DeckCache {
    fn eq(&self, _: &Self) -> bool {
        true
    }
}

impl std::fmt::Debug for DeckCache {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let n = self.0.lock().map_or(0, |m| m.len());
        write!(f, "DeckCache({n} decks)")
    }
}

impl DeckCache {
    fn get_or_read(
        &self,
        key: String,
        read: impl FnOnce() -> Result<Deck, String>,
    ) -> Result<Arc<Deck>, String> {
        if let Some(d) = self.0.lock().ok().and_then(|m| m.get(&key).cloned()) {
            return Ok(d);
        }
        let d = Arc::new(read()?);
        if let Ok(mut m) = self.0.lock() {
            m.insert(key, d.clone());
        }
        Ok(d)
    }
}

fn fe(rel: &str, rule: impl Into<String>) -> FieldError {
    FieldError {
        rel: rel.into(),
        rule: rule.into(),
    }
}

/// The one import key of `t` and its path, if any (two keys are an error at `prefix`).
fn import_key(t: &Table, prefix: &str) -> Result<Option<(&'static str, String)>, FieldError> {
    let given: Vec<&'static str> = KEYS.into_iter().filter(|k| t.contains_key(*k)).collect();
    match given.as_slice() {
        [] => Ok(None),
        [k] => match &t[*k] {
            Value::String(s) if !s.trim().is_empty() => Ok(Some((k, s.clone()))),
            Value::String(_) => Err(fe(&join(prefix, k), "the path is empty")),
            v => Err(fe(
                &join(prefix, k),
                format!("must be a path (a string), got {}", type_name(v)),
            )),
        },
        [a, b, ..] => Err(fe(
            &join(prefix, b),
            format!("give one deck: `{a}` and `{b}` are both given"),
        )),
    }
}

fn join(a: &str, b: &str) -> String {
    super::fields::join(a, b)
}

/// The ElastoDyn GJ/EA choice of `blade.torsion_axial`: `"from-file"` (default),
/// `"pybmodes"`, `{ gj_factor, ea_factor }` or `{ bmodes = "….bmi" }` (relative to the
/// study file).
fn torsion_axial(v: Option<&Value>, base: &Path) -> Result<TorsionAxial, FieldError> {
    const REL: &str = "blade.torsion_axial";
    const FORMS: &str = "`\"from-file\"`, `\"pybmodes\"`, `{ gj_factor = …, ea_factor = … }` or `{ bmodes = \"….bmi\" }`";
    let Some(v) = v else {
        return Ok(TorsionAxial::FromFile);
    };
    match v {
        Value::String(s) if s == "from-file" => Ok(TorsionAxial::FromFile),
        Value::String(s) if s == "pybmodes" => Ok(TorsionAxial::PYBMODES),
        Value::String(s) => Err(fe(REL, format!("unknown choice `{s}`: give {FORMS}"))),
        Value::Table(t) => {
            if let Some(p) = t.get("bmodes") {
                if t.len() > 1 {
                    return Err(fe(REL, "`bmodes` takes no other fields"));
                }
                let Value::String(p) = p else {
                    return Err(fe(&join(REL, "bmodes"), "must be a path (a string)"));
                };
                return Ok(TorsionAxial::Bmodes { path: base.join(p) });
            }
            let factor = |name: &str| -> Result<f64, FieldError> {
                let rel = join(REL, name);
                match t.get(name) {
                    Some(Value::Float(x)) if *x > 0.0 => Ok(*x),
                    Some(Value::Integer(x)) if *x > 0 => Ok(*x as f64),
                    Some(v) => Err(fe(&rel, format!("must be a number > 0, got {v}"))),
                    None => Err(fe(&rel, "required field is missing")),
                }
            };
            if let Some(k) = t.keys().find(|k| *k != "gj_factor" && *k != "ea_factor") {
                return Err(fe(&join(REL, k), format!("unknown field; give {FORMS}")));
            }
            Ok(TorsionAxial::Factors {
                gj_factor: factor("gj_factor")?,
                ea_factor: factor("ea_factor")?,
            })
        }
        other => Err(fe(
            REL,
            format!("must be {FORMS}, got {}", type_name(other)),
        )),
    }
}

/// Whether an ElastoDyn file is a main file (it names the blade files).
fn is_elastodyn_main(path: &Path) -> bool {
    // a file that is not a small regular text file goes to the main-file reader,
    // which reports it
    crate::import::read_deck_text(path).is_none_or(|t| {
        t.lines()
            .any(|l| l.split_whitespace().any(|w| w.starts_with("BldFile")))
    })
}

/// Reads (or takes from the cache) the deck `key = path` of the table at `rel`.
fn read_deck(
    key: &str,
    path: &str,
    length: Option<f64>,
    torsion: &TorsionAxial,
    base: &Path,
    cache: &DeckCache,
    rel: &str,
) -> Result<Arc<Deck>, FieldError> {
    let file: PathBuf = base.join(path);
    let source = match key {
        "windio" => DeckSource::Windio(path.into()),
        "bmodes" => DeckSource::Bmodes(path.into()),
        _ if !file.exists() || is_elastodyn_main(&file) => DeckSource::ElastoDyn(path.into()),
        _ => match length {
            Some(length) => DeckSource::ElastoDynBlade {
                path: path.into(),
                length,
            },
            None => {
                return Err(fe(
                    &join(rel, "length"),
                    format!(
                        "{} is an ElastoDyn blade file, which holds no blade length: give `length` [m] (TipRad − HubRad of the main file) or name the main file (in `elastodyn` or the rotor's `elastodyn`)",
                        file.display()
                    ),
                ))
            }
        },
    };
    let options = ElastoDynOptions {
        torsion_axial: torsion.clone(),
    };
    let id = format!("{key}|{}|{length:?}|{torsion:?}", file.display());
    cache
        .get_or_read(id, || {
            source
                .read(base, &options)
                .map_err(|e| format!("cannot import the {key} deck: {e}"))
        })
        .map_err(|rule| fe(&join(rel, key), rule))
}

/// The study's overrides of ElastoDyn's degree-of-freedom switches.
const DOFS: &str = "elastodyn_dofs";

/// `elastodyn_dofs = { GenDOF = false, … }`: switch names in ElastoDyn's spelling (any
/// letter case), boolean values.
fn dof_overrides(v: Option<&Value>) -> Result<Vec<(&'static str, bool)>, FieldError> {
    let Some(v) = v else {
        return Ok(Vec::new());
    };
    let Value::Table(t) = v else {
        return Err(fe(
            DOFS,
            format!(
                "must be a table of ElastoDyn switches such as `{{ GenDOF = false }}`, got {}",
                type_name(v)
            ),
        ));
    };
    let mut out: Vec<(&'static str, bool)> = Vec::new();
    for (k, v) in t {
        let rel = join(DOFS, k);
        let Some(name) = switch_name(k) else {
            return Err(fe(
                &rel,
                format!("unknown ElastoDyn switch; give one of {}", switch_names()),
            ));
        };
        if out.iter().any(|(n, _)| *n == name) {
            return Err(fe(&rel, format!("`{name}` is given twice")));
        }
        match v {
            Value::Boolean(b) => out.push((name, *b)),
            other => return Err(fe(&rel, format!("must be true or false, got {other}"))),
        }
    }
    Ok(out)
}

/// The deck's switches (if it has any: ElastoDyn) after the study's overrides `v`.
/// A refused switch names the deck's line, or the study's override.
fn applied_dofs(
    d: &RotorDeck,
    shaft_stiffness: f64,
    v: Option<&Value>,
) -> Result<AppliedDofs, FieldError> {
    let overrides = dof_overrides(v)?;
    let switches = d.dofs.clone().unwrap_or_default();
    let blades = d.blades.unwrap_or(3);
    switches
        .apply(blades, shaft_stiffness, &overrides)
        .map_err(|r| match r.line {
            Some(_) if d.dofs.is_some() => {
                let (name, flip) = (r.name, !r.value);
                fe(
                    "elastodyn",
                    format!(
                        "cannot apply the deck's degree-of-freedom switches: {} (or override it here: `elastodyn_dofs = {{ {name} = {flip} }}`)",
                        r.into_import_error(&d.source)
                    ),
                )
            }
            _ => fe(
                &join(DOFS, r.name),
                format!("{} = {}: {}", r.name, r.value, r.reason),
            ),
        })
}

/// A value as a TOML value (the deck's data are finite numbers and plain structs).
fn value<T: serde::Serialize>(v: &T) -> Value {
    Value::try_from(v).unwrap_or(Value::Table(Table::new()))
}

/// Expands the imports of a rotor's model table `t` (see the module docs). `base` is
/// the study file's directory. Errors are relative to the model table.
pub(super) fn expand(t: &mut Table, base: &Path, cache: &DeckCache) -> Result<(), FieldError> {
    let rotor_import = import_key(t, "")?;
    if t.contains_key(DOFS) && !matches!(rotor_import, Some(("elastodyn", _))) {
        return Err(fe(
            DOFS,
            "applies to a rotor imported from an ElastoDyn main file (`elastodyn = \"…_ElastoDyn.dat\"` in this table)",
        ));
    }
    if let Some((key, path)) = rotor_import {
        expand_rotor(t, key, &path, base, cache)?;
    }
    let Some(blade) = t.get("blade") else {
        return Ok(());
    };
    let Value::Table(b) = blade else {
        return Ok(()); // the schema reports the type
    };
    let Some((key, path)) = import_key(b, "blade")? else {
        if b.contains_key("torsion_axial") {
            return Err(fe(
                "blade.torsion_axial",
                "applies to an imported ElastoDyn blade (`blade.elastodyn` or the rotor's `elastodyn`)",
            ));
        }
        return Ok(());
    };
    for own in ["stations", "section"] {
        if b.contains_key(own) {
            return Err(fe(
                &join("blade", own),
                format!("give either the deck `blade.{key}` or `{own}`, not both"),
            ));
        }
    }
    let torsion = torsion_axial(b.get("torsion_axial"), base)?;
    if key != "elastodyn" && b.contains_key("torsion_axial") {
        return Err(fe(
            "blade.torsion_axial",
            format!("applies to ElastoDyn blades; a {key} deck carries GJ and EA"),
        ));
    }
    let length = match b.get("length") {
        Some(Value::Float(x)) => Some(*x),
        Some(Value::Integer(x)) => Some(*x as f64),
        _ => None,
    };
    let deck = read_deck(key, &path, length, &torsion, base, cache, "blade")?;
    let (structure, rotor) = (&deck.0, &deck.1);
    let mut b = b.clone();
    for k in KEYS.iter().chain(&["torsion_axial"]) {
        b.remove(*k);
    }
    b.entry("length").or_insert(Value::Float(structure.length));
    b.insert("stations".into(), value(&structure.stations));
    b.entry("centre_offsets")
        .or_insert(Value::String("neglect".into()));
    if !b.contains_key("elements") && !b.contains_key("nodes") {
        if let Some(nodes) = &rotor.element_boundaries {
            b.insert("nodes".into(), value(nodes));
        }
    }
    t.insert("blade".into(), Value::Table(b));
    if let Some(tip) = &structure.tip_mass {
        t.entry("tip_mass").or_insert(value(tip));
    }
    Ok(())
}

/// The rotor-level import: the deck's rotor data as defaults under `t`, and the deck
/// as the default blade.
fn expand_rotor(
    t: &mut Table,
    key: &str,
    path: &str,
    base: &Path,
    cache: &DeckCache,
) -> Result<(), FieldError> {
    let torsion = match t.get("blade") {
        Some(Value::Table(b)) if !KEYS.iter().any(|k| b.contains_key(*k)) => {
            torsion_axial(b.get("torsion_axial"), base)?
        }
        _ => TorsionAxial::FromFile,
    };
    let deck = read_deck(key, path, None, &torsion, base, cache, "")?;
    let d = &deck.1;
    let mut defaults = Table::new();
    if let Some(n) = d.blades {
        defaults.insert("blades".into(), Value::Integer(n as i64));
    }
    if let Some(h) = &d.hub {
        let mut hub = Table::new();
        hub.insert("mass".into(), Value::Float(h.mass));
        hub.insert("inertia".into(), value(&[h.axial_inertia, 0.0, 0.0]));
        defaults.insert("hub".into(), Value::Table(hub));
    }
    let mut bearing = Table::new();
    bearing.insert("mass".into(), Value::Float(0.0));
    defaults.insert("bearing".into(), Value::Table(bearing));
    defaults.insert("bearing_radius".into(), Value::Float(d.hub_radius));
    defaults.insert("root".into(), Value::String("x-axis".into()));
    if !(t.contains_key("precone") || t.contains_key("precone_deg")) {
        defaults.insert("precone".into(), Value::Float(d.precone));
    }
    if !(t.contains_key("pitch") || t.contains_key("pitch_deg")) {
        defaults.insert("pitch".into(), Value::Float(d.pitch));
    }
    if let (Some(w), false) = (
        d.rotor_speed,
        t.contains_key("speed") || t.contains_key("speed_rpm"),
    ) {
        defaults.insert("speed".into(), Value::Float(w));
    }
    if let Some(dt) = &d.drivetrain {
        let dofs = applied_dofs(d, dt.shaft_stiffness, t.get(DOFS))?;
        let mut m = Table::new();
        // a rigid shaft (DrTrDOF False, or a zero spring without switches) has no damper
        if dofs.shaft_flexible {
            m.insert("shaft_stiffness".into(), Value::Float(dt.shaft_stiffness));
            m.insert("shaft_damping".into(), Value::Float(dt.shaft_damping));
        }
        if !dofs.generator_free {
            m.insert("brake".into(), Value::Boolean(true));
        }
        m.insert("gearbox_ratio".into(), Value::Float(dt.gearbox_ratio));
        m.insert(
            "generator_inertia".into(),
            Value::Float(dt.generator_inertia),
        );
        defaults.insert("drivetrain".into(), Value::Table(m));
    }
    // the deck's blade, unless the study gives its own
    let own_blade = match t.get("blade") {
        Some(Value::Table(b)) => ["stations", "section"]
            .iter()
            .chain(&KEYS)
            .any(|k| b.contains_key(*k)),
        Some(_) => true,
        None => false,
    };
    if !own_blade {
        let mut blade = Table::new();
        blade.insert(key.into(), Value::String(path.into()));
        defaults.insert("blade".into(), Value::Table(blade));
    }
    let mut own = t.clone();
    own.remove(key);
    own.remove(DOFS);
    *t = merge(&defaults, &own);
    Ok(())
}
