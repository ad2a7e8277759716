//! Space-filling designs of the unit box: the initial design of the Bayesian
//! optimiser and the Latin hypercube of studies.

use rand::Rng;

/// Latin hypercube of `n` points in `[0, 1]^d`: each axis cut into `n`
/// strata, one point per stratum, strata paired by random permutations.
pub fn latin_hypercube(n: usize, d: usize, rng: &mut impl Rng) -> Vec<Vec<f64>> {
    let columns: Vec<Vec<f64>> = (0..d)
        .map(|_| {
            let mut strata: Vec<usize> = (0..n).collect();
            for i in (1..n).rev() {
                strata.swap(i, rng.gen_range(0..=i));
            }
            strata.into_iter().map(|k| (k as f64 + rng.r#gen::<f64>()) / n as f64).collect()
        })
        .collect();
    (0..n).map(|i| columns.iter().map(|c| c[i]).collect()).collect()
}

/// The Latin hypercube among `tries` candidates with the largest smallest
/// pairwise distance (maximin): fewer clustered points for the same `n`.
pub fn maximin_latin_hypercube(n: usize, d: usize, tries: usize, rng: &mut impl Rng) -> Vec<Vec<f64>> {
    let min_distance = |p: &[Vec<f64>]| {
        let mut m = f64::INFINITY;
        for a in 0..p.len() {
            for b in 0..a {
                m = m.min(p[a].iter().zip(&p[b]).map(|(x, y)| (x - y).powi(2)).sum::<f64>());
            }
        }
        m
    };
    let mut best = latin_hypercube(n, d, rng);
    let mut score = min_distance(&best);
    for _ in 1..tries.max(1) {
        let c = latin_hypercube(n, d, rng);
        let s = min_distance(&c);
        if s > score {
            best = c;
            score = s;
        }
    }
    best
}
