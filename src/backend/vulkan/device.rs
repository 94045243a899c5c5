//! Physical device selection and the logical device: the raw device and its queue, the memory
//! allocator, object names. It holds, without knowing their insides, the garbage queue
//! ([`super::garbage`]), the one-shot submitter ([`super::command`]) and the descriptor pools
//! ([`super::descriptor`]), and tears them down in order when the last resource lets it go.

use std::ffi::CString;
use std::mem::ManuallyDrop;
use std::sync::Mutex;

use ash::{ext::debug_utils, khr, vk};
use gpu_allocator::vulkan::{Allocator, AllocatorCreateDesc};

use super::command::OneShot;
use super::descriptor::{DescriptorAllocator, PooledSet};
use super::garbage::{Garbage, GarbageQueue};
use super::instance::Instance;
use super::pipeline_cache::DiskPipelineCache;
use crate::backend::validation::ValidationCounts;
use crate::error::{Error, Result, VkResultExt};

/// Optional features lucerna turns on when the device has them.
#[derive(Debug, Clone, Copy, Default)]
pub struct DeviceFeatures {
    /// `fillModeNonSolid`: wireframe pipelines.
    pub fill_mode_non_solid: bool,
    /// `samplerAnisotropy`, and the device's maximum.
    pub max_anisotropy: Option<f32>,
    /// 4× MSAA on colour and depth attachments.
    pub msaa_4x: bool,
    /// Point sizes drawn, in pixels: `pointSizeRange` with `largePoints` (turned on), else 1.
    pub point_size_range: (f32, f32),
    /// `hostQueryReset` (Vulkan 1.2): timestamp queries are reset from the CPU (GPU timing).
    pub host_query_reset: bool,
}

/// How large one buffer and one allocation may be: requests past these fail with an error
/// naming the object before any Vulkan call (a driver may abort, or the layer complain, past
/// them).
#[derive(Debug, Clone, Copy)]
pub struct MemoryLimits {
    /// `maxBufferSize` (Vulkan 1.3's maintenance4 limit).
    pub max_buffer_size: u64,
    /// The largest memory heap, in bytes: no single allocation can be larger.
    pub largest_heap: u64,
}

/// What the selection saw of one physical device.
#[derive(Debug, Clone)]
pub struct Candidate {
    /// `deviceName`.
    pub name: String,
    /// Discrete, integrated, virtual, CPU or other.
    pub device_type: vk::PhysicalDeviceType,
    /// `Err(reason)` when it lacks something lucerna needs.
    pub suitable: std::result::Result<(), String>,
}

/// Picks a device: `wanted` (a case-insensitive substring of the name) if given, else the best
/// type (discrete > integrated > virtual > CPU > other). Returns the index into `candidates`.
pub fn pick_device(candidates: &[Candidate], wanted: Option<&str>) -> Result<usize> {
    let found: Vec<String> = candidates
        .iter()
        .map(|c| match &c.suitable {
            Ok(()) => format!("{} ({:?})", c.name, c.device_type),
            Err(why) => format!("{} ({:?}, unsuitable: {why})", c.name, c.device_type),
        })
        .collect();
    let rank = |t: vk::PhysicalDeviceType| match t {
        vk::PhysicalDeviceType::DISCRETE_GPU => 0,
        vk::PhysicalDeviceType::INTEGRATED_GPU => 1,
        vk::PhysicalDeviceType::VIRTUAL_GPU => 2,
        vk::PhysicalDeviceType::CPU => 3,
        _ => 4,
    };
    let mut usable: Vec<usize> = (0..candidates.len()).filter(|&i| candidates[i].suitable.is_ok()).collect();
    if let Some(wanted) = wanted.filter(|w| !w.is_empty()) {
        let needle = wanted.to_lowercase();
        usable.retain(|&i| candidates[i].name.to_lowercase().contains(&needle));
        if usable.is_empty() {
            return Err(Error::NoDevice { reason: format!("LUCERNA_DEVICE={wanted:?} matches no suitable device"), found });
        }
    }
    usable.sort_by_key(|&i| rank(candidates[i].device_type));
    usable.first().copied().ok_or_else(|| Error::NoDevice {
        reason: if candidates.is_empty() {
            "the loader reports no Vulkan device".into()
        } else {
            "none supports Vulkan 1.3 with dynamic rendering and synchronization2".into()
        },
        found,
    })
}

