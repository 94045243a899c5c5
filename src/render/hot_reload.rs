//! Shader hot reload (cargo feature `hot-reload`): pipelines made from GLSL files at run time
//! ([`Gfx::load_pipeline`]) are rebuilt when a file they read changes on disk.
//!
//! A watcher thread (`notify`) marks a pipeline changed when anything in its shaders' folders
//! (and their `include/` folder) is written; at the start of the next frame the app loop
//! recompiles it (shaderc at run time, through `lucerna_build::compile_file`, the same
//! compiler and GL translation a build script uses), so reloads happen between frames and a
//! headless run stays reproducible. A new pipeline replaces the old only when its SPIR-V
//! differs. A compile or link error keeps the last good pipeline drawing and shows the error
//! (file:line and message) at the bottom of every frame, in the built-in font, until a later
//! edit compiles; [`ShaderPipeline::error`] gives it to code.
//!
//! The built-in shaders reload the same way once a context watches their sources
//! ([`Gfx::watch_builtin_shaders`], e.g. `lucerna::shaders::SOURCE_DIR` while working on the
//! engine): every one is recompiled, the changed ones replace the embedded ones for this
//! context's thread, and the backend rebuilds the pipelines made from them.

use std::cell::{Cell, Ref, RefCell};
use std::panic::Location;
use std::path::{Path, PathBuf};
use std::rc::{Rc, Weak};
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};

use notify::Watcher;

use super::gfx::Gfx;
use super::resources::Pipeline;
use crate::backend::{Blend, Cull, PipelineDesc, Topology, VertexLayout};
use crate::error::{Error, Result};

/// A pipeline whose shaders are files, rebuilt when they change. Draw with
/// [`ShaderPipeline::pipeline`]; dropping it stops watching.
pub struct ShaderPipeline {
    state: Rc<Reloadable>,
}

/// What a pipeline is made of besides its shaders: a [`PipelineDesc`] without borrows.
struct Recipe {
    name: String,
    vertex_layout: VertexLayout,
    topology: Topology,
    cull: Cull,
    wireframe: bool,
    depth_test: bool,
    depth_write: bool,
    blend: Blend,
    push_constant_size: u32,
    specialization: Vec<(u32, u32)>,
}

pub(crate) struct Reloadable {
    recipe: Recipe,
    vertex: PathBuf,
    fragment: PathBuf,
    include_dir: PathBuf,
    site: &'static Location<'static>,
    pipeline: RefCell<Pipeline>,
    /// The SPIR-V of both stages the pipeline was made from (an edit that compiles to the same
    /// code makes no new pipeline).
    spirv: RefCell<(Vec<u8>, Vec<u8>)>,
    error: RefCell<Option<String>>,
    reloads: Cell<u64>,
    /// Set by the watcher thread, taken by [`Gfx::reload_shaders`].
    changed: Arc<AtomicBool>,
    _watcher: notify::RecommendedWatcher,
}

/// The pipelines of a `Gfx` that reload (weak: dropping a [`ShaderPipeline`] removes it), and
/// the watch on the built-in shaders' sources.
#[derive(Default)]
pub(crate) struct Registry(RefCell<Vec<Weak<Reloadable>>>, RefCell<Option<BuiltinWatch>>);

/// The built-in shaders' source folder under watch.
pub(crate) struct BuiltinWatch {
    dir: PathBuf,
    changed: Arc<AtomicBool>,
    /// The SPIR-V each file compiled to last (empty until the first reload).
    last: std::collections::HashMap<String, Vec<u8>>,
    error: Option<String>,
    _watcher: notify::RecommendedWatcher,
}

impl Drop for BuiltinWatch {
    fn drop(&mut self) {
        // Back to the embedded shaders for whatever this thread makes next.
        crate::shaders::reloaded::clear();
    }
}

