//! The 3D view shared by the editor and the recorder: objects drawn as their collision shapes,
//! the workspace, a ground grid with axis cues in the model frame's terms, the original (red) and
//! modified (blue) trajectories with waypoint markers, adjusted waypoints, the referred object.
//!
//! Scenes are z-up; Bevy is y-up. A scene point (x, y, z) is drawn at (x, z, −y), so the camera's
//! default view looks along +y ("front"), with +x ("right") to the right and +z ("up") up.

use bevy::prelude::*;
use bevy::render::render_resource::AsBindGroup;

use latte_core::scene::{Scene, Shape};
use latte_core::trajectory::Waypoint;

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
    pub original: Vec<Waypoint>,
    pub modified: Option<Vec<Waypoint>>,
    pub adjusted: Vec<usize>,
    pub highlight: Option<usize>,
    pub selected: Option<usize>,
    pub color_by_speed: bool,
    /// Distance to the nearest object at each waypoint of `modified`: when set, the modified
    /// path is coloured by it (red at the scene's clearance, green from 4× the clearance on).
    pub modified_clearance: Option<Vec<f64>>,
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

const VIEW_SHADER: Handle<bevy::shader::Shader> =
    bevy::asset::uuid_handle!("5f0c2a1e-8d3b-4c6e-9a7f-2b1d4e6f8a90");

/// Surfaces of the 3D view: a colour, optionally a picture, lit by one fixed light or flat.
/// Its shader (`assets/shaders/view_material.wgsl`, compiled in) is a few instructions per
/// pixel, where Bevy's PBR shader held the editor under 20 fps on a software renderer.
#[derive(Asset, TypePath, AsBindGroup, Clone)]
pub struct ViewMaterial {
    #[uniform(0)]
    pub color: LinearRgba,
    /// x = 1: lit; x = 0: flat (pictures).
    #[uniform(1)]
    pub shading: Vec4,
    #[texture(2)]
    #[sampler(3)]
    pub picture: Option<Handle<Image>>,
}

impl ViewMaterial {
    pub fn lit(color: Color) -> Self {
        Self {
            color: color.into(),
            shading: Vec4::X,
            picture: None,
        }
    }

    pub fn picture(picture: Handle<Image>) -> Self {
        Self {
            color: LinearRgba::WHITE,
            shading: Vec4::ZERO,
            picture: Some(picture),
        }
    }
}

impl Material for ViewMaterial {
    fn fragment_shader() -> bevy::shader::ShaderRef {
        VIEW_SHADER.into()
    }
}

/// The view's systems: they read [`ViewState`], so whatever fills it runs before this set.
#[derive(SystemSet, Debug, Clone, PartialEq, Eq, Hash)]
pub enum ViewSet {
    Draw,
}

pub struct SceneViewPlugin;

impl Plugin for SceneViewPlugin {
    fn build(&self, app: &mut App) {
        let _ = app
            .world_mut()
            .resource_mut::<Assets<bevy::shader::Shader>>()
            .insert(
                VIEW_SHADER.id(),
                bevy::shader::Shader::from_wgsl(
                    include_str!("../../../assets/shaders/view_material.wgsl"),
                    "latte/view_material.wgsl",
                ),
            );
        app.init_resource::<ViewState>()
            .init_resource::<BuiltRevision>()
            .init_gizmo_group::<FrameGizmos>()
            .insert_resource(ClearColor(Color::srgb(0.96, 0.96, 0.97)))
            .add_plugins((
                MaterialPlugin::<ViewMaterial>::default(),
                CpuMeshPreprocessingPlugin,
            ))
            .add_systems(Startup, (configure_gizmos, cpu_light_clustering))
            .add_systems(
                Update,
                (rebuild_objects, place_markers, face_camera, draw_overlays)
                    .chain()
                    .in_set(ViewSet::Draw),
            );
    }
}

