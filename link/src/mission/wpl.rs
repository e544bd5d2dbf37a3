//! The `QGC WPL 110` waypoint file of MAVProxy (`wp load` / `wp save`), Mission Planner and
//! QGroundControl: a header line `QGC WPL 110`, then one MISSION item per line, tab separated,
//!
//! ```text
//! seq  current  frame  command  param1  param2  param3  param4  x/lat  y/lon  z/alt  autocontinue
//! ```
//!
//! the first (seq 0) being home. x and y are degrees in a global frame. The file holds the
//! MISSION list only (no fence, no rally points). Read: fields separated by tabs or spaces,
//! blank lines and `#` comments skipped, `\r\n` accepted; every line's seq must be its
//! position.

use super::format::{FileError, file_item, file_params, frame_of};
use super::items::Item;
use crate::dialect::generated::MavMissionType;

/// The header line.
pub const HEADER: &str = "QGC WPL 110";

/// The field names, in order, as errors name them.
const FIELDS: [&str; 12] = [
    "seq",
    "current",
    "frame",
    "command",
    "param1",
    "param2",
    "param3",
    "param4",
    "x (latitude)",
    "y (longitude)",
    "z (altitude)",
    "autocontinue",
];

/// The MISSION items as a `QGC WPL 110` file.
pub fn write(items: &[Item]) -> String {
    let mut out = format!("{HEADER}\n");
    for item in items {
        let p = file_params(item);
        let fields: Vec<String> = [
            item.seq.to_string(),
            u8::from(item.current).to_string(),
            (item.frame as u8).to_string(),
            item.command.to_string(),
        ]
        .into_iter()
        .chain(p.iter().map(|v| v.to_string()))
        .chain([u8::from(item.autocontinue).to_string()])
        .collect();
        out.push_str(&fields.join("\t"));
        out.push('\n');
    }
    out
}

/// The MISSION items of a `QGC WPL 110` file; `file` names it in errors (with the line and
/// field).
pub fn parse(text: &str, file: &str) -> Result<Vec<Item>, FileError> {
    let mut lines = text.lines().enumerate();
    let header = lines.next().map(|(_, l)| l.trim()).unwrap_or_default();
    if header != HEADER {
        return Err(FileError::new(
            file,
            "line 1",
            format!("`{header}`: a waypoint file starts with `{HEADER}`"),
        ));
    }
    let mut items = Vec::new();
    for (n, line) in lines {
        let line = line.trim();
        if line.is_empty() || line.starts_with('#') {
            continue;
        }
        items.push(parse_line(line, n + 1, items.len(), file)?);
    }
    Ok(items)
}

