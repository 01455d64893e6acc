//! A sweep as a Slurm job array: the batch script, and `sbatch` / `squeue` / `scontrol` run as
//! processes (the usual way to drive Slurm; there is no maintained Rust client). Accounting
//! (`sacct`) is not used: it needs a database that many clusters do not run.
//!
//! Each array task runs `sahc-master sweep <file> --case-index env`: its `SLURM_ARRAY_TASK_ID`
//! is the case index, so `--array=3,7` runs exactly cases 3 and 7. Results are gathered with
//! [`crate::gather`].

use std::path::{Path, PathBuf};
use std::process::Command;

/// What went wrong talking to Slurm.
#[derive(Debug, thiserror::Error)]
pub enum SlurmError {
    #[error("`{program}` not found on PATH: run this on a machine with the Slurm client commands (a login node), or put them on PATH")]
    NotFound { program: String },
    #[error("`{program}` could not be run: {message}")]
    Spawn { program: String, message: String },
    #[error("sbatch rejected the job ({status}): {message}")]
    Rejected { status: String, message: String },
    #[error("job {job}: unknown to Slurm ({program}: {message}); a job that ended longer ago than the controller's MinJobAge is forgotten, gather its output folder instead")]
    UnknownJob {
        job: String,
        program: String,
        message: String,
    },
    #[error("{program} failed ({status}): {message}")]
    Failed {
        program: String,
        status: String,
        message: String,
    },
    #[error("{program}: {expected} expected in its output, found {found:?}")]
    Unparsable {
        program: String,
        expected: String,
        found: String,
    },
    #[error("job id {0:?}: a Slurm job id (digits, e.g. 1234) expected")]
    BadJobId(String),
    #[error("job {job}: still in the queue after {waited_s:.0} s ({active})")]
    Timeout {
        job: String,
        waited_s: f64,
        active: String,
    },
}

struct Out {
    stdout: String,
}

fn run(program: &str, args: &[String]) -> Result<Result<Out, (String, String)>, SlurmError> {
    let o = match Command::new(program).args(args).output() {
        Ok(o) => o,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => {
            return Err(SlurmError::NotFound {
                program: program.into(),
            })
        }
        Err(e) => {
            return Err(SlurmError::Spawn {
                program: program.into(),
                message: e.to_string(),
            })
        }
    };
    let stdout = String::from_utf8_lossy(&o.stdout).into_owned();
    if o.status.success() {
        Ok(Ok(Out { stdout }))
    } else {
        let mut msg = String::from_utf8_lossy(&o.stderr).trim().to_string();
        if msg.is_empty() {
            msg = stdout.trim().to_string();
        }
        if msg.is_empty() {
            msg = "no message".into();
        }
        Ok(Err((o.status.to_string(), msg)))
    }
}

/// Check a job id given by the user: digits (an array job), optionally `_<task>`.
pub fn check_job_id(job: &str) -> Result<(), SlurmError> {
    let ok = match job.split_once('_') {
        Some((a, t)) => is_digits(a) && is_digits(t),
        None => is_digits(job),
    };
    if ok {
        Ok(())
    } else {
        Err(SlurmError::BadJobId(job.into()))
    }
}

fn is_digits(s: &str) -> bool {
    !s.is_empty() && s.bytes().all(|b| b.is_ascii_digit())
}

fn unknown_job(job: &str, program: &str, message: &str) -> bool {
    let _ = (job, program);
    let m = message.to_ascii_lowercase();
    m.contains("invalid job id") || m.contains("unknown job")
}

/// Options of the job array.
#[derive(Debug, Clone, Default)]
pub struct ArrayOptions {
    pub job_name: String,
    /// Case indices (the array's task ids).
    pub indices: Vec<usize>,
    pub partition: Option<String>,
    pub time: Option<String>,
    pub cpus_per_task: u32,
    pub max_parallel: Option<u32>,
    /// Folder of the tasks' log files (`%A_%a.out`).
    pub log_dir: PathBuf,
    /// Working directory of the tasks.
    pub workdir: PathBuf,
    /// The master binary every task runs (on the shared filesystem).
    pub master: PathBuf,
    /// The sweep file (absolute).
    pub sweep_file: PathBuf,
}

