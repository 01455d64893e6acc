//! Fuzz what a restart reads back from disk: checkpoint files (`Execution::restore_checkpoint`
//! on a small system of two mock slaves) and serialised FMU states
//! (`fmi2DeSerializeFMUstate` of barge_motion, predictor_wiener, sahc_cylinder and, with the
//! `lstm` feature, predictor_lstm, followed by `fmi2SetFMUstate` when accepted).
//!
//! Byte 0 picks the reader (low 3 bits) and the framing (bit 7): raw, the rest is the file as
//! it is (almost every mutation then fails the SHA-256, which is the point of the checksum);
//! sealed, the rest is the body and the target wraps it with a correct header and checksum,
//! so the postcard decoding and the restore checks (sizes, tables, times, step count) are
//! reached as by someone who edits a state and recomputes the checksum.
//!
//! Checked: no panic, abort, huge allocation (libFuzzer's -rss_limit_mb) or hang; a sealed
//! checkpoint body always opens to itself. Seeds (`SAHC_FUZZ_SEEDS=<dir>`, written by
//! `scripts/fuzz.sh seeds`): real serialised states of each FMU after a few steps and a real
//! checkpoint, each raw and sealed.
#![no_main]

use fmi2_export::abi;
use fmi2_conformance::{Ctx, Harness};
use fmi2_export::types::*;
use fmi2_export::Model;
use fmi2_export::State;
use libfuzzer_sys::fuzz_target;
use orchestrator::algorithm::AlgorithmConfig;
use orchestrator::execution::{Execution, Recording};
use orchestrator::slave::mock::MockSlave;
use orchestrator::slave::Slave;
use orchestrator::system::{Connection, Endpoint};
use std::path::PathBuf;
use std::ptr::null_mut;

#[cfg(feature = "lstm")]
#[path = "lstm_small.rs"]
mod lstm;

const BARGE_RES: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/../fmus/barge_motion/resources"
);

const SEALED: u8 = 0x80;

fn dir() -> &'static PathBuf {
    static D: std::sync::OnceLock<PathBuf> = std::sync::OnceLock::new();
    D.get_or_init(|| {
        let d = std::env::temp_dir().join(format!("sahc-fuzz-restore-{}", std::process::id()));
        let _ = std::fs::create_dir_all(&d);
        d
    })
}

/// Two mock slaves a.y -> b.u, initialised, a few steps run.
fn execution() -> Execution {
    let a = MockSlave::builder("a")
        .real_output("y", 0.0, &[])
        .real_local("x", 1.0)
        .on_step(|v, _t, h| {
            v.reals[1] += h;
            v.reals[0] = v.reals[1];
            Ok(())
        })
        .build();
    let b = MockSlave::builder("b")
        .real_input("u", 0.0)
        .real_output("z", 0.0, &[])
        .on_step(|v, _t, _h| {
            v.reals[1] = 2.0 * v.reals[0];
            Ok(())
        })
        .build();
    let slaves: Vec<Box<dyn Slave>> = vec![Box::new(a), Box::new(b)];
    let conn = Connection {
        from: Endpoint {
            instance: "a".into(),
            variable: "y".into(),
        },
        to: Endpoint {
            instance: "b".into(),
            variable: "u".into(),
        },
        factor: 1.0,
        offset: 0.0,
    };
    let mut exe = Execution::new(
        slaves,
        vec![1, 1],
        &[conn],
        AlgorithmConfig::default(),
        0.0,
        0.1,
        &Recording::AllOutputs,
    )
    .expect("mock execution");
    exe.initialize(&[], Some(10.0)).expect("initialize");
    exe
}

fn checkpoint(bytes: &[u8]) {
    let f = dir().join("ck.bin");
    if std::fs::write(&f, bytes).is_err() {
        return;
    }
    let mut exe = execution();
    let _ = exe.restore_checkpoint(&f);
}

/// The serialised state of an instance of `M` in StepComplete after two steps.
fn real_state<M: Model>(ctx: &Ctx) -> Vec<u8> {
    let h = Harness::<M>::new(ctx);
    let c = h.in_state(State::StepComplete);
    let mut out = Vec::new();
    unsafe {
        let _ = abi::do_step::<M>(c, 0.0, h.h, 1);
        let _ = abi::do_step::<M>(c, h.h, h.h, 1);
        let mut s: fmi2FMUstate = null_mut();
        if abi::get_fmu_state::<M>(c, &mut s) == fmi2OK {
            let mut n = 0usize;
            if abi::serialized_fmu_state_size::<M>(c, s, &mut n) == fmi2OK {
                out = vec![0u8; n];
                let _ = abi::serialize_fmu_state::<M>(c, s, out.as_mut_ptr() as *mut fmi2Byte, n);
            }
            let _ = abi::free_fmu_state::<M>(c, &mut s);
        }
    }
    h.free(c);
    out
}

/// The postcard body of a serialised state (the part after the header and checksum).
fn body_of(state: &[u8]) -> &[u8] {
    let glen = state
        .get(12..16)
        .map(|b| u32::from_le_bytes([b[0], b[1], b[2], b[3]]) as usize)
        .unwrap_or(0);
    state.get(16 + glen + 40..).unwrap_or(&[])
}

