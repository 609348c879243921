//! What a dictionary of English knows about the nouns of a reference, from WordNet: that a
//! "glasshouse" is a greenhouse (one synset), that "the seat" may be a chair (a kind of seat),
//! that "the scope" may be a microscope (telescopes and microscopes are both magnifiers), and
//! that "the bees" belong to a beehive (its gloss: "a structure that provides a place for
//! colonies of bees"). Grounding uses it for objects whose names no table in latte lists.
//!
//! The database is the one the operating system ships (Debian's `wordnet-base`); without it
//! grounding works from names and embeddings alone. Only the noun files are read, by a small
//! reader here: the `wordnet` crate (0.1.2) loops forever on some lookups ("customer") and
//! `wordnet-db` (0.1.3) parses every part of speech at start-up (1.1 s on a laptop core); the
//! noun index loads in a few tens of milliseconds and synsets are parsed when asked for.

use std::collections::{HashMap, HashSet};
use std::path::{Path, PathBuf};
use std::sync::{Arc, Mutex, OnceLock};

use anyhow::{Context, Result, bail};

/// Where WordNet is looked for, after `$LATTE_WORDNET`.
pub const SEARCH_DIRS: &[&str] = &[
    "/usr/share/wordnet",
    "/usr/local/share/wordnet",
    "/opt/homebrew/share/wordnet",
];

/// Two concepts count as the same kind of thing from this Wu–Palmer similarity up: siblings
/// under a close parent ("trash can" and "recycling bin" are both bins), or one a near kind of
/// the other ("seat" and "chair"). Below it the common ancestor is too general ("device",
/// "artifact") to say the phrase means this object.
pub const RELATED_MIN: f32 = 0.8;
/// The score of an object whose concept the phrase names exactly (a synonym): above any
/// relative, under a name said word for word (1.0).
pub const SYNONYM_SCORE: f32 = 0.95;
/// The score of an object whose definition uses the phrase's noun ("the bees" → beehive), or
/// the other way round: an association, under a fair embedding match (a bench is "a long seat
/// for more than one person", and no person).
pub const GLOSS_SCORE: f32 = 0.55;
/// A common ancestor from this depth down is a specific kind of thing ("person", "container",
/// "device"), not a category as broad as "artifact" (5) or "whole" (4): grounding may then pick
/// the one object clearly nearest a phrase ("the kid" → the shopper) without other evidence.
pub const SPECIFIC_DEPTH: u32 = 7;
/// Senses of a word that are considered, most frequent first (WordNet's order): rarer senses
/// ("bee": a social gathering) would relate any phrase to anything.
const MAX_SENSES: usize = 4;

/// How a phrase's concept and an object's concept relate.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Relation {
    /// Wu–Palmer similarity of the closest pair of senses (1: the same synset).
    pub similarity: f32,
    /// Depth of their deepest common ancestor ("person" is 7, "artifact" 5).
    pub common_depth: u32,
    /// The similarity and common depth through the phrase's commonest sense alone ("kid": a
    /// child; "con": an argument against, so none), when that sense is a physical thing.
    pub commonest: Option<(f32, u32)>,
    /// The closest pair of senses is one concept or one a kind of the other ("seat" and
    /// "chair"), not relatives under a common ancestor only ("cash register" and "crate", both
    /// boxes).
    pub lineage: bool,
    /// One's definition uses the other's noun ("beehive: … a place for colonies of bees").
    pub in_definition: bool,
    /// A sense of the phrase is a kind the object is, specific enough to name it ("the
    /// appliance" for a freezer: a freezer is a home appliance, an appliance).
    pub names_its_kind: bool,
}

impl Relation {
    /// The score this is as evidence on its own: [`SYNONYM_SCORE`] for one concept, the
    /// similarity scaled by it from [`RELATED_MIN`] up, at least [`GLOSS_SCORE`] for a
    /// definition; `None` for anything weaker.
    pub fn score(&self) -> Option<f32> {
        let (by_ancestor, rest) = self.scores();
        by_ancestor.into_iter().chain(rest).reduce(f32::max)
    }

    /// The part of [`Relation::score`] that rests on a common ancestor only (relatives that are
    /// neither one concept nor one a kind of the other), and the rest: (by ancestor, by
    /// lineage or definition).
    pub fn scores(&self) -> (Option<f32>, Option<f32>) {
        let kind = (self.similarity >= RELATED_MIN).then_some(SYNONYM_SCORE * self.similarity);
        let gloss = self.in_definition.then_some(GLOSS_SCORE);
        if self.lineage {
            (None, kind.into_iter().chain(gloss).reduce(f32::max))
        } else {
            (kind, gloss)
        }
    }
}

