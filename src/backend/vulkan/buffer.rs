//! Buffers with memory intent, and uploads through a staging buffer.

use ash::vk;
use gpu_allocator::MemoryLocation;
use gpu_allocator::vulkan::{Allocation, AllocationCreateDesc, AllocationScheme};

use super::device::Device;
use crate::error::{Error, Result, VkResultExt};

/// Where a resource's memory lives, said as what it is for.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum MemoryIntent {
    /// Read by the GPU only; filled through a staging upload.
    GpuOnly,
    /// Written by the CPU, read by the GPU (staging, per-frame uniforms).
    Upload,
    /// Written by the GPU, read by the CPU (read-back of a target).
    Readback,
}

impl MemoryIntent {
    pub(crate) fn location(self) -> MemoryLocation {
        match self {
            MemoryIntent::GpuOnly => MemoryLocation::GpuOnly,
            MemoryIntent::Upload => MemoryLocation::CpuToGpu,
            MemoryIntent::Readback => MemoryLocation::GpuToCpu,
        }
    }
}

/// How to make a buffer.
#[derive(Debug, Clone)]
pub struct BufferDesc<'a> {
    /// Debug name, shown in validation messages ("cube.vertices").
    pub name: &'a str,
    /// Size in bytes (at least 1).
    pub size: u64,
    /// What it is used as.
    pub usage: vk::BufferUsageFlags,
    /// Where its memory lives.
    pub intent: MemoryIntent,
}

/// A buffer and its memory, destroyed explicitly (`Device::destroy_buffer`) or deferred.
pub struct RawBuffer {
    /// The Vulkan handle.
    pub handle: vk::Buffer,
    /// Size in bytes.
    pub size: u64,
    /// Its debug name.
    pub name: String,
    allocation: Option<Allocation>,
}

impl RawBuffer {
    /// The mapped bytes of an `Upload`/`Readback` buffer.
    pub fn mapped(&self) -> Option<&[u8]> {
        self.allocation.as_ref()?.mapped_slice().map(|s| &s[..self.size as usize])
    }

    /// The mapped bytes of an `Upload`/`Readback` buffer, writable.
    pub fn mapped_mut(&mut self) -> Option<&mut [u8]> {
        let size = self.size as usize;
        self.allocation.as_mut()?.mapped_slice_mut().map(|s| &mut s[..size])
    }
}

impl Device {
    /// Creates a buffer with memory of the given intent.
    pub fn create_buffer(&self, desc: &BufferDesc<'_>) -> Result<RawBuffer> {
        if desc.size == 0 {
            return Err(Error::InvalidArgument(format!("buffer {}: size must be at least 1 byte", desc.name)));
        }
        let limits = self.memory_limits;
        if desc.size > limits.max_buffer_size.min(limits.largest_heap) {
            return Err(Error::OutOfMemory {
                object: desc.name.into(),
                bytes: desc.size,
                reason: format!(
                    "the device allows buffers of {} bytes (maxBufferSize) in heaps of at most {} bytes",
                    limits.max_buffer_size, limits.largest_heap
                ),
            });
        }
        let info = vk::BufferCreateInfo::default().size(desc.size).usage(desc.usage).sharing_mode(vk::SharingMode::EXCLUSIVE);
        // SAFETY: valid create info.
        let handle = unsafe { self.raw.create_buffer(&info, None) }.vk("vkCreateBuffer", desc.name)?;
        self.set_name(handle, desc.name);
        // SAFETY: handle is a live buffer of this device.
        let requirements = unsafe { self.raw.get_buffer_memory_requirements(handle) };
        let allocated = self.allocator().allocate(&AllocationCreateDesc {
            name: desc.name,
            requirements,
            location: desc.intent.location(),
            linear: true,
            allocation_scheme: AllocationScheme::GpuAllocatorManaged,
        });
        let allocation = match allocated {
            Ok(a) => a,
            Err(source) => {
                unsafe { self.raw.destroy_buffer(handle, None) };
                return Err(Error::Allocation { object: desc.name.into(), source });
            }
        };
        // SAFETY: the allocation satisfies the buffer's requirements.
        if let Err(result) = unsafe { self.raw.bind_buffer_memory(handle, allocation.memory(), allocation.offset()) } {
            let _ = self.allocator().free(allocation);
            unsafe { self.raw.destroy_buffer(handle, None) };
            return Err(Error::Vulkan { call: "vkBindBufferMemory", object: desc.name.into(), result });
        }
        Ok(RawBuffer { handle, size: desc.size, name: desc.name.to_string(), allocation: Some(allocation) })
    }

    /// Creates a GPU-only buffer holding `data`, uploaded through a staging buffer.
    pub fn create_buffer_with_data(&self, name: &str, usage: vk::BufferUsageFlags, data: &[u8]) -> Result<RawBuffer> {
        let buffer = self.create_buffer(&BufferDesc {
            name,
            size: data.len() as u64,
            usage: usage | vk::BufferUsageFlags::TRANSFER_DST,
            intent: MemoryIntent::GpuOnly,
        })?;
        match self.upload_to_buffer(&buffer, 0, data) {
            Ok(()) => Ok(buffer),
            Err(e) => {
                // SAFETY: the failed upload waited for (or never submitted) its copy.
                unsafe { self.destroy_buffer(buffer) };
                Err(e)
            }
        }
    }

    /// Copies `data` into `dst` at `offset` through a staging buffer and a one-shot submit.
    pub fn upload_to_buffer(&self, dst: &RawBuffer, offset: u64, data: &[u8]) -> Result<()> {
        if offset + data.len() as u64 > dst.size {
            return Err(Error::InvalidArgument(format!(
                "upload of {} bytes at {offset} overflows buffer {} ({} bytes)",
                data.len(),
                dst.name,
                dst.size
            )));
        }
        let staging_name = format!("{}.staging", dst.name);
        let mut staging = self.create_buffer(&BufferDesc {
            name: &staging_name,
            size: data.len() as u64,
            usage: vk::BufferUsageFlags::TRANSFER_SRC,
            intent: MemoryIntent::Upload,
        })?;
        let result = match staging.mapped_mut() {
            Some(bytes) => {
                bytes.copy_from_slice(data);
                let region = [vk::BufferCopy { src_offset: 0, dst_offset: offset, size: data.len() as u64 }];
                self.one_shot(&staging_name, |cmd| unsafe {
                    self.raw.cmd_copy_buffer(cmd, staging.handle, dst.handle, &region);
                    super::barrier::transfer_to_all_reads(&self.raw, cmd);
                })
            }
            None => Err(Error::InvalidArgument(format!("{staging_name}: upload memory is not host-visible"))),
        };
        // SAFETY: one_shot waited for the copy.
        unsafe { self.destroy_buffer(staging) };
        result
    }

    /// Destroys a buffer and frees its memory now.
    ///
    /// # Safety
    /// The GPU must be done with it.
    pub unsafe fn destroy_buffer(&self, mut buffer: RawBuffer) {
        if let Some(allocation) = buffer.allocation.take() {
            if let Err(e) = self.allocator().free(allocation) {
                log::warn!("freeing {}: {e}", buffer.name);
            }
        }
        unsafe { self.raw.destroy_buffer(buffer.handle, None) };
    }
}