fn parse_line(line: &str, number: usize, seq: usize, file: &str) -> Result<Item, FileError> {
    let fields: Vec<&str> = line.split_whitespace().collect();
    if fields.len() != FIELDS.len() {
        return Err(FileError::new(
            file,
            format!("line {number}"),
            format!(
                "{} fields, {} expected ({})",
                fields.len(),
                FIELDS.len(),
                FIELDS.join(", ")
            ),
        ));
    }
    let err = |i: usize, why: String| {
        FileError::new(
            file,
            format!("line {number}, field {} ({})", i + 1, FIELDS[i]),
            why,
        )
    };
    let whole = |i: usize, max: u64| {
        fields[i]
            .parse::<u64>()
            .ok()
            .filter(|v| *v <= max)
            .ok_or_else(|| {
                err(
                    i,
                    format!("`{}` is not a whole number in [0, {max}]", fields[i]),
                )
            })
    };
    let given = whole(0, 65_535)?;
    if given != seq as u64 {
        return Err(err(
            0,
            format!("{given}, but this is item {seq} (items are numbered from 0, home)"),
        ));
    }
    let current = whole(1, 1)? == 1;
    let frame_number = whole(2, 255)?;
    let frame = frame_of(frame_number)
        .ok_or_else(|| err(2, format!("{frame_number} is not a MAV_FRAME")))?;
    let command = whole(3, 65_535)? as u16;
    let mut params = [0.0; 7];
    for (k, p) in params.iter_mut().enumerate() {
        let i = k + 4;
        *p = fields[i]
            .parse::<f64>()
            .map_err(|_| err(i, format!("`{}` is not a number", fields[i])))?;
    }
    let autocontinue = whole(11, 1)? == 1;
    file_item(
        MavMissionType::MAV_MISSION_TYPE_MISSION,
        seq as u16,
        frame,
        command,
        params,
        current,
        autocontinue,
    )
    .map_err(|k| err(k + 4, "out of range for MISSION_ITEM_INT".into()))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mission::items::to_items;
    use contract::mission::Mission;

    fn mission() -> Mission {
        let path = concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../assets/missions/obstacle.toml"
        );
        Mission::load(path).expect("obstacle.toml")
    }

    #[test]
    fn a_mission_is_written_and_read_back_item_for_item() {
        let items = to_items(&mission()).mission;
        let text = write(&items);
        assert!(text.starts_with("QGC WPL 110\n0\t0\t3\t16\t"), "{text}");
        assert!(
            text.lines().skip(1).all(|l| l.split('\t').count() == 12),
            "{text}"
        );
        assert_eq!(parse(&text, "m.waypoints").expect("reads"), items);
        // MAVProxy and Mission Planner write \r\n, spaces at times, and comments.
        let dos = text.replace('\n', "\r\n").replacen('\t', " ", 3);
        assert_eq!(
            parse(&format!("{dos}\n# end\n\n"), "m").expect("reads"),
            items
        );
    }

    #[test]
    fn a_file_as_mavproxy_saves_one_is_read() {
        // `wp save` of MAVProxy on an ArduPilot Rover: %.8f positions, home first.
        let text = "QGC WPL 110\n\
            0\t1\t0\t16\t0.000000\t0.000000\t0.000000\t0.000000\t50.93500000\t-1.39600000\t0.000000\t1\n\
            1\t0\t3\t16\t0.000000\t2.000000\t0.000000\t0.000000\t50.93517990\t-1.39600000\t0.000000\t1\n";
        let items = parse(text, "rover.txt").expect("reads");
        assert_eq!(items.len(), 2);
        assert!(items[0].current);
        assert_eq!(
            (items[1].x, items[1].y, items[1].params[1]),
            (509_351_799, -13_960_000, 2.0)
        );
    }

    #[test]
    fn errors_name_the_file_the_line_and_the_field() {
        let cases = [
            ("QGC WPL 100\n", "f: line 1: `QGC WPL 100`"),
            (
                "QGC WPL 110\n0\t0\t0\t16\t0\t0\t0\t0\t50\t-1\t0\n",
                "f: line 2: 11 fields, 12 expected",
            ),
            (
                "QGC WPL 110\n1\t0\t0\t16\t0\t0\t0\t0\t50\t-1\t0\t1\n",
                "f: line 2, field 1 (seq): 1, but this is item 0",
            ),
            (
                "QGC WPL 110\n0\t0\t99\t16\t0\t0\t0\t0\t50\t-1\t0\t1\n",
                "f: line 2, field 3 (frame): 99 is not a MAV_FRAME",
            ),
            (
                "QGC WPL 110\n0\t0\t0\t16\tx\t0\t0\t0\t50\t-1\t0\t1\n",
                "f: line 2, field 5 (param1): `x` is not a number",
            ),
            (
                "QGC WPL 110\n0\t0\t0\t16\t0\t0\t0\t0\t500\t-1\t0\t1\n",
                "f: line 2, field 9 (x (latitude)): out of range",
            ),
            (
                "QGC WPL 110\n0\t0\t0\t16\t0\t0\t0\t0\t50\t-1\t0\t2\n",
                "f: line 2, field 12 (autocontinue)",
            ),
        ];
        for (text, words) in cases {
            let e = parse(text, "f").expect_err(text).to_string();
            assert!(e.starts_with(words), "{e}");
        }
    }
}
