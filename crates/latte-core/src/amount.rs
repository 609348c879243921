//! Amounts a command states — "5 cm to the left", "10 cm further from the cup", "stay 20 cm
//! from the glass", "20 % slower", "half speed", "0.1 m/s near the laptop" — and the size of
//! change that meets them.
//!
//! An engine decides a change's shape (where it acts, how smoothly it fades); a number the user
//! typed decides its size. After either engine runs, its change is scaled (in scene units, the
//! shape kept) until it meets the amount, and what the final path achieves after the
//! constraints is measured and reported, so "5 cm" is checked, not assumed.

use serde::Serialize;

use crate::intent::Effect;
use crate::trajectory::{Trajectory, Waypoint};

/// An amount as the command states it.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum Amount {
    /// A change of position (metres): a shift, or a change of distance to the object.
    Length { metres: f64 },
    /// A distance to keep from the object's surface (metres): "stay 20 cm from the cup".
    Distance { metres: f64, at_least: bool },
    /// A share of the quantity: "20 % slower", "10 % closer".
    Percent { percent: f64 },
    /// The speed multiplied by this: "half speed" 0.5, "twice as fast" 2, "three times slower"
    /// 1/3.
    SpeedFactor { factor: f64 },
    /// A speed to run at (m/s).
    Speed { metres_per_second: f64 },
}

impl Amount {
    /// The amount as a person would write it.
    pub fn describe(&self) -> String {
        match *self {
            Amount::Length { metres } => length(metres),
            Amount::Distance { metres, at_least } => {
                format!(
                    "{}{} from it",
                    if at_least { "at least " } else { "" },
                    length(metres)
                )
            }
            Amount::Percent { percent } => format!("{percent} %"),
            Amount::SpeedFactor { factor } => format!("{factor:.2}× the speed"),
            Amount::Speed { metres_per_second } => format!("{metres_per_second} m/s"),
        }
    }
}

fn length(metres: f64) -> String {
    if metres < 1.0 {
        format!("{:.1} cm", 100.0 * metres)
    } else {
        format!("{metres:.2} m")
    }
}

/// What the final path should show, in scene units.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum Target {
    /// The largest move along the effect's axis (metres).
    Shift { metres: f64 },
    /// The distance to the object's surface changes by this (metres, + further) where the
    /// path moves most that way.
    DistanceChange { metres: f64 },
    /// The path's least distance to the object's surface becomes this (metres).
    DistanceTo { metres: f64 },
    /// The speed (at the waypoint nearest the object, or on average over the path) is this
    /// times the original's.
    SpeedRatio { ratio: f64 },
    /// The speed (as above) becomes this (m/s).
    SpeedTo { metres_per_second: f64 },
}

impl Target {
    /// What is measured, in the target's own unit, on `path` against `original`.
    pub fn measure(
        &self,
        effect: Effect,
        original: &Trajectory,
        path: &Trajectory,
        at: &Place,
    ) -> f64 {
        match *self {
            Target::Shift { .. } => shift(effect, original, path),
            Target::DistanceChange { metres } => at.largest_change(original, path, metres.signum()),
            Target::DistanceTo { .. } => at.least_distance(path),
            Target::SpeedRatio { .. } => {
                speed(effect, path, at) / speed(effect, original, at).max(1e-9)
            }
            Target::SpeedTo { .. } => speed(effect, path, at),
        }
    }

    /// The value the target asks for, in the unit `measure` returns.
    pub fn wanted(&self) -> f64 {
        match *self {
            Target::Shift { metres }
            | Target::DistanceChange { metres }
            | Target::DistanceTo { metres } => metres,
            Target::SpeedRatio { ratio } => ratio,
            Target::SpeedTo { metres_per_second } => metres_per_second,
        }
    }

