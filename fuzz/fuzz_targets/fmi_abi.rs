//! Fuzz the FMI 2.0 C boundary of every FMU of the project, in-process.
//!
//! The first input byte picks the model (barge_motion, sahc_cylinder, sling_set,
//! wreck_dynamics, sensor_filter, predictor_ar, predictor_wiener, and predictor_lstm with the
//! `lstm` feature); the rest is a sequence of
//! API calls through the very generic `fmi2_export::abi::*::<Model>` functions the exported
//! `fmi2Xxx` symbols call: instantiate with the right or a wrong GUID / fmuType, setup,
//! initialisation, set/get of arbitrary value references and values (NaN, infinities,
//! extremes, scaled start values), do_step with the tracked or an arbitrary time and step,
//! FMU state get/set/free/serialise/deserialise (arbitrary bytes, or a valid serialisation
//! with fuzz-chosen bytes overwritten, so the postcard body of the model struct is reached),
//! reset, terminate, cancel, status queries, free and re-instantiate.
//!
//! Checked: no panic at all (libfuzzer-sys aborts on every panic, also one the guard would
//! have caught and turned into fmi2Fatal: the house style allows none on ABI paths); every
//! returned status is one of the FMI enumerators; instantiation with a wrong GUID or a wrong
//! fmuType returns null; every message reaches the logger as data ("%s"); serialise →
//! deserialise → serialise gives the same bytes. A returned fmi2Error/fmi2Fatal is fine.
//!
//! Limit (documented in README.md): `h` is kept at or below 10 s and at most 24 steps run
//! per input, so that one input stays within libFuzzer's timeout; the FMUs sub-step at
//! millisecond rates, and an arbitrary `h = 1e300` would only measure patience.
#![no_main]

use predictor_common::weights::TrainedNet as _;
use fmi2_export::abi;
use fmi2_conformance::{Ctx, Harness};
use fmi2_export::types::*;
use fmi2_export::Model;
use libfuzzer_sys::arbitrary::Unstructured;
use libfuzzer_sys::fuzz_target;
use modeldesc::VarKind;
use std::ffi::CString;
use std::os::raw::c_char;
use std::ptr::{null, null_mut};

const BARGE_RES: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/../fmus/barge_motion/resources"
);
const AR_RES: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/../fmus/predictor_ar/resources"
);

/// `SAHC_FUZZ_SEEDS=<dir>`: write every model's generated modelDescription.xml (and the small
/// LSTM weights file) into `<dir>` once, as seeds for the parser targets (scripts/fuzz.sh).
fn dump_seeds() {
    static DONE: std::sync::OnceLock<()> = std::sync::OnceLock::new();
    DONE.get_or_init(|| {
        let Some(dir) = std::env::var_os("SAHC_FUZZ_SEEDS") else {
            return;
        };
        let dir = std::path::PathBuf::from(dir);
        let _ = std::fs::create_dir_all(&dir);
        fn one<M: Model>(dir: &std::path::Path) {
            let d = fmi2_export::describe::described::<M>();
            let name = format!("{}.xml", d.md.model_name);
            let _ = std::fs::write(dir.join(name), d.xml().to_bytes());
        }
        one::<barge_motion::BargeMotion>(&dir);
        one::<sahc_cylinder::SahcCylinder>(&dir);
        one::<sling_set::SlingSet>(&dir);
        one::<wreck_dynamics::WreckDynamics>(&dir);
        one::<sensor_filter::SensorFilter>(&dir);
        one::<predictor_ar::ArFmu>(&dir);
        one::<predictor_wiener::WienerFmu>(&dir);
        #[cfg(feature = "lstm")]
        {
            one::<predictor_lstm::LstmFmu>(&dir);
            let w = std::path::Path::new(lstm::resources()).join(predictor_lstm::WEIGHTS_FILE);
            if let Err(e) = predictor_lstm::LstmNet::from_file(&w) {
                eprintln!("fmi_abi: the fuzz LSTM weights are refused, LSTM runs are shallow: {e}");
            }
            let _ = std::fs::copy(w, dir.join(predictor_lstm::WEIGHTS_FILE));
        }
    });
}

