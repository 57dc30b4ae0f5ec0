//! The crawler learner of 003_a4ae4521bd628815.txt (Qbert), on the host: a 4 x 4 table learned with the
//! paper's Bellman update (its equation 1, `Q += alpha (r + gamma max Q(s',.) - Q)`, which it calls a
//! value-iteration update), from uniformly random actions for a fixed number of actions (400 in the
//! paper: 4 min 50 s at 83 actions a minute), then exploitation of the greedy policy.
//!
//! The reward is the robot's velocity (encoder counts a second); an action that repeats the previous one
//! and moves nothing (|reward| below `no_move_below`) is punished by `no_move_penalty` on top, the
//! paper's "harsh punishment ... to discourage repeated actions". With the defaults, alpha 1/2 and gamma
//! 3/4, this is what `crawler-q` computes on the device in integers.

use crate::learn::saved;
use super::{LearnError, Learner, QTable, Rng, Transition, check_bounds};
use serde::{Deserialize, Serialize};

/// Parameters, as in the experiment file.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CrawlerConfig {
    /// Learning rate alpha in (0, 1] (crawler-q: 1/2).
    #[serde(default = "defaults::alpha")]
    pub alpha: f64,
    /// Discount gamma in [0, 1) (crawler-q: 3/4).
    #[serde(default = "defaults::gamma")]
    pub gamma: f64,
    /// Actions of the learning phase, chosen at random; greedy after them (the paper: 400).
    #[serde(default = "defaults::learning_actions")]
    pub learning_actions: u64,
    /// Added to the reward of a repeated action that did not move the robot (negative: a punishment).
    #[serde(default = "defaults::no_move_penalty")]
    pub no_move_penalty: f64,
    /// A reward of smaller magnitude than this (counts a second) means the robot did not move.
    #[serde(default = "defaults::no_move_below")]
    pub no_move_below: f64,
    /// Initial value of every cell (the paper's table starts empty: 0).
    #[serde(default)]
    pub init: f64,
}

mod defaults {
    pub fn alpha() -> f64 {
        0.5
    }
    pub fn gamma() -> f64 {
        0.75
    }
    pub fn learning_actions() -> u64 {
        400
    }
    pub fn no_move_penalty() -> f64 {
        -1000.0
    }
    pub fn no_move_below() -> f64 {
        // crawler-q's CRAWLER_NO_MOVE_COUNTS (2 counts) over its 723 ms period.
        2.0 / 0.723
    }
}

impl Default for CrawlerConfig {
    fn default() -> Self {
        Self {
            alpha: defaults::alpha(),
            gamma: defaults::gamma(),
            learning_actions: defaults::learning_actions(),
            no_move_penalty: defaults::no_move_penalty(),
            no_move_below: defaults::no_move_below(),
            init: 0.0,
        }
    }
}

/// States and actions of the paper's crawler.
pub const SHAPE: (usize, usize) = (4, 4);
const NAME: &str = "crawler-q";

/// The crawler's learner.
#[derive(Debug, Clone)]
pub struct CrawlerLearner {
    config: CrawlerConfig,
    table: QTable,
    rng: Rng,
    steps: u64,
    last_action: Option<usize>,
    penalties: u64,
}

#[derive(Serialize, Deserialize)]
struct Saved {
    learner: String,
    config: CrawlerConfig,
    table: QTable,
    rng: u64,
    steps: u64,
    last_action: Option<usize>,
    penalties: u64,
}

impl CrawlerLearner {
    /// A learner for the 4 x 4 crawler; `seed` drives its random actions.
    pub fn new(config: CrawlerConfig, seed: u64) -> Result<Self, LearnError> {
        Self::with_shape(SHAPE.0, SHAPE.1, config, seed)
    }

