//! The networks of the algorithms, as CORL builds them: MLPs of `Linear` + ReLU, initialized
//! as PyTorch's `nn.Linear` (weights and biases uniform in ±1/√fan_in) from a seeded generator,
//! so that a seed decides a run. Parameters are candle [`Var`]s named `{net}.l{i}.weight` /
//! `.bias` (`{net}.log_std` for IQL's Gaussian actor), which is also how artifacts store them.

use std::collections::HashMap;

use candle_core::{D, DType, Device, Tensor, Var};
use rand::Rng;
use rand_distr::{Distribution, StandardNormal};

use super::{PolicyError, Result};

/// One affine layer, weight `[out, in]` as in PyTorch.
pub struct Dense {
    pub w: Var,
    pub b: Var,
}

impl Dense {
    pub fn new(rng: &mut impl Rng, fan_in: usize, out: usize, dev: &Device) -> Result<Self> {
        let bound = 1.0 / (fan_in as f32).sqrt();
        let mut draw =
            |n: usize| -> Vec<f32> { (0..n).map(|_| rng.gen_range(-bound..bound)).collect() };
        let w = Tensor::from_vec(draw(out * fan_in), (out, fan_in), dev)?;
        let b = Tensor::from_vec(draw(out), out, dev)?;
        Ok(Dense {
            w: Var::from_tensor(&w)?,
            b: Var::from_tensor(&b)?,
        })
    }

    /// PyTorch's `nn.init.orthogonal_` (the Q factor of a standard-normal matrix, signs fixed
    /// by R's diagonal) times `gain`, with a zero bias: CORL's CQL critics.
    pub fn orthogonal(
        rng: &mut impl Rng,
        fan_in: usize,
        out: usize,
        gain: f64,
        dev: &Device,
    ) -> Result<Self> {
        // Gram-Schmidt on the columns of the tall orientation gives R a positive diagonal,
        // which is what `q *= sign(diag(r))` makes of a Householder QR.
        let (rows, cols) = (out.max(fan_in), out.min(fan_in));
        let mut a: Vec<Vec<f64>> = (0..cols)
            .map(|_| (0..rows).map(|_| StandardNormal.sample(rng)).collect())
            .collect();
        for j in 0..cols {
            let (done, rest) = a.split_at_mut(j);
            let v = &mut rest[0];
            for q in done.iter() {
                let dot: f64 = v.iter().zip(q).map(|(x, y)| x * y).sum();
                v.iter_mut().zip(q).for_each(|(x, y)| *x -= dot * y);
            }
            let norm = v.iter().map(|x| x * x).sum::<f64>().sqrt();
            let norm = norm.max(f64::MIN_POSITIVE);
            v.iter_mut().for_each(|x| *x /= norm);
        }
        // `a[j]` is column j of the tall Q; the weight is `[out, in]`.
        let w: Vec<f32> = (0..out)
            .flat_map(|o| {
                let a = &a;
                (0..fan_in).map(move |i| {
                    let q = if out >= fan_in { a[i][o] } else { a[o][i] };
                    (gain * q) as f32
                })
            })
            .collect();
        Dense::unbiased(w, fan_in, out, dev)
    }

    /// A layer of weights `w` (`[out, in]`, row-major) and a zero bias.
    fn unbiased(w: Vec<f32>, fan_in: usize, out: usize, dev: &Device) -> Result<Self> {
        Ok(Dense {
            w: Var::from_tensor(&Tensor::from_vec(w, (out, fan_in), dev)?)?,
            b: Var::zeros(out, DType::F32, dev)?,
        })
    }

    /// `nn.init.xavier_uniform_` (bound `gain·√(6 / (fan_in + fan_out))`), zero bias.
    pub fn xavier_uniform(
        rng: &mut impl Rng,
        fan_in: usize,
        out: usize,
        gain: f64,
        dev: &Device,
    ) -> Result<Self> {
        let bound = (gain * (6.0 / (fan_in + out) as f64).sqrt()) as f32;
        let w: Vec<f32> = (0..out * fan_in)
            .map(|_| rng.gen_range(-bound..bound))
            .collect();
        Dense::unbiased(w, fan_in, out, dev)
    }

    pub fn forward(&self, x: &Tensor) -> Result<Tensor> {
        Ok(x.matmul(&self.w.as_tensor().t()?)?
            .broadcast_add(self.b.as_tensor())?)
    }
}

/// `Linear` layers with ReLU between them (none after the last).
pub struct Mlp {
    pub layers: Vec<Dense>,
}

impl Mlp {
    /// Layer widths `dims[0] -> dims[1] -> ... -> dims[last]`.
    pub fn new(rng: &mut impl Rng, dims: &[usize], dev: &Device) -> Result<Self> {
        let layers = dims
            .windows(2)
            .map(|w| Dense::new(rng, w[0], w[1], dev))
            .collect::<Result<Vec<_>>>()?;
        Ok(Mlp { layers })
    }

