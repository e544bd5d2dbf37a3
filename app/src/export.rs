//! `windward export FILE.tlog --tacks FILE.csv --track FILE.gpx --plot FILE.svg`: a flight log
//! as a CSV of the tack attempts, a GPX 1.1 track and the report's pictures ([`plot`]). The
//! formats are an interface: they are described in the app's README (`app/README.md`, "Flight
//! data"); change them there first.
//!
//! The log is streamed ([`link::tlog::TlogReader`]), never read whole: only a regular file is
//! taken (not `/dev/zero`, a pipe or a folder), and no output may be the log itself or the
//! other output. A log with no frame at all is an error, not an empty export.

use std::borrow::Cow;
use std::fs::File;
use std::io::{self, BufReader, BufWriter, Write};
use std::path::{Path, PathBuf};

use link::Message;
use link::dialect::generated::MavMessage;
use link::dialect::{TackEvent, TackEventKind};
use link::tlog::TlogRecord;

use crate::timefmt::iso8601_us;

pub mod plot;

/// The CSV header row (without its line end).
pub const CSV_HEADER: &str = "time_utc,boat_time_s,kind,procedure,duration_s,tack,attempt,\
true_wind_direction_deg,true_wind_speed_mps,lat_deg,lon_deg";

/// The GPX 1.1 namespace.
pub const GPX_NS: &str = "http://www.topografix.com/GPX/1/1";

/// One WINDWARD_TACK_EVENT with its context.
#[derive(Debug, Clone, PartialEq)]
pub struct TackRow {
    /// When the log recorded it, µs since the Unix epoch.
    pub unix_us: u64,
    /// The event.
    pub event: TackEvent,
    /// True wind (from, deg; speed, m/s) of the latest WINDWARD_SAILING_STATE before it.
    pub wind: Option<(f32, f32)>,
    /// Position (lat, lon, deg) of the latest valid GLOBAL_POSITION_INT before it.
    pub position: Option<(f64, f64)>,
    /// How many track points came before it (its place in [`Flight::track`]).
    pub track_len: usize,
}

/// One track point.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TrackPoint {
    /// When the log recorded it, µs since the Unix epoch.
    pub unix_us: u64,
    /// Latitude, deg.
    pub lat: f64,
    /// Longitude, deg.
    pub lon: f64,
    /// The boat's time since boot, ms (GLOBAL_POSITION_INT's `time_boot_ms`).
    pub boot_ms: u32,
}

/// What an export takes from a log.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Flight {
    /// Tack events, in log order.
    pub tacks: Vec<TackRow>,
    /// Valid positions, in log order.
    pub track: Vec<TrackPoint>,
}

/// Whether a position is one: latitude in [-90, 90], longitude in [-180, 180], not 0,0 (what
/// a receiver without a fix reports).
pub fn valid_position(lat: f64, lon: f64) -> bool {
    lat.is_finite()
        && lon.is_finite()
        && (-90.0..=90.0).contains(&lat)
        && (-180.0..=180.0).contains(&lon)
        && !(lat == 0.0 && lon == 0.0)
}

impl Flight {
    /// Takes the tack events and positions from records (undecodable frames are ignored).
    pub fn from_records(records: impl IntoIterator<Item = TlogRecord>) -> Self {
        let mut f = Self::default();
        let mut wind = None;
        let mut position = None;
        for r in records {
            let Ok(m) = r.frame.message() else { continue };
            match m {
                Message::SailingState(s) => {
                    wind = Some((s.true_wind_direction, s.true_wind_speed));
                }
                Message::TackEvent(event) => f.tacks.push(TackRow {
                    unix_us: r.unix_us,
                    event,
                    wind,
                    position,
                    track_len: f.track.len(),
                }),
                Message::Common(c) => {
                    if let MavMessage::GLOBAL_POSITION_INT(p) = &*c {
                        let (lat, lon) = (f64::from(p.lat) / 1e7, f64::from(p.lon) / 1e7);
                        if valid_position(lat, lon) {
                            position = Some((lat, lon));
                            f.track.push(TrackPoint {
                                unix_us: r.unix_us,
                                lat,
                                lon,
                                boot_ms: p.time_boot_ms,
                            });
                        }
                    }
                }
                _ => {}
            }
        }
        f
    }
}

