//! The `[sweep]` table: one model parameter varied over equally spaced values, every
//! case run at every value.

use super::fields::FieldError;
use super::file::MAX_SWEEP_POINTS;
use super::StudyError;
use crate::math::Short;
use crate::model::beam_euler::Material;
use serde::{Deserialize, Serialize};
use toml::Value;

/// The model parameter a sweep varies.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum SweepParameter {
    /// Rotor speed [rad/s] (`speed`; a rigid body keeps its spin direction).
    Speed,
    /// Rotor speed [rpm] (`speed_rpm`).
    SpeedRpm,
    /// Blade length [m] (`blade.length`).
    BladeLength,
    /// Elements per blade (`blade.elements`, whole numbers).
    Elements,
    /// Number of blades (`blades`, whole numbers).
    Blades,
    /// Hub mass [kg] (`hub.mass`).
    HubMass,
    /// Bearing mass [kg] (`bearing.mass`).
    BearingMass,
    /// Bearing radius [m] (`bearing_radius`).
    BearingRadius,
    /// Load scale factor [−] (`loads.fraction`).
    LoadFraction,
    /// Young's modulus [Pa] (`blade.material.young`).
    Young,
}

impl SweepParameter {
    /// The study-file spelling.
    pub fn label(&self) -> &'static str {
        match self {
            SweepParameter::Speed => "speed",
            SweepParameter::SpeedRpm => "speed-rpm",
            SweepParameter::BladeLength => "blade-length",
            SweepParameter::Elements => "elements",
            SweepParameter::Blades => "blades",
            SweepParameter::HubMass => "hub-mass",
            SweepParameter::BearingMass => "bearing-mass",
            SweepParameter::BearingRadius => "bearing-radius",
            SweepParameter::LoadFraction => "load-fraction",
            SweepParameter::Young => "young",
        }
    }
    /// Unit of the parameter, for labels.
    pub fn unit(&self) -> &'static str {
        match self {
            SweepParameter::Speed => "rad/s",
            SweepParameter::SpeedRpm => "rpm",
            SweepParameter::BladeLength | SweepParameter::BearingRadius => "m",
            SweepParameter::HubMass | SweepParameter::BearingMass => "kg",
            SweepParameter::Young => "Pa",
            SweepParameter::Elements | SweepParameter::Blades | SweepParameter::LoadFraction => "",
        }
    }
    /// The parameter's name in the `sweeps` curves of `results.json` (snake case; the
    /// speed in rpm and the load fraction keep the names of the paper's Figs. 6–7:
    /// `rotor_speed_rpm`, `force_fraction`).
    pub fn curve_name(&self) -> &'static str {
        match self {
            SweepParameter::Speed => "rotor_speed",
            SweepParameter::SpeedRpm => "rotor_speed_rpm",
            SweepParameter::BladeLength => "blade_length",
            SweepParameter::Elements => "elements",
            SweepParameter::Blades => "blades",
            SweepParameter::HubMass => "hub_mass",
            SweepParameter::BearingMass => "bearing_mass",
            SweepParameter::BearingRadius => "bearing_radius",
            SweepParameter::LoadFraction => "force_fraction",
            SweepParameter::Young => "young",
        }
    }
    /// The model field it sets (relative to `model`).
    pub fn target(&self) -> &'static str {
        match self {
            SweepParameter::Speed => "speed",
            SweepParameter::SpeedRpm => "speed_rpm",
            SweepParameter::BladeLength => "blade.length",
            SweepParameter::Elements => "blade.elements",
            SweepParameter::Blades => "blades",
            SweepParameter::HubMass => "hub.mass",
            SweepParameter::BearingMass => "bearing.mass",
            SweepParameter::BearingRadius => "bearing_radius",
            SweepParameter::LoadFraction => "loads.fraction",
            SweepParameter::Young => "blade.material.young",
        }
    }
    pub(super) fn integer(&self) -> bool {
        matches!(self, SweepParameter::Elements | SweepParameter::Blades)
    }
    /// The rule a single value must satisfy, or `None` if it does.
    fn check(&self, v: f64) -> Option<String> {
        let positive = |what: &str, unit: &str| {
            (!(v > 0.0)).then(|| format!("{what} must be > 0 {unit}, got {}", Short(v)))
        };
        match self {
            SweepParameter::Speed | SweepParameter::SpeedRpm | SweepParameter::LoadFraction => None,
            SweepParameter::BladeLength => positive("blade length", "m"),
            SweepParameter::BearingRadius => {
                (!(v >= 0.0)).then(|| format!("bearing radius must be ≥ 0 m, got {v}"))
            }
            SweepParameter::HubMass | SweepParameter::BearingMass => positive("mass", "kg"),
            SweepParameter::Young => positive("Young's modulus", "Pa"),
            SweepParameter::Elements => {
                (v < 1.0).then(|| format!("elements per blade must be ≥ 1, got {}", Short(v)))
            }
            SweepParameter::Blades => (v < 3.0).then(|| {
                format!(
                    "number of blades must be ≥ 3 (MBC needs N ≥ 3), got {}",
                    Short(v)
                )
            }),
        }
    }
}

