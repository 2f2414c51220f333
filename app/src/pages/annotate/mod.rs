//! `/projects/:id/annotate`: the annotation page. Loads the project, then one query at a time
//! (`next` → `segments`), plays the query's segments in lockstep and posts the annotator's
//! answer with the widget of the project's feedback type.

mod attribute;
pub mod boxes;
pub mod choice;
pub mod examples;
mod keypoint;
mod task;
mod visual;

use std::sync::Arc;

use leptos::prelude::*;
use leptos_meta::Title;
use leptos_router::hooks::use_params_map;

use boxes::ImgBox;
pub use choice::{
    Answer, Choice, History, KeyAction, SHORTCUTS, add_keypoint, attribute_key_action,
    classify_swipe, key_action, keypoint_key_action, keys_belong_to, rating_key_action,
    remove_keypoint, track_choice, undo_key, visual_key_action,
};
use visual::VisualTask;

/// What undo and redo restore: the in-progress answer of a keypoint or attribute query.
#[derive(Clone, Debug, PartialEq)]
pub enum Draft {
    Keys(Vec<usize>),
    Attrs(Vec<Option<Choice>>),
    Boxes(Vec<ImgBox>),
}

use crate::components::TopBar;
use crate::player::{DecodedSegment, Plan, Playback};
use crate::wire::{FeedbackType, ProjectInfo, ProjectProgress, QueryInfo};
use attribute::AttributeTask;
use keypoint::KeypointTask;
use task::{ComparativeTask, EvaluativeTask};

/// Where the current query stands.
#[derive(Clone)]
pub enum Phase {
    Loading,
    Ready(Arc<Current>),
    /// Nothing left for this annotator.
    Done,
    /// Nothing now, but an active round is choosing more queries; the page asks again.
    Waiting,
    /// Loading failed; `query_id` is set when a specific query's data was at fault, so it can be
    /// skipped instead of blocking the annotator.
    Failed {
        message: String,
        query_id: Option<i32>,
    },
}

/// A query ready to annotate, its data decoded once.
pub struct Current {
    pub query: QueryInfo,
    pub segments: Vec<Arc<DecodedSegment>>,
    pub plan: Arc<Plan>,
}

/// Shown to an annotator the gold filter has paused.
#[cfg(feature = "hydrate")]
const PAUSED: &str = "This project is paused for you: too many of your answers to its check \
     questions differed from the experts'. Please read the instructions again and contact the \
     project's admin.";

/// How often a waiting annotator's page asks whether a round has chosen new queries.
#[cfg(feature = "hydrate")]
const ROUND_POLL: std::time::Duration = std::time::Duration::from_secs(2);

/// Why `next` came back without a query.
#[cfg(feature = "hydrate")]
#[derive(Clone, Copy, Default)]
struct Empty {
    paused: bool,
    more_coming: bool,
}

/// The query to show after the one on screen, fetched while the annotator works on that one.
#[cfg_attr(not(feature = "hydrate"), allow(dead_code))]
struct Prefetched {
    after: i32,
    /// `Date.now()` when fetched: an old one may have lost its lease.
    at_ms: f64,
    next: Result<Arc<Current>, (i32, String)>,
}

/// Older prefetched queries are fetched again (leases last 15 minutes by default).
#[cfg(feature = "hydrate")]
const PREFETCH_MAX_AGE_MS: f64 = 5.0 * 60.0 * 1000.0;

/// A label being submitted: kept until it is stored, so a retry after a network error sends the
/// same idempotency key and the server cannot store it twice.
#[derive(Clone)]
#[cfg_attr(not(feature = "hydrate"), allow(dead_code))]
struct Pending {
    query_id: i32,
    key: String,
    answer: Answer,
}

/// An admin answering queries as the expert (`?expert=gold` or `?expert=example`): answers
/// become gold answers or expert examples instead of labels, and the queue is the queries that
/// are neither yet, in order, leasing nothing.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Expert {
    Gold,
    Example,
}

impl Expert {
    pub fn parse(s: &str) -> Option<Self> {
        match s {
            "gold" => Some(Expert::Gold),
            "example" => Some(Expert::Example),
            _ => None,
        }
    }
}

