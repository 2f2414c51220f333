//! The annotator's answers (a comparative choice, an evaluative rating) and the inputs that make
//! them: keys and swipes. Pure logic, so it is tested natively; the page wires it to DOM events.

use serde_json::{Value, json};

/// Which segment the annotator prefers.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Choice {
    Left,
    Equal,
    Right,
}

impl Choice {
    /// The standardized comparative label the server stores.
    pub fn label(self) -> Value {
        match self {
            Choice::Left => json!([1, 0]),
            Choice::Right => json!([0, 1]),
            Choice::Equal => json!([0.5, 0.5]),
        }
    }

    pub fn text(self) -> &'static str {
        match self {
            Choice::Left => "Left is better",
            Choice::Equal => "Equal",
            Choice::Right => "Right is better",
        }
    }

    pub fn slug(self) -> &'static str {
        match self {
            Choice::Left => "left",
            Choice::Equal => "equal",
            Choice::Right => "right",
        }
    }
}

/// An answer to the current query, for any widget.
#[derive(Clone, Debug, PartialEq)]
pub enum Answer {
    Choice(Choice),
    /// Evaluative: the index of the rating level, worst first.
    Rating(u32),
    /// Keypoint: key steps within the segment (sorted, unique).
    Keypoints(Vec<usize>),
    /// Attribute: one comparative choice per attribute, in the project's order.
    Attributes(Vec<Choice>),
    /// Visual: the boxes drawn, in pixels of the original frames.
    Boxes(Vec<super::boxes::ImgBox>),
}

impl Answer {
    /// The standardized label the server stores.
    pub fn label(&self) -> Value {
        match self {
            Answer::Choice(c) => c.label(),
            Answer::Rating(r) => json!(r),
            Answer::Keypoints(k) => json!(k),
            Answer::Attributes(a) => Value::Array(a.iter().map(|c| c.label()).collect()),
            Answer::Boxes(b) => Value::Array(b.iter().map(|b| b.to_json()).collect()),
        }
    }
}

/// Undo / redo within one query: `push` the state before each change; `undo` and `redo` swap
/// the current state with the one they return.
#[derive(Clone, Debug, PartialEq)]
pub struct History<T> {
    undo: Vec<T>,
    redo: Vec<T>,
}

impl<T> Default for History<T> {
    fn default() -> Self {
        Self {
            undo: Vec::new(),
            redo: Vec::new(),
        }
    }
}

impl<T> History<T> {
    /// Records `before` as the state to return to; a new change forgets what was undone.
    pub fn push(&mut self, before: T) {
        self.undo.push(before);
        self.redo.clear();
    }

    pub fn undo(&mut self, current: T) -> Option<T> {
        let prev = self.undo.pop()?;
        self.redo.push(current);
        Some(prev)
    }

    pub fn redo(&mut self, current: T) -> Option<T> {
        let next = self.redo.pop()?;
        self.undo.push(current);
        Some(next)
    }

    pub fn can_undo(&self) -> bool {
        !self.undo.is_empty()
    }

    pub fn can_redo(&self) -> bool {
        !self.redo.is_empty()
    }
}

/// `Ctrl+Z` (or ⌘Z) undoes, `Ctrl+Shift+Z` / `Ctrl+Y` redo: `Some(true)` undo, `Some(false)` redo.
pub fn undo_key(key: &str, ctrl_or_meta: bool, shift: bool) -> Option<bool> {
    if !ctrl_or_meta {
        return None;
    }
    match key {
        "z" | "Z" => Some(!shift),
        "y" | "Y" => Some(false),
        _ => None,
    }
}

/// Adds step `t` to sorted, unique key points; false when it was there already.
pub fn add_keypoint(keys: &mut Vec<usize>, t: usize) -> bool {
    match keys.binary_search(&t) {
        Ok(_) => false,
        Err(i) => {
            keys.insert(i, t);
            true
        }
    }
}

/// Removes step `t`; false when it was not a key point.
pub fn remove_keypoint(keys: &mut Vec<usize>, t: usize) -> bool {
    match keys.binary_search(&t) {
        Ok(i) => {
            keys.remove(i);
            true
        }
        Err(_) => false,
    }
}

