//! `latte record`: the whole pipeline logged to a Rerun recording — scene, trajectories, speed
//! profiles, command, grounding, what the field engine understood, warnings — with a rendered
//! image of the 3D view for each step (Bevy, offscreen, no window or display needed).

use std::path::{Path, PathBuf};
use std::sync::mpsc;

use anyhow::{Context, Result, bail};
use bevy::camera::RenderTarget;
use bevy::prelude::*;
use bevy::render::render_resource::TextureFormat;
use bevy::render::view::screenshot::{Screenshot, ScreenshotCaptured};

use latte_core::layers::Layer;
use latte_core::model::ModelSource;
use latte_core::pipeline::{Edit, Engine, Pipeline};
use latte_core::scene::{Scene, Shape};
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
    Ok(())
}

/// Each object at the current time: its shape at its own origin, placed by its transform, so
/// an object that moves, moves in the recording (shape and pose share one entity and chunk).
pub fn log_objects(rec: &rerun::RecordingStream, scene: &Scene) -> Result<()> {
    use rerun::AsComponents;
    for o in &scene.objects {
        let color = rgb(o.color.unwrap_or([0.7, 0.7, 0.72]));
        let shape: Box<dyn AsComponents> = match o.shape {
            Shape::Sphere { radius } => Box::new(
                rerun::Ellipsoids3D::from_centers_and_radii([[0.0; 3]], [radius as f32])
                    .with_colors([color])
                    .with_labels([o.name.as_str()])
                    .with_fill_mode(rerun::FillMode::Solid),
            ),
            Shape::Box { half_extents: h } => Box::new(
                rerun::Boxes3D::from_half_sizes([[h[0] as f32, h[1] as f32, h[2] as f32]])
                    .with_colors([color])
                    .with_labels([o.name.as_str()])
                    .with_fill_mode(rerun::FillMode::Solid),
            ),
            Shape::Cylinder {
                radius,
                half_height,
            } => Box::new(
                rerun::Cylinders3D::from_lengths_and_radii(
                    [2.0 * half_height as f32],
                    [radius as f32],
                )
                .with_colors([color])
                .with_labels([o.name.as_str()])
                .with_fill_mode(rerun::FillMode::Solid),
            ),
        };
        let pose = rerun::Transform3D::from_translation(o.position.map(|c| c as f32));
        // Shape and pose in one row: one chunk per object.
        rec.log(
            object_path(&o.name),
            &[shape.as_ref(), &pose as &dyn AsComponents],
        )?;
    }
    Ok(())
}

fn object_path(name: &str) -> String {
    format!("world/objects/{}", entity_name(name))
}

/// A name as one entity-path part.
fn entity_name(name: &str) -> String {
    name.replace(['/', ' '], "_")
}

/// What produced a recording, stored as its properties.
#[derive(Clone, Debug, Default)]
pub struct RecordingProperties {
    pub scene_file: String,
    pub scene_name: String,
    pub model: String,
    pub model_sha256: String,
    pub engine: String,
    pub locality: f64,
    pub commands: Vec<String>,
}

pub fn log_properties(rec: &rerun::RecordingStream, p: &RecordingProperties) -> Result<()> {
    use rerun::components::Text;
    let text = |v: &str| [Text::from(v)];
    rec.send_recording_name(format!("latte: {}", p.scene_name))?;
    rec.send_property(
        "latte",
        &rerun::AnyValues::default()
            .with_component::<Text>("latte_version", text(env!("CARGO_PKG_VERSION")))
            .with_component::<Text>("scene_file", text(&p.scene_file))
            .with_component::<Text>("scene_name", text(&p.scene_name))
            .with_component::<Text>("model", text(&p.model))
            .with_component::<Text>("model_sha256", text(&p.model_sha256))
            .with_component::<Text>("engine", text(&p.engine))
            .with_component::<Text>("locality", text(&format!("{}", p.locality)))
            .with_component::<Text>(
                "commands",
                p.commands.iter().map(|c| Text::from(c.as_str())),
            ),
    )?;
    Ok(())
}

