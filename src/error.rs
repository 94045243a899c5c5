//! The one error type of lucerna, and the `Result` alias every fallible call returns.

use std::path::PathBuf;

use ash::vk;

/// Everything that can go wrong in lucerna, with enough context to say what, where and why.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// A Vulkan call failed. `object` names what it was working on ("cube.vertices").
    #[error("{call} failed on {object}: {result}")]
    Vulkan {
        /// The Vulkan entry point, e.g. `vkCreateBuffer`.
        call: &'static str,
        /// The debug name of the object involved.
        object: String,
        /// The driver's result code.
        result: vk::Result,
    },
    /// The Vulkan loader (libvulkan.so.1) could not be loaded.
    #[error("cannot load the Vulkan loader: {0} (install libvulkan1 and mesa-vulkan-drivers: scripts/install-deps.sh)")]
    Loader(String),
    /// Validation was forced on (`LUCERNA_VALIDATION=1` or the test harness) but the layer is missing.
    #[error(
        "the Khronos validation layer (VK_LAYER_KHRONOS_validation) is not installed, but validation was requested (install vulkan-validationlayers, or set LUCERNA_VALIDATION=0)"
    )]
    ValidationLayerMissing,
    /// No physical device fits: none at all, none with Vulkan 1.3 features, or none matching `LUCERNA_DEVICE`.
    #[error("no suitable Vulkan device: {reason}; devices found: [{}]", found.join(", "))]
    NoDevice {
        /// Why none was picked.
        reason: String,
        /// The names of every device the loader reported.
        found: Vec<String>,
    },
    /// A resource is larger than the device can hold (a buffer past its size limit or its
    /// largest memory heap).
    #[error("{object}: {bytes} bytes do not fit: {reason}")]
    OutOfMemory {
        /// The resource's debug name.
        object: String,
        /// Bytes asked for.
        bytes: u64,
        /// The limit it passes.
        reason: String,
    },
    /// The device was lost (a GPU reset, a driver crash or a hang the driver gave up on): the
    /// context cannot draw again; make a new one.
    #[error("{call} on {object}: the device was lost (GPU reset, driver crash or hang); this context cannot draw again: create a new one")]
    DeviceLost {
        /// The Vulkan entry point that reported it.
        call: &'static str,
        /// The debug name of the object involved.
        object: String,
    },
    /// gpu-allocator refused an allocation.
    #[error("allocating memory for {object}: {source}")]
    Allocation {
        /// The debug name of the resource.
        object: String,
        /// The allocator's reason.
        source: gpu_allocator::AllocationError,
    },
    /// Creating or using the window (winit) failed.
    #[error("window: {0}")]
    Window(String),
    /// A file could not be read or written.
    #[error("{}: {source}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// The operating system's reason.
        source: std::io::Error,
    },
    /// Encoding or decoding an image file failed.
    #[error("{}: {source}", path.display())]
    Image {
        /// The image file.
        path: PathBuf,
        /// The codec's reason.
        source: image::ImageError,
    },
    /// A model file (OBJ, MTL) is malformed: the file, the line when known, and why.
    #[error("{}{}: {reason}", path.display(), line.map(|l| format!(":{l}")).unwrap_or_default())]
    Model {
        /// The file.
        path: PathBuf,
        /// 1-based line number, when the parser knows it.
        line: Option<usize>,
        /// What is wrong.
        reason: String,
    },
    /// A glTF file is malformed or uses what lucerna cannot load: the file, where in it (a JSON
    /// path such as `meshes[3].primitives[0].attributes.POSITION`, or a GLB chunk), and why.
    #[error("{}: {at}: {reason}", path.display())]
    Gltf {
        /// The file.
        path: PathBuf,
        /// Where in the file.
        at: String,
        /// What is wrong.
        reason: String,
    },
    /// A model names a file its [`ReferencePolicy`](crate::asset::ReferencePolicy) does not let
    /// it read: an absolute path, a `..` or a symbolic link that leads outside its folder, a
    /// `file://` URI. Nothing was read from it.
    #[error("{}: {at}: `{reference}` {reason}", model.display())]
    Reference {
        /// The model file (or material library) that names it.
        model: PathBuf,
        /// Where it is named: a JSON path (`images[2].uri`) or a line (`line 3 (mtllib)`).
        at: String,
        /// The reference as the file writes it.
        reference: String,
        /// Why it is refused.
        reason: String,
    },
    /// A load went past one of its [`LoadLimits`](crate::asset::LoadLimits): the file, where,
    /// which limit and by how much. Nothing past the limit was read or allocated.
    #[error("{}: {at}: {reason}", path.display())]
    Limit {
        /// The file being loaded.
        path: PathBuf,
        /// Where in it (a JSON path, a line, or the file itself).
        at: String,
        /// The `LoadLimits` field passed (`decoded_bytes`).
        limit: &'static str,
        /// What the load would have used with it.
        value: u64,
        /// The limit's value.
        max: u64,
        /// What asked for it, the value and the limit, in words.
        reason: String,
    },
    /// A shader module is malformed or does not match what the host expects.
    #[error("shader {name}: {reason}")]
    Shader {
        /// The shader's name (file name for built-in ones).
        name: String,
        /// What is wrong.
        reason: String,
    },
    /// A caller passed an invalid value (bad command-line argument, out-of-range setting).
    #[error("{0}")]
    InvalidArgument(String),
    /// No backend could start: each one tried, and why it failed.
    #[error("no graphics backend could start: {0}")]
    NoBackend(String),
    /// An OpenGL or EGL call failed: what was being done, and the driver's reason.
    #[error("OpenGL: {0}")]
    Gl(String),
}

/// `Result` with lucerna's [`Error`].
pub type Result<T, E = Error> = std::result::Result<T, E>;

/// Turns `ash` results into [`Error::Vulkan`] naming the call and the object.
pub(crate) trait VkResultExt<T> {
    /// Attaches the Vulkan entry point and the object's name to a failure.
    fn vk(self, call: &'static str, object: &str) -> Result<T>;
}

impl<T> VkResultExt<T> for std::result::Result<T, vk::Result> {
    fn vk(self, call: &'static str, object: &str) -> Result<T> {
        self.map_err(|result| match result {
            vk::Result::ERROR_DEVICE_LOST => Error::DeviceLost { call, object: object.to_string() },
            result => Error::Vulkan { call, object: object.to_string(), result },
        })
    }
}

impl Error {
    /// An [`Error::Io`] for `path`.
    pub fn io_error(path: impl Into<PathBuf>, source: std::io::Error) -> Self {
        Error::Io { path: path.into(), source }
    }

    pub(crate) fn io(path: impl Into<PathBuf>, source: std::io::Error) -> Self {
        Error::Io { path: path.into(), source }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_lost_device_is_its_own_error_saying_what_to_do() {
        let lost: Result<()> = Err(vk::Result::ERROR_DEVICE_LOST).vk("vkQueueSubmit", "frame 1");
        let message = lost.unwrap_err().to_string();
        assert!(message.starts_with("vkQueueSubmit on frame 1: the device was lost") && message.contains("create a new one"), "{message}");
        let other: Result<()> = Err(vk::Result::ERROR_OUT_OF_DEVICE_MEMORY).vk("vkAllocateMemory", "cube.vertices");
        assert!(matches!(other, Err(Error::Vulkan { result: vk::Result::ERROR_OUT_OF_DEVICE_MEMORY, .. })));
    }
}
