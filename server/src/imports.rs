//! Label imports, checked against a project before the store takes them: JSONL (the export
//! format, raw step positions) and Clean-Offline-RLHF label sets (pickled arrays of
//! `qlearning_dataset` positions, [`crate::export::clean_offline::read`]). Both end as the
//! same [`ImportItem`]s, so a set from either goes through the same checks and the same
//! [`crate::store::labels::import`].

use crate::export::clean_offline::read::{self as sets, Entry};
use crate::export::jsonl;
use crate::feedback;
use crate::sampler::segment_fits;
use crate::store::entities::{dataset, episode, project};
use crate::store::labels::ImportItem;
use crate::store::{StoreError, StoreResult, datasets, projects};
use app::wire::FeedbackType;
use sea_orm::ConnectionTrait;

#[cfg(test)]
mod fuzz;

/// The formats labels come in.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Deserialize, clap::ValueEnum)]
#[serde(rename_all = "kebab-case")]
pub enum ImportFormat {
    /// JSON Lines as the JSONL export writes them (raw step positions).
    #[default]
    Jsonl,
    /// A Clean-Offline-RLHF label set (a zip or folder of pickled arrays).
    CleanOfflineRlhf,
}

/// Checks JSONL `text` against project `p`; errors name the line.
pub async fn validate_jsonl(
    db: &impl ConnectionTrait,
    p: &project::Model,
    text: &str,
) -> StoreResult<Vec<ImportItem>> {
    let lines = jsonl::parse(text).map_err(StoreError::Invalid)?;
    let d = datasets::by_id(db, p.dataset_id).await?;
    let episodes = datasets::episodes(db, d.id).await?;
    with_target(p, &d, &episodes, |target| check_import_lines(target, lines))
}

/// Reads the Clean-Offline-RLHF label set for project `p` among `entries` (a zip's or a
/// folder's files) and checks it like JSONL lines; starts are mapped from `qlearning_dataset`
/// positions to raw steps, and errors name the file and the index in its arrays.
pub async fn validate_clean_offline(
    db: &impl ConnectionTrait,
    p: &project::Model,
    entries: Vec<Entry>,
) -> StoreResult<Vec<ImportItem>> {
    if projects::feedback_type(p) != FeedbackType::Comparative {
        return Err(StoreError::Invalid(format!(
            "Clean-Offline-RLHF label sets hold comparative labels; this project collects {} \
             feedback",
            projects::feedback_type(p).as_str()
        )));
    }
    let d = datasets::by_id(db, p.dataset_id).await?;
    let set = sets::read_set(entries, &d.env, p.segment_length).map_err(StoreError::Invalid)?;
    let episodes = datasets::episodes(db, d.id).await?;
    let index = datasets::qindex_of(d.num_steps, &episodes);
    let len = i64::from(p.segment_length);
    let mut lines = Vec::with_capacity(set.labels.len());
    for l in &set.labels {
        let raw = |q: i64, file: &str| {
            index
                .to_raw(q, len)
                .map_err(|e| format!("{file} index {}: start {q}: {e}", l.index))
        };
        let start_0 = raw(l.q_start_0, &set.files[1]).map_err(StoreError::Invalid)?;
        let start_1 = raw(l.q_start_1, &set.files[2]).map_err(StoreError::Invalid)?;
        lines.push((
            l.index,
            jsonl::JsonlLabel {
                feedback: FeedbackType::Comparative.as_str().into(),
                query: None,
                annotator: None,
                start_0,
                start_1: Some(start_1),
                length: p.segment_length,
                label: serde_json::json!(l.value),
                global_steps: None,
                created_at: None,
            },
        ));
    }
    let files = set.files.join(", ");
    with_target(p, &d, &episodes, |target| {
        check_lines(target, lines, |i| format!("{files}: index {i}"))
    })
}

/// Runs `check` against project `p`'s [`ImportTarget`], from its dataset and episodes.
fn with_target(
    p: &project::Model,
    d: &dataset::Model,
    episodes: &[episode::Model],
    check: impl FnOnce(&ImportTarget) -> Result<Vec<ImportItem>, String>,
) -> StoreResult<Vec<ImportItem>> {
    let spans = projects::spans_of(episodes);
    let config = projects::feedback_config(p);
    let target = ImportTarget {
        kind: projects::feedback_type(p),
        ctx: feedback::LabelContext {
            config: &config,
            segment_length: i64::from(p.segment_length),
            frame_size: datasets::frame_size(d),
        },
        segment_length: p.segment_length,
        spans: &spans,
    };
    check(&target).map_err(StoreError::Invalid)
}

/// What imported lines are checked against: the project's settings and its dataset's
/// episodes, loaded once per import.
pub struct ImportTarget<'a> {
    pub kind: FeedbackType,
    pub ctx: feedback::LabelContext<'a>,
    pub segment_length: i32,
    pub spans: &'a [crate::sampler::EpisodeSpan],
}

/// Checks parsed JSONL lines (`(line number, line)`, from [`jsonl::parse`]) against the
/// project, without touching the store; the first bad line's error starts with `line N: `.
pub fn check_import_lines(
    target: &ImportTarget,
    lines: Vec<(usize, jsonl::JsonlLabel)>,
) -> Result<Vec<ImportItem>, String> {
    check_lines(target, lines, |n| format!("line {n}"))
}

/// [`check_import_lines`] with errors placed by `place` (a line, an index in arrays).
fn check_lines(
    target: &ImportTarget,
    lines: Vec<(usize, jsonl::JsonlLabel)>,
    place: impl Fn(usize) -> String,
) -> Result<Vec<ImportItem>, String> {
    let kind = target.kind;
    let arity = feedback::arity(kind);
    let mut items = Vec::with_capacity(lines.len());
    for (n, line) in lines {
        let err = |m: String| format!("{}: {m}", place(n));
        if line.feedback != kind.as_str() {
            return Err(err(format!(
                "feedback `{}` does not match the project's `{}`",
                line.feedback,
                kind.as_str()
            )));
        }
        if line.length != target.segment_length {
            return Err(err(format!(
                "length {} differs from the project's segment length {}",
                line.length, target.segment_length
            )));
        }
        let start_1 = match (arity, line.start_1) {
            (2, Some(s)) => Some(s),
            (2, None) => return Err(err(format!("{} labels need `start_1`", kind.as_str()))),
            (_, Some(s)) if s != line.start_0 => {
                return Err(err(format!(
                    "{} labels have one segment: no `start_1`",
                    kind.as_str()
                )));
            }
            _ => None,
        };
        for s in std::iter::once(line.start_0).chain(start_1) {
            if !segment_fits(target.spans, s, i64::from(line.length)) {
                return Err(err(format!(
                    "segment at {s} of length {} does not lie inside one episode",
                    line.length
                )));
            }
        }
        let value = feedback::normalize(kind, &target.ctx, &line.label).map_err(err)?;
        // The store creates unknown annotators; a name it would refuse is this line's
        // error, not a line-less failure of the whole import. (Every stored name passed
        // this check, so known annotators are never refused here.)
        if let Some(name) = &line.annotator {
            crate::store::users::UserName::parse(name)
                .map_err(|e| err(format!("annotator `{name}`: {e}")))?;
        }
        let created_at = line.created_at.as_deref().and_then(jsonl::parse_time);
        items.push(ImportItem {
            start_0: line.start_0,
            start_1,
            value,
            annotator: line.annotator,
            created_at,
        });
    }
    Ok(items)
}
