//! A `FIELD` message (the SSL bridge's field from SSL-Vision's geometry) moves the team onto
//! that field from the next frame: the world its roles see has the new sizes; one whose sizes
//! are not a field is refused and counted, and the team stays where it was. Robot feedback of
//! another team on a team's channel is refused and counted.

use crate::support;

use engine::node::TeamNode;
use lcm_rs::Lcm;
use msgs::channels;
use msgs::stp::FieldGeometry;
use vocab::FieldConfig;

fn message_of(field: &FieldConfig) -> FieldGeometry {
    FieldGeometry {
        name: "ssl-vision".into(),
        ..engine::field_message::message_of(field)
    }
}

#[test]
fn a_field_message_moves_the_team_and_a_broken_one_is_refused() {
    let lcm = Lcm::new("memq://").expect("memq");
    let mut node = TeamNode::new(support::waiting_team(), lcm.clone()).expect("node");
    assert_eq!(node.team().field().length, 9.0);
    let send = |message: &FieldGeometry| {
        lcm.publish_message(channels::FIELD, message)
            .expect("published");
        lcm.handle_timeout(std::time::Duration::from_millis(20))
            .expect("LCM");
    };
    let division_a = FieldConfig::division_a();
    send(&message_of(&division_a));
    node.pump().expect("a pump");
    assert_eq!(
        (node.team().field().length, node.team().field().width),
        (12.0, 9.0)
    );
    assert_eq!(node.team().field().name, "ssl-vision");
    lcm.publish_message(channels::VISION, &support::one_robot_frame(1, 0.01, 0.0))
        .expect("VISION");
    lcm.handle_timeout(std::time::Duration::from_millis(20))
        .expect("LCM");
    assert_eq!(node.pump().expect("a pump"), 1);

    let mut broken = message_of(&FieldConfig::division_b());
    broken.width = f64::INFINITY;
    send(&broken);
    node.pump().expect("a pump");
    assert_eq!(node.counts().fields_refused, 1);
    assert_eq!(
        node.team().field().length,
        12.0,
        "the team stays on Division A"
    );
}

#[test]
fn another_teams_robot_feedback_is_refused_and_counted() {
    let lcm = Lcm::new("memq://").expect("memq");
    let mut node = TeamNode::new(support::waiting_team(), lcm.clone()).expect("node");
    let report = |team: vocab::TeamColor| msgs::stp::RobotFeedback {
        team: team.wire(),
        frame_number: 1,
        num_robots: 1,
        ids: vec![0],
        dribbler_ball_contact: vec![true],
    };
    lcm.publish_message(channels::FEEDBACK_YELLOW, &report(vocab::TeamColor::Blue))
        .expect("published");
    lcm.publish_message(channels::FEEDBACK_YELLOW, &report(vocab::TeamColor::Yellow))
        .expect("published");
    lcm.handle_timeout(std::time::Duration::from_millis(20))
        .expect("LCM");
    node.pump().expect("a pump");
    assert_eq!(node.counts().feedback_refused, 1);
}
