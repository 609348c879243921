//! The admissible region K and the paper's post-processing: every waypoint steps from the
//! original toward the prediction, ξ = ξ_o + α(ξ_mod − ξ_o), with the largest α ∈ [0, 1] for
//! which its path of travel stays in K, and straight segments between consecutive waypoints
//! never cross an (inflated) obstacle. All in scene units.
//!
//! K = workspace box ∩ platform limits (reach sphere, minimum altitude or the ground plane)
//! ∩ outside every object's shape grown by the scene's clearance, with speed in the limits.
//!
//! A path taught by hand often starts outside K (it brushes an object closer than the
//! clearance). Its waypoints there move only where the edit takes them no deeper into what they
//! break and into nothing they keep, and its segments likewise: the edit never makes the path
//! less safe, and the rest of the path is not held back on their account.

use parry3d::math::{Pose, Vector};
use parry3d::query::{Ray, intersection_test};
use parry3d::shape::SharedShape;
use serde::Serialize;

use crate::scene::{Platform, Scene, Shape, SpeedLimits, Workspace};
use crate::trajectory::{Trajectory, Waypoint};

/// How far inside the boundary a clipped waypoint is placed (metres), so it stays admissible
/// despite the f32 precision of the shape queries.
const BOUNDARY_MARGIN: f64 = 1e-4;

struct Obstacle {
    name: String,
    /// Bounding sphere of the inflated shape: queries far outside it are skipped.
    center: [f64; 3],
    reach: f64,
    pose: Pose,
    /// The object's own shape: how deep inside its clearance a point lies.
    shape: SharedShape,
    /// The object's shape grown by the clearance (a rounded shape: exact Minkowski sum).
    inflated: SharedShape,
}

/// One part of K.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Part {
    Workspace,
    /// The platform's limit: the arm's reach, the drone's minimum altitude, the ground plane.
    Platform,
    /// Outside object `i`'s shape grown by the clearance.
    Clearance(usize),
}

/// The parts of K an original waypoint breaks, each with how deep it lies in it: where it may
/// move.
type Breach = Vec<(Part, f64)>;

/// How much deeper than its original a point may lie (metres): f32 shape queries.
const DEPTH_TOLERANCE: f64 = 1e-5;

/// Points sampled along a travel or a segment that starts outside K.
const DEPTH_SAMPLES: usize = 32;

/// The admissible region of one scene.
pub struct Admissible {
    /// Where the f32 shape queries are centred (scene units).
    origin: [f64; 3],
    /// The scene's clearance (metres).
    clearance: f64,
    workspace: Workspace,
    platform: Platform,
    speed: SpeedLimits,
    obstacles: Vec<Obstacle>,
}

/// Distance from `p` to the segment a–b.
fn segment_distance(p: [f64; 3], a: [f64; 3], b: [f64; 3]) -> f64 {
    let d: [f64; 3] = std::array::from_fn(|c| b[c] - a[c]);
    let len2 = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
    let t = if len2 > 0.0 {
        (((p[0] - a[0]) * d[0] + (p[1] - a[1]) * d[1] + (p[2] - a[2]) * d[2]) / len2)
            .clamp(0.0, 1.0)
    } else {
        0.0
    };
    crate::trajectory::distance3(p, std::array::from_fn(|c| a[c] + t * d[c]))
}

fn v3(p: [f64; 3]) -> Vector {
    Vector::new(p[0] as f32, p[1] as f32, p[2] as f32)
}

/// `p` relative to `origin`, in f32 (the difference is taken in f64).
fn local(origin: [f64; 3], p: [f64; 3]) -> Vector {
    v3(std::array::from_fn(|c| p[c] - origin[c]))
}

/// The scene's centre: shape queries run in f32 relative to it, so a scene far from the
/// origin keeps the precision of one near it.
fn scene_origin(scene: &Scene) -> [f64; 3] {
    scene.workspace.center()
}

/// How much a waypoint's step α may differ from its neighbour's.
const ALPHA_SLOPE: f64 = 0.1;

/// Caps every value by each neighbour's plus `slope`, so the sequence changes by at most
/// `slope` per step and is nowhere above the input.
fn lipschitz_envelope(values: &mut [f64], slope: f64) {
    for i in 1..values.len() {
        values[i] = values[i].min(values[i - 1] + slope);
    }
    for i in (0..values.len().saturating_sub(1)).rev() {
        values[i] = values[i].min(values[i + 1] + slope);
    }
}

