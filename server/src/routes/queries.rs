//! The annotator's queue: the next query, a query's segments, skipping.

use super::projects::{accessible, caller_for_next};
use super::{ApiPath, ApiQuery};
use crate::auth::{Admin, Caller, CurrentUser};
use crate::dataset::segment::segment_data;
use crate::error::{ApiError, ApiResult};
use crate::state::AppState;
use crate::store::entities::{project, query};
use crate::store::{datasets, examples, gold, online, projects, proposals, queries, rounds};
use app::wire::{NextQuery, QueryInfo, QuerySegments};
use axum::Json;
use axum::extract::State;
use axum::http::StatusCode;
use serde::Deserialize;

/// The number `user` sees for query `id` ([`crate::crowd::handles`]): the id itself for admins.
pub(super) fn wire_id(state: &AppState, user: &CurrentUser, id: i32) -> i32 {
    if user.is_admin() {
        id
    } else {
        state.handles.seal(user.id, id)
    }
}

/// The query id behind a number account `user_id` was given, if any (admins see real ids).
fn real_id(state: &AppState, user_id: i32, admin: bool, wire: i32) -> Option<i32> {
    if admin {
        Some(wire)
    } else {
        state.handles.open(user_id, wire)
    }
}

/// The query behind number `wire` of account `user_id`; `missing` words the "not found".
async fn query_behind(
    state: &AppState,
    user_id: i32,
    admin: bool,
    wire: i32,
    missing: impl Fn() -> ApiError,
) -> ApiResult<query::Model> {
    let id = real_id(state, user_id, admin, wire).ok_or_else(&missing)?;
    queries::find(&state.hot.reads(), id)
        .await?
        .ok_or_else(missing)
}

/// The query as `user` sees it.
pub(super) fn info_for(
    state: &AppState,
    user: &CurrentUser,
    q: &query::Model,
    p: &project::Model,
) -> QueryInfo {
    QueryInfo {
        id: wire_id(state, user, q.id),
        ..queries::info(q, p, user.is_admin())
    }
}

/// The query behind the number `wire` the caller sent, and its project, if the caller may
/// work on it. Errors name the number the caller sent, never the id behind it.
pub(super) async fn accessible_query(
    state: &AppState,
    user: &CurrentUser,
    wire: i32,
) -> ApiResult<(query::Model, project::Model)> {
    let q = query_behind(state, user.id, user.is_admin(), wire, || {
        ApiError::NotFound(format!("no query {wire}"))
    })
    .await?;
    let p = accessible(state, user, q.project_id).await?;
    Ok((q, p))
}

/// [`accessible_query`] with the project's dataset and whether the query was handed to the
/// caller, in one read (the label and segment requests of every annotation).
pub(super) async fn accessible_in_context(
    state: &AppState,
    user: &CurrentUser,
    wire: i32,
) -> ApiResult<queries::InContext> {
    let missing = || ApiError::NotFound(format!("no query {wire}"));
    let id = real_id(state, user.id, user.is_admin(), wire).ok_or_else(missing)?;
    let c = queries::in_context(&state.hot.reads(), id, user.id)
        .await?
        .ok_or_else(missing)?;
    if !user.is_admin() && (c.project.archived || !c.member) {
        return Err(ApiError::Forbidden(
            "you are not a member of this project".into(),
        ));
    }
    Ok(c)
}

