//! The real motion source and platform: the scenario's vehicle model, stepped by the scenario's
//! own [`Session`] (the loop `trackride run` and the FMU step), through the motion crate's
//! cueing (classical washout or MPC, `--cueing`), onto one of its hexapod presets.
//!
//! The vehicle and the cueing both step at the scenario's `dt`; one output period is a whole
//! number of those steps, and the packet carries the pose after the last of them.

use anyhow::Result;
use motion::{MotionCueing, Pose, SolverStats, WashoutParams};
use scenario::columns::SEAT_START;
use scenario::Session;
use vehicle::DriverInput;

use super::control::Controls;
use super::engine::{Drive, MotionSource, Platform};
use super::safety::{AxisLimits, Limits};
use crate::commands::cueing_choice::{make_cueing, CueingKind};
use scenario::Loaded;

/// A motion-crate platform preset: its limits and kinematics.
pub struct PresetPlatform {
    pub preset: motion::Platform,
}

impl PresetPlatform {
    /// The preset `--platform` names, or the documented default.
    pub fn named(name: Option<&str>) -> Result<Self> {
        let preset = match name {
            None => motion::presets::default_platform(),
            Some(name) => crate::commands::platform::platform_preset(name)?,
        };
        Ok(Self { preset })
    }
}

impl Platform for PresetPlatform {
    fn limits(&self) -> Limits {
        let l = &self.preset.limits;
        // The guard is symmetric in acceleration: the smaller of the two published magnitudes.
        std::array::from_fn(|i| AxisLimits {
            min: l.excursion_min[i],
            max: l.excursion_max[i],
            velocity: l.velocity[i],
            acceleration: (-l.acceleration_min[i]).min(l.acceleration_max[i]),
        })
    }

    fn legs(&self, pose: &[f64; 6]) -> [f64; 6] {
        self.preset.hexapod.inverse(&Pose::from_array(*pose))
    }

    fn reachable(&self, pose: &[f64; 6]) -> bool {
        self.preset.hexapod.is_reachable(&Pose::from_array(*pose), 0.0)
    }
}

/// The vehicle model and the cueing, stepped together.
pub struct VehicleCue {
    /// The scenario's ride; its trigger fires at the scenario's aim (`scenario::model::aim`).
    session: Session,
    cueing: Box<dyn MotionCueing>,
    steps_per_packet: u64,
    /// The vehicle has a gun; without one the trigger is ignored (said once at start-up, by
    /// `live::run`), so a press costs nothing.
    has_gun: bool,
    /// The trigger was held in the last control state (a shot fires on the press).
    trigger_held: bool,
    /// Shots fired from the trigger.
    shots: u64,
}

impl VehicleCue {
    /// Builds the scenario's vehicle, course, manoeuvre and events, and the chosen cueing at the
    /// scenario's `dt`. `duration` (s, if longer than the scenario's) lengthens the course so that
    /// the run does not drive off its end.
    pub fn new(
        loaded: &Loaded,
        steps_per_packet: u64,
        platform: &PresetPlatform,
        cueing: CueingKind,
        washout: WashoutParams,
        duration: Option<f64>,
    ) -> Result<Self> {
        let mut loaded = loaded.clone();
        if let Some(d) = duration {
            let sc = &mut loaded.scenario;
            sc.duration = sc.duration.max((d / sc.dt).ceil() * sc.dt);
        }
        let dt = loaded.scenario.dt;
        let session = Session::new(loaded)?;
        let cueing = make_cueing(cueing, &platform.preset, washout, dt)?;
        let has_gun = session.ride().has_gun();
        Ok(Self { session, cueing, steps_per_packet, has_gun, trigger_held: false, shots: 0 })
    }

    /// The MPC's solver counts so far; `None` for the classical washout.
    pub fn solver_stats(&self) -> Option<SolverStats> {
        self.cueing.solver_stats()
    }

    /// Whether the vehicle has a gun for the trigger to fire.
    pub fn has_gun(&self) -> bool {
        self.has_gun
    }

    /// Hands the driver's controls to the vehicle model: pedals and steering replace the
    /// scenario's manoeuvre from the first control state on, and pressing the trigger fires the
    /// gun (when it has one and has reloaded).
    fn apply(&mut self, controls: &Controls) -> Result<(), String> {
        let input =
            DriverInput { throttle: controls.throttle, brake: controls.brake, steering: controls.steering };
        let ride = self.session.ride_mut();
        ride.set_driver(Some(input))?;
        let pressed = controls.fire && !self.trigger_held;
        self.trigger_held = controls.fire;
        if pressed && self.has_gun {
            // Ok(false): still reloading, the press is ignored
            if ride.fire()? {
                self.shots += 1;
            }
        }
        Ok(())
    }
}

