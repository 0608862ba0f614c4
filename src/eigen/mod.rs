//! Eigensolvers: they take matrices only.
