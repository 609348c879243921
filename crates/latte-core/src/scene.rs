//! Scene files (`scenes/*.ron`, or JSON by extension): objects, the original trajectory, the
//! workspace, the platform and its limits. Loading validates every field and reports errors with
//! file, line:column and the field path; saving is atomic and round-trips exactly.

use std::path::{Path, PathBuf};

use serde::de::Error as _;
use serde::{Deserialize, Deserializer, Serialize};

use crate::trajectory::{MODEL_WAYPOINTS, Trajectory, Waypoint};

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scene {
    pub name: String,
    #[serde(default, deserialize_with = "objects_with_unique_names")]
    pub objects: Vec<SceneObject>,
    pub trajectory: TrajectorySpec,
    pub workspace: Workspace,
    pub platform: Platform,
    /// Minimum distance kept from every object's surface (metres).
    #[serde(default = "default_clearance", deserialize_with = "non_negative")]
    pub clearance: f64,
    #[serde(default)]
    pub speed_limits: SpeedLimits,
    /// Which ends of the trajectory stay put (default: the start).
    #[serde(default, skip_serializing_if = "is_default_fixed")]
    pub fixed: crate::execution::Fixed,
    /// The edit stack over `trajectory`, applied in order (see [`crate::layers`]).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub edits: Vec<crate::layers::Layer>,
}

fn is_default_fixed(f: &crate::execution::Fixed) -> bool {
    *f == crate::execution::Fixed::default()
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SceneObject {
    pub name: String,
    #[serde(deserialize_with = "finite3")]
    pub position: [f64; 3],
    pub shape: Shape,
    /// Picture of the object for CLIP grounding, relative to the scene file.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub image: Option<PathBuf>,
    /// Display colour, sRGB in [0, 1].
    #[serde(
        default,
        skip_serializing_if = "Option::is_none",
        deserialize_with = "unit_color"
    )]
    pub color: Option<[f32; 3]>,
}

/// Collision shape, centred on the object's position.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub enum Shape {
    Sphere {
        #[serde(deserialize_with = "non_negative")]
        radius: f64,
    },
    Box {
        #[serde(deserialize_with = "non_negative3")]
        half_extents: [f64; 3],
    },
    /// Upright cylinder (axis along z).
    Cylinder {
        #[serde(deserialize_with = "non_negative")]
        radius: f64,
        #[serde(deserialize_with = "non_negative")]
        half_height: f64,
    },
}

impl Shape {
    /// Radius of a sphere that contains the shape.
    pub fn bounding_radius(&self) -> f64 {
        match *self {
            Shape::Sphere { radius } => radius,
            Shape::Box { half_extents: h } => crate::trajectory::norm3(h),
            Shape::Cylinder {
                radius,
                half_height,
            } => (radius * radius + half_height * half_height).sqrt(),
        }
    }
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub enum TrajectorySpec {
    /// Explicit `(x, y, z, v)` waypoints.
    Waypoints(#[serde(deserialize_with = "waypoint_list")] Vec<Waypoint>),
    /// Via points joined by a smooth spline, followed at a constant speed.
    Via {
        #[serde(deserialize_with = "via_points")]
        points: Vec<[f64; 3]>,
        #[serde(deserialize_with = "non_negative")]
        speed: f64,
    },
}

#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Workspace {
    #[serde(deserialize_with = "finite3")]
    pub min: [f64; 3],
    #[serde(deserialize_with = "finite3")]
    pub max: [f64; 3],
}

impl Workspace {
    pub fn contains(&self, p: [f64; 3]) -> bool {
        (0..3).all(|c| p[c] >= self.min[c] - 1e-12 && p[c] <= self.max[c] + 1e-12)
    }

    pub fn center(&self) -> [f64; 3] {
        std::array::from_fn(|c| 0.5 * (self.min[c] + self.max[c]))
    }
}

/// What carries the tool point, and the limits that follow from it.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub enum Platform {
    /// An arm: every waypoint within `reach` of `base`.
    Manipulator {
        #[serde(deserialize_with = "finite3")]
        base: [f64; 3],
        #[serde(deserialize_with = "non_negative")]
        reach: f64,
    },
    /// A flying robot: never below `min_altitude`.
    Drone {
        #[serde(deserialize_with = "finite")]
        min_altitude: f64,
    },
    /// A ground robot: moves in the plane z = `height`.
    Ground {
        #[serde(deserialize_with = "finite")]
        height: f64,
    },
}

impl Platform {
    /// Acceleration and jerk a platform of this kind handles when the scene names none
    /// (conservative figures for a tabletop arm, a small quadrotor and a wheeled or legged base).
    pub fn default_max_acceleration(&self) -> f64 {
        match self {
            Platform::Manipulator { .. } => 1.0,
            Platform::Drone { .. } => 3.0,
            Platform::Ground { .. } => 0.5,
        }
    }

