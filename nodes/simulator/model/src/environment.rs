//! Environment: current and wind as functions of time and position, and
//! the wave-frequency yaw of the sea ([`crate::waves`]).
//!
//! Sign conventions:
//! - a current's **set** is the direction it flows TOWARDS, clockwise from
//!   true north; its **drift** is its speed \[m/s\];
//! - a wind's direction is where it comes FROM, clockwise from true north;
//!   "true" wind is relative to the ground.
//!
//! Both default to none. A [`Current::Field`] / [`Wind::Field`] closure is
//! called with the simulation time \[s\] and the ship's CG position; the
//! vessel samples it at each Runge–Kutta stage time at the position the step
//! started from (a step moves the ship ~1 m, far below any current field's
//! scale). A closure that returns non-finite numbers makes the step fail
//! with [`crate::StepError::NonFiniteEnvironment`].

use crate::waves::WaveYaw;
use std::fmt;
use std::sync::Arc;
use usv_navmath::GeoPoint;

/// A current as set (TOWARDS) and drift.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct SetDrift {
    /// Direction the water flows towards \[rad\], clockwise from true north.
    pub set_rad: f64,
    /// Speed of the water over the ground \[m/s\], ≥ 0.
    pub drift_mps: f64,
}

impl SetDrift {
    /// North and east components \[m/s\].
    pub fn north_east(&self) -> (f64, f64) {
        let (s, c) = self.set_rad.sin_cos();
        (self.drift_mps * c, self.drift_mps * s)
    }
}

/// A wind as FROM direction and speed over the ground.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct TrueWind {
    /// Direction the wind blows FROM \[rad\], clockwise from true north.
    pub from_rad: f64,
    /// Speed \[m/s\], ≥ 0.
    pub speed_mps: f64,
}

impl TrueWind {
    /// North and east components of the air's velocity \[m/s\] (it moves
    /// towards `from + π`).
    pub fn north_east(&self) -> (f64, f64) {
        let (s, c) = self.from_rad.sin_cos();
        (-self.speed_mps * c, -self.speed_mps * s)
    }
}

/// A current field: `(time_s, &cg) -> (north_mps, east_mps)`.
pub type CurrentFn = Arc<dyn Fn(f64, &GeoPoint) -> (f64, f64) + Send + Sync>;
/// A wind field: `(time_s, &cg) -> TrueWind`.
pub type WindFn = Arc<dyn Fn(f64, &GeoPoint) -> TrueWind + Send + Sync>;

/// Current over the ground.
#[derive(Clone, Default)]
pub enum Current {
    #[default]
    None,
    /// The same everywhere and always.
    Constant { set_rad: f64, drift_mps: f64 },
    /// `before` until `at_s` (exclusive), `after` from then on.
    Step { at_s: f64, before: SetDrift, after: SetDrift },
    /// Any field of time and position (tidal stream, a river bend, a front).
    Field(CurrentFn),
}

impl Current {
    /// North and east components \[m/s\] at `time_s` and `position`.
    pub fn north_east(&self, time_s: f64, position: &GeoPoint) -> (f64, f64) {
        match self {
            Current::None => (0.0, 0.0),
            Current::Constant { set_rad, drift_mps } => {
                SetDrift { set_rad: *set_rad, drift_mps: *drift_mps }.north_east()
            }
            Current::Step { at_s, before, after } => {
                if time_s < *at_s {
                    before.north_east()
                } else {
                    after.north_east()
                }
            }
            Current::Field(f) => f(time_s, position),
        }
    }
}

impl fmt::Debug for Current {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Current::None => write!(f, "Current::None"),
            Current::Constant { set_rad, drift_mps } => {
                write!(f, "Current::Constant {{ set_rad: {set_rad}, drift_mps: {drift_mps} }}")
            }
            Current::Step { at_s, before, after } => {
                write!(f, "Current::Step {{ at_s: {at_s}, before: {before:?}, after: {after:?} }}")
            }
            Current::Field(_) => write!(f, "Current::Field(<closure>)"),
        }
    }
}