/// Stretches of consecutive indices in 0..n with the same `Some` label, as (first, last,
/// label): one warning for a stretch of the path, not one per waypoint.
fn runs(n: usize, label: impl Fn(usize) -> Option<String>) -> Vec<(usize, usize, String)> {
    let mut out: Vec<(usize, usize, String)> = Vec::new();
    for i in 0..n {
        let Some(l) = label(i) else { continue };
        match out.last_mut() {
            Some((_, end, last)) if *end + 1 == i && *last == l => *end = i,
            _ => out.push((i, i, l)),
        }
    }
    out
}

/// Result of post-processing.
#[derive(Clone, Debug, Serialize)]
pub struct Adjusted {
    pub trajectory: Trajectory,
    /// The step taken by each waypoint (1 = the prediction as is).
    pub alphas: Vec<f64>,
    /// Waypoints that did not reach the prediction.
    pub adjusted: Vec<usize>,
    pub warnings: Vec<String>,
}

impl Admissible {
    pub fn from_scene(scene: &Scene) -> Self {
        let c = scene.clearance.max(0.0) as f32;
        let origin = scene_origin(scene);
        let obstacles = scene
            .objects
            .iter()
            .map(|o| {
                let (shape, inflated, rotation) = match o.shape {
                    Shape::Sphere { radius } => (
                        SharedShape::ball(radius as f32),
                        SharedShape::ball(radius as f32 + c),
                        Vector::ZERO,
                    ),
                    Shape::Box { half_extents: h } => (
                        SharedShape::cuboid(h[0] as f32, h[1] as f32, h[2] as f32),
                        SharedShape::round_cuboid(h[0] as f32, h[1] as f32, h[2] as f32, c),
                        Vector::ZERO,
                    ),
                    // parry's cylinders stand along y; scene cylinders stand along z.
                    Shape::Cylinder {
                        radius,
                        half_height,
                    } => (
                        SharedShape::cylinder(half_height as f32, radius as f32),
                        SharedShape::round_cylinder(half_height as f32, radius as f32, c),
                        Vector::new(std::f32::consts::FRAC_PI_2, 0.0, 0.0),
                    ),
                };
                Obstacle {
                    name: o.name.clone(),
                    center: o.position,
                    reach: o.shape.bounding_radius() + scene.clearance.max(0.0) + 1e-3,
                    pose: Pose::new(local(origin, o.position), rotation),
                    shape,
                    inflated,
                }
            })
            .collect();
        Self {
            origin,
            clearance: scene.clearance.max(0.0),
            workspace: scene.workspace,
            platform: scene.platform,
            speed: scene.speed_limits,
            obstacles,
        }
    }

    /// Distance from `p` to the nearest object's surface (not grown by the clearance); `None`
    /// without objects.
    pub fn clearance(&self, p: [f64; 3]) -> Option<f64> {
        (0..self.obstacles.len())
            .map(|i| self.surface_distance(i, p))
            .reduce(f64::min)
    }

    /// Distance from `p` to the surface of the scene's object `object` (its index in the
    /// scene); infinite for an index the scene does not have.
    pub fn surface_distance(&self, object: usize, p: [f64; 3]) -> f64 {
        self.obstacles.get(object).map_or(f64::INFINITY, |o| {
            o.inflated
                .distance_to_point(&o.pose, local(self.origin, p), true) as f64
                + self.clearance
        })
    }

    /// Whether `p` lies within the clearance of the scene's object `object`.
    pub fn within_clearance(&self, object: usize, p: [f64; 3]) -> bool {
        self.broken(p).contains(&Part::Clearance(object))
    }

    /// Why a position is outside K (empty when admissible).
    pub fn position_violations(&self, p: [f64; 3]) -> Vec<String> {
        self.broken(p)
            .into_iter()
            .map(|part| self.why(part))
            .collect()
    }

    /// The parts of K that `p` lies outside.
    fn broken(&self, p: [f64; 3]) -> Vec<Part> {
        let mut out = Vec::new();
        if !self.workspace.contains(p) {
            out.push(Part::Workspace);
        }
        let platform_ok = match self.platform {
            Platform::Manipulator { base, reach } => {
                crate::trajectory::distance3(p, base) <= reach + 1e-9
            }
            Platform::Drone { min_altitude } => p[2] >= min_altitude - 1e-9,
            Platform::Ground { height } => (p[2] - height).abs() <= 1e-6,
        };
        if !platform_ok {
            out.push(Part::Platform);
        }
        for (i, o) in self.obstacles.iter().enumerate() {
            if crate::trajectory::distance3(p, o.center) <= o.reach
                && o.inflated.contains_point(&o.pose, local(self.origin, p))
            {
                out.push(Part::Clearance(i));
            }
        }
        out
    }

