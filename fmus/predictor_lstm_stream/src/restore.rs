//! Checks of a network and LSTM state restored from a serialised FMU state: the bounds
//! [`StreamNet::from_bytes`] applies to a weights file (sizes within `1..=MAX_SIZE`, tensors
//! of exactly the shapes the sizes give, finite values, `dt_s` finite and positive), and a
//! recurrent state of the network's size.

use crate::net::{LstmState, StreamNet};
use predictor_common::restore::NetCheck;

const WHAT: NetCheck<'static> = NetCheck {
    what: "predictor_lstm_stream",
};

impl StreamNet {
    /// See the module documentation.
    pub fn check_restored(&self) -> Result<(), String> {
        let c = WHAT;
        for (k, n) in [
            ("hidden", self.hidden),
            ("fc", self.fc),
            ("horizon_steps", self.horizon_steps),
            ("warmup", self.warmup),
        ] {
            c.size(k, n)?;
        }
        c.dt_and_scale(self.dt_s, [self.scale[0] as f64, self.scale[1] as f64])?;
        let (h, f, m2) = (self.hidden, self.fc, 2 * self.horizon_steps);
        let h4 = 4 * h;
        c.tensor("lstm.weight_ih_l0", &self.w_ih, &[h4, 2])?;
        c.tensor("lstm.weight_hh_l0", &self.w_hh, &[h4, h])?;
        c.tensor("lstm.bias_ih_l0", &self.b_ih, &[h4])?;
        c.tensor("lstm.bias_hh_l0", &self.b_hh, &[h4])?;
        c.tensor("fc1.weight", &self.fc1_w, &[f, h])?;
        c.tensor("fc1.bias", &self.fc1_b, &[f])?;
        c.tensor("fc2.weight", &self.fc2_w, &[m2, f])?;
        c.tensor("fc2.bias", &self.fc2_b, &[m2])?;
        Ok(())
    }
}

impl LstmState {
    /// h and c of `hidden` finite values, the gate scratch of 4·hidden.
    pub fn check_restored(&self, hidden: usize) -> Result<(), String> {
        let c = WHAT;
        c.tensor("state.h", &self.h, &[hidden])?;
        c.tensor("state.c", &self.c, &[hidden])?;
        if self.gates_len() != 4 * hidden {
            return Err(format!(
                "predictor_lstm_stream: restored state: gate scratch of {} values, expected {}",
                self.gates_len(),
                4 * hidden
            ));
        }
        Ok(())
    }
}
