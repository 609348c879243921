//! Everyday names one side of the Atlantic uses for a thing the other names differently ("the
//! lorry" for a delivery truck, "the cool box" for an ice chest, "the trash can" for a dustbin),
//! from `assets/names/everyday-names.tsv` (generated from breame's lists of British-only and
//! American-only terms, see `everyday-names.py`). Neither the sentence encoder nor WordNet
//! knows many of them; grounding reads a phrase also as each of its other names.

use std::collections::HashMap;
use std::sync::OnceLock;

use super::thesaurus::Thesaurus;

const TABLE: &str = include_str!("../../../../assets/names/everyday-names.tsv");

/// Each word's other names, both ways: "lorry" → "truck" and "truck" → "lorry".
fn other_names() -> &'static HashMap<String, Vec<String>> {
    static NAMES: OnceLock<HashMap<String, Vec<String>>> = OnceLock::new();
    NAMES.get_or_init(|| {
        let mut names: HashMap<String, Vec<String>> = HashMap::new();
        let pairs = TABLE
            .lines()
            .filter(|l| !l.starts_with('#'))
            .filter_map(|l| l.split_once('\t'));
        for (word, other) in pairs {
            for (from, to) in [(word, other), (other, word)] {
                let list = names.entry(from.to_string()).or_default();
                if !list.iter().any(|n| n == to) {
                    list.push(to.to_string());
                }
            }
        }
        names
    })
}

/// Each of the noun `phrases` of a command (see `grounding::reference_phrases`) said with its
/// noun's other names, colour words kept ("red pillar box" → "red mailbox"), a plural noun by
/// its singular where WordNet (`thesaurus`) has one ("cool boxes" → "cooler"); none for a
/// phrase the table lacks.
pub fn said_otherwise(phrases: &[String], thesaurus: Option<&Thesaurus>) -> Vec<String> {
    let mut out: Vec<String> = Vec::new();
    for phrase in phrases {
        let (colours, noun) = super::describe::colours_and_noun(phrase);
        let singular = || {
            let (start, last) = noun.rsplit_once(' ').unwrap_or(("", noun.as_str()));
            thesaurus
                .map(|t| t.singulars(last))
                .unwrap_or_default()
                .into_iter()
                .map(|one| format!("{start} {one}").trim_start().to_string())
                .find(|said| other_names().contains_key(said))
        };
        let known = match other_names().contains_key(&noun) {
            true => Some(noun.clone()),
            false => singular(),
        };
        for other in known.iter().flat_map(|n| &other_names()[n]) {
            let said = colours
                .iter()
                .map(String::as_str)
                .chain([other.as_str()])
                .collect::<Vec<_>>()
                .join(" ");
            if !phrases.contains(&said) && !out.contains(&said) {
                out.push(said);
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_phrase_is_also_said_with_its_other_names() {
        assert!(said_otherwise(&["cool box".into()], None).contains(&"cooler".to_string()));
        // Both ways, colour kept.
        let said = said_otherwise(&["red truck".into()], None);
        assert!(said.contains(&"red lorry".to_string()), "{said:?}");
        // A word the table lacks has no other name.
        assert!(said_otherwise(&["kettle".into()], None).is_empty());
    }

    #[test]
    fn the_table_is_well_formed() {
        for line in TABLE.lines().filter(|l| !l.starts_with('#')) {
            let (word, other) = line.split_once('\t').expect("word TAB other name");
            assert!(
                !word.is_empty() && !other.is_empty() && word != other,
                "{line:?}"
            );
        }
    }
}
