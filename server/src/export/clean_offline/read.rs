//! Reading Clean-Offline-RLHF label sets: the released Uni-RLHF sets and our own export. A set
//! is three pickled arrays whose names start `human_label`, `indices_1` and `indices_2` and
//! share the rest (the released pattern is `{kind}_domain_{domain}_env_{env}_num_{N}_len_{H}
//! [_suffix]`, in `{env}_human_labels/` folders), found in a folder or a zip. Where several sets
//! lie side by side (a whole released collection), the one for the project's env and segment
//! length is taken, as the released loader picks files by that pattern.
//!
//! Labels are int `(N,)` (0 = first better, 1 = second better, -1 = equal) or, from scripted
//! teachers, float `(N, 2)` (`[1, 0]`, `[0, 1]`, `[0.5, 0.5]`); indices are segment starts in
//! `qlearning_dataset` positions, mapped to raw steps by the caller.

use crate::export::pickle::{self, Elements};
use std::io::Read;
use std::path::Path;

/// Largest label file read (a released set is about 16 KB per file).
const MAX_FILE: u64 = 64 << 20;
/// Most bytes read from one folder or zip, all label files together.
const MAX_TOTAL: u64 = 512 << 20;
/// Deepest folder searched below the one given (`collection/feedback/{env}_human_labels/`).
const MAX_DEPTH: usize = 4;

const KINDS: [&str; 3] = ["human_label", "indices_1", "indices_2"];

/// A file of a label set: its path inside the folder or zip, and its bytes.
pub struct Entry {
    pub name: String,
    pub bytes: Vec<u8>,
}

/// One label: its index in the arrays, the two qlearning starts and the answer.
#[derive(Debug, Clone, PartialEq)]
pub struct SetLabel {
    pub index: usize,
    pub q_start_0: i64,
    pub q_start_1: i64,
    pub value: [f64; 2],
}

/// A label set read from its three files.
pub struct LabelSet {
    /// The label, `indices_1` and `indices_2` files, for messages.
    pub files: [String; 3],
    pub labels: Vec<SetLabel>,
}

/// The kind (0, 1, 2 for label, `indices_1`, `indices_2`) and the shared rest of a file name.
fn kind_of(name: &str) -> Option<(usize, &str)> {
    let base = name.rsplit(['/', '\\']).next().unwrap_or(name);
    KINDS
        .iter()
        .position(|k| base.starts_with(k))
        .map(|i| (i, &base[KINDS[i].len()..]))
}

/// Files of a zip that may belong to a label set.
pub fn entries_from_zip(bytes: &[u8]) -> Result<Vec<Entry>, String> {
    let mut zip = zip::ZipArchive::new(std::io::Cursor::new(bytes))
        .map_err(|e| format!("not a zip archive: {e}"))?;
    let mut out = Vec::new();
    let mut total = 0u64;
    for i in 0..zip.len() {
        let mut f = zip.by_index(i).map_err(|e| format!("zip entry {i}: {e}"))?;
        let name = f.name().to_string();
        if !f.is_file() || name.starts_with("__MACOSX/") || kind_of(&name).is_none() {
            continue;
        }
        let mut data = Vec::new();
        (&mut f)
            .take(MAX_FILE + 1)
            .read_to_end(&mut data)
            .map_err(|e| format!("{name}: {e}"))?;
        if data.len() as u64 > MAX_FILE {
            return Err(format!("{name}: larger than {} MiB", MAX_FILE >> 20));
        }
        total += data.len() as u64;
        if total > MAX_TOTAL {
            return Err(format!(
                "the label files hold more than {} MiB together",
                MAX_TOTAL >> 20
            ));
        }
        out.push(Entry { name, bytes: data });
    }
    Ok(out)
}

/// Files below `dir` (a few levels deep) that may belong to a label set, named relative to it.
pub fn entries_from_dir(dir: &Path) -> Result<Vec<Entry>, String> {
    let mut out = Vec::new();
    let mut total = 0u64;
    let mut todo = vec![(dir.to_path_buf(), 0usize)];
    while let Some((d, depth)) = todo.pop() {
        let listing = std::fs::read_dir(&d).map_err(|e| format!("{}: {e}", d.display()))?;
        for item in listing {
            let item = item.map_err(|e| format!("{}: {e}", d.display()))?;
            let path = item.path();
            let kind = item
                .file_type()
                .map_err(|e| format!("{}: {e}", path.display()))?;
            let rel = path
                .strip_prefix(dir)
                .unwrap_or(&path)
                .to_string_lossy()
                .into_owned();
            if kind.is_dir() && depth < MAX_DEPTH {
                todo.push((path, depth + 1));
            } else if kind.is_file() && kind_of(&rel).is_some() {
                let len = item.metadata().map(|m| m.len()).unwrap_or(0);
                if len > MAX_FILE {
                    return Err(format!("{rel}: larger than {} MiB", MAX_FILE >> 20));
                }
                total += len;
                if total > MAX_TOTAL {
                    return Err(format!(
                        "the label files hold more than {} MiB together",
                        MAX_TOTAL >> 20
                    ));
                }
                let bytes = std::fs::read(&path).map_err(|e| format!("{rel}: {e}"))?;
                out.push(Entry { name: rel, bytes });
            }
        }
    }
    out.sort_by(|a, b| a.name.cmp(&b.name));
    Ok(out)
}