    fn why(&self, part: Part) -> String {
        match (part, self.platform) {
            (Part::Workspace, _) => "outside the workspace".to_string(),
            (Part::Platform, Platform::Manipulator { reach, .. }) => {
                format!("beyond the arm's reach of {reach} m")
            }
            (Part::Platform, Platform::Drone { min_altitude }) => {
                format!("below the minimum altitude of {min_altitude} m")
            }
            (Part::Platform, Platform::Ground { height }) => {
                format!("off the ground plane z = {height}")
            }
            (Part::Clearance(i), _) => {
                format!("within the clearance of the {}", self.obstacles[i].name)
            }
        }
    }

    /// How far inside `part`'s complement `p` lies (metres; 0 where `part` holds).
    fn depth(&self, part: Part, p: [f64; 3]) -> f64 {
        match part {
            Part::Workspace => {
                let w = &self.workspace;
                (0..3)
                    .map(|c| (w.min[c] - p[c]).max(p[c] - w.max[c]).max(0.0).powi(2))
                    .sum::<f64>()
                    .sqrt()
            }
            Part::Platform => match self.platform {
                Platform::Manipulator { base, reach } => {
                    (crate::trajectory::distance3(p, base) - reach).max(0.0)
                }
                Platform::Drone { min_altitude } => (min_altitude - p[2]).max(0.0),
                Platform::Ground { height } => (p[2] - height).abs(),
            },
            Part::Clearance(i) => {
                // Signed: negative inside the shape itself.
                let o = &self.obstacles[i];
                let signed = o
                    .shape
                    .distance_to_point(&o.pose, local(self.origin, p), false)
                    as f64;
                (self.clearance - signed).max(0.0)
            }
        }
    }

    /// What `p` breaks, with how deep it lies in each.
    fn breach(&self, p: [f64; 3]) -> Breach {
        self.broken(p)
            .into_iter()
            .map(|part| (part, self.depth(part, p)))
            .collect()
    }

    /// Whether `p` breaks nothing outside `breach` and lies no deeper in what it breaks: where
    /// an original waypoint outside K may go.
    fn no_deeper(&self, p: [f64; 3], breach: &Breach) -> bool {
        self.broken(p).into_iter().all(|part| {
            breach
                .iter()
                .any(|&(b, d)| b == part && self.depth(part, p) <= d + DEPTH_TOLERANCE)
        })
    }

    /// The deepest that the segment a–b goes into object `i`'s clearance (sampled).
    fn segment_depth(&self, i: usize, a: [f64; 3], b: [f64; 3]) -> f64 {
        (0..=DEPTH_SAMPLES)
            .map(|k| {
                let t = k as f64 / DEPTH_SAMPLES as f64;
                self.depth(
                    Part::Clearance(i),
                    std::array::from_fn(|c| a[c] + t * (b[c] - a[c])),
                )
            })
            .fold(0.0, f64::max)
    }

    /// The objects whose clearance the segment a–b crosses.
    fn crossed(&self, a: [f64; 3], b: [f64; 3]) -> Vec<usize> {
        let seg = SharedShape::segment(local(self.origin, a), local(self.origin, b));
        (0..self.obstacles.len())
            .filter(|&i| {
                let o = &self.obstacles[i];
                segment_distance(o.center, a, b) <= o.reach
                    && intersection_test(&Pose::IDENTITY, &*seg, &o.pose, &*o.inflated)
                        .map(|i| i.intersecting)
                        .unwrap_or(true)
            })
            .collect()
    }

    /// Whether a–b, which replaces an original segment that crosses the clearances in
    /// `original` (object, deepest point), crosses no other and goes no deeper into those.
    fn segment_no_deeper(&self, a: [f64; 3], b: [f64; 3], original: &[(usize, f64)]) -> bool {
        self.crossed(a, b).into_iter().all(|i| {
            original
                .iter()
                .any(|&(j, d)| j == i && self.segment_depth(i, a, b) <= d + DEPTH_TOLERANCE)
        })
    }

    pub fn speed_ok(&self, v: f64) -> bool {
        v >= self.speed.min.unwrap_or(0.0) - 1e-12 && v <= self.speed.max + 1e-12
    }

