//! `catcher fit-oring DATA.csv... [--squeeze-ratio-percent Q] [--terms N] [--target-error E] --out DIR` and
//! `catcher oring-synthetic --out DIR` (the illustrative data sets).

use std::path::PathBuf;

use anyhow::Context;

use catcher::fit::{FitReport, OringData, fit_relaxation_auto, fit_relaxation_pruned, model_at_squeeze, pole_grid, synthetic_viton};
use catcher::report::write_fit_plot;

use super::UsageError;

#[derive(clap::Args, Debug)]
pub struct Args {
    /// O-ring data: frequency_hz, stiffness_n_per_m, loss_factor (see docs/assumptions.md).
    /// Several files (one per squeeze ratio) with --squeeze-ratio-percent: the
    /// model interpolated at that ratio, as an O-ring case would use it.
    #[arg(required = true, num_args = 1..)]
    pub data: Vec<PathBuf>,
    /// Pole-grid size; default: the smallest meeting --target-error.
    #[arg(long)]
    pub terms: Option<usize>,
    /// Largest relative error of K(iω) the automatic choice accepts.
    #[arg(long, default_value_t = 0.05)]
    pub target_error: f64,
    /// Squeeze ratio, %, to interpolate the data sets at (needs their
    /// `# squeeze_ratio_percent:` lines).
    #[arg(long)]
    pub squeeze_ratio_percent: Option<f64>,
    /// Output directory for model.json and fit.svg/png.
    #[arg(long, default_value = "oring-fit")]
    pub out: PathBuf,
}

pub fn run(a: Args) -> anyhow::Result<()> {
    let sets = a.data.iter().map(|p| OringData::read(p)).collect::<Result<Vec<_>, _>>().map_err(UsageError)?;
    for w in sets.iter().flat_map(|s| &s.warnings) {
        eprintln!("warning: {w}");
    }
    if !(a.target_error > 0.0) {
        return Err(UsageError(format!("--target-error must be > 0, got {}", a.target_error)).into());
    }
    if let Some(n) = a.terms.filter(|n| !(1..=MAX_GRID).contains(n)) {
        return Err(UsageError(format!("--terms must be in [1, {MAX_GRID}], got {n}")).into());
    }
    std::fs::create_dir_all(&a.out).with_context(|| format!("cannot create {}", a.out.display()))?;
    match a.squeeze_ratio_percent {
        Some(q) => interpolated(&a, &sets, q),
        None if sets.len() > 1 => Err(UsageError(format!(
            "{} data files given: add --squeeze-ratio-percent to interpolate them, or fit one file at a time",
            sets.len()
        ))
        .into()),
        None => single(&a, &sets[0]),
    }
}

fn single(a: &Args, data: &OringData) -> anyhow::Result<()> {
    let (model, report, failures) = match a.terms {
        Some(n) => {
            let (m, pruned) = fit_relaxation_pruned(data, &pole_grid(data, n))?;
            let r = FitReport { pruned_terms: pruned, ..m.report(data) };
            (m, r, Vec::new())
        }
        None => {
            let f = fit_relaxation_auto(data, a.target_error, MAX_GRID)?;
            (f.model, f.report, f.solver_failures)
        }
    };
    for (n, e) in &failures {
        eprintln!("warning: the fit on {n} poles failed ({e}); the best of the other grid sizes is kept");
    }
    let mut json = model.to_json();
    json["terms"] = serde_json::json!(report.terms);
    json["fit"] = serde_json::json!(report);
    json["data"] = serde_json::json!(a.data[0].display().to_string());
    json["metadata"] = metadata_json(&data.metadata);
    write_model(&a.out, &json)?;
    let plots = write_fit_plot(&a.out, data, &model).map_err(|e| anyhow::anyhow!("{e}"))?;
    println!(
        "{}: {} relaxation terms ({} negligible dropped); max relative error of K(iω) {:.2} %, RMS {:.2} %, max loss-factor error {:.4}",
        a.data[0].display(),
        report.terms,
        report.pruned_terms,
        100.0 * report.max_relative_error,
        100.0 * report.rms_relative_error,
        report.max_loss_factor_error
    );
    if a.terms.is_none() && report.max_relative_error > a.target_error {
        eprintln!("warning: no fit with up to {MAX_GRID} poles met the target error {}", a.target_error);
    }
    print_written(&a.out, &plots);
    Ok(())
}

fn interpolated(a: &Args, sets: &[OringData], q: f64) -> anyhow::Result<()> {
    let at = model_at_squeeze(sets, q, a.terms, a.target_error).map_err(|m| UsageError(format!("--squeeze-ratio-percent: {m}")))?;
    let mut json = at.model.to_json();
    json["terms"] = serde_json::json!(at.terms);
    json["interpolation"] = serde_json::json!(at);
    json["data"] = serde_json::json!(a.data.iter().map(|p| p.display().to_string()).collect::<Vec<_>>());
    // The squeeze ratio a case using this model.json is checked against.
    let mut meta = vec![("squeeze_ratio_percent".to_string(), format!("{q}"))];
    meta.extend(sets[0].metadata.iter().filter(|(k, _)| k != "squeeze_ratio_percent" && k != "law").cloned());
    json["metadata"] = metadata_json(&meta);
    write_model(&a.out, &json)?;
    println!("{}", at.summary());
    println!("  {:>10} {:>12} {:>12} {:>22}", "squeeze %", "max error %", "RMS error %", "leave-one-out max %");
    for s in &at.sets {
        let loo = s.leave_one_out_max_relative_error.map_or("—".to_string(), |e| format!("{:.2}", 100.0 * e));
        println!("  {:>10} {:>12.2} {:>12.2} {:>22}", s.squeeze_ratio_percent, 100.0 * s.max_relative_error, 100.0 * s.rms_relative_error, loo);
    }
    print_written(&a.out, &[]);
    Ok(())
}

/// Largest pole grid.
const MAX_GRID: usize = catcher::fit::MAX_POLE_GRID;

fn metadata_json(meta: &[(String, String)]) -> serde_json::Value {
    serde_json::Value::Object(meta.iter().map(|(k, v)| (k.clone(), serde_json::Value::String(v.clone()))).collect())
}

fn write_model(out: &std::path::Path, json: &serde_json::Value) -> anyhow::Result<()> {
    std::fs::write(out.join("model.json"), serde_json::to_string_pretty(json)? + "\n")?;
    Ok(())
}

fn print_written(out: &std::path::Path, plots: &[PathBuf]) {
    println!("  wrote {}", out.join("model.json").display());
    for p in plots {
        println!("  wrote {}", p.display());
    }
}

#[derive(clap::Args, Debug)]
pub struct SyntheticArgs {
    /// Output directory.
    #[arg(long, default_value = "data/oring")]
    pub out: PathBuf,
}

pub fn synthetic(a: SyntheticArgs) -> anyhow::Result<()> {
    std::fs::create_dir_all(&a.out)?;
    for (k, s) in [5.0, 10.0, 20.0, 30.0].iter().enumerate() {
        let path = a.out.join(format!("synthetic-viton70-squeeze{:02}.csv", *s as u32));
        std::fs::write(&path, synthetic_viton(*s, 1 + k as u64).to_csv())?;
        println!("wrote {}", path.display());
    }
    Ok(())
}