impl ShaderPipeline {
    /// The pipeline to draw with: the latest that compiled.
    pub fn pipeline(&self) -> Ref<'_, Pipeline> {
        self.state.pipeline.borrow()
    }

    /// The error of the latest edit, while it does not compile or link (the last good pipeline
    /// still draws): the shader file, line and compiler message.
    pub fn error(&self) -> Option<String> {
        self.state.error.borrow().clone()
    }

    /// Times the pipeline was rebuilt from an edit.
    pub fn reloads(&self) -> u64 {
        self.state.reloads.get()
    }

    /// The watcher has seen a change that the next frame will reload.
    pub fn changed_on_disk(&self) -> bool {
        self.state.changed.load(Ordering::Acquire)
    }
}

impl Gfx {
    /// A pipeline from the GLSL files `vertex` and `fragment` (`.vert`, `.frag`), compiled now
    /// and again whenever they (or what they `#include`, next to them or in their folder's
    /// `include/`) change on disk; `desc` gives everything else (its SPIR-V fields are not
    /// read). The first compile must succeed: its error is returned, naming the file and line.
    #[track_caller]
    pub fn load_pipeline(&self, desc: &PipelineDesc<'_>, vertex: impl AsRef<Path>, fragment: impl AsRef<Path>) -> Result<ShaderPipeline> {
        let site = Location::caller();
        let (vertex, fragment) = (vertex.as_ref().to_path_buf(), fragment.as_ref().to_path_buf());
        let include_dir = vertex.parent().unwrap_or(Path::new(".")).join("include");
        let recipe = Recipe {
            name: desc.name.to_string(),
            vertex_layout: desc.vertex_layout.clone(),
            topology: desc.topology,
            cull: desc.cull,
            wireframe: desc.wireframe,
            depth_test: desc.depth_test,
            depth_write: desc.depth_write,
            blend: desc.blend,
            push_constant_size: desc.push_constant_size,
            specialization: desc.specialization.to_vec(),
        };
        let spirv = compile(&vertex, &fragment, &include_dir).map_err(|reason| Error::Shader { name: desc.name.into(), reason })?;
        let pipeline = self.create_pipeline_at(&recipe.desc(&spirv), site)?;
        let changed = Arc::new(AtomicBool::new(false));
        let watcher = watch(&[&vertex, &fragment], &include_dir, changed.clone())?;
        let state = Rc::new(Reloadable {
            recipe,
            vertex,
            fragment,
            include_dir,
            site,
            pipeline: RefCell::new(pipeline),
            spirv: RefCell::new(spirv),
            error: RefCell::new(None),
            reloads: Cell::new(0),
            changed,
            _watcher: watcher,
        });
        self.reloadable.0.borrow_mut().push(Rc::downgrade(&state));
        Ok(ShaderPipeline { state })
    }

    /// Watches the built-in shaders' sources in `dir` (a copy of lucerna's `shaders/`, with its
    /// `include/`; [`crate::shaders::SOURCE_DIR`] is where they were built from): when a file
    /// there changes, the next frame recompiles them all and the changed ones replace the
    /// embedded ones, for this context's thread; a failing edit changes nothing and shows its
    /// error in the frame. Replaces an earlier watch.
    pub fn watch_builtin_shaders(&self, dir: impl AsRef<Path>) -> Result<()> {
        let dir = dir.as_ref().to_path_buf();
        if !dir.is_dir() {
            return Err(Error::InvalidArgument(format!("{}: no such folder of built-in shaders to watch", dir.display())));
        }
        let changed = Arc::new(AtomicBool::new(false));
        let watcher = watch(&[&dir.join("lit.vert")], &dir.join("include"), changed.clone())?;
        let watch = BuiltinWatch { dir, changed, last: Default::default(), error: None, _watcher: watcher };
        *self.reloadable.1.borrow_mut() = Some(watch);
        Ok(())
    }

    /// Whether a watched shader file changed on disk and the next frame will recompile it.
    pub fn shader_changes_pending(&self) -> bool {
        let builtin = self.reloadable.1.borrow().as_ref().is_some_and(|w| w.changed.load(Ordering::Acquire));
        builtin || self.reloadable.0.borrow().iter().filter_map(Weak::upgrade).any(|s| s.changed.load(Ordering::Acquire))
    }

