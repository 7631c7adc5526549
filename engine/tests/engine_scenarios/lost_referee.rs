//! A frame naming a referee state the team has not received waits for it: answered as soon as
//! the state comes (a lockstep retransmission brings it), and after `REFEREE_WAIT` without it.

use crate::support;

use std::time::{Duration, Instant};

use crate::support::{FakeCommand, FakeSpec};
use engine::node::TeamNode;
use lcm_rs::Lcm;
use msgs::channels;
use msgs::stp::{RefereeState, TeamCommands, VisionFrame};

fn frame(n: i64, referee_frame: i64) -> VisionFrame {
    VisionFrame {
        referee_frame,
        ..support::one_robot_frame(n, n as f64 * 0.01, 0.0)
    }
}

fn referee(n: i64) -> RefereeState {
    RefereeState {
        frame_number: n,
        sim_time: n as f64 * 0.01,
        command: RefereeState::FORCE_START,
        ..RefereeState::default()
    }
}

struct Field {
    node: TeamNode<engine::team::Team<FakeCommand, FakeSpec>>,
    lcm: Lcm,
    answers: lcm_rs::Subscription<lcm_rs::Received<TeamCommands>>,
}

impl Field {
    fn new() -> Field {
        let lcm = Lcm::new("memq://").expect("memq");
        let node = TeamNode::new(support::waiting_team(), lcm.clone()).expect("node");
        let answers = lcm
            .subscribe_message::<TeamCommands>(channels::COMMANDS_YELLOW)
            .expect("subscribe");
        Field { node, lcm, answers }
    }

    /// Publishes `referee` (if any) and `frame`, pumps the node, returns the frames answered.
    fn turn(&mut self, referee: Option<RefereeState>, frame: Option<VisionFrame>) -> Vec<i64> {
        if let Some(r) = referee {
            self.lcm
                .publish_message(channels::REFEREE, &r)
                .expect("publish");
        }
        if let Some(f) = frame {
            self.lcm
                .publish_message(channels::VISION, &f)
                .expect("publish");
        }
        self.lcm.handle_pending().expect("dispatch");
        self.node.pump().expect("pump");
        self.lcm.handle_pending().expect("dispatch");
        self.answers
            .drain()
            .into_iter()
            .map(|c| c.message.frame_number)
            .collect()
    }
}

#[test]
fn a_frame_whose_referee_state_was_lost_is_answered_when_the_state_comes() {
    let mut field = Field::new();
    assert_eq!(field.turn(Some(referee(1)), Some(frame(1, 1))), [1]);
    assert_eq!(field.turn(None, Some(frame(2, 1))), [2], "same state");
    // The state sent with frame 3 is lost: the frame waits.
    assert!(field.turn(None, Some(frame(3, 3))).is_empty());
    assert!(field.turn(None, None).is_empty(), "still waiting");
    // The retransmission: the state, then the same frame again.
    assert_eq!(field.turn(Some(referee(3)), Some(frame(3, 3))), [3]);
    let counts = field.node.counts();
    assert_eq!(counts.frames_without_referee, 0);
    assert_eq!(counts.frames_refused, 0);
    // Frames that name no state (other producers) never wait.
    assert_eq!(field.turn(None, Some(frame(4, 0))), [4]);
}

#[test]
fn a_referee_state_that_never_comes_delays_the_answer_by_the_wait_only() {
    let mut field = Field::new();
    assert_eq!(field.turn(Some(referee(1)), Some(frame(1, 1))), [1]);
    let start = Instant::now();
    let mut answered = Vec::new();
    let mut n = 2;
    // Frames keep coming (real time), all naming a state that was lost.
    while answered.is_empty() && start.elapsed() < Duration::from_secs(5) {
        answered = field.turn(None, Some(frame(n, 2)));
        n += 1;
        std::thread::sleep(Duration::from_millis(10));
    }
    let waited = start.elapsed();
    assert_eq!(answered, [n - 1], "the newest frame, once the wait is over");
    assert!(
        waited >= engine::node::REFEREE_WAIT,
        "answered after {waited:?}, before the wait was over"
    );
    assert_eq!(field.node.counts().frames_without_referee, 1);
    // Given up on that state: the next frames naming it are answered at once.
    assert_eq!(field.turn(None, Some(frame(n, 2))), [n]);
    assert_eq!(
        field.node.counts().frames_without_referee,
        1,
        "counted once"
    );
    // The next keep-alive brings a state; frames naming it are answered as before.
    let n = n + 1;
    assert_eq!(field.turn(Some(referee(n)), Some(frame(n, n))), [n]);
}