/// All state of the page, `Copy` so every handler can hold it.
#[derive(Clone, Copy)]
pub struct Annotator {
    project_id: RwSignal<Option<i32>>,
    pub phase: RwSignal<Phase>,
    pub progress: RwSignal<Option<ProjectProgress>>,
    pub submitting: RwSignal<bool>,
    pub error: RwSignal<Option<String>>,
    /// The choice just made, shown briefly over the players.
    pub flash: RwSignal<Option<Choice>>,
    /// The rating just given (evaluative), shown until the next query.
    pub rated: RwSignal<Option<u32>>,
    /// Key points captured so far in the current query (keypoint), sorted.
    pub keys: RwSignal<Vec<usize>>,
    /// Attribute: the choice per attribute so far, and the attribute keys act on.
    pub attrs: RwSignal<Vec<Option<Choice>>>,
    pub attr_row: RwSignal<usize>,
    /// Undo / redo of the current query's draft.
    pub history: RwSignal<History<Draft>>,
    /// Visual: the boxes drawn so far, the selected one, and the class for new boxes.
    pub vboxes: RwSignal<Vec<ImgBox>>,
    pub selected: RwSignal<Option<usize>>,
    pub box_class: RwSignal<String>,
    /// The project's box classes (proposal classes outside them are replaced).
    pub box_classes: StoredValue<Vec<String>>,
    /// The project's feedback type and, for evaluative feedback, its number of levels.
    #[cfg_attr(not(feature = "hydrate"), allow(dead_code))]
    mode: StoredValue<(FeedbackType, usize)>,
    /// Players that have drawn their first frame of the current query.
    pub drawn: RwSignal<usize>,
    pub playback: Playback,
    pending: StoredValue<Option<Pending>>,
    prefetched: StoredValue<Option<Prefetched>>,
    /// The last label given in this page and the query it answered, for "undo last answer".
    last_label: StoredValue<Option<(i32, Arc<Current>)>>,
    pub can_withdraw: RwSignal<bool>,
    /// Bumped per load so a late answer for an older load is dropped.
    epoch: StoredValue<u64>,
    flash_seq: StoredValue<u64>,
    pub expert: StoredValue<Option<Expert>>,
    /// Expert example mode: the analysis stored with the next answer.
    pub analysis: RwSignal<String>,
}

impl Annotator {
    fn new() -> Self {
        Self {
            project_id: RwSignal::new(None),
            phase: RwSignal::new(Phase::Loading),
            progress: RwSignal::new(None),
            submitting: RwSignal::new(false),
            error: RwSignal::new(None),
            flash: RwSignal::new(None),
            rated: RwSignal::new(None),
            keys: RwSignal::new(Vec::new()),
            attrs: RwSignal::new(Vec::new()),
            attr_row: RwSignal::new(0),
            history: RwSignal::new(History::default()),
            vboxes: RwSignal::new(Vec::new()),
            selected: RwSignal::new(None),
            box_class: RwSignal::new(String::new()),
            box_classes: StoredValue::new(Vec::new()),
            mode: StoredValue::new((FeedbackType::Comparative, 0)),
            drawn: RwSignal::new(0),
            playback: Playback::new(),
            pending: StoredValue::new(None),
            prefetched: StoredValue::new(None),
            last_label: StoredValue::new(None),
            can_withdraw: RwSignal::new(false),
            epoch: StoredValue::new(0),
            flash_seq: StoredValue::new(0),
            expert: StoredValue::new(None),
            analysis: RwSignal::new(String::new()),
        }
    }

    /// The current query's id, if one is shown.
    pub fn query_id(&self) -> Option<i32> {
        self.phase.with(|p| match p {
            Phase::Ready(c) => Some(c.query.id),
            _ => None,
        })
    }

    /// Whether the query is on screen and input is accepted (tracked).
    pub fn ready(&self) -> bool {
        let shown = self.phase.with(|p| match p {
            Phase::Ready(c) => Some(c.segments.len()),
            _ => None,
        });
        shown.is_some_and(|n| self.drawn.get() >= n) && !self.submitting.get()
    }

    fn ready_untracked(&self) -> bool {
        untrack(|| self.ready())
    }

    /// Whether the last submission failed and can be sent again.
    pub fn can_retry(&self) -> bool {
        self.error.with(Option::is_some) && self.pending.with_value(Option::is_some)
    }

    pub fn act(self, action: KeyAction) {
        match action {
            KeyAction::Choose(c) => self.choose(c),
            KeyAction::Rate(r) => self.rate(r),
            KeyAction::Capture => self.capture(),
            KeyAction::RemoveHere => self.remove_key(self.playback.frame.get_untracked()),
            KeyAction::Submit => match self.mode.get_value().0 {
                FeedbackType::Attribute => self.submit_attributes(),
                FeedbackType::Visual => self.submit_boxes(),
                _ => self.submit_keypoints(),
            },
            KeyAction::DeleteBox => self.delete_selected(),
            KeyAction::ToggleProposal => {
                if let Some(i) = self.selected.get_untracked() {
                    self.toggle_proposal(i);
                }
            }
            KeyAction::SetAttribute(c) => {
                let row = self.attr_row.get_untracked();
                self.set_attribute(row, c);
                let n = self.attrs.with_untracked(Vec::len);
                self.attr_row.set((row + 1).min(n.saturating_sub(1)));
            }
            KeyAction::RowUp => self.attr_row.update(|r| *r = r.saturating_sub(1)),
            KeyAction::RowDown => {
                let n = self.attrs.with_untracked(Vec::len);
                self.attr_row
                    .update(|r| *r = (*r + 1).min(n.saturating_sub(1)));
            }
            KeyAction::Skip => self.skip(),
            KeyAction::TogglePlay => self.playback.toggle(),
            KeyAction::StepBack => self.playback.step(-1),
            KeyAction::StepForward => self.playback.step(1),
        }
    }

