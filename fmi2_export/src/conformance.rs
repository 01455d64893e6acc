//! In-process FMI 2.0 conformance and misuse tests, generic over a [`Model`]; generated into a
//! model crate by [`crate::conformance_tests!`]. Each function drives the very [`crate::abi`]
//! functions the exported symbols call, with a recording logger, and asserts for every case
//! the returned status AND (for every failing case) that a message naming the problem was
//! logged with the message passed as data (`"%s"` format). Nothing is printed.
//!
//! Every checked case increments a per-thread counter ([`cases_on_this_thread`]); README.md
//! documents the count for this crate's test model.
//!
//! This is test code: it asserts (panics) on failure, which is its job.
// The harness takes `fmi2Component`s as plain pointers: it is test support, and every
// component it is handed is one it created itself.
#![allow(clippy::missing_safety_doc, clippy::not_unsafe_ptr_arg_deref)]

use crate::abi;
use crate::describe::{described, Described};
use crate::log::{capture_orphan_messages, take_orphan_messages};
use crate::model::Model;
use crate::state::{Func, State};
use crate::types::*;
use modeldesc::{Causality, Initial, VarKind, VarType, Variability};
use std::cell::{Cell, RefCell};
use std::ffi::{CStr, CString};
use std::marker::PhantomData;
use std::os::raw::{c_int, c_void};
use std::path::PathBuf;
use std::ptr::{null, null_mut};

/// What the generated tests know about the model crate.
pub struct Ctx {
    /// The resource directory handed to `fmi2Instantiate` (if it exists).
    pub resources: Option<PathBuf>,
}

impl Ctx {
    /// A context whose resources are at `dir` (ignored if it is not a directory).
    pub fn new(dir: &str) -> Ctx {
        let p = PathBuf::from(dir);
        Ctx {
            resources: p.is_dir().then_some(p),
        }
    }
    /// No resources.
    pub fn none() -> Ctx {
        Ctx { resources: None }
    }
}

thread_local! {
    static CASES: Cell<usize> = const { Cell::new(0) };
}

/// Number of cases checked on this thread so far.
pub fn cases_on_this_thread() -> usize {
    CASES.with(|c| c.get())
}

fn count() {
    CASES.with(|c| c.set(c.get() + 1));
}

/// One message the recording logger received.
#[derive(Debug, Clone)]
pub struct Logged {
    pub status: c_int,
    pub category: String,
    pub message: String,
    /// The format string was exactly `"%s"` (message passed as data).
    pub as_data: bool,
}

struct Recorder {
    msgs: RefCell<Vec<Logged>>,
}

/// The recording logger. C declares the logger variadic; stable Rust cannot define a variadic
/// function, so this takes the one argument this layer always passes after `"%s"` and is cast
/// to the variadic pointer type. On the platforms this project targets (x86_64 / aarch64
/// Linux, x86_64 Windows) variadic and fixed integer/pointer arguments are passed alike.
unsafe extern "C" fn record(
    env: fmi2ComponentEnvironment,
    _instance_name: fmi2String,
    status: c_int,
    category: fmi2String,
    fmt: fmi2String,
    arg: fmi2String,
) {
    let s = |p: fmi2String| {
        if p.is_null() {
            String::new()
        } else {
            unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned()
        }
    };
    let fmt = s(fmt);
    let as_data = fmt == "%s";
    let message = if as_data { s(arg) } else { fmt };
    if let Some(r) = unsafe { (env as *const Recorder).as_ref() } {
        if let Ok(mut m) = r.msgs.try_borrow_mut() {
            m.push(Logged {
                status,
                category: s(category),
                message,
                as_data,
            });
        }
    }
}

type FixedLogger = unsafe extern "C" fn(
    fmi2ComponentEnvironment,
    fmi2String,
    c_int,
    fmi2String,
    fmi2String,
    fmi2String,
);

fn recording_callbacks(env: *const Recorder) -> fmi2CallbackFunctions {
    // SAFETY: see `record`; same size, compatible calling convention for these arguments.
    let logger = unsafe {
        std::mem::transmute::<
            FixedLogger,
            unsafe extern "C" fn(
                fmi2ComponentEnvironment,
                fmi2String,
                fmi2Status,
                fmi2String,
                fmi2String,
                ...
            ),
        >(record as FixedLogger)
    };
    fmi2CallbackFunctions {
        logger: Some(logger),
        allocateMemory: None,
        freeMemory: None,
        stepFinished: None,
        componentEnvironment: env as *mut c_void,
    }
}

/// Drives instances of `M` and checks outcomes.
pub struct Harness<M: Model> {
    rec: Box<Recorder>,
    callbacks: Box<fmi2CallbackFunctions>,
    pub name: CString,
    pub guid: CString,
    pub resources: Option<CString>,
    pub desc: &'static Described,
    /// Communication step used (the default experiment's, else 1e-2).
    pub h: f64,
    _m: PhantomData<M>,
}

/// A fresh value for a Set of type `t` that cannot fail on range (used where the point is a
/// different check).
#[derive(Debug, Clone, Copy)]
enum Val {
    R(f64),
    I(i32),
    B(bool),
    S(&'static CStr),
}

impl<M: Model> Harness<M> {
    /// A harness; orphan messages on this thread are captured from now on.
    pub fn new(ctx: &Ctx) -> Self {
        capture_orphan_messages();
        let _ = take_orphan_messages();
        let rec = Box::new(Recorder {
            msgs: RefCell::new(Vec::new()),
        });
        let callbacks = Box::new(recording_callbacks(&*rec as *const Recorder));
        let desc = described::<M>();
        let h = desc
            .md
            .default_experiment
            .as_ref()
            .and_then(|d| d.step_size)
            .filter(|h| h.is_finite() && *h > 0.0)
            .unwrap_or(1e-2);
        let resources = ctx
            .resources
            .as_ref()
            .map(|p| CString::new(crate::uri::path_to_uri(p)).unwrap_or_default());
        Harness {
            rec,
            callbacks,
            name: c"conformance".to_owned(),
            guid: CString::new(desc.guid.clone()).unwrap_or_default(),
            resources,
            desc,
            h,
            _m: PhantomData,
        }
    }

    /// The recording callback struct (alive as long as the harness).
    pub fn callbacks_ptr(&self) -> *const fmi2CallbackFunctions {
        &*self.callbacks
    }

    /// Messages logged since the last call.
    pub fn take(&self) -> Vec<Logged> {
        std::mem::take(&mut *self.rec.msgs.borrow_mut())
    }

    fn dump(msgs: &[Logged]) -> String {
        msgs.iter()
            .map(|m| format!("[{}|{}] {}", m.status, m.category, m.message))
            .collect::<Vec<_>>()
            .join("\n  ")
    }

    /// Check a failing case: status `want` returned and a message of that status containing
    /// every needle was logged (as data).
    pub fn check(&self, case: &str, got: fmi2Status, want: fmi2Status, needles: &[&str]) {
        count();
        let msgs = self.take();
        assert_eq!(
            got,
            want,
            "{case}: status; messages:\n  {}",
            Self::dump(&msgs)
        );
        assert!(
            msgs.iter().all(|m| m.as_data),
            "{case}: a message was passed as format string"
        );
        let hit = msgs
            .iter()
            .any(|m| m.status == want && needles.iter().all(|n| m.message.contains(n)));
        assert!(
            hit,
            "{case}: no {} message containing {needles:?}; got:\n  {}",
            status_name(want),
            Self::dump(&msgs)
        );
    }

    /// Check a succeeding case: `fmi2OK` (or `fmi2Warning` when `warning_ok`) and no message of
    /// status Discard or worse.
    pub fn check_ok(&self, case: &str, got: fmi2Status, warning_ok: bool) {
        count();
        let msgs = self.take();
        let ok = got == fmi2OK || (warning_ok && got == fmi2Warning);
        assert!(
            ok,
            "{case}: expected fmi2OK, got {}; messages:\n  {}",
            status_name(got),
            Self::dump(&msgs)
        );
        assert!(
            msgs.iter().all(|m| m.as_data),
            "{case}: a message was passed as format string"
        );
        assert!(
            msgs.iter().all(|m| m.status < fmi2Discard),
            "{case}: unexpected failure message:\n  {}",
            Self::dump(&msgs)
        );
    }

    /// Check that an orphan message (no instance / no logger) containing the needles exists.
    pub fn check_orphan(&self, case: &str, needles: &[&str]) {
        count();
        let o = take_orphan_messages();
        assert!(
            o.iter().any(|m| needles.iter().all(|n| m.contains(n))),
            "{case}: no orphan message containing {needles:?}; got {o:?}"
        );
    }

    /// `fmi2Instantiate` with full control over the arguments.
    pub fn instantiate_raw(
        &self,
        name: fmi2String,
        ty: fmi2Type,
        guid: fmi2String,
        res: fmi2String,
        callbacks: *const fmi2CallbackFunctions,
        logging_on: bool,
    ) -> fmi2Component {
        let on = if logging_on { fmi2True } else { fmi2False };
        unsafe { abi::instantiate::<M>(name, ty, guid, res, callbacks, fmi2False, on) }
    }

    fn res_ptr(&self) -> fmi2String {
        self.resources.as_ref().map_or(null(), |r| r.as_ptr())
    }

