//! The interpretable engine (`--engine field`), in the spirit of ExTraCT: the command is matched
//! to the closest vocabulary template with the sentence encoder (so paraphrases work), the object
//! is grounded, the intensity read, and the generator's own vector-field relaxation is applied.
//! It reports what it understood, and says so when nothing matches well.

use anyhow::Result;
use serde::Serialize;

use crate::geometry::field::{DEFAULT_ITERATIONS, relax};
use crate::language::{Grounding, SentenceEncoder, sentence::cosine};
use crate::trajectory::Trajectory;
use crate::vocab::{CARTESIAN_WORDS, ChangeType, Field};

/// Best template similarity below which the engine says it did not understand.
pub const MIN_TEMPLATE_SIMILARITY: f32 = 0.35;

/// What the engine read from a command.
#[derive(Clone, Debug, Serialize)]
pub struct Reading {
    pub template: String,
    pub change_type: ChangeType,
    pub object: Option<usize>,
    pub object_name: Option<String>,
    pub strength: f64,
    pub similarity: f32,
    #[serde(skip)]
    pub field: Field,
}

impl Reading {
    pub fn describe(&self) -> String {
        let obj = self
            .object_name
            .as_deref()
            .map(|n| format!(" · object: {n}"))
            .unwrap_or_default();
        format!(
            "{} ({}) · strength {:.1}{obj} · match {:.2}",
            self.template,
            self.change_type.name(),
            self.strength,
            self.similarity
        )
    }
}

/// A template: its text (with "the object" standing for any object) and what it means, with
/// intensity 1 and the object to be filled in.
#[derive(Clone, Debug)]
struct Template {
    text: String,
    kind: TemplateKind,
}

#[derive(Clone, Copy, Debug)]
enum TemplateKind {
    Repel(f64),
    SpeedNear(f64),
    SpeedGlobal(f64),
    Cartesian([f64; 3]),
}

fn templates() -> Vec<Template> {
    let mut t = Vec::new();
    let mut add = |text: &str, kind| {
        t.push(Template {
            text: text.into(),
            kind,
        })
    };
    for v in ["stay", "pass", "walk", "drive"] {
        add(
            &format!("{v} closer to the object"),
            TemplateKind::Repel(-1.0),
        );
        add(
            &format!("{v} further away from the object"),
            TemplateKind::Repel(1.0),
        );
    }
    add(
        "keep a smaller distance from the object",
        TemplateKind::Repel(-1.0),
    );
    add(
        "keep a bigger distance from the object",
        TemplateKind::Repel(1.0),
    );
    for v in ["walk", "drive", "go"] {
        add(
            &format!("{v} faster when passing near the object"),
            TemplateKind::SpeedNear(1.0),
        );
        add(
            &format!("{v} slower when passing near the object"),
            TemplateKind::SpeedNear(-1.0),
        );
        add(&format!("{v} faster"), TemplateKind::SpeedGlobal(1.0));
        add(&format!("{v} slower"), TemplateKind::SpeedGlobal(-1.0));
    }
    add(
        "increase the speed in the proximity of the object",
        TemplateKind::SpeedNear(1.0),
    );
    add(
        "reduce the speed in the proximity of the object",
        TemplateKind::SpeedNear(-1.0),
    );
    add("increase the speed", TemplateKind::SpeedGlobal(1.0));
    add("reduce the speed", TemplateKind::SpeedGlobal(-1.0));
    for prefix in ["stay on the ", "go to the "] {
        for (word, dir) in CARTESIAN_WORDS {
            add(&format!("{prefix}{word}"), TemplateKind::Cartesian(dir));
        }
    }
    add("go down", TemplateKind::Cartesian([0.0, 0.0, -1.0]));
    add("go up", TemplateKind::Cartesian([0.0, 0.0, 1.0]));
    t
}

/// Intensity words: the vocabulary's and their everyday equivalents.
pub fn read_strength(command: &str) -> f64 {
    let c = format!(" {} ", command.to_lowercase());
    let weak = [
        " a bit ",
        " a little ",
        " slightly ",
        " somewhat ",
        " a tad ",
        " marginally ",
        " a touch ",
    ];
    let strong = [
        " much ",
        " a lot ",
        " very ",
        " way ",
        " far ",
        " significantly ",
        " considerably ",
        " really ",
        " extremely ",
        " lots ",
    ];
    if weak.iter().any(|w| c.contains(w)) {
        0.7
    } else if strong.iter().any(|w| c.contains(w)) {
        1.5
    } else {
        1.0
    }
}

