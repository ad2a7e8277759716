//! Closed forms of the centred film under a small journal motion, zone by
//! zone: the reference the finite elements are checked against, and the
//! linear bulk-flow model of Delgado & San Andrés [7] that the dissertation
//! benchmarks against (Fig. 27).
//!
//! At the centred position each zone has a uniform thickness c_k. A journal
//! motion e_y(t) makes `∂h/∂t = −ė_y cos θ`, so the pressure is `P(z) cos θ`
//! with, in each zone, `G_k (P'' − P/R²) = s_k`: a constant-coefficient ODE
//! solved exactly, `P = A_k cosh(z/R) + B_k sinh(z/R) − s_k R²/G_k`, with
//! P = 0 at both open ends and P and the axial flow `G_k P'` continuous
//! between zones. The force is `F_y = −π R ∫ P dz`.
//!
//! - **Eq. (44)** (the model as written): `G_k = c_k³/(12μ)`; a unit velocity
//!   drives `s_k = −1`, a unit acceleration `s_k = −ρc_k²/(12μ)`: damping C
//!   and added mass M follow separately and do not depend on frequency.
//! - **Linear bulk flow** (San Andrés & Delgado; Delgado [7], their eq. for
//!   the first-order flow fields): fluid inertia acts on the mean flow,
//!   `−∂p/∂z = 12μ/c² W + ρ ∂W/∂t`, so for motion at frequency ω each zone
//!   conducts with `G_k = c_k³/(12μ + iωρc_k²)` and `s_k = −iω`. Then
//!   `F/e = −iωC + ω²M`. To first order in the squeeze Reynolds number
//!   ρωc²/μ the two models agree; they part where it is large (a deep groove).

use nalgebra::{Complex, DMatrix, DVector};
use std::f64::consts::PI;

use super::film::{FluidInertia, SqueezeFilm};

type C64 = Complex<f64>;

/// Damping (N·s/m) and added mass (kg) of a centred film, direct terms.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Coefficients {
    pub damping_ns_per_m: f64,
    pub added_mass_kg: f64,
}

/// `F_y / e_y` of the zones for conductances `g` and sources `s` (per unit
/// drive), N per unit drive.
fn annulus_force(film: &SqueezeFilm, g: &[C64], s: &[C64]) -> C64 {
    let r = film.radius;
    let n = film.zones.len();
    let mut edges = vec![0.0];
    for z in &film.zones {
        edges.push(edges.last().unwrap() + z.length);
    }
    let particular: Vec<C64> = (0..n).map(|k| -s[k] * r * r / g[k]).collect();
    // Unknowns A_k, B_k; P_k(z) = A cosh(z/R) + B sinh(z/R) + particular_k.
    let mut m = DMatrix::<C64>::zeros(2 * n, 2 * n);
    let mut b = DVector::<C64>::zeros(2 * n);
    let one = C64::new(1.0, 0.0);
    let (ch, sh) = (|z: f64| (z / r).cosh(), |z: f64| (z / r).sinh());
    // Open ends.
    m[(0, 0)] = one * ch(edges[0]);
    m[(0, 1)] = one * sh(edges[0]);
    b[0] = -particular[0];
    m[(1, 2 * n - 2)] = one * ch(edges[n]);
    m[(1, 2 * n - 1)] = one * sh(edges[n]);
    b[1] = -particular[n - 1];
    // Interfaces: pressure and flow continuous.
    for k in 0..n - 1 {
        let z = edges[k + 1];
        let row = 2 + 2 * k;
        m[(row, 2 * k)] = one * ch(z);
        m[(row, 2 * k + 1)] = one * sh(z);
        m[(row, 2 * k + 2)] = -one * ch(z);
        m[(row, 2 * k + 3)] = -one * sh(z);
        b[row] = particular[k + 1] - particular[k];
        m[(row + 1, 2 * k)] = g[k] * sh(z) / r;
        m[(row + 1, 2 * k + 1)] = g[k] * ch(z) / r;
        m[(row + 1, 2 * k + 2)] = -g[k + 1] * sh(z) / r;
        m[(row + 1, 2 * k + 3)] = -g[k + 1] * ch(z) / r;
    }
    let x = m.lu().solve(&b).expect("the zone equations are regular");
    let mut integral = C64::new(0.0, 0.0);
    for k in 0..n {
        let (z0, z1) = (edges[k], edges[k + 1]);
        integral += x[2 * k] * r * (sh(z1) - sh(z0)) + x[2 * k + 1] * r * (ch(z1) - ch(z0)) + particular[k] * (z1 - z0);
    }
    -PI * r * integral
}

