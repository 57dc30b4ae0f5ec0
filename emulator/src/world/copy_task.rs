//! The Copy task as OpenAI Gym's `Copy-v0` defined it (`gym.envs.algorithmic.copy_:CopyEnv` on
//! `TapeAlgorithmicEnv`, gym up to 0.19; the algorithmic environments were removed from gym 0.20 and
//! never joined Gymnasium). That is the environment the paper (002, section 4.2) ran: it compared the
//! learners on "toy reinforcement learning environments in OpenAI Gym", and its description of Copy,
//! frequent rewards and a goal that "becomes more difficult over time", is `Copy-v0`'s curriculum.
//!
//! A read head starts on the first symbol of an input tape of `base` = 5 symbols; the agent sees only
//! the symbol under the head (or blank, index 5, off the tape) and must write the input to an output
//! tape in order. Each action is gym's `Tuple(Discrete(2), Discrete(2), Discrete(5))` (move the head
//! left / right, write or not, which symbol), flattened here to one index
//! `(movement * 2 + write) * 5 + symbol`, 20 actions.
//!
//! Rewards: +1 for each correct symbol written; a wrong one gives -0.5 and ends the episode; the episode
//! ends when the whole target is written; after `input length + target length + 4` steps it ends with
//! -1 (replacing that step's reward). Input lengths are `min_length + uniform{0, 1, 2}`, with
//! `min_length` starting at 2 and rising by one (up to 30) whenever each of the last 10 episodes fell
//! short of the target length by at most 1: the non-stationary goal. Gym also wrapped it in a 200-step
//! `TimeLimit`, which the task's own limit (at most 2 x 32 + 4 + 1 steps) always reaches first.
//!
//! Two deliberate differences from gym's code, neither of which changes the dynamics of one instance:
//! gym kept `min_length` and the shortfall record as class variables shared by every instance (and
//! reset by each new one); here each instance has its own. The random numbers come from this
//! crate's [`Rng`], not NumPy's. Like gym's, the constructor runs one reset, so the first call to
//! [`Env::reset`] records that unplayed episode's shortfall (its total of 0 against its target's length),
//! which delays the first promotion by one episode, as in gym.

use super::env::{Env, EnvError, Observation, Step};
use crate::rng::Rng;

/// Number of distinct symbols (`CopyEnv`'s default `base`).
pub const BASE: usize = 5;
/// Observations: a symbol `0..BASE`, or [`BLANK`].
pub const OBSERVATIONS: usize = BASE + 1;
/// The observation off either end of the input tape.
pub const BLANK: usize = BASE;
/// Flattened actions: 2 movements x write or not x `BASE` symbols.
pub const ACTIONS: usize = MOVEMENTS * WRITE_CHOICES * BASE;
/// `starting_min_length`.
pub const STARTING_MIN_LENGTH: usize = 2;
/// `min_length` stops rising here.
pub const MAX_MIN_LENGTH: usize = 30;
/// The episodes remembered for promotion (`self.last`).
pub const PROMOTION_WINDOW: usize = 10;
/// `MIN_REWARD_SHORTFALL_FOR_PROMOTION`: the worst remembered shortfall that still promotes.
pub const PROMOTION_SHORTFALL: f64 = -1.0;
/// Gym's registered `max_episode_steps` for Copy-v0 (never reached before the task's own limit).
pub const REGISTERED_STEP_LIMIT: u32 = 200;

const MOVEMENTS: usize = 2;
const WRITE_CHOICES: usize = 2;
const MOVE_RIGHT: usize = 1;
/// Input lengths are `min_length + below(EXTRA_LENGTHS)`.
const EXTRA_LENGTHS: u64 = 3;
/// The task's own time limit is `input + target + TIME_SLACK` steps.
const TIME_SLACK: usize = 4;
const CORRECT_REWARD: f64 = 1.0;
const WRONG_REWARD: f64 = -0.5;
const TIMEOUT_REWARD: f64 = -1.0;

/// One flattened action, decoded.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct CopyAction {
    /// Move the read head right (else left) after writing.
    pub right: bool,
    /// Write `symbol` to the output tape.
    pub write: bool,
    /// The symbol to write (ignored when not writing).
    pub symbol: usize,
}

impl CopyAction {
    /// The flattened index of this action.
    pub fn index(self) -> usize {
        (usize::from(self.right) * WRITE_CHOICES + usize::from(self.write)) * BASE + self.symbol
    }

