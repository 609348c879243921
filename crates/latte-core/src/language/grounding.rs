//! Which object a command refers to: CLIP text–image similarity when CLIP weights and object
//! images are there, otherwise the sentence encoder's similarity between the command and each
//! object's name. Raw cosines are kept for display; the model gets a masked softmax.

use std::sync::Arc;

use anyhow::Result;
use serde::Serialize;

use super::clip::Clip;
use super::sentence::{SentenceEncoder, cosine};
use super::thesaurus::{Relation, SPECIFIC_DEPTH, Thesaurus};

/// Softmax temperature over name similarities (calibrated on generated data; see the README).
pub const TEXT_TEMPERATURE: f32 = 0.05;
/// Below this best similarity the command is taken to name no object.
pub const TEXT_MIN_SCORE: f32 = 0.35;
/// The least score of the object of a speed change the command puts nowhere ("take the
/// milking slower"), with WordNet: a synonym or a kind word ("the jug" for the bottle) and
/// more, not a likeness ("the milking" and "milk churn" score 0.63, "the loading" and "loader"
/// 0.75).
pub const UNPLACED_SPEED_MIN_SCORE: f32 = 0.85;
/// A noun phrase counts as naming an object's kind ("the technician" for a person) only this
/// close to one of the kind's words (see `describe::category_words`).
pub const KIND_MIN_SIMILARITY: f32 = 0.6;
/// The score of the object clearly the nearest kind of thing to a phrase in WordNet (see
/// `Grounder::thesaurus_scores`): over a loose embedding match, under a synonym or a near kind.
pub const NEAREST_KIND_SCORE: f32 = 0.7;
/// The score of the one object of a scene that is of the kind a phrase names ("the appliance"
/// for the freezer, see `thesaurus::Relation::names_its_kind`): over a near kind, under a
/// synonym.
pub const KIND_SCORE: f32 = 0.9;
/// How much nearer (in Wu–Palmer similarity) than every other object that object must be.
pub const NEAREST_KIND_MARGIN: f32 = 0.1;
/// Two objects whose scores are closer than this are too close to call: the user is asked.
pub const AMBIGUITY_MARGIN: f32 = 0.05;
/// WordNet evidence through a common ancestor only ("cash register" and "fruit crate" are both
/// boxes) counts for nothing when another object's embedding match is this much better (and
/// over the floor): "the cash register" is the checkout counter's, not the crate's.
pub const ANCESTOR_OUTWEIGHED_BY: f32 = 0.1;

#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum GroundingMode {
    Text,
    Image,
}

#[derive(Clone, Debug, Serialize)]
pub struct Grounding {
    pub mode: GroundingMode,
    /// Raw cosine similarity per object.
    pub scores: Vec<f32>,
    /// Softmax of scores / temperature over the real objects.
    pub probs: Vec<f32>,
    /// The object the command names, or `None` when the evidence is weak.
    pub referred: Option<usize>,
}

impl Grounding {
    /// The `n` best-scoring objects (index, raw score), best first.
    pub fn ranked(&self, n: usize) -> Vec<(usize, f32)> {
        let mut ranked: Vec<(usize, f32)> = self.scores.iter().copied().enumerate().collect();
        ranked.sort_by(|a, b| b.1.total_cmp(&a.1));
        ranked.truncate(n);
        ranked
    }
}

pub fn softmax(scores: &[f32], temperature: f32) -> Vec<f32> {
    if scores.is_empty() {
        return vec![];
    }
    let m = scores.iter().copied().fold(f32::NEG_INFINITY, f32::max);
    let e: Vec<f32> = scores
        .iter()
        .map(|s| ((s - m) / temperature).exp())
        .collect();
    let z: f32 = e.iter().sum();
    e.iter().map(|v| v / z).collect()
}

/// The score of the object a size phrase picks: above any similarity short of the name.
const SIZE_WORD_SCORE: f32 = 0.9;
/// The score of the object a place phrase picks ("the box on the left"), as a name said word
/// for word; the other objects its noun fits get at most [`PLACE_RIVAL_SCORE`].
const PLACE_WORD_SCORE: f32 = 1.0;
const PLACE_RIVAL_SCORE: f32 = 0.8;

