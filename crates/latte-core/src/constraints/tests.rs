use super::*;
use crate::scene::{SceneObject, TrajectorySpec};
use proptest::prelude::*;

fn scene(objects: Vec<SceneObject>, platform: Platform) -> Scene {
    Scene {
        name: "t".into(),
        objects,
        trajectory: TrajectorySpec::Waypoints(vec![
            Waypoint::default(),
            Waypoint::new([1.0, 0.0, 0.0], 0.0),
        ]),
        workspace: Workspace {
            min: [-1.0, -1.0, 0.0],
            max: [1.0, 1.0, 1.0],
        },
        platform,
        clearance: 0.05,
        speed_limits: SpeedLimits {
            min: Some(0.0),
            max: 1.0,
            max_acceleration: None,
            max_jerk: None,
        },
        fixed: Default::default(),
        edits: vec![],
    }
}

fn object(name: &str, p: [f64; 3], shape: Shape) -> SceneObject {
    SceneObject {
        name: name.into(),
        position: p,
        shape,
        image: None,
        color: None,
    }
}

/// A drone's scene with one ball of radius 0.1 at `centre`.
fn ball_at(centre: [f64; 3]) -> Scene {
    scene(
        vec![object("ball", centre, Shape::Sphere { radius: 0.1 })],
        Platform::Drone { min_altitude: 0.0 },
    )
}

fn line(a: [f64; 3], b: [f64; 3], n: usize, v: f64) -> Trajectory {
    Trajectory::from_rows((0..n).map(|i| {
        let t = i as f64 / (n - 1) as f64;
        [
            a[0] + t * (b[0] - a[0]),
            a[1] + t * (b[1] - a[1]),
            a[2] + t * (b[2] - a[2]),
            v,
        ]
    }))
}

#[test]
fn prediction_through_an_obstacle_stops_at_its_clearance() {
    let s = scene(
        vec![object(
            "box",
            [0.0, 0.3, 0.5],
            Shape::Box {
                half_extents: [0.1, 0.1, 0.1],
            },
        )],
        Platform::Drone { min_altitude: 0.0 },
    );
    let k = Admissible::from_scene(&s);
    let original = line([-0.5, 0.0, 0.5], [0.5, 0.0, 0.5], 11, 0.5);
    let mut predicted = original.clone();
    for w in &mut predicted.waypoints[1..] {
        w.position[1] += 0.3; // straight into the box
    }
    let out = k.satisfy(&original, &predicted);
    assert_eq!(out.trajectory.waypoints[0], original.waypoints[0]);
    let mid = out.trajectory.waypoints[5].position;
    // Stopped in front of the box: box face at y = 0.2, clearance 0.05.
    assert!(mid[1] < 0.15 + 1e-3 && mid[1] > 0.1, "{mid:?}");
    assert!(out.adjusted.contains(&5));
    for w in &out.trajectory.waypoints {
        assert!(k.waypoint_ok(w), "{w:?}");
    }
}

#[test]
fn original_violations_are_kept_and_warned_once_per_stretch() {
    let s = ball_at([0.0, 0.0, 0.5]);
    let k = Admissible::from_scene(&s);
    let original = line([-0.5, 0.0, 0.5], [0.5, 0.0, 0.5], 11, 0.5);
    let out = k.satisfy(&original, &original);
    assert_eq!(out.trajectory.waypoints[5], original.waypoints[5]);
    let about: Vec<&String> = out
        .warnings
        .iter()
        .filter(|w| w.contains("within the clearance of the ball"))
        .collect();
    assert_eq!(about.len(), 1, "{:?}", out.warnings);
    assert!(about[0].contains("waypoints 4–6"), "{about:?}");
}

