//! FMU state: round trips (get/set, serialize/deserialize), misuse, damaged bytes, altered
//! snapshots and a stale `*FMUstate` on deserialization.

use crate::ctx::{count, Ctx};
use crate::harness::{status_name, Harness};
use fmi2_export::abi;
use fmi2_export::types::*;
use fmi2_export::{Model, State};
use std::ptr::null_mut;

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
        if let Some(x) = b.get_mut(i) {
            *x ^= 0x41; // i < n
        }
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
    alter: impl FnOnce(&mut fmi2_export::instance::Snapshot<M>),
) -> (fmi2Status, String) {
    let h = Harness::<M>::new(ctx);
    let fx = h.fixture();
    let mut snap: fmi2_export::instance::Snapshot<M> =
        fmi2_export::instance::deserialize_snapshot(&fx.2, &h.desc.guid)
            .unwrap_or_else(|e| panic!("the fixture state does not decode: {e}"));
    alter(&mut snap);
    let bytes = fmi2_export::instance::serialize_snapshot(&snap, &h.desc.guid)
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