/// Single-quote a word for `sh`.
pub fn sh_quote(s: &str) -> String {
    if !s.is_empty()
        && s.bytes()
            .all(|b| b.is_ascii_alphanumeric() || b"/._-+=:,@%".contains(&b))
    {
        s.to_string()
    } else {
        format!("'{}'", s.replace('\'', "'\\''"))
    }
}

fn sbatch_value(what: &str, v: &str) -> Result<String, String> {
    if v.is_empty() || v.chars().any(|c| c.is_whitespace() || c.is_control()) {
        Err(format!("{what} {v:?}: a value without spaces expected"))
    } else {
        Ok(v.to_string())
    }
}

/// The batch script of the array. Paths with spaces are refused in `#SBATCH` lines (sbatch
/// does not quote them).
pub fn batch_script(o: &ArrayOptions) -> Result<String, String> {
    if o.indices.is_empty() {
        return Err("no cases to submit".into());
    }
    let mut array = crate::gather::index_list(&o.indices);
    if let Some(k) = o.max_parallel {
        if k == 0 {
            return Err("--max-parallel 0: at least 1 expected".into());
        }
        array.push_str(&format!("%{k}"));
    }
    if o.cpus_per_task == 0 {
        return Err("--cpus-per-task 0: at least 1 expected".into());
    }
    let path = |what: &str, p: &Path| sbatch_value(what, &p.display().to_string());
    let mut s = String::from("#!/bin/sh\n");
    s.push_str(&format!(
        "#SBATCH --job-name={}\n",
        sbatch_value("job name", &o.job_name)?
    ));
    s.push_str(&format!("#SBATCH --array={array}\n"));
    s.push_str(&format!("#SBATCH --cpus-per-task={}\n", o.cpus_per_task));
    s.push_str("#SBATCH --ntasks=1\n");
    s.push_str(&format!(
        "#SBATCH --output={}/%A_%a.out\n",
        path("log folder", &o.log_dir)?
    ));
    s.push_str(&format!(
        "#SBATCH --chdir={}\n",
        path("working directory", &o.workdir)?
    ));
    if let Some(p) = &o.partition {
        s.push_str(&format!(
            "#SBATCH --partition={}\n",
            sbatch_value("--partition", p)?
        ));
    }
    if let Some(t) = &o.time {
        s.push_str(&format!("#SBATCH --time={}\n", sbatch_value("--time", t)?));
    }
    s.push_str(
        "# One case per array task: SLURM_ARRAY_TASK_ID is the case index. The case runs on one\n\
         # thread; the FMUs' own threads (if any) get the task's CPUs.\n",
    );
    s.push_str(&format!(
        "exec {} sweep {} --case-index env --threads 1\n",
        sh_quote(&o.master.display().to_string()),
        sh_quote(&o.sweep_file.display().to_string())
    ));
    Ok(s)
}

/// Submit a batch script with `sbatch --parsable [extra...] script`; the job id.
pub fn submit(script: &Path, extra: &[String]) -> Result<String, SlurmError> {
    let mut args = vec!["--parsable".to_string()];
    args.extend(extra.iter().cloned());
    args.push(script.display().to_string());
    match run("sbatch", &args)? {
        Ok(out) => {
            // `--parsable`: "<id>" or "<id>;<cluster>"
            let first = out.stdout.lines().map(str::trim).find(|l| !l.is_empty());
            let id = first
                .and_then(|l| l.split(';').next())
                .map(str::trim)
                .unwrap_or("");
            if is_digits(id) {
                Ok(id.to_string())
            } else {
                Err(SlurmError::Unparsable {
                    program: "sbatch".into(),
                    expected: "a job id".into(),
                    found: out.stdout.trim().to_string(),
                })
            }
        }
        Err((status, message)) => Err(SlurmError::Rejected { status, message }),
    }
}

/// One array task and its state, as the controller reports it.
#[derive(Debug, Clone, PartialEq)]
pub struct TaskState {
    /// The array task id (= case index); `None` for a job that is not an array.
    pub task: Option<usize>,
    pub state: String,
    pub reason: Option<String>,
}

impl TaskState {
    pub fn is_active(&self) -> bool {
        matches!(
            self.state.as_str(),
            "PENDING"
                | "RUNNING"
                | "CONFIGURING"
                | "COMPLETING"
                | "SUSPENDED"
                | "REQUEUED"
                | "RESIZING"
                | "STAGE_OUT"
                | "SIGNALING"
                | "REQUEUE_HOLD"
                | "REQUEUE_FED"
                | "RESV_DEL_HOLD"
                | "STOPPED"
        )
    }
}

