//! NMEA sentences joined into epochs by their UTC time, not by when they arrived.
//!
//! A receiver sends several sentences per navigation epoch (u-blox: RMC, VTG, GGA, ...;
//! Trimble: GGA then RMC), all stamped with the epoch's UTC time except VTG, which belongs to
//! the epoch of the timed sentence before it. [`FixAssembler`] collects them by that time and
//! makes one [`Solution`] per epoch:
//! - as soon as the epoch holds a GGA and a speed (RMC or VTG), or every kind of sentence the
//!   receiver sent in its recent epochs (so an RMC-only or GGA-only receiver is served at
//!   once; the first epoch, perhaps joined half way, is not learned from);
//! - otherwise when the next epoch's first sentence arrives.
//!
//! Sentences of an epoch already made into a fix change nothing, so a slow poll that delivers
//! several epochs at once, or a sentence repeated, never duplicates a fix, and speed and course
//! always come from the same epoch as the position.
//!
//! GGA quality maps to [`FixQuality`] as: 0 invalid, 6 dead reckoning, 7 manual and 8
//! simulated to `NoFix`; 1 (and 3, PPS) to `Fix3d` with 4 or more satellites, else `Fix2d`;
//! 2, 4 and 5 (DGPS, RTK) to `Differential`. An epoch without GGA takes its position from RMC:
//! `Fix2d` (RMC does not say 2D or 3D), `Differential` for mode `D`, and no satellite count. A
//! fix without a position keeps the last known latitude and longitude (0, 0 before the first).

use super::nmea::{Date, Gga, KNOT, Rmc, Sentence, UtcTime, Vtg};
use super::solution::{Solution, SolutionSource, UERE_M};
use crate::boat::{FixQuality, GpsFix};

const GGA: u8 = 1;
const RMC: u8 = 2;
const VTG: u8 = 4;
const ZDA: u8 = 8;
/// How many closed epochs the receiver's sentence set is learned from.
const LEARN_EPOCHS: usize = 5;

#[derive(Debug, Clone)]
struct Epoch {
    /// UTC time of day, ms; `None` for sentences without a time.
    key: Option<i64>,
    utc: Option<UtcTime>,
    arrived: f64,
    kinds: u8,
    gga: Option<Gga>,
    rmc: Option<Rmc>,
    vtg: Option<Vtg>,
    emitted: bool,
}

fn key_of(t: &UtcTime) -> i64 {
    (t.seconds_of_day() * 1000.0).round() as i64
}

/// Turns checked sentences into one solution per epoch; see the module documentation.
#[derive(Debug, Clone, Default)]
pub struct FixAssembler {
    open: Option<Epoch>,
    recent: [u8; LEARN_EPOCHS],
    recent_next: usize,
    /// Whether an epoch was closed yet: the first may have been joined half way, and is not
    /// learned from.
    closed_one: bool,
    last_position: Option<(f64, f64)>,
    date: Option<Date>,
    utc: Option<UtcTime>,
}

impl FixAssembler {
    /// An assembler with no history.
    pub fn new() -> Self {
        Self::default()
    }

    /// The latest UTC date and time the receiver sent (ZDA, RMC or GGA).
    pub fn utc(&self) -> (Option<Date>, Option<UtcTime>) {
        (self.date, self.utc)
    }

    /// The last known position (kept by fixes without one).
    pub fn last_position(&self) -> Option<(f64, f64)> {
        self.last_position
    }

    /// Sets the last known position (when another source made the latest fix).
    pub fn set_last_position(&mut self, p: (f64, f64)) {
        self.last_position = Some(p);
    }

    /// The sentence kinds of the receiver's recent epochs.
    fn learned(&self) -> u8 {
        self.recent.iter().fold(0, |a, k| a | k)
    }

    fn close(&mut self, out: &mut Vec<Solution>) {
        if let Some(e) = self.open.take() {
            if !e.emitted
                && let Some(s) = self.solution(&e)
            {
                out.push(s);
            }
            if std::mem::replace(&mut self.closed_one, true) && e.kinds & (GGA | RMC) != 0 {
                self.recent[self.recent_next] = e.kinds;
                self.recent_next = (self.recent_next + 1) % LEARN_EPOCHS;
            }
        }
    }

    /// The epoch a sentence stamped `utc` (or unstamped) belongs to, opened if new.
    fn epoch(&mut self, utc: Option<UtcTime>, now: f64, out: &mut Vec<Solution>) -> &mut Epoch {
        let key = utc.as_ref().map(key_of);
        let same = match (&self.open, key) {
            (Some(e), Some(k)) => e.key == Some(k),
            (Some(_), None) => true,
            (None, _) => false,
        };
        if !same {
            self.close(out);
        }
        self.open.get_or_insert(Epoch {
            key,
            utc,
            arrived: now,
            kinds: 0,
            gga: None,
            rmc: None,
            vtg: None,
            emitted: false,
        })
    }

