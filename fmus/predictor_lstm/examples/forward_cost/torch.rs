//! The PyTorch side of the same-run comparison: `scripts/bench_torch.py --serve WEIGHTS` as a
//! child process, one line per request (protocol in that script's docstring).

use std::io::{BufRead, BufReader, Lines, Write};
use std::path::Path;
use std::process::{Child, ChildStdin, ChildStdout, Command, Stdio};

/// A running PyTorch anchor with the network loaded.
pub struct Torch {
    child: Child,
    stdin: ChildStdin,
    lines: Lines<BufReader<ChildStdout>>,
    /// `PyTorch <version>`.
    pub version: String,
}

impl Torch {
    /// Start `python script --serve weights`; `Err` says why there is no PyTorch figure
    /// (interpreter missing, torch not importable, file refused).
    pub fn start(python: &str, script: &Path, weights: &Path) -> Result<Torch, String> {
        let mut child = Command::new(python)
            .arg(script)
            .arg("--serve")
            .arg(weights)
            .stdin(Stdio::piped())
            .stdout(Stdio::piped())
            .spawn()
            .map_err(|e| format!("cannot run '{python}': {e}"))?;
        let (Some(stdin), Some(stdout)) = (child.stdin.take(), child.stdout.take()) else {
            return Err(format!("'{python}': no pipes to the child"));
        };
        let mut t = Torch {
            child,
            stdin,
            lines: BufReader::new(stdout).lines(),
            version: String::new(),
        };
        let first = t.read_line()?;
        match first.strip_prefix("ready ") {
            Some(v) => t.version = v.to_string(),
            None => return Err(format!("'{python}': {first}")),
        }
        Ok(t)
    }

    /// PyTorch's outputs on a normalised window (and the window it times from now on).
    pub fn outputs(&mut self, x: &[[f64; 2]]) -> Result<Vec<f64>, String> {
        let mut line = String::from("window");
        for v in x.iter().flatten() {
            line.push_str(&format!(" {v:e}"));
        }
        let reply = self.ask(&line)?;
        let body = reply
            .strip_prefix("out ")
            .ok_or_else(|| format!("unexpected reply '{reply}'"))?;
        body.split_whitespace()
            .map(|v| v.parse().map_err(|e| format!("output '{v}': {e}")))
            .collect()
    }

    /// Mean seconds per prediction over `reps` predictions.
    pub fn time(&mut self, reps: usize) -> Result<f64, String> {
        let reply = self.ask(&format!("time {reps}"))?;
        reply
            .strip_prefix("us ")
            .and_then(|v| v.parse::<f64>().ok())
            .map(|us| us * 1e-6)
            .ok_or_else(|| format!("unexpected reply '{reply}'"))
    }

    fn ask(&mut self, line: &str) -> Result<String, String> {
        writeln!(self.stdin, "{line}")
            .and_then(|_| self.stdin.flush())
            .map_err(|e| format!("writing to the PyTorch process: {e}"))?;
        self.read_line()
    }

    fn read_line(&mut self) -> Result<String, String> {
        match self.lines.next() {
            Some(Ok(l)) => Ok(l),
            Some(Err(e)) => Err(format!("reading from the PyTorch process: {e}")),
            None => Err("the PyTorch process ended without an answer".into()),
        }
    }
}

impl Drop for Torch {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}
