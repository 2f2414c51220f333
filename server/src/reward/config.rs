//! Training and architecture settings, defaulting to the paper's (appendix "Reward Model
//! Structure and Learning Details", table "Hyperparameters for training transformer structure
//! reward models") and, where the paper is silent, to the released reference code.
//!
//! Every field is serde (de)serialisable; [`TrainConfig::with_overrides`] merges a partial JSON
//! object (what the REST API or CLI receives) into the defaults of an architecture, rejecting
//! unknown keys so a typo is an error rather than a silently ignored setting.

use serde::{Deserialize, Serialize};

use super::error::{Result, config_err};

#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ModelKind {
    Mlp,
    Cnn,
    Transformer,
}

impl ModelKind {
    pub fn as_str(self) -> &'static str {
        match self {
            ModelKind::Mlp => "mlp",
            ModelKind::Cnn => "cnn",
            ModelKind::Transformer => "transformer",
        }
    }
}

impl std::str::FromStr for ModelKind {
    type Err = super::error::RewardError;
    fn from_str(s: &str) -> Result<Self> {
        match s.to_ascii_lowercase().as_str() {
            "mlp" => Ok(ModelKind::Mlp),
            "cnn" => Ok(ModelKind::Cnn),
            "transformer" | "pt" | "tfm" => Ok(ModelKind::Transformer),
            other => Err(config_err(format!(
                "unknown model kind {other:?} (mlp, cnn or transformer)"
            ))),
        }
    }
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Activation {
    Relu,
    LeakyRelu,
}

/// Recorded in every configuration and kept for compatibility: always `cpu`. The device a run
/// trains on is the worker's (`UNIRLHF_TRAINING_DEVICE`, `--device`, see `reward::device`), not
/// a per-run setting, and it is recorded in the training report.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum DeviceKind {
    #[default]
    Cpu,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct MlpConfig {
    pub hidden: Vec<usize>,
    /// LeakyReLU by default: the paper's text says ReLU, but the reference code that produced
    /// its numbers uses LeakyReLU, and with a tanh head a leaky unit cannot die.
    pub activation: Activation,
    pub leaky_slope: f64,
    /// tanh on the step reward (paper: "constrain the output using the tanh function").
    pub output_tanh: bool,
    /// Train and predict with the fused CPU kernels of `reward::fused` (the same model, loss
    /// and AdamW update, about four times faster); false runs candle's autograd graph, which
    /// is also what any other device runs.
    pub fused_cpu: bool,
}

impl Default for MlpConfig {
    fn default() -> Self {
        Self {
            hidden: vec![256, 256, 256],
            activation: Activation::LeakyRelu,
            leaky_slope: 0.01,
            output_tanh: true,
            fused_cpu: true,
        }
    }
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ConvLayer {
    pub channels: usize,
    pub kernel: usize,
    pub stride: usize,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct CnnConfig {
    /// Nature-DQN trunk: 32 k8 s4, 64 k4 s2, 64 k3 s1.
    pub convs: Vec<ConvLayer>,
    pub hidden: Vec<usize>,
    pub activation: Activation,
    pub leaky_slope: f64,
    /// Off: the paper found tanh unstable for images.
    pub output_tanh: bool,
    /// Convolutions as the fused CPU op (`reward::conv`: im2col + gemm both ways); false uses
    /// candle's `conv2d`, which is also what any other device runs.
    pub fused_cpu: bool,
}

impl Default for CnnConfig {
    fn default() -> Self {
        Self {
            convs: vec![
                ConvLayer {
                    channels: 32,
                    kernel: 8,
                    stride: 4,
                },
                ConvLayer {
                    channels: 64,
                    kernel: 4,
                    stride: 2,
                },
                ConvLayer {
                    channels: 64,
                    kernel: 3,
                    stride: 1,
                },
            ],
            hidden: vec![256, 256, 256],
            activation: Activation::LeakyRelu,
            leaky_slope: 0.01,
            output_tanh: false,
            fused_cpu: true,
        }
    }
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct TransformerConfig {
    pub embd_dim: usize,
    pub n_layer: usize,
    pub n_head: usize,
    pub ff_dim: usize,
    pub dropout: f32,
    /// Size of the learned timestep embedding. Positions are the step's index within its
    /// episode (as in the Preference Transformer code), clamped to `max_positions - 1`.
    pub max_positions: usize,
    /// Width of the query/key of the preference attention layer (single head).
    pub pref_attn_dim: usize,
    /// tanh on r_t; off as in the original Preference Transformer (the Uni-RLHF fork squashes).
    pub reward_tanh: bool,
    /// Relabelling window H; `None` means the training segment length.
    pub window: Option<usize>,
    /// Add a learned attention bias per head for each step distance (and token-type pair), on
    /// a fixed ALiBi-like recency prior, to the timestep embedding. Not in the original PT; see
    /// the transformer module for why and the measured effect. Distances are clamped to
    /// `max_positions - 1`.
    pub relative_bias: bool,
    /// Attention, layer norm and GELU as fused CPU ops (`reward::attention`, `reward::ops`:
    /// the same math, several times less memory traffic); false composes them from candle ops,
    /// which is also what any other device runs.
    pub fused_cpu: bool,
}

impl Default for TransformerConfig {
    fn default() -> Self {
        Self {
            embd_dim: 256,
            n_layer: 1,
            n_head: 4,
            ff_dim: 1024,
            dropout: 0.1,
            max_positions: 1001,
            pref_attn_dim: 256,
            reward_tanh: false,
            window: None,
            relative_bias: true,
            fused_cpu: true,
        }
    }
}

/// Evaluative feedback (RbRL).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct RatingConfig {
    /// Sharpness k of the class probability exp(-k (R~ - R_i)(R~ - R_{i+1})).
    pub sharpness: f64,
}

impl Default for RatingConfig {
    fn default() -> Self {
        Self { sharpness: 20.0 }
    }
}

/// Attribute feedback: the strength model ζ and the conditioned reward model.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct AttributeConfig {
    /// Epochs for ζ; the conditioned reward model uses `TrainConfig::epochs`.
    pub zeta_epochs: usize,
    pub zeta_hidden: Vec<usize>,
    /// Target vectors drawn per pair and epoch when distilling the conditioned reward.
    pub targets_per_pair: usize,
}

impl Default for AttributeConfig {
    fn default() -> Self {
        Self {
            zeta_epochs: 50,
            zeta_hidden: vec![256, 256, 256],
            targets_per_pair: 1,
        }
    }
}

/// Visual feedback: the saliency predictor.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SaliencyConfig {
    pub channels: usize,
    /// Dilations of the 3x3 convolutions; they set the receptive field.
    pub dilations: Vec<usize>,
}

impl Default for SaliencyConfig {
    fn default() -> Self {
        Self {
            channels: 16,
            dilations: vec![1, 2, 4],
        }
    }
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TrainConfig {
    pub kind: ModelKind,
    pub lr: f64,
    pub batch_size: usize,
    /// Not stated in the paper: 100 is this module's choice. Override per run.
    pub epochs: usize,
    /// Decoupled (AdamW) weight decay; 0 gives plain Adam.
    pub weight_decay: f64,
    pub ensemble_size: usize,
    pub seed: u64,
    /// Share of labels held out for validation (paper code had none; default 80/20).
    pub val_fraction: f64,
    pub device: DeviceKind,
    /// A tied validation label counts as correct when |P - 0.5| is below this.
    pub tie_band: f32,
    /// Drop (0.5, 0.5) labels from training (the reference transformer code does; off here).
    pub drop_ties: bool,
    /// Train reward ensembles on per-dimension standardised observations and actions, folded
    /// into the first layer at the end (see `reward::normalize`); not in the reference code.
    #[serde(default = "default_true")]
    pub normalize_inputs: bool,
    #[serde(default)]
    pub mlp: MlpConfig,
    #[serde(default)]
    pub cnn: CnnConfig,
    #[serde(default)]
    pub transformer: TransformerConfig,
    #[serde(default)]
    pub rating: RatingConfig,
    #[serde(default)]
    pub attribute: AttributeConfig,
    #[serde(default)]
    pub saliency: SaliencyConfig,
}

fn default_true() -> bool {
    true
}

impl TrainConfig {
    /// The paper's defaults for one architecture.
    pub fn for_kind(kind: ModelKind) -> Self {
        let base = TrainConfig {
            kind,
            lr: 3e-4,
            batch_size: 64,
            epochs: 100,
            weight_decay: 0.0,
            ensemble_size: 3,
            seed: 0,
            val_fraction: 0.2,
            device: DeviceKind::Cpu,
            tie_band: 0.1,
            drop_ties: false,
            normalize_inputs: true,
            mlp: MlpConfig::default(),
            cnn: CnnConfig::default(),
            transformer: TransformerConfig::default(),
            rating: RatingConfig::default(),
            attribute: AttributeConfig::default(),
            saliency: SaliencyConfig::default(),
        };
        match kind {
            ModelKind::Mlp => base,
            ModelKind::Cnn => TrainConfig { lr: 1e-4, ..base },
            ModelKind::Transformer => TrainConfig {
                lr: 1e-4,
                weight_decay: 1e-4,
                ensemble_size: 1,
                ..base
            },
        }
    }

