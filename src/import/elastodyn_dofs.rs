//! ElastoDyn's degree-of-freedom switches (`FlapDOF1` … `PtfmYDOF` of the main file)
//! and what each means for the rotor model built here.
//!
//! ElastoDyn is an assumed-modes code: each switch turns one of its generalized
//! coordinates on or off. The rotor here is a finite-element model of blades, hub,
//! bearings and drivetrain on a fixed support, so a switch is either *applied* (it
//! selects a part of our model), *ignored* (the coordinate has no counterpart here;
//! the reason is one of the notes) or *refused* (it asks for physics the model does not
//! have, so the result would silently differ from the deck's).
//!
//! | switch | treatment |
//! |---|---|
//! | `DrTrDOF` | applied: `True` with `DTTorSpr > 0`: the low-speed shaft is the torsional spring–damper `DTTorSpr`, `DTTorDmp`; `False`: a rigid shaft (`r² J_gen` on the hub: the spring → ∞ limit). `True` with `DTTorSpr = 0` is refused (a shaft without spring decouples the generator). |
//! | `GenDOF` | applied: `True`: the generator turns freely (the free rotation mode stays a zero); `False`: the generator speed is held, which for a linearization is the brake (`drivetrain.brake = true`: the generator locked in the rotating frame; with a rigid shaft the hub is locked). |
//! | `FlapDOF1`, `FlapDOF2`, `EdgeDOF` | ignored: they select ElastoDyn's assumed blade mode shapes; the finite-element blade has all its bending modes, and the modes ElastoDyn keeps are among them. |
//! | `TeetDOF` | ignored for 3 or more blades (ElastoDyn ignores it too); refused when `True` on a 2-bladed rotor (no teeter hinge here). |
//! | `PitchDOF` | refused when `True` (blade pitch flexibility: the blades are held at `BlPitch` here); ignored when `False`. |
//! | `YawDOF`, `TwFADOF1/2`, `TwSSDOF1/2`, `PtfmSgDOF` … `PtfmYDOF` | ignored: the nacelle, tower and platform are not part of the model; the rotor turns on a fixed support, as with these switches `False`. |
//!
//! A study overrides any switch with `elastodyn_dofs = { GenDOF = false, … }` beside
//! the rotor-level `elastodyn` (see `crate::study::imports`).

use super::text::Keywords;
use super::ImportError;
use std::path::Path;

/// How the rotor model treats one switch.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Kind {
    Drivetrain,
    Generator,
    BladeMode,
    Teeter,
    Pitch,
    Support,
}

/// ElastoDyn's switches in the order of its main file.
const SWITCHES: [(&str, Kind); 18] = [
    ("FlapDOF1", Kind::BladeMode),
    ("FlapDOF2", Kind::BladeMode),
    ("EdgeDOF", Kind::BladeMode),
    ("PitchDOF", Kind::Pitch),
    ("TeetDOF", Kind::Teeter),
    ("DrTrDOF", Kind::Drivetrain),
    ("GenDOF", Kind::Generator),
    ("YawDOF", Kind::Support),
    ("TwFADOF1", Kind::Support),
    ("TwFADOF2", Kind::Support),
    ("TwSSDOF1", Kind::Support),
    ("TwSSDOF2", Kind::Support),
    ("PtfmSgDOF", Kind::Support),
    ("PtfmSwDOF", Kind::Support),
    ("PtfmHvDOF", Kind::Support),
    ("PtfmRDOF", Kind::Support),
    ("PtfmPDOF", Kind::Support),
    ("PtfmYDOF", Kind::Support),
];

/// The switch named `name` (any letter case, as ElastoDyn reads it) in ElastoDyn's
/// spelling, if it is one.
pub fn switch_name(name: &str) -> Option<&'static str> {
    SWITCHES
        .iter()
        .find(|(n, _)| n.eq_ignore_ascii_case(name))
        .map(|(n, _)| *n)
}

/// Every switch name, comma-separated (for error messages).
pub fn switch_names() -> String {
    SWITCHES.map(|(n, _)| n).join(", ")
}