/// One noun synset, as parsed from `data.noun`.
struct Node {
    hypernyms: Vec<u32>,
    /// Nodes from the root "entity" (1) down to this one, along the longest path.
    depth: u32,
    lemmas: Vec<String>,
    gloss_words: HashSet<String>,
    physical: bool,
    /// Filed under people (`noun.person`): a worker, a copycat, "a nice guy".
    person: bool,
}

/// WordNet's lexicographer files of acts, events and times (`noun.act`, `noun.event`,
/// `noun.time`): what a word of heed may point at that is no thing in the scene.
const NOT_THING_FILES: &[u8] = &[4, 11, 28];

/// WordNet's lexicographer file of people (`noun.person`).
const PEOPLE_FILE: u8 = 18;

/// WordNet's files for one part of speech: the index (lemma → synset offsets, commonest sense
/// first) in memory, the data file as bytes, parsed synset by synset (a synset's offset is its
/// byte offset in `data.noun`, `data.adj`, `data.verb`).
struct WordFiles {
    index: HashMap<String, Vec<u32>>,
    data: Vec<u8>,
}

impl WordFiles {
    /// Opens WordNet's files for one part of speech: `noun`, `adj` or `verb`.
    fn open(dir: &Path, part: &str) -> Result<Self> {
        let index_path = dir.join(format!("index.{part}"));
        let index_text = std::fs::read_to_string(&index_path)
            .with_context(|| format!("cannot read {}", index_path.display()))?;
        let data_path = dir.join(format!("data.{part}"));
        let data = std::fs::read(&data_path)
            .with_context(|| format!("cannot read {}", data_path.display()))?;
        let mut index = HashMap::new();
        // Lines: lemma pos synset_cnt p_cnt [ptr_symbol]* sense_cnt tagsense_cnt [offset]*; the
        // licence header's lines start with spaces.
        for line in index_text.lines().filter(|l| !l.starts_with(' ')) {
            let fields: Vec<&str> = line.split_ascii_whitespace().collect();
            let Some(count) = fields.get(2).and_then(|c| c.parse::<usize>().ok()) else {
                continue;
            };
            let offsets: Vec<u32> = fields
                .iter()
                .rev()
                .take(count)
                .rev()
                .filter_map(|o| o.parse().ok())
                .collect();
            if offsets.len() == count {
                index.insert(fields[0].replace('_', " "), offsets);
            }
        }
        if index.is_empty() {
            bail!(
                "{} lists no words: not a WordNet index",
                index_path.display()
            );
        }
        Ok(Self { index, data })
    }

    /// The lemmas of the synset at `offset` and of the synsets its similar-to pointers (`&`,
    /// adjectives) lead to.
    fn lemmas_and_similar(&self, offset: u32) -> Vec<String> {
        let Some((mut lemmas, _, _, _)) = self.synset(offset) else {
            return Vec::new();
        };
        let similar = self
            .line(offset)
            .and_then(|(f, _)| Self::pointers(&f, |p| p[0] == "&"))
            .map_or(Vec::new(), |(_, targets)| targets);
        for similar in similar {
            if let Some((more, _, _, _)) = self.synset(similar) {
                lemmas.extend(more);
            }
        }
        lemmas
    }

    /// The number of the lexicographer file of the synset at `offset` (its semantic class).
    fn lexicographer_file(&self, offset: u32) -> Option<u8> {
        self.line(offset)?.0.get(1)?.parse().ok()
    }

    /// The fields of the synset line at `offset` (up to the gloss) and its gloss; `None` when
    /// the line there is not that synset's.
    fn line(&self, offset: u32) -> Option<(Vec<&str>, &str)> {
        let rest = self.data.get(offset as usize..)?;
        let line = &rest[..rest.iter().position(|&b| b == b'\n').unwrap_or(rest.len())];
        let line = std::str::from_utf8(line).ok()?;
        let (fields, gloss) = line.split_once(" | ").unwrap_or((line, ""));
        let f: Vec<&str> = fields.split_ascii_whitespace().collect();
        (f.first()?.parse::<u32>().ok()? == offset).then_some((f, gloss))
    }

    /// The synset's lemma count and the targets of its pointers that `keep` accepts (each
    /// pointer as `[symbol, offset, pos, source/target]`).
    fn pointers(f: &[&str], keep: impl Fn(&[&str]) -> bool) -> Option<(usize, Vec<u32>)> {
        let words = usize::from_str_radix(f.get(3)?, 16).ok()?;
        let at = 4 + 2 * words;
        let count: usize = f.get(at)?.parse().ok()?;
        let targets = (0..count)
            .filter_map(|i| {
                let p = f.get(at + 1 + 4 * i..at + 5 + 4 * i)?;
                keep(p).then(|| p[1].parse().ok())?
            })
            .collect();
        Some((words, targets))
    }

