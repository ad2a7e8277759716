//! SVG plots of one drop: orbit at each bearing with the auxiliary-bearing and
//! AMB clearance circles, contact force, whirl frequency, and spin speeds.

use std::path::Path;

use plotters::prelude::*;

use crate::case::BuiltCase;
use crate::life::DamageReport;
use crate::model::component::Component;
use crate::sim::HistoryRecord;

type PlotResult = Result<(), Box<dyn std::error::Error>>;

const PALETTE: [RGBColor; 6] = [
    RGBColor(31, 119, 180),
    RGBColor(214, 39, 40),
    RGBColor(44, 160, 44),
    RGBColor(255, 127, 14),
    RGBColor(148, 103, 189),
    RGBColor(23, 190, 207),
];
const RAD_S_TO_RPM: f64 = 60.0 / (2.0 * std::f64::consts::PI);

/// A named series of (x, y) points.
struct Series {
    name: String,
    points: Vec<(f64, f64)>,
    dots: bool,
}

fn line_chart(path: &Path, title: &str, x_label: &str, y_label: &str, series: &[Series]) -> PlotResult {
    let root = SVGBackend::new(path, (900, 500)).into_drawing_area();
    root.fill(&WHITE)?;
    let all = series.iter().flat_map(|s| s.points.iter());
    let (mut x0, mut x1, mut y0, mut y1) = (f64::INFINITY, f64::NEG_INFINITY, f64::INFINITY, f64::NEG_INFINITY);
    for &(x, y) in all {
        if x.is_finite() && y.is_finite() {
            x0 = x0.min(x);
            x1 = x1.max(x);
            y0 = y0.min(y);
            y1 = y1.max(y);
        }
    }
    if !x0.is_finite() {
        (x0, x1, y0, y1) = (0.0, 1.0, 0.0, 1.0);
    }
    let pad = ((y1 - y0) * 0.05).max(1e-9);
    let mut chart = ChartBuilder::on(&root)
        .caption(title, ("sans-serif", 20))
        .margin(12)
        .x_label_area_size(40)
        .y_label_area_size(70)
        .build_cartesian_2d(x0..x1.max(x0 + 1e-12), (y0 - pad)..(y1 + pad))?;
    chart.configure_mesh().x_desc(x_label).y_desc(y_label).draw()?;
    for (i, s) in series.iter().enumerate() {
        let color = PALETTE[i % PALETTE.len()];
        let pts = s.points.iter().copied().filter(|(x, y)| x.is_finite() && y.is_finite());
        let drawn = if s.dots {
            chart.draw_series(pts.map(|p| Circle::new(p, 1, color.filled())))?
        } else {
            chart.draw_series(LineSeries::new(pts, color.stroke_width(1)))?
        };
        drawn.label(s.name.clone()).legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 18, y)], color));
    }
    chart.configure_series_labels().border_style(BLACK).background_style(WHITE.mix(0.8)).draw()?;
    root.present()?;
    Ok(())
}

fn orbit_chart(path: &Path, title: &str, orbit: &[(f64, f64)], circles: &[(String, f64)]) -> PlotResult {
    let root = SVGBackend::new(path, (620, 600)).into_drawing_area();
    root.fill(&WHITE)?;
    let r_max = circles.iter().map(|c| c.1).fold(0.0, f64::max);
    let r_orbit = orbit.iter().map(|(y, z)| y.hypot(*z)).fold(0.0, f64::max);
    let r = 1.1 * r_max.max(r_orbit).max(1e-9);
    let mut chart = ChartBuilder::on(&root)
        .caption(title, ("sans-serif", 20))
        .margin(12)
        .x_label_area_size(40)
        .y_label_area_size(60)
        .build_cartesian_2d(-r..r, -r..r)?;
    chart.configure_mesh().x_desc("y [µm]").y_desc("z [µm]").draw()?;
    for (i, (name, radius)) in circles.iter().enumerate() {
        let color = if i == 0 { RGBColor(120, 120, 120) } else { RGBColor(214, 39, 40) };
        let ring: Vec<(f64, f64)> = (0..=360)
            .map(|k| {
                let a = (k as f64).to_radians();
                (radius * a.cos(), radius * a.sin())
            })
            .collect();
        chart
            .draw_series(LineSeries::new(ring, color.stroke_width(2)))?
            .label(name.clone())
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 18, y)], color));
    }
    chart
        .draw_series(LineSeries::new(orbit.iter().copied(), PALETTE[0].stroke_width(1)))?
        .label("shaft centre")
        .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 18, y)], PALETTE[0]));
    chart.configure_series_labels().border_style(BLACK).background_style(WHITE.mix(0.8)).draw()?;
    root.present()?;
    Ok(())
}

