//! The swapchain as a small state machine.
//!
//! Each frame asks [`Swapchain::acquire`], which answers:
//! - `Ready(index)`: draw into image `index`, then [`Swapchain::present`] it;
//! - `Resized`: the swapchain was recreated (window resized, out of date or suboptimal): resize
//!   whatever matches its extent, then ask again;
//! - `Skip`: the window is 0×0 (minimized): draw nothing this frame.
//!
//! Out-of-date and suboptimal are control flow, never errors. Recreation passes the old
//! swapchain as `old_swapchain`. Present semaphores are per swapchain image: a semaphore signalled
//! for image `i` is only reused once image `i` has been acquired again, which guarantees the
//! previous present consumed it (a per-frame semaphore would trip
//! VUID-vkQueueSubmit2-semaphore-03868 / -00067).

use ash::{khr, vk};

use super::device::Device;
use crate::backend::desc::PresentMode;
use crate::error::{Error, Result, VkResultExt};

/// What the next frame should do, decided from the window and the swapchain's state alone.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FramePlan {
    /// Nothing to draw into: the window is 0×0.
    Skip,
    /// Recreate the swapchain at the window's size first.
    Recreate,
    /// Acquire an image from the current swapchain.
    Acquire,
}

/// Decides what a frame does: `window` is the window's size in pixels, `stale` whether the
/// swapchain is known to be out of date, suboptimal or of another size.
pub fn plan_frame(window: vk::Extent2D, stale: bool) -> FramePlan {
    if window.width == 0 || window.height == 0 {
        FramePlan::Skip
    } else if stale {
        FramePlan::Recreate
    } else {
        FramePlan::Acquire
    }
}

/// The answer of [`Swapchain::acquire`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Acquire {
    /// Image index to draw into.
    Ready(u32),
    /// Recreated; resize dependent resources and acquire again.
    Resized,
    /// Draw nothing this frame.
    Skip,
}

/// A window surface.
pub struct Surface {
    /// Surface functions.
    pub loader: khr::surface::Instance,
    /// The surface.
    pub handle: vk::SurfaceKHR,
}

impl Surface {
    /// Destroys the surface (after its swapchain).
    ///
    /// # Safety
    /// No swapchain of it may remain.
    pub unsafe fn destroy(&self) {
        unsafe { self.loader.destroy_surface(self.handle, None) };
    }
}

/// The swapchain, its images, views and per-image present semaphores.
pub struct Swapchain {
    /// The swapchain handle.
    pub handle: vk::SwapchainKHR,
    /// Its images.
    pub images: Vec<vk::Image>,
    /// One view per image.
    pub views: Vec<vk::ImageView>,
    /// One present semaphore per image.
    pub present_semaphores: Vec<vk::Semaphore>,
    /// Pixel format (an sRGB format).
    pub format: vk::Format,
    /// Size in pixels.
    pub extent: vk::Extent2D,
    /// The requested present mode.
    pub present_mode: PresentMode,
    /// Whether the images can be copied from (screenshots).
    pub copyable: bool,
    stale: bool,
}

impl Swapchain {
    /// Creates a swapchain for `surface` of about `extent` (the surface's own extent wins).
    pub fn new(device: &Device, surface: &Surface, extent: vk::Extent2D, present_mode: PresentMode) -> Result<Self> {
        let mut swapchain = Swapchain {
            handle: vk::SwapchainKHR::null(),
            images: Vec::new(),
            views: Vec::new(),
            present_semaphores: Vec::new(),
            format: vk::Format::UNDEFINED,
            extent,
            present_mode,
            copyable: false,
            stale: true,
        };
        swapchain.recreate(device, surface, extent)?;
        Ok(swapchain)
    }

    /// Marks the swapchain stale (window resized): the next acquire recreates it.
    pub fn mark_stale(&mut self) {
        self.stale = true;
    }

    /// Acquires the next image, signalling `semaphore`. See the module docs for the answers.
    pub fn acquire(&mut self, device: &Device, surface: &Surface, window: vk::Extent2D, semaphore: vk::Semaphore) -> Result<Acquire> {
        // Staleness comes from resize events and from acquire/present results only: comparing
        // with the window's size could disagree with the surface's forever and never settle.
        match plan_frame(window, self.stale) {
            FramePlan::Skip => Ok(Acquire::Skip),
            FramePlan::Recreate => {
                self.recreate(device, surface, window)?;
                Ok(if self.extent.width == 0 || self.extent.height == 0 { Acquire::Skip } else { Acquire::Resized })
            }
            FramePlan::Acquire => {
                let loader = swapchain_fn(device)?;
                // SAFETY: the semaphore is unsignalled (its previous wait was submitted).
                match unsafe { loader.acquire_next_image(self.handle, u64::MAX, semaphore, vk::Fence::null()) } {
                    Ok((index, suboptimal)) => {
                        // Suboptimal still signals the semaphore: use the image, recreate after.
                        self.stale |= suboptimal;
                        Ok(Acquire::Ready(index))
                    }
                    Err(vk::Result::ERROR_OUT_OF_DATE_KHR) => {
                        self.stale = true;
                        Ok(Acquire::Skip)
                    }
                    Err(result) => Err(Error::Vulkan { call: "vkAcquireNextImageKHR", object: "swapchain".into(), result }),
                }
            }
        }
    }

