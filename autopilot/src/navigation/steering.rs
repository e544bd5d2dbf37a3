//! What a task asks for, the settings of the navigation (declared with the mission file in
//! `contract::mission`), and the geometry of sailing relative to the wind shared by every task.

pub use contract::mission::NavConfig;
use sailing::{Tack, signed_difference, wrap_360};

/// What a task wants the boat to do at this step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Steer {
    /// Steer this compass heading. The runner first orders a change of tack when turning to it
    /// would take the bow through the wind, and never passes on a heading inside the no-go
    /// zone (it is moved out to close hauled on its own side).
    Heading(f64),
    /// Sail on this tack at this heading; a change of tack is ordered first when the boat is
    /// on the other one.
    OnTack {
        /// The tack wanted.
        tack: Tack,
        /// The heading on that tack, degrees.
        heading: f64,
    },
}

/// What the tasks know of the wind and of the boat's tack at this step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SailCtx {
    /// Planning wind direction (where it comes from), degrees.
    pub wind: f64,
    /// The tack the navigation holds the boat to be on (the tack sought while a change of tack
    /// is under way).
    pub tack: Tack,
    /// Whether a change of tack ordered by the navigation is under way.
    pub tacking: bool,
}

/// The close-hauled heading on `tack` in a wind from `wind`, degrees `[0, 360)`.
///
/// On starboard tack the wind comes over the starboard bow, so the heading is to port of the
/// wind: `wind - beating_angle`; on port tack `wind + beating_angle`.
pub fn close_hauled(tack: Tack, wind: f64, beating_angle: f64) -> f64 {
    wrap_360(wind - tack.sign() * beating_angle)
}

/// The heading at `angle` degrees off the wind on `tack`, `[0, 360)`.
pub fn heading_on_tack(tack: Tack, wind: f64, angle: f64) -> f64 {
    close_hauled(tack, wind, angle)
}

/// The signed angle of `heading` off the wind, `(-180, 180]`: positive when the heading is to
/// starboard (clockwise) of the wind's direction, i.e. on port tack.
pub fn off_wind(heading: f64, wind: f64) -> f64 {
    signed_difference(heading, wind)
}

/// `heading` moved out of the no-go zone: a heading closer than `beating_angle` to the wind
/// becomes close hauled on its own side; any other heading is returned unchanged.
pub fn out_of_no_go(heading: f64, wind: f64, beating_angle: f64) -> f64 {
    let off = off_wind(heading, wind);
    if off.abs() >= beating_angle {
        return wrap_360(heading);
    }
    let tack = Tack::from_heading(heading, wind);
    close_hauled(tack, wind, beating_angle)
}

/// The sailable heading on `tack` nearest to `bearing`: the bearing itself when it is on that
/// tack and out of the no-go zone, else close hauled or dead downwind, whichever is nearer.
pub fn clamp_to_tack(bearing: f64, tack: Tack, wind: f64, beating_angle: f64) -> f64 {
    let h = out_of_no_go(bearing, wind, beating_angle);
    if Tack::from_heading(h, wind) == tack {
        return h;
    }
    let close = heading_on_tack(tack, wind, beating_angle);
    let run = wrap_360(wind + 180.0);
    if signed_difference(bearing, close).abs() <= signed_difference(bearing, run).abs() {
        close
    } else {
        run
    }
}

/// Whether turning the shortest way from `from` to `to` takes the bow through the wind's eye.
///
/// A turn of exactly 180 degrees is taken clockwise, as [`signed_difference`] resolves it.
pub fn turn_crosses_wind(from: f64, to: f64, wind: f64) -> bool {
    let turn = signed_difference(to, from);
    let to_wind = signed_difference(wind, from);
    if turn == 0.0 || to_wind == 0.0 {
        return false;
    }
    turn.signum() == to_wind.signum() && to_wind.abs() < turn.abs()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn close_hauled_headings() {
        // Wind from the north: starboard tack heads north-west, port tack north-east.
        assert_eq!(close_hauled(Tack::Starboard, 0.0, 50.0), 310.0);
        assert_eq!(close_hauled(Tack::Port, 0.0, 50.0), 50.0);
        assert_eq!(Tack::from_heading(310.0, 0.0), Tack::Starboard);
        assert_eq!(Tack::from_heading(50.0, 0.0), Tack::Port);
        assert_eq!(close_hauled(Tack::Port, 350.0, 45.0), 35.0);
    }

    #[test]
    fn no_go_headings_are_moved_out() {
        assert_eq!(out_of_no_go(10.0, 0.0, 50.0), 50.0);
        assert_eq!(out_of_no_go(355.0, 0.0, 50.0), 310.0);
        assert_eq!(out_of_no_go(120.0, 0.0, 50.0), 120.0);
        assert_eq!(out_of_no_go(60.0, 0.0, 50.0), 60.0);
    }

    #[test]
    fn turns_through_the_wind() {
        assert!(turn_crosses_wind(310.0, 50.0, 0.0));
        assert!(turn_crosses_wind(50.0, 310.0, 0.0));
        assert!(
            !turn_crosses_wind(100.0, 260.0, 0.0),
            "a gybe, through downwind"
        );
        assert!(!turn_crosses_wind(310.0, 270.0, 0.0));
        assert!(
            turn_crosses_wind(310.0, 120.0, 0.0),
            "170 deg clockwise through north"
        );
        assert!(
            !turn_crosses_wind(0.0, 50.0, 0.0),
            "starting head to wind is no crossing"
        );
    }
}
