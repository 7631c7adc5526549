//! Time-optimal bang-bang moves: in one dimension from any start velocity to rest at a target,
//! and in two dimensions with the speed and acceleration limited as vectors, both axes arriving
//! together (the limits are split between the axes by an angle found by bisection, as TIGERs
//! do). They are the `trajectory_move` skill and the estimate of the time to reach a point.

use crate::geometry::Vec2;

/// One piece of constant acceleration.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Phase {
    duration: f64,
    acceleration: f64,
}

/// A 1-D profile: start position and velocity and up to five phases (slowing to the limit,
/// braking, accelerating,
/// cruising, decelerating), ending at rest on the target.
#[derive(Debug, Clone, PartialEq)]
pub struct Profile1d {
    start: f64,
    velocity: f64,
    phases: [Phase; 5],
    count: usize,
}

impl Profile1d {
    /// The time-optimal move from `start` with velocity `v0` to rest at `target`, with
    /// `|v| <= v_max` (a start beyond it is brought down) and `|a| <= a_max`.
    pub fn new(start: f64, v0: f64, target: f64, v_max: f64, a_max: f64) -> Profile1d {
        let mut profile = Profile1d {
            start,
            velocity: v0,
            phases: [Phase {
                duration: 0.0,
                acceleration: 0.0,
            }; 5],
            count: 0,
        };
        plan_1d(
            start,
            v0,
            target,
            v_max,
            a_max,
            |sign, duration, acceleration| {
                if duration > 0.0 {
                    profile.phases[profile.count] = Phase {
                        duration,
                        acceleration: acceleration * sign,
                    };
                    profile.count += 1;
                }
            },
        );
        profile
    }

    pub fn duration(&self) -> f64 {
        self.phases[..self.count].iter().map(|p| p.duration).sum()
    }

    /// Position and velocity at time `t` (at rest on the target after the end).
    pub fn at(&self, t: f64) -> (f64, f64) {
        let (mut x, mut v) = (self.start, self.velocity);
        let mut left = t.max(0.0);
        for p in &self.phases[..self.count] {
            let dt = left.min(p.duration);
            x += v * dt + 0.5 * p.acceleration * dt * dt;
            v += p.acceleration * dt;
            left -= dt;
            if left <= 0.0 {
                return (x, v);
            }
        }
        (x, 0.0)
    }

    /// Where the profile ends.
    pub fn end(&self) -> f64 {
        self.at(f64::INFINITY).0
    }
}

/// The phases of the time-optimal 1-D move, in order: `push(sign, duration, acceleration)`
/// for each (a duration may be zero; the acceleration is towards +d, `sign` turns it back).
/// `Profile1d::new` keeps them, `duration_1d` sums them: one plan for both.
fn plan_1d(
    start: f64,
    v0: f64,
    target: f64,
    v_max: f64,
    a_max: f64,
    mut push: impl FnMut(f64, f64, f64),
) {
    let (v_max, a) = (v_max.max(1e-9), a_max.max(1e-9));
    // Work towards +d; `sign` turns the phases back.
    let d0 = target - start;
    let sign = if d0 >= 0.0 { 1.0 } else { -1.0 };
    let (mut d, mut v) = (d0 * sign, v0 * sign);
    if v > v_max {
        // Faster than allowed towards the target: down to the limit first.
        push(sign, (v - v_max) / a, -a);
        d -= (v * v - v_max * v_max) / (2.0 * a);
        v = v_max;
    }
    let stopping = if v > 0.0 { v * v / (2.0 * a) } else { 0.0 };
    if v < 0.0 || stopping > d {
        // Moving away, or too fast to stop in time: brake to rest first, then a rest-to-rest
        // move from where the robot stopped.
        let brake = v.abs() / a;
        let stopped_at = v * brake - v.signum() * a * brake * brake / 2.0;
        push(sign, brake, -v.signum() * a);
        let remaining = d - stopped_at;
        let dir = remaining.signum();
        let r = remaining.abs();
        let (accel_t, cruise_t) = rest_to_rest_phases(r, v_max, a);
        push(sign, accel_t, dir * a);
        push(sign, cruise_t, 0.0);
        push(sign, accel_t, -dir * a);
    } else {
        // Reachable: accelerate (or slow down to v_max), cruise, decelerate to rest.
        let peak_sq = a * d + v * v / 2.0;
        if peak_sq.sqrt() <= v_max {
            let peak = peak_sq.sqrt();
            push(sign, (peak - v) / a, a);
            push(sign, peak / a, -a);
        } else {
            let d_first = (v_max * v_max - v * v) / (2.0 * a);
            let d_last = v_max * v_max / (2.0 * a);
            push(sign, (v_max - v) / a, a);
            push(sign, (d - d_first - d_last).max(0.0) / v_max, 0.0);
            push(sign, v_max / a, -a);
        }
    }
}

