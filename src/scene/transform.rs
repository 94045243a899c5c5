//! `Transform`: translation, rotation, scale.

use glam::{Mat4, Quat, Vec3};

/// Where an entity is: scale, then rotate, then translate.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Transform {
    /// Position.
    pub translation: Vec3,
    /// Orientation.
    pub rotation: Quat,
    /// Size per axis.
    pub scale: Vec3,
}

impl Default for Transform {
    fn default() -> Self {
        Transform { translation: Vec3::ZERO, rotation: Quat::IDENTITY, scale: Vec3::ONE }
    }
}

impl Transform {
    /// A translation only.
    pub fn from_translation(translation: Vec3) -> Self {
        Transform { translation, ..Default::default() }
    }

    /// With this rotation.
    pub fn with_rotation(self, rotation: Quat) -> Self {
        Transform { rotation, ..self }
    }

    /// With a uniform scale.
    pub fn with_scale(self, scale: f32) -> Self {
        Transform { scale: Vec3::splat(scale), ..self }
    }

    /// The model matrix `T · R · S`.
    pub fn matrix(&self) -> Mat4 {
        Mat4::from_scale_rotation_translation(self.scale, self.rotation, self.translation)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn scales_then_rotates_then_translates() {
        let t = Transform::from_translation(Vec3::new(1.0, 2.0, 3.0))
            .with_rotation(Quat::from_rotation_y(std::f32::consts::FRAC_PI_2))
            .with_scale(2.0);
        let p = t.matrix().transform_point3(Vec3::X);
        // X scaled to 2, rotated +90° about Y to −Z, then moved.
        assert!((p - Vec3::new(1.0, 2.0, 1.0)).length() < 1e-5, "{p}");
    }
}
