//! Cross-check of every packaged FMU (`<target-dir>/fmu/*.fmu`, written by `cargo xtask package`)
//! through two independent FMI 2.0 importers in one process:
//!
//! * the `fmi` crate (rust-fmi, <https://github.com/jondo2010/rust-fmi>): unpacks the archive,
//!   parses modelDescription.xml with its own schema (`fmi-schema`, hard-xml), dlopens the
//!   binary through bindgen bindings and instantiates Co-Simulation with the description's
//!   GUID and a `file:///` resource URI built by the `url` crate;
//! * the master's own importer, [`orchestrator::fmu::FmuLibrary`] (libloading, `modeldesc`
//!   parser, its own C logger shim).
//!
//! For each FMU: both parsers agree on every variable; start values read in initialization mode
//! equal the declared ones; the default experiment (or 200 steps) is run with inputs at their
//! start values, every output of every `fmi`-crate instance (9 for `sahc_cylinder`, the salvage
//! system's count; 2 otherwise) compared bit for bit with the master's instance after every
//! step; FMU state get/set and serialize/deserialize through the `fmi` crate, and state bytes
//! moved across the two importers, replay the same trajectory bit for bit.
//! What the `fmi` crate cannot do for the master is in docs/FMI_CRATE.md.
//!
//! `FMI_CRATE_MAX_STEPS=<n>` caps the steps per FMU (default: the whole default experiment).

use fmi::fmi2::import::Fmi2Import;
use fmi::fmi2::instance::{CoSimulation, Common, FmuState, InstanceCS};
use fmi::fmi2::schema::{Causality, Initial, ScalarVariable, ScalarVariableElement};
use fmi::traits::{FmiImport, FmiStatus};
use orchestrator::fmu::{FmuLibrary, FmuSlave};
use orchestrator::slave::{Slave, StepOutcome};
use std::ffi::CString;
use std::io::{Read, Write};
use std::path::Path;
use workspace_tests::Workspace;

/// Steps replayed after a state restore.
const REPLAY_STEPS: usize = 200;

/// FMI base type of a variable, as the `fmi` crate's schema gives it.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Ty {
    Real,
    Integer,
    Boolean,
    String,
    Enumeration,
}

fn ty(v: &ScalarVariable) -> Ty {
    match v.elem {
        ScalarVariableElement::Real(_) => Ty::Real,
        ScalarVariableElement::Integer(_) => Ty::Integer,
        ScalarVariableElement::Boolean(_) => Ty::Boolean,
        ScalarVariableElement::String => Ty::String,
        ScalarVariableElement::Enumeration => Ty::Enumeration,
    }
}

/// Value references of the variables one sample reads, per type.
#[derive(Default, Debug)]
struct Vrs {
    real: Vec<u32>,
    int: Vec<u32>,
    bool: Vec<u32>,
    string: Vec<u32>,
    /// Names, in the order real, int, bool, string (for messages).
    names: Vec<String>,
}

impl Vrs {
    fn of<'a>(vars: impl Iterator<Item = &'a ScalarVariable>) -> Vrs {
        let mut v = Vrs::default();
        let mut names = [Vec::new(), Vec::new(), Vec::new(), Vec::new()];
        for sv in vars {
            let (list, n) = match ty(sv) {
                Ty::Real => (&mut v.real, 0),
                Ty::Integer | Ty::Enumeration => (&mut v.int, 1),
                Ty::Boolean => (&mut v.bool, 2),
                Ty::String => (&mut v.string, 3),
            };
            list.push(sv.value_reference);
            names[n].push(sv.name.clone());
        }
        v.names = names.concat();
        v
    }
}

/// One reading of a [`Vrs`]. Booleans as the raw `fmi2Boolean` (the master gives `bool`).
#[derive(Debug, Clone, PartialEq, Default)]
struct Sample {
    real: Vec<f64>,
    int: Vec<i32>,
    bool: Vec<i32>,
    string: Vec<String>,
}

