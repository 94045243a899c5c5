//! glTF animations as keyframe channels, and sampling them at a time: step, linear (slerp for
//! rotations) and cubic-spline interpolation, as the spec defines them.

use gltf::accessor::{DataType, Dimensions};
use gltf::animation::util::ReadOutputs;

use glam::{Quat, Vec4};

use super::{Located, check};

/// What a channel animates.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Property {
    /// Translation (xyz).
    Translation,
    /// Rotation (a quaternion, xyzw).
    Rotation,
    /// Scale (xyz).
    Scale,
    /// Morph target weights (not applied yet; kept so channel counts match the file).
    Weights,
}

/// How keyframes are blended.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Interpolation {
    /// Hold each key until the next.
    Step,
    /// Linear (spherical for rotations).
    Linear,
    /// Cubic Hermite spline with in and out tangents per key.
    CubicSpline,
}

/// One animated property of one node.
#[derive(Debug, Clone, PartialEq)]
pub struct ChannelData {
    /// The node animated.
    pub node: usize,
    /// Which property.
    pub property: Property,
    /// Interpolation.
    pub interpolation: Interpolation,
    /// Key times in seconds, increasing.
    pub times: Vec<f32>,
    /// Key values (xyz, or a quaternion's xyzw); for cubic splines three per key: in-tangent,
    /// value, out-tangent. Empty for weights.
    pub values: Vec<Vec4>,
}

/// An animation: channels played together.
#[derive(Debug, Clone, PartialEq)]
pub struct AnimationData {
    /// Its name (may be empty).
    pub name: String,
    /// Its channels.
    pub channels: Vec<ChannelData>,
}

impl AnimationData {
    /// The time of the last key of any channel.
    pub fn duration(&self) -> f32 {
        self.channels.iter().filter_map(|c| c.times.last().copied()).fold(0.0, f32::max)
    }
}

impl ChannelData {
    /// The value at time `t` (seconds; held at the first and last keys outside their range).
    pub fn sample(&self, t: f32) -> Vec4 {
        let keys = self.times.len();
        if keys == 0 || self.values.is_empty() {
            return Vec4::ZERO;
        }
        let value = |k: usize| if self.interpolation == Interpolation::CubicSpline { self.values[3 * k + 1] } else { self.values[k] };
        if t <= self.times[0] || keys == 1 {
            return value(0);
        }
        if t >= self.times[keys - 1] {
            return value(keys - 1);
        }
        // The key at or before t: times are increasing, so a binary search finds it.
        let k = self.times.partition_point(|&key| key <= t) - 1;
        let (t0, t1) = (self.times[k], self.times[k + 1]);
        let dt = t1 - t0;
        let s = if dt > 0.0 { (t - t0) / dt } else { 0.0 };
        let out = match self.interpolation {
            Interpolation::Step => value(k),
            Interpolation::Linear if self.property == Property::Rotation => {
                let (a, b) = (Quat::from_vec4(value(k)), Quat::from_vec4(value(k + 1)));
                Vec4::from(a.slerp(b, s))
            }
            Interpolation::Linear => value(k).lerp(value(k + 1), s),
            Interpolation::CubicSpline => {
                let (p0, m0) = (self.values[3 * k + 1], self.values[3 * k + 2] * dt);
                let (p1, m1) = (self.values[3 * (k + 1) + 1], self.values[3 * (k + 1)] * dt);
                let (s2, s3) = (s * s, s * s * s);
                p0 * (2.0 * s3 - 3.0 * s2 + 1.0) + m0 * (s3 - 2.0 * s2 + s) + p1 * (-2.0 * s3 + 3.0 * s2) + m1 * (s3 - s2)
            }
        };
        if self.property == Property::Rotation { out.normalize_or_zero() } else { out }
    }
}