fuzz_target!(|data: &[u8]| {
    dump_seeds();
    let mut u = Unstructured::new(data);
    let which: u8 = u.arbitrary().unwrap_or(0);
    #[cfg(feature = "lstm")]
    if which % 8 == 7 {
        return drive::<predictor_lstm::LstmFmu>(&mut u, lstm::resources());
    }
    match which % 7 {
        0 => drive::<barge_motion::BargeMotion>(&mut u, BARGE_RES),
        1 => drive::<sahc_cylinder::SahcCylinder>(&mut u, ""),
        2 => drive::<sling_set::SlingSet>(&mut u, ""),
        3 => drive::<wreck_dynamics::WreckDynamics>(&mut u, ""),
        4 => drive::<sensor_filter::SensorFilter>(&mut u, ""),
        5 => drive::<predictor_ar::ArFmu>(&mut u, AR_RES),
        _ => drive::<predictor_wiener::WienerFmu>(&mut u, ""),
    }
});

#[cfg(feature = "lstm")]
#[path = "lstm_small.rs"]
mod lstm;

/// Value references declared per type, in table order.
struct Vrs {
    real: Vec<(u32, f64)>,
    int: Vec<(u32, i32)>,
    boolean: Vec<u32>,
    string: Vec<u32>,
}

fn vrs_of(md: &modeldesc::ModelDescription) -> Vrs {
    let mut v = Vrs {
        real: vec![],
        int: vec![],
        boolean: vec![],
        string: vec![],
    };
    for sv in &md.variables {
        match &sv.kind {
            VarKind::Real { start, .. } => v.real.push((sv.value_reference, start.unwrap_or(1.0))),
            VarKind::Integer { start, .. } => v.int.push((sv.value_reference, start.unwrap_or(0))),
            VarKind::Boolean { .. } => v.boolean.push(sv.value_reference),
            VarKind::String { .. } => v.string.push(sv.value_reference),
        }
    }
    v
}

fn pick<T: Copy>(u: &mut Unstructured, xs: &[T]) -> Option<T> {
    if xs.is_empty() {
        return None;
    }
    let i: usize = u.choose_index(xs.len()).unwrap_or(0);
    xs.get(i).copied()
}

/// A value reference: mostly a declared one, sometimes anything.
fn vr(u: &mut Unstructured, declared: &[u32]) -> u32 {
    let sel: u8 = u.arbitrary().unwrap_or(0);
    match (sel % 8, pick(u, declared)) {
        (0, _) | (_, None) => u.arbitrary().unwrap_or(u32::MAX),
        (_, Some(v)) => v,
    }
}

fn real(u: &mut Unstructured, start: f64) -> f64 {
    let sel: u8 = u.arbitrary().unwrap_or(0);
    match sel % 16 {
        0 => f64::NAN,
        1 => f64::INFINITY,
        2 => f64::NEG_INFINITY,
        3 => 0.0,
        4 => -0.0,
        5 => f64::MAX,
        6 => f64::MIN_POSITIVE,
        7 => -1.0,
        8 => 1e300,
        9 => f64::from_bits(u.arbitrary().unwrap_or(0)),
        10 => -start,
        11 => start * 1e6,
        12 => start * 1e-6,
        _ => {
            let k: i8 = u.arbitrary().unwrap_or(0);
            start * (1.0 + k as f64 / 64.0)
        }
    }
}

fn integer(u: &mut Unstructured, start: i32) -> i32 {
    let sel: u8 = u.arbitrary().unwrap_or(0);
    match sel % 6 {
        0 => i32::MIN,
        1 => i32::MAX,
        2 => -1,
        3 => u.arbitrary().unwrap_or(0),
        _ => start.wrapping_add((sel / 6) as i32 % 5 - 2),
    }
}

