//! Words for what a scene already says about each object: a colour name from its display
//! colour, shape words from its collision shape, and size words ("the big one", "the tallest
//! thing") from how it compares with the other objects. Grounding matches a command's noun
//! phrases against these as well as the names, so "the red box" finds the toolbox.

use crate::scene::{Scene, SceneObject, Shape};

/// Colour names by kind of colour (several where people use several).
const BLACK: &[&str] = &["black", "dark"];
const WHITE: &[&str] = &["white"];
const LIGHT_GREY: &[&str] = &["grey", "gray", "silver"];
const DARK_GREY: &[&str] = &["grey", "gray", "dark"];
const RED: &[&str] = &["red"];
const BROWN: &[&str] = &["brown", "wooden"];
const ORANGE: &[&str] = &["orange"];
const OLIVE: &[&str] = &["brown", "olive"];
const YELLOW: &[&str] = &["yellow"];
const GREEN: &[&str] = &["green"];
const CYAN: &[&str] = &["cyan", "teal"];
const BLUE: &[&str] = &["blue"];
const PURPLE: &[&str] = &["purple", "violet"];
const PINK: &[&str] = &["pink", "magenta"];
/// Every entry [`colour_names`] can give; [`is_colour_word`] reads the same table.
const PALETTE: &[&[&str]] = &[
    BLACK, WHITE, LIGHT_GREY, DARK_GREY, RED, BROWN, ORANGE, OLIVE, YELLOW, GREEN, CYAN, BLUE,
    PURPLE, PINK,
];

/// Everyday colour names of an sRGB colour (an entry of [`PALETTE`]).
pub fn colour_names(rgb: [f32; 3]) -> &'static [&'static str] {
    let [r, g, b] = rgb;
    let max = r.max(g).max(b);
    let min = r.min(g).min(b);
    let v = max;
    let s = if max > 0.0 { (max - min) / max } else { 0.0 };
    if v < 0.22 {
        return BLACK;
    }
    if s < 0.15 {
        return if v > 0.88 {
            WHITE
        } else if v > 0.6 {
            LIGHT_GREY
        } else {
            DARK_GREY
        };
    }
    let d = max - min;
    let h = if max == r {
        60.0 * ((g - b) / d).rem_euclid(6.0)
    } else if max == g {
        60.0 * ((b - r) / d + 2.0)
    } else {
        60.0 * ((r - g) / d + 4.0)
    };
    match h {
        h if !(15.0..345.0).contains(&h) => RED,
        h if h < 45.0 && v < 0.7 => BROWN,
        h if h < 45.0 => ORANGE,
        h if h < 70.0 && v < 0.6 => OLIVE,
        h if h < 70.0 => YELLOW,
        h if h < 170.0 => GREEN,
        h if h < 200.0 => CYAN,
        h if h < 260.0 => BLUE,
        h if h < 290.0 => PURPLE,
        _ => PINK,
    }
}

/// Whether `word` is one of the colour names objects are described by.
pub fn is_colour_word(word: &str) -> bool {
    PALETTE.iter().any(|names| names.contains(&word))
}

/// A noun phrase's colour words and, apart, the rest of it: its noun ("red pillar box" →
/// (["red"], "pillar box")).
pub fn colours_and_noun(phrase: &str) -> (Vec<String>, String) {
    let (colours, noun): (Vec<String>, Vec<String>) = crate::lexicon::words(phrase)
        .into_iter()
        .partition(|w| is_colour_word(w));
    (colours, noun.join(" "))
}

/// The palette's name for a colour word it lacks: a CSS named colour ("navy" is blue, "crimson"
/// red, "tan" a light brown), `None` for a palette word or a word that names no colour.
pub fn palette_name(word: &str) -> Option<&'static str> {
    static NAMED: std::sync::OnceLock<std::collections::HashMap<String, [u8; 3]>> =
        std::sync::OnceLock::new();
    // The names only: `csscolorparser::parse` also reads hex, where "bad" and "face" are colours.
    let named = NAMED.get_or_init(|| {
        csscolorparser::NAMED_COLORS
            .entries()
            .map(|(name, rgb)| (name.as_str().to_ascii_lowercase(), *rgb))
            .collect()
    });
    if is_colour_word(word) {
        return None;
    }
    let rgb = named.get(word)?.map(|c| f32::from(c) / 255.0);
    colour_names(rgb).first().copied()
}

/// Whether `word` names a colour, in the palette or as a CSS colour name.
pub fn names_a_colour(word: &str) -> bool {
    is_colour_word(word) || palette_name(word).is_some()
}