    /// Recompiles the pipelines whose files changed since the last call (the app loop calls it
    /// before each frame), and the built-in shaders when watched; returns how many pipelines
    /// (all made from the built-in shaders counting as one) were rebuilt. One that fails keeps
    /// its last good pipeline and its error ([`ShaderPipeline::error`]).
    pub fn reload_shaders(&self) -> usize {
        let mut rebuilt = usize::from(self.reload_builtin());
        let mut live = std::mem::take(&mut *self.reloadable.0.borrow_mut());
        live.retain(|w| w.strong_count() > 0);
        for state in live.iter().filter_map(Weak::upgrade) {
            if state.changed.swap(false, Ordering::AcqRel) && self.reload(&state) {
                rebuilt += 1;
            }
        }
        // Back in place without a new allocation each frame (none is registered meanwhile,
        // but keep any that were).
        let mut registry = self.reloadable.0.borrow_mut();
        live.append(&mut registry);
        *registry = live;
        rebuilt
    }

    /// The errors of every reloading pipeline whose latest edit fails, for the frame to show.
    pub(crate) fn shader_errors(&self) -> Vec<String> {
        let builtin = self.reloadable.1.borrow().as_ref().and_then(|w| w.error.clone());
        builtin
            .into_iter()
            .chain(self.reloadable.0.borrow().iter().filter_map(Weak::upgrade).filter_map(|s| s.error.borrow().clone()))
            .collect()
    }

    /// Recompiles the built-in shaders when their folder changed; true when pipelines were rebuilt.
    fn reload_builtin(&self) -> bool {
        let mut guard = self.reloadable.1.borrow_mut();
        let Some(watch) = guard.as_mut().filter(|w| w.changed.swap(false, Ordering::AcqRel)) else { return false };
        let compiled = compile_folder(&watch.dir);
        let changed = compiled.map(|all| {
            let changed: Vec<_> = all.into_iter().filter(|(name, c)| watch.last.get(name) != Some(&c.spirv)).collect();
            for (name, c) in &changed {
                watch.last.insert(name.clone(), c.spirv.clone());
                crate::shaders::reloaded::set(name, c.spirv.clone(), c.gl_source.clone());
            }
            changed.len()
        });
        let rebuilt = match changed {
            Ok(0) => Ok(false),
            Ok(n) => self.backend.rebuild_builtin_pipelines().map(|()| {
                log::info!("{n} built-in shaders reloaded from {}", watch.dir.display());
                true
            }),
            Err(e) => Err(e),
        };
        match rebuilt {
            Ok(done) => {
                watch.error = None;
                done
            }
            Err(reason) => {
                log::warn!("built-in shaders: {reason} (the last good ones still draw)");
                watch.error = Some(reason.to_string());
                false
            }
        }
    }

    fn reload(&self, state: &Reloadable) -> bool {
        let built = compile(&state.vertex, &state.fragment, &state.include_dir).and_then(|spirv| {
            if *state.spirv.borrow() == spirv {
                return Ok(None);
            }
            let pipeline = self.create_pipeline_at(&state.recipe.desc(&spirv), state.site).map_err(|e| e.to_string())?;
            Ok(Some((pipeline, spirv)))
        });
        match built {
            Ok(new) => {
                *state.error.borrow_mut() = None;
                let Some((pipeline, spirv)) = new else { return false };
                // The old pipeline is released once the frames using it have finished.
                *state.pipeline.borrow_mut() = pipeline;
                *state.spirv.borrow_mut() = spirv;
                state.reloads.set(state.reloads.get() + 1);
                log::info!("shader pipeline {} reloaded", state.recipe.name);
                true
            }
            Err(reason) => {
                log::warn!("shader pipeline {}: {reason} (the last good pipeline still draws)", state.recipe.name);
                *state.error.borrow_mut() = Some(reason);
                false
            }
        }
    }
}

