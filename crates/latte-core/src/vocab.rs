//! The command vocabulary of the reference generator (paper §III-D), with every label's force
//! field bound by name: sign, target object and intensity are separate fields, so global speed
//! commands with an intensity word and "increase the speed" behave as they read.

use serde::{Deserialize, Serialize};

#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize, PartialOrd, Ord)]
#[serde(rename_all = "lowercase")]
pub enum ChangeType {
    Dist,
    Speed,
    Cartesian,
}

impl ChangeType {
    pub const ALL: [ChangeType; 3] = [ChangeType::Dist, ChangeType::Speed, ChangeType::Cartesian];

    pub fn name(self) -> &'static str {
        match self {
            ChangeType::Dist => "dist",
            ChangeType::Speed => "speed",
            ChangeType::Cartesian => "cartesian",
        }
    }
}

/// The hand-made vector field a command stands for. `sign` is +1 (further / faster) or −1
/// (closer / slower); `weight` is the intensity (0.7, 1.0 or 1.5).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub enum Field {
    /// Push away from (sign +1) or pull towards (sign −1) an object.
    Repel {
        object: usize,
        sign: f64,
        weight: f64,
    },
    /// Change speed near an object (`Some`) or everywhere (`None`).
    Speed {
        object: Option<usize>,
        sign: f64,
        weight: f64,
    },
    /// Shift every waypoint along a unit direction of the model frame.
    Cartesian { direction: [f64; 3] },
}

impl Field {
    pub fn change_type(&self) -> ChangeType {
        match self {
            Field::Repel { .. } => ChangeType::Dist,
            Field::Speed { .. } => ChangeType::Speed,
            Field::Cartesian { .. } => ChangeType::Cartesian,
        }
    }

    pub fn object(&self) -> Option<usize> {
        match *self {
            Field::Repel { object, .. } => Some(object),
            Field::Speed { object, .. } => object,
            Field::Cartesian { .. } => None,
        }
    }
}

/// A command text and the field it means.
#[derive(Clone, Debug, PartialEq)]
pub struct Label {
    pub text: String,
    pub field: Field,
}

/// Intensity words and their strength.
pub const INTENSITIES: [(&str, f64); 6] = [
    ("a bit ", 0.7),
    ("a little ", 0.7),
    ("much ", 1.5),
    ("a lot ", 1.5),
    ("very ", 1.5),
    ("", 1.0),
];

pub const DIST_VERBS: [&str; 4] = ["stay ", "pass ", "walk ", "drive "];
pub const SPEED_VERBS: [&str; 3] = ["walk ", "drive ", "go "];
const PASSING: [&str; 2] = ["when passing ", "while passing "];
const PASSING_OPTIONAL: [&str; 3] = ["when passing ", "while passing ", ""];
const NEAR_FORMS: [&str; 4] = ["close to the ", "next to the ", "near the ", "nearby the "];
const AROUND_FORMS: [&str; 2] = ["in the surrounding of the ", "in the proximity of the "];
const CARTESIAN_PREFIXES: [&str; 3] = ["stay on the ", "go to the ", ""];

/// Directions of the cartesian vocabulary in the model frame (x right, y front, z up).
pub const CARTESIAN_WORDS: [(&str, [f64; 3]); 8] = [
    ("left", [-1.0, 0.0, 0.0]),
    ("right", [1.0, 0.0, 0.0]),
    ("front", [0.0, 1.0, 0.0]),
    ("back", [0.0, -1.0, 0.0]),
    ("top", [0.0, 0.0, 1.0]),
    ("upper part", [0.0, 0.0, 1.0]),
    ("bottom part", [0.0, 0.0, -1.0]),
    ("bottom", [0.0, 0.0, -1.0]),
];

/// The 50 distance labels for one object.
pub fn dist_labels(object: usize, name: &str) -> Vec<Label> {
    let mut out = Vec::with_capacity(50);
    for verb in DIST_VERBS {
        for (intensity, weight) in INTENSITIES {
            for (phrase, sign) in [("closer to the ", -1.0), ("further away from the ", 1.0)] {
                out.push(Label {
                    text: format!("{verb}{intensity}{phrase}{name}"),
                    field: Field::Repel {
                        object,
                        sign,
                        weight,
                    },
                });
            }
        }
    }
    for (phrase, sign) in [
        ("keep a smaller distance from the ", -1.0),
        ("keep a bigger distance from the ", 1.0),
    ] {
        out.push(Label {
            text: format!("{phrase}{name}"),
            field: Field::Repel {
                object,
                sign,
                weight: 1.0,
            },
        });
    }
    out
}

/// The spatial dependencies of speed commands: 14 per object, and the global one (`None`).
pub fn speed_dependencies(object: usize, name: &str) -> Vec<(Option<usize>, String)> {
    let mut out = Vec::with_capacity(14);
    for p in PASSING {
        for form in NEAR_FORMS {
            out.push((Some(object), format!("{p}{form}{name}")));
        }
    }
    for p in PASSING_OPTIONAL {
        for form in AROUND_FORMS {
            out.push((Some(object), format!("{p}{form}{name}")));
        }
    }
    out
}