    pub fn waypoint_ok(&self, w: &Waypoint) -> bool {
        self.speed_ok(w.speed) && self.position_violations(w.position).is_empty()
    }

    /// Whether the straight segment a–b stays clear of every inflated obstacle. (The convex
    /// parts of K contain any segment whose ends they contain.)
    pub fn segment_clear(&self, a: [f64; 3], b: [f64; 3]) -> bool {
        let near: Vec<&Obstacle> = self
            .obstacles
            .iter()
            .filter(|o| segment_distance(o.center, a, b) <= o.reach)
            .collect();
        if near.is_empty() {
            return true;
        }
        let seg = SharedShape::segment(local(self.origin, a), local(self.origin, b));
        near.iter().all(|o| {
            !intersection_test(&Pose::IDENTITY, &*seg, &o.pose, &*o.inflated)
                .map(|i| i.intersecting)
                .unwrap_or(true)
        })
    }

    /// Largest t ∈ [0, 1] with o + s(m − o) admissible for every s ∈ [0, t]; `None` when the
    /// start `o` itself is not admissible.
    fn travel_limit(&self, o: [f64; 3], m: [f64; 3]) -> Option<f64> {
        let d = [m[0] - o[0], m[1] - o[1], m[2] - o[2]];
        let len = crate::trajectory::norm3(d);
        if !self.position_violations(o).is_empty() {
            return None;
        }
        if len == 0.0 {
            return Some(1.0);
        }
        let mut t = 1.0f64;
        // Workspace box: per-axis slab exit.
        for c in 0..3 {
            if d[c] > 0.0 {
                t = t.min((self.workspace.max[c] - o[c]) / d[c]);
            } else if d[c] < 0.0 {
                t = t.min((self.workspace.min[c] - o[c]) / d[c]);
            }
        }
        match self.platform {
            Platform::Manipulator { base, reach } => {
                // |o − base + t d|² = reach², the positive root.
                let f = [o[0] - base[0], o[1] - base[1], o[2] - base[2]];
                let a = len * len;
                let b = 2.0 * (f[0] * d[0] + f[1] * d[1] + f[2] * d[2]);
                let cc = f[0] * f[0] + f[1] * f[1] + f[2] * f[2] - reach * reach;
                let disc = (b * b - 4.0 * a * cc).max(0.0);
                t = t.min((-b + disc.sqrt()) / (2.0 * a));
            }
            Platform::Drone { min_altitude } => {
                if d[2] < 0.0 {
                    t = t.min((min_altitude - o[2]) / d[2]);
                }
            }
            Platform::Ground { .. } => {}
        }
        let ray = Ray::new(local(self.origin, o), v3(d));
        for ob in self
            .obstacles
            .iter()
            .filter(|ob| segment_distance(ob.center, o, m) <= ob.reach)
        {
            if let Some(toi) = ob.inflated.cast_ray(&ob.pose, &ray, 1.0, true) {
                t = t.min(toi as f64);
            }
        }
        if t < 1.0 {
            t -= BOUNDARY_MARGIN / len;
        }
        let mut t = t.clamp(0.0, 1.0);
        // Ray casts against rounded shapes are iterative and can graze past a corner: confirm
        // with the exact point and segment tests, and bisect back toward the start if needed.
        let at = |t: f64| -> [f64; 3] { std::array::from_fn(|c| o[c] + t * d[c]) };
        let ok =
            |t: f64| self.position_violations(at(t)).is_empty() && self.segment_clear(o, at(t));
        if t > 0.0 && !ok(t) {
            let (mut lo, mut hi) = (0.0, t);
            for _ in 0..30 {
                let mid = 0.5 * (lo + hi);
                if ok(mid) { lo = mid } else { hi = mid }
            }
            t = lo;
        }
        Some(t)
    }

    /// `predicted` made something a robot can follow inside the region: blended in from the
    /// `fixed` ends and smoothed ([`crate::execution::hand_over`]), then held back by
    /// [`Self::satisfy`]. Holding waypoints back from an obstacle can bend the path where the
    /// held ones meet the free ones, so what the constraints made of it is smoothed and held
    /// back again, up to three times, while that turns less (the constraints always have the
    /// last word).
    pub fn shape(
        &self,
        original: &Trajectory,
        predicted: &Trajectory,
        fixed: crate::execution::Fixed,
    ) -> Adjusted {
        use crate::execution::{hand_over, sharpest_turn_deg, smoothing_bound};
        let mut adjusted = self.satisfy(original, &hand_over(original, predicted, fixed));
        let bound = smoothing_bound(original);
        for _ in 0..3 {
            let turn = sharpest_turn_deg(&adjusted.trajectory);
            if turn <= bound {
                break;
            }
            let again = self.satisfy(original, &hand_over(original, &adjusted.trajectory, fixed));
            if sharpest_turn_deg(&again.trajectory) >= turn {
                break;
            }
            adjusted = again;
        }
        adjusted
    }

