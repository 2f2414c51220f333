//! The `unirlhf` command line: `serve`, `user add|passwd|unlock`, `dataset import`,
//! `labels import|export|generate`, `openapi`, and the reward-model commands.

use crate::auth::{password, token};
use crate::config::Settings;
use crate::dataset::import::{ImportRequest, import_file};
use crate::dataset::source::ImageLayout;
use crate::export::clean_offline::read;
use crate::imports::ImportFormat;
use crate::startup::Application;
use crate::store::{self, projects, users};
use anyhow::Context;
use app::wire::Role;
use clap::{Args, Parser, Subcommand};
use std::net::SocketAddr;
use std::path::PathBuf;
use std::process::ExitCode;

#[derive(Parser)]
#[command(
    name = "unirlhf",
    version,
    about = "Universal RLHF: annotation platform, label sets and reward learning"
)]
struct Cli {
    /// Store to use: sqlite://FILE?mode=rwc (default: unirlhf.db here) or postgres://...
    #[arg(long, env = "DATABASE_URL", global = true, default_value = crate::config::DEFAULT_DATABASE_URL)]
    database_url: String,
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Serve the app and the REST API.
    Serve {
        /// Address to listen on; port 0 picks a free port (printed).
        #[arg(long, default_value = "127.0.0.1:3000")]
        addr: SocketAddr,
    },
    /// Manage users.
    #[command(subcommand)]
    User(UserCmd),
    /// Manage datasets.
    #[command(subcommand)]
    Dataset(DatasetCmd),
    /// Import or export labels.
    #[command(subcommand)]
    Labels(LabelsCmd),
    /// Train a reward model from a dataset and JSONL labels (no server needed).
    Train(crate::cli_reward::TrainArgs),
    /// Write a dataset with its rewards replaced by a trained model's.
    Relabel(crate::cli_reward::RelabelArgs),
    /// Offline RL: train a policy on a dataset's transitions, score it in an environment.
    #[command(subcommand)]
    Policy(crate::cli_policy::PolicyCmd),
    /// The paper's result table for a dataset: reward models from each label set, relabeled
    /// data, offline RL per seed, scored in an environment beside the oracle reward.
    Benchmark(crate::cli_benchmark::BenchmarkArgs),
    /// Time training and relabeling on the paper-sized workload.
    Bench(crate::cli_reward::BenchArgs),
    /// Log in N script-teacher annotators who label a comparative project by the true return
    /// (with a share of flipped answers); prints a JSON report.
    SimulateAnnotators(crate::simulate::SimulateArgs),
    /// Print the OpenAPI document of the REST API (as served at /api/openapi.json).
    Openapi,
    /// N simulated annotators against a server for a bounded time: latency per route,
    /// throughput, and a check that every acknowledged label is stored exactly once.
    Loadtest(crate::loadtest::LoadArgs),
    /// Internal: read a dataset file and write it to stdout for the server, which reads HDF5
    /// uploads in a child process (`dataset::isolated`).
    #[command(hide = true)]
    ReadDataset {
        file: PathBuf,
        #[arg(long, default_value_t = crate::dataset::source::cap::DEFAULT_MAX_ARRAY_BYTES)]
        max_array_bytes: u64,
        #[arg(long, value_enum, default_value_t = ImageLayout::Auto)]
        image_layout: ImageLayout,
        #[arg(long)]
        frames: Option<PathBuf>,
    },
}

#[derive(Subcommand)]
enum UserCmd {
    /// Create a user (an annotator unless --admin).
    Add {
        name: String,
        #[arg(long)]
        admin: bool,
        /// The password; else UNIRLHF_PASSWORD; else a random one is printed.
        #[arg(long, env = "UNIRLHF_PASSWORD", hide_env_values = true)]
        password: Option<String>,
        /// Projects (id or name) the user joins.
        #[arg(long = "project")]
        projects: Vec<String>,
    },
    /// Set a user's password; revokes their sessions and API tokens.
    Passwd {
        name: String,
        /// The new password; else UNIRLHF_PASSWORD; else one line read from stdin.
        #[arg(long, env = "UNIRLHF_PASSWORD", hide_env_values = true)]
        password: Option<String>,
    },
    /// Clear a user's failed logins, so they may log in again at once.
    Unlock { name: String },
}

