//! The logical decision tree that holds the Q-values, grown incrementally (Driessens, Ramon and
//! Blockeel's TG: a first-order, incremental version of TILDE's regression trees).
//!
//! Every example (a state and an action) sits in one leaf; the leaf's value is its Q-value. The query of
//! a node is the conjunction of the tests on the yes edges from the root (starting with `action(A)`), so a
//! variable a test introduces is shared by every test below it on its yes branch, as in TILDE. A leaf
//! keeps, for each candidate test of the language bias, the count, sum and sum of squares of the
//! Q-targets of the examples the test holds for; every `min_samples` targets it takes the test with the
//! largest F statistic of the variance it removes and splits on it if `F` exceeds `f_threshold` and
//! both sides have seen `min_side` targets. The new leaves start from the parent's value moved by their
//! side's difference from the parent's mean, and from fresh statistics.

use super::engine::{Fact, Knowledge};
use super::language::{Candidate, Language, TypedVar};
use super::logic::{Literal, Symbols};
use serde::{Deserialize, Serialize};
use std::collections::HashMap;

/// How the tree grows, as in the experiment file's `[learner.tree]`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TreeConfig {
    /// Targets a leaf takes between two looks at its candidate tests.
    #[serde(default = "min_samples_default")]
    pub min_samples: u64,
    /// F statistic (1 and n - 2 degrees of freedom) a split must exceed: 10.83 is p = 0.001 for large n.
    #[serde(default = "f_threshold_default")]
    pub f_threshold: f64,
    /// Targets each side of a split must have seen.
    #[serde(default = "min_side_default")]
    pub min_side: u64,
    /// Leaves at most; a full tree stops collecting statistics.
    #[serde(default = "max_leaves_default")]
    pub max_leaves: usize,
    /// Tests on a path from the root at most.
    #[serde(default = "max_depth_default")]
    pub max_depth: usize,
}

fn min_samples_default() -> u64 {
    200
}
fn f_threshold_default() -> f64 {
    10.83
}
fn min_side_default() -> u64 {
    20
}
fn max_leaves_default() -> usize {
    128
}
fn max_depth_default() -> usize {
    12
}

impl Default for TreeConfig {
    fn default() -> Self {
        Self {
            min_samples: min_samples_default(),
            f_threshold: f_threshold_default(),
            min_side: min_side_default(),
            max_leaves: max_leaves_default(),
            max_depth: max_depth_default(),
        }
    }
}

/// What the tree learns from: the facts of an example, by number.
pub trait Examples {
    /// How many examples there are (numbered `0..count`).
    fn count(&self) -> usize;
    /// The facts of example `e`.
    fn facts(&self, e: usize) -> Vec<Fact>;
}

/// Count, sum and sum of squares of targets.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct Moments {
    /// Targets.
    pub n: u64,
    /// Their sum.
    pub sum: f64,
    /// Their sum of squares.
    pub sq: f64,
}

impl Moments {
    fn add(&mut self, x: f64) {
        self.n += 1;
        self.sum += x;
        self.sq += x * x;
    }
    fn minus(self, o: Moments) -> Moments {
        Moments {
            n: self.n.saturating_sub(o.n),
            sum: self.sum - o.sum,
            sq: self.sq - o.sq,
        }
    }
    fn mean(self) -> f64 {
        if self.n == 0 {
            0.0
        } else {
            self.sum / self.n as f64
        }
    }
    /// Sum of squared deviations from the mean.
    fn ss(self) -> f64 {
        if self.n == 0 {
            0.0
        } else {
            (self.sq - self.sum * self.sum / self.n as f64).max(0.0)
        }
    }
}

/// A leaf's statistics over its candidate tests.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Statistics {
    /// The candidate tests.
    pub candidates: Vec<Candidate>,
    /// Targets of the examples each candidate holds for.
    pub yes: Vec<Moments>,
    /// Every target since the leaf was made.
    pub all: Moments,
    /// Which candidates hold for each example seen here (bit `i` of word `i / 64`).
    pub seen: HashMap<u32, Vec<u64>>,
}

/// A node of the tree.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub enum Node {
    /// A leaf: a Q-value.
    Leaf {
        /// The query of the leaf (the yes-edge tests from the root).
        query: Vec<Literal>,
        /// The typed variables the query binds.
        vars: Vec<TypedVar>,
        /// The number of variables the query uses.
        next_var: u16,
        /// Tests from the root.
        depth: usize,
        /// The Q-value.
        q: f64,
        /// Targets it has taken.
        updates: u64,
        /// Candidate statistics (none once the tree is full or the leaf is at the depth bound).
        stats: Option<Statistics>,
    },
    /// A test.
    Split {
        /// The test, added to the node's query.
        test: Candidate,
        /// The node's query (without the test).
        query: Vec<Literal>,
        /// The child where the test holds.
        yes: usize,
        /// The child where it does not.
        no: usize,
    },
}

