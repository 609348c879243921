//! One command applied to one scene, end to end: check the command, resample the original to the
//! model's waypoints, move to the model frame, ground the command, run an engine (the learned
//! model or the field engine), move back, and post-process into the admissible region.

use std::path::PathBuf;
use std::sync::Arc;

use anyhow::{Context, Result, bail};
use serde::Serialize;

use crate::constraints::Admissible;
use crate::field_engine::{FieldEngine, Reading};
use crate::language::{Grounder, Grounding, SentenceEncoder};
use crate::model::{LoadedModel, ModelInput};
use crate::scene::Scene;
use crate::trajectory::{MODEL_WAYPOINTS, ModelFrame, Trajectory};

#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, serde::Deserialize, clap::ValueEnum)]
#[serde(rename_all = "lowercase")]
pub enum Engine {
    /// The trained LATTE network.
    Model,
    /// The interpretable template + vector-field engine.
    Field,
}

impl Engine {
    pub fn name(self) -> &'static str {
        match self {
            Engine::Model => "model",
            Engine::Field => "field",
        }
    }
}

/// The grounding score of one object, for display.
#[derive(Clone, Debug, Serialize)]
pub struct ObjectScore {
    pub object: String,
    pub score: f32,
}

/// Everything one application produced, in scene units.
#[derive(Clone, Debug, Serialize)]
pub struct ApplyResult {
    pub command: String,
    pub locality: f64,
    pub engine: Engine,
    pub grounding: Vec<ObjectScore>,
    pub referred: Option<String>,
    pub original: Vec<[f64; 4]>,
    /// The engine's output before post-processing.
    pub predicted: Vec<[f64; 4]>,
    pub modified: Vec<[f64; 4]>,
    pub adjusted: Vec<usize>,
    pub warnings: Vec<String>,
    pub understood: Option<String>,
    #[serde(skip)]
    pub reading: Option<Reading>,
    #[serde(skip)]
    pub grounding_detail: Option<Grounding>,
}

/// Checks a command before any work: empty, too long, or without words is a clear error.
pub fn check_command(command: &str) -> Result<&str> {
    let c = command.trim();
    if c.is_empty() {
        bail!(
            "the command is empty: type what should change, e.g. \"stay further away from the laptop\""
        );
    }
    if c.chars().count() > 300 {
        bail!(
            "the command is {} characters long; keep it to one instruction under 300 characters",
            c.chars().count()
        );
    }
    if !c.chars().any(|ch| ch.is_alphabetic()) {
        bail!(
            "the command \"{c}\" has no words; say what should change, e.g. \"go slower near the glass\""
        );
    }
    Ok(c)
}

pub struct Pipeline {
    pub grounder: Grounder,
    pub model: Option<Arc<LoadedModel>>,
    pub field: FieldEngine,
}

impl Pipeline {
    pub fn new(encoder: Arc<SentenceEncoder>, model: Option<Arc<LoadedModel>>) -> Result<Self> {
        let field = FieldEngine::new(&encoder)?;
        Ok(Self {
            grounder: Grounder::new(encoder),
            model,
            field,
        })
    }

    /// Uses CLIP for grounding by object images from now on.
    pub fn with_clip(mut self, clip: Arc<crate::language::clip::Clip>) -> Self {
        self.grounder.clip = Some(clip);
        self
    }

    /// Image-mode grounding when CLIP is loaded and every object has a readable image
    /// (paths relative to `images_dir`); otherwise text mode on the names.
    fn ground(
        &self,
        scene: &Scene,
        images_dir: Option<&std::path::Path>,
        command: &str,
        warnings: &mut Vec<String>,
    ) -> Result<Grounding> {
        let names = scene.object_names();
        if let (Some(clip), Some(dir)) = (&self.grounder.clip, images_dir) {
            if !scene.objects.is_empty() && scene.objects.iter().all(|o| o.image.is_some()) {
                let images: Result<Vec<_>> = scene
                    .objects
                    .iter()
                    .map(|o| {
                        let p = dir.join(o.image.as_ref().unwrap());
                        let img = image::open(&p)
                            .with_context(|| format!("{}: cannot read the image", p.display()))?;
                        clip.preprocess(&img)
                    })
                    .collect();
                match images {
                    Ok(images) => return self.grounder.ground_images(command, &images, &names),
                    Err(e) => warnings.push(format!("{e:#}; grounding by object names instead")),
                }
            }
        }
        self.grounder.ground_names(command, &names)
    }

    /// Loads the encoder from `models_dir` and the model at `model_path` (default: the shipped
    /// one); a missing model is only an error when `engine` needs it.
    pub fn load(
        models_dir: &std::path::Path,
        model_path: Option<PathBuf>,
        engine: Engine,
    ) -> Result<Self> {
        let encoder = crate::language::load_sentence_encoder(models_dir)?;
        let path = model_path.unwrap_or_else(crate::model::default_model_path);
        let model = match LoadedModel::load(&path) {
            Ok(m) => Some(Arc::new(m)),
            Err(e) if engine == Engine::Model => return Err(e),
            Err(_) => None,
        };
        let pipeline = Self::new(encoder, model)?;
        let clip_spec = &crate::language::models::CLIP;
        if crate::language::models::is_present(clip_spec, models_dir) {
            let dir = crate::language::models::model_path(clip_spec, models_dir);
            let config = candle_transformers::models::clip::ClipConfig::vit_base_patch32();
            let clip = crate::language::clip::Clip::load(&dir, config)?;
            return Ok(pipeline.with_clip(Arc::new(clip)));
        }
        Ok(pipeline)
    }

