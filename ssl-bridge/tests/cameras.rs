//! Cameras merged: one robot however many cameras see it, a smooth track across the overlap,
//! a stopped camera left out; what cannot be true refused and counted.

use ssl_bridge::camera_merge::{CameraFrame, CameraMerge, Inserted, SeenBall, SeenRobot, FRESH_S};
use ssl_bridge::refusals::Refusals;
use ssl_bridge::vision_in::read_frame;
use ssl_proto::vision::{SslDetectionBall, SslDetectionFrame, SslDetectionRobot};
use vocab::{FieldConfig, Pose, TeamColor};

fn seen(id: u32, x: f64, y: f64, confidence: f64) -> SeenRobot {
    SeenRobot {
        team: TeamColor::Blue,
        id,
        pose: Pose { x, y, theta: 0.5 },
        confidence,
    }
}

fn frame(camera: u32, capture: f64, robots: Vec<SeenRobot>) -> CameraFrame {
    CameraFrame {
        camera,
        capture,
        sent: capture + 0.004,
        balls: Vec::new(),
        robots,
    }
}

#[test]
fn a_robot_two_cameras_see_at_one_moment_is_one_robot_where_the_more_confident_puts_it() {
    let mut merge = CameraMerge::default();
    merge.insert(frame(0, 10.000, vec![seen(3, 0.10, 0.0, 0.9)]));
    let first = merge.take_views();
    assert_eq!(first[0].robots[0].pose.x, 0.10);
    merge.insert(frame(1, 10.001, vec![seen(3, 0.11, 0.0, 0.3)]));
    let merged = one_view(&mut merge);
    assert_eq!(merged.robots.len(), 1, "{:?}", merged.robots);
    let robot = merged.robots[0];
    assert_eq!(
        (robot.team, robot.id, robot.seen),
        (TeamColor::Blue, 3, true)
    );
    assert!((robot.pose.x - 0.1025).abs() < 1e-9, "{}", robot.pose.x);
    assert!((robot.pose.theta - 0.5).abs() < 1e-9);
    assert_eq!(merged.capture, 10.001);
    assert!((merged.sent - 10.005).abs() < 1e-9);
    // A sighting a camera period older is not averaged in: the robot was elsewhere then.
    merge.insert(frame(1, 10.017, vec![seen(3, 0.15, 0.0, 0.3)]));
    let later = one_view(&mut merge);
    assert!((later.robots[0].pose.x - 0.15).abs() < 1e-9);
    // A camera that does not see the robot at a moment: listed where it was last, not seen.
    merge.insert(frame(0, 10.020, Vec::new()));
    let unseen = one_view(&mut merge);
    assert_eq!(unseen.robots[0].pose.x, 0.15);
    assert!(!unseen.robots[0].seen);
}

#[test]
fn a_robot_handed_from_one_camera_to_the_next_keeps_a_smooth_track() {
    // Camera 0 sees x < 0.3, camera 1 x > -0.3; they run at 60 Hz, 7 ms apart, and their
    // calibrations disagree by 4 mm. The robot crosses at 2 m/s.
    let speed = 2.0;
    let at = |t: f64| -1.0 + speed * t;
    let mut merge = CameraMerge::default();
    let mut seen_at = Vec::new();
    for k in 0..60 {
        for (camera, offset, bias) in [(0u32, 0.0, 0.0), (1, 0.007, 0.004)] {
            let t = k as f64 / 60.0 + offset;
            let x = at(t);
            let sees = if camera == 0 { x < 0.3 } else { x > -0.3 };
            let robots = if sees {
                vec![seen(1, x + bias, 0.0, 0.8)]
            } else {
                Vec::new()
            };
            merge.insert(frame(camera, t, robots));
            let view = one_view(&mut merge);
            let robot = view.robots[0];
            if robot.seen {
                let error = (robot.pose.x - at(view.capture)).abs();
                assert!(error <= 0.004 + 1e-9, "{error} m off at {t:.3} s");
                seen_at.push(view.capture);
            }
        }
    }
    // Seen in every camera period, across the hand-over too.
    let gap = seen_at.windows(2).map(|w| w[1] - w[0]).fold(0.0, f64::max);
    assert!(gap <= 1.0 / 60.0 + 1e-9, "a gap of {gap} s");
    assert!(at(*seen_at.last().expect("sightings")) > 0.9);
}