/// The tree, and the leaf of every example.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Tree {
    /// Nodes; 0 is the root.
    pub nodes: Vec<Node>,
    /// The node (a leaf) of each example.
    pub leaf_of: Vec<u32>,
    /// Leaves.
    pub leaves: usize,
    /// Splits made.
    pub splits: u64,
}

/// The parts a tree works with.
#[allow(missing_debug_implementations)]
pub struct Parts<'a> {
    /// Background knowledge and shared facts.
    pub kb: &'a Knowledge,
    /// The language bias.
    pub lang: &'a Language,
    /// Names.
    pub symbols: &'a Symbols,
    /// The examples' facts.
    pub examples: &'a dyn Examples,
    /// How the tree grows.
    pub config: &'a TreeConfig,
}

impl Tree {
    /// A tree of one leaf with value `init`, whose query `root` binds `root_vars`.
    pub fn new(root: Vec<Literal>, root_vars: Vec<TypedVar>, init: f64, parts: &Parts<'_>) -> Self {
        let next_var = root_vars.iter().map(|v| v.0 + 1).max().unwrap_or(0);
        let stats = statistics(parts, &root_vars, next_var, 0);
        let leaf = Node::Leaf {
            query: root,
            vars: root_vars,
            next_var,
            depth: 0,
            q: init,
            updates: 0,
            stats,
        };
        Self {
            nodes: vec![leaf],
            leaf_of: vec![0; parts.examples.count()],
            leaves: 1,
            splits: 0,
        }
    }

    /// The Q-value of example `e` (0 for a number past the examples).
    pub fn value(&self, e: usize) -> f64 {
        match self
            .leaf_of
            .get(e)
            .and_then(|&n| self.nodes.get(n as usize))
        {
            Some(Node::Leaf { q, .. }) => *q,
            _ => 0.0,
        }
    }

    /// The leaf of example `e`.
    pub fn leaf(&self, e: usize) -> Option<usize> {
        self.leaf_of.get(e).map(|&n| n as usize)
    }

    /// Move example `e`'s value towards `target` by `alpha`, collect the target in its leaf's
    /// statistics, and split the leaf when a test is significant.
    pub fn update(&mut self, e: usize, target: f64, alpha: f64, parts: &Parts<'_>) {
        let Some(node) = self.leaf(e) else { return };
        let split = match &mut self.nodes[node] {
            Node::Leaf {
                query,
                next_var,
                q,
                updates,
                stats,
                ..
            } => {
                *q += alpha * (target - *q);
                *updates += 1;
                match stats {
                    Some(st) => {
                        let bits = st.seen.entry(e as u32).or_insert_with(|| {
                            holds_bits(parts, query, *next_var, &st.candidates, e)
                        });
                        for (i, m) in st.yes.iter_mut().enumerate() {
                            if bits[i / 64] >> (i % 64) & 1 == 1 {
                                m.add(target);
                            }
                        }
                        st.all.add(target);
                        st.all.n % parts.config.min_samples.max(1) == 0
                    }
                    None => false,
                }
            }
            Node::Split { .. } => false,
        };
        if split {
            self.try_split(node, parts);
        }
    }

    fn try_split(&mut self, node: usize, parts: &Parts<'_>) {
        let cfg = parts.config;
        if self.leaves >= cfg.max_leaves {
            return;
        }
        let Node::Leaf {
            query,
            vars,
            next_var,
            depth,
            q,
            stats: Some(st),
            ..
        } = &self.nodes[node]
        else {
            return;
        };
        let Some((best, _)) = best_test(st, cfg) else {
            return;
        };
        let test = st.candidates[best].clone();
        let yes_m = st.yes[best];
        let no_m = st.all.minus(yes_m);
        let parent_mean = st.all.mean();
        let (query, vars, next_var, depth, q) =
            (query.clone(), vars.clone(), *next_var, *depth, *q);
        let mut yes_query = query.clone();
        yes_query.extend(test.lits.iter().cloned());
        let mut yes_vars = vars.clone();
        yes_vars.extend(test.new_vars.iter().copied());
        let yes_next = test
            .new_vars
            .iter()
            .map(|v| v.0 + 1)
            .max()
            .unwrap_or(next_var)
            .max(next_var);
        let child = |query: Vec<Literal>, vars: Vec<TypedVar>, next: u16, m: Moments| {
            let stats = (depth + 1 < cfg.max_depth)
                .then(|| statistics(parts, &vars, next, depth + 1))
                .flatten();
            Node::Leaf {
                query,
                vars,
                next_var: next,
                depth: depth + 1,
                q: q + (m.mean() - parent_mean),
                updates: 0,
                stats,
            }
        };
        let yes_node = child(yes_query.clone(), yes_vars, yes_next, yes_m);
        let no_node = child(query.clone(), vars, next_var, no_m);
        let (yes, no) = (self.nodes.len(), self.nodes.len() + 1);
        self.nodes.push(yes_node);
        self.nodes.push(no_node);
        self.nodes[node] = Node::Split {
            test,
            query,
            yes,
            no,
        };
        for e in 0..self.leaf_of.len() {
            if self.leaf_of[e] as usize == node {
                let holds = parts
                    .kb
                    .holds(&yes_query, yes_next as usize, &parts.examples.facts(e));
                self.leaf_of[e] = if holds { yes } else { no } as u32;
            }
        }
        self.leaves += 1;
        self.splits += 1;
        if self.leaves >= cfg.max_leaves {
            // Full: the statistics are no longer needed.
            for n in &mut self.nodes {
                if let Node::Leaf { stats, .. } = n {
                    *stats = None;
                }
            }
        }
    }