/// Words that end a noun phrase after its determiner.
const PHRASE_ENDS: &[&str] = &[
    "please", "thanks", "thank", "if", "for", "from", "this", "that", "next", "now", "okay", "ok",
    "a", "much", "more", "when", "while", "and", "so", "then", "too", "as", "but", "or", "at",
    "with", "to", "on", "in", "by", "of", "is", "are", "again", "some", "any", "enough", "plenty",
    "lots", "extra", "no",
];

/// Words between a noun and a colour said after it ("the box in red", "the man wearing
/// orange", "the one that's painted blue").
const COLOUR_LINKS: &[&str] = &[
    "in", "wearing", "dressed", "painted", "coloured", "colored", "that", "thats", "which", "is",
    "all", "a", "an", "mostly",
];

/// Words of a noun phrase that say nothing about which object ("the thing over there").
const GENERIC_WORDS: &[&str] = &[
    "thing", "one", "object", "item", "stuff", "there", "here", "over",
];

/// The noun phrases of a command: up to three words after each word of
/// [`crate::lexicon::NOUN_PHRASE_OPENERS`] ("the", "that", "our", …) or of
/// [`crate::lexicon::INDEFINITE_OPENERS`] ("a", "any", …) unless they say a degree ("a bit"),
/// ending at punctuation or a word of `PHRASE_ENDS` ("keep away from the red box please" →
/// "red box"); and, with WordNet (`thesaurus`), a phrase with no determiner after a word of
/// place or distance that names a thing ("slow down around cattle" → "cattle").
pub fn reference_phrases(command: &str, thesaurus: Option<&Thesaurus>) -> Vec<String> {
    let lower = command.to_lowercase();
    let mut out = Vec::new();
    for clause in lower.split([',', '.', '!', '?', ';']) {
        let w = crate::lexicon::words(clause);
        let possessives = possessives(clause);
        // "The cot has a sleeping baby in it": the clause is about the cot; "like a tortoise":
        // a likeness. Neither "a" names an object.
        let about_a_thing = crate::lexicon::opens_with_a_thing(&w);
        if let Some(thesaurus) = thesaurus.filter(|_| !about_a_thing) {
            for bare in crate::lexicon::bare_phrases(clause) {
                let generic = crate::lexicon::words(&bare.phrase)
                    .iter()
                    .all(|w| GENERIC_WORDS.contains(&w.as_str()));
                if let Some(thing) = bare_thing(thesaurus, &bare).filter(|_| !generic) {
                    out.push(thing);
                }
            }
        }
        for (i, word) in w.iter().enumerate() {
            let indefinite = crate::lexicon::INDEFINITE_OPENERS.contains(&word.as_str());
            if !indefinite && !crate::lexicon::NOUN_PHRASE_OPENERS.contains(&word.as_str()) {
                continue;
            }
            let likeness = i > 0 && crate::lexicon::LIKENESS_WORDS.contains(&w[i - 1].as_str());
            let pace = crate::lexicon::introduces_a_pace(&w, i);
            if indefinite && (about_a_thing || likeness || pace) {
                continue;
            }
            // "a stroll near the chiller": a new phrase ends at a word of place.
            let phrase: Vec<&str> = w[i + 1..]
                .iter()
                .take_while(|x| {
                    !PHRASE_ENDS.contains(&x.as_str())
                        && x.as_str() != "the"
                        && !(indefinite && crate::lexicon::is_place_word(x))
                })
                .take(3)
                .map(String::as_str)
                .collect();
            // "the speed", "the gap", "the front": what the command changes, not an object;
            // "a bit", "a slower pace": how much.
            let quantity = phrase.len() == 1 && crate::lexicon::is_quantity_or_side(phrase[0]);
            let degree = indefinite && crate::lexicon::says_a_degree(&phrase);
            if quantity || degree || phrase.is_empty() {
                continue;
            }
            // "At a crawl", "up to a jog": what WordNet knows first as an act is no thing there.
            let head = phrase[phrase.len() - 1];
            if indefinite
                && thesaurus.is_some_and(|t| {
                    t.has_noun(head) && !t.commonly_names_a_thing(&phrase.join(" "))
                })
            {
                continue;
            }
            // "the thing in yellow", "the man wearing orange", "the box that's painted red":
            // a colour said after the noun is the same as before it (and says more than the
            // noun alone, which fits every box).
            let after = &w[i + 1 + phrase.len()..];
            let said_after = after
                .iter()
                .take(4)
                .position(|x| super::describe::names_a_colour(x))
                .filter(|&k| {
                    k > 0
                        && after[..k]
                            .iter()
                            .all(|x| COLOUR_LINKS.contains(&x.as_str()))
                });
            let mut described = phrase.clone();
            if let Some(k) = said_after {
                described.insert(0, after[k].as_str());
            }
            // "the tan box", "the navy one": a colour the palette lacks, also by the palette's
            // name for it (before a noun only: "the tomato" is no colour).
            let last = described.len() - 1;
            let renamed: Vec<&str> = described
                .iter()
                .enumerate()
                .map(|(k, x)| match super::describe::palette_name(x) {
                    Some(name) if k < last => name,
                    _ => x,
                })
                .collect();
            // "the digger's bucket", "the pushchair's wheels": the owner is named too, and is
            // what the scene has; "the arm's swing", "the route's last bit" are the robot's.
            let owner = phrase[..phrase.len() - 1]
                .iter()
                .enumerate()
                .find_map(|(j, x)| {
                    let (_, base) = possessives.iter().find(|(said, _)| said.as_str() == *x)?;
                    Some(
                        phrase[..j]
                            .iter()
                            .copied()
                            .chain([base.as_str()])
                            .collect::<Vec<_>>(),
                    )
                })
                .filter(|owner| !owner.iter().any(|x| crate::lexicon::names_the_robot(x)));
            for variant in [Some(described), Some(renamed), owner]
                .into_iter()
                .flatten()
            {
                if variant.iter().all(|w| GENERIC_WORDS.contains(w)) {
                    continue;
                }
                let variant = variant.join(" ");
                if !out.contains(&variant) {
                    out.push(variant);
                }
            }
        }
    }
    out.sort();
    out.dedup();
    out
}