#[test]
fn a_waypoint_inside_a_clearance_moves_only_where_no_deeper_and_takes_the_new_speed() {
    // The path runs through the ball; waypoint 5 is at its centre. Lifting it (out of the
    // ball) is taken in full; pushing waypoint 4 toward the centre is refused; speeds follow
    // the edit, within the limits.
    let s = ball_at([0.0, 0.0, 0.5]);
    let k = Admissible::from_scene(&s);
    let original = line([-0.5, 0.0, 0.5], [0.5, 0.0, 0.5], 11, 0.5);
    let mut predicted = original.clone();
    for (i, dz) in [(4, 0.04), (5, 0.05), (6, 0.04)] {
        predicted.waypoints[i].position[2] += dz;
    }
    predicted.waypoints[5].speed = 0.2;
    predicted.waypoints[6].speed = -1.0;
    let out = k.satisfy(&original, &predicted);
    let w = out.trajectory.waypoints[5];
    assert_eq!(w.position, predicted.waypoints[5].position);
    assert_eq!(w.speed, 0.2);
    // A speed past the limits is clamped there too (the minimum is 0).
    assert_eq!(out.trajectory.waypoints[6].speed, 0.0);

    let mut deeper = original.clone();
    deeper.waypoints[4].position[0] += 0.08;
    let out = k.satisfy(&original, &deeper);
    assert_eq!(out.trajectory.waypoints[4], original.waypoints[4]);
    assert!(out.adjusted.contains(&4));
}

#[test]
fn a_path_that_starts_inside_a_clearance_still_shifts_elsewhere() {
    // One waypoint of a long path grazes the ball's clearance: a shift sideways (along the
    // ball's surface, no deeper) still moves the whole path, that waypoint included.
    let s = ball_at([0.0, 0.14, 0.5]);
    let k = Admissible::from_scene(&s);
    let original = line([-0.9, 0.0, 0.5], [0.9, 0.0, 0.5], 19, 0.5);
    assert!(
        !k.position_violations(original.waypoints[9].position)
            .is_empty()
    );
    let mut predicted = original.clone();
    for w in &mut predicted.waypoints[1..] {
        w.position[1] -= 0.05;
    }
    let out = k.satisfy(&original, &predicted);
    for i in 1..original.len() {
        let moved = original.waypoints[i].position[1] - out.trajectory.waypoints[i].position[1];
        assert!(
            moved > 0.049,
            "waypoint {i} moved {moved}: {:?}",
            out.warnings
        );
    }
}

#[test]
fn speed_is_clamped_to_the_limits() {
    let s = scene(vec![], Platform::Drone { min_altitude: 0.0 });
    let k = Admissible::from_scene(&s);
    let original = line([-0.5, 0.0, 0.5], [0.5, 0.0, 0.5], 5, 0.5);
    let mut predicted = original.clone();
    predicted.waypoints[2].speed = 3.0;
    let out = k.satisfy(&original, &predicted);
    assert_eq!(out.trajectory.waypoints[2].speed, 1.0);
    assert_eq!(out.adjusted, vec![2]);
}

/// A travel that grazes the rounded rim of an inflated cylinder passes the segment test while
/// points on it are inside by the exact point test: every output waypoint is checked, not
/// assumed admissible because its travel was (found by `outputs_are_always_admissible`).
#[test]
fn a_travel_grazing_a_rounded_rim_still_ends_admissible() {
    let s = scene(
        vec![object(
            "o0",
            [0.2679343070957166, -0.3917087696328816, 0.6491918499714281],
            Shape::Cylinder {
                radius: 0.14469303599168062,
                half_height: 0.08460488767233341,
            },
        )],
        Platform::Manipulator {
            base: [0.0, 0.0, 0.0],
            reach: 1.35,
        },
    );
    let k = Admissible::from_scene(&s);
    let original = line(
        [-0.2512404585383421, -0.654103272874881, 0.35],
        [
            0.09583843121589858,
            -0.30111108375639034,
            0.5297651265068819,
        ],
        20,
        0.5,
    );
    let mut predicted = original.clone();
    for w in &mut predicted.waypoints {
        w.speed = 0.0;
    }
    for (i, p) in [
        (
            16,
            [0.4126850343392301, -0.3568466925645731, 0.8255364567408696],
        ),
        (
            17,
            [0.05930381124176798, -0.3382681562951788, 0.873696718900884],
        ),
        (
            18,
            [
                0.37360583014407034,
                -0.3196896200257846,
                0.31757386337260185,
            ],
        ),
        (
            19,
            [
                0.27593667560331236,
                -0.02789781548917203,
                0.7644520896277622,
            ],
        ),
    ] {
        predicted.waypoints[i].position = p;
    }
    let out = k.satisfy(&original, &predicted);
    for (i, w) in out.trajectory.waypoints.iter().enumerate() {
        assert!(
            k.waypoint_ok(w),
            "waypoint {i} {w:?}: {:?}",
            k.position_violations(w.position)
        );
    }
    for w in out.trajectory.waypoints.windows(2) {
        assert!(k.segment_clear(w[0].position, w[1].position));
    }
    // Held back, not thrown away: the last waypoint still moves toward the prediction.
    assert!(out.alphas[19] > 0.0, "{:?}", out.alphas);
}

