//! The unirlhf web app: leptos components and pages, rendered on the server and hydrated in the
//! browser, plus the wire types both sides share.
//!
//! Page data is not rendered on the server: SSR sends the page skeleton in its loading state, and
//! after hydration the browser fetches the REST API under `/api/v1` with the session cookie.
//! Everything that talks to the browser or the network is therefore behind the `hydrate` feature.

#[cfg(feature = "hydrate")]
pub mod api;
pub mod bodies;
pub mod components;
#[cfg(feature = "ssr")]
pub mod markdown;
pub mod pages;
pub mod player;
pub mod redirect;
pub mod wire;

use leptos::prelude::*;
use leptos_meta::{MetaTags, Title, provide_meta_context};
use leptos_router::{
    components::{Route, Router, Routes},
    path,
};

use crate::components::CurrentUser;
use crate::pages::{
    AnnotatePage, CrowdPage, ExpertPage, HomePage, ImportPage, LoginPage, ModelPage, ModelsPage,
    NewProjectPage, NotFound, PeoplePage, PoliciesPage, PolicyPage, ProjectSettingsPage,
};

/// The whole HTML document; the server renders it for every page route.
pub fn shell(options: LeptosOptions) -> impl IntoView {
    view! {
        <!DOCTYPE html>
        <html lang="en">
            <head>
                <meta charset="utf-8"/>
                <meta name="viewport" content="width=device-width, initial-scale=1"/>
                <meta name="color-scheme" content="light"/>
                <link rel="stylesheet" href="/pkg/unirlhf.css"/>
                <link rel="icon" type="image/svg+xml" href="/favicon.svg"/>
                <HydrationScripts options/>
                <MetaTags/>
            </head>
            <body>
                <App/>
            </body>
        </html>
    }
}

#[component]
pub fn App() -> impl IntoView {
    provide_meta_context();
    provide_context(CurrentUser::new());

    // Tests (and people debugging) need to know when the client took over the server's HTML;
    // effects only run in the browser, after hydration.
    Effect::new(move || {
        #[cfg(feature = "hydrate")]
        if let Some(body) = document().body() {
            let _ = body.set_attribute("data-hydrated", "true");
        }
    });

    view! {
        <Title text="Uni-RLHF annotation"/>
        <Router>
            <Routes fallback=NotFound>
                <Route path=path!("/login") view=LoginPage/>
                <Route path=path!("/") view=HomePage/>
                <Route path=path!("/projects/:id/annotate") view=AnnotatePage/>
                <Route path=path!("/projects/new") view=NewProjectPage/>
                <Route path=path!("/projects/:id/settings") view=ProjectSettingsPage/>
                <Route path=path!("/projects/:id/expert") view=ExpertPage/>
                <Route path=path!("/projects/:id/people") view=PeoplePage/>
                <Route path=path!("/projects/:id/crowd") view=CrowdPage/>
                <Route path=path!("/projects/:id/import") view=ImportPage/>
                <Route path=path!("/models") view=ModelsPage/>
                <Route path=path!("/models/:id") view=ModelPage/>
                <Route path=path!("/policies") view=PoliciesPage/>
                <Route path=path!("/policies/:id") view=PolicyPage/>
            </Routes>
        </Router>
    }
}
