//! One table of the words people use to ask a robot for each change. The free-language
//! generator (`latte dataset generate --language free`) writes commands from it and the field
//! engine reads commands with it, so the two always agree on what a word means.
//!
//! Every phrase has a [`Sense`] and a [`Form`] (where it sits in a sentence). Negations flip a
//! plain phrase ("don't go close to the cup" means further); complaints state the problem
//! instead of the fix ("it is too close to the cup" means further) and are not flipped again
//! ("don't go too fast" still means slower).
//!
//! The phrase families of the first held-out intent set (`assets/eval/intent-heldout.jsonl`)
//! are kept out of the generator's tables on purpose ([`HELDOUT_PHRASES`]), so the model never
//! trains on them. The reader knows them ([`READ_ONLY`]) since 2026-12-15: they are everyday
//! idioms ("give the cup a wide berth", "step on it") that the issue itself names, so that set
//! no longer measures the reader's generalisation; the later sets do.

use rand::Rng;
use rand::seq::IndexedRandom;

use crate::intent::Effect;
use crate::language::thesaurus::PredicateSense;
use crate::vocab::{Field, Label};

mod comparisons;
mod learners;
mod notation;
mod timing;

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
    rel("next to", Toward, false),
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
    pred("skim", Toward),
    pred("brush", Toward),
    pred("crowd", Toward),
    pred("graze", Toward),
    pred("shave past", Toward),
    pred("close in on", Toward),
    pred("move in on", Toward),
    // "…, move in": toward the object the command names.
    pred("move in", Toward),
    // "you're way out from the cup": said of the robot, too far.
    rel("out from", Away, false),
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
    pred("swerve around", Away),
    pred("dodge", Away),
    pred("shy away from", Away),
    rel("within an inch of", Toward, false),
    rel("right up to", Toward, false),
    pred("get up to", Toward),
    pred("go up to", Toward),
    rel("within a hair of", Toward, false),
    rel("within reach of", Toward, false),
    pred("come up to", Toward),
    pred("walk up to", Toward),
    pred("drive up to", Toward),
    complaint("too close to", Away),
    complaint("too near", Away),
    complaint("too near to", Away),
    complaint("so close to", Away),
    complaint("nearly hit", Away),
    complaint("almost hit", Away),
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
    // "a gentler pass by the cup", "a calmer run": comparatives of manner.
    rel("gentler", Slower, true),
    rel("calmer", Slower, true),
    rel("gingerly", Slower, false),
    rel("at a crawl", Slower, false),
    rel("half as fast", Slower, true),
    rel("half as quickly", Slower, true),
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
    pred("creep", Slower),
    pred("inch", Slower),
    pred("inch along", Slower),
    pred("linger", Slower),
    pred("amble", Slower),
    pred("stroll", Slower),
    pred("tiptoe", Slower),
    pred("plod", Slower),
    pred("hang about", Slower),
    pred("hang around", Slower),
    rel("at a snails pace", Slower, false),
    rel("at a walking pace", Slower, false),
    pred("calm down", Slower),
    pred("tone it down", Slower),
    pred("wind down", Slower),
    pred("settle down", Slower),
    pred("take it easy", Slower),
    pred("ease off", Slower),
    rel("leisurely", Slower, false),
    rel("calmly", Slower, false),
    rel("easy", Slower, false),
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
    pred("speed", Faster),
    pred("dash", Faster),
    pred("race", Faster),
    pred("sprint", Faster),
    pred("bolt", Faster),
    pred("zoom", Faster),
    pred("whizz", Faster),
    pred("whiz", Faster),
    pred("shoot", Faster),
    pred("whip", Faster),
    pred("hurtle", Faster),
    pred("hustle", Faster),
    pred("hasten", Faster),
    pred("scurry", Faster),
    pred("gun it", Faster),
    pred("floor it", Faster),
    pred("pedal down", Faster),
    pred("get cracking", Faster),
    pred("hop to it", Faster),
    // "we're losing time idling at the cup".
    complaint("idling", Faster),
    // "you're tearing past the cup": too fast.
    complaint("tear past", Slower),
    complaint("tear along", Slower),
    complaint("tear by", Slower),
    complaint("tear through", Slower),
    rel("softly", Slower, false),
    pred("put your foot down", Faster),
    pred("get a move on", Faster),
    rel("speedily", Faster, false),
    rel("hastily", Faster, false),
    rel("in a hurry", Faster, false),
    complaint("too slow", Faster),
    complaint("too slowly", Faster),
    complaint("too sluggish", Faster),
    // "what's taking you so long?", "it takes forever".
    complaint("taking so long", Faster),
    complaint("taking you so long", Faster),
    complaint("takes so long", Faster),
    complaint("taking forever", Faster),
    complaint("takes forever", Faster),
    complaint("taking ages", Faster),
    complaint("takes ages", Faster),
    rel("speedy", Faster, false),
    rel("sluggish", Slower, false),
    rel("sluggishly", Slower, false),
    pred("chop chop", Faster),
    pred("pedal to the metal", Faster),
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
    rel("starboard", RIGHT, false),
    // A ship's and an aircraft's words for the other sides.
    rel("fore", FRONT, false),
    rel("aft", BACK, false),
    rel("skyward", UP, false),
    rel("skywards", UP, false),
    rel("earthward", DOWN, false),
    rel("earthwards", DOWN, false),
    rel("to starboard", RIGHT, false),
    rel("to port", LEFT, false),
    // The paper's cartesian templates ("stay on the front", "go to the upper part", "bottom").
    rel("front", FRONT, false),
    rel("on the front", FRONT, false),
    rel("top", UP, false),
    rel("on the top", UP, false),
    rel("upper part", UP, false),
    rel("on the upper part", UP, false),
    rel("to the upper part", UP, false),
    rel("bottom", DOWN, false),
    rel("on the bottom", DOWN, false),
    rel("bottom part", DOWN, false),
    rel("on the bottom part", DOWN, false),
    rel("to the bottom part", DOWN, false),
    rel("forward", FRONT, false),
    rel("forwards", FRONT, false),
    rel("ahead", FRONT, false),
    rel("to the front", FRONT, false),
    rel("in front", FRONT, false),
    rel("further forward", FRONT, false),
    pred("advance", FRONT),
    rel("backward", BACK, false),
    rel("backwards", BACK, false),
    rel("back", BACK, false),
    rel("to the back", BACK, false),
    rel("toward the back", BACK, false),
    rel("at the back", BACK, false),
    rel("rearward", BACK, false),
    rel("further back", BACK, false),
    rel("to the rear", BACK, false),
    rel("behind", BACK, false),
    rel("at the rear", BACK, false),
    pred("retreat", BACK),
    rel("up", UP, false),
    rel("upward", UP, false),
    rel("upwards", UP, false),
    rel("higher", UP, true),
    rel("high", UP, false),
    rel("to the top", UP, false),
    rel("at the top", UP, false),
    // "you're nearly on the floor" (a place, so said of the robot it asks for up).
    rel("on the floor", DOWN, false),
    rel("along the bottom", DOWN, false),
    rel("along the floor", DOWN, false),
    // "it's dragging along the bottom": low, not slow.
    complaint("drag along the bottom", UP),
    complaint("drag along the floor", UP),
    complaint("drag along the ground", UP),
    rel("up high", UP, false),
    // "above where it is now": above the path itself, not an object.
    rel("above where", UP, false),
    rel("below where", DOWN, false),
    pred("climb", UP),
    pred("rise", UP),
    pred("raise the path", UP),
    pred("lift the path", UP),
    pred("elevate the path", UP),
    pred("gain height", UP),
    pred("elevate", UP),
    pred("raise", UP),
    pred("ascend", UP),
    rel("down", DOWN, false),
    rel("downward", DOWN, false),
    rel("downwards", DOWN, false),
    rel("lower", DOWN, true),
    rel("low", DOWN, false),
    rel("to the bottom", DOWN, false),
    rel("at the bottom", DOWN, false),
    rel("down low", DOWN, false),
    pred("descend", DOWN),
    pred("sink", DOWN),
    pred("lower the path", DOWN),
    pred("drop the path", DOWN),
    pred("drop down", DOWN),
    pred("climb down", DOWN),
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

/// Phrases people type that the generator's sentence frames cannot place (manner adverbs,
/// contact verbs, descriptions of what the robot does): the reader and the field engine's
/// similarity use them, the generator does not write them.
pub const READ_ONLY: &[Phrase] = &[
    // Closer.
    rel("closer", Toward, false),
    rel("closely", Toward, false),
    rel("tightly", Toward, false),
    rel("tighter", Toward, false),
    rel("tight", Toward, false),
    pred("tighten", Toward),
    rel("at close range", Toward, false),
    rel("close enough to", Toward, false),
    rel("in by", Toward, false),
    rel("in close to", Toward, false),
    rel("inside", Toward, false),
    rel("beside", Toward, false),
    rel("alongside", Toward, false),
    rel("on top of", Toward, false),
    rel("snug against", Toward, false),
    rel("up against", Toward, false),
    rel("snug to", Toward, false),
    rel("snug up to", Toward, false),
    // "you're all over the cup": on it, so too close (see `scan`).
    rel("all over", Toward, false),
    rel("cut close to", Toward, false),
    rel("cut it close to", Toward, false),
    pred("cut the corner", Toward),
    // Contact verbs: an order to touch is "closer"; "nearly touching", "you're brushing the
    // cup" say the robot is too close (see `scan`).
    pred("touch", Toward),
    pred("hit", Toward),
    pred("clip", Toward),
    pred("scrape", Toward),
    pred("bump", Toward),
    pred("knock", Toward),
    pred("rub", Toward),
    pred("collide with", Toward),
    pred("smack into", Toward),
    // "the path smacks right into the cup".
    pred("smack", Toward),
    pred("crash into", Toward),
    pred("run into", Toward),
    complaint("miles from", Toward),
    complaint("miles away from", Toward),
    // "you're too shy of the cup", "it stops short of the cup": it does not reach it.
    complaint("shy of", Toward),
    complaint("short of", Toward),
    rel("cozy with", Toward, false),
    rel("cosy with", Toward, false),
    // Further.
    // "keep away", "move away": with no "from" ("away from" is longer and wins where it is).
    rel("away", Away, false),
    rel("far enough from", Away, false),
    rel("back from", Away, false),
    rel("a good way off", Away, false),
    rel("a long way from", Away, false),
    rel("a long way off", Away, false),
    rel("out of", Away, false),
    rel("at bay", Away, false),
    rel("wider", Away, false),
    rel("wide of", Away, false),
    rel("wide around", Away, false),
    pred("cut in", Toward),
    rel("looser", Away, false),
    rel("loosely", Away, false),
    pred("loosen", Away),
    pred("make room for", Away),
    pred("keep your hands off", Away),
    pred("hands off", Away),
    pred("the long way around", Away),
    pred("the long way round", Away),
    complaint("danger close to", Away),
    // "that was a close call with the cup": it nearly touched.
    complaint("close call", Away),
    complaint("near miss", Away),
    // "keep clear", "clear the cup by more".
    rel("clear", Away, false),
    // "stay an arm's length from the cup", "keep the cup at arm's length".
    rel("arms length", Away, false),
    // "cosy up to the cup": closer, not up.
    pred("cosy up to", Toward),
    pred("cozy up to", Toward),
    pred("snuggle up to", Toward),
    pred("nuzzle up to", Toward),
    pred("sidle up to", Toward),
    complaint("smother", Away),
    // "come within a hand's width of the cup" (the longer "within an inch of" wins).
    rel("within", Toward, false),
    // The first held-out set's families (see the module's note): reader-only, so the
    // generator still never writes them and the model never trained on them.
    pred("back off", Away),
    pred("steer clear", Away),
    // "you stay so far off the cup": off it, far.
    pred("far off", Away),
    // Speed.
    // "would you idle along past the cup": to idle along is to go slowly, where "idling" alone
    // is a complaint (see `SPEED`).
    pred("idle along", Slower),
    // "temper the pace", "moderate the speed": hold it back.
    pred("temper", Slower),
    pred("moderate", Slower),
    pred("step on it", Faster),
    pred("step it up", Faster),
    pred("pick it up", Faster),
    pred("blast", Faster),
    pred("easy does it", Slower),
    pred("rush", Faster),
    pred("zip", Faster),
    pred("hit the gas", Faster),
    pred("hit the brakes", Slower),
    rel("like a rocket", Faster, false),
    rel("like lightning", Faster, false),
    rel("like a bullet", Faster, false),
    rel("like a snail", Slower, false),
    rel("like a turtle", Slower, false),
    pred("sped up", Faster),
    pred("sped it up", Faster),
    pred("loiter", Slower),
    pred("knock it up", Faster),
    pred("kick it up", Faster),
    pred("crank it up", Faster),
    pred("turn it up", Faster),
    pred("dial it up", Faster),
    pred("ramp it up", Faster),
    pred("take it up a notch", Faster),
    pred("knock it down", Slower),
    pred("turn it down", Slower),
    pred("dial it down", Slower),
    pred("take it down a notch", Slower),
    rel("harder", Faster, false),
    rel("easier", Slower, false),
    rel("lively", Faster, false),
    rel("livelier", Faster, false),
    rel("brisker", Faster, true),
    rel("speedier", Faster, true),
    rel("zippy", Faster, false),
    rel("zippier", Faster, true),
    pred("quicken", Faster),
    // "you're too hesitant", "you're dithering": too slow.
    rel("hesitant", Slower, false),
    rel("dither", Slower, false),
    // "the bot stalls beside the cup": all but stops.
    rel("stall", Slower, false),
    // "it drags", "the part by the cup is dragging": a complaint about slowness.
    complaint("drag", Faster),
    // "it lags behind": at the back, so forward.
    complaint("lag behind", FRONT),
    // Directions.
    rel("frontward", FRONT, false),
    // "it is too much at the right": the side as a place.
    rel("at the left", LEFT, false),
    rel("at the right", RIGHT, false),
    rel("frontwards", FRONT, false),
    rel("at the front", FRONT, false),
    rel("up front", FRONT, false),
    pred("lift", UP),
    pred("drop it", DOWN),
    // "drop the path a bit"; "it has dropped too far" reports it.
    pred("drop", DOWN),
    pred("drop back", BACK),
    pred("withdraw", BACK),
    // "it sags in the middle": too low.
    complaint("sag", UP),
    complaint("droop", UP),
];

/// Words of attention before an object ("watch out for the cup", "mind the cup", "be wary of
/// the cup"): keep clear of it; before the speed ("watch your speed") they ask for slower (see
/// `attention`). Read only, like [`READ_ONLY`].
pub const ATTENTION: &[Phrase] = &[
    pred("watch out for", Away),
    pred("watch out near", Away),
    pred("watch out around", Away),
    pred("watch out", Away),
    pred("look out for", Away),
    pred("look out", Away),
    pred("mind out for", Away),
    pred("keep an eye on", Away),
    pred("keep an eye out for", Away),
    pred("keep a lookout for", Away),
    pred("keep watch for", Away),
    pred("pay attention to", Away),
    pred("beware of", Away),
    pred("beware", Away),
    pred("heed", Away),
    pred("watch", Away),
    pred("mind", Away),
    rel("careful of", Away, false),
    rel("wary of", Away, false),
    rel("mindful of", Away, false),
    rel("cautious of", Away, false),
    rel("alert to", Away, false),
    rel("vigilant about", Away, false),
];

/// Every phrase the reader knows: the generator's table, [`READ_ONLY`] and [`ATTENTION`].
pub fn all_phrases() -> impl Iterator<Item = &'static Phrase> {
    DISTANCE
        .iter()
        .chain(SPEED)
        .chain(DIRECTION)
        .chain(READ_ONLY)
        .chain(ATTENTION)
}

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
    "cant",
    "shouldnt",
    "mustnt",
    "wont",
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

/// Words that put a change by something when a noun phrase follows them ("slow down near the
/// oven", "ease up as you pass the telly", "hurry past the pram"): [`NEAR_FORMS`]' words and
/// the like.
const PLACE_WORDS: &[&str] = &[
    "near",
    "nearer",
    "by",
    "past",
    "around",
    "round",
    "beside",
    "besides",
    "alongside",
    "along",
    "at",
    "over",
    "under",
    "above",
    "below",
    "beneath",
    "underneath",
    "behind",
    "between",
    "among",
    "amongst",
    "toward",
    "towards",
    "within",
    "approach",
    "approaches",
    "approaching",
    "pass",
    "passes",
    "passing",
    "reach",
    "reaches",
    "reaching",
];

/// Words that put a change by something with "to" or "of" after them ("next to the cup", "in
/// front of the van", "in the vicinity of the oven").
const PLACE_WORDS_WITH_LINK: &[&str] = &[
    "next",
    "close",
    "closer",
    "front",
    "vicinity",
    "proximity",
    "surroundings",
    "surrounding",
    "area",
];

/// Whether `text` puts its change by something: a word of place before a noun phrase ("near
/// the oven", "next to the cup", "as you approach the skid"), or one that says the place on
/// its own ("where the cat sleeps", "when the nurse is nearby"). "Take the milking slower" and
/// "hurry through the task" put it nowhere: the change is to the whole run.
pub fn places_the_change(text: &str) -> bool {
    let w = words(text);
    let determiner = |k: usize| {
        w.get(k).is_some_and(|x| {
            opens_noun_phrase(x) || INDEFINITE_OPENERS.contains(&x.as_str()) || x == "your"
        })
    };
    (0..w.len()).any(|i| {
        let word = w[i].as_str();
        matches!(word, "nearby" | "where")
            || (PLACE_WORDS.contains(&word) && determiner(i + 1))
            || (PLACE_WORDS_WITH_LINK.contains(&word)
                && w.get(i + 1).is_some_and(|x| x == "to" || x == "of")
                && determiner(i + 2))
    })
}

/// Words a noun phrase that may name an object starts with ("the red box", "that plant", "our
/// printer"); not "your": "keep your distance", "your arm" are the robot's.
pub const NOUN_PHRASE_OPENERS: &[&str] = &["the", "that", "this", "those", "these", "my", "our"];

/// Words that open a noun phrase of something not yet pointed at ("there's a cot", "near any
/// birds", "keep clear of some boxes"); the phrase may say a degree instead ("a bit", "some
/// more speed"), see [`says_a_degree`].
pub const INDEFINITE_OPENERS: &[&str] = &["a", "an", "any", "some"];

/// Words after "a" that say how much, not what ("a bit faster", "up a notch", "a lot", "a
/// couple of centimetres", "a quarter", "a second").
const DEGREE_NOUNS: &[&str] = &[
    "bit", "little", "lot", "touch", "tad", "notch", "hair", "smidge", "smidgen", "fraction",
    "shade", "couple", "few", "dozen", "half", "third", "quarter", "fifth", "tenth", "second",
    "minute", "minutes", "moment",
];

/// Whether the words of a noun phrase after "a" or "some" say a degree, an amount or a quantity
/// ("a bit", "an inch", "a few seconds", "a slower pace", "some extra speed") rather than a
/// thing.
pub fn says_a_degree(phrase: &[&str]) -> bool {
    phrase.first().is_some_and(|w| {
        DEGREE_NOUNS.contains(w)
            || crate::amount::is_number_word(w)
            || crate::amount::is_unit_word(w)
    }) || phrase.iter().any(|w| is_quantity_or_side(w))
}

/// Whether the words of a clause begin with a noun phrase about a thing, not the robot ("the
/// cot has a sleeping baby in it", not "the drone keeps near a kid"): what it says with "a" is
/// said of that thing.
pub fn opens_with_a_thing(clause: &[String]) -> bool {
    clause
        .first()
        .is_some_and(|w| NOUN_PHRASE_OPENERS.contains(&w.as_str()))
        && clause
            .get(1)
            .is_some_and(|w| !ROBOT_NOUNS.contains(&w.as_str()))
}

/// Words before "a" that make a likeness, not a reference ("like a tortoise", "as a snail").
pub const LIKENESS_WORDS: &[&str] = &["like", "as", "than", "such"];

/// Whether `word` puts a change by what follows it ("near", "past", "around", …).
pub fn is_place_word(word: &str) -> bool {
    PLACE_WORDS.contains(&word)
}

/// Whether the words before `w[i]` ("a", "an") make what follows a pace: "at" or "to" not
/// after a word of place ("go at a jog", "slow to a walk"; not "next to a kid").
pub fn introduces_a_pace(w: &[String], i: usize) -> bool {
    let before = |k: usize| i.checked_sub(k).and_then(|j| w.get(j)).map(String::as_str);
    match before(1) {
        Some("at") => true,
        Some("to") => before(2).is_none_or(|x| !PLACE_WORDS_WITH_LINK.contains(&x)),
        _ => false,
    }
}

/// A noun phrase said with no determiner after a word of place or distance ("around cattle",
/// "away from prams", "close to people"), of heed ("mind porters", "there are cows about") or
/// after a verb that takes a thing as its object ("avoid suitcases", "don't startle cats").
#[derive(Clone, Debug, PartialEq)]
pub struct BarePhrase {
    pub phrase: String,
    /// After a word that puts a change by something ("around cattle") or points at it ("watch
    /// out for nurses", "don't jostle cuddly toys"), not only one of distance ("away from
    /// prams").
    pub placed: bool,
    /// After a word of heed or a verb of avoiding or touching: the thing is pointed at, and
    /// named as people commonly use its noun ("there are fruit boxes": boxes, though a box is
    /// also a blow).
    pub pointed: bool,
}

/// The starts of verbs whose object is a thing to keep clear of ("avoid suitcases", "dodging
/// cattle", "don't startle cats"); with [`COLLISIONS`] and [`CONTACT_VERBS`], the verbs a bare
/// noun may follow as their object.
const AVOIDING_VERBS: &[&str] = &[
    "avoid",
    "dodg",
    "evad",
    "skirt",
    "circumvent",
    "startl",
    "disturb",
    "jostl",
    "rattl",
    "spook",
    "frighten",
    "scare",
    "upset",
    "jolt",
    "bother",
    "trampl",
    "jar",
    "nudg",
];

/// Whether `word` is a verb whose object is a thing to keep clear of or not to touch
/// ([`AVOIDING_VERBS`], [`COLLISIONS`], [`CONTACT_VERBS`], in any form: "avoiding", "clips").
fn takes_a_thing_to_avoid(word: &str) -> bool {
    let starts = |list: &[&str]| list.iter().any(|v| word.starts_with(v));
    starts(AVOIDING_VERBS) || starts(COLLISIONS) || starts(CONTACT_VERBS)
}

/// Whether the words before `w[i]` end with a word of heed ([`HEED_WORDS`]: "mind", "watch out
/// for", "careful with", "there are").
fn after_heed(w: &[String], i: usize) -> bool {
    HEED_WORDS
        .iter()
        .any(|h| i >= h.len() && starts_with_run(&w[i - h.len()..i], h))
}

/// Words of distance a bare noun phrase may follow besides the words of place ("away from
/// prams", "clear of vans", "bump into carts").
const DISTANCE_LINKS: &[&str] = &["from", "of", "to", "into", "off", "onto"];

/// The noun phrases `text` says with no determiner after a word of place, distance or heed, or
/// as the object of a verb of avoiding or touching: up to three words, to a function word, a
/// word of place or the end of the clause. Whether one names a thing ("from start to finish"
/// names none, "avoid sharp turns" neither) is WordNet's to say.
pub fn bare_phrases(text: &str) -> Vec<BarePhrase> {
    let mut out = Vec::new();
    for part in text.split(CLAUSE_ENDS) {
        let w = words(part);
        for i in 1..w.len() {
            let before = w[i - 1].as_str();
            let linked = matches!(before, "to" | "of")
                && i >= 2
                && PLACE_WORDS_WITH_LINK.contains(&w[i - 2].as_str());
            // "avoid brushing bookcases": the object is the second verb's.
            let object = takes_a_thing_to_avoid(before) && !is_ing_verb(&w[i]);
            let pointed = object || after_heed(&w, i);
            let placed = PLACE_WORDS.contains(&before) || linked || pointed;
            if !placed && !DISTANCE_LINKS.contains(&before) {
                continue;
            }
            let phrase: Vec<&str> = w[i..]
                .iter()
                .map(String::as_str)
                .take_while(|x| {
                    !FUNCTION_WORDS.contains(x)
                        && !CLAUSE_JOINS.contains(x)
                        && !PLACE_WORDS.contains(x)
                        && !opens_noun_phrase(x)
                        && !INDEFINITE_OPENERS.contains(x)
                })
                .take(3)
                .collect();
            if phrase.is_empty() || says_a_degree(&phrase) || is_surface(phrase[0]) {
                continue;
            }
            out.push(BarePhrase {
                phrase: phrase.join(" "),
                placed,
                pointed,
            });
        }
    }
    out
}

/// Marks that end a clause ("the brew pot is hot, go gently").
const CLAUSE_ENDS: [char; 6] = [',', ';', ':', '.', '!', '?'];

/// Words that join a clause of its own to a speed order ("the cot is occupied, so go slowly").
const CLAUSE_JOINS: &[&str] = &["so", "and", "because", "since", "as", "but"];

/// The clauses of `text`, as words: split at marks and at [`CLAUSE_JOINS`], none empty.
fn clauses(text: &str) -> Vec<Vec<String>> {
    let mut clauses: Vec<Vec<String>> = Vec::new();
    for part in text.split(CLAUSE_ENDS) {
        let mut clause = Vec::new();
        for word in words(part) {
            if CLAUSE_JOINS.contains(&word.as_str()) {
                clauses.push(std::mem::take(&mut clause));
            } else {
                clause.push(word);
            }
        }
        clauses.push(clause);
    }
    clauses.retain(|c| !c.is_empty());
    clauses
}

/// Whether `text` has a clause of its own about a thing that is there: one that begins with a
/// noun phrase and does not by itself ask a change of speed ("the brew pot is hot", in "the brew
/// pot is hot, go gently"). Its noun phrase names an object of the scene however loosely, as
/// people say what they see; "the unloading should be gentler" is the speed order itself.
pub fn speaks_of_a_thing_there(text: &str) -> bool {
    let clauses = clauses(text);
    clauses.len() > 1
        && clauses.iter().any(|c| {
            NOUN_PHRASE_OPENERS.contains(&c[0].as_str())
                && c.len() > 2
                && read_unworried(&c.join(" "), true).is_none_or(|r| !r.sense.is_speed())
        })
}

/// Words that point at a thing to heed without saying where the change is ("careful with the
/// blade", "mind the cart", "slow down for the calf", "there's a cot"), each a run of words.
const HEED_WORDS: &[&[&str]] = &[
    &["mind"],
    &["watch"],
    &["for"],
    &["with"],
    &["careful", "of"],
    &["beware", "of"],
    &["because", "of"],
    &["on", "account", "of"],
    &["due", "to"],
    &["theres"],
    &["there", "is"],
    &["there", "are"],
];

/// The noun phrases `text` points at with a word of heed ("the dough roller" in "careful of
/// the dough roller, ease off"): the words after the heed word and a determiner, up to a
/// function word or the end of the clause, three at most. Whether one names a thing and not an
/// act ("careful with the kneading") is WordNet's to say.
pub fn heeded_phrases(text: &str) -> Vec<String> {
    let mut phrases = Vec::new();
    for part in text.split(CLAUSE_ENDS) {
        let w = words(part);
        for i in 0..w.len() {
            let Some(heed) = HEED_WORDS.iter().find(|h| starts_with_run(&w[i..], h)) else {
                continue;
            };
            let k = i + heed.len();
            if !w.get(k).is_some_and(|x| opens_noun_phrase(x)) {
                continue;
            }
            let phrase: Vec<&str> = w[k + 1..]
                .iter()
                .map(String::as_str)
                .take_while(|x| !FUNCTION_WORDS.contains(x) && !CLAUSE_JOINS.contains(x))
                .take(3)
                .collect();
            if !phrase.is_empty() {
                phrases.push(phrase.join(" "));
            }
        }
    }
    phrases
}

/// Whether `word` opens a noun phrase: one of [`NOUN_PHRASE_OPENERS`] or an article.
fn opens_noun_phrase(word: &str) -> bool {
    NOUN_PHRASE_OPENERS.contains(&word) || matches!(word, "a" | "an")
}

/// Whether the words `w` begin with the run of words `run`.
pub(crate) fn starts_with_run(w: &[String], run: &[&str]) -> bool {
    w.len() >= run.len() && run.iter().zip(w).all(|(a, b)| a == b)
}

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
/// A letter typed three times or more for emphasis is typed once ("sooo slow", "waaay too
/// fast"), or twice where that spells a word of the table ("toooo fast").
pub fn words(text: &str) -> Vec<String> {
    let typed: Vec<String> = text
        .to_lowercase()
        .replace(['\'', '’'], "")
        .split(|c: char| !c.is_alphanumeric())
        .filter(|w| !w.is_empty())
        .map(unstretched)
        .collect();
    (0..typed.len()).map(|i| spelt_out(&typed, i)).collect()
}

/// Text-message spellings, as the words they stand for ("u r 2 fast" is "you are too fast").
const SHORTHAND: &[(&str, &str)] = &[
    ("u", "you"),
    ("r", "are"),
    ("ur", "youre"),
    ("teh", "the"),
    ("frm", "from"),
    ("dwn", "down"),
    ("fwd", "forward"),
    ("fwds", "forwards"),
    ("bwd", "backward"),
    ("bwds", "backwards"),
    ("abt", "about"),
    ("wld", "would"),
    ("cld", "could"),
];

/// Word `i` of `typed` spelt out: [`SHORTHAND`], a learner's "of" after a word of distance,
/// and "2" as "to" before a verb or a determiner ("closer 2 the cup", "u need 2 get closer")
/// or as "too" before other words ("2 fast", "2 much left"); a "2" before a unit or a number
/// stays a number ("2 cm").
fn spelt_out(typed: &[String], i: usize) -> String {
    let word = typed[i].as_str();
    if let Some((_, full)) = SHORTHAND.iter().find(|(short, _)| *short == word) {
        return full.to_string();
    }
    // A learner's "of" after a word of distance: "far of the cup" is "far from the cup",
    // "close of the cup" "close to the cup".
    let before = i.checked_sub(1).map(|k| typed[k].as_str());
    if word == "of" {
        return match before {
            Some("far" | "farther" | "further" | "away" | "distant") => "from",
            Some("close" | "closer" | "near" | "nearer" | "next") => "to",
            _ => word,
        }
        .to_string();
    }
    if word != "2" {
        return word.to_string();
    }
    let Some(next) = typed.get(i + 1).map(String::as_str) else {
        return word.to_string();
    };
    const TO_BEFORE: &[&str] = &[
        "the", "a", "an", "teh", "get", "go", "be", "stay", "keep", "move", "come", "make", "it",
        "its", "your", "my", "this", "that",
    ];
    let number_follows = next.chars().next().is_some_and(|c| c.is_ascii_digit())
        || crate::amount::is_unit_word(next)
        || matches!(
            next,
            "x" | "times" | "percent" | "of" | "or" | "and" | "more" | "less"
        );
    if TO_BEFORE.contains(&next) {
        "to".to_string()
    } else if number_follows {
        word.to_string()
    } else {
        "too".to_string()
    }
}

/// `word` with each run of three or more equal letters cut to one, or to two where that
/// spells a word of the table.
fn unstretched(word: &str) -> String {
    let cut = |keep: usize| {
        let mut out = String::new();
        let mut run = 0;
        let mut last = None;
        for c in word.chars() {
            run = if Some(c) == last { run + 1 } else { 1 };
            last = Some(c);
            if run <= keep || !c.is_alphabetic() {
                out.push(c);
            }
        }
        out
    };
    let twice = cut(2);
    if twice == word || !word.chars().any(char::is_alphabetic) {
        return word.to_string();
    }
    let known = |w: &str| {
        all_phrases().any(|p| p.text.split(' ').any(|x| x == w))
            || TOO.contains(&w)
            || MEASURES.contains(&w)
            || INTENSITY.iter().any(|(i, _)| i.split(' ').any(|x| x == w))
    };
    if known(&twice) { twice } else { cut(1) }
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
    /// The words that decided the sense: a phrase of the table, or a quantity with the word
    /// that changes it ("speed … down").
    pub cue: String,
    /// Whether a negation flipped it.
    pub negated: bool,
    /// Whether the words state a problem and the sense is its fix ("the route leans right" is
    /// left, "sooo slow" faster); a complaint phrase of the table ("too close to") says so
    /// itself.
    pub stated: bool,
}

/// `read "CUE"`, and ` as a complaint` when the sense is the fix for what the words state.
pub fn how_read(cue: &str, stated: bool) -> String {
    let complaint = if stated { " as a complaint" } else { "" };
    format!("read \"{cue}\"{complaint}")
}

/// Things a command can ask to change by an amount, with the sense of more of it: "bring the
/// speed down", "give the cup more room", "less altitude", "too much room around the cup".
pub const QUANTITIES: &[(&str, Sense)] = &[
    ("speed", Faster),
    ("velocity", Faster),
    ("pace", Faster),
    ("tempo", Faster),
    ("throttle", Faster),
    ("gas", Faster),
    ("distance", Away),
    ("gap", Away),
    ("space", Away),
    ("room", Away),
    ("clearance", Away),
    ("margin", Away),
    ("buffer", Away),
    ("separation", Away),
    ("spacing", Away),
    ("height", UP),
    ("altitude", UP),
    ("elevation", UP),
];

/// Quantities people type that the generator does not write ("dist to the cup smaller",
/// "too much daylight between the path and the cup").
const READ_ONLY_QUANTITIES: &[(&str, Sense)] = &[
    ("dist", Away),
    ("daylight", Away),
    ("detour", Away),
    ("berth", Away),
    ("standoff", Away),
    // A machinist's word for speed: "drop the feed rate near the cup".
    ("rate", Faster),
    ("feedrate", Faster),
    // How long the motion takes: more of it is slower ("shorten the cycle time"); "time" only
    // in such a compound ([`TIME_KINDS`]), since "this time, go left" changes nothing.
    ("time", Slower),
    ("duration", Slower),
    ("runtime", Slower),
    // Console shorthand ("v", "vel" and "feed" are read as speed by [`notation`]): "dial the
    // override down", "tighten the envelope", "shrink the keep-out radius".
    ("override", Faster),
    ("envelope", Away),
    ("radius", Away),
];

/// Words before "time" that make it how long the motion takes ("cycle time", "run time").
const TIME_KINDS: &[&str] = &[
    "cycle",
    "run",
    "travel",
    "execution",
    "total",
    "lap",
    "transit",
    "motion",
    "trip",
    "completion",
    "traversal",
];

/// Every quantity the reader knows: [`QUANTITIES`] and [`READ_ONLY_QUANTITIES`].
fn quantities() -> impl Iterator<Item = &'static (&'static str, Sense)> + Clone {
    QUANTITIES.iter().chain(READ_ONLY_QUANTITIES)
}