    pub fn apply(
        &self,
        scene: &Scene,
        command: &str,
        locality: f64,
        engine: Engine,
    ) -> Result<ApplyResult> {
        self.apply_in(scene, None, command, locality, engine)
    }

    /// `images_dir` is where the scene's object image paths are relative to (its file's folder).
    pub fn apply_in(
        &self,
        scene: &Scene,
        images_dir: Option<&std::path::Path>,
        command: &str,
        locality: f64,
        engine: Engine,
    ) -> Result<ApplyResult> {
        let command = check_command(command)?;
        if !(0.0..=1.5).contains(&locality) || !locality.is_finite() {
            bail!("--locality {locality} is outside [0, 1.5]; 0.3–0.9 is the trained range");
        }
        let mut warnings = Vec::new();
        let scene_traj = scene.trajectory();
        let original = if scene_traj.len() == MODEL_WAYPOINTS {
            scene_traj
        } else {
            warnings.push(format!(
                "the trajectory was resampled from {} to {MODEL_WAYPOINTS} waypoints",
                scene_traj.len()
            ));
            scene_traj.resample(MODEL_WAYPOINTS)
        };
        let frame = ModelFrame::fit(&original);
        let input = frame.to_model(&original);
        let objects: Vec<[f64; 3]> = scene
            .objects
            .iter()
            .map(|o| frame.point_to_model(o.position))
            .collect();
        let names = scene.object_names();
        let grounding = self.ground(scene, images_dir, command, &mut warnings)?;
        let mut reading = None;
        let predicted_model: Trajectory = match engine {
            Engine::Model => {
                let model = self
                    .model
                    .as_ref()
                    .context("no trained model is loaded (pass --model, or use --engine field)")?;
                if names.len() > model.card.config.max_objects {
                    warnings.push(format!(
                        "the scene has {} objects; the model sees the {} most likely referents",
                        names.len(),
                        model.card.config.max_objects
                    ));
                }
                let inp = ModelInput {
                    text: self.grounder.encoder.encode(command)?,
                    locality,
                    grounding: grounding.probs.clone(),
                    objects: objects.clone(),
                    waypoints: input.waypoints.clone(),
                };
                Trajectory::new(model.predict(&[&inp])?.remove(0))
            }
            Engine::Field => {
                match self
                    .field
                    .read(&self.grounder.encoder, command, &names, &grounding)?
                {
                    Some(r) => {
                        let out = self.field.apply(&r, &input, &objects, locality);
                        reading = Some(r);
                        out
                    }
                    None => {
                        warnings.push(format!("the field engine did not understand \"{command}\"; the trajectory is unchanged"));
                        input.clone()
                    }
                }
            }
        };
        // Unchanged means unchanged: no round trip through the model frame.
        let predicted = if reading.is_none() && engine == Engine::Field {
            original.clone()
        } else {
            frame.from_model(&predicted_model)
        };
        if predicted.waypoints.iter().flatten().any(|v| !v.is_finite()) {
            bail!(
                "the {} engine produced non-finite waypoints; nothing was changed",
                engine.name()
            );
        }
        let region = Admissible::from_scene(scene);
        let adjusted = region.satisfy(&original, &predicted);
        warnings.extend(adjusted.warnings.iter().cloned());
        if !adjusted.adjusted.is_empty() {
            warnings.push(format!(
                "{} waypoint(s) were held back by the constraints",
                adjusted.adjusted.len()
            ));
        }
        Ok(ApplyResult {
            command: command.to_string(),
            locality,
            engine,
            grounding: names
                .iter()
                .zip(&grounding.scores)
                .map(|(n, s)| ObjectScore {
                    object: n.clone(),
                    score: *s,
                })
                .collect(),
            referred: grounding.referred.map(|i| names[i].clone()),
            original: original.waypoints.clone(),
            predicted: predicted.waypoints,
            modified: adjusted.trajectory.waypoints.clone(),
            adjusted: adjusted.adjusted,
            warnings,
            understood: reading.as_ref().map(|r| r.describe()),
            reading,
            grounding_detail: Some(grounding),
        })
    }
}

/// The result trajectory as (t, x, y, z, v) rows for a controller.
pub fn export_rows(waypoints: &[[f64; 4]], min_speed: f64) -> Vec<[f64; 5]> {
    let t = Trajectory::new(waypoints.to_vec());
    let times = t.timestamps(min_speed);
    waypoints
        .iter()
        .zip(times)
        .map(|(w, t)| [t, w[0], w[1], w[2], w[3]])
        .collect()
}

/// Writes the export as CSV or JSON, by extension.
pub fn write_export(path: &std::path::Path, waypoints: &[[f64; 4]]) -> Result<()> {
    let rows = export_rows(waypoints, 1e-3);
    let text = match path.extension().and_then(|e| e.to_str()) {
        Some("csv") => {
            let mut s = String::from("t,x,y,z,v\n");
            for r in &rows {
                s += &format!("{},{},{},{},{}\n", r[0], r[1], r[2], r[3], r[4]);
            }
            s
        }
        Some("json") => serde_json::to_string_pretty(
            &rows
                .iter()
                .map(|r| serde_json::json!({"t": r[0], "x": r[1], "y": r[2], "z": r[3], "v": r[4]}))
                .collect::<Vec<_>>(),
        )?,
        _ => bail!("{}: export as .csv or .json", path.display()),
    };
    std::fs::write(path, text).with_context(|| format!("cannot write {}", path.display()))
}
