//! Holland & Snaith's maze robot (FRANK III, 001_ee37ad2118b7b94f.txt) on a grid: three front range
//! sensors giving eight percepts, four sustained actions, maze 1 with its start, two negative sites and
//! one positive site.
//!
//! What the paper says and what we assumed:
//!
//! * **Percepts** ([`Percept`]): the paper's eight, from "the presence or absence of a reflective surface"
//!   left, ahead and right. Here a sensor reads near when the next cell that way is a wall. The n-flop's
//!   hysteresis has nothing to smooth on a noise-free grid.
//! * **Actions** ([`Action`]): AHEAD, LEFT, RIGHT, STOP, sustained: a new state is registered when the
//!   percept changes after an action, or when a time-out (five seconds on the robot) passes with no
//!   change. On the grid one tick is one cell ahead or one quarter turn; a turn lasts at least one
//!   quarter (the paper's minimum turn duration) and goes on quarter by quarter until the percept
//!   differs from the one it started from; AHEAD goes cell by cell the same way. AHEAD against a wall
//!   moves nothing and ends at the time-out ([`MazeConfig::timeout_ticks`], default 5). STOP outputs
//!   zero speed, but the robot's own behaviours (its pilot and collision avoidance, summed on the motor
//!   bus) still move it; the paper adds STOP so that they can. See [`HollandMaze::pilot`].
//! * **Reinforcement**: manual in the paper, negative at N1 and N2, positive at P, with no values given;
//!   we use -1 and +1 (configurable) when the robot enters a site. "The robot was removed from the maze
//!   after each reinforcement and restarted in a random orientation at S": by default every site ends
//!   the episode ([`MazeConfig::end_at_negative`]), and [`Env::reset`] puts the robot at S facing a
//!   random one of the four headings (from the world's seeded [`Rng`]). With `end_at_negative = false` a
//!   negative site instead puts the robot back at S within the same episode, so an episode runs until P.
//! * **Length**: our shortest route is 9 steps from S facing north (10 and 11 from the other
//!   headings, 10 on average over the random start); the paper counts "a minimum of eight steps" in
//!   theory and 13 in practice. See [`shortest_steps`] and the map in [`map`].

pub mod map;
pub mod path;
pub mod percept;

pub use map::{Cell, Heading, MAZE_1, Maze, Pose};
pub use path::shortest_steps;
pub use percept::{ACTIONS, Action, PERCEPTS, Percept};

use super::env::{Env, EnvError, Observation, Step};
use crate::rng::Rng;
use serde::{Deserialize, Serialize};

/// The world's parameters, as in an experiment file.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct MazeConfig {
    /// Reward on entering P.
    pub positive_reward: f64,
    /// Reward on entering N1 or N2.
    pub negative_reward: f64,
    /// A negative site ends the episode (the paper); false puts the robot back at S instead.
    pub end_at_negative: bool,
    /// Steps (learner decisions) after which an episode is truncated.
    pub step_cap: u32,
    /// Ticks (cells or quarter turns) after which a sustained action ends with no percept change.
    pub timeout_ticks: u32,
    /// Start each episode facing a random heading (the paper); false always faces north.
    pub random_start_heading: bool,
}

impl Default for MazeConfig {
    fn default() -> Self {
        Self {
            positive_reward: 1.0,
            negative_reward: -1.0,
            end_at_negative: true,
            step_cap: DEFAULT_STEP_CAP,
            timeout_ticks: DEFAULT_TIMEOUT_TICKS,
            random_start_heading: true,
        }
    }
}

/// Default episode cap: several times a random walk's typical length in maze 1.
pub const DEFAULT_STEP_CAP: u32 = 200;
/// Default time-out: five ticks, for the robot's five seconds at about a cell or a quarter turn a second.
pub const DEFAULT_TIMEOUT_TICKS: u32 = 5;
/// The largest time-out accepted (a sustained action is simulated tick by tick).
pub const MAX_TIMEOUT_TICKS: u32 = 1_000;

/// The maze robot as a direct [`Env`]: observations are `Observation::Discrete(percept index)`.
#[derive(Debug, Clone)]
pub struct HollandMaze {
    maze: Maze,
    config: MazeConfig,
    rng: Rng,
    pose: Pose,
    steps: u32,
    over: bool,
}

const NAME: &str = "holland-maze-1";

impl HollandMaze {
    /// Maze 1 with `config`; `seed` drives the start headings.
    pub fn new(config: MazeConfig, seed: u64) -> Result<Self, EnvError> {
        Self::with_maze(Maze::maze_1(), config, seed)
    }

    /// Another maze with the same robot.
    pub fn with_maze(maze: Maze, config: MazeConfig, seed: u64) -> Result<Self, EnvError> {
        let bad = |reason: String| Err(EnvError::BadConfig { env: NAME, reason });
        if !(config.positive_reward.is_finite() && config.negative_reward.is_finite()) {
            return bad("rewards must be finite numbers".into());
        }
        if config.step_cap == 0 {
            return bad("step_cap must be at least 1".into());
        }
        if config.timeout_ticks == 0 || config.timeout_ticks > MAX_TIMEOUT_TICKS {
            return bad(format!("timeout_ticks must be in 1..={MAX_TIMEOUT_TICKS}"));
        }
        let (col, row) = maze.start();
        let pose = Pose {
            col,
            row,
            heading: Heading::North,
        };
        Ok(Self {
            maze,
            config,
            rng: Rng::new(seed),
            pose,
            steps: 0,
            over: true,
        })
    }

