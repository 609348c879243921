//! The 3D view shared by the editor and the recorder: objects drawn as their collision shapes,
//! the workspace, a ground grid with axis cues in the model frame's terms, the original (red) and
//! modified (blue) trajectories with waypoint markers, adjusted waypoints, the referred object.
//!
//! Scenes are z-up; Bevy is y-up. A scene point (x, y, z) is drawn at (x, z, −y), so the camera's
//! default view looks along +y ("front"), with +x ("right") to the right and +z ("up") up.

use bevy::prelude::*;

use crate::scene::{Scene, Shape};

pub const ORIGINAL_COLOR: Color = Color::srgb(0.9, 0.1, 0.1);
pub const MODIFIED_COLOR: Color = Color::srgb(0.1, 0.35, 1.0);
pub const ADJUSTED_COLOR: Color = Color::srgb(1.0, 0.8, 0.0);
pub const HIGHLIGHT_COLOR: Color = Color::srgb(1.0, 0.85, 0.2);

pub fn to_bevy(p: [f64; 3]) -> Vec3 {
    Vec3::new(p[0] as f32, p[2] as f32, -p[1] as f32)
}

pub fn from_bevy(v: Vec3) -> [f64; 3] {
    [v.x as f64, -v.z as f64, v.y as f64]
}

/// What the view shows. Bump `revision` when objects change so their meshes are rebuilt.
#[derive(Resource, Clone, Default)]
pub struct ViewState {
    pub scene: Option<Scene>,
    pub original: Vec<[f64; 4]>,
    pub modified: Option<Vec<[f64; 4]>>,
    pub adjusted: Vec<usize>,
    pub highlight: Option<usize>,
    pub selected: Option<usize>,
    pub color_by_speed: bool,
    /// Playback position in seconds along each path (None: no tip markers).
    pub playback: Option<f64>,
    pub revision: u64,
    /// Folder the scene's object image paths are relative to.
    pub scene_dir: Option<std::path::PathBuf>,
}

impl ViewState {
    /// A size that reads well in this scene (waypoint markers, line offsets).
    pub fn scale(&self) -> f32 {
        self.scene
            .as_ref()
            .map(|s| {
                let w = &s.workspace;
                (0..3).map(|c| w.max[c] - w.min[c]).fold(0.0, f64::max) as f32
            })
            .unwrap_or(1.0)
    }
}

/// Marks object mesh entities (index into the scene's objects).
#[derive(Component)]
pub struct ObjectMesh(pub usize);

/// An object's picture, kept facing the camera.
#[derive(Component)]
pub struct Billboard;

#[derive(Resource, Default)]
struct BuiltRevision(Option<u64>);

pub struct SceneViewPlugin;

impl Plugin for SceneViewPlugin {
    fn build(&self, app: &mut App) {
        app.init_resource::<ViewState>()
            .init_resource::<BuiltRevision>()
            .insert_resource(ClearColor(Color::srgb(0.96, 0.96, 0.97)))
            .add_systems(Startup, (setup_lights, configure_gizmos))
            .add_systems(
                Update,
                (rebuild_objects, face_camera, draw_overlays).chain(),
            );
    }
}

fn configure_gizmos(mut store: ResMut<GizmoConfigStore>) {
    let (config, _) = store.config_mut::<DefaultGizmoConfigGroup>();
    config.line.width = 3.5;
}

fn setup_lights(mut commands: Commands) {
    commands.insert_resource(GlobalAmbientLight {
        brightness: 600.0,
        ..default()
    });
    commands.spawn((
        DirectionalLight {
            illuminance: 6000.0,
            shadow_maps_enabled: false,
            ..default()
        },
        Transform::from_xyz(3.0, 8.0, 5.0).looking_at(Vec3::ZERO, Vec3::Y),
    ));
}

pub fn object_mesh(shape: &Shape) -> Mesh {
    match *shape {
        Shape::Sphere { radius } => Sphere::new(radius as f32).mesh().uv(24, 16),
        Shape::Box { half_extents: h } => {
            Cuboid::new(2.0 * h[0] as f32, 2.0 * h[2] as f32, 2.0 * h[1] as f32).into()
        }
        Shape::Cylinder {
            radius,
            half_height,
        } => Cylinder::new(radius as f32, 2.0 * half_height as f32).into(),
    }
}

