//! A scene's edit stack. Each applied command is a [`Layer`] over the scene's own trajectory:
//! the result is computed from that trajectory through the enabled layers in order, each layer's
//! output the next one's input, so any layer can be switched off, re-ordered, deleted or
//! re-tuned later. The stack is saved in the scene file (`edits: [...]`) and replayed by
//! `latte apply`, `latte record` and the editor.

use std::path::Path;

use anyhow::Result;
use serde::{Deserialize, Serialize};

use crate::pipeline::{DEFAULT_LOCALITY, Edit, EditRequest, Engine, Pipeline};
use crate::scene::{Scene, TrajectorySpec};
use crate::trajectory::Trajectory;

/// One command of the stack, with how it is applied.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Layer {
    pub command: String,
    #[serde(default = "default_engine")]
    pub engine: Engine,
    /// Radius of influence in the model frame (see [`EditRequest::locality`]).
    #[serde(default = "default_locality")]
    pub locality: f64,
    /// How much of the engine's change is applied: 0 none, 1 as the engine made it.
    #[serde(default = "default_strength")]
    pub strength: f64,
    /// The object the user said the command means; `None` lets grounding decide.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub object: Option<String>,
    #[serde(default = "enabled", skip_serializing_if = "is_enabled")]
    pub enabled: bool,
}

/// The strengths a layer may have: a change can be faded out or doubled, not more.
pub const STRENGTH_RANGE: std::ops::RangeInclusive<f64> = 0.0..=2.0;

fn default_engine() -> Engine {
    Engine::Model
}

fn default_locality() -> f64 {
    DEFAULT_LOCALITY
}

fn default_strength() -> f64 {
    1.0
}

fn enabled() -> bool {
    true
}

fn is_enabled(b: &bool) -> bool {
    *b
}

impl Layer {
    /// A layer at full strength, grounding left to the command.
    pub fn new(command: &str, engine: Engine, locality: f64) -> Self {
        Self {
            command: command.into(),
            engine,
            locality,
            strength: 1.0,
            object: None,
            enabled: true,
        }
    }

    /// The request that applies this layer to `scene` (whose trajectory is the layer's input).
    pub fn request<'a>(
        &'a self,
        scene: &'a Scene,
        images_dir: Option<&'a Path>,
    ) -> EditRequest<'a> {
        EditRequest {
            scene,
            command: &self.command,
            locality: self.locality,
            engine: self.engine,
            images_dir,
            strength: self.strength,
            object: self.object.as_deref(),
        }
    }

    /// What is wrong with the layer in `scene`, for the scene file's checks: `None` when fine.
    pub fn problem(&self, scene: &Scene) -> Option<String> {
        let checked = crate::pipeline::check_command(&self.command)
            .map(|_| ())
            .and_then(|()| crate::pipeline::check_locality(self.locality))
            .and_then(|()| crate::pipeline::check_strength(self.strength));
        if let Err(e) = checked {
            return Some(e.to_string());
        }
        if let Some(o) = &self.object
            && !scene.objects.iter().any(|x| &x.name == o)
        {
            return Some(format!(
                "object \"{o}\" is not an object of the scene (it has: {}); name one of them, or remove `object` to let grounding choose",
                scene.object_names().join(", ")
            ));
        }
        None
    }
}

/// What the stack produced: each layer's edit (`None` for a disabled layer) and the result.
#[derive(Clone, Debug)]
pub struct Replay {
    pub edits: Vec<Option<Edit>>,
    /// The trajectory after the last enabled layer (the scene's own when none is).
    pub result: Trajectory,
}

impl Replay {
    /// The edit of the last enabled layer, if any.
    pub fn last(&self) -> Option<&Edit> {
        self.edits.iter().rev().flatten().next()
    }

    /// The scene a further command applies to: `scene` itself when it has no stack, else
    /// `scene` with the stack's result as its trajectory.
    pub fn on_top<'a>(&self, scene: &'a Scene) -> std::borrow::Cow<'a, Scene> {
        if scene.edits.is_empty() {
            std::borrow::Cow::Borrowed(scene)
        } else {
            std::borrow::Cow::Owned(with_trajectory(scene, &self.result))
        }
    }

    /// The JSON `latte apply` writes for the replayed stack of `scene`.
    pub fn report(&self, scene: &Scene) -> StackReport {
        StackReport {
            layers: scene
                .edits
                .iter()
                .zip(&self.edits)
                .map(|(layer, edit)| LayerReport {
                    layer: layer.clone(),
                    result: edit.as_ref().map(Edit::report),
                })
                .collect(),
            original: scene.trajectory().waypoints,
            modified: self.result.waypoints.clone(),
        }
    }
}

/// The engine a pipeline must be able to run for `layers`: the model when an enabled one uses
/// it (a model that fails to load is then an error), else the field engine.
pub fn engine_to_load<'a>(layers: impl IntoIterator<Item = &'a Layer>) -> Engine {
    if layers
        .into_iter()
        .any(|l| l.enabled && l.engine == Engine::Model)
    {
        Engine::Model
    } else {
        Engine::Field
    }
}

/// The scene with `trajectory` as its trajectory and no edit stack: the input of one layer.
pub fn with_trajectory(scene: &Scene, trajectory: &Trajectory) -> Scene {
    Scene {
        trajectory: TrajectorySpec::Waypoints(trajectory.waypoints.clone()),
        edits: Vec::new(),
        ..scene.clone()
    }
}

/// Remembers each layer's input and edit, so re-running a stack where only layer k changed
/// recomputes layers k.. and reuses the rest (the editor re-runs it on every slider step).
#[derive(Default)]
pub struct ReplayCache {
    steps: Vec<(Scene, Layer, Edit)>,
}

/// Applies `scene.edits` in order to the scene's trajectory.
pub fn replay(
    pipeline: &Pipeline,
    scene: &Scene,
    images_dir: Option<&Path>,
    cache: &mut ReplayCache,
) -> Result<Replay> {
    let mut current = scene.trajectory();
    let mut edits = Vec::with_capacity(scene.edits.len());
    let mut steps = Vec::new();
    for (i, layer) in scene.edits.iter().enumerate() {
        if !layer.enabled {
            edits.push(None);
            continue;
        }
        let input = with_trajectory(scene, &current);
        let cached = cache
            .steps
            .get(steps.len())
            .filter(|(s, l, _)| *s == input && l == layer)
            .map(|(_, _, e)| e.clone());
        let edit = match cached {
            Some(e) => e,
            None => pipeline
                .edit(&layer.request(&input, images_dir))
                .map_err(|e| e.context(format!("layer {} (\"{}\")", i + 1, layer.command)))?,
        };
        current = edit.modified.clone();
        steps.push((input, layer.clone(), edit.clone()));
        edits.push(Some(edit));
    }
    cache.steps = steps;
    Ok(Replay {
        edits,
        result: current,
    })
}

/// The JSON `latte apply` writes for a replayed stack.
#[derive(Clone, Debug, Serialize)]
pub struct StackReport {
    pub layers: Vec<LayerReport>,
    /// The scene's own trajectory.
    pub original: Vec<crate::trajectory::Waypoint>,
    /// After the last enabled layer.
    pub modified: Vec<crate::trajectory::Waypoint>,
}

#[derive(Clone, Debug, Serialize)]
pub struct LayerReport {
    pub layer: Layer,
    /// What the layer did (`null` when it is disabled).
    pub result: Option<crate::pipeline::EditReport>,
}