fn arb_shape() -> impl Strategy<Value = Shape> {
    prop_oneof![
        (0.02..0.15f64).prop_map(|radius| Shape::Sphere { radius }),
        (0.02..0.15f64, 0.02..0.15f64, 0.02..0.15f64).prop_map(|(a, b, c)| Shape::Box {
            half_extents: [a, b, c]
        }),
        (0.02..0.15f64, 0.02..0.15f64).prop_map(|(radius, half_height)| Shape::Cylinder {
            radius,
            half_height
        }),
    ]
}

fn arb_platform() -> impl Strategy<Value = Platform> {
    prop_oneof![
        Just(Platform::Manipulator {
            base: [0.0, 0.0, 0.0],
            reach: 1.35
        }),
        (0.0..0.3f64).prop_map(|min_altitude| Platform::Drone { min_altitude }),
        (0.3..0.7f64).prop_map(|height| Platform::Ground { height }),
    ]
}

prop_compose! {
    /// A scene, an original path through it and a noisy prediction; with `clear_start` only
    /// the objects the original path keeps clear of.
    fn arb_case_with(clear_start: bool)(
        platform in arb_platform(),
        objs in prop::collection::vec(((-0.9..0.9f64, -0.9..0.9f64, 0.1..0.9f64), arb_shape()), 0..12),
        a in (-0.8..0.8f64, -0.8..0.8f64, 0.35..0.65f64),
        b in (-0.8..0.8f64, -0.8..0.8f64, 0.35..0.65f64),
        noise in prop::collection::vec((-0.4..0.4f64, -0.4..0.4f64, -0.4..0.4f64, -0.5..1.5f64), 20),
    ) -> (Scene, Trajectory, Trajectory) {
        let mut original = line([a.0, a.1, a.2], [b.0, b.1, b.2], 20, 0.5);
        if let Platform::Ground { height } = platform {
            for w in &mut original.waypoints { w.position[2] = height; }
        }
        let objects: Vec<SceneObject> = objs.iter().enumerate().map(|(i, (p, s))| object(&format!("o{i}"), [p.0, p.1, p.2], *s)).collect();
        let mut s = scene(objects, platform);
        // Keep only objects the original path is clear of, where asked.
        let all = s.objects.clone();
        s.objects.clear();
        for o in all {
            if !clear_start {
                s.objects.push(o);
                continue;
            }
            s.objects.push(o);
            let k = Admissible::from_scene(&s);
            let ok = original.waypoints.iter().all(|w| k.waypoint_ok(w))
                && original.waypoints.windows(2).all(|w| k.segment_clear(w[0].position, w[1].position));
            if !ok { s.objects.pop(); }
        }
        let predicted = Trajectory::new(original.waypoints.iter().zip(&noise).map(|(w, n)| Waypoint::new([w.position[0] + n.0, w.position[1] + n.1, w.position[2] + n.2], n.3)).collect());
        (s, original, predicted)
    }
}