/// Whether `word` names a quantity a command changes ("speed", "gap") or a side of the scene
/// ("front"): after "the" it is not an object.
pub fn is_quantity_or_side(word: &str) -> bool {
    quantities().any(|(q, _)| *q == word) || SIDES.iter().any(|(s, _)| *s == word)
}

/// Words that ask for more of a quantity ("raise the speed", "more room").
pub const MORE_WORDS: &[&str] = &[
    "more", "up", "raise", "increase", "boost", "bump", "higher", "add", "extra", "widen",
    "bigger", "larger", "greater", "plenty", "lots", "maximum", "max", "full", "gain", "grow",
    "expand", "double", "high", "enlarge", "ramp", "large", "big", "wide", "huge", "longer",
    "great", "maximise", "maximize", "open", "lengthen", "extend", "inflate",
];

/// Words that ask for less of a quantity ("bring the speed down", "less room").
pub const LESS_WORDS: &[&str] = &[
    "less", "down", "lower", "reduce", "cut", "decrease", "drop", "smaller", "narrow", "tighten",
    "shrink", "minimum", "min", "lessen", "limit", "off", "back", "fewer", "trim", "lose", "low",
    "tone", "dial", "relax", "ease", "slacken", "close", "shave", "half", "halve", "small", "tiny",
    "gentler", "calmer", "shorter", "minimise", "minimize", "shorten", "derate", "deflate",
];

/// Words before a plain phrase that make it a complaint ("too far to the front" means back).
const TOO: &[&str] = &["too", "overly", "excessively"];

/// Words that make a closer phrase right after them a complaint: "nearly touching the cup",
/// "the arm almost clips the cup" say it is too close.
const ALMOST: &[&str] = &["nearly", "almost", "practically", "virtually"];

/// Verbs of contact: an order in their plain form ("brush past the cup" is closer), a
/// description of a robot too close in any other ("it keeps bumping into the cup", "the arm
/// clips the cup").
const CONTACT_VERBS: &[&str] = &[
    "touch", "clip", "scrape", "bump", "knock", "rub", "brush", "graze", "hit", "scratch", "nick",
    "smack",
];

/// Adjectives right before a distance quantity that ask for enough of it ("keep a good
/// distance", "a safe margin").
const AMPLE: &[&str] = &[
    "good",
    "safe",
    "decent",
    "generous",
    "ample",
    "healthy",
    "comfortable",
    "respectable",
    "sensible",
    "reasonable",
    "proper",
    "respectful",
];

/// Verbs that describe where a path lies ("the route leans right", "it sits too far left").
const LEAN_VERBS: &[&str] = &[
    "lean", "veer", "pull", "tilt", "skew", "list", "sit", "hang", "sag", "stray", "wander",
    "bias", "edge", "drift", "bend", "curve", "swing", "swerve", "bulge", "bow", "arc", "swoop",
    "dip", "dive", "hug", "favour", "favor", "poke", "jut", "protrude",
];

/// Nouns a description of where the path lies may be about ("the whole route leans right").
const PATH_NOUNS_SAID: &[&str] = &[
    "route",
    "path",
    "trajectory",
    "arm",
    "drone",
    "line",
    "motion",
    "thing",
    "run",
];

/// Words that may open a description before its subject ("well, it crawls", "i think it …").
const OPENERS: &[&str] = &[
    "ok",
    "okay",
    "well",
    "so",
    "hey",
    "look",
    "honestly",
    "but",
    "and",
    "now",
    "robot",
    "man",
    "oh",
    "wow",
    "ugh",
    "hmm",
    "i",
    "think",
    "feel",
    "guess",
    "reckon",
    "seriously",
    "dude",
    "yeah",
    "no",
];

/// Adjectives that say how much of a quantity there is ("a huge gap", "the speed is high"):
/// said of what the robot does, they are a complaint.
const STATE_WORDS: &[&str] = &[
    "big", "bigger", "large", "larger", "huge", "wide", "wider", "great", "greater", "high",
    "higher", "long", "longer", "massive", "enormous", "small", "smaller", "tiny", "low", "lower",
    "narrow", "short", "shorter",
];

/// Verbs by which a subject has an amount ("you leave a huge gap", "it keeps a small margin").
const HAVING_VERBS: &[&str] = &[
    "leave", "have", "keep", "give", "allow", "get", "put", "hold",
];

/// Words before a subject that make what follows a request or a condition, not a description
/// ("could you …", "make sure you are …", "when you are …").
const REQUESTS: &[&str] = &[
    "could",
    "can",
    "would",
    "will",
    "please",
    "want",
    "need",
    "like",
    "make",
    "sure",
    "should",
    "must",
    "try",
    "let",
    "lets",
    "if",
    "when",
    "while",
    "whenever",
    "once",
    "until",
    "wish",
    "hope",
    "prefer",
    "rather",
    "certain",
    "ensure",
    "guarantee",
];

/// Words before a quantity that make its state wished for ("make sure the pace is low").
const WISHES: &[&str] = &[
    "sure",
    "certain",
    "ensure",
    "guarantee",
    "want",
    "wish",
    "prefer",
    "like",
    "need",
];

/// Adjectives right before a speed quantity that ask for less of it ("a safe speed").
const CAUTIOUS: &[&str] = &[
    "safe",
    "careful",
    "gentle",
    "moderate",
    "sensible",
    "reasonable",
    "modest",
    "calm",
    "slow",
];

/// Words that deny what follows in a statement as well as in an order: "the gap isn't small
/// enough", "you never come close enough to the cup", "it doesn't go far enough left".
const DENIALS: &[&str] = &[
    "not", "never", "isnt", "arent", "wasnt", "werent", "doesnt", "didnt", "dont", "aint",
    "hardly", "barely",
];

/// Negated modal verbs, which deny the predicate after them ("it wouldn't hurt to …").
const NEGATED_MODALS: &[&str] = &[
    "wouldnt", "couldnt", "wont", "cant", "cannot", "shouldnt", "mustnt",
];

/// Whether a word of [`DENIALS`] comes before word `at`.
fn denied(w: &[String], at: usize) -> bool {
    w[..at].iter().any(|x| DENIALS.contains(&x.as_str()))
}

/// Adjectives of a quantity's scale that are not in [`MORE_WORDS`]: "the pace isn't brisk
/// enough" asks for more of it.
const HIGH_ON_SCALE: &[&str] = &[
    "fast", "quick", "brisk", "rapid", "speedy", "swift", "lively", "far", "roomy", "generous",
    "long",
];

/// Adjectives of a quantity's scale that are not in [`LESS_WORDS`] or [`CAUTIOUS`]: "the gap
/// isn't tight enough" asks for less of it.
const LOW_ON_SCALE: &[&str] = &[
    "slow",
    "tight",
    "near",
    "snug",
    "leisurely",
    "relaxed",
    "short",
];

/// Speed verbs that say how to move by a small amount when a direction follows ("inch the
/// route forward"); near an object they stay speed ("creep near the cup").
const MANNER_VERBS: &[&str] = &["inch", "creep", "ease"];

/// Motion verbs in the past: before "within …" they report how close the robot came ("that
/// came within a whisker of the cup"), they do not ask for it.
const PAST_MOTION: &[&str] = &[
    "came", "went", "got", "passed", "ran", "drove", "flew", "moved", "swung", "strayed",
    "wandered", "drifted", "veered",
];

/// Who such a report is about ("you", "that", "the arm").
const REPORTERS: &[&str] = &[
    "you", "it", "that", "this", "we", "robot", "arm", "drone", "tool", "gripper", "path", "route",
];

/// Verbs whose particle ("up", "down") changes a quantity after it ("bump up the standoff").
const PARTICLE_VERBS: &[&str] = &[
    "bump", "crank", "ramp", "jack", "ratchet", "kick", "knock", "turn", "dial", "tone", "wind",
];

/// Stretches of a path a sentence may be about ("the stretch by the cup crawls").
const SECTIONS: &[&str] = &[
    "part", "bit", "stretch", "section", "segment", "portion", "leg", "pass", "approach",
];

/// Words that count a measure ("a few inches", "an inch").
const COUNTS: &[&str] = &[
    "a", "an", "few", "couple", "several", "one", "two", "three", "four", "five", "some", "many",
];

/// Words that negate only the phrase right after them ("no hurry", "less rushing").
const CLOSE_NEGATORS: &[&str] = &["no", "less", "without", "nor"];

/// Sides of a scene: "toward the front" is a direction, not an object.
const SIDES: &[(&str, Dir)] = &[
    ("front", Dir::Front),
    ("back", Dir::Back),
    ("rear", Dir::Back),
    ("left", Dir::Left),
    ("right", Dir::Right),
    ("top", Dir::Up),
    ("bottom", Dir::Down),
    ("ground", Dir::Down),
    ("floor", Dir::Down),
    ("ceiling", Dir::Up),
];

/// Hedges between a subject and what it says ("you're a touch far from the cup", "it's kind
/// of slow").
const HEDGES: &[&str] = &[
    "a", "touch", "tad", "bit", "little", "smidge", "smidgen", "kind", "sort", "of", "kinda",
    "sorta",
];

/// Words of degree between a subject and what it says ("you're miles away from the cup").
const MEASURES: &[&str] = &[
    "miles", "way", "far", "so", "really", "very", "quite", "pretty", "rather", "much", "still",
    "super", "always", "just",
];

/// Words after which "right" means "just" ("right next to", "right by"), not a side.
const AFTER_JUST: &[&str] = &[
    "up",
    "by",
    "past",
    "there",
    "here",
    "in",
    "on",
    "at",
    "over",
    "through",
    "around",
    "beside",
    "near",
    "into",
    "along",
    "alongside",
    "away",
    "now",
    "behind",
    "across",
    "under",
    "against",
    "toward",
    "towards",
    "to",
    "close",
    "above",
    "below",
    "onto",
];

/// Who a sentence is about when it describes what the robot does ("you are speeding", "it
/// crawls"): the words a state complaint starts with, after an opener at most.
const SUBJECTS: &[&[&str]] = &[
    &["youve"],
    &["weve"],
    &["you", "are"],
    &["youre"],
    &["you"],
    &["it", "is"],
    &["its"],
    &["it"],
    &["we", "are"],
    &["were"],
    &["this", "is"],
    &["thats"],
    &["that", "is"],
    // Hedged: "that seems rather close to the cup", "it looks a bit slow".
    &["that", "seems"],
    &["it", "seems"],
    &["this", "seems"],
    &["you", "seem"],
    &["that", "looks"],
    &["it", "looks"],
    &["this", "looks"],
    &["you", "look"],
    &["that", "feels"],
    &["it", "feels"],
    &["this", "feels"],
    // Reports of what it did: "you were within an inch of the cup", "that was close to the
    // cup", "that pass came right up against the cup".
    &["you", "were"],
    &["it", "was"],
    &["that", "was"],
    &["that", "pass", "was"],
    &["that", "pass"],
    &["that", "run", "was"],
    &["that", "run"],
    &["we", "were"],
    &["the", "robot", "is"],
    &["the", "robot", "was"],
    &["the", "robot"],
    &["the", "path", "is"],
    &["the", "path", "was"],
    // The robot's parts: "the tool dawdles past the cup", "the gripper is too fast".
    &["the", "arm", "is"],
    &["the", "arm"],
    &["the", "gripper", "is"],
    &["the", "gripper"],
    &["the", "tool", "is"],
    &["the", "tool"],
    &["the", "drone", "is"],
    &["the", "drone"],
    &["the", "end", "effector", "is"],
    &["the", "end", "effector"],
];

/// The stem of each word, so "crawling", "crawls" and "crawl" read alike.
fn stems(words: &[String]) -> Vec<String> {
    static STEMMER: std::sync::OnceLock<rust_stemmers::Stemmer> = std::sync::OnceLock::new();
    let stemmer =
        STEMMER.get_or_init(|| rust_stemmers::Stemmer::create(rust_stemmers::Algorithm::English));
    // "nearly" means almost, not near.
    words
        .iter()
        .map(|w| match w.as_str() {
            "nearly" => w.clone(),
            _ => stemmer.stem(w).into_owned(),
        })
        .collect()
}

fn stem_list(list: &[&str]) -> Vec<String> {
    stems(&list.iter().map(|w| w.to_string()).collect::<Vec<_>>())
}

/// The stems of the word lists the reader compares stems with, made once.
struct Stemmed {
    more: Vec<String>,
    less: Vec<String>,
    speed_verbs: Vec<String>,
    contact_verbs: Vec<String>,
    having_verbs: Vec<String>,
    lean_verbs: Vec<String>,
    disliked: Vec<String>,
    passing_negation: Vec<String>,
    wish_frames: Vec<String>,
    harm_by_motion: Vec<String>,
    harm_by_touch: Vec<String>,
    harmful_touches: Vec<String>,
    harmful_passes: Vec<String>,
    harm_to_the_speaker: Vec<String>,
    safe_to_touch: Vec<String>,
    safe_in_a_pass: Vec<String>,
}

fn stemmed() -> &'static Stemmed {
    static LISTS: std::sync::OnceLock<Stemmed> = std::sync::OnceLock::new();
    LISTS.get_or_init(|| Stemmed {
        more: stem_list(MORE_WORDS),
        less: stem_list(LESS_WORDS),
        speed_verbs: stem_list(SPEED_VERBS),
        contact_verbs: stem_list(CONTACT_VERBS),
        having_verbs: stem_list(HAVING_VERBS),
        lean_verbs: stem_list(LEAN_VERBS),
        disliked: stem_list(DISLIKED),
        passing_negation: stem_list(PASSING_NEGATION),
        wish_frames: stem_list(WISH_FRAMES),
        harm_by_motion: stem_list(HARM_BY_MOTION),
        harm_by_touch: stem_list(HARM_BY_TOUCH),
        harmful_touches: stem_list(HARMFUL_TOUCHES),
        harmful_passes: stem_list(HARMFUL_PASSES),
        harm_to_the_speaker: stem_list(HARM_TO_THE_SPEAKER),
        safe_to_touch: stem_list(SAFE_TO_TOUCH),
        safe_in_a_pass: stem_list(SAFE_IN_A_PASS),
    })
}

enum Token {
    Phrase(&'static Phrase),
    Negator,
    Intensity(f64),
}

/// The table's entries, longest first: phrases as stemmed word lists, negators and intensity
/// words as they are spelt ("marginally" is not "margin").
fn entries() -> &'static [(Vec<String>, Token)] {
    static ENTRIES: std::sync::OnceLock<Vec<(Vec<String>, Token)>> = std::sync::OnceLock::new();
    ENTRIES.get_or_init(|| {
        let split = |t: &str| t.split(' ').map(String::from).collect::<Vec<_>>();
        let mut out: Vec<(Vec<String>, Token)> = Vec::new();
        for p in all_phrases() {
            out.push((stems(&split(p.text)), Token::Phrase(p)));
        }
        for n in NEGATORS {
            out.push((split(n), Token::Negator));
        }
        for (w, s) in INTENSITY {
            out.push((split(w), Token::Intensity(*s)));
        }
        out.sort_by_key(|(w, _)| std::cmp::Reverse(w.len()));
        out
    })
}

/// Words of the table's phrases that say nothing about a change on their own.
const FUNCTION_WORDS: &[&str] = &[
    "the", "a", "an", "to", "of", "on", "in", "at", "by", "past", "around", "from", "for", "it",
    "its", "you", "your", "me", "my", "we", "our", "us", "is", "are", "be", "get", "go", "keep",
    "stay", "make", "do", "so", "as", "with", "and", "or", "that", "this", "there", "here", "up",
    "down", "over", "out", "off", "into", "through", "when", "while", "way", "put", "take", "give",
    "let", "bit", "little",
];

/// Whether the command has a word the table uses to ask for a change (a stem of a phrase word
/// that is not a function word, a quantity, a word that changes one, or a side). A command
/// with none ("hello", "asdf", "thanks") is far from everything latte was built to read: a
/// guess by similarity or by the model's intent head is not made on it.
pub fn has_change_word(text: &str) -> bool {
    words(&notation::plain_words(text).0)
        .iter()
        .any(|w| is_change_word(w))
}

/// Whether a word (in any of its [`word_forms`]) is one the table uses to ask for a change
/// (see [`has_change_word`]).
fn is_change_word(word: &str) -> bool {
    word_forms(word).iter().any(|f| vocabulary().contains(f))
}

/// Whether a word's own stem is in the table's vocabulary: not a word formed from one, so
/// "heighten" (from "height", not a change itself) is not.
fn is_table_word(word: &str) -> bool {
    vocabulary().contains(&stems(&[word.to_string()])[0])
}

/// The stems of the words the table uses to ask for a change, with the [`word_forms`] they
/// make (see [`has_change_word`]).
fn vocabulary() -> &'static std::collections::HashSet<String> {
    static VOCABULARY: std::sync::OnceLock<std::collections::HashSet<String>> =
        std::sync::OnceLock::new();
    VOCABULARY.get_or_init(|| {
        // Not the words of attention alone ("mind", "watch"): read where they are phrases.
        all_phrases()
            .filter(|p| !is_attention(p))
            .flat_map(|p| p.text.split(' '))
            .chain(quantities().map(|(q, _)| *q))
            .chain(MORE_WORDS.iter().copied())
            .chain(LESS_WORDS.iter().copied())
            .chain(SIDES.iter().map(|(s, _)| *s))
            .filter(|w| !FUNCTION_WORDS.contains(w))
            .flat_map(word_forms)
            .collect()
    })
}

/// A word's stem and the stems of what it may be formed from: comparatives and adverbs of a
/// table word count as that word ("wider", "tighter", "tighten").
fn word_forms(word: &str) -> Vec<String> {
    let mut forms = vec![word.to_string()];
    for (suffix, base) in [("ier", "y"), ("er", ""), ("r", ""), ("ly", ""), ("en", "")] {
        if let Some(stem) = word.strip_suffix(suffix).filter(|s| s.len() >= 3) {
            forms.push(format!("{stem}{base}"));
        }
    }
    stems(&forms)
}

/// Reads a command with the table: the sense of its main phrase (speed phrases win, then
/// distance phrases when the command names an object, then directions), flipped by a negation
/// before a plain phrase, and the intensity; a statement that the robot is at a surface of the
/// room ([`away_from_a_surface`]) where no speed or distance is read. `None` when no phrase of
/// the table occurs.
pub fn read(text: &str, names_object: bool) -> Option<LexicalReading> {
    if names_object && let Some(worry) = worried_about_a_thing(text) {
        return Some(worry);
    }
    // The rest is read whole: "never mind the pace, the cup is bolted down" is a reassurance.
    // A guess by WordNet's synonyms from the rest alone ("the cup is an old one": "old ≈
    // hand-me-down") is weaker evidence than the whole command's reading.
    if let Some(rest) = after_an_aspect_set_aside(text)
        && let Some(reading) = read(&rest, names_object)
        && !reading.cue.contains('≈')
    {
        return Some(reading);
    }
    read_unworried(text, names_object)
}

/// Words that open a clause setting an aspect of the motion aside ("i don't care how slow it
/// is", "never mind the height", "don't bother slowing down"), as spelt by [`words`].
const SETTING_ASIDE: &[&[&str]] = &[
    &["i", "dont", "care"],
    &["i", "couldnt", "care", "less"],
    &["dont", "care"],
    &["who", "cares"],
    &["never", "mind"],
    &["nevermind"],
    &["forget"],
    &["forget", "about"],
    &["dont", "worry", "about"],
    &["dont", "bother"],
    &["dont", "fuss"],
    &["skip"],
    &["i", "dont", "mind"],
    &["ignore"],
    // Approving it or keeping it as it is: "i'm happy with the speed, …", "don't touch the
    // height, …"; "keep" and "leave" only with [`AS_IT_IS`] ("keep clear of the cup" is an order).
    &["im", "happy", "with"],
    &["i", "am", "happy", "with"],
    &["i", "like"],
    &["im", "fine", "with"],
    &["im", "satisfied", "with"],
    &["dont", "change"],
    &["dont", "alter"],
    &["dont", "touch"],
];

/// Words that keep what they follow as it is ("leave the speed as it is", "keep the height
/// alone"): after "keep" or "leave" they make a clause that sets an aspect aside.
const AS_IT_IS: &[&[&str]] = &[
    &["as", "it", "is"],
    &["as", "is"],
    &["alone"],
    &["the", "way", "it", "is"],
    &["where", "it", "is"],
    &["unchanged"],
];

/// Words of approval that end a clause about its subject ("the pace is spot on", "the
/// height's perfect"): the subject is set aside as [`NO_MATTER`]'s is.
const APPROVALS: &[&[&str]] = &[
    &["spot", "on"],
    &["perfect"],
    &["great"],
    &["just", "right"],
    &["right"],
];

/// Words that end a clause saying its subject is no matter ("the speed is fine", "the height
/// doesn't matter", "speed is not my concern").
const NO_MATTER: &[&[&str]] = &[
    &["is", "fine"],
    &["are", "fine"],
    &["is", "ok"],
    &["is", "okay"],
    &["is", "alright"],
    &["doesnt", "matter"],
    &["dont", "matter"],
    &["is", "not", "my", "concern"],
    &["isnt", "my", "concern"],
    &["is", "not", "the", "issue"],
    &["isnt", "the", "issue"],
    &["is", "not", "the", "problem"],
    &["isnt", "the", "problem"],
];

/// The rest of a command whose first clause sets an aspect of the motion aside: one that opens
/// with a word of not minding and names what it sets aside ([`SETTING_ASIDE`]: "never mind the
/// height, move left"; "never mind" alone takes back what came before), or says its subject is
/// no matter ([`NO_MATTER`]: "the pace is fine, it just needs to sit further right") or
/// approves it ([`APPROVALS`]: "the height's perfect, …"; "leave the speed as it is, …"). What is
/// set aside must be of the motion ([`names_an_aspect_of_the_motion`]): "don't worry about the
/// vase, it's plastic" sets a thing aside and says why. `None` when the command has no such
/// clause or nothing after it.
fn after_an_aspect_set_aside(text: &str) -> Option<String> {
    let parts = clauses(text);
    let (first, rest) = parts.split_first()?;
    if rest.is_empty() {
        return None;
    }
    let after_frame = SETTING_ASIDE.iter().find_map(|frame| {
        (first.len() > frame.len() && starts_with_run(first, frame) && first[frame.len()] != "it")
            .then(|| &first[frame.len()..])
    });
    let kept = ["keep", "leave"]
        .contains(&first[0].as_str())
        .then(|| ending_with(&first[1..], AS_IT_IS))
        .flatten();
    let set_aside = after_frame
        .or(kept)
        .or_else(|| ending_with(first, NO_MATTER))
        .map(<[String]>::to_vec)
        .or_else(|| approved_subject(first))?;
    names_an_aspect_of_the_motion(&set_aside).then(|| {
        rest.iter()
            .map(|clause| clause.join(" "))
            .collect::<Vec<_>>()
            .join(", ")
    })
}

/// The words of `clause` before one of `ends` that ends it; `None` when none does or nothing is
/// before it.
fn ending_with<'a>(clause: &'a [String], ends: &[&[&str]]) -> Option<&'a [String]> {
    ends.iter().find_map(|end| {
        let at = clause.len().checked_sub(end.len()).filter(|&at| at > 0)?;
        starts_with_run(&clause[at..], end).then(|| &clause[..at])
    })
}

/// The subject of a clause that approves it ([`APPROVALS`]): after "is" or "are" ("the pace is
/// spot on"), or with the "is" run into it ("the height's perfect", spelt "heights perfect"),
/// where the subject is one word of the motion or a quantity after "the", "its" or "your".
fn approved_subject(clause: &[String]) -> Option<Vec<String>> {
    let before = ending_with(clause, APPROVALS)?;
    if let Some(subject) = ending_with(before, &[&["is"], &["are"]]) {
        return Some(subject.to_vec());
    }
    match before {
        [det, noun] if ["the", "its", "your"].contains(&det.as_str()) => {
            let subject = vec![noun.strip_suffix('s')?.to_string()];
            names_an_aspect_of_the_motion(&subject).then_some(subject)
        }
        _ => None,
    }
}

/// Whether `words` name an aspect of the motion: a word of the motion or a quantity
/// ([`is_motion_word`], [`quantities`]: "the speed", "the distances"), or a change read from
/// them alone ("how slow it is", "being careful").
fn names_an_aspect_of_the_motion(words: &[String]) -> bool {
    words.iter().any(|w| {
        let singular = w.strip_suffix('s').unwrap_or(w);
        [w.as_str(), singular]
            .iter()
            .any(|w| is_motion_word(w) || quantities().any(|(q, _)| q == w))
    }) || read_unworried(&words.join(" "), true).is_some()
}

/// What a fast pass does to a thing, or the air and shaking it stirs ("the jug spills at the
/// slightest jolt", "any draught and the card tower goes over"): a worry about it asks to go
/// slower near the thing.
const HARM_BY_MOTION: &[&str] = &[
    "spill",
    "slosh",
    "splash",
    "brim",
    "brimming",
    "overflow",
    "wobble",
    "wobbly",
    "rattle",
    "jiggle",
    "jitter",
    "tremble",
    "quiver",
    "shudder",
    "sway",
    "swing",
    "flutter",
    "shake",
    "shaky",
    "jolt",
    "jostle",
    "vibration",
    "vibrate",
    "draught",
    "draft",
    "gust",
    "breeze",
    "wind",
    "blur",
    "startle",
    "skittish",
    "jumpy",
    "wake",
    "disturb",
    "sudden",
    "puff",
    "waft",
    "ripple",
];

/// What a touch does to a thing, or what makes touching it harm ("one knock and the vase is
/// ruined", "the kettle is still scalding", "the frame cost a fortune"): a worry about it asks
/// to keep further from the thing.
const HARM_BY_TOUCH: &[&str] = &[
    "ruin",
    "wreck",
    "break",
    "broken",
    "breakable",
    "shatter",
    "splinter",
    "smash",
    "crack",
    "dent",
    "scratch",
    "scuff",
    "chip",
    "damage",
    "mark",
    "smudge",
    "smear",
    "stain",
    "bruise",
    "burn",
    "hot",
    "scald",
    "scalding",
    "sizzle",
    "boiling",
    "searing",
    "sharp",
    "razor",
    "jagged",
    "spike",
    "spiky",
    "prickly",
    "thorn",
    "barbed",
    "shock",
    "electrified",
    "spark",
    "wet",
    "tacky",
    "sticky",
    "priceless",
    "irreplaceable",
    "precious",
    "valuable",
    "expensive",
    "cost",
    "worth",
    "heirloom",
    "antique",
    "fragile",
    "delicate",
    "brittle",
    "flimsy",
    "collapse",
    "topple",
    "pieces",
];

/// Touches that harm, said as what befalls the thing ("if the vase gets bumped", "one knock
/// and …"); as orders ("brush past the cup") they are read as they stand.
const HARMFUL_TOUCHES: &[&str] = &[
    "knock", "bump", "touch", "finger", "graze", "brush", "tap", "poke", "scrape", "nick", "nudge",
    "hit", "clip", "jab", "prod",
];

/// What a harmful touch would bring on the speaker ("if you knock the cup over i'll be
/// furious"): with one, a touch alone is a worry; without, a touch may be wanted ("it's ok to
/// brush the laptop") or a degree ("a touch").
const HARM_TO_THE_SPEAKER: &[&str] = &[
    "furious",
    "trouble",
    "angry",
    "mad",
    "livid",
    "kill",
    "fired",
    "sacked",
    "sack",
    "blame",
    "pay",
    "disaster",
    "nightmare",
    "dead",
    "lawsuit",
    "sue",
];

/// A fast pass, said as what harms the thing ("the jug sloshes when you whip past").
const HARMFUL_PASSES: &[&str] = &[
    "rush", "fast", "speed", "zip", "dash", "whip", "zoom", "race", "hurtle", "whoosh", "shoot",
    "tear", "hurry", "fly", "barrel", "charge",
];

/// Words saying a touch does a thing no harm, said of it after its verb ("the crate is sturdy",
/// "the bin is only cardboard", "the kettle has cooled"): a reassurance about it lets the path
/// come closer. Before the verb they are part of its name ("the foam cup is too close").
const SAFE_TO_TOUCH: &[&str] = &[
    "sturdy",
    "tough",
    "robust",
    "unbreakable",
    "indestructible",
    "shatterproof",
    "durable",
    "rugged",
    "hardy",
    "rubber",
    "foam",
    "cardboard",
    "plastic",
    "cheap",
    "junk",
    "scrap",
    "disposable",
    "replaceable",
    "expendable",
    "worthless",
    "cool",
    "cold",
    "dry",
    "blunt",
    "insulated",
];

/// Words saying a fast pass does a thing no harm, said of it after its verb ("the jug is
/// empty", "the lamp is bolted down", "the jar has a lid on"): a reassurance about it lets the
/// robot go faster near the thing.
const SAFE_IN_A_PASS: &[&str] = &[
    "empty",
    "drained",
    "sealed",
    "lid",
    "lidded",
    "capped",
    "corked",
    "stoppered",
    "bolted",
    "clamped",
    "screwed",
    "anchored",
    "strapped",
    "fastened",
    "secured",
    "secure",
    "nailed",
    "wedged",
    "tethered",
    "weighted",
    "steady",
    "stable",
    "stationary",
    "immovable",
];

/// Words after a harm that dismiss it ("a dent doesn't matter", "bumping it is fine", "nobody
/// cares if it gets knocked"), as spelt by [`words`].
const HARM_DISMISSALS: &[&[&str]] = &[
    &["doesnt", "matter"],
    &["dont", "matter"],
    &["wont", "matter"],
    &["wouldnt", "matter"],
    &["no", "big", "deal"],
    &["not", "a", "big", "deal"],
    &["no", "problem"],
    &["not", "a", "problem"],
    &["no", "harm"],
    &["harmless"],
    &["nobody", "cares"],
    &["no", "one", "cares"],
    &["who", "cares"],
    &["dont", "care"],
    &["doesnt", "care"],
    &["no", "worries"],
    &["is", "fine"],
    &["its", "fine"],
    &["thats", "fine"],
    &["be", "fine"],
    &["are", "fine"],
    &["is", "ok"],
    &["is", "okay"],
    &["its", "ok"],
    &["its", "okay"],
    &["is", "alright"],
];

/// Words after which what a clause says is said of its subject ("the jug *is* empty", "the
/// kettle *has* cooled", "the crate is *made* of cardboard", "the shelf *isn't* stable").
const PREDICATE_MARKERS: &[&str] = &[
    "is", "are", "was", "were", "be", "been", "being", "has", "have", "had", "feels", "feel",
    "seems", "looks", "stays", "remains", "sits", "made", "got", "gets", "isnt", "arent", "wasnt",
    "werent", "hasnt",
];

/// Which kinds of word of harm, or of its absence, a run of stems holds (see [`harm_in`]).
#[derive(Clone, Copy, Default)]
struct HarmWords {
    /// [`HARM_BY_MOTION`].
    by_motion: bool,
    /// [`HARM_BY_TOUCH`].
    by_touch: bool,
    /// [`HARMFUL_TOUCHES`].
    touch: bool,
    /// [`HARMFUL_PASSES`].
    pass: bool,
    /// [`HARM_TO_THE_SPEAKER`].
    to_the_speaker: bool,
    /// [`SAFE_TO_TOUCH`].
    safe_to_touch: bool,
    /// [`SAFE_IN_A_PASS`].
    safe_in_a_pass: bool,
}

impl HarmWords {
    fn any(self) -> bool {
        self.by_motion
            || self.by_touch
            || self.touch
            || self.pass
            || self.safe_to_touch
            || self.safe_in_a_pass
    }
}

/// The words of harm among `word_stems`, the stems of some words ("spills", "jostled").
fn harm_in(word_stems: &[String]) -> HarmWords {
    let lists = stemmed();
    let mut harm = HarmWords::default();
    for s in word_stems {
        harm.by_motion |= lists.harm_by_motion.contains(s);
        harm.by_touch |= lists.harm_by_touch.contains(s);
        harm.touch |= lists.harmful_touches.contains(s);
        harm.pass |= lists.harmful_passes.contains(s);
        harm.to_the_speaker |= lists.harm_to_the_speaker.contains(s);
        harm.safe_to_touch |= lists.safe_to_touch.contains(s);
        harm.safe_in_a_pass |= lists.safe_in_a_pass.contains(s);
    }
    harm
}

/// What one statement clause says of harm to a thing (see [`harm_said`]).
#[derive(Clone, Copy, Default)]
struct HarmSaid {
    /// A word of harm after "don't", "never" or "not" that may be an order.
    forbidden: bool,
    worry_by_motion: bool,
    worry_by_touch: bool,
    no_harm_by_motion: bool,
    no_harm_by_touch: bool,
}

/// What a statement clause says of harm to a thing: each word of harm is a worry unless it is
/// denied — a denial said of the thing before it ("won't break", "nothing can scratch it",
/// "is not hot"), one just after it ("a knock won't hurt", "wind can't move it") or a
/// dismissal in the clause ("a dent doesn't matter") — and then a reassurance; "don't",
/// "never" or another "not" before it may be an order ("i don't care how, just don't scratch
/// the X") and leave the clause unread. A word of no harm said of the thing ("is sturdy", "is
/// empty") is a reassurance, and a worry when undone ("isn't stable", "has no lid"); in its
/// "-ing" form it says no state yet ("the glue is still drying"). A touch is a worry only with
/// a harm to the speaker in the command, and a reassurance only when dismissed or denied after
/// it: "nothing may touch the X" forbids.
fn harm_said(
    clauses: &[Vec<String>],
    clause_stems: &[Vec<String>],
    speaker_harmed: bool,
) -> HarmSaid {
    let mut said = HarmSaid::default();
    for (clause, stemmed) in clauses.iter().zip(clause_stems) {
        harm_said_in(clause, stemmed, speaker_harmed, &mut said);
    }
    said
}

