//! The reference integrator's view of the model: the model as an ODE over the packed state, with
//! exact arm geometry, for classic Runge-Kutta 4 ([`Integrator::Rk4`](super::settings::Integrator::Rk4)), the
//! reference of the step-size study.

use nalgebra::{Quaternion, SVector};

use super::model::Model;
use super::state::{Rates, State, STATE_LEN, TOP_RUN_AT};
use crate::params::MAX_WHEELS;
use crate::running_gear::top_run::TOP_RUN_MAX_MODES;

/// The model as an ODE for the reference integrator: exact arm geometry, loads averaged over the
/// current step.
pub(super) struct Reference<'a> {
    pub(super) model: &'a Model,
    /// s, the step's start and end.
    pub(super) step: (f64, f64),
    /// The evaluation at the step's start: the hull's accelerations the top runs feel in every
    /// stage (as in the semi-implicit step, a step late).
    pub(super) start: &'a Rates,
}

impl numerics::ode::OdeSystem<STATE_LEN> for Reference<'_> {
    fn derivative(&self, _stage_time: f64, y: &SVector<f64, STATE_LEN>) -> SVector<f64, STATE_LEN> {
        let st = State::from_vector(y);
        let mut arms = self.model.exact_arms(&st);
        let mut rates = *self.start;
        // the speed profile at the step's start and the pulses averaged over the step, for
        // every stage, as the semi-implicit scheme sees them
        let (t0, t1) = self.step;
        self.model.evaluate(t0, t1, &st, &mut arms, &mut rates);
        let q = Quaternion::new(y[3], y[4], y[5], y[6]);
        let dq = q * Quaternion::new(0.0, st.omega.x, st.omega.y, st.omega.z) * 0.5;
        let mut d = SVector::<f64, STATE_LEN>::zeros();
        d.fixed_rows_mut::<3>(0).copy_from(&st.vel);
        d[3] = dq.w;
        d[4] = dq.i;
        d[5] = dq.j;
        d[6] = dq.k;
        d.fixed_rows_mut::<3>(7).copy_from(&rates.accel);
        d.fixed_rows_mut::<3>(10).copy_from(&rates.alpha);
        for i in 0..self.model.n() {
            d[13 + i] = st.wheel_vz[i];
            d[13 + MAX_WHEELS + i] = rates.wheel_az[i];
        }
        d[13 + 2 * MAX_WHEELS] = rates.s_dot;
        d[14 + 2 * MAX_WHEELS] = st.v_cmd;
        d[15 + 2 * MAX_WHEELS] = rates.v_cmd_dot;
        for k in 0..2 {
            for m in 0..TOP_RUN_MAX_MODES {
                d[TOP_RUN_AT + k * TOP_RUN_MAX_MODES + m] = st.top_qd[k][m];
                d[TOP_RUN_AT + (2 + k) * TOP_RUN_MAX_MODES + m] = rates.top_qdd[k][m];
            }
        }
        d
    }
}
