//! Per-dimension standardisation of vector inputs for training, folded into the first layer
//! afterwards.
//!
//! Why: D4RL observations range from about ±1 to several hundred (positions, velocities), and
//! unscaled inputs saturate the tanh head from the first step, so a model can fail to learn an
//! easy preference. Training runs on (x − μ)/σ with μ, σ over the whole dataset; when it ends,
//! every layer that reads raw inputs (the MLP's first layer, the transformer's observation and
//! action embeddings) absorbs the scaling: W' = W·diag(1/σ), b' = b − W·(μ/σ). The saved model
//! therefore takes raw inputs, artifacts keep their format, and relabelling needs nothing new.

use std::collections::HashMap;

use candle_core::Tensor;

use super::config::ModelKind;
use super::data::{Observations, Steps};
use super::error::Result;

/// Mean and standard deviation of every observation and action dimension.
#[derive(Clone, Debug, PartialEq)]
pub struct InputNorm {
    pub obs_mean: Vec<f32>,
    pub obs_std: Vec<f32>,
    pub act_mean: Vec<f32>,
    pub act_std: Vec<f32>,
}

/// Below this a dimension counts as constant and is only centred.
const MIN_STD: f64 = 1e-6;

fn moments(data: &[f32], dim: usize) -> (Vec<f32>, Vec<f32>) {
    let n = data.len().checked_div(dim).unwrap_or(0);
    let mut mean = vec![0f64; dim];
    let mut m2 = vec![0f64; dim];
    // Welford per dimension: one pass, stable for large offsets.
    for (i, row) in data.chunks_exact(dim.max(1)).enumerate().take(n) {
        let k = (i + 1) as f64;
        for (j, &v) in row.iter().enumerate() {
            let d = v as f64 - mean[j];
            mean[j] += d / k;
            m2[j] += d * (v as f64 - mean[j]);
        }
    }
    let std = m2
        .iter()
        .map(|&s| {
            let sd = if n > 1 { (s / n as f64).sqrt() } else { 0.0 };
            if sd < MIN_STD { 1.0 } else { sd as f32 }
        })
        .collect();
    (mean.into_iter().map(|m| m as f32).collect(), std)
}

fn standardise(data: &[f32], mean: &[f32], std: &[f32]) -> Vec<f32> {
    let dim = mean.len().max(1);
    let mut out = Vec::with_capacity(data.len());
    for row in data.chunks_exact(dim) {
        out.extend(
            row.iter()
                .zip(mean)
                .zip(std)
                .map(|((&v, &m), &s)| (v - m) / s),
        );
    }
    out
}

impl InputNorm {
    /// Statistics of `steps`; `None` for image observations (already scaled to [0, 1]).
    pub fn of(steps: &Steps) -> Option<Self> {
        let Observations::Vector { data, dim } = &steps.obs else {
            return None;
        };
        let (obs_mean, obs_std) = moments(data, *dim);
        let (act_mean, act_std) = moments(&steps.act, steps.act_dim);
        Some(Self {
            obs_mean,
            obs_std,
            act_mean,
            act_std,
        })
    }

    /// A standardised copy of `steps` (episode ends kept).
    pub fn apply(&self, steps: &Steps) -> Steps {
        let obs = match &steps.obs {
            Observations::Vector { data, dim } => Observations::Vector {
                data: standardise(data, &self.obs_mean, &self.obs_std),
                dim: *dim,
            },
            other => other.clone(),
        };
        Steps {
            obs,
            act: standardise(&steps.act, &self.act_mean, &self.act_std),
            act_dim: steps.act_dim,
            episode_ends: steps.episode_ends.clone(),
        }
    }

