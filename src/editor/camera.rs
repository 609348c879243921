//! Orbit / pan / zoom camera, and clicking and dragging objects.
//! Left-drag on empty space orbits, right- or middle-drag pans, the wheel zooms; left-drag on an
//! object moves it in its horizontal plane.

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
                (pick_and_drag, orbit)
                    .chain()
                    .in_set(super::EditorSet::Receive),
            );
    }
}

fn spawn_camera(mut commands: Commands, doc: Res<Document>) {
    let (eye, target) = default_camera(&doc.scene);
    let off = eye - target;
    let orbit = Orbit {
        target,
        yaw: off.x.atan2(off.z),
        pitch: (off.y / off.length()).asin(),
        distance: off.length(),
    };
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
        if buttons.pressed(MouseButton::Left) {
            let height = to_bevy(doc.scene.objects[i].position).y;
            if let Some(t) = ray.intersect_plane(
                Vec3::new(0.0, height + grab.y, 0.0),
                InfinitePlane3d::new(Vec3::Y),
            ) {
                let p = ray.get_point(t) - grab;
                let w = doc.scene.workspace;
                let mut q = from_bevy(p);
                for c in 0..2 {
                    q[c] = q[c].clamp(w.min[c], w.max[c]);
                }
                q[2] = doc.scene.objects[i].position[2];
                if q != doc.scene.objects[i].position {
                    doc.scene.objects[i].position = q;
                    doc.touched();
                }
            }
        } else {
            if &doc.scene != before {
                doc.push_undo(before.clone());
                session.status = format!("moved the {}", doc.scene.objects[i].name);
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
