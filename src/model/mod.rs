//! The physical parts of a rotor–auxiliary-bearing system: data plus equations.

pub mod amb;
pub mod bearing;
pub mod component;
pub mod contact;
pub mod dense_rows;
pub mod linear_structure;
pub mod material;
pub mod modal_basis;
pub mod rotor;
pub mod squeeze_film;
pub mod support;
pub mod thermal;

/// Standard gravity, m/s².
pub const STANDARD_GRAVITY: f64 = 9.806_65;
