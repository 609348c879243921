//! Keeping the learned model's change where its command puts it.
//!
//! The generator the model imitates changes one channel per command: a speed field never moves
//! a waypoint, a distance or direction field never changes a speed, and a speed field near an
//! object falls to zero at the locality radius (paper §III-D). The network only approximates
//! this, and spreads small changes elsewhere ("slow down near the bottle" slowed the whole
//! path). Once the command's effect is read, what falls outside that support is not what was
//! asked, so it is taken out. A distance field's support is not a radius (the path's springs
//! carry the change along it), so it is found by running that field on the input.

use crate::geometry::field::{DEFAULT_ITERATIONS, relax};
use crate::intent::Effect;
use crate::trajectory::{Trajectory, Waypoint, distance3};
use crate::vocab::Field;

/// The near-object speed change is kept whole within `1 − TAPER` of the locality radius and
/// tapers linearly to zero at the radius, so the cut is smooth where the generator's own
/// change is already small (a quarter of its peak or less).
pub const TAPER: f64 = 0.25;

/// A distance change is kept whole where the generator's own field moves the path by at least
/// this share of its largest move, and in proportion below it: waypoints it leaves still keep
/// (almost) nothing.
pub const SUPPORT_SHARE: f64 = 0.1;

/// `output` with only the channel `effect` changes (and, for a speed change near `object`,
/// only within `locality` of it) changed from `input`; both in the model frame.
pub fn to_effect(
    effect: Effect,
    input: &Trajectory,
    output: &Trajectory,
    object: Option<[f64; 3]>,
    locality: f64,
) -> Trajectory {
    let speed = matches!(
        effect,
        Effect::SlowerNear | Effect::FasterNear | Effect::Slower | Effect::Faster
    );
    let near = match effect {
        Effect::SlowerNear | Effect::FasterNear => object,
        _ => None,
    };
    let support = match (effect, object) {
        (Effect::Closer | Effect::Further, Some(o)) => {
            Some(distance_support(effect, input, o, locality))
        }
        _ => None,
    };
    Trajectory::new(
        input
            .waypoints
            .iter()
            .zip(&output.waypoints)
            .enumerate()
            .map(|(i, (a, b))| {
                if !speed {
                    let keep = support.as_ref().map_or(1.0, |s| s[i]);
                    let p = std::array::from_fn(|c| {
                        a.position[c] + keep * (b.position[c] - a.position[c])
                    });
                    return Waypoint::new(p, a.speed);
                }
                let keep = near.map_or(1.0, |o| {
                    let d = distance3(a.position, o);
                    ((locality - d) / (TAPER * locality)).clamp(0.0, 1.0)
                });
                Waypoint::new(a.position, a.speed + keep * (b.speed - a.speed))
            })
            .collect(),
    )
}

