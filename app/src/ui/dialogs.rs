//! Dialogs on top of the console: the key list, the reset confirmation, the parameter editor.

use ratatui::buffer::Buffer;
use ratatui::layout::{Constraint, Layout, Rect};
use ratatui::text::{Line, Span};
use ratatui::widgets::{Block, Borders, Clear, Paragraph, Row, Table, Widget};

use crate::action::KEY_HELP;
use crate::param_editor::{FileOp, ParamDiff};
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

/// A yes / no question: its two lines, what yes does, the title.
fn yes_no(area: Rect, buf: &mut Buffer, title: &str, text: [&str; 2], yes: &str) {
    let r = super::centred(area, 52, 6);
    Clear.render(r, buf);
    let lines = vec![
        Line::raw(format!(" {}", text[0])),
        Line::raw(format!(" {}", text[1])),
        Line::raw(""),
        Line::from(vec![
            Span::styled(" y", theme::KEY),
            Span::raw(format!(" / Enter: {yes}    ")),
            Span::styled("any other key", theme::KEY),
            Span::raw(": cancel"),
        ]),
    ];
    Paragraph::new(lines).block(dialog(title)).render(r, buf);
}

/// "Reset the selector's statistics?"
#[derive(Debug, Clone, Copy)]
pub struct ConfirmReset;

impl Widget for ConfirmReset {
    fn render(self, area: Rect, buf: &mut Buffer) {
        yes_no(
            area,
            buf,
            "Reset the selector",
            [
                "Forget every procedure's times and counts?",
                "The selector starts exploring again.",
            ],
            "reset",
        );
    }
}

/// "Restart the mission from its first task?"
#[derive(Debug, Clone, Copy)]
pub struct ConfirmRestart;

impl Widget for ConfirmRestart {
    fn render(self, area: Rect, buf: &mut Buffer) {
        yes_no(
            area,
            buf,
            "Restart the mission",
            [
                "Sail the mission again from task 1?",
                "The task under way is abandoned.",
            ],
            "restart",
        );
    }
}

/// "Upload this mission to the boat?": the file of `--upload`, its name, tasks and marks.
#[derive(Debug, Clone, Copy)]
pub struct ConfirmUpload<'a>(pub &'a App);

impl Widget for ConfirmUpload<'_> {
    fn render(self, area: Rect, buf: &mut Buffer) {
        let Some(up) = &self.0.upload else { return };
        let m = &up.map;
        let marks: Vec<&str> = m.marks.iter().map(|k| k.name.as_str()).collect();
        let mut lines = vec![
            Line::from(vec![
                Span::styled(" mission ", theme::LABEL),
                Span::raw(m.name.clone()),
            ]),
            Line::from(vec![
                Span::styled(" file    ", theme::LABEL),
                Span::raw(up.file.clone()),
            ]),
            Line::from(vec![
                Span::styled(" marks   ", theme::LABEL),
                Span::raw(marks.join(" ")),
            ]),
            Line::from(vec![
                Span::styled(" zone    ", theme::LABEL),
                Span::raw(match &m.zone {
                    Some(z) => format!("{} corners", z.points.len()),
                    None => "none".to_owned(),
                }),
            ]),
            Line::styled(format!(" {} tasks:", m.tasks.len()), theme::LABEL),
        ];
        let shown = usize::from(area.height.saturating_sub(12)).max(1);
        for (i, t) in m.tasks.iter().enumerate().take(shown) {
            let to = t.mark.as_deref().map_or(String::new(), |k| format!(" {k}"));
            let label = t
                .label
                .as_deref()
                .map_or(String::new(), |l| format!(" ({l})"));
            lines.push(Line::raw(format!("  {} {}{to}{label}", i + 1, t.kind)));
        }
        if m.tasks.len() > shown {
            lines.push(Line::raw(format!("  ... {} more", m.tasks.len() - shown)));
        }
        lines.push(Line::raw(" It replaces the mission the boat sails."));
        lines.push(Line::from(vec![
            Span::styled(" y", theme::KEY),
            Span::raw(" / Enter: upload    "),
            Span::styled("any other key", theme::KEY),
            Span::raw(": cancel"),
        ]));
        let r = super::centred(area, 64, lines.len() as u16 + 2);
        Clear.render(r, buf);
        Paragraph::new(lines)
            .block(dialog("Upload the mission"))
            .render(r, buf);
    }
}

