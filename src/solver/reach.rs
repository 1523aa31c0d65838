//! A proof of unreachability that needs no solve: a rod spans at most its
//! length (a little more under tension), so a platform joint farther than
//! that from every position of its crank tip cannot be reached, whatever
//! the rods' shapes.

use super::error::SolveError;
use crate::model::{Pose, Robot, LEGS};

/// Axial strain allowed beyond the rod length (1 %, beyond the elastic
/// range of the rod material and of the model).
pub(crate) const MAX_STRAIN: f64 = 0.01;

/// Distance (m) from `point` (world) to the circle of centre `centre`,
/// unit normal `axis` and radius `radius`.
fn distance_to_circle(
    point: &nalgebra::Vector3<f64>,
    centre: &nalgebra::Vector3<f64>,
    axis: &nalgebra::Vector3<f64>,
    radius: f64,
) -> f64 {
    let d = point - centre;
    let along = d.dot(axis);
    let across = (d - axis * along).norm();
    ((across - radius).powi(2) + along * along).sqrt()
}

/// [`SolveError::OutOfReach`] for the first leg whose platform joint at
/// `pose` lies beyond its rod's reach: from the crank-tip circle (revolute
/// legs), or from the hole with the longest inserted length (prismatic
/// legs).
pub(crate) fn check_pose(robot: &Robot, pose: &Pose) -> Result<(), SolveError> {
    for i in 0..LEGS {
        let leg = robot.leg(i);
        let joint = robot.joint_world(i, pose);
        let (distance, reach) = if leg.is_revolute() {
            let d = distance_to_circle(
                &joint,
                &robot.motor_pos[i],
                &robot.motor_axis(i),
                leg.crank_length,
            );
            (d, leg.length * (1.0 + MAX_STRAIN))
        } else {
            let d = (joint - robot.motor_pos[i]).norm();
            (d, leg.limits.1 * (1.0 + MAX_STRAIN))
        };
        if distance > reach {
            return Err(SolveError::OutOfReach {
                leg: i + 1,
                distance,
                reach,
            });
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::RobotParams;
    use nalgebra::Vector3;

    #[test]
    fn circle_distance_matches_a_sampled_circle() {
        let robot = Robot::new(RobotParams::default()).unwrap();
        let point = Vector3::new(0.3, -0.2, 0.5);
        for i in 0..LEGS {
            let sampled = (0..20_000)
                .map(|k| {
                    let q = k as f64 * std::f64::consts::TAU / 20_000.0;
                    (robot.crank_tip(i, q) - point).norm()
                })
                .fold(f64::INFINITY, f64::min);
            let exact = distance_to_circle(
                &point,
                &robot.motor_pos[i],
                &robot.motor_axis(i),
                robot.leg(0).crank_length,
            );
            assert!(
                (sampled - exact).abs() < 1e-6,
                "leg {i}: {sampled} vs {exact}"
            );
        }
    }

    #[test]
    fn home_is_within_reach_and_a_far_pose_is_not() {
        let robot = Robot::new(RobotParams::default()).unwrap();
        assert!(check_pose(&robot, &Pose::home()).is_ok());
        let far = Pose::from_rpy(Vector3::new(0.0, 0.0, 3.0), Vector3::zeros());
        match check_pose(&robot, &far) {
            Err(SolveError::OutOfReach {
                distance, reach, ..
            }) => assert!(distance > reach),
            other => panic!("expected OutOfReach, got {other:?}"),
        }
    }
}
