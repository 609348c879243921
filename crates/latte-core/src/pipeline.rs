//! One command applied to one scene, end to end: check the command, resample the original to the
//! model's waypoints, move to the model frame, ground the command, run an engine (the learned
//! model or the field engine), move back, and post-process into the admissible region.

use std::path::Path;
use std::sync::Arc;

use anyhow::{Context, Result, bail};
use serde::Serialize;

use crate::Choice;
use crate::amount::{Amount, Place, Target};
use crate::constraints::Admissible;
use crate::execution::{self, Limits, WaypointFeasibility};
use crate::field_engine::{FieldEngine, FieldRead, Reading};
use crate::intent::Effect;
use crate::language::{Grounder, Grounding, SentenceEncoder};
use crate::model::{LoadedModel, ModelInput, ModelSource};
use crate::scene::Scene;
use crate::trajectory::{MODEL_WAYPOINTS, ModelFrame, Trajectory, Waypoint};

#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Engine {
    /// The trained LATTE network.
    Model,
    /// The interpretable template + vector-field engine.
    Field,
}

impl Choice for Engine {
    const ALL: &'static [Self] = &[Engine::Model, Engine::Field];
    const NAMES: &'static [&'static str] = &["model", "field"];
}

/// One edit to perform: a command applied to a scene's trajectory.
#[derive(Clone, Copy, Debug)]
pub struct EditRequest<'a> {
    pub scene: &'a Scene,
    pub command: &'a str,
    /// Radius of influence in the model frame (0.3–0.9 trained).
    pub locality: f64,
    pub engine: Engine,
    /// Where the scene's object image paths are relative to (its file's folder).
    pub images_dir: Option<&'a Path>,
    /// How much of the engine's change is applied (1: all of it; see [`crate::layers`]).
    pub strength: f64,
    /// The object the user said the command means, overriding grounding.
    pub object: Option<&'a str>,
}

impl<'a> EditRequest<'a> {
    /// A request with the default locality (0.5), engine (the model) and no image folder.
    pub fn new(scene: &'a Scene, command: &'a str) -> Self {
        Self {
            scene,
            command,
            locality: DEFAULT_LOCALITY,
            engine: Engine::Model,
            images_dir: None,
            strength: 1.0,
            object: None,
        }
    }
}

/// The locality factor used when none is given.
pub const DEFAULT_LOCALITY: f64 = 0.5;

/// What one edit produced, in scene units.
#[derive(Clone, Debug)]
pub struct Edit {
    /// The command as typed.
    pub command: String,
    /// Misspelt words read as the table's words ("slwoer" as "slower"), in order.
    pub corrections: Vec<SpellingFix>,
    /// The command as it was read: the typed one with those corrections.
    pub command_read: String,
    pub locality: f64,
    pub engine: Engine,
    /// The scene's object names, in the order of the grounding scores.
    pub object_names: Vec<String>,
    pub grounding: Grounding,
    pub original: Trajectory,
    /// The engine's output before post-processing.
    pub predicted: Trajectory,
    pub modified: Trajectory,
    /// Waypoints post-processing held back.
    pub adjusted: Vec<usize>,
    pub warnings: Vec<String>,
    /// What the engine understood (none when it understood nothing).
    pub understanding: Option<Understanding>,
    /// The amount the command states and what the final path achieves of it.
    pub amount: Option<AmountOutcome>,
    /// The limits `modified` was timed within.
    pub limits: Limits,
    /// What each waypoint of `modified` asks of the robot.
    pub feasibility: Vec<WaypointFeasibility>,
}

impl Edit {
    /// The name of the object the command refers to, if any.
    pub fn referred(&self) -> Option<&str> {
        self.grounding
            .referred
            .map(|i| self.object_names[i].as_str())
    }

    /// The grounding score of each object, by name.
    pub fn object_scores(&self) -> Vec<ObjectScore> {
        self.object_names
            .iter()
            .zip(&self.grounding.scores)
            .map(|(n, s)| ObjectScore {
                object: n.clone(),
                score: *s,
            })
            .collect()
    }

    /// Whether the command asks for a change near an object.
    pub fn needs_object(&self) -> bool {
        match &self.understanding {
            Some(u) => u.effect().needs_object(),
            None => crate::lexicon::read(&self.command_read, true)
                .is_some_and(|r| r.sense.is_distance()),
        }
    }

    /// When the command needs an object and grounding cannot tell which (none clears the
    /// threshold, or the best two score within [`AMBIGUITY_MARGIN`]): the three best
    /// candidates (index, score), so the user can say which one.
    ///
    /// [`AMBIGUITY_MARGIN`]: crate::language::grounding::AMBIGUITY_MARGIN
    pub fn object_question(&self) -> Option<Vec<(usize, f32)>> {
        let ranked = self.grounding.ranked(3);
        let close = ranked.len() >= 2
            && ranked[0].1 - ranked[1].1 < crate::language::grounding::AMBIGUITY_MARGIN;
        let unsure = self.grounding.referred.is_none() || close;
        (self.needs_object() && unsure && !ranked.is_empty()).then_some(ranked)
    }

