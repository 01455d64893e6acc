//! The system-file parser is linear in the file's length (line numbers are counted once, not
//! rescanned from the start for every element) and refuses nesting deeper than
//! `xml::MAX_DEPTH` without overflowing the stack, also on a sweep worker's 2 MB stack.

use orchestrator::system::xml;
use std::time::Instant;

fn flat(n: usize) -> String {
    let mut s = String::from("<?xml version=\"1.0\"?>\n<R>\n");
    for i in 0..n {
        s.push_str(&format!("  <E i=\"{i}\"/>\n"));
    }
    s.push_str("</R>\n");
    s
}

#[test]
fn a_flat_800_kb_file_parses_in_linear_time_with_right_lines() {
    let small = flat(5_000);
    let big = flat(50_000);
    assert!(big.len() > 800_000, "{} bytes", big.len());
    let t = Instant::now();
    let r = xml::parse("small.xml", &small).unwrap();
    let t_small = t.elapsed().as_secs_f64();
    let t = Instant::now();
    let r2 = xml::parse("big.xml", &big).unwrap();
    let t_big = t.elapsed().as_secs_f64();
    assert_eq!(r.children.len(), 5_000);
    assert_eq!(r2.children.len(), 50_000);
    assert_eq!(r2.children[49_999].line, 3 + 49_999);
    // 10x the input: about 10x the time (quadratic would be 100x). Generous for a loaded
    // machine, and an absolute bound (the quadratic version took minutes at this size).
    assert!(t_big < 5.0, "{t_big} s for {} bytes", big.len());
    assert!(
        t_big < 40.0 * t_small.max(1e-3),
        "small {t_small} s, big {t_big} s"
    );
}

#[test]
fn a_million_nested_elements_are_refused_on_a_sweep_worker_stack() {
    let depth = 1_000_000;
    let doc = format!("<R>\n{}{}</R>", "<a>".repeat(depth), "</a>".repeat(depth));
    let r = std::thread::Builder::new()
        .stack_size(2 << 20)
        .spawn(move || {
            xml::parse("deep.ssd", &doc)
                .map(|_| ())
                .map_err(|e| e.to_string())
        })
        .unwrap()
        .join()
        .expect("the parser thread crashed");
    let e = r.unwrap_err();
    assert!(
        e.contains("deep.ssd:2") && e.contains("nested more than 256"),
        "{e}"
    );
}

#[test]
fn a_200_000_level_tree_is_dropped_without_recursion() {
    let r = std::thread::Builder::new()
        .stack_size(256 << 10)
        .spawn(|| {
            let leaf = || xml::Element {
                ns: String::new(),
                name: "a".into(),
                qname: "a".into(),
                attrs: Vec::new(),
                children: Vec::new(),
                text: String::new(),
                line: 1,
            };
            let mut e = leaf();
            for _ in 0..200_000 {
                let mut parent = leaf();
                parent.children.push(e);
                e = parent;
            }
            drop(e);
        })
        .unwrap()
        .join();
    assert!(r.is_ok(), "dropping a deep tree overflowed the stack");
}