/// Builds mesh uniforms on the CPU instead of in a compute pass.
///
/// On a software renderer (llvmpipe) Bevy's GPU mesh preprocessing runs compute shaders on the
/// CPU cores that also rasterise: with 14 objects and 80 waypoint markers the editor drew 29 fps
/// with it and 31.5 fps without (kitchen scene). Turning off
/// `PbrPlugin::use_gpu_instance_buffer_builder` alone is not enough in Bevy 0.19: the batching
/// still reads `GpuPreprocessingSupport` and the meshes vanish, so the support level itself is
/// set to none, before the mesh plugin reads it and again after the render device
/// (re)initialises it.
struct CpuMeshPreprocessingPlugin;

impl Plugin for CpuMeshPreprocessingPlugin {
    fn build(&self, app: &mut App) {
        use bevy::render::batching::gpu_preprocessing::GpuPreprocessingSupport;
        let Some(render_app) = app.get_sub_app_mut(bevy::render::RenderApp) else {
            return;
        };
        render_app
            .insert_resource(no_gpu_preprocessing())
            .add_systems(
                bevy::render::RenderStartup,
                (|mut support: ResMut<GpuPreprocessingSupport>| *support = no_gpu_preprocessing())
                    .after(bevy::render::init_gpu_resource::<GpuPreprocessingSupport>),
            );
    }
}

fn no_gpu_preprocessing() -> bevy::render::batching::gpu_preprocessing::GpuPreprocessingSupport {
    bevy::render::batching::gpu_preprocessing::GpuPreprocessingSupport {
        max_supported_mode: bevy::render::batching::gpu_preprocessing::GpuPreprocessingMode::None,
    }
}

/// Light clusters on the CPU: Bevy's GPU clustering is a compute pass (1.8 ms a frame on
/// llvmpipe) for a view whose shader reads no lights.
fn cpu_light_clustering(settings: Option<ResMut<bevy::light::cluster::GlobalClusterSettings>>) {
    if let Some(mut s) = settings {
        s.gpu_clustering = None;
    }
}

/// The workspace box, ground grid and axis cues: thin lines, which also keep the software
/// renderer's blending work small.
#[derive(Default, Reflect, GizmoConfigGroup)]
pub struct FrameGizmos;