#[test]
fn a_camera_that_stopped_is_left_out_and_the_ball_is_its_most_confident_blob() {
    let mut merge = CameraMerge::default();
    merge.insert(frame(0, 5.0, vec![seen(2, 1.0, 1.0, 0.9)]));
    one_view(&mut merge);
    let mut late = frame(1, 5.0 + FRESH_S + 0.01, vec![seen(4, -1.0, 0.0, 0.9)]);
    late.balls = vec![
        SeenBall {
            position: [0.5, 0.5, 0.0],
            confidence: 0.9,
        },
        SeenBall {
            position: [0.52, 0.5, 0.0],
            confidence: 0.9,
        },
        SeenBall {
            position: [-2.0, 1.0, 0.0],
            confidence: 0.2,
        },
    ];
    merge.insert(late);
    let merged = one_view(&mut merge);
    let ids: Vec<u32> = merged.robots.iter().map(|r| r.id).collect();
    assert_eq!(ids, vec![4], "camera 0's robot is stale");
    let ball = merged.ball.expect("a ball");
    assert!(
        (ball[0] - 0.51).abs() < 1e-9 && (ball[1] - 0.5).abs() < 1e-9,
        "{ball:?}"
    );
    // A frame captured before the last view (reordered packets) gives no view; one older than
    // its camera's last is not kept.
    merge.insert(frame(0, 5.05, Vec::new()));
    assert!(merge.take_views().is_empty());
    assert_eq!(merge.insert(frame(1, 5.0, Vec::new())), Inserted::Older);
}

#[test]
fn cameras_triggered_together_make_one_view_with_every_robot_seen() {
    let mut merge = CameraMerge::default();
    for camera in 0..4 {
        let x = -3.0 + 2.0 * camera as f64;
        merge.insert(frame(camera, 20.0, vec![seen(camera, x, 0.0, 0.9)]));
    }
    let views = merge.take_views();
    assert_eq!(views.len(), 1);
    assert!(views[0].robots.iter().all(|r| r.seen));
    assert_eq!(views[0].robots.len(), 4);
    // Two moments read in one go: two views, oldest first.
    merge.insert(frame(0, 20.010, Vec::new()));
    merge.insert(frame(1, 20.020, Vec::new()));
    let times: Vec<f64> = merge.take_views().iter().map(|v| v.capture).collect();
    assert_eq!(times, vec![20.010, 20.020]);
}

/// The one view the frames inserted since the last call make.
fn one_view(merge: &mut CameraMerge) -> ssl_bridge::camera_merge::Merged {
    let mut views = merge.take_views();
    assert_eq!(views.len(), 1, "{views:?}");
    views.remove(0)
}

fn robot(id: Option<u32>, x: f32, confidence: f32) -> SslDetectionRobot {
    SslDetectionRobot {
        confidence,
        robot_id: id,
        x,
        y: 0.0,
        orientation: Some(0.0),
        pixel_x: 0.0,
        pixel_y: 0.0,
        height: None,
    }
}

