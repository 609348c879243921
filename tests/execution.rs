//! Output a robot can run, over the shipped scenes and a command of every change type, with
//! both engines: no kink at the start, even spacing, no stall before the goal, acceleration and
//! jerk within the scene's limits, and every waypoint and segment still admissible.

mod common;

use common::*;
use latte_core::constraints::Admissible;
use latte_core::execution::{peak_acceleration_and_jerk, segment_ratio, sharpest_turn_deg};
use latte_core::model::LoadedModel;
use latte_core::pipeline::{EditRequest, Engine, Pipeline};

#[test]
fn every_edit_is_smooth_evenly_spaced_and_within_the_limits() {
    let model = std::sync::Arc::new(LoadedModel::builtin().unwrap());
    let pipeline = Pipeline::new(encoder(), Some(model)).unwrap();
    let (mut runs, mut worst_turn, mut worst_ratio) = (0, 0.0f64, 0.0f64);
    for name in ["tabletop", "room", "floor", "kitchen"] {
        let scene = scene(name);
        let region = Admissible::from_scene(&scene);
        let object = &scene.objects[scene.objects.len() / 2].name;
        for template in latte_core::execution::COMMANDS_OF_EVERY_CHANGE {
            let command = template.replace("{obj}", object);
            for engine in [Engine::Model, Engine::Field] {
                let edit = pipeline
                    .edit(&EditRequest {
                        engine,
                        ..EditRequest::new(&scene, &command)
                    })
                    .unwrap();
                let what = format!("{name}: {command:?} ({engine:?})");
                let (o, m) = (&edit.original, &edit.modified);
                let (turn_o, turn_m) = (sharpest_turn_deg(o), sharpest_turn_deg(m));
                assert!(
                    turn_m <= 1.5 * turn_o + 10.0,
                    "{what}: sharpest turn {turn_o:.1}° → {turn_m:.1}° (engine output {:.1}°, adjusted {:?})",
                    sharpest_turn_deg(&edit.predicted),
                    edit.adjusted
                );
                let (ratio_o, ratio_m) = (segment_ratio(o), segment_ratio(m));
                assert!(
                    ratio_m <= 2.0 * ratio_o,
                    "{what}: segment ratio {ratio_o:.2} → {ratio_m:.2}"
                );
                let limits = scene.limits(o);
                let n = m.len();
                for (i, w) in m.waypoints.iter().enumerate().take(n - 1).skip(1) {
                    let floor = limits.speed_floor.min(o.waypoints[i].speed);
                    assert!(
                        w.speed >= floor - 1e-12,
                        "{what}: waypoint {i} at {} m/s",
                        w.speed
                    );
                    assert!(region.waypoint_ok(w), "{what}: waypoint {i} outside K");
                }
                for s in m.waypoints.windows(2) {
                    assert!(region.segment_clear(s[0].position, s[1].position), "{what}");
                }
                let (a, j) = peak_acceleration_and_jerk(m);
                assert!(
                    a <= limits.max_acceleration.unwrap() + 1e-9,
                    "{what}: acceleration {a}"
                );
                assert!(j <= limits.max_jerk.unwrap() * 1.001, "{what}: jerk {j}");
                assert_eq!(edit.feasibility.len(), n);
                assert!(
                    edit.feasibility.windows(2).all(|f| f[1].time > f[0].time),
                    "{what}"
                );
                worst_turn = worst_turn.max(turn_m - 1.5 * turn_o);
                worst_ratio = worst_ratio.max(ratio_m / ratio_o);
                runs += 1;
            }
        }
    }
    println!(
        "{runs} runs: sharpest turn at most 1.5×original {worst_turn:+.1}°, segment ratio at most {worst_ratio:.2}× the original's"
    );
}

