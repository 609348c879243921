//! `latte record`: the whole pipeline logged to a Rerun recording — scene, trajectories, speed
//! profiles, command, grounding, what the field engine understood, warnings — with a rendered
//! image of the 3D view for each step (Bevy, offscreen, no window or display needed).

use std::path::{Path, PathBuf};
use std::sync::mpsc;

use anyhow::{Context, Result};
use bevy::camera::RenderTarget;
use bevy::prelude::*;
use bevy::render::render_resource::TextureFormat;
use bevy::render::view::screenshot::{Screenshot, ScreenshotCaptured};

use latte_core::model::ModelSource;
use latte_core::pipeline::{Edit, EditRequest, Engine, Pipeline};
use latte_core::scene::{Scene, Shape, TrajectorySpec};
use latte_core::trajectory::Waypoint;

use crate::view3d::{SceneViewPlugin, ViewState, default_camera};

pub const WIDTH: u32 = 960;
pub const HEIGHT: u32 = 540;

fn rgb(c: [f32; 3]) -> rerun::Color {
    rerun::Color::from_rgb(
        (c[0] * 255.0) as u8,
        (c[1] * 255.0) as u8,
        (c[2] * 255.0) as u8,
    )
}

fn p32(w: &Waypoint) -> [f32; 3] {
    w.position.map(|c| c as f32)
}

/// Static scene content: objects by shape, with labels and colours, and the workspace box.
pub fn log_scene(rec: &rerun::RecordingStream, scene: &Scene) -> Result<()> {
    rec.log_static("world", &rerun::ViewCoordinates::RIGHT_HAND_Z_UP())?;
    let w = &scene.workspace;
    let c = w.center();
    let half: [f32; 3] = std::array::from_fn(|i| ((w.max[i] - w.min[i]) / 2.0) as f32);
    rec.log_static(
        "world/workspace",
        &rerun::Boxes3D::from_centers_and_half_sizes(
            [[c[0] as f32, c[1] as f32, c[2] as f32]],
            [half],
        )
        .with_colors([rerun::Color::from_unmultiplied_rgba(120, 120, 130, 255)]),
    )?;
    for o in &scene.objects {
        let path = format!("world/objects/{}", o.name.replace(['/', ' '], "_"));
        let color = rgb(o.color.unwrap_or([0.7, 0.7, 0.72]));
        let p = [
            o.position[0] as f32,
            o.position[1] as f32,
            o.position[2] as f32,
        ];
        match o.shape {
            Shape::Sphere { radius } => rec.log_static(
                path,
                &rerun::Ellipsoids3D::from_centers_and_radii([p], [radius as f32])
                    .with_colors([color])
                    .with_labels([o.name.as_str()])
                    .with_fill_mode(rerun::FillMode::Solid),
            )?,
            Shape::Box { half_extents: h } => rec.log_static(
                path,
                &rerun::Boxes3D::from_centers_and_half_sizes(
                    [p],
                    [[h[0] as f32, h[1] as f32, h[2] as f32]],
                )
                .with_colors([color])
                .with_labels([o.name.as_str()])
                .with_fill_mode(rerun::FillMode::Solid),
            )?,
            Shape::Cylinder {
                radius,
                half_height,
            } => rec.log_static(
                path,
                &rerun::Cylinders3D::from_lengths_and_radii(
                    [2.0 * half_height as f32],
                    [radius as f32],
                )
                .with_centers([p])
                .with_colors([color])
                .with_labels([o.name.as_str()])
                .with_fill_mode(rerun::FillMode::Solid),
            )?,
        }
    }
    Ok(())
}