/// What a key press asks for.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum KeyAction {
    Choose(Choice),
    Rate(u32),
    /// Keypoint: capture the current frame.
    Capture,
    /// Keypoint: remove the current frame's key point.
    RemoveHere,
    /// Submit the answer built so far (keypoint, attribute).
    Submit,
    /// Attribute: set the current row's choice (and move to the next row).
    SetAttribute(Choice),
    /// Attribute: move the current row up / down.
    RowUp,
    RowDown,
    /// Visual: delete the selected box.
    DeleteBox,
    /// Visual: deselect (or keep again) the selected proposal box.
    ToggleProposal,
    TogglePlay,
    StepBack,
    StepForward,
    Skip,
}

/// Shortcut table, in the order the page lists it: (keys as shown, what they do).
pub const SHORTCUTS: [(&[&str], &str); 7] = [
    (&["←", "1"], "Left is better"),
    (&["↓", "2", "Space"], "Equal"),
    (&["→", "3"], "Right is better"),
    (&["P"], "Play / pause"),
    (&[",", "."], "Step back / forward"),
    (&["S"], "Skip this query"),
    (&["Ctrl+Z"], "Undo the last answer (answer it again)"),
];

/// Maps `KeyboardEvent.key` to an action.
pub fn key_action(key: &str) -> Option<KeyAction> {
    Some(match key {
        "ArrowLeft" | "1" => KeyAction::Choose(Choice::Left),
        "ArrowDown" | "2" | " " | "Spacebar" => KeyAction::Choose(Choice::Equal),
        "ArrowRight" | "3" => KeyAction::Choose(Choice::Right),
        "p" | "P" => KeyAction::TogglePlay,
        "," => KeyAction::StepBack,
        "." => KeyAction::StepForward,
        "s" | "S" => KeyAction::Skip,
        _ => return None,
    })
}

/// Keys of an evaluative task with `levels` ratings: `1`..`n` rate (worst first); play, step and
/// skip as in the comparative task; arrows and Space do nothing.
pub fn rating_key_action(key: &str, levels: usize) -> Option<KeyAction> {
    if let Some(d) = key.parse::<u32>().ok().filter(|_| key.len() == 1) {
        return (d >= 1 && (d as usize) <= levels.min(9)).then(|| KeyAction::Rate(d - 1));
    }
    match key_action(key)? {
        KeyAction::Choose(_) | KeyAction::Rate(_) => None,
        other => Some(other),
    }
}

/// Keys of a keypoint task: `K` captures the current frame, Delete/Backspace removes the key
/// point at the current frame, Enter submits; play, step and skip as in the comparative task.
pub fn keypoint_key_action(key: &str) -> Option<KeyAction> {
    match key {
        "k" | "K" => Some(KeyAction::Capture),
        "Delete" | "Backspace" => Some(KeyAction::RemoveHere),
        "Enter" => Some(KeyAction::Submit),
        _ => match key_action(key)? {
            KeyAction::Choose(_) => None,
            other => Some(other),
        },
    }
}

/// Keys of an attribute task: `←`/`1` left, `2`/Space equal, `→`/`3` right for the current
/// attribute (then the next one is current), `↑`/`↓` change the current attribute, Enter
/// submits; play, step and skip as in the comparative task.
pub fn attribute_key_action(key: &str) -> Option<KeyAction> {
    Some(match key {
        "ArrowLeft" | "1" => KeyAction::SetAttribute(Choice::Left),
        "2" | " " | "Spacebar" => KeyAction::SetAttribute(Choice::Equal),
        "ArrowRight" | "3" => KeyAction::SetAttribute(Choice::Right),
        "ArrowUp" => KeyAction::RowUp,
        "ArrowDown" => KeyAction::RowDown,
        "Enter" => KeyAction::Submit,
        _ => match key_action(key)? {
            KeyAction::Choose(_) => return None,
            other => other,
        },
    })
}

/// Keys of a visual task: Delete/Backspace delete the selected box, Enter submits; play, step
/// (to pick a frame) and skip as in the comparative task.
pub fn visual_key_action(key: &str) -> Option<KeyAction> {
    match key {
        "Delete" | "Backspace" => Some(KeyAction::DeleteBox),
        "Enter" => Some(KeyAction::Submit),
        "x" | "X" => Some(KeyAction::ToggleProposal),
        _ => match key_action(key)? {
            KeyAction::Choose(_) => None,
            other => Some(other),
        },
    }
}

