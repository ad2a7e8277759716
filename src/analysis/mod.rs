//! Linear analyses of the rotor on its linear supports.

mod campbell;

pub use campbell::{CampbellPoint, Mode, Whirl, campbell, critical_speeds};
