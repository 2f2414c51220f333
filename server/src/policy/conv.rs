//! Networks on image observations: the Nature-DQN convolution trunk (Mnih et al., 2015: 32
//! k8 s4, 64 k4 s2, 64 k3 s1, ReLU after each) that d3rlpy's pixel encoder is and the paper's
//! Atari runs use, then an MLP (d3rlpy: one hidden layer of 512). [`Net`] is either that or
//! a plain MLP, so discrete CQL and the policy artifact hold one kind of network.
//!
//! Pixels come in as their byte values (0 to 255, as the dataset and the environment give
//! them) and the trunk scales them by 1/255 first, so states are not standardized and a
//! policy's `obs_mean` / `obs_std` are empty. Parameters are `{net}.conv{i}.weight`
//! `[OC, C, K, K]` / `.bias` (PyTorch `nn.Conv2d`'s layout and default init, uniform in
//! ±1/√(C·K·K)) beside the MLP's `{net}.l{i}.*`. The convolutions run as the reward CNN's
//! fused CPU op ([`crate::reward::conv`], im2col + gemm, backward included).

use std::collections::HashMap;

use candle_core::{Device, Tensor, Var};
use rand::Rng;
use serde::{Deserialize, Serialize};

use super::nets::{Mlp, dims, named_var, soft_update};
use super::{Result, config_err};
use crate::reward::cnn::trunk_output;
use crate::reward::config::ConvLayer;
use crate::reward::conv::{ConvOp, conv2d};

/// The shape of image observations and the trunk that reads them.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct ImageInput {
    pub channels: usize,
    pub height: usize,
    pub width: usize,
    pub convs: Vec<ConvLayer>,
}

/// The Nature-DQN convolutions.
pub fn nature_convs() -> Vec<ConvLayer> {
    [(32, 8, 4), (64, 4, 2), (64, 3, 1)]
        .into_iter()
        .map(|(channels, kernel, stride)| ConvLayer {
            channels,
            kernel,
            stride,
        })
        .collect()
}

impl ImageInput {
    /// Numbers per observation: `C · H · W` pixels, channels first.
    pub fn pixels(&self) -> usize {
        self.channels * self.height * self.width
    }

    /// Features after the trunk, or an error naming the layer that does not fit.
    pub fn flat(&self) -> Result<usize> {
        if self.convs.is_empty() || self.convs.len() > 8 {
            return Err(config_err("convs: 1 to 8 convolution layers"));
        }
        if let Some(i) = self
            .convs
            .iter()
            .position(|l| l.channels == 0 || l.channels > 1024 || l.kernel == 0 || l.stride == 0)
        {
            return Err(config_err(format!(
                "convs[{i}]: channels 1 to 1024, kernel and stride at least 1"
            )));
        }
        match trunk_output(&self.convs, (self.channels, self.height, self.width)) {
            Ok((c, h, w)) => Ok(c * h * w),
            Err((i, h, w)) => Err(config_err(format!(
                "images of {}x{} are too small for convs[{i}] (kernel {} on {h}x{w}): \
                 give smaller kernels in the `convs` setting",
                self.height, self.width, self.convs[i].kernel
            ))),
        }
    }
}

/// One convolution's parameters.
pub struct ConvParams {
    pub w: Var,
    pub b: Var,
    pub stride: usize,
}

/// The convolutions, ReLU after each, flattened at the end.
pub struct ConvTrunk {
    pub input: ImageInput,
    pub layers: Vec<ConvParams>,
    flat: usize,
}

impl ConvTrunk {
    pub fn new(rng: &mut impl Rng, input: &ImageInput, dev: &Device) -> Result<Self> {
        let flat = input.flat()?;
        let mut c = input.channels;
        let mut layers = Vec::with_capacity(input.convs.len());
        for l in &input.convs {
            let fan_in = c * l.kernel * l.kernel;
            let bound = 1.0 / (fan_in as f32).sqrt();
            let mut draw =
                |n: usize| -> Vec<f32> { (0..n).map(|_| rng.gen_range(-bound..bound)).collect() };
            let w = Tensor::from_vec(
                draw(l.channels * fan_in),
                (l.channels, c, l.kernel, l.kernel),
                dev,
            )?;
            let b = Tensor::from_vec(draw(l.channels), l.channels, dev)?;
            layers.push(ConvParams {
                w: Var::from_tensor(&w)?,
                b: Var::from_tensor(&b)?,
                stride: l.stride,
            });
            c = l.channels;
        }
        Ok(ConvTrunk {
            input: input.clone(),
            layers,
            flat,
        })
    }

    pub fn flat(&self) -> usize {
        self.flat
    }

