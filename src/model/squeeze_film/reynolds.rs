//! Reference finite-element solve of the film at one instant (eqs. 44–53).
//!
//! With the journal displaced by e and moving with velocity v and acceleration
//! a, the film thickness is `h = c_zone − e·n(θ)`, so `∂h/∂t = −v·n` and
//! `∂²h/∂t² = −a·n`. Eq. (44) without journal rotation,
//! `∇·(h³/(12μ) ∇p) = ∂h/∂t + ρh²/(12μ) ∂²h/∂t²`, becomes on each triangle
//! (element-constant h, as eqs. 49–51 take it)
//! `K_e p_e = S_e + I_e`, `K_e = h³/(12μ) ∫∇N ∇Nᵀ`, `S_e = (v·n) ∫N`,
//! `I_e = ρh²/(12μ) (a·n) ∫N`.
//! The pressure is linear in v and a at a given e: one factorisation of K(h)
//! serves the squeeze solve and one solve per acceleration direction, which
//! give the damping force and the added-mass matrix Λ of eqs. (52)–(53).

use nalgebra::DMatrix;
#[cfg(test)]
use std::f64::consts::PI;
use nalgebra_sparse::factorization::{CscCholesky, CscSymbolicCholesky};
use nalgebra_sparse::pattern::SparsityPattern;

use super::film::{Cavitation, FluidInertia, SqueezeFilm};
use super::mesh::FilmMesh;

/// Film force on the journal at one instant.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct FilmForce {
    /// Squeeze (damping) part of the force, N (eq. 52, F_Damping).
    pub damping: [f64; 2],
    /// Added mass M_a = −Λ, kg: the inertia part of the force is
    /// `F_Inertia = Λ a = −M_a a` (eq. 53), so the race obeys
    /// `(M_OR + M_a) a = F` (eq. 55).
    pub added_mass: [[f64; 2]; 2],
}

/// What drives one pressure solve.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Drive {
    /// Journal velocity, m/s: the squeeze term ∂h/∂t.
    Velocity([f64; 2]),
    /// Journal acceleration, m/s²: the temporal inertia term.
    Acceleration([f64; 2]),
}

/// The film's stiffness pattern, factorised symbolically once.
#[derive(Debug, Clone)]
pub struct ReynoldsSolver {
    pub film: SqueezeFilm,
    pub mesh: FilmMesh,
    symbolic: CscSymbolicCholesky,
    n_values: usize,
    /// Position in the CSC values of each triangle's (a, b) entry, or `usize::MAX`
    /// where a node is on an ambient end.
    slots: Vec<[usize; 9]>,
}

impl ReynoldsSolver {
    pub fn new(film: SqueezeFilm) -> Self {
        let mesh = FilmMesh::new(&film);
        let n = mesh.n_unknowns;
        let mut columns: Vec<Vec<usize>> = vec![Vec::new(); n];
        for t in &mesh.triangles {
            for &a in &t.nodes {
                for &b in &t.nodes {
                    if let (Some(i), Some(j)) = (mesh.unknown[a], mesh.unknown[b]) {
                        columns[j].push(i);
                    }
                }
            }
        }
        let mut offsets = vec![0];
        let mut rows = Vec::new();
        for c in &mut columns {
            c.sort_unstable();
            c.dedup();
            rows.extend_from_slice(c);
            offsets.push(rows.len());
        }
        let slots = mesh
            .triangles
            .iter()
            .map(|t| {
                let mut s = [usize::MAX; 9];
                for (ia, &a) in t.nodes.iter().enumerate() {
                    for (ib, &b) in t.nodes.iter().enumerate() {
                        if let (Some(i), Some(j)) = (mesh.unknown[a], mesh.unknown[b]) {
                            let col = &rows[offsets[j]..offsets[j + 1]];
                            s[3 * ia + ib] = offsets[j] + col.binary_search(&i).expect("entry in pattern");
                        }
                    }
                }
                s
            })
            .collect();
        let n_values = rows.len();
        let pattern = SparsityPattern::try_from_offsets_and_indices(n, n, offsets, rows).expect("valid CSC pattern");
        let symbolic = CscSymbolicCholesky::factor(pattern);
        Self { film, mesh, symbolic, n_values, slots }
    }