    /// Fold the standardisation into the raw-input layers of one member's tensors (named as
    /// the member's own variables, under `prefix`).
    pub fn fold(
        &self,
        kind: ModelKind,
        tensors: &mut HashMap<String, Tensor>,
        prefix: &str,
    ) -> Result<()> {
        let obs_act: Vec<(f32, f32)> = self
            .obs_mean
            .iter()
            .zip(&self.obs_std)
            .chain(self.act_mean.iter().zip(&self.act_std))
            .map(|(&m, &s)| (m, s))
            .collect();
        let obs: Vec<(f32, f32)> = obs_act[..self.obs_mean.len()].to_vec();
        let act: Vec<(f32, f32)> = obs_act[self.obs_mean.len()..].to_vec();
        match kind {
            // concat(obs, act, cond): the conditioning columns are not standardised.
            ModelKind::Mlp => fold_linear(tensors, &format!("{prefix}l0"), &obs_act),
            ModelKind::Transformer => {
                fold_linear(tensors, &format!("{prefix}obs_embed"), &obs)?;
                fold_linear(tensors, &format!("{prefix}act_embed"), &act)
            }
            ModelKind::Cnn => Ok(()),
        }
    }
}

/// W' = W·diag(1/σ), b' = b − W·(μ/σ) over the first `cols.len()` input columns.
fn fold_linear(
    tensors: &mut HashMap<String, Tensor>,
    name: &str,
    cols: &[(f32, f32)],
) -> Result<()> {
    let (wk, bk) = (format!("{name}.weight"), format!("{name}.bias"));
    let (Some(w), Some(b)) = (tensors.get(&wk), tensors.get(&bk)) else {
        return Err(super::error::config_err(format!(
            "model has no layer {name}"
        )));
    };
    let (out, inp) = w.dims2()?;
    let device = w.device().clone();
    let mut wv = w.flatten_all()?.to_vec1::<f32>()?;
    let mut bv = b.to_vec1::<f32>()?;
    for o in 0..out {
        let row = &mut wv[o * inp..(o + 1) * inp];
        let mut shift = 0f64;
        for (j, &(m, s)) in cols.iter().enumerate().take(inp) {
            row[j] /= s;
            shift += row[j] as f64 * m as f64;
        }
        bv[o] -= shift as f32;
    }
    tensors.insert(wk, Tensor::from_vec(wv, (out, inp), &device)?);
    tensors.insert(bk, Tensor::from_vec(bv, out, &device)?);
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn moments_are_per_dimension_and_constant_dimensions_keep_unit_scale() {
        let data = [1000.0, 5.0, 1002.0, 5.0, 1004.0, 5.0];
        let (m, s) = moments(&data, 2);
        assert_eq!(m, vec![1002.0, 5.0]);
        assert!((s[0] - (8.0f32 / 3.0).sqrt()).abs() < 1e-4);
        assert_eq!(s[1], 1.0);
    }

    #[test]
    fn folded_layer_on_raw_inputs_equals_layer_on_standardised_inputs() -> Result<()> {
        let dev = candle_core::Device::Cpu;
        let w = Tensor::new(&[[0.5f32, -1.0, 2.0], [1.5, 0.25, -0.5]], &dev)?;
        let b = Tensor::new(&[0.1f32, -0.2], &dev)?;
        let cols = [(1000.0f32, 4.0f32), (-3.0, 0.5)]; // third column (conditioning) untouched
        let x = [1010.0f32, -2.0, 0.7];
        let z: Vec<f32> = vec![(x[0] - 1000.0) / 4.0, (x[1] + 3.0) / 0.5, x[2]];
        let want = (w
            .matmul(&Tensor::new(z.as_slice(), &dev)?.unsqueeze(1)?)?
            .squeeze(1)?
            + &b)?;
        let mut t = HashMap::from([("l.weight".to_string(), w), ("l.bias".to_string(), b)]);
        fold_linear(&mut t, "l", &cols)?;
        let got = (t["l.weight"]
            .matmul(&Tensor::new(x.as_slice(), &dev)?.unsqueeze(1)?)?
            .squeeze(1)?
            + &t["l.bias"])?;
        for (g, w) in got.to_vec1::<f32>()?.iter().zip(want.to_vec1::<f32>()?) {
            assert!((g - w).abs() < 1e-3, "{g} vs {w}");
        }
        Ok(())
    }
}