/// Per waypoint, how much of a distance change to keep (0 to 1): where the generator's field
/// for `effect` around `object` moves the input, relative to its largest move.
fn distance_support(
    effect: Effect,
    input: &Trajectory,
    object: [f64; 3],
    locality: f64,
) -> Vec<f64> {
    let sign = if effect == Effect::Closer { -1.0 } else { 1.0 };
    let field = Field::Repel {
        object: 0,
        sign,
        weight: 1.0,
    };
    let moved = relax(input, &field, &[object], locality, DEFAULT_ITERATIONS);
    let shift: Vec<f64> = input
        .waypoints
        .iter()
        .zip(&moved.waypoints)
        .map(|(a, b)| distance3(a.position, b.position))
        .collect();
    let largest = shift.iter().copied().fold(0.0, f64::max);
    if largest <= 0.0 {
        // The object is beyond the locality: the generator changes nothing.
        return vec![0.0; shift.len()];
    }
    shift
        .iter()
        .map(|s| (s / (SUPPORT_SHARE * largest)).min(1.0))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn line(speed: f64) -> Trajectory {
        Trajectory::new(
            (0..11)
                .map(|i| Waypoint::new([-0.3 + 0.06 * i as f64, 0.0, 0.0], speed))
                .collect(),
        )
    }

    fn shifted(t: &Trajectory, dz: f64, dv: f64) -> Trajectory {
        Trajectory::new(
            t.waypoints
                .iter()
                .map(|w| {
                    Waypoint::new(
                        [w.position[0], w.position[1], w.position[2] + dz],
                        w.speed + dv,
                    )
                })
                .collect(),
        )
    }

    #[test]
    fn a_speed_change_near_an_object_stays_within_the_locality() {
        let input = line(0.0);
        let output = shifted(&input, 0.02, -0.1);
        let object = [-0.3, 0.0, 0.0];
        let kept = to_effect(Effect::SlowerNear, &input, &output, Some(object), 0.3);
        for (a, b) in input.waypoints.iter().zip(&kept.waypoints) {
            let d = distance3(a.position, object);
            assert_eq!(a.position, b.position, "a speed command moved a waypoint");
            let dv = b.speed - a.speed;
            if d >= 0.3 {
                assert_eq!(
                    dv, 0.0,
                    "speed changed {d:.2} from the object, beyond the locality"
                );
            } else if d <= 0.3 * (1.0 - TAPER) {
                assert!(
                    (dv + 0.1).abs() < 1e-12,
                    "the change within the locality was cut: {dv}"
                );
            } else {
                assert!(dv < 0.0 && dv > -0.1, "the taper is not between: {dv}");
            }
        }
    }

    #[test]
    fn each_effect_changes_only_its_own_channel() {
        let input = line(0.1);
        let output = shifted(&input, 0.05, 0.2);
        let slower = to_effect(Effect::Slower, &input, &output, None, 0.5);
        let left = to_effect(Effect::Left, &input, &output, None, 0.5);
        let closer = to_effect(Effect::Closer, &input, &output, Some([0.0; 3]), 0.5);
        for i in 0..input.len() {
            let (a, o) = (&input.waypoints[i], &output.waypoints[i]);
            assert_eq!(
                (slower.waypoints[i].position, slower.waypoints[i].speed),
                (a.position, o.speed)
            );
            assert_eq!(
                (left.waypoints[i].position, left.waypoints[i].speed),
                (o.position, a.speed)
            );
            assert_eq!(closer.waypoints[i].speed, a.speed);
            let (dz, full) = (
                closer.waypoints[i].position[2] - a.position[2],
                o.position[2] - a.position[2],
            );
            assert!(
                (0.0..=full + 1e-12).contains(&dz),
                "closer moved waypoint {i} by {dz}"
            );
        }
    }

    #[test]
    fn a_distance_change_stays_where_the_generators_field_moves_the_path() {
        // A long path with the object by its start: the generator's field moves the first
        // waypoints and leaves the far end still; a network change spread over the whole path
        // is kept only where the field acts.
        let input = Trajectory::new(
            (0..40)
                .map(|i| Waypoint::new([-0.6 + 0.04 * i as f64, 0.0, 0.0], 0.1))
                .collect(),
        );
        let output = shifted(&input, 0.03, 0.0);
        let object = [-0.4, 0.1, 0.0];
        let locality = 0.3;
        let kept = to_effect(Effect::Further, &input, &output, Some(object), locality);
        let truth = relax(
            &input,
            &Field::Repel {
                object: 0,
                sign: 1.0,
                weight: 1.0,
            },
            &[object],
            locality,
            DEFAULT_ITERATIONS,
        );
        let mut near = 0;
        for ((a, k), t) in input
            .waypoints
            .iter()
            .zip(&kept.waypoints)
            .zip(&truth.waypoints)
        {
            let moved = distance3(a.position, k.position);
            let generator_moved = distance3(a.position, t.position);
            if generator_moved <= 1e-4 {
                assert!(
                    moved < 0.03 * 0.01,
                    "kept {moved} where the generator moves nothing"
                );
            }
            if distance3(a.position, object) < 0.5 * locality {
                assert!(
                    (moved - 0.03).abs() < 1e-9,
                    "the change by the object was cut: {moved}"
                );
                near += 1;
            }
        }
        assert!(near >= 3, "the test path passes the object");
        // The far end of the path is untouched by the generator, so the test checks the cut.
        assert!(distance3(input.waypoints[39].position, truth.waypoints[39].position) <= 1e-4);
    }
}
