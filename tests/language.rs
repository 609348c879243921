//! The sentence encoder, grounding and CLIP, on the real all-MiniLM-L6-v2 weights.

mod common;

use common::*;
use latte_core::dataset::{GeneratorConfig, NameSet, generate};
use latte_core::language::{Grounder, clip, models, sentence::cosine};

fn sim(a: &str, b: &str) -> f32 {
    let e = encoder();
    let v = e.encode_batch(&[a, b]).unwrap();
    cosine(&v[0], &v[1])
}

#[test]
fn fixed_similarities_match_an_independent_computation() {
    // Published sentence-transformers quick-start values and a float64 numpy re-implementation.
    let cases = [
        (
            "The weather is lovely today.",
            "It's so sunny outside!",
            0.6660,
        ),
        (
            "The weather is lovely today.",
            "He drove to the stadium.",
            0.1046,
        ),
        ("It's so sunny outside!", "He drove to the stadium.", 0.1411),
        ("walk closer to the cup", "cup", 0.640),
        ("walk closer to the cup", "laptop", 0.141),
        ("cup", "bottle", 0.491),
        ("cup", "laptop", 0.307),
    ];
    for (a, b, want) in cases {
        let got = sim(a, b);
        assert!(
            (got - want).abs() < 1.5e-3,
            "cos({a:?}, {b:?}) = {got}, expected {want}"
        );
    }
    assert!(sim("cup", "mug") > sim("cup", "laptop") + 0.2);
}

#[test]
fn embeddings_are_unit_length_and_cached() {
    let e = encoder();
    let a = e.encode("go slower near the glass").unwrap();
    let n: f32 = a.iter().map(|x| x * x).sum::<f32>().sqrt();
    assert!((n - 1.0).abs() < 1e-5);
    assert_eq!(a.len(), 384);
    let b = e.encode("go slower near the glass").unwrap();
    assert!(
        std::sync::Arc::ptr_eq(&a, &b),
        "the second lookup should come from the cache"
    );
    // Batched and single encodings agree (padding must not leak into the mean).
    let batch = e
        .encode_uncached(&[
            "go slower near the glass",
            "a much longer sentence about keeping away from the laptop on the desk",
        ])
        .unwrap();
    let d: f32 = batch[0]
        .iter()
        .zip(a.iter())
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f32::max);
    assert!(d < 1e-5, "batched differs by {d}");
}

#[test]
fn row_kernels_agree_with_candle_transformers_bert() {
    use latte_core::language::{Backend, SentenceEncoder};
    let e = encoder();
    if e.backend() != Backend::RowKernels {
        println!("the encoder runs on candle here (no AVX2/FMA, or LATTE_SENTENCE_BACKEND)");
        return;
    }
    let dir = models::require(&models::SENTENCE_ENCODER, &models::models_dir(None)).unwrap();
    let candle =
        SentenceEncoder::load_with(&dir, models::SENTENCE_ENCODER.repo, None, Backend::Candle)
            .unwrap();
    let long = "keep well away from the glass vase on the left side of the kitchen table while \
                moving slowly and carefully past the red kettle and the stack of white plates";
    let texts = [
        "go slower near the glass",
        "cup",
        "",
        "please go a little slower when passing close to the glass now",
        long,
    ];
    // One batch (the candle side pads it), and each text alone.
    let mut pairs = vec![(
        e.encode_uncached(&texts).unwrap(),
        candle.encode_uncached(&texts).unwrap(),
    )];
    for t in texts {
        pairs.push((
            e.encode_uncached(&[t]).unwrap(),
            candle.encode_uncached(&[t]).unwrap(),
        ));
    }
    let mut worst = 0f32;
    for (got, want) in pairs {
        for (g, w) in got.iter().zip(&want) {
            worst = g
                .iter()
                .zip(w)
                .map(|(a, b)| (a - b).abs())
                .fold(worst, f32::max);
        }
    }
    println!("row kernels vs candle-transformers bert: max |Δ| = {worst:e}");
    assert!(worst < 1e-5, "{worst}");
}

fn accuracy(names: NameSet, n: usize) -> (f64, usize) {
    let grounder = Grounder::new(encoder());
    let cfg = GeneratorConfig {
        names,
        ..Default::default()
    };
    let samples = generate(n, 77, &cfg, &|_| {});
    let (mut hits, mut total) = (0, 0);
    for s in &samples {
        let Some(truth) = s.referred_object() else {
            continue;
        };
        let g = grounder.ground_names(&s.text, &s.obj_names).unwrap();
        total += 1;
        hits += (g.referred == Some(truth)) as usize;
    }
    (hits as f64 / total as f64, total)
}