pub(super) fn animation(animation: &gltf::Animation<'_>, buffers: &[Vec<u8>]) -> Result<AnimationData, Located> {
    let mut channels = Vec::new();
    for channel in animation.channels() {
        let sampler = channel.sampler();
        let sampler_at = format!("animations[{}].samplers[{}]", animation.index(), sampler.index());
        check::shape(&sampler.input(), &format!("{sampler_at}.input"), &[DataType::F32], &[Dimensions::Scalar])?;
        let property = match channel.target().property() {
            gltf::animation::Property::Translation => Property::Translation,
            gltf::animation::Property::Rotation => Property::Rotation,
            gltf::animation::Property::Scale => Property::Scale,
            gltf::animation::Property::MorphTargetWeights => Property::Weights,
        };
        let (types, dims): (&[DataType], _) = match property {
            Property::Translation | Property::Scale => (&[DataType::F32], Dimensions::Vec3),
            Property::Rotation => (&[DataType::F32, DataType::I8, DataType::U8, DataType::I16, DataType::U16], Dimensions::Vec4),
            Property::Weights => (&[DataType::F32, DataType::I8, DataType::U8, DataType::I16, DataType::U16], Dimensions::Scalar),
        };
        check::shape(&sampler.output(), &format!("{sampler_at}.output"), types, &[dims])?;
        check::sparse_indices(&sampler.input(), buffers, &format!("{sampler_at}.input"))?;
        check::sparse_indices(&sampler.output(), buffers, &format!("{sampler_at}.output"))?;
        let interpolation = match sampler.interpolation() {
            gltf::animation::Interpolation::Step => Interpolation::Step,
            gltf::animation::Interpolation::Linear => Interpolation::Linear,
            gltf::animation::Interpolation::CubicSpline => Interpolation::CubicSpline,
        };
        let reader = channel.reader(|b| buffers.get(b.index()).map(Vec::as_slice));
        let times: Vec<f32> =
            reader.read_inputs().ok_or_else(|| Located::new(format!("{sampler_at}.input"), "its data cannot be read"))?.collect();
        if let Some(k) = times.windows(2).position(|w| w[0].partial_cmp(&w[1]) != Some(std::cmp::Ordering::Less)) {
            return Err(Located::new(
                format!("{sampler_at}.input"),
                format!("key times must increase, but key {} is {} after {}", k + 1, times[k + 1], times[k]),
            ));
        }
        let values: Vec<Vec4> = match reader.read_outputs() {
            Some(ReadOutputs::Translations(v)) | Some(ReadOutputs::Scales(v)) => v.map(|v| Vec4::new(v[0], v[1], v[2], 0.0)).collect(),
            Some(ReadOutputs::Rotations(r)) => r.into_f32().map(Vec4::from_array).collect(),
            Some(ReadOutputs::MorphTargetWeights(_)) => Vec::new(),
            None => return Err(Located::new(format!("{sampler_at}.output"), "its data cannot be read")),
        };
        let per_key = if interpolation == Interpolation::CubicSpline { 3 } else { 1 };
        if property != Property::Weights && values.len() != times.len() * per_key {
            return Err(Located::new(
                format!("{sampler_at}.output"),
                format!("{} values for {} keys ({per_key} per key for {interpolation:?})", values.len(), times.len()),
            ));
        }
        channels.push(ChannelData { node: channel.target().node().index(), property, interpolation, times, values });
    }
    Ok(AnimationData { name: animation.name().unwrap_or_default().to_string(), channels })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn channel(interpolation: Interpolation, property: Property, values: Vec<Vec4>) -> ChannelData {
        ChannelData { node: 0, property, interpolation, times: vec![1.0, 3.0], values }
    }

    #[test]
    fn step_linear_and_clamped_ends() {
        let v = vec![Vec4::ZERO, Vec4::new(2.0, 4.0, 6.0, 0.0)];
        let linear = channel(Interpolation::Linear, Property::Translation, v.clone());
        assert_eq!(linear.sample(2.0), Vec4::new(1.0, 2.0, 3.0, 0.0));
        assert_eq!(linear.sample(0.0), Vec4::ZERO, "held before the first key");
        assert_eq!(linear.sample(9.0), v[1], "held after the last key");
        assert_eq!(channel(Interpolation::Step, Property::Translation, v).sample(2.9), Vec4::ZERO);
    }

    #[test]
    fn rotations_slerp_at_constant_speed() {
        let a = Vec4::from(Quat::IDENTITY);
        let b = Vec4::from(Quat::from_rotation_y(std::f32::consts::FRAC_PI_2));
        let q = Quat::from_vec4(channel(Interpolation::Linear, Property::Rotation, vec![a, b]).sample(1.5));
        assert!(q.abs_diff_eq(Quat::from_rotation_y(std::f32::consts::FRAC_PI_8), 1e-6), "{q}");
    }

    #[test]
    fn cubic_splines_pass_their_keys_and_follow_tangents() {
        // Keys 0 and 1 with slope 0.5 per second at both ends over 2 s: the Hermite curve
        // through them is the straight line 0.5·(t − 1), so the middle is 0.5.
        let slope = Vec4::splat(0.5);
        let values = vec![slope, Vec4::ZERO, slope, slope, Vec4::ONE, slope];
        let c = channel(Interpolation::CubicSpline, Property::Translation, values);
        assert_eq!(c.sample(1.0), Vec4::ZERO);
        assert_eq!(c.sample(3.0), Vec4::ONE);
        assert!((c.sample(2.0) - Vec4::splat(0.5)).abs().max_element() < 1e-6, "{}", c.sample(2.0));
    }
}
