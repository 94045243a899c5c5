//! Deferred destruction: objects the GPU may still use wait here, tagged with the serial of the
//! last frame begun when they were dropped, until every frame up to that serial has finished.
//! The [`Device`](super::Device) owns the queue and frees what it hands back;
//! [`Owned`](super::Owned) puts an object here when it is dropped.

use std::sync::Mutex;
use std::sync::atomic::{AtomicU64, Ordering};

use ash::vk;

use super::buffer::RawBuffer;
use super::descriptor::PooledSet;
use super::image::RawImage;
use super::pipeline::RawPipeline;

/// Something whose destruction waits until the GPU has finished the frames that used it.
pub enum Garbage {
    /// A buffer and its memory.
    Buffer(RawBuffer),
    /// An image, its view and its memory.
    Image(RawImage),
    /// A pipeline and its layout.
    Pipeline(RawPipeline),
    /// A sampler.
    Sampler(vk::Sampler),
    /// A descriptor set, returned to its pool.
    DescriptorSet(PooledSet),
}

impl From<RawBuffer> for Garbage {
    fn from(b: RawBuffer) -> Self {
        Garbage::Buffer(b)
    }
}

impl From<RawImage> for Garbage {
    fn from(i: RawImage) -> Self {
        Garbage::Image(i)
    }
}

impl From<RawPipeline> for Garbage {
    fn from(p: RawPipeline) -> Self {
        Garbage::Pipeline(p)
    }
}

impl From<vk::Sampler> for Garbage {
    fn from(s: vk::Sampler) -> Self {
        Garbage::Sampler(s)
    }
}

impl From<PooledSet> for Garbage {
    fn from(s: PooledSet) -> Self {
        Garbage::DescriptorSet(s)
    }
}

/// Garbage by frame serial.
#[derive(Default)]
pub struct GarbageQueue {
    items: Mutex<Vec<(u64, Garbage)>>,
    /// Serial of the last frame begun.
    serial: AtomicU64,
}

impl GarbageQueue {
    /// Starts a new frame serial and returns it.
    pub fn begin_frame(&self) -> u64 {
        self.serial.fetch_add(1, Ordering::AcqRel) + 1
    }

    /// Queues `garbage` behind every frame begun so far.
    pub fn push(&self, garbage: Garbage) {
        let serial = self.serial.load(Ordering::Acquire);
        self.items.lock().unwrap_or_else(|e| e.into_inner()).push((serial, garbage));
    }

    /// Takes out what waited only for frames up to and including `completed`.
    pub fn take_ready(&self, completed: u64) -> Vec<Garbage> {
        let mut list = self.items.lock().unwrap_or_else(|e| e.into_inner());
        let (ready, keep): (Vec<_>, Vec<_>) = list.drain(..).partition(|(s, _)| *s <= completed);
        *list = keep;
        ready.into_iter().map(|(_, g)| g).collect()
    }
}
