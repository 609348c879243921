use super::*;
use crate::trajectory::distance3;

fn relaxed(
    label_text: &str,
    field: Field,
    seed: u64,
) -> (Trajectory, Trajectory, Vec<[f64; 3]>, f64) {
    let mut rng = sample_rng(seed, 0);
    let input = base_trajectory(&mut rng);
    // One object on the path's midpoint, offset a little, so locality matters.
    let mid = input.waypoints[20].position;
    let objects = vec![[mid[0] + 0.08, mid[1], mid[2]], [0.25, 0.25, 0.25]];
    let lf = 0.4;
    let _ = label_text;
    let out = field::relax(&input, &field, &objects, lf, field::DEFAULT_ITERATIONS);
    (input, out, objects, lf)
}

fn mean_channel(t: &Trajectory, c: usize) -> f64 {
    t.waypoints.iter().map(|w| w.to_array()[c]).sum::<f64>() / t.len() as f64
}

#[test]
fn speed_commands_never_move_positions_and_others_never_change_speed() {
    let cfg = GeneratorConfig::default();
    for i in 0..300 {
        let (s, _) = generate_sample(&mut sample_rng(7, i), &cfg);
        for (a, b) in s.input_traj.iter().zip(&s.output_traj) {
            match s.change_type {
                ChangeType::Speed => assert_eq!(a.position, b.position, "{}", s.text),
                _ => assert_eq!(a.speed, b.speed, "{}", s.text),
            }
        }
        assert_eq!(
            s.input_traj[0], s.output_traj[0],
            "waypoint 0 moved: {}",
            s.text
        );
        assert_eq!(s.input_traj.len(), 40);
        assert!(
            s.output_traj
                .iter()
                .flat_map(|w| w.to_array())
                .all(|v| v.abs() <= 0.78)
        );
    }
}

#[test]
fn cartesian_directions() {
    for seed in 0..5 {
        let (i, o, ..) = relaxed(
            "left",
            Field::Cartesian {
                direction: [-1.0, 0.0, 0.0],
            },
            seed,
        );
        assert!(mean_channel(&o, 0) < mean_channel(&i, 0) - 0.03);
        let (i, o, ..) = relaxed(
            "top",
            Field::Cartesian {
                direction: [0.0, 0.0, 1.0],
            },
            seed,
        );
        assert!(mean_channel(&o, 2) > mean_channel(&i, 2) + 0.03);
    }
}

fn mean_distance_within(input: &Trajectory, out: &Trajectory, p: [f64; 3], lf: f64) -> (f64, f64) {
    let idx: Vec<usize> = (1..input.len())
        .filter(|&k| {
            let d = distance3(input.waypoints[k].position, p);
            d > 0.05 && d < lf
        })
        .collect();
    assert!(!idx.is_empty());
    let mean = |t: &Trajectory| {
        idx.iter()
            .map(|&k| distance3(t.waypoints[k].position, p))
            .sum::<f64>()
            / idx.len() as f64
    };
    (mean(input), mean(out))
}

#[test]
fn closer_and_further_change_distance_inside_the_locality_radius() {
    for seed in 0..5 {
        let (i, o, objs, lf) = relaxed(
            "closer",
            Field::Repel {
                object: 0,
                sign: -1.0,
                weight: 1.0,
            },
            seed,
        );
        let (before, after) = mean_distance_within(&i, &o, objs[0], lf);
        assert!(after < before, "closer: {before} -> {after}");
        let (i, o, objs, lf) = relaxed(
            "further",
            Field::Repel {
                object: 0,
                sign: 1.0,
                weight: 1.0,
            },
            seed,
        );
        let (before, after) = mean_distance_within(&i, &o, objs[0], lf);
        assert!(after > before, "further: {before} -> {after}");
    }
}

fn max_change(a: &Trajectory, b: &Trajectory, channels: std::ops::Range<usize>) -> f64 {
    a.waypoints
        .iter()
        .zip(&b.waypoints)
        .map(|(p, q)| {
            let (p, q) = (p.to_array(), q.to_array());
            channels
                .clone()
                .map(|c| (p[c] - q[c]).powi(2))
                .sum::<f64>()
                .sqrt()
        })
        .fold(0.0, f64::max)
}