    /// Whether `achieved` is close enough to what was asked (a fifth of it, and at least
    /// 5 mm, 0.02 of the ratio or 0.01 m/s, given).
    pub fn met(&self, achieved: f64) -> bool {
        let wanted = self.wanted();
        let floor = match self {
            Target::SpeedRatio { .. } => 0.02,
            Target::SpeedTo { .. } => 0.01,
            _ => 0.005,
        };
        (achieved - wanted).abs() <= (0.2 * self.scale()).max(floor)
    }

    /// The size of the asked change, what a tolerance is a share of.
    fn scale(&self) -> f64 {
        match *self {
            Target::SpeedRatio { ratio } => (ratio - 1.0).abs(),
            t => t.wanted().abs(),
        }
    }

    /// The target and what the final path achieved, in words.
    pub fn describe(&self, achieved: f64) -> String {
        match *self {
            Target::Shift { metres } => {
                format!("shift {} (the path: {})", length(metres), length(achieved))
            }
            Target::DistanceChange { metres } => format!(
                "{} {} (the path: {})",
                length(metres.abs()),
                if metres >= 0.0 { "further" } else { "closer" },
                signed_length(achieved)
            ),
            Target::DistanceTo { metres } => {
                format!(
                    "{} from it (the path: {})",
                    length(metres),
                    length(achieved)
                )
            }
            Target::SpeedRatio { ratio } => format!(
                "{:.0} % of the speed (the path: {:.0} %)",
                100.0 * ratio,
                100.0 * achieved
            ),
            Target::SpeedTo { metres_per_second } => {
                format!("{metres_per_second:.2} m/s (the path: {achieved:.2} m/s)")
            }
        }
    }
}

fn signed_length(metres: f64) -> String {
    let sign = if metres >= 0.0 { "+" } else { "−" };
    format!("{sign}{}", length(metres.abs()))
}

/// Where a change near an object is measured: the object and the distance to its surface.
pub struct Place<'a> {
    pub object: Option<[f64; 3]>,
    /// Distance from a point to the object's surface.
    pub surface: &'a dyn Fn([f64; 3]) -> f64,
}

impl Place<'_> {
    /// The least distance of `t`'s waypoints to the object's surface.
    pub fn least_distance(&self, t: &Trajectory) -> f64 {
        t.waypoints
            .iter()
            .map(|w| (self.surface)(w.position))
            .fold(f64::INFINITY, f64::min)
    }

    /// The largest change of the distance to the surface, signed so that `sign` (+1 further,
    /// −1 closer) is positive, over the waypoints; returned with that sign again.
    fn largest_change(&self, original: &Trajectory, path: &Trajectory, sign: f64) -> f64 {
        let most = original
            .waypoints
            .iter()
            .zip(&path.waypoints)
            .map(|(a, b)| sign * ((self.surface)(b.position) - (self.surface)(a.position)))
            .fold(0.0, f64::max);
        sign * most
    }

    /// The waypoint of `t` nearest the object.
    fn nearest(&self, t: &Trajectory) -> Option<usize> {
        crate::intent::nearest_waypoints(t, self.object?)
            .first()
            .copied()
    }
}

/// The largest move of `path` from `original` along the effect's axis.
fn shift(effect: Effect, original: &Trajectory, path: &Trajectory) -> f64 {
    let Some((axis, sign)) = effect.axis() else {
        return 0.0;
    };
    original
        .waypoints
        .iter()
        .zip(&path.waypoints)
        .map(|(a, b)| sign * (b.position[axis] - a.position[axis]))
        .fold(0.0, f64::max)
}

/// The speed a speed target is about: at the waypoint nearest the object for a change near
/// it, the mean over the path otherwise.
fn speed(effect: Effect, t: &Trajectory, at: &Place) -> f64 {
    match effect {
        Effect::SlowerNear | Effect::FasterNear => {
            at.nearest(t).map(|i| t.waypoints[i].speed).unwrap_or(0.0)
        }
        _ => t.waypoints.iter().map(|w| w.speed).sum::<f64>() / t.len().max(1) as f64,
    }
}

