//! The scene inspector: one call, `frame.inspector(&mut graph)`, shows an egui window with the
//! frame statistics and a frame-time graph, the debug views, the node tree, and the selected
//! node's transform, model tint, light and lens, all editable. F2 opens and closes it.

use std::collections::VecDeque;

use egui::{Color32, DragValue, Ui};
use glam::{EulerRot, Quat, Vec3};

use crate::render::{DebugView, Light};
use crate::scene::{Lens, LocalTransform, NodeId, SceneGraph, Transform};

/// Frame times the graph shows.
const HISTORY: usize = 240;

/// The key that opens and closes the inspector.
pub const INSPECTOR_KEY: crate::input::Key = crate::input::Key::F2;

/// What the inspector keeps between frames.
#[derive(Default)]
pub(crate) struct InspectorState {
    pub open: bool,
    selected: Option<NodeId>,
    /// Frame times in milliseconds, oldest first.
    frame_ms: VecDeque<f32>,
}

/// What the inspector shows and edits besides the graph.
pub(crate) struct Shown<'a> {
    pub stats: crate::backend::batch::FrameStats,
    pub frame_ms: f32,
    pub fps: f64,
    pub debug_mode: &'a mut bool,
    pub debug_view: &'a mut DebugView,
    pub camera_position: Vec3,
}

impl InspectorState {
    /// Adds a frame time to the graph (every frame, open or not).
    pub fn record(&mut self, frame_ms: f32) {
        if self.frame_ms.len() == HISTORY {
            self.frame_ms.pop_front();
        }
        self.frame_ms.push_back(frame_ms);
    }

    /// Draws the inspector window into `ctx`.
    pub fn show(&mut self, ctx: &egui::Context, graph: Option<&mut SceneGraph>, shown: Shown<'_>) {
        let mut open = true;
        egui::Window::new("Inspector").open(&mut open).default_pos([ctx.content_rect().width() - 300.0, 8.0]).default_width(280.0).show(
            ctx,
            |ui| {
                egui::ScrollArea::vertical().show(ui, |ui| {
                    self.frame_section(ui, &shown);
                    debug_section(ui, shown.debug_mode, shown.debug_view);
                    ui.label(format!(
                        "camera at ({:.2}, {:.2}, {:.2})",
                        shown.camera_position.x, shown.camera_position.y, shown.camera_position.z
                    ));
                    if let Some(graph) = graph {
                        self.tree_section(ui, graph);
                        if let Some(id) = self.selected {
                            node_section(ui, graph, id);
                        }
                    }
                });
            },
        );
        self.open = open;
    }

    fn frame_section(&self, ui: &mut Ui, shown: &Shown<'_>) {
        egui::CollapsingHeader::new("Frame").default_open(true).show(ui, |ui| {
            let s = &shown.stats;
            ui.label(format!("{:.0} fps  {:.2} ms", shown.fps, shown.frame_ms));
            ui.label(format!(
                "draws {} (scene {}, ui {}, text {}, debug {})",
                s.draw_calls, s.scene_draws, s.ui_draws, s.text_draws, s.debug_draws
            ));
            ui.label(format!("instances {}  triangles {}  culled {}", s.instances, s.triangles, s.culled_draws));
            ui.label(format!(
                "pipelines bound {}  new {}  uploaded {} KB",
                s.pipelines_bound,
                s.pipelines_created,
                s.bytes_uploaded / 1024
            ));
            if let Some(gpu) = s.gpu_time {
                ui.label(format!("gpu {:.2} ms", gpu.as_secs_f64() * 1000.0));
            }
            frame_graph(ui, &self.frame_ms);
        });
    }

    fn tree_section(&mut self, ui: &mut Ui, graph: &SceneGraph) {
        egui::CollapsingHeader::new(format!("Nodes ({})", graph.len())).default_open(true).show(ui, |ui| {
            for &root in graph.roots() {
                self.tree_node(ui, graph, root);
            }
        });
    }