    /// A new instance (asserted non-null), debug logging as given.
    pub fn instance(&self, logging_on: bool) -> fmi2Component {
        let c = self.instantiate_raw(
            self.name.as_ptr(),
            fmi2CoSimulation,
            self.guid.as_ptr(),
            self.res_ptr(),
            &*self.callbacks,
            logging_on,
        );
        assert!(
            !c.is_null(),
            "fmi2Instantiate failed:\n  {}",
            Self::dump(&self.take())
        );
        c
    }

    fn ok(&self, what: &str, s: fmi2Status) {
        assert!(
            s == fmi2OK || s == fmi2Warning,
            "setup call {what} returned {}:\n  {}",
            status_name(s),
            Self::dump(&self.take())
        );
    }

    /// A fresh instance in `state` (StepInProgress, StepFailed, StepCanceled and Fatal are
    /// forced; Error is reached by a DoStep at a wrong time). Logging off, stop time undefined.
    pub fn in_state(&self, state: State) -> fmi2Component {
        self.in_state_with(state, false, None)
    }

    /// As [`Harness::in_state`], with debug logging and an optional stop time.
    pub fn in_state_with(
        &self,
        state: State,
        logging_on: bool,
        stop: Option<f64>,
    ) -> fmi2Component {
        let c = self.instance(logging_on);
        if state == State::Instantiated {
            self.take();
            return c;
        }
        unsafe {
            let (sd, st) = match stop {
                Some(s) => (fmi2True, s),
                None => (fmi2False, 0.0),
            };
            self.ok(
                "fmi2SetupExperiment",
                abi::setup_experiment::<M>(c, fmi2False, 0.0, 0.0, sd, st),
            );
            self.ok(
                "fmi2EnterInitializationMode",
                abi::enter_initialization_mode::<M>(c),
            );
            if state != State::InitializationMode {
                self.ok(
                    "fmi2ExitInitializationMode",
                    abi::exit_initialization_mode::<M>(c),
                );
                match state {
                    State::Terminated => self.ok("fmi2Terminate", abi::terminate::<M>(c)),
                    State::Error => {
                        let s = abi::do_step::<M>(c, 1e9, self.h, fmi2True);
                        assert_eq!(s, fmi2Error, "driving into Error");
                    }
                    State::StepInProgress
                    | State::StepFailed
                    | State::StepCanceled
                    | State::Fatal => abi::force_state::<M>(c, state),
                    _ => {}
                }
            }
            assert_eq!(
                abi::state_of::<M>(c),
                Some(state),
                "driving into {}",
                state.name()
            );
        }
        self.take();
        c
    }

    /// Free an instance whatever its state.
    pub fn free(&self, c: fmi2Component) {
        unsafe {
            if abi::state_of::<M>(c).is_some_and(|s| !Func::FreeInstance.allowed_in(s)) {
                abi::force_state::<M>(c, State::Terminated);
            }
            abi::free_instance::<M>(c);
        }
        self.take();
    }

    /// An FMU state of an instance in StepComplete, and its serialised bytes.
    fn fixture(&self) -> (fmi2Component, fmi2FMUstate, Vec<u8>) {
        let c = self.in_state(State::StepComplete);
        let mut s: fmi2FMUstate = null_mut();
        let mut n = 0usize;
        unsafe {
            self.ok("fmi2GetFMUstate", abi::get_fmu_state::<M>(c, &mut s));
            self.ok(
                "fmi2SerializedFMUstateSize",
                abi::serialized_fmu_state_size::<M>(c, s, &mut n),
            );
            let mut buf = vec![0u8; n];
            self.ok(
                "fmi2SerializeFMUstate",
                abi::serialize_fmu_state::<M>(c, s, buf.as_mut_ptr() as *mut fmi2Byte, n),
            );
            (c, s, buf)
        }
    }

    fn free_fixture(&self, (c, mut s, _): (fmi2Component, fmi2FMUstate, Vec<u8>)) {
        unsafe {
            self.ok("fmi2FreeFMUstate", abi::free_fmu_state::<M>(c, &mut s));
        }
        self.free(c);
    }

    /// Call `f` on `c` with benign arguments. `None` for `fmi2FreeInstance` (void); `freed`
    /// tells whether the instance is gone afterwards.
    unsafe fn call(
        &self,
        c: fmi2Component,
        f: Func,
        fx: &(fmi2Component, fmi2FMUstate, Vec<u8>),
    ) -> Option<fmi2Status> {
        let (fx_c, fx_state, fx_bytes) = (fx.0, fx.1, &fx.2);
        let discard_state = |s: fmi2FMUstate| {
            if !s.is_null() {
                let mut s = s;
                unsafe {
                    let _ = abi::free_fmu_state::<M>(fx_c, &mut s);
                }
            }
        };
        unsafe {
            Some(match f {
                Func::GetTypesPlatform | Func::GetVersion | Func::Instantiate => return None,
                Func::FreeInstance => {
                    abi::free_instance::<M>(c);
                    return None;
                }
                Func::SetDebugLogging => abi::set_debug_logging::<M>(c, fmi2False, 0, null()),
                Func::SetupExperiment => {
                    abi::setup_experiment::<M>(c, fmi2False, 0.0, 0.0, fmi2False, 0.0)
                }
                Func::EnterInitializationMode => abi::enter_initialization_mode::<M>(c),
                Func::ExitInitializationMode => abi::exit_initialization_mode::<M>(c),
                Func::Terminate => abi::terminate::<M>(c),
                Func::Reset => abi::reset::<M>(c),
                Func::GetReal => abi::get_real::<M>(c, null(), 0, null_mut()),
                Func::GetInteger => abi::get_integer::<M>(c, null(), 0, null_mut()),
                Func::GetBoolean => abi::get_boolean::<M>(c, null(), 0, null_mut()),
                Func::GetString => abi::get_string::<M>(c, null(), 0, null_mut()),
                Func::SetReal => abi::set_real::<M>(c, null(), 0, null()),
                Func::SetInteger => abi::set_integer::<M>(c, null(), 0, null()),
                Func::SetBoolean => abi::set_boolean::<M>(c, null(), 0, null()),
                Func::SetString => abi::set_string::<M>(c, null(), 0, null()),
                Func::GetFMUstate => {
                    let mut s: fmi2FMUstate = null_mut();
                    let r = abi::get_fmu_state::<M>(c, &mut s);
                    discard_state(s);
                    r
                }
                Func::SetFMUstate => abi::set_fmu_state::<M>(c, fx_state),
                Func::FreeFMUstate => {
                    let mut s: fmi2FMUstate = null_mut();
                    self.ok(
                        "fixture fmi2GetFMUstate",
                        abi::get_fmu_state::<M>(fx_c, &mut s),
                    );
                    let r = abi::free_fmu_state::<M>(c, &mut s);
                    discard_state(s);
                    r
                }
                Func::SerializedFMUstateSize => {
                    let mut n = 0usize;
                    abi::serialized_fmu_state_size::<M>(c, fx_state, &mut n)
                }
                Func::SerializeFMUstate => {
                    let mut buf = vec![0u8; fx_bytes.len()];
                    abi::serialize_fmu_state::<M>(
                        c,
                        fx_state,
                        buf.as_mut_ptr() as *mut fmi2Byte,
                        buf.len(),
                    )
                }
                Func::DeSerializeFMUstate => {
                    let mut s: fmi2FMUstate = null_mut();
                    let r = abi::de_serialize_fmu_state::<M>(
                        c,
                        fx_bytes.as_ptr() as *const fmi2Byte,
                        fx_bytes.len(),
                        &mut s,
                    );
                    discard_state(s);
                    r
                }
                Func::GetDirectionalDerivative => abi::get_directional_derivative::<M>(
                    c,
                    null(),
                    0,
                    null(),
                    0,
                    null(),
                    null_mut(),
                ),
                Func::SetRealInputDerivatives => {
                    abi::set_real_input_derivatives::<M>(c, null(), 0, null(), null())
                }
                Func::GetRealOutputDerivatives => {
                    abi::get_real_output_derivatives::<M>(c, null(), 0, null(), null_mut())
                }
                Func::DoStep => abi::do_step::<M>(c, 0.0, self.h, fmi2True),
                Func::CancelStep => abi::cancel_step::<M>(c),
                Func::GetStatus => {
                    let mut v = fmi2OK;
                    abi::get_status::<M>(c, fmi2DoStepStatus, &mut v)
                }
                Func::GetRealStatus => {
                    let mut v = 0.0;
                    abi::get_real_status::<M>(c, fmi2LastSuccessfulTime, &mut v)
                }
                Func::GetIntegerStatus => {
                    let mut v = 0;
                    abi::get_integer_status::<M>(c, fmi2DoStepStatus, &mut v)
                }
                Func::GetBooleanStatus => {
                    let mut v = 0;
                    abi::get_boolean_status::<M>(c, fmi2Terminated, &mut v)
                }
                Func::GetStringStatus => {
                    let mut v: fmi2String = null();
                    abi::get_string_status::<M>(c, fmi2PendingStatus, &mut v)
                }
            })
        }
    }