/// A tack event kind as the CSV writes it.
pub fn kind_csv(k: TackEventKind) -> &'static str {
    match k {
        TackEventKind::Started => "started",
        TackEventKind::Succeeded => "succeeded",
        TackEventKind::Failed => "failed",
        TackEventKind::Abandoned => "abandoned",
        TackEventKind::Completed => "completed",
        TackEventKind::InIrons => "in_irons",
    }
}

/// A CSV field, quoted (RFC 4180) when it holds a comma, a quote or a line break.
pub fn csv_field(s: &str) -> Cow<'_, str> {
    if s.contains([',', '"', '\r', '\n']) {
        Cow::Owned(format!("\"{}\"", s.replace('"', "\"\"")))
    } else {
        Cow::Borrowed(s)
    }
}

fn num(v: Option<f64>, decimals: usize) -> String {
    match v {
        Some(v) if v.is_finite() => format!("{v:.decimals$}"),
        _ => String::new(),
    }
}

/// The CSV fields of a row, in [`CSV_HEADER`] order, unquoted.
pub fn csv_fields(r: &TackRow) -> [String; 11] {
    let e = &r.event;
    [
        iso8601_us(r.unix_us),
        format!("{}.{:03}", e.time_boot_ms / 1000, e.time_boot_ms % 1000),
        kind_csv(e.kind).to_owned(),
        e.procedure_name.clone(),
        num(Some(f64::from(e.duration)), 3),
        e.tack.map_or(String::new(), |t| t.name().to_owned()),
        e.attempt.to_string(),
        num(r.wind.map(|w| f64::from(w.0)), 1),
        num(r.wind.map(|w| f64::from(w.1)), 2),
        num(r.position.map(|p| p.0), 7),
        num(r.position.map(|p| p.1), 7),
    ]
}

/// Writes the tack CSV: the header, then one row per event; CRLF line ends (RFC 4180).
pub fn write_tacks_csv<W: Write>(mut w: W, rows: &[TackRow]) -> io::Result<()> {
    write!(w, "{CSV_HEADER}\r\n")?;
    for r in rows {
        let fields = csv_fields(r);
        let line: Vec<Cow<'_, str>> = fields.iter().map(|f| csv_field(f)).collect();
        write!(w, "{}\r\n", line.join(","))?;
    }
    w.flush()
}

/// Text escaped for XML content and attribute values.
pub fn xml_escape(s: &str) -> Cow<'_, str> {
    if !s.contains(['&', '<', '>', '"', '\'']) {
        return Cow::Borrowed(s);
    }
    let mut o = String::with_capacity(s.len() + 8);
    for c in s.chars() {
        match c {
            '&' => o.push_str("&amp;"),
            '<' => o.push_str("&lt;"),
            '>' => o.push_str("&gt;"),
            '"' => o.push_str("&quot;"),
            '\'' => o.push_str("&apos;"),
            c => o.push(c),
        }
    }
    Cow::Owned(o)
}

