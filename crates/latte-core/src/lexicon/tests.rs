use super::*;
use crate::dataset::sample_rng;

/// The sense of a vocabulary field.
fn sense_of(field: &Field) -> Sense {
    match *field {
        Field::Repel { sign, .. } => {
            if sign < 0.0 {
                Toward
            } else {
                Away
            }
        }
        Field::Speed { sign, .. } => {
            if sign < 0.0 {
                Slower
            } else {
                Faster
            }
        }
        Field::Cartesian { direction } => {
            Sense::Direction(Dir::from_vector(direction).unwrap_or(Dir::Up))
        }
    }
}

fn names() -> Vec<String> {
    ["coffee mug", "laptop", "traffic cone", "glass"]
        .map(String::from)
        .to_vec()
}

#[test]
fn every_generated_command_reads_back_as_its_own_meaning() {
    let names = names();
    let mut wrong = Vec::new();
    for i in 0..5000 {
        let mut rng = sample_rng(7, i);
        let label = free_label(&mut rng, &names);
        let sense = sense_of(&label.field);
        let object = label.field.object().is_some();
        let reading = read(&label.text, object);
        let weight = match label.field {
            Field::Repel { weight, .. } | Field::Speed { weight, .. } => weight,
            Field::Cartesian { .. } => 1.0,
        };
        let ok = reading.as_ref().is_some_and(|r| {
            r.sense == sense && (matches!(sense, Sense::Direction(_)) || r.strength == weight)
        });
        if !ok {
            wrong.push(format!(
                "{:?} → {:?} (want {sense:?} {weight})",
                label.text, reading
            ));
        }
    }
    assert!(
        wrong.is_empty(),
        "{} misread:\n{}",
        wrong.len(),
        wrong.join("\n")
    );
}

/// The paper's own templates are commands too: each reads as the change it was made for.
#[test]
fn every_paper_template_reads_as_its_own_meaning() {
    let names = names();
    let mut wrong = Vec::new();
    for change_type in crate::vocab::ChangeType::ALL {
        for i in 0..crate::vocab::label_count(change_type, names.len()) {
            let label = crate::vocab::label_at(change_type, &names, i);
            let sense = sense_of(&label.field);
            let got = read(&label.text, label.field.object().is_some()).map(|r| r.sense);
            if got != Some(sense) {
                wrong.push(format!("{:?} → {got:?} (want {sense:?})", label.text));
            }
        }
    }
    assert!(
        wrong.is_empty(),
        "{} misread:\n{}",
        wrong.len(),
        wrong.join("\n")
    );
}

#[test]
fn generation_is_deterministic_and_varied() {
    let names = names();
    let texts: Vec<String> = (0..2000)
        .map(|i| free_label(&mut sample_rng(3, i), &names).text)
        .collect();
    let again: Vec<String> = (0..2000)
        .map(|i| free_label(&mut sample_rng(3, i), &names).text)
        .collect();
    assert_eq!(texts, again);
    let mut unique = texts.clone();
    unique.sort();
    unique.dedup();
    assert!(
        unique.len() > 1500,
        "only {} distinct commands",
        unique.len()
    );
}

/// The held-out intent set measures generalisation only while its phrase families stay out
/// of the training grammar.
#[test]
fn training_grammar_keeps_the_heldout_families_out() {
    let heldout: Vec<String> = include_str!("../../../../assets/eval/intent-heldout.jsonl")
        .lines()
        .filter_map(|l| serde_json::from_str::<serde_json::Value>(l).ok())
        .filter_map(|v| v["text"].as_str().map(|t| words(t).join(" ")))
        .collect();
    assert!(heldout.len() >= 300);
    let names = names();
    for i in 0..20_000 {
        let label = free_label(&mut sample_rng(11, i), &names);
        let padded = format!(" {} ", words(&label.text).join(" "));
        for p in HELDOUT_PHRASES {
            assert!(
                !padded.contains(&format!(" {p} ")),
                "{:?} uses the held-out family {p:?}",
                label.text
            );
        }
        for name in &names {
            let t = padded.trim().replace(&words(name).join(" "), "obj");
            assert!(!heldout.contains(&t), "{:?} is a held-out line", label.text);
        }
    }
    // The reader-only table may hold them: the generator never writes it.
    for p in DISTANCE.iter().chain(SPEED).chain(DIRECTION) {
        let padded = format!(" {} ", p.text);
        for h in HELDOUT_PHRASES {
            assert!(!padded.contains(&format!(" {h} ")), "{} uses {h}", p.text);
        }
    }
}

#[test]
fn negations_and_complaints_read_as_people_mean_them() {
    let cases: [(&str, bool, Sense); 12] = [
        ("don't go so fast", false, Slower),
        ("you are going too slowly", false, Faster),
        ("do not go close to the cup", true, Away),
        ("it is too close to the cup", true, Away),
        ("the path is too far from the cup", true, Toward),
        ("speed up near the cup", true, Faster),
        ("lower the speed please", false, Slower),
        ("move the path to the left", false, LEFT),
        ("the route is too high", false, DOWN),
        ("never go right", false, LEFT),
        ("stay out of the way of the cup", true, Away),
        ("go slower close to the cup", true, Slower),
    ];
    for (text, object, sense) in cases {
        assert_eq!(read(text, object).map(|r| r.sense), Some(sense), "{text}");
    }
    assert_eq!(read("go a bit higher", false).unwrap().strength, 0.7);
    assert_eq!(
        read("way too fast near the cup", true).unwrap().strength,
        1.5
    );
    assert_eq!(read("hello there", false), None);
}

/// How people change an amount, describe what the robot does, or use "right" and "up" as
/// "just": each reads as the change they mean.
#[test]
fn quantities_descriptions_and_sides_read_as_people_mean_them() {
    let cases: &[(&str, bool, Sense)] = &[
        ("speed things up", false, Faster),
        ("bring the speed down", false, Slower),
        ("dial the speed down", false, Slower),
        ("lower the velocity", false, Slower),
        ("throttle back", false, Slower),
        ("calm down a bit", false, Slower),
        ("less altitude", false, DOWN),
        ("keep it elevated", false, UP),
        ("advance the path", false, FRONT),
        ("boost the speed close to the cup", true, Faster),
        ("don't linger by the cup", true, Faster),
        ("it crawls", false, Faster),
        ("you're dawdling", false, Faster),
        ("you are speeding", false, Slower),
        ("you are going fast", false, Slower),
        ("you crawl past the cup, speed it up", true, Faster),
        ("relax the pace", false, Slower),
        ("no hurry around the cup", true, Slower),
        ("less hurry please", false, Slower),
        ("you're giving the cup too much room", true, Toward),
        ("don't keep such a distance from the cup", true, Toward),
        ("not enough room around the cup", true, Away),
        ("give the cup more room", true, Away),
        ("please get right up next to the cup", true, Toward),
        ("skim right by the cup", true, Toward),
        ("head toward the rear", false, BACK),
        ("keep toward the front side", false, FRONT),
        ("that's too far to the front", false, BACK),
        ("that's too far toward the back", false, FRONT),
        ("retreat a bit", false, BACK),
        ("dash by the cup", true, Faster),
        ("speed past the cup", true, Faster),
        ("go right", false, RIGHT),
        ("move the path to the right", false, RIGHT),
        ("could you go slower", false, Slower),
        ("the speed is too high near the cup", true, Slower),
        ("crawling past the cup", true, Slower),
        ("half the speed", false, Slower),
        ("halve the speed near the cup", true, Slower),
        ("half as fast near the cup", true, Slower),
        ("double the speed", false, Faster),
        ("move the whole path right by a bit", false, RIGHT),
        ("go right a little", false, RIGHT),
        ("speed is fine but stay further from the cup", true, Away),
        ("slow down, but not near the cup", true, Slower),
        (
            "İ think the speed is fine BUT stay further from the cup",
            true,
            Away,
        ),
        ("get within an inch of the cup", true, Toward),
        ("come up to the cup", true, Toward),
        ("too speedy", false, Slower),
        ("chop chop", false, Faster),
        ("starboard a bit", false, RIGHT),
        ("to port a little", false, LEFT),
        ("drop down a bit", false, DOWN),
        ("the gap to the cup is too large", true, Toward),
        ("the distance to the cup is too small", true, Away),
        ("the speed near the cup is too high", true, Slower),
        ("a gentler speed please", false, Slower),
        ("not so sluggish", false, Faster),
        ("could you get right up to the cup", true, Toward),
        ("drop the speed", false, Slower),
    ];
    assert_reads(cases);
}

#[test]
fn the_speed_or_a_side_after_the_is_not_an_object() {
    use crate::language::grounding::reference_phrases;
    assert!(reference_phrases("half the speed", None).is_empty());
    assert!(reference_phrases("move toward the front", None).is_empty());
    assert_eq!(
        reference_phrases("reduce the gap to the cup", None),
        ["cup"]
    );
}

#[test]
fn the_owner_before_a_possessive_is_a_phrase_unless_it_is_the_robot() {
    use crate::language::grounding::reference_phrases;
    let digger = reference_phrases("don't touch the digger's bucket", None);
    assert!(digger.contains(&"digger".to_string()), "{digger:?}");
    let swing = reference_phrases("slow the arm's swing a bit", None);
    assert!(!swing.contains(&"arm".to_string()), "{swing:?}");
}

#[test]
fn a_thing_after_a_or_any_is_a_reference_and_a_degree_is_not() {
    use crate::language::grounding::reference_phrases;
    assert_eq!(
        reference_phrases("keep away from a digger", None),
        ["digger"]
    );
    assert_eq!(
        reference_phrases("slow down near any birds", None),
        ["birds"]
    );
    assert!(reference_phrases("go up a bit", None).is_empty());
    assert!(reference_phrases("take a gentler pace overall", None).is_empty());
    assert!(reference_phrases("drop down a tad", None).is_empty());
    // An amount, a pace or a likeness after "a" is no thing either.
    assert!(reference_phrases("drop an inch", None).is_empty());
    assert!(reference_phrases("take a quarter off the speed", None).is_empty());
    assert_eq!(
        reference_phrases("give a porter a couple of metres", None),
        ["porter"]
    );
    assert!(reference_phrases("go at a jog", None).is_empty());
    assert!(reference_phrases("slow to a walk", None).is_empty());
    let likeness = reference_phrases("like a tortoise, that's how the bot should move", None);
    assert!(
        !likeness.iter().any(|p| p.contains("tortoise")),
        "{likeness:?}"
    );
    // A new phrase ends at a word of place; "a" in a clause about a thing is said of it.
    assert_eq!(
        reference_phrases("go at a stroll near a chiller", None),
        ["chiller"]
    );
    let said_of_the_cot = reference_phrases("the cot has a sleeping baby in it, go slowly", None);
    assert!(
        !said_of_the_cot.iter().any(|p| p.contains("baby")),
        "{said_of_the_cot:?}"
    );
}

#[test]
fn a_bare_noun_after_a_word_of_place_or_distance_is_read() {
    let bare = |phrase: &str, placed: bool| BarePhrase {
        phrase: phrase.to_string(),
        placed,
        pointed: false,
    };
    assert_eq!(
        bare_phrases("slow down around barriers"),
        [bare("barriers", true)]
    );
    assert_eq!(
        bare_phrases("stay clear of computers"),
        [bare("computers", false)]
    );
    // A determiner, a degree or a side is no bare noun.
    assert!(bare_phrases("keep clear of the laptop").is_empty());
    assert!(bare_phrases("move the path to the left by a hair").is_empty());
}

#[test]
fn a_bare_noun_after_a_verb_of_avoiding_or_a_word_of_heed_is_pointed_at() {
    let pointed = |phrase: &str| BarePhrase {
        phrase: phrase.to_string(),
        placed: true,
        pointed: true,
    };
    assert_eq!(bare_phrases("don't ram trolleys"), [pointed("trolleys")]);
    // The object of "avoid hitting shoppers" is the second verb's.
    assert_eq!(
        bare_phrases("avoid hitting shoppers"),
        [pointed("shoppers")]
    );
    assert_eq!(bare_phrases("mind porters"), [pointed("porters")]);
    assert_eq!(
        bare_phrases("there are lamps here, take it slowly"),
        [pointed("lamps")]
    );
    assert_eq!(
        bare_phrases("watch out for cement mixers"),
        [pointed("cement mixers")]
    );
    // Other verbs take no thing to keep clear of.
    assert!(bare_phrases("go faster").is_empty());
}

