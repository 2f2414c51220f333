//! `/`: the projects the user may annotate, and for admins the datasets and export links.

use leptos::prelude::*;
use leptos_meta::Title;

use crate::components::{CurrentUser, TopBar};
use crate::wire::{DatasetInfo, ProjectInfo, RenderHint};

/// `None` while loading.
type Loaded<T> = RwSignal<Option<Result<Vec<T>, String>>>;

#[component]
pub fn HomePage() -> impl IntoView {
    let current = CurrentUser::use_context();
    let projects: Loaded<ProjectInfo> = RwSignal::new(None);
    let datasets: Loaded<DatasetInfo> = RwSignal::new(None);

    Effect::new(move || {
        #[cfg(feature = "hydrate")]
        leptos::task::spawn_local(async move {
            let result = crate::api::get_json::<Vec<ProjectInfo>>("/api/v1/projects").await;
            projects.set(Some(result.map_err(|e| e.message())));
        });
    });
    // Datasets are for admins only; wait until we know who this is.
    Effect::new(move || {
        if !current.is_admin() || datasets.with_untracked(Option::is_some) {
            return;
        }
        datasets.set(Some(Ok(Vec::new())));
        #[cfg(feature = "hydrate")]
        leptos::task::spawn_local(async move {
            let result = crate::api::get_json::<Vec<DatasetInfo>>("/api/v1/datasets").await;
            datasets.set(Some(result.map_err(|e| e.message())));
        });
    });

    let is_admin = Signal::derive(move || current.is_admin());
    view! {
        <Title text="Projects · Uni-RLHF"/>
        <TopBar/>
        <main class="page" id="home">
            <section aria-labelledby="projects-heading">
                <div class="section-head">
                    <h1 id="projects-heading">"Projects"</h1>
                    <Show when=move || is_admin.get()>
                        <a class="button button-primary" id="new-project-link" href="/projects/new">"New project"</a>
                    </Show>
                </div>
                {move || match projects.get() {
                    None => view! { <p class="status" id="projects-loading">"Loading projects…"</p> }.into_any(),
                    Some(Err(e)) => view! { <p class="error" role="alert">{e}</p> }.into_any(),
                    Some(Ok(list)) if list.is_empty() => view! {
                        <p class="status" id="no-projects">"No projects are open to you yet."</p>
                    }.into_any(),
                    Some(Ok(list)) => view! {
                        <ul class="project-list" id="project-list">
                            {list.into_iter().map(|p| view! { <ProjectCard project=p is_admin/> }).collect_view()}
                        </ul>
                    }.into_any(),
                }}
            </section>
            <Show when=move || is_admin.get()>
                <DatasetsSection datasets/>
            </Show>
            <super::tokens::TokensSection/>
        </main>
    }
}

#[component]
fn ProjectCard(project: ProjectInfo, is_admin: Signal<bool>) -> impl IntoView {
    let ProjectInfo {
        id,
        name,
        feedback_type,
        progress,
        archived,
        num_queries,
        overlap,
        ..
    } = project;
    let done = progress.labelled_by_me;
    let total = progress.total_queries;
    let complete = progress.complete_queries;
    let labels = progress.total_labels;
    view! {
        <li class="project-card" data-project-id=id>
            <div class="project-head">
                <h2 class="project-name">{name}</h2>
                <span class="badge">{feedback_type.as_str()}</span>
                {archived.then(|| view! { <span class="badge badge-muted">"archived"</span> })}
            </div>
            <p class="project-progress">
                <span class="progress-count">{format!("{done} / {total}")}</span>
                " labelled by you"
            </p>
            <progress max=total.max(1) value=done.min(total.max(1)) aria-hidden="true"></progress>
            <div class="project-actions">
                <a class="button button-primary" id=format!("annotate-{id}") href=format!("/projects/{id}/annotate")>
                    "Annotate"
                </a>
            </div>
            <Show when=move || is_admin.get()>
                <div class="admin-info">
                    <p class="muted">
                        {format!("{num_queries} queries, {overlap} label(s) wanted each; {complete} complete, {labels} labels in all.")}
                    </p>
                    <p class="exports">
                        "Export: "
                        <a download id=format!("export-jsonl-{id}") href=format!("/api/v1/projects/{id}/export?format=jsonl")>
                            "JSONL"
                        </a>
                        " · "
                        <a download id=format!("export-clean-{id}") href=format!("/api/v1/projects/{id}/export?format=clean-offline-rlhf")>
                            "Clean Offline RLHF (zip)"
                        </a>
                    </p>
                    <super::project_form::ProjectLinks id/>
                </div>
            </Show>
        </li>
    }
}

#[component]
fn DatasetsSection(datasets: Loaded<DatasetInfo>) -> impl IntoView {
    view! {
        <section aria-labelledby="datasets-heading" id="datasets">
            <h2 id="datasets-heading">"Datasets"</h2>
            {move || match datasets.get() {
                None => view! { <p class="status">"Loading datasets…"</p> }.into_any(),
                Some(Err(e)) => view! { <p class="error" role="alert">{e}</p> }.into_any(),
                Some(Ok(list)) if list.is_empty() => view! { <p class="status">"No datasets."</p> }.into_any(),
                Some(Ok(list)) => view! {
                    <div class="table-wrap">
                        <table class="datasets">
                            <thead>
                                <tr>
                                    <th scope="col">"Name"</th>
                                    <th scope="col">"Domain / env"</th>
                                    <th scope="col">"Source"</th>
                                    <th scope="col" class="num">"Steps"</th>
                                    <th scope="col" class="num">"Episodes"</th>
                                    <th scope="col">"Obs shape"</th>
                                    <th scope="col">"View"</th>
                                </tr>
                            </thead>
                            <tbody>
                                {list.into_iter().map(|d| view! {
                                    <tr data-dataset-id=d.id>
                                        <td>{d.name}</td>
                                        <td>{format!("{} / {}", d.domain, d.env)}</td>
                                        <td class="source">{d.source}</td>
                                        <td class="num">{d.num_steps}</td>
                                        <td class="num">{d.num_episodes}</td>
                                        <td>{format!("{:?}", d.obs_shape)}</td>
                                        <td>{render_kind(&d.render)}</td>
                                    </tr>
                                }).collect_view()}
                            </tbody>
                        </table>
                    </div>
                }.into_any(),
            }}
        </section>
    }
}

fn render_kind(hint: &RenderHint) -> &'static str {
    match hint {
        RenderHint::Point2d { .. } => "2-D point",
        RenderHint::TimeSeries { .. } => "time series",
        RenderHint::Frames => "frames",
        RenderHint::Skeleton { .. } => "skeleton",
        RenderHint::Grid { .. } => "grid world",
    }
}