/// The possessive words of `clause` ("digger's"), each as `lexicon::words` spells it
/// ("diggers") and without its "'s" ("digger").
fn possessives(clause: &str) -> Vec<(String, String)> {
    static POSSESSIVE: std::sync::OnceLock<regex::Regex> = std::sync::OnceLock::new();
    let possessive = POSSESSIVE.get_or_init(|| {
        regex::Regex::new(r"([[:alnum:]]+)['’]s\b").expect("the possessive pattern is valid")
    });
    possessive
        .captures_iter(clause)
        .map(|c| (format!("{}s", c[1].to_lowercase()), c[1].to_lowercase()))
        .collect()
}

/// The longest start of a bare noun phrase that names a thing in WordNet ("tyres" of "tyres
/// stacked", "pilots" of "pilots walking"; "crab pots" whole), by all its senses, or by its
/// commonest where the phrase is pointed at (see `lexicon::BarePhrase`). Words left off say
/// what the thing does or where it is, and are no noun or a verb's form: "sharp turns" is no
/// "sharp", "workers' toilets" no "workers".
fn bare_thing(thesaurus: &Thesaurus, bare: &crate::lexicon::BarePhrase) -> Option<String> {
    let words = crate::lexicon::words(&bare.phrase);
    let names = |start: &str| match bare.pointed {
        true => thesaurus.commonly_names_a_thing(start),
        false => thesaurus.names_a_thing(start),
    };
    (1..=words.len())
        .rev()
        .take_while(|&n| {
            n == words.len() || {
                let left_off = words[n].as_str();
                !thesaurus.has_noun(left_off)
                    || crate::lexicon::is_ing_verb(left_off)
                    || left_off.ends_with("ed")
            }
        })
        .map(|n| words[..n].join(" "))
        .find(|start| names(start))
}

/// What WordNet says of each object (0 without evidence; see `Grounder::thesaurus_scores`).
struct WordNetScores {
    /// Evidence through a common ancestor only: relatives of a kind, the nearest kind.
    by_ancestor: Vec<f32>,
    /// Synonyms, kinds, definitions, the one object of a kind.
    rest: Vec<f32>,
}

pub struct Grounder {
    pub encoder: Arc<SentenceEncoder>,
    pub clip: Option<Arc<Clip>>,
    /// WordNet, for references no name or table covers (see `thesaurus`); `None` when it
    /// is not installed.
    pub thesaurus: Option<Arc<Thesaurus>>,
    pub temperature: f32,
    pub min_score: f32,
}

