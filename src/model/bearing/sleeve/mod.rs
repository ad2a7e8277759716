//! Sleeve (bushing) auxiliary bearing, chapter VI: an elastic, heat-conducting
//! ring modelled by 4-node isoparametric quadrilaterals in plane strain
//! (eqs. 80–87) with a thermal finite-element model on the same mesh
//! (eqs. 88–100) and the thermal load of expansion (eqs. 101–105).
//!
//! The folder follows the chapter: the ring's mesh and element matrices, their
//! assembly, the mounted and reduced structure, the heat conduction, the
//! node contact with the rotor (eqs. 107–112), and the bearing behind the
//! [`Component`](crate::model::component::Component) contract.

// Element matrices are written with the equations' indices (K_ij, B_mc).
#![allow(clippy::needless_range_loop)]

mod assembly;
mod bearing;
mod contact;
mod conduction;
mod heat;
mod material;
mod mesh;
mod plane_strain;
mod quad4;
mod structure;

pub use bearing::{SleeveBearing, SleeveFields, peak_von_mises};
pub use contact::{NodeContact, NodeForce};
pub use assembly::{SleeveMatrices, SleeveThermalMatrices};
pub use conduction::Conduction;
pub use heat::SleeveHeat;
pub use material::{MATERIALS, SleeveMaterial};
pub use mesh::RingMesh;
pub use plane_strain::{PlaneStrain, von_mises};
pub use structure::{SleeveMount, SleeveReduction, SleeveStructure};