/// Writes the track as GPX 1.1: one `trk` named `name` with one `trkseg` of `trkpt`s.
pub fn write_gpx<W: Write>(mut w: W, name: &str, points: &[TrackPoint]) -> io::Result<()> {
    let name = xml_escape(name);
    writeln!(w, r#"<?xml version="1.0" encoding="UTF-8"?>"#)?;
    writeln!(
        w,
        r#"<gpx version="1.1" creator="windward" xmlns="{GPX_NS}" xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:schemaLocation="{GPX_NS} {GPX_NS}/gpx.xsd">"#
    )?;
    writeln!(w, "  <metadata>")?;
    writeln!(w, "    <name>{name}</name>")?;
    if let Some(p) = points.first() {
        writeln!(w, "    <time>{}</time>", iso8601_us(p.unix_us))?;
    }
    writeln!(w, "  </metadata>")?;
    writeln!(w, "  <trk>")?;
    writeln!(w, "    <name>{name}</name>")?;
    writeln!(w, "    <trkseg>")?;
    for p in points {
        writeln!(
            w,
            r#"      <trkpt lat="{:.7}" lon="{:.7}"><time>{}</time></trkpt>"#,
            p.lat,
            p.lon,
            iso8601_us(p.unix_us)
        )?;
    }
    writeln!(w, "    </trkseg>")?;
    writeln!(w, "  </trk>")?;
    writeln!(w, "</gpx>")?;
    w.flush()
}

/// What an export wrote.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Summary {
    /// Whole frames read.
    pub frames: usize,
    /// Bytes of the log skipped (truncated or corrupt).
    pub skipped: usize,
    /// Records stamped before 2000: the logging computer's clock was not set.
    pub unset_clock: usize,
    /// CSV rows written (None: no CSV asked for).
    pub tacks: Option<usize>,
    /// GPX points written (None: no GPX asked for).
    pub points: Option<usize>,
    /// What the picture shows (None: no picture asked for).
    pub plot: Option<plot::PlotSummary>,
}

/// The files an export writes; at least one.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Outputs<'a> {
    /// `--tacks`: the tack attempts as CSV.
    pub tacks: Option<&'a Path>,
    /// `--track`: the track as GPX.
    pub track: Option<&'a Path>,
    /// `--plot`: the report's pictures as SVG.
    pub plot: Option<&'a Path>,
}

impl<'a> Outputs<'a> {
    /// The outputs asked for, with their flags.
    fn named(&self) -> Vec<(&'static str, &'a Path)> {
        [
            ("--tacks", self.tacks),
            ("--track", self.track),
            ("--plot", self.plot),
        ]
        .into_iter()
        .filter_map(|(f, p)| p.map(|p| (f, p)))
        .collect()
    }
}

impl Summary {
    /// What the operator should know about the log read (none when it was whole and dated).
    pub fn warnings(&self, log: &Path) -> Vec<String> {
        let mut w = Vec::new();
        if self.skipped > 0 {
            w.push(format!(
                "{}: {} bytes skipped (truncated or corrupt)",
                log.display(),
                self.skipped
            ));
        }
        if self.unset_clock > 0 {
            w.push(format!(
                "{}: {} of {} frames stamped before 2000: the logging computer's clock was not \
                 set, so their time_utc and GPX times are that clock (1970 plus the time since \
                 it started), not UTC; boat_time_s is the boat's own time",
                log.display(),
                self.unset_clock,
                self.frames
            ));
        }
        w
    }
}

fn create(path: &Path) -> Result<BufWriter<File>, String> {
    File::create(path)
        .map(BufWriter::new)
        .map_err(|e| format!("{}: {e}", path.display()))
}

/// Where a path leads: the file itself when it exists (device and inode on Unix, so a link
/// to it is the same), else its folder's canonical path and its name.
#[derive(Debug, PartialEq, Eq)]
enum Place {
    #[cfg(unix)]
    Inode(u64, u64),
    Path(PathBuf),
}

