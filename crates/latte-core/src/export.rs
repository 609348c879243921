//! Trajectories for real controllers: time-stamped CSV and JSON, a ROS 2
//! `trajectory_msgs/msg/MultiDOFJointTrajectory` and a `nav_msgs/msg/Path` as YAML (what
//! `ros2 topic pub TOPIC TYPE "$(cat FILE)"` accepts), and a QGroundControl `.plan` mission.
//!
//! Frames: scene coordinates are metres in a right-handed frame with z up; exports read them
//! as ENU (x east, y north, z up) in the frame `frame_id` (default `latte_scene`). A `.plan`
//! places the scene's origin at a home position (latitude, longitude, altitude of the origin,
//! default PX4's simulation home) and gives altitudes relative to it (MAV_FRAME_GLOBAL_RELATIVE_ALT).

use std::path::Path;

use anyhow::{Result, bail};

use crate::trajectory::{TIMING_MIN_SPEED, Trajectory, Waypoint, distance3};

/// What an export file is.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ExportFormat {
    /// `t,x,y,z,v` rows.
    Csv,
    /// `[{"t", "x", "y", "z", "v"}]`.
    Json,
    /// ROS 2 `trajectory_msgs/msg/MultiDOFJointTrajectory` (YAML).
    Ros2Trajectory,
    /// ROS 2 `nav_msgs/msg/Path` (YAML; each pose's stamp is its time from the start).
    Ros2Path,
    /// QGroundControl mission plan (JSON).
    QgcPlan,
}

impl crate::Choice for ExportFormat {
    const ALL: &'static [Self] = &[
        ExportFormat::Csv,
        ExportFormat::Json,
        ExportFormat::Ros2Trajectory,
        ExportFormat::Ros2Path,
        ExportFormat::QgcPlan,
    ];
    const NAMES: &'static [&'static str] = &["csv", "json", "ros2", "ros2-path", "qgc-plan"];
}

impl ExportFormat {
    /// By file name: `.csv`, `.json`, `.path.yaml`, `.yaml`, `.plan`.
    pub fn from_path(path: &Path) -> Result<Self> {
        let name = path
            .file_name()
            .map(|n| n.to_string_lossy().to_lowercase())
            .unwrap_or_default();
        Ok(if name.ends_with(".csv") {
            ExportFormat::Csv
        } else if name.ends_with(".path.yaml") || name.ends_with(".path.yml") {
            ExportFormat::Ros2Path
        } else if name.ends_with(".yaml") || name.ends_with(".yml") {
            ExportFormat::Ros2Trajectory
        } else if name.ends_with(".plan") {
            ExportFormat::QgcPlan
        } else if name.ends_with(".json") {
            ExportFormat::Json
        } else {
            bail!(
                "{}: export as .csv, .json, .yaml (ROS 2 MultiDOFJointTrajectory), .path.yaml (ROS 2 Path) or .plan (QGroundControl), or name the format with --export-format",
                path.display()
            )
        })
    }
}

/// Where the scene's origin is on Earth, for a `.plan`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GeoOrigin {
    pub latitude: f64,
    pub longitude: f64,
    /// Metres above mean sea level.
    pub altitude: f64,
}

/// PX4's simulation home (Zürich), a place where a `.plan` can be flown in simulation.
pub const DEFAULT_HOME: GeoOrigin = GeoOrigin {
    latitude: 47.397742,
    longitude: 8.545594,
    altitude: 488.0,
};

#[derive(Clone, Debug)]
pub struct ExportOptions {
    pub format: ExportFormat,
    pub frame_id: String,
    pub home: GeoOrigin,
}

impl ExportOptions {
    pub fn for_path(path: &Path) -> Result<Self> {
        Ok(Self {
            format: ExportFormat::from_path(path)?,
            frame_id: "latte_scene".into(),
            home: DEFAULT_HOME,
        })
    }
}

/// The trajectory as (t, x, y, z, v) rows for a controller.
pub fn rows(waypoints: &[Waypoint]) -> Vec<[f64; 5]> {
    let times = Trajectory::new(waypoints.to_vec()).timestamps(TIMING_MIN_SPEED);
    waypoints
        .iter()
        .zip(times)
        .map(|(w, t)| {
            let [x, y, z] = w.position;
            [t, x, y, z, w.speed]
        })
        .collect()
}

