//! Gymnasium's CartPole-v1: a pole on a cart that a force of +-10 N pushes left or right, with the same
//! dynamics (Euler integration, 20 ms steps, the same constants and arithmetic order), the same
//! termination bounds, the same reward and the same 500-step time limit. An oracle test drives
//! gymnasium from PyPI and this world from one initial state with one action sequence and compares the
//! trajectories.
//!
//! ```text
//! state       x (m), x_dot (m/s), theta (rad, 0 upright), theta_dot (rad/s); float64 as gymnasium keeps it
//! observation the state rounded to float32, as gymnasium returns it (Observation::Sensors of 4)
//! actions     0 push left, 1 push right
//! reward      1 every step, the terminating one included
//! terminated  |x| > 2.4 or |theta| > 12 degrees     truncated  at step 500 (even if it also terminated)
//! reset       each state variable uniform in [-0.05, 0.05) (from our seeded generator)
//! ```

use super::env::{Env, EnvError, Observation, Step};
use crate::rng::Rng;

/// Gravity (m/s^2).
pub const GRAVITY: f64 = 9.8;
/// Mass of the cart (kg).
pub const MASS_CART: f64 = 1.0;
/// Mass of the pole (kg).
pub const MASS_POLE: f64 = 0.1;
/// Half the pole's length (m): gymnasium's `length`.
pub const HALF_LENGTH: f64 = 0.5;
/// The force an action applies (N).
pub const FORCE: f64 = 10.0;
/// Seconds between state updates.
pub const TAU: f64 = 0.02;
/// Cart position beyond which the episode ends (m).
pub const X_THRESHOLD: f64 = 2.4;
/// Pole angle beyond which the episode ends: 12 degrees, as gymnasium writes it.
pub const THETA_THRESHOLD: f64 = 12.0 * 2.0 * std::f64::consts::PI / 360.0;
/// Gymnasium's `max_episode_steps` for CartPole-v1.
pub const TIME_LIMIT: u32 = 500;
/// Bound of the uniform initial state, each variable in `[-RESET_BOUND, RESET_BOUND)`.
pub const RESET_BOUND: f64 = 0.05;
/// Reward for every step.
pub const REWARD: f64 = 1.0;
const ACTIONS: usize = 2;
const PUSH_RIGHT: usize = 1;
const NAME: &str = "cartpole";

/// CartPole-v1.
#[derive(Debug, Clone)]
pub struct CartPole {
    rng: Rng,
    state: [f64; 4],
    steps: u32,
    over: bool,
}

impl CartPole {
    /// The cart and pole; `seed` drives the initial states.
    pub fn new(seed: u64) -> Self {
        Self {
            rng: Rng::new(seed),
            state: [0.0; 4],
            steps: 0,
            over: true,
        }
    }

    /// The full-precision state `[x, x_dot, theta, theta_dot]`.
    pub fn state(&self) -> [f64; 4] {
        self.state
    }

    /// Start an episode from `state` (as gymnasium's `env.unwrapped.state = ...` does), for tests that
    /// replay another implementation's trajectory. Non-finite values are refused.
    pub fn reset_to(&mut self, state: [f64; 4]) -> Result<Observation, EnvError> {
        if state.iter().any(|v| !v.is_finite()) {
            return Err(EnvError::BadConfig {
                env: NAME,
                reason: format!("state {state:?} is not finite"),
            });
        }
        self.state = state;
        self.steps = 0;
        self.over = false;
        Ok(self.observation())
    }

    /// The state as gymnasium returns it: each variable rounded to float32.
    fn observation(&self) -> Observation {
        Observation::Sensors(self.state.iter().map(|&v| f64::from(v as f32)).collect())
    }

    /// One Euler step of gymnasium's equations (the order of its operations kept, so the results agree
    /// to the rounding of `sin` / `cos`).
    fn advance(&mut self, action: usize) {
        let [x, x_dot, theta, theta_dot] = self.state;
        let total_mass = MASS_POLE + MASS_CART;
        let polemass_length = MASS_POLE * HALF_LENGTH;
        let force = if action == PUSH_RIGHT { FORCE } else { -FORCE };
        let (sintheta, costheta) = (theta.sin(), theta.cos());
        let temp = (force + polemass_length * (theta_dot * theta_dot) * sintheta) / total_mass;
        let thetaacc = (GRAVITY * sintheta - costheta * temp)
            / (HALF_LENGTH * (4.0 / 3.0 - MASS_POLE * (costheta * costheta) / total_mass));
        let xacc = temp - polemass_length * thetaacc * costheta / total_mass;
        self.state = [
            x + TAU * x_dot,
            x_dot + TAU * xacc,
            theta + TAU * theta_dot,
            theta_dot + TAU * thetaacc,
        ];
    }