fn place(p: &Path) -> Place {
    #[cfg(unix)]
    if let Ok(m) = std::fs::metadata(p) {
        use std::os::unix::fs::MetadataExt;
        return Place::Inode(m.dev(), m.ino());
    }
    if let Ok(c) = p.canonicalize() {
        return Place::Path(c);
    }
    let parent = p
        .parent()
        .filter(|d| !d.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    let dir = parent
        .canonicalize()
        .unwrap_or_else(|_| parent.to_path_buf());
    Place::Path(dir.join(p.file_name().unwrap_or_default()))
}

/// Refuses outputs that are the log or each other.
fn check_outputs(log: &Path, outputs: &Outputs<'_>) -> Result<(), String> {
    let input = place(log);
    let named = outputs.named();
    for (i, (flag, out)) in named.iter().enumerate() {
        let here = place(out);
        if here == input {
            return Err(format!(
                "{flag} {}: is the flight log being exported; refusing to overwrite it",
                out.display()
            ));
        }
        if let Some((other, o)) = named[..i].iter().find(|(_, o)| place(o) == here) {
            return Err(format!(
                "{other} {} and {flag} {}: the same file; give each its own",
                o.display(),
                out.display()
            ));
        }
    }
    Ok(())
}

/// Opens the log for streaming: a regular file only.
fn open_log(log: &Path) -> Result<File, String> {
    let m = std::fs::metadata(log).map_err(|e| format!("{}: {e}", log.display()))?;
    if !m.is_file() {
        return Err(format!(
            "{}: not a regular file (a flight log is a .tlog file)",
            log.display()
        ));
    }
    File::open(log).map_err(|e| format!("{}: {e}", log.display()))
}

/// Exports `log` to the files asked for. The log is streamed; nothing is written when it
/// holds no frame at all, or when an output is the log or another output.
pub fn export(log: &Path, outputs: &Outputs<'_>) -> Result<Summary, String> {
    check_outputs(log, outputs)?;
    let Outputs { tacks, track, plot } = *outputs;
    let file = open_log(log)?;
    let mut stream = link::tlog::TlogReader::new(BufReader::new(file));
    let mut frames = 0usize;
    let flight = Flight::from_records(stream.by_ref().inspect(|_| frames += 1));
    if let Some(e) = stream.take_error() {
        return Err(format!("{}: {e}", log.display()));
    }
    let mut summary = Summary {
        frames,
        skipped: usize::try_from(stream.skipped).unwrap_or(usize::MAX),
        unset_clock: usize::try_from(stream.unset_clock).unwrap_or(usize::MAX),
        ..Summary::default()
    };
    if frames == 0 {
        return Err(format!(
            "{}: no MAVLink frame in it ({} bytes skipped): nothing exported",
            log.display(),
            summary.skipped
        ));
    }
    if let Some(p) = tacks {
        write_tacks_csv(create(p)?, &flight.tacks).map_err(|e| format!("{}: {e}", p.display()))?;
        summary.tacks = Some(flight.tacks.len());
    }
    let name = log
        .file_stem()
        .map_or_else(|| "windward".into(), |s| s.to_string_lossy());
    if let Some(p) = track {
        write_gpx(create(p)?, &name, &flight.track).map_err(|e| format!("{}: {e}", p.display()))?;
        summary.points = Some(flight.track.len());
    }
    if let Some(p) = plot {
        let shown = plot::write_svg(create(p)?, &name, &flight)
            .map_err(|e| format!("{}: {e}", p.display()))?;
        summary.plot = Some(shown);
    }
    Ok(summary)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quoting_and_escaping() {
        assert_eq!(csv_field("BasicTack"), "BasicTack");
        assert_eq!(csv_field("a,b"), "\"a,b\"");
        assert_eq!(csv_field("say \"hi\""), "\"say \"\"hi\"\"\"");
        assert_eq!(csv_field("two\nlines"), "\"two\nlines\"");
        assert_eq!(xml_escape("a<b & 'c'"), "a&lt;b &amp; &apos;c&apos;");
    }

    #[test]
    fn positions() {
        assert!(valid_position(50.9, -1.4));
        assert!(!valid_position(0.0, 0.0));
        assert!(!valid_position(91.0, 0.0));
        assert!(!valid_position(10.0, -180.5));
        assert!(!valid_position(f64::NAN, 1.0));
    }
}
