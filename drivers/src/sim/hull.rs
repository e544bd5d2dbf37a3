//! The Black Python's dynamics in the horizontal plane: surge, sway and yaw, with a
//! quasi-static heel (a first-order lag towards the heel where the righting moment balances
//! the sail's heeling moment).
//!
//! # Model
//! Body axes: x forward, y to starboard, yaw rate positive turning to starboard. Forces:
//! - **Sail**: lift and drag from ArduPilot's table ([`super::foil::sail_coefficients`]) at
//!   the angle of attack between the apparent wind and the sail. The sheet sets the largest
//!   boom angle (18 deg fully in, 90 deg fully out, through the sheeting geometry of
//!   [`HullParams::boom_angle`], fitted so that the reference sail table of sets 2 and 3 gives
//!   angles of attack of 18-28 deg at every wind angle); the sail lies along the apparent wind
//!   up to that angle, so with the wind ahead of the boom it luffs (angle of attack 0: drag
//!   only). Both coefficients are scaled by `sail_efficiency` (twist, low Reynolds number,
//!   mast), the dynamic pressure by `cos^2 heel`. Windage of hull and rig adds drag.
//! - **Keel fin and rudder**: foils with stall ([`super::foil::Foil`]), each in its *local*
//!   flow: the boat's velocity at the foil (including the yaw rate times its lever arm) minus
//!   the wave orbital velocity at its depth and position. Forces go with the square of that
//!   local speed, so the rudder loses its grip when the inflow collapses.
//! - **Hull**: resistance `u|u| (c_f + c_w (u / u_hull)^6)`, steep towards hull speed, in the
//!   water's frame (surface orbital velocity included); lateral and yaw drag; in waves an
//!   added resistance growing with the square of the height, largest heading into them.
//! - **Inertia** with added mass in surge, sway and yaw; the Coriolis terms of body axes.
//!
//! # Calibration
//! Masses and foil sizes are the Black Python's (4 kg, 1 m, fin 0.42 m deep, spade rudder),
//! foil lift slopes from lifting-line theory for their aspect ratios (hull as end plate), stall
//! angles for the low Reynolds numbers (5e4) of a 1 m boat. The free constants were then set
//! by measuring the steady polar with `tests/polar.rs` (a P controller holding the heading, the
//! sheet from the sail table):
//! - `c_f`, `c_w` and `u_hull` so that the resistance is about 0.35 N at 0.75 m/s and 0.8 N at
//!   1.1 m/s (the UliSpeed VPP's drive at 1.107 m/s) and climbs steeply past 1.25 m/s;
//! - `sail_efficiency` so that the boat makes about 0.75 m/s at 50 deg in 2 m/s (the paper);
//! - the boom's angle fully sheeted (18 deg, twist included) so that drive vanishes with the
//!   apparent wind inside about 20 deg: the no-go zone below about 35 deg true;
//! - the sail's centre of effort so that the boat is close to balanced on a reach;
//! - the wave added resistance and drift so that in 2 m/s and 18 cm chop the boat still sails
//!   upwind but a tack from close hauled often stalls head to wind.
//!
//! The figures measured are in the docs of `tests/polar.rs` and `tests/manoeuvres.rs`;
//! `cargo test -p drivers --release --test calibrate -- --ignored --nocapture` prints them again.

use super::foil::{Foil, sail_coefficients};
use super::waves::{G, OrbitalVelocity, Waves};

/// Density of water, kg/m3.
pub const RHO_WATER: f64 = 1000.0;
/// Density of air, kg/m3.
pub const RHO_AIR: f64 = 1.225;

