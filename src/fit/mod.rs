//! Fits of frequency-dependent support data (chapter V): elastomer O-ring
//! stiffness and loss factor as a stable, passive rational transfer function.

mod oring_data;
mod relaxation_fit;
mod squeeze_interpolation;
mod synthetic;

pub use oring_data::{OringData, OringPoint};
pub use relaxation_fit::{AutoFit, FitError, FitReport, MAX_POLE_GRID, PRUNE_RELATIVE, RelaxationModel, fit_relaxation, fit_relaxation_auto, fit_relaxation_pruned, pole_grid, significant_terms};
pub use squeeze_interpolation::{SqueezeModel, SqueezeSetFit, model_at_squeeze};
pub use synthetic::{FractionalZener, synthetic_viton};