/// [`harm_said`] of one clause and its stems, added to `said`.
fn harm_said_in(clause: &[String], stemmed: &[String], speaker_harmed: bool, said: &mut HarmSaid) {
    let dismissed = dismissal_in(clause).is_some();
    // The clause's verb, and the first word before it that names the path or its motion.
    let verb_at = clause
        .iter()
        .position(|w| PREDICATE_MARKERS.contains(&w.as_str()))
        .unwrap_or(clause.len());
    let motion_word_at = clause[..verb_at].iter().position(|w| is_motion_word(w));
    let opens_with_nothing = [
        &["nothing"][..],
        &["theres", "nothing"],
        &["there", "is", "nothing"],
    ]
    .iter()
    .any(|run| starts_with_run(clause, run));
    for k in 0..clause.len() {
        let word = harm_in(std::slice::from_ref(&stemmed[k]));
        let before = |j: usize| clause[..k].iter().rev().nth(j).map(String::as_str);
        // The negation may stand before a verb that links it to the word ("won't be
        // damaged", "isn't going to spill", "nothing to spill").
        let at = if before(0) == Some("to") && before(1) == Some("going") {
            2
        } else if matches!(
            before(0),
            Some("be" | "get" | "ever" | "easily" | "will" | "would" | "can" | "could" | "to")
        ) {
            1
        } else {
            0
        };
        // "nothing in it can spill", "there's nothing in the cup to spill": the clause's
        // subject denies the harm however far before it, behind a modal or "to" ("nothing
        // must touch it" forbids).
        let nothing_said = opens_with_nothing
            && matches!(
                before(0),
                Some("can" | "could" | "will" | "would" | "to" | "ever" | "get" | "be")
            );
        let denied_before = nothing_said || denies_of_the_thing(before(at), before(at + 1));
        let forbidden_before = !denied_before && negates(before(at));
        // After the verb a word is said of the thing; before it, it is the subject, and a
        // denial after it is said of the harm ("dents don't show", "a knock won't hurt"), where
        // after "the vase is fragile" it begins an order ("… don't touch it").
        let of_the_thing = verb_at < k;
        // What is said of the path or its motion ("near the X the pace should be steady") is an
        // order about the motion, not a reassurance about a thing.
        let of_the_motion = motion_word_at.is_some_and(|at| at < k);
        let denied_after = !of_the_thing
            && clause[k + 1..].iter().take(2).any(|w| {
                matches!(
                    w.as_str(),
                    "wont"
                        | "cant"
                        | "cannot"
                        | "couldnt"
                        | "wouldnt"
                        | "never"
                        | "dont"
                        | "doesnt"
                        | "didnt"
                )
            });
        if word.by_motion || word.by_touch {
            let denied = denied_before || denied_after || dismissed;
            said.forbidden |= forbidden_before;
            let worry = !denied && !forbidden_before;
            said.worry_by_motion |= word.by_motion && worry;
            said.worry_by_touch |= word.by_touch && worry;
            said.no_harm_by_motion |= word.by_motion && denied && !of_the_motion;
            said.no_harm_by_touch |= word.by_touch && denied && !of_the_motion;
        } else if word.touch {
            said.worry_by_touch |= speaker_harmed && !(denied_after || dismissed);
            said.no_harm_by_touch |= (denied_after || dismissed) && !of_the_motion;
        }
        if of_the_thing && !clause[k].ends_with("ing") {
            let undone = negates(before(at))
                || matches!(before(0), Some("no" | "without" | "loose" | "missing"));
            said.worry_by_motion |= word.safe_in_a_pass && undone;
            said.worry_by_touch |= word.safe_to_touch && undone;
            said.no_harm_by_motion |= word.safe_in_a_pass && !undone && !of_the_motion;
            said.no_harm_by_touch |= word.safe_to_touch && !undone && !of_the_motion;
        }
    }
}

/// Whether `word` names the path or its motion ([`KEPT_THINGS`]: "speed", "path",
/// "everything").
fn is_motion_word(word: &str) -> bool {
    static MOTION: std::sync::OnceLock<regex::Regex> = std::sync::OnceLock::new();
    MOTION
        .get_or_init(|| {
            regex::Regex::new(&format!(r"^(?:{KEPT_THINGS})$")).expect("the pattern is valid")
        })
        .is_match(word)
}

/// Words that deny what follows as said of a thing ("won't break", "isn't fragile", "nothing
/// can scratch it"); "not" does when it follows a verb ([`denies_of_the_thing`]).
const DENIALS_OF_A_THING: &[&str] = &[
    "wont", "cant", "cannot", "isnt", "arent", "wasnt", "werent", "doesnt", "wouldnt", "couldnt",
    "didnt", "hardly", "rarely", "nothing",
];

/// Whether `word`, with `before` the word before it, denies what follows as said of a thing
/// ([`DENIALS_OF_A_THING`], "is not"), not as an order ("don't", "never").
fn denies_of_the_thing(word: Option<&str>, before: Option<&str>) -> bool {
    match word {
        Some("not") => matches!(
            before,
            Some("is" | "are" | "was" | "were" | "will" | "would" | "can" | "could" | "does")
        ),
        Some(w) => DENIALS_OF_A_THING.contains(&w),
        None => false,
    }
}

/// Where in `clause` a harm is dismissed ([`HARM_DISMISSALS`]): the dismissal's words.
/// A dismissal by "fine" or "ok" ends its clause: "the X is fine china" is none.
fn dismissal_in(clause: &[String]) -> Option<&'static [&'static str]> {
    HARM_DISMISSALS.iter().copied().find(|d| {
        let at_end_only = matches!(d.last(), Some(&("fine" | "ok" | "okay" | "alright")));
        clause.windows(d.len()).enumerate().any(|(i, w)| {
            w.iter().zip(d.iter()).all(|(a, b)| a == b)
                && (!at_end_only || i + d.len() == clause.len())
        })
    })
}

/// A worry about a thing said as a plain statement, with no change of its own, as its fix:
/// harm by a fast pass is slower near it ("the jug is brimming", "vibrations upset the scale"),
/// harm by a touch further from it ("one knock and the vase is ruined", "that lamp cost a
/// fortune", "if the bowl gets bumped, we're in trouble"). A reassurance, the harm denied or
/// its absence said ("the bowl won't break", "the jug is empty", "a scratch won't matter on
/// it"), is read the other way: closer to the thing, or faster near it; with both in one
/// command the worry is read. The worry decides what a touch or a pass in it would read as
/// ("the jug sloshes when you whip past" is no complaint of speed alone); a clause that asks a
/// change in other words ("the vase is fragile, slow down"), that opens as an order ("brush
/// past the cup", "don't rush by the jug"), says what the robot does ("you brush the cup", but
/// "you can't break it" is said of the thing) or opens with "it" ("it's touching the wall",
/// "it might be worth brushing the cup") is read as it stands. `None` when the command is no
/// such worry or reassurance.
fn worried_about_a_thing(text: &str) -> Option<LexicalReading> {
    let whole = words(text);
    // "Get cracking" is an order to hurry, not a crack.
    if whole
        .windows(2)
        .any(|w| matches!(w[0].as_str(), "get" | "getting") && w[1] == "cracking")
    {
        return None;
    }
    let whole_stems = stems(&whole);
    let in_whole = harm_in(&whole_stems);
    if !(in_whole.by_motion
        || in_whole.by_touch
        || in_whole.safe_to_touch
        || in_whole.safe_in_a_pass
        || (in_whole.touch && dismissal_in(&whole).is_some()))
        && !(in_whole.to_the_speaker && in_whole.touch)
    {
        return None;
    }
    let mut said = HarmSaid::default();
    let mut worry_cue = None;
    let mut reassurance_cue = None;
    let parts = clauses(text);
    let part_stems: Vec<Vec<String>> = parts.iter().map(|c| stems(c)).collect();
    // Each clause, then the whole command: a statement as a whole whose later clauses are not
    // ("the glass is full and it spills"), each clause's words read in their own clause.
    let passes = (0..parts.len())
        .map(|i| (&parts[i], &part_stems[i], i..i + 1))
        .chain([(&whole, &whole_stems, 0..parts.len())]);
    for (clause, stemmed, scope) in passes {
        let plain = read_unworried(&clause.join(" "), true);
        let first = clause[0].as_str();
        let dismissal = dismissal_in(clause);
        // "You can't break it" says what the thing is, not what the robot does.
        let said_of_the_thing = first == "you"
            && clause
                .get(1)
                .is_some_and(|w| matches!(w.as_str(), "cant" | "cannot" | "wont" | "couldnt"));
        let statement = said_of_the_thing
            || ((!is_change_word(first) || dismissal.is_some())
                && !matches!(
                    first,
                    "dont" | "do" | "please" | "just" | "try" | "stop" | "quit" | "never"
                        | "avoid" | "you" | "youre" | "we" | "were" | "your"
                        // The robot, or a subject that stands for nothing ("it might be …").
                        | "it" | "its" | "itll" | "itd" | "thats"
                )
                && !(opens_noun_phrase(first)
                    && clause
                        .get(1)
                        .is_some_and(|w| ROBOT_NOUNS.contains(&w.as_str()))));
        let here = if statement {
            harm_said(
                &parts[scope.clone()],
                &part_stems[scope],
                in_whole.to_the_speaker,
            )
        } else {
            HarmSaid::default()
        };
        let worry = here.worry_by_motion || here.worry_by_touch;
        let reassurance = here.no_harm_by_motion || here.no_harm_by_touch;
        // A guess by WordNet's synonyms ("falls ≈ descend" in "one nudge and the vase falls
        // to pieces"; "it's scalding" in another clause) asks nothing that outweighs what is
        // said of the thing, nor does a word of harm, of its absence or of its dismissal taken
        // for the change, nor a particle that ends such a word's phrase ("bolted down",
        // "flutter away"; but "swing wide" is read as it stands).
        let guess = plain.as_ref().is_some_and(|r| r.cue.contains('≈'));
        let harm_read = guess
            || plain.as_ref().is_some_and(|r| {
                let cue = stems(&words(&r.cue));
                let dismissal_stems = stems(
                    &dismissal
                        .unwrap_or_default()
                        .iter()
                        .map(|w| w.to_string())
                        .collect::<Vec<_>>(),
                );
                let after_harm = stemmed.windows(2).any(|w| {
                    harm_in(&w[..1]).any()
                        && matches!(
                            w[1].as_str(),
                            "out" | "over" | "down" | "off" | "up" | "in" | "away"
                        )
                        && cue.contains(&w[1])
                });
                harm_in(&cue).any() || after_harm || cue.iter().any(|c| dismissal_stems.contains(c))
            });
        if plain.is_some() && !guess && !((worry || reassurance) && harm_read) {
            return None;
        }
        if here.forbidden {
            return None;
        }
        said.worry_by_motion |= here.worry_by_motion;
        said.worry_by_touch |= here.worry_by_touch;
        said.no_harm_by_motion |= here.no_harm_by_motion;
        said.no_harm_by_touch |= here.no_harm_by_touch;
        if worry {
            worry_cue.get_or_insert_with(|| clause.join(" "));
            // "The crate will topple if you race past it": the pass does the harm.
            let h = harm_in(stemmed);
            said.worry_by_motion |= h.pass && !h.touch;
        } else if reassurance {
            reassurance_cue.get_or_insert_with(|| clause.join(" "));
        }
    }
    let (sense, cue, stated) = if let Some(cue) = worry_cue {
        (if said.worry_by_motion { Slower } else { Away }, cue, true)
    } else {
        let cue = reassurance_cue?;
        (
            if said.no_harm_by_motion {
                Faster
            } else {
                Toward
            },
            cue,
            false,
        )
    };
    Some(LexicalReading {
        sense,
        strength: 1.0,
        cue,
        negated: false,
        stated,
    })
}

/// Whether `word` denies what follows it, as said of a thing ([`DENIALS_OF_A_THING`]) or as an
/// order ("don't", "never", "not").
fn negates(word: Option<&str>) -> bool {
    word.is_some_and(|w| matches!(w, "not" | "never" | "dont") || DENIALS_OF_A_THING.contains(&w))
}

/// [`read`] without reading a worry about a thing.
fn read_unworried(text: &str, names_object: bool) -> Option<LexicalReading> {
    let reading = read_without_surfaces(text, names_object);
    // A surface of the room says where the robot is, not how fast it goes or how near it
    // comes to a thing: "it races across the floor" is about speed, "the gripper keeps bumping
    // the cup on the floor" about the cup. "It keeps bumping the roof" names no thing but the
    // roof, whatever object grounding likened it to.
    if reading.as_ref().is_some_and(|r| {
        r.sense.is_speed() || (r.sense.is_distance() && names_a_thing_besides_surfaces(text))
    }) {
        return reading;
    }
    away_from_a_surface(text).or(reading)
}

/// Words of a noun phrase that is not a thing in the scene: sides, and stretches of the path
/// or of time ("the whole way", "this time").
const NOT_THINGS: &[&str] = &[
    "left",
    "right",
    "lefthand",
    "righthand",
    "front",
    "back",
    "rear",
    "far",
    "side",
    "hand",
    "whole",
    "entire",
    "time",
    "run",
    "trip",
    "job",
    "top",
    "bottom",
    "end",
    "start",
    "middle",
];

/// Whether a noun phrase of the command names something other than the robot, its path, a
/// surface of the room or a side: "the cup" in "it brushes the cup by the wall", but nothing
/// in "you're touching the wall on your right".
fn names_a_thing_besides_surfaces(text: &str) -> bool {
    let w = words(text);
    (0..w.len()).any(|i| {
        let opens = opens_noun_phrase(&w[i]);
        let phrase: Vec<&str> = w[i + 1..]
            .iter()
            .take(3)
            .map(String::as_str)
            .take_while(|x| !FUNCTION_WORDS.contains(x))
            .collect();
        opens
            && !phrase.is_empty()
            && !phrase
                .iter()
                .any(|x| is_surface(x) || ROBOT_NOUNS.contains(x) || NOT_THINGS.contains(x))
    })
}

/// [`read`] before a surface of the room is looked for.
fn read_without_surfaces(text: &str, names_object: bool) -> Option<LexicalReading> {
    // Said another way, read as said plainly: a message passed on ("tell it that it crawls
    // past the cup", as said to the robot, a statement turned like any other) and an order in
    // the passive or as a need ("the gap to the cup needs widening"); the whole command when
    // the plain saying reads as nothing.
    for say_plainly in [
        passed_on,
        as_needed,
        change_brought_forward,
        heeded_then_ordered,
    ] {
        if let Some(plain) = say_plainly(text)
            && let Some(r) = read(&plain, names_object)
        {
            return Some(r);
        }
    }
    // "go left, no wait, right": a speaker who takes an order back means the one after;
    // "go left — no, the other way" means its opposite.
    let places = corrections(text);
    if let Some(turned) = turned_round(&places, names_object) {
        return Some(turned);
    }
    if let Some(meant) = taken_back(text, &places, names_object) {
        return read_as_said(&meant, names_object);
    }
    read_as_said(text, names_object)
}

/// Besides [`ROBOT_NAMES`], the robot's names a message may be passed on to ("tell the machine
/// …"): not relation words, as a scene may hold a cart or a machine to pass.
const OTHER_MESSAGE_TAKERS: &[&str] = &["machine", "cart"];

/// A message passed on to the robot through someone else, as said to it: "tell it that it
/// crawls past the cup", "let the arm know it's too slow" (the message as it stands), "remind
/// the drone to keep left", "ask the bot to slow down", "get it to go higher" (the order),
/// "tell it not to rush" ("don't rush"), "have the arm drop the path a touch" (the bare verb's
/// order). `None` when the command passes nothing on.
fn passed_on(text: &str) -> Option<String> {
    static PASSED: std::sync::OnceLock<[regex::Regex; 3]> = std::sync::OnceLock::new();
    let [telling, asking, having] = PASSED.get_or_init(|| {
        let lead = r"^\s*(?:(?:please|just|and|so)[\s,]+)*(?:(?:could|can|would|will)\s+(?:you|someone|somebody|anyone|anybody)\s+)?(?:please\s+|just\s+)*";
        // The robot as the one a message is passed on to ("tell the arm …", "remind it …").
        let names = ROBOT_NAMES.iter().chain(OTHER_MESSAGE_TAKERS).copied();
        let taker = format!(
            r"(?:it|them|him|her|the\s+(?:{}))\b",
            names.collect::<Vec<_>>().join("|")
        );
        let negated = r"(?P<negated>(?:not|never)\s+)?";
        [
            // The message as it stands, or an order after "to".
            format!(
                r"(?i){lead}(?:(?:tell|remind|warn)\s+{taker}|let\s+{taker}\s+know)(?:\s+that)?\s+{negated}(?P<to>to\s+)?(?P<message>.+)$"
            ),
            format!(r"(?i){lead}(?:ask|get|beg|urge)\s+{taker}\s+{negated}to\s+(?P<message>.+)$"),
            format!(r"(?i){lead}(?:have|make)\s+{taker}\s+(?P<message>.+)$"),
        ]
        .map(|p| regex::Regex::new(&p).expect("valid pattern"))
    });
    if let Some(c) = telling.captures(text) {
        let message = c.name("message")?.as_str();
        return match (c.name("negated"), c.name("to")) {
            (Some(_), Some(_)) => Some(format!("don't {message}")),
            // "tell it not so close": no order to negate.
            (Some(_), None) => None,
            (None, _) => Some(message.to_string()),
        };
    }
    if let Some(c) = asking.captures(text) {
        let message = c.name("message")?.as_str();
        return Some(match c.name("negated") {
            Some(_) => format!("don't {message}"),
            None => message.to_string(),
        });
    }
    let c = having.captures(text)?;
    Some(c.name("message")?.as_str().to_string())
}

/// An order to look at or heed a thing, then an order, as the order after it: "watch the cup
/// and slow down" as "slow down", "keep your eyes on the glass, then move left" as "move left".
/// Heeding the thing asks nothing of its own, and what comes after is no description of it
/// ("watch it clip the cup" points at what the robot does: no noun phrase, no "and"); an order
/// has no subject and is no question ("look at the cup and how close you get"). `None` when
/// the command is not so.
fn heeded_then_ordered(text: &str) -> Option<String> {
    static PATTERN: std::sync::OnceLock<regex::Regex> = std::sync::OnceLock::new();
    let pattern = PATTERN.get_or_init(|| {
        regex::Regex::new(
            r"(?i)^\s*(?:(?:ok|okay|so|now|please)[,\s]+)*(?:watch|look\s+at|notice|observe|check(?:\s+out)?|spot|see|note|mind|keep\s+an\s+eye\s+on|keep\s+your\s+eyes\s+on|keep\s+watching|eyes\s+on|pay\s+attention\s+to|take\s+note\s+of)\s+(?:the|that|this|those|these|your|my|our)\s+(?P<thing>[^,;.!?]+?)(?:\s*,\s*(?:(?:and\s+then|and|then)\s+)?|\s+(?:and\s+then|and|then)\s+)(?P<order>[^,;.!?].*)$",
        )
        .expect("the heed pattern is valid")
    });
    let c = pattern.captures(text)?;
    if words(c.name("thing")?.as_str()).len() > 4 {
        return None;
    }
    let order = c.name("order")?.as_str().trim();
    let first = words(order).into_iter().next()?;
    let opens_order = !SUBJECT_WORDS.contains(&first.as_str())
        && !matches!(
            first.as_str(),
            "how" | "what" | "where" | "when" | "why" | "so" | "a" | "an" | "his" | "her" | "their"
        );
    opens_order.then(|| order.to_string())
}

/// An order said in the passive or as what the path needs, as the order it is: "the cup must be
/// given a wider berth" as "get the cup given a wider berth", "more room should be left around
/// the cup" as "get more room left around the cup"; "the gap to the cup needs widening" as
/// "widening the gap to the cup", "the pace wants easing off" as "easing off the pace". `None`
/// when the command is neither.
fn as_needed(text: &str) -> Option<String> {
    static NEEDED: std::sync::OnceLock<[regex::Regex; 2]> = std::sync::OnceLock::new();
    let [passive, needing] = NEEDED.get_or_init(|| {
        let subject = r"^\s*(?P<subject>(?:the|more|less|everything|it|this|that|all|its|your|our|my)\b[^,;:.!?]*?)";
        [
            format!(
                r"(?i){subject}\s+(?:should|must|has\s+to|have\s+to|ought\s+to|could|can|needs?\s+to|has\s+got\s+to|have\s+got\s+to)\s+be\s+(?P<rest>(?P<participle>\w+)\b.*)$"
            ),
            format!(
                r"(?i){subject}\s+(?:needs|need|wants)\s+(?P<gerund>\w+ing)\b(?P<particle>(?:\s+(?:off|up|down|back|out|in|over|along|away|forward))*)(?P<rest>.*)$"
            ),
        ]
        .map(|p| regex::Regex::new(&p).expect("valid pattern"))
    });
    // A participle after "be": "the path should be twice as far …" is no passive.
    if let Some(c) = passive.captures(text)
        && is_participle(&c["participle"].to_lowercase())
    {
        return Some(format!("get {} {}", &c["subject"], &c["rest"]));
    }
    let c = needing.captures(text)?;
    Some(format!(
        "{}{} {}{}",
        &c["gerund"], &c["particle"], &c["subject"], &c["rest"]
    ))
}

/// The path's own nouns, which a direction moves ("shift the whole route, end to end, left").
const PATH_NOUNS_MOVED: &[&str] = &["path", "route", "trajectory", "line", "course", "track"];

/// Words a phrase between a quantity and its change word may open with: where ("the speed
/// near the cup down"), whose ("the gap you leave beside the cup down"), over what ("the pace
/// throughout the run up", "the path, end to end, left").
const PHRASE_OPENERS: &[&str] = &[
    "you",
    "we",
    "i",
    "it",
    "they",
    "of",
    "on",
    "for",
    "from",
    "to",
    "throughout",
    "across",
    "through",
    "during",
    "all",
    "every",
    "each",
    "end",
    "start",
    "the",
    "its",
    "whole",
    "entire",
    "going",
    "when",
    "while",
    "as",
];

/// Particles that say a quantity's change ("bring the speed down").
const CHANGE_PARTICLES: &[&str] = &["up", "down", "back", "in", "out"];

/// Words of a direction at the end of a command ("… over to the left", "… forwards").
const DIRECTION_ENDS: &[&str] = &[
    "left",
    "right",
    "front",
    "rear",
    "forward",
    "forwards",
    "backward",
    "backwards",
    "leftward",
    "leftwards",
    "rightward",
    "rightwards",
    "upward",
    "upwards",
    "downward",
    "downwards",
];

/// Words that lead to a direction ("over to the left", "further forward", "shifted left", "sit
/// further back").
const DIRECTION_LEADS: &[&str] = &[
    "to", "over", "across", "toward", "towards", "further", "farther", "more", "the", "a", "bit",
    "little", "shifted", "moved", "nudged", "pushed", "pulled", "slid", "sit", "sits", "set",
    "placed", "put", "brought",
];

/// Words before a change word that say how much ("much lower", "a lot larger", "even smaller").
const CHANGE_INTENSITIES: &[&str] = &["much", "far", "way", "lot", "a", "even", "bit", "little"];

/// Whether `word` says more or less of a quantity as an adjective or participle: a word of
/// [`MORE_WORDS`] or [`LESS_WORDS`] by its stem ("widened", "reduced", "lowered"), or a
/// comparative of one or of a word of a quantity's scale ("smaller", "bigger", "quicker",
/// "gentler", "brisker").
fn says_more_or_less(word: &str) -> bool {
    let Stemmed { more, less, .. } = stemmed();
    let stem = stems(&[word.to_string()]).remove(0);
    let listed = |w: &str| {
        MORE_WORDS.contains(&w)
            || LESS_WORDS.contains(&w)
            || HIGH_ON_SCALE.contains(&w)
            || LOW_ON_SCALE.contains(&w)
            || CAUTIOUS.contains(&w)
    };
    let comparative = word.strip_suffix("er").is_some_and(|base| {
        let undoubled = base
            .len()
            .checked_sub(2)
            .filter(|&n| base.as_bytes()[n] == base.as_bytes()[n + 1])
            .map(|n| &base[..=n]);
        let base_e = format!("{base}e");
        let base_y = base.strip_suffix('i').map(|b| format!("{b}y"));
        listed(base)
            || undoubled.is_some_and(listed)
            || listed(&base_e)
            || base_y.as_deref().is_some_and(listed)
    });
    more.contains(&stem) || less.contains(&stem) || listed(word) || comparative
}

/// How much, after the change word ("down a notch").
const DEGREE_ENDS: &[&[&str]] = &[
    &["a", "bit"],
    &["a", "little"],
    &["a", "touch"],
    &["a", "notch"],
    &["a", "tad"],
    &["a", "fraction"],
    &["slightly"],
    &["somewhat"],
];

/// A change word said after a phrase that sits between it and what it changes, brought next to
/// it: "bring the speed near the cup down" as "bring the speed down near the cup", "turn the
/// pace throughout the run up a bit" as "turn the pace up a bit throughout the run", "shift the
/// whole path, end to end, over to the left" as "shift the whole path over to the left end to
/// end". The quantity or path noun is among the first five words, after a determiner; the
/// phrase opens with a word of place or one of [`PHRASE_OPENERS`]; the change is a particle
/// ("down", "back up"), a direction ("shifted left") or a word that says more or less of the
/// quantity ("smaller", "widened") at the end, with how much after it.
fn change_brought_forward(text: &str) -> Option<String> {
    let w = words(text);
    // The object of the order's verb: "bring the speed …", "shift the whole path …" (not
    // "lovely pace, …" or "route it so …").
    let q = (2..w.len().min(5)).find(|&i| {
        let word = w[i].as_str();
        (PATH_NOUNS_MOVED.contains(&word)
            || quantities().any(|(s, _)| word == *s || word.strip_suffix('s') == Some(s)))
            && matches!(
                w[i - 1].as_str(),
                "the" | "whole" | "entire" | "its" | "your" | "this" | "that"
            )
    })?;
    // How much, at the very end.
    let degree = DEGREE_ENDS
        .iter()
        .find(|d| w.len() >= d.len() && w[w.len() - d.len()..].iter().eq(d.iter()))
        .map_or(0, |d| d.len());
    let end = w.len() - degree;
    // The change: particles, a direction with what leads to it, or a word of more or less.
    let is_particle = |k: usize| CHANGE_PARTICLES.contains(&w[k].as_str());
    let mut k = end;
    while k > q + 1 && is_particle(k - 1) && end - (k - 1) <= 2 {
        k -= 1;
    }
    if k == end && end > q + 1 && DIRECTION_ENDS.contains(&w[end - 1].as_str()) {
        k = end - 1;
        while k > q + 1 && end - k < 4 && DIRECTION_LEADS.contains(&w[k - 1].as_str()) {
            k -= 1;
        }
    }
    // "make the gap by the cup smaller", "get the gap next to the cup widened".
    if k == end && end > q + 1 && says_more_or_less(&w[end - 1]) {
        k = end - 1;
        while k > q + 1 && end - k < 3 && CHANGE_INTENSITIES.contains(&w[k - 1].as_str()) {
            k -= 1;
        }
    }
    let middle = &w[q + 1..k];
    let opens = middle.first().is_some_and(|m| {
        PHRASE_OPENERS.contains(&m.as_str())
            || PLACE_WORDS.contains(&m.as_str())
            || PLACE_WORDS_WITH_LINK.contains(&m.as_str())
    });
    // A phrase, not a clause of its own ("the speed, the downside is the path leans left").
    let clause = middle.iter().any(|m| {
        is_copula(m)
            || matches!(
                m.as_str(),
                "so" | "then" | "but" | "because" | "if" | "until"
            )
    });
    if k == end || !opens || clause {
        return None;
    }
    Some([&w[..=q], &w[k..], middle].concat().join(" "))
}

/// Surfaces of the room below the robot ("it's practically lying on the floor": too low).
const FLOOR_SURFACES: &[&str] = &[
    "floor",
    "floors",
    "ground",
    "carpet",
    "lino",
    "deck",
    "tiles",
    "floorboards",
    "grass",
    "lawn",
    "rug",
    "flooring",
    "pavement",
];

/// Surfaces of the room above the robot ("it's practically in the rafters": too high).
const CEILING_SURFACES: &[&str] = &[
    "ceiling",
    "roof",
    "rafters",
    "beams",
    "skylight",
    "fittings",
    "chandelier",
];

/// Surfaces at a side of the room ("you're hugging the wall on the right"), with the side said
/// near them.
const SIDE_SURFACES: &[&str] = &["wall", "walls", "edge", "fence", "panel", "rail", "railing"];

/// Whether `word` is a surface of the room: a floor, a ceiling or a side.
fn is_surface(word: &str) -> bool {
    [FLOOR_SURFACES, CEILING_SURFACES, SIDE_SURFACES]
        .iter()
        .any(|list| list.contains(&word))
}

/// Words of touching or closeness in a statement about a surface.
const TOUCHING_WORDS: &[&str] = &[
    "touch",
    "touching",
    "touches",
    "scrape",
    "scrapes",
    "scraping",
    "scratching",
    "graze",
    "grazes",
    "grazing",
    "brush",
    "brushes",
    "brushing",
    "hug",
    "hugs",
    "hugging",
    "rub",
    "rubs",
    "rubbing",
    "skim",
    "skims",
    "skimming",
    "sweep",
    "sweeps",
    "sweeping",
    "drag",
    "drags",
    "dragging",
    "kiss",
    "kisses",
    "kissing",
    "bump",
    "bumps",
    "bumping",
    "hit",
    "hits",
    "hitting",
    "scuff",
    "scuffs",
    "scuffing",
    "grind",
    "grinding",
    "dust",
    "dusting",
    "mow",
    "mowing",
    "crawl",
    "crawling",
    "slide",
    "sliding",
    "skid",
    "skidding",
    "pressed",
    "against",
    "on",
    "in",
    "into",
    "among",
    "at",
    "close",
    "near",
    "nearly",
    "practically",
    "barely",
    "whisker",
    "breadth",
    "virtually",
    "lying",
];

/// Words of distance that make a statement about a surface say the robot is far from it.
const FAR_FROM_SURFACE: &[&str] = &["far", "above", "over", "high", "away", "clear", "miles"];

/// A statement of what the robot does that says it is at or touching a surface of the room
/// asks to move away from it: "it's practically lying on the floor" (up), "it's almost
/// grazing the ceiling fan" (down), "you're hugging the wall on the right" (left). A word of
/// distance ("it flies way above the floor") says the other thing and is left to the reader.
fn away_from_a_surface(text: &str) -> Option<LexicalReading> {
    let w = words(text);
    // Said of the robot: "it's …", "you're …", "the arm keeps …" ([`states_what_it_does`]
    // wants a verb it knows, and "it's practically on the ground" has none), not an order or
    // a wish ("the path should stay near the floor").
    let subject = w.first().is_some_and(|x| {
        matches!(
            x.as_str(),
            "it" | "its" | "youre" | "you" | "were" | "we" | "thats"
        ) || (is_determiner(x)
            && w.iter()
                .skip(1)
                .take(3)
                .any(|n| ROBOT_NOUNS.contains(&n.as_str())))
    });
    let asks = w.iter().any(|x| {
        matches!(
            x.as_str(),
            "should"
                | "must"
                | "could"
                | "can"
                | "need"
                | "needs"
                | "want"
                | "wants"
                | "ought"
                | "would"
                | "will"
                | "please"
                | "let"
                | "make"
                | "keep"
                | "stay"
                | "go"
                | "move"
        )
    });
    if !subject || asks {
        return None;
    }
    let has = |list: &[&str]| w.iter().find(|x| list.contains(&x.as_str()));
    // "The far wall" is a side, not a distance.
    let far = (0..w.len()).any(|i| {
        FAR_FROM_SURFACE.contains(&w[i].as_str())
            && !(w[i] == "far"
                && w.get(i + 1)
                    .is_some_and(|x| SIDE_SURFACES.contains(&x.as_str())))
    });
    if far {
        return None;
    }
    let touching = has(TOUCHING_WORDS)?.clone();
    let side_of = |i: usize| {
        let near = i.saturating_sub(3)..(i + 5).min(w.len());
        near.filter_map(|j| match w[j].as_str() {
            "left" => Some(Dir::Left),
            "right" => Some(Dir::Right),
            "back" | "rear" | "behind" => Some(Dir::Back),
            "front" | "ahead" | "far" => Some(Dir::Front),
            _ => None,
        })
        .next()
    };
    // The first surface said names it ("the ceiling tiles" are the ceiling's).
    let i = w.iter().position(|x| is_surface(x))?;
    let dir = if FLOOR_SURFACES.contains(&w[i].as_str()) {
        Dir::Up
    } else if CEILING_SURFACES.contains(&w[i].as_str()) {
        Dir::Down
    } else {
        side_of(i)?.opposite()
    };
    let surface = w[i].clone();
    Some(LexicalReading {
        sense: Sense::Direction(dir),
        strength: 1.0,
        cue: format!("{touching} … {surface}"),
        negated: false,
        stated: true,
    })
}

/// Participles that do not end in -ed or -en.
const IRREGULAR_PARTICIPLES: &[&str] = &[
    "brought", "left", "kept", "set", "cut", "put", "made", "done", "held", "slid", "drawn",
    "shut", "spun", "thrown", "sped", "run", "built", "sent", "led", "laid", "hung", "stuck",
    "swung", "shown",
];

/// Whether a word (lower case) is a past participle: in -ed or -en ("lowered", "given"), or
/// one of [`IRREGULAR_PARTICIPLES`].
fn is_participle(word: &str) -> bool {
    word.ends_with("ed") || word.ends_with("en") || IRREGULAR_PARTICIPLES.contains(&word)
}

/// Words that take back what was just said ("no wait", "sorry, I meant", "scratch that",
/// "correction:", "or rather", "er"), each with what may follow it. "No" alone takes back
/// only before a comma or dash ("no, right"; not "no closer than 5 cm"), "sorry" only before
/// one or "I mean" (not "sorry to be a pain").
const TAKING_BACK: &str = r"(?ix)^(?:
      (?: no \s+ wait | wait ,? \s* no | no ,? \s* no | nope | hang \s+ on | hold \s+ on
        | sorry ,? \s* i \s+ meant? | i \s+ meant? | i \s+ misspoke
        | scratch \s+ that | strike \s+ that | ignore \s+ that | forget \s+ that
        | correction | make \s+ that | or \s+ rather | on \s+ second \s+ thoughts?
        | oops | whoops | my \s+ bad | my \s+ mistake | er | erm | um | uh | actually ) \b
    | (?: no | wait | sorry ) \s* (?: [,—–-] | $ )
    )[\s,:;.!…—–-]*";

/// Words that take back what was just said only after a clause boundary ("go left, never
/// mind, go right", "hug the cup, i take that back, give it space"): at the command's start
/// "never mind the height, move left" sets the height aside and takes nothing back.
const TAKING_BACK_AFTER_A_BOUNDARY: &str = r"(?ix)^(?:
      never \s* mind (?: \s+ that )? | cancel \s+ that | belay \s+ that | disregard \s+ that
    | scrap \s+ that | undo \s+ that | (?: i \s+ )? take \s+ (?: that | it ) \s+ back
    | let \s+ me \s+ rephrase (?: \s+ that )? | rewind | on \s+ reflection
    | come \s+ to \s+ think \s+ of \s+ it | forget \s+ it | ignore \s+ me
    | hmm+ ,? \s* no ) \b [\s,:;.!…—–-]*";

