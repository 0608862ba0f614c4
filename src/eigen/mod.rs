//! Eigenanalysis of the descriptor pencil: assembly (Eq. 12), solvers that take only
//! matrices (dense, Krylov–Schur), and the modal layer that knows which eigenvalues
//! are which.
pub mod dense;
pub mod krylov_schur;
pub mod modes;
pub mod pencil;
pub mod sparse;
