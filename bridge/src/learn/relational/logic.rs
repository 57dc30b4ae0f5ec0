//! The logic the tree's tests are written in: constants, variables, literals and Horn rules, with a
//! small parser for the Prolog-like text of an experiment file's background knowledge
//! (`opposite_action_to_sensor(S, A) :- is_left_sensor(S), turn(A, right).`).
//!
//! Names starting with a lower-case letter or a digit are constants, names starting with an upper-case
//! letter or `_` are variables. Constants are interned in [`Symbols`], so a term is two words and a
//! comparison is an integer comparison.

use serde::{Deserialize, Serialize};
use std::collections::HashMap;
use std::fmt;

/// Longest text of one fact, rule or test accepted (bounds what a file can make the parser hold).
pub const MAX_TEXT: usize = 512;
/// Most arguments of one literal.
pub const MAX_ARITY: usize = 8;
/// Most literals in one rule body or one conjunction.
pub const MAX_BODY: usize = 16;

/// An interned constant or predicate name.
pub type Sym = u32;

/// Interned names.
#[derive(Debug, Clone, Default)]
pub struct Symbols {
    names: Vec<String>,
    index: HashMap<String, Sym>,
}

impl Symbols {
    /// The symbol of `name`, interning it if new.
    pub fn intern(&mut self, name: &str) -> Sym {
        if let Some(&s) = self.index.get(name) {
            return s;
        }
        let s = Sym::try_from(self.names.len()).unwrap_or(Sym::MAX);
        self.names.push(name.to_string());
        self.index.insert(name.to_string(), s);
        s
    }

    /// The symbol of `name`, if interned.
    pub fn get(&self, name: &str) -> Option<Sym> {
        self.index.get(name).copied()
    }

    /// The name of `sym` (`?` for a symbol this table did not make).
    pub fn name(&self, sym: Sym) -> &str {
        self.names.get(sym as usize).map_or("?", String::as_str)
    }
}

/// A term: a constant or a variable (numbered within its rule or query).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum Term {
    /// A constant.
    Const(Sym),
    /// A variable, numbered from 0 within its clause or query.
    Var(u16),
}

/// `pred(args...)`.
#[derive(Debug, Clone, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub struct Literal {
    /// The predicate's name.
    pub pred: Sym,
    /// The arguments.
    pub args: Vec<Term>,
}

/// `head :- body` (a fact when the body is empty and the head ground).
#[derive(Debug, Clone, PartialEq)]
pub struct Rule {
    /// The head.
    pub head: Literal,
    /// The body, solved left to right.
    pub body: Vec<Literal>,
    /// Number of distinct variables in the rule.
    pub vars: u16,
}

/// What the parser refuses.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[non_exhaustive]
pub enum ParseError {
    /// Longer than [`MAX_TEXT`], more arguments than [`MAX_ARITY`] or more literals than [`MAX_BODY`].
    #[error("too long: {0}")]
    TooLong(&'static str),
    /// Not the syntax of a literal, rule or conjunction.
    #[error("expected {expected} at byte {at}")]
    Syntax {
        /// What was expected.
        expected: &'static str,
        /// Where.
        at: usize,
    },
    /// A fact with a variable in it.
    #[error("a fact must be ground (no variables)")]
    NotGround,
    /// A rule whose head has a variable its body never binds.
    #[error("variable {0} of the head is not in the body")]
    UnboundHead(String),
}

/// One argument as written: a name, or a name with a mode sign (`+sensor`, `-level`, `#dir`).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct RawArg {
    /// `+`, `-`, `#` or none.
    pub sign: Option<char>,
    /// The name after the sign.
    pub name: String,
}

/// A literal as written, before names are interned.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct RawLiteral {
    /// Predicate name.
    pub pred: String,
    /// Arguments.
    pub args: Vec<RawArg>,
}

/// Whether a name (without sign) is a variable.
pub fn is_variable(name: &str) -> bool {
    name.starts_with(|c: char| c.is_ascii_uppercase() || c == '_')
}

struct Lexer<'a> {
    text: &'a [u8],
    at: usize,
}