/// One switch as the main file gives it.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct DofSwitch {
    /// ElastoDyn's spelling (`GenDOF`).
    pub name: &'static str,
    pub value: bool,
    /// 1-based line of the main file.
    pub line: usize,
}

/// The switches an ElastoDyn main file gives (absent ones are left out: older files
/// lack `PitchDOF`).
#[derive(Clone, Debug, Default, PartialEq, serde::Serialize)]
pub struct DofSwitches(pub Vec<DofSwitch>);

/// What the switches select in the rotor model.
#[derive(Clone, Debug, PartialEq)]
pub struct AppliedDofs {
    /// The low-speed shaft is the deck's torsional spring–damper (`DrTrDOF`);
    /// `false`: a rigid shaft.
    pub shaft_flexible: bool,
    /// The generator turns freely (`GenDOF`); `false`: held (the brake).
    pub generator_free: bool,
    /// One sentence per switch that is ignored, with the reason.
    pub notes: Vec<String>,
}

/// A switch asking for something the model cannot represent.
#[derive(Clone, Debug, PartialEq)]
pub struct Refusal {
    pub name: &'static str,
    pub value: bool,
    /// The main file's line when the value is the deck's; `None`: the study's override.
    pub line: Option<usize>,
    pub reason: String,
}

impl Refusal {
    /// As an error of the main file `file` (a refusal of the deck's own value).
    pub fn into_import_error(self, file: &Path) -> ImportError {
        ImportError::Unsupported {
            file: file.to_path_buf(),
            line: self.line.unwrap_or(0),
            field: self.name.into(),
            reason: format!(
                "{}: {}",
                if self.value { "True" } else { "False" },
                self.reason
            ),
        }
    }
}

impl DofSwitches {
    /// Reads every switch present in the main file's keywords.
    pub(crate) fn read(kw: &Keywords) -> Result<Self, ImportError> {
        let mut out = Vec::new();
        for (name, _) in SWITCHES {
            if let Some(value) = kw.flag(&[name])? {
                let line = kw.entry(&[name])?.map_or(0, |e| e.line);
                out.push(DofSwitch { name, value, line });
            }
        }
        Ok(Self(out))
    }

    /// The deck's value of switch `name`, if the file gives it.
    pub fn get(&self, name: &str) -> Option<bool> {
        self.0.iter().find(|s| s.name == name).map(|s| s.value)
    }

