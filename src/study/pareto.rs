//! Non-dominated sorting (Deb et al. 2002, "fast non-dominated sort") of
//! designs on two or more objectives.

/// Whether `a` dominates `b` (all objectives to be minimised): no worse in
/// every objective and better in at least one.
pub fn dominates(a: &[f64], b: &[f64]) -> bool {
    a.iter().zip(b).all(|(x, y)| x <= y) && a.iter().zip(b).any(|(x, y)| x < y)
}

/// Pareto rank of each point (0 = non-dominated front), all objectives minimised.
pub fn ranks(points: &[Vec<f64>]) -> Vec<usize> {
    let n = points.len();
    let mut dominated_by_count = vec![0usize; n];
    let mut dominates_list: Vec<Vec<usize>> = vec![Vec::new(); n];
    for i in 0..n {
        for j in (i + 1)..n {
            if dominates(&points[i], &points[j]) {
                dominates_list[i].push(j);
                dominated_by_count[j] += 1;
            } else if dominates(&points[j], &points[i]) {
                dominates_list[j].push(i);
                dominated_by_count[i] += 1;
            }
        }
    }
    let mut rank = vec![usize::MAX; n];
    let mut front: Vec<usize> = (0..n).filter(|&i| dominated_by_count[i] == 0).collect();
    let mut r = 0;
    while !front.is_empty() {
        let mut next = Vec::new();
        for &i in &front {
            rank[i] = r;
            for &j in &dominates_list[i] {
                dominated_by_count[j] -= 1;
                if dominated_by_count[j] == 0 {
                    next.push(j);
                }
            }
        }
        front = next;
        r += 1;
    }
    rank
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};

    /// Brute force: rank = length of the longest chain of dominating points above it.
    fn brute_force(points: &[Vec<f64>]) -> Vec<usize> {
        let n = points.len();
        let mut rank = vec![0; n];
        // Iterate to a fixed point: rank(i) = 1 + max rank of any dominator.
        for _ in 0..n {
            for i in 0..n {
                let r = (0..n).filter(|&j| dominates(&points[j], &points[i])).map(|j| rank[j] + 1).max().unwrap_or(0);
                rank[i] = r;
            }
        }
        rank
    }

    #[test]
    fn matches_brute_force_on_random_points_with_ties() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(3);
        for trial in 0..50 {
            let n = 5 + trial % 30;
            // Coarse integer grid: many ties and duplicates.
            let pts: Vec<Vec<f64>> = (0..n).map(|_| vec![rng.gen_range(0..6) as f64, rng.gen_range(0..6) as f64]).collect();
            assert_eq!(ranks(&pts), brute_force(&pts), "{pts:?}");
        }
    }

    #[test]
    fn equal_points_are_both_on_the_front() {
        let pts = vec![vec![1.0, 1.0], vec![1.0, 1.0], vec![2.0, 2.0], vec![0.0, 3.0]];
        assert_eq!(ranks(&pts), vec![0, 0, 1, 0]);
    }
}

use serde::Serialize;

use super::aggregate::DesignResult;
use super::metrics::Metric;
use super::spec::Sense;

/// A design placed on the Pareto plot.
#[derive(Debug, Clone, Serialize)]
pub struct ParetoEntry {
    pub design: DesignResult,
    pub x: Option<f64>,
    pub y: Option<f64>,
    /// Rank among the feasible designs (0 = the front); `None` if infeasible.
    pub rank: Option<usize>,
    pub on_front: bool,
}

/// Ranks the feasible designs on (x, y) with the given senses; infeasible and
/// incomplete designs are returned unranked.
pub fn front(designs: &[DesignResult], x: (Metric, Sense), y: (Metric, Sense)) -> Vec<ParetoEntry> {
    let signed = |v: f64, s: Sense| if s == Sense::Minimize { v } else { -v };
    let feasible: Vec<usize> = designs
        .iter()
        .enumerate()
        .filter(|(_, d)| d.feasible && d.metrics.get(x.0).is_some() && d.metrics.get(y.0).is_some())
        .map(|(i, _)| i)
        .collect();
    let pts: Vec<Vec<f64>> = feasible
        .iter()
        .map(|&i| vec![signed(designs[i].metrics.get(x.0).unwrap(), x.1), signed(designs[i].metrics.get(y.0).unwrap(), y.1)])
        .collect();
    let r = ranks(&pts);
    designs
        .iter()
        .enumerate()
        .map(|(i, d)| {
            let rank = feasible.iter().position(|&k| k == i).map(|p| r[p]);
            ParetoEntry { design: d.clone(), x: d.metrics.get(x.0), y: d.metrics.get(y.0), rank, on_front: rank == Some(0) }
        })
        .collect()
}
