//! Output a robot can run: the change blends in from the fixed ends instead of jumping at
//! waypoint 1, waypoints stay evenly spaced, speeds stay above a floor (no stall before the
//! goal) and inside the acceleration and jerk limits, and a per-waypoint report says what the
//! result asks of the robot and which limit is active. All in scene units.
//!
//! Timing follows [`Trajectory::timestamps`]: each segment is travelled at constant
//! acceleration between its end speeds, so it takes `2 d / (v_i + v_{i+1})` and accelerates at
//! `(v_{i+1}² − v_i²) / 2d`.

use serde::{Deserialize, Serialize};

use crate::trajectory::{TIMING_MIN_SPEED, Trajectory, Waypoint, distance3, segment_duration};

/// Which ends of the trajectory stay where they are.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Fixed {
    #[serde(default = "yes")]
    pub start: bool,
    #[serde(default)]
    pub goal: bool,
}

fn yes() -> bool {
    true
}

impl Default for Fixed {
    fn default() -> Self {
        Self {
            start: true,
            goal: false,
        }
    }
}

/// The commands the smoothness bounds are measured on (`tests/execution.rs`, `latte bench`): one
/// of every change type; `{obj}` stands for an object of the scene.
pub const COMMANDS_OF_EVERY_CHANGE: [&str; 12] = [
    "stay further away from the {obj}",
    "get closer to the {obj}",
    "go much slower near the {obj}",
    "go faster near the {obj}",
    "walk a lot slower",
    "go faster",
    "go to the left",
    "go to the right",
    "stay more to the front",
    "go back",
    "go higher",
    "go lower",
];

/// The share of the path length over which a change blends in from a fixed end.
pub const BLEND_FRACTION: f64 = 0.15;
/// Width (in waypoints) of the Gaussian that first smooths the change along the path.
pub const SMOOTHING_SIGMA: f64 = 1.5;

/// `predicted` reshaped so a robot can follow it: its change from `original` (position and
/// speed) is smoothed along the path and weighted by ramps that rise from 0 at each fixed end
/// over a share of the length (at least [`BLEND_FRACTION`]), and the result is resampled evenly
/// in arc length. Both trajectories have the same number of waypoints; `original` is evenly
/// spaced.
pub fn hand_over(original: &Trajectory, predicted: &Trajectory, fixed: Fixed) -> Trajectory {
    let n = original.len();
    if n < 3 || predicted.len() != n || original == predicted {
        return predicted.clone();
    }
    // Smooth just enough: the least smoothing, then the shortest ramp, whose result turns no
    // more sharply than the original does (with a margin), so a change keeps as much of its
    // detail as it can. A large change next to a fixed end (a shift of the whole path, a jump
    // at the first free waypoint) needs a longer ramp as well as a wider smoothing; when no
    // pair meets the bound, the one that turns least is taken.
    let bound = smoothing_bound(original);
    let mut best: Option<(f64, Trajectory)> = None;
    for ramp in RAMP_FRACTIONS {
        for sigma in SMOOTHING_SIGMAS {
            let out = blend(original, predicted, fixed, sigma, ramp);
            let turn = sharpest_turn_deg(&out);
            if turn <= bound {
                return out;
            }
            if best.as_ref().is_none_or(|(t, _)| turn < *t) {
                best = Some((turn, out));
            }
        }
    }
    best.map_or_else(|| predicted.clone(), |(_, t)| t)
}

/// The sharpest turn smoothing aims under: [`TURN_FACTOR`] × the original's plus
/// [`TURN_MARGIN_DEG`].
pub fn smoothing_bound(original: &Trajectory) -> f64 {
    TURN_FACTOR * sharpest_turn_deg(original) + TURN_MARGIN_DEG
}

/// Smoothing widths tried in turn (waypoints).
const SMOOTHING_SIGMAS: [f64; 6] = [SMOOTHING_SIGMA, 2.5, 4.0, 6.0, 9.0, 14.0];
/// Ramp lengths from a fixed end tried in turn (shares of the path length).
const RAMP_FRACTIONS: [f64; 3] = [BLEND_FRACTION, 0.25, 0.4];
/// A reshaped path may turn at most this factor of the original's sharpest turn…
pub const TURN_FACTOR: f64 = 1.5;
/// …plus this many degrees (the smoothing aims below the acceptance bound of 10°, leaving room
/// for post-processing).
const TURN_MARGIN_DEG: f64 = 5.0;