/// A taught path often brushes an object closer than the clearance: edits still reshape it
/// (its waypoints there go nowhere deeper into the clearance, the rest are not held back), and
/// "closer" to that object says why it cannot be done.
#[test]
fn a_path_taught_inside_a_clearance_still_follows_edits_and_goes_no_deeper() {
    let model = std::sync::Arc::new(LoadedModel::builtin().unwrap());
    let pipeline = Pipeline::new(encoder(), Some(model)).unwrap();
    let mut scene = scene("tabletop");
    // A small ball just under the middle of the path, inside its clearance.
    let original = scene.trajectory();
    let mid = original.waypoints[original.len() / 2].position;
    let radius = 0.02;
    scene.objects[0].shape = latte_core::scene::Shape::Sphere { radius };
    scene.objects[0].position = [mid[0], mid[1], mid[2] - radius - 0.5 * scene.clearance];
    let name = scene.objects[0].name.clone();
    let ball = scene.objects[0].position;
    let region = Admissible::from_scene(&scene);
    assert!(!region.waypoint_ok(&original.waypoints[original.len() / 2]));
    let gap = |t: &latte_core::trajectory::Trajectory| {
        t.waypoints
            .iter()
            .map(|w| latte_core::trajectory::distance3(w.position, ball))
            .fold(f64::INFINITY, f64::min)
    };
    for engine in [Engine::Model, Engine::Field] {
        for (command, up) in [("go higher", true), ("go lower", false)] {
            let edit = pipeline
                .edit(&EditRequest {
                    engine,
                    ..EditRequest::new(&scene, command)
                })
                .unwrap();
            let (o, m) = (&edit.original, &edit.modified);
            let rise = m.waypoints.iter().map(|w| w.position[2]).sum::<f64>()
                - o.waypoints.iter().map(|w| w.position[2]).sum::<f64>();
            let what = format!("{command:?} ({engine:?}): {:?}", edit.warnings);
            assert!(if up { rise > 0.0 } else { rise < 0.0 }, "{what}");
            // Up, away from the ball, the stretch over it moves too and holds nothing back;
            // down, it stays and its neighbours blend into it.
            assert!(
                !up || edit.adjusted.len() < o.len() / 4,
                "{what}: {} of {} held back",
                edit.adjusted.len(),
                o.len()
            );
            assert!(gap(m) >= gap(o) - 1e-4, "{what}: {} -> {}", gap(o), gap(m));
            assert!(
                edit.warnings
                    .iter()
                    .any(|w| w.contains(&format!("within the clearance of the {name}"))),
                "{what}"
            );
        }
        let closer = pipeline
            .edit(&EditRequest {
                engine,
                ..EditRequest::new(&scene, &format!("stay closer to the {name}"))
            })
            .unwrap();
        assert!(gap(&closer.modified) >= gap(&closer.original) - 1e-4);
        assert!(
            closer
                .warnings
                .iter()
                .any(|w| w.contains("so it cannot come closer")),
            "{engine:?}: {:?}",
            closer.warnings
        );
    }
}

/// `latte apply --export` writes what real controllers read, and the report says what each
/// waypoint asks of the robot.
#[test]
fn apply_exports_for_controllers_and_reports_feasibility() {
    encoder();
    let dir = out_dir("exports");
    let scene = root().join("scenes/room.ron");
    let apply = |export: &std::path::Path, extra: &[&str]| {
        let out = run_ok(
            apply_field("go higher", &scene)
                .arg("--export")
                .arg(export)
                .args(extra),
        );
        serde_json::from_slice::<serde_json::Value>(&out.stdout).unwrap()
    };
    let plan = dir.join("room.plan");
    let report = apply(&plan, &["--home", "47.0,8.0,500"]);
    let modified = report["modified"].as_array().unwrap();
    let feasibility = report["feasibility"].as_array().unwrap();
    assert_eq!(feasibility.len(), modified.len());
    for f in feasibility {
        for key in ["time", "speed", "acceleration", "clearance", "limit"] {
            assert!(f.get(key).is_some(), "{key} missing: {f}");
        }
    }
    let plan: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&plan).unwrap()).unwrap();
    assert_eq!(plan["mission"]["plannedHomePosition"][0], 47.0);
    let items = plan["mission"]["items"].as_array().unwrap();
    let waypoints: Vec<_> = items.iter().filter(|i| i["command"] == 16).collect();
    assert_eq!(waypoints.len(), modified.len());
    let last = &waypoints[waypoints.len() - 1]["params"];
    assert_eq!(last[6].as_f64(), modified[modified.len() - 1][2].as_f64());

    let yaml = dir.join("room.yaml");
    apply(&yaml, &[]);
    let doc = &yaml_rust2::YamlLoader::load_from_str(&std::fs::read_to_string(&yaml).unwrap())
        .unwrap()[0];
    let points = doc["points"].as_vec().unwrap();
    assert_eq!(points.len(), modified.len());
    let t = |p: &yaml_rust2::Yaml| {
        p["time_from_start"]["sec"].as_i64().unwrap() as f64
            + p["time_from_start"]["nanosec"].as_i64().unwrap() as f64 * 1e-9
    };
    assert!(
        points.windows(2).all(|w| t(&w[1]) > t(&w[0])),
        "time must increase"
    );
    let last_time = feasibility[feasibility.len() - 1]["time"].as_f64().unwrap();
    assert!((t(&points[points.len() - 1]) - last_time).abs() < 1e-6);
    // A file name that names no format needs --export-format.
    let odd = dir.join("room.traj");
    let out = apply_field("go higher", &scene)
        .arg("--export")
        .arg(&odd)
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(1));
    apply(&odd, &["--export-format", "ros2-path"]);
    assert!(std::fs::read_to_string(&odd).unwrap().contains("poses:"));
}
