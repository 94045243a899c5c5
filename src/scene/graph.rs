//! The scene graph: named [`Node`]s with local transforms, parent/child links, visibility, and
//! models, lights and cameras attached. World transforms are propagated by [`SceneGraph::update`]
//! from the nodes marked dirty since the last update only: a moved parent moves its children the
//! same frame, and an untouched tree costs no transform work ([`UpdateStats`] counts it).

use std::sync::Arc;

use glam::{Mat4, Vec3, Vec4};

use super::frustum::Frustum;
use super::model::Model;
use super::transform::Transform;
use crate::error::{Error, Result};
use crate::render::{Bounds, Light, Pass, ShadowSettings};

/// A node's handle. Stale handles (of removed nodes) are refused, never aliased to new nodes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct NodeId {
    index: u32,
    generation: u32,
}

/// A node's transform relative to its parent.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum LocalTransform {
    /// Translation, rotation, scale (what animations change).
    Trs(Transform),
    /// A matrix, as files may give it (shear allowed).
    Matrix(Mat4),
}

impl LocalTransform {
    /// The matrix it stands for.
    pub fn matrix(&self) -> Mat4 {
        match self {
            LocalTransform::Trs(t) => t.matrix(),
            LocalTransform::Matrix(m) => *m,
        }
    }
}

/// A camera's lens, attached to a node (looking down the node's −Z, up its +Y).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Lens {
    /// Perspective: vertical field of view (radians), near and far planes.
    Perspective {
        /// Vertical field of view, radians.
        fov_y: f32,
        /// Near plane.
        near: f32,
        /// Far plane.
        far: f32,
    },
    /// Orthographic: half width and height, near and far planes.
    Orthographic {
        /// Half width.
        xmag: f32,
        /// Half height.
        ymag: f32,
        /// Near plane.
        near: f32,
        /// Far plane.
        far: f32,
    },
}

/// One node of the graph.
#[derive(Clone)]
pub struct Node {
    /// Its name (need not be unique; [`SceneGraph::find`] returns the first).
    pub name: String,
    local: LocalTransform,
    parent: Option<NodeId>,
    children: Vec<NodeId>,
    visible: bool,
    world: Mat4,
    dirty: bool,
    /// The model drawn at this node (with its tint, sRGB).
    pub model: Option<(Arc<Model>, Vec4)>,
    /// A light placed by this node: positions and directions are in the node's space
    /// (a directional light's direction turns with the node).
    pub light: Option<Light>,
    /// Whether that light casts shadows, made as `shadow` says ([`SceneGraph::add_lights`]).
    pub casts_shadows: bool,
    /// How the light's shadows are made, when it casts them.
    pub shadow: ShadowSettings,
    /// A camera lens at this node.
    pub lens: Option<Lens>,
}

impl Node {
    /// Its transform relative to its parent.
    pub fn local(&self) -> LocalTransform {
        self.local
    }

    /// Its world transform, as of the last [`SceneGraph::update`].
    pub fn world(&self) -> Mat4 {
        self.world
    }

    /// Its parent.
    pub fn parent(&self) -> Option<NodeId> {
        self.parent
    }

    /// Its children, in order.
    pub fn children(&self) -> &[NodeId] {
        &self.children
    }

    /// Whether it (itself, ignoring ancestors) is shown.
    pub fn visible(&self) -> bool {
        self.visible
    }
}

/// What an update did.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct UpdateStats {
    /// World transforms computed.
    pub transforms: usize,
}

/// What a draw did.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct DrawStats {
    /// Models queued.
    pub drawn: usize,
    /// Models outside the view frustum, not queued.
    pub culled: usize,
}

struct Slot {
    generation: u32,
    node: Option<Node>,
}

/// Nodes in a forest; see the module docs.
#[derive(Default)]
pub struct SceneGraph {
    slots: Vec<Slot>,
    free: Vec<u32>,
    roots: Vec<NodeId>,
    dirty: Vec<NodeId>,
}

impl SceneGraph {
    /// An empty graph.
    pub fn new() -> Self {
        SceneGraph::default()
    }