/// Shape nouns of a collision shape.
pub fn shape_words(shape: &Shape) -> &'static [&'static str] {
    match *shape {
        Shape::Sphere { .. } => &["sphere", "ball", "round thing", "round object"],
        Shape::Box { half_extents: h } => {
            let (lo, hi) = (h[0].min(h[1]).min(h[2]), h[0].max(h[1]).max(h[2]));
            if lo > 0.7 * hi {
                &["box", "cube", "block"]
            } else {
                &["box", "block"]
            }
        }
        Shape::Cylinder {
            radius,
            half_height,
        } => {
            if half_height > 1.5 * radius {
                &["cylinder", "tall cylinder", "column", "tube"]
            } else {
                &["cylinder", "round thing", "round container", "can"]
            }
        }
    }
}

/// Height and volume of an object's shape.
fn measures(o: &SceneObject) -> (f64, f64) {
    match o.shape {
        Shape::Sphere { radius } => (
            2.0 * radius,
            4.0 / 3.0 * std::f64::consts::PI * radius.powi(3),
        ),
        Shape::Box { half_extents: h } => (2.0 * h[2], 8.0 * h[0] * h[1] * h[2]),
        Shape::Cylinder {
            radius,
            half_height,
        } => (
            2.0 * half_height,
            std::f64::consts::PI * radius * radius * 2.0 * half_height,
        ),
    }
}

/// An object's extent along x and y.
fn footprint(o: &SceneObject) -> [f64; 2] {
    match o.shape {
        Shape::Sphere { radius } | Shape::Cylinder { radius, .. } => [2.0 * radius; 2],
        Shape::Box { half_extents: h } => [2.0 * h[0], 2.0 * h[1]],
    }
}

/// What each object may be called besides its name: "{colour} {shape}", "{colour} one",
/// "{colour} thing", the shape nouns, and "{colour} {name}".
pub fn descriptions(scene: &Scene) -> Vec<Vec<String>> {
    scene
        .objects
        .iter()
        .map(|o| {
            let shapes = shape_words(&o.shape);
            let colours: &[&str] = o.color.map(colour_names).unwrap_or(&[]);
            let mut out: Vec<String> = shapes.iter().map(|s| s.to_string()).collect();
            for c in colours {
                out.push(format!("{c} {}", o.name));
                for generic in ["one", "thing", "object"] {
                    out.push(format!("{c} {generic}"));
                }
                for s in shapes {
                    out.push(format!("{c} {s}"));
                }
            }
            out
        })
        .collect()
}

