//! Subcommands. Each parses its arguments into a request and calls the library.

mod bearing_stiffness;
mod bench;
mod bench_optimizer;
mod calibrate;
mod fit_oring;
mod hill;
mod modes;
mod optimize;
mod rainflow;
mod scale_out;
mod serve;
mod sfd_coefficients;
mod simulate;
mod spectrum;
mod study;
mod thermal_network;
mod wfs_static;

use std::path::PathBuf;

use clap::{Parser, Subcommand};

use catcher::case::Override;

#[derive(Parser, Debug)]
#[command(name = "catcher", version, about = "Rotor-drop simulation and auxiliary-bearing damper design")]
pub struct Cli {
    #[command(subcommand)]
    pub command: Command,
}

#[derive(Subcommand, Debug)]
pub enum Command {
    /// Simulate one rotor drop and write summary.json, history.csv and plots.
    Simulate(simulate::Args),
    /// Natural frequencies of the rotor on its linear supports vs spin speed.
    Modes(modes::Args),
    /// Measure simulation speed on a case, or the optimiser on test functions (`bench optimizer`).
    Bench(bench::Args),
    /// Run, list, show and delete studies.
    #[command(subcommand)]
    Study(study::StudyCommand),
    /// The Pareto front of a study.
    Pareto(study::ParetoArgs),
    /// Green-region design map of a study over two parameters.
    Map(study::MapArgs),
    /// Rainflow cycles and Miner damage of a stress history.
    Rainflow(rainflow::Args),
    /// Fit the S–N curve coefficient so a case gives a target fatigue life.
    CalibrateLife(calibrate::Args),
    /// Linearised radial stiffness of the case's ball bearings vs speed (Fig. 14).
    BearingStiffness(bearing_stiffness::Args),
    /// Every resistance and thermal capacity of each ball AB's thermal network (Table 1).
    ThermalNetwork(thermal_network::Args),
    /// Fit a stable, passive rational model to O-ring stiffness data.
    FitOring(fit_oring::Args),
    /// Damping and added mass of a squeeze-film damper on a small centred orbit (Fig. 27, Table 3).
    SfdCoefficients(sfd_coefficients::Args),
    /// Write the illustrative (synthetic) O-ring data sets.
    OringSynthetic(fit_oring::SyntheticArgs),
    /// A case's wavy friction spring alone under a static load on its race (Figs. 46–47).
    WfsStatic(wfs_static::Args),
    /// The design-optimisation service: HTTP API, job queue and web page on the study store.
    Serve(serve::Args),
    /// Spectra of a drop (displacement, contact force, full spectrum) and its waterfall (Figs. 106, 113).
    Spectrum(spectrum::Args),
    /// Mathieu–Hill stability chart of the rotor bouncing on its AB (section 7.3, eqs. 114–125).
    Hill(hill::Args),
}

/// Bad command-line input (exit status 2).
#[derive(Debug, thiserror::Error)]
#[error("{0}")]
pub struct UsageError(pub String);

/// Case file plus `--set` overrides, shared by the subcommands that read a case.
#[derive(clap::Args, Debug)]
pub struct CaseArgs {
    /// Case file (TOML).
    pub case: PathBuf,
    /// Override a case field by dotted path, e.g. `--set bearing.friction.mu_dynamic=0.1` (repeatable).
    #[arg(long = "set", value_name = "PATH=VALUE")]
    pub overrides: Vec<String>,
}

impl CaseArgs {
    pub fn load(&self) -> anyhow::Result<catcher::case::BuiltCase> {
        let overrides: Vec<Override> =
            self.overrides.iter().map(|s| s.parse()).collect::<Result<_, catcher::case::CaseError>>()?;
        Ok(catcher::case::load(&self.case, &overrides)?)
    }
}

pub fn run(cli: Cli) -> anyhow::Result<()> {
    match cli.command {
        Command::Simulate(a) => simulate::run(a),
        Command::Modes(a) => modes::run(a),
        Command::Bench(a) => bench::run(a),
        Command::Study(c) => study::run(c),
        Command::Pareto(a) => study::pareto(a),
        Command::Map(a) => study::map(a),
        Command::Rainflow(a) => rainflow::run(a),
        Command::CalibrateLife(a) => calibrate::run(a),
        Command::BearingStiffness(a) => bearing_stiffness::run(a),
        Command::ThermalNetwork(a) => thermal_network::run(a),
        Command::FitOring(a) => fit_oring::run(a),
        Command::SfdCoefficients(a) => sfd_coefficients::run(a),
        Command::OringSynthetic(a) => fit_oring::synthetic(a),
        Command::WfsStatic(a) => wfs_static::run(a),
        Command::Serve(a) => serve::run(a),
        Command::Spectrum(a) => spectrum::run(a),
        Command::Hill(a) => hill::run(a),
    }
}

/// Parses a comma-separated list of numbers.
pub fn parse_list(field: &str, text: &str) -> Result<Vec<f64>, UsageError> {
    text.split(',')
        .map(|s| {
            s.trim()
                .parse::<f64>()
                .map_err(|_| UsageError(format!("{field}: '{s}' is not a number (expected e.g. 0,10000,20000)")))
        })
        .collect()
}