/// Words whose meaning the sentence encoder blurs (antonyms embed close together): when a
/// command uses one, it decides the polarity of the matched template.
fn lexical_polarity(kind: TemplateKind, command: &str) -> Option<f64> {
    let c = format!(
        " {} ",
        command.to_lowercase().replace(['.', ',', '!', '?'], " ")
    );
    let has = |ws: &[&str]| {
        ws.iter()
            .any(|w| c.contains(&format!(" {w} ")) || c.contains(&format!(" {w}")))
    };
    match kind {
        TemplateKind::Repel(_) => {
            let near = has(&[
                "closer",
                "nearer",
                "near",
                "approach",
                "toward",
                "towards",
                "hug",
                "tighter",
                "tight",
                "brush",
                "close",
                "in tight",
                "smaller distance",
                "less distance",
                "shorter distance",
                "less room",
                "less space",
            ]);
            let far = has(&[
                "further",
                "farther",
                "away",
                "clear",
                "avoid",
                "berth",
                "bigger distance",
                "larger distance",
                "more distance",
                "greater distance",
                "your distance",
                "wide",
                "wider",
                "keep off",
                "back off",
                "more room",
                "more space",
            ]);
            match (near, far) {
                (true, false) => Some(-1.0),
                (false, true) => Some(1.0),
                _ => None,
            }
        }
        TemplateKind::SpeedNear(_) | TemplateKind::SpeedGlobal(_) => {
            let w = words(command);
            if w.iter().any(|x| x == "speed") && w.iter().any(|x| x == "up") {
                return Some(1.0);
            }
            let fast = has(&[
                "faster",
                "quicker",
                "quickly",
                "speed up",
                "hurry",
                "rush",
                "accelerate",
                "increase",
                "zip",
                "fast",
                "quick",
                "pick up",
                "sprint",
                "pace",
            ]);
            let slow = has(&[
                "slower",
                "slowly",
                "slow",
                "careful",
                "carefully",
                "gently",
                "decelerate",
                "reduce",
                "crawl",
                "ease off",
                "decrease",
                "calm",
                "lower",
                "easy",
                "gentle",
                "care",
                "creep",
                "tiptoe",
            ]);
            match (fast, slow) {
                (true, false) => Some(1.0),
                (false, true) => Some(-1.0),
                _ => None,
            }
        }
        TemplateKind::Cartesian(_) => None,
    }
}

/// Cartesian direction words, which the encoder also tends to blur.
fn lexical_direction(command: &str) -> Option<[f64; 3]> {
    let c = format!(
        " {} ",
        command.to_lowercase().replace(['.', ',', '!', '?'], " ")
    );
    let table: [(&[&str], [f64; 3]); 6] = [
        (&[" left ", " leftward", " port "], [-1.0, 0.0, 0.0]),
        (&[" right ", " rightward", " starboard "], [1.0, 0.0, 0.0]),
        (&[" front ", " forward", " ahead "], [0.0, 1.0, 0.0]),
        (
            &[" back ", " backward", " behind ", " rear "],
            [0.0, -1.0, 0.0],
        ),
        (
            &[
                " up ", " top ", " upper ", " higher ", " above ", " raise ", " upward", " lift ",
            ],
            [0.0, 0.0, 1.0],
        ),
        (
            &[
                " down ",
                " bottom ",
                " lower ",
                " below ",
                " downward",
                " descend ",
            ],
            [0.0, 0.0, -1.0],
        ),
    ];
    let hits: Vec<[f64; 3]> = table
        .iter()
        .filter(|(ws, _)| ws.iter().any(|w| c.contains(w)))
        .map(|(_, d)| *d)
        .collect();
    (hits.len() == 1).then(|| hits[0])
}

const SPEED_WORDS: &[&str] = &[
    "fast",
    "faster",
    "quick",
    "quicker",
    "quickly",
    "hurry",
    "rush",
    "sprint",
    "zip",
    "accelerate",
    "pace",
    "speed",
    "slow",
    "slower",
    "slowly",
    "careful",
    "carefully",
    "care",
    "gentle",
    "gently",
    "easy",
    "decelerate",
    "crawl",
    "creep",
    "tiptoe",
];
const DIRECTION_WORDS: &[&str] = &[
    "left",
    "leftward",
    "right",
    "rightward",
    "front",
    "forward",
    "ahead",
    "back",
    "backward",
    "behind",
    "up",
    "upward",
    "higher",
    "top",
    "upper",
    "above",
    "raise",
    "lift",
    "down",
    "downward",
    "lower",
    "bottom",
    "below",
    "descend",
    "drop",
];

#[derive(Clone, Copy, PartialEq, Debug)]
enum Kind {
    Dist,
    Speed,
    Cartesian,
}

fn words(command: &str) -> Vec<String> {
    command
        .to_lowercase()
        .split(|c: char| !c.is_alphanumeric())
        .filter(|w| !w.is_empty())
        .map(String::from)
        .collect()
}

/// The change type a command's own words announce, when they do: speed words win, then
/// direction words (for commands that name no object), then distance words.
fn lexical_kind(command: &str, refers: bool) -> Option<Kind> {
    let w = words(command);
    let any = |list: &[&str]| w.iter().any(|x| list.contains(&x.as_str()));
    if any(SPEED_WORDS) {
        Some(Kind::Speed)
    } else if any(DIRECTION_WORDS) && !refers {
        Some(Kind::Cartesian)
    } else if refers {
        Some(Kind::Dist)
    } else {
        None
    }
}

