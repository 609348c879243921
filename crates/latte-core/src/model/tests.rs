use super::*;
use crate::dataset::{GeneratorConfig, generate};
use crate::model::network::huber;
use candle_nn::{AdamW, Optimizer, ParamsAdamW};

fn params(cfg: &ModelConfig) -> usize {
    let vm = VarMap::new();
    Latte::new(VarBuilder::from_varmap(&vm, DType::F32, &Device::Cpu), cfg).unwrap();
    vm.all_vars().iter().map(|v| v.elem_count()).sum()
}

#[test]
fn reference_layout_reproduces_table_one() {
    // Paper Table I: 1 enc / 3 dec / d 256 = 4.42M; the 1/5/400 row is 11.6M (printed as 11.2M).
    assert_eq!(params(&ModelConfig::reference_layout(1, 3, 256)), 4_422_148);
    assert_eq!(
        params(&ModelConfig::reference_layout(1, 5, 400)),
        11_614_948
    );
    let m = |p: usize| (p as f64 / 1e5).round() / 10.0;
    assert_eq!(m(params(&ModelConfig::reference_layout(2, 3, 256))), 4.9);
    assert_eq!(m(params(&ModelConfig::reference_layout(1, 5, 256))), 6.0);
}

/// Deterministic pseudo sentence embeddings, so these tests need no model files.
fn fake_text(text: &str, dim: usize) -> crate::language::Embedding {
    let mut h: u64 = 1469598103934665603;
    for b in text.bytes() {
        h = (h ^ b as u64).wrapping_mul(1099511628211);
    }
    let v: Vec<f32> = (0..dim)
        .map(|i| ((h.wrapping_add(i as u64 * 2654435761) % 1000) as f32 / 500.0 - 1.0) * 0.1)
        .collect();
    std::sync::Arc::new(v)
}

fn inputs(n: usize, dim: usize) -> Vec<(ModelInput, Vec<crate::trajectory::Waypoint>)> {
    generate(n, 5, &GeneratorConfig::default(), &|_| {})
        .into_iter()
        .map(|s| {
            let m = s.obj_names.len();
            (
                ModelInput {
                    text: fake_text(&s.text, dim),
                    locality: s.locality_factor,
                    grounding: (0..m)
                        .map(|i| {
                            if s.referred_object() == Some(i) {
                                0.9
                            } else {
                                0.1 / m as f32
                            }
                        })
                        .collect(),
                    objects: s.obj_poses.clone(),
                    waypoints: s.input_traj.clone(),
                },
                s.output_traj.clone(),
            )
        })
        .collect()
}

fn tiny(decoder: DecoderKind) -> ModelConfig {
    ModelConfig {
        d_model: 32,
        heads: 4,
        dff: 64,
        head_hidden: 32,
        head_layers: 2,
        text_dim: 16,
        decoder,
        ..ModelConfig::small()
    }
}

/// A random network, the same on every run: candle's CPU generator cannot be seeded, so each
/// randomly initialised variable is drawn again from a seeded generator at the scale of its
/// fan-in (constant ones, such as layer norms, are kept). Its output layer is randomised too:
/// zero-initialised (as for training), the model would ignore its inputs and the equalities
/// below could not fail.
fn net(cfg: &ModelConfig) -> (VarMap, Latte) {
    use rand::{Rng, SeedableRng};
    let vm = VarMap::new();
    let n = Latte::new(VarBuilder::from_varmap(&vm, DType::F32, &Device::Cpu), cfg).unwrap();
    let data = vm.data().lock().unwrap();
    let mut names: Vec<&String> = data.keys().collect();
    names.sort();
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(17);
    for name in names {
        let var = &data[name];
        let values: Vec<f32> = var.as_tensor().flatten_all().unwrap().to_vec1().unwrap();
        let constant = values.iter().all(|v| *v == values[0]);
        let out = name.starts_with("out.");
        if constant && !out {
            continue;
        }
        let dims = var.shape().dims();
        let fan_in: usize = dims.iter().skip(1).product::<usize>().max(1);
        // Uniform with the variance of N(0, 1/fan_in), or N(0, 0.5²) for the output layer.
        let std = if out {
            0.5
        } else {
            (1.0 / fan_in as f64).sqrt()
        };
        let bound = 3f64.sqrt() * std;
        let drawn: Vec<f32> = (0..values.len())
            .map(|_| rng.random_range(-bound..bound) as f32)
            .collect();
        var.set(&Tensor::from_vec(drawn, var.shape(), &Device::Cpu).unwrap())
            .unwrap();
    }
    drop(data);
    (vm, n)
}

