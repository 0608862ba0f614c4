//! Readers of the blade and rotor files of the field: OpenFAST ElastoDyn decks,
//! BModes `.bmi` decks and windIO v2 turbine YAML. Each turns a file into a
//! [`BladeStructure`] (spanwise properties in SI units and the sign conventions of
//! [`crate::model::blade_structure`]) plus a [`RotorDeck`] of the rotor-level data
//! (hub, drivetrain, precone, pitch, speed). No solver code lives here.
//!
//! # Frames and signs shared by all readers
//! The blade frame H_i of [`crate::model::rotor`] has x along the span, y in the rotor
//! plane in the direction of positive rotor torque and z along the rotor axis X. The
//! readers take **X pointing downwind** (the rotor turns about +X, clockwise seen from
//! upwind, as ElastoDyn's rotor does). Hence, at zero twist and pitch, the section's
//! leading edge points to +y, its trailing edge to −y and its suction side (the
//! downwind face) to +z. A blade-section angle "positive toward feather" (leading edge
//! turning upwind: ElastoDyn `StrcTwst` and `BlPitch`, BModes `str_tw` and `bl_thp`,
//! windIO `twist`) is a rotation about −x, so it enters our `twist` / `pitch` (rotations
//! about +x) with a minus sign. A precone "positive tip downwind" (ElastoDyn
//! `PreCone`, BModes `precone`) tilts the tip toward +X.
//!
//! Every reader lists what it assumed or left out of the model in
//! [`RotorDeck::notes`]; nothing is dropped silently.

pub mod bmodes;
pub mod elastodyn;
pub mod elastodyn_dofs;
mod section6;
mod text;
pub mod windio;

use crate::model::blade_structure::BladeStructure;
use crate::model::ModelError;
use std::path::{Path, PathBuf};

pub use elastodyn::{ElastoDynOptions, TorsionAxial};
pub use elastodyn_dofs::{AppliedDofs, DofSwitches, Refusal};
pub use section6::{reduce_section, ReducedSection, SectionCouplings};

/// Errors of the readers. Each names the file, the 1-based line where it applies and
/// the file's own name of the field.
#[derive(Debug, thiserror::Error)]
pub enum ImportError {
    #[error("{}: cannot read the file: {source}", file.display())]
    Io {
        file: PathBuf,
        #[source]
        source: std::io::Error,
    },
    #[error("{}: missing field `{field}`{hint}", file.display())]
    Missing {
        file: PathBuf,
        field: String,
        /// Extra guidance, empty or starting with "; ".
        hint: String,
    },
    #[error("{}:{line}: field `{field}` is given twice (first on line {first_line})", file.display())]
    Duplicate {
        file: PathBuf,
        line: usize,
        field: String,
        first_line: usize,
    },
    #[error("{}:{line}: field `{field}`: cannot read {value:?} as {expected}", file.display())]
    Parse {
        file: PathBuf,
        line: usize,
        field: String,
        value: String,
        expected: String,
    },
    #[error("{}:{line}: field `{field}` = {value}: {rule}", file.display())]
    OutOfRange {
        file: PathBuf,
        line: usize,
        field: String,
        value: String,
        rule: String,
    },
    #[error("{}:{line}: field `{field}`: expected {expected}, found {found}", file.display())]
    Count {
        file: PathBuf,
        line: usize,
        field: String,
        expected: String,
        found: String,
    },
    #[error("{}:{line}: field `{field}`: {reason}", file.display())]
    Unsupported {
        file: PathBuf,
        line: usize,
        field: String,
        reason: String,
    },
    #[error("{}:{line}: YAML syntax error: {message}", file.display())]
    Syntax {
        file: PathBuf,
        line: usize,
        message: String,
    },
    #[error("{}: the imported blade is invalid: {source}", file.display())]
    Blade {
        file: PathBuf,
        #[source]
        source: ModelError,
    },
}

/// The hub as a rigid body on the rotor axis.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct HubDeck {
    /// Hub mass [kg].
    pub mass: f64,
    /// Hub mass moment of inertia about the rotor axis [kg·m²].
    pub axial_inertia: f64,
    /// Distance from the rotor apex to the hub mass centre along the rotor axis, + downwind
    /// [m], where the file gives it.
    pub cm_offset: Option<f64>,
}

/// The drivetrain between the rotor and the generator.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct DrivetrainDeck {
    /// Gearbox ratio n (generator speed / rotor speed) [−].
    pub gearbox_ratio: f64,
    /// Gearbox efficiency as a fraction [−].
    pub gearbox_efficiency: f64,
    /// Generator rotor inertia about its own shaft (the high-speed shaft; the low-speed
    /// shaft of a direct drive) [kg·m²].
    pub generator_inertia: f64,
    /// Low-speed-shaft torsional stiffness [N·m/rad].
    pub shaft_stiffness: f64,
    /// Low-speed-shaft torsional damping [N·m·s/rad].
    pub shaft_damping: f64,
    /// ElastoDyn `GenDOF`: generator speed free (true) or held (false), where given.
    pub generator_free: Option<bool>,
    /// ElastoDyn `DrTrDOF`: drivetrain torsion enabled, where given.
    pub shaft_flexible: Option<bool>,
}

