//! What an `fmi2Component` points to: the model, its value store, the time bookkeeping, the
//! state-machine state, the logger; and the FMU-state snapshot with its serialised form.
//!
//! Time is kept as `base + n*h` ([`Clock`]): a run of equal steps `h` never accumulates
//! rounding (`t += h` would); a change of step size rebases.

use crate::describe::Described;
use crate::log::Logger;
use crate::model::{Model, Values};
use crate::state::State;
use serde::{Deserialize, Serialize};
use std::ffi::CString;
use std::path::PathBuf;

/// Communication-point time as `base + n*h`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Clock {
    base: f64,
    h: f64,
    n: u64,
}

impl Clock {
    /// A clock at `t0`.
    pub fn at(t0: f64) -> Clock {
        Clock {
            base: t0,
            h: 0.0,
            n: 0,
        }
    }
    /// Current time.
    pub fn now(&self) -> f64 {
        if self.n == 0 {
            self.base
        } else {
            self.base + self.n as f64 * self.h
        }
    }
    /// The time after a step of `h` (not yet taken).
    pub fn after(&self, h: f64) -> f64 {
        let mut c = *self;
        c.advance(h);
        c.now()
    }
    /// Take a step of `h`.
    pub fn advance(&mut self, h: f64) {
        if self.n > 0 && h.to_bits() != self.h.to_bits() {
            self.base = self.now();
            self.n = 0;
        }
        self.h = h;
        self.n += 1;
    }
}

/// Tolerance for comparing communication points: `1e-9 * max(1, |t|)`.
pub fn time_tolerance(t: f64) -> f64 {
    1e-9 * t.abs().max(1.0)
}

/// The part of an instance an FMU state captures (and `fmi2SetFMUstate` restores).
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(bound = "M: Model")]
pub struct Snapshot<M: Model> {
    pub model: M,
    pub values: Values,
    pub clock: Clock,
    pub start_time: f64,
    pub stop_time: Option<f64>,
    pub state: State,
    pub dirty: bool,
}

/// What an `fmi2FMUstate` points to.
pub struct FmuState<M: Model> {
    pub snapshot: Snapshot<M>,
    /// Serialised form, computed by `fmi2SerializedFMUstateSize` and reused by
    /// `fmi2SerializeFMUstate`.
    pub serialized: Option<Vec<u8>>,
}

/// Magic at the start of a serialised FMU state.
pub const STATE_MAGIC: &[u8; 8] = b"RSFMI2ST";
/// Format version of the serialised FMU state (2: with a body length and a SHA-256).
pub const STATE_FORMAT: u32 = 2;

fn sha256(parts: &[&[u8]]) -> [u8; 32] {
    use sha2::Digest;
    let mut h = sha2::Sha256::new();
    for p in parts {
        h.update(p);
    }
    h.finalize().into()
}

/// Serialise: magic, format (u32 LE), GUID length (u32 LE), GUID bytes, body length (u64 LE),
/// SHA-256 of everything before it and of the body, body = postcard(snapshot).
pub fn serialize_snapshot<M: Model>(s: &Snapshot<M>, guid: &str) -> Result<Vec<u8>, String> {
    let mut out = Vec::new();
    out.extend_from_slice(STATE_MAGIC);
    out.extend_from_slice(&STATE_FORMAT.to_le_bytes());
    let g = guid.as_bytes();
    let glen = u32::try_from(g.len()).map_err(|_| "GUID too long".to_string())?;
    out.extend_from_slice(&glen.to_le_bytes());
    out.extend_from_slice(g);
    let body =
        postcard::to_stdvec(s).map_err(|e| format!("cannot serialise the FMU state: {e}"))?;
    out.extend_from_slice(&(body.len() as u64).to_le_bytes());
    let sum = sha256(&[&out, &body]);
    out.extend_from_slice(&sum);
    out.extend_from_slice(&body);
    Ok(out)
}