fn read_fmi(inst: &mut InstanceCS, v: &Vrs) -> Result<Sample, String> {
    let mut s = Sample {
        real: vec![0.0; v.real.len()],
        int: vec![0; v.int.len()],
        bool: vec![0; v.bool.len()],
        string: Vec::new(),
    };
    if !v.real.is_empty() {
        Common::get_real(inst, &v.real, &mut s.real).map_err(|e| format!("get_real: {e}"))?;
    }
    if !v.int.is_empty() {
        Common::get_integer(inst, &v.int, &mut s.int).map_err(|e| format!("get_integer: {e}"))?;
    }
    if !v.bool.is_empty() {
        Common::get_boolean(inst, &v.bool, &mut s.bool).map_err(|e| format!("get_boolean: {e}"))?;
    }
    if !v.string.is_empty() {
        let mut cs = vec![CString::default(); v.string.len()];
        Common::get_string(inst, &v.string, &mut cs).map_err(|e| format!("get_string: {e}"))?;
        s.string = cs
            .into_iter()
            .map(|c| c.to_string_lossy().into_owned())
            .collect();
    }
    Ok(s)
}

fn read_master(slave: &mut FmuSlave, v: &Vrs) -> Result<Sample, String> {
    let mut s = Sample {
        real: vec![0.0; v.real.len()],
        int: vec![0; v.int.len()],
        bool: Vec::new(),
        string: vec![String::new(); v.string.len()],
    };
    let mut b = vec![false; v.bool.len()];
    slave
        .get_real(&v.real, &mut s.real)
        .map_err(|e| e.to_string())?;
    slave
        .get_integer(&v.int, &mut s.int)
        .map_err(|e| e.to_string())?;
    slave
        .get_boolean(&v.bool, &mut b)
        .map_err(|e| e.to_string())?;
    slave
        .get_string(&v.string, &mut s.string)
        .map_err(|e| e.to_string())?;
    s.bool = b.into_iter().map(i32::from).collect();
    Ok(s)
}

/// Bit-for-bit comparison; returns the first mismatch (naming the variable) and the largest
/// absolute difference of the Reals.
fn compare(v: &Vrs, a: &Sample, b: &Sample) -> (Option<String>, f64) {
    let mut first = None;
    let mut max_abs = 0.0f64;
    for (i, (x, y)) in a.real.iter().zip(&b.real).enumerate() {
        if x.to_bits() != y.to_bits() {
            max_abs = max_abs.max((x - y).abs());
            first.get_or_insert_with(|| format!("{}: {x:?} vs {y:?}", v.names[i]));
        }
    }
    let off = a.real.len();
    for (i, (x, y)) in a.int.iter().zip(&b.int).enumerate() {
        if x != y {
            first.get_or_insert_with(|| format!("{}: {x} vs {y}", v.names[off + i]));
        }
    }
    let off = off + a.int.len();
    for (i, (x, y)) in a.bool.iter().zip(&b.bool).enumerate() {
        // an fmi2Boolean is 0 or 1 from a conforming FMU; the master maps != 0 to true
        if x != y {
            first.get_or_insert_with(|| format!("{}: {x} vs {y}", v.names[off + i]));
        }
    }
    let off = off + a.bool.len();
    for (i, (x, y)) in a.string.iter().zip(&b.string).enumerate() {
        if x != y {
            first.get_or_insert_with(|| format!("{}: {x:?} vs {y:?}", v.names[off + i]));
        }
    }
    (first, max_abs)
}

fn fmi_ok<T, E: std::fmt::Display>(what: &str, r: Result<T, E>) -> T {
    match r {
        Ok(t) => t,
        Err(e) => panic!("{what}: {e}"),
    }
}

/// Set every input to its declared start value through both importers.
fn set_inputs_to_start(
    id: &str,
    vars: &[ScalarVariable],
    fmi: &mut [InstanceCS],
    master: &mut FmuSlave,
) {
    for sv in vars.iter().filter(|v| v.causality == Causality::Input) {
        let vr = [sv.value_reference];
        let what = format!("{id}: set input {} to its start", sv.name);
        match &sv.elem {
            ScalarVariableElement::Real(r) => {
                let x = [r
                    .start
                    .unwrap_or_else(|| panic!("{what}: no start value declared"))];
                for i in fmi.iter_mut() {
                    fmi_ok(&what, Common::set_real(i, &vr, &x));
                }
                fmi_ok(&what, master.set_real(&vr, &x));
            }
            ScalarVariableElement::Integer(n) => {
                let x = [n.start.unwrap_or_else(|| panic!("{what}: no start"))];
                for i in fmi.iter_mut() {
                    fmi_ok(&what, Common::set_integer(i, &vr, &x));
                }
                fmi_ok(&what, master.set_integer(&vr, &x));
            }
            ScalarVariableElement::Boolean(b) => {
                let x = b.start.unwrap_or_else(|| panic!("{what}: no start"));
                for i in fmi.iter_mut() {
                    fmi_ok(&what, Common::set_boolean(i, &vr, &[x as i32]));
                }
                fmi_ok(&what, master.set_boolean(&vr, &[x]));
            }
            // the fmi crate's schema keeps no String/Enumeration start value: leave the FMU's
            ScalarVariableElement::String | ScalarVariableElement::Enumeration => {}
        }
    }
}