fn blend(
    original: &Trajectory,
    predicted: &Trajectory,
    fixed: Fixed,
    sigma: f64,
    ramp_share: f64,
) -> Trajectory {
    let n = original.len();
    let delta: Vec<[f64; 4]> = original
        .waypoints
        .iter()
        .zip(&predicted.waypoints)
        .map(|(o, p)| {
            let (o, p) = (o.to_array(), p.to_array());
            std::array::from_fn(|c| p[c] - o[c])
        })
        .collect();
    let smoothed = gaussian_smooth(&delta, sigma);
    let s = original.arc_lengths();
    let total = s[n - 1].max(1e-12);
    let ramp = |d: f64| smoothstep((d / (ramp_share * total)).clamp(0.0, 1.0));
    let blended: Vec<Waypoint> = (0..n)
        .map(|i| {
            let mut w = 1.0;
            if fixed.start {
                w *= ramp(s[i]);
            }
            if fixed.goal {
                w *= ramp(total - s[i]);
            }
            let o = original.waypoints[i].to_array();
            Waypoint::from_array(std::array::from_fn(|c| o[c] + w * smoothed[i][c]))
        })
        .collect();
    let mut out = Trajectory::new(blended).resample(n);
    // Resampling interpolates; the fixed ends are the original's exactly.
    if fixed.start {
        out.waypoints[0] = original.waypoints[0];
    }
    if fixed.goal {
        out.waypoints[n - 1] = original.waypoints[n - 1];
    }
    out
}

fn smoothstep(t: f64) -> f64 {
    t * t * (3.0 - 2.0 * t)
}

/// Each row replaced by a Gaussian-weighted mean of its neighbours (renormalised at the ends).
fn gaussian_smooth(rows: &[[f64; 4]], sigma: f64) -> Vec<[f64; 4]> {
    let reach = (3.0 * sigma).ceil() as isize;
    let n = rows.len() as isize;
    (0..n)
        .map(|i| {
            let mut sum = [0.0; 4];
            let mut weight = 0.0;
            for j in (i - reach).max(0)..=(i + reach).min(n - 1) {
                let k = (-((j - i) as f64).powi(2) / (2.0 * sigma * sigma)).exp();
                weight += k;
                for c in 0..4 {
                    sum[c] += k * rows[j as usize][c];
                }
            }
            sum.map(|v| v / weight)
        })
        .collect()
}

/// The sharpest change of direction between consecutive segments, in degrees.
pub fn sharpest_turn_deg(t: &Trajectory) -> f64 {
    t.waypoints
        .windows(3)
        .filter_map(|w| {
            let (a, b, c) = (w[0].position, w[1].position, w[2].position);
            let u: [f64; 3] = std::array::from_fn(|k| b[k] - a[k]);
            let v: [f64; 3] = std::array::from_fn(|k| c[k] - b[k]);
            let (lu, lv) = (crate::trajectory::norm3(u), crate::trajectory::norm3(v));
            (lu > 1e-9 && lv > 1e-9).then(|| {
                let cos = (u[0] * v[0] + u[1] * v[1] + u[2] * v[2]) / (lu * lv);
                cos.clamp(-1.0, 1.0).acos().to_degrees()
            })
        })
        .fold(0.0, f64::max)
}

/// Longest over shortest segment (1 for evenly spaced waypoints; segments of zero length are
/// counted as 1e-9).
pub fn segment_ratio(t: &Trajectory) -> f64 {
    let lengths: Vec<f64> = t
        .waypoints
        .windows(2)
        .map(|w| distance3(w[0].position, w[1].position))
        .collect();
    let longest = lengths.iter().copied().fold(0.0, f64::max);
    let shortest = lengths.iter().copied().fold(f64::INFINITY, f64::min);
    if lengths.is_empty() || longest == 0.0 {
        return 1.0;
    }
    longest / shortest.max(1e-9)
}

/// What the robot can do, from the scene (see the README's scene format).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Limits {
    /// No waypoint between the start and the goal goes slower (unless the original did).
    pub speed_floor: f64,
    pub max_speed: f64,
    pub max_acceleration: Option<f64>,
    pub max_jerk: Option<f64>,
}

/// Per-segment timing: durations and accelerations.
fn segment_timing(wps: &[Waypoint]) -> (Vec<f64>, Vec<f64>) {
    wps.windows(2)
        .map(|w| {
            let d = distance3(w[0].position, w[1].position);
            if d <= 1e-12 {
                return (0.0, 0.0);
            }
            let (v0, v1) = (w[0].speed, w[1].speed);
            let dt = segment_duration(&w[0], &w[1], TIMING_MIN_SPEED);
            (dt, (v1 * v1 - v0 * v0) / (2.0 * d))
        })
        .unzip()
}

/// Jerk at each interior waypoint: the change of acceleration between its two segments over
/// the mean of their durations.
fn jerks(wps: &[Waypoint]) -> Vec<f64> {
    let (dt, acc) = segment_timing(wps);
    (1..acc.len())
        .map(|j| {
            let span = 0.5 * (dt[j - 1] + dt[j]);
            if span > 0.0 {
                (acc[j] - acc[j - 1]) / span
            } else {
                0.0
            }
        })
        .collect()
}