impl Lexer<'_> {
    fn skip_space(&mut self) {
        while self.text.get(self.at).is_some_and(u8::is_ascii_whitespace) {
            self.at += 1;
        }
    }

    fn peek(&mut self) -> Option<u8> {
        self.skip_space();
        self.text.get(self.at).copied()
    }

    fn eat(&mut self, byte: u8) -> bool {
        if self.peek() == Some(byte) {
            self.at += 1;
            true
        } else {
            false
        }
    }

    fn expect(&mut self, byte: u8, expected: &'static str) -> Result<(), ParseError> {
        if self.eat(byte) {
            Ok(())
        } else {
            Err(ParseError::Syntax {
                expected,
                at: self.at,
            })
        }
    }

    fn name(&mut self) -> Result<String, ParseError> {
        self.skip_space();
        let start = self.at;
        while self
            .text
            .get(self.at)
            .is_some_and(|b| b.is_ascii_alphanumeric() || *b == b'_')
        {
            self.at += 1;
        }
        if start == self.at {
            return Err(ParseError::Syntax {
                expected: "a name",
                at: start,
            });
        }
        Ok(String::from_utf8_lossy(&self.text[start..self.at]).into_owned())
    }

    fn literal(&mut self) -> Result<RawLiteral, ParseError> {
        let pred = self.name()?;
        if is_variable(&pred) {
            return Err(ParseError::Syntax {
                expected: "a predicate name (lower case)",
                at: self.at,
            });
        }
        let mut args = Vec::new();
        if self.eat(b'(') {
            loop {
                let sign = match self.peek() {
                    Some(c @ (b'+' | b'-' | b'#')) => {
                        self.at += 1;
                        Some(char::from(c))
                    }
                    _ => None,
                };
                let name = self.name()?;
                args.push(RawArg { sign, name });
                if args.len() > MAX_ARITY {
                    return Err(ParseError::TooLong("more than 8 arguments"));
                }
                if self.eat(b')') {
                    break;
                }
                self.expect(b',', "`,` or `)`")?;
            }
        }
        Ok(RawLiteral { pred, args })
    }

    fn conjunction(&mut self) -> Result<Vec<RawLiteral>, ParseError> {
        let mut lits = vec![self.literal()?];
        while self.eat(b',') {
            lits.push(self.literal()?);
            if lits.len() > MAX_BODY {
                return Err(ParseError::TooLong("more than 16 literals"));
            }
        }
        Ok(lits)
    }

    fn end(&mut self) -> Result<(), ParseError> {
        self.eat(b'.');
        match self.peek() {
            None => Ok(()),
            Some(_) => Err(ParseError::Syntax {
                expected: "the end",
                at: self.at,
            }),
        }
    }
}

fn lexer(text: &str) -> Result<Lexer<'_>, ParseError> {
    if text.len() > MAX_TEXT {
        return Err(ParseError::TooLong("more than 512 bytes"));
    }
    Ok(Lexer {
        text: text.as_bytes(),
        at: 0,
    })
}

/// Parse `lit, lit, ...` (an optional final `.`), mode signs allowed.
pub fn parse_conjunction(text: &str) -> Result<Vec<RawLiteral>, ParseError> {
    let mut lx = lexer(text)?;
    let lits = lx.conjunction()?;
    lx.end()?;
    Ok(lits)
}