/// Everyday kinds of things, each with the words people use for any member: an object whose
/// name has a member word as a whole word ("person", "soldering iron") is also referred to by
/// the kind's words ("worker", "tool"). A general table of what things are, not of any
/// scene's objects; several objects can share a word ("appliance"), which grounding then
/// reports as a close call. Grounding counts a kind word only when a noun phrase is close to
/// it (see `grounding::KIND_MIN_SIMILARITY`): the words are many, and near misses
/// ("xylophone" and "smartphone") must not add up to a referent.
const CATEGORIES: &[(&[&str], &[&str])] = &[
    (
        &[
            "person",
            "man",
            "woman",
            "worker",
            "human",
            "operator",
            "pedestrian",
        ],
        &[
            "person",
            "people",
            "human",
            "someone",
            "man",
            "woman",
            "worker",
            "operator",
            "technician",
            "engineer",
            "employee",
            "staff",
            "colleague",
            "pedestrian",
            "guy",
            "lady",
            "gentleman",
            "bystander",
            "visitor",
            "somebody",
            "passerby",
            "coworker",
        ],
    ),
    (
        &["forklift", "truck", "car", "cart", "vehicle", "tractor"],
        &["vehicle", "machine", "truck", "loader", "lift truck"],
    ),
    (
        &[
            "barrel", "drum", "cask", "keg", "bucket", "pail", "bin", "jar", "crate", "toolbox",
        ],
        &["container"],
    ),
    (
        &["barrel", "drum", "cask", "keg"],
        &["barrel", "drum", "cask", "keg"],
    ),
    (
        &["crate", "box"],
        &["box", "case", "crate", "carton", "package", "parcel"],
    ),
    (&["pallet"], &["skid", "platform", "wooden platform"]),
    (
        &["knife", "spoon", "fork"],
        &["cutlery", "silverware", "utensil"],
    ),
    (
        &["kettle", "toaster", "teapot", "microwave", "oven", "fridge"],
        &["appliance", "kitchen appliance"],
    ),
    (
        &[
            "laptop",
            "phone",
            "television",
            "computer",
            "monitor",
            "tablet",
            "multimeter",
        ],
        &["device", "electronics", "gadget"],
    ),
    (&["laptop", "computer"], &["computer", "notebook", "pc"]),
    (
        &["phone"],
        &["cellphone", "mobile", "handset", "smartphone", "iphone"],
    ),
    (
        &["television", "tv", "monitor"],
        &["screen", "tv", "telly", "display", "flat screen"],
    ),
    (
        &["multimeter", "meter"],
        &[
            "meter",
            "tester",
            "measuring device",
            "instrument",
            "voltmeter",
            "ammeter",
        ],
    ),
    (
        &[
            "sofa", "couch", "chair", "table", "bookcase", "shelving", "shelf", "desk", "bench",
        ],
        &["furniture"],
    ),
    (&["sofa", "couch", "chair", "stool"], &["seat"]),
    (&["sofa", "couch"], &["couch", "settee", "loveseat"]),
    (&["chair"], &["armchair", "stool"]),
    (
        &["bookcase", "shelving", "shelf", "rack"],
        &[
            "shelf",
            "shelves",
            "rack",
            "shelf unit",
            "bookshelf",
            "bookshelves",
            "shelving",
        ],
    ),
    (&["cup", "mug", "glass", "bottle"], &["drink", "beverage"]),
    (&["glass"], &["tumbler"]),
    (
        &["plate", "bowl", "dish"],
        &["dish", "crockery", "tableware"],
    ),
    (&["plate"], &["saucer", "platter"]),
    (&["knife"], &["blade", "cleaver"]),
    (&["spoon"], &["ladle", "teaspoon", "tablespoon"]),
    (&["bottle"], &["flask"]),
    (&["glass"], &["goblet"]),
    (&["ball", "toy"], &["toy", "football"]),
    (&["cone"], &["cone", "pylon", "marker"]),
    (
        &["plant", "flower", "tree"],
        &[
            "greenery",
            "houseplant",
            "flower pot",
            "pot plant",
            "potted plant",
            "fern",
        ],
    ),
    (&["lamp", "light"], &["light", "lamp", "lantern"]),
    (
        &[
            "iron",
            "vise",
            "hammer",
            "drill",
            "wrench",
            "screwdriver",
            "toolbox",
            "saw",
        ],
        &["tool"],
    ),
    (&["vise", "clamp"], &["clamp", "vice"]),
    (&["bin", "tray"], &["bin", "tray", "tote"]),
    (&["soldering iron"], &["soldering pen", "solder pen"]),
];

/// The category words of an object named `name` (see [`CATEGORIES`]).
pub fn category_words(name: &str) -> impl Iterator<Item = &'static str> {
    let words = crate::lexicon::padded_words(name);
    let mut out: Vec<&'static str> = CATEGORIES
        .iter()
        .filter(|(members, _)| members.iter().any(|m| crate::lexicon::mentions(&words, m)))
        .flat_map(|(_, kind)| kind.iter().copied())
        .filter(|w| *w != name)
        .collect();
    out.sort_unstable();
    out.dedup();
    out.into_iter()
}

/// Size words and which object they pick: the largest / smallest volume, the tallest /
/// flattest. The rest of the phrase may narrow the candidates by a shape or colour word.
const SIZE_WORDS: &[(&str, Size)] = &[
    ("big", Size::Largest),
    ("bigger", Size::Largest),
    ("biggest", Size::Largest),
    ("large", Size::Largest),
    ("larger", Size::Largest),
    ("largest", Size::Largest),
    ("huge", Size::Largest),
    ("massive", Size::Largest),
    ("enormous", Size::Largest),
    ("giant", Size::Largest),
    ("bulky", Size::Largest),
    ("bulkiest", Size::Largest),
    ("wide", Size::Widest),
    ("wider", Size::Widest),
    ("widest", Size::Widest),
    ("broad", Size::Widest),
    ("broadest", Size::Widest),
    ("thin", Size::Slenderest),
    ("thinner", Size::Slenderest),
    ("thinnest", Size::Slenderest),
    ("slim", Size::Slenderest),
    ("slimmest", Size::Slenderest),
    ("skinny", Size::Slenderest),
    ("skinniest", Size::Slenderest),
    ("slender", Size::Slenderest),
    ("small", Size::Smallest),
    ("smaller", Size::Smallest),
    ("smallest", Size::Smallest),
    ("little", Size::Smallest),
    ("tiny", Size::Smallest),
    ("tall", Size::Tallest),
    ("taller", Size::Tallest),
    ("tallest", Size::Tallest),
    ("high", Size::Tallest),
    ("flat", Size::Flattest),
    ("flattest", Size::Flattest),
    ("short", Size::Flattest),
    ("shortest", Size::Flattest),
    ("low", Size::Flattest),
];

