//! QGroundControl's `.plan` file (JSON), read and written as QGroundControl does
//! (`MissionController`, `MissionItem::save`, `QGCFencePolygon`, `QGCMapCircle`,
//! `RallyPointController`):
//!
//! ```json
//! { "fileType": "Plan", "version": 1, "groundStation": "QGroundControl",
//!   "mission": { "version": 2, "firmwareType": 3, "vehicleType": 11,
//!                "cruiseSpeed": 1, "hoverSpeed": 1, "globalPlanAltitudeMode": 1,
//!                "plannedHomePosition": [lat, lon, alt],
//!                "items": [ { "type": "SimpleItem", "command": 16, "frame": 3,
//!                             "params": [p1, p2, p3, p4, lat, lon, alt],
//!                             "autoContinue": true, "doJumpId": 1 } ] },
//!   "geoFence": { "version": 2, "polygons": [ { "version": 1, "inclusion": true,
//!                                               "polygon": [[lat, lon], ...] } ],
//!                 "circles": [ { "version": 1, "inclusion": false,
//!                                "circle": { "center": [lat, lon], "radius": r } } ] },
//!   "rallyPoints": { "version": 2, "points": [[lat, lon, alt]] } }
//! ```
//!
//! A NaN param is `null` (as Qt writes it). `plannedHomePosition` is MISSION item 0 (home), the
//! `items` are items 1 on, `doJumpId` being their sequence number. Each polygon is its vertices
//! as FENCE items (NAV_FENCE_POLYGON_VERTEX_INCLUSION or _EXCLUSION, param1 the count), each
//! circle a NAV_FENCE_CIRCLE_INCLUSION or _EXCLUSION (param1 the radius), `breachReturn` a
//! NAV_FENCE_RETURN_POINT, each rally point a NAV_RALLY_POINT: what the file holds is read
//! faithfully, and the mapping ([`super::items`]) refuses what Windward cannot sail. A
//! `ComplexItem` (survey, corridor scan, ...) is refused: it is QGroundControl's own
//! description, not mission items.

use serde_json::{Value, json};

use super::format::{FileError, Places, file_item, file_params, frame_of};
use super::items::{Item, MissionItems};
use crate::dialect::generated::{MavCmd, MavFrame, MavMissionType};

/// The `version` of the plan file read and written.
pub const PLAN_VERSION: u64 = 1;
/// `firmwareType` written: MAV_AUTOPILOT_ARDUPILOTMEGA, as the boat's heartbeat says.
const FIRMWARE_TYPE: u64 = 3;
/// `vehicleType` written: MAV_TYPE_SURFACE_BOAT.
const VEHICLE_TYPE: u64 = 11;

const POLYGON_INCLUSION: u16 = MavCmd::MAV_CMD_NAV_FENCE_POLYGON_VERTEX_INCLUSION as u16;
const POLYGON_EXCLUSION: u16 = MavCmd::MAV_CMD_NAV_FENCE_POLYGON_VERTEX_EXCLUSION as u16;
const CIRCLE_INCLUSION: u16 = MavCmd::MAV_CMD_NAV_FENCE_CIRCLE_INCLUSION as u16;
const CIRCLE_EXCLUSION: u16 = MavCmd::MAV_CMD_NAV_FENCE_CIRCLE_EXCLUSION as u16;
const RETURN_POINT: u16 = MavCmd::MAV_CMD_NAV_FENCE_RETURN_POINT as u16;
const RALLY_POINT: u16 = MavCmd::MAV_CMD_NAV_RALLY_POINT as u16;

/// A number of the file, or null as NaN.
fn number(v: &f64) -> Value {
    if v.is_finite() { json!(v) } else { Value::Null }
}

fn latlon(item: &Item) -> [f64; 2] {
    let p = file_params(item);
    [p[4], p[5]]
}

