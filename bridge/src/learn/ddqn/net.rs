//! The dueling network: an MLP trunk (ReLU after every hidden layer), then a value head V(s) and an
//! advantage head A(s, a), combined as `Q = V + A - mean_a A` (Wang et al. 2016, eq. 9).
//!
//! Parameters are initialised from our seeded [`Rng`] (candle's CPU generator cannot be seeded), the
//! way PyTorch's `nn.Linear` does: weights and biases uniform in `[-1/sqrt(fan_in), 1/sqrt(fan_in))`.

use super::tensors::{Named, be};
use crate::learn::{LearnError, Rng};
use candle_core::{D, DType, Device, Tensor, Var};

/// One fully connected layer: `y = x W^T + b`.
#[derive(Debug, Clone)]
pub struct Layer {
    /// Weights, `[out, in]`.
    pub weight: Var,
    /// Biases, `[out]`.
    pub bias: Var,
}

impl Layer {
    fn new(
        inputs: usize,
        outputs: usize,
        rng: &mut Rng,
        device: &Device,
    ) -> Result<Self, LearnError> {
        let bound = 1.0 / (inputs as f64).sqrt();
        let mut draw = |n: usize| -> Vec<f32> {
            (0..n)
                .map(|_| (bound * (2.0 * rng.unit() - 1.0)) as f32)
                .collect()
        };
        let weight =
            Tensor::from_vec(draw(outputs * inputs), (outputs, inputs), device).map_err(be)?;
        let bias = Tensor::from_vec(draw(outputs), outputs, device).map_err(be)?;
        Ok(Self {
            weight: Var::from_tensor(&weight).map_err(be)?,
            bias: Var::from_tensor(&bias).map_err(be)?,
        })
    }

    fn forward(&self, x: &Tensor) -> candle_core::Result<Tensor> {
        x.matmul(&self.weight.t()?)?.broadcast_add(&self.bias)
    }
}

/// The dueling Q-network.
#[derive(Debug, Clone)]
pub struct DuelingNet {
    trunk: Vec<Layer>,
    value: Layer,
    advantage: Layer,
    inputs: usize,
    actions: usize,
}

impl DuelingNet {
    /// A network of `inputs` -> `hidden`... -> (1 value, `actions` advantages), drawn from `rng`.
    pub fn new(
        inputs: usize,
        hidden: &[usize],
        actions: usize,
        rng: &mut Rng,
        device: &Device,
    ) -> Result<Self, LearnError> {
        let mut trunk = Vec::with_capacity(hidden.len());
        let mut width = inputs;
        for &h in hidden {
            trunk.push(Layer::new(width, h, rng, device)?);
            width = h;
        }
        let value = Layer::new(width, 1, rng, device)?;
        let advantage = Layer::new(width, actions, rng, device)?;
        Ok(Self {
            trunk,
            value,
            advantage,
            inputs,
            actions,
        })
    }

    /// A copy with its own parameters (the target network at the start).
    pub fn clone_detached(&self) -> Result<Self, LearnError> {
        let copy = |l: &Layer| -> Result<Layer, LearnError> {
            // make_var (through Var::from_tensor of a non-variable) copies the storage.
            Ok(Layer {
                weight: Var::from_tensor(&l.weight.as_tensor().copy().map_err(be)?).map_err(be)?,
                bias: Var::from_tensor(&l.bias.as_tensor().copy().map_err(be)?).map_err(be)?,
            })
        };
        Ok(Self {
            trunk: self.trunk.iter().map(copy).collect::<Result<_, _>>()?,
            value: copy(&self.value)?,
            advantage: copy(&self.advantage)?,
            inputs: self.inputs,
            actions: self.actions,
        })
    }

    /// Q-values of a batch `[n, inputs]`: `[n, actions]`.
    pub fn forward(&self, x: &Tensor) -> candle_core::Result<Tensor> {
        let mut h = x.clone();
        for layer in &self.trunk {
            h = layer.forward(&h)?.relu()?;
        }
        let v = self.value.forward(&h)?;
        let a = self.advantage.forward(&h)?;
        let mean = a.mean_keepdim(D::Minus1)?;
        a.broadcast_sub(&mean)?.broadcast_add(&v)
    }

    /// Every parameter, in a fixed order (trunk first, then the value and advantage heads).
    pub fn vars(&self) -> Vec<&Var> {
        self.layers().flat_map(|l| [&l.weight, &l.bias]).collect()
    }

    fn layers(&self) -> impl Iterator<Item = &Layer> {
        self.trunk.iter().chain([&self.value, &self.advantage])
    }