    /// Posts `choice` for the current (comparative) query.
    pub fn choose(self, choice: Choice) {
        self.submit(Answer::Choice(choice));
    }

    /// Posts rating `r` (a level index) for the current (evaluative) query.
    pub fn rate(self, r: u32) {
        self.submit(Answer::Rating(r));
    }

    fn draft(&self) -> Draft {
        match self.mode.get_value().0 {
            FeedbackType::Attribute => Draft::Attrs(self.attrs.get_untracked()),
            FeedbackType::Visual => Draft::Boxes(self.vboxes.get_untracked()),
            _ => Draft::Keys(self.keys.get_untracked()),
        }
    }

    fn restore(&self, d: Draft) {
        match d {
            Draft::Keys(k) => self.keys.set(k),
            Draft::Attrs(a) => self.attrs.set(a),
            Draft::Boxes(b) => {
                self.selected.set(None);
                self.vboxes.set(b);
            }
        }
    }

    /// Visual: deletes the selected box.
    pub fn delete_selected(self) {
        if let Some(i) = self.selected.get_untracked()
            && i < self.vboxes.with_untracked(Vec::len)
        {
            self.remember();
            self.vboxes.update(|b| {
                b.remove(i);
            });
            self.selected.set(None);
        }
    }

    /// Visual: posts the boxes, if any.
    pub fn submit_boxes(self) {
        let boxes = boxes::submitted(&self.vboxes.get_untracked());
        if !boxes.is_empty() {
            self.submit(Answer::Boxes(boxes));
        }
    }

    /// Visual: selects box `index`; a proposal is also deselected, or kept again if it was off.
    pub fn toggle_proposal(self, index: usize) {
        self.selected.set(Some(index));
        if self
            .vboxes
            .with_untracked(|b| b.get(index).is_some_and(|b| b.proposal))
        {
            self.remember();
            self.vboxes.update(|b| b[index].off = !b[index].off);
        }
    }

    /// Records the draft before a change (only changes that change something reach here).
    pub fn remember(&self) {
        let before = self.draft();
        self.history.update(|h| h.push(before));
    }

    /// Undoes (`true`) or redoes (`false`) the last change to the current query's draft.
    pub fn undo_redo(self, undo: bool) {
        if self.submitting.get_untracked() {
            return;
        }
        let current = self.draft();
        let mut restored = None;
        self.history.update(|h| {
            restored = if undo {
                h.undo(current)
            } else {
                h.redo(current)
            };
        });
        if let Some(d) = restored {
            self.restore(d);
        }
    }

    /// Captures the current frame as a key point (keypoint).
    pub fn capture(self) {
        if !self.ready_untracked() {
            return;
        }
        let t = self.playback.frame.get_untracked();
        if self.keys.with_untracked(|k| k.binary_search(&t).is_err()) {
            self.remember();
            self.keys.update(|k| {
                add_keypoint(k, t);
            });
        }
    }

    /// Removes the key point at step `t`, if there is one.
    pub fn remove_key(self, t: usize) {
        if self.keys.with_untracked(|k| k.binary_search(&t).is_ok()) {
            self.remember();
            self.keys.update(|k| {
                remove_keypoint(k, t);
            });
        }
    }

    /// Sets attribute `row` to `choice` (attribute), as one undo step.
    pub fn set_attribute(self, row: usize, choice: Choice) {
        self.set_attribute_step(row, choice, true);
    }

    /// Sets attribute `row` to `choice`; `new_step` false folds the change into the last undo
    /// step (the rest of a drag). Returns whether anything changed.
    pub fn set_attribute_step(self, row: usize, choice: Choice, new_step: bool) -> bool {
        if !self.ready_untracked() {
            return false;
        }
        let changes = self
            .attrs
            .with_untracked(|a| a.get(row).is_some_and(|v| *v != Some(choice)));
        if changes {
            if new_step {
                self.remember();
            }
            self.attrs.update(|a| a[row] = Some(choice));
        }
        changes
    }

    /// Posts the attribute choices once every attribute has one.
    pub fn submit_attributes(self) {
        let all: Option<Vec<Choice>> = self.attrs.get_untracked().into_iter().collect();
        if let Some(all) = all.filter(|a| !a.is_empty()) {
            self.submit(Answer::Attributes(all));
        }
    }

    /// Posts the captured key points, if any.
    pub fn submit_keypoints(self) {
        let keys = self.keys.get_untracked();
        if !keys.is_empty() {
            self.submit(Answer::Keypoints(keys));
        }
    }