#[test]
fn grounding_finds_the_named_object_in_generated_commands() {
    let (acc, n) = accuracy(NameSet::Train, 600);
    println!(
        "target accuracy, training names: {:.1}% of {n}",
        100.0 * acc
    );
    assert!(acc >= 0.97, "{acc}");
    let (acc, n) = accuracy(NameSet::Heldout, 600);
    println!(
        "target accuracy, held-out names: {:.1}% of {n}",
        100.0 * acc
    );
    assert!(acc >= 0.95, "{acc}");
}

#[test]
fn grounding_understands_paraphrases_and_object_free_commands() {
    let grounder = Grounder::new(encoder());
    let (mut hits, mut total, mut free_ok, mut free) = (0, 0, 0, 0);
    let all = PARAPHRASES
        .iter()
        .chain(FRESH_PARAPHRASES)
        .map(|(scene, command, object, _)| (*scene, *command, *object))
        .chain(
            GROUNDING_PARAPHRASES
                .iter()
                .map(|(scene, command, object)| (*scene, *command, Some(*object))),
        );
    for (scene, command, object) in all {
        let s = scene_named(scene);
        let g = grounder.ground_names(command, &s.object_names()).unwrap();
        let got = g.referred.map(|i| s.objects[i].name.as_str());
        match object {
            Some(o) => {
                total += 1;
                hits += (got == Some(o)) as usize;
                if got != Some(o) {
                    println!("miss: {command:?} → {got:?} (scores {:?})", g.scores);
                }
            }
            None => {
                free += 1;
                free_ok += got.is_none() as usize;
            }
        }
    }
    println!(
        "paraphrase grounding: {hits}/{total}; object-free commands left unassigned: {free_ok}/{free}"
    );
    assert!(total >= 60 && hits as f64 >= 0.9 * total as f64);
    assert!(free_ok as f64 >= 0.8 * free as f64);
}

/// Commands that name one object in words no template uses, written for grounding alone (the
/// field engine's sets above also count).
const GROUNDING_PARAPHRASES: &[(&str, &str, &str)] = &[
    ("kitchen", "give the kettle a wide berth", "kettle"),
    ("kitchen", "hurry past the toaster", "toaster"),
    ("kitchen", "ease off around the bowl", "bowl"),
    ("kitchen", "brush right up against the plate", "plate"),
    ("kitchen", "steer well clear of the knife", "knife"),
    ("kitchen", "creep by the spoon", "spoon"),
    ("kitchen", "tiptoe around the jar", "jar"),
    ("kitchen", "swing wide of the phone", "phone"),
    ("kitchen", "hover over the laptop carefully", "laptop"),
    ("kitchen", "hurry along beside the mug", "mug"),
    ("kitchen", "slow right down by the teapot", "teapot"),
    ("kitchen", "hug the bottle", "bottle"),
    ("room", "shy away from the sofa", "sofa"),
    ("room", "skirt around the lamp widely", "lamp"),
    ("room", "brush past the plant leaves", "plant"),
    ("room", "rush by the television", "television"),
    ("room", "squeeze in tight against the chair", "chair"),
    ("room", "take it easy alongside the bookcase", "bookcase"),
    ("floor", "retreat from the traffic cone", "traffic cone"),
    ("floor", "scoot along the crate slowly", "crate"),
    ("floor", "nudge toward the bucket", "bucket"),
    ("floor", "dodge the ball by a wide margin", "ball"),
    ("floor", "cruise past the toolbox briskly", "toolbox"),
];

fn scene_named(name: &str) -> latte_core::scene::Scene {
    scene(name)
}

