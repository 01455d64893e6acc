//! `sahc-master slurm submit|status|wait` and `sahc-master sweep gather` (a module of the
//! `sahc-master` binary).

use super::{bad, Fail};
use anyhow::anyhow;
use clap::Subcommand;
use orchestrator::gather::{self, Incomplete};
use orchestrator::slurm::{self, ArrayOptions, SlurmError};
use orchestrator::sweep;
use std::path::{Path, PathBuf};

/// Exit code of `sweep gather` when cases are missing, failed or torn.
pub const INCOMPLETE: u8 = 4;

#[derive(Subcommand)]
pub enum SweepSub {
    /// Merge the per-case results of a sweep's output folder into sweep-summary.json, as the
    /// local sweep of all cases writes it; refuse (exit 4) when a case is missing, failed or torn.
    Gather {
        /// The sweep's output folder (holds sweep-manifest.json).
        dir: PathBuf,
    },
}

#[derive(Subcommand)]
pub enum SlurmCmd {
    /// Write the batch script of a job array over the sweep's cases (each task runs
    /// `sahc-master sweep <file> --case-index env`), submit it with sbatch, print the job id.
    Submit {
        /// The sweep file (TOML or JSON), on a filesystem every node sees.
        file: PathBuf,
        /// Slurm partition (default: the cluster's default).
        #[arg(long)]
        partition: Option<String>,
        /// Time limit per task (Slurm format: minutes, HH:MM:SS, D-HH:MM).
        #[arg(long)]
        time: Option<String>,
        /// CPUs per task (each case runs on one thread; more for FMUs that use threads).
        #[arg(long, default_value_t = 1)]
        cpus_per_task: u32,
        /// Most tasks running at once (`--array=...%K`).
        #[arg(long)]
        max_parallel: Option<u32>,
        /// Only these case indices, e.g. `3,7` or `0-5` (resubmitting failures).
        #[arg(long)]
        cases: Option<String>,
        /// Extra sbatch option (repeatable), e.g. `--sbatch-arg=--account=proj1`.
        #[arg(long = "sbatch-arg", allow_hyphen_values = true)]
        sbatch_args: Vec<String>,
        /// The master binary the tasks run (default: this one), on the shared filesystem.
        #[arg(long)]
        master: Option<PathBuf>,
        /// Write the batch script and print it; do not submit.
        #[arg(long)]
        dry_run: bool,
    },
    /// The state of every task of a job (scontrol; finished tasks while the controller
    /// remembers them).
    Status { job: String },
    /// Wait until no task of the job is queued or running (squeue), then print the states;
    /// exit 3 when a task did not complete.
    Wait {
        job: String,
        /// Seconds between polls.
        #[arg(long, default_value_t = 10.0)]
        poll: f64,
        /// Give up after this many seconds (exit 3).
        #[arg(long)]
        timeout: Option<f64>,
    },
}

fn slurm_fail(e: SlurmError) -> Fail {
    let code = match e {
        SlurmError::BadJobId(_) | SlurmError::UnknownJob { .. } => 2,
        _ => 3,
    };
    Fail(code, anyhow::Error::new(e))
}

/// The options of a submission, kept beside the scripts so that the resubmit command that
/// `sweep gather` prints repeats them.
const SUBMIT_OPTIONS: &str = "submit-options.json";

fn slurm_dir(out: &Path) -> PathBuf {
    out.join("slurm")
}

/// The words of `slurm submit` options, shell-quoted.
fn option_words(
    partition: &Option<String>,
    time: &Option<String>,
    cpus_per_task: u32,
    max_parallel: Option<u32>,
    sbatch_args: &[String],
) -> Vec<String> {
    let mut w = Vec::new();
    if let Some(p) = partition {
        w.push(format!("--partition {}", slurm::sh_quote(p)));
    }
    if let Some(t) = time {
        w.push(format!("--time {}", slurm::sh_quote(t)));
    }
    if cpus_per_task != 1 {
        w.push(format!("--cpus-per-task {cpus_per_task}"));
    }
    if let Some(k) = max_parallel {
        w.push(format!("--max-parallel {k}"));
    }
    for a in sbatch_args {
        w.push(slurm::sh_quote(&format!("--sbatch-arg={a}")));
    }
    w
}

