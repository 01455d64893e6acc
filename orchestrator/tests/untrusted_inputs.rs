//! `sahc-master` on hostile inputs: every one ends with exit 0 (harmless) or exit 2 / 3 and a
//! message naming the file or instance; none with a signal, a hang or anything left in
//! `$TMPDIR`. Each run gets a private, empty `$TMPDIR`, checked empty afterwards.

mod common;

use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use std::time::{Duration, Instant};

struct Env {
    dir: tempfile::TempDir,
    tmp: PathBuf,
}

impl Env {
    fn new() -> Env {
        let dir = tempfile::tempdir().unwrap();
        let tmp = dir.path().join("tmpdir");
        std::fs::create_dir(&tmp).unwrap();
        common::build_ctest_fmu(dir.path());
        Env { dir, tmp }
    }
    fn path(&self, name: &str) -> PathBuf {
        self.dir.path().join(name)
    }
    fn master(&self) -> Command {
        let mut c = Command::new(env!("CARGO_BIN_EXE_sahc-master"));
        c.env("TMPDIR", &self.tmp).env_remove("SAHC_FMU_DIR");
        c
    }
    /// Run to completion within `secs`, then check that `$TMPDIR` is empty.
    fn run(&self, c: &mut Command, secs: u64) -> Output {
        let mut child = c
            .stdout(std::process::Stdio::piped())
            .stderr(std::process::Stdio::piped())
            .spawn()
            .unwrap();
        let t0 = Instant::now();
        loop {
            if child.try_wait().unwrap().is_some() {
                break;
            }
            if t0.elapsed() > Duration::from_secs(secs) {
                let _ = child.kill();
                panic!("sahc-master hung for more than {secs} s");
            }
            std::thread::sleep(Duration::from_millis(20));
        }
        let o = child.wait_with_output().unwrap();
        self.assert_tmp_empty();
        o
    }
    fn assert_tmp_empty(&self) {
        let left: Vec<_> = std::fs::read_dir(&self.tmp)
            .unwrap()
            .map(|e| e.unwrap().file_name())
            .collect();
        assert!(left.is_empty(), "left in $TMPDIR: {left:?}");
    }
    fn chain_osp(&self) -> PathBuf {
        common::write_chain_osp(self.dir.path(), 3, 0.01)
    }
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// Exit code `code` (never a signal) and a message containing every needle.
fn expect(o: &Output, code: i32, needles: &[&str]) {
    let e = stderr(o);
    assert_eq!(o.status.code(), Some(code), "status {:?}: {e}", o.status);
    for n in needles {
        assert!(e.contains(n), "message lacks {n:?}: {e}");
    }
}

const SSD_HEAD: &str = r#"<?xml version="1.0" encoding="UTF-8"?>
<ssd:SystemStructureDescription xmlns:ssd="http://ssp-standard.org/SSP1/SystemStructureDescription" xmlns:ssc="http://ssp-standard.org/SSP1/SystemStructureCommon" version="1.0" name="t">
"#;

fn ssd_with_source(src: &str, annotation: &str) -> String {
    format!(
        r#"{SSD_HEAD}  <ssd:System name="s">
    <ssd:Elements>
      <ssd:Component name="c1" source="{src}"/>
    </ssd:Elements>
    <ssd:Annotations><ssc:Annotation type="com.sahc.cosim"><sahc:CoSimulation xmlns:sahc="urn:sahc-cosim:ssp-annotation:1" baseStepSize="0.01"/></ssc:Annotation></ssd:Annotations>
  </ssd:System>
  <ssd:DefaultExperiment startTime="0" stopTime="0.1"/>{annotation}
</ssd:SystemStructureDescription>
"#
    )
}

/// An `.ssp` holding `members` (name, bytes), deflated.
fn write_zip(p: &Path, members: &[(&str, &[u8])]) {
    let mut z = zip::ZipWriter::new(std::fs::File::create(p).unwrap());
    let o = zip::write::SimpleFileOptions::default()
        .compression_method(zip::CompressionMethod::Deflated)
        .large_file(true);
    for (n, d) in members {
        z.start_file(*n, o).unwrap();
        z.write_all(d).unwrap();
    }
    z.finish().unwrap();
}

fn good_ssp(env: &Env) -> PathBuf {
    let fmu = std::fs::read(env.path("ctest.fmu")).unwrap();
    let p = env.path("good.ssp");
    write_zip(
        &p,
        &[
            (
                "SystemStructure.ssd",
                ssd_with_source("resources/ctest.fmu", "").as_bytes(),
            ),
            ("resources/ctest.fmu", &fmu),
        ],
    );
    p
}

#[test]
fn ssp_run_unpacks_privately_and_leaves_nothing_in_tmpdir() {
    let env = Env::new();
    let ssp = good_ssp(&env);
    let out = env.path("r.csv");
    let o = env.run(
        env.master()
            .arg("run")
            .arg(&ssp)
            .arg("--quiet")
            .arg("--output")
            .arg(&out),
        60,
    );
    expect(&o, 0, &[]);
    assert!(out.is_file());
}

#[test]
fn scratch_directory_is_mode_0700_and_owned_by_the_user() {
    use std::os::unix::fs::MetadataExt;
    let d = orchestrator::scratch::dir().unwrap();
    let m = std::fs::metadata(&d).unwrap();
    assert_eq!(m.mode() & 0o777, 0o700, "{}", d.display());
    // Created by this process: same owner as a file this process creates.
    let f = tempfile::NamedTempFile::new().unwrap();
    assert_eq!(m.uid(), std::fs::metadata(f.path()).unwrap().uid());
    orchestrator::scratch::remove_all();
    assert!(!d.exists(), "remove_all left {}", d.display());
    orchestrator::scratch::reopen();
}

#[test]
fn sigint_sigterm_sighup_remove_the_unpack_dir_and_the_temporary_csv() {
    let env = Env::new();
    let ssp = good_ssp(&env);
    for sig in ["INT", "TERM", "HUP"] {
        let out = env.path(&format!("long-{sig}.csv"));
        let mut child = env
            .master()
            .arg("run")
            .arg(&ssp)
            .args([
                "--stop",
                "1e6",
                "--step",
                "0.001",
                "--record-every",
                "1000",
                "--quiet",
                "--output",
            ])
            .arg(&out)
            .stderr(std::process::Stdio::piped())
            .spawn()
            .unwrap();
        // Wait until it has unpacked and started writing.
        let t0 = Instant::now();
        let hidden = |d: &Path| {
            std::fs::read_dir(d)
                .unwrap()
                .filter_map(|e| e.ok())
                .filter(|e| e.file_name().to_string_lossy().starts_with(".long-"))
                .count()
        };
        while (std::fs::read_dir(&env.tmp).unwrap().count() == 0 || hidden(env.dir.path()) == 0)
            && t0.elapsed() < Duration::from_secs(60)
        {
            std::thread::sleep(Duration::from_millis(20));
        }
        assert!(hidden(env.dir.path()) > 0, "no temporary CSV appeared");
        let st = Command::new("kill")
            .arg(format!("-{sig}"))
            .arg(child.id().to_string())
            .status()
            .unwrap();
        assert!(st.success());
        let t1 = Instant::now();
        let status = loop {
            if let Some(s) = child.try_wait().unwrap() {
                break s;
            }
            assert!(
                t1.elapsed() < Duration::from_secs(30),
                "SIG{sig} did not end the run"
            );
            std::thread::sleep(Duration::from_millis(20));
        };
        assert!(!status.success(), "SIG{sig}: {status:?}");
        env.assert_tmp_empty();
        assert_eq!(hidden(env.dir.path()), 0, "SIG{sig} left the temporary CSV");
        assert!(!out.exists(), "SIG{sig}: a half-written result appeared");
    }
}

#[test]
fn ssp_fmu_outside_the_archive_is_refused_unless_allowed() {
    let env = Env::new();
    let abs = env.path("ctest.fmu");
    for src in [
        abs.display().to_string(),
        "../ctest.fmu".to_string(),
        "../../ctest.fmu".into(),
    ] {
        let p = env.path("escape.ssp");
        write_zip(
            &p,
            &[("SystemStructure.ssd", ssd_with_source(&src, "").as_bytes())],
        );
        let o = env.run(
            env.master()
                .arg("run")
                .arg(&p)
                .arg("--quiet")
                .arg("--output")
                .arg(env.path("e.csv")),
            60,
        );
        expect(
            &o,
            2,
            &["escape.ssp", "component c1", "member of the archive"],
        );
    }
    let p = env.path("escape.ssp");
    write_zip(
        &p,
        &[(
            "SystemStructure.ssd",
            ssd_with_source(&abs.display().to_string(), "").as_bytes(),
        )],
    );
    let o = env.run(
        env.master()
            .arg("run")
            .arg(&p)
            .args(["--allow-external-fmus", "--quiet", "--output"])
            .arg(env.path("e.csv")),
        60,
    );
    expect(&o, 0, &[]);
}

#[test]
fn fmu_that_inflates_far_beyond_its_size_is_refused() {
    let env = Env::new();
    // 96 MiB of zeros: about 100 kB deflated.
    let zeros = vec![0u8; 96 << 20];
    let md = std::fs::read(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures/ctest_modelDescription.xml"),
    )
    .unwrap();
    let bomb = env.path("ctest.fmu");
    write_zip(
        &bomb,
        &[
            ("modelDescription.xml", &md),
            ("resources/zeros.bin", &zeros),
        ],
    );
    let sys = env.chain_osp();
    let o = env.run(
        env.master()
            .arg("run")
            .arg(&sys)
            .arg("--quiet")
            .arg("--output")
            .arg(env.path("b.csv")),
        120,
    );
    expect(&o, 2, &["ctest.fmu", "resources/zeros.bin", "inflates"]);
    // With the ratio raised, the total size limit (64 MiB by default) refuses it.
    let o = env.run(
        env.master()
            .arg("run")
            .arg(&sys)
            .args(["--archive-limits", "ratio=100000", "--quiet", "--output"])
            .arg(env.path("b.csv")),
        120,
    );
    expect(&o, 2, &["ctest.fmu", "more than 67108864 bytes"]);
}

#[test]
fn archive_with_too_many_members_is_refused() {
    let env = Env::new();
    let mut members: Vec<(String, Vec<u8>)> = vec![(
        "SystemStructure.ssd".into(),
        ssd_with_source("resources/ctest.fmu", "").into_bytes(),
    )];
    for i in 0..5000 {
        members.push((format!("junk/{i}"), Vec::new()));
    }
    let refs: Vec<(&str, &[u8])> = members
        .iter()
        .map(|(n, d)| (n.as_str(), d.as_slice()))
        .collect();
    let p = env.path("many.ssp");
    write_zip(&p, &refs);
    let o = env.run(
        env.master()
            .arg("run")
            .arg(&p)
            .arg("--quiet")
            .arg("--output")
            .arg(env.path("m.csv")),
        60,
    );
    expect(&o, 2, &["many.ssp", "5001 members"]);
}

#[test]
fn deeply_nested_annotations_are_refused_not_a_stack_overflow() {
    let env = Env::new();
    let depth = 1_000_000;
    let deep = format!(
        "\n  <ssd:Annotations><ssc:Annotation type=\"x\">{}{}</ssc:Annotation></ssd:Annotations>",
        "<a>".repeat(depth),
        "</a>".repeat(depth)
    );
    let p = env.path("deep.ssd");
    std::fs::write(&p, ssd_with_source("ctest.fmu", &deep)).unwrap();
    let o = env.run(
        env.master()
            .arg("run")
            .arg(&p)
            .arg("--quiet")
            .arg("--output")
            .arg(env.path("d.csv")),
        60,
    );
    expect(&o, 2, &["deep.ssd", "nested more than 256"]);

    // The same in a vendor annotation of an FMU's modelDescription.xml.
    let md = std::fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures/ctest_modelDescription.xml"),
    )
    .unwrap();
    let md = md.replacen(
        "<ModelVariables>",
        &format!(
            "<VendorAnnotations><Tool name=\"x\">{}{}</Tool></VendorAnnotations>\n  <ModelVariables>",
            "<a>".repeat(depth),
            "</a>".repeat(depth)
        ),
        1,
    );
    common::build_ctest_fmu_with(env.dir.path(), "ctest.fmu", &md);
    let sys = env.chain_osp();
    // The repeated tags deflate about 1000:1: refused by the ratio limit by default ...
    let o = env.run(
        env.master()
            .arg("run")
            .arg(&sys)
            .arg("--quiet")
            .arg("--output")
            .arg(env.path("d.csv")),
        60,
    );
    expect(&o, 2, &["ctest.fmu", "modelDescription.xml"]);
    // ... and by the depth limit once the ratio is allowed.
    let o = env.run(
        env.master()
            .arg("run")
            .arg(&sys)
            .args(["--archive-limits", "ratio=100000", "--quiet", "--output"])
            .arg(env.path("d.csv")),
        60,
    );
    expect(&o, 2, &["ctest.fmu", "nested more than 256"]);
}