/// `env` and `len` from a released-pattern name tail, where present.
fn pattern(tail: &str) -> (Option<&str>, Option<i32>) {
    let env = tail
        .split_once("_env_")
        .and_then(|(_, rest)| rest.split_once("_num_"))
        .map(|(env, _)| env);
    let len = tail.split_once("_len_").and_then(|(_, rest)| {
        let digits: String = rest.chars().take_while(char::is_ascii_digit).collect();
        digits.parse().ok()
    });
    (env, len)
}

/// A set's folder and the name tail its files share.
type SetKey = (String, String);
/// A set's label, `indices_1` and `indices_2` files, as found.
type Slots = [Option<Entry>; 3];

/// Picks the one set for `env` and segment length `len` among `entries` and reads it.
pub fn read_set(entries: Vec<Entry>, env: &str, len: i32) -> Result<LabelSet, String> {
    // Sets by folder and shared name tail; each slot holds one file of a kind.
    let mut sets: std::collections::BTreeMap<SetKey, Slots> = Default::default();
    for e in entries {
        let Some((kind, tail)) = kind_of(&e.name) else {
            continue;
        };
        let folder = e
            .name
            .rsplit_once(['/', '\\'])
            .map(|(d, _)| d.to_string())
            .unwrap_or_default();
        let key = (folder, tail.trim_end_matches(".pkl").to_string());
        sets.entry(key).or_default()[kind] = Some(e);
    }
    if sets.is_empty() {
        return Err(
            "no label set found: Clean-Offline-RLHF files are named `human_label...`, \
             `indices_1...` and `indices_2...`"
                .into(),
        );
    }
    let (complete, partial): (Vec<_>, Vec<_>) = sets
        .into_iter()
        .partition(|(_, s)| s.iter().all(Option::is_some));
    if complete.is_empty() {
        let ((folder, tail), slots) = &partial[0];
        let missing: Vec<&str> = KINDS
            .iter()
            .zip(slots)
            .filter(|(_, s)| s.is_none())
            .map(|(k, _)| *k)
            .collect();
        return Err(format!(
            "the label set `{}{tail}` has no {} file",
            if folder.is_empty() {
                String::new()
            } else {
                format!("{folder}/")
            },
            missing.join(" or ")
        ));
    }
    let describe = |sets: &[(SetKey, Slots)]| {
        sets.iter()
            .map(|((f, t), _)| format!("`{f}/*{t}`"))
            .collect::<Vec<_>>()
            .join(", ")
    };
    let mut chosen = complete;
    if chosen.len() > 1 {
        // As the released loader: the pattern's env and len choose among several sets.
        let fits = |(_, t): &(String, String)| {
            let (e, l) = pattern(t);
            e.is_none_or(|e| e == env) && l.is_none_or(|l| l == len)
        };
        let all = describe(&chosen);
        chosen.retain(|(k, _)| fits(k));
        match chosen.len() {
            0 => {
                return Err(format!(
                    "none of the label sets {all} is for env `{env}` with segment length {len}"
                ));
            }
            1 => {}
            _ => {
                return Err(format!(
                    "several label sets fit env `{env}` and length {len}: {}; import from a \
                     folder or zip that holds only one",
                    describe(&chosen)
                ));
            }
        }
    }
    let Some((_, [Some(l), Some(a), Some(b)])) = chosen.pop() else {
        return Err("no complete label set".into());
    };
    if let (_, Some(l)) = pattern(kind_of(&l.name).map_or("", |k| k.1))
        && l != len
    {
        return Err(format!(
            "the label set's segments are {l} steps long, the project's {len}"
        ));
    }
    read_arrays(l, a, b)
}

