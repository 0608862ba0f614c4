//! Spanwise structural properties of a blade: the data a real blade is given by
//! (ElastoDyn blade files, BModes section-property files, windIO elastic properties),
//! independent of any mesh.
//!
//! Frames and signs. The blade frame H_i of [`crate::model::rotor`] has x along the
//! span (pitch axis, root → tip), y in the rotor plane (the direction of positive
//! rotor torque, "edgewise") and z along the rotor axis ("flapwise", out of plane) at
//! zero precone and pitch. A station's *section frame* is the blade frame turned by
//! the structural twist `twist` about +x: its y axis is the principal edgewise axis
//! and its z axis the principal flapwise axis. Offsets are given in that section frame.
//!
//! Names follow the bending they belong to: *flap* bending deflects along the
//! principal flapwise axis (z) and is resisted by `ei_flap` (about the principal
//! edgewise axis y); *edge* bending deflects along y and is resisted by `ei_edge`.
//! The flap rotary inertia `flap_inertia` is the mass moment of inertia per length
//! about y (the rotation of flap bending), `edge_inertia` about z.
//!
//! SI units throughout; importers convert from their files' conventions and say so.

use super::ModelError;

/// Structural properties at one spanwise station.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Station {
    /// Span fraction from the blade root (0) to the tip (1) [−].
    pub span: f64,
    /// Mass per unit length [kg/m].
    pub mass_per_length: f64,
    /// Flap rotary inertia per unit length, about the principal edgewise axis y
    /// through the section's mass centre [kg·m] (the mesher adds the parallel-axis
    /// part of `mass_offset`, [`crate::model::blade_mesh`]).
    #[serde(default)]
    pub flap_inertia: f64,
    /// Edge rotary inertia per unit length, about the principal flapwise axis z
    /// through the mass centre [kg·m]. Their sum is the polar (torsional) inertia
    /// about the mass centre.
    #[serde(default)]
    pub edge_inertia: f64,
    /// Flapwise bending stiffness EI about y [N·m²].
    pub ei_flap: f64,
    /// Edgewise bending stiffness EI about z [N·m²].
    pub ei_edge: f64,
    /// Torsional stiffness GJ [N·m²].
    pub gj: f64,
    /// Axial stiffness EA [N].
    pub ea: f64,
    /// Structural twist: rotation of the principal axes about +x from the blade frame
    /// [rad].
    #[serde(default)]
    pub twist: f64,
    /// Centre of mass offset from the pitch axis, `[edgewise (y), flapwise (z)]` in the
    /// section frame [m].
    #[serde(default)]
    pub mass_offset: [f64; 2],
    /// Shear centre offset from the pitch axis, `[y, z]` in the section frame [m].
    #[serde(default)]
    pub shear_centre_offset: [f64; 2],
    /// Tension (elastic) centre offset from the pitch axis, `[y, z]` in the section
    /// frame [m].
    #[serde(default)]
    pub tension_centre_offset: [f64; 2],
}

/// A concentrated mass at the blade tip.
#[derive(Clone, Copy, Debug, PartialEq, Default, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TipMass {
    /// Mass [kg].
    pub mass: f64,
    /// Principal inertias about its own mass centre, `[span (x), edgewise (y),
    /// flapwise (z)]` in the blade frame [kg·m²].
    #[serde(default)]
    pub inertia: [f64; 3],
    /// Mass-centre offset from the tip node, blade frame `[x, y, z]` [m].
    #[serde(default)]
    pub offset: [f64; 3],
}

/// A blade's structure: its length, its stations (ascending span, first at 0, last at
/// 1) and an optional tip mass. Properties between stations are linear in span.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BladeStructure {
    /// Length from the root to the tip along the pitch axis [m].
    pub length: f64,
    pub stations: Vec<Station>,
    #[serde(default)]
    pub tip_mass: Option<TipMass>,
}

