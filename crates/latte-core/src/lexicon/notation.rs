//! Engineers' notation, rewritten as the table's words before a command is read: axis signs
//! ("+x", "z-"), assignments and signed amounts ("dz = +0.05", "x -= 10 cm", "v -40%"),
//! vectors ("move by (0, 0, 0.05)"), factors ("speed factor 0.8", "override to 150%",
//! "clearance x2"), an axis letter as a verb's object ("increase x", "lower the z") and the
//! jargon of machine tools and safety zones ("derate", "keep-out radius", "pad the cup").

use std::borrow::Cow;
use std::sync::OnceLock;

use regex::{Captures, Regex};

use super::{TIME_KINDS, quantities};

/// A number as typed: "5", "0.05", ".5".
const NUMBER: &str = r"(?:\d+(?:\.\d*)?|\.\d+)";

/// Units that may follow an amount and go with it when the amount is rewritten.
const UNIT: &str = r"(?:%|(?:percent|cm|mm|m|inch(?:es)?|ft|metres?|meters?|centimet(?:re|er)s?|millimet(?:re|er)s?)\b)";

/// The (typed, words) pairs a rewrite made, for showing the reading as typed.
pub(super) type Rewrites = Vec<(String, String)>;

/// One rewrite of a command: the text after it, each (typed, words) pair recorded.
pub(super) type Step = fn(&str, &mut Rewrites) -> String;

/// The steps of engineers' notation, in the order they run.
const STEPS: &[Step] = &[
    speed_letters,
    vectors,
    axis_amounts,
    axis_objects,
    jargon,
    floors,
    factors,
    signed_amounts,
    axis_signs,
];

/// The table's words for a side along an axis: left = −x, right = +x, front = +y, back = −y,
/// up = +z.
fn side(axis: &str, positive: bool) -> &'static str {
    match (axis.to_ascii_lowercase().as_str(), positive) {
        ("x", true) => "to the right",
        ("x", false) => "to the left",
        ("y", true) => "forward",
        ("y", false) => "backward",
        ("z", true) => "up",
        _ => "down",
    }
}

pub(super) fn pattern(
    cell: &'static OnceLock<Regex>,
    text: impl FnOnce() -> String,
) -> &'static Regex {
    cell.get_or_init(|| Regex::new(&text()).expect("the notation patterns are valid"))
}

/// Whether a sign is a plus ("+", "plus", "positive", "pos"); anything else is a minus.
fn is_plus(sign: &str) -> bool {
    matches!(
        sign.trim().to_ascii_lowercase().as_str(),
        "+" | "plus" | "positive" | "pos"
    )
}

/// `text` with every match of `re` that `replace` gives words for replaced by them; each
/// (typed, words) pair is recorded in `typed`.
pub(super) fn rewrite(
    text: &str,
    re: &Regex,
    typed: &mut Rewrites,
    replace: impl Fn(&Captures, &str) -> Option<String>,
) -> String {
    let mut out = String::new();
    let mut last = 0;
    for caps in re.captures_iter(text) {
        let whole = caps.get(0).expect("a match has its text");
        let Some(words) = replace(&caps, &text[whole.end()..]) else {
            continue;
        };
        out.push_str(&text[last..whole.start()]);
        out.push_str(&words);
        // "more rápido": what was typed is shown, not the middle form "more fast" that an
        // earlier step made of it.
        let mut shown = format!(" {} ", whole.as_str().trim());
        for (earlier_typed, earlier_words) in typed.iter().rev() {
            let earlier = format!(" {earlier_words} ");
            if !earlier_words.is_empty() && shown.contains(&earlier) {
                shown = shown.replacen(&earlier, &format!(" {earlier_typed} "), 1);
            }
        }
        typed.push((shown.trim().to_string(), words.trim().to_string()));
        last = whole.end();
    }
    out.push_str(&text[last..]);
    out
}

