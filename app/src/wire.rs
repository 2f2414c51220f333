//! Wire types shared by the server (which produces them) and the browser client (which consumes
//! them). They are the JSON bodies of the REST API under `/api/v1`, so REST clients see the same.

use crate::bodies::BodyRef;
use serde::{Deserialize, Serialize};

pub mod policy;

/// Body of every error response: `{"error": "..."}`.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[cfg_attr(feature = "ssr", derive(utoipa::ToSchema))]
pub struct ErrorBody {
    pub error: String,
}

#[derive(Clone, Copy, Debug, Serialize, Deserialize, PartialEq, Eq, Hash)]
#[cfg_attr(feature = "ssr", derive(utoipa::ToSchema))]
#[serde(rename_all = "snake_case")]
pub enum Role {
    Admin,
    Annotator,
}

impl Role {
    pub fn as_str(self) -> &'static str {
        match self {
            Role::Admin => "admin",
            Role::Annotator => "annotator",
        }
    }

    pub fn parse(s: &str) -> Option<Self> {
        match s {
            "admin" => Some(Role::Admin),
            "annotator" => Some(Role::Annotator),
            _ => None,
        }
    }
}

#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[cfg_attr(feature = "ssr", derive(utoipa::ToSchema))]
pub struct UserInfo {
    pub id: i32,
    pub name: String,
    pub role: Role,
    pub active: bool,
}

#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[cfg_attr(feature = "ssr", derive(utoipa::ToSchema))]
pub struct LoginRequest {
    pub name: String,
    pub password: String,
}

/// Body of `POST /api/v1/tokens`.
#[derive(Clone, Debug, Default, Serialize, Deserialize, PartialEq)]
#[cfg_attr(feature = "ssr", derive(utoipa::ToSchema))]
pub struct CreateToken {
    /// A label for the owner (1 to 128 characters; `api` if left out).
    #[serde(default)]
    pub name: Option<String>,
    /// The token stops working this many days from now (1 to 3650); never if left out.
    #[serde(default)]
    pub expires_in_days: Option<u32>,
}

/// Answer of `POST /api/v1/tokens`.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[cfg_attr(feature = "ssr", derive(utoipa::ToSchema))]
pub struct TokenCreated {
    pub id: i32,
    pub name: String,
    /// Shown once; the store keeps only its hash.
    pub token: String,
    /// RFC 3339; `None` never expires.
    pub expires_at: Option<String>,
}

/// One of the caller's API tokens (`GET /api/v1/tokens`); never the secret.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[cfg_attr(feature = "ssr", derive(utoipa::ToSchema))]
pub struct ApiTokenInfo {
    pub id: i32,
    pub name: String,
    /// RFC 3339, as are the others.
    pub created_at: String,
    /// `None` never expires.
    pub expires_at: Option<String>,
    /// To the minute; `None` never used.
    pub last_used_at: Option<String>,
}

/// Body of `POST /api/v1/me/password`.
#[derive(Clone, Debug, Default, Serialize, Deserialize, PartialEq)]
#[cfg_attr(feature = "ssr", derive(utoipa::ToSchema))]
pub struct ChangePassword {
    pub current_password: String,
    /// At least 8 characters.
    pub new_password: String,
}

/// The five feedback types of Uni-RLHF.
#[derive(Clone, Copy, Debug, Serialize, Deserialize, PartialEq, Eq, Hash)]
#[cfg_attr(feature = "ssr", derive(utoipa::ToSchema))]
#[serde(rename_all = "snake_case")]
pub enum FeedbackType {
    Comparative,
    Attribute,
    Evaluative,
    Visual,
    Keypoint,
}

impl FeedbackType {
    pub const ALL: [FeedbackType; 5] = [
        FeedbackType::Comparative,
        FeedbackType::Attribute,
        FeedbackType::Evaluative,
        FeedbackType::Visual,
        FeedbackType::Keypoint,
    ];

    pub fn as_str(self) -> &'static str {
        match self {
            FeedbackType::Comparative => "comparative",
            FeedbackType::Attribute => "attribute",
            FeedbackType::Evaluative => "evaluative",
            FeedbackType::Visual => "visual",
            FeedbackType::Keypoint => "keypoint",
        }
    }

    pub fn parse(s: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|k| k.as_str() == s)
    }
}

