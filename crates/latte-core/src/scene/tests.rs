use super::*;

const GOOD: &str = r#"(
    name: "t",
    objects: [
        (name: "cup", position: (0.1, 0.2, 0.05), shape: Cylinder(radius: 0.04, half_height: 0.05)),
        (name: "ball", position: (0.3, 0.0, 0.1), shape: Sphere(radius: 0.1), color: Some((1.0, 0.0, 0.0))),
    ],
    trajectory: Waypoints([(0.0, 0.0, 0.2, 0.1), (0.5, 0.1, 0.2, 0.2), (0.6, 0.4, 0.3, 0.1)]),
    workspace: (min: (-1.0, -1.0, 0.0), max: (1.0, 1.0, 1.0)),
    platform: Manipulator(base: (0.0, 0.0, 0.0), reach: 1.0),
)"#;

fn err(text: &str) -> String {
    Scene::parse(text, Path::new("bad.ron"))
        .expect_err("should be rejected")
        .to_string()
}

#[test]
fn good_scene_parses_with_defaults() {
    let s = Scene::parse(GOOD, Path::new("good.ron")).unwrap();
    assert_eq!(s.objects.len(), 2);
    assert_eq!(s.clearance, 0.02);
    assert_eq!(s.trajectory().len(), 3);
}

#[test]
fn malformed_scenes_name_field_and_location() {
    let cases: Vec<(String, &str, &str)> = vec![
        (
            GOOD.replace("(0.1, 0.2, 0.05)", "(inf, 0.2, 0.05)"),
            "objects[0].position",
            "finite",
        ),
        (
            GOOD.replace("radius: 0.1)", "radius: -0.1)"),
            "objects[1].shape.Sphere.radius",
            "positive",
        ),
        (
            GOOD.replace("name: \"ball\"", "name: \"cup\""),
            "objects",
            "duplicate object name",
        ),
        (
            GOOD.replace("Sphere(radius: 0.1)", "Cone(radius: 0.1)"),
            "objects[1].shape",
            "Cone",
        ),
        (
            GOOD.replace(
                "Waypoints([(0.0, 0.0, 0.2, 0.1), (0.5, 0.1, 0.2, 0.2), (0.6, 0.4, 0.3, 0.1)])",
                "Waypoints([(0.0, 0.0, 0.2, 0.1)])",
            ),
            "trajectory",
            "at least 2 waypoints",
        ),
        (
            GOOD.replace("reach: 1.0", "reach: \"far\""),
            "platform.Manipulator.reach",
            "Expected float",
        ),
        (GOOD[..GOOD.len() / 2].to_string(), "", ""),
        (
            GOOD.replace("(0.5, 0.1, 0.2, 0.2)", "(0.5, 0.1, 0.2, NaN)"),
            "trajectory",
            "non-finite",
        ),
        (
            GOOD.replace("half_height: 0.05", "half_height: 0.05, height: 2.0"),
            "objects[0].shape",
            "height",
        ),
        (
            GOOD.replace(
                "    platform: Manipulator(base: (0.0, 0.0, 0.0), reach: 1.0),\n",
                "",
            ),
            "",
            "platform",
        ),
    ];
    for (text, field, words) in cases {
        let msg = err(&text);
        eprintln!("{msg}");
        assert!(msg.starts_with("bad.ron:"), "no file: {msg}");
        let loc = msg.split(':').nth(1).unwrap_or("");
        assert!(loc.parse::<usize>().is_ok(), "no line number: {msg}");
        assert!(msg.contains(field), "field {field} not named: {msg}");
        assert!(msg.contains(words), "'{words}' not said: {msg}");
    }
}

#[test]
fn json_scenes_are_accepted_and_located() {
    let s = Scene::parse(GOOD, Path::new("good.ron")).unwrap();
    let json = s.to_text(Path::new("x.json"));
    assert_eq!(
        Scene::parse(&json, Path::new("x.json"))
            .unwrap()
            .objects
            .len(),
        2
    );
    let broken = json.replace("\"radius\": 0.1", "\"radius\": -0.1");
    let msg = Scene::parse(&broken, Path::new("x.json"))
        .unwrap_err()
        .to_string();
    assert!(
        msg.starts_with("x.json:") && msg.contains("objects[1].shape"),
        "{msg}"
    );
}

#[test]
fn workspace_must_be_a_box() {
    let msg = err(&GOOD.replace("max: (1.0, 1.0, 1.0)", "max: (1.0, -2.0, 1.0)"));
    assert!(msg.contains("workspace"), "{msg}");
}

#[test]
fn missing_image_is_a_warning() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("s.ron");
    std::fs::write(
        &path,
        GOOD.replace("color: Some((1.0, 0.0, 0.0))", "image: Some(\"ball.png\")"),
    )
    .unwrap();
    let loaded = Scene::load(&path).unwrap();
    assert_eq!(loaded.warnings.len(), 1);
    assert!(loaded.warnings[0].contains("ball.png"));
}

#[test]
fn save_is_atomic_and_round_trips_exactly() {
    let dir = tempfile::tempdir().unwrap();
    let s = Scene::parse(GOOD, Path::new("good.ron")).unwrap();
    for name in ["a.ron", "a.json"] {
        let path = dir.path().join(name);
        s.save(&path).unwrap();
        let back = Scene::load(&path).unwrap().scene;
        assert_eq!(back, s, "{name}");
    }
    let leftovers: Vec<_> = std::fs::read_dir(dir.path())
        .unwrap()
        .filter_map(|e| e.ok())
        .filter(|e| e.file_name().to_string_lossy().contains("tmp"))
        .collect();
    assert!(leftovers.is_empty());
}

#[test]
fn shipped_scenes_load() {
    let dir = scenes_dir();
    let mut n = 0;
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        if !path.extension().is_some_and(|e| e == "ron" || e == "json") {
            continue;
        }
        let loaded = Scene::load(&path).unwrap_or_else(|e| panic!("{e}"));
        assert!(loaded.scene.trajectory().len() >= 2);
        assert!(loaded.warnings.is_empty(), "{:?}", loaded.warnings);
        n += 1;
    }
    assert!(n >= 4);
    for name in ["tabletop", "room", "floor", "kitchen"] {
        let s = Scene::load(&scenes_dir().join(format!("{name}.ron")))
            .unwrap()
            .scene;
        let k = crate::constraints::Admissible::from_scene(&s);
        let t = s.trajectory();
        for (i, w) in t.waypoints.iter().enumerate() {
            assert!(
                k.waypoint_ok(w),
                "{name}: original waypoint {i} {w:?}: {:?}",
                k.position_violations(w.position)
            );
        }
        for w in t.waypoints.windows(2) {
            assert!(
                k.segment_clear(w[0].position, w[1].position),
                "{name}: segment crosses an obstacle"
            );
        }
    }
    let kitchen = Scene::load(&scenes_dir().join("kitchen.ron")).unwrap();
    assert!(kitchen.scene.objects.len() >= 12);
}

/// The shipped scenes, at the workspace root.
fn scenes_dir() -> std::path::PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenes")
}

#[test]
fn the_builtin_default_scene_is_the_shipped_tabletop() {
    let shipped = Scene::load(&scenes_dir().join(DEFAULT_SCENE_FILE))
        .unwrap()
        .scene;
    let builtin = Scene::parse(BUILTIN_TABLETOP, Path::new(DEFAULT_SCENE_FILE)).unwrap();
    assert_eq!(builtin, shipped);
}
