//! The rules of a mission file: every problem found, each with its place in the file.

use std::collections::BTreeSet;

use sailing::Bounds;
use sailing::bounds::show;
use sailing::geo::{LatLon, LocalFrame, Point};
use sailing::polygon::{centroid, self_intersection, signed_distance};

use super::spec::MissionFile;
use super::{
    CENTROID_CLEARANCE_M, DISTANCE_M, MAX_EXTENT_M, MAX_ITEMS, MAX_LATITUDE_DEG, NavConfig,
    PROCEDURE_NAMES, Problem, SafetyZoneSpec, TIME_S, TackOverride, TaskSpec,
};

fn problem(problems: &mut Vec<Problem>, place: impl Into<String>, why: impl Into<String>) {
    problems.push(Problem {
        place: place.into(),
        why: why.into(),
    });
}

fn check_latlon(p: &LatLon, place: &str, problems: &mut Vec<Problem>) -> bool {
    let mut ok = true;
    if !(p.lat.is_finite() && (-90.0..=90.0).contains(&p.lat)) {
        problem(
            problems,
            format!("{place}.lat"),
            format!("latitude {} is not within [-90, 90]", show(p.lat)),
        );
        ok = false;
    } else if p.lat.abs() > MAX_LATITUDE_DEG {
        problem(
            problems,
            format!("{place}.lat"),
            format!(
                "latitude {} is beyond {MAX_LATITUDE_DEG} degrees: the mission's flat local \
                 frame would sail wrongly this near a pole",
                p.lat
            ),
        );
        ok = false;
    }
    if !(p.lon.is_finite() && (-180.0..=180.0).contains(&p.lon)) {
        problem(
            problems,
            format!("{place}.lon"),
            format!("longitude {} is not within [-180, 180]", show(p.lon)),
        );
        ok = false;
    }
    ok
}

fn check_extent(frame: &LocalFrame, p: &LatLon, place: &str, problems: &mut Vec<Problem>) {
    let d = frame.to_local(*p).distance_to(Point::default());
    if d > MAX_EXTENT_M {
        problem(
            problems,
            place,
            format!(
                "is {:.1} km from the centre of the waypoints; a mission must fit within {} km \
                 (a typing error in a coordinate?)",
                d / 1000.0,
                MAX_EXTENT_M / 1000.0
            ),
        );
    }
}

fn check_within(
    value: f64,
    bounds: Bounds,
    place: String,
    what: &str,
    problems: &mut Vec<Problem>,
) {
    if !bounds.contains(value) {
        problem(
            problems,
            place,
            format!("{what} must be within {bounds}, not {}", show(value)),
        );
    }
}

fn check_count(len: usize, place: &str, problems: &mut Vec<Problem>) {
    if len > MAX_ITEMS {
        problem(
            problems,
            place,
            format!("at most {MAX_ITEMS} entries, not {len}"),
        );
    }
}

/// The centre of the waypoints: their mean latitude and longitude (the longitudes taken
/// relative to the first one, so that the antimeridian does no harm).
fn centre(points: &[LatLon]) -> Option<LatLon> {
    let first = points.first()?;
    let n = points.len() as f64;
    let lat = points.iter().map(|p| p.lat).sum::<f64>() / n;
    let dlon = points
        .iter()
        .map(|p| sailing::wrap_180(p.lon - first.lon))
        .sum::<f64>()
        / n;
    Some(LatLon::new(lat, sailing::wrap_180(first.lon + dlon)))
}