#[test]
fn nearly_is_not_near_and_closing_a_gap_is_closer() {
    assert_eq!(
        read("you nearly hit the cup", true).map(|r| r.sense),
        Some(Away)
    );
    assert_eq!(
        read("close the gap to the cup", true).map(|r| r.sense),
        Some(Toward)
    );
    assert_eq!(read("keep it low", false).map(|r| r.sense), Some(DOWN));
    assert_eq!(
        read("the speed is too low", false).map(|r| r.sense),
        Some(Faster)
    );
}

#[test]
fn a_description_of_the_robot_is_a_complaint_and_an_order_is_not() {
    let cases: &[(&str, bool, Sense)] = &[
        ("take it more slowly", false, Slower),
        ("this is painfully slow", false, Faster),
        ("that's dangerously close to the cup", true, Away),
        ("you are close to the cup", true, Away),
        ("you stay close to the cup", true, Toward),
        ("could you stay close to the cup", true, Toward),
        ("well, it crawls", false, Faster),
        ("you're too close to the ground", false, UP),
        ("stay away from the floor", false, UP),
        ("don't hang about near the cup", true, Faster),
        ("shave the distance to the cup", true, Toward),
        ("you're miles away from the cup", true, Toward),
        ("it is still way too slow", false, Faster),
        ("swerve around the cup", true, Away),
        ("further behind", false, BACK),
        ("raise it", false, UP),
        ("raise the speed", false, Faster),
        ("go at a walking pace near the cup", true, Slower),
    ];
    assert_reads(cases);
}

/// Each (command, names an object, sense) reads as that sense; all misreadings are listed.
/// WordNet is a test dependency (see the README): the synonym backoff reads through it.
fn assert_wordnet() {
    assert!(
        crate::language::thesaurus::Thesaurus::shared().is_some(),
        "WordNet not found"
    );
}

fn assert_reads(cases: &[(&str, bool, Sense)]) {
    let wrong: Vec<String> = cases
        .iter()
        .filter_map(|&(text, object, sense)| {
            let got = read(text, object).map(|r| r.sense);
            (got != Some(sense)).then(|| format!("{text:?}: {got:?}, want {sense:?}"))
        })
        .collect();
    assert!(wrong.is_empty(), "misread:\n{}", wrong.join("\n"));
}

#[test]
fn a_near_miss_remarked_after_the_fact_asks_for_room() {
    assert_reads(&[
        // A mishap only just escaped: further, or the degree's own change turned round.
        (
            "two more centimetres and you'd have smashed the cup",
            true,
            Away,
        ),
        (
            "a bit closer and it would have knocked the cup over",
            true,
            Away,
        ),
        (
            "a bit faster and you'd have knocked the cup over",
            true,
            Slower,
        ),
        ("i thought you'd crash into the cup", true, Away),
        // "that was …" says what the robot did, as "it was …" does.
        ("that was close to the cup", true, Away),
    ]);
    // No mishap after the degree: no near miss ("one more pass and we'd have finished").
    let r = read("one more pass and we'd have finished the job", false);
    assert!(
        r.as_ref().is_none_or(|r| !r.cue.starts_with("a near miss")),
        "{r:?}"
    );
}

#[test]
fn a_negated_belief_before_could_asks_and_before_should_forbids() {
    assert_reads(&[
        // A tentative request: the negation stops at the verb of belief.
        (
            "i don't imagine you could slow down near the cup?",
            true,
            Slower,
        ),
        (
            "i don't think you'd be able to lower the route a touch?",
            false,
            DOWN,
        ),
        (
            "i'm not sure whether you could keep further from the cup",
            true,
            Away,
        ),
        (
            "i don't know if there's any way you could go faster",
            false,
            Faster,
        ),
        // A negated modal with its own tag asks too.
        ("you couldn't go a little higher, could you?", false, UP),
        (
            "you won't zip past the cup a bit faster, will you?",
            true,
            Faster,
        ),
        // Before "should", "need to", "have to" the negation is passed on.
        ("i don't think you should rush past the cup", true, Slower),
        (
            "i don't believe you have to squeeze so close to the cup",
            true,
            Away,
        ),
        // "any slower", "if you tried": a complaint about what it does, not a request.
        (
            "i don't think you could be any slower near the cup",
            true,
            Faster,
        ),
        (
            "i don't think you could get any closer to the cup if you tried",
            true,
            Away,
        ),
    ]);
}

#[test]
fn a_worry_about_a_thing_is_read_as_its_fix() {
    assert_reads(&[
        // Harm by a touch: further.
        ("the vase is an heirloom", true, Away),
        ("if the vase gets bumped we're in trouble", true, Away),
        ("the kettle is boiling hot", true, Away),
        ("one nudge and the vase falls to pieces", true, Away),
        ("the frame cracks under the lightest knock", true, Away),
        // Harm by a fast pass: slower.
        ("the jug is full to the brim", true, Slower),
        ("the lamp sways in the breeze you make", true, Slower),
        ("the jug jolts every time you race by", true, Slower),
        // An order, a change said in other words, or what the robot does, as it stands.
        ("brush past the cup", true, Toward),
        ("rush past the glass", true, Faster),
        ("the cup is hot, go faster", true, Faster),
        ("you keep brushing the cup", true, Away),
        ("the speed near the cup is too low", true, Faster),
        // "It" may be the robot, or stand for nothing.
        ("it's touching the right wall", true, LEFT),
        ("it's ok to brush the laptop", true, Toward),
        // An idiom with a harm word in it is the idiom.
        ("get cracking near the cup", true, Faster),
        // A guess in another clause does not outweigh the worry.
        ("the pan is still sizzling, it's scalding", true, Away),
    ]);
    // No object: no worry.
    assert!(read("the vase is an heirloom", false).is_none());
}

#[test]
fn an_aspect_set_aside_leaves_the_order_after_it() {
    assert_reads(&[
        // A word of not minding that names what it sets aside.
        (
            "i don't care about the speed, come in closer to the cup",
            true,
            Toward,
        ),
        (
            "don't worry about how close you get, just rush by the cup",
            true,
            Faster,
        ),
        (
            "who cares if it's a bit close, go faster overall",
            false,
            Faster,
        ),
        ("forget going quickly, back away from the cup", true, Away),
        (
            "i don't mind how fast, move it left",
            false,
            Sense::Direction(Dir::Left),
        ),
        // A subject said to be no matter.
        (
            "speed isn't the issue, move right",
            false,
            Sense::Direction(Dir::Right),
        ),
        ("the height doesn't matter, go slower", false, Slower),
        // Approved, or kept as it is.
        (
            "i'm happy with the speed, get nearer to the cup",
            true,
            Toward,
        ),
        ("the height's perfect, go a bit faster", false, Faster),
        (
            "the pace is spot on, move it up",
            false,
            Sense::Direction(Dir::Up),
        ),
        (
            "leave the speed as it is, back off from the cup",
            true,
            Away,
        ),
        (
            "don't touch the speed, move it left",
            false,
            Sense::Direction(Dir::Left),
        ),
        // The rest is read whole, a reassurance about a thing included.
        ("never mind the pace, the cup is bolted down", true, Faster),
    ]);
    // A guess by WordNet's synonyms from the rest alone ("old ≈ hand-me-down") is not taken.
    assert_ne!(
        read("don't worry about the route, the cup is an old one", true).map(|r| r.sense),
        Some(Sense::Direction(Dir::Down))
    );
    // "keep" and "leave" set nothing aside without words that keep it as it is.
    assert_eq!(
        after_an_aspect_set_aside("keep your distance from the cup, go slower"),
        None
    );
    assert_eq!(
        after_an_aspect_set_aside("leave more room around the cup, and slow down"),
        None
    );
    // "Never mind" alone names nothing set aside; nor does a command of one clause.
    assert_eq!(
        after_an_aspect_set_aside("never mind, just go faster"),
        None
    );
    assert_eq!(
        after_an_aspect_set_aside("i don't care how fast it goes"),
        None
    );
    // A thing set aside is no aspect of the motion: what is said of it is read.
    assert_eq!(
        after_an_aspect_set_aside("don't worry about the cup, it's only plastic"),
        None
    );
    assert_eq!(
        after_an_aspect_set_aside("the distances are fine, slow the whole run down").as_deref(),
        Some("slow the whole run down")
    );
}

#[test]
fn nothing_as_a_clause_subject_denies_the_harm_after_it() {
    assert_reads(&[
        ("nothing in the cup will spill", true, Faster),
        ("there's nothing in the cup to spill", true, Faster),
        (
            "don't bother slowing for the cup, nothing in it can spill",
            true,
            Faster,
        ),
        // Behind "must" it forbids: still a worry.
        ("nothing must touch the cup", true, Away),
    ]);
}

#[test]
fn a_reassurance_about_a_thing_is_read_as_the_worrys_opposite_fix() {
    assert_reads(&[
        // A touch does no harm: closer.
        ("the bowl won't break", true, Toward),
        ("nothing can scratch the tray", true, Toward),
        ("a knock won't hurt the crate", true, Toward),
        ("a dent in the bin doesn't matter", true, Toward),
        ("the crate is tough, bumping it is fine", true, Toward),
        ("you can't damage the bench", true, Toward),
        ("the bin is made of cardboard", true, Toward),
        ("the kettle has cooled", true, Toward),
        // A fast pass does no harm: faster near it.
        ("the jug is empty", true, Faster),
        ("the lamp is bolted down", true, Faster),
        ("the jar won't spill", true, Faster),
        ("nothing will slosh out of the pot", true, Faster),
        // Undone, a word of no harm is a worry.
        ("the jar has no lid", true, Slower),
        ("the shelf isn't stable", true, Slower),
        ("the shelf wasn't stable", true, Slower),
        ("the crate isn't sturdy", true, Away),
        // Denials said of the thing, not orders.
        ("the jug is not going to spill", true, Faster),
        ("dents don't show on the bin", true, Toward),
        ("the jug is weighted so wind won't move it", true, Faster),
        // With a worry, the worry is read.
        ("the jug is empty but it wobbles", true, Slower),
        ("the pan is sturdy but it's scalding", true, Away),
        // Before the verb a word of no harm is part of the name; orders and other changes
        // stand.
        ("the foam cup is too close", true, Away),
        ("don't touch the tray", true, Away),
        ("be careful not to break the vase", true, Slower),
        ("the jug is empty, slow down", true, Slower),
        ("i don't mind if you swing wide of the crate", true, Away),
    ]);
    assert!(read("the jug is empty", false).is_none());
    // Said of the motion, or not yet so, a word of no harm reassures nothing.
    for (text, reassured) in [
        ("the speed near the jug should be steady", Faster),
        ("near the jug the pace should be steady", Faster),
        ("the jug should be rounded wide", Toward),
        ("the glue on the tray is still drying", Toward),
        ("the tray is fine china", Toward),
    ] {
        let sense = read(text, true).map(|r| r.sense);
        assert_ne!(sense, Some(reassured), "{text:?}");
    }
}

#[test]
fn a_command_without_a_word_for_a_change_is_not_guessed_at() {
    for text in ["hello", "asdf", "thanks", "nice work", "what is this"] {
        assert!(!has_change_word(text), "{text:?}");
    }
    // Words of the table, their comparatives and adverbs, count.
    for text in [
        "make a wider loop around the cup",
        "hold tighter to the cup",
        "ease by the cup",
        "more altitude",
    ] {
        assert!(has_change_word(text), "{text:?}");
    }
}

