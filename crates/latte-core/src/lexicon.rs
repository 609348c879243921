//! One table of the words people use to ask a robot for each change. The free-language
//! generator (`latte dataset generate --language free`) writes commands from it and the field
//! engine reads commands with it, so the two always agree on what a word means.
//!
//! Every phrase has a [`Sense`] and a [`Form`] (where it sits in a sentence). Negations flip a
//! plain phrase ("don't go close to the cup" means further); complaints state the problem
//! instead of the fix ("it is too close to the cup" means further) and are not flipped again
//! ("don't go too fast" still means slower).
//!
//! The phrase families of the held-out intent set (`assets/eval/intent-heldout.jsonl`) are kept
//! out of this table on purpose ([`HELDOUT_PHRASES`]), so that set measures generalisation.

use rand::Rng;
use rand::seq::IndexedRandom;

use crate::intent::Effect;
use crate::vocab::{Field, Label};

/// A cartesian direction of the model frame (x right, y front, z up).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Dir {
    Left,
    Right,
    Front,
    Back,
    Up,
    Down,
}

impl Dir {
    pub const ALL: [Dir; 6] = [
        Dir::Left,
        Dir::Right,
        Dir::Front,
        Dir::Back,
        Dir::Up,
        Dir::Down,
    ];

    pub fn vector(self) -> [f64; 3] {
        match self {
            Dir::Left => [-1.0, 0.0, 0.0],
            Dir::Right => [1.0, 0.0, 0.0],
            Dir::Front => [0.0, 1.0, 0.0],
            Dir::Back => [0.0, -1.0, 0.0],
            Dir::Up => [0.0, 0.0, 1.0],
            Dir::Down => [0.0, 0.0, -1.0],
        }
    }

    pub fn from_vector(v: [f64; 3]) -> Option<Dir> {
        Dir::ALL.into_iter().find(|d| d.vector() == v)
    }

    pub fn opposite(self) -> Dir {
        match self {
            Dir::Left => Dir::Right,
            Dir::Right => Dir::Left,
            Dir::Front => Dir::Back,
            Dir::Back => Dir::Front,
            Dir::Up => Dir::Down,
            Dir::Down => Dir::Up,
        }
    }
}

/// What a phrase asks for.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Sense {
    /// Closer to the object.
    Toward,
    /// Further from the object.
    Away,
    Slower,
    Faster,
    Direction(Dir),
}

impl Sense {
    pub fn opposite(self) -> Sense {
        match self {
            Sense::Toward => Sense::Away,
            Sense::Away => Sense::Toward,
            Sense::Slower => Sense::Faster,
            Sense::Faster => Sense::Slower,
            Sense::Direction(d) => Sense::Direction(d.opposite()),
        }
    }

    pub fn is_speed(self) -> bool {
        matches!(self, Sense::Slower | Sense::Faster)
    }

    pub fn is_distance(self) -> bool {
        matches!(self, Sense::Toward | Sense::Away)
    }

    /// The effect of this sense, near an object or not.
    pub fn effect(self, near_object: bool) -> Effect {
        match (self, near_object) {
            (Sense::Toward, _) => Effect::Closer,
            (Sense::Away, _) => Effect::Further,
            (Sense::Slower, true) => Effect::SlowerNear,
            (Sense::Faster, true) => Effect::FasterNear,
            (Sense::Slower, false) => Effect::Slower,
            (Sense::Faster, false) => Effect::Faster,
            (Sense::Direction(Dir::Left), _) => Effect::Left,
            (Sense::Direction(Dir::Right), _) => Effect::Right,
            (Sense::Direction(Dir::Front), _) => Effect::Front,
            (Sense::Direction(Dir::Back), _) => Effect::Back,
            (Sense::Direction(Dir::Up), _) => Effect::Up,
            (Sense::Direction(Dir::Down), _) => Effect::Down,
        }
    }

    /// The sign of the vocabulary's fields: +1 further / faster, −1 closer / slower.
    pub fn sign(self) -> f64 {
        match self {
            Sense::Away | Sense::Faster => 1.0,
            Sense::Toward | Sense::Slower => -1.0,
            Sense::Direction(_) => 1.0,
        }
    }
}