    pub fn understood(&self) -> Option<String> {
        let spelling: Vec<String> = self
            .corrections
            .iter()
            .map(|f| format!("\"{}\" as \"{}\"", f.typed, f.read))
            .collect();
        self.understanding.as_ref().map(|u| {
            let mut what = u.describe(self.referred());
            if let Some(a) = &self.amount {
                what.push_str(&format!("; amount: {}", a.target.describe(a.achieved)));
            }
            if !spelling.is_empty() {
                what.push_str(&format!("; spelling: read {}", spelling.join(", ")));
            }
            what
        })
    }

    /// The JSON report `latte apply` writes.
    pub fn report(&self) -> EditReport {
        EditReport {
            command: self.command.clone(),
            corrections: self.corrections.clone(),
            locality: self.locality,
            engine: self.engine,
            grounding: self.object_scores(),
            referred: self.referred().map(str::to_string),
            original: self.original.waypoints.clone(),
            predicted: self.predicted.waypoints.clone(),
            modified: self.modified.waypoints.clone(),
            adjusted: self.adjusted.clone(),
            warnings: self.warnings.clone(),
            understood: self.understood(),
            amount: self.amount.clone(),
            feasibility: self.feasibility.clone(),
        }
    }
}

/// A name from the network's training that stands in for a referred object whose name it never
/// met, when the scene's own name turns the network's change around (see `run_engine`).
pub const STAND_IN_NAME: &str = "cup";

/// Whether the network met `name` in training (`assets/names/train.txt`).
pub fn trained_name(name: &str) -> bool {
    crate::dataset::train_names()
        .iter()
        .any(|t| t.eq_ignore_ascii_case(name.trim()))
}

/// What an engine understood a command to ask.
#[derive(Clone, Debug)]
pub enum Understanding {
    /// The field engine's reading.
    Field(Reading),
    /// The model's intent head: the effects it reads, most likely first, with probabilities.
    Model(Vec<(Effect, f32)>),
    /// The lexicon read the command for the model, which was given the paper's template of
    /// that reading.
    Words {
        effect: Effect,
        cue: String,
        /// The words state a problem and the effect is its fix.
        stated: bool,
        template: String,
        /// The template names `STAND_IN_NAME` in place of the referred object.
        stand_in: bool,
    },
}

/// An object's centre this far into the locality (as a share of it) leaves a change near it
/// that may fade to nothing; an unmoved path is then explained.
const FADING_GAP: f64 = 0.5;

/// Below this probability of its best reading the model says it did not understand.
pub const MIN_INTENT_CONFIDENCE: f32 = 0.5;

impl Understanding {
    /// The change it reads.
    pub fn effect(&self) -> Effect {
        match self {
            Understanding::Field(r) => r.effect,
            Understanding::Model(e) => e[0].0,
            Understanding::Words { effect, .. } => *effect,
        }
    }

    /// Whether the words state a problem and the reading is its fix ("you were within an inch
    /// of the cup").
    pub fn stated(&self) -> bool {
        match self {
            Understanding::Field(r) => r.stated,
            Understanding::Words { stated, .. } => *stated,
            Understanding::Model(_) => false,
        }
    }

    pub fn describe(&self, object: Option<&str>) -> String {
        match self {
            Understanding::Field(r) => r.describe(),
            Understanding::Model(e) => {
                let (effect, p) = e[0];
                format!(
                    "{} (intent head, {:.0}% sure)",
                    effect.describe_with(object),
                    100.0 * p
                )
            }
            Understanding::Words {
                effect,
                cue,
                stated,
                template,
                stand_in,
            } => format!(
                "{} ({}; the model was given \"{template}\"{})",
                effect.describe_with(object),
                crate::lexicon::how_read(cue, *stated),
                match (stand_in, object) {
                    (true, Some(o)) => format!(", a name from its training for the {o}"),
                    _ => String::new(),
                }
            ),
        }
    }
}

/// An amount a command states ("5 cm to the left") and what the final path achieves of it, in
/// the target's unit (metres, a speed ratio, or m/s).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct AmountOutcome {
    pub asked: Amount,
    pub target: Target,
    pub achieved: f64,
    /// Whether the achieved value is within a fifth of the asked change.
    pub met: bool,
}

/// A misspelt word of a command and the table's word it was read as.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct SpellingFix {
    pub typed: String,
    pub read: String,
}

/// The grounding score of one object, for display.
#[derive(Clone, Debug, Serialize)]
pub struct ObjectScore {
    pub object: String,
    pub score: f32,
}

