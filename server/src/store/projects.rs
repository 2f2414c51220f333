//! Projects: creation (which samples its queries in the same transaction), look-ups, members,
//! and progress figures.

use super::entities::{dataset, episode, project, project_member, query};
use super::users::{SessionAccount, SessionCheck};
use super::{StoreError, StoreResult, datasets, ph};
use crate::now_ms;
use crate::sampler::{self, EpisodeSpan};
use app::wire::{
    ActiveSettings, AttributeDef, CreateProject, FeedbackConfig, FeedbackType, ProjectInfo,
    ProjectProgress, QualitySettings,
};
use sea_orm::{
    ActiveModelTrait, ColumnTrait, ConnectionTrait, DatabaseConnection, EntityTrait,
    FromQueryResult, PaginatorTrait, QueryFilter, QueryOrder, Set, Statement,
};

/// A project request whose fields were checked.
pub struct ValidProject {
    pub name: String,
    pub dataset_id: i32,
    pub feedback_type: FeedbackType,
    pub feedback_config: FeedbackConfig,
    pub sampler: String,
    pub segment_length: i32,
    pub num_queries: i32,
    pub fps: i32,
    pub overlap: i32,
    pub seed: i64,
    pub instructions: String,
    pub quality: QualitySettings,
    pub due_at: Option<i64>,
    /// Round settings; set exactly when the sampler is an active one.
    pub active: Option<ActiveSettings>,
}

/// Checks the settings of `kind` and fills in defaults; other types' settings are dropped.
pub fn validate_feedback_config(
    kind: FeedbackType,
    cfg: FeedbackConfig,
) -> Result<FeedbackConfig, String> {
    fn names(list: &[String], what: &str, max: usize) -> Result<(), String> {
        if list.len() > max {
            return Err(format!("at most {max} {what}"));
        }
        let mut seen = std::collections::HashSet::new();
        for n in list {
            if n.trim().is_empty() || n.chars().count() > 64 {
                return Err(format!("{what} need names of 1 to 64 characters"));
            }
            if !seen.insert(n.as_str()) {
                return Err(format!("{what}: `{n}` appears twice"));
            }
        }
        Ok(())
    }
    let mut out = FeedbackConfig::default();
    match kind {
        FeedbackType::Comparative | FeedbackType::Keypoint => {}
        FeedbackType::Attribute => {
            if cfg.attributes.is_empty() {
                return Err(
                    "attribute feedback needs at least one attribute (name and description)".into(),
                );
            }
            let list: Vec<String> = cfg
                .attributes
                .iter()
                .map(|a| a.name.trim().to_owned())
                .collect();
            names(&list, "attributes", 32)?;
            if cfg.attributes.iter().any(|a| a.description.len() > 2000) {
                return Err("attribute descriptions are limited to 2000 bytes".into());
            }
            out.attributes = cfg
                .attributes
                .into_iter()
                .map(|a| AttributeDef {
                    name: a.name.trim().to_owned(),
                    description: a.description,
                })
                .collect();
        }
        FeedbackType::Evaluative => {
            out.rating_levels = if cfg.rating_levels.is_empty() {
                ["bad", "average", "good"].map(String::from).to_vec()
            } else {
                cfg.rating_levels
                    .iter()
                    .map(|l| l.trim().to_owned())
                    .collect()
            };
            if out.rating_levels.len() < 2 {
                return Err("evaluative feedback needs at least 2 rating levels".into());
            }
            names(&out.rating_levels, "rating levels", 10)?;
        }
        FeedbackType::Visual => {
            out.box_classes = if cfg.box_classes.is_empty() {
                vec!["object".to_owned()]
            } else {
                cfg.box_classes
                    .iter()
                    .map(|c| c.trim().to_owned())
                    .collect()
            };
            names(&out.box_classes, "box classes", 100)?;
        }
    }
    Ok(out)
}

