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
    prefs: Res<super::prefs::PrefsStore>,
    keys: Res<ButtonInput<KeyCode>>,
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
            toolbar(
                ui,
                &mut doc,
                &mut session,
                &mut ui_state,
                &mut playback,
                &prefs.prefs.recent,
            )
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
    let right = egui::Panel::right("layers")
        .exact_size(250.0)
        .show(&mut root, |ui| {
            layers_panel(ui, &mut doc, &mut session, &mut ui_state)
        })
        .response
        .rect
        .width();
    let left = egui::Panel::left("command")
        .exact_size(330.0)
        .show(&mut root, |ui| {
            command_panel(ui, &mut doc, &mut session, &mut inf)
        })
        .response
        .rect
        .width();
    dialogs(&ctx, &mut doc, &mut session, &mut ui_state, &mut exit);
    shortcuts(
        &ctx,
        &keys,
        &mut doc,
        &mut session,
        &mut ui_state,
        &mut playback,
    );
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
    let used = pos + UVec2::new((right * scale) as u32, ((bottom + profiles) * scale) as u32);
    if full.x > used.x + 16 && full.y > used.y + 16 {
        camera.viewport = Some(Viewport {
            physical_position: pos,
            physical_size: full - used,
            ..default()
        });
    }
    Ok(())
}