#[test]
fn fifo_and_device_inputs_are_refused_without_blocking() {
    let env = Env::new();
    let sys = env.chain_osp();
    let fifo = env.path("ck.fifo");
    let st = Command::new("mkfifo").arg(&fifo).status().unwrap();
    assert!(st.success());
    let o = env.run(
        env.master()
            .arg("run")
            .arg(&sys)
            .args(["--stop", "0.1", "--quiet", "--restart"])
            .arg(&fifo)
            .arg("--output")
            .arg(env.path("f.csv")),
        30,
    );
    expect(&o, 2, &["ck.fifo", "not a regular file"]);
    let o = env.run(
        env.master()
            .arg("run")
            .arg(&sys)
            .args([
                "--stop",
                "0.1",
                "--quiet",
                "--restart",
                "/dev/zero",
                "--output",
            ])
            .arg(env.path("f.csv")),
        30,
    );
    expect(&o, 2, &["/dev/zero", "not a regular file"]);
    let fifo_ssd = env.path("sys.ssd");
    Command::new("mkfifo").arg(&fifo_ssd).status().unwrap();
    let o = env.run(
        env.master()
            .arg("run")
            .arg(&fifo_ssd)
            .arg("--quiet")
            .arg("--output")
            .arg(env.path("f.csv")),
        30,
    );
    expect(&o, 2, &["sys.ssd", "not a regular file"]);
}

