//! One FMU instance in safe Rust: the scenario's [`Session`], the inputs as last set, and the
//! co-simulation's rules (whole steps of dt, the time it is at). The C functions of `ffi` only
//! translate to and from these calls.

use std::path::Path;

use scenario::schema::MAX_SPEED_KMH;
use scenario::{Loaded, Session};
use vehicle::DriverInput;

use crate::description::{self, BRAKE, FIRE, SPEED_COMMAND_KMH, STEERING, THROTTLE, USE_DRIVER_INPUTS};

/// How close a communication step must be to a whole number of dt, and a communication point to
/// the instance's time, relative to their size.
pub const STEP_TOLERANCE: f64 = 1e-9;

/// The inputs and the parameter as last set.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Inputs {
    pub speed_command_kmh: f64,
    pub throttle: f64,
    pub brake: f64,
    pub steering: f64,
    pub fire: bool,
    pub use_driver_inputs: bool,
}

impl Default for Inputs {
    /// The start values of the model description.
    fn default() -> Self {
        let start = |vr| description::REAL_INPUTS.iter().find(|i| i.vr == vr).map_or(0.0, |i| i.start);
        Self {
            speed_command_kmh: start(SPEED_COMMAND_KMH),
            throttle: start(THROTTLE),
            brake: start(BRAKE),
            steering: start(STEERING),
            fire: false,
            use_driver_inputs: false,
        }
    }
}

/// Where in its life the instance is (FMI 2.0 co-simulation states, those that change what a
/// call may do).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Phase {
    /// Instantiated or initializing: parameters may be set.
    Setup,
    /// After fmi2ExitInitializationMode.
    Stepping,
    /// A step failed: the state is garbage until fmi2Reset.
    Failed,
    Terminated,
}

/// A saved state (fmi2GetFMUstate): the session copied, with the inputs and the trigger.
pub struct Saved {
    session: Session,
    inputs: Inputs,
    trigger_held: bool,
    phase: Phase,
}

pub struct Instance {
    /// The session as instantiated, for fmi2Reset.
    initial: Session,
    session: Session,
    inputs: Inputs,
    /// `fire` was true at the last step (a shot fires on the rising edge).
    trigger_held: bool,
    phase: Phase,
}

impl Instance {
    /// The scenario packed in the FMU's resources folder, checked against the description's
    /// GUID (a library and resources of different exports refuse each other).
    pub fn from_resources(resources: &Path, guid: &str) -> Result<Self, String> {
        let path = resources.join(description::SCENARIO_FILE);
        let text = std::fs::read_to_string(&path)
            .map_err(|e| format!("cannot read the FMU's scenario {}: {e}", path.display()))?;
        let loaded = Loaded::from_file(&path).map_err(|e| e.to_string())?;
        let instance = Self::new(loaded)?;
        let expected = description::guid(&text, instance.session.columns());
        if !guid.eq_ignore_ascii_case(&expected) {
            return Err(format!(
                "the GUID {guid} is not this FMU's ({expected}): its modelDescription.xml and its \
                 resources/{} come from different exports",
                description::SCENARIO_FILE
            ));
        }
        Ok(instance)
    }

    /// An instance of a checked scenario (errors name the scenario's key or file line).
    pub fn new(loaded: Loaded) -> Result<Self, String> {
        let mut session = Session::new(loaded).map_err(|e| e.to_string())?;
        session.fill_row();
        let initial = session
            .try_clone()
            .ok_or_else(|| "the scenario's model cannot be copied for fmi2Reset".to_string())?;
        Ok(Self { initial, session, inputs: Inputs::default(), trigger_held: false, phase: Phase::Setup })
    }

    pub fn session(&self) -> &Session {
        &self.session
    }

    pub fn inputs(&self) -> Inputs {
        self.inputs
    }

    pub fn phase(&self) -> Phase {
        self.phase
    }