#[derive(Clone, Copy, Debug, PartialEq)]
enum Size {
    Largest,
    Smallest,
    Tallest,
    Flattest,
    /// The longest side across the floor.
    Widest,
    /// The longest side against the shortest: a ladder, a rolling pin, a person.
    Slenderest,
}

/// The object a size phrase ("the tallest one", "the big cylinder") picks, if any.
pub fn size_referent(scene: &Scene, phrase: &str) -> Option<usize> {
    let words = crate::lexicon::words(phrase);
    let size = words
        .iter()
        .find_map(|w| SIZE_WORDS.iter().find(|(s, _)| s == w).map(|(_, k)| *k))?;
    let rest: Vec<&String> = words
        .iter()
        .filter(|w| !SIZE_WORDS.iter().any(|(s, _)| s == w))
        .collect();
    let fits = |o: &SceneObject| rest.iter().all(|w| described_by(o, w));
    let candidates: Vec<usize> = (0..scene.objects.len())
        .filter(|&i| fits(&scene.objects[i]))
        .collect();
    let key = |i: &usize| {
        let (height, volume) = measures(&scene.objects[*i]);
        let [width, depth] = footprint(&scene.objects[*i]);
        match size {
            Size::Largest => volume,
            Size::Smallest => -volume,
            Size::Tallest => height,
            Size::Flattest => -height,
            Size::Widest => width.max(depth),
            Size::Slenderest => {
                width.max(depth).max(height) / width.min(depth).min(height).max(1e-6)
            }
        }
    };
    candidates
        .into_iter()
        .max_by(|a, b| key(a).total_cmp(&key(b)))
}

/// Where an object is among those a phrase's other words fit: the leftmost (−x), rightmost,
/// frontmost (+y), backmost; the nearest to the path or the farthest from it; the first or the
/// last the path passes.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Place {
    Left,
    Right,
    Front,
    Back,
    Nearest,
    Farthest,
    First,
    Last,
}

/// Place words before the noun ("the left plant", "the rightmost one", "the first parcel"),
/// longest first.
const PLACE_BEFORE: &[(&[&str], Place)] = &[
    (&["far", "left"], Place::Left),
    (&["far", "right"], Place::Right),
    (&["left", "hand"], Place::Left),
    (&["right", "hand"], Place::Right),
    (&["left", "most"], Place::Left),
    (&["right", "most"], Place::Right),
    (&["leftmost"], Place::Left),
    (&["left"], Place::Left),
    (&["lefthand"], Place::Left),
    (&["rightmost"], Place::Right),
    (&["right"], Place::Right),
    (&["righthand"], Place::Right),
    (&["frontmost"], Place::Front),
    (&["foremost"], Place::Front),
    (&["front"], Place::Front),
    (&["rearmost"], Place::Back),
    (&["backmost"], Place::Back),
    (&["hindmost"], Place::Back),
    (&["back"], Place::Back),
    (&["rear"], Place::Back),
    (&["nearest"], Place::Nearest),
    (&["closest"], Place::Nearest),
    (&["nearer"], Place::Nearest),
    (&["closer"], Place::Nearest),
    (&["farthest"], Place::Farthest),
    (&["furthest"], Place::Farthest),
    (&["farther"], Place::Farthest),
    (&["further"], Place::Farthest),
    (&["far"], Place::Farthest),
    (&["first"], Place::First),
    (&["last"], Place::Last),
];

