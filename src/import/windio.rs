//! windIO v2 turbine files (IEA Wind Task 37/55 ontology): the blade's published
//! `components.blade.structure.elastic_properties`, its `reference_axis` and
//! `outer_shape.twist`, and the hub, drivetrain and rated speed of the same file.
//!
//! # The section frame of the elastic properties
//! The schema's entry texts call K44 "flapwise, about x (x to the trailing edge)", but
//! its `reference_axis` frame is x toward the suction side, y toward the trailing edge,
//! z to the tip, and the vendored IEA-15 and IEA-22 data follow that frame: at mid-span
//! K44 (about x) is the larger, edgewise stiffness, `cm_y` the chordwise mass offset and
//! `i_edge` the larger rotary inertia. This reader therefore takes the 6×6 matrices in
//! the right-handed frame (x suction side, y trailing edge, z tip), turned by the twist:
//! bending about x is edgewise, about y flapwise. With the downwind rotor axis of
//! [`crate::import`], at zero twist x = our +z, y = our −y, z = our +x.
//!
//! # Mapping per station
//! | windIO | unit | our field | conversion |
//! |---|---|---|---|
//! | `reference_axis.{x,y,z}` | m | `length` | arc length of the axis; prebend (x) and sweep (y) are dropped, their size noted |
//! | `outer_shape.twist` | deg, + toward feather | `twist` | −twist·π/180 + α, α the principal angle of the bending block |
//! | `stiffness_matrix` K11…K66 | N, N·m, N·m² | `ea`, `ei_edge` (about x′), `ei_flap` (about y′), `gj`, `tension_centre_offset`, `shear_centre_offset` | [`super::reduce_section`]; offsets turned into the principal frame: ours `[y, z] = [−y′, x′]` |
//! | `inertia_matrix.mass` | kg/m | `mass_per_length` | as is |
//! | `cm_x`, `cm_y` | m | `mass_offset` | as the offsets |
//! | `i_edge`, `i_flap`, `i_cp` | kg·m | `edge_inertia`, `flap_inertia` | about the mass centre; turned into the principal stiffness axes, the remaining product dropped and its size noted |
//!
//! Stations are the union of the stiffness and inertia grids; each reduced quantity is
//! linear in span between its own grid points. `structural_damping` is not read.
//!
//! # Rotor
//! `assembly.number_of_blades` → `blades`; `hub.diameter`/2 → `hub_radius`;
//! `hub.cone_angle` [deg, + away from the tower] → `precone` = −cone for upwind rotors,
//! +cone for downwind ones; `hub.elastic_properties.{mass, inertia[0]}` → `hub`;
//! `drivetrain.gearbox.{gear_ratio, efficiency}`,
//! `drivetrain.generator.elastic_properties.inertia[0]`,
//! `drivetrain.elastic_properties.{spring_constant, damping_coefficient}` →
//! `drivetrain`; `control.rated_rotor_speed` [rpm] → `rotor_speed`.

use super::section6::{reduce_section, Matrix6, SectionCouplings};
use super::{checked, DrivetrainDeck, HubDeck, ImportError, RotorDeck, DEG, RPM};
use crate::model::blade_structure::{BladeStructure, Station};
use saphyr::{LoadableYamlNode, MarkedYaml};
use std::path::{Path, PathBuf};

/// What the reduction to the Euler–Bernoulli element left out, over the span.
#[derive(Clone, Debug, Default, PartialEq, serde::Serialize)]
pub struct WindioDropped {
    /// Largest material couplings at the tension centre in the principal axes.
    pub couplings: SectionCouplings,
    /// Largest rotary-inertia product left in the principal stiffness axes, relative
    /// to i_flap + i_edge.
    pub inertia_product: f64,
    /// Largest prebend |x| and sweep |y| of the reference axis [m].
    pub prebend: f64,
    pub sweep: f64,
    /// Arc length and straight (z) length of the reference axis [m].
    pub arc_length: f64,
    pub z_length: f64,
    /// Principal bending-axis angle α of each station [rad] (station order), included
    /// in the station's `twist`; a reader that orients the principal stiffnesses at the
    /// aerodynamic twist alone (pyBModes' windIO path) drops it.
    pub principal_angles: Vec<f64>,
}

