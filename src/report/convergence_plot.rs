//! `convergence.svg/png`: the optimiser's progress against evaluations — the
//! best feasible value so far, or the hypervolume for two objectives — one
//! line per series (e.g. per method or seed), every evaluation a marker.

use std::path::{Path, PathBuf};

use plotters::prelude::*;

use super::png::svg_to_png;

type PlotResult = Result<Vec<PathBuf>, Box<dyn std::error::Error>>;

const COLOURS: [RGBColor; 5] = [RGBColor(30, 90, 180), RGBColor(200, 60, 50), RGBColor(30, 140, 40), RGBColor(150, 80, 170), RGBColor(230, 140, 20)];

/// One line: a name and the value after each evaluation (`None` before the first feasible one).
pub struct Series<'a> {
    pub name: &'a str,
    pub values: &'a [Option<f64>],
}

/// Writes `dir/convergence.svg` and `.png`; `log_y` for quantities spanning decades (fatigue life).
pub fn write_convergence_plot(dir: &Path, title: &str, y_label: &str, series: &[Series], log_y: bool) -> PlotResult {
    let path = dir.join("convergence.svg");
    let vals: Vec<f64> = series.iter().flat_map(|s| s.values.iter().flatten().copied()).filter(|v| v.is_finite() && (!log_y || *v > 0.0)).collect();
    if vals.is_empty() {
        return Err("no feasible evaluation to plot yet".into());
    }
    let n = series.iter().map(|s| s.values.len()).max().unwrap_or(1).max(2);
    let (lo, hi) = vals.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |a, v| (a.0.min(*v), a.1.max(*v)));
    let target = path.clone();
    let root = SVGBackend::new(&target, (800, 500)).into_drawing_area();
    root.fill(&WHITE)?;
    let mut builder = ChartBuilder::on(&root);
    builder.caption(title, ("sans-serif", 20)).margin(15).x_label_area_size(45).y_label_area_size(80);
    let x_range = 1.0..n as f64;
    macro_rules! draw {
        ($chart:expr) => {{
            let mut chart = $chart;
            chart.configure_mesh().x_desc("evaluations").y_desc(y_label).draw()?;
            for (i, s) in series.iter().enumerate() {
                let c = COLOURS[i % COLOURS.len()];
                let pts: Vec<(f64, f64)> = s
                    .values
                    .iter()
                    .enumerate()
                    .filter_map(|(k, v)| v.filter(|v| v.is_finite() && (!log_y || *v > 0.0)).map(|v| ((k + 1) as f64, v)))
                    .collect();
                chart.draw_series(LineSeries::new(pts.clone(), c.stroke_width(2)))?.label(s.name).legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 18, y)], c.stroke_width(2))
                });
                chart.draw_series(pts.iter().map(|&p| Circle::new(p, 2, c.filled())))?;
            }
            if series.len() > 1 || !series[0].name.is_empty() {
                chart.configure_series_labels().border_style(BLACK).background_style(WHITE.mix(0.85)).draw()?;
            }
        }};
    }
    if log_y {
        let (a, b) = (lo * 0.8, hi * 1.25);
        draw!(builder.build_cartesian_2d(x_range, (a..b).log_scale())?);
    } else {
        let pad = ((hi - lo) * 0.08).max(1e-9 * hi.abs().max(1.0));
        draw!(builder.build_cartesian_2d(x_range, (lo - pad)..(hi + pad))?);
    }
    root.present()?;
    let png = path.with_extension("png");
    svg_to_png(&path, &png, 1.5)?;
    Ok(vec![path, png])
}
