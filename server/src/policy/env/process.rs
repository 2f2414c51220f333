//! An environment in a child process, spoken to in JSON lines: one request object per line on
//! its stdin, one answer per line on its stdout (anything it prints to stderr is kept for the
//! error message). Requests and answers:
//!
//! - `{"cmd": "spec"}` → an [`EnvSpec`] object (`family`, `ref_min`, `ref_max` optional)
//! - `{"cmd": "reset", "seed": 7}` → `{"obs": [...]}`
//! - `{"cmd": "step", "action": [...]}` → `{"obs": [...], "reward": r, "terminated": b,
//!   "truncated": b}`
//! - `{"cmd": "render"}` → `{"height": h, "width": w, "rgb": "<base64 of h·w·3 bytes>"}`
//!   (optional; not used for scoring)
//! - `{"cmd": "close"}` → no answer; the process exits
//!
//! Any answer may instead be `{"error": "..."}`, which ends the evaluation with that message.

use std::io::{BufRead, BufReader, Write};
use std::process::{Child, ChildStdin, Command, Stdio};
use std::sync::mpsc::{Receiver, RecvTimeoutError, channel};
use std::time::Duration;

use serde::Deserialize;
use serde::de::DeserializeOwned;

use super::{Env, EnvSpec, StepOut, scores};
use crate::policy::{PolicyError, Result};

/// The gymnasium adapter, run with `UNIRLHF_PYTHON -c`.
pub const GYMNASIUM_ADAPTER: &str = include_str!("../../../../python/gymnasium_env.py");

/// How long one answer may take (the first includes importing the simulator).
const FIRST_ANSWER: Duration = Duration::from_secs(120);
const ANSWER: Duration = Duration::from_secs(30);

pub struct ProcessEnv {
    name: String,
    child: Child,
    stdin: Option<ChildStdin>,
    lines: Receiver<std::io::Result<String>>,
    stderr: std::sync::Arc<std::sync::Mutex<String>>,
    spec: EnvSpec,
}

#[derive(Deserialize)]
struct ObsAnswer {
    obs: Vec<f32>,
}

impl ProcessEnv {
    /// Starts `program args` and asks for its spec; `family` fills in a spec without one.
    pub fn spawn(
        name: &str,
        program: &str,
        args: &[String],
        family: Option<String>,
    ) -> Result<Self> {
        let env_err = |reason: String| PolicyError::Env {
            env: name.into(),
            reason,
        };
        let mut child = Command::new(program)
            .args(args)
            .stdin(Stdio::piped())
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .map_err(|e| env_err(format!("cannot start `{program}`: {e}")))?;
        let (stdout, stderr) = match (child.stdout.take(), child.stderr.take()) {
            (Some(o), Some(e)) => (o, e),
            _ => return Err(env_err("the child has no stdout or stderr".into())),
        };
        let (tx, lines) = channel();
        std::thread::spawn(move || {
            for line in BufReader::new(stdout).lines() {
                let end = line.is_err();
                if tx.send(line).is_err() || end {
                    break;
                }
            }
        });
        let kept = std::sync::Arc::new(std::sync::Mutex::new(String::new()));
        let sink = kept.clone();
        std::thread::spawn(move || {
            for line in BufReader::new(stderr).lines().map_while(|l| l.ok()) {
                if let Ok(mut s) = sink.lock() {
                    // The end of a traceback says what went wrong; keep the last lines only.
                    s.push_str(&line);
                    s.push('\n');
                    if s.len() > 8192 {
                        let cut = s.len() - 4096;
                        let cut = (cut..s.len()).find(|&i| s.is_char_boundary(i)).unwrap_or(0);
                        s.drain(..cut);
                    }
                }
            }
        });
        let stdin = child.stdin.take();
        let placeholder = EnvSpec {
            name: name.into(),
            obs_dim: 0,
            act_dim: 0,
            act_low: vec![],
            act_high: vec![],
            max_episode_steps: 0,
            discrete: false,
            image: None,
            family: None,
            ref_min: None,
            ref_max: None,
        };
        let mut env = ProcessEnv {
            name: name.into(),
            child,
            stdin,
            lines,
            stderr: kept,
            spec: placeholder,
        };
        let mut spec: EnvSpec = env.request(&serde_json::json!({"cmd": "spec"}), FIRST_ANSWER)?;
        if spec.act_low.len() != spec.act_dim || spec.act_high.len() != spec.act_dim {
            return Err(env_err(format!(
                "its spec has {} / {} action bounds for {} action dimensions",
                spec.act_low.len(),
                spec.act_high.len(),
                spec.act_dim
            )));
        }
        if spec.obs_dim == 0 || spec.act_dim == 0 || spec.max_episode_steps == 0 {
            return Err(env_err(
                "its spec needs obs_dim, act_dim and max_episode_steps above 0".into(),
            ));
        }
        if spec.discrete && spec.n_actions().is_none() {
            return Err(env_err(
                "its spec says discrete: that takes act_dim 1 and act_high n − 1 of n ≥ 2 actions"
                    .into(),
            ));
        }
        if let Some([c, h, w]) = spec.image
            && c * h * w != spec.obs_dim
        {
            return Err(env_err(format!(
                "its spec gives {c}x{h}x{w} images, which are not obs_dim {} pixels",
                spec.obs_dim
            )));
        }
        if spec.family.is_none() {
            spec.family = family;
        }
        env.spec = spec;
        Ok(env)
    }