/// Contact verbs, manner adverbs, stretched letters and descriptions of where the path lies
/// (the fifth development file's misreadings).
#[test]
fn contact_manner_and_where_the_path_lies_read_as_people_mean_them() {
    let cases: &[(&str, bool, Sense)] = &[
        ("brush past the cup", true, Toward),
        ("you're brushing the cup", true, Away),
        ("you're practically touching the cup", true, Away),
        ("the arm nearly clips the cup", true, Away),
        (
            "the robot keeps bumping into the cup, move away",
            true,
            Away,
        ),
        ("don't touch the cup", true, Away),
        ("pass the cup more closely", true, Toward),
        ("pass the cup less closely", true, Away),
        ("pass the cup less tightly", true, Away),
        ("you're way too tight on the cup", true, Away),
        ("tighten the path up around the cup", true, Toward),
        ("make a wider pass around the cup", true, Away),
        ("go the long way around the cup", true, Away),
        ("the route stays miles from the cup", true, Toward),
        ("stay a good distance off the cup", true, Away),
        ("keep a safe distance from the cup", true, Away),
        ("pass the cup at a shorter distance", true, Toward),
        (
            "there's too much daylight between the path and the cup",
            true,
            Toward,
        ),
        ("sooo slow", false, Faster),
        ("waaay too fast", false, Slower),
        ("toooo slow", false, Faster),
        ("don't go so slowly past the cup", true, Faster),
        ("the bit next to the cup drags", true, Faster),
        ("go harder", false, Faster),
        ("go easier", false, Slower),
        ("inch the route forward", false, FRONT),
        ("inch past the cup", true, Slower),
        ("creep near the cup", true, Slower),
        ("frontward", false, FRONT),
        ("drop it a bit", false, DOWN),
        ("the route leans right", false, LEFT),
        ("it leans a little to the left", false, RIGHT),
        ("the path is off to the right, bring it back", false, LEFT),
        ("bring it back a bit", false, BACK),
        ("the path should sit further right", false, RIGHT),
        ("veer right", false, RIGHT),
        ("could you lean left", false, LEFT),
        // The sixth development file's.
        ("you're not even close to the cup", true, Toward),
        ("you are not going fast", false, Faster),
        ("at the cup you're zooming", true, Slower),
        ("make sure you are going slowly", false, Slower),
        ("a safe speed around the cup", true, Slower),
        ("that's cutting close to the cup", true, Away),
        ("cut close to the cup", true, Toward),
        ("keep your hands off the cup", true, Away),
        ("this nearly collides with the cup", true, Away),
        ("don't crash into the cup", true, Away),
        ("the whole route sits over on the right", false, LEFT),
        ("the whole route sits at the front", false, BACK),
        ("the route is too far out in front", false, BACK),
        ("robot, veer more to the right", false, RIGHT),
        ("it sags", false, UP),
        ("take it more slowly", false, Slower),
        ("you're right on top of the cup", true, Away),
        // The seventh development file's.
        ("dist to cup smaller", true, Toward),
        ("the path could sit right beside the cup", true, Toward),
        ("we're leaving a huge gap by the cup", true, Toward),
        ("there's a big gap to the cup", true, Toward),
        ("the speed near the cup is high", true, Slower),
        ("keep the speed high", false, Faster),
        ("keep a bigger distance from the cup", true, Away),
        ("the path shouldn't be anywhere near the cup", true, Away),
        ("minimise speed", false, Slower),
        ("maximise the distance to the cup", true, Away),
        // The eighth development file's.
        ("you avoid the cup too much", true, Toward),
        ("you don't avoid the cup enough", true, Away),
        ("you're not close enough to the cup", true, Toward),
        ("you're not far enough from the cup", true, Away),
        (
            "you are too cautious around the cup, get closer",
            true,
            Toward,
        ),
        ("you're going too slow near the cup", true, Faster),
        ("the detour around the cup is too big", true, Toward),
        ("cut the detour around the cup", true, Toward),
        (
            "there's no need for such a big gap to the cup",
            true,
            Toward,
        ),
        ("you keep the cup at too great a distance", true, Toward),
        ("keep the cup at bay", true, Away),
        ("make room for the cup", true, Away),
        ("looser around the cup", true, Away),
        ("you're inside the cup's safety zone", true, Away),
        ("stay out of the cup's space", true, Away),
        ("you are too careless around the cup, keep away", true, Away),
        ("stay away from the floor", false, UP),
        ("don't slow down so much near the cup", true, Faster),
        // The ninth development file's.
        ("you ended up too high", false, DOWN),
        ("you ended up too far left", false, RIGHT),
        ("it got pushed right, undo that", false, LEFT),
        ("it has slipped backwards", false, FRONT),
        ("could you get it moved left", false, LEFT),
        ("move it up front", false, FRONT),
        ("knock it up a notch", false, Faster),
        ("knock it down a notch", false, Slower),
        ("you sped up too much near the cup", true, Slower),
        // The tenth development file's.
        (
            "the path steers well clear of the cup, too clear",
            true,
            Toward,
        ),
        ("you give the cup a huge detour", true, Toward),
        ("don't keep so far back from the cup", true, Toward),
        ("you're all over the cup", true, Away),
        ("stay a good way off the cup", true, Away),
        ("keep a respectful gap to the cup", true, Away),
        ("run the path snug against the cup", true, Toward),
        ("you're dithering", false, Faster),
        ("you're too hesitant by the cup", true, Faster),
        ("livelier please", false, Faster),
    ];
    assert_reads(cases);
    assert_eq!(read("inch the route forward", false).unwrap().strength, 0.7);
    // What the words state is said to be a complaint, so "right" read as left is explained.
    let stated = |text: &str, object: bool| read(text, object).unwrap().stated;
    assert!(stated("the route leans right", false));
    assert!(stated("don't go so fast", false));
    assert!(stated("we're leaving a huge gap by the cup", true));
    assert!(!stated("go right", false));
    assert!(!stated("don't go close to the cup", true));
    assert!(!stated("you're not even close to the cup", true));
    assert_eq!(how_read("right", true), "read \"right\" as a complaint");
    assert_eq!(
        words("sooo slow pleeease 1000"),
        ["so", "slow", "please", "1000"]
    );
}

/// Each phrase is in the table once: a second copy would draw it twice as often in generated
/// commands and read the same.
#[test]
fn no_phrase_is_in_the_table_twice() {
    let mut seen = std::collections::HashSet::new();
    for p in all_phrases() {
        assert!(seen.insert(p.text), "{:?} is in the table twice", p.text);
    }
}

/// Everyday idioms (the first held-out set's families among them, reader-only), warnings and
/// reports of contact, similes of speed, and verbs that say how the path bends.
#[test]
fn idioms_warnings_and_bends_read_as_people_mean_them() {
    let cases: &[(&str, bool, Sense)] = &[
        ("give the cup a wide berth", true, Away),
        ("give the cup less of a berth", true, Toward),
        ("back off from the cup", true, Away),
        ("back off a little from the cup", true, Away),
        ("steer clear of the cup", true, Away),
        ("keep clear, the cup is fragile", true, Away),
        ("get near the cup", true, Toward),
        ("stay an arm's length from the cup", true, Away),
        ("keep the cup at arm's length", true, Away),
        ("come within a hand's width of the cup", true, Toward),
        ("step on it", false, Faster),
        ("easy does it", false, Slower),
        ("no need to rush", false, Slower),
        ("you're rushing", false, Slower),
        ("zip past the cup", true, Faster),
        ("go like a rocket", false, Faster),
        ("you move like a snail", false, Faster),
        ("hit the gas", false, Faster),
        ("hit the cup", true, Toward),
        ("i'm worried you'll hit the cup", true, Away),
        ("it might clip the cup", true, Away),
        ("that was a close call with the cup", true, Away),
        (
            "the route bends away from the cup for no reason",
            true,
            Toward,
        ),
        ("the path swings close to the cup", true, Away),
        ("swing close to the cup", true, Toward),
        ("you're drifting left", false, RIGHT),
        ("drift left a bit", false, Sense::Direction(Dir::Left)),
        ("it has dropped too far", false, UP),
        ("drop the path a bit", false, Sense::Direction(Dir::Down)),
        ("drop the speed", false, Slower),
        ("drop back a bit", false, BACK),
        ("step it up", false, Faster),
        ("the path swoops in close to the cup", true, Away),
        // The amount decides: "within a safe distance" is at one.
        ("keep within a safe distance of the cup", true, Away),
        ("stay within reach of the cup", true, Toward),
        ("you cleared the cup by a mile", true, Toward),
        ("clear the cup by a mile", true, Away),
        ("you barely cleared the cup", true, Away),
        ("mind the cup, give it room", true, Away),
        ("leave the cup some space", true, Away),
        ("you leave the cup a huge gap", true, Toward),
        // What the robot should not do, said after it.
        ("it gets near the cup, stop that", true, Away),
        ("rushing past the cup isn't safe", true, Slower),
        ("you're too close to the cup, stop that", true, Away),
        (
            "going right is a bad idea",
            false,
            Sense::Direction(Dir::Left),
        ),
        ("you're too shy of the cup", true, Toward),
        ("don't get cozy with the cup", true, Away),
        ("once at the cup, pick it up", true, Faster),
        ("you slowed down too much, pick it up", false, Faster),
        ("blast past the cup", true, Faster),
        (
            "take a few centimetres off the gap to the cup",
            true,
            Toward,
        ),
        ("stay a good distance off the cup", true, Away),
        ("add five centimetres of clearance to the cup", true, Away),
        ("move the path a few inches away from the cup", true, Away),
        ("inch toward the cup", true, Toward),
        ("creep closer to the cup", true, Toward),
        ("creep near the cup", true, Slower),
        (
            "the right side is too crowded, move left",
            false,
            Sense::Direction(Dir::Left),
        ),
        ("the cup gets passed at a crawl", true, Faster),
    ];
    assert_reads(cases);
}

/// Misspelt change words and object names are read as the table's and the scene's words; real
/// words, words the reader reads already and far slips are left as typed.
#[test]
fn misspellings_are_read_as_the_words_meant() {
    const REAL: &[&str] = &[
        "go", "near", "the", "cup", "stay", "from", "lamp", "left", "down", "please", "scoot",
    ];
    let names = vec!["cup".to_string(), "glass".to_string()];
    let fix = |text: &str| correct_spelling(text, &names, |w| REAL.contains(&w));
    let cases = [
        ("go slwoer near the cup", "go slower near the cup"),
        ("Mvoe LEFT", "move LEFT"),
        ("get closr to the cup", "get closer to the cup"),
        // Jaro-Winkler picks "slower" over "slow", both a slip away.
        ("slowr please", "slower please"),
        ("speeed it up", "speed it up"),
        ("stay awya from the glas", "stay away from the glass"),
        // A real word a slip from a table word ("ramp"), a far replacement ("shoot"), a form
        // the reader reads ("slowed") and short words stay.
        ("go slower near the lamp", "go slower near the lamp"),
        ("scoot left", "scoot left"),
        ("it slowed down", "it slowed down"),
        ("go lft", "go lft"),
    ];
    for (typed, read) in cases {
        assert_eq!(fix(typed).text, read, "{typed:?}");
    }
    assert_eq!(
        fix("go slwoer near the cup").fixes,
        [("slwoer".to_string(), "slower".to_string())]
    );
    assert!(fix("go slower near the cup").fixes.is_empty());
}

/// Several sentences, "instead of" and "rather than", the robot's parts as subjects, and a
/// request to fix what was described.
#[test]
fn sentences_alternatives_and_parts_read_as_people_mean_them() {
    let cases: &[(&str, bool, Sense)] = &[
        ("Good speed. More distance from the cup though.", true, Away),
        ("The speed is fine. Just closer to the cup.", true, Toward),
        ("Slow down near the cup. It's fragile.", true, Slower),
        ("Too close. Keep away from the cup.", true, Away),
        ("instead of going left, go right", false, RIGHT),
        ("rather than speeding up, slow down", false, Slower),
        (
            "rather than getting closer to the cup, back away",
            true,
            Away,
        ),
        ("lower rather than higher", false, DOWN),
        ("up instead of down", false, UP),
        ("the opposite of right", false, LEFT),
        ("the tool dawdles past the cup, fix it", true, Faster),
        (
            "the gripper is too far from the cup, fix that",
            true,
            Toward,
        ),
        ("the end effector moves too fast", false, Slower),
        ("the arm creeps along", false, Faster),
    ];
    assert_reads(cases);
}

#[test]
fn corrections_exclamations_reports_and_factors_read_as_people_mean_them() {
    let cases: &[(&str, bool, Sense)] = &[
        // A sentence that opens with "no," corrects the one before it.
        ("within a hair of the cup? no, keep away", true, Away),
        ("Closer to the cup? No, further away.", true, Away),
        // A one-word call for attention is no request beside one.
        ("Careful! The cup is right there. Back away.", true, Away),
        ("Watch out. Speed up past the cup.", true, Faster),
        // A passive report of contact is a warning.
        ("the cup gets hit a lot, keep away from it", true, Away),
        ("the cup got clipped", true, Away),
        // A past report of where it was.
        ("you were within an inch of the cup", true, Away),
        ("it was too far from the cup", true, Toward),
        // The quantity as a verb with its particle.
        ("the cup section is slow, speed it up", true, Faster),
        // A stated factor decides the way; a decimal point is no full stop.
        ("run it at half speed", false, Slower),
        ("twice as fast please", false, Faster),
        ("go 3x slower near the cup", true, Slower),
        ("raise it by 0.5 m", false, UP),
    ];
    assert_reads(cases);
}

