//! Active-selection rounds of a project (`disagreement` / `entropy` samplers): when every
//! ordinary query has its labels and the project is short of `num_queries`, a round's training
//! run is queued; the worker trains it, scores a random candidate pool
//! (`sampler::active::best_pairs`) and appends the winners here. Each step re-checks the store,
//! so a round lost to a crash is simply started again by the next label.

use super::entities::{project, query, reward_model};
use super::{StoreError, StoreResult, datasets, ph, projects, reward_models};
use crate::now_ms;
use crate::reward::config::{ModelKind, TrainConfig};
use crate::sampler::active::Criterion;
use crate::sampler::{self, EpisodeSpan};
use app::wire::ActiveSettings;
use sea_orm::{
    ActiveValue::Set, ColumnTrait, ConnectionTrait, DatabaseConnection, EntityTrait, QueryFilter,
    QueryOrder, QuerySelect, Statement,
};
use std::collections::HashSet;

/// What the worker needs to choose a round's queries once the model is trained.
#[derive(Clone, Debug)]
pub struct RoundPlan {
    pub criterion: Criterion,
    /// Candidate pairs, none of them a query yet.
    pub pool: Vec<(i64, i64)>,
    /// How many of the pool to keep.
    pub take: usize,
}

/// The sampler's criterion and settings, for projects that select in rounds.
pub fn of(p: &project::Model) -> Option<(Criterion, ActiveSettings)> {
    Some((
        sampler::criterion(&p.sampler)?,
        projects::active_settings(p)?,
    ))
}

/// Ordinary queries (neither gold nor expert examples): their count, and how many still lack
/// the project's overlap in labels.
async fn ordinary_queries(
    db: &impl ConnectionTrait,
    p: &project::Model,
) -> StoreResult<(i64, i64)> {
    let backend = db.get_database_backend();
    let sql = format!(
        "SELECT COUNT(*) AS n, \
           COALESCE(SUM(CASE WHEN (SELECT COUNT(*) FROM labels l WHERE l.query_id = q.id \
             AND l.counted = 1) < {p2} \
             THEN 1 ELSE 0 END), 0) AS open \
         FROM queries q WHERE q.project_id = {p1} \
         AND {ORDINARY}",
        ORDINARY = super::queries::ORDINARY,
        p1 = ph(backend, 1),
        p2 = ph(backend, 2),
    );
    let row = db
        .query_one_raw(Statement::from_sql_and_values(
            backend,
            sql,
            [p.id.into(), p.overlap.into()],
        ))
        .await?;
    Ok(match row {
        Some(r) => (r.try_get::<i64>("", "n")?, r.try_get::<i64>("", "open")?),
        None => (0, 0),
    })
}

/// The project, its round settings and the number of its next round, when one is due: every
/// ordinary query has its labels, the project is short of `num_queries`, and no round run is
/// queued or running.
async fn due_round(
    db: &impl ConnectionTrait,
    project_id: i32,
) -> StoreResult<Option<(project::Model, ActiveSettings, i32)>> {
    let p = projects::by_id(db, project_id).await?;
    let Some((_, settings)) = of(&p) else {
        return Ok(None);
    };
    if p.archived {
        return Ok(None);
    }
    let (have, open) = ordinary_queries(db, &p).await?;
    if open > 0 || have >= i64::from(p.num_queries) {
        return Ok(None);
    }
    let runs = reward_model::Entity::find()
        .filter(reward_model::Column::ProjectId.eq(p.id))
        .filter(reward_model::Column::Round.is_not_null())
        .order_by_desc(reward_model::Column::Round)
        .all(db)
        .await?;
    if runs
        .iter()
        .any(|r| r.status == reward_models::QUEUED || r.status == reward_models::RUNNING)
    {
        return Ok(None);
    }
    let round = runs.first().and_then(|r| r.round).unwrap_or(0) + 1;
    Ok(Some((p, settings, round)))
}