impl MotionSource for VehicleCue {
    fn advance(&mut self, drive: &Drive) -> Result<(f64, [f64; 6]), String> {
        if let Drive::Driver(controls) = drive {
            self.apply(controls)?;
        }
        let mut pose = [0.0; 6];
        for _ in 0..self.steps_per_packet {
            self.session.step_once(true).map_err(|e| e.to_string())?;
            let seat = &self.session.last_row()[SEAT_START..SEAT_START + 6];
            let command = self.cueing.step([seat[0], seat[1], seat[2]], [seat[3], seat[4], seat[5]]);
            pose = command.pose.to_array();
        }
        if pose.iter().any(|v| !v.is_finite()) {
            return Err(format!("the cue is not finite: {pose:?}"));
        }
        Ok((self.session.ride().time(), pose))
    }

    fn trigger_shots(&self) -> Option<u64> {
        Some(self.shots)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn built_in_cue() -> VehicleCue {
        let loaded = Loaded::builtin().unwrap();
        let platform = PresetPlatform::named(None).unwrap();
        VehicleCue::new(&loaded, 10, &platform, CueingKind::Classical, WashoutParams::default(), None)
            .unwrap()
    }

    /// m/s, the vehicle's speed after the last packet.
    fn speed(cue: &VehicleCue) -> f64 {
        cue.session.last_row()[scenario::columns::SPEED]
    }

    fn drive(cue: &mut VehicleCue, drive: &Drive, packets: usize) {
        for _ in 0..packets {
            cue.advance(drive).unwrap();
        }
    }

    /// The watchdog's full brake stops the vehicle the scenario had at 30 km/h; full throttle then
    /// pulls away again.
    #[test]
    fn the_controls_drive_the_vehicle() {
        let mut cue = built_in_cue();
        drive(&mut cue, &Drive::Scenario, 100);
        let cruising = speed(&cue);
        assert!((cruising - 30.0 / 3.6).abs() < 0.3, "cruising at {cruising} m/s");
        drive(&mut cue, &Drive::Driver(Controls::BRAKE_TO_STOP), 400);
        assert!(speed(&cue).abs() < 0.05, "still at {} m/s", speed(&cue));
        let throttle = Controls { throttle: 1.0, brake: 0.0, steering: 0.0, fire: false };
        drive(&mut cue, &Drive::Driver(throttle), 300);
        assert!(speed(&cue) > 2.0, "pulled away to {} m/s", speed(&cue));
    }

    /// A vehicle without a gun (the m113) ignores the trigger: no error, no shot, the manoeuvre
    /// handed to the driver as usual.
    #[test]
    fn a_vehicle_without_a_gun_ignores_the_trigger() {
        let mut loaded = Loaded::builtin().unwrap();
        loaded.scenario.vehicle.preset = Some("m113".into());
        loaded.scenario.events.clear();
        let platform = PresetPlatform::named(None).unwrap();
        let mut cue =
            VehicleCue::new(&loaded, 10, &platform, CueingKind::Classical, WashoutParams::default(), None)
                .unwrap();
        assert!(!cue.has_gun());
        assert!(built_in_cue().has_gun());
        let held = Controls { throttle: 0.0, brake: 1.0, steering: 0.0, fire: true };
        let released = Controls { fire: false, ..held };
        for _ in 0..3 {
            drive(&mut cue, &Drive::Driver(held), 2);
            drive(&mut cue, &Drive::Driver(released), 2);
        }
        assert_eq!(cue.trigger_shots(), Some(0));
        // the driver's full brake took over from the scenario's 30 km/h
        assert!(speed(&cue) < 30.0 / 3.6 - 0.1, "still at {} m/s", speed(&cue));
    }

    /// A shot per press of the trigger, not per packet it is held in, and none while reloading.
    #[test]
    fn the_trigger_fires_on_the_press() {
        let mut cue = built_in_cue();
        let held = Controls { throttle: 0.2, brake: 0.0, steering: 0.0, fire: true };
        let released = Controls { fire: false, ..held };
        drive(&mut cue, &Drive::Driver(held), 50);
        assert_eq!(cue.shots, 1);
        drive(&mut cue, &Drive::Driver(released), 1);
        drive(&mut cue, &Drive::Driver(held), 1);
        assert_eq!(cue.shots, 1, "fired while reloading");
        drive(&mut cue, &Drive::Driver(released), 700);
        drive(&mut cue, &Drive::Driver(held), 1);
        assert_eq!(cue.shots, 2);
        assert_eq!(cue.trigger_shots(), Some(2));
    }
}
