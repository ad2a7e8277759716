//! Inner-race segment damage during a drop (section 2.4): the race is cut
//! into `n_segments`; a segment carries the orthogonal shear τ0 of the ball
//! over it (eq. 41, eqs. 37–39), and its stress history is kept as turning
//! points only. At the end each segment's history is rainflow-counted and
//! summed by Miner's rule; the bearing's life is the weakest segment's.

use serde::Serialize;

use crate::model::bearing::{AuxBearing, BallBearing};

use super::miner::miner_damage;
use super::rainflow::{Cycle, rainflow};
use super::sn_curve::ShearSnCurve;

/// Life results of one bearing for one drop.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DamageReport {
    /// Drops to failure of the weakest segment, 1/D (eq. 43).
    pub fatigue_life_drops: f64,
    /// Damage per drop of the weakest segment, D (eq. 42).
    pub damage_per_drop: f64,
    pub worst_segment: usize,
    /// Largest orthogonal sub-surface shear τ0 over the drop, Pa.
    pub max_subsurface_shear_pa: f64,
    /// Largest surface shear μσ_max (eq. 40), Pa.
    pub max_surface_shear_pa: f64,
    /// Rainflow cycles of the weakest segment.
    pub worst_segment_cycles: Vec<Cycle>,
    /// Turning points (t, τ) of the weakest segment's stress history.
    pub worst_segment_history: Vec<(f64, f64)>,
}

/// Sees every accepted step of a drop and accumulates a bearing's damage.
pub trait DamageTracker: Send {
    /// `x`: the bearing's own states at time `t`.
    fn update(&mut self, t: f64, x: &[f64]);
    fn finish(self: Box<Self>) -> DamageReport;
}

/// The damage tracker of a bearing type that has a fatigue model.
pub fn damage_tracker(bearing: &AuxBearing) -> Option<Box<dyn DamageTracker>> {
    match bearing {
        AuxBearing::Ring(_) => None,
        AuxBearing::Ball(b) => Some(Box::new(InnerRaceDamage::new(b.clone()))),
    }
}

/// Turning-point history of one segment.
#[derive(Debug, Clone, Default)]
struct SegmentHistory {
    points: Vec<(f64, f64)>,
    rising: bool,
}

impl SegmentHistory {
    fn push(&mut self, t: f64, v: f64) {
        let n = self.points.len();
        if n == 0 {
            self.points.push((t, v));
            return;
        }
        let last = self.points[n - 1].1;
        if v == last {
            return;
        }
        let rising = v > last;
        if n >= 2 && rising == self.rising {
            self.points[n - 1] = (t, v);
        } else {
            self.points.push((t, v));
        }
        self.rising = rising;
    }
}

struct InnerRaceDamage {
    bearing: BallBearing,
    /// τ0 per N^(1/3) of ball load: τ0 = c Q^(1/3) for a contact of fixed shape.
    shear_per_cbrt_load: f64,
    surface_per_cbrt_load: f64,
    segments: Vec<SegmentHistory>,
    loaded: Vec<bool>,
    now: Vec<f64>,
    max_shear: f64,
    max_surface: f64,
}

impl InnerRaceDamage {
    fn new(bearing: BallBearing) -> Self {
        let n = bearing.fatigue.n_segments;
        let unit = bearing.inner_contact.under_load(1.0);
        Self {
            shear_per_cbrt_load: unit.orthogonal_shear,
            surface_per_cbrt_load: bearing.fatigue.surface_friction * unit.max_pressure,
            segments: vec![SegmentHistory::default(); n],
            loaded: vec![false; n],
            now: vec![0.0; n],
            max_shear: 0.0,
            max_surface: 0.0,
            bearing,
        }
    }
}

impl DamageTracker for InnerRaceDamage {
    fn update(&mut self, t: f64, x: &[f64]) {
        let n = self.segments.len();
        let race_angle = x[5];
        let width = 2.0 * std::f64::consts::PI / n as f64;
        self.now.fill(0.0);
        for l in self.bearing.ball_loads(x) {
            if l.inner <= 0.0 {
                continue;
            }
            let tau = self.shear_per_cbrt_load * l.inner.cbrt();
            self.max_shear = self.max_shear.max(tau);
            self.max_surface = self.max_surface.max(self.surface_per_cbrt_load * l.inner.cbrt());
            // Eq. (41): the segment under ball j, in the inner race's own frame.
            let rel = (l.angle - race_angle).rem_euclid(2.0 * std::f64::consts::PI);
            let k = ((rel / width) as usize).min(n - 1);
            self.now[k] = self.now[k].max(tau);
        }
        for k in 0..n {
            if self.now[k] > 0.0 || self.loaded[k] {
                self.segments[k].push(t, self.now[k]);
            }
            self.loaded[k] = self.now[k] > 0.0;
        }
    }

    fn finish(self: Box<Self>) -> DamageReport {
        let f = self.bearing.fatigue;
        let curve = ShearSnCurve {
            coefficient_pa: f.sn_coefficient_pa,
            exponent: f.sn_exponent,
            endurance_limit_pa: f.sn_endurance_limit_pa,
        };
        let mut worst = (0usize, 0.0f64, Vec::new());
        for (k, s) in self.segments.iter().enumerate() {
            let mut values: Vec<f64> = vec![0.0];
            values.extend(s.points.iter().map(|p| p.1));
            values.push(0.0);
            let cycles = rainflow(&values);
            let d = miner_damage(&cycles, &curve).damage;
            if d > worst.1 || k == 0 {
                worst = (k, d, cycles);
            }
        }
        DamageReport {
            fatigue_life_drops: if worst.1 > 0.0 { 1.0 / worst.1 } else { f64::INFINITY },
            damage_per_drop: worst.1,
            worst_segment: worst.0,
            max_subsurface_shear_pa: self.max_shear,
            max_surface_shear_pa: self.max_surface,
            worst_segment_history: self.segments[worst.0].points.clone(),
            worst_segment_cycles: worst.2,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn turning_point_history_keeps_only_extremes() {
        let mut h = SegmentHistory::default();
        for (i, v) in [0.0, 1.0, 2.0, 3.0, 2.0, 1.0, 0.0, 0.0, 1.0].iter().enumerate() {
            h.push(i as f64, *v);
        }
        let vals: Vec<f64> = h.points.iter().map(|p| p.1).collect();
        assert_eq!(vals, vec![0.0, 3.0, 0.0, 1.0]);
    }
}