/// [`accessible_in_context`] for a [`Caller`], who they are learnt from the same read when
/// their session names them (see [`Caller`]).
pub(super) async fn caller_in_context(
    state: &AppState,
    caller: &Caller,
    wire: i32,
) -> ApiResult<(CurrentUser, queries::InContext)> {
    let claim = match caller {
        Caller::Checked(user) => {
            return Ok((
                user.clone(),
                accessible_in_context(state, user, wire).await?,
            ));
        }
        Caller::Claimed(claim) => claim,
    };
    // Read as an annotator's number; admins send real ids and take the second path below.
    if let Some(id) = state.handles.open(claim.user_id, wire)
        && let Some((c, account)) =
            queries::in_context_checked(&state.hot.reads(), id, &claim.check()).await?
    {
        let user = CurrentUser::from_account(claim, account.ok_or(ApiError::Unauthorized)?)?;
        if !user.is_admin() {
            if c.project.archived || !c.member {
                return Err(ApiError::Forbidden(
                    "you are not a member of this project".into(),
                ));
            }
            return Ok((user, c));
        }
        let c = accessible_in_context(state, &user, wire).await?;
        return Ok((user, c));
    }
    // No query behind the number for that account: whether the caller is let in at all, and
    // what the number means, is for the checked path to say.
    let user = caller.verify(state).await?;
    let c = accessible_in_context(state, &user, wire).await?;
    Ok((user, c))
}

/// [`caller_in_context`] for looking at a query: an annotator sees only the queries handed
/// to them and the project's expert examples, so nobody can walk the project (and its gold)
/// before being given it.
async fn visible_query(
    state: &AppState,
    caller: &Caller,
    id: i32,
) -> ApiResult<(CurrentUser, queries::InContext)> {
    let (user, c) = caller_in_context(state, caller, id).await?;
    if user.is_admin() || c.handed || examples::is_example(&state.hot.reads(), c.query.id).await? {
        return Ok((user, c));
    }
    Err(ApiError::Forbidden(format!(
        "query {id} was not handed to you: see the queries `next` gives you"
    )))
}

#[derive(Deserialize, utoipa::IntoParams)]
#[into_params(parameter_in = Query)]
pub struct NextParams {
    /// A query the caller holds and is still working on: give the one after it (prefetch).
    after: Option<i32>,
}

/// `GET /api/v1/projects/{id}/next[?after=QUERY]`: the caller's current query (leased to them),
/// or with `after`, the one to show after that one, so a browser can load it in advance.
#[utoipa::path(
    get,
    path = "/projects/{id}/next",
    tag = "queries",
    summary = "The caller's next query",
    description = "Project members and admins. Leases the query to the caller (asking again \
        gives the same one until it is answered, skipped or the lease ends). With `after`, the \
        one to show after that query, so a client can load it in advance. `query` is null when \
        nothing is left for the caller, or while they are paused by the gold filter.",
    params(("id" = i32, Path, description = "Project id"), NextParams),
    responses(
        (status = 200, description = "The next query (or none) and the caller's progress", body = NextQuery),
        (status = 403, description = "Not a member of this project", body = app::wire::ErrorBody),
        (status = 404, description = "No such project", body = app::wire::ErrorBody),
    ),
    security(("bearer" = []), ("session" = [])),
)]
pub async fn get_next_query(
    State(state): State<AppState>,
    caller: Caller,
    ApiPath(id): ApiPath<i32>,
    ApiQuery(params): ApiQuery<NextParams>,
) -> ApiResult<Json<NextQuery>> {
    // The progress is read before the hand-out, which does not change it.
    let (user, p, gold_queries, progress) = caller_for_next(&state, &caller, id).await?;
    let lease_ms = state.settings.lease_ttl.as_millis() as i64;
    let standing = gold::standing_given(&state.hot.reads(), &p, user.id, gold_queries).await?;
    let next = if standing.paused {
        None
    } else {
        let _guard = state.lock_hot_writes().await;
        let (from, epoch) = state.open_from(p.id);
        let (next, from) = queries::lease_next(
            &state.hot,
            &p,
            user.id,
            &standing,
            lease_ms,
            params
                .after
                .and_then(|a| real_id(&state, user.id, user.is_admin(), a)),
            from,
        )
        .await?;
        state.remember_open_from(p.id, from, epoch);
        next
    };
    // A flagged annotator out of gold to answer has nothing left to do here.
    let paused = standing.paused || (standing.flagged && next.is_none());
    let more_coming = if next.is_some() || paused || p.archived {
        false
    } else if rounds::of(&p).is_some() {
        super::labels::start_round(&state, &p, user.id).await;
        rounds::pending(&state.db, p.id).await?
    } else {
        // An online run's agent may push more segments at any moment.
        online::settings(&p).is_some()
    };
    Ok(Json(NextQuery {
        query: next.map(|q| info_for(&state, &user, &q, &p)),
        progress,
        paused,
        more_coming,
    }))
}