impl BladeStructure {
    /// Checks the data; each message names `{field}.stations[k].<name>` and the rule.
    pub fn validate(&self, field: &str) -> Result<(), ModelError> {
        let bad = |f: String, rule: &str, value: String| {
            Err(ModelError::Invalid {
                field: f,
                rule: rule.into(),
                value,
            })
        };
        if !(self.length.is_finite() && self.length > 0.0) {
            return bad(
                format!("{field}.length"),
                "blade length must be finite and > 0 m",
                format!("{:e}", self.length),
            );
        }
        if self.stations.len() < 2 {
            return bad(
                format!("{field}.stations"),
                "a blade needs at least two stations (root and tip)",
                format!("{} stations", self.stations.len()),
            );
        }
        for (k, s) in self.stations.iter().enumerate() {
            let f = |name: &str| format!("{field}.stations[{k}].{name}");
            for (name, v) in [
                ("mass_per_length", s.mass_per_length),
                ("ei_flap", s.ei_flap),
                ("ei_edge", s.ei_edge),
                ("gj", s.gj),
                ("ea", s.ea),
            ] {
                if !(v.is_finite() && v > 0.0) {
                    return bad(f(name), "must be finite and > 0", format!("{v:e}"));
                }
            }
            for (name, v) in [
                ("flap_inertia", s.flap_inertia),
                ("edge_inertia", s.edge_inertia),
            ] {
                if !(v.is_finite() && v >= 0.0) {
                    return bad(f(name), "must be finite and ≥ 0", format!("{v:e}"));
                }
            }
            let offsets = s
                .mass_offset
                .iter()
                .chain(&s.shear_centre_offset)
                .chain(&s.tension_centre_offset);
            if !s.twist.is_finite() || offsets.clone().any(|v| !v.is_finite()) {
                return bad(
                    f("twist"),
                    "twist and offsets must be finite",
                    "non-finite".into(),
                );
            }
            let first = k == 0;
            let last = k + 1 == self.stations.len();
            if first && s.span != 0.0 || last && s.span != 1.0 {
                return bad(
                    f("span"),
                    "the first station must be at span 0 and the last at span 1",
                    format!("{}", s.span),
                );
            }
            if !first && !(s.span > self.stations[k - 1].span) {
                return bad(
                    f("span"),
                    "stations must be in strictly ascending span order",
                    format!("{}", s.span),
                );
            }
        }
        if let Some(t) = &self.tip_mass {
            if !(t.mass.is_finite() && t.mass >= 0.0)
                || t.inertia.iter().any(|v| !(v.is_finite() && *v >= 0.0))
                || t.offset.iter().any(|v| !v.is_finite())
            {
                return bad(
                    format!("{field}.tip_mass"),
                    "tip mass and inertias must be finite and ≥ 0, offsets finite",
                    format!("{t:?}"),
                );
            }
        }
        Ok(())
    }

    /// The properties at span fraction `s` ∈ [0, 1], linear between stations (`s` is
    /// clamped to [0, 1]).
    pub fn at(&self, s: f64) -> Station {
        let s = s.clamp(0.0, 1.0);
        let k = self
            .stations
            .partition_point(|x| x.span <= s)
            .clamp(1, self.stations.len() - 1);
        let (a, b) = (&self.stations[k - 1], &self.stations[k]);
        let t = (s - a.span) / (b.span - a.span);
        let l = |x: f64, y: f64| x + t * (y - x);
        let l2 = |x: [f64; 2], y: [f64; 2]| [l(x[0], y[0]), l(x[1], y[1])];
        Station {
            span: s,
            mass_per_length: l(a.mass_per_length, b.mass_per_length),
            flap_inertia: l(a.flap_inertia, b.flap_inertia),
            edge_inertia: l(a.edge_inertia, b.edge_inertia),
            ei_flap: l(a.ei_flap, b.ei_flap),
            ei_edge: l(a.ei_edge, b.ei_edge),
            gj: l(a.gj, b.gj),
            ea: l(a.ea, b.ea),
            twist: l(a.twist, b.twist),
            mass_offset: l2(a.mass_offset, b.mass_offset),
            shear_centre_offset: l2(a.shear_centre_offset, b.shear_centre_offset),
            tension_centre_offset: l2(a.tension_centre_offset, b.tension_centre_offset),
        }
    }

    /// A uniform blade of length `length` [m] with the properties `s` at both ends.
    pub fn uniform(length: f64, s: Station) -> Self {
        Self {
            length,
            stations: vec![Station { span: 0.0, ..s }, Station { span: 1.0, ..s }],
            tip_mass: None,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn station(span: f64, m: f64) -> Station {
        Station {
            span,
            mass_per_length: m,
            flap_inertia: 0.0,
            edge_inertia: 0.0,
            ei_flap: 1e7,
            ei_edge: 2e7,
            gj: 1e6,
            ea: 1e9,
            twist: 0.0,
            mass_offset: [0.0; 2],
            shear_centre_offset: [0.0; 2],
            tension_centre_offset: [0.0; 2],
        }
    }

    #[test]
    fn interpolates_linearly_between_stations() {
        let b = BladeStructure {
            length: 10.0,
            stations: vec![station(0.0, 100.0), station(0.5, 50.0), station(1.0, 10.0)],
            tip_mass: None,
        };
        b.validate("blade").unwrap();
        assert_eq!(b.at(0.25).mass_per_length, 75.0);
        assert_eq!(b.at(0.75).mass_per_length, 30.0);
        assert_eq!(b.at(1.0).mass_per_length, 10.0);
        assert_eq!(b.at(0.0).mass_per_length, 100.0);
    }

    #[test]
    fn bad_stations_name_the_field() {
        let mut b = BladeStructure::uniform(10.0, station(0.0, 100.0));
        b.stations[1].ei_edge = -1.0;
        let e = b.validate("rotor.blade").unwrap_err().to_string();
        assert!(e.contains("rotor.blade.stations[1].ei_edge"), "{e}");
        let mut b = BladeStructure::uniform(10.0, station(0.0, 100.0));
        b.stations[0].span = 0.1;
        let e = b.validate("rotor.blade").unwrap_err().to_string();
        assert!(e.contains("stations[0].span"), "{e}");
    }
}