#[test]
fn axis_notation_and_machine_words_read_as_engineers_mean_them() {
    let cases: &[(&str, bool, Sense)] = &[
        // Axis notation: left = −x, right = +x, front = +y, back = −y, up = +z.
        ("translate along +x", false, RIGHT),
        ("shift along -x by 3 cm", false, LEFT),
        ("move in the positive y direction", false, FRONT),
        ("offset the path in negative y", false, BACK),
        ("go z+", false, UP),
        ("translate along the negative z axis", false, DOWN),
        ("don't go in -x", false, RIGHT),
        // A letter with no sign is no axis ("x-ray"), nor is a sign with no axis letter.
        ("slow down near the x-ray machine", true, Slower),
        // Feed rate is speed; cycle time is its inverse.
        ("drop the feed rate near the cup", true, Slower),
        ("bump the feed rate up", false, Faster),
        ("increase the cycle time", false, Slower),
        ("shorten the run time", false, Faster),
        ("cut the cycle time in half", false, Faster),
        ("this time, go slower", false, Slower),
        ("open the throttle", false, Faster),
        // Standoff is distance; "bump up" is the change, not contact.
        ("bump up the standoff from the cup", true, Away),
        // A report of how close it came, and a stretch of the path as the subject.
        ("that came within a whisker of the cup", true, Away),
        ("come within a hand's width of the cup", true, Toward),
        ("the stretch by the cup crawls, speed it up", true, Faster),
        ("the part near the cup should be slower", true, Slower),
        ("make the whole thing zippier", false, Faster),
        ("withdraw the route a little", false, BACK),
    ];
    assert_reads(cases);
    // The cue is what was typed.
    assert_eq!(read("translate along +x", false).unwrap().cue, "+x");
}

#[test]
fn text_message_spelling_and_a_learners_grammar_read_as_meant() {
    let cases: &[(&str, bool, Sense)] = &[
        // "2" is "too" before a word of degree, "to" before a verb or a determiner.
        ("u r 2 fast near the cup", true, Slower),
        ("u r 2 close to the cup", true, Away),
        ("2 much right", false, LEFT),
        ("u need 2 get closer to the cup", true, Toward),
        ("pls get closer 2 the cup", true, Toward),
        ("fwd pls", false, FRONT),
        ("ur too slow", false, Faster),
        // "2 cm" is an amount, not "too".
        ("move 2 cm to the left", false, LEFT),
        // A learner's "of" and "at the side".
        ("the path is too much far of the cup", true, Toward),
        ("go more away of the cup", true, Away),
        ("it is too much at the right", false, LEFT),
    ];
    assert_reads(cases);
    assert_eq!(
        words("u r 2 fast, 2 cm"),
        ["you", "are", "too", "fast", "2", "cm"]
    );
}

#[test]
fn a_reason_then_a_request_reads_as_the_request() {
    let cases: &[(&str, bool, Sense)] = &[
        // "…, so …": the reason, then what it asks for.
        ("ok so the right is blocked, so go left", false, LEFT),
        ("ok so the cup is sturdy, so rush past it", true, Faster),
        ("the cup is fragile, so keep off it", true, Away),
        // A statement, then an order after the last comma.
        ("the front is blocked, go back", false, BACK),
        ("the camera can't see from there, go up a bit", false, UP),
        // A purpose after "so" is no request; returning the path is read with what it returns from.
        ("go left, so you don't hit the cup", true, LEFT),
        (
            "slow down so that it doesn't spill near the cup",
            true,
            Slower,
        ),
        ("the path is off to the right, bring it back", false, LEFT),
        ("leave the rest, just quicken near the cup", true, Faster),
    ];
    assert_reads(cases);
}

#[test]
fn short_of_a_change_asks_for_more_of_it() {
    let cases: &[(&str, bool, Sense)] = &[
        // A denied adjective before "enough" says which way the quantity should go.
        ("the pace isn't gentle enough", false, Slower),
        ("the speed isn't slow enough", false, Slower),
        ("the pace is not high enough", false, Faster),
        ("the distance to the cup isn't short enough", true, Toward),
        (
            "the room you give the cup is not small enough",
            true,
            Toward,
        ),
        ("the margin around the cup is not big enough", true, Away),
        ("the velocity at the cup isn't great enough", true, Faster),
        // Not far or close enough: more of the phrase, not its opposite.
        ("the path is not far enough to the left", false, LEFT),
        ("the path is not far enough back", false, BACK),
        ("you never come close enough to the cup", true, Toward),
        ("you don't keep far enough away from the cup", true, Away),
        // A plain "enough" still reads as before.
        ("there's not enough room around the cup", true, Away),
        ("the clearance at the cup isn't enough", true, Away),
        // Manner comparatives and the path's own place.
        ("what i'd like is a gentler pass by the cup", true, Slower),
        ("instead of cutting in at the cup, swing wide", true, Away),
        ("above where it is now", false, UP),
        ("below where it is now", false, DOWN),
    ];
    assert_reads(cases);
}

#[test]
fn hedges_warnings_and_sailors_words_read_as_meant() {
    let cases: &[(&str, bool, Sense)] = &[
        // Hedged complaints: the subject, a hedge, then what is wrong.
        ("that seems rather far from the cup, no?", true, Toward),
        ("i reckon you're a touch close to the cup", true, Away),
        ("i reckon you're a touch slow", false, Faster),
        ("you're hugging the left side a lot", false, RIGHT),
        // A mishap, then its cause: the cause is what should change.
        ("you'll hit the ceiling if you stay that high", false, DOWN),
        (
            "the cup will topple if you race past it like that",
            true,
            Slower,
        ),
        ("you'll clip the right side if you stay there", false, LEFT),
        // Idioms and a ship's words.
        ("cosy up to the cup", true, Toward),
        ("you're smothering the cup", true, Away),
        ("you're tearing past the cup", true, Slower),
        ("head aft a bit", false, BACK),
        ("head skyward", false, UP),
        // A hedge before, a tag question after: what is said is what the robot does.
        ("seems to me you're a bit close to the cup", true, Away),
        (
            "if you ask me, you're rather slow past the cup",
            true,
            Faster,
        ),
        ("bit slow, isn't it?", false, Faster),
        ("kind of high, no?", false, DOWN),
        ("isn't that a bit quick?", false, Slower),
        ("i would say that's a bit fast", false, Slower),
        // Time words are no distance: "from now on".
        ("try not to move back from now on", false, FRONT),
    ];
    assert_reads(cases);
}

#[test]
fn questions_read_as_meant() {
    let cases: &[(&str, bool, Sense)] = &[
        // A negative question asks for what follows.
        ("can't you go a bit higher?", false, UP),
        ("can't you give the cup a bit more room?", true, Away),
        ("could you not get a little nearer the cup?", true, Toward),
        ("why won't you go near the cup?", true, Toward),
        ("why aren't you closer to the cup", true, Toward),
        ("why not go a bit left", false, LEFT),
        ("isn't there a way to get closer to the cup?", true, Toward),
        // A question about what the robot does wants the other way.
        ("why do you speed past the cup?", true, Slower),
        ("why are you over on the right?", false, LEFT),
        ("why are you hanging back?", false, FRONT),
        ("why the hurry?", false, Slower),
        ("what's the rush near the cup?", true, Slower),
        ("what's with the slow crawl near the cup?", true, Faster),
        ("what's taking you so long?", false, Faster),
        ("how come the path floats up near the ceiling?", false, DOWN),
        ("do you have to go so slowly?", false, Faster),
        ("does it need to brush the cup like that?", true, Away),
        ("is it necessary to keep so much to the left?", false, RIGHT),
        ("must you keep this low?", false, UP),
        ("is there a reason you avoid the cup so much", true, Toward),
        ("what are you doing so near the cup", true, Away),
        // A denial in it is what the robot does too.
        ("why do you never go near the cup", true, Toward),
        ("why is it not faster", false, Faster),
        // Asking how is no complaint.
        ("what's the best way to get closer to the cup", true, Toward),
        // Annoyance after what the robot does; places said of it.
        (
            "honestly, the dawdling next to the cup drives me mad",
            true,
            Faster,
        ),
        ("hey, you're nearly on the floor", false, UP),
        ("ugh, it's way up at the top", false, DOWN),
        ("ugh, it's dragging along the bottom", false, UP),
        ("ugh, it's right up against the cup", true, Away),
        ("hey, you're way out from the cup, move in", true, Toward),
    ];
    assert_reads(cases);
}

#[test]
fn similes_wishes_and_protrusions_read_as_meant() {
    let cases: &[(&str, bool, Sense)] = &[
        // A simile said of how the robot moves is a complaint; asked for, an order.
        ("you fly by the cup like a rocket", true, Slower),
        ("it races around like a rocket", false, Slower),
        ("go like a rocket", false, Faster),
        ("it should go like a rocket", false, Faster),
        // A state to make sure of is wished for, not complained of.
        ("make certain the pace is low", false, Slower),
        ("make certain the pace is high", false, Faster),
        ("the pace is high", false, Slower),
        ("ensure the gap to the cup is big", true, Away),
        // Where the robot sticks out or lags.
        ("it pokes out in front like a nose", false, BACK),
        ("it lags behind like a tired dog", false, FRONT),
    ];
    assert_reads(cases);
}

#[test]
fn leave_to_act_reads_as_the_act() {
    let cases: &[(&str, bool, Sense)] = &[
        // The negations of "don't hesitate to", "no reason not to" do not touch what follows.
        ("don't hesitate to slow down", false, Slower),
        ("don't hesitate to keep well away from the cup", true, Away),
        ("no reason not to go higher", false, UP),
        ("there's no reason not to move back a bit", false, BACK),
        ("no reason not to give the cup more space", true, Away),
        // But a negation of its own still counts.
        ("don't hesitate to not rush", false, Slower),
        ("it would help if you sped it up", false, Faster),
    ];
    assert_reads(cases);
}

#[test]
fn a_negation_on_a_predicate_of_dislike_leaves_the_action_as_it_is() {
    let cases: &[(&str, bool, Sense)] = &[
        // The negation falls on "fail", "regret", "object", "mind", "feel bad", "shy":
        // what they introduce is asked for.
        ("never fail to keep clear of the cup", true, Away),
        ("you won't regret going faster", false, Faster),
        ("i don't object to you moving left", false, LEFT),
        ("i don't object to a slower pace", false, Slower),
        ("i don't mind if you hurry up", false, Faster),
        ("don't feel bad about drifting right", false, RIGHT),
        ("don't be shy about getting near the cup", true, Toward),
        ("you shouldn't be lazy about going fast", false, Faster),
        // A negation of the action itself, after the predicate, still counts.
        ("you won't regret not rushing", false, Slower),
        // Verbs of trying, needing, letting, bothering and risking pass the negation on.
        ("do not attempt to go higher", false, DOWN),
        ("you don't need to go so slowly", false, Faster),
        ("never let it get close to the cup", true, Away),
        ("don't bother slowing down", false, Faster),
        ("never risk getting close to the cup", true, Away),
        // A negative word that is no predicate of the action changes nothing.
        ("don't go dangerously close to the cup", true, Away),
        ("don't crash to the left", false, RIGHT),
    ];
    assert_reads(cases);
}

#[test]
fn a_predicate_the_sentiment_lexicon_lacks_is_read_through_wordnet() {
    // VADER scores none of "loath", "wary", "resist"; WordNet's words for them ("reluctant",
    // "shy", "refuse") it scores as negative. WordNet is a test dependency (see the README).
    assert_wordnet();
    let cases: &[(&str, bool, Sense)] = &[
        ("i'm not loath to move left", false, LEFT),
        ("don't be wary of getting close to the cup", true, Toward),
        ("don't resist speeding up", false, Faster),
        // Verbs that pass a negation on are still read as before.
        ("don't plan on going fast", false, Slower),
        ("do not attempt to go higher", false, DOWN),
    ];
    assert_reads(cases);
}

#[test]
fn a_predicate_of_dislike_negates_the_action_it_introduces() {
    let cases: &[(&str, bool, Sense)] = &[
        // Said without a negation, a predicate of dislike is one: the action is not wanted.
        ("avoid going fast", false, Slower),
        ("avoid rushing near the cup", true, Slower),
        ("avoid drifting left", false, RIGHT),
        ("avoid getting close to the cup", true, Away),
        ("i object to going fast", false, Slower),
        ("i'd hate to see you go higher", false, DOWN),
        ("it's difficult to go fast here", false, Slower),
        // Negated, it means the action ("don't avoid going fast" is a request to go fast).
        ("don't avoid going fast", false, Faster),
        ("don't forget to go left", false, LEFT),
        // It reaches to the end of its clause only.
        ("i hate to say it but slow down", false, Slower),
        ("sorry, i hate to ask. go left", false, LEFT),
        // A complaint stays one: "hitting" the cup is what is feared.
        ("avoid hitting the cup", true, Away),
    ];
    assert_reads(cases);
}

