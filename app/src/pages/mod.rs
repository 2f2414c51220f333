//! The routed pages.

pub mod annotate;
pub mod crowd;
pub mod expert;
pub mod home;
pub mod import;
pub mod login;
pub mod models;
pub mod people;
pub mod policies;
pub mod project_form;
pub mod tokens;

pub use annotate::AnnotatePage;
pub use crowd::CrowdPage;
pub use expert::ExpertPage;
pub use home::HomePage;
pub use import::ImportPage;
pub use login::LoginPage;
pub use models::{ModelPage, ModelsPage};
pub use people::PeoplePage;
pub use policies::{PoliciesPage, PolicyPage};
pub use project_form::{NewProjectPage, ProjectSettingsPage};

use leptos::prelude::*;
use leptos_meta::Title;

#[component]
pub fn NotFound() -> impl IntoView {
    view! {
        <Title text="Not found · Uni-RLHF"/>
        <main class="page narrow">
            <h1>"Page not found"</h1>
            <p><a href="/">"Back to the projects"</a></p>
        </main>
    }
}
