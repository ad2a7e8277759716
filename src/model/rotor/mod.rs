//! Flexible rotor: Timoshenko beam elements, rigid disks and their assembly, eq. (28).
//!
//! Every node carries four degrees of freedom `[y, z, θy, θz]`: two lateral
//! translations and two tilts. `x` is the spin axis; `z` points up, so gravity
//! acts along −z. Spin Ω is positive about +x (surface points move from +y
//! towards +z), and an orbit running the same way is *forward* whirl.

mod disk;
mod imbalance;
mod dof;
mod rayleigh;
#[allow(clippy::module_inception)]
mod rotor;
mod timoshenko_element;

pub use disk::Disk;
pub use imbalance::Imbalance;
pub use dof::{DOF_PER_NODE, Dof, dof_index};
pub use rayleigh::{RIGID_BODY_LIMIT_HZ, RayleighDamping, is_rigid_body};
pub use rotor::{LinearSupport, Rotor, RotorMatrices};
pub use timoshenko_element::{ElementMatrices, TimoshenkoElement};