/// Expand a Slurm array task list (`3`, `4-5`, `1,3,5-9:2`, `0-5%2`).
pub fn expand_task_list(s: &str) -> Option<Vec<usize>> {
    let s = s.split('%').next()?;
    let mut out = Vec::new();
    for part in s.split(',').filter(|p| !p.is_empty()) {
        let (range, step) = match part.split_once(':') {
            Some((r, st)) => (r, st.parse::<usize>().ok()?.max(1)),
            None => (part, 1),
        };
        match range.split_once('-') {
            Some((a, b)) => {
                let (a, b) = (a.parse::<usize>().ok()?, b.parse::<usize>().ok()?);
                out.extend((a..=b).step_by(step));
            }
            None => out.push(range.parse().ok()?),
        }
    }
    Some(out)
}

/// Parse `scontrol -o show job` output (one record per line, `Key=Value` words).
pub fn parse_scontrol(text: &str) -> Vec<TaskState> {
    let mut out = Vec::new();
    for line in text.lines().filter(|l| l.contains("JobState=")) {
        let get = |key: &str| {
            line.split_whitespace()
                .find_map(|w| w.strip_prefix(key).and_then(|v| v.strip_prefix('=')))
        };
        let state = get("JobState").unwrap_or("UNKNOWN").to_string();
        let reason = get("Reason").filter(|r| *r != "None").map(str::to_string);
        match get("ArrayTaskId").and_then(expand_task_list) {
            Some(ids) => out.extend(ids.into_iter().map(|t| TaskState {
                task: Some(t),
                state: state.clone(),
                reason: reason.clone(),
            })),
            None => out.push(TaskState {
                task: None,
                state,
                reason,
            }),
        }
    }
    out.sort_by_key(|t| t.task);
    out
}

/// The state of every task of a job (`scontrol -o show job <job>`; finished tasks included
/// while the controller remembers the job).
pub fn tasks(job: &str) -> Result<Vec<TaskState>, SlurmError> {
    check_job_id(job)?;
    let args = vec!["-o".into(), "show".into(), "job".into(), job.to_string()];
    match run("scontrol", &args)? {
        Ok(out) => {
            let t = parse_scontrol(&out.stdout);
            if t.is_empty() {
                Err(SlurmError::Unparsable {
                    program: "scontrol".into(),
                    expected: "job records (JobState=...)".into(),
                    found: out.stdout.trim().to_string(),
                })
            } else {
                Ok(t)
            }
        }
        Err((status, message)) => Err(if unknown_job(job, "scontrol", &message) {
            SlurmError::UnknownJob {
                job: job.into(),
                program: "scontrol".into(),
                message,
            }
        } else {
            SlurmError::Failed {
                program: "scontrol".into(),
                status,
                message,
            }
        }),
    }
}

/// A task still in the queue: its id (`<job>_<task>`) and state.
pub type QueuedTask = (String, String);

/// The tasks of a job still in the queue (`squeue --array --jobs <job>`): `<id> <state>` lines;
/// empty once every task has ended.
pub fn queued(job: &str) -> Result<Vec<QueuedTask>, SlurmError> {
    check_job_id(job)?;
    let args = vec![
        "--noheader".into(),
        "--array".into(),
        format!("--jobs={job}"),
        "--format=%i %T".into(),
    ];
    match run("squeue", &args)? {
        Ok(out) => Ok(out
            .stdout
            .lines()
            .filter_map(|l| {
                let mut w = l.split_whitespace();
                Some((w.next()?.to_string(), w.next()?.to_string()))
            })
            .collect()),
        Err((status, message)) => Err(if unknown_job(job, "squeue", &message) {
            SlurmError::UnknownJob {
                job: job.into(),
                program: "squeue".into(),
                message,
            }
        } else {
            SlurmError::Failed {
                program: "squeue".into(),
                status,
                message,
            }
        }),
    }
}

