//! The 4-node isoparametric quadrilateral: bilinear shape functions on the
//! square (ξ, η) ∈ [−1, 1]², their derivatives, and 2 × 2 Gauss quadrature
//! (eqs. 84–85, 95–98).

/// Gauss points and weights of the 2 × 2 rule (exact for the bilinear element's stiffness).
pub const GAUSS_2X2: [([f64; 2], f64); 4] = {
    const G: f64 = 0.577_350_269_189_625_8; // 1/√3
    [([-G, -G], 1.0), ([G, -G], 1.0), ([G, G], 1.0), ([-G, G], 1.0)]
};

/// Natural coordinates of the local nodes 1–4.
const CORNERS: [[f64; 2]; 4] = [[-1.0, -1.0], [1.0, -1.0], [1.0, 1.0], [-1.0, 1.0]];

/// Shape functions N_k(ξ, η) = ¼(1 + ξ ξ_k)(1 + η η_k).
pub fn shape(p: [f64; 2]) -> [f64; 4] {
    CORNERS.map(|c| 0.25 * (1.0 + p[0] * c[0]) * (1.0 + p[1] * c[1]))
}

/// At natural point `p` of the element with corners `x`: the shape functions,
/// their derivatives in (y, z) (the rows of H_x, H_y), and det J.
pub struct PointValues {
    pub n: [f64; 4],
    pub dn_dy: [f64; 4],
    pub dn_dz: [f64; 4],
    pub det_j: f64,
}

pub fn at(x: &[[f64; 2]; 4], p: [f64; 2]) -> PointValues {
    let dn_dxi = CORNERS.map(|c| 0.25 * c[0] * (1.0 + p[1] * c[1]));
    let dn_deta = CORNERS.map(|c| 0.25 * c[1] * (1.0 + p[0] * c[0]));
    // J = ∂(y, z)/∂(ξ, η).
    let mut j = [[0.0; 2]; 2];
    for k in 0..4 {
        j[0][0] += dn_dxi[k] * x[k][0];
        j[0][1] += dn_dxi[k] * x[k][1];
        j[1][0] += dn_deta[k] * x[k][0];
        j[1][1] += dn_deta[k] * x[k][1];
    }
    let det_j = j[0][0] * j[1][1] - j[0][1] * j[1][0];
    let mut dn_dy = [0.0; 4];
    let mut dn_dz = [0.0; 4];
    for k in 0..4 {
        dn_dy[k] = (j[1][1] * dn_dxi[k] - j[0][1] * dn_deta[k]) / det_j;
        dn_dz[k] = (-j[1][0] * dn_dxi[k] + j[0][0] * dn_deta[k]) / det_j;
    }
    PointValues { n: shape(p), dn_dy, dn_dz, det_j }
}

/// ∫ NᵀN dΩ over the element (2 × 2 Gauss): the shape of its consistent mass
/// (eq. 85) and heat capacity (eq. 98), m².
pub fn shape_product_integral(x: &[[f64; 2]; 4]) -> [[f64; 4]; 4] {
    let mut m = [[0.0; 4]; 4];
    for &(p, w) in &GAUSS_2X2 {
        let v = at(x, p);
        for a in 0..4 {
            for b in 0..4 {
                m[a][b] += w * v.det_j * v.n[a] * v.n[b];
            }
        }
    }
    m
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Partition of unity, and the derivatives reproduce a linear field exactly
    /// on a distorted element.
    #[test]
    fn shape_functions_reproduce_linear_fields() {
        let x = [[0.0, 0.0], [2.0, 0.3], [2.4, 1.9], [-0.2, 1.5]];
        for &(p, _) in &GAUSS_2X2 {
            let v = at(&x, p);
            assert!((v.n.iter().sum::<f64>() - 1.0).abs() < 1e-15);
            let field = |q: [f64; 2]| 3.0 * q[0] - 2.0 * q[1] + 0.5;
            let (gy, gz): (f64, f64) = (0..4).fold((0.0, 0.0), |(a, b), k| (a + v.dn_dy[k] * field(x[k]), b + v.dn_dz[k] * field(x[k])));
            assert!((gy - 3.0).abs() < 1e-12 && (gz + 2.0).abs() < 1e-12, "{gy} {gz}");
            assert!(v.det_j > 0.0);
        }
    }
}
