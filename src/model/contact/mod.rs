//! Contact laws: rotor–race Hertzian line contact, ball–race point contact, Stribeck friction.

mod line_contact;
mod point_contact;
mod shaft_race;
mod stribeck;

pub use line_contact::LineContact;
pub use point_contact::{HertzPoint, PointContact, elliptic_integrals, orthogonal_shear_ratio};
pub use shaft_race::{RaceMotion, ShaftRaceContact, ShaftRaceState};
pub use stribeck::StribeckFriction;
