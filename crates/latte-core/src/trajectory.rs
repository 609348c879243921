//! Trajectories of `(x, y, z, v)` waypoints, arc-length resampling, timing from speed, and the
//! model frame (the reference normalisation every trained model depends on).

use serde::{Deserialize, Serialize};

/// One waypoint: where the robot is and how fast it moves there. Files hold it as the tuple
/// `(x, y, z, v)` (JSON: `[x, y, z, v]`).
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct Waypoint {
    pub position: [f64; 3],
    pub speed: f64,
}

impl Waypoint {
    pub const fn new(position: [f64; 3], speed: f64) -> Self {
        Self { position, speed }
    }

    /// `[x, y, z, v]`, the order of files and of the model's tensors.
    pub const fn from_array(a: [f64; 4]) -> Self {
        Self::new([a[0], a[1], a[2]], a[3])
    }

    pub const fn to_array(self) -> [f64; 4] {
        let [x, y, z] = self.position;
        [x, y, z, self.speed]
    }

    /// The waypoint a fraction `t` of the way to `other` (position and speed alike).
    pub fn lerp(self, other: Waypoint, t: f64) -> Waypoint {
        let (a, b) = (self.to_array(), other.to_array());
        Waypoint::from_array(std::array::from_fn(|c| a[c] + t * (b[c] - a[c])))
    }

    /// True when every coordinate and the speed are finite.
    pub fn is_finite(self) -> bool {
        self.to_array().iter().all(|v| v.is_finite())
    }
}

impl From<[f64; 4]> for Waypoint {
    fn from(a: [f64; 4]) -> Self {
        Waypoint::from_array(a)
    }
}

impl Serialize for Waypoint {
    fn serialize<S: serde::Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        self.to_array().serialize(serializer)
    }
}

impl<'de> Deserialize<'de> for Waypoint {
    fn deserialize<D: serde::Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        <[f64; 4]>::deserialize(deserializer).map(Waypoint::from_array)
    }
}

/// Speeds below this count as this when a path is timed, so a stop does not make time infinite
/// (m/s; what exports, feasibility reports and playback use).
pub const TIMING_MIN_SPEED: f64 = 1e-3;

/// How long the segment `a`–`b` takes at constant acceleration between its end speeds: its
/// length over their mean, the mean taken as at least `min_speed`.
pub fn segment_duration(a: &Waypoint, b: &Waypoint, min_speed: f64) -> f64 {
    distance3(a.position, b.position) / (0.5 * (a.speed + b.speed)).max(min_speed)
}

/// Number of waypoints the model and the dataset use.
pub const MODEL_WAYPOINTS: usize = 40;

/// An ordered list of waypoints.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, Default)]
#[serde(transparent)]
pub struct Trajectory {
    pub waypoints: Vec<Waypoint>,
}