    /// Set one variable of type `t`.
    unsafe fn set1(&self, c: fmi2Component, t: VarType, vr: u32, v: Val) -> fmi2Status {
        let vrs = [vr];
        unsafe {
            match (t, v) {
                (VarType::Real, Val::R(x)) => abi::set_real::<M>(c, vrs.as_ptr(), 1, &x),
                (VarType::Integer, Val::I(x)) => abi::set_integer::<M>(c, vrs.as_ptr(), 1, &x),
                (VarType::Boolean, Val::B(x)) => {
                    let b = if x { fmi2True } else { fmi2False };
                    abi::set_boolean::<M>(c, vrs.as_ptr(), 1, &b)
                }
                (VarType::String, Val::S(x)) => {
                    let p = x.as_ptr();
                    abi::set_string::<M>(c, vrs.as_ptr(), 1, &p)
                }
                (VarType::Real, _) => abi::set_real::<M>(c, vrs.as_ptr(), 1, &0.0),
                (VarType::Integer, _) => abi::set_integer::<M>(c, vrs.as_ptr(), 1, &0),
                (VarType::Boolean, _) => abi::set_boolean::<M>(c, vrs.as_ptr(), 1, &fmi2False),
                (VarType::String, _) => {
                    let p = c"x".as_ptr();
                    abi::set_string::<M>(c, vrs.as_ptr(), 1, &p)
                }
            }
        }
    }

    /// Get one variable of type `t` as text (Reals as exact bit patterns).
    unsafe fn get1(&self, c: fmi2Component, t: VarType, vr: u32) -> (fmi2Status, String) {
        let vrs = [vr];
        unsafe {
            match t {
                VarType::Real => {
                    let mut x = 0.0;
                    let s = abi::get_real::<M>(c, vrs.as_ptr(), 1, &mut x);
                    (s, format!("{x:e}#{:016x}", x.to_bits()))
                }
                VarType::Integer => {
                    let mut x = 0;
                    let s = abi::get_integer::<M>(c, vrs.as_ptr(), 1, &mut x);
                    (s, x.to_string())
                }
                VarType::Boolean => {
                    let mut x = 0;
                    let s = abi::get_boolean::<M>(c, vrs.as_ptr(), 1, &mut x);
                    (s, x.to_string())
                }
                VarType::String => {
                    let mut x: fmi2String = null();
                    let s = abi::get_string::<M>(c, vrs.as_ptr(), 1, &mut x);
                    let t = if x.is_null() {
                        "<null>".into()
                    } else {
                        CStr::from_ptr(x).to_string_lossy().into_owned()
                    };
                    (s, t)
                }
            }
        }
    }

    /// Every variable's value, in declaration order.
    fn all_values(&self, c: fmi2Component) -> Vec<(String, String)> {
        self.desc
            .md
            .variables
            .iter()
            .map(|v| {
                let (s, x) = unsafe { self.get1(c, v.kind.var_type(), v.value_reference) };
                self.ok(&format!("get {}", v.name), s);
                (v.name.clone(), x)
            })
            .collect()
    }

    /// `n` steps of `h` from time `t0 + k*h` (computed as a master with integer time would).
    fn steps(&self, c: fmi2Component, k0: u32, n: u32) -> Vec<Vec<(String, String)>> {
        (k0..k0 + n)
            .map(|k| {
                let s = unsafe { abi::do_step::<M>(c, f64::from(k) * self.h, self.h, fmi2True) };
                self.ok(&format!("fmi2DoStep #{k}"), s);
                self.all_values(c)
            })
            .collect()
    }
}

/// The C name of a status, for failure messages.
fn status_name(s: fmi2Status) -> &'static str {
    status_enumerator(s).unwrap_or("not an fmi2Status")
}

fn settable(causality: Causality, variability: Variability) -> bool {
    matches!(causality, Causality::Input | Causality::Parameter)
        && variability != Variability::Constant
}

fn type_label(t: VarType) -> &'static str {
    crate::describe::type_name(t)
}

// ==== the conformance cases =====================================================================

/// Every instance-taking function with a null `fmi2Component`: fmi2Error and a message naming
/// the function (to the orphan channel: there is no logger to reach). `fmi2FreeInstance(NULL)`
/// is a no-op (FMI 2.0).
pub fn null_instance_every_function<M: Model>(ctx: &Ctx) {
    let h = Harness::<M>::new(ctx);
    let fx = h.fixture();
    for f in Func::ALL.iter().copied().filter(|f| f.takes_instance()) {
        let r = unsafe { h.call(null_mut(), f, &fx) };
        match r {
            None => {
                count(); // fmi2FreeInstance(NULL): returned without crashing
                let _ = take_orphan_messages();
            }
            Some(s) => {
                assert_eq!(s, fmi2Error, "{}(NULL)", f.name());
                h.check_orphan(&format!("{}(NULL)", f.name()), &[f.name(), "null"]);
            }
        }
    }
    h.take();
    h.free_fixture(fx);
}

/// Null `vr[]` / `value[]` with `nvr > 0`, and every other null pointer argument.
pub fn null_arrays_with_nvr<M: Model>(ctx: &Ctx) {
    let h = Harness::<M>::new(ctx);
    let vr = [0u32];
    let mut r = [0.0f64];
    let mut i = [0i32];
    let mut b = [0i32];
    let mut s: [fmi2String; 1] = [null()];
    let (rp, ip, bp, sp) = (
        r.as_mut_ptr(),
        i.as_mut_ptr(),
        b.as_mut_ptr(),
        s.as_mut_ptr(),
    );
    let sv = [c"x".as_ptr()];
    type Call<'a> = (
        &'a str,
        Box<dyn Fn(fmi2Component) -> fmi2Status + 'a>,
        &'a str,
    );
    unsafe {
        let vrp = vr.as_ptr();
        let cases: Vec<Call> = vec![
            (
                "fmi2GetReal vr null",
                Box::new(|c| abi::get_real::<M>(c, null(), 1, rp)),
                "vr[]",
            ),
            (
                "fmi2GetReal value null",
                Box::new(|c| abi::get_real::<M>(c, vrp, 1, null_mut())),
                "value[]",
            ),
            (
                "fmi2GetInteger vr null",
                Box::new(|c| abi::get_integer::<M>(c, null(), 1, ip)),
                "vr[]",
            ),
            (
                "fmi2GetInteger value null",
                Box::new(|c| abi::get_integer::<M>(c, vrp, 1, null_mut())),
                "value[]",
            ),
            (
                "fmi2GetBoolean vr null",
                Box::new(|c| abi::get_boolean::<M>(c, null(), 1, bp)),
                "vr[]",
            ),
            (
                "fmi2GetBoolean value null",
                Box::new(|c| abi::get_boolean::<M>(c, vrp, 1, null_mut())),
                "value[]",
            ),
            (
                "fmi2GetString vr null",
                Box::new(|c| abi::get_string::<M>(c, null(), 1, sp)),
                "vr[]",
            ),
            (
                "fmi2GetString value null",
                Box::new(|c| abi::get_string::<M>(c, vrp, 1, null_mut())),
                "value[]",
            ),
            (
                "fmi2SetReal vr null",
                Box::new(|c| abi::set_real::<M>(c, null(), 1, r.as_ptr())),
                "vr[]",
            ),
            (
                "fmi2SetReal value null",
                Box::new(|c| abi::set_real::<M>(c, vrp, 1, null())),
                "value[]",
            ),
            (
                "fmi2SetInteger vr null",
                Box::new(|c| abi::set_integer::<M>(c, null(), 1, i.as_ptr())),
                "vr[]",
            ),
            (
                "fmi2SetInteger value null",
                Box::new(|c| abi::set_integer::<M>(c, vrp, 1, null())),
                "value[]",
            ),
            (
                "fmi2SetBoolean vr null",
                Box::new(|c| abi::set_boolean::<M>(c, null(), 1, b.as_ptr())),
                "vr[]",
            ),
            (
                "fmi2SetBoolean value null",
                Box::new(|c| abi::set_boolean::<M>(c, vrp, 1, null())),
                "value[]",
            ),
            (
                "fmi2SetString vr null",
                Box::new(|c| abi::set_string::<M>(c, null(), 1, sv.as_ptr())),
                "vr[]",
            ),
            (
                "fmi2SetString value null",
                Box::new(|c| abi::set_string::<M>(c, vrp, 1, null())),
                "value[]",
            ),
            (
                "fmi2SetDebugLogging categories null",
                Box::new(|c| abi::set_debug_logging::<M>(c, fmi2True, 1, null())),
                "categories[]",
            ),
        ];
        for (case, f, needle) in &cases {
            let c = h.in_state(State::InitializationMode);
            h.check(case, f(c), fmi2Error, &[needle, "null"]);
            h.free(c);
        }

        // FMU-state and status functions, in StepComplete.
        let fx = h.fixture();
        let (fs, bytes) = (fx.1, fx.2.clone());
        let mut buf = vec![0u8; bytes.len()];
        let bufp = buf.as_mut_ptr() as *mut fmi2Byte;
        let mut out: fmi2FMUstate = null_mut();
        let outp: *mut fmi2FMUstate = &mut out;
        let mut n = 0usize;
        let np: *mut usize = &mut n;
        let cases: Vec<Call> = vec![
            (
                "fmi2GetFMUstate out null",
                Box::new(|c| abi::get_fmu_state::<M>(c, null_mut())),
                "FMUstate",
            ),
            (
                "fmi2SetFMUstate null",
                Box::new(|c| abi::set_fmu_state::<M>(c, null_mut())),
                "FMUstate",
            ),
            (
                "fmi2FreeFMUstate null",
                Box::new(|c| abi::free_fmu_state::<M>(c, null_mut())),
                "FMUstate",
            ),
            (
                "fmi2SerializedFMUstateSize state null",
                Box::new(|c| abi::serialized_fmu_state_size::<M>(c, null_mut(), np)),
                "FMUstate",
            ),
            (
                "fmi2SerializedFMUstateSize size null",
                Box::new(|c| abi::serialized_fmu_state_size::<M>(c, fs, null_mut())),
                "size",
            ),
            (
                "fmi2SerializeFMUstate state null",
                Box::new(|c| abi::serialize_fmu_state::<M>(c, null_mut(), bufp, bytes.len())),
                "FMUstate",
            ),
            (
                "fmi2SerializeFMUstate buffer null",
                Box::new(|c| abi::serialize_fmu_state::<M>(c, fs, null_mut(), bytes.len())),
                "serializedState[]",
            ),
            (
                "fmi2DeSerializeFMUstate bytes null",
                Box::new(|c| abi::de_serialize_fmu_state::<M>(c, null(), bytes.len(), outp)),
                "serializedState[]",
            ),
            (
                "fmi2DeSerializeFMUstate out null",
                Box::new(|c| {
                    abi::de_serialize_fmu_state::<M>(
                        c,
                        bytes.as_ptr() as *const fmi2Byte,
                        bytes.len(),
                        null_mut(),
                    )
                }),
                "FMUstate",
            ),
            (
                "fmi2GetStatus value null",
                Box::new(|c| abi::get_status::<M>(c, fmi2DoStepStatus, null_mut())),
                "value",
            ),
            (
                "fmi2GetRealStatus value null",
                Box::new(|c| abi::get_real_status::<M>(c, fmi2LastSuccessfulTime, null_mut())),
                "value",
            ),
            (
                "fmi2GetIntegerStatus value null",
                Box::new(|c| abi::get_integer_status::<M>(c, fmi2DoStepStatus, null_mut())),
                "value",
            ),
            (
                "fmi2GetBooleanStatus value null",
                Box::new(|c| abi::get_boolean_status::<M>(c, fmi2Terminated, null_mut())),
                "value",
            ),
            (
                "fmi2GetStringStatus value null",
                Box::new(|c| abi::get_string_status::<M>(c, fmi2PendingStatus, null_mut())),
                "value",
            ),
        ];
        for (case, f, needle) in &cases {
            let c = h.in_state(State::StepComplete);
            h.check(case, f(c), fmi2Error, &[needle, "null"]);
            h.free(c);
        }
        assert!(
            out.is_null(),
            "no FMU state may be created by a failed call"
        );
        h.free_fixture(fx);
    }
}