/// An edit as `latte apply` reports it (see the README's "Command line").
#[derive(Clone, Debug, Serialize)]
pub struct EditReport {
    pub command: String,
    pub corrections: Vec<SpellingFix>,
    pub locality: f64,
    pub engine: Engine,
    pub grounding: Vec<ObjectScore>,
    pub referred: Option<String>,
    pub original: Vec<Waypoint>,
    pub predicted: Vec<Waypoint>,
    pub modified: Vec<Waypoint>,
    pub adjusted: Vec<usize>,
    pub warnings: Vec<String>,
    pub understood: Option<String>,
    /// The amount the command states, the target it sets and what the final path achieves.
    pub amount: Option<AmountOutcome>,
    /// Per waypoint of `modified`: time, speed, acceleration, clearance, active limit.
    pub feasibility: Vec<WaypointFeasibility>,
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

/// The original trajectory at the model's waypoint count, with the scene in the model frame.
struct Framed {
    original: Trajectory,
    frame: ModelFrame,
    input: Trajectory,
    objects: Vec<[f64; 3]>,
}

impl Pipeline {
    pub fn new(encoder: Arc<SentenceEncoder>, model: Option<Arc<LoadedModel>>) -> Result<Self> {
        if let Some(m) = &model {
            check_model_fits_encoder(m, &encoder)?;
        }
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

    /// Loads the encoder (and CLIP, when installed) from `models_dir` and the model from
    /// `model`; a model that fails to load is only an error when `engine` needs it.
    pub fn load(models_dir: &Path, model: &ModelSource, engine: Engine) -> Result<Self> {
        Self::load_on(models_dir, model, engine, crate::device::DeviceChoice::Cpu)
    }

    /// `load`, with the model's network on `device`.
    pub fn load_on(
        models_dir: &Path,
        model: &ModelSource,
        engine: Engine,
        device: crate::device::DeviceChoice,
    ) -> Result<Self> {
        let encoder = crate::language::load_sentence_encoder(models_dir)?;
        let model = match device.open().and_then(|d| model.load_on(&d)) {
            Ok(m) => Some(Arc::new(m)),
            Err(e) if engine == Engine::Model => return Err(e),
            Err(_) => None,
        };
        let pipeline = Self::new(encoder, model)?;
        match crate::language::clip::load_installed(models_dir)? {
            Some(clip) => Ok(pipeline.with_clip(Arc::new(clip))),
            None => Ok(pipeline),
        }
    }

    /// Image-mode grounding when CLIP is loaded and every object has a readable image
    /// (paths relative to `images_dir`); otherwise text mode on the names.
    fn ground(
        &self,
        req: &EditRequest,
        command: &str,
        names: &[String],
        warnings: &mut Vec<String>,
    ) -> Result<Grounding> {
        let scene = req.scene;
        if let (Some(clip), Some(dir)) = (&self.grounder.clip, req.images_dir) {
            let images: Option<Vec<&std::path::PathBuf>> =
                scene.objects.iter().map(|o| o.image.as_ref()).collect();
            if let Some(images) = images.filter(|i| !i.is_empty()) {
                let pixels: Result<Vec<_>> = images
                    .iter()
                    .map(|image| {
                        let p = dir.join(image);
                        let img = image::open(&p)
                            .with_context(|| format!("{}: cannot read the image", p.display()))?;
                        clip.preprocess(&img)
                    })
                    .collect();
                match pixels {
                    Ok(pixels) => return self.grounder.ground_images(command, &pixels, names),
                    Err(e) => warnings.push(format!("{e:#}; grounding by object names instead")),
                }
            }
        }
        self.grounder.ground_scene(command, scene)
    }

    /// Applies one command: check it, frame the scene, ground, run the engine, move back and
    /// post-process into the admissible region.
    pub fn edit(&self, req: &EditRequest) -> Result<Edit> {
        let typed = check_command(req.command)?;
        check_locality(req.locality)?;
        check_strength(req.strength)?;
        let mut warnings = Vec::new();
        let framed = frame_scene(req.scene, &mut warnings);
        let names = req.scene.object_names();
        // "go slwoer near the cup": misspelt change words are read as the table's words
        // before grounding and the engines see the command.
        let spelling = crate::lexicon::correct_spelling(typed, &names, |w| {
            self.grounder.encoder.knows_word(w)
        });
        let command = spelling.text.as_str();
        let mut grounding = self.ground(req, command, &names, &mut warnings)?;
        if let Some(object) = req.object {
            bind(&mut grounding, &names, object)?;
        }
        let region = Admissible::from_scene(req.scene);
        let object = grounding.referred.map(|i| req.scene.objects[i].position);
        // Where amounts are measured: the referred object and the distance to its surface.
        let surface = |p: [f64; 3]| {
            grounding
                .referred
                .map_or(f64::INFINITY, |i| region.surface_distance(i, p))
        };
        let place = Place {
            object,
            surface: &surface,
        };
        // "stay 14 cm from the laptop": a distance to keep, with no word for which way, is
        // closer or further by where the path is now. "At least 14 cm" is a floor: never
        // closer (a path that keeps it already is left as it is).
        let stated_amount = crate::amount::parse(command);
        let keeping = match (stated_amount, grounding.referred) {
            (Some(Amount::Distance { metres, at_least }), Some(i))
                if crate::lexicon::read(command, true).is_none() =>
            {
                let now = place.least_distance(&framed.original);
                let way = if metres < now && !at_least {
                    "closer to"
                } else {
                    "further from"
                };
                Some(format!("{command}, {way} the {}", names[i]))
            }
            _ => None,
        };
        let command = keeping.as_deref().unwrap_or(command);
        let (predicted_model, understanding, mut acted) =
            self.run_engine(req, command, &framed, &names, &grounding, &mut warnings)?;
        let effect = understanding.as_ref().map(Understanding::effect);
        // A ground robot moves in its plane: a vertical shift is refused, not faked.
        let ground = matches!(req.scene.platform, crate::scene::Platform::Ground { .. });
        if let Some(shift @ (Effect::Up | Effect::Down)) = effect
            && acted
            && ground
        {
            let way = if shift == Effect::Up { "up" } else { "down" };
            warnings.push(format!(
                "\"{command}\" asks to move {way}, but this scene's robot drives on the ground; the trajectory is unchanged"
            ));
            acted = false;
        }
        // A change near an object reaches only `locality` from it (the generator's fields and
        // the model's kept change alike): an object beyond that from every waypoint gets none.
        // (Both in the model frame, where the locality is measured.)
        let gap = grounding.referred.map(|i| {
            framed
                .input
                .waypoints
                .iter()
                .map(|w| crate::trajectory::distance3(w.position, framed.objects[i]))
                .fold(f64::INFINITY, f64::min)
        });
        if let (Some(effect), Some(i), Some(gap)) = (effect, grounding.referred, gap)
            && acted
            && effect.needs_object()
            && gap >= req.locality
        {
            warnings.push(format!(
                "the {} is {gap:.2} from the path, farther than the locality {:.2} reaches (both in the model frame), so little or nothing near it changes: raise the locality above {gap:.2}",
                names[i], req.locality
            ));
        }
        // Unchanged means unchanged: no round trip through the model frame.
        let from_model = acted.then(|| framed.frame.from_model(&predicted_model));
        // The network's output is checked against its own reading of the command: a path that
        // moves the opposite way (away from the cup for "closer to the cup") is not acted on.
        let model_read = match &understanding {
            Some(Understanding::Model(e)) => Some(e[0].0),
            Some(Understanding::Words { effect, .. }) => Some(*effect),
            _ => None,
        };
        if let (Some(out), Some(read)) = (&from_model, model_read) {
            if moves_against(read, &framed.original, out, object) {
                let referred = grounding.referred.map(|i| names[i].as_str());
                warnings.push(format!(
                    "the model read \"{command}\" as \"{}\" but its path moves the opposite way; the trajectory is unchanged: rephrase it, or try --engine field",
                    read.describe_with(referred)
                ));
                acted = false;
            }
        }
        // "5 cm to the left", "stay 20 cm from the cup", "20 % slower": the amount typed sets
        // the size of the engine's change.
        let mut size = req.strength;
        let mut amount = None;
        // A distance in a report is the state it reports, not one to keep: "you were within an
        // inch of the cup" asks for further, not for an inch ("5 cm too close" is an excess).
        let reported = understanding.as_ref().is_some_and(Understanding::stated);
        let asked = stated_amount.filter(|a| !(reported && matches!(a, Amount::Distance { .. })));
        if let (Some(asked), Some(read), Some(out)) = (asked, effect.filter(|_| acted), &from_model)
        {
            let referred = grounding.referred.map(|i| names[i].as_str());
            match crate::amount::target(asked, read) {
                None => warnings.push(format!(
                    "\"{}\" is no amount of \"{}\"; the engine's own size of change is kept",
                    asked.describe(),
                    read.describe_with(referred)
                )),
                Some(target) => {
                    if let Some(now) =
                        crate::amount::already_met(&target, read, &framed.original, &place)
                    {
                        warnings.push(format!(
                            "the path already keeps {:.1} cm from the {}, which meets \"{}\"; the trajectory is unchanged",
                            100.0 * now,
                            referred.unwrap_or("object"),
                            asked.describe()
                        ));
                        acted = false;
                    } else {
                        match crate::amount::fit(&target, read, &framed.original, out, &place) {
                            Some(s) => {
                                size *= s;
                                amount = Some((asked, target, read));
                            }
                            None => warnings.push(format!(
                                "the {} engine's change does not move the path toward \"{}\", so that amount cannot be met; its own size of change is kept",
                                req.engine.name(),
                                asked.describe()
                            )),
                        }
                    }
                }
            }
        }
        let from_model = from_model.filter(|_| acted);
        let mut predicted = match &from_model {
            Some(out) => crate::amount::scale_change(&framed.original, out, size),
            None => framed.original.clone(),
        };
        if predicted.waypoints.iter().any(|w| !w.is_finite()) {
            bail!(
                "the {} engine produced non-finite waypoints; nothing was changed",
                req.engine.name()
            );
        }
        // What a robot can follow: blended in from the fixed ends and evenly spaced, then
        // inside the admissible region, then timed within the speed limits.
        let limits = req.scene.limits(&framed.original);
        let finish = |predicted: &Trajectory| {
            let adjusted = region.shape(&framed.original, predicted, req.scene.fixed);
            let (modified, timing) =
                execution::retime(&adjusted.trajectory, &framed.original, &limits);
            (adjusted, modified, timing)
        };
        let (mut adjusted, mut modified, mut timing_warnings) = finish(&predicted);
        // The constraints may hold an amount short (the change is smoothed in from the fixed
        // ends, kept off obstacles): the engine's change is rescaled until the final path
        // meets it, eight times at most.
        if let (Some((_, target, read)), Some(out)) = (&amount, &from_model) {
            let base = target.measure(*read, &framed.original, &framed.original, &place);
            let want = target.wanted() - base;
            for _ in 0..8 {
                let got = target.measure(*read, &framed.original, &modified, &place) - base;
                if (got - want).abs() <= 0.02 * want.abs() {
                    break;
                }
                // Past a limit the final path can turn the other way ("double the speed" where
                // the top speed and acceleration cap it): less of the change, then.
                let next = if got * want <= 0.0 {
                    0.5 * size
                } else {
                    (size * want / got).min(req.strength * crate::amount::MAX_SCALE)
                };
                if (next - size).abs() <= 1e-6 * size.abs() {
                    break;
                }
                size = next;
                predicted = crate::amount::scale_change(&framed.original, out, size);
                (adjusted, modified, timing_warnings) = finish(&predicted);
            }
        }
        // The final path is checked against the reading too: post-processing can turn a change
        // the platform cannot make into the opposite one (a ground robot's network output that
        // sinks toward the floor and moves in on the crate keeps its 3-D distance; flattened
        // onto the ground it is closer).
        // (An original the limits themselves slow down is not the edit's doing.)
        let read = effect.filter(|_| acted);
        if let Some(read) = read
            && moves_against(read, &framed.original, &modified, object)
        {
            let unchanged = finish(&framed.original);
            if !moves_against(read, &framed.original, &unchanged.1, object) {
                let referred = grounding.referred.map(|i| names[i].as_str());
                warnings.push(format!(
                    "after the constraints the path for \"{command}\" would move opposite to \"{}\"; the trajectory is unchanged: try the other engine",
                    read.describe_with(referred)
                ));
                predicted = framed.original.clone();
                (adjusted, modified, timing_warnings) = unchanged;
                acted = false;
            }
        }
        // What the final path achieves of the amount, after the constraints.
        let amount = amount.filter(|_| acted).map(|(asked, target, read)| {
            let achieved = target.measure(read, &framed.original, &modified, &place);
            let met = target.met(achieved);
            if !met {
                warnings.push(format!(
                    "\"{}\" asks for {}: the constraints (workspace, obstacles, the platform's limits) allow only that",
                    asked.describe(),
                    target.describe(achieved)
                ));
            }
            AmountOutcome {
                asked,
                target,
                achieved,
                met,
            }
        });
        if let Some(read) = read
            && crate::intent::speed_limited(read, &framed.original, object, &limits)
        {
            let near = grounding
                .referred
                .filter(|_| read.needs_object())
                .map(|i| format!(" near the {}", names[i]))
                .unwrap_or_default();
            warnings.push(match read {
                Effect::Faster | Effect::FasterNear => format!(
                    "the path already runs at or near the top speed{near} ({:.2} m/s), so it cannot go faster: raise speed_limits.max in the scene file",
                    limits.max_speed
                ),
                _ => format!(
                    "the path already runs at or near the slowest speed allowed{near} ({:.2} m/s), so it cannot go slower: lower speed_limits.min in the scene file",
                    limits.speed_floor
                ),
            });
        }
        // "slow down near the pharmacist", who stands beside the path: the engines take an
        // object at its centre, and a change near it fades out at the locality, so a large
        // object's centre far inside the locality can still leave too little to notice.
        if let (Some(read), Some(i), Some(gap)) = (read, grounding.referred, gap)
            && read.needs_object()
            && gap < req.locality
            && gap >= FADING_GAP * req.locality
            && crate::intent::judge(read, &framed.original, &modified, object)
                == crate::intent::Outcome::Unmoved
        {
            warnings.push(format!(
                "the change near the {} is too small to notice: its centre is {gap:.2} from the path and the change fades out at the locality {:.2} (both in the model frame): raise the locality",
                names[i], req.locality
            ));
        }
        // "closer to the shed" where the taught path already runs inside the shed's clearance:
        // post-processing lets it go no deeper, so say why nothing comes closer.
        if let (Some(Effect::Closer), Some(i)) = (read, grounding.referred)
            && framed
                .original
                .waypoints
                .iter()
                .any(|w| region.within_clearance(i, w.position))
        {
            warnings.push(format!(
                "the path already comes within the clearance of the {} ({:.1} cm), so it cannot come closer: lower clearance in the scene file",
                names[i],
                100.0 * req.scene.clearance
            ));
        }
        warnings.extend(adjusted.warnings.iter().cloned());
        if !adjusted.adjusted.is_empty() {
            warnings.push(format!(
                "{} waypoint(s) were held back by the constraints",
                adjusted.adjusted.len()
            ));
        }
        warnings.extend(timing_warnings);
        let feasibility = execution::feasibility(
            &modified,
            &limits,
            |p| region.clearance(p),
            req.scene.clearance,
        );
        let mut edit = Edit {
            command: typed.to_string(),
            command_read: command.to_string(),
            corrections: spelling
                .fixes
                .iter()
                .map(|(typed, read)| SpellingFix {
                    typed: typed.clone(),
                    read: read.clone(),
                })
                .collect(),
            locality: req.locality,
            engine: req.engine,
            object_names: names,
            grounding,
            original: framed.original,
            predicted,
            modified,
            adjusted: adjusted.adjusted,
            warnings,
            understanding,
            amount,
            limits,
            feasibility,
        };
        if req.object.is_none()
            && let (Some(i), Some(question)) = (edit.grounding.referred, edit.object_question())
        {
            let others: Vec<String> = question
                .iter()
                .filter(|(j, _)| *j != i)
                .map(|(j, s)| format!("the {} {s:.2}", edit.object_names[*j]))
                .collect();
            edit.warnings.push(format!(
                "the {} ({:.2}) and {} score alike: acting on the {}; name the object (or pass --object NAME) if another was meant",
                edit.object_names[i],
                edit.grounding.scores[i],
                others.join(", "),
                edit.object_names[i]
            ));
        }
        Ok(edit)
    }

    /// What the network reads for one command.
    fn model_input(
        &self,
        req: &EditRequest,
        command: &str,
        framed: &Framed,
        grounding: &Grounding,
    ) -> Result<ModelInput> {
        Ok(ModelInput {
            text: self.grounder.encoder.encode(command)?,
            locality: req.locality,
            grounding: grounding.probs.clone(),
            objects: framed.objects.clone(),
            waypoints: framed.input.waypoints.clone(),
        })
    }

    /// The engine's trajectory in the model frame, what it understood, and whether it acted
    /// (an engine that did not understand, or a command that needs an object grounding could
    /// not find, leaves the trajectory unchanged with a warning).
    fn run_engine(
        &self,
        req: &EditRequest,
        command: &str,
        framed: &Framed,
        names: &[String],
        grounding: &Grounding,
        warnings: &mut Vec<String>,
    ) -> Result<(Trajectory, Option<Understanding>, bool)> {
        let unchanged = framed.input.clone();
        match req.engine {
            Engine::Model => {
                let model = self
                    .model
                    .as_ref()
                    .context("no trained model is loaded (pass --model, or use --engine field)")?;
                let max_objects = model.card.config.max_objects;
                if framed.objects.len() > max_objects {
                    warnings.push(format!(
                        "the scene has {} objects; the model sees the {max_objects} most likely referents",
                        framed.objects.len(),
                    ));
                }
                let referred = grounding.referred.map(|i| names[i].as_str());
                // The shared lexicon reads the words first (negations, complaints, amounts);
                // the network is given the paper's template of that reading. Only a command the
                // lexicon cannot read goes to the network as typed, with its intent head's checks.
                if let Some(r) = crate::lexicon::read(command, referred.is_some()) {
                    let effect = r.sense.effect(referred.is_some());
                    if effect.needs_object() && referred.is_none() {
                        warnings.push(no_object_warning(command, effect, names, grounding));
                        return Ok((unchanged, None, false));
                    }
                    let predict = |name: Option<&str>| -> Result<(String, Trajectory)> {
                        let template = crate::lexicon::paper_template(r.sense, name, r.strength);
                        let input = self.model_input(req, &template, framed, grounding)?;
                        let out = Trajectory::new(model.predict(&[&input])?.remove(0));
                        Ok((
                            template,
                            confine_to(effect, &out, framed, grounding, req.locality),
                        ))
                    };
                    let (mut template, mut out) = predict(referred)?;
                    // The referent reaches the network through grounding; its name only shapes
                    // the sentence embedding, and a name it never met can turn the change
                    // around ("further away from the espresso machine" moved toward it). Such
                    // a path is not acted on (`edit`), so the network is asked once more under
                    // a name it was trained on.
                    let object = grounding.referred.map(|i| framed.objects[i]);
                    let against = |out: &Trajectory| {
                        crate::intent::judge(effect, &framed.input, out, object)
                            == crate::intent::Outcome::Opposite
                    };
                    let mut stand_in = false;
                    if referred.is_some_and(|n| !trained_name(n)) && against(&out) {
                        let (t, o) = predict(Some(STAND_IN_NAME))?;
                        if !against(&o) {
                            (template, out, stand_in) = (t, o, true);
                        }
                    }
                    let understanding = Understanding::Words {
                        effect,
                        cue: r.cue,
                        stated: r.stated,
                        template,
                        stand_in,
                    };
                    return Ok((out, Some(understanding), true));
                }
                if !crate::lexicon::has_change_word(command) {
                    warnings.push(unknown_words_warning(command));
                    return Ok((unchanged, None, false));
                }
                let input = self.model_input(req, command, framed, grounding)?;
                let understanding = model.read_intent(&input)?.map(Understanding::Model);
                if let Some(Understanding::Model(e)) = &understanding {
                    let (best, p) = e[0];
                    if p < MIN_INTENT_CONFIDENCE {
                        warnings.push(format!(
                            "the model is not sure what \"{command}\" asks ({} {:.0}%, or {} {:.0}%); the trajectory is unchanged: rephrase it, or try --engine field",
                            best.describe(),
                            100.0 * p,
                            e[1].0.describe(),
                            100.0 * e[1].1
                        ));
                        return Ok((unchanged, understanding, false));
                    }
                    if best.needs_object() && grounding.referred.is_none() {
                        warnings.push(no_object_warning(command, best, names, grounding));
                        return Ok((unchanged, understanding, false));
                    }
                }
                // Kinks the network puts in (a jump next to the fixed start was seen on the
                // kitchen scene) are the hand-over's to smooth, as for every engine.
                let mut out = Trajectory::new(model.predict(&[&input])?.remove(0));
                if let Some(Understanding::Model(e)) = &understanding {
                    out = confine_to(e[0].0, &out, framed, grounding, req.locality);
                }
                Ok((out, understanding, true))
            }
            Engine::Field => {
                match self
                    .field
                    .read(&self.grounder.encoder, command, names, grounding)?
                {
                    FieldRead::Read(r)
                        if r.similarity < 1.0 && !crate::lexicon::has_change_word(command) =>
                    {
                        warnings.push(unknown_words_warning(command));
                        Ok((unchanged, None, false))
                    }
                    FieldRead::Read(r) => {
                        // A reading by similarity to a template is a guess: the model's intent
                        // head, when there is one, reads the command too, and a confident
                        // opposite reading means neither is to be trusted. A phrase of the
                        // table is not second-guessed.
                        let model_reads = match &self.model {
                            Some(m) if r.similarity < 1.0 => m
                                .read_intent(&self.model_input(req, command, framed, grounding)?)?
                                .map(|e| e[0])
                                .filter(|(_, p)| *p >= MIN_INTENT_CONFIDENCE),
                            _ => None,
                        };
                        // A statement of what the robot does: the head reads what it says the
                        // robot does, the template (turned) what is asked.
                        let statement = crate::lexicon::states_what_it_does(command);
                        let model_reads =
                            model_reads.map(|(e, p)| (if statement { e.opposite() } else { e }, p));
                        if let Some((read, p)) =
                            model_reads.filter(|(e, _)| e.contradicts(r.effect))
                        {
                            warnings
                                .push(contradiction_warning(command, read, p, r.effect, &r.cue));
                            return Ok((unchanged, Some(Understanding::Field(r)), false));
                        }
                        let out =
                            self.field
                                .apply(&r, &framed.input, &framed.objects, req.locality);
                        Ok((out, Some(Understanding::Field(r)), true))
                    }
                    unread => {
                        let wants_object = crate::lexicon::read(command, true)
                            .filter(|r| r.sense.is_distance() && grounding.referred.is_none());
                        warnings.push(match (wants_object, unread) {
                            (Some(r), _) => no_object_warning(command, r.sense.effect(true), names, grounding),
                            (None, FieldRead::TwoWays(_)) if !crate::lexicon::has_change_word(command) => unknown_words_warning(command),
                            (None, FieldRead::TwoWays(t)) => format!(
                                "\"{command}\" reads two ways: it is as near \"{}\" ({:.2}) as \"{}\" ({:.2}), which ask the opposite change; the trajectory is unchanged: rephrase it",
                                t.nearest, t.nearest_similarity, t.opposite, t.opposite_similarity
                            ),
                            _ => format!(
                                "the field engine did not understand \"{command}\"; the trajectory is unchanged"
                            ),
                        });
                        Ok((unchanged, None, false))
                    }
                }
            }
        }
    }
}

/// A command the table cannot read and that has none of its words for a change.
fn unknown_words_warning(command: &str) -> String {
    format!(
        "\"{command}\" has no word latte reads as a change (of speed, of distance to an object, or of direction), so it is not guessed at; the trajectory is unchanged: rephrase it"
    )
}

/// Whether `path` moves the opposite way of `read`, as `latte eval --intent` judges it: the
/// network's output then is not acted on, nor a final path that does while the unchanged path,
/// through the same constraints, does not (an original the limits change is not the edit's
/// doing).
fn moves_against(
    read: Effect,
    original: &Trajectory,
    path: &Trajectory,
    object: Option<[f64; 3]>,
) -> bool {
    crate::intent::judge(read, original, path, object) == crate::intent::Outcome::Opposite
}

/// The network's output with only what `effect` changes kept (`confine::to_effect`).
fn confine_to(
    effect: Effect,
    out: &Trajectory,
    framed: &Framed,
    grounding: &Grounding,
    locality: f64,
) -> Trajectory {
    let object = grounding.referred.map(|i| framed.objects[i]);
    crate::confine::to_effect(effect, &framed.input, out, object, locality)
}

/// The user said which object the command means: grounding points at it alone.
fn bind(grounding: &mut Grounding, names: &[String], object: &str) -> Result<()> {
    let Some(i) = names.iter().position(|n| n == object) else {
        bail!(
            "object \"{object}\" is not in the scene (it has: {})",
            names.join(", ")
        );
    };
    grounding.referred = Some(i);
    grounding.probs = (0..names.len())
        .map(|j| if j == i { 1.0 } else { 0.0 })
        .collect();
    Ok(())
}

/// The model's intent head and the lexicon's words read opposite changes: acting on either
/// could move the robot the wrong way, so nothing is done and the user is asked to rephrase.
fn contradiction_warning(command: &str, model: Effect, p: f32, words: Effect, cue: &str) -> String {
    format!(
        "\"{command}\" reads two ways: the model's intent head reads \"{}\" ({:.0}% sure) but the words (\"{cue}\") read \"{}\"; the trajectory is unchanged: rephrase it",
        model.describe(),
        100.0 * p,
        words.describe()
    )
}

/// A command that asks for a change near an object, but grounding found none clearly: the
/// best candidates, so the user can say which one.
fn no_object_warning(command: &str, effect: Effect, names: &[String], g: &Grounding) -> String {
    let candidates: Vec<String> = g
        .ranked(3)
        .iter()
        .map(|(i, s)| format!("{} {:.2}", names[*i], s))
        .collect();
    format!(
        "\"{command}\" reads as \"{}\" but names no object of the scene clearly (best candidates: {}); the trajectory is unchanged: use the object's name",
        effect.describe(),
        if candidates.is_empty() {
            "none".to_string()
        } else {
            candidates.join(", ")
        }
    )
}

/// A model reads the embeddings of the encoder it was trained with; any other one is refused.
fn check_model_fits_encoder(model: &LoadedModel, encoder: &SentenceEncoder) -> Result<()> {
    let card = &model.card;
    if card.sentence_encoder != encoder.model_id() {
        bail!(
            "{}: the model card says it was trained on {} embeddings, but the sentence encoder is {}",
            model.source,
            card.sentence_encoder,
            encoder.model_id()
        );
    }
    if card.config.text_dim != encoder.dim() {
        bail!(
            "{}: the model card expects {}-d sentence embeddings, the encoder gives {}",
            model.source,
            card.config.text_dim,
            encoder.dim()
        );
    }
    Ok(())
}

pub(crate) fn check_locality(locality: f64) -> Result<()> {
    if !(0.0..=1.5).contains(&locality) || !locality.is_finite() {
        bail!("locality {locality} is outside [0, 1.5]; 0.3–0.9 is the trained range");
    }
    Ok(())
}

pub(crate) fn check_strength(strength: f64) -> Result<()> {
    let range = crate::layers::STRENGTH_RANGE;
    if !range.contains(&strength) || !strength.is_finite() {
        bail!(
            "strength {strength} is outside [{}, {}]",
            range.start(),
            range.end()
        );
    }
    Ok(())
}

/// Resamples the scene's trajectory to the model's waypoint count (with a warning when that
/// changes it) and maps trajectory and objects into the model frame.
fn frame_scene(scene: &Scene, warnings: &mut Vec<String>) -> Framed {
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
    let objects = scene
        .objects
        .iter()
        .map(|o| frame.point_to_model(o.position))
        .collect();
    Framed {
        original,
        frame,
        input,
        objects,
    }
}