#[derive(Subcommand)]
enum DatasetCmd {
    /// Import a D4RL-layout HDF5 or NPZ file, or a Minari dataset's `main_data.hdf5`.
    Import {
        file: PathBuf,
        #[arg(long)]
        name: String,
        #[arg(long)]
        domain: Option<String>,
        #[arg(long)]
        env: Option<String>,
        /// How uint8 image observations with a channel axis are laid out.
        #[arg(long, value_enum, default_value_t = ImageLayout::Auto)]
        image_layout: ImageLayout,
        /// Rendered frames for annotators beside vector observations: an NPZ or HDF5 file
        /// whose `frames` array is uint8 [N, H, W, C], one per step.
        #[arg(long)]
        frames: Option<PathBuf>,
    },
}

#[derive(Subcommand)]
enum LabelsCmd {
    /// Import labels into a project: JSONL (the export format) or a Clean-Offline-RLHF label
    /// set (the released Uni-RLHF sets, or our own export).
    Import(LabelsImport),
    /// Make a scripted teacher's labels for a dataset (the paper's ST labels) as JSONL.
    Generate(crate::teacher::generate::GenerateArgs),
    /// Export a project's labels as JSONL or the Clean-Offline-RLHF zip.
    Export {
        #[arg(long)]
        project: String,
        #[arg(long, default_value = "jsonl")]
        format: String,
        #[arg(long)]
        out: PathBuf,
    },
}

#[derive(Args)]
struct LabelsImport {
    /// A JSONL file; for `clean-offline-rlhf`, a folder or zip holding the label set.
    file: PathBuf,
    /// What the file holds.
    #[arg(long, value_enum, default_value_t = ImportFormat::Jsonl)]
    format: ImportFormat,
    /// Project id or name.
    #[arg(long)]
    project: String,
    /// Annotator for lines without one.
    #[arg(long, default_value = "imported")]
    annotator: String,
}

pub fn main() -> ExitCode {
    let cli = Cli::parse();
    if let Command::ReadDataset {
        file,
        max_array_bytes,
        image_layout,
        frames,
    } = &cli.command
    {
        let opts = crate::dataset::source::ReadOptions {
            max_array_bytes: *max_array_bytes,
            image_layout: *image_layout,
        };
        // Before logging starts: stdout is the pipe to the server.
        return ExitCode::from(
            crate::dataset::isolated::serve_child(file, &opts, frames.as_deref()) as u8,
        );
    }
    crate::telemetry::init();
    let runtime = match tokio::runtime::Builder::new_multi_thread()
        .enable_all()
        .build()
    {
        Ok(r) => r,
        Err(e) => {
            eprintln!("error: cannot start the runtime: {e}");
            return ExitCode::FAILURE;
        }
    };
    match runtime.block_on(run(cli)) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e:#}");
            ExitCode::FAILURE
        }
    }
}