/// The same weights as plain tensors, as a loaded model has them (not variables).
fn frozen(vm: &VarMap, cfg: &ModelConfig) -> Latte {
    let tensors: std::collections::HashMap<String, Tensor> = vm
        .data()
        .lock()
        .unwrap()
        .iter()
        .map(|(k, v)| (k.clone(), v.as_tensor().detach()))
        .collect();
    Latte::new(
        VarBuilder::from_tensors(tensors, DType::F32, &Device::Cpu),
        cfg,
    )
    .unwrap()
}

fn max_diff(a: &Tensor, b: &Tensor) -> f32 {
    network::max_abs(&(a - b).unwrap()).unwrap()
}

#[test]
fn padded_object_slots_are_invisible() {
    for decoder in [DecoderKind::Parallel, DecoderKind::Autoregressive] {
        let cfg = tiny(decoder);
        let (_, n) = net(&cfg);
        let data = inputs(4, cfg.text_dim);
        let refs: Vec<&ModelInput> = data.iter().map(|d| &d.0).collect();
        let b = make_batch(&refs, &cfg, &Device::Cpu).unwrap();
        let before = n.generate(&b, true).unwrap();
        // Put garbage in the padded slots' geometry: the masked model must not see it.
        let mask = b.object_mask.unsqueeze(2).unwrap();
        let noise = Tensor::ones(b.objects.shape(), DType::F32, &Device::Cpu).unwrap();
        let objects = (b.objects.broadcast_mul(&mask).unwrap()
            + noise.broadcast_mul(&(1.0 - &mask).unwrap()).unwrap())
        .unwrap();
        let b2 = Batch { objects, ..b };
        let after = n.generate(&b2, true).unwrap();
        assert!(max_diff(&before, &after) < 1e-5, "{decoder:?}");
    }
}

#[test]
fn kv_cache_matches_full_recompute() {
    let cfg = tiny(DecoderKind::Autoregressive);
    let (_, n) = net(&cfg);
    let data = inputs(3, cfg.text_dim);
    let refs: Vec<&ModelInput> = data.iter().map(|d| &d.0).collect();
    let b = make_batch(&refs, &cfg, &Device::Cpu).unwrap();
    let cached = n.generate(&b, true).unwrap();
    assert_eq!(cached.dims(), &[3, 40, 4]);
    // Given the cached run's own outputs as the prefix, one full causal pass predicts the same
    // next waypoints (no feedback, so only rounding separates them).
    let prefix = cached.narrow(1, 0, 39).unwrap();
    let teacher = n.forward_teacher(&b, &prefix).unwrap();
    let diff = max_diff(&teacher, &cached.narrow(1, 1, 39).unwrap());
    assert!(diff < 1e-5, "cached steps vs one causal pass: {diff}");
    // Recomputing the prefix each step starts the same way (later steps drift apart by rounding
    // amplified through the feedback of a random net).
    let full = n.generate(&b, false).unwrap();
    let diff = max_diff(
        &cached.narrow(1, 0, 3).unwrap(),
        &full.narrow(1, 0, 3).unwrap(),
    );
    assert!(
        diff < 1e-4,
        "cached vs recomputed generation, first steps: {diff}"
    );
}

#[test]
fn inference_weights_agree_with_the_training_path() {
    // Loaded weights take the half-precision row kernel for one sample's autoregressive steps;
    // a full causal pass over the same prefix (39 rows) takes candle's f32 matmul. Compared
    // step by step with the same inputs, they differ only by the weights' rounding (free-running
    // runs of a random net would amplify it through the feedback).
    let cfg = tiny(DecoderKind::Autoregressive);
    let (vm, _) = net(&cfg);
    let fast = frozen(&vm, &cfg);
    let data = inputs(1, cfg.text_dim);
    let b = make_batch(&[&data[0].0], &cfg, &Device::Cpu).unwrap();
    let stepped = fast.generate(&b, true).unwrap();
    let first = stepped
        .narrow(1, 1, 1)
        .unwrap()
        .broadcast_as(stepped.shape())
        .unwrap();
    assert!(
        max_diff(&stepped, &first) > 0.01,
        "the random net must depend on its inputs"
    );
    let full = fast
        .forward_teacher(&b, &stepped.narrow(1, 0, 39).unwrap())
        .unwrap();
    let diff = max_diff(&full, &stepped.narrow(1, 1, 39).unwrap());
    assert!(
        diff < 1e-2,
        "half-precision steps vs f32 causal pass: {diff}"
    );
}