/// `text` rewritten by each of `steps` in turn, the (typed, words) pairs added to `typed`.
pub(super) fn apply<'a>(
    steps: impl IntoIterator<Item = &'a Step>,
    text: &str,
    typed: &mut Rewrites,
) -> String {
    steps
        .into_iter()
        .fold(text.to_string(), |said, step| step(&said, typed))
}

/// `text` in the table's words, and the (typed, words) pairs it rewrote: learners' grammar in
/// the native order first (see `learners`), comparisons as plain comparatives (`comparisons`),
/// speed said as time as speed (`timing`), then engineers' notation.
pub(super) fn plain_words(text: &str) -> (Cow<'_, str>, Rewrites) {
    let mut typed = Vec::new();
    let steps = super::learners::STEPS
        .iter()
        .chain(super::comparisons::STEPS)
        .chain(super::timing::STEPS)
        .chain(STEPS);
    let said = apply(steps, text, &mut typed);
    if typed.is_empty() {
        (Cow::Borrowed(text), typed)
    } else {
        (Cow::Owned(said), typed)
    }
}

/// "v", "vel", "feed": speed ("v -40% near the cup", "lower v near the cup", "feed down near
/// the cup"; a "feed rate" is read as a rate); but "v" after a verb of being or going and
/// before a word of degree is a texter's "very" ("u r v close to the cup", "go v slowly").
fn speed_letters(text: &str, typed: &mut Rewrites) -> String {
    static RE: OnceLock<Regex> = OnceLock::new();
    let re = pattern(&RE, || {
        r"(?i)(?:\b(?P<prev>[\w']+)\s+)?\b(?P<letter>v|vel|feed)\b(?:\s+(?P<next>\w+))?".to_string()
    });
    const DEGREE: &[&str] = &[
        "close",
        "closely",
        "near",
        "slow",
        "slowly",
        "fast",
        "quick",
        "quickly",
        "far",
        "high",
        "low",
        "much",
        "carefully",
        "gently",
        "little",
        "tight",
        "tightly",
        "wide",
        "gradually",
        "smoothly",
        "careful",
        "gentle",
    ];
    const BEING_OR_GOING: &[&str] = &[
        "r", "are", "is", "was", "its", "it's", "thats", "that's", "youre", "you're", "ur", "im",
        "be", "go", "going", "move", "moving", "get", "getting", "come", "coming", "drive",
        "driving", "run", "running", "not", "so", "way",
    ];
    rewrite(text, re, typed, |caps, _| {
        let prev = caps.name("prev").map_or("", |m| m.as_str());
        let next = caps.name("next").map_or("", |m| m.as_str());
        let letter = caps["letter"].to_lowercase();
        if letter == "feed" && matches!(next.to_lowercase().as_str(), "rate" | "rates") {
            return None;
        }
        let very = letter != "feed"
            && DEGREE.contains(&next.to_lowercase().as_str())
            && BEING_OR_GOING.contains(&prev.to_lowercase().as_str());
        let word = if very { "very" } else { "speed" };
        Some(
            [prev, word, next]
                .into_iter()
                .filter(|w| !w.is_empty())
                .collect::<Vec<_>>()
                .join(" "),
        )
    })
}

