//! Keys to [`Action`]s: a pure function of the key and the input mode, so it is tested without a
//! terminal.

use ratatui::crossterm::event::{KeyCode, KeyEvent, KeyEventKind, KeyModifiers};

use crate::view_state::ViewAction;

/// What the operator asked for.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Action {
    /// Leave the console (asks first while the console steers).
    Quit,
    /// Quit after handing the boat back to AUTO.
    QuitHandBack,
    /// Quit leaving the boat in MANUAL with the rudder centred.
    QuitStayManual,
    /// Show or hide the key list.
    ToggleHelp,
    /// Close the dialog or overlay on top.
    Close,
    /// Take over (MANUAL by the console) or hand back (AUTO).
    ToggleTakeover,
    /// Switch the boat to HOLD.
    Hold,
    /// Switch the boat to AUTO.
    Auto,
    /// Rudder one step: -1 to port, +1 to starboard.
    Rudder(i8),
    /// Sheet one step: -1 in, +1 out.
    Sheet(i8),
    /// Centre the rudder.
    Centre,
    /// Order a tack now.
    TackNow,
    /// Start a `g` + digit jump.
    GotoPrefix,
    /// Jump to task n, counted from 1 as the console shows tasks.
    GotoTask(u16),
    /// Jump to the previous task.
    PrevTask,
    /// Jump to the next task.
    NextTask,
    /// Ask to restart the mission from its first task (opens a confirmation).
    AskRestartMission,
    /// Ask to reset the selector's statistics (opens a confirmation).
    AskResetSelector,
    /// Ask to upload the mission file of `--upload` (opens a confirmation).
    AskUpload,
    /// Confirm the dialog.
    Confirm,
    /// Open the parameter editor.
    OpenParams,
    /// Ask the boat for its parameter list again.
    RefreshParams,
    /// Select the previous parameter.
    ParamUp,
    /// Select the next parameter.
    ParamDown,
    /// Edit the selected parameter.
    ParamEdit,
    /// A character typed (a value, the filter, a path).
    Input(char),
    /// Erase the last character typed.
    Backspace,
    /// Send the value being edited, end the filter, take the path, or send the differences
    /// shown.
    Submit,
    /// Start typing the parameter filter.
    ParamFilter,
    /// The next of the parameter's named values.
    NextChoice,
    /// Save the boat's parameters to a file (asks for its path).
    ParamSave,
    /// Load a parameter set from a file and compare it with the boat's (asks for its path).
    ParamLoad,
    /// Compare the boat's parameters with the declared defaults.
    ParamDefaults,
    /// Switch the side pane between the map and the charts (compact layout).
    ToggleView,
    /// Change how the screen is looked at (zoom, pan, focus, scroll, filter): nothing is sent.
    View(ViewAction),
}

impl Action {
    /// Whether the parameter editor handles it while open.
    pub fn edits_params(self) -> bool {
        matches!(
            self,
            Self::ParamUp
                | Self::ParamDown
                | Self::ParamEdit
                | Self::ParamFilter
                | Self::ParamSave
                | Self::ParamLoad
                | Self::ParamDefaults
                | Self::NextChoice
                | Self::Input(_)
                | Self::Backspace
                | Self::Submit
                | Self::Close
        )
    }
}

/// Which keys mean what, by what is on screen.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum InputMode {
    /// The console itself.
    Normal,
    /// After `g`: a digit.
    Goto,
    /// The key list.
    Help,
    /// A yes / no question.
    Confirm,
    /// Quitting while the console steers: hand back, stay manual, or cancel.
    ConfirmQuit,
    /// The parameter list.
    Params,
    /// Typing a parameter value.
    ParamEdit,
    /// The map has the keys (Tab): arrows and hjkl pan.
    Map,
    /// The messages have the keys (Tab): arrows and jk scroll.
    Log,
    /// Typing the parameter filter or a file's path.
    ParamText,
    /// Differences between the boat's parameters and a set on show.
    ParamDiff,
}

