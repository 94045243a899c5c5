//! `InstanceArena`: the frame's instance stream in the backend's mapped memory, written as the
//! draws arrive.
//!
//! Without it every instance is written twice per frame — into its group's list, then copied
//! into the stream — and the copy is memory-bound: 10,000 cubes move 800 KB through the cache
//! for nothing, a fifth of the CPU time of recording them. The scene batch writes the
//! instances of the group at the stream's end straight here ([`super::SceneBatch::push_lazy`]);
//! the others still go to their lists and are copied after it.

use std::ptr::NonNull;

use super::scene::{INSTANCE_SIZE, Instance};

/// Room for instances in memory the backend has mapped for this frame; see the module docs.
#[derive(Debug)]
pub struct InstanceArena {
    base: NonNull<Instance>,
    capacity: usize,
    len: usize,
}

impl InstanceArena {
    /// An arena over `bytes` bytes at `base`; `None` when `base` is not aligned for
    /// [`Instance`] (the batch then keeps every instance in its lists) or holds none.
    ///
    /// # Safety
    /// The `bytes` bytes at `base` stay mapped and writable, and nothing reads or writes them,
    /// until the arena comes back to the backend that made it (its `draw_scene`) or is dropped.
    pub unsafe fn new(base: *mut u8, bytes: usize) -> Option<Self> {
        let capacity = bytes / INSTANCE_SIZE as usize;
        let base = NonNull::new(base.cast::<Instance>())?;
        (base.as_ptr().is_aligned() && capacity > 0).then_some(InstanceArena { base, capacity, len: 0 })
    }

    /// Instances written.
    pub fn len(&self) -> usize {
        self.len
    }

    /// Nothing written.
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// Where the arena starts (the backend checks it is the memory it handed out).
    pub fn base(&self) -> *const u8 {
        self.base.as_ptr().cast()
    }

    /// Writes `instance` after the others; `false` (nothing written) when full.
    #[inline]
    pub fn push(&mut self, instance: Instance) -> bool {
        if self.len == self.capacity {
            return false;
        }
        // SAFETY: len < capacity, so the slot is inside the memory `new`'s caller vouched for,
        // aligned (checked in `new`), and no one else touches it.
        unsafe { self.base.as_ptr().add(self.len).write(instance) };
        self.len += 1;
        true
    }
}

#[cfg(test)]
mod tests {
    use glam::{Mat4, Vec4};

    use super::*;

    #[test]
    fn writes_in_order_until_full_and_refuses_misaligned_memory() {
        let mut memory = vec![Instance::new(Mat4::ZERO, Vec4::ZERO); 2];
        let base = memory.as_mut_ptr().cast::<u8>();
        {
            // SAFETY: the vector outlives the arena and is not touched while it lives.
            let mut arena = unsafe { InstanceArena::new(base, 2 * INSTANCE_SIZE as usize + 8) }.expect("aligned");
            assert!(arena.push(Instance::new(Mat4::IDENTITY, Vec4::X)));
            assert!(arena.push(Instance::new(Mat4::IDENTITY, Vec4::Y)));
            assert!(!arena.push(Instance::new(Mat4::IDENTITY, Vec4::Z)), "two fit");
            assert_eq!(arena.len(), 2);
        }
        assert_eq!(bytemuck::cast_slice::<Instance, Vec4>(&memory)[4], Vec4::X);
        assert_eq!(bytemuck::cast_slice::<Instance, Vec4>(&memory)[9], Vec4::Y);
        // SAFETY: as above; the arena is refused, so nothing is written.
        assert!(unsafe { InstanceArena::new(base.add(4), INSTANCE_SIZE as usize) }.is_none());
    }
}
