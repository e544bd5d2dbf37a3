//! The ranges of the numbers given on the command line and in the run configuration, and the
//! flag parsers that enforce them.
//!
//! Each flag refuses a value outside its range before anything runs, naming the flag: a
//! `--duration 1e12` would otherwise simulate for days, `--control-hz 1e-300` would never
//! step, and `--threads 18446744073709551615` would try to start that many threads.

use sailing::Bounds;
use sailing::bounds::show;

/// Control steps per second (`--control-hz`, `control_hz`): from 1 Hz (the helm's PID and the
/// tack watch need several steps a second) to 100 Hz (above the sensors' rates).
pub const CONTROL_HZ: Bounds = Bounds::closed(1.0, 100.0);
/// Simulated seconds of a run (`--duration`): from 1 s to a week, as a scenario's `duration`
/// ([`drivers::sim::scenario::DURATION_S`]).
pub const DURATION_S: Bounds = drivers::sim::scenario::DURATION_S;
/// Simulated seconds per wall second (`--speed`): from 0.01 (a slow-motion look) to 1000.
pub const SPEED: Bounds = Bounds::closed(0.01, 1000.0);
/// Seconds of turning the vane in `calibrate wind-vane` (`--seconds`): 5 s to 10 min.
pub const CALIBRATION_S: Bounds = Bounds::closed(5.0, 600.0);
/// Seeds per scenario and strategy (`eval --seeds`): 1 to 10,000 (100 take 3 min here).
pub const SEEDS: (u64, u64) = (1, 10_000);
/// Worker threads (`eval --threads`): 1 to 256; more than the runs to do are not started.
pub const THREADS: (u64, u64) = (1, 256);

fn number(flag: &str, text: &str, bounds: Bounds, unit: &str) -> Result<f64, String> {
    let v: f64 = text
        .trim()
        .parse()
        .map_err(|_| format!("{flag}: expected a number of {unit}, got {text:?}"))?;
    if bounds.contains(v) {
        Ok(v)
    } else {
        Err(format!(
            "{flag}: must be within {bounds} {unit}, got {}",
            show(v)
        ))
    }
}

fn whole(flag: &str, text: &str, (lo, hi): (u64, u64)) -> Result<u64, String> {
    let v: u64 = text.trim().parse().map_err(|_| {
        format!("{flag}: expected a whole number within [{lo}, {hi}], got {text:?}")
    })?;
    if (lo..=hi).contains(&v) {
        Ok(v)
    } else {
        Err(format!(
            "{flag}: must be a whole number within [{lo}, {hi}], got {v}"
        ))
    }
}

/// Parses `--control-hz` ([`CONTROL_HZ`]).
pub fn control_hz(text: &str) -> Result<f64, String> {
    number("--control-hz", text, CONTROL_HZ, "Hz")
}

/// Parses `--duration` ([`DURATION_S`]).
pub fn duration_s(text: &str) -> Result<f64, String> {
    number("--duration", text, DURATION_S, "seconds")
}

/// Parses `--speed` ([`SPEED`]).
pub fn speed(text: &str) -> Result<f64, String> {
    number("--speed", text, SPEED, "simulated seconds per second")
}

/// Parses `calibrate --seconds` ([`CALIBRATION_S`]).
pub fn calibration_s(text: &str) -> Result<f64, String> {
    number("--seconds", text, CALIBRATION_S, "seconds")
}

/// Parses `eval --seeds` ([`SEEDS`]).
pub fn seeds(text: &str) -> Result<u64, String> {
    whole("--seeds", text, SEEDS)
}

/// Parses `eval --threads` ([`THREADS`]).
pub fn threads(text: &str) -> Result<usize, String> {
    let n = whole("--threads", text, THREADS)?;
    usize::try_from(n).map_err(|_| format!("--threads: {n} is too many for this machine"))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Values that pass the number syntax but make no sense for any flag: the shared absurd
    /// numbers, and the spellings a flag parser must also refuse (`-0`, `NaN`, 2^64).
    fn absurd() -> Vec<&'static str> {
        sailing::testkit::family(&["-0", "NaN", "18446744073709551616"])
    }

    #[test]
    fn every_real_flag_refuses_absurd_values_with_its_name() {
        type Parser = fn(&str) -> Result<f64, String>;
        let flags: [(&str, Parser, Bounds); 4] = [
            ("--control-hz", control_hz, CONTROL_HZ),
            ("--duration", duration_s, DURATION_S),
            ("--speed", speed, SPEED),
            ("--seconds", calibration_s, CALIBRATION_S),
        ];
        for (flag, parse, bounds) in flags {
            for text in absurd().into_iter().chain(["x", "", "10 s"]) {
                let inside = text.parse::<f64>().is_ok_and(|v| bounds.contains(v));
                match parse(text) {
                    Ok(v) => assert!(inside && bounds.contains(v), "{flag} {text} accepted"),
                    Err(e) => {
                        assert!(!inside, "{flag} {text}: {e}");
                        assert!(e.starts_with(&format!("{flag}: ")), "{e}");
                    }
                }
            }
            assert_eq!(parse(&bounds.hi().to_string()), Ok(bounds.hi()), "{flag}");
        }
        assert_eq!(
            duration_s("1e12"),
            Err("--duration: must be within [1, 604800] seconds, got 1e12".into())
        );
        assert_eq!(
            control_hz("1e-300"),
            Err("--control-hz: must be within [1, 100] Hz, got 1e-300".into())
        );
        assert_eq!(control_hz("10"), Ok(10.0));
        assert_eq!(duration_s("1800"), Ok(1800.0));
    }

    #[test]
    fn whole_number_flags_are_bounded() {
        for text in absurd().into_iter().chain(["257", "100000", "1.5", "x"]) {
            let e = threads(text).expect_err(text);
            assert!(e.starts_with("--threads: "), "{e}");
        }
        assert_eq!(
            threads("18446744073709551615"),
            Err(
                "--threads: must be a whole number within [1, 256], got 18446744073709551615"
                    .into()
            )
        );
        assert_eq!(threads("2"), Ok(2));
        assert_eq!(threads("256"), Ok(256));
        for text in ["0", "10001", "18446744073709551615", "-3", "1e3"] {
            let e = seeds(text).expect_err(text);
            assert!(e.starts_with("--seeds: "), "{e}");
        }
        assert_eq!(seeds("100"), Ok(100));
    }
}
