//! Plots of a study: the green-region map (Fig. 62), field maps of single
//! metrics, and the Pareto plot. Each as SVG and PNG.

use std::path::Path;

use plotters::prelude::*;

use crate::study::map::MapGrid;
use crate::study::metrics::Metric;
use crate::study::pareto::ParetoEntry;

use super::png::{PlotResult, save_both};


const GREEN: RGBColor = RGBColor(120, 200, 120);
const RED: RGBColor = RGBColor(240, 170, 160);
const GREY: RGBColor = RGBColor(220, 220, 220);

fn short(v: f64) -> String {
    if v == 0.0 {
        "0".into()
    } else if v.abs() >= 1e4 || v.abs() < 1e-2 {
        format!("{v:.2e}")
    } else {
        let digits = (3 - v.abs().log10().floor() as i32).clamp(0, 4) as usize;
        let s = format!("{v:.digits$}");
        if s.contains('.') { s.trim_end_matches('0').trim_end_matches('.').to_string() } else { s }
    }
}

/// Short label of a metric for cell text.
fn label(m: Metric) -> &'static str {
    match m {
        Metric::LifeDrops => "life",
        Metric::LifeDropsCalibrated => "life (calibrated)",
        Metric::WhirlMeanContactForceN => "whirl mean force",
        Metric::PeakContactForceN => "F [N]",
        Metric::MaxDeflectionRatio => "DR",
        Metric::MaxPenetrationM => "pen [m]",
        Metric::BackwardWhirlDurationS => "BW [s]",
        Metric::MinWhirlFrequencyHz => "whirl [Hz]",
        Metric::MaxTemperatureRiseK => "dT [K]",
        Metric::MaxExcursionM => "excursion [m]",
        Metric::MaxVonMisesPa => "von Mises [Pa]",
    }
}

/// Blue → yellow colour scale on t ∈ [0, 1].
fn scale_color(t: f64) -> RGBColor {
    let t = t.clamp(0.0, 1.0);
    let lerp = |a: f64, b: f64| (a + (b - a) * t) as u8;
    RGBColor(lerp(40.0, 250.0), lerp(60.0, 220.0), lerp(150.0, 60.0))
}

/// Draws a cell grid; `fill` gives each cell's colour and text lines.
fn grid_chart(
    path: &Path,
    title: &str,
    grid: &MapGrid,
    fill: &dyn Fn(usize) -> Option<(RGBColor, Vec<String>, bool)>,
) -> Result<(), Box<dyn std::error::Error>> {
    let (nx, ny) = (grid.x_values.len(), grid.y_values.len());
    let root = SVGBackend::new(path, (160 + 150 * nx as u32, 140 + 80 * ny as u32)).into_drawing_area();
    root.fill(&WHITE)?;
    let mut chart = ChartBuilder::on(&root)
        .caption(title, ("sans-serif", 14))
        .margin(15)
        .x_label_area_size(45)
        .y_label_area_size(90)
        .build_cartesian_2d(0.0..nx as f64, 0.0..ny as f64)?;
    // Tick labels: the values, or a categorical axis's choices.
    let label = |values: &[f64], labels: &[String]| -> Vec<String> {
        values.iter().map(|&v| if labels.is_empty() { short(v) } else { labels.get(v as usize).cloned().unwrap_or_default() }).collect()
    };
    let xs = label(&grid.x_values, &grid.x_labels);
    let ys = label(&grid.y_values, &grid.y_labels);
    chart
        .configure_mesh()
        .disable_mesh()
        .x_labels(nx * 2 + 1)
        .y_labels(ny * 2 + 1)
        .x_label_formatter(&|v| {
            let i = (*v - 0.5).round();
            if (v - 0.5 - i).abs() < 1e-6 && i >= 0.0 && (i as usize) < xs.len() { xs[i as usize].clone() } else { String::new() }
        })
        .y_label_formatter(&|v| {
            let i = (*v - 0.5).round();
            if (v - 0.5 - i).abs() < 1e-6 && i >= 0.0 && (i as usize) < ys.len() { ys[i as usize].clone() } else { String::new() }
        })
        .x_desc(grid.x_param.as_str())
        .y_desc(grid.y_param.as_str())
        .draw()?;
    for iy in 0..ny {
        for ix in 0..nx {
            let k = iy * nx + ix;
            let (x0, y0) = (ix as f64, iy as f64);
            let Some((color, lines, infeasible)) = fill(k) else {
                chart.draw_series([Rectangle::new([(x0, y0), (x0 + 1.0, y0 + 1.0)], GREY.filled())])?;
                continue;
            };
            chart.draw_series([Rectangle::new([(x0 + 0.02, y0 + 0.02), (x0 + 0.98, y0 + 0.98)], color.filled())])?;
            if infeasible {
                let cross = BLACK.mix(0.35).stroke_width(1);
                chart.draw_series([PathElement::new(vec![(x0 + 0.08, y0 + 0.08), (x0 + 0.92, y0 + 0.92)], cross)])?;
                chart.draw_series([PathElement::new(vec![(x0 + 0.08, y0 + 0.92), (x0 + 0.92, y0 + 0.08)], cross)])?;
            }
            for (j, line) in lines.iter().enumerate() {
                let yy = y0 + 0.62 - 0.22 * j as f64;
                chart.draw_series([Text::new(line.clone(), (x0 + 0.08, yy), ("sans-serif", 13).into_font().color(&BLACK))])?;
            }
        }
    }
    root.present()?;
    Ok(())
}

