//! `/login`: a plain HTML form posted to `/auth/login`, so signing in works without the WASM.

use leptos::prelude::*;
use leptos_meta::Title;
use leptos_router::hooks::use_query_map;

#[component]
pub fn LoginPage() -> impl IntoView {
    let query = use_query_map();
    let next = move || safe_next(query.read().get("next").as_deref());
    let failed = move || query.read().get("error").is_some_and(|e| e == "1");
    let locked = move || query.read().get("error").is_some_and(|e| e == "locked");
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
                        "Too many wrong passwords for this account. Please wait 15 minutes and try again."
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

/// The `next` target, if it is a path on this site; anything else (another origin,
/// `//host`, `javascript:`) becomes `/` so the form cannot be used as an open redirect.
pub fn safe_next(next: Option<&str>) -> String {
    match next {
        Some(n) if n.starts_with('/') && !n.starts_with("//") && !n.starts_with("/\\") => {
            n.to_string()
        }
        _ => "/".to_string(),
    }
}

#[cfg(test)]
mod tests {
    use super::safe_next;

    #[test]
    fn next_stays_on_site() {
        assert_eq!(
            safe_next(Some("/projects/3/annotate")),
            "/projects/3/annotate"
        );
        assert_eq!(safe_next(Some("/?a=1")), "/?a=1");
        assert_eq!(safe_next(None), "/");
        assert_eq!(safe_next(Some("https://evil.example")), "/");
        assert_eq!(safe_next(Some("//evil.example")), "/");
        assert_eq!(safe_next(Some("/\\evil.example")), "/");
        assert_eq!(safe_next(Some("javascript:alert(1)")), "/");
    }
}