/// How the player draws a vector state. Chosen per dataset.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[cfg_attr(feature = "ssr", derive(utoipa::ToSchema))]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum RenderHint {
    /// Top-down view of a point in the plane: observation dims `x`, `y`; optional goal dims;
    /// `bounds` = `[xmin, ymin, xmax, ymax]` of the arena.
    Point2d {
        x: usize,
        y: usize,
        goal: Option<[usize; 2]>,
        bounds: [f32; 4],
    },
    /// Line plot of the chosen observation dims over time (the universal fallback).
    TimeSeries { dims: Vec<usize> },
    /// The dataset has image observations; show them.
    Frames,
    /// A planar MuJoCo body posed from `infos/qpos` (hopper, walker2d, halfcheetah, or a custom
    /// [`BodySpec`](crate::bodies::BodySpec)), seen from the side.
    Skeleton { body: BodyRef },
    /// A grid world: the agent's cell from observation dims `row` and `col` (rounded), on a
    /// `rows × cols` grid with optional goal dims and wall cells (`[row, col]`).
    Grid {
        row: usize,
        col: usize,
        rows: u32,
        cols: u32,
        #[serde(default)]
        goal: Option<[usize; 2]>,
        #[serde(default)]
        walls: Vec<[u32; 2]>,
    },
}

#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[cfg_attr(feature = "ssr", derive(utoipa::ToSchema))]
pub struct DatasetInfo {
    pub id: i32,
    pub name: String,
    pub domain: String,
    pub env: String,
    pub source: String,
    pub num_steps: i64,
    pub num_episodes: i32,
    pub obs_shape: Vec<usize>,
    pub act_dim: usize,
    pub qpos_dim: usize,
    pub qvel_dim: usize,
    pub frame_shape: Option<Vec<usize>>,
    pub render: RenderHint,
    pub created_at: String,
    /// The observation's named parts in column order, where the file names them (Minari dict
    /// observations, flattened by key path); empty otherwise.
    #[serde(default)]
    pub obs_keys: Vec<ObsPart>,
    /// Frames per stack when the file's observations were frame stacks (`[N, K, H, W]`):
    /// each step's newest frame is stored and shown, the reward model reads the stacks; 0
    /// otherwise.
    #[serde(default)]
    pub frame_stack: usize,
}

/// One named part of a flattened observation: a leaf of a dict observation, e.g.
/// `arm/joints` of shape `[3]`. Its values are `shape`'s product consecutive columns.
#[derive(Clone, Debug, Default, Serialize, Deserialize, PartialEq, Eq)]
#[cfg_attr(feature = "ssr", derive(utoipa::ToSchema))]
pub struct ObsPart {
    /// The key path, `/`-separated.
    pub name: String,
    /// The leaf's per-step shape, e.g. `[3]` or `[2, 2]`.
    pub shape: Vec<usize>,
}

impl ObsPart {
    /// The part's number of columns.
    pub fn width(&self) -> usize {
        self.shape.iter().product()
    }
}

#[derive(Clone, Debug, Default, Serialize, Deserialize, PartialEq)]
#[cfg_attr(feature = "ssr", derive(utoipa::ToSchema))]
pub struct ProjectProgress {
    /// Queries in the project.
    pub total_queries: i64,
    /// Labels the caller has given in this project.
    pub labelled_by_me: i64,
    /// Queries that have all the labels they want (overlap reached).
    pub complete_queries: i64,
    /// Labels in the project, from everyone.
    pub total_labels: i64,
}

/// One attribute of attribute feedback (e.g. speed, stride, torso height).
#[derive(Clone, Debug, Default, Serialize, Deserialize, PartialEq)]
#[cfg_attr(feature = "ssr", derive(utoipa::ToSchema))]
pub struct AttributeDef {
    pub name: String,
    #[serde(default)]
    pub description: String,
}

/// A project's settings for its feedback type; the fields of other types stay empty.
#[derive(Clone, Debug, Default, Serialize, Deserialize, PartialEq)]
#[cfg_attr(feature = "ssr", derive(utoipa::ToSchema))]
#[serde(default)]
pub struct FeedbackConfig {
    /// Attribute feedback: the attributes every pair is compared on.
    pub attributes: Vec<AttributeDef>,
    /// Evaluative feedback: the rating levels, worst first (default bad / average / good);
    /// a rating is stored as the level's index `0..n-1`.
    pub rating_levels: Vec<String>,
    /// Visual feedback: the classes a box can have (default `object`).
    pub box_classes: Vec<String>,
}