    /// The same learner for another arm-position table (a crawler with more positions).
    pub fn with_shape(states: usize, actions: usize, config: CrawlerConfig, seed: u64) -> Result<Self, LearnError> {
        let bad = |name, value, why| Err(LearnError::BadParameter { name, value, why });
        if !(config.alpha > 0.0 && config.alpha <= 1.0) {
            return bad("alpha", config.alpha, "the learning rate must be in (0, 1]");
        }
        if !(config.gamma >= 0.0 && config.gamma < 1.0) {
            return bad("gamma", config.gamma, "the discount must be in [0, 1): the crawler's run never ends");
        }
        if !(config.no_move_penalty.is_finite() && config.no_move_penalty <= 0.0) {
            return bad("no_move_penalty", config.no_move_penalty, "the penalty must be a finite number <= 0");
        }
        if !(config.no_move_below.is_finite() && config.no_move_below >= 0.0) {
            return bad("no_move_below", config.no_move_below, "the no-move threshold must be finite and >= 0");
        }
        if !config.init.is_finite() {
            return bad("init", config.init, "the initial value must be a finite number");
        }
        if states == 0 || actions == 0 {
            return bad("states", states as f64, "a table needs at least one state and one action");
        }
        Ok(Self {
            config,
            table: QTable::new(states, actions, config.init),
            rng: Rng::new(seed),
            steps: 0,
            last_action: None,
            penalties: 0,
        })
    }

    /// The parameters.
    pub fn config(&self) -> &CrawlerConfig {
        &self.config
    }

    /// Transitions learned from so far.
    pub fn steps(&self) -> u64 {
        self.steps
    }

    /// True once the learning phase is over (the paper's green LED).
    pub fn done(&self) -> bool {
        self.steps >= self.config.learning_actions
    }

    /// Repeated no-move actions punished so far.
    pub fn penalties(&self) -> u64 {
        self.penalties
    }

    /// The greedy action of every state.
    pub fn policy(&self) -> Vec<usize> {
        (0..self.table.states).map(|s| self.table.argmax(s)).collect()
    }
}

impl Learner for CrawlerLearner {
    fn name(&self) -> &'static str {
        NAME
    }
    fn shape(&self) -> (usize, usize) {
        (self.table.states, self.table.actions)
    }
    /// Uniformly random while learning, greedy after.
    fn select(&mut self, state: usize) -> Result<usize, LearnError> {
        check_bounds(self.shape(), state, None)?;
        if self.done() {
            return Ok(self.table.argmax(state));
        }
        Ok(self.rng.below(self.table.actions as u64) as usize)
    }
    fn greedy(&self, state: usize) -> Result<usize, LearnError> {
        check_bounds(self.shape(), state, None)?;
        Ok(self.table.argmax(state))
    }
    /// The paper's update, with the repeated-no-move penalty. After the learning phase the table stays
    /// as learned (the paper exploits it unchanged).
    fn learn(&mut self, t: &Transition) -> Result<(), LearnError> {
        crate::learn::check_transition(self.shape(), t)?;
        if self.done() {
            self.last_action = Some(t.action);
            return Ok(());
        }
        let mut reward = t.reward;
        if self.last_action == Some(t.action) && reward.abs() < self.config.no_move_below {
            reward += self.config.no_move_penalty;
            self.penalties += 1;
        }
        let future = if t.terminal { 0.0 } else { self.table.max(t.next_state) };
        let old = self.table.get(t.state, t.action);
        self.table.set(t.state, t.action, old + self.config.alpha * (reward + self.config.gamma * future - old));
        self.last_action = Some(t.action);
        self.steps += 1;
        Ok(())
    }
    /// An evaluation step: remembered as the previous action, so a later repeat is judged against it.
    fn advance(&mut self, state: usize, action: usize) -> Result<(), LearnError> {
        check_bounds(self.shape(), state, Some(action))?;
        self.last_action = Some(action);
        Ok(())
    }
    fn save(&self) -> Result<serde_json::Value, LearnError> {
        let saved = Saved {
            learner: NAME.into(),
            config: self.config,
            table: self.table.clone(),
            rng: self.rng.state(),
            steps: self.steps,
            last_action: self.last_action,
            penalties: self.penalties,
        };
        saved::encode(NAME, &saved)
    }
    fn load(&mut self, saved: &serde_json::Value) -> Result<(), LearnError> {
        let bad = saved::bad_save(NAME);
        let s: Saved = saved::decode(NAME, saved)?;
        if (s.table.states, s.table.actions) != self.shape() || s.table.values.len() != s.table.states * s.table.actions
        {
            return Err(bad(format!(
                "its table is {} x {}, this learner's is {} x {}",
                s.table.states,
                s.table.actions,
                self.shape().0,
                self.shape().1
            )));
        }
        if s.last_action.is_some_and(|a| a >= self.shape().1) {
            return Err(bad("its last action is outside the table".into()));
        }
        self.config = s.config;
        self.table = s.table;
        self.rng = Rng::from_state(s.rng);
        self.steps = s.steps;
        self.last_action = s.last_action;
        self.penalties = s.penalties;
        Ok(())
    }
    fn table(&self) -> Option<QTable> {
        Some(self.table.clone())
    }
}