/// Quitting while the console steers.
#[derive(Debug, Clone, Copy)]
pub struct ConfirmQuit<'a>(pub &'a App);

impl Widget for ConfirmQuit<'_> {
    fn render(self, area: Rect, buf: &mut Buffer) {
        let r = super::centred(area, 60, 8);
        Clear.render(r, buf);
        let fs = |name: &str| {
            self.0
                .params
                .entries
                .iter()
                .find(|e| e.name == name)
                .map_or("?".to_owned(), |e| e.value_text())
        };
        let lines = vec![
            Line::raw(" The console is steering the boat."),
            Line::from(vec![
                Span::styled(" a", theme::KEY),
                Span::raw("  hand back to AUTO, then quit"),
            ]),
            Line::from(vec![
                Span::styled(" m", theme::KEY),
                Span::raw("  stay MANUAL, rudder centred, then quit"),
            ]),
            Line::raw(format!(
                "    (the boat's GCS failsafe: {} after {} s)",
                fs(contract::params::FS_GCS_ACTION.name),
                fs(contract::params::FS_GCS_TIMEOUT.name)
            )),
            Line::from(vec![
                Span::styled(" any other key", theme::KEY),
                Span::raw("  cancel: go on steering"),
            ]),
        ];
        Paragraph::new(lines)
            .block(dialog("Quit while steering?"))
            .render(r, buf);
    }
}

/// The parameter editor.
#[derive(Debug, Clone, Copy)]
pub struct ParamsDialog<'a>(pub &'a App);

fn status_style(s: &ParamStatus) -> ratatui::style::Style {
    match s {
        ParamStatus::Idle => theme::TEXT,
        ParamStatus::Pending { .. } | ParamStatus::Changed { .. } => theme::WARN,
        ParamStatus::Accepted => theme::GOOD,
        ParamStatus::Refused { .. } | ParamStatus::Unanswered { .. } => theme::BAD,
    }
}

fn diff_rows(d: &ParamDiff, height: usize) -> Table<'_> {
    let v = |x: Option<f32>| x.map_or("-".to_owned(), |v| v.to_string());
    let rows = d.rows.iter().take(height).map(|r| {
        let (note, st) = match &r.sendable {
            Ok(()) => ("will be sent".to_owned(), theme::GOOD),
            Err(why) => (why.clone(), theme::BAD),
        };
        Row::new(vec![
            Span::raw(r.name.clone()),
            Span::raw(v(r.boat)),
            Span::raw(v(r.set)),
            Span::styled(note, st),
        ])
    });
    let widths = [
        Constraint::Length(16),
        Constraint::Length(10),
        Constraint::Length(10),
        Constraint::Min(10),
    ];
    Table::new(rows, widths).header(Row::new(["name", "boat", "set", ""]).style(theme::HEADER))
}

