//! The modal layer: what engineers read from a spectrum.
//!
//! - [`modes`]: one row per mode (conjugate pairs merged, real roots on their own
//!   rows, repeated eigenvalues written in pure blade harmonics by [`cluster`]),
//!   each decomposed ([`participation`]) and named ([`name`]); the [`ModeLimit`] of
//!   the modes shown;
//! - [`layout`]: where each coordinate sits on the rotor (hub, generator, blade
//!   bodies with their span stations and coned frames, mass weights);
//! - [`shape`]: blade flap / edge / torsion / axial deflection against the span;
//! - [`track`]: modes followed along a sweep by MAC and the Hungarian assignment
//!   ([`assign`]), with a confidence and bisection of uncertain steps; (nearly)
//!   degenerate clusters compared per subspace ([`subspace`]).
//!
//! Everything works on eigenvectors in physical floating-frame coordinates
//! ([`crate::kinematics::floating_frame`]), whatever solver produced them.

pub mod assign;
pub mod cluster;
pub mod layout;
pub mod modes;
pub mod name;
pub mod participation;
pub mod shape;
pub mod subspace;
pub mod track;

pub use layout::Layout;
pub use modes::{accuracy_bound, modes, ModalSet, Mode, ModeLimit, SpectrumInput};
pub use name::{Harmonic, Motion};
pub use participation::Participation;
pub use shape::{shape, ModeShape};
pub use track::{mac, track, track_watched, Line, LineEnd, LinePoint, TrackParams, Tracking};