    /// The action with a flattened index (None outside `0..ACTIONS`).
    pub fn from_index(index: usize) -> Option<Self> {
        if index >= ACTIONS {
            return None;
        }
        let symbol = index % BASE;
        let rest = index / BASE;
        Some(Self {
            right: rest / WRITE_CHOICES == MOVE_RIGHT,
            write: rest % WRITE_CHOICES == 1,
            symbol,
        })
    }
}

/// The Copy task.
#[derive(Debug, Clone)]
pub struct CopyTask {
    rng: Rng,
    min_length: usize,
    shortfalls: Vec<f64>,
    input: Vec<usize>,
    read_head: isize,
    write_head: usize,
    time: usize,
    episode_total: f64,
    over: bool,
}

impl CopyTask {
    /// The task with gym's defaults; `seed` drives the input tapes. Runs one reset, as gym's
    /// constructor does.
    pub fn new(seed: u64) -> Self {
        let mut task = Self {
            rng: Rng::new(seed),
            min_length: STARTING_MIN_LENGTH,
            shortfalls: Vec::with_capacity(PROMOTION_WINDOW),
            input: Vec::new(),
            read_head: 0,
            write_head: 0,
            time: 0,
            episode_total: 0.0,
            over: false,
        };
        task.start_episode();
        task
    }

    /// The current `min_length` (the curriculum's level).
    pub fn min_length(&self) -> usize {
        self.min_length
    }

    /// The current input tape (which is also the target).
    pub fn input(&self) -> &[usize] {
        &self.input
    }

    /// The task's own step limit for the current episode (`time_limit`).
    pub fn time_limit(&self) -> usize {
        2 * self.input.len() + TIME_SLACK
    }

    /// `_check_levelup`: remember the episode's shortfall and promote when the last
    /// [`PROMOTION_WINDOW`] were all good enough.
    fn check_levelup(&mut self) {
        if self.shortfalls.len() == PROMOTION_WINDOW {
            self.shortfalls.remove(0);
        }
        self.shortfalls
            .push(self.episode_total - self.input.len() as f64);
        let worst = self
            .shortfalls
            .iter()
            .copied()
            .fold(f64::INFINITY, f64::min);
        if self.shortfalls.len() == PROMOTION_WINDOW
            && worst >= PROMOTION_SHORTFALL
            && self.min_length < MAX_MIN_LENGTH
        {
            self.min_length += 1;
            self.shortfalls.clear();
        }
    }

    fn start_episode(&mut self) {
        self.read_head = 0;
        self.write_head = 0;
        self.episode_total = 0.0;
        self.time = 0;
        self.over = false;
        let length = self.rng.below(EXTRA_LENGTHS) as usize + self.min_length;
        self.input = (0..length)
            .map(|_| self.rng.below(BASE as u64) as usize)
            .collect();
    }

    fn observe(&self) -> usize {
        usize::try_from(self.read_head)
            .ok()
            .and_then(|p| self.input.get(p).copied())
            .unwrap_or(BLANK)
    }
}

