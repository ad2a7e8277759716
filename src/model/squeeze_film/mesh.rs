//! The unwrapped film (Fig. 25): x = Rθ around the circumference (periodic),
//! z along the axis, a structured grid whose axial lines include every zone
//! boundary (so a groove is always resolved), each cell split into two linear
//! triangles (eqs. 45–47). Nodes on both axial ends carry ambient pressure.

use std::f64::consts::PI;

use super::film::SqueezeFilm;

/// One linear triangle of the film.
#[derive(Debug, Clone, Copy)]
pub struct Triangle {
    /// Global node numbers `i_θ · n_z + k_z`.
    pub nodes: [usize; 3],
    /// Index of the axial zone the triangle lies in.
    pub zone: usize,
    /// Area, m².
    pub area: f64,
    /// Shape-function gradients (∂N/∂x, ∂N/∂z), 1/m.
    pub grad: [[f64; 2]; 3],
    /// Outward normal of the journal at the centroid, (cos θ, sin θ).
    pub normal: [f64; 2],
}

/// The film's mesh and the weights that integrate nodal pressures.
#[derive(Debug, Clone)]
pub struct FilmMesh {
    pub n_theta: usize,
    /// Axial node positions, m, from one end (0) to the other (L).
    pub z: Vec<f64>,
    pub triangles: Vec<Triangle>,
    /// Unknown number of each global node; `None` on the ambient ends.
    pub unknown: Vec<Option<usize>>,
    pub n_unknowns: usize,
    /// `∫ N_i n dA` of each global node, m²: the force of nodal pressures p on
    /// the journal is `F = −Σ p_i w_i`.
    pub force_weight: Vec<[f64; 2]>,
}

impl FilmMesh {
    pub fn new(film: &SqueezeFilm) -> Self {
        let r = film.radius;
        let n_theta = film.n_theta;
        let mut z = vec![0.0];
        let mut cell_zone = Vec::new();
        for (k, zone) in film.zones.iter().enumerate() {
            let z0 = *z.last().unwrap();
            for e in 1..=zone.elements {
                z.push(z0 + zone.length * e as f64 / zone.elements as f64);
                cell_zone.push(k);
            }
        }
        let n_z = z.len();
        let node = |i: usize, k: usize| (i % n_theta) * n_z + k;
        let dtheta = 2.0 * PI / n_theta as f64;
        let mut unknown = vec![None; n_theta * n_z];
        let mut n_unknowns = 0;
        for i in 0..n_theta {
            for k in 1..n_z - 1 {
                unknown[node(i, k)] = Some(n_unknowns);
                n_unknowns += 1;
            }
        }
        let position = |i: usize, k: usize| [r * dtheta * i as f64, z[k]];
        let mut triangles = Vec::with_capacity(2 * n_theta * (n_z - 1));
        let mut force_weight = vec![[0.0; 2]; n_theta * n_z];
        for i in 0..n_theta {
            for k in 0..n_z - 1 {
                let corners = [[(i, k), (i + 1, k), (i + 1, k + 1)], [(i, k), (i + 1, k + 1), (i, k + 1)]];
                for tri in corners {
                    let p: Vec<[f64; 2]> = tri.iter().map(|&(a, b)| position(a, b)).collect();
                    let t = Self::triangle(&p, tri.map(|(a, b)| node(a, b)), cell_zone[k], r);
                    // ∫ N_i n dA by the edge-midpoint rule (exact for quadratics):
                    // N_i is ½ at the two midpoints of its own edges, 0 at the third.
                    for a in 0..3 {
                        for b in 0..3 {
                            if a == b {
                                continue;
                            }
                            let x_mid = 0.5 * (p[a][0] + p[b][0]);
                            let (s, c) = (x_mid / r).sin_cos();
                            let w = t.area / 3.0 * 0.5;
                            force_weight[t.nodes[a]][0] += w * c;
                            force_weight[t.nodes[a]][1] += w * s;
                        }
                    }
                    triangles.push(t);
                }
            }
        }
        Self { n_theta, z, triangles, unknown, n_unknowns, force_weight }
    }

    fn triangle(p: &[[f64; 2]], nodes: [usize; 3], zone: usize, radius: f64) -> Triangle {
        let (x, y) = ([p[0][0], p[1][0], p[2][0]], [p[0][1], p[1][1], p[2][1]]);
        let two_area = (x[1] - x[0]) * (y[2] - y[0]) - (x[2] - x[0]) * (y[1] - y[0]);
        let b = [y[1] - y[2], y[2] - y[0], y[0] - y[1]];
        let c = [x[2] - x[1], x[0] - x[2], x[1] - x[0]];
        let grad = [0, 1, 2].map(|i| [b[i] / two_area, c[i] / two_area]);
        let theta = (x[0] + x[1] + x[2]) / (3.0 * radius);
        let (s, co) = theta.sin_cos();
        Triangle { nodes, zone, area: 0.5 * two_area.abs(), grad, normal: [co, s] }
    }

    /// Number of axial nodes.
    pub fn n_z(&self) -> usize {
        self.z.len()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn film() -> SqueezeFilm {
        SqueezeFilm::centre_grooved(0.0635, 0.254e-3, 0.0635, 0.0127, 20.0, 3e-3, 785.0, (24, 4, 2))
    }

    /// The triangles tile the unwrapped film exactly and the force weights
    /// integrate the normal: ∫ cos²θ dA = π R L, ∫ cos θ dA = 0.
    #[test]
    fn triangles_tile_the_film_and_weights_integrate_the_normal() {
        let f = film();
        let m = FilmMesh::new(&f);
        let area: f64 = m.triangles.iter().map(|t| t.area).sum();
        let exact = 2.0 * PI * f.radius * f.length();
        assert!((area - exact).abs() < 1e-12 * exact, "{area} vs {exact}");
        // Pressure p = cos θ at every node.
        let mut fy = 0.0;
        let mut fz = 0.0;
        for i in 0..m.n_theta {
            let th = 2.0 * PI * i as f64 / m.n_theta as f64;
            for k in 0..m.n_z() {
                let w = m.force_weight[i * m.n_z() + k];
                fy += th.cos() * w[0];
                fz += th.cos() * w[1];
            }
        }
        let expected = PI * f.radius * f.length();
        assert!((fy - expected).abs() < 0.01 * expected, "{fy} vs {expected}");
        assert!(fz.abs() < 1e-12 * expected);
        assert_eq!(m.n_unknowns, 24 * (m.n_z() - 2));
        assert_eq!(m.n_z(), 4 + 2 + 4 + 1);
    }
}
