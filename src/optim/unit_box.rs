//! The unit box [0, 1]^d every method searches: keeping points inside it,
//! the seeded random streams points are drawn from, and space-filling
//! designs (the Bayesian optimiser's initial design, studies' Latin hypercube).

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// `x` clamped into the box (a NaN coordinate goes to the centre).
pub fn clamp(x: &[f64]) -> Vec<f64> {
    x.iter().map(|v| if v.is_nan() { 0.5 } else { v.clamp(0.0, 1.0) }).collect()
}

/// Random stream `stream` of `seed`: proposals draw from the stream named by
/// their evaluation index, so a replay draws the same numbers.
pub fn stream(seed: u64, stream: u64) -> ChaCha8Rng {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    rng.set_stream(stream);
    rng
}

/// `k` uniform points.
pub fn uniform(k: usize, d: usize, rng: &mut impl Rng) -> Vec<Vec<f64>> {
    (0..k).map(|_| (0..d).map(|_| rng.r#gen::<f64>()).collect()).collect()
}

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