/// Validates the file, pushing every problem; returns the frame when one can be built.
pub(super) fn validate(f: &MissionFile, problems: &mut Vec<Problem>) -> Option<LocalFrame> {
    if let Some(name) = &f.name
        && name.trim().is_empty()
    {
        problem(problems, "name", "is empty");
    }
    check_within(
        f.accept_radius,
        DISTANCE_M,
        "accept_radius".into(),
        "the acceptance radius (m)",
        problems,
    );
    check_count(f.waypoints.len(), "waypoints", problems);
    check_count(f.tasks.len(), "tasks", problems);
    check_count(f.obstacles.len(), "obstacles", problems);
    if let Some(zone) = &f.safety_zone {
        check_count(zone.points.len(), "safety_zone.points", problems);
    }

    let mut valid_points = Vec::new();
    if f.waypoints.is_empty() {
        problem(problems, "waypoints", "at least one waypoint is needed");
    }
    for (name, p) in &f.waypoints {
        let place = format!("waypoints.{name}");
        if name.trim().is_empty() {
            problem(problems, &place, "a waypoint name is empty");
        }
        if check_latlon(p, &place, problems) {
            valid_points.push(*p);
        }
    }
    let frame = centre(&valid_points).map(LocalFrame::new);
    if let Some(frame) = &frame {
        for (name, p) in &f.waypoints {
            if p.is_valid() {
                check_extent(frame, p, &format!("waypoints.{name}"), problems);
            }
        }
    }

    validate_tasks(f, problems);
    if let Some(zone) = &f.safety_zone {
        validate_zone(zone, frame.as_ref(), problems);
    }
    for (i, o) in f.obstacles.iter().enumerate() {
        let place = format!("obstacles[{i}]");
        let p = LatLon::new(o.lat, o.lon);
        if check_latlon(&p, &place, problems)
            && let Some(frame) = &frame
        {
            check_extent(frame, &p, &place, problems);
        }
        check_within(
            o.radius,
            DISTANCE_M,
            format!("{place}.radius"),
            "the radius (m)",
            problems,
        );
    }
    if let Some(s) = &f.start {
        let p = LatLon::new(s.lat, s.lon);
        if check_latlon(&p, "start", problems)
            && let Some(frame) = &frame
        {
            check_extent(frame, &p, "start", problems);
        }
        if !(s.heading.is_finite() && (0.0..360.0).contains(&s.heading)) {
            problem(
                problems,
                "start.heading",
                format!("heading {} is not within [0, 360)", s.heading),
            );
        }
    }
    if let Some(t) = &f.tack {
        validate_tack(t, problems);
    }
    if let Some(n) = &f.navigation {
        for (field, why) in n.apply(NavConfig::default()).problems() {
            problem(problems, format!("navigation.{field}"), why);
        }
        // Upper bounds the navigation itself does not set.
        for (field, value, bounds, what) in [
            (
                "tack_voting_radius",
                n.tack_voting_radius,
                Bounds::closed(0.0, DISTANCE_M.hi()),
                "the voting radius (m)",
            ),
            (
                "min_tack_interval_s",
                n.min_tack_interval_s,
                Bounds::closed(0.0, 600.0),
                "the interval (s)",
            ),
        ] {
            if let Some(v) = value
                && v.is_finite()
            {
                check_within(v, bounds, format!("navigation.{field}"), what, problems);
            }
        }
    }
    frame
}

fn validate_tasks(f: &MissionFile, problems: &mut Vec<Problem>) {
    if f.tasks.is_empty() {
        problem(problems, "tasks", "the task list is empty");
        return;
    }
    let known = |name: &str| f.waypoints.contains_key(name);
    let known_list = || {
        let names: Vec<&str> = f.waypoints.keys().map(String::as_str).collect();
        if names.is_empty() {
            "none".to_string()
        } else {
            names.join(", ")
        }
    };
    let wp = |name: &str, place: String, problems: &mut Vec<Problem>| {
        if !known(name) {
            problem(
                problems,
                place,
                format!("unknown waypoint `{name}` (known: {})", known_list()),
            );
        }
    };
    let mut labels = BTreeSet::new();
    for (i, t) in f.tasks.iter().enumerate() {
        let at = |field: &str| format!("tasks[{i}].{field}");
        if let Some(label) = t.label() {
            if label.trim().is_empty() {
                problem(problems, at("label"), "the label is empty");
            } else if !labels.insert(label) {
                problem(
                    problems,
                    at("label"),
                    format!("label `{label}` is used by an earlier task"),
                );
            }
        }
        match t {
            TaskSpec::ToWaypoint {
                waypoint,
                accept_radius,
                ..
            } => {
                wp(waypoint, at("waypoint"), problems);
                if let Some(r) = accept_radius {
                    check_within(
                        *r,
                        DISTANCE_M,
                        at("accept_radius"),
                        "the acceptance radius (m)",
                        problems,
                    );
                }
            }
            TaskSpec::KeepStation {
                waypoint,
                linger,
                radius,
                wind_angle,
                ..
            } => {
                wp(waypoint, at("waypoint"), problems);
                check_within(
                    *linger,
                    TIME_S,
                    at("linger"),
                    "the linger time (s)",
                    problems,
                );
                check_within(
                    *radius,
                    DISTANCE_M,
                    at("radius"),
                    "the radius (m)",
                    problems,
                );
                if !(wind_angle.is_finite() && (30.0..=150.0).contains(wind_angle)) {
                    problem(
                        problems,
                        at("wind_angle"),
                        format!("{wind_angle} is not within [30, 150] degrees off the wind"),
                    );
                }
            }
            TaskSpec::ObstacleWaypoints {
                normal,
                alternative,
                accept_radius,
                detect_range,
                ..
            } => {
                wp(normal, at("normal"), problems);
                wp(alternative, at("alternative"), problems);
                if normal == alternative {
                    problem(
                        problems,
                        at("alternative"),
                        "the alternative waypoint is the normal one",
                    );
                }
                if let Some(r) = accept_radius {
                    check_within(
                        *r,
                        DISTANCE_M,
                        at("accept_radius"),
                        "the acceptance radius (m)",
                        problems,
                    );
                }
                check_within(
                    *detect_range,
                    DISTANCE_M,
                    at("detect_range"),
                    "the detection range (m)",
                    problems,
                );
            }
            TaskSpec::StartTimer { seconds, .. } => {
                check_within(*seconds, TIME_S, at("seconds"), "the delay (s)", problems);
            }
        }
    }
    for (i, t) in f.tasks.iter().enumerate() {
        if let TaskSpec::StartTimer { jump_to, .. } = t
            && !labels.contains(jump_to.as_str())
        {
            let known: Vec<&str> = labels.iter().copied().collect();
            problem(
                problems,
                format!("tasks[{i}].jump_to"),
                format!(
                    "unknown label `{jump_to}` (labels: {})",
                    if known.is_empty() {
                        "none".to_string()
                    } else {
                        known.join(", ")
                    }
                ),
            );
        }
    }
}

