//! Relational Q-learning (004_97e26140aa8600e7.txt, section 3; Dzeroski, De Raedt and Driessens'
//! RRL): Q-values held in a logical decision tree whose tests are conjunctions of first-order literals
//! over the robot's perceptions and its action, with variables unified against background knowledge.
//!
//! * [`logic`]: terms, literals, rules and their parser; [`engine`]: proofs against an example and the
//!   background knowledge; [`language`]: the language bias (TILDE's `rmode`s) that says which tests a
//!   leaf may try; [`tree`]: the tree and its incremental growth (TG); [`epuck`]: the facts of the
//!   e-puck's observations and actions; [`rules`]: the tree printed as rules, and the paper's Table 2.
//! * Learning is the paper's: Boltzmann selection over the tree's Q-values on a decreasing temperature
//!   (eq. 6), and Figure 3's episodic updates: transitions are recorded and, at the episode's end, each
//!   from the last back to the first gives its leaf the target `r + gamma max_a' Q(s', a')` (`r` at a
//!   terminal step), moving the leaf's value by `alpha` and feeding the leaf's test statistics.
//! * Background knowledge comes from the experiment file (`[learner.knowledge]`: `facts`, `rules`,
//!   `types`, `modes`). With rules such as `opposite_action_to_sensor(S, A) :- is_left_sensor(S),
//!   turn(A, right).` a single test `side_sensor(S), level(S, L), at_least(L, near),
//!   opposite_action_to_sensor(S, A)` holds for a wall near on the left and a right turn as it does for
//!   a wall near on the right and a left turn: what is learned on one side is known on the other.

pub mod engine;
pub mod epuck;
pub mod language;
pub mod logic;
pub mod rules;
pub mod tree;

use crate::learn::saved;
use super::q::{Exploration, QLearner};
use super::{LearnError, Learner, QTable, Rng, Rules, Transition, check_bounds};
use engine::{Fact, Knowledge};
use epuck::Vocabulary;
use language::Language;
use logic::{Literal, Symbols, Term, parse_rule};
use serde::{Deserialize, Serialize};
use tree::{Examples, Parts, Tree, TreeConfig};

const NAME: &str = "relational-q";

/// Default of [`RelationalQConfig::max_buffer`]: longer than any episode of the worlds here.
pub const DEFAULT_MAX_BUFFER: usize = 100_000;

/// The tests of a learner without background knowledge: each sensor pair's level against each
/// threshold, and the action's turn, drive, rate and motor speeds.
pub const PLAIN_MODES: [&str; 6] = [
    "level(#sensor, L), at_least(L, #level)",
    "turn(+action, #dir)",
    "drive(+action, #kind)",
    "rate(+action, #rate)",
    "left_motor(+action, #speed)",
    "right_motor(+action, #speed)",
];

/// The background knowledge, as in `[learner.knowledge]`.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct KnowledgeConfig {
    /// Ground facts (`is_left_sensor(left_pair).`).
    #[serde(default)]
    pub facts: Vec<String>,
    /// Rules (`opposite_action_to_sensor(S, A) :- is_left_sensor(S), turn(A, right).`).
    #[serde(default)]
    pub rules: Vec<String>,
    /// Types of the predicates the facts and rules define (`is_left_sensor(sensor)`); the
    /// vocabulary's own ([`epuck::TYPES`]) are always there.
    #[serde(default)]
    pub types: Vec<String>,
    /// The tests a leaf may try ([`language`]); empty means [`PLAIN_MODES`].
    #[serde(default)]
    pub modes: Vec<String>,
}

/// Parameters, as in the experiment file (`[learner] name = "relational-q"`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RelationalQConfig {
    /// Learning rate alpha in (0, 1]: how far a leaf's value moves towards a target.
    pub alpha: f64,
    /// Discount gamma in [0, 1].
    pub gamma: f64,
    /// Initial value of the root leaf.
    #[serde(default)]
    pub init: f64,
    /// Exploration policy (the paper's: Boltzmann on a decreasing temperature).
    pub exploration: Exploration,
    /// How the tree grows.
    #[serde(default)]
    pub tree: TreeConfig,
    /// Background knowledge and language bias.
    #[serde(default)]
    pub knowledge: KnowledgeConfig,
    /// Transitions held before they are applied even though the episode goes on (at least 1).
    #[serde(default = "max_buffer_default")]
    pub max_buffer: usize,
}

