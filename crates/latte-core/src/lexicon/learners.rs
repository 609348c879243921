//! Learners' grammar, and the habits of Englishes other than the reader's, rewritten in the
//! native order before a command is read: many who type to latte learnt English late and write
//! "more near", "far of the cup", "is very at right, move at left", "augment the velocity" or
//! "more lento", or ask in the English of South Asia, "speed up a bit, no?". Each step maps one
//! such habit onto the words the reader knows, so the rest of it need not know them.

use std::sync::OnceLock;

use regex::{Captures, Regex};

use super::notation::{Rewrites, Step, pattern, rewrite};

/// The steps that put a command in the native order, in the order they run.
pub(super) const STEPS: &[Step] = &[
    tag_questions,
    borrowed_words,
    comparatives,
    prepositions,
    complaints,
    sides,
];

/// The first word of `rest` (the text after a match), lower-cased; empty at the end or before
/// punctuation.
fn next_word(rest: &str) -> String {
    rest.trim_start()
        .split(|c: char| !c.is_alphanumeric() && c != '\'')
        .next()
        .unwrap_or_default()
        .to_lowercase()
}

/// "speed up a bit, no?", "better you go lower, na?", "keep clear of the cup, right?": after an
/// order, a tag that asks for agreement ends the sentence, and its "no" denies nothing (read as
/// a complaint's tag, "speed up a bit, no?" slowed down). After a description the tag says what
/// is wrong ("bit slow, isn't it?"), and a "no?" there is that tag too ("it is too fast, no?
/// slow down" is not "no slowing down"). "right?" and "ok?" are tags only after a comma ("go
/// right?" is a side).
fn tag_questions(text: &str, typed: &mut Rewrites) -> String {
    static RE: OnceLock<Regex> = OnceLock::new();
    let re = pattern(&RE, || {
        r"(?i)(?P<before>[^,.;!?]*)(?:(?P<no>(?:,\s*|\s+)\b(?:no|na|nah|naa)\s*\?)|,\s*\b(?P<description>isn't\s+it|isnt\s+it|is\s+it|innit)\s*\?|,\s*\b(?:right|ok|okay|yes|yeah|correct)\s*\?)".to_string()
    });
    rewrite(text, re, typed, |caps, _| {
        let before = &caps["before"];
        if caps.name("description").is_some() {
            // "slow, isn't it?" says what the robot does: "slow" is no order here.
            None
        } else if is_order(before) {
            Some(format!("{before}."))
        } else {
            // "it is too fast, no? slow down": the "no" would deny the order after it.
            caps.name("no").map(|_| format!("{before}, isn't it?"))
        }
    })
}

/// Words that may come before an order's verb ("please", "kindly", "better you").
const BEFORE_AN_ORDER: &[&str] = &[
    "please", "pls", "plz", "kindly", "just", "so", "then", "now", "and", "but", "also", "ok",
    "okay", "better", "you", "u", "can", "could", "would", "will",
];

/// Verbs an order starts with.
const ORDER_VERBS: &[&str] = &[
    "go", "move", "come", "get", "keep", "stay", "speed", "slow", "hurry", "raise", "lift",
    "lower", "drop", "bring", "take", "give", "make", "put", "shift", "pass", "pick", "hug",
    "steer", "back", "head", "climb", "descend", "run", "drive", "push", "pull", "ease",
    "increase", "decrease", "reduce", "stick", "try", "do", "be", "swing", "veer", "zip",
];

/// Whether `clause` is an order: its first word, after the words of [`BEFORE_AN_ORDER`], is
/// one of [`ORDER_VERBS`].
fn is_order(clause: &str) -> bool {
    let words = super::words(clause);
    words
        .iter()
        .find(|w| !BEFORE_AN_ORDER.contains(&w.as_str()))
        .is_some_and(|w| ORDER_VERBS.contains(&w.as_str()))
}

