//! Adam (Kingma & Ba 2015) as PyTorch's `torch.optim.Adam` computes it, with optional L2 weight decay
//! (added to the gradient, as `Adam(weight_decay=...)` does), and gradient-norm clipping as
//! `torch.nn.utils.clip_grad_norm_`. Written here rather than taken from candle-nn so that its moments
//! can be saved and a resumed run continues exactly (candle-nn's `AdamW` keeps them private, and its
//! `ParamsAdamW` defaults to decoupled weight decay 0.01).

use super::tensors::{Named, bad_save, be};
use crate::learn::LearnError;
use candle_core::backprop::GradStore;
use candle_core::{Tensor, Var};

/// Adam's first-moment decay.
pub const BETA1: f64 = 0.9;
/// Adam's second-moment decay.
pub const BETA2: f64 = 0.999;
/// Added to the gradient norm before dividing by it (as PyTorch does).
const NORM_EPS: f64 = 1e-6;

/// The optimiser's state for one set of parameters.
#[derive(Debug)]
pub struct Adam {
    lr: f64,
    eps: f64,
    weight_decay: f64,
    max_grad_norm: f64,
    moments: Vec<(Var, Var)>,
    /// Updates made (the bias corrections' exponent).
    pub t: u64,
}

impl Adam {
    /// Zero moments for `params`.
    pub fn new(
        params: &[&Var],
        lr: f64,
        eps: f64,
        weight_decay: f64,
        max_grad_norm: f64,
    ) -> Result<Self, LearnError> {
        let moments = params
            .iter()
            .map(|p| {
                Ok((
                    Var::zeros(p.shape(), p.dtype(), p.device()).map_err(be)?,
                    Var::zeros(p.shape(), p.dtype(), p.device()).map_err(be)?,
                ))
            })
            .collect::<Result<_, LearnError>>()?;
        Ok(Self {
            lr,
            eps,
            weight_decay,
            max_grad_norm,
            moments,
            t: 0,
        })
    }

    /// One step on `params` (the same, in the same order, as at [`Adam::new`]) from `grads`; returns the
    /// gradient's L2 norm before clipping. A parameter with no gradient is left as it is.
    pub fn step(&mut self, params: &[&Var], grads: &GradStore) -> Result<f64, LearnError> {
        let gs: Vec<Option<&Tensor>> = params.iter().map(|p| grads.get(p.as_tensor())).collect();
        let mut sq = 0.0;
        for g in gs.iter().flatten() {
            sq += f64::from(
                g.sqr()
                    .map_err(be)?
                    .sum_all()
                    .map_err(be)?
                    .to_scalar::<f32>()
                    .map_err(be)?,
            );
        }
        let norm = sq.sqrt();
        let clip = if self.max_grad_norm > 0.0 && norm > self.max_grad_norm {
            self.max_grad_norm / (norm + NORM_EPS)
        } else {
            1.0
        };
        self.t += 1;
        let t = self.t as i32;
        let c1 = 1.0 - BETA1.powi(t);
        let c2 = 1.0 - BETA2.powi(t);
        for ((p, g), (m, v)) in params.iter().zip(gs).zip(&self.moments) {
            let Some(g) = g else { continue };
            let mut g = if clip < 1.0 {
                g.affine(clip, 0.0).map_err(be)?
            } else {
                g.clone()
            };
            if self.weight_decay > 0.0 {
                g = (g + p.as_tensor().affine(self.weight_decay, 0.0).map_err(be)?).map_err(be)?;
            }
            let m_next = (m.as_tensor().affine(BETA1, 0.0).map_err(be)?
                + g.affine(1.0 - BETA1, 0.0).map_err(be)?)
            .map_err(be)?;
            let v_next = (v.as_tensor().affine(BETA2, 0.0).map_err(be)?
                + g.sqr().map_err(be)?.affine(1.0 - BETA2, 0.0).map_err(be)?)
            .map_err(be)?;
            // p -= lr * (m / c1) / (sqrt(v / c2) + eps), in PyTorch's order of operations.
            let denom = v_next
                .affine(1.0 / c2, 0.0)
                .map_err(be)?
                .sqrt()
                .map_err(be)?
                .affine(1.0, self.eps)
                .map_err(be)?;
            let delta = m_next
                .affine(self.lr / c1, 0.0)
                .map_err(be)?
                .div(&denom)
                .map_err(be)?;
            let next = p.as_tensor().sub(&delta).map_err(be)?;
            p.set(&next).map_err(be)?;
            m.set(&m_next).map_err(be)?;
            v.set(&v_next).map_err(be)?;
        }
        Ok(norm)
    }

    /// The moments by name (`m.3`, `v.3` for the fourth parameter).
    pub fn named(&self) -> Named {
        let mut out = Named::new();
        for (i, (m, v)) in self.moments.iter().enumerate() {
            out.insert(format!("m.{i}"), m.as_tensor().clone());
            out.insert(format!("v.{i}"), v.as_tensor().clone());
        }
        out
    }

    /// Set the moments from [`Adam::named`]'s tensors.
    pub fn load_named(&mut self, tensors: &Named) -> Result<(), LearnError> {
        for (i, (m, v)) in self.moments.iter().enumerate() {
            for (key, var) in [(format!("m.{i}"), m), (format!("v.{i}"), v)] {
                let saved = tensors
                    .get(&key)
                    .ok_or_else(|| bad_save(format!("no optimiser tensor {key}")))?;
                if saved.dims() != var.dims() || saved.dtype() != var.dtype() {
                    return Err(bad_save(format!(
                        "optimiser tensor {key} has another shape"
                    )));
                }
                var.set(saved).map_err(be)?;
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use candle_core::Device;

    #[test]
    fn minimises_a_quadratic_and_clips_the_gradient() {
        let dev = Device::Cpu;
        let x = Var::new(&[3.0f32, -2.0], &dev).unwrap();
        let mut adam = Adam::new(&[&x], 0.1, 1e-8, 0.0, 1.0).unwrap();
        let mut first = 0.0;
        for i in 0..300 {
            let loss = x.as_tensor().sqr().unwrap().sum_all().unwrap();
            let grads = loss.backward().unwrap();
            let norm = adam.step(&[&x], &grads).unwrap();
            if i == 0 {
                first = norm;
            }
        }
        // d/dx sum x^2 = 2x: the first norm is 2 * sqrt(13), before clipping.
        assert!((first - 2.0 * 13f64.sqrt()).abs() < 1e-4, "{first}");
        let v = x.as_tensor().to_vec1::<f32>().unwrap();
        assert!(v.iter().all(|v| v.abs() < 0.05), "{v:?}");
        assert_eq!(adam.t, 300);
    }

    #[test]
    fn the_first_step_moves_each_parameter_by_lr_as_adam_does() {
        // With bias correction, Adam's first step is lr * g / (|g| + eps): lr in the gradient's sign.
        let dev = Device::Cpu;
        let x = Var::new(&[1.0f32, -4.0], &dev).unwrap();
        let mut adam = Adam::new(&[&x], 0.01, 1e-8, 0.0, 0.0).unwrap();
        let grads = x
            .as_tensor()
            .sqr()
            .unwrap()
            .sum_all()
            .unwrap()
            .backward()
            .unwrap();
        adam.step(&[&x], &grads).unwrap();
        let v = x.as_tensor().to_vec1::<f32>().unwrap();
        assert!(
            (v[0] - 0.99).abs() < 1e-6 && (v[1] + 3.99).abs() < 1e-6,
            "{v:?}"
        );
    }
}
