//! The mounted sleeve as a linear structure in modal coordinates: the ring's
//! plane-strain stiffness and consistent mass (eqs. 80–85), the mount on its
//! outer surface (a spring and a damper per outer node in y and z, Table 14,
//! or held fixed), proportional damping (eqs. 86–87), optionally Guyan-reduced
//! to the surface nodes (the bore, where the rotor touches, and the mounted
//! outer surface; eqs. 65–70), then written in the
//! mass-normalised modes of what is kept, `u = R q`.
//!
//! The modes up to a cut-off are dynamic; the rest respond quasi-statically
//! (the modal-acceleration method: `u = R q + G_res f` with the residual
//! flexibility `G_res = K⁻¹ − Φ Λ⁻¹ Φᵀ`). This is what makes the penalty
//! contact well posed. Keeping every mode puts each bore node's mass on a
//! penalty spring: it rings at MHz, sets the explicit step (64 ns on the
//! section 6.4 case), and its impact spike grows as √K_p without bound
//! (137 kN against the 20 kN the sleeve's supports carry, docs/validation.md).
//! With the high modes quasi-static the bore is massless in the contact,
//! the limit an implicit integrator with steps longer than that ringing
//! reaches, and the contact forces converge as K_p grows.
//!
//! The modal form makes the right-hand side cheap: the contacts touch a few
//! bore nodes, so a step needs the rows of R and G_res at those nodes only.

use nalgebra::{DMatrix, DVector};

use crate::model::linear_structure::guyan;
use crate::model::modal_basis::ModalBasis;
use crate::model::rotor::RayleighDamping;

use super::assembly::SleeveMatrices;
use super::mesh::RingMesh;
use super::plane_strain::PlaneStrain;

/// How the sleeve's outer surface is held.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum SleeveMount {
    /// Outer nodes held fixed.
    Fixed,
    /// A spring (N/m) and damper (N·s/m) per outer node, in y and in z.
    Springs { stiffness: f64, damping: f64 },
}

/// Which degrees of freedom the dynamic model keeps.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SleeveReduction {
    /// Guyan reduction to the surface nodes' translations: the bore (the
    /// contact) and, on springs, the outer surface (the mount).
    Guyan,
    /// Every free degree of freedom (the reference).
    Full,
}

/// The mounted sleeve's linear dynamics, `q̈ + C_q q̇ + Λ q = Rᵀ f`.
#[derive(Debug, Clone)]
pub struct SleeveStructure {
    pub mesh: RingMesh,
    pub elastic: PlaneStrain,
    pub mount: SleeveMount,
    pub reduction: SleeveReduction,
    /// Full nodal displacements (dofs `[y₀, z₀, …]`) per modal coordinate, 2N × m.
    pub recovery: DMatrix<f64>,
    /// Residual flexibility of the modes above the cut-off in full dofs, 2N × 2N, m/N.
    pub residual: DMatrix<f64>,
    /// Its rows and columns at the bore dofs (`[y, z]` of bore node j at 2j, 2j+1), 2n_c × 2n_c.
    pub bore_residual: DMatrix<f64>,
    /// Full dof index of each bore dof.
    pub bore_dofs: Vec<usize>,
    /// Frequency of the highest mode left out, Hz (0 when every mode is dynamic).
    pub highest_static_mode_hz: f64,
    /// ω² of each mode, rad²/s².
    pub omega2: DVector<f64>,
    /// Modal damping, m × m: `α_M I + α_K Λ` plus the mount's dampers.
    pub modal_damping: DMatrix<f64>,
    /// Rows of `recovery` at the bore nodes: `[y, z]` of bore node j in rows 2j, 2j+1.
    pub bore_rows: DMatrix<f64>,
    /// Largest diagonal entry of the mounted stiffness, N/m (the text's scale for the penalty).
    pub largest_stiffness: f64,
}

