//! Amounts typed in a command ("5 cm to the left", "20 % slower near the bottle") set the size
//! of the change, for both engines, measured on the final path after the constraints.

mod common;

use std::sync::Arc;

use common::*;
use latte_core::constraints::Admissible;
use latte_core::model::LoadedModel;
use latte_core::pipeline::{Edit, EditRequest, Engine, Pipeline};
use latte_core::scene::Scene;
use latte_core::trajectory::{Waypoint, distance3};

fn pipeline() -> Pipeline {
    Pipeline::new(encoder(), Some(Arc::new(LoadedModel::builtin().unwrap()))).unwrap()
}

fn edit(p: &Pipeline, scene: &Scene, command: &str, engine: Engine) -> Edit {
    p.edit(&EditRequest {
        engine,
        ..EditRequest::new(scene, command)
    })
    .unwrap()
}

/// The largest move along `axis` times `sign`, measured here from the waypoints.
fn largest_shift(e: &Edit, axis: usize, sign: f64) -> f64 {
    e.original
        .waypoints
        .iter()
        .zip(&e.modified.waypoints)
        .map(|(a, b)| sign * (b.position[axis] - a.position[axis]))
        .fold(0.0, f64::max)
}

/// The least distance of a path to the surface of the scene's object `name`.
fn least_distance(scene: &Scene, name: &str, path: &[Waypoint]) -> f64 {
    let i = scene.objects.iter().position(|o| o.name == name).unwrap();
    let region = Admissible::from_scene(scene);
    path.iter()
        .map(|w| region.surface_distance(i, w.position))
        .fold(f64::INFINITY, f64::min)
}

/// Surface distance of each waypoint of `e`'s final path minus the original's.
fn distance_changes(scene: &Scene, name: &str, e: &Edit) -> Vec<f64> {
    let i = scene.objects.iter().position(|o| o.name == name).unwrap();
    let region = Admissible::from_scene(scene);
    e.original
        .waypoints
        .iter()
        .zip(&e.modified.waypoints)
        .map(|(a, b)| {
            region.surface_distance(i, b.position) - region.surface_distance(i, a.position)
        })
        .collect()
}

fn largest_gain(scene: &Scene, name: &str, e: &Edit) -> f64 {
    distance_changes(scene, name, e)
        .into_iter()
        .fold(0.0, f64::max)
}

fn least_change(scene: &Scene, name: &str, e: &Edit) -> f64 {
    distance_changes(scene, name, e)
        .into_iter()
        .fold(0.0, f64::min)
}

/// Speed at the original waypoint nearest `name`, modified over original.
fn speed_ratio_near(scene: &Scene, name: &str, e: &Edit) -> f64 {
    let p = scene
        .objects
        .iter()
        .find(|o| o.name == name)
        .unwrap()
        .position;
    let i = (0..e.original.len())
        .min_by(|&a, &b| {
            distance3(e.original.waypoints[a].position, p)
                .total_cmp(&distance3(e.original.waypoints[b].position, p))
        })
        .unwrap();
    e.modified.waypoints[i].speed / e.original.waypoints[i].speed
}

fn mean_speed(path: &[Waypoint]) -> f64 {
    path.iter().map(|w| w.speed).sum::<f64>() / path.len() as f64
}

fn near(value: f64, wanted: f64, share: f64) -> bool {
    (value - wanted).abs() <= share * wanted.abs()
}

#[test]
fn a_shift_by_an_amount_moves_the_path_that_far() {
    let p = pipeline();
    let scene = scene("tabletop");
    for engine in [Engine::Field, Engine::Model] {
        let small = edit(&p, &scene, "move 2 cm to the left", engine);
        let large = edit(&p, &scene, "shift the path 6cm left", engine);
        let (s, l) = (
            largest_shift(&small, 0, -1.0),
            largest_shift(&large, 0, -1.0),
        );
        assert!(near(s, 0.02, 0.1), "{engine:?}: 2 cm moved {s}");
        assert!(near(l, 0.06, 0.1), "{engine:?}: 6 cm moved {l}");
        let amount = large.amount.as_ref().expect("an amount");
        assert!(amount.met, "{amount:?}");
        let understood = large.understood().unwrap();
        assert!(understood.contains("amount: shift 6.0 cm"), "{understood}");
        let up = edit(&p, &scene, "raise the path by 4 cm", engine);
        let u = largest_shift(&up, 2, 1.0);
        assert!(near(u, 0.04, 0.1), "{engine:?}: 4 cm up moved {u}");
    }
}

