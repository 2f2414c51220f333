//! A project's progress over time for its dashboard: labels given and queries completed,
//! cumulative, sampled at evenly spaced instants so the answer stays small however many labels
//! there are.

use std::collections::HashMap;

use app::wire::{Timeline, TimelinePoint};
use sea_orm::{ColumnTrait, ConnectionTrait, EntityTrait, QueryFilter, QueryOrder, QuerySelect};

use super::StoreResult;
use super::entities::{label, project};
use crate::now_ms;

/// Most points a timeline has.
pub const MAX_POINTS: usize = 200;

pub async fn timeline(db: &impl ConnectionTrait, p: &project::Model) -> StoreResult<Timeline> {
    let rows: Vec<(i32, i64)> = label::Entity::find()
        .select_only()
        .column(label::Column::QueryId)
        .column(label::Column::CreatedAt)
        .filter(label::Column::ProjectId.eq(p.id))
        .order_by_asc(label::Column::CreatedAt)
        .order_by_asc(label::Column::Id)
        .into_tuple()
        .all(db)
        .await?;
    Ok(Timeline {
        points: sample(&rows, p.overlap.max(1), now_ms()),
        total_queries: i64::from(p.num_queries),
    })
}

/// Cumulative counts from `(query, time)` rows in time order, at up to `MAX_POINTS` instants
/// from the first label to `now`; a query is complete at its `overlap`-th label.
fn sample(rows: &[(i32, i64)], overlap: i32, now: i64) -> Vec<TimelinePoint> {
    let Some(&(_, first)) = rows.first() else {
        return Vec::new();
    };
    let last = rows.last().map_or(first, |r| r.1).max(now).max(first + 1);
    let steps = (MAX_POINTS - 1) as i64;
    let mut per_query: HashMap<i32, i32> = HashMap::new();
    let (mut labels, mut complete, mut i) = (0, 0, 0);
    let mut out = Vec::with_capacity(MAX_POINTS);
    for k in 0..=steps {
        let t = first + (last - first) * k / steps;
        while let Some(&(q, at)) = rows.get(i) {
            if at > t {
                break;
            }
            labels += 1;
            let n = per_query.entry(q).or_insert(0);
            *n += 1;
            if *n == overlap {
                complete += 1;
            }
            i += 1;
        }
        // Flat stretches say nothing new; keep their ends only.
        if out
            .last()
            .is_some_and(|p: &TimelinePoint| p.labels == labels)
            && k != steps
        {
            continue;
        }
        out.push(TimelinePoint {
            t_ms: t,
            labels,
            complete,
        });
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn counts_labels_and_completed_queries() {
        // Query 1 gets two labels (complete at overlap 2), query 2 one.
        let rows = [(1, 1000), (2, 2000), (1, 3000)];
        let points = sample(&rows, 2, 5000);
        let first = points.first().expect("points");
        let last = points.last().expect("points");
        assert_eq!((first.t_ms, first.labels, first.complete), (1000, 1, 0));
        assert_eq!((last.t_ms, last.labels, last.complete), (5000, 3, 1));
        assert!(points.len() <= MAX_POINTS);
        assert!(points.windows(2).all(|w| w[0].t_ms < w[1].t_ms
            && w[0].labels <= w[1].labels
            && w[0].complete <= w[1].complete));
        // The completion shows up from the third label's instant on.
        let at_3000 = points
            .iter()
            .find(|p| p.t_ms >= 3000)
            .expect("a point after 3 s");
        assert_eq!((at_3000.labels, at_3000.complete), (3, 1));
    }

    #[test]
    fn empty_project_has_no_points() {
        assert!(sample(&[], 1, 10).is_empty());
    }
}
