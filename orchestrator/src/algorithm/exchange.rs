//! The exchange: buffers of the latest outputs read, by type, and each instance's port (which
//! outputs it publishes where in the buffers, which inputs it reads from where). Inputs are
//! set from the buffers before a slave steps and outputs read into them after (the lag
//! convention is in the [module documentation](super)).

use super::{AlgorithmError, CouplingHold, FixedStepAlgorithm, StrongCoupling};
use crate::slave::{Slave, SlaveError};
use modeldesc::VarType;
use serde::{Deserialize, Serialize};

/// The exchange buffers: latest outputs read, by type. Part of a checkpoint.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct Exchange {
    pub reals: Vec<f64>,
    pub integers: Vec<i32>,
    pub booleans: Vec<bool>,
}

/// A variable read into the exchange buffer after each step (connection source or recorded).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Location {
    pub ty: VarType,
    /// Index into the buffer of that type.
    pub index: usize,
}

/// The inputs of one type of an instance: value references, where each one's value is in the
/// buffer, and the values set last.
#[derive(Debug, Default)]
pub(super) struct Inputs<T> {
    pub(super) vrs: Vec<u32>,
    pub(super) src: Vec<usize>,
    pub(super) buf: Vec<T>,
    /// Connection index (into `connections`) of each input.
    pub(super) conn: Vec<usize>,
}

/// What one instance publishes into the buffers and reads from them.
#[derive(Debug, Default)]
pub(super) struct Port {
    pub(super) real_out: Vec<u32>,
    pub(super) real_at: usize,
    pub(super) int_out: Vec<u32>,
    pub(super) int_at: usize,
    pub(super) bool_out: Vec<u32>,
    pub(super) bool_at: usize,
    pub(super) real_in: Inputs<f64>,
    /// (factor, offset) per Real input.
    pub(super) real_fo: Vec<(f64, f64)>,
    /// Real input fed by a member of the same strongly coupled group.
    pub(super) real_internal: Vec<bool>,
    /// For internal inputs: the coupling value at the start of the group step, `t_n`.
    pub(super) real_start: Vec<f64>,
    pub(super) int_in: Inputs<i32>,
    pub(super) bool_in: Inputs<bool>,
}

impl Port {
    /// The list of outputs of type `ty` read after each step (`None` for String).
    fn reads_mut(&mut self, ty: VarType) -> Option<&mut Vec<u32>> {
        match ty {
            VarType::Real => Some(&mut self.real_out),
            VarType::Integer => Some(&mut self.int_out),
            VarType::Boolean => Some(&mut self.bool_out),
            VarType::String => None,
        }
    }

    /// Add output `vr` of type `ty` to the outputs read (once).
    pub(super) fn read(&mut self, ty: VarType, vr: u32) {
        if let Some(list) = self.reads_mut(ty) {
            if !list.contains(&vr) {
                list.push(vr);
            }
        }
    }

    /// Buffer index of output `vr` of type `ty` (after [`FixedStepAlgorithm::layout`]).
    pub(super) fn index(&self, ty: VarType, vr: u32) -> usize {
        let (at, out) = match ty {
            VarType::Real => (self.real_at, &self.real_out),
            VarType::Integer => (self.int_at, &self.int_out),
            _ => (self.bool_at, &self.bool_out),
        };
        at + out.iter().position(|&v| v == vr).unwrap_or(0)
    }
}

impl FixedStepAlgorithm {
    /// Assign buffer offsets to every port's outputs (after the output lists change).
    pub(super) fn layout(&mut self) {
        let (mut r, mut i, mut b) = (0, 0, 0);
        for p in &mut self.ports {
            p.real_at = r;
            r += p.real_out.len();
            p.int_at = i;
            i += p.int_out.len();
            p.bool_at = b;
            b += p.bool_out.len();
        }
        self.exchange.reals.resize(r, 0.0);
        self.exchange.integers.resize(i, 0);
        self.exchange.booleans.resize(b, false);
    }

