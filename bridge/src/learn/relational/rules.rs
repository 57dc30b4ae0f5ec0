//! The learned tree written as rules (TILDE's layout: a test, then its yes and no branches), and the
//! learned choice in the situations of the paper's Table 2 next to the paper's, with their mirror
//! images (where background knowledge about symmetry should give the mirrored choice).

use super::RelationalQ;
use super::epuck::action_words;
use super::logic::{Literal, Show, Term};
use super::tree::Node;
use std::fmt::Write as _;
use tether_emulator::world::epuck::{ACTIONS, LEVELS, Level};

/// Tied best actions listed by name (more are counted).
const SHOWN_TIES: usize = 2;

/// Table 2 of the paper: (left, front, right) and the motors the relational learner chose.
pub const TABLE_2: [([Level; 3], &str); 5] = [
    ([Level::VeryNear, Level::Near, Level::VeryFar], "RIGHT"),
    (
        [Level::Feel, Level::Nowhere, Level::Nowhere],
        "SLOWLY RIGHT",
    ),
    ([Level::Near, Level::Near, Level::Nowhere], "RIGHT"),
    ([Level::Feel, Level::Nowhere, Level::Near], "FORWARD"),
    ([Level::VeryFar, Level::Nowhere, Level::Nowhere], "FORWARD"),
];

/// The packed state of three levels (the world's packing).
pub fn state_of_levels(l: [Level; 3]) -> usize {
    (l[0].index() * LEVELS + l[1].index()) * LEVELS + l[2].index()
}

/// A variable's printed name: `A` for the action, else its type's initial and number (`S1`, `L2`).
fn var_name(id: u16, ty: &str) -> String {
    if id == 0 {
        return "A".into();
    }
    let initial = ty.chars().next().map_or('V', |c| c.to_ascii_uppercase());
    format!("{initial}{id}")
}

/// `names` with the variables a test introduces named (variable numbers are reused across branches,
/// so names are given along the path, not for the whole tree).
fn with_names(q: &RelationalQ, names: &[String], new_vars: &[(u16, u32)]) -> Vec<String> {
    let mut out = names.to_vec();
    for &(v, t) in new_vars {
        let i = v as usize;
        if out.len() <= i {
            out.resize(i + 1, String::new());
        }
        out[i] = var_name(v, q.symbols.name(t));
    }
    out
}

fn show(q: &RelationalQ, lits: &[Literal], names: &[String]) -> String {
    Show {
        lits,
        symbols: &q.symbols,
        names,
    }
    .to_string()
}

fn write_node(q: &RelationalQ, node: usize, indent: &str, names: &[String], out: &mut String) {
    match q.tree.nodes.get(node) {
        Some(Node::Leaf {
            q: value, updates, ..
        }) => {
            let _ = writeln!(out, "[Q = {value:.3}, {updates} targets]");
        }
        Some(Node::Split { test, yes, no, .. }) => {
            let inner = with_names(q, names, &test.new_vars);
            let _ = writeln!(out, "{} ?", show(q, &test.lits, &inner));
            let _ = write!(out, "{indent}+--yes: ");
            write_node(q, *yes, &format!("{indent}|       "), &inner, out);
            let _ = write!(out, "{indent}+--no:  ");
            write_node(q, *no, &format!("{indent}        "), names, out);
        }
        None => {
            let _ = writeln!(out, "?");
        }
    }
}

/// The rules text of a learner: its knowledge, its tree, and Table 2.
pub fn render(q: &RelationalQ) -> String {
    let mut out = String::new();
    let k = &q.config.knowledge;
    let _ = writeln!(
        out,
        "relational-q: {} leaves, {} splits, {} targets learned from",
        q.tree.leaves, q.tree.splits, q.steps
    );
    if k.facts.is_empty() && k.rules.is_empty() {
        let _ = writeln!(
            out,
            "background knowledge: none (the vocabulary's facts only)"
        );
    } else {
        let _ = writeln!(out, "background knowledge:");
        for line in k.facts.iter().chain(&k.rules) {
            let _ = writeln!(out, "  {line}");
        }
    }
    let names = vec!["A".to_string()];
    let root = [Literal {
        pred: q.symbols.get("action").unwrap_or(0),
        args: vec![Term::Var(0)],
    }];
    let _ = writeln!(
        out,
        "\nThe Q-tree (a test's variables are shared with the tests on its yes branch):\n"
    );
    let _ = writeln!(out, "{}", show(q, &root, &names));
    write_node(q, 0, "", &names, &mut out);
    let _ = writeln!(
        out,
        "\nTable 2's situations: the paper's choice and the learned greedy one (with its mirror image)\n"
    );
    for line in table_2(q) {
        let _ = writeln!(out, "{line}");
    }
    out
}

/// The lines of a run's summary: the tree's size and Table 2.
pub fn summary(q: &RelationalQ) -> Vec<String> {
    let mut lines = vec![format!(
        "relational-q tree: {} leaves after {} targets (rules.txt); Table 2's situations:",
        q.tree.leaves, q.steps
    )];
    lines.extend(table_2(q));
    lines
}

/// Table 2 next to the learned choices, a line each (and a header).
pub fn table_2(q: &RelationalQ) -> Vec<String> {
    let mut out = vec![format!(
        "{:<28} {:<13} {:<34} {:<28} learned",
        "left front right", "paper", "learned", "mirror"
    )];
    for (levels, paper) in TABLE_2 {
        let mirror = [levels[2], levels[1], levels[0]];
        let cell = |l: [Level; 3]| {
            let best = q.best(state_of_levels(l));
            match best.len() {
                1 => action_words(best[0]),
                n if n == ACTIONS => format!("no preference ({n} tied)"),
                n if n <= SHOWN_TIES => best
                    .iter()
                    .map(|&a| action_words(a))
                    .collect::<Vec<_>>()
                    .join(" | "),
                n => format!("{} +{} tied", action_words(best[0]), n - 1),
            }
        };
        let words = |l: [Level; 3]| l.map(|x| x.name()).join(" ");
        out.push(format!(
            "{:<28} {:<13} {:<34} {:<28} {}",
            words(levels),
            paper,
            cell(levels),
            words(mirror),
            cell(mirror)
        ));
    }
    out
}
