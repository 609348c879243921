//! The egui panels: toolbar, command panel, speed profiles, status line, and dialogs.

use bevy::camera::Viewport;
use bevy::prelude::*;
use bevy::window::PrimaryWindow;
use bevy_egui::{EguiContexts, egui};
use egui_plot::{Legend, Line, Plot, PlotPoints};

use super::inference::Inference;
use super::{Editor, Pending};
use crate::pipeline::Engine;
use crate::trajectory::Trajectory;

const RED: egui::Color32 = egui::Color32::from_rgb(220, 30, 30);
const BLUE: egui::Color32 = egui::Color32::from_rgb(30, 90, 240);

pub fn panels(
    mut contexts: EguiContexts,
    mut editor: ResMut<Editor>,
    mut inf: ResMut<Inference>,
    mut camera: Single<(&mut Camera, &GlobalTransform), With<Camera3d>>,
    window: Single<&Window, With<PrimaryWindow>>,
    mut exit: MessageWriter<AppExit>,
    mut styled: Local<bool>,
) -> Result {
    let ctx = contexts.ctx_mut()?.clone();
    if !*styled {
        ctx.set_visuals(visuals());
        *styled = true;
    }
    let mut root = egui::Ui::new(
        ctx.clone(),
        "latte-root".into(),
        egui::UiBuilder::new()
            .layer_id(egui::LayerId::background())
            .max_rect(ctx.viewport_rect()),
    );
    let top = egui::Panel::top("toolbar")
        .show(&mut root, |ui| toolbar(ui, &mut editor))
        .response
        .rect
        .height();
    let bottom = egui::Panel::bottom("status")
        .exact_size(22.0)
        .show(&mut root, |ui| {
            ui.horizontal(|ui| {
                if let Some(e) = &editor.error {
                    ui.colored_label(egui::Color32::from_rgb(200, 30, 30), format!("error: {e}"));
                } else {
                    ui.label(&editor.status);
                }
            });
        })
        .response
        .rect
        .height();
    let profiles = egui::Panel::bottom("profiles")
        .exact_size(200.0)
        .show(&mut root, |ui| speed_profiles(ui, &mut editor))
        .response
        .rect
        .height();
    let left = egui::Panel::left("command")
        .exact_size(330.0)
        .show(&mut root, |ui| command_panel(ui, &mut editor, &mut inf))
        .response
        .rect
        .width();
    dialogs(&ctx, &mut editor, &mut exit);
    let (camera, cam_tf) = &mut *camera;
    labels(&ctx, &editor, camera, cam_tf);

    // The 3D view takes what the panels leave.
    let scale = window.scale_factor();
    let pos = UVec2::new((left * scale) as u32, (top * scale) as u32);
    let full = UVec2::new(window.physical_width(), window.physical_height());
    let used = pos + UVec2::new(0, ((bottom + profiles) * scale) as u32);
    if full.x > used.x + 16 && full.y > used.y + 16 {
        camera.viewport = Some(Viewport {
            physical_position: pos,
            physical_size: full - used,
            ..default()
        });
    }
    Ok(())
}

/// A light theme whose panels are not filled: the window's clear colour is their background.
///
/// On a software renderer every pixel egui paints is blended; filled panels and plot backgrounds
/// made up most of the frame time, so the panels and the 3D view share one background and only
/// text, widgets and lines are drawn.
fn visuals() -> egui::Visuals {
    let mut v = egui::Visuals::light();
    v.panel_fill = egui::Color32::TRANSPARENT;
    v
}

/// Object names drawn over the 3D view at each object's top.
fn labels(ctx: &egui::Context, editor: &Editor, camera: &Camera, cam_tf: &GlobalTransform) {
    let painter = ctx.layer_painter(egui::LayerId::new(
        egui::Order::Middle,
        egui::Id::new("object-labels"),
    ));
    let referred = editor
        .result
        .as_ref()
        .and_then(|r| r.grounding_detail.as_ref())
        .and_then(|g| g.referred);
    for (i, o) in editor.scene.objects.iter().enumerate() {
        let mut p = o.position;
        p[2] += o.shape.bounding_radius();
        let Ok(v) = camera.world_to_viewport(cam_tf, crate::view3d::to_bevy(p)) else {
            continue;
        };
        let pos = egui::pos2(v.x, v.y);
        let color = if referred == Some(i) {
            egui::Color32::from_rgb(170, 110, 0)
        } else {
            egui::Color32::from_gray(40)
        };
        painter.text(
            pos,
            egui::Align2::CENTER_BOTTOM,
            &o.name,
            egui::FontId::proportional(14.0),
            color,
        );
    }
    for (tip, label, _) in crate::view3d::axis_cues(&editor.scene).1 {
        if let Ok(v) = camera.world_to_viewport(cam_tf, tip) {
            painter.text(
                egui::pos2(v.x, v.y),
                egui::Align2::LEFT_BOTTOM,
                label,
                egui::FontId::proportional(12.0),
                egui::Color32::from_gray(70),
            );
        }
    }
}