fn max_buffer_default() -> usize {
    DEFAULT_MAX_BUFFER
}

/// One recorded step: (state, action, reward, next state, terminal).
type Recorded = (usize, usize, f64, usize, bool);

#[derive(Serialize, Deserialize)]
struct Saved {
    learner: String,
    steps: u64,
    rng: u64,
    buffer: Vec<Recorded>,
    tree: Tree,
}

/// The e-puck's examples through its vocabulary.
struct EPuckExamples<'a>(&'a Vocabulary);

impl Examples for EPuckExamples<'_> {
    fn count(&self) -> usize {
        let (s, a) = Vocabulary::shape();
        s * a
    }
    fn facts(&self, e: usize) -> Vec<Fact> {
        let actions = Vocabulary::shape().1;
        self.0.example(e / actions, e % actions).unwrap_or_default()
    }
}

/// Relational Q-learning over the e-puck's perceptions.
#[derive(Debug, Clone)]
pub struct RelationalQ {
    config: RelationalQConfig,
    symbols: Symbols,
    kb: Knowledge,
    lang: Language,
    vocab: Vocabulary,
    tree: Tree,
    rng: Rng,
    steps: u64,
    buffer: Vec<Recorded>,
}

fn knowledge_error(text: &str, reason: impl ToString) -> LearnError {
    LearnError::BadKnowledge {
        text: text.chars().take(80).collect(),
        reason: reason.to_string(),
    }
}

impl RelationalQ {
    /// A learner for the e-puck's `states` x `actions` (343 x 25; another shape is refused), its
    /// exploration seeded by `seed`.
    pub fn new(
        states: usize,
        actions: usize,
        config: RelationalQConfig,
        seed: u64,
    ) -> Result<Self, LearnError> {
        let bad = |name, value, why| Err(LearnError::BadParameter { name, value, why });
        if (states, actions) != Vocabulary::shape() {
            return bad(
                "shape",
                states as f64,
                "relational-q knows the e-puck's 343 perceptions and 25 motor pairs",
            );
        }
        if !(config.alpha > 0.0 && config.alpha <= 1.0) {
            return bad("alpha", config.alpha, "the learning rate must be in (0, 1]");
        }
        if !(0.0..=1.0).contains(&config.gamma) {
            return bad("gamma", config.gamma, "the discount must be in [0, 1]");
        }
        if !config.init.is_finite() {
            return bad(
                "init",
                config.init,
                "the initial value must be a finite number",
            );
        }
        if config.max_buffer == 0 {
            return bad(
                "max_buffer",
                0.0,
                "the buffer must hold at least one transition",
            );
        }
        let t = &config.tree;
        if t.min_samples == 0
            || t.max_leaves == 0
            || !(t.f_threshold.is_finite() && t.f_threshold >= 0.0)
        {
            return bad(
                "tree",
                t.f_threshold,
                "min_samples and max_leaves must be at least 1, f_threshold finite and >= 0",
            );
        }
        match config.exploration {
            Exploration::EpsilonGreedy { epsilon } => {
                let (lo, hi) = epsilon.range();
                if !(lo >= 0.0 && hi <= 1.0) {
                    return bad("epsilon", lo, "epsilon must stay in [0, 1]");
                }
            }
            Exploration::Boltzmann { temperature } => {
                let (lo, hi) = temperature.range();
                if !(lo > 0.0 && hi.is_finite()) {
                    return bad(
                        "temperature",
                        lo,
                        "the temperature must stay above 0 and finite",
                    );
                }
            }
        }
        let mut symbols = Symbols::default();
        let (vocab, shared) = Vocabulary::new(&mut symbols);
        let mut lang = Language::default();
        let mut kb = Knowledge::default();
        lang.declare(epuck::TYPES, &mut symbols)
            .map_err(|e| knowledge_error(epuck::TYPES, e))?;
        let k = &config.knowledge;
        for text in &k.types {
            lang.declare(text, &mut symbols)
                .map_err(|e| knowledge_error(text, e))?;
        }
        for (pred, args) in shared.iter().chain(&vocab.every_example_fact()) {
            lang.note_fact(*pred, args);
        }
        for (pred, args) in shared {
            kb.add_fact(pred, args);
        }
        for text in &k.facts {
            let rule = parse_rule(text, &mut symbols).map_err(|e| knowledge_error(text, e))?;
            if !rule.body.is_empty() {
                return Err(knowledge_error(
                    text,
                    "a fact has no body (write it under `rules`)",
                ));
            }
            let args: Vec<_> = rule
                .head
                .args
                .iter()
                .filter_map(|t| {
                    if let Term::Const(c) = t {
                        Some(*c)
                    } else {
                        None
                    }
                })
                .collect();
            lang.note_fact(rule.head.pred, &args);
            kb.add_rule(rule);
        }
        for text in &k.rules {
            let rule = parse_rule(text, &mut symbols).map_err(|e| knowledge_error(text, e))?;
            kb.add_rule(rule);
        }
        let plain: Vec<String> = PLAIN_MODES.iter().map(|m| m.to_string()).collect();
        let modes = if k.modes.is_empty() { &plain } else { &k.modes };
        for text in modes {
            lang.add_mode(text, &mut symbols)
                .map_err(|e| knowledge_error(text, e))?;
        }
        let action_type = symbols.intern("action");
        let root = vec![Literal {
            pred: symbols.intern("action"),
            args: vec![Term::Var(0)],
        }];
        let tree = {
            let examples = EPuckExamples(&vocab);
            let parts = Parts {
                kb: &kb,
                lang: &lang,
                symbols: &symbols,
                examples: &examples,
                config: &config.tree,
            };
            Tree::new(root, vec![(0, action_type)], config.init, &parts)
        };
        Ok(Self {
            config,
            symbols,
            kb,
            lang,
            vocab,
            tree,
            rng: Rng::new(seed),
            steps: 0,
            buffer: Vec::new(),
        })
    }