/// The order meant when a speaker takes one back for another ("move away from the cup, no
/// wait, closer to it" → "closer to it"): the text after the last words of [`TAKING_BACK`]
/// that follow a clause boundary, when the text before them reads as an order and the text
/// after as another. What the later order leaves unsaid stays the earlier one's: the object
/// is grounded from the whole command ("faster by the cup, scratch that, slower" is slower by
/// the cup), a bare comparative keeps the earlier quantity ("nearer the cup, no, further" is
/// further from it; "more room, on second thought, less" is less room). Words of taking back
/// that open the command take back nothing said; they are dropped ("no, no, slower").
fn taken_back<'a>(
    text: &'a str,
    places: &[(&'a str, &'a str, bool)],
    names_object: bool,
) -> Option<std::borrow::Cow<'a, str>> {
    for &(before, rest, took_back) in places {
        if !took_back || read_as_said(before, names_object).is_none() {
            continue;
        }
        if read_as_said(rest, names_object).is_some() {
            return Some(rest.into());
        }
        if let Some(whole) = elided(before, rest)
            && read_as_said(&whole, names_object).is_some()
        {
            return Some(whole.into());
        }
    }
    after_taking_back(text, false)
        .filter(|rest| read_as_said(rest, names_object).is_some())
        .map(Into::into)
}

/// Each place a command may take back what it said, last first: the text before a clause
/// boundary, the text after it less any words of [`TAKING_BACK`] that open it, and whether
/// there were such words.
fn corrections(text: &str) -> Vec<(&str, &str, bool)> {
    let boundaries = text.char_indices().filter(|&(i, c)| {
        matches!(c, ',' | ';' | ':' | '.' | '!' | '?' | '…' | '—' | '–')
            || (c == '-' && text[..i].ends_with(' ') && text[i + 1..].starts_with(' '))
    });
    let mut out: Vec<(&str, &str, bool)> = boundaries
        .filter_map(|(at, c)| {
            let after = text[at + c.len_utf8()..].trim_start();
            let (rest, took_back) = match after_taking_back(after, true) {
                Some(rest) => (rest, true),
                None => (after, false),
            };
            (!rest.trim().is_empty()).then_some((&text[..at], rest, took_back))
        })
        .collect();
    out.reverse();
    out
}

/// The text after the words of [`TAKING_BACK`] (and, `after_a_boundary`, of
/// [`TAKING_BACK_AFTER_A_BOUNDARY`]) that open `text`, if any open it and some text follows
/// them.
fn after_taking_back(text: &str, after_a_boundary: bool) -> Option<&str> {
    static MARKER: std::sync::OnceLock<regex::Regex> = std::sync::OnceLock::new();
    static AFTER_A_BOUNDARY: std::sync::OnceLock<regex::Regex> = std::sync::OnceLock::new();
    let marker = MARKER.get_or_init(|| regex::Regex::new(TAKING_BACK).expect("valid pattern"));
    let boundary_marker = after_a_boundary.then(|| {
        AFTER_A_BOUNDARY
            .get_or_init(|| regex::Regex::new(TAKING_BACK_AFTER_A_BOUNDARY).expect("valid pattern"))
    });
    let mut rest = text.trim_start();
    let mut took_back = false;
    while let Some(m) = marker
        .find(rest)
        .or_else(|| boundary_marker.and_then(|b| b.find(rest)))
        .filter(|m| m.end() > 0)
    {
        rest = &rest[m.end()..];
        took_back = true;
    }
    (took_back && !rest.trim().is_empty()).then_some(rest)
}

/// A correction that names only the turn: "the other way (round)", "the opposite
/// (direction)", "the reverse", "reverse that", "flip it", "wrong way, the other way".
const TURNED_ROUND: &str = r"(?ix)^
    (?: (?: i \s+ meant? | do | go | it | that | make \s+ it ) \s+ )?
    (?: wrong \s+ (?:way|direction) [\s,;:.!—–-]* (?: go \s+ )? )?
    (?: the \s+ )?
    (?: other \s+ (?:way|direction) (?: \s+ (?:round|around) )?
      | opposite (?: \s+ (?:way|direction) )? | contrary | reverse (?: \s+ (?:that|it) )?
      | flip \s+ (?:that|it) | wrong \s+ (?:way|direction) )
    (?: [\s,]+ please )? [\s.!?]* $";

/// The opposite of an order that a later phrase turns round ("move right — no, the other
/// way"; "give the cup more room, or rather the opposite"), with its object: of the command's
/// [`corrections`], the text after a clause boundary, once the words that take back are dropped, is only a phrase of
/// [`TURNED_ROUND`], and the text before it reads as an order (after a remark, the fix).
fn turned_round(places: &[(&str, &str, bool)], names_object: bool) -> Option<LexicalReading> {
    static TURN: std::sync::OnceLock<regex::Regex> = std::sync::OnceLock::new();
    let turn = TURN.get_or_init(|| regex::Regex::new(TURNED_ROUND).expect("valid pattern"));
    // The first boundary the turn follows: "move right — no, the other way" turns "move
    // right", not "move right — no".
    places.iter().rev().find_map(|&(before, rest, _)| {
        if !turn.is_match(rest.trim()) {
            return None;
        }
        let order = read(before, names_object)?;
        // After a remark ("you're hanging too far right, go the other way": it opens with a
        // subject, so it is no order) the other way is away from what it says the robot does:
        // the fix it already reads as.
        let remark = words(before)
            .first()
            .is_some_and(|w| SUBJECT_WORDS.contains(&w.as_str()));
        let sense = if remark {
            order.sense
        } else {
            order.sense.opposite()
        };
        Some(LexicalReading {
            sense,
            cue: format!("{} … {}", order.cue, rest.trim()),
            ..order
        })
    })
}

/// A bare comparative said to correct an order, with what it leaves unsaid from the order:
/// "less" or "more" in the order's place ("more room around the cup" → "less room around the
/// cup"), another comparative as a distance ("further" → "further from it").
fn elided(order: &str, correction: &str) -> Option<String> {
    let said = words(correction);
    let [word] = said.as_slice() else {
        return None;
    };
    let word = word.as_str();
    if matches!(word, "less" | "more") {
        let order_words = words(order);
        let other = if word == "less" { "more" } else { "less" };
        order_words.iter().any(|w| w == other).then(|| {
            order_words
                .iter()
                .map(|w| if w == other { word } else { w.as_str() })
                .collect::<Vec<_>>()
                .join(" ")
        })
    } else {
        Some(format!("{word} from it"))
    }
}

/// [`read`] of a command as it stands, no order in it taken back.
fn read_as_said(text: &str, names_object: bool) -> Option<LexicalReading> {
    if let Some(r) = advised_after(text, names_object) {
        return Some(r);
    }
    placed_against_object(text, read_plainly(text, names_object))
}

/// Advice after the run, in the past: what should (ought to, could, might) have been is what to
/// do now ("you should have gone nearer the cup", "it would have been better to slow down");
/// what should not (need not) have been is what the robot did, so the other way ("you
/// shouldn't have rushed past the cup" is slower; "it shouldn't have drifted right", left).
fn advised_after(text: &str, names_object: bool) -> Option<LexicalReading> {
    static ADVICE: std::sync::OnceLock<[regex::Regex; 3]> = std::sync::OnceLock::new();
    let [should, better, should_not] = ADVICE.get_or_init(|| {
        let who = r"^\s*(?:(?:you|it|we|the\s+[\w-]+)\s+)?(?:really\s+|honestly\s+|probably\s+)?";
        let have = r"\s*(?:\s+have|['’]ve)\s+(?:been\s+)?";
        [
            format!(r"(?i){who}(?:should|ought\s+to|could|might){have}(?P<rest>.+)$"),
            format!(
                r"(?i){who}(?:would|['’]d){have}(?:\w+\s+)?(?:better|wiser|safer|nicer|smarter|quicker|best)\s+(?:to\s+)?(?P<rest>.+)$"
            ),
            format!(
                r"(?i){who}(?:(?:shouldn['’]t|should\s+not|needn['’]t|need\s+not|oughtn['’]t(?:\s+to)?|ought\s+not(?:\s+to)?){have}|(?:didn['’]t|did\s+not)\s+need\s+to\s+(?:have\s+)?)(?P<rest>.+)$"
            ),
        ]
        .map(|p| regex::Regex::new(&p).expect("valid pattern"))
    });
    let rest = |re: &regex::Regex| {
        re.captures(text)
            .and_then(|c| c.name("rest"))
            .map(|m| m.as_str())
    };
    if let Some(done) = rest(should_not) {
        let r = read_plainly(done, names_object)?;
        return Some(LexicalReading {
            sense: r.sense.opposite(),
            stated: true,
            ..r
        });
    }
    let advised = rest(better).or_else(|| rest(should))?;
    read_plainly(advised, names_object)
}

/// The robot's names after a relation ("behind the arm", "the drone's left"); [`ROBOT_NOUNS`]
/// also holds things a scene may have ("cart", "machine").
const ROBOT_NAMES: &[&str] = &["robot", "arm", "drone", "bot", "rover", "gripper"];

/// Whether `word` names the robot, a part of it or its path ("the arm's swing", "the tool's
/// tip", "the route's last bit"): what such a word owns is the robot's, no object's.
pub fn names_the_robot(word: &str) -> bool {
    ROBOT_NAMES.contains(&word)
        || PATH_NOUNS_MOVED.contains(&word)
        || matches!(
            word,
            "effector" | "manipulator" | "tool" | "trip" | "run" | "motion"
        )
}

/// What stands for the robot's path rather than a thing it passes ("move the path to your
/// left").
const PATH_WORDS: &[&str] = &[
    "path",
    "route",
    "trajectory",
    "line",
    "whole",
    "speed",
    "end",
    "goal",
];

/// A direction said against an object: where the object should be from the robot ("keep the
/// cup on your left", "the cup should stay beneath the drone": the robot goes the other way,
/// right, up) or which side of the object the robot takes ("go past the cup on its left", "go
/// behind the cup", "hop over the cup"). The reader reads the relation's word as it stands
/// ("left"), so an object placed from the robot turns that reading round; a side of the object
/// counts when nothing else was read. A change of speed or distance read elsewhere stays ("slow
/// down in front of the cup", "keep away from the cup on your left").
fn placed_against_object(text: &str, read: Option<LexicalReading>) -> Option<LexicalReading> {
    static PLACED: std::sync::OnceLock<Vec<(regex::Regex, bool)>> = std::sync::OnceLock::new();
    let placed = PLACED.get_or_init(|| {
        let names = ROBOT_NAMES.join("|");
        // The robot, after a relation ("behind you", "under the arm") and before a side ("your
        // left", "the robot's right").
        let robot_named = format!(r"(?:you|yourself|the\s+(?:{names}))\b");
        let robot_owned = format!(r"(?:your|the\s+(?:{names})['’]?s)");
        let (robot_named, robot_owned) = (robot_named.as_str(), robot_owned.as_str());
        let object = r"\b(?:the|that|this)\s+(?P<thing>[\w-]+)\b(?:[^,;.!?]*?)";
        let from_robot = [
            // "the cup on your left", "the cup sits on the right of the arm"
            format!(r"{object}\b(?:on|to|at|off|by)\s+{robot_owned}\s+(?P<side>left|right)\b"),
            format!(
                r"{object}\b(?:on|to|at)\s+the\s+(?P<side>left|right)(?:[\s-]*hand)?(?:\s+side)?\s+of\s+{robot_named}"
            ),
            // "the cup behind you", "the cup beneath the drone", "the cup at your back"
            format!(
                r"{object}\b(?P<rel>behind|in\s+front\s+of|ahead\s+of|below|beneath|underneath|under|above|over)\s+{robot_named}"
            ),
            format!(r"{object}\b(?:at|to)\s+{robot_owned}\s+(?P<rel>back|rear|front)\b"),
            format!(r"{object}\b(?P<rel>overhead|up\s+above|down\s+below|out\s+in\s+front)\b"),
        ];
        let of_object = [
            // "on its left", "the cup's right", "by its left flank", "keeping round its back"
            r"\b(?:on|by|to|round|around)\s+its\s+(?P<side>left|right|back|front)\b".to_string(),
            r"\bthe\s+(?P<thing>[\w-]+)(?:\s+[\w-]+)?['’]s\s+(?P<side>left|right)\b".to_string(),
            r"\b(?P<rel>behind|in\s+front\s+of|ahead\s+of|to\s+the\s+rear\s+of|at\s+the\s+back\s+of|a?round\s+the\s+back\s+of|a?round\s+the\s+front\s+of|over\s+the\s+top\s+of|on\s+top\s+of|over|above|under|underneath|beneath|below|higher\s+than|lower\s+than)\s+the\s+(?P<thing>[\w-]+)".to_string(),
        ];
        let from_robot = from_robot.into_iter().map(|p| (p, true));
        let of_object = of_object.into_iter().map(|p| (p, false));
        from_robot
            .chain(of_object)
            .map(|(p, turned)| {
                let re = regex::Regex::new(&format!("(?i){p}")).expect("valid pattern");
                (re, turned)
            })
            .collect()
    });
    // The direction a relation's words name: "over the top of" up, "at the back of" back.
    let relation = |said: &str| -> Option<Dir> {
        let said = said.to_lowercase();
        let w: Vec<&str> = said.split_whitespace().collect();
        let has = |of: &[&str]| w.iter().any(|x| of.contains(x));
        Some(match w.as_slice() {
            ["left"] => Dir::Left,
            ["right"] => Dir::Right,
            _ if has(&["front", "ahead"]) => Dir::Front,
            _ if has(&["back", "rear", "behind"]) => Dir::Back,
            _ if has(&["over", "above", "top", "higher", "up", "overhead"]) => Dir::Up,
            _ if has(&["under", "underneath", "beneath", "below", "lower", "down"]) => Dir::Down,
            _ => return None,
        })
    };
    for (pattern, turned) in placed {
        let Some(c) = pattern.captures(text) else {
            continue;
        };
        // "under the arm", "move the path to your left": the robot or its path, not a thing
        // it passes.
        let robot = c.name("thing").is_some_and(|t| {
            let t = t.as_str().to_lowercase();
            ROBOT_NAMES.contains(&t.as_str()) || PATH_WORDS.contains(&t.as_str())
        });
        if robot {
            continue;
        }
        let said = c.name("side").or_else(|| c.name("rel")).map(|m| m.as_str());
        let Some(literal) = said.and_then(relation) else {
            continue;
        };
        let meant = if *turned { literal.opposite() } else { literal };
        let cue = c.get(0).map_or("", |m| m.as_str()).trim().to_string();
        let here = LexicalReading {
            sense: Sense::Direction(meant),
            strength: 1.0,
            cue,
            negated: false,
            stated: false,
        };
        return match read {
            None => Some(here),
            // The relation's own word, read as it stands: turned round.
            Some(r) if *turned && r.sense == Sense::Direction(literal) => Some(LexicalReading {
                strength: r.strength,
                ..here
            }),
            other => other,
        };
    }
    read
}

/// [`read_as_said`] before any direction said against an object.
fn read_plainly(text: &str, names_object: bool) -> Option<LexicalReading> {
    // WordNet's words only for a command latte would otherwise refuse: one it reads some other
    // way (by the intent head or the similarity guess) is not read anew.
    read_table(text, names_object).or_else(|| {
        if has_change_word(text) {
            return None;
        }
        // "the bot scoots by the cup": the swapped words ("the bot dash by …") lose the
        // verb's ending, so a statement is turned once here, on what was typed.
        let r = reading_no_statement(|| read_by_synonyms(text, names_object))?;
        Some(if statement_anywhere(text) == Some(false) {
            turn(r, text, true)
        } else {
            r
        })
    })
}

/// [`read`] with the table's words alone.
fn read_table(text: &str, names_object: bool) -> Option<LexicalReading> {
    // "Keep the speed, just get closer to the cup": a clause that says what stays as it is, and
    // "so you don't knock the cup over, leave it more room": the clause that gives the reason,
    // are not read for the change when the rest has one.
    without_kept(text)
        .into_iter()
        .chain(without_reason(text))
        .find_map(|order| read_order(order, names_object))
        .or_else(|| read_order(text, names_object))
}

/// How many of a word's WordNet senses, commonest first, the synonym backoff tries.
const SYNONYM_SENSES: usize = 3;

/// WordNet's lexicographer files `verb.motion` and `verb.change`.
const VERB_MOTION: u8 = 38;
const VERB_CHANGE: u8 = 30;

/// "evade the cup", "plummet a bit": a command the table cannot read may use a rarer word for
/// one it knows. Each word the table does not use is swapped for WordNet's words of its
/// commonest senses in turn (a verb first: "evade" is also "skirt", "dodge", "sidestep"); the
/// first sense whose swaps are read gives the reading, if they all agree on one sense, and
/// words that disagree ("surge": billow, heave; soar, zoom) read nothing. The cue shows the
/// word typed and the word it was read as.
fn read_by_synonyms(text: &str, names_object: bool) -> Option<LexicalReading> {
    let typed = words(text);
    // Not a word after a determiner: the name of a thing ("the bottle"), not what to do.
    let rare = typed.iter().enumerate().filter(|(i, w)| {
        w.len() >= 3
            && !FUNCTION_WORDS.contains(&w.as_str())
            && !AUXILIARIES.contains(&w.as_str())
            && !is_table_word(w)
            && !is_form_of_table_word(w)
            && !is_dislike_or_care(w)
            && !(*i > 0 && is_determiner(&typed[i - 1]))
            && !is_possessed_or_foretold(text, w)
    });
    let mut found: Option<LexicalReading> = None;
    for (_, word) in rare {
        let Some(reading) = read_as_synonym(text, word, names_object) else {
            continue;
        };
        match &found {
            // Two rare words read two ways: neither is trusted.
            Some(f) if f.sense != reading.sense => return None,
            Some(_) => {}
            None => found = Some(reading),
        }
    }
    found
}

/// Whether `word` follows a possessive ("in the crate's face": a thing, not what to do) or
/// "will" ("stuff will fall off if you drive like this": what would happen, not an order; "will
/// you mosey" has "you" between them).
fn is_possessed_or_foretold(text: &str, word: &str) -> bool {
    regex::Regex::new(&format!(
        r"(?i)(\w['’]s|\bwill|\w['’]ll|\bgonna)\s+{}\b",
        regex::escape(word)
    ))
    .is_ok_and(|r| r.is_match(text))
}

/// Modals and auxiliaries frame a request ("can you", "you could", "it has"), they never say
/// the change, so they are not swapped for WordNet's words ("can" is also "put up", up).
const AUXILIARIES: &[&str] = &[
    "can", "could", "will", "would", "shall", "should", "may", "might", "must", "ought", "need",
    "needs", "dare", "has", "have", "had", "having", "does", "did", "done", "doing", "am", "was",
    "were", "been", "being", "gets", "got", "getting", "gotten", "lets", "goes", "going", "gone",
    "went",
];

/// Whether a word is a form of a table word that its stem does not show ("risen": rise): its
/// WordNet words would read as the bare verb, an order, and lose what the form says ("it has
/// risen too far" is a complaint, so down; "rise" is up).
fn is_form_of_table_word(word: &str) -> bool {
    crate::language::thesaurus::Thesaurus::shared().is_some_and(|t| {
        t.predicate_bases(word)
            .iter()
            .any(|base| is_table_word(base))
    })
}

/// Whether a word says dislike by its own score in VADER's lexicon or [`DISLIKED`] (not by its
/// WordNet words, as [`dislikes`] also reads it: "tarry" is "lurk", but it is no dislike) or
/// care ([`CARE`]): it frames what follows ("don't be wary of leaving room"), and a synonym
/// would read as a phrase of its own ("shy of", closer).
fn is_dislike_or_care(word: &str) -> bool {
    CARE.contains(&word)
        || DISLIKED.contains(&word)
        || valences().get(word).is_some_and(|v| *v <= NEGATIVE_VALENCE)
}

/// Whether a WordNet word of several words would be read by its particle alone: "frame" is
/// "set up", "can" is "put up", and neither is up. It reads when its verb is a table word
/// ("slump": slide down) or it is a phrase of the table itself ("alight": climb down).
fn reads_by_its_particle(synonym: &str) -> bool {
    let Some((verb, _)) = synonym.split_once(' ') else {
        return false;
    };
    !is_table_word(verb) && !all_phrases().any(|p| p.text == synonym)
}

/// The reading of `text` with `word` swapped for its WordNet synonyms, sense by sense (see
/// [`read_by_synonyms`]).
fn read_as_synonym(text: &str, word: &str, names_object: bool) -> Option<LexicalReading> {
    let pattern = regex::Regex::new(&format!(r"(?i)\b{}\b", regex::escape(word))).ok()?;
    for sense in predicate_senses(word) {
        let readings: Vec<(String, LexicalReading)> = sense
            .words
            .iter()
            .filter(|s| {
                s.chars()
                    .all(|c| c.is_ascii_alphabetic() || c == ' ' || c == '-')
            })
            .filter_map(|s| {
                let swapped = pattern.replace(text, regex::NoExpand(s));
                read_table(&swapped, names_object).map(|r| (s.clone(), r))
            })
            // A distance needs an object: "shake apart" is not "shake away" from nothing.
            .filter(|(_, r)| names_object || !matches!(r.sense, Toward | Away))
            .collect();
        // A phrase read by its particle alone gives no reading, but one that disagrees still
        // counts ("soar" is "soar up" as well as "zoom": not faster).
        let Some((synonym, first)) = readings.iter().find(|(s, _)| !reads_by_its_particle(s))
        else {
            continue;
        };
        if readings.iter().any(|(_, r)| r.sense != first.sense) {
            return None;
        }
        return Some(LexicalReading {
            cue: format!("{word} ≈ {synonym}"),
            ..first.clone()
        });
    }
    None
}

/// Words for a part or a measure of the path that a command may say to keep as it is ("keep
/// the speed", "same height", "the route is fine").
const KEPT_THINGS: &str = r"speeds?|pace|pacing|timing|tempo|velocity|velocities|height|altitude|elevation|level|route|path|line|shape|geometry|course|distance|gap|clearance|spacing|positions?|waypoints?|everything|rest|orientation|heading|lane|track|profile|trajectory|trajectory's|run|plan|footprint|layout|z|x|y|speed\s+profile|cycle\s+time";