/// Words learners bring from their first language, or English words in that language's sense:
/// "lento" (slow), "rapido" (fast), "augment" (increase), "diminish" (decrease), "approximate
/// (to) the cup" (get closer to it), "retrocede" (move back), "displace" (move), "separate"
/// (move away).
fn borrowed_words(text: &str, typed: &mut Rewrites) -> String {
    static RE: OnceLock<Regex> = OnceLock::new();
    let re = pattern(&RE, || {
        r"(?i)\b(?P<word>lent[oa]|lentamente|r[aá]pid[oa]|rapidamente|veloce|augment(?:s|ed|ing)?|diminish(?:es|ed|ing)?|retroced(?:e|es|ed|ing)|displac(?:e|es|ed|ing)|separat(?:e|es|ed|ing))\b|\b(?P<approach>approximat(?:e|es|ed|ing))(?:\s+more)?(?:\s+(?:to|at|of|with))?\b".to_string()
    });
    rewrite(text, re, typed, |caps: &Captures, _| {
        if let Some(m) = caps.name("approach") {
            let ending = ending(m.as_str(), "approximat");
            let verb = match ending {
                "es" => "gets",
                "ed" => "got",
                "ing" => "getting",
                _ => "get",
            };
            return Some(format!("{verb} closer to"));
        }
        let word = caps["word"].to_lowercase();
        let plain = match word.as_str() {
            "lentamente" => "slowly".to_string(),
            w if w.starts_with("lent") => "slow".to_string(),
            w if w.starts_with("rap") || w.starts_with("ráp") || w == "veloce" => {
                "fast".to_string()
            }
            w if w.starts_with("augment") => inflect("increase", ending(w, "augment")),
            w if w.starts_with("diminish") => inflect("decrease", ending(w, "diminish")),
            w if w.starts_with("retroced") => inflect("move back", ending(w, "retroced")),
            w if w.starts_with("displac") => inflect("move", ending(w, "displac")),
            w => inflect("move away", ending(w, "separat")),
        };
        Some(plain)
    })
}

/// What follows `stem` in `word`, as a verb ending: "", "es" (for "s" too), "ed", "ing".
fn ending<'a>(word: &'a str, stem: &str) -> &'a str {
    match word.get(stem.len()..).unwrap_or_default() {
        "e" | "" => "",
        "s" | "es" => "es",
        other => other,
    }
}

/// `verb` (its first word, for "move back") with a learner's verb ending: "increases",
/// "moved back", "moving away".
fn inflect(verb: &str, ending: &str) -> String {
    let (head, tail) = verb.split_once(' ').unwrap_or((verb, ""));
    let stem = head.strip_suffix('e').unwrap_or(head);
    let head = match ending {
        "es" => format!("{head}s"),
        "ed" => format!("{stem}ed"),
        "ing" => format!("{stem}ing"),
        _ => head.to_string(),
    };
    if tail.is_empty() {
        head
    } else {
        format!("{head} {tail}")
    }
}

/// "more near", "more slow", "more high", "more big", and the doubled "more closer": the
/// comparative the learner means ("nearer", "slower", "higher", "bigger", "closer"). "more
/// slowly", "more quickly" are English already and are left.
fn comparatives(text: &str, typed: &mut Rewrites) -> String {
    static RE: OnceLock<Regex> = OnceLock::new();
    let re = pattern(&RE, || {
        r"(?i)\bmore\s+(?P<word>near|close|far|slow|quick|fast|high|low|big|small|nearer|closer|farther|further|slower|quicker|faster|higher|lower|bigger|smaller)\b".to_string()
    });
    rewrite(text, re, typed, |caps, _| {
        let word = caps["word"].to_lowercase();
        let comparative = match word.as_str() {
            "near" => "nearer",
            "close" => "closer",
            "far" => "farther",
            "slow" => "slower",
            "quick" => "quicker",
            "fast" => "faster",
            "high" => "higher",
            "low" => "lower",
            "big" => "bigger",
            "small" => "smaller",
            already => return Some(already.to_string()),
        };
        Some(comparative.to_string())
    })
}

/// "near of the cup", "close at the cup", "far of the cup", "distance with the cup", "away of
/// it": the preposition a native speaker puts there ("near the cup", "close to", "far from",
/// "distance from", "away from").
fn prepositions(text: &str, typed: &mut Rewrites) -> String {
    static RE: OnceLock<Regex> = OnceLock::new();
    let re = pattern(&RE, || {
        r"(?i)\b(?P<word>near|nearer|close|closer|far|farther|further|away|distant|distance)\s+(?:of|at|until)\b".to_string()
    });
    rewrite(text, re, typed, |caps, _| {
        let word = caps["word"].to_lowercase();
        let preposition = match word.as_str() {
            "near" | "nearer" => return Some(word),
            "close" | "closer" => "to",
            _ => "from",
        };
        Some(format!("{word} {preposition}"))
    })
}

