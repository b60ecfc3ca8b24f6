//! The key table: one list drives dispatch, the help overlay, the footer's
//! key hints and the README's table (a test checks it), so they never
//! disagree.

use ratatui::crossterm::event::{KeyCode, KeyEvent, KeyModifiers};

/// Everything a key can ask for on the main screen.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Action {
    /// Next step.
    Next,
    /// Previous step.
    Prev,
    /// Down the focused list (the timeline's next step; the state panel's
    /// next orientation to follow).
    Down,
    /// Up the focused list.
    Up,
    /// A page down the timeline.
    PageDown,
    /// A page up the timeline.
    PageUp,
    /// First step.
    First,
    /// Last step.
    Last,
    /// A digit of a step number to jump to.
    Digit(u8),
    /// Jump to the step number typed.
    Jump,
    /// Move the focus between the timeline and the state panel.
    Focus,
    /// Play or pause the animation.
    PlayPause,
    /// Play slower.
    Slower,
    /// Play faster.
    Faster,
    /// Back a tenth of the step's motion.
    ScrubBack,
    /// On a tenth of the step's motion.
    ScrubOn,
    /// Jump to the step where the plan breaks (or the next breakpoint).
    RunToBreak,
    /// The next step with a warning or the break.
    NextWarning,
    /// The previous one.
    PrevWarning,
    /// Open the breakpoints.
    Breakpoints,
    /// Next push-range preset, replan.
    NextPreset,
    /// Previous push-range preset, replan.
    PrevPreset,
    /// Minimum range width + 1°, replan.
    WiderMin,
    /// Minimum range width - 1°, replan.
    NarrowerMin,
    /// Plan again.
    Replan,
    /// Leave the saved plan for an exploration, or go back to it.
    Explore,
    /// Save the plan.
    Save,
    /// Show the message log.
    Log,
    /// Show or hide the stable-push view.
    PushView,
    /// Show the next possible orientation in the stable-push view.
    NextCase,
    /// Show or hide the design view.
    DesignView,
    /// Use the design view's fastest design: its machine, a new plan, the
    /// stable-push view on what binds its belt.
    UseDesign,
    /// Show or hide a physics trial over the plan's prediction.
    Trial,
    /// The next physics trial.
    NextTrial,
    /// Show or hide the help.
    Help,
    /// Cancel: close, stop planning, drop the selection.
    Escape,
    /// Quit.
    Quit,
}

/// Where a key's hint appears in the footer.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Hint {
    /// Planning a part.
    Plan,
    /// Debugging a saved plan.
    Debug,
    /// Exploring beside a saved plan.
    Explore,
    /// The stable-push view.
    PushView,
    /// The design view.
    DesignView,
    /// While planning.
    Planning,
}

/// One binding: the keys, how the help shows them, what they do.
pub struct Binding {
    /// Keys (code and required modifiers).
    pub keys: &'static [(KeyCode, KeyModifiers)],
    /// The keys as the help overlay shows them.
    pub label: &'static str,
    /// What it does, for the help overlay and the README.
    pub help: &'static str,
    /// The action.
    pub action: Action,
    /// The footer's short hint, and the modes it appears in.
    pub hint: (&'static str, &'static [Hint]),
}

const NONE: KeyModifiers = KeyModifiers::NONE;
const SHIFT: KeyModifiers = KeyModifiers::SHIFT;

