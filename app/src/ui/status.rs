//! The status bar: the mode, big and coloured; link quality and heartbeat age; signing; battery;
//! GPS fix; heading, speed, wind, task and helm. In a replay the badge also says REPLAY, the
//! speed and the log's time (UTC).

use ratatui::buffer::Buffer;
use ratatui::layout::{Alignment, Constraint, Layout, Rect};
use ratatui::text::{Line, Span};
use ratatui::widgets::{Paragraph, Widget};

use link::dialect::generated::GpsFixType;

use crate::state::{App, helm_name};
use crate::target;
use crate::theme;
use crate::timefmt::Utc;

/// The status bar (3 rows).
#[derive(Debug, Clone, Copy)]
pub struct StatusBar<'a>(pub &'a App);

fn lv<'a>(label: &'a str, value: String, style: ratatui::style::Style) -> [Span<'a>; 2] {
    [
        Span::styled(label, theme::LABEL),
        Span::styled(value, style),
    ]
}

fn fix_name(f: GpsFixType) -> (&'static str, ratatui::style::Style) {
    match f {
        GpsFixType::GPS_FIX_TYPE_NO_GPS => ("none", theme::BAD),
        GpsFixType::GPS_FIX_TYPE_NO_FIX => ("no fix", theme::BAD),
        GpsFixType::GPS_FIX_TYPE_2D_FIX => ("2D", theme::WARN),
        _ => ("3D", theme::GOOD),
    }
}

