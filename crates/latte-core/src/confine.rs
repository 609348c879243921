//! Keeping the learned model's change where its command puts it.
//!
//! The generator the model imitates changes one channel per command: a speed field never moves
//! a waypoint, a distance or direction field never changes a speed, and a speed field near an
//! object falls to zero at the locality radius (paper §III-D). The network only approximates
//! this, and spreads small changes elsewhere ("slow down near the bottle" slowed the whole
//! path). Once the command's effect is read, what falls outside that support is not what was
//! asked, so it is taken out.

use crate::intent::Effect;
use crate::trajectory::{Trajectory, Waypoint, distance3};

/// The near-object speed change is kept whole within `1 − TAPER` of the locality radius and
/// tapers linearly to zero at the radius, so the cut is smooth where the generator's own
/// change is already small (a quarter of its peak or less).
pub const TAPER: f64 = 0.25;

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
    Trajectory::new(
        input
            .waypoints
            .iter()
            .zip(&output.waypoints)
            .map(|(a, b)| {
                if !speed {
                    return Waypoint::new(b.position, a.speed);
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
            assert_eq!(
                (closer.waypoints[i].position, closer.waypoints[i].speed),
                (o.position, a.speed)
            );
        }
    }
}
