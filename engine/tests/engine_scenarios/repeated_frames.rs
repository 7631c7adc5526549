//! A frame the simulator sent again (its answer was lost) is answered again with the same
//! answer, without running the team a second time; a late copy of an older frame is dropped; a
//! simulator reset (time back) is still taken; copies of a refused frame never confirm its
//! clock jump.

use crate::support;

use crate::support::{FakeCommand, FakeSpec};
use engine::node::TeamNode;
use lcm_rs::{Lcm, Subscription};
use msgs::channels;
use msgs::stp::{TeamCommands, Telemetry, VisionFrame};

type Node = TeamNode<engine::team::Team<FakeCommand, FakeSpec>>;

fn new_node() -> (Node, Lcm) {
    let lcm = Lcm::new("memq://").expect("memq");
    let node = TeamNode::new(support::waiting_team(), lcm.clone()).expect("node");
    (node, lcm)
}

/// Frame `n` at `t` s with our robot 0 at `x`.
fn frame(n: i64, t: f64, x: f64) -> VisionFrame {
    support::one_robot_frame(n, t, x)
}

struct Wire {
    lcm: Lcm,
    commands: Subscription<lcm_rs::Received<TeamCommands>>,
    telemetry: Subscription<lcm_rs::Received<Telemetry>>,
}

impl Wire {
    fn new(lcm: &Lcm) -> Wire {
        let commands = lcm
            .subscribe_message::<TeamCommands>(channels::COMMANDS_YELLOW)
            .expect("subscribe");
        let telemetry = lcm
            .subscribe_message::<Telemetry>(channels::TELEMETRY_YELLOW)
            .expect("subscribe");
        commands.set_queue_capacity(0);
        telemetry.set_queue_capacity(0);
        Wire {
            lcm: lcm.clone(),
            commands,
            telemetry,
        }
    }

    /// Sends `frames`, lets the node pump once, and returns what it answered.
    fn exchange(
        &self,
        node: &mut Node,
        frames: &[VisionFrame],
    ) -> (usize, Vec<TeamCommands>, Vec<Telemetry>) {
        for f in frames {
            self.lcm
                .publish_message(channels::VISION, f)
                .expect("publish");
        }
        self.lcm.handle_pending().expect("dispatch");
        let answered = node.pump().expect("pump");
        self.lcm.handle_pending().expect("dispatch");
        let commands = self.commands.drain().into_iter().map(|m| m.message);
        let telemetry = self.telemetry.drain().into_iter().map(|m| m.message);
        (answered, commands.collect(), telemetry.collect())
    }
}

#[test]
fn a_repeated_frame_gets_the_same_answer_and_the_team_runs_once() {
    let (mut node, lcm) = new_node();
    let wire = Wire::new(&lcm);
    let (n, first, first_telemetry) = wire.exchange(&mut node, &[frame(1, 0.01, 0.0)]);
    assert_eq!((n, first.len(), first_telemetry.len()), (1, 1, 1));
    // The same frame again (its answer was lost): the same answer, the team not run again.
    let (n, again, again_telemetry) = wire.exchange(&mut node, &[frame(1, 0.01, 0.0)]);
    assert_eq!(n, 1);
    assert_eq!(again, first);
    assert_eq!(again_telemetry, first_telemetry);
    assert_eq!(node.frames(), 1);
    assert_eq!(node.counts().answers_resent, 1);

    // A team that never saw the copy answers the next frame exactly as this one does.
    let (mut other, other_lcm) = new_node();
    let other_wire = Wire::new(&other_lcm);
    other_wire.exchange(&mut other, &[frame(1, 0.01, 0.0)]);
    let next = frame(2, 0.02, 0.01);
    let (_, mine, _) = wire.exchange(&mut node, std::slice::from_ref(&next));
    let (_, theirs, _) = other_wire.exchange(&mut other, &[next]);
    assert_eq!(mine, theirs);
    assert_eq!(mine[0].frame_number, 2);

    // A copy of the older frame arriving late is dropped, unanswered.
    let dropped = node.counts().frames_dropped;
    let (n, late, _) = wire.exchange(&mut node, &[frame(1, 0.01, 0.0)]);
    assert_eq!((n, late.len()), (0, 0));
    assert_eq!(node.counts().frames_dropped, dropped + 1);
    assert_eq!(node.frames(), 2);

    // A copy of the frame answered last, then a new frame, in one batch: the new one is
    // answered, once.
    let (n, both, _) = wire.exchange(&mut node, &[frame(2, 0.02, 0.01), frame(3, 0.03, 0.02)]);
    assert_eq!(n, 1);
    assert_eq!(both.iter().map(|c| c.frame_number).collect::<Vec<_>>(), [3]);
}

