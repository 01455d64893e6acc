//! The barge's resource readers on files that are not what they claim: a FIFO and a device
//! are refused before they are opened (nothing blocks or grows), and a file that is not a
//! table is refused without its first line being echoed into the message.

use barge_motion::replay::ReplaySeries;
use seakeeping::rao::RaoTable;
use std::time::{Duration, Instant};

#[test]
fn fifo_and_dev_zero_are_refused_at_once() {
    let dir = tempfile::tempdir().unwrap();
    let fifo = dir.path().join("rao.fifo");
    assert!(std::process::Command::new("mkfifo")
        .arg(&fifo)
        .status()
        .unwrap()
        .success());
    let t0 = Instant::now();
    let e = RaoTable::from_csv(&fifo).unwrap_err().to_string();
    assert!(
        e.contains("rao.fifo") && e.contains("not a regular file"),
        "{e}"
    );
    let e = ReplaySeries::from_csv(&fifo).unwrap_err().to_string();
    assert!(e.contains("not a regular file"), "{e}");
    let e = ReplaySeries::from_csv("/dev/zero").unwrap_err().to_string();
    assert!(
        e.contains("/dev/zero") && e.contains("not a regular file"),
        "{e}"
    );
    assert!(t0.elapsed() < Duration::from_secs(5));
}

#[test]
fn a_file_that_is_not_a_table_is_not_echoed() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("secret.txt");
    std::fs::write(&p, "api_key=SECRET-TOKEN-1234\nmore\n").unwrap();
    let e = RaoTable::from_csv(&p).unwrap_err().to_string();
    assert!(
        e.contains("secret.txt") && e.contains("missing column"),
        "{e}"
    );
    assert!(
        !e.contains("SECRET-TOKEN"),
        "the first line was echoed: {e}"
    );
    let e = ReplaySeries::from_csv(&p).unwrap_err().to_string();
    assert!(
        !e.contains("SECRET-TOKEN"),
        "the first line was echoed: {e}"
    );
}