/// Euclidean length of a 3-vector.
pub fn norm3(v: [f64; 3]) -> f64 {
    (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt()
}

/// Euclidean distance between two points (the one distance helper; everything uses it).
pub fn distance3(a: [f64; 3], b: [f64; 3]) -> f64 {
    norm3([a[0] - b[0], a[1] - b[1], a[2] - b[2]])
}

impl Trajectory {
    pub fn new(waypoints: Vec<Waypoint>) -> Self {
        Self { waypoints }
    }

    /// From `[x, y, z, v]` rows.
    pub fn from_rows(rows: impl IntoIterator<Item = [f64; 4]>) -> Self {
        Self::new(rows.into_iter().map(Waypoint::from_array).collect())
    }

    pub fn len(&self) -> usize {
        self.waypoints.len()
    }

    pub fn is_empty(&self) -> bool {
        self.waypoints.is_empty()
    }

    /// Cumulative arc length (positions only) at each waypoint; starts at 0.
    pub fn arc_lengths(&self) -> Vec<f64> {
        let mut out = Vec::with_capacity(self.len());
        let mut total = 0.0;
        for (i, w) in self.waypoints.iter().enumerate() {
            if i > 0 {
                total += distance3(self.waypoints[i - 1].position, w.position);
            }
            out.push(total);
        }
        out
    }

    pub fn length(&self) -> f64 {
        self.arc_lengths().last().copied().unwrap_or(0.0)
    }

    /// `n` waypoints uniformly spaced in arc length, both ends kept; speed is interpolated along
    /// with position. A path of zero length is resampled uniformly in index instead.
    pub fn resample(&self, n: usize) -> Trajectory {
        assert!(n >= 2, "resample needs at least 2 output waypoints");
        let wps = &self.waypoints;
        if wps.is_empty() {
            return Trajectory::default();
        }
        if wps.len() == 1 {
            return Trajectory::new(vec![wps[0]; n]);
        }
        let s = self.arc_lengths();
        let total = *s.last().unwrap();
        let uniform_in_index = total <= 1e-12;
        let key = |i: usize| if uniform_in_index { i as f64 } else { s[i] };
        let key_total = key(wps.len() - 1);
        let mut out = Vec::with_capacity(n);
        let mut seg = 0;
        for k in 0..n {
            if k == 0 {
                out.push(wps[0]);
                continue;
            }
            if k == n - 1 {
                out.push(*wps.last().unwrap());
                continue;
            }
            let target = key_total * k as f64 / (n - 1) as f64;
            while seg + 1 < wps.len() - 1 && key(seg + 1) < target {
                seg += 1;
            }
            let (a, b) = (key(seg), key(seg + 1));
            let t = if b - a > 0.0 {
                ((target - a) / (b - a)).clamp(0.0, 1.0)
            } else {
                0.0
            };
            let (p, q) = (wps[seg], wps[seg + 1]);
            out.push(p.lerp(q, t));
        }
        Trajectory::new(out)
    }

    /// Time stamp of each waypoint when the path is followed at its speed profile: each segment
    /// takes its length divided by the mean speed of its ends. Speeds below `min_speed` are
    /// treated as `min_speed` so a stop does not make time infinite.
    pub fn timestamps(&self, min_speed: f64) -> Vec<f64> {
        let mut t = Vec::with_capacity(self.len());
        let mut now = 0.0;
        for (i, w) in self.waypoints.iter().enumerate() {
            if i > 0 {
                now += segment_duration(&self.waypoints[i - 1], w, min_speed);
            }
            t.push(now);
        }
        t
    }

    /// Position and speed at time `time` (clamped to the ends), for playback.
    pub fn sample_at_time(&self, times: &[f64], time: f64) -> Waypoint {
        let wps = &self.waypoints;
        if wps.len() < 2 || time <= 0.0 {
            return wps.first().copied().unwrap_or_default();
        }
        let i = times.partition_point(|&t| t <= time);
        if i >= wps.len() {
            return *wps.last().unwrap();
        }
        let (t0, t1) = (times[i - 1], times[i]);
        let a = if t1 > t0 {
            (time - t0) / (t1 - t0)
        } else {
            1.0
        };
        wps[i - 1].lerp(wps[i], a)
    }
}

/// Half-width of the model frame: data live in `[-FRAME_HALF_SPAN, FRAME_HALF_SPAN]`.
pub const FRAME_HALF_SPAN: f64 = 0.3;
/// Width of the model frame.
pub const FRAME_SPAN: f64 = 2.0 * FRAME_HALF_SPAN;

/// The reference normalisation (paper §III-D): one isotropic scale so the largest axis range of
/// the trajectory spans `[-0.3, 0.3]`, anchored at the trajectory's low corner; speed mapped
/// affinely so its range spans `[-0.3, 0.3]`. Objects are mapped with the same transform.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct ModelFrame {
    /// Low corner of the trajectory's bounding box (scene units).
    pub origin: [f64; 3],
    /// Largest per-axis range of the trajectory (scene units).
    pub scale: f64,
    pub speed_min: f64,
    pub speed_range: f64,
}