    /// Largest t ∈ [0, 1] with o + s(m − o) no deeper than `breach` for every sampled
    /// s ≤ t: how far an original waypoint outside K may travel toward the prediction.
    fn travel_limit_from(&self, o: [f64; 3], m: [f64; 3], breach: &Breach) -> f64 {
        let at = |t: f64| -> [f64; 3] { std::array::from_fn(|c| o[c] + t * (m[c] - o[c])) };
        let mut t = 0.0;
        for k in 1..=DEPTH_SAMPLES {
            let s = k as f64 / DEPTH_SAMPLES as f64;
            if !self.no_deeper(at(s), breach) {
                break;
            }
            t = s;
        }
        t
    }

    /// Caps the steps by the slope between neighbours, then shrinks both ends of every segment
    /// that `segment_ok` refuses toward the original until it passes (the original segment
    /// passes, so this ends); repeated while the caps change anything.
    fn settle_segments(
        &self,
        alphas: &mut [f64],
        segment_ok: impl Fn(usize, [f64; 3], [f64; 3]) -> bool,
        at: impl Fn(usize, f64) -> [f64; 3],
    ) {
        let n = alphas.len();
        for _round in 0..4 {
            lipschitz_envelope(&mut alphas[1..], ALPHA_SLOPE);
            let mut any_change = false;
            for _pass in 0..64 {
                let mut changed = false;
                for j in 0..n - 1 {
                    if (alphas[j] == 0.0 && alphas[j + 1] == 0.0)
                        || segment_ok(j, at(j, alphas[j]), at(j + 1, alphas[j + 1]))
                    {
                        continue;
                    }
                    for k in [j, j + 1] {
                        if k > 0 {
                            alphas[k] = if alphas[k] < 1e-3 {
                                0.0
                            } else {
                                alphas[k] * 0.5
                            };
                        }
                    }
                    changed = true;
                }
                any_change |= changed;
                if !changed {
                    break;
                }
            }
            if !any_change {
                break;
            }
        }
    }