/// A clause that says what stays as it is: "keep the speed (as it is)", "hold the altitude
/// where it is", "leave the timing alone", "same shape", "don't touch the speed", "without
/// raising or lowering it", "no sideways change", "the route is fine", "speed stays", "don't go
/// any faster".
fn is_kept(clause: &str) -> bool {
    static KEPT: std::sync::OnceLock<regex::Regex> = std::sync::OnceLock::new();
    let kept = KEPT.get_or_init(|| {
        let thing = format!(r"(?:{KEPT_THINGS})");
        // "the speed", "the path height", "every waypoint", "everything else", "all the waypoints".
        let things = format!(
            r"(?:(?:the|its|your|our|this|that|every|all(?:\s+the)?|current)\s+)?(?:\w+\s+)?{thing}(?:\s+else)?"
        );
        let list = format!(r"{things}(?:\s*(?:,|and|&)\s*{things})*");
        let as_it_is = r"(?:\s+(?:exactly\s+|just\s+)?(?:as\s+(?:it\s+|they\s+)?(?:is|are)|the\s+same|where\s+(?:it\s+is|they\s+are)|alone|unchanged|in\s+place|constant|steady|fixed|intact|untouched))?";
        let fine = r"(?:fine|good|ok|okay|right|correct|perfect|great|spot\s+on|ideal|alright|all\s+right)";
        regex::Regex::new(&format!(
            r"(?ix)^\s*(?:(?:please|just|but|and|so)\s+)*(?:
                (?:keep|hold|leave|maintain|preserve|retain|lock)\s+{list}{as_it_is}
              | (?:the\s+)?same\s+{list}(?:\s+(?:to|from|as|in|of|around|near)\b.*)?
              | (?:don'?t|do\s+not|never)\s+(?:change|touch|alter|modify|adjust|move|shift|mess\s+with)\s+(?:the|a|any|anything|everything|it|its|your|them)\b.*
              | without\s+(?:changing|touching|altering|modifying|adjusting|moving|shifting|raising|lowering|slowing|speeding|going|affecting)\b.*
              | (?:with\s+)?no\s+(?:\w+\s+)?(?:change|changes|shift)\b.*
              | {list}\s*(?:'s|\s+is|\s+are|\s+looks?|\s+seems?|\s+feels?)\s+(?:\w+\s+)?{fine}
              | {list}\s+(?:stays?|unchanged|remains?(?:\s+the\s+same)?|as\s+is|constant|untouched)
              | (?:don'?t|do\s+not|never)\s+(?:go|get|run|move|drive|come)\s+any\s+\w+er
            )\s*$"
        ))
        .expect("the pattern of kept clauses is valid")
    });
    kept.is_match(clause)
}

/// The rest of a command with a clause that says what stays as it is, set off by a comma, a
/// semicolon, "but", "and" or "then": the part after an opening one ("keep the speed, just get
/// closer to the cup") and the part before a closing one ("move it left, but keep the height").
fn without_kept(text: &str) -> Vec<&str> {
    static BOUNDARY: std::sync::OnceLock<regex::Regex> = std::sync::OnceLock::new();
    let boundary = BOUNDARY.get_or_init(|| {
        regex::Regex::new(r"(?i)\s*[,;]\s*|\s+(?:but|and|then)\s+")
            .expect("the clause boundary pattern is valid")
    });
    let mut out = Vec::new();
    for m in boundary.find_iter(text) {
        let (before, after) = (&text[..m.start()], &text[m.end()..]);
        if !after.trim().is_empty() && is_kept(before) {
            out.push(after);
        }
        if !before.trim().is_empty() && is_kept(after) {
            out.push(before);
        }
    }
    out
}

/// The words that open a clause giving the reason for an order.
const REASON_OPENERS: &str = r"so\s+that|so|to|in\s+order\s+to|because|since|for|in\s+case|as";

/// Words that, after ", so", make it the start of a reason ("raise it, so it clears the box")
/// rather than of the order that follows a cause ("the front is blocked, so go back").
const CLAUSE_SUBJECTS: &[&str] = &[
    "it",
    "the",
    "that",
    "this",
    "we",
    "you",
    "i",
    "they",
    "he",
    "she",
    "there",
    "nothing",
    "no",
    "everything",
    "things",
    "our",
    "your",
    "its",
    "my",
    "people",
    "nobody",
];

/// The order of a command with a reason clause set off by a comma or a semicolon, in the
/// order to try: the rest after an opening reason ("to be safe, slow down"), the part after
/// ", so" that follows a cause ("the floor is wet, so slow down"), and the part before a
/// closing reason ("slow down, so nothing spills").
fn without_reason(text: &str) -> Vec<&str> {
    static PATTERNS: std::sync::OnceLock<[regex::Regex; 3]> = std::sync::OnceLock::new();
    let [leading, after_so, trailing] = PATTERNS.get_or_init(|| {
        let re = |p: String| regex::Regex::new(&p).expect("the reason patterns are valid");
        [
            re(format!(
                r"(?i)^\s*(?P<reason>(?:{REASON_OPENERS})\b[^,;]*)[,;]\s*(?P<order>.+)$"
            )),
            re(r"(?i)^(?P<before>[^,;]+)[,;]\s*so\s+(?P<order>(?P<first>[\w']+).*)$".to_string()),
            re(format!(
                r"(?i)^(?P<order>.+?)[,;]\s*(?:{REASON_OPENERS})\b.*$"
            )),
        ]
    });
    let mut out = Vec::new();
    if let Some(c) = leading.captures(text)
        && c.name("reason").is_some_and(|m| opens_reason(m.as_str()))
    {
        out.extend(c.name("order").map(|m| m.as_str()));
    }
    // "ugh, so sluggish": after a call, "so" is how much, not what follows from a reason.
    if let Some(c) = after_so.captures(text).filter(|c| {
        !c.name("before")
            .is_some_and(|m| is_call(&words(m.as_str())))
    }) {
        let first = c.name("first").map_or("", |m| m.as_str()).to_lowercase();
        if first != "that" && !CLAUSE_SUBJECTS.contains(&first.as_str()) {
            out.extend(c.name("order").map(|m| m.as_str()));
        }
    }
    if let Some(c) = trailing.captures(text) {
        out.extend(c.name("order").map(|m| m.as_str()));
    }
    out
}

/// Whether a clause opened by one of `REASON_OPENERS` gives a reason: not "to the left" (a
/// place) nor "as slow as you can" (a comparison).
fn opens_reason(clause: &str) -> bool {
    let words: Vec<String> = clause
        .split_whitespace()
        .map(|w| w.to_lowercase())
        .collect();
    let word = |i: usize| words.get(i).map_or("", String::as_str);
    let place = word(0) == "to"
        && matches!(
            word(1),
            "the" | "a" | "an" | "your" | "my" | "its" | "this" | "that" | "where" | "there"
        );
    let comparison = word(0) == "as" && word(2) == "as";
    // "as usual, …", "as ever", "as expected": a remark on what it does, no reason.
    let remark = word(0) == "as"
        && matches!(
            word(1),
            "usual" | "ever" | "always" | "expected" | "predicted" | "feared" | "suspected"
        );
    !place && !comparison && !remark
}

/// `read` of a command with no reason clause to set aside.
fn read_order(text: &str, names_object: bool) -> Option<LexicalReading> {
    let (said, notation) = notation::plain_words(text);
    let mut reading = read_words(&said, names_object)?;
    // The cue is shown as typed ("+x", "delta z -3 cm", "speed factor 0.8"), not as the words
    // it was read as; the last rewrite is the nearest to what was read.
    let padded = |s: &str| format!(" {s} ");
    let cue = padded(&reading.cue);
    let shown = notation.iter().rev().find_map(|(typed, words)| {
        let words_padded = padded(words);
        if words_padded.contains(&cue) || reading.cue.split(" … ").any(|part| part == words) {
            Some(typed.clone())
        } else {
            cue.contains(&words_padded).then(|| {
                cue.replacen(&words_padded, &padded(typed), 1)
                    .trim()
                    .to_string()
            })
        }
    });
    if let Some(shown) = shown {
        reading.cue = shown;
    }
    Some(reading)
}

fn read_words(text: &str, names_object: bool) -> Option<LexicalReading> {
    // "from now on", "from here on": when, not a distance from something.
    static FROM_NOW: std::sync::OnceLock<regex::Regex> = std::sync::OnceLock::new();
    let from_now = FROM_NOW.get_or_init(|| {
        regex::Regex::new(r"(?i)\bfrom (?:now|here) on\b").expect("the pattern is valid")
    });
    let text = &*from_now.replace_all(text, "");
    let reading = read_sentences(text, names_object);
    // "run it at half speed", "twice as fast", "3x slower": the factor says which way, unless
    // the words describe what the robot does ("you're going at half speed").
    let Some((factor, said)) = crate::amount::stated_speed_factor(text) else {
        return reading;
    };
    // "cut the cycle time in half": a factor of the time it takes is the inverse of speed.
    // The inverse quantities are those whose more is slower ([`READ_ONLY_QUANTITIES`]).
    let of_time = reading.as_ref().is_some_and(|r| {
        r.cue
            .split(" … ")
            .any(|w| quantities().any(|(q, more)| *q == w && *more == Sense::Slower))
    });
    let sense = if (factor < 1.0) != of_time {
        Sense::Slower
    } else {
        Sense::Faster
    };
    match reading {
        Some(r) if r.stated || r.negated || !r.sense.is_speed() => Some(r),
        Some(r) => Some(LexicalReading { sense, ..r }),
        None => Some(LexicalReading {
            sense,
            strength: 1.0,
            cue: said,
            negated: false,
            stated: false,
        }),
    }
}

fn read_sentences(text: &str, names_object: bool) -> Option<LexicalReading> {
    if names_object && let Some(call) = warning_of_object(text) {
        return Some(LexicalReading {
            sense: Away,
            strength: 1.0,
            cue: call,
            negated: false,
            stated: false,
        });
    }
    if let Some(r) = read_after_call(text, names_object) {
        return Some(r);
    }
    // "Good speed. More distance from the cup though.": when only one sentence asks for a
    // change, that one is read on its own (words of the others do not reach into it).
    let sentences = sentences(text);
    // "see that? it swerves right": the sentence after a bare pointer is what it points at.
    if sentences.len() > 1 && only_points(sentences[0]) {
        let pointed = format!("{}? {}", sentences[0], sentences[1..].join(". "));
        if let Some(r) = read_pointing(&pointed, names_object) {
            return Some(r);
        }
    }
    if sentences.len() > 1 {
        // "within a hair of the cup? no, keep away": a sentence that opens with "no" corrects
        // what came before it; it is read without that "no".
        if let Some(last) = sentences.last()
            && let Some(rest) = correction(last)
            && let Some(r) = read_sentence(rest, names_object)
        {
            return Some(r);
        }
        // "Careful! The cup is right there. Back away.": a one-word call for attention is no
        // request when another sentence asks for something.
        let readings: Vec<(usize, LexicalReading)> = sentences
            .iter()
            .enumerate()
            .filter_map(|(i, s)| read_sentence(s, names_object).map(|r| (i, r)))
            .collect();
        let asking: Vec<&LexicalReading> = readings
            .iter()
            .filter(|(i, _)| !is_exclamation(sentences[*i]))
            .map(|(_, r)| r)
            .collect();
        if asking.len() == 1 {
            return Some(asking[0].clone());
        }
        // "rather high, isn't it? go down": sentences that all ask for one change ask for it
        // whatever the whole read at once would say (read at once, the tag no longer ends
        // its sentence, so "high" was read as "go up").
        if let Some(last) = asking.last()
            && asking.iter().all(|r| r.sense == last.sense)
        {
            let whole = read_sentence(text, names_object).filter(|r| r.sense == last.sense);
            return whole.or_else(|| Some((*last).clone()));
        }
        if readings.len() == 1 {
            return readings.into_iter().next().map(|(_, r)| r);
        }
    }
    read_sentence(text, names_object)
}

/// Words of a call for attention besides the [`EXCLAMATIONS`] ("heads up", "mind out").
const MORE_CALLS: &[&str] = &[
    "heads", "up", "mind", "eyes", "wait", "oops", "uh", "oh", "steady", "there",
];

/// Words of alarm or dismay ("yikes", "oh dear", "warning"): a call that says something is
/// wrong, never what to change.
const ALARMS: &[&str] = &[
    "yikes", "eek", "ugh", "gosh", "crikey", "jeez", "geez", "alert", "warning", "danger", "dear",
    "no", "whoops", "argh", "ouch", "yo", "psst", "stop",
];

/// Whether every word of a piece is a word of a call ([`EXCLAMATIONS`], [`MORE_CALLS`],
/// [`ALARMS`]); "no" alone is a correction ("no, the cup"), not a call.
fn is_call(piece: &[String]) -> bool {
    !piece.is_empty()
        && !matches!(piece, [x] if x == "no")
        && piece.iter().all(|x| {
            let x = x.as_str();
            EXCLAMATIONS.contains(&x) || MORE_CALLS.contains(&x) || ALARMS.contains(&x)
        })
}

/// "yikes, that's fast", "heads up, you're drifting right", "careful, the cup is very near":
/// a call before a comma, colon or "!" is read apart from what follows it, which is read on
/// its own when it states what the robot does or the call is one of alarm ("the cup is very
/// near" is a danger; in "careful, near the cup" the call itself says "carefully", slower).
fn read_after_call(text: &str, names_object: bool) -> Option<LexicalReading> {
    let at = text.find([',', ':', '!', ';'])?;
    let call = words(&text[..at]);
    let rest = text[at + 1..].trim_start_matches([',', ':', '!', ';', ' ']);
    let rest_words = words(rest);
    if !is_call(&call) || rest_words.is_empty() {
        return None;
    }
    let r = read_sentences(rest, names_object)?;
    let alarm = call.iter().any(|x| ALARMS.contains(&x.as_str()))
        || call.iter().any(|x| x == "heads" || x == "eyes");
    let statement = rest_words.iter().take(4).any(|x| {
        is_copula(x)
            || matches!(
                x.as_str(),
                "youre" | "its" | "thats" | "theres" | "were" | "im" | "this"
            )
    });
    (alarm || statement || r.stated).then_some(r)
}

/// "whoa, the cup!", "heads up, the cup is right there", "caution: cup ahead": a call for
/// attention and an object named with no word of a change warn of the object (keep clear of
/// it); the call's words, if so.
fn warning_of_object(text: &str) -> Option<String> {
    let pieces: Vec<Vec<String>> = text
        .split([',', '!', '?', ';', ':', '.'])
        .map(words)
        .filter(|w| !w.is_empty())
        .collect();
    let (calls, named): (Vec<&Vec<String>>, Vec<&Vec<String>>) =
        pieces.iter().partition(|w| is_call(w));
    // Where the object is ("the cup is right there", "cup ahead", "cup close by", "cup in the
    // way") is no change.
    let placed = |w: &Vec<String>| {
        let mut w = w.clone();
        loop {
            if let Some(n) = PLACES
                .iter()
                .map(|p| words(p))
                .find_map(|p| (w.len() > p.len() && w.ends_with(&p)).then_some(p.len()))
            {
                w.truncate(w.len() - n);
            } else if w.last().is_some_and(|x| {
                matches!(x.as_str(), "ahead" | "there" | "here" | "right" | "just")
            }) {
                w.pop();
            } else {
                break;
            }
        }
        w.join(" ")
    };
    let says_nothing = named
        .iter()
        .all(|w| scan(&placed(w)).found.is_empty() && !has_change_word(&placed(w)));
    (!calls.is_empty() && !named.is_empty() && says_nothing).then(|| calls[0].join(" "))
}

/// Where an object is, said in a warning ("warning, cup close by"): no change of its own.
const PLACES: &[&str] = &[
    "nearby",
    "close by",
    "near by",
    "within reach",
    "in the way",
    "in your way",
    "on your path",
    "in your path",
    "on the path",
    "in the path",
    "dead ahead",
    "straight ahead",
    "right next to you",
    "next to you",
];

/// The sentences of a command: split at ! ? ; and at a full stop that is not a decimal point
/// ("raise it by 0.5 m").
fn sentences(text: &str) -> Vec<&str> {
    let b = text.as_bytes();
    let mut out = Vec::new();
    let mut start = 0;
    for (i, c) in text.char_indices() {
        let decimal = c == '.' && b.get(i + 1).is_some_and(|n| n.is_ascii_digit());
        if matches!(c, '!' | '?' | ';') || (c == '.' && !decimal) {
            out.push(&text[start..i]);
            start = i + 1;
        }
    }
    out.push(&text[start..]);
    out.retain(|s| !words(s).is_empty());
    out
}

/// A sentence that opens with "no," ("no, keep away"): what follows the "no".
fn correction(sentence: &str) -> Option<&str> {
    let t = sentence.trim_start();
    ["no,", "nope,", "wrong,", "no -", "no –"]
        .iter()
        .find_map(|p| {
            t.get(..p.len())
                .filter(|h| h.eq_ignore_ascii_case(p))
                .map(|_| &t[p.len()..])
        })
}

/// "Careful", "easy", "whoa", "watch out": a call for attention of one or two words.
fn is_exclamation(sentence: &str) -> bool {
    let w = words(sentence);
    w.len() <= 2 && w.iter().all(|x| EXCLAMATIONS.contains(&x.as_str()))
}

/// The words of a call for attention of one or two words.
const EXCLAMATIONS: &[&str] = &[
    "careful",
    "easy",
    "whoa",
    "woah",
    "hey",
    "watch",
    "out",
    "look",
    "oi",
    "attention",
    "caution",
];

fn read_sentence(text: &str, names_object: bool) -> Option<LexicalReading> {
    // "seems to me you're a bit close to the cup", "if you ask me, …": a hedge before what is
    // said changes nothing in it.
    static HEDGED: std::sync::OnceLock<regex::Regex> = std::sync::OnceLock::new();
    let hedged = HEDGED.get_or_init(|| {
        regex::Regex::new(
            r"(?i)^\s*(?:(?:ok|okay|well|so|hmm|honestly)[,\s]+)?(?:it seems to me|seems to me|if you ask me|i feel like|it feels like|feels like|it looks like|looks like|it seems like|seems like|it strikes me|i have a feeling|i get the feeling|in my opinion|to be honest|i'?d say|i would say|maybe|perhaps)(?:\s+that)?[,\s]+",
        )
        .expect("the hedge pattern is valid")
    });
    let text = match hedged.find(text) {
        Some(m) if m.end() < text.len() => &text[m.end()..],
        _ => text,
    };
    if let Some(r) = read_overstated(text, names_object)
        .or_else(|| read_meaning(text, names_object))
        .or_else(|| read_sarcastic_order(text, names_object))
        .or_else(|| read_report(text, names_object))
        .or_else(|| read_gripe(text, names_object))
        .or_else(|| read_pointing(text, names_object))
        .or_else(|| read_statement(text, names_object))
        .or_else(|| read_framed_statement(text, names_object))
    {
        return Some(r);
    }
    // "go ahead and slide left", "sure, go right ahead and lower it": leave to do what follows
    // "and", so "ahead" is no move to the front ("go ahead a bit" still is).
    static GIVING_LEAVE: std::sync::OnceLock<regex::Regex> = std::sync::OnceLock::new();
    let giving_leave = GIVING_LEAVE.get_or_init(|| {
        regex::Regex::new(
            r"(?i)^\s*(?:(?:ok|okay|sure|yes|yeah|yep|fine|alright|right|well|so|then|now|please|by\s+all\s+means)[,\s]+)*(?:(?:you\s+can|you\s+may|feel\s+free\s+to|just)\s+)*go\s+(?:right\s+)?ahead\s+and\s+",
        )
        .expect("the leave pattern is valid")
    });
    if let Some(m) = giving_leave.find(text).filter(|m| m.end() < text.len()) {
        if let Some(r) = read_sentence(&text[m.end()..], names_object) {
            return Some(r);
        }
    }
    // "can't you go a bit higher?", "why don't you slow down", "could you not get nearer the
    // cup": a question that asks for what follows it; "don't hesitate to slow down", "no
    // reason not to go higher": leave to do it. Either way what follows is read as an order,
    // untouched by their negations.
    static ASKING: std::sync::OnceLock<regex::Regex> = std::sync::OnceLock::new();
    let asking = ASKING.get_or_init(|| {
        regex::Regex::new(&format!(
            r"(?i)^{QUESTION_OPENERS}(?:why\s+(?:won['’]?t|don['’]?t|doesn['’]?t|didn['’]?t|wouldn['’]?t|aren['’]?t|isn['’]?t|can['’]?t|couldn['’]?t|not)|can['’]?t|cannot|couldn['’]?t|won['’]?t|wouldn['’]?t|(?:could|would)\s+(?:you|it|we)\s+not|is(?:n['’]?t)?\s+there\s+(?:a|any)\s+way(?:\s+(?:to|for\s+(?:you|it)\s+to|you\s+could|it\s+could))?|(?:don['’]?t|do\s+not|never)\s+hesitate\s+to|(?:(?:there['’]?s|there\s+is)\s+)?no\s+reason\s+not\s+to)\b[,\s]*{QUESTION_SUBJECT}"
        ))
        .expect("the asking pattern is valid")
    });
    if let Some(m) = asking.find(text).filter(|m| m.end() < text.len()) {
        if let Some(r) = read_sentence(&text[m.end()..], names_object) {
            return Some(r);
        }
    }
    // "one more inch and you'd have hit the cup", "a bit faster and it would have knocked the
    // cup over", "i thought you were going to hit the cup": a mishap the robot only just
    // escaped says it came too near (or, after a degree that reads, went too far that way).
    if let Some(r) = near_miss(text, names_object) {
        return Some(r);
    }
    // "i don't think you could go a bit higher, could you?", "i don't imagine there's any way
    // you could slow down", "i'm not sure you could keep further off": a negated belief before a
    // modal of ability is a tentative request, and the negation stops there; before "should",
    // "need to" it passes on, as in any clause ("i don't think you should rush").
    static TENTATIVE: std::sync::OnceLock<regex::Regex> = std::sync::OnceLock::new();
    let tentative = TENTATIVE.get_or_init(|| {
        regex::Regex::new(&format!(
            r"(?i)^{QUESTION_OPENERS}(?:(?:i|we)\s+(?:don['’]?t|do\s+not|didn['’]?t|did\s+not)\s+(?:think|imagine|reckon|expect|guess|suppose|believe|know\s+(?:if|whether))|(?:i['’]?m|i\s+am|we['’]?re|we\s+are)\s+not\s+(?:sure|certain)(?:\s+(?:if|whether))?)\s+(?:that\s+)?(?:there['’]?s\s+(?:any\s+)?way\s+)?(?:you|it|we|the\s+(?:robot|arm|drone|gripper))(?:\s+(?:could|can|might|would|will)|['’](?:d|ll))(?:\s+be\s+able\s+to)?\s+"
        ))
        .expect("the tentative pattern is valid")
    });
    // "you couldn't go a little higher, could you?": a negated modal with its own tag asks.
    static ASKING_TAG: std::sync::OnceLock<regex::Regex> = std::sync::OnceLock::new();
    let asking_tag = ASKING_TAG.get_or_init(|| {
        regex::Regex::new(&format!(
            r"(?i)^{QUESTION_OPENERS}(?:you|it|we)\s+(?:couldn['’]?t|wouldn['’]?t|can['’]?t|won['’]?t)\s+(?P<asked>.+?)[,\s]+(?:could|would|can|will)\s+(?:you|it|we)\s*\?*\s*$"
        ))
        .expect("the tag pattern is valid")
    });
    let asked = tentative.find(text).map(|m| &text[m.end()..]).or_else(|| {
        asking_tag
            .captures(text)
            .and_then(|c| c.name("asked"))
            .map(|m| m.as_str())
    });
    // "i don't think you could be any slower if you tried": no request but a complaint, read
    // with its negation as before.
    static HYPERBOLE: std::sync::OnceLock<regex::Regex> = std::sync::OnceLock::new();
    let hyperbole = HYPERBOLE.get_or_init(|| {
        regex::Regex::new(r"(?i)\bany\s+(?:more|less|\w+er)\b|\bif\s+(?:you|it|we)\s+tried\b")
            .expect("the hyperbole pattern is valid")
    });
    if let Some(r) = asked
        .filter(|rest| !rest.trim().is_empty() && !hyperbole.is_match(rest))
        .and_then(|rest| read_sentence(rest, names_object))
    {
        return Some(r);
    }
    // "mind if it goes higher?", "would you mind if we slowed down", "mind going a bit
    // quicker?": asking leave for what follows, no dislike of it ("mind going fast" with no
    // question is a warning).
    static ASKING_LEAVE: std::sync::OnceLock<regex::Regex> = std::sync::OnceLock::new();
    let asking_leave = ASKING_LEAVE.get_or_init(|| {
        regex::Regex::new(&format!(
            r"(?i)^{QUESTION_OPENERS}(?P<asked>(?:do|would|will)\s+you\s+)?mind(?:\s+(?:terribly|much|awfully|at\s+all))?\s+(?:(?P<if>if)\s+{QUESTION_SUBJECT}|(?P<ing>\w+ing\b))"
        ))
        .expect("the leave pattern is valid")
    });
    if let Some(c) = asking_leave.captures(text) {
        let question = text.trim_end().ends_with('?');
        let rest = match (c.name("if"), c.name("ing")) {
            (Some(_), _) => Some(&text[c.get(0).map_or(0, |m| m.end())..]),
            (None, Some(ing)) if question || c.name("asked").is_some() => {
                Some(&text[ing.start()..])
            }
            _ => None,
        };
        if let Some(r) = rest
            .filter(|rest| !rest.trim().is_empty())
            .and_then(|rest| read_sentence(rest, names_object))
        {
            return Some(r);
        }
    }
    // "why are you rushing past the cup?", "how come you stay so far out", "do you have to go
    // so slowly?", "what's the rush?", "what's it doing so far right?": a question about what
    // the robot does; the other way is wanted ("why do you never go near the cup" too: what it
    // does is keep away).
    static QUESTIONED: std::sync::OnceLock<regex::Regex> = std::sync::OnceLock::new();
    let questioned = QUESTIONED.get_or_init(|| {
        regex::Regex::new(&format!(
            r"(?i)^{QUESTION_OPENERS}(?:why|how\s+come|what['’]?s\s+with|what\s+is\s+with|what['’]?s|what\s+is|what\s+are\s+you\s+doing|what\s+is\s+it\s+doing|what['’]?s\s+it\s+doing|(?:do|does|did)\s+(?:you|it|we|the\s+\w+)\s+(?:really\s+)?(?:have|need)\s+to|must\s+(?:you|it|we|the\s+\w+)|is\s+it\s+(?:really\s+)?necessary\s+to|is\s+there\s+(?:a|any)\s+(?:good\s+)?reason(?:\s+why)?)\b[,\s]*(?:(?:do|does|did|are|is|were|was|has|have|must|should)\s+)?{QUESTION_SUBJECT}"
        ))
        .expect("the question pattern is valid")
    });
    // "what's the best way to get closer to the cup" asks how, not why.
    if let Some(m) = questioned
        .find(text)
        .filter(|m| m.end() < text.len() && !text[m.end()..].contains("way to"))
    {
        if let Some(r) = read_sentence(&text[m.end()..], names_object) {
            return Some(asked_about(r));
        }
    }
    // "bit slow, isn't it", "kind of high, no", "isn't that a bit quick": a tag question
    // says that what it is asked of is what the robot does.
    static TAGGED: std::sync::OnceLock<regex::Regex> = std::sync::OnceLock::new();
    let tagged = TAGGED.get_or_init(|| {
        regex::Regex::new(
            r"(?i)(?:^\s*(?:isn'?t that|isn'?t it|aren'?t you|is that not)\s+|[,\s]+(?:no|isn'?t it|isn'?t that|doesn'?t it|aren'?t you|don'?t you think|eh|huh|innit)\s*[?.!]*\s*$)",
        )
        .expect("the tag pattern is valid")
    });
    if let Some(m) = tagged.find(text) {
        let rest = format!("{} {}", &text[..m.start()], &text[m.end()..]);
        if let Some(r) = read_sentence(&rest, names_object) {
            return Some(what_it_does(r));
        }
    }
    // "the speed is fine but stay further from the cup": what follows "but" is the request;
    // "but not near the cup" is an exception to it, not a request of its own.
    // ASCII lowercasing keeps byte offsets, so `at` indexes `text` too.
    let lower = text.to_ascii_lowercase();
    // "you'll hit the cup if you stay this near", "the cup will topple if you race past it
    // like that": a mishap, then what the robot does that leads to it; the "if" clause is
    // what should change ("you won't hit it if you go left" is the remedy, read as it is).
    if let Some(at) = lower.find(" if you ") {
        let (outcome, cause) = (words(&text[..at]), &text[at + " if you ".len()..]);
        let mishap = outcome.iter().any(|w| is_mishap(w))
            && !outcome
                .iter()
                .any(|w| matches!(w.as_str(), "wont" | "not" | "dont" | "doesnt" | "cant"));
        if let Some(r) = read_clause(cause, names_object).filter(|_| mishap) {
            return Some(what_it_does(r));
        }
    }
    if let Some(at) = lower.rfind(" but ") {
        let after = &text[at + " but ".len()..];
        let exception = words(after)
            .first()
            .is_some_and(|w| matches!(w.as_str(), "not" | "never" | "except"));
        if let Some(r) = read_clause(after, names_object).filter(|_| !exception) {
            return Some(r);
        }
    }
    // "ok so the cup is fragile, so keep off it", "the right is blocked, so go left": a reason,
    // then the order it leads to, read on its own. "go left, so you don't hit the cup", "slow
    // down so that it doesn't spill": a purpose (a clause with its subject) after the request,
    // which is read on its own.
    if let Some((at, sep)) = [", so ", ", therefore ", ", hence ", " so that "]
        .iter()
        .filter_map(|sep| lower.rfind(sep).map(|at| (at, *sep)))
        .max()
    {
        let (before, after) = (&text[..at], &text[at + sep.len()..]);
        let order = sep != " so that "
            && words(after)
                .first()
                .is_some_and(|w| !SUBJECT_WORDS.contains(&w.as_str()));
        let clause = if order { after } else { before };
        if let Some(r) = read_clause(clause, names_object) {
            return Some(r);
        }
    }
    // "the right is blocked, go left", "the camera can't see from there, go up a bit": a
    // statement, then an order after the last comma; the order is the request. So it is after
    // a condition ("if it drifts left, steer right", "when you get close to the cup, back
    // off"): what the condition says the robot does is what the order undoes.
    if let Some(at) = lower.rfind(", ") {
        let (before, after) = (&text[..at], &text[at + 2..]);
        let opening = words(before);
        let statement = opening
            .iter()
            .find(|w| !OPENERS.contains(&w.as_str()))
            .is_some_and(|w| SUBJECT_WORDS.contains(&w.as_str()))
            || opens_condition(&opening)
            || negated_remark(before);
        let ordered = words(after);
        // "the path is off to the right, bring it back" returns it: the two are read together.
        let returning = (0..ordered.len()).any(|k| brings_it_back(&ordered, k));
        let order = ordered
            .first()
            .is_some_and(|w| !SUBJECT_WORDS.contains(&w.as_str()))
            && !returning;
        if let Some(r) = read_clause(after, names_object).filter(|_| statement && order) {
            return Some(r);
        }
    }
    // "back away if it gets close to the cup", "speed up whenever you dawdle": an order, then a
    // condition on what the robot does; the order is the request.
    static TRAILING_CONDITION: std::sync::OnceLock<regex::Regex> = std::sync::OnceLock::new();
    let trailing_condition = TRAILING_CONDITION.get_or_init(|| {
        regex::Regex::new(&format!(
            r"(?i)\s(?:{}|{})\s+(?:it|its|it['’]s|you|you['’]re|we|we['’]re|the)\b",
            CONDITION_WORDS.join("|"),
            CONDITION_PHRASES
                .iter()
                .map(|p| p.replace(' ', r"\s+"))
                .collect::<Vec<_>>()
                .join("|")
        ))
        .expect("the condition pattern is valid")
    });
    if let Some(m) = trailing_condition.find(text) {
        let order = &text[..m.start()];
        let ordered_words = words(order);
        let ordered = ordered_words.first().is_some_and(|first| {
            !SUBJECT_WORDS.contains(&first.as_str()) && !ordered_words.iter().any(|x| is_mishap(x))
        });
        if let Some(r) = ordered.then(|| read_clause(order, names_object)).flatten() {
            return Some(r);
        }
    }
    // "it gets near the cup, stop that", "rushing past the cup isn't safe": what comes before
    // is what the robot should not do.
    let w = words(text);
    if let Some(tail) = REJECTIONS.iter().find(|t| {
        t.len() < w.len() && w.ends_with(&t.iter().map(|x| x.to_string()).collect::<Vec<_>>())
    }) {
        let before = w[..w.len() - tail.len()].join(" ");
        if let Some(r) = read_clause(&before, names_object) {
            return Some(what_it_does(r));
        }
    }
    read_clause(text, names_object)
}

/// "don't worry", "never fear", "no hard feelings", "you've got nothing to fear": a remark
/// that negates, with a word of its own besides the negation ("never, ever …" has none) and no
/// reading ("don't lose heart": "lose" alone asks for nothing); its negation is its own, not
/// that of an order after it.
fn negated_remark(remark: &str) -> bool {
    const NEGATING: &[&str] = &[
        "dont", "not", "never", "no", "nothing", "nobody", "nobodys", "none", "without", "neither",
        "nor",
    ];
    const EMPTY: &[&str] = &[
        "ever", "please", "just", "really", "so", "oh", "at", "all", "do",
    ];
    let w = words(remark);
    w.iter().any(|x| NEGATING.contains(&x.as_str()))
        && w.iter()
            .any(|x| !NEGATING.contains(&x.as_str()) && !EMPTY.contains(&x.as_str()))
        && read_clause(remark, true).is_none()
}

/// "could the robot be any slower?", "any higher and it'll hit the ceiling", "if it drifted any
/// further left, it'd hit the wall": a comparative that the words say the robot could hardly
/// go past says what it does, so the other way is wanted (a comparative asks for itself
/// elsewhere, see [`turn`]).
fn read_overstated(text: &str, names_object: bool) -> Option<LexicalReading> {
    static PATTERNS: std::sync::OnceLock<[regex::Regex; 3]> = std::sync::OnceLock::new();
    let patterns = PATTERNS.get_or_init(|| {
        let re = |p: String| regex::Regex::new(&p).expect("the overstatement patterns are valid");
        let remark_openers = remark_openers();
        [
            // "could you be any faster?", "would the cart care to be any further back?".
            re(format!(
                r"(?i)^{QUESTION_OPENERS}(?:could|can|would|will|might)\s+(?:it|you|we|(?:the|this|that)\s+\w+(?:\s+\w+)?)(?:\s+(?:possibly|honestly|really|even|ever|actually|seriously))*(?:\s+(?:like|care|want)\s+to)?\s+be\s+any\s+(?P<said>[^?]+)"
            )),
            // "any closer to the cup and you'll knock it".
            re(format!(
                r"(?i)^\s*{remark_openers}any\s+(?P<said>.+?)\s+and\s+\S"
            )),
            // "if you went any slower past the cup, you'd stop".
            re(format!(
                r"(?i)^\s*{remark_openers}(?:if|when)\s+(?:\S+\s+){{1,4}}?any\s+(?P<said>[^,;]+)[,;]"
            )),
        ]
    });
    let said = patterns
        .iter()
        .find_map(|re| re.captures(text))?
        .name("said")?
        .as_str();
    let first = words(said).into_iter().next()?;
    let comparative = is_comparative(&first) || matches!(first.as_str(), "more" | "less");
    let r = comparative
        .then(|| read_clause(said, names_object))
        .flatten()?;
    Some(asked_about(r))
}

/// "are you trying to break the sound barrier?", "does the arm want to hug the right side?",
/// "is it afraid of heights?": a question about what the robot means, wants or fears says what
/// it does. What it means is read and turned the other way; what it fears, or is in love with,
/// is read as a place to go ("afraid of the cup": closer, "in love with the cup": so further).
/// "Do you want to …?" is left alone: it offers as often as it mocks.
fn read_meaning(text: &str, names_object: bool) -> Option<LexicalReading> {
    static PATTERN: std::sync::OnceLock<regex::Regex> = std::sync::OnceLock::new();
    let pattern = PATTERN.get_or_init(|| {
        regex::Regex::new(&format!(
            r"(?i)^{QUESTION_OPENERS}(?P<asked>(?:are|is|do|does|did|was|were|have|has)\s+(?P<who>you|it|we|(?:the|this|that)\s+\w+)\s+(?:really\s+|actually\s+|just\s+|got\s+)*)?(?P<verb>trying\s+to|aiming\s+(?:to|for|at)|hoping\s+to|going\s+for|planning\s+to|plans?\s+to|wants?\s+to|in\s+love\s+with|(?:(?:have|has|got)\s+)?a\s+thing\s+(?:for|about)|(?:(?:have|has|got)\s+)?something\s+against|afraid\s+of|scared\s+of|frightened\s+of)\s+(?P<rest>[^?]+?)(?:,?\s+or\s+(?:what|something|anything))?\s*(?P<mark>\?)?\s*$"
        ))
        .expect("the meaning pattern is valid")
    });
    let c = pattern.captures(text)?;
    if c.name("asked").is_none() && c.name("mark").is_none() {
        return None;
    }
    let verb = c.name("verb")?.as_str().to_ascii_lowercase();
    let rest = c.name("rest")?.as_str();
    let who = c.name("who").map(|m| m.as_str().to_ascii_lowercase());
    if verb.starts_with("want") && who.as_deref() == Some("you") {
        return None;
    }
    let feared = ["afraid", "scared", "frightened", "something"]
        .iter()
        .any(|f| verb.contains(f));
    let place = feared
        || ["love", "thing", "aiming for", "aiming at", "going for"]
            .iter()
            .any(|f| verb.contains(f));
    // A place it keeps to or from: "heights" are up high.
    let said = match rest.to_ascii_lowercase().as_str() {
        "heights" => "go up high".to_string(),
        _ if place => format!("go toward {rest}"),
        _ => rest.to_string(),
    };
    let r = read_clause(&said, names_object)?;
    Some(if feared { r } else { asked_about(r) })
}

/// "great, drift even further right, why don't you", "perfect, dawdle by the cup some more",
/// "sure, go ahead and bump the cup": praise before an order that dares, or that asks for even
/// more of a change, or for a collision, is sarcasm: the other way is wanted. "Again" alone dares
/// nothing ("perfect, go left again" may mean it).
fn read_sarcastic_order(text: &str, names_object: bool) -> Option<LexicalReading> {
    static PATTERNS: std::sync::OnceLock<[regex::Regex; 3]> = std::sync::OnceLock::new();
    let [praised, dared, even] = PATTERNS.get_or_init(|| {
        let re = |p: &str| regex::Regex::new(p).expect("the sarcasm patterns are valid");
        [
            re(r"(?i)^\s*(?:(?:oh|ah|yeah)[,\s]+)?(?:great|brilliant|perfect|lovely|fantastic|wonderful|sure|yeah|terrific|marvell?ous|excellent|super|awesome)(?:\s+thing)?\s*[,!.:;]\s*(?P<order>.+)$"),
            re(r"(?i)[,\s]*(?:why\s+don['’]?t\s+you|why\s+not|while\s+you['’]?re\s+at\s+it|see\s+what\s+happens|i\s+dare\s+you|be\s+my\s+guest|some\s+more|even\s+more)\s*[.!?]*\s*$"),
            re(r"(?i)\beven\s+(?:more\s+|further\s+|farther\s+)?\w+er\b"),
        ]
    });
    let order = praised.captures(text)?.name("order")?.as_str();
    let (order, tail) = match dared.find(order) {
        Some(m) => (&order[..m.start()], true),
        None => (order, false),
    };
    const AHEAD: &str = "go ahead and ";
    let (order, ahead) = match order.get(..AHEAD.len()) {
        Some(start) if start.eq_ignore_ascii_case(AHEAD) => (&order[AHEAD.len()..], true),
        _ => (order, false),
    };
    let mishap = ahead && words(order).iter().any(|x| is_collision(x));
    let first = words(order).into_iter().next()?;
    if SUBJECT_WORDS.contains(&first.as_str()) || !(tail || mishap || even.is_match(order)) {
        return None;
    }
    Some(asked_about(read_clause(order, names_object)?))
}

/// Words that open a condition or a time clause ("if it drifts left", "whenever you …").
const CONDITION_WORDS: &[&str] = &[
    "if", "when", "whenever", "once", "while", "until", "anytime",
];

/// Phrases that open a condition or a time clause as [`CONDITION_WORDS`] do.
const CONDITION_PHRASES: &[&str] = &[
    "every time",
    "each time",
    "any time",
    "the moment",
    "as soon as",
];

/// Whether words open with a condition or a time clause ("if …", "as soon as …", "every time
/// …", "the moment …"), perhaps after words that open a remark ("ok so if …").
fn opens_condition(w: &[String]) -> bool {
    let k = w
        .iter()
        .position(|x| !OPENERS.contains(&x.as_str()))
        .unwrap_or(w.len());
    w.get(k)
        .is_some_and(|x| CONDITION_WORDS.contains(&x.as_str()))
        || CONDITION_PHRASES.iter().any(|phrase| {
            let phrase: Vec<&str> = phrase.split(' ').collect();
            starts_with_run(&w[k..], &phrase)
        })
}

/// Words that may open a remark before a report, a feeling or a statement ("honestly, last
/// run …", "ok so it drifts right").
const REMARK_OPENER_WORDS: &[&str] = &[
    "ok",
    "okay",
    "well",
    "so",
    "hmm",
    "honestly",
    "seriously",
    "man",
    "and",
    "but",
    "ugh",
    "frankly",
];

/// [`REMARK_OPENER_WORDS`] (and "look") as a pattern, each with its comma or space.
fn remark_openers() -> String {
    format!(r"(?:(?:{}|look)[,\s]+)*", REMARK_OPENER_WORDS.join("|"))
}

/// Runs, passes and tries: what a report of the last one is about.
const RUNS: &str = r"(?:runs?|go|goes|pass|passes|attempts?|loops?|laps?|tries|try|cycles?|demos?|trials?|tests?|takes?|sessions?|rounds?|sweeps?|passage|outing)";

/// Words that date a run ("last", "previous", "yesterday's").
const BEFORE_NOW: &str =
    r"(?:last|previous|earlier|first|second|latest|final|recent|other|morning|afternoon)";

/// "last run you stayed miles off the cup", "during the demo it sat over to the right", "the
/// previous pass zipped by the cup", "it makes me anxious how close you get to the cup", "i
/// cringe when you shoot by the cup": a report of what the robot did, or a feeling about what
/// it does, says what it does, so the other way is wanted — unless an order follows it ("…,
/// give it more space"), which is the request. What is reported is read as the words would be
/// alone, then turned (see [`asked_about`]; a complaint, "too hasty", is already the fix).
fn read_report(text: &str, names_object: bool) -> Option<LexicalReading> {
    static PATTERNS: std::sync::OnceLock<[regex::Regex; 5]> = std::sync::OnceLock::new();
    let [dated, run_subject, feeling, watching, gerund] = PATTERNS.get_or_init(|| {
        let re = |p: String| regex::Regex::new(&p).expect("the report patterns are valid");
        let remark_openers = remark_openers();
        let connector = r"(?:(?:by|at|with|about|of)\s+)?(?:how|when|whenever|that|every\s+time|each\s+time|to\s+see|seeing|watching)";
        [
            // "earlier you …", "last run it …", "on the previous pass you …".
            re(format!(
                r"(?i)^\s*{remark_openers}(?:earlier(?:\s+on)?|just\s+now|before|yesterday|today|last\s+time|the\s+other\s+day|this\s+(?:morning|afternoon|evening)|(?:last|yesterday['’]?s|today['’]?s|this\s+morning['’]?s)\s+{RUNS}|(?:on|in|during|for|over)\s+(?:the|that|this|my|our|your|yesterday['’]?s|today['’]?s)\s+(?:{BEFORE_NOW}\s+)?{RUNS}(?:\s+before)?)[,\s]+(?P<rest>(?:you|it|we|they|the\s+\w+)\b.*)$"
            )),
            // "the previous pass zipped by the cup", "yesterday's run scraped by the cup".
            re(format!(
                r"(?i)^\s*{remark_openers}(?:(?:the|that|this|my|our|your)\s+(?:very\s+)?{BEFORE_NOW}\s+(?:one|{RUNS})|(?:yesterday['’]?s|today['’]?s|this\s+morning['’]?s)\s+{RUNS}|(?:the|that)\s+(?:demo|trial|test)|(?:the|that)\s+{RUNS}\s+before)\s+(?P<rest>(?:was|were|felt|looked|seemed|went|got|came|had|gave|kept|stayed|crept|flew|shot|ran|drove|swung|slid|sped|tore|rose|sank|fell|hung|sat|stuck|took|made|\w+ed)\b.*)$"
            )),
            // "i'm nervous when you …", "it makes me anxious how …", "it bugs me that …",
            // "it's unnerving how …", "i hate watching you …", "i cringe at how …".
            re(format!(
                r"(?i)^\s*{remark_openers}(?:(?:i|we)(?:['’]m|\s+am|['’]re|\s+are|\s+was|\s+were|\s+get|\s+got|\s+feel|\s+felt|\s+always\s+get)?\s+(?:so\s+|really\s+|a\s+bit\s+|getting\s+|always\s+|kind\s+of\s+)?(?:nervous|anxious|scared|afraid|worried|uneasy|unhappy|annoyed|irritated|bothered|stressed|tense|uncomfortable|frustrated|impatient|restless|bored|fed\s+up|sick\s+of\s+it|on\s+edge|jumpy|hate(?:\s+it)?|dislike|cringe|wince|flinch|groan|shudder|panic|worry|despair|can['’]?t\s+stand|cannot\s+stand|can['’]?t\s+bear|don['’]?t\s+like|do\s+not\s+like|not\s+happy|hold\s+my\s+breath|tense\s+up)|it(?:['’]s|\s+is|\s+was)\s+(?:so\s+|really\s+|a\s+bit\s+|kind\s+of\s+|pretty\s+|quite\s+)?(?:irritating|annoying|unnerving|stressful|tiresome|painful|frustrating|scary|frightening|nerve[-\s]?(?:racking|wracking)|worrying|alarming|boring|tedious|maddening|uncomfortable|awkward|worrisome|disturbing|upsetting|exhausting|agonising|agonizing|excruciating|infuriating)|it\s+(?:really\s+|always\s+)?(?:irritate[sd]|annoy(?:s|ed)|bug(?:s|ged)|bother(?:s|ed)|worr(?:ies|ied)|scare[sd]|frighten(?:s|ed)|unnerve[sd]|stress(?:es|ed)|frustrate[sd]|upset(?:s)?|freak(?:s|ed)|drives|drove|puts|put|makes|made|gets|got|unsettle[sd]|alarm(?:s|ed)|bore[sd])\s+me(?:\s+(?:out|nuts|crazy|mad|up\s+the\s+wall|on\s+edge|nervous|anxious|uneasy|sick|tense|jumpy|impatient|restless))?)\s+{connector}\b[,\s]*(?P<rest>.+)$"
            )),
            // "watching you race around the cup gives me chills".
            re(r"(?i)^\s*(?:watching|seeing)\s+(?P<rest>(?:you|it|the\s+\w+)\s+.+?)\s+(?:gives|makes|is|scares|stresses|drives|freaks|puts|bores|worries|bugs|annoys|unnerves)\b.*$".to_string()),
            // "you whipping past the cup unnerves me".
            re(r"(?i)^\s*(?P<rest>(?:you|it|the\s+\w+)\s+\w+ing\b.*?)\s+(?:\w+s)\s+(?:me|us)(?:\s+(?:out|up))?\s*[.!]*\s*$".to_string()),
        ]
    });
    let (rest, how) = if let Some(c) = dated.captures(text) {
        (c.name("rest")?.as_str().to_string(), false)
    } else if let Some(c) = run_subject.captures(text) {
        (format!("it {}", c.name("rest")?.as_str()), false)
    } else if let Some(c) = feeling.captures(text) {
        let how = text[..c.name("rest")?.start()]
            .to_ascii_lowercase()
            .contains("how");
        (c.name("rest")?.as_str().to_string(), how)
    } else if let Some(c) = watching.captures(text).or_else(|| gerund.captures(text)) {
        (c.name("rest")?.as_str().to_string(), false)
    } else {
        return None;
    };
    if let Some(r) = order_after(&rest, names_object) {
        return Some(r);
    }
    let reported = if how { how_said(&rest) } else { rest };
    turned(&reported, names_object, true)
}

/// "…, give it more space", "…; it can be tighter": an order after what is reported is the
/// request (an order opens with no subject).
fn order_after(rest: &str, names_object: bool) -> Option<LexicalReading> {
    let at = rest.rfind([',', ';'])?;
    let after = rest[at + 1..].trim();
    let order = words(after)
        .first()
        .is_some_and(|w| !SUBJECT_WORDS.contains(&w.as_str()) && w != "so");
    order.then(|| read_sentences(after, names_object)).flatten()
}

/// The reading of words that say what the robot does (a report, a gripe, a remark), turned
/// the other way when they describe it (see [`asked_about`]): a complaint is the fix already;
/// "if anything a bit slower", a comparative, asks for itself; "it never comes forward enough"
/// says what falls short; a noun phrase read only as where ("the slowdown near the cup":
/// "near") gives no reading of its own.
fn turned(said: &str, names_object: bool, described: bool) -> Option<LexicalReading> {
    let r = read_sentences(said, names_object)?;
    let noun_phrase = words(said)
        .first()
        .is_some_and(|w| is_determiner(w) || matches!(w.as_str(), "a" | "an"));
    if noun_phrase && reads_only_where(&r) {
        return None;
    }
    Some(turn(r, said, described))
}

/// A reading of `said` turned the other way when the words describe what the robot does (see
/// [`turned`]).
fn turn(r: LexicalReading, said: &str, described: bool) -> LexicalReading {
    let comparative = r.cue.split_whitespace().last().is_some_and(is_comparative);
    if !described || comparative || words(said).iter().any(|x| x == "enough") {
        return r;
    }
    asked_about(r)
}

/// Words in -er that are no comparative: verbs of motion ("it dithers near the cup", "the
/// drone hovers"), places and time.
const NOT_COMPARATIVES: &[&str] = &[
    "over", "under", "corner", "rather", "dither", "forever", "linger", "loiter", "smother",
    "temper", "hover", "wander", "meander", "saunter", "totter", "falter", "teeter", "scamper",
    "clamber", "lumber", "slither", "steer", "veer", "stagger", "flutter", "quiver", "waver",
    "tower", "order", "enter", "after", "never", "ever", "other", "either", "neither", "together",
    "border", "center", "centre", "counter", "quarter", "meter", "metre", "cover", "hither",
];

/// Whether the last word of a cue is a comparative ("slower", "closer", "further"): it asks
/// for itself, however it is said.
fn is_comparative(word: &str) -> bool {
    word.ends_with("er") && !NOT_COMPARATIVES.contains(&word)
}

/// Whether words open as a description of what the robot does: a subject, a determiner, an
/// -ing form or a word of degree ("you nearly clip the cup", "the dash past the cup",
/// "creeping by the cup", "a little fast"), not an order ("go slower").
fn opens_description(said: &str) -> bool {
    let w = words(said);
    let Some(first) = w.first().map(String::as_str) else {
        return false;
    };
    SUBJECT_WORDS.contains(&first)
        || is_determiner(first)
        || first.ends_with("ing")
        || matches!(
            first,
            "a" | "an"
                | "your"
                | "way"
                | "too"
                | "so"
                | "not"
                | "never"
                | "little"
                | "bit"
                | "slightly"
                | "far"
                | "much"
                | "kind"
                | "sort"
                | "rather"
                | "quite"
                | "how"
                | "no"
                | "all"
        )
}

/// "look at it keeping miles away from the cup", "see how close it gets to the cup", "there it
/// goes again, whizzing round the cup", "off you go, brushing the cup", "caught it again,
/// veering right", "as ever, the arm sagging low", "see it sinking?", "again with the lurch to
/// the right", "it's doing that thing where it pulls to the left", "watch it clip the cup": a
/// remark that points at what the robot is doing describes it, so the other way is wanted (an
/// order after it is the request; "look, go left" and "watch out for the cup" point at
/// nothing).
fn read_pointing(text: &str, names_object: bool) -> Option<LexicalReading> {
    let c = pointing_pattern().captures(text)?;
    // "watch it near the cup", "watch it!": care, not pointing.
    if let Some(verb) = c.name("verb") {
        let verb = verb.as_str().to_ascii_lowercase();
        if matches!(
            verb.as_str(),
            "near"
                | "around"
                | "round"
                | "by"
                | "at"
                | "with"
                | "when"
                | "past"
                | "on"
                | "there"
                | "here"
                | "closely"
                | "now"
                | "please"
                | "though"
        ) {
            return None;
        }
    }
    // The verb "watch it clip the cup" names is part of what it does, and so is the one seen
    // ("see it sinking too low?").
    let rest = match (c.name("verb"), c.name("seen")) {
        (Some(v), _) => format!("it {}", &text[v.start()..]),
        (None, Some(seen)) => text[seen.start()..].to_string(),
        (None, None) => c.name("rest")?.as_str().to_string(),
    };
    let rest = rest.trim();
    let rest_words = words(rest);
    let first = rest_words.first()?;
    if let Some(r) = order_after(rest, names_object) {
        return Some(r);
    }
    // "there it goes, off to the right again": where it goes is said of it too.
    let placed = matches!(
        first.as_str(),
        "off" | "up" | "down" | "over" | "out" | "away" | "back" | "forward" | "into" | "onto"
    );
    // "See how", "notice how", "watch how" take the "how" into the frame; what follows is
    // said after it all the same ("see how tightly it hugs the cup").
    let framed_how = c
        .name("rest")
        .is_some_and(|r| words(&text[..r.start()]).last().is_some_and(|w| w == "how"));
    let (said, described) = match rest.strip_prefix("how ") {
        Some(how) => (how_said(how), true),
        None if framed_how && c.name("verb").is_none() && c.name("seen").is_none() => {
            (how_said(rest), true)
        }
        None => (rest.to_string(), placed || opens_description(rest)),
    };
    described
        .then(|| turned(&said, names_object, true))
        .flatten()
}

/// The frames of [`read_pointing`]: what they point at is `rest` (or, after "watch it", from
/// `verb` on).
fn pointing_pattern() -> &'static regex::Regex {
    static PATTERN: std::sync::OnceLock<regex::Regex> = std::sync::OnceLock::new();
    PATTERN.get_or_init(|| {
        let remark_openers = remark_openers();
        regex::Regex::new(&format!(
            r"(?i)^\s*{remark_openers}(?:(?:oh|just|hey|ooh|wow)[,\s]+)*(?:(?:would\s+you\s+)?look(?:\s+at)?(?:\s+(?:that|this))?|see\s+(?:how\b|(?:that|this|it)\s*\?)|notice(?:\s+how)?|observe(?:\s+how)?|check\s+out(?:\s+how)?|get\s+a\s+load\s+of(?:\s+(?:that|this))?|watch\s+(?:how\b|(?:it|the\s+\w+)\s+(?P<verb>\w+))|(?:see|spot)\s+(?P<seen>it|you|the\s+\w+)\s+\w+ing\b|(?:there|here|off|away)\s+(?:it|she|he|you|we)\s+(?:goes|go|is|are|comes|come)(?:\s+again)?|caught\s+(?:it|you|the\s+\w+)(?:\s+at\s+it)?(?:\s+again)?|same\s+old\s+(?:story|thing)|same\s+as\s+(?:always|ever|usual)|typical|classic|as\s+(?:usual|ever|always)|yet\s+again|once\s+again|(?:not\s+)?(?:this\s+)?again(?:\s+with)?|it['’]?s\s+doing\s+(?:that|the|its)\s+(?:\w+\s+)?thing\s+(?:where|when))[\s,.!?:;-]*(?P<rest>.*)$"
        ))
        .expect("the pointing pattern is valid")
    })
}

/// Nouns for the robot, its parts and its path as the subject of a statement ("the bot
/// drifts right", "this thing crawls", "the end effector nearly hit the cup").
const ROBOT_NOUNS: &[&str] = &[
    "robot",
    "bot",
    "arm",
    "gripper",
    "tool",
    "drone",
    "effector",
    "manipulator",
    "machine",
    "thing",
    "rover",
    "cart",
    "vehicle",
    "platform",
    "path",
    "route",
    "trajectory",
    "motion",
    "course",
    "line",
];

/// Adverbs between a subject and its verb ("it always swings wide", "you just race past").
const VERB_ADVERBS: &[&str] = &[
    "always",
    "never",
    "just",
    "still",
    "constantly",
    "really",
    "totally",
    "basically",
    "nearly",
    "almost",
    "practically",
    "virtually",
    "simply",
    "often",
    "usually",
    "again",
    "even",
    "also",
    "somehow",
    "kinda",
    "kind",
    "sort",
    "of",
    "literally",
    "actually",
    "then",
];

/// Verbs after a subject that ask, wish, foretell or state rather than say what the robot
/// does ("it should go left", "you need to slow down", "it will hit the cup", "it is close"):
/// [`describes`] reads copulas, the requests are orders.
const NOT_DOING: &[&str] = &[
    "is", "are", "was", "were", "be", "been", "am", "seems", "seem", "looks", "look", "feels",
    "feel", "appears", "sounds", "can", "could", "should", "would", "will", "must", "might", "may",
    "shall", "ought", "need", "needs", "needed", "has", "have", "had", "want", "wants", "wanted",
    "gotta", "better", "cant", "cannot", "couldnt", "shouldnt", "wont", "wouldnt", "mustnt",
    "hasnt", "havent", "isnt", "arent", "wasnt", "werent", "please", "too", "so", "and", "or",
    "but", "not",
];

/// Verbs that after "you" still give an order ("you stay close to the cup", "you go left").
const ORDER_VERBS: &[&str] = &[
    "stay", "keep", "remain", "hold", "go", "move", "get", "come", "try", "take", "give", "make",
    "let", "leave", "put", "bring", "shift", "slow", "speed", "turn", "head", "aim", "steer",
    "back", "pull", "push", "lower", "raise", "lift", "drop", "avoid", "approach", "stop", "start",
    "use", "pass", "do",
];

/// Past forms without -ed ("it swung wide of the cup", "the bot rose up").
const IRREGULAR_PAST: &[&str] = &[
    "went", "ran", "flew", "shot", "swung", "slid", "sped", "tore", "rose", "sank", "fell", "hung",
    "sat", "stuck", "took", "came", "kept", "crept", "drove", "got", "gave", "made", "held",
    "swept", "bent", "dove", "drew", "spun", "struck", "hit", "cut", "stood", "strode",
];

thread_local! {
    /// Set while a statement is read again as its words alone (see [`read_statement`]).
    static READING_STATEMENT: std::cell::Cell<bool> = const { std::cell::Cell::new(false) };
}

/// `read` with statements read as their words alone: what [`read_statement`] turns is read
/// once, not again on the way in.
fn reading_no_statement<T>(read: impl FnOnce() -> T) -> T {
    struct Restore(bool);
    impl Drop for Restore {
        fn drop(&mut self) {
            READING_STATEMENT.set(self.0);
        }
    }
    let _restore = Restore(READING_STATEMENT.replace(true));
    read()
}

/// Whether a command opens with a statement of what the robot does: a subject that is the
/// robot, its part or its path ("it", "you", "the bot", "this thing", "the end effector"), and
/// a finite verb that is not "be", a modal or a wish ("swings", "veer", "drooped", "doesn't"),
/// or such a statement after a frame that asks for nothing ("funny how it drifts right").
pub fn states_what_it_does(text: &str) -> bool {
    statement_anywhere(text).is_some()
}

/// Whether [`states_what_it_does`], and then whether the statement denies its verb ("it
/// doesn't slow down at the cup", "you never go left").
fn statement(text: &str) -> Option<bool> {
    statement_as(text, false)
}

/// [`statement`]; `reported`: the words are what someone says the robot does ("the operator
/// says you give the cup a wide berth"), so "you" and a verb that could order is said of it.
fn statement_as(text: &str, reported: bool) -> Option<bool> {
    let w = words(text);
    let mut k = 0;
    while k < w.len()
        && (REMARK_OPENER_WORDS.contains(&w[k].as_str())
            || matches!(w[k].as_str(), "oh" | "yeah" | "now"))
    {
        k += 1;
    }
    let first = w.get(k)?;
    let person = match first.as_str() {
        "it" => 3,
        "you" | "we" => 2,
        x if is_determiner(x) => {
            // "the robot", "the end effector", "this whole thing": a noun within three words,
            // before another determiner ("the plan: the tool crawls" has no such subject).
            let noun = (k + 1..(k + 4).min(w.len()))
                .take_while(|&j| !is_determiner(&w[j]))
                .find(|&j| ROBOT_NOUNS.contains(&w[j].as_str()))?;
            k = noun;
            3
        }
        _ => return None,
    };
    k += 1;
    let mut denied = false;
    let before_adverbs = k;
    while k < w.len() && VERB_ADVERBS.contains(&w[k].as_str()) {
        denied |= w[k] == "never";
        k += 1;
    }
    let habit = k > before_adverbs;
    let verb = w.get(k).map(String::as_str)?;
    if NOT_DOING.contains(&verb) || !verb.chars().all(|c| c.is_ascii_alphabetic()) {
        return None;
    }
    denied |= matches!(verb, "doesnt" | "didnt" | "dont");
    let finite = matches!(verb, "does" | "doesnt" | "did" | "didnt")
        || (person == 2 && matches!(verb, "do" | "dont"))
        || IRREGULAR_PAST.contains(&verb)
        || (verb.len() > 3 && verb.ends_with("ed"))
        || (person == 3
            && verb.len() > 2
            && verb.ends_with('s')
            && !verb.ends_with("ss")
            && !verb.ends_with("us"))
        // "you veer right", "you always stay miles off": a verb after "you", but not one
        // that orders as well ("you stay close to the cup" is an order) unless an adverb says
        // it is what the robot does ("you keep edging right" too).
        || (person == 2
            && !SIDES.iter().any(|(side, _)| *side == verb)
            && !verb.ends_with("ly")
            && (habit
                || reported
                || !ORDER_VERBS.contains(&verb)
                || (verb == "keep" && w.get(k + 1).is_some_and(|x| x.ends_with("ing")))));
    finite.then_some(denied)
}

/// Words that may come before an order without changing it ("so go left", "just check that
/// …").
const ORDER_FILLERS: &[&str] = &["so", "then", "and", "just", "now", "please"];

/// "it swings wide of the cup", "you race past the cup", "the bot drifts right", "this thing
/// dithers", "the arm drooped": a statement of what the robot does ([`states_what_it_does`])
/// says so for every sense, and the other way is wanted — as [`describes`] reads "it is
/// close" — unless an order follows it ("it slid right, so go left"), which is the request. A
/// comparative or a complaint ("you go slower", "it takes forever") is read as it is (see
/// [`turn`]), and so is a denial the words already read as what is missing ("it doesn't slow
/// down at the cup": slower).
fn read_statement(text: &str, names_object: bool) -> Option<LexicalReading> {
    read_stated(text, names_object, statement(text)?)
}

/// [`read_statement`] of a statement found already, which `denied` its verb or not.
fn read_stated(text: &str, names_object: bool, denied: bool) -> Option<LexicalReading> {
    if READING_STATEMENT.get() {
        return None;
    }
    if let Some(at) = text.rfind([',', ';']) {
        let after = words(&text[at + 1..]);
        let start = after
            .iter()
            .position(|x| !ORDER_FILLERS.contains(&x.as_str()))
            .unwrap_or(after.len());
        let ordered = after
            .get(start)
            .is_some_and(|x| !SUBJECT_WORDS.contains(&x.as_str()));
        if ordered && let Some(r) = read_sentences(&after[start..].join(" "), names_object) {
            return Some(r);
        }
    }
    let r = reading_no_statement(|| read_sentences(text, names_object))?;
    // The words of a denial are read as what is missing ("slow down"), which is the request.
    if denied || r.negated {
        return Some(r);
    }
    Some(turn(r, text, true))
}

/// "i noticed that it swings way out around the cup", "for what it's worth, the arm droops",
/// "funny how the drone climbs": a statement of what the robot does after a frame that asks
/// for nothing (no word for a change, no request or condition: not "make sure that it stays
/// left", "when you pass the cup, …") is read as the statement alone ([`read_statement`]).
fn read_framed_statement(text: &str, names_object: bool) -> Option<LexicalReading> {
    if READING_STATEMENT.get() {
        return None;
    }
    let (at, denied) = framed_statement(text)?;
    read_stated(&text[at..], names_object, denied)
}

/// Words of a frame that wishes ("ideally, …", "in a perfect world, …", "the goal is that
/// …"): the statement after it is what should happen, read as it is.
const WISH_FRAMES: &[&str] = &[
    "ideally",
    "hopefully",
    "preferably",
    "perfect",
    "best",
    "goal",
    "plan",
    "dream",
    "aim",
    "target",
    "idea",
];

/// Orders for a result, first in a frame before "that" ("check that it stays left").
const RESULT_ORDERS: &[&str] = &[
    "see", "check", "double", "mind", "verify", "confirm", "watch",
];

/// Where a statement after a frame that asks for nothing starts (see
/// [`read_framed_statement`]), and whether it denies its verb (as [`statement`]).
fn framed_statement(text: &str) -> Option<(usize, bool)> {
    static SPLIT: std::sync::OnceLock<regex::Regex> = std::sync::OnceLock::new();
    let split = SPLIT.get_or_init(|| {
        regex::Regex::new(r"(?i)(?:[,:;]|\s[-–—]+\s*|\b(?:that|how|the\s+way|when|whenever)\b)\s*")
            .expect("the frame pattern is valid")
    });
    let question = text.trim_end().ends_with('?');
    split
        .find_iter(text)
        .find_map(|m| {
            let at_that = m.as_str().trim().eq_ignore_ascii_case("that");
            let denied = statement(&text[m.end()..])?;
            (!frame_asks(&text[..m.start()], at_that, question)).then_some((m.end(), denied))
        })
        .or_else(|| reported_statement(text))
}

/// Verbs of saying, thinking and hearing, and words of hearsay, that report a view of what the
/// robot does ("my boss thinks …", "the log says …", "i've been told …", "apparently …",
/// "rumour has it …"), with "that" after them or not.
const REPORTING: &str = r"(?:says?|said|(?:keeps?\s+|kept\s+)?saying|thinks?|thought|reckons?|reckoned|feels?(?:\s+like)?|felt(?:\s+like)?|claims?|claimed|claiming|insists?|insisted|swears?|swore|mentions|mentioned|notices|noticed|reports|reported|writes|wrote|complains|complained|agrees?|agreed|believes?|believed|suspects?|suspected|hears?|heard|tells?\s+(?:me|us)|told\s+(?:me|us)|(?:i['’]?m|we['’]?re|am|are|is|was|were|been)\s+told|points?\s+out|pointed\s+out|apparently|reportedly|supposedly|allegedly|word\s+is|rumou?r\s+has\s+it)";

/// Where a statement of what the robot does starts after a frame that reports someone's view
/// of it ("the operator says you hug the cup": at "you"; see [`REPORTING`]), and whether it
/// denies its verb. The one who holds the view is said in a few words of their own, with no
/// reading of their own ("move left because the boss says it drifts right" is an order).
fn reported_statement(text: &str) -> Option<(usize, bool)> {
    static FRAME: std::sync::OnceLock<regex::Regex> = std::sync::OnceLock::new();
    let frame = FRAME.get_or_init(|| {
        regex::Regex::new(&format!(
            r"(?i)^(?P<who>[^,;:.!?]*?)\b(?P<verb>{REPORTING})(?:\s+that)?\b[\s,:]*"
        ))
        .expect("the reporting pattern is valid")
    });
    let m = frame.captures(text)?;
    let whole = m.get(0)?;
    // "The boss says you stay off the cup", "our safety officer insists you avoid the cup": a
    // verb of saying or one that also demands passes an order on, so "you" and an order verb
    // after it is the order, not a view.
    let verb = words(&m["verb"]);
    let passes_on = verb.first().is_some_and(|v| {
        matches!(
            v.as_str(),
            "say" | "says" | "said" | "tell" | "tells" | "told"
        ) || v.starts_with("insist")
            || (matches!(v.as_str(), "keep" | "keeps" | "kept")
                && verb.get(1).is_some_and(|x| x == "saying"))
    });
    let rest = &text[whole.end()..];
    // "I hear you, now slide left": a subject and then a mark ends the clause.
    let mut said = rest.split_whitespace();
    let subject_alone = said.next().is_some_and(|t| t.ends_with(CLAUSE_ENDS))
        || said.next().is_some_and(|t| t.starts_with(CLAUSE_ENDS));
    if subject_alone {
        return None;
    }
    let denied = statement_as(rest, !passes_on)?;
    // Read last: the holder's own reading is the costly check.
    let who = words(&m["who"]);
    let holder = who.len() <= 4
        && !who
            .iter()
            .any(|w| REQUESTS.contains(&w.as_str()) || CONDITION_WORDS.contains(&w.as_str()))
        && reading_no_statement(|| read_sentences(&m["who"], true)).is_none();
    holder.then_some((whole.end(), denied))
}

/// Whether the words before a statement ask for something (see [`read_framed_statement`]):
/// empty, a request or a condition on the robot, a wish, an order for a result, a word for a
/// change, or a reading of their own. `at_that`: the statement follows "that"; `question`: the
/// command ends with "?".
fn frame_asks(frame: &str, at_that: bool, question: bool) -> bool {
    let before = words(frame);
    // "i can tell that …", "you can see that …" say what is seen, and "can you see how …",
    // "can you see that …?" point; "can you …", "could you see that it slows …" ask.
    let sees = |k: usize| {
        before[k + 1..]
            .iter()
            .take(2)
            .any(|w| matches!(w.as_str(), "see" | "tell" | "notice"))
    };
    let seen = |k: usize| {
        (k > 0
            && (matches!(before[k - 1].as_str(), "i" | "we")
                || (before[k - 1] == "you" && sees(k))))
            || (sees(k) && (question || !at_that))
    };
    // "if i'm honest, …", "when i watch it, …", "if memory serves, …", "if you ask me, …":
    // a condition on the speaker, not on the robot.
    let about_speaker = |k: usize| {
        let next = |j: usize| before.get(k + j).map(String::as_str);
        CONDITION_WORDS.contains(&before[k].as_str())
            && (matches!(next(1), Some("i" | "im" | "ive" | "id" | "we" | "memory"))
                || (next(1) == Some("you") && matches!(next(2), Some("ask" | "want"))))
    };
    let request = |k: usize| {
        REQUESTS.contains(&before[k].as_str())
            && !(matches!(before[k].as_str(), "can" | "could") && seen(k))
            && !about_speaker(k)
            // The "want" of "if you want my opinion".
            && !(k >= 2 && before[k - 1] == "you" && about_speaker(k - 2))
    };
    // "ideally, it drifts left": a frame that wishes says what should happen.
    let wishes = stems(&before)
        .iter()
        .any(|x| stemmed().wish_frames.contains(x));
    // "see that it rises", "just check that you keep left": an order for a result (not
    // "i can see that …", which reports, nor "see how …", which points).
    let orders_result = at_that
        && before
            .iter()
            .find(|w| !ORDER_FILLERS.contains(&w.as_str()))
            .is_some_and(|w| RESULT_ORDERS.contains(&w.as_str()));
    before.is_empty()
        || wishes
        || orders_result
        || (0..before.len()).any(request)
        || before.ends_with(&["see".to_string(), "to".to_string(), "it".to_string()])
        || frame_has_change(&before)
        || reading_no_statement(|| read_sentences(frame, true)).is_some()
}

/// Whether the words of a frame hold a word for a change ("a snail's pace, that's how it
/// moves" asks for the pace, even where the table cannot read it). Not counted: "enough", which
/// says how much of a change ("oddly enough, …"), and in a frame that says how often ("every
/// time it runs, …", "each time i watch, …") its "time" and a verb of going alone.
fn frame_has_change(frame: &[String]) -> bool {
    let how_often =
        |k: usize| frame[k] == "time" && k > 0 && matches!(frame[k - 1].as_str(), "every" | "each");
    let often = (0..frame.len()).any(how_often);
    let stemmed = stems(frame);
    (0..frame.len()).any(|k| {
        let going = often && SPEED_VERBS.contains(&stemmed[k].as_str());
        !how_often(k) && !going && frame[k] != "enough" && is_change_word(&frame[k])
    })
}

/// [`statement`] at the start of a command or after a frame that asks for nothing.
fn statement_anywhere(text: &str) -> Option<bool> {
    statement(text).or_else(|| framed_statement(text).map(|(_, denied)| denied))
}

/// Whether a sentence only points ("see that?", "look at that!"): the next one says at what.
fn only_points(sentence: &str) -> bool {
    // The sentence comes without its mark ("see that?" is one only with it).
    pointing_pattern()
        .captures(&format!("{sentence}?"))
        .is_some_and(|c| {
            c.name("verb").is_none() && c.name("rest").is_some_and(|r| words(r.as_str()).is_empty())
        })
}

/// Words of praise: what comes before a gripe ("great run, only thing is …").
const PRAISE: &[&str] = &[
    "good",
    "great",
    "nice",
    "lovely",
    "perfect",
    "fine",
    "solid",
    "brilliant",
    "excellent",
    "fantastic",
    "awesome",
    "beautiful",
    "smooth",
    "ideal",
    "love",
    "like",
    "cool",
    "superb",
    "wonderful",
    "neat",
    "decent",
    "spot",
    "bad",
    "well",
    "top",
    "sweet",
    "impressive",
    "grand",
    "super",
    "amazing",
    "stellar",
    "gorgeous",
    "clean",
    "tidy",
];

/// "great run, only thing is you cut it fine near the cup", "love the pace, shame you bolt by
/// the cup", "all good except the near miss with the cup", "the pace is ideal, the line is too
/// far right though": after praise, the one thing wrong says what the robot does (a gripe of
/// a noun, "the rush past the cup", names the motion), so the other way is wanted; a complaint
/// ("too close") is the fix already, and an order after the marker ("only thing is, go
/// slower", "if anything a bit slower") is read as it is.
fn read_gripe(text: &str, names_object: bool) -> Option<LexicalReading> {
    static PATTERNS: std::sync::OnceLock<[regex::Regex; 4]> = std::sync::OnceLock::new();
    let [marked, excepted, though_first, though_last] = PATTERNS.get_or_init(|| {
        let re = |p: &str| regex::Regex::new(p).expect("the gripe patterns are valid");
        [
            re(r"(?i)^(?P<praise>.*?)\b(?:(?:the\s+)?only\s+(?:thing|issue|problem|complaint|niggle|gripe|quibble|downside|catch|worry|concern|snag)\s+(?:is|was)|my\s+(?:one|only|main|single|biggest)\s+(?:gripe|complaint|issue|niggle|quibble|worry|concern|problem)\s+(?:is|was|would\s+be)|(?:one|a|small|tiny|little)\s+(?:niggle|problem|issue|gripe|quibble|complaint|thing)\s*[:\-–]|(?:the\s+)?(?:only\s+)?(?:downside|drawback)\s+(?:is|was)|the\s+(?:catch|snag)\s+(?:is|was)|(?:what\s+a\s+)?(?:shame|pity)(?:\s+(?:about|that))?|if\s+anything)(?:\b|[\s,:])[\s,:]*(?P<gripe>.+)$"),
            re(r"(?i)^(?P<praise>.+?)\b(?:except(?:\s+for|\s+that)?|apart\s+from|aside\s+from|other\s+than|save\s+for|but\s+for|bar)\s+(?P<gripe>.+)$"),
            re(r"(?i)^(?P<praise>.+?),\s*(?:but\s+)?though\s+(?P<gripe>.+)$"),
            re(r"(?i)^(?P<praise>.+),\s*(?P<gripe>[^,]+?)\s+though\s*[.!]*$"),
        ]
    });
    // Praise that asks for nothing itself ("lovely pace", "the speed is spot on"), not an order
    // ("great, now go slower except near the cup").
    let praised = |praise: &str| {
        words(praise).iter().any(|w| PRAISE.contains(&w.as_str()))
            && read_clause(praise, names_object).is_none()
    };
    let gripe = if let Some(c) = marked.captures(text) {
        let praise = c.name("praise").map_or("", |m| m.as_str());
        // With no praise before it, the marker alone says a gripe follows ("shame about the
        // rush"), unless what comes before it asks for a change itself.
        (words(praise).is_empty() || praised(praise) || read_clause(praise, names_object).is_none())
            .then(|| c.name("gripe"))
            .flatten()
    } else {
        [excepted, though_first, though_last].iter().find_map(|re| {
            let c = re.captures(text)?;
            praised(c.name("praise")?.as_str())
                .then(|| c.name("gripe"))
                .flatten()
        })
    }?
    .as_str();
    // "the slowdown near the cup", "you're hasty near the cup": a gripe read only as where
    // says nothing of what is wrong.
    let r = turned(gripe, names_object, opens_description(gripe))?;
    (!reads_only_where(&r)).then_some(r)
}

/// Whether a reading is only where something is: a distance read from a word of place alone
/// ("near", "beside"), as speed commands say where.
fn reads_only_where(r: &LexicalReading) -> bool {
    r.sense.is_distance() && says_where(&r.cue)
}

/// "how close you get to the cup" as "close to the cup", "how low it dips" as "low", "how it
/// drifts right" as "it drifts right", "how much it drifts right" as "it drifts right": the
/// degree after "how", with where it applies (from the first word of place on), without the
/// subject and its verb between them; the clause when the degree only says how much of it.
fn how_said(rest: &str) -> String {
    let w = words(rest);
    if w.first()
        .is_some_and(|x| SUBJECT_WORDS.contains(&x.as_str()))
    {
        return w.join(" ");
    }
    // "how much it drifts right", "how hard you rush past the cup": a word that only says how
    // much, before a clause of its own; the clause says what ("how close it gets" is said by
    // "close"). "How long it takes" and "how far it falls back" say the time and the distance
    // with "long" and "far", kept after the clause.
    if w.first().is_some_and(|x| {
        matches!(
            x.as_str(),
            "much" | "hard" | "badly" | "often" | "long" | "far"
        )
    }) && w
        .get(1)
        .is_some_and(|x| SUBJECT_WORDS.contains(&x.as_str()))
    {
        let clause = w[1..].join(" ");
        return if matches!(w[0].as_str(), "long" | "far") {
            format!("{clause} {}", w[0])
        } else {
            clause
        };
    }
    let mut degree = vec![w.first().cloned().unwrap_or_default()];
    if w.len() > 1
        && (matches!(degree[0].as_str(), "far" | "so" | "very" | "too" | "much")
            || matches!(
                w[1].as_str(),
                "up" | "down" | "out" | "off" | "away" | "over" | "back" | "forward" | "ahead"
            ))
    {
        degree.push(w[1].clone());
    }
    let place = (degree.len()..w.len()).find(|&k| {
        matches!(
            w[k].as_str(),
            "to" | "by"
                | "past"
                | "around"
                | "round"
                | "near"
                | "beside"
                | "from"
                | "of"
                | "at"
                | "next"
                | "along"
                | "alongside"
                | "toward"
                | "towards"
                | "into"
                | "against"
                | "under"
                | "over"
        ) || w[k].starts_with("pass")
    });
    let mut said = degree.join(" ");
    if let Some(k) = place {
        let tail = if w[k].starts_with("pass") {
            std::iter::once("past".to_string())
                .chain(w[k + 1..].iter().cloned())
                .collect::<Vec<_>>()
        } else {
            w[k..].to_vec()
        };
        said = format!("{said} {}", tail.join(" "));
    }
    said
}

/// What may open a question before its question words: "hey, why …", "ok so can't you …".
const QUESTION_OPENERS: &str =
    r"\s*(?:(?:ok|okay|well|so|hmm|honestly|hey|ugh|seriously|come\s+on|and|but|i\s+mean)[,\s]+)*";
/// The subject after a question's verb ("can't *you* …", "why is *the arm* …").
const QUESTION_SUBJECT: &str =
    r"(?:(?:you|it|we|they|the\s+(?:robot|arm|path|route|drone|gripper|trajectory))(?:\s+|$))?";

/// A reading of the words of a question about what the robot does ("why are you so slow", "do
/// you have to go left"): the other way is wanted unless they state a problem ("too fast").
/// Unlike [`what_it_does`], a denial is what it does too ("why do you never go near the cup").
fn asked_about(r: LexicalReading) -> LexicalReading {
    let complaint = all_phrases().any(|p| p.text == r.cue && p.form == Form::Complaint);
    if r.stated || complaint {
        return r;
    }
    LexicalReading {
        sense: r.sense.opposite(),
        stated: true,
        negated: false,
        ..r
    }
}

/// A reading of words that say what the robot does (before "stop that", after "if you" in a
/// warning, in a tag question): the other way is wanted, unless the words already state a
/// problem ("too fast") or deny it.
fn what_it_does(r: LexicalReading) -> LexicalReading {
    if r.negated { r } else { asked_about(r) }
}

/// Whether word `at` of `w` is the "back" of "bring it back" ("put", "get"): it returns the
/// path to where it was, rather than asking for the back.
fn brings_it_back(w: &[String], at: usize) -> bool {
    at >= 2
        && w[at] == "back"
        && w[at - 1] == "it"
        && matches!(w[at - 2].as_str(), "bring" | "put" | "get")
}

/// The start of words for misses and falls ("overshoot", "tips"); with [`COLLISIONS`], what
/// goes wrong ([`is_mishap`]): before "if you …" it makes what follows the cause of it.
const MISHAPS: &[&str] = &[
    "tip",
    "overshoot",
    "undershoot",
    "short",
    "fall",
    "drop",
    "miss",
    "never",
];

/// The start of words for a collision, the mishaps no one asks for ("sure, go ahead and ram
/// the cup" mocks; "go ahead and drop lower" may not): with [`MISHAPS`], what goes wrong.
const COLLISIONS: &[&str] = &[
    "hit", "clip", "bump", "knock", "toppl", "break", "spill", "crash", "scrape", "smash", "damag",
    "hurt", "wreck", "collid", "snag", "graz", "scratch", "bang", "bash", "ram", "whack",
];

/// Whether a word says what goes wrong ("hit", "knocked", "toppling", "overshoot").
fn is_mishap(word: &str) -> bool {
    is_collision(word) || MISHAPS.iter().any(|m| word.starts_with(m))
}

/// The reading of a mishap only just escaped (see [`read_sentence`]): after a degree ("one
/// more inch", "a bit closer", "a fraction faster") and "and … would have", or after "i thought
/// you were going to" / "i thought you'd". The degree's own reading turned round, or, where it
/// reads nothing, further from the thing.
fn near_miss(text: &str, names_object: bool) -> Option<LexicalReading> {
    static AFTER_A_DEGREE: std::sync::OnceLock<regex::Regex> = std::sync::OnceLock::new();
    let after_a_degree = AFTER_A_DEGREE.get_or_init(|| {
        regex::Regex::new(
            r"(?i)^\s*(?P<degree>(?:(?:just|only)\s+)?(?:one|two|three|a|an|any|another|\d+)\b[^,]{0,40}?)\s*,?\s+and\s+(?:you|it|we|the\s+\w+(?:\s+\w+)?)\s*(?:['’]d|would|will|['’]ll|could|might)\s+(?:have|of)\s+(?P<what>.+)$",
        )
        .expect("the near-miss pattern is valid")
    });
    static THOUGHT: std::sync::OnceLock<regex::Regex> = std::sync::OnceLock::new();
    let thought = THOUGHT.get_or_init(|| {
        regex::Regex::new(
            r"(?i)^\s*(?:(?:honestly|seriously|wow|whoa|phew|god)[,\s]+)*(?:i|we)\s+(?:really\s+)?thought\s+(?:that\s+)?(?:you|it|the\s+\w+)\s*(?:(?:were|was)\s+(?:going\s+to|gonna|about\s+to)|['’]d|would)\s+(?P<what>.+)$",
        )
        .expect("the near-miss pattern is valid")
    });
    let (degree, what) = match after_a_degree.captures(text) {
        Some(c) => (
            c.name("degree").map(|m| m.as_str()),
            c.name("what")?.as_str(),
        ),
        None => (None, thought.captures(text)?.name("what")?.as_str()),
    };
    if !words(what).iter().any(|w| is_mishap(w)) {
        return None;
    }
    // Only a comparative says which way it went too far ("a bit faster"); a measure says how
    // near it came ("one more inch", not "inch along").
    let read_degree = degree
        .filter(|d| words(d).iter().any(|w| w.len() > 4 && is_comparative(w)))
        .and_then(|d| read_clause(d, names_object));
    let (sense, strength, negated) = match read_degree {
        Some(r) => (r.sense.opposite(), r.strength, r.negated),
        None if names_object => (Away, 1.0, false),
        None => return None,
    };
    Some(LexicalReading {
        sense,
        strength,
        cue: format!("a near miss: {}", what.trim()),
        negated,
        stated: true,
    })
}

/// Whether a word is one of [`COLLISIONS`] ("bumped", "ramming").
fn is_collision(word: &str) -> bool {
    COLLISIONS.iter().any(|m| word.starts_with(m))
}

/// Words that open a clause with its subject rather than an order ("…, so you don't hit it").
const SUBJECT_WORDS: &[&str] = &[
    "you", "youre", "it", "its", "we", "were", "i", "im", "the", "that", "thats", "this", "they",
    "he", "she", "there", "theres", "nothing",
];

/// What a command may end in to say the motion before it is unwanted.
const REJECTIONS: &[&[&str]] = &[
    &["stop", "that"],
    &["stop", "it"],
    &["stop", "doing", "that"],
    &["dont", "do", "that"],
    &["quit", "that"],
    &["quit", "it"],
    &["cut", "it", "out"],
    &["cut", "that", "out"],
    &["isnt", "safe"],
    &["is", "not", "safe"],
    &["is", "unsafe"],
    &["is", "dangerous"],
    &["is", "risky"],
    &["is", "too", "risky"],
    &["isnt", "ok"],
    &["is", "not", "ok"],
    &["isnt", "okay"],
    &["is", "not", "okay"],
    &["is", "a", "bad", "idea"],
    &["isnt", "good"],
    &["is", "bad"],
    &["i", "dont", "like", "that"],
    &["i", "dont", "like", "it"],
    &["fix", "it"],
    &["drives", "me", "mad"],
    &["drives", "me", "crazy"],
    &["drives", "me", "nuts"],
    &["drives", "me", "up", "the", "wall"],
    &["is", "driving", "me", "mad"],
    &["is", "driving", "me", "crazy"],
    &["annoys", "me"],
    &["bugs", "me"],
    &["is", "annoying"],
    &["gets", "on", "my", "nerves"],
    &["fix", "that"],
    &["undo", "that"],
];

fn read_clause(text: &str, names_object: bool) -> Option<LexicalReading> {
    let Scan {
        found, strength, ..
    } = scan(text);
    let pick = |keep: &dyn Fn(Sense) -> bool| {
        let mut of_kind = found.iter().filter(|c| keep(c.sense));
        of_kind
            .clone()
            .find(|c| !c.described)
            .or_else(|| of_kind.next())
    };
    let direction = pick(&|s| matches!(s, Sense::Direction(_)));
    let distance = names_object.then(|| pick(&Sense::is_distance)).flatten();
    let mut strength = strength;
    let cue = match pick(&Sense::is_speed) {
        // "inch the route forward": a small move that way, not a slower one ("creep near the
        // cup" is slower near it).
        // "creep closer to the cup" likewise.
        Some(c)
            if MANNER_VERBS.contains(&c.text.as_str())
                && direction
                    .or(distance.filter(|d| !says_where(&d.text)))
                    .is_some() =>
        {
            strength = strength.min(0.7);
            direction.or(distance)
        }
        // "you are too cautious around the cup, get closer": a request beats a complaint (but
        // "too slow near the cup" is a speed near it).
        Some(c)
            if c.complaint && distance.is_some_and(|d| !d.complaint && !says_where(&d.text)) =>
        {
            distance
        }
        Some(c) => Some(c),
        None => distance.or(direction),
    }?;
    // "don't go too fast" is still slower; "you're not close to the cup" asks for closer.
    let flips = cue.negated && (!cue.complaint || cue.described);
    Some(LexicalReading {
        sense: if flips {
            cue.sense.opposite()
        } else {
            cue.sense
        },
        strength,
        cue: cue.text.clone(),
        negated: flips,
        // A negated description ("you're not close to the cup") asks for its phrase again.
        stated: cue.stated && !flips,
    })
}

/// A sense found in a command.
struct Cue {
    at: usize,
    sense: Sense,
    text: String,
    /// A complaint states the problem: a negation does not flip it again.
    complaint: bool,
    /// A description of what the robot does ("you are crawling"); a fix stated in the same
    /// command ("…, speed it up") wins over it.
    described: bool,
    negated: bool,
    /// The sense is the opposite of the words' own: they state a problem.
    stated: bool,
}

/// The senses found in a command, left to right.
struct Scan {
    found: Vec<Cue>,
    /// Whether the last negation reaches the end of the command ("don't forget to …" does not).
    negation_open: bool,
    strength: f64,
}

fn scan(text: &str) -> Scan {
    let w = words(text);
    let st = stems(&w);
    let is = |i: usize, list: &[&str]| i < w.len() && list.contains(&w[i].as_str());
    // Table phrases, longest first; `covered[i]` is the phrase over word i.
    let mut phrases: Vec<(usize, usize, &'static Phrase)> = Vec::new();
    let mut negators: Vec<usize> = Vec::new();
    let mut close_negated: Vec<usize> = Vec::new();
    let mut not_next = false;
    let mut too_ends: Vec<usize> = Vec::new();
    // "so slow", "not so close": a complaint only right before a phrase ("so much closer" is
    // an amount).
    let mut so_ends: Vec<usize> = Vec::new();
    let mut strength = 1.0;
    let mut i = 0;
    while i < w.len() {
        if is(i, TOO) {
            too_ends.push(i + 1);
        }
        if is(i, &["so"]) {
            so_ends.push(i + 1);
        }
        // "such a crawl around the cup", "what a crawl": an exclamation of too much of it.
        if is(i, &["such", "what"]) && is(i + 1, &["a", "an"]) {
            so_ends.push(i + 2);
        }
        if is(i, CLOSE_NEGATORS) {
            close_negated.push(i + 1);
        }
        // "instead of going left, go right", "lower rather than higher", "the opposite of
        // right": the next phrase is what is not wanted.
        if (is(i, &["instead", "opposite"]) && is(i + 1, &["of"]))
            || (is(i, &["rather"]) && is(i + 1, &["than"]))
        {
            not_next = true;
        }
        let hit = entries().iter().find(|(ws, token)| {
            let text = if matches!(token, Token::Phrase(_)) {
                &st
            } else {
                &w
            };
            ws.len() <= text.len() - i && ws.iter().zip(&text[i..]).all(|(a, b)| a == b)
        });
        // "right next to", "right by", "up against": "just", not a side, unless a longer
        // phrase of the table starts here ("right next to").
        let next_to = |k: usize| is(k, &["next"]) && is(k + 1, &["to"]);
        // "move it right by a bit" is a side with an amount, not "just by".
        let amount = |k: usize| {
            is(
                k,
                &["slightly", "somewhat", "some", "more", "further", "abit"],
            ) || (is(k, &["a"]) && is(k + 1, &["bit", "little", "touch", "tad", "notch", "hair"]))
        };
        let just = (w[i] == "right"
            && ((is(i + 1, AFTER_JUST) && !amount(i + 2)) || next_to(i + 1)))
            || (w[i] == "up" && (is(i + 1, &["against", "alongside", "beside"]) || next_to(i + 1)))
            // "you ended up too high": a particle.
            || (w[i] == "up" && i > 0 && st[i - 1] == "end");
        if just && hit.is_none_or(|(ws, _)| ws.len() == 1) {
            i += 1;
            continue;
        }
        // "watch the speed": a quantity after a determiner is a noun, not the verb "speed".
        // "a safe speed": after an article and an adjective too.
        let determiner = |k: usize| {
            is(
                k,
                &["the", "your", "its", "my", "our", "this", "that", "a", "an"],
            )
        };
        let noun = i > 0
            && (determiner(i - 1) || (i > 1 && determiner(i - 2) && is(i - 1, CAUTIOUS)))
            && quantities().any(|(q, _)| *q == w[i]);
        let hit = hit.filter(|(ws, _)| !(noun && ws.len() == 1));
        match hit {
            Some((ws, token)) => {
                match token {
                    Token::Phrase(p) => {
                        if std::mem::take(&mut not_next) {
                            close_negated.push(i);
                        }
                        phrases.push((i, i + ws.len(), p))
                    }
                    // "never mind, go left": no negation of what follows.
                    Token::Negator if w[i] == "never" && is(i + 1, &["mind"]) => {}
                    Token::Negator => negators.push(i),
                    // "too much room" is an amount, not "much closer".
                    Token::Intensity(_) if w[i] == "much" && i > 0 && is(i - 1, TOO) => {}
                    Token::Intensity(s) => {
                        strength = *s;
                        if w[i] == "far" && is(i + 1, TOO) {
                            too_ends.push(i + 2);
                        }
                    }
                }
                i += ws.len();
            }
            None => i += 1,
        }
    }
    let Stemmed {
        more,
        less,
        contact_verbs: contact,
        ..
    } = stemmed();
    let clauses = clause_starts(text);
    let watched_speed = attention(&clauses, &w, &mut phrases);
    let negations = negations(&clauses, &w, &st, &mut phrases, &negators, &close_negated);
    let negated_at = |a: usize| negations.negates(a);
    // A cue's own negation: also "no" or "without" right before it ("no rushing", "no more
    // speed").
    let negated_here = |a: usize| negated_at(a) || close_negated.contains(&a);
    let covered = |j: usize| phrases.iter().find(|(a, b, _)| (*a..*b).contains(&j));
    let negation_open = negated_at(w.len());
    let mut found: Vec<Cue> = Vec::new();
    let mut consumed: Vec<usize> = Vec::new();
    // Quantities a copula describes: a phrase over them says nothing more.
    let mut described_quantities: Vec<usize> = Vec::new();
    // A quantity with the word that changes it, within three words either side, unless a
    // speed or distance phrase of the table already reads those words.
    for (q, word) in w.iter().enumerate() {
        let Some(&(_, grows)) =
            quantities().find(|(s, _)| word == s || word.strip_suffix('s') == Some(s))
        else {
            continue;
        };
        if word == "time" && !(q > 0 && is(q - 1, TIME_KINDS)) {
            continue;
        }
        // "the gap to the cup is too large": past the object, up to three words after a
        // copula that follows the quantity.
        // "the speed at the cup isn't great enough": a denied copula too.
        let copula = (q + 1..(q + 7).min(w.len()))
            .find(|&j| is_copula(&w[j]) || is(j, &["isnt", "arent", "wasnt", "werent"]));
        // A longer speed or distance phrase of the table already reads it ("reduce the
        // speed"); the verb "speed" alone does not.
        let phrased = copula.is_none()
            && covered(q)
                .is_some_and(|(a, b, p)| b - a > 1 && !matches!(p.sense, Sense::Direction(_)));
        // "speed it up", "slow things down": the quantity is the verb, its particle the change.
        let particle = (q + 2 < w.len()
            && is(q + 1, &["it", "that", "this", "things", "everything"])
            && (more.contains(&st[q + 2]) || less.contains(&st[q + 2])))
        .then(|| (q + 2, more.contains(&st[q + 2])));
        let end = copula.map_or(q + 4, |c| (c + 4).max(q + 4));
        let window = q.saturating_sub(4)..end.min(w.len());
        let change = window
            .filter(|&j| j != q)
            .filter_map(|j| {
                // "much", "little": only "too much room", "so little room".
                let after_too = j > 0 && (is(j - 1, TOO) || is(j - 1, &["so"]));
                let amount = |list: &[&str]| after_too && is(j, list);
                // "a good distance", "a safe margin": enough of it.
                let ample = grows == Away && j + 1 == q && is(j, AMPLE);
                let up = more.contains(&st[j])
                    || is(j, &["enough", "such"])
                    || amount(&["much", "many"])
                    || ample;
                // "a good distance off the cup": "off" is a preposition there.
                // "take a few centimetres off the gap" reduces it.
                let preposition = j > q
                    && is(j, &["off"])
                    && is(j + 1, &["the", "your", "that", "this", "a", "an"]);
                // "a safe speed", "a gentle pace": less of it.
                let cautious = grows == Faster && j + 1 == q && is(j, CAUTIOUS);
                // "at a slower pace", "a quicker speed": the adjective right before it.
                let slower = grows == Faster && j + 1 == q && is(j, &["slower", "slow"]);
                let faster = grows == Faster && j + 1 == q && is(j, &["faster", "quicker"]);
                let up = up || faster;
                let down = slower
                    || (less.contains(&st[j]) && !preposition)
                    || amount(&["little", "few"])
                    || cautious;
                (up || down).then_some((j, up))
            })
            // A verb before the quantity ("boost the speed close to …") decides over words
            // after it; then the nearest.
            .min_by_key(|(j, _)| (*j > q, j.abs_diff(q)));
        let change = particle.or(change);
        // "give the cup room", "leave it some space": an order to have it is more of it.
        let change = change.or_else(|| {
            (grows == Away)
                .then(|| {
                    (q.saturating_sub(4)..q).find(|&j| {
                        is(j, &["give", "leave", "allow", "make"]) && !states(&w, &st, j)
                    })
                })
                .flatten()
                .map(|j| (j, true))
        });
        let Some((j, up)) = change else { continue };
        // "the pace isn't gentle enough", "the gap is not small enough": the adjective before
        // "enough" says which way, and a denial before it asks for more of that.
        let scale = |k: usize| {
            if more.contains(&st[k]) || is(k, HIGH_ON_SCALE) {
                Some(true)
            } else if less.contains(&st[k]) || is(k, CAUTIOUS) || is(k, LOW_ON_SCALE) {
                Some(false)
            } else {
                None
            }
        };
        let (j, up) = match w[j] == "enough" && j > 0 && j - 1 != q {
            true => scale(j - 1).map_or((j, up), |u| (j - 1, u)),
            false => (j, up),
        };
        let short_of = is(j + 1, &["enough"]) && denied(&w, j) && j != q;
        // "bump up the standoff", "crank up the speed": the verb of the particle is part of
        // the change, not a phrase of its own ("bump" as contact).
        if j > 0 && j < q && is(j, &["up", "down"]) && is(j - 1, PARTICLE_VERBS) {
            consumed.push(j - 1);
        }
        // Unless a verb before it changes it ("cut the detour around the cup") or a copula
        // describes it ("the detour around the cup is too big").
        if phrased && j > q {
            continue;
        }
        // "too much room" asks for less; "not enough room", "too little room" for more.
        // "such a distance" is too much of it.
        // "such a big gap" too.
        let too = (j > 0 && (is(j - 1, TOO) || is(j - 1, &["so"])))
            || w[j] == "such"
            || (j > 1 && is(j - 2, &["such"]) && is(j - 1, &["a", "an"]));
        let not_enough = (w[j] == "enough" && negated_at(j)) || short_of;
        // "we're leaving a huge gap by the cup", "the speed near the cup is high": how much
        // there is, so the other way is wanted.
        // "make sure the pace is low", "i want the gap big": the state asked for, not one
        // complained of.
        let wished = w[..q.min(j)].iter().any(|x| WISHES.contains(&x.as_str()));
        let state = is(j, STATE_WORDS)
            && !wished
            && (copula.is_some_and(|c| c < j) || states(&w, &st, q.min(j)));
        // "the pace is not high enough": a denied amount asks for more of it.
        let (too, state) = (too && !short_of, state && !short_of);
        let complaint = too || not_enough || state;
        let more_wanted = if too || state { !up } else { up };
        let sense = if more_wanted { grows } else { grows.opposite() };
        consumed.extend([j, q]);
        if copula.is_some() {
            described_quantities.push(q);
        }
        found.push(Cue {
            at: q.min(j),
            sense,
            text: format!("{} … {}", w[q.min(j)], w[q.max(j)]),
            complaint,
            described: false,
            negated: negated_here(q.min(j)) && !not_enough,
            stated: too || state,
        });
    }
    for &(a, b, p) in &phrases {
        // Words a quantity used ("the speed down", the verb "speed … up") say nothing more.
        if (matches!(p.sense, Sense::Direction(_)) || b - a == 1)
            && (a..b).any(|j| consumed.contains(&j))
        {
            continue;
        }
        if (a..b).any(|j| described_quantities.contains(&j)) {
            continue;
        }
        // "heads up", "eyes up": a call for attention, not up; "top notch", "top job": praise.
        if p.text == "up" && a > 0 && is(a - 1, &["heads", "eyes"]) {
            continue;
        }
        if p.text == "top"
            && is(
                b,
                &[
                    "notch", "job", "stuff", "work", "marks", "class", "quality", "drawer",
                ],
            )
        {
            continue;
        }
        // "a few inches away": a measure, not the verb "inch".
        if p.text == "inch" && a > 0 && (is(a - 1, COUNTS) || w[a - 1].parse::<f64>().is_ok()) {
            continue;
        }
        // "Good speed.": a quantity praised, not the verb "speed".
        if b - a == 1
            && a > 0
            && is(
                a - 1,
                &[
                    "good", "nice", "great", "fine", "perfect", "decent", "ok", "okay",
                ],
            )
            && quantities().any(|(q, _)| *q == w[a])
        {
            continue;
        }
        // "keep within a safe distance of the cup": the amount decides.
        if p.text == "within" && (b..(b + 4).min(w.len())).any(|j| consumed.contains(&j)) {
            continue;
        }
        // What follows the phrase (and its object), up to the next phrase: "you avoid the cup
        // too much" is a complaint; "you don't avoid the cup enough" asks for more of it.
        let next = phrases
            .iter()
            .map(|&(a2, _, _)| a2)
            .filter(|&a2| a2 >= b)
            .min()
            .unwrap_or(w.len());
        let tail = b..next.min(b + 6);
        // "…, too clear": "too" with a word of the phrase itself.
        let own = |k: usize| k < w.len() && st[a..b].contains(&st[k]);
        let excess = tail.clone().any(|k| {
            is(k, &["too", "so"])
                && (is(k + 1, &["much", "often", "widely", "hard", "strongly"]) || own(k + 1))
        });
        // "you cleared the cup by a mile": said of what the robot did, far too much of it.
        let by_a_mile = tail.clone().any(|k| {
            is(k, &["by"])
                && (is(k + 1, &["miles", "far"])
                    || (is(k + 1, &["a"]) && is(k + 2, &["mile", "long", "wide", "lot"])))
        }) && (w[a].ends_with("ed") || subject_before(&w, a).is_some());
        let excess = excess || by_a_mile;
        let enough = !p.text.contains("enough") && tail.clone().any(|k| is(k, &["enough"]));
        // "watch your speed", "mind how fast you go": slower, whatever the speed word says.
        if watched_speed.contains(&a) {
            found.push(Cue {
                at: a,
                sense: Slower,
                text: p.text.to_string(),
                complaint: true,
                described: false,
                negated: false,
                stated: false,
            });
            continue;
        }
        let mut sense = p.sense;
        // "toward the front" is a side, not an object.
        if p.sense.is_distance() {
            let side = |k: usize| SIDES.iter().find(|(side, _)| is(k, &[side]));
            // "away from the floor" is up.
            if let Some((_, d)) = side(b + 1).filter(|_| is(b, &["the", "your"])) {
                sense = Sense::Direction(if p.sense == Away { d.opposite() } else { *d });
            }
        }
        // "too far to the left", "too far out in front".
        let too = too_ends
            .iter()
            .any(|&e| {
                // "you slowed down too much, pick it up": only a relation follows "too much".
                e == a
                    || (is_relation(p.form)
                        && ((e + 1 == a && is(e, &["far", "much"]))
                            || (e + 2 == a
                                && is(e, &["far", "much"])
                                && is(e + 1, &["out", "over", "off"]))))
            })
            // "so slow", "don't keep so far back from the cup".
            || so_ends.iter().any(|&e| e == a || (e + 1 == a && is(e, &["far"])))
            // "nearly touching the cup", "it almost clips the cup".
            || (sense == Toward && a > 0 && is(a - 1, ALMOST))
            // "that came within a whisker of the cup": how close it came.
            || (sense == Toward
                && p.text.starts_with("within")
                && a > 0
                && is(a - 1, PAST_MOTION)
                && (a == 1 || is(a - 2, REPORTERS)))
            // "it keeps bumping into the cup", "the arm clips the cup"; "you'll clip the right
            // side" too (a side, so a direction now).
            || (p.sense == Toward && contact.contains(&st[a]) && !is(a, CONTACT_VERBS))
            // "you'll hit the cup", "it might clip the cup", "you hit the cup": a warning or a
            // report, not an order.
            || (p.sense == Toward
                && is(a, CONTACT_VERBS)
                && a > 0
                && (is(a - 1, &["youll", "itll", "will", "might", "gonna"])
                    // "the cup gets hit a lot", "it was clipped": a passive report.
                    || is(a - 1, &["gets", "got", "getting", "being", "been", "was", "is"])
                    || subject_before(&w, a).is_some()));
        let plain = p.form != Form::Complaint;
        // "you are speeding", "it crawls": a description of what the robot does is a complaint.
        // "that's dangerously close to the cup", "this is painfully slow", "you're brushing
        // the cup"; "the route leans right", "the path is off to the left".
        let described = plain
            && match sense {
                // "it has dropped too far": the phrase is the reported move itself.
                Sense::Direction(_) => {
                    describes_place(&w, &st, a, true)
                        || (w[a].ends_with("ed") && describes_place(&w, &st, a + 1, true))
                }
                _ if sense.is_speed() => {
                    describes(&w, &st, a, false) || (p.text.starts_with("like ") && likened(&w, a))
                }
                // "the route bends away from the cup" (a verb of lying, not a report: "you
                // stayed away from the cup" may be praise).
                _ => {
                    (is_relation(p.form) || w[a].ends_with("ing"))
                        && (describes(&w, &st, a, true) || describes_place(&w, &st, a, false))
                }
            };
        // "the path is not far enough to the left", "you never come close enough to the cup",
        // "you don't keep far enough away from the cup": short of the phrase, so more of it.
        let enough_before = a > 0
            && (is(a - 1, &["enough"])
                || (a > 1 && is(a - 2, &["enough"]) && is(a - 1, &["over", "out", "away"])));
        let short_of = (enough_before || p.text.contains("enough") || enough) && denied(&w, a);
        let described = described && !short_of;
        let complaint = !plain || (too && plain) || described || excess || enough || short_of;
        let flip_here = ((too && plain) || described || excess) && !short_of;
        found.push(Cue {
            at: a,
            sense: if flip_here { sense.opposite() } else { sense },
            text: p.text.to_string(),
            complaint,
            described,
            negated: negated_here(a),
            stated: flip_here,
        });
    }
    // "the path is off to the right, bring it back": "back" returns the path there, unless it
    // is the only direction of the command ("bring it back a bit").
    let returning = |c: &Cue| c.text == "back" && brings_it_back(&w, c.at);
    // "the right side is too crowded, move left": a side named as what a sentence is about
    // is no request when another direction is asked for.
    let subject_side = |c: &Cue| {
        matches!(c.sense, Sense::Direction(_))
            && c.at > 0
            && is(c.at - 1, &["the", "that", "this"])
            && is(c.at + 1, &["side", "part", "half", "edge", "end"])
            && (is_copula(w.get(c.at + 2).map_or("", |x| x.as_str()))
                || is(c.at + 2, &["gets", "feels", "seems"]))
    };
    let directions = found
        .iter()
        .filter(|c| matches!(c.sense, Sense::Direction(_)) && !returning(c) && !subject_side(c))
        .count();
    if directions > 0 {
        found.retain(|c| !returning(c) && !subject_side(c));
    }
    found.sort_by_key(|c| c.at);
    Scan {
        found,
        negation_open,
        strength,
    }
}

/// Predicates of dislike or failure that VADER's lexicon does not score ("i don't object to
/// you moving left", "i don't mind if you hurry").
const DISLIKED: &[&str] = &["object", "mind"];

/// Words VADER scores as negative whose negation still reaches the action they introduce:
/// "don't bother slowing down", "never risk getting close", "don't make the mistake of rushing".
const PASSING_NEGATION: &[&str] = &["bother", "risk", "mistake", "danger", "dare"];

/// Whether a word is a predicate of dislike or failure: negative in VADER's sentiment lexicon
/// (Hutto & Gilbert, 2014; at least as negative as "forget", so not "hard" or "sorry") or in
/// [`DISLIKED`]; a word VADER does not score, by the words of its commonest sense in WordNet
/// ("averse": disinclined, reluctant, …); and not a word that negates by itself.
fn dislikes(word: &str, stem: &str, verb_first: bool) -> bool {
    let valence = valences();
    let negative = |w: &str| valence.get(w).is_some_and(|v| *v <= NEGATIVE_VALENCE);
    let lists = stemmed();
    // More of its WordNet words negative than positive.
    let by_wordnet = || {
        let scores: Vec<f64> = predicate_words(word, verb_first)
            .iter()
            .filter_map(|w| valence.get(w.as_str()).copied())
            .collect();
        let negatives = scores.iter().filter(|&&v| v <= NEGATIVE_VALENCE).count();
        let positives = scores.iter().filter(|&&v| v >= -NEGATIVE_VALENCE).count();
        negatives > positives
    };
    let disliked = negative(word)
        || lists.disliked.iter().any(|s| s == stem)
        || (!valence.contains_key(word) && by_wordnet());
    // "the cart leaning right": the robot is the subject, no predicate ("cart" is a verb too).
    disliked
        && !ROBOT_NOUNS.contains(&word)
        && !lists.passing_negation.iter().any(|s| s == stem)
        && !NEGATORS.contains(&word)
        && !DENIALS.contains(&word)
        && !CLOSE_NEGATORS.contains(&word)
}

/// Whether a phrase is a word of attention ("mind", "watch out for"): read only where it
/// stands before an object or the speed, so no template for the field engine's similarity
/// (short and common, "mind the object" would be the nearest sentence to many a misspelt one).
pub fn is_attention(phrase: &Phrase) -> bool {
    ATTENTION.iter().any(|a| a.text == phrase.text)
}

/// Words of care that, like the words of attention, make "how fast" a warning ("careful how
/// fast you go").
const CARE: &[&str] = &["careful", "mindful", "wary", "cautious"];

/// Reads words of attention among `phrases` (of a command `w` with its `clauses`): said of the
/// speed ("watch your speed", "keep an eye on the pace near the cup") or of how fast ("mind how
/// fast you go") they ask for slower, and the phrase positions that then read as slower are
/// returned; "mind" and "watch" alone that are no order before an object, the speed or "how"
/// ("i don't mind if you …", "never mind the cup") are no words of attention and are taken out.
fn attention(
    clauses: &[usize],
    w: &[String],
    phrases: &mut Vec<(usize, usize, &'static Phrase)>,
) -> Vec<usize> {
    let is = |i: usize, list: &[&str]| i < w.len() && list.contains(&w[i].as_str());
    // "mind the cup", "could you please watch the cup": an order or a request, at the start
    // of its clause, not "i wouldn't mind it faster" or "never mind the cup".
    let ordered = |a: usize| {
        (0..a).filter(|&k| same_clause(clauses, k, a)).all(|k| {
            is(k, REQUESTS)
                || is(
                    k,
                    &[
                        "you", "to", "oi", "hey", "just", "and", "now", "so", "but", "ok", "okay",
                        "whoa", "careful", "really",
                    ],
                )
        })
    };
    let attentive = |k: usize| {
        phrases
            .iter()
            .any(|&(a, b, p)| is_attention(p) && (a..b).contains(&k))
            || is(k, CARE)
    };
    let mut slower = Vec::new();
    // "how fast", "how quickly" after a word of attention.
    for &(a, _, p) in phrases.iter() {
        if p.sense.is_speed()
            && a > 0
            && is(a - 1, &["how"])
            && (a.saturating_sub(7)..a - 1).any(attentive)
        {
            slower.push(a);
        }
    }
    // Not "this time round".
    let speed_word =
        |k: usize| w[k] != "time" && quantities().any(|(q, s)| *q == w[k] && s.is_speed());
    let mut dropped = Vec::new();
    for (i, &(a, b, p)) in phrases.iter().enumerate() {
        if !is_attention(p) {
            continue;
        }
        // "never mind the cup", "i don't mind it": no attention.
        if b - a == 1 && !ordered(a) {
            dropped.push(i);
            continue;
        }
        let ahead = b..(b + 4).min(w.len());
        if ahead.clone().any(|k| is(k, &["how"])) && slower.iter().any(|&s| ahead.contains(&s)) {
            dropped.push(i);
        } else if ahead.clone().any(speed_word) {
            slower.push(a);
        } else if b - a == 1
            && !is(
                b,
                &[
                    "the", "that", "this", "those", "these", "your", "my", "our", "it", "out",
                    "where",
                ],
            )
        {
            dropped.push(i);
        }
    }
    let mut i = 0;
    phrases.retain(|_| {
        i += 1;
        !dropped.contains(&(i - 1))
    });
    slower
}

/// The negations of a command (`w`, its stems `st`, its `clauses` as [`clause_starts`] finds
/// them), left to right, with how far each reaches; `negators` and `close_negated` are where
/// the table's negators and the words after "no", "without" are. A phrase of distance that
/// says a verb of keeping from ("avoid going fast", "hold back from rushing") is taken out of
/// `phrases`: it is a negation there.
fn negations<'a>(
    clauses: &'a [usize],
    w: &[String],
    st: &[String],
    phrases: &mut Vec<(usize, usize, &'static Phrase)>,
    negators: &[usize],
    close_negated: &[usize],
) -> Negations<'a> {
    let is = |i: usize, list: &[&str]| i < w.len() && list.contains(&w[i].as_str());
    // An action is said from word `k` on: a phrase of the table or a quantity starts within
    // five words ("going fast", "cutting the speed").
    let action_from = |phrases: &[(usize, usize, &Phrase)], k: usize| {
        (k..(k + 5).min(w.len())).any(|j| {
            phrases.iter().any(|&(a, _, _)| a == j) || quantities().any(|(q, _)| *q == w[j])
        })
    };
    let verb_ing = |k: usize| is_ing_verb(w.get(k).map_or("", |x| x.as_str()));
    // "avoid going fast", "steer clear of speeding up", "hold back from rushing", "please
    // refrain from climbing": a verb before an -ing form that it keeps from happening, said
    // with a phrase of distance ("avoid", "keep away from") or with "from" after any verb,
    // negates the action as a predicate of dislike does; the phrase is no distance then
    // ("hold back", "back off from" are no move back). Not "benefit from …ing" (a positive
    // word), and not "stop it from …ing", which "stop" already negates.
    let mut keeping_from: Vec<usize> = Vec::new();
    for f in 0..w.len() {
        if !(w[f] == "from" && f > 0 && verb_ing(f + 1) && action_from(phrases, f + 1)) {
            continue;
        }
        let before = &w[f.saturating_sub(3)..f];
        let verb = w[..f]
            .iter()
            .rev()
            .find(|x| !KEEPING_PARTICLES.contains(&x.as_str()))
            .map_or("", |x| x.as_str());
        if before.iter().any(|x| matches!(x.as_str(), "stop" | "quit"))
            || positive_word(verb)
            || matches!(verb, "apart" | "aside" | "far")
        {
            continue;
        }
        phrases.retain(|&(a, b, _)| !((a..=b).contains(&f)));
        keeping_from.push(f);
    }
    let avoiding: Vec<(usize, usize)> = phrases
        .iter()
        .filter(|&&(_, b, p)| {
            // "steer clear of …ing": the phrase may end before its preposition.
            let next = if is(b, &["of", "from"]) { b + 1 } else { b };
            p.sense == Away && verb_ing(next) && action_from(phrases, next)
        })
        .map(|&(a, b, _)| (a, b))
        .collect();
    phrases.retain(|&(a, b, _)| !avoiding.contains(&(a, b)));
    keeping_from.extend(avoiding.iter().map(|&(_, b)| b - 1));
    let covered = |j: usize| phrases.iter().find(|(a, b, _)| (*a..*b).contains(&j));
    // "too lazy to slow down", "never too late to go left": "too" before a predicate that
    // introduces the action negates it ("it's too risky to go fast"); words of a phrase ("too
    // close to the cup", "too fast") or of an amount ("too much to") are no predicate.
    let too_to: Vec<(usize, usize)> = (0..w.len())
        .filter(|&t| is(t, TOO))
        .filter_map(|t| {
            let to = (t + 2..(t + 4).min(w.len())).find(|&k| w[k] == "to")?;
            let predicate = (t + 1..to).all(|k| {
                covered(k).is_none()
                    && !entries()
                        .iter()
                        .any(|(ws, _)| ws.len() == 1 && ws[0] == w[k])
            });
            let verb = w
                .get(to + 1)
                .is_some_and(|x| !(is_determiner(x) || matches!(x.as_str(), "a" | "an")));
            (predicate && verb && action_from(phrases, to + 1)).then_some((t, to))
        })
        .collect();
    // "don't forget to slow down", "you won't regret going left", "i'd hate to rush": a
    // predicate of dislike or failure that introduces the action negates it, and a negation
    // on the predicate leaves the action as it is; "don't try to rush", "never let it climb"
    // pass the negation on. The word that introduces the action is no phrase's ("never veer
    // to port"), and a verb of motion is the action itself.
    // "would you mind going faster?" is a request, not a dislike.
    let asked =
        |k: usize| k >= 2 && w[k - 1] == "you" && is(k - 2, &["would", "do", "will", "could"]);
    // One word, no phrase's and no -ing form, then what introduces the action ("a bad idea
    // to", "the urge to").
    let object_then_action = |j: usize| {
        j < w.len()
            && covered(j).is_none()
            && covered(j + 1).is_none()
            && !w[j].ends_with("ing")
            && introduces(w, j + 1, false)
    };
    let dislikes_action = |k: usize| {
        covered(k).is_none()
            && !asked(k)
            && !too_to.iter().any(|&(t, to)| (t + 1..to).contains(&k))
            && ![MOTION_VERBS, SPEED_VERBS, DIRECTION_VERBS]
                .iter()
                .any(|verbs| verbs.contains(&st[k].as_str()))
            && ((introduces(w, k + 1, true)
                && (covered(k + 1).is_none() || w[k + 1].ends_with("ing")))
                || object_then_action(k + 1)
                // "resist the urge to speed up", "fight the temptation to rush": across the
                // predicate's object.
                || (is(k + 1, &["the", "a", "an", "this", "that", "any"]) && object_then_action(k + 2)))
            && dislikes(&w[k], &st[k], verb_position(w, k))
    };
    // The words that negate what follows: negators, which reach to the end of the command;
    // "nothing", "nobody", which reach to the end of their clause ("i have nothing against
    // …ing"); and predicates (of dislike, "too … to", keeping from, "against", calls to stop),
    // which reach to the end of their clause and are themselves negated by what negates them
    // ("don't be too lazy to …", "don't hold back from …ing" mean the action).
    let mut negations: Vec<(usize, Reach)> =
        negators.iter().map(|&n| (n, Reach::Command)).collect();
    negations.extend(
        (0..w.len())
            .filter(|&k| is(k, CLAUSE_NEGATORS))
            .map(|k| (k, Reach::Clause)),
    );
    negations.extend(too_to.iter().map(|&(t, _)| (t, Reach::Predicate)));
    // "i'd advise against going fast", "nobody is against a slower pace": a preposition of
    // opposition before an action negates it as a predicate of dislike does.
    negations.extend(
        (0..w.len())
            .filter(|&k| {
                is(k, &["against"])
                    && covered(k).is_none()
                    && (verb_ing(k + 1) || is(k + 1, &["a", "an", "the", "this", "that"]))
                    && action_from(phrases, k + 1)
            })
            .map(|k| (k, Reach::Predicate)),
    );
    negations.extend(keeping_from.iter().map(|&k| (k, Reach::Predicate)));
    // "no more rushing", "less of the drifting left", "that's enough speeding", "i've had
    // enough of you climbing", "cut out the speeding": a call to stop an action negates it.
    let stopping = |k: usize| {
        let skipped = |j: usize| {
            is(
                j,
                &[
                    "more", "of", "with", "the", "that", "this", "your", "all", "you", "it",
                ],
            )
        };
        let mut j = k + 1;
        while j < w.len() && skipped(j) {
            j += 1;
        }
        let said = (is(k, &["less"]) && covered(k).is_none())
            || (is(k, &["more"]) && k > 0 && is(k - 1, &["no"]))
            || is(k, &["enough"])
            || (is(k, &["out"]) && k > 0 && is(k - 1, &["cut"]));
        said && verb_ing(j) && action_from(phrases, j)
    };
    // ("no more" is one word here: its "no" denies no predicate.)
    negations.extend(
        (0..w.len())
            .filter(|&k| stopping(k))
            .map(|k| (if is(k, &["more"]) { k - 1 } else { k }, Reach::Predicate)),
    );
    negations.extend(
        (0..w.len())
            .filter(|&k| dislikes_action(k))
            .map(|k| (k, Reach::Predicate)),
    );
    negations.sort_by_key(|&(k, reach)| (k, reach as u8));
    negations.dedup_by_key(|(k, _)| *k);
    let denied_before = |k: usize| {
        (k.saturating_sub(3)..k).any(|j| is(j, DENIALS) || is(j, NEGATED_MODALS))
            && same_clause(clauses, k.saturating_sub(3), k)
    };
    // "there's no harm in going fast", "it wouldn't hurt to go fast": a predicate denied by
    // "no" or by a negated auxiliary just before it is negated.
    let denied = negations
        .iter()
        .filter(|&&(k, reach)| {
            reach == Reach::Predicate && (close_negated.contains(&k) || denied_before(k))
        })
        .map(|&(k, _)| k)
        .collect();
    Negations {
        list: negations,
        clauses,
        denied,
    }
}

/// The negations of a command (see [`negations`]).
struct Negations<'a> {
    /// Each negation's word position and reach, left to right.
    list: Vec<(usize, Reach)>,
    /// Where clauses start (see [`clause_starts`]).
    clauses: &'a [usize],
    /// The predicates that are themselves denied right before them ("no harm in").
    denied: Vec<usize>,
}

impl Negations<'_> {
    /// Whether what is said at word `a` is negated: by the latest negator before it, or by a
    /// predicate of its clause, which a negation of the predicate undoes ("don't forget to").
    fn negates(&self, a: usize) -> bool {
        let mut flips = 0;
        for &(k, reach) in self.list.iter().rev().filter(|(k, _)| *k < a) {
            let same_clause = same_clause(self.clauses, k, a);
            match reach {
                Reach::Command => return flips % 2 == 0,
                Reach::Clause if same_clause => return flips % 2 == 0,
                Reach::Predicate if same_clause && self.denied.contains(&k) => {
                    return flips % 2 == 1;
                }
                Reach::Predicate if same_clause => flips += 1,
                _ => {}
            }
        }
        flips % 2 == 1
    }
}