/// The 38 speed labels for one spatial dependency (`""` and `None` for a global change).
pub fn speed_labels(object: Option<usize>, dependency: &str) -> Vec<Label> {
    let mut out = Vec::with_capacity(38);
    let join = |head: String| -> String {
        if dependency.is_empty() {
            head.trim_end().to_string()
        } else {
            format!("{head}{dependency}")
        }
    };
    for verb in SPEED_VERBS {
        for (intensity, weight) in INTENSITIES {
            for (word, sign) in [("faster ", 1.0), ("slower ", -1.0)] {
                out.push(Label {
                    text: join(format!("{verb}{intensity}{word}")),
                    field: Field::Speed {
                        object,
                        sign,
                        weight,
                    },
                });
            }
        }
    }
    for (phrase, sign) in [("increase the speed ", 1.0), ("reduce the speed ", -1.0)] {
        out.push(Label {
            text: join(phrase.to_string()),
            field: Field::Speed {
                object,
                sign,
                weight: 1.0,
            },
        });
    }
    out
}

/// The 26 cartesian labels.
pub fn cartesian_labels() -> Vec<Label> {
    let mut out = Vec::with_capacity(26);
    for prefix in CARTESIAN_PREFIXES {
        for (word, direction) in CARTESIAN_WORDS {
            out.push(Label {
                text: format!("{prefix}{word}"),
                field: Field::Cartesian { direction },
            });
        }
    }
    for text in ["go down", "stay down"] {
        out.push(Label {
            text: text.into(),
            field: Field::Cartesian {
                direction: [0.0, 0.0, -1.0],
            },
        });
    }
    out
}

/// Every label of one change type for a scene's objects, in the reference's enumeration.
pub fn all_labels(change_type: ChangeType, names: &[String]) -> Vec<Label> {
    match change_type {
        ChangeType::Dist => names
            .iter()
            .enumerate()
            .flat_map(|(i, n)| dist_labels(i, n))
            .collect(),
        ChangeType::Speed => {
            let mut deps: Vec<(Option<usize>, String)> = names
                .iter()
                .enumerate()
                .flat_map(|(i, n)| speed_dependencies(i, n))
                .collect();
            deps.push((None, String::new()));
            deps.iter().flat_map(|(o, d)| speed_labels(*o, d)).collect()
        }
        ChangeType::Cartesian => cartesian_labels(),
    }
}

/// How many labels `all_labels` enumerates, without building them.
pub fn label_count(change_type: ChangeType, objects: usize) -> usize {
    match change_type {
        ChangeType::Dist => 50 * objects,
        ChangeType::Speed => 38 * (14 * objects + 1),
        ChangeType::Cartesian => 26,
    }
}

/// `all_labels(change_type, names)[index]`, building only the labels of one object.
pub fn label_at(change_type: ChangeType, names: &[String], index: usize) -> Label {
    match change_type {
        ChangeType::Dist => dist_labels(index / 50, &names[index / 50]).swap_remove(index % 50),
        ChangeType::Speed => {
            let dep = index / 38;
            let (object, text) = if dep < 14 * names.len() {
                let o = dep / 14;
                speed_dependencies(o, &names[o]).swap_remove(dep % 14)
            } else {
                (None, String::new())
            };
            speed_labels(object, &text).swap_remove(index % 38)
        }
        ChangeType::Cartesian => cartesian_labels().swap_remove(index),
    }
}

/// The object a command names, found the way a reader would: the longest object name that
/// appears in the text as whole words. Used to score grounding on any dataset file.
pub fn referred_object(text: &str, names: &[String]) -> Option<usize> {
    let padded = crate::lexicon::padded_words(text);
    names
        .iter()
        .enumerate()
        .filter(|(_, n)| crate::lexicon::mentions(&padded, n))
        .max_by_key(|(_, n)| n.len())
        .map(|(i, _)| i)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn label_counts_match_the_reference_enumeration() {
        let names: Vec<String> = vec!["cup".into(), "laptop".into()];
        assert_eq!(all_labels(ChangeType::Dist, &names).len(), 100);
        assert_eq!(all_labels(ChangeType::Speed, &names).len(), 1102);
        assert_eq!(all_labels(ChangeType::Cartesian, &names).len(), 26);
    }

    #[test]
    fn label_at_matches_the_enumeration() {
        let names: Vec<String> = vec!["cup".into(), "laptop".into(), "pencil case".into()];
        for ct in ChangeType::ALL {
            let all = all_labels(ct, &names);
            assert_eq!(all.len(), label_count(ct, names.len()));
            for (i, l) in all.iter().enumerate() {
                assert_eq!(&label_at(ct, &names, i), l);
            }
        }
    }

    #[test]
    fn global_speed_labels_are_bound_by_name() {
        let labels = speed_labels(None, "");
        let faster = labels.iter().find(|l| l.text == "go a lot faster").unwrap();
        assert_eq!(
            faster.field,
            Field::Speed {
                object: None,
                sign: 1.0,
                weight: 1.5
            }
        );
        let inc = labels
            .iter()
            .find(|l| l.text == "increase the speed")
            .unwrap();
        assert_eq!(
            inc.field,
            Field::Speed {
                object: None,
                sign: 1.0,
                weight: 1.0
            }
        );
    }

    #[test]
    fn referred_object_uses_whole_words() {
        let names: Vec<String> = vec!["hen".into(), "pen".into(), "pencil case".into()];
        assert_eq!(
            referred_object("go slower when passing near the pen", &names),
            Some(1)
        );
        assert_eq!(referred_object("go faster when passing", &names), None);
        assert_eq!(
            referred_object("stay closer to the pencil case", &names),
            Some(2)
        );
        assert_eq!(referred_object("avoid the pen's cap", &names), Some(1));
    }
}