impl Grounder {
    pub fn new(encoder: Arc<SentenceEncoder>) -> Self {
        Self {
            encoder,
            clip: None,
            thesaurus: Thesaurus::shared(),
            temperature: TEXT_TEMPERATURE,
            min_score: TEXT_MIN_SCORE,
        }
    }

    /// Text mode: the command against each object name.
    pub fn ground_names(&self, command: &str, names: &[String]) -> Result<Grounding> {
        let phrases = reference_phrases(command, self.thesaurus.as_deref());
        let scores = self.text_scores(command, &phrases, names, &[], &[], &[])?;
        Ok(self.finish(GroundingMode::Text, scores, self.min_score))
    }

    /// Text mode on a scene: names, the colour and shape words of each object, and size words
    /// ("the tallest one"), which pick their object outright.
    pub fn ground_scene(&self, command: &str, scene: &crate::scene::Scene) -> Result<Grounding> {
        let names = scene.object_names();
        let phrases = reference_phrases(command, self.thesaurus.as_deref());
        let descriptions = super::describe::descriptions(scene);
        let kinds: Vec<Vec<&str>> = names
            .iter()
            .map(|n| super::describe::category_words(n).collect())
            .collect();
        let colours: Vec<&[&str]> = scene
            .objects
            .iter()
            .map(|o| o.color.map(super::describe::colour_names).unwrap_or(&[]))
            .collect();
        let mut scores =
            self.text_scores(command, &phrases, &names, &descriptions, &kinds, &colours)?;
        for phrase in &phrases {
            if let Some(i) = super::describe::size_referent(scene, phrase) {
                scores[i] = scores[i].max(SIZE_WORD_SCORE);
            }
        }
        // "the box on the left", "the nearest plant": a place among the objects of a kind picks
        // one of them; its noun alone ("box", a shape word of every box) says no more of the
        // picked one than of the others, which are held under it.
        // "the thing next to the suitcase", "the crate beside the van": what a thing stands by
        // picks it, and the thing it stands by, named word for word, is held under it.
        let placed = super::describe::relation_referent(scene, command)
            .or_else(|| super::describe::place_referent(scene, command));
        if let Some((picked, rivals)) = placed {
            scores[picked] = scores[picked].max(PLACE_WORD_SCORE);
            for r in rivals {
                scores[r] = scores[r].min(PLACE_RIVAL_SCORE);
            }
        }
        // A change of speed is near an object only where the command puts it there: "take the
        // milking slower" likens the milking to the milk churn, but asks for a slower run, not
        // a slower pass by the churn. Put nowhere, a speed change names an object by its name,
        // a synonym or a kind word, not by likeness alone — unless the command speaks of the
        // thing on its own ("the brew pot is hot, go gently"). Only WordNet scores synonyms and
        // kind words that high: without it a synonym has only its likeness, and the floor stays.
        // (Each check reads the command, so the next runs only when the one before holds.)
        // A word of heed before a thing points at it too ("careful with the carving blade,
        // slow down"), not before an act ("careful with the kneading").
        let unplaced_speed = self.thesaurus.as_ref().is_some_and(|thesaurus| {
            crate::lexicon::read(command, true).is_some_and(|r| r.sense.is_speed())
                && !crate::lexicon::places_the_change(command)
                && !crate::lexicon::bare_phrases(command)
                    .iter()
                    .any(|bare| bare.placed && bare_thing(thesaurus, bare).is_some())
                && !crate::lexicon::speaks_of_a_thing_there(command)
                && !crate::lexicon::heeded_phrases(command)
                    .iter()
                    .any(|phrase| thesaurus.names_a_thing(phrase))
        });
        let min_score = if unplaced_speed {
            self.min_score.max(UNPLACED_SPEED_MIN_SCORE)
        } else {
            self.min_score
        };
        Ok(self.finish(GroundingMode::Text, scores, min_score))
    }