/// The logical device and everything shared by the resources made from it.
///
/// Owns the [`Instance`], so an `Arc<Device>` held by a resource keeps the whole chain alive.
pub struct Device {
    /// The device functions.
    pub raw: ash::Device,
    /// The physical device in use.
    pub physical: vk::PhysicalDevice,
    /// Its properties (name, limits).
    pub properties: vk::PhysicalDeviceProperties,
    /// Optional features that are on.
    pub features: DeviceFeatures,
    /// Buffer and heap sizes.
    pub memory_limits: MemoryLimits,
    /// The graphics (and present) queue.
    pub queue: vk::Queue,
    /// Its family index.
    pub queue_family: u32,
    /// Swapchain functions, when the device was made for a window.
    pub swapchain_fn: Option<khr::swapchain::Device>,
    allocator: ManuallyDrop<Mutex<Allocator>>,
    debug_utils: Option<debug_utils::Device>,
    one_shot: Mutex<OneShot>,
    descriptors: Mutex<DescriptorAllocator>,
    garbage: GarbageQueue,
    pipeline_cache: DiskPipelineCache,
    /// The instance; dropped last.
    pub instance: ManuallyDrop<Instance>,
}

impl Device {
    /// Selects a physical device (honouring `LUCERNA_DEVICE`) and creates the logical device.
    /// With `surface`, the queue must be able to present to it and the swapchain extension is
    /// on; if creation fails the surface is destroyed before the instance.
    pub fn new(instance: Instance, surface: Option<vk::SurfaceKHR>) -> Result<Self> {
        let loader = surface.map(|_| khr::surface::Instance::new(&instance.entry, &instance.raw));
        let surface_pair = loader.as_ref().zip(surface);
        match Parts::create(&instance, surface_pair) {
            Ok(parts) => Ok(parts.into_device(instance)),
            Err(e) => {
                if let Some((loader, s)) = surface_pair {
                    // SAFETY: no swapchain was made for it.
                    unsafe { loader.destroy_surface(s, None) };
                }
                Err(e)
            }
        }
    }

    /// The device's name, e.g. `llvmpipe (LLVM 15.0.6, 256 bits)`.
    pub fn name(&self) -> String {
        device_name(&self.properties)
    }

    /// Names a Vulkan object for validation messages and debuggers (no-op without validation).
    pub fn set_name<H: vk::Handle>(&self, handle: H, name: &str) {
        let Some(debug_utils) = &self.debug_utils else { return };
        let Ok(name) = CString::new(name) else { return };
        let info = vk::DebugUtilsObjectNameInfoEXT::default().object_handle(handle).object_name(&name);
        // SAFETY: the handle belongs to this device. Naming failures are harmless, so ignored.
        let _ = unsafe { debug_utils.set_debug_utils_object_name(&info) };
    }

    /// The validation counter of this device's instance; it outlives the device.
    pub fn validation_counter(&self) -> std::sync::Arc<crate::backend::validation::ValidationCounter> {
        self.instance.validation_counter()
    }

    /// Validation counts of this device's instance.
    pub fn validation_counts(&self) -> ValidationCounts {
        self.instance.validation_counts()
    }

