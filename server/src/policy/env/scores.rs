//! D4RL's reference returns (`d4rl/infos.py`, `REF_MIN_SCORE` / `REF_MAX_SCORE`): a random
//! policy's and an expert's, which normalize a return to 0 and 100.

/// `(min, max)` for a task family (`hopper`, `walker2d`, `halfcheetah`, `ant`, `antmaze`,
/// `maze2d-umaze` / `-medium` / `-large`, `pen`, `hammer`, `door`, `relocate`).
pub fn d4rl_reference(family: &str) -> Option<(f64, f64)> {
    Some(match family {
        "hopper" => (-20.272305, 3234.3),
        "walker2d" => (1.629008, 4592.3),
        "halfcheetah" => (-280.178953, 12135.0),
        "ant" => (-325.6, 3879.7),
        "antmaze" => (0.0, 1.0),
        "maze2d-umaze" => (23.85, 161.86),
        "maze2d-medium" => (13.13, 277.39),
        "maze2d-large" => (6.7, 273.99),
        "pen" => (96.262799, 3076.8331017826877),
        "hammer" => (-274.856578, 12794.134825156867),
        "door" => (-56.512833, 2880.5693087298737),
        "relocate" => (-6.425911, 4233.877797728884),
        _ => return None,
    })
}

/// The family of a gymnasium or D4RL id: `Hopper-v5` and `hopper-medium-v2` are `hopper`,
/// `AntMaze_UMaze-v5` is `antmaze`, `maze2d-umaze-v1` and `PointMaze_UMaze-v3` are
/// `maze2d-umaze`, `AdroitHandPen-v1` and `pen-human-v1` are `pen`.
pub fn family_of(id: &str) -> Option<String> {
    let lower = id.to_ascii_lowercase();
    let base = lower.split("-v").next().unwrap_or(&lower);
    let maze_size = |s: &str| {
        ["umaze", "medium", "large"]
            .into_iter()
            .find(|m| s.contains(m))
    };
    if base.starts_with("antmaze") {
        return Some("antmaze".into());
    }
    if base.starts_with("maze2d") || base.starts_with("pointmaze") {
        return maze_size(base).map(|m| format!("maze2d-{m}"));
    }
    let head = base.split(['-', '_']).next().unwrap_or(base);
    let head = head.strip_prefix("adroithand").unwrap_or(head);
    d4rl_reference(head).map(|_| head.to_owned())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn families_of_gymnasium_and_d4rl_ids() {
        for (id, fam) in [
            ("Hopper-v5", Some("hopper")),
            ("hopper-medium-replay-v2", Some("hopper")),
            ("HalfCheetah-v5", Some("halfcheetah")),
            ("Walker2d-v4", Some("walker2d")),
            ("Ant-v5", Some("ant")),
            ("AntMaze_UMaze-v5", Some("antmaze")),
            ("antmaze-large-diverse-v2", Some("antmaze")),
            ("maze2d-medium-v1", Some("maze2d-medium")),
            ("PointMaze_Large-v3", Some("maze2d-large")),
            ("AdroitHandPen-v1", Some("pen")),
            ("door-human-v1", Some("door")),
            ("CartPole-v1", None),
        ] {
            assert_eq!(family_of(id).as_deref(), fam, "{id}");
        }
        let (lo, hi) = d4rl_reference("hopper").expect("hopper");
        assert_eq!((lo, hi), (-20.272305, 3234.3));
    }
}