/// "move by (-0.05, 0, 0)", "apply an offset of (0, 0, 0.05)": the side of the largest
/// component (x, y, and z if given).
fn vectors(text: &str, typed: &mut Rewrites) -> String {
    static RE: OnceLock<Regex> = OnceLock::new();
    let re = pattern(&RE, || {
        let n = format!(r"[+\-−]?{NUMBER}");
        format!(
            r"(?i)(?:\b(?:by|of|to)\s*|=\s*)?[\[(]\s*(?P<x>{n})\s*(?:m\b)?\s*[,;]\s*(?P<y>{n})\s*(?:m\b)?\s*(?:[,;]\s*(?P<z>{n})\s*(?:m\b)?\s*)?[\])]"
        )
    });
    rewrite(text, re, typed, |caps, _| {
        let parts: Vec<(&str, f64)> = ["x", "y", "z"]
            .into_iter()
            .filter_map(|axis| {
                let value = caps.name(axis)?.as_str().replace('−', "-");
                Some((axis, value.parse::<f64>().ok()?))
            })
            .collect();
        let (axis, value) = parts
            .iter()
            .copied()
            .max_by(|a, b| a.1.abs().total_cmp(&b.1.abs()))?;
        // No side for a zero vector, nor for two components of the same size.
        let ties = parts.iter().filter(|(_, v)| v.abs() == value.abs()).count();
        (value != 0.0 && ties == 1).then(|| format!(" {}", side(axis, value > 0.0)))
    })
}

/// "x -= 10 cm", "dz = +0.05", "delta y -3 cm", "z +5 cm", "shift x by -2 cm": a signed change
/// of a coordinate. A bare "x = 0.5" sets a position rather than moving by it, and is left.
fn axis_amounts(text: &str, typed: &mut Rewrites) -> String {
    static RE: OnceLock<Regex> = OnceLock::new();
    let re = pattern(&RE, || {
        format!(
            r"(?i)(?:(?P<delta>\bd|\bdelta[\s_]*|Δ\s*)|\b)(?P<axis>[xyz])\s*(?:(?P<op>[+\-−])=|(?P<assign>=\s*(?P<assigned>[+\-−])?)|(?:\bby\s+)?(?P<sign>[+\-−]))\s*{NUMBER}(?:\s*{UNIT})?"
        )
    });
    rewrite(text, re, typed, |caps, _| {
        // "dz = 0.05", "dx = -0.05" move by it; "z = 0.05" is a place.
        let positive = match (caps.name("assign"), caps.name("delta")) {
            (Some(_), None) => return None,
            (Some(_), Some(_)) => caps.name("assigned").is_none_or(|m| is_plus(m.as_str())),
            (None, _) => is_plus(caps.name("op").or(caps.name("sign"))?.as_str()),
        };
        Some(format!(" {} ", side(&caps["axis"], positive)))
    })
}

/// Nouns after an axis letter that still mean the axis ("the x coordinates", "z height").
const AXIS_NOUNS: &str = r"(?:[\s-]*(?:coordinates?|coords?|values?|positions?|axis|component|offset|level|heights?|direction))?";

/// "increase x", "lower the z coordinates", "add to y", "toward higher x": an axis letter as
/// what a verb of more or less changes.
fn axis_objects(text: &str, typed: &mut Rewrites) -> String {
    static VERB: OnceLock<Regex> = OnceLock::new();
    static COMPARED: OnceLock<Regex> = OnceLock::new();
    let verb = pattern(&VERB, || {
        format!(
            r"(?i)\b(?:(?P<more>increase|increment|raise|elevate|lift|bump(?:\s+up)?|boost|grow|add\s+to)|decrease|decrement|lower|reduce|drop|sink|subtract\s+from|take\s+away\s+from|diminish)\s+(?:the\s+)?(?:(?:path|trajectory|route|robot|tool|arm|waypoints?)(?:'?s)?\s+)?(?P<axis>[xyz])\b{AXIS_NOUNS}"
        )
    });
    let compared = pattern(&COMPARED, || {
        format!(
            r"(?i)(?:\b(?:towards?|to|at|for|in\s+the\s+direction\s+of)\s+(?:an?\s+)?)?\b(?:(?P<more>higher|larger|greater|bigger|increasing)|lower|smaller|decreasing|reduced)\s+(?P<axis>[xyz])\b{AXIS_NOUNS}"
        )
    });
    // "x-ray": a letter that goes on as a word is no axis.
    let is_axis = |rest: &str| {
        let mut chars = rest.chars();
        !(chars.next() == Some('-') && chars.next().is_some_and(char::is_alphanumeric))
    };
    // The verbs of more name the positive side.
    let more = |caps: &Captures| caps.name("more").is_some();
    let said = rewrite(text, verb, typed, |caps, rest| {
        is_axis(rest).then(|| format!("move {}", side(&caps["axis"], more(caps))))
    });
    rewrite(&said, compared, typed, |caps, rest| {
        is_axis(rest).then(|| side(&caps["axis"], more(caps)).to_string())
    })
}

