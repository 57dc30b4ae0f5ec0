//! What the relational learner knows of the e-puck (004, section 4): the facts an observation and an
//! action make, decoded from the world's packed state index by the world's own
//! [`unpack`](tether_emulator::world::epuck::perception::unpack) and action table
//! ([`EPuckEnv::motors_for`]), so the learner sees perceptions and motor speeds, never registers.
//!
//! An example (a state and an action) is
//! * `level(P, L)` for each sensor pair `P` in `left_pair`, `front_pair`, `right_pair` and its Table 1
//!   level `L` (`nowhere` .. `crashed`), and `action(A)` for the action `A` (`a_p300_m500`: left
//!   motor +300, right -500),
//!
//! and every example shares the vocabulary's own facts: `at_least(L, M)` (level `L` is `M` or nearer),
//! `left_motor(A, V)`, `right_motor(A, V)`, `turn(A, D)` (`left`, `right` or `straight`: which way the
//! robot turns, towards the slower wheel), `drive(A, K)` (`forward`, `backward`, or `spin` when the
//! wheels turn opposite ways) and `rate(A, R)` (`none`, `slow` up to 300 steps/s of difference, `sharp`).

use super::engine::Fact;
use super::logic::{Sym, Symbols};
use tether_emulator::world::epuck::perception::unpack;
use tether_emulator::world::epuck::{ACTIONS, EPuckEnv, LEVELS, Level, MOTOR_CHOICES, STATES};

/// The sensor pairs' constants, in the world's group order (left, front, right).
pub const PAIRS: [&str; 3] = ["left_pair", "front_pair", "right_pair"];
/// Largest wheel-speed difference (steps/s) of a slow turn.
const SLOW_TURN: f64 = 300.0;

/// The vocabulary's type declarations.
pub const TYPES: &str = "level(sensor, level), at_least(level, level), action(action), \
     left_motor(action, speed), right_motor(action, speed), turn(action, dir), drive(action, kind), \
     rate(action, rate)";

/// The e-puck's facts as symbols, made once.
#[derive(Debug, Clone)]
pub struct Vocabulary {
    level: Sym,
    action: Sym,
    pairs: [Sym; 3],
    levels: [Sym; LEVELS],
    actions: Vec<Sym>,
}

/// A motor speed's constant: `p300`, `m500`.
fn speed_name(v: f64) -> String {
    let sign = if v < 0.0 { 'm' } else { 'p' };
    format!("{sign}{}", v.abs().round() as i64)
}

/// An action's constant: `a_p300_m500`.
pub fn action_constant(action: usize) -> Option<String> {
    let (l, r) = EPuckEnv::motors_for(action)?;
    Some(format!("a_{}_{}", speed_name(l), speed_name(r)))
}

/// Which way, how and how sharply an action turns.
fn motion(l: f64, r: f64) -> (&'static str, &'static str, &'static str) {
    let turn = if l > r {
        "right"
    } else if l < r {
        "left"
    } else {
        "straight"
    };
    let drive = if l > 0.0 && r > 0.0 {
        "forward"
    } else if l < 0.0 && r < 0.0 {
        "backward"
    } else {
        "spin"
    };
    let diff = (l - r).abs();
    let rate = if diff == 0.0 {
        "none"
    } else if diff <= SLOW_TURN {
        "slow"
    } else {
        "sharp"
    };
    (turn, drive, rate)
}

/// The paper's words for an action (Table 2's motor column) and its speeds: `SLOWLY RIGHT (300, 200)`.
pub fn action_words(action: usize) -> String {
    let Some((l, r)) = EPuckEnv::motors_for(action) else {
        return format!("action {action}?");
    };
    let (turn, drive, rate) = motion(l, r);
    let side = turn.to_uppercase();
    let words = match (drive, turn, rate) {
        ("forward", "straight", _) => "FORWARD".to_string(),
        ("backward", "straight", _) => "BACKWARD".to_string(),
        ("forward", _, "slow") => format!("SLOWLY {side}"),
        ("forward", _, _) => side,
        ("backward", _, _) => format!("BACK {side}"),
        _ => format!("SPIN {side}"),
    };
    format!("{words} ({l}, {r})")
}

