//! Conversions from nalgebra types at the API boundary (feature
//! `nalgebra`, no_std): a caller's rotation or quaternion becomes a
//! rectangle's [`Orientation`] by its meaning, not by the layout of a raw
//! matrix, so it cannot be handed over transposed.

use nalgebra::{RealField, Rotation3, UnitQuaternion, Vector3};

use crate::cone::Orientation;
use crate::problem::State;
use crate::real::Real;

impl<F: Real + RealField> Orientation<F> {
    /// A rectangle's orientation from the rotation taking the patch's
    /// frame to the world: its columns are the length axis, the width axis
    /// and the normal.
    pub fn from_rotation(r: &Rotation3<F>) -> Self {
        let m = r.matrix();
        Orientation::Rotation([
            [m.m11, m.m12, m.m13],
            [m.m21, m.m22, m.m23],
            [m.m31, m.m32, m.m33],
        ])
    }

    /// The same from a unit quaternion (patch frame to world).
    pub fn from_quaternion(q: &UnitQuaternion<F>) -> Self {
        Self::from_rotation(&q.to_rotation_matrix())
    }

    /// Only a normal (the length axis then follows the kernel's convention).
    pub fn from_normal(n: &Vector3<F>) -> Self {
        Orientation::Normal([n.x, n.y, n.z])
    }
}

impl<F: Real + RealField> State<F> {
    /// A CoM state from position, velocity and acceleration vectors, at
    /// zero jerk and angular momentum.
    pub fn from_vectors(c: &Vector3<F>, dc: &Vector3<F>, ddc: &Vector3<F>) -> Self {
        State {
            c: [c.x, c.y, c.z],
            dc: [dc.x, dc.y, dc.z],
            ddc: [ddc.x, ddc.y, ddc.z],
            dddc: [F::zero(); 3],
            l: [F::zero(); 3],
        }
    }
}
