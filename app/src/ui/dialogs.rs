//! Dialogs on top of the console: the key list, the reset confirmation, the parameter editor.

use ratatui::buffer::Buffer;
use ratatui::layout::{Constraint, Layout, Rect};
use ratatui::text::{Line, Span};
use ratatui::widgets::{Block, Borders, Clear, Paragraph, Row, Table, Widget};

use crate::action::KEY_HELP;
use crate::params::{ParamStatus, type_name};
use crate::state::App;
use crate::theme;

fn dialog(title: &str) -> Block<'_> {
    Block::default()
        .borders(Borders::ALL)
        .border_style(theme::KEY)
        .style(theme::DIALOG)
        .title(Span::styled(format!(" {title} "), theme::TITLE))
}

/// The `?` key list.
#[derive(Debug, Clone, Copy)]
pub struct Help;

impl Widget for Help {
    fn render(self, area: Rect, buf: &mut Buffer) {
        let r = super::centred(area, 76, KEY_HELP.len() as u16 + 3);
        Clear.render(r, buf);
        let lines: Vec<Line> = KEY_HELP
            .iter()
            .map(|(k, what)| {
                Line::from(vec![
                    Span::styled(format!(" {k:<16}"), theme::KEY),
                    Span::raw(*what),
                ])
            })
            .chain(std::iter::once(Line::from(Span::styled(
                " any key closes",
                theme::LABEL,
            ))))
            .collect();
        Paragraph::new(lines).block(dialog("Keys")).render(r, buf);
    }
}

/// "Reset the selector's statistics?"
#[derive(Debug, Clone, Copy)]
pub struct ConfirmReset;

impl Widget for ConfirmReset {
    fn render(self, area: Rect, buf: &mut Buffer) {
        let r = super::centred(area, 52, 6);
        Clear.render(r, buf);
        let lines = vec![
            Line::raw(" Forget every procedure's times and counts?"),
            Line::raw(" The selector starts exploring again."),
            Line::raw(""),
            Line::from(vec![
                Span::styled(" y", theme::KEY),
                Span::raw(" / Enter: reset    "),
                Span::styled("any other key", theme::KEY),
                Span::raw(": cancel"),
            ]),
        ];
        Paragraph::new(lines)
            .block(dialog("Reset the selector"))
            .render(r, buf);
    }
}

/// The parameter editor.
#[derive(Debug, Clone, Copy)]
pub struct ParamsDialog<'a>(pub &'a App);

impl Widget for ParamsDialog<'_> {
    fn render(self, area: Rect, buf: &mut Buffer) {
        let p = &self.0.params;
        let r = super::centred(area, 74, area.height.saturating_sub(2).max(8));
        Clear.render(r, buf);
        let title = format!("Parameters {}/{}", p.entries.len(), p.count);
        let block = dialog(&title);
        let inner = block.inner(r);
        block.render(r, buf);
        let [list, about, edit, hint] = Layout::vertical([
            Constraint::Min(3),
            Constraint::Length(1),
            Constraint::Length(1),
            Constraint::Length(1),
        ])
        .areas(inner);
        // What the selected parameter is, from its declaration.
        if let Some(text) = p.entries.get(p.selected).and_then(|e| e.about()) {
            Paragraph::new(Span::styled(format!(" {text}"), theme::LABEL)).render(about, buf);
        }
        if p.entries.is_empty() {
            Paragraph::new(Span::styled(
                " waiting for PARAM_VALUE (r asks again)",
                theme::LABEL,
            ))
            .render(list, buf);
        } else {
            let visible = usize::from(list.height.saturating_sub(1)).max(1);
            let first = p.selected.saturating_sub(visible - 1);
            let rows = p
                .entries
                .iter()
                .enumerate()
                .skip(first)
                .take(visible)
                .map(|(i, e)| {
                    let range = e
                        .known_range()
                        .map_or(String::new(), |(lo, hi)| format!("[{lo}, {hi}]"));
                    let (status, st) = match e.status {
                        ParamStatus::Idle => (String::new(), theme::TEXT),
                        ParamStatus::Pending { requested, .. } => {
                            (format!("sent {requested}"), theme::WARN)
                        }
                        ParamStatus::Accepted => ("accepted".into(), theme::GOOD),
                        ParamStatus::Refused { requested } => {
                            (format!("REFUSED {requested}"), theme::BAD)
                        }
                        ParamStatus::Unanswered { requested } => {
                            (format!("no answer {requested}"), theme::BAD)
                        }
                    };
                    let row = Row::new(vec![
                        Span::raw(e.name.clone()),
                        Span::raw(crate::state::format_value(e.value, e.ty)),
                        Span::raw(type_name(e.ty)),
                        Span::raw(range),
                        Span::styled(status, st),
                    ]);
                    if i == p.selected {
                        row.style(theme::SELECTED)
                    } else {
                        row
                    }
                });
            let widths = [
                Constraint::Length(16),
                Constraint::Length(10),
                Constraint::Length(4),
                Constraint::Length(13),
                Constraint::Min(10),
            ];
            let header =
                Row::new(["name", "value", "type", "range", "last set"]).style(theme::HEADER);
            Widget::render(Table::new(rows, widths).header(header), list, buf);
        }
        let edit_line = match (&p.editing, &p.error) {
            (Some(t), Some(err)) => Line::from(vec![
                Span::styled(format!(" = {t}_  "), theme::KEY),
                Span::styled(err.clone(), theme::BAD),
            ]),
            (Some(t), None) => Line::from(Span::styled(format!(" = {t}_"), theme::KEY)),
            (None, _) => Line::raw(""),
        };
        Paragraph::new(edit_line).render(edit, buf);
        let h = if p.editing.is_some() {
            " Enter send  Esc cancel"
        } else {
            " j k select  Enter edit  r reload  Esc close"
        };
        Paragraph::new(Span::styled(h, theme::LABEL)).render(hint, buf);
    }
}