    /// The tree.
    pub fn tree(&self) -> &Tree {
        &self.tree
    }

    /// Leaves of the tree (the number of distinct Q-values it can hold).
    pub fn leaves(&self) -> usize {
        self.tree.leaves
    }

    /// Distinct leaves the examples of `states` fall in, over every action.
    pub fn leaves_used(&self, states: impl IntoIterator<Item = usize>) -> usize {
        let actions = Vocabulary::shape().1;
        let mut used: Vec<usize> = states
            .into_iter()
            .flat_map(|s| (0..actions).filter_map(move |a| self.tree.leaf(s * actions + a)))
            .collect();
        used.sort_unstable();
        used.dedup();
        used.len()
    }

    /// Transitions learned from so far (what the schedules count).
    pub fn steps(&self) -> u64 {
        self.steps
    }

    /// The Q-value of (`state`, `action`); callers check the bounds.
    fn value(&self, state: usize, action: usize) -> f64 {
        self.tree.value(state * Vocabulary::shape().1 + action)
    }

    fn row(&self, state: usize) -> Vec<f64> {
        (0..Vocabulary::shape().1)
            .map(|a| self.value(state, a))
            .collect()
    }

    /// The best actions of a state (all of them, where several share the largest value).
    fn best(&self, state: usize) -> Vec<usize> {
        let row = self.row(state);
        let top = row.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        (0..row.len()).filter(|&a| row[a] == top).collect()
    }

    /// The tree as rules, and the learned choice in the paper's Table 2 situations.
    pub fn rules_text(&self) -> String {
        rules::render(self)
    }

    /// Apply the recorded transitions, last first, and empty the buffer.
    fn flush(&mut self) {
        let actions = Vocabulary::shape().1;
        let recorded = std::mem::take(&mut self.buffer);
        for &(state, action, reward, next, terminal) in recorded.iter().rev() {
            let future = if terminal {
                0.0
            } else {
                self.row(next).into_iter().fold(f64::NEG_INFINITY, f64::max)
            };
            let target = reward + self.config.gamma * future;
            let examples = EPuckExamples(&self.vocab);
            let parts = Parts {
                kb: &self.kb,
                lang: &self.lang,
                symbols: &self.symbols,
                examples: &examples,
                config: &self.config.tree,
            };
            self.tree
                .update(state * actions + action, target, self.config.alpha, &parts);
            self.steps += 1;
        }
    }
}