#[test]
fn too_before_a_predicate_negates_the_action_it_introduces() {
    let cases: &[(&str, bool, Sense)] = &[
        ("it's too cramped to go fast", false, Slower),
        ("it's too cramped here to go left", false, RIGHT),
        // A negation of the "too": the action is meant.
        ("don't be too nervous to go fast", false, Faster),
        ("it's never too soon to slow down", false, Slower),
        ("you're not too busy to climb", false, UP),
        // Not the "too" of a complaint or an amount.
        ("you're too close to the cup", true, Away),
        ("that's too far to the left", false, RIGHT),
        ("you're going too fast to stop", false, Slower),
    ];
    assert_reads(cases);
}

#[test]
fn a_verb_that_keeps_an_action_from_happening_negates_it() {
    let cases: &[(&str, bool, Sense)] = &[
        ("try to keep from rushing", false, Slower),
        ("steer clear of speeding up", false, Slower),
        ("keep away from going fast", false, Slower),
        // "back" and "back off" are no move back or away there.
        ("hold back from drifting left", false, RIGHT),
        ("don't back off from slowing down", false, Slower),
        // "stop" negates already; "benefit" is a positive word.
        ("stop yourself from rushing", false, Slower),
        ("you'd benefit from going faster", false, Faster),
        // A distance phrase before a thing, not an action, is still one.
        ("keep away from the cup", true, Away),
        ("stay away from moving parts near the cup", true, Away),
    ];
    assert_reads(cases);
}

#[test]
fn against_and_negative_pronouns_negate_the_action() {
    let cases: &[(&str, bool, Sense)] = &[
        ("i'd advise against rushing", false, Slower),
        ("i'm against a faster speed", false, Slower),
        ("i'm not against going left", false, LEFT),
        ("nobody is against a slower speed", false, Slower),
        ("nobody wants you rushing past the cup", true, Slower),
        // "against" before an object is a place, not an opposition.
        ("stop brushing up against the cup", true, Away),
        // A negative pronoun reaches to the end of its clause only.
        ("there's nothing on the right, so go right", false, RIGHT),
    ];
    assert_reads(cases);
}

#[test]
fn words_of_attention_keep_clear_of_the_object_or_slow_down() {
    let cases: &[(&str, bool, Sense)] = &[
        ("watch out for the cup", true, Away),
        ("mind the cup on your way past", true, Away),
        ("keep an eye on the cup", true, Away),
        ("be wary of the cup", true, Away),
        // Said of the speed, or of how fast: slower.
        ("watch your speed", false, Slower),
        ("mind the pace near the cup", true, Slower),
        ("keep an eye on how fast you go", false, Slower),
        ("careful how fast you pass the cup", true, Slower),
        // A call and the object alone: a warning.
        ("whoa, the cup!", true, Away),
        ("heads up, the cup is right there", true, Away),
        // "mind" and "never mind" that are no attention.
        ("i don't mind if you hurry up", false, Faster),
        ("never mind, go left", false, LEFT),
        ("could you please mind the cup this time round", true, Away),
        // "careful around" stays slower near the object.
        ("careful around the cup", true, Slower),
    ];
    assert_reads(cases);
}

#[test]
fn a_remark_that_points_at_what_the_robot_does_asks_for_the_other_way() {
    let cases: &[(&str, bool, Sense)] = &[
        ("oh look, it stays miles from the cup", true, Toward),
        ("notice how it keeps well back from the cup", true, Toward),
        ("just look how it zips by the cup", true, Slower),
        ("there she goes, creeping by the cup as usual", true, Faster),
        ("typical, it hugs the cup every time", true, Away),
        ("oh look, it dawdles along", false, Faster),
        ("there she goes, off to the right again", false, LEFT),
        ("see that? it floats up", false, DOWN),
        ("just look how it sinks down", false, UP),
        // Orders and care are not pointing.
        ("look, go left", false, LEFT),
        ("watch out for the cup", true, Away),
        ("again, slower please", false, Slower),
        ("check out the new route, go left", false, LEFT),
    ];
    assert_reads(cases);
}

#[test]
fn after_praise_the_gripe_says_what_to_fix() {
    let cases: &[(&str, bool, Sense)] = &[
        (
            "nice work, the only issue is you nearly clip the cup",
            true,
            Away,
        ),
        (
            "well done, my only complaint is the tiny margin at the cup",
            true,
            Away,
        ),
        (
            "nice work, the only issue is the dash past the cup",
            true,
            Slower,
        ),
        ("looking good, other than creeping by the cup", true, Faster),
        ("awesome, save for the drift to the right", false, LEFT),
        ("pretty good, one niggle: it bulges leftward", false, RIGHT),
        (
            "top notch, if anything a little fast overall",
            false,
            Slower,
        ),
        (
            "beautiful, only downside is poking out at the front",
            false,
            BACK,
        ),
        (
            "lovely pace, the downside is the path leans left",
            false,
            RIGHT,
        ),
        (
            "looking good, other than staying so far off the cup",
            true,
            Toward,
        ),
        // A complaint is the fix already; what falls short is said as it is.
        ("pretty good, one niggle: way too speedy", false, Slower),
        ("excellent, one problem: not high enough", false, UP),
        // An order after the marker, or a comparative, asks for itself.
        (
            "great run, if anything a bit slower next time",
            false,
            Slower,
        ),
        // "except" in an order is an exception to it, not a gripe.
        ("go slower everywhere except near the cup", true, Slower),
    ];
    assert_reads(cases);
}

#[test]
fn reports_of_the_last_run_and_feelings_about_it_ask_for_the_other_way() {
    let cases: &[(&str, bool, Sense)] = &[
        // A report of what the robot did.
        ("just now you kept a long way from the cup", true, Toward),
        (
            "during the demo you never got anywhere near the cup",
            true,
            Toward,
        ),
        ("in the trial you hurtled around the cup", true, Slower),
        ("earlier it kept straying to the right", false, LEFT),
        ("the demo plodded along throughout", false, Faster),
        // A feeling about what it does.
        ("i cringe when you pass that close to the cup", true, Away),
        (
            "it puts me on edge how near you come to the cup",
            true,
            Away,
        ),
        ("i'm worried by how low it dips", false, UP),
        (
            "it's stressful how quick the entire motion is",
            false,
            Slower,
        ),
        ("i groan when you slog by the cup", true, Faster),
        ("you whipping past the cup unnerves me", true, Slower),
        // A complaint is the fix already; what falls short is said as it is.
        ("i'm unhappy that it stays so far back", false, FRONT),
        (
            "it irritates me how it never comes forward enough",
            false,
            FRONT,
        ),
        // An order after the report is the request.
        (
            "earlier you hugged the cup, now stay even closer",
            true,
            Toward,
        ),
        // An order dated by the time is no report.
        ("today, go slower near the cup", true, Slower),
    ];
    assert_reads(cases);
}

#[test]
fn a_call_of_alarm_leaves_what_follows_it_to_say_the_change() {
    let cases: &[(&str, bool, Sense)] = &[
        // A call of alarm and the object, or where the object is: a warning.
        ("oh no oh no, cup", true, Away),
        ("warning! cup!!", true, Away),
        ("alert: cup in the way", true, Away),
        ("heads up, cup within reach", true, Away),
        ("watch it, cup close by", true, Away),
        ("stop stop, the cup!", true, Away),
        ("careful there, that's the cup", true, Away),
        // A description after the call is read as it would be alone.
        ("yikes, that's fast", false, Slower),
        ("oh dear, this is slow", false, Faster),
        ("ugh, so sluggish", false, Faster),
        ("alert, you're speeding past the cup", true, Slower),
        ("careful, cup is very near", true, Away),
        ("hey, the cup is far away, come in", true, Toward),
        ("heads up, you're drifting right", false, LEFT),
        // What is happening is a danger described.
        ("gosh, you're getting super close to the cup", true, Away),
        // "such a crawl" is too much of one.
        ("ugh, such a crawl around the cup", true, Faster),
        // An order after the call is still the order; "careful" alone still says slower.
        ("whoa, slow down", false, Slower),
        ("yikes, get away from the cup", true, Away),
        ("careful, near the cup", true, Slower),
        // "no" alone corrects, and "so" after a reason still gives the order.
        ("the cup is fragile, so keep off it", true, Away),
    ];
    assert_reads(cases);
}

#[test]
fn a_call_to_stop_an_action_negates_it() {
    let cases: &[(&str, bool, Sense)] = &[
        ("no more rushing", false, Slower),
        ("no more of the drifting left", false, RIGHT),
        ("less leaning to the left, please", false, RIGHT),
        ("that's enough speeding for today", false, Slower),
        ("we've had enough of you crowding the cup", true, Away),
        ("cut out the dawdling", false, Faster),
        ("fight the urge to go faster", false, Slower),
        // Amounts are as before: "no more speed", "less speed", "not close enough".
        ("no more speed please", false, Slower),
        ("less speed near the cup", true, Slower),
        ("you're not close enough to the cup", true, Toward),
    ];
    assert_reads(cases);
}

#[test]
fn a_clause_that_gives_the_reason_does_not_decide_the_reading() {
    let cases: &[(&str, bool, Sense)] = &[
        // The reason first, the order after the comma.
        ("because the right lane is blocked, go left", false, LEFT),
        ("to be careful, move away from the cup", true, Away),
        ("so the box doesn't slide, go slower", false, Slower),
        (
            "since the back is clear, go back",
            false,
            Sense::Direction(Dir::Back),
        ),
        // A cause, then ", so" and the order.
        (
            "the front is blocked, so go to the back",
            false,
            Sense::Direction(Dir::Back),
        ),
        ("we're late, so speed up", false, Faster),
        // The order, then the reason.
        (
            "raise the path, so it clears the box on the left",
            false,
            Sense::Direction(Dir::Up),
        ),
        ("shift it right, to face the door in front", false, RIGHT),
        ("slow down near the cup, in case it tips", true, Slower),
        // Where the part outside the "reason" has no change, the whole is read.
        ("to the left, please", false, LEFT),
        ("so much faster, please", false, Faster),
        // A place or a comparison is no reason.
        ("to the left, then up", false, LEFT),
        ("as slow as you can, near the cup", true, Slower),
    ];
    assert_reads(cases);
}

#[test]
fn console_shorthand_reads_as_engineers_mean_it() {
    let cases: &[(&str, bool, Sense)] = &[
        // A signed amount after a quantity or an axis gives the direction.
        ("gap to the cup -3cm", true, Toward),
        ("buffer around the cup +5cm", true, Away),
        ("v -40% around the cup", true, Slower),
        ("v +40% around the cup", true, Faster),
        ("v -= 20%", false, Slower),
        ("v += 20%", false, Faster),
        ("-25% speed near the cup", true, Slower),
        ("delta x -3 cm", false, LEFT),
        ("delta x +3 cm", false, RIGHT),
        ("dy = 0.03", false, FRONT),
        ("y -= 3 cm", false, BACK),
        ("z +3 cm", false, UP),
        ("dz = -0.03", false, DOWN),
        // Vectors by their largest component.
        ("move by (-0.05, 0, 0)", false, LEFT),
        ("apply an offset of (0.05, 0, 0)", false, RIGHT),
        ("move by (0, 0.05, 0)", false, FRONT),
        ("apply an offset of (0, -0.05, 0)", false, BACK),
        ("move by (0.01, 0, 0.05)", false, UP),
        ("apply an offset of (0, 0, -0.05)", false, DOWN),
        // An axis letter as what a verb of more or less changes.
        ("elevate z", false, UP),
        ("sink the z", false, DOWN),
        ("decrease the x coordinates", false, LEFT),
        ("add to y", false, FRONT),
        ("head toward lower y", false, BACK),
        ("move the path in the -x sense", false, LEFT),
        ("toward +y please", false, FRONT),
        // Factors and overrides: above one more, below one less.
        ("speed multiplier 0.6 close to the cup", true, Slower),
        ("speed multiplier 1.4 close to the cup", true, Faster),
        ("speed factor 0.8", false, Slower),
        ("speed factor 1.2", false, Faster),
        ("dial the override down to 40%", false, Slower),
        ("override to 150%", false, Faster),
        ("gap to the cup x2", true, Away),
        // Jargon.
        ("throttle down by the cup", true, Slower),
        ("throttle up by the cup", true, Faster),
        ("derate the speed near the cup", true, Slower),
        ("feed down near the cup", true, Slower),
        ("pad the cup by 10 cm", true, Away),
        ("tighten the envelope around the cup", true, Toward),
        ("grow the keep-out zone around the cup", true, Away),
        ("stretch the cycle time", false, Slower),
        // A texter's "v" is "very"; a landing pad is a thing; "x-ray" no axis.
        ("go v slowly near the cup", true, Slower),
        ("get closer to the landing pad", true, Toward),
        ("slow down near the x-ray machine", true, Slower),
    ];
    assert_reads(cases);
    // A coordinate set to a value is a place, not a move; a least distance is a floor for the
    // amount to keep, not less clearance.
    assert_eq!(read("x = 0.3", false), None);
    assert_eq!(read("min clearance from the cup = 25 cm", true), None);
    // The cue is what was typed.
    assert_eq!(read("delta x -3 cm", false).unwrap().cue, "delta x -3 cm");
    assert_eq!(
        read("speed factor 0.8", false).unwrap().cue,
        "speed factor 0.8"
    );
    let cue = read("move by (0, 0, 0.05)", false).unwrap().cue;
    assert!(cue.contains("(0, 0, 0.05)"), "{cue}");
}

