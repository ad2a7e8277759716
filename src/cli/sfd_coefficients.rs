//! `catcher sfd-coefficients`: the squeeze-film model on a small circular
//! centred orbit, as in Fig. 27's benchmark (Table 3 defaults), with the
//! closed forms beside it: the zone-by-zone solution of eq. (44), the linear
//! bulk-flow model, and for a plain damper the exact land and its short and
//! long limits.

use catcher::model::squeeze_film::layered_annulus::{self, Coefficients};
use catcher::model::squeeze_film::{Cavitation, FluidInertia, ReynoldsSolver, SqueezeFilm};

use super::{UsageError, parse_list};

#[derive(clap::Args, Debug)]
pub struct Args {
    /// Land radial clearance, mm (Table 3: 0.127).
    #[arg(long, default_value_t = 0.127)]
    pub clearance_mm: f64,
    /// Damper diameter, mm.
    #[arg(long, default_value_t = 127.0)]
    pub diameter_mm: f64,
    /// Total length, groove included, mm (Table 3: 25.4 mm of land and a 6.36 mm inlet groove).
    #[arg(long, default_value_t = 31.76)]
    pub length_mm: f64,
    /// Central groove length, mm; 0 for a plain damper.
    #[arg(long, default_value_t = 6.36)]
    pub groove_length_mm: f64,
    /// Effective groove clearance / land clearance; a comma list gives one row each (Fig. 27).
    #[arg(long, default_value = "1,2,5,10,15,20,30,40")]
    pub groove_ratio: String,
    /// Viscosity, Pa·s (Table 3: 2.8–3.1 cP).
    #[arg(long, default_value_t = 2.95e-3)]
    pub viscosity_pa_s: f64,
    /// Density, kg/m³ (ISO VG 2 oil of Delgado's rig).
    #[arg(long, default_value_t = 785.0)]
    pub density_kg_m3: f64,
    /// Orbit radius, µm.
    #[arg(long, default_value_t = 12.0)]
    pub orbit_um: f64,
    /// Whirl frequency, Hz.
    #[arg(long, default_value_t = 50.0)]
    pub frequency_hz: f64,
    /// Cavitation model (the benchmark film is full).
    #[arg(long, default_value = "none", value_parser = ["none", "gumbel"])]
    pub cavitation: String,
    /// Where fluid inertia acts: as eq. (44)'s source (`eq44`), on the flow (`flux`), or `off`.
    #[arg(long, default_value = "eq44", value_parser = ["eq44", "flux", "off"])]
    pub inertia: String,
    /// Film nodes around, axial elements per land and across the groove.
    #[arg(long, default_value = "72,12,4")]
    pub mesh: String,
    #[arg(long)]
    pub json: bool,
}

fn film_of(a: &Args, ratio: f64, mesh: (usize, usize, usize)) -> SqueezeFilm {
    let mut f = SqueezeFilm::centre_grooved(
        0.5e-3 * a.diameter_mm,
        1e-3 * a.clearance_mm,
        1e-3 * a.length_mm,
        1e-3 * a.groove_length_mm,
        ratio,
        a.viscosity_pa_s,
        a.density_kg_m3,
        mesh,
    );
    f.cavitation = if a.cavitation == "gumbel" { Cavitation::Gumbel } else { Cavitation::None };
    f.inertia = match a.inertia.as_str() {
        "off" => FluidInertia::None,
        "flux" => FluidInertia::Flux,
        _ => FluidInertia::Source,
    };
    f
}

fn check(a: &Args) -> Result<(usize, usize, usize), UsageError> {
    for (name, v) in [
        ("--clearance-mm", a.clearance_mm),
        ("--diameter-mm", a.diameter_mm),
        ("--length-mm", a.length_mm),
        ("--viscosity-pa-s", a.viscosity_pa_s),
        ("--density-kg-m3", a.density_kg_m3),
        ("--orbit-um", a.orbit_um),
        ("--frequency-hz", a.frequency_hz),
    ] {
        if !(v.is_finite() && v > 0.0) {
            return Err(UsageError(format!("{name}: must be > 0, got {v}")));
        }
    }
    if !(a.groove_length_mm >= 0.0 && a.groove_length_mm < a.length_mm) {
        return Err(UsageError(format!(
            "--groove-length-mm: must be ≥ 0 and shorter than --length-mm ({}), got {}",
            a.length_mm, a.groove_length_mm
        )));
    }
    if a.orbit_um * 1e-3 >= 0.5 * a.clearance_mm {
        return Err(UsageError(format!("--orbit-um: must be below half the clearance ({} µm) for a small orbit, got {}", 500.0 * a.clearance_mm, a.orbit_um)));
    }
    let m = parse_list("--mesh", &a.mesh)?;
    if m.len() != 3 || m[0] < 12.0 || m[1] < 2.0 || m[2] < 1.0 {
        return Err(UsageError(format!("--mesh: give nodes around (≥ 12), elements per land (≥ 2), elements across the groove (≥ 1), got '{}'", a.mesh)));
    }
    Ok((m[0] as usize, m[1] as usize, m[2] as usize))
}

