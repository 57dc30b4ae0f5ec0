//! Proving a conjunction against one example: the example's own facts, the background knowledge's
//! facts and its rules (SLD resolution, depth first, left to right, with full unification so that a
//! rule can bind a variable the query left open). Only whether a proof exists is asked.
//!
//! The knowledge is non-recursive in practice; [`MAX_DEPTH`] bounds rule calls all the same, so a
//! recursive rule in a file fails a proof instead of looping.

use super::logic::{Literal, Rule, Sym, Term};
use std::collections::HashMap;

/// Deepest chain of rule calls tried in one proof.
pub const MAX_DEPTH: usize = 16;

/// A ground fact: predicate and constant arguments.
pub type Fact = (Sym, Vec<Sym>);

/// Facts and rules that hold for every example.
#[derive(Debug, Clone, Default)]
pub struct Knowledge {
    facts: HashMap<Sym, Vec<Vec<Sym>>>,
    rules: HashMap<Sym, Vec<Rule>>,
}

impl Knowledge {
    /// Add a ground fact.
    pub fn add_fact(&mut self, pred: Sym, args: Vec<Sym>) {
        self.facts.entry(pred).or_default().push(args);
    }

    /// Add a rule (a rule with an empty body and a ground head is a fact).
    pub fn add_rule(&mut self, rule: Rule) {
        if rule.body.is_empty() {
            let args = rule
                .head
                .args
                .iter()
                .filter_map(|t| match t {
                    Term::Const(c) => Some(*c),
                    Term::Var(_) => None,
                })
                .collect();
            self.add_fact(rule.head.pred, args);
        } else {
            self.rules.entry(rule.head.pred).or_default().push(rule);
        }
    }

    /// Whether a predicate has facts or rules here.
    pub fn defines(&self, pred: Sym) -> bool {
        self.facts.contains_key(&pred) || self.rules.contains_key(&pred)
    }

    /// Whether `query` (its variables numbered `0..vars`) has a proof for the example's `facts`.
    /// `vars` is raised to what the query uses, so a query of unknown origin cannot index past it.
    pub fn holds(&self, query: &[Literal], vars: usize, facts: &[Fact]) -> bool {
        let used = query
            .iter()
            .flat_map(|l| &l.args)
            .filter_map(|t| {
                if let Term::Var(v) = t {
                    Some(*v as usize + 1)
                } else {
                    None
                }
            })
            .max()
            .unwrap_or(0);
        let mut env = vec![Cell::Free; vars.max(used)];
        let goals: Vec<Goal<'_>> = query.iter().map(|lit| (lit, 0)).collect();
        let mut trail = Vec::new();
        self.solve(&goals, &mut env, &mut trail, facts, 0)
    }

    fn solve(
        &self,
        goals: &[Goal<'_>],
        env: &mut Vec<Cell>,
        trail: &mut Vec<usize>,
        example: &[Fact],
        depth: usize,
    ) -> bool {
        let Some((&(lit, base), rest)) = goals.split_first() else {
            return true;
        };
        let stored = self.facts.get(&lit.pred).into_iter().flatten();
        let own = example.iter().filter(|f| f.0 == lit.pred).map(|f| &f.1);
        for args in own.chain(stored) {
            if args.len() != lit.args.len() {
                continue;
            }
            let mark = trail.len();
            let fits = lit
                .args
                .iter()
                .zip(args)
                .all(|(t, &c)| unify(env, trail, at(*t, base), Ref::Const(c)));
            if fits && self.solve(rest, env, trail, example, depth) {
                return true;
            }
            undo(env, trail, mark);
        }
        if depth >= MAX_DEPTH {
            return false;
        }
        for rule in self.rules.get(&lit.pred).into_iter().flatten() {
            if rule.head.args.len() != lit.args.len() {
                continue;
            }
            let mark = trail.len();
            let rbase = env.len();
            env.resize(rbase + rule.vars as usize, Cell::Free);
            let fits = lit
                .args
                .iter()
                .zip(&rule.head.args)
                .all(|(g, h)| unify(env, trail, at(*g, base), at(*h, rbase)));
            if fits {
                let mut next: Vec<Goal<'_>> = rule.body.iter().map(|b| (b, rbase)).collect();
                next.extend_from_slice(rest);
                if self.solve(&next, env, trail, example, depth + 1) {
                    return true;
                }
            }
            undo(env, trail, mark);
            env.truncate(rbase);
        }
        false
    }
}

/// A literal to prove, its variables offset by a base in the environment.
type Goal<'a> = (&'a Literal, usize);

