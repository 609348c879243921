//! Comparisons, rewritten as the plain comparatives the reader knows before a command is read:
//! "you're not as close to the cup as you should be" (not close enough), "a third as fast" (0.33
//! times as fast), "three times as close to the cup" (much closer, not three times the speed),
//! "the gap should be a fraction of this" (much less gap), "the speed should be higher" (more
//! speed, not a higher path).

use std::sync::OnceLock;

use regex::Regex;

use super::notation::{Rewrites, Step, pattern, rewrite};

/// The steps that make comparisons plain comparatives, in the order they run.
pub(super) const STEPS: &[Step] = &[
    shortfalls,
    less_distant,
    equative_factors,
    fractions_of_this,
    quantity_predicates,
    present_line,
];

/// "you're not as close to the cup as you should be", "you aren't quite as near the cup as I'd
/// like", "not nearly as fast as it ought to be": what falls short of what is wanted asks for
/// more of it ("not close enough to the cup"). An order "not as fast, please" asks for less and
/// is left.
fn shortfalls(text: &str, typed: &mut Rewrites) -> String {
    static RE: OnceLock<Regex> = OnceLock::new();
    let re = pattern(&RE, || {
        r"(?i)(?P<not>\bnot|n't)\s+(?:nearly\s+|quite\s+|anything\s+like\s+|half\s+|at\s+all\s+)?as\s+(?P<adj>[a-z]+)\b(?P<middle>[^,.;!?]*?)\s+as\s+(?:you|it|we|i|they|the\s+\w+|one)?\s*(?:should|ought|could|need|needs|must|would|'d|want|wanted|like|hoped|expected|planned|asked|agreed|promised|said)\b[^,.;!?]*".to_string()
    });
    rewrite(text, re, typed, |caps, _| {
        let not = if &caps["not"] == "n't" { "n't" } else { "not" };
        Some(format!("{not} {} enough{}", &caps["adj"], &caps["middle"]))
    })
}

/// "less distant from the cup", "less far from it": nearer to it.
fn less_distant(text: &str, typed: &mut Rewrites) -> String {
    static RE: OnceLock<Regex> = OnceLock::new();
    let re = pattern(&RE, || {
        r"(?i)\bless\s+(?:distant|far|remote)(?:\s+(?:from|of))?\b".to_string()
    });
    rewrite(text, re, typed, |_, _| Some("nearer to".into()))
}

/// Fractions and multiples said as equatives: "a third as fast" is 0.33 times as fast (the
/// reader's factors); "three times as close to the cup", "twice as far from it" are a distance,
/// much closer or much farther, not a factor of the speed; "half as far from the cup" is much
/// closer.
fn equative_factors(text: &str, typed: &mut Rewrites) -> String {
    static RE: OnceLock<Regex> = OnceLock::new();
    let re = pattern(&RE, || {
        r"(?i)\b(?P<factor>(?:a|one)[\s-]+(?:third|quarter|fourth|fifth|tenth)|half|twice|double|(?:two|three|four|five|ten|\d+(?:\.\d+)?)\s+times)\s+as\s+(?P<adj>close|near|far|distant|fast|quick|rapid|slow)\b".to_string()
    });
    rewrite(text, re, typed, |caps, _| {
        let factor = caps["factor"].to_lowercase();
        let part = |name: &str| factor.contains(name);
        let value = if part("third") {
            0.33
        } else if part("quarter") || part("fourth") {
            0.25
        } else if part("fifth") {
            0.2
        } else if part("tenth") {
            0.1
        } else if factor == "half" {
            0.5
        } else {
            // Multiples: "twice", "double", "three times", "2 times".
            2.0
        };
        let adj = caps["adj"].to_lowercase();
        match adj.as_str() {
            "close" | "near" => Some(
                if value > 1.0 {
                    "much closer"
                } else {
                    "much farther"
                }
                .into(),
            ),
            "far" | "distant" => Some(
                if value > 1.0 {
                    "much farther"
                } else {
                    "much closer"
                }
                .into(),
            ),
            // Speeds: "half as fast" and multiples the amount reader knows; fractions it does not.
            _ if value < 0.5 => Some(format!("{value} times as {adj}")),
            _ => None,
        }
    })
}