/// Parse `head :- body.` or a fact `head.`, interning its names; variables are numbered in order of
/// appearance.
pub fn parse_rule(text: &str, symbols: &mut Symbols) -> Result<Rule, ParseError> {
    let mut lx = lexer(text)?;
    let head = lx.literal()?;
    let body = if lx.eat(b':') {
        lx.expect(b'-', "`:-`")?;
        lx.conjunction()?
    } else {
        Vec::new()
    };
    lx.end()?;
    fn intern(
        lit: &RawLiteral,
        symbols: &mut Symbols,
        vars: &mut Vec<String>,
    ) -> Result<Literal, ParseError> {
        let mut args = Vec::with_capacity(lit.args.len());
        for arg in &lit.args {
            if arg.sign.is_some() {
                return Err(ParseError::Syntax {
                    expected: "no mode sign in a rule",
                    at: 0,
                });
            }
            args.push(if is_variable(&arg.name) {
                let i = vars.iter().position(|v| *v == arg.name).unwrap_or_else(|| {
                    vars.push(arg.name.clone());
                    vars.len() - 1
                });
                Term::Var(i as u16)
            } else {
                Term::Const(symbols.intern(&arg.name))
            });
        }
        Ok(Literal {
            pred: symbols.intern(&lit.pred),
            args,
        })
    }
    let mut vars: Vec<String> = Vec::new();
    let body_lits = body
        .iter()
        .map(|l| intern(l, symbols, &mut vars))
        .collect::<Result<Vec<_>, _>>()?;
    let body_vars = vars.len();
    let head_lit = intern(&head, symbols, &mut vars)?;
    if body.is_empty() && !vars.is_empty() {
        return Err(ParseError::NotGround);
    }
    if let Some(v) = vars.get(body_vars..).and_then(|new| new.first()) {
        return Err(ParseError::UnboundHead(v.clone()));
    }
    Ok(Rule {
        head: head_lit,
        body: body_lits,
        vars: vars.len() as u16,
    })
}

/// A literal written with its variables named as in a query (`V0`, `V1`...) unless `names` gives them.
#[derive(Debug)]
pub struct Show<'a> {
    /// The literals.
    pub lits: &'a [Literal],
    /// The names of constants and predicates.
    pub symbols: &'a Symbols,
    /// Names of the variables by number.
    pub names: &'a [String],
}

impl fmt::Display for Show<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        for (i, lit) in self.lits.iter().enumerate() {
            if i > 0 {
                f.write_str(", ")?;
            }
            f.write_str(self.symbols.name(lit.pred))?;
            if !lit.args.is_empty() {
                f.write_str("(")?;
                for (j, arg) in lit.args.iter().enumerate() {
                    if j > 0 {
                        f.write_str(", ")?;
                    }
                    match *arg {
                        Term::Const(s) => f.write_str(self.symbols.name(s))?,
                        Term::Var(v) => match self.names.get(v as usize) {
                            Some(n) => f.write_str(n)?,
                            None => write!(f, "V{v}")?,
                        },
                    }
                }
                f.write_str(")")?;
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rules_facts_and_conjunctions_parse_and_bad_text_is_refused() {
        let mut s = Symbols::default();
        let r = parse_rule("opposite(S, A) :- is_left(S), turn(A, right).", &mut s).unwrap();
        assert_eq!(r.vars, 2);
        assert_eq!(r.body.len(), 2);
        assert_eq!(r.head.args, vec![Term::Var(0), Term::Var(1)]);
        let fact = parse_rule("is_left(left_pair)", &mut s).unwrap();
        assert!(fact.body.is_empty());
        assert_eq!(
            parse_rule("is_left(X).", &mut s),
            Err(ParseError::NotGround)
        );
        assert!(matches!(
            parse_rule("p(X, Y) :- q(X).", &mut s),
            Err(ParseError::UnboundHead(_))
        ));
        assert!(matches!(
            parse_rule("p(a", &mut s),
            Err(ParseError::Syntax { .. })
        ));
        assert!(matches!(
            parse_rule("X(a)", &mut s),
            Err(ParseError::Syntax { .. })
        ));
        assert!(matches!(
            parse_rule("p(a) q", &mut s),
            Err(ParseError::Syntax { .. })
        ));
        assert!(matches!(
            parse_rule(&"p".repeat(600), &mut s),
            Err(ParseError::TooLong(_))
        ));
        let c = parse_conjunction("level(#sensor, L), at_least(L, #level)").unwrap();
        assert_eq!(c.len(), 2);
        assert_eq!(
            c[0].args[0],
            RawArg {
                sign: Some('#'),
                name: "sensor".into()
            }
        );
        assert_eq!(
            c[1].args[0],
            RawArg {
                sign: None,
                name: "L".into()
            }
        );
    }
}