impl ModelFrame {
    /// Fits the frame to a trajectory. Degenerate inputs keep the transform invertible: a path
    /// of zero extent gets scale 1, and a constant speed `v` is given a nominal range around `v`
    /// (so it maps to 0 and a commanded change of speed can still be expressed and undone).
    pub fn fit(traj: &Trajectory) -> Self {
        let mut lo = [f64::INFINITY; 3];
        let mut hi = [f64::NEG_INFINITY; 3];
        let (mut vlo, mut vhi) = (f64::INFINITY, f64::NEG_INFINITY);
        for w in &traj.waypoints {
            for c in 0..3 {
                lo[c] = lo[c].min(w.position[c]);
                hi[c] = hi[c].max(w.position[c]);
            }
            vlo = vlo.min(w.speed);
            vhi = vhi.max(w.speed);
        }
        if traj.is_empty() {
            return Self {
                origin: [0.0; 3],
                scale: 1.0,
                speed_min: 0.0,
                speed_range: 1.0,
            };
        }
        let mut scale = (0..3).map(|c| hi[c] - lo[c]).fold(0.0, f64::max);
        if scale <= 1e-12 {
            scale = 1.0;
        }
        let mut speed_min = vlo;
        let mut speed_range = vhi - vlo;
        if speed_range <= 1e-9 * vlo.abs().max(1.0) {
            let half = (0.5 * vlo.abs()).max(0.05);
            speed_min = vlo - half;
            speed_range = 2.0 * half;
        }
        Self {
            origin: lo,
            scale,
            speed_min,
            speed_range,
        }
    }

    pub fn point_to_model(&self, p: [f64; 3]) -> [f64; 3] {
        std::array::from_fn(|c| (p[c] - self.origin[c]) / self.scale * FRAME_SPAN - FRAME_HALF_SPAN)
    }

    pub fn point_from_model(&self, q: [f64; 3]) -> [f64; 3] {
        std::array::from_fn(|c| (q[c] + FRAME_HALF_SPAN) / FRAME_SPAN * self.scale + self.origin[c])
    }

    pub fn speed_to_model(&self, v: f64) -> f64 {
        (v - self.speed_min) / self.speed_range * FRAME_SPAN - FRAME_HALF_SPAN
    }

    pub fn speed_from_model(&self, v: f64) -> f64 {
        (v + FRAME_HALF_SPAN) / FRAME_SPAN * self.speed_range + self.speed_min
    }

    pub fn waypoint_to_model(&self, w: &Waypoint) -> Waypoint {
        Waypoint::new(
            self.point_to_model(w.position),
            self.speed_to_model(w.speed),
        )
    }

    pub fn waypoint_from_model(&self, w: &Waypoint) -> Waypoint {
        Waypoint::new(
            self.point_from_model(w.position),
            self.speed_from_model(w.speed),
        )
    }

    pub fn to_model(&self, traj: &Trajectory) -> Trajectory {
        Trajectory::new(
            traj.waypoints
                .iter()
                .map(|w| self.waypoint_to_model(w))
                .collect(),
        )
    }