    pub(crate) fn allocator(&self) -> std::sync::MutexGuard<'_, Allocator> {
        // A poisoned lock means a panic elsewhere mid-allocation; the allocator is still usable.
        self.allocator.lock().unwrap_or_else(|e| e.into_inner())
    }

    /// Starts a new frame serial (called by the frame ring when it begins a frame).
    pub fn begin_frame_serial(&self) -> u64 {
        self.garbage.begin_frame()
    }

    /// Destroys `garbage` once every frame begun so far has finished on the GPU.
    pub fn defer_destroy(&self, garbage: impl Into<Garbage>) {
        self.garbage.push(garbage.into());
    }

    /// Frees deferred garbage of frames up to and including `completed_serial`.
    pub fn collect_garbage(&self, completed_serial: u64) {
        for garbage in self.garbage.take_ready(completed_serial) {
            // SAFETY: the frames that could use it are complete.
            unsafe { self.destroy_now(garbage) };
        }
    }

    /// Destroys a resource immediately.
    ///
    /// # Safety
    /// The GPU must no longer use it.
    pub unsafe fn destroy_now(&self, garbage: Garbage) {
        match garbage {
            Garbage::Buffer(b) => unsafe { self.destroy_buffer(b) },
            Garbage::Image(i) => unsafe { self.destroy_image(i) },
            Garbage::Pipeline(p) => unsafe { self.destroy_pipeline(p) },
            Garbage::Sampler(s) => unsafe { self.raw.destroy_sampler(s, None) },
            Garbage::DescriptorSet(s) => unsafe {
                let _ = self.raw.free_descriptor_sets(s.pool, &[s.set]);
            },
        }
    }

    /// Records commands with `record`, submits them and waits until they have executed.
    /// `what` names the work in error messages ("cube.vertices.staging").
    pub fn one_shot<R>(&self, what: &str, record: impl FnOnce(vk::CommandBuffer) -> R) -> Result<R> {
        let one_shot = self.one_shot.lock().unwrap_or_else(|e| e.into_inner());
        one_shot.submit(&self.raw, self.queue, what, record)
    }

    /// A descriptor set of `layout`, named `name`, from the device's pools.
    pub fn allocate_set(&self, layout: vk::DescriptorSetLayout, name: &str) -> Result<PooledSet> {
        let (set, new_pool) = self.descriptors.lock().unwrap_or_else(|e| e.into_inner()).allocate(&self.raw, layout, name)?;
        if let Some((pool, index)) = new_pool {
            self.set_name(pool, &format!("descriptor pool {index}"));
        }
        self.set_name(set.set, name);
        Ok(set)
    }

    /// A descriptor set layout from `(binding, type, stages)` triples, one descriptor each.
    pub fn create_set_layout(
        &self,
        name: &str,
        bindings: &[(u32, vk::DescriptorType, vk::ShaderStageFlags)],
    ) -> Result<vk::DescriptorSetLayout> {
        let layout = super::descriptor::create_set_layout(&self.raw, name, bindings)?;
        self.set_name(layout, name);
        Ok(layout)
    }

    /// The pipeline cache every pipeline is created through (kept on disk between runs).
    pub fn pipeline_cache(&self) -> vk::PipelineCache {
        self.pipeline_cache.handle
    }

    /// The file the pipeline cache is saved to when the device goes, if it has one.
    pub fn pipeline_cache_path(&self) -> Option<&std::path::Path> {
        self.pipeline_cache.path()
    }

    /// Waits until the device is idle.
    pub fn wait_idle(&self) -> Result<()> {
        // SAFETY: plain wait.
        unsafe { self.raw.device_wait_idle() }.vk("vkDeviceWaitIdle", "device")
    }
}

impl Drop for Device {
    fn drop(&mut self) {
        // SAFETY: every resource holding this device is gone (they hold an Arc); wait, free the
        // garbage, then tear down in reverse creation order.
        unsafe {
            let _ = self.raw.device_wait_idle();
            self.collect_garbage(u64::MAX);
            self.one_shot.get_mut().unwrap_or_else(|e| e.into_inner()).destroy(&self.raw);
            self.descriptors.get_mut().unwrap_or_else(|e| e.into_inner()).destroy(&self.raw);
            self.pipeline_cache.save_and_destroy(&self.raw);
            ManuallyDrop::drop(&mut self.allocator);
            self.raw.destroy_device(None);
            ManuallyDrop::drop(&mut self.instance);
        }
    }
}