/// Queues the next round's training run when the project is due one; returns it. `user_id`
/// is recorded as the run's creator (the annotator whose label completed the round). Asked
/// after every label: the answer is read without a lock first, and only a project that is due
/// takes its exclusive lock ([`super::ProjectLock`]) and asks again.
pub async fn maybe_start(
    db: &DatabaseConnection,
    project_id: i32,
    user_id: i32,
) -> StoreResult<Option<reward_model::Model>> {
    if due_round(db, project_id).await?.is_none() {
        return Ok(None);
    }
    let txn = super::begin_write(db).await?;
    super::lock_project(&txn, project_id, super::ProjectLock::Exclusive).await?;
    let Some((p, settings, round)) = due_round(&txn, project_id).await? else {
        return Ok(None);
    };
    let d = datasets::by_id(&txn, p.dataset_id).await?;
    let kind = if datasets::image_observations(&d) {
        ModelKind::Cnn
    } else {
        ModelKind::Mlp
    };
    let mut overrides = settings.training.clone();
    if let Some(o) = overrides.as_object_mut() {
        // Each round's ensemble starts from its own seed, reproducibly.
        o.entry("seed")
            .or_insert_with(|| serde_json::json!(p.seed as u64 ^ ((round as u64) << 32)));
        // A round's model only chooses the next queries: holding a fifth of its few labels
        // out for a validation score nobody reads would only make it choose worse.
        o.entry("val_fraction")
            .or_insert_with(|| serde_json::json!(0.0));
    }
    let cfg = TrainConfig::with_overrides(kind, &overrides)
        .map_err(|e| StoreError::Invalid(format!("active.training: {e}")))?;
    let cfg = serde_json::to_value(&cfg).map_err(|e| StoreError::Invalid(e.to_string()))?;
    let run =
        reward_models::create_for_round(&txn, p.id, d.id, kind.as_str(), &cfg, user_id, round)
            .await?;
    txn.commit().await?;
    tracing::info!(project = p.id, round, run = run.id, "active round queued");
    Ok(Some(run))
}

/// The candidate pool of a round run: random pairs that are not queries yet (in either order).
pub async fn plan(
    db: &impl ConnectionTrait,
    run: &reward_model::Model,
) -> StoreResult<Option<RoundPlan>> {
    let Some(round) = run.round else {
        return Ok(None);
    };
    let p = projects::by_id(db, run.project_id).await?;
    let Some((criterion, settings)) = of(&p) else {
        return Ok(None);
    };
    let (have, _) = ordinary_queries(db, &p).await?;
    let take = (i64::from(p.num_queries) - have).clamp(0, i64::from(settings.per_round)) as usize;
    let existing = existing_pairs(db, p.id).await?;
    let d = super::datasets::by_id(db, p.dataset_id).await?;
    let spans: Vec<EpisodeSpan> = projects::sampling_spans(db, &d).await?;
    let want = settings.pool as u64 + existing.len() as u64;
    let seed = (p.seed as u64).wrapping_mul(0x9E37_79B9_7F4A_7C15) ^ round as u64;
    let h = i64::from(p.segment_length);
    let sampler = sampler::random::RandomSampler;
    use sampler::Sampler;
    // Ask for fewer when the dataset has fewer pairs than pool + existing.
    let drawn = match sampler.sample(&spans, h, want, seed) {
        Err(sampler::SamplerError::TooFewPairs { available, .. }) => {
            sampler.sample(&spans, h, available, seed)
        }
        other => other,
    }
    .map_err(|e| StoreError::Invalid(e.to_string()))?;
    let pool: Vec<(i64, i64)> = drawn
        .into_iter()
        .filter(|&(a, b)| !existing.contains(&(a.min(b), a.max(b))))
        .take(settings.pool as usize)
        .collect();
    Ok(Some(RoundPlan {
        criterion,
        pool,
        take,
    }))
}

/// The project's segment pairs, smaller start first.
async fn existing_pairs(
    db: &impl ConnectionTrait,
    project_id: i32,
) -> StoreResult<HashSet<(i64, i64)>> {
    let rows: Vec<(i64, i64)> = query::Entity::find()
        .select_only()
        .column(query::Column::Start0)
        .column(query::Column::Start1)
        .filter(query::Column::ProjectId.eq(project_id))
        .into_tuple()
        .all(db)
        .await?;
    Ok(rows
        .into_iter()
        .map(|(a, b)| (a.min(b), a.max(b)))
        .collect())
}

/// Appends a round's chosen pairs as queries, never past `num_queries` and never a pair that
/// is already a query; returns how many were added.
pub async fn append(
    db: &DatabaseConnection,
    project_id: i32,
    pairs: &[(i64, i64)],
) -> StoreResult<usize> {
    let txn = super::begin_write(db).await?;
    let added = append_in(&txn, project_id, pairs).await?;
    txn.commit().await?;
    Ok(added)
}

