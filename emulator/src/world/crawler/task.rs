//! The crawler's learning task as the paper frames it: 4 arm-position states x 4 actions, one action
//! every 60 / 83 s, the reward the wheel's velocity. The pins are those of firmware/io-server's qbert
//! map (robots/qbert.h), which crawler-q uses too.

use super::body::Arm;
use crate::board::{Pin, PortName};

/// States: which arms stand forward of their shoulders.
pub const STATES: usize = 4;
/// Actions: each moves one arm to one of its two positions (robots/qbert.h's ROBOT_ACTIONS).
pub const ACTIONS: usize = 4;
/// Servo angle of a joint's low position, degrees (ROBOT_ARM_LOW_DEG).
pub const ARM_LOW_DEG: f64 = 60.0;
/// Servo angle of a joint's high position, degrees (ROBOT_ARM_HIGH_DEG).
pub const ARM_HIGH_DEG: f64 = 120.0;
/// What each action does: the arm and the servo angle it is sent to. With the left servo mounted so
/// that 120 degrees swings its arm back and the right one mirror-mounted:
/// 0 = left arm back (a left stroke), 1 = left arm forward (a left reach), 2 = right arm forward (a right
/// reach), 3 = right arm back (a right stroke).
pub const ACTION_TABLE: [(Arm, f64); ACTIONS] =
    [(Arm::Left, ARM_HIGH_DEG), (Arm::Left, ARM_LOW_DEG), (Arm::Right, ARM_HIGH_DEG), (Arm::Right, ARM_LOW_DEG)];
/// The paper's learned policy, state by state (its Figure 7): in this numbering it paddles the right arm
/// (states 0 and 2) while the left one stands back as an anchor, and brings the left arm back first from
/// the states where it stands forward (1 and 3).
pub const PAPER_POLICY: [usize; STATES] = [2, 0, 3, 0];
/// Actions a minute in the paper.
pub const ACTIONS_PER_MINUTE: f64 = 83.0;
/// Seconds between two actions (the firmware's CRAWLER_PERIOD_MS, 723 ms).
pub const ACTION_PERIOD_S: f64 = 0.723;
/// Actions of the learning phase in the paper (4 min 50 s at 83 a minute).
pub const LEARNING_ACTIONS: usize = 400;

/// The left arm's servo: pin 9 = PB1 (ROBOT_SHOULDER_PIN).
pub const LEFT_SERVO_PIN: Pin = Pin::new(PortName::B, 1);
/// The right arm's servo: pin 10 = PB2 (ROBOT_ELBOW_PIN).
pub const RIGHT_SERVO_PIN: Pin = Pin::new(PortName::B, 2);
/// Encoder channel A: pin 2 = PD2 (INT0).
pub const ENCODER_A_PIN: Pin = Pin::new(PortName::D, 2);
/// Encoder channel B: pin 3 = PD3 (ROBOT_ENCODER_B_PIN).
pub const ENCODER_B_PIN: Pin = Pin::new(PortName::D, 3);
/// The red "learning" LED: pin 7 = PD7 (ROBOT_RED_LED_PIN).
pub const RED_LED_PIN: Pin = Pin::new(PortName::D, 7);
/// The green "done, exploiting" LED: pin 8 = PB0 (ROBOT_GREEN_LED_PIN).
pub const GREEN_LED_PIN: Pin = Pin::new(PortName::B, 0);
/// Servo pulse of 0 degrees, us (ROBOT_SERVO_MIN_US).
pub const SERVO_MIN_US: f64 = 544.0;
/// Servo pulse of 180 degrees, us (ROBOT_SERVO_MAX_US).
pub const SERVO_MAX_US: f64 = 2400.0;
/// Pulses outside this range (us) are not servo commands and are ignored.
pub const SERVO_PULSE_RANGE_US: (f64, f64) = (400.0, 2600.0);

/// Servo angle (degrees, clamped to 0..180) of a pulse width.
pub fn angle_of_pulse(width_us: f64) -> f64 {
    ((width_us - SERVO_MIN_US) / (SERVO_MAX_US - SERVO_MIN_US) * 180.0).clamp(0.0, 180.0)
}

/// The state of two servo angles: bit 0 the left arm forward, bit 1 the right arm forward.
pub fn state_of(left_deg: f64, right_deg: f64) -> usize {
    usize::from(Arm::Left.forward_deg(left_deg) > 0.0) | usize::from(Arm::Right.forward_deg(right_deg) > 0.0) << 1
}

/// The state an action leads to from `state` (the arms are deterministic).
pub fn next_state(state: usize, action: usize) -> usize {
    match action {
        0 => state & !1,
        1 => state | 1,
        2 => state | 2,
        _ => state & !2,
    }
}

/// The cycle a deterministic policy falls into from `start`: the states visited once it repeats.
pub fn policy_cycle(policy: &[usize; STATES], start: usize) -> Vec<usize> {
    let mut seen = Vec::new();
    let mut s = start % STATES;
    while !seen.contains(&s) {
        seen.push(s);
        s = next_state(s, policy[s] % ACTIONS);
    }
    let first = seen.iter().position(|x| *x == s).unwrap_or(0);
    seen.split_off(first)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn actions_move_the_arms_the_state_says() {
        for s in 0..STATES {
            for (a, (arm, deg)) in ACTION_TABLE.iter().enumerate() {
                let (mut l, mut r) = (
                    if s & 1 != 0 { ARM_LOW_DEG } else { ARM_HIGH_DEG },
                    if s & 2 != 0 { ARM_HIGH_DEG } else { ARM_LOW_DEG },
                );
                assert_eq!(state_of(l, r), s);
                match arm {
                    Arm::Left => l = *deg,
                    Arm::Right => r = *deg,
                }
                assert_eq!(state_of(l, r), next_state(s, a), "state {s} action {a}");
            }
        }
        assert_eq!(policy_cycle(&PAPER_POLICY, 3), vec![2, 0]);
        assert!((angle_of_pulse(1472.0) - 90.0).abs() < 1e-9);
    }
}
