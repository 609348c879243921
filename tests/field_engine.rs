//! The field engine moves trajectories the way paraphrased commands ask, on the example scenes.

mod common;

use common::*;
use latte_core::pipeline::{Edit, EditRequest, Engine, Pipeline};
use latte_core::scene::Scene;

fn field_edit(pipeline: &Pipeline, scene: &Scene, command: &str) -> anyhow::Result<Edit> {
    pipeline.edit(&EditRequest {
        engine: Engine::Field,
        ..EditRequest::new(scene, command)
    })
}

fn score(set: &[(&str, &str, Option<&str>, Effect)]) -> (usize, usize) {
    let pipeline = Pipeline::new(encoder(), None).unwrap();
    let (mut ok, mut total) = (0, 0);
    for (scene_name, command, object, effect) in set {
        let scene = scene(scene_name);
        let r = field_edit(&pipeline, &scene, command).unwrap();
        let target = object
            .and_then(|o| scene.objects.iter().find(|x| x.name == o))
            .map(|o| o.position);
        let good = moved_as_asked(
            *effect,
            &r.original.waypoints,
            &r.modified.waypoints,
            target,
        );
        if !good {
            println!(
                "not as asked: {scene_name}: {command:?} ({effect:?}) understood {:?}",
                r.understood()
            );
        }
        total += 1;
        ok += good as usize;
        assert_eq!(
            r.modified.waypoints[0], r.original.waypoints[0],
            "waypoint 0 moved"
        );
    }
    (ok, total)
}

#[test]
fn paraphrases_move_the_trajectory_as_asked() {
    let (ok, total) = score(PARAPHRASES);
    println!(
        "field engine: {ok}/{total} paraphrases moved the trajectory as asked ({:.1}%)",
        100.0 * ok as f64 / total as f64
    );
    assert!(total >= 60);
    assert!(ok as f64 >= 0.9 * total as f64, "{ok}/{total}");
}

#[test]
fn fresh_paraphrases_mostly_move_as_asked() {
    let (ok, total) = score(FRESH_PARAPHRASES);
    println!(
        "field engine, fresh paraphrases: {ok}/{total} ({:.1}%)",
        100.0 * ok as f64 / total as f64
    );
    assert!(ok as f64 >= 0.7 * total as f64, "{ok}/{total}");
}

/// A worry said as a plain statement moves the path as its fix: further from a thing a touch
/// would harm, slower past a thing a fast pass would upset. Before the worry was read these
/// moved nothing or the other way ("if you knock the cup" read as closer).
#[test]
fn a_worry_about_a_thing_moves_the_path_as_its_fix() {
    let worries: &[(&str, &str, Option<&str>, Effect)] = &[
        (
            "tabletop",
            "the laptop is an heirloom",
            Some("laptop"),
            Effect::Further,
        ),
        (
            "tabletop",
            "if you knock the cup over i'll be furious",
            Some("cup"),
            Effect::Further,
        ),
        (
            "tabletop",
            "the glass is full to the brim",
            Some("glass"),
            Effect::Slower,
        ),
        (
            "kitchen",
            "the kettle sways in the breeze you make",
            Some("kettle"),
            Effect::Slower,
        ),
    ];
    let (ok, total) = score(worries);
    assert_eq!(ok, total, "{ok}/{total}");
}

/// A reassurance said as a plain statement moves the path as the worry's opposite fix: closer
/// to a thing a touch cannot harm, faster past a thing a fast pass cannot upset. Before it was
/// read these moved nothing or the other way ("a dent … doesn't matter" read as a complaint).
#[test]
fn a_reassurance_about_a_thing_moves_the_path_as_its_fix() {
    let reassurances: &[(&str, &str, Option<&str>, Effect)] = &[
        (
            "tabletop",
            "the laptop won't break",
            Some("laptop"),
            Effect::Closer,
        ),
        (
            "tabletop",
            "a dent in the laptop doesn't matter",
            Some("laptop"),
            Effect::Closer,
        ),
        (
            "tabletop",
            "the glass is empty",
            Some("glass"),
            Effect::Faster,
        ),
        (
            "kitchen",
            "the kettle is screwed down",
            Some("kettle"),
            Effect::Faster,
        ),
    ];
    let (ok, total) = score(reassurances);
    assert_eq!(ok, total, "{ok}/{total}");
}

/// "Never mind", "i take that back" and other words of taking back said after a clause
/// boundary leave the order after them; before, the first order was carried out.
#[test]
fn an_order_taken_back_in_other_words_gives_way_to_the_next() {
    let commands: &[(&str, &str, Option<&str>, Effect)] = &[
        (
            "tabletop",
            "go right, never mind, go left",
            None,
            Effect::Left,
        ),
        (
            "kitchen",
            "hug the kettle, i take that back, give it space",
            Some("kettle"),
            Effect::Further,
        ),
        (
            "room",
            "speed it up, cancel that, go slower",
            None,
            Effect::Slower,
        ),
    ];
    let (ok, total) = score(commands);
    assert_eq!(ok, total, "{ok}/{total}");
}

