//! The battery: a slow discharge by the electronics' idle current and the servos' work.

use super::scenario::BoatConfig;

/// Current drawn by the rudder servo per deg/s of motion, A.
const RUDDER_CURRENT_PER_RATE: f64 = 0.002;
/// Current drawn by the sail winch per full travel per second, A.
const WINCH_CURRENT_PER_RATE: f64 = 1.2;
/// Internal resistance, ohm.
const INTERNAL_RESISTANCE: f64 = 0.15;

/// The battery's state.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Battery {
    capacity_as: f64,
    charge_as: f64,
    full: f64,
    empty: f64,
    idle: f64,
    current: f64,
}

impl Battery {
    /// A full battery of the boat's configuration.
    pub fn new(config: &BoatConfig) -> Self {
        let capacity_as = config.battery_capacity * 3600.0;
        Self {
            capacity_as,
            charge_as: capacity_as,
            full: config.battery_full_voltage,
            empty: config.battery_empty_voltage,
            idle: config.idle_current,
            current: config.idle_current,
        }
    }

    /// Draws current for `dt` s given the servos' speeds (rudder deg/s, sheet travel/s).
    pub fn drain(&mut self, servo_rates: (f64, f64), dt: f64) {
        self.current = self.idle
            + RUDDER_CURRENT_PER_RATE * servo_rates.0
            + WINCH_CURRENT_PER_RATE * servo_rates.1;
        self.charge_as = (self.charge_as - self.current * dt).max(0.0);
    }

    /// State of charge, 0..1.
    pub fn state_of_charge(&self) -> f64 {
        self.charge_as / self.capacity_as
    }

    /// Terminal voltage, V: linear in the state of charge, less the internal drop.
    pub fn voltage(&self) -> f64 {
        self.empty + (self.full - self.empty) * self.state_of_charge()
            - INTERNAL_RESISTANCE * self.current
    }

    /// Current drawn, A.
    pub fn current(&self) -> f64 {
        self.current
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn discharges_slowly_and_more_with_servo_work() {
        let mut idle = Battery::new(&BoatConfig::default());
        let v0 = idle.voltage();
        let mut busy = idle;
        for _ in 0..36_000 {
            idle.drain((0.0, 0.0), 0.1);
            busy.drain((100.0, 0.5), 0.1);
        }
        // One hour at 0.45 A of 2 Ah: about 22 % used.
        assert!(
            (idle.state_of_charge() - 0.775).abs() < 0.01,
            "{}",
            idle.state_of_charge()
        );
        assert!(idle.voltage() < v0 && idle.voltage() > 7.5);
        assert!(busy.state_of_charge() < idle.state_of_charge() - 0.2);
        assert!(busy.current() > idle.current());
    }
}