#[derive(Deserialize, utoipa::IntoParams)]
#[into_params(parameter_in = Query)]
pub struct ExpertQueueParams {
    /// A query the caller is answering: give the one after it.
    after: Option<i32>,
}

/// `GET /api/v1/projects/{id}/expert-queue[?after=QUERY]` (admin): the next query that is not
/// gold or an expert example yet, for the admin to answer as one; nothing is leased.
#[utoipa::path(
    get,
    path = "/projects/{id}/expert-queue",
    tag = "crowd",
    summary = "The next query to answer as an expert",
    description = "Admin only. The next query that is neither gold nor an expert example; \
        nothing is leased.",
    params(("id" = i32, Path, description = "Project id"), ExpertQueueParams),
    responses(
        (status = 200, description = "The next query (or none)", body = NextQuery),
        (status = 403, description = "Not an admin, or a deactivated account", body = app::wire::ErrorBody),
        (status = 404, description = "No such project", body = app::wire::ErrorBody),
    ),
    security(("bearer" = []), ("session" = [])),
)]
pub async fn get_expert_queue(
    State(state): State<AppState>,
    Admin(user): Admin,
    ApiPath(id): ApiPath<i32>,
    ApiQuery(params): ApiQuery<ExpertQueueParams>,
) -> ApiResult<Json<NextQuery>> {
    let p = projects::by_id(&state.db, id).await?;
    let next = queries::next_unvetted(&state.db, &p, params.after).await?;
    let progress = projects::progress(&state.db, &p, user.id).await?;
    Ok(Json(NextQuery {
        query: next.map(|q| queries::info(&q, &p, true)),
        progress,
        paused: false,
        more_coming: false,
    }))
}

/// `GET /api/v1/queries/{id}`.
#[utoipa::path(
    get,
    path = "/queries/{id}",
    tag = "queries",
    summary = "A query",
    description = "Admins, and members of the query's project it was handed to (by `next`) or \
        that is an expert example. `index` (its position) only for admins.",
    params(("id" = i32, Path, description = "Query id")),
    responses(
        (status = 200, description = "The query", body = QueryInfo),
        (status = 403, description = "Not a member of the query's project, or it was not handed to the caller", body = app::wire::ErrorBody),
        (status = 404, description = "No such query", body = app::wire::ErrorBody),
    ),
    security(("bearer" = []), ("session" = [])),
)]
pub async fn get_query(
    State(state): State<AppState>,
    caller: Caller,
    ApiPath(id): ApiPath<i32>,
) -> ApiResult<Json<QueryInfo>> {
    let (user, c) = visible_query(&state, &caller, id).await?;
    Ok(Json(info_for(&state, &user, &c.query, &c.project)))
}

/// `GET /api/v1/users/{id}/queries/{number}` (admin): the query behind a number annotator `id`
/// was given (annotators see opaque numbers, [`crate::crowd::handles`]), e.g. to look into an
/// annotator's report about "query 1441606197", or for a simulated annotator's teacher.
#[utoipa::path(
    get,
    path = "/users/{id}/queries/{number}",
    tag = "queries",
    summary = "The query behind an annotator's query number",
    description = "Admin only. Annotators see each query under a number of their own; this \
        gives the query (with its real id) behind the number user `id` was shown.",
    params(("id" = i32, Path, description = "User id"),
        ("number" = i32, Path, description = "The query number that user was given")),
    responses(
        (status = 200, description = "The query", body = QueryInfo),
        (status = 403, description = "Not an admin, or a deactivated account", body = app::wire::ErrorBody),
        (status = 404, description = "No such user, or no query behind that number", body = app::wire::ErrorBody),
    ),
    security(("bearer" = []), ("session" = [])),
)]
pub async fn get_user_query(
    State(state): State<AppState>,
    _admin: Admin,
    ApiPath((user_id, number)): ApiPath<(i32, i32)>,
) -> ApiResult<Json<QueryInfo>> {
    let u = crate::store::users::by_id(&state.db, user_id)
        .await?
        .ok_or_else(|| ApiError::NotFound(format!("no user {user_id}")))?;
    let admin = app::wire::Role::parse(&u.role) == Some(app::wire::Role::Admin);
    let q = query_behind(&state, user_id, admin, number, || {
        ApiError::NotFound(format!("no query behind number {number} for {}", u.name))
    })
    .await?;
    let p = projects::by_id(&state.db, q.project_id).await?;
    Ok(Json(queries::info(&q, &p, true)))
}