/// Declared start values (those the `fmi` schema keeps: Real, Integer, Boolean) against what
/// the instance reports in initialization mode. Returns mismatches.
fn check_start_values(
    id: &str,
    vars: &[ScalarVariable],
    inst: &mut InstanceCS,
    checked: &mut usize,
) -> Vec<String> {
    let mut bad = Vec::new();
    for sv in vars {
        if sv.initial == Some(Initial::Calculated) {
            continue;
        }
        let vr = [sv.value_reference];
        let got = match &sv.elem {
            ScalarVariableElement::Real(r) => r.start.map(|s| {
                let mut x = [0.0];
                Common::get_real(inst, &vr, &mut x).map(|_| {
                    (
                        x[0].to_bits() == s.to_bits(),
                        format!("{:?} vs {s:?}", x[0]),
                    )
                })
            }),
            ScalarVariableElement::Integer(n) => n.start.map(|s| {
                let mut x = [0];
                Common::get_integer(inst, &vr, &mut x)
                    .map(|_| (x[0] == s, format!("{} vs {s}", x[0])))
            }),
            ScalarVariableElement::Boolean(b) => b.start.map(|s| {
                let mut x = [0];
                Common::get_boolean(inst, &vr, &mut x)
                    .map(|_| (x[0] == s as i32, format!("{} vs {s}", x[0])))
            }),
            ScalarVariableElement::String | ScalarVariableElement::Enumeration => None,
        };
        match got {
            None => {}
            Some(Ok((true, _))) => *checked += 1,
            Some(Ok((false, m))) => bad.push(format!("{id}.{}: read {m} (declared)", sv.name)),
            Some(Err(e)) => bad.push(format!("{id}.{}: get failed: {e}", sv.name)),
        }
    }
    bad
}

/// Both parsers read the same variables (name, value reference, causality, type, Real start).
fn compare_parsers(id: &str, vars: &[ScalarVariable], lib: &FmuLibrary) -> Vec<String> {
    let md = lib.model_description();
    let mut bad = Vec::new();
    if md.variables.len() != vars.len() {
        bad.push(format!(
            "{id}: fmi schema has {} variables, modeldesc {}",
            vars.len(),
            md.variables.len()
        ));
    }
    for (a, b) in vars.iter().zip(&md.variables) {
        let causality = format!("{:?}", b.causality);
        let b_ty = format!("{:?}", b.kind.var_type());
        let a_ty = match ty(a) {
            Ty::Enumeration => "Integer".to_string(),
            t => format!("{t:?}"),
        };
        if a.name != b.name
            || a.value_reference != b.value_reference
            || format!("{:?}", a.causality) != causality
            || a_ty != b_ty
        {
            bad.push(format!(
                "{id}: fmi schema {} vr {} {:?} {a_ty} vs modeldesc {} vr {} {causality} {b_ty}",
                a.name, a.value_reference, a.causality, b.name, b.value_reference
            ));
        }
        if let (ScalarVariableElement::Real(r), modeldesc::VarKind::Real { start, .. }) =
            (&a.elem, &b.kind)
        {
            if r.start.map(f64::to_bits) != start.map(f64::to_bits) {
                bad.push(format!(
                    "{id}.{}: start {:?} (fmi schema) vs {start:?} (modeldesc)",
                    a.name, r.start
                ));
            }
        }
    }
    bad
}

/// Figures of one FMU's run, printed and summarised.
struct Figures {
    id: String,
    instances: usize,
    steps: usize,
    outputs: usize,
    starts_checked: usize,
    compared_values: u64,
    max_abs_diff: f64,
    state_len: usize,
    state_bytes: StateBytes,
}