/// Acceleration time (= deceleration time) and cruise time of a rest-to-rest move over `d >= 0`.
fn rest_to_rest_phases(d: f64, v_max: f64, a: f64) -> (f64, f64) {
    if d < v_max * v_max / a {
        ((d / a).sqrt(), 0.0)
    } else {
        (v_max / a, d / v_max - v_max / a)
    }
}

/// The 1-D time-optimal duration (see `Profile1d::new`).
pub fn time_1d(distance: f64, v0: f64, v_max: f64, a_max: f64) -> f64 {
    Profile1d::new(0.0, v0, distance, v_max, a_max).duration()
}

/// A 2-D move with vector limits: each axis gets the share `cos alpha` / `sin alpha` of the
/// limits, with `alpha` chosen so both arrive at once.
#[derive(Debug, Clone, PartialEq)]
pub struct Profile2d {
    pub x: Profile1d,
    pub y: Profile1d,
}

impl Profile2d {
    pub fn new(start: Vec2, v0: Vec2, target: Vec2, v_max: f64, a_max: f64) -> Profile2d {
        let make = |(s, c): (f64, f64)| {
            (
                Profile1d::new(start.x, v0.x, target.x, v_max * c, a_max * c),
                Profile1d::new(start.y, v0.y, target.y, v_max * s, a_max * s),
            )
        };
        // T_x grows with alpha (less of the limits for x), T_y shrinks: bisect on the sign of
        // the difference.
        let (x, y) = synchronise(make, Profile1d::duration);
        Profile2d { x, y }
    }

    pub fn duration(&self) -> f64 {
        self.x.duration().max(self.y.duration())
    }

    /// Position and velocity at time `t`.
    pub fn at(&self, t: f64) -> (Vec2, Vec2) {
        let (x, vx) = self.x.at(t);
        let (y, vy) = self.y.at(t);
        (Vec2::new(x, y), Vec2::new(vx, vy))
    }
}

/// The time to move from `start` (velocity `v0`) to rest at `target` under vector limits:
/// `Profile2d::new(..).duration()` to the bit (a test checks), without building the profiles
/// (the assignment asks for it 36 times a frame).
pub fn time_to_reach(start: Vec2, v0: Vec2, target: Vec2, v_max: f64, a_max: f64) -> f64 {
    let durations = |(s, c): (f64, f64)| {
        (
            duration_1d(start.x, v0.x, target.x, v_max * c, a_max * c),
            duration_1d(start.y, v0.y, target.y, v_max * s, a_max * s),
        )
    };
    let (x, y) = synchronise(durations, |d: &f64| *d);
    x.max(y)
}

/// The split of the limits between the axes (an angle `alpha`: its cos for x, its sin for y)
/// at which both axes take as long: `make((sin, cos))` gives the two axes' plans, `duration` a
/// plan's time. An axis's time goes as a power (1/2 to 1) of its share of the limits, so the
/// log of the ratio of the two times is nearly linear in `beta = ln tan alpha`: its root,
/// bracketed by the two ends, is found in that variable by regula falsi with the Illinois step
/// (an end that stays is halved in weight), a handful of plans where halving the bracket in
/// `alpha` took some twenty (the planner builds thousands a frame). When one axis takes longer
/// at both ends (it alone moves), that end.
fn synchronise<T>(make: impl Fn((f64, f64)) -> (T, T), duration: impl Fn(&T) -> f64) -> (T, T) {
    const TOLERANCE_S: f64 = 1e-6;
    // alpha from 1e-4 to pi/2 - 1e-4: tan alpha from 1e-4 to 1e4.
    const BETA_END: f64 = 9.210340371976184;
    // sin and cos of alpha from beta, without the angle.
    let split = |beta: f64| {
        let t = beta.exp();
        let c = 1.0 / (1.0 + t * t).sqrt();
        (t * c, c)
    };
    let (mut lo, mut hi) = (-BETA_END, BETA_END);
    let at_lo = make(split(lo));
    if duration(&at_lo.0) - duration(&at_lo.1) >= -TOLERANCE_S {
        return at_lo;
    }
    let at_hi = make(split(hi));
    if duration(&at_hi.0) - duration(&at_hi.1) <= TOLERANCE_S {
        return at_hi;
    }
    // Both axes move (each takes time at some split): the log ratio is finite.
    let log_ratio = |plans: &(T, T)| (duration(&plans.0) / duration(&plans.1)).ln();
    let (mut f_lo, mut f_hi) = (log_ratio(&at_lo), log_ratio(&at_hi));
    // Which end the last step moved: -1 the high one, +1 the low one.
    let mut moved = 0;
    let mut best = at_hi;
    for _ in 0..50 {
        let beta = ((lo * f_hi - hi * f_lo) / (f_hi - f_lo)).clamp(lo, hi);
        best = make(split(beta));
        let difference = duration(&best.0) - duration(&best.1);
        if difference.abs() < TOLERANCE_S || hi - lo < 1e-12 {
            break;
        }
        let f = log_ratio(&best);
        if difference > 0.0 {
            hi = beta;
            f_hi = f;
            if moved == -1 {
                f_lo *= 0.5;
            }
            moved = -1;
        } else {
            lo = beta;
            f_lo = f;
            if moved == 1 {
                f_hi *= 0.5;
            }
            moved = 1;
        }
    }
    best
}

