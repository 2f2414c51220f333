//! The home page's "API tokens" section: the user's own tokens (never their secrets) with a
//! Revoke button each, and a form that creates one and shows its secret once.

use leptos::prelude::*;

use crate::wire::{ApiTokenInfo, TokenCreated};

#[component]
pub fn TokensSection() -> impl IntoView {
    let tokens: RwSignal<Option<Result<Vec<ApiTokenInfo>, String>>> = RwSignal::new(None);
    let reload = RwSignal::new(0u32);
    let created = RwSignal::new(None::<TokenCreated>);
    let error = RwSignal::new(None::<String>);
    let name = RwSignal::new(String::new());
    let days = RwSignal::new(String::new());
    Effect::new(move || {
        reload.track();
        #[cfg(feature = "hydrate")]
        leptos::task::spawn_local(async move {
            let r = crate::api::get_json::<Vec<ApiTokenInfo>>("/api/v1/tokens").await;
            tokens.try_set(Some(r.map_err(|e| e.message())));
        });
    });
    let submit = move |ev: leptos::ev::SubmitEvent| {
        ev.prevent_default();
        let label = name.get_untracked().trim().to_owned();
        let days = days.get_untracked();
        let expires_in_days = match days.trim() {
            "" => None,
            d => match d.parse::<u32>() {
                Ok(n) => Some(n),
                Err(_) => return error.set(Some("Days must be a whole number.".into())),
            },
        };
        error.set(None);
        created.set(None);
        let body = crate::wire::CreateToken {
            name: (!label.is_empty()).then_some(label),
            expires_in_days,
        };
        #[cfg(feature = "hydrate")]
        leptos::task::spawn_local(async move {
            match crate::api::post_json::<_, TokenCreated>("/api/v1/tokens", &body).await {
                Ok(t) => {
                    created.try_set(Some(t));
                    name.try_set(String::new());
                    reload.try_update(|r| *r += 1);
                }
                Err(e) => {
                    error.try_set(Some(e.message()));
                }
            }
        });
        #[cfg(not(feature = "hydrate"))]
        let _ = body;
    };
    let revoke = move |id: i32| {
        #[cfg(feature = "hydrate")]
        leptos::task::spawn_local(async move {
            match crate::api::delete(&format!("/api/v1/tokens/{id}")).await {
                Ok(()) => {
                    reload.try_update(|r| *r += 1);
                }
                Err(e) => {
                    error.try_set(Some(e.message()));
                }
            }
        });
        #[cfg(not(feature = "hydrate"))]
        let _ = id;
    };
    view! {
        <section class="panel" id="tokens" aria-labelledby="tokens-heading">
            <h2 id="tokens-heading">"API tokens"</h2>
            <p class="muted">
                "A token acts as you for scripts (" <code>"Authorization: Bearer …"</code>
                "). Changing your password revokes them all."
            </p>
            {move || error.get().map(|e| view! { <p class="error" role="alert" id="token-error">{e}</p> })}
            {move || created.get().map(|t| view! {
                <p class="status" role="status" id="token-created">
                    "New token " <strong>{t.name}</strong> " (shown only now): "
                    <code id="token-secret">{t.token}</code>
                </p>
            })}
            {move || match tokens.get() {
                None => view! { <p class="status">"Loading…"</p> }.into_any(),
                Some(Err(e)) => view! { <p class="error" role="alert">{e}</p> }.into_any(),
                Some(Ok(list)) if list.is_empty() => {
                    view! { <p class="status" id="no-tokens">"You have no API tokens."</p> }.into_any()
                }
                Some(Ok(list)) => view! {
                    <table class="table" id="token-table">
                        <thead><tr>
                            <th>"Name"</th><th>"Created"</th><th>"Expires"</th><th>"Last used"</th><th></th>
                        </tr></thead>
                        <tbody>
                            {list.into_iter().map(|t| {
                                let id = t.id;
                                view! {
                                    <tr data-token=id.to_string()>
                                        <td>{t.name}</td>
                                        <td>{t.created_at}</td>
                                        <td>{t.expires_at.unwrap_or_else(|| "never".into())}</td>
                                        <td>{t.last_used_at.unwrap_or_else(|| "never".into())}</td>
                                        <td class="row-actions">
                                            <button type="button" class="button button-quiet revoke-token"
                                                on:click=move |_| revoke(id)>"Revoke"</button>
                                        </td>
                                    </tr>
                                }
                            }).collect_view()}
                        </tbody>
                    </table>
                }
                .into_any(),
            }}
            <form class="model-form" id="token-form" on:submit=submit>
                <div class="form-grid">
                    <div class="field">
                        <label for="token-name">"Name"</label>
                        <input id="token-name" autocomplete="off" placeholder="api"
                            prop:value=move || name.get()
                            on:input=move |ev| name.set(event_target_value(&ev))/>
                    </div>
                    <div class="field">
                        <label for="token-days">"Expires after (days)"</label>
                        <input id="token-days" inputmode="numeric" placeholder="never"
                            prop:value=move || days.get()
                            on:input=move |ev| days.set(event_target_value(&ev))/>
                    </div>
                </div>
                <div class="form-actions">
                    <button type="submit" class="button button-primary" id="token-create">"Create token"</button>
                </div>
            </form>
        </section>
    }
}