/// The boat's physical constants.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HullParams {
    /// Displacement, kg.
    pub mass: f64,
    /// Added mass in surge, kg.
    pub added_mass_surge: f64,
    /// Added mass in sway, kg.
    pub added_mass_sway: f64,
    /// Yaw moment of inertia, kg m2.
    pub inertia_yaw: f64,
    /// Added yaw inertia, kg m2.
    pub added_inertia_yaw: f64,
    /// Beam, m.
    pub beam: f64,
    /// Friction resistance coefficient, N/(m/s)^2.
    pub c_f: f64,
    /// Wave-making resistance coefficient at hull speed, N/(m/s)^2.
    pub c_w: f64,
    /// Hull speed, m/s.
    pub hull_speed: f64,
    /// Lateral drag of the canoe body (half at the bow point, half at the stern), N/(m/s)^2.
    pub c_sway: f64,
    /// Quadratic yaw drag of the canoe body beyond its two-point lateral drag, N m/(rad/s)^2.
    pub c_yaw: f64,
    /// Linear yaw damping (viscous and radiation), N m/(rad/s).
    pub yaw_damping: f64,
    /// Linear surge and sway damping, N/(m/s), keeps a still boat from drifting for ever.
    pub linear_damping: f64,
    /// Keel fin.
    pub keel: Foil,
    /// Keel's centre of lateral resistance, m ahead of the centre of gravity.
    pub keel_x: f64,
    /// Depth where the keel's flow is evaluated, m.
    pub keel_depth: f64,
    /// Rudder.
    pub rudder: Foil,
    /// Rudder's centre of pressure, m ahead of the centre of gravity (negative: aft).
    pub rudder_x: f64,
    /// Depth where the rudder's flow is evaluated, m.
    pub rudder_depth: f64,
    /// Depth where the hull's own flow is evaluated, m.
    pub hull_depth: f64,
    /// Half the distance between the two points (fore and aft) where the hull's lateral drag
    /// and the waves' sway push act, m.
    pub hull_half_length: f64,
    /// Scale of the sail's lift and drag coefficients.
    pub sail_efficiency: f64,
    /// Sheeting geometry: the largest boom angle (deg, twist included: the sail's mean angle)
    /// at each sheet position, linear in between, from fully in (sheet 0) to fully out.
    pub boom_by_sheet: [(f64, f64); 7],
    /// Sail's centre of effort, m ahead of the centre of gravity.
    pub sail_x: f64,
    /// Height of the sail's centre of effort above the centre of lateral resistance, m.
    pub sail_height: f64,
    /// Windage of hull and rig (drag area), m2.
    pub windage_area: f64,
    /// Righting lever per unit sine of heel, m.
    pub righting_arm: f64,
    /// Time constant of the heel's lag, s.
    pub heel_time_constant: f64,
    /// Added resistance in waves, as a fraction of `rho g (H/2)^2 B`.
    pub wave_added_resistance: f64,
    /// Mean wave drift force along the waves' travel, as a fraction of `rho g (H/2)^2 B`.
    pub wave_drift: f64,
}

/// The Black Python, IOM class.
pub const BLACK_PYTHON: HullParams = HullParams {
    mass: 4.0,
    added_mass_surge: 0.3,
    added_mass_sway: 2.5,
    inertia_yaw: 0.16,
    added_inertia_yaw: 0.08,
    beam: 0.165,
    c_f: 0.40,
    c_w: 0.5,
    hull_speed: 1.25,
    c_sway: 12.0,
    c_yaw: 0.65,
    yaw_damping: 0.05,
    linear_damping: 0.03,
    keel: Foil {
        area: 0.032,
        lift_slope: 4.5,
        stall: 0.192, // 11 deg
        stall_width: 0.07,
        profile_drag: 0.012,
        induced_drag: 0.044,
    },
    keel_x: 0.0,
    keel_depth: 0.2,
    rudder: Foil {
        area: 0.011,
        lift_slope: 4.0,
        stall: 0.227, // 13 deg
        stall_width: 0.07,
        profile_drag: 0.012,
        induced_drag: 0.07,
    },
    rudder_x: -0.40,
    rudder_depth: 0.1,
    hull_depth: 0.03,
    hull_half_length: 0.3,
    sail_efficiency: 0.55,
    // Fitted so that the reference sail table (sets 2 and 3) gives angles of attack of
    // 18-28 deg from close hauled to a broad reach: 40 deg apparent -> sheet 0.052 -> 22 deg.
    boom_by_sheet: [
        (0.0, 18.0),
        (0.0519, 22.0),
        (0.0889, 31.0),
        (0.2222, 57.0),
        (0.4444, 80.0),
        (0.7555, 90.0),
        (1.0, 90.0),
    ],
    sail_x: -0.02,
    sail_height: 0.75,
    windage_area: 0.02,
    righting_arm: 0.30,
    heel_time_constant: 0.4,
    wave_added_resistance: 0.015,
    wave_drift: 0.008,
};