/// The file's text.
pub fn render(waypoints: &[Waypoint], opts: &ExportOptions) -> Result<String> {
    if waypoints.len() < 2 {
        bail!("an export needs at least 2 waypoints");
    }
    let rows = rows(waypoints);
    Ok(match opts.format {
        ExportFormat::Csv => {
            let mut s = String::from("t,x,y,z,v\n");
            for r in &rows {
                s += &format!("{},{},{},{},{}\n", r[0], r[1], r[2], r[3], r[4]);
            }
            s
        }
        ExportFormat::Json => serde_json::to_string_pretty(
            &rows
                .iter()
                .map(|r| serde_json::json!({"t": r[0], "x": r[1], "y": r[2], "z": r[3], "v": r[4]}))
                .collect::<Vec<_>>(),
        )?,
        ExportFormat::Ros2Trajectory => ros2_trajectory(waypoints, &rows, &opts.frame_id),
        ExportFormat::Ros2Path => ros2_path(&rows, &opts.frame_id),
        ExportFormat::QgcPlan => serde_json::to_string_pretty(&qgc_plan(waypoints, &opts.home))?,
    })
}

/// Writes the export durably.
pub fn write(path: &Path, waypoints: &[Waypoint], opts: &ExportOptions) -> Result<()> {
    crate::durable::write(path, render(waypoints, opts)?.as_bytes())
}

/// A YAML float that every YAML reader, PyYAML's 1.1 rules included (which `ros2 topic pub`
/// uses), reads as a float: always a decimal point, never an exponent; nanometre precision.
fn yaml_float(v: f64) -> String {
    let s = format!("{v:.9}");
    let s = s.trim_end_matches('0');
    if s.ends_with('.') {
        format!("{s}0")
    } else {
        s.to_string()
    }
}

fn duration(t: f64) -> String {
    let sec = t.floor();
    let nanosec = ((t - sec) * 1e9).round().min(999_999_999.0);
    format!("{{sec: {}, nanosec: {}}}", sec as i64, nanosec as u64)
}

/// Unit direction of travel at each waypoint (toward the next; the last keeps the last one).
fn directions(wps: &[Waypoint]) -> Vec<[f64; 3]> {
    let n = wps.len();
    (0..n)
        .map(|i| {
            let (a, b) = if i + 1 < n { (i, i + 1) } else { (i - 1, i) };
            let (p, q) = (wps[a].position, wps[b].position);
            let len = distance3(p, q);
            if len > 1e-12 {
                std::array::from_fn(|c| (q[c] - p[c]) / len)
            } else {
                [0.0; 3]
            }
        })
        .collect()
}

fn ros2_trajectory(wps: &[Waypoint], rows: &[[f64; 5]], frame_id: &str) -> String {
    let mut s = format!(
        "# trajectory_msgs/msg/MultiDOFJointTrajectory written by latte (ENU, metres, m/s)\nheader:\n  stamp: {{sec: 0, nanosec: 0}}\n  frame_id: \"{frame_id}\"\njoint_names: [\"latte_tool\"]\npoints:\n"
    );
    for ((w, r), d) in wps.iter().zip(rows).zip(directions(wps)) {
        let v = d.map(|c| c * w.speed);
        s += &format!(
            "  - transforms:\n      - translation: {{x: {}, y: {}, z: {}}}\n        rotation: {{x: 0.0, y: 0.0, z: 0.0, w: 1.0}}\n    velocities:\n      - linear: {{x: {}, y: {}, z: {}}}\n        angular: {{x: 0.0, y: 0.0, z: 0.0}}\n    accelerations: []\n    time_from_start: {}\n",
            yaml_float(r[1]),
            yaml_float(r[2]),
            yaml_float(r[3]),
            yaml_float(v[0]),
            yaml_float(v[1]),
            yaml_float(v[2]),
            duration(r[0])
        );
    }
    s
}

fn ros2_path(rows: &[[f64; 5]], frame_id: &str) -> String {
    let mut s = format!(
        "# nav_msgs/msg/Path written by latte (ENU, metres); each stamp is the time from the start\nheader:\n  stamp: {{sec: 0, nanosec: 0}}\n  frame_id: \"{frame_id}\"\nposes:\n"
    );
    for r in rows {
        s += &format!(
            "  - header:\n      stamp: {}\n      frame_id: \"{frame_id}\"\n    pose:\n      position: {{x: {}, y: {}, z: {}}}\n      orientation: {{x: 0.0, y: 0.0, z: 0.0, w: 1.0}}\n",
            duration(r[0]),
            yaml_float(r[1]),
            yaml_float(r[2]),
            yaml_float(r[3])
        );
    }
    s
}