/// `nvr == 0` with null arrays is fmi2OK for every getter and setter (pointers untouched).
pub fn nvr_zero_with_null_arrays_is_ok<M: Model>(ctx: &Ctx) {
    let h = Harness::<M>::new(ctx);
    for state in [State::InitializationMode, State::StepComplete] {
        let c = h.in_state(state);
        unsafe {
            h.check_ok(
                "fmi2GetReal nvr=0",
                abi::get_real::<M>(c, null(), 0, null_mut()),
                false,
            );
            h.check_ok(
                "fmi2GetInteger nvr=0",
                abi::get_integer::<M>(c, null(), 0, null_mut()),
                false,
            );
            h.check_ok(
                "fmi2GetBoolean nvr=0",
                abi::get_boolean::<M>(c, null(), 0, null_mut()),
                false,
            );
            h.check_ok(
                "fmi2GetString nvr=0",
                abi::get_string::<M>(c, null(), 0, null_mut()),
                false,
            );
            h.check_ok(
                "fmi2SetReal nvr=0",
                abi::set_real::<M>(c, null(), 0, null()),
                false,
            );
            h.check_ok(
                "fmi2SetInteger nvr=0",
                abi::set_integer::<M>(c, null(), 0, null()),
                false,
            );
            h.check_ok(
                "fmi2SetBoolean nvr=0",
                abi::set_boolean::<M>(c, null(), 0, null()),
                false,
            );
            h.check_ok(
                "fmi2SetString nvr=0",
                abi::set_string::<M>(c, null(), 0, null()),
                false,
            );
            h.check_ok(
                "fmi2SetDebugLogging n=0",
                abi::set_debug_logging::<M>(c, fmi2False, 0, null()),
                false,
            );
        }
        h.free(c);
    }
}

/// A value reference one past the last declared one, and `u32::MAX`, for every type, in a
/// getter and a setter: fmi2Error naming the value reference and the type.
pub fn unknown_value_references<M: Model>(ctx: &Ctx) {
    let h = Harness::<M>::new(ctx);
    for t in [
        VarType::Real,
        VarType::Integer,
        VarType::Boolean,
        VarType::String,
    ] {
        for vr in [h.desc.slots(t) as u32, u32::MAX] {
            let vr_text = vr.to_string();
            let needles = ["unknown value reference", vr_text.as_str(), type_label(t)];
            let c = h.in_state(State::InitializationMode);
            let (s, _) = unsafe { h.get1(c, t, vr) };
            h.check(
                &format!("get {} vr {vr}", type_label(t)),
                s,
                fmi2Error,
                &needles,
            );
            h.free(c);
            let c = h.in_state(State::InitializationMode);
            let s = unsafe { h.set1(c, t, vr, Val::R(0.0)) };
            h.check(
                &format!("set {} vr {vr}", type_label(t)),
                s,
                fmi2Error,
                &needles,
            );
            h.free(c);
        }
    }
}

/// Every instance-taking function in every state an instance can be in: where the table
/// refuses, fmi2Error and a message naming function and state; where it allows, no refusal.
/// Also the two instance-less functions.
pub fn state_table<M: Model>(ctx: &Ctx) {
    let h = Harness::<M>::new(ctx);
    let fx = h.fixture();
    for state in State::ALL
        .iter()
        .copied()
        .filter(|s| *s != State::StartAndEnd)
    {
        for f in Func::ALL.iter().copied().filter(|f| f.takes_instance()) {
            let c = h.in_state(state);
            let r = unsafe { h.call(c, f, &fx) };
            let case = format!("{} in {}", f.name(), state.name());
            let refusal = format!("not allowed in state {}", state.name());
            let allowed = f.allowed_in(state);
            match (r, allowed) {
                (Some(s), false) => h.check(&case, s, fmi2Error, &[f.name(), &refusal]),
                (None, false) => {
                    // fmi2FreeInstance refused: void, so only the message tells.
                    h.check(&case, fmi2Error, fmi2Error, &[f.name(), &refusal]);
                }
                (_, true) => {
                    count();
                    let msgs = h.take();
                    assert!(
                        !msgs
                            .iter()
                            .any(|m| m.message.contains("not allowed in state")),
                        "{case}: refused although the table allows it: {msgs:?}"
                    );
                }
            }
            let freed = f == Func::FreeInstance && allowed;
            if !freed {
                h.free(c);
            }
        }
    }
    unsafe {
        count();
        assert_eq!(
            CStr::from_ptr(abi::get_types_platform()).to_str().ok(),
            Some("default")
        );
        count();
        assert_eq!(
            CStr::from_ptr(abi::get_version()).to_str().ok(),
            Some("2.0")
        );
    }
    h.free_fixture(fx);
}