#[test]
fn save_and_load_give_identical_outputs() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("m.safetensors");
    let cfg = tiny(DecoderKind::Parallel);
    let (vm, n) = net(&cfg);
    save(
        &vm,
        &ModelCard {
            config: cfg.clone(),
            sentence_encoder: "fake".into(),
            training: serde_json::Value::Null,
        },
        &path,
    )
    .unwrap();
    let loaded = LoadedModel::load(&path).unwrap();
    let data = inputs(3, cfg.text_dim);
    let refs: Vec<&ModelInput> = data.iter().map(|d| &d.0).collect();
    let b = make_batch(&refs, &cfg, &Device::Cpu).unwrap();
    assert_eq!(
        max_diff(
            &n.generate(&b, true).unwrap(),
            &loaded.net.generate(&b, true).unwrap()
        ),
        0.0
    );
}

#[test]
fn a_small_set_can_be_overfitted() {
    let cfg = tiny(DecoderKind::Parallel);
    // As `latte train` starts: zero output layer, the naive copy.
    let vm = VarMap::new();
    let n = Latte::new(VarBuilder::from_varmap(&vm, DType::F32, &Device::Cpu), &cfg).unwrap();
    let data = inputs(32, cfg.text_dim);
    let refs: Vec<&ModelInput> = data.iter().map(|d| &d.0).collect();
    let b = make_batch(&refs, &cfg, &Device::Cpu).unwrap();
    let target: Vec<f32> = data
        .iter()
        .flat_map(|d| d.1.iter().flat_map(|w| w.to_array().map(|x| x as f32)))
        .collect();
    let target = Tensor::from_vec(target, (32, 40, 4), &Device::Cpu).unwrap();
    let naive = network::mse(&b.waypoints, &target)
        .unwrap()
        .to_scalar::<f32>()
        .unwrap();
    let mut opt = AdamW::new(
        vm.all_vars(),
        ParamsAdamW {
            lr: 3e-3,
            weight_decay: 0.0,
            ..Default::default()
        },
    )
    .unwrap();
    for _ in 0..600 {
        let loss = huber(&n.forward_parallel(&b).unwrap(), &target, 1.0).unwrap();
        opt.backward_step(&loss).unwrap();
    }
    let fit = network::mse(&n.forward_parallel(&b).unwrap(), &target)
        .unwrap()
        .to_scalar::<f32>()
        .unwrap();
    assert!(fit < 0.1 * naive, "overfit MSE {fit} vs naive {naive}");
}

#[test]
fn outputs_are_finite_for_extreme_inputs() {
    for decoder in [DecoderKind::Parallel, DecoderKind::Autoregressive] {
        let cfg = tiny(decoder);
        let (_, n) = net(&cfg);
        let far = ModelInput {
            text: fake_text("", cfg.text_dim),
            locality: 0.9,
            grounding: vec![1.0, 0.0],
            objects: vec![[1e4, -1e4, 1e4], [0.0, 0.0, 0.0]],
            waypoints: vec![Waypoint::new([0.1; 3], 0.0); 40], // every segment of zero length
        };
        let none = ModelInput {
            objects: vec![],
            grounding: vec![],
            ..far.clone()
        };
        let b = make_batch(&[&far, &none], &cfg, &Device::Cpu).unwrap();
        let out = n
            .generate(&b, true)
            .unwrap()
            .flatten_all()
            .unwrap()
            .to_vec1::<f32>()
            .unwrap();
        assert!(out.iter().all(|v| v.is_finite()), "{decoder:?}");
    }
}

#[test]
fn queries_carry_the_unit_direction_to_the_referred_object_when_configured() {
    let with = tiny(DecoderKind::Parallel);
    assert!(
        with.query_direction,
        "the small preset carries the direction"
    );
    let without = ModelConfig {
        query_direction: false,
        ..with.clone()
    };
    let input = ModelInput {
        text: fake_text("", with.text_dim),
        locality: 0.5,
        grounding: vec![1.0, 0.0],
        objects: vec![[0.0, 0.0, 0.0], [0.2, 0.2, 0.2]],
        waypoints: (0..40)
            .map(|i| Waypoint::new([0.01 * i as f64 - 0.2, 0.1, 0.0], 0.0))
            .collect(),
    };
    let queries = |cfg: &ModelConfig| {
        let b = make_batch(&[&input], cfg, &Device::Cpu).unwrap();
        b.query_features
            .squeeze(0)
            .unwrap()
            .to_vec2::<f32>()
            .unwrap()
    };
    let (q, q0) = (queries(&with), queries(&without));
    assert_eq!((q[0].len(), q0[0].len()), (13, 10));
    for (i, (row, row0)) in q.iter().zip(&q0).enumerate() {
        assert_eq!(
            &row[..10],
            &row0[..],
            "the first ten features are unchanged"
        );
        let p = input.waypoints[i].position;
        let d = (p[0] * p[0] + p[1] * p[1] + p[2] * p[2]).sqrt();
        for c in 0..3 {
            assert!(
                (row[10 + c] as f64 - p[c] / d).abs() < 1e-5,
                "waypoint {i}, axis {c}"
            );
        }
    }
}