#[test]
fn intensity_words_scale_the_change() {
    let speed = |w: f64| {
        let (i, o, ..) = relaxed(
            "",
            Field::Speed {
                object: Some(0),
                sign: 1.0,
                weight: w,
            },
            3,
        );
        max_change(&i, &o, 3..4)
    };
    let base = speed(1.0);
    assert!(base > 0.05);
    assert!((speed(0.7) / base - 0.7).abs() < 1e-9);
    assert!((speed(1.5) / base - 1.5).abs() < 1e-9);
    let dist = |w: f64| {
        let (i, o, ..) = relaxed(
            "",
            Field::Repel {
                object: 0,
                sign: 1.0,
                weight: w,
            },
            3,
        );
        max_change(&i, &o, 0..3)
    };
    let base = dist(1.0);
    let (weak, strong) = (dist(0.7) / base, dist(1.5) / base);
    assert!((weak - 0.7).abs() < 0.1, "a bit: {weak}");
    assert!((strong - 1.5).abs() < 0.15, "a lot: {strong}");
}

#[test]
fn global_speed_commands_do_what_they_say() {
    let labels = vocab::speed_labels(None, "");
    for text in [
        "increase the speed",
        "go a lot faster",
        "reduce the speed",
        "walk a bit slower",
    ] {
        let label = labels.iter().find(|l| l.text == text).unwrap();
        let (i, o, ..) = relaxed(text, label.field, 1);
        let up = mean_channel(&o, 3) > mean_channel(&i, 3) + 0.05;
        let down = mean_channel(&o, 3) < mean_channel(&i, 3) - 0.05;
        if text.contains("increase") || text.contains("faster") {
            assert!(up, "{text} did not raise the speed");
        } else {
            assert!(down, "{text} did not lower the speed");
        }
    }
}

#[test]
fn generation_is_deterministic_across_thread_counts() {
    let cfg = GeneratorConfig::default();
    let run = |threads: usize| {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        pool.install(|| generate(600, 11, &cfg, &|_| {}))
    };
    let (one, two) = (run(1), run(2));
    let bytes = |v: &[Sample]| {
        v.iter()
            .map(|s| serde_json::to_string(s).unwrap())
            .collect::<Vec<_>>()
            .join("\n")
    };
    assert_eq!(bytes(&one), bytes(&two));
    assert_ne!(bytes(&one), bytes(&run_seed(12, &cfg)));
}

fn run_seed(seed: u64, cfg: &GeneratorConfig) -> Vec<Sample> {
    generate(600, seed, cfg, &|_| {})
}

#[test]
fn jsonl_round_trip_and_errors_name_the_line() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("d.jsonl");
    let samples = generate(5, 1, &GeneratorConfig::default(), &|_| {});
    write_jsonl(&path, &samples).unwrap();
    // serde_json parses floats to within one ulp (its exact mode is off in this build).
    let back = read_jsonl(&path).unwrap();
    assert_eq!(back.len(), samples.len());
    for (a, b) in back.iter().zip(&samples) {
        assert_eq!(a.text, b.text);
        for (p, q) in a
            .output_traj
            .iter()
            .flat_map(|w| w.to_array())
            .zip(b.output_traj.iter().flat_map(|w| w.to_array()))
        {
            assert!((p - q).abs() <= 1e-15 * q.abs().max(1e-300), "{p} vs {q}");
        }
    }
    let mut text = std::fs::read_to_string(&path).unwrap();
    text.push_str("{\"text\": 3}\n");
    std::fs::write(&path, text).unwrap();
    let err = format!("{:#}", read_jsonl(&path).unwrap_err());
    assert!(err.contains("d.jsonl:6"), "{err}");
}

#[test]
fn sample_keys_are_exactly_the_interchange_format() {
    let s = generate(1, 3, &GeneratorConfig::default(), &|_| {}).remove(0);
    let v: serde_json::Value = serde_json::to_value(&s).unwrap();
    let mut keys: Vec<&str> = v.as_object().unwrap().keys().map(|k| k.as_str()).collect();
    keys.sort();
    assert_eq!(
        keys,
        [
            "change_type",
            "input_traj",
            "locality_factor",
            "obj_names",
            "obj_poses",
            "output_traj",
            "text"
        ]
    );
}

#[test]
fn name_lists_are_large_and_disjoint() {
    assert!(train_names().len() >= 300);
    assert_eq!(heldout_names().len(), 100);
    for n in heldout_names() {
        assert!(!train_names().contains(n), "{n} is in both lists");
    }
}

#[test]
fn label_draw_matches_choosing_from_the_full_list() {
    use rand::seq::IndexedRandom;
    let names: Vec<String> = vec!["cup".into(), "mug".into(), "kettle".into(), "jar".into()];
    for seed in 0..200 {
        for ct in ChangeType::ALL {
            let mut a = sample_rng(seed, 1);
            let mut b = a.clone();
            let expected = vocab::all_labels(ct, &names)
                .choose(&mut a)
                .unwrap()
                .clone();
            let got = vocab::label_at(
                ct,
                &names,
                b.random_range(0..vocab::label_count(ct, names.len()) as u32) as usize,
            );
            assert_eq!(got, expected);
        }
    }
}