/// "a fraction of this", "a multiple of what it is": much lower, much higher (then read with the
/// quantity they are said of, see [`quantity_predicates`]).
fn fractions_of_this(text: &str, typed: &mut Rewrites) -> String {
    static RE: OnceLock<Regex> = OnceLock::new();
    let re = pattern(&RE, || {
        r"(?i)\b(?:a\s+)?(?:small\s+)?(?P<kind>fraction|multiple)\s+of\s+(?:this|that|what\s+it\s+is(?:\s+now)?|now|the\s+current\s+(?:one|value|speed|gap)|its\s+current\s+value|the\s+present\s+one)\b".to_string()
    });
    rewrite(text, re, typed, |caps, _| {
        let lower = caps["kind"].eq_ignore_ascii_case("fraction");
        Some(if lower { "much lower" } else { "much higher" }.into())
    })
}

/// "the speed should be much higher", "make the gap to the cup smaller", "the clearance to the
/// cup should be lower": a quantity said to be (or made) more or less is more or less of it
/// ("much more speed", "less gap to the cup"), not a higher or lower path.
fn quantity_predicates(text: &str, typed: &mut Rewrites) -> String {
    static RE: OnceLock<Regex> = OnceLock::new();
    let re = pattern(&RE, || {
        r"(?i)\b(?P<make>make\s+)?(?:the\s+|your\s+|its\s+)?(?P<q>speed|pace|velocity|gap|clearance|distance|margin|buffer|spacing)\b(?P<place>(?:\s+(?:to|from|around|at|near|by|beside|past|next\s+to)(?:\s+[\w-]+){1,4}?)?)\s+(?P<modal>(?:should|could|must|can|would|might|ought\s+to|needs?\s+to|has\s+to)\s+be\s+)?(?P<degree>(?:much|a\s+lot|far|way|a\s+bit|a\s+little|slightly)\s+)?(?P<way>higher|lower|more|less|bigger|smaller|greater|larger|reduced|increased)\b".to_string()
    });
    rewrite(text, re, typed, |caps, _| {
        // "reduce the distance to the cup a bit more": "more" says how much of the verb.
        if caps.name("make").is_none() && caps.name("modal").is_none() {
            return None;
        }
        let way = caps["way"].to_lowercase();
        let more = matches!(
            way.as_str(),
            "higher" | "more" | "bigger" | "greater" | "larger" | "increased"
        );
        let degree = caps.name("degree").map_or("", |m| m.as_str());
        Some(format!(
            "{degree}{} {}{}",
            if more { "more" } else { "less" },
            &caps["q"],
            &caps["place"]
        ))
    })
}

/// "run below its present line", "above the current route", "left of its present course":
/// that way from where the path is ("below where it is").
fn present_line(text: &str, typed: &mut Rewrites) -> String {
    static RE: OnceLock<Regex> = OnceLock::new();
    let re = pattern(&RE, || {
        r"(?i)\b(?P<way>below|above|beneath|under|over|behind|ahead\s+of|in\s+front\s+of|left\s+of|right\s+of)\s+(?:its|the|their)\s+(?:present|current|existing|old)\s+(?:line|route|path|position|course|track)\b".to_string()
    });
    rewrite(text, re, typed, |caps, _| {
        let way = caps["way"].to_lowercase();
        let way = match way.as_str() {
            "beneath" | "under" => "below",
            "over" => "above",
            w if w.starts_with("in") => "ahead of",
            w => w,
        };
        Some(format!("{way} where it is"))
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn plain(text: &str) -> String {
        super::super::notation::apply(STEPS, text, &mut Vec::new())
    }

    #[test]
    fn comparisons_become_plain_comparatives() {
        assert_eq!(
            plain("you're not as close to the cup as you should be"),
            "you're not close enough to the cup"
        );
        assert_eq!(
            plain("you aren't quite as near the cup as I'd like"),
            "you aren't near enough the cup"
        );
        assert_eq!(plain("a third as fast"), "0.33 times as fast");
        assert_eq!(
            plain("three times as close to the cup"),
            "much closer to the cup"
        );
        assert_eq!(
            plain("half as far from the cup"),
            "much closer from the cup"
        );
        assert_eq!(
            plain("make the gap to the cup a fraction of this"),
            "much less gap to the cup"
        );
        assert_eq!(plain("the speed should be much higher"), "much more speed");
        assert_eq!(plain("run below its present line"), "run below where it is");
        assert_eq!(
            plain("be less distant from the cup"),
            "be nearer to the cup"
        );
        // Left as they are: orders that ask for less, speeds the reader's factors know.
        for kept in [
            "not as fast, please",
            "half as fast as now",
            "twice as fast",
            "reduce the distance to the cup a bit more",
        ] {
            assert_eq!(plain(kept), kept);
        }
    }
}