fn write_checkpoint(env: &Env, sys: &Path) -> PathBuf {
    let ck = env.path("ck.bin");
    let o = env.run(
        env.master()
            .arg("run")
            .arg(sys)
            .args([
                "--stop",
                "1",
                "--checkpoint-at",
                "0.5",
                "--quiet",
                "--checkpoint-file",
            ])
            .arg(&ck)
            .arg("--output")
            .arg(env.path("full.csv")),
        60,
    );
    expect(&o, 0, &[]);
    ck
}

fn restart(env: &Env, sys: &Path, ck: &Path, stop: &str) -> Output {
    env.run(
        env.master()
            .arg("run")
            .arg(sys)
            .args(["--stop", stop, "--quiet", "--restart"])
            .arg(ck)
            .arg("--output")
            .arg(env.path("part.csv")),
        60,
    )
}

#[test]
fn checkpoint_with_any_single_flipped_byte_is_refused() {
    let env = Env::new();
    let sys = env.chain_osp();
    let ck = write_checkpoint(&env, &sys);
    let good = std::fs::read(&ck).unwrap();
    expect(&restart(&env, &sys, &ck, "1"), 0, &[]);
    let bad = env.path("flipped.bin");
    for i in 0..good.len() {
        let mut b = good.clone();
        b[i] ^= 0x20;
        std::fs::write(&bad, &b).unwrap();
        let o = restart(&env, &sys, &bad, "1");
        assert_eq!(
            o.status.code(),
            Some(2),
            "byte {i} of {}: {}",
            good.len(),
            stderr(&o)
        );
        assert!(
            stderr(&o).contains("flipped.bin"),
            "byte {i}: {}",
            stderr(&o)
        );
    }
}

