//! Inner-race segment damage during a drop (section 2.4): the race is cut
//! into `n_segments`; a segment carries the orthogonal shear τ0 of the ball
//! over it (eq. 41, eqs. 37–39). Each segment's history is rainflow-counted as
//! it comes (ASTM E1049, only the open turning points kept) and summed by
//! Miner's rule on the way, so memory does not grow with the drop's length (a
//! 100 s coast-down passes a segment ~10⁵ times); the first
//! [`KEPT_POINTS`] turning points and cycles of each segment are kept for the
//! plots. The bearing's life is the weakest segment's.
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

use super::miner::cycle_damage;
use super::rainflow::{Cycle, RainflowCounter};
use super::sn_curve::ShearSnCurve;

/// Turning points and cycles of each segment kept for the report and plots.
pub const KEPT_POINTS: usize = 20_000;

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
    /// Rainflow cycles of the weakest segment (the first [`KEPT_POINTS`]; the
    /// damage counts them all).
    pub worst_segment_cycles: Vec<Cycle>,
    /// Turning points (t, τ) of the weakest segment's signed stress history
    /// (the first [`KEPT_POINTS`]).
    pub worst_segment_history: Vec<(f64, f64)>,
    /// Whether the drop was long enough that the two lists above stop early.
    pub worst_segment_truncated: bool,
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
        AuxBearing::Ring(_) | AuxBearing::Sleeve(_) => None,
        AuxBearing::Ball(b) => Some(Box::new(InnerRaceDamage::new(b))),
    }
}

/// One segment's stress history: counted as it comes, the start kept.
#[derive(Debug, Clone)]
struct SegmentHistory {
    /// The first turning points (t, τ).
    points: Vec<(f64, f64)>,
    rising: bool,
    truncated: bool,
    counter: RainflowCounter,
    /// The first cycles counted.
    cycles: Vec<Cycle>,
    /// Miner sums with the case's curve and with the calibrated one.
    damage: f64,
    damage_calibrated: f64,
}

impl SegmentHistory {
    fn new() -> Self {
        // The race starts unloaded: the history begins at zero stress.
        let mut counter = RainflowCounter::new();
        counter.push(0.0);
        Self {
            points: Vec::new(),
            rising: false,
            truncated: false,
            counter,
            cycles: Vec::new(),
            damage: 0.0,
            damage_calibrated: 0.0,
        }
    }

    fn push(&mut self, t: f64, v: f64, curves: (&ShearSnCurve, Option<&ShearSnCurve>)) {
        self.counter.push(v);
        let closed: Vec<Cycle> = self.counter.drain_cycles().collect();
        self.count(closed, curves);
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
        } else if n < KEPT_POINTS {
            self.points.push((t, v));
        } else {
            self.truncated = true;
        }
        self.rising = rising;
    }

    /// Eqs. (42)–(43) on cycles as they close.
    fn count(&mut self, cycles: Vec<Cycle>, (curve, calibrated): (&ShearSnCurve, Option<&ShearSnCurve>)) {
        for c in cycles {
            self.damage += cycle_damage(&c, curve);
            if let Some(k) = calibrated {
                self.damage_calibrated += cycle_damage(&c, k);
            }
            if self.cycles.len() < KEPT_POINTS {
                self.cycles.push(c);
            } else {
                self.truncated = true;
            }
        }
    }

    /// Ends the history at zero stress and counts the residue as half cycles.
    fn finish(&mut self, curves: (&ShearSnCurve, Option<&ShearSnCurve>)) {
        let mut counter = std::mem::take(&mut self.counter);
        counter.push(0.0);
        let closed = counter.finish();
        self.count(closed, curves);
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
    /// Segments under a ball at the last record, and the signed τ0 of those
    /// under one now: only these see a new value, so a step costs the balls,
    /// not the segments (a few of the 100 by default are loaded at any time).
    loaded: Vec<usize>,
    touched: Vec<usize>,
    now: Vec<f64>,
    /// The ball loads of the last update (kept to reuse its memory).
    loads: Vec<BallLoad>,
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
            segments: vec![SegmentHistory::new(); n],
            loaded: Vec::new(),
            touched: Vec::new(),
            now: vec![0.0; n],
            loads: Vec::with_capacity(bearing.n_balls),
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
        for l in loads {
            if l.inner <= 0.0 {
                continue;
            }
            let cbrt_load = l.inner.cbrt();
            let tau = self.shear_per_cbrt_load * cbrt_load;
            self.max_shear = self.max_shear.max(tau);
            self.max_surface = self.max_surface.max(self.surface_per_cbrt_load * cbrt_load);
            let rel = (l.angle - race_angle).rem_euclid(2.0 * std::f64::consts::PI) / width;
            let k = (rel as usize).min(n - 1);
            let signed = if rel - (k as f64) < 0.5 { tau } else { -tau };
            if self.now[k] == 0.0 && signed != 0.0 {
                self.touched.push(k);
            }
            if signed.abs() > self.now[k].abs() {
                self.now[k] = signed;
            }
        }
        let curve = self.fatigue.curve;
        let calibrated = self.fatigue.calibrated_coefficient_pa.map(|c| curve.with_coefficient(c));
        let curves = (&curve, calibrated.as_ref());
        // Segments a ball has just left return to zero stress.
        for &k in &self.loaded {
            if self.now[k] == 0.0 {
                self.segments[k].push(t, 0.0, curves);
            }
        }
        for &k in &self.touched {
            self.segments[k].push(t, self.now[k], curves);
            self.now[k] = 0.0;
        }
        std::mem::swap(&mut self.loaded, &mut self.touched);
        self.touched.clear();
        self.last_t = t;
    }

    /// Closes every segment's history; the weakest segment's life.
    pub fn report(mut self) -> DamageReport {
        let curve = self.fatigue.curve;
        let calibrated = self.fatigue.calibrated_coefficient_pa.map(|c| curve.with_coefficient(c));
        for s in &mut self.segments {
            s.finish((&curve, calibrated.as_ref()));
        }
        let worst = (0..self.segments.len())
            .fold(0, |w, k| if self.segments[k].damage > self.segments[w].damage { k } else { w });
        let life = |d: f64| if d > 0.0 { 1.0 / d } else { f64::INFINITY };
        let s = std::mem::replace(&mut self.segments[worst], SegmentHistory::new());
        DamageReport {
            fatigue_life_drops: life(s.damage),
            fatigue_life_drops_calibrated: calibrated.map(|_| life(s.damage_calibrated)),
            drop_duration_s: self.last_t,
            damage_per_drop: s.damage,
            worst_segment: worst,
            max_subsurface_shear_pa: self.max_shear,
            max_surface_shear_pa: self.max_surface,
            worst_segment_history: s.points,
            worst_segment_cycles: s.cycles,
            worst_segment_truncated: s.truncated,
        }
    }
}