#[test]
fn clip_full_path_on_a_tiny_model() {
    use candle_core::{DType, Device, Tensor};
    use candle_nn::{VarBuilder, VarMap};
    use candle_transformers::models::clip::ClipModel;

    let dir = out_dir("tiny-clip");
    // A word-level tokenizer whose end-of-text id is the highest, as CLIP's pooling expects.
    let words = [
        "<|startoftext|>",
        "a",
        "red",
        "cup",
        "blue",
        "laptop",
        "photo",
        "of",
        "the",
        "[UNK]",
        "<|endoftext|>",
    ];
    let vocab: serde_json::Map<String, serde_json::Value> = words
        .iter()
        .enumerate()
        .map(|(i, w)| (w.to_string(), serde_json::json!(i)))
        .collect();
    let tok = serde_json::json!({
        "version": "1.0", "truncation": null, "padding": null, "added_tokens": [], "normalizer": null,
        "pre_tokenizer": {"type": "Whitespace"}, "post_processor": null, "decoder": null,
        "model": {"type": "WordLevel", "vocab": vocab, "unk_token": "[UNK]"}
    });
    std::fs::write(dir.join("tokenizer.json"), tok.to_string()).unwrap();
    let cfg = clip::tiny_config(words.len());
    let vm = VarMap::new();
    ClipModel::new(VarBuilder::from_varmap(&vm, DType::F32, &Device::Cpu), &cfg).unwrap();
    // Deterministic weights.
    {
        let data = vm.data().lock().unwrap();
        let mut names: Vec<&String> = data.keys().collect();
        names.sort();
        for (k, name) in names.into_iter().enumerate() {
            let var = &data[name];
            let n = var.elem_count();
            let v: Vec<f32> = (0..n)
                .map(|i| (((i * 7919 + k * 104729) % 2001) as f32 / 1000.0 - 1.0) * 0.05)
                .collect();
            var.set(&Tensor::from_vec(v, var.shape(), &Device::Cpu).unwrap())
                .unwrap();
        }
    }
    vm.save(dir.join("model.safetensors")).unwrap();
    let model = clip::Clip::load(&dir, cfg.clone()).unwrap();
    let img = image::DynamicImage::ImageRgb8(image::RgbImage::from_fn(64, 48, |x, y| {
        image::Rgb([(x * 4) as u8, (y * 5) as u8, 128])
    }));
    let pixels = model.preprocess(&img).unwrap();
    assert_eq!(pixels.dims(), &[3, 32, 32]);
    let sims = model
        .similarity(&["a red cup", "the blue laptop"], &[pixels.clone(), pixels])
        .unwrap();
    assert_eq!((sims.len(), sims[0].len()), (2, 2));
    for row in &sims {
        for s in row {
            assert!(s.is_finite() && (-1.0..=1.0).contains(s));
        }
        assert!((row[0] - row[1]).abs() < 1e-6, "same image, same score");
    }
    assert!(
        (sims[0][0] - sims[1][0]).abs() > 1e-6,
        "different texts should differ"
    );
    // Save / load round trip gives the same embeddings.
    let again = clip::Clip::load(&dir, cfg).unwrap();
    let a = model
        .embed_texts(&["a photo of the cup"])
        .unwrap()
        .flatten_all()
        .unwrap()
        .to_vec1::<f32>()
        .unwrap();
    let b = again
        .embed_texts(&["a photo of the cup"])
        .unwrap()
        .flatten_all()
        .unwrap()
        .to_vec1::<f32>()
        .unwrap();
    assert_eq!(a, b);
    let norm: f32 = a.iter().map(|x| x * x).sum::<f32>().sqrt();
    assert!((norm - 1.0).abs() < 1e-4);

    // Image-mode grounding through the pipeline: a scene whose objects have pictures.
    image::RgbImage::from_pixel(40, 40, image::Rgb([220, 20, 20]))
        .save(dir.join("red.png"))
        .unwrap();
    image::RgbImage::from_pixel(40, 40, image::Rgb([20, 20, 220]))
        .save(dir.join("blue.png"))
        .unwrap();
    let mut scene = scene_named("tabletop");
    scene.objects.truncate(2);
    scene.objects[0].image = Some("red.png".into());
    scene.objects[1].image = Some("blue.png".into());
    let pipeline = latte_core::pipeline::Pipeline::new(encoder(), None)
        .unwrap()
        .with_clip(std::sync::Arc::new(again));
    let ground = |scene: &latte_core::scene::Scene| {
        pipeline
            .edit(&latte_core::pipeline::EditRequest {
                engine: latte_core::pipeline::Engine::Field,
                images_dir: Some(&dir),
                strength: 1.0,
                object: None,
                ..latte_core::pipeline::EditRequest::new(scene, "a red cup")
            })
            .unwrap()
            .grounding
    };
    let g = ground(&scene);
    assert_eq!(g.mode, latte_core::language::GroundingMode::Image);
    assert_eq!(g.scores.len(), 2);
    assert!((g.probs.iter().sum::<f32>() - 1.0).abs() < 1e-5);
    // Without images the same pipeline falls back to the names.
    scene.objects[1].image = None;
    assert_eq!(
        ground(&scene).mode,
        latte_core::language::GroundingMode::Text
    );
}