/// Speeds a robot can run: the floor between start and goal (never above the original's own
/// speed there), then acceleration limited forward and backward along the path, then the
/// interior slowed together until the jerk is within its limit. Waypoint 0 keeps its speed, and
/// so does the goal. Returns the re-timed trajectory and what was held back.
pub fn retime(t: &Trajectory, original: &Trajectory, limits: &Limits) -> (Trajectory, Vec<String>) {
    let mut wps = t.waypoints.clone();
    let n = wps.len();
    let mut warnings = Vec::new();
    if n < 3 {
        return (t.clone(), warnings);
    }
    let mut floored = 0;
    for i in 1..n - 1 {
        let floor = limits.speed_floor.min(original.waypoints[i].speed);
        if wps[i].speed < floor {
            wps[i].speed = floor;
            floored += 1;
        }
    }
    if floored > 0 {
        warnings.push(format!(
            "the speed floor of {:.3} m/s held {floored} waypoint(s) back (a robot must not stall before its goal)",
            limits.speed_floor
        ));
    }
    if let Some(a) = limits.max_acceleration {
        let before = wps.clone();
        limit_acceleration(&mut wps, a);
        let lowered = wps
            .iter()
            .zip(&before)
            .filter(|(w, b)| w.speed < b.speed - 1e-12)
            .count();
        if lowered > 0 {
            warnings.push(format!(
                "{lowered} waypoint(s) slowed to keep the acceleration within {a} m/s²"
            ));
        }
    }
    if let Some(j) = limits.max_jerk {
        let mut scaled = false;
        for _ in 0..40 {
            let worst = jerks(&wps).iter().fold(0.0f64, |m, v| m.max(v.abs()));
            if worst <= j {
                break;
            }
            // Slowing by k scales the jerk by about k³.
            let k = (j / worst).cbrt().clamp(0.5, 0.99);
            for (w, o) in wps[1..n - 1].iter_mut().zip(&original.waypoints[1..n - 1]) {
                w.speed = (w.speed * k).max(limits.speed_floor.min(o.speed));
            }
            if let Some(a) = limits.max_acceleration {
                limit_acceleration(&mut wps, a);
            }
            scaled = true;
        }
        let worst = jerks(&wps).iter().fold(0.0f64, |m, v| m.max(v.abs()));
        if scaled {
            warnings.push(format!(
                "the path was slowed to keep the jerk within {j} m/s³ (now {worst:.3})"
            ));
        }
    }
    (Trajectory::new(wps), warnings)
}

/// `v_{i+1}² ≤ v_i² + 2 a d` forward and `v_i² ≤ v_{i+1}² + 2 a d` backward: the fastest
/// profile under the original one whose acceleration stays within `a`.
fn limit_acceleration(wps: &mut [Waypoint], a: f64) {
    let n = wps.len();
    for i in 0..n - 1 {
        let d = distance3(wps[i].position, wps[i + 1].position);
        let cap = (wps[i].speed.powi(2) + 2.0 * a * d).sqrt();
        if i + 1 < n - 1 && wps[i + 1].speed > cap {
            wps[i + 1].speed = cap;
        }
    }
    for i in (1..n - 1).rev() {
        let d = distance3(wps[i].position, wps[i + 1].position);
        let cap = (wps[i + 1].speed.powi(2) + 2.0 * a * d).sqrt();
        if wps[i].speed > cap {
            wps[i].speed = cap;
        }
    }
}

/// What one waypoint asks of the robot.
#[derive(Clone, Debug, Serialize, PartialEq)]
pub struct WaypointFeasibility {
    /// Seconds from the start.
    pub time: f64,
    pub speed: f64,
    /// Of the segment that starts here (the last waypoint repeats the last segment's).
    pub acceleration: f64,
    /// Distance to the nearest object's surface (none without objects).
    pub clearance: Option<f64>,
    /// The limit this waypoint is at, if any.
    pub limit: Option<&'static str>,
}

/// Per-waypoint time, speed, acceleration, clearance and active limit. `clearance_at` gives the
/// distance to the nearest object's surface.
pub fn feasibility(
    t: &Trajectory,
    limits: &Limits,
    clearance_at: impl Fn([f64; 3]) -> Option<f64>,
    min_clearance: f64,
) -> Vec<WaypointFeasibility> {
    let times = t.timestamps(TIMING_MIN_SPEED);
    let (_, acc) = segment_timing(&t.waypoints);
    let n = t.len();
    (0..n)
        .map(|i| {
            let w = t.waypoints[i];
            let acceleration = acc
                .get(i.min(acc.len().saturating_sub(1)))
                .copied()
                .unwrap_or(0.0);
            let clearance = clearance_at(w.position);
            let near = |v: f64, limit: f64| (v - limit).abs() <= 1e-6 * limit.max(1e-3);
            let limit = if near(w.speed, limits.max_speed) {
                Some("max speed")
            } else if i > 0 && i + 1 < n && near(w.speed, limits.speed_floor) {
                Some("speed floor")
            } else if limits
                .max_acceleration
                .is_some_and(|a| acceleration.abs() >= a * (1.0 - 1e-6))
            {
                Some("max acceleration")
            } else if clearance.is_some_and(|c| c <= min_clearance + 1e-3) {
                Some("clearance")
            } else {
                None
            };
            WaypointFeasibility {
                time: times[i],
                speed: w.speed,
                acceleration,
                clearance,
                limit,
            }
        })
        .collect()
}

