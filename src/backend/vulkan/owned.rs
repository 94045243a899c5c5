//! `Owned<T>`: a Vulkan object that owns its destruction. Dropping it hands the object to the
//! device's garbage queue, which frees it once the frames that may use it have finished — so
//! the handles users hold (buffers, textures, pipelines, descriptor sets) need no explicit
//! destroy, as GL's names need none.

use std::ops::{Deref, DerefMut};
use std::sync::Arc;

use super::device::Device;
use super::garbage::Garbage;

/// `T`, destroyed (deferred) when dropped.
pub struct Owned<T: Into<Garbage>> {
    value: Option<T>,
    device: Arc<Device>,
}

impl<T: Into<Garbage>> Owned<T> {
    /// Takes ownership of `value`, made from `device`.
    pub fn new(device: &Arc<Device>, value: T) -> Self {
        Owned { value: Some(value), device: device.clone() }
    }

    /// The device it belongs to.
    pub fn device(&self) -> &Arc<Device> {
        &self.device
    }
}

impl<T: Into<Garbage>> Deref for Owned<T> {
    type Target = T;
    fn deref(&self) -> &T {
        // Only Drop takes the value out.
        self.value.as_ref().unwrap_or_else(|| unreachable!("an Owned value is present until drop"))
    }
}

impl<T: Into<Garbage>> DerefMut for Owned<T> {
    fn deref_mut(&mut self) -> &mut T {
        self.value.as_mut().unwrap_or_else(|| unreachable!("an Owned value is present until drop"))
    }
}

impl<T: Into<Garbage>> Drop for Owned<T> {
    fn drop(&mut self) {
        if let Some(value) = self.value.take() {
            self.device.defer_destroy(value);
        }
    }
}