fn rebuild_objects(
    mut commands: Commands,
    state: Res<ViewState>,
    mut built: ResMut<BuiltRevision>,
    existing: Query<Entity, Or<(With<ObjectMesh>, With<Billboard>)>>,
    mut meshes: ResMut<Assets<Mesh>>,
    mut materials: ResMut<Assets<StandardMaterial>>,
    mut images: ResMut<Assets<Image>>,
) {
    if built.0 == Some(state.revision) {
        return;
    }
    built.0 = Some(state.revision);
    for e in &existing {
        commands.entity(e).despawn();
    }
    let Some(scene) = &state.scene else { return };
    for (i, o) in scene.objects.iter().enumerate() {
        let c = o.color.unwrap_or([0.7, 0.7, 0.72]);
        commands.spawn((
            Mesh3d(meshes.add(object_mesh(&o.shape))),
            MeshMaterial3d(materials.add(StandardMaterial {
                base_color: Color::srgb(c[0], c[1], c[2]),
                perceptual_roughness: 0.7,
                ..default()
            })),
            Transform::from_translation(to_bevy(o.position)),
            ObjectMesh(i),
        ));
        // The object's picture as a small billboard above it (a missing file was already
        // reported when the scene loaded).
        let Some(path) = &o.image else { continue };
        let full = state
            .scene_dir
            .as_ref()
            .map(|d| d.join(path))
            .unwrap_or_else(|| path.clone());
        let Ok(picture) = image::open(&full) else {
            continue;
        };
        let texture = images.add(Image::from_dynamic(
            picture,
            true,
            bevy::asset::RenderAssetUsages::RENDER_WORLD,
        ));
        let size = (2.0 * o.shape.bounding_radius() as f32).max(0.04 * state.scale());
        let mut above = o.position;
        above[2] += o.shape.bounding_radius() + 0.6 * size as f64;
        commands.spawn((
            Mesh3d(meshes.add(Rectangle::new(size, size))),
            MeshMaterial3d(materials.add(StandardMaterial {
                base_color_texture: Some(texture),
                unlit: true,
                ..default()
            })),
            Transform::from_translation(to_bevy(above)),
            Billboard,
        ));
    }
}

fn face_camera(
    camera: Query<&GlobalTransform, With<Camera3d>>,
    mut boards: Query<&mut Transform, With<Billboard>>,
) {
    let Some(cam) = camera.iter().next() else {
        return;
    };
    for mut t in &mut boards {
        let to_camera = cam.translation() - t.translation;
        t.look_to(-to_camera, Vec3::Y);
    }
}

/// Blue→red by speed within `[lo, hi]`.
pub fn speed_color(v: f64, lo: f64, hi: f64) -> Color {
    let t = if hi > lo {
        ((v - lo) / (hi - lo)).clamp(0.0, 1.0) as f32
    } else {
        0.5
    };
    Color::srgb(
        0.15 + 0.8 * t,
        0.3 + 0.4 * (1.0 - (2.0 * t - 1.0).abs()),
        0.95 - 0.8 * t,
    )
}

fn draw_path(
    gizmos: &mut Gizmos,
    wps: &[[f64; 4]],
    color: Color,
    by_speed: Option<(f64, f64)>,
    marker: f32,
) {
    let pts: Vec<Vec3> = wps.iter().map(|w| to_bevy([w[0], w[1], w[2]])).collect();
    match by_speed {
        Some((lo, hi)) => {
            for (k, seg) in pts.windows(2).enumerate() {
                gizmos.line(
                    seg[0],
                    seg[1],
                    speed_color(0.5 * (wps[k][3] + wps[k + 1][3]), lo, hi),
                );
            }
        }
        None => gizmos.linestrip(pts.iter().copied(), color),
    }
    for p in &pts {
        // Few segments: 80 markers stay cheap on a software renderer.
        gizmos
            .sphere(Isometry3d::from_translation(*p), marker, color)
            .resolution(8);
    }
}