impl Widget for StatusBar<'_> {
    fn render(self, area: Rect, buf: &mut Buffer) {
        let app = self.0;
        let mode = app.mode_display();
        let label = mode.label();
        // In a replay: REPLAY, its speed and state above the mode; the log's time below.
        let (top, bottom) = match &app.replay {
            None => (String::new(), String::new()),
            Some(r) => {
                let state = if r.at_end {
                    " END"
                } else if r.paused {
                    " PAUSED"
                } else {
                    ""
                };
                (
                    format!("REPLAY x{}{state}", r.speed),
                    Utc::from_unix_us(r.unix_us).short(),
                )
            }
        };
        let widest = label.len().max(top.len()).max(bottom.len());
        let badge_w = (widest as u16 + 4).clamp(14, 30);
        let [badge, info] =
            Layout::horizontal([Constraint::Length(badge_w), Constraint::Min(10)]).areas(area);
        let style = theme::mode(&mode);
        let lines = vec![Line::raw(top), Line::raw(label), Line::raw(bottom)];
        Paragraph::new(lines)
            .style(style)
            .alignment(Alignment::Center)
            .render(badge, buf);

        let mut l1: Vec<Span> = vec![Span::raw(" ")];
        // A replay has no link: its word is the log's.
        let word = if app.replay.is_some() {
            "LOG "
        } else {
            "LINK "
        };
        match app.heartbeat_age() {
            None => l1.extend(lv(word, "waiting".into(), theme::WARN)),
            Some(age) => {
                let up = app.link_up();
                let state = match (up, app.replay.is_some()) {
                    (true, true) => "heard",
                    (true, false) => "up",
                    (false, _) => "LOST",
                };
                l1.extend(lv(
                    word,
                    state.into(),
                    if up { theme::GOOD } else { theme::BAD },
                ));
                l1.push(Span::raw(" "));
                match app.link_quality() {
                    Some(q) => {
                        let qs = if q >= 0.95 {
                            theme::GOOD
                        } else if q >= 0.8 {
                            theme::WARN
                        } else {
                            theme::BAD
                        };
                        l1.extend(lv("", format!("{:.0}%", q * 100.0), qs));
                    }
                    None => l1.extend(lv("", "no link".into(), theme::BAD)),
                }
                let a = age.as_secs();
                let age_s = if a == 0 {
                    "<1s".to_owned()
                } else {
                    format!("{a}s")
                };
                l1.extend(lv(
                    " hb ",
                    age_s,
                    if up { theme::VALUE } else { theme::BAD },
                ));
                l1.extend(lv(" ", format!("{}/s", app.link.rate), theme::VALUE));
            }
        }
        let (sig, sig_style) = match (app.link.signed, app.signing) {
            (true, true) => ("signed", theme::GOOD),
            (true, false) => ("rx signed", theme::WARN),
            (false, true) => ("tx signed", theme::WARN),
            (false, false) => ("unsigned", theme::LABEL),
        };
        l1.push(Span::raw("  "));
        l1.push(Span::styled(sig, sig_style));
        if app.boot.restarts > 0 {
            let ago = app.boot.last_restart.map_or(String::new(), |t| {
                format!(" {}s ago", app.now.saturating_sub(t).as_secs())
            });
            l1.push(Span::styled(format!("  BOAT RESTARTED{ago}"), theme::BAD));
        }
        // The operator's mission upload: under way, then its outcome (the log has the words).
        if app.boat_mission.uploading() {
            l1.push(Span::styled("  UPLOADING MISSION", theme::WARN));
        } else if let Some((accepted, _)) = &app.upload_result {
            let (text, style) = if *accepted {
                ("  UPLOAD ACCEPTED", theme::GOOD)
            } else {
                ("  UPLOAD REFUSED", theme::BAD)
            };
            l1.push(Span::styled(text, style));
        }
        // Every value below is as old as the last frame while the link is lost.
        let stale = app.stale_age();
        let value = if stale.is_some() {
            theme::STALE
        } else {
            theme::VALUE
        };

        let b = &app.boat;
        let mut l2: Vec<Span> = vec![Span::raw(" ")];
        let batt = match (b.voltage, b.battery_pct) {
            (Some(v), Some(p)) => format!("{v:.1}V {p}%"),
            (Some(v), None) => format!("{v:.1}V"),
            (None, Some(p)) => format!("{p}%"),
            (None, None) => "--".into(),
        };
        let batt_style = if stale.is_some() {
            theme::STALE
        } else if b.battery_pct.is_some_and(|p| p < 20) {
            theme::BAD
        } else {
            theme::VALUE
        };
        if let Some(age) = stale {
            l2.push(Span::styled(format!("{}s old ", age.as_secs()), theme::BAD));
        }
        l2.extend(lv("BATT ", batt, batt_style));
        l2.push(Span::raw("  "));
        match b.gps {
            Some((fix, sats, hdop)) => {
                let (n, s) = fix_name(fix);
                l2.extend(lv(
                    "GPS ",
                    n.into(),
                    if stale.is_some() { value } else { s },
                ));
                if let Some(sats) = sats {
                    l2.extend(lv(" ", format!("{sats} sat"), value));
                }
                if let Some(h) = hdop {
                    l2.extend(lv(" hdop ", target::number(f64::from(h), 1), value));
                }
            }
            None => l2.extend(lv("GPS ", "--".into(), theme::LABEL)),
        }
        if let Some(t) = app.target() {
            // The mark, its distance and bearing first: the kind is the first cut when narrow.
            let mut text = t.task;
            if let Some(m) = t.mark {
                text.push_str(&format!(" \u{2192}{m}"));
            }
            if let Some(d) = t.distance_m {
                text.push_str(&format!(" {}", target::distance(d)));
            }
            if let Some(br) = t.bearing_deg {
                text.push_str(&format!(" @{}", target::bearing(br)));
            }
            if let Some(k) = t.kind {
                text.push_str(&format!(" {k}"));
            }
            l2.extend(lv("  TASK ", text, value));
        }

        let mut l3: Vec<Span> = vec![Span::raw(" ")];
        let deg = |v: Option<f64>| v.map_or("---".to_owned(), target::bearing);
        l3.extend(lv("HDG ", deg(b.heading), value));
        l3.extend(lv(
            " SOG ",
            b.speed.map_or("--".into(), |s| target::number(s, 2)),
            value,
        ));
        if let Some((d, s)) = b.wind
            && d.is_finite()
        {
            l3.extend(lv(" TW ", crate::ui::wind_label(d, s), value));
        }
        if let Some(s) = b.sailing {
            l3.extend(lv(
                " AWA ",
                target::signed_deg(f64::from(s.apparent_wind_angle)),
                value,
            ));
            l3.extend(lv(" helm ", helm_name(s.helm_state).into(), value));
            if let Some(a) = app.attempt_elapsed() {
                l3.extend(lv(
                    " ",
                    format!(
                        "{}s/{}s",
                        a.as_secs(),
                        target::number(f64::from(s.selector_timeout), 0)
                    ),
                    value,
                ));
            }
            if let Some(t) = s.tack {
                l3.extend(lv(" ", t.name().to_owned(), value));
            }
        }
        Paragraph::new(vec![Line::from(l1), Line::from(l2), Line::from(l3)]).render(info, buf);
    }
}