/// The items as a plan file, as QGroundControl writes one.
pub fn write(items: &MissionItems) -> String {
    let home = items.mission.first().map_or([0.0; 3], |h| {
        let p = file_params(h);
        [p[4], p[5], p[6]]
    });
    let mission_items: Vec<Value> = items
        .mission
        .iter()
        .skip(1)
        .map(|item| {
            json!({
                "autoContinue": item.autocontinue,
                "command": item.command,
                "doJumpId": item.seq,
                "frame": item.frame as u8,
                "params": file_params(item).iter().map(number).collect::<Vec<_>>(),
                "type": "SimpleItem",
            })
        })
        .collect();
    let mut polygons = Vec::new();
    let mut circles = Vec::new();
    let mut breach_return = None;
    let mut k = 0;
    while k < items.fence.len() {
        let item = &items.fence[k];
        match item.command {
            POLYGON_INCLUSION | POLYGON_EXCLUSION => {
                let count = (item.params[0].max(1.0) as usize).min(items.fence.len() - k);
                let vertices: Vec<Value> = items.fence[k..k + count]
                    .iter()
                    .map(|v| json!(latlon(v)))
                    .collect();
                polygons.push(json!({
                    "inclusion": item.command == POLYGON_INCLUSION,
                    "polygon": vertices,
                    "version": 1,
                }));
                k += count;
            }
            CIRCLE_INCLUSION | CIRCLE_EXCLUSION => {
                circles.push(json!({
                    "circle": { "center": latlon(item), "radius": f64::from(item.params[0]) },
                    "inclusion": item.command == CIRCLE_INCLUSION,
                    "version": 1,
                }));
                k += 1;
            }
            _ => {
                let p = file_params(item);
                breach_return = Some(json!([p[4], p[5], p[6]]));
                k += 1;
            }
        }
    }
    let mut fence = json!({ "circles": circles, "polygons": polygons, "version": 2 });
    if let (Some(r), Some(f)) = (breach_return, fence.as_object_mut()) {
        f.insert("breachReturn".into(), r);
    }
    let rally: Vec<Value> = items
        .rally
        .iter()
        .map(|r| {
            let p = file_params(r);
            json!([p[4], p[5], p[6]])
        })
        .collect();
    let plan = json!({
        "fileType": "Plan",
        "geoFence": fence,
        "groundStation": "Windward",
        "mission": {
            "cruiseSpeed": 1,
            "firmwareType": FIRMWARE_TYPE,
            "globalPlanAltitudeMode": 1,
            "hoverSpeed": 1,
            "items": mission_items,
            "plannedHomePosition": home,
            "vehicleType": VEHICLE_TYPE,
            "version": 2,
        },
        "rallyPoints": { "points": rally, "version": 2 },
        "version": PLAN_VERSION,
    });
    let mut text = serde_json::to_string_pretty(&plan).unwrap_or_default();
    text.push('\n');
    text
}

/// Reading one file: its name, for errors.
struct Reader<'a> {
    file: &'a str,
}