/// Where a phrase sits in a command.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Form {
    /// After a motion verb, before "the {object}" (distance) or on its own: "closer to",
    /// "slower", "to the left". `graded` phrases take an intensity word before them.
    Relation { graded: bool },
    /// A whole verb phrase: "approach", "slow down", "raise the path".
    Predicate,
    /// The problem, after a subject: "too close to", "too fast", "too low".
    Complaint,
}

pub struct Phrase {
    pub text: &'static str,
    pub sense: Sense,
    pub form: Form,
}

const fn rel(text: &'static str, sense: Sense, graded: bool) -> Phrase {
    Phrase {
        text,
        sense,
        form: Form::Relation { graded },
    }
}

const fn pred(text: &'static str, sense: Sense) -> Phrase {
    Phrase {
        text,
        sense,
        form: Form::Predicate,
    }
}

const fn complaint(text: &'static str, sense: Sense) -> Phrase {
    Phrase {
        text,
        sense,
        form: Form::Complaint,
    }
}

use Sense::{Away, Faster, Slower, Toward};
const LEFT: Sense = Sense::Direction(Dir::Left);
const RIGHT: Sense = Sense::Direction(Dir::Right);
const FRONT: Sense = Sense::Direction(Dir::Front);
const BACK: Sense = Sense::Direction(Dir::Back);
const UP: Sense = Sense::Direction(Dir::Up);
const DOWN: Sense = Sense::Direction(Dir::Down);

/// Distance phrases; relations and predicates are followed by "the {object}".
pub const DISTANCE: &[Phrase] = &[
    rel("closer to", Toward, true),
    rel("nearer to", Toward, true),
    rel("nearer", Toward, true),
    rel("close to", Toward, false),
    rel("near", Toward, false),
    rel("right next to", Toward, false),
    rel("up close to", Toward, false),
    rel("tight to", Toward, false),
    rel("in toward", Toward, false),
    rel("toward", Toward, false),
    rel("towards", Toward, false),
    pred("approach", Toward),
    pred("hug", Toward),
    pred("stick close to", Toward),
    pred("reduce the distance to", Toward),
    pred("shrink the gap to", Toward),
    pred("keep a smaller distance from", Toward),
    pred("brush past", Toward),
    pred("skim past", Toward),
    complaint("too far from", Toward),
    complaint("too far away from", Toward),
    complaint("too distant from", Toward),
    complaint("so far from", Toward),
    rel("further away from", Away, true),
    rel("farther away from", Away, true),
    rel("further from", Away, true),
    rel("farther from", Away, true),
    rel("away from", Away, false),
    rel("well away from", Away, false),
    rel("far from", Away, false),
    rel("clear of", Away, false),
    rel("at a distance from", Away, false),
    rel("a safe distance from", Away, false),
    pred("avoid", Away),
    pred("keep off", Away),
    pred("keep your distance from", Away),
    pred("keep a bigger distance from", Away),
    pred("increase the distance to", Away),
    pred("leave more room around", Away),
    pred("give more space to", Away),
    pred("go around", Away),
    pred("detour around", Away),
    pred("stay out of the way of", Away),
    complaint("too close to", Away),
    complaint("too near", Away),
    complaint("too near to", Away),
    complaint("so close to", Away),
];