/// The action of a key press in a mode, None for keys that mean nothing there.
pub fn key_to_action(mode: InputMode, key: KeyEvent) -> Option<Action> {
    if key.kind == KeyEventKind::Release {
        return None;
    }
    if key.modifiers.contains(KeyModifiers::CONTROL) && key.code == KeyCode::Char('c') {
        return Some(Action::Quit);
    }
    use Action as A;
    use KeyCode as K;
    use ViewAction as V;
    match mode {
        InputMode::Map => {
            let pan = |east, north| Some(A::View(V::Pan { east, north }));
            match key.code {
                K::Left | K::Char('h') => pan(-1, 0),
                K::Right | K::Char('l') => pan(1, 0),
                K::Up | K::Char('k') => pan(0, 1),
                K::Down | K::Char('j') => pan(0, -1),
                K::Char('0') => Some(A::View(V::FitMap)),
                K::Esc => Some(A::View(V::Unfocus)),
                _ => key_to_action(InputMode::Normal, key),
            }
        }
        InputMode::Log => match key.code {
            K::Up | K::Char('k') => Some(A::View(V::Scroll(1))),
            K::Down | K::Char('j') => Some(A::View(V::Scroll(-1))),
            K::Home => Some(A::View(V::Oldest)),
            K::End => Some(A::View(V::Newest)),
            K::Esc => Some(A::View(V::Unfocus)),
            _ => key_to_action(InputMode::Normal, key),
        },
        InputMode::Normal => Some(match key.code {
            K::Char('q') => A::Quit,
            K::Char('?') => A::ToggleHelp,
            K::Esc => A::Close,
            K::Char('m') => A::ToggleTakeover,
            K::Char('o') => A::Hold,
            K::Char('a') => A::Auto,
            K::Left | K::Char('h') => A::Rudder(-1),
            K::Right | K::Char('l') => A::Rudder(1),
            K::Up | K::Char('k') => A::Sheet(-1),
            K::Down | K::Char('j') => A::Sheet(1),
            K::Char('c') => A::Centre,
            K::Char('t') => A::TackNow,
            K::Char('g') => A::GotoPrefix,
            K::Char('[') => A::PrevTask,
            K::Char(']') => A::NextTask,
            K::Char('r') => A::AskRestartMission,
            K::Char('R') => A::AskResetSelector,
            K::Char('U') => A::AskUpload,
            K::Char('p') => A::OpenParams,
            K::Char('v') => A::ToggleView,
            K::Tab => A::View(V::CycleFocus),
            K::Char('+') | K::Char('=') => A::View(V::ZoomIn),
            K::Char('-') => A::View(V::ZoomOut),
            K::Char('f') => A::View(V::ToggleFollow),
            K::PageUp => A::View(V::Page(1)),
            K::PageDown => A::View(V::Page(-1)),
            K::Char('s') => A::View(V::CycleFilter),
            _ => return None,
        }),
        InputMode::Goto => match key.code {
            K::Char(c @ '1'..='9') => Some(A::GotoTask(u16::from(c as u8 - b'0'))),
            _ => Some(A::Close),
        },
        InputMode::Help => match key.code {
            K::Char('q') => Some(A::Quit),
            _ => Some(A::Close),
        },
        InputMode::Confirm => match key.code {
            K::Char('y') | K::Char('Y') | K::Enter => Some(A::Confirm),
            _ => Some(A::Close),
        },
        InputMode::ConfirmQuit => match key.code {
            K::Char('a') | K::Char('A') => Some(A::QuitHandBack),
            K::Char('m') | K::Char('M') => Some(A::QuitStayManual),
            _ => Some(A::Close),
        },
        InputMode::Params => Some(match key.code {
            K::Esc | K::Char('p') => A::Close,
            K::Char('q') => A::Quit,
            K::Up | K::Char('k') => A::ParamUp,
            K::Down | K::Char('j') => A::ParamDown,
            K::Enter | K::Char('e') => A::ParamEdit,
            K::Char('r') => A::RefreshParams,
            K::Char('/') => A::ParamFilter,
            K::Char('w') => A::ParamSave,
            K::Char('l') => A::ParamLoad,
            K::Char('d') => A::ParamDefaults,
            K::Char('?') => A::ToggleHelp,
            _ => return None,
        }),
        // Every character reaches the editor, which refuses what is not part of a number
        // with a message (nothing is dropped silently).
        InputMode::ParamEdit | InputMode::ParamText => Some(match key.code {
            K::Esc => A::Close,
            K::Enter => A::Submit,
            K::Backspace => A::Backspace,
            K::Tab if mode == InputMode::ParamEdit => A::NextChoice,
            K::Char(c) => A::Input(c),
            _ => return None,
        }),
        InputMode::ParamDiff => match key.code {
            K::Enter | K::Char('y') => Some(A::Submit),
            _ => Some(A::Close),
        },
    }
}

