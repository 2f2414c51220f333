//! `/policies`: offline RL for admins, the last step of the paper's loop (labels → reward model
//! → policy → score). A form queues a policy run on a vector dataset with its own rewards (the
//! oracle) or a trained reward model's, and a table lists the runs with their latest score
//! (refreshed while any is queued or running); `/policies/:id` ([`detail::PolicyPage`])
//! follows one run live with its score, loss and Q curves.

mod detail;

pub use detail::PolicyPage;

use leptos::prelude::*;
use leptos_meta::Title;

use super::models::{
    Access, Loaded, StatusBadge, access, compact_time, is_active, poll_while, refresh_list,
    text_field,
};
use crate::components::charts::Series;
use crate::components::{CurrentUser, TopBar};
use crate::wire::policy::{CreatePolicyRun, PolicyPoint, PolicyRunInfo};
use crate::wire::{DatasetInfo, RewardModelInfo};

/// The runs collection of the REST API.
pub const POLICIES_URL: &str = "/api/v1/policies";
const LIST_POLL_MS: u64 = 2000;

/// The algorithms a run can train: wire name, label, and what it is.
pub const ALGOS: [(&str, &str, &str); 5] = [
    (
        "iql",
        "IQL",
        "Implicit Q-learning: in-sample values, advantage-weighted cloning of the data's actions.",
    ),
    (
        "td3bc",
        "TD3+BC",
        "TD3 with a behaviour-cloning term that keeps the policy near the data.",
    ),
    (
        "cql",
        "CQL",
        "Conservative Q-learning: soft actor-critic with Q pushed down on unseen actions.",
    ),
    (
        "bc",
        "Behaviour cloning",
        "Copies the dataset's actions: the baseline the RL algorithms should beat.",
    ),
    (
        "discrete_cql",
        "Discrete CQL",
        "CQL for discrete actions (one action number per step: MiniGrid, Atari, CartPole).",
    ),
];

pub fn algo_label(algo: &str) -> &str {
    ALGOS
        .iter()
        .find(|(a, _, _)| *a == algo)
        .map(|(_, l, _)| *l)
        .unwrap_or(algo)
}

/// Datasets a policy can learn from: vector observations (rendered frames beside them are fine).
pub fn vector_datasets(list: &[DatasetInfo]) -> Vec<DatasetInfo> {
    list.iter()
        .filter(|d| d.obs_shape.len() == 1)
        .cloned()
        .collect()
}

/// Trained reward models of a dataset, newest first.
pub fn reward_models_of(list: &[RewardModelInfo], dataset_id: i32) -> Vec<RewardModelInfo> {
    let mut out: Vec<RewardModelInfo> = list
        .iter()
        .filter(|m| m.dataset_id == dataset_id && m.status == "succeeded")
        .cloned()
        .collect();
    out.sort_by_key(|m| std::cmp::Reverse(m.id));
    out
}

/// The form's fields; empty text means "the server's default".
#[derive(Clone, Debug, Default, PartialEq)]
pub struct PolicyForm {
    pub dataset_id: Option<i32>,
    pub algo: String,
    /// `None`: the dataset's own rewards.
    pub reward_model_id: Option<i32>,
    pub steps: String,
    pub env: String,
    pub seed: String,
    pub eval_episodes: String,
}

fn whole(text: &str, name: &str, min: u64, max: u64) -> Result<Option<u64>, String> {
    let text = text.trim();
    if text.is_empty() {
        return Ok(None);
    }
    match text.parse::<u64>() {
        Ok(n) if (min..=max).contains(&n) => Ok(Some(n)),
        _ => Err(format!(
            "{name} must be a whole number from {min} to {max}."
        )),
    }
}