/// A project's stored feedback settings (defaults if the column predates them).
pub fn feedback_config(p: &project::Model) -> FeedbackConfig {
    serde_json::from_str(&p.feedback_config).unwrap_or_default()
}

/// Applies `patch` to project `id`, validated like creation; returns the updated project. New
/// settings may change which labels count, so this runs alone in the project
/// ([`super::ProjectLock::Exclusive`]).
pub async fn update(
    db: &DatabaseConnection,
    id: i32,
    patch: app::wire::PatchProject,
) -> StoreResult<project::Model> {
    let txn = super::begin_write(db).await?;
    super::lock_project(&txn, id, super::ProjectLock::Exclusive).await?;
    let p = update_in(&txn, id, patch).await?;
    txn.commit().await?;
    Ok(p)
}

async fn update_in(
    db: &impl ConnectionTrait,
    id: i32,
    patch: app::wire::PatchProject,
) -> StoreResult<project::Model> {
    let p0 = by_id(db, id).await?;
    let name = p0.name.clone();
    let mut m: project::ActiveModel = p0.clone().into();
    let bad = |m: String| StoreError::Invalid(m);
    if let Some(n) = patch.name {
        let n = n.trim().to_owned();
        if n.is_empty() || n.chars().count() > 128 {
            return Err(bad("project name must have 1 to 128 characters".into()));
        }
        m.name = Set(n);
    }
    if let Some(i) = patch.instructions {
        if i.len() > 200_000 {
            return Err(bad("instructions are limited to 200 kB".into()));
        }
        m.instructions = Set(i);
    }
    if let Some(f) = patch.fps {
        if !(1..=240).contains(&f) {
            return Err(bad("fps must be between 1 and 240".into()));
        }
        m.fps = Set(f);
    }
    if let Some(o) = patch.overlap {
        if !(1..=1000).contains(&o) {
            return Err(bad(
                "overlap (labels wanted per query) must be between 1 and 1000".into(),
            ));
        }
        m.overlap = Set(o);
    }
    if let Some(q) = &patch.quality {
        validate_quality(q).map_err(bad)?;
        m.quality = Set(serde_json::to_string(q).map_err(|e| bad(e.to_string()))?);
    }
    if let Some(a) = patch.archived {
        m.archived = Set(a);
    }
    if let Some(d) = patch.due {
        m.due_at = Set(parse_due(&d).map_err(bad)?);
    }
    if let Some(cfg) = patch.feedback_config {
        let cfg = validate_feedback_config(feedback_type(&p0), cfg).map_err(bad)?;
        if cfg != feedback_config(&p0) {
            if has_answers(db, p0.id).await? {
                return Err(StoreError::Conflict(
                    "the feedback settings cannot change once the project has labels, gold \
                     answers or expert examples (they are encoded against them)"
                        .into(),
                ));
            }
            m.feedback_config = Set(serde_json::to_string(&cfg).map_err(|e| bad(e.to_string()))?);
        }
    }
    let overlap_changed = patch.overlap.is_some_and(|o| o != p0.overlap);
    let quality_changed = patch.quality.as_ref().is_some_and(|q| *q != quality(&p0));
    let updated = m.update(db).await.map_err(|e| {
        if super::is_unique_violation(&e) {
            StoreError::Conflict(format!(
                "another project already has this name (was `{name}`)"
            ))
        } else {
            StoreError::from(e)
        }
    })?;
    // New settings judge everyone anew (and recount when anything changed).
    if quality_changed {
        super::gold::refresh_counted(db, &updated, None).await?;
    }
    if overlap_changed {
        super::labels::recount_complete(db, id).await?;
    }
    if overlap_changed || quality_changed {
        return by_id(db, id).await;
    }
    Ok(updated)
}