    fn tree_node(&mut self, ui: &mut Ui, graph: &SceneGraph, id: NodeId) {
        let Ok(node) = graph.get(id) else { return };
        let label = node_label(node);
        let selected = self.selected == Some(id);
        if node.children().is_empty() {
            if ui.selectable_label(selected, label).clicked() {
                self.selected = Some(id);
            }
            return;
        }
        let response = egui::CollapsingHeader::new(label).id_salt(id).default_open(graph.len() < 32).show(ui, |ui| {
            for &child in node.children() {
                self.tree_node(ui, graph, child);
            }
        });
        if response.header_response.clicked() {
            self.selected = Some(id);
        }
    }
}

fn node_label(node: &crate::scene::Node) -> String {
    let kind = match (&node.model, &node.light, &node.lens) {
        (Some(_), _, _) => " [model]",
        (_, Some(_), _) => " [light]",
        (_, _, Some(_)) => " [camera]",
        _ => "",
    };
    let name = if node.name.is_empty() { "(unnamed)" } else { &node.name };
    format!("{name}{kind}")
}

/// The last frame times as a line, with the 16.7 ms (60 fps) and 33.3 ms (30 fps) marks.
fn frame_graph(ui: &mut Ui, frame_ms: &VecDeque<f32>) {
    let (rect, _) = ui.allocate_exact_size(egui::vec2(ui.available_width().min(260.0), 60.0), egui::Sense::hover());
    let painter = ui.painter_at(rect);
    painter.rect_filled(rect, 2.0, Color32::from_gray(20));
    let top = frame_ms.iter().copied().fold(40.0f32, f32::max);
    let y = |ms: f32| rect.bottom() - (ms / top).clamp(0.0, 1.0) * rect.height();
    for (ms, color) in [(16.7, Color32::from_rgb(60, 120, 60)), (33.3, Color32::from_rgb(140, 110, 40))] {
        painter.hline(rect.x_range(), y(ms), egui::Stroke::new(1.0, color));
    }
    let step = rect.width() / (HISTORY - 1) as f32;
    let points: Vec<egui::Pos2> = frame_ms.iter().enumerate().map(|(i, &ms)| egui::pos2(rect.left() + i as f32 * step, y(ms))).collect();
    painter.add(egui::Shape::line(points, egui::Stroke::new(1.0, Color32::from_rgb(120, 200, 255))));
    painter.text(
        rect.left_top() + egui::vec2(4.0, 2.0),
        egui::Align2::LEFT_TOP,
        format!("{top:.0} ms"),
        egui::FontId::monospace(10.0),
        Color32::GRAY,
    );
}

fn debug_section(ui: &mut Ui, debug_mode: &mut bool, view: &mut DebugView) {
    egui::CollapsingHeader::new("Debug").show(ui, |ui| {
        ui.checkbox(debug_mode, "debug mode (F3): wireframe, bounds, lights");
        ui.horizontal(|ui| {
            ui.radio_value(view, DebugView::Off, "picture");
            ui.radio_value(view, DebugView::ShadowCascades, "cascades");
            ui.radio_value(view, DebugView::ShadowMaps, "shadow maps");
        });
    });
}

fn vec3_edit(ui: &mut Ui, label: &str, v: &mut Vec3, speed: f32) -> bool {
    ui.horizontal(|ui| {
        ui.label(label);
        let mut changed = false;
        for c in [&mut v.x, &mut v.y, &mut v.z] {
            changed |= ui.add(DragValue::new(c).speed(speed).max_decimals(3)).changed();
        }
        changed
    })
    .inner
}