/// How far a negation reaches (see `scan`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Reach {
    /// A negator ("don't", "never"): to the end of the command.
    Command,
    /// A negative pronoun ("nothing", "nobody"): to the end of its clause.
    Clause,
    /// A predicate that negates the action it introduces ("forget to", "too lazy to",
    /// "refrain from"): to the end of its clause, unless it is negated itself.
    Predicate,
}

/// Negative pronouns: "i have nothing against …ing", "nobody wants you rushing".
const CLAUSE_NEGATORS: &[&str] = &["nothing", "nobody", "noone", "none"];

/// VADER's sentiment lexicon (Hutto & Gilbert, 2014), by lower-case entry.
fn valences() -> &'static std::collections::HashMap<String, f64> {
    static VALENCE: std::sync::OnceLock<std::collections::HashMap<String, f64>> =
        std::sync::OnceLock::new();
    VALENCE.get_or_init(|| {
        vader_sentiment::LEXICON
            .iter()
            .map(|(entry, v)| (entry.to_lowercase(), *v))
            .collect()
    })
}

/// Whether VADER scores a word as positive, as far above zero as dislike is below it
/// ("benefit", "gain").
fn positive_word(word: &str) -> bool {
    valences()
        .get(word)
        .is_some_and(|v| *v >= -NEGATIVE_VALENCE)
}