pub fn slurm_main(cmd: SlurmCmd) -> Result<(), Fail> {
    match cmd {
        SlurmCmd::Submit {
            file,
            partition,
            time,
            cpus_per_task,
            max_parallel,
            cases,
            sbatch_args,
            master,
            dry_run,
        } => {
            let sw = sweep::read(&file).map_err(bad)?;
            let all = sweep::expand(&file, &sw).map_err(bad)?;
            let indices: Vec<usize> = match &cases {
                None => (0..all.len()).collect(),
                Some(s) => {
                    let v = gather::parse_index_list(s).map_err(|e| bad(anyhow!("--cases {e}")))?;
                    if let Some(&i) = v.iter().find(|&&i| i >= all.len()) {
                        return Err(bad(anyhow!(
                            "--cases {s}: case index {i}, but {} has {} cases (0..{})",
                            file.display(),
                            all.len(),
                            all.len().saturating_sub(1)
                        )));
                    }
                    v
                }
            };
            let out = gather::output_dir(&all).unwrap_or_default();
            let manifest = gather::Manifest::new(&file, &all).map_err(bad)?;
            let master = match master {
                Some(m) => std::path::absolute(&m)
                    .map_err(|e| bad(anyhow!("--master {}: {e}", m.display())))?,
                None => std::env::current_exe()
                    .map_err(|e| bad(anyhow!("the path of this binary: {e}")))?,
            };
            let sdir = slurm_dir(&out);
            std::fs::create_dir_all(&sdir).map_err(|e| bad(anyhow!("{}: {e}", sdir.display())))?;
            let sdir = std::fs::canonicalize(&sdir)
                .map_err(|e| bad(anyhow!("{}: {e}", sdir.display())))?;
            let workdir =
                std::env::current_dir().map_err(|e| bad(anyhow!("the working directory: {e}")))?;
            let stem = file
                .file_stem()
                .map(|s| s.to_string_lossy().into_owned())
                .unwrap_or_else(|| "sweep".into());
            let job_name: String = format!("sahc-{stem}")
                .chars()
                .map(|c| {
                    if c.is_ascii_alphanumeric() || "-_.".contains(c) {
                        c
                    } else {
                        '_'
                    }
                })
                .collect();
            let opts = ArrayOptions {
                job_name,
                indices: indices.clone(),
                partition: partition.clone(),
                time: time.clone(),
                cpus_per_task,
                max_parallel,
                log_dir: sdir.clone(),
                workdir,
                master,
                sweep_file: manifest.sweep_file.clone(),
            };
            let script = slurm::batch_script(&opts).map_err(|e| bad(anyhow!(e)))?;
            // the first free submit-<n>.sh: every submission keeps its script
            let mut n = 1;
            let (path, mut f) = loop {
                let p = sdir.join(format!("submit-{n}.sh"));
                match std::fs::OpenOptions::new()
                    .write(true)
                    .create_new(true)
                    .open(&p)
                {
                    Ok(f) => break (p, f),
                    Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists => n += 1,
                    Err(e) => return Err(bad(anyhow!("{}: {e}", p.display()))),
                }
            };
            use std::io::Write;
            f.write_all(script.as_bytes())
                .and_then(|_| f.sync_all())
                .map_err(|e| Fail(3, anyhow!("{}: {e}", path.display())))?;
            drop(f);
            if dry_run {
                print!("{script}");
                eprintln!(
                    "sahc-master: batch script {} (not submitted)",
                    path.display()
                );
                return Ok(());
            }
            manifest.write(&out).map_err(|e| Fail(3, e.into()))?;
            let names: Vec<&str> = indices.iter().map(|&i| all[i].0.as_str()).collect();
            gather::invalidate(&out, &names).map_err(|e| Fail(3, e.into()))?;
            if cases.is_none() {
                let words =
                    option_words(&partition, &time, cpus_per_task, max_parallel, &sbatch_args);
                let p = sdir.join(SUBMIT_OPTIONS);
                let j = serde_json::to_vec_pretty(&words).unwrap_or_default();
                orchestrator::observer::atomic::AtomicFile::write_all(&p, &j)
                    .map_err(|e| Fail(3, e.into()))?;
            }
            let job = slurm::submit(&path, &sbatch_args).map_err(slurm_fail)?;
            println!("{job}");
            eprintln!(
                "sahc-master: job {job}: {} case(s) of {} ({}), script {}\n  then: sahc-master slurm wait {job} && sahc-master sweep gather {}",
                indices.len(),
                file.display(),
                gather::index_list(&indices),
                path.display(),
                slurm::sh_quote(&out.display().to_string())
            );
            Ok(())
        }
        SlurmCmd::Status { job } => {
            let t = slurm::tasks(&job).map_err(slurm_fail)?;
            println!("job {job}: {}", slurm::state_counts(&t));
            for x in &t {
                let id = match x.task {
                    Some(i) => format!("{job}_{i}"),
                    None => job.clone(),
                };
                match &x.reason {
                    Some(r) => println!("{id}\t{}\t{r}", x.state),
                    None => println!("{id}\t{}", x.state),
                }
            }
            Ok(())
        }
        SlurmCmd::Wait { job, poll, timeout } => {
            let mut last = String::new();
            slurm::wait(&job, poll, timeout, &mut |q| {
                let s = format!("job {job}: {} task(s) queued or running", q.len());
                if s != last {
                    eprintln!("{s}");
                    last = s;
                }
            })
            .map_err(slurm_fail)?;
            match slurm::tasks(&job) {
                Ok(t) => {
                    println!("job {job}: {}", slurm::state_counts(&t));
                    let bad: Vec<String> = t
                        .iter()
                        .filter(|x| x.state != "COMPLETED")
                        .map(|x| match x.task {
                            Some(i) => format!("{job}_{i} {}", x.state),
                            None => format!("{job} {}", x.state),
                        })
                        .collect();
                    if !bad.is_empty() {
                        return Err(Fail(
                            3,
                            anyhow!(
                                "job {job}: {} task(s) did not complete: {}; `sahc-master sweep gather <output folder>` names the cases and the resubmit command",
                                bad.len(),
                                bad.join(", ")
                            ),
                        ));
                    }
                }
                Err(SlurmError::UnknownJob { .. }) => {
                    println!("job {job}: ended (the controller no longer reports its task states; gather the output folder)");
                }
                Err(e) => return Err(slurm_fail(e)),
            }
            Ok(())
        }
    }
}

