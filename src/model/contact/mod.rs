//! Contact laws: rotor–race Hertzian line contact and Stribeck friction.

mod line_contact;
mod stribeck;

pub use line_contact::LineContact;
pub use stribeck::StribeckFriction;
