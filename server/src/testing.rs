//! Helpers of the unit tests: fixture files are written by `python3` with the real packages
//! (numpy, h5py, minari) into a temporary directory, so a green run means the formats were
//! exercised; a missing module fails the test rather than skipping it.

use std::path::Path;
use std::process::Command;

/// Runs `script` with `dir` as its first argument; its stdout. `needs` names the packages
/// for the failure message.
#[track_caller]
pub(crate) fn python(script: &str, dir: &Path, needs: &str) -> Vec<u8> {
    let out = Command::new("python3")
        .arg("-c")
        .arg(script)
        .arg(dir)
        .output()
        .unwrap_or_else(|e| panic!("running python3 (needed with {needs}): {e}"));
    assert!(
        out.status.success(),
        "fixture script failed (it needs python3 with {needs})\n{}",
        String::from_utf8_lossy(&out.stderr)
    );
    out.stdout
}