    fn out_of_bounds(&self) -> bool {
        let [x, _, theta, _] = self.state;
        // Strict comparisons, as gymnasium's: exactly at a bound is still in.
        !(-X_THRESHOLD..=X_THRESHOLD).contains(&x)
            || !(-THETA_THRESHOLD..=THETA_THRESHOLD).contains(&theta)
    }
}

impl Env for CartPole {
    fn name(&self) -> &'static str {
        NAME
    }
    fn action_count(&self) -> usize {
        ACTIONS
    }
    fn state_count(&self) -> Option<usize> {
        None
    }
    fn reset(&mut self) -> Observation {
        let mut state = [0.0; 4];
        for v in &mut state {
            *v = -RESET_BOUND + 2.0 * RESET_BOUND * self.rng.unit();
        }
        self.state = state;
        self.steps = 0;
        self.over = false;
        self.observation()
    }
    fn step(&mut self, action: usize) -> Result<Step, EnvError> {
        if action >= ACTIONS {
            return Err(EnvError::BadAction {
                env: NAME,
                action,
                count: ACTIONS,
            });
        }
        if self.over {
            return Err(EnvError::EpisodeOver { env: NAME });
        }
        self.advance(action);
        self.steps += 1;
        let terminated = self.out_of_bounds();
        // Gymnasium's TimeLimit wrapper truncates at the limit whether or not the pole fell then.
        let truncated = self.steps >= TIME_LIMIT;
        self.over = terminated || truncated;
        Ok(Step {
            observation: self.observation(),
            reward: REWARD,
            terminated,
            truncated,
        })
    }
    fn save(&self) -> Option<serde_json::Value> {
        // Between episodes only the initial states' generator carries over.
        Some(super::env::rng_checkpoint(NAME, &self.rng))
    }
    fn load(&mut self, saved: &serde_json::Value) -> Result<(), EnvError> {
        self.rng = super::env::rng_from_checkpoint(NAME, saved)?;
        self.over = true;
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sensors(o: &Observation) -> Vec<f64> {
        match o {
            Observation::Sensors(v) => v.clone(),
            Observation::Discrete(_) => panic!("cartpole gives sensors"),
        }
    }

    #[test]
    fn reset_is_within_bounds_and_seeded() {
        let (mut a, mut b) = (CartPole::new(3), CartPole::new(3));
        for _ in 0..100 {
            let (oa, ob) = (sensors(&a.reset()), sensors(&b.reset()));
            assert_eq!(oa, ob);
            assert_eq!(oa.len(), 4);
            assert!(
                a.state()
                    .iter()
                    .all(|v| (-RESET_BOUND..RESET_BOUND).contains(v))
            );
        }
    }

    #[test]
    fn pushing_one_way_topples_the_pole_the_other_way_and_ends() {
        let mut env = CartPole::new(1);
        env.reset_to([0.0; 4]).unwrap();
        let mut steps = 0;
        let last = loop {
            let s = env.step(PUSH_RIGHT).unwrap();
            steps += 1;
            if s.terminated || s.truncated {
                break s;
            }
        };
        assert!(last.terminated && !last.truncated);
        assert_eq!(last.reward, REWARD);
        // Pushing the cart right tips the pole left (theta < 0) within a few dozen steps.
        assert!(env.state()[2] < -THETA_THRESHOLD, "{:?}", env.state());
        assert!((5..60).contains(&steps), "{steps}");
        assert!(matches!(env.step(0), Err(EnvError::EpisodeOver { .. })));
        assert!(matches!(env.step(2), Err(EnvError::BadAction { .. })));
    }

    #[test]
    fn a_balancing_controller_is_truncated_at_the_time_limit() {
        let mut env = CartPole::new(5);
        env.reset();
        let mut steps = 0;
        let last = loop {
            // Push toward where the pole falls, corrected for its angular speed.
            let [_, _, theta, theta_dot] = env.state();
            let s = env
                .step(usize::from(theta + 0.5 * theta_dot > 0.0))
                .unwrap();
            steps += 1;
            if s.terminated || s.truncated {
                break s;
            }
        };
        assert!(last.truncated && !last.terminated);
        assert_eq!(steps, TIME_LIMIT);
    }

    #[test]
    fn observations_are_the_state_rounded_to_f32_and_checkpoints_restore_the_generator() {
        let mut env = CartPole::new(9);
        let o = sensors(&env.reset());
        for (o, s) in o.iter().zip(env.state()) {
            assert_eq!(*o, f64::from(s as f32));
        }
        let saved = env.save().unwrap();
        let next = sensors(&env.reset());
        let mut other = CartPole::new(0);
        other.load(&saved).unwrap();
        assert_eq!(sensors(&other.reset()), next);
        assert!(env.reset_to([f64::NAN, 0.0, 0.0, 0.0]).is_err());
    }
}