    pub fn forward(&self, x: &Tensor) -> Result<Tensor> {
        let mut h = x.clone();
        for (i, l) in self.layers.iter().enumerate() {
            h = l.forward(&h)?;
            if i + 1 < self.layers.len() {
                h = h.relu()?;
            }
        }
        Ok(h)
    }

    /// The forward pass with leaky ReLU of `slope` between layers (0: ReLU), for nets
    /// taken over from a reward-model predictor.
    pub fn forward_leaky(&self, x: &Tensor, slope: f64) -> Result<Tensor> {
        let mut h = x.clone();
        for (i, l) in self.layers.iter().enumerate() {
            h = l.forward(&h)?;
            if i + 1 < self.layers.len() {
                h = (h.relu()? - (h.neg()?.relu()? * slope)?)?;
            }
        }
        Ok(h)
    }

    pub fn vars(&self) -> Vec<Var> {
        self.layers
            .iter()
            .flat_map(|l| [l.w.clone(), l.b.clone()])
            .collect()
    }

    /// Every parameter under its artifact name (checkpoints).
    pub fn state_vars(&self, prefix: &str) -> Vec<(String, &Var)> {
        let mut out = Vec::with_capacity(2 * self.layers.len());
        for (i, l) in self.layers.iter().enumerate() {
            out.push((format!("{prefix}.l{i}.weight"), &l.w));
            out.push((format!("{prefix}.l{i}.bias"), &l.b));
        }
        out
    }

    pub fn named(&self, prefix: &str, out: &mut HashMap<String, Tensor>) {
        for (i, l) in self.layers.iter().enumerate() {
            out.insert(format!("{prefix}.l{i}.weight"), l.w.as_tensor().clone());
            out.insert(format!("{prefix}.l{i}.bias"), l.b.as_tensor().clone());
        }
    }

    /// The MLP with widths `dims` from tensors `{prefix}.l{i}.*`, shapes checked.
    pub fn from_named(
        tensors: &HashMap<String, Tensor>,
        prefix: &str,
        dims: &[usize],
    ) -> Result<Self> {
        let mut layers = Vec::new();
        for (i, w) in dims.windows(2).enumerate() {
            let get =
                |p: &str, shape: &[usize]| named_var(tensors, &format!("{prefix}.l{i}.{p}"), shape);
            layers.push(Dense {
                w: get("weight", &[w[1], w[0]])?,
                b: get("bias", &[w[1]])?,
            });
        }
        Ok(Mlp { layers })
    }

    /// Sets every parameter to `tau · source + (1 − tau) · self` (`tau = 1` copies).
    pub fn soft_update(&self, source: &Mlp, tau: f64) -> Result<()> {
        soft_update(&self.vars(), &source.vars(), tau)
    }

    /// A copy with its own parameters (target networks).
    pub fn duplicate(&self) -> Result<Mlp> {
        let layers = self
            .layers
            .iter()
            .map(|l| {
                Ok(Dense {
                    w: Var::from_tensor(&l.w.as_tensor().copy()?)?,
                    b: Var::from_tensor(&l.b.as_tensor().copy()?)?,
                })
            })
            .collect::<Result<Vec<_>>>()?;
        Ok(Mlp { layers })
    }
}

/// Sets each of `targets` to `tau · source + (1 − tau) · target` (`tau = 1` copies).
pub fn soft_update(targets: &[Var], sources: &[Var], tau: f64) -> Result<()> {
    for (t, s) in targets.iter().zip(sources) {
        let v = if tau >= 1.0 {
            s.as_tensor().copy()?
        } else {
            ((t.as_tensor() * (1.0 - tau))? + (s.as_tensor() * tau)?)?
        };
        t.set(&v)?;
    }
    Ok(())
}

/// A tensor of `tensors` by name as an f32 var, its shape checked (artifacts and checkpoints).
pub fn named_var(tensors: &HashMap<String, Tensor>, name: &str, shape: &[usize]) -> Result<Var> {
    let t = tensors
        .get(name)
        .ok_or_else(|| PolicyError::Config(format!("the policy has no tensor {name}")))?;
    if t.dims() != shape {
        return Err(PolicyError::Config(format!(
            "tensor {name} has shape {:?}, expected {shape:?}",
            t.dims()
        )));
    }
    Ok(Var::from_tensor(&t.to_dtype(DType::F32)?)?)
}

/// Widths of an MLP from `input` through `hidden` to `output`.
pub fn dims(input: usize, hidden: &[usize], output: usize) -> Vec<usize> {
    std::iter::once(input)
        .chain(hidden.iter().copied())
        .chain(std::iter::once(output))
        .collect()
}

/// The deterministic actor: `max_action · tanh(mlp(obs))`.
pub struct Actor {
    pub net: Mlp,
    pub max_action: f64,
}

