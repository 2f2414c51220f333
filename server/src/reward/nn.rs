//! Small building blocks shared by the models: seeded parameter initialisation, a layer norm and
//! a dropout that gradients flow through, and fast seeded noise.
//!
//! Why not candle-nn's own: in candle 0.11.1 the CPU RNG cannot be seeded
//! (`Device::set_seed` bails on CPU), so `VarMap` initialisation and `ops::dropout` are not
//! reproducible; and `candle_nn::LayerNorm::forward` / `ops::softmax_last_dim` use fused kernels
//! registered with `apply_op*_no_bwd`, which silently stop gradients. Everything here is built
//! from differentiable primitive ops instead.

use std::collections::HashMap;
use std::sync::Mutex;

use candle_core::{D, DType, Device, Module, Shape, Tensor, Var};
use candle_nn::init::{FanInOut, Init, NormalOrUniform};
use candle_nn::var_builder::SimpleBackend;
use candle_nn::{Linear, VarBuilder, VarMap};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use super::error::Result;

/// A `VarMap` whose missing variables are initialised from a seeded RNG, so that two training
/// runs with the same seed start from the same weights.
pub struct SeededVarMap {
    map: VarMap,
    rng: Mutex<ChaCha8Rng>,
}

impl SeededVarMap {
    /// A fresh store and a `VarBuilder` over it whose variables live on `device`; the `VarMap`
    /// handle gives the trainable variables afterwards. The values are drawn on the host, so
    /// a seed gives the same initial weights on every device.
    pub fn builder(seed: u64, device: &Device) -> (VarMap, VarBuilder<'static>) {
        let map = VarMap::new();
        let store = SeededVarMap {
            map: map.clone(),
            rng: Mutex::new(ChaCha8Rng::seed_from_u64(seed)),
        };
        let vb = VarBuilder::from_backend(Box::new(store), DType::F32, device.clone());
        (map, vb)
    }
}

