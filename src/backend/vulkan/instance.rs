//! The Vulkan instance: loader, validation layer and debug messenger.

use std::ffi::{CStr, CString, c_char};
use std::sync::Arc;

use ash::{ext::debug_utils, vk};

use super::validation;
use crate::backend::validation::{ValidationCounter, ValidationCounts, ValidationMode};
use crate::error::{Error, Result, VkResultExt};

const VALIDATION_LAYER: &CStr = c"VK_LAYER_KHRONOS_validation";

/// What the instance is created with.
#[derive(Debug, Clone, Default)]
pub struct InstanceDesc<'a> {
    /// The application's name, reported to the driver.
    pub app_name: &'a str,
    /// Validation policy.
    pub validation: ValidationMode,
    /// Instance extensions the window system needs (from `ash_window::enumerate_required_extensions`).
    pub surface_extensions: &'a [*const c_char],
}

/// A Vulkan 1.3 instance, with the validation messenger when validation is on.
pub struct Instance {
    /// The loaded Vulkan library.
    pub entry: ash::Entry,
    /// The instance functions.
    pub raw: ash::Instance,
    debug_utils: Option<(debug_utils::Instance, vk::DebugUtilsMessengerEXT)>,
    // Shared so its address, handed to the messenger as user data, never moves, and so the
    // counts can still be read after the instance (and its destruction messages) are gone.
    counter: Arc<ValidationCounter>,
}

impl Instance {
    /// Loads Vulkan and creates the instance.
    pub fn new(desc: &InstanceDesc<'_>) -> Result<Self> {
        // SAFETY: loading the system loader library; its initialisers are trusted.
        let entry = unsafe { ash::Entry::load() }.map_err(|e| Error::Loader(e.to_string()))?;
        let validation = match desc.validation.wanted() {
            Some(forced) => {
                let present = layer_present(&entry)?;
                if !present && forced {
                    return Err(Error::ValidationLayerMissing);
                }
                if !present {
                    log::warn!(
                        "validation requested by a debug build but VK_LAYER_KHRONOS_validation is not installed; running without it"
                    );
                }
                present
            }
            None => false,
        };
        let counter = Arc::new(if validation { ValidationCounter::for_instance() } else { ValidationCounter::detached() });

        let app_name = CString::new(desc.app_name).unwrap_or_default();
        let app_info = vk::ApplicationInfo::default()
            .application_name(&app_name)
            .engine_name(c"lucerna")
            .engine_version(vk::make_api_version(0, 0, 1, 0))
            .api_version(vk::API_VERSION_1_3);
        let mut extensions: Vec<*const c_char> = desc.surface_extensions.to_vec();
        let mut layers: Vec<*const c_char> = Vec::new();
        if validation {
            extensions.push(debug_utils::NAME.as_ptr());
            layers.push(VALIDATION_LAYER.as_ptr());
        }
        let mut messenger_info = messenger_create_info(&counter);
        let mut info =
            vk::InstanceCreateInfo::default().application_info(&app_info).enabled_extension_names(&extensions).enabled_layer_names(&layers);
        if validation {
            // Chained too, so instance creation and destruction are validated as well.
            info = info.push_next(&mut messenger_info);
        }
        // SAFETY: every pointer in `info` outlives the call.
        let raw = unsafe { entry.create_instance(&info, None) }.vk("vkCreateInstance", desc.app_name)?;
        let debug_utils = if validation {
            let loader = debug_utils::Instance::new(&entry, &raw);
            let info = messenger_create_info(&counter);
            // SAFETY: valid instance; the counter outlives the messenger (destroyed in Drop first).
            match unsafe { loader.create_debug_utils_messenger(&info, None) } {
                Ok(messenger) => Some((loader, messenger)),
                Err(result) => {
                    // SAFETY: nothing else was created from this instance yet.
                    unsafe { raw.destroy_instance(None) };
                    return Err(Error::Vulkan { call: "vkCreateDebugUtilsMessengerEXT", object: desc.app_name.into(), result });
                }
            }
        } else {
            None
        };
        Ok(Instance { entry, raw, debug_utils, counter })
    }

    /// True when the validation layer and messenger are active.
    pub fn validation_enabled(&self) -> bool {
        self.debug_utils.is_some()
    }

    /// This instance's validation message counts.
    pub fn validation_counts(&self) -> ValidationCounts {
        self.counter.counts()
    }

    /// The counter itself, readable after the instance is destroyed.
    pub fn validation_counter(&self) -> Arc<ValidationCounter> {
        self.counter.clone()
    }

    /// The process-wide counts (all instances).
    pub fn process_validation_counts() -> ValidationCounts {
        crate::backend::validation::process_counts()
    }
}

impl Drop for Instance {
    fn drop(&mut self) {
        // SAFETY: the owner destroyed every child object (the Device is dropped before this).
        unsafe {
            if let Some((loader, messenger)) = self.debug_utils.take() {
                loader.destroy_debug_utils_messenger(messenger, None);
            }
            self.raw.destroy_instance(None);
        }
    }
}

fn layer_present(entry: &ash::Entry) -> Result<bool> {
    // SAFETY: plain query.
    let layers = unsafe { entry.enumerate_instance_layer_properties() }.vk("vkEnumerateInstanceLayerProperties", "instance")?;
    Ok(layers.iter().any(|l| l.layer_name_as_c_str().is_ok_and(|n| n == VALIDATION_LAYER)))
}

fn messenger_create_info(counter: &ValidationCounter) -> vk::DebugUtilsMessengerCreateInfoEXT<'static> {
    vk::DebugUtilsMessengerCreateInfoEXT::default()
        .message_severity(vk::DebugUtilsMessageSeverityFlagsEXT::WARNING | vk::DebugUtilsMessageSeverityFlagsEXT::ERROR)
        .message_type(
            vk::DebugUtilsMessageTypeFlagsEXT::GENERAL
                | vk::DebugUtilsMessageTypeFlagsEXT::VALIDATION
                | vk::DebugUtilsMessageTypeFlagsEXT::PERFORMANCE,
        )
        .pfn_user_callback(Some(validation::messenger_callback))
        .user_data(counter as *const ValidationCounter as *mut std::ffi::c_void)
}