/// Speed phrases.
pub const SPEED: &[Phrase] = &[
    rel("slower", Slower, true),
    rel("more slowly", Slower, true),
    rel("more carefully", Slower, true),
    rel("at a slower pace", Slower, true),
    rel("at a lower speed", Slower, true),
    rel("slowly", Slower, false),
    rel("slow", Slower, false),
    rel("carefully", Slower, false),
    rel("cautiously", Slower, false),
    rel("gently", Slower, false),
    rel("gingerly", Slower, false),
    rel("at a crawl", Slower, false),
    pred("slow down", Slower),
    pred("decelerate", Slower),
    pred("reduce the speed", Slower),
    pred("reduce speed", Slower),
    pred("reduce your speed", Slower),
    pred("lower the speed", Slower),
    pred("decrease the speed", Slower),
    pred("cut the speed", Slower),
    pred("take it slow", Slower),
    pred("take your time", Slower),
    pred("ease up", Slower),
    pred("brake", Slower),
    pred("be careful", Slower),
    pred("dawdle", Slower),
    pred("crawl", Slower),
    complaint("too fast", Slower),
    complaint("too quick", Slower),
    complaint("too quickly", Slower),
    complaint("too hasty", Slower),
    rel("faster", Faster, true),
    rel("quicker", Faster, true),
    rel("more quickly", Faster, true),
    rel("at a faster pace", Faster, true),
    rel("at a higher speed", Faster, true),
    rel("quickly", Faster, false),
    rel("fast", Faster, false),
    rel("rapidly", Faster, false),
    rel("swiftly", Faster, false),
    rel("briskly", Faster, false),
    rel("at full speed", Faster, false),
    pred("speed up", Faster),
    pred("hurry", Faster),
    pred("hurry up", Faster),
    pred("accelerate", Faster),
    pred("increase the speed", Faster),
    pred("increase your speed", Faster),
    pred("raise the speed", Faster),
    pred("pick up the pace", Faster),
    pred("pick up speed", Faster),
    complaint("too slow", Faster),
    complaint("too slowly", Faster),
    complaint("too sluggish", Faster),
];

/// Cartesian phrases; transitive verbs put "the path" before relations.
pub const DIRECTION: &[Phrase] = &[
    rel("left", LEFT, false),
    rel("to the left", LEFT, false),
    rel("leftward", LEFT, false),
    rel("leftwards", LEFT, false),
    rel("more to the left", LEFT, false),
    rel("over to the left", LEFT, false),
    rel("on the left", LEFT, false),
    rel("on the left side", LEFT, false),
    rel("right", RIGHT, false),
    rel("to the right", RIGHT, false),
    rel("rightward", RIGHT, false),
    rel("rightwards", RIGHT, false),
    rel("more to the right", RIGHT, false),
    rel("over to the right", RIGHT, false),
    rel("on the right", RIGHT, false),
    rel("on the right side", RIGHT, false),
    rel("forward", FRONT, false),
    rel("forwards", FRONT, false),
    rel("ahead", FRONT, false),
    rel("to the front", FRONT, false),
    rel("in front", FRONT, false),
    rel("further forward", FRONT, false),
    rel("backward", BACK, false),
    rel("backwards", BACK, false),
    rel("back", BACK, false),
    rel("to the back", BACK, false),
    rel("toward the back", BACK, false),
    rel("at the back", BACK, false),
    rel("rearward", BACK, false),
    rel("further back", BACK, false),
    rel("up", UP, false),
    rel("upward", UP, false),
    rel("upwards", UP, false),
    rel("higher", UP, true),
    rel("to the top", UP, false),
    rel("at the top", UP, false),
    rel("up high", UP, false),
    pred("climb", UP),
    pred("rise", UP),
    pred("raise the path", UP),
    pred("lift the path", UP),
    pred("elevate the path", UP),
    pred("gain height", UP),
    rel("down", DOWN, false),
    rel("downward", DOWN, false),
    rel("downwards", DOWN, false),
    rel("lower", DOWN, true),
    rel("to the bottom", DOWN, false),
    rel("at the bottom", DOWN, false),
    rel("down low", DOWN, false),
    pred("descend", DOWN),
    pred("sink", DOWN),
    pred("lower the path", DOWN),
    pred("drop the path", DOWN),
    pred("lose height", DOWN),
    complaint("too far left", RIGHT),
    complaint("too far to the left", RIGHT),
    complaint("too much to the left", RIGHT),
    complaint("too far right", LEFT),
    complaint("too far to the right", LEFT),
    complaint("too much to the right", LEFT),
    complaint("too far forward", BACK),
    complaint("too far ahead", BACK),
    complaint("too far in front", BACK),
    complaint("too far back", FRONT),
    complaint("too far behind", FRONT),
    complaint("too high", DOWN),
    complaint("too high up", DOWN),
    complaint("too low", UP),
    complaint("too low down", UP),
];