/// An aspect approved, kept as it is or set aside leaves the order after it to be carried out:
/// the word of the aspect ("speed", "slow", "height") is no order of its own.
#[test]
fn an_aspect_approved_or_set_aside_leaves_the_order_after_it() {
    let commands: &[(&str, &str, Option<&str>, Effect)] = &[
        (
            "kitchen",
            "i like how slowly it moves, move it to the left",
            None,
            Effect::Left,
        ),
        (
            "tabletop",
            "i don't mind how careful it is near the cup, just back away from it",
            Some("cup"),
            Effect::Further,
        ),
        (
            "room",
            "never mind the pace, the lamp is bolted down",
            Some("lamp"),
            Effect::Faster,
        ),
    ];
    let (ok, total) = score(commands);
    assert_eq!(ok, total, "{ok}/{total}");
}

/// "i don't imagine you could slow down near the cup?" asks for what it names: a negated
/// belief before "could" is a tentative request, before "should" a prohibition.
#[test]
fn a_tentative_request_behind_a_negated_belief_edits_as_asked() {
    let commands: &[(&str, &str, Option<&str>, Effect)] = &[
        (
            "tabletop",
            "i don't imagine you could slow down near the cup?",
            Some("cup"),
            Effect::Slower,
        ),
        (
            "kitchen",
            "i don't reckon you could give the kettle a wider berth?",
            Some("kettle"),
            Effect::Further,
        ),
        (
            "room",
            "you couldn't shift a bit to the left, could you?",
            None,
            Effect::Left,
        ),
        (
            "tabletop",
            "i don't think you should zip past the glass",
            Some("glass"),
            Effect::Slower,
        ),
    ];
    let (ok, total) = score(commands);
    assert_eq!(ok, total, "{ok}/{total}");
}

/// A near miss remarked on after the fact moves the path away from the thing: "one more inch
/// and you'd have hit the cup" read "hit" (closer) before.
#[test]
fn a_near_miss_remarked_after_the_fact_moves_the_path_away() {
    let commands: &[(&str, &str, Option<&str>, Effect)] = &[
        (
            "tabletop",
            "one more inch and you'd have hit the cup",
            Some("cup"),
            Effect::Further,
        ),
        (
            "kitchen",
            "whoa, that was close to the kettle",
            Some("kettle"),
            Effect::Further,
        ),
        (
            "room",
            "i thought it was going to knock the lamp over",
            Some("lamp"),
            Effect::Further,
        ),
    ];
    let (ok, total) = score(commands);
    assert_eq!(ok, total, "{ok}/{total}");
}

/// A misspelt command edits as the command meant, and says how it was read.
#[test]
fn misspelt_commands_are_read_as_meant() {
    let pipeline = Pipeline::new(encoder(), None).unwrap();
    let scene = scene("tabletop");
    let typed = field_edit(&pipeline, &scene, "go slwoer near the glas").unwrap();
    let meant = field_edit(&pipeline, &scene, "go slower near the glass").unwrap();
    assert_eq!(typed.modified.waypoints, meant.modified.waypoints);
    assert_eq!(typed.command, "go slwoer near the glas");
    let understood = typed.understood().unwrap();
    assert!(
        understood.contains("spelling: read \"slwoer\" as \"slower\", \"glas\" as \"glass\""),
        "{understood}"
    );
    assert!(meant.corrections.is_empty());
}

#[test]
fn nonsense_is_reported_not_forced() {
    let pipeline = Pipeline::new(encoder(), None).unwrap();
    let scene = scene("tabletop");
    assert!(field_edit(&pipeline, &scene, "   ").is_err());
    assert!(field_edit(&pipeline, &scene, "1234 !!").is_err());
    let r = field_edit(&pipeline, &scene, "purple monkey dishwasher").unwrap();
    if r.understood().is_none() {
        assert_eq!(r.modified, r.original);
        assert!(r.warnings.iter().any(|w| w.contains("did not understand")));
    }
}

#[test]
fn exports_have_time_stamps() {
    let pipeline = Pipeline::new(encoder(), None).unwrap();
    let scene = scene("tabletop");
    let r = field_edit(&pipeline, &scene, "go to the left").unwrap();
    let dir = out_dir("export");
    let csv = dir.join("t.csv");
    let opts = latte_core::export::ExportOptions::for_path(&csv).unwrap();
    latte_core::export::write(&csv, &r.modified.waypoints, &opts).unwrap();
    let text = std::fs::read_to_string(dir.join("t.csv")).unwrap();
    let rows: Vec<Vec<f64>> = text
        .lines()
        .skip(1)
        .map(|l| l.split(',').map(|v| v.parse().unwrap()).collect())
        .collect();
    assert_eq!(rows.len(), 40);
    assert_eq!(rows[0][0], 0.0);
    assert!(
        rows.windows(2).all(|w| w[1][0] > w[0][0]),
        "time must increase"
    );
}