#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[cfg_attr(feature = "ssr", derive(utoipa::ToSchema))]
pub struct ProjectInfo {
    pub id: i32,
    pub name: String,
    pub dataset_id: i32,
    pub feedback_type: FeedbackType,
    #[serde(default)]
    pub feedback_config: FeedbackConfig,
    pub sampler: String,
    pub segment_length: i32,
    pub num_queries: i32,
    pub fps: i32,
    /// Labels wanted per query.
    pub overlap: i32,
    /// Markdown source.
    pub instructions: String,
    /// The instructions as sanitized HTML, rendered by the server (keeps the Markdown parser
    /// out of the browser's WASM).
    #[serde(default)]
    pub instructions_html: String,
    /// Admins only: gold rate and threshold would tell annotators how to game the gold.
    #[serde(default)]
    pub quality: Option<QualitySettings>,
    /// RFC 3339, when the admin set one.
    #[serde(default)]
    pub due: Option<String>,
    /// Set for the active samplers.
    #[serde(default)]
    pub active: Option<ActiveSettings>,
    pub archived: bool,
    pub render: RenderHint,
    pub progress: ProjectProgress,
}

#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[cfg_attr(feature = "ssr", derive(utoipa::ToSchema))]
pub struct CreateProject {
    pub name: String,
    pub dataset_id: i32,
    #[serde(default = "default_feedback")]
    pub feedback_type: FeedbackType,
    #[serde(default)]
    pub feedback_config: FeedbackConfig,
    #[serde(default = "default_sampler")]
    pub sampler: String,
    pub segment_length: i32,
    pub num_queries: i32,
    #[serde(default = "default_fps")]
    pub fps: i32,
    #[serde(default = "default_overlap")]
    pub overlap: i32,
    #[serde(default)]
    pub seed: Option<i64>,
    #[serde(default)]
    pub instructions: String,
    #[serde(default)]
    pub quality: QualitySettings,
    /// RFC 3339; none by default.
    #[serde(default)]
    pub due: Option<String>,
    /// Round settings of the active samplers (`disagreement`, `entropy`); defaults when absent.
    #[serde(default)]
    pub active: Option<ActiveSettings>,
}

/// `POST /api/v1/projects/{id}/candidates` (custom sampler): pairs of segment starts with a
/// score each, computed by the client (its own acquisition function, a metric over segment
/// features, …). The best `take` become queries.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[cfg_attr(feature = "ssr", derive(utoipa::ToSchema))]
pub struct ScoredCandidates {
    pub candidates: Vec<ScoredPair>,
    pub take: i32,
}

#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[cfg_attr(feature = "ssr", derive(utoipa::ToSchema))]
pub struct ScoredPair {
    /// Global start steps of the two segments (the project's segment length each).
    pub starts: [i64; 2],
    /// Higher is asked first.
    pub score: f64,
}

/// The candidates that became queries, best first.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[cfg_attr(feature = "ssr", derive(utoipa::ToSchema))]
pub struct CandidatesAdded {
    pub added: Vec<[i64; 2]>,
    /// Queries the project may still get before `num_queries`.
    pub remaining: i32,
}

/// `POST /api/v1/online-runs`: a feedback buffer for a running RL agent. The server makes an
/// empty dataset and a comparative project over it; segments pushed later become queries,
/// newest first, and every `retrain_every` new labels retrain the reward model.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[cfg_attr(feature = "ssr", derive(utoipa::ToSchema))]
pub struct CreateOnlineRun {
    pub name: String,
    pub obs_dim: i32,
    pub act_dim: i32,
    /// Steps per pushed segment (every segment has exactly this many).
    pub segment_length: i32,
    #[serde(default = "default_overlap")]
    pub overlap: i32,
    #[serde(default = "default_fps")]
    pub fps: i32,
    #[serde(default)]
    pub instructions: String,
    /// How annotators see the observations; a line plot of every dim by default, the frames
    /// when the run has `frame_shape`.
    #[serde(default)]
    pub render: Option<RenderHint>,
    /// `[height, width, channels]` of a rendered frame that every pushed step carries (uint8,
    /// channels 1 or 3, at most 512 × 512). Annotators watch the frames; the reward model still
    /// learns from the observations.
    #[serde(default)]
    pub frame_shape: Option<[u32; 3]>,
    #[serde(default)]
    pub online: OnlineSettings,
}