/// The target an amount sets for a change, or `None` when the amount does not fit it ("5 cm"
/// for a speed change).
pub fn target(amount: Amount, effect: Effect) -> Option<Target> {
    let slower = matches!(effect, Effect::Slower | Effect::SlowerNear);
    let faster = matches!(effect, Effect::Faster | Effect::FasterNear);
    let distance = matches!(effect, Effect::Closer | Effect::Further);
    let away = if effect == Effect::Further { 1.0 } else { -1.0 };
    Some(match amount {
        Amount::Length { metres } | Amount::Distance { metres, .. } if effect.axis().is_some() => {
            Target::Shift { metres }
        }
        Amount::Length { metres } if distance => Target::DistanceChange {
            metres: away * metres,
        },
        Amount::Distance { metres, .. } if distance => Target::DistanceTo { metres },
        Amount::Percent { percent } if slower && percent < 100.0 => Target::SpeedRatio {
            ratio: 1.0 - percent / 100.0,
        },
        Amount::Percent { percent } if faster => Target::SpeedRatio {
            ratio: 1.0 + percent / 100.0,
        },
        Amount::SpeedFactor { factor } if (slower && factor < 1.0) || (faster && factor > 1.0) => {
            Target::SpeedRatio { ratio: factor }
        }
        Amount::Speed { metres_per_second } if slower || faster => {
            Target::SpeedTo { metres_per_second }
        }
        _ => return None,
    })
}

/// A distance target the path already meets in the direction asked ("stay at least 20 cm from
/// the cup" on a path 30 cm from it): nothing is to change.
pub fn already_met(
    target: &Target,
    effect: Effect,
    original: &Trajectory,
    at: &Place,
) -> Option<f64> {
    let Target::DistanceTo { metres } = *target else {
        return None;
    };
    let now = at.least_distance(original);
    let met = match effect {
        Effect::Further => now >= metres,
        _ => now <= metres,
    };
    met.then_some(now)
}

/// The original with `strength` times the change from it to `predicted` (speeds kept ≥ 0).
pub fn scale_change(original: &Trajectory, predicted: &Trajectory, strength: f64) -> Trajectory {
    if strength == 1.0 {
        return predicted.clone();
    }
    let waypoints = original
        .waypoints
        .iter()
        .zip(&predicted.waypoints)
        .map(|(a, b)| {
            let (a, b) = (a.to_array(), b.to_array());
            let mut w: [f64; 4] = std::array::from_fn(|c| a[c] + strength * (b[c] - a[c]));
            w[3] = w[3].max(0.0);
            Waypoint::from_array(w)
        })
        .collect();
    Trajectory::new(waypoints)
}

/// The most an engine's change is scaled up to meet an amount.
pub const MAX_SCALE: f64 = 20.0;

