//! `history.csv`: the decimated time series of a drop, one row per sample.

use std::io::Write;
use std::path::Path;

use crate::case::BuiltCase;
use crate::model::component::Component;
use crate::sim::HistoryRecord;

const RAD_S_TO_RPM: f64 = 60.0 / (2.0 * std::f64::consts::PI);

pub fn write_history_csv(path: &Path, case: &BuiltCase, history: &[HistoryRecord]) -> std::io::Result<()> {
    let mut w = std::io::BufWriter::new(std::fs::File::create(path)?);
    let mut header = vec!["time_s".to_string(), "rotor_speed_rpm".to_string()];
    for b in &case.model.bearings {
        let n = b.name();
        for col in [
            "shaft_y_m", "shaft_z_m", "race_y_m", "race_z_m", "contact_force_n", "penetration_m",
            "whirl_hz", "race_speed_rpm", "slip_m_s", "friction_power_w",
        ] {
            header.push(format!("{n}_{col}"));
        }
    }
    for a in &case.model.ambs {
        header.push(format!("amb{}_deflection_ratio", a.node));
    }
    writeln!(w, "{}", header.join(","))?;
    for r in history {
        let mut row = vec![format!("{:.7e}", r.t), format!("{:.3}", r.rotor_speed * RAD_S_TO_RPM)];
        for (i, c) in r.contact.iter().enumerate() {
            let p = r.shaft_position[i];
            row.extend([
                format!("{:.6e}", p[0]),
                format!("{:.6e}", p[1]),
                format!("{:.6e}", c.race_position[0]),
                format!("{:.6e}", c.race_position[1]),
                format!("{:.6e}", c.normal_force),
                format!("{:.6e}", c.penetration),
                format!("{:.4}", r.whirl_hz[i]),
                format!("{:.3}", c.race_speed * RAD_S_TO_RPM),
                format!("{:.6e}", c.slip_velocity),
                format!("{:.6e}", c.friction_power),
            ]);
        }
        for d in &r.deflection_ratio {
            row.push(format!("{d:.6}"));
        }
        writeln!(w, "{}", row.join(","))?;
    }
    w.flush()
}