#[test]
fn shards_concatenate_to_the_whole_dataset_byte_for_byte() {
    let dir = tempfile::tempdir().unwrap();
    let cfg = GeneratorConfig::default();
    let whole = dir.path().join("whole.jsonl");
    assert_eq!(
        generate_to_file(&whole, 50, Shard::WHOLE, 9, &cfg, Format::Jsonl, &|_| {}).unwrap(),
        50
    );
    // The streamed file is what the in-memory path writes.
    let in_memory = dir.path().join("mem.jsonl");
    write_jsonl(&in_memory, &generate(50, 9, &cfg, &|_| {})).unwrap();
    assert_eq!(
        std::fs::read(&whole).unwrap(),
        std::fs::read(&in_memory).unwrap()
    );
    let mut joined = Vec::new();
    let mut sizes = Vec::new();
    for index in 0..3 {
        let part = dir.path().join(format!("part{index}.jsonl"));
        let shard = Shard { index, count: 3 };
        sizes.push(generate_to_file(&part, 50, shard, 9, &cfg, Format::Jsonl, &|_| {}).unwrap());
        joined.extend(std::fs::read(&part).unwrap());
    }
    assert_eq!(sizes, vec![16, 17, 17]);
    assert_eq!(joined, std::fs::read(&whole).unwrap());
}

#[test]
fn shard_names_are_checked() {
    assert_eq!(
        "2/4".parse::<Shard>().unwrap(),
        Shard { index: 2, count: 4 }
    );
    for bad in ["4/4", "1/0", "x/2", "3"] {
        assert!(bad.parse::<Shard>().is_err(), "{bad}");
    }
    // Every index lands in exactly one shard, whatever the sizes.
    for (total, count) in [(0, 3), (7, 7), (10, 3), (1_000_003, 16)] {
        let mut next = 0;
        for index in 0..count {
            let r = Shard { index, count }.range(total);
            assert_eq!(r.start, next);
            next = r.end;
        }
        assert_eq!(next, total);
    }
}

#[test]
fn templates_language_writes_only_the_papers_templates_and_free_goes_beyond() {
    let templates = GeneratorConfig {
        language: Language::Templates,
        ..Default::default()
    };
    let free = GeneratorConfig::default();
    let mut beyond = 0;
    for i in 0..200 {
        let (s, _) = generate_sample(&mut sample_rng(5, i), &templates);
        let all = vocab::all_labels(s.change_type, &s.obj_names);
        assert!(
            all.iter().any(|l| l.text == s.text),
            "{:?} is not a template",
            s.text
        );
        let (f, _) = generate_sample(&mut sample_rng(5, i), &free);
        let all = vocab::all_labels(f.change_type, &f.obj_names);
        beyond += all.iter().all(|l| l.text != f.text) as usize;
    }
    assert!(
        beyond > 180,
        "only {beyond} of 200 free commands leave the templates"
    );
}