    /// Takes one sentence received at `now` (s); returns the solutions it completes: none,
    /// one, or (rarely) two when it both closes an unfinished epoch and completes its own.
    pub fn push(&mut self, s: &Sentence, now: f64) -> Vec<Solution> {
        let mut out = Vec::new();
        match s {
            Sentence::Gga(g) => {
                if g.time.is_some() {
                    self.utc = g.time;
                }
                let e = self.epoch(g.time, now, &mut out);
                if e.gga.is_none() {
                    e.gga = Some(*g);
                }
                e.kinds |= GGA;
            }
            Sentence::Rmc(r) => {
                if r.time.is_some() {
                    self.utc = r.time;
                }
                if r.date.is_some() {
                    self.date = r.date;
                }
                let e = self.epoch(r.time, now, &mut out);
                if e.rmc.is_none() {
                    e.rmc = Some(*r);
                }
                e.kinds |= RMC;
            }
            Sentence::Vtg(v) => {
                // VTG has no time: it belongs to the epoch being assembled, if any.
                if let Some(e) = self.open.as_mut() {
                    if e.vtg.is_none() {
                        e.vtg = Some(*v);
                    }
                    e.kinds |= VTG;
                }
            }
            Sentence::Zda(z) => {
                if z.time.is_some() {
                    self.utc = z.time;
                }
                if z.date.is_some() {
                    self.date = z.date;
                }
                if z.time.is_some() {
                    self.epoch(z.time, now, &mut out).kinds |= ZDA;
                }
            }
            Sentence::Other { .. } | Sentence::Unsupported { .. } => return out,
        }
        let learned = self.learned();
        if let Some(e) = self.open.as_ref()
            && !e.emitted
        {
            let sufficient = e.kinds & GGA != 0 && e.kinds & (RMC | VTG) != 0;
            let as_usual = learned & (GGA | RMC) != 0 && e.kinds & learned == learned;
            if (sufficient || as_usual)
                && let Some(sol) = self.solution(&e.clone())
            {
                out.push(sol);
                if let Some(e) = self.open.as_mut() {
                    e.emitted = true;
                }
            }
        }
        out
    }

    fn solution(&mut self, e: &Epoch) -> Option<Solution> {
        let (quality, pos, satellites, accuracy_m) = if let Some(g) = &e.gga {
            let sats = g.satellites.unwrap_or(0);
            let q = match g.quality {
                1 | 3 if sats >= 4 => FixQuality::Fix3d,
                1 | 3 => FixQuality::Fix2d,
                2 | 4 | 5 => FixQuality::Differential,
                _ => FixQuality::NoFix,
            };
            (q, g.position, sats, g.hdop.map(|h| h * UERE_M))
        } else if let Some(r) = &e.rmc {
            let q = match (r.valid, r.mode) {
                (false, _) | (true, Some('N' | 'E')) => FixQuality::NoFix,
                (true, Some('D')) => FixQuality::Differential,
                (true, _) => FixQuality::Fix2d,
            };
            (q, r.position, 0, None)
        } else {
            return None;
        };
        let quality = if pos.is_some() {
            quality
        } else {
            FixQuality::NoFix
        };
        let has = quality.has_position();
        let (lat, lon) = match (pos, has) {
            (Some(p), true) => {
                self.last_position = Some(p);
                p
            }
            _ => self.last_position.unwrap_or((0.0, 0.0)),
        };
        let (speed, course) = if has { motion(e) } else { (0.0, None) };
        Some(Solution {
            fix: GpsFix {
                time: e.arrived,
                lat,
                lon,
                speed_over_ground: speed,
                course_over_ground: course,
                quality,
                satellites,
            },
            utc: e.utc,
            date: self.date,
            accuracy_m: accuracy_m.filter(|_| has),
            source: SolutionSource::Nmea,
        })
    }
}

/// Speed (m/s, 0 when unknown) and course of an epoch, from RMC then VTG.
fn motion(e: &Epoch) -> (f64, Option<f64>) {
    let rmc = e
        .rmc
        .filter(|r| r.valid && r.mode != Some('N'))
        .map(|r| (r.speed_knots.map(|k| k * KNOT), r.course_true));
    let vtg = e.vtg.filter(|v| v.mode != Some('N')).map(|v| {
        let speed = v
            .speed_knots
            .map(|k| k * KNOT)
            .or(v.speed_kmh.map(|k| k / 3.6));
        (speed, v.course_true)
    });
    let speed = rmc.and_then(|m| m.0).or(vtg.and_then(|m| m.0));
    let course = rmc.and_then(|m| m.1).or(vtg.and_then(|m| m.1));
    (speed.unwrap_or(0.0), course.map(sailing::wrap_360))
}
