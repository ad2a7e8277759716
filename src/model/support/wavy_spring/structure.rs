//! Assembly of the spring's beam model and its Guyan reduction (eqs. 65–70).
//!
//! Degrees of freedom: (y, z, θ) per node, global. The reduction keeps the
//! translations of the contact nodes (local nodes 3 and 6 of every bump,
//! Fig. 44) and condenses the rest statically
//! ([`crate::model::linear_structure::guyan`]).

use nalgebra::DMatrix;

pub use crate::model::linear_structure::{Reduced, solve_static};
use crate::model::linear_structure::guyan;

use super::beam::{BeamElement, StripSection};
use super::geometry::WavySpringGeometry;

/// Degrees of freedom per node.
pub const NODE_DOFS: usize = 3;

/// The full beam model: stiffness and consistent mass, free–free.
#[derive(Debug, Clone)]
pub struct SpringStructure {
    pub nodes: Vec<[f64; 2]>,
    pub elements: Vec<(usize, usize)>,
    pub stiffness: DMatrix<f64>,
    pub mass: DMatrix<f64>,
}

impl SpringStructure {
    pub fn assemble(geometry: &WavySpringGeometry) -> Self {
        Self::from_nodes(geometry.nodes(), geometry.elements(), &geometry.section)
    }

    /// Any planar frame of the strip's section.
    pub fn from_nodes(nodes: Vec<[f64; 2]>, elements: Vec<(usize, usize)>, section: &StripSection) -> Self {
        let n = NODE_DOFS * nodes.len();
        let (mut stiffness, mut mass) = (DMatrix::zeros(n, n), DMatrix::zeros(n, n));
        for &(a, b) in &elements {
            let e = BeamElement::between(nodes[a], nodes[b]);
            let (k, m) = (e.global_stiffness(section), e.global_mass(section));
            let dofs: Vec<usize> = (0..NODE_DOFS).map(|d| NODE_DOFS * a + d).chain((0..NODE_DOFS).map(|d| NODE_DOFS * b + d)).collect();
            for (i, &gi) in dofs.iter().enumerate() {
                for (j, &gj) in dofs.iter().enumerate() {
                    stiffness[(gi, gj)] += k[(i, j)];
                    mass[(gi, gj)] += m[(i, j)];
                }
            }
        }
        Self { nodes, elements, stiffness, mass }
    }

    pub fn n_dof(&self) -> usize {
        self.stiffness.nrows()
    }

    /// The translational degrees of freedom (y, z) of `nodes`.
    pub fn translations(nodes: &[usize]) -> Vec<usize> {
        nodes.iter().flat_map(|&i| [NODE_DOFS * i, NODE_DOFS * i + 1]).collect()
    }

    /// Largest diagonal stiffness entry, N/m (the text's scale for penalty springs).
    pub fn largest_stiffness(&self) -> f64 {
        self.stiffness.diagonal().iter().fold(0.0, |m, v| m.max(v.abs()))
    }