    /// The synset at `offset`: its lemmas, noun hypernyms (`@`, `@i`), gloss and lexicographer
    /// file (18: people); `None` when the line is not a synset.
    fn synset(&self, offset: u32) -> Option<(Vec<String>, Vec<u32>, &str, u8)> {
        let (f, gloss) = self.line(offset)?;
        let lexicographer_file = f.get(1)?.parse().ok()?;
        let (words, hypernyms) = Self::pointers(&f, |p| matches!(p[0], "@" | "@i") && p[2] == "n")?;
        let lemmas = (0..words)
            .map(|i| f.get(4 + 2 * i).map(|w| clean_lemma(w)))
            .collect::<Option<Vec<_>>>()?;
        Some((lemmas, hypernyms, gloss.trim(), lexicographer_file))
    }
}

/// A part of speech's irregular forms ("mice" → "mouse", "shrank" → "shrink") from
/// `{part}.exc`, underscores as spaces; empty when the file is missing.
fn exceptions(dir: &Path, part: &str) -> HashMap<String, String> {
    std::fs::read_to_string(dir.join(format!("{part}.exc")))
        .unwrap_or_default()
        .lines()
        .filter_map(|l| {
            let mut w = l.split_whitespace();
            Some((w.next()?.replace('_', " "), w.next()?.replace('_', " ")))
        })
        .collect()
}

/// Verb and adjective endings (morphy's), read on stems of three letters or more.
const PREDICATE_RULES: &[(&str, &str)] = &[
    ("ing", ""),
    ("ing", "e"),
    ("ed", ""),
    ("ed", "e"),
    ("d", ""),
    ("s", ""),
];

/// `word` itself, its irregular base form, and the bases of suffix `rules` (suffix, ending)
/// that leave a stem of at least `min_stem` letters, in that order.
fn base_forms(
    word: &str,
    exceptions: &HashMap<String, String>,
    rules: &[(&str, &str)],
    min_stem: usize,
) -> Vec<String> {
    let mut out = vec![word.to_string()];
    out.extend(exceptions.get(word).cloned());
    for (suffix, ending) in rules {
        if let Some(stem) = word.strip_suffix(suffix).filter(|s| s.len() >= min_stem) {
            out.push(format!("{stem}{ending}"));
        }
    }
    out
}

/// A data-file lemma as said: underscores are spaces, adjective markers ("(a)") dropped.
fn clean_lemma(word: &str) -> String {
    let word = word.split('(').next().unwrap_or(word);
    word.replace('_', " ").to_lowercase()
}

/// A word's physical noun senses, commonest first.
#[derive(Default)]
struct Senses {
    ids: Vec<u32>,
    /// The word's commonest noun sense of all is the first of `ids`.
    commonest_is_physical: bool,
}

#[derive(Default)]
struct Graph {
    nodes: HashMap<u32, Node>,
    /// A word's physical-object noun senses (synset offsets), as looked up.
    words: HashMap<String, Arc<Senses>>,
}

/// One sense of a predicate in WordNet (see [`Thesaurus::predicate_senses`]).
#[derive(Clone, Debug, Default)]
pub struct PredicateSense {
    /// The number of the sense's lexicographer file, its semantic class (0 to 2 adjectives and
    /// adverbs; 30 `verb.change`, 38 `verb.motion`, …).
    pub file: u8,
    /// The sense's other words, with the adjectives WordNet calls similar.
    pub words: Vec<String>,
}

pub struct Thesaurus {
    /// The directory the files were read from.
    dir: PathBuf,
    nouns: WordFiles,
    /// Irregular plurals ("mice" → "mouse"), from `noun.exc`.
    exceptions: HashMap<String, String>,
    graph: Mutex<Graph>,
    /// Adjectives and verbs, read when first asked for (see [`Thesaurus::predicate_words`]).
    predicates: OnceLock<Vec<(WordFiles, HashMap<String, String>)>>,
}

impl Thesaurus {
    /// Opens the WordNet database in `dir` (the directory of `index.noun` and `data.noun`).
    pub fn open(dir: &Path) -> Result<Self> {
        let nouns = WordFiles::open(dir, "noun")?;
        let exceptions = exceptions(dir, "noun");
        Ok(Self {
            dir: dir.to_path_buf(),
            nouns,
            exceptions,
            graph: Mutex::new(Graph::default()),
            predicates: OnceLock::new(),
        })
    }