/// The key table.
pub const KEYS: &[Binding] = &[
    Binding {
        keys: &[(KeyCode::Right, NONE), (KeyCode::Char('l'), NONE)],
        label: "→ l",
        help: "next step",
        action: Action::Next,
        hint: ("→ step", &[Hint::Plan]),
    },
    Binding {
        keys: &[(KeyCode::Left, NONE), (KeyCode::Char('h'), NONE)],
        label: "← h",
        help: "previous step",
        action: Action::Prev,
        hint: ("", &[]),
    },
    Binding {
        keys: &[(KeyCode::Down, NONE), (KeyCode::Char('j'), NONE)],
        label: "↓ j",
        help: "down the focused panel: next step, or in the state panel the next orientation to follow",
        action: Action::Down,
        hint: ("", &[]),
    },
    Binding {
        keys: &[(KeyCode::Up, NONE), (KeyCode::Char('k'), NONE)],
        label: "↑ k",
        help: "up the focused panel",
        action: Action::Up,
        hint: ("", &[]),
    },
    Binding {
        keys: &[(KeyCode::PageDown, NONE)],
        label: "PgDn",
        help: "a page down the timeline",
        action: Action::PageDown,
        hint: ("", &[]),
    },
    Binding {
        keys: &[(KeyCode::PageUp, NONE)],
        label: "PgUp",
        help: "a page up the timeline",
        action: Action::PageUp,
        hint: ("", &[]),
    },
    Binding {
        keys: &[(KeyCode::Home, NONE), (KeyCode::Char('g'), NONE)],
        label: "Home g",
        help: "first step",
        action: Action::First,
        hint: ("", &[]),
    },
    Binding {
        keys: &[
            (KeyCode::End, NONE),
            (KeyCode::Char('G'), NONE),
            (KeyCode::Char('G'), SHIFT),
        ],
        label: "End G",
        help: "last step",
        action: Action::Last,
        hint: ("", &[]),
    },
    Binding {
        keys: &[],
        label: "0-9 Enter",
        help: "jump to step N (type the number, then Enter)",
        action: Action::Jump,
        hint: ("", &[]),
    },
    Binding {
        keys: &[(KeyCode::Tab, NONE)],
        label: "Tab",
        help: "focus the timeline or the state panel",
        action: Action::Focus,
        hint: ("Tab focus", &[Hint::Debug]),
    },
    Binding {
        keys: &[(KeyCode::Char(' '), NONE)],
        label: "space",
        help: "play / pause (stops at breakpoints)",
        action: Action::PlayPause,
        hint: ("space play", &[Hint::Plan, Hint::Explore]),
    },
    Binding {
        keys: &[(KeyCode::Char('<'), NONE), (KeyCode::Char('<'), SHIFT)],
        label: "<",
        help: "play slower",
        action: Action::Slower,
        hint: ("", &[]),
    },
    Binding {
        keys: &[(KeyCode::Char('>'), NONE), (KeyCode::Char('>'), SHIFT)],
        label: ">",
        help: "play faster",
        action: Action::Faster,
        hint: ("", &[]),
    },
    Binding {
        keys: &[(KeyCode::Char(','), NONE)],
        label: ",",
        help: "scrub back a tenth of the step's motion",
        action: Action::ScrubBack,
        hint: ("", &[]),
    },
    Binding {
        keys: &[(KeyCode::Char('.'), NONE)],
        label: ".",
        help: "scrub on a tenth of the step's motion",
        action: Action::ScrubOn,
        hint: ("", &[]),
    },
    Binding {
        keys: &[(KeyCode::Char('c'), NONE)],
        label: "c",
        help: "run to the break: the step where the plan breaks, or the next breakpoint",
        action: Action::RunToBreak,
        hint: ("c to break", &[Hint::Debug]),
    },
    Binding {
        keys: &[(KeyCode::Char('n'), NONE)],
        label: "n",
        help: "next warning or break",
        action: Action::NextWarning,
        hint: ("n next !", &[Hint::Debug]),
    },
    Binding {
        keys: &[(KeyCode::Char('N'), NONE), (KeyCode::Char('N'), SHIFT)],
        label: "N",
        help: "previous warning or break",
        action: Action::PrevWarning,
        hint: ("", &[]),
    },
    Binding {
        keys: &[(KeyCode::Char('b'), NONE)],
        label: "b",
        help: "breakpoints: stop playing where the set does not shrink, a push is not stable, a tilt is near its limit, a range is narrow",
        action: Action::Breakpoints,
        hint: ("b breakpoints", &[Hint::Debug]),
    },
    Binding {
        keys: &[(KeyCode::Char('p'), NONE)],
        label: "p",
        help: "next push-range preset (full, half, right, left), replan (beside a saved plan: explore)",
        action: Action::NextPreset,
        hint: ("p range", &[Hint::Plan, Hint::Explore]),
    },
    Binding {
        keys: &[(KeyCode::Char('P'), NONE), (KeyCode::Char('P'), SHIFT)],
        label: "P",
        help: "previous push-range preset, replan",
        action: Action::PrevPreset,
        hint: ("", &[]),
    },
    Binding {
        keys: &[
            (KeyCode::Char('+'), NONE),
            (KeyCode::Char('='), NONE),
            (KeyCode::Char('+'), SHIFT),
        ],
        label: "+",
        help: "minimum range width +1°, replan",
        action: Action::WiderMin,
        hint: ("+/- min", &[Hint::Plan, Hint::Explore]),
    },
    Binding {
        keys: &[(KeyCode::Char('-'), NONE)],
        label: "-",
        help: "minimum range width -1°, replan",
        action: Action::NarrowerMin,
        hint: ("", &[]),
    },
    Binding {
        keys: &[(KeyCode::Char('r'), NONE)],
        label: "r",
        help: "plan again (after a cancel)",
        action: Action::Replan,
        hint: ("", &[]),
    },
    Binding {
        keys: &[(KeyCode::Char('e'), NONE)],
        label: "e",
        help: "explore beside the saved plan (its options, then p P + - change them), or back to the saved plan",
        action: Action::Explore,
        hint: ("e explore/back", &[Hint::Debug, Hint::Explore]),
    },
    Binding {
        keys: &[(KeyCode::Char('s'), NONE)],
        label: "s",
        help: "save the plan to the part's plans/ folder (asks before replacing a file)",
        action: Action::Save,
        hint: ("s save", &[Hint::Plan, Hint::Explore]),
    },
    Binding {
        keys: &[(KeyCode::Char('L'), NONE), (KeyCode::Char('L'), SHIFT)],
        label: "L",
        help: "message log: every message and error since the start",
        action: Action::Log,
        hint: ("L log", &[Hint::Planning]),
    },
    Binding {
        keys: &[(KeyCode::Char('v'), NONE)],
        label: "v",
        help: "stable-push view: V_stable and the rotation centers of this stage's push",
        action: Action::PushView,
        hint: ("v close", &[Hint::PushView]),
    },
    Binding {
        keys: &[(KeyCode::Char('o'), NONE)],
        label: "o",
        help: "stable-push view: next possible orientation",
        action: Action::NextCase,
        hint: ("o next orientation", &[Hint::PushView]),
    },
    Binding {
        keys: &[(KeyCode::Char('D'), NONE), (KeyCode::Char('D'), SHIFT)],
        label: "D",
        help: "design view: the machines (fence, pivot, push speed, fastest stable belt) that feed this part, parts per minute against fence length, the front highlighted",
        action: Action::DesignView,
        hint: ("D close", &[Hint::DesignView]),
    },
    Binding {
        keys: &[(KeyCode::Char('u'), NONE)],
        label: "u",
        help: "design view: use its fastest design (its fence, pivot, push speed, belt and tilt cap become the options, the part is planned on it) and open the stable-push view on the push or tilt return that sets its belt",
        action: Action::UseDesign,
        hint: ("u use it", &[Hint::DesignView]),
    },
    Binding {
        keys: &[(KeyCode::Char('t'), NONE)],
        label: "t",
        help: "physics trial: the part as the rigid-body simulation moves it, over the plan's prediction (dimmed), the first step where they differ marked ≠; t again hides it",
        action: Action::Trial,
        hint: ("t trial", &[Hint::Debug]),
    },
    Binding {
        keys: &[(KeyCode::Char('T'), NONE), (KeyCode::Char('T'), SHIFT)],
        label: "T",
        help: "the next physics trial (another start, as simulate --model physics runs them)",
        action: Action::NextTrial,
        hint: ("", &[]),
    },
    Binding {
        keys: &[
            (KeyCode::Char('?'), NONE),
            (KeyCode::Char('?'), SHIFT),
            (KeyCode::F(1), NONE),
        ],
        label: "? F1",
        help: "help: keys and symbols",
        action: Action::Help,
        hint: (
            "? help",
            &[
                Hint::Plan,
                Hint::Debug,
                Hint::Explore,
                Hint::PushView,
                Hint::DesignView,
                Hint::Planning,
            ],
        ),
    },
    Binding {
        keys: &[(KeyCode::Esc, NONE)],
        label: "Esc",
        help: "close what is open, cancel planning, stop following an orientation",
        action: Action::Escape,
        hint: ("Esc cancel", &[Hint::Planning]),
    },
    Binding {
        keys: &[
            (KeyCode::Char('q'), NONE),
            (KeyCode::Char('c'), KeyModifiers::CONTROL),
        ],
        label: "q Ctrl-C",
        help: "quit",
        action: Action::Quit,
        hint: ("q quit", &[Hint::Planning]),
    },
];

