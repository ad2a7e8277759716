//! Inner-race segment damage during a drop (section 2.4): the race is cut
//! into `n_segments`; a segment carries the orthogonal shear τ0 of the ball
//! over it (eq. 41, eqs. 37–39), and its stress history is kept as turning
//! points only. At the end each segment's history is rainflow-counted and
//! summed by Miner's rule; the bearing's life is the weakest segment's.
//!
//! **Sign of the orthogonal shear.** τ_yz at the depth z0 is antisymmetric
//! about the contact centre: +τ0 ahead of the ball, −τ0 behind it (Lundberg &
//! Palmgren 1947; Harris, *Rolling Bearing Analysis*, ch. 23: the orthogonal
//! shear *range* of a ball pass is 2τ0). So a segment carries +τ while the ball
//! is over its first half and −τ over its second half (in the direction of
//! increasing race-frame angle; the direction is immaterial to rainflow), and
//! one pass counts as one cycle of range 2τ0, amplitude τ0. This needs at
//! least one accepted step in each half of a segment's pass (with DOPRI5 on the
//! shipped cases, about 14).

use serde::Serialize;

use crate::model::bearing::{AuxBearing, BallBearing, BallLoad};

use super::miner::miner_damage;
use super::rainflow::{Cycle, rainflow};

/// Life results of one bearing for one drop.
///
/// One **drop** is the simulated span: the fall and the rotor running on the
/// AB for `drop_duration_s` (the case's `drop.duration_s`). Damage grows with
/// that span, so lives of runs with different durations are not comparable.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DamageReport {
    /// Drops to failure of the weakest segment, 1/D (eq. 43), with the
    /// case's S–N curve (uncalibrated unless the case changes the curve itself).
    pub fatigue_life_drops: f64,
    /// The same with the case's calibrated coefficient, when it sets one.
    pub fatigue_life_drops_calibrated: Option<f64>,
    /// Simulated span the damage was accumulated over (one drop), s.
    pub drop_duration_s: f64,
    /// Damage per drop of the weakest segment, D (eq. 42).
    pub damage_per_drop: f64,
    pub worst_segment: usize,
    /// Largest orthogonal sub-surface shear τ0 over the drop, Pa.
    pub max_subsurface_shear_pa: f64,
    /// Largest surface shear μσ_max (eq. 40), Pa.
    pub max_surface_shear_pa: f64,
    /// Rainflow cycles of the weakest segment.
    pub worst_segment_cycles: Vec<Cycle>,
    /// Turning points (t, τ) of the weakest segment's signed stress history.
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
        AuxBearing::Ball(b) => Some(Box::new(InnerRaceDamage::new(b))),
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

/// Damage of a ball AB's inner race, segment by segment (eq. 41).
pub struct InnerRaceDamage {
    fatigue: crate::model::bearing::FatigueSettings,
    bearing: BallBearing,
    /// τ0 per N^(1/3) of ball load: τ0 = c Q^(1/3) for a contact of fixed shape.
    shear_per_cbrt_load: f64,
    surface_per_cbrt_load: f64,
    segments: Vec<SegmentHistory>,
    loaded: Vec<bool>,
    now: Vec<f64>,
    max_shear: f64,
    max_surface: f64,
    last_t: f64,
}

impl InnerRaceDamage {
    pub fn new(bearing: &BallBearing) -> Self {
        let n = bearing.fatigue.n_segments;
        let unit = bearing.inner_contact.under_load(1.0);
        Self {
            fatigue: bearing.fatigue,
            shear_per_cbrt_load: unit.orthogonal_shear,
            surface_per_cbrt_load: bearing.fatigue.surface_friction * unit.max_pressure,
            segments: vec![SegmentHistory::default(); n],
            loaded: vec![false; n],
            now: vec![0.0; n],
            max_shear: 0.0,
            max_surface: 0.0,
            last_t: 0.0,
            bearing: bearing.clone(),
        }
    }

    /// Records the ball loads at time `t` with the inner race turned by
    /// `race_angle` (rad): each loaded ball puts its signed τ0 on the segment
    /// under it, in the race's own frame (eq. 41, module docs).
    pub fn record(&mut self, t: f64, race_angle: f64, loads: &[BallLoad]) {
        let n = self.segments.len();
        let width = 2.0 * std::f64::consts::PI / n as f64;
        self.now.fill(0.0);
        for l in loads {
            if l.inner <= 0.0 {
                continue;
            }
            let tau = self.shear_per_cbrt_load * l.inner.cbrt();
            self.max_shear = self.max_shear.max(tau);
            self.max_surface = self.max_surface.max(self.surface_per_cbrt_load * l.inner.cbrt());
            let rel = (l.angle - race_angle).rem_euclid(2.0 * std::f64::consts::PI) / width;
            let k = (rel as usize).min(n - 1);
            let signed = if rel - (k as f64) < 0.5 { tau } else { -tau };
            if signed.abs() > self.now[k].abs() {
                self.now[k] = signed;
            }
        }
        for k in 0..n {
            if self.now[k] != 0.0 || self.loaded[k] {
                self.segments[k].push(t, self.now[k]);
            }
            self.loaded[k] = self.now[k] != 0.0;
        }
        self.last_t = t;
    }

    /// Rainflow and Miner per segment; the weakest segment's life.
    pub fn report(&self) -> DamageReport {
        let curve = self.fatigue.curve;
        let calibrated = self.fatigue.calibrated_coefficient_pa.map(|c| curve.with_coefficient(c));
        let mut worst = (0usize, 0.0f64, Vec::new(), 0.0f64);
        for (k, s) in self.segments.iter().enumerate() {
            let mut values: Vec<f64> = vec![0.0];
            values.extend(s.points.iter().map(|p| p.1));
            values.push(0.0);
            let cycles = rainflow(&values);
            let d = miner_damage(&cycles, &curve).damage;
            if d > worst.1 || k == 0 {
                let d_cal = calibrated.map_or(0.0, |c| miner_damage(&cycles, &c).damage);
                worst = (k, d, cycles, d_cal);
            }
        }
        let life = |d: f64| if d > 0.0 { 1.0 / d } else { f64::INFINITY };
        DamageReport {
            fatigue_life_drops: life(worst.1),
            fatigue_life_drops_calibrated: calibrated.map(|_| life(worst.3)),
            drop_duration_s: self.last_t,
            damage_per_drop: worst.1,
            worst_segment: worst.0,
            max_subsurface_shear_pa: self.max_shear,
            max_surface_shear_pa: self.max_surface,
            worst_segment_history: self.segments[worst.0].points.clone(),
            worst_segment_cycles: worst.2,
        }
    }
}

impl DamageTracker for InnerRaceDamage {
    fn update(&mut self, t: f64, x: &[f64]) {
        let loads = self.bearing.ball_loads(x);
        self.record(t, x[5], &loads);
    }

    fn finish(self: Box<Self>) -> DamageReport {
        self.report()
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