/// The request the form makes, or what to fix.
pub fn build_request(f: &PolicyForm) -> Result<CreatePolicyRun, String> {
    let dataset_id = f.dataset_id.ok_or("Choose a dataset.")?;
    if !ALGOS.iter().any(|(a, _, _)| *a == f.algo) {
        return Err("Choose an algorithm.".into());
    }
    let steps = whole(&f.steps, "Steps", 1, 10_000_000)?.map(|n| n as usize);
    let seed = whole(&f.seed, "Seed", 0, u64::MAX)?;
    let eval_episodes =
        whole(&f.eval_episodes, "Evaluation episodes", 1, 1000)?.map(|n| n as usize);
    let env = f.env.trim();
    Ok(CreatePolicyRun {
        dataset_id,
        algo: f.algo.clone(),
        reward_model_id: f.reward_model_id,
        target: None,
        keypoint_model_id: None,
        steps,
        seed,
        env: (!env.is_empty()).then(|| env.to_string()),
        eval_every: None,
        eval_episodes,
        checkpoint_every: None,
        settings: serde_json::Value::Null,
    })
}

/// The score curve: the normalized score where the environment has references (`true`), else
/// the mean return.
pub fn score_series(points: &[PolicyPoint]) -> (Vec<Series>, bool) {
    let evals: Vec<&PolicyPoint> = points.iter().filter(|p| p.kind == "eval").collect();
    let normalized = !evals.is_empty() && evals.iter().all(|p| p.normalized.is_some());
    let pts: Vec<(f64, f64)> = evals
        .iter()
        .map(|p| {
            let y = if normalized {
                p.normalized
            } else {
                p.return_mean
            };
            (f64::from(p.step), y.unwrap_or(f64::NAN))
        })
        .collect();
    let name = if normalized {
        "Normalized score"
    } else {
        "Return"
    };
    let series = if pts.is_empty() {
        Vec::new()
    } else {
        vec![Series::new(name, pts)]
    };
    (series, normalized)
}

/// One series per loss the algorithm has (actor, critic, value), from the training points.
pub fn loss_series(points: &[PolicyPoint]) -> Vec<Series> {
    type Pick = fn(&PolicyPoint) -> Option<f64>;
    let pick: [(&str, Pick); 3] = [
        ("Actor", |p| p.actor_loss),
        ("Critic", |p| p.critic_loss),
        ("Value", |p| p.value_loss),
    ];
    pick.iter()
        .filter_map(|(name, f)| {
            let pts: Vec<(f64, f64)> = points
                .iter()
                .filter(|p| p.kind == "train")
                .filter_map(|p| f(p).map(|v| (f64::from(p.step), v)))
                .collect();
            (!pts.is_empty()).then(|| Series::new(*name, pts))
        })
        .collect()
}

/// The critics' mean Q on the data's actions, from the training points.
pub fn q_series(points: &[PolicyPoint]) -> Vec<Series> {
    let pts: Vec<(f64, f64)> = points
        .iter()
        .filter(|p| p.kind == "train")
        .filter_map(|p| p.q_mean.map(|q| (f64::from(p.step), q)))
        .collect();
    if pts.is_empty() {
        Vec::new()
    } else {
        vec![Series::new("Mean Q", pts)]
    }
}

/// The latest evaluation as table text: `87.3` (normalized) or `return 123.4`.
pub fn latest_score(points: &[PolicyPoint]) -> Option<String> {
    let p = points.iter().rev().find(|p| p.kind == "eval")?;
    match (p.normalized, p.return_mean) {
        (Some(n), _) => Some(format!("{n:.1}")),
        (None, Some(r)) => Some(format!("return {r:.1}")),
        _ => None,
    }
}

/// What an admin page shows instead of its content while the user is unknown or not an admin.
#[component]
pub fn PoliciesNotice(access: Access) -> impl IntoView {
    match access {
        Access::Denied => view! {
            <div class="notice" id="admins-only">
                <p><strong>"Admins only."</strong>" Policies are trained by administrators."</p>
                <p><a href="/">"Back to the projects"</a></p>
            </div>
        }
        .into_any(),
        _ => view! { <p class="status" id="policies-loading">"Loading…"</p> }.into_any(),
    }
}