/// The factor on the engine's change (`predicted` − `original`) that meets `target`, or `None`
/// when the change does not move what the target measures (nothing to scale).
pub fn fit(
    target: &Target,
    effect: Effect,
    original: &Trajectory,
    predicted: &Trajectory,
    at: &Place,
) -> Option<f64> {
    let measure =
        |s: f64| target.measure(effect, original, &scale_change(original, predicted, s), at);
    let wanted = target.wanted();
    let at_zero = measure(0.0);
    let at_one = measure(1.0);
    // The engine's change must move the measure toward what is wanted.
    if (at_one - at_zero).abs() < 1e-9 || (at_one - at_zero).signum() != (wanted - at_zero).signum()
    {
        return None;
    }
    // Bisection on the factor: every measure here grows monotonically with it for the small
    // changes engines make (a distance may stop growing once the path passes the object's far
    // side; the bisection then settles on the nearest factor that reaches it).
    let reaches = |s: f64| (measure(s) - wanted) * (at_one - at_zero).signum() >= 0.0;
    if !reaches(MAX_SCALE) {
        return Some(MAX_SCALE);
    }
    let (mut lo, mut hi) = (0.0, MAX_SCALE);
    for _ in 0..40 {
        let mid = 0.5 * (lo + hi);
        if reaches(mid) {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    Some(hi)
}

/// Length units a command may use, in metres.
const LENGTH_UNITS: &[(&str, f64)] = &[
    ("mm", 0.001),
    ("millimetre", 0.001),
    ("millimeter", 0.001),
    ("cm", 0.01),
    ("cms", 0.01),
    ("centimetre", 0.01),
    ("centimeter", 0.01),
    ("m", 1.0),
    ("metre", 1.0),
    ("meter", 1.0),
    ("inch", 0.0254),
    ("inches", 0.0254),
    ("ft", 0.3048),
    ("foot", 0.3048),
    ("feet", 0.3048),
];

/// Speed units, in m/s.
const SPEED_UNITS: &[(&str, f64)] = &[
    ("m/s", 1.0),
    ("mps", 1.0),
    ("cm/s", 0.01),
    ("mm/s", 0.001),
    ("km/h", 1.0 / 3.6),
    ("kph", 1.0 / 3.6),
];

const NUMBER_WORDS: &[(&str, f64)] = &[
    ("one", 1.0),
    ("two", 2.0),
    ("three", 3.0),
    ("four", 4.0),
    ("five", 5.0),
    ("six", 6.0),
    ("seven", 7.0),
    ("eight", 8.0),
    ("nine", 9.0),
    ("ten", 10.0),
    ("twelve", 12.0),
    ("fifteen", 15.0),
    ("twenty", 20.0),
    ("thirty", 30.0),
    ("forty", 40.0),
    ("fifty", 50.0),
];

/// Words that make a length a change rather than a distance to keep: "5 cm closer", "add
/// 10 cm of clearance", "another 5 cm".
const COMPARATIVES: &[&str] = &[
    "closer",
    "nearer",
    "further",
    "farther",
    "more",
    "less",
    "extra",
    "another",
    "additional",
    "add",
    "increase",
    "reduce",
    "decrease",
    "widen",
    "narrow",
    "shrink",
    "cut",
];

/// Verbs and words of keeping a distance: "stay 20 cm from the cup", "keep 10 cm between you
/// and the glass", "within 5 cm of the bottle".
const KEEP_WORDS: &[&str] = &[
    "keep", "stay", "remain", "maintain", "hold", "within", "least", "pass", "leave",
];

/// The command's words for amounts: lowercase, punctuation dropped except what units use
/// ("m/s", "%", decimal points), a number glued to its unit split off ("5cm" → "5", "cm").
fn tokens(text: &str) -> Vec<String> {
    let mut out = Vec::new();
    let lower = text.to_lowercase();
    for raw in lower.split(|c: char| c.is_whitespace() || ",;!?()\"'’".contains(c)) {
        let raw = raw.trim_end_matches(['.', ':']);
        // "-3cm", "+40%": the sign says which way (the reader's part); the size is the amount.
        let raw = raw
            .strip_prefix(['+', '-', '−'])
            .filter(|rest| rest.starts_with(|c: char| c.is_ascii_digit() || c == '.'))
            .unwrap_or(raw);
        if raw.is_empty() {
            continue;
        }
        let digits = raw
            .find(|c: char| !(c.is_ascii_digit() || c == '.'))
            .unwrap_or(raw.len());
        if digits > 0 && digits < raw.len() && raw[..digits].parse::<f64>().is_ok() {
            out.push(raw[..digits].to_string());
            out.push(raw[digits..].trim_start_matches('-').to_string());
        } else {
            out.push(raw.to_string());
        }
    }
    out
}

fn number(t: &[String], i: usize) -> Option<f64> {
    let w = t.get(i)?;
    w.parse::<f64>()
        .ok()
        .filter(|x| x.is_finite() && *x >= 0.0)
        .or_else(|| NUMBER_WORDS.iter().find(|(n, _)| n == w).map(|(_, x)| *x))
}

/// Whether `word` is a number ("5", "two", "twenty").
pub fn is_number_word(word: &str) -> bool {
    number(&[word.to_string()], 0).is_some()
}

/// Whether `word` is a unit of length or speed ("cm", "inches", "mps"): a number before it is
/// an amount ("2 cm"), not text-message shorthand ("2 fast").
pub fn is_unit_word(word: &str) -> bool {
    let one = [word.to_string()];
    unit(LENGTH_UNITS, &one, 0).is_some()
        || unit(SPEED_UNITS, &one, 0).is_some()
        || matches!(
            word,
            "km" | "kmh" | "mph" | "s" | "sec" | "secs" | "seconds" | "%"
        )
}

fn unit(list: &[(&str, f64)], t: &[String], i: usize) -> Option<f64> {
    let w = t.get(i)?;
    // "metres", "feet" is listed; "ms" is no plural of "m".
    let w = w
        .strip_suffix('s')
        .filter(|s| s.len() > 2 && list.iter().any(|(u, _)| u == s))
        .unwrap_or(w);
    list.iter().find(|(u, _)| *u == w).map(|(_, x)| *x)
}

/// The amount a command states, if any: the first number with a unit (a length, a speed, a
/// percentage), or a speed factor ("half speed", "twice as fast", "3x faster").
pub fn parse(text: &str) -> Option<Amount> {
    let t = tokens(text);
    let is = |i: usize, list: &[&str]| t.get(i).is_some_and(|w| list.contains(&w.as_str()));
    for i in 0..t.len() {
        // "speed factor 0.8", "override to 150%", "v x0.5": a factor on the speed.
        if let Some(factor) = named_speed_factor(&t, i) {
            return Some(Amount::SpeedFactor { factor });
        }
        // "a centimetre", "half a metre", "an inch".
        let (value, at) = match number(&t, i) {
            Some(v) => (v, i + 1),
            None if is(i, &["a", "an"]) && unit(LENGTH_UNITS, &t, i + 1).is_some() => {
                let half = i > 0 && is(i - 1, &["half"]);
                (if half { 0.5 } else { 1.0 }, i + 1)
            }
            None => {
                if let Some(f) = speed_factor(&t, i) {
                    return Some(Amount::SpeedFactor { factor: f });
                }
                continue;
            }
        };
        // "metres per second", "cm per second".
        let per_second = is(at + 1, &["per", "a"]) && is(at + 2, &["second", "sec", "s"]);
        if let Some(u) = unit(SPEED_UNITS, &t, at) {
            return Some(Amount::Speed {
                metres_per_second: value * u,
            });
        }
        if let (Some(u), true) = (unit(LENGTH_UNITS, &t, at), per_second) {
            return Some(Amount::Speed {
                metres_per_second: value * u,
            });
        }
        if is(at, &["%", "percent", "pct"]) || (is(at, &["per"]) && is(at + 1, &["cent"])) {
            return Some(Amount::Percent { percent: value });
        }
        if let Some(f) = speed_factor(&t, i) {
            return Some(Amount::SpeedFactor { factor: f });
        }
        let Some(u) = unit(LENGTH_UNITS, &t, at) else {
            continue;
        };
        let metres = value * u;
        // "stay 20 cm from the cup", "keep at least 20 cm away", "pass 5 cm from the glass": a
        // distance to keep; "move 2 cm away from the cup", "5 cm closer", "by 5 cm", "add 10 cm
        // of room": a change.
        let before = &t[..i];
        let keeping = before.iter().any(|w| KEEP_WORDS.contains(&w.as_str()));
        // "min clearance from the cup = 25 cm" too.
        let at_least = before
            .iter()
            .any(|w| matches!(w.as_str(), "least" | "minimum" | "min"))
            || is(at + 1, &["minimum"]);
        let compared =
            is(i.wrapping_sub(1), &["by"]) || t.iter().any(|w| COMPARATIVES.contains(&w.as_str()));
        let from =
            is(at + 1, &["from", "between"]) || (is(at + 1, &["of"]) && is(at + 2, &["the"]));
        if !compared && (keeping || at_least || from) {
            return Some(Amount::Distance { metres, at_least });
        }
        return Some(Amount::Length { metres });
    }
    None
}

/// Words for speed that a factor may follow ("speed factor 0.8", "v x0.5").
const SPEED_NAMES: &[&str] = &["speed", "velocity", "pace", "feed", "rate", "v", "vel"];

/// A factor on the speed as a console states it, from word `i`: "speed factor 0.8", "speed
/// multiplier 1.4", "override to 150%" (an override is a percentage), "v x0.5" after a word
/// for speed.
fn named_speed_factor(t: &[String], i: usize) -> Option<f64> {
    let is = |k: usize, list: &[&str]| t.get(k).is_some_and(|w| list.contains(&w.as_str()));
    let word = t.get(i)?.as_str();
    let after_speed = |back: usize| (1..=back).any(|k| i >= k && is(i - k, SPEED_NAMES));
    let factor = if let Some(n) = word
        .strip_prefix(['x', '×', '*'])
        .and_then(|n| n.parse::<f64>().ok())
    {
        // "v near the cup x1.5": the speed named before it in the command.
        (0..i).any(|k| is(k, SPEED_NAMES)).then_some(n)?
    } else {
        let overridden = word == "override";
        let named = matches!(word, "factor" | "multiplier" | "scale" | "scaling") && after_speed(2);
        if !(overridden || named) {
            return None;
        }
        let mut k = i + 1;
        if is(k, &["down", "up", "back"]) {
            k += 1;
        }
        if is(k, &["of", "to", "=", "at", "by"]) {
            k += 1;
        }
        let n = number(t, k)?;
        let percent = is(k + 1, &["%", "percent"]) || (overridden && n > 5.0);
        if percent { n / 100.0 } else { n }
    };
    (factor.is_finite() && factor > 0.0).then_some(factor)
}

/// The speed factor a command states ("half speed": 0.5, "3x faster": 3) with its words.
pub fn stated_speed_factor(text: &str) -> Option<(f64, String)> {
    let t = tokens(text);
    (0..t.len()).find_map(|i| {
        let (factor, end) = speed_factor_at(&t, i)?;
        Some((factor, t[i..end].join(" ")))
    })
}

/// "half speed", "half the speed", "half as fast", "double speed", "twice as fast", "three
/// times faster", "2x slower", "3x the speed": the factor on the speed, from word `i`.
fn speed_factor(t: &[String], i: usize) -> Option<f64> {
    speed_factor_at(t, i).map(|(f, _)| f)
}

/// `speed_factor`, with the end of its words.
fn speed_factor_at(t: &[String], i: usize) -> Option<(f64, usize)> {
    let is = |k: usize, list: &[&str]| t.get(k).is_some_and(|w| list.contains(&w.as_str()));
    let w = t.get(i)?;
    let (factor, next) = match w.as_str() {
        "half" => (0.5, i + 1),
        "double" | "twice" => (2.0, i + 1),
        "triple" | "thrice" => (3.0, i + 1),
        _ => {
            let n = w
                .strip_suffix('x')
                .and_then(|n| n.parse::<f64>().ok())
                .map(|n| (n, i + 1))
                .or_else(|| {
                    let n = number(t, i)?;
                    (is(i + 1, &["times", "x", "×"])).then_some((n, i + 2))
                })?;
            n
        }
    };
    if !(factor.is_finite() && factor > 0.0) {
        return None;
    }
    let quantity = ["speed", "pace", "velocity", "tempo", "rate"];
    let fast = ["fast", "quick", "quickly", "rapid", "rapidly"];
    let slow = ["slow", "slowly"];
    let k = if is(
        next,
        &[
            "the", "your", "its", "our", "my", "current", "normal", "usual",
        ],
    ) {
        next + 1
    } else {
        next
    };
    if is(k, &quantity) {
        return Some((factor, k + 1));
    }
    if is(next, &["as"]) && is(next + 1, &fast) {
        return Some((factor, next + 2));
    }
    if is(next, &["as"]) && is(next + 1, &slow) {
        return Some((1.0 / factor, next + 2));
    }
    if is(next, &["faster", "quicker", "speedier"]) && factor > 1.0 {
        return Some((factor, next + 1));
    }
    if is(next, &["slower"]) && factor > 1.0 {
        return Some((1.0 / factor, next + 1));
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::trajectory::distance3;

    fn close(a: f64, b: f64) -> bool {
        (a - b).abs() < 1e-9
    }

    #[test]
    fn amounts_are_read_with_their_units() {
        let length = |t: &str| match parse(t) {
            Some(Amount::Length { metres }) => metres,
            other => panic!("{t}: {other:?}"),
        };
        assert!(close(length("move 5 cm to the left"), 0.05));
        assert!(close(length("shift the path 5cm left"), 0.05));
        assert!(close(length("raise it by 0.1 m"), 0.1));
        assert!(close(length("go 20 mm closer to the cup"), 0.02));
        assert!(close(
            length("add 10 cm of clearance around the glass"),
            0.1
        ));
        assert!(close(length("lower the path by two inches"), 0.0508));
        assert!(close(length("half a metre to the right"), 0.5));
        assert!(close(
            length("move 5 centimetres further from the laptop"),
            0.05
        ));
        assert!(close(length("move 2 cm away from the cup"), 0.02));
        assert!(close(length("stay another 3 cm away from the glass"), 0.03));
        let distance = |t: &str| match parse(t) {
            Some(Amount::Distance { metres, at_least }) => (metres, at_least),
            other => panic!("{t}: {other:?}"),
        };
        let (m, least) = distance("stay 20 cm from the cup");
        assert!(close(m, 0.2) && !least);
        let (m, least) = distance("keep at least 15 cm away from the glass");
        assert!(close(m, 0.15) && least);
        let (m, _) = distance("keep 10 cm between you and the bottle");
        assert!(close(m, 0.1));
        let (m, _) = distance("pass 5 cm from the glass");
        assert!(close(m, 0.05));
        assert_eq!(
            parse("cut the speed by 20%"),
            Some(Amount::Percent { percent: 20.0 })
        );
        assert_eq!(
            parse("go 30 percent faster"),
            Some(Amount::Percent { percent: 30.0 })
        );
        assert_eq!(
            parse("run it at half speed"),
            Some(Amount::SpeedFactor { factor: 0.5 })
        );
        assert_eq!(
            parse("twice as fast please"),
            Some(Amount::SpeedFactor { factor: 2.0 })
        );
        assert_eq!(
            parse("3x faster"),
            Some(Amount::SpeedFactor { factor: 3.0 })
        );
        assert_eq!(
            parse("go three times slower near the cup"),
            Some(Amount::SpeedFactor { factor: 1.0 / 3.0 })
        );
        assert_eq!(
            parse("slow to 0.05 m/s near the glass"),
            Some(Amount::Speed {
                metres_per_second: 0.05
            })
        );
        assert_eq!(
            parse("10 cm per second"),
            Some(Amount::Speed {
                metres_per_second: 0.1
            })
        );
        // Console shorthand: signed amounts, factors and overrides, a least distance.
        assert!(close(length("gap to the cup -3cm"), 0.03));
        assert!(close(length("x -= 10 cm"), 0.1));
        assert_eq!(
            parse("v -40% around the cup"),
            Some(Amount::Percent { percent: 40.0 })
        );
        assert_eq!(
            parse("speed factor 0.8"),
            Some(Amount::SpeedFactor { factor: 0.8 })
        );
        assert_eq!(
            parse("set the speed override to 150%"),
            Some(Amount::SpeedFactor { factor: 1.5 })
        );
        assert_eq!(
            parse("v near the cup x0.5"),
            Some(Amount::SpeedFactor { factor: 0.5 })
        );
        let (m, least) = distance("min clearance from the cup = 25 cm");
        assert!(close(m, 0.25) && least);
        // No number, no unit, or a number that is no amount.
        assert_eq!(parse("stay further from the cup"), None);
        assert_eq!(parse("go a bit slower"), None);
        assert_eq!(parse("move left half way"), None);
        assert_eq!(parse("move to waypoint 5"), None);
        assert_eq!(parse("the half of the path near the cup"), None);
    }

    #[test]
    fn amounts_set_targets_that_fit_the_change() {
        let cm5 = Amount::Length { metres: 0.05 };
        assert_eq!(
            target(cm5, Effect::Left),
            Some(Target::Shift { metres: 0.05 })
        );
        assert_eq!(
            target(cm5, Effect::Closer),
            Some(Target::DistanceChange { metres: -0.05 })
        );
        assert_eq!(target(cm5, Effect::Slower), None);
        let pct = Amount::Percent { percent: 20.0 };
        assert_eq!(
            target(pct, Effect::SlowerNear),
            Some(Target::SpeedRatio { ratio: 0.8 })
        );
        assert_eq!(
            target(pct, Effect::Faster),
            Some(Target::SpeedRatio { ratio: 1.2 })
        );
        // "half speed" read as faster is a contradiction, not a target.
        assert_eq!(
            target(Amount::SpeedFactor { factor: 0.5 }, Effect::Faster),
            None
        );
    }

    #[test]
    fn a_change_is_scaled_until_it_meets_the_target() {
        let original = Trajectory::new(
            (0..20)
                .map(|i| Waypoint::new([i as f64 * 0.05, 0.0, 0.2], 0.1))
                .collect(),
        );
        // An engine's change: a bump toward −x… and +y, 1 cm at most, slower in the middle.
        let predicted = Trajectory::new(
            original
                .waypoints
                .iter()
                .enumerate()
                .map(|(i, w)| {
                    let bump = (std::f64::consts::PI * i as f64 / 19.0).sin();
                    Waypoint::new(
                        [w.position[0], w.position[1] + 0.01 * bump, w.position[2]],
                        w.speed * (1.0 - 0.1 * bump),
                    )
                })
                .collect(),
        );
        let object = [0.5, 0.3, 0.2];
        let surface = |p: [f64; 3]| distance3(p, object) - 0.05;
        let at = Place {
            object: Some(object),
            surface: &surface,
        };
        for target in [
            Target::Shift { metres: 0.04 },
            Target::DistanceChange { metres: -0.03 },
            Target::DistanceTo { metres: 0.2 },
            Target::SpeedRatio { ratio: 0.5 },
            Target::SpeedTo {
                metres_per_second: 0.07,
            },
        ] {
            let effect = match target {
                Target::Shift { .. } => Effect::Front,
                Target::SpeedRatio { .. } | Target::SpeedTo { .. } => Effect::SlowerNear,
                _ => Effect::Closer,
            };
            let s = fit(&target, effect, &original, &predicted, &at).expect("a factor");
            let scaled = scale_change(&original, &predicted, s);
            let achieved = target.measure(effect, &original, &scaled, &at);
            assert!(
                (achieved - target.wanted()).abs() < 1e-6,
                "{target:?}: {achieved} after × {s}"
            );
            assert!(target.met(achieved));
        }
        // A change that moves the other way is not turned around.
        assert_eq!(
            fit(
                &Target::Shift { metres: 0.04 },
                Effect::Back,
                &original,
                &predicted,
                &at
            ),
            None
        );
        // "at least 20 cm" on a path already further is met as it is.
        assert!(
            already_met(
                &Target::DistanceTo { metres: 0.05 },
                Effect::Further,
                &original,
                &at
            )
            .is_some()
        );
    }
}