/// Words that turn a plain phrase after them into its opposite.
pub const NEGATORS: &[&str] = &[
    "dont",
    "do not",
    "not",
    "never",
    "stop",
    "no need to",
    "quit",
    "cannot",
];

/// Intensity words and their strength (the vocabulary's 0.7 and 1.5).
pub const INTENSITY: &[(&str, f64)] = &[
    ("a bit", 0.7),
    ("a little", 0.7),
    ("a little bit", 0.7),
    ("slightly", 0.7),
    ("somewhat", 0.7),
    ("a touch", 0.7),
    ("marginally", 0.7),
    ("just a bit", 0.7),
    ("much", 1.5),
    ("a lot", 1.5),
    ("way", 1.5),
    ("very", 1.5),
    ("really", 1.5),
    ("far too", 1.5),
    ("considerably", 1.5),
    ("significantly", 1.5),
    ("a great deal", 1.5),
    ("a whole lot", 1.5),
    ("extremely", 1.5),
];

/// How speed commands say where the change applies; each is followed by "the {object}".
pub const NEAR_FORMS: &[&str] = &[
    "near",
    "next to",
    "close to",
    "around",
    "by",
    "beside",
    "past",
    "when passing",
    "while passing",
    "as you pass",
    "when you pass",
    "when you come near",
    "when you are near",
    "in the proximity of",
    "in the surrounding of",
    "in the area of",
    "once you reach",
];

/// Phrase families of the held-out intent set: no training family may use them.
pub const HELDOUT_PHRASES: &[&str] = &[
    "back off",
    "steer clear",
    "zip",
    "berth",
    "step on it",
    "easy does it",
    "get near",
    "rush",
    "drift",
    "youre",
    "thats",
];

const MOTION_VERBS: &[&str] = &[
    "stay", "pass", "go", "move", "keep", "come", "drive", "walk", "fly", "travel", "head", "run",
];
const SPEED_VERBS: &[&str] = &[
    "go", "move", "drive", "walk", "fly", "travel", "run", "pass", "proceed", "work",
];
const DIRECTION_VERBS: &[&str] = &[
    "go", "move", "shift", "stay", "keep", "fly", "head", "drive", "slide", "steer", "veer",
];
const TRANSITIVE_VERBS: &[&str] = &["move", "shift", "push", "nudge", "slide", "bring"];
const PATH_NOUNS: &[&str] = &[
    "the path",
    "the trajectory",
    "the route",
    "everything",
    "it",
    "the whole path",
];
const LEADS: &[&str] = &[
    "",
    "",
    "",
    "",
    "please ",
    "could you ",
    "can you ",
    "would you ",
    "i want you to ",
    "i would like you to ",
    "try to ",
    "now ",
    "ok ",
    "okay, ",
    "robot, ",
    "hey, ",
    "let's ",
    "make sure to ",
];
const NEGATED_LEADS: &[&str] = &[
    "don't ",
    "do not ",
    "never ",
    "please don't ",
    "please do not ",
    "try not to ",
    "you should not ",
    "stop trying to ",
];
const TAILS: &[&str] = &[
    "",
    "",
    "",
    "",
    " please",
    " thanks",
    " thank you",
    " if you can",
    " for me",
    " from now on",
    " this time",
    " next time",
    " okay",
    "!",
    ".",
];
const DETERMINERS: &[&str] = &["the ", "the ", "the ", "that ", "this "];
const DISTANCE_SUBJECTS: &[&str] = &[
    "you are ",
    "you go ",
    "you pass ",
    "the path is ",
    "the path goes ",
    "it is ",
    "it gets ",
    "the robot is ",
    "we are ",
    "this is ",
];
const SPEED_SUBJECTS: &[&str] = &[
    "you are going ",
    "you move ",
    "it is moving ",
    "the robot is going ",
    "you go ",
    "this is ",
    "we are going ",
    "you are driving ",
    "it is ",
];
const DIRECTION_SUBJECTS: &[&str] = &[
    "you are ",
    "the path is ",
    "it is ",
    "this is ",
    "the robot is ",
    "we are ",
    "you fly ",
    "the route is ",
];