    /// Film thickness of each triangle with the journal displaced by `e`, m
    /// (never below 1e-3 c: a journal on the bore is a contact, handled by the support).
    pub fn thicknesses(&self, e: [f64; 2]) -> Vec<f64> {
        let floor = 1e-3 * self.film.clearance;
        self.mesh
            .triangles
            .iter()
            .map(|t| (self.film.zones[t.zone].clearance - e[0] * t.normal[0] - e[1] * t.normal[1]).max(floor))
            .collect()
    }

    /// Nodal pressures (Pa, every global node, 0 on the ambient ends) for
    /// each drive, with the journal displaced by `e` (m).
    ///
    /// An acceleration drives the inertia term: as a volume source
    /// `ρh²/(12μ) (a·n) ∫N` ([`FluidInertia::Source`], eq. 51), or on the flow
    /// ([`FluidInertia::Flux`]): the squeeze pressure p_a of a velocity equal
    /// to a is solved first, then `K p = K_β p_a` with `K_β` the film matrix
    /// weighted by ρh²/(12μ) element by element (the weak form of
    /// `−∇·(ρh²/(12μ) ∂q₀/∂t)`, q₀ = −h³/(12μ)∇p_a). In a uniform film
    /// `K_β p_a = β K p_a` and the two forms coincide.
    pub fn pressures(&self, e: [f64; 2], drives: &[Drive]) -> Vec<Vec<f64>> {
        let h = self.thicknesses(e);
        let mut values = vec![0.0; self.n_values];
        let n = self.mesh.n_unknowns;
        let flux = self.film.inertia == FluidInertia::Flux;
        let mut rhs = DMatrix::<f64>::zeros(n, drives.len());
        for ((t, s), &h) in self.mesh.triangles.iter().zip(&self.slots).zip(&h) {
            let g = self.film.flow_coefficient(h) * t.area;
            for a in 0..3 {
                for b in 0..3 {
                    let slot = s[3 * a + b];
                    if slot != usize::MAX {
                        values[slot] += g * (t.grad[a][0] * t.grad[b][0] + t.grad[a][1] * t.grad[b][1]);
                    }
                }
            }
            let beta = self.film.inertia_coefficient(h);
            for (col, d) in drives.iter().enumerate() {
                let source = match d {
                    Drive::Velocity(v) => v[0] * t.normal[0] + v[1] * t.normal[1],
                    Drive::Acceleration(acc) if flux => acc[0] * t.normal[0] + acc[1] * t.normal[1],
                    Drive::Acceleration(acc) => beta * (acc[0] * t.normal[0] + acc[1] * t.normal[1]),
                };
                for &a in &t.nodes {
                    if let Some(i) = self.mesh.unknown[a] {
                        rhs[(i, col)] += source * t.area / 3.0;
                    }
                }
            }
        }
        let chol = CscCholesky::factor_numerical(self.symbolic.clone(), &values)
            .expect("the film matrix is positive definite: every thickness is positive and the ends are ambient");
        chol.solve_mut(&mut rhs);
        let mut fields: Vec<Vec<f64>> = (0..drives.len())
            .map(|col| self.mesh.unknown.iter().map(|u| u.map_or(0.0, |i| rhs[(i, col)])).collect())
            .collect();
        let second: Vec<usize> = (0..drives.len()).filter(|&c| flux && matches!(drives[c], Drive::Acceleration(_))).collect();
        if !second.is_empty() {
            let mut rhs = DMatrix::<f64>::zeros(n, second.len());
            for (t, &h) in self.mesh.triangles.iter().zip(&h) {
                let w = self.film.inertia_coefficient(h) * self.film.flow_coefficient(h) * t.area;
                for (col, &c) in second.iter().enumerate() {
                    let p = &fields[c];
                    let grad = [0, 1].map(|d| (0..3).map(|b| t.grad[b][d] * p[t.nodes[b]]).sum::<f64>());
                    for a in 0..3 {
                        if let Some(i) = self.mesh.unknown[t.nodes[a]] {
                            rhs[(i, col)] += w * (t.grad[a][0] * grad[0] + t.grad[a][1] * grad[1]);
                        }
                    }
                }
            }
            chol.solve_mut(&mut rhs);
            for (col, &c) in second.iter().enumerate() {
                fields[c] = self.mesh.unknown.iter().map(|u| u.map_or(0.0, |i| rhs[(i, col)])).collect();
            }
        }
        fields
    }

