//! The egui panels: toolbar, command panel, speed profiles, status line, and dialogs.

use bevy::camera::Viewport;
use bevy::prelude::*;
use bevy::window::PrimaryWindow;
use bevy_egui::{EguiContexts, egui};
use egui_plot::{Legend, Line, Plot, PlotPoints};

use latte_core::pipeline::Engine;
use latte_core::trajectory::{Trajectory, Waypoint};

use super::inference::Inference;
use super::{Document, Pending, Playback, Session, UiState};

const RED: egui::Color32 = egui::Color32::from_rgb(220, 30, 30);
const BLUE: egui::Color32 = egui::Color32::from_rgb(30, 90, 240);

pub fn panels(
    mut contexts: EguiContexts,
    mut doc: ResMut<Document>,
    mut session: ResMut<Session>,
    mut ui_state: ResMut<UiState>,
    mut playback: ResMut<Playback>,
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
        .show(&mut root, |ui| {
            toolbar(ui, &mut doc, &mut session, &mut ui_state, &mut playback)
        })
        .response
        .rect
        .height();
    let bottom = egui::Panel::bottom("status")
        .exact_size(22.0)
        .show(&mut root, |ui| {
            ui.horizontal(|ui| {
                if let Some(e) = &session.error {
                    ui.colored_label(egui::Color32::from_rgb(200, 30, 30), format!("error: {e}"));
                } else {
                    ui.label(&session.status);
                }
            });
        })
        .response
        .rect
        .height();
    let profiles = egui::Panel::bottom("profiles")
        .exact_size(200.0)
        .show(&mut root, |ui| {
            let state = &mut *ui_state;
            ui.horizontal(|ui| {
                ui.radio_value(&mut state.show_feasibility, false, "speed profiles");
                ui.radio_value(&mut state.show_feasibility, true, "feasibility");
                ui.separator();
                ui.label("over");
                ui.radio_value(&mut state.plot_over_time, false, "path length");
                ui.radio_value(&mut state.plot_over_time, true, "time");
            });
            if state.show_feasibility {
                feasibility_plots(ui, &doc, &session, state.plot_over_time)
            } else {
                speed_profiles(ui, &doc, &session, state.plot_over_time)
            }
        })
        .response
        .rect
        .height();
    let left = egui::Panel::left("command")
        .exact_size(330.0)
        .show(&mut root, |ui| {
            command_panel(ui, &mut doc, &mut session, &mut inf)
        })
        .response
        .rect
        .width();
    dialogs(&ctx, &mut doc, &mut session, &mut ui_state, &mut exit);
    shortcuts(&ctx, &mut doc, &mut session, &mut ui_state, &mut playback);
    if ui_state.show_help {
        help(&ctx, &mut ui_state.show_help);
    }
    let (camera, cam_tf) = &mut *camera;
    // Object labels float above every window; the overlay hides them.
    if !ui_state.show_help {
        labels(&ctx, &doc, &session, camera, cam_tf);
    }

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

/// Desktop habits: Ctrl+S saves, Ctrl+Z undoes, Ctrl+Shift+Z or Ctrl+Y redoes, F1 shows what
/// one can say, and Space plays or pauses (unless a text field has the keyboard).
fn shortcuts(
    ctx: &egui::Context,
    doc: &mut Document,
    session: &mut Session,
    state: &mut UiState,
    playback: &mut Playback,
) {
    let typing = ctx.egui_wants_keyboard_input();
    let (save, undo, redo, help, space) = ctx.input(|i| {
        let ctrl = i.modifiers.command;
        (
            ctrl && i.key_pressed(egui::Key::S),
            ctrl && !i.modifiers.shift && i.key_pressed(egui::Key::Z),
            ctrl && (i.key_pressed(egui::Key::Y)
                || (i.modifiers.shift && i.key_pressed(egui::Key::Z))),
            i.key_pressed(egui::Key::F1),
            i.key_pressed(egui::Key::Space),
        )
    });
    if save {
        super::save(doc, session);
    }
    if undo {
        super::undo(doc, session);
    }
    if redo {
        super::redo(doc, session);
    }
    if help {
        state.show_help = !state.show_help;
    }
    if space && !typing {
        playback.playing = !playback.playing;
    }
}

/// Examples of each kind of command, written by the generator's own grammar (the lexicon), so
/// what the overlay suggests is what the engines read.
fn examples() -> &'static [(&'static str, Vec<String>)] {
    use latte_core::lexicon::{Dir, Sense, write};
    static EXAMPLES: std::sync::OnceLock<Vec<(&'static str, Vec<String>)>> =
        std::sync::OnceLock::new();
    EXAMPLES.get_or_init(|| {
        let kinds: [(&str, Sense, Option<&str>); 8] = [
            ("closer to an object", Sense::Toward, Some("cup")),
            ("further from an object", Sense::Away, Some("laptop")),
            ("slower near an object", Sense::Slower, Some("glass")),
            ("faster near an object", Sense::Faster, Some("bottle")),
            ("slower or faster everywhere", Sense::Slower, None),
            ("left / right (x)", Sense::Direction(Dir::Left), None),
            ("front / back (y)", Sense::Direction(Dir::Front), None),
            ("up / down (z)", Sense::Direction(Dir::Up), None),
        ];
        kinds
            .iter()
            .enumerate()
            .map(|(k, (title, sense, object))| {
                // The two shortest plain requests of a dozen drawn: examples should be easy
                // to read (negations and complaints are explained below them).
                let mut lines: Vec<String> = (0..12)
                    .map(|i| {
                        write(
                            &mut latte_core::dataset::sample_rng(k as u64, i),
                            *sense,
                            *object,
                        )
                        .0
                    })
                    .filter(|l| !latte_core::lexicon::negated(l) && !l.contains(','))
                    .filter(|l| !l.contains(" too "))
                    .collect();
                lines.sort_by_key(|l| l.len());
                lines.dedup();
                lines.truncate(2);
                (*title, lines)
            })
            .collect()
    })
}

/// The F1 overlay: what one can say, by kind of change.
fn help(ctx: &egui::Context, open: &mut bool) {
    egui::Window::new("What you can say (F1)")
        .open(open)
        .collapsible(false)
        .default_width(460.0)
        // The theme leaves panels unfilled; an overlay over the 3D view needs a background.
        .frame(egui::Frame::window(&ctx.global_style()).fill(egui::Color32::from_rgb(248, 248, 246)))
        .anchor(egui::Align2::CENTER_CENTER, egui::Vec2::ZERO)
        .show(ctx, |ui| {
            for (title, lines) in examples() {
                ui.strong(*title);
                for l in lines {
                    ui.label(format!("  “{l}”"));
                }
            }
            ui.separator();
            ui.label("Stronger or gentler: “a bit”, “slightly”, “a little” · “much”, “a lot”, “way”, “very”.");
            ui.label("Say what is wrong instead: “you are too close to the cup”, “it is going too fast”.");
            ui.label("Negations flip a request: “don't go so close to the cup” means further.");
            ui.label("Axes: x right (left is −x), y front (back is −y), z up; the 3D view's arrows show them.");
            ui.label("Objects by name, synonym, colour, shape or size: “the mug”, “the red box”, “the tallest one”.");
        });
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
fn labels(
    ctx: &egui::Context,
    doc: &Document,
    session: &Session,
    camera: &Camera,
    cam_tf: &GlobalTransform,
) {
    let painter = ctx.layer_painter(egui::LayerId::new(
        egui::Order::Middle,
        egui::Id::new("object-labels"),
    ));
    let referred = session.result.as_ref().and_then(|r| r.grounding.referred);
    for (i, o) in doc.scene.objects.iter().enumerate() {
        let mut p = o.position;
        p[2] += o.shape.bounding_radius();
        let Ok(v) = camera.world_to_viewport(cam_tf, latte_view::view3d::to_bevy(p)) else {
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
    for (tip, label, _) in latte_view::view3d::axis_cues(&doc.scene).1 {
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

fn toolbar(
    ui: &mut egui::Ui,
    doc: &mut Document,
    session: &mut Session,
    state: &mut UiState,
    playback: &mut Playback,
) {
    ui.horizontal(|ui| {
        ui.strong("latte");
        ui.separator();
        ui.add(egui::TextEdit::singleline(&mut state.open_path).desired_width(220.0));
        if ui.button("Open").clicked() {
            let path = std::path::PathBuf::from(state.open_path.trim());
            if doc.dirty() {
                state.pending = Some(Pending::Open(path));
            } else {
                super::open(doc, session, &path);
            }
        }
        if ui
            .button(if doc.dirty() { "Save*" } else { "Save" })
            .clicked()
        {
            super::save(doc, session);
        }
        ui.separator();
        if ui
            .add_enabled(doc.can_undo(), egui::Button::new("Undo"))
            .clicked()
        {
            super::undo(doc, session);
        }
        if ui
            .add_enabled(doc.can_redo(), egui::Button::new("Redo"))
            .clicked()
        {
            super::redo(doc, session);
        }
        ui.separator();
        ui.add(egui::TextEdit::singleline(&mut state.export_path).desired_width(130.0));
        if ui.button("Export").clicked() {
            let wps = session
                .result
                .as_ref()
                .map_or(&doc.original.waypoints, |r| &r.modified.waypoints);
            let path = std::path::PathBuf::from(state.export_path.trim());
            let written = latte_core::export::ExportOptions::for_path(&path)
                .and_then(|opts| latte_core::export::write(&path, wps, &opts));
            match written {
                Ok(()) => session.status = format!("exported {}", path.display()),
                Err(e) => session.error = Some(format!("{e:#}")),
            }
        }
        ui.separator();
        ui.checkbox(&mut state.color_by_speed, "colour by speed");
        ui.checkbox(&mut state.color_by_clearance, "colour by clearance");
        ui.checkbox(&mut state.stream_to_rerun, "stream to Rerun")
            .on_hover_text("send each result to a Rerun viewer running on this machine (`rerun`)");
        let label = if playback.playing { "Pause" } else { "Play" };
        if ui.button(label).clicked() {
            playback.playing = !playback.playing;
        }
    });
}

fn command_panel(
    ui: &mut egui::Ui,
    doc: &mut Document,
    session: &mut Session,
    inf: &mut Inference,
) {
    ui.heading(&doc.scene.name);
    ui.label(format!(
        "{} objects · {} platform",
        doc.scene.objects.len(),
        doc.scene.platform.kind()
    ));
    ui.separator();
    ui.label("Command (Enter applies, Up/Down: history)");
    let resp = ui.add(
        egui::TextEdit::singleline(&mut session.command)
            .desired_width(f32::INFINITY)
            .hint_text("go slower near the glass"),
    );
    let enter = resp.lost_focus() && ui.input(|i| i.key_pressed(egui::Key::Enter));
    if resp.has_focus() && !session.history.is_empty() {
        let (up, down) = ui.input(|i| {
            (
                i.key_pressed(egui::Key::ArrowUp),
                i.key_pressed(egui::Key::ArrowDown),
            )
        });
        if up || down {
            let n = session.history.len();
            let pos = match (session.history_pos, up) {
                (None, true) => Some(n - 1),
                (Some(p), true) => Some(p.saturating_sub(1)),
                (Some(p), false) if p + 1 < n => Some(p + 1),
                _ => None,
            };
            session.history_pos = pos;
            session.command = pos.map(|p| session.history[p].clone()).unwrap_or_default();
        }
    }
    ui.horizontal(|ui| {
        let apply = ui
            .add_enabled(inf.ready, egui::Button::new("Apply"))
            .clicked();
        if (enter || apply) && inf.ready {
            apply_command(doc, session, inf);
        }
        if ui
            .add_enabled(session.result.is_some(), egui::Button::new("Accept"))
            .clicked()
        {
            super::accept(doc, session);
        }
        if inf.busy() {
            ui.spinner();
        }
    });
    ui.add(egui::Slider::new(&mut session.locality, 0.1..=1.0).text("locality"));
    ui.horizontal(|ui| {
        ui.label("engine");
        let has_model = inf.model_name.is_some();
        ui.add_enabled_ui(has_model, |ui| {
            ui.radio_value(&mut session.engine, Engine::Model, "model")
        });
        ui.radio_value(&mut session.engine, Engine::Field, "field");
    });
    ui.separator();
    if let Some(r) = &session.result {
        ui.label(format!(
            "referred object: {}",
            r.referred().unwrap_or("none")
        ));
        for g in &r.object_scores() {
            ui.horizontal(|ui| {
                ui.add(
                    egui::ProgressBar::new(g.score.clamp(0.0, 1.0))
                        .desired_width(120.0)
                        .text(format!("{:.2}", g.score)),
                );
                ui.label(&g.object);
            });
        }
        if let Some(u) = r.understood() {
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
            for (c, outcome) in session.log.iter().rev().take(12) {
                ui.label(egui::RichText::new(c).strong());
                ui.small(outcome);
            }
        });
}

pub fn apply_command(doc: &Document, session: &mut Session, inf: &mut Inference) {
    match latte_core::pipeline::check_command(&session.command) {
        Ok(c) => {
            let c = c.to_string();
            if session.history.last() != Some(&c) {
                session.history.push(c.clone());
            }
            session.history_pos = None;
            session.active = Some(c.clone());
            session.status = format!("applying \"{c}\"…");
            inf.submit(doc, session, &c);
        }
        Err(e) => session.error = Some(format!("{e:#}")),
    }
}

/// Original and modified speed over path length (or time), side by side with a shared axis,
/// and their difference.
/// What the modified trajectory asks of the robot, against the scene's limits: speed (floor and
/// maximum), acceleration (± the maximum) and clearance to the nearest object (the scene's
/// clearance), side by side over path length or time.
fn feasibility_plots(ui: &mut egui::Ui, doc: &Document, session: &Session, over_time: bool) {
    let Some(r) = &session.result else {
        ui.label("apply a command to see what the result asks of the robot");
        return;
    };
    let x: Vec<f64> = if over_time {
        r.feasibility.iter().map(|f| f.time).collect()
    } else {
        r.modified.arc_lengths()
    };
    let limits = r.limits;
    let xmax = x.last().copied().unwrap_or(1.0);
    let line = |name: &str, ys: Vec<f64>| {
        Line::new(
            name.to_string(),
            PlotPoints::from(x.iter().zip(ys).map(|(x, y)| [*x, y]).collect::<Vec<_>>()),
        )
    };
    let level = |name: &str, y: f64| {
        Line::new(
            name.to_string(),
            PlotPoints::from(vec![[0.0, y], [xmax, y]]),
        )
    };
    let limit_color = egui::Color32::from_rgb(200, 120, 0);
    let width = (ui.available_width() - 16.0) / 3.0;
    let height = ui.available_height() - 4.0;
    let xlabel = if over_time {
        "time (s)"
    } else {
        "path length (m)"
    };
    let plot = |id: &str, ylabel: &str| {
        Plot::new(id.to_string())
            .show_background(false)
            .link_axis("feasibility", [true, false])
            .width(width)
            .height(height)
            .x_axis_label(xlabel)
            .y_axis_label(ylabel.to_string())
            .legend(Legend::default())
    };
    ui.horizontal(|ui| {
        plot("feasibility-speed", "speed (m/s)").show(ui, |p| {
            p.line(line("speed", r.feasibility.iter().map(|f| f.speed).collect()).color(BLUE));
            p.line(level("floor", limits.speed_floor).color(limit_color));
            p.line(level("max", limits.max_speed).color(limit_color));
        });
        plot("feasibility-acceleration", "acceleration (m/s²)").show(ui, |p| {
            p.line(
                line(
                    "acceleration",
                    r.feasibility.iter().map(|f| f.acceleration).collect(),
                )
                .color(BLUE),
            );
            if let Some(a) = limits.max_acceleration {
                p.line(level("+max", a).color(limit_color));
                p.line(level("−max", -a).color(limit_color));
            }
        });
        plot("feasibility-clearance", "clearance (m)").show(ui, |p| {
            let clearance: Vec<f64> = r
                .feasibility
                .iter()
                .map(|f| f.clearance.unwrap_or(f64::NAN))
                .collect();
            if clearance.iter().any(|c| c.is_finite()) {
                p.line(line("to the nearest object", clearance).color(BLUE));
                p.line(level("scene clearance", doc.scene.clearance).color(limit_color));
            }
        });
    });
}

fn speed_profiles(ui: &mut egui::Ui, doc: &Document, session: &Session, over_time: bool) {
    let series = |wps: &[Waypoint]| -> Vec<[f64; 2]> {
        let t = Trajectory::new(wps.to_vec());
        let x = if over_time {
            t.timestamps(latte_core::trajectory::TIMING_MIN_SPEED)
        } else {
            t.arc_lengths()
        };
        x.iter().zip(wps).map(|(x, w)| [*x, w.speed]).collect()
    };
    let orig = series(&doc.original.waypoints);
    let modi = session
        .result
        .as_ref()
        .map(|r| series(&r.modified.waypoints));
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
                if let (Some(r), Some(m)) = (&session.result, &modi) {
                    let diff: Vec<[f64; 2]> = m
                        .iter()
                        .zip(&r.original.waypoints)
                        .zip(&r.modified.waypoints)
                        .map(|((xy, o), n)| [xy[0], n.speed - o.speed])
                        .collect();
                    p.line(
                        Line::new("modified − original", PlotPoints::from(diff))
                            .color(egui::Color32::from_rgb(120, 60, 200)),
                    );
                }
            });
    });
}

fn dialogs(
    ctx: &egui::Context,
    doc: &mut Document,
    session: &mut Session,
    state: &mut UiState,
    exit: &mut MessageWriter<AppExit>,
) {
    let Some(pending) = state.pending.clone() else {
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
                    super::save(doc, session);
                    go = !doc.dirty();
                }
                if ui.button("Discard").clicked() {
                    go = true;
                }
                if ui.button("Cancel").clicked() {
                    state.pending = None;
                }
                if go {
                    state.pending = None;
                    match pending {
                        Pending::Quit => {
                            exit.write(AppExit::Success);
                        }
                        Pending::Open(p) => super::open(doc, session, &p),
                    }
                }
            });
        });
}