/// A device under construction: everything but the instance that owns it.
struct Parts {
    raw: ash::Device,
    physical: vk::PhysicalDevice,
    properties: vk::PhysicalDeviceProperties,
    features: DeviceFeatures,
    memory_limits: MemoryLimits,
    queue: vk::Queue,
    queue_family: u32,
    swapchain_fn: Option<khr::swapchain::Device>,
    allocator: Allocator,
    debug_utils: Option<debug_utils::Device>,
    one_shot: OneShot,
    pipeline_cache: DiskPipelineCache,
}

impl Parts {
    fn create(instance: &Instance, surface: Option<(&khr::surface::Instance, vk::SurfaceKHR)>) -> Result<Self> {
        let (physical, queue_family) = select_physical(instance, surface)?;
        let raw_instance = &instance.raw;
        // SAFETY: `physical` came from this instance.
        let properties = unsafe { raw_instance.get_physical_device_properties(physical) };
        let supported = unsafe { raw_instance.get_physical_device_features(physical) };
        let limits = &properties.limits;
        let msaa_4x = limits.framebuffer_color_sample_counts.contains(vk::SampleCountFlags::TYPE_4)
            && limits.framebuffer_depth_sample_counts.contains(vk::SampleCountFlags::TYPE_4);
        let mut supported12 = vk::PhysicalDeviceVulkan12Features::default();
        let mut supported2 = vk::PhysicalDeviceFeatures2::default().push_next(&mut supported12);
        // SAFETY: a plain query on a 1.3 device (checked by the selection).
        unsafe { raw_instance.get_physical_device_features2(physical, &mut supported2) };
        let host_query_reset = supported12.host_query_reset == vk::TRUE;
        let features = DeviceFeatures {
            host_query_reset,
            fill_mode_non_solid: supported.fill_mode_non_solid == vk::TRUE,
            max_anisotropy: (supported.sampler_anisotropy == vk::TRUE).then_some(limits.max_sampler_anisotropy),
            msaa_4x,
            point_size_range: match supported.large_points == vk::TRUE {
                true => (limits.point_size_range[0].max(1.0), limits.point_size_range[1].max(1.0)),
                false => (1.0, 1.0),
            },
        };
        let memory_limits = memory_limits(raw_instance, physical);
        let core = vk::PhysicalDeviceFeatures::default()
            .large_points(supported.large_points == vk::TRUE)
            .fill_mode_non_solid(features.fill_mode_non_solid)
            .sampler_anisotropy(features.max_anisotropy.is_some());
        let mut v13 = vk::PhysicalDeviceVulkan13Features::default().dynamic_rendering(true).synchronization2(true);
        let mut v12 = vk::PhysicalDeviceVulkan12Features::default().host_query_reset(host_query_reset);
        let priorities = [1.0f32];
        let queue_info = [vk::DeviceQueueCreateInfo::default().queue_family_index(queue_family).queue_priorities(&priorities)];
        let mut extensions = Vec::new();
        if surface.is_some() {
            extensions.push(khr::swapchain::NAME.as_ptr());
        }
        let info = vk::DeviceCreateInfo::default()
            .queue_create_infos(&queue_info)
            .enabled_extension_names(&extensions)
            .enabled_features(&core)
            .push_next(&mut v13)
            .push_next(&mut v12);
        let name = device_name(&properties);
        // SAFETY: valid physical device and create info.
        let raw = unsafe { raw_instance.create_device(physical, &info, None) }.vk("vkCreateDevice", &name)?;
        // SAFETY: family and index 0 were requested above.
        let queue = unsafe { raw.get_device_queue(queue_family, 0) };
        let debug_utils = instance.validation_enabled().then(|| debug_utils::Device::new(raw_instance, &raw));
        let swapchain_fn = surface.is_some().then(|| khr::swapchain::Device::new(raw_instance, &raw));
        let allocator = match Allocator::new(&AllocatorCreateDesc {
            instance: raw_instance.clone(),
            device: raw.clone(),
            physical_device: physical,
            debug_settings: Default::default(),
            buffer_device_address: false,
            allocation_sizes: Default::default(),
        }) {
            Ok(a) => a,
            Err(source) => {
                unsafe { raw.destroy_device(None) };
                return Err(Error::Allocation { object: "allocator".into(), source });
            }
        };
        let one_shot = match OneShot::new(&raw, queue_family) {
            Ok(o) => o,
            Err(e) => {
                drop(allocator);
                // SAFETY: nothing else was created from the device.
                unsafe { raw.destroy_device(None) };
                return Err(e);
            }
        };
        let pipeline_cache = match DiskPipelineCache::new(&raw, &properties) {
            Ok(c) => c,
            Err(e) => {
                // SAFETY: nothing of the one-shot pool or the allocator is in use.
                unsafe {
                    let mut one_shot = one_shot;
                    one_shot.destroy(&raw);
                    drop(allocator);
                    raw.destroy_device(None);
                }
                return Err(e);
            }
        };
        log::info!("lucerna: using {name} ({:?})", properties.device_type);
        Ok(Parts {
            raw,
            physical,
            properties,
            features,
            memory_limits,
            queue,
            queue_family,
            swapchain_fn,
            allocator,
            debug_utils,
            one_shot,
            pipeline_cache,
        })
    }