/// The layout the viewer opens on: the 3D scene, then the rendered view over the texts, then
/// the speed and feasibility profiles (against the `waypoint` timeline) over grounding per
/// object (against `step`); the time panel on `step`.
pub fn blueprint() -> rerun::blueprint::Blueprint {
    use rerun::blueprint::*;
    Blueprint::new(
        Horizontal::new([
            Spatial3DView::new("scene").with_origin("/world").into(),
            Vertical::new([
                Spatial2DView::new("rendered view")
                    .with_origin("/view")
                    .into(),
                TextDocumentView::new("command, understanding, warnings")
                    .with_origin("/command")
                    .into(),
            ])
            .into(),
            Vertical::new([
                TimeSeriesView::new("speed (timeline: waypoint)")
                    .with_origin("/speed")
                    .into(),
                TimeSeriesView::new("feasibility (timeline: waypoint)")
                    .with_origin("/feasibility")
                    .into(),
                TimeSeriesView::new("grounding per object (timeline: step)")
                    .with_origin("/grounding")
                    .into(),
            ])
            .into(),
        ])
        .with_column_shares([1.6, 1.0, 1.0]),
    )
    .with_time_panel(TimePanel::new().with_timeline("step"))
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
    // Waypoints the constraints held back are drawn on the modified path in amber.
    let held_back = |name: &str, i: usize| name == "modified" && r.adjusted.contains(&i);
    for (name, wps, color) in [
        ("original", original, rerun::Color::from_rgb(230, 25, 25)),
        ("modified", modified, rerun::Color::from_rgb(25, 90, 255)),
    ] {
        let pts: Vec<[f32; 3]> = wps.iter().map(p32).collect();
        let path = format!("world/trajectory/{name}");
        let line = rerun::LineStrips3D::new([pts.clone()]).with_colors([color]);
        let points = rerun::Points3D::new(pts)
            .with_colors((0..wps.len()).map(|i| {
                if held_back(name, i) {
                    rerun::Color::from_rgb(255, 200, 0)
                } else {
                    color
                }
            }))
            .with_radii(wps.iter().enumerate().map(|(i, w)| {
                if held_back(name, i) {
                    (0.02 * size.max(0.1)) as f32
                } else {
                    radius(w.speed)
                }
            }));
        // The line and its waypoints in one row: one chunk, not two.
        rec.log(path.as_str(), &[&line as &dyn rerun::AsComponents, &points])?;
    }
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
    // One entity whose series are named after the objects; names ride along in each row so
    // the entity is one chunk.
    let names = rerun::SeriesLines::new().with_names(scores.iter().map(|g| g.object.as_str()));
    rec.log(
        "grounding",
        &[
            &rerun::Scalars::new(scores.iter().map(|g| g.score as f64)) as &dyn rerun::AsComponents,
            &names,
        ],
    )?;
    // One entity per step, so chained commands' profiles stay apart; each holds its series as
    // named instances (fewer entities keep the file small).
    let speed = format!("speed/step_{step}");
    let feasibility = format!("feasibility/step_{step}");
    let speed_names = rerun::SeriesLines::new().with_names(["original", "modified"]);
    let feasibility_names =
        rerun::SeriesLines::new().with_names(["acceleration", "clearance", "time"]);
    for (j, (o, m)) in original.iter().zip(modified).enumerate() {
        rec.set_time_sequence("waypoint", j as i64);
        let speeds = rerun::Scalars::new([o.speed, m.speed]);
        rec.log(
            speed.as_str(),
            &[&speeds as &dyn rerun::AsComponents, &speed_names],
        )?;
        if let Some(f) = r.feasibility.get(j) {
            let values =
                rerun::Scalars::new([f.acceleration, f.clearance.unwrap_or(f64::NAN), f.time]);
            rec.log(
                feasibility.as_str(),
                &[&values as &dyn rerun::AsComponents, &feasibility_names],
            )?;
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
    /// Applied in order after the scene's enabled edit layers, each result the next one's
    /// input (with `locality` and `engine`).
    pub commands: Vec<String>,
    pub locality: f64,
    pub engine: Engine,
    pub model: ModelSource,
    pub models_dir: PathBuf,
    /// Where the model runs.
    pub device: latte_core::device::DeviceChoice,
    /// A file, or a live viewer.
    pub sink: crate::stream::Sink,
    /// Also write the rendered 3D view of the last step as PNG.
    pub screenshot: Option<PathBuf>,
    /// Render the 3D view offscreen for each step (needs a Vulkan driver).
    pub render: bool,
}

pub fn run(opts: &RecordOptions) -> Result<()> {
    let start = std::time::Instant::now();
    let file = match &opts.sink {
        crate::stream::Sink::File(f) => Some(f),
        _ => None,
    };
    for (flag, out) in [("--out", file), ("--screenshot", opts.screenshot.as_ref())] {
        if let Some(out) = out {
            latte_core::durable::refuse_overwrite(out, &[opts.scene.as_path()], flag)?;
        }
    }
    let loaded = Scene::load(&opts.scene)?;
    for w in &loaded.warnings {
        eprintln!("latte: warning: {w}");
    }
    // The steps are the edit stack this scene would have with the commands accepted on top.
    let scene = Scene {
        edits: steps(opts, &loaded.scene)?,
        ..loaded.scene
    };
    let engine = latte_core::layers::engine_to_load(&scene.edits);
    let pipeline = Pipeline::load_on(&opts.models_dir, &opts.model, engine, opts.device)?;
    let last_image = match file {
        // The recording grows in a temporary file and replaces --out only when it is complete.
        Some(out) => {
            let staged = latte_core::durable::Staged::new(out)?;
            record_steps(opts, &pipeline, &scene, Some(staged.path()))
                .and_then(|last_image| staged.commit().map(|()| last_image))
                .with_context(|| format!("{}: nothing was written", out.display()))?
        }
        None => record_steps(opts, &pipeline, &scene, None)?,
    };
    if let (Some(path), Some(img)) = (&opts.screenshot, &last_image) {
        save_png(path, img)?;
    }
    eprintln!(
        "latte: recorded {} step(s) in {:.2} s → {}",
        scene.edits.len(),
        start.elapsed().as_secs_f64(),
        match &opts.sink {
            crate::stream::Sink::File(f) => f.display().to_string(),
            crate::stream::Sink::Connect(url) => url.clone(),
            crate::stream::Sink::Spawn => "a new viewer".into(),
        }
    );
    Ok(())
}

/// The scene's enabled edit layers, then the commands of `opts`.
fn steps(opts: &RecordOptions, scene: &Scene) -> Result<Vec<Layer>> {
    let steps: Vec<Layer> = scene
        .edits
        .iter()
        .filter(|l| l.enabled)
        .cloned()
        .chain(
            opts.commands
                .iter()
                .map(|c| Layer::new(c, opts.engine, opts.locality)),
        )
        .collect();
    if steps.is_empty() {
        bail!(
            "{}: nothing to record: give --command TEXT, or add an edit stack (`edits: [...]`) to the scene",
            opts.scene.display()
        );
    }
    Ok(steps)
}

/// Replays the scene's edit stack (the steps) and logs each step to a recording at `path`;
/// returns the last rendered view.
fn record_steps(
    opts: &RecordOptions,
    pipeline: &Pipeline,
    scene: &Scene,
    path: Option<&Path>,
) -> Result<Option<image::RgbaImage>> {
    let replay = latte_core::layers::replay(
        pipeline,
        scene,
        opts.scene.parent(),
        &mut Default::default(),
    )?;
    let rec = crate::stream::open("latte", &opts.sink, path, blueprint())?;
    log_properties(
        &rec,
        &RecordingProperties {
            scene_file: opts.scene.display().to_string(),
            scene_name: scene.name.clone(),
            model: pipeline
                .model
                .as_ref()
                .map_or_else(|| "none".into(), |m| m.name.clone()),
            model_sha256: match &pipeline.model {
                Some(m) => m.weights_sha256()?,
                None => String::new(),
            },
            engine: latte_core::Choice::name(opts.engine).into(),
            locality: opts.locality,
            commands: scene.edits.iter().map(|l| l.command.clone()).collect(),
        },
    )?;
    log_scene(&rec, scene)?;
    let mut renderer = if opts.render {
        Some(OffscreenRenderer::new(scene)?)
    } else {
        None
    };
    let mut last_image = None;
    // Every step is enabled (see `steps`), so each has its edit.
    for (step, edit) in replay.edits.iter().flatten().enumerate() {
        rec.set_time_sequence("step", step as i64);
        log_objects(&rec, scene)?;
        log_result(&rec, edit, step as i64)?;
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
                &rerun::EncodedImage::from_file_contents(recorded_view(&img)?),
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
    }
    rec.flush_blocking()?;
    Ok(last_image)
}

/// Width of the rendered view in the recording, and its JPEG quality: about 13 kB a step
/// instead of 2 MB of raw pixels (the --screenshot PNG keeps the full render).
const RECORDED_WIDTH: u32 = 640;
const JPEG_QUALITY: u8 = 75;

/// `img` scaled to `RECORDED_WIDTH` as JPEG bytes (the viewer decodes them; alpha is dropped).
pub fn recorded_view(img: &image::RgbaImage) -> Result<Vec<u8>> {
    let height = img.height() * RECORDED_WIDTH / img.width().max(1);
    let rgb = image::DynamicImage::ImageRgba8(img.clone())
        .resize_exact(
            RECORDED_WIDTH,
            height,
            image::imageops::FilterType::Triangle,
        )
        .to_rgb8();
    let mut out = Vec::new();
    image::codecs::jpeg::JpegEncoder::new_with_quality(&mut out, JPEG_QUALITY)
        .encode_image(&rgb)
        .context("cannot encode the rendered view as JPEG")?;
    Ok(out)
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
