//! Building and running the application: store, migrations, first-start bootstrap, router.
//! Tests call [`Application::build`] with a fresh database and port 0 to run the real thing.

use crate::config::Settings;
use crate::state::AppState;
use crate::{routes, store};
use anyhow::Context;
use axum::Router;
use leptos::config::LeptosOptions;
use std::net::SocketAddr;
use std::sync::Arc;
use tokio::net::TcpListener;

pub struct Application {
    listener: TcpListener,
    state: AppState,
    addr: SocketAddr,
}

impl Application {
    /// Connects and migrates the store, creates the first admin and the demo project when the
    /// store is new, and binds the listener (port 0 picks a free one).
    pub async fn build(settings: Settings) -> anyhow::Result<Self> {
        // Before anything else: a replica asked to train on a GPU it cannot use must not start
        // (and must not quietly train on the CPU instead).
        let training_device = if settings.training_worker {
            let device = settings
                .training_device
                .open()
                .context("UNIRLHF_TRAINING_DEVICE")?;
            tracing::info!(device = %settings.training_device, "training worker device");
            Some(device)
        } else {
            if !settings.training_device.is_cpu() {
                tracing::warn!(
                    device = %settings.training_device,
                    "UNIRLHF_TRAINING_DEVICE is ignored: this replica runs no training worker"
                );
            }
            None
        };
        let db = store::connect(&settings.database_url, settings.db_pool).await?;
        let listener = TcpListener::bind(settings.addr)
            .await
            .with_context(|| format!("cannot listen on {}", settings.addr))?;
        let addr = listener.local_addr()?;
        let startup = store::StartupLock::acquire(&settings.database_url).await?;
        store::migrate(&db).await?;
        store::bootstrap::ensure_admin(&db, &settings, addr).await?;
        if settings.demo {
            store::bootstrap::ensure_demo(&db, settings.gold_key.as_deref()).await?;
        }
        startup.release().await?;
        let handles = crate::crowd::handles::QueryHandles::from_hex(
            &store::secrets::query_handles(&db).await?,
        )
        .context("the query-handle key in server_secrets")?;
        let pool_size = settings.db_pool.unwrap_or(store::DEFAULT_PG_POOL);
        let hot = store::Hot::new(db.clone(), &settings.database_url, pool_size)?;
        let leptos = LeptosOptions::builder()
            .output_name("unirlhf")
            .site_root(settings.site_root.to_string_lossy().to_string())
            .site_pkg_dir("pkg")
            .site_addr(addr)
            .build();
        let training = Arc::new(tokio::sync::Notify::new());
        if let Some(device) = training_device {
            crate::training::spawn_worker(
                db.clone(),
                training.clone(),
                settings.training_stale,
                device,
            );
        }
        let password_checks = Arc::new(tokio::sync::Semaphore::new(settings.password_checks));
        let state = AppState {
            db,
            hot,
            blocks: crate::store::datasets::BlockCache::new(settings.block_cache_bytes),
            settings: Arc::new(settings),
            leptos,
            assign_lock: Arc::new(tokio::sync::Mutex::new(())),
            training,
            metrics: Arc::new(crate::metrics::Metrics::new()?),
            open_from: Arc::default(),
            login_throttle: Arc::default(),
            password_checks,
            models: Arc::default(),
            handles: Arc::new(handles),
        };
        Ok(Application {
            listener,
            state,
            addr,
        })
    }

    pub fn addr(&self) -> SocketAddr {
        self.addr
    }

    pub fn state(&self) -> &AppState {
        &self.state
    }

    /// Serves until SIGINT/SIGTERM; in-flight requests finish first.
    pub async fn run_until_stopped(self) -> std::io::Result<()> {
        use axum::serve::ListenerExt;
        let app: Router = routes::router(self.state);
        // Without TCP_NODELAY a response written in two segments waits for the client's
        // delayed ACK: 40 ms stalls on a keep-alive connection.
        let listener = self.listener.tap_io(|tcp| {
            if let Err(e) = tcp.set_nodelay(true) {
                tracing::warn!(error = %e, "could not set TCP_NODELAY");
            }
        });
        axum::serve(listener, app)
            .with_graceful_shutdown(shutdown_signal())
            .await
    }
}

async fn shutdown_signal() {
    let ctrl_c = async {
        let _ = tokio::signal::ctrl_c().await;
    };
    #[cfg(unix)]
    let terminate = async {
        match tokio::signal::unix::signal(tokio::signal::unix::SignalKind::terminate()) {
            Ok(mut s) => {
                s.recv().await;
            }
            Err(_) => std::future::pending::<()>().await,
        }
    };
    #[cfg(not(unix))]
    let terminate = std::future::pending::<()>();
    tokio::select! {
        _ = ctrl_c => {},
        _ = terminate => {},
    }
    tracing::info!("shutting down");
}