impl SleeveStructure {
    pub fn new(
        mesh: RingMesh,
        elastic: PlaneStrain,
        mount: SleeveMount,
        damping: RayleighDamping,
        reduction: SleeveReduction,
        cutoff_hz: Option<f64>,
    ) -> Result<Self, String> {
        let full = SleeveMatrices::assemble(&mesh, &elastic);
        let n = full.stiffness.nrows();
        let outer: Vec<usize> = mesh.outer_nodes().iter().flat_map(|&k| [2 * k, 2 * k + 1]).collect();
        let mut stiffness = full.stiffness;
        let mut mount_damping = DMatrix::zeros(n, n);
        let free: Vec<usize> = match mount {
            SleeveMount::Fixed => (0..n).filter(|d| !outer.contains(d)).collect(),
            SleeveMount::Springs { stiffness: k, damping: c } => {
                for &d in &outer {
                    stiffness[(d, d)] += k;
                    mount_damping[(d, d)] += c;
                }
                (0..n).collect()
            }
        };
        let largest_stiffness = stiffness.diagonal().iter().fold(0.0_f64, |m, v| m.max(v.abs()));
        let pick = |m: &DMatrix<f64>| DMatrix::from_fn(free.len(), free.len(), |i, j| m[(free[i], free[j])]);
        let (k_f, m_f, c_f) = (pick(&stiffness), pick(&full.mass), pick(&mount_damping));
        let bore: Vec<usize> = mesh.bore_nodes().iter().flat_map(|&k| [2 * k, 2 * k + 1]).collect();
        let (transformation, k_r, m_r) = match reduction {
            SleeveReduction::Full => (DMatrix::identity(free.len(), free.len()), k_f, m_f),
            SleeveReduction::Guyan => {
                let surface = bore.iter().chain(&outer);
                let retained: Vec<usize> = surface.filter_map(|d| free.iter().position(|f| f == d)).collect();
                let r = guyan(&k_f, &m_f, &retained)?;
                (r.transformation, r.stiffness, r.mass)
            }
        };
        let all = ModalBasis::from_matrices(&m_r, &k_r, None, &[]);
        let limit = cutoff_hz.map_or(f64::INFINITY, |f| (2.0 * std::f64::consts::PI * f).powi(2));
        let m = all.omega2.iter().filter(|&&w2| w2 <= limit).count();
        let highest_static_mode_hz = all.frequencies_hz().last().copied().filter(|_| m < all.n_modes()).unwrap_or(0.0);
        let kept = all.shapes.columns(0, m).into_owned();
        let omega2 = all.omega2.rows(0, m).into_owned();
        // G_res = Σ over the modes left out of φ φᵀ / ω² (= K⁻¹ − Φ Λ⁻¹ Φᵀ).
        let left = all.shapes.columns(m, all.n_modes() - m).into_owned();
        let inv = DMatrix::from_diagonal(&all.omega2.rows(m, all.n_modes() - m).map(|w2| 1.0 / w2));
        let residual_reduced = &left * inv * left.transpose();
        let mut lift = DMatrix::zeros(n, transformation.ncols());
        for (i, &d) in free.iter().enumerate() {
            lift.set_row(d, &transformation.row(i));
        }
        let recovery = &lift * &kept;
        let residual = &lift * residual_reduced * lift.transpose();
        let shapes = transformation * kept;
        let mut modal_damping = shapes.transpose() * &c_f * &shapes;
        for k in 0..m {
            modal_damping[(k, k)] += damping.alpha_m + damping.alpha_k * omega2[k];
        }
        let bore_rows = DMatrix::from_fn(bore.len(), m, |i, j| recovery[(bore[i], j)]);
        let bore_residual = DMatrix::from_fn(bore.len(), bore.len(), |i, j| residual[(bore[i], bore[j])]);
        Ok(Self {
            mesh,
            elastic,
            mount,
            reduction,
            recovery,
            residual,
            bore_residual,
            bore_dofs: bore,
            highest_static_mode_hz,
            omega2,
            modal_damping,
            bore_rows,
            largest_stiffness,
        })
    }

    pub fn n_modes(&self) -> usize {
        self.omega2.len()
    }

    /// Modal load of nodal forces `f` (2N), `Rᵀ f`.
    pub fn modal_load(&self, f: &DVector<f64>) -> DVector<f64> {
        self.recovery.transpose() * f
    }

    /// Modal coordinates of the static response to nodal forces `f`.
    pub fn static_response(&self, f: &DVector<f64>) -> DVector<f64> {
        let p = self.modal_load(f);
        DVector::from_fn(self.n_modes(), |k, _| p[k] / self.omega2[k])
    }

    /// Full static displacement under nodal forces `f`: the dynamic modes' and the residual's.
    pub fn static_displacement(&self, f: &DVector<f64>) -> DVector<f64> {
        &self.recovery * self.static_response(f) + &self.residual * f
    }

    /// Nodal forces of the sleeve's own weight under gravity `g` along −z, N.
    pub fn weight(&self, g: f64) -> DVector<f64> {
        let full = SleeveMatrices::assemble(&self.mesh, &self.elastic);
        let n = full.mass.nrows();
        let down = DVector::from_fn(n, |d, _| if d % 2 == 1 { -g } else { 0.0 });
        full.mass * down
    }