/// Place phrases after the noun ("the parcel on the left", "the one at the back", "the box
/// furthest to the right"), longest first: a superlative before a side is that side, not a
/// distance from the path.
const PLACE_AFTER: &[(&[&str], Place)] = &[
    (&["on", "the", "left", "hand", "side"], Place::Left),
    (&["on", "the", "right", "hand", "side"], Place::Right),
    (&["furthest", "to", "the", "left"], Place::Left),
    (&["farthest", "to", "the", "left"], Place::Left),
    (&["furthest", "to", "the", "right"], Place::Right),
    (&["farthest", "to", "the", "right"], Place::Right),
    (&["furthest", "to", "the", "front"], Place::Front),
    (&["furthest", "to", "the", "back"], Place::Back),
    (&["on", "the", "left", "side"], Place::Left),
    (&["on", "the", "right", "side"], Place::Right),
    (&["on", "the", "far", "left"], Place::Left),
    (&["on", "the", "far", "right"], Place::Right),
    (&["nearest", "to", "the", "path"], Place::Nearest),
    (&["closest", "to", "the", "path"], Place::Nearest),
    (&["farthest", "from", "the", "path"], Place::Farthest),
    (&["furthest", "from", "the", "path"], Place::Farthest),
    (&["at", "the", "start"], Place::First),
    (&["at", "the", "beginning"], Place::First),
    (&["at", "the", "end"], Place::Last),
    (&["on", "the", "left"], Place::Left),
    (&["to", "the", "left"], Place::Left),
    (&["at", "the", "left"], Place::Left),
    (&["on", "the", "right"], Place::Right),
    (&["to", "the", "right"], Place::Right),
    (&["at", "the", "right"], Place::Right),
    (&["at", "the", "front"], Place::Front),
    (&["in", "the", "front"], Place::Front),
    (&["at", "the", "back"], Place::Back),
    (&["in", "the", "back"], Place::Back),
    (&["at", "the", "rear"], Place::Back),
    (&["nearest", "the", "path"], Place::Nearest),
    (&["closest", "the", "path"], Place::Nearest),
    (&["furthest", "left"], Place::Left),
    (&["farthest", "left"], Place::Left),
    (&["furthest", "right"], Place::Right),
    (&["farthest", "right"], Place::Right),
    (&["furthest", "back"], Place::Back),
    (&["furthest", "forward"], Place::Front),
    (&["nearest", "to", "the", "start"], Place::First),
    (&["closest", "to", "the", "start"], Place::First),
    (&["nearest", "the", "start"], Place::First),
    (&["closest", "the", "start"], Place::First),
    (&["nearest", "the", "beginning"], Place::First),
    (&["nearest", "to", "the", "end"], Place::Last),
    (&["closest", "to", "the", "end"], Place::Last),
    (&["nearest", "the", "end"], Place::Last),
    (&["closest", "the", "end"], Place::Last),
    (&["furthest", "along"], Place::Last),
    (&["farthest", "along"], Place::Last),
    (&["furthest", "away"], Place::Farthest),
    (&["farthest", "away"], Place::Farthest),
    (&["in", "front"], Place::Front),
    (&["up", "front"], Place::Front),
];

/// Whether `word` can stand for objects without saying which ("the one on the left").
fn is_generic(word: &str) -> bool {
    matches!(word, "one" | "thing" | "object" | "item")
}

/// Whether `word` says something of object `o` without its name: a generic noun, one of its
/// shape words or one of its colour names ("one", "box", "red").
fn described_by(o: &SceneObject, word: &str) -> bool {
    is_generic(word)
        || shape_words(&o.shape)
            .iter()
            .any(|s| s.split(' ').any(|x| x == word))
        || o.color.is_some_and(|c| colour_names(c).contains(&word))
}

/// Whether a noun word fits object `o`: [`described_by`], a word of its name, or a word of its
/// kind ("plant", "tool").
fn fits(o: &SceneObject, word: &str) -> bool {
    described_by(o, word)
        || (!matches!(
            word,
            "to" | "too" | "for" | "of" | "and" | "on" | "in" | "at" | "a"
        ) && crate::lexicon::words(&o.name).iter().any(|w| w == word))
        || category_words(&o.name).any(|k| k == word)
}

/// The object a place phrase of `command` picks ("keep away from the parcel on the left", "the
/// rightmost one", "the nearest plant", "the last object along the path"), if any, and the
/// others its noun fits. The phrase needs a noun that fits at least two objects ("the left"
/// alone is a side, "the front of the path" no object); among them the place word decides.
pub fn place_referent(scene: &Scene, command: &str) -> Option<(usize, Vec<usize>)> {
    let lower = command.to_lowercase();
    lower.split([',', '.', '!', '?', ';']).find_map(|clause| {
        let w = crate::lexicon::words(clause);
        (0..w.len())
            .filter(|&i| matches!(w[i].as_str(), "the" | "that" | "this"))
            .find_map(|i| place_after_determiner(scene, &w[i + 1..]))
    })
}

/// The object a place phrase that starts right after a determiner picks, and its rivals.
fn place_after_determiner(scene: &Scene, w: &[String]) -> Option<(usize, Vec<usize>)> {
    let starts = |at: usize, pattern: &[&str]| {
        w.len() >= at + pattern.len() && pattern.iter().zip(&w[at..]).all(|(p, x)| p == x)
    };
    let before = PLACE_BEFORE.iter().find(|(p, _)| starts(0, p));
    let noun_from = before.map_or(0, |(p, _)| p.len());
    // Up to three noun words that fit some object ("red box", "tomato plant", "one").
    let fits_any = |word: &str| scene.objects.iter().any(|o| fits(o, word));
    let mut noun_to = noun_from;
    while noun_to < w.len() && noun_to < noun_from + 3 && fits_any(&w[noun_to]) {
        noun_to += 1;
    }
    if noun_to == noun_from {
        return None;
    }
    let place = match before {
        Some((_, place)) => *place,
        None => PLACE_AFTER
            .iter()
            .find(|(p, _)| starts(noun_to, p))
            .map(|(_, place)| *place)?,
    };
    let noun = &w[noun_from..noun_to];
    let candidates: Vec<usize> = (0..scene.objects.len())
        .filter(|&i| noun.iter().all(|x| fits(&scene.objects[i], x)))
        .collect();
    if candidates.len() < 2 {
        // One object of that kind needs no place word: its name decides.
        return None;
    }
    let key = place_key(scene, place);
    let picked = *candidates
        .iter()
        .max_by(|a, b| key(**a).total_cmp(&key(**b)))?;
    let rivals = candidates.into_iter().filter(|&i| i != picked).collect();
    Some((picked, rivals))
}