    /// Features `[N, flat]` of observations `[N, C·H·W]` (pixel values 0 to 255).
    pub fn forward(&self, obs: &Tensor) -> Result<Tensor> {
        let n = obs.dim(0)?;
        let i = &self.input;
        let mut h = (obs.reshape((n, i.channels, i.height, i.width))? * (1.0 / 255.0))?;
        for l in &self.layers {
            let op = ConvOp {
                stride: l.stride,
                padding: 0,
                dilation: 1,
            };
            h = conv2d(&h, l.w.as_tensor(), Some(l.b.as_tensor()), op, true)?.relu()?;
        }
        Ok(h.reshape((n, self.flat))?)
    }

    fn vars(&self) -> impl Iterator<Item = &Var> {
        self.layers.iter().flat_map(|l| [&l.w, &l.b])
    }

    fn names(&self, prefix: &str) -> impl Iterator<Item = (String, &Var)> {
        self.layers.iter().enumerate().flat_map(move |(i, l)| {
            [
                (format!("{prefix}.conv{i}.weight"), &l.w),
                (format!("{prefix}.conv{i}.bias"), &l.b),
            ]
        })
    }

    fn from_named(
        tensors: &HashMap<String, Tensor>,
        prefix: &str,
        input: &ImageInput,
    ) -> Result<Self> {
        let flat = input.flat()?;
        let mut c = input.channels;
        let mut layers = Vec::with_capacity(input.convs.len());
        for (i, l) in input.convs.iter().enumerate() {
            let get = |p: &str, shape: &[usize]| {
                named_var(tensors, &format!("{prefix}.conv{i}.{p}"), shape)
            };
            layers.push(ConvParams {
                w: get("weight", &[l.channels, c, l.kernel, l.kernel])?,
                b: get("bias", &[l.channels])?,
                stride: l.stride,
            });
            c = l.channels;
        }
        Ok(ConvTrunk {
            input: input.clone(),
            layers,
            flat,
        })
    }
}

/// An MLP, on images after a [`ConvTrunk`].
pub struct Net {
    pub trunk: Option<ConvTrunk>,
    pub mlp: Mlp,
}

impl Net {
    /// On vector observations of `obs_dim` numbers, or on `image`s (then `obs_dim` is its
    /// pixel count): `hidden` widths, `out` outputs.
    pub fn new(
        rng: &mut impl Rng,
        obs_dim: usize,
        image: Option<&ImageInput>,
        hidden: &[usize],
        out: usize,
        dev: &Device,
    ) -> Result<Self> {
        let trunk = match image {
            Some(i) => Some(ConvTrunk::new(rng, i, dev)?),
            None => None,
        };
        let input = trunk.as_ref().map_or(obs_dim, ConvTrunk::flat);
        Ok(Net {
            mlp: Mlp::new(rng, &dims(input, hidden, out), dev)?,
            trunk,
        })
    }

    pub fn forward(&self, obs: &Tensor) -> Result<Tensor> {
        match &self.trunk {
            Some(t) => self.mlp.forward(&t.forward(obs)?),
            None => self.mlp.forward(obs),
        }
    }

    pub fn vars(&self) -> Vec<Var> {
        let mut v: Vec<Var> = self.trunk.iter().flat_map(|t| t.vars()).cloned().collect();
        v.extend(self.mlp.vars());
        v
    }

    /// Every parameter under its artifact name.
    pub fn state_vars(&self, prefix: &str) -> Vec<(String, &Var)> {
        let mut v: Vec<(String, &Var)> = self.trunk.iter().flat_map(|t| t.names(prefix)).collect();
        v.extend(self.mlp.state_vars(prefix));
        v
    }

    pub fn named(&self, prefix: &str, out: &mut HashMap<String, Tensor>) {
        for (name, v) in self.state_vars(prefix) {
            out.insert(name, v.as_tensor().clone());
        }
    }

    /// The net of `image` (or none) and MLP widths `mlp_dims` from tensors `{prefix}.*`.
    pub fn from_named(
        tensors: &HashMap<String, Tensor>,
        prefix: &str,
        image: Option<&ImageInput>,
        mlp_dims: &[usize],
    ) -> Result<Self> {
        let trunk = match image {
            Some(i) => Some(ConvTrunk::from_named(tensors, prefix, i)?),
            None => None,
        };
        Ok(Net {
            trunk,
            mlp: Mlp::from_named(tensors, prefix, mlp_dims)?,
        })
    }