/// A due date as given (RFC 3339, `""` for none) as Unix milliseconds.
fn parse_due(d: &str) -> Result<Option<i64>, String> {
    if d.trim().is_empty() {
        return Ok(None);
    }
    let t = time::OffsetDateTime::parse(d.trim(), &time::format_description::well_known::Rfc3339)
        .map_err(|e| format!("due: {e} (use RFC 3339, e.g. 2027-01-31T18:00:00Z)"))?;
    Ok(Some((t.unix_timestamp_nanos() / 1_000_000) as i64))
}

/// Whether anything is stored in the project's label encoding: labels, gold or examples.
async fn has_answers(db: &impl ConnectionTrait, project_id: i32) -> StoreResult<bool> {
    let backend = db.get_database_backend();
    let sql = format!(
        "SELECT (EXISTS (SELECT 1 FROM labels WHERE project_id = {p}) \
           OR EXISTS (SELECT 1 FROM expert_examples WHERE project_id = {p}) \
           OR EXISTS (SELECT 1 FROM gold_answers WHERE project_id = {p})) AS found",
        p = ph(backend, 1)
    );
    let row = db
        .query_one_raw(Statement::from_sql_and_values(
            backend,
            sql,
            [project_id.into()],
        ))
        .await?;
    Ok(row
        .map(|r| r.try_get::<bool>("", "found"))
        .transpose()?
        .unwrap_or(false))
}

/// A project's quality settings (defaults if the column predates them).
pub fn quality(p: &project::Model) -> QualitySettings {
    serde_json::from_str(&p.quality).unwrap_or_default()
}

fn validate_quality(q: &QualitySettings) -> Result<(), String> {
    if !(0.0..=1.0).contains(&q.gold_rate) {
        return Err("quality.gold_rate must be between 0 and 1".into());
    }
    if !(0.0..=1.0).contains(&q.accuracy_threshold) {
        return Err("quality.accuracy_threshold must be between 0 and 1".into());
    }
    if q.min_gold > 10_000 {
        return Err("quality.min_gold must be at most 10000".into());
    }
    Ok(())
}

pub fn feedback_type(p: &project::Model) -> FeedbackType {
    FeedbackType::parse(&p.feedback_type).unwrap_or(FeedbackType::Comparative)
}

impl ValidProject {
    pub fn parse(req: CreateProject) -> Result<Self, String> {
        let name = req.name.trim().to_owned();
        if name.is_empty() || name.chars().count() > 128 {
            return Err("project name must have 1 to 128 characters".into());
        }
        let active = validate_active(&req)?;
        let feedback_config = validate_feedback_config(req.feedback_type, req.feedback_config)?;
        if !(1..=100_000).contains(&req.segment_length) {
            return Err("segment_length must be between 1 and 100000 steps".into());
        }
        if req.num_queries < 1 {
            return Err("num_queries must be at least 1".into());
        }
        if !(1..=240).contains(&req.fps) {
            return Err("fps must be between 1 and 240".into());
        }
        if !(1..=1000).contains(&req.overlap) {
            return Err("overlap (labels wanted per query) must be between 1 and 1000".into());
        }
        if req.instructions.len() > 200_000 {
            return Err("instructions are limited to 200 kB".into());
        }
        sampler::by_name(&req.sampler).map_err(|e| e.to_string())?;
        validate_quality(&req.quality)?;
        let due_at = parse_due(req.due.as_deref().unwrap_or(""))?;
        Ok(ValidProject {
            name,
            dataset_id: req.dataset_id,
            feedback_type: req.feedback_type,
            feedback_config,
            sampler: req.sampler,
            segment_length: req.segment_length,
            num_queries: req.num_queries,
            fps: req.fps,
            overlap: req.overlap,
            seed: req.seed.unwrap_or_else(|| now_ms() & 0xFFFF_FFFF),
            instructions: req.instructions,
            quality: req.quality,
            due_at,
            active,
        })
    }
}

