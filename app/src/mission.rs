//! The geometry of a mission file, for the map: marks and their acceptance circles, the safety
//! zone, obstacles, and the task list (for the jump keys).
//!
//! The console reads only what it draws and ignores the rest, so that it needs nothing of the
//! autopilot; the local frame is the navigation's: centred on the mean of the waypoints.

use std::path::Path;

use toml::{Table, Value};

use crate::geo::LocalFrame;

/// A mark in local metres.
#[derive(Debug, Clone, PartialEq)]
pub struct Mark {
    /// Waypoint name.
    pub name: String,
    /// East, m.
    pub x: f64,
    /// North, m.
    pub y: f64,
    /// Acceptance radius, m.
    pub radius: f64,
}

/// An obstacle in local metres.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Obstacle {
    /// East, m.
    pub x: f64,
    /// North, m.
    pub y: f64,
    /// Radius, m.
    pub radius: f64,
}

/// The safety zone.
#[derive(Debug, Clone, PartialEq)]
pub struct Zone {
    /// Corners in local metres, in order.
    pub points: Vec<(f64, f64)>,
    /// Margin inside the edge, m.
    pub margin: f64,
}

/// One task of the list.
#[derive(Debug, Clone, PartialEq)]
pub struct TaskInfo {
    /// Its kind as written (`to_waypoint`, ...).
    pub kind: String,
    /// Its label, when it has one.
    pub label: Option<String>,
    /// The mark it sails to, when it has one.
    pub mark: Option<String>,
}

/// What the map draws of a mission.
#[derive(Debug, Clone, PartialEq)]
pub struct MissionMap {
    /// The mission's name.
    pub name: String,
    /// The local frame (centred on the mean of the waypoints).
    pub frame: LocalFrame,
    /// Marks.
    pub marks: Vec<Mark>,
    /// Safety zone.
    pub zone: Option<Zone>,
    /// Obstacles.
    pub obstacles: Vec<Obstacle>,
    /// The task list.
    pub tasks: Vec<TaskInfo>,
}

fn num(v: Option<&Value>) -> Option<f64> {
    match v? {
        Value::Float(f) => Some(*f),
        Value::Integer(i) => Some(*i as f64),
        _ => None,
    }
}

fn lat_lon(v: &Value) -> Option<(f64, f64)> {
    let t = v.as_table()?;
    Some((num(t.get("lat"))?, num(t.get("lon"))?))
}

impl MissionMap {
    /// Reads a mission file.
    pub fn load(path: &Path) -> Result<Self, String> {
        let text = std::fs::read_to_string(path).map_err(|e| format!("{}: {e}", path.display()))?;
        let stem = path
            .file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_default();
        Self::parse(&text, &stem).map_err(|e| format!("{}: {e}", path.display()))
    }

    /// Parses a mission's text; `default_name` when it has no `name`.
    pub fn parse(text: &str, default_name: &str) -> Result<Self, String> {
        let doc: Table = text
            .parse()
            .map_err(|e: toml::de::Error| e.message().to_owned())?;
        let accept = num(doc.get("accept_radius")).unwrap_or(1.5);
        let name = doc
            .get("name")
            .and_then(Value::as_str)
            .unwrap_or(default_name)
            .to_owned();
        let mut wps: Vec<(String, f64, f64)> = Vec::new();
        if let Some(t) = doc.get("waypoints").and_then(Value::as_table) {
            for (k, v) in t {
                let (lat, lon) =
                    lat_lon(v).ok_or_else(|| format!("waypoints.{k}: expected {{ lat, lon }}"))?;
                wps.push((k.clone(), lat, lon));
            }
        }
        if wps.is_empty() {
            return Err("no [waypoints]".into());
        }
        let n = wps.len() as f64;
        let lat0 = wps.iter().map(|w| w.1).sum::<f64>() / n;
        let lon0 = wps.iter().map(|w| w.2).sum::<f64>() / n;
        let frame = LocalFrame::new(lat0, lon0);
        let mut tasks = Vec::new();
        let mut radius_of: Vec<(String, f64)> = Vec::new();
        for t in doc
            .get("tasks")
            .and_then(Value::as_array)
            .into_iter()
            .flatten()
        {
            let Some(t) = t.as_table() else { continue };
            let kind = t
                .get("kind")
                .and_then(Value::as_str)
                .unwrap_or("?")
                .to_owned();
            let mark = ["waypoint", "normal"]
                .iter()
                .find_map(|k| t.get(*k).and_then(Value::as_str))
                .map(str::to_owned);
            let r = num(t.get("accept_radius"))
                .or(num(t.get("radius")))
                .unwrap_or(accept);
            if let Some(m) = &mark {
                radius_of.push((m.clone(), r));
            }
            if let Some(alt) = t.get("alternative").and_then(Value::as_str) {
                radius_of.push((alt.to_owned(), r));
            }
            let label = t.get("label").and_then(Value::as_str).map(str::to_owned);
            tasks.push(TaskInfo { kind, label, mark });
        }
        let marks = wps
            .iter()
            .map(|(name, lat, lon)| {
                let (x, y) = frame.to_local(*lat, *lon);
                let radius = radius_of
                    .iter()
                    .find(|(m, _)| m == name)
                    .map_or(accept, |r| r.1);
                Mark {
                    name: name.clone(),
                    x,
                    y,
                    radius,
                }
            })
            .collect();
        let zone = doc
            .get("safety_zone")
            .and_then(Value::as_table)
            .map(|z| Zone {
                points: z
                    .get("points")
                    .and_then(Value::as_array)
                    .into_iter()
                    .flatten()
                    .filter_map(lat_lon)
                    .map(|(la, lo)| frame.to_local(la, lo))
                    .collect(),
                margin: num(z.get("margin")).unwrap_or(5.0),
            });
        let obstacles = doc
            .get("obstacles")
            .and_then(Value::as_array)
            .into_iter()
            .flatten()
            .filter_map(|o| {
                let (la, lo) = lat_lon(o)?;
                let (x, y) = frame.to_local(la, lo);
                Some(Obstacle {
                    x,
                    y,
                    radius: num(o.as_table()?.get("radius")).unwrap_or(1.0),
                })
            })
            .collect();
        Ok(Self {
            name,
            frame,
            marks,
            zone,
            obstacles,
            tasks,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reads_the_paper_trial() {
        let path =
            Path::new(env!("CARGO_MANIFEST_DIR")).join("../assets/missions/paper-trial.toml");
        let m = MissionMap::load(&path).expect("loads");
        assert_eq!(m.name, "paper-trial");
        assert_eq!(m.marks.len(), 2);
        assert_eq!(m.tasks.len(), 2);
        let a = &m.marks[0];
        let b = &m.marks[1];
        assert!(((b.y - a.y) - 20.0).abs() < 0.1);
        assert_eq!(a.radius, 1.5);
    }

    #[test]
    fn reads_zones_and_obstacles() {
        for f in [
            "safety-zone.toml",
            "obstacle.toml",
            "triangle.toml",
            "timer.toml",
            "station-keeping.toml",
        ] {
            let path = Path::new(env!("CARGO_MANIFEST_DIR"))
                .join("../assets/missions")
                .join(f);
            MissionMap::load(&path).expect(f);
        }
    }
}