/// A YAML document with its file, for errors that name the file and line.
struct Doc {
    file: PathBuf,
}

impl Doc {
    fn line(n: &MarkedYaml) -> usize {
        n.span.start.line()
    }

    fn missing(&self, path: &str, parent: &MarkedYaml) -> ImportError {
        ImportError::Missing {
            file: self.file.clone(),
            field: path.to_string(),
            hint: format!(
                "; expected under the mapping that starts on line {}",
                Self::line(parent)
            ),
        }
    }

    /// The node at `key` below `node` (whose dotted path is `at`).
    fn get<'n, 'i>(
        &self,
        node: &'n MarkedYaml<'i>,
        at: &str,
        key: &str,
    ) -> Result<&'n MarkedYaml<'i>, ImportError> {
        let path = if at.is_empty() {
            key.to_string()
        } else {
            format!("{at}.{key}")
        };
        node.data
            .as_mapping_get(key)
            .ok_or_else(|| self.missing(&path, node))
    }

    fn opt<'n, 'i>(&self, node: &'n MarkedYaml<'i>, key: &str) -> Option<&'n MarkedYaml<'i>> {
        node.data.as_mapping_get(key)
    }

    fn number(&self, n: &MarkedYaml, field: &str) -> Result<f64, ImportError> {
        let v = n
            .data
            .as_floating_point()
            .or_else(|| n.data.as_integer().map(|i| i as f64));
        match v {
            Some(x) if x.is_finite() => Ok(x),
            _ => Err(ImportError::Parse {
                file: self.file.clone(),
                line: Self::line(n),
                field: field.to_string(),
                value: scalar_text(n),
                expected: "a finite number".into(),
            }),
        }
    }

    fn numbers(&self, n: &MarkedYaml, field: &str) -> Result<Vec<f64>, ImportError> {
        let seq = n.data.as_sequence().ok_or_else(|| ImportError::Parse {
            file: self.file.clone(),
            line: Self::line(n),
            field: field.to_string(),
            value: scalar_text(n),
            expected: "a list of numbers".into(),
        })?;
        seq.iter()
            .enumerate()
            .map(|(i, x)| self.number(x, &format!("{field}[{i}]")))
            .collect()
    }

    /// A `{grid, values}` pair; the grid ascends from 0 to 1 and matches the values.
    fn curve(&self, node: &MarkedYaml, at: &str) -> Result<(Vec<f64>, Vec<f64>), ImportError> {
        let g = self.grid(node, at)?;
        let vn = self.get(node, at, "values")?;
        let v = self.numbers(vn, &format!("{at}.values"))?;
        self.same_len(vn, &format!("{at}.values"), v.len(), g.len())?;
        Ok((g, v))
    }

    fn grid(&self, node: &MarkedYaml, at: &str) -> Result<Vec<f64>, ImportError> {
        let gn = self.get(node, at, "grid")?;
        let g = self.numbers(gn, &format!("{at}.grid"))?;
        let ok = g.len() >= 2
            && g[0] == 0.0
            && g[g.len() - 1] == 1.0
            && g.windows(2).all(|w| w[1] > w[0]);
        if !ok {
            return Err(ImportError::OutOfRange {
                file: self.file.clone(),
                line: Self::line(gn),
                field: format!("{at}.grid"),
                value: format!("{} points from {:?} to {:?}", g.len(), g.first(), g.last()),
                rule: "a grid must ascend strictly from 0 to 1".into(),
            });
        }
        Ok(g)
    }

    fn same_len(
        &self,
        n: &MarkedYaml,
        field: &str,
        got: usize,
        want: usize,
    ) -> Result<(), ImportError> {
        if got == want {
            return Ok(());
        }
        Err(ImportError::Count {
            file: self.file.clone(),
            line: Self::line(n),
            field: field.to_string(),
            expected: format!("{want} values (one per grid point)"),
            found: format!("{got}"),
        })
    }
}

fn scalar_text(n: &MarkedYaml) -> String {
    if let Some(s) = n.data.as_str() {
        s.to_string()
    } else if let Some(b) = n.data.as_bool() {
        b.to_string()
    } else if n.data.is_null() {
        "null".into()
    } else if n.data.as_sequence().is_some() {
        "a list".into()
    } else if n.data.as_mapping().is_some() {
        "a mapping".into()
    } else {
        "an unreadable value".into()
    }
}

