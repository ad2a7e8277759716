//! The recorded history of a drop as a CSV table (one row per sample), used by
//! `history.csv` and by the study store's decimated histories.

use crate::model::component::Component;

use super::drop_run::HistoryRecord;
use super::drop_system::DropModel;

const RAD_S_TO_RPM: f64 = 60.0 / (2.0 * std::f64::consts::PI);

/// CSV text of every `stride`-th sample (`stride` ≥ 1), with a header row.
pub fn history_table(model: &DropModel, history: &[HistoryRecord], stride: usize) -> String {
    let mut header = vec!["time_s".to_string(), "rotor_speed_rpm".to_string()];
    for b in &model.bearings {
        let n = b.name();
        for col in [
            "shaft_y_m", "shaft_z_m", "race_y_m", "race_z_m", "contact_force_n", "penetration_m",
            "whirl_hz", "race_speed_rpm", "slip_m_s", "friction_power_w",
        ] {
            header.push(format!("{n}_{col}"));
        }
    }
    for a in &model.ambs {
        header.push(format!("amb{}_deflection_ratio", a.node));
    }
    let mut out = header.join(",");
    out.push('\n');
    for r in history.iter().step_by(stride.max(1)) {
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
        out.push_str(&row.join(","));
        out.push('\n');
    }
    out
}