/// The checkpoint body re-sealed with its step count replaced (a crafted file whose checksum
/// is right). The body starts with the format tag (length byte + 24 bytes), then `n` as a
/// postcard varint.
fn with_step_count(good: &[u8], n: u64) -> Vec<u8> {
    let body = orchestrator::checkpoint::open(good).unwrap();
    let tag = body[0] as usize + 1;
    let mut i = tag;
    while body[i] & 0x80 != 0 {
        i += 1;
    }
    let mut v = Vec::new();
    let mut x = n;
    loop {
        let b = (x & 0x7f) as u8;
        x >>= 7;
        if x == 0 {
            v.push(b);
            break;
        }
        v.push(b | 0x80);
    }
    let mut nb = body[..tag].to_vec();
    nb.extend_from_slice(&v);
    nb.extend_from_slice(&body[i + 1..]);
    orchestrator::checkpoint::seal(&nb)
}

#[test]
fn checkpoint_step_count_is_checked_against_fmu_time_and_stop() {
    let env = Env::new();
    let sys = env.chain_osp();
    let ck = write_checkpoint(&env, &sys);
    let good = std::fs::read(&ck).unwrap();
    // Unchanged step count, re-sealed: accepted (the crafting itself is right).
    let same = env.path("same.bin");
    std::fs::write(&same, with_step_count(&good, 50)).unwrap();
    expect(&restart(&env, &sys, &same, "1"), 0, &[]);
    let huge = env.path("huge.bin");
    std::fs::write(&huge, with_step_count(&good, u64::MAX)).unwrap();
    expect(
        &restart(&env, &sys, &huge, "1"),
        2,
        &["huge.bin", "not a reachable"],
    );
    let off = env.path("off.bin");
    std::fs::write(&off, with_step_count(&good, 10)).unwrap();
    expect(
        &restart(&env, &sys, &off, "1"),
        2,
        &["off.bin", "instance c1", "t = 0.5"],
    );
    // A checkpoint at 0.5 s for a run that stops at 0.2 s.
    expect(
        &restart(&env, &sys, &ck, "0.2"),
        2,
        &["ck.bin", "beyond the stop time"],
    );
}