/// Bytes of crawler-q's table on the wire: 16 int32 cells.
pub const DEVICE_TABLE_BYTES: usize = SHAPE.0 * SHAPE.1 * 4;

/// crawler-q's table from its wire bytes (int32 little-endian cells, row-major by state), as a [`QTable`].
pub fn device_table(bytes: &[u8]) -> Result<QTable, LearnError> {
    if bytes.len() != DEVICE_TABLE_BYTES {
        return Err(LearnError::BadSave {
            learner: NAME,
            reason: format!("crawler-q's table is {DEVICE_TABLE_BYTES} bytes, not {}", bytes.len()),
        });
    }
    let values = bytes.chunks_exact(4).map(|c| f64::from(i32::from_le_bytes([c[0], c[1], c[2], c[3]]))).collect();
    Ok(QTable { states: SHAPE.0, actions: SHAPE.1, values })
}

/// Puts crawler-q's table together from its `QTableChunk` reports (offsets and totals in bytes, see
/// firmware/crawler-q/README.md): a table is complete once every byte has come since the last one.
#[derive(Debug, Clone)]
pub struct DeviceTableAssembler {
    bytes: [u8; DEVICE_TABLE_BYTES],
    /// Bit i: byte i arrived since the last complete table.
    seen: u64,
}

impl Default for DeviceTableAssembler {
    fn default() -> Self {
        Self { bytes: [0; DEVICE_TABLE_BYTES], seen: 0 }
    }
}