fn configure_gizmos(mut store: ResMut<GizmoConfigStore>) {
    store.config_mut::<FrameGizmos>().0.line.width = 1.5;
    let (config, _) = store.config_mut::<DefaultGizmoConfigGroup>();
    config.line.width = 3.5;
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
    mut materials: ResMut<Assets<ViewMaterial>>,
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
            MeshMaterial3d(materials.add(ViewMaterial::lit(Color::srgb(c[0], c[1], c[2])))),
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
            MeshMaterial3d(materials.add(ViewMaterial::picture(texture))),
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

fn draw_path(gizmos: &mut Gizmos, wps: &[Waypoint], color: Color, by_speed: Option<(f64, f64)>) {
    let pts: Vec<Vec3> = wps.iter().map(|w| to_bevy(w.position)).collect();
    match by_speed {
        Some((lo, hi)) => {
            for (k, seg) in pts.windows(2).enumerate() {
                gizmos.line(
                    seg[0],
                    seg[1],
                    speed_color(0.5 * (wps[k].speed + wps[k + 1].speed), lo, hi),
                );
            }
        }
        None => gizmos.linestrip(pts.iter().copied(), color),
    }
}

/// Each segment coloured by its ends' mean distance to the nearest object: red at the scene's
/// clearance, through yellow, to green at four times it and beyond.
fn draw_by_clearance(gizmos: &mut Gizmos, wps: &[Waypoint], clearance: &[f64], minimum: f64) {
    let far = 4.0 * minimum.max(1e-3);
    for k in 0..wps.len().saturating_sub(1) {
        let c = 0.5 * (clearance[k] + clearance[k + 1]);
        let t = ((c - minimum) / (far - minimum)).clamp(0.0, 1.0) as f32;
        let color = Color::srgb((2.0 * (1.0 - t)).min(1.0), (2.0 * t).min(1.0) * 0.8, 0.1);
        gizmos.line(
            to_bevy(wps[k].position),
            to_bevy(wps[k + 1].position),
            color,
        );
    }
}

/// A waypoint marker: a small sphere mesh (instanced; as gizmo spheres, 80 markers cost a
/// software renderer 2.5 ms a frame).
#[derive(Component)]
pub struct WaypointMarker;

/// The paths the markers were last placed for.
#[derive(Default)]
struct PlacedMarkers(Option<(Vec<Waypoint>, Option<Vec<Waypoint>>, f32)>);

fn place_markers(
    mut commands: Commands,
    state: Res<ViewState>,
    mut placed: Local<PlacedMarkers>,
    mut assets: Local<Option<(Handle<Mesh>, Handle<ViewMaterial>, Handle<ViewMaterial>)>>,
    existing: Query<Entity, With<WaypointMarker>>,
    mut meshes: ResMut<Assets<Mesh>>,
    mut materials: ResMut<Assets<ViewMaterial>>,
) {
    let size = marker_size(&state);
    if placed.0.as_ref().is_some_and(|(original, modified, s)| {
        *original == state.original && *modified == state.modified && *s == size
    }) {
        return;
    }
    let now = (state.original.clone(), state.modified.clone(), size);
    let (mesh, original, modified) = assets.get_or_insert_with(|| {
        (
            meshes.add(Sphere::new(1.0).mesh().ico(1).expect("a valid icosphere")),
            materials.add(ViewMaterial::lit(ORIGINAL_COLOR)),
            materials.add(ViewMaterial::lit(MODIFIED_COLOR)),
        )
    });
    for e in &existing {
        commands.entity(e).despawn();
    }
    let paths = [(Some(&now.0), original), (now.1.as_ref(), modified)];
    for (wps, material) in paths {
        for w in wps.into_iter().flatten() {
            commands.spawn((
                Mesh3d(mesh.clone()),
                MeshMaterial3d(material.clone()),
                Transform::from_translation(to_bevy(w.position)).with_scale(Vec3::splat(size)),
                WaypointMarker,
            ));
        }
    }
    placed.0 = Some(now);
}

fn marker_size(state: &ViewState) -> f32 {
    0.009 * state.scale()
}

fn draw_overlays(
    mut gizmos: Gizmos,
    mut frame: Gizmos<FrameGizmos>,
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
    frame.cube(
        Transform::from_translation(center).with_scale(size),
        Color::srgba(0.3, 0.3, 0.35, 0.35),
    );
    let cells = 10u32;
    frame.grid(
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
        frame.arrow(origin, tip, color);
    }

    let marker = marker_size(&state);
    let (vlo, vhi) = state
        .original
        .iter()
        .chain(state.modified.iter().flatten())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), w| {
            (a.min(w.speed), b.max(w.speed))
        });
    let by_speed = state.color_by_speed.then_some((vlo, vhi));
    draw_path(&mut gizmos, &state.original, ORIGINAL_COLOR, by_speed);
    if let Some(m) = &state.modified {
        match (&state.modified_clearance, &state.scene) {
            (Some(c), Some(scene)) if c.len() == m.len() => {
                draw_by_clearance(&mut gizmos, m, c, scene.clearance)
            }
            _ => draw_path(&mut gizmos, m, MODIFIED_COLOR, by_speed),
        }
        for &i in &state.adjusted {
            if let Some(wp) = m.get(i) {
                gizmos
                    .sphere(
                        Isometry3d::from_translation(to_bevy(wp.position)),
                        1.7 * marker,
                        ADJUSTED_COLOR,
                    )
                    .resolution(12);
            }
        }
    }
    if let Some(t) = state.playback {
        for (wps, color) in [
            (Some(&state.original), ORIGINAL_COLOR),
            (state.modified.as_ref(), MODIFIED_COLOR),
        ] {
            let Some(wps) = wps else { continue };
            let traj = latte_core::trajectory::Trajectory::new(wps.clone());
            let times = traj.timestamps(latte_core::trajectory::TIMING_MIN_SPEED);
            let total = times.last().copied().unwrap_or(0.0).max(1e-6);
            let p = traj.sample_at_time(&times, t % total);
            gizmos
                .sphere(
                    Isometry3d::from_translation(to_bevy(p.position)),
                    2.0 * marker,
                    color,
                )
                .resolution(12);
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