async fn run(cli: Cli) -> anyhow::Result<()> {
    match cli.command {
        Command::Train(args) => crate::cli_reward::train(&cli.database_url, args).await,
        Command::Relabel(args) => crate::cli_reward::relabel(&cli.database_url, args).await,
        Command::Policy(cmd) => crate::cli_policy::run(&cli.database_url, cmd).await,
        Command::Bench(args) => crate::cli_reward::bench(args).await,
        Command::Benchmark(args) => crate::cli_benchmark::run(&cli.database_url, args).await,
        Command::Labels(LabelsCmd::Generate(args)) => {
            crate::teacher::generate::run(&cli.database_url, args).await
        }
        Command::Openapi => {
            println!("{}", crate::routes::api_document_json());
            Ok(())
        }
        Command::Loadtest(args) => {
            let report = crate::loadtest::run(args).await?;
            println!("{}", serde_json::to_string(&report)?);
            if report.missing > 0 || report.duplicates > 0 {
                anyhow::bail!("acknowledged labels are missing or stored twice");
            }
            Ok(())
        }
        Command::SimulateAnnotators(args) => {
            let report = crate::simulate::run(args).await?;
            println!("{}", serde_json::to_string(&report)?);
            Ok(())
        }
        Command::Serve { addr } => {
            let mut settings = Settings::from_env()?;
            settings.database_url = cli.database_url;
            settings.addr = addr;
            let app = Application::build(settings).await?;
            // Tests and scripts read this line to find the port.
            println!("unirlhf listening on http://{}", app.addr());
            app.run_until_stopped().await?;
            Ok(())
        }
        other => {
            let db = store::connect(&cli.database_url, None)
                .await
                .with_context(|| format!("cannot open the store {}", cli.database_url))?;
            store::migrate(&db).await?;
            match other {
                Command::User(UserCmd::Add {
                    name,
                    admin,
                    password: pw,
                    projects: ps,
                }) => add_user(&db, &name, admin, pw, &ps).await,
                Command::User(UserCmd::Passwd { name, password: pw }) => {
                    set_password(&db, &name, pw).await
                }
                Command::User(UserCmd::Unlock { name }) => unlock_user(&db, &name).await,
                Command::Dataset(DatasetCmd::Import {
                    file,
                    name,
                    domain,
                    env,
                    image_layout,
                    frames,
                }) => {
                    let source = file
                        .file_name()
                        .map(|f| f.to_string_lossy().to_string())
                        .unwrap_or_default();
                    let started = std::time::Instant::now();
                    let d = import_file(
                        &db,
                        ImportRequest {
                            path: file.clone(),
                            name,
                            domain,
                            env,
                            source,
                            render: None,
                            // A crash reading the file ends this command alone.
                            reader: None,
                            limits: Default::default(),
                            image_layout,
                            frames,
                        },
                    )
                    .await
                    .map_err(|e| anyhow::anyhow!("{}: {e}", file.display()))?;
                    println!(
                        "imported dataset {} `{}`: {} steps, {} episodes in {:.2}s",
                        d.id,
                        d.name,
                        d.num_steps,
                        d.num_episodes,
                        started.elapsed().as_secs_f64()
                    );
                    Ok(())
                }
                Command::Labels(LabelsCmd::Import(args)) => {
                    let p = find_project(&db, &args.project).await?;
                    let path = args.file.display();
                    let items = match args.format {
                        ImportFormat::Jsonl => {
                            let text = std::fs::read_to_string(&args.file)
                                .with_context(|| format!("cannot read {path}"))?;
                            crate::imports::validate_jsonl(&db, &p, &text).await
                        }
                        ImportFormat::CleanOfflineRlhf => {
                            let entries = if args.file.is_dir() {
                                read::entries_from_dir(&args.file)
                            } else {
                                let bytes = std::fs::read(&args.file)
                                    .with_context(|| format!("cannot read {path}"))?;
                                read::entries_from_zip(&bytes)
                            }
                            .map_err(|e| anyhow::anyhow!("{path}: {e}"))?;
                            crate::imports::validate_clean_offline(&db, &p, entries).await
                        }
                    }
                    .map_err(|e| anyhow::anyhow!("{path}: {e}"))?;
                    let s = store::labels::import(&db, &p, items, &args.annotator).await?;
                    println!(
                        "imported {} labels into project {} ({} duplicates skipped, {} new queries)",
                        s.imported, p.id, s.duplicates, s.queries_created
                    );
                    Ok(())
                }
                Command::Labels(LabelsCmd::Export {
                    project,
                    format,
                    out,
                }) => {
                    let p = find_project(&db, &project).await?;
                    let rows = store::gold::usable_rows(&db, &p).await?;
                    let (bytes, written) = match format.as_str() {
                        "jsonl" => (crate::export::jsonl::write(&rows).into_bytes(), rows.len()),
                        "clean-offline-rlhf" => {
                            let d = store::datasets::by_id(&db, p.dataset_id).await?;
                            let index = store::datasets::qindex(&db, &d).await?;
                            let e = crate::export::clean_offline::write_zip(
                                &rows,
                                &d.domain,
                                &d.env,
                                p.segment_length,
                                p.id,
                                &index,
                            )?;
                            if e.left_out > 0 {
                                eprintln!(
                                    "left out {} labels: a segment holds a step that D4RL's \
                                     qlearning_dataset drops (a timeout or the last step), so \
                                     it has no position in that format (JSONL keeps them)",
                                    e.left_out
                                );
                            }
                            (e.zip, e.written)
                        }
                        other => {
                            anyhow::bail!("unknown format `{other}` (jsonl or clean-offline-rlhf)")
                        }
                    };
                    std::fs::write(&out, bytes)
                        .with_context(|| format!("cannot write {}", out.display()))?;
                    println!("wrote {written} labels to {}", out.display());
                    Ok(())
                }
                Command::Serve { .. }
                | Command::Train(_)
                | Command::Relabel(_)
                | Command::Policy(_)
                | Command::Bench(_)
                | Command::Benchmark(_)
                | Command::Openapi
                | Command::Loadtest(_)
                | Command::ReadDataset { .. }
                | Command::SimulateAnnotators(_)
                | Command::Labels(LabelsCmd::Generate(_)) => {
                    unreachable!("handled above")
                }
            }
        }
    }
}

