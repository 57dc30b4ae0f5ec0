//! The language bias: which tests a leaf may try, as TILDE's `rmode` declarations give it.
//!
//! A mode is a conjunction template; its arguments are
//! * `#type`: every constant of that type in turn (one candidate test each),
//! * `+type`: every variable of that type the leaf's query already binds (the root binds `A`, the
//!   action), so a test can go on talking about a sensor an earlier test found,
//! * an upper-case name: a new variable, shared within the template and, once the test is in the tree,
//!   with every test below it on its yes branch (its type comes from the predicate's declaration),
//! * a lower-case name: that constant.
//!
//! Types are declared per predicate (`level(sensor, level)`), and the constants of a type are those the
//! vocabulary and the background knowledge name in that position.

use super::logic::{
    Literal, ParseError, RawLiteral, Sym, Symbols, Term, is_variable, parse_conjunction,
};
use serde::{Deserialize, Serialize};
use std::collections::HashMap;

/// Most candidate tests one leaf keeps (what a mode with many `#` arguments can make).
pub const MAX_CANDIDATES: usize = 512;

/// A typed variable of a query: (number, type).
pub type TypedVar = (u16, Sym);

/// A test a leaf may split on.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Candidate {
    /// The conjunction added to the leaf's query.
    pub lits: Vec<Literal>,
    /// Variables it introduces, with their types.
    pub new_vars: Vec<TypedVar>,
}

/// Declared types and their constants, and the modes.
#[derive(Debug, Clone, Default)]
pub struct Language {
    types: HashMap<Sym, Vec<Sym>>,
    constants: HashMap<Sym, Vec<Sym>>,
    modes: Vec<Vec<RawLiteral>>,
}

/// What a type or mode declaration gets wrong.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[non_exhaustive]
pub enum LanguageError {
    /// The text does not parse.
    #[error(transparent)]
    Parse(#[from] ParseError),
    /// A mode uses a predicate no type declaration gives.
    #[error("predicate {0} has no type declaration (add it to `types`)")]
    Untyped(String),
    /// A mode calls a predicate with another number of arguments than its declaration.
    #[error("predicate {0} is declared with another number of arguments")]
    Arity(String),
    /// A type declaration repeats a predicate with other types.
    #[error("predicate {0} is declared twice with different types")]
    Redeclared(String),
}

impl Language {
    /// Declare `pred(type, ...)`.
    pub fn declare(&mut self, text: &str, symbols: &mut Symbols) -> Result<(), LanguageError> {
        for lit in parse_conjunction(text)? {
            let pred = symbols.intern(&lit.pred);
            let types: Vec<Sym> = lit.args.iter().map(|a| symbols.intern(&a.name)).collect();
            match self.types.get(&pred) {
                Some(old) if *old != types => return Err(LanguageError::Redeclared(lit.pred)),
                _ => {
                    self.types.insert(pred, types);
                }
            }
        }
        Ok(())
    }

    /// Record the constants of a ground fact under its predicate's argument types.
    pub fn note_fact(&mut self, pred: Sym, args: &[Sym]) {
        let Some(types) = self.types.get(&pred) else {
            return;
        };
        for (ty, c) in types.iter().zip(args) {
            let known = self.constants.entry(*ty).or_default();
            if !known.contains(c) {
                known.push(*c);
            }
        }
    }

    /// Add a mode (checked against the declarations now, so a bad file fails at load time).
    pub fn add_mode(&mut self, text: &str, symbols: &mut Symbols) -> Result<(), LanguageError> {
        let lits = parse_conjunction(text)?;
        for lit in &lits {
            let pred = symbols.intern(&lit.pred);
            let types = self
                .types
                .get(&pred)
                .ok_or_else(|| LanguageError::Untyped(lit.pred.clone()))?;
            if types.len() != lit.args.len() {
                return Err(LanguageError::Arity(lit.pred.clone()));
            }
            for arg in &lit.args {
                if arg.sign.is_some() {
                    symbols.intern(&arg.name);
                }
            }
        }
        self.modes.push(lits);
        Ok(())
    }

    /// Every candidate test for a leaf whose query binds `vars` and uses variables `0..next_var`.
    pub fn candidates(
        &self,
        vars: &[TypedVar],
        next_var: u16,
        symbols: &Symbols,
    ) -> Vec<Candidate> {
        let mut out = Vec::new();
        for mode in &self.modes {
            self.expand(mode, vars, next_var, symbols, &mut out);
            if out.len() >= MAX_CANDIDATES {
                out.truncate(MAX_CANDIDATES);
                break;
            }
        }
        out
    }