    /// The adjective and verb files with their irregular forms, opened once.
    fn predicate_files(&self) -> &[(WordFiles, HashMap<String, String>)] {
        self.predicates.get_or_init(|| {
            ["adj", "verb"]
                .iter()
                .filter_map(|part| {
                    let files = WordFiles::open(&self.dir, part).ok()?;
                    Some((files, exceptions(&self.dir, part)))
                })
                .collect()
        })
    }

    /// The words of a predicate's commonest sense, with the adjectives WordNet calls similar
    /// ("averse": disinclined, loath, reluctant, …), from its base forms ("resisting" is also
    /// "resist", "shrank" "shrink"): as a verb when `verb_first` and WordNet has the verb ("stop
    /// trying to": try, not the adjective "trying", hard to endure), else as an adjective;
    /// empty when the word is not in WordNet or the adjective and verb files are missing.
    pub fn predicate_words(&self, word: &str, verb_first: bool) -> Vec<String> {
        self.predicate_senses(word, verb_first, 1)
            .into_iter()
            .next()
            .map(|sense| sense.words)
            .unwrap_or_default()
    }

    /// As [`Thesaurus::predicate_words`], for each of the word's `senses` commonest senses,
    /// commonest first (a sense with no other word has empty `words`).
    pub fn predicate_senses(
        &self,
        word: &str,
        verb_first: bool,
        senses: usize,
    ) -> Vec<PredicateSense> {
        let parts = self.predicate_files();
        let order: Vec<&(WordFiles, HashMap<String, String>)> = if verb_first {
            parts.iter().rev().collect()
        } else {
            parts.iter().collect()
        };
        for (files, exceptions) in order {
            let forms = base_forms(word, exceptions, PREDICATE_RULES, 3);
            if let Some(offsets) = forms.iter().find_map(|f| files.index.get(f)) {
                return offsets
                    .iter()
                    .take(senses)
                    .map(|&offset| {
                        let others = |lemmas: Vec<String>| {
                            let mut out: Vec<String> = Vec::new();
                            for lemma in lemmas {
                                if lemma != word && !out.contains(&lemma) {
                                    out.push(lemma);
                                }
                            }
                            out
                        };
                        PredicateSense {
                            file: files.lexicographer_file(offset).unwrap_or(u8::MAX),
                            words: others(files.lemmas_and_similar(offset)),
                        }
                    })
                    .collect();
            }
        }
        Vec::new()
    }

    /// The base forms of `word` that WordNet has as a verb or an adjective, irregular ones
    /// included ("risen": rise; "shrank": shrink), without `word` itself.
    pub fn predicate_bases(&self, word: &str) -> Vec<String> {
        let mut out: Vec<String> = Vec::new();
        for (files, exceptions) in self.predicate_files() {
            for form in base_forms(word, exceptions, PREDICATE_RULES, 3) {
                if form != word && files.index.contains_key(&form) && !out.contains(&form) {
                    out.push(form);
                }
            }
        }
        out
    }

    /// The directory the dictionary was read from.
    pub fn dir(&self) -> &Path {
        &self.dir
    }

    /// The directory WordNet is read from: `$LATTE_WORDNET`, else the first of [`SEARCH_DIRS`]
    /// that holds it.
    pub fn locate() -> Option<PathBuf> {
        if let Some(dir) = std::env::var_os("LATTE_WORDNET").filter(|d| !d.is_empty()) {
            return Some(PathBuf::from(dir));
        }
        SEARCH_DIRS
            .iter()
            .map(PathBuf::from)
            .find(|d| d.join("index.noun").is_file())
    }

    /// The process's thesaurus, opened once; `None` when WordNet is not installed (or
    /// `$LATTE_WORDNET` is `off`).
    pub fn shared() -> Option<Arc<Thesaurus>> {
        static SHARED: OnceLock<Option<Arc<Thesaurus>>> = OnceLock::new();
        SHARED
            .get_or_init(|| {
                let dir = Self::locate()?;
                if dir.as_os_str() == "off" {
                    return None;
                }
                match Self::open(&dir) {
                    Ok(t) => Some(Arc::new(t)),
                    Err(e) => {
                        eprintln!(
                            "latte: grounding without WordNet: {e:#} ($LATTE_WORDNET must \
                             name a WordNet dictionary directory; on Debian: apt install \
                             wordnet-base)"
                        );
                        None
                    }
                }
            })
            .clone()
    }

    /// The singulars WordNet has as nouns of a plural `word` ("boxes" → "box", "mice" →
    /// "mouse"); none for a word that is no plural of a noun.
    pub fn singulars(&self, word: &str) -> Vec<String> {
        self.base_forms(word)
            .into_iter()
            .filter(|form| form != word && self.nouns.index.contains_key(form))
            .collect()
    }