fn kind_of(t: TemplateKind) -> Kind {
    match t {
        TemplateKind::Repel(_) => Kind::Dist,
        TemplateKind::SpeedNear(_) | TemplateKind::SpeedGlobal(_) => Kind::Speed,
        TemplateKind::Cartesian(_) => Kind::Cartesian,
    }
}

pub struct FieldEngine {
    templates: Vec<Template>,
    embeddings: Vec<crate::language::Embedding>,
}

impl FieldEngine {
    pub fn new(encoder: &SentenceEncoder) -> Result<Self> {
        let templates = templates();
        let texts: Vec<&str> = templates.iter().map(|t| t.text.as_str()).collect();
        let embeddings = encoder.encode_batch(&texts)?;
        Ok(Self {
            templates,
            embeddings,
        })
    }

    /// Reads a command against the scene's objects; `None` when no template matches well.
    pub fn read(
        &self,
        encoder: &SentenceEncoder,
        command: &str,
        names: &[String],
        grounding: &Grounding,
    ) -> Result<Option<Reading>> {
        // The object's name is replaced by the templates' placeholder so the match is about
        // the request, not the object.
        let mut normalized = command.to_lowercase();
        if let Some(i) = grounding.referred {
            normalized = normalized.replace(&names[i].to_lowercase(), "object");
        }
        let e = encoder.encode(&normalized)?;
        let refers = grounding.referred.is_some() && normalized.contains("object");
        let kind = lexical_kind(command, refers);
        let mut best: Option<(usize, f32)> = None;
        for (i, (t, te)) in self.templates.iter().zip(&self.embeddings).enumerate() {
            let needs_object =
                matches!(t.kind, TemplateKind::Repel(_) | TemplateKind::SpeedNear(_));
            if (needs_object && !refers) || kind.is_some_and(|k| k != kind_of(t.kind)) {
                continue;
            }
            let s = cosine(&e, te);
            if best.is_none_or(|(_, b)| s > b) {
                best = Some((i, s));
            }
        }
        let Some((i, similarity)) = best else {
            return Ok(None);
        };
        if similarity < MIN_TEMPLATE_SIMILARITY {
            return Ok(None);
        }
        let t = &self.templates[i];
        let strength = read_strength(command);
        let mut kind = t.kind;
        if let Some(p) = lexical_polarity(kind, command) {
            kind = match kind {
                TemplateKind::Repel(_) => TemplateKind::Repel(p),
                TemplateKind::SpeedNear(_) => TemplateKind::SpeedNear(p),
                TemplateKind::SpeedGlobal(_) => TemplateKind::SpeedGlobal(p),
                k => k,
            };
        }
        if let (TemplateKind::Cartesian(_), Some(d)) = (kind, lexical_direction(command)) {
            kind = TemplateKind::Cartesian(d);
        }
        let object = grounding.referred;
        let (field, change_type) = match kind {
            TemplateKind::Repel(sign) => (
                Field::Repel {
                    object: object.unwrap(),
                    sign,
                    weight: strength,
                },
                ChangeType::Dist,
            ),
            TemplateKind::SpeedNear(sign) => (
                Field::Speed {
                    object,
                    sign,
                    weight: strength,
                },
                ChangeType::Speed,
            ),
            TemplateKind::SpeedGlobal(sign) => (
                Field::Speed {
                    object: None,
                    sign,
                    weight: strength,
                },
                ChangeType::Speed,
            ),
            TemplateKind::Cartesian(direction) => {
                (Field::Cartesian { direction }, ChangeType::Cartesian)
            }
        };
        let template = describe_template(kind, t);
        Ok(Some(Reading {
            template,
            change_type,
            object: field.object(),
            object_name: field.object().map(|o| names[o].clone()),
            strength: if change_type == ChangeType::Cartesian {
                1.0
            } else {
                strength
            },
            similarity,
            field,
        }))
    }

    /// Applies a reading in the model frame.
    pub fn apply(
        &self,
        reading: &Reading,
        input: &Trajectory,
        objects: &[[f64; 3]],
        locality: f64,
    ) -> Trajectory {
        relax(input, &reading.field, objects, locality, DEFAULT_ITERATIONS)
    }
}

fn describe_template(kind: TemplateKind, t: &Template) -> String {
    match kind {
        TemplateKind::Repel(s) => if s < 0.0 {
            "closer to the object"
        } else {
            "further away from the object"
        }
        .into(),
        TemplateKind::SpeedNear(s) => if s > 0.0 {
            "faster near the object"
        } else {
            "slower near the object"
        }
        .into(),
        TemplateKind::SpeedGlobal(s) => if s > 0.0 { "faster" } else { "slower" }.into(),
        TemplateKind::Cartesian(d) => {
            let word = CARTESIAN_WORDS
                .iter()
                .find(|(_, w)| *w == d)
                .map(|(w, _)| *w)
                .unwrap_or("down");
            if t.text.contains(word) {
                t.text.clone()
            } else {
                format!("go to the {word}")
            }
        }
    }
}