    /// Posts `answer` for the current query, then moves on to the next one.
    pub fn submit(self, answer: Answer) {
        if !self.ready_untracked() {
            return;
        }
        let Some(query_id) = untrack(|| self.query_id()) else {
            return;
        };
        let pending = match self.pending.get_value() {
            Some(p) if p.query_id == query_id => Pending {
                answer: answer.clone(),
                ..p
            },
            _ => Pending {
                query_id,
                key: new_key(),
                answer: answer.clone(),
            },
        };
        self.pending.set_value(Some(pending.clone()));
        let shown = self.phase.with_untracked(|p| match p {
            Phase::Ready(c) if c.query.id == query_id => Some(c.clone()),
            _ => None,
        });
        self.submitting.set(true);
        self.error.set(None);
        match answer {
            Answer::Choice(choice) => self.show_flash(choice),
            Answer::Rating(r) => self.rated.set(Some(r)),
            Answer::Keypoints(_) | Answer::Attributes(_) | Answer::Boxes(_) => {}
        }
        #[cfg(feature = "hydrate")]
        leptos::task::spawn_local(async move {
            use crate::api::{ApiError, post_json};
            use crate::wire::{LabelInfo, LabelRequest};
            let body = LabelRequest {
                label: answer.label(),
                idempotency_key: Some(pending.key),
            };
            let url = format!("/api/v1/queries/{query_id}/labels");
            let expert = self.expert.get_value();
            let result = match (expert, self.project_id.get_untracked()) {
                (Some(mode), Some(pid)) => {
                    let analysis = self.analysis.get_untracked();
                    submit_expert(pid, query_id, mode, body.label, analysis)
                        .await
                        .map(|()| None)
                }
                _ => post_json::<_, LabelInfo>(&url, &body).await.map(Some),
            };
            if self.epoch.try_get_value().is_none() {
                return; // the page is gone
            }
            match result {
                Ok(None) => {
                    self.pending.set_value(None);
                    self.analysis.set(String::new());
                    self.load_next();
                    self.submitting.set(false);
                }
                Ok(Some(info)) => {
                    self.pending.set_value(None);
                    self.can_withdraw.set(shown.is_some());
                    self.last_label.set_value(shown.map(|c| (info.id, c)));
                    if info.created {
                        self.progress.update(|p| {
                            if let Some(p) = p {
                                p.labelled_by_me += 1;
                            }
                        });
                    }
                    // Into the loading state before input is accepted again.
                    self.load_next();
                    self.submitting.set(false);
                }
                Err(ApiError::Unauthorized) => {}
                Err(e) => {
                    if !e.maybe_applied() {
                        // Definitely rejected: nothing stored under that key.
                        self.pending.set_value(None);
                    }
                    self.error.set(Some(e.message()));
                    self.flash.set(None);
                    self.rated.set(None);
                    self.submitting.set(false);
                }
            }
        });
        #[cfg(not(feature = "hydrate"))]
        let _ = shown;
    }

    /// Takes back the last label given here and shows its query again; the query that was on
    /// screen comes right after it.
    pub fn withdraw_last(self) {
        if self.submitting.get_untracked() {
            return;
        }
        let Some((label_id, previous)) = self.last_label.get_value() else {
            return;
        };
        self.submitting.set(true);
        self.error.set(None);
        #[cfg(feature = "hydrate")]
        leptos::task::spawn_local(async move {
            let result = crate::api::delete(&format!("/api/v1/labels/{label_id}")).await;
            if self.epoch.try_get_value().is_none() {
                return;
            }
            self.submitting.set(false);
            match result {
                Ok(()) => {
                    self.last_label.set_value(None);
                    self.can_withdraw.set(false);
                    self.progress.update(|p| {
                        if let Some(p) = p {
                            p.labelled_by_me = (p.labelled_by_me - 1).max(0);
                        }
                    });
                    let on_screen = self.phase.with_untracked(|p| match p {
                        Phase::Ready(c) => Some(c.clone()),
                        _ => None,
                    });
                    self.reset_for_query();
                    self.show(Ok(previous.clone()));
                    if let Some(c) = on_screen {
                        self.prefetched.set_value(Some(Prefetched {
                            after: previous.query.id,
                            at_ms: js_sys::Date::now(),
                            next: Ok(c),
                        }));
                    }
                }
                Err(crate::api::ApiError::Unauthorized) => {}
                Err(e) => self
                    .error
                    .set(Some(format!("Could not undo: {}", e.message()))),
            }
        });
        #[cfg(not(feature = "hydrate"))]
        let _ = (label_id, previous);
    }

    /// Sends the failed submission again, with its idempotency key.
    pub fn retry(self) {
        if let Some(p) = self.pending.get_value() {
            self.submit(p.answer);
        }
    }