/// `GET /api/v1/queries/{id}/segments`: the segments' step data (one or two), ready for the
/// players.
#[utoipa::path(
    get,
    path = "/queries/{id}/segments",
    tag = "queries",
    summary = "The step data of a query's segments",
    description = "Admins, and members of the query's project it was handed to (by `next`) or \
        that is an expert example. One segment, or two for paired feedback; ground-truth \
        rewards only for admins.",
    params(("id" = i32, Path, description = "Query id")),
    responses(
        (status = 200, description = "The segments and how to draw them", body = QuerySegments),
        (status = 403, description = "Not a member of the query's project, or it was not handed to the caller", body = app::wire::ErrorBody),
        (status = 404, description = "No such query", body = app::wire::ErrorBody),
    ),
    security(("bearer" = []), ("session" = [])),
)]
pub async fn get_query_segments(
    State(state): State<AppState>,
    caller: Caller,
    ApiPath(id): ApiPath<i32>,
) -> ApiResult<Json<QuerySegments>> {
    let (
        user,
        queries::InContext {
            query: q,
            dataset: d,
            ..
        },
    ) = visible_query(&state, &caller, id).await?;
    let reads = state.hot.reads();
    let starts = queries::starts(&q);
    let read =
        datasets::read_segments_cached(&reads, &state.blocks, &d, &starts, i64::from(q.length))
            .await?;
    let mut segments = Vec::with_capacity(2);
    for (start, steps) in starts.into_iter().zip(read) {
        let proposals = proposals::for_segment(&reads, &d, start, i64::from(q.length)).await?;
        segments.push(segment_data(
            &d,
            start,
            q.length,
            &steps,
            user.is_admin(),
            proposals,
        ));
    }
    Ok(Json(QuerySegments {
        query_id: wire_id(&state, &user, q.id),
        render: datasets::render_hint(&d),
        segments,
    }))
}

/// `POST /api/v1/queries/{id}/skip`.
#[utoipa::path(
    post,
    path = "/queries/{id}/skip",
    tag = "queries",
    summary = "Skip a query",
    description = "Members of the query's project and admins. The caller is not offered it again.",
    params(("id" = i32, Path, description = "Query id")),
    responses(
        (status = 204, description = "Skipped"),
        (status = 403, description = "Not a member of the query's project, or the query was never handed to the caller", body = app::wire::ErrorBody),
        (status = 404, description = "No such query", body = app::wire::ErrorBody),
        (status = 409, description = "The caller has labelled it", body = app::wire::ErrorBody),
    ),
    security(("bearer" = []), ("session" = [])),
)]
pub async fn skip_query(
    State(state): State<AppState>,
    user: CurrentUser,
    ApiPath(id): ApiPath<i32>,
) -> ApiResult<StatusCode> {
    let (q, p) = accessible_query(&state, &user, id).await?;
    let _guard = state.lock_hot_writes().await;
    queries::skip(&state.db, &p, &q, user.id).await?;
    // Others may have it now, wherever it lies.
    state.reset_open_from(Some(q.project_id));
    Ok(StatusCode::NO_CONTENT)
}