#[test]
fn a_clause_that_says_what_stays_does_not_decide_the_reading() {
    let cases: &[(&str, bool, Sense)] = &[
        // The kept part names a quantity or a side; the rest is the change.
        ("speeds unchanged; climb a bit", false, UP),
        ("speeds unchanged; descend a bit", false, DOWN),
        (
            "the timing looks right; just keep farther from the cup",
            true,
            Away,
        ),
        ("retain the altitude; move over leftwards", false, LEFT),
        (
            "the pacing is spot on, the path just needs to be higher",
            false,
            UP,
        ),
        ("maintain the timing but lower the route", false, DOWN),
        (
            "leave the velocity as is and squeeze in toward the cup",
            true,
            Toward,
        ),
        (
            "without touching the geometry, go more gently throughout",
            false,
            Slower,
        ),
        (
            "with no change to the speed, shift ahead a little",
            false,
            FRONT,
        ),
        (
            "keep all the waypoints, but speed it up beside the cup",
            true,
            Faster,
        ),
        ("move it to the left, but keep the height", false, LEFT),
        // A keep order that is itself the change, or with no other clause, is read as before.
        ("keep the speed low near the cup", true, Slower),
        (
            "keep further away from the cup, and keep the speed",
            true,
            Away,
        ),
        ("don't move closer to the cup", true, Away),
    ];
    assert_reads(cases);
}

#[test]
fn learners_and_other_englishes_read_as_meant() {
    let cases: &[(&str, bool, Sense)] = &[
        // "more" before a plain adjective is its comparative; "of", "at" after near and far.
        ("come more near of the cup", true, Toward),
        ("go more far of the cup", true, Away),
        ("the robot must to be more close at the cup", true, Toward),
        ("go away more of the cup please", true, Away),
        ("near to the cup go more slow", true, Slower),
        ("near of the cup go more quick", true, Faster),
        ("the path more high please", false, UP),
        ("the path more low please", false, DOWN),
        // Words from the learner's first language, or in its sense.
        ("is necessary to approximate the cup", true, Toward),
        ("approximating more to the cup is better", true, Toward),
        ("augment the distance of the cup", true, Away),
        ("diminish the velocity near the cup", true, Slower),
        ("augmented velocity please", false, Faster),
        ("all more lento please", false, Slower),
        ("go more rapido", false, Faster),
        ("retrocede the trajectory a little", false, BACK),
        ("displace the path at left", false, LEFT),
        ("it is near the cup, separate it", true, Away),
        // "is very …" says what is wrong; the order after it is the way to go.
        ("is very near at the cup, separate it", true, Away),
        ("is very much lento near the cup", true, Faster),
        ("is very at right, move at left", false, LEFT),
        ("is very at front, move at back", false, BACK),
        ("is very at low, move at high", false, UP),
        ("go for right side more", false, RIGHT),
        ("the robot must to go to up", false, UP),
        // A tag after an order asks for agreement; after a description it says what is wrong
        // (see `hedges_warnings_and_sailors_words_read_as_meant`).
        ("speed up a bit, no?", false, Faster),
        ("better you keep lower, na?", false, DOWN),
        ("kindly get nearer the cup, no?", true, Toward),
        ("do one thing, stay left, ok?", false, LEFT),
        ("it is moving too slow, no? hurry up", false, Faster),
        // "isn't it?" follows a description, never an order; sentences that agree are read
        // as they agree.
        ("slow, isn't it?", false, Faster),
        ("bit slow, isn't it? speed up", false, Faster),
        ("rather high, isn't it? go down", false, DOWN),
        ("quite close to the cup, isn't it? back off", true, Away),
        // English as natives write it is read as before.
        ("go more slowly near the cup", true, Slower),
        (
            "the speed is very good, just go closer to the cup",
            true,
            Toward,
        ),
        ("pass the cup at high speed", true, Faster),
    ];
    assert_reads(cases);
    // A cue rewritten twice ("rápido" is "fast", "more fast" is "faster") is shown as typed.
    assert_eq!(read("more rápido", false).unwrap().cue, "more rápido");
}

#[test]
fn comparisons_read_the_way_they_point() {
    let cases: &[(&str, bool, Sense)] = &[
        // What falls short of what is wanted asks for more of it; an order "not as …" for less.
        (
            "you're not as close to the cup as you should be",
            true,
            Toward,
        ),
        (
            "it isn't nearly as far from the cup as we agreed",
            true,
            Away,
        ),
        ("not as fast, please", false, Slower),
        // Factors said as equatives: distances are distances, fractions of a speed are less.
        ("four times as near the cup, please", true, Toward),
        ("twice as far from the cup", true, Away),
        ("a quarter as fast near the cup", true, Slower),
        ("be less distant from the cup", true, Toward),
        // A quantity said to be more or less is more or less of it, not a higher path.
        ("make the gap to the cup a fraction of this", true, Toward),
        ("the clearance to the cup should be bigger", true, Away),
        ("the speed should be much higher", false, Faster),
        ("the speed near the cup ought to be lower", true, Slower),
        ("the pace should be a multiple of this", false, Faster),
        ("reduce the speed by the cup a bit more", true, Slower),
        // A side or a height of where the path is now.
        ("the path should run left of its current line", false, LEFT),
        ("keep it beneath its present route", false, DOWN),
    ];
    assert_reads(cases);
}

#[test]
fn speed_said_as_time_reads_as_speed() {
    let cases: &[(&str, bool, Sense)] = &[
        // How long the motion takes is the inverse of its speed.
        ("take a little longer beside the cup", true, Slower),
        ("spend more time near the cup", true, Slower),
        ("add two seconds by the cup", true, Slower),
        ("linger by the cup", true, Slower),
        ("stretch the motion out near the cup", true, Slower),
        ("take much less time overall", false, Faster),
        ("knock a second or two off the cup part", true, Faster),
        ("get it finished sooner", false, Faster),
        ("do the run in half the time", false, Faster),
        ("don't linger", false, Faster),
        // A complaint about the time turns the other way.
        ("near the cup it's over in no time", true, Slower),
        ("the whole path takes forever", false, Faster),
        // "time" that is not how long the motion takes changes nothing of the speed.
        ("this time, go left", false, LEFT),
        ("take your time near the cup", true, Slower),
    ];
    assert_reads(cases);
}

#[test]
fn climbing_down_is_down() {
    // "climb" is up; "climb down" (WordNet's word for "alight") is its own phrase.
    assert_reads(&[
        ("climb down a bit", false, DOWN),
        ("climb down a little please", false, DOWN),
        ("climb a bit", false, UP),
    ]);
}

#[test]
fn a_rare_word_is_read_as_the_wordnet_word_for_it_the_table_knows() {
    // None of these words is in the table; WordNet's words for them are ("plod", "rush",
    // "climb", "withdraw", "sink", "climb down"). WordNet is a test dependency (see the README).
    assert_wordnet();
    let cases: &[(&str, bool, Sense)] = &[
        ("slog a little", false, Slower),
        ("hie a little", false, Faster),
        ("mount a little", false, UP),
        ("retire a bit", false, BACK),
        ("slump a little", false, DOWN),
        ("alight a bit", false, DOWN),
        ("evade the cup", true, Away),
        ("tarry by the cup", true, Slower),
    ];
    assert_reads(cases);
    // The cue says which word was read as which.
    let r = read("mount a little", false).unwrap();
    assert_eq!(r.cue, "mount ≈ climb");
    // "soar" is also "zoom" (faster) as well as "soar up": words that disagree read nothing,
    // and a word with no WordNet word the table knows reads nothing.
    assert!(read("soar a touch", false).is_none());
    assert!(read("gallop past the cup", true).is_none());
    // A command with a word the table uses for a change ("route", "height") is left to the
    // intent head and the similarity guess: the backoff reads only what would be refused.
    assert!(read("slog along the whole route", false).is_none());
    assert!(read("heighten it a bit", false).is_none());
    // "climb down" (WordNet's word for "alight") is the table's own phrase: down, not "climb".
    assert_eq!(read("climb down a bit", false).unwrap().sense, DOWN);
}

#[test]
fn the_synonym_backoff_leaves_forms_of_table_words_modals_and_words_of_care_alone() {
    assert_wordnet();
    // "risen" is a form of "rise", a table word: swapped, it read as the order "rise" (up).
    assert_ne!(
        read("it has risen too far", false).map(|r| r.sense),
        Some(UP)
    );
    // "can" is a modal, not WordNet's "can" (to put up, up).
    let r = read("you can probably afford to keep further off the cup", true);
    assert!(r.as_ref().is_none_or(|r| r.sense != UP), "{r:?}");
    // "wary" is a word of care: "shy of" (its WordNet word) read as closer.
    let r = read("don't be wary of leaving room around the cup", true);
    assert!(r.as_ref().is_none_or(|r| r.sense != Toward), "{r:?}");
    // A rare word after a modal is still read.
    assert_reads(&[
        ("could you slog a little", false, Slower),
        ("you might evade the cup", true, Away),
    ]);
}

#[test]
fn idling_along_tempering_and_moderating_are_slower() {
    assert_reads(&[
        ("would you idle along when passing the cup", true, Slower),
        ("we're losing time idling at the cup", true, Faster),
        ("could you temper the pace throughout", false, Slower),
        ("moderate the speed near the cup", true, Slower),
    ]);
}

#[test]
fn a_wordnet_phrase_is_not_read_by_its_particle_alone() {
    // "frame" is WordNet's "set up": not up. "slump" is "slide down", a table verb: down.
    assert_wordnet();
    let r = read("let the cup grow in frame", true);
    assert!(r.as_ref().is_none_or(|r| r.sense != UP), "{r:?}");
    assert_reads(&[("slump a little", false, DOWN)]);
}

#[test]
fn the_synonym_backoff_skips_things_possessed_predictions_and_distance_without_an_object() {
    assert_wordnet();
    // "face" after "crate's" is a noun: WordNet's verb "front" read it as the front.
    let r = read("you're in the cup's face", true);
    assert!(r.as_ref().is_none_or(|r| r.sense != FRONT), "{r:?}");
    // "will fall off" says what would happen: not "descend".
    let r = read("stuff will fall off if you drive like this", false);
    assert!(r.as_ref().is_none_or(|r| r.sense != DOWN), "{r:?}");
    // No object named: a synonym that asks a distance is no reading.
    let r = read("it'll all shake apart at this speed", false);
    assert!(
        r.as_ref().is_none_or(|r| !matches!(r.sense, Toward | Away)),
        "{r:?}"
    );
    // A request with "will you" still reads.
    assert_reads(&[("will you slog a little", false, Slower)]);
}

#[test]
fn a_statement_of_what_the_robot_does_asks_for_the_other_way() {
    let cases: &[(&str, bool, Sense)] = &[
        ("this thing crowds the cup", true, Away),
        ("the tool knocks into the cup", true, Away),
        ("the bot hurries by the cup", true, Slower),
        ("this thing dithers near the cup", true, Faster),
        ("the bot stalls beside the cup", true, Faster),
        ("the bot speeds along", false, Slower),
        ("this thing plods", false, Faster),
        ("the bot tilts rightwards", false, LEFT),
        ("it holds back", false, FRONT),
        ("the trajectory advances toward the front", false, BACK),
        ("the bot ducks down", false, UP),
        ("this thing went up high", false, DOWN),
        ("it ascends", false, DOWN),
        // A denial is read as what is missing.
        ("it doesn't slow down at the cup", true, Slower),
        ("the bot doesn't go near the cup", true, Toward),
        ("it doesn't move left", false, LEFT),
        // An order after the statement is the request; orders, wishes and comparatives are
        // read as they are.
        ("the trajectory swerved right, so go left", false, LEFT),
        ("it should go left", false, LEFT),
        ("you need to slow down near the cup", true, Slower),
        ("it goes slower near the cup", true, Slower),
        ("the robot will hit the cup", true, Away),
        ("go up high", false, UP),
    ];
    assert_reads(cases);
    assert!(states_what_it_does("the end effector nearly hit the cup"));
    assert!(!states_what_it_does("the cup is fragile"));
    assert!(!states_what_it_does("it should go left"));
    assert!(!is_comparative("dither") && is_comparative("slower"));
}