/// Shop-floor and safety-zone words: "derate" (less speed, in [`super::LESS_WORDS`]), a
/// keep-out zone as a clearance ("shrink the keep-out radius around the cup"), "pad the cup"
/// as more room around it, and a cycle time stretched (longer) or compressed (shorter).
fn jargon(text: &str, typed: &mut Rewrites) -> String {
    static KEEP_OUT: OnceLock<Regex> = OnceLock::new();
    static PAD: OnceLock<Regex> = OnceLock::new();
    static STRETCH: OnceLock<Regex> = OnceLock::new();
    let keep_out = pattern(&KEEP_OUT, || {
        r"(?i)\b(?:keep-?out|keep\s+out\s+(?:zone|radius|area|region|envelope|distance|margin|bubble))(?:\s+(?:zone|radius|area|region|envelope|distance|margin|bubble))?\b".to_string()
    });
    // Only as the verb of its clause: "the landing pad" is a thing.
    let pad = pattern(&PAD, || {
        r"(?i)(?P<lead>^\s*|[,;.!]\s*|\b(?:please|just|and|then|also|now)\s+)pad(?:\s+out)?\s+(?:around\s+)?(?P<det>the|that|this)\b".to_string()
    });
    let stretch = pattern(&STRETCH, || {
        format!(
            r"(?i)\b(?P<verb>stretch|compress|squeeze)(?:\s+out)?\s+(?P<what>(?:the\s+)?(?:(?:{})\s+time|duration|runtime)\b)",
            TIME_KINDS.join("|")
        )
    });
    let said = rewrite(text, keep_out, typed, |_, _| Some("clearance".to_string()));
    let said = rewrite(&said, pad, typed, |caps, _| {
        Some(format!(
            "{}leave more room around {}",
            &caps["lead"], &caps["det"]
        ))
    });
    rewrite(&said, stretch, typed, |caps, _| {
        let verb = if caps["verb"].eq_ignore_ascii_case("stretch") {
            "lengthen"
        } else {
            "shorten"
        };
        Some(format!("{verb} {}", &caps["what"]))
    })
}

/// Distance quantities whose least value a command may set ("min clearance from the cup = 25
/// cm").
const DISTANCES: &str = "clearance|distance|gap|separation|standoff|margin|buffer|spacing|dist";

/// "min clearance from the cup = 25 cm": the least distance to keep, not less clearance. The
/// word goes; the amount says it (a floor, see [`crate::amount::parse`]).
fn floors(text: &str, typed: &mut Rewrites) -> String {
    static RE: OnceLock<Regex> = OnceLock::new();
    let re = pattern(&RE, || {
        format!(r"(?i)\b(?:min|minimum)\s+(?P<q>{DISTANCES})\b(?P<rest>[^,;]*?\d)")
    });
    rewrite(text, re, typed, |caps, _| {
        Some(format!("{}{}", &caps["q"], &caps["rest"]))
    })
}

/// A quantity word ("speed", "gap") and where words that change it go: before a compound's
/// first word ("cycle time", "feed rate").
struct Quantity {
    insert_at: usize,
    /// Where the quantity word ends.
    end: usize,
}

/// Word spans of `text`: (start, end, lowercase word).
fn spans(text: &str) -> Vec<(usize, usize, String)> {
    static WORD: OnceLock<Regex> = OnceLock::new();
    let word = pattern(&WORD, || r"[\w']+|[,;.!?]".to_string());
    word.find_iter(text)
        .map(|m| (m.start(), m.end(), m.as_str().to_lowercase()))
        .collect()
}