#[component]
pub fn PoliciesPage() -> impl IntoView {
    let current = CurrentUser::use_context();
    let datasets: Loaded<DatasetInfo> = RwSignal::new(None);
    let models: Loaded<RewardModelInfo> = RwSignal::new(None);
    let runs: Loaded<PolicyRunInfo> = RwSignal::new(None);
    let busy = StoredValue::new(false);
    let started = StoredValue::new(false);

    Effect::new(move || {
        if !current.is_admin() || started.get_value() {
            return;
        }
        started.set_value(true);
        refresh_list(POLICIES_URL, runs, busy);
        #[cfg(feature = "hydrate")]
        {
            use crate::api::get_json;
            leptos::task::spawn_local(async move {
                let r = get_json::<Vec<DatasetInfo>>("/api/v1/datasets").await;
                datasets.try_set(Some(r.map_err(|e| e.message())));
            });
            leptos::task::spawn_local(async move {
                let r = get_json::<Vec<RewardModelInfo>>(super::models::RUNS_URL).await;
                models.try_set(Some(r.map_err(|e| e.message())));
            });
        }
    });
    let any_active = Signal::derive(move || {
        runs.with(|r| matches!(r, Some(Ok(list)) if list.iter().any(|p| is_active(&p.status))))
    });
    poll_while(any_active, LIST_POLL_MS, move || {
        refresh_list(POLICIES_URL, runs, busy)
    });

    view! {
        <Title text="Policies · Uni-RLHF"/>
        <TopBar/>
        <main class="page" id="policies">
            <h1>"Policies"</h1>
            <p class="muted">
                "Offline RL on a dataset's transitions, with its own rewards or a reward model's, \
                 scored in an environment: whether a label set makes a good policy."
            </p>
            {move || match access(current) {
                Access::Admin => view! {
                    <section aria-labelledby="new-policy-heading" class="model-form-section">
                        <h2 id="new-policy-heading">"Train a policy"</h2>
                        {move || match datasets.get() {
                            None => view! { <p class="status">"Loading datasets…"</p> }.into_any(),
                            Some(Err(e)) => view! { <p class="error" role="alert">{e}</p> }.into_any(),
                            Some(Ok(list)) => {
                                let usable = vector_datasets(&list);
                                if usable.is_empty() {
                                    view! {
                                        <p class="status" id="no-vector-datasets">
                                            "No dataset with vector observations: policies need one."
                                        </p>
                                    }
                                    .into_any()
                                } else {
                                    view! { <NewPolicyForm datasets=usable models runs/> }.into_any()
                                }
                            }
                        }}
                    </section>
                    <PolicyRuns runs datasets/>
                }
                .into_any(),
                other => view! { <PoliciesNotice access=other/> }.into_any(),
            }}
        </main>
    }
}

