//! The DOF map: where each nodal degree of freedom sits in the global vectors.

/// Degrees of freedom per rotor node.
pub const DOF_PER_NODE: usize = 4;

/// A nodal degree of freedom.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Dof {
    /// Lateral translation along y, m.
    Y = 0,
    /// Lateral (vertical) translation along z, m.
    Z = 1,
    /// Tilt about the y axis, rad.
    ThetaY = 2,
    /// Tilt about the z axis, rad.
    ThetaZ = 3,
}

/// Global index of `dof` at `node`.
pub fn dof_index(node: usize, dof: Dof) -> usize {
    node * DOF_PER_NODE + dof as usize
}
