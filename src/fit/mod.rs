//! Fits of frequency-dependent support data (chapter V): elastomer O-ring
//! stiffness and loss factor as a stable, passive rational transfer function.

mod oring_data;
mod relaxation_fit;
mod synthetic;

pub use oring_data::{OringData, OringPoint};
pub use relaxation_fit::{FitError, FitReport, RelaxationModel, fit_relaxation, fit_relaxation_auto, pole_grid};
pub use synthetic::{FractionalZener, synthetic_viton};