#[component]
fn NewPolicyForm(
    datasets: Vec<DatasetInfo>,
    models: Loaded<RewardModelInfo>,
    runs: Loaded<PolicyRunInfo>,
) -> impl IntoView {
    let datasets = StoredValue::new(datasets);
    let first = datasets.with_value(|d| d.first().map(|d| (d.id, d.domain.clone())));
    let dataset_id = RwSignal::new(first.as_ref().map(|f| f.0));
    // The built-in demo data is scored in the built-in environment; other datasets wait for
    // the admin to name one.
    let env_for = |domain: &str| {
        if domain == "demo" {
            "demo".to_string()
        } else {
            String::new()
        }
    };
    let algo = RwSignal::new("iql".to_string());
    let reward = RwSignal::new(None::<i32>);
    let steps = RwSignal::new("10000".to_string());
    let env = RwSignal::new(first.as_ref().map(|f| env_for(&f.1)).unwrap_or_default());
    let seed = RwSignal::new(String::new());
    let episodes = RwSignal::new(String::new());
    let submitting = RwSignal::new(false);
    let error = RwSignal::new(None::<String>);
    let created = RwSignal::new(None::<i32>);

    let choices = Memo::new(move |_| {
        let id = dataset_id.get();
        models.with(|m| match (m, id) {
            (Some(Ok(list)), Some(id)) => reward_models_of(list, id),
            _ => Vec::new(),
        })
    });
    let algo_hint = move || {
        algo.with(|a| {
            ALGOS
                .iter()
                .find(|(n, _, _)| n == a)
                .map(|(_, _, h)| *h)
                .unwrap_or_default()
        })
    };

    let submit = move || {
        if submitting.get_untracked() {
            return;
        }
        let form = PolicyForm {
            dataset_id: dataset_id.get_untracked(),
            algo: algo.get_untracked(),
            reward_model_id: reward.get_untracked(),
            steps: steps.get_untracked(),
            env: env.get_untracked(),
            seed: seed.get_untracked(),
            eval_episodes: episodes.get_untracked(),
        };
        let body = match build_request(&form) {
            Ok(b) => b,
            Err(e) => {
                error.set(Some(e));
                return;
            }
        };
        error.set(None);
        created.set(None);
        submitting.set(true);
        #[cfg(feature = "hydrate")]
        leptos::task::spawn_local(async move {
            use super::models::put_first;
            use crate::api::{ApiError, post_json};
            let result = post_json::<_, PolicyRunInfo>(POLICIES_URL, &body).await;
            if submitting.try_set(false).is_some() {
                return;
            }
            match result {
                Ok(info) => {
                    created.set(Some(info.id));
                    put_first(runs, info, |p| p.id);
                }
                Err(ApiError::Unauthorized) => {}
                Err(e) => error.set(Some(e.message())),
            }
        });
        #[cfg(not(feature = "hydrate"))]
        let _ = (body, runs);
    };

    let (steps_value, steps_input) = text_field(steps);
    let (env_value, env_input) = text_field(env);
    let (seed_value, seed_input) = text_field(seed);
    let (episodes_value, episodes_input) = text_field(episodes);

    view! {
        <form
            id="new-policy-form"
            class="model-form"
            // The page's own messages say what to fix; the browser's would only point at a field.
            novalidate=true
            on:submit=move |ev| {
                ev.prevent_default();
                submit();
            }
        >
            <div class="form-grid">
                <div class="field">
                    <label for="policy-dataset">"Dataset"</label>
                    <select
                        id="policy-dataset"
                        on:change=move |ev| {
                            let id = event_target_value(&ev).parse().ok();
                            dataset_id.set(id);
                            reward.set(None);
                            created.set(None);
                            if let Some(d) = datasets.with_value(|l| l.iter().find(|d| Some(d.id) == id).cloned()) {
                                env.set(env_for(&d.domain));
                            }
                        }
                    >
                        {datasets.with_value(|list| list.iter().map(|d| {
                            let id = d.id;
                            let label = format!("{} ({} steps)", d.name, d.num_steps);
                            view! {
                                <option value=id.to_string() prop:selected=move || dataset_id.get() == Some(id)>
                                    {label}
                                </option>
                            }
                        }).collect_view())}
                    </select>
                </div>
                <div class="field">
                    <label for="policy-reward">"Rewards"</label>
                    <select
                        id="policy-reward"
                        on:change=move |ev| reward.set(event_target_value(&ev).parse().ok())
                    >
                        <option value="" prop:selected=move || reward.get().is_none()>
                            "The dataset's own (oracle)"
                        </option>
                        {move || choices.get().into_iter().map(|m| {
                            let id = m.id;
                            let label = format!("Reward model #{id} ({})", super::models::kind_label(&m.kind));
                            view! {
                                <option value=id.to_string() prop:selected=move || reward.get() == Some(id)>
                                    {label}
                                </option>
                            }
                        }).collect_view()}
                    </select>
                    <p class="field-hint" id="policy-reward-hint">
                        {move || if choices.with(Vec::is_empty) {
                            "No trained reward model on this dataset yet."
                        } else {
                            "A learned reward relabels every step before training."
                        }}
                    </p>
                </div>
                <div class="field">
                    <label for="policy-algo">"Algorithm"</label>
                    <select id="policy-algo" on:change=move |ev| algo.set(event_target_value(&ev))>
                        {ALGOS.iter().map(|&(value, label, _)| view! {
                            <option value=value prop:selected=move || algo.with(|a| a == value)>{label}</option>
                        }).collect_view()}
                    </select>
                    <p class="field-hint" id="policy-algo-hint">{algo_hint}</p>
                </div>
                <div class="field">
                    <label for="policy-steps">"Gradient steps"</label>
                    <input id="policy-steps" type="number" min="1" step="1" inputmode="numeric"
                        prop:value=steps_value on:input=steps_input/>
                </div>
                <div class="field">
                    <label for="policy-env">"Score in"</label>
                    <input id="policy-env" type="text" placeholder="demo or a gymnasium id, e.g. Hopper-v5"
                        prop:value=env_value on:input=env_input/>
                    <p class="field-hint">"Empty: no evaluation, curves of the losses only."</p>
                </div>
                <div class="field">
                    <label for="policy-episodes">"Episodes per evaluation"</label>
                    <input id="policy-episodes" type="number" min="1" step="1" placeholder="10"
                        prop:value=episodes_value on:input=episodes_input/>
                </div>
                <div class="field">
                    <label for="policy-seed">"Seed"</label>
                    <input id="policy-seed" type="number" min="0" step="1" placeholder="0"
                        prop:value=seed_value on:input=seed_input/>
                </div>
            </div>
            {move || error.get().map(|e| view! { <p class="error" id="policy-form-error" role="alert">{e}</p> })}
            {move || created.get().map(|id| view! {
                <p class="notice" id="policy-created" role="status">
                    "Queued: "<a href=format!("/policies/{id}")>{format!("policy #{id}")}</a>
                </p>
            })}
            <button type="submit" id="policy-submit" class="button button-primary"
                disabled=move || submitting.get()>
                {move || if submitting.get() { "Queuing…" } else { "Train" }}
            </button>
        </form>
    }
}