/// The boat's motion state.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct HullState {
    /// Position east, m.
    pub x: f64,
    /// Position north, m.
    pub y: f64,
    /// Heading, rad, compass (0 north, clockwise), in `[0, 2 pi)`.
    pub heading: f64,
    /// Velocity over ground along the bow (surge), m/s.
    pub u: f64,
    /// Velocity over ground to starboard (sway), m/s.
    pub v: f64,
    /// Yaw rate, rad/s, positive to starboard.
    pub r: f64,
    /// Heel, rad, positive with the starboard side down.
    pub heel: f64,
}

/// The sines and cosines one hull step needs of its inputs, `(sin, cos)` each.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StepTrig {
    /// Of the heading, rad.
    pub heading: (f64, f64),
    /// Of the rudder angle, converted to rad.
    pub rudder: (f64, f64),
}

/// What the servos hold.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Controls {
    /// Rudder angle, deg, positive turns the bow to starboard.
    pub rudder_deg: f64,
    /// Sheet, 0 fully in, 1 fully out.
    pub sheet: f64,
}

/// Quantities of one evaluation that the simulator reports as ground truth.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct FlowReport {
    /// Apparent wind angle, deg, `(-180, 180]`.
    pub apparent_wind_angle: f64,
    /// Apparent wind speed, m/s.
    pub apparent_wind_speed: f64,
    /// Sail angle of attack, deg (0 when luffing).
    pub sail_angle_of_attack: f64,
    /// Inflow speed at the rudder, m/s.
    pub rudder_inflow: f64,
    /// Rudder angle of attack, deg.
    pub rudder_angle_of_attack: f64,
}

/// Body components of a world (east, north) vector, for a heading's sine and cosine.
#[inline]
fn to_body(e: f64, n: f64, sin_h: f64, cos_h: f64) -> (f64, f64) {
    (e * sin_h + n * cos_h, e * cos_h - n * sin_h)
}

/// Force of a foil whose chord points along `(cos b, sin b)` in body axes, in a flow `(wx, wy)`
/// (water velocity relative to the foil, body axes). Returns (fx, fy, speed, aoa).
#[inline]
fn foil_force(foil: &Foil, wx: f64, wy: f64, cos_b: f64, sin_b: f64, scale: f64) -> [f64; 4] {
    let speed2 = wx * wx + wy * wy;
    if speed2 < 1e-12 {
        return [0.0; 4];
    }
    let speed = speed2.sqrt();
    // Flow in chord (c) and normal (n) components.
    let wc = wx * cos_b + wy * sin_b;
    let wn = -wx * sin_b + wy * cos_b;
    let aoa = wn.atan2(-wc);
    let (cl, cd) = foil.coefficients(aoa);
    let q = 0.5 * RHO_WATER * foil.area * speed2 * scale;
    // Drag along the flow, lift perpendicular: (wn, -wc) in chord axes.
    let fc = q * (cd * wc + cl * wn) / speed;
    let fnn = q * (cd * wn - cl * wc) / speed;
    [
        fc * cos_b - fnn * sin_b,
        fc * sin_b + fnn * cos_b,
        speed,
        aoa,
    ]
}

/// `heading.rem_euclid(2 pi)`, bit for bit, without the division of the remainder when the
/// heading is already in `[0, 2 pi)` (nearly every step: the remainder is then the heading
/// itself, minus zero included).
fn wrap_tau(heading: f64) -> f64 {
    if (0.0..std::f64::consts::TAU).contains(&heading) {
        heading
    } else {
        heading.rem_euclid(std::f64::consts::TAU)
    }
}