    /// Skips the current query (or the one whose data failed to load).
    pub fn skip(self) {
        let failed_query = self.phase.with_untracked(|p| match p {
            Phase::Failed { query_id, .. } => *query_id,
            _ => None,
        });
        let query_id = if self.ready_untracked() {
            untrack(|| self.query_id())
        } else if self.submitting.get_untracked() {
            None
        } else {
            failed_query
        };
        let Some(query_id) = query_id else { return };
        self.error.set(None);
        if self.expert.get_value().is_some() {
            // The expert queue moves past the query on screen; nothing to record.
            self.pending.set_value(None);
            self.load_next();
            return;
        }
        self.submitting.set(true);
        #[cfg(feature = "hydrate")]
        leptos::task::spawn_local(async move {
            let result = crate::api::post_empty(&format!("/api/v1/queries/{query_id}/skip")).await;
            if self.epoch.try_get_value().is_none() {
                return;
            }
            match result {
                Ok(()) => {
                    self.pending.set_value(None);
                    self.load_next();
                }
                Err(crate::api::ApiError::Unauthorized) => {}
                Err(e) => self.error.set(Some(e.message())),
            }
            self.submitting.set(false);
        });
        #[cfg(not(feature = "hydrate"))]
        let _ = query_id;
    }

    /// Shows the next query for this annotator: the prefetched one when it follows the query
    /// just finished, else fetched now.
    pub fn load_next(self) {
        let Some(project_id) = self.project_id.get_untracked() else {
            return;
        };
        let finished = untrack(|| self.query_id());
        let epoch = self.reset_for_query();
        let prefetched = self.prefetched.try_update_value(Option::take).flatten();
        #[cfg(feature = "hydrate")]
        if let Some(pre) = prefetched
            && Some(pre.after) == finished
            && js_sys::Date::now() - pre.at_ms < PREFETCH_MAX_AGE_MS
        {
            self.show(pre.next);
            return;
        }
        #[cfg(not(feature = "hydrate"))]
        let _ = (prefetched, finished);
        #[cfg(feature = "hydrate")]
        leptos::task::spawn_local(async move {
            let after = self.expert.get_value().and(finished);
            let result = fetch_next(project_id, after, self.expert.get_value()).await;
            if self.epoch.try_get_value() != Some(epoch) {
                return;
            }
            match result {
                Ok((progress, empty, next)) => {
                    self.progress.set(Some(progress));
                    match next {
                        None if empty.paused => self.phase.set(Phase::Failed {
                            message: PAUSED.into(),
                            query_id: None,
                        }),
                        None if empty.more_coming => {
                            self.phase.set(Phase::Waiting);
                            set_timeout(
                                move || {
                                    if self.epoch.try_get_value() == Some(epoch) {
                                        self.load_next();
                                    }
                                },
                                ROUND_POLL,
                            );
                        }
                        None => self.phase.set(Phase::Done),
                        Some(next) => self.show(next.map(Arc::new)),
                    }
                }
                Err(crate::api::ApiError::Unauthorized) => {}
                Err(e) => self.phase.set(Phase::Failed {
                    message: e.message(),
                    query_id: None,
                }),
            }
        });
        #[cfg(not(feature = "hydrate"))]
        let _ = (project_id, epoch);
    }

    /// Leaves the query on screen: loading state, drafts cleared; earlier loads are made stale.
    /// Returns the new load epoch.
    fn reset_for_query(self) -> u64 {
        let epoch = self.epoch.get_value() + 1;
        self.epoch.set_value(epoch);
        self.phase.set(Phase::Loading);
        self.rated.set(None);
        self.keys.set(Vec::new());
        self.history.set(History::default());
        self.vboxes.set(Vec::new());
        self.selected.set(None);
        if let (FeedbackType::Attribute, k) = self.mode.get_value() {
            self.attrs.set(vec![None; k]);
            self.attr_row.set(0);
        }
        self.drawn.set(0);
        self.playback.playing.set(false);
        epoch
    }

    /// Puts a loaded query on screen (or its error), then prefetches the one after it.
    #[cfg_attr(not(feature = "hydrate"), allow(dead_code))]
    fn show(self, next: Result<Arc<Current>, (i32, String)>) {
        let current = match next {
            Ok(c) => c,
            Err((query_id, message)) => {
                self.phase.set(Phase::Failed {
                    message,
                    query_id: Some(query_id),
                });
                return;
            }
        };
        let length = current.segments.iter().map(|s| s.length).max().unwrap_or(0);
        self.playback.load(length);
        if self.mode.get_value().0 == FeedbackType::Visual
            && let Some(seg) = current.segments.first()
        {
            let classes = self.box_classes.get_value();
            let fallback = self.box_class.get_untracked();
            self.vboxes
                .set(boxes::from_proposals(&seg.proposals, &classes, &fallback));
        }
        let query_id = current.query.id;
        self.phase.set(Phase::Ready(current));
        self.prefetch(query_id);
    }

    /// Loads the query after `after` in the background, so the next one appears at once.
    fn prefetch(self, after: i32) {
        #[cfg(feature = "hydrate")]
        if let Some(project_id) = self.project_id.get_untracked() {
            leptos::task::spawn_local(async move {
                // A failed prefetch costs nothing: the query is fetched when it is needed.
                let expert = self.expert.get_value();
                let Ok((_, _, Some(next))) = fetch_next(project_id, Some(after), expert).await
                else {
                    return;
                };
                if self.epoch.try_get_value().is_some()
                    && untrack(|| self.query_id()) == Some(after)
                {
                    self.prefetched.set_value(Some(Prefetched {
                        after,
                        at_ms: js_sys::Date::now(),
                        next: next.map(Arc::new),
                    }));
                }
            });
        }
        #[cfg(not(feature = "hydrate"))]
        let _ = after;
    }