#[component]
fn PolicyRuns(runs: Loaded<PolicyRunInfo>, datasets: Loaded<DatasetInfo>) -> impl IntoView {
    let dataset_name = move |id: i32| {
        datasets.with(|d| {
            d.as_ref()
                .and_then(|r| r.as_ref().ok())
                .and_then(|l| l.iter().find(|d| d.id == id))
                .map(|d| d.name.clone())
                .unwrap_or_else(|| format!("dataset #{id}"))
        })
    };
    view! {
        <section aria-labelledby="policy-runs-heading">
            <h2 id="policy-runs-heading">"Runs"</h2>
            {move || match runs.get() {
                None => view! { <p class="status">"Loading runs…"</p> }.into_any(),
                Some(Err(e)) => view! { <p class="error" role="alert">{e}</p> }.into_any(),
                Some(Ok(list)) if list.is_empty() => view! {
                    <p class="status" id="no-policy-runs">"No policy runs yet."</p>
                }
                .into_any(),
                Some(Ok(list)) => view! {
                    <div class="table-wrap">
                    <table class="models-table" id="policy-runs">
                        <thead><tr>
                            <th scope="col">"Run"</th>
                            <th scope="col">"Algorithm"</th>
                            <th scope="col">"Dataset"</th>
                            <th scope="col">"Rewards"</th>
                            <th scope="col">"Status"</th>
                            <th scope="col">"Steps"</th>
                            <th scope="col">"Score"</th>
                            <th scope="col">"Created"</th>
                        </tr></thead>
                        <tbody>
                            {list.into_iter().map(|p| {
                                let status = p.status.clone();
                                view! {
                                    <tr id=format!("policy-row-{}", p.id)>
                                        <td><a href=format!("/policies/{}", p.id)>{format!("#{}", p.id)}</a></td>
                                        <td>{algo_label(&p.algo).to_string()}</td>
                                        <td>{dataset_name(p.dataset_id)}</td>
                                        <td>{p.reward_model_id.map(|m| format!("model #{m}")).unwrap_or_else(|| "oracle".into())}</td>
                                        <td><StatusBadge status=Signal::derive(move || status.clone())/></td>
                                        <td>{format!("{} / {}", p.step, p.steps)}</td>
                                        <td class="policy-score">{latest_score(&p.curves).unwrap_or_else(|| "–".into())}</td>
                                        <td>{compact_time(&p.created_at)}</td>
                                    </tr>
                                }
                            }).collect_view()}
                        </tbody>
                    </table>
                    </div>
                }
                .into_any(),
            }}
        </section>
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn point(step: i32, kind: &str) -> PolicyPoint {
        PolicyPoint {
            step,
            kind: kind.into(),
            actor_loss: None,
            critic_loss: None,
            value_loss: None,
            q_mean: None,
            return_mean: None,
            return_std: None,
            normalized: None,
        }
    }

    #[test]
    fn the_form_makes_the_request_or_says_what_to_fix() {
        let mut f = PolicyForm {
            dataset_id: Some(3),
            algo: "cql".into(),
            reward_model_id: Some(7),
            steps: " 2000 ".into(),
            env: " demo ".into(),
            seed: "".into(),
            eval_episodes: "5".into(),
        };
        let r = build_request(&f).expect("request");
        assert_eq!(
            (r.dataset_id, r.algo.as_str(), r.reward_model_id),
            (3, "cql", Some(7))
        );
        assert_eq!(
            (r.steps, r.seed, r.eval_episodes),
            (Some(2000), None, Some(5))
        );
        assert_eq!(r.env.as_deref(), Some("demo"));
        f.env = "  ".into();
        assert_eq!(build_request(&f).expect("request").env, None);
        f.steps = "0".into();
        assert!(build_request(&f).unwrap_err().contains("Steps"));
        f.steps = "".into();
        f.eval_episodes = "x".into();
        assert!(
            build_request(&f)
                .unwrap_err()
                .contains("Evaluation episodes")
        );
        f.eval_episodes = "".into();
        f.algo = "ppo".into();
        assert!(build_request(&f).unwrap_err().contains("algorithm"));
        f.algo = "iql".into();
        f.dataset_id = None;
        assert!(build_request(&f).unwrap_err().contains("dataset"));
    }

    #[test]
    fn curves_come_from_the_points_of_their_kind() {
        let mut t1 = point(100, "train");
        (t1.actor_loss, t1.critic_loss, t1.q_mean) = (Some(1.0), Some(2.0), Some(5.0));
        let mut t2 = point(200, "train");
        (t2.actor_loss, t2.critic_loss, t2.q_mean) = (Some(0.5), Some(1.5), Some(6.0));
        let mut e1 = point(200, "eval");
        (e1.return_mean, e1.normalized) = (Some(-30.0), Some(40.0));
        let points = vec![t1, t2, e1.clone()];
        let (score, normalized) = score_series(&points);
        assert!(normalized);
        assert_eq!(
            score,
            vec![Series::new("Normalized score", vec![(200.0, 40.0)])]
        );
        let losses = loss_series(&points);
        let names: Vec<&str> = losses.iter().map(|s| s.name.as_str()).collect();
        assert_eq!(names, ["Actor", "Critic"]);
        assert_eq!(losses[1].points, vec![(100.0, 2.0), (200.0, 1.5)]);
        assert_eq!(
            q_series(&points)[0].points,
            vec![(100.0, 5.0), (200.0, 6.0)]
        );
        assert_eq!(latest_score(&points).as_deref(), Some("40.0"));
        // Without references the score is the return.
        e1.normalized = None;
        let (score, normalized) = score_series(&[e1.clone()]);
        assert!(!normalized);
        assert_eq!(score[0].name, "Return");
        assert_eq!(latest_score(&[e1]).as_deref(), Some("return -30.0"));
        assert!(score_series(&[]).0.is_empty() && latest_score(&[]).is_none());
    }
}