impl Reader<'_> {
    fn err(&self, place: &str, why: impl Into<String>) -> FileError {
        FileError::new(self.file, place, why)
    }

    fn get<'v>(&self, v: &'v Value, key: &str, place: &str) -> Result<&'v Value, FileError> {
        v.get(key)
            .ok_or_else(|| self.err(place, format!("no `{key}` (a plan file has one)")))
    }

    /// The command of the fence shape `v` at `place`: `commands.0` if its `inclusion` is true,
    /// `commands.1` if false.
    fn fence_command(
        &self,
        v: &Value,
        place: &str,
        commands: (u16, u16),
    ) -> Result<u16, FileError> {
        let inclusion = self
            .get(v, "inclusion", place)?
            .as_bool()
            .ok_or_else(|| self.err(&format!("{place}.inclusion"), "must be true or false"))?;
        Ok(if inclusion { commands.0 } else { commands.1 })
    }

    fn array<'v>(&self, v: &'v Value, place: &str) -> Result<&'v Vec<Value>, FileError> {
        v.as_array()
            .ok_or_else(|| self.err(place, format!("must be an array, not {v}")))
    }

    /// A number, or null as NaN when `null_ok`.
    fn number(&self, v: &Value, place: &str, null_ok: bool) -> Result<f64, FileError> {
        match v {
            Value::Null if null_ok => Ok(f64::NAN),
            _ => v
                .as_f64()
                .ok_or_else(|| self.err(place, format!("must be a number, not {v}"))),
        }
    }

    fn whole(&self, v: &Value, place: &str, max: u64) -> Result<u64, FileError> {
        v.as_u64().filter(|n| *n <= max).ok_or_else(|| {
            self.err(
                place,
                format!("must be a whole number in [0, {max}], not {v}"),
            )
        })
    }

    /// `[lat, lon]` or `[lat, lon, alt]`.
    fn coordinate(&self, v: &Value, place: &str, len: usize) -> Result<[f64; 3], FileError> {
        let a = self.array(v, place)?;
        if a.len() != len {
            return Err(self.err(place, format!("must hold {len} numbers, not {}", a.len())));
        }
        let mut out = [0.0; 3];
        for (i, x) in a.iter().enumerate() {
            out[i] = self.number(x, &format!("{place}[{i}]"), false)?;
        }
        Ok(out)
    }

    /// An item at a coordinate: a fence vertex or circle, a return point, a rally point.
    fn at(
        &self,
        list: MavMissionType,
        seq: usize,
        command: u16,
        c: [f64; 3],
        param1: f64,
        place: &str,
    ) -> Result<Item, FileError> {
        let params = [param1, 0.0, 0.0, 0.0, c[0], c[1], c[2]];
        let frame = MavFrame::MAV_FRAME_GLOBAL_RELATIVE_ALT;
        file_item(list, seq16(seq), frame, command, params, false, true)
            .map_err(|_| self.err(place, "latitude or longitude out of range"))
    }

    fn mission_item(&self, v: &Value, seq: usize, place: &str) -> Result<Item, FileError> {
        let kind = self.get(v, "type", place)?;
        if kind != "SimpleItem" {
            return Err(self.err(
                &format!("{place}.type"),
                format!(
                    "{kind}: only SimpleItem is read (a ComplexItem, a survey or a corridor \
                     scan, is QGroundControl's own and no mission item)"
                ),
            ));
        }
        let command = self.whole(
            self.get(v, "command", place)?,
            &format!("{place}.command"),
            65_535,
        )?;
        let frame_place = format!("{place}.frame");
        let number = self.whole(self.get(v, "frame", place)?, &frame_place, 255)?;
        let frame = frame_of(number)
            .ok_or_else(|| self.err(&frame_place, format!("{number} is not a MAV_FRAME")))?;
        let params_place = format!("{place}.params");
        let list = self.array(self.get(v, "params", place)?, &params_place)?;
        if list.len() != 7 {
            return Err(self.err(
                &params_place,
                format!("must hold 7 params, not {}", list.len()),
            ));
        }
        let mut params = [0.0; 7];
        for (i, p) in list.iter().enumerate() {
            params[i] = self.number(p, &format!("{params_place}[{i}]"), true)?;
        }
        let auto = self.get(v, "autoContinue", place)?;
        let autocontinue = auto.as_bool().ok_or_else(|| {
            self.err(
                &format!("{place}.autoContinue"),
                format!("must be true or false, not {auto}"),
            )
        })?;
        file_item(
            MavMissionType::MAV_MISSION_TYPE_MISSION,
            seq16(seq),
            frame,
            command as u16,
            params,
            false,
            autocontinue,
        )
        .map_err(|i| {
            self.err(
                &format!("{params_place}[{i}]"),
                "out of range for MISSION_ITEM_INT",
            )
        })
    }
}

fn seq16(seq: usize) -> u16 {
    u16::try_from(seq).unwrap_or(u16::MAX)
}

