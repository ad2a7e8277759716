//! Centre-grooved squeeze-film damper support (chapter III, Fig. 24): the
//! race (the damper journal) in a squeeze film, in parallel with the
//! centring spring of its squirrel cage.
//!
//! The film's force has a damping part and an inertia part (eqs. 52–53); the
//! inertia part is an added mass M_a(e, v) that the race carries on the left
//! of its equation of motion, `(M_OR + M_a) a = F` (eq. 55). The race meeting
//! the damper bore (|e| ≥ c) is a stiff contact, not a singular film.

use std::sync::Arc;

use crate::model::squeeze_film::{FilmForce, FilmTable, ReynoldsSolver};

use super::{LinearMount, SupportLaw, SupportReaction};

/// How the film is evaluated during a drop.
#[derive(Debug, Clone)]
pub enum FilmSolver {
    /// The finite-element solve at every evaluation (the reference).
    Reference(Arc<ReynoldsSolver>),
    /// The same solve tabulated over the eccentricity ([`FilmTable`]).
    Table(Arc<FilmTable>),
}

impl FilmSolver {
    pub fn force(&self, e: [f64; 2], v: [f64; 2]) -> FilmForce {
        match self {
            FilmSolver::Reference(s) => s.force(e, v),
            FilmSolver::Table(t) => t.force(e, v),
        }
    }
    /// `∂F_damping/∂v` at this instant, N·s/m (the cavitated region held fixed).
    pub fn damping_matrix(&self, e: [f64; 2], v: [f64; 2]) -> [[f64; 2]; 2] {
        match self {
            FilmSolver::Reference(s) => s.damping_matrix(e, v),
            FilmSolver::Table(t) => t.damping_matrix(e, v),
        }
    }
    pub fn name(&self) -> &'static str {
        match self {
            FilmSolver::Reference(_) => "reference",
            FilmSolver::Table(_) => "table",
        }
    }
}

/// A squeeze-film damper on a squirrel cage.
#[derive(Debug, Clone)]
pub struct SqueezeFilmDamper {
    /// Centring spring (squirrel cage) and its structural damping.
    pub cage: LinearMount,
    pub film: FilmSolver,
    /// Land clearance c, m: the race touches the bore at |e| = c.
    pub clearance: f64,
    /// Stiffness of the race against the damper bore once |e| > c, N/m.
    pub bore_contact_stiffness: f64,
}

impl PartialEq for SqueezeFilmDamper {
    fn eq(&self, other: &Self) -> bool {
        self.cage == other.cage && self.clearance == other.clearance && self.film.name() == other.film.name()
    }
}

impl SqueezeFilmDamper {
    /// Penetration of the race into the bore, m (≤ 0 while the film is open).
    fn bore_penetration(&self, u: [f64; 2]) -> f64 {
        u[0].hypot(u[1]) - self.clearance
    }
}

impl SupportLaw for SqueezeFilmDamper {
    fn evaluate(&self, u: [f64; 2], v: [f64; 2], x: &[f64], dx: &mut [f64]) -> SupportReaction {
        let cage = self.cage.evaluate(u, v, x, dx);
        let film = self.film.force(u, v);
        let mut force = [cage.force[0] + film.damping[0], cage.force[1] + film.damping[1]];
        let delta = self.bore_penetration(u);
        if delta > 0.0 {
            let r = u[0].hypot(u[1]);
            force[0] -= self.bore_contact_stiffness * delta * u[0] / r;
            force[1] -= self.bore_contact_stiffness * delta * u[1] / r;
        }
        SupportReaction { force, added_mass: film.added_mass }
    }
    fn damping_jacobian(&self, u: [f64; 2], v: [f64; 2], _x: &[f64]) -> Option<[[f64; 2]; 2]> {
        let mut d = self.film.damping_matrix(u, v);
        d[0][0] -= self.cage.damping;
        d[1][1] -= self.cage.damping;
        Some(d)
    }
    fn potential_energy(&self, u: [f64; 2], x: &[f64]) -> f64 {
        let delta = self.bore_penetration(u).max(0.0);
        self.cage.potential_energy(u, x) + 0.5 * self.bore_contact_stiffness * delta * delta
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::squeeze_film::SqueezeFilm;

    fn damper() -> SqueezeFilmDamper {
        let film = SqueezeFilm::centre_grooved(0.0635, 0.254e-3, 0.0635, 0.0127, 20.0, 3.15e-3, 785.0, (48, 6, 2));
        let solver = ReynoldsSolver::new(film);
        SqueezeFilmDamper {
            cage: LinearMount::isotropic(5e8, 0.0),
            film: FilmSolver::Table(Arc::new(FilmTable::new(&solver, 64))),
            clearance: 0.254e-3,
            bore_contact_stiffness: 1e10,
        }
    }

    /// Up to and through the bore the reaction stays finite, pushes the race
    /// back, and the contact takes over beyond ε = 1.
    #[test]
    fn race_on_the_bore_is_a_finite_contact() {
        let d = damper();
        let mut last = 0.0;
        for eps in [0.5, 0.9, 0.99, 1.0, 1.01, 1.1] {
            let u = [0.0, -eps * 0.254e-3];
            let r = d.evaluate(u, [0.0, -0.1], &[], &mut []);
            assert!(r.force.iter().chain(r.added_mass.iter().flatten()).all(|f| f.is_finite()), "{r:?}");
            assert!(r.force[1] > last, "ε {eps}: {r:?}");
            last = r.force[1];
        }
        let inside = d.evaluate([0.0, -1.01 * 0.254e-3], [0.0, 0.0], &[], &mut []).force[1];
        assert!(inside > 5e8 * 1.01 * 0.254e-3 + 1e10 * 0.009 * 0.254e-3, "{inside}");
    }
}