/// `map.svg/png` (green region) plus `field_<metric>.svg/png` for each field.
pub fn write_map_plots(dir: &Path, grid: &MapGrid, fields: &[Metric]) -> PlotResult {
    let mut written = Vec::new();
    let green = dir.join("map.svg");
    let title = format!("{}: green = meets every constraint, × = violates one", grid.study);
    grid_chart(&green, &title, grid, &|k| {
        grid.cells[k].as_ref().map(|c| {
            let lines = fields.iter().map(|&f| format!("{} {}", label(f), c.metrics.get(f).map_or("–".into(), short))).collect();
            (if c.feasible { GREEN } else { RED }, lines, !c.feasible)
        })
    })?;
    written.extend(save_both(&green)?);
    for &f in fields {
        let vals: Vec<f64> = grid.cells.iter().flatten().filter_map(|c| c.metrics.get(f)).collect();
        if vals.is_empty() {
            continue;
        }
        let log = f.is_life() && vals.iter().all(|v| *v > 0.0);
        let tr = |v: f64| if log { v.log10() } else { v };
        let (lo, hi) = vals.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| (a.min(tr(v)), b.max(tr(v))));
        let path = dir.join(format!("field_{}.svg", f.column()));
        grid_chart(&path, &format!("{}: {}{} (× = violates a constraint)", grid.study, f.column(), if log { ", log scale" } else { "" }), grid, &|k| {
            grid.cells[k].as_ref().map(|c| {
                let v = c.metrics.get(f);
                let color = v.map_or(GREY, |v| scale_color(if hi > lo { (tr(v) - lo) / (hi - lo) } else { 0.5 }));
                (color, vec![v.map_or("–".into(), short)], !c.feasible)
            })
        })?;
        written.extend(save_both(&path)?);
    }
    Ok(written)
}