#[test]
fn detections_that_cannot_be_true_are_refused_and_counted_and_the_rest_kept() {
    let field = FieldConfig::division_b();
    let mut refusals = Refusals::default();
    let detection = SslDetectionFrame {
        frame_number: 1,
        t_capture: 2.0,
        t_sent: 2.01,
        t_capture_camera: None,
        camera_id: 1,
        balls: vec![
            SslDetectionBall {
                confidence: 0.9,
                area: None,
                x: 1500.0,
                y: -750.0,
                z: None,
                pixel_x: 0.0,
                pixel_y: 0.0,
            },
            SslDetectionBall {
                confidence: 0.9,
                area: None,
                x: f32::NAN,
                y: 0.0,
                z: None,
                pixel_x: 0.0,
                pixel_y: 0.0,
            },
        ],
        robots_yellow: vec![
            robot(Some(2), 1000.0, 0.5),
            robot(Some(2), 1010.0, 0.9),
            robot(Some(16), 0.0, 0.9),
            robot(None, 0.0, 0.9),
            robot(Some(3), 20_000.0, 0.9),
        ],
        robots_blue: vec![SslDetectionRobot {
            orientation: None,
            ..robot(Some(1), 0.0, 0.9)
        }],
    };
    let frame = read_frame(&detection, &field, &mut refusals).expect("a frame");
    assert_eq!(frame.balls.len(), 1);
    assert_eq!(frame.balls[0].position, [1.5, -0.75, 0.0]);
    assert_eq!(frame.robots.len(), 1);
    assert_eq!((frame.robots[0].id, frame.robots[0].pose.x), (2, 1.01));
    for (reason, n) in [
        ("vision: non-finite number", 1),
        ("vision: duplicate robot id", 1),
        ("vision: robot id out of range", 2),
        ("vision: detection outside the field", 1),
        ("vision: robot without orientation", 1),
    ] {
        assert_eq!(refusals.get(reason), n, "{reason}: {refusals}");
    }
    // A camera id past the largest fields' and a time that is not finite: the whole frame.
    let unknown = SslDetectionFrame {
        camera_id: 99,
        ..detection.clone()
    };
    assert!(read_frame(&unknown, &field, &mut refusals).is_none());
    let timeless = SslDetectionFrame {
        t_capture: f64::INFINITY,
        ..detection
    };
    assert!(read_frame(&timeless, &field, &mut refusals).is_none());
    assert_eq!(refusals.get("vision: unknown camera id"), 1);
    assert_eq!(refusals.get("vision: non-finite time"), 1);
}

#[test]
fn a_capture_waits_for_the_cameras_triggered_with_it_and_not_for_others() {
    let mut merge = CameraMerge::default();
    // A camera's first frame: which cameras go with it is not known yet.
    merge.insert(frame(0, 0.99, vec![]));
    assert_eq!(
        merge.moment_wait(),
        ssl_bridge::camera_merge::MomentWait::Unknown
    );
    merge.take_views();
    // Four cameras triggered together every 10 ms.
    for k in 0..3 {
        for camera in 0..4 {
            merge.insert(frame(camera, 1.0 + 0.01 * f64::from(k), vec![]));
        }
        assert!(!merge.moment_incomplete(), "capture {k} has all four");
        merge.take_views();
    }
    merge.insert(frame(0, 1.03, vec![]));
    assert!(
        merge.moment_incomplete(),
        "three cameras of the capture are on their way"
    );
    merge.insert(frame(1, 1.03, vec![]));
    merge.insert(frame(2, 1.03, vec![]));
    assert!(merge.moment_incomplete());
    merge.insert(frame(3, 1.03, vec![]));
    assert!(!merge.moment_incomplete());
    merge.take_views();
    // Camera 3 stops: after the freshness window it is not waited for.
    for k in 4..20 {
        for camera in 0..3 {
            merge.insert(frame(camera, 1.0 + 0.01 * f64::from(k), vec![]));
        }
        merge.take_views();
    }
    merge.insert(frame(0, 1.20, vec![]));
    merge.insert(frame(1, 1.20, vec![]));
    merge.insert(frame(2, 1.20, vec![]));
    assert!(
        !merge.moment_incomplete(),
        "a camera gone quiet is not waited for"
    );

    // Two cameras at their own phases (16 ms apart, 5 ms out of step): nobody waits.
    let mut merge = CameraMerge::default();
    for k in 0..5 {
        let t = 2.0 + 0.016 * f64::from(k);
        merge.insert(frame(0, t, vec![]));
        assert!(!merge.moment_incomplete(), "camera 0 at {t}");
        merge.take_views();
        merge.insert(frame(1, t + 0.005, vec![]));
        assert!(!merge.moment_incomplete(), "camera 1 at {}", t + 0.005);
        merge.take_views();
    }
}