/// How much object `i` is at `place` (the largest is the one meant).
fn place_key(scene: &Scene, place: Place) -> Box<dyn Fn(usize) -> f64 + '_> {
    let at = |i: usize| scene.objects[i].position;
    match place {
        Place::Left => Box::new(move |i| -at(i)[0]),
        Place::Right => Box::new(move |i| at(i)[0]),
        Place::Front => Box::new(move |i| at(i)[1]),
        Place::Back => Box::new(move |i| -at(i)[1]),
        Place::Nearest | Place::Farthest | Place::First | Place::Last => {
            let path = scene.trajectory();
            let k = crate::constraints::Admissible::from_scene(scene);
            // Each object's nearest waypoint and its distance from the object's surface.
            let nearest: Vec<(usize, f64)> = (0..scene.objects.len())
                .map(|i| {
                    path.waypoints
                        .iter()
                        .enumerate()
                        .map(|(j, w)| (j, k.surface_distance(i, w.position)))
                        .min_by(|a, b| a.1.total_cmp(&b.1))
                        .unwrap_or((0, f64::INFINITY))
                })
                .collect();
            match place {
                Place::Nearest => Box::new(move |i| -nearest[i].1),
                Place::Farthest => Box::new(move |i| nearest[i].1),
                Place::First => Box::new(move |i| -(nearest[i].0 as f64)),
                _ => Box::new(move |i| nearest[i].0 as f64),
            }
        }
    }
}

/// How an object stands to the one a phrase measures it from: beside it, or on one side of it.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Relation {
    Beside,
    LeftOf,
    RightOf,
}

/// Words that place a thing against another one ("the thing next to the suitcase", "the one to
/// the right of the cow"), longest first.
const RELATIONS: &[(&[&str], Relation)] = &[
    (&["right", "next", "to"], Relation::Beside),
    (&["next", "to"], Relation::Beside),
    (&["close", "to"], Relation::Beside),
    (&["beside"], Relation::Beside),
    (&["by"], Relation::Beside),
    (&["near"], Relation::Beside),
    (&["to", "the", "left", "of"], Relation::LeftOf),
    (&["on", "the", "left", "of"], Relation::LeftOf),
    (&["left", "of"], Relation::LeftOf),
    (&["to", "the", "right", "of"], Relation::RightOf),
    (&["on", "the", "right", "of"], Relation::RightOf),
    (&["right", "of"], Relation::RightOf),
];

/// Words that may stand between a thing and the words that place it ("whatever is beside the
/// sack", "the one standing next to the television").
const BEFORE_A_RELATION: &[&str] = &["is", "s", "standing", "sitting", "lying", "placed"];

/// Words that point at a thing without a determiner, as a general word ("whatever's beside the
/// sack", spelt "whatevers"); "whoever" points at a person where the scene has one.
const POINTERS: &[&str] = &[
    "whatever",
    "whatevers",
    "whoever",
    "whoevers",
    "something",
    "someone",
    "somebody",
];

/// The object a phrase picks by what it stands beside or to one side of ("the thing next to the
/// suitcase", "whoever is by the mailbox", "the crate next to the van", "the one to the right of
/// the cow"), if any, and the objects it does not pick that the phrase fits or measures from.
/// The noun must fit an object other than the one it is measured from, which its own words must
/// name alone ("the crate" of two crates measures from nothing); among the objects the noun fits
/// the nearest to it is meant (by the gap between their footprints), for a side among those on
/// that side of it (left −x).
pub fn relation_referent(scene: &Scene, command: &str) -> Option<(usize, Vec<usize>)> {
    let lower = command.to_lowercase();
    lower.split([',', '.', '!', '?', ';']).find_map(|clause| {
        let w = crate::lexicon::words(clause);
        (0..w.len()).find_map(|i| {
            if POINTERS.contains(&w[i].as_str()) {
                let person =
                    w[i].starts_with("who") || matches!(w[i].as_str(), "someone" | "somebody");
                let noun: &[&str] = if person && scene.objects.iter().any(|o| fits(o, "person")) {
                    &["person"]
                } else {
                    &["thing"]
                };
                relation_after_noun(scene, noun, &w[i + 1..])
            } else if matches!(w[i].as_str(), "the" | "that" | "this") {
                let fits_any = |word: &str| scene.objects.iter().any(|o| fits(o, word));
                let mut to = i + 1;
                while to < w.len() && to < i + 4 && fits_any(&w[to]) && !starts_a_relation(&w[to..])
                {
                    to += 1;
                }
                let noun: Vec<&str> = w[i + 1..to].iter().map(String::as_str).collect();
                (!noun.is_empty()).then(|| relation_after_noun(scene, &noun, &w[to..]))?
            } else {
                None
            }
        })
    })
}