/// Linear interpolation of (x, y) at `t` (x ascending; clamped at the ends).
fn interp(x: &[f64], y: &[f64], t: f64) -> f64 {
    let k = x.partition_point(|v| *v <= t).clamp(1, x.len() - 1);
    let (x0, x1) = (x[k - 1], x[k]);
    y[k - 1] + (t - x0) / (x1 - x0) * (y[k] - y[k - 1])
}

/// Reads the blade and rotor of a windIO v2 turbine file; also returns what the
/// reduction dropped.
pub fn read(path: &Path) -> Result<(BladeStructure, RotorDeck, WindioDropped), ImportError> {
    let bytes = super::text::read_bytes(path)?;
    let text = String::from_utf8(bytes).map_err(|e| ImportError::Io {
        file: path.to_path_buf(),
        source: std::io::Error::new(std::io::ErrorKind::InvalidData, e),
    })?;
    let docs = MarkedYaml::load_from_str(&text).map_err(|e| ImportError::Syntax {
        file: path.to_path_buf(),
        line: e.marker().line(),
        message: e.info().to_string(),
    })?;
    let doc = Doc {
        file: path.to_path_buf(),
    };
    let root = docs.first().ok_or_else(|| ImportError::Syntax {
        file: path.to_path_buf(),
        line: 1,
        message: "the file holds no YAML document".into(),
    })?;
    let components = doc.get(root, "", "components")?;
    let blade = doc.get(components, "components", "blade")?;
    let mut dropped = WindioDropped::default();
    let (length, mut notes) = blade_length(&doc, blade, &mut dropped)?;
    let stations = blade_stations(&doc, blade, &mut dropped)?;
    notes.push(format!(
        "elastic couplings dropped (largest over the span, as correlation coefficients): axial–torsion {:.3}, \
         bending–torsion {:.3}, shear–extension/bending {:.3}; shear flexibility dropped (Euler–Bernoulli); \
         rotary-inertia product left in the principal axes {:.2e} of i_flap + i_edge",
        dropped.couplings.axial_torsion,
        dropped.couplings.bending_torsion,
        dropped.couplings.shear_extension_bending,
        dropped.inertia_product
    ));
    let mut deck = rotor(&doc, root, components)?;
    deck.tip_radius = deck.hub_radius + length;
    deck.notes.splice(0..0, notes);
    let blade = BladeStructure {
        length,
        stations,
        tip_mass: None,
    };
    Ok((checked(path, blade)?, deck, dropped))
}

/// The arc length of the reference axis, and notes on the straightening.
fn blade_length(
    doc: &Doc,
    blade: &MarkedYaml,
    dropped: &mut WindioDropped,
) -> Result<(f64, Vec<String>), ImportError> {
    let at = "components.blade.reference_axis";
    let axis = doc.get(blade, "components.blade", "reference_axis")?;
    let mut curves = Vec::new();
    for c in ["x", "y", "z"] {
        let n = doc.get(axis, at, c)?;
        curves.push(doc.curve(n, &format!("{at}.{c}"))?);
    }
    let mut grid: Vec<f64> = curves.iter().flat_map(|(g, _)| g.iter().copied()).collect();
    grid.sort_by(f64::total_cmp);
    grid.dedup();
    let point = |t: f64| -> [f64; 3] { [0, 1, 2].map(|i| interp(&curves[i].0, &curves[i].1, t)) };
    let mut arc = 0.0;
    for w in grid.windows(2) {
        let (a, b) = (point(w[0]), point(w[1]));
        arc += ((b[0] - a[0]).powi(2) + (b[1] - a[1]).powi(2) + (b[2] - a[2]).powi(2)).sqrt();
    }
    let z = &curves[2].1;
    dropped.arc_length = arc;
    dropped.z_length = z[z.len() - 1] - z[0];
    dropped.prebend = curves[0].1.iter().fold(0.0, |m: f64, v| m.max(v.abs()));
    dropped.sweep = curves[1].1.iter().fold(0.0, |m: f64, v| m.max(v.abs()));
    if !(arc > 0.0) {
        return Err(ImportError::OutOfRange {
            file: doc.file.clone(),
            line: Doc::line(axis),
            field: at.into(),
            value: format!("{arc}"),
            rule: "the reference axis must have a positive length".into(),
        });
    }
    Ok((
        arc,
        vec![format!(
            "blade length = arc length of the reference axis {arc:.4} m (z extent {:.4} m); the blade is straightened: \
             prebend up to {:.3} m and sweep up to {:.3} m are dropped",
            dropped.z_length, dropped.prebend, dropped.sweep
        )],
    ))
}

