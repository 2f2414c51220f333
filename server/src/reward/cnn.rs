//! CNN reward model for image observations (paper appendix "Reward Model Structure", **CNN**):
//! Nature-DQN convolutions (32 k8 s4, 64 k4 s2, 64 k3 s1), then the MLP trunk of 3 × 256 and a
//! linear output with no activation (the paper found tanh unstable on images). Actions are
//! ignored, as in the reference code.
//!
//! Convolutions run as the fused CPU op of [`super::conv`] (`cnn.fused_cpu`, on by default).
//! Inputs are `[N, C, H, W]` bytes scaled to [0, 1]; the flattened size after the convolutions
//! is computed from the image shape at construction, so any size the kernels fit works.

use candle_core::{Device, Tensor};
use candle_nn::{Linear, VarBuilder};

use super::config::{CnnConfig, ConvLayer};
use super::conv::{ConvOp, conv2d};
use super::error::{Result, config_err};
use super::nn;

/// One convolution with bias; parameters `weight` `[OC, C, K, K]` and `bias` `[OC]`, as
/// candle-nn's `Conv2d` names them.
#[derive(Clone, Debug)]
struct Conv {
    w: Tensor,
    b: Tensor,
    op: ConvOp,
}

impl Conv {
    fn forward(&self, x: &Tensor, fused: bool) -> Result<Tensor> {
        Ok(conv2d(x, &self.w, Some(&self.b), self.op, fused)?)
    }
}

#[derive(Clone, Debug)]
pub struct RewardCnn {
    convs: Vec<Conv>,
    layers: Vec<Linear>,
    head: Linear,
    cfg: CnnConfig,
    flat: usize,
}

/// Output side of a valid (unpadded) convolution, or `None` when the kernel does not fit.
fn conv_out(size: usize, kernel: usize, stride: usize) -> Option<usize> {
    size.checked_sub(kernel).map(|d| d / stride + 1)
}

/// The `[C, H, W]` after valid convolutions `convs` of a `[C, H, W]` image, or the first layer
/// whose kernel does not fit with the `H, W` it got (the policy's image nets use it too).
pub fn trunk_output(
    convs: &[ConvLayer],
    (mut c, mut h, mut w): (usize, usize, usize),
) -> std::result::Result<(usize, usize, usize), (usize, usize, usize)> {
    for (i, l) in convs.iter().enumerate() {
        match (
            conv_out(h, l.kernel, l.stride),
            conv_out(w, l.kernel, l.stride),
        ) {
            (Some(nh), Some(nw)) => (c, h, w) = (l.channels, nh, nw),
            _ => return Err((i, h, w)),
        }
    }
    Ok((c, h, w))
}

/// Flattened feature size after the conv trunk for a `[C, H, W]` image.
pub fn flat_size(cfg: &CnnConfig, image: (usize, usize, usize)) -> Result<usize> {
    match trunk_output(&cfg.convs, image) {
        Ok((c, h, w)) => Ok(c * h * w),
        Err((i, _, _)) => Err(config_err(format!(
            "image {}x{} is too small for conv layer {i} (kernel {}) of the CNN; \
             use smaller kernels in cnn.convs",
            image.1, image.2, cfg.convs[i].kernel
        ))),
    }
}

impl RewardCnn {
    pub fn new(vb: VarBuilder, cfg: &CnnConfig, image: (usize, usize, usize)) -> Result<Self> {
        let flat = flat_size(cfg, image)?;
        let mut convs = Vec::with_capacity(cfg.convs.len());
        let mut c = image.0;
        for (i, l) in cfg.convs.iter().enumerate() {
            let conv_cfg = ConvOp {
                stride: l.stride,
                padding: 0,
                dilation: 1,
            };
            convs.push(conv_layer(
                vb.pp(format!("conv{i}")),
                c,
                l.channels,
                l.kernel,
                conv_cfg,
            )?);
            c = l.channels;
        }
        let mut layers = Vec::with_capacity(cfg.hidden.len());
        let mut d = flat;
        for (i, &h) in cfg.hidden.iter().enumerate() {
            layers.push(nn::linear(d, h, vb.pp(format!("l{i}")))?);
            d = h;
        }
        let head = nn::linear(d, 1, vb.pp("head"))?;
        Ok(Self {
            convs,
            layers,
            head,
            cfg: cfg.clone(),
            flat,
        })
    }

    /// Step rewards `[N]` for images `[N, C, H, W]` in [0, 1].
    pub fn forward(&self, x: &Tensor) -> Result<Tensor> {
        let n = x.dim(0)?;
        let mut h = x.clone();
        for c in &self.convs {
            let y = c.forward(&h, self.cfg.fused_cpu)?;
            h = nn::activate(&y, self.cfg.activation, self.cfg.leaky_slope)?;
        }
        let mut h = h.reshape((n, self.flat))?;
        for l in &self.layers {
            h = nn::activate(
                &nn::apply(l, &h)?,
                self.cfg.activation,
                self.cfg.leaky_slope,
            )?;
        }
        let r = nn::apply(&self.head, &h)?.squeeze(1)?;
        Ok(if self.cfg.output_tanh { r.tanh()? } else { r })
    }
}