impl Learner for RelationalQ {
    fn name(&self) -> &'static str {
        NAME
    }
    fn shape(&self) -> (usize, usize) {
        Vocabulary::shape()
    }
    fn select(&mut self, state: usize) -> Result<usize, LearnError> {
        check_bounds(self.shape(), state, None)?;
        let actions = self.shape().1;
        Ok(match self.config.exploration {
            Exploration::EpsilonGreedy { epsilon } => {
                if self.rng.chance(epsilon.at(self.steps)) {
                    self.rng.below(actions as u64) as usize
                } else {
                    let best = self.best(state);
                    best[self.rng.below(best.len() as u64) as usize]
                }
            }
            Exploration::Boltzmann { temperature } => {
                let row = self.row(state);
                QLearner::softmax_sample(&mut self.rng, &row, temperature.at(self.steps))
            }
        })
    }
    fn greedy(&self, state: usize) -> Result<usize, LearnError> {
        check_bounds(self.shape(), state, None)?;
        Ok(self.best(state)[0])
    }
    fn exploit(&mut self, state: usize) -> Result<usize, LearnError> {
        check_bounds(self.shape(), state, None)?;
        // A leaf holds many actions, so equal maxima are common: take one of them at random rather
        // than always the first (which would always be the lowest-numbered motor pair).
        let best = self.best(state);
        Ok(if best.len() == 1 {
            best[0]
        } else {
            best[self.rng.below(best.len() as u64) as usize]
        })
    }
    fn learn(&mut self, t: &Transition) -> Result<(), LearnError> {
        crate::learn::check_transition(self.shape(), t)?;
        self.buffer
            .push((t.state, t.action, t.reward, t.next_state, t.terminal));
        if self.buffer.len() >= self.config.max_buffer {
            self.flush();
        }
        Ok(())
    }
    fn end_episode(&mut self) -> Result<(), LearnError> {
        self.flush();
        Ok(())
    }
    fn save(&self) -> Result<serde_json::Value, LearnError> {
        let saved = Saved {
            learner: NAME.into(),
            steps: self.steps,
            rng: self.rng.state(),
            buffer: self.buffer.clone(),
            tree: self.tree.clone(),
        };
        saved::encode(NAME, &saved)
    }
    fn load(&mut self, saved: &serde_json::Value) -> Result<(), LearnError> {
        let bad = saved::bad_save(NAME);
        let s: Saved = saved::decode(NAME, saved)?;
        let (states, actions) = self.shape();
        s.tree.check(states * actions).map_err(bad)?;
        if s.buffer.len() > self.config.max_buffer {
            return Err(bad(format!(
                "its buffer holds {} of at most {}",
                s.buffer.len(),
                self.config.max_buffer
            )));
        }
        for &(state, action, reward, next, _) in &s.buffer {
            check_bounds(self.shape(), state, Some(action)).map_err(|e| bad(e.to_string()))?;
            check_bounds(self.shape(), next, None).map_err(|e| bad(e.to_string()))?;
            if !reward.is_finite() {
                return Err(bad("a recorded reward is not finite".into()));
            }
        }
        self.steps = s.steps;
        self.rng = Rng::from_state(s.rng);
        self.buffer = s.buffer;
        self.tree = s.tree;
        Ok(())
    }
    fn table(&self) -> Option<QTable> {
        let (states, actions) = self.shape();
        let mut table = QTable::new(states, actions, 0.0);
        for s in 0..states {
            for a in 0..actions {
                table.set(s, a, self.value(s, a));
            }
        }
        Some(table)
    }
    fn rules(&self) -> Option<Rules> {
        Some(Rules {
            text: self.rules_text(),
            summary: rules::summary(self),
        })
    }
}

#[cfg(test)]
mod tests;