fn toolbar(ui: &mut egui::Ui, editor: &mut Editor) {
    ui.horizontal(|ui| {
        ui.strong("latte");
        ui.separator();
        ui.add(egui::TextEdit::singleline(&mut editor.open_path).desired_width(220.0));
        if ui.button("Open").clicked() {
            let path = std::path::PathBuf::from(editor.open_path.trim());
            if editor.dirty() {
                editor.pending = Some(Pending::Open(path));
            } else {
                editor.open(&path);
            }
        }
        if ui
            .button(if editor.dirty() { "Save*" } else { "Save" })
            .clicked()
        {
            editor.save();
        }
        ui.separator();
        if ui
            .add_enabled(!editor.undo.is_empty(), egui::Button::new("Undo"))
            .clicked()
        {
            editor.undo();
        }
        if ui
            .add_enabled(!editor.redo.is_empty(), egui::Button::new("Redo"))
            .clicked()
        {
            editor.redo();
        }
        ui.separator();
        ui.add(egui::TextEdit::singleline(&mut editor.export_path).desired_width(130.0));
        if ui.button("Export").clicked() {
            let wps = editor
                .result
                .as_ref()
                .map(|r| r.modified.clone())
                .unwrap_or_else(|| editor.scene.trajectory().waypoints);
            let path = std::path::PathBuf::from(editor.export_path.trim());
            match crate::pipeline::write_export(&path, &wps) {
                Ok(()) => editor.status = format!("exported {}", path.display()),
                Err(e) => editor.error = Some(format!("{e:#}")),
            }
        }
        ui.separator();
        ui.checkbox(&mut editor.color_by_speed, "colour by speed");
        let label = if editor.playing { "Pause" } else { "Play" };
        if ui.button(label).clicked() {
            editor.playing = !editor.playing;
        }
    });
}

fn command_panel(ui: &mut egui::Ui, editor: &mut Editor, inf: &mut Inference) {
    ui.heading(&editor.scene.name);
    ui.label(format!(
        "{} objects · {} platform",
        editor.scene.objects.len(),
        editor.scene.platform.kind()
    ));
    ui.separator();
    ui.label("Command (Enter applies, Up/Down: history)");
    let resp = ui.add(
        egui::TextEdit::singleline(&mut editor.command)
            .desired_width(f32::INFINITY)
            .hint_text("go slower near the glass"),
    );
    let enter = resp.lost_focus() && ui.input(|i| i.key_pressed(egui::Key::Enter));
    if resp.has_focus() && !editor.history.is_empty() {
        let (up, down) = ui.input(|i| {
            (
                i.key_pressed(egui::Key::ArrowUp),
                i.key_pressed(egui::Key::ArrowDown),
            )
        });
        if up || down {
            let n = editor.history.len();
            let pos = match (editor.history_pos, up) {
                (None, true) => Some(n - 1),
                (Some(p), true) => Some(p.saturating_sub(1)),
                (Some(p), false) if p + 1 < n => Some(p + 1),
                _ => None,
            };
            editor.history_pos = pos;
            editor.command = pos.map(|p| editor.history[p].clone()).unwrap_or_default();
        }
    }
    ui.horizontal(|ui| {
        let apply = ui
            .add_enabled(inf.ready, egui::Button::new("Apply"))
            .clicked();
        if (enter || apply) && inf.ready {
            apply_command(editor, inf);
        }
        if ui
            .add_enabled(editor.result.is_some(), egui::Button::new("Accept"))
            .clicked()
        {
            editor.accept();
        }
        if inf.busy() {
            ui.spinner();
        }
    });
    ui.add(egui::Slider::new(&mut editor.locality, 0.1..=1.0).text("locality"));
    ui.horizontal(|ui| {
        ui.label("engine");
        let has_model = inf.model_name.is_some();
        ui.add_enabled_ui(has_model, |ui| {
            ui.radio_value(&mut editor.engine, Engine::Model, "model")
        });
        ui.radio_value(&mut editor.engine, Engine::Field, "field");
    });
    ui.separator();
    if let Some(r) = &editor.result {
        ui.label(format!(
            "referred object: {}",
            r.referred.as_deref().unwrap_or("none")
        ));
        for g in &r.grounding {
            ui.horizontal(|ui| {
                ui.add(
                    egui::ProgressBar::new(g.score.clamp(0.0, 1.0))
                        .desired_width(120.0)
                        .text(format!("{:.2}", g.score)),
                );
                ui.label(&g.object);
            });
        }
        if let Some(u) = &r.understood {
            ui.label(format!("understood: {u}"));
        }
        for w in &r.warnings {
            ui.colored_label(egui::Color32::from_rgb(180, 120, 0), w);
        }
    }
    ui.separator();
    ui.label("Recent commands");
    egui::ScrollArea::vertical()
        .max_height(160.0)
        .show(ui, |ui| {
            for (c, outcome) in editor.log.iter().rev().take(12) {
                ui.label(egui::RichText::new(c).strong());
                ui.small(outcome);
            }
        });
}