    /// Check that the tree fits `examples` examples (after loading it from a file).
    pub fn check(&self, examples: usize) -> Result<(), String> {
        if self.leaf_of.len() != examples {
            return Err(format!(
                "it has {} examples, this learner {examples}",
                self.leaf_of.len()
            ));
        }
        let n = self.nodes.len();
        for node in &self.nodes {
            if let Node::Split { yes, no, .. } = node {
                if *yes >= n || *no >= n {
                    return Err("a test points past the nodes".into());
                }
            }
        }
        let leaves = self
            .nodes
            .iter()
            .filter(|n| matches!(n, Node::Leaf { .. }))
            .count();
        if leaves != self.leaves {
            return Err("its leaf count is wrong".into());
        }
        if self
            .leaf_of
            .iter()
            .any(|&l| !matches!(self.nodes.get(l as usize), Some(Node::Leaf { .. })))
        {
            return Err("an example sits outside the leaves".into());
        }
        for node in &self.nodes {
            if let Node::Leaf {
                stats: Some(st), q, ..
            } = node
            {
                let words = st.candidates.len().div_ceil(64);
                if st.yes.len() != st.candidates.len()
                    || st
                        .seen
                        .iter()
                        .any(|(e, b)| *e as usize >= examples || b.len() != words)
                    || !q.is_finite()
                {
                    return Err("a leaf's statistics do not fit its tests".into());
                }
            }
        }
        Ok(())
    }
}

/// The candidate with the largest significant F, if any.
fn best_test(st: &Statistics, cfg: &TreeConfig) -> Option<(usize, f64)> {
    let all = st.all;
    if all.n < 3 {
        return None;
    }
    let total = all.ss();
    let mut best: Option<(usize, f64)> = None;
    for (i, &yes) in st.yes.iter().enumerate() {
        let no = all.minus(yes);
        if yes.n < cfg.min_side || no.n < cfg.min_side {
            continue;
        }
        let within = yes.ss() + no.ss();
        let between = (total - within).max(0.0);
        let f = if within <= f64::EPSILON * total.max(1.0) {
            if between > 0.0 { f64::MAX } else { 0.0 }
        } else {
            between / (within / (all.n - 2) as f64)
        };
        if f > cfg.f_threshold && best.is_none_or(|b| f > b.1) {
            best = Some((i, f));
        }
    }
    best
}

fn statistics(
    parts: &Parts<'_>,
    vars: &[TypedVar],
    next_var: u16,
    _depth: usize,
) -> Option<Statistics> {
    let candidates = parts.lang.candidates(vars, next_var, parts.symbols);
    (!candidates.is_empty()).then(|| Statistics {
        yes: vec![Moments::default(); candidates.len()],
        candidates,
        all: Moments::default(),
        seen: HashMap::new(),
    })
}

/// Which of `candidates` hold, added to `query`, for example `e`.
fn holds_bits(
    parts: &Parts<'_>,
    query: &[Literal],
    next_var: u16,
    candidates: &[Candidate],
    e: usize,
) -> Vec<u64> {
    let facts = parts.examples.facts(e);
    let mut bits = vec![0u64; candidates.len().div_ceil(64)];
    let mut conj = query.to_vec();
    for (i, c) in candidates.iter().enumerate() {
        conj.truncate(query.len());
        conj.extend(c.lits.iter().cloned());
        let vars = c
            .new_vars
            .iter()
            .map(|v| v.0 as usize + 1)
            .max()
            .unwrap_or(0)
            .max(next_var as usize);
        if parts.kb.holds(&conj, vars, &facts) {
            bits[i / 64] |= 1 << (i % 64);
        }
    }
    bits
}
