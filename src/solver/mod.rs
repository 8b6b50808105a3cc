//! The BCD / SCA solver and the schemes.

pub mod trajectory;
mod trajectory_surrogate;