async fn find_project(
    db: &sea_orm::DatabaseConnection,
    key: &str,
) -> anyhow::Result<store::entities::project::Model> {
    if let Ok(id) = key.parse::<i32>()
        && let Ok(p) = projects::by_id(db, id).await
    {
        return Ok(p);
    }
    projects::by_name(db, key)
        .await?
        .ok_or_else(|| anyhow::anyhow!("no project `{key}`"))
}

async fn find_user(
    db: &sea_orm::DatabaseConnection,
    name: &str,
) -> anyhow::Result<store::entities::user::Model> {
    let parsed = users::UserName::parse(name).map_err(|e| anyhow::anyhow!("`{name}`: {e}"))?;
    users::by_name(db, parsed.as_str())
        .await?
        .ok_or_else(|| anyhow::anyhow!("no user `{}`", parsed.as_str()))
}

/// `user passwd`: like an admin's `PATCH /users/{id}` with a password.
async fn set_password(
    db: &sea_orm::DatabaseConnection,
    name: &str,
    pw: Option<String>,
) -> anyhow::Result<()> {
    let user = find_user(db, name).await?;
    let pw = match pw {
        Some(p) => p,
        None => read_password_line()?,
    };
    users::check_password(&pw).map_err(anyhow::Error::msg)?;
    let hash = tokio::task::spawn_blocking(move || password::hash(&pw)).await??;
    let txn = store::begin_write(db).await?;
    let revoked = users::replace_password(&txn, user.id, hash, None).await?;
    txn.commit().await?;
    println!(
        "set the password of `{}` (id {}); revoked {} sessions and {} API tokens",
        user.name, user.id, revoked.sessions, revoked.tokens
    );
    Ok(())
}

/// One line of stdin without its line ending (a prompt on stderr when it is a terminal; the
/// input is echoed there).
fn read_password_line() -> anyhow::Result<String> {
    use std::io::{BufRead, IsTerminal, Write};
    let stdin = std::io::stdin();
    if stdin.is_terminal() {
        eprint!("new password: ");
        let _ = std::io::stderr().flush();
    }
    let mut line = String::new();
    stdin
        .lock()
        .read_line(&mut line)
        .context("cannot read the password from stdin")?;
    let pw = line.trim_end_matches(['\n', '\r']).to_owned();
    if pw.is_empty() {
        anyhow::bail!("no password given (--password, UNIRLHF_PASSWORD or a line on stdin)");
    }
    Ok(pw)
}

/// `user unlock`: forgets the failed logins that hold the account closed.
async fn unlock_user(db: &sea_orm::DatabaseConnection, name: &str) -> anyhow::Result<()> {
    let user = find_user(db, name).await?;
    let failures = users::clear_login_failures(db, user.id).await?;
    let blocked_for = user.login_blocked_until - crate::now_ms();
    if failures == 0 {
        println!("`{}` had no failed logins; nothing to clear", user.name);
    } else if blocked_for > 0 {
        println!(
            "unlocked `{}`: cleared {failures} failed logins (it was closed for {} more seconds)",
            user.name,
            (blocked_for + 999) / 1000
        );
    } else {
        println!(
            "cleared {failures} failed logins of `{}` (it was not closed)",
            user.name
        );
    }
    Ok(())
}

async fn add_user(
    db: &sea_orm::DatabaseConnection,
    name: &str,
    admin: bool,
    pw: Option<String>,
    project_keys: &[String],
) -> anyhow::Result<()> {
    let name = users::UserName::parse(name).map_err(anyhow::Error::msg)?;
    let mut joined = Vec::new();
    for key in project_keys {
        joined.push(find_project(db, key).await?);
    }
    let (pw, generated) = match pw {
        Some(p) => {
            users::check_password(&p).map_err(|e| anyhow::anyhow!("--password: {e}"))?;
            (p, false)
        }
        None => (token::generate_password(), true),
    };
    let pw2 = pw.clone();
    let hash = tokio::task::spawn_blocking(move || password::hash(&pw2)).await??;
    let role = if admin { Role::Admin } else { Role::Annotator };
    let user = users::create(db, &name, Some(hash), role).await?;
    for p in joined {
        projects::add_member(db, p.id, user.id).await?;
    }
    println!("created {} `{}` (id {})", role.as_str(), user.name, user.id);
    if generated {
        println!("password: {pw}");
    }
    Ok(())
}