    /// Adds a node under `parent` (a root when `None`).
    pub fn add(&mut self, parent: Option<NodeId>, name: impl Into<String>, local: LocalTransform) -> Result<NodeId> {
        if let Some(p) = parent {
            self.get(p)?;
        }
        let node = Node {
            name: name.into(),
            local,
            parent,
            children: Vec::new(),
            visible: true,
            world: Mat4::IDENTITY,
            dirty: true,
            model: None,
            light: None,
            casts_shadows: false,
            shadow: ShadowSettings::default(),
            lens: None,
        };
        let id = match self.free.pop() {
            Some(index) => {
                let slot = &mut self.slots[index as usize];
                slot.node = Some(node);
                NodeId { index, generation: slot.generation }
            }
            None => {
                self.slots.push(Slot { generation: 0, node: Some(node) });
                NodeId { index: self.slots.len() as u32 - 1, generation: 0 }
            }
        };
        match parent {
            Some(p) => self.get_mut(p)?.children.push(id),
            None => self.roots.push(id),
        }
        self.dirty.push(id);
        Ok(id)
    }

    /// The node `id`.
    pub fn get(&self, id: NodeId) -> Result<&Node> {
        self.slots
            .get(id.index as usize)
            .filter(|s| s.generation == id.generation)
            .and_then(|s| s.node.as_ref())
            .ok_or_else(|| Error::InvalidArgument(format!("scene graph: node {id:?} does not exist (removed?)")))
    }

    /// The node `id`, to change what is attached to it.
    pub fn get_mut(&mut self, id: NodeId) -> Result<&mut Node> {
        self.slots
            .get_mut(id.index as usize)
            .filter(|s| s.generation == id.generation)
            .and_then(|s| s.node.as_mut())
            .ok_or_else(|| Error::InvalidArgument(format!("scene graph: node {id:?} does not exist (removed?)")))
    }

    /// The nodes without a parent.
    pub fn roots(&self) -> &[NodeId] {
        &self.roots
    }

    /// How many nodes there are.
    pub fn len(&self) -> usize {
        self.slots.len() - self.free.len()
    }

    /// Whether there are none.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The first node named `name`, in depth-first order from the roots.
    pub fn find(&self, name: &str) -> Option<NodeId> {
        self.walk(self.roots.clone()).find(|&id| self.get(id).is_ok_and(|n| n.name == name))
    }