    /// Presents image `index`, waiting on its present semaphore.
    pub fn present(&mut self, device: &Device, index: u32) -> Result<()> {
        let loader = swapchain_fn(device)?;
        let waits = [self.present_semaphores[index as usize]];
        let swapchains = [self.handle];
        let indices = [index];
        let info = vk::PresentInfoKHR::default().wait_semaphores(&waits).swapchains(&swapchains).image_indices(&indices);
        // SAFETY: the image was acquired and its rendering submitted with the semaphore.
        match unsafe { loader.queue_present(device.queue, &info) } {
            Ok(suboptimal) => {
                self.stale |= suboptimal;
                Ok(())
            }
            Err(vk::Result::ERROR_OUT_OF_DATE_KHR) => {
                self.stale = true;
                Ok(())
            }
            Err(result) => Err(Error::Vulkan { call: "vkQueuePresentKHR", object: format!("swapchain image {index}"), result }),
        }
    }

    fn recreate(&mut self, device: &Device, surface: &Surface, window: vk::Extent2D) -> Result<()> {
        let loader = swapchain_fn(device)?;
        let pd = device.physical;
        // SAFETY: plain surface queries; the device is idled before old objects are destroyed.
        let caps = unsafe { surface.loader.get_physical_device_surface_capabilities(pd, surface.handle) }
            .vk("vkGetPhysicalDeviceSurfaceCapabilitiesKHR", "surface")?;
        let extent = if caps.current_extent.width != u32::MAX {
            caps.current_extent
        } else {
            vk::Extent2D {
                width: window.width.clamp(caps.min_image_extent.width, caps.max_image_extent.width),
                height: window.height.clamp(caps.min_image_extent.height, caps.max_image_extent.height),
            }
        };
        if extent.width == 0 || extent.height == 0 {
            // Minimized between the window's report and ours: keep the old swapchain, skip.
            self.extent = extent;
            return Ok(());
        }
        let formats = unsafe { surface.loader.get_physical_device_surface_formats(pd, surface.handle) }
            .vk("vkGetPhysicalDeviceSurfaceFormatsKHR", "surface")?;
        let format = choose_format(&formats).ok_or_else(|| Error::Window("the surface offers no formats".into()))?;
        let modes = unsafe { surface.loader.get_physical_device_surface_present_modes(pd, surface.handle) }
            .vk("vkGetPhysicalDeviceSurfacePresentModesKHR", "surface")?;
        let mode = choose_present_mode(self.present_mode, &modes);
        let mut image_count = caps.min_image_count + 1;
        if caps.max_image_count > 0 {
            image_count = image_count.min(caps.max_image_count);
        }
        let mut usage = vk::ImageUsageFlags::COLOR_ATTACHMENT;
        if caps.supported_usage_flags.contains(vk::ImageUsageFlags::TRANSFER_SRC) {
            usage |= vk::ImageUsageFlags::TRANSFER_SRC; // screenshots (F12)
        }
        let composite = if caps.supported_composite_alpha.contains(vk::CompositeAlphaFlagsKHR::OPAQUE) {
            vk::CompositeAlphaFlagsKHR::OPAQUE
        } else {
            vk::CompositeAlphaFlagsKHR::INHERIT
        };
        let info = vk::SwapchainCreateInfoKHR::default()
            .surface(surface.handle)
            .min_image_count(image_count)
            .image_format(format.format)
            .image_color_space(format.color_space)
            .image_extent(extent)
            .image_array_layers(1)
            .image_usage(usage)
            .image_sharing_mode(vk::SharingMode::EXCLUSIVE)
            .pre_transform(caps.current_transform)
            .composite_alpha(composite)
            .present_mode(mode)
            .clipped(true)
            .old_swapchain(self.handle);

        device.wait_idle()?;
        let handle = unsafe { loader.create_swapchain(&info, None) }.vk("vkCreateSwapchainKHR", "swapchain")?;
        self.destroy_images(device);
        if self.handle != vk::SwapchainKHR::null() {
            unsafe { loader.destroy_swapchain(self.handle, None) };
        }
        self.handle = handle;
        self.format = format.format;
        self.extent = extent;
        self.copyable = usage.contains(vk::ImageUsageFlags::TRANSFER_SRC);
        self.stale = false;
        device.set_name(handle, "swapchain");
        self.images = unsafe { loader.get_swapchain_images(handle) }.vk("vkGetSwapchainImagesKHR", "swapchain")?;
        for (i, &image) in self.images.iter().enumerate() {
            device.set_name(image, &format!("swapchain image {i}"));
            self.views.push(device.create_view(image, format.format, &format!("swapchain image {i}.view"))?);
            let semaphore = unsafe { device.raw.create_semaphore(&vk::SemaphoreCreateInfo::default(), None) }
                .vk("vkCreateSemaphore", &format!("swapchain image {i} present"))?;
            device.set_name(semaphore, &format!("swapchain image {i} present"));
            self.present_semaphores.push(semaphore);
        }
        log::debug!("swapchain {}x{} {:?} {:?}, {} images", extent.width, extent.height, format.format, mode, self.images.len());
        Ok(())
    }

