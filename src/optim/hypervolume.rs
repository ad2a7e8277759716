//! The hypervolume indicator in two objectives (both minimised): the area
//! dominated by a point set and bounded by a reference point. It grows when
//! the front moves toward the ideal point or spreads along it, so it measures
//! multi-objective progress with one number.

/// Area dominated by `points` inside the box below `reference`. Points that
/// do not dominate the reference contribute nothing.
pub fn hypervolume_2d(points: &[[f64; 2]], reference: [f64; 2]) -> f64 {
    let mut p: Vec<[f64; 2]> = points.iter().copied().filter(|q| q[0] < reference[0] && q[1] < reference[1]).collect();
    p.sort_by(|a, b| a[0].total_cmp(&b[0]).then(a[1].total_cmp(&b[1])));
    let mut area = 0.0;
    let mut ceiling = reference[1];
    for q in p {
        if q[1] < ceiling {
            area += (reference[0] - q[0]) * (ceiling - q[1]);
            ceiling = q[1];
        }
    }
    area
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rectangles_add_without_double_counting() {
        assert_eq!(hypervolume_2d(&[[1.0, 1.0]], [3.0, 3.0]), 4.0);
        // Two points: union of [0,11]x[1,11] and [1,11]x[0,11] = 110 + 10.
        assert_eq!(hypervolume_2d(&[[0.0, 1.0], [1.0, 0.0]], [11.0, 11.0]), 120.0);
        // A dominated point and one outside the reference change nothing.
        assert_eq!(hypervolume_2d(&[[0.0, 1.0], [1.0, 0.0], [2.0, 2.0], [12.0, -1.0]], [11.0, 11.0]), 120.0);
        assert_eq!(hypervolume_2d(&[], [1.0, 1.0]), 0.0);
    }

    #[test]
    fn dense_zdt1_front_approaches_the_analytic_area() {
        // f2 = 1 − √f1 on [0, 1]: HV = 121 − ∫(1 − √f) df = 121 − 1/3 for reference (11, 11).
        let front: Vec<[f64; 2]> = (0..=2000).map(|i| i as f64 / 2000.0).map(|f| [f, 1.0 - f.sqrt()]).collect();
        let hv = hypervolume_2d(&front, [11.0, 11.0]);
        assert!((hv - (121.0 - 1.0 / 3.0)).abs() < 1e-3, "{hv}");
    }
}