/// The softmax temperature is calibrated: at TEXT_TEMPERATURE the mean confidence of the argmax
/// matches the accuracy on generated commands (within 1 point), while four times as soft would
/// be clearly under-confident; so it sits near the softest calibrated value (about 0.1 here),
/// keeping some signal about runner-up objects for the model.
#[test]
fn grounding_temperature_is_calibrated() {
    let grounder = Grounder::new(encoder());
    let samples = generate(400, 91, &GeneratorConfig::default(), &|_| {});
    let mut rows = Vec::new();
    for s in &samples {
        let Some(truth) = s.referred_object() else {
            continue;
        };
        rows.push((
            grounder.ground_names(&s.text, &s.obj_names).unwrap().scores,
            truth,
        ));
    }
    let stats = |t: f32| {
        let (mut conf, mut hits, mut nll) = (0.0, 0.0, 0.0);
        for (scores, truth) in &rows {
            let p = latte_core::language::grounding::softmax(scores, t);
            let best = p
                .iter()
                .enumerate()
                .max_by(|a, b| a.1.total_cmp(b.1))
                .unwrap()
                .0;
            conf += p[best] as f64;
            hits += (best == *truth) as u8 as f64;
            nll -= (p[*truth].max(1e-12) as f64).ln();
        }
        let n = rows.len() as f64;
        (conf / n, hits / n, nll / n)
    };
    for t in [0.01, 0.02, 0.03, 0.05, 0.08, 0.12, 0.2] {
        let (c, a, l) = stats(t);
        println!("T = {t:.2}: mean confidence {c:.3}, accuracy {a:.3}, NLL {l:.3}");
    }
    let t = latte_core::language::grounding::TEXT_TEMPERATURE;
    let (c, a, _) = stats(t);
    assert!(
        (c - a).abs() <= 0.01,
        "T {t}: confidence {c} vs accuracy {a}"
    );
    let (c4, a4, _) = stats(4.0 * t);
    assert!(
        a4 - c4 > 0.05,
        "a much softer temperature would still be calibrated ({c4} vs {a4})"
    );
}

/// `latte apply`'s JSON report of a command on a scene file (field engine).
fn report_on(scene: &str, command: &str) -> serde_json::Value {
    let out = run_ok(&mut apply_field(command, &root().join(scene)));
    serde_json::from_slice(&out.stdout).unwrap()
}

/// [`report_on`] with WordNet switched off (`LATTE_WORDNET=off`).
fn report_on_without_wordnet(scene: &str, command: &str) -> serde_json::Value {
    let mut without = apply_field(command, &root().join(scene));
    let out = run_ok(without.env("LATTE_WORDNET", "off"));
    serde_json::from_slice(&out.stdout).unwrap()
}

/// Grounding as `latte apply` does it on a scene file: the referred object's name.
fn referred_on(scene: &str, command: &str) -> Option<String> {
    report_on(scene, command)["referred"]
        .as_str()
        .map(String::from)
}

/// Each (scene, command, object) refers to that object.
fn assert_referred(cases: &[(&str, &str, &str)]) {
    for &(scene, command, want) in cases {
        assert_eq!(
            referred_on(scene, command).as_deref(),
            Some(want),
            "{scene}: {command}"
        );
    }
}

#[test]
fn objects_are_found_by_colour_shape_and_size_words() {
    // The workshop floor has a brown crate and a red toolbox (both boxes), a blue bucket and
    // a red ball; the tabletop's bottle is its tallest object.
    let cases = [
        ("scenes/floor.ron", "keep away from the red box", "toolbox"),
        ("scenes/floor.ron", "go slower near the brown box", "crate"),
        (
            "scenes/floor.ron",
            "stay closer to the blue one please",
            "bucket",
        ),
        ("scenes/floor.ron", "avoid the red sphere", "ball"),
        ("scenes/tabletop.ron", "go around the tallest one", "bottle"),
        (
            "scenes/tabletop.ron",
            "stay away from the coffee cup",
            "cup",
        ),
        // Kind words: a carton is a box, a saucer a plate.
        ("scenes/floor.ron", "avoid the carton", "crate"),
        ("scenes/kitchen.ron", "pass by the saucer", "plate"),
        // A misspelt name is read as the name.
        ("scenes/kitchen.ron", "keep away from the kettel", "kettle"),
        // The longest side across the floor, and the longest against the shortest: the
        // supermarket's display shelf is 2 m wide, the building site's ladder 16 cm deep.
        (
            "assets/eval/scenes/dev-supermarket.ron",
            "keep away from the widest object",
            "display shelf",
        ),
        (
            "assets/eval/scenes/dev-building-site.ron",
            "avoid the thinnest object",
            "ladder",
        ),
        (
            "assets/eval/scenes/dev-building-site.ron",
            "stay clear of the massive one",
            "excavator",
        ),
    ];
    assert_referred(&cases);
}