#[test]
fn a_distance_amount_changes_the_clearance_by_that_much() {
    let p = pipeline();
    let scene = scene("tabletop");
    for engine in [Engine::Field, Engine::Model] {
        // Where the path moves most, it is 5 cm further from the laptop's surface.
        let e = edit(
            &p,
            &scene,
            "add 5 cm of clearance around the laptop",
            engine,
        );
        let gain = largest_gain(&scene, "laptop", &e);
        assert!(
            near(gain, 0.05, 0.2),
            "{engine:?}: {gain}; {:?}",
            e.warnings
        );
        let closer = edit(&p, &scene, "go 3 cm closer to the laptop", engine);
        let gain = largest_gain(&scene, "laptop", &closer);
        assert!(gain < 1e-9, "{engine:?}: moved away by {gain}");
        let loss = -least_change(&scene, "laptop", &closer);
        assert!(
            near(loss, 0.03, 0.2),
            "{engine:?}: {loss}; {:?}",
            closer.warnings
        );
        // A distance to keep: the path's least distance becomes it.
        let keep = edit(&p, &scene, "stay 14 cm from the laptop", engine);
        let least = least_distance(&scene, "laptop", &keep.modified.waypoints);
        assert!(
            near(least, 0.14, 0.2),
            "{engine:?}: least {least}; {:?}",
            keep.warnings
        );
        // A distance to keep that the path already keeps changes nothing, and says so.
        let kept = edit(
            &p,
            &scene,
            "keep at least 1 cm away from the laptop",
            engine,
        );
        assert_eq!(kept.modified.waypoints, kept.original.waypoints);
        assert!(
            kept.warnings.iter().any(|w| w.contains("already keeps")),
            "{:?}",
            kept.warnings
        );
        // "At least", with no word for which way, is a floor: never closer.
        let floor = edit(&p, &scene, "stay at least 1 cm from the laptop", engine);
        assert_eq!(floor.modified.waypoints, floor.original.waypoints);
        assert!(
            floor.warnings.iter().any(|w| w.contains("already keeps")),
            "{engine:?}: {:?}",
            floor.warnings
        );
    }
}

#[test]
fn a_speed_amount_sets_the_speed() {
    let p = pipeline();
    let scene = scene("tabletop");
    for engine in [Engine::Field, Engine::Model] {
        let e = edit(&p, &scene, "go 50% slower near the bottle", engine);
        let r = speed_ratio_near(&scene, "bottle", &e);
        assert!(near(r, 0.5, 0.1), "{engine:?}: ratio {r}; {:?}", e.warnings);
        // "half speed" is read as slower, and halves the mean speed.
        let half = edit(&p, &scene, "run it at half speed", engine);
        let ratio = mean_speed(&half.modified.waypoints) / mean_speed(&half.original.waypoints);
        assert!(near(ratio, 0.5, 0.1), "{engine:?}: half speed gave {ratio}");
    }
}

#[test]
fn an_amount_that_cannot_be_met_or_does_not_fit_is_reported() {
    let p = pipeline();
    let scene = scene("tabletop");
    let far = edit(&p, &scene, "raise the path by 3 m", Engine::Field);
    let amount = far.amount.as_ref().expect("an amount");
    assert!(!amount.met);
    assert!(
        far.warnings.iter().any(|w| w.contains("allow only")),
        "{:?}",
        far.warnings
    );
    // Every waypoint is still inside the workspace.
    assert!(
        far.modified
            .waypoints
            .iter()
            .all(|w| w.position[2] <= scene.workspace.max[2] + 1e-9)
    );
    // A distance in a report is the state reported: "within an inch" asks for further, not for
    // an inch.
    let report = edit(
        &p,
        &scene,
        "you were within an inch of the laptop",
        Engine::Field,
    );
    assert!(report.amount.is_none(), "{:?}", report.amount);
    let laptop = scene
        .objects
        .iter()
        .find(|o| o.name == "laptop")
        .unwrap()
        .position;
    assert!(moved_as_asked(
        Effect::Further,
        &report.original.waypoints,
        &report.modified.waypoints,
        Some(laptop)
    ));
    let odd = edit(&p, &scene, "go 5 cm slower", Engine::Field);
    assert!(odd.amount.is_none());
    assert!(
        odd.warnings.iter().any(|w| w.contains("is no amount of")),
        "{:?}",
        odd.warnings
    );
}

#[test]
fn latte_apply_reports_the_amount() {
    let path = out_dir("amounts").join("right-3cm.json");
    run_ok(
        apply_field(
            "move 3 cm to the right",
            &root().join("scenes/tabletop.ron"),
        )
        .arg("--out")
        .arg(&path),
    );
    let report: serde_json::Value = serde_json::from_slice(&std::fs::read(&path).unwrap()).unwrap();
    let amount = &report["amount"];
    assert_eq!(amount["target"]["kind"], "shift", "{report}");
    assert!((amount["target"]["metres"].as_f64().unwrap() - 0.03).abs() < 1e-9);
    assert_eq!(amount["met"], true);
    assert!((amount["achieved"].as_f64().unwrap() - 0.03).abs() < 0.006);
}
