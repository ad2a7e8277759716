//! `catcher fit-oring DATA.csv [--terms N] [--target-error E] --out DIR` and
//! `catcher oring-synthetic --out DIR` (the illustrative data sets).

use std::path::PathBuf;

use anyhow::Context;

use catcher::fit::{OringData, fit_relaxation, fit_relaxation_auto, pole_grid, synthetic_viton};
use catcher::report::write_fit_plot;

use super::UsageError;

#[derive(clap::Args, Debug)]
pub struct Args {
    /// O-ring data: frequency_hz, stiffness_n_per_m, loss_factor (see docs/assumptions.md).
    pub data: PathBuf,
    /// Relaxation terms; default: the fewest meeting --target-error.
    #[arg(long)]
    pub terms: Option<usize>,
    /// Largest relative error of K(iω) the automatic choice accepts.
    #[arg(long, default_value_t = 0.05)]
    pub target_error: f64,
    /// Output directory for model.json and fit.svg/png.
    #[arg(long, default_value = "oring-fit")]
    pub out: PathBuf,
}

pub fn run(a: Args) -> anyhow::Result<()> {
    let data = OringData::read(&a.data).map_err(UsageError)?;
    if !(a.target_error > 0.0) {
        return Err(UsageError(format!("--target-error must be > 0, got {}", a.target_error)).into());
    }
    let (model, report) = match a.terms {
        Some(0) => return Err(UsageError("--terms must be ≥ 1".into()).into()),
        Some(n) => {
            let m = fit_relaxation(&data, &pole_grid(&data, n))?;
            let r = m.report(&data);
            (m, r)
        }
        None => fit_relaxation_auto(&data, a.target_error, 24)?,
    };
    std::fs::create_dir_all(&a.out).with_context(|| format!("cannot create {}", a.out.display()))?;
    let mut json = model.to_json();
    json["terms"] = serde_json::json!(report.terms);
    json["fit"] = serde_json::json!(report);
    json["data"] = serde_json::json!(a.data.display().to_string());
    json["metadata"] = serde_json::Value::Object(
        data.metadata.iter().map(|(k, v)| (k.clone(), serde_json::Value::String(v.clone()))).collect(),
    );
    std::fs::write(a.out.join("model.json"), serde_json::to_string_pretty(&json)? + "\n")?;
    let plots = write_fit_plot(&a.out, &data, &model).map_err(|e| anyhow::anyhow!("{e}"))?;
    println!(
        "{}: {} relaxation terms; max relative error of K(iω) {:.2} %, RMS {:.2} %, max loss-factor error {:.4}",
        a.data.display(),
        report.terms,
        100.0 * report.max_relative_error,
        100.0 * report.rms_relative_error,
        report.max_loss_factor_error
    );
    if a.terms.is_none() && report.max_relative_error > a.target_error {
        eprintln!("warning: no fit with up to 24 terms met the target error {}", a.target_error);
    }
    println!("  wrote {}", a.out.join("model.json").display());
    for p in plots {
        println!("  wrote {}", p.display());
    }
    Ok(())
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