impl Widget for ParamsDialog<'_> {
    fn render(self, area: Rect, buf: &mut Buffer) {
        let p = &self.0.params;
        let r = super::centred(area, 78, area.height.saturating_sub(2).max(8));
        Clear.render(r, buf);
        let visible = p.visible();
        let mut title = format!("Parameters {}/{}", p.entries.len(), p.count);
        if !p.filter.is_empty() || p.filtering {
            title.push_str(&format!(
                " filter \"{}\" ({} shown)",
                p.filter,
                visible.len()
            ));
        }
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
        let selected = p.selected_entry();
        // What the selected parameter is, from its declaration: description, units, default.
        if let Some(e) = selected
            && let Some(text) = e.about()
        {
            let default = e
                .default_text()
                .map_or(String::new(), |d| format!("; default {d}"));
            Paragraph::new(Span::styled(format!(" {text}{default}"), theme::LABEL))
                .render(about, buf);
        }
        if let Some(d) = &p.diff {
            let n = usize::from(list.height.saturating_sub(1));
            if d.rows.is_empty() {
                Paragraph::new(Span::styled(
                    format!(" the boat's parameters are those of {}", d.source),
                    theme::GOOD,
                ))
                .render(list, buf);
            } else {
                Widget::render(diff_rows(d, n), list, buf);
            }
        } else if p.entries.is_empty() {
            Paragraph::new(Span::styled(
                " waiting for PARAM_VALUE (r asks again)",
                theme::LABEL,
            ))
            .render(list, buf);
        } else {
            let height = usize::from(list.height.saturating_sub(1)).max(1);
            let first = p.selected.saturating_sub(height - 1);
            let rows = visible
                .iter()
                .enumerate()
                .skip(first)
                .take(height)
                .map(|(row, &i)| {
                    let e = &p.entries[i];
                    let range = e
                        .known_range()
                        .map_or(String::new(), |(lo, hi)| format!("[{lo}, {hi}]"));
                    let units = e.spec().map_or("", |s| s.units);
                    let r = Row::new(vec![
                        Span::raw(e.name.clone()),
                        Span::raw(e.value_text()),
                        Span::raw(if units.is_empty() {
                            type_name(e.ty)
                        } else {
                            units
                        }),
                        Span::raw(range),
                        Span::styled(e.status.label(), status_style(&e.status)),
                    ]);
                    if row == p.selected {
                        r.style(theme::SELECTED)
                    } else {
                        r
                    }
                });
            let widths = [
                Constraint::Length(16),
                Constraint::Length(16),
                Constraint::Length(4),
                Constraint::Length(11),
                Constraint::Min(10),
            ];
            let header =
                Row::new(["name", "value", "unit", "range", "last set"]).style(theme::HEADER);
            Widget::render(Table::new(rows, widths).header(header), list, buf);
        }
        let edit_line = if let Some((op, path)) = &p.path {
            let what = match op {
                FileOp::Save => "save to",
                FileOp::Load => "load from",
            };
            Line::from(Span::styled(format!(" {what}: {path}_"), theme::KEY))
        } else if p.filtering {
            Line::from(Span::styled(format!(" /{}_", p.filter), theme::KEY))
        } else {
            match (&p.editing, &p.error) {
                (Some(t), err) => {
                    let name = selected
                        .and_then(|e| e.spec())
                        .and_then(|s| t.trim().parse::<f64>().ok().and_then(|v| s.value_name(v)))
                        .map_or(String::new(), |n| format!(" {n}"));
                    let mut spans = vec![Span::styled(format!(" = {t}_{name}  "), theme::KEY)];
                    if let Some(err) = err {
                        spans.push(Span::styled(err.clone(), theme::BAD));
                    } else if let Some(n) = &p.notice {
                        spans.push(Span::styled(n.clone(), theme::WARN));
                    } else if let Some(e) = selected
                        && !e.choices().is_empty()
                    {
                        let list: Vec<String> = e
                            .choices()
                            .iter()
                            .map(|(v, n)| format!("{v} {n}"))
                            .collect();
                        spans.push(Span::styled(list.join(", "), theme::LABEL));
                    }
                    Line::from(spans)
                }
                (None, _) => Line::from(Span::styled(
                    p.notice.clone().unwrap_or_default(),
                    theme::LABEL,
                )),
            }
        };
        Paragraph::new(edit_line).render(edit, buf);
        let h = if p.path.is_some() {
            " Enter take the path  Esc cancel"
        } else if p.filtering {
            " type to filter by name or description  Enter keep  Esc clear"
        } else if p.diff.is_some() {
            " Enter send the values marked  Esc close"
        } else if p.editing.is_some() {
            " Enter send  Tab named values  Esc cancel"
        } else {
            " j k select  Enter edit  / filter  w save  l load  d defaults  r reload  Esc"
        };
        Paragraph::new(Span::styled(h, theme::LABEL)).render(hint, buf);
    }
}
