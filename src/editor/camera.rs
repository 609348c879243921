//! Orbit / pan / zoom camera, and clicking and dragging objects and waypoints.
//! Left-drag on empty space orbits, right- or middle-drag pans, the wheel zooms; left-drag on an
//! object or a waypoint of the scene's trajectory moves it in its horizontal plane (a waypoint
//! pulls its neighbours along), Shift+left-drag moves it up and down; Esc cancels a drag; F frames the whole scene. A click on an object while an edit layer is selected binds
//! the layer to that object. The selected layer has a handle: its locality as a ring around
//! the object it acts on, its strength as an arrow for a shift; dragging either re-tunes it.

use bevy::input::mouse::{AccumulatedMouseMotion, AccumulatedMouseScroll};
use bevy::prelude::*;
use bevy::window::PrimaryWindow;
use bevy_egui::EguiContexts;

use super::{Document, Session, UiState};
use latte_core::scene::TrajectorySpec;
use latte_core::trajectory::Waypoint;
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

/// What a drag holds.
#[derive(Clone, Debug)]
pub enum Grabbed {
    Object(usize),
    /// A waypoint of the scene's trajectory, with the trajectory as the drag found it.
    Waypoint(usize, Vec<Waypoint>),
}

/// A drag in progress: what it holds, the scene before the drag, the grab offset.
#[derive(Resource, Default)]
pub struct Drag(Option<(Grabbed, latte_core::scene::Scene, Vec3)>);

/// What the selected layer's handle re-tunes, and its geometry in scene units.
#[derive(Clone, Copy, Debug)]
enum Handle {
    /// A ring of radius locality × `scale` around `center`, in its horizontal plane.
    Locality {
        layer: usize,
        center: [f64; 3],
        scale: f64,
        locality: f64,
    },
    /// An arrow from `origin` along `axis`, `unit` × strength long.
    Strength {
        layer: usize,
        origin: [f64; 3],
        axis: [f64; 3],
        unit: f64,
        strength: f64,
    },
}

/// The handle being dragged.
#[derive(Resource, Default)]
pub struct HandleDrag(Option<Handle>);

const HANDLE_COLOR: Color = Color::srgb(0.95, 0.45, 0.0);
/// How near (pixels) the pointer must be to a handle to grab it.
const GRAB_PIXELS: f32 = 8.0;

pub struct CameraPlugin;