/// A variable's cell.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Cell {
    Free,
    Const(Sym),
    Ref(usize),
}

/// A term after dereferencing: a constant or an unbound cell.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Ref {
    Const(Sym),
    Var(usize),
}

fn at(t: Term, base: usize) -> Ref {
    match t {
        Term::Const(c) => Ref::Const(c),
        Term::Var(v) => Ref::Var(base + v as usize),
    }
}

fn deref(env: &[Cell], r: Ref) -> Ref {
    let mut r = r;
    while let Ref::Var(i) = r {
        match env[i] {
            Cell::Free => return r,
            Cell::Const(c) => return Ref::Const(c),
            Cell::Ref(j) => r = Ref::Var(j),
        }
    }
    r
}

fn unify(env: &mut [Cell], trail: &mut Vec<usize>, a: Ref, b: Ref) -> bool {
    match (deref(env, a), deref(env, b)) {
        (Ref::Const(x), Ref::Const(y)) => x == y,
        (Ref::Var(i), Ref::Var(j)) if i == j => true,
        (Ref::Var(i), Ref::Var(j)) => {
            env[i] = Cell::Ref(j);
            trail.push(i);
            true
        }
        (Ref::Var(i), Ref::Const(c)) | (Ref::Const(c), Ref::Var(i)) => {
            env[i] = Cell::Const(c);
            trail.push(i);
            true
        }
    }
}

fn undo(env: &mut [Cell], trail: &mut Vec<usize>, mark: usize) {
    for i in trail.drain(mark..) {
        env[i] = Cell::Free;
    }
}

#[cfg(test)]
mod tests {
    use super::super::logic::{Symbols, parse_rule};
    use super::*;

    fn query(text: &str, s: &mut Symbols) -> (Vec<Literal>, usize) {
        // A query is parsed as the body of a rule with a dummy head.
        let r = parse_rule(&format!("q :- {text}"), s).unwrap();
        (r.body, r.vars as usize)
    }

    #[test]
    fn rules_bind_open_variables_and_facts_of_the_example_count() {
        let mut s = Symbols::default();
        let mut kb = Knowledge::default();
        for text in [
            "is_left(left_pair).",
            "is_right(right_pair).",
            "turn(a1, right).",
            "turn(a2, left).",
            "away(S, A) :- is_left(S), turn(A, right).",
            "away(S, A) :- is_right(S), turn(A, left).",
            "loop(X) :- loop(X).",
        ] {
            kb.add_rule(parse_rule(text, &mut s).unwrap());
        }
        let near = s.intern("near");
        let level = s.intern("level");
        let action = s.intern("action");
        let (a1, a2) = (s.intern("a1"), s.intern("a2"));
        let right_pair = s.intern("right_pair");
        let example = |a| vec![(level, vec![right_pair, near]), (action, vec![a])];
        let (q, n) = query("action(A), level(S, near), away(S, A)", &mut s);
        // The right pair is near: turning left (a2) is away from it, turning right (a1) is not.
        assert!(kb.holds(&q, n, &example(a2)));
        assert!(!kb.holds(&q, n, &example(a1)));
        // A variable left open by the query is bound by the rule.
        let (q, n) = query("action(A), away(S, A), level(S, near)", &mut s);
        assert!(kb.holds(&q, n, &example(a2)));
        // A recursive rule fails at the depth bound rather than looping.
        let (q, n) = query("loop(x)", &mut s);
        assert!(!kb.holds(&q, n, &[]));
    }
}