/// The round settings of an active sampler, defaults filled in; an error for settings given
/// to a sampler that has no rounds.
fn validate_active(req: &CreateProject) -> Result<Option<ActiveSettings>, String> {
    if req.sampler == sampler::CUSTOM {
        // Later queries come from posted scores: only `initial` applies.
        if crate::feedback::arity(req.feedback_type) != 2 {
            return Err(format!(
                "the custom sampler ranks pairs of segments: it needs comparative or attribute \
                 feedback, not {}",
                req.feedback_type.as_str()
            ));
        }
        let mut a = req.active.clone().unwrap_or_default();
        a.initial = a.initial.min(req.num_queries);
        if a.initial < 1 {
            return Err("active.initial must be at least 1".into());
        }
        return Ok(Some(a));
    }
    if sampler::criterion(&req.sampler).is_none() {
        if req.active.is_some() {
            return Err(format!(
                "`active` settings apply to the disagreement, entropy and custom samplers, not `{}`",
                req.sampler
            ));
        }
        return Ok(None);
    }
    if req.feedback_type != FeedbackType::Comparative {
        return Err(format!(
            "the {} sampler ranks pairs by a reward ensemble's preferences: it needs comparative \
             feedback, not {}",
            req.sampler,
            req.feedback_type.as_str()
        ));
    }
    let mut a = req.active.clone().unwrap_or_default();
    a.initial = a.initial.min(req.num_queries);
    if a.initial < 2 {
        return Err("active.initial must be at least 2 (the first model needs labels)".into());
    }
    if a.per_round < 1 {
        return Err("active.per_round must be at least 1".into());
    }
    if !(a.per_round..=100_000).contains(&a.pool) {
        return Err("active.pool must be between per_round and 100000 candidate pairs".into());
    }
    let defaults = ActiveSettings::default().training;
    if a.training.is_null() {
        a.training = defaults;
    }
    crate::reward::config::TrainConfig::with_overrides(
        crate::reward::config::ModelKind::Mlp,
        &a.training,
    )
    .map_err(|e| format!("active.training: {e}"))?;
    Ok(Some(a))
}

/// A project's round settings, when its sampler selects in rounds.
pub fn active_settings(p: &project::Model) -> Option<ActiveSettings> {
    p.active
        .as_deref()
        .and_then(|a| serde_json::from_str(a).ok())
}

pub async fn episode_spans(
    db: &impl ConnectionTrait,
    dataset_id: i32,
) -> StoreResult<Vec<EpisodeSpan>> {
    Ok(spans_of(&datasets::episodes(db, dataset_id).await?))
}

/// The spans of episode rows already read.
pub fn spans_of(episodes: &[episode::Model]) -> Vec<EpisodeSpan> {
    episodes
        .iter()
        .map(|e| EpisodeSpan {
            start: e.start,
            length: i64::from(e.length),
        })
        .collect()
}

/// The episodes as the samplers draw from them: each without a last step that D4RL's
/// `qlearning_dataset` drops (a timeout, or the dataset's last step), so every sampled segment
/// has a position in the index space of the Clean-Offline-RLHF label files
/// (`dataset::qlearning`). Offline datasets only: an online run pairs its pushes itself.
pub async fn sampling_spans(
    db: &impl ConnectionTrait,
    d: &dataset::Model,
) -> StoreResult<Vec<EpisodeSpan>> {
    let episodes = datasets::episodes(db, d.id).await?;
    let index = datasets::qindex_of(d.num_steps, &episodes);
    Ok(crate::sampler::kept_spans(spans_of(&episodes), &index))
}

