//! Building a squeeze-film damper support from its case fields (SI inside).

use std::sync::{Arc, Mutex};

use crate::model::squeeze_film::{Cavitation, FilmTable, FluidInertia, ReynoldsSolver, SqueezeFilm};
use crate::model::support::{FilmSolver, LinearMount, SqueezeFilmDamper};
use crate::model::thermal::SupportResistance;

use super::error::CaseError;
use super::ranges::positive;
use super::spec::{CavitationSpec, FilmSolverSpec, FluidInertiaFormSpec, SfdSpec};

const MM: f64 = 1e-3;

/// Eccentricity ratios the film table holds (docs/validation.md, "Squeeze film").
pub const FILM_TABLE_POINTS: usize = 64;

/// A value within physically meaningful bounds (beyond them the film's FE
/// matrices under- or overflow).
fn within(field: String, v: f64, lo: f64, hi: f64, unit: &str) -> Result<f64, CaseError> {
    if v.is_finite() && v >= lo && v <= hi { Ok(v) } else { Err(CaseError::invalid(field, format!("must be in [{lo:e}, {hi:e}] {unit}, got {}", super::ranges::show(v)))) }
}

/// A mesh count: at least `min` to resolve the film, at most `max` to keep a
/// build to seconds and memory to megabytes.
fn mesh_count(field: String, v: usize, min: usize, max: usize, why: &str) -> Result<usize, CaseError> {
    if (min..=max).contains(&v) { Ok(v) } else { Err(CaseError::invalid(field, format!("must be in [{min}, {max}] ({why}), got {v}"))) }
}

/// The film of a damper spec, checked field by field.
pub fn squeeze_film(s: &SfdSpec, f: &dyn Fn(&str) -> String) -> Result<SqueezeFilm, CaseError> {
    let c = within(f("support.film_clearance_mm"), s.film_clearance_mm, 1e-3, 10.0, "mm")? * MM;
    let d = within(f("support.diameter_mm"), s.diameter_mm, 1.0, 1e4, "mm")? * MM;
    let l = within(f("support.length_mm"), s.length_mm, 0.1, 1e4, "mm")? * MM;
    let g = s.groove_length_mm;
    // A groove thinner than a micrometre makes degenerate film elements.
    if !(g.is_finite() && (g == 0.0 || g >= 1e-3) && g < s.length_mm) {
        return Err(CaseError::invalid(
            f("support.groove_length_mm"),
            format!("must be 0 (no groove) or in [1e-3 mm, length_mm = {} mm), got {g}", s.length_mm),
        ));
    }
    if !(s.groove_clearance_ratio.is_finite() && (1.0..=1000.0).contains(&s.groove_clearance_ratio)) {
        return Err(CaseError::invalid(
            f("support.groove_clearance_ratio"),
            format!(
                "must be in [1, 1000] (a groove is deeper than the land; beyond 1000 its film conductance overflows the land's by 1e9), got {}",
                s.groove_clearance_ratio
            ),
        ));
    }
    if c >= 0.05 * d {
        return Err(CaseError::invalid(
            f("support.film_clearance_mm"),
            format!("must be < 5 % of the diameter ({} mm) for a thin film, got {}", 0.05 * s.diameter_mm, s.film_clearance_mm),
        ));
    }
    let n_theta = mesh_count(f("support.mesh_circumferential"), s.mesh_circumferential, 12, 720, "a film needs 12 nodes around to resolve its pressure wave")?;
    let land = mesh_count(f("support.mesh_axial_land"), s.mesh_axial_land, 2, 200, "each land needs 2 elements to carry an axial pressure profile")?;
    let groove = if g > 0.0 {
        mesh_count(f("support.mesh_axial_groove"), s.mesh_axial_groove, 1, 100, "the groove must be resolved by at least one element")?
    } else {
        0
    };
    let mut film = SqueezeFilm::centre_grooved(
        0.5 * d,
        c,
        l,
        g * MM,
        s.groove_clearance_ratio,
        within(f("support.viscosity_pa_s"), s.viscosity_pa_s, 1e-6, 1e3, "Pa·s (gases to heavy oils)")?,
        within(f("support.density_kg_m3"), s.density_kg_m3, 1e-2, 2e4, "kg/m³")?,
        (n_theta, land, groove),
    );
    film.inertia = match (s.fluid_inertia, s.fluid_inertia_form) {
        (false, _) => FluidInertia::None,
        (true, FluidInertiaFormSpec::Flux) => FluidInertia::Flux,
        (true, FluidInertiaFormSpec::Eq44) => FluidInertia::Source,
    };
    film.cavitation = match s.cavitation {
        CavitationSpec::Gumbel => Cavitation::Gumbel,
        CavitationSpec::None => Cavitation::None,
    };
    Ok(film)
}

/// The damper support: the film (tabulated or solved each time) beside the cage.
pub fn squeeze_film_damper(s: &SfdSpec, f: &dyn Fn(&str) -> String) -> Result<SqueezeFilmDamper, CaseError> {
    let film = squeeze_film(s, f)?;
    if !(s.damping_ns_per_m.is_finite() && s.damping_ns_per_m >= 0.0) {
        return Err(CaseError::invalid(f("support.damping_ns_per_m"), format!("must be ≥ 0, got {}", s.damping_ns_per_m)));
    }
    let cage = LinearMount::isotropic(positive(&f("support.k_n_per_m"), s.k_n_per_m)?, s.damping_ns_per_m);
    let bore_contact_stiffness = positive(&f("support.bore_contact_n_per_m"), s.bore_contact_n_per_m)?;
    let clearance = film.clearance;
    let film = match s.film_solver {
        FilmSolverSpec::Table => FilmSolver::Table(shared_table(film)),
        FilmSolverSpec::Reference => FilmSolver::Reference(Arc::new(ReynoldsSolver::new(film))),
    };
    Ok(SqueezeFilmDamper { cage, film, clearance, bore_contact_stiffness })
}

/// The film table of `film`, built once per process for the last few films:
/// a study's runs and a case's two dampers often share one film, and a table
/// costs 64 FE solves (docs/validation.md, "Squeeze film").
fn shared_table(film: SqueezeFilm) -> Arc<FilmTable> {
    const KEEP: usize = 8;
    static TABLES: Mutex<Vec<(SqueezeFilm, Arc<FilmTable>)>> = Mutex::new(Vec::new());
    if let Some((_, t)) = TABLES.lock().unwrap_or_else(|e| e.into_inner()).iter().find(|(k, _)| *k == film) {
        return t.clone();
    }
    let table = Arc::new(FilmTable::new(&ReynoldsSolver::new(film.clone()), FILM_TABLE_POINTS));
    let mut tables = TABLES.lock().unwrap_or_else(|e| e.into_inner());
    if tables.len() >= KEEP {
        tables.remove(0);
    }
    tables.push((film, table.clone()));
    table
}

/// Radial thermal resistance of the film, eq. (56) (lands and groove in parallel), K/W.
pub fn film_thermal_resistance(s: &SfdSpec, f: &dyn Fn(&str) -> String) -> Result<SupportResistance, CaseError> {
    let k = positive(&f("support.oil_conductivity_w_per_m_k"), s.oil_conductivity_w_per_m_k)?;
    Ok(SupportResistance {
        symbol: "R_SFD",
        between: "outer race – housing, through the squeeze film, in series with R_e",
        formula: "eq. (56) with lands and groove in parallel: 1 / Σ_zones 2π k_oil L_z / ln((r + c_z)/r)",
        value_k_per_w: squeeze_film(s, f)?.thermal_resistance(k),
    })
}