/// The largest |acceleration| and |jerk| along `t`.
pub fn peak_acceleration_and_jerk(t: &Trajectory) -> (f64, f64) {
    let (_, acc) = segment_timing(&t.waypoints);
    let a = acc.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    let j = jerks(&t.waypoints)
        .iter()
        .fold(0.0f64, |m, v| m.max(v.abs()));
    (a, j)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn line(n: usize, speed: f64) -> Trajectory {
        Trajectory::from_rows((0..n).map(|i| [i as f64 * 0.1, 0.0, 0.2, speed]))
    }

    #[test]
    fn a_jump_at_waypoint_one_is_blended_in() {
        let original = line(40, 0.2);
        let mut predicted = original.clone();
        for w in &mut predicted.waypoints[1..] {
            w.position[1] += 0.3; // the whole path jumps sideways after the start
        }
        assert!(sharpest_turn_deg(&predicted) > 60.0);
        let out = hand_over(&original, &predicted, Fixed::default());
        assert_eq!(out.waypoints[0], original.waypoints[0]);
        assert!(
            sharpest_turn_deg(&out) < 25.0,
            "{}",
            sharpest_turn_deg(&out)
        );
        assert!(segment_ratio(&out) < 1.2, "{}", segment_ratio(&out));
        // The change is all there past the blend.
        assert!((out.waypoints[30].position[1] - 0.3).abs() < 0.02);
        let both = hand_over(
            &original,
            &predicted,
            Fixed {
                start: true,
                goal: true,
            },
        );
        assert_eq!(both.waypoints[39], original.waypoints[39]);
    }

    #[test]
    fn an_unchanged_prediction_stays_exactly_the_same() {
        let original = line(40, 0.2);
        assert_eq!(hand_over(&original, &original, Fixed::default()), original);
    }

    #[test]
    fn slow_commands_stop_at_the_floor_not_at_zero() {
        let original = line(40, 0.2);
        let mut slow = original.clone();
        for w in &mut slow.waypoints[1..] {
            w.speed = 0.0;
        }
        let limits = Limits {
            speed_floor: 0.02,
            max_speed: 1.0,
            max_acceleration: None,
            max_jerk: None,
        };
        let (out, warnings) = retime(&slow, &original, &limits);
        assert!(out.waypoints[1..39].iter().all(|w| w.speed >= 0.02));
        assert_eq!(out.waypoints[39].speed, 0.0, "the goal keeps its speed");
        assert!(warnings.iter().any(|w| w.contains("speed floor")));
    }

    #[test]
    fn acceleration_and_jerk_limits_hold_after_retiming() {
        let original = line(40, 0.2);
        let mut fast = original.clone();
        for (i, w) in fast.waypoints.iter_mut().enumerate() {
            w.speed = if (10..20).contains(&i) { 1.0 } else { 0.2 };
        }
        let limits = Limits {
            speed_floor: 0.02,
            max_speed: 1.0,
            max_acceleration: Some(0.5),
            max_jerk: Some(2.0),
        };
        let (a0, _) = peak_acceleration_and_jerk(&fast);
        assert!(a0 > 0.5);
        let (out, warnings) = retime(&fast, &original, &limits);
        let (a, j) = peak_acceleration_and_jerk(&out);
        assert!(a <= 0.5 + 1e-9, "acceleration {a}");
        assert!(j <= 2.0 + 1e-9, "jerk {j}");
        assert!(!warnings.is_empty());
        assert!(
            out.waypoints
                .iter()
                .skip(1)
                .take(38)
                .all(|w| w.speed >= 0.02 - 1e-12)
        );
    }

    #[test]
    fn feasibility_names_the_active_limit() {
        let t = line(5, 0.5);
        let limits = Limits {
            speed_floor: 0.05,
            max_speed: 0.5,
            max_acceleration: None,
            max_jerk: None,
        };
        let report = feasibility(&t, &limits, |_| Some(0.3), 0.02);
        assert_eq!(report.len(), 5);
        assert!(report.iter().all(|r| r.limit == Some("max speed")));
        assert!((report[4].time - 0.8).abs() < 1e-9);
    }
}