/// Lower-case words with apostrophes dropped ("don't" → "dont"); everything else separates.
pub fn words(text: &str) -> Vec<String> {
    text.to_lowercase()
        .replace(['\'', '’'], "")
        .split(|c: char| !c.is_alphanumeric())
        .filter(|w| !w.is_empty())
        .map(String::from)
        .collect()
}

/// `text`'s words between single spaces, with a space at each end (" stay near the cup "),
/// for whole-word look-ups with [`mentions`]. Unlike [`words`], an apostrophe separates words
/// here, so "the cup's handle" mentions the cup.
pub fn padded_words(text: &str) -> String {
    let spaced: String = text
        .to_lowercase()
        .chars()
        .map(|c| if c.is_alphanumeric() { c } else { ' ' })
        .collect();
    format!(
        " {} ",
        spaced.split_whitespace().collect::<Vec<_>>().join(" ")
    )
}

/// Whether `phrase` (an object name, say) occurs as whole words in `padded`, a text passed
/// through [`padded_words`]: "pen" is not in "pencil case".
pub fn mentions(padded: &str, phrase: &str) -> bool {
    let phrase = padded_words(phrase);
    phrase.trim() != "" && padded.contains(phrase.as_str())
}

/// What the table reads in a command.
#[derive(Clone, Debug, PartialEq)]
pub struct LexicalReading {
    pub sense: Sense,
    /// 0.7, 1.0 or 1.5.
    pub strength: f64,
    /// The phrase that decided the sense, as it appears in the table.
    pub cue: &'static str,
    /// Whether a negation flipped it.
    pub negated: bool,
}

