//! Wire types of offline RL policy runs (`/api/v1/policies`).

use serde::{Deserialize, Serialize};

/// Body of `POST /api/v1/policies`: train a policy on a dataset's transitions.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[cfg_attr(feature = "ssr", derive(utoipa::ToSchema))]
pub struct CreatePolicyRun {
    pub dataset_id: i32,
    /// `td3bc`, `iql`, `cql`, `bc` or `discrete_cql` (discrete actions).
    pub algo: String,
    /// Rewards from this trained reward model; none: the dataset's own rewards (the oracle).
    /// An attribute model (of an attribute project) trains the paper's attribute-conditioned
    /// policy: each step conditioned on its episode's attribute strengths and rewarded for
    /// them; `target` is then required.
    #[serde(default)]
    pub reward_model_id: Option<i32>,
    /// With an attribute model: the strengths in [0, 1] the policy acts for in evaluations,
    /// one per attribute of the project.
    #[serde(default)]
    pub target: Option<Vec<f32>>,
    /// A keypoint model (of a keypoint project on this dataset): the paper's
    /// keypoint-conditioned policy, whose inputs are the observation and the model's predicted
    /// key state as a subgoal; the policy carries the predictor. Any reward source.
    #[serde(default)]
    pub keypoint_model_id: Option<i32>,
    /// Gradient steps (default 100000).
    #[serde(default)]
    pub steps: Option<usize>,
    #[serde(default)]
    pub seed: Option<u64>,
    /// Where to score the policy: `demo` or a gymnasium id such as `Hopper-v5`; none: no
    /// evaluation.
    #[serde(default)]
    pub env: Option<String>,
    /// Evaluate every this many steps (default: a tenth of the run), and at the end.
    #[serde(default)]
    pub eval_every: Option<usize>,
    /// Episodes per evaluation (default 10).
    #[serde(default)]
    pub eval_episodes: Option<usize>,
    /// Checkpoint every this many steps (default 5000): a run whose server dies resumes from
    /// its last checkpoint.
    #[serde(default)]
    pub checkpoint_every: Option<usize>,
    /// Overrides of CORL's hyperparameters, e.g. `{"hidden": [256, 256], "batch_size": 256,
    /// "actor_lr": 0.0003, "alpha": 2.5, "beta": 3.0, "expectile": 0.7}`.
    #[serde(default)]
    pub settings: serde_json::Value,
}

/// One point of a run's curves: mean losses over the steps since the previous point
/// (`train`), or an evaluation's scores (`eval`).
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[cfg_attr(feature = "ssr", derive(utoipa::ToSchema))]
pub struct PolicyPoint {
    pub step: i32,
    /// `train` or `eval`.
    pub kind: String,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub actor_loss: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub critic_loss: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub value_loss: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub q_mean: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub return_mean: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub return_std: Option<f64>,
    /// D4RL-normalized score (0 random, 100 expert), where the environment has references.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub normalized: Option<f64>,
}

/// A policy run as the API reports it.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[cfg_attr(feature = "ssr", derive(utoipa::ToSchema))]
pub struct PolicyRunInfo {
    pub id: i32,
    pub dataset_id: i32,
    pub reward_model_id: Option<i32>,
    pub algo: String,
    /// `queued`, `running`, `succeeded`, `failed` or `cancelled`.
    pub status: String,
    /// The settings with defaults filled in.
    pub settings: serde_json::Value,
    pub error: Option<String>,
    /// Steps done so far, of `steps`.
    pub step: i32,
    pub steps: i64,
    /// The step of the latest checkpoint, if any.
    pub checkpoint_step: Option<i32>,
    /// How often the run was taken up again from a checkpoint after its server stopped.
    pub resumes: i32,
    pub created_at: String,
    pub started_at: Option<String>,
    pub finished_at: Option<String>,
    pub curves: Vec<PolicyPoint>,
    /// The final report (steps per second, evaluations) once succeeded.
    pub report: Option<serde_json::Value>,
}
