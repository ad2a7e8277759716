//! Mass imbalance at a rotor node.

/// Imbalance `U = m e` at a node, at angle `phase` from +y in the spin direction.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Imbalance {
    pub node: usize,
    /// Imbalance U = m·e, kg·m.
    pub amount: f64,
    /// Angular position at spin angle 0, rad.
    pub phase: f64,
}

impl Imbalance {
    /// Force on the node `[F_y, F_z]` at spin angle φ, speed Ω and spin
    /// acceleration Ω̇: the centrifugal term U Ω² plus the tangential U Ω̇.
    pub fn force(&self, angle: f64, speed: f64, acceleration: f64) -> [f64; 2] {
        let (s, c) = (angle + self.phase).sin_cos();
        [
            self.amount * (speed * speed * c + acceleration * s),
            self.amount * (speed * speed * s - acceleration * c),
        ]
    }
}