/// The 3-position track of an attribute: which stop (left, equal, right) is nearest to `x`
/// on a track from `left` to `left + width`.
pub fn track_choice(x: f64, left: f64, width: f64) -> Choice {
    let f = if width > 0.0 { (x - left) / width } else { 0.5 };
    if f < 1.0 / 3.0 {
        Choice::Left
    } else if f < 2.0 / 3.0 {
        Choice::Equal
    } else {
        Choice::Right
    }
}

/// Minimum travel, in CSS pixels, for a pointer gesture to count as a swipe.
pub const SWIPE_MIN: f64 = 60.0;

/// Reads a pointer gesture from its start to its end (`dx`, `dy` in CSS pixels, y down).
/// Swipe toward the better side: left means the left segment, right the right one; a downward
/// swipe means equal. Short or upward gestures are taps and choose nothing.
pub fn classify_swipe(dx: f64, dy: f64) -> Option<Choice> {
    if dx.abs() >= SWIPE_MIN && dx.abs() > dy.abs() {
        Some(if dx < 0.0 {
            Choice::Left
        } else {
            Choice::Right
        })
    } else if dy >= SWIPE_MIN && dy > dx.abs() {
        Some(Choice::Equal)
    } else {
        None
    }
}

/// Whether keys typed in an element with this tag (and `type`, for inputs) belong to that element
/// rather than to the page's shortcuts: text entry and selects. Inputs that take no typing (the
/// scrub range, the loop checkbox, buttons) keep the shortcuts working after being clicked; on the
/// range the arrow keys choose rather than nudge, since choosing is what the page is for.
pub fn keys_belong_to(tag: &str, input_type: Option<&str>, editable: bool) -> bool {
    if editable {
        return true;
    }
    match tag.to_ascii_lowercase().as_str() {
        "input" => !input_type.is_some_and(|t| {
            matches!(
                t.to_ascii_lowercase().as_str(),
                "range" | "checkbox" | "radio" | "button" | "submit" | "reset" | "color"
            )
        }),
        "select" | "textarea" => true,
        _ => false,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn labels() {
        assert_eq!(Choice::Left.label().to_string(), "[1,0]");
        assert_eq!(Choice::Right.label().to_string(), "[0,1]");
        assert_eq!(Choice::Equal.label().to_string(), "[0.5,0.5]");
    }

    #[test]
    fn keys() {
        assert_eq!(
            key_action("ArrowLeft"),
            Some(KeyAction::Choose(Choice::Left))
        );
        assert_eq!(key_action("1"), Some(KeyAction::Choose(Choice::Left)));
        assert_eq!(key_action(" "), Some(KeyAction::Choose(Choice::Equal)));
        assert_eq!(key_action("2"), Some(KeyAction::Choose(Choice::Equal)));
        assert_eq!(
            key_action("ArrowDown"),
            Some(KeyAction::Choose(Choice::Equal))
        );
        assert_eq!(key_action("3"), Some(KeyAction::Choose(Choice::Right)));
        assert_eq!(
            key_action("ArrowRight"),
            Some(KeyAction::Choose(Choice::Right))
        );
        assert_eq!(key_action("p"), Some(KeyAction::TogglePlay));
        assert_eq!(key_action(","), Some(KeyAction::StepBack));
        assert_eq!(key_action("."), Some(KeyAction::StepForward));
        assert_eq!(key_action("s"), Some(KeyAction::Skip));
        assert_eq!(key_action("ArrowUp"), None);
        assert_eq!(key_action("Enter"), None);
    }

    #[test]
    fn rating_keys() {
        assert_eq!(rating_key_action("1", 3), Some(KeyAction::Rate(0)));
        assert_eq!(rating_key_action("3", 3), Some(KeyAction::Rate(2)));
        assert_eq!(rating_key_action("4", 3), None);
        assert_eq!(rating_key_action("0", 3), None);
        assert_eq!(rating_key_action("ArrowLeft", 3), None);
        assert_eq!(rating_key_action(" ", 3), None);
        assert_eq!(rating_key_action("p", 3), Some(KeyAction::TogglePlay));
        assert_eq!(rating_key_action("s", 5), Some(KeyAction::Skip));
        assert_eq!(Answer::Rating(2).label().to_string(), "2");
        assert_eq!(Answer::Choice(Choice::Left).label().to_string(), "[1,0]");
    }

    #[test]
    fn keypoints() {
        let mut k = Vec::new();
        assert!(add_keypoint(&mut k, 10));
        assert!(add_keypoint(&mut k, 3));
        assert!(!add_keypoint(&mut k, 10));
        assert_eq!(k, vec![3, 10]);
        assert!(remove_keypoint(&mut k, 10));
        assert!(!remove_keypoint(&mut k, 7));
        assert_eq!(Answer::Keypoints(vec![3, 12]).label().to_string(), "[3,12]");
        assert_eq!(keypoint_key_action("K"), Some(KeyAction::Capture));
        assert_eq!(
            keypoint_key_action("Backspace"),
            Some(KeyAction::RemoveHere)
        );
        assert_eq!(keypoint_key_action("Enter"), Some(KeyAction::Submit));
        assert_eq!(keypoint_key_action("."), Some(KeyAction::StepForward));
        assert_eq!(keypoint_key_action("ArrowLeft"), None);
        assert_eq!(keypoint_key_action("1"), None);
    }

    #[test]
    fn attributes() {
        let a = Answer::Attributes(vec![Choice::Right, Choice::Equal]);
        assert_eq!(a.label().to_string(), "[[0,1],[0.5,0.5]]");
        assert_eq!(
            attribute_key_action("1"),
            Some(KeyAction::SetAttribute(Choice::Left))
        );
        assert_eq!(
            attribute_key_action(" "),
            Some(KeyAction::SetAttribute(Choice::Equal))
        );
        assert_eq!(attribute_key_action("ArrowDown"), Some(KeyAction::RowDown));
        assert_eq!(attribute_key_action("Enter"), Some(KeyAction::Submit));
        assert_eq!(attribute_key_action("s"), Some(KeyAction::Skip));
        assert_eq!(track_choice(0.0, 0.0, 300.0), Choice::Left);
        assert_eq!(track_choice(150.0, 0.0, 300.0), Choice::Equal);
        assert_eq!(track_choice(299.0, 0.0, 300.0), Choice::Right);
        assert_eq!(track_choice(-50.0, 0.0, 300.0), Choice::Left);
        assert_eq!(track_choice(900.0, 0.0, 300.0), Choice::Right);
    }

    #[test]
    fn history() {
        let mut h = History::default();
        assert_eq!(h.undo(5), None);
        h.push(1);
        h.push(2);
        assert_eq!(h.undo(3), Some(2));
        assert_eq!(h.undo(2), Some(1));
        assert!(!h.can_undo());
        assert_eq!(h.redo(1), Some(2));
        assert_eq!(h.redo(2), Some(3));
        assert_eq!(h.redo(3), None);
        h.undo(3);
        h.push(9); // a new change after undo forgets the redo
        assert!(!h.can_redo());
        assert_eq!(undo_key("z", true, false), Some(true));
        assert_eq!(undo_key("Z", true, true), Some(false));
        assert_eq!(undo_key("y", true, false), Some(false));
        assert_eq!(undo_key("z", false, false), None);
    }

    #[test]
    fn swipes() {
        assert_eq!(classify_swipe(-80.0, 10.0), Some(Choice::Left));
        assert_eq!(classify_swipe(80.0, -30.0), Some(Choice::Right));
        assert_eq!(classify_swipe(5.0, 90.0), Some(Choice::Equal));
        assert_eq!(classify_swipe(59.0, 0.0), None, "short is a tap");
        assert_eq!(classify_swipe(0.0, -100.0), None, "up means nothing");
        assert_eq!(classify_swipe(70.0, 70.0), None, "diagonal is ambiguous");
        assert_eq!(classify_swipe(-60.0, 0.0), Some(Choice::Left));
    }

    #[test]
    fn focus_rules() {
        assert!(keys_belong_to("INPUT", Some("text"), false));
        assert!(keys_belong_to("input", None, false));
        assert!(!keys_belong_to("INPUT", Some("range"), false));
        assert!(!keys_belong_to("INPUT", Some("checkbox"), false));
        assert!(keys_belong_to("INPUT", Some("password"), false));
        assert!(keys_belong_to("SELECT", None, false));
        assert!(keys_belong_to("TEXTAREA", None, false));
        assert!(keys_belong_to("DIV", None, true));
        assert!(!keys_belong_to("BUTTON", None, false));
        assert!(!keys_belong_to("BODY", None, false));
    }
}
