//! PyTorch's `torch.optim.Adam` (no weight decay; CORL's optimizer for every network) over
//! candle [`Var`]s, with its moments and step count in the open: candle_nn's `AdamW` keeps
//! them private, and a checkpointed run must resume with the optimizer exactly where it was.
//! The update is candle's `AdamW` one with a zero decay (tests hold the two equal), which is
//! PyTorch's Adam with bias-corrected moments and `eps` added after the square root.
//!
//! On the CPU the update runs in place, one pass per moment and one for the parameter
//! ([`fused`]), instead of eleven tensor ops that each allocate a copy: an optimizer step of
//! a 2×256 critic pair was some 130 allocating passes. Each fused pass does the composed ops'
//! f32 arithmetic in their order, so the results are the same bits (held in the tests).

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
    /// Update in place on the CPU ([`fused`]); false takes the composed tensor ops everywhere
    /// (the baseline `policy bench --candle-baseline` measures).
    pub fused: bool,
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
            fused: true,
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
            if self.fused && theta.device().is_cpu() && theta.dtype() == candle_core::DType::F32 {
                let g = g.contiguous()?;
                m.inplace_op2(
                    &g,
                    &fused::Moment {
                        keep: BETA1,
                        square: false,
                    },
                )?;
                v.inplace_op2(
                    &g,
                    &fused::Moment {
                        keep: BETA2,
                        square: true,
                    },
                )?;
                theta.inplace_op3(
                    m,
                    v,
                    &fused::Update {
                        scale_m,
                        scale_v,
                        eps: EPS,
                        lr: self.lr,
                    },
                )?;
                continue;
            }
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

/// The in-place CPU passes of the update.
mod fused {
    use candle_core::{CpuStorage, InplaceOp2, InplaceOp3, Layout, Result, bail};

    fn slice<'a>(s: &'a CpuStorage, l: &Layout) -> Result<&'a [f32]> {
        match (s, l.contiguous_offsets()) {
            (CpuStorage::F32(d), Some((a, b))) => Ok(&d[a..b]),
            _ => bail!("adam: a contiguous f32 tensor"),
        }
    }

    fn slice_mut<'a>(s: &'a mut CpuStorage, l: &Layout) -> Result<&'a mut [f32]> {
        match (s, l.contiguous_offsets()) {
            (CpuStorage::F32(d), Some((a, b))) => Ok(&mut d[a..b]),
            _ => bail!("adam: a contiguous f32 tensor"),
        }
    }

    /// `x ← x·keep + g·(1 − keep)` (`g²` when `square`), as `(x * keep) + (g * (1 − keep))`
    /// computes it.
    pub struct Moment {
        pub keep: f64,
        pub square: bool,
    }

    impl InplaceOp2 for Moment {
        fn name(&self) -> &'static str {
            "adam-moment"
        }

        fn cpu_fwd(
            &self,
            dst: &mut CpuStorage,
            dst_l: &Layout,
            g: &CpuStorage,
            g_l: &Layout,
        ) -> Result<()> {
            let (keep, rest) = (self.keep as f32, (1.0 - self.keep) as f32);
            let g = slice(g, g_l)?;
            let x = slice_mut(dst, dst_l)?;
            if x.len() != g.len() {
                bail!("adam: {} moments for {} gradients", x.len(), g.len());
            }
            for (x, &g) in x.iter_mut().zip(g) {
                let g = if self.square { g * g } else { g };
                *x = (*x * keep + 0.0) + (g * rest + 0.0);
            }
            Ok(())
        }
    }

    /// `θ ← θ − lr · (m·scale_m) / (√(v·scale_v) + eps)`.
    pub struct Update {
        pub scale_m: f64,
        pub scale_v: f64,
        pub eps: f64,
        pub lr: f64,
    }

    impl InplaceOp3 for Update {
        fn name(&self) -> &'static str {
            "adam-update"
        }

        fn cpu_fwd(
            &self,
            dst: &mut CpuStorage,
            dst_l: &Layout,
            m: &CpuStorage,
            m_l: &Layout,
            v: &CpuStorage,
            v_l: &Layout,
        ) -> Result<()> {
            let (sm, sv) = (self.scale_m as f32, self.scale_v as f32);
            let (eps, lr) = (self.eps as f32, self.lr as f32);
            let (m, v) = (slice(m, m_l)?, slice(v, v_l)?);
            let theta = slice_mut(dst, dst_l)?;
            if theta.len() != m.len() || theta.len() != v.len() {
                bail!("adam: moments and parameters differ in size");
            }
            for ((t, &m), &v) in theta.iter_mut().zip(m).zip(v) {
                let adjusted = (m * sm + 0.0) / ((v * sv + 0.0).sqrt() * 1.0 + eps);
                *t -= adjusted * lr + 0.0;
            }
            Ok(())
        }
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

    /// Gradients through `x · Wᵀ` (how the nets use their weights) and a bias, as candle's
    /// AdamW moves them: the in-place passes take whatever layout backprop gives.
    #[test]
    fn matches_adamw_on_a_layer() -> Result<()> {
        let dev = Device::Cpu;
        let x = Tensor::new(&[[0.5f32, -1.0, 2.0], [1.5, 0.25, -0.75]], &dev)?;
        let y = Tensor::new(&[[1.0f32, 0.0], [-1.0, 2.0]], &dev)?;
        let w0 = Tensor::new(&[[0.1f32, 0.2, -0.3], [0.4, -0.5, 0.6]], &dev)?;
        let b0 = Tensor::new(&[0.05f32, -0.05], &dev)?;
        let loss = |w: &Var, b: &Var| -> Result<Tensor> {
            Ok((x
                .matmul(&w.as_tensor().t()?)?
                .broadcast_add(b.as_tensor())?
                - &y)?
                .sqr()?
                .mean_all()?)
        };
        let (w1, b1) = (Var::from_tensor(&w0)?, Var::from_tensor(&b0)?);
        let (w2, b2) = (Var::from_tensor(&w0)?, Var::from_tensor(&b0)?);
        let mut ours = Adam::new(vec![w1.clone(), b1.clone()], 0.01)?;
        let mut theirs = AdamW::new(
            vec![w2.clone(), b2.clone()],
            ParamsAdamW {
                lr: 0.01,
                beta1: BETA1,
                beta2: BETA2,
                eps: EPS,
                weight_decay: 0.0,
            },
        )?;
        for _ in 0..40 {
            ours.backward_step(&loss(&w1, &b1)?)?;
            theirs.backward_step(&loss(&w2, &b2)?)?;
        }
        for (a, b) in [(&w1, &w2), (&b1, &b2)] {
            assert_eq!(
                a.flatten_all()?.to_vec1::<f32>()?,
                b.flatten_all()?.to_vec1::<f32>()?
            );
        }
        assert_ne!(
            w1.flatten_all()?.to_vec1::<f32>()?,
            w0.flatten_all()?.to_vec1::<f32>()?
        );
        Ok(())
    }
}