/// A place among the objects a noun fits picks one of them: left / right by x, front / back by
/// y (front is +y), nearest / farthest from the path, first / last along it; the edit is then
/// read as asked, not as a move to that side.
#[test]
fn objects_are_found_by_where_they_are() {
    // Tabletop: boxes laptop (x −0.32) and phone (0.02, the frontmost, y 0.38); cylinders
    // glass (−0.18, y 0.22), cup (0.05, nearest the path) and bottle (0.28, last along it).
    let cases = [
        ("keep away from the box on the left", "laptop", "further"),
        ("slow down near the right box", "phone", "slower near"),
        ("go closer to the cylinder at the front", "glass", "closer"),
        ("avoid the leftmost cylinder", "glass", "further"),
        ("stay clear of the one at the back", "laptop", "further"),
        ("get nearer to the last object", "bottle", "closer"),
        ("go faster past the nearest object", "cup", "faster near"),
        (
            "keep away from the box furthest to the right",
            "phone",
            "further",
        ),
    ];
    for (command, want, reading) in cases {
        let report = report_on("scenes/tabletop.ron", command);
        assert_eq!(report["referred"].as_str(), Some(want), "{command}");
        let understood = report["understood"].as_str().unwrap_or_default();
        assert!(
            understood.starts_with(&format!("{reading} ")),
            "{command}: {understood}"
        );
    }
    // A side with no object noun is a direction, and moves no object's way.
    let report = report_on("scenes/tabletop.ron", "move to the left");
    assert!(report["referred"].is_null(), "{report}");
}

/// A thing named by what it stands next to or beside, or by a side of another object, is the
/// nearest one there that its noun fits; the object it is measured from, though named word for
/// word, is not the one meant.
#[test]
fn objects_are_found_by_what_they_stand_beside() {
    // Tabletop: the cup is nearest the bottle; the bottle is the only object right of the cup,
    // the laptop the only one left of the glass.
    let cases = [
        (
            "keep away from the thing next to the bottle",
            "cup",
            "further",
        ),
        (
            "slow down near the one to the right of the cup",
            "bottle",
            "slower near",
        ),
        ("go around whatever is left of the glass", "laptop", ""),
        // The noun names its object: what it stands by only says where.
        (
            "get nearer to the laptop beside the glass",
            "laptop",
            "closer",
        ),
    ];
    for (command, want, reading) in cases {
        let report = report_on("scenes/tabletop.ron", command);
        assert_eq!(report["referred"].as_str(), Some(want), "{command}");
        let understood = report["understood"].as_str().unwrap_or_default();
        assert!(understood.starts_with(reading), "{command}: {understood}");
    }
    // Of two crates, the one next to the delivery van.
    let report = report_on(
        "assets/eval/scenes/loading-bay.ron",
        "keep well clear of the crate by the delivery van",
    );
    assert_eq!(report["referred"].as_str(), Some("crate 1"), "{report}");
}

#[test]
fn objects_no_table_lists_are_found_through_the_dictionary() {
    // WordNet (Debian's wordnet-base, in the README's apt line): a steam shovel is an excavator
    // (one synset), an outhouse a kind of toilet, a kid the only person on the supermarket floor.
    // ("The digger" is found without WordNet too now: the other-names table has it.)
    let cases = [
        (
            "assets/eval/scenes/dev-building-site.ron",
            "stay away from the steam shovel",
            "excavator",
        ),
        (
            "assets/eval/scenes/dev-building-site.ron",
            "stay away from the outhouse",
            "portable toilet",
        ),
        (
            "assets/eval/scenes/dev-supermarket.ron",
            "slow down near the kid",
            "shopper",
        ),
        // People mean a person by "the human" (WordNet files it under the hominids).
        (
            "assets/eval/scenes/dev-supermarket.ron",
            "steer clear of the human",
            "shopper",
        ),
    ];
    // A general word for the one object of its kind: a freezer is an appliance (WordNet's
    // sense of an appliance as a device had sent it to the display shelf, a support).
    assert_eq!(
        referred_on(
            "assets/eval/scenes/dev-supermarket.ron",
            "go around the appliance"
        )
        .as_deref(),
        Some("freezer")
    );
    for (scene, command, want) in cases {
        assert_eq!(
            referred_on(scene, command).as_deref(),
            Some(want),
            "{command}"
        );
        // Without the dictionary the names and embeddings alone get these wrong.
        let report = report_on_without_wordnet(scene, command);
        assert_ne!(
            report["referred"].as_str(),
            Some(want),
            "{command} without WordNet"
        );
    }
}