    /// s, the instance's time: steps taken × dt, as the run's `t` column.
    pub fn time(&self) -> f64 {
        self.session.steps_done() as f64 * self.session.loaded().scenario.dt
    }

    /// fmi2ExitInitializationMode.
    pub fn start_stepping(&mut self) {
        if self.phase == Phase::Setup {
            self.phase = Phase::Stepping;
        }
    }

    pub fn terminate(&mut self) {
        self.phase = Phase::Terminated;
    }

    /// fmi2SetupExperiment: the scenario starts at t = 0.
    pub fn setup(&self, start_time: f64) -> Result<(), String> {
        if start_time != 0.0 {
            return Err(format!(
                "fmi2SetupExperiment: startTime {start_time} s: the scenario starts at 0 s; use startTime = 0"
            ));
        }
        Ok(())
    }

    /// fmi2Reset: the state as instantiated, the inputs at their start values.
    pub fn reset(&mut self) -> Result<(), String> {
        self.session = self
            .initial
            .try_clone()
            .ok_or_else(|| "the scenario's model cannot be copied for fmi2Reset".to_string())?;
        self.inputs = Inputs::default();
        self.trigger_held = false;
        self.phase = Phase::Setup;
        Ok(())
    }

    pub fn save(&self) -> Result<Saved, String> {
        let session =
            self.session.try_clone().ok_or_else(|| "the scenario's model cannot be copied".to_string())?;
        Ok(Saved { session, inputs: self.inputs, trigger_held: self.trigger_held, phase: self.phase })
    }

    pub fn restore(&mut self, saved: &Saved) -> Result<(), String> {
        self.session =
            saved.session.try_clone().ok_or_else(|| "the scenario's model cannot be copied".to_string())?;
        self.inputs = saved.inputs;
        self.trigger_held = saved.trigger_held;
        self.phase = saved.phase;
        Ok(())
    }

    pub fn get_real(&self, vr: u32) -> Result<f64, String> {
        let row = self.session.last_row();
        match vr {
            SPEED_COMMAND_KMH => Ok(self.inputs.speed_command_kmh),
            THROTTLE => Ok(self.inputs.throttle),
            BRAKE => Ok(self.inputs.brake),
            STEERING => Ok(self.inputs.steering),
            vr if vr >= 1 && (vr as usize) < row.len() => Ok(row[vr as usize]),
            vr => Err(format!("fmi2GetReal: no Real variable has value reference {vr}")),
        }
    }

    /// Sets a Real input; a value out of its range is refused (the input keeps its value).
    pub fn set_real(&mut self, vr: u32, value: f64) -> Result<(), String> {
        let check = |name: &str, lo: f64, hi: f64| {
            if value.is_finite() && (lo..=hi).contains(&value) {
                Ok(value)
            } else {
                Err(format!("fmi2SetReal: {name} = {value}: must be in [{lo}, {hi}]"))
            }
        };
        match vr {
            SPEED_COMMAND_KMH => {
                if !value.is_finite() || value > MAX_SPEED_KMH {
                    return Err(format!(
                        "fmi2SetReal: speed_command_kmh = {value}: must be finite and at most \
                         {MAX_SPEED_KMH} km/h (negative: the scenario's speed profile)"
                    ));
                }
                self.inputs.speed_command_kmh = value;
            }
            THROTTLE => self.inputs.throttle = check("throttle", 0.0, 1.0)?,
            BRAKE => self.inputs.brake = check("brake", 0.0, 1.0)?,
            STEERING => self.inputs.steering = check("steering", -1.0, 1.0)?,
            vr if vr >= 1 && (vr as usize) < self.session.columns().len() => {
                return Err(format!(
                    "fmi2SetReal: {} (value reference {vr}) is an output",
                    self.session.columns()[vr as usize]
                ))
            }
            vr => return Err(format!("fmi2SetReal: no Real input has value reference {vr}")),
        }
        Ok(())
    }