fn read_arrays(l: Entry, a: Entry, b: Entry) -> Result<LabelSet, String> {
    let files = [l.name.clone(), a.name.clone(), b.name.clone()];
    let read = |e: &Entry| {
        if e.bytes.starts_with(b"\x93NUMPY") {
            return Err(format!(
                "{}: an .npy file (np.save), not a pickle (pickle.dump) as the label sets use",
                e.name
            ));
        }
        pickle::read_array(&e.bytes).map_err(|err| format!("{}: {err}", e.name))
    };
    let (labels, i1, i2) = (read(&l)?, read(&a)?, read(&b)?);
    let starts = |arr: &pickle::Array, name: &str| -> Result<Vec<i64>, String> {
        match (&arr.elements, arr.shape.len()) {
            (Elements::Int(v), 1) => Ok(v.clone()),
            _ => Err(format!(
                "{name}: segment starts are a 1-D integer array, not shape {:?}",
                arr.shape
            )),
        }
    };
    let (s1, s2) = (starts(&i1, &a.name)?, starts(&i2, &b.name)?);
    let n = labels.shape.first().copied().unwrap_or(0);
    if s1.len() != n || s2.len() != n {
        return Err(format!(
            "the files hold different numbers of labels: {} in {}, {} in {}, {} in {}",
            n,
            l.name,
            s1.len(),
            a.name,
            s2.len(),
            b.name
        ));
    }
    let width = match labels.shape[..] {
        [_] => 1,
        [_, 2] => 2,
        _ => {
            return Err(format!(
                "{}: labels are shaped (N,) or (N, 2), not {:?}",
                l.name, labels.shape
            ));
        }
    };
    let mut out = Vec::with_capacity(n);
    for i in 0..n {
        let at = |j| labels.elements.get_f64(i * width + j).unwrap_or(f64::NAN);
        let value = if width == 1 {
            match at(0) {
                0.0 => [1.0, 0.0],
                1.0 => [0.0, 1.0],
                -1.0 => [0.5, 0.5],
                x => {
                    return Err(format!(
                        "{} index {i}: label {x} is not 0 (first better), 1 (second better) \
                         or -1 (equal)",
                        l.name
                    ));
                }
            }
        } else {
            let pair = [at(0), at(1)];
            let close =
                |p: [f64; 2]| (pair[0] - p[0]).abs() < 1e-6 && (pair[1] - p[1]).abs() < 1e-6;
            match [[1.0, 0.0], [0.0, 1.0], [0.5, 0.5]]
                .into_iter()
                .find(|&p| close(p))
            {
                Some(p) => p,
                None => {
                    return Err(format!(
                        "{} index {i}: label [{}, {}] is not [1, 0] (first better), [0, 1] \
                         (second better) or [0.5, 0.5] (equal)",
                        l.name, pair[0], pair[1]
                    ));
                }
            }
        };
        out.push(SetLabel {
            index: i,
            q_start_0: s1[i],
            q_start_1: s2[i],
            value,
        });
    }
    Ok(LabelSet { files, labels: out })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn entry(name: &str, bytes: Vec<u8>) -> Entry {
        Entry {
            name: name.into(),
            bytes,
        }
    }

    fn set(folder: &str, tail: &str, labels: &[i64], s1: &[i32], s2: &[i32]) -> Vec<Entry> {
        vec![
            entry(
                &format!("{folder}/human_label{tail}"),
                pickle::i64_array(labels),
            ),
            entry(&format!("{folder}/indices_1{tail}"), pickle::i32_array(s1)),
            entry(&format!("{folder}/indices_2{tail}"), pickle::i32_array(s2)),
        ]
    }

    #[test]
    fn the_set_for_the_projects_env_and_length_is_chosen() {
        let mut entries = set(
            "hopper-medium-v2_human_labels",
            "_domain_mujoco_env_hopper-medium-v2_num_2_len_200_17",
            &[0, -1],
            &[5, 9],
            &[40, 80],
        );
        entries.extend(set(
            "walker2d-medium-v2_human_labels",
            "_domain_mujoco_env_walker2d-medium-v2_num_1_len_200_3",
            &[1],
            &[1],
            &[2],
        ));
        let s = read_set(entries, "hopper-medium-v2", 200).unwrap();
        assert_eq!(s.labels.len(), 2);
        assert_eq!(s.labels[1].value, [0.5, 0.5]);
        assert_eq!((s.labels[1].q_start_0, s.labels[1].q_start_1), (9, 80));
        assert!(s.files[0].starts_with("hopper-medium-v2_human_labels/human_label_domain"));
    }

    #[test]
    fn wrong_or_missing_files_name_themselves() {
        let tail = "_domain_d_env_e_num_1_len_50_1.pkl";
        let mut e = set("x", tail, &[2], &[0], &[1]);
        let err = read_set(e, "e", 50).err().unwrap();
        assert!(
            err.contains("x/human_label_domain_d_env_e_num_1_len_50_1.pkl index 0"),
            "{err}"
        );
        e = set("x", tail, &[0], &[0], &[1]);
        e.pop();
        let err = read_set(e, "e", 50).err().unwrap();
        assert!(err.contains("no indices_2 file"), "{err}");
        e = set("x", tail, &[0], &[0], &[1]);
        let err = read_set(e, "e", 40).err().unwrap();
        assert!(err.contains("50 steps long"), "{err}");
        e = set("x", tail, &[0, 1], &[0], &[1]);
        let err = read_set(e, "e", 50).err().unwrap();
        assert!(err.contains("different numbers of labels"), "{err}");
        e = set("x", tail, &[0], &[0], &[1]);
        e[1].bytes = b"\x80\x04cos\nsystem\n.".to_vec();
        let err = read_set(e, "e", 50).err().unwrap();
        assert!(
            err.starts_with("x/indices_1_domain") && err.contains("`os.system`"),
            "{err}"
        );
    }
}
