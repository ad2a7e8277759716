//! Assembly of the sleeve's element matrices over its ring mesh: the
//! mechanical stiffness and mass (dofs `[y₀, z₀, y₁, z₁, …]`, node by node),
//! the thermal conductance and capacity, convection on the bore (eqs. 99–100)
//! and the load of a thermal expansion (eq. 105).

use nalgebra::{DMatrix, DVector};
use nalgebra_sparse::{CooMatrix, CscMatrix};

use super::conduction::Conduction;
use super::mesh::RingMesh;
use super::plane_strain::PlaneStrain;

/// Mechanical matrices of the whole sleeve.
#[derive(Debug, Clone)]
pub struct SleeveMatrices {
    pub stiffness: DMatrix<f64>,
    pub mass: DMatrix<f64>,
}

impl SleeveMatrices {
    pub fn assemble(mesh: &RingMesh, material: &PlaneStrain) -> Self {
        let n = 2 * mesh.n_nodes();
        let (mut stiffness, mut mass) = (DMatrix::zeros(n, n), DMatrix::zeros(n, n));
        for e in &mesh.elements {
            let x = e.map(|k| mesh.nodes[k]);
            let (ke, me) = (material.element_stiffness(&x), material.element_mass(&x));
            let dof = |l: usize| 2 * e[l / 2] + l % 2;
            for r in 0..8 {
                for c in 0..8 {
                    stiffness[(dof(r), dof(c))] += ke[r][c];
                    mass[(dof(r), dof(c))] += me[r][c];
                }
            }
        }
        Self { stiffness, mass }
    }

    /// The stiffness over the dofs not `fixed` as a sparse matrix, for meshes
    /// too fine for a dense one, and each dof's row in it (`None`: fixed).
    pub fn sparse_stiffness(mesh: &RingMesh, material: &PlaneStrain, fixed: &[bool]) -> (CscMatrix<f64>, Vec<Option<usize>>) {
        let mut next = 0;
        let index: Vec<Option<usize>> = fixed
            .iter()
            .map(|&f| {
                (!f).then(|| {
                    next += 1;
                    next - 1
                })
            })
            .collect();
        let mut coo = CooMatrix::new(next, next);
        for e in &mesh.elements {
            let ke = material.element_stiffness(&e.map(|k| mesh.nodes[k]));
            let dof = |l: usize| index[2 * e[l / 2] + l % 2];
            for r in 0..8 {
                for c in 0..8 {
                    if let (Some(i), Some(j)) = (dof(r), dof(c)) {
                        coo.push(i, j, ke[r][c]);
                    }
                }
            }
        }
        (CscMatrix::from(&coo), index)
    }

    /// Nodal forces of the thermal expansion α ΔT, ΔT per node (eq. 105).
    pub fn thermal_load(mesh: &RingMesh, material: &PlaneStrain, alpha: f64, delta_t: &[f64]) -> DVector<f64> {
        let mut f = DVector::zeros(2 * mesh.n_nodes());
        for e in &mesh.elements {
            let x = e.map(|k| mesh.nodes[k]);
            let fe = material.element_thermal_load(&x, alpha, &e.map(|k| delta_t[k]));
            for (l, v) in fe.iter().enumerate() {
                f[2 * e[l / 2] + l % 2] += v;
            }
        }
        f
    }
}

/// Thermal matrices of the whole sleeve: `C Ṫ + (K + H) T = P + Q`.
#[derive(Debug, Clone)]
pub struct SleeveThermalMatrices {
    /// Conduction plus bore convection, W/K.
    pub conductance: DMatrix<f64>,
    /// Heat capacity, J/K.
    pub capacity: DMatrix<f64>,
    /// Convection load β T∞ of the bore edges, W.
    pub convection_load: DVector<f64>,
}

