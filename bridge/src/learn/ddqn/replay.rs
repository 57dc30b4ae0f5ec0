//! The replay buffer: a ring of the last `capacity` transitions, sampled uniformly (with replacement)
//! from our seeded [`Rng`], stored flat in `f32` so a batch is one copy into a tensor.

use super::tensors::{Named, bad_save, be, stamp, stamp_tensor};
use crate::learn::{LearnError, Rng};
use candle_core::{Device, Tensor};

/// A sampled batch, as tensors on the learner's device.
#[derive(Debug)]
pub struct Batch {
    /// Observations `[n, width]`.
    pub observations: Tensor,
    /// Actions `[n, 1]` (u32, for `gather`).
    pub actions: Tensor,
    /// Rewards `[n]`.
    pub rewards: Tensor,
    /// Next observations `[n, width]`.
    pub next_observations: Tensor,
    /// 1 where the next observation is terminal, else 0: `[n]`.
    pub terminals: Tensor,
}

/// The ring of transitions.
#[derive(Debug, Clone)]
pub struct Replay {
    width: usize,
    capacity: usize,
    observations: Vec<f32>,
    next_observations: Vec<f32>,
    actions: Vec<u32>,
    rewards: Vec<f32>,
    terminals: Vec<f32>,
    /// Where the next transition goes.
    head: usize,
    /// Transitions held (at most `capacity`).
    len: usize,
}

impl Replay {
    /// An empty buffer for observations of `width` numbers. Memory grows with use, up to `capacity`.
    pub fn new(width: usize, capacity: usize) -> Self {
        Self {
            width,
            capacity,
            observations: Vec::new(),
            next_observations: Vec::new(),
            actions: Vec::new(),
            rewards: Vec::new(),
            terminals: Vec::new(),
            head: 0,
            len: 0,
        }
    }

    /// Transitions held.
    pub fn len(&self) -> usize {
        self.len
    }

    /// No transition held.
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// Add one transition (the widths are the learner's, checked before).
    pub fn push(
        &mut self,
        observation: &[f64],
        action: usize,
        reward: f64,
        next: &[f64],
        terminal: bool,
    ) {
        let w = self.width;
        let (action, reward, terminal) =
            (action as u32, reward as f32, f32::from(u8::from(terminal)));
        if self.len < self.capacity {
            self.observations
                .extend(observation.iter().map(|&v| v as f32));
            self.next_observations
                .extend(next.iter().map(|&v| v as f32));
            self.actions.push(action);
            self.rewards.push(reward);
            self.terminals.push(terminal);
            self.len += 1;
        } else {
            let at = self.head;
            for (d, &s) in self.observations[at * w..(at + 1) * w]
                .iter_mut()
                .zip(observation)
            {
                *d = s as f32;
            }
            for (d, &s) in self.next_observations[at * w..(at + 1) * w]
                .iter_mut()
                .zip(next)
            {
                *d = s as f32;
            }
            self.actions[at] = action;
            self.rewards[at] = reward;
            self.terminals[at] = terminal;
        }
        self.head = (self.head + 1) % self.capacity;
    }

    /// `n` transitions drawn uniformly with replacement (the buffer must hold one at least).
    pub fn sample(&self, n: usize, rng: &mut Rng, device: &Device) -> Result<Batch, LearnError> {
        let w = self.width;
        let (mut obs, mut next) = (Vec::with_capacity(n * w), Vec::with_capacity(n * w));
        let (mut actions, mut rewards, mut terminals) = (
            Vec::with_capacity(n),
            Vec::with_capacity(n),
            Vec::with_capacity(n),
        );
        for _ in 0..n {
            let i = rng.below(self.len as u64) as usize;
            obs.extend_from_slice(&self.observations[i * w..(i + 1) * w]);
            next.extend_from_slice(&self.next_observations[i * w..(i + 1) * w]);
            actions.push(self.actions[i]);
            rewards.push(self.rewards[i]);
            terminals.push(self.terminals[i]);
        }
        Ok(Batch {
            observations: Tensor::from_vec(obs, (n, w), device).map_err(be)?,
            actions: Tensor::from_vec(actions, (n, 1), device).map_err(be)?,
            rewards: Tensor::from_vec(rewards, n, device).map_err(be)?,
            next_observations: Tensor::from_vec(next, (n, w), device).map_err(be)?,
            terminals: Tensor::from_vec(terminals, n, device).map_err(be)?,
        })
    }