    pub fn get_boolean(&self, vr: u32) -> Result<bool, String> {
        match vr {
            FIRE => Ok(self.inputs.fire),
            USE_DRIVER_INPUTS => Ok(self.inputs.use_driver_inputs),
            vr => Err(format!("fmi2GetBoolean: no Boolean variable has value reference {vr}")),
        }
    }

    pub fn set_boolean(&mut self, vr: u32, value: bool) -> Result<(), String> {
        match vr {
            FIRE => self.inputs.fire = value,
            USE_DRIVER_INPUTS if self.phase == Phase::Setup => self.inputs.use_driver_inputs = value,
            USE_DRIVER_INPUTS => {
                return Err("fmi2SetBoolean: use_driver_inputs is a fixed parameter: set it before \
                            fmi2ExitInitializationMode"
                    .to_string())
            }
            vr => return Err(format!("fmi2SetBoolean: no Boolean input has value reference {vr}")),
        }
        Ok(())
    }

    /// fmi2DoStep from `current` (s, which must be the instance's time) over `h` (s, a whole
    /// number of the scenario's dt). Returns the warnings to log (a press of fire ignored).
    pub fn do_step(&mut self, current: f64, h: f64) -> Result<Vec<String>, String> {
        match self.phase {
            Phase::Stepping => {}
            Phase::Setup => {
                return Err("fmi2DoStep before fmi2ExitInitializationMode".to_string());
            }
            Phase::Failed => {
                return Err("fmi2DoStep after a failed step: call fmi2Reset to start again".to_string());
            }
            Phase::Terminated => return Err("fmi2DoStep after fmi2Terminate".to_string()),
        }
        let dt = self.session.loaded().scenario.dt;
        let n = whole_steps(h, dt).ok_or_else(|| {
            format!(
                "fmi2DoStep: communication step {h} s is not a whole number of the scenario's dt = {dt} s \
                 ({} dt); use a multiple of {dt} s",
                h / dt
            )
        })?;
        let now = self.time();
        if (current - now).abs() > STEP_TOLERANCE * now.abs().max(h) {
            return Err(format!(
                "fmi2DoStep: currentCommunicationPoint {current} s is not the FMU's time {now} s \
                 (it steps forward only; fmi2SetFMUstate or fmi2Reset to go back)"
            ));
        }
        let warnings = self.apply_inputs()?;
        if let Err(e) = self.session.advance(n) {
            self.phase = Phase::Failed;
            return Err(e.to_string());
        }
        Ok(warnings)
    }

    /// Hands the inputs to the ride before a communication step.
    fn apply_inputs(&mut self) -> Result<Vec<String>, String> {
        let inputs = self.inputs;
        let ride = self.session.ride_mut();
        if inputs.use_driver_inputs {
            let input =
                DriverInput { throttle: inputs.throttle, brake: inputs.brake, steering: inputs.steering };
            ride.set_driver(Some(input))?;
        } else {
            ride.set_driver(None)?;
            let command = (inputs.speed_command_kmh >= 0.0).then(|| inputs.speed_command_kmh / 3.6);
            ride.set_speed_command(command)?;
        }
        let mut warnings = Vec::new();
        let pressed = inputs.fire && !self.trigger_held;
        self.trigger_held = inputs.fire;
        if pressed {
            if !ride.has_gun() {
                warnings.push("fire: this vehicle has no gun; the press is ignored".to_string());
            } else if !ride.fire()? {
                warnings.push(format!(
                    "fire: the gun is still reloading ({} s between shots); the press is ignored",
                    vehicle::driver::RELOAD_TIME
                ));
            }
        }
        Ok(warnings)
    }
}

/// `h / dt` when it is a whole number (at least one) within [`STEP_TOLERANCE`].
pub fn whole_steps(h: f64, dt: f64) -> Option<u64> {
    let ratio = h / dt;
    if !ratio.is_finite() {
        return None;
    }
    let n = ratio.round();
    (n >= 1.0 && (ratio - n).abs() <= STEP_TOLERANCE * n).then_some(n as u64)
}

