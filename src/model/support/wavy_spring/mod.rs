//! Wavy friction spring (chapter IV): an open ring of bumps between the
//! bearing's outer race and the housing, a 2-D beam model (eqs. 57–59)
//! reduced to its contact nodes (eqs. 65–70).

pub mod beam;
pub mod geometry;
pub mod spring_support;
pub mod statics;
pub mod structure;

pub use beam::{BeamElement, StripSection};
pub use geometry::WavySpringGeometry;
pub use spring_support::{ContactForce, NodeContact, Reduction, WavySpring};
pub use statics::{StaticSolution, bump_foil_stiffness, node_load, race_load};
pub use structure::{Reduced, SpringStructure, solve_static};
