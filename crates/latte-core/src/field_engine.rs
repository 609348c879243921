//! The interpretable engine (`--engine field`), in the spirit of ExTraCT: the command is read
//! with the lexicon (the generator's own phrase table: negations, complaints, intensity), or,
//! when none of its phrases occurs, matched to the nearest lexicon template with the sentence
//! encoder; the object is grounded and the generator's vector-field relaxation is applied. It
//! reports what it understood, and says so when nothing matches well.

use anyhow::Result;
use serde::Serialize;

use crate::geometry::field::{DEFAULT_ITERATIONS, relax};
use crate::intent::Effect;
use crate::language::{Grounding, SentenceEncoder, sentence::cosine};
use crate::lexicon::{self, Form, Sense};
use crate::trajectory::Trajectory;
use crate::vocab::{ChangeType, Field};

/// Best template similarity below which the engine says it did not understand.
pub const MIN_TEMPLATE_SIMILARITY: f32 = 0.35;
/// A template match no nearer than this to the best template of the opposite sense is no
/// reading: sentence embeddings put "increase the speed" and "reduce the speed" close
/// together, and a guess between them may move the path the wrong way.
pub const TEMPLATE_MARGIN: f32 = 0.05;

/// What the engine read from a command.
#[derive(Clone, Debug, Serialize)]
pub struct Reading {
    pub effect: Effect,
    pub change_type: ChangeType,
    pub object: Option<usize>,
    pub object_name: Option<String>,
    pub strength: f64,
    /// What decided: the lexicon phrase, or the lexicon template matched by similarity.
    pub cue: String,
    /// 1 for a lexicon phrase; the cosine of the matched template otherwise.
    pub similarity: f32,
    /// Whether the words state a problem and the reading is its fix (`LexicalReading::stated`).
    pub stated: bool,
    #[serde(skip)]
    pub field: Field,
}

impl Reading {
    pub fn describe(&self) -> String {
        let meaning = self.effect.describe();
        let meaning = match &self.object_name {
            Some(n) => meaning.replace("the object", &format!("the {n}")),
            None => meaning.to_string(),
        };
        let how = if self.similarity >= 1.0 {
            lexicon::how_read(&self.cue, self.stated)
        } else {
            format!("like \"{}\", match {:.2}", self.cue, self.similarity)
        };
        let strength = if self.change_type == ChangeType::Cartesian {
            String::new()
        } else {
            format!(" · strength {:.1}", self.strength)
        };
        format!("{meaning}{strength} ({how})")
    }
}

/// A sentence for each lexicon phrase but the words of attention, with "the object" for the
/// object; the encoder matches commands the table does not read to the nearest of them.
fn templates() -> Vec<(String, Sense)> {
    let mut out = Vec::new();
    let phrases = || lexicon::all_phrases().filter(|p| !lexicon::is_attention(p));
    for p in phrases().filter(|p| p.sense.is_distance()) {
        match p.form {
            Form::Relation { .. } => out.push((format!("stay {} the object", p.text), p.sense)),
            Form::Predicate => out.push((format!("{} the object", p.text), p.sense)),
            Form::Complaint => out.push((format!("you are {} the object", p.text), p.sense)),
        }
    }
    for p in phrases().filter(|p| !p.sense.is_distance()) {
        match p.form {
            Form::Relation { .. } => out.push((format!("go {}", p.text), p.sense)),
            Form::Predicate => out.push((p.text.to_string(), p.sense)),
            Form::Complaint => out.push((format!("you are going {}", p.text), p.sense)),
        }
    }
    out
}

/// The vector field of a sense, with the object (distance and local speed) and strength.
fn field_of(sense: Sense, object: Option<usize>, strength: f64) -> Option<Field> {
    Some(match sense {
        Sense::Toward | Sense::Away => Field::Repel {
            object: object?,
            sign: sense.sign(),
            weight: strength,
        },
        Sense::Slower | Sense::Faster => Field::Speed {
            object,
            sign: sense.sign(),
            weight: strength,
        },
        Sense::Direction(d) => Field::Cartesian {
            direction: d.vector(),
        },
    })
}

/// What the field engine made of a command.
#[derive(Clone, Debug)]
pub enum FieldRead {
    Read(Reading),
    /// The lexicon reads nothing and the nearest template is no nearer than
    /// [`TEMPLATE_MARGIN`] to one of the opposite change: no reading.
    TwoWays(TwoWays),
    /// Nothing matches well, or a distance change names no object.
    Unread,
}