    /// Whether WordNet has `text` whole as a noun ("cooler", "cash register"; not "cool box",
    /// which `relation` reads by its head noun).
    pub fn has_noun(&self, text: &str) -> bool {
        self.noun_offsets(text).is_some()
    }

    /// Whether the noun phrase `phrase` names a thing one could pass ("the heifer", "the coffee
    /// maker", "the dough roller"): read whole if WordNet has it, else by its head noun, it has
    /// a physical sense and no sense that is an act, an event or a time ("the kneading", "the
    /// check-up", "the reading hour" name none).
    pub fn names_a_thing(&self, phrase: &str) -> bool {
        self.senses_name_a_thing(phrase, usize::MAX)
    }

    /// As [`Thesaurus::names_a_thing`], by the commonest sense alone: "fruit" is a thing,
    /// though also the fruit of one's labour (an event); "a crawl" is an act.
    pub fn commonly_names_a_thing(&self, phrase: &str) -> bool {
        self.senses_name_a_thing(phrase, 1)
    }

    /// Whether the `senses` commonest senses of `phrase` (whole, else its head noun) name a
    /// physical thing and none an act, an event or a time.
    fn senses_name_a_thing(&self, phrase: &str, senses: usize) -> bool {
        let words = crate::lexicon::words(phrase);
        let Some(head) = words.last() else {
            return false;
        };
        let offsets: Vec<u32> = [words.join(" "), head.clone()]
            .iter()
            .find_map(|text| self.noun_offsets(text))
            .map(|o| o.iter().take(senses).copied().collect())
            .unwrap_or_default();
        let mut graph = self.graph.lock().unwrap_or_else(|e| e.into_inner());
        let physical = offsets
            .iter()
            .any(|&o| self.intern(&mut graph, o, 0) && graph.nodes[&o].physical);
        let doing = offsets.iter().any(|&o| {
            self.nouns
                .lexicographer_file(o)
                .is_some_and(|f| NOT_THING_FILES.contains(&f))
        });
        physical && !doing
    }

    /// What WordNet says of the noun phrase `phrase` ("glasshouse", from "the glasshouse") as
    /// a name for an object called `name`, over their senses; `None` when either is unknown
    /// or not a physical thing. Both are read whole ("straw man"), then by their last words,
    /// the head noun ("garden shed" is a shed).
    pub fn relation(&self, phrase: &str, name: &str) -> Option<Relation> {
        let mut graph = self.graph.lock().unwrap_or_else(|e| e.into_inner());
        let p = self.concepts(&mut graph, phrase);
        let n = self.concepts(&mut graph, name);
        if p.ids.is_empty() || n.ids.is_empty() {
            return None;
        }
        // A scene's people are named as people: an object whose name is first something else
        // is not one by a person sense of the word ("parrot": a copycat, "cat": a guy), which
        // would tie it with the real person for "the man" or "the individual".
        let person = |i: &u32| graph.nodes[i].person;
        let not_a_person = !person(&n.ids[0]);
        let name_senses: Vec<u32> = n
            .ids
            .iter()
            .copied()
            .filter(|i| !(not_a_person && person(i)))
            .collect();
        let phrase_words = noun_heads(&graph, &p.ids);
        let name_words = noun_heads(&graph, &name_senses);
        let mut best = Relation {
            similarity: 0.0,
            common_depth: 0,
            commonest: None,
            lineage: false,
            in_definition: false,
            names_its_kind: false,
        };
        // Each sense's ancestors once, not once per pair.
        let up_n: Vec<HashSet<u32>> = name_senses.iter().map(|&b| ancestors(&graph, b)).collect();
        for (rank, &a) in p.ids.iter().enumerate() {
            let up_a = ancestors(&graph, a);
            for (&b, up_b) in name_senses.iter().zip(&up_n) {
                let (similarity, common_depth) = wu_palmer(&graph, (a, &up_a), (b, up_b));
                let kind_of_it = up_b.contains(&a);
                best.names_its_kind |= kind_of_it && graph.nodes[&a].depth >= SPECIFIC_DEPTH;
                // Through a rarer sense only the concept itself and its kinds count: "the till"
                // is a cashbox there (so a cash register), not any box (a fruit crate).
                let lineage = kind_of_it || up_a.contains(&b);
                if (rank == 0 || lineage)
                    && (similarity > best.similarity
                        || (similarity == best.similarity && lineage && !best.lineage))
                {
                    best.similarity = similarity;
                    best.common_depth = common_depth;
                    best.lineage = lineage;
                }
                if rank == 0
                    && p.commonest_is_physical
                    && best.commonest.is_none_or(|(s, _)| similarity > s)
                {
                    best.commonest = Some((similarity, common_depth));
                }
                let (na, nb) = (&graph.nodes[&a], &graph.nodes[&b]);
                best.in_definition |= name_words.iter().any(|w| na.gloss_words.contains(w))
                    || phrase_words.iter().any(|w| nb.gloss_words.contains(w));
            }
        }
        Some(best)
    }