/// `fmi2Instantiate` misuse: wrong GUID, wrong fmuType, null name/GUID/callbacks/logger, a
/// non-file resource URI; and the three accepted `file:` URI forms.
pub fn instantiate_misuse<M: Model>(ctx: &Ctx) {
    let h = Harness::<M>::new(ctx);
    let cb: *const fmi2CallbackFunctions = &*h.callbacks;
    let (name, guid, res) = (h.name.as_ptr(), h.guid.as_ptr(), h.res_ptr());
    let null_c = |case: &str, c: fmi2Component| {
        assert!(c.is_null(), "{case}: an instance was returned");
    };
    let c = h.instantiate_raw(
        name,
        fmi2CoSimulation,
        c"{00000000-0000-0000-0000-000000000000}".as_ptr(),
        res,
        cb,
        false,
    );
    null_c("wrong GUID", c);
    h.check(
        "wrong GUID",
        fmi2Error,
        fmi2Error,
        &["fmuGUID", "does not match"],
    );
    for ty in [fmi2ModelExchange, 7] {
        let c = h.instantiate_raw(name, ty, guid, res, cb, false);
        null_c("wrong fmuType", c);
        h.check(
            &format!("fmuType {ty}"),
            fmi2Error,
            fmi2Error,
            &["fmuType", "Co-Simulation"],
        );
    }
    let c = h.instantiate_raw(null(), fmi2CoSimulation, guid, res, cb, false);
    null_c("null instanceName", c);
    h.check(
        "null instanceName",
        fmi2Error,
        fmi2Error,
        &["instanceName", "null"],
    );
    let c = h.instantiate_raw(name, fmi2CoSimulation, null(), res, cb, false);
    null_c("null GUID", c);
    h.check("null GUID", fmi2Error, fmi2Error, &["fmuGUID", "null"]);
    let c = h.instantiate_raw(name, fmi2CoSimulation, guid, res, null(), false);
    null_c("null callbacks", c);
    h.check_orphan("null callbacks", &["fmi2Instantiate", "null"]);
    let mut no_logger = *h.callbacks;
    no_logger.logger = None;
    let c = h.instantiate_raw(name, fmi2CoSimulation, guid, res, &no_logger, false);
    null_c("null logger", c);
    h.check_orphan("null logger", &["fmi2Instantiate", "logger"]);

    // A non-file URI: a warning (the model gets no resource directory) or, if the model needs
    // its resources, an error; either way a message names fmuResourceLocation.
    count();
    let c = h.instantiate_raw(
        name,
        fmi2CoSimulation,
        guid,
        c"http://example.invalid/res".as_ptr(),
        cb,
        true,
    );
    let msgs = h.take();
    assert!(
        msgs.iter()
            .any(|m| m.message.contains("fmuResourceLocation") && m.status >= fmi2Warning),
        "http resource URI: no message: {msgs:?}"
    );
    if !c.is_null() {
        h.free(c);
    }

    // The accepted URI forms all give the model the same directory.
    if let Some(dir) = &ctx.resources {
        let plain = dir.to_string_lossy().into_owned();
        for uri in [
            format!("file:{plain}"),
            format!("file://{plain}"),
            format!("file://localhost{plain}"),
            crate::uri::path_to_uri(dir),
        ] {
            count();
            let u = CString::new(uri.clone()).unwrap_or_default();
            let c = h.instantiate_raw(name, fmi2CoSimulation, guid, u.as_ptr(), cb, false);
            assert!(!c.is_null(), "{uri}: {:?}", h.take());
            assert_eq!(
                unsafe { abi::resource_dir_of::<M>(c) }.as_deref(),
                Some(dir.as_path()),
                "{uri}"
            );
            h.free(c);
        }
    }
}

/// NaN, +inf and -inf into every settable Real (parameters in InitializationMode, inputs in
/// StepComplete): fmi2Error naming the variable.
pub fn non_finite_real_inputs<M: Model>(ctx: &Ctx) {
    let h = Harness::<M>::new(ctx);
    for v in h
        .desc
        .md
        .variables
        .iter()
        .filter(|v| v.kind.var_type() == VarType::Real)
    {
        if !settable(v.causality, v.variability) {
            continue;
        }
        let state = if v.causality == Causality::Input {
            State::StepComplete
        } else {
            State::InitializationMode
        };
        for x in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
            let c = h.in_state(state);
            let s = unsafe { h.set1(c, VarType::Real, v.value_reference, Val::R(x)) };
            h.check(
                &format!("set {} = {x}", v.name),
                s,
                fmi2Error,
                &[&v.name, "not finite"],
            );
            h.free(c);
        }
    }
}

/// Outputs, locals, calculated parameters and constants cannot be set; fixed parameters not
/// after initialization; parameters not outside [min, max] (inputs: a warning).
pub fn setting_what_cannot_be_set<M: Model>(ctx: &Ctx) {
    let h = Harness::<M>::new(ctx);
    for v in &h.desc.md.variables {
        let t = v.kind.var_type();
        if !settable(v.causality, v.variability) {
            let c = h.in_state(State::InitializationMode);
            let s = unsafe { h.set1(c, t, v.value_reference, Val::S(c"x")) };
            h.check(
                &format!("set {} ({:?} {:?})", v.name, v.causality, v.variability),
                s,
                fmi2Error,
                &[&v.name, "set"],
            );
            h.free(c);
            continue;
        }
        if v.causality == Causality::Parameter && v.variability != Variability::Tunable {
            let c = h.in_state(State::StepComplete);
            let s = unsafe { h.set1(c, t, v.value_reference, start_val(&v.kind)) };
            h.check(
                &format!("set fixed {} after init", v.name),
                s,
                fmi2Error,
                &[&v.name, "after initialization"],
            );
            h.free(c);
        }
        if v.causality == Causality::Parameter && v.variability == Variability::Tunable {
            let c = h.in_state(State::StepComplete);
            let s = unsafe { h.set1(c, t, v.value_reference, start_val(&v.kind)) };
            h.check_ok(&format!("set tunable {} after init", v.name), s, true);
            h.free(c);
        }
        // Out of the declared range.
        let (min, max) = match &v.kind {
            VarKind::Real { min, max, .. } => (*min, *max),
            VarKind::Integer { min, max, .. } => (min.map(f64::from), max.map(f64::from)),
            _ => (None, None),
        };
        for bad in [
            min.map(|m| m - 1.0 - m.abs() * 0.5),
            max.map(|m| m + 1.0 + m.abs() * 0.5),
        ]
        .into_iter()
        .flatten()
        {
            let val = match t {
                VarType::Real => Val::R(bad),
                VarType::Integer if bad >= f64::from(i32::MIN) && bad <= f64::from(i32::MAX) => {
                    Val::I(bad as i32)
                }
                _ => continue,
            };
            let state = if v.causality == Causality::Input {
                State::StepComplete
            } else {
                State::InitializationMode
            };
            let c = h.in_state_with(state, true, None);
            let s = unsafe { h.set1(c, t, v.value_reference, val) };
            if v.causality == Causality::Parameter {
                h.check(
                    &format!("set {} = {bad} out of range", v.name),
                    s,
                    fmi2Error,
                    &[&v.name, "outside"],
                );
            } else {
                h.check(
                    &format!("set input {} = {bad} out of range", v.name),
                    s,
                    fmi2Warning,
                    &[&v.name, "outside"],
                );
            }
            h.free(c);
        }
    }
}

fn start_val(k: &VarKind) -> Val {
    match k {
        VarKind::Real { start, .. } => Val::R(start.unwrap_or(0.0)),
        VarKind::Integer { start, .. } => Val::I(start.unwrap_or(0)),
        VarKind::Boolean { start } => Val::B(start.unwrap_or(false)),
        VarKind::String { .. } => Val::S(c""),
    }
}

/// `fmi2DoStep` with a wrong communication point, h <= 0, h = NaN/inf, and beyond the stop
/// time: fmi2Error with a message; steps at `k*h` (as a master with integer time computes
/// them) and a step ending exactly at the stop time are accepted.
pub fn do_step_arguments<M: Model>(ctx: &Ctx) {
    let h = Harness::<M>::new(ctx);
    let dt = h.h;
    let bad: [(&str, f64, f64, &str); 8] = [
        (
            "wrong time",
            1.0 + 1000.0 * dt,
            dt,
            "currentCommunicationPoint",
        ),
        ("time NaN", f64::NAN, dt, "currentCommunicationPoint"),
        ("time behind", -dt, dt, "currentCommunicationPoint"),
        ("h = 0", 0.0, 0.0, "communicationStepSize"),
        ("h < 0", 0.0, -dt, "communicationStepSize"),
        ("h NaN", 0.0, f64::NAN, "communicationStepSize"),
        ("h inf", 0.0, f64::INFINITY, "communicationStepSize"),
        ("h -0", 0.0, -0.0, "communicationStepSize"),
    ];
    for (case, t, step, needle) in bad {
        let c = h.in_state(State::StepComplete);
        let s = unsafe { abi::do_step::<M>(c, t, step, fmi2True) };
        h.check(case, s, fmi2Error, &["fmi2DoStep", needle]);
        h.free(c);
    }
    // Stop time 2h: two steps fine (the second ends exactly at stop), the third is refused.
    let c = h.in_state_with(State::StepComplete, false, Some(2.0 * dt));
    unsafe {
        h.check_ok("step 1 of 2", abi::do_step::<M>(c, 0.0, dt, fmi2True), true);
        h.check_ok(
            "step 2 of 2 (ends at stop)",
            abi::do_step::<M>(c, dt, dt, fmi2True),
            true,
        );
        h.check(
            "beyond stop time",
            abi::do_step::<M>(c, 2.0 * dt, dt, fmi2True),
            fmi2Error,
            &["fmi2DoStep", "stopTime"],
        );
    }
    h.free(c);
    // Repeating a communication point after a step is refused.
    let c = h.in_state(State::StepComplete);
    unsafe {
        h.check_ok("first step", abi::do_step::<M>(c, 0.0, dt, fmi2True), true);
        h.check(
            "repeated time",
            abi::do_step::<M>(c, 0.0, dt, fmi2True),
            fmi2Error,
            &["currentCommunicationPoint"],
        );
    }
    h.free(c);
    // 100 steps at k*h and at an accumulated t += h: both within tolerance.
    let c = h.in_state(State::StepComplete);
    let mut t_acc = 0.0;
    for k in 0..100u32 {
        let tk = if k % 2 == 0 { f64::from(k) * dt } else { t_acc };
        let s = unsafe { abi::do_step::<M>(c, tk, dt, fmi2True) };
        h.ok(&format!("step {k}"), s);
        t_acc += dt;
    }
    count();
    let mut t_end = 0.0;
    unsafe {
        h.check_ok(
            "last successful time",
            abi::get_real_status::<M>(c, fmi2LastSuccessfulTime, &mut t_end),
            false,
        );
    }
    assert_eq!(t_end, 100.0 * dt, "time is t0 + n*h");
    h.free(c);
}