impl SleeveThermalMatrices {
    /// With convection β (W/(m²·K)) to `ambient` (K or °C) on the bore (eq. 99: edge 4–1 of the first layer).
    pub fn assemble(mesh: &RingMesh, material: &Conduction, bore_convection: f64, ambient: f64) -> Self {
        let n = mesh.n_nodes();
        let (mut conductance, mut capacity) = (DMatrix::zeros(n, n), DMatrix::zeros(n, n));
        for e in &mesh.elements {
            let x = e.map(|k| mesh.nodes[k]);
            let (ke, me) = (material.element_conductance(&x), material.element_capacity(&x));
            for a in 0..4 {
                for b in 0..4 {
                    conductance[(e[a], e[b])] += ke[a][b];
                    capacity[(e[a], e[b])] += me[a][b];
                }
            }
        }
        let mut convection_load = DVector::zeros(n);
        if bore_convection > 0.0 {
            for [a, b] in mesh.bore_edges() {
                let (h, p) = material.edge_convection(mesh.nodes[a], mesh.nodes[b], bore_convection, ambient);
                let ids = [a, b];
                for i in 0..2 {
                    convection_load[ids[i]] += p[i];
                    for j in 0..2 {
                        conductance[(ids[i], ids[j])] += h[i][j];
                    }
                }
            }
        }
        Self { conductance, capacity, convection_load }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const BRONZE: PlaneStrain = PlaneStrain { e: 110e9, nu: 0.33, density: 8300.0, width: 0.05 };
    const A: f64 = 0.04;
    const B: f64 = 0.075;

    /// Solves K u = f with the dofs in `fixed` held at zero.
    fn solve_fixed(k: &DMatrix<f64>, f: &DVector<f64>, fixed: &[usize]) -> DVector<f64> {
        let mut k = k.clone();
        let mut f = f.clone();
        for &d in fixed {
            k.row_mut(d).fill(0.0);
            k.column_mut(d).fill(0.0);
            k[(d, d)] = 1.0;
            f[d] = 0.0;
        }
        k.lu().solve(&f).expect("the constrained sleeve is not singular")
    }

    /// The three dofs that stop the rigid-body motions without loading an
    /// axisymmetric deformation: tangential displacements at 0°, 90° and 180° outside.
    fn rigid_body_stops(m: &RingMesh) -> Vec<usize> {
        let q = m.n_circumferential / 4;
        vec![2 * m.node(m.n_radial, 0) + 1, 2 * m.node(m.n_radial, q), 2 * m.node(m.n_radial, 2 * q) + 1]
    }

    fn mean_radial(m: &RingMesh, u: &DVector<f64>, ring: usize) -> f64 {
        let nodes: Vec<usize> = (0..m.n_circumferential).map(|j| m.node(ring, j)).collect();
        nodes
            .iter()
            .map(|&k| {
                let p = m.nodes[k];
                let r = p[0].hypot(p[1]);
                (u[2 * k] * p[0] + u[2 * k + 1] * p[1]) / r
            })
            .sum::<f64>()
            / nodes.len() as f64
    }

    /// Lamé's thick cylinder in plane strain under internal pressure p:
    /// u(r) = (1+ν) p a² / (E (b² − a²)) ((1 − 2ν) r + b²/r), at the bore and outside,
    /// within 1 % on a 10 × 96 mesh of the Table 11 sleeve, and the error falls
    /// when the mesh is refined.
    #[test]
    fn a_thick_cylinder_under_internal_pressure_matches_lame() {
        let p = 10e6;
        let lame = |r: f64| (1.0 + BRONZE.nu) * p * A * A / (BRONZE.e * (B * B - A * A)) * ((1.0 - 2.0 * BRONZE.nu) * r + B * B / r);
        let error = |nr: usize, nc: usize| {
            let m = RingMesh::new(A, B, nr, nc).unwrap();
            let k = SleeveMatrices::assemble(&m, &BRONZE).stiffness;
            let mut f = DVector::zeros(2 * m.n_nodes());
            // Consistent nodal forces of the pressure on each straight bore edge.
            for [a, b] in m.bore_edges() {
                let (pa, pb) = (m.nodes[a], m.nodes[b]);
                let (dy, dz) = (pb[0] - pa[0], pb[1] - pa[1]);
                // Outward normal of the material at the bore (away from the centre), times the edge length.
                let (ny, nz) = (dz, -dy);
                let s = if ny * (pa[0] + pb[0]) + nz * (pa[1] + pb[1]) > 0.0 { 1.0 } else { -1.0 };
                for n in [a, b] {
                    f[2 * n] += 0.5 * p * BRONZE.width * s * ny;
                    f[2 * n + 1] += 0.5 * p * BRONZE.width * s * nz;
                }
            }
            let u = solve_fixed(&k, &f, &rigid_body_stops(&m));
            let inner = (mean_radial(&m, &u, 0) / lame(A) - 1.0).abs();
            let outer = (mean_radial(&m, &u, m.n_radial) / lame(B) - 1.0).abs();
            inner.max(outer)
        };
        let coarse = error(4, 32);
        let fine = error(10, 96);
        eprintln!("Lamé: max error of the mean radial displacement 4 × 32: {coarse:.3e}, 10 × 96: {fine:.3e}");
        assert!(fine < 0.01, "Lamé error {fine} on 10 × 96");
        assert!(fine < 0.5 * coarse, "refining the mesh must reduce the error: {coarse} → {fine}");
    }

    /// Table 11's sleeve (bore 80, outside 150 mm, bronze, 10 × 50), outside
    /// held, pushed horizontally at node 1 (Fig. 66). A force at one node of
    /// a plane model has a logarithmically unbounded displacement under it, so
    /// the force is spread as a uniform traction over the two element edges
    /// beside node 1 (±7.2°) on every mesh. The text's mesh is within 3 % of a
    /// 16× finer one (its SolidWorks check: 3 %; measured 1.2 %, and 1.3 %
    /// against 40 × 800), and the error falls as the mesh is refined.
    #[test]
    fn a_load_at_node_1_of_the_table_11_sleeve_matches_a_fine_mesh() {
        use nalgebra_sparse::factorization::CscCholesky;
        let bronze = PlaneStrain { e: 110e9, nu: 0.33, density: 8300.0, width: 0.022 };
        let force = 1e4;
        let push = |n_r: usize, n_c: usize| -> f64 {
            let m = RingMesh::new(0.04, 0.075, n_r, n_c).unwrap();
            let mut fixed = vec![false; 2 * m.n_nodes()];
            for k in m.outer_nodes() {
                fixed[2 * k] = true;
                fixed[2 * k + 1] = true;
            }
            let (k, index) = SleeveMatrices::sparse_stiffness(&m, &bronze, &fixed);
            let mut f = DMatrix::zeros(k.nrows(), 1);
            let edges = n_c / 50; // edges per 7.2°
            let per_edge = force / (2 * edges) as f64;
            for e in 0..2 * edges {
                let j = (n_c + e - edges) % n_c;
                for node in [m.node(0, j), m.node(0, j + 1)] {
                    f[(index[2 * node].unwrap(), 0)] += 0.5 * per_edge;
                }
            }
            let u = CscCholesky::factor(&k).unwrap().solve(&f);
            u[(index[2 * m.node(0, 0)].unwrap(), 0)]
        };
        let (text, finer, finest) = (push(10, 50), push(20, 100), push(40, 200));
        eprintln!("node 1: 10 × 50 {text:.4e} m, 20 × 100 {finer:.4e} m, 40 × 200 {finest:.4e} m");
        let (e_text, e_finer) = ((text / finest - 1.0).abs(), (finer / finest - 1.0).abs());
        assert!(e_text < 0.03, "10 × 50 is {:.2} % off", 100.0 * e_text);
        assert!(e_finer < e_text);
    }

    /// A free, uniform heating expands the plane-strain ring by (1+ν) α ΔT r (eqs. 101–105).
    #[test]
    fn a_uniformly_heated_ring_expands_freely() {
        let m = RingMesh::new(A, B, 6, 64).unwrap();
        let k = SleeveMatrices::assemble(&m, &BRONZE).stiffness;
        let (alpha, dt) = (1.8e-5, 50.0);
        let f = SleeveMatrices::thermal_load(&m, &BRONZE, alpha, &vec![dt; m.n_nodes()]);
        let u = solve_fixed(&k, &f, &rigid_body_stops(&m));
        for (ring, r) in [(0, A), (m.n_radial, B)] {
            let expect = (1.0 + BRONZE.nu) * alpha * dt * r;
            let got = mean_radial(&m, &u, ring);
            assert!((got / expect - 1.0).abs() < 5e-3, "r = {r}: {got} vs {expect}");
        }
    }

    /// Steady conduction through the thick cylinder, bore at T₁ and outside at
    /// T₂: T(r) = T₁ + (T₂ − T₁) ln(r/a)/ln(b/a), and the heat flow
    /// 2π k t (T₁ − T₂)/ln(b/a).
    #[test]
    fn steady_conduction_through_the_cylinder_matches_the_logarithmic_profile() {
        let c = Conduction { conductivity: 47.0, density: 8300.0, specific_heat: 380.0, width: 0.05 };
        let m = RingMesh::new(A, B, 12, 64).unwrap();
        let th = SleeveThermalMatrices::assemble(&m, &c, 0.0, 25.0);
        let (t1, t2) = (120.0, 25.0);
        let n = m.n_nodes();
        let mut k = th.conductance.clone();
        let mut f = DVector::zeros(n);
        let mut prescribed = vec![None; n];
        for j in 0..m.n_circumferential {
            prescribed[m.node(0, j)] = Some(t1);
            prescribed[m.node(m.n_radial, j)] = Some(t2);
        }
        for (d, v) in prescribed.iter().enumerate() {
            if let Some(v) = v {
                for r in 0..n {
                    f[r] -= th.conductance[(r, d)] * v;
                }
            }
        }
        for (d, v) in prescribed.iter().enumerate() {
            if let Some(v) = v {
                k.row_mut(d).fill(0.0);
                k.column_mut(d).fill(0.0);
                k[(d, d)] = 1.0;
                f[d] = *v;
            }
        }
        let t = k.lu().solve(&f).unwrap();
        let log_profile = |r: f64| t1 + (t2 - t1) * (r / A).ln() / (B / A).ln();
        for i in 1..m.n_radial {
            let r = A + (B - A) * i as f64 / m.n_radial as f64;
            let got = t[m.node(i, 3)];
            assert!((got - log_profile(r)).abs() < 2e-3 * (t1 - t2), "r = {r}: {got} vs {}", log_profile(r));
        }
        // Heat flow into the bore nodes (the reaction of the prescribed temperatures).
        let q = th.conductance * &t;
        let into_bore: f64 = (0..m.n_circumferential).map(|j| q[m.node(0, j)]).sum();
        let exact = 2.0 * std::f64::consts::PI * c.conductivity * c.width * (t1 - t2) / (B / A).ln();
        eprintln!("heat flow {into_bore:.4} W against {exact:.4} W");
        assert!((into_bore / exact - 1.0).abs() < 0.01, "{into_bore} W vs {exact} W");
    }

    /// A transient: the bore heated by a uniform flux, the outside held at
    /// ambient, from ambient. The bore temperature follows a 1-D radial
    /// finite-volume reference (400 cells) within 1 % of its rise at 5, 20 and
    /// 80 s (the diffusion time (b − a)²/α is 82 s for bronze); both march
    /// with the same implicit Euler step.
    #[test]
    fn a_transient_heating_follows_the_radial_reference() {
        let mat = super::super::SleeveMaterial::named("bronze").unwrap();
        let c = mat.conduction(0.05);
        let (flux, dt, ambient) = (2e5, 0.5, 25.0);
        // The FE sleeve.
        let m = RingMesh::new(A, B, 12, 64).unwrap();
        let th = SleeveThermalMatrices::assemble(&m, &c, 0.0, ambient);
        let n = m.n_nodes();
        let mut q = DVector::zeros(n);
        for [a, b] in m.bore_edges() {
            let h = (m.nodes[b][0] - m.nodes[a][0]).hypot(m.nodes[b][1] - m.nodes[a][1]);
            q[a] += 0.5 * flux * h * c.width;
            q[b] += 0.5 * flux * h * c.width;
        }
        let outer: Vec<usize> = m.outer_nodes();
        let mut lhs = &th.capacity / dt + &th.conductance;
        for &d in &outer {
            lhs.row_mut(d).fill(0.0);
            lhs[(d, d)] = 1.0;
        }
        let lu = lhs.lu();
        let mut t = DVector::from_element(n, ambient);
        // The 1-D reference: cells between a and b, flux in at a, T(b) = ambient.
        let cells = 400;
        let dr = (B - A) / cells as f64;
        let rc: Vec<f64> = (0..cells).map(|i| A + (i as f64 + 0.5) * dr).collect();
        let cap: Vec<f64> = rc.iter().map(|r| mat.density * mat.specific_heat * r * dr).collect();
        let face = |i: usize| A + i as f64 * dr; // face i between cells i−1 and i
        let mut t1 = vec![ambient; cells];
        let mut time = 0.0;
        for target in [5.0, 20.0, 80.0] {
            while time < target - 1e-9 {
                let mut rhs = &th.capacity / dt * &t + &q;
                for &d in &outer {
                    rhs[d] = ambient;
                }
                t = lu.solve(&rhs).unwrap();
                // Implicit Euler on the 1-D cells (tridiagonal, Thomas).
                let g: Vec<f64> = (0..=cells).map(|i| mat.conductivity * face(i) / dr).collect();
                let (mut lo, mut di, mut up, mut b) = (vec![0.0; cells], vec![0.0; cells], vec![0.0; cells], vec![0.0; cells]);
                for i in 0..cells {
                    di[i] = cap[i] / dt;
                    b[i] = cap[i] / dt * t1[i];
                    if i > 0 {
                        lo[i] = -g[i];
                        di[i] += g[i];
                    } else {
                        b[i] += flux * A;
                    }
                    if i + 1 < cells {
                        up[i] = -g[i + 1];
                        di[i] += g[i + 1];
                    } else {
                        // Half a cell to the wall held at ambient.
                        di[i] += 2.0 * g[cells];
                        b[i] += 2.0 * g[cells] * ambient;
                    }
                }
                for i in 1..cells {
                    let w = lo[i] / di[i - 1];
                    di[i] -= w * up[i - 1];
                    b[i] -= w * b[i - 1];
                }
                t1[cells - 1] = b[cells - 1] / di[cells - 1];
                for i in (0..cells - 1).rev() {
                    t1[i] = (b[i] - up[i] * t1[i + 1]) / di[i];
                }
                time += dt;
            }
            let fe = (0..m.n_circumferential).map(|j| t[m.node(0, j)]).sum::<f64>() / m.n_circumferential as f64;
            // The reference at r = a: extrapolate half a cell with the imposed flux.
            let reference = t1[0] + flux * 0.5 * dr / mat.conductivity;
            eprintln!("t = {target} s: bore {fe:.3} °C against {reference:.3} °C");
            assert!((fe - reference).abs() < 0.01 * (reference - ambient), "t = {target} s: {fe} vs {reference}");
        }
    }
}