    pub fn default_max_jerk(&self) -> f64 {
        match self {
            Platform::Manipulator { .. } => 10.0,
            Platform::Drone { .. } => 20.0,
            Platform::Ground { .. } => 5.0,
        }
    }

    pub fn kind(&self) -> &'static str {
        match self {
            Platform::Manipulator { .. } => "manipulator",
            Platform::Drone { .. } => "drone",
            Platform::Ground { .. } => "ground",
        }
    }
}

#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SpeedLimits {
    /// The speed floor between start and goal; not given: 10 % of the original's mean speed.
    #[serde(
        default,
        skip_serializing_if = "Option::is_none",
        serialize_with = "bare_option",
        deserialize_with = "non_negative_option"
    )]
    pub min: Option<f64>,
    #[serde(deserialize_with = "non_negative")]
    pub max: f64,
    /// m/s²; not given: the platform's default (see [`Platform::default_max_acceleration`]).
    #[serde(
        default,
        skip_serializing_if = "Option::is_none",
        serialize_with = "bare_option",
        deserialize_with = "positive_option"
    )]
    pub max_acceleration: Option<f64>,
    /// m/s³; not given: the platform's default.
    #[serde(
        default,
        skip_serializing_if = "Option::is_none",
        serialize_with = "bare_option",
        deserialize_with = "positive_option"
    )]
    pub max_jerk: Option<f64>,
}

impl Default for SpeedLimits {
    fn default() -> Self {
        Self {
            min: None,
            max: 1.0,
            max_acceleration: None,
            max_jerk: None,
        }
    }
}

/// The share of the original's mean speed that is the default speed floor.
pub const DEFAULT_FLOOR_SHARE: f64 = 0.1;

/// An optional number is written bare (`min: 0.05`), as before it was optional; absent is `None`.
fn non_negative_option<'de, D: Deserializer<'de>>(d: D) -> Result<Option<f64>, D::Error> {
    non_negative(d).map(Some)
}

fn bare_option<S: serde::Serializer>(v: &Option<f64>, s: S) -> Result<S::Ok, S::Error> {
    match v {
        Some(x) => s.serialize_f64(*x),
        None => s.serialize_none(),
    }
}

fn positive_option<'de, D: Deserializer<'de>>(d: D) -> Result<Option<f64>, D::Error> {
    let v = non_negative_option(d)?;
    if v == Some(0.0) {
        return Err(D::Error::custom("must be positive, got 0"));
    }
    Ok(v)
}

fn default_clearance() -> f64 {
    0.02
}

fn finite<'de, D: Deserializer<'de>>(d: D) -> Result<f64, D::Error> {
    let v = f64::deserialize(d)?;
    if !v.is_finite() {
        return Err(D::Error::custom(format!(
            "expected a finite number, got {v}"
        )));
    }
    Ok(v)
}

fn non_negative<'de, D: Deserializer<'de>>(d: D) -> Result<f64, D::Error> {
    let v = finite(d)?;
    if v < 0.0 {
        return Err(D::Error::custom(format!(
            "must be zero or positive, got {v}"
        )));
    }
    Ok(v)
}

fn check_finite<E: serde::de::Error>(values: &[f64]) -> Result<(), E> {
    match values.iter().find(|v| !v.is_finite()) {
        Some(v) => Err(E::custom(format!("expected finite numbers, got {v}"))),
        None => Ok(()),
    }
}

fn finite3<'de, D: Deserializer<'de>>(d: D) -> Result<[f64; 3], D::Error> {
    let v = <[f64; 3]>::deserialize(d)?;
    check_finite(&v)?;
    Ok(v)
}

fn unit_color<'de, D: Deserializer<'de>>(d: D) -> Result<Option<[f32; 3]>, D::Error> {
    let Some(c) = Option::<[f32; 3]>::deserialize(d)? else {
        return Ok(None);
    };
    if let Some(x) = c.iter().find(|x| !(0.0..=1.0).contains(*x)) {
        return Err(D::Error::custom(format!(
            "colour components are sRGB in [0, 1], got {x}"
        )));
    }
    Ok(Some(c))
}

fn non_negative3<'de, D: Deserializer<'de>>(d: D) -> Result<[f64; 3], D::Error> {
    let v = finite3(d)?;
    if let Some(x) = v.iter().find(|x| **x < 0.0) {
        return Err(D::Error::custom(format!(
            "sizes must be zero or positive, got {x}"
        )));
    }
    Ok(v)
}