/// After `fmi2Terminate`: stepping, setting and terminating again are refused; getters and
/// `fmi2Reset` work.
pub fn calls_after_terminate<M: Model>(ctx: &Ctx) {
    let h = Harness::<M>::new(ctx);
    let refused: [(&str, Func); 4] = [
        ("fmi2DoStep", Func::DoStep),
        ("fmi2SetReal", Func::SetReal),
        ("fmi2Terminate", Func::Terminate),
        ("fmi2ExitInitializationMode", Func::ExitInitializationMode),
    ];
    let fx = h.fixture();
    for (name, f) in refused {
        let c = h.in_state(State::Terminated);
        let r = unsafe { h.call(c, f, &fx) }.unwrap_or(fmi2OK);
        h.check(
            &format!("{name} after terminate"),
            r,
            fmi2Error,
            &[name, "state Terminated"],
        );
        h.free(c);
    }
    let c = h.in_state(State::Terminated);
    let _ = h.all_values(c);
    h.check_ok("getters after terminate", fmi2OK, false);
    h.check_ok(
        "fmi2Reset after terminate",
        unsafe { abi::reset::<M>(c) },
        true,
    );
    assert_eq!(unsafe { abi::state_of::<M>(c) }, Some(State::Instantiated));
    h.free(c);
    h.free_fixture(fx);
}

/// After an fmi2Error: only getters, FMU-state functions, Reset and FreeInstance work; an
/// earlier FMU state or a Reset brings the instance back.
pub fn calls_after_error<M: Model>(ctx: &Ctx) {
    let h = Harness::<M>::new(ctx);
    let fx = h.fixture();
    for f in [
        Func::DoStep,
        Func::SetReal,
        Func::Terminate,
        Func::EnterInitializationMode,
    ] {
        let c = h.in_state(State::Error);
        let r = unsafe { h.call(c, f, &fx) }.unwrap_or(fmi2OK);
        h.check(
            &format!("{} after error", f.name()),
            r,
            fmi2Error,
            &[f.name(), "state Error"],
        );
        h.free(c);
    }
    let c = h.in_state(State::Error);
    let _ = h.all_values(c);
    h.check_ok("getters after error", fmi2OK, false);
    unsafe {
        h.check_ok(
            "fmi2SetFMUstate after error",
            abi::set_fmu_state::<M>(c, fx.1),
            false,
        );
        assert_eq!(abi::state_of::<M>(c), Some(State::StepComplete));
        h.check_ok(
            "step after restoring",
            abi::do_step::<M>(c, 0.0, h.h, fmi2True),
            true,
        );
    }
    h.free(c);
    let c = h.in_state(State::Error);
    unsafe {
        h.check_ok("fmi2Reset after error", abi::reset::<M>(c), true);
        h.ok(
            "setup",
            abi::setup_experiment::<M>(c, fmi2False, 0.0, 0.0, fmi2False, 0.0),
        );
        h.ok("enter", abi::enter_initialization_mode::<M>(c));
        h.ok("exit", abi::exit_initialization_mode::<M>(c));
        h.check_ok(
            "step after reset",
            abi::do_step::<M>(c, 0.0, h.h, fmi2True),
            true,
        );
    }
    h.free(c);
    h.free_fixture(fx);
}

/// A poisoned (Fatal) instance refuses everything but fmi2FreeInstance and stays Fatal.
pub fn fatal_instance_accepts_only_free<M: Model>(ctx: &Ctx) {
    let h = Harness::<M>::new(ctx);
    let c = h.in_state(State::Fatal);
    unsafe {
        h.check(
            "fmi2DoStep when Fatal",
            abi::do_step::<M>(c, 0.0, h.h, fmi2True),
            fmi2Error,
            &["state Fatal"],
        );
        h.check(
            "fmi2Reset when Fatal",
            abi::reset::<M>(c),
            fmi2Error,
            &["state Fatal"],
        );
        count();
        assert_eq!(
            abi::state_of::<M>(c),
            Some(State::Fatal),
            "a refused call must not un-poison"
        );
        abi::free_instance::<M>(c);
    }
    h.take();
}

/// Directional derivatives, input derivatives, output derivatives: refused with a message;
/// the description declares exactly the capabilities the layer implements.
pub fn refused_capabilities<M: Model>(ctx: &Ctx) {
    let h = Harness::<M>::new(ctx);
    unsafe {
        let c = h.in_state(State::StepComplete);
        h.check(
            "fmi2GetDirectionalDerivative",
            abi::get_directional_derivative::<M>(c, null(), 0, null(), 0, null(), null_mut()),
            fmi2Error,
            &["providesDirectionalDerivative"],
        );
        h.free(c);
        let c = h.in_state(State::StepComplete);
        h.check(
            "fmi2SetRealInputDerivatives",
            abi::set_real_input_derivatives::<M>(c, null(), 0, null(), null()),
            fmi2Error,
            &["canInterpolateInputs"],
        );
        h.free(c);
        let c = h.in_state(State::StepComplete);
        h.check(
            "fmi2GetRealOutputDerivatives",
            abi::get_real_output_derivatives::<M>(c, null(), 0, null(), null_mut()),
            fmi2Error,
            &["maxOutputDerivativeOrder"],
        );
        h.free(c);
        let c = h.in_state(State::StepComplete);
        h.check(
            "fmi2CancelStep without a pending step",
            abi::cancel_step::<M>(c),
            fmi2Error,
            &["fmi2CancelStep"],
        );
        h.free(c);
    }
    let cs = &h.desc.md.co_simulation;
    count();
    assert!(
        !cs.can_interpolate_inputs
            && cs.max_output_derivative_order == 0
            && !cs.provides_directional_derivative
    );
    count();
    assert!(
        cs.can_get_and_set_fmu_state && cs.can_serialize_fmu_state && !cs.can_run_asynchronuously
    );
    count();
    assert_eq!(
        cs.model_identifier,
        h.desc.md.co_simulation.model_identifier
    );
}

/// Status inquiries: last successful time, terminated flag; the Pending-only kinds are a
/// Discard with a message; an unknown kind is an error.
pub fn status_functions<M: Model>(ctx: &Ctx) {
    let h = Harness::<M>::new(ctx);
    let c = h.in_state(State::StepComplete);
    let _ = h.steps(c, 0, 2);
    unsafe {
        let mut t = 0.0;
        h.check_ok(
            "fmi2GetRealStatus(fmi2LastSuccessfulTime)",
            abi::get_real_status::<M>(c, fmi2LastSuccessfulTime, &mut t),
            false,
        );
        count();
        assert_eq!(t, 2.0 * h.h);
        let mut b = fmi2True;
        h.check_ok(
            "fmi2GetBooleanStatus(fmi2Terminated)",
            abi::get_boolean_status::<M>(c, fmi2Terminated, &mut b),
            false,
        );
        count();
        assert_eq!(b, fmi2False);
        let mut st = fmi2OK;
        h.check(
            "fmi2GetStatus(fmi2DoStepStatus)",
            abi::get_status::<M>(c, fmi2DoStepStatus, &mut st),
            fmi2Discard,
            &["fmi2Pending"],
        );
        let mut i = 0;
        h.check(
            "fmi2GetIntegerStatus",
            abi::get_integer_status::<M>(c, fmi2PendingStatus, &mut i),
            fmi2Discard,
            &["fmi2Pending"],
        );
        let mut s: fmi2String = null();
        h.check(
            "fmi2GetStringStatus",
            abi::get_string_status::<M>(c, fmi2PendingStatus, &mut s),
            fmi2Discard,
            &["fmi2Pending"],
        );
        h.check(
            "fmi2GetRealStatus(fmi2Terminated)",
            abi::get_real_status::<M>(c, fmi2Terminated, &mut t),
            fmi2Discard,
            &["fmi2GetBooleanStatus"],
        );
        h.check(
            "unknown status kind",
            abi::get_boolean_status::<M>(c, 99, &mut b),
            fmi2Error,
            &["unknown fmi2StatusKind", "99"],
        );
    }
    h.free(c);
}

