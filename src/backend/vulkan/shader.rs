//! Shader modules from SPIR-V (checked by [`crate::backend::shader`] first).

use ash::vk;

use super::device::Device;
use crate::backend::shader::spirv_words;
use crate::error::{Result, VkResultExt};

impl Device {
    /// Creates a shader module from SPIR-V bytes (checked, then named `name`).
    pub fn create_shader_module(&self, name: &str, bytes: &[u8]) -> Result<vk::ShaderModule> {
        let words = spirv_words(name, bytes)?;
        let info = vk::ShaderModuleCreateInfo::default().code(&words);
        // SAFETY: `words` is a whole SPIR-V module.
        let module = unsafe { self.raw.create_shader_module(&info, None) }.vk("vkCreateShaderModule", name)?;
        self.set_name(module, name);
        Ok(module)
    }
}