enum Token {
    Phrase(&'static Phrase),
    Negator,
    Intensity(f64),
}

/// The table's entries, longest first, as word lists.
fn entries() -> &'static [(Vec<&'static str>, Token)] {
    static ENTRIES: std::sync::OnceLock<Vec<(Vec<&'static str>, Token)>> =
        std::sync::OnceLock::new();
    ENTRIES.get_or_init(|| {
        let mut out: Vec<(Vec<&'static str>, Token)> = Vec::new();
        for p in DISTANCE.iter().chain(SPEED).chain(DIRECTION) {
            out.push((p.text.split(' ').collect(), Token::Phrase(p)));
        }
        for n in NEGATORS {
            out.push((n.split(' ').collect(), Token::Negator));
        }
        for (w, s) in INTENSITY {
            out.push((w.split(' ').collect(), Token::Intensity(*s)));
        }
        out.sort_by_key(|(w, _)| std::cmp::Reverse(w.len()));
        out
    })
}

/// Reads a command with the table: the sense of its main phrase (speed phrases win, then
/// distance phrases when the command names an object, then directions), flipped by a negation
/// before a plain phrase, and the intensity. `None` when no phrase of the table occurs.
pub fn read(text: &str, names_object: bool) -> Option<LexicalReading> {
    let Scan {
        found, strength, ..
    } = scan(text);
    let pick = |keep: &dyn Fn(Sense) -> bool| found.iter().find(|(_, p, _)| keep(p.sense));
    let (_, phrase, negated) = pick(&Sense::is_speed)
        .or_else(|| names_object.then(|| pick(&Sense::is_distance)).flatten())
        .or_else(|| pick(&|s| matches!(s, Sense::Direction(_))))?;
    let flips = *negated && phrase.form != Form::Complaint;
    Some(LexicalReading {
        sense: if flips {
            phrase.sense.opposite()
        } else {
            phrase.sense
        },
        strength,
        cue: phrase.text,
        negated: flips,
    })
}

/// The table's entries found in a command, left to right, longest first.
struct Scan {
    /// Each phrase with its word position and whether a negation comes before it.
    found: Vec<(usize, &'static Phrase, bool)>,
    negated_from: Option<usize>,
    strength: f64,
}

fn scan(text: &str) -> Scan {
    let w = words(text);
    let mut found: Vec<(usize, &'static Phrase, bool)> = Vec::new();
    let mut negated_from: Option<usize> = None;
    let mut strength = 1.0;
    let mut i = 0;
    while i < w.len() {
        let hit = entries().iter().find(|(ws, _)| {
            ws.len() <= w.len() - i && ws.iter().zip(&w[i..]).all(|(a, b)| *a == b)
        });
        match hit {
            Some((ws, token)) => {
                match token {
                    Token::Phrase(p) => found.push((i, p, negated_from.is_some_and(|n| n < i))),
                    Token::Negator => negated_from = negated_from.or(Some(i)),
                    Token::Intensity(s) => strength = *s,
                }
                i += ws.len();
            }
            None => i += 1,
        }
    }
    Scan {
        found,
        negated_from,
        strength,
    }
}

/// The intensity a command's words give (0.7, 1.0 or 1.5).
pub fn strength(text: &str) -> f64 {
    scan(text).strength
}

/// Whether the command has a negation.
pub fn negated(text: &str) -> bool {
    scan(text).negated_from.is_some()
}

fn pick<'a>(rng: &mut impl Rng, list: &'a [&'a str]) -> &'a str {
    list.choose(rng).copied().unwrap_or("")
}

fn phrases(table: &'static [Phrase], sense: Sense, form: fn(Form) -> bool) -> Vec<&'static Phrase> {
    table
        .iter()
        .filter(|p| p.sense == sense && form(p.form))
        .collect()
}

fn is_relation(f: Form) -> bool {
    matches!(f, Form::Relation { .. })
}

fn is_predicate(f: Form) -> bool {
    f == Form::Predicate
}

fn is_complaint(f: Form) -> bool {
    f == Form::Complaint
}

/// An intensity word before a graded phrase ("a bit closer"), with its strength.
fn intensity(rng: &mut impl Rng, graded: bool) -> (String, f64) {
    if !graded || rng.random_bool(0.4) {
        return (String::new(), 1.0);
    }
    let (w, s) = *INTENSITY
        .iter()
        .filter(|(w, _)| *w != "far too")
        .collect::<Vec<_>>()
        .choose(rng)
        .unwrap();
    (format!("{w} "), *s)
}

/// The intensity of a complaint ("way too close", "a bit too fast").
fn complaint_intensity(rng: &mut impl Rng) -> (&'static str, f64) {
    *[
        ("", 1.0),
        ("", 1.0),
        ("way ", 1.5),
        ("much ", 1.5),
        ("a bit ", 0.7),
        ("a little ", 0.7),
        ("slightly ", 0.7),
    ]
    .choose(rng)
    .unwrap()
}

/// A trailing intensity for predicates ("approach the cup a bit more").
fn trailing_intensity(rng: &mut impl Rng) -> (&'static str, f64) {
    *[
        ("", 1.0),
        ("", 1.0),
        ("", 1.0),
        (" a bit more", 0.7),
        (" a little more", 0.7),
        (" a lot more", 1.5),
        (" much more", 1.5),
    ]
    .choose(rng)
    .unwrap()
}

/// A free-language command for `sense` (an object name for distance and local speed changes),
/// with the strength its words give.
pub fn write(rng: &mut impl Rng, sense: Sense, object: Option<&str>) -> (String, f64) {
    let the = |rng: &mut _| pick(rng, DETERMINERS);
    let lead = pick(rng, LEADS);
    let tail = pick(rng, TAILS);
    // Frames: 0 plain relation, 1 predicate, 2 negated, 3 complaint.
    let frame = match rng.random_range(0..20) {
        0..=7 => 0,
        8..=12 => 1,
        13..=16 => 2,
        _ => 3,
    };
    let (body, strength) = match sense {
        Sense::Toward | Sense::Away => {
            let obj = format!("{}{}", the(rng), object.unwrap_or("object"));
            distance_body(rng, sense, frame, &obj)
        }
        Sense::Slower | Sense::Faster => {
            let place = object.map(|o| {
                let near = pick(rng, NEAR_FORMS);
                format!("{near} {}{o}", the(rng))
            });
            speed_body(rng, sense, frame, place.as_deref())
        }
        Sense::Direction(_) => (direction_body(rng, sense, frame), 1.0),
    };
    // Negations and complaints carry their own opening.
    let lead = if frame >= 2 { "" } else { lead };
    (format!("{lead}{body}{tail}"), strength)
}

fn one<'a>(rng: &mut impl Rng, list: &'a [&'static Phrase]) -> &'static Phrase {
    list.choose(rng)
        .copied()
        .expect("the lexicon has phrases for every sense")
}

fn graded(p: &Phrase) -> bool {
    matches!(p.form, Form::Relation { graded: true })
}

fn distance_body(rng: &mut impl Rng, sense: Sense, frame: u8, obj: &str) -> (String, f64) {
    match frame {
        1 => {
            let p = one(rng, &phrases(DISTANCE, sense, is_predicate));
            let (t, s) = trailing_intensity(rng);
            (format!("{} {obj}{t}", p.text), s)
        }
        2 => {
            let neg = pick(rng, NEGATED_LEADS);
            let opposite = sense.opposite();
            if rng.random_bool(0.7) {
                let p = one(rng, &phrases(DISTANCE, opposite, is_relation));
                let so = if graded(p) {
                    ""
                } else {
                    pick(rng, &["", "so ", "that "])
                };
                (
                    format!("{neg}{} {so}{} {obj}", pick(rng, MOTION_VERBS), p.text),
                    1.0,
                )
            } else {
                let p = one(rng, &phrases(DISTANCE, opposite, is_predicate));
                (format!("{neg}{} {obj}", p.text), 1.0)
            }
        }
        3 => {
            let p = one(rng, &phrases(DISTANCE, sense, is_complaint));
            let (i, s) = if p.text.starts_with("so ") {
                ("", 1.0)
            } else {
                complaint_intensity(rng)
            };
            (
                format!("{}{i}{} {obj}", pick(rng, DISTANCE_SUBJECTS), p.text),
                s,
            )
        }
        _ => {
            let p = one(rng, &phrases(DISTANCE, sense, is_relation));
            let (i, s) = intensity(rng, graded(p));
            (
                format!("{} {i}{} {obj}", pick(rng, MOTION_VERBS), p.text),
                s,
            )
        }
    }
}

fn speed_body<R: Rng>(rng: &mut R, sense: Sense, frame: u8, place: Option<&str>) -> (String, f64) {
    fn at(body: String, rng: &mut impl Rng, place: Option<&str>) -> String {
        match place {
            None => body,
            // Word order: the place before the request, or after it.
            Some(p) if rng.random_bool(0.25) => format!("{p}, {body}"),
            Some(p) => format!("{body} {p}"),
        }
    }
    let at = |body, rng: &mut R| at(body, rng, place);
    match frame {
        1 => {
            let p = one(rng, &phrases(SPEED, sense, is_predicate));
            let (t, s) = trailing_intensity(rng);
            (at(format!("{}{t}", p.text), rng), s)
        }
        2 => {
            let neg = pick(rng, NEGATED_LEADS);
            let opposite = sense.opposite();
            if rng.random_bool(0.6) {
                let p = one(rng, &phrases(SPEED, opposite, is_relation));
                let so = if graded(p) {
                    ""
                } else {
                    pick(rng, &["", "so ", "that "])
                };
                let body = format!("{neg}{} {so}{}", pick(rng, SPEED_VERBS), p.text);
                (at(body, rng), 1.0)
            } else {
                let p = one(rng, &phrases(SPEED, opposite, is_predicate));
                (at(format!("{neg}{}", p.text), rng), 1.0)
            }
        }
        3 => {
            let p = one(rng, &phrases(SPEED, sense, is_complaint));
            let (i, s) = complaint_intensity(rng);
            let body = format!("{}{i}{}", pick(rng, SPEED_SUBJECTS), p.text);
            (at(body, rng), s)
        }
        _ => {
            let p = one(rng, &phrases(SPEED, sense, is_relation));
            let (i, s) = intensity(rng, graded(p));
            let body = format!("{} {i}{}", pick(rng, SPEED_VERBS), p.text);
            (at(body, rng), s)
        }
    }
}

fn direction_body(rng: &mut impl Rng, sense: Sense, frame: u8) -> String {
    match frame {
        1 => {
            let preds = phrases(DIRECTION, sense, is_predicate);
            if preds.is_empty() || rng.random_bool(0.5) {
                let p = one(rng, &phrases(DIRECTION, sense, is_relation));
                format!(
                    "{} {} {}",
                    pick(rng, TRANSITIVE_VERBS),
                    pick(rng, PATH_NOUNS),
                    p.text
                )
            } else {
                one(rng, &preds).text.to_string()
            }
        }
        2 => {
            let p = one(rng, &phrases(DIRECTION, sense.opposite(), is_relation));
            format!(
                "{}{} {}",
                pick(rng, NEGATED_LEADS),
                pick(rng, DIRECTION_VERBS),
                p.text
            )
        }
        3 => {
            let p = one(rng, &phrases(DIRECTION, sense, is_complaint));
            format!("{}{}", pick(rng, DIRECTION_SUBJECTS), p.text)
        }
        _ => {
            let p = one(rng, &phrases(DIRECTION, sense, is_relation));
            let (i, _) = intensity(rng, graded(p));
            format!("{} {i}{}", pick(rng, DIRECTION_VERBS), p.text)
        }
    }
}

/// The held-out intent lines in [`words`] form, `{obj}` as "obj": the generator never writes
/// one of them (decontamination; the grammar can reach a few short ones by itself).
fn heldout_lines() -> &'static std::collections::HashSet<String> {
    static LINES: std::sync::OnceLock<std::collections::HashSet<String>> =
        std::sync::OnceLock::new();
    LINES.get_or_init(|| {
        include_str!("../../../assets/eval/intent-heldout.jsonl")
            .lines()
            .filter_map(|l| serde_json::from_str::<serde_json::Value>(l).ok())
            .filter_map(|v| v["text"].as_str().map(|t| words(t).join(" ")))
            .collect()
    })
}

fn is_heldout(label: &Label, names: &[String]) -> bool {
    let mut text = words(&label.text).join(" ");
    if let Some(o) = label.field.object() {
        text = text.replace(&words(&names[o]).join(" "), "obj");
    }
    heldout_lines().contains(&text)
}

/// A free-language label over a scene's objects: the change type uniform, then (distance) an
/// object and a sign, (speed) near an object two times in three, else everywhere, (cartesian)
/// one of the six directions; the text written by [`write`], the weight its words give.
pub fn free_label(rng: &mut impl Rng, names: &[String]) -> Label {
    loop {
        let label = draw_label(rng, names);
        if !is_heldout(&label, names) {
            return label;
        }
    }
}

fn draw_label(rng: &mut impl Rng, names: &[String]) -> Label {
    match rng.random_range(0..3u8) {
        0 => {
            let object = rng.random_range(0..names.len());
            let sense = *[Toward, Away].choose(rng).unwrap();
            let (text, weight) = write(rng, sense, Some(&names[object]));
            Label {
                text,
                field: Field::Repel {
                    object,
                    sign: sense.sign(),
                    weight,
                },
            }
        }
        1 => {
            let object = rng
                .random_bool(2.0 / 3.0)
                .then(|| rng.random_range(0..names.len()));
            let sense = *[Slower, Faster].choose(rng).unwrap();
            let (text, weight) = write(rng, sense, object.map(|o| names[o].as_str()));
            Label {
                text,
                field: Field::Speed {
                    object,
                    sign: sense.sign(),
                    weight,
                },
            }
        }
        _ => {
            let dir = *Dir::ALL.choose(rng).unwrap();
            let (text, _) = write(rng, Sense::Direction(dir), None);
            Label {
                text,
                field: Field::Cartesian {
                    direction: dir.vector(),
                },
            }
        }
    }
}

#[cfg(test)]
mod tests;