    /// The physical-object senses of `text`: of the whole text if WordNet has it, else of its
    /// last words, the head noun ("garden shed" is a shed; "sack of dog food" a sack). Only when the last word is no noun
    /// at all are words ending earlier read ("furniture you sit on" → furniture): a head noun
    /// WordNet knows as something abstract ("bench vice": a vice is a moral failing there) is
    /// no licence to read its modifier as the thing meant.
    fn concepts(&self, graph: &mut Graph, text: &str) -> Arc<Senses> {
        let words = crate::lexicon::words(text);
        // "sack of dog food", "bag of flour": the thing is what comes before "of" (unless
        // WordNet has the whole, "coat of arms"); what it holds is read only if that is not a
        // physical thing.
        if let Some(of) = words.iter().position(|w| w == "of").filter(|&k| k > 0) {
            let whole = self.word_senses(graph, &words.join(" "));
            if !whole.ids.is_empty() {
                return whole;
            }
            let holder = self.concepts(graph, &words[..of].join(" "));
            if !holder.ids.is_empty() {
                return holder;
            }
        }
        for end in (1..=words.len()).rev() {
            for start in 0..end {
                let senses = self.word_senses(graph, &words[start..end].join(" "));
                if !senses.ids.is_empty() {
                    return senses;
                }
                // A compound WordNet writes closed ("ice box" is its "icebox", "tool box" its
                // "toolbox"): read whole before its head noun ("box").
                if end - start > 1 {
                    let senses = self.word_senses(graph, &words[start..end].concat());
                    if !senses.ids.is_empty() {
                        return senses;
                    }
                }
            }
            if self.is_noun(&words[end - 1]) {
                break;
            }
        }
        Arc::new(Senses::default())
    }

    /// Whether WordNet has `word` as a noun in any sense.
    fn is_noun(&self, word: &str) -> bool {
        self.base_forms(word)
            .iter()
            .any(|f| self.nouns.index.contains_key(f))
    }

    /// The physical-object noun senses of one word or compound, after WordNet's noun
    /// morphology ("bees" → "bee", "shelves" → "shelf", "mice" → "mouse").
    fn word_senses(&self, graph: &mut Graph, word: &str) -> Arc<Senses> {
        // WordNet files "human" (homo) under the hominids, apart from "person", the kind every
        // worker, shopper and mechanic is; people mean the person.
        let word = match word {
            "human" | "humans" | "human being" | "human beings" => "person",
            _ => word,
        };
        if let Some(found) = graph.words.get(word) {
            return found.clone();
        }
        let offsets = self.noun_offsets(word).cloned().unwrap_or_default();
        let mut senses = Senses::default();
        for (rank, offset) in offsets.into_iter().take(MAX_SENSES).enumerate() {
            if self.intern(graph, offset, 0) && graph.nodes[&offset].physical {
                senses.commonest_is_physical |= rank == 0;
                senses.ids.push(offset);
            }
        }
        let senses = Arc::new(senses);
        graph.words.insert(word.to_string(), senses.clone());
        senses
    }

    /// The noun synsets of `word` (commonest sense first), under its first base form WordNet
    /// has as a noun.
    fn noun_offsets(&self, word: &str) -> Option<&Vec<u32>> {
        self.base_forms(word)
            .iter()
            .find_map(|form| self.nouns.index.get(form))
    }

    /// `word` itself, its irregular singular, and the singulars of WordNet's noun suffix rules
    /// (morphy's table), in that order.
    fn base_forms(&self, word: &str) -> Vec<String> {
        const RULES: &[(&str, &str)] = &[
            ("s", ""),
            ("ses", "s"),
            ("ves", "f"),
            ("xes", "x"),
            ("zes", "z"),
            ("ches", "ch"),
            ("shes", "sh"),
            ("men", "man"),
            ("ies", "y"),
        ];
        base_forms(word, &self.exceptions, RULES, 1)
    }

