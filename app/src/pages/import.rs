//! `/projects/:id/import`: an admin brings labels made elsewhere into a project: the JSONL
//! export format (raw step positions) or a Clean-Offline-RLHF label set as a zip (the released
//! Uni-RLHF sets, or this server's own export; `qlearning_dataset` positions). The server
//! checks everything before it stores anything, and its message names the line, file or
//! array index at fault.

use leptos::html::Input;
use leptos::prelude::*;
use leptos_meta::Title;
use leptos_router::hooks::use_params_map;

use super::models::{Access, AccessNotice, access};
use super::project_form::ProjectLinks;
use crate::components::{CurrentUser, TopBar};

#[component]
pub fn ImportPage() -> impl IntoView {
    let current = CurrentUser::use_context();
    let params = use_params_map();
    let id = move || params.with(|p| p.get("id").and_then(|v| v.parse::<i32>().ok()));
    view! {
        <Title text="Import labels · Uni-RLHF"/>
        <TopBar/>
        <main class="page" id="import-page">
            <p class="crumbs"><a href="/">"Projects"</a>" / "</p>
            <h1>"Import labels"</h1>
            {move || match (access(current), id()) {
                (Access::Admin, Some(pid)) => view! {
                    <ProjectLinks id=pid/>
                    <ImportForm pid/>
                }
                .into_any(),
                (Access::Admin, None) => view! { <p class="error">"There is no such project."</p> }.into_any(),
                (other, _) => view! { <AccessNotice access=other/> }.into_any(),
            }}
        </main>
    }
}

/// The format to send a file as: the one chosen, or the one its name suggests.
fn format_for(choice: &str, file_name: &str) -> &'static str {
    match choice {
        "jsonl" => "jsonl",
        "clean-offline-rlhf" => "clean-offline-rlhf",
        _ if file_name.to_ascii_lowercase().ends_with(".zip") => "clean-offline-rlhf",
        _ => "jsonl",
    }
}

#[component]
fn ImportForm(pid: i32) -> impl IntoView {
    let file_input = NodeRef::<Input>::new();
    let format = RwSignal::new("auto".to_string());
    let busy = RwSignal::new(false);
    let error = RwSignal::new(None::<String>);
    let done = RwSignal::new(None::<String>);
    let submit = move |ev: leptos::ev::SubmitEvent| {
        ev.prevent_default();
        if busy.get_untracked() {
            return;
        }
        error.set(None);
        done.set(None);
        #[cfg(feature = "hydrate")]
        {
            let Some(file) = file_input
                .get_untracked()
                .and_then(|i| i.files())
                .and_then(|f| f.get(0))
            else {
                return error.set(Some("Choose a file first.".into()));
            };
            let fmt = format_for(&format.get_untracked(), &file.name());
            busy.set(true);
            leptos::task::spawn_local(async move {
                let url = format!("/api/v1/projects/{pid}/labels/import?format={fmt}");
                let kind = if fmt == "jsonl" {
                    "application/x-ndjson"
                } else {
                    "application/zip"
                };
                let r: Result<crate::wire::ImportSummary, _> =
                    crate::api::post_file(&url, kind, &file).await;
                match r {
                    Ok(s) => {
                        done.try_set(Some(format!(
                            "Imported {} labels from {} ({} already present, {} new queries).",
                            s.imported,
                            file.name(),
                            s.duplicates,
                            s.queries_created
                        )));
                    }
                    Err(e) => {
                        error.try_set(Some(format!("Nothing was imported: {}", e.message())));
                    }
                }
                busy.try_set(false);
            });
        }
        #[cfg(not(feature = "hydrate"))]
        let _ = (pid, file_input, format_for);
    };
    view! {
        <form class="model-form" id="import-form" on:submit=submit>
            <p class="muted">
                "JSONL: one label per line, as the JSONL export writes them (raw step positions). "
                "Clean-Offline-RLHF: a zip of a label set's "<code>"human_label"</code>", "
                <code>"indices_1"</code>" and "<code>"indices_2"</code>" pickles, as released "
                "with Uni-RLHF or exported here (positions in D4RL's "<code>"qlearning_dataset"</code>
                "). Where the zip holds several sets, the one for this dataset's env and segment "
                "length is taken. Nothing is stored unless every label fits."
            </p>
            <div class="form-grid">
                <div class="field">
                    <label for="import-file">"File"</label>
                    <input id="import-file" type="file" node_ref=file_input
                        accept=".jsonl,.ndjson,.txt,.zip,application/zip"/>
                </div>
                <div class="field">
                    <label for="import-format">"Format"</label>
                    <select id="import-format" prop:value=move || format.get()
                        on:change=move |ev| format.set(event_target_value(&ev))>
                        <option value="auto">"By the file name (.zip = Clean-Offline-RLHF)"</option>
                        <option value="jsonl">"JSONL"</option>
                        <option value="clean-offline-rlhf">"Clean-Offline-RLHF label set (zip)"</option>
                    </select>
                </div>
            </div>
            <button type="submit" class="button button-primary" id="import-submit"
                disabled=move || busy.get()>
                {move || if busy.get() { "Importing…" } else { "Import" }}
            </button>
            {move || done.get().map(|m| view! { <p class="status" id="import-result" role="status">{m}</p> })}
            {move || error.get().map(|m| view! { <p class="error" id="import-error" role="alert">{m}</p> })}
        </form>
    }
}

#[cfg(test)]
mod tests {
    use super::format_for;

    #[test]
    fn the_file_name_picks_the_format_unless_one_is_chosen() {
        assert_eq!(format_for("auto", "labels.ZIP"), "clean-offline-rlhf");
        assert_eq!(format_for("auto", "labels.jsonl"), "jsonl");
        assert_eq!(format_for("jsonl", "x.zip"), "jsonl");
        assert_eq!(format_for("clean-offline-rlhf", "x"), "clean-offline-rlhf");
    }
}