/// The items of a plan file and how the file names each; `file` names it in errors.
pub fn parse(text: &str, file: &str) -> Result<(MissionItems, Places), FileError> {
    let r = Reader { file };
    let root: Value = serde_json::from_str(text).map_err(|e| {
        r.err(
            &format!("line {} column {}", e.line(), e.column()),
            format!("not JSON: {e}"),
        )
    })?;
    let kind = r.get(&root, "fileType", "")?;
    if kind != "Plan" {
        return Err(r.err("fileType", format!("{kind}: a plan file's is \"Plan\"")));
    }
    let version = r.whole(r.get(&root, "version", "")?, "version", u64::MAX)?;
    if version != PLAN_VERSION {
        return Err(r.err(
            "version",
            format!("{version}: only version {PLAN_VERSION} is read"),
        ));
    }
    let mission = r.get(&root, "mission", "")?;
    let home = r.coordinate(
        r.get(mission, "plannedHomePosition", "mission")?,
        "mission.plannedHomePosition",
        3,
    )?;
    let mut items = MissionItems::default();
    let mut places = Places::default();
    let mission_type = MavMissionType::MAV_MISSION_TYPE_MISSION;
    let home_command = MavCmd::MAV_CMD_NAV_WAYPOINT as u16;
    items.mission.push(r.at(
        mission_type,
        0,
        home_command,
        home,
        0.0,
        "mission.plannedHomePosition",
    )?);
    places.mission.push("mission.plannedHomePosition".into());
    for (i, v) in r
        .array(r.get(mission, "items", "mission")?, "mission.items")?
        .iter()
        .enumerate()
    {
        let place = format!("mission.items[{i}]");
        items.mission.push(r.mission_item(v, i + 1, &place)?);
        places.mission.push(place);
    }
    if let Some(fence) = root.get("geoFence") {
        read_fence(&r, fence, &mut items.fence, &mut places.fence)?;
    }
    if let Some(rally) = root.get("rallyPoints") {
        let points = r.array(r.get(rally, "points", "rallyPoints")?, "rallyPoints.points")?;
        for (i, p) in points.iter().enumerate() {
            let place = format!("rallyPoints.points[{i}]");
            let c = r.coordinate(p, &place, 3)?;
            let list = MavMissionType::MAV_MISSION_TYPE_RALLY;
            items
                .rally
                .push(r.at(list, i, RALLY_POINT, c, 0.0, &place)?);
            places.rally.push(place);
        }
    }
    Ok((items, places))
}

fn read_fence(
    r: &Reader<'_>,
    fence: &Value,
    items: &mut Vec<Item>,
    places: &mut Vec<String>,
) -> Result<(), FileError> {
    let list = MavMissionType::MAV_MISSION_TYPE_FENCE;
    if let Some(polygons) = fence.get("polygons") {
        for (p, polygon) in r.array(polygons, "geoFence.polygons")?.iter().enumerate() {
            let place = format!("geoFence.polygons[{p}]");
            let command =
                r.fence_command(polygon, &place, (POLYGON_INCLUSION, POLYGON_EXCLUSION))?;
            let vertices = r.array(
                r.get(polygon, "polygon", &place)?,
                &format!("{place}.polygon"),
            )?;
            for (v, vertex) in vertices.iter().enumerate() {
                let at = format!("{place}.polygon[{v}]");
                let c = r.coordinate(vertex, &at, 2)?;
                items.push(r.at(list, items.len(), command, c, vertices.len() as f64, &at)?);
                places.push(at);
            }
        }
    }
    if let Some(circles) = fence.get("circles") {
        for (k, circle) in r.array(circles, "geoFence.circles")?.iter().enumerate() {
            let place = format!("geoFence.circles[{k}]");
            let command = r.fence_command(circle, &place, (CIRCLE_INCLUSION, CIRCLE_EXCLUSION))?;
            let shape = r.get(circle, "circle", &place)?;
            let c = r.coordinate(
                r.get(shape, "center", &place)?,
                &format!("{place}.circle.center"),
                2,
            )?;
            let radius = r.number(
                r.get(shape, "radius", &place)?,
                &format!("{place}.circle.radius"),
                false,
            )?;
            items.push(r.at(list, items.len(), command, c, radius, &place)?);
            places.push(place);
        }
    }
    if let Some(point) = fence.get("breachReturn") {
        let c = r.coordinate(point, "geoFence.breachReturn", 3)?;
        items.push(r.at(
            list,
            items.len(),
            RETURN_POINT,
            c,
            0.0,
            "geoFence.breachReturn",
        )?);
        places.push("geoFence.breachReturn".into());
    }
    Ok(())
}

#[cfg(test)]
mod tests;
