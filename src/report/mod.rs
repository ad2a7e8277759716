//! Plots and exports drawn from results. Nothing here computes physics.

mod convergence_plot;
mod drop_plots;
mod history_csv;
pub mod optuna;
mod png;
mod sleeve_fields;
mod spectrum_plots;
mod study_plots;

pub use convergence_plot::{Series, write_convergence_plot};
pub use drop_plots::{write_damage_plots, write_drop_plots};
pub use history_csv::{parse_history_csv, write_history_csv};
pub use png::svg_to_png;
pub use sleeve_fields::write_sleeve_field_plots;
pub use spectrum_plots::{write_hill_plot, write_spectrum_plot, write_waterfall_plot};
pub use study_plots::{write_fit_plot, write_map_plots, write_pareto_plot};

use std::path::Path;

use crate::case::BuiltCase;
use crate::sim::DropResult;

/// Writes `summary.json`, `history.csv` and the SVG plots of a drop into `dir`.
pub fn write_drop(dir: &Path, case: &BuiltCase, result: &DropResult) -> std::io::Result<()> {
    let json = serde_json::to_string_pretty(&result.summary).map_err(std::io::Error::other)?;
    std::fs::write(dir.join("summary.json"), json + "\n")?;
    write_history_csv(&dir.join("history.csv"), case, &result.history)?;
    write_drop_plots(dir, case, &result.history).map_err(|e| std::io::Error::other(e.to_string()))?;
    write_damage_plots(dir, case, &result.damage).map_err(|e| std::io::Error::other(e.to_string()))?;
    write_sleeve_field_plots(dir, case, result).map_err(|e| std::io::Error::other(e.to_string()))?;
    Ok(())
}