    /// `id` and every node below it, depth first (children in order).
    pub fn subtree(&self, id: NodeId) -> impl Iterator<Item = NodeId> + '_ {
        self.walk(vec![id])
    }

    fn walk(&self, mut stack: Vec<NodeId>) -> impl Iterator<Item = NodeId> + '_ {
        stack.reverse();
        std::iter::from_fn(move || {
            let id = stack.pop()?;
            if let Ok(node) = self.get(id) {
                stack.extend(node.children.iter().rev());
            }
            Some(id)
        })
    }

    /// Sets a node's local transform (its subtree moves at the next update).
    pub fn set_local(&mut self, id: NodeId, local: LocalTransform) -> Result<()> {
        let node = self.get_mut(id)?;
        node.local = local;
        self.mark(id)
    }

    /// Sets a node's translation, rotation and scale.
    pub fn set_transform(&mut self, id: NodeId, transform: Transform) -> Result<()> {
        self.set_local(id, LocalTransform::Trs(transform))
    }

    /// Shows or hides a node and everything below it.
    pub fn set_visible(&mut self, id: NodeId, visible: bool) -> Result<()> {
        self.get_mut(id)?.visible = visible;
        Ok(())
    }

    fn mark(&mut self, id: NodeId) -> Result<()> {
        let node = self.get_mut(id)?;
        if !node.dirty {
            node.dirty = true;
            self.dirty.push(id);
        }
        Ok(())
    }

    /// Moves `id` (with its subtree) under `parent` (to the roots when `None`). Refused when
    /// `parent` is `id` or below it: the graph stays a forest.
    pub fn set_parent(&mut self, id: NodeId, parent: Option<NodeId>) -> Result<()> {
        if let Some(p) = parent {
            self.get(p)?;
            if self.subtree(id).any(|n| n == p) {
                let name = &self.get(id)?.name;
                return Err(Error::InvalidArgument(format!("scene graph: cannot put node `{name}` below itself")));
            }
        }
        self.detach(id)?;
        self.get_mut(id)?.parent = parent;
        match parent {
            Some(p) => self.get_mut(p)?.children.push(id),
            None => self.roots.push(id),
        }
        self.mark(id)
    }

    fn detach(&mut self, id: NodeId) -> Result<()> {
        match self.get(id)?.parent {
            Some(p) => self.get_mut(p)?.children.retain(|&c| c != id),
            None => self.roots.retain(|&r| r != id),
        }
        Ok(())
    }

    /// Removes `id` and everything below it; their handles go stale.
    pub fn remove(&mut self, id: NodeId) -> Result<()> {
        self.detach(id)?;
        let doomed: Vec<NodeId> = self.subtree(id).collect();
        for n in doomed {
            let slot = &mut self.slots[n.index as usize];
            slot.node = None;
            slot.generation = slot.generation.wrapping_add(1);
            self.free.push(n.index);
        }
        Ok(())
    }

    /// Propagates world transforms from the nodes changed since the last update (each changed
    /// subtree once, even when several of its nodes changed).
    pub fn update(&mut self) -> UpdateStats {
        let mut stats = UpdateStats::default();
        let dirty = std::mem::take(&mut self.dirty);
        // Tops of dirty subtrees: dirty nodes with no dirty ancestor.
        let tops: Vec<NodeId> = dirty.iter().copied().filter(|&id| self.get(id).is_ok() && !self.has_dirty_ancestor(id)).collect();
        for top in tops {
            let parent_world = self.get(top).ok().and_then(|n| n.parent).and_then(|p| self.get(p).ok()).map_or(Mat4::IDENTITY, |p| p.world);
            let mut stack = vec![(top, parent_world)];
            while let Some((id, parent_world)) = stack.pop() {
                let Ok(node) = self.get_mut(id) else { continue };
                node.world = parent_world * node.local.matrix();
                node.dirty = false;
                stats.transforms += 1;
                let world = node.world;
                stack.extend(node.children.iter().map(|&c| (c, world)));
            }
        }
        stats
    }

    fn has_dirty_ancestor(&self, id: NodeId) -> bool {
        let mut at = self.get(id).ok().and_then(|n| n.parent);
        while let Some(p) = at {
            match self.get(p) {
                Ok(node) if node.dirty => return true,
                Ok(node) => at = node.parent,
                Err(_) => return false,
            }
        }
        false
    }

    /// World bounds of the model at `id` (none without a model or bounds).
    pub fn bounds(&self, id: NodeId) -> Option<Bounds> {
        let node = self.get(id).ok()?;
        let model_bounds = node.model.as_ref()?.0.bounds?;
        Some(model_bounds.transformed(node.world))
    }

    /// World bounds of every model at or below `id` (for framing a camera).
    pub fn subtree_bounds(&self, id: NodeId) -> Option<Bounds> {
        self.subtree(id).filter_map(|n| self.bounds(n)).reduce(|a, b| a.union(&b))
    }

    /// World bounds of every model in the graph.
    pub fn scene_bounds(&self) -> Option<Bounds> {
        self.roots.iter().filter_map(|&r| self.subtree_bounds(r)).reduce(|a, b| a.union(&b))
    }

    /// Queues every visible model whose world bounds meet the frustum of `view_projection`
    /// (the camera set on `pass`); call [`SceneGraph::update`] first.
    pub fn draw(&self, pass: &mut Pass<'_>, view_projection: Mat4) -> DrawStats {
        let frustum = Frustum::from_view_projection(view_projection);
        let mut stats = DrawStats::default();
        let mut stack: Vec<NodeId> = self.roots.iter().rev().copied().collect();
        while let Some(id) = stack.pop() {
            let Ok(node) = self.get(id) else { continue };
            if !node.visible {
                continue;
            }
            stack.extend(node.children.iter().rev());
            let Some((model, tint)) = &node.model else { continue };
            if model.bounds.is_some_and(|b| !frustum.intersects(&b.transformed(node.world))) {
                stats.culled += 1;
                continue;
            }
            // White is white in linear too: skip the per-draw colour conversion (three powf).
            let linear = if *tint == Vec4::ONE { Vec4::ONE } else { crate::color::linear_rgba(*tint) };
            model.draw_linear(pass, node.world, linear);
            stats.drawn += 1;
        }
        pass.count_culled(stats.culled);
        stats
    }

    /// The camera at node `id`, for [`Pass::set_camera`]: its view-projection (Vulkan depth
    /// 0..1) at `aspect` (width / height) and its world position. The node looks down its −Z
    /// with +Y up (glTF's convention); its scale is ignored. `None` without a lens.
    pub fn camera(&self, id: NodeId, aspect: f32) -> Option<(Mat4, Vec3)> {
        let node = self.get(id).ok()?;
        let lens = node.lens?;
        let (_, rotation, position) = node.world.to_scale_rotation_translation();
        let view = Mat4::look_to_rh(position, rotation * Vec3::NEG_Z, rotation * Vec3::Y);
        let projection = match lens {
            Lens::Perspective { fov_y, near, far } => Mat4::perspective_rh(fov_y, aspect.max(1e-6), near, far),
            Lens::Orthographic { xmag, ymag, near, far } => Mat4::orthographic_rh(-xmag, xmag, -ymag, ymag, near, far),
        };
        Some((projection * view, position))
    }

    /// The nodes with a model that are visible (with every ancestor), depth first.
    pub fn visible_models(&self) -> impl Iterator<Item = NodeId> + '_ {
        let mut stack: Vec<NodeId> = self.roots.iter().rev().copied().collect();
        std::iter::from_fn(move || {
            while let Some(id) = stack.pop() {
                let Ok(node) = self.get(id) else { continue };
                if !node.visible {
                    continue;
                }
                stack.extend(node.children.iter().rev());
                if node.model.is_some() {
                    return Some(id);
                }
            }
            None
        })
    }

    /// The lights attached to visible nodes, placed in the world.
    pub fn lights(&self) -> Vec<Light> {
        self.lights_with_shadows().into_iter().map(|(light, _)| light).collect()
    }

    /// The lights attached to visible nodes, placed in the world, each with its shadow settings
    /// when its node casts shadows ([`Node::casts_shadows`]).
    pub fn lights_with_shadows(&self) -> Vec<(Light, Option<ShadowSettings>)> {
        let mut out = Vec::new();
        let mut stack: Vec<NodeId> = self.roots.clone();
        while let Some(id) = stack.pop() {
            let Ok(node) = self.get(id) else { continue };
            if !node.visible {
                continue;
            }
            stack.extend(node.children.iter());
            if let Some(light) = node.light {
                out.push((place_light(light, node.world), node.casts_shadows.then_some(node.shadow)));
            }
        }
        out
    }

    /// Adds the graph's lights to `pass`, with shadows where their nodes cast them (so the
    /// inspector's "casts shadows" box turns them on and off).
    pub fn add_lights(&self, pass: &mut Pass<'_>) {
        for (light, shadow) in self.lights_with_shadows() {
            match shadow {
                Some(settings) => pass.add_shadowed_light(light, settings),
                None => pass.add_light(light),
            }
        }
    }
}

/// `light` with its position and direction moved from node space by `world`.
fn place_light(light: Light, world: Mat4) -> Light {
    let dir = |d: Vec3| world.transform_vector3(d).try_normalize().unwrap_or(d);
    match light {
        Light::Directional { direction, color, intensity } => Light::Directional { direction: dir(direction), color, intensity },
        Light::Point { position, color, intensity, attenuation } => {
            Light::Point { position: world.transform_point3(position), color, intensity, attenuation }
        }
        Light::Spot { position, direction, inner, outer, color, intensity, attenuation } => Light::Spot {
            position: world.transform_point3(position),
            direction: dir(direction),
            inner,
            outer,
            color,
            intensity,
            attenuation,
        },
    }
}