/// Whether `w` opens with words of a relation ([`RELATIONS`]).
fn starts_a_relation(w: &[String]) -> bool {
    RELATIONS
        .iter()
        .any(|(p, _)| crate::lexicon::starts_with_run(w, p))
}

/// [`relation_referent`] once the noun is read: `rest` holds the words after it.
fn relation_after_noun(
    scene: &Scene,
    noun: &[&str],
    rest: &[String],
) -> Option<(usize, Vec<usize>)> {
    let skip = rest
        .iter()
        .take_while(|x| BEFORE_A_RELATION.contains(&x.as_str()))
        .count();
    let rest = &rest[skip..];
    let (pattern, relation) = RELATIONS
        .iter()
        .find(|(p, _)| crate::lexicon::starts_with_run(rest, p))?;
    let after = &rest[pattern.len()..];
    let anchor_words = match after.first().map(String::as_str) {
        Some("the" | "that" | "this") => &after[1..],
        _ => return None,
    };
    // The anchor: the longest run of up to three words that together fit one object alone.
    let anchor = (1..=anchor_words.len().min(3)).rev().find_map(|n| {
        let words = &anchor_words[..n];
        // "the one" fits everything and names nothing.
        if words.iter().all(|x| is_generic(x)) {
            return None;
        }
        let fitting: Vec<usize> = (0..scene.objects.len())
            .filter(|&k| words.iter().all(|x| fits(&scene.objects[k], x)))
            .collect();
        match fitting.as_slice() {
            [only] => Some(*only),
            _ => None,
        }
    })?;
    let at = |k: usize| scene.objects[k].position;
    let fits_noun = |k: usize| noun.iter().all(|x| fits(&scene.objects[k], x));
    let candidates: Vec<usize> = (0..scene.objects.len())
        .filter(|&k| k != anchor && fits_noun(k))
        .filter(|&k| match relation {
            Relation::Beside => true,
            Relation::LeftOf => at(k)[0] < at(anchor)[0],
            Relation::RightOf => at(k)[0] > at(anchor)[0],
        })
        .collect();
    let gap = |k: usize| footprint_gap(&scene.objects[k], &scene.objects[anchor]);
    let picked = *candidates
        .iter()
        .min_by(|a, b| gap(**a).total_cmp(&gap(**b)))?;
    let rivals = (0..scene.objects.len())
        .filter(|&k| k != picked && (k == anchor || fits_noun(k)))
        .collect();
    Some((picked, rivals))
}