fn cstring(u: &mut Unstructured) -> CString {
    let n: u8 = u.arbitrary().unwrap_or(0);
    let mut b: Vec<u8> = (0..(n % 24))
        .map(|_| u.arbitrary::<u8>().unwrap_or(b'a'))
        .collect();
    b.retain(|&c| c != 0);
    CString::new(b).unwrap_or_default()
}

fn status_ok(s: fmi2Status) {
    // fmi2Status is the C int: every value the layer returns must be one of the enumerators.
    assert!(status_enumerator(s).is_some(), "status {s} out of range");
}

struct Run<'h, M: Model> {
    h: &'h Harness<M>,
    c: fmi2Component,
    t: f64,
    states: [fmi2FMUstate; 3],
    last_bytes: Vec<u8>,
}

impl<'h, M: Model> Run<'h, M> {
    fn drain(&self) {
        for m in self.h.take() {
            assert!(
                m.as_data,
                "message passed as a format string: {}",
                m.message
            );
        }
        let _ = fmi2_export::log::take_orphan_messages();
    }

    fn free_all(&mut self) {
        if self.c.is_null() {
            return;
        }
        for s in self.states.iter_mut() {
            if !s.is_null() {
                let st = unsafe { abi::free_fmu_state::<M>(self.c, s) };
                status_ok(st);
                if !s.is_null() {
                    // Refused (e.g. fatal instance): reclaim through a fresh healthy instance
                    // so the sanitizer's leak check stays meaningful.
                    let c2 = self.h.instance(false);
                    let st = unsafe { abi::free_fmu_state::<M>(c2, s) };
                    assert!(
                        st == fmi2OK && s.is_null(),
                        "free_fmu_state on a fresh instance failed"
                    );
                    unsafe { abi::free_instance::<M>(c2) };
                }
            }
        }
        unsafe { abi::free_instance::<M>(self.c) };
        self.c = null_mut();
        self.drain();
    }

    fn instantiate(&mut self, u: &mut Unstructured) {
        let sel: u8 = u.arbitrary().unwrap_or(0);
        let wrong_guid = sel % 16 == 1;
        let wrong_type = sel % 16 == 2;
        let guid = if wrong_guid {
            let mut g = cstring(u);
            if g.as_bytes() == self.h.guid.as_bytes() {
                g = CString::new("not-the-guid").unwrap_or_default();
            }
            g
        } else {
            self.h.guid.clone()
        };
        let ty = if wrong_type {
            let t: i32 = u.arbitrary().unwrap_or(0);
            if t == fmi2CoSimulation {
                fmi2ModelExchange
            } else {
                t
            }
        } else {
            fmi2CoSimulation
        };
        let res = self.h.resources.as_ref().map_or(null(), |r| r.as_ptr());
        let logging: bool = u.arbitrary().unwrap_or(false);
        let c = self.h.instantiate_raw(
            self.h.name.as_ptr(),
            ty,
            guid.as_ptr(),
            res,
            self.h.callbacks_ptr(),
            logging,
        );
        if wrong_guid || wrong_type {
            assert!(
                c.is_null(),
                "instantiate with a wrong GUID/fmuType returned an instance"
            );
        }
        self.c = c;
        self.t = 0.0;
        self.drain();
    }