/// A parameter sweep: every case runs at `count` values from `from` to `to` (equal
/// steps; `count = 1` needs `from = to`). Per case, the sign change of λ² of the free
/// rotation pair can be located and |Re λ| fitted against the parameter.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SweepSpec {
    pub parameter: SweepParameter,
    /// First value (unit of the parameter).
    pub from: f64,
    /// Last value (unit of the parameter), ≥ `from`.
    pub to: f64,
    /// Number of values, 1 ..= [`MAX_SWEEP_POINTS`].
    pub count: usize,
    /// Locate, for every case, the first value where λ² of the free rotation pair
    /// changes sign from + (a real pair) to − (an imaginary pair), by root finding
    /// between the grid values that bracket it (to 0.01 of the parameter's unit;
    /// needs `count ≥ 2` and a continuous parameter). A case may override it.
    #[serde(default)]
    pub find_crossing: bool,
    /// Fit, for every case, |Re λ| of the free rotation pair linearly against the
    /// parameter (least squares: slope and R²; needs `count ≥ 2`). A case may
    /// override it.
    #[serde(default)]
    pub fit_real_part: bool,
    /// Published points to draw with the sweep (references only, never an input).
    #[serde(default)]
    pub paper: Vec<SweepReference>,
}

/// A published point of a sweep: parameter value and eigenvalue [1/s].
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SweepReference {
    pub label: String,
    /// Value of the swept parameter (its unit).
    pub value: f64,
    pub re: f64,
    pub im: f64,
}

impl SweepSpec {
    /// The swept values, `from` to `to` in equal steps: `from + (to − from)·k/(count − 1)`,
    /// the last one exactly `to`.
    pub fn values(&self) -> Vec<f64> {
        if self.count <= 1 {
            return vec![self.from];
        }
        let (a, b, n) = (self.from, self.to, self.count);
        (0..n)
            .map(|k| {
                if k + 1 == n {
                    b
                } else {
                    a + (b - a) * k as f64 / (n - 1) as f64
                }
            })
            .collect()
    }

    /// Checks the crossing and fit options that apply to a case; errors name
    /// `field(option)`, the field that asked for it.
    pub(super) fn validate_analyses(
        &self,
        crossing: bool,
        fit: bool,
        field: &dyn Fn(&str) -> String,
    ) -> Result<(), StudyError> {
        for (on, name) in [(crossing, "find_crossing"), (fit, "fit_real_part")] {
            if on && self.count < 2 {
                return Err(StudyError::Invalid {
                    field: field(name),
                    rule: format!(
                        "needs at least 2 sweep values (`sweep.count` = {})",
                        self.count
                    ),
                });
            }
        }
        if crossing && self.parameter.integer() {
            return Err(StudyError::Invalid {
                field: field("find_crossing"),
                rule: format!(
                    "the crossing search needs a continuous parameter; `{}` takes whole numbers",
                    self.parameter.label()
                ),
            });
        }
        Ok(())
    }

    pub(super) fn validate(&self) -> Result<(), StudyError> {
        let bad = |f: &str, rule: String| {
            Err(StudyError::Invalid {
                field: format!("sweep.{f}"),
                rule,
            })
        };
        let p = self.parameter;
        if self.count == 0 || self.count > MAX_SWEEP_POINTS {
            return bad(
                "count",
                format!(
                    "must be between 1 and {MAX_SWEEP_POINTS}, got {}",
                    self.count
                ),
            );
        }
        for (f, v) in [("from", self.from), ("to", self.to)] {
            if !v.is_finite() {
                return bad(f, format!("must be a finite number, got {}", Short(v)));
            }
            if p.integer() && v.fract() != 0.0 {
                return bad(
                    f,
                    format!("`{}` takes whole numbers, got {}", p.label(), Short(v)),
                );
            }
            if let Some(rule) = p.check(v) {
                return bad(f, rule);
            }
        }
        if self.count == 1 && self.from != self.to {
            return bad(
                "to",
                format!(
                    "with count = 1 the range is a single value: `to` must equal `from` = {}, got {}",
                    Short(self.from),
                    Short(self.to)
                ),
            );
        }
        if self.count > 1 && !(self.to > self.from) {
            return bad(
                "to",
                format!(
                    "must be > `from` = {} when count = {} (sweeps run from `from` up to `to`), got {}",
                    Short(self.from),
                    self.count,
                    Short(self.to)
                ),
            );
        }
        if p.integer() && self.count > 1 {
            let step = (self.to - self.from) / (self.count - 1) as f64;
            if step.fract() != 0.0 {
                return bad(
                    "count",
                    format!(
                        "`{}` takes whole numbers: the step (to − from)/(count − 1) = {step} must be whole; use count = {} or a range divisible by count − 1",
                        p.label(),
                        (self.to - self.from) as usize + 1
                    ),
                );
            }
        }
        Ok(())
    }