/// `pareto.svg/png`: every design in (x, y), feasible and infeasible marked,
/// the front joined. Fatigue life is drawn on a log axis: it spans 1 to 1e5
/// drops, and on a linear one every short-lived design sits on zero.
pub fn write_pareto_plot(dir: &Path, study: &str, entries: &[ParetoEntry], x: Metric, y: Metric) -> PlotResult {
    let path = dir.join("pareto.svg");
    let log_x = x.is_life() && entries.iter().filter_map(|e| e.x).all(|v| v > 0.0);
    let log_y = y.is_life() && entries.iter().filter_map(|e| e.y).all(|v| v > 0.0);
    let place = |e: &ParetoEntry| -> Option<(f64, f64)> {
        let (vx, vy) = (e.x?, e.y?);
        Some((if log_x { vx.log10() } else { vx }, if log_y { vy.log10() } else { vy }))
    };
    let pts: Vec<(f64, f64)> = entries.iter().filter_map(place).collect();
    if pts.is_empty() {
        return Err(format!("no design of '{study}' has both {} and {}", x.column(), y.column()).into());
    }
    let (mut x0, mut x1, mut y0, mut y1) = pts.iter().fold((f64::INFINITY, f64::NEG_INFINITY, f64::INFINITY, f64::NEG_INFINITY), |a, p| {
        (a.0.min(p.0), a.1.max(p.0), a.2.min(p.1), a.3.max(p.1))
    });
    let px = ((x1 - x0) * 0.08).max(if log_x { 0.5 } else { 1e-9 * x1.abs().max(1.0) });
    let py = ((y1 - y0) * 0.08).max(if log_y { 0.5 } else { 1e-9 * y1.abs().max(1.0) });
    (x0, x1, y0, y1) = (x0 - px, x1 + px, y0 - py, y1 + py);
    let root = SVGBackend::new(&path, (800, 600)).into_drawing_area();
    root.fill(&WHITE)?;
    let mut chart = ChartBuilder::on(&root)
        .caption(format!("{study}: Pareto front"), ("sans-serif", 20))
        .margin(15)
        .x_label_area_size(45)
        .y_label_area_size(80)
        .build_cartesian_2d(x0..x1, y0..y1)?;
    let decade = |v: &f64| short(10f64.powf(*v));
    let x_desc = if log_x { format!("{} (log scale)", x.column()) } else { x.column().to_string() };
    let y_desc = if log_y { format!("{} (log scale)", y.column()) } else { y.column().to_string() };
    let mut mesh = chart.configure_mesh();
    mesh.x_desc(x_desc).y_desc(y_desc);
    if log_x {
        mesh.x_label_formatter(&decade);
    }
    if log_y {
        mesh.y_label_formatter(&decade);
    }
    mesh.draw()?;
    let infeasible: Vec<(f64, f64)> = entries.iter().filter(|e| e.rank.is_none()).filter_map(place).collect();
    let dominated: Vec<(f64, f64)> = entries.iter().filter(|e| e.rank.is_some_and(|r| r > 0)).filter_map(place).collect();
    let mut front: Vec<(f64, f64)> = entries.iter().filter(|e| e.on_front).filter_map(place).collect();
    front.sort_by(|a, b| a.0.total_cmp(&b.0));
    chart
        .draw_series(infeasible.iter().map(|&p| Cross::new(p, 5, RGBColor(200, 60, 50).stroke_width(2))))?
        .label("infeasible")
        .legend(|(x, y)| Cross::new((x + 8, y), 5, RGBColor(200, 60, 50).stroke_width(2)));
    chart
        .draw_series(dominated.iter().map(|&p| Circle::new(p, 4, RGBColor(120, 120, 120).filled())))?
        .label("feasible, dominated")
        .legend(|(x, y)| Circle::new((x + 8, y), 4, RGBColor(120, 120, 120).filled()));
    chart.draw_series(LineSeries::new(front.clone(), GREEN.stroke_width(2)))?;
    chart
        .draw_series(front.iter().map(|&p| Circle::new(p, 6, RGBColor(30, 140, 40).filled())))?
        .label("Pareto front")
        .legend(|(x, y)| Circle::new((x + 8, y), 6, RGBColor(30, 140, 40).filled()));
    // A categorical design variable (the damper type): a coloured ring per choice.
    let categorical = entries.iter().flat_map(|e| &e.design.parameters.0).find(|(p, v)| p != crate::study::expand::FIDELITY_KEY && v.as_choice().is_some()).map(|(p, _)| p.clone());
    if let Some(path) = categorical {
        let mut choices: Vec<String> = entries.iter().filter_map(|e| e.design.parameters.choice(&path).map(str::to_string)).collect();
        choices.dedup();
        choices.sort();
        choices.dedup();
        for (k, c) in choices.iter().enumerate() {
            let color = Palette99::pick(k).to_rgba();
            let at: Vec<(f64, f64)> = entries.iter().filter(|e| e.design.parameters.choice(&path) == Some(c.as_str())).filter_map(place).collect();
            chart
                .draw_series(at.iter().map(|&p| Circle::new(p, 9, color.stroke_width(2))))?
                .label(format!("{path} = {c}"))
                .legend(move |(x, y)| Circle::new((x + 8, y), 6, color.stroke_width(2)));
        }
    }
    chart.configure_series_labels().border_style(BLACK).background_style(WHITE.mix(0.85)).draw()?;
    root.present()?;
    save_both(&path)
}