fn quantity_word(word: &str) -> bool {
    quantities().any(|(q, _)| word == *q || word.strip_suffix('s') == Some(q))
}

/// The quantity an amount between bytes `start` and `end` changes: the nearest quantity word
/// of its clause up to `left` words before it, else up to `right` words after it.
fn quantity_near(
    text: &str,
    start: usize,
    end: usize,
    left: usize,
    right: usize,
) -> Option<Quantity> {
    let w = spans(text);
    let stop = |s: &str| matches!(s, "," | ";" | "." | "!" | "?");
    let found = |k: usize| {
        // "cycle time", "feed rate": the change goes before the compound.
        let first =
            if k > 0 && (TIME_KINDS.contains(&w[k - 1].2.as_str()) || quantity_word(&w[k - 1].2)) {
                k - 1
            } else {
                k
            };
        Quantity {
            insert_at: w[first].0,
            end: w[k].1,
        }
    };
    for k in (0..w.len()).rev().filter(|&k| w[k].1 <= start).take(left) {
        if stop(&w[k].2) {
            break;
        }
        let time_of_motion = k > 0 && TIME_KINDS.contains(&w[k - 1].2.as_str());
        if quantity_word(&w[k].2) && (w[k].2 != "time" || time_of_motion) {
            return Some(found(k));
        }
    }
    for k in (0..w.len()).filter(|&k| w[k].0 >= end).take(right) {
        if stop(&w[k].2) {
            break;
        }
        if quantity_word(&w[k].2) {
            return Some(found(k));
        }
    }
    None
}

/// `text` with each amount `re` finds that `change` reads (more or not, and how many words
/// before and after it to look for its quantity) taken out and "more" or "less" put before
/// the quantity it changes.
fn change_quantities(
    text: &str,
    re: &Regex,
    typed: &mut Rewrites,
    change: impl Fn(&Captures) -> Option<(bool, usize, usize)>,
) -> String {
    // (start, end, words): each amount goes, its word goes before the quantity it changes.
    let mut edits: Vec<(usize, usize, String)> = Vec::new();
    for caps in re.captures_iter(text) {
        let whole = caps.get(0).expect("a match has its text");
        let Some((more, left, right)) = change(&caps) else {
            continue;
        };
        let (start, end) = (whole.start(), whole.end());
        // A quantity inside the amount ("override to 150%") keeps its word.
        let own = spans(&text[start..end])
            .into_iter()
            .find(|(_, _, w)| quantity_word(w));
        let word = if more { "more" } else { "less" };
        if edits.iter().any(|(a, b, _)| *a < end && start < *b) {
            continue;
        }
        // What is shown as read: the quantity with its amount ("speed factor 0.8").
        let mut shown = whole.as_str();
        match own {
            Some((a, b, _)) => {
                edits.push((
                    start,
                    end,
                    format!(" {word} {} ", &text[start + a..start + b]),
                ));
            }
            None => {
                let Some(q) = quantity_near(text, start, end, left, right) else {
                    continue;
                };
                edits.push((start, end, " ".to_string()));
                edits.push((q.insert_at, q.insert_at, format!("{word} ")));
                shown = &text[q.insert_at.min(start)..q.end.max(end)];
            }
        }
        typed.push((shown.trim().to_string(), word.to_string()));
    }
    edits.sort_by_key(|(a, b, _)| (*a, *b));
    let mut out = String::new();
    let mut last = 0;
    for (a, b, words) in edits {
        if a < last {
            continue;
        }
        out.push_str(&text[last..a]);
        out.push_str(&words);
        last = b;
    }
    out.push_str(&text[last..]);
    out
}

