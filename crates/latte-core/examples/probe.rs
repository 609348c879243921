use latte_core::geometry::field;
use latte_core::language::load_sentence_encoder;
use latte_core::model::{LoadedModel, ModelInput};
use latte_core::scene::Scene;
use latte_core::trajectory::{ModelFrame, distance3};
use latte_core::vocab::Field;

fn main() -> anyhow::Result<()> {
    let args: Vec<String> = std::env::args().collect();
    let scene = Scene::load(std::path::Path::new(&args[1]))?.scene;
    let obj: usize = args[2].parse()?;
    let text = &args[3];
    let sign: f64 = args[4].parse()?;
    let enc = load_sentence_encoder(
        &std::path::PathBuf::from(std::env::var("HOME").unwrap()).join(".cache/latte/models"),
    )?;
    let model = match std::env::var("MODEL") {
        Ok(p) => LoadedModel::load(std::path::Path::new(&p))?,
        Err(_) => LoadedModel::builtin()?,
    };
    let traj = scene.trajectory();
    let frame = ModelFrame::fit(&traj);
    let input = frame.to_model(&traj);
    let objects: Vec<[f64; 3]> = scene
        .objects
        .iter()
        .map(|o| frame.point_to_model(o.position))
        .collect();
    let mut g = vec![0.0f32; objects.len()];
    g[obj] = 1.0;
    let mi = ModelInput {
        text: enc.encode(text)?,
        locality: 0.5,
        grounding: g,
        objects: objects.clone(),
        waypoints: input.waypoints.clone(),
    };
    let out = &model.predict(&[&mi])?[0];
    let truth = field::relax(
        &input,
        &Field::Repel {
            object: obj,
            sign,
            weight: 1.0,
        },
        &objects,
        0.5,
        1000,
    );
    let mut idx: Vec<usize> = (0..input.len()).collect();
    idx.sort_by(|&a, &b| {
        distance3(input.waypoints[a].position, objects[obj])
            .total_cmp(&distance3(input.waypoints[b].position, objects[obj]))
    });
    let near = &idx[..8];
    let m = |t: &dyn Fn(usize) -> [f64; 3]| {
        near.iter()
            .map(|&i| distance3(t(i), objects[obj]))
            .sum::<f64>()
            / 8.0
    };
    let d0 = m(&|i| input.waypoints[i].position);
    let dm = m(&|i| out[i].position);
    let dt = m(&|i| truth.waypoints[i].position);
    println!(
        "SUMMARY obj {:.3?} near-dist {d0:.3} model {:+.2}% truth {:+.2}%",
        objects[obj],
        (dm / d0 - 1.0) * 100.0,
        (dt / d0 - 1.0) * 100.0
    );
    if std::env::var("QUIET").is_ok() {
        return Ok(());
    }
    for i in 0..input.len() {
        let p = input.waypoints[i].position;
        let d0 = distance3(p, objects[obj]);
        let dm = distance3(out[i].position, objects[obj]);
        let dt = distance3(truth.waypoints[i].position, objects[obj]);
        println!(
            "{i:2} d0 {d0:.3} model {:+.4} truth {:+.4}  p {:.2?} dm {:.3?}",
            dm - d0,
            dt - d0,
            p,
            [
                out[i].position[0] - p[0],
                out[i].position[1] - p[1],
                out[i].position[2] - p[2]
            ]
        );
    }
    Ok(())
}