#[test]
fn small_cli_refusals_are_exit_2() {
    let env = Env::new();
    let sys = env.chain_osp();
    let before = std::fs::read(&sys).unwrap();
    let o = env.run(
        env.master()
            .arg("run")
            .arg(&sys)
            .args([
                "--stop",
                "0.1",
                "--quiet",
                "--set",
                "c1.u=1e400",
                "--output",
            ])
            .arg(env.path("s.csv")),
        30,
    );
    expect(&o, 2, &["c1.u", "1e400", "range"]);
    let o = env.run(
        env.master()
            .arg("run")
            .arg(&sys)
            .args([
                "--stop",
                "1",
                "--checkpoint-at",
                "5",
                "--quiet",
                "--checkpoint-file",
            ])
            .arg(env.path("c.bin"))
            .arg("--output")
            .arg(env.path("s.csv")),
        30,
    );
    expect(&o, 2, &["--checkpoint-at 5"]);
    let o = env.run(
        env.master()
            .arg("run")
            .arg(&sys)
            .args(["--stop", "0.1", "--quiet", "--output"])
            .arg(&sys),
        30,
    );
    expect(&o, 2, &["input of the run"]);
    assert_eq!(
        std::fs::read(&sys).unwrap(),
        before,
        "the system file was overwritten"
    );
    let o = env.run(
        env.master()
            .arg("run")
            .arg(&sys)
            .args(["--archive-limits", "bytes=lots", "--output"])
            .arg(env.path("s.csv")),
        30,
    );
    expect(&o, 2, &["--archive-limits"]);
}

