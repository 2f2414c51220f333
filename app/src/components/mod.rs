//! Pieces shared by several pages: the signed-in user and the top bar.

pub mod charts;

use leptos::prelude::*;

use crate::wire::{Role, UserInfo};

/// The signed-in user, fetched once per page load from `GET /api/v1/me` by whoever needs it first.
#[derive(Clone, Copy)]
pub struct CurrentUser {
    pub user: RwSignal<Option<UserInfo>>,
    requested: StoredValue<bool>,
}

impl Default for CurrentUser {
    fn default() -> Self {
        Self::new()
    }
}

impl CurrentUser {
    pub fn new() -> Self {
        Self {
            user: RwSignal::new(None),
            requested: StoredValue::new(false),
        }
    }

    /// The one in context; `App` provides it.
    pub fn use_context() -> Self {
        use_context::<Self>().unwrap_or_default()
    }

    pub fn is_admin(&self) -> bool {
        self.user
            .with(|u| u.as_ref().is_some_and(|u| u.role == Role::Admin))
    }

    /// Starts the fetch unless it already ran. Call it from an effect (browser only).
    pub fn ensure_loaded(self) {
        if self.requested.get_value() {
            return;
        }
        self.requested.set_value(true);
        #[cfg(feature = "hydrate")]
        leptos::task::spawn_local(async move {
            match crate::api::get_json::<UserInfo>("/api/v1/me").await {
                Ok(me) => self.user.set(Some(me)),
                Err(crate::api::ApiError::Unauthorized) => {}
                // The name is decoration: pages report their own errors.
                Err(e) => leptos::logging::warn!("GET /api/v1/me: {}", e.message()),
            }
        });
    }
}

/// Site header: home link, the user's name and the logout form (a plain form, so it works before
/// the WASM has loaded).
#[component]
pub fn TopBar() -> impl IntoView {
    let current = CurrentUser::use_context();
    Effect::new(move || current.ensure_loaded());
    let name = move || {
        current
            .user
            .with(|u| u.as_ref().map(|u| u.name.clone()).unwrap_or_default())
    };
    let role = move || {
        current.user.with(|u| {
            u.as_ref()
                .map(|u| u.role.as_str().to_string())
                .unwrap_or_default()
        })
    };
    view! {
        <header class="topbar">
            <div class="topbar-start">
                <a class="brand" href="/">"Uni-RLHF"</a>
                <Show when=move || current.is_admin()>
                    <nav class="topbar-nav" aria-label="Admin">
                        <a id="nav-models" href="/models" aria-label="Reward models">
                            <span class="nav-long">"Reward models"</span>
                            <span class="nav-short" aria-hidden="true">"Models"</span>
                        </a>
                        <a id="nav-policies" href="/policies" aria-label="Policies">
                            <span class="nav-long">"Policies"</span>
                            <span class="nav-short" aria-hidden="true">"Policies"</span>
                        </a>
                    </nav>
                </Show>
            </div>
            <div class="topbar-user">
                <span id="user-name" class="user-name">{name}</span>
                <span class="role-badge" class:hidden=move || role().is_empty()>{role}</span>
                <form method="post" action="/auth/logout" class="logout-form">
                    <button type="submit" id="logout" class="button button-quiet">"Log out"</button>
                </form>
            </div>
        </header>
    }
}