    fn show_flash(self, choice: Choice) {
        let seq = self.flash_seq.get_value() + 1;
        self.flash_seq.set_value(seq);
        self.flash.set(Some(choice));
        #[cfg(feature = "hydrate")]
        set_timeout(
            move || {
                if self.flash_seq.try_get_value() == Some(seq) {
                    self.flash.set(None);
                }
            },
            std::time::Duration::from_millis(900),
        );
    }

    /// The window keydown handler.
    #[cfg(feature = "hydrate")]
    fn on_key(self, ev: &web_sys::KeyboardEvent) {
        use leptos::wasm_bindgen::JsCast;
        if ev.default_prevented() || ev.alt_key() {
            return;
        }
        let in_field = ev
            .target()
            .and_then(|t| t.dyn_into::<web_sys::Element>().ok())
            .is_some_and(|el| {
                let editable = el
                    .dyn_ref::<web_sys::HtmlElement>()
                    .is_some_and(|h| h.is_content_editable());
                keys_belong_to(
                    &el.tag_name(),
                    el.get_attribute("type").as_deref(),
                    editable,
                )
            });
        if in_field {
            return;
        }
        if ev.ctrl_key() || ev.meta_key() {
            let drafts = matches!(
                self.mode.get_value().0,
                FeedbackType::Keypoint | FeedbackType::Attribute | FeedbackType::Visual
            );
            match undo_key(&ev.key(), true, ev.shift_key()) {
                Some(undo) if drafts => {
                    ev.prevent_default();
                    self.undo_redo(undo);
                }
                // Instant answers have no draft: undo takes back the last answer.
                Some(true) => {
                    ev.prevent_default();
                    self.withdraw_last();
                }
                _ => {}
            }
            return;
        }
        let action = match self.mode.get_value() {
            (FeedbackType::Evaluative, levels) => rating_key_action(&ev.key(), levels),
            (FeedbackType::Keypoint, _) => keypoint_key_action(&ev.key()),
            (FeedbackType::Attribute, _) => attribute_key_action(&ev.key()),
            (FeedbackType::Visual, _) => visual_key_action(&ev.key()),
            _ => key_action(&ev.key()),
        };
        let Some(action) = action else {
            return;
        };
        // Only while a task is on screen: on the "done" page arrows and Space scroll as usual.
        let task_shown = self.phase.with_untracked(|p| {
            matches!(p, Phase::Ready(_) | Phase::Loading | Phase::Failed { .. })
        });
        if !task_shown || self.project_id.get_untracked().is_none() {
            return;
        }
        // Keys stay ours (no scrolling, no button activation) even while input is paused, but a
        // held key must not label query after query.
        ev.prevent_default();
        if ev.repeat()
            && matches!(
                action,
                KeyAction::Choose(_)
                    | KeyAction::Rate(_)
                    | KeyAction::Skip
                    | KeyAction::Submit
                    | KeyAction::Capture
            )
        {
            return;
        }
        self.act(action);
    }
}

fn new_key() -> String {
    #[cfg(feature = "hydrate")]
    return crate::api::new_idempotency_key();
    #[cfg(not(feature = "hydrate"))]
    String::new()
}

/// `Ok((progress, None))`: all done. `Some(Err((query, message)))`: that query's data is unusable.
#[cfg(feature = "hydrate")]
async fn fetch_next(
    project_id: i32,
    after: Option<i32>,
    expert: Option<Expert>,
) -> Result<
    (
        ProjectProgress,
        Empty,
        Option<Result<Current, (i32, String)>>,
    ),
    crate::api::ApiError,
> {
    use crate::api::get_json;
    use crate::wire::{NextQuery, QuerySegments};
    let route = if expert.is_some() {
        "expert-queue"
    } else {
        "next"
    };
    let url = match after {
        Some(q) => format!("/api/v1/projects/{project_id}/{route}?after={q}"),
        None => format!("/api/v1/projects/{project_id}/{route}"),
    };
    let next: NextQuery = get_json(&url).await?;
    let Some(query) = next.query else {
        let empty = Empty {
            paused: next.paused,
            more_coming: next.more_coming,
        };
        return Ok((next.progress, empty, None));
    };
    let segments: QuerySegments =
        get_json(&format!("/api/v1/queries/{}/segments", query.id)).await?;
    let query_id = query.id;
    Ok((
        next.progress,
        Empty::default(),
        Some(prepare(query, segments).map_err(|m| (query_id, m))),
    ))
}