    /// Where the robot is now.
    pub fn pose(&self) -> Pose {
        self.pose
    }

    /// The maze.
    pub fn maze(&self) -> &Maze {
        &self.maze
    }

    /// The parameters.
    pub fn config(&self) -> &MazeConfig {
        &self.config
    }

    /// Start at S facing `heading` (for tests and for evaluating from each heading).
    pub fn reset_facing(&mut self, heading: Heading) -> Observation {
        let (col, row) = self.maze.start();
        self.pose = Pose { col, row, heading };
        self.steps = 0;
        self.over = false;
        Observation::Discrete(self.maze.percept(self.pose).index())
    }

    /// Where one sustained action leaves the robot (no reward, no counting).
    pub fn sustain(maze: &Maze, pose: Pose, action: Action, timeout_ticks: u32) -> Pose {
        let before = maze.percept(pose);
        let action = if action == Action::Stop {
            Self::pilot(maze, pose)
        } else {
            action
        };
        let mut now = pose;
        for _ in 0..timeout_ticks {
            now = match action {
                Action::Ahead => match maze.ahead(now) {
                    Some(next) => next,
                    // Against a wall the tracks stall until the time-out: nothing changes.
                    None => break,
                },
                Action::Left => Pose {
                    heading: now.heading.left(),
                    ..now
                },
                Action::Right => Pose {
                    heading: now.heading.right(),
                    ..now
                },
                Action::Stop => break,
            };
            if matches!(maze.at(now), Cell::Negative | Cell::Positive)
                || maze.percept(now) != before
            {
                break;
            }
        }
        now
    }

    /// What the robot's own behaviours do while the learner outputs STOP (a zero vector on the motor
    /// bus): FRANK's pilot behaviour wanders by the range sensors and the avoidance circuits push it
    /// off walls, and the paper offers STOP exactly so that they can "move the robot sufficiently". Our
    /// pilot goes ahead when ahead is clear, else turns towards a clear side (right first, an
    /// assumption: a real pilot would turn to the side with the longer range), else turns right.
    pub fn pilot(maze: &Maze, pose: Pose) -> Action {
        let (left, ahead, right) = maze.percept(pose).sensors();
        match (left, ahead, right) {
            (_, false, _) => Action::Ahead,
            (_, true, false) => Action::Right,
            (false, true, true) => Action::Left,
            (true, true, true) => Action::Right,
        }
    }
}

impl Env for HollandMaze {
    fn name(&self) -> &'static str {
        NAME
    }
    fn action_count(&self) -> usize {
        ACTIONS
    }
    fn state_count(&self) -> Option<usize> {
        Some(PERCEPTS)
    }
    fn save(&self) -> Option<serde_json::Value> {
        // Between trials only the generator of the start headings carries over.
        Some(super::env::rng_checkpoint(NAME, &self.rng))
    }
    fn load(&mut self, saved: &serde_json::Value) -> Result<(), EnvError> {
        self.rng = super::env::rng_from_checkpoint(NAME, saved)?;
        self.over = true;
        Ok(())
    }
    fn reset(&mut self) -> Observation {
        let heading = if self.config.random_start_heading {
            Heading::ALL[self.rng.below(Heading::ALL.len() as u64) as usize]
        } else {
            Heading::North
        };
        self.reset_facing(heading)
    }
    fn step(&mut self, action: usize) -> Result<Step, EnvError> {
        let Some(act) = Action::from_index(action) else {
            return Err(EnvError::BadAction {
                env: NAME,
                action,
                count: ACTIONS,
            });
        };
        if self.over {
            return Err(EnvError::EpisodeOver { env: NAME });
        }
        self.pose = Self::sustain(&self.maze, self.pose, act, self.config.timeout_ticks);
        self.steps += 1;
        let (reward, terminated) = match self.maze.at(self.pose) {
            Cell::Positive => (self.config.positive_reward, true),
            Cell::Negative if self.config.end_at_negative => (self.config.negative_reward, true),
            Cell::Negative => {
                let heading = Heading::ALL[self.rng.below(Heading::ALL.len() as u64) as usize];
                let (col, row) = self.maze.start();
                self.pose = Pose { col, row, heading };
                (self.config.negative_reward, false)
            }
            Cell::Wall | Cell::Open | Cell::Start => (0.0, false),
        };
        let truncated = !terminated && self.steps >= self.config.step_cap;
        self.over = terminated || truncated;
        Ok(Step {
            observation: Observation::Discrete(self.maze.percept(self.pose).index()),
            reward,
            terminated,
            truncated,
        })
    }
}

#[cfg(test)]
mod tests;