/// True wind (over the ground).
#[derive(Clone, Default)]
pub enum Wind {
    #[default]
    None,
    Constant {
        from_rad: f64,
        speed_mps: f64,
    },
    /// `before` until `at_s` (exclusive), `after` from then on (a squall).
    Step {
        at_s: f64,
        before: TrueWind,
        after: TrueWind,
    },
    Field(WindFn),
}

impl Wind {
    /// The true wind at `time_s` and `position`.
    pub fn at(&self, time_s: f64, position: &GeoPoint) -> TrueWind {
        match self {
            Wind::None => TrueWind::default(),
            Wind::Constant { from_rad, speed_mps } => TrueWind { from_rad: *from_rad, speed_mps: *speed_mps },
            Wind::Step { at_s, before, after } => {
                if time_s < *at_s {
                    *before
                } else {
                    *after
                }
            }
            Wind::Field(f) => f(time_s, position),
        }
    }
}

impl fmt::Debug for Wind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Wind::None => write!(f, "Wind::None"),
            Wind::Constant { from_rad, speed_mps } => {
                write!(f, "Wind::Constant {{ from_rad: {from_rad}, speed_mps: {speed_mps} }}")
            }
            Wind::Step { at_s, before, after } => {
                write!(f, "Wind::Step {{ at_s: {at_s}, before: {before:?}, after: {after:?} }}")
            }
            Wind::Field(_) => write!(f, "Wind::Field(<closure>)"),
        }
    }
}

/// Current, wind and waves together.
#[derive(Debug, Clone, Default)]
pub struct Environment {
    pub current: Current,
    pub wind: Wind,
    /// Wave-induced yaw added to what the instruments see (superposition:
    /// it does not drive the ship's low-frequency motion); `None`: calm.
    pub waves: Option<WaveYaw>,
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::FRAC_PI_2;

    #[test]
    fn set_is_towards_and_wind_is_from() {
        let p = GeoPoint::default();
        // Set east: water moves east.
        let (n, e) = Current::Constant { set_rad: FRAC_PI_2, drift_mps: 2.0 }.north_east(0.0, &p);
        assert!(n.abs() < 1e-15 && (e - 2.0).abs() < 1e-15);
        // Wind from the east: air moves west.
        let (n, e) = Wind::Constant { from_rad: FRAC_PI_2, speed_mps: 10.0 }.at(0.0, &p).north_east();
        assert!(n.abs() < 1e-14 && (e + 10.0).abs() < 1e-14);
    }

    #[test]
    fn steps_switch_at_their_time_and_fields_see_time_and_place() {
        let p = GeoPoint::from_degrees(50.0, 1.0, 0.0);
        let c = Current::Step {
            at_s: 10.0,
            before: SetDrift { set_rad: 0.0, drift_mps: 1.0 },
            after: SetDrift { set_rad: 0.0, drift_mps: 3.0 },
        };
        assert_eq!(c.north_east(9.999, &p).0, 1.0);
        assert_eq!(c.north_east(10.0, &p).0, 3.0);
        let f = Current::Field(Arc::new(|t, q: &GeoPoint| (t, q.lat_rad)));
        assert_eq!(f.north_east(4.0, &p), (4.0, p.lat_rad));
        let w =
            Wind::Step { at_s: 5.0, before: TrueWind::default(), after: TrueWind { from_rad: 1.0, speed_mps: 20.0 } };
        assert_eq!(w.at(4.0, &p).speed_mps, 0.0);
        assert_eq!(w.at(5.0, &p).speed_mps, 20.0);
        assert_eq!(format!("{f:?}"), "Current::Field(<closure>)");
        let e = Environment::default();
        assert_eq!(e.current.north_east(0.0, &p), (0.0, 0.0));
        assert_eq!(e.wind.at(0.0, &p).speed_mps, 0.0);
    }
}