/// Inverse of [`serialize_snapshot`]; every mismatch is a message saying what was expected.
/// The checksum is verified before the body is decoded, so a damaged byte anywhere is
/// refused; what a well-formed body holds is checked by [`check_snapshot`] and the model's
/// [`Model::validate_restored`].
pub fn deserialize_snapshot<M: Model>(bytes: &[u8], guid: &str) -> Result<Snapshot<M>, String> {
    let head = |r: std::ops::Range<usize>| {
        bytes
            .get(r)
            .ok_or_else(|| format!("serialized state too short ({} bytes)", bytes.len()))
    };
    let magic = head(0..8)?;
    if magic != STATE_MAGIC {
        return Err("not a serialized FMU state of this FMU layer (bad magic)".into());
    }
    let u32_at = |i: usize| -> Result<u32, String> {
        let b = head(i..i + 4)?;
        let mut a = [0u8; 4];
        a.copy_from_slice(b);
        Ok(u32::from_le_bytes(a))
    };
    let format = u32_at(8)?;
    if format != STATE_FORMAT {
        return Err(format!(
            "serialized state format {format}, expected {STATE_FORMAT}"
        ));
    }
    let glen = u32_at(12)? as usize;
    let gend = 16usize
        .checked_add(glen)
        .ok_or_else(|| "serialized state: GUID length out of range".to_string())?;
    let g = head(16..gend)?;
    let mut lb = [0u8; 8];
    lb.copy_from_slice(head(gend..gend + 8)?);
    let body_len = u64::from_le_bytes(lb);
    let sum = head(gend + 8..gend + 40)?;
    let body = bytes.get((gend + 40).min(bytes.len())..).unwrap_or(&[]);
    if g != guid.as_bytes() {
        return Err(format!(
            "serialized state belongs to FMU GUID {}, this FMU is {guid}",
            String::from_utf8_lossy(g)
        ));
    }
    if (body.len() as u64) < body_len {
        return Err(format!(
            "serialized state truncated: body of {} bytes, the header says {body_len}",
            body.len()
        ));
    }
    if body.len() as u64 > body_len {
        return Err(format!(
            "serialized state has {} trailing bytes",
            body.len() as u64 - body_len
        ));
    }
    if sha256(&[head(0..gend + 8)?, body]) != sum {
        return Err("serialized state is damaged: checksum (SHA-256) mismatch".into());
    }
    let (s, rest): (Snapshot<M>, &[u8]) =
        postcard::take_from_bytes(body).map_err(|e| format!("serialized state is corrupt: {e}"))?;
    if !rest.is_empty() {
        return Err(format!(
            "serialized state has {} trailing bytes",
            rest.len()
        ));
    }
    Ok(s)
}

/// What every restored state must satisfy, whatever the model: a value store of the shape
/// the description gives, finite times, and a clock that can advance.
pub fn check_snapshot<M: Model>(
    s: &Snapshot<M>,
    md: &modeldesc::ModelDescription,
) -> Result<(), String> {
    let want = Values::from_description(md);
    let shape = |v: &Values| {
        [
            v.reals.len(),
            v.integers.len(),
            v.booleans.len(),
            v.strings.len(),
        ]
    };
    if shape(&s.values) != shape(&want) {
        return Err(format!(
            "serialized state: value store of {:?} (Real, Integer, Boolean, String), this FMU has {:?}",
            shape(&s.values),
            shape(&want)
        ));
    }
    let Clock { base, h, n } = s.clock;
    if !(base.is_finite() && h.is_finite() && h >= 0.0 && s.clock.now().is_finite()) {
        return Err(format!(
            "serialized state: time {base} s + {n} x {h} s is not a finite communication point"
        ));
    }
    if !s.start_time.is_finite() || s.stop_time.is_some_and(|t| !t.is_finite()) {
        return Err(format!(
            "serialized state: start time {} s / stop time {:?} s not finite",
            s.start_time, s.stop_time
        ));
    }
    if let Some(stop) = s.stop_time {
        if s.clock.now() > stop + time_tolerance(stop) {
            return Err(format!(
                "serialized state: time {} s is past its stop time {stop} s",
                s.clock.now()
            ));
        }
    }
    Ok(())
}

/// An FMU instance.
pub struct Instance<M: Model> {
    pub state: State,
    pub model: M,
    pub values: Values,
    pub clock: Clock,
    pub start_time: f64,
    pub stop_time: Option<f64>,
    pub tolerance: Option<f64>,
    /// Inputs/parameters were set since outputs were last computed.
    pub dirty: bool,
    pub log: Logger,
    pub desc: &'static Described,
    pub instance_name: String,
    pub resource_dir: Option<PathBuf>,
    /// Keeps the strings returned by the last `fmi2GetString` alive (FMI 2.0: valid until the
    /// next call on this instance).
    pub string_out: Vec<CString>,
}

impl<M: Model> Instance<M> {
    /// Capture the state.
    pub fn snapshot(&self) -> Snapshot<M> {
        Snapshot {
            model: self.model.clone(),
            values: self.values.clone(),
            clock: self.clock,
            start_time: self.start_time,
            stop_time: self.stop_time,
            state: self.state,
            dirty: self.dirty,
        }
    }
    /// Restore a captured state.
    pub fn restore(&mut self, s: &Snapshot<M>) {
        self.model = s.model.clone();
        self.values = s.values.clone();
        self.clock = s.clock;
        self.start_time = s.start_time;
        self.stop_time = s.stop_time;
        self.state = s.state;
        self.dirty = s.dirty;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn clock_is_t0_plus_n_h_and_rebases_on_a_new_step() {
        let mut c = Clock::at(0.0);
        for _ in 0..10 {
            c.advance(0.1);
        }
        assert_eq!(c.now(), 10.0 * 0.1);
        c.advance(0.5);
        assert_eq!(c.now(), 10.0 * 0.1 + 0.5);
        assert_eq!(c.after(0.5), 10.0 * 0.1 + 0.5 + 0.5);
    }
}
