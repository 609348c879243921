use latte_core::dataset::read_jsonl;
use latte_core::language::load_sentence_encoder;
use latte_core::model::{LoadedModel, ModelInput};
use latte_core::trajectory::distance3;
use latte_core::vocab::ChangeType;

fn main() -> anyhow::Result<()> {
    let args: Vec<String> = std::env::args().collect();
    let samples = read_jsonl(std::path::Path::new(&args[1]))?;
    let enc = load_sentence_encoder(
        &std::path::PathBuf::from(std::env::var("HOME").unwrap()).join(".cache/latte/models"),
    )?;
    let model = match std::env::var("MODEL") {
        Ok(p) => LoadedModel::load(std::path::Path::new(&p))?,
        Err(_) => LoadedModel::builtin()?,
    };
    // buckets by near distance: [<0.06, <0.09, <0.12, <0.18, rest] x (agree, total)
    let edges = [0.06, 0.09, 0.12, 0.18, 9.0];
    let mut b = [[0usize; 2]; 5];
    let mut planar = [0usize; 2];
    for s in samples.iter().filter(|s| s.change_type == ChangeType::Dist) {
        let Some(obj) = s.referred_object() else {
            continue;
        };
        let mut g = vec![0.0f32; s.obj_poses.len()];
        g[obj] = 1.0;
        let mi = ModelInput {
            text: enc.encode(&s.text)?,
            locality: s.locality_factor,
            grounding: g,
            objects: s.obj_poses.clone(),
            waypoints: s.input_traj.clone(),
        };
        let out = &model.predict(&[&mi])?[0];
        let o = s.obj_poses[obj];
        let mut idx: Vec<usize> = (0..s.input_traj.len()).collect();
        idx.sort_by(|&a, &b| {
            distance3(s.input_traj[a].position, o)
                .total_cmp(&distance3(s.input_traj[b].position, o))
        });
        let near = &idx[..8];
        let m = |t: &dyn Fn(usize) -> [f64; 3]| {
            near.iter().map(|&i| distance3(t(i), o)).sum::<f64>() / 8.0
        };
        let d0 = m(&|i| s.input_traj[i].position);
        let dm = m(&|i| out[i].position) / d0 - 1.0;
        let dt = m(&|i| s.output_traj[i].position) / d0 - 1.0;
        if dt.abs() < 0.02 {
            continue;
        }
        let agree = (dm * dt > 0.0 && dm.abs() >= 0.02) as usize;
        let k = edges.iter().position(|&e| d0 < e).unwrap();
        b[k][0] += agree;
        b[k][1] += 1;
        let zspan = s
            .input_traj
            .iter()
            .map(|w| w.position[2])
            .fold(f64::NEG_INFINITY, f64::max)
            - s.input_traj
                .iter()
                .map(|w| w.position[2])
                .fold(f64::INFINITY, f64::min);
        if zspan < 0.15 {
            planar[0] += agree;
            planar[1] += 1;
        }
    }
    for (k, e) in edges.iter().enumerate() {
        println!("near < {e}: {}/{}", b[k][0], b[k][1]);
    }
    println!("z span < 0.15: {}/{}", planar[0], planar[1]);
    Ok(())
}