    fn into_device(self, instance: Instance) -> Device {
        let device = Device {
            raw: self.raw,
            physical: self.physical,
            properties: self.properties,
            features: self.features,
            memory_limits: self.memory_limits,
            queue: self.queue,
            queue_family: self.queue_family,
            swapchain_fn: self.swapchain_fn,
            allocator: ManuallyDrop::new(Mutex::new(self.allocator)),
            debug_utils: self.debug_utils,
            one_shot: Mutex::new(self.one_shot),
            descriptors: Mutex::new(Default::default()),
            garbage: GarbageQueue::default(),
            pipeline_cache: self.pipeline_cache,
            instance: ManuallyDrop::new(instance),
        };
        device.set_name(device.queue, "graphics queue");
        {
            let (pool, cmd, fence) = device.one_shot.lock().unwrap_or_else(|e| e.into_inner()).handles();
            device.set_name(pool, "one-shot pool");
            device.set_name(cmd, "one-shot commands");
            device.set_name(fence, "one-shot fence");
        }
        device
    }
}

fn device_name(properties: &vk::PhysicalDeviceProperties) -> String {
    properties.device_name_as_c_str().map(|n| n.to_string_lossy().into_owned()).unwrap_or_else(|_| "unnamed device".into())
}

fn select_physical(instance: &Instance, surface: Option<(&khr::surface::Instance, vk::SurfaceKHR)>) -> Result<(vk::PhysicalDevice, u32)> {
    let raw = &instance.raw;
    // SAFETY: plain queries on a valid instance.
    let physicals = unsafe { raw.enumerate_physical_devices() }.vk("vkEnumeratePhysicalDevices", "instance")?;
    let mut candidates = Vec::new();
    let mut families = Vec::new();
    for &pd in &physicals {
        let props = unsafe { raw.get_physical_device_properties(pd) };
        let family = graphics_family(raw, pd, surface);
        let suitable = check_suitable(raw, pd, &props, family);
        candidates.push(Candidate { name: device_name(&props), device_type: props.device_type, suitable });
        families.push(family.unwrap_or(0));
    }
    let wanted = std::env::var("LUCERNA_DEVICE").ok();
    let index = pick_device(&candidates, wanted.as_deref())?;
    Ok((physicals[index], families[index]))
}

fn graphics_family(raw: &ash::Instance, pd: vk::PhysicalDevice, surface: Option<(&khr::surface::Instance, vk::SurfaceKHR)>) -> Option<u32> {
    // SAFETY: plain queries.
    let families = unsafe { raw.get_physical_device_queue_family_properties(pd) };
    families.iter().enumerate().find_map(|(i, f)| {
        let i = i as u32;
        let graphics = f.queue_flags.contains(vk::QueueFlags::GRAPHICS);
        let present = match surface {
            Some((loader, s)) => unsafe { loader.get_physical_device_surface_support(pd, i, s) }.unwrap_or(false),
            None => true,
        };
        (graphics && present).then_some(i)
    })
}