/// Saliency predictor for visual feedback (paper appendix "Visual Feedback", after VisARL):
/// a small fully convolutional net, 3x3 convolutions with growing dilation (size-preserving
/// padding, so any frame size works) and a 1x1 head giving one logit per pixel.
#[derive(Clone, Debug)]
pub struct SaliencyNet {
    convs: Vec<Conv>,
    head: Conv,
}

impl SaliencyNet {
    pub fn new(
        vb: VarBuilder,
        cfg: &super::config::SaliencyConfig,
        in_channels: usize,
    ) -> Result<Self> {
        let mut convs = Vec::with_capacity(cfg.dilations.len());
        let mut c = in_channels;
        for (i, &dil) in cfg.dilations.iter().enumerate() {
            let conv_cfg = ConvOp {
                stride: 1,
                padding: dil,
                dilation: dil,
            };
            convs.push(conv_layer(
                vb.pp(format!("conv{i}")),
                c,
                cfg.channels,
                3,
                conv_cfg,
            )?);
            c = cfg.channels;
        }
        let one = ConvOp {
            stride: 1,
            padding: 0,
            dilation: 1,
        };
        let head = conv_layer(vb.pp("head"), c, 1, 1, one)?;
        Ok(Self { convs, head })
    }

    /// Where the weights live (inputs must be there too).
    pub fn device(&self) -> &Device {
        self.head.w.device()
    }

    /// Per-pixel logits `[N, H, W]` for images `[N, C, H, W]` in [0, 1].
    pub fn logits(&self, x: &Tensor) -> Result<Tensor> {
        let mut h = x.clone();
        for c in &self.convs {
            h = c.forward(&h, true)?.relu()?;
        }
        Ok(self.head.forward(&h, true)?.squeeze(1)?)
    }

    /// Saliency maps in [0, 1], `[N, H, W]`.
    pub fn forward(&self, x: &Tensor) -> Result<Tensor> {
        Ok(candle_nn::ops::sigmoid(&self.logits(x)?)?)
    }
}

fn conv_layer(vb: VarBuilder, c_in: usize, c_out: usize, k: usize, op: ConvOp) -> Result<Conv> {
    let bound = 1.0 / ((c_in * k * k).max(1) as f64).sqrt();
    let init = candle_nn::Init::Uniform {
        lo: -bound,
        up: bound,
    };
    let w = vb.get_with_hints((c_out, c_in, k, k), "weight", init)?;
    let b = vb.get_with_hints(c_out, "bias", init)?;
    Ok(Conv { w, b, op })
}

#[cfg(test)]
mod tests {
    use super::*;
    use candle_core::{DType, Device};

    #[test]
    fn nature_trunk_on_84x84_flattens_to_3136() -> Result<()> {
        let cfg = CnnConfig::default();
        assert_eq!(flat_size(&cfg, (4, 84, 84))?, 64 * 7 * 7);
        assert!(flat_size(&cfg, (1, 16, 16)).is_err());
        let (_map, vb) = nn::SeededVarMap::builder(1, &Device::Cpu);
        let m = RewardCnn::new(vb, &cfg, (4, 84, 84))?;
        let x = Tensor::zeros((2, 4, 84, 84), DType::F32, &Device::Cpu)?;
        assert_eq!(m.forward(&x)?.dims(), &[2]);
        Ok(())
    }

    #[test]
    fn fused_and_candle_convolutions_give_the_model_the_same_gradients() -> Result<()> {
        // The Nature trunk on 36x36 frames with 2 channels, one batch, every parameter.
        let mut cfg = CnnConfig {
            hidden: vec![32],
            ..CnnConfig::default()
        };
        cfg.convs[2].kernel = 1;
        let x = Tensor::rand(0f32, 1.0, (6, 2, 36, 36), &Device::Cpu)?;
        let mix = Tensor::randn(0f32, 1.0, 6, &Device::Cpu)?;
        let mut grads = |fused: bool| -> Result<Vec<(String, Vec<f32>)>> {
            cfg.fused_cpu = fused;
            let (map, vb) = nn::SeededVarMap::builder(5, &Device::Cpu);
            let m = RewardCnn::new(vb, &cfg, (2, 36, 36))?;
            let g = (m.forward(&x)? * &mix)?.sum_all()?.backward()?;
            let mut out = Vec::new();
            for (name, v) in map.data().lock().map_err(|_| config_err("lock"))?.iter() {
                let gv = g
                    .get(v.as_tensor())
                    .ok_or_else(|| config_err(format!("no grad {name}")))?;
                out.push((name.clone(), gv.flatten_all()?.to_vec1::<f32>()?));
            }
            out.sort_by(|a, b| a.0.cmp(&b.0));
            Ok(out)
        };
        let (f, c) = (grads(true)?, grads(false)?);
        assert_eq!(
            f.len(),
            10,
            "3 convs + 1 hidden + head, weight and bias each"
        );
        for ((name, a), (_, b)) in f.iter().zip(&c) {
            let scale = b.iter().fold(1e-6f32, |m, v| m.max(v.abs()));
            let worst = a
                .iter()
                .zip(b)
                .map(|(x, y)| (x - y).abs())
                .fold(0f32, f32::max);
            assert!(worst <= 1e-4 * scale, "{name}: off by {worst} of {scale}");
        }
        Ok(())
    }
}