/// An online run's retraining: a new reward model every `retrain_every` labels.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[cfg_attr(feature = "ssr", derive(utoipa::ToSchema))]
#[serde(default)]
pub struct OnlineSettings {
    pub retrain_every: i32,
    /// Training settings (an MLP ensemble), as for `POST /reward-models`.
    pub training: serde_json::Value,
}

impl Default for OnlineSettings {
    fn default() -> Self {
        OnlineSettings {
            retrain_every: 20,
            training: serde_json::json!({"ensemble_size": 3, "epochs": 50}),
        }
    }
}

/// One segment a client pushes: `segment_length` steps of observations and actions, and the
/// environment's reward when it has one (script teachers and evaluation use it; annotators never
/// see it).
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[cfg_attr(feature = "ssr", derive(utoipa::ToSchema))]
pub struct PushedSegment {
    pub observations: Vec<Vec<f32>>,
    pub actions: Vec<Vec<f32>>,
    #[serde(default)]
    pub rewards: Option<Vec<f32>>,
    /// The rendered frames of a run with `frame_shape`, required there: standard base64 of
    /// `segment_length × height × width × channels` bytes, step-major, each frame row-major.
    #[serde(default)]
    pub frames: Option<String>,
}

/// `POST /api/v1/online-runs/{id}/segments`.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[cfg_attr(feature = "ssr", derive(utoipa::ToSchema))]
pub struct PushSegments {
    pub segments: Vec<PushedSegment>,
}

/// What a push stored: the new segments' indices (the run's own numbering, from 0) and the
/// queries made of them.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[cfg_attr(feature = "ssr", derive(utoipa::ToSchema))]
pub struct PushedInfo {
    pub segments: Vec<i32>,
    pub queries_added: i32,
    pub num_segments: i32,
}

/// `GET /api/v1/online-runs/{id}`.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[cfg_attr(feature = "ssr", derive(utoipa::ToSchema))]
pub struct OnlineRunInfo {
    pub project_id: i32,
    pub dataset_id: i32,
    pub segment_length: i32,
    pub num_segments: i32,
    pub num_queries: i32,
    pub num_labels: i64,
    pub online: OnlineSettings,
    /// The newest reward model trained for the run, once one succeeded.
    pub latest_model: Option<i32>,
    /// A retraining is queued or running.
    pub training: bool,
}

/// A label of an online run, in the run's segment numbering.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[cfg_attr(feature = "ssr", derive(utoipa::ToSchema))]
pub struct OnlineLabel {
    pub id: i32,
    pub query_id: i32,
    /// The two segments compared, as numbered by the pushes.
    pub segments: [i32; 2],
    /// Comparative encoding: `[1, 0]` first preferred, `[0, 1]` second, `[0.5, 0.5]` equal.
    pub label: serde_json::Value,
    pub annotator: String,
    pub created_at: String,
}

/// Active query selection in rounds (the paper's Sec. 4 ablation, after PEBBLE): `initial`
/// random queries first; then, whenever every query has its labels, a reward ensemble is
/// trained on them, `pool` random candidate pairs are scored by the sampler's criterion, and
/// the best `per_round` become new queries, until the project has `num_queries`.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[cfg_attr(feature = "ssr", derive(utoipa::ToSchema))]
#[serde(default)]
pub struct ActiveSettings {
    pub initial: i32,
    pub per_round: i32,
    /// Candidate pairs drawn at random and scored per round (a large dataset is never scored
    /// pair by pair).
    pub pool: i32,
    /// Training settings of the round model (an MLP ensemble), as for `POST /reward-models`.
    pub training: serde_json::Value,
}

impl Default for ActiveSettings {
    fn default() -> Self {
        ActiveSettings {
            initial: 20,
            per_round: 10,
            // PEBBLE scores ten candidates per query asked (its `large_batch`).
            pool: 100,
            training: serde_json::json!({"ensemble_size": 5, "epochs": 60}),
        }
    }
}