impl Recipe {
    fn desc<'a>(&'a self, spirv: &'a (Vec<u8>, Vec<u8>)) -> PipelineDesc<'a> {
        PipelineDesc {
            name: &self.name,
            vertex_spirv: &spirv.0,
            fragment_spirv: &spirv.1,
            vertex_gl: None,
            fragment_gl: None,
            vertex_layout: self.vertex_layout.clone(),
            topology: self.topology,
            cull: self.cull,
            wireframe: self.wireframe,
            depth_test: self.depth_test,
            depth_write: self.depth_write,
            blend: self.blend,
            push_constant_size: self.push_constant_size,
            specialization: &self.specialization,
        }
    }
}

/// Both stages' SPIR-V (with their GL form), or the compiler's message naming file and line.
fn compile(vertex: &Path, fragment: &Path, include_dir: &Path) -> std::result::Result<(Vec<u8>, Vec<u8>), String> {
    let options = lucerna_build::Options::default();
    let stage = |path: &Path| match lucerna_build::compile_file(path, include_dir, &options) {
        Ok(compiled) => Ok(compiled.spirv),
        // Paths as the program named them (the compiler writes them as given, often absolute).
        Err(lucerna_build::BuildError::Compile { message, .. }) => Err(shorten(message.trim_end(), path)),
        Err(e) => Err(e.to_string()),
    };
    Ok((stage(vertex)?, stage(fragment)?))
}

/// `message` with `path`'s folder left out of the paths it names (`/long/dir/fill.frag:5:` →
/// `fill.frag:5:`), so the frame's few columns show line numbers, not folders.
fn shorten(message: &str, path: &Path) -> String {
    match path.parent().map(|dir| dir.display().to_string()).filter(|d| !d.is_empty()) {
        Some(dir) => message.replace(&format!("{dir}/"), ""),
        None => message.to_string(),
    }
}

/// Every shader directly in `dir`, compiled (includes from `dir/include`) as the build compiles
/// the built-in ones; the first error, naming file and line, if one fails.
fn compile_folder(dir: &Path) -> Result<Vec<(String, lucerna_build::CompiledSource)>> {
    let options = lucerna_build::Options { optimize: !cfg!(debug_assertions), ..Default::default() };
    let entries = std::fs::read_dir(dir).map_err(|e| Error::io(dir, e))?;
    let mut paths: Vec<PathBuf> = entries
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "vert" || x == "frag" || x == "comp"))
        .collect();
    paths.sort();
    let mut compiled = Vec::new();
    for path in paths {
        let name = path.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
        match lucerna_build::compile_file(&path, &dir.join("include"), &options) {
            Ok(c) => compiled.push((name, c)),
            Err(lucerna_build::BuildError::Compile { message, .. }) => {
                return Err(Error::Shader { name, reason: shorten(message.trim_end(), &path) });
            }
            Err(e) => return Err(Error::Shader { name, reason: e.to_string() }),
        }
    }
    Ok(compiled)
}

/// Watches the folders holding `files` and `include_dir` (where it exists): any write, creation,
/// rename or removal in them sets `changed` (editors often save by renaming a new file over the
/// old, which a watch on the file alone would lose).
fn watch(files: &[&Path], include_dir: &Path, changed: Arc<AtomicBool>) -> Result<notify::RecommendedWatcher> {
    let mut watcher = notify::recommended_watcher(move |event: notify::Result<notify::Event>| {
        if event.is_ok_and(|e| !matches!(e.kind, notify::EventKind::Access(_))) {
            changed.store(true, Ordering::Release);
        }
    })
    .map_err(|e| Error::InvalidArgument(format!("cannot watch shader files: {e}")))?;
    let mut dirs: Vec<PathBuf> =
        files.iter().map(|f| f.parent().filter(|p| !p.as_os_str().is_empty()).unwrap_or(Path::new(".")).to_path_buf()).collect();
    if include_dir.is_dir() {
        dirs.push(include_dir.to_path_buf());
    }
    dirs.sort();
    dirs.dedup();
    for dir in &dirs {
        watcher
            .watch(dir, notify::RecursiveMode::NonRecursive)
            .map_err(|e| Error::InvalidArgument(format!("cannot watch {} for shader changes: {e}", dir.display())))?;
    }
    Ok(watcher)
}