pub fn run(a: Args) -> anyhow::Result<()> {
    let mesh = check(&a)?;
    let ratios = parse_list("--groove-ratio", &a.groove_ratio)?;
    if let Some(r) = ratios.iter().find(|r| !(r.is_finite() && **r >= 1.0)) {
        return Err(UsageError(format!("--groove-ratio: each ratio must be ≥ 1, got {r}")).into());
    }
    let omega = 2.0 * std::f64::consts::PI * a.frequency_hz;
    let amp = a.orbit_um * 1e-6;
    let mut rows = Vec::new();
    for &ratio in &ratios {
        let film = film_of(&a, ratio, mesh);
        let solver = ReynoldsSolver::new(film.clone());
        // Forward circular orbit at t = 0: e = (A, 0), v = (0, Aω), a = (−Aω², 0).
        let f = solver.force([amp, 0.0], [0.0, amp * omega]);
        let row = serde_json::json!({
            "groove_clearance_ratio": ratio,
            "squeeze_reynolds_land": film.squeeze_reynolds(omega),
            "damping_ns_per_m": -f.damping[1] / (amp * omega),
            "damping_cross_ns_per_m": -f.damping[0] / (amp * omega),
            "added_mass_kg": f.added_mass[0][0],
            "added_mass_cross_kg": f.added_mass[0][1],
            "eq44_closed_form": coefficients(layered_annulus::reynolds_with_inertia(&film)),
            "bulk_flow": coefficients(layered_annulus::bulk_flow(&film, omega)),
        });
        rows.push(row);
    }
    let mut out = serde_json::json!({
        "orbit_um": a.orbit_um, "frequency_hz": a.frequency_hz, "cavitation": a.cavitation, "inertia": a.inertia,
        "mesh": a.mesh, "rows": rows,
    });
    if a.groove_length_mm == 0.0 {
        let (r, l, c) = (0.5e-3 * a.diameter_mm, 1e-3 * a.length_mm, 1e-3 * a.clearance_mm);
        let (mu, rho) = (a.viscosity_pa_s, a.density_kg_m3);
        out["plain_land_exact"] = coefficients(layered_annulus::plain_land(r, l, c, mu, rho));
        out["short_damper"] = coefficients(layered_annulus::short_damper(r, l, c, mu, rho));
        out["long_damper"] = coefficients(layered_annulus::long_damper(r, l, c, mu, rho));
    }
    if a.json {
        println!("{}", serde_json::to_string_pretty(&out)?);
        return Ok(());
    }
    println!(
        "squeeze film on a {} µm circular orbit at {} Hz, cavitation {}, inertia {}, mesh {}",
        a.orbit_um, a.frequency_hz, a.cavitation, a.inertia, a.mesh
    );
    println!("{:>7} {:>8} {:>12} {:>12} {:>10} {:>10} {:>12} {:>10} {:>12} {:>10}", "ratio", "Re_land", "C N·s/m", "C_cross", "M kg", "M_cross", "C eq.44", "M eq.44", "C bulk", "M bulk");
    for r in out["rows"].as_array().unwrap() {
        let g = |k: &str| r[k].as_f64().unwrap();
        println!(
            "{:>7} {:>8.3} {:>12.1} {:>12.1} {:>10.3} {:>10.3} {:>12.1} {:>10.3} {:>12.1} {:>10.3}",
            g("groove_clearance_ratio"),
            g("squeeze_reynolds_land"),
            g("damping_ns_per_m"),
            g("damping_cross_ns_per_m"),
            g("added_mass_kg"),
            g("added_mass_cross_kg"),
            r["eq44_closed_form"]["damping_ns_per_m"].as_f64().unwrap(),
            r["eq44_closed_form"]["added_mass_kg"].as_f64().unwrap(),
            r["bulk_flow"]["damping_ns_per_m"].as_f64().unwrap(),
            r["bulk_flow"]["added_mass_kg"].as_f64().unwrap(),
        );
    }
    for key in ["plain_land_exact", "short_damper", "long_damper"] {
        if let Some(c) = out.get(key) {
            println!("{key}: C = {:.1} N·s/m, M = {:.3} kg", c["damping_ns_per_m"].as_f64().unwrap(), c["added_mass_kg"].as_f64().unwrap());
        }
    }
    Ok(())
}

fn coefficients(c: Coefficients) -> serde_json::Value {
    serde_json::json!({"damping_ns_per_m": c.damping_ns_per_m, "added_mass_kg": c.added_mass_kg})
}