/// `Profile1d::new(..).duration()`: the same phases in the same order, summed as they come.
fn duration_1d(start: f64, v0: f64, target: f64, v_max: f64, a_max: f64) -> f64 {
    let mut total = -0.0;
    plan_1d(start, v0, target, v_max, a_max, |_, duration, _| {
        if duration > 0.0 {
            total += duration;
        }
    });
    total
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn time_to_reach_is_the_profiles_duration_to_the_bit() {
        let mut state = 0x2545_f491_4f6c_dd1du64;
        let mut next = |lo: f64, hi: f64| {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            lo + (hi - lo) * (state >> 11) as f64 / (1u64 << 53) as f64
        };
        for _ in 0..20_000 {
            let start = Vec2::new(next(-5.0, 5.0), next(-3.5, 3.5));
            let target = Vec2::new(next(-5.0, 5.0), next(-3.5, 3.5));
            let v0 = Vec2::new(next(-4.0, 4.0), next(-4.0, 4.0));
            let (v_max, a_max) = (next(0.5, 4.0), next(0.5, 6.0));
            let fast = time_to_reach(start, v0, target, v_max, a_max);
            let full = Profile2d::new(start, v0, target, v_max, a_max).duration();
            assert_eq!(
                fast.to_bits(),
                full.to_bits(),
                "{start:?} {v0:?} {target:?}"
            );
        }
        // And the same numbers for moves without motion.
        let p = Vec2::new(1.0, 2.0);
        assert_eq!(time_to_reach(p, Vec2::zeros(), p, 3.0, 3.0), 0.0);
    }
    use proptest::prelude::*;

    #[test]
    fn rest_to_rest_matches_the_closed_form() {
        // docs/ssl.md: 3 m/s and 3 m/s^2: 1 m in 1.15 s, 4 m in 2.33 s.
        assert!((time_1d(1.0, 0.0, 3.0, 3.0) - 2.0 * (1.0f64 / 3.0).sqrt()).abs() < 1e-12);
        assert!((time_1d(4.0, 0.0, 3.0, 3.0) - (4.0 / 3.0 + 1.0)).abs() < 1e-12);
        assert!((time_1d(-4.0, 0.0, 3.0, 3.0) - 7.0 / 3.0).abs() < 1e-12);
    }

    proptest! {
        #[test]
        fn every_profile_ends_at_rest_on_the_target_within_the_limits(
            start in -5.0f64..5.0, v0 in -4.0f64..4.0, target in -5.0f64..5.0,
            v_max in 0.5f64..4.0, a_max in 0.5f64..6.0,
        ) {
            let p = Profile1d::new(start, v0, target, v_max, a_max);
            let (end, v_end) = p.at(p.duration() + 1e-9);
            prop_assert!((end - target).abs() < 1e-6, "ends at {} not {}", end, target);
            prop_assert!(v_end.abs() < 1e-6);
            // Never faster than the limit once it is reached (a fast start only slows down).
            let mut t = 0.0;
            while t < p.duration() {
                let (_, v) = p.at(t);
                prop_assert!(v.abs() <= v_max.max(v0.abs()) + 1e-9);
                t += 0.01;
            }
        }

        #[test]
        fn a_2d_move_arrives_on_both_axes_together_within_the_vector_limits(
            sx in -4.0f64..4.0, sy in -3.0f64..3.0, tx in -4.0f64..4.0, ty in -3.0f64..3.0,
            vx in -1.5f64..1.5, vy in -1.5f64..1.5,
        ) {
            let p = Profile2d::new(Vec2::new(sx, sy), Vec2::new(vx, vy), Vec2::new(tx, ty), 3.0, 3.0);
            let (end, v) = p.at(p.duration() + 1e-9);
            prop_assert!((end - Vec2::new(tx, ty)).norm() < 1e-5);
            prop_assert!(v.norm() < 1e-6);
            let moving = (Vec2::new(tx, ty) - Vec2::new(sx, sy)).norm() > 0.05;
            if moving && (p.x.duration() > 0.05 && p.y.duration() > 0.05) {
                prop_assert!((p.x.duration() - p.y.duration()).abs() < 1e-3);
            }
        }
    }
}