fn check_suitable(
    raw: &ash::Instance,
    pd: vk::PhysicalDevice,
    props: &vk::PhysicalDeviceProperties,
    family: Option<u32>,
) -> std::result::Result<(), String> {
    if props.api_version < vk::API_VERSION_1_3 {
        return Err(format!("Vulkan {}.{} < 1.3", vk::api_version_major(props.api_version), vk::api_version_minor(props.api_version)));
    }
    let mut v13 = vk::PhysicalDeviceVulkan13Features::default();
    let mut features = vk::PhysicalDeviceFeatures2::default().push_next(&mut v13);
    // SAFETY: plain query on a 1.3 device.
    unsafe { raw.get_physical_device_features2(pd, &mut features) };
    if v13.dynamic_rendering != vk::TRUE || v13.synchronization2 != vk::TRUE {
        return Err("no dynamicRendering / synchronization2".into());
    }
    if family.is_none() {
        return Err("no queue family with graphics (and present) support".into());
    }
    Ok(())
}

fn memory_limits(instance: &ash::Instance, physical: vk::PhysicalDevice) -> MemoryLimits {
    let mut maintenance4 = vk::PhysicalDeviceMaintenance4Properties::default();
    let mut properties = vk::PhysicalDeviceProperties2::default().push_next(&mut maintenance4);
    // SAFETY: `physical` came from this instance, which is Vulkan 1.3 (maintenance4 is core).
    let memory = unsafe {
        instance.get_physical_device_properties2(physical, &mut properties);
        instance.get_physical_device_memory_properties(physical)
    };
    let heaps = &memory.memory_heaps[..memory.memory_heap_count as usize];
    MemoryLimits { max_buffer_size: maintenance4.max_buffer_size, largest_heap: heaps.iter().map(|h| h.size).max().unwrap_or(0) }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn c(name: &str, t: vk::PhysicalDeviceType, ok: bool) -> Candidate {
        Candidate { name: name.into(), device_type: t, suitable: if ok { Ok(()) } else { Err("old".into()) } }
    }

    #[test]
    fn prefers_discrete_then_integrated_then_cpu() {
        let list = [
            c("llvmpipe", vk::PhysicalDeviceType::CPU, true),
            c("Intel UHD", vk::PhysicalDeviceType::INTEGRATED_GPU, true),
            c("NVIDIA H100", vk::PhysicalDeviceType::DISCRETE_GPU, true),
        ];
        assert_eq!(pick_device(&list, None).ok(), Some(2));
        assert_eq!(pick_device(&list[..2], None).ok(), Some(1));
        assert_eq!(pick_device(&list[..1], None).ok(), Some(0));
    }

    #[test]
    fn picks_by_case_insensitive_substring_and_lists_devices_on_no_match() {
        let list =
            [c("llvmpipe (LLVM 15)", vk::PhysicalDeviceType::CPU, true), c("NVIDIA H100", vk::PhysicalDeviceType::DISCRETE_GPU, true)];
        assert_eq!(pick_device(&list, Some("LLVMPIPE")).ok(), Some(0));
        let err = pick_device(&list, Some("radeon")).err().map(|e| e.to_string()).unwrap_or_default();
        assert!(err.contains("radeon") && err.contains("llvmpipe (LLVM 15)") && err.contains("NVIDIA H100"), "{err}");
    }

    #[test]
    fn skips_unsuitable_devices_and_reports_why() {
        let list = [c("old gpu", vk::PhysicalDeviceType::DISCRETE_GPU, false), c("llvmpipe", vk::PhysicalDeviceType::CPU, true)];
        assert_eq!(pick_device(&list, None).ok(), Some(1));
        let err = pick_device(&list[..1], None).err().map(|e| e.to_string()).unwrap_or_default();
        assert!(err.contains("unsuitable: old"), "{err}");
        assert!(pick_device(&[], None).is_err());
    }
}