/// One step's trajectories, speed profiles and texts (the "step" time must already be set).
pub fn log_result(rec: &rerun::RecordingStream, r: &Edit, step: i64) -> Result<()> {
    let (original, modified) = (&r.original.waypoints, &r.modified.waypoints);
    let speed_range = original
        .iter()
        .chain(modified)
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), w| {
            (a.min(w.speed), b.max(w.speed))
        });
    let size = original
        .iter()
        .map(|w| w.position[0])
        .fold(f64::NEG_INFINITY, f64::max)
        - original
            .iter()
            .map(|w| w.position[0])
            .fold(f64::INFINITY, f64::min);
    let radius = |v: f64| -> f32 {
        let t = if speed_range.1 > speed_range.0 {
            (v - speed_range.0) / (speed_range.1 - speed_range.0)
        } else {
            0.5
        };
        ((0.004 + 0.01 * t) * size.max(0.1)) as f32
    };
    for (name, wps, color) in [
        ("original", original, rerun::Color::from_rgb(230, 25, 25)),
        ("modified", modified, rerun::Color::from_rgb(25, 90, 255)),
    ] {
        let pts: Vec<[f32; 3]> = wps.iter().map(p32).collect();
        rec.log(
            format!("world/trajectory/{name}"),
            &rerun::LineStrips3D::new([pts.clone()]).with_colors([color]),
        )?;
        rec.log(
            format!("world/trajectory/{name}/waypoints"),
            &rerun::Points3D::new(pts)
                .with_colors([color])
                .with_radii(wps.iter().map(|w| radius(w.speed))),
        )?;
    }
    let adjusted: Vec<[f32; 3]> = r
        .adjusted
        .iter()
        .filter_map(|&i| modified.get(i))
        .map(p32)
        .collect();
    rec.log(
        "world/trajectory/adjusted",
        &rerun::Points3D::new(adjusted)
            .with_colors([rerun::Color::from_rgb(255, 200, 0)])
            .with_radii([(0.02 * size.max(0.1)) as f32]),
    )?;
    let mut text = format!(
        "**{}** (engine: {}, locality {:.2})\n\n",
        r.command,
        latte_core::Choice::name(r.engine),
        r.locality
    );
    text += &format!("referred object: {}\n\n", r.referred().unwrap_or("none"));
    let scores = r.object_scores();
    for g in &scores {
        text += &format!("- {}: {:.3}\n", g.object, g.score);
    }
    if let Some(u) = r.understood() {
        text += &format!("\nunderstood: {u}\n");
    }
    for w in &r.warnings {
        text += &format!("\nwarning: {w}\n");
    }
    rec.log("command", &rerun::TextDocument::from_markdown(text))?;
    rec.log(
        "grounding",
        &rerun::BarChart::new(scores.iter().map(|g| g.score as f64).collect::<Vec<_>>()),
    )?;
    for w in &r.warnings {
        rec.log(
            "log",
            &rerun::TextLog::new(w.as_str()).with_level(rerun::TextLogLevel::WARN),
        )?;
    }
    for (j, (o, m)) in original.iter().zip(modified).enumerate() {
        rec.set_time_sequence("waypoint", j as i64);
        rec.log("speed/original", &rerun::Scalars::single(o.speed))?;
        rec.log("speed/modified", &rerun::Scalars::single(m.speed))?;
        if let Some(f) = r.feasibility.get(j) {
            rec.log(
                "feasibility/acceleration",
                &rerun::Scalars::single(f.acceleration),
            )?;
            if let Some(c) = f.clearance {
                rec.log("feasibility/clearance", &rerun::Scalars::single(c))?;
            }
            rec.log("feasibility/time", &rerun::Scalars::single(f.time))?;
        }
    }
    rec.disable_timeline("waypoint");
    rec.set_time_sequence("step", step);
    Ok(())
}

/// An offscreen Bevy app that renders the shared 3D view into an image.
pub struct OffscreenRenderer {
    app: App,
    target: Handle<Image>,
    rx: mpsc::Receiver<Image>,
    tx: mpsc::Sender<Image>,
}

impl OffscreenRenderer {
    pub fn new(scene: &Scene) -> Result<Self> {
        let mut app = App::new();
        app.add_plugins(
            DefaultPlugins
                .set(WindowPlugin {
                    primary_window: None,
                    exit_condition: bevy::window::ExitCondition::DontExit,
                    close_when_requested: false,
                    ..default()
                })
                // Compile each pipeline when first needed: with background compilation the
                // few frames before a capture can miss the meshes or the lines.
                .set(bevy::render::RenderPlugin {
                    synchronous_pipeline_compilation: true,
                    ..default()
                })
                .disable::<bevy::winit::WinitPlugin>()
                .disable::<bevy::log::LogPlugin>(),
        )
        .add_plugins(SceneViewPlugin);
        let mut image =
            Image::new_target_texture(WIDTH, HEIGHT, TextureFormat::Rgba8UnormSrgb, None);
        image.texture_descriptor.usage |= bevy::render::render_resource::TextureUsages::COPY_SRC;
        let target = app.world_mut().resource_mut::<Assets<Image>>().add(image);
        let (eye, look) = default_camera(scene);
        app.world_mut().spawn((
            Camera3d::default(),
            RenderTarget::Image(target.clone().into()),
            Transform::from_translation(eye).looking_at(look, Vec3::Y),
        ));
        app.finish();
        app.cleanup();
        let (tx, rx) = mpsc::channel();
        Ok(Self {
            app,
            target,
            rx,
            tx,
        })
    }

    pub fn state_mut(&mut self) -> Mut<'_, ViewState> {
        self.app.world_mut().resource_mut::<ViewState>()
    }

    /// Renders the current view state and returns the picture.
    pub fn render(&mut self) -> Result<image::RgbaImage> {
        for _ in 0..3 {
            self.app.update();
        }
        let tx = self.tx.clone();
        self.app
            .world_mut()
            .spawn(Screenshot::image(self.target.clone()))
            .observe(move |ev: On<ScreenshotCaptured>| {
                let _ = tx.send(ev.image.clone());
            });
        for _ in 0..30 {
            self.app.update();
            if let Ok(img) = self.rx.try_recv() {
                let dynamic = img
                    .try_into_dynamic()
                    .map_err(|e| anyhow::anyhow!("cannot read the rendered image: {e:?}"))?;
                return Ok(dynamic.to_rgba8());
            }
        }
        anyhow::bail!(
            "the offscreen render produced no image (is a Vulkan driver such as mesa-vulkan-drivers installed?)"
        )
    }
}