#[test]
fn a_lower_frame_number_with_time_back_is_a_reset_and_is_answered() {
    let (mut node, lcm) = new_node();
    let wire = Wire::new(&lcm);
    for n in 100..103 {
        wire.exchange(&mut node, &[frame(n, n as f64 * 0.01, 0.0)]);
    }
    assert_eq!(node.frames(), 3);
    // A new simulator: frame numbers and time start again.
    let (n, answer, _) = wire.exchange(&mut node, &[frame(0, 0.0, 0.5)]);
    assert_eq!(n, 1);
    assert_eq!(answer[0].frame_number, 0);
    // Within 50 ms back it is a late copy, not a reset.
    let (mut node, lcm) = node_after(&[(100, 1.0), (101, 1.01)]);
    let wire = Wire::new(&lcm);
    let (n, answer, _) = wire.exchange(&mut node, &[frame(99, 0.99, 0.0)]);
    assert_eq!((n, answer.len()), (0, 0));
    let (n, answer, _) = wire.exchange(&mut node, &[frame(99, 0.95, 0.0)]);
    assert_eq!((n, answer.len()), (1, 1), "60 ms back: a reset");
}

fn node_after(frames: &[(i64, f64)]) -> (Node, Lcm) {
    let (mut node, lcm) = new_node();
    let wire = Wire::new(&lcm);
    for &(n, t) in frames {
        wire.exchange(&mut node, &[frame(n, t, 0.0)]);
    }
    drop(wire);
    (node, lcm)
}

#[test]
fn copies_of_a_frame_from_far_ahead_do_not_confirm_its_jump() {
    let (mut node, lcm) = node_after(&[(1, 0.01), (2, 0.02)]);
    let wire = Wire::new(&lcm);
    let ahead = frame(3, 50.0, 0.0);
    for _ in 0..5 {
        let (n, answer, _) = wire.exchange(&mut node, std::slice::from_ref(&ahead));
        assert_eq!(
            (n, answer.len()),
            (0, 0),
            "a copy of a refused frame is refused"
        );
    }
    assert_eq!(node.counts().frames_refused, 5);
    // The game goes on on its own clock.
    let (n, answer, _) = wire.exchange(&mut node, &[frame(4, 0.04, 0.0)]);
    assert_eq!((n, answer[0].frame_number), (1, 4));
}

#[test]
fn a_frame_number_forged_far_ahead_does_not_make_later_frames_late() {
    let (mut node, lcm) = node_after(&[(100, 1.0), (101, 1.01)]);
    let wire = Wire::new(&lcm);
    // One frame with the next capture but a number 100,000 ahead (from outside).
    let (n, _, _) = wire.exchange(&mut node, &[frame(100_102, 1.02, 0.0)]);
    assert_eq!(n, 1);
    // The simulator's own next frames, lower numbers with newer captures, are answered.
    for k in 0..10 {
        let f = frame(102 + k, 1.03 + 0.01 * k as f64, 0.0);
        let (n, answer, _) = wire.exchange(&mut node, &[f]);
        assert_eq!((n, answer.len()), (1, 1), "frame {}", 102 + k);
        assert_eq!(answer[0].frame_number, 102 + k);
    }
}
