//! The hand-made vector fields (paper §III-D) and the elastic-band relaxation that turns a field
//! into the ground-truth modified trajectory (paper §III-D), in the model frame.

use crate::trajectory::{Trajectory, Waypoint, distance3, norm3};
use crate::vocab::Field;

/// Net per-iteration step constants of the reference (CHANGE_WEIGHT · w_ext folded in).
pub const REPEL_GAIN: f64 = 0.005;
pub const REPEL_INNER_RADIUS: f64 = 0.05;
pub const SPEED_GAIN: f64 = 0.01;
pub const CARTESIAN_GAIN: f64 = 0.004;
pub const SPRING_K: f64 = -0.1;
pub const BEND_K: f64 = 0.5;
pub const ANCHOR_K: f64 = -0.05;
pub const DEFAULT_ITERATIONS: usize = 1000;

/// External force `[x, y, z, v]` on one waypoint at position `x`.
#[inline]
pub fn external_force(field: &Field, x: [f64; 3], objects: &[[f64; 3]], locality: f64) -> [f64; 4] {
    match *field {
        Field::Repel {
            object,
            sign,
            weight,
        } => {
            let p = objects[object];
            let d = [x[0] - p[0], x[1] - p[1], x[2] - p[2]];
            let dist = norm3(d);
            if dist > REPEL_INNER_RADIUS && dist < locality {
                let f = REPEL_GAIN * sign * weight / dist;
                [d[0] * f, d[1] * f, d[2] * f, 0.0]
            } else {
                [0.0; 4]
            }
        }
        Field::Speed {
            object,
            sign,
            weight,
        } => {
            let falloff = match object {
                Some(o) => {
                    let dist = distance3(x, objects[o]);
                    (1.0 - dist / locality).max(0.0)
                }
                None => 1.0,
            };
            [0.0, 0.0, 0.0, SPEED_GAIN * sign * weight * falloff]
        }
        Field::Cartesian { direction } => [
            CARTESIAN_GAIN * direction[0],
            CARTESIAN_GAIN * direction[1],
            CARTESIAN_GAIN * direction[2],
            0.0,
        ],
    }
}