    /// Text scores: an object the command names word for word scores 1; otherwise its score is
    /// the best similarity of the whole command with its name, or of one of the command's noun
    /// `phrases` ("the red box", "the worker") with its name or one of its `descriptions`
    /// (colour, shape and size words, see `describe`; objects beyond the slice have none), or
    /// what WordNet says of a phrase and the name (`thesaurus`), for an object of the phrase's
    /// colour if it names one (`colours`: each object's colour names); WordNet evidence through
    /// a common ancestor only counts unless another object's embedding match is clearly better
    /// ([`ANCESTOR_OUTWEIGHED_BY`]). A phrase said with its other names ("the lorry" as "truck",
    /// see `everyday`) counts through the names, and through WordNet's synonyms and kinds when
    /// WordNet has the other name whole: an other name has senses of its own ("stroller": also
    /// a person strolling), so its shape words and distant relatives would be the wrong thing's.
    fn text_scores(
        &self,
        command: &str,
        phrases: &[String],
        names: &[String],
        descriptions: &[Vec<String>],
        kinds: &[Vec<&str>],
        colours: &[&[&str]],
    ) -> Result<Vec<f32>> {
        let otherwise = super::everyday::said_otherwise(phrases, self.thesaurus.as_deref());
        let mut texts: Vec<&str> = vec![command];
        texts.extend(otherwise.iter().map(|s| s.as_str()));
        texts.extend(phrases.iter().map(|s| s.as_str()));
        texts.extend(names.iter().map(|s| s.as_str()));
        texts.extend(descriptions.iter().flatten().map(|s| s.as_str()));
        texts.extend(kinds.iter().flatten().copied());
        let embs = self.encoder.encode_batch(&texts)?;
        let (command_e, rest) = embs.split_first().expect("the command is encoded");
        let (otherwise_e, rest) = rest.split_at(otherwise.len());
        let (phrase_e, rest) = rest.split_at(phrases.len());
        let (name_e, rest) = rest.split_at(names.len());
        let (mut description_e, mut kind_e) =
            rest.split_at(descriptions.iter().map(Vec::len).sum());
        let said = crate::lexicon::padded_words(command);
        let related = self.thesaurus_scores(phrases, names, colours);
        // Other names WordNet has whole: read by a head noun ("cool box": a box), an other name
        // would count for every box of the scene.
        let known_otherwise: Vec<String> = otherwise
            .iter()
            .filter(|o| {
                let (_, noun) = super::describe::colours_and_noun(o);
                self.thesaurus.as_ref().is_some_and(|t| t.has_noun(&noun))
            })
            .cloned()
            .collect();
        let related_otherwise = self.thesaurus_scores(&known_otherwise, names, colours).rest;
        let mut embedded = Vec::with_capacity(names.len());
        for (i, name) in names.iter().enumerate() {
            let (own, next) = description_e.split_at(descriptions.get(i).map_or(0, Vec::len));
            description_e = next;
            let (own_kinds, next) = kind_e.split_at(kinds.get(i).map_or(0, Vec::len));
            kind_e = next;
            if crate::lexicon::mentions(&said, name) {
                embedded.push(1.0);
                continue;
            }
            let mut best = cosine(command_e, &name_e[i]);
            for o in otherwise_e {
                best = best.max(cosine(o, &name_e[i]));
            }
            for p in phrase_e {
                for d in std::iter::once(&name_e[i]).chain(own) {
                    best = best.max(cosine(p, d));
                }
                for k in own_kinds {
                    let c = cosine(p, k);
                    if c >= KIND_MIN_SIMILARITY {
                        best = best.max(c);
                    }
                }
            }
            embedded.push(best);
        }
        let scores = (0..names.len())
            .map(|i| {
                let outweighed = (0..names.len()).any(|j| {
                    j != i
                        && embedded[j] >= self.min_score
                        && embedded[j] >= embedded[i] + ANCESTOR_OUTWEIGHED_BY
                });
                let by_ancestor = if outweighed {
                    0.0
                } else {
                    related.by_ancestor[i]
                };
                embedded[i]
                    .max(related.rest[i])
                    .max(by_ancestor)
                    .max(related_otherwise[i])
            })
            .collect();
        Ok(scores)
    }

