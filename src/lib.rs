//! Linearized multibody eigenanalysis of the free rotation mode of multi-bladed rotors.
pub mod eigen;
pub mod report;
