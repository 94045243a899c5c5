//! glam 0.30 (lucerna's) to and from rapier's math (glam 0.33 through glamx): by value, per
//! component.

use glam::{Quat, Vec3};

pub(crate) fn to_rapier(v: Vec3) -> rapier3d::math::Vector {
    rapier3d::math::Vector::from_array(v.to_array())
}

pub(crate) fn from_rapier(v: rapier3d::math::Vector) -> Vec3 {
    Vec3::from_array(v.to_array())
}

pub(crate) fn rotation_to_rapier(q: Quat) -> rapier3d::math::Rotation {
    rapier3d::math::Rotation::from_array(q.to_array())
}

pub(crate) fn rotation_from_rapier(q: rapier3d::math::Rotation) -> Quat {
    Quat::from_array(q.to_array())
}