#[test]
fn arrow_files_hold_exactly_the_generated_samples() {
    let dir = tempfile::tempdir().unwrap();
    let (jsonl, ipc) = (dir.path().join("d.jsonl"), dir.path().join("d.arrow"));
    let cfg = GeneratorConfig::default();
    // More than one streamed block, so several record batches.
    let n = STREAM_BLOCK + 10;
    generate_to_file(&jsonl, n, Shard::WHOLE, 4, &cfg, Format::Jsonl, &|_| {}).unwrap();
    generate_to_file(&ipc, n, Shard::WHOLE, 4, &cfg, Format::Arrow, &|_| {}).unwrap();
    // Arrow keeps every number's bits; JSON text round-trips them to the last digit or so.
    let generated = generate(n, 4, &cfg, &|_| {});
    let a = read_dataset(&jsonl).unwrap();
    let b = read_dataset(&ipc).unwrap();
    assert_eq!(b, generated);
    assert_eq!(a.len(), n);
    for (x, y) in a.iter().zip(&b) {
        assert_eq!(
            (&x.text, x.change_type, &x.obj_names),
            (&y.text, y.change_type, &y.obj_names)
        );
        let close = |p: &[Waypoint], q: &[Waypoint]| {
            p.iter().zip(q).all(|(u, v)| {
                u.to_array()
                    .iter()
                    .zip(v.to_array())
                    .all(|(a, b)| (a - b).abs() <= 1e-12)
            })
        };
        assert!(close(&x.input_traj, &y.input_traj) && close(&x.output_traj, &y.output_traj));
    }
    // Trajectories are fixed-size [x, y, z, v] lists, as the README tells Python users.
    let reader =
        arrow_ipc::reader::FileReader::try_new(std::fs::File::open(&ipc).unwrap(), None).unwrap();
    let schema = reader.schema();
    assert_eq!(
        format!(
            "{:?}",
            schema.field_with_name("input_traj").unwrap().data_type()
        ),
        format!(
            "{:?}",
            arrow_schema::DataType::List(std::sync::Arc::new(arrow_schema::Field::new(
                "item",
                arrow_schema::DataType::FixedSizeList(
                    std::sync::Arc::new(arrow_schema::Field::new(
                        "item",
                        arrow_schema::DataType::Float64,
                        false
                    )),
                    4
                ),
                true
            )))
        )
    );
    // A file that is not a dataset says which column is wrong.
    let other = dir.path().join("other.arrow");
    let s = std::sync::Arc::new(arrow_schema::Schema::new(vec![arrow_schema::Field::new(
        "x",
        arrow_schema::DataType::Float64,
        false,
    )]));
    let batch = arrow_array::RecordBatch::try_new(
        s.clone(),
        vec![std::sync::Arc::new(arrow_array::Float64Array::from(vec![
            1.0,
        ]))],
    )
    .unwrap();
    let mut w =
        arrow_ipc::writer::FileWriter::try_new(std::fs::File::create(&other).unwrap(), &s).unwrap();
    w.write(&batch).unwrap();
    w.finish().unwrap();
    let err = format!("{:#}", read_dataset(&other).unwrap_err());
    assert!(
        err.contains("other.arrow") && err.contains("\"text\""),
        "{err}"
    );
}

#[test]
fn without_the_planar_and_near_path_shares_the_datasets_are_as_before() {
    // SHA-256 of `latte dataset generate --samples 20 --seed 300 --language templates` as
    // written before the two options existed: the paper's distribution is untouched. (Free
    // language follows the lexicon's table, which grows.)
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("d.jsonl");
    let cfg = GeneratorConfig {
        language: Language::Templates,
        ..Default::default()
    };
    generate_to_file(
        &path,
        20,
        Shard { index: 0, count: 1 },
        300,
        &cfg,
        Format::Jsonl,
        &|_| {},
    )
    .unwrap();
    assert_eq!(
        crate::durable::sha256_file(&path).unwrap(),
        "a4a7a9b0880b0c28349a81b2ee57639bf220916eae18708242130310ad3210fe"
    );
}

#[test]
fn planar_and_near_path_samples_are_shaped_as_asked() {
    let cfg = GeneratorConfig {
        planar: 1.0,
        near_path: 1.0,
        ..Default::default()
    };
    for i in 0..200 {
        let (s, label) = generate_sample(&mut sample_rng(11, i), &cfg);
        let plane = s.input_traj[0].position[2];
        assert!(
            s.input_traj.iter().all(|w| w.position[2] == plane),
            "a planar sample's path leaves its plane: {}",
            s.text
        );
        for (k, p) in s.obj_poses.iter().enumerate() {
            let nearest = s
                .input_traj
                .iter()
                .map(|w| distance3(w.position, *p))
                .fold(f64::INFINITY, f64::min);
            if label.field.object() == Some(k) {
                assert!(
                    nearest <= NEAR_PATH_RANGE.end + 1e-9,
                    "the named object is {nearest:.3} from the path: {}",
                    s.text
                );
            } else {
                assert!(
                    PLANAR_OBJECT_HEIGHT.contains(&(p[2] - plane)),
                    "an object {:.3} off the plane",
                    p[2] - plane
                );
            }
        }
    }
    // A share draws about that share.
    let cfg = GeneratorConfig {
        planar: 0.3,
        ..Default::default()
    };
    let flat = (0..300)
        .filter(|&i| {
            let (s, _) = generate_sample(&mut sample_rng(12, i), &cfg);
            s.input_traj
                .iter()
                .all(|w| w.position[2] == s.input_traj[0].position[2])
        })
        .count();
    assert!(
        (60..=120).contains(&flat),
        "{flat} of 300 planar at a share of 0.3"
    );
    let bad = GeneratorConfig {
        near_path: -0.1,
        ..Default::default()
    };
    assert!(
        bad.validate()
            .unwrap_err()
            .to_string()
            .contains("--near-path")
    );
}