#[cfg(test)]
mod tests {
    use std::path::PathBuf;

    use super::*;

    const BUMP: &str = "duration = 2.0\ndt = 0.001\noutput_rate = 500\n[vehicle]\npreset = \"m113\"\n\
        [terrain]\ntype = \"flat\"\n[[terrain.obstacles]]\ntype = \"half_round\"\nat = 1.0\nradius = 0.15\n\
        [motion]\nspeed_kmh = 15\n";

    fn instance() -> Instance {
        let mut i = Instance::new(Loaded::from_text("bump.toml", BUMP, PathBuf::from(".")).unwrap()).unwrap();
        i.start_stepping();
        i
    }

    #[test]
    fn whole_steps_accepts_multiples_of_dt_only() {
        assert_eq!(whole_steps(0.01, 0.001), Some(10));
        assert_eq!(whole_steps(0.001, 0.001), Some(1));
        assert_eq!(whole_steps(0.0015, 0.001), None);
        assert_eq!(whole_steps(0.0, 0.001), None);
        assert_eq!(whole_steps(-0.01, 0.001), None);
        assert_eq!(whole_steps(f64::NAN, 0.001), None);
        // the accumulated rounding of a master's time arithmetic passes
        assert_eq!(whole_steps(0.1 + 0.2 - 0.3 + 0.01, 0.001), Some(10));
    }

    #[test]
    fn a_bad_step_is_an_error_naming_dt_and_the_instance_goes_on() {
        let mut i = instance();
        let err = i.do_step(0.0, 0.0015).unwrap_err();
        assert!(err.contains("not a whole number of the scenario's dt = 0.001 s"), "{err}");
        i.do_step(0.0, 0.01).unwrap();
        assert!(i.do_step(0.5, 0.01).unwrap_err().contains("not the FMU's time 0.01"));
        assert!((i.get_real(1).unwrap() - 0.01 * 15.0 / 3.6).abs() < 1e-3, "s after 10 ms");
    }

    #[test]
    fn reset_and_restore_replay_the_same_rows() {
        let mut i = instance();
        i.do_step(0.0, 0.1).unwrap();
        let saved = i.save().unwrap();
        i.do_step(0.1, 0.1).unwrap();
        let row = i.session().last_row().to_vec();
        i.restore(&saved).unwrap();
        i.do_step(0.1, 0.1).unwrap();
        assert_eq!(i.session().last_row(), row.as_slice());
        i.reset().unwrap();
        assert_eq!(i.time(), 0.0);
        assert!(i.do_step(0.0, 0.1).unwrap_err().contains("before fmi2ExitInitializationMode"));
        i.start_stepping();
        i.do_step(0.0, 0.1).unwrap();
        i.do_step(0.1, 0.1).unwrap();
        assert_eq!(i.session().last_row(), row.as_slice());
    }

    #[test]
    fn inputs_are_range_checked_and_outputs_refuse_values() {
        let mut i = instance();
        assert!(i.set_real(THROTTLE, 1.5).unwrap_err().contains("throttle = 1.5: must be in [0, 1]"));
        assert!(i.set_real(STEERING, -1.0).is_ok());
        assert!(i.set_real(2, 3.0).unwrap_err().contains("speed (value reference 2) is an output"));
        assert!(i.set_real(SPEED_COMMAND_KMH, 200.0).is_err());
        assert!(i.set_boolean(USE_DRIVER_INPUTS, true).unwrap_err().contains("fixed parameter"));
        assert!(i.get_real(999).is_err());
        // the m113 has no gun: a press is a warning, not an error
        i.set_boolean(FIRE, true).unwrap();
        assert_eq!(i.do_step(0.0, 0.01).unwrap().len(), 1);
        assert!(i.do_step(0.01, 0.01).unwrap().is_empty(), "held, not pressed again");
    }
}
