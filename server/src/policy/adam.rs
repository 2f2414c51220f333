//! PyTorch's `torch.optim.Adam` (no weight decay; CORL's optimizer for every network) over
//! candle [`Var`]s, with its moments and step count in the open: candle_nn's `AdamW` keeps
//! them private, and a checkpointed run must resume with the optimizer exactly where it was.
//! The update is candle's `AdamW` one with a zero decay (tests hold the two equal), which is
//! PyTorch's Adam with bias-corrected moments and `eps` added after the square root.

use candle_core::backprop::GradStore;
use candle_core::{Tensor, Var};

use super::Result;

pub struct Adam {
    vars: Vec<Var>,
    /// First and second moments, one per var, as vars so a checkpoint can set them.
    m: Vec<Var>,
    v: Vec<Var>,
    /// Updates made so far (the bias corrections' exponent).
    pub t: u64,
    pub lr: f64,
}

const BETA1: f64 = 0.9;
const BETA2: f64 = 0.999;
const EPS: f64 = 1e-8;

impl Adam {
    pub fn new(vars: Vec<Var>, lr: f64) -> Result<Self> {
        let zeros = |v: &Var| -> Result<Var> { Ok(Var::zeros(v.shape(), v.dtype(), v.device())?) };
        Ok(Adam {
            m: vars.iter().map(zeros).collect::<Result<_>>()?,
            v: vars.iter().map(zeros).collect::<Result<_>>()?,
            vars,
            t: 0,
            lr,
        })
    }

    pub fn backward_step(&mut self, loss: &Tensor) -> Result<()> {
        let grads = loss.backward()?;
        self.step(&grads)
    }

    pub fn step(&mut self, grads: &GradStore) -> Result<()> {
        self.t += 1;
        let t = self.t.min(i32::MAX as u64) as i32;
        let scale_m = 1.0 / (1.0 - BETA1.powi(t));
        let scale_v = 1.0 / (1.0 - BETA2.powi(t));
        for ((theta, m), v) in self.vars.iter().zip(&self.m).zip(&self.v) {
            let Some(g) = grads.get(theta) else { continue };
            let next_m = ((m.as_tensor() * BETA1)? + (g * (1.0 - BETA1))?)?;
            let next_v = ((v.as_tensor() * BETA2)? + (g.sqr()? * (1.0 - BETA2))?)?;
            let m_hat = (&next_m * scale_m)?;
            let v_hat = (&next_v * scale_v)?;
            let adjusted = (m_hat / (v_hat.sqrt()? + EPS)?)?;
            let next_theta = (theta.as_tensor() - (adjusted * self.lr)?)?;
            m.set(&next_m)?;
            v.set(&next_v)?;
            theta.set(&next_theta)?;
        }
        Ok(())
    }

    /// The moments under `{prefix}.m{i}` / `{prefix}.v{i}`, for a checkpoint.
    pub fn state_vars(&self, prefix: &str) -> Vec<(String, &Var)> {
        let m = self.m.iter().enumerate();
        let v = self.v.iter().enumerate();
        m.map(|(i, x)| (format!("{prefix}.m{i}"), x))
            .chain(v.map(|(i, x)| (format!("{prefix}.v{i}"), x)))
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use candle_core::Device;
    use candle_nn::{AdamW, Optimizer, ParamsAdamW};

    /// The same steps through candle's AdamW with no decay land on the same parameters.
    #[test]
    fn matches_candles_adamw_without_decay() -> Result<()> {
        let dev = Device::Cpu;
        let init = Tensor::new(&[[0.3f32, -1.2, 2.0], [0.7, 0.0, -0.4]], &dev)?;
        let target = Tensor::new(&[[1.0f32, 2.0, -3.0], [0.5, -0.5, 0.25]], &dev)?;
        let a = Var::from_tensor(&init)?;
        let b = Var::from_tensor(&init)?;
        let mut ours = Adam::new(vec![a.clone()], 0.05)?;
        let mut theirs = AdamW::new(
            vec![b.clone()],
            ParamsAdamW {
                lr: 0.05,
                beta1: BETA1,
                beta2: BETA2,
                eps: EPS,
                weight_decay: 0.0,
            },
        )?;
        for _ in 0..25 {
            ours.backward_step(&(a.as_tensor() - &target)?.sqr()?.sum_all()?)?;
            theirs.backward_step(&(b.as_tensor() - &target)?.sqr()?.sum_all()?)?;
        }
        let (x, y) = (
            a.flatten_all()?.to_vec1::<f32>()?,
            b.flatten_all()?.to_vec1::<f32>()?,
        );
        assert_eq!(x, y);
        assert_eq!(ours.t, 25);
        assert_eq!(ours.state_vars("o").len(), 2);
        Ok(())
    }
}