/// Eq. (44) at the centred position, inertia as a volume source
/// ([`FluidInertia::Source`]): frequency-independent C and M.
pub fn reynolds_with_inertia(film: &SqueezeFilm) -> Coefficients {
    let g: Vec<C64> = film.zones.iter().map(|z| C64::new(film.flow_coefficient(z.clearance), 0.0)).collect();
    let unit_velocity = vec![C64::new(-1.0, 0.0); film.zones.len()];
    let unit_acceleration: Vec<C64> =
        film.zones.iter().map(|z| C64::new(-film.inertia_coefficient(z.clearance), 0.0)).collect();
    Coefficients {
        damping_ns_per_m: -annulus_force(film, &g, &unit_velocity).re,
        added_mass_kg: -annulus_force(film, &g, &unit_acceleration).re,
    }
}

/// Linear bulk-flow model at whirl frequency `omega` (rad/s), full film.
pub fn bulk_flow(film: &SqueezeFilm, omega: f64) -> Coefficients {
    let g: Vec<C64> = film
        .zones
        .iter()
        .map(|z| {
            let h = z.clearance;
            let inertia = if film.inertia == FluidInertia::None { 0.0 } else { omega * film.density * h * h };
            C64::new(h * h * h, 0.0) / C64::new(12.0 * film.viscosity, inertia)
        })
        .collect();
    let s = vec![C64::new(0.0, -omega); film.zones.len()];
    let z = annulus_force(film, &g, &s);
    Coefficients { damping_ns_per_m: -z.im / omega, added_mass_kg: z.re / (omega * omega) }
}

/// One plain land of length L (no groove), eq. (44), exact:
/// `C = 12πμR³ (L − 2R tanh(L/2R))/c³`, `M = πρR³ (L − 2R tanh(L/2R))/c`.
pub fn plain_land(radius: f64, length: f64, clearance: f64, viscosity: f64, density: f64) -> Coefficients {
    let (r, l, c) = (radius, length, clearance);
    let shape = l - 2.0 * r * (l / (2.0 * r)).tanh();
    Coefficients {
        damping_ns_per_m: 12.0 * PI * viscosity * r.powi(3) * shape / c.powi(3),
        added_mass_kg: PI * density * r.powi(3) * shape / c,
    }
}

/// Short-damper limit (L/D → 0) of a full film: `C = πμRL³/c³`, `M = πρRL³/(12c)`
/// (Vance, *Rotordynamics of Turbomachinery*, ch. 6; San Andrés' SFD notes).
pub fn short_damper(radius: f64, length: f64, clearance: f64, viscosity: f64, density: f64) -> Coefficients {
    Coefficients {
        damping_ns_per_m: PI * viscosity * radius * length.powi(3) / clearance.powi(3),
        added_mass_kg: PI * density * radius * length.powi(3) / (12.0 * clearance),
    }
}

