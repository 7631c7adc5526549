//! Requests to a simulator from the page (`--control` only): teleports and pause, sent on
//! `SIM_CONTROL` as any other client of the simulator sends them.

use lcm_rs::Lcm;
use msgs::channels;
use msgs::stp::{Pose2d, RobotTeleport, SimControl};

use crate::protocol::Request;

pub struct Control {
    lcm: Lcm,
    enabled: bool,
    next_request: i64,
}

impl Control {
    pub fn new(lcm: Lcm, enabled: bool) -> Control {
        Control {
            lcm,
            enabled,
            // Apart from other clients' ids (theirs count from 1).
            next_request: 1 << 40,
        }
    }

    /// Sends a control request; refused when the viewer was started without `--control`.
    pub fn send(&mut self, request: &Request) -> Result<(), String> {
        if !self.enabled {
            return Err(
                "control is off: start stp view with --control to move robots or pause".into(),
            );
        }
        let mut message = SimControl {
            request_id: self.next_request,
            ..Default::default()
        };
        self.next_request += 1;
        match *request {
            Request::TeleportRobot {
                team,
                id,
                x,
                y,
                theta,
            } => {
                message.teleports = vec![RobotTeleport {
                    team: team.wire(),
                    id: id as i32,
                    present: true,
                    pose: Pose2d { x, y, theta },
                    ..Default::default()
                }];
                message.num_teleports = 1;
            }
            Request::TeleportBall { x, y } => {
                message.teleport_ball = true;
                message.ball_position = [x, y, 0.0];
            }
            Request::SimPause {} => message.pause = SimControl::PAUSE,
            Request::SimResume {} => message.pause = SimControl::RESUME,
            _ => return Err("not a control request".into()),
        }
        self.lcm
            .publish_message(channels::SIM_CONTROL, &message)
            .map_err(|e| format!("SIM_CONTROL: {e}"))
    }
}
