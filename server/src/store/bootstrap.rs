//! First start: the first admin, and the demo dataset + project on an empty store.

use super::{datasets, projects, users};
use crate::auth::{password, token};
use crate::config::Settings;
use crate::dataset::demo;
use anyhow::Context;
use app::wire::{CreateProject, FeedbackType, Role};
use sea_orm::DatabaseConnection;
use std::net::SocketAddr;

pub const DEMO_DATASET: &str = "demo-pointmass";
pub const DEMO_PROJECT: &str = "Demo: point-mass reaching";

/// Creates the first admin when the store has no users. The password comes from
/// `UNIRLHF_ADMIN_PASSWORD`; without it a random one is generated and printed, and only on a
/// loopback address: a server reachable from elsewhere never starts with a password nobody chose.
pub async fn ensure_admin(
    db: &DatabaseConnection,
    s: &Settings,
    addr: SocketAddr,
) -> anyhow::Result<()> {
    if users::count(db).await? > 0 {
        return Ok(());
    }
    let name = users::UserName::parse(&s.admin_name)
        .map_err(|e| anyhow::anyhow!("UNIRLHF_ADMIN_NAME: {e}"))?;
    let (pw, generated) = match &s.admin_password {
        Some(p) => {
            users::check_password(p).map_err(|e| anyhow::anyhow!("UNIRLHF_ADMIN_PASSWORD: {e}"))?;
            (p.clone(), false)
        }
        None if addr.ip().is_loopback() => (token::generate_password(), true),
        None => anyhow::bail!(
            "the store has no users and {addr} is not a loopback address: set UNIRLHF_ADMIN_PASSWORD \
             or create an admin first with `unirlhf user add --admin NAME`"
        ),
    };
    let hash = tokio::task::spawn_blocking(move || password::hash(&pw).map(|h| (h, pw))).await??;
    users::create(db, &name, Some(hash.0), Role::Admin).await?;
    if generated {
        // Printed, not logged: it is the only way the person who started the server learns it.
        eprintln!(
            "\n  Created admin `{}` with password: {}\n  (set UNIRLHF_ADMIN_PASSWORD to choose it)\n",
            name.as_str(),
            hash.1
        );
    } else {
        tracing::info!(admin = name.as_str(), "created the first admin");
    }
    Ok(())
}

/// Creates the demo dataset and project when the store has no dataset at all.
pub async fn ensure_demo(db: &DatabaseConnection, gold_key: Option<&str>) -> anyhow::Result<()> {
    if !datasets::list(db).await?.is_empty() {
        return Ok(());
    }
    let raw = tokio::task::spawn_blocking(|| demo::generate(demo::EPISODES, demo::EPISODE_LEN, 0))
        .await?;
    let name = datasets::DatasetName::parse(DEMO_DATASET).map_err(anyhow::Error::msg)?;
    let ds = datasets::insert(
        db,
        datasets::NewDataset {
            name: &name,
            domain: demo::DOMAIN,
            env: demo::ENV,
            source: "built-in demo environment",
            render: demo::render_hint(),
        },
        &raw,
    )
    .await
    .context("creating the demo dataset")?;
    let project = projects::ValidProject::parse(CreateProject {
        name: DEMO_PROJECT.into(),
        dataset_id: ds.id,
        feedback_type: FeedbackType::Comparative,
        feedback_config: Default::default(),
        sampler: "random".into(),
        segment_length: 50,
        num_queries: 100,
        fps: 20,
        overlap: 1,
        seed: Some(0),
        instructions: demo::INSTRUCTIONS.into(),
        quality: Default::default(),
        due: None,
        active: None,
    })
    .map_err(anyhow::Error::msg)?;
    projects::create(db, project, gold_key)
        .await
        .context("creating the demo project")?;
    tracing::info!("created the demo dataset and project");
    Ok(())
}