/// The ex-ante filter of a project (the paper's expert validation set): how often gold queries
/// appear, and what accuracy on them an annotator needs.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[cfg_attr(feature = "ssr", derive(utoipa::ToSchema))]
#[serde(default)]
pub struct QualitySettings {
    /// Share of an annotator's queries that are gold (when gold queries they have not answered
    /// remain), `0..=1`.
    pub gold_rate: f64,
    /// Accuracy on gold below which an annotator is flagged and their labels leave exports and
    /// training.
    pub accuracy_threshold: f64,
    /// Gold answers needed before an annotator is judged.
    pub min_gold: u32,
    /// Flagged annotators also get no more queries.
    pub pause_below: bool,
}

impl Default for QualitySettings {
    fn default() -> Self {
        Self {
            gold_rate: 0.1,
            accuracy_threshold: 0.7,
            min_gold: 3,
            pause_below: false,
        }
    }
}

/// One gold query: its expert answer in the feedback type's encoding.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[cfg_attr(feature = "ssr", derive(utoipa::ToSchema))]
pub struct GoldItem {
    pub query_id: i32,
    pub label: serde_json::Value,
}

/// Body of `PUT /api/v1/projects/{id}/gold`; a `null` label removes a query from the gold set.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[cfg_attr(feature = "ssr", derive(utoipa::ToSchema))]
pub struct PutGold {
    pub gold: Vec<GoldItem>,
}

/// One annotator against the gold set.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[cfg_attr(feature = "ssr", derive(utoipa::ToSchema))]
pub struct AnnotatorQuality {
    pub user_id: i32,
    pub name: String,
    pub labels: usize,
    pub gold_answered: usize,
    /// Ties count: an "equal" answer is right only where the expert said equal.
    pub gold_correct: f64,
    pub accuracy: Option<f64>,
    pub flagged: bool,
    pub paused: bool,
    /// Has answered the gold a verdict needs (`min_gold`, or all the gold there is).
    #[serde(default)]
    pub qualified: bool,
    /// Their ordinary labels count (qualified and not flagged): toward overlap, exports and
    /// training.
    #[serde(default)]
    pub counted: bool,
}

/// Answer of `GET /api/v1/projects/{id}/quality`.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[cfg_attr(feature = "ssr", derive(utoipa::ToSchema))]
pub struct QualityReport {
    pub settings: QualitySettings,
    pub gold_queries: usize,
    pub annotators: Vec<AnnotatorQuality>,
    /// Accuracy on gold of every annotator's answers, and of the unflagged annotators' only.
    pub accuracy_all: Option<f64>,
    pub accuracy_kept: Option<f64>,
}

fn default_feedback() -> FeedbackType {
    FeedbackType::Comparative
}
fn default_sampler() -> String {
    "random".to_string()
}
fn default_fps() -> i32 {
    20
}
fn default_overlap() -> i32 {
    1
}

/// One segment of a query: `length` steps from global step `start` (flat dataset order).
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[cfg_attr(feature = "ssr", derive(utoipa::ToSchema))]
pub struct SegmentRef {
    pub start: i64,
    pub length: i32,
}

#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[cfg_attr(feature = "ssr", derive(utoipa::ToSchema))]
pub struct QueryInfo {
    pub id: i32,
    pub project_id: i32,
    /// The query's position in the project (admins only: to an annotator an out-of-order
    /// position would give gold away).
    #[serde(default)]
    pub index: Option<i32>,
    pub feedback_type: FeedbackType,
    pub segments: Vec<SegmentRef>,
}

/// Answer of `GET /api/v1/projects/{id}/next`. `query` is `None` when nothing is left for the caller.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[cfg_attr(feature = "ssr", derive(utoipa::ToSchema))]
pub struct NextQuery {
    pub query: Option<QueryInfo>,
    pub progress: ProjectProgress,
    /// The caller is paused in this project (accuracy on gold below the threshold).
    #[serde(default)]
    pub paused: bool,
    /// No query now, but more may come (an active round is choosing them, or an online run's
    /// agent is still pushing segments): ask again shortly.
    #[serde(default)]
    pub more_coming: bool,
}

/// A proposal box supplied with a visual dataset for one frame: `[xmin, ymin, xmax, ymax]` in
/// pixels of the frame, an optional class (one of the project's box classes, else the annotator's
/// current class applies) and an optional detector score.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[cfg_attr(feature = "ssr", derive(utoipa::ToSchema))]
pub struct ProposalBox {
    #[serde(rename = "box")]
    pub bbox: [f32; 4],
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub class: Option<String>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub score: Option<f32>,
}