/// How the state bytes serialized through the two importers at the same point compare.
#[derive(Debug, PartialEq)]
enum StateBytes {
    Equal,
    /// Equal once each importer's unpack directory (with the one-byte length prefix before
    /// it, as postcard writes a short string) is removed: the FMU stores its resource path.
    EqualUpToUnpackDir,
    Different,
    NotSerialized,
}

/// Remove every occurrence of `dir` and the byte before it.
/// The body of a serialized state (`fmi2_export::instance::serialize_snapshot`): what follows
/// magic, format, GUID, body length and SHA-256. The checksum covers the unpack directory the
/// body names, so two importers' states are compared body to body.
fn state_body(bytes: &[u8]) -> &[u8] {
    let glen = bytes
        .get(12..16)
        .map_or(0, |b| u32::from_le_bytes([b[0], b[1], b[2], b[3]]) as usize);
    bytes.get(16 + glen + 40..).unwrap_or(bytes)
}

fn without_dir(bytes: &[u8], dir: &[u8]) -> Vec<u8> {
    let mut out = Vec::with_capacity(bytes.len());
    let mut i = 0;
    while i < bytes.len() {
        if !dir.is_empty() && bytes[i..].starts_with(dir) {
            out.pop();
            i += dir.len();
        } else {
            out.push(bytes[i]);
            i += 1;
        }
    }
    out
}

fn step_master(id: &str, m: &mut FmuSlave, t: f64, h: f64) {
    match m.do_step(t, h) {
        Ok(StepOutcome::Complete) => {}
        Ok(StepOutcome::Discard | StepOutcome::Terminated { .. }) => {
            panic!("{id}: master importer: fmi2DoStep discarded at t = {t}")
        }
        Err(e) => panic!("{id}: master importer: {e}"),
    }
}

fn step_fmi(id: &str, k: usize, i: &InstanceCS, t: f64, h: f64) {
    if let Err(e) = CoSimulation::do_step(i, t, h, true) {
        panic!("{id}: fmi crate, instance {k}: fmi2DoStep(t = {t}, h = {h}): {e}");
    }
}