/// MAVLink commands and frames used by the plan.
const MAV_CMD_NAV_WAYPOINT: u32 = 16;
const MAV_CMD_DO_CHANGE_SPEED: u32 = 178;
const MAV_FRAME_MISSION: u32 = 2;
const MAV_FRAME_GLOBAL_RELATIVE_ALT: u32 = 3;
/// A new DO_CHANGE_SPEED item is written when the speed changes by more than this share.
const SPEED_CHANGE_SHARE: f64 = 0.02;
const EARTH_RADIUS_M: f64 = 6_378_137.0;

/// Latitude and longitude of the scene point `p` (an equirectangular map around `home`, exact
/// to well under a centimetre over a few kilometres).
pub fn geodetic(p: [f64; 3], home: &GeoOrigin) -> (f64, f64) {
    let lat = home.latitude + (p[1] / EARTH_RADIUS_M).to_degrees();
    let lon =
        home.longitude + (p[0] / (EARTH_RADIUS_M * home.latitude.to_radians().cos())).to_degrees();
    (lat, lon)
}

fn qgc_plan(wps: &[Waypoint], home: &GeoOrigin) -> serde_json::Value {
    let mut items = Vec::new();
    let mut item = |command: u32, frame: u32, params: serde_json::Value| {
        let id = items.len() + 1;
        items.push(serde_json::json!({
            "type": "SimpleItem", "autoContinue": true, "command": command,
            "doJumpId": id, "frame": frame, "params": params,
        }));
    };
    let mut speed = None::<f64>;
    for w in wps {
        if speed.is_none_or(|s| (w.speed - s).abs() > SPEED_CHANGE_SHARE * s.max(1e-6)) {
            // param1 1 = ground speed, param3 −1 = throttle unchanged.
            item(
                MAV_CMD_DO_CHANGE_SPEED,
                MAV_FRAME_MISSION,
                serde_json::json!([1, w.speed, -1, 0, 0, 0, 0]),
            );
            speed = Some(w.speed);
        }
        let (lat, lon) = geodetic(w.position, home);
        item(
            MAV_CMD_NAV_WAYPOINT,
            MAV_FRAME_GLOBAL_RELATIVE_ALT,
            serde_json::json!([0, 0, 0, null, lat, lon, w.position[2]]),
        );
    }
    let cruise = wps.iter().map(|w| w.speed).sum::<f64>() / wps.len() as f64;
    serde_json::json!({
        "fileType": "Plan",
        "version": 1,
        "groundStation": "latte",
        "mission": {
            "version": 2,
            "firmwareType": 12,
            "vehicleType": 2,
            "globalPlanAltitudeMode": 1,
            "cruiseSpeed": cruise,
            "hoverSpeed": cruise,
            "plannedHomePosition": [home.latitude, home.longitude, home.altitude],
            "items": items,
        },
        "geoFence": {"circles": [], "polygons": [], "version": 2},
        "rallyPoints": {"points": [], "version": 2},
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use yaml_rust2::YamlLoader;

    fn path() -> Vec<Waypoint> {
        Trajectory::from_rows([
            [0.0, 0.0, 1.0, 0.5],
            [1.0, 0.0, 1.0, 0.5],
            [1.0, 2.0, 1.5, 1.0],
            [2.0, 2.0, 1.5, 1.0],
        ])
        .waypoints
    }

    fn opts(format: ExportFormat) -> ExportOptions {
        ExportOptions {
            format,
            frame_id: "map".into(),
            home: DEFAULT_HOME,
        }
    }

    #[test]
    fn formats_by_file_name() {
        for (name, f) in [
            ("a.csv", ExportFormat::Csv),
            ("a.json", ExportFormat::Json),
            ("a.yaml", ExportFormat::Ros2Trajectory),
            ("a.path.yaml", ExportFormat::Ros2Path),
            ("a.plan", ExportFormat::QgcPlan),
        ] {
            assert_eq!(ExportFormat::from_path(Path::new(name)).unwrap(), f);
        }
        assert!(ExportFormat::from_path(Path::new("a.txt")).is_err());
    }

    #[test]
    fn ros2_trajectory_reads_back() {
        let wps = path();
        let times: Vec<f64> = rows(&wps).iter().map(|r| r[0]).collect();
        let text = render(&wps, &opts(ExportFormat::Ros2Trajectory)).unwrap();
        let doc = &YamlLoader::load_from_str(&text).unwrap()[0];
        assert_eq!(doc["header"]["frame_id"].as_str(), Some("map"));
        let points = doc["points"].as_vec().unwrap();
        assert_eq!(points.len(), wps.len());
        for ((p, w), t) in points.iter().zip(&wps).zip(&times) {
            let tr = &p["transforms"][0]["translation"];
            let got = [
                tr["x"].as_f64().unwrap(),
                tr["y"].as_f64().unwrap(),
                tr["z"].as_f64().unwrap(),
            ];
            assert_eq!(got, w.position);
            let lin = &p["velocities"][0]["linear"];
            let v = [
                lin["x"].as_f64().unwrap(),
                lin["y"].as_f64().unwrap(),
                lin["z"].as_f64().unwrap(),
            ];
            assert!((crate::trajectory::norm3(v) - w.speed).abs() < 1e-8);
            let d = &p["time_from_start"];
            let secs =
                d["sec"].as_i64().unwrap() as f64 + d["nanosec"].as_i64().unwrap() as f64 * 1e-9;
            assert!((secs - t).abs() < 1e-8, "{secs} vs {t}");
        }
        // 1 m at 0.5 m/s takes 2 s.
        assert!((times[1] - 2.0).abs() < 1e-12);
    }

    #[test]
    fn ros2_path_reads_back() {
        let wps = path();
        let text = render(&wps, &opts(ExportFormat::Ros2Path)).unwrap();
        let doc = &YamlLoader::load_from_str(&text).unwrap()[0];
        let poses = doc["poses"].as_vec().unwrap();
        assert_eq!(poses.len(), wps.len());
        let p = &poses[2]["pose"]["position"];
        assert_eq!(
            [
                p["x"].as_f64().unwrap(),
                p["y"].as_f64().unwrap(),
                p["z"].as_f64().unwrap()
            ],
            wps[2].position
        );
        assert_eq!(poses[1]["header"]["stamp"]["sec"].as_i64(), Some(2));
    }

    #[test]
    fn qgc_plan_reads_back() {
        let wps = path();
        let text = render(&wps, &opts(ExportFormat::QgcPlan)).unwrap();
        let plan: serde_json::Value = serde_json::from_str(&text).unwrap();
        assert_eq!(plan["fileType"], "Plan");
        let items = plan["mission"]["items"].as_array().unwrap();
        let waypoints: Vec<&serde_json::Value> = items
            .iter()
            .filter(|i| i["command"] == MAV_CMD_NAV_WAYPOINT)
            .collect();
        assert_eq!(waypoints.len(), wps.len());
        let speeds: Vec<f64> = items
            .iter()
            .filter(|i| i["command"] == MAV_CMD_DO_CHANGE_SPEED)
            .map(|i| i["params"][1].as_f64().unwrap())
            .collect();
        assert_eq!(
            speeds,
            vec![0.5, 1.0],
            "one speed item where the speed changes"
        );
        // 2 m north is 2 / R radians of latitude; altitude is relative to home.
        let third = &waypoints[2]["params"];
        let lat = third[4].as_f64().unwrap();
        assert!(((lat - DEFAULT_HOME.latitude).to_radians() * EARTH_RADIUS_M - 2.0).abs() < 1e-6);
        assert_eq!(third[6].as_f64(), Some(1.5));
        assert_eq!(waypoints[0]["frame"], MAV_FRAME_GLOBAL_RELATIVE_ALT);
        let ids: Vec<u64> = items
            .iter()
            .map(|i| i["doJumpId"].as_u64().unwrap())
            .collect();
        assert_eq!(ids, (1..=items.len() as u64).collect::<Vec<_>>());
    }

    #[test]
    fn yaml_numbers_always_read_as_floats() {
        for (v, text) in [
            (0.0, "0.0"),
            (2.0, "2.0"),
            (0.5, "0.5"),
            (1e-7, "0.0000001"),
            (-3.25, "-3.25"),
        ] {
            assert_eq!(yaml_float(v), text);
        }
    }

    #[test]
    fn csv_has_increasing_times() {
        let text = render(&path(), &opts(ExportFormat::Csv)).unwrap();
        let t: Vec<f64> = text
            .lines()
            .skip(1)
            .map(|l| l.split(',').next().unwrap().parse().unwrap())
            .collect();
        assert!(t.windows(2).all(|w| w[1] > w[0]));
    }
}