/// Every key, for the `?` list: (keys, what they do).
pub const KEY_HELP: &[(&str, &str)] = &[
    ("m", "take over (MANUAL by the console) / hand back (AUTO)"),
    ("h l  Left Right", "rudder to port / starboard (manual)"),
    ("k j  Up Down", "sheet in / out (manual)"),
    ("c", "centre the rudder"),
    ("t", "tack now"),
    ("g 1-9", "jump to task n (tasks count from 1)"),
    ("[ ]", "previous / next task"),
    ("r", "restart the mission (asks first)"),
    ("a  o", "mode AUTO / HOLD"),
    (
        "p",
        "parameters: j k select, Enter edit, Tab named values, / filter,",
    ),
    (
        "",
        "  w save, l load and compare a file, d compare with defaults, r reload",
    ),
    ("R", "reset the selector's statistics (asks first)"),
    ("U", "upload the mission file of --upload (asks first)"),
    ("v", "map / charts (compact layout)"),
    ("Tab", "keys to the map, then the messages, then back (Esc)"),
    ("+ -  f", "map zoom in / out, follow the boat on / off"),
    (
        "h j k l  0",
        "map focused: pan, 0 fits the mission (not while steering)",
    ),
    (
        "PgUp PgDn  s",
        "messages: older / newer page, severity filter",
    ),
    ("?", "this list"),
    ("Esc", "close a dialog"),
    (
        "q  Ctrl-C",
        "quit (while steering: asks to hand back or stay manual)",
    ),
];

#[cfg(test)]
mod tests {
    use super::*;

    fn k(c: KeyCode) -> KeyEvent {
        KeyEvent::new(c, KeyModifiers::NONE)
    }

    /// Each `(mode, key, action)`: the key in that mode gives that action.
    fn expect(cases: &[(InputMode, KeyCode, Option<Action>)]) {
        for &(mode, code, want) in cases {
            assert_eq!(key_to_action(mode, k(code)), want, "{mode:?} {code:?}");
        }
    }

    #[test]
    fn normal_keys() {
        use KeyCode::{Char, Left, Up};
        let n = InputMode::Normal;
        expect(&[
            (n, Char('q'), Some(Action::Quit)),
            (n, Char('m'), Some(Action::ToggleTakeover)),
            (n, Left, Some(Action::Rudder(-1))),
            (n, Char('l'), Some(Action::Rudder(1))),
            (n, Char('j'), Some(Action::Sheet(1))),
            (n, Up, Some(Action::Sheet(-1))),
            (n, Char('R'), Some(Action::AskResetSelector)),
            (n, Char('Z'), None),
        ]);
        let ctrl_c = KeyEvent::new(KeyCode::Char('c'), KeyModifiers::CONTROL);
        assert_eq!(key_to_action(n, ctrl_c), Some(Action::Quit));
    }

    #[test]
    fn modal_keys() {
        use InputMode::{Confirm, ConfirmQuit, Goto, ParamEdit, Params};
        use KeyCode::{Char, Enter, Esc, Tab};
        expect(&[
            (Goto, Char('3'), Some(Action::GotoTask(3))),
            (Goto, Char('x'), Some(Action::Close)),
            (Confirm, Char('y'), Some(Action::Confirm)),
            (Confirm, Char('n'), Some(Action::Close)),
            (ParamEdit, Char('4'), Some(Action::Input('4'))),
            (ParamEdit, Char('q'), Some(Action::Input('q'))),
            (ParamEdit, Tab, Some(Action::NextChoice)),
            (ConfirmQuit, Char('a'), Some(Action::QuitHandBack)),
            (ConfirmQuit, Esc, Some(Action::Close)),
            (Goto, Char('0'), Some(Action::Close)),
            (Params, Enter, Some(Action::ParamEdit)),
        ]);
    }

    #[test]
    fn focused_panes_take_the_arrows_and_leave_the_rest() {
        use InputMode::{Log, Map, Normal};
        use KeyCode::{Char, Esc, PageUp, Up};
        let view = |v| Some(Action::View(v));
        expect(&[
            (Map, Char('h'), view(ViewAction::Pan { east: -1, north: 0 })),
            (Map, Up, view(ViewAction::Pan { east: 0, north: 1 })),
            (Map, Char('m'), Some(Action::ToggleTakeover)),
            (Log, Up, view(ViewAction::Scroll(1))),
            (Log, Esc, view(ViewAction::Unfocus)),
            (Normal, Char('+'), view(ViewAction::ZoomIn)),
            (Normal, PageUp, view(ViewAction::Page(1))),
        ]);
    }

    #[test]
    fn releases_are_ignored() {
        let mut e = k(KeyCode::Char('q'));
        e.kind = KeyEventKind::Release;
        assert_eq!(key_to_action(InputMode::Normal, e), None);
    }
}
