//! The FMU state of an instance (`fmi2GetFMUstate` and the rest): saved states are kept in
//! slots of the instance, addressed by [`StateHandle`], and freed with it.

use super::ffi::*;
use super::FmuSlave;
use crate::slave::{SlaveError, StateHandle};

impl FmuSlave {
    /// The saved state `h`, or an error naming it.
    fn state(&self, call: &'static str, h: StateHandle) -> Result<fmi2FMUstate, SlaveError> {
        match self.states.get(h.0) {
            Some(s) if !s.is_null() => Ok(*s),
            _ => Err(SlaveError::InvalidState {
                instance: self.name.clone(),
                call,
                reason: format!("no saved state {}", h.0),
            }),
        }
    }

    /// Keep `s` in a free slot (or a new one).
    fn store_state(&mut self, s: fmi2FMUstate) -> StateHandle {
        if let Some(i) = self.states.iter().position(|x| x.is_null()) {
            self.states[i] = s;
            StateHandle(i)
        } else {
            self.states.push(s);
            StateHandle(self.states.len() - 1)
        }
    }

    /// `fmi2GetFMUstate` into a new state.
    pub(super) fn get_fmu_state(&mut self) -> Result<StateHandle, SlaveError> {
        self.guard("fmi2GetFMUstate")?;
        let f = self
            .lib
            .api
            .get_fmu_state
            .ok_or_else(|| self.unsupported("fmi2GetFMUstate", "fmi2GetFMUstate"))?;
        let mut st: fmi2FMUstate = std::ptr::null_mut();
        // SAFETY: st is a null state, so the FMU allocates a new one.
        let s = unsafe { f(self.c, &mut st) };
        self.check("fmi2GetFMUstate", s)?;
        if st.is_null() {
            return Err(SlaveError::InvalidState {
                instance: self.name.clone(),
                call: "fmi2GetFMUstate",
                reason: "FMU returned a NULL state".into(),
            });
        }
        Ok(self.store_state(st))
    }

    /// `fmi2GetFMUstate` into the saved state `h`.
    pub(super) fn update_fmu_state(&mut self, h: StateHandle) -> Result<(), SlaveError> {
        self.guard("fmi2GetFMUstate")?;
        let f = self
            .lib
            .api
            .get_fmu_state
            .ok_or_else(|| self.unsupported("fmi2GetFMUstate", "fmi2GetFMUstate"))?;
        let mut st = self.state("fmi2GetFMUstate", h)?;
        // SAFETY: st is a state of this instance; the FMU overwrites it in place.
        let s = unsafe { f(self.c, &mut st) };
        self.check("fmi2GetFMUstate", s)?;
        if let Some(slot) = self.states.get_mut(h.0) {
            *slot = st;
        }
        Ok(())
    }

    /// `fmi2SetFMUstate` from the saved state `h`.
    pub(super) fn set_fmu_state(&mut self, h: StateHandle) -> Result<(), SlaveError> {
        self.guard("fmi2SetFMUstate")?;
        let f = self
            .lib
            .api
            .set_fmu_state
            .ok_or_else(|| self.unsupported("fmi2SetFMUstate", "fmi2SetFMUstate"))?;
        let st = self.state("fmi2SetFMUstate", h)?;
        // SAFETY: st is a state of this instance.
        let s = unsafe { f(self.c, st) };
        self.check("fmi2SetFMUstate", s)
    }

    /// `fmi2FreeFMUstate` of the saved state `h`.
    pub(super) fn free_fmu_state(&mut self, h: StateHandle) -> Result<(), SlaveError> {
        self.guard("fmi2FreeFMUstate")?;
        let f = self
            .lib
            .api
            .free_fmu_state
            .ok_or_else(|| self.unsupported("fmi2FreeFMUstate", "fmi2FreeFMUstate"))?;
        let mut st = self.state("fmi2FreeFMUstate", h)?;
        // SAFETY: st is a state of this instance; freed once (slot is nulled).
        let s = unsafe { f(self.c, &mut st) };
        if let Some(slot) = self.states.get_mut(h.0) {
            *slot = std::ptr::null_mut();
        }
        self.check("fmi2FreeFMUstate", s)
    }

    /// The bytes of the saved state `h` (`fmi2SerializeFMUstate`).
    pub(super) fn serialize_fmu_state(&mut self, h: StateHandle) -> Result<Vec<u8>, SlaveError> {
        self.guard("fmi2SerializeFMUstate")?;
        let (Some(size_f), Some(ser_f)) = (
            self.lib.api.serialized_fmu_state_size,
            self.lib.api.serialize_fmu_state,
        ) else {
            return Err(self.unsupported(
                "fmi2SerializeFMUstate",
                "fmi2SerializedFMUstateSize/fmi2SerializeFMUstate",
            ));
        };
        let st = self.state("fmi2SerializeFMUstate", h)?;
        let mut n = 0usize;
        // SAFETY: st is a state of this instance.
        let s = unsafe { size_f(self.c, st, &mut n) };
        self.check("fmi2SerializedFMUstateSize", s)?;
        let mut buf = vec![0u8; n];
        // SAFETY: buf has n bytes.
        let s = unsafe { ser_f(self.c, st, buf.as_mut_ptr() as *mut fmi2Byte, n) };
        self.check("fmi2SerializeFMUstate", s)?;
        Ok(buf)
    }

    /// A new state from `bytes` (`fmi2DeSerializeFMUstate`).
    pub(super) fn deserialize_fmu_state(
        &mut self,
        bytes: &[u8],
    ) -> Result<StateHandle, SlaveError> {
        self.guard("fmi2DeSerializeFMUstate")?;
        let f = self.lib.api.deserialize_fmu_state.ok_or_else(|| {
            self.unsupported("fmi2DeSerializeFMUstate", "fmi2DeSerializeFMUstate")
        })?;
        let mut st: fmi2FMUstate = std::ptr::null_mut();
        // SAFETY: bytes is a valid buffer of its length; the FMU allocates the state.
        let s = unsafe {
            f(
                self.c,
                bytes.as_ptr() as *const fmi2Byte,
                bytes.len(),
                &mut st,
            )
        };
        self.check("fmi2DeSerializeFMUstate", s)?;
        if st.is_null() {
            return Err(SlaveError::InvalidState {
                instance: self.name.clone(),
                call: "fmi2DeSerializeFMUstate",
                reason: "FMU returned a NULL state".into(),
            });
        }
        Ok(self.store_state(st))
    }
}