/// Writes, per bearing with a fatigue model, `segment_stress_<bearing>.svg` (the
/// weakest inner-race segment's shear history, Fig. 21) and
/// `rainflow_<bearing>.svg` (its cycle histogram, Fig. 22).
pub fn write_damage_plots(dir: &Path, case: &BuiltCase, damage: &[Option<DamageReport>]) -> PlotResult {
    for (b, d) in case.model.bearings.iter().zip(damage) {
        let Some(d) = d else { continue };
        let history: Vec<(f64, f64)> = d.worst_segment_history.iter().map(|&(t, v)| (t, v * 1e-6)).collect();
        line_chart(
            &dir.join(format!("segment_stress_{}.svg", b.name())),
            &format!("{}: τ0 on inner-race segment {} of '{}' (lowest life)", case.name, d.worst_segment, b.name()),
            "time [s]",
            "orthogonal shear τ0 [MPa]",
            &[Series { name: format!("segment {}", d.worst_segment), points: history, dots: false }],
        )?;
        // Histogram: counts per 25 MPa range bin.
        let bin = 25e6;
        let mut bins: Vec<(f64, f64)> = Vec::new();
        for c in &d.worst_segment_cycles {
            let centre = ((c.range / bin).floor() + 0.5) * bin * 1e-6;
            match bins.iter_mut().find(|(x, _)| (*x - centre).abs() < 1e-9) {
                Some(e) => e.1 += c.count,
                None => bins.push((centre, c.count)),
            }
        }
        bins.sort_by(|a, b| a.0.total_cmp(&b.0));
        let bars: Vec<(f64, f64)> = bins.iter().flat_map(|&(x, n)| [(x - 10.0, 0.0), (x - 10.0, n), (x + 10.0, n), (x + 10.0, 0.0)]).collect();
        line_chart(
            &dir.join(format!("rainflow_{}.svg", b.name())),
            &format!("{}: rainflow cycles of segment {} of '{}' (life {:.3e} drops)", case.name, d.worst_segment, b.name(), d.fatigue_life_drops),
            "shear stress range [MPa]",
            "cycles",
            &[Series { name: "cycles per 25 MPa bin".into(), points: bars, dots: false }],
        )?;
    }
    Ok(())
}

/// Writes `orbit_<bearing>.svg`, `contact_force.svg`, `whirl_frequency.svg` and `speeds.svg`.
pub fn write_drop_plots(dir: &Path, case: &BuiltCase, history: &[HistoryRecord]) -> PlotResult {
    let model = &case.model;
    let positions = model.rotor.node_positions();
    for (i, b) in model.bearings.iter().enumerate() {
        let orbit: Vec<(f64, f64)> = history.iter().map(|r| (r.shaft_position[i][0] * 1e6, r.shaft_position[i][1] * 1e6)).collect();
        let mut circles = vec![(format!("AB clearance {:.3} mm", b.clearance() * 1e3), b.clearance() * 1e6)];
        if let Some(amb) = model.ambs.iter().min_by(|p, q| {
            (positions[p.node] - positions[b.node()]).abs().total_cmp(&(positions[q.node] - positions[b.node()]).abs())
        }) {
            circles.push((format!("AMB clearance {:.3} mm (node {})", amb.clearance * 1e3, amb.node), amb.clearance * 1e6));
        }
        orbit_chart(&dir.join(format!("orbit_{}.svg", b.name())), &format!("{}: orbit at bearing '{}' (node {})", case.name, b.name(), b.node()), &orbit, &circles)?;
    }
    let per_bearing = |f: &dyn Fn(&HistoryRecord, usize) -> f64, dots: bool| -> Vec<Series> {
        model
            .bearings
            .iter()
            .enumerate()
            .map(|(i, b)| Series { name: b.name().to_string(), points: history.iter().map(|r| (r.t, f(r, i))).collect(), dots })
            .collect()
    };
    line_chart(&dir.join("contact_force.svg"), &format!("{}: normal contact force", case.name), "time [s]", "force [N]", &per_bearing(&|r, i| r.contact[i].normal_force, false))?;
    // Whirl frequency only where the shaft touches the race; elsewhere it is not defined.
    let whirl = per_bearing(
        &|r, i| {
            let c = model.bearings[i].clearance();
            if r.contact[i].penetration > -0.1 * c { r.whirl_hz[i] } else { f64::NAN }
        },
        true,
    );
    line_chart(&dir.join("whirl_frequency.svg"), &format!("{}: whirl frequency in contact (eq. 113; < 0 backward)", case.name), "time [s]", "whirl frequency [Hz]", &whirl)?;
    let mut speeds = vec![Series { name: "rotor".into(), points: history.iter().map(|r| (r.t, r.rotor_speed * RAD_S_TO_RPM)).collect(), dots: false }];
    for (i, b) in model.bearings.iter().enumerate() {
        speeds.push(Series {
            name: format!("race '{}'", b.name()),
            points: history.iter().map(|r| (r.t, r.contact[i].race_speed * RAD_S_TO_RPM)).collect(),
            dots: false,
        });
    }
    for (i, b) in model.bearings.iter().enumerate() {
        if history.first().is_none_or(|r| r.contact[i].temperature_rises.is_none()) {
            continue;
        }
        let series: Vec<Series> = crate::model::thermal::NODE_NAMES
            .iter()
            .enumerate()
            .map(|(k, name)| Series {
                name: name.replace('_', " "),
                points: history.iter().map(|r| (r.t, r.contact[i].temperature_rises.map_or(f64::NAN, |t| t[k]))).collect(),
                dots: false,
            })
            .collect();
        line_chart(
            &dir.join(format!("temperatures_{}.svg", b.name())),
            &format!("{}: temperature rise of bearing '{}' above ambient (Fig. 19)", case.name, b.name()),
            "time [s]",
            "temperature rise [K]",
            &series,
        )?;
    }
    line_chart(&dir.join("speeds.svg"), &format!("{}: rotor and race spin speed", case.name), "time [s]", "speed [rpm]", &speeds)?;
    Ok(())
}