/// Words between a verb of keeping and its "from" ("hold back from", "stop yourself from").
const KEEPING_PARTICLES: &[&str] = &[
    "away",
    "back",
    "off",
    "out",
    "clear",
    "yourself",
    "itself",
    "it",
    "yourselves",
];

/// Words in -ing that are no verb's -ing form.
const NOT_ING_FORMS: &[&str] = &[
    "thing",
    "nothing",
    "something",
    "anything",
    "everything",
    "ceiling",
    "building",
    "railing",
    "morning",
    "evening",
    "during",
    "string",
    "spring",
    "bring",
    "swing",
    "sling",
    "fling",
    "sting",
    "wing",
    "ring",
    "king",
    "clothing",
];

/// Whether a word is the -ing form of a verb ("going", "rushing"), as far as its spelling says.
pub fn is_ing_verb(word: &str) -> bool {
    word.len() >= 5 && word.ends_with("ing") && !NOT_ING_FORMS.contains(&word)
}

/// Whether words `k` and `a` (`k` ≤ `a`) are in one clause: no clause of `clauses` (see
/// [`clause_starts`]) starts after `k` and at or before `a`.
fn same_clause(clauses: &[usize], k: usize, a: usize) -> bool {
    !clauses.iter().any(|&c| k < c && c <= a)
}