fn node_section(ui: &mut Ui, graph: &mut SceneGraph, id: NodeId) {
    let Ok(node) = graph.get(id) else { return };
    let (mut local, mut visible) = (node.local(), node.visible());
    egui::CollapsingHeader::new(format!("Selected: {}", node_label(node))).default_open(true).show(ui, |ui| {
        if ui.checkbox(&mut visible, "visible").changed() {
            let _ = graph.set_visible(id, visible);
        }
        match &mut local {
            LocalTransform::Trs(t) => {
                if transform_edit(ui, t) {
                    let _ = graph.set_transform(id, *t);
                }
            }
            LocalTransform::Matrix(m) => {
                ui.label("transform: a matrix (from the file)");
                let (scale, rotation, translation) = m.to_scale_rotation_translation();
                let mut t = Transform { translation, rotation, scale };
                if transform_edit(ui, &mut t) {
                    let _ = graph.set_transform(id, t);
                }
            }
        }
        let Ok(node) = graph.get_mut(id) else { return };
        if let Some((model, tint)) = &mut node.model {
            ui.separator();
            ui.label(format!("model: {} meshes, {} materials", model.meshes.len(), model.materials.len()));
            for (i, material) in model.materials.iter().enumerate() {
                ui.label(format!("  material {i}: {:?}{}", material.alpha, if material.double_sided { ", double-sided" } else { "" }));
            }
            ui.horizontal(|ui| {
                ui.label("tint");
                let mut rgba = tint.to_array();
                if ui.color_edit_button_rgba_unmultiplied(&mut rgba).changed() {
                    *tint = glam::Vec4::from_array(rgba);
                }
            });
        }
        if let Some(light) = &mut node.light {
            ui.separator();
            light_edit(ui, light);
            ui.checkbox(&mut node.casts_shadows, "casts shadows");
        }
        if let Some(lens) = &mut node.lens {
            ui.separator();
            lens_edit(ui, lens);
        }
    });
}

fn transform_edit(ui: &mut Ui, t: &mut Transform) -> bool {
    let mut changed = vec3_edit(ui, "position", &mut t.translation, 0.05);
    let (y, x, z) = t.rotation.to_euler(EulerRot::YXZ);
    let mut degrees = Vec3::new(x, y, z) * (180.0 / std::f32::consts::PI);
    if vec3_edit(ui, "rotation°", &mut degrees, 1.0) {
        let r = degrees * (std::f32::consts::PI / 180.0);
        t.rotation = Quat::from_euler(EulerRot::YXZ, r.y, r.x, r.z);
        changed = true;
    }
    changed | vec3_edit(ui, "scale", &mut t.scale, 0.01)
}

fn light_edit(ui: &mut Ui, light: &mut Light) {
    let (kind, color, intensity) = match light {
        Light::Directional { color, intensity, .. } => ("directional", color, intensity),
        Light::Point { color, intensity, .. } => ("point", color, intensity),
        Light::Spot { color, intensity, .. } => ("spot", color, intensity),
    };
    ui.label(format!("{kind} light"));
    ui.horizontal(|ui| {
        ui.label("colour");
        let mut rgb = color.to_array();
        if ui.color_edit_button_rgb(&mut rgb).changed() {
            *color = Vec3::from_array(rgb);
        }
        ui.label("intensity");
        ui.add(DragValue::new(intensity).speed(0.05).range(0.0..=1000.0));
    });
    match light {
        Light::Directional { direction, .. } => {
            if vec3_edit(ui, "direction", direction, 0.02) {
                *direction = direction.try_normalize().unwrap_or(Vec3::NEG_Y);
            }
        }
        Light::Point { position, .. } => {
            vec3_edit(ui, "position", position, 0.05);
        }
        Light::Spot { position, direction, inner, outer, .. } => {
            vec3_edit(ui, "position", position, 0.05);
            if vec3_edit(ui, "direction", direction, 0.02) {
                *direction = direction.try_normalize().unwrap_or(Vec3::NEG_Y);
            }
            ui.horizontal(|ui| {
                ui.label("cone");
                ui.drag_angle(inner);
                ui.drag_angle(outer);
            });
            *outer = outer.max(*inner);
        }
    }
}

fn lens_edit(ui: &mut Ui, lens: &mut Lens) {
    match lens {
        Lens::Perspective { fov_y, near, far } => {
            ui.horizontal(|ui| {
                ui.label("perspective camera: fov");
                ui.drag_angle(fov_y);
                *fov_y = fov_y.clamp(0.01, 3.1);
                ui.label("near");
                ui.add(DragValue::new(near).speed(0.01).range(1e-4..=1e6));
                ui.label("far");
                ui.add(DragValue::new(far).speed(1.0).range(1e-3..=1e9));
            });
        }
        Lens::Orthographic { xmag, ymag, .. } => {
            ui.horizontal(|ui| {
                ui.label("orthographic camera: half size");
                ui.add(DragValue::new(xmag).speed(0.05));
                ui.add(DragValue::new(ymag).speed(0.05));
            });
        }
    }
}