    /// Point every input at its source's place in the buffers (after [`Self::layout`]).
    pub(super) fn resolve_sources(&mut self) {
        for c in 0..self.ports.len() {
            let real = self.sources(&self.ports[c].real_in.conn);
            let int = self.sources(&self.ports[c].int_in.conn);
            let boolean = self.sources(&self.ports[c].bool_in.conn);
            let p = &mut self.ports[c];
            p.real_in.src = real;
            p.int_in.src = int;
            p.bool_in.src = boolean;
        }
    }

    fn sources(&self, conns: &[usize]) -> Vec<usize> {
        conns
            .iter()
            .map(|&ci| {
                let con = &self.connections[ci];
                self.ports[con.from].index(con.ty, con.from_vr)
            })
            .collect()
    }

    /// Buffer locations of extra variables `(instance, type, vr)` to read after each step
    /// (observers' variables). Adds them to the read lists; call before `initialize`.
    pub fn locations(
        &mut self,
        reads: &[(usize, VarType, u32)],
    ) -> Result<Vec<Location>, AlgorithmError> {
        for &(i, ty, vr) in reads {
            let Some(p) = self.ports.get_mut(i) else {
                return Err(AlgorithmError::Config(format!(
                    "recorded variable of unknown instance index {i}"
                )));
            };
            if ty == VarType::String {
                return Err(AlgorithmError::Config(format!(
                    "{}: String variables cannot be recorded",
                    self.names[i]
                )));
            }
            p.read(ty, vr);
        }
        // recompute layout and input sources (offsets moved)
        self.exchange = Exchange::default();
        self.layout();
        self.resolve_sources();
        Ok(reads
            .iter()
            .map(|&(i, ty, vr)| Location {
                ty,
                index: self.ports[i].index(ty, vr),
            })
            .collect())
    }

    /// Latest exchanged values.
    pub fn exchange(&self) -> &Exchange {
        &self.exchange
    }

    /// Replace the exchange buffers (checkpoint restart).
    pub fn set_exchange(&mut self, e: Exchange) -> Result<(), AlgorithmError> {
        if e.reals.len() != self.exchange.reals.len()
            || e.integers.len() != self.exchange.integers.len()
            || e.booleans.len() != self.exchange.booleans.len()
        {
            return Err(AlgorithmError::Config(
                "checkpoint exchange buffers do not match this system".into(),
            ));
        }
        self.exchange = e;
        Ok(())
    }

    /// The value input `k` of port `p` gets now: `factor·y + offset`, and for a strongly
    /// coupled input in `group` mode the hold rule and relaxation applied.
    #[inline]
    pub(super) fn input_value(
        p: &Port,
        ex: &Exchange,
        k: usize,
        group: bool,
        repeat: bool,
        sc: &StrongCoupling,
    ) -> f64 {
        let (f, o) = p.real_fo[k];
        let v = ex.reals[p.real_in.src[k]] * f + o;
        if !(group && p.real_internal[k]) {
            return v;
        }
        let target = match sc.hold {
            CouplingHold::Midpoint => 0.5 * (p.real_start[k] + v),
            CouplingHold::End => v,
        };
        if repeat && sc.relaxation != 1.0 {
            p.real_in.buf[k] + sc.relaxation * (target - p.real_in.buf[k])
        } else {
            target
        }
    }

    /// Set the inputs of instance `i` from the buffers; with `group`, strongly coupled inputs
    /// take the hold rule (and, on a `repeat`, the relaxation).
    pub(super) fn set_inputs_mode(
        &mut self,
        slaves: &mut [Box<dyn Slave>],
        i: usize,
        group: bool,
        repeat: bool,
    ) -> Result<(), SlaveError> {
        self.set_inputs_of(&mut *slaves[i], i, group, repeat)
    }