/// The nearest template to a command the lexicon does not read.
enum Nearest {
    Template(Sense, String, f32),
    TwoWays(TwoWays),
    Nothing,
}

/// A command as near a template as one of the opposite change ("distance from the cup":
/// "reduce the distance to the object" and "keep your distance from the object", 0.74 both).
#[derive(Clone, Debug)]
pub struct TwoWays {
    pub nearest: String,
    pub nearest_similarity: f32,
    pub opposite: String,
    pub opposite_similarity: f32,
}

pub struct FieldEngine {
    templates: Vec<(String, Sense)>,
    embeddings: Vec<crate::language::Embedding>,
}

impl FieldEngine {
    pub fn new(encoder: &SentenceEncoder) -> Result<Self> {
        let templates = templates();
        let texts: Vec<&str> = templates.iter().map(|t| t.0.as_str()).collect();
        let embeddings = encoder.encode_batch(&texts)?;
        Ok(Self {
            templates,
            embeddings,
        })
    }

    /// Reads a command against the scene's objects: with the lexicon when one of its phrases
    /// occurs, else by the nearest lexicon template (a negation before it flips it).
    pub fn read(
        &self,
        encoder: &SentenceEncoder,
        command: &str,
        names: &[String],
        grounding: &Grounding,
    ) -> Result<FieldRead> {
        let object = grounding.referred;
        let (sense, strength, cue, similarity, stated) =
            match lexicon::read(command, object.is_some()) {
                Some(r) => (r.sense, r.strength, r.cue.to_string(), 1.0, r.stated),
                None => match self.nearest(encoder, command, names, object)? {
                    Nearest::Template(sense, cue, similarity) => {
                        (sense, lexicon::strength(command), cue, similarity, false)
                    }
                    Nearest::TwoWays(t) => return Ok(FieldRead::TwoWays(t)),
                    Nearest::Nothing => return Ok(FieldRead::Unread),
                },
            };
        let near = object.filter(|_| !matches!(sense, Sense::Direction(_)));
        let Some(field) = field_of(sense, near, strength) else {
            return Ok(FieldRead::Unread);
        };
        Ok(FieldRead::Read(Reading {
            effect: sense.effect(field.object().is_some()),
            change_type: field.change_type(),
            object: field.object(),
            object_name: field.object().map(|o| names[o].clone()),
            strength: if field.change_type() == ChangeType::Cartesian {
                1.0
            } else {
                strength
            },
            cue,
            similarity,
            stated,
            field,
        }))
    }

    /// The template nearest the command (the object's name replaced by the templates'
    /// placeholder, so the match is about the request), flipped by a negation; two ways when
    /// it is no nearer than [`TEMPLATE_MARGIN`] to a template of the opposite sense.
    fn nearest(
        &self,
        encoder: &SentenceEncoder,
        command: &str,
        names: &[String],
        object: Option<usize>,
    ) -> Result<Nearest> {
        let mut normalized = command.to_lowercase();
        if let Some(i) = object {
            normalized = normalized.replace(&names[i].to_lowercase(), "object");
        }
        let e = encoder.encode(&normalized)?;
        let scored: Vec<(&(String, Sense), f32)> = self
            .templates
            .iter()
            .zip(&self.embeddings)
            .filter(|((_, sense), _)| object.is_some() || !sense.is_distance())
            .map(|(t, te)| (t, cosine(&e, te)))
            .collect();
        let best_of = |keep: &dyn Fn(Sense) -> bool| {
            scored
                .iter()
                .copied()
                .filter(|((_, s), _)| keep(*s))
                .max_by(|a, b| a.1.total_cmp(&b.1))
        };
        let Some(((text, sense), similarity)) = best_of(&|_| true) else {
            return Ok(Nearest::Nothing);
        };
        if similarity < MIN_TEMPLATE_SIMILARITY {
            return Ok(Nearest::Nothing);
        }
        if let Some(((opposite, _), y)) = best_of(&|s| s == sense.opposite())
            && similarity - y < TEMPLATE_MARGIN
        {
            return Ok(Nearest::TwoWays(TwoWays {
                nearest: text.clone(),
                nearest_similarity: similarity,
                opposite: opposite.clone(),
                opposite_similarity: y,
            }));
        }
        // "this thing loops way round the cup" is nearest "the long way round the object":
        // a statement of what the robot does wants the other way, as a negation does.
        let sense = if lexicon::negated(command) != lexicon::states_what_it_does(command) {
            sense.opposite()
        } else {
            *sense
        };
        Ok(Nearest::Template(sense, text.clone(), similarity))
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