    /// Defaults for `kind` with the keys of `overrides` (a JSON object, nested objects merged
    /// key by key) laid over them.
    pub fn with_overrides(kind: ModelKind, overrides: &serde_json::Value) -> Result<Self> {
        let mut base = serde_json::to_value(Self::for_kind(kind))?;
        if !overrides.is_null() {
            if !overrides.is_object() {
                return Err(config_err("settings must be a JSON object"));
            }
            merge(&mut base, overrides);
        }
        let cfg: TrainConfig =
            serde_json::from_value(base).map_err(|e| config_err(format!("bad settings: {e}")))?;
        if cfg.kind != kind {
            return Err(config_err(
                "settings.kind disagrees with the requested model kind",
            ));
        }
        cfg.validate()?;
        Ok(cfg)
    }

    pub fn validate(&self) -> Result<()> {
        let bad = |m: &str| Err(config_err(m.to_string()));
        if !(self.lr > 0.0 && self.lr.is_finite()) {
            return bad("lr must be positive");
        }
        if self.batch_size == 0 {
            return bad("batch_size must be at least 1");
        }
        if self.ensemble_size == 0 {
            return bad("ensemble_size must be at least 1");
        }
        if !(0.0..1.0).contains(&self.val_fraction) {
            return bad("val_fraction must be in [0, 1)");
        }
        if !(self.weight_decay >= 0.0 && self.weight_decay.is_finite()) {
            return bad("weight_decay must be >= 0");
        }
        let t = &self.transformer;
        if t.n_head == 0 || !t.embd_dim.is_multiple_of(t.n_head) {
            return bad("transformer.embd_dim must be a multiple of transformer.n_head");
        }
        if t.n_layer == 0 || t.max_positions == 0 || t.pref_attn_dim == 0 {
            return bad("transformer n_layer, max_positions and pref_attn_dim must be >= 1");
        }
        if !(0.0..1.0).contains(&t.dropout) {
            return bad("transformer.dropout must be in [0, 1)");
        }
        if self
            .cnn
            .convs
            .iter()
            .any(|c| c.kernel == 0 || c.stride == 0 || c.channels == 0)
        {
            return bad("cnn conv layers need kernel, stride and channels >= 1");
        }
        if self.rating.sharpness.is_nan() || self.rating.sharpness <= 0.0 {
            return bad("rating.sharpness must be positive");
        }
        if self.saliency.channels == 0 || self.saliency.dilations.is_empty() {
            return bad("saliency needs channels >= 1 and at least one conv");
        }
        Ok(())
    }
}

fn merge(base: &mut serde_json::Value, over: &serde_json::Value) {
    match (base, over) {
        (serde_json::Value::Object(b), serde_json::Value::Object(o)) => {
            for (k, v) in o {
                match b.get_mut(k) {
                    Some(slot) if slot.is_object() && v.is_object() => merge(slot, v),
                    _ => {
                        b.insert(k.clone(), v.clone());
                    }
                }
            }
        }
        (b, o) => *b = o.clone(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_follow_the_paper() {
        let mlp = TrainConfig::for_kind(ModelKind::Mlp);
        assert_eq!((mlp.lr, mlp.batch_size, mlp.ensemble_size), (3e-4, 64, 3));
        assert_eq!(mlp.mlp.hidden, vec![256; 3]);
        let cnn = TrainConfig::for_kind(ModelKind::Cnn);
        assert_eq!(cnn.lr, 1e-4);
        assert!(!cnn.cnn.output_tanh);
        let pt = TrainConfig::for_kind(ModelKind::Transformer);
        assert_eq!((pt.lr, pt.weight_decay, pt.ensemble_size), (1e-4, 1e-4, 1));
        let t = &pt.transformer;
        assert_eq!(
            (t.n_layer, t.n_head, t.embd_dim, t.ff_dim),
            (1, 4, 256, 1024)
        );
        assert_eq!(t.dropout, 0.1);
    }

    #[test]
    fn overrides_merge_and_reject_unknown_keys() {
        let v = serde_json::json!({"epochs": 3, "transformer": {"n_head": 2}});
        let c = TrainConfig::with_overrides(ModelKind::Transformer, &v).expect("valid");
        assert_eq!(c.epochs, 3);
        assert_eq!(c.transformer.n_head, 2);
        assert_eq!(c.transformer.embd_dim, 256);
        assert_eq!(c.lr, 1e-4);
        let bad = serde_json::json!({"epoch": 3});
        assert!(TrainConfig::with_overrides(ModelKind::Mlp, &bad).is_err());
        let bad = serde_json::json!({"transformer": {"n_head": 3}});
        assert!(TrainConfig::with_overrides(ModelKind::Transformer, &bad).is_err());
        let s = serde_json::to_string(&c).expect("serialise");
        let back: TrainConfig = serde_json::from_str(&s).expect("deserialise");
        assert_eq!(back, c);
    }
}
