//! Did an edit move the trajectory the way its command asks? `latte eval --intent` scores an
//! engine on a file of `{"text", "effect"}` lines over scenes: each effect is judged on the
//! engine's output before post-processing and after, as moved as asked, moved the opposite way,
//! or not moved enough to tell.
//!
//! Thresholds: the distance to the object over the 8 waypoints of the original nearest it
//! changes by 2 %; speed over those waypoints (near an object) or over the whole path changes by
//! 3 %; a shift along x, y or z is 1 % of the path's largest extent. Left = −x, right = +x,
//! front = +y, back = −y, up = +z.

use std::collections::BTreeMap;
use std::path::Path;

use anyhow::{Context, Result, bail};
use serde::{Deserialize, Serialize};

use crate::pipeline::{EditRequest, Engine, Pipeline};
use crate::scene::Scene;
use crate::trajectory::{Trajectory, distance3};

#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Effect {
    Closer,
    Further,
    SlowerNear,
    FasterNear,
    Slower,
    Faster,
    Left,
    Right,
    Front,
    Back,
    Up,
    Down,
}

impl Effect {
    /// In the order of the model's intent head.
    pub const ALL: [Effect; 12] = [
        Effect::Closer,
        Effect::Further,
        Effect::SlowerNear,
        Effect::FasterNear,
        Effect::Slower,
        Effect::Faster,
        Effect::Left,
        Effect::Right,
        Effect::Front,
        Effect::Back,
        Effect::Up,
        Effect::Down,
    ];

    pub fn index(self) -> usize {
        Effect::ALL.iter().position(|e| *e == self).unwrap_or(0)
    }

    /// How the effect reads in a sentence.
    pub fn describe(self) -> &'static str {
        match self {
            Effect::Closer => "closer to the object",
            Effect::Further => "further from the object",
            Effect::SlowerNear => "slower near the object",
            Effect::FasterNear => "faster near the object",
            Effect::Slower => "slower everywhere",
            Effect::Faster => "faster everywhere",
            Effect::Left => "shift left",
            Effect::Right => "shift right",
            Effect::Front => "shift to the front",
            Effect::Back => "shift to the back",
            Effect::Up => "shift up",
            Effect::Down => "shift down",
        }
    }

    /// `describe`, naming `object` where the change is near one.
    pub fn describe_with(self, object: Option<&str>) -> String {
        match object.filter(|_| self.needs_object()) {
            Some(o) => self.describe().replace("the object", &format!("the {o}")),
            None => self.describe().to_string(),
        }
    }

    /// The change that undoes this one.
    pub fn opposite(self) -> Effect {
        match self {
            Effect::Closer => Effect::Further,
            Effect::Further => Effect::Closer,
            Effect::SlowerNear => Effect::FasterNear,
            Effect::FasterNear => Effect::SlowerNear,
            Effect::Slower => Effect::Faster,
            Effect::Faster => Effect::Slower,
            Effect::Left => Effect::Right,
            Effect::Right => Effect::Left,
            Effect::Front => Effect::Back,
            Effect::Back => Effect::Front,
            Effect::Up => Effect::Down,
            Effect::Down => Effect::Up,
        }
    }

    /// Whether `other` asks for the opposite of this change (near an object or everywhere:
    /// "slower near the cup" and "faster" contradict each other).
    pub fn contradicts(self, other: Effect) -> bool {
        let everywhere = |e: Effect| match e {
            Effect::SlowerNear => Effect::Slower,
            Effect::FasterNear => Effect::Faster,
            e => e,
        };
        everywhere(self.opposite()) == everywhere(other)
    }

    /// For a shift: the scene axis (0 x, 1 y, 2 z) and its sign (left = −x, front = +y, up = +z).
    pub fn axis(self) -> Option<(usize, f64)> {
        match self {
            Effect::Left => Some((0, -1.0)),
            Effect::Right => Some((0, 1.0)),
            Effect::Front => Some((1, 1.0)),
            Effect::Back => Some((1, -1.0)),
            Effect::Up => Some((2, 1.0)),
            Effect::Down => Some((2, -1.0)),
            _ => None,
        }
    }

    /// Whether the command names an object (`{obj}` in the text).
    pub fn needs_object(self) -> bool {
        matches!(
            self,
            Effect::Closer | Effect::Further | Effect::SlowerNear | Effect::FasterNear
        )
    }
}