fn sample_init(init: Init, shape: &Shape, rng: &mut ChaCha8Rng) -> Vec<f32> {
    let n = shape.elem_count();
    let normal = |rng: &mut ChaCha8Rng, mean: f64, std: f64| -> f32 {
        // Box-Muller; 1 - u keeps the log argument in (0, 1].
        let u1: f64 = 1.0 - rng.r#gen::<f64>();
        let u2: f64 = rng.r#gen::<f64>();
        (mean + std * (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos()) as f32
    };
    match init {
        Init::Const(c) => vec![c as f32; n],
        Init::Uniform { lo, up } => (0..n).map(|_| rng.gen_range(lo..=up) as f32).collect(),
        Init::Randn { mean, stdev } => (0..n).map(|_| normal(rng, mean, stdev)).collect(),
        Init::Kaiming {
            dist,
            fan,
            non_linearity,
        } => {
            let fan = match fan {
                FanInOut::FanIn => FanInOut::FanIn.for_shape(shape),
                FanInOut::FanOut => FanInOut::FanOut.for_shape(shape),
            };
            let std = non_linearity.gain() / (fan.max(1) as f64).sqrt();
            match dist {
                NormalOrUniform::Uniform => {
                    let b = 3f64.sqrt() * std;
                    (0..n).map(|_| rng.gen_range(-b..=b) as f32).collect()
                }
                NormalOrUniform::Normal => (0..n).map(|_| normal(rng, 0.0, std)).collect(),
            }
        }
    }
}

impl SimpleBackend for SeededVarMap {
    fn get(
        &self,
        s: Shape,
        name: &str,
        h: Init,
        dtype: DType,
        dev: &Device,
    ) -> candle_core::Result<Tensor> {
        let mut data = self
            .map
            .data()
            .lock()
            .map_err(|_| candle_core::Error::Msg("variable store lock poisoned".into()))?;
        if let Some(var) = data.get(name) {
            if var.shape() != &s {
                candle_core::bail!("shape mismatch on {name}: {s:?} <> {:?}", var.shape())
            }
            return Ok(var.as_tensor().clone());
        }
        let values = {
            let mut rng = self
                .rng
                .lock()
                .map_err(|_| candle_core::Error::Msg("rng lock poisoned".into()))?;
            sample_init(h, &s, &mut rng)
        };
        let t = Tensor::from_vec(values, s, dev)?.to_dtype(dtype)?;
        let var = Var::from_tensor(&t)?;
        let out = var.as_tensor().clone();
        data.insert(name.to_string(), var);
        Ok(out)
    }

    fn get_unchecked(
        &self,
        name: &str,
        _dtype: DType,
        _dev: &Device,
    ) -> candle_core::Result<Tensor> {
        let data = self
            .map
            .data()
            .lock()
            .map_err(|_| candle_core::Error::Msg("variable store lock poisoned".into()))?;
        match data.get(name) {
            Some(v) => Ok(v.as_tensor().clone()),
            None => candle_core::bail!("no variable named {name}"),
        }
    }

    fn contains_tensor(&self, name: &str) -> bool {
        self.map
            .data()
            .lock()
            .map(|d| d.contains_key(name))
            .unwrap_or(false)
    }
}

/// The trainable variables of one model, sorted by name so optimiser state lines up run to run.
pub fn sorted_vars(map: &VarMap) -> Result<Vec<Var>> {
    let data = map
        .data()
        .lock()
        .map_err(|_| candle_core::Error::Msg("variable store lock poisoned".into()))?;
    let mut named: Vec<(&String, &Var)> = data.iter().collect();
    named.sort_by(|a, b| a.0.cmp(b.0));
    Ok(named.into_iter().map(|(_, v)| v.clone()).collect())
}

/// Detached copies of all variables, keyed by name: what is saved and what a frozen model is
/// rebuilt from.
pub fn snapshot(map: &VarMap) -> Result<HashMap<String, Tensor>> {
    let data = map
        .data()
        .lock()
        .map_err(|_| candle_core::Error::Msg("variable store lock poisoned".into()))?;
    data.iter()
        .map(|(k, v)| Ok((k.clone(), v.as_tensor().detach().copy()?)))
        .collect()
}

/// PyTorch's default `nn.Linear` initialisation (uniform ±1/sqrt(fan_in) for weight and bias),
/// which the reference code relies on; candle's `linear` uses Kaiming-normal weights instead.
pub fn linear(in_dim: usize, out_dim: usize, vb: VarBuilder) -> Result<Linear> {
    let bound = 1.0 / (in_dim.max(1) as f64).sqrt();
    let init = Init::Uniform {
        lo: -bound,
        up: bound,
    };
    let w = vb.get_with_hints((out_dim, in_dim), "weight", init)?;
    let b = vb.get_with_hints(out_dim, "bias", init)?;
    Ok(Linear::new(w, Some(b)))
}

/// GPT-2 style initialisation (normal, std 0.02, zero bias) for the transformer's projections.
pub fn linear_gpt(in_dim: usize, out_dim: usize, vb: VarBuilder) -> Result<Linear> {
    let w = vb.get_with_hints(
        (out_dim, in_dim),
        "weight",
        Init::Randn {
            mean: 0.0,
            stdev: 0.02,
        },
    )?;
    let b = vb.get_with_hints(out_dim, "bias", Init::Const(0.0))?;
    Ok(Linear::new(w, Some(b)))
}

/// Layer norm over the last dimension that gradients flow through: the fused op of
/// [`super::ops`] (CPU), or the same math composed of primitive ops (other devices, or
/// `fused == false`).
#[derive(Clone, Debug)]
pub struct LayerNorm {
    weight: Tensor,
    bias: Tensor,
    eps: f32,
    fused: bool,
}

impl LayerNorm {
    pub fn new(dim: usize, vb: VarBuilder, fused: bool) -> Result<Self> {
        let weight = vb.get_with_hints(dim, "weight", Init::Const(1.0))?;
        let bias = vb.get_with_hints(dim, "bias", Init::Const(0.0))?;
        Ok(Self {
            weight,
            bias,
            eps: 1e-5,
            fused,
        })
    }

    /// Scale, shift and epsilon (for kernels that apply the norm themselves).
    pub fn parts(&self) -> (&Tensor, &Tensor, f32) {
        (&self.weight, &self.bias, self.eps)
    }

    pub fn forward(&self, x: &Tensor) -> Result<Tensor> {
        Ok(if self.fused {
            super::ops::layer_norm(x, &self.weight, &self.bias, self.eps)?
        } else {
            super::ops::composed_layer_norm(x, &self.weight, &self.bias, self.eps)?
        })
    }
}

/// Softmax over the last dimension that gradients flow through (see the module header).
pub fn softmax_last(x: &Tensor) -> Result<Tensor> {
    Ok(candle_nn::ops::softmax(x, D::Minus1)?)
}

/// SplitMix64: a tiny seeded generator for dropout masks, where millions of values per batch
/// are needed and ChaCha would be a visible share of an epoch.
#[derive(Clone, Debug)]
pub struct FastRng(u64);

impl FastRng {
    pub fn new(seed: u64) -> Self {
        Self(seed ^ 0x9E37_79B9_7F4A_7C15)
    }

    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// Fill `out` with an inverted-dropout mask (the values [`Self::dropout_mask`] gives).
    pub fn fill_dropout(&mut self, out: &mut [f32], p: f32) {
        let keep = 1.0 / (1.0 - p);
        let threshold = (p as f64 * u32::MAX as f64) as u32;
        for pair in out.chunks_mut(2) {
            let r = self.next_u64();
            for (slot, half) in pair.iter_mut().zip([r as u32, (r >> 32) as u32]) {
                *slot = if half < threshold { 0.0 } else { keep };
            }
        }
    }

    /// Inverted-dropout mask: 0 with probability `p`, else 1/(1-p).
    pub fn dropout_mask(&mut self, n: usize, p: f32) -> Vec<f32> {
        let keep = 1.0 / (1.0 - p);
        // Compare 32-bit halves against p scaled to u32 so one draw yields two decisions.
        let threshold = (p as f64 * u32::MAX as f64) as u32;
        let mut out = Vec::with_capacity(n);
        while out.len() < n {
            let r = self.next_u64();
            for half in [r as u32, (r >> 32) as u32] {
                if out.len() < n {
                    out.push(if half < threshold { 0.0 } else { keep });
                }
            }
        }
        out
    }
}

/// Dropout with a seeded mask; `rng == None` means evaluation mode.
pub fn dropout(x: &Tensor, p: f32, rng: Option<&mut FastRng>) -> Result<Tensor> {
    match rng {
        Some(rng) if p > 0.0 => {
            let mask = rng.dropout_mask(x.elem_count(), p);
            let mask = Tensor::from_vec(mask, x.shape(), x.device())?;
            Ok((x * mask)?)
        }
        _ => Ok(x.clone()),
    }
}

/// Hidden-layer activation: the paper says ReLU, the reference code uses LeakyReLU.
pub fn activate(x: &Tensor, act: super::config::Activation, slope: f64) -> Result<Tensor> {
    Ok(match act {
        super::config::Activation::Relu => x.relu()?,
        super::config::Activation::LeakyRelu => {
            // relu(x)(1-s) + s·x: candle's `maximum`/`minimum` backward costs about ten
            // full-size ops, relu's three.
            (x.relu()?.affine(1.0 - slope, 0.0)? + x.affine(slope, 0.0)?)?
        }
    })
}

/// Apply a linear layer to any tensor whose last dimension is the input size.
pub fn apply(l: &Linear, x: &Tensor) -> Result<Tensor> {
    Ok(l.forward(x)?)
}

/// [`apply`] with the bias as the fused op of [`super::ops::bias_add`] when `fused` (the
/// transformer's `fused_cpu`) and the tensor is on the CPU; candle's `Linear` otherwise.
pub fn apply_fused(l: &Linear, x: &Tensor, fused: bool) -> Result<Tensor> {
    let Some(b) = l.bias().filter(|_| fused && x.device().is_cpu()) else {
        return apply(l, x);
    };
    let dims = x.dims();
    let inner = dims.last().copied().unwrap_or(1);
    // One 2-D product for any leading shape (a batched matmul would sum per-batch weight
    // gradients in its backward).
    let rows = x.elem_count() / inner.max(1);
    let y = x
        .contiguous()?
        .reshape((rows, inner))?
        .matmul(&l.weight().t()?)?;
    let mut out = dims.to_vec();
    if let Some(last) = out.last_mut() {
        *last = y.dim(1)?;
    }
    Ok(super::ops::bias_add(&y, b)?.reshape(out)?)
}
