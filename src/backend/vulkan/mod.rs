//! The explicit Vulkan backend: instance, device, memory, swapchain, frames, pipelines.
//!
//! # Frames and synchronization
//! The CPU records up to [`frame::FRAMES_IN_FLIGHT`] frames ahead of the GPU. Each frame slot
//! owns a command pool, an acquire semaphore and a fence ([`frame::FrameData`]); presentation
//! waits on a semaphore owned by the swapchain *image*. Image layouts change only through
//! [`barrier::transition`] with states from [`barrier::ImageState`].
//!
//! # Lifetimes
//! Raw objects (`RawBuffer`, `RawImage`, `RawPipeline`…) are destroyed explicitly
//! (`Device::destroy_*`). An [`Owned`] object owns its destruction: dropping it hands the raw
//! object to [`Device::defer_destroy`], which frees it once every frame begun before has
//! finished. The renderer ([`renderer`]) keeps everything it makes `Owned`, and the handles
//! users hold wrap `Owned` objects, so nothing above this module destroys anything by hand.
//!
//! # Conventions
//! Colour targets are `R8G8B8A8_SRGB` (swapchains: an sRGB format), depth `D32_SFLOAT`; the
//! viewport is flipped so +Y is up and front faces are counter-clockwise in a right-handed world;
//! depth runs 0..1. Read-backs return rows top-first.

pub mod barrier;
pub mod buffer;
pub mod command;
pub mod descriptor;
pub mod device;
pub mod frame;
pub mod garbage;
pub mod image;
pub mod instance;
pub mod owned;
pub mod pipeline;
pub mod pipeline_cache;
pub mod renderer;
pub mod shader;
pub mod suppressions;
pub mod swapchain;
pub mod target;
pub mod texture;
pub mod validation;

pub use ash::vk;
pub use buffer::{BufferDesc, MemoryIntent, RawBuffer};
pub use device::Device;
pub use frame::{FRAMES_IN_FLIGHT, FrameRing};
pub use garbage::Garbage;
pub use image::{COLOR_FORMAT, DEPTH_FORMAT, ImageDesc, RawImage};
pub use instance::{Instance, InstanceDesc};
pub use owned::Owned;
pub use pipeline::{GraphicsPipelineDesc, RawPipeline};
pub use renderer::VulkanGfx;
pub use swapchain::{Acquire, Surface, Swapchain};
pub use target::{Attachments, FrameTarget, OffscreenTarget, Readback};