fn cross_check(path: &Path, max_steps: Option<usize>) -> Figures {
    let import: Fmi2Import = fmi::import::from_path(path)
        .unwrap_or_else(|e| panic!("{}: fmi crate cannot import it: {e}", path.display()));
    let md = import.model_description();
    let cs = md
        .co_simulation
        .as_ref()
        .unwrap_or_else(|| panic!("{}: no <CoSimulation> (fmi schema)", path.display()));
    let id = cs.model_identifier.clone();
    let vars = &md.model_variables.variables;

    let lib = FmuLibrary::load(path).unwrap_or_else(|e| panic!("master importer: {e}"));
    assert_eq!(
        md.guid,
        lib.model_description().guid,
        "{id}: the two parsers read different GUIDs"
    );
    let bad = compare_parsers(&id, vars, &lib);
    assert!(bad.is_empty(), "parsers disagree:\n{}", bad.join("\n"));

    let n_inst = if id == "sahc_cylinder" { 9 } else { 2 };
    // Same instance name for the master's instance and the fmi crate's first one, so their
    // serialized states can be compared byte for byte.
    let name = |k: usize| format!("{id}_{}", k + 1);
    // The master first: when instantiation fails, its error carries the FMU's message, which
    // the fmi crate drops (it returns a bare `Error::Instantiation`).
    let mut master = lib
        .instantiate(&name(0))
        .unwrap_or_else(|e| panic!("master importer: {e}"));
    let mut fmi_inst: Vec<InstanceCS> = (0..n_inst)
        .map(|k| {
            import
                .instantiate_cs(&name(k), false, false)
                .unwrap_or_else(|e| panic!("{id}: fmi crate: instantiate_cs({}): {e}", name(k)))
        })
        .collect();

    let de = md.default_experiment.as_ref();
    let t0 = de.and_then(|d| d.start_time).unwrap_or(0.0);
    let stop = de.and_then(|d| d.stop_time);
    let (h, n_default) = match (de.and_then(|d| d.step_size), stop) {
        (Some(h), Some(stop)) => (h, ((stop - t0) / h).round() as usize),
        (Some(h), None) => (h, 200),
        (None, Some(stop)) => ((stop - t0) / 200.0, 200),
        (None, None) => (0.01, 200),
    };
    let n_steps = max_steps.map_or(n_default, |m| m.min(n_default));
    // the stop time given to fmi2SetupExperiment: the end of the steps actually run
    let stop_run = t0 + n_steps as f64 * h;
    let stop_arg = stop.map(|s| s.max(stop_run));

    for (k, i) in fmi_inst.iter_mut().enumerate() {
        let what = format!("{id}: fmi crate, instance {k}");
        fmi_ok(&what, Common::setup_experiment(i, None, t0, stop_arg));
        fmi_ok(&what, Common::enter_initialization_mode(i));
    }
    fmi_ok("master: setup", master.setup(t0, stop_arg));
    fmi_ok("master: enter init", master.enter_initialization());

    let mut starts_checked = 0;
    for i in fmi_inst.iter_mut() {
        let bad = check_start_values(&id, vars, i, &mut starts_checked);
        assert!(
            bad.is_empty(),
            "start values read through the fmi crate differ from the declared ones:\n{}",
            bad.join("\n")
        );
    }
    set_inputs_to_start(&id, vars, &mut fmi_inst, &mut master);

    // Everything readable in initialization mode, through both importers.
    let all = Vrs::of(vars.iter());
    let ref_init = fmi_ok("master: read all (init)", read_master(&mut master, &all));
    for (k, i) in fmi_inst.iter_mut().enumerate() {
        let got = fmi_ok("fmi: read all (init)", read_fmi(i, &all));
        if let (Some(m), _) = compare(&all, &got, &ref_init) {
            panic!("{id}: initialization mode, fmi instance {k} vs master: {m}");
        }
    }

    for i in fmi_inst.iter_mut() {
        fmi_ok("fmi: exit init", Common::exit_initialization_mode(i));
    }
    fmi_ok("master: exit init", master.exit_initialization());

    let outs = Vrs::of(vars.iter().filter(|v| v.causality == Causality::Output));
    let n_out = outs.real.len() + outs.int.len() + outs.bool.len() + outs.string.len();
    assert!(n_out > 0, "{id}: no outputs");
    let mut compared: u64 = 0;
    let mut max_abs = 0.0f64;
    let mut check_step = |step: usize, fmi_inst: &mut [InstanceCS], master: &mut FmuSlave| {
        let r = fmi_ok("master: read outputs", read_master(master, &outs));
        for (k, i) in fmi_inst.iter_mut().enumerate() {
            let got = fmi_ok("fmi: read outputs", read_fmi(i, &outs));
            let (m, d) = compare(&outs, &got, &r);
            max_abs = max_abs.max(d);
            if let Some(m) = m {
                panic!("{id}: after step {step}, fmi instance {k} vs master: {m}");
            }
            compared += n_out as u64;
        }
        r
    };
    check_step(0, &mut fmi_inst, &mut master);

    let can_state = cs.can_get_and_set_fmu_state == Some(true);
    let can_ser = can_state && cs.can_serialize_fmu_state == Some(true);
    let n_save = n_steps / 2;
    let mut saved: Option<FmuState> = None;
    let mut fmi_bytes = Vec::new();
    let mut master_bytes = Vec::new();
    let mut replay_ref: Vec<Sample> = Vec::new();

    for n in 0..n_steps {
        if n == n_save && can_state {
            let st = fmi_ok("fmi: get_fmu_state", fmi_inst[0].get_fmu_state());
            if can_ser {
                fmi_bytes = fmi_ok("fmi: serialize", fmi_inst[0].serialize_fmu_state(&st));
                let h_m = fmi_ok("master: save_state", master.save_state());
                master_bytes = fmi_ok("master: serialize", master.serialize_state(h_m));
                fmi_ok("master: release_state", master.release_state(h_m));
            }
            saved = Some(st);
        }
        let t = t0 + n as f64 * h; // integer step count: t0 + n*h, never t += h
        step_master(&id, &mut master, t, h);
        for (k, i) in fmi_inst.iter().enumerate() {
            step_fmi(&id, k, i, t, h);
        }
        let r = check_step(n + 1, &mut fmi_inst, &mut master);
        if saved.is_some() && replay_ref.len() < REPLAY_STEPS {
            replay_ref.push(r);
        }
    }

    // State restore through the fmi crate: the same instance goes back and replays.
    let at = |j: usize| t0 + (n_save + j) as f64 * h;
    if let Some(st) = &saved {
        fmi_ok("fmi: set_fmu_state", fmi_inst[0].set_fmu_state(st).ok());
        replay(
            &id,
            "fmi set_fmu_state",
            &mut fmi_inst[0],
            &outs,
            &replay_ref,
            &at,
            h,
        );
    }
    if can_ser {
        // Bytes serialized by the fmi crate, deserialized into another fmi instance.
        let st = fmi_ok(
            "fmi: deserialize",
            fmi_inst[1].deserialize_fmu_state(&fmi_bytes),
        );
        fmi_ok(
            "fmi: set_fmu_state (deserialized)",
            fmi_inst[1].set_fmu_state(&st).ok(),
        );
        replay(
            &id,
            "fmi serialize -> fmi deserialize",
            &mut fmi_inst[1],
            &outs,
            &replay_ref,
            &at,
            h,
        );
        // The master's bytes into an fmi instance, and the fmi crate's into the master.
        let st = fmi_ok(
            "fmi: deserialize master bytes",
            fmi_inst[1].deserialize_fmu_state(&master_bytes),
        );
        fmi_ok(
            "fmi: set_fmu_state (master bytes)",
            fmi_inst[1].set_fmu_state(&st).ok(),
        );
        replay(
            &id,
            "master serialize -> fmi deserialize",
            &mut fmi_inst[1],
            &outs,
            &replay_ref,
            &at,
            h,
        );
        let h_m = fmi_ok(
            "master: deserialize fmi bytes",
            master.deserialize_state(&fmi_bytes),
        );
        fmi_ok("master: restore_state", master.restore_state(h_m));
        for (n, want) in replay_ref.iter().enumerate() {
            step_master(&id, &mut master, at(n), h);
            let got = fmi_ok("master: read outputs", read_master(&mut master, &outs));
            if let (Some(m), _) = compare(&outs, &got, want) {
                panic!(
                    "{id}: fmi serialize -> master deserialize, replay step {}: {m}",
                    n + 1
                );
            }
        }
    }

    for i in fmi_inst.iter_mut() {
        fmi_ok("fmi: terminate", Common::terminate(i));
    }
    fmi_ok("master: terminate", master.terminate());

    let state_bytes = if !can_ser {
        StateBytes::NotSerialized
    } else if fmi_bytes == master_bytes {
        StateBytes::Equal
    } else if without_dir(
        state_body(&fmi_bytes),
        import.archive_path().as_os_str().as_encoded_bytes(),
    ) == without_dir(
        state_body(&master_bytes),
        lib.root().as_os_str().as_encoded_bytes(),
    ) {
        StateBytes::EqualUpToUnpackDir
    } else {
        StateBytes::Different
    };
    assert_ne!(
        state_bytes,
        StateBytes::Different,
        "{id}: the same state serialized through the two importers differs beyond the unpack directory"
    );
    Figures {
        id,
        instances: n_inst,
        steps: n_steps,
        outputs: n_out,
        starts_checked,
        compared_values: compared,
        max_abs_diff: max_abs,
        state_len: fmi_bytes.len(),
        state_bytes,
    }
}