/// Creates the project and samples its queries; `gold_key` as in
/// [`crate::config::Settings::gold_key`].
pub async fn create(
    db: &DatabaseConnection,
    p: ValidProject,
    gold_key: Option<&str>,
) -> StoreResult<project::Model> {
    let txn = super::begin_write(db).await?;
    let ds = datasets::by_id(&txn, p.dataset_id)
        .await
        .map_err(|_| StoreError::Invalid(format!("no dataset {}", p.dataset_id)))?;
    let spans = sampling_spans(&txn, &ds).await?;
    if p.feedback_type == FeedbackType::Visual && ds.frame_shape.is_none() {
        return Err(StoreError::Invalid(format!(
            "visual feedback needs image frames, and dataset `{}` has none",
            ds.name
        )));
    }
    let sampler = sampler::by_name(&p.sampler).map_err(|e| StoreError::Invalid(e.to_string()))?;
    let arity = crate::feedback::arity(p.feedback_type);
    // Active samplers start with their random first round; the rest follow from labels.
    let first = p.active.as_ref().map_or(p.num_queries, |a| a.initial);
    let (h, n, seed) = (i64::from(p.segment_length), first as u64, p.seed as u64);
    let pairs = if arity == 2 {
        sampler.sample(&spans, h, n, seed)
    } else {
        sampler
            .sample_single(&spans, h, n, seed)
            .map(|s| s.into_iter().map(|a| (a, a)).collect())
    }
    .map_err(|e| StoreError::Invalid(e.to_string()))?;
    let now = now_ms();
    let model = project::ActiveModel {
        name: Set(p.name.clone()),
        dataset_id: Set(ds.id),
        feedback_type: Set(p.feedback_type.as_str().to_owned()),
        sampler: Set(p.sampler),
        segment_length: Set(p.segment_length),
        num_queries: Set(p.num_queries),
        fps: Set(p.fps),
        overlap: Set(p.overlap),
        seed: Set(p.seed),
        instructions: Set(p.instructions),
        archived: Set(false),
        created_at: Set(now),
        gold_secret: Set(Some(crate::crowd::gold::project_secret(gold_key, &p.name))),
        due_at: Set(p.due_at),
        active: Set(p
            .active
            .as_ref()
            .map(serde_json::to_string)
            .transpose()
            .map_err(|e| StoreError::Invalid(e.to_string()))?),
        feedback_config: Set(serde_json::to_string(&p.feedback_config)
            .map_err(|e| StoreError::Invalid(e.to_string()))?),
        quality: Set(
            serde_json::to_string(&p.quality).map_err(|e| StoreError::Invalid(e.to_string()))?
        ),
        ..Default::default()
    }
    .insert(&txn)
    .await
    .map_err(|e| {
        if super::is_unique_violation(&e) {
            StoreError::Conflict(format!("a project named `{}` already exists", p.name))
        } else {
            e.into()
        }
    })?;
    for (c, chunk) in pairs.chunks(1000).enumerate() {
        let rows = chunk
            .iter()
            .enumerate()
            .map(|(i, &(a, b))| query::ActiveModel {
                project_id: Set(model.id),
                ordinal: Set((c * 1000 + i) as i32),
                start_0: Set(a),
                start_1: Set(b),
                length: Set(p.segment_length),
                created_at: Set(now),
                arity: Set(arity),
                ..Default::default()
            });
        query::Entity::insert_many(rows).exec(&txn).await?;
    }
    txn.commit().await?;
    Ok(model)
}

pub async fn by_id(db: &impl ConnectionTrait, id: i32) -> StoreResult<project::Model> {
    project::Entity::find_by_id(id)
        .one(db)
        .await?
        .ok_or_else(|| StoreError::NotFound(format!("no project {id}")))
}

pub async fn by_name(db: &impl ConnectionTrait, name: &str) -> StoreResult<Option<project::Model>> {
    Ok(project::Entity::find()
        .filter(project::Column::Name.eq(name))
        .one(db)
        .await?)
}