impl DeviceTableAssembler {
    /// Takes one chunk's fields; the whole table when this chunk completed it. A chunk that does not fit
    /// crawler-q's table (another total, past its end) is an error and changes nothing.
    pub fn push(&mut self, offset: u16, total: u16, values: &[u8]) -> Result<Option<QTable>, LearnError> {
        let (offset, total) = (usize::from(offset), usize::from(total));
        if total != DEVICE_TABLE_BYTES || offset + values.len() > DEVICE_TABLE_BYTES {
            return Err(LearnError::BadSave {
                learner: NAME,
                reason: format!(
                    "a chunk of {} bytes at {offset} of {total} does not fit crawler-q's {DEVICE_TABLE_BYTES}-byte table",
                    values.len()
                ),
            });
        }
        self.bytes[offset..offset + values.len()].copy_from_slice(values);
        for i in offset..offset + values.len() {
            self.seen |= 1 << i;
        }
        if self.seen != u64::MAX {
            return Ok(None);
        }
        self.seen = 0;
        device_table(&self.bytes).map(Some)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use tether_emulator::world::Env;
    use tether_emulator::world::crawler::task::policy_cycle;
    use tether_emulator::world::crawler::{Conditions, CrawlerEnv, Surface};

    fn learn(env: &mut CrawlerEnv, learner: &mut CrawlerLearner, actions: u64) {
        let mut s = env.reset().discrete().unwrap();
        for _ in 0..actions {
            let a = learner.select(s).unwrap();
            let step = env.step(a).unwrap();
            let next = step.observation.discrete().unwrap();
            learner
                .learn(&Transition { state: s, action: a, reward: step.reward, next_state: next, terminal: false })
                .unwrap();
            s = next;
        }
    }

    #[test]
    fn learns_a_crawling_cycle_on_linoleum_and_resumes_exactly() {
        let mut env = CrawlerEnv::new(Conditions::flat(Surface::Linoleum), 1).unwrap();
        let mut learner = CrawlerLearner::new(CrawlerConfig::default(), 1).unwrap();
        learn(&mut env, &mut learner, 200);
        let saved = learner.save().unwrap();
        let mut copy = CrawlerLearner::new(CrawlerConfig::default(), 9).unwrap();
        copy.load(&saved).unwrap();
        let mut env_b = env.clone();
        learn(&mut env, &mut learner, 200);
        // `learn` resets its world: give the copy the same fresh start.
        learn(&mut env_b, &mut copy, 200);
        assert_eq!(learner.table(), copy.table());
        assert!(learner.done() && learner.penalties() > 0);
        let policy: [usize; 4] = learner.policy().try_into().unwrap();
        let cycle = policy_cycle(&policy, 0);
        assert!(cycle.len() >= 2, "the policy {policy:?} settles in {cycle:?}");
        // Once done, the table is left as learned.
        let before = learner.table();
        learn(&mut env, &mut learner, 20);
        assert_eq!(before, learner.table());
    }

    #[test]
    fn a_repeated_action_that_does_not_move_is_punished() {
        let mut l = CrawlerLearner::new(CrawlerConfig::default(), 0).unwrap();
        let t = Transition { state: 0, action: 0, reward: 0.0, next_state: 0, terminal: false };
        l.learn(&t).unwrap();
        assert_eq!(l.table().unwrap().get(0, 0), 0.0, "the first time is no repeat");
        l.learn(&t).unwrap();
        assert_eq!(l.table().unwrap().get(0, 0), -500.0);
        let moved = Transition { reward: 100.0, ..t };
        l.learn(&moved).unwrap();
        assert_eq!(l.penalties(), 1);
    }

    #[test]
    fn the_device_table_is_put_together_from_its_chunks() {
        let mut bytes = [0u8; DEVICE_TABLE_BYTES];
        bytes[4..8].copy_from_slice(&(-1234i32).to_le_bytes());
        bytes[60..64].copy_from_slice(&77i32.to_le_bytes());
        let mut asm = DeviceTableAssembler::default();
        assert_eq!(asm.push(32, 64, &bytes[32..]).unwrap(), None);
        let table = asm.push(0, 64, &bytes[..32]).unwrap().unwrap();
        assert_eq!((table.get(0, 1), table.get(3, 3), table.get(2, 2)), (-1234.0, 77.0, 0.0));
        assert_eq!(asm.push(0, 64, &bytes[..32]).unwrap(), None, "a new table starts afresh");
        assert!(asm.push(48, 64, &bytes[..32]).is_err());
        assert!(asm.push(0, 16, &bytes[..16]).is_err());
        assert!(device_table(&bytes[..63]).is_err());
    }

    #[test]
    fn bad_input_is_an_error() {
        let bad = |c: CrawlerConfig| CrawlerLearner::new(c, 0).is_err();
        assert!(bad(CrawlerConfig { alpha: 0.0, ..CrawlerConfig::default() }));
        assert!(bad(CrawlerConfig { gamma: 1.0, ..CrawlerConfig::default() }));
        assert!(bad(CrawlerConfig { no_move_penalty: 5.0, ..CrawlerConfig::default() }));
        assert!(bad(CrawlerConfig { no_move_below: f64::NAN, ..CrawlerConfig::default() }));
        let mut l = CrawlerLearner::new(CrawlerConfig::default(), 0).unwrap();
        assert!(matches!(l.select(4), Err(LearnError::BadState { .. })));
        let t = Transition { state: 0, action: 4, reward: 0.0, next_state: 1, terminal: false };
        assert!(matches!(l.learn(&t), Err(LearnError::BadAction { .. })));
        let t = Transition { state: 0, action: 1, reward: f64::INFINITY, next_state: 1, terminal: false };
        assert!(l.learn(&t).is_err());
        assert!(matches!(l.load(&serde_json::json!({"learner": "x"})), Err(LearnError::BadSave { .. })));
        let cfg: Result<CrawlerConfig, _> = serde_json::from_str(r#"{"alpha": 0.5, "beta": 1}"#);
        assert!(cfg.is_err(), "unknown fields are refused");
        let cfg: CrawlerConfig = serde_json::from_str(r#"{"gamma": 0.5}"#).unwrap();
        assert_eq!(cfg, CrawlerConfig { gamma: 0.5, ..CrawlerConfig::default() });
    }
}