#[test]
fn things_named_the_other_side_of_the_atlantic_are_found() {
    // `assets/names/everyday-names.tsv`: "cool box" is British for a cooler (an ice chest in
    // WordNet), "JCB" a digger; "esky" and "till" were added from the development files.
    assert_referred(&[
        (
            "assets/eval/scenes/dev-forecourt.ron",
            "stay away from the cool box",
            "ice chest",
        ),
        (
            "assets/eval/scenes/dev-forecourt.ron",
            "go slower past the esky",
            "ice chest",
        ),
        (
            "assets/eval/scenes/dev-building-site.ron",
            "keep away from the JCB",
            "excavator",
        ),
        (
            "assets/eval/scenes/dev-supermarket.ron",
            "avoid the till",
            "checkout counter",
        ),
        // An other name counts through WordNet only when WordNet has it whole: "cooler" is
        // British "cool box", which read by its head noun would be the fruit crate (a box).
        (
            "assets/eval/scenes/dev-supermarket.ron",
            "avoid the cooler",
            "freezer",
        ),
        // A parrot is "a copycat" in WordNet, a person by a rarer sense: not for "the human".
        (
            "assets/eval/scenes/dev-petshop.ron",
            "slow down near the human",
            "shop assistant",
        ),
    ]);
}

#[test]
fn a_broken_dictionary_is_reported_and_grounding_goes_on_without_it() {
    // A directory that is no WordNet: one clear line on stderr, and names still ground.
    let dir = out_dir("broken-wordnet");
    std::fs::write(dir.join("index.noun"), "not a wordnet index\n").unwrap();
    let mut apply = apply_field(
        "keep away from the laptop",
        &root().join("scenes/tabletop.ron"),
    );
    let out = run_ok(apply.env("LATTE_WORDNET", &dir));
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(
        stderr.contains("grounding without WordNet")
            && stderr.contains("data.noun")
            && stderr.contains("wordnet-base"),
        "{stderr}"
    );
    let report: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(report["referred"], "laptop");
}

#[test]
fn a_command_that_names_no_object_is_left_unchanged_with_the_candidates() {
    let out = run_ok(&mut apply_field(
        "keep away from the xylophone",
        &root().join("scenes/tabletop.ron"),
    ));
    let report: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert!(report["referred"].is_null());
    let warning = report["warnings"][0].as_str().unwrap();
    assert!(warning.contains("best candidates"), "{warning}");
    assert_eq!(report["modified"], report["original"]);
    // Generic words alone pick nothing either.
    assert_eq!(
        latte_core::language::grounding::reference_phrases(
            "go slower near the thing over there",
            None
        ),
        Vec::<String>::new()
    );
}

#[test]
fn eval_grounding_scores_a_reference_file_and_names_a_bad_line() {
    let dir = out_dir("eval-grounding");
    let good = dir.join("refs.jsonl");
    std::fs::write(
        &good,
        "{\"scene\": \"scenes/floor.ron\", \"text\": \"avoid the red box\", \"object\": \"toolbox\", \"kind\": \"attribute\"}\n\
         {\"scene\": \"scenes/floor.ron\", \"text\": \"go near the ball\", \"object\": \"ball\", \"kind\": \"name\"}\n\
         {\"scene\": \"scenes/floor.ron\", \"text\": \"go much faster\", \"object\": null, \"kind\": \"none\"}\n",
    )
    .unwrap();
    let report_of = |file: &std::path::Path, extra: &[&str]| -> serde_json::Value {
        let out = run_ok(
            latte()
                .current_dir(root())
                .args(["eval", "--grounding"])
                .arg(file)
                .arg("--json")
                .args(extra),
        );
        serde_json::from_slice(&out.stdout).unwrap()
    };
    let report = report_of(&good, &[]);
    assert_eq!(report["total"], 3);
    assert_eq!(report["correct"], 3);
    // A command that names no object is right only when nothing is grounded.
    let named = dir.join("named.jsonl");
    std::fs::write(
        &named,
        "{\"scene\": \"scenes/floor.ron\", \"text\": \"go near the ball\", \"object\": null}\n",
    )
    .unwrap();
    let report = report_of(&named, &["--show-misses"]);
    assert_eq!(report["correct"], 0);
    assert_eq!(report["misses"][0]["grounded"], "ball");
    // Misses are counted, and listed only on request (a held-out set stays unread).
    let missing = dir.join("miss.jsonl");
    std::fs::write(
        &missing,
        "{\"scene\": \"scenes/floor.ron\", \"text\": \"go near the ball\", \"object\": \"crate\", \"kind\": \"name\"}\n",
    )
    .unwrap();
    let eval = |extra: &[&str]| {
        let out = run_ok(
            latte()
                .current_dir(root())
                .args(["eval", "--grounding"])
                .arg(&missing)
                .args(extra),
        );
        String::from_utf8_lossy(&out.stdout).to_string()
    };
    let quiet = eval(&[]);
    assert!(
        quiet.contains("1 missed")
            && !quiet.contains("miss: ")
            && quiet.contains("dictionary: WordNet in"),
        "{quiet}"
    );
    let shown = eval(&["--show-misses"]);
    assert!(shown.contains("miss: \"go near the ball\""), "{shown}");
    // A bad line fails the run (exit 1) with a message naming the file and line.
    let refused = |name: &str, line: &str| {
        let file = dir.join(name);
        std::fs::write(&file, line).unwrap();
        let out = latte()
            .current_dir(root())
            .args(["eval", "--grounding"])
            .arg(&file)
            .output()
            .unwrap();
        assert_eq!(out.status.code(), Some(1), "{name}");
        String::from_utf8_lossy(&out.stderr).to_string()
    };
    let err = refused(
        "bad.jsonl",
        "{\"scene\": \"scenes/floor.ron\", \"text\": \"avoid the box\", \"object\": \"unicorn\"}\n",
    );
    assert!(
        err.contains("bad.jsonl:1") && err.contains("\"object\""),
        "{err}"
    );
    // A line without "object" is an error, not a command that names nothing.
    let err = refused(
        "forgot.jsonl",
        "{\"scene\": \"scenes/floor.ron\", \"text\": \"avoid the box\"}\n",
    );
    assert!(err.contains("forgot.jsonl:1"), "{err}");
}

