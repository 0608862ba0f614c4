//! Coordinate transformations: the floating frame of the rotating centre (Eqs. 4–8)
//! and the Multi-Blade Coordinate transformation (Sec. 2.4).
pub mod floating_frame;
pub mod mbc;
pub mod rotation_symmetry;