/// Rotor-level data of a deck, SI units and the frames of this module.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct RotorDeck {
    /// The file read (the main file for multi-file decks).
    pub source: PathBuf,
    /// Number of blades, where the file gives it (BModes decks describe one blade).
    pub blades: Option<usize>,
    /// Distance from the rotor apex to the blade root along the (coned) pitch axis [m].
    pub hub_radius: f64,
    /// Distance from the rotor apex to the blade tip along the (coned) pitch axis [m].
    pub tip_radius: f64,
    /// Precone [rad], positive tilting the tip downwind (toward +X).
    pub precone: f64,
    /// Blade pitch [rad], a rotation of the blade about its span axis +x (so a pitch
    /// toward feather is negative).
    pub pitch: f64,
    /// Rotor speed Ω [rad/s]: ElastoDyn's initial speed, BModes' speed, windIO's rated
    /// speed.
    pub rotor_speed: Option<f64>,
    pub hub: Option<HubDeck>,
    pub drivetrain: Option<DrivetrainDeck>,
    /// ElastoDyn's degree-of-freedom switches (ElastoDyn main files only), applied by a
    /// rotor-level import ([`elastodyn_dofs`]).
    pub dofs: Option<DofSwitches>,
    /// Finite-element boundaries suggested by the file as span fractions (BModes
    /// `el_loc`), if any.
    pub element_boundaries: Option<Vec<f64>>,
    /// What the reader assumed, converted or left out, one sentence each.
    pub notes: Vec<String>,
}

impl RotorDeck {
    fn new(source: &Path) -> Self {
        Self {
            source: source.to_path_buf(),
            blades: None,
            hub_radius: 0.0,
            tip_radius: 0.0,
            precone: 0.0,
            pitch: 0.0,
            rotor_speed: None,
            hub: None,
            drivetrain: None,
            dofs: None,
            element_boundaries: None,
            notes: Vec::new(),
        }
    }
}

/// `rpm` → rad/s.
pub(crate) const RPM: f64 = std::f64::consts::PI / 30.0;
/// degrees → rad.
pub(crate) const DEG: f64 = std::f64::consts::PI / 180.0;

/// Reads an ElastoDyn main file and its blade file (see [`elastodyn::read`]).
pub fn read_elastodyn(
    main: &Path,
    options: &ElastoDynOptions,
) -> Result<(BladeStructure, RotorDeck), ImportError> {
    elastodyn::read(main, options)
}

/// Reads a BModes `.bmi` blade deck and its section-property file (see [`bmodes::read`]).
pub fn read_bmodes(bmi: &Path) -> Result<(BladeStructure, RotorDeck), ImportError> {
    bmodes::read(bmi)
}

/// Reads the blade, hub and drivetrain of a windIO v2 turbine file (see [`windio::read`]).
pub fn read_windio(yaml: &Path) -> Result<(BladeStructure, RotorDeck), ImportError> {
    windio::read(yaml).map(|(b, d, _)| (b, d))
}

/// The file a blade (and its rotor) comes from, as a study file names it. The study
/// file's syntax maps onto it one to one: `blade = { elastodyn = "…_ElastoDyn.dat" }`,
/// `{ windio = "….yaml" }`, `{ bmodes = "….bmi" }`; a bare ElastoDyn *blade* file
/// needs the blade length, which only the main file holds.
#[derive(Clone, Debug, PartialEq)]
pub enum DeckSource {
    /// An ElastoDyn main file (its blade file is named inside).
    ElastoDyn(PathBuf),
    /// An ElastoDyn blade file alone, with the blade length TipRad − HubRad [m].
    ElastoDynBlade { path: PathBuf, length: f64 },
    /// A BModes `.bmi` blade deck.
    Bmodes(PathBuf),
    /// A windIO v2 turbine file.
    Windio(PathBuf),
}

impl DeckSource {
    /// Reads the deck; relative paths are taken relative to `base` (the directory of
    /// the study file). A bare blade file gives a [`RotorDeck`] with only the radii.
    pub fn read(
        &self,
        base: &Path,
        options: &ElastoDynOptions,
    ) -> Result<(BladeStructure, RotorDeck), ImportError> {
        match self {
            DeckSource::ElastoDyn(p) => elastodyn::read(&base.join(p), options),
            DeckSource::ElastoDynBlade { path, length } => {
                let file = base.join(path);
                if !(length.is_finite() && *length > 0.0) {
                    return Err(ImportError::OutOfRange {
                        file,
                        line: 0,
                        field: "length".into(),
                        value: format!("{length}"),
                        rule: "a bare ElastoDyn blade file needs the blade length > 0 m".into(),
                    });
                }
                let (blade, notes) = elastodyn::read_blade(&file, *length, options)?;
                let mut deck = RotorDeck::new(&file);
                deck.tip_radius = *length;
                deck.notes = notes;
                deck.notes.push(
                    "bare blade file: hub radius 0 and no rotor data (the main file holds them)"
                        .into(),
                );
                Ok((blade, deck))
            }
            DeckSource::Bmodes(p) => bmodes::read(&base.join(p)),
            DeckSource::Windio(p) => read_windio(&base.join(p)),
        }
    }
}

/// The text of a deck file if it is a regular file within the size cap (for sniffing
/// its format), else `None`.
pub fn read_deck_text(path: &Path) -> Option<String> {
    text::read_bytes(path)
        .ok()
        .map(|b| String::from_utf8_lossy(&b).into_owned())
}

/// Resolves `name` (as written in `file`) relative to the directory of `file`.
pub(crate) fn sibling(file: &Path, name: &str) -> PathBuf {
    let p = Path::new(name);
    if p.is_absolute() {
        p.to_path_buf()
    } else {
        file.parent().unwrap_or(Path::new("")).join(p)
    }
}

/// Validates an imported blade, wrapping the error with the file.
pub(crate) fn checked(file: &Path, blade: BladeStructure) -> Result<BladeStructure, ImportError> {
    blade
        .validate("blade")
        .map_err(|source| ImportError::Blade {
            file: file.to_path_buf(),
            source,
        })?;
    Ok(blade)
}
