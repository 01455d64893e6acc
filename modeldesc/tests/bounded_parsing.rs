//! A modelDescription.xml from another vendor may nest its annotations arbitrarily deep: the
//! parser refuses more than `MAX_DEPTH` levels with the line (instead of overflowing the
//! stack while building or dropping the tree), also on a 2 MB worker stack as a sweep uses.

const HEAD: &str = r#"<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="m" guid="{g}">
  <CoSimulation modelIdentifier="m"/>
  <VendorAnnotations><Tool name="x">"#;
const TAIL: &str = r#"</Tool></VendorAnnotations>
  <ModelVariables>
    <ScalarVariable name="y" valueReference="0" causality="output" variability="continuous"><Real/></ScalarVariable>
  </ModelVariables>
  <ModelStructure><Outputs><Unknown index="1"/></Outputs></ModelStructure>
</fmiModelDescription>
"#;

fn nested(depth: usize) -> String {
    format!(
        "{HEAD}{}{}{TAIL}",
        "<a>".repeat(depth),
        "</a>".repeat(depth)
    )
}

#[test]
fn a_million_nested_vendor_elements_are_refused_on_a_small_stack() {
    let xml = nested(1_000_000);
    let r = std::thread::Builder::new()
        .stack_size(2 << 20)
        .spawn(move || {
            modeldesc::from_xml("deep.xml", &xml)
                .map(|_| ())
                .map_err(|e| e.to_string())
        })
        .unwrap()
        .join()
        .expect("the parser thread crashed");
    let e = r.unwrap_err();
    assert!(
        e.contains("deep.xml") && e.contains("line 4") && e.contains("nested more than"),
        "{e}"
    );
}

#[test]
fn nesting_up_to_the_limit_is_read() {
    // The root, VendorAnnotations, Tool: 3 levels, then the vendor's own.
    let ok = nested(modeldesc::parse::MAX_DEPTH - 3);
    assert!(modeldesc::from_xml("ok.xml", &ok).is_ok());
    let too_deep = nested(modeldesc::parse::MAX_DEPTH - 2);
    assert!(modeldesc::from_xml("deep.xml", &too_deep).is_err());
}
