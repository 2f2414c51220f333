//! Label exports: the JSONL format (which also imports back; raw or aggregated per query), the zip of pickled numpy
//! arrays the released Clean-Offline-RLHF label sets use, and PASCAL VOC for visual feedback.
//!
//! Names that users chose (dataset, domain, env, class names) end up in zip entry paths and
//! download file names; [`safe_name`] makes each a single harmless path component, so no
//! archive entry can land outside the folder it is extracted into, on any OS.

pub mod aggregated;
pub mod clean_offline;
pub mod jsonl;
pub mod pickle;
pub mod voc;

/// Zips the folder `dir` into `out`, its files under `root/` (one level of subfolders, as a
/// Minari dataset has), streamed from disk. Already compressed HDF5 chunks gain little from
/// deflate, so files are stored at a fast level.
pub fn zip_folder(dir: &std::path::Path, root: &str, out: &std::path::Path) -> std::io::Result<()> {
    use zip::write::SimpleFileOptions;
    let mut zip = zip::ZipWriter::new(std::io::BufWriter::new(std::fs::File::create(out)?));
    let opts = SimpleFileOptions::default()
        .compression_method(zip::CompressionMethod::Deflated)
        .compression_level(Some(1))
        .large_file(true);
    let mut todo = vec![(dir.to_path_buf(), root.to_owned())];
    while let Some((at, prefix)) = todo.pop() {
        let mut entries: Vec<_> = std::fs::read_dir(&at)?.collect::<Result<_, _>>()?;
        entries.sort_by_key(|e| e.file_name());
        for e in entries {
            let name = format!("{prefix}/{}", e.file_name().to_string_lossy());
            if e.file_type()?.is_dir() {
                zip.add_directory(name.clone(), opts)
                    .map_err(std::io::Error::other)?;
                todo.push((e.path(), name));
            } else {
                zip.start_file(name, opts).map_err(std::io::Error::other)?;
                std::io::copy(&mut std::fs::File::open(e.path())?, &mut zip)?;
            }
        }
    }
    zip.finish()
        .map_err(std::io::Error::other)?
        .into_inner()
        .map_err(|e| e.into_error())?
        .sync_all()
}

/// Longest name kept, in characters (ASCII, so bytes): far below any file system's limit, with
/// room for the prefixes and suffixes the exports add.
const MAX_NAME: usize = 64;

/// `name` as one portable file-name component: ASCII letters, digits, `-`, `_` and `.` stay,
/// anything else (separators, `:`, NUL and control characters, quotes, spaces, non-ASCII)
/// becomes `_`; runs of `.` or `_` shrink to one, and none leads or trails, so `..`, hidden
/// files and Windows' dropped trailing dots cannot occur. Windows device names (`CON`,
/// `NUL`, `COM1`, ...) get a leading `_`. ASCII only, it is also safe inside a quoted HTTP
/// header parameter. Empty after all that: `fallback`.
pub fn safe_name(name: &str, fallback: &str) -> String {
    let mut out = String::with_capacity(name.len().min(MAX_NAME));
    for c in name.chars() {
        let c = if c.is_ascii_alphanumeric() || c == '-' || c == '.' {
            c
        } else {
            '_'
        };
        let last = out.chars().next_back();
        if (c == '.' || c == '_') && last == Some(c) {
            continue;
        }
        out.push(c);
        if out.len() >= MAX_NAME {
            break;
        }
    }
    let trimmed = out.trim_matches(['.', '_']);
    if trimmed.is_empty() {
        return fallback.to_owned();
    }
    let stem = trimmed.split('.').next().unwrap_or(trimmed);
    let device = ["CON", "PRN", "AUX", "NUL"]
        .iter()
        .any(|d| stem.eq_ignore_ascii_case(d))
        || (stem.len() == 4
            && ["COM", "LPT"]
                .iter()
                .any(|p| stem[..3].eq_ignore_ascii_case(p))
            && stem.as_bytes()[3].is_ascii_digit());
    if device {
        format!("_{trimmed}")
    } else {
        trimmed.to_owned()
    }
}

#[cfg(test)]
mod tests {
    use super::safe_name;

    #[test]
    fn hostile_names_become_one_safe_component() {
        let cases = [
            ("hopper-medium-v2", "hopper-medium-v2"),
            ("../../evil", "evil"),
            ("a/b", "a_b"),
            ("C:\\x", "C_x"),
            ("C:", "C"),
            ("/etc/passwd", "etc_passwd"),
            ("..", "x"),
            ("...", "x"),
            (".hidden", "hidden"),
            ("", "x"),
            ("   ", "x"),
            ("a\0b\nc\rd\te", "a_b_c_d_e"),
            ("quote\"; filename=evil.sh", "quote_filename_evil.sh"),
            ("trailing.", "trailing"),
            ("a..b", "a.b"),
            ("Hüpfer 2", "H_pfer_2"),
            ("con", "_con"),
            ("NUL.txt", "_NUL.txt"),
            ("com1", "_com1"),
            ("console", "console"),
            ("\u{202e}gnp.exe", "gnp.exe"),
        ];
        for (input, want) in cases {
            assert_eq!(safe_name(input, "x"), want, "{input:?}");
        }
        let long = safe_name(&"a".repeat(500), "x");
        assert_eq!(long.len(), 64);
        let bad = |c: char| matches!(c, '/' | '\\' | ':' | '"' | '\0') || c.is_control();
        for input in [
            "../../evil",
            "a/b",
            "C:\\x",
            "\\\\server\\share",
            "..\\..\\x",
        ] {
            let s = safe_name(input, "x");
            assert!(
                !s.chars().any(bad) && !s.contains("..") && !s.starts_with('.'),
                "{s}"
            );
        }
    }
}
