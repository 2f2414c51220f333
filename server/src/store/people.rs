//! The people of a project for its admin: members with their progress (labels, skips, last
//! activity) and their standing on gold; leaving a project.

use std::collections::HashMap;

use app::wire::PersonProgress;
use sea_orm::{ColumnTrait, ConnectionTrait, EntityTrait, QueryFilter};

use super::entities::{assignment, project, project_member, user};
use super::{StoreResult, gold, labels, queries};

/// Every member of `p` (and anyone who labelled it), with progress, by name.
pub async fn progress(
    db: &impl ConnectionTrait,
    p: &project::Model,
) -> StoreResult<Vec<PersonProgress>> {
    let members: Vec<i32> = project_member::Entity::find()
        .filter(project_member::Column::ProjectId.eq(p.id))
        .all(db)
        .await?
        .into_iter()
        .map(|m| m.user_id)
        .collect();
    // One read of the labels serves the counts and the gold report.
    let rows = labels::rows(db, p.id, None).await?;
    let skips = assignment::Entity::find()
        .filter(assignment::Column::Status.eq(queries::SKIPPED))
        .filter(
            assignment::Column::QueryId.in_subquery(
                sea_orm::sea_query::Query::select()
                    .column(super::entities::query::Column::Id)
                    .from(super::entities::query::Entity)
                    .and_where(super::entities::query::Column::ProjectId.eq(p.id))
                    .to_owned(),
            ),
        )
        .all(db)
        .await?;
    // user -> (labels, last label at, skips)
    let mut per: HashMap<i32, (usize, Option<i64>, usize)> =
        members.iter().map(|&u| (u, (0, None, 0))).collect();
    for l in rows.iter().map(|r| &r.label) {
        let e = per.entry(l.user_id).or_insert((0, None, 0));
        e.0 += 1;
        e.1 = Some(e.1.map_or(l.created_at, |t: i64| t.max(l.created_at)));
    }
    for s in &skips {
        per.entry(s.user_id).or_insert((0, None, 0)).2 += 1;
    }
    let quality: HashMap<i32, app::wire::AnnotatorQuality> = gold::report_on(db, p, &rows)
        .await?
        .annotators
        .into_iter()
        .map(|a| (a.user_id, a))
        .collect();
    let users = user::Entity::find()
        .filter(user::Column::Id.is_in(per.keys().copied()))
        .all(db)
        .await?;
    let mut out: Vec<PersonProgress> = users
        .into_iter()
        .map(|u| {
            let (labels, last, skipped) = per.get(&u.id).copied().unwrap_or((0, None, 0));
            let q = quality.get(&u.id);
            PersonProgress {
                user_id: u.id,
                name: u.name,
                active: u.active,
                member: members.contains(&u.id),
                labels,
                skipped,
                last_label_at: last.map(crate::rfc3339),
                gold_accuracy: q.and_then(|q| q.accuracy),
                flagged: q.is_some_and(|q| q.flagged),
            }
        })
        .collect();
    out.sort_by(|a, b| a.name.cmp(&b.name));
    Ok(out)
}

/// Takes `user_id` off project `project_id`; their labels stay.
pub async fn remove_member(
    db: &impl ConnectionTrait,
    project_id: i32,
    user_id: i32,
) -> StoreResult<bool> {
    let r = project_member::Entity::delete_many()
        .filter(project_member::Column::ProjectId.eq(project_id))
        .filter(project_member::Column::UserId.eq(user_id))
        .exec(db)
        .await?;
    Ok(r.rows_affected > 0)
}