/// One line of an intent file.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct IntentCase {
    pub text: String,
    pub effect: Effect,
}

/// Reads an intent file; errors name the file and line.
pub fn read_cases(path: &Path) -> Result<Vec<IntentCase>> {
    let text =
        std::fs::read_to_string(path).with_context(|| format!("cannot read {}", path.display()))?;
    let mut cases = Vec::new();
    for (i, line) in text.lines().enumerate() {
        if line.trim().is_empty() {
            continue;
        }
        let case: IntentCase = serde_json::from_str(line).with_context(|| {
            format!(
                "{}:{}: not an intent case (expected {{\"text\", \"effect\"}})",
                path.display(),
                i + 1
            )
        })?;
        // A direction may be said against an object ("pass to the left of the {obj}"); a
        // speed change everywhere names none (with one it is a change near it).
        let names_object = case.text.contains("{obj}");
        let may_name = case.effect.needs_object() || case.effect.axis().is_some();
        if case.effect.needs_object() != names_object && !(may_name && names_object) {
            bail!(
                "{}:{}: a {:?} command {} name an object with {{obj}}",
                path.display(),
                i + 1,
                case.effect,
                if case.effect.needs_object() {
                    "must"
                } else {
                    "must not"
                }
            );
        }
        cases.push(case);
    }
    if cases.is_empty() {
        bail!("{}: no intent cases", path.display());
    }
    Ok(cases)
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Outcome {
    AsAsked,
    Opposite,
    Unmoved,
}

const NEAREST_WAYPOINTS: usize = 8;
const DISTANCE_CHANGE: f64 = 0.02;
const SPEED_CHANGE: f64 = 0.03;
const SHIFT_SHARE: f64 = 0.01;

/// The effect a dataset sample's own deformation shows (what the intent head learns): of the
/// effects its change type allows, the one its output moved as asked. `None` when it moved too
/// little to tell.
pub fn effect_of(sample: &crate::dataset::Sample) -> Option<Effect> {
    use crate::vocab::ChangeType;
    let object = sample.referred_object();
    let candidates: &[Effect] = match (sample.change_type, object) {
        (ChangeType::Dist, Some(_)) => &[Effect::Closer, Effect::Further],
        (ChangeType::Dist, None) => return None,
        (ChangeType::Speed, Some(_)) => &[Effect::SlowerNear, Effect::FasterNear],
        (ChangeType::Speed, None) => &[Effect::Slower, Effect::Faster],
        (ChangeType::Cartesian, _) => &Effect::ALL[6..],
    };
    let original = Trajectory::new(sample.input_traj.clone());
    let output = Trajectory::new(sample.output_traj.clone());
    let position = object.map(|o| sample.obj_poses[o]);
    candidates
        .iter()
        .copied()
        .find(|&e| judge(e, &original, &output, position) == Outcome::AsAsked)
}

/// The `NEAREST_WAYPOINTS` waypoints of `original` nearest `p`: where a change near an object
/// is judged.
pub(crate) fn nearest_waypoints(original: &Trajectory, p: [f64; 3]) -> Vec<usize> {
    let mut idx: Vec<usize> = (0..original.len()).collect();
    idx.sort_by(|&a, &b| {
        distance3(original.waypoints[a].position, p)
            .total_cmp(&distance3(original.waypoints[b].position, p))
    });
    idx.truncate(NEAREST_WAYPOINTS);
    idx
}

/// Whether the platform's speed limits leave no room for the speed change `effect` asks: the
/// waypoints `judge` looks at already run so close to the top speed (or the speed floor) that
/// a change of `SPEED_CHANGE` would cross it.
pub fn speed_limited(
    effect: Effect,
    original: &Trajectory,
    object: Option<[f64; 3]>,
    limits: &crate::execution::Limits,
) -> bool {
    let idx = match (effect, object) {
        (Effect::SlowerNear | Effect::FasterNear, Some(p)) => nearest_waypoints(original, p),
        (Effect::Slower | Effect::Faster, _) => (0..original.len()).collect(),
        _ => return false,
    };
    let mean = idx
        .iter()
        .map(|&i| original.waypoints[i].speed)
        .sum::<f64>()
        / idx.len().max(1) as f64;
    match effect {
        Effect::Faster | Effect::FasterNear => mean * (1.0 + SPEED_CHANGE) > limits.max_speed,
        _ => mean * (1.0 - SPEED_CHANGE) < limits.speed_floor,
    }
}

/// How `output` moved relative to `original` for `effect` (`object` for the object effects).
pub fn judge(
    effect: Effect,
    original: &Trajectory,
    output: &Trajectory,
    object: Option<[f64; 3]>,
) -> Outcome {
    let sign = |change: f64, threshold: f64, wanted: f64| {
        if change * wanted >= threshold {
            Outcome::AsAsked
        } else if change * wanted <= -threshold {
            Outcome::Opposite
        } else {
            Outcome::Unmoved
        }
    };
    let mean = |t: &Trajectory, idx: &[usize], f: &dyn Fn(usize, &Trajectory) -> f64| {
        idx.iter().map(|&i| f(i, t)).sum::<f64>() / idx.len().max(1) as f64
    };
    let relative = |before: f64, after: f64| (after - before) / before.abs().max(1e-9);
    let all: Vec<usize> = (0..original.len()).collect();
    let speed = |i: usize, t: &Trajectory| t.waypoints[i].speed;
    match effect {
        Effect::Closer | Effect::Further | Effect::SlowerNear | Effect::FasterNear => {
            let Some(p) = object else {
                return Outcome::Unmoved;
            };
            let idx = nearest_waypoints(original, p);
            let dist = |i: usize, t: &Trajectory| distance3(t.waypoints[i].position, p);
            match effect {
                Effect::Closer | Effect::Further => sign(
                    relative(mean(original, &idx, &dist), mean(output, &idx, &dist)),
                    DISTANCE_CHANGE,
                    if effect == Effect::Further { 1.0 } else { -1.0 },
                ),
                _ => sign(
                    relative(mean(original, &idx, &speed), mean(output, &idx, &speed)),
                    SPEED_CHANGE,
                    if effect == Effect::FasterNear {
                        1.0
                    } else {
                        -1.0
                    },
                ),
            }
        }
        Effect::Slower | Effect::Faster => sign(
            relative(mean(original, &all, &speed), mean(output, &all, &speed)),
            SPEED_CHANGE,
            if effect == Effect::Faster { 1.0 } else { -1.0 },
        ),
        _ => {
            let (axis, wanted) = effect.axis().unwrap_or((2, -1.0));
            let extent = (0..3)
                .map(|c| {
                    let v = original.waypoints.iter().map(|w| w.position[c]);
                    v.clone().fold(f64::NEG_INFINITY, f64::max) - v.fold(f64::INFINITY, f64::min)
                })
                .fold(0.0, f64::max)
                .max(1e-9);
            let at = |i: usize, t: &Trajectory| t.waypoints[i].position[axis];
            let shift = mean(output, &all, &at) - mean(original, &all, &at);
            sign(shift / extent, SHIFT_SHARE, wanted)
        }
    }
}

/// Counts for one effect (or overall).
#[derive(Clone, Debug, Default, Serialize, PartialEq)]
pub struct IntentScore {
    pub runs: usize,
    /// Moved as asked, judged on the engine's output before post-processing.
    pub predicted_as_asked: usize,
    pub predicted_opposite: usize,
    /// The same, judged on the final trajectory.
    pub modified_as_asked: usize,
    pub modified_opposite: usize,
    /// Runs a platform cannot do (a vertical shift for a ground robot, a speed change past the
    /// scene's speed limits), among `runs`.
    pub impossible: usize,
    /// Moved as asked (before / after post-processing) among the possible runs.
    pub possible_predicted_as_asked: usize,
    pub possible_modified_as_asked: usize,
    /// Runs not moved as asked (after post-processing) whose command states an amount smaller
    /// than the judge's thresholds ("5 mm to the right") that the final path meets, read as
    /// the effect wanted.
    pub small_amount_met: usize,
}

impl IntentScore {
    fn add(&mut self, predicted: Outcome, modified: Outcome, possible: bool) {
        self.runs += 1;
        self.impossible += (!possible) as usize;
        self.possible_predicted_as_asked += (possible && predicted == Outcome::AsAsked) as usize;
        self.possible_modified_as_asked += (possible && modified == Outcome::AsAsked) as usize;
        self.predicted_as_asked += (predicted == Outcome::AsAsked) as usize;
        self.predicted_opposite += (predicted == Outcome::Opposite) as usize;
        self.modified_as_asked += (modified == Outcome::AsAsked) as usize;
        self.modified_opposite += (modified == Outcome::Opposite) as usize;
    }

    pub fn share(count: usize, runs: usize) -> f64 {
        100.0 * count as f64 / runs.max(1) as f64
    }
}

/// A command whose final trajectory did not move as asked, with what the engine read.
#[derive(Clone, Debug, Serialize)]
pub struct IntentMiss {
    pub scene: String,
    pub text: String,
    pub wanted: Effect,
    /// The change the engine read; `None` when it did not understand.
    pub understood: Option<Effect>,
    /// How the engine describes its reading (the phrase that decided, or its confidence).
    pub reading: Option<String>,
    pub predicted: Outcome,
    pub modified: Outcome,
    pub warnings: Vec<String>,
}

#[derive(Clone, Debug, Serialize)]
pub struct IntentReport {
    pub engine: Engine,
    pub scenes: Vec<String>,
    pub per_effect: BTreeMap<Effect, IntentScore>,
    pub overall: IntentScore,
    /// Empty unless asked for: a held-out set is scored without being read.
    pub misses: Vec<IntentMiss>,
}

/// The object whose surface comes nearest the scene's original path: what `{obj}` stands for.
pub fn nearest_object(scene: &Scene) -> Option<usize> {
    let path = scene.trajectory();
    (0..scene.objects.len()).min_by(|&a, &b| {
        let gap = |i: usize| {
            let o = &scene.objects[i];
            path.waypoints
                .iter()
                .map(|w| distance3(w.position, o.position) - o.shape.bounding_radius())
                .fold(f64::INFINITY, f64::min)
        };
        gap(a).total_cmp(&gap(b))
    })
}

/// Runs every case on every scene with `engine`. Object cases are skipped on scenes without
/// objects.
pub fn evaluate(
    pipeline: &Pipeline,
    scenes: &[(String, Scene)],
    cases: &[IntentCase],
    engine: Engine,
    progress: &dyn crate::Progress,
) -> Result<IntentReport> {
    let mut per_effect: BTreeMap<Effect, IntentScore> = BTreeMap::new();
    let mut overall = IntentScore::default();
    let mut misses = Vec::new();
    progress.begin(
        "intent cases",
        (scenes.len() * cases.len()) as u64,
        crate::Unit::Items,
    );
    for (name, scene) in scenes {
        let object = nearest_object(scene);
        for case in cases {
            progress.advance(1);
            let (text, position) = match (case.text.contains("{obj}"), object) {
                (true, Some(i)) => (
                    case.text.replace("{obj}", &scene.objects[i].name),
                    Some(scene.objects[i].position),
                ),
                (true, None) => continue,
                (false, _) => (case.text.clone(), None),
            };
            let edit = pipeline
                .edit(&EditRequest {
                    engine,
                    ..EditRequest::new(scene, &text)
                })
                .with_context(|| format!("{name}: {text:?}"))?;
            let vertical_on_ground = matches!(case.effect, Effect::Up | Effect::Down)
                && matches!(scene.platform, crate::scene::Platform::Ground { .. });
            let possible = !vertical_on_ground
                && !speed_limited(case.effect, &edit.original, position, &edit.limits);
            let predicted = judge(case.effect, &edit.original, &edit.predicted, position);
            let modified = judge(case.effect, &edit.original, &edit.modified, position);
            if modified != Outcome::AsAsked {
                misses.push(IntentMiss {
                    scene: name.clone(),
                    text: text.clone(),
                    wanted: case.effect,
                    understood: edit.understanding.as_ref().map(|u| u.effect()),
                    reading: edit.understood(),
                    predicted,
                    modified,
                    warnings: edit.warnings.clone(),
                });
            }
            let small_amount_met = modified != Outcome::AsAsked
                && edit.amount.as_ref().is_some_and(|a| a.met)
                && edit.understanding.as_ref().map(|u| u.effect()) == Some(case.effect);
            for score in [per_effect.entry(case.effect).or_default(), &mut overall] {
                score.add(predicted, modified, possible);
                score.small_amount_met += small_amount_met as usize;
            }
        }
    }
    progress.end();
    Ok(IntentReport {
        engine,
        scenes: scenes.iter().map(|(n, _)| n.clone()).collect(),
        per_effect,
        overall,
        misses,
    })
}

/// The report as a table: per effect and overall, the share moved as asked and the opposite
/// way, before and after post-processing.
pub fn format_table(r: &IntentReport) -> String {
    let mut s = format!(
        "engine {} on {}\n{:12} {:>5}  {:>16}  {:>16}\n",
        crate::Choice::name(r.engine),
        r.scenes.join(", "),
        "effect",
        "runs",
        "as asked (pre/post)",
        "opposite (pre/post)"
    );
    let row = |name: &str, c: &IntentScore| {
        format!(
            "{name:12} {:>5}  {:>7.1}% {:>7.1}%  {:>7.1}% {:>7.1}%\n",
            c.runs,
            IntentScore::share(c.predicted_as_asked, c.runs),
            IntentScore::share(c.modified_as_asked, c.runs),
            IntentScore::share(c.predicted_opposite, c.runs),
            IntentScore::share(c.modified_opposite, c.runs),
        )
    };
    for (effect, c) in &r.per_effect {
        let name = serde_json::to_value(effect)
            .ok()
            .and_then(|v| v.as_str().map(str::to_string))
            .unwrap_or_default();
        s += &row(&name, c);
    }
    s += &row("overall", &r.overall);
    let o = &r.overall;
    if o.impossible > 0 {
        let possible = o.runs - o.impossible;
        s += &format!(
            "{} runs ask what the platform cannot do (up or down on a ground robot, past a speed limit); without them, as asked {:.1}% / {:.1}% of {possible}\n",
            o.impossible,
            IntentScore::share(o.possible_predicted_as_asked, possible),
            IntentScore::share(o.possible_modified_as_asked, possible),
        );
    }
    if o.small_amount_met > 0 {
        s += &format!(
            "{} runs not counted as asked state an amount under the judge's thresholds (\"5 mm to the right\") that the final path meets\n",
            o.small_amount_met
        );
    }
    for m in &r.misses {
        let name = |e: Effect| e.describe_with(None);
        s += &format!(
            "miss: {:?} on {}: wanted {}, read {}; {:?} (pre {:?}){}\n",
            m.text,
            m.scene,
            name(m.wanted),
            m.reading.as_deref().unwrap_or("nothing"),
            m.modified,
            m.predicted,
            m.warnings
                .first()
                .map(|w| format!(" [{w}]"))
                .unwrap_or_default()
        );
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn opposite_changes_contradict_each_other_near_an_object_or_not() {
        assert!(Effect::Closer.contradicts(Effect::Further));
        assert!(Effect::SlowerNear.contradicts(Effect::Faster));
        assert!(Effect::Slower.contradicts(Effect::FasterNear));
        assert!(Effect::Up.contradicts(Effect::Down));
        assert!(!Effect::Slower.contradicts(Effect::SlowerNear));
        assert!(!Effect::Left.contradicts(Effect::Front));
        assert!(!Effect::Closer.contradicts(Effect::SlowerNear));
        for e in Effect::ALL {
            assert_eq!(e.opposite().opposite(), e);
            assert!(e.contradicts(e.opposite()) && !e.contradicts(e));
        }
    }

    fn line() -> Trajectory {
        Trajectory::from_rows((0..40).map(|i| [i as f64 * 0.025, 0.0, 0.2, 0.1]))
    }

    #[test]
    fn a_direction_may_name_an_object_a_speed_everywhere_may_not() {
        let dir = std::env::temp_dir().join(format!("latte-intent-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let file = |name: &str, line: &str| {
            let p = dir.join(name);
            std::fs::write(&p, format!("{line}\n")).unwrap();
            read_cases(&p)
        };
        assert!(
            file(
                "left.jsonl",
                r#"{"text": "pass left of the {obj}", "effect": "left"}"#
            )
            .is_ok()
        );
        assert!(file("up.jsonl", r#"{"text": "go up", "effect": "up"}"#).is_ok());
        let slower = file(
            "slower.jsonl",
            r#"{"text": "slower by the {obj}", "effect": "slower"}"#,
        );
        assert!(format!("{:#}", slower.unwrap_err()).contains("must not name an object"));
        let closer = file(
            "closer.jsonl",
            r#"{"text": "get closer", "effect": "closer"}"#,
        );
        assert!(format!("{:#}", closer.unwrap_err()).contains("must name an object"));
        std::fs::remove_dir_all(&dir).ok();
    }

    #[test]
    fn each_effect_is_judged_by_its_own_measure() {
        let o = line();
        let moved = |f: &dyn Fn(&mut crate::trajectory::Waypoint)| {
            let mut t = o.clone();
            t.waypoints.iter_mut().for_each(f);
            t
        };
        let object = Some([0.5, 0.2, 0.2]);
        let towards = moved(&|w| w.position[1] += 0.05);
        assert_eq!(
            judge(Effect::Closer, &o, &towards, object),
            Outcome::AsAsked
        );
        assert_eq!(
            judge(Effect::Further, &o, &towards, object),
            Outcome::Opposite
        );
        let slower = moved(&|w| w.speed *= 0.9);
        assert_eq!(judge(Effect::Slower, &o, &slower, None), Outcome::AsAsked);
        assert_eq!(
            judge(Effect::FasterNear, &o, &slower, object),
            Outcome::Opposite
        );
        let left = moved(&|w| w.position[0] -= 0.05);
        assert_eq!(judge(Effect::Left, &o, &left, None), Outcome::AsAsked);
        assert_eq!(judge(Effect::Right, &o, &left, None), Outcome::Opposite);
        assert_eq!(judge(Effect::Up, &o, &left, None), Outcome::Unmoved);
        let barely = moved(&|w| w.position[2] += 0.001); // 0.1 % of the 0.975 m extent
        assert_eq!(judge(Effect::Up, &o, &barely, None), Outcome::Unmoved);
    }

    #[test]
    fn the_held_out_file_reads_and_covers_every_effect() {
        let path =
            Path::new(env!("CARGO_MANIFEST_DIR")).join("../../assets/eval/intent-heldout.jsonl");
        let cases = read_cases(&path).unwrap();
        assert!(cases.len() >= 300);
        let effects: std::collections::BTreeSet<Effect> = cases.iter().map(|c| c.effect).collect();
        assert_eq!(effects.len(), 12);
    }
}

/// One line of an object-reference file: which object of `scene` the text means.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ReferenceCase {
    /// Relative to the folder `latte eval` runs in.
    pub scene: std::path::PathBuf,
    pub text: String,
    /// The object meant; `null` for a command that names none ("don't race through the job"),
    /// which is right only when nothing is grounded. Required: a line that forgets it is an
    /// error, not a command naming nothing.
    #[serde(deserialize_with = "Option::deserialize")]
    pub object: Option<String>,
    /// How the object is referred to: synonym, attribute, size, general, none…
    #[serde(default)]
    pub kind: String,
}

#[derive(Clone, Debug, Serialize)]
pub struct ReferenceMiss {
    pub scene: String,
    pub text: String,
    /// `None`: the command names no object.
    pub wanted: Option<String>,
    pub grounded: Option<String>,
}

#[derive(Clone, Debug, Serialize)]
pub struct GroundingReport {
    /// (correct, total) per kind of reference.
    pub by_kind: BTreeMap<String, (usize, usize)>,
    pub correct: usize,
    pub total: usize,
    pub misses: Vec<ReferenceMiss>,
    /// The WordNet directory grounding read, `None` without one: figures differ with it.
    pub dictionary: Option<std::path::PathBuf>,
}

/// Grounds every line on its scene, as `latte apply` does (names, colour, shape and size words).
pub fn evaluate_grounding(
    grounder: &crate::language::Grounder,
    path: &Path,
) -> Result<GroundingReport> {
    let text =
        std::fs::read_to_string(path).with_context(|| format!("cannot read {}", path.display()))?;
    let mut scenes: BTreeMap<std::path::PathBuf, Scene> = BTreeMap::new();
    let mut report = GroundingReport {
        by_kind: BTreeMap::new(),
        correct: 0,
        total: 0,
        misses: Vec::new(),
        dictionary: grounder.thesaurus.as_ref().map(|t| t.dir().to_path_buf()),
    };
    for (i, line) in text
        .lines()
        .enumerate()
        .filter(|(_, l)| !l.trim().is_empty())
    {
        let case: ReferenceCase = serde_json::from_str(line).with_context(|| {
            format!(
                "{}:{}: not a {{\"scene\", \"text\", \"object\"}} line",
                path.display(),
                i + 1
            )
        })?;
        if !scenes.contains_key(&case.scene) {
            let s = Scene::load(&case.scene)
                .with_context(|| format!("{}:{}: field \"scene\"", path.display(), i + 1))?;
            scenes.insert(case.scene.clone(), s.scene);
        }
        let scene = &scenes[&case.scene];
        if let Some(object) = &case.object
            && !scene.objects.iter().any(|o| &o.name == object)
        {
            bail!(
                "{}:{}: field \"object\": {} has no object named {:?} (null: the command names \
                 none)",
                path.display(),
                i + 1,
                case.scene.display(),
                object
            );
        }
        let g = grounder.ground_scene(&case.text, scene)?;
        let grounded = g.referred.map(|o| scene.objects[o].name.clone());
        let ok = grounded == case.object;
        let entry = report.by_kind.entry(case.kind.clone()).or_default();
        entry.1 += 1;
        report.total += 1;
        if ok {
            entry.0 += 1;
            report.correct += 1;
        } else {
            report.misses.push(ReferenceMiss {
                scene: case.scene.display().to_string(),
                text: case.text,
                wanted: case.object,
                grounded,
            });
        }
    }
    if report.total == 0 {
        bail!("{}: no object references in the file", path.display());
    }
    Ok(report)
}

pub fn format_grounding(r: &GroundingReport) -> String {
    let mut out = String::from("kind        correct\n");
    for (kind, (c, n)) in &r.by_kind {
        out += &format!(
            "{kind:10} {c:>4}/{n:<4} {:5.1}%\n",
            IntentScore::share(*c, *n)
        );
    }
    out += &format!(
        "overall    {:>4}/{:<4} {:5.1}%\n",
        r.correct,
        r.total,
        IntentScore::share(r.correct, r.total)
    );
    out += &match &r.dictionary {
        Some(dir) => format!("dictionary: WordNet in {}\n", dir.display()),
        None => "dictionary: none (WordNet not found, or LATTE_WORDNET=off)\n".to_string(),
    };
    let missed = r.total - r.correct;
    if r.misses.is_empty() && missed > 0 {
        out += &format!("({missed} missed; --show-misses lists them)\n");
    }
    for m in &r.misses {
        out += &format!(
            "miss: {:?} on {} → {} (wanted {})\n",
            m.text,
            m.scene,
            m.grounded.as_deref().unwrap_or("nothing"),
            m.wanted.as_deref().unwrap_or("nothing")
        );
    }
    out
}