    /// Applies the switches to a rotor of `blades` blades whose shaft spring is
    /// `shaft_stiffness` [N·m/rad], after the study's `overrides` (ElastoDyn
    /// spellings, see [`switch_name`]). A switch absent from both is `True`
    /// (ElastoDyn's full model), except `PitchDOF` (absent from older files) and
    /// `TeetDOF`, `False`, and `DrTrDOF`, flexible when the spring is > 0.
    pub fn apply(
        &self,
        blades: usize,
        shaft_stiffness: f64,
        overrides: &[(&'static str, bool)],
    ) -> Result<AppliedDofs, Refusal> {
        let value = |name: &'static str| -> (bool, Option<usize>) {
            if let Some((_, v)) = overrides.iter().find(|(n, _)| *n == name) {
                return (*v, None);
            }
            match self.0.iter().find(|s| s.name == name) {
                Some(s) => (s.value, Some(s.line)),
                None => match name {
                    "PitchDOF" | "TeetDOF" => (false, None),
                    "DrTrDOF" => (shaft_stiffness > 0.0, None),
                    _ => (true, None),
                },
            }
        };
        let refuse = |name, (value, line): (bool, Option<usize>), reason: &str| Refusal {
            name,
            value,
            line,
            reason: reason.into(),
        };
        let mut notes = Vec::new();
        let mut support = Vec::new();
        let mut modes = Vec::new();
        let given = |name: &str| {
            overrides.iter().any(|(n, _)| *n == name) || self.0.iter().any(|s| s.name == name)
        };
        for (name, kind) in SWITCHES.into_iter().filter(|(n, _)| given(n)) {
            let (on, line) = value(name);
            match kind {
                Kind::Drivetrain if on && shaft_stiffness <= 0.0 => {
                    return Err(refuse(
                        name,
                        (on, line),
                        "a flexible drivetrain with DTTorSpr = 0 has no shaft spring and leaves the generator decoupled; set DrTrDOF False for a rigid shaft, or give DTTorSpr > 0",
                    ))
                }
                Kind::Pitch if on => {
                    return Err(refuse(
                        name,
                        (on, line),
                        "a blade pitch degree of freedom (pitch-actuator spring and damper) is not modelled: the blades are held at BlPitch; set PitchDOF False",
                    ))
                }
                Kind::Teeter if on && blades == 2 => {
                    return Err(refuse(
                        name,
                        (on, line),
                        "a teetering hub is not modelled; set TeetDOF False",
                    ))
                }
                Kind::Teeter if on => notes.push(format!(
                    "TeetDOF ignored: a teeter hinge exists only on 2-bladed rotors (this one has {blades})"
                )),
                Kind::BladeMode => modes.push(format!("{name} = {}", label(on))),
                Kind::Support if on => support.push(name),
                _ => {}
            }
        }
        if !modes.is_empty() {
            notes.push(format!(
                "{} ignored: they select ElastoDyn's assumed blade mode shapes; the finite-element blade has all its bending modes",
                modes.join(", ")
            ));
        }
        if !support.is_empty() {
            notes.push(format!(
                "{} ignored: no nacelle, tower or platform is modelled; the rotor turns on a fixed support",
                support.join(", ")
            ));
        }
        Ok(AppliedDofs {
            shaft_flexible: value("DrTrDOF").0,
            generator_free: value("GenDOF").0,
            notes,
        })
    }
}

fn label(on: bool) -> &'static str {
    if on {
        "True"
    } else {
        "False"
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn switches(pairs: &[(&'static str, bool)]) -> DofSwitches {
        DofSwitches(
            pairs
                .iter()
                .enumerate()
                .map(|(i, &(name, value))| DofSwitch {
                    name,
                    value,
                    line: i + 7,
                })
                .collect(),
        )
    }

    #[test]
    fn drivetrain_and_generator_switches_select_the_model() {
        let s = switches(&[("DrTrDOF", false), ("GenDOF", true), ("YawDOF", true)]);
        let a = s.apply(3, 8.7e8, &[]).unwrap();
        assert!(!a.shaft_flexible && a.generator_free);
        assert!(
            a.notes.iter().any(|n| n.starts_with("YawDOF ignored")),
            "{:?}",
            a.notes
        );
        // the study's override wins
        let a = s
            .apply(3, 8.7e8, &[("DrTrDOF", true), ("GenDOF", false)])
            .unwrap();
        assert!(a.shaft_flexible && !a.generator_free);
        // absent switches: ElastoDyn's full model
        let a = DofSwitches::default().apply(3, 8.7e8, &[]).unwrap();
        assert!(a.shaft_flexible && a.generator_free);
    }

    #[test]
    fn unmodelled_switches_are_refused_with_their_line() {
        let s = switches(&[("PitchDOF", true)]);
        let r = s.apply(3, 8.7e8, &[]).unwrap_err();
        assert_eq!((r.name, r.value, r.line), ("PitchDOF", true, Some(7)));
        assert!(s.apply(3, 8.7e8, &[("PitchDOF", false)]).is_ok());
        let r = switches(&[("TeetDOF", true)])
            .apply(2, 1.0, &[])
            .unwrap_err();
        assert_eq!(r.name, "TeetDOF");
        assert!(switches(&[("TeetDOF", true)]).apply(3, 1.0, &[]).is_ok());
        // a flexible shaft without spring; from the override, no line
        let r = DofSwitches::default()
            .apply(3, 0.0, &[("DrTrDOF", true)])
            .unwrap_err();
        assert_eq!((r.name, r.line), ("DrTrDOF", None));
        assert!(switches(&[("DrTrDOF", false)]).apply(3, 0.0, &[]).is_ok());
        assert_eq!(switch_name("gendof"), Some("GenDOF"));
        assert_eq!(switch_name("GenDOFs"), None);
    }
}