impl Env for CopyTask {
    fn name(&self) -> &'static str {
        "copy-v0"
    }
    fn action_count(&self) -> usize {
        ACTIONS
    }
    fn state_count(&self) -> Option<usize> {
        Some(OBSERVATIONS)
    }
    fn reset(&mut self) -> Observation {
        self.check_levelup();
        self.start_episode();
        Observation::Discrete(self.observe())
    }
    fn step(&mut self, action: usize) -> Result<Step, EnvError> {
        let Some(act) = CopyAction::from_index(action) else {
            return Err(EnvError::BadAction {
                env: self.name(),
                action,
                count: ACTIONS,
            });
        };
        if self.over {
            return Err(EnvError::EpisodeOver { env: self.name() });
        }
        let mut reward = 0.0;
        let mut done = false;
        self.time += 1;
        if act.write {
            // The write head never passes the target's end: the episode ends when it reaches it.
            if self.input.get(self.write_head) == Some(&act.symbol) {
                reward = CORRECT_REWARD;
            } else {
                reward = WRONG_REWARD;
                done = true;
            }
            self.write_head += 1;
            if self.write_head >= self.input.len() {
                done = true;
            }
        }
        self.read_head += if act.right { 1 } else { -1 };
        if self.time > self.time_limit() {
            reward = TIMEOUT_REWARD;
            done = true;
        }
        self.episode_total += reward;
        // Gym's old API had one `done`; the task ends its own episodes (with a penalty at its time
        // limit), so they are terminations. The registered 200-step limit would truncate, but the
        // task's own limit always comes first.
        let truncated = !done && self.time >= REGISTERED_STEP_LIMIT as usize;
        self.over = done || truncated;
        Ok(Step {
            observation: Observation::Discrete(self.observe()),
            reward,
            terminated: done,
            truncated,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn copy_action(symbol: usize) -> usize {
        CopyAction {
            right: true,
            write: true,
            symbol,
        }
        .index()
    }

    /// Plays one episode with the policy that solves the task (write what is seen, move right).
    fn solve(task: &mut CopyTask) -> f64 {
        let mut obs = task.reset().discrete().unwrap();
        let mut total = 0.0;
        loop {
            let step = task.step(copy_action(obs.min(BASE - 1))).unwrap();
            total += step.reward;
            obs = step.observation.discrete().unwrap();
            if step.terminated || step.truncated {
                return total;
            }
        }
    }

    #[test]
    fn actions_flatten_like_the_tuple_space_and_bad_ones_are_errors() {
        for i in 0..ACTIONS {
            assert_eq!(CopyAction::from_index(i).unwrap().index(), i);
        }
        assert_eq!(
            CopyAction::from_index(0),
            Some(CopyAction {
                right: false,
                write: false,
                symbol: 0
            })
        );
        assert_eq!(
            CopyAction::from_index(19),
            Some(CopyAction {
                right: true,
                write: true,
                symbol: 4
            })
        );
        assert_eq!(CopyAction::from_index(ACTIONS), None);
        let mut task = CopyTask::new(0);
        task.reset();
        assert!(matches!(
            task.step(ACTIONS),
            Err(EnvError::BadAction { action: 20, .. })
        ));
    }

    #[test]
    fn copying_earns_one_per_symbol_and_ends_at_the_tape_end() {
        let mut task = CopyTask::new(3);
        let total = solve(&mut task);
        assert_eq!(total, task.input().len() as f64);
        assert!(matches!(task.step(0), Err(EnvError::EpisodeOver { .. })));
    }

    #[test]
    fn a_wrong_symbol_costs_half_and_ends() {
        let mut task = CopyTask::new(5);
        task.reset();
        let wrong = (task.input()[0] + 1) % BASE;
        let step = task.step(copy_action(wrong)).unwrap();
        assert_eq!((step.reward, step.terminated), (WRONG_REWARD, true));
    }

    #[test]
    fn dawdling_hits_the_time_limit_with_minus_one_and_the_head_sees_blank_off_the_tape() {
        let mut task = CopyTask::new(8);
        task.reset();
        let left_no_write = CopyAction {
            right: false,
            write: false,
            symbol: 0,
        }
        .index();
        let first = task.step(left_no_write).unwrap();
        assert_eq!(first.observation, Observation::Discrete(BLANK));
        let limit = task.time_limit();
        let mut steps = 1;
        let last = loop {
            let s = task.step(left_no_write).unwrap();
            steps += 1;
            if s.terminated {
                break s;
            }
            assert_eq!(s.reward, 0.0);
        };
        assert_eq!(steps, limit + 1);
        assert_eq!(last.reward, TIMEOUT_REWARD);
    }

    #[test]
    fn solving_promotes_the_length_every_ten_episodes_after_the_phantom_one() {
        let mut task = CopyTask::new(1);
        assert_eq!(task.min_length(), STARTING_MIN_LENGTH);
        // The constructor's unplayed episode is recorded as a failure by the first reset, so ten
        // solved episodes leave the window one short of all-good: promotion comes after the eleventh.
        for _ in 0..PROMOTION_WINDOW {
            solve(&mut task);
        }
        assert_eq!(task.min_length(), STARTING_MIN_LENGTH);
        solve(&mut task); // its reset records the tenth solved episode: the window is all good
        assert_eq!(task.min_length(), STARTING_MIN_LENGTH + 1);
        assert!((STARTING_MIN_LENGTH + 1..STARTING_MIN_LENGTH + 4).contains(&task.input().len()));
        for _ in 0..PROMOTION_WINDOW {
            solve(&mut task);
        }
        assert_eq!(task.min_length(), STARTING_MIN_LENGTH + 2);
    }

    #[test]
    fn the_same_seed_gives_the_same_tapes() {
        let (mut a, mut b) = (CopyTask::new(9), CopyTask::new(9));
        for _ in 0..20 {
            a.reset();
            b.reset();
            assert_eq!(a.input(), b.input());
        }
    }
}