#[test]
fn colours_said_after_the_noun_or_by_other_names_find_their_object() {
    // Supermarket aisle (development scene): five boxes, one of them the blue display shelf
    // and the grey shopping trolley first along the path; building site: the yellow excavator
    // among six objects; the living room's chair is the tan box (light brown).
    let cases = [
        (
            "assets/eval/scenes/dev-supermarket.ron",
            "slow down near the box in blue",
            "display shelf",
        ),
        (
            "assets/eval/scenes/dev-supermarket.ron",
            "keep away from the box that is painted blue",
            "display shelf",
        ),
        (
            "assets/eval/scenes/dev-building-site.ron",
            "keep away from the thing in yellow",
            "excavator",
        ),
        ("scenes/room.ron", "slow down near the tan box", "chair"),
        (
            "assets/eval/scenes/dev-supermarket.ron",
            "go around the box nearest the start",
            "shopping trolley",
        ),
        (
            "assets/eval/scenes/dev-building-site.ron",
            "keep away from the box furthest along",
            "portable toilet",
        ),
    ];
    assert_referred(&cases);
}

#[test]
fn a_relative_in_wordnet_yields_to_a_clearly_better_name_match() {
    // WordNet files a cash register under boxes (a cashbox with an adding machine), so it and
    // the supermarket's fruit crate are relatives; the checkout counter's name is the much
    // better match. A synonym or a kind still counts on its own ("the loo", a toilet).
    let cases = [
        (
            "assets/eval/scenes/dev-supermarket.ron",
            "stay away from the cash register",
            "checkout counter",
        ),
        (
            "assets/eval/scenes/dev-building-site.ron",
            "slow down near the loo",
            "portable toilet",
        ),
    ];
    assert_referred(&cases);
}

#[test]
fn a_command_as_near_two_opposite_templates_is_left_unchanged() {
    // The table reads none of these; the nearest templates ask opposite changes ("reduce the
    // distance to the object" and "keep your distance from the object"; the left side and the
    // right side), so the field engine says so rather than guess.
    for command in ["distance from the cup", "the side"] {
        let report = report_on("scenes/tabletop.ron", command);
        let warning = report["warnings"][0].as_str().unwrap_or_default();
        assert!(warning.contains("reads two ways"), "{command}: {warning}");
        assert_eq!(report["modified"], report["original"], "{command}");
    }
}

#[test]
fn a_speed_change_names_an_object_only_where_the_command_puts_it() {
    // "Take the milking slower" likens the milking to the milk churn (0.63) but asks for a
    // slower run: put by nothing, a speed change names no object by likeness alone.
    for (scene, command) in [
        ("assets/eval/scenes/barn.ron", "take the milking slower"),
        ("assets/eval/scenes/loading-bay.ron", "speed up the loading"),
        ("scenes/tabletop.ron", "hurry through the task"),
    ] {
        let report = report_on(scene, command);
        assert!(report["referred"].is_null(), "{command}: {report}");
        let understood = report["understood"].as_str().unwrap_or_default();
        assert!(understood.contains("everywhere"), "{command}: {understood}");
    }
    // Without WordNet a synonym has only its likeness to go by, and grounding is as before.
    let report =
        report_on_without_wordnet("assets/eval/scenes/barn.ron", "take the milking slower");
    assert_eq!(report["referred"].as_str(), Some("milk churn"), "{report}");
    // Put by the thing, or said of it in a clause of its own, a likeness still names it; a
    // name said word for word always does.
    assert_referred(&[
        (
            "assets/eval/scenes/hangar.ron",
            "slow down near the fuel",
            "fuel truck",
        ),
        (
            "scenes/kitchen.ron",
            "the brew pot is hot, go gently",
            "teapot",
        ),
        ("scenes/kitchen.ron", "take the kettle slower", "kettle"),
    ]);
}