    /// A gymnasium environment through the adapter shipped in `python/gymnasium_env.py`.
    pub fn gymnasium(id: &str) -> Result<Self> {
        let python = std::env::var("UNIRLHF_PYTHON")
            .ok()
            .filter(|p| !p.trim().is_empty())
            .unwrap_or_else(|| "python3".into());
        let args = [
            "-u".to_string(),
            "-c".to_string(),
            GYMNASIUM_ADAPTER.to_string(),
            id.to_string(),
        ];
        Self::spawn(id, &python, &args, scores::family_of(id))
    }

    fn error(&self, reason: String) -> PolicyError {
        let stderr = self
            .stderr
            .lock()
            .map(|s| s.trim().to_string())
            .unwrap_or_default();
        let reason = if stderr.is_empty() {
            reason
        } else {
            let tail: Vec<&str> = stderr.lines().rev().take(6).collect();
            let tail: Vec<&str> = tail.into_iter().rev().collect();
            format!("{reason}; its stderr ends: {}", tail.join(" | "))
        };
        PolicyError::Env {
            env: self.name.clone(),
            reason,
        }
    }

    fn request<T: DeserializeOwned>(
        &mut self,
        req: &serde_json::Value,
        wait: Duration,
    ) -> Result<T> {
        let mut line = serde_json::to_string(req)?;
        line.push('\n');
        let sent = match self.stdin.as_mut() {
            Some(stdin) => stdin
                .write_all(line.as_bytes())
                .and_then(|_| stdin.flush())
                .is_ok(),
            None => false,
        };
        let answer = match self.lines.recv_timeout(wait) {
            Ok(Ok(a)) => a,
            Ok(Err(e)) => return Err(self.error(format!("cannot read its answer: {e}"))),
            Err(RecvTimeoutError::Timeout) => {
                return Err(self.error(format!(
                    "no answer to `{}` within {} s",
                    req["cmd"].as_str().unwrap_or("?"),
                    wait.as_secs()
                )));
            }
            Err(RecvTimeoutError::Disconnected) => {
                // Give its stderr reader a moment to collect the traceback.
                let _ = self.child.try_wait();
                std::thread::sleep(Duration::from_millis(200));
                let how = if sent {
                    "exited"
                } else {
                    "is not reading its input"
                };
                return Err(self.error(format!("the environment process {how}")));
            }
        };
        let value: serde_json::Value = serde_json::from_str(&answer).map_err(|e| {
            self.error(format!(
                "answered a line that is not JSON ({e}): {answer:.200}"
            ))
        })?;
        if let Some(msg) = value.get("error") {
            let msg = msg.as_str().map_or_else(|| msg.to_string(), str::to_owned);
            return Err(PolicyError::Env {
                env: self.name.clone(),
                reason: msg,
            });
        }
        serde_json::from_value(value).map_err(|e| {
            self.error(format!(
                "answered `{}` with the wrong shape ({e}): {answer:.200}",
                req["cmd"].as_str().unwrap_or("?")
            ))
        })
    }
}

impl Env for ProcessEnv {
    fn spec(&self) -> &EnvSpec {
        &self.spec
    }

    fn reset(&mut self, seed: u64) -> Result<Vec<f32>> {
        let a: ObsAnswer =
            self.request(&serde_json::json!({"cmd": "reset", "seed": seed}), ANSWER)?;
        if a.obs.len() != self.spec.obs_dim {
            return Err(self.error(format!(
                "reset gave {} observation numbers, its spec says {}",
                a.obs.len(),
                self.spec.obs_dim
            )));
        }
        Ok(a.obs)
    }

    fn step(&mut self, action: &[f32]) -> Result<StepOut> {
        let out: StepOut = self.request(
            &serde_json::json!({"cmd": "step", "action": action}),
            ANSWER,
        )?;
        if out.obs.len() != self.spec.obs_dim {
            return Err(self.error(format!(
                "step gave {} observation numbers, its spec says {}",
                out.obs.len(),
                self.spec.obs_dim
            )));
        }
        Ok(out)
    }
}

impl Drop for ProcessEnv {
    fn drop(&mut self) {
        if let Some(mut stdin) = self.stdin.take() {
            let _ = stdin.write_all(b"{\"cmd\": \"close\"}\n");
        }
        // A well-behaved adapter exits on close or end of input; give it a moment, then kill.
        for _ in 0..20 {
            if matches!(self.child.try_wait(), Ok(Some(_))) {
                return;
            }
            std::thread::sleep(Duration::from_millis(25));
        }
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}