/// A serialised state with `body` and a correct header and checksum for `M`.
fn sealed_state<M: Model>(body: &[u8]) -> Vec<u8> {
    use sha2::Digest;
    let guid = fmi2_export::describe::described::<M>().guid.clone();
    let mut out = Vec::new();
    out.extend_from_slice(fmi2_export::instance::STATE_MAGIC);
    out.extend_from_slice(&fmi2_export::instance::STATE_FORMAT.to_le_bytes());
    out.extend_from_slice(&(guid.len() as u32).to_le_bytes());
    out.extend_from_slice(guid.as_bytes());
    out.extend_from_slice(&(body.len() as u64).to_le_bytes());
    let mut h = sha2::Sha256::new();
    h.update(&out);
    h.update(body);
    let sum: [u8; 32] = h.finalize().into();
    out.extend_from_slice(&sum);
    out.extend_from_slice(body);
    out
}

fn restore<M: Model>(ctx: &Ctx, bytes: &[u8]) {
    let h = Harness::<M>::new(ctx);
    let c = h.in_state(State::StepComplete);
    unsafe {
        let mut s: fmi2FMUstate = null_mut();
        let p = if bytes.is_empty() {
            c"".as_ptr()
        } else {
            bytes.as_ptr() as *const fmi2Byte
        };
        if abi::de_serialize_fmu_state::<M>(c, p, bytes.len(), &mut s) == fmi2OK {
            let _ = abi::set_fmu_state::<M>(c, s);
            let _ = abi::free_fmu_state::<M>(c, &mut s);
        }
    }
    h.take();
    h.free(c);
}

fn state<M: Model>(ctx: &Ctx, sealed: bool, rest: &[u8]) {
    if sealed {
        restore::<M>(ctx, &sealed_state::<M>(rest));
    } else {
        restore::<M>(ctx, rest);
    }
}

/// `SAHC_FUZZ_SEEDS=<dir>`: write the seeds (real states and a real checkpoint, raw and
/// sealed) into `<dir>` once.
fn dump_seeds() {
    static DONE: std::sync::OnceLock<()> = std::sync::OnceLock::new();
    DONE.get_or_init(|| {
        let Some(out) = std::env::var_os("SAHC_FUZZ_SEEDS") else {
            return;
        };
        let out = PathBuf::from(out);
        let _ = std::fs::create_dir_all(&out);
        let put = |name: &str, sel: u8, data: &[u8]| {
            let mut v = vec![sel];
            v.extend_from_slice(data);
            let _ = std::fs::write(out.join(name), v);
        };
        let mut exe = execution();
        let mut obs: [&mut dyn orchestrator::observer::Observer; 0] = [];
        let f = dir().join("seed-ck.bin");
        if exe.run_until(3, &mut obs, None, &mut |_| {}).is_ok() && exe.save_checkpoint(&f).is_ok()
        {
            if let Ok(ck) = std::fs::read(&f) {
                put("checkpoint_raw", 0, &ck);
                if let Ok(body) = orchestrator::checkpoint::open(&ck) {
                    put("checkpoint_sealed", SEALED, body);
                }
            }
        }
        let one = |name: &str, sel: u8, s: Vec<u8>| {
            put(&format!("{name}_raw"), sel, &s);
            put(&format!("{name}_sealed"), sel | SEALED, body_of(&s));
        };
        one(
            "barge",
            1,
            real_state::<barge_motion::BargeMotion>(&Ctx::new(BARGE_RES)),
        );
        one(
            "wiener",
            2,
            real_state::<predictor_wiener::WienerFmu>(&Ctx::none()),
        );
        one(
            "sahc",
            3,
            real_state::<sahc_cylinder::SahcCylinder>(&Ctx::none()),
        );
        #[cfg(feature = "lstm")]
        one(
            "lstm",
            4,
            real_state::<predictor_lstm::LstmFmu>(&Ctx::new(lstm::resources())),
        );
    });
}

fuzz_target!(|data: &[u8]| {
    dump_seeds();
    let Some((&sel, rest)) = data.split_first() else {
        return;
    };
    let sealed = sel & SEALED != 0;
    match sel & 7 {
        0 => {
            if sealed {
                let ck = orchestrator::checkpoint::seal(rest);
                assert_eq!(orchestrator::checkpoint::open(&ck).ok(), Some(rest));
                checkpoint(&ck);
            } else {
                checkpoint(rest);
            }
        }
        1 => state::<barge_motion::BargeMotion>(&Ctx::new(BARGE_RES), sealed, rest),
        2 => state::<predictor_wiener::WienerFmu>(&Ctx::none(), sealed, rest),
        3 => state::<sahc_cylinder::SahcCylinder>(&Ctx::none(), sealed, rest),
        #[cfg(feature = "lstm")]
        4 => state::<predictor_lstm::LstmFmu>(&Ctx::new(lstm::resources()), sealed, rest),
        _ => {}
    }
});
