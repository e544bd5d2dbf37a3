//! The messages: the console's events and the boat's STATUSTEXTs (joined from their chunks by
//! [`crate::statustext`]), newest at the bottom, wrapped at word boundaries under their time,
//! coloured by severity. PageUp / PageDown (or the arrows with the pane focused, Tab) scroll
//! back through them; `s` shows all, warnings and errors, or errors only.

use ratatui::buffer::Buffer;
use ratatui::layout::Rect;
use ratatui::text::{Line, Span};
use ratatui::widgets::{Paragraph, Widget};

use crate::state::App;
use crate::theme;
use crate::view_state::Focus;

/// The log pane.
#[derive(Debug, Clone, Copy)]
pub struct LogPane<'a>(pub &'a App);

/// Width of the time before each message (`mm:ss `).
const TIME_W: usize = 6;

/// `text` cut into lines of at most `width` characters at spaces; a word longer than a line
/// is cut where the line ends.
pub fn wrap(text: &str, width: usize) -> Vec<String> {
    let width = width.max(1);
    let mut lines = Vec::new();
    let mut line = String::new();
    let mut len = 0;
    for word in text.split(' ') {
        let mut word: Vec<char> = word.chars().collect();
        if len > 0 && len + 1 + word.len() <= width {
            line.push(' ');
            line.extend(word.iter());
            len += 1 + word.len();
            continue;
        }
        if len > 0 {
            lines.push(std::mem::take(&mut line));
        }
        while word.len() > width {
            let rest = word.split_off(width);
            lines.push(word.into_iter().collect());
            word = rest;
        }
        len = word.len();
        line = word.into_iter().collect();
    }
    lines.push(line);
    lines
}

impl Widget for LogPane<'_> {
    fn render(self, area: Rect, buf: &mut Buffer) {
        let app = self.0;
        let view = &app.view;
        let shown: Vec<_> = app
            .log
            .iter()
            .filter(|l| view.log_filter.admits(l.level))
            .collect();
        let scroll = view.log_scroll.min(shown.len().saturating_sub(1));
        let mut title = String::from("Messages");
        if let Some(f) = view.log_filter.label() {
            title.push_str(&format!(" [{f}]"));
        }
        if scroll > 0 {
            title.push_str(&format!(" ↓{scroll} newer"));
        }
        let block = super::pane_with(&title, view.focus == Focus::Log);
        let inner = block.inner(area);
        block.render(area, buf);
        let rows = usize::from(inner.height);
        let text_w = usize::from(inner.width).saturating_sub(TIME_W).max(1);
        let mut lines: Vec<Line> = Vec::new();
        for l in shown.iter().rev().skip(scroll) {
            if lines.len() >= rows {
                break;
            }
            let style = theme::level(l.level);
            let mut wrapped = wrap(&l.text, text_w);
            let first = wrapped.remove(0);
            let mut these = vec![Line::from(vec![
                Span::styled(
                    format!("{} ", super::history::clock(l.at.as_secs_f64())),
                    theme::LABEL,
                ),
                Span::styled(first, style),
            ])];
            these.extend(
                wrapped.into_iter().map(|w| {
                    Line::from(vec![Span::raw(" ".repeat(TIME_W)), Span::styled(w, style)])
                }),
            );
            // Newest last: these go before what is already collected.
            these.extend(lines);
            lines = these;
        }
        let skip = lines.len().saturating_sub(rows);
        Paragraph::new(lines.split_off(skip)).render(inner, buf);
    }
}

#[cfg(test)]
mod tests {
    use super::wrap;

    #[test]
    fn lines_break_at_spaces_and_long_words_are_cut() {
        assert_eq!(
            wrap("tack: TackSheetOut success in 12.5 s", 16),
            vec!["tack:", "TackSheetOut", "success in 12.5", "s"]
        );
        assert_eq!(wrap("abcdefghij", 4), vec!["abcd", "efgh", "ij"]);
        assert_eq!(wrap("", 10), vec![""]);
        assert_eq!(wrap("a b", 0), vec!["a", "b"]);
        for w in 1..30 {
            let t = "statistics: /var/lib/windward/selector.json could not be saved";
            let lines = wrap(t, w);
            assert!(
                lines.iter().all(|l| l.chars().count() <= w),
                "{w}: {lines:?}"
            );
            assert_eq!(lines.join(" ").replace(' ', ""), t.replace(' ', ""));
        }
    }
}