/// All projects (admins) or the caller's memberships (annotators), oldest first.
pub async fn visible_to(
    db: &impl ConnectionTrait,
    user_id: i32,
    admin: bool,
) -> StoreResult<Vec<project::Model>> {
    let mut q = project::Entity::find().order_by_asc(project::Column::Id);
    if !admin {
        let ids: Vec<i32> = project_member::Entity::find()
            .filter(project_member::Column::UserId.eq(user_id))
            .all(db)
            .await?
            .into_iter()
            .map(|m| m.project_id)
            .collect();
        q = q
            .filter(project::Column::Id.is_in(ids))
            .filter(project::Column::Archived.eq(false));
    }
    Ok(q.all(db).await?)
}

/// The project and whether `user_id` is a member of it, in one statement (every annotator
/// request asks both).
pub async fn by_id_with_membership(
    db: &impl ConnectionTrait,
    id: i32,
    user_id: i32,
) -> StoreResult<(project::Model, bool)> {
    let (p, member, _) = with_membership(db, id, user_id, false, None).await?;
    Ok((p, member))
}

/// [`by_id_with_membership`], the project's gold count (`next` judges the caller on it) and
/// the caller's [`progress`] (a hand-out does not change it), in the same read.
pub async fn for_next(
    db: &impl ConnectionTrait,
    id: i32,
    user_id: i32,
) -> StoreResult<(project::Model, bool, usize, ProjectProgress)> {
    let (p, member, row) = with_membership(db, id, user_id, true, None).await?;
    let gold = usize::try_from(row.try_get::<i64>("", "gold_count")?).unwrap_or(0);
    Ok((p, member, gold, progress_of(&row)?))
}

/// What [`for_next`] reads, for the user of `session`, with the session's account when the
/// session is valid, in the same round trip.
pub struct ForNext {
    pub project: project::Model,
    pub member: bool,
    pub gold_queries: usize,
    pub progress: ProjectProgress,
    pub account: Option<SessionAccount>,
}

/// [`for_next`] with the session check of `session` in the same statement.
pub async fn for_next_checked(
    db: &impl ConnectionTrait,
    id: i32,
    session: &SessionCheck<'_>,
) -> StoreResult<ForNext> {
    let (project, member, row) =
        with_membership(db, id, session.user_id, true, Some(session)).await?;
    Ok(ForNext {
        project,
        member,
        gold_queries: usize::try_from(row.try_get::<i64>("", "gold_count")?).unwrap_or(0),
        progress: progress_of(&row)?,
        account: super::users::caller_of(&row)?,
    })
}

async fn with_membership(
    db: &impl ConnectionTrait,
    id: i32,
    user_id: i32,
    for_next: bool,
    session: Option<&SessionCheck<'_>>,
) -> StoreResult<(project::Model, bool, sea_orm::QueryResult)> {
    let backend = db.get_database_backend();
    let (p1, p2) = (ph(backend, 1), ph(backend, 2));
    let more = if for_next {
        format!(
            ", (SELECT COUNT(*) FROM gold_answers g WHERE g.project_id = p.id) AS gold_count, {}",
            progress_columns(&p1, &p2)
        )
    } else {
        String::new()
    };
    let (caller_columns, caller) = match session {
        Some(_) => (
            ", caller.caller_name, caller.caller_role, caller.caller_active",
            super::users::caller_join(&p2, &ph(backend, 3), &ph(backend, 4)),
        ),
        None => ("", String::new()),
    };
    let sql = format!(
        "SELECT p.*, EXISTS (SELECT 1 FROM project_members m \
         WHERE m.project_id = p.id AND m.user_id = {p2}) AS is_member{more}{caller_columns} \
         FROM projects p {caller} WHERE p.id = {p1}"
    );
    let row = match session {
        Some(s) => {
            let values = [id.into(), user_id.into(), s.token_hash.into(), s.now.into()];
            super::one_row(db, sql, values).await?
        }
        None => super::one_row(db, sql, [id.into(), user_id.into()]).await?,
    }
    .ok_or_else(|| StoreError::NotFound(format!("no project {id}")))?;
    let p = project::Model::from_query_result(&row, "")?;
    let member = row.try_get::<bool>("", "is_member")?;
    Ok((p, member, row))
}