    /// Parses the synset at `offset` and its hypernyms (first, so depths are known) into the
    /// graph; false when the file has no synset there.
    fn intern(&self, graph: &mut Graph, offset: u32, level: usize) -> bool {
        if graph.nodes.contains_key(&offset) {
            return true;
        }
        // The noun hierarchy is about twenty deep; anything deeper is a malformed file.
        if level > 64 {
            return false;
        }
        let Some((lemmas, parents, gloss, lexicographer_file)) = self.nouns.synset(offset) else {
            return false;
        };
        let hypernyms: Vec<u32> = parents
            .into_iter()
            .filter(|&h| self.intern(graph, h, level + 1))
            .collect();
        let depth = 1 + hypernyms
            .iter()
            .map(|h| graph.nodes[h].depth)
            .max()
            .unwrap_or(0);
        // Objects, people and substances descend from "physical entity" (found by its lemma:
        // offsets differ between WordNet releases).
        let physical = lemmas.iter().any(|l| l == "physical entity")
            || hypernyms.iter().any(|h| graph.nodes[h].physical);
        let definition = gloss.split(';').next().unwrap_or_default();
        let gloss_words = crate::lexicon::words(definition)
            .into_iter()
            .flat_map(|w| self.base_forms(&w))
            .collect();
        graph.nodes.insert(
            offset,
            Node {
                hypernyms,
                depth,
                lemmas,
                gloss_words,
                physical,
                person: lexicographer_file == PEOPLE_FILE,
            },
        );
        true
    }
}

/// The single-word lemmas of `ids` (the head nouns a definition may use).
fn noun_heads(graph: &Graph, ids: &[u32]) -> HashSet<String> {
    ids.iter()
        .flat_map(|i| graph.nodes[i].lemmas.iter())
        .filter(|l| !l.contains(' '))
        .cloned()
        .collect()
}

/// Each ancestor of `id` (itself included).
fn ancestors(graph: &Graph, id: u32) -> HashSet<u32> {
    let mut seen = HashSet::new();
    let mut stack = vec![id];
    while let Some(n) = stack.pop() {
        if seen.insert(n) {
            stack.extend(graph.nodes[&n].hypernyms.iter().copied());
        }
    }
    seen
}