/// The gap across the floor between two objects' footprints (0 where they overlap).
fn footprint_gap(a: &SceneObject, b: &SceneObject) -> f64 {
    let (fa, fb) = (footprint(a), footprint(b));
    let dx = ((a.position[0] - b.position[0]).abs() - (fa[0] + fb[0]) / 2.0).max(0.0);
    let dy = ((a.position[1] - b.position[1]).abs() - (fa[1] + fb[1]) / 2.0).max(0.0);
    dx.hypot(dy)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn colours_are_named_as_people_name_them() {
        assert_eq!(colour_names([0.8, 0.1, 0.1])[0], "red");
        assert_eq!(colour_names([0.6, 0.45, 0.25])[0], "brown");
        assert_eq!(colour_names([0.95, 0.45, 0.1])[0], "orange");
        assert_eq!(colour_names([0.2, 0.4, 0.8])[0], "blue");
        assert_eq!(colour_names([0.2, 0.6, 0.3])[0], "green");
        assert_eq!(colour_names([0.1, 0.1, 0.1])[0], "black");
        assert_eq!(colour_names([0.75, 0.75, 0.8])[0], "grey");
        assert_eq!(colour_names([1.0, 1.0, 1.0])[0], "white");
        assert_eq!(colour_names([0.9, 0.8, 0.1])[0], "yellow");
    }

    #[test]
    fn colour_words_the_palette_lacks_are_named_by_what_they_look_like() {
        assert_eq!(palette_name("navy"), Some("blue"));
        // Tan is named as the palette names a light brown (a tan chair, 0.7 0.5 0.3).
        assert_eq!(
            palette_name("tan"),
            colour_names([0.7, 0.5, 0.3]).first().copied()
        );
        assert_eq!(palette_name("crimson"), Some("red"));
        assert_eq!(palette_name("gold"), Some("yellow"));
        // Palette words and words that name no colour have none.
        assert_eq!(palette_name("red"), None);
        assert_eq!(palette_name("box"), None);
        assert_eq!(palette_name("bad"), None);
        assert!(names_a_colour("navy") && names_a_colour("red") && !names_a_colour("box"));
    }

    #[test]
    fn size_words_pick_by_measure_within_the_named_kind() {
        let scene = Scene::load_default().unwrap().scene;
        let tallest = size_referent(&scene, "tallest one").unwrap();
        assert_eq!(scene.objects[tallest].name, "bottle");
        let flat = size_referent(&scene, "flattest box").unwrap();
        assert_eq!(scene.objects[flat].name, "phone");
        assert_eq!(size_referent(&scene, "red box"), None);
    }

    #[test]
    fn what_a_thing_stands_beside_picks_it() {
        let scene = Scene::load_default().unwrap().scene;
        let name = |i: usize| scene.objects[i].name.as_str();
        let picked = |c: &str| relation_referent(&scene, c).map(|(i, _)| name(i));
        // The cup is nearest the bottle, which is held under it with every other thing.
        let (cup, rivals) =
            relation_referent(&scene, "keep away from the thing next to the bottle").unwrap();
        assert_eq!(name(cup), "cup");
        assert!(rivals.iter().any(|&k| name(k) == "bottle"), "{rivals:?}");
        assert_eq!(picked("whoever's beside the bottle"), Some("cup"));
        assert_eq!(picked("the one to the right of the cup"), Some("bottle"));
        assert_eq!(
            picked("mind the thing on the left of the glass"),
            Some("laptop")
        );
        assert_eq!(picked("the laptop beside the glass"), Some("laptop"));
        // What it is measured from must be one object, and the noun must fit another.
        assert_eq!(picked("the thing next to the box"), None);
        assert_eq!(picked("the crate next to the cup"), None);
        assert_eq!(picked("slow down by the cup"), None);
    }

    #[test]
    fn place_words_pick_among_the_objects_their_noun_fits() {
        let scene = Scene::load_default().unwrap().scene;
        let name = |c: &str| place_referent(&scene, c).map(|(i, _)| scene.objects[i].name.clone());
        assert_eq!(
            name("keep away from the box on the left").as_deref(),
            Some("laptop")
        );
        assert_eq!(name("the right box").as_deref(), Some("phone"));
        assert_eq!(
            name("avoid the rightmost cylinder").as_deref(),
            Some("bottle")
        );
        assert_eq!(name("the one in front").as_deref(), Some("phone"));
        assert_eq!(name("the nearest object").as_deref(), Some("cup"));
        assert_eq!(
            name("the first one along the path").as_deref(),
            Some("laptop")
        );
        assert_eq!(name("the last object").as_deref(), Some("bottle"));
        assert_eq!(
            name("the cylinder furthest to the right").as_deref(),
            Some("bottle")
        );
        // The others the noun fits are its rivals.
        let (_, rivals) = place_referent(&scene, "the box on the left").unwrap();
        assert_eq!(rivals.len(), 1);
        // A side without an object noun, one object of the kind, or no place word: nothing.
        for c in [
            "move to the left",
            "keep to the front",
            "the left side of the path",
            "the front of the path",
            "move the path to the right",
            "the laptop on the left",
            "the box",
        ] {
            assert_eq!(name(c), None, "{c}");
        }
    }

    #[test]
    fn objects_are_also_described_by_what_kind_of_thing_they_are() {
        let words = |name: &str| category_words(name).collect::<Vec<_>>();
        assert!(words("person").contains(&"worker"));
        assert!(
            !words("person").contains(&"person"),
            "the name itself is not repeated"
        );
        assert!(words("soldering iron").contains(&"tool"));
        assert!(words("shelving rack").contains(&"furniture"));
        assert!(words("traffic cone").contains(&"pylon"));
        assert!(words("crate").contains(&"carton"));
        assert!(words("plate").contains(&"saucer"));
        // Whole words only: an "ironing board" is no tool, a "carton" no car.
        assert!(!words("ironing board").contains(&"tool"));
        assert!(words("carton").is_empty());
        assert!(words("zebra").is_empty());
    }
}