    /// Force of the film on the journal at displacement `e` and velocity `v`:
    /// the squeeze part and the added mass (eqs. 52–53), with the cavitation
    /// model applied (the film is taken as ruptured where the squeeze
    /// pressure is below ambient, for both parts).
    pub fn force(&self, e: [f64; 2], v: [f64; 2]) -> FilmForce {
        let p = self.pressures(e, &[Drive::Velocity(v), Drive::Acceleration([1.0, 0.0]), Drive::Acceleration([0.0, 1.0])]);
        integrate_force(&self.mesh.force_weight, self.film.cavitation, &p[0], [&p[1], &p[2]])
    }
}

impl ReynoldsSolver {
    /// `∂F_damping/∂v` at displacement `e` and velocity `v`, N·s/m, with the
    /// cavitated region of `v` held fixed.
    pub fn damping_matrix(&self, e: [f64; 2], v: [f64; 2]) -> [[f64; 2]; 2] {
        let p = self.pressures(e, &[Drive::Velocity(v), Drive::Velocity([1.0, 0.0]), Drive::Velocity([0.0, 1.0])]);
        let mut d = [[0.0; 2]; 2];
        for (i, w) in self.mesh.force_weight.iter().enumerate() {
            if self.film.cavitation == Cavitation::Gumbel && p[0][i] < 0.0 {
                continue;
            }
            for k in 0..2 {
                d[0][k] -= p[1 + k][i] * w[0];
                d[1][k] -= p[1 + k][i] * w[1];
            }
        }
        d
    }
}