pub fn apply_command(editor: &mut Editor, inf: &mut Inference) {
    match crate::pipeline::check_command(&editor.command) {
        Ok(c) => {
            let c = c.to_string();
            if editor.history.last() != Some(&c) {
                editor.history.push(c.clone());
            }
            editor.history_pos = None;
            editor.active = Some(c.clone());
            editor.status = format!("applying \"{c}\"…");
            inf.submit(editor, &c);
        }
        Err(e) => editor.error = Some(format!("{e:#}")),
    }
}

/// Original and modified speed over path length (or time), side by side with a shared axis,
/// and their difference.
fn speed_profiles(ui: &mut egui::Ui, editor: &mut Editor) {
    ui.horizontal(|ui| {
        ui.label("Speed profiles over");
        ui.radio_value(&mut editor.plot_over_time, false, "path length");
        ui.radio_value(&mut editor.plot_over_time, true, "time");
    });
    let over_time = editor.plot_over_time;
    let series = |wps: &[[f64; 4]]| -> Vec<[f64; 2]> {
        let t = Trajectory::new(wps.to_vec());
        let x = if over_time {
            t.timestamps(1e-3)
        } else {
            t.arc_lengths()
        };
        x.iter().zip(wps).map(|(x, w)| [*x, w[3]]).collect()
    };
    let original = editor.scene.trajectory().waypoints;
    let orig = series(&original);
    let modi = editor.result.as_ref().map(|r| series(&r.modified));
    let width = (ui.available_width() - 16.0) / 3.0;
    let height = ui.available_height() - 4.0;
    let xlabel = if over_time {
        "time (s)"
    } else {
        "path length (m)"
    };
    ui.horizontal(|ui| {
        Plot::new("speed-original")
            .show_background(false)
            .link_axis("speed", [true, true])
            .width(width)
            .height(height)
            .x_axis_label(xlabel)
            .y_axis_label("speed (m/s)")
            .legend(Legend::default())
            .show(ui, |p| {
                p.line(Line::new("original", PlotPoints::from(orig.clone())).color(RED));
            });
        Plot::new("speed-modified")
            .show_background(false)
            .link_axis("speed", [true, true])
            .width(width)
            .height(height)
            .x_axis_label(xlabel)
            .legend(Legend::default())
            .show(ui, |p| {
                p.line(
                    Line::new("original", PlotPoints::from(orig.clone()))
                        .color(RED.gamma_multiply(0.35)),
                );
                if let Some(m) = &modi {
                    p.line(Line::new("modified", PlotPoints::from(m.clone())).color(BLUE));
                }
            });
        let vmax = orig
            .iter()
            .map(|p| p[1].abs())
            .fold(0.0, f64::max)
            .max(1e-3);
        Plot::new("speed-difference")
            .show_background(false)
            .link_axis("speed", [true, false])
            .width(width)
            .height(height)
            .x_axis_label(xlabel)
            .include_y(-0.1 * vmax)
            .include_y(0.1 * vmax)
            .legend(Legend::default())
            .show(ui, |p| {
                if let (Some(r), Some(m)) = (&editor.result, &modi) {
                    let diff: Vec<[f64; 2]> = m
                        .iter()
                        .zip(&r.original)
                        .zip(&r.modified)
                        .map(|((xy, o), n)| [xy[0], n[3] - o[3]])
                        .collect();
                    p.line(
                        Line::new("modified − original", PlotPoints::from(diff))
                            .color(egui::Color32::from_rgb(120, 60, 200)),
                    );
                }
            });
    });
}

fn dialogs(ctx: &egui::Context, editor: &mut Editor, exit: &mut MessageWriter<AppExit>) {
    let Some(pending) = editor.pending.clone() else {
        return;
    };
    let what = match &pending {
        Pending::Quit => "quit".to_string(),
        Pending::Open(p) => format!("open {}", p.display()),
    };
    egui::Window::new("Unsaved changes")
        .collapsible(false)
        .resizable(false)
        .anchor(egui::Align2::CENTER_CENTER, [0.0, 0.0])
        .show(ctx, |ui| {
            ui.label(format!(
                "The scene has unsaved changes. Save before you {what}?"
            ));
            ui.horizontal(|ui| {
                let mut go = false;
                if ui.button("Save").clicked() {
                    editor.save();
                    go = !editor.dirty();
                }
                if ui.button("Discard").clicked() {
                    go = true;
                }
                if ui.button("Cancel").clicked() {
                    editor.pending = None;
                }
                if go {
                    editor.pending = None;
                    match pending {
                        Pending::Quit => {
                            exit.write(AppExit::Success);
                        }
                        Pending::Open(p) => editor.open(&p),
                    }
                }
            });
        });
}
