//! What the boat is doing, in words: the task (1-based, as an operator counts), the mark it
//! sails to (named from the mission), the distance and bearing to it (NAV_CONTROLLER_OUTPUT),
//! and the number formats every pane shares, which never show `NaN` or `360`.

use crate::mission::MissionMap;
use crate::state::App;

/// The task under way and where it goes.
#[derive(Debug, Clone, PartialEq)]
pub struct Target {
    /// `2/3`: the task's number from 1 and the number of tasks (`2` when the count is unknown).
    pub task: String,
    /// The task's kind in words (`to waypoint`), when the boat or the mission says it.
    pub kind: Option<String>,
    /// The mark it sails to, named from the mission.
    pub mark: Option<String>,
    /// Distance to the mark, m.
    pub distance_m: Option<f64>,
    /// Bearing to the mark, deg.
    pub bearing_deg: Option<f64>,
}

/// A task as counted by an operator: `2/3` for index 1 of 3 (`2` when the count is unknown).
pub fn task_label(index: u16, total: u16) -> String {
    let n = u32::from(index) + 1;
    if total == 0 {
        n.to_string()
    } else {
        format!("{n}/{total}")
    }
}

/// The boat's STATUSTEXT announcing a task (`task 1 (to_waypoint)`, its index from 0): the
/// index, None for any other text.
pub fn task_announcement(text: &str) -> Option<u16> {
    let rest = text.strip_prefix("task ")?;
    let (index, kind) = rest.split_once(' ')?;
    if !(kind.starts_with('(') && kind.ends_with(')')) {
        return None;
    }
    index.parse().ok()
}

/// The log's line for a task change: `task 2/3: to waypoint B (beat)`.
pub fn task_line(mission: Option<&MissionMap>, index: u16, total: u16) -> String {
    let mut line = format!("task {}", task_label(index, total));
    if let Some(t) = mission.and_then(|m| m.tasks.get(usize::from(index))) {
        line.push_str(&format!(": {}", t.kind.replace('_', " ")));
        if let Some(mark) = &t.mark {
            line.push_str(&format!(" {mark}"));
        }
        if let Some(label) = &t.label {
            line.push_str(&format!(" ({label})"));
        }
    }
    line
}

/// A bearing or heading as three digits, `000` to `359` (359.6 is `000`, never `360`); `---`
/// when not a number.
pub fn bearing(deg: f64) -> String {
    if !deg.is_finite() {
        return "---".into();
    }
    format!("{:03}", (deg.round() as i64).rem_euclid(360))
}

/// A signed angle, `+47` / `-3`; `--` when not a number.
pub fn signed_deg(deg: f64) -> String {
    if deg.is_finite() {
        format!("{:+.0}", deg)
    } else {
        "--".into()
    }
}

/// A number with `decimals` decimals, `--` when not a number.
pub fn number(v: f64, decimals: usize) -> String {
    if v.is_finite() {
        format!("{v:.decimals$}")
    } else {
        "--".into()
    }
}

/// A distance: `14 m`, `1.2 km`.
pub fn distance(m: f64) -> String {
    if !m.is_finite() {
        "--".into()
    } else if m >= 1000.0 {
        format!("{:.1} km", m / 1000.0)
    } else {
        format!("{m:.0} m")
    }
}

impl App {
    /// The task under way, its mark, distance and bearing; None before MISSION_CURRENT.
    pub fn target(&self) -> Option<Target> {
        let (index, total) = self.boat.mission?;
        let task = self
            .mission
            .as_ref()
            .and_then(|m| m.tasks.get(usize::from(index)));
        let kind = self
            .boat
            .sailing
            .map(|s| crate::state::task_name(s.task_kind).to_owned())
            .or_else(|| task.map(|t| t.kind.replace('_', " ")));
        let nav = self.boat.nav;
        Some(Target {
            task: task_label(index, total),
            kind,
            mark: task.and_then(|t| t.mark.clone()),
            distance_m: nav.map(|n| n.2).filter(|d| d.is_finite()),
            bearing_deg: nav.map(|n| n.1).filter(|b| b.is_finite()),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_never_show_nan_or_360() {
        assert_eq!(bearing(359.6), "000");
        assert_eq!(bearing(-0.4), "000");
        assert_eq!(bearing(7.0), "007");
        assert_eq!(bearing(f64::NAN), "---");
        assert_eq!(signed_deg(f64::NAN), "--");
        assert_eq!(signed_deg(-2.6), "-3");
        assert_eq!(number(f64::INFINITY, 1), "--");
        assert_eq!(distance(1234.0), "1.2 km");
        assert_eq!(distance(14.2), "14 m");
    }

    #[test]
    fn tasks_count_from_one_and_the_boats_announcement_is_read() {
        assert_eq!(task_label(0, 2), "1/2");
        assert_eq!(task_label(4, 0), "5");
        assert_eq!(task_announcement("task 1 (to_waypoint)"), Some(1));
        assert_eq!(task_announcement("task list changed"), None);
        assert_eq!(task_announcement("tack: BasicTack success"), None);
    }
}
