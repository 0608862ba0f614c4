//! Eigensolvers: they take matrices only.
pub mod krylov_schur;