/// [`append`] inside the caller's write transaction (a round's run stores its model and its
/// queries together, so no request sees the round done but its queries missing and starts
/// another).
pub async fn append_in(
    txn: &sea_orm::DatabaseTransaction,
    project_id: i32,
    pairs: &[(i64, i64)],
) -> StoreResult<usize> {
    super::lock_project(txn, project_id, super::ProjectLock::Exclusive).await?;
    let p = projects::by_id(txn, project_id).await?;
    let (have, _) = ordinary_queries(txn, &p).await?;
    let room = (i64::from(p.num_queries) - have).max(0) as usize;
    let mut existing = existing_pairs(txn, p.id).await?;
    let mut ordinal = super::queries::count(txn, p.id).await?;
    let now = now_ms();
    let mut rows = Vec::new();
    for &(a, b) in pairs {
        if rows.len() >= room || !existing.insert((a.min(b), a.max(b))) {
            continue;
        }
        rows.push(query::ActiveModel {
            project_id: Set(p.id),
            ordinal: Set(ordinal),
            start_0: Set(a),
            start_1: Set(b),
            length: Set(p.segment_length),
            created_at: Set(now),
            arity: Set(2),
            ..Default::default()
        });
        ordinal += 1;
    }
    let added = rows.len();
    if added > 0 {
        query::Entity::insert_many(rows).exec(txn).await?;
    }
    Ok(added)
}

/// Whether a round's run is queued or training for the project (its queries are on the way).
pub async fn pending(db: &impl ConnectionTrait, project_id: i32) -> StoreResult<bool> {
    Ok(reward_model::Entity::find()
        .filter(reward_model::Column::ProjectId.eq(project_id))
        .filter(reward_model::Column::Round.is_not_null())
        .filter(reward_model::Column::Status.is_in([reward_models::QUEUED, reward_models::RUNNING]))
        .one(db)
        .await?
        .is_some())
}

/// Custom sampler: the best `take` of posted candidates become queries (each segment once per
/// batch while the candidates allow), never past `num_queries`, never a pair asked already.
/// A candidate that is no valid pair of segments fails the whole post, named by its index.
pub async fn add_scored(
    db: &DatabaseConnection,
    p: &project::Model,
    req: &app::wire::ScoredCandidates,
) -> StoreResult<app::wire::CandidatesAdded> {
    let bad = |m: String| Err(StoreError::Invalid(m));
    if p.sampler != sampler::CUSTOM {
        return bad(format!(
            "project {} uses the {} sampler; candidates are for the custom sampler",
            p.id, p.sampler
        ));
    }
    if req.candidates.is_empty() || req.candidates.len() > 100_000 {
        return bad("post 1 to 100000 candidates".into());
    }
    if req.take < 1 {
        return bad("take must be at least 1".into());
    }
    let spans = projects::episode_spans(db, p.dataset_id).await?;
    let h = i64::from(p.segment_length);
    for (i, c) in req.candidates.iter().enumerate() {
        let [a, b] = c.starts;
        if a == b {
            return bad(format!("candidates[{i}] compares segment {a} with itself"));
        }
        for s in [a, b] {
            if !sampler::segment_fits(&spans, s, h) {
                return bad(format!(
                    "candidates[{i}]: no segment of {h} steps starts at step {s} within one episode"
                ));
            }
        }
        if !c.score.is_finite() {
            return bad(format!("candidates[{i}].score is not a finite number"));
        }
    }
    let existing = existing_pairs(db, p.id).await?;
    let fresh: Vec<&app::wire::ScoredPair> = req
        .candidates
        .iter()
        .filter(|c| {
            let [a, b] = c.starts;
            !existing.contains(&(a.min(b), a.max(b)))
        })
        .collect();
    let pool: Vec<(i64, i64)> = fresh.iter().map(|c| (c.starts[0], c.starts[1])).collect();
    let scores: Vec<f64> = fresh.iter().map(|c| c.score).collect();
    let (have, _) = ordinary_queries(db, p).await?;
    let room = (i64::from(p.num_queries) - have).max(0) as usize;
    let chosen =
        crate::sampler::active::pick_diverse(&pool, &scores, (req.take as usize).min(room));
    let added = append(db, p.id, &chosen).await?;
    Ok(app::wire::CandidatesAdded {
        added: chosen[..added].iter().map(|&(a, b)| [a, b]).collect(),
        remaining: (room - added) as i32,
    })
}