    /// [`set_inputs_mode`](Self::set_inputs_mode) on slave `s` (instance `i`), for the
    /// stepping loop to call on a concrete slave type.
    #[inline]
    pub(super) fn set_inputs_of<S: Slave + ?Sized>(
        &mut self,
        s: &mut S,
        i: usize,
        group: bool,
        repeat: bool,
    ) -> Result<(), SlaveError> {
        let sc = &self.config.strong_coupling;
        let ex = &self.exchange;
        let p = &mut self.ports[i];
        if group {
            for k in 0..p.real_in.vrs.len() {
                let v = Self::input_value(p, ex, k, group, repeat, sc);
                p.real_in.buf[k] = v;
            }
        } else {
            Self::gather(p, ex);
        }
        if !p.real_in.vrs.is_empty() {
            s.set_real(&p.real_in.vrs, &p.real_in.buf)?;
        }
        if !(p.int_in.vrs.is_empty() && p.bool_in.vrs.is_empty()) {
            Self::set_discrete(s, p, ex)?;
        }
        Ok(())
    }

    /// The plain exchange into port `p`'s Real input values: factor·y + offset from the
    /// precomputed source index.
    #[inline]
    pub(super) fn gather(p: &mut Port, ex: &Exchange) {
        for ((b, &src), &(f, o)) in p.real_in.buf.iter_mut().zip(&p.real_in.src).zip(&p.real_fo) {
            *b = ex.reals.get(src).copied().unwrap_or(f64::NAN) * f + o;
        }
    }

    /// The Integer and Boolean inputs of port `p` from the buffers (out of line: few
    /// instances have them, and the Real path stays short).
    #[inline(never)]
    pub(super) fn set_discrete<S: Slave + ?Sized>(
        s: &mut S,
        p: &mut Port,
        ex: &Exchange,
    ) -> Result<(), SlaveError> {
        for k in 0..p.int_in.vrs.len() {
            p.int_in.buf[k] = ex.integers[p.int_in.src[k]];
        }
        for k in 0..p.bool_in.vrs.len() {
            p.bool_in.buf[k] = ex.booleans[p.bool_in.src[k]];
        }
        if !p.int_in.vrs.is_empty() {
            s.set_integer(&p.int_in.vrs, &p.int_in.buf)?;
        }
        if !p.bool_in.vrs.is_empty() {
            s.set_boolean(&p.bool_in.vrs, &p.bool_in.buf)?;
        }
        Ok(())
    }

    /// Set the inputs of instance `i` from the buffers (the plain exchange).
    pub(super) fn set_inputs(
        &mut self,
        slaves: &mut [Box<dyn Slave>],
        i: usize,
    ) -> Result<(), SlaveError> {
        self.set_inputs_of(&mut *slaves[i], i, false, false)
    }

    /// Read the outputs of instance `i` into the buffers.
    pub(super) fn get_outputs(
        &mut self,
        slaves: &mut [Box<dyn Slave>],
        i: usize,
    ) -> Result<(), SlaveError> {
        self.get_outputs_of(&mut *slaves[i], i)
    }

    /// [`get_outputs`](Self::get_outputs) from slave `s` (instance `i`).
    #[inline]
    pub(super) fn get_outputs_of<S: Slave + ?Sized>(
        &mut self,
        s: &mut S,
        i: usize,
    ) -> Result<(), SlaveError> {
        let p = &self.ports[i];
        let ex = &mut self.exchange;
        if !p.real_out.is_empty() {
            let out = ex
                .reals
                .get_mut(p.real_at..p.real_at + p.real_out.len())
                .unwrap_or_default();
            s.get_real(&p.real_out, out)?;
        }
        if !(p.int_out.is_empty() && p.bool_out.is_empty()) {
            Self::get_discrete(s, p, ex)?;
        }
        Ok(())
    }

    /// The Integer and Boolean outputs of port `p` into the buffers (out of line, as
    /// [`set_discrete`](Self::set_discrete)).
    #[inline(never)]
    pub(super) fn get_discrete<S: Slave + ?Sized>(
        s: &mut S,
        p: &Port,
        ex: &mut Exchange,
    ) -> Result<(), SlaveError> {
        if !p.int_out.is_empty() {
            s.get_integer(
                &p.int_out,
                &mut ex.integers[p.int_at..p.int_at + p.int_out.len()],
            )?;
        }
        if !p.bool_out.is_empty() {
            s.get_boolean(
                &p.bool_out,
                &mut ex.booleans[p.bool_at..p.bool_at + p.bool_out.len()],
            )?;
        }
        Ok(())
    }
}
