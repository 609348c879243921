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

/// What a decoded recording holds: rows per entity (recording and blueprint stores), the
/// modified trajectory's waypoints per step, the encoded images' media types and sizes, the
/// grounding series' names and the recording properties' fields.
#[derive(Default)]
struct Decoded {
    entities: BTreeMap<String, usize>,
    blueprint_entities: usize,
    modified_rows: Vec<Vec<[f32; 3]>>,
    images: Vec<(Option<String>, usize)>,
    grounding_names: Vec<String>,
    properties: Vec<String>,
}

fn decode(rrd: &std::path::Path) -> Decoded {
    use rerun::external::re_log_types::StoreKind;
    let file = std::io::BufReader::new(std::fs::File::open(rrd).unwrap());
    let mut d = Decoded::default();
    for msg in DecoderApp::decode_eager(file).unwrap() {
        let LogMsg::ArrowMsg(store, arrow) = msg.unwrap() else {
            continue;
        };
        let chunk = rerun::log::Chunk::from_arrow_msg(&arrow).unwrap();
        if store.kind() == StoreKind::Blueprint {
            d.blueprint_entities += 1;
            continue;
        }
        let path = chunk.entity_path().to_string();
        *d.entities.entry(path.clone()).or_default() += chunk.num_rows();
        if path == "/world/trajectory/modified" {
            for row in chunk.iter_component::<rerun::components::Position3D>(
                rerun::Points3D::descriptor_positions().component,
            ) {
                d.modified_rows
                    .push(row.iter().map(|p| [p.x(), p.y(), p.z()]).collect());
            }
        }
        if path == "/view" {
            let types: Vec<Option<String>> = chunk
                .iter_component::<rerun::components::MediaType>(
                    rerun::EncodedImage::descriptor_media_type().component,
                )
                .map(|r| r.first().map(|m| m.to_string()))
                .collect();
            for (i, row) in chunk
                .iter_component::<rerun::components::Blob>(
                    rerun::EncodedImage::descriptor_blob().component,
                )
                .enumerate()
            {
                let bytes = row.iter().map(|b| b.0.len()).sum::<usize>();
                d.images.push((types.get(i).cloned().flatten(), bytes));
            }
        }
        if path == "/grounding" {
            for row in chunk.iter_component::<rerun::components::Name>(
                rerun::SeriesLines::descriptor_names().component,
            ) {
                d.grounding_names.extend(row.iter().map(|n| n.to_string()));
            }
        }
        if path == "/__properties/latte" {
            d.properties
                .extend(chunk.components().keys().map(|c| c.to_string()));
        }
    }
    d
}

#[test]
fn recording_holds_scene_trajectories_and_a_rendered_view() {
    let _ = encoder(); // fetches the sentence encoder when missing
    let dir = out_dir("record");
    let rrd = dir.join("tabletop.rrd");
    let png = dir.join("tabletop.png");
    let scene = root().join("scenes/tabletop.ron");
    let command = "stay further away from the laptop";
    let started = std::time::Instant::now();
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
                "--command",
                "go slower near the cup",
                "--out",
            ])
            .arg(&rrd)
            .arg("--screenshot")
            .arg(&png)
            .arg("--scene")
            .arg(&scene),
    );
    println!(
        "record, three commands with renders: {:.2} s",
        started.elapsed().as_secs_f64()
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

    let size = std::fs::metadata(&rrd).unwrap().len();
    assert!(
        size <= 200_000,
        "three chained commands with renders take {size} bytes"
    );
    let d = decode(&rrd);
    let entities = &d.entities;
    for e in [
        "/world/workspace",
        "/world/objects/laptop",
        "/world/objects/cup",
        "/world/trajectory/original",
        "/world/trajectory/modified",
        "/speed/step_0",
        "/speed/step_1",
        "/speed/step_2",
        "/feasibility/step_0",
        "/feasibility/step_2",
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
    // The layout travels with the file.
    assert!(
        d.blueprint_entities >= 8,
        "no blueprint: {} blueprint chunks",
        d.blueprint_entities
    );
    // Grounding series are named after the scene's objects.
    for name in ["cup", "glass", "bottle", "laptop", "phone"] {
        assert!(
            d.grounding_names.iter().any(|n| n == name),
            "{:?}",
            d.grounding_names
        );
    }
    // Rendered views are JPEG, one per step, each far smaller than raw pixels.
    assert_eq!(d.images.len(), 3);
    for (media, bytes) in &d.images {
        assert_eq!(media.as_deref(), Some("image/jpeg"));
        assert!(*bytes > 2_000 && *bytes < 100_000, "{bytes}");
    }
    // What produced the file.
    for field in [
        "latte_version",
        "scene_file",
        "model",
        "model_sha256",
        "engine",
        "locality",
    ] {
        assert!(
            d.properties.iter().any(|p| p.contains(field)),
            "property {field} missing: {:?}",
            d.properties
        );
    }
    let modified_rows = d.modified_rows;
    assert_eq!(modified_rows.len(), 3, "one modified path per command");
    assert_eq!(modified_rows[0].len(), 40);
    for (a, b) in modified_rows[0].iter().zip(&expected) {
        for c in 0..3 {
            assert!((a[c] - b[c]).abs() < 1e-5, "{a:?} vs {b:?}");
        }
    }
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

#[test]
fn streaming_to_a_viewer_that_is_not_there_fails_fast_and_says_how_to_start_one() {
    let port = std::net::TcpListener::bind("127.0.0.1:0")
        .unwrap()
        .local_addr()
        .unwrap()
        .port();
    let started = std::time::Instant::now();
    let out = latte()
        .args(["record", "--no-render", "--command", "go up", "--connect"])
        .arg(format!("rerun+http://127.0.0.1:{port}/proxy"))
        .arg("--scene")
        .arg(root().join("scenes/tabletop.ron"))
        .output()
        .unwrap();
    assert!(started.elapsed() < std::time::Duration::from_secs(5));
    assert_eq!(out.status.code(), Some(1));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("no Rerun viewer") && err.contains("`rerun`"),
        "{err}"
    );
    // --spawn without a viewer on the PATH says the same.
    let out = latte()
        .env("PATH", "/nonexistent")
        .args([
            "train",
            "--data",
            "x.jsonl",
            "--val",
            "y.jsonl",
            "--out",
            "m.safetensors",
            "--spawn",
        ])
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{err}");
}