const K_NAMES: [&str; 21] = [
    "K11", "K12", "K13", "K14", "K15", "K16", "K22", "K23", "K24", "K25", "K26", "K33", "K34",
    "K35", "K36", "K44", "K45", "K46", "K55", "K56", "K66",
];

/// The stations: reduced stiffness on its grid, inertia on its grid, both linear in
/// span onto the union of the grids.
fn blade_stations(
    doc: &Doc,
    blade: &MarkedYaml,
    dropped: &mut WindioDropped,
) -> Result<Vec<Station>, ImportError> {
    let structure = doc.get(blade, "components.blade", "structure")?;
    let at = "components.blade.structure.elastic_properties";
    let ep = doc.get(
        structure,
        "components.blade.structure",
        "elastic_properties",
    )?;
    let sm = doc.get(ep, at, "stiffness_matrix")?;
    let sat = format!("{at}.stiffness_matrix");
    let kg = doc.grid(sm, &sat)?;
    let mut entries = Vec::with_capacity(21);
    for name in K_NAMES {
        match doc.opt(sm, name) {
            Some(n) => {
                let v = doc.numbers(n, &format!("{sat}.{name}"))?;
                doc.same_len(n, &format!("{sat}.{name}"), v.len(), kg.len())?;
                entries.push(v);
            }
            None if matches!(name, "K33" | "K44" | "K55" | "K66") => {
                return Err(doc.missing(&format!("{sat}.{name}"), sm));
            }
            None => entries.push(vec![0.0; kg.len()]),
        }
    }
    let shape = doc.get(blade, "components.blade", "outer_shape")?;
    let tw = doc.get(shape, "components.blade.outer_shape", "twist")?;
    let (tg, tv) = doc.curve(tw, "components.blade.outer_shape.twist")?;
    if let Some(v) = tv.iter().find(|v| v.abs() > 90.0) {
        return Err(ImportError::OutOfRange {
            file: doc.file.clone(),
            line: Doc::line(tw),
            field: "components.blade.outer_shape.twist".into(),
            value: format!("{v}"),
            rule: "twist is in degrees (windIO v2) and must lie within ±90°".into(),
        });
    }
    // Reduced stiffness per stiffness-grid point, in our section frame.
    let mut red = Vec::with_capacity(kg.len());
    for (i, &s) in kg.iter().enumerate() {
        let mut k: Matrix6 = [[0.0; 6]; 6];
        let pairs = (0..6).flat_map(|r| (r..6).map(move |c| (r, c)));
        for ((r, c), e) in pairs.zip(&entries) {
            k[r][c] = e[i];
            k[c][r] = e[i];
        }
        let r = reduce_section(&k).map_err(|rule| ImportError::OutOfRange {
            file: doc.file.clone(),
            line: Doc::line(sm),
            field: format!("{sat} at grid[{i}] = {s}"),
            value: "the 6×6 stiffness matrix".into(),
            rule,
        })?;
        dropped.couplings = dropped.couplings.max(r.couplings);
        red.push(r);
    }
    let im = doc.get(ep, at, "inertia_matrix")?;
    let iat = format!("{at}.inertia_matrix");
    let ig = doc.grid(im, &iat)?;
    let field = |name: &str, required: bool| -> Result<Vec<f64>, ImportError> {
        match doc.opt(im, name) {
            Some(n) => {
                let v = doc.numbers(n, &format!("{iat}.{name}"))?;
                doc.same_len(n, &format!("{iat}.{name}"), v.len(), ig.len())?;
                Ok(v)
            }
            None if required => Err(doc.missing(&format!("{iat}.{name}"), im)),
            None => Ok(vec![0.0; ig.len()]),
        }
    };
    let mass = field("mass", true)?;
    let (cm_x, cm_y) = (field("cm_x", false)?, field("cm_y", false)?);
    let (i_edge, i_flap, i_cp) = (
        field("i_edge", false)?,
        field("i_flap", false)?,
        field("i_cp", false)?,
    );

    let mut grid: Vec<f64> = kg.iter().chain(&ig).copied().collect();
    grid.sort_by(f64::total_cmp);
    grid.dedup();
    let on_k = |s: f64, f: &dyn Fn(&super::ReducedSection) -> f64| {
        let v: Vec<f64> = red.iter().map(f).collect();
        interp(&kg, &v, s)
    };
    let mut stations = Vec::with_capacity(grid.len());
    for &s in &grid {
        let alpha = on_k(s, &|r| r.principal_angle);
        let (c, sn) = (alpha.cos(), alpha.sin());
        // A point (x, y) of the twisted windIO frame in our principal section frame.
        let ours = |x: f64, y: f64| {
            let (xp, yp) = (c * x + sn * y, -sn * x + c * y);
            [-yp, xp]
        };
        let tc = ours(
            on_k(s, &|r| r.tension_centre[0]),
            on_k(s, &|r| r.tension_centre[1]),
        );
        let sc = ours(
            on_k(s, &|r| r.shear_centre[0]),
            on_k(s, &|r| r.shear_centre[1]),
        );
        let cm = ours(interp(&ig, &cm_x, s), interp(&ig, &cm_y, s));
        // Inertia tensor in the twisted frame: [[i_edge, −i_cp], [−i_cp, i_flap]] (x, y).
        let (jxx, jyy, jxy) = (
            interp(&ig, &i_edge, s),
            interp(&ig, &i_flap, s),
            -interp(&ig, &i_cp, s),
        );
        let jx = jxx * c * c + 2.0 * jxy * sn * c + jyy * sn * sn;
        let jy = jxx * sn * sn - 2.0 * jxy * sn * c + jyy * c * c;
        let jp = (jyy - jxx) * sn * c + jxy * (c * c - sn * sn);
        if jx + jy > 0.0 {
            dropped.inertia_product = dropped.inertia_product.max(jp.abs() / (jx + jy));
        }
        dropped.principal_angles.push(alpha);
        stations.push(Station {
            span: s,
            mass_per_length: interp(&ig, &mass, s),
            flap_inertia: jy,
            edge_inertia: jx,
            ei_flap: on_k(s, &|r| r.ei_y),
            ei_edge: on_k(s, &|r| r.ei_x),
            gj: on_k(s, &|r| r.gj),
            ea: on_k(s, &|r| r.ea),
            twist: -interp(&tg, &tv, s) * DEG + alpha,
            mass_offset: cm,
            shear_centre_offset: sc,
            tension_centre_offset: tc,
        });
    }
    Ok(stations)
}