impl DamageTracker for InnerRaceDamage {
    fn update(&mut self, t: f64, x: &[f64]) {
        let mut loads = std::mem::take(&mut self.loads);
        self.bearing.ball_loads_into(x, &mut loads);
        self.record(t, x[5], &loads);
        self.loads = loads;
    }

    fn finish(self: Box<Self>) -> DamageReport {
        (*self).report()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn turning_point_history_keeps_only_extremes() {
        let curve = ShearSnCurve { coefficient_pa: 1e9, exponent: -0.1, endurance_limit_pa: 0.0 };
        let mut h = SegmentHistory::new();
        for (i, v) in [0.0, 1.0, 2.0, 3.0, 2.0, 1.0, 0.0, 0.0, 1.0].iter().enumerate() {
            h.push(i as f64, *v, (&curve, None));
        }
        let vals: Vec<f64> = h.points.iter().map(|p| p.1).collect();
        assert_eq!(vals, vec![0.0, 3.0, 0.0, 1.0]);
    }

    /// Counting as the history comes gives the damage of counting the whole
    /// stored history at the end (rainflow of [0, history…, 0], Miner), and a
    /// history far longer than the kept part does not grow the memory.
    #[test]
    fn streaming_damage_equals_the_whole_history_count_with_bounded_memory() {
        use crate::life::miner::miner_damage;
        use crate::life::rainflow::rainflow;
        let curve = ShearSnCurve { coefficient_pa: 1e9, exponent: -0.1, endurance_limit_pa: 0.0 };
        let calibrated = curve.with_coefficient(1.3e9);
        // A ball-pass-like signed history with a slow modulation and rests at zero.
        let n = 10 * KEPT_POINTS;
        let value = |i: usize| {
            let x = i as f64;
            let tau = 4e8 * (1.0 + 0.5 * (0.013 * x).sin()) * (0.7 * x).sin();
            if i.is_multiple_of(17) { 0.0 } else { tau }
        };
        let mut h = SegmentHistory::new();
        let mut all = vec![0.0];
        for i in 0..n {
            h.push(i as f64, value(i), (&curve, Some(&calibrated)));
            all.push(value(i));
        }
        all.push(0.0);
        h.finish((&curve, Some(&calibrated)));
        let cycles = rainflow(&all);
        let batch = miner_damage(&cycles, &curve).damage;
        let batch_cal = miner_damage(&cycles, &calibrated).damage;
        assert!((h.damage / batch - 1.0).abs() < 1e-12, "{} vs {batch}", h.damage);
        assert!((h.damage_calibrated / batch_cal - 1.0).abs() < 1e-12);
        assert!(h.truncated && h.points.len() <= KEPT_POINTS && h.cycles.len() <= KEPT_POINTS);
        assert!(cycles.len() > KEPT_POINTS, "the history is longer than what is kept: {}", cycles.len());
    }
}