impl Vocabulary {
    /// Intern the vocabulary's names and return it with its shared facts.
    pub fn new(symbols: &mut Symbols) -> (Self, Vec<Fact>) {
        let level = symbols.intern("level");
        let action = symbols.intern("action");
        let pairs = PAIRS.map(|p| symbols.intern(p));
        let levels = Level::ALL.map(|l| symbols.intern(&l.name().to_lowercase()));
        let mut shared = Vec::new();
        let at_least = symbols.intern("at_least");
        for (i, &hi) in levels.iter().enumerate() {
            for &lo in &levels[..=i] {
                shared.push((at_least, vec![hi, lo]));
            }
        }
        let preds =
            ["left_motor", "right_motor", "turn", "drive", "rate"].map(|p| symbols.intern(p));
        let mut actions = Vec::with_capacity(ACTIONS);
        for a in 0..ACTIONS {
            let (l, r) = EPuckEnv::motors_for(a).unwrap_or_default();
            let name = symbols.intern(&action_constant(a).unwrap_or_default());
            actions.push(name);
            let (turn, drive, rate) = motion(l, r);
            let values = [
                speed_name(l),
                speed_name(r),
                turn.into(),
                drive.into(),
                rate.into(),
            ];
            for (p, v) in preds.iter().zip(values) {
                shared.push((*p, vec![name, symbols.intern(&v)]));
            }
        }
        (
            Self {
                level,
                action,
                pairs,
                levels,
                actions,
            },
            shared,
        )
    }

    /// Every fact an example can have (to tell the language each type's constants).
    pub fn every_example_fact(&self) -> Vec<Fact> {
        let mut out: Vec<Fact> = self
            .pairs
            .iter()
            .flat_map(|&p| self.levels.iter().map(move |&l| (self.level, vec![p, l])))
            .collect();
        out.extend(self.actions.iter().map(|&a| (self.action, vec![a])));
        out
    }

    /// The facts of `state` (the world's packed perception index) and `action`.
    pub fn example(&self, state: usize, action: usize) -> Option<Vec<Fact>> {
        let levels = unpack(state)?;
        let a = *self.actions.get(action)?;
        let mut facts: Vec<Fact> = levels
            .iter()
            .zip(self.pairs)
            .map(|(l, p)| (self.level, vec![p, self.levels[l.index()]]))
            .collect();
        facts.push((self.action, vec![a]));
        Some(facts)
    }

    /// The shape the vocabulary describes: (states, actions).
    pub fn shape() -> (usize, usize) {
        (STATES, ACTIONS)
    }

    /// The number of motor choices per wheel.
    pub fn motor_choices() -> usize {
        MOTOR_CHOICES.len()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn examples_decode_the_worlds_state_index_and_actions() {
        let mut s = Symbols::default();
        let (v, shared) = Vocabulary::new(&mut s);
        // 28 at_least facts, 5 per action.
        assert_eq!(shared.len(), 28 + 5 * ACTIONS);
        // left NEAR, front NOWHERE, right FEEL, action (300, -500).
        let state =
            (Level::Near.index() * LEVELS + Level::Nowhere.index()) * LEVELS + Level::Feel.index();
        let action = 3 * Vocabulary::motor_choices();
        let facts = v.example(state, action).unwrap();
        let text: Vec<String> = facts
            .iter()
            .map(|(p, a)| format!("{}({})", s.name(*p), s.name(a[0])))
            .collect();
        assert_eq!(
            text,
            [
                "level(left_pair)",
                "level(front_pair)",
                "level(right_pair)",
                "action(a_p300_m500)"
            ]
        );
        assert_eq!(s.name(facts[0].1[1]), "near");
        assert_eq!(s.name(facts[2].1[1]), "feel");
        assert_eq!(action_words(action), "SPIN RIGHT (300, -500)");
        assert_eq!(action_words(3 * 5 + 2), "SLOWLY RIGHT (300, 200)");
        assert_eq!(action_words(24), "FORWARD (500, 500)");
        assert!(v.example(STATES, 0).is_none());
        assert!(v.example(0, ACTIONS).is_none());
    }
}