/// The word positions where a clause of `text` starts after the first: after a comma, a
/// semicolon, a colon, an exclamation or question mark or a full stop, and at "but" (as
/// `words` counts them).
fn clause_starts(text: &str) -> Vec<usize> {
    let chars: Vec<char> = text.chars().collect();
    let mut pieces: Vec<String> = vec![String::new()];
    for (i, &c) in chars.iter().enumerate() {
        let stop = match c {
            ',' | ';' | ':' | '!' | '?' => true,
            '.' => chars.get(i + 1).is_none_or(|n| n.is_whitespace()),
            _ => false,
        };
        if stop {
            pieces.push(String::new());
        } else if let Some(last) = pieces.last_mut() {
            last.push(c);
        }
    }
    let mut starts = Vec::new();
    let mut count = 0;
    for (i, piece) in pieces.iter().enumerate() {
        let ws = words(piece);
        if i > 0 {
            starts.push(count);
        }
        starts.extend(
            ws.iter()
                .enumerate()
                .filter(|(j, x)| *j > 0 && x.as_str() == "but")
                .map(|(j, _)| count + j),
        );
        count += ws.len();
    }
    starts
}

/// Whether word `k` stands where a verb does: in -ing ("stop trying to"), or right after a
/// negated auxiliary ("don't resist", "you won't regret", "do not attempt"); after a negated
/// copula it is an adjective ("i'm not opposed", "don't be wary").
fn verb_position(w: &[String], k: usize) -> bool {
    const AUXILIARIES: &[&str] = &[
        "do", "does", "did", "will", "would", "should", "could", "can", "must",
    ];
    let at = |back: usize| if k >= back { w[k - back].as_str() } else { "" };
    w[k].ends_with("ing")
        || NEGATED_MODALS.contains(&at(1))
        || matches!(
            at(1),
            "dont" | "doesnt" | "didnt" | "never" | "stop" | "quit"
        )
        || (at(1) == "not" && AUXILIARIES.contains(&at(2)))
}

/// How negative a VADER valence is to count as dislike ("forget" is −0.9, "hard" −0.4).
const NEGATIVE_VALENCE: f64 = -0.8;

/// WordNet's words for each of a word's [`SYNONYM_SENSES`] commonest senses, as a verb first
/// (see `Thesaurus::predicate_senses`), looked up once: verb senses of motion first, then of
/// change, then the rest, commonest first within each ("slog" is plod, trudge before it is
/// "plug away", to work doggedly).
fn predicate_senses(word: &str) -> Vec<PredicateSense> {
    type Seen = std::collections::HashMap<String, Vec<PredicateSense>>;
    static SEEN: std::sync::OnceLock<std::sync::Mutex<Seen>> = std::sync::OnceLock::new();
    let seen = SEEN.get_or_init(Default::default);
    if let Some(senses) = seen.lock().ok().and_then(|s| s.get(word).cloned()) {
        return senses;
    }
    let senses = crate::language::thesaurus::Thesaurus::shared()
        .map(|t| t.predicate_senses(word, true, SYNONYM_SENSES))
        .unwrap_or_default();
    let rank = |file: u8| match file {
        VERB_MOTION => 0,
        VERB_CHANGE => 1,
        _ => 2,
    };
    let mut senses = senses;
    senses.sort_by_key(|sense| rank(sense.file));
    if let Ok(mut s) = seen.lock() {
        s.insert(word.to_string(), senses.clone());
    }
    senses
}

/// WordNet's words for a predicate (see `Thesaurus::predicate_words`), looked up once.
fn predicate_words(word: &str, verb_first: bool) -> Vec<String> {
    type Seen = std::collections::HashMap<(String, bool), Vec<String>>;
    static SEEN: std::sync::OnceLock<std::sync::Mutex<Seen>> = std::sync::OnceLock::new();
    let seen = SEEN.get_or_init(Default::default);
    let key = (word.to_string(), verb_first);
    if let Some(words) = seen.lock().ok().and_then(|s| s.get(&key).cloned()) {
        return words;
    }
    let words = crate::language::thesaurus::Thesaurus::shared()
        .map(|t| t.predicate_words(word, verb_first))
        .unwrap_or_default();
    if let Ok(mut s) = seen.lock() {
        s.insert(key, words.clone());
    }
    words
}

/// Whether word `at` introduces an action after a predicate: "to" before a verb ("forget to
/// slow down", not "fall to the left"), "if" / "when" ("complain if you …"), a preposition
/// before an -ing form or a subject ("worry about going", "object to you moving"), or, right
/// after the predicate, an -ing form itself ("regret moving").
fn introduces(w: &[String], at: usize, right_after: bool) -> bool {
    let next = w.get(at + 1).map(String::as_str);
    match w.get(at).map(String::as_str) {
        // "not opposed to a faster pace", but not "crash to the left".
        Some("to") => next.is_some_and(|x| {
            !(is_determiner(x) || matches!(x, "a" | "an"))
                || w.get(at + 2)
                    .is_some_and(|y| !SIDES.iter().any(|(side, _)| side == y))
        }),
        Some("if" | "when") => true,
        Some("about" | "of" | "in" | "with" | "from" | "for") => next.is_some_and(|x| {
            x.ends_with("ing") || matches!(x, "you" | "it" | "me" | "us" | "the" | "a" | "an")
        }),
        Some(x) => right_after && x.ends_with("ing"),
        None => false,
    }
}

/// Whether the words before position `at` are only a subject ("you are", "it"), perhaps with
/// a motion verb ("you are going"), and no request before it ("could you …"): the sentence
/// says what the robot does.
fn describes(w: &[String], st: &[String], at: usize, copula: bool) -> bool {
    let verbs = &stemmed().speed_verbs;
    // "the stretch by the cup crawls", "the part near the cup is sluggish": a stretch of the
    // path as the subject of a verb in -s or a copula, with no request ("the part near the cup
    // should be slower").
    let section_subject = !copula
        && at >= 2
        && is_determiner(&w[0])
        && SECTIONS.contains(&w[1].as_str())
        && ((w[at].ends_with('s') && !w[at].ends_with("ss")) || is_copula(&w[at - 1]))
        && !w[..at].iter().any(|x| REQUESTS.contains(&x.as_str()));
    if section_subject {
        return true;
    }
    let mut at = at;
    // An adverb or a measure ("dangerously close", "miles away from", "way too slow"), then a
    // motion verb ("going fast").
    // "you're not even close to the cup" describes too (a negation of it asks for the phrase).
    // "you're right on top of the cup": "right" as "just".
    let skipped = |x: &str| {
        x.ends_with("ly")
            || MEASURES.contains(&x)
            || HEDGES.contains(&x)
            || matches!(x, "not" | "even" | "right")
    };
    while at > 0 && skipped(&w[at - 1]) {
        at -= 1;
    }
    if at > 0 && verbs.contains(&st[at - 1]) {
        at -= 1;
    }
    // "you're getting super close to the cup", "it's coming close": what is happening, so a
    // danger described.
    if copula && at > 0 && matches!(w[at - 1].as_str(), "getting" | "coming" | "creeping") {
        at -= 1;
    }
    while at > 0 && skipped(&w[at - 1]) {
        at -= 1;
    }
    // "the cup gets passed at a crawl": a short noun phrase that opens the sentence.
    let noun_subject = (3..=5).contains(&at)
        && matches!(w[at - 1].as_str(), "is" | "gets" | "got" | "was" | "are")
        && is_determiner(&w[0]);
    noun_subject || subject_before(w, at).is_some_and(|s| !copula || copular(s))
}

/// Whether the simile at `a` ("like a rocket") says how the robot moves: "you fly by the cup
/// like a rocket", "it races around like a rocket" (a subject and its verb earlier in the
/// clause), not "go like a rocket" or "it should go like a rocket".
fn likened(w: &[String], a: usize) -> bool {
    (1..a).any(|k| {
        subject_before(w, k).is_some()
            && !REQUESTS.contains(&w[k].as_str())
            && !matches!(
                w[k].as_str(),
                "needs" | "has" | "have" | "ought" | "to" | "shall"
            )
    })
}

/// The subject of [`SUBJECTS`] that ends right before `at`, with nothing before it that asks
/// for or conditions what follows ([`unrequested`]).
fn subject_before(w: &[String], at: usize) -> Option<&'static [&'static str]> {
    SUBJECTS.iter().copied().find(|s| {
        s.len() <= at
            && s.iter().zip(&w[at - s.len()..at]).all(|(a, b)| a == b)
            && unrequested(w, at - s.len())
    })
}

/// Whether a subject ends in its copula: "you are close to the cup" is a complaint, "you stay
/// close to the cup" an order.
fn copular(subject: &[&str]) -> bool {
    matches!(
        subject.last(),
        Some(
            &("are"
                | "is"
                | "youre"
                | "its"
                | "were"
                | "was"
                | "thats"
                | "seems"
                | "seem"
                | "looks"
                | "look"
                | "feels"
                | "feel")
        )
    )
}

/// Whether the words before position `at` (an amount: "a huge gap") say that the robot has it:
/// "there's", or a subject with a verb of having ("we're leaving", "you keep").
fn states(w: &[String], st: &[String], at: usize) -> bool {
    let having = &stemmed().having_verbs;
    let mut at = at;
    while at > 0
        && (matches!(
            w[at - 1].as_str(),
            "a" | "an" | "the" | "such" | "this" | "that" | "quite"
        ) || w[at - 1].ends_with("ly")
            || MEASURES.contains(&w[at - 1].as_str()))
    {
        at -= 1;
    }
    let there = (at > 0 && w[at - 1] == "theres")
        || (at > 1 && w[at - 2] == "there" && is_copula(&w[at - 1]));
    if there {
        return true;
    }
    // "you give the cup a huge detour": the verb's object may come first.
    if at > 0 && !having.contains(&st[at - 1]) {
        if let Some(k) = (at.saturating_sub(4)..at)
            .rev()
            .find(|&k| k > 0 && is_determiner(&w[k]) && having.contains(&st[k - 1]))
        {
            at = k;
        }
    }
    if at == 0 || !having.contains(&st[at - 1]) {
        return false;
    }
    subject_before(w, at - 1).is_some()
}

/// Whether the words before `start` (where a subject begins) leave it a subject that is
/// described: none, words that open a remark ("well, it crawls", "i think you are …"), or a
/// place first ("at the cup you're zooming"), with no request or condition ("make sure you
/// are …", "when you are …"); "take it more slowly" has a verb before "it", its object.
fn unrequested(w: &[String], start: usize) -> bool {
    let prefix = &w[..start];
    let place_first = prefix.first().is_some_and(|x| {
        matches!(
            x.as_str(),
            "at" | "near" | "by" | "around" | "past" | "beside" | "next" | "close"
        )
    });
    !prefix.iter().any(|x| REQUESTS.contains(&x.as_str()))
        && (place_first || prefix.iter().all(|x| OPENERS.contains(&x.as_str())))
}

/// Whether a distance phrase is also how a speed command says where ("too slow near the cup",
/// "slower beside the cup").
fn says_where(phrase: &str) -> bool {
    NEAR_FORMS.contains(&phrase)
        || matches!(
            phrase,
            "beside" | "alongside" | "right next to" | "near" | "close to" | "next to"
        )
}

/// Whether the words before position `at` describe where the path lies rather than ask for a
/// direction: a subject, then a verb of lying ("the route leans right") or a copula ("the path
/// is off to the left", "it's too much on the left" is a complaint already). With `reports`,
/// a verb in -ed reports a move too ("it got pushed right").
fn describes_place(w: &[String], st: &[String], at: usize, reports: bool) -> bool {
    let lean = &stemmed().lean_verbs;
    let mut at = at;
    while at > 0
        && (w[at - 1].ends_with("ly")
            || MEASURES.contains(&w[at - 1].as_str())
            || HEDGES.contains(&w[at - 1].as_str())
            || matches!(w[at - 1].as_str(), "off" | "over" | "out" | "up" | "down"))
    {
        at -= 1;
    }
    // "you're hugging the right side": a verb of lying with the side as its object.
    if at > 1 && w[at - 1] == "the" && lean.contains(&st[at - 2]) {
        at -= 1;
    }
    // A verb of lying ("leans"), or a report of a move ("it got pushed right", "it has slipped
    // backwards"), perhaps after an auxiliary.
    let leaning = at > 0 && (lean.contains(&st[at - 1]) || (reports && w[at - 1].ends_with("ed")));
    if leaning {
        at -= 1;
        if at > 0
            && matches!(
                w[at - 1].as_str(),
                "got" | "has" | "have" | "had" | "was" | "been"
            )
        {
            at -= 1;
        }
    }
    // "the whole route", "your path", "everything": where such a subject ending at `end` starts
    // (a determiner is needed: "robot, veer right" is an order).
    let path_subject = |end: usize| {
        let last = end.checked_sub(1)?;
        if w[last] == "everything" {
            return Some(last);
        }
        let mut k = Some(last).filter(|&k| PATH_NOUNS_SAID.contains(&w[k].as_str()))?;
        if k > 0 && matches!(w[k - 1].as_str(), "whole" | "entire") {
            k -= 1;
        }
        (k > 0 && is_determiner(&w[k - 1])).then(|| k - 1)
    };
    // "you're", "the path is", "it leans", "the whole route sits", "the path is off".
    let said = subject_before(w, at).is_some_and(|s| leaning || copular(s));
    let path = path_subject(at).is_some_and(|k| leaning && unrequested(w, k))
        || (!leaning
            && at > 0
            && is_copula(&w[at - 1])
            && path_subject(at - 1).is_some_and(|k| unrequested(w, k)));
    said || path
}

fn is_determiner(word: &str) -> bool {
    matches!(word, "the" | "this" | "that" | "your" | "my" | "our")
}

fn is_copula(word: &str) -> bool {
    matches!(word, "is" | "are" | "was" | "seems" | "feels" | "looks")
}

/// The paper's template for a reading (`crate::vocab`'s phrasing: "stay a bit closer to the
/// cup", "go much slower when passing near the cup", "go to the left"): what the learned model
/// is given once the table has read a command, since templates are the language it follows best.
pub fn paper_template(sense: Sense, object: Option<&str>, strength: f64) -> String {
    let intensity = if strength < 1.0 {
        "a bit "
    } else if strength > 1.0 {
        "much "
    } else {
        ""
    };
    let side = |d: Dir| match d {
        Dir::Left => "left",
        Dir::Right => "right",
        Dir::Front => "front",
        Dir::Back => "back",
        Dir::Up => "top",
        Dir::Down => "bottom",
    };
    match (sense, object) {
        (Toward, Some(o)) => format!("stay {intensity}closer to the {o}"),
        (Away, Some(o)) => format!("stay {intensity}further away from the {o}"),
        (Toward | Away, None) => String::new(),
        (Slower | Faster, o) => {
            let word = if sense == Slower { "slower" } else { "faster" };
            match o {
                Some(o) => format!("go {intensity}{word} when passing near the {o}"),
                None => format!("go {intensity}{word}"),
            }
        }
        (Sense::Direction(d), _) => format!("go to the {}", side(d)),
    }
}

/// The intensity a command's words give (0.7, 1.0 or 1.5).
pub fn strength(text: &str) -> f64 {
    scan(text).strength
}

/// Whether the command has a negation that reaches what it asks ("don't rush", not "don't
/// forget to rush").
pub fn negated(text: &str) -> bool {
    scan(text).negation_open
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
    // Frames: 0 plain relation, 1 predicate, 2 negated, 3 complaint, 4 an amount or a
    // description of what the robot does.
    let frame = match rng.random_range(0..22) {
        0..=7 => 0,
        8..=12 => 1,
        13..=16 => 2,
        17..=19 => 3,
        _ => 4,
    };
    let place = |rng: &mut _| {
        object.map(|o| {
            let near = pick(rng, NEAR_FORMS);
            format!("{near} {}{o}", the(rng))
        })
    };
    if frame == 4 {
        let obj = object.map(|o| format!("{}{o}", the(rng)));
        let place = place(rng);
        // They carry their own opening, as complaints do.
        if let Some(body) = amount_body(rng, sense, obj.as_deref(), place.as_deref()) {
            return (format!("{body}{tail}"), 1.0);
        }
    }
    let frame = frame.min(3);
    let (body, strength) = match sense {
        Sense::Toward | Sense::Away => {
            let obj = format!("{}{}", the(rng), object.unwrap_or("object"));
            distance_body(rng, sense, frame, &obj)
        }
        Sense::Slower | Sense::Faster => {
            let place = place(rng);
            speed_body(rng, sense, frame, place.as_deref())
        }
        Sense::Direction(_) => (direction_body(rng, sense, frame), 1.0),
    };
    // Negations and complaints carry their own opening.
    let lead = if frame >= 2 { "" } else { lead };
    (format!("{lead}{body}{tail}"), strength)
}

/// A command that changes an amount ("increase the gap to the cup", "bring the speed down",
/// "there is not enough room around the cup", "the speed is too high") or describes what the
/// robot does ("you are crawling" asks for faster); `None` for a side, which has no amount.
fn amount_body(
    rng: &mut impl Rng,
    sense: Sense,
    obj: Option<&str>,
    place: Option<&str>,
) -> Option<String> {
    let of = |sense: Sense| -> Vec<&'static str> {
        QUANTITIES
            .iter()
            .filter(|(_, grows)| *grows == sense || grows.opposite() == sense)
            .map(|(q, _)| *q)
            .filter(|q| !matches!(*q, "throttle" | "gas" | "buffer" | "separation" | "spacing"))
            .collect()
    };
    let at = |body: String| match place {
        Some(p) => format!("{body} {p}"),
        None => body,
    };
    // Whether the sense asks for more of its quantity (further, faster, up).
    let more = |s: Sense| QUANTITIES.iter().any(|(_, grows)| *grows == s);
    match sense {
        Toward | Away => {
            let obj = obj?;
            let quantities = of(sense);
            let q = pick(rng, &quantities);
            let around = pick(rng, &["around", "to", "from", "next to"]);
            Some(match (more(sense), rng.random_range(0..3)) {
                (true, 0) => format!(
                    "{} the {q} {around} {obj}",
                    pick(rng, &["increase", "widen", "enlarge", "expand"])
                ),
                (true, 1) => format!(
                    "leave {} {q} {around} {obj}",
                    pick(rng, &["more", "extra", "plenty of", "lots of", "a bigger"])
                ),
                (true, _) => format!(
                    "{} {q} {around} {obj}",
                    pick(
                        rng,
                        &["there is not enough", "you leave too little", "not enough"]
                    )
                ),
                (false, 0) => format!(
                    "{} the {q} {around} {obj}",
                    pick(
                        rng,
                        &[
                            "reduce", "narrow", "shrink", "cut", "decrease", "close", "trim"
                        ]
                    )
                ),
                (false, 1) => format!(
                    "leave {} {q} {around} {obj}",
                    pick(rng, &["less", "a smaller"])
                ),
                (false, _) => format!(
                    "{} {q} {around} {obj}",
                    pick(
                        rng,
                        &["you leave too much", "there is too much", "you keep such a"]
                    )
                ),
            })
        }
        Slower | Faster | Sense::Direction(Dir::Up | Dir::Down) => {
            let quantities = of(sense);
            let q = pick(rng, &quantities);
            let up = more(sense);
            let body = match rng.random_range(0..5) {
                0 => format!(
                    "{} the {q}",
                    if up {
                        pick(rng, &["increase", "boost", "raise"])
                    } else {
                        pick(rng, &["reduce", "lower", "cut", "decrease", "drop"])
                    }
                ),
                1 => format!(
                    "{} the {q} {}",
                    pick(rng, &["bring", "keep", "turn"]),
                    if up { "up" } else { "down" }
                ),
                2 => format!("{} {q}", if up { "more" } else { "less" }),
                3 => format!("the {q} is too {}", if up { "low" } else { "high" }),
                // A description of the opposite speed is a complaint.
                _ if sense.is_speed() => {
                    let doing = if up {
                        pick(rng, &["crawling", "dawdling", "creeping", "plodding"])
                    } else {
                        pick(rng, &["racing", "speeding", "dashing", "hurtling"])
                    };
                    format!(
                        "{}{doing}",
                        pick(rng, &["you are ", "it is ", "the robot is ", "we are "])
                    )
                }
                _ => format!("{} {q}", if up { "more" } else { "less" }),
            };
            Some(if sense.is_speed() { at(body) } else { body })
        }
        Sense::Direction(_) => None,
    }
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

/// A command with its misspelt change words corrected, and each correction (typed, read).
#[derive(Clone, Debug, PartialEq)]
pub struct Spelling {
    pub text: String,
    pub fixes: Vec<(String, String)>,
}

/// The words the reader's table is made of, as spelt: what a misspelling is corrected to.
fn spelling_targets() -> &'static [String] {
    static TARGETS: std::sync::OnceLock<Vec<String>> = std::sync::OnceLock::new();
    TARGETS.get_or_init(|| {
        // Not the words of attention ("mind", "heed", "alert"): common words that would
        // make other corrections ambiguous.
        let mut out: Vec<String> = all_phrases()
            .filter(|p| !is_attention(p))
            .flat_map(|p| p.text.split(' '))
            .chain(quantities().map(|(q, _)| *q))
            .chain(MORE_WORDS.iter().copied())
            .chain(LESS_WORDS.iter().copied())
            .chain(SIDES.iter().map(|(s, _)| *s))
            .chain(INTENSITY.iter().flat_map(|(w, _)| w.split(' ')))
            .chain(NEGATORS.iter().flat_map(|w| w.split(' ')))
            .chain(NEAR_FORMS.iter().flat_map(|w| w.split(' ')))
            .chain(TOO.iter().copied())
            .filter(|w| w.len() >= 3)
            .map(str::to_string)
            .collect();
        out.sort();
        out.dedup();
        out
    })
}

/// Corrects misspelt words of a command to the table's words ("go slwoer near the cup" →
/// "slower", "mvoe left" → "move") and to the words of the scene's object names (`names`: "the
/// glas" → "glass"). A word is left as typed when it is a real word (`is_word`: the sentence
/// encoder's vocabulary), a word the reader reads already (a form of a table word), shorter
/// than four letters, or as close to two words. One typing slip is allowed ([`one_slip`]);
/// between words a slip away, the more similar by Jaro-Winkler wins ("slowr" is "slower",
/// not "slow").
pub fn correct_spelling(text: &str, names: &[String], is_word: impl Fn(&str) -> bool) -> Spelling {
    let name_words: Vec<String> = names.iter().flat_map(|n| words(n)).collect();
    let targets = || name_words.iter().chain(spelling_targets());
    let mut out = String::with_capacity(text.len());
    let mut fixes = Vec::new();
    let mut rest = text;
    while let Some(start) = rest.find(|c: char| c.is_alphabetic()) {
        out.push_str(&rest[..start]);
        let run = &rest[start..];
        let end = run.find(|c: char| !c.is_alphabetic()).unwrap_or(run.len());
        let typed = &run[..end];
        let lower = typed.to_lowercase();
        let known = lower.chars().count() < 4
            || !lower.is_ascii()
            || targets().any(|t| *t == lower)
            || is_word(&lower)
            || reads_already(&lower);
        match (!known).then(|| closest(&lower, targets())).flatten() {
            Some(fixed) => {
                out.push_str(&fixed);
                fixes.push((lower, fixed));
            }
            None => out.push_str(typed),
        }
        rest = &run[end..];
    }
    out.push_str(rest);
    Spelling { text: out, fixes }
}

/// The one target a single typing slip away from `word` ([`one_slip`]), if no other is, or
/// if it is the most similar by Jaro-Winkler.
fn closest<'a>(word: &str, targets: impl Iterator<Item = &'a String>) -> Option<String> {
    let mut scored: Vec<(f64, &String)> = targets
        .filter(|t| one_slip(word, t))
        .map(|t| (strsim::jaro_winkler(word, t), t))
        .collect();
    scored.sort_by(|a, b| b.0.total_cmp(&a.0));
    scored.dedup_by(|a, b| a.1 == b.1);
    match scored.as_slice() {
        [] => None,
        [(_, t)] => Some((*t).clone()),
        [(j, t), (j2, _), ..] => (j > j2).then(|| (*t).clone()),
    }
}

/// Whether `typed` is `word` with one typing slip: two neighbouring letters swapped, a letter
/// dropped or added, or a letter replaced by a neighbour on the keyboard ("slwoer", "closr",
/// "speeed", "lwft"). A far replacement is a different word ("scoot" is not "shoot").
fn one_slip(typed: &str, word: &str) -> bool {
    if strsim::osa_distance(typed, word) != 1 {
        return false;
    }
    let (a, b): (Vec<char>, Vec<char>) = (typed.chars().collect(), word.chars().collect());
    if a.len() != b.len() {
        return true;
    }
    let differ: Vec<usize> = (0..a.len()).filter(|&i| a[i] != b[i]).collect();
    match differ.as_slice() {
        [i] => keys_touch(a[*i], b[*i]),
        _ => true,
    }
}

/// Whether two letters are neighbours on a QWERTY keyboard.
fn keys_touch(x: char, y: char) -> bool {
    const ROWS: [(&str, f64); 3] = [("qwertyuiop", 0.0), ("asdfghjkl", 0.25), ("zxcvbnm", 0.75)];
    let place = |c: char| {
        ROWS.iter()
            .enumerate()
            .find_map(|(r, (keys, shift))| keys.find(c).map(|col| (r as f64, col as f64 + shift)))
    };
    match (place(x), place(y)) {
        (Some((r1, c1)), Some((r2, c2))) => (r1 - r2).abs() <= 1.0 && (c1 - c2).abs() <= 1.0,
        _ => false,
    }
}

/// Whether the reader already reads `word`: its stem is a stem of the table ("slowed").
fn reads_already(word: &str) -> bool {
    static STEMS: std::sync::OnceLock<std::collections::HashSet<String>> =
        std::sync::OnceLock::new();
    let table = STEMS.get_or_init(|| stems(spelling_targets()).into_iter().collect());
    stems(&[word.to_string()])
        .pop()
        .is_some_and(|s| table.contains(&s))
}

#[cfg(test)]
mod tests;