impl Plugin for CameraPlugin {
    fn build(&self, app: &mut App) {
        app.init_resource::<Drag>()
            .init_resource::<HandleDrag>()
            .add_systems(Startup, spawn_camera)
            .add_systems(
                Update,
                (reframe, layer_handle, pick_and_drag, orbit)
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

/// The selected layer's handle, from what its last replay did.
fn handle_of(doc: &Document, session: &Session, ui: &UiState) -> Option<Handle> {
    let i = ui.selected_layer?;
    let layer = doc.scene.edits.get(i)?;
    let edit = session.stack.as_ref()?.edits.get(i)?.as_ref()?;
    let scale = latte_core::trajectory::ModelFrame::fit(&edit.original).scale;
    let effect = edit.understanding.as_ref()?.effect();
    if effect.needs_object() {
        let object = doc.scene.objects.get(edit.grounding.referred?)?;
        return Some(Handle::Locality {
            layer: i,
            center: object.position,
            scale,
            locality: layer.locality,
        });
    }
    let (c, sign) = effect.axis()?;
    let mut axis = [0.0; 3];
    axis[c] = sign;
    Some(Handle::Strength {
        layer: i,
        origin: edit.original.waypoints[edit.original.len() / 2].position,
        axis,
        unit: 0.15 * scale,
        strength: layer.strength,
    })
}

/// Where the selected layer's handle is grabbed and the point it is measured from (the ring's
/// centre, the arrow's tail), in window coordinates: for scripted sessions that drag it.
pub fn handle_on_screen(
    doc: &Document,
    session: &Session,
    ui: &UiState,
    camera: (&Camera, &GlobalTransform),
) -> Option<(Vec2, Vec2)> {
    let handle = handle_of(doc, session, ui)?;
    let (grab, from) = match handle {
        Handle::Locality { center, .. } => (handle_points(&handle)[0], to_bevy(center)),
        Handle::Strength { .. } => {
            let p = handle_points(&handle);
            (p[1], p[0])
        }
    };
    let on_screen = |p: Vec3| camera.0.world_to_viewport(camera.1, p).ok();
    Some((on_screen(grab)?, on_screen(from)?))
}

/// Points along the handle, for drawing and for grabbing.
fn handle_points(h: &Handle) -> Vec<Vec3> {
    match *h {
        Handle::Locality {
            center,
            scale,
            locality,
            ..
        } => (0..=48)
            .map(|k| {
                let a = k as f64 / 48.0 * std::f64::consts::TAU;
                let r = locality * scale;
                to_bevy([center[0] + r * a.cos(), center[1] + r * a.sin(), center[2]])
            })
            .collect(),
        Handle::Strength {
            origin,
            axis,
            unit,
            strength,
            ..
        } => {
            let len = unit * strength.max(0.05);
            vec![
                to_bevy(origin),
                to_bevy(std::array::from_fn(|c| origin[c] + axis[c] * len)),
            ]
        }
    }
}

/// Draws the selected layer's handle; a left-drag that starts on it re-tunes the layer
/// (one undo step per drag) instead of orbiting or moving an object. It draws with the view's
/// gizmo group: Bevy's default group, merely used, halved the editor's frame rate on the
/// software renderer (24 against 55 fps on the kitchen scene).
#[allow(clippy::too_many_arguments)]
fn layer_handle(
    mut contexts: EguiContexts,
    mut gizmos: Gizmos<latte_view::view3d::FrameGizmos>,
    buttons: Res<ButtonInput<MouseButton>>,
    window: Single<&Window, With<PrimaryWindow>>,
    camera: Single<(&Camera, &GlobalTransform), With<Camera3d>>,
    mut doc: ResMut<Document>,
    mut session: ResMut<Session>,
    ui: Res<UiState>,
    mut drag: ResMut<HandleDrag>,
) {
    // Drawn as the layer is now; grabbed and dragged with the geometry it had at the grab.
    let live = handle_of(&doc, &session, &ui);
    let Some(handle) = drag.0.or(live) else {
        return;
    };
    let drawn = handle_points(&live.unwrap_or(handle));
    match handle {
        Handle::Locality { .. } => {
            gizmos.linestrip(drawn.iter().copied(), HANDLE_COLOR);
        }
        Handle::Strength { .. } => {
            gizmos.arrow(drawn[0], drawn[1], HANDLE_COLOR);
        }
    }
    let points = handle_points(&handle);
    let (cam, cam_tf) = *camera;
    let Some(cursor) = window.cursor_position() else {
        return;
    };
    // Bevy's viewport conversions work in window coordinates (the viewport's offset right of
    // the panels is theirs to apply), like the cursor.
    let at = cursor;
    if drag.0.is_none() {
        if !buttons.just_pressed(MouseButton::Left) || pointer_over_ui(&mut contexts) {
            return;
        }
        let screen: Vec<Vec2> = points
            .iter()
            .filter_map(|p| cam.world_to_viewport(cam_tf, *p).ok())
            .collect();
        let near = match handle {
            Handle::Locality { .. } => screen
                .windows(2)
                .any(|s| Segment2d::new(s[0], s[1]).closest_point(at).distance(at) < GRAB_PIXELS),
            // The arrow is grabbed by its tip.
            Handle::Strength { .. } => screen
                .last()
                .is_some_and(|t| t.distance(at) < 2.0 * GRAB_PIXELS),
        };
        if near {
            drag.0 = Some(handle);
        }
        return;
    }
    if !buttons.pressed(MouseButton::Left) {
        drag.0 = None;
        doc.end_coalesce();
        return;
    }
    let Ok(ray) = cam.viewport_to_world(cam_tf, at) else {
        return;
    };
    match handle {
        Handle::Locality {
            layer,
            center,
            scale,
            ..
        } => {
            let height = to_bevy(center).y;
            if let Some(t) =
                ray.intersect_plane(Vec3::new(0.0, height, 0.0), InfinitePlane3d::new(Vec3::Y))
            {
                let p = from_bevy(ray.get_point(t));
                let r = ((p[0] - center[0]).powi(2) + (p[1] - center[1]).powi(2)).sqrt();
                let locality = (r / scale).clamp(0.1, 1.0);
                super::edit_layers(&mut doc, Some("layer-handle"), |e| {
                    e[layer].locality = locality
                });
                session.status = format!("layer {} locality {locality:.2}", layer + 1);
            }
        }
        Handle::Strength {
            layer,
            origin,
            axis,
            unit,
            ..
        } => {
            // The point of the arrow's line nearest the pointer's ray.
            let (o, d) = (to_bevy(origin), to_bevy(axis).normalize_or_zero());
            let w = o - ray.origin;
            let (b, dd, e) = (d.dot(*ray.direction), d.dot(w), ray.direction.dot(w));
            let denom = 1.0 - b * b;
            if denom > 1e-4 {
                let s = (b * e - dd) / denom;
                let strength = (s as f64 / unit).clamp(0.0, 2.0);
                super::edit_layers(&mut doc, Some("layer-handle"), |e| {
                    e[layer].strength = strength
                });
                session.status = format!("layer {} strength {strength:.2}", layer + 1);
            }
        }
    }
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

/// How far (in waypoints) a dragged waypoint pulls its neighbours: a Gaussian of this width,
/// so the path bends smoothly instead of growing a kink.
const WAYPOINT_PULL: f64 = 2.5;

/// `base` with waypoint `i` moved by `delta` and its neighbours pulled along; fixed ends stay.
pub fn pull_waypoint(
    base: &[Waypoint],
    i: usize,
    delta: [f64; 3],
    fixed: latte_core::execution::Fixed,
    workspace: &latte_core::scene::Workspace,
) -> Vec<Waypoint> {
    let n = base.len();
    base.iter()
        .enumerate()
        .map(|(j, w)| {
            let pinned = (j == 0 && fixed.start) || (j + 1 == n && fixed.goal);
            let d = (j as f64 - i as f64) / WAYPOINT_PULL;
            let k = if pinned { 0.0 } else { (-0.5 * d * d).exp() };
            let mut w = *w;
            for c in 0..3 {
                w.position[c] =
                    (w.position[c] + k * delta[c]).clamp(workspace.min[c], workspace.max[c]);
            }
            w
        })
        .collect()
}

/// What a left press picked: the nearest waypoint of the scene's trajectory within a few
/// pixels, else the object under the pointer.
fn pick(
    ray: Ray3d,
    at: Vec2,
    camera: (&Camera, &GlobalTransform),
    doc: &Document,
    objects: &Query<&ObjectMesh>,
) -> Option<(Grabbed, Vec3)> {
    let waypoint = doc
        .original
        .waypoints
        .iter()
        .enumerate()
        .filter_map(|(i, w)| {
            let p = to_bevy(w.position);
            let v = camera.0.world_to_viewport(camera.1, p).ok()?;
            (v.distance(at) < GRAB_PIXELS).then_some((i, v.distance(at), p))
        })
        .min_by(|a, b| a.1.total_cmp(&b.1));
    if let Some((i, _, p)) = waypoint {
        let t = (p - ray.origin).dot(*ray.direction);
        return Some((
            Grabbed::Waypoint(i, doc.original.waypoints.clone()),
            ray.get_point(t) - p,
        ));
    }
    objects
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
        .min_by(|a, b| a.1.total_cmp(&b.1))
        .map(|(i, t)| {
            (
                Grabbed::Object(i),
                ray.get_point(t) - to_bevy(doc.scene.objects[i].position),
            )
        })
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
    handle: Res<HandleDrag>,
) {
    if handle.0.is_some() {
        return;
    }
    let (cam, cam_tf) = *camera;
    let Some(cursor) = window.cursor_position() else {
        return;
    };
    // Bevy's viewport conversions work in window coordinates (the viewport's offset right of
    // the panels is theirs to apply), like the cursor.
    let at = cursor;
    let Ok(ray) = cam.viewport_to_world(cam_tf, at) else {
        return;
    };
    if buttons.just_pressed(MouseButton::Left) && !pointer_over_ui(&mut contexts) {
        let hit = pick(ray, at, (cam, cam_tf), &doc, &objects);
        ui.selected = match &hit {
            Some((Grabbed::Object(i), _)) => Some(*i),
            _ => None,
        };
        drag.0 = hit.map(|(what, grab)| (what, doc.scene.clone(), grab));
    }
    let Some((what, before, grab)) = &drag.0 else {
        return;
    };
    let grab = *grab;
    if keys.just_pressed(KeyCode::Escape) {
        // Back to where the drag started; nothing enters the history.
        if &doc.scene != before {
            doc.scene = before.clone();
            doc.touched();
        }
        session.status = "drag cancelled".into();
        drag.0 = None;
        return;
    }
    let at_start = match what {
        Grabbed::Object(i) => before.objects[*i].position,
        Grabbed::Waypoint(i, base) => base[*i].position,
    };
    if buttons.pressed(MouseButton::Left) {
        let start = to_bevy(at_start);
        let vertical = keys.any_pressed([KeyCode::ShiftLeft, KeyCode::ShiftRight]);
        // Up and down: a vertical plane through the point, facing the camera.
        let plane = if vertical {
            let mut facing = cam_tf.forward().as_vec3();
            facing.y = 0.0;
            InfinitePlane3d::new(Dir3::new(facing).unwrap_or(Dir3::Z))
        } else {
            InfinitePlane3d::new(Vec3::Y)
        };
        let Some(t) = ray.intersect_plane(start + grab, plane) else {
            return;
        };
        let p = from_bevy(ray.get_point(t) - grab);
        let axes: &[usize] = if vertical { &[2] } else { &[0, 1] };
        let w = doc.scene.workspace;
        match what {
            Grabbed::Object(i) => {
                let mut q = doc.scene.objects[*i].position;
                for &c in axes {
                    q[c] = p[c].clamp(w.min[c], w.max[c]);
                }
                if q != doc.scene.objects[*i].position {
                    doc.scene.objects[*i].position = q;
                    doc.touched();
                }
            }
            Grabbed::Waypoint(i, base) => {
                let mut delta = [0.0; 3];
                for &c in axes {
                    delta[c] = p[c] - at_start[c];
                }
                let moved = pull_waypoint(base, *i, delta, doc.scene.fixed, &w);
                let spec = TrajectorySpec::Waypoints(moved);
                if doc.scene.trajectory != spec {
                    doc.scene.trajectory = spec;
                    doc.touched();
                }
            }
        }
        return;
    }
    let changed = &doc.scene != before;
    if changed {
        doc.push_undo(before.clone());
    }
    match what {
        Grabbed::Object(i) => {
            let name = doc.scene.objects[*i].name.clone();
            if changed {
                session.status = format!("moved the {name}");
            } else if let Some(l) = ui.selected_layer.filter(|l| *l < doc.scene.edits.len()) {
                // A click, not a drag: the selected layer now acts on this object.
                super::edit_layers(&mut doc, None, |e| e[l].object = Some(name.clone()));
                session.status = format!("layer {} now acts on the {name}", l + 1);
            }
        }
        Grabbed::Waypoint(i, _) if changed => {
            session.status = format!(
                "moved waypoint {} of the trajectory (its neighbours follow; the layers re-apply)",
                i + 1
            );
        }
        Grabbed::Waypoint(..) => {}
    }
    drag.0 = None;
}

fn orbit(
    mut contexts: EguiContexts,
    buttons: Res<ButtonInput<MouseButton>>,
    motion: Res<AccumulatedMouseMotion>,
    scroll: Res<AccumulatedMouseScroll>,
    drag: Res<Drag>,
    handle: Res<HandleDrag>,
    mut cam: Single<(&mut Orbit, &mut Transform)>,
) {
    if handle.0.is_some() {
        return;
    }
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_dragged_waypoint_pulls_its_neighbours_less_and_fixed_ends_stay() {
        let base: Vec<Waypoint> = (0..21)
            .map(|i| Waypoint::new([i as f64 * 0.05, 0.0, 0.2], 0.1))
            .collect();
        let ws = latte_core::scene::Workspace {
            min: [-1.0; 3],
            max: [2.0; 3],
        };
        let fixed = latte_core::execution::Fixed {
            start: true,
            goal: true,
        };
        let moved = pull_waypoint(&base, 10, [0.0, 0.0, 0.1], fixed, &ws);
        let lift = |j: usize| moved[j].position[2] - 0.2;
        assert!((lift(10) - 0.1).abs() < 1e-12);
        assert!(lift(9) < lift(10) && lift(9) > 0.05 && (lift(9) - lift(11)).abs() < 1e-12);
        assert!(lift(2) < 0.001);
        assert_eq!((moved[0], moved[20]), (base[0], base[20]));
        // Never out of the workspace.
        let far = pull_waypoint(&base, 10, [0.0, 0.0, 5.0], fixed, &ws);
        assert!(far.iter().all(|w| w.position[2] <= 2.0));
    }
}
