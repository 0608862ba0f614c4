//! Kinematics of the rotor: the absolute pose of every body ([`floating_frame::State`]),
//! the floating frame of the rotating centre (Eqs. 4–8) that maps increments and
//! forces between absolute and hub-relative coordinates, and the body velocities and
//! accelerations of a steady spin or a spin-up ([`motion::Motion`]).
pub mod floating_frame;
pub mod motion;
