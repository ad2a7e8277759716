//! Squeeze film of a centre-grooved damper (chapter III): the Reynolds
//! equation with temporal fluid inertia (eq. 44) on the unwrapped film, solved
//! by linear triangles (eqs. 45–51), and the film's force split into a damping
//! part and an added-mass part (eqs. 52–53).
//!
//! - [`film`] — the film's data: radius, axial zones (lands and grooves with
//!   their clearances), fluid, cavitation model;
//! - [`mesh`] — the unwrapped film's triangles and the weights that turn
//!   nodal pressures into a force on the journal (the race);
//! - [`reynolds`] — the reference finite-element solve at one instant;
//! - [`film_table`] — the same solve tabulated once over the eccentricity, in
//!   the frame of the eccentricity (the fast path of a drop);
//! - [`layered_annulus`] — closed forms of the centred film, zone by zone
//!   (eq. 44 and the linear bulk-flow model), for validation.

pub mod film;
pub mod film_table;
pub mod layered_annulus;
pub mod mesh;
pub mod reynolds;

pub use film::{Cavitation, FilmZone, FluidInertia, SqueezeFilm};
pub use film_table::FilmTable;
pub use mesh::FilmMesh;
pub use reynolds::{FilmForce, ReynoldsSolver};