/// `F = −Σ p_i w_i`: the squeeze force over the nodes where the film holds,
/// the added mass from the two unit-acceleration pressures.
///
/// With Gümbel's condition the added mass is half the full film's. Cutting
/// the inertia pressure to the squeeze pressure's positive region, as the
/// force is cut, gives an indefinite matrix at large ε (eigenvalues below
/// −10 kg at ε = 0.7 on the Table 5 damper), which would make the race's
/// mass matrix M_OR + M_a of eq. (55) singular; at the centre that cut gives
/// exactly ½ M_full (any half-plane holds half of ∫cos²θ and none of
/// ∫cos θ sin θ), the π-film added mass of San Andrés & Vance, which catcher
/// keeps at every ε (docs/assumptions.md, "Squeeze film").
pub(super) fn integrate_force(weights: &[[f64; 2]], cavitation: Cavitation, squeeze: &[f64], unit: [&[f64]; 2]) -> FilmForce {
    let mut f = FilmForce::default();
    let share = if cavitation == Cavitation::Gumbel { 0.5 } else { 1.0 };
    for (i, w) in weights.iter().enumerate() {
        for k in 0..2 {
            // Λ_jk = −Σ p_k,i w_i,j; M_a = −Λ.
            f.added_mass[0][k] += share * unit[k][i] * w[0];
            f.added_mass[1][k] += share * unit[k][i] * w[1];
        }
        if cavitation == Cavitation::Gumbel && squeeze[i] < 0.0 {
            continue;
        }
        f.damping[0] -= squeeze[i] * w[0];
        f.damping[1] -= squeeze[i] * w[1];
    }
    f
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::squeeze_film::layered_annulus::{bulk_flow, plain_land, reynolds_with_inertia};
    use crate::model::squeeze_film::FilmZone;

    fn rel(a: f64, b: f64) -> f64 {
        (a - b).abs() / b.abs()
    }

    fn centred(film: &SqueezeFilm) -> (f64, f64) {
        let f = ReynoldsSolver::new(film.clone()).force([0.0, 0.0], [1.0, 0.0]);
        (-f.damping[0], f.added_mass[0][0])
    }

    fn land(l_over_d: f64, n_theta: usize, elements: usize) -> SqueezeFilm {
        let r = 0.0635;
        SqueezeFilm {
            radius: r,
            clearance: 0.254e-3,
            zones: vec![FilmZone { length: 2.0 * r * l_over_d, clearance: 0.254e-3, elements }],
            viscosity: 3e-3,
            density: 785.0,
            inertia: FluidInertia::Source,
            cavitation: Cavitation::None,
            n_theta,
        }
    }

    /// Full film, no groove, centred: the finite elements converge to the
    /// exact finite-length solution of eq. (44) (within 2 % on the default
    /// mesh, better on a finer one), at short, square and long dampers.
    #[test]
    fn centred_plain_land_converges_to_the_exact_solution() {
        for l_over_d in [0.1, 0.5, 2.0] {
            let coarse = land(l_over_d, 24, 6);
            let fine = land(l_over_d, 48, 12);
            let exact = plain_land(coarse.radius, coarse.length(), coarse.clearance, coarse.viscosity, coarse.density);
            let (c1, m1) = centred(&coarse);
            let (c2, m2) = centred(&fine);
            let (e1, e2) = (rel(c1, exact.damping_ns_per_m), rel(c2, exact.damping_ns_per_m));
            assert!(e2 < 0.02 && e2 < 0.5 * e1, "L/D {l_over_d}: damping {c1} {c2} vs {}", exact.damping_ns_per_m);
            let (e1, e2) = (rel(m1, exact.added_mass_kg), rel(m2, exact.added_mass_kg));
            assert!(e2 < 0.02 && e2 < 0.5 * e1, "L/D {l_over_d}: mass {m1} {m2} vs {}", exact.added_mass_kg);
        }
    }

    /// A grooved film: the source form matches the zone-by-zone closed form
    /// of eq. (44); the flux form matches bulk flow at low squeeze Reynolds number.
    #[test]
    fn grooved_film_matches_its_closed_forms() {
        let mut g = SqueezeFilm::centre_grooved(0.0635, 0.127e-3, 0.0635, 0.0127, 20.0, 3e-3, 785.0, (48, 8, 4));
        g.cavitation = Cavitation::None;
        g.inertia = FluidInertia::Source;
        let exact = reynolds_with_inertia(&g);
        let (c, m) = centred(&g);
        assert!(rel(c, exact.damping_ns_per_m) < 0.02, "{c} vs {exact:?}");
        assert!(rel(m, exact.added_mass_kg) < 0.02, "{m} vs {exact:?}");
        g.inertia = FluidInertia::Flux;
        let bulk = bulk_flow(&g, 2.0 * PI * 1e-4);
        let (c, m) = centred(&g);
        assert!(rel(c, bulk.damping_ns_per_m) < 0.02, "{c} vs {bulk:?}");
        assert!(rel(m, bulk.added_mass_kg) < 0.02, "{m} vs {bulk:?}");
    }

    /// Gümbel's π-film carries about half the full film's damping at the
    /// centre, and the squeeze force never does work on the journal.
    #[test]
    fn half_film_halves_the_damping_and_the_film_only_dissipates() {
        let mut f = SqueezeFilm::centre_grooved(0.0635, 0.254e-3, 0.0635, 0.0127, 20.0, 3e-3, 785.0, (48, 6, 2));
        f.cavitation = Cavitation::None;
        let (full, _) = centred(&f);
        f.cavitation = Cavitation::Gumbel;
        let (half, _) = centred(&f);
        assert!(rel(half, 0.5 * full) < 0.03, "{half} vs {full}");
        let s = ReynoldsSolver::new(f);
        for (e, v) in [([0.1e-3, 0.05e-3], [0.3, -0.2]), ([-0.2e-3, 0.0], [0.0, 1.0]), ([0.0, 0.22e-3], [-0.5, -0.5])] {
            let force = s.force(e, v);
            assert!(force.damping[0] * v[0] + force.damping[1] * v[1] < 0.0, "{force:?}");
        }
    }
}