pub fn sweep_sub(sub: SweepSub) -> Result<(), Fail> {
    match sub {
        SweepSub::Gather { dir } => {
            let g = gather::gather(&dir).map_err(|e| match e {
                gather::GatherError::Write(_) => Fail(3, e.into()),
                _ => bad(e),
            })?;
            if let Some(p) = &g.summary {
                eprintln!(
                    "sahc-master: gathered {} cases -> {}",
                    g.manifest.cases.len(),
                    p.display()
                );
                return Ok(());
            }
            let mut msg = format!(
                "{}: {} of {} cases not complete; {} not written\n",
                dir.display(),
                g.incomplete.len(),
                g.manifest.cases.len(),
                gather::SUMMARY
            );
            for (i, name, why) in &g.incomplete {
                let detail = match why {
                    Incomplete::Missing => "no record: not run, still running, or cancelled or killed before it finished".to_string(),
                    Incomplete::Failed(e) => e.clone(),
                    Incomplete::Torn(e) => e.clone(),
                };
                msg.push_str(&format!("  {:<8} {i:>4}  {name}: {detail}\n", why.kind()));
            }
            let idx: Vec<usize> = g.incomplete.iter().map(|(i, _, _)| *i).collect();
            let words: Vec<String> = std::fs::read(slurm_dir(&dir).join(SUBMIT_OPTIONS))
                .ok()
                .and_then(|b| serde_json::from_slice(&b).ok())
                .unwrap_or_default();
            let mut cmd = format!(
                "sahc-master slurm submit {} --cases {}",
                slurm::sh_quote(&g.manifest.sweep_file.display().to_string()),
                gather::index_list(&idx)
            );
            for w in words {
                cmd.push(' ');
                cmd.push_str(&w);
            }
            msg.push_str(&format!("resubmit only these cases with:\n  {cmd}"));
            Err(Fail(INCOMPLETE, anyhow!(msg)))
        }
    }
}
