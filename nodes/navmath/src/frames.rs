//! Body frame (x forward, y starboard, z down) to the local NED frame, and the
//! conversions between NED and the ENU of ROS covariances.
//!
//! With heading ψ (clockwise from north) the body x axis points to bearing ψ
//! and the y axis to ψ + 90°: a rotation by ψ about the down axis. Roll and
//! pitch follow the marine zyx convention (Fossen): R = Rz(ψ)·Ry(θ)·Rx(φ).

use nalgebra::{Rotation3, Vector3};

/// Body → NED rotation for a level ship with heading `heading_rad`.
pub fn body_to_ned(heading_rad: f64) -> Rotation3<f64> {
    Rotation3::from_axis_angle(&Vector3::z_axis(), heading_rad)
}

/// Body → NED rotation with roll (positive starboard down), pitch (positive
/// bow up) and heading, all \[rad\].
pub fn body_to_ned_rpy(roll_rad: f64, pitch_rad: f64, heading_rad: f64) -> Rotation3<f64> {
    Rotation3::from_euler_angles(roll_rad, pitch_rad, heading_rad)
}

/// A body-frame vector `r_body` \[m\] (lever arm) expressed in NED \[m\] for a
/// level ship with heading `heading_rad`.
pub fn lever_arm_ned(heading_rad: f64, r_body: &Vector3<f64>) -> Vector3<f64> {
    body_to_ned(heading_rad) * r_body
}

/// NED → ENU (swap the horizontal axes, flip the vertical). Its own inverse.
pub fn ned_to_enu(v: &Vector3<f64>) -> Vector3<f64> {
    Vector3::new(v.y, v.x, -v.z)
}

/// ENU → NED. Its own inverse.
pub fn enu_to_ned(v: &Vector3<f64>) -> Vector3<f64> {
    ned_to_enu(v)
}

/// Course (clockwise from north, `[0, 2π)`) and speed \[m/s\] of a horizontal
/// velocity given by its north and east components \[m/s\]. At zero speed the
/// course is 0 (undefined; callers that care test the speed).
pub fn course_speed_from_ne(v_north_mps: f64, v_east_mps: f64) -> (f64, f64) {
    (crate::angle::wrap_2pi(v_east_mps.atan2(v_north_mps)), v_north_mps.hypot(v_east_mps))
}

/// North and east components \[m/s\] of a velocity with course `course_rad` and
/// speed `speed_mps`.
pub fn ne_from_course_speed(course_rad: f64, speed_mps: f64) -> (f64, f64) {
    let (s, c) = course_rad.sin_cos();
    (speed_mps * c, speed_mps * s)
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_abs_diff_eq;
    use std::f64::consts::FRAC_PI_2;

    #[test]
    fn body_axes_in_ned_by_heading() {
        // (heading °, forward axis in NED, starboard axis in NED)
        let table = [
            (0.0, [1.0, 0.0], [0.0, 1.0]),
            (90.0, [0.0, 1.0], [-1.0, 0.0]),
            (180.0, [-1.0, 0.0], [0.0, -1.0]),
            (270.0, [0.0, -1.0], [1.0, 0.0]),
        ];
        for (h, fwd, stbd) in table {
            let r = body_to_ned(f64::to_radians(h));
            assert_abs_diff_eq!(r * Vector3::x(), Vector3::new(fwd[0], fwd[1], 0.0), epsilon = 1e-15);
            assert_abs_diff_eq!(r * Vector3::y(), Vector3::new(stbd[0], stbd[1], 0.0), epsilon = 1e-15);
            assert_abs_diff_eq!(r * Vector3::z(), Vector3::z(), epsilon = 1e-15);
        }
    }

    #[test]
    fn roll_and_pitch_signs() {
        // Bow up 10°: the forward axis points up (negative down component).
        let r = body_to_ned_rpy(0.0, 10f64.to_radians(), 0.0);
        assert!((r * Vector3::x()).z < 0.0);
        // Starboard down 10°: the starboard axis points down.
        let r = body_to_ned_rpy(10f64.to_radians(), 0.0, FRAC_PI_2);
        assert!((r * Vector3::y()).z > 0.0);
        assert_abs_diff_eq!(body_to_ned_rpy(0.0, 0.0, 1.2).matrix(), body_to_ned(1.2).matrix(), epsilon = 1e-15);
    }

    #[test]
    fn course_speed_round_trip() {
        for (vn, ve, c, s) in [
            (1.0, 0.0, 0.0, 1.0),
            (0.0, 2.0, FRAC_PI_2, 2.0),
            (-3.0, 0.0, std::f64::consts::PI, 3.0),
            (0.0, -1.0, 3.0 * FRAC_PI_2, 1.0),
        ] {
            let (cc, ss) = course_speed_from_ne(vn, ve);
            assert_abs_diff_eq!(cc, c, epsilon = 1e-15);
            assert_abs_diff_eq!(ss, s, epsilon = 1e-15);
            let (n, e) = ne_from_course_speed(cc, ss);
            assert_abs_diff_eq!(n, vn, epsilon = 1e-15);
            assert_abs_diff_eq!(e, ve, epsilon = 1e-15);
        }
        let v = Vector3::new(1.0, 2.0, 3.0);
        assert_eq!(ned_to_enu(&v), Vector3::new(2.0, 1.0, -3.0));
        assert_eq!(enu_to_ned(&ned_to_enu(&v)), v);
    }
}
