//! Study descriptions, runner and results.
