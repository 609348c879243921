//! Orbit / pan / zoom camera, and clicking and dragging objects.
//! Left-drag on empty space orbits, right- or middle-drag pans, the wheel zooms; left-drag on an
//! object moves it in its horizontal plane, Shift+left-drag moves it up and down; Esc cancels a
//! drag; F frames the whole scene. A click on an object while an edit layer is selected binds
//! the layer to that object.

use bevy::input::mouse::{AccumulatedMouseMotion, AccumulatedMouseScroll};
use bevy::prelude::*;
use bevy::window::PrimaryWindow;
use bevy_egui::EguiContexts;

use super::{Document, Session, UiState};
use latte_view::view3d::{ObjectMesh, default_camera, from_bevy, to_bevy};

#[derive(Component)]
pub struct Orbit {
    pub target: Vec3,
    pub yaw: f32,
    pub pitch: f32,
    pub distance: f32,
}

impl Orbit {
    fn transform(&self) -> Transform {
        let dir = Vec3::new(
            self.yaw.sin() * self.pitch.cos(),
            self.pitch.sin(),
            self.yaw.cos() * self.pitch.cos(),
        );
        Transform::from_translation(self.target + dir * self.distance)
            .looking_at(self.target, Vec3::Y)
    }
}

/// An object being dragged: its index, the scene before the drag, the grab offset.
#[derive(Resource, Default)]
pub struct Drag(Option<(usize, latte_core::scene::Scene, Vec3)>);

pub struct CameraPlugin;

impl Plugin for CameraPlugin {
    fn build(&self, app: &mut App) {
        app.init_resource::<Drag>()
            .add_systems(Startup, spawn_camera)
            .add_systems(
                Update,
                (reframe, pick_and_drag, orbit)
                    .chain()
                    .in_set(super::EditorSet::Receive),
            );
    }
}

/// The camera that shows all of `scene`.
fn framing(scene: &latte_core::scene::Scene) -> Orbit {
    let (eye, target) = default_camera(scene);
    let off = eye - target;
    Orbit {
        target,
        yaw: off.x.atan2(off.z),
        pitch: (off.y / off.length()).asin(),
        distance: off.length(),
    }
}

/// The camera the scene at `path` was last seen with, else one that frames it.
fn remembered(store: &super::prefs::PrefsStore, doc: &Document) -> Orbit {
    match store.camera(&doc.path) {
        Some([x, y, z, yaw, pitch, distance])
            if [x, y, z, yaw, pitch, distance]
                .iter()
                .all(|v| v.is_finite())
                && distance > 0.0 =>
        {
            Orbit {
                target: Vec3::new(x, y, z),
                yaw,
                pitch: pitch.clamp(-1.5, 1.5),
                distance,
            }
        }
        _ => framing(&doc.scene),
    }
}

fn spawn_camera(mut commands: Commands, doc: Res<Document>, store: Res<super::prefs::PrefsStore>) {
    let orbit = remembered(&store, &doc);
    // MSAA off: the software renderer keeps its frame rate; gizmo lines stay legible. Skip: the
    // UI camera (order 1) draws over the same image and copies it to the window once.
    commands.spawn((
        Camera3d::default(),
        Camera {
            output_mode: bevy::camera::CameraOutputMode::Skip,
            ..default()
        },
        Msaa::Off,
        orbit.transform(),
        orbit,
    ));
}

/// A newly opened scene gets its own camera; F frames the scene.
fn reframe(
    mut contexts: EguiContexts,
    keys: Res<ButtonInput<KeyCode>>,
    doc: Res<Document>,
    store: Res<super::prefs::PrefsStore>,
    mut cam: Single<(&mut Orbit, &mut Transform)>,
    mut shown: Local<Option<std::path::PathBuf>>,
) {
    let typing = contexts
        .ctx_mut()
        .map(|c| c.egui_wants_keyboard_input())
        .unwrap_or(false);
    let (orbit, tf) = &mut *cam;
    if shown.is_none() {
        *shown = Some(doc.path.clone());
    }
    if shown.as_ref() != Some(&doc.path) {
        **orbit = remembered(&store, &doc);
        *shown = Some(doc.path.clone());
    } else if keys.just_pressed(KeyCode::KeyF) && !typing {
        **orbit = framing(&doc.scene);
    } else {
        return;
    }
    **tf = orbit.transform();
}

fn pointer_over_ui(contexts: &mut EguiContexts) -> bool {
    contexts
        .ctx_mut()
        .map(|c| c.is_pointer_over_egui() || c.egui_wants_pointer_input())
        .unwrap_or(false)
}

fn ray_sphere(ray: Ray3d, center: Vec3, r: f32) -> Option<f32> {
    let oc = ray.origin - center;
    let b = oc.dot(*ray.direction);
    let c = oc.length_squared() - r * r;
    let disc = b * b - c;
    (disc >= 0.0).then(|| -b - disc.sqrt()).filter(|t| *t > 0.0)
}