/// `fit.svg/png`: storage stiffness and loss factor vs frequency, data and fit.
pub fn write_fit_plot(dir: &Path, data: &crate::fit::OringData, model: &crate::fit::RelaxationModel) -> PlotResult {
    let path = dir.join("fit.svg");
    let (f0, f1) = (data.points[0].frequency_hz / 2.0, data.points.last().unwrap().frequency_hz * 2.0);
    let curve: Vec<(f64, f64, f64)> = (0..200)
        .map(|i| {
            let f = f0 * (f1 / f0).powf(i as f64 / 199.0);
            let (re, im) = model.stiffness(2.0 * std::f64::consts::PI * f);
            (f, re, im / re)
        })
        .collect();
    let root = SVGBackend::new(&path, (900, 700)).into_drawing_area();
    root.fill(&WHITE)?;
    let (upper, lower) = root.split_vertically(350);
    let title = format!("O-ring fit: {} relaxation terms", model.rates.len());
    let kmax = data.points.iter().map(|p| p.stiffness).chain(curve.iter().map(|c| c.1)).fold(0.0, f64::max) * 1.1;
    let kmin = data.points.iter().map(|p| p.stiffness).chain(curve.iter().map(|c| c.1)).fold(f64::INFINITY, f64::min) * 0.9;
    let mut top = ChartBuilder::on(&upper)
        .caption(title, ("sans-serif", 18))
        .margin(10)
        .x_label_area_size(35)
        .y_label_area_size(80)
        .build_cartesian_2d((f0..f1).log_scale(), (kmin..kmax).log_scale())?;
    top.configure_mesh().x_desc("frequency [Hz]").y_desc("storage stiffness K_s [N/m]").draw()?;
    top.draw_series(LineSeries::new(curve.iter().map(|c| (c.0, c.1)), RGBColor(31, 119, 180).stroke_width(2)))?
        .label("fit")
        .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 18, y)], RGBColor(31, 119, 180)));
    top.draw_series(data.points.iter().map(|p| Circle::new((p.frequency_hz, p.stiffness), 3, RGBColor(214, 39, 40).filled())))?
        .label("data")
        .legend(|(x, y)| Circle::new((x + 8, y), 3, RGBColor(214, 39, 40).filled()));
    top.configure_series_labels().border_style(BLACK).background_style(WHITE.mix(0.85)).draw()?;
    let gmax = data.points.iter().map(|p| p.loss_factor).chain(curve.iter().map(|c| c.2)).fold(0.0, f64::max) * 1.15;
    let mut bottom = ChartBuilder::on(&lower)
        .margin(10)
        .x_label_area_size(35)
        .y_label_area_size(80)
        .build_cartesian_2d((f0..f1).log_scale(), 0.0..gmax)?;
    bottom.configure_mesh().x_desc("frequency [Hz]").y_desc("loss factor γ").draw()?;
    bottom.draw_series(LineSeries::new(curve.iter().map(|c| (c.0, c.2)), RGBColor(31, 119, 180).stroke_width(2)))?;
    bottom.draw_series(data.points.iter().map(|p| Circle::new((p.frequency_hz, p.loss_factor), 3, RGBColor(214, 39, 40).filled())))?;
    root.present()?;
    save_both(&path)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::study::aggregate::DesignResult;
    use crate::study::expand::Assignment;
    use crate::study::metrics::MetricValues;

    fn entry(i: i64, life: f64, force: f64) -> ParetoEntry {
        let metrics = MetricValues(vec![(Metric::LifeDrops, Some(life)), (Metric::PeakContactForceN, Some(force))]);
        let design = DesignResult { design_index: i, parameters: Assignment(vec![]), metrics, complete: true, failed_runs: 0, violations: vec![], feasible: true };
        ParetoEntry { design, x: Some(life), y: Some(force), rank: Some(0), on_front: true }
    }

    /// Lives of 1, 100 and 1e4 drops lie equally spaced on the plot: a log
    /// axis (on a linear one the first two would sit together at zero).
    #[test]
    fn the_pareto_plot_puts_life_on_a_log_axis() {
        let dir = tempfile::tempdir().unwrap();
        let entries = [entry(0, 1.0, 1000.0), entry(1, 100.0, 2000.0), entry(2, 1e4, 3000.0)];
        write_pareto_plot(dir.path(), "t", &entries, Metric::LifeDrops, Metric::PeakContactForceN).unwrap();
        let svg = std::fs::read_to_string(dir.path().join("pareto.svg")).unwrap();
        assert!(svg.contains("life_drops (log scale)"));
        // The front's three markers, in drawing order (the legend's comes after).
        let mut cx: Vec<f64> = svg
            .split("<circle")
            .skip(1)
            .filter(|c| c.contains("r=\"6\""))
            .filter_map(|c| c.split("cx=\"").nth(1)?.split('"').next()?.parse().ok())
            .take(3)
            .collect();
        cx.sort_by(f64::total_cmp);
        let (a, b) = (cx[1] - cx[0], cx[2] - cx[1]);
        assert!((a - b).abs() < 0.02 * b, "spacings {a} and {b} of 1, 100, 1e4 drops");
    }
}