fn waypoint_list<'de, D: Deserializer<'de>>(d: D) -> Result<Vec<Waypoint>, D::Error> {
    let v = Vec::<Waypoint>::deserialize(d)?;
    if v.len() < 2 {
        return Err(D::Error::custom(format!(
            "a trajectory needs at least 2 waypoints, got {}",
            v.len()
        )));
    }
    for (i, w) in v.iter().enumerate() {
        if !w.is_finite() {
            return Err(D::Error::custom(format!(
                "waypoint {i} has a non-finite number: {:?}",
                w.to_array()
            )));
        }
        if w.speed < 0.0 {
            return Err(D::Error::custom(format!(
                "waypoint {i} has a negative speed {}",
                w.speed
            )));
        }
    }
    Ok(v)
}

fn via_points<'de, D: Deserializer<'de>>(d: D) -> Result<Vec<[f64; 3]>, D::Error> {
    let v = Vec::<[f64; 3]>::deserialize(d)?;
    if v.len() < 2 {
        return Err(D::Error::custom(format!(
            "a trajectory needs at least 2 via points, got {}",
            v.len()
        )));
    }
    for (i, p) in v.iter().enumerate() {
        if p.iter().any(|c| !c.is_finite()) {
            return Err(D::Error::custom(format!(
                "via point {i} has a non-finite number: {p:?}"
            )));
        }
    }
    Ok(v)
}

fn objects_with_unique_names<'de, D: Deserializer<'de>>(
    d: D,
) -> Result<Vec<SceneObject>, D::Error> {
    let v = Vec::<SceneObject>::deserialize(d)?;
    for (i, o) in v.iter().enumerate() {
        if o.name.trim().is_empty() {
            return Err(D::Error::custom(format!("object {i} has an empty name")));
        }
        if let Some(j) = v[..i].iter().position(|p| p.name == o.name) {
            return Err(D::Error::custom(format!(
                "duplicate object name \"{}\" (objects {j} and {i}); give each object its own name",
                o.name
            )));
        }
    }
    Ok(v)
}

/// A scene problem, located in its file.
#[derive(Debug, thiserror::Error)]
pub enum SceneError {
    // The I/O error is part of the message, not a `source`: a chain printed with `{:#}`
    // would say it twice.
    #[error("{file}: cannot read the scene: {cause}")]
    Io {
        file: PathBuf,
        cause: std::io::Error,
    },
    #[error("{file}:{line}:{column}: {path}: {message}")]
    Invalid {
        file: PathBuf,
        line: usize,
        column: usize,
        path: String,
        message: String,
    },
    #[error("{file}: {message}")]
    Semantic { file: PathBuf, message: String },
}

/// A loaded scene and what is worth telling the user about it.
#[derive(Clone, Debug)]
pub struct LoadedScene {
    pub scene: Scene,
    pub path: PathBuf,
    pub warnings: Vec<String>,
}

fn is_json(path: &Path) -> bool {
    path.extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("json"))
}

/// The default scene's file name, and its text compiled in.
pub const DEFAULT_SCENE_FILE: &str = "tabletop.ron";
const BUILTIN_TABLETOP: &str = include_str!("../../../scenes/tabletop.ron");

impl Scene {
    pub fn load(path: &Path) -> Result<LoadedScene, SceneError> {
        let text = std::fs::read_to_string(path).map_err(|cause| SceneError::Io {
            file: path.into(),
            cause,
        })?;
        let scene = Self::parse(&text, path)?;
        let mut warnings = Vec::new();
        for o in &scene.objects {
            if let Some(img) = &o.image {
                let full = path.parent().unwrap_or(Path::new(".")).join(img);
                if !full.exists() {
                    warnings.push(format!(
                        "{}: objects[\"{}\"].image: {} does not exist; grounding uses the object's name instead",
                        path.display(),
                        o.name,
                        full.display()
                    ));
                }
            }
        }
        Ok(LoadedScene {
            scene,
            path: path.into(),
            warnings,
        })
    }

    /// Parses scene text; `path` names the file in errors and picks RON or JSON.
    pub fn parse(text: &str, path: &Path) -> Result<Scene, SceneError> {
        let invalid = |line, column, p: String, message: String| SceneError::Invalid {
            file: path.into(),
            line,
            column,
            path: if p.is_empty() || p == "." {
                "(scene)".into()
            } else {
                p
            },
            message,
        };
        let scene: Scene = if is_json(path) {
            let mut de = serde_json::Deserializer::from_str(text);
            let scene = serde_path_to_error::deserialize(&mut de).map_err(|e| {
                let (line, column) = (e.inner().line(), e.inner().column());
                invalid(line, column, e.path().to_string(), e.inner().to_string())
            })?;
            de.end()
                .map_err(|e| invalid(e.line(), e.column(), String::new(), e.to_string()))?;
            scene
        } else {
            let mut de = ron::Deserializer::from_str(text).map_err(|e| {
                invalid(
                    e.span.start.line,
                    e.span.start.col,
                    String::new(),
                    e.code.to_string(),
                )
            })?;
            let scene = serde_path_to_error::deserialize(&mut de).map_err(|e| {
                let path = e.path().to_string();
                let spanned = de.span_error(e.into_inner());
                invalid(
                    spanned.span.start.line,
                    spanned.span.start.col,
                    path,
                    spanned.code.to_string(),
                )
            })?;
            de.end().map_err(|code| {
                let s = de.span_error(code);
                invalid(
                    s.span.start.line,
                    s.span.start.col,
                    String::new(),
                    s.code.to_string(),
                )
            })?;
            scene
        };
        scene.check(path)?;
        Ok(scene)
    }