#[allow(clippy::too_many_arguments)]
fn pick_and_drag(
    mut contexts: EguiContexts,
    buttons: Res<ButtonInput<MouseButton>>,
    keys: Res<ButtonInput<KeyCode>>,
    window: Single<&Window, With<PrimaryWindow>>,
    camera: Single<(&Camera, &GlobalTransform), With<Camera3d>>,
    objects: Query<&ObjectMesh>,
    mut doc: ResMut<Document>,
    mut ui: ResMut<UiState>,
    mut session: ResMut<Session>,
    mut drag: ResMut<Drag>,
) {
    let (cam, cam_tf) = *camera;
    let Some(cursor) = window.cursor_position() else {
        return;
    };
    // Rays are cast from viewport coordinates; the 3D viewport starts right of the panels.
    let offset = cam
        .viewport
        .as_ref()
        .map(|v| v.physical_position.as_vec2() / window.scale_factor())
        .unwrap_or(Vec2::ZERO);
    let Ok(ray) = cam.viewport_to_world(cam_tf, cursor - offset) else {
        return;
    };
    if buttons.just_pressed(MouseButton::Left) && !pointer_over_ui(&mut contexts) {
        let hit = objects
            .iter()
            .filter_map(|o| {
                let obj = doc.scene.objects.get(o.0)?;
                ray_sphere(
                    ray,
                    to_bevy(obj.position),
                    obj.shape.bounding_radius() as f32,
                )
                .map(|t| (o.0, t))
            })
            .min_by(|a, b| a.1.total_cmp(&b.1));
        ui.selected = hit.map(|h| h.0);
        if let Some((i, t)) = hit {
            let grab = ray.get_point(t) - to_bevy(doc.scene.objects[i].position);
            drag.0 = Some((i, doc.scene.clone(), grab));
        }
    }
    if let Some((i, before, grab)) = &drag.0 {
        let (i, grab) = (*i, *grab);
        if keys.just_pressed(KeyCode::Escape) {
            // The object goes back to where the drag started; nothing enters the history.
            if &doc.scene != before {
                doc.scene = before.clone();
                doc.touched();
            }
            session.status = "drag cancelled".into();
            drag.0 = None;
            return;
        }
        if buttons.pressed(MouseButton::Left) {
            let at = to_bevy(doc.scene.objects[i].position);
            let vertical = keys.any_pressed([KeyCode::ShiftLeft, KeyCode::ShiftRight]);
            // Up and down: a vertical plane through the object, facing the camera.
            let (origin, plane) = if vertical {
                let mut facing = cam_tf.forward().as_vec3();
                facing.y = 0.0;
                let normal = Dir3::new(facing).unwrap_or(Dir3::Z);
                (at + grab, InfinitePlane3d::new(normal))
            } else {
                (
                    Vec3::new(0.0, at.y + grab.y, 0.0),
                    InfinitePlane3d::new(Vec3::Y),
                )
            };
            if let Some(t) = ray.intersect_plane(origin, plane) {
                let p = from_bevy(ray.get_point(t) - grab);
                let w = doc.scene.workspace;
                let mut q = doc.scene.objects[i].position;
                let axes: &[usize] = if vertical { &[2] } else { &[0, 1] };
                for &c in axes {
                    q[c] = p[c].clamp(w.min[c], w.max[c]);
                }
                if q != doc.scene.objects[i].position {
                    doc.scene.objects[i].position = q;
                    doc.touched();
                }
            }
        } else {
            let name = doc.scene.objects[i].name.clone();
            if &doc.scene != before {
                doc.push_undo(before.clone());
                session.status = format!("moved the {name}");
            } else if let Some(l) = ui.selected_layer.filter(|l| *l < doc.scene.edits.len()) {
                // A click, not a drag: the selected layer now acts on this object.
                super::edit_layers(&mut doc, None, |e| e[l].object = Some(name.clone()));
                session.status = format!("layer {} now acts on the {name}", l + 1);
            }
            drag.0 = None;
        }
    }
}

fn orbit(
    mut contexts: EguiContexts,
    buttons: Res<ButtonInput<MouseButton>>,
    motion: Res<AccumulatedMouseMotion>,
    scroll: Res<AccumulatedMouseScroll>,
    drag: Res<Drag>,
    mut cam: Single<(&mut Orbit, &mut Transform)>,
) {
    if pointer_over_ui(&mut contexts)
        && !buttons.any_pressed([MouseButton::Left, MouseButton::Right, MouseButton::Middle])
    {
        return;
    }
    let (orbit, tf) = &mut *cam;
    let d = motion.delta;
    if buttons.pressed(MouseButton::Left) && drag.0.is_none() {
        orbit.yaw -= d.x * 0.005;
        orbit.pitch = (orbit.pitch + d.y * 0.005).clamp(-1.5, 1.5);
    }
    if buttons.pressed(MouseButton::Right) || buttons.pressed(MouseButton::Middle) {
        let right = tf.right();
        let up = tf.up();
        let k = orbit.distance * 0.0015;
        orbit.target += (-right * d.x + up * d.y) * k;
    }
    if scroll.delta.y != 0.0 {
        orbit.distance =
            (orbit.distance * (1.0 - 0.1 * scroll.delta.y.signum())).clamp(0.05, 100.0);
    }
    **tf = orbit.transform();
}
