//! CNN reward model for image observations (paper appendix "Reward Model Structure", **CNN**):
//! Nature-DQN convolutions (32 k8 s4, 64 k4 s2, 64 k3 s1), then the MLP trunk of 3 × 256 and a
//! linear output with no activation (the paper found tanh unstable on images). Actions are
//! ignored, as in the reference code.
//!
//! Inputs are `[N, C, H, W]` bytes scaled to [0, 1]; the flattened size after the convolutions
//! is computed from the image shape at construction, so any size the kernels fit works.

use candle_core::{Device, Tensor};
use candle_nn::{Conv2d, Conv2dConfig, Linear, Module, VarBuilder};

use super::config::CnnConfig;
use super::error::{Result, config_err};
use super::nn;

#[derive(Clone, Debug)]
pub struct RewardCnn {
    convs: Vec<Conv2d>,
    layers: Vec<Linear>,
    head: Linear,
    cfg: CnnConfig,
    flat: usize,
}

/// Output side of a valid (unpadded) convolution, or `None` when the kernel does not fit.
fn conv_out(size: usize, kernel: usize, stride: usize) -> Option<usize> {
    size.checked_sub(kernel).map(|d| d / stride + 1)
}

/// Flattened feature size after the conv trunk for a `[C, H, W]` image.
pub fn flat_size(cfg: &CnnConfig, image: (usize, usize, usize)) -> Result<usize> {
    let (_, mut h, mut w) = image;
    let mut c = image.0;
    for (i, l) in cfg.convs.iter().enumerate() {
        match (
            conv_out(h, l.kernel, l.stride),
            conv_out(w, l.kernel, l.stride),
        ) {
            (Some(nh), Some(nw)) => {
                h = nh;
                w = nw;
                c = l.channels;
            }
            _ => {
                return Err(config_err(format!(
                    "image {}x{} is too small for conv layer {i} (kernel {}) of the CNN; \
                     use smaller kernels in cnn.convs",
                    image.1, image.2, l.kernel
                )));
            }
        }
    }
    Ok(c * h * w)
}

impl RewardCnn {
    pub fn new(vb: VarBuilder, cfg: &CnnConfig, image: (usize, usize, usize)) -> Result<Self> {
        let flat = flat_size(cfg, image)?;
        let mut convs = Vec::with_capacity(cfg.convs.len());
        let mut c = image.0;
        for (i, l) in cfg.convs.iter().enumerate() {
            let conv_cfg = Conv2dConfig {
                stride: l.stride,
                ..Default::default()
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
            h = nn::activate(&c.forward(&h)?, self.cfg.activation, self.cfg.leaky_slope)?;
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
    convs: Vec<Conv2d>,
    head: Conv2d,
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
            let conv_cfg = Conv2dConfig {
                padding: dil,
                dilation: dil,
                ..Default::default()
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
        let head = conv_layer(vb.pp("head"), c, 1, 1, Conv2dConfig::default())?;
        Ok(Self { convs, head })
    }

    /// Where the weights live (inputs must be there too).
    pub fn device(&self) -> &Device {
        self.head.weight().device()
    }

    /// Per-pixel logits `[N, H, W]` for images `[N, C, H, W]` in [0, 1].
    pub fn logits(&self, x: &Tensor) -> Result<Tensor> {
        let mut h = x.clone();
        for c in &self.convs {
            h = c.forward(&h)?.relu()?;
        }
        Ok(self.head.forward(&h)?.squeeze(1)?)
    }

    /// Saliency maps in [0, 1], `[N, H, W]`.
    pub fn forward(&self, x: &Tensor) -> Result<Tensor> {
        Ok(candle_nn::ops::sigmoid(&self.logits(x)?)?)
    }
}

fn conv_layer(
    vb: VarBuilder,
    c_in: usize,
    c_out: usize,
    k: usize,
    cfg: Conv2dConfig,
) -> Result<Conv2d> {
    let bound = 1.0 / ((c_in * k * k).max(1) as f64).sqrt();
    let init = candle_nn::Init::Uniform {
        lo: -bound,
        up: bound,
    };
    let w = vb.get_with_hints((c_out, c_in, k, k), "weight", init)?;
    let b = vb.get_with_hints(c_out, "bias", init)?;
    Ok(Conv2d::new(w, Some(b), cfg))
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
}