/// `fmi2SetDebugLogging`: unknown category refused; every declared category accepted; with
/// logging off no OK-level message arrives but errors still do.
pub fn debug_logging<M: Model>(ctx: &Ctx) {
    let h = Harness::<M>::new(ctx);
    unsafe {
        let c = h.in_state(State::Instantiated);
        let bogus = [c"noSuchCategory%s".as_ptr()];
        h.check(
            "unknown category",
            abi::set_debug_logging::<M>(c, fmi2True, 1, bogus.as_ptr()),
            fmi2Error,
            &["unknown log category", "noSuchCategory%s"],
        );
        h.free(c);
        let c = h.in_state(State::Instantiated);
        let cats: Vec<CString> = h
            .desc
            .md
            .log_categories
            .iter()
            .map(|k| CString::new(k.name.clone()).unwrap_or_default())
            .collect();
        for k in &cats {
            let p = [k.as_ptr()];
            h.check_ok(
                &format!("category {k:?}"),
                abi::set_debug_logging::<M>(c, fmi2True, 1, p.as_ptr()),
                false,
            );
        }
        let null_entry = [null()];
        h.check(
            "null category entry",
            abi::set_debug_logging::<M>(c, fmi2True, 1, null_entry.as_ptr()),
            fmi2Error,
            &["categories[0]", "null"],
        );
        h.free(c);

        // Logging off: a successful call logs nothing; an error is logged anyway.
        let c = h.in_state(State::Instantiated);
        h.check_ok(
            "all off",
            abi::set_debug_logging::<M>(c, fmi2False, 0, null()),
            false,
        );
        h.ok(
            "setup",
            abi::setup_experiment::<M>(c, fmi2False, 0.0, 0.0, fmi2False, 0.0),
        );
        h.ok("enter", abi::enter_initialization_mode::<M>(c));
        count();
        let quiet = h.take();
        assert!(quiet.is_empty(), "logging off but got {quiet:?}");
        h.check(
            "error with logging off",
            abi::exit_initialization_mode::<M>(c).max(abi::do_step::<M>(c, 5.0, h.h, fmi2True)),
            fmi2Error,
            &["fmi2DoStep"],
        );
        h.free(c);

        // Logging on for all: life-cycle events arrive (if the model declares logEvents).
        if h.desc
            .md
            .log_categories
            .iter()
            .any(|k| k.name == "logEvents")
        {
            let c = h.in_state(State::Instantiated);
            h.check_ok(
                "all on",
                abi::set_debug_logging::<M>(c, fmi2True, 0, null()),
                false,
            );
            h.ok(
                "setup",
                abi::setup_experiment::<M>(c, fmi2False, 0.0, 0.0, fmi2False, 0.0),
            );
            count();
            let msgs = h.take();
            assert!(
                msgs.iter().any(|m| m.category == "logEvents" && m.as_data),
                "no logEvents message: {msgs:?}"
            );
            h.free(c);
        }
    }
}

/// FMU state: get, step, set, step -> identical values; serialize/deserialize -> identical;
/// in-place reuse of a state; free nulls the pointer.
pub fn fmu_state_round_trip<M: Model>(ctx: &Ctx) {
    let h = Harness::<M>::new(ctx);
    let c = h.in_state(State::StepComplete);
    unsafe {
        let mut s0: fmi2FMUstate = null_mut();
        h.check_ok(
            "fmi2GetFMUstate",
            abi::get_fmu_state::<M>(c, &mut s0),
            false,
        );
        let a = h.steps(c, 0, 5);
        h.check_ok("fmi2SetFMUstate", abi::set_fmu_state::<M>(c, s0), false);
        let b = h.steps(c, 0, 5);
        count();
        assert_eq!(
            a, b,
            "get/step/set/step must reproduce the outputs bit for bit"
        );

        let mut n = 0usize;
        h.check_ok(
            "fmi2SerializedFMUstateSize",
            abi::serialized_fmu_state_size::<M>(c, s0, &mut n),
            false,
        );
        let mut buf = vec![0u8; n];
        h.check_ok(
            "fmi2SerializeFMUstate",
            abi::serialize_fmu_state::<M>(c, s0, buf.as_mut_ptr() as *mut fmi2Byte, n),
            false,
        );
        let mut s1: fmi2FMUstate = null_mut();
        h.check_ok(
            "fmi2DeSerializeFMUstate",
            abi::de_serialize_fmu_state::<M>(c, buf.as_ptr() as *const fmi2Byte, n, &mut s1),
            false,
        );
        h.check_ok(
            "fmi2SetFMUstate (deserialized)",
            abi::set_fmu_state::<M>(c, s1),
            false,
        );
        let d = h.steps(c, 0, 5);
        count();
        assert_eq!(
            a, d,
            "serialize/deserialize must reproduce the outputs bit for bit"
        );

        // The serialised form is deterministic.
        let mut buf2 = vec![0u8; n];
        let mut n2 = 0usize;
        h.check_ok(
            "size again",
            abi::serialized_fmu_state_size::<M>(c, s1, &mut n2),
            false,
        );
        count();
        assert_eq!(n, n2);
        h.check_ok(
            "serialize again",
            abi::serialize_fmu_state::<M>(c, s1, buf2.as_mut_ptr() as *mut fmi2Byte, n2),
            false,
        );
        count();
        assert_eq!(buf, buf2, "serialisation is deterministic");

        // Reuse: get into an existing state overwrites it (now at t = 5h).
        h.check_ok(
            "fmi2GetFMUstate into existing",
            abi::get_fmu_state::<M>(c, &mut s0),
            false,
        );
        let _ = h.steps(c, 5, 1);
        h.check_ok(
            "set the overwritten state",
            abi::set_fmu_state::<M>(c, s0),
            false,
        );
        let mut t = 0.0;
        h.check_ok(
            "time after restore",
            abi::get_real_status::<M>(c, fmi2LastSuccessfulTime, &mut t),
            false,
        );
        count();
        assert_eq!(t, 5.0 * h.h);

        h.check_ok(
            "fmi2FreeFMUstate",
            abi::free_fmu_state::<M>(c, &mut s0),
            false,
        );
        count();
        assert!(s0.is_null(), "fmi2FreeFMUstate must null the pointer");
        h.check_ok(
            "fmi2FreeFMUstate(*NULL) is ignored",
            abi::free_fmu_state::<M>(c, &mut s0),
            false,
        );
        h.check_ok(
            "free deserialized",
            abi::free_fmu_state::<M>(c, &mut s1),
            false,
        );
    }
    h.free(c);
}

/// Deserialising garbage, a truncated or extended buffer, another FMU's state; serialising
/// with a wrong size: fmi2Error with a message saying what is wrong.
pub fn fmu_state_misuse<M: Model>(ctx: &Ctx) {
    let h = Harness::<M>::new(ctx);
    let fx = h.fixture();
    let good = fx.2.clone();
    let garbage: Vec<u8> = (0..64u32).map(|i| (i * 37 + 11) as u8).collect();
    let mut truncated = good.clone();
    truncated.pop();
    let mut extended = good.clone();
    extended.push(0);
    let mut other_guid = good.clone();
    // the GUID starts at byte 16; change one character of it
    if let Some(b) = other_guid.get_mut(17) {
        *b = if *b == b'0' { b'1' } else { b'0' };
    }
    let mut bad_format = good.clone();
    if let Some(b) = bad_format.get_mut(8) {
        *b = b.wrapping_add(1);
    }
    let cases: [(&str, &[u8], &str); 6] = [
        ("garbage", &garbage, "magic"),
        ("truncated", &truncated, "serialized state"),
        ("trailing bytes", &extended, "trailing"),
        ("another FMU's GUID", &other_guid, "GUID"),
        ("wrong format version", &bad_format, "format"),
        ("empty", &[], "too short"),
    ];
    for (case, bytes, needle) in cases {
        let c = h.in_state(State::StepComplete);
        let mut s: fmi2FMUstate = null_mut();
        let p = if bytes.is_empty() {
            c"".as_ptr()
        } else {
            bytes.as_ptr() as *const fmi2Byte
        };
        let r = unsafe { abi::de_serialize_fmu_state::<M>(c, p, bytes.len(), &mut s) };
        h.check(
            &format!("deserialize {case}"),
            r,
            fmi2Error,
            &["fmi2DeSerializeFMUstate", needle],
        );
        assert!(s.is_null());
        h.free(c);
    }
    for size in [good.len() - 1, good.len() + 1] {
        let c = h.in_state(State::StepComplete);
        let mut buf = vec![0u8; good.len() + 1];
        let r = unsafe {
            abi::serialize_fmu_state::<M>(c, fx.1, buf.as_mut_ptr() as *mut fmi2Byte, size)
        };
        h.check(
            &format!("serialize with size {size}"),
            r,
            fmi2Error,
            &["fmi2SerializeFMUstate", "size"],
        );
        h.free(c);
    }
    h.free_fixture(fx);
}

/// A serialised state with one byte changed (every header byte, and bytes spread over the
/// body) is refused with fmi2Error, and no state is returned.
pub fn fmu_state_flipped_bytes<M: Model>(ctx: &Ctx) {
    let h = Harness::<M>::new(ctx);
    let fx = h.fixture();
    let good = fx.2.clone();
    let n = good.len();
    let mut at: Vec<usize> = (0..n.min(128)).collect();
    at.extend((0..64).map(|k| k * n / 64));
    at.push(n - 1);
    at.sort_unstable();
    at.dedup();
    let c = h.in_state(State::StepComplete);
    for i in at {
        let mut b = good.clone();
        b[i] ^= 0x41;
        let mut s: fmi2FMUstate = null_mut();
        let r = unsafe {
            abi::de_serialize_fmu_state::<M>(c, b.as_ptr() as *const fmi2Byte, n, &mut s)
        };
        count();
        assert_eq!(
            r,
            fmi2Error,
            "byte {i} of {n} flipped: DeSerialize returned {}",
            status_name(r)
        );
        assert!(s.is_null(), "byte {i} flipped: a state was returned");
        h.take();
        // The refusal moves the instance to Error; use a fresh one for the next byte.
        let _ = unsafe { abi::reset::<M>(c) };
        h.take();
    }
    h.free(c);
    h.free_fixture(fx);
}