/// What `latte record` records.
#[derive(Clone, Debug)]
pub struct RecordOptions {
    pub scene: PathBuf,
    /// Applied in order, each result accepted as the next original.
    pub commands: Vec<String>,
    pub locality: f64,
    pub engine: Engine,
    pub model: ModelSource,
    pub models_dir: PathBuf,
    pub out: PathBuf,
    /// Also write the rendered 3D view of the last step as PNG.
    pub screenshot: Option<PathBuf>,
    /// Render the 3D view offscreen for each step (needs a Vulkan driver).
    pub render: bool,
}

pub fn run(opts: &RecordOptions) -> Result<()> {
    let start = std::time::Instant::now();
    for (flag, out) in [
        ("--out", Some(&opts.out)),
        ("--screenshot", opts.screenshot.as_ref()),
    ] {
        if let Some(out) = out {
            latte_core::durable::refuse_overwrite(out, &[opts.scene.as_path()], flag)?;
        }
    }
    let loaded = Scene::load(&opts.scene)?;
    for w in &loaded.warnings {
        eprintln!("latte: warning: {w}");
    }
    let mut scene = loaded.scene;
    let pipeline = Pipeline::load(&opts.models_dir, &opts.model, opts.engine)?;
    // The recording grows in a temporary file and replaces --out only when it is complete.
    let staged = latte_core::durable::Staged::new(&opts.out)?;
    let last_image = record_steps(opts, &pipeline, &mut scene, staged.path())
        .and_then(|last_image| staged.commit().map(|()| last_image))
        .with_context(|| format!("{}: nothing was written", opts.out.display()))?;
    if let (Some(path), Some(img)) = (&opts.screenshot, &last_image) {
        save_png(path, img)?;
    }
    eprintln!(
        "latte: recorded {} step(s) in {:.2} s → {}",
        opts.commands.len(),
        start.elapsed().as_secs_f64(),
        opts.out.display()
    );
    Ok(())
}

/// Applies each command, logging it to a recording at `path`; returns the last rendered view.
fn record_steps(
    opts: &RecordOptions,
    pipeline: &Pipeline,
    scene: &mut Scene,
    path: &Path,
) -> Result<Option<image::RgbaImage>> {
    let rec = rerun::RecordingStreamBuilder::new("latte")
        .save(path)
        .with_context(|| format!("cannot write {}", path.display()))?;
    log_scene(&rec, scene)?;
    let mut renderer = if opts.render {
        Some(OffscreenRenderer::new(scene)?)
    } else {
        None
    };
    let mut last_image = None;
    for (step, command) in opts.commands.iter().enumerate() {
        rec.set_time_sequence("step", step as i64);
        let edit = pipeline.edit(&EditRequest {
            scene,
            command,
            locality: opts.locality,
            engine: opts.engine,
            images_dir: opts.scene.parent(),
        })?;
        log_result(&rec, &edit, step as i64)?;
        if let Some(r) = renderer.as_mut() {
            {
                let mut state = r.state_mut();
                state.scene = Some(scene.clone());
                state.original = edit.original.waypoints.clone();
                state.modified = Some(edit.modified.waypoints.clone());
                state.adjusted = edit.adjusted.clone();
                state.highlight = edit.grounding.referred;
                state.revision = step as u64 + 1;
                state.scene_dir = opts.scene.parent().map(PathBuf::from);
            }
            let img = r.render()?;
            rec.log(
                "view",
                &rerun::Image::from_rgba32(img.as_raw().clone(), [img.width(), img.height()]),
            )?;
            last_image = Some(img);
        }
        eprintln!(
            "latte: step {step}: \"{}\" → {} waypoint(s) adjusted{}",
            edit.command,
            edit.adjusted.len(),
            edit.understood()
                .map(|u| format!("; understood: {u}"))
                .unwrap_or_default()
        );
        // Accept: the modified trajectory is the next command's original.
        scene.trajectory = TrajectorySpec::Waypoints(edit.modified.waypoints);
    }
    rec.flush_blocking()?;
    Ok(last_image)
}

/// Writes `img` as PNG, durably.
pub fn save_png(path: &Path, img: &image::RgbaImage) -> Result<()> {
    if let Some(d) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(d).ok();
    }
    let mut png = Vec::new();
    img.write_to(&mut std::io::Cursor::new(&mut png), image::ImageFormat::Png)
        .context("cannot encode the PNG")?;
    latte_core::durable::write(path, &png)
}