    /// Guyan reduction to `retained` (eqs. 65–70).
    pub fn guyan(&self, retained: &[usize]) -> Result<Reduced, String> {
        guyan(&self.stiffness, &self.mass, retained)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::DVector;

    fn steel_strip() -> StripSection {
        StripSection { youngs_modulus: 2e11, poisson_ratio: 0.3, density: 7800.0, thickness: 5e-4, width: 1.6e-2 }
    }

    /// A straight cantilever of n elements, inclined at `angle`: tip deflection
    /// under a transverse load is P L³/(3 E' I) and under an axial one P L/(E A),
    /// exact for Euler elements at any mesh.
    #[test]
    fn an_inclined_cantilever_matches_the_closed_forms() {
        let s = steel_strip();
        let (l, n, angle) = (0.05, 7, 0.37f64);
        let nodes: Vec<[f64; 2]> = (0..=n).map(|i| {
            let x = l * i as f64 / n as f64;
            [x * angle.cos(), x * angle.sin()]
        }).collect();
        let st = SpringStructure::from_nodes(nodes, (0..n).map(|i| (i, i + 1)).collect(), &s);
        let (p, tip) = (3.0, 3 * n);
        let normal = [-angle.sin(), angle.cos()];
        let mut f = DVector::zeros(3 * (n + 1));
        f[tip] = p * normal[0];
        f[tip + 1] = p * normal[1];
        let u = solve_static(&st.stiffness, &f, &[0, 1, 2]).unwrap();
        let w = u[tip] * normal[0] + u[tip + 1] * normal[1];
        // Plate bending: E b t³ / (12 (1 − ν²)).
        let plate_rigidity = s.youngs_modulus * s.width * s.thickness.powi(3) / (12.0 * (1.0 - s.poisson_ratio.powi(2)));
        let expected = p * l.powi(3) / (3.0 * plate_rigidity);
        assert!((w / expected - 1.0).abs() < 1e-9, "{w} vs {expected}");
        let mut f = DVector::zeros(3 * (n + 1));
        f[tip] = p * angle.cos();
        f[tip + 1] = p * angle.sin();
        let u = solve_static(&st.stiffness, &f, &[0, 1, 2]).unwrap();
        let stretch = u[tip] * angle.cos() + u[tip + 1] * angle.sin();
        assert!((stretch / (p * l / (s.youngs_modulus * s.width * s.thickness)) - 1.0).abs() < 1e-9);
    }

    /// The consistent mass carries the strip's mass in every direction of rigid translation.
    #[test]
    fn the_mass_matrix_carries_the_strips_mass() {
        let g = WavySpringGeometry::table6();
        let st = SpringStructure::assemble(&g);
        let length: f64 = g.element_lengths.iter().sum::<f64>() * g.n_bumps as f64;
        let strip_mass = g.section.density * g.section.area() * length;
        let ones_y = DVector::from_fn(st.n_dof(), |i, _| if i % 3 == 0 { 1.0 } else { 0.0 });
        let m_y = (ones_y.transpose() * &st.mass * &ones_y)[(0, 0)];
        // The wrapped strip's elements differ from Table 6's lengths by the wrapping (within 6 %).
        assert!((m_y / strip_mass - 1.0).abs() < 0.06, "{m_y} vs {strip_mass}");
        // A rigid translation stores no strain energy.
        assert!((&st.stiffness * &ones_y).amax() < 1e-6 * st.largest_stiffness());
    }

    /// Guyan reduction is exact in statics: loads at retained nodes give the
    /// same retained displacements as the full model.
    #[test]
    fn guyan_reduction_is_exact_for_static_loads_at_retained_nodes() {
        let g = WavySpringGeometry::table6();
        let st = SpringStructure::assemble(&g);
        let mut retained: Vec<usize> = g.race_nodes().into_iter().chain(g.housing_nodes()).collect();
        retained.sort_unstable();
        let dofs = SpringStructure::translations(&retained);
        let red = st.guyan(&dofs).unwrap();
        assert_eq!(red.stiffness.nrows(), 48);
        // Hold both translations of three housing nodes and load a race node radially.
        let hold: Vec<usize> = SpringStructure::translations(&[g.housing_nodes()[0], g.housing_nodes()[5], g.housing_nodes()[11]]);
        let loaded = g.race_nodes()[6];
        let r = st.nodes[loaded];
        let norm = r[0].hypot(r[1]);
        let mut f = DVector::zeros(st.n_dof());
        f[3 * loaded] = 100.0 * r[0] / norm;
        f[3 * loaded + 1] = 100.0 * r[1] / norm;
        let full = solve_static(&st.stiffness, &f, &hold).unwrap();
        let f_r = DVector::from_fn(dofs.len(), |i, _| f[dofs[i]]);
        let hold_r: Vec<usize> = hold.iter().map(|h| dofs.iter().position(|d| d == h).unwrap()).collect();
        let reduced = solve_static(&red.stiffness, &f_r, &hold_r).unwrap();
        let scale = full.amax();
        for (j, &d) in dofs.iter().enumerate() {
            assert!((reduced[j] - full[d]).abs() < 1e-8 * scale, "dof {d}: {} vs {}", reduced[j], full[d]);
        }
        // And the condensed nodes follow from T (eq. 69).
        let back = &red.transformation * &reduced;
        assert!((&back - &full).amax() < 1e-8 * scale);
    }

    /// One arch of a Table 6 bump (local nodes 1–5) on a pin and a roller,
    /// loaded at its crest: statically determinate, so Castigliano's theorem
    /// gives the crest deflection in closed form, `δ = Σ ∫ (M²/(E I') + N²/(E A)) ds / P`
    /// with M = (P/2) x (x the horizontal distance to the nearer support) and
    /// N = −(P/2) sin α along each element. The FE must agree to 1e-9.
    #[test]
    fn a_bump_arch_under_a_crest_load_matches_castigliano() {
        let g = WavySpringGeometry::table6();
        let s = g.section;
        let p = g.bump_profile();
        let arch: Vec<[f64; 2]> = p[..5].to_vec();
        let st = SpringStructure::from_nodes(arch.clone(), (0..4).map(|i| (i, i + 1)).collect(), &s);
        let load = 10.0;
        let mut f = DVector::zeros(st.n_dof());
        f[3 * 2 + 1] = -load;
        // Pin at node 0 (x, y), roller at node 4 (y).
        let u = solve_static(&st.stiffness, &f, &[0, 1, 3 * 4 + 1]).unwrap();
        let fe = -u[3 * 2 + 1];
        let (ei, ea) = (s.bending_rigidity(), s.youngs_modulus * s.width * s.thickness);
        let span = arch[4][0];
        let mut delta = 0.0;
        for k in 0..4 {
            let (a, b) = (arch[k], arch[k + 1]);
            let l = (b[0] - a[0]).hypot(b[1] - a[1]);
            let (c, sn) = ((b[0] - a[0]) / l, (b[1] - a[1]) / l);
            // Distance to the nearer support, linear along the element (the crest splits the arch).
            let (x0, dx) = if a[0] < 0.5 * span { (a[0], c) } else { (span - a[0], -c) };
            let m2 = (load / 2.0).powi(2) * (x0 * x0 * l + x0 * dx * l * l + dx * dx * l.powi(3) / 3.0);
            let n2 = (load / 2.0 * sn).powi(2) * l;
            delta += (m2 / ei + n2 / ea) / load;
        }
        assert!((fe / delta - 1.0).abs() < 1e-9, "FE {fe:.6e} m vs Castigliano {delta:.6e} m");
        // And the arch's stiffness is of the order of Walowit–Anno's bump (1.24e5 N/m).
        let k = load / fe;
        eprintln!("bump arch crest stiffness {k:.3e} N/m");
        assert!(k > 3e4 && k < 5e5, "{k:.3e} N/m");
    }
}