pub async fn is_member(
    db: &impl ConnectionTrait,
    project_id: i32,
    user_id: i32,
) -> StoreResult<bool> {
    Ok(project_member::Entity::find_by_id((project_id, user_id))
        .one(db)
        .await?
        .is_some())
}

pub async fn add_member(
    db: &impl ConnectionTrait,
    project_id: i32,
    user_id: i32,
) -> StoreResult<()> {
    if is_member(db, project_id, user_id).await? {
        return Ok(());
    }
    project_member::ActiveModel {
        project_id: Set(project_id),
        user_id: Set(user_id),
    }
    .insert(db)
    .await?;
    Ok(())
}

/// True when the user may see some project on this dataset.
pub async fn member_of_dataset(
    db: &impl ConnectionTrait,
    dataset_id: i32,
    user_id: i32,
) -> StoreResult<bool> {
    let ids: Vec<i32> = project::Entity::find()
        .filter(project::Column::DatasetId.eq(dataset_id))
        .filter(project::Column::Archived.eq(false))
        .all(db)
        .await?
        .into_iter()
        .map(|p| p.id)
        .collect();
    Ok(project_member::Entity::find()
        .filter(project_member::Column::UserId.eq(user_id))
        .filter(project_member::Column::ProjectId.is_in(ids))
        .count(db)
        .await?
        > 0)
}

pub async fn progress(
    db: &impl ConnectionTrait,
    p: &project::Model,
    user_id: i32,
) -> StoreResult<ProjectProgress> {
    let backend = db.get_database_backend();
    let sql = format!(
        "SELECT {}",
        progress_columns(&ph(backend, 1), &ph(backend, 2))
    );
    match super::one_row(db, sql, [p.id.into(), user_id.into()]).await? {
        Some(r) => progress_of(&r),
        None => Ok(ProjectProgress::default()),
    }
}

/// Select-list columns of [`progress`] for the project in placeholder `project` and the
/// user in `user`, read back by [`progress_of`].
fn progress_columns(project: &str, user: &str) -> String {
    format!(
        "(SELECT MAX(ordinal) FROM queries WHERE project_id = {project}) AS last, \
         (SELECT COUNT(*) FROM labels WHERE user_id = {user} AND project_id = {project}) AS mine, {}",
        super::labels::tally_columns(project)
    )
}

fn progress_of(r: &sea_orm::QueryResult) -> StoreResult<ProjectProgress> {
    let last = r.try_get::<Option<i32>>("", "last")?;
    Ok(ProjectProgress {
        total_queries: last.map_or(0, |o| i64::from(o) + 1),
        labelled_by_me: r.try_get::<i64>("", "mine")?,
        complete_queries: r.try_get::<i64>("", "complete")?,
        total_labels: r.try_get::<i64>("", "labels")?,
    })
}

/// The project as `user_id` sees it; the quality settings go to `admin` callers only.
pub async fn info(
    db: &impl ConnectionTrait,
    p: &project::Model,
    ds: &dataset::Model,
    user_id: i32,
    admin: bool,
) -> StoreResult<ProjectInfo> {
    Ok(ProjectInfo {
        id: p.id,
        name: p.name.clone(),
        dataset_id: p.dataset_id,
        feedback_type: feedback_type(p),
        feedback_config: feedback_config(p),
        sampler: p.sampler.clone(),
        segment_length: p.segment_length,
        num_queries: p.num_queries,
        fps: p.fps,
        overlap: p.overlap,
        instructions: p.instructions.clone(),
        instructions_html: app::markdown::render_markdown(&p.instructions),
        quality: admin.then(|| quality(p)),
        due: p.due_at.map(crate::rfc3339),
        active: active_settings(p),
        archived: p.archived,
        render: datasets::render_hint(ds),
        progress: progress(db, p, user_id).await?,
    })
}