    fn expand(
        &self,
        mode: &[RawLiteral],
        vars: &[TypedVar],
        next_var: u16,
        symbols: &Symbols,
        out: &mut Vec<Candidate>,
    ) {
        // The argument positions, and for each the terms it may take.
        let mut choices: Vec<Vec<Term>> = Vec::new();
        let mut locals: Vec<(String, u16, Sym)> = Vec::new();
        let mut fresh = next_var;
        for lit in mode {
            let Some(types) = symbols.get(&lit.pred).and_then(|p| self.types.get(&p)) else {
                return;
            };
            for (arg, &ty) in lit.args.iter().zip(types) {
                let terms: Vec<Term> = match arg.sign {
                    Some('#') => {
                        let t = symbols.get(&arg.name).unwrap_or(ty);
                        self.constants
                            .get(&t)
                            .into_iter()
                            .flatten()
                            .map(|&c| Term::Const(c))
                            .collect()
                    }
                    Some('+') => {
                        let t = symbols.get(&arg.name).unwrap_or(ty);
                        vars.iter()
                            .filter(|v| v.1 == t)
                            .map(|v| Term::Var(v.0))
                            .collect()
                    }
                    Some(_) => {
                        // `-type`: a new variable each time it is written.
                        let v = fresh;
                        fresh = fresh.saturating_add(1);
                        locals.push((String::new(), v, ty));
                        vec![Term::Var(v)]
                    }
                    None if is_variable(&arg.name) => {
                        let v = match locals.iter().find(|l| !l.0.is_empty() && l.0 == arg.name) {
                            Some(l) => l.1,
                            None => {
                                let v = fresh;
                                fresh = fresh.saturating_add(1);
                                locals.push((arg.name.clone(), v, ty));
                                v
                            }
                        };
                        vec![Term::Var(v)]
                    }
                    None => match symbols.get(&arg.name) {
                        Some(c) => vec![Term::Const(c)],
                        None => return,
                    },
                };
                if terms.is_empty() {
                    return;
                }
                choices.push(terms);
            }
        }
        let new_vars: Vec<TypedVar> = locals.iter().map(|l| (l.1, l.2)).collect();
        let mut pick = vec![0usize; choices.len()];
        loop {
            let mut k = 0;
            let lits = mode
                .iter()
                .map(|lit| Literal {
                    pred: symbols.get(&lit.pred).unwrap_or(Sym::MAX),
                    args: lit
                        .args
                        .iter()
                        .map(|_| {
                            let t = choices[k][pick[k]];
                            k += 1;
                            t
                        })
                        .collect(),
                })
                .collect();
            out.push(Candidate {
                lits,
                new_vars: new_vars.clone(),
            });
            if out.len() >= MAX_CANDIDATES {
                return;
            }
            // Next combination (odometer order).
            let mut i = choices.len();
            loop {
                if i == 0 {
                    return;
                }
                i -= 1;
                pick[i] += 1;
                if pick[i] < choices[i].len() {
                    break;
                }
                pick[i] = 0;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn modes_expand_constants_bound_variables_and_new_ones() {
        let mut s = Symbols::default();
        let mut lang = Language::default();
        lang.declare(
            "level(sensor, level), at_least(level, level), away(sensor, action)",
            &mut s,
        )
        .unwrap();
        let (level, at_least) = (s.intern("level"), s.intern("at_least"));
        for (p, l) in [("left_pair", "near"), ("right_pair", "far")] {
            let args = [s.intern(p), s.intern(l)];
            lang.note_fact(level, &args);
        }
        let near = s.intern("near");
        lang.note_fact(at_least, &[near, near]);
        lang.add_mode("level(#sensor, L), at_least(L, #level)", &mut s)
            .unwrap();
        lang.add_mode("level(S, L), at_least(L, #level), away(S, +action)", &mut s)
            .unwrap();
        assert!(matches!(
            lang.add_mode("nope(X)", &mut s),
            Err(LanguageError::Untyped(_))
        ));
        assert!(matches!(
            lang.add_mode("level(X)", &mut s),
            Err(LanguageError::Arity(_))
        ));
        let action = s.intern("action");
        let c = lang.candidates(&[(0, action)], 1, &s);
        // 2 sensors x 2 levels for the first mode, 2 levels x the one action variable for the second.
        assert_eq!(c.len(), 6);
        assert_eq!(c[0].new_vars.len(), 1);
        assert_eq!(c[0].lits[0].args[1], Term::Var(1));
        assert_eq!(c[4].lits[2].args[1], Term::Var(0));
        assert_eq!(c[4].new_vars.len(), 2);
        // Without a bound action variable the second mode makes nothing.
        assert_eq!(lang.candidates(&[], 0, &s).len(), 4);
    }
}
