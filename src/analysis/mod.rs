//! Linear analyses of the rotor on its linear supports.

mod bearing_stiffness;
mod campbell;
pub mod hill;
pub mod spectrum;

pub use bearing_stiffness::radial_stiffness;
pub use campbell::{CampbellPoint, Mode, Whirl, campbell, critical_speeds};