    fn step(&mut self, u: &mut Unstructured, v: &Vrs) {
        let c = self.c;
        let op: u8 = u.arbitrary().unwrap_or(0);
        let st = unsafe {
            match op % 24 {
                0 => {
                    let tol_def: bool = u.arbitrary().unwrap_or(false);
                    let stop_def: bool = u.arbitrary().unwrap_or(false);
                    let start = if u.arbitrary::<u8>().unwrap_or(0) % 4 == 0 {
                        real(u, 1.0)
                    } else {
                        0.0
                    };
                    let stop = real(u, 10.0);
                    let s = abi::setup_experiment::<M>(
                        c,
                        tol_def as i32,
                        1e-6,
                        start,
                        stop_def as i32,
                        stop,
                    );
                    if s == fmi2OK {
                        self.t = start;
                    }
                    s
                }
                1 => abi::enter_initialization_mode::<M>(c),
                2 | 3 => abi::exit_initialization_mode::<M>(c),
                4..=6 => {
                    let n: u8 = u.arbitrary().unwrap_or(1);
                    let n = (n % 4) as usize;
                    let decl: Vec<u32> = v.real.iter().map(|x| x.0).collect();
                    let vr_: Vec<u32> = (0..n).map(|_| vr(u, &decl)).collect();
                    let vals: Vec<f64> = vr_
                        .iter()
                        .map(|r| {
                            let s0 = v.real.iter().find(|x| x.0 == *r).map_or(1.0, |x| x.1);
                            real(u, s0)
                        })
                        .collect();
                    abi::set_real::<M>(c, vr_.as_ptr(), n, vals.as_ptr())
                }
                7 => {
                    let decl: Vec<u32> = v.int.iter().map(|x| x.0).collect();
                    let r = vr(u, &decl);
                    let s0 = v.int.iter().find(|x| x.0 == r).map_or(0, |x| x.1);
                    let val = integer(u, s0);
                    abi::set_integer::<M>(c, &r, 1, &val)
                }
                8 => {
                    let r = vr(u, &v.boolean);
                    let b: i32 = match u.arbitrary::<u8>().unwrap_or(0) % 3 {
                        0 => fmi2False,
                        1 => fmi2True,
                        _ => u.arbitrary().unwrap_or(7),
                    };
                    abi::set_boolean::<M>(c, &r, 1, &b)
                }
                9 => {
                    let r = vr(u, &v.string);
                    let s = cstring(u);
                    let p: fmi2String = if u.arbitrary::<u8>().unwrap_or(1) == 0 {
                        null()
                    } else {
                        s.as_ptr()
                    };
                    abi::set_string::<M>(c, &r, 1, &p)
                }
                10 | 11 => {
                    // Get everything of one type plus one arbitrary reference.
                    let kind: u8 = u.arbitrary().unwrap_or(0);
                    match kind % 4 {
                        0 => {
                            let mut r: Vec<u32> = v.real.iter().map(|x| x.0).collect();
                            r.push(vr(u, &[]));
                            let mut out = vec![0.0; r.len()];
                            let all =
                                abi::get_real::<M>(c, r.as_ptr(), r.len() - 1, out.as_mut_ptr());
                            status_ok(all);
                            abi::get_real::<M>(c, r.as_ptr(), r.len(), out.as_mut_ptr())
                        }
                        1 => {
                            let mut r: Vec<u32> = v.int.iter().map(|x| x.0).collect();
                            r.push(vr(u, &[]));
                            let mut out = vec![0; r.len()];
                            abi::get_integer::<M>(c, r.as_ptr(), r.len(), out.as_mut_ptr())
                        }
                        2 => {
                            let mut r: Vec<u32> = v.boolean.clone();
                            r.push(vr(u, &[]));
                            let mut out = vec![0; r.len()];
                            abi::get_boolean::<M>(c, r.as_ptr(), r.len(), out.as_mut_ptr())
                        }
                        _ => {
                            let mut r: Vec<u32> = v.string.clone();
                            r.push(vr(u, &[]));
                            let mut out: Vec<*const c_char> = vec![null(); r.len()];
                            abi::get_string::<M>(c, r.as_ptr(), r.len(), out.as_mut_ptr())
                        }
                    }
                }
                12..=15 => {
                    let tc = if u.arbitrary::<u8>().unwrap_or(1) % 8 == 0 {
                        real(u, self.t.max(1.0))
                    } else {
                        self.t
                    };
                    let h = match u.arbitrary::<u8>().unwrap_or(0) % 8 {
                        0 => real(u, 0.01),
                        1 => 1.0,
                        2 => 1e-9,
                        3 => 0.3,
                        _ => self.h.h,
                    };
                    // Bounded (see the header): a finite h beyond 10 s is replaced by 10 s.
                    let h = if h.is_finite() && h > 10.0 { 10.0 } else { h };
                    let s = abi::do_step::<M>(c, tc, h, fmi2True);
                    if s == fmi2OK || s == fmi2Warning {
                        self.t = tc + h;
                    }
                    s
                }
                16 => {
                    let i = u.choose_index(3).unwrap_or(0);
                    abi::get_fmu_state::<M>(c, &mut self.states[i])
                }
                17 => {
                    let i = u.choose_index(3).unwrap_or(0);
                    let s = abi::set_fmu_state::<M>(c, self.states[i]);
                    if s == fmi2OK {
                        // The time is restored with the state: read it back via a status query.
                        let mut t = 0.0;
                        if abi::get_real_status::<M>(c, fmi2LastSuccessfulTime, &mut t) == fmi2OK {
                            self.t = t;
                        }
                    }
                    s
                }
                18 => {
                    let i = u.choose_index(3).unwrap_or(0);
                    abi::free_fmu_state::<M>(c, &mut self.states[i])
                }
                19 => {
                    // Serialise, deserialise, serialise again: the bytes must agree.
                    let i = u.choose_index(3).unwrap_or(0);
                    let s = self.states[i];
                    let mut n = 0usize;
                    let st = abi::serialized_fmu_state_size::<M>(c, s, &mut n);
                    if st != fmi2OK {
                        st
                    } else {
                        let mut b = vec![0 as fmi2Byte; n];
                        let st = abi::serialize_fmu_state::<M>(c, s, b.as_mut_ptr(), n);
                        if st == fmi2OK {
                            let bytes: Vec<u8> = b.iter().map(|&x| x as u8).collect();
                            let mut back: fmi2FMUstate = null_mut();
                            let st2 = abi::de_serialize_fmu_state::<M>(c, b.as_ptr(), n, &mut back);
                            if st2 == fmi2OK {
                                let mut n2 = 0usize;
                                let s3 = abi::serialized_fmu_state_size::<M>(c, back, &mut n2);
                                assert_eq!(s3, fmi2OK, "size of a deserialised state");
                                let mut b2 = vec![0 as fmi2Byte; n2];
                                let s4 =
                                    abi::serialize_fmu_state::<M>(c, back, b2.as_mut_ptr(), n2);
                                assert_eq!(s4, fmi2OK, "serialise a deserialised state");
                                assert!(b2 == b, "serialise(deserialise(x)) != x");
                                let _ = abi::free_fmu_state::<M>(c, &mut back);
                            }
                            self.last_bytes = bytes;
                        }
                        st
                    }
                }
                20 => {
                    // Deserialise fuzz bytes, or the last valid bytes with some overwritten.
                    let i = u.choose_index(3).unwrap_or(0);
                    let mut bytes = if self.last_bytes.is_empty()
                        || u.arbitrary::<u8>().unwrap_or(0) % 4 == 0
                    {
                        let n: u16 = u.arbitrary().unwrap_or(0);
                        (0..n % 512)
                            .map(|_| u.arbitrary::<u8>().unwrap_or(0))
                            .collect()
                    } else {
                        self.last_bytes.clone()
                    };
                    let edits: u8 = u.arbitrary().unwrap_or(0);
                    for _ in 0..edits % 6 {
                        if bytes.is_empty() {
                            break;
                        }
                        let at = u.choose_index(bytes.len()).unwrap_or(0);
                        match u.arbitrary::<u8>().unwrap_or(0) % 3 {
                            0 => bytes[at] = u.arbitrary().unwrap_or(0xff),
                            1 => {
                                bytes.truncate(at);
                            }
                            _ => {
                                // An f64 of the model struct: overwrite 8 bytes with NaN/inf.
                                let x = real(u, 1.0).to_le_bytes();
                                for (k, b) in x.iter().enumerate() {
                                    if let Some(d) = bytes.get_mut(at + k) {
                                        *d = *b;
                                    }
                                }
                            }
                        }
                    }
                    let p = bytes.as_ptr() as *const fmi2Byte;
                    // DeSerialize never writes into a non-null *FMUstate (it may be stale); it
                    // returns a new state, and the one it displaced stays this importer's to free.
                    let old = self.states[i];
                    let s =
                        abi::de_serialize_fmu_state::<M>(c, p, bytes.len(), &mut self.states[i]);
                    if !old.is_null() && self.states[i] != old {
                        let mut o = old;
                        let _ = abi::free_fmu_state::<M>(c, &mut o);
                    }
                    if s == fmi2OK && u.arbitrary::<u8>().unwrap_or(0) % 2 == 0 {
                        let s2 = abi::set_fmu_state::<M>(c, self.states[i]);
                        status_ok(s2);
                        let mut t = 0.0;
                        if abi::get_real_status::<M>(c, fmi2LastSuccessfulTime, &mut t) == fmi2OK {
                            self.t = t;
                        }
                    }
                    s
                }
                21 => {
                    let s = abi::reset::<M>(c);
                    if s == fmi2OK {
                        self.t = 0.0;
                    }
                    s
                }
                22 => match u.arbitrary::<u8>().unwrap_or(0) % 5 {
                    0 => abi::terminate::<M>(c),
                    1 => abi::cancel_step::<M>(c),
                    2 => {
                        let on: bool = u.arbitrary().unwrap_or(true);
                        let cat = cstring(u);
                        let cats = [cat.as_ptr()];
                        let n = u.arbitrary::<u8>().unwrap_or(0) as usize % 2;
                        abi::set_debug_logging::<M>(c, on as i32, n, cats.as_ptr())
                    }
                    3 => {
                        let kind: i32 = u.arbitrary::<i8>().unwrap_or(0) as i32;
                        let mut st = fmi2OK;
                        let a = abi::get_status::<M>(c, kind, &mut st);
                        status_ok(a);
                        let mut b = 0;
                        let a2 = abi::get_boolean_status::<M>(c, kind, &mut b);
                        status_ok(a2);
                        let mut i = 0;
                        let a3 = abi::get_integer_status::<M>(c, kind, &mut i);
                        status_ok(a3);
                        let mut sp: fmi2String = null();
                        abi::get_string_status::<M>(c, kind, &mut sp)
                    }
                    _ => {
                        let mut t = 0.0;
                        abi::get_real_status::<M>(c, fmi2LastSuccessfulTime, &mut t)
                    }
                },
                _ => {
                    // Free and instantiate again.
                    self.free_all();
                    self.instantiate(u);
                    fmi2OK
                }
            }
        };
        status_ok(st);
        self.drain();
    }
}

fn drive<M: Model>(u: &mut Unstructured, res: &str) {
    let ctx = if res.is_empty() {
        Ctx::none()
    } else {
        Ctx::new(res)
    };
    let h = Harness::<M>::new(&ctx);
    let v = vrs_of(&h.desc.md);
    let mut run = Run::<M> {
        h: &h,
        c: null_mut(),
        t: 0.0,
        states: [null_mut(); 3],
        last_bytes: Vec::new(),
    };
    run.instantiate(u);
    let mut ops = 0;
    while !u.is_empty() && ops < 48 {
        if run.c.is_null() {
            run.instantiate(u);
            if run.c.is_null() {
                ops += 1;
                continue;
            }
        }
        run.step(u, &v);
        ops += 1;
    }
    run.free_all();
}
