//! The admissible region K and the paper's post-processing: every waypoint steps from the
//! original toward the prediction, ξ = ξ_o + α(ξ_mod − ξ_o), with the largest α ∈ [0, 1] for
//! which its path of travel stays in K, and straight segments between consecutive waypoints
//! never cross an (inflated) obstacle. All in scene units.
//!
//! K = workspace box ∩ platform limits (reach sphere, minimum altitude or the ground plane)
//! ∩ outside every object's shape grown by the scene's clearance, with speed in the limits.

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
    /// The object's shape grown by the clearance (a rounded shape: exact Minkowski sum).
    inflated: SharedShape,
}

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
                let (inflated, rotation) = match o.shape {
                    Shape::Sphere { radius } => {
                        (SharedShape::ball(radius as f32 + c), Vector::ZERO)
                    }
                    Shape::Box { half_extents: h } => (
                        SharedShape::round_cuboid(h[0] as f32, h[1] as f32, h[2] as f32, c),
                        Vector::ZERO,
                    ),
                    // parry's cylinders stand along y; scene cylinders stand along z.
                    Shape::Cylinder {
                        radius,
                        half_height,
                    } => (
                        SharedShape::round_cylinder(half_height as f32, radius as f32, c),
                        Vector::new(std::f32::consts::FRAC_PI_2, 0.0, 0.0),
                    ),
                };
                Obstacle {
                    name: o.name.clone(),
                    center: o.position,
                    reach: o.shape.bounding_radius() + scene.clearance.max(0.0) + 1e-3,
                    pose: Pose::new(local(origin, o.position), rotation),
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

    /// Why a position is outside K (empty when admissible).
    pub fn position_violations(&self, p: [f64; 3]) -> Vec<String> {
        let mut out = Vec::new();
        if !self.workspace.contains(p) {
            out.push("outside the workspace".to_string());
        }
        match self.platform {
            Platform::Manipulator { base, reach } => {
                if crate::trajectory::distance3(p, base) > reach + 1e-9 {
                    out.push(format!("beyond the arm's reach of {reach} m"));
                }
            }
            Platform::Drone { min_altitude } => {
                if p[2] < min_altitude - 1e-9 {
                    out.push(format!("below the minimum altitude of {min_altitude} m"));
                }
            }
            Platform::Ground { height } => {
                if (p[2] - height).abs() > 1e-6 {
                    out.push(format!("off the ground plane z = {height}"));
                }
            }
        }
        for o in &self.obstacles {
            if crate::trajectory::distance3(p, o.center) <= o.reach
                && o.inflated.contains_point(&o.pose, local(self.origin, p))
            {
                out.push(format!("within the clearance of the {}", o.name));
            }
        }
        out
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

    /// Caps the steps by the slope between neighbours, then shrinks both ends of every segment
    /// that crosses an inflated obstacle toward the original until it is clear (the original
    /// segment is clear when its ends are admissible, so this ends); repeated while the caps
    /// change anything.
    fn settle_segments(
        &self,
        alphas: &mut [f64],
        original_bad: &[bool],
        warnings: &mut Vec<String>,
        at: impl Fn(usize, f64) -> [f64; 3],
    ) {
        let n = alphas.len();
        for _round in 0..4 {
            lipschitz_envelope(&mut alphas[1..], ALPHA_SLOPE);
            let mut any_change = false;
            for _pass in 0..64 {
                let mut changed = false;
                for j in 0..n - 1 {
                    if self.segment_clear(at(j, alphas[j]), at(j + 1, alphas[j + 1])) {
                        continue;
                    }
                    if alphas[j] == 0.0 && alphas[j + 1] == 0.0 {
                        if !original_bad[j] && !original_bad[j + 1] {
                            warnings.push(format!(
                                "original segment {j}–{} crosses an obstacle; kept as it is",
                                j + 1
                            ));
                        }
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
        // An original waypoint outside the admissible region stays where it is (no step from
        // it is known to be safe); its speed still follows the edit, within the limits, unless
        // the original speed is what is outside them ("slow down near the shed" where the path
        // already grazes the shed's clearance still slows down there).
        let mut original_bad = vec![false; n];
        let mut speed_bad = vec![false; n];
        for i in 0..n {
            let o = original.waypoints[i];
            let v = self.position_violations(o.position);
            speed_bad[i] = !self.speed_ok(o.speed);
            if !v.is_empty() || speed_bad[i] {
                original_bad[i] = true;
                let (why, kept) = if v.is_empty() {
                    ("speed outside the limits".to_string(), "kept as it is")
                } else {
                    (v.join(", "), "kept where it is")
                };
                warnings.push(format!(
                    "original waypoint {i} is not admissible ({why}); {kept}"
                ));
            }
        }
        for i in 1..n {
            if original_bad[i] {
                alphas[i] = 0.0;
                continue;
            }
            alphas[i] = self
                .travel_limit(original.waypoints[i].position, target[i].position)
                .unwrap_or(0.0);
        }
        let at = |i: usize, alpha: f64, target: &[Waypoint]| -> [f64; 3] {
            let o = original.waypoints[i].position;
            let m = target[i].position;
            std::array::from_fn(|c| o[c] + alpha * (m[c] - o[c]))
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
            self.settle_segments(&mut alphas, &original_bad, &mut warnings, |i, a| {
                at(i, a, &target)
            });
            let mut all_ok = true;
            for i in 1..n {
                if alphas[i] == 0.0
                    || self
                        .position_violations(at(i, alphas[i], &target))
                        .is_empty()
                {
                    continue;
                }
                all_ok = false;
                while alphas[i] > 0.0
                    && !self
                        .position_violations(at(i, alphas[i], &target))
                        .is_empty()
                {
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
        // The settling can meet the same original segment more than once.
        let mut seen = std::collections::HashSet::new();
        warnings.retain(|w| seen.insert(w.clone()));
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