fn arb_case() -> impl Strategy<Value = (Scene, Trajectory, Trajectory)> {
    arb_case_with(true)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(200))]
    #[test]
    fn outputs_never_go_deeper_than_an_inadmissible_original((s, original, predicted) in arb_case_with(false)) {
        let k = Admissible::from_scene(&s);
        let out = k.satisfy(&original, &predicted);
        for (o, w) in original.waypoints.iter().zip(&out.trajectory.waypoints) {
            let breach = k.breach(o.position);
            if breach.is_empty() {
                prop_assert!(k.position_violations(w.position).is_empty(), "{:?} -> {:?}: {:?}", o, w, k.position_violations(w.position));
            } else {
                prop_assert!(k.no_deeper(w.position, &breach), "{:?} -> {:?}: {:?} was {:?}", o, w, k.breach(w.position), breach);
            }
        }
        for (o, w) in original.waypoints.windows(2).zip(out.trajectory.waypoints.windows(2)) {
            let (a, b) = (o[0].position, o[1].position);
            let crossed: Vec<(usize, f64)> = k.crossed(a, b).into_iter().map(|i| (i, k.segment_depth(i, a, b))).collect();
            prop_assert!(k.segment_no_deeper(w[0].position, w[1].position, &crossed), "segment {:?} -> {:?}", o, w);
        }
    }

    #[test]
    fn outputs_are_always_admissible((s, original, predicted) in arb_case()) {
        let k = Admissible::from_scene(&s);
        let out = k.satisfy(&original, &predicted);
        prop_assert_eq!(out.trajectory.waypoints[0], original.waypoints[0]);
        for w in &out.trajectory.waypoints {
            prop_assert!(k.waypoint_ok(w), "waypoint {:?} not admissible: {:?}", w, k.position_violations(w.position));
            if let Platform::Ground { height } = s.platform {
                prop_assert!((w.position[2] - height).abs() < 1e-12);
            }
        }
        for w in out.trajectory.waypoints.windows(2) {
            prop_assert!(k.segment_clear(w[0].position, w[1].position));
        }
    }

    #[test]
    fn admissible_predictions_are_kept((s, original, predicted) in arb_case()) {
        let mut s = s;
        s.objects.clear(); // K is convex: every admissible waypoint keeps alpha = 1
        let k = Admissible::from_scene(&s);
        let out = k.satisfy(&original, &predicted);
        // Steps vary smoothly along the path, so a waypoint is kept exactly when nothing near
        // it had to be held back: here, when every predicted waypoint is admissible.
        let placed: Vec<Waypoint> = predicted.waypoints.iter().map(|&w| {
            let mut p = w;
            if let Platform::Ground { height } = s.platform { p.position[2] = height; }
            p
        }).collect();
        if placed[1..].iter().all(|p| k.waypoint_ok(p)) {
            for i in 1..original.len() {
                prop_assert_eq!(out.alphas[i], 1.0);
                prop_assert_eq!(out.trajectory.waypoints[i], placed[i]);
            }
        }

    }
}

#[test]
fn fully_admissible_prediction_is_returned_unchanged() {
    let s = ball_at([0.0, 0.6, 0.5]);
    let k = Admissible::from_scene(&s);
    let original = line([-0.5, 0.0, 0.5], [0.5, 0.0, 0.5], 11, 0.5);
    let mut predicted = original.clone();
    for w in &mut predicted.waypoints[1..] {
        w.position[1] -= 0.1;
        w.speed = 0.7;
    }
    let out = k.satisfy(&original, &predicted);
    assert_eq!(out.trajectory.waypoints[1..], predicted.waypoints[1..]);
    assert!(out.adjusted.is_empty());
}

/// The same case moved by `offset` in x and y (workspace, objects, arm base, trajectories).
fn shifted(s: &Scene, t: &Trajectory, offset: f64) -> (Scene, Trajectory) {
    let mv = |p: [f64; 3]| [p[0] + offset, p[1] + offset, p[2]];
    let mut s = s.clone();
    s.workspace.min = mv(s.workspace.min);
    s.workspace.max = mv(s.workspace.max);
    for o in &mut s.objects {
        o.position = mv(o.position);
    }
    if let Platform::Manipulator { base, .. } = &mut s.platform {
        *base = mv(*base);
    }
    let t = Trajectory::new(
        t.waypoints
            .iter()
            .map(|w| Waypoint::new(mv(w.position), w.speed))
            .collect(),
    );
    (s, t)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(60))]
    /// Far from the origin the clearance still holds exactly: checked in f64 against spheres.
    #[test]
    fn clearance_holds_exactly_far_from_the_origin(
        (s, original, predicted) in arb_case(),
        offset in prop_oneof![Just(1e4), Just(1e6)],
    ) {
        let mut s = s;
        s.objects.retain(|o| matches!(o.shape, Shape::Sphere { .. }));
        let (s, original) = shifted(&s, &original, offset);
        let (_, predicted) = shifted(&s, &predicted, offset);
        let k = Admissible::from_scene(&s);
        let out = k.satisfy(&original, &predicted);
        for w in &out.trajectory.waypoints {
            for o in &s.objects {
                let Shape::Sphere { radius } = o.shape else { continue };
                let gap = crate::trajectory::distance3(w.position, o.position) - radius;
                prop_assert!(gap >= s.clearance - 1e-5, "{gap} < clearance {} at offset {offset}", s.clearance);
            }
        }
    }
}
