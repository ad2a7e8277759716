//! Sleeve (bushing) auxiliary bearing, chapter VI: an elastic, heat-conducting
//! ring modelled by 4-node isoparametric quadrilaterals in plane strain
//! (eqs. 80–87) with a thermal finite-element model on the same mesh
//! (eqs. 88–100) and the thermal load of expansion (eqs. 101–105).
//!
//! This folder holds the finite-element model: the ring's mesh, the element
//! matrices and their assembly. The contact with the rotor (eqs. 107–112) and
//! the bearing's place behind the [`Component`](crate::model::component::Component)
//! contract come on top of it (issue #17).

// Element matrices are written with the equations' indices (K_ij, B_mc).
#![allow(clippy::needless_range_loop)]

mod assembly;
mod conduction;
mod material;
mod mesh;
mod plane_strain;
mod quad4;

pub use assembly::{SleeveMatrices, SleeveThermalMatrices};
pub use conduction::Conduction;
pub use material::{MATERIALS, SleeveMaterial};
pub use mesh::RingMesh;
pub use plane_strain::PlaneStrain;