    /// Input width and number of actions.
    pub fn shape(&self) -> (usize, usize) {
        (self.inputs, self.actions)
    }

    /// Set every parameter to `tau * other + (1 - tau) * self` (tau = 1: a copy).
    pub fn follow(&self, other: &Self, tau: f64) -> Result<(), LearnError> {
        for (mine, theirs) in self.vars().into_iter().zip(other.vars()) {
            let next = if tau >= 1.0 {
                theirs.as_tensor().copy().map_err(be)?
            } else {
                (theirs.as_tensor().affine(tau, 0.0).map_err(be)?
                    + mine.as_tensor().affine(1.0 - tau, 0.0).map_err(be)?)
                .map_err(be)?
            };
            mine.set(&next).map_err(be)?;
        }
        Ok(())
    }

    /// The parameters by name (`trunk.0.weight`, `value.bias`, ...), as the safetensors file keeps them.
    pub fn named(&self) -> Named {
        let mut out = Named::new();
        let names = (0..self.trunk.len())
            .map(|i| format!("trunk.{i}"))
            .chain(["value".into(), "advantage".into()]);
        for (name, layer) in names.zip(self.layers()) {
            out.insert(format!("{name}.weight"), layer.weight.as_tensor().clone());
            out.insert(format!("{name}.bias"), layer.bias.as_tensor().clone());
        }
        out
    }

    /// Set the parameters from [`DuelingNet::named`]'s tensors; a missing one, or one of another shape
    /// or type, is an error.
    pub fn load_named(&self, tensors: &Named) -> Result<(), LearnError> {
        for (name, tensor) in self.named() {
            let saved = tensors
                .get(&name)
                .ok_or_else(|| super::tensors::bad_save(format!("no tensor {name}")))?;
            if saved.dims() != tensor.dims() || saved.dtype() != DType::F32 {
                return Err(super::tensors::bad_save(format!(
                    "{name} is {:?} {:?}, this network has {:?} f32",
                    saved.dtype(),
                    saved.dims(),
                    tensor.dims()
                )));
            }
        }
        for (name, layer) in self.named_layers() {
            layer
                .weight
                .set(&tensors[&format!("{name}.weight")])
                .map_err(be)?;
            layer
                .bias
                .set(&tensors[&format!("{name}.bias")])
                .map_err(be)?;
        }
        Ok(())
    }

    fn named_layers(&self) -> Vec<(String, &Layer)> {
        let names = (0..self.trunk.len())
            .map(|i| format!("trunk.{i}"))
            .chain(["value".into(), "advantage".into()]);
        names.zip(self.layers()).collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn q_is_value_plus_centred_advantage_and_init_is_seeded() {
        let dev = Device::Cpu;
        let net = DuelingNet::new(4, &[8, 8], 3, &mut Rng::new(1), &dev).unwrap();
        let again = DuelingNet::new(4, &[8, 8], 3, &mut Rng::new(1), &dev).unwrap();
        let x = Tensor::from_vec(
            vec![0.1f32, -0.2, 0.3, 0.4, 1.0, 0.0, -1.0, 0.5],
            (2, 4),
            &dev,
        )
        .unwrap();
        let q = net.forward(&x).unwrap();
        assert_eq!(q.dims(), &[2, 3]);
        assert_eq!(
            q.to_vec2::<f32>().unwrap(),
            again.forward(&x).unwrap().to_vec2::<f32>().unwrap()
        );
        // mean_a Q = V: the advantages are centred.
        let mut h = x.clone();
        for l in &net.trunk {
            h = l.forward(&h).unwrap().relu().unwrap();
        }
        let v = net.value.forward(&h).unwrap().to_vec2::<f32>().unwrap();
        for (row, v) in q.to_vec2::<f32>().unwrap().iter().zip(v) {
            let mean: f32 = row.iter().sum::<f32>() / 3.0;
            assert!((mean - v[0]).abs() < 1e-6);
        }
        // A copy follows exactly; the bound of the uniform init holds.
        let other = DuelingNet::new(4, &[8, 8], 3, &mut Rng::new(2), &dev).unwrap();
        other.follow(&net, 1.0).unwrap();
        assert_eq!(
            other.forward(&x).unwrap().to_vec2::<f32>().unwrap(),
            q.to_vec2::<f32>().unwrap()
        );
        let w = net.trunk[0]
            .weight
            .as_tensor()
            .flatten_all()
            .unwrap()
            .to_vec1::<f32>()
            .unwrap();
        assert!(w.iter().all(|v| v.abs() <= 0.5));
    }
}