    /// The paper's post-processing over a whole trajectory. `original` and `predicted` have the
    /// same length; waypoint 0 is always the original's.
    pub fn satisfy(&self, original: &Trajectory, predicted: &Trajectory) -> Adjusted {
        assert_eq!(
            original.len(),
            predicted.len(),
            "original and prediction differ in length"
        );
        let n = original.len();
        let mut warnings = Vec::new();
        let mut alphas = vec![1.0; n];
        let mut target: Vec<Waypoint> = predicted.waypoints.clone();
        if n == 0 {
            return Adjusted {
                trajectory: original.clone(),
                alphas,
                adjusted: vec![],
                warnings,
            };
        }
        if let Platform::Ground { height } = self.platform {
            for w in &mut target {
                w.position[2] = height;
            }
        }
        alphas[0] = 0.0;
        // An original waypoint outside the admissible region moves only where the edit takes
        // it no deeper into what it breaks (away from the shed it grazes, along it, above it)
        // and into nothing it keeps. One whose speed is outside the limits is kept as it is;
        // otherwise its speed follows the edit, within the limits ("slow down near the shed"
        // where the path already grazes the shed's clearance still slows down there).
        let breaches: Vec<Breach> = original
            .waypoints
            .iter()
            .map(|w| self.breach(w.position))
            .collect();
        let speed_bad: Vec<bool> = original
            .waypoints
            .iter()
            .map(|w| !self.speed_ok(w.speed))
            .collect();
        warnings.extend(
            runs(n, |i| {
                (speed_bad[i] || !breaches[i].is_empty()).then(|| {
                    if speed_bad[i] {
                        "speed outside the limits; kept unchanged".to_string()
                    } else {
                        let why: Vec<String> = breaches[i]
                            .iter()
                            .map(|&(part, _)| self.why(part))
                            .collect();
                        format!(
                            "{}; moved only where the edit goes no deeper",
                            why.join(", ")
                        )
                    }
                })
            })
            .into_iter()
            .map(|(first, last, why)| {
                if first == last {
                    format!("original waypoint {first} is not admissible ({why})")
                } else {
                    format!("original waypoints {first}–{last} are not admissible ({why})")
                }
            }),
        );
        // Original segments that cross a clearance, with how deep they go: their replacements
        // may go no deeper.
        let crossings: Vec<Vec<(usize, f64)>> = original
            .waypoints
            .windows(2)
            .map(|w| {
                let (a, b) = (w[0].position, w[1].position);
                self.crossed(a, b)
                    .into_iter()
                    .map(|i| (i, self.segment_depth(i, a, b)))
                    .collect()
            })
            .collect();
        warnings.extend(
            runs(n - 1, |j| {
                let ends_ok = breaches[j].is_empty() && breaches[j + 1].is_empty();
                (ends_ok && !crossings[j].is_empty()).then(|| {
                    let names: Vec<&str> = crossings[j]
                        .iter()
                        .map(|&(i, _)| self.obstacles[i].name.as_str())
                        .collect();
                    names.join(", the ")
                })
            })
            .into_iter()
            .map(|(first, last, names)| {
                format!(
                    "the original path between waypoints {first} and {} crosses the clearance of the {names}; moved only where the edit goes no deeper",
                    last + 1
                )
            }),
        );
        for i in 1..n {
            let (o, m) = (original.waypoints[i].position, target[i].position);
            alphas[i] = if speed_bad[i] {
                0.0
            } else if breaches[i].is_empty() {
                self.travel_limit(o, m).unwrap_or(0.0)
            } else {
                self.travel_limit_from(o, m, &breaches[i])
            };
        }
        let at = |i: usize, alpha: f64, target: &[Waypoint]| -> [f64; 3] {
            let o = original.waypoints[i].position;
            let m = target[i].position;
            std::array::from_fn(|c| o[c] + alpha * (m[c] - o[c]))
        };
        let point_ok = |i: usize, p: [f64; 3]| {
            if breaches[i].is_empty() {
                self.position_violations(p).is_empty()
            } else {
                self.no_deeper(p, &breaches[i])
            }
        };
        let segment_ok = |j: usize, a: [f64; 3], b: [f64; 3]| {
            if crossings[j].is_empty() {
                self.segment_clear(a, b)
            } else {
                self.segment_no_deeper(a, b, &crossings[j])
            }
        };
        // Steps change gradually along the path (a waypoint held back much more than its
        // neighbour would kink the path): every α is capped by its neighbours' plus a slope.
        // Lowering an α is safe for the waypoint itself when its whole path of travel up to the
        // limit is admissible, but a travel that grazes an inflated shape can pass the segment
        // test and still hold points the exact point test puts inside: so every waypoint is
        // checked once the segments are settled, one that fails steps back toward the original,
        // and the segments are settled again.
        let mut settled = false;
        for _check in 0..=n {
            self.settle_segments(&mut alphas, segment_ok, |i, a| at(i, a, &target));
            let mut all_ok = true;
            for i in 1..n {
                if alphas[i] == 0.0 || point_ok(i, at(i, alphas[i], &target)) {
                    continue;
                }
                all_ok = false;
                while alphas[i] > 0.0 && !point_ok(i, at(i, alphas[i], &target)) {
                    alphas[i] = if alphas[i] < 1e-3 {
                        0.0
                    } else {
                        alphas[i] * 0.5
                    };
                }
            }
            if all_ok {
                settled = true;
                break;
            }
        }
        if !settled {
            // Unreachable in practice (each check lowers a step); the original is the safe answer.
            alphas.iter_mut().for_each(|a| *a = 0.0);
            warnings.push(
                "post-processing could not settle the prediction; the original is kept".into(),
            );
        }
        let mut out = Vec::with_capacity(n);
        let mut adjusted = Vec::new();
        for i in 0..n {
            let o = original.waypoints[i];
            if i == 0 {
                out.push(o);
                continue;
            }
            let p = at(i, alphas[i], &target);
            let v = if speed_bad[i] {
                o.speed
            } else {
                target[i].speed.clamp(
                    self.speed.min.unwrap_or(0.0).min(o.speed),
                    self.speed.max.max(o.speed),
                )
            };
            let w = Waypoint::new(p, v);
            if alphas[i] < 1.0 || v != target[i].speed {
                adjusted.push(i);
            }
            out.push(w);
        }
        Adjusted {
            trajectory: Trajectory::new(out),
            alphas,
            adjusted,
            warnings,
        }
    }
}

#[cfg(test)]
mod tests;
