//! `latte record` writes a Rerun recording that rerun's own decoder reads back, with the same
//! trajectory `latte apply` gives, and a rendered, non-blank image of the 3D view.

mod common;

use std::collections::BTreeMap;

use common::*;
use latte_view::rerun;
use rerun::external::re_log_encoding::DecoderApp;
use rerun::external::re_log_types::LogMsg;

fn not_blank(img: &image::RgbaImage) -> bool {
    let first = img.get_pixel(0, 0);
    img.pixels().filter(|p| *p != first).count() > (img.width() * img.height() / 50) as usize
}

#[test]
fn recording_holds_scene_trajectories_and_a_rendered_view() {
    let _ = encoder(); // fetches the sentence encoder when missing
    let dir = out_dir("record");
    let rrd = dir.join("tabletop.rrd");
    let png = dir.join("tabletop.png");
    let scene = root().join("scenes/tabletop.ron");
    let command = "stay further away from the laptop";
    run_ok(
        latte()
            .env_remove("DISPLAY")
            .env_remove("WAYLAND_DISPLAY")
            .args([
                "record",
                "--engine",
                "field",
                "--command",
                command,
                "--command",
                "go to the left",
                "--out",
            ])
            .arg(&rrd)
            .arg("--screenshot")
            .arg(&png)
            .arg("--scene")
            .arg(&scene),
    );

    // The same first step through `latte apply`.
    let applied = run_ok(&mut apply_field(command, &scene));
    let applied: serde_json::Value = serde_json::from_slice(&applied.stdout).unwrap();
    let expected: Vec<[f32; 3]> = applied["modified"]
        .as_array()
        .unwrap()
        .iter()
        .map(|w| std::array::from_fn(|c| w[c].as_f64().unwrap() as f32))
        .collect();

    let file = std::io::BufReader::new(std::fs::File::open(&rrd).unwrap());
    let mut entities: BTreeMap<String, usize> = BTreeMap::new();
    let mut modified_rows: Vec<Vec<[f32; 3]>> = Vec::new();
    let mut image_bytes = 0usize;
    for msg in DecoderApp::decode_eager(file).unwrap() {
        let LogMsg::ArrowMsg(_, arrow) = msg.unwrap() else {
            continue;
        };
        let chunk = rerun::log::Chunk::from_arrow_msg(&arrow).unwrap();
        let path = chunk.entity_path().to_string();
        *entities.entry(path.clone()).or_default() += chunk.num_rows();
        if path == "/world/trajectory/modified/waypoints" {
            for row in chunk.iter_component::<rerun::components::Position3D>(
                rerun::Points3D::descriptor_positions().component,
            ) {
                modified_rows.push(row.iter().map(|p| [p.x(), p.y(), p.z()]).collect());
            }
        }
        if path == "/view" {
            for row in chunk.iter_component::<rerun::components::ImageBuffer>(
                rerun::Image::descriptor_buffer().component,
            ) {
                image_bytes += row.iter().map(|b| b.0.len()).sum::<usize>();
            }
        }
    }
    for e in [
        "/world/workspace",
        "/world/objects/laptop",
        "/world/objects/cup",
        "/world/trajectory/original",
        "/world/trajectory/modified",
        "/world/trajectory/modified/waypoints",
        "/world/trajectory/adjusted",
        "/speed/original",
        "/speed/modified",
        "/feasibility/acceleration",
        "/feasibility/clearance",
        "/feasibility/time",
        "/command",
        "/grounding",
        "/view",
    ] {
        assert!(
            entities.contains_key(e),
            "missing entity {e}; have {:?}",
            entities.keys().collect::<Vec<_>>()
        );
    }
    assert_eq!(modified_rows.len(), 2, "one modified strip per command");
    assert_eq!(modified_rows[0].len(), 40);
    for (a, b) in modified_rows[0].iter().zip(&expected) {
        for c in 0..3 {
            assert!((a[c] - b[c]).abs() < 1e-5, "{a:?} vs {b:?}");
        }
    }
    assert_eq!(image_bytes, 2 * 960 * 540 * 4, "one RGBA view per step");
    let img = image::open(&png).unwrap().to_rgba8();
    assert!(not_blank(&img), "the rendered view is blank");
    // Both kinds of drawing made it into the capture: meshes (the green bottle) and lines (the
    // workspace box's far edges in the top rows, where no object stands).
    let count = |ys: std::ops::Range<u32>, f: &dyn Fn(&image::Rgba<u8>) -> bool| {
        ys.flat_map(|y| (0..img.width()).map(move |x| (x, y)))
            .filter(|&(x, y)| f(img.get_pixel(x, y)))
            .count()
    };
    let green = count(0..img.height(), &|p| {
        p[1] as i32 > p[0] as i32 + 40 && p[1] as i32 > p[2] as i32 + 30
    });
    let lines = count(0..img.height() / 5, &|p| {
        (p[0] as u32 + p[1] as u32 + p[2] as u32) < 700
    });
    assert!(
        green > 200,
        "objects missing from the render: {green} green pixels"
    );
    assert!(
        lines > 100,
        "lines missing from the render: {lines} line pixels"
    );
}
