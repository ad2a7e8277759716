//! The sleeve's cross-section as a structured ring mesh (Figs. 64–65):
//! `n_radial` layers of `n_circumferential` quadrilaterals between the bore
//! (radius a) and the outer surface (radius b).

/// A structured mesh of a ring. Node `(i, j)` sits at radius index `i`
/// (0 at the bore) and angle index `j` (counter-clockwise from +y).
#[derive(Debug, Clone, PartialEq)]
pub struct RingMesh {
    pub inner_radius: f64,
    pub outer_radius: f64,
    pub n_radial: usize,
    pub n_circumferential: usize,
    /// Node coordinates (y, z), m.
    pub nodes: Vec<[f64; 2]>,
    /// Element connectivity, counter-clockwise in (r, θ): local nodes 1–4 are
    /// (bore side, θ_j), (outer side, θ_j), (outer side, θ_j+1), (bore side, θ_j+1),
    /// so edge 4–1 lies on the inner face of the element, the face eq. (99) convects on.
    pub elements: Vec<[usize; 4]>,
}

impl RingMesh {
    /// The ring a < r < b meshed `n_radial × n_circumferential`.
    pub fn new(inner_radius: f64, outer_radius: f64, n_radial: usize, n_circumferential: usize) -> Result<Self, String> {
        if !(inner_radius > 0.0 && outer_radius > inner_radius) {
            return Err(format!("the ring needs 0 < inner radius < outer radius, got {inner_radius} and {outer_radius} m"));
        }
        if n_radial < 1 || n_circumferential < 3 {
            return Err(format!(
                "the mesh needs at least 1 radial layer and 3 circumferential elements, got {n_radial} × {n_circumferential}"
            ));
        }
        let mut nodes = Vec::with_capacity((n_radial + 1) * n_circumferential);
        for i in 0..=n_radial {
            let r = inner_radius + (outer_radius - inner_radius) * i as f64 / n_radial as f64;
            for j in 0..n_circumferential {
                let theta = 2.0 * std::f64::consts::PI * j as f64 / n_circumferential as f64;
                nodes.push([r * theta.cos(), r * theta.sin()]);
            }
        }
        let id = |i: usize, j: usize| i * n_circumferential + j % n_circumferential;
        let mut elements = Vec::with_capacity(n_radial * n_circumferential);
        for i in 0..n_radial {
            for j in 0..n_circumferential {
                elements.push([id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1)]);
            }
        }
        Ok(Self { inner_radius, outer_radius, n_radial, n_circumferential, nodes, elements })
    }

    pub fn n_nodes(&self) -> usize {
        self.nodes.len()
    }

    /// Node index of radius index `i`, angle index `j`.
    pub fn node(&self, i: usize, j: usize) -> usize {
        i * self.n_circumferential + j % self.n_circumferential
    }

    /// The bore's nodes, counter-clockwise from +y (the contact surface).
    pub fn bore_nodes(&self) -> Vec<usize> {
        (0..self.n_circumferential).map(|j| self.node(0, j)).collect()
    }

    /// The outer surface's nodes (on the support springs, Fig. 64).
    pub fn outer_nodes(&self) -> Vec<usize> {
        (0..self.n_circumferential).map(|j| self.node(self.n_radial, j)).collect()
    }

    /// The bore's element edges as node pairs (local edge 4–1 of the first layer).
    pub fn bore_edges(&self) -> Vec<[usize; 2]> {
        self.elements[..self.n_circumferential].iter().map(|e| [e[3], e[0]]).collect()
    }

    /// The outer surface's element edges as node pairs (local edge 2–3 of the last layer).
    pub fn outer_edges(&self) -> Vec<[usize; 2]> {
        let first = (self.n_radial - 1) * self.n_circumferential;
        self.elements[first..].iter().map(|e| [e[1], e[2]]).collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The mesh covers the annulus: element areas sum to the polygonal ring's
    /// area, and every element is counter-clockwise.
    #[test]
    fn the_mesh_tiles_the_ring_counter_clockwise() {
        let m = RingMesh::new(0.04, 0.075, 10, 50).unwrap();
        assert_eq!(m.n_nodes(), 11 * 50);
        assert_eq!(m.elements.len(), 500);
        let area = |e: &[usize; 4]| {
            let p: Vec<[f64; 2]> = e.iter().map(|&n| m.nodes[n]).collect();
            0.5 * (0..4).map(|k| p[k][0] * p[(k + 1) % 4][1] - p[(k + 1) % 4][0] * p[k][1]).sum::<f64>()
        };
        assert!(m.elements.iter().all(|e| area(e) > 0.0));
        let total: f64 = m.elements.iter().map(area).sum();
        let polygon = |r: f64| 0.5 * 50.0 * r * r * (2.0 * std::f64::consts::PI / 50.0).sin();
        assert!((total - (polygon(0.075) - polygon(0.04))).abs() < 1e-12);
        assert_eq!(m.bore_edges().len(), 50);
        assert!(RingMesh::new(0.05, 0.04, 2, 8).is_err());
        assert!(RingMesh::new(0.04, 0.05, 0, 8).is_err());
    }
}