/// Hull resistance along the bow for a speed through the water (odd in `u`).
pub fn hull_resistance(p: &HullParams, u: f64) -> f64 {
    let s = u / p.hull_speed;
    let s2 = s * s;
    u * u.abs() * (p.c_f + p.c_w * s2 * s2 * s2)
}

impl HullParams {
    /// The largest boom angle, deg, the sheet lets the sail take.
    pub fn boom_angle(&self, sheet: f64) -> f64 {
        let s = sheet.clamp(0.0, 1.0);
        for w in self.boom_by_sheet.windows(2) {
            let ((s0, b0), (s1, b1)) = (w[0], w[1]);
            if s <= s1 {
                return b0 + (b1 - b0) * (s - s0) / (s1 - s0);
            }
        }
        self.boom_by_sheet[6].1
    }

    /// Advances the state by `dt` (semi-implicit Euler: velocities from the forces, then the
    /// position from the new velocities) and reports the flow.
    ///
    /// `air` is the true wind's air velocity over ground (east, north), `waves` the sea.
    pub fn step(
        &self,
        s: &mut HullState,
        controls: Controls,
        sail_area: f64,
        air: (f64, f64),
        waves: &Waves,
        dt: f64,
    ) -> FlowReport {
        let trig = StepTrig {
            heading: s.heading.sin_cos(),
            rudder: controls.rudder_deg.to_radians().sin_cos(),
        };
        self.step_with(s, controls, trig, sail_area, air, waves, dt)
    }