/// Hub, drivetrain, precone, number of blades and rated speed.
fn rotor(doc: &Doc, root: &MarkedYaml, components: &MarkedYaml) -> Result<RotorDeck, ImportError> {
    let mut deck = RotorDeck::new(&doc.file);
    let assembly = doc.get(root, "", "assembly")?;
    let nb = doc.get(assembly, "assembly", "number_of_blades")?;
    let n = doc.number(nb, "assembly.number_of_blades")?;
    if !(n >= 1.0 && n.fract() == 0.0) {
        return Err(ImportError::OutOfRange {
            file: doc.file.clone(),
            line: Doc::line(nb),
            field: "assembly.number_of_blades".into(),
            value: format!("{n}"),
            rule: "must be a whole number ≥ 1".into(),
        });
    }
    deck.blades = Some(n as usize);
    let upwind = match doc
        .opt(assembly, "rotor_orientation")
        .and_then(|o| o.data.as_str())
    {
        Some(o) if o.eq_ignore_ascii_case("upwind") => true,
        Some(o) if o.eq_ignore_ascii_case("downwind") => false,
        other => {
            return Err(ImportError::Parse {
                file: doc.file.clone(),
                line: Doc::line(assembly),
                field: "assembly.rotor_orientation".into(),
                value: other.unwrap_or("absent").to_string(),
                expected: "Upwind or Downwind".into(),
            })
        }
    };
    let hub = doc.get(components, "components", "hub")?;
    let d = doc.number(
        doc.get(hub, "components.hub", "diameter")?,
        "components.hub.diameter",
    )?;
    if !(d >= 0.0) {
        return Err(ImportError::OutOfRange {
            file: doc.file.clone(),
            line: Doc::line(hub),
            field: "components.hub.diameter".into(),
            value: format!("{d}"),
            rule: "must be ≥ 0 m".into(),
        });
    }
    deck.hub_radius = 0.5 * d;
    let cone = doc.number(
        doc.get(hub, "components.hub", "cone_angle")?,
        "components.hub.cone_angle",
    )?;
    deck.precone = if upwind { -cone } else { cone } * DEG;
    if let Some(ep) = doc.opt(hub, "elastic_properties") {
        let at = "components.hub.elastic_properties";
        let inertia = doc.numbers(doc.get(ep, at, "inertia")?, &format!("{at}.inertia"))?;
        deck.hub = Some(HubDeck {
            mass: doc.number(doc.get(ep, at, "mass")?, &format!("{at}.mass"))?,
            axial_inertia: inertia.first().copied().unwrap_or(0.0),
            cm_offset: None,
        });
        deck.notes.push(format!(
            "hub: mass and inertia[0] (about the shaft) of {at}; its location is not read"
        ));
    }
    match drivetrain(doc, components) {
        Ok(dt) => deck.drivetrain = Some(dt),
        Err(ImportError::Missing { field, .. }) => deck.notes.push(format!(
            "no drivetrain: `{field}` is absent (give the drivetrain in the study file)"
        )),
        Err(e) => return Err(e),
    }
    if let Some(ctrl) = doc.opt(root, "control") {
        if let Some(r) = doc.opt(ctrl, "rated_rotor_speed") {
            deck.rotor_speed = Some(doc.number(r, "control.rated_rotor_speed")? * RPM);
        }
    }
    Ok(deck)
}