    /// What WordNet says each object's score is from the noun `phrases` (0 without evidence):
    /// a synonym, a near kind or a definition counts on its own (`Relation::scores`); failing
    /// that, the one object clearly the nearest kind of thing to a phrase in its commonest
    /// sense ("the kid" in a scene with one person; not "the con", a convict only in a rarer
    /// sense) gets [`NEAREST_KIND_SCORE`]. Relatives and the nearest kind are kept apart, as
    /// evidence through a common ancestor only. A phrase's colour words must be the object's
    /// (`colours`): "the green bin" is no evidence for a grey one.
    fn thesaurus_scores(
        &self,
        phrases: &[String],
        names: &[String],
        colours: &[&[&str]],
    ) -> WordNetScores {
        let mut out = WordNetScores {
            by_ancestor: vec![0.0; names.len()],
            rest: vec![0.0; names.len()],
        };
        let Some(thesaurus) = &self.thesaurus else {
            return out;
        };
        for phrase in phrases {
            let (colour, noun) = super::describe::colours_and_noun(phrase);
            let relations: Vec<Option<Relation>> = names
                .iter()
                .enumerate()
                .map(|(i, name)| {
                    let own = colours.get(i).copied().unwrap_or(&[]);
                    let same_colour = colour.iter().all(|c| own.contains(&c.as_str()));
                    same_colour
                        .then(|| thesaurus.relation(&noun, name))
                        .flatten()
                })
                .collect();
            for (i, r) in relations.iter().enumerate() {
                let Some((by_ancestor, rest)) = r.map(|r| r.scores()) else {
                    continue;
                };
                out.by_ancestor[i] = out.by_ancestor[i].max(by_ancestor.unwrap_or(0.0));
                out.rest[i] = out.rest[i].max(rest.unwrap_or(0.0));
            }
            // "the appliance" for the one appliance of the scene: a general word names an object
            // when that object alone is of its kind (two appliances leave it to other evidence).
            let of_kind: Vec<usize> = (0..names.len())
                .filter(|&i| relations[i].is_some_and(|r| r.names_its_kind))
                .collect();
            if let [only] = of_kind.as_slice() {
                out.rest[*only] = out.rest[*only].max(KIND_SCORE);
            }
            // The nearest kind through the phrase's commonest sense only.
            let commonest = |r: &Option<Relation>| r.and_then(|r| r.commonest);
            let similarity = |r: &Option<Relation>| commonest(r).map_or(0.0, |(s, _)| s);
            let mut order: Vec<usize> = (0..names.len()).collect();
            order.sort_by(|&a, &b| similarity(&relations[b]).total_cmp(&similarity(&relations[a])));
            if let [first, rest @ ..] = order.as_slice()
                && let Some((best, depth)) = commonest(&relations[*first])
                && depth >= SPECIFIC_DEPTH
                && rest
                    .first()
                    .is_none_or(|s| best - similarity(&relations[*s]) >= NEAREST_KIND_MARGIN)
            {
                out.by_ancestor[*first] = out.by_ancestor[*first].max(NEAREST_KIND_SCORE);
            }
        }
        out
    }

    /// Image mode: CLIP similarity of the command with each object's image (one image per
    /// object, preprocessed). Falls back to names when CLIP is not loaded.
    pub fn ground_images(
        &self,
        command: &str,
        images: &[candle_core::Tensor],
        names: &[String],
    ) -> Result<Grounding> {
        let Some(clip) = &self.clip else {
            return self.ground_names(command, names);
        };
        let scores = clip.similarity(&[command], images)?.remove(0);
        // CLIP cosines between a sentence and a picture sit in a narrow band; the threshold
        // for "names no object" is relative to the spread.
        let spread = scores.iter().copied().fold(f32::NEG_INFINITY, f32::max)
            - scores.iter().copied().fold(f32::INFINITY, f32::min);
        let g = self.finish(GroundingMode::Image, scores, f32::NEG_INFINITY);
        Ok(Grounding {
            referred: if spread > 0.02 { g.referred } else { None },
            ..g
        })
    }

    fn finish(&self, mode: GroundingMode, scores: Vec<f32>, min_score: f32) -> Grounding {
        let probs = softmax(&scores, self.temperature);
        let best = scores
            .iter()
            .enumerate()
            .max_by(|a, b| a.1.total_cmp(b.1))
            .filter(|(_, s)| **s >= min_score)
            .map(|(i, _)| i);
        Grounding {
            mode,
            scores,
            probs,
            referred: best,
        }
    }
}