/// "speed factor 0.8", "speed multiplier 1.4 near the cup", "override to 150%", "separation
/// x2", "set the speed to 50%": a factor on a quantity is more of it above one, less below.
fn factors(text: &str, typed: &mut Rewrites) -> String {
    static NAMED: OnceLock<Regex> = OnceLock::new();
    static TIMES: OnceLock<Regex> = OnceLock::new();
    static SHARE: OnceLock<Regex> = OnceLock::new();
    let named = pattern(&NAMED, || {
        format!(
            r"(?i)\b(?P<word>factor|multiplier|scale|scaling|ratio|override)\b(?:\s+(?:down|up|back))?\s*(?:of|to|=|:|at|by)?\s*(?P<n>{NUMBER})\s*(?P<pct>%|percent\b)?"
        )
    });
    let times = pattern(&TIMES, || {
        format!(r"(?i)(?:\bx|×\s?|\*\s?)(?P<n>{NUMBER})\b")
    });
    let share = pattern(&SHARE, || {
        format!(r"(?i)\b(?:to|at)\s+(?P<n>{NUMBER})\s*(?P<pct>%|percent\b)")
    });
    let value = |caps: &Captures| {
        let n: f64 = caps["n"].parse().ok()?;
        // "override 150": an override is a percentage.
        let percent = caps.name("pct").is_some()
            || (caps
                .name("word")
                .is_some_and(|w| w.as_str().eq_ignore_ascii_case("override"))
                && n > 5.0);
        let factor = if percent { n / 100.0 } else { n };
        (factor.is_finite() && factor > 0.0 && factor != 1.0).then_some(factor > 1.0)
    };
    let said = change_quantities(text, named, typed, |caps| Some((value(caps)?, 3, 0)));
    let said = change_quantities(&said, times, typed, |caps| Some((value(caps)?, 8, 2)));
    change_quantities(&said, share, typed, |caps| Some((value(caps)?, 4, 1)))
}

/// "v -40% near the cup", "gap to the cup -3 cm", "clearance +10 cm", "v -= 20%", "-30% speed":
/// a signed amount of a quantity is more of it or less.
fn signed_amounts(text: &str, typed: &mut Rewrites) -> String {
    static RE: OnceLock<Regex> = OnceLock::new();
    let re = pattern(&RE, || {
        format!(
            r"(?i)(?:^|[\s(:=,])(?:(?P<op>[+\-−])=\s*|(?P<sign>[+\-−])\s?)(?P<n>{NUMBER})(?:\s*{UNIT})?"
        )
    });
    change_quantities(text, re, typed, |caps| {
        let n: f64 = caps["n"].parse().ok()?;
        let sign = caps.name("op").or(caps.name("sign"))?.as_str();
        (n > 0.0).then(|| (is_plus(sign), 8, 2))
    })
}

/// Axis notation ("translate along +x", "shift in the negative z direction", "move y-").
fn axis_signs(text: &str, typed: &mut Rewrites) -> String {
    static RE: OnceLock<Regex> = OnceLock::new();
    let re = pattern(&RE, || {
        r"(?i)(?:\bthe\s+)?(?:(?P<sign>[+\-−]|\b(?:plus|positive|pos|minus|negative|neg)\s+)(?P<axis>[xyz])\b|\b(?P<axis2>[xyz]) ?(?P<sign2>[+\-−]))(?:[\s-]*(?:axis|direction)\b)?".to_string()
    });
    rewrite(text, re, typed, |caps, rest| {
        // "x-ray", "z-axis": a sign after the letter counts only where it ends the word.
        if caps.name("sign2").is_some() && rest.chars().next().is_some_and(char::is_alphanumeric) {
            return None;
        }
        let sign = caps
            .name("sign")
            .or(caps.name("sign2"))
            .map_or("", |m| m.as_str());
        let axis = caps
            .name("axis")
            .or(caps.name("axis2"))
            .map_or("", |m| m.as_str());
        Some(side(axis, is_plus(sign)).to_string())
    })
}