    /// The buffer as named tensors (in storage order, with its head), for a checkpoint.
    pub fn named(&self, device: &Device) -> Result<Named, LearnError> {
        let (n, w) = (self.len, self.width);
        let mut out = Named::new();
        out.insert(
            "observations".into(),
            Tensor::from_slice(&self.observations, (n, w), device).map_err(be)?,
        );
        out.insert(
            "next_observations".into(),
            Tensor::from_slice(&self.next_observations, (n, w), device).map_err(be)?,
        );
        out.insert(
            "actions".into(),
            Tensor::from_slice(&self.actions, n, device).map_err(be)?,
        );
        out.insert(
            "rewards".into(),
            Tensor::from_slice(&self.rewards, n, device).map_err(be)?,
        );
        out.insert(
            "terminals".into(),
            Tensor::from_slice(&self.terminals, n, device).map_err(be)?,
        );
        out.insert("head".into(), stamp_tensor(self.head as u64, device)?);
        Ok(out)
    }

    /// The buffer [`Replay::named`] wrote, for observations of `width` and this `capacity`.
    pub fn from_named(width: usize, capacity: usize, t: &Named) -> Result<Self, LearnError> {
        let get = |k: &str| {
            t.get(k)
                .ok_or_else(|| bad_save(format!("replay file has no tensor {k}")))
        };
        let flat_f32 = |k: &str| -> Result<Vec<f32>, LearnError> {
            get(k)?
                .flatten_all()
                .map_err(be)?
                .to_vec1::<f32>()
                .map_err(be)
        };
        let observations = flat_f32("observations")?;
        let next_observations = flat_f32("next_observations")?;
        let rewards = flat_f32("rewards")?;
        let terminals = flat_f32("terminals")?;
        let actions = get("actions")?.to_vec1::<u32>().map_err(be)?;
        let len = actions.len();
        let head =
            stamp(t, "head").ok_or_else(|| bad_save("replay file has no head".into()))? as usize;
        let fits = len <= capacity
            && observations.len() == len * width
            && next_observations.len() == len * width
            && rewards.len() == len
            && terminals.len() == len
            && head < capacity.max(1)
            && (len == capacity || head == len % capacity.max(1));
        if !fits {
            return Err(bad_save(format!(
                "the replay file does not fit a buffer of {capacity} x {width}"
            )));
        }
        Ok(Self {
            width,
            capacity,
            observations,
            next_observations,
            actions,
            rewards,
            terminals,
            head,
            len,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_ring_overwrites_the_oldest_and_sampling_is_seeded() {
        let mut r = Replay::new(2, 3);
        for i in 0..5 {
            let x = f64::from(i);
            r.push(&[x, -x], i as usize, x, &[x + 1.0, 0.0], i == 4);
        }
        assert_eq!(r.len(), 3);
        // Transitions 2, 3, 4 remain (3 and 4 overwrote 0 and 1).
        let mut rewards = r.rewards.clone();
        rewards.sort_by(f32::total_cmp);
        assert_eq!(rewards, vec![2.0, 3.0, 4.0]);
        let dev = Device::Cpu;
        let a = r.sample(8, &mut Rng::new(1), &dev).unwrap();
        let b = r.sample(8, &mut Rng::new(1), &dev).unwrap();
        assert_eq!(
            a.rewards.to_vec1::<f32>().unwrap(),
            b.rewards.to_vec1::<f32>().unwrap()
        );
        let obs = a.observations.to_vec2::<f32>().unwrap();
        for (o, rew) in obs.iter().zip(a.rewards.to_vec1::<f32>().unwrap()) {
            assert_eq!(o[0], rew);
        }
        let back = Replay::from_named(2, 3, &r.named(&dev).unwrap()).unwrap();
        assert_eq!(
            (back.head, back.len, back.rewards.clone()),
            (r.head, r.len, r.rewards.clone())
        );
        assert!(Replay::from_named(3, 3, &r.named(&dev).unwrap()).is_err());
    }
}