    pub fn from_model(&self, traj: &Trajectory) -> Trajectory {
        Trajectory::new(
            traj.waypoints
                .iter()
                .map(|w| self.waypoint_from_model(w))
                .collect(),
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn helix(n: usize) -> Trajectory {
        Trajectory::from_rows((0..n).map(|i| {
            let t = i as f64 / (n - 1) as f64 * 6.0;
            [t.cos(), t.sin(), 0.2 * t, 0.1 + 0.05 * t]
        }))
    }

    #[test]
    fn resampling_keeps_endpoints_and_arc_length() {
        let fine = helix(20_000);
        let r = fine.resample(40);
        assert_eq!(r.len(), 40);
        assert_eq!(r.waypoints[0], fine.waypoints[0]);
        assert_eq!(r.waypoints[39], *fine.waypoints.last().unwrap());
        // The resampled points lie on the fine polyline, so the length of a fine resampling
        // matches the original to high precision.
        let r2 = fine.resample(10_000);
        let rel = (r2.length() - fine.length()).abs() / fine.length();
        assert!(rel <= 1e-6, "relative arc-length error {rel}");
        // Uniform spacing in arc length.
        let s = r.arc_lengths();
        let step = s[39] / 39.0;
        for k in 1..40 {
            assert!((s[k] - s[k - 1] - step).abs() < 1e-3 * step);
        }
    }

    #[test]
    fn waypoints_are_written_as_x_y_z_v() {
        let w = Waypoint::new([0.5, -0.25, 2.0], 0.125);
        assert_eq!(serde_json::to_string(&w).unwrap(), "[0.5,-0.25,2.0,0.125]");
        assert_eq!(ron::to_string(&w).unwrap(), "(0.5,-0.25,2.0,0.125)");
        assert_eq!(
            serde_json::from_str::<Waypoint>("[0.5,-0.25,2,0.125]").unwrap(),
            w
        );
        assert_eq!(
            ron::from_str::<Waypoint>("(0.5, -0.25, 2.0, 0.125)").unwrap(),
            w
        );
        assert!(serde_json::from_str::<Waypoint>("[0.5, -0.25, 2.0]").is_err());
    }

    #[test]
    fn resampling_zero_length_path_is_uniform_in_index() {
        let t = Trajectory::from_rows([[1.0, 1.0, 1.0, 0.0], [1.0, 1.0, 1.0, 1.0]]);
        let r = t.resample(5);
        assert_eq!(r.waypoints[2], Waypoint::from_array([1.0, 1.0, 1.0, 0.5]));
    }

    #[test]
    fn model_frame_matches_reference_and_round_trips() {
        let t = helix(57);
        let f = ModelFrame::fit(&t);
        let m = f.to_model(&t);
        let mut lo = [f64::INFINITY; 4];
        let mut hi = [f64::NEG_INFINITY; 4];
        for w in &m.waypoints {
            let w = w.to_array();
            for c in 0..4 {
                lo[c] = lo[c].min(w[c]);
                hi[c] = hi[c].max(w[c]);
            }
        }
        // Anchored at the low corner, largest axis spans exactly [-0.3, 0.3], speed too.
        for c in 0..3 {
            assert!((lo[c] + 0.3).abs() < 1e-12);
        }
        let largest = (0..3).map(|c| hi[c] - lo[c]).fold(0.0, f64::max);
        assert!((largest - 0.6).abs() < 1e-12);
        assert!((lo[3] + 0.3).abs() < 1e-12 && (hi[3] - 0.3).abs() < 1e-12);
        let back = f.from_model(&m);
        for (a, b) in back.waypoints.iter().zip(&t.waypoints) {
            let (a, b) = (a.to_array(), b.to_array());
            for c in 0..4 {
                assert!((a[c] - b[c]).abs() <= 1e-9);
            }
        }
    }

    #[test]
    fn constant_speed_frame_is_invertible() {
        let t = Trajectory::from_rows([[0.0, 0.0, 0.0, 0.2], [1.0, 0.0, 0.0, 0.2]]);
        let f = ModelFrame::fit(&t);
        assert!(f.speed_to_model(0.2).abs() < 1e-12);
        assert!((f.speed_from_model(f.speed_to_model(0.35)) - 0.35).abs() < 1e-12);
    }

    #[test]
    fn timestamps_follow_speed() {
        let t = Trajectory::from_rows([
            [0.0, 0.0, 0.0, 1.0],
            [1.0, 0.0, 0.0, 1.0],
            [3.0, 0.0, 0.0, 1.0],
        ]);
        assert_eq!(t.timestamps(1e-3), vec![0.0, 1.0, 3.0]);
        let w = t.sample_at_time(&t.timestamps(1e-3), 2.0);
        assert!((w.position[0] - 2.0).abs() < 1e-12);
    }
}