/// Deforms `input` under `field` by `iterations` steps of the reference relaxation: segment
/// springs, bending restoration, an anchor to the original and the external field, each step
/// scaled by the mean segment length. Waypoint 0 never moves.
pub fn relax(
    input: &Trajectory,
    field: &Field,
    objects: &[[f64; 3]],
    locality: f64,
    iterations: usize,
) -> Trajectory {
    let n = input.len();
    let mut x: Vec<Waypoint> = input.waypoints.clone();
    if n < 2 {
        return input.clone();
    }
    let seg_len = |x: &[Waypoint], j: usize| -> ([f64; 3], f64) {
        let (a, b) = (x[j].position, x[j + 1].position);
        let d = [b[0] - a[0], b[1] - a[1], b[2] - a[2]];
        (d, norm3(d))
    };
    let bend = |x: &[Waypoint], i: usize| -> [f64; 3] {
        let (a, p, b) = (x[i - 1].position, x[i].position, x[i + 1].position);
        std::array::from_fn(|c| 0.5 * (a[c] + b[c]) - p[c])
    };
    let rest_len: Vec<f64> = (0..n - 1).map(|j| seg_len(&x, j).1).collect();
    let rest_bend: Vec<f64> = (1..n - 1).map(|i| norm3(bend(&x, i))).collect();
    let mean_len = rest_len.iter().sum::<f64>() / (n - 1) as f64;

    if let Field::Speed { .. } = field {
        // A speed field exerts no force on positions, and at rest every internal force is
        // exactly zero, so positions never move and each step adds the same speed change:
        // the iteration reduces to one multiplication (identical up to rounding).
        for i in 1..n {
            let f = external_force(field, x[i].position, objects, locality);
            x[i].speed += iterations as f64 * mean_len * f[3];
        }
        return Trajectory::new(x);
    }

    // Structure-of-arrays state so the per-iteration loops are simple and vectorise.
    let mut p: [Vec<f64>; 3] = std::array::from_fn(|c| x.iter().map(|w| w.position[c]).collect());
    let p0 = p.clone();
    let mut d: [Vec<f64>; 3] = std::array::from_fn(|_| vec![0.0; n - 1]);
    let mut ks = vec![0.0; n - 1];
    let mut b: [Vec<f64>; 3] = std::array::from_fn(|_| vec![0.0; n.saturating_sub(2)]);
    let mut kb = vec![0.0; n.saturating_sub(2)];
    let mut f: [Vec<f64>; 3] = std::array::from_fn(|_| vec![0.0; n]);
    let repel = match *field {
        Field::Repel {
            object,
            sign,
            weight,
        } => Some((objects[object], REPEL_GAIN * sign * weight)),
        _ => None,
    };
    let constant = match *field {
        Field::Cartesian { direction } => direction.map(|v| CARTESIAN_GAIN * v),
        _ => [0.0; 3],
    };
    for _ in 0..iterations {
        // Segments d_j = x_{j+1} − x_j and their spring coefficients.
        for c in 0..3 {
            let (pc, dc) = (&p[c], &mut d[c]);
            for j in 0..n - 1 {
                dc[j] = pc[j + 1] - pc[j];
            }
        }
        for ((((k, &dx), &dy), &dz), &rest) in ks
            .iter_mut()
            .zip(&d[0])
            .zip(&d[1])
            .zip(&d[2])
            .zip(&rest_len)
        {
            let len = (dx * dx + dy * dy + dz * dz).sqrt().max(1e-300);
            *k = SPRING_K * (len - rest) / len;
        }
        // Bending vectors c_i = (x_{i−1} + x_{i+1})/2 − x_i = (d_i − d_{i−1})/2.
        for c in 0..3 {
            let (dc, bc) = (&d[c], &mut b[c]);
            for i in 0..n - 2 {
                bc[i] = 0.5 * (dc[i + 1] - dc[i]);
            }
        }
        for ((((k, &bx), &by), &bz), &rest) in kb
            .iter_mut()
            .zip(&b[0])
            .zip(&b[1])
            .zip(&b[2])
            .zip(&rest_bend)
        {
            let len = (bx * bx + by * by + bz * bz).sqrt().max(1e-300);
            *k = BEND_K * (len - rest) / len;
        }
        // External field and anchor.
        match repel {
            Some((o, gain)) => {
                for i in 0..n {
                    let r = [p[0][i] - o[0], p[1][i] - o[1], p[2][i] - o[2]];
                    let dist = norm3(r);
                    let k = if dist > REPEL_INNER_RADIUS && dist < locality {
                        gain / dist
                    } else {
                        0.0
                    };
                    for c in 0..3 {
                        f[c][i] = k * r[c] + ANCHOR_K * (p[c][i] - p0[c][i]);
                    }
                }
            }
            None => {
                for c in 0..3 {
                    for i in 0..n {
                        f[c][i] = constant[c] + ANCHOR_K * (p[c][i] - p0[c][i]);
                    }
                }
            }
        }
        for c in 0..3 {
            let (fc, dc, bc) = (&mut f[c], &d[c], &b[c]);
            for j in 0..n - 1 {
                let s = ks[j] * dc[j];
                fc[j + 1] += s;
                fc[j] -= s;
            }
            for i in 0..n - 2 {
                fc[i + 1] += kb[i] * bc[i];
            }
            // Waypoint 0 is fixed.
            let pc = &mut p[c];
            for i in 1..n {
                pc[i] += mean_len * fc[i];
            }
        }
    }
    for (i, w) in x.iter_mut().enumerate() {
        w.position = std::array::from_fn(|c| p[c][i]);
    }
    Trajectory::new(x)
}