/// Gearbox, generator inertia and shaft spring/damper of `components.drivetrain`.
fn drivetrain(doc: &Doc, components: &MarkedYaml) -> Result<DrivetrainDeck, ImportError> {
    let at = "components.drivetrain";
    let dt = doc.get(components, "components", "drivetrain")?;
    let gb = doc.get(dt, at, "gearbox")?;
    let ratio = doc.number(
        doc.get(gb, "gearbox", "gear_ratio")?,
        &format!("{at}.gearbox.gear_ratio"),
    )?;
    let eff = match doc.opt(gb, "efficiency") {
        Some(e) => doc.number(e, &format!("{at}.gearbox.efficiency"))?,
        None => 1.0,
    };
    let gen = doc.get(dt, at, "generator")?;
    let gat = format!("{at}.generator.elastic_properties");
    let gep = doc.get(gen, &format!("{at}.generator"), "elastic_properties")?;
    let gi = doc.numbers(doc.get(gep, &gat, "inertia")?, &format!("{gat}.inertia"))?;
    let dep = doc.get(dt, at, "elastic_properties")?;
    let eat = format!("{at}.elastic_properties");
    let positive = |v: f64, n: &MarkedYaml, field: String| {
        if v > 0.0 {
            Ok(v)
        } else {
            Err(ImportError::OutOfRange {
                file: doc.file.clone(),
                line: Doc::line(n),
                field,
                value: format!("{v}"),
                rule: "must be > 0".into(),
            })
        }
    };
    let gr = doc.get(gb, "gearbox", "gear_ratio")?;
    Ok(DrivetrainDeck {
        gearbox_ratio: positive(ratio, gr, format!("{at}.gearbox.gear_ratio"))?,
        gearbox_efficiency: eff,
        generator_inertia: gi.first().copied().unwrap_or(0.0),
        shaft_stiffness: doc.number(
            doc.get(dep, &eat, "spring_constant")?,
            &format!("{eat}.spring_constant"),
        )?,
        shaft_damping: doc.number(
            doc.get(dep, &eat, "damping_coefficient")?,
            &format!("{eat}.damping_coefficient"),
        )?,
        generator_free: None,
        shaft_flexible: None,
    })
}