#[test]
fn a_thing_said_with_a_any_or_no_determiner_is_grounded() {
    // "a digger" was no noun phrase; "near any birds" and "around barriers" put no speed
    // change by a thing, and WordNet's floor for an unplaced change held the parrot and the
    // barrier back.
    assert_referred(&[
        (
            "assets/eval/scenes/dev-building-site.ron",
            "keep away from a digger",
            "excavator",
        ),
        (
            "assets/eval/scenes/dev-petshop.ron",
            "slow down near any birds",
            "parrot",
        ),
        (
            "assets/eval/scenes/dev-building-site.ron",
            "slow down around barriers",
            "traffic barrier",
        ),
    ]);
    // "a" before a degree or a pace names nothing.
    for (scene, command) in [
        (
            "assets/eval/scenes/dev-petshop.ron",
            "take a gentler pace overall",
        ),
        ("assets/eval/scenes/dev-schoolroom.ron", "go up a bit"),
    ] {
        let report = report_on(scene, command);
        assert!(report["referred"].is_null(), "{command}: {report}");
    }
    // "Fruit" is first a thing (also the fruit of one's labour); "a jog" is a pace, which a
    // likeness alone (without WordNet) had taken for the parrot.
    assert_referred(&[(
        "assets/eval/scenes/dev-schoolroom.ron",
        "keep away from any fruit",
        "apple",
    )]);
    let report = report_on_without_wordnet("assets/eval/scenes/dev-petshop.ron", "go at a jog");
    assert!(report["referred"].is_null(), "{report}");
}

#[test]
fn a_bare_noun_after_a_verb_of_avoiding_or_a_word_of_heed_is_grounded() {
    // No noun phrase was read in these: the diggers and the birds were not found, and the
    // floor for a speed change put nowhere held the teacher back.
    assert_referred(&[
        (
            "assets/eval/scenes/dev-building-site.ron",
            "avoid diggers",
            "excavator",
        ),
        (
            "assets/eval/scenes/dev-petshop.ron",
            "careful with birds",
            "parrot",
        ),
        (
            "assets/eval/scenes/dev-schoolroom.ron",
            "there are teachers about, ease off",
            "teacher",
        ),
        // A box is also a blow: the noun is read as it is commonly used.
        (
            "assets/eval/scenes/dev-supermarket.ron",
            "go slower, there are fruit boxes",
            "fruit crate",
        ),
        // A plural other name by its singular ("cool box": an ice chest).
        (
            "assets/eval/scenes/dev-forecourt.ron",
            "look out for cool boxes",
            "ice chest",
        ),
    ]);
    // "Sharp" is a noun too, but not the one "sharp turns" says: nothing is named.
    let report = report_on(
        "assets/eval/scenes/dev-building-site.ron",
        "avoid sharp turns",
    );
    assert!(report["referred"].is_null(), "{report}");
}

#[test]
fn the_owner_before_a_possessive_names_the_object() {
    // "The digger's bucket" read one phrase, "diggers bucket": a bucket, which is no object.
    assert_referred(&[
        (
            "assets/eval/scenes/dev-building-site.ron",
            "don't touch the digger's bucket",
            "excavator",
        ),
        (
            "assets/eval/scenes/dev-hotel-room.ron",
            "keep clear of the porter's trolley",
            "bellhop",
        ),
        (
            "assets/eval/scenes/dev-building-site.ron",
            "give the loo's door some space",
            "portable toilet",
        ),
    ]);
    // What the robot owns is no object.
    let report = report_on(
        "assets/eval/scenes/dev-building-site.ron",
        "slow the gripper's descent",
    );
    assert!(report["referred"].is_null(), "{report}");
}

#[test]
fn a_word_of_heed_before_a_thing_names_it_in_a_speed_change() {
    // "For the trolley of books" and "careful with the water feature" point at a thing that
    // only a likeness finds (0.81, 0.46): the speed change is near it.
    assert_referred(&[
        (
            "assets/eval/scenes/library.ron",
            "slow down for the trolley of books",
            "book cart",
        ),
        (
            "assets/eval/scenes/garden.ron",
            "careful with the water feature, slow down",
            "fountain",
        ),
    ]);
    // Before an act or a time the same words point at nothing in the scene.
    for (scene, command) in [
        (
            "assets/eval/scenes/dev-petshop.ron",
            "take it slow with the feeding",
        ),
        (
            "assets/eval/scenes/dev-supermarket.ron",
            "go faster because of the rush hour",
        ),
    ] {
        let report = report_on(scene, command);
        assert!(report["referred"].is_null(), "{command}: {report}");
    }
}