fn draw_overlays(
    mut gizmos: Gizmos,
    state: Res<ViewState>,
    objects: Query<(&ObjectMesh, &Transform)>,
) {
    let Some(scene) = &state.scene else { return };
    let s = state.scale();
    let w = &scene.workspace;
    // Workspace box and a ground grid at its floor.
    let (lo, hi) = (to_bevy(w.min), to_bevy(w.max));
    let center = (lo + hi) / 2.0;
    let size = (hi - lo).abs();
    gizmos.cube(
        Transform::from_translation(center).with_scale(size),
        Color::srgba(0.3, 0.3, 0.35, 0.35),
    );
    let cells = 10u32;
    gizmos.grid(
        Isometry3d::new(
            Vec3::new(center.x, lo.y, center.z),
            Quat::from_rotation_x(std::f32::consts::FRAC_PI_2),
        ),
        UVec2::splat(cells),
        Vec2::new(size.x / cells as f32, size.z / cells as f32),
        Color::srgba(0.5, 0.5, 0.55, 0.35),
    );
    let (origin, cues) = axis_cues(scene);
    for (tip, _, color) in cues {
        gizmos.arrow(origin, tip, color);
    }

    let marker = 0.006 * s;
    let (vlo, vhi) = state
        .original
        .iter()
        .chain(state.modified.iter().flatten())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), w| {
            (a.min(w[3]), b.max(w[3]))
        });
    let by_speed = state.color_by_speed.then_some((vlo, vhi));
    draw_path(
        &mut gizmos,
        &state.original,
        ORIGINAL_COLOR,
        by_speed,
        marker,
    );
    if let Some(m) = &state.modified {
        draw_path(&mut gizmos, m, MODIFIED_COLOR, by_speed, marker);
        for &i in &state.adjusted {
            if let Some(wp) = m.get(i) {
                gizmos.sphere(
                    Isometry3d::from_translation(to_bevy([wp[0], wp[1], wp[2]])),
                    2.5 * marker,
                    ADJUSTED_COLOR,
                );
            }
        }
    }
    if let Some(t) = state.playback {
        for (wps, color) in [
            (Some(&state.original), ORIGINAL_COLOR),
            (state.modified.as_ref(), MODIFIED_COLOR),
        ] {
            let Some(wps) = wps else { continue };
            let traj = crate::trajectory::Trajectory::new(wps.clone());
            let times = traj.timestamps(1e-3);
            let total = times.last().copied().unwrap_or(0.0).max(1e-6);
            let p = traj.sample_at_time(&times, t % total);
            gizmos.sphere(
                Isometry3d::from_translation(to_bevy([p[0], p[1], p[2]])),
                3.0 * marker,
                color,
            );
        }
    }
    for (obj, tf) in &objects {
        let Some(o) = scene.objects.get(obj.0) else {
            continue;
        };
        let r = o.shape.bounding_radius() as f32 * 1.15 + 0.01 * s;
        if state.highlight == Some(obj.0) {
            gizmos.sphere(
                Isometry3d::from_translation(tf.translation),
                r,
                HIGHLIGHT_COLOR,
            );
        }
        if state.selected == Some(obj.0) {
            gizmos.sphere(
                Isometry3d::from_translation(tf.translation),
                r * 1.1,
                Color::srgb(0.1, 0.8, 0.3),
            );
        }
    }
}

/// Axis arrows from the workspace's low corner, in the words the cartesian commands use:
/// (origin, [(tip, label, colour)]), in Bevy coordinates.
pub fn axis_cues(scene: &Scene) -> (Vec3, [(Vec3, &'static str, Color); 3]) {
    let w = &scene.workspace;
    let (lo, hi) = (to_bevy(w.min), to_bevy(w.max));
    let size = (0..3).map(|c| w.max[c] - w.min[c]).fold(0.0, f64::max) as f32;
    let origin = Vec3::new(lo.x, lo.y, hi.z.max(lo.z));
    let len = 0.15 * size;
    (
        origin,
        [
            (
                origin + Vec3::X * len,
                "right (+x)",
                Color::srgb(0.85, 0.2, 0.2),
            ),
            (
                origin + Vec3::NEG_Z * len,
                "front (+y)",
                Color::srgb(0.2, 0.7, 0.2),
            ),
            (
                origin + Vec3::Y * len,
                "up (+z)",
                Color::srgb(0.2, 0.3, 0.9),
            ),
        ],
    )
}

/// A camera placement that frames the scene, looking toward +y (front) from above and behind.
pub fn default_camera(scene: &Scene) -> (Vec3, Vec3) {
    let w = &scene.workspace;
    let target = to_bevy(w.center());
    let size = (0..3).map(|c| w.max[c] - w.min[c]).fold(0.0, f64::max) as f32;
    let eye = target + Vec3::new(0.0, 0.75 * size, 1.05 * size);
    (eye, target)
}