/// Stores an expert's answer: a gold answer, or an expert example with its analysis.
#[cfg(feature = "hydrate")]
async fn submit_expert(
    project_id: i32,
    query_id: i32,
    mode: Expert,
    label: serde_json::Value,
    analysis: String,
) -> Result<(), crate::api::ApiError> {
    use crate::api::send_ok;
    use crate::wire::{ExampleItem, GoldItem, PutGold};
    match mode {
        Expert::Gold => {
            let body = PutGold {
                gold: vec![GoldItem { query_id, label }],
            };
            let url = format!("/api/v1/projects/{project_id}/gold");
            send_ok(crate::api::Method::PUT, &url, &body).await?;
        }
        Expert::Example => {
            let body = ExampleItem {
                query_id,
                label,
                analysis,
            };
            let url = format!("/api/v1/projects/{project_id}/examples");
            send_ok(crate::api::Method::POST, &url, &body).await?;
        }
    }
    Ok(())
}

/// Decodes a query's segments and picks how to draw them.
pub fn prepare(query: QueryInfo, data: crate::wire::QuerySegments) -> Result<Current, String> {
    let wanted = match query.feedback_type {
        FeedbackType::Comparative | FeedbackType::Attribute => 2,
        _ => 1,
    };
    if data.segments.len() != wanted {
        return Err(format!(
            "Query {} has {} segments; this task needs {wanted}.",
            query.id,
            data.segments.len()
        ));
    }
    let decoded = data
        .segments
        .iter()
        .map(DecodedSegment::decode)
        .collect::<Result<Vec<_>, _>>()
        .map_err(|e| format!("The data of query {} could not be read: {e}", query.id))?;
    let plan = crate::player::geometry::plan(&data.render, &decoded);
    Ok(Current {
        query,
        segments: decoded.into_iter().map(Arc::new).collect(),
        plan: Arc::new(plan),
    })
}

#[component]
pub fn AnnotatePage() -> impl IntoView {
    let params = use_params_map();
    let ann = Annotator::new();
    let expert = leptos_router::hooks::use_query_map()
        .with_untracked(|q| q.get("expert").as_deref().and_then(Expert::parse));
    ann.expert.set_value(expert);
    let project: RwSignal<Option<Result<ProjectInfo, String>>> = RwSignal::new(None);
    ann.playback.drive();

    Effect::new(move || {
        let id = params.read().get("id").and_then(|s| s.parse::<i32>().ok());
        project.set(None);
        ann.project_id.set(None);
        let Some(id) = id else {
            project.set(Some(Err("There is no such project.".into())));
            return;
        };
        #[cfg(feature = "hydrate")]
        leptos::task::spawn_local(async move {
            let result =
                crate::api::get_json::<ProjectInfo>(&format!("/api/v1/projects/{id}")).await;
            match result {
                Ok(p) => {
                    ann.playback.fps.set(f64::from(p.fps.max(1)));
                    ann.progress.set(Some(p.progress.clone()));
                    let supported = matches!(
                        p.feedback_type,
                        FeedbackType::Comparative
                            | FeedbackType::Evaluative
                            | FeedbackType::Keypoint
                            | FeedbackType::Attribute
                            | FeedbackType::Visual
                    );
                    let n = match p.feedback_type {
                        FeedbackType::Attribute => p.feedback_config.attributes.len(),
                        _ => p.feedback_config.rating_levels.len(),
                    };
                    ann.mode.set_value((p.feedback_type, n));
                    if let Some(c) = p.feedback_config.box_classes.first() {
                        ann.box_class.set(c.clone());
                    }
                    ann.box_classes
                        .set_value(p.feedback_config.box_classes.clone());
                    project.set(Some(Ok(p)));
                    if supported {
                        ann.project_id.set(Some(id));
                        ann.load_next();
                    }
                }
                Err(crate::api::ApiError::Unauthorized) => {}
                Err(e) => project.set(Some(Err(e.message()))),
            }
        });
        #[cfg(not(feature = "hydrate"))]
        let _ = id;
    });

    #[cfg(feature = "hydrate")]
    {
        let listener = window_event_listener(leptos::ev::keydown, move |ev| ann.on_key(&ev));
        on_cleanup(move || listener.remove());
    }

    let query_attr = move || ann.query_id().map(|id| id.to_string()).unwrap_or_default();
    let ready_attr = move || ann.ready().to_string();
    view! {
        <TopBar/>
        <main class="page annotate" id="annotate" data-query-id=query_attr data-ready=ready_attr>
            {move || match project.get() {
                None => view! {
                    <Title text="Annotate · Uni-RLHF"/>
                    <p class="status" id="loading">"Loading project…"</p>
                }.into_any(),
                Some(Err(message)) => view! {
                    <Title text="Annotate · Uni-RLHF"/>
                    <p class="error" role="alert" id="project-error">{message}</p>
                    <p><a href="/">"Back to the projects"</a></p>
                }.into_any(),
                Some(Ok(p)) => view! { <ProjectView project=p ann/> }.into_any(),
            }}
        </main>
    }
}

