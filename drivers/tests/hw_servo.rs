//! Servos: the rudder and sheet maps, pulse limits always clamped, the self-test, and the
//! embedded-hal PWM adapter against embedded-hal-mock.

use drivers::hw::servo::{
    DutyCyclePulse, PulseLimits, PulseOutput, Rudder, RudderMap, SailWinch, Servo, SheetMap,
};
use embedded_hal_mock::eh1::delay::NoopDelay;
use embedded_hal_mock::eh1::pwm::{Mock as PwmMock, Transaction as PwmT};

/// Records every pulse.
#[derive(Default)]
struct Recorder(Vec<f64>);

impl PulseOutput for Recorder {
    type Error = std::convert::Infallible;
    fn set_pulse_us(&mut self, us: f64) -> Result<(), Self::Error> {
        self.0.push(us);
        Ok(())
    }
}

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() < 1e-9
}

#[test]
fn rudder_pulse_follows_the_black_python_formula() {
    let m = RudderMap::default();
    assert!(close(m.pulse(0.0), 1585.0));
    assert!(close(m.pulse(9.0), 1485.0));
    assert!(close(m.pulse(-40.0), 1585.0 + 4000.0 / 9.0));
    // Beyond +-40 deg the angle is clamped first.
    assert!(close(m.pulse(90.0), m.pulse(40.0)));
    assert!(close(m.pulse(f64::NAN), 1585.0));
}

#[test]
fn sheet_pulse_spans_min_to_max() {
    let m = SheetMap::default();
    assert!(close(m.pulse(0.0), 1100.0));
    assert!(close(m.pulse(1.0), 1380.0));
    assert!(close(m.pulse(0.25), 1170.0));
    assert!(close(m.pulse(1.7), 1380.0));
    assert!(close(m.pulse(f64::NAN), 1240.0));
}

#[test]
fn pulse_limits_are_always_clamped() {
    // A rudder whose servo is limited tighter than the +-40 deg range.
    let mut r = Rudder {
        servo: Servo::new(
            Recorder::default(),
            PulseLimits {
                min_us: 1200.0,
                max_us: 1900.0,
            },
        ),
        map: RudderMap::default(),
    };
    assert!(close(r.set_angle(40.0).unwrap(), 1200.0));
    assert!(close(r.set_angle(-40.0).unwrap(), 1900.0));
    assert!(close(r.set_angle(0.0).unwrap(), 1585.0));
    // A raw pulse is clamped too, and NaN becomes the middle of the range.
    assert!(close(r.servo.set_pulse(5000.0).unwrap(), 1900.0));
    assert!(close(r.servo.set_pulse(-1.0).unwrap(), 1200.0));
    assert!(close(r.servo.set_pulse(f64::NAN).unwrap(), 1550.0));
    assert_eq!(r.servo.last_pulse(), Some(1550.0));
    let sent = r.servo.release().0;
    assert!(
        sent.iter().all(|&p| (1200.0..=1900.0).contains(&p)),
        "{sent:?}"
    );

    // A sheet map wider than the winch's limits.
    let mut s = SailWinch {
        servo: Servo::new(
            Recorder::default(),
            PulseLimits {
                min_us: 1150.0,
                max_us: 1350.0,
            },
        ),
        map: SheetMap::default(),
    };
    assert!(close(s.set_sheet(0.0).unwrap(), 1150.0));
    assert!(close(s.set_sheet(1.0).unwrap(), 1350.0));
    assert!(close(s.set_sheet(0.5).unwrap(), 1240.0));
}

#[test]
fn self_test_sweeps_within_limits_and_returns_the_pulses() {
    let limits = PulseLimits {
        min_us: 1100.0,
        max_us: 1380.0,
    };
    let mut servo = Servo::new(Recorder::default(), limits);
    let sent = servo.self_test(&mut NoopDelay, 2, 300).unwrap();
    assert_eq!(
        sent,
        vec![1240.0, 1170.0, 1100.0, 1240.0, 1380.0, 1310.0, 1240.0]
    );
    assert_eq!(servo.release().0, sent);
}

#[test]
fn duty_cycle_adapter_against_mock_pwm() {
    // 20 ms period, 16-bit duty: 1500 us is 7.5 % = 4915.
    let expectations = [
        PwmT::max_duty_cycle(65535),
        PwmT::set_duty_cycle(4915),
        PwmT::max_duty_cycle(65535),
        PwmT::set_duty_cycle(6881),
    ];
    let mut pwm = PwmMock::new(&expectations);
    let mut servo = Servo::new(
        DutyCyclePulse::new(&mut pwm, 20_000.0),
        PulseLimits {
            min_us: 1000.0,
            max_us: 2100.0,
        },
    );
    servo.set_pulse(1500.0).unwrap();
    // 2500 us is clamped to 2100 us = 10.5 % = 6881.
    servo.set_pulse(2500.0).unwrap();
    let _ = servo.release();
    pwm.done();
}