/// The proposals of one frame, at a global step.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[cfg_attr(feature = "ssr", derive(utoipa::ToSchema))]
pub struct FrameProposals {
    pub step: i64,
    pub boxes: Vec<ProposalBox>,
}

/// Body of `PUT /api/v1/datasets/{id}/proposals`: replaces the proposals of the frames named.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[cfg_attr(feature = "ssr", derive(utoipa::ToSchema))]
pub struct PutProposals {
    pub proposals: Vec<FrameProposals>,
}

/// Step data of one segment. Arrays are flat, row-major, little-endian, base64-encoded
/// (`encoding = "f32le-base64"`; frames are `u8` base64) so a segment of images stays compact.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[cfg_attr(feature = "ssr", derive(utoipa::ToSchema))]
pub struct SegmentData {
    pub start: i64,
    pub length: i32,
    pub encoding: String,
    pub obs_dim: usize,
    pub act_dim: usize,
    pub observations: String,
    pub actions: String,
    /// Ground-truth rewards; only admins receive them.
    pub rewards: Option<String>,
    pub qpos_dim: usize,
    pub qpos: Option<String>,
    /// Proposal boxes of frames in this segment (global steps), if the dataset has any.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub proposals: Vec<FrameProposals>,
    /// `[H, W, C]` of each frame when the dataset has image observations.
    pub frame_shape: Option<Vec<usize>>,
    pub frames: Option<String>,
}

/// Answer of `GET /api/v1/queries/{id}/segments`.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[cfg_attr(feature = "ssr", derive(utoipa::ToSchema))]
pub struct QuerySegments {
    pub query_id: i32,
    pub render: RenderHint,
    pub segments: Vec<SegmentData>,
}

/// Body of `POST /api/v1/queries/{id}/labels`. `label` is the standardized encoding of the
/// project's feedback type (comparative: `[1,0]`, `[0,1]`, `[0.5,0.5]` or any pair summing to 1).
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[cfg_attr(feature = "ssr", derive(utoipa::ToSchema))]
pub struct LabelRequest {
    pub label: serde_json::Value,
    #[serde(default)]
    pub idempotency_key: Option<String>,
}

#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[cfg_attr(feature = "ssr", derive(utoipa::ToSchema))]
pub struct LabelInfo {
    pub id: i32,
    pub query_id: i32,
    pub project_id: i32,
    pub annotator: String,
    pub feedback_type: FeedbackType,
    pub label: serde_json::Value,
    pub created_at: String,
    /// False when this answers a retried submission that was already stored.
    pub created: bool,
}

/// Decodes a `f32le-base64` array.
pub fn decode_f32(b64: &str) -> Result<Vec<f32>, String> {
    use base64::Engine;
    let bytes = base64::engine::general_purpose::STANDARD
        .decode(b64)
        .map_err(|e| e.to_string())?;
    if bytes.len() % 4 != 0 {
        return Err("length is not a multiple of 4".into());
    }
    Ok(bytes
        .chunks_exact(4)
        .map(|c| f32::from_le_bytes([c[0], c[1], c[2], c[3]]))
        .collect())
}

/// Encodes a slice as `f32le-base64`.
pub fn encode_f32(values: &[f32]) -> String {
    use base64::Engine;
    let mut bytes = Vec::with_capacity(values.len() * 4);
    for v in values {
        bytes.extend_from_slice(&v.to_le_bytes());
    }
    base64::engine::general_purpose::STANDARD.encode(bytes)
}

/// Body of `POST /api/v1/reward-models`: train a reward model on a project's labels.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[cfg_attr(feature = "ssr", derive(utoipa::ToSchema))]
pub struct CreateRewardModel {
    pub project_id: i32,
    /// `mlp`, `cnn` or `transformer`.
    pub kind: String,
    /// Overrides of the architecture's defaults (the paper's hyperparameters), e.g.
    /// `{"epochs": 50, "lr": 0.0003, "batch_size": 64, "ensemble_size": 3, "seed": 0, "val_fraction": 0.2}`.
    #[serde(default)]
    pub settings: serde_json::Value,
}

#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[cfg_attr(feature = "ssr", derive(utoipa::ToSchema))]
pub struct EpochInfo {
    pub epoch: i32,
    pub train_loss: f64,
    /// Held-out accuracy; a tie counts as right when the model is unsure (see the README).
    pub val_accuracy: f64,
    /// Held-out accuracy on the labels that are not ties.
    pub val_accuracy_no_ties: Option<f64>,
    pub seconds: f64,
}

