//! Speed said as time, rewritten as speed before a command is read: how long the motion (or a
//! part of it) takes is the inverse of its speed. "take longer over the cup", "a few more
//! seconds by the cup", "draw it out" are slower; "less time", "sooner", "shave a few
//! seconds off", "cut short", "in half the time" faster; "it's over in no time" complains of
//! speed, "it takes forever" of slowness.

use std::sync::OnceLock;

use regex::{Captures, Regex};

use super::notation::{Rewrites, Step, pattern, rewrite};

/// The steps that say time as speed, in the order they run.
pub(super) const STEPS: &[Step] = &[longer_or_less, seconds, drawn_out, complaints];

/// How much, as said before "longer" or "less" ("a bit", "a good deal", "much"), as the group
/// `name`.
fn degree_group(name: &str) -> String {
    format!(
        r"(?P<{name}>(?:a\s+)?(?:bit|little|lot|good\s+deal|great\s+deal|touch|tad)\s+|much\s+|far\s+|way\s+|slightly\s+)?"
    )
}

/// The degree said, with its space ("a bit "), or nothing.
fn degree<'a>(caps: &'a Captures) -> &'a str {
    ["degree_longer", "degree_more", "degree_less"]
        .iter()
        .find_map(|name| caps.name(name))
        .map_or("", |m| m.as_str())
}

/// "take longer", "last a little longer", "go on for longer", "spend extra time", "more time",
/// "twice as long" (slower); "take less time", "spend less time", "be done sooner", "get it over
/// with sooner", "cut short", "half as long", "in half the time", "an earlier finish" (faster).
fn longer_or_less(text: &str, typed: &mut Rewrites) -> String {
    static RE: OnceLock<Regex> = OnceLock::new();
    let re = pattern(&RE, || {
        let (longer, more, less) = (
            degree_group("degree_longer"),
            degree_group("degree_more"),
            degree_group("degree_less"),
        );
        format!(
            r"(?i)\b(?:(?P<longer>(?:take|takes|taking|took|last|lasts|lasting|go\s+on(?:\s+for)?|goes\s+on(?:\s+for)?|spend\s+(?:a\s+while|some\s+time))\s+{longer}longer)|(?P<more>(?:spend|spends|spending|allow|give|take)\s+{more}(?:more|extra)\s+time)|(?P<less>(?:take|takes|taking|spend|spends|spending|allow|give)\s+{less}less\s+time)|(?P<sooner>(?:be\s+)?(?:done|over|finished)(?:\s+with\s+it)?\s+(?:sooner|earlier|quicker)|get\s+(?:it|\w+(?:\s+\w+){{0,2}})\s+(?:done|over\s+with|finished)\s+(?:sooner|earlier|quicker)|cut\s+short|an?\s+earlier\s+finish)|(?P<twice>(?:take|takes|last|lasts)\s+(?:twice|double|three\s+times)\s+as\s+long)|(?P<half>(?:take|takes|last|lasts)\s+half\s+as\s+long)|(?P<in_half>in\s+half\s+the\s+time))\b"
        )
    });
    rewrite(text, re, typed, |caps, _| {
        let degree = degree(caps);
        Some(
            if caps.name("longer").is_some() || caps.name("more").is_some() {
                format!("go {degree}slower")
            } else if caps.name("less").is_some() {
                format!("go {degree}faster")
            } else if caps.name("sooner").is_some() {
                "go faster".to_string()
            } else if caps.name("twice").is_some() {
                "go half as fast".to_string()
            } else if caps.name("half").is_some() {
                "go twice as fast".to_string()
            } else {
                "twice as fast".to_string()
            },
        )
    })
}

/// "add a few seconds by the cup", "give it a couple more seconds" (slower); "shave a few
/// seconds off the cup section", "knock a second or two off" (faster).
fn seconds(text: &str, typed: &mut Rewrites) -> String {
    static RE: OnceLock<Regex> = OnceLock::new();
    let re = pattern(&RE, || {
        let count =
            r"(?:a|one|two|a\s+couple\s+of|a\s+few|some|several|\d+)\s+(?:more\s+|extra\s+)?";
        format!(
            r"(?i)\b(?:(?P<add>(?:add|give|allow)\s+(?:\w+\s+){{0,3}}?{count}seconds?(?:\s+or\s+two)?(?:\s+to)?)|(?P<off>(?:shave|knock|take|cut)\s+(?:{count})?seconds?(?:\s+or\s+two)?\s+off(?:\s+of)?))\b"
        )
    });
    rewrite(text, re, typed, |caps, rest| {
        let slower = caps.name("add").is_some();
        // "shave a few seconds off the cup section": the part the time comes off.
        let through = matches!(
            rest.split_whitespace()
                .next()
                .map(str::to_lowercase)
                .as_deref(),
            Some("the" | "that" | "this")
        );
        let way = if slower { "go slower" } else { "go faster" };
        Some(if through {
            format!("{way} through")
        } else {
            way.to_string()
        })
    })
}

/// "draw out the move", "stretch the motion out": slow it down. ("linger" the table reads
/// already, with its negations: "less lingering about".)
fn drawn_out(text: &str, typed: &mut Rewrites) -> String {
    static RE: OnceLock<Regex> = OnceLock::new();
    let re = pattern(&RE, || {
        r"(?i)\b(?:draw|draws|drawing|drawn|stretch|stretches|stretching|stretched)\s+(?:\w+\s+){0,3}?out\b".to_string()
    });
    rewrite(text, re, typed, |_, _| Some("slow down".to_string()))
}

/// "it's over in no time", "in no time at all" (too quickly); "it takes forever", "takes
/// ages", "drags on" (is too slow), "crawls by for ages" (too slowly).
fn complaints(text: &str, typed: &mut Rewrites) -> String {
    static RE: OnceLock<Regex> = OnceLock::new();
    let re = pattern(&RE, || {
        r"(?i)\b(?:(?P<quick>in\s+no\s+time(?:\s+at\s+all)?)|(?P<takes>takes?\s+(?:forever|ages|all\s+day)|drags?\s+on)|for\s+ages)\b".to_string()
    });
    rewrite(text, re, typed, |caps, _| {
        Some(
            if caps.name("quick").is_some() {
                "too quickly"
            } else if caps.name("takes").is_some() {
                "is too slow"
            } else {
                "too slowly"
            }
            .to_string(),
        )
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn as_speed(text: &str) -> String {
        super::super::notation::apply(STEPS, text, &mut Vec::new())
    }

    #[test]
    fn time_becomes_speed() {
        assert_eq!(
            as_speed("take a bit longer near the cup"),
            "go a bit slower near the cup"
        );
        assert_eq!(
            as_speed("spend less time by the cup"),
            "go faster by the cup"
        );
        assert_eq!(as_speed("get the run finished sooner"), "go faster");
        assert_eq!(
            as_speed("the run should take twice as long"),
            "the run should go half as fast"
        );
        assert_eq!(as_speed("finish in half the time"), "finish twice as fast");
        assert_eq!(
            as_speed("add a few seconds by the cup"),
            "go slower by the cup"
        );
        assert_eq!(
            as_speed("shave a few seconds off the cup section"),
            "go faster through the cup section"
        );
        assert_eq!(as_speed("draw out the move"), "slow down the move");
        assert_eq!(as_speed("it takes forever"), "it is too slow");
        // Time that is not how long the motion takes is left.
        for kept in [
            "this time, go left",
            "take your time near the cup",
            "go out of the way",
        ] {
            assert_eq!(as_speed(kept), kept);
        }
    }
}