/// Replay `want.len()` steps from communication point `at(0)` on `inst` and compare outputs bit for bit.
fn replay(
    id: &str,
    how: &str,
    inst: &mut InstanceCS,
    outs: &Vrs,
    want: &[Sample],
    at: &dyn Fn(usize) -> f64,
    h: f64,
) {
    for (n, w) in want.iter().enumerate() {
        step_fmi(id, 0, inst, at(n), h);
        let got = fmi_ok("fmi: read outputs (replay)", read_fmi(inst, outs));
        if let (Some(m), _) = compare(outs, &got, w) {
            panic!("{id}: {how}, replay step {}: {m}", n + 1);
        }
    }
}

#[test]
fn every_fmu_through_the_fmi_crate_matches_the_master_importer_bit_for_bit() {
    let fmus = Workspace::load().require_fmus();
    let max_steps = std::env::var("FMI_CRATE_MAX_STEPS")
        .ok()
        .map(|s| s.parse().expect("FMI_CRATE_MAX_STEPS: a step count"));
    let mut failed = Vec::new();
    let mut max_abs = 0.0f64;
    for f in &fmus {
        let t = std::time::Instant::now();
        // one FMU failing must not hide the others' results
        let fig = match std::panic::catch_unwind(|| cross_check(f, max_steps)) {
            Ok(fig) => fig,
            Err(e) => {
                let msg = e
                    .downcast_ref::<String>()
                    .cloned()
                    .or_else(|| e.downcast_ref::<&str>().map(|s| s.to_string()))
                    .unwrap_or_default();
                eprintln!("{}: FAILED: {msg}", f.display());
                failed.push(format!("{}: {msg}", f.display()));
                continue;
            }
        };
        eprintln!(
            "{:<22} {} fmi-crate instances x {} steps, {} outputs, {} start values checked, \
             {} values compared, max |diff| {:e}, state {} B (fmi vs master bytes: {:?}), {:.1} s",
            fig.id,
            fig.instances,
            fig.steps,
            fig.outputs,
            fig.starts_checked,
            fig.compared_values,
            fig.max_abs_diff,
            fig.state_len,
            fig.state_bytes,
            t.elapsed().as_secs_f64()
        );
        max_abs = max_abs.max(fig.max_abs_diff);
    }
    assert!(
        failed.is_empty(),
        "{} of {} FMUs failed the fmi-crate cross-check:\n{}",
        failed.len(),
        fmus.len(),
        failed.join("\n")
    );
    assert_eq!(max_abs, 0.0);
}