    /// Checks that need more than one field.
    fn check(&self, path: &Path) -> Result<(), SceneError> {
        let err = |message: String| {
            Err(SceneError::Semantic {
                file: path.into(),
                message,
            })
        };
        let w = &self.workspace;
        if (0..3).any(|c| w.min[c] >= w.max[c]) {
            return err(format!(
                "workspace: min {:?} must be below max {:?} on every axis",
                w.min, w.max
            ));
        }
        if let Some(min) = self.speed_limits.min
            && min > self.speed_limits.max
        {
            return err(format!(
                "speed_limits: min {min} is above max {}",
                self.speed_limits.max
            ));
        }
        for (i, layer) in self.edits.iter().enumerate() {
            if let Some(problem) = layer.problem(self) {
                return err(format!("edits[{i}]: {problem}"));
            }
        }
        Ok(())
    }

    pub fn to_text(&self, path: &Path) -> String {
        if is_json(path) {
            serde_json::to_string_pretty(self).expect("scenes serialise")
        } else {
            let cfg = ron::ser::PrettyConfig::new()
                .depth_limit(3)
                .struct_names(false);
            ron::ser::to_string_pretty(self, cfg).expect("scenes serialise")
        }
    }

    /// Writes the scene durably (see [`crate::durable`]): a failure never leaves a
    /// half-written scene, a link stays a link, a read-only file is refused.
    pub fn save(&self, path: &Path) -> anyhow::Result<()> {
        crate::durable::write(path, self.to_text(path).as_bytes())
    }

    /// What the robot can do: the speed floor (given, or a share of `original`'s mean speed),
    /// the maximum speed, and the acceleration and jerk limits (given, or the platform's).
    pub fn limits(&self, original: &Trajectory) -> crate::execution::Limits {
        let l = &self.speed_limits;
        let mean =
            original.waypoints.iter().map(|w| w.speed).sum::<f64>() / original.len().max(1) as f64;
        crate::execution::Limits {
            speed_floor: l.min.unwrap_or(DEFAULT_FLOOR_SHARE * mean).min(l.max),
            max_speed: l.max,
            max_acceleration: Some(
                l.max_acceleration
                    .unwrap_or(self.platform.default_max_acceleration()),
            ),
            max_jerk: Some(l.max_jerk.unwrap_or(self.platform.default_max_jerk())),
        }
    }

    /// The original trajectory as waypoints (via points become a smooth path of
    /// `MODEL_WAYPOINTS` waypoints at their speed).
    pub fn trajectory(&self) -> Trajectory {
        match &self.trajectory {
            TrajectorySpec::Waypoints(w) => Trajectory::new(w.clone()),
            TrajectorySpec::Via { points, speed } => {
                let smooth = if points.len() >= 4 {
                    crate::geometry::spline::interpolate_parametric(points, 400).ok()
                } else {
                    None
                };
                let pts = smooth.unwrap_or_else(|| points.clone());
                Trajectory::new(pts.iter().map(|&p| Waypoint::new(p, *speed)).collect())
                    .resample(MODEL_WAYPOINTS)
            }
        }
    }

    pub fn object_names(&self) -> Vec<String> {
        self.objects.iter().map(|o| o.name.clone()).collect()
    }

    /// The scene the editor opens when none is given: `scenes/tabletop.ron` under the current
    /// folder when it is there (a checkout), else the built-in copy of it, which saves to
    /// `tabletop.ron` in the current folder.
    pub fn load_default() -> Result<LoadedScene, SceneError> {
        let checkout = Path::new("scenes").join(DEFAULT_SCENE_FILE);
        if checkout.is_file() {
            return Self::load(&checkout);
        }
        let path = PathBuf::from(DEFAULT_SCENE_FILE);
        Ok(LoadedScene {
            scene: Self::parse(BUILTIN_TABLETOP, &path)?,
            path,
            warnings: vec![format!(
                "scenes/{DEFAULT_SCENE_FILE} is not in this folder: the built-in tabletop scene is open (without object images); Save writes {DEFAULT_SCENE_FILE} here"
            )],
        })
    }
}

#[cfg(test)]
mod tests;