/// What a finished run says about itself; `pearson` and `scatter` need ground-truth rewards.
#[derive(Clone, Debug, Default, Serialize, Deserialize, PartialEq)]
#[cfg_attr(feature = "ssr", derive(utoipa::ToSchema))]
pub struct RewardReport {
    pub train_labels: usize,
    pub val_labels: usize,
    pub val_accuracy: f64,
    pub val_accuracy_no_ties: Option<f64>,
    /// Pearson correlation of learned and true step rewards.
    pub pearson: Option<f64>,
    /// Share of random held-out segment pairs that the learned reward orders as the true
    /// reward does (pairs of equal true return left out); the dataset needs true rewards.
    #[serde(default)]
    pub truth_accuracy: Option<f64>,
    /// A sample of `(true, learned)` step rewards for a scatter plot.
    pub scatter: Vec<[f32; 2]>,
}

#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[cfg_attr(feature = "ssr", derive(utoipa::ToSchema))]
pub struct RewardModelInfo {
    pub id: i32,
    pub project_id: i32,
    pub dataset_id: i32,
    pub kind: String,
    /// `queued`, `running`, `succeeded`, `failed` or `cancelled`.
    pub status: String,
    pub settings: serde_json::Value,
    pub error: Option<String>,
    pub created_at: String,
    pub started_at: Option<String>,
    pub finished_at: Option<String>,
    pub epochs: Vec<EpochInfo>,
    pub report: Option<RewardReport>,
    /// The active-selection round it was trained for; none for runs started by hand.
    #[serde(default)]
    pub round: Option<i32>,
}

/// Body of `POST /api/v1/reward-models/{id}/predict`: transitions as rows.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[cfg_attr(feature = "ssr", derive(utoipa::ToSchema))]
pub struct PredictRequest {
    pub observations: Vec<Vec<f32>>,
    #[serde(default)]
    pub actions: Vec<Vec<f32>>,
}

#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[cfg_attr(feature = "ssr", derive(utoipa::ToSchema))]
pub struct PredictResponse {
    /// One learned reward per transition (ensemble mean).
    pub rewards: Vec<f32>,
}

/// Answer of `GET /api/v1/projects/{id}/agreement`: how much the annotators agree, on units
/// answered at least twice (a query; for attribute feedback a query's attribute).
#[derive(Clone, Debug, Default, Serialize, Deserialize, PartialEq)]
#[cfg_attr(feature = "ssr", derive(utoipa::ToSchema))]
pub struct Agreement {
    pub categories: Vec<String>,
    /// Answers per category over every unit (how often ties are used, say).
    #[serde(default)]
    pub distribution: Vec<usize>,
    pub labels: usize,
    /// Units with at least two answers.
    pub units: usize,
    /// Share of agreeing pairs of answers on the same unit.
    pub percent_agreement: Option<f64>,
    pub fleiss_kappa: Option<f64>,
    pub krippendorff_alpha: Option<f64>,
    /// Cohen's kappa per pair of annotators with shared units.
    pub pairs: Vec<PairAgreement>,
    pub annotators: Vec<AnnotatorAgreement>,
    /// Why nothing was computed (e.g. keypoint labels are not categorical).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub note: Option<String>,
}

#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[cfg_attr(feature = "ssr", derive(utoipa::ToSchema))]
pub struct PairAgreement {
    pub a: String,
    pub b: String,
    pub shared: usize,
    pub agreement: Option<f64>,
    pub cohen_kappa: Option<f64>,
}

#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[cfg_attr(feature = "ssr", derive(utoipa::ToSchema))]
pub struct AnnotatorAgreement {
    pub name: String,
    pub answers: usize,
    /// Share of answers equal to the other annotators' majority on the unit (where they have
    /// one).
    pub with_others_majority: Option<f64>,
    /// The Dawid–Skene estimate of this annotator's chance of answering right.
    pub dawid_skene_accuracy: Option<f64>,
}

/// One expert example as an admin sets it: a query of the project, the expert's answer (in the
/// type's encoding) and why (Markdown).
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[cfg_attr(feature = "ssr", derive(utoipa::ToSchema))]
pub struct ExampleItem {
    pub query_id: i32,
    pub label: serde_json::Value,
    #[serde(default)]
    pub analysis: String,
}

