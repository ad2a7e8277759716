//! Building a squeeze-film damper support from its case fields (SI inside).

use std::sync::Arc;

use crate::model::squeeze_film::{Cavitation, FilmTable, FluidInertia, ReynoldsSolver, SqueezeFilm};
use crate::model::support::{FilmSolver, LinearMount, SqueezeFilmDamper};

use super::error::CaseError;
use super::spec::{CavitationSpec, FilmSolverSpec, FluidInertiaFormSpec, SfdSpec};

const MM: f64 = 1e-3;

/// Eccentricity ratios the film table holds (docs/validation.md, "Squeeze film").
pub const FILM_TABLE_POINTS: usize = 64;

fn positive(field: String, v: f64) -> Result<f64, CaseError> {
    if v.is_finite() && v > 0.0 { Ok(v) } else { Err(CaseError::invalid(field, format!("must be > 0, got {v}"))) }
}

fn at_least(field: String, v: usize, min: usize, why: &str) -> Result<usize, CaseError> {
    if v >= min { Ok(v) } else { Err(CaseError::invalid(field, format!("must be ≥ {min} ({why}), got {v}"))) }
}

/// The film of a damper spec, checked field by field.
pub fn squeeze_film(s: &SfdSpec, f: &dyn Fn(&str) -> String) -> Result<SqueezeFilm, CaseError> {
    let c = positive(f("support.film_clearance_mm"), s.film_clearance_mm)? * MM;
    let d = positive(f("support.diameter_mm"), s.diameter_mm)? * MM;
    let l = positive(f("support.length_mm"), s.length_mm)? * MM;
    let g = s.groove_length_mm;
    if !(g.is_finite() && g >= 0.0 && g < s.length_mm) {
        return Err(CaseError::invalid(
            f("support.groove_length_mm"),
            format!("must be ≥ 0 and shorter than the damper (length_mm = {}), got {g}", s.length_mm),
        ));
    }
    if !(s.groove_clearance_ratio.is_finite() && s.groove_clearance_ratio >= 1.0) {
        return Err(CaseError::invalid(
            f("support.groove_clearance_ratio"),
            format!("must be ≥ 1 (a groove is deeper than the land), got {}", s.groove_clearance_ratio),
        ));
    }
    if c >= 0.05 * d {
        return Err(CaseError::invalid(
            f("support.film_clearance_mm"),
            format!("must be < 5 % of the diameter ({} mm) for a thin film, got {}", 0.05 * s.diameter_mm, s.film_clearance_mm),
        ));
    }
    let n_theta = at_least(f("support.mesh_circumferential"), s.mesh_circumferential, 12, "a film needs 12 nodes around to resolve its pressure wave")?;
    let land = at_least(f("support.mesh_axial_land"), s.mesh_axial_land, 2, "each land needs 2 elements to carry an axial pressure profile")?;
    let groove = if g > 0.0 {
        at_least(f("support.mesh_axial_groove"), s.mesh_axial_groove, 1, "the groove must be resolved by at least one element")?
    } else {
        0
    };
    let mut film = SqueezeFilm::centre_grooved(
        0.5 * d,
        c,
        l,
        g * MM,
        s.groove_clearance_ratio,
        positive(f("support.viscosity_pa_s"), s.viscosity_pa_s)?,
        positive(f("support.density_kg_m3"), s.density_kg_m3)?,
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
    let clearance = film.clearance;
    let solver = ReynoldsSolver::new(film);
    let film = match s.film_solver {
        FilmSolverSpec::Table => FilmSolver::Table(Arc::new(FilmTable::new(&solver, FILM_TABLE_POINTS))),
        FilmSolverSpec::Reference => FilmSolver::Reference(Arc::new(solver)),
    };
    if !(s.damping_ns_per_m.is_finite() && s.damping_ns_per_m >= 0.0) {
        return Err(CaseError::invalid(f("support.damping_ns_per_m"), format!("must be ≥ 0, got {}", s.damping_ns_per_m)));
    }
    Ok(SqueezeFilmDamper {
        cage: LinearMount { stiffness: positive(f("support.k_n_per_m"), s.k_n_per_m)?, damping: s.damping_ns_per_m },
        film,
        clearance,
        bore_contact_stiffness: positive(f("support.bore_contact_n_per_m"), s.bore_contact_n_per_m)?,
    })
}

/// Radial thermal resistance of the film, eq. (56) (lands and groove in parallel), K/W.
pub fn film_thermal_resistance(s: &SfdSpec, f: &dyn Fn(&str) -> String) -> Result<f64, CaseError> {
    let k = positive(f("support.oil_conductivity_w_per_m_k"), s.oil_conductivity_w_per_m_k)?;
    Ok(squeeze_film(s, f)?.thermal_resistance(k))
}