/// Wu–Palmer similarity of two senses, each given with its ancestors (twice the depth of the
/// deepest common ancestor over the sum of the two depths: 1 for the same concept, small for
/// concepts that only share "entity"), and that ancestor's depth.
fn wu_palmer(
    graph: &Graph,
    (a, up_a): (u32, &HashSet<u32>),
    (b, up_b): (u32, &HashSet<u32>),
) -> (f32, u32) {
    let common = up_b
        .iter()
        .filter(|n| up_a.contains(n))
        .map(|n| graph.nodes[n].depth)
        .max()
        .unwrap_or(0);
    let similarity = 2.0 * common as f32 / (graph.nodes[&a].depth + graph.nodes[&b].depth) as f32;
    (similarity, common)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// WordNet is a test dependency (Debian `wordnet-base`, in the README's apt line): a
    /// machine without it fails here rather than skipping what grounding relies on.
    fn thesaurus() -> Arc<Thesaurus> {
        Thesaurus::shared().expect(
            "WordNet not found: install Debian's wordnet-base (see README) or set LATTE_WORDNET",
        )
    }

    #[test]
    fn a_predicate_is_said_with_the_words_of_its_commonest_sense() {
        let t = thesaurus();
        assert!(
            t.predicate_words("loath", false)
                .contains(&"reluctant".to_string())
        );
        // An adjective where no verb is; a verb from its -ing form.
        assert!(t.predicate_words("wary", true).contains(&"shy".to_string()));
        let resisting = t.predicate_words("resisting", true);
        assert!(resisting.contains(&"refuse".to_string()), "{resisting:?}");
        // "trying" as a verb is "try" (attempt), not the adjective (hard to endure).
        let trying = t.predicate_words("trying", true);
        assert!(trying.contains(&"attempt".to_string()), "{trying:?}");
        assert!(!trying.contains(&"trying".to_string()));
        assert!(t.predicate_words("xqzzy", false).is_empty());
    }

    #[test]
    fn synonyms_kinds_relatives_and_definitions_relate_a_phrase_to_a_name() {
        let t = thesaurus();
        let score = |p: &str, n: &str| t.relation(p, n).and_then(|r| r.score());
        assert_eq!(score("glasshouse", "greenhouse"), Some(SYNONYM_SCORE));
        assert_eq!(
            score("trash bins", "dustbin"),
            Some(SYNONYM_SCORE),
            "plural as singular"
        );
        assert!(
            score("seat", "chair").unwrap() >= SYNONYM_SCORE * RELATED_MIN,
            "a kind of seat"
        );
        assert_eq!(
            score("bees", "beehive"),
            Some(GLOSS_SCORE),
            "its definition names bees"
        );
        // "tool shed" is WordNet's "toolshed", a kind of shed: close kin of a garden shed.
        assert!(
            score("tool shed", "garden shed").unwrap() >= SYNONYM_SCORE * RELATED_MIN,
            "head nouns"
        );
        assert_eq!(
            score("potting shed", "garden shed"),
            Some(SYNONYM_SCORE),
            "head nouns"
        );
        // A kind is in the name's lineage; a cash register and a crate are only relatives
        // (both boxes), evidence that a better name match outweighs (see `grounding`).
        let seat = t.relation("seat", "chair").unwrap();
        assert!(seat.lineage && seat.scores().0.is_none(), "{seat:?}");
        let register = t.relation("cash register", "fruit crate").unwrap();
        assert!(
            !register.lineage && register.scores().0.is_some() && register.scores().1.is_none(),
            "{register:?}"
        );
        // People of different walks are related through "person", too far for evidence alone.
        let kid = t.relation("kid", "shopper").unwrap();
        assert!(kid.score().is_none() && kid.common_depth >= SPECIFIC_DEPTH);
        assert!(
            kid.commonest
                .is_some_and(|(_, depth)| depth >= SPECIFIC_DEPTH)
        );
        // A convict only in a rarer sense: no nearest kind from "the con".
        let con = t.relation("con", "technician").unwrap();
        assert_eq!(con.commonest, None);
        // A known but abstract head noun is not skipped for its modifier ("bench" is "a long
        // seat for more than one person").
        assert_eq!(t.relation("bench vice", "person"), None);
        assert!(
            t.relation("furniture you sit", "sofa").is_some(),
            "'sit' is no noun"
        );
        // Unrelated things share only general ancestors.
        assert_eq!(score("bees", "laptop"), None);
        assert_eq!(score("ladder", "kettle"), None);
        assert!(t.relation("ladder", "kettle").unwrap().common_depth < SPECIFIC_DEPTH);
        // A compound WordNet writes closed is read whole, not by its head noun: an ice box
        // is a refrigerator, not a box.
        assert_eq!(score("ice box", "refrigerator"), Some(SYNONYM_SCORE));
        assert_eq!(score("ice box", "crate"), None);
        // A general word names the kinds under it ("appliance" is too far from "freezer" for a
        // near kind); "toolshed" is no kind of person.
        assert!(t.relation("appliance", "freezer").unwrap().names_its_kind);
        assert!(
            !t.relation("appliance", "display shelf")
                .unwrap()
                .names_its_kind
        );
        assert!(t.relation("human", "shopper").unwrap().names_its_kind);
        // Through a rarer sense only the concept and its kinds count: a till is a cashbox
        // there (a cash register is one), not any box.
        assert_eq!(score("till", "crate"), None);
        assert!(
            t.relation("till", "cash register")
                .unwrap()
                .score()
                .is_some()
        );
        // Words WordNet does not know, and abstract senses, give no relation.
        assert_eq!(t.relation("xqzzy", "kettle"), None);
        assert_eq!(t.relation("speed", "kettle"), None);
    }

    #[test]
    fn an_object_is_read_as_what_its_name_first_means() {
        let t = thesaurus();
        // A parrot is also "a copycat", a cat "a guy" in WordNet: neither is a person in a
        // scene, so "the human" names the shop assistant alone, and "the man" is nearer him.
        for animal in ["parrot", "cat"] {
            let human = t.relation("human", animal).unwrap();
            assert!(
                !human.names_its_kind && !human.lineage,
                "{animal}: {human:?}"
            );
            let man = t.relation("man", animal).unwrap();
            assert!(man.common_depth < SPECIFIC_DEPTH, "{animal}: {man:?}");
        }
        assert!(
            t.relation("human", "shop assistant")
                .unwrap()
                .names_its_kind
        );
        assert!(t.relation("animal", "parrot").unwrap().names_its_kind);
        // A name that is first a person keeps its senses ("teacher").
        assert!(t.relation("person", "teacher").unwrap().names_its_kind);
        // "sack of dog food" is a sack (a bag), not dog food; "coat of arms" is read whole.
        assert!(
            t.relation("bag", "sack of dog food")
                .unwrap()
                .names_its_kind
        );
        assert!(
            t.relation("food", "sack of dog food")
                .is_none_or(|r| !r.names_its_kind)
        );
        assert!(t.relation("bag of flour", "sack").unwrap().lineage);
        assert!(t.relation("emblem", "coat of arms").unwrap().names_its_kind);
    }
}