#[test]
fn second_instance_of_an_only_once_fmu_is_refused() {
    let env = Env::new();
    let md = std::fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures/ctest_modelDescription.xml"),
    )
    .unwrap()
    .replacen(
        "<CoSimulation ",
        "<CoSimulation canBeInstantiatedOnlyOncePerProcess=\"true\" ",
        1,
    );
    common::build_ctest_fmu_with(env.dir.path(), "ctest.fmu", &md);
    let sys = env.chain_osp();
    let o = env.run(
        env.master()
            .arg("run")
            .arg(&sys)
            .args(["--stop", "0.1", "--quiet", "--output"])
            .arg(env.path("o.csv")),
        30,
    );
    expect(&o, 2, &["c2", "canBeInstantiatedOnlyOncePerProcess", "c1"]);
}

fn sweep(env: &Env, sys: &Path, extra_top: &str, cases: &str) -> Output {
    let p = env.path("sw.toml");
    std::fs::write(
        &p,
        format!(
            "system = \"{}\"\nstop = 0.1\n{extra_top}\n{cases}",
            sys.display()
        ),
    )
    .unwrap();
    env.run(env.master().arg("sweep").arg(&p), 60)
}

#[test]
fn sweep_outputs_stay_inside_the_output_dir_and_never_collide() {
    let env = Env::new();
    let sys = env.chain_osp();
    let o = sweep(
        &env,
        &sys,
        "output_dir = \"../elsewhere\"",
        "[[case]]\nname = \"a\"\n",
    );
    expect(&o, 2, &["sw.toml", "output_dir"]);
    let o = sweep(
        &env,
        &sys,
        "",
        "[[case]]\nname = \"a\"\noutput = \"/abs/x.csv\"\n",
    );
    expect(&o, 2, &["case a", "relative path"]);
    let o = sweep(
        &env,
        &sys,
        "",
        "[[case]]\nname = \"a\"\noutput = \"../../x.csv\"\n",
    );
    expect(&o, 2, &["case a", "relative path"]);
    let o = sweep(
        &env,
        &sys,
        "",
        "[[case]]\nname = \"a\"\noutput = \"same.csv\"\n[[case]]\nname = \"b\"\noutput = \"same.csv\"\n",
    );
    expect(&o, 2, &["cases a and b", "same.csv"]);
    // output_dir "." and a case output named after the sweep file: it would be overwritten.
    let o = sweep(
        &env,
        &sys,
        "output_dir = \".\"",
        "[[case]]\nname = \"a\"\noutput = \"sw.toml\"\n",
    );
    expect(&o, 2, &["case a", "input"]);
    assert!(std::fs::read_to_string(env.path("sw.toml"))
        .unwrap()
        .contains("[[case]]"));
    // A harmless sweep still runs.
    let o = sweep(
        &env,
        &sys,
        "",
        "[[case]]\nname = \"a\"\n[[case]]\nname = \"b\"\n",
    );
    expect(&o, 0, &[]);
}

#[test]
fn pack_replaces_a_planted_symlink_instead_of_writing_through_it() {
    let env = Env::new();
    let ssd = env.path("pack.ssd");
    std::fs::write(&ssd, ssd_with_source("ctest.fmu", "")).unwrap();
    let victim = env.path("victim.txt");
    std::fs::write(&victim, "precious").unwrap();
    let out = env.path("out.ssp");
    std::os::unix::fs::symlink(&victim, &out).unwrap();
    let o = env.run(
        env.master().arg("pack").arg(&ssd).arg("--output").arg(&out),
        60,
    );
    expect(&o, 0, &[]);
    assert_eq!(std::fs::read_to_string(&victim).unwrap(), "precious");
    assert!(std::fs::symlink_metadata(&out)
        .unwrap()
        .file_type()
        .is_file());
    let left: Vec<_> = std::fs::read_dir(env.dir.path())
        .unwrap()
        .filter_map(|e| e.ok())
        .filter(|e| e.file_name().to_string_lossy().contains(".tmp"))
        .collect();
    assert!(left.is_empty(), "temporary files left: {left:?}");
}