/// Long-damper limit (L/D → ∞) of a full film: `C = 12πμR³L/c³`, `M = πρR³L/c`.
pub fn long_damper(radius: f64, length: f64, clearance: f64, viscosity: f64, density: f64) -> Coefficients {
    Coefficients {
        damping_ns_per_m: 12.0 * PI * viscosity * radius.powi(3) * length / clearance.powi(3),
        added_mass_kg: PI * density * radius.powi(3) * length / clearance,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::squeeze_film::{Cavitation, FilmZone};

    fn land(l_over_d: f64) -> SqueezeFilm {
        let r = 0.0635;
        SqueezeFilm {
            radius: r,
            clearance: 0.254e-3,
            zones: vec![FilmZone { length: 2.0 * r * l_over_d, clearance: 0.254e-3, elements: 4 }],
            viscosity: 3e-3,
            density: 785.0,
            inertia: crate::model::squeeze_film::FluidInertia::Source,
            cavitation: Cavitation::None,
            n_theta: 24,
        }
    }

    fn rel(a: f64, b: f64) -> f64 {
        (a - b).abs() / b.abs()
    }

    /// The zone solver reproduces the plain land's closed form, also when the
    /// land is cut into zones of equal clearance.
    #[test]
    fn zone_solver_matches_the_plain_land_closed_form() {
        for l_over_d in [0.1, 0.5, 2.0] {
            let mut f = land(l_over_d);
            let exact = plain_land(f.radius, f.length(), f.clearance, f.viscosity, f.density);
            let one = reynolds_with_inertia(&f);
            let z = f.zones[0];
            f.zones = vec![FilmZone { length: 0.3 * z.length, ..z }, FilmZone { length: 0.7 * z.length, ..z }];
            let two = reynolds_with_inertia(&f);
            for c in [one, two] {
                assert!(rel(c.damping_ns_per_m, exact.damping_ns_per_m) < 1e-9, "{c:?} vs {exact:?}");
                assert!(rel(c.added_mass_kg, exact.added_mass_kg) < 1e-9, "{c:?} vs {exact:?}");
            }
        }
    }

    /// The exact land tends to the short- and long-damper formulas.
    #[test]
    fn plain_land_tends_to_the_short_and_long_limits() {
        let f = land(1.0);
        let (r, c, mu, rho) = (f.radius, f.clearance, f.viscosity, f.density);
        let short = |l: f64| rel(plain_land(r, l, c, mu, rho).damping_ns_per_m, short_damper(r, l, c, mu, rho).damping_ns_per_m);
        let long = |l: f64| rel(plain_land(r, l, c, mu, rho).added_mass_kg, long_damper(r, l, c, mu, rho).added_mass_kg);
        assert!(short(0.01 * r) < 1e-4 && short(0.1 * r) < 1e-2 && short(0.1 * r) > short(0.01 * r));
        assert!(long(100.0 * r) < 0.03 && long(1000.0 * r) < 0.003);
    }

    /// On one land the two models are the same equation (s/G is identical),
    /// at any frequency. With a groove, eq. (44)'s inertia as a volume source
    /// misses the flow's inertia across the land–groove step (it drops
    /// ∇(ρh²/12μ)·∂q/∂t), so its added mass differs from bulk flow even at
    /// vanishing squeeze Reynolds number, while the damping agrees
    /// (docs/validation.md, "Squeeze film").
    #[test]
    fn bulk_flow_equals_eq_44_on_a_land_and_differs_in_added_mass_with_a_groove() {
        let f = land(0.2);
        let fast = 2.0 * PI * 2000.0;
        assert!(f.squeeze_reynolds(fast) > 10.0);
        let (a, b) = (reynolds_with_inertia(&f), bulk_flow(&f, fast));
        assert!(rel(b.damping_ns_per_m, a.damping_ns_per_m) < 1e-9, "{a:?} {b:?}");
        assert!(rel(b.added_mass_kg, a.added_mass_kg) < 1e-9, "{a:?} {b:?}");
        let g = SqueezeFilm::centre_grooved(0.0635, 0.127e-3, 0.0635, 0.0127, 20.0, 3e-3, 785.0, (24, 4, 2));
        let a = reynolds_with_inertia(&g);
        let slow = 2.0 * PI * 1e-4;
        assert!(g.squeeze_reynolds(slow) * 400.0 < 0.01);
        let b = bulk_flow(&g, slow);
        assert!(rel(b.damping_ns_per_m, a.damping_ns_per_m) < 1e-6, "{a:?} {b:?}");
        assert!(b.added_mass_kg > 2.0 * a.added_mass_kg, "{a:?} {b:?}");
    }
}