/// Desktop habits: Ctrl+S saves, Ctrl+O goes to the Open field, Ctrl+Enter accepts the
/// preview as a layer, Ctrl+Z undoes, Ctrl+Shift+Z or Ctrl+Y redoes, F1 shows what one can say,
/// and Space plays or pauses (unless a text field has the keyboard). F and Esc belong to the
/// 3D view (see `camera`).
fn shortcuts(
    ctx: &egui::Context,
    keys: &ButtonInput<KeyCode>,
    doc: &mut Document,
    session: &mut Session,
    state: &mut UiState,
    playback: &mut Playback,
) {
    let typing = ctx.egui_wants_keyboard_input();
    let (undo, redo, help, space) = ctx.input(|i| {
        let ctrl = i.modifiers.command;
        (
            ctrl && !i.modifiers.shift && i.key_pressed(egui::Key::Z),
            ctrl && (i.key_pressed(egui::Key::Y)
                || (i.modifiers.shift && i.key_pressed(egui::Key::Z))),
            i.key_pressed(egui::Key::F1),
            i.key_pressed(egui::Key::Space),
        )
    });
    // A focused text field keeps Ctrl+letter keys from egui's input (Ctrl+Z there undoes the
    // typing); these three work wherever the keyboard is, so they are read from the window.
    let ctrl = keys.any_pressed([KeyCode::ControlLeft, KeyCode::ControlRight]);
    let save = ctrl && keys.just_pressed(KeyCode::KeyS);
    let open = ctrl && keys.just_pressed(KeyCode::KeyO);
    let accept = ctrl && keys.any_just_pressed([KeyCode::Enter, KeyCode::NumpadEnter]);
    if open {
        ctx.memory_mut(|m| m.request_focus(open_field_id()));
    }
    if accept {
        super::accept(doc, session);
    }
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
    let referred = session.shown().and_then(|r| r.grounding.referred);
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

/// The Open field's id, so Ctrl+O can give it the keyboard.
fn open_field_id() -> egui::Id {
    egui::Id::new("open-path")
}

fn toolbar(
    ui: &mut egui::Ui,
    doc: &mut Document,
    session: &mut Session,
    state: &mut UiState,
    playback: &mut Playback,
    recent: &[std::path::PathBuf],
) {
    ui.horizontal(|ui| {
        ui.strong("latte");
        ui.separator();
        let field = ui.add(
            egui::TextEdit::singleline(&mut state.open_path)
                .id(open_field_id())
                .desired_width(200.0),
        );
        let enter = field.lost_focus() && ui.input(|i| i.key_pressed(egui::Key::Enter));
        if ui.button("Open").clicked() || enter {
            let path = std::path::PathBuf::from(state.open_path.trim());
            super::request_open(doc, session, state, path);
        }
        ui.add_enabled_ui(!recent.is_empty(), |ui| {
            ui.menu_button("Recent", |ui| {
                for path in recent {
                    if ui.button(path.display().to_string()).clicked() {
                        super::request_open(doc, session, state, path.clone());
                        ui.close();
                    }
                }
            })
        });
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
            let wps = &session.current(doc).waypoints;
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
    ui.label("Command (Enter: apply, Ctrl+Enter: accept)")
        .on_hover_text("Up/Down: earlier commands; Tab completes an object name");
    let id = egui::Id::new("command-box");
    let names: Vec<&str> = doc.scene.objects.iter().map(|o| o.name.as_str()).collect();
    let completion = complete_object(&session.command, &names);
    // Tab completes instead of moving the keyboard to the next widget.
    let had_focus = ui.memory(|m| m.has_focus(id));
    let tab = completion.is_some()
        && had_focus
        && ui.input_mut(|i| i.consume_key(egui::Modifiers::NONE, egui::Key::Tab));
    let resp = ui.add(
        egui::TextEdit::singleline(&mut session.command)
            .id(id)
            .desired_width(f32::INFINITY)
            .hint_text("go slower near the glass"),
    );
    if let Some(completed) = &completion {
        let chosen = ui
            .small_button(format!("Tab → {completed}"))
            .on_hover_text("complete the object name")
            .clicked();
        if tab || chosen {
            session.command = completed.clone();
            let end = egui::text::CCursor::new(completed.chars().count());
            if let Some(mut state) = egui::TextEdit::load_state(ui.ctx(), id) {
                state
                    .cursor
                    .set_char_range(Some(egui::text::CCursorRange::one(end)));
                state.store(ui.ctx(), id);
            }
            ui.memory_mut(|m| m.request_focus(id));
        }
    }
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
            .on_hover_text("add the command to the edit stack as a layer")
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
    if let Some(r) = session.result.clone() {
        let chosen = session.object.is_some();
        ui.label(format!(
            "referred object: {}{}",
            r.referred().unwrap_or("none"),
            if chosen { " (your choice)" } else { "" }
        ));
        if let Some(question) = r.object_question().filter(|_| !chosen) {
            ui.colored_label(
                egui::Color32::from_rgb(170, 90, 0),
                "Which object did you mean?",
            );
            ui.horizontal_wrapped(|ui| {
                for (i, score) in question {
                    let name = &r.object_names[i];
                    if ui.button(format!("{name} ({score:.2})")).clicked() {
                        session.object = Some(name.clone());
                    }
                }
            });
        }
        egui::ScrollArea::vertical()
            .id_salt("grounding-scores")
            .max_height(150.0)
            .show(ui, |ui| {
                for g in &r.object_scores() {
                    ui.horizontal(|ui| {
                        ui.add(
                            egui::ProgressBar::new(g.score.clamp(0.0, 1.0))
                                .desired_width(120.0)
                                .text(format!("{:.2}", g.score)),
                        );
                        // Clicking a name binds the command to that object.
                        let picked = r.referred() == Some(g.object.as_str());
                        if ui
                            .selectable_label(picked, &g.object)
                            .on_hover_text("act on this object")
                            .clicked()
                        {
                            session.object = Some(g.object.clone());
                        }
                    });
                }
            });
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

/// The edit stack: each layer with a switch, its place and a delete button; the selected one
/// re-tuned (engine, locality, strength, object) with what it understood.
fn layers_panel(ui: &mut egui::Ui, doc: &mut Document, session: &mut Session, state: &mut UiState) {
    objects_panel(ui, doc, session, state);
    ui.separator();
    ui.heading("Edit layers");
    let n = doc.scene.edits.len();
    if n == 0 {
        ui.label("Accept a command (Ctrl+Enter) to add it here as a layer. Layers can be switched off, reordered, deleted and re-tuned later; the result is recomputed from the scene's trajectory.");
        return;
    }
    if state.selected_layer.is_some_and(|i| i >= n) {
        state.selected_layer = None;
    }
    type Change = Box<dyn FnOnce(&mut Vec<latte_core::layers::Layer>)>;
    let mut change: Option<Change> = None;
    egui::ScrollArea::vertical()
        .id_salt("layer-list")
        .max_height(220.0)
        .show(ui, |ui| {
            for i in 0..n {
                let layer = &doc.scene.edits[i];
                ui.horizontal(|ui| {
                    let mut on = layer.enabled;
                    if ui
                        .checkbox(&mut on, "")
                        .on_hover_text("switch this layer on or off")
                        .changed()
                    {
                        change = Some(Box::new(move |e| e[i].enabled = on));
                    }
                    if ui
                        .add_enabled(i > 0, egui::Button::new("⏶").small())
                        .on_hover_text("apply earlier")
                        .clicked()
                    {
                        change = Some(Box::new(move |e| e.swap(i - 1, i)));
                        state.selected_layer = Some(i - 1);
                    }
                    if ui
                        .add_enabled(i + 1 < n, egui::Button::new("⏷").small())
                        .on_hover_text("apply later")
                        .clicked()
                    {
                        change = Some(Box::new(move |e| e.swap(i, i + 1)));
                        state.selected_layer = Some(i + 1);
                    }
                    if ui
                        .button(egui::RichText::new("🗑").small())
                        .on_hover_text("delete this layer")
                        .clicked()
                    {
                        change = Some(Box::new(move |e| {
                            e.remove(i);
                        }));
                        state.selected_layer = None;
                    }
                    let selected = state.selected_layer == Some(i);
                    // The panel is narrow: long commands are cut to it, and shown whole on
                    // hover; a click selects the layer for re-tuning.
                    let text = egui::RichText::new(format!("{}. {}", i + 1, layer.command));
                    let text = match (layer.enabled, selected) {
                        (false, _) => text.weak().strikethrough(),
                        (true, true) => text.strong().color(egui::Color32::from_rgb(20, 70, 200)),
                        (true, false) => text,
                    };
                    if ui
                        .add(
                            egui::Label::new(text)
                                .truncate()
                                .sense(egui::Sense::click()),
                        )
                        .on_hover_text(&layer.command)
                        .clicked()
                    {
                        state.selected_layer = (!selected).then_some(i);
                    }
                });
            }
        });
    if let Some(c) = change.take() {
        super::edit_layers(doc, None, c);
    }
    if let Some(i) = state.selected_layer {
        ui.separator();
        let mut layer = doc.scene.edits[i].clone();
        ui.strong(format!("layer {}", i + 1));
        ui.horizontal(|ui| {
            ui.label("engine");
            ui.radio_value(&mut layer.engine, Engine::Model, "model");
            ui.radio_value(&mut layer.engine, Engine::Field, "field");
        });
        let locality = ui.add(egui::Slider::new(&mut layer.locality, 0.1..=1.0).text("locality"));
        let strength = ui.add(
            egui::Slider::new(&mut layer.strength, latte_core::layers::STRENGTH_RANGE)
                .text("strength"),
        );
        let auto = "grounding decides".to_string();
        egui::ComboBox::from_label("object")
            .selected_text(layer.object.as_ref().unwrap_or(&auto))
            .show_ui(ui, |ui| {
                ui.selectable_value(&mut layer.object, None, auto.as_str());
                for o in &doc.scene.objects {
                    ui.selectable_value(&mut layer.object, Some(o.name.clone()), &o.name);
                }
            });
        ui.small("or click an object in the 3D view to bind it to this layer");
        let key = if locality.dragged() {
            Some(format!("layer-{i}-locality"))
        } else if strength.dragged() {
            Some(format!("layer-{i}-strength"))
        } else {
            None
        };
        if layer != doc.scene.edits[i] {
            super::edit_layers(doc, key.as_deref(), move |e| e[i] = layer);
            session.status = format!("re-tuned layer {}", i + 1);
        }
        if locality.drag_stopped() || strength.drag_stopped() {
            doc.end_coalesce();
        }
        match session.stack.as_ref().and_then(|s| s.edits.get(i)) {
            Some(Some(e)) => {
                ui.label(format!("acts on: {}", e.referred().unwrap_or("no object")));
                if let Some(u) = e.understood() {
                    ui.label(format!("understood: {u}"));
                }
                for w in &e.warnings {
                    ui.colored_label(egui::Color32::from_rgb(180, 120, 0), w);
                }
            }
            Some(None) => {
                ui.weak("switched off");
            }
            None => {
                ui.weak("computing…");
            }
        }
    }
    ui.separator();
    if ui
        .button("Flatten into the trajectory")
        .on_hover_text("make the layers' result the scene's own trajectory and empty the stack")
        .clicked()
    {
        super::flatten(doc, session);
        state.selected_layer = None;
    }
}

/// The command with its last, unfinished word completed to an object name that starts with
/// it (any word of the name; two letters at least); `None` when nothing or more than one fits.
pub fn complete_object(command: &str, names: &[&str]) -> Option<String> {
    let start = command.rfind(' ').map_or(0, |i| i + 1);
    let word = command[start..].to_lowercase();
    if word.chars().count() < 2 {
        return None;
    }
    let fits: Vec<&&str> = names
        .iter()
        .filter(|n| {
            let n = n.to_lowercase();
            n != word && (n.starts_with(&word) || n.split(' ').any(|w| w.starts_with(&word)))
        })
        .collect();
    match fits[..] {
        [one] => Some(format!("{}{one}", &command[..start])),
        _ => None,
    }
}

/// Add a sphere, box or cylinder; the selected object's height and a delete button.
fn objects_panel(
    ui: &mut egui::Ui,
    doc: &mut Document,
    session: &mut Session,
    state: &mut UiState,
) {
    use latte_core::scene::{SceneObject, Shape};
    ui.horizontal(|ui| {
        ui.strong("Objects");
        ui.label("add");
        let shapes = [
            ("sphere", Shape::Sphere { radius: 0.04 }),
            (
                "box",
                Shape::Box {
                    half_extents: [0.04; 3],
                },
            ),
            (
                "cylinder",
                Shape::Cylinder {
                    radius: 0.03,
                    half_height: 0.05,
                },
            ),
        ];
        for (kind, shape) in shapes {
            if ui.small_button(kind).clicked() {
                let taken = |n: &str| doc.scene.objects.iter().any(|o| o.name == n);
                let name = (1..)
                    .map(|k| {
                        if k == 1 {
                            kind.to_string()
                        } else {
                            format!("{kind} {k}")
                        }
                    })
                    .find(|n| !taken(n))
                    .unwrap_or_else(|| kind.into());
                // Beside the middle of the path, inside the workspace.
                let w = doc.scene.workspace;
                let mid = doc.original.waypoints[doc.original.len() / 2].position;
                let position: [f64; 3] = std::array::from_fn(|c| {
                    (mid[c] + [0.0, 0.1, 0.0][c]).clamp(w.min[c], w.max[c])
                });
                doc.checkpoint();
                doc.scene.objects.push(SceneObject {
                    name: name.clone(),
                    position,
                    shape,
                    image: None,
                    color: None,
                });
                doc.touched();
                state.selected = Some(doc.scene.objects.len() - 1);
                session.status =
                    format!("added the {name}: drag it into place (Shift: up and down)");
            }
        }
    });
    let Some(i) = state.selected.filter(|i| *i < doc.scene.objects.len()) else {
        ui.small("click an object to select it; drag to move it, Shift+drag to raise it");
        return;
    };
    let name = doc.scene.objects[i].name.clone();
    ui.horizontal(|ui| {
        ui.label(format!("{name}: height"));
        let (lo, hi) = (doc.scene.workspace.min[2], doc.scene.workspace.max[2]);
        let mut z = doc.scene.objects[i].position[2];
        let r = ui.add(
            egui::DragValue::new(&mut z)
                .speed(0.005)
                .range(lo..=hi)
                .suffix(" m"),
        );
        if r.changed() {
            doc.checkpoint_coalesced(r.dragged().then_some("object-height"));
            doc.scene.objects[i].position[2] = z;
            doc.touched();
        }
        if r.drag_stopped() {
            doc.end_coalesce();
        }
        if ui.small_button("delete").clicked() {
            doc.checkpoint();
            doc.scene.objects.remove(i);
            // Layers bound to it go back to grounding, which can no longer pick it.
            for l in &mut doc.scene.edits {
                if l.object.as_deref() == Some(name.as_str()) {
                    l.object = None;
                }
            }
            doc.touched();
            state.selected = None;
            session.status = format!("deleted the {name} (Ctrl+Z brings it back)");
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
            if session.active.as_ref() != Some(&c) {
                session.object = None;
            }
            session.active = Some(c.clone());
            session.status = format!("applying \"{c}\"…");
            inf.submit(doc, session);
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
    let Some(r) = session.shown() else {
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
    let shown = session.shown();
    let modi = shown.map(|r| series(&r.modified.waypoints));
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
                if let (Some(r), Some(m)) = (shown, &modi) {
                    // Against the scene's own trajectory, at the result's waypoints.
                    let base = if doc.original.len() == r.modified.len() {
                        doc.original.clone()
                    } else {
                        doc.original.resample(r.modified.len())
                    };
                    let diff: Vec<[f64; 2]> = m
                        .iter()
                        .zip(&base.waypoints)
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

#[cfg(test)]
mod tests {
    use super::complete_object;

    #[test]
    fn the_last_word_completes_to_the_one_object_it_starts() {
        let names = ["cup", "coffee mug", "glass", "cutting board"];
        assert_eq!(
            complete_object("stay away from the gl", &names).as_deref(),
            Some("stay away from the glass")
        );
        assert_eq!(
            complete_object("go slower near the mu", &names).as_deref(),
            Some("go slower near the coffee mug")
        );
        // "cu" fits the cup and the cutting board: no guess.
        assert_eq!(complete_object("closer to the cu", &names), None);
        assert_eq!(complete_object("closer to the cup", &names), None);
        assert_eq!(complete_object("g", &names), None);
    }
}
