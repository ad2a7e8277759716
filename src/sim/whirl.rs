//! Whirl of the shaft at a bearing: the signed whirl rate of eq. (113) and the
//! backward-whirl criterion catcher reports.

/// Whirl angular velocity `φ̇ = (ż y − z ẏ)/(y² + z²)`, rad/s, eq. (113):
/// positive forward (with the spin), negative backward. Zero at the centre.
pub fn whirl_rate(position: [f64; 2], velocity: [f64; 2]) -> f64 {
    let r2 = position[0] * position[0] + position[1] * position[1];
    if r2 == 0.0 {
        return 0.0;
    }
    (velocity[1] * position[0] - position[1] * velocity[0]) / r2
}

/// Signed angle turned from `a` to `b` about the origin, rad, in (−π, π].
pub fn turned_angle(a: [f64; 2], b: [f64; 2]) -> f64 {
    (a[0] * b[1] - a[1] * b[0]).atan2(a[0] * b[0] + a[1] * b[1])
}

/// Detects sustained backward whirl at one bearing.
///
/// **Criterion.** A backward-whirl *episode* starts when the shaft, in contact
/// with the race (penetration above −`contact_band` × clearance), orbits
/// against the spin. Contact-and-backward motion may lapse for at most `hold`
/// seconds (a bounce) without ending it. An episode *counts* as backward whirl
/// when its net orbit angle reaches one full backward revolution (−2π). The
/// reported duration is the sum of counted episodes, from their first backward
/// step to their last. Rattling impacts of a bouncing rotor do not pass this:
/// they do not carry the orbit round once backwards while in contact.
#[derive(Debug, Clone)]
pub struct BackwardWhirlDetector {
    /// Longest lapse that does not end an episode, s.
    pub hold: f64,
    /// Net backward angle that makes an episode backward whirl, rad.
    pub min_angle: f64,
    last_position: Option<[f64; 2]>,
    episode: Option<Episode>,
    /// Total duration of counted episodes, s.
    pub duration: f64,
    /// Number of counted episodes.
    pub episodes: u32,
    /// ∫ F_N dt over the counted episodes, N·s (their mean contact force is
    /// `impulse / duration`).
    pub impulse: f64,
    last_sample: Option<(f64, f64)>,
}

#[derive(Debug, Clone, Copy)]
struct Episode {
    start: f64,
    last_backward: f64,
    angle: f64,
    /// ∫ F_N dt since `start`, and its value at `last_backward`.
    impulse: f64,
    impulse_at_last_backward: f64,
}

/// Fraction of the clearance within which the shaft counts as touching the race.
pub const CONTACT_BAND: f64 = 0.1;

impl Default for BackwardWhirlDetector {
    fn default() -> Self {
        Self {
            hold: 2e-3,
            min_angle: 2.0 * std::f64::consts::PI,
            last_position: None,
            episode: None,
            duration: 0.0,
            episodes: 0,
            impulse: 0.0,
            last_sample: None,
        }
    }
}

impl BackwardWhirlDetector {
    /// Feeds the shaft position (relative to the housing centre) and the
    /// normal contact force at time `t`.
    pub fn update(&mut self, t: f64, position: [f64; 2], in_contact: bool, normal_force: f64) {
        let turned = self.last_position.map_or(0.0, |p| turned_angle(p, position));
        self.last_position = Some(position);
        let impulse = self.last_sample.map_or(0.0, |(t0, f0)| 0.5 * (f0 + normal_force) * (t - t0));
        self.last_sample = Some((t, normal_force));
        if in_contact && turned < 0.0 {
            let e = self.episode.get_or_insert(Episode { start: t, last_backward: t, angle: 0.0, impulse: 0.0, impulse_at_last_backward: 0.0 });
            e.angle += turned;
            if e.start < t {
                e.impulse += impulse;
            }
            e.last_backward = t;
            e.impulse_at_last_backward = e.impulse;
        } else if let Some(mut e) = self.episode {
            if in_contact {
                e.angle += turned;
            }
            e.impulse += impulse;
            self.episode = Some(e);
            if t - e.last_backward > self.hold {
                self.close();
            }
        }
    }

    fn close(&mut self) {
        if let Some(e) = self.episode.take() {
            if e.angle <= -self.min_angle {
                self.duration += e.last_backward - e.start;
                self.impulse += e.impulse_at_last_backward;
                self.episodes += 1;
            }
        }
    }

    /// Closes any open episode at the end of the run.
    pub fn finish(&mut self) {
        self.close();
    }

    /// Whether backward whirl occurred.
    pub fn occurred(&self) -> bool {
        self.episodes > 0
    }

    /// Mean normal contact force over the counted episodes, N (0 without whirl).
    pub fn mean_force(&self) -> f64 {
        if self.duration > 0.0 { self.impulse / self.duration } else { 0.0 }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    fn run(f_hz: f64, radius: f64, contact: impl Fn(f64) -> bool, t_end: f64) -> BackwardWhirlDetector {
        let mut d = BackwardWhirlDetector::default();
        let dt = 1e-5;
        let mut t = 0.0;
        while t <= t_end {
            let a = 2.0 * PI * f_hz * t;
            d.update(t, [radius * a.cos(), radius * a.sin()], contact(t), if contact(t) { 1000.0 + 500.0 * a.sin() } else { 0.0 });
            t += dt;
        }
        d.finish();
        d
    }

    #[test]
    fn eq113_sign_and_value() {
        // Forward circular orbit at 50 Hz.
        let w = 2.0 * PI * 50.0;
        let r = 1e-4;
        assert!((whirl_rate([r, 0.0], [0.0, r * w]) - w).abs() < 1e-9);
        assert!((whirl_rate([r, 0.0], [0.0, -r * w]) + w).abs() < 1e-9);
    }

    #[test]
    fn sustained_backward_orbit_is_whirl_with_its_duration() {
        let d = run(-200.0, 3e-4, |t| t > 0.01 && t < 0.05, 0.08);
        assert!(d.occurred());
        assert!((d.duration - 0.04).abs() < 1e-4, "{}", d.duration);
        // The force 1000 + 500 sin(orbit angle) averages to 1000 N over whole turns.
        assert!((d.mean_force() / 1000.0 - 1.0).abs() < 0.01, "{}", d.mean_force());
    }

    #[test]
    fn forward_orbit_or_a_short_backward_arc_is_not() {
        assert!(!run(200.0, 3e-4, |_| true, 0.05).occurred());
        // 200 Hz backward, in contact for 4 ms only: 0.8 of a revolution.
        assert!(!run(-200.0, 3e-4, |t| t < 0.004, 0.05).occurred());
        // Backward orbit but never touching the race.
        assert!(!run(-200.0, 1e-4, |_| false, 0.05).occurred());
    }

    #[test]
    fn short_bounces_do_not_split_an_episode() {
        // Contact lost for 1 ms every 5 ms: shorter than the 2 ms hold.
        let d = run(-100.0, 3e-4, |t| (t * 1000.0) as i64 % 5 != 0, 0.1);
        assert_eq!(d.episodes, 1);
        assert!(d.duration > 0.095, "{}", d.duration);
    }
}
