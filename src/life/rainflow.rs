//! Rainflow cycle counting per ASTM E1049-85 (section 5.4.4, "rainflow
//! counting"), incremental so a long history is never stored: only the
//! turning points still open sit on the stack.

use serde::Serialize;

/// A counted cycle: range, mean and count (1 for a full cycle, 0.5 for a half).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Cycle {
    pub range: f64,
    pub mean: f64,
    pub count: f64,
}

/// Incremental rainflow counter. Feed values with [`RainflowCounter::push`];
/// [`RainflowCounter::finish`] counts the residue as half cycles.
#[derive(Debug, Clone, Default)]
pub struct RainflowCounter {
    /// Open turning points (the standard's stack).
    stack: Vec<f64>,
    /// Last value seen and the direction of travel (+1 rising, −1 falling, 0 unknown).
    last: Option<f64>,
    direction: i8,
    cycles: Vec<Cycle>,
}

impl RainflowCounter {
    pub fn new() -> Self {
        Self::default()
    }

    /// Adds one sample of the load history.
    pub fn push(&mut self, value: f64) {
        let Some(last) = self.last else {
            self.last = Some(value);
            return;
        };
        if value == last {
            return;
        }
        let dir: i8 = if value > last { 1 } else { -1 };
        if self.direction == 0 {
            // The first sample is a turning point.
            self.turning_point(last);
        } else if dir != self.direction {
            self.turning_point(last);
        }
        self.direction = dir;
        self.last = Some(value);
    }

    /// ASTM E1049-85 5.4.4: compare the last range X with the previous one Y.
    fn turning_point(&mut self, p: f64) {
        self.stack.push(p);
        while self.stack.len() >= 3 {
            let n = self.stack.len();
            let x = (self.stack[n - 1] - self.stack[n - 2]).abs();
            let y = (self.stack[n - 2] - self.stack[n - 3]).abs();
            if x < y {
                break;
            }
            let (a, b) = (self.stack[n - 3], self.stack[n - 2]);
            if n == 3 {
                // Y contains the starting point: half a cycle, drop the start.
                self.cycles.push(Cycle { range: y, mean: 0.5 * (a + b), count: 0.5 });
                self.stack.remove(0);
            } else {
                self.cycles.push(Cycle { range: y, mean: 0.5 * (a + b), count: 1.0 });
                let last = self.stack[n - 1];
                self.stack.truncate(n - 3);
                self.stack.push(last);
            }
        }
    }

    /// Cycles counted so far (the residue not included).
    pub fn cycles(&self) -> &[Cycle] {
        &self.cycles
    }

    /// Hands over the cycles counted since the last call, so that a long
    /// history is summed as it goes and nothing but the open stack is kept.
    pub fn drain_cycles(&mut self) -> std::vec::Drain<'_, Cycle> {
        self.cycles.drain(..)
    }

    /// Ends the history: the last value is a turning point, and every range
    /// left on the stack counts as half a cycle.
    pub fn finish(mut self) -> Vec<Cycle> {
        if let Some(last) = self.last {
            if self.direction != 0 {
                self.turning_point(last);
            }
        }
        for w in self.stack.windows(2) {
            self.cycles.push(Cycle { range: (w[1] - w[0]).abs(), mean: 0.5 * (w[0] + w[1]), count: 0.5 });
        }
        self.cycles
    }

    /// Number of values held (bounded by the number of open turning points).
    pub fn held(&self) -> usize {
        self.stack.len()
    }
}

/// Rainflow cycles of a whole history.
pub fn rainflow(history: &[f64]) -> Vec<Cycle> {
    let mut c = RainflowCounter::new();
    for &v in history {
        c.push(v);
    }
    c.finish()
}

/// Peaks and valleys of a history (plateaus collapsed), first and last point included.
pub fn turning_points(history: &[f64]) -> Vec<f64> {
    let mut out: Vec<f64> = Vec::new();
    for &v in history {
        match out.len() {
            0 => out.push(v),
            1 => {
                if v != out[0] {
                    out.push(v)
                }
            }
            n => {
                let (a, b) = (out[n - 2], out[n - 1]);
                if v == b {
                    continue;
                }
                if (b - a) * (v - b) > 0.0 {
                    out[n - 1] = v;
                } else {
                    out.push(v);
                }
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Sums counts per range.
    fn histogram(cycles: &[Cycle]) -> Vec<(f64, f64)> {
        let mut h: Vec<(f64, f64)> = Vec::new();
        for c in cycles {
            match h.iter_mut().find(|(r, _)| (*r - c.range).abs() < 1e-12) {
                Some(e) => e.1 += c.count,
                None => h.push((c.range, c.count)),
            }
        }
        h.sort_by(|a, b| a.0.total_cmp(&b.0));
        h
    }

    #[test]
    fn astm_e1049_example() {
        // ASTM E1049-85, Fig. 6 / Table 4: A..I = −2, 1, −3, 5, −1, 3, −4, 4, −2.
        let cycles = rainflow(&[-2.0, 1.0, -3.0, 5.0, -1.0, 3.0, -4.0, 4.0, -2.0]);
        assert_eq!(histogram(&cycles), vec![(3.0, 0.5), (4.0, 1.5), (6.0, 0.5), (8.0, 1.0), (9.0, 0.5)]);
        let total: f64 = cycles.iter().map(|c| c.count).sum();
        assert_eq!(total, 4.0);
    }

    #[test]
    fn hand_counted_sequences() {
        // A single excursion 0 → 10 → 0: two half cycles of range 10.
        assert_eq!(histogram(&rainflow(&[0.0, 10.0, 0.0])), vec![(10.0, 1.0)]);
        // A small cycle inside a large one: 0, 10, 4, 6, 0 → full cycle of 2, half cycles 10, 10.
        let c = rainflow(&[0.0, 10.0, 4.0, 6.0, 0.0]);
        assert_eq!(histogram(&c), vec![(2.0, 1.0), (10.0, 1.0)]);
        let small = c.iter().find(|c| c.range == 2.0).unwrap();
        assert_eq!((small.mean, small.count), (5.0, 1.0));
        // Repeated ball passes over a segment: 0, s, 0, s, ... gives n cycles of range s.
        let mut h = vec![0.0];
        for _ in 0..5 {
            h.extend([2.0, 0.0]);
        }
        let total: f64 = rainflow(&h).iter().filter(|c| c.range == 2.0).map(|c| c.count).sum();
        assert_eq!(total, 5.0);
        // Residue: a monotone ramp is one half cycle.
        assert_eq!(rainflow(&[1.0, 2.0, 3.0]), vec![Cycle { range: 2.0, mean: 2.0, count: 0.5 }]);
        assert!(rainflow(&[3.0, 3.0]).is_empty());
    }

    #[test]
    fn incremental_counting_holds_only_open_turning_points() {
        let mut c = RainflowCounter::new();
        for i in 0..10_000 {
            c.push(if i % 2 == 0 { 0.0 } else { 1.0 + (i % 7) as f64 * 0.01 });
        }
        assert!(c.held() < 10, "{}", c.held());
        assert!(c.cycles().len() > 4000);
    }

    #[test]
    fn turning_points_collapse_ramps_and_plateaus() {
        assert_eq!(turning_points(&[0.0, 1.0, 2.0, 2.0, 1.0, 3.0, 3.0]), vec![0.0, 2.0, 1.0, 3.0]);
    }
}
