//! Text from outside (a file's bytes echoed in an error, a path, a name) made safe to print on
//! a terminal.
//!
//! A configuration file that fails to parse is quoted back by the TOML reader; a crafted file
//! could then set the terminal's title (`ESC ] 0 ; title BEL`), clear the screen (`ESC [ 2 J`)
//! or move the cursor over earlier lines (`CR`). [`escape_control`] writes every control
//! character (C0, DEL and C1, which covers ESC and the 8-bit CSI) and the Unicode direction
//! overrides as a visible escape such as `\x1b` or `\u{202e}`, keeping newlines and tabs, so
//! the message stays readable and nothing in it is obeyed by the terminal.

use std::fmt::Write;

/// Whether `c` is printed as an escape by [`escape_control`]: a control character other than
/// newline and tab, or a Unicode bidirectional override or isolate (which reorder what is
/// shown).
pub fn is_unsafe_char(c: char) -> bool {
    (c.is_control() && c != '\n' && c != '\t')
        || matches!(c, '\u{200e}' | '\u{200f}' | '\u{202a}'..='\u{202e}' | '\u{2066}'..='\u{2069}')
}

/// `text` with every character for which [`is_unsafe_char`] holds written as `\xHH` (below
/// U+0080) or `\u{H..}`; a backslash that would make an escape ambiguous is not doubled, as
/// the result is for a human to read, not to parse back.
pub fn escape_control(text: &str) -> String {
    if !text.chars().any(is_unsafe_char) {
        return text.to_string();
    }
    let mut out = String::with_capacity(text.len() + 16);
    for c in text.chars() {
        if !is_unsafe_char(c) {
            out.push(c);
        } else if (c as u32) < 0x80 {
            let _ = write!(out, "\\x{:02x}", c as u32);
        } else {
            let _ = write!(out, "\\u{{{:x}}}", c as u32);
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    #[test]
    fn terminal_escapes_are_made_visible() {
        let title = "\u{1b}]0;pwned\u{7}";
        let clear = "\u{1b}[2J\u{1b}[H";
        let e = escape_control(&format!("x.toml: line 3: {title}{clear}"));
        assert_eq!(e, "x.toml: line 3: \\x1b]0;pwned\\x07\\x1b[2J\\x1b[H");
        // The 8-bit CSI, a carriage return, DEL and a right-to-left override.
        assert_eq!(
            escape_control("a\u{9b}2Jb\rc\u{7f}d\u{202e}e"),
            "a\\u{9b}2Jb\\x0dc\\x7fd\\u{202e}e"
        );
    }

    #[test]
    fn ordinary_text_is_unchanged() {
        for s in [
            "",
            "boat.toml: tack.exploration: must be within [0, 1], got 1.5",
            "bad.toml: invalid mission:\n  tasks[2].waypoint: unknown\n\tnext",
            "Île d'Yeu, 47° N, ünïcödé, 帆船",
        ] {
            assert_eq!(escape_control(s), s);
        }
    }

    proptest! {
        #[test]
        fn nothing_unsafe_survives(s in any::<String>()) {
            let e = escape_control(&s);
            prop_assert!(!e.chars().any(is_unsafe_char), "{:?}", e);
            // Every safe character passes through, in order.
            let mut rest = e.chars();
            for c in s.chars().filter(|c| !is_unsafe_char(*c)) {
                prop_assert!(rest.any(|r| r == c), "{:?} lost from {:?}", c, e);
            }
        }
    }
}