fn validate_zone(zone: &SafetyZoneSpec, frame: Option<&LocalFrame>, problems: &mut Vec<Problem>) {
    let margin = Bounds::closed(0.0, DISTANCE_M.hi());
    check_within(
        zone.margin,
        margin,
        "safety_zone.margin".into(),
        "the margin (m)",
        problems,
    );
    if zone.points.len() < 3 {
        problem(
            problems,
            "safety_zone.points",
            format!("a zone needs at least 3 points, not {}", zone.points.len()),
        );
        return;
    }
    let mut all_valid = true;
    for (i, p) in zone.points.iter().enumerate() {
        let place = format!("safety_zone.points[{i}]");
        if check_latlon(p, &place, problems) {
            if let Some(frame) = frame {
                check_extent(frame, p, &place, problems);
            }
        } else {
            all_valid = false;
        }
    }
    let Some(frame) = frame else { return };
    if !all_valid {
        return;
    }
    let local: Vec<Point> = zone.points.iter().map(|p| frame.to_local(*p)).collect();
    if let Some((a, b)) = self_intersection(&local) {
        problem(
            problems,
            "safety_zone.points",
            format!("the zone's edges {a} and {b} cross (or touch): it must be a simple polygon"),
        );
        return;
    }
    let Some(c) = centroid(&local) else {
        problem(problems, "safety_zone.points", "the zone has no area");
        return;
    };
    if margin.contains(zone.margin) {
        let need = 2.0 * zone.margin + CENTROID_CLEARANCE_M;
        let have = signed_distance(&local, c);
        if have < need {
            problem(
                problems,
                "safety_zone.points",
                format!(
                    "the zone's centroid is {have:.1} m inside its edge; the return towards it \
                     needs at least 2 x margin + {CENTROID_CLEARANCE_M} m = {need:.1} m \
                     (zone too small for the margin, or too concave)"
                ),
            );
        }
    }
}

fn validate_tack(t: &TackOverride, problems: &mut Vec<Problem>) {
    if let Some(v) = t.timeout_s {
        // The boat configuration's range of `tack.timeout_s`, which this overrides.
        check_within(
            v,
            Bounds::closed(1.0, 600.0),
            "tack.timeout_s".into(),
            "the timeout (s)",
            problems,
        );
    }
    if let Some(v) = t.exploration
        && !(v.is_finite() && (0.0..=1.0).contains(&v))
    {
        problem(
            problems,
            "tack.exploration",
            format!("{v} is not within [0, 1]"),
        );
    }
    if let Some(list) = &t.procedures {
        if list.is_empty() {
            problem(
                problems,
                "tack.procedures",
                "the list of procedures is empty",
            );
        }
        let mut seen = BTreeSet::new();
        for (i, p) in list.iter().enumerate() {
            if p.trim().is_empty() {
                problem(
                    problems,
                    format!("tack.procedures[{i}]"),
                    "the name is empty",
                );
            } else if !PROCEDURE_NAMES.contains(&p.as_str()) {
                problem(
                    problems,
                    format!("tack.procedures[{i}]"),
                    format!(
                        "unknown tack procedure `{p}` (known: {})",
                        PROCEDURE_NAMES.join(", ")
                    ),
                );
            } else if !seen.insert(p.as_str()) {
                problem(
                    problems,
                    format!("tack.procedures[{i}]"),
                    format!("`{p}` is listed twice"),
                );
            }
        }
    }
}