/// "is very near the cup", "is very much rapid", "is very at right": a learner's "very" after
/// "is" says what is wrong, as "too" does ("is too near the cup"); a place after it is "too
/// far" that way ("is very at right" → "is too far to the right"), a height "too high / low".
fn complaints(text: &str, typed: &mut Rewrites) -> String {
    static RE: OnceLock<Regex> = OnceLock::new();
    let re = pattern(&RE, || {
        r"(?i)\b(?P<verb>is|are|it's|its|you're|youre)\s+very\s+(?:much\s+)?(?:(?:at|in|on|to|for)\s+(?:the\s+)?(?P<side>left|right|front|back|high|low|top|bottom)\b)?".to_string()
    });
    rewrite(text, re, typed, |caps, rest| {
        let verb = caps["verb"].to_lowercase();
        let Some(side) = caps.name("side") else {
            // "the speed is very good": praise, not a complaint; "there is very much room": an
            // amount of something, which the reader weighs itself.
            let next = next_word(rest);
            let complaint = !PRAISE.contains(&next.as_str()) && !super::is_quantity_or_side(&next);
            return complaint.then(|| format!("{verb} too "));
        };
        let side = side.as_str().to_lowercase();
        Some(match side.as_str() {
            "high" | "top" => format!("{verb} too high"),
            "low" | "bottom" => format!("{verb} too low"),
            _ => format!("{verb} too far to the {side}"),
        })
    })
}

/// Words after "is very" that praise what the robot does.
const PRAISE: &[&str] = &[
    "good",
    "nice",
    "fine",
    "well",
    "great",
    "ok",
    "okay",
    "perfect",
    "safe",
    "smooth",
    "important",
    "useful",
    "helpful",
    "better",
];

/// Words a side or a height may be followed by and still be the way to go ("move at left,
/// please").
const AFTER_A_SIDE: &[&str] = &[
    "", "please", "more", "a", "little", "bit", "now", "side", "part", "and", "then", "so", "pls",
    "plz", "thanks", "all", "of",
];

/// "move at left", "go for right side", "the path more in the left", "pass by the right side",
/// "go to up", "move at high": the side or the height to go to ("to the left", "to the right",
/// "up"). Not "at high speed", "in front of the cup", "at the back of the shelf": a noun after
/// the height, or "of" after the side, keeps the words as they are.
fn sides(text: &str, typed: &mut Rewrites) -> String {
    static RE: OnceLock<Regex> = OnceLock::new();
    let re = pattern(&RE, || {
        r"(?i)\b(?:(?:at|in|for|by)\s+(?:the\s+)?(?P<side>left|right|front|back)(?:\s+(?:side|part))?|(?:at|in|to|for)\s+(?:the\s+)?(?P<height>high|low|up|down))\b".to_string()
    });
    rewrite(text, re, typed, |caps, rest| {
        let next = next_word(rest);
        if !AFTER_A_SIDE.contains(&next.as_str()) || next == "of" {
            return None;
        }
        if let Some(height) = caps.name("height") {
            let way = match height.as_str().to_lowercase().as_str() {
                "high" | "up" => "up",
                _ => "down",
            };
            return Some(way.to_string());
        }
        let side = caps["side"].to_lowercase();
        // "in the front", "at the back": natives say these too; "in front" alone is "ahead".
        Some(format!("to the {side}"))
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn native(text: &str) -> String {
        super::super::notation::apply(STEPS, text, &mut Vec::new())
    }

    #[test]
    fn each_habit_becomes_the_native_words() {
        assert_eq!(native("augmented velocity"), "increased velocity");
        assert_eq!(native("it keeps separating"), "it keeps moving away");
        assert_eq!(native("retroceding a bit"), "moving back a bit");
        assert_eq!(native("more rápido"), "faster");
        assert_eq!(native("approximates to the cup"), "gets closer to the cup");
        assert_eq!(native("go more far of the cup"), "go farther from the cup");
        assert_eq!(native("is very at right"), "is too far to the right");
        assert_eq!(native("is very at low"), "is too low");
        assert_eq!(native("move at left please"), "move to the left please");
        assert_eq!(native("go to up"), "go up");
        assert_eq!(
            native("speed up a bit, no? thanks"),
            "speed up a bit. thanks"
        );
        assert_eq!(native("go right, right?"), "go right.");
        assert_eq!(native("kindly go lower na?"), "kindly go lower.");
        assert_eq!(native("kind of high, no?"), "kind of high, isn't it?");
        // Left as they are: English already, a noun after the height, "of" after the side.
        for kept in [
            "go more slowly",
            "pass at high speed",
            "stop in front of the cup",
            "the speed is very good",
            "there is very much room",
            "go right?",
            "faster? no, slower",
            "bit slow, isn't it?",
            "slow, isn't it?",
            "go up, is it?",
        ] {
            assert_eq!(native(kept), kept);
        }
    }
}
