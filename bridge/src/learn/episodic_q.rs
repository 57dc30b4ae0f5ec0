//! Q-learning with updates applied backwards from the end of each episode: the scheme of Figure 3 of
//! 004_97e26140aa8600e7.txt ("updates are carried out on the end of episode", `for j = i - 1 to 0`).
//!
//! During an episode the learner only records its transitions; at [`Learner::end_episode`] it applies
//! the ordinary Q-learning update to them from the last back to the first, so a reward (or a crash) at
//! the end reaches the episode's first state in one pass instead of one step per episode. With
//! `alpha = 1` the update is the figure's `Q(s_j, a_j) = r_j + gamma max Q(s_{j+1}, a')`. Action
//! selection (epsilon-greedy or Boltzmann, on a schedule counted in learned transitions) is
//! [`QLearner`]'s. An episode longer than `max_buffer` is applied in chunks as the buffer fills, so
//! memory stays bounded for a task that never ends.

use crate::learn::saved;
use super::q::{Exploration, QConfig, QLearner};
use super::{LearnError, Learner, QTable, Transition, check_bounds};
use serde::{Deserialize, Serialize};

/// Parameters, as in the experiment file (`[learner] name = "episodic-q"`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EpisodicQConfig {
    /// Learning rate alpha in (0, 1].
    pub alpha: f64,
    /// Discount gamma in [0, 1].
    pub gamma: f64,
    /// Initial value of every cell.
    #[serde(default)]
    pub init: f64,
    /// Exploration policy.
    pub exploration: Exploration,
    /// Transitions held before they are applied even though the episode goes on (at least 1).
    #[serde(default = "max_buffer_default")]
    pub max_buffer: usize,
}

fn max_buffer_default() -> usize {
    DEFAULT_MAX_BUFFER
}

/// Default of [`EpisodicQConfig::max_buffer`]: longer than any episode of the worlds here.
pub const DEFAULT_MAX_BUFFER: usize = 100_000;

const NAME: &str = "episodic-q";

/// One recorded step: (state, action, reward, next state, terminal).
type Recorded = (usize, usize, f64, usize, bool);

#[derive(Serialize, Deserialize)]
struct Saved {
    learner: String,
    max_buffer: usize,
    buffer: Vec<Recorded>,
    q: serde_json::Value,
}

/// Q-learning updated backwards at the end of each episode.
#[derive(Debug, Clone)]
pub struct EpisodicQ {
    q: QLearner,
    buffer: Vec<Recorded>,
    max_buffer: usize,
}

impl EpisodicQ {
    /// A learner for `states` x `actions`; `seed` drives its exploration.
    pub fn new(
        states: usize,
        actions: usize,
        config: EpisodicQConfig,
        seed: u64,
    ) -> Result<Self, LearnError> {
        if config.max_buffer == 0 {
            return Err(LearnError::BadParameter {
                name: "max_buffer",
                value: 0.0,
                why: "the buffer must hold at least one transition",
            });
        }
        let inner = QConfig {
            alpha: config.alpha,
            gamma: config.gamma,
            init: config.init,
            exploration: config.exploration,
        };
        Ok(Self {
            q: QLearner::new(states, actions, inner, seed)?,
            buffer: Vec::new(),
            max_buffer: config.max_buffer,
        })
    }

    /// Transitions recorded and not yet applied.
    pub fn pending(&self) -> usize {
        self.buffer.len()
    }

    /// Apply the recorded transitions, last first, and empty the buffer.
    fn flush(&mut self) -> Result<(), LearnError> {
        for (state, action, reward, next_state, terminal) in self.buffer.drain(..).rev() {
            self.q.learn(&Transition {
                state,
                action,
                reward,
                next_state,
                terminal,
            })?;
        }
        Ok(())
    }
}

