//! Checks of a network restored from a serialised FMU state: the bounds
//! [`LstmNet::from_bytes`] applies to a weights file (sizes within `1..=MAX_SIZE`, tensors of
//! exactly the shapes the sizes give, finite values, `dt_s` finite and positive).

use crate::net::LstmNet;
use predictor_common::restore::NetCheck;

impl LstmNet {
    /// See the module documentation.
    pub fn check_restored(&self) -> Result<(), String> {
        let c = NetCheck {
            what: "predictor_lstm",
        };
        for (k, n) in [
            ("hidden", self.hidden),
            ("fc", self.fc),
            ("window", self.window),
            ("horizon_steps", self.horizon_steps),
        ] {
            c.size(k, n)?;
        }
        c.dt_and_scale(self.dt_s, self.scale)?;
        let (h, f, m2) = (self.hidden, self.fc, 2 * self.horizon_steps);
        let h4 = 4 * h;
        c.tensor("lstm.weight_ih_l0", &self.w_ih, &[h4, 2])?;
        c.tensor("lstm.weight_hh_l0", &self.w_hh, &[h4, h])?;
        c.tensor("lstm.bias_ih_l0", &self.b_ih, &[h4])?;
        c.tensor("lstm.bias_hh_l0", &self.b_hh, &[h4])?;
        c.tensor("fc1.weight", &self.fc1_w, &[f, h])?;
        c.tensor("fc1.bias", &self.fc1_b, &[f])?;
        c.tensor("fc2.weight", &self.fc2_w, &[f, f])?;
        c.tensor("fc2.bias", &self.fc2_b, &[f])?;
        c.tensor("fc3.weight", &self.fc3_w, &[m2, f])?;
        c.tensor("fc3.bias", &self.fc3_b, &[m2])?;
        Ok(())
    }
}