/// The action bound to a key press on the main screen, if any.
pub fn action_for(key: &KeyEvent) -> Option<Action> {
    if let KeyCode::Char(c) = key.code
        && c.is_ascii_digit()
        && key.modifiers == NONE
    {
        return Some(Action::Digit(c as u8 - b'0'));
    }
    if key.code == KeyCode::Enter && key.modifiers == NONE {
        return Some(Action::Jump);
    }
    KEYS.iter()
        .find(|b| {
            b.keys
                .iter()
                .any(|(c, m)| *c == key.code && key.modifiers == *m)
        })
        .map(|b| b.action)
}

/// The footer's hints for a mode, in table order.
pub fn hints(mode: Hint) -> Vec<&'static str> {
    KEYS.iter()
        .filter(|b| b.hint.1.contains(&mode))
        .map(|b| b.hint.0)
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_key_maps_to_its_own_action_only() {
        for b in KEYS {
            for (c, m) in b.keys {
                assert_eq!(
                    action_for(&KeyEvent::new(*c, *m)),
                    Some(b.action),
                    "{}",
                    b.label
                );
            }
        }
        assert_eq!(action_for(&KeyEvent::new(KeyCode::Char('z'), NONE)), None);
        assert_eq!(
            action_for(&KeyEvent::new(KeyCode::Char('7'), NONE)),
            Some(Action::Digit(7))
        );
    }

    #[test]
    fn every_mode_has_a_few_hints_and_help() {
        for m in [
            Hint::Plan,
            Hint::Debug,
            Hint::Explore,
            Hint::PushView,
            Hint::DesignView,
            Hint::Planning,
        ] {
            let h = hints(m);
            assert!((2..=7).contains(&h.len()), "{m:?}: {h:?}");
            assert!(h.contains(&"? help"), "{m:?}");
        }
    }
}