#[test]
fn a_statement_after_a_frame_that_asks_nothing_asks_for_the_other_way() {
    let cases: &[(&str, bool, Sense)] = &[
        ("mate, this thing avoids the cup by a mile", true, Toward),
        ("it's obvious that the bot clips the cup", true, Away),
        ("i can tell that the bot hustles past the cup", true, Slower),
        ("mate, this thing dithers near the cup", true, Faster),
        (
            "every time i watch, the tool hurries everything",
            false,
            Slower,
        ),
        ("you know, this thing plods", false, Faster),
        ("interesting how the trajectory swerves right", false, LEFT),
        ("i can tell that the bot falls back", false, FRONT),
        ("note: the trajectory peaks way up", false, DOWN),
        // Frames that ask, or a change before the split, are read as they are.
        ("make sure that it stays away from the cup", true, Away),
        ("see to it that the arm goes left", false, LEFT),
        ("when you pass the cup, it should slow down", true, Slower),
        ("go left, the arm drifts right", false, LEFT),
        // A frame that wishes says what should happen.
        ("ideally, the bot drifts left", false, LEFT),
        (
            "the goal is that the tool keeps away from the cup",
            true,
            Away,
        ),
        (
            "in a perfect world, this thing tiptoes by the cup",
            true,
            Slower,
        ),
    ];
    assert_reads(cases);
    assert!(states_what_it_does("fyi - the end effector knocks the cup"));
    assert!(!states_what_it_does("make sure that the arm goes left"));
}

#[test]
fn a_frame_with_a_word_for_a_change_asks_for_it() {
    let cases: &[(&str, bool, Sense)] = &[
        // The frame asks: the statement after it is read as it is, or agrees.
        ("more room, the arm scrapes the cup", true, Away),
        ("the idea: the arm stays near the cup", true, Toward),
        // "the plan: the tool …" is a wish, not a subject "the plan the tool".
        ("the plan: the tool crawls past the cup", true, Slower),
        // How often, and how much, are no change: the statement is turned.
        ("every time i look, the bot zips past the cup", true, Slower),
        ("each time it runs, you hug the cup", true, Away),
        ("oddly enough, the bot steers leftward", false, RIGHT),
    ];
    assert_reads(cases);
    assert!(!states_what_it_does("the plan: the tool crawls"));
    // The frame holds a change the table cannot read: no statement to turn.
    assert!(!states_what_it_does("a snail's pace, that's how it moves"));
    assert!(states_what_it_does("every time it runs, the tool crawls"));
}

#[test]
fn a_view_someone_reports_of_what_the_robot_does_asks_the_other_way() {
    let cases: &[(&str, bool, Sense)] = &[
        ("the trainer says it rushes past the cup", true, Slower),
        ("my supervisor reckons you graze the cup", true, Away),
        ("the boss says it leans to the right", false, LEFT),
        ("they tell me the drone drifts rightward", false, LEFT),
        ("reportedly the arm tilts left", false, RIGHT),
        ("i hear the robot crawls along", false, Faster),
        // "You" and a verb that could order is what they say the robot does.
        ("my colleague thinks you surge ahead", false, BACK),
    ];
    assert_reads(cases);
    assert_eq!(
        read("i'm told the drone soars way up", false).map(|r| r.sense),
        Some(DOWN)
    );
    // A verb of saying or one that also demands passes an order on: "you" and an order verb
    // after it is the order.
    let passed_on: &[(&str, bool, Sense)] = &[
        (
            "our safety officer insists you avoid the cup widely",
            true,
            Away,
        ),
        ("the boss says you keep nearer to the cup", true, Toward),
        (
            "the supervisor told me you slow down by the cup",
            true,
            Slower,
        ),
        // A subject and a mark end the clause: what follows is the order.
        ("i hear you, but slow it down", false, Slower),
    ];
    assert_reads(passed_on);
    // An order that gives its reason with a view is the order.
    assert_eq!(
        read("move left because the boss says it drifts right", false).map(|r| r.sense),
        Some(LEFT)
    );
    // A subject spelt out from shorthand ("u": you) is longer than what was typed.
    for typed in [
        "the boss says u",
        "i hear u, go left",
        "they tell me u r slow",
    ] {
        let _ = read(typed, false);
    }
}

#[test]
fn an_order_for_a_result_before_a_statement_asks_for_it() {
    let cases: &[(&str, bool, Sense)] = &[
        ("see that it stays clear of the cup", true, Away),
        ("just check that the arm slows by the cup", true, Slower),
        ("please double check that you go left", false, LEFT),
        ("verify that the drone climbs a bit", false, UP),
        // Reports and pointing still say what the robot does.
        ("you can see that it veers to the left", false, RIGHT),
        ("mind you, the robot creeps along", false, Faster),
    ];
    assert_reads(cases);
    assert!(!states_what_it_does("check that the tool crawls"));
    assert!(states_what_it_does("i can see that the tool crawls"));
}

#[test]
fn a_question_that_points_with_a_verb_of_seeing_asks_for_the_other_way() {
    let cases: &[(&str, bool, Sense)] = &[
        ("can you see that you drift left?", false, RIGHT),
        ("can you notice how it speeds along?", false, Slower),
        (
            "can you see the way the tool rushes by the cup?",
            true,
            Slower,
        ),
        ("could you see how the gripper edges forward?", false, BACK),
        // Without a question mark, "could you see that …" asks for what it says.
        ("could you see that it slows down by the cup", true, Slower),
        ("can you make sure that it goes left", false, LEFT),
    ];
    assert_reads(cases);
    assert!(states_what_it_does("can you see how the tool crawls?"));
    assert!(!states_what_it_does("could you see that the tool crawls"));
}

#[test]
fn a_condition_on_the_speaker_asks_for_nothing() {
    let cases: &[(&str, bool, Sense)] = &[
        (
            "if i'm honest, the gripper creeps toward the front",
            false,
            BACK,
        ),
        ("when i stand here, you brush the cup", true, Away),
        ("whenever we test it, the drone sinks low", false, UP),
        ("if memory serves me, it floats high", false, DOWN),
        (
            "if you want my honest opinion, you loop wide of the cup",
            true,
            Toward,
        ),
        // A condition on the robot still asks.
        ("when you reach the cup, go slower", true, Slower),
        ("once we start, go left", false, LEFT),
    ];
    assert_reads(cases);
    assert!(states_what_it_does("if you ask me, the tool crawls"));
    assert!(!states_what_it_does("if you pass the cup, the tool crawls"));
}

#[test]
fn a_gerund_after_pointing_says_what_the_robot_does() {
    let cases: &[(&str, bool, Sense)] = &[
        ("off we go, swinging wide of the cup", true, Toward),
        ("here it comes again, rushing by the cup", true, Slower),
        ("away you go, brushing the cup", true, Away),
        ("caught you at it, veering to the right", false, LEFT),
        ("same old thing, the gripper sagging low", false, UP),
        ("as ever, the drone soaring up high", false, DOWN),
        ("same as usual, the arm dawdling along", false, Faster),
        ("spot the tool edging forward?", false, BACK),
        ("see you lagging at the back?", false, FRONT),
        // "cart" is the robot here, not a verb of dislike that negates what follows.
        ("typical, the cart leaning right", false, LEFT),
        // After "as usual" an order still asks for what it says.
        ("as usual, go slow near the cup", true, Slower),
        ("off you go, but keep left", false, LEFT),
    ];
    assert_reads(cases);
}

#[test]
fn an_order_with_a_condition_on_what_the_robot_does_asks_for_the_order() {
    let cases: &[(&str, bool, Sense)] = &[
        ("if you drift right, head left", false, LEFT),
        ("when it creeps past the cup, hurry", true, Faster),
        ("whenever you hover high, come lower", false, DOWN),
        ("as soon as it nears the cup, back off", true, Away),
        ("every time you lag behind, push forward", false, FRONT),
        (
            "the moment it swings wide of the cup, move closer",
            true,
            Toward,
        ),
        ("slow down whenever you zoom by the cup", true, Slower),
        ("go up if the gripper dips low", false, UP),
        ("shift right once it wanders left", false, RIGHT),
        // A mishap, then its cause: the cause is what should change.
        ("you'll hit the cup if you stay this close", true, Away),
        // A statement with a time clause is still a statement.
        ("it slows right down when it reaches the cup", true, Faster),
    ];
    assert_reads(cases);
}

#[test]
fn a_negated_remark_before_an_order_leaves_the_order_as_it_is() {
    let cases: &[(&str, bool, Sense)] = &[
        ("don't be nervy, head closer to the cup", true, Toward),
        ("never fear, speed up", false, Faster),
        ("no hard feelings, move leftward", false, LEFT),
        ("nothing to worry about, go lower", false, DOWN),
        ("don't take offence, slow down near the cup", true, Slower),
        // A remark of negators alone is no such remark.
        ("never, ever go fast near the cup", true, Slower),
        // Asking leave asks for what follows.
        ("mind if it goes higher?", false, UP),
        ("would you mind if we went slower", false, Slower),
        ("mind edging to the right?", false, RIGHT),
        // "Mind" before the cup is a warning of it.
        ("mind the cup", true, Away),
    ];
    assert_reads(cases);
    // One that asks for a change itself is none either.
    assert!(negated_remark("don't worry"));
    assert!(!negated_remark("don't rush"));
    assert!(!negated_remark("never"));
}

#[test]
fn a_comparative_the_robot_could_hardly_pass_asks_for_the_other_way() {
    let cases: &[(&str, bool, Sense)] = &[
        ("could you be any slower?", false, Faster),
        ("can the gripper be any more to the left?", false, RIGHT),
        (
            "would the arm care to be any closer to the cup?",
            true,
            Away,
        ),
        ("any faster and it'll fall apart", false, Slower),
        ("any nearer the cup and it's gone", true, Away),
        ("if it sat any lower, it would scrape the bench", false, UP),
        (
            "if you drifted any further back, you'd fall off",
            false,
            FRONT,
        ),
        // A plain question for more, and a comparison with something else, ask for themselves.
        ("could you go any faster?", false, Faster),
        ("my dog walks faster than that", false, Faster),
        ("any chance you could go higher?", false, UP),
    ];
    assert_reads(cases);
}

#[test]
fn a_question_about_what_the_robot_means_or_fears_asks_for_the_other_way() {
    let cases: &[(&str, bool, Sense)] = &[
        ("are you trying to rush past the cup?", true, Slower),
        (
            "is the gripper hoping to creep along forever?",
            false,
            Faster,
        ),
        ("does it want to drift left?", false, RIGHT),
        ("are you scared of the cup?", true, Toward),
        ("is it afraid of heights?", false, UP),
        ("does the drone have a thing for the cup?", true, Away),
        // "Do you want to …?" offers as often as it mocks: read as it is.
        ("do you want to slow down near the cup?", true, Slower),
    ];
    assert_reads(cases);
}

#[test]
fn a_sarcastic_order_asks_for_the_other_way() {
    let cases: &[(&str, bool, Sense)] = &[
        ("great, drift right some more", false, LEFT),
        ("brilliant, go even faster, why not", false, Slower),
        ("oh perfect, crawl past the cup even slower", true, Faster),
        ("sure, go ahead and knock into the cup", true, Away),
        ("lovely, sink lower, i dare you", false, UP),
        // Praise before a plain order, or with "again" alone, means it.
        ("great, go left", false, LEFT),
        ("perfect, slow down again", false, Slower),
        ("sure, go ahead and move closer to the cup", true, Toward),
    ];
    assert_reads(cases);
    // A fall is no collision: "go ahead and drop lower" may mean it.
    assert!(read_sarcastic_order("sure, go ahead and drop lower", false).is_none());
    assert!(read_sarcastic_order("sure, go ahead and bump the cup", true).is_some());
}

#[test]
fn go_ahead_and_gives_leave_for_the_order_after_it() {
    let cases: &[(&str, bool, Sense)] = &[
        ("go ahead and drop lower", false, DOWN),
        ("sure, go right ahead and move back a bit", false, BACK),
        ("you can go ahead and shift left", false, LEFT),
        (
            "by all means go ahead and slow down near the cup",
            true,
            Slower,
        ),
        // Without "and" it is still a move to the front; sarcasm is still sarcasm.
        ("go ahead a bit", false, FRONT),
        ("sure, go ahead and bump the cup", true, Away),
    ];
    assert_reads(cases);
}