    /// Sets the swept field to `v` in a merged model table.
    pub(super) fn apply(&self, t: &mut toml::Table, v: f64) -> Result<(), FieldError> {
        let kind = t.get("kind").and_then(|k| k.as_str()).unwrap_or("");
        let p = self.parameter;
        let need = |what: &str| FieldError {
            rel: String::new(),
            rule: format!("sweep parameter `{}` needs {what}", p.label()),
        };
        let rigid = kind == "rigid-body";
        if rigid && p != SweepParameter::Speed {
            return Err(need("a rotor model (`kind = \"rotor\"`)"));
        }
        let sub = |t: &toml::Table, key: &str, what: &str| -> Result<toml::Table, FieldError> {
            match t.get(key) {
                Some(Value::Table(b)) => Ok(b.clone()),
                _ => Err(need(what)),
            }
        };
        let float = Value::Float(v);
        let int = Value::Integer(v as i64);
        match p {
            SweepParameter::Speed if rigid => {
                let spin: Vec<f64> = t
                    .get("spin")
                    .and_then(|s| s.as_array())
                    .map(|a| {
                        a.iter()
                            .filter_map(|x| x.as_float().or(x.as_integer().map(|i| i as f64)))
                            .collect()
                    })
                    .unwrap_or_default();
                let n = spin.iter().map(|x| x * x).sum::<f64>().sqrt();
                let dir = if spin.len() == 3 && n > 0.0 {
                    [spin[0] / n, spin[1] / n, spin[2] / n]
                } else {
                    [1.0, 0.0, 0.0]
                };
                t.insert(
                    "spin".into(),
                    Value::Array(dir.iter().map(|d| Value::Float(d * v)).collect()),
                );
            }
            SweepParameter::Speed => {
                t.remove("speed_rpm");
                t.insert("speed".into(), float);
            }
            SweepParameter::SpeedRpm => {
                t.remove("speed");
                t.insert("speed_rpm".into(), float);
            }
            SweepParameter::Blades => {
                t.insert("blades".into(), int);
            }
            SweepParameter::BearingRadius => {
                t.insert("bearing_radius".into(), float);
            }
            SweepParameter::HubMass | SweepParameter::BearingMass => {
                let key = if p == SweepParameter::HubMass {
                    "hub"
                } else {
                    "bearing"
                };
                let mut b = sub(t, key, &format!("`model.{key}`"))?;
                b.insert("mass".into(), float);
                t.insert(key.into(), Value::Table(b));
            }
            SweepParameter::LoadFraction => {
                let mut l = sub(t, "loads", "`model.loads`")?;
                if l.get("kind").and_then(|k| k.as_str()) == Some("none") {
                    return Err(need("loads (`model.loads.kind` is `none`)"));
                }
                l.insert("fraction".into(), float);
                t.insert("loads".into(), Value::Table(l));
            }
            SweepParameter::BladeLength | SweepParameter::Elements | SweepParameter::Young => {
                let mut b = sub(t, "blade", "flexible blades (`model.blade`)")?;
                match p {
                    SweepParameter::BladeLength => {
                        b.insert("length".into(), float);
                    }
                    SweepParameter::Elements => {
                        b.insert("elements".into(), int);
                    }
                    _ => {
                        let mut m = match b.get("material") {
                            Some(Value::Table(m)) => m.clone(),
                            _ => {
                                let s = Material::steel();
                                let mut m = toml::Table::new();
                                m.insert("young".into(), Value::Float(s.young));
                                m.insert("poisson".into(), Value::Float(s.poisson));
                                m.insert("density".into(), Value::Float(s.density));
                                m
                            }
                        };
                        m.insert("young".into(), float);
                        b.insert("material".into(), Value::Table(m));
                    }
                }
                t.insert("blade".into(), Value::Table(b));
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sweep_values_are_equally_spaced_and_end_exactly() {
        let s = SweepSpec {
            parameter: SweepParameter::Speed,
            from: 0.0,
            to: 0.3,
            count: 4,
            find_crossing: false,
            fit_real_part: false,
            paper: vec![],
        };
        let v = s.values();
        assert_eq!(v.len(), 4);
        assert_eq!(v[0], 0.0);
        assert_eq!(v[3], 0.3);
        assert!((v[1] - 0.1).abs() < 1e-15);
        let one = SweepSpec {
            count: 1,
            to: 0.0,
            ..s
        };
        assert_eq!(one.values(), vec![0.0]);
    }
}
