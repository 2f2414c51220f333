//! `/login`: a plain HTML form posted to `/auth/login`, so signing in works without the WASM.

use leptos::prelude::*;
use leptos_meta::Title;
use leptos_router::hooks::use_query_map;

use crate::redirect::safe_next;

#[component]
pub fn LoginPage() -> impl IntoView {
    let query = use_query_map();
    let next = move || safe_next(query.read().get("next").as_deref().unwrap_or_default());
    let failed = move || query.read().get("error").is_some_and(|e| e == "1");
    let locked = move || query.read().get("error").is_some_and(|e| e == "locked");
    let busy = move || query.read().get("error").is_some_and(|e| e == "busy");
    let wait = move || {
        let secs = query.read().get("wait").and_then(|w| w.parse::<u64>().ok());
        match secs {
            Some(s) if s >= 120 => format!("{} minutes", s.div_ceil(60)),
            Some(s) => format!("{s} seconds"),
            None => "a while".to_owned(),
        }
    };
    view! {
        <Title text="Sign in · Uni-RLHF"/>
        <main class="auth-page">
            <form class="auth-card" method="post" action="/auth/login" id="login-form">
                <h1>"Uni-RLHF"</h1>
                <p class="muted">"Sign in to annotate."</p>
                <Show when=failed>
                    <p class="error" role="alert" id="login-error">
                        "Wrong name or password."
                    </p>
                </Show>
                <Show when=locked>
                    <p class="error" role="alert" id="login-locked">
                        "Too many wrong passwords for this account. Please wait "
                        {wait}
                        " and try again."
                    </p>
                </Show>
                <Show when=busy>
                    <p class="error" role="alert" id="login-busy">
                        "The server is busy. Please try again in a moment."
                    </p>
                </Show>
                <label for="login-name">"Name"</label>
                <input
                    id="login-name"
                    name="name"
                    type="text"
                    autocomplete="username"
                    autocapitalize="none"
                    spellcheck="false"
                    required
                    autofocus
                />
                <label for="login-password">"Password"</label>
                <input
                    id="login-password"
                    name="password"
                    type="password"
                    autocomplete="current-password"
                    required
                />
                <input type="hidden" name="next" value=next/>
                <button type="submit" id="login-submit" class="button button-primary">
                    "Sign in"
                </button>
            </form>
        </main>
    }
}