    /// [`HullParams::step`] with the sines and cosines of the heading and of the rudder
    /// angle given (`trig`; the simulator keeps them in memos, [`super::memo`]): the same step,
    /// bit for bit, when they are `s.heading.sin_cos()` and
    /// `controls.rudder_deg.to_radians().sin_cos()`.
    #[allow(
        clippy::too_many_arguments,
        reason = "the step's inputs, one of them precomputed"
    )]
    pub fn step_with(
        &self,
        s: &mut HullState,
        controls: Controls,
        trig: StepTrig,
        sail_area: f64,
        air: (f64, f64),
        waves: &Waves,
        dt: f64,
    ) -> FlowReport {
        let (sin_h, cos_h) = trig.heading;
        // One `sin_cos` for both: the bits of `sin` and of `cos`, as
        // `the_heels_sin_cos_is_sin_and_cos_bit_for_bit` checks.
        let (sin_heel, cos_heel) = s.heel.sin_cos();

        // Waves at the keel, at the bow and at the stern (where the rudder is too), in one
        // pass over the wave components.
        let hl = self.hull_half_length;
        let (stern_x, stern_y) = (s.x - sin_h * hl, s.y - cos_h * hl);
        let [orb_keel, orb_bow, orb_stern, orb_rudder] = waves.orbital_velocities_at(&[
            (
                s.x + sin_h * self.keel_x,
                s.y + cos_h * self.keel_x,
                self.keel_depth,
            ),
            (s.x + sin_h * hl, s.y + cos_h * hl, self.hull_depth),
            (stern_x, stern_y, self.hull_depth),
            (stern_x, stern_y, self.rudder_depth),
        ]);
        let body = |o: OrbitalVelocity| to_body(o.east, o.north, sin_h, cos_h);

        // --- Sail and windage.
        let (ax, ay) = to_body(air.0, air.1, sin_h, cos_h);
        let (fx_air, fy_air) = (ax - s.u, ay - s.v);
        let aws2 = fx_air * fx_air + fy_air * fy_air;
        let aws = aws2.sqrt();
        let awa = if aws > 1e-9 {
            (-fy_air).atan2(-fx_air)
        } else {
            0.0
        };
        let awa_abs = awa.abs().to_degrees();
        let boom_max = self.boom_angle(controls.sheet);
        let sail_angle = awa_abs.min(boom_max);
        let aoa = awa_abs - sail_angle;
        let (cl, cd) = sail_coefficients(aoa);
        let q_sail = 0.5 * RHO_AIR * aws2 * cos_heel * cos_heel;
        let (mut sx, mut sy) = (0.0, 0.0);
        if aws > 1e-9 {
            let (ux, uy) = (fx_air / aws, fy_air / aws);
            let sign = if awa >= 0.0 { 1.0 } else { -1.0 };
            let (lx, ly) = (-sign * uy, sign * ux);
            let k = q_sail * sail_area * self.sail_efficiency;
            sx = k * (cd * ux + cl * lx);
            sy = k * (cd * uy + cl * ly);
        }
        let windage = 0.5 * RHO_AIR * self.windage_area * aws;
        let (wx, wy) = (windage * fx_air, windage * fy_air);

        // --- Keel.
        let (okx, oky) = body(orb_keel);
        let keel = foil_force(
            &self.keel,
            okx - s.u,
            oky - (s.v + s.r * self.keel_x),
            1.0,
            0.0,
            cos_heel,
        );

        // --- Rudder: chord turned by -rudder (trailing edge to starboard turns to starboard).
        let (orx, ory) = body(orb_rudder);
        let (sin_d, cos_d) = trig.rudder;
        let rudder = foil_force(
            &self.rudder,
            orx - s.u,
            ory - (s.v + s.r * self.rudder_x),
            cos_d,
            -sin_d,
            cos_heel,
        );

        // --- Hull, in the water's frame: resistance on the mean flow of bow and stern, lateral
        // drag at each (so the waves' sway push differs along the hull and turns it).
        let (obx, oby) = body(orb_bow);
        let (osx, osy) = body(orb_stern);
        let ur = s.u - 0.5 * (obx + osx);
        let vb = s.v + s.r * hl - oby;
        let vs = s.v - s.r * hl - osy;
        let mut hx = -hull_resistance(self, ur) - self.linear_damping * ur;
        let fb = -0.5 * self.c_sway * vb * vb.abs() - 0.5 * self.linear_damping * vb;
        let fs = -0.5 * self.c_sway * vs * vs.abs() - 0.5 * self.linear_damping * vs;
        let hy = fb + fs;
        let hn = hl * (fb - fs) - self.c_yaw * s.r * s.r.abs() - self.yaw_damping * s.r;

        // --- Waves: added resistance (against the motion through the water, largest heading
        // into the waves) and the mean drift force along their travel.
        let (mut dx, mut dy) = (0.0, 0.0);
        if !waves.is_flat() {
            let a = 0.5 * waves.height();
            let scale = RHO_WATER * G * a * a * self.beam;
            let (te, tn) = waves.travel();
            let (tx, ty) = to_body(te, tn, sin_h, cos_h);
            // tx = -1 when heading straight into the waves.
            let head = 0.5 * (1.0 - tx);
            hx -= self.wave_added_resistance * scale * (0.3 + 0.7 * head) * (ur / 0.1).tanh();
            dx = self.wave_drift * scale * tx;
            dy = self.wave_drift * scale * ty;
        }

        let fx = sx + wx + keel[0] + rudder[0] + hx + dx;
        let fy = sy + wy + keel[1] + rudder[1] + hy + dy;
        // Sail centre of effort moves to leeward with heel: drive there turns the bow to windward.
        let sail_y = self.sail_height * sin_heel;
        let n =
            self.sail_x * sy - sail_y * sx + self.keel_x * keel[1] + self.rudder_x * rudder[1] + hn;

        let mx = self.mass + self.added_mass_surge;
        let my = self.mass + self.added_mass_sway;
        let iz = self.inertia_yaw + self.added_inertia_yaw;
        let du = (fx + my * s.v * s.r) / mx;
        let dv = (fy - mx * s.u * s.r) / my;
        let dr = n / iz;
        s.u += du * dt;
        s.v += dv * dt;
        s.r += dr * dt;

        // Quasi-static heel: the righting moment m g GZ sin(heel) balances the side force's
        // moment F h cos(heel).
        let heel_eq = (sy * self.sail_height / (self.mass * G * self.righting_arm)).atan();
        s.heel += (heel_eq - s.heel) * (dt / self.heel_time_constant).min(1.0);

        s.x += (s.u * sin_h + s.v * cos_h) * dt;
        s.y += (s.u * cos_h - s.v * sin_h) * dt;
        s.heading = wrap_tau(s.heading + s.r * dt);

        FlowReport {
            apparent_wind_angle: awa.to_degrees(),
            apparent_wind_speed: aws,
            sail_angle_of_attack: aoa,
            rudder_inflow: rudder[2],
            rudder_angle_of_attack: rudder[3].to_degrees(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sim::scenario::WavesConfig;

    #[test]
    fn the_heading_wraps_as_the_remainder_does_bit_for_bit() {
        let tau = std::f64::consts::TAU;
        for h in [
            0.0,
            -0.0,
            1e-300,
            -1e-300,
            1.0,
            tau - 1e-15,
            tau,
            tau + 1e-15,
            -1e-15,
            -3.0,
            20.0,
            -20.0,
            f64::NAN,
            f64::INFINITY,
        ] {
            assert_eq!(wrap_tau(h).to_bits(), h.rem_euclid(tau).to_bits(), "{h}");
        }
    }

    #[test]
    fn the_heels_sin_cos_is_sin_and_cos_bit_for_bit() {
        // The step takes the heel's sine and cosine from one `sin_cos`: the same bits as the
        // separate calls it replaced, over every heel a hull can take and beyond.
        for i in -200_000..=200_000 {
            let heel = f64::from(i) * 1e-5 + 1.234_567e-9 * f64::from(i % 7);
            let (sin, cos) = heel.sin_cos();
            assert_eq!(sin.to_bits(), heel.sin().to_bits(), "{heel}");
            assert_eq!(cos.to_bits(), heel.cos().to_bits(), "{heel}");
        }
    }

    fn flat() -> Waves {
        Waves::new(&WavesConfig::default(), &[], 0.0, 1)
    }

    #[test]
    fn resistance_rises_steeply_towards_hull_speed() {
        let p = BLACK_PYTHON;
        let r = |u| hull_resistance(&p, u);
        assert!(r(0.75) > 0.2 && r(0.75) < 0.4, "{}", r(0.75));
        assert!(r(1.1) > 0.6 && r(1.1) < 0.9, "{}", r(1.1));
        // From 1.0 to 1.4 m/s the resistance more than triples (plain u^2 would double).
        assert!(r(1.4) > 3.0 * r(1.0), "{} {}", r(1.4), r(1.0));
        assert_eq!(r(-0.5), -r(0.5));
    }

    #[test]
    fn rudder_turns_the_bow_the_commanded_way() {
        let p = BLACK_PYTHON;
        let w = flat();
        for (rudder, sign) in [(20.0, 1.0), (-20.0, -1.0)] {
            let mut s = HullState {
                u: 0.8,
                ..Default::default()
            };
            let c = Controls {
                rudder_deg: rudder,
                sheet: 0.5,
            };
            for _ in 0..25 {
                p.step(&mut s, c, 0.6, (0.0, 0.0), &w, 0.02);
            }
            assert!(s.r * sign > 0.2, "rudder {rudder}: r {}", s.r);
        }
    }

    #[test]
    fn keel_resists_leeway() {
        let p = BLACK_PYTHON;
        let w = flat();
        let mut s = HullState {
            u: 0.8,
            v: -0.1,
            ..Default::default()
        };
        p.step(&mut s, Controls::default(), 0.6, (0.0, 0.0), &w, 0.02);
        assert!(
            s.v > -0.1,
            "sway should be pushed back to starboard: {}",
            s.v
        );
    }

    #[test]
    fn wind_from_the_beam_drives_and_heels_to_leeward() {
        let p = BLACK_PYTHON;
        let w = flat();
        // Heading north, wind from the east (starboard): air moves west.
        let mut s = HullState::default();
        let c = Controls {
            rudder_deg: 0.0,
            sheet: 0.3,
        };
        for _ in 0..100 {
            p.step(&mut s, c, 0.6, (-3.0, 0.0), &w, 0.02);
        }
        assert!(s.u > 0.2, "{}", s.u);
        assert!(s.heel < -0.01, "heels to port: {}", s.heel);
    }
}