    /// A copy on `dev` sharing nothing with this one.
    pub fn to_device(&self, dev: &Device) -> Result<Self> {
        let own = |v: &Var| -> Result<Var> {
            Ok(Var::from_tensor(&v.as_tensor().to_device(dev)?.copy()?)?)
        };
        let trunk = match &self.trunk {
            Some(t) => Some(ConvTrunk {
                input: t.input.clone(),
                layers: t
                    .layers
                    .iter()
                    .map(|l| {
                        Ok(ConvParams {
                            w: own(&l.w)?,
                            b: own(&l.b)?,
                            stride: l.stride,
                        })
                    })
                    .collect::<Result<_>>()?,
                flat: t.flat,
            }),
            None => None,
        };
        let layers = self
            .mlp
            .layers
            .iter()
            .map(|l| {
                Ok(super::nets::Dense {
                    w: own(&l.w)?,
                    b: own(&l.b)?,
                })
            })
            .collect::<Result<_>>()?;
        Ok(Net {
            trunk,
            mlp: Mlp { layers },
        })
    }

    /// Sets every parameter to `tau · source + (1 − tau) · self` (`tau = 1` copies).
    pub fn soft_update(&self, source: &Net, tau: f64) -> Result<()> {
        soft_update(&self.vars(), &source.vars(), tau)
    }

    /// A copy with its own parameters (target networks).
    pub fn duplicate(&self) -> Result<Net> {
        let dev = self
            .mlp
            .layers
            .first()
            .map_or(Device::Cpu, |l| l.w.device().clone());
        self.to_device(&dev)
    }
}

impl From<Mlp> for Net {
    fn from(mlp: Mlp) -> Self {
        Net { trunk: None, mlp }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;
    use rand_chacha::ChaCha8Rng;

    fn small() -> ImageInput {
        ImageInput {
            channels: 2,
            height: 9,
            width: 7,
            convs: vec![
                ConvLayer {
                    channels: 4,
                    kernel: 3,
                    stride: 2,
                },
                ConvLayer {
                    channels: 3,
                    kernel: 2,
                    stride: 1,
                },
            ],
        }
    }

    #[test]
    fn flat_size_follows_valid_convolutions() {
        // 9x7 -> k3 s2 -> 4x3 -> k2 s1 -> 3x2, 3 channels.
        assert_eq!(small().flat().expect("fits"), 18);
        let nature = ImageInput {
            channels: 4,
            height: 84,
            width: 84,
            convs: nature_convs(),
        };
        // The Nature DQN's 64 · 7 · 7.
        assert_eq!(nature.flat().expect("fits"), 3136);
        let tiny = ImageInput {
            height: 7,
            width: 7,
            ..nature
        };
        let e = tiny.flat().expect_err("too small").to_string();
        assert!(e.contains("convs[0]") && e.contains("7x7"), "{e}");
    }

    #[test]
    fn the_trunk_scales_pixels_and_matches_candles_convolution() {
        let dev = Device::Cpu;
        let mut rng = ChaCha8Rng::seed_from_u64(3);
        let input = small();
        let net = Net::new(&mut rng, input.pixels(), Some(&input), &[5], 3, &dev).expect("net");
        let px: Vec<f32> = (0..2 * input.pixels())
            .map(|i| ((i * 37) % 256) as f32)
            .collect();
        let obs = Tensor::from_vec(px.clone(), (2, input.pixels()), &dev).expect("obs");
        let got = net.forward(&obs).expect("forward");
        // The same net through candle's own conv2d on pixels scaled by hand.
        let trunk = net.trunk.as_ref().expect("trunk");
        let mut h = (Tensor::from_vec(px, (2, 2, 9, 7), &dev).expect("x") / 255.0).expect("s");
        for l in &trunk.layers {
            h = h
                .conv2d(l.w.as_tensor(), 0, l.stride, 1, 1)
                .and_then(|y| y.broadcast_add(&l.b.as_tensor().reshape((1, (), 1, 1))?))
                .and_then(|y| y.relu())
                .expect("conv");
        }
        let want = net
            .mlp
            .forward(&h.reshape((2, 18)).expect("flat"))
            .expect("mlp");
        let diff = (got - want)
            .expect("diff")
            .abs()
            .expect("abs")
            .max_all()
            .expect("max")
            .to_scalar::<f32>()
            .expect("scalar");
        assert!(diff < 1e-5, "{diff}");
        // Names round-trip, and a copy is its own.
        let mut named = HashMap::new();
        net.named("q", &mut named);
        assert!(named.contains_key("q.conv1.weight") && named.contains_key("q.l1.bias"));
        let back = Net::from_named(&named, "q", Some(&input), &[18, 5, 3]).expect("back");
        let copy = net.duplicate().expect("copy");
        let zero = copy.vars()[0].zeros_like().expect("zeros");
        copy.vars()[0].set(&zero).expect("set");
        let again = back.forward(&obs).expect("forward");
        let first = net.forward(&obs).expect("forward");
        let same = (again - first)
            .expect("d")
            .abs()
            .expect("a")
            .max_all()
            .expect("m")
            .to_scalar::<f32>()
            .expect("s");
        assert!(same < 1e-6, "{same}");
    }
}