impl Learner for EpisodicQ {
    fn name(&self) -> &'static str {
        NAME
    }
    fn shape(&self) -> (usize, usize) {
        self.q.shape()
    }
    fn select(&mut self, state: usize) -> Result<usize, LearnError> {
        self.q.select(state)
    }
    fn greedy(&self, state: usize) -> Result<usize, LearnError> {
        self.q.greedy(state)
    }
    fn learn(&mut self, t: &Transition) -> Result<(), LearnError> {
        // Checked now, so that a bad transition is refused where it is given, not at the episode's end.
        crate::learn::check_transition(self.shape(), t)?;
        self.buffer
            .push((t.state, t.action, t.reward, t.next_state, t.terminal));
        if self.buffer.len() >= self.max_buffer {
            self.flush()
        } else {
            Ok(())
        }
    }
    fn end_episode(&mut self) -> Result<(), LearnError> {
        self.flush()
    }
    fn save(&self) -> Result<serde_json::Value, LearnError> {
        let saved = Saved {
            learner: NAME.into(),
            max_buffer: self.max_buffer,
            buffer: self.buffer.clone(),
            q: self.q.save()?,
        };
        saved::encode(NAME, &saved)
    }
    fn load(&mut self, saved: &serde_json::Value) -> Result<(), LearnError> {
        let bad = saved::bad_save(NAME);
        let s: Saved = saved::decode(NAME, saved)?;
        if s.max_buffer == 0 || s.buffer.len() > s.max_buffer {
            return Err(bad(format!(
                "its buffer holds {} of at most {}",
                s.buffer.len(),
                s.max_buffer
            )));
        }
        let shape = self.shape();
        for &(state, action, reward, next, _) in &s.buffer {
            check_bounds(shape, state, Some(action)).map_err(|e| bad(e.to_string()))?;
            check_bounds(shape, next, None).map_err(|e| bad(e.to_string()))?;
            if !reward.is_finite() {
                return Err(bad("a recorded reward is not finite".into()));
            }
        }
        let mut q = self.q.clone();
        q.load(&s.q).map_err(|e| bad(e.to_string()))?;
        self.q = q;
        self.buffer = s.buffer;
        self.max_buffer = s.max_buffer;
        Ok(())
    }
    fn table(&self) -> Option<QTable> {
        self.q.table()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::learn::Schedule;

    fn config(alpha: f64) -> EpisodicQConfig {
        EpisodicQConfig {
            alpha,
            gamma: 0.5,
            init: 0.0,
            exploration: Exploration::EpsilonGreedy {
                epsilon: Schedule::Constant { value: 0.0 },
            },
            max_buffer: DEFAULT_MAX_BUFFER,
        }
    }

    fn chain(learner: &mut EpisodicQ) {
        // A chain 0 -> 1 -> 2 -> 3 (terminal) with reward 1 only on the last step.
        for s in 0..3 {
            let t = Transition {
                state: s,
                action: 0,
                reward: if s == 2 { 1.0 } else { 0.0 },
                next_state: s + 1,
                terminal: s == 2,
            };
            learner.learn(&t).unwrap();
        }
    }

    #[test]
    fn one_backward_pass_carries_the_final_reward_to_the_first_state() {
        let mut q = EpisodicQ::new(4, 2, config(1.0), 1).unwrap();
        chain(&mut q);
        // Nothing is learned until the episode ends.
        assert_eq!(q.pending(), 3);
        assert_eq!(q.table().unwrap().get(2, 0), 0.0);
        q.end_episode().unwrap();
        let table = q.table().unwrap();
        // Figure 3's rule with alpha = 1: Q(s_j) = r_j + gamma max Q(s_{j+1}).
        assert_eq!(
            (table.get(2, 0), table.get(1, 0), table.get(0, 0)),
            (1.0, 0.5, 0.25)
        );
        // Forward (step-by-step) Q-learning would have reached only the last state after one episode.
        let mut forward = QLearner::new(
            4,
            2,
            QConfig {
                alpha: 1.0,
                gamma: 0.5,
                init: 0.0,
                exploration: config(1.0).exploration,
            },
            1,
        )
        .unwrap();
        for s in 0..3 {
            forward
                .learn(&Transition {
                    state: s,
                    action: 0,
                    reward: if s == 2 { 1.0 } else { 0.0 },
                    next_state: s + 1,
                    terminal: s == 2,
                })
                .unwrap();
        }
        assert_eq!(forward.table().unwrap().get(0, 0), 0.0);
    }

    #[test]
    fn bad_input_is_refused_and_the_buffer_is_bounded_and_saved() {
        assert!(
            EpisodicQ::new(
                4,
                2,
                EpisodicQConfig {
                    max_buffer: 0,
                    ..config(0.5)
                },
                1
            )
            .is_err()
        );
        let mut q = EpisodicQ::new(
            4,
            2,
            EpisodicQConfig {
                max_buffer: 2,
                ..config(1.0)
            },
            1,
        )
        .unwrap();
        let bad = Transition {
            state: 9,
            action: 0,
            reward: 0.0,
            next_state: 0,
            terminal: false,
        };
        assert!(matches!(q.learn(&bad), Err(LearnError::BadState { .. })));
        let nan = Transition {
            state: 0,
            action: 0,
            reward: f64::NAN,
            next_state: 0,
            terminal: false,
        };
        assert!(q.learn(&nan).is_err());
        chain(&mut q);
        // Two were applied when the buffer filled; the third waits.
        assert_eq!(q.pending(), 1);
        let saved = q.save().unwrap();
        let mut other = EpisodicQ::new(4, 2, config(1.0), 7).unwrap();
        other.load(&saved).unwrap();
        assert_eq!(other.pending(), 1);
        other.end_episode().unwrap();
        q.end_episode().unwrap();
        assert_eq!(other.table(), q.table());
        let mut wrong = EpisodicQ::new(5, 2, config(1.0), 7).unwrap();
        assert!(wrong.load(&saved).is_err());
    }
}