#[component]
fn ProjectView(project: ProjectInfo, ann: Annotator) -> impl IntoView {
    let total = project.progress.total_queries;
    let progress_text = move || {
        let (mine, total) = ann.progress.with(|p| {
            p.as_ref()
                .map_or((0, total), |p| (p.labelled_by_me, p.total_queries))
        });
        format!("{mine} / {total} labelled")
    };
    view! {
        <Title text=format!("{} · Uni-RLHF", project.name)/>
        <div class="annotate-head">
            <div>
                <p class="crumbs"><a href="/">"Projects"</a>" / "</p>
                <h1>{project.name.clone()}</h1>
            </div>
            <p id="progress" class="progress-line" aria-live="polite">{progress_text}</p>
        </div>
        {ann.expert.get_value().map(|mode| view! { <ExpertBanner ann mode project_id=project.id/> })}
        <Instructions project_id=project.id html=project.instructions_html.clone()/>
        <examples::ExpertExamples project_id=project.id kind=project.feedback_type
            config=project.feedback_config.clone()/>
        {match project.feedback_type {
            FeedbackType::Comparative => view! { <ComparativeTask ann/> }.into_any(),
            FeedbackType::Evaluative => {
                let levels = project.feedback_config.rating_levels.clone();
                view! { <EvaluativeTask ann levels/> }.into_any()
            }
            FeedbackType::Keypoint => view! { <KeypointTask ann/> }.into_any(),
            FeedbackType::Attribute => {
                let attributes = project.feedback_config.attributes.clone();
                view! { <AttributeTask ann attributes/> }.into_any()
            }
            FeedbackType::Visual => {
                let classes = project.feedback_config.box_classes.clone();
                view! { <VisualTask ann classes/> }.into_any()
            }

        }}
    }
}

/// What an admin in expert mode is doing, and for examples the analysis to store with the answer.
#[component]
fn ExpertBanner(ann: Annotator, mode: Expert, project_id: i32) -> impl IntoView {
    let (what, how) = match mode {
        Expert::Gold => (
            "Answering gold queries.",
            "Your answers become the expert answers annotators are checked against; they are \
             not labels. Skip moves on without recording anything.",
        ),
        Expert::Example => (
            "Adding expert examples.",
            "Write why first, then answer: the query, your answer and the analysis are shown to \
             annotators beside the instructions.",
        ),
    };
    view! {
        <section class="notice expert-banner" id="expert-banner" data-expert=format!("{mode:?}").to_lowercase()>
            <p><strong>{what}</strong>" "{how}" "
                <a href=format!("/projects/{project_id}/expert")>"Back to examples & gold"</a></p>
            {(mode == Expert::Example).then(|| view! {
                <label for="example-analysis">"Analysis (Markdown)"</label>
                <textarea id="example-analysis" rows="3" placeholder="What makes the better segment better?"
                    prop:value=move || ann.analysis.get()
                    on:input=move |ev| ann.analysis.set(event_target_value(&ev))></textarea>
            })}
        </section>
    }
}

/// The project's instructions (Markdown rendered and sanitized by the server), in a panel the
/// annotator can fold away.
/// An explicit fold or unfold is remembered per project in this browser; without one the panel
/// starts open, except on phone-sized screens where it would push the players off screen.
#[component]
fn Instructions(project_id: i32, html: String) -> impl IntoView {
    if html.trim().is_empty() {
        return ().into_any();
    }
    let open = RwSignal::new(true);
    let storage_key = format!("unirlhf.instructions-closed.{project_id}");
    #[cfg(feature = "hydrate")]
    {
        let key = storage_key.clone();
        Effect::new(move || {
            let stored = window()
                .local_storage()
                .ok()
                .flatten()
                .and_then(|s| s.get_item(&key).ok().flatten());
            let narrow = window()
                .inner_width()
                .ok()
                .and_then(|w| w.as_f64())
                .is_some_and(|w| w <= 640.0);
            let closed = match stored.as_deref() {
                Some(v) => v == "1",
                None => narrow,
            };
            if closed {
                open.set(false);
            }
        });
    }
    let on_toggle = move |ev: leptos::ev::Event| {
        let now_open = event_target::<leptos::web_sys::HtmlDetailsElement>(&ev).open();
        // The event also fires when `open` changes it; only the user's own toggles are stored.
        if now_open == open.get_untracked() {
            return;
        }
        open.set(now_open);
        #[cfg(feature = "hydrate")]
        if let Ok(Some(storage)) = window().local_storage() {
            let _ = storage.set_item(&storage_key, if now_open { "0" } else { "1" });
        }
        #[cfg(not(feature = "hydrate"))]
        let _ = &storage_key;
    };
    view! {
        <details class="instructions" id="instructions" open=move || open.get() on:toggle=on_toggle>
            <summary>"Instructions"</summary>
            <div class="markdown" inner_html=html></div>
        </details>
    }
    .into_any()
}