/// A wrong GUID must fail instantiation in both importers. The `fmi` crate gives no detail
/// (`Error::Instantiation`, the FMU's log message goes to the `log` facade with the instance
/// environment dropped); the master's error carries the FMU's message.
#[test]
fn wrong_guid_fails_in_both_importers() {
    let fmus = Workspace::load().require_fmus();
    let path = &fmus[0];
    let bytes = std::fs::read(path).expect("read fmu");
    let mut zin = zip::ZipArchive::new(std::io::Cursor::new(bytes)).expect("zip");
    let mut out = zip::ZipWriter::new(std::io::Cursor::new(Vec::new()));
    let opts = zip::write::SimpleFileOptions::default()
        .compression_method(zip::CompressionMethod::Stored)
        .unix_permissions(0o755);
    let mut guid = String::new();
    for i in 0..zin.len() {
        let mut e = zin.by_index(i).expect("entry");
        if e.is_dir() {
            continue;
        }
        let name = e.name().to_string();
        let mut data = Vec::new();
        e.read_to_end(&mut data).expect("entry data");
        if name == "modelDescription.xml" {
            let xml = String::from_utf8(data).expect("utf-8");
            let start = xml.find("guid=\"").expect("guid attribute") + 6;
            let end = start + xml[start..].find('"').expect("guid end");
            guid = xml[start..end].to_string();
            data = format!("{}{{wrong-guid}}{}", &xml[..start], &xml[end..]).into_bytes();
        }
        out.start_file(name, opts).expect("zip entry");
        out.write_all(&data).expect("zip write");
    }
    let data = out.finish().expect("zip finish").into_inner();

    let import: Fmi2Import =
        fmi::import::new(std::io::Cursor::new(data.clone())).expect("fmi crate import");
    assert_eq!(import.model_description().guid, "{wrong-guid}");
    let e = import
        .instantiate_cs("x", false, true)
        .expect_err("fmi crate instantiated an FMU with a wrong GUID");
    eprintln!("fmi crate:   {e}");
    assert!(matches!(e, fmi::Error::Instantiation), "{e}");

    let p = std::env::temp_dir().join(format!("fmi_crate_wrong_guid_{}.fmu", std::process::id()));
    std::fs::write(&p, &data).expect("write fmu");
    let lib = FmuLibrary::load(&p).expect("master load");
    let _ = std::fs::remove_file(&p);
    let e = lib
        .instantiate("x")
        .err()
        .expect("master instantiated an FMU with a wrong GUID")
        .to_string();
    eprintln!("master:      {e}");
    assert!(e.contains("{wrong-guid}") || e.contains(&guid), "{e}");
}