    fn destroy_images(&mut self, device: &Device) {
        // SAFETY: callers idle the device first.
        unsafe {
            for view in self.views.drain(..) {
                device.raw.destroy_image_view(view, None);
            }
            for s in self.present_semaphores.drain(..) {
                device.raw.destroy_semaphore(s, None);
            }
        }
        self.images.clear();
    }

    /// Destroys the swapchain.
    ///
    /// # Safety
    /// The device must be idle.
    pub unsafe fn destroy(&mut self, device: &Device) {
        self.destroy_images(device);
        if let (Ok(loader), false) = (swapchain_fn(device), self.handle == vk::SwapchainKHR::null()) {
            unsafe { loader.destroy_swapchain(self.handle, None) };
        }
        self.handle = vk::SwapchainKHR::null();
    }
}

fn swapchain_fn(device: &Device) -> Result<&khr::swapchain::Device> {
    device.swapchain_fn.as_ref().ok_or_else(|| Error::Window("the device was created without a surface, so it has no swapchain".into()))
}

fn choose_format(formats: &[vk::SurfaceFormatKHR]) -> Option<vk::SurfaceFormatKHR> {
    let srgb = [vk::Format::B8G8R8A8_SRGB, vk::Format::R8G8B8A8_SRGB];
    formats
        .iter()
        .find(|f| srgb.contains(&f.format) && f.color_space == vk::ColorSpaceKHR::SRGB_NONLINEAR)
        .or_else(|| {
            log::warn!("the surface has no sRGB format; colours will look too dark");
            formats.first()
        })
        .copied()
}

fn choose_present_mode(wanted: PresentMode, available: &[vk::PresentModeKHR]) -> vk::PresentModeKHR {
    let order: &[vk::PresentModeKHR] = match wanted {
        PresentMode::Vsync => &[],
        PresentMode::Mailbox => &[vk::PresentModeKHR::MAILBOX],
        PresentMode::Immediate => &[vk::PresentModeKHR::IMMEDIATE, vk::PresentModeKHR::MAILBOX],
    };
    order.iter().copied().find(|m| available.contains(m)).unwrap_or(vk::PresentModeKHR::FIFO)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn e(width: u32, height: u32) -> vk::Extent2D {
        vk::Extent2D { width, height }
    }

    #[test]
    fn a_zero_sized_window_skips_whatever_the_state() {
        assert_eq!(plan_frame(e(0, 0), false), FramePlan::Skip);
        assert_eq!(plan_frame(e(0, 0), true), FramePlan::Skip);
        assert_eq!(plan_frame(e(800, 0), true), FramePlan::Skip);
        assert_eq!(plan_frame(e(0, 600), false), FramePlan::Skip);
    }

    #[test]
    fn a_stale_swapchain_is_recreated_once_the_window_has_area_again() {
        // minimized -> restored: first skip, then recreate, then acquire as usual.
        assert_eq!(plan_frame(e(0, 0), true), FramePlan::Skip);
        assert_eq!(plan_frame(e(640, 480), true), FramePlan::Recreate);
        assert_eq!(plan_frame(e(640, 480), false), FramePlan::Acquire);
    }

    #[test]
    fn present_mode_falls_back_to_fifo() {
        let fifo_only = [vk::PresentModeKHR::FIFO];
        assert_eq!(choose_present_mode(PresentMode::Immediate, &fifo_only), vk::PresentModeKHR::FIFO);
        let all = [vk::PresentModeKHR::FIFO, vk::PresentModeKHR::MAILBOX, vk::PresentModeKHR::IMMEDIATE];
        assert_eq!(choose_present_mode(PresentMode::Immediate, &all), vk::PresentModeKHR::IMMEDIATE);
        assert_eq!(choose_present_mode(PresentMode::Mailbox, &all), vk::PresentModeKHR::MAILBOX);
        assert_eq!(choose_present_mode(PresentMode::Vsync, &all), vk::PresentModeKHR::FIFO);
    }

    #[test]
    fn prefers_an_srgb_surface_format() {
        let formats = [
            vk::SurfaceFormatKHR { format: vk::Format::B8G8R8A8_UNORM, color_space: vk::ColorSpaceKHR::SRGB_NONLINEAR },
            vk::SurfaceFormatKHR { format: vk::Format::B8G8R8A8_SRGB, color_space: vk::ColorSpaceKHR::SRGB_NONLINEAR },
        ];
        assert_eq!(choose_format(&formats).map(|f| f.format), Some(vk::Format::B8G8R8A8_SRGB));
    }
}
