//! The search space of an optimisation: continuous variables in the unit
//! box, optionally one categorical variable (the damper type) under whose
//! choices some continuous variables are active, and optionally fidelity
//! levels with their costs (cheap screening simulations, the truth last).
//!
//! The optimisers see a point as one vector in [0, 1]^w:
//! `[u_0 … u_{d−1}, choice, level]`, where the choice coordinate is present
//! only with a categorical variable and the level coordinate only with two
//! or more fidelities. Choice k of m sits at (k + ½)/m and level l of L at
//! (l + ½)/L, so the generic unit-box machinery (clamping, random and Latin
//! hypercube designs) stays valid; [`Space::decode`] reads them back.

use serde::Serialize;

/// What is searched.
#[derive(Debug, Clone, PartialEq, Serialize, Default)]
pub struct Space {
    /// Continuous variables.
    pub continuous: usize,
    /// Per choice of the categorical variable, which continuous variables are
    /// active under it; empty: no categorical variable.
    pub choices: Vec<Vec<bool>>,
    /// Cost of one evaluation at each fidelity level, the truth last; empty
    /// or one level: single fidelity (cost 1 per evaluation).
    pub costs: Vec<f64>,
}

/// A point of the space, decoded.
#[derive(Debug, Clone, PartialEq)]
pub struct Point {
    /// Every continuous variable; inactive ones at the box centre.
    pub u: Vec<f64>,
    pub choice: Option<usize>,
    /// Fidelity level (0 with a single fidelity).
    pub level: usize,
}

/// Where an inactive continuous variable sits.
pub const INACTIVE: f64 = 0.5;

impl Space {
    /// Only continuous variables at one fidelity.
    pub fn continuous(d: usize) -> Self {
        Self { continuous: d, choices: Vec::new(), costs: Vec::new() }
    }

    pub fn categorical(&self) -> bool {
        !self.choices.is_empty()
    }

    pub fn levels(&self) -> usize {
        self.costs.len().max(1)
    }

    pub fn multi_fidelity(&self) -> bool {
        self.levels() > 1
    }

    /// The truth level.
    pub fn top(&self) -> usize {
        self.levels() - 1
    }

    /// Length of the optimiser's vector.
    pub fn width(&self) -> usize {
        self.continuous + usize::from(self.categorical()) + usize::from(self.multi_fidelity())
    }

    /// Cost of one evaluation at `level`.
    pub fn cost(&self, level: usize) -> f64 {
        self.costs.get(level).copied().unwrap_or(1.0)
    }

    /// Whether continuous variable `j` is active under `choice`.
    pub fn active(&self, choice: Option<usize>, j: usize) -> bool {
        match choice {
            Some(c) => self.choices.get(c).is_none_or(|a| a.get(j).copied().unwrap_or(true)),
            None => true,
        }
    }

    /// Indices of the continuous variables active under `choice`.
    pub fn active_dims(&self, choice: Option<usize>) -> Vec<usize> {
        (0..self.continuous).filter(|&j| self.active(choice, j)).collect()
    }

    fn index(v: f64, n: usize) -> usize {
        ((v.clamp(0.0, 1.0) * n as f64).floor() as usize).min(n - 1)
    }

    /// The point a vector encodes; inactive variables are moved to the centre.
    pub fn decode(&self, x: &[f64]) -> Point {
        let mut at = self.continuous;
        let choice = self.categorical().then(|| {
            at += 1;
            Self::index(x[at - 1], self.choices.len())
        });
        let level = if self.multi_fidelity() { Self::index(x[at], self.levels()) } else { 0 };
        let u = (0..self.continuous).map(|j| if self.active(choice, j) { x[j] } else { INACTIVE }).collect();
        Point { u, choice, level }
    }

    /// The vector of a point.
    pub fn encode(&self, p: &Point) -> Vec<f64> {
        let mut x: Vec<f64> = (0..self.continuous).map(|j| if self.active(p.choice, j) { p.u[j] } else { INACTIVE }).collect();
        if self.categorical() {
            x.push((p.choice.unwrap_or(0) as f64 + 0.5) / self.choices.len() as f64);
        }
        if self.multi_fidelity() {
            x.push((p.level as f64 + 0.5) / self.levels() as f64);
        }
        x
    }

    /// The same vector at another fidelity level.
    pub fn at_level(&self, x: &[f64], level: usize) -> Vec<f64> {
        let mut p = self.decode(x);
        p.level = level;
        self.encode(&p)
    }

    /// A surrogate's input: the continuous variables (inactive at the centre),
    /// then the choice index if categorical ([`super::kernel`]); no level.
    pub fn surrogate_input(&self, x: &[f64]) -> Vec<f64> {
        let p = self.decode(x);
        let mut v = p.u;
        if let Some(c) = p.choice {
            v.push(c as f64);
        }
        v
    }

    /// Cost of evaluating the vector `x`.
    pub fn cost_of(&self, x: &[f64]) -> f64 {
        self.cost(self.decode(x).level)
    }

    /// Whether `x` is evaluated below the truth (a screening evaluation).
    pub fn screening(&self, x: &[f64]) -> bool {
        self.multi_fidelity() && self.decode(x).level < self.top()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn points_round_trip_and_inactive_variables_sit_at_the_centre() {
        let s = Space { continuous: 3, choices: vec![vec![false, false, false], vec![true, false, true], vec![true, true, true]], costs: vec![1.0, 10.0] };
        assert_eq!(s.width(), 5);
        for choice in 0..3 {
            for level in 0..2 {
                let p = Point { u: vec![0.1, 0.9, 0.3], choice: Some(choice), level };
                let back = s.decode(&s.encode(&p));
                assert_eq!(back.choice, Some(choice));
                assert_eq!(back.level, level);
                for j in 0..3 {
                    assert_eq!(back.u[j], if s.active(Some(choice), j) { p.u[j] } else { INACTIVE });
                }
            }
        }
        // The ends of the unit interval decode to the first and last choice.
        assert_eq!(s.decode(&[0.0, 0.0, 0.0, 1.0, 0.0]).choice, Some(2));
        assert_eq!(s.decode(&[0.0, 0.0, 0.0, 0.0, 1.0]).level, 1);
        assert!(s.screening(&[0.0, 0.0, 0.0, 0.0, 0.2]) && !s.screening(&[0.0, 0.0, 0.0, 0.0, 0.7]));
        assert_eq!(s.surrogate_input(&s.encode(&Point { u: vec![0.1, 0.9, 0.3], choice: Some(1), level: 1 })), vec![0.1, 0.5, 0.3, 1.0]);
        let plain = Space::continuous(2);
        assert_eq!((plain.width(), plain.cost_of(&[0.3, 0.3]), plain.screening(&[0.3, 0.3])), (2, 1.0, false));
    }
}