    /// Displacement `[y, z]` of bore node `j` for modal coordinates `q`.
    #[inline]
    pub fn bore_displacement(&self, j: usize, q: &[f64]) -> [f64; 2] {
        let (ry, rz) = (self.bore_rows.row(2 * j), self.bore_rows.row(2 * j + 1));
        let (mut y, mut z) = (0.0, 0.0);
        for k in 0..q.len() {
            y += ry[k] * q[k];
            z += rz[k] * q[k];
        }
        [y, z]
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::linear_structure::solve_static;

    const BRONZE: PlaneStrain = PlaneStrain { e: 110e9, nu: 0.33, density: 8300.0, width: 0.022 };

    fn sleeve(mount: SleeveMount, reduction: SleeveReduction, n_r: usize, n_c: usize) -> SleeveStructure {
        let mesh = RingMesh::new(0.04, 0.075, n_r, n_c).unwrap();
        SleeveStructure::new(mesh, BRONZE, mount, RayleighDamping { alpha_m: 0.0, alpha_k: 0.0 }, reduction, None).unwrap()
    }

    /// Guyan reduction to the bore is exact in statics: a load at a bore node
    /// displaces every bore node as the full model does, mounted on springs
    /// or held fixed.
    #[test]
    fn the_reduced_sleeve_is_statically_exact_at_the_bore() {
        for mount in [SleeveMount::Fixed, SleeveMount::Springs { stiffness: 4.6e7, damping: 278.0 }] {
            let (full, reduced) = (sleeve(mount, SleeveReduction::Full, 2, 24), sleeve(mount, SleeveReduction::Guyan, 2, 24));
            let kept = if mount == SleeveMount::Fixed { 48 } else { 96 };
            assert_eq!(reduced.n_modes(), kept);
            let mut f = DVector::zeros(full.recovery.nrows());
            f[2 * 5] = 3e4;
            f[2 * 5 + 1] = -1e4;
            let (uf, ur) = (full.static_displacement(&f), reduced.static_displacement(&f));
            for j in reduced.mesh.bore_nodes() {
                for d in [2 * j, 2 * j + 1] {
                    assert!((uf[d] - ur[d]).abs() <= 1e-9 * uf.amax(), "dof {d}: {} vs {}", uf[d], ur[d]);
                }
            }
            // And the modal statics equal the direct solution of K u = f.
            let mesh = &full.mesh;
            let mut k = SleeveMatrices::assemble(mesh, &BRONZE).stiffness;
            let mut fixed = Vec::new();
            for j in mesh.outer_nodes() {
                match mount {
                    SleeveMount::Fixed => fixed.extend([2 * j, 2 * j + 1]),
                    SleeveMount::Springs { stiffness, .. } => {
                        k[(2 * j, 2 * j)] += stiffness;
                        k[(2 * j + 1, 2 * j + 1)] += stiffness;
                    }
                }
            }
            let direct = solve_static(&k, &f, &fixed).unwrap();
            assert!((&direct - &uf).amax() <= 1e-9 * direct.amax());
        }
    }

    /// The lowest mode is the sleeve bouncing on its springs. For a ring
    /// 1000× stiffer than bronze it is rigid: every outer node's y spring
    /// acts, ω² = n_c k / m within 0.1 %. The elastic bronze ring sits below
    /// that bound (Rayleigh), and the Guyan model's lowest frequency is within
    /// 0.3 % of the full model's (0.2 %) and the next four within 0.6 % (up to
    /// 0.51 %); a reduction to the bore alone is 1.6 % and 6.5 % off there.
    #[test]
    fn the_rigid_sleeve_mode_on_its_springs_matches_its_mass() {
        let k = 4.6e7;
        let mount = SleeveMount::Springs { stiffness: k, damping: 0.0 };
        let polygon = |r: f64| 0.5 * 24.0 * r * r * (2.0 * std::f64::consts::PI / 24.0).sin();
        let mass = BRONZE.density * BRONZE.width * (polygon(0.075) - polygon(0.04));
        let rigid = 24.0 * k / mass;
        let stiff = PlaneStrain { e: 1e3 * BRONZE.e, ..BRONZE };
        let mesh = RingMesh::new(0.04, 0.075, 2, 24).unwrap();
        let none = RayleighDamping { alpha_m: 0.0, alpha_k: 0.0 };
        let hard = SleeveStructure::new(mesh, stiff, mount, none, SleeveReduction::Full, None).unwrap();
        assert!((hard.omega2[0] / rigid - 1.0).abs() < 1e-3, "{} vs {rigid}", hard.omega2[0]);
        let (full, reduced) = (sleeve(mount, SleeveReduction::Full, 2, 24), sleeve(mount, SleeveReduction::Guyan, 2, 24));
        assert!(full.omega2[0] < rigid);
        for k in 0..5 {
            let ratio = (reduced.omega2[k] / full.omega2[k]).sqrt();
            let allowed = if k == 0 { 3e-3 } else { 6e-3 };
            assert!((ratio - 1.0).abs() < allowed, "mode {k}: Guyan/full frequency {ratio}");
        }
    }
}