/// Body of `PUT /api/v1/projects/{id}/examples`: the whole list, in the order to show it.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[cfg_attr(feature = "ssr", derive(utoipa::ToSchema))]
pub struct PutExamples {
    pub examples: Vec<ExampleItem>,
}

/// An expert example as annotators see it (`GET /api/v1/projects/{id}/examples`).
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[cfg_attr(feature = "ssr", derive(utoipa::ToSchema))]
pub struct ExpertExample {
    pub query: QueryInfo,
    pub label: serde_json::Value,
    pub analysis: String,
    /// The analysis as sanitized HTML, rendered by the server.
    pub analysis_html: String,
}

/// One person of a project (`GET /api/v1/projects/{id}/people`).
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[cfg_attr(feature = "ssr", derive(utoipa::ToSchema))]
pub struct PersonProgress {
    pub user_id: i32,
    pub name: String,
    /// Deactivated accounts cannot log in or use their tokens.
    pub active: bool,
    /// Still assigned to the project (someone removed keeps their labels).
    pub member: bool,
    pub labels: usize,
    pub skipped: usize,
    pub last_label_at: Option<String>,
    pub gold_accuracy: Option<f64>,
    pub flagged: bool,
}

/// Body of `PATCH /api/v1/users/{id}`.
#[derive(Clone, Debug, Default, Serialize, Deserialize, PartialEq)]
#[cfg_attr(feature = "ssr", derive(utoipa::ToSchema))]
pub struct PatchUser {
    #[serde(default)]
    pub active: Option<bool>,
    /// A new password (at least 8 characters); revokes the user's sessions and API tokens.
    #[serde(default)]
    pub password: Option<String>,
}

/// Body of `PATCH /api/v1/projects/{id}`: the settings that can change once queries exist
/// (each optional). `due` is RFC 3339 or `""` to clear it.
#[derive(Clone, Debug, Default, Serialize, Deserialize, PartialEq)]
#[cfg_attr(feature = "ssr", derive(utoipa::ToSchema))]
#[serde(default)]
pub struct PatchProject {
    pub name: Option<String>,
    pub instructions: Option<String>,
    pub fps: Option<i32>,
    pub overlap: Option<i32>,
    pub quality: Option<QualitySettings>,
    pub archived: Option<bool>,
    pub due: Option<String>,
    /// Attributes, rating levels or box classes; only while the project has no labels, gold
    /// answers or examples (they are encoded against these).
    pub feedback_config: Option<FeedbackConfig>,
}

/// A project's labels over time (`GET /api/v1/projects/{id}/timeline`): cumulative counts at
/// up to 200 instants from the first label to now.
#[derive(Clone, Debug, Default, Serialize, Deserialize, PartialEq)]
#[cfg_attr(feature = "ssr", derive(utoipa::ToSchema))]
pub struct Timeline {
    pub points: Vec<TimelinePoint>,
    pub total_queries: i64,
}

#[derive(Clone, Debug, Default, Serialize, Deserialize, PartialEq)]
#[cfg_attr(feature = "ssr", derive(utoipa::ToSchema))]
pub struct TimelinePoint {
    /// Unix milliseconds.
    pub t_ms: i64,
    /// Labels given up to `t_ms`.
    pub labels: i64,
    /// Queries that had all the labels they want by `t_ms`.
    pub complete: i64,
}

/// Body of `POST /api/v1/markdown` (admin): Markdown to preview.
#[derive(Clone, Debug, Default, Serialize, Deserialize, PartialEq)]
#[cfg_attr(feature = "ssr", derive(utoipa::ToSchema))]
pub struct MarkdownPreview {
    pub markdown: String,
}

/// Answer of `POST /api/v1/markdown`: the sanitized HTML annotators would see.
#[derive(Clone, Debug, Default, Serialize, Deserialize, PartialEq)]
#[cfg_attr(feature = "ssr", derive(utoipa::ToSchema))]
pub struct RenderedMarkdown {
    pub html: String,
}

/// What a label import did.
#[derive(Debug, Default, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "ssr", derive(utoipa::ToSchema))]
pub struct ImportSummary {
    pub imported: usize,
    /// Labels already present (same annotator and query).
    pub duplicates: usize,
    pub queries_created: usize,
}