/// Serialise the state of an instance in StepComplete, let `alter` change the decoded
/// snapshot, serialise it again (a well-formed file with a valid checksum, as someone who
/// edits states would write) and deserialise it. Returns the status and the messages logged
/// (the restore checks of a model are tested with this).
pub fn deserialize_altered<M: Model>(
    ctx: &Ctx,
    alter: impl FnOnce(&mut crate::instance::Snapshot<M>),
) -> (fmi2Status, String) {
    let h = Harness::<M>::new(ctx);
    let fx = h.fixture();
    let mut snap: crate::instance::Snapshot<M> =
        crate::instance::deserialize_snapshot(&fx.2, &h.desc.guid)
            .unwrap_or_else(|e| panic!("the fixture state does not decode: {e}"));
    alter(&mut snap);
    let bytes = crate::instance::serialize_snapshot(&snap, &h.desc.guid)
        .unwrap_or_else(|e| panic!("cannot serialise the altered state: {e}"));
    let c = h.in_state(State::StepComplete);
    h.take();
    let mut s: fmi2FMUstate = null_mut();
    let r = unsafe {
        abi::de_serialize_fmu_state::<M>(c, bytes.as_ptr() as *const fmi2Byte, bytes.len(), &mut s)
    };
    let log = Harness::<M>::dump(&h.take());
    if !s.is_null() {
        unsafe {
            abi::free_fmu_state::<M>(c, &mut s);
        }
    }
    h.free(c);
    h.free_fixture(fx);
    (r, log)
}

/// `fmi2DeSerializeFMUstate` allocates a new state whatever `*FMUstate` holds on entry (a
/// stale pointer is never written through).
pub fn deserialize_ignores_stale_pointer<M: Model>(ctx: &Ctx) {
    let h = Harness::<M>::new(ctx);
    let fx = h.fixture();
    let good = fx.2.clone();
    let c = h.in_state(State::StepComplete);
    // A pointer that must never be dereferenced (not null, not a state).
    let stale = 0x10 as fmi2FMUstate;
    let mut s: fmi2FMUstate = stale;
    let r = unsafe {
        abi::de_serialize_fmu_state::<M>(c, good.as_ptr() as *const fmi2Byte, good.len(), &mut s)
    };
    h.check_ok("fmi2DeSerializeFMUstate over a stale pointer", r, false);
    count();
    assert!(!s.is_null() && s != stale, "a new state must be returned");
    unsafe {
        h.check_ok("free", abi::free_fmu_state::<M>(c, &mut s), false);
    }
    h.free(c);
    h.free_fixture(fx);
}

/// After instantiation, every variable with a declared start value (and `initial` not
/// `calculated`) reads back exactly that value in InitializationMode.
pub fn start_values<M: Model>(ctx: &Ctx) {
    let h = Harness::<M>::new(ctx);
    let c = h.in_state(State::InitializationMode);
    for v in &h.desc.md.variables {
        if v.initial == Some(Initial::Calculated) {
            continue;
        }
        let want = match &v.kind {
            VarKind::Real { start: Some(s), .. } => format!("{s:e}#{:016x}", s.to_bits()),
            VarKind::Integer { start: Some(s), .. } => s.to_string(),
            VarKind::Boolean { start: Some(s) } => i32::from(*s).to_string(),
            VarKind::String { start: Some(s) } => s.clone(),
            _ => continue,
        };
        let (s, got) = unsafe { h.get1(c, v.kind.var_type(), v.value_reference) };
        h.check_ok(&format!("get start of {}", v.name), s, false);
        assert_eq!(got, want, "start value of {}", v.name);
    }
    h.free(c);
}

/// Value references unique per type, names unique, the value store sized to the table.
pub fn value_references_unique<M: Model>(_ctx: &Ctx) {
    let md = M::description();
    for t in [
        VarType::Real,
        VarType::Integer,
        VarType::Boolean,
        VarType::String,
    ] {
        count();
        let mut vrs: Vec<u32> = md
            .variables
            .iter()
            .filter(|v| v.kind.var_type() == t)
            .map(|v| v.value_reference)
            .collect();
        let n = vrs.len();
        vrs.sort_unstable();
        vrs.dedup();
        assert_eq!(
            vrs.len(),
            n,
            "duplicate {} value reference in {:?}",
            type_label(t),
            vrs
        );
    }
    count();
    let mut names: Vec<&str> = md.variables.iter().map(|v| v.name.as_str()).collect();
    let n = names.len();
    names.sort_unstable();
    names.dedup();
    assert_eq!(names.len(), n, "duplicate variable names");
    count();
    let d = crate::describe::Described::new(md.clone());
    assert!(d.table_error.is_none(), "{:?}", d.table_error);
    let v = crate::Values::from_description(&md);
    count();
    assert_eq!(
        [
            v.reals.len(),
            v.integers.len(),
            v.booleans.len(),
            v.strings.len()
        ],
        [
            d.slots(VarType::Real),
            d.slots(VarType::Integer),
            d.slots(VarType::Boolean),
            d.slots(VarType::String)
        ]
    );
}

/// Every output declares its dependencies (the master derives the stepping order from them),
/// and each dependency names an input.
pub fn outputs_depend_on_inputs_only<M: Model>(_ctx: &Ctx) {
    let md = M::description();
    for o in md.outputs() {
        count();
        let deps = o.dependencies.as_ref().unwrap_or_else(|| {
            panic!(
                "output {} has no dependencies declared (use .depends_on(&[..]))",
                o.name
            )
        });
        for d in deps {
            let v = md
                .variable(d)
                .unwrap_or_else(|| panic!("output {} depends on unknown variable {d}", o.name));
            assert_eq!(
                v.causality,
                Causality::Input,
                "output {} depends on {d}, which is not an input",
                o.name
            );
        }
    }
}

/// The whole sequence with logging on, twice (with a Reset between): every call OK (or
/// Warning), outputs readable after every step, Real outputs finite.
pub fn full_sequence_and_reset<M: Model>(ctx: &Ctx) {
    let h = Harness::<M>::new(ctx);
    let c = h.instance(true);
    for round in 0..2 {
        unsafe {
            h.check_ok(
                "fmi2SetupExperiment",
                abi::setup_experiment::<M>(c, fmi2True, 1e-6, 0.0, fmi2True, 20.0 * h.h),
                true,
            );
            h.check_ok(
                "fmi2EnterInitializationMode",
                abi::enter_initialization_mode::<M>(c),
                true,
            );
            for v in h
                .desc
                .md
                .variables
                .iter()
                .filter(|v| v.causality == Causality::Input)
            {
                let s = h.set1(c, v.kind.var_type(), v.value_reference, start_val(&v.kind));
                h.check_ok(&format!("set input {} to its start", v.name), s, true);
            }
            h.check_ok(
                "fmi2ExitInitializationMode",
                abi::exit_initialization_mode::<M>(c),
                true,
            );
            for k in 0..20u32 {
                h.check_ok(
                    &format!("round {round} step {k}"),
                    abi::do_step::<M>(c, f64::from(k) * h.h, h.h, fmi2False),
                    true,
                );
                for o in h
                    .desc
                    .md
                    .outputs()
                    .filter(|o| o.kind.var_type() == VarType::Real)
                {
                    let mut x = 0.0;
                    let s = abi::get_real::<M>(c, &o.value_reference, 1, &mut x);
                    h.ok("get output", s);
                    assert!(x.is_finite(), "output {} = {x} after step {k}", o.name);
                }
            }
            h.check_ok("fmi2Terminate", abi::terminate::<M>(c), true);
            h.check_ok("fmi2Reset", abi::reset::<M>(c), true);
        }
    }
    h.free(c);
}

/// Run every conformance case for `M` on this thread; returns the number of cases checked.
pub fn run_all<M: Model>(ctx: &Ctx) -> usize {
    let before = cases_on_this_thread();
    null_instance_every_function::<M>(ctx);
    null_arrays_with_nvr::<M>(ctx);
    nvr_zero_with_null_arrays_is_ok::<M>(ctx);
    unknown_value_references::<M>(ctx);
    state_table::<M>(ctx);
    instantiate_misuse::<M>(ctx);
    non_finite_real_inputs::<M>(ctx);
    setting_what_cannot_be_set::<M>(ctx);
    do_step_arguments::<M>(ctx);
    calls_after_terminate::<M>(ctx);
    calls_after_error::<M>(ctx);
    fatal_instance_accepts_only_free::<M>(ctx);
    refused_capabilities::<M>(ctx);
    status_functions::<M>(ctx);
    debug_logging::<M>(ctx);
    fmu_state_round_trip::<M>(ctx);
    fmu_state_misuse::<M>(ctx);
    fmu_state_flipped_bytes::<M>(ctx);
    deserialize_ignores_stale_pointer::<M>(ctx);
    start_values::<M>(ctx);
    value_references_unique::<M>(ctx);
    outputs_depend_on_inputs_only::<M>(ctx);
    full_sequence_and_reset::<M>(ctx);
    cases_on_this_thread() - before
}