#[test]
fn a_taken_back_order_gives_way_to_the_one_after() {
    let cases: &[(&str, bool, Sense)] = &[
        ("move left, no wait, right", false, RIGHT),
        (
            "keep away from the cup — sorry, i meant closer",
            true,
            Toward,
        ),
        ("hurry past the cup, scratch that, slower", true, Slower),
        ("go up, oops, i mean go back", false, BACK),
        ("lower, er, higher", false, UP),
        ("faster... actually, no, calm down", false, Slower),
        ("hug the cup — correction: give it room", true, Away),
        // No earlier order, nothing taken back.
        ("actually, slow down near the cup", true, Slower),
        ("sorry, could you go a bit faster", false, Faster),
        ("i mean it, keep away from the cup", true, Away),
        // "No" before a limit, "sorry" before an apology: no taking back.
        ("keep away from the cup, no closer than that", true, Away),
    ];
    assert_reads(cases);
    let taken = |text: &str| taken_back(text, &corrections(text), false).map(|t| t.to_string());
    assert_eq!(
        taken("go left, no wait, go right").as_deref(),
        Some("go right")
    );
    assert_eq!(taken("go left please"), None);
    // A bare comparative keeps the order's quantity.
    assert_reads(&[
        ("nearer the cup, wait, no, further", true, Away),
        (
            "more room around the cup, on second thought, less",
            true,
            Toward,
        ),
        ("less speed, actually, more", false, Faster),
        ("no, no, slower", false, Slower),
    ]);
}

#[test]
fn words_that_take_back_only_after_a_boundary_do_so_there() {
    assert_reads(&[
        ("go right, never mind, go left", false, LEFT),
        ("hug the cup, i take that back, give it space", true, Away),
        (
            "keep clear of the cup, scrap that, come closer",
            true,
            Toward,
        ),
        ("move forward, i take it back, move back", false, BACK),
        ("make it slower, hmmm no, make it quicker", false, Faster),
        ("go down a bit, come to think of it, go up", false, UP),
    ]);
    // At the command's start they take nothing back: what follows is read as before.
    assert_eq!(
        after_taking_back("never mind the speed, move right", false),
        None
    );
    assert_eq!(
        after_taking_back("never mind, go left", true),
        Some("go left")
    );
}

#[test]
fn an_order_turned_round_asks_for_its_opposite() {
    let cases: &[(&str, bool, Sense)] = &[
        ("move right — no, the other way", false, LEFT),
        (
            "give the cup more room, or rather the opposite",
            true,
            Toward,
        ),
        ("pick up the pace, actually, do the reverse", false, Slower),
        ("drift left, actually, reverse that", false, RIGHT),
        ("descend... no, other way round", false, UP),
        ("slide right... wrong way, the other way", false, LEFT),
        ("hurry past the cup, hang on, flip that", true, Slower),
        // A correction before the turn is read first.
        ("go left, no wait, right... no, the other way", false, LEFT),
        // After a complaint the other way is its fix.
        (
            "you're hanging too far right, go the other way",
            false,
            LEFT,
        ),
        // "The other way" that is no turn of the order.
        (
            "keep away from the cup, the other way is blocked",
            true,
            Away,
        ),
        ("go left, the opposite side is crowded", false, LEFT),
    ];
    assert_reads(cases);
    assert!(turned_round(&corrections("the other way"), false).is_none());
}

#[test]
fn a_direction_said_against_an_object_is_the_robot_s() {
    let cases: &[(&str, bool, Sense)] = &[
        // Where the object should be from the robot: the robot goes the other way.
        ("keep the cup on your left", true, RIGHT),
        (
            "as you pass, the cup should be off your right shoulder",
            true,
            LEFT,
        ),
        (
            "route it so the cup sits on the right of the arm",
            true,
            LEFT,
        ),
        ("the cup should stay beneath the drone", true, UP),
        ("pass with the cup at your back", true, FRONT),
        // Which side of the object the robot takes.
        ("go past the cup on its left", true, LEFT),
        ("swing by the cup, keeping round its back", true, BACK),
        ("hop up and over the cup", true, UP),
        // Nothing against an object, or a change of another kind read: as before.
        ("move to your left", false, LEFT),
        ("move the arm to your left", false, LEFT),
        ("keep away from the cup on your left", true, Away),
        ("slow down in front of the cup", true, Slower),
        ("move left, the cup is behind you", true, LEFT),
    ];
    assert_reads(cases);
}

#[test]
fn advice_in_the_past_asks_for_it_now() {
    let cases: &[(&str, bool, Sense)] = &[
        ("you could've moved left", false, LEFT),
        ("you really should've stayed back", false, BACK),
        ("you might've zipped past the cup", true, Faster),
        ("it'd have been smarter to rise a bit", false, UP),
        // What should not have been is what the robot did.
        ("you didn't need to race past the cup", true, Slower),
        ("it oughtn't to have swung over to the left", false, RIGHT),
        ("you shouldn't have dropped so low", false, UP),
        // Not advice: as before.
        ("you should slow down near the cup", true, Slower),
        ("you could go a bit higher", false, UP),
    ];
    assert_reads(cases);
}

#[test]
fn a_message_passed_on_is_read_as_said_to_the_robot() {
    let cases: &[(&str, bool, Sense)] = &[
        // A statement passed on is turned as the statement is.
        ("tell the arm that it zips past the cup", true, Slower),
        ("let it know it dawdles by the cup", true, Faster),
        (
            "could you tell the bot it hangs out on the right",
            false,
            LEFT,
        ),
        // An order passed on, and one not to.
        ("remind the rover to stay clear of the cup", true, Away),
        ("please get the drone to lift its path", false, UP),
        ("have the gripper nudge left", false, LEFT),
        ("warn the arm never to drift left", false, RIGHT),
        ("urge it not to creep past the cup", true, Faster),
        // Nothing passed on: as before.
        ("get closer to the cup", true, Toward),
        ("get away from the cup", true, Away),
    ];
    assert_reads(cases);
}

#[test]
fn an_order_in_the_passive_or_as_a_need_is_read_as_the_order() {
    let cases: &[(&str, bool, Sense)] = &[
        // "raise" alone is a direction; with the tempo, a speed.
        ("the tempo ought to be raised throughout", false, Faster),
        ("the cup has got to be given more room", true, Away),
        ("everything should be nudged rightward", false, RIGHT),
        ("the margin around the cup wants increasing", true, Away),
        ("the speed needs turning down", false, Slower),
        ("it needs to be slid left a touch", false, LEFT),
        // Not an order in the passive: as before.
        ("the path should be lower", false, DOWN),
        (
            "the path should be twice as far from the cup as now",
            true,
            Away,
        ),
        ("the client wants it further from the cup", true, Away),
    ];
    assert_reads(cases);
}

#[test]
fn a_change_is_placed_by_a_word_of_place_before_a_noun_phrase() {
    for placed in [
        "slow down near the oven",
        "ease up as you pass the telly",
        "take it slower as you near the dryer",
        "slow down next to the cabinet of servers",
        "go slowly in the vicinity of the crib",
        "hurry past the pram",
        "slow down where the cat sleeps",
    ] {
        assert!(places_the_change(placed), "{placed}");
    }
    for nowhere in [
        "take the milking slower",
        "hurry through the task",
        "speed up the loading",
        "the watering round should be quicker",
        "slow down for the rush hour",
        "go faster by 20 percent",
    ] {
        assert!(!places_the_change(nowhere), "{nowhere}");
    }
}

#[test]
fn a_clause_of_its_own_about_a_thing_is_told_from_the_speed_order() {
    for there in [
        "the brew pot is hot, go gently",
        "slow down, the tv is on",
        "the barrow is full of soil so take it slowly",
    ] {
        assert!(speaks_of_a_thing_there(there), "{there}");
    }
    for order in [
        // The noun phrase is what the order is about, in its one clause.
        "the unloading should be gentler",
        "take the milking slower",
        // A clause that asks a change of speed itself.
        "slow down, the pace is too quick",
        "the run is too slow, hurry",
    ] {
        assert!(!speaks_of_a_thing_there(order), "{order}");
    }
}

#[test]
fn a_change_word_after_a_phrase_is_read_with_what_it_changes() {
    let cases: &[(&str, bool, Sense)] = &[
        // "near the cup" had read as closer; the speed there is what comes down.
        ("bring the speed near the cup down", true, Slower),
        ("turn the tempo around the cup up a notch", true, Faster),
        ("bring the gap next to the cup up", true, Away),
        ("turn the space you keep from the cup down", true, Toward),
        ("bring the pace along the whole run up", false, Faster),
        (
            "shift the track, all of it, over to the right",
            false,
            RIGHT,
        ),
        // The change as an adjective, a participle or a place at the end.
        (
            "make the distance you keep from the cup smaller",
            true,
            Toward,
        ),
        ("get the gap next to the cup widened", true, Away),
        ("keep the speed past the cup lower", true, Slower),
        ("keep the tempo along the whole run higher", false, Faster),
        (
            "make the path, every bit of it, sit further back",
            false,
            BACK,
        ),
        // Not a phrase before the change word: as before.
        (
            "lovely pace, the downside is the path leans left",
            false,
            RIGHT,
        ),
        (
            "route it so the cup ends up at the robot's back",
            true,
            FRONT,
        ),
        ("bring the speed down near the cup", true, Slower),
    ];
    assert_reads(cases);
}

#[test]
fn a_robot_at_a_surface_of_the_room_is_asked_away_from_it() {
    let cases: &[(&str, bool, Sense)] = &[
        ("it's practically on the ground", false, UP),
        ("the drone keeps bumping the roof", false, DOWN),
        // The first surface said is the one: the ceiling's tiles.
        ("it's scraping the ceiling tiles", false, DOWN),
        ("it's hugging the right wall", false, LEFT),
        ("you're scraping the wall behind you", false, FRONT),
        // An order to go there: as before.
        ("go closer to the floor", false, DOWN),
        ("stay near the left wall", false, LEFT),
    ];
    assert_reads(cases);
}

#[test]
fn a_surface_leaves_a_reading_of_speed_or_distance_as_it_is() {
    let cases: &[(&str, bool, Sense)] = &[
        // A statement: the other way of what it says, the surface only where it is said.
        (
            "the robot zooms along close to the floor",
            false,
            Sense::Slower,
        ),
        ("it dawdles on the ground", false, Sense::Faster),
        (
            "the gripper keeps touching the cup on the floor",
            true,
            Sense::Away,
        ),
        // The surface still says where the robot is when nothing else is read, and when the
        // only thing named is the surface.
        ("it's nearly brushing the floor", false, UP),
        (
            "you're practically touching the wall on your right",
            true,
            LEFT,
        ),
        ("the drone keeps bumping the roof", true, DOWN),
    ];
    assert_reads(cases);
}

#[test]
fn a_word_of_heed_points_at_the_noun_phrase_after_it() {
    for (text, want) in [
        (
            "careful with the carving knife, slow down",
            vec!["carving knife"],
        ),
        ("mind the trolley and go slower", vec!["trolley"]),
        ("there's a dog, so slow down", vec!["dog"]),
        ("go slower on account of the wet floor", vec!["wet floor"]),
        // No word of heed, or none before a determiner.
        ("slow down near the cup", vec![]),
        ("take the milking slower", vec![]),
        ("slow down for now", vec![]),
    ] {
        assert_eq!(heeded_phrases(text), want, "{text}");
    }
}

#[test]
fn an_order_after_heeding_a_thing_is_the_order() {
    let cases: &[(&str, bool, Sense)] = &[
        ("watch the cup and slow down", true, Slower),
        ("look at the glass, then move left", true, LEFT),
        ("keep your eyes on the cup and back away", true, Away),
        ("notice the crowd and go faster", false, Faster),
        // Pointing at what the robot does is still a description of it.
        ("watch it clip the cup", true, Away),
    ];
    assert_reads(cases);
}

#[test]
fn a_frame_that_ends_in_how_describes_what_follows() {
    let cases: &[(&str, bool, Sense)] = &[
        ("see how closely it follows the cup", true, Away),
        ("notice how high the path goes", false, DOWN),
        ("watch how it sags down low", false, UP),
        // As "look how …" was read already.
        ("look how close it gets to the cup", true, Away),
    ];
    assert_reads(cases);
}

#[test]
fn a_degree_before_a_clause_after_how_says_how_much_of_it() {
    let cases: &[(&str, bool, Sense)] = &[
        ("observe how much it leans left", false, RIGHT),
        ("look how much it hurries", false, Slower),
        // "Far" says how far, kept with the clause.
        ("see how far it falls back", false, FRONT),
        // A degree with no clause of its own is read as before.
        ("look how close it gets to the cup", true, Away),
        ("see how low it dips", false, UP),
    ];
    assert_reads(cases);
}