impl Actor {
    pub fn forward(&self, obs: &Tensor) -> Result<Tensor> {
        Ok((self.net.forward(obs)?.tanh()? * self.max_action)?)
    }
}

/// IQL's Gaussian actor (CORL `GaussianPolicy`): mean `tanh(mlp(obs))`, a state-independent
/// `log_std` clamped to [−20, 2]; acting takes the mean times `max_action`.
pub struct GaussianActor {
    pub net: Mlp,
    pub log_std: Var,
    pub max_action: f64,
}

pub const LOG_STD_MIN: f64 = -20.0;
pub const LOG_STD_MAX: f64 = 2.0;

impl GaussianActor {
    pub fn mean(&self, obs: &Tensor) -> Result<Tensor> {
        Ok(self.net.forward(obs)?.tanh()?)
    }

    /// Sum over action dimensions of the log density of `act` (in the mean's units, i.e.
    /// divided by `max_action`, as CORL feeds the dataset's actions with `max_action = 1`).
    pub fn log_prob(&self, obs: &Tensor, act: &Tensor) -> Result<Tensor> {
        let mean = self.mean(obs)?;
        let log_std = self.log_std.as_tensor().clamp(LOG_STD_MIN, LOG_STD_MAX)?;
        let inv_var = (log_std.clone() * -2.0)?.exp()?;
        let z2 = (act - &mean)?.sqr()?.broadcast_mul(&inv_var)?;
        let half_log_2pi = 0.5 * (2.0 * std::f64::consts::PI).ln();
        let per_dim = ((z2 * -0.5)?.broadcast_sub(&log_std)? - half_log_2pi)?;
        Ok(per_dim.sum(D::Minus1)?)
    }

    pub fn act(&self, obs: &Tensor) -> Result<Tensor> {
        Ok((self.mean(obs)? * self.max_action)?)
    }

    pub fn vars(&self) -> Vec<Var> {
        let mut v = self.net.vars();
        v.push(self.log_std.clone());
        v
    }
}

/// `Q(s, a) = mlp([s, a])`, shape `[B]`.
pub fn q_value(net: &Mlp, obs: &Tensor, act: &Tensor) -> Result<Tensor> {
    let x = Tensor::cat(&[obs, act], 1)?;
    Ok(net.forward(&x)?.squeeze(1)?)
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;
    use rand_chacha::ChaCha8Rng;

    #[test]
    fn gaussian_log_prob_is_the_normal_density() {
        let dev = Device::Cpu;
        let mut rng = ChaCha8Rng::seed_from_u64(3);
        let net = Mlp::new(&mut rng, &[2, 4, 2], &dev).expect("net");
        let log_std =
            Var::from_tensor(&Tensor::new(&[-0.5f32, 0.3], &dev).expect("t")).expect("var");
        let actor = GaussianActor {
            net,
            log_std,
            max_action: 1.0,
        };
        let obs = Tensor::new(&[[0.1f32, -0.2], [0.5, 0.7]], &dev).expect("obs");
        let act = Tensor::new(&[[0.3f32, -0.4], [-0.9, 0.2]], &dev).expect("act");
        let got = actor
            .log_prob(&obs, &act)
            .and_then(|t| Ok(t.to_vec1::<f32>()?))
            .expect("log prob");
        let mean = actor
            .mean(&obs)
            .and_then(|t| Ok(t.to_vec2::<f32>()?))
            .expect("mean");
        let acts = [[0.3f64, -0.4], [-0.9, 0.2]];
        for b in 0..2 {
            let mut want = 0f64;
            for (j, ls) in [-0.5f64, 0.3].iter().enumerate() {
                let s = ls.exp();
                let z = (acts[b][j] - f64::from(mean[b][j])) / s;
                want += -0.5 * z * z - ls - 0.5 * (2.0 * std::f64::consts::PI).ln();
            }
            assert!(
                (f64::from(got[b]) - want).abs() < 1e-5,
                "{} vs {want}",
                got[b]
            );
        }
    }

    #[test]
    fn soft_update_moves_targets_by_tau() {
        let dev = Device::Cpu;
        let mut rng = ChaCha8Rng::seed_from_u64(1);
        let a = Mlp::new(&mut rng, &[3, 2], &dev).expect("a");
        let b = Mlp::new(&mut rng, &[3, 2], &dev).expect("b");
        let before = b.layers[0].w.as_tensor().to_vec2::<f32>().expect("v");
        let src = a.layers[0].w.as_tensor().to_vec2::<f32>().expect("v");
        b.soft_update(&a, 0.25).expect("update");
        let after = b.layers[0].w.as_tensor().to_vec2::<f32>().expect("v");
        for i in 0..2 {
            for j in 0..3 {
                let want = 0.25 * src[i][j] + 0.75 * before[i][j];
                assert!((after[i][j] - want).abs() < 1e-6);
            }
        }
        let bound = 1.0 / 3f32.sqrt();
        assert!(src.iter().flatten().all(|w| w.abs() <= bound));
    }
}