/// Poll `squeue` every `poll_s` until no task of `job` is queued or running (or `timeout_s`
/// passes). A job unknown at the first poll is an error; one that becomes unknown later has
/// ended and been forgotten.
pub fn wait(
    job: &str,
    poll_s: f64,
    timeout_s: Option<f64>,
    progress: &mut dyn FnMut(&[QueuedTask]),
) -> Result<(), SlurmError> {
    let t0 = std::time::Instant::now();
    let mut first = true;
    loop {
        let q = match queued(job) {
            Ok(q) => q,
            Err(SlurmError::UnknownJob { .. }) if !first => return Ok(()),
            Err(e) => return Err(e),
        };
        first = false;
        if q.is_empty() {
            return Ok(());
        }
        progress(&q);
        let waited = t0.elapsed().as_secs_f64();
        if let Some(t) = timeout_s {
            if waited >= t {
                return Err(SlurmError::Timeout {
                    job: job.into(),
                    waited_s: waited,
                    active: q
                        .iter()
                        .map(|(i, s)| format!("{i} {s}"))
                        .collect::<Vec<_>>()
                        .join(", "),
                });
            }
        }
        std::thread::sleep(std::time::Duration::from_secs_f64(poll_s.max(0.05)));
    }
}

/// `6 tasks: 4 COMPLETED, 1 RUNNING, 1 PENDING` (states in order of first appearance).
pub fn state_counts(t: &[TaskState]) -> String {
    let mut counts: Vec<(String, usize)> = Vec::new();
    for x in t {
        match counts.iter_mut().find(|(s, _)| *s == x.state) {
            Some((_, n)) => *n += 1,
            None => counts.push((x.state.clone(), 1)),
        }
    }
    format!(
        "{} task{}: {}",
        t.len(),
        if t.len() == 1 { "" } else { "s" },
        counts
            .iter()
            .map(|(s, n)| format!("{n} {s}"))
            .collect::<Vec<_>>()
            .join(", ")
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn task_lists_expand() {
        assert_eq!(expand_task_list("3"), Some(vec![3]));
        assert_eq!(expand_task_list("4-5%2"), Some(vec![4, 5]));
        assert_eq!(expand_task_list("1,3,5-9:2"), Some(vec![1, 3, 5, 7, 9]));
        assert_eq!(expand_task_list("x"), None);
    }

    #[test]
    fn scontrol_records_give_one_state_per_task() {
        let text = "JobId=13 ArrayJobId=12 ArrayTaskId=1 JobState=COMPLETED Reason=None Dependency=(null)\n\
                    JobId=12 ArrayJobId=12 ArrayTaskId=2-3%2 JobState=PENDING Reason=JobArrayTaskLimit Dependency=(null)\n\
                    JobId=14 ArrayJobId=12 ArrayTaskId=0 JobState=CANCELLED Reason=None\n";
        let t = parse_scontrol(text);
        let s: Vec<(Option<usize>, &str)> = t.iter().map(|x| (x.task, x.state.as_str())).collect();
        assert_eq!(
            s,
            vec![
                (Some(0), "CANCELLED"),
                (Some(1), "COMPLETED"),
                (Some(2), "PENDING"),
                (Some(3), "PENDING")
            ]
        );
        assert_eq!(t[2].reason.as_deref(), Some("JobArrayTaskLimit"));
        assert_eq!(
            state_counts(&t),
            "4 tasks: 1 CANCELLED, 1 COMPLETED, 2 PENDING"
        );
    }

    #[test]
    fn batch_script_runs_the_sweep_per_task() {
        let o = ArrayOptions {
            job_name: "sahc-s".into(),
            indices: vec![3, 7],
            partition: Some("short".into()),
            time: Some("01:00:00".into()),
            cpus_per_task: 1,
            max_parallel: Some(2),
            log_dir: "/shared/out/slurm".into(),
            workdir: "/shared".into(),
            master: "/shared/bin/sahc-master".into(),
            sweep_file: "/shared/my sweep.toml".into(),
        };
        let s = batch_script(&o).unwrap();
        assert!(s.contains("#SBATCH --array=3,7%2\n"), "{s}");
        assert!(s.contains("#SBATCH --partition=short\n"));
        assert!(s.contains(
            "exec /shared/bin/sahc-master sweep '/shared/my sweep.toml' --case-index env"
        ));
        let mut bad = o.clone();
        bad.log_dir = "/a b".into();
        assert!(batch_script(&bad).unwrap_err().contains("without spaces"));
        assert_eq!(sh_quote("it's"), "'it'\\''s'");
    }
}
