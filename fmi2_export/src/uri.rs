//! `fmuResourceLocation` (FMI 2.0 sect. 2.1.6: a URI, RFC 3986) to a filesystem path.
//!
//! Accepted: `file:/path`, `file:///path`, `file://localhost/path`, percent-encoded octets
//! anywhere in the path; on Windows `file:///C:/dir`. Anything else (another scheme, a remote
//! host) is an error naming the URI.

use std::path::PathBuf;

/// The directory a `file:` URI names.
pub fn resource_path(uri: &str) -> Result<PathBuf, String> {
    let rest = strip_prefix_ci(uri, "file:")
        .ok_or_else(|| format!("fmuResourceLocation \"{uri}\": only file: URIs are supported"))?;
    let path = if let Some(after) = rest.strip_prefix("//") {
        // authority present: empty or "localhost"
        let slash = after.find('/').unwrap_or(after.len());
        let (host, p) = after.split_at(slash);
        if !(host.is_empty() || host.eq_ignore_ascii_case("localhost")) {
            return Err(format!(
                "fmuResourceLocation \"{uri}\": remote host \"{host}\" is not supported"
            ));
        }
        p
    } else {
        rest
    };
    if !path.starts_with('/') {
        return Err(format!(
            "fmuResourceLocation \"{uri}\": expected an absolute path after file:"
        ));
    }
    let bytes = percent_decode(path).map_err(|e| format!("fmuResourceLocation \"{uri}\": {e}"))?;
    bytes_to_path(bytes, uri)
}

/// A `file:///...` URI for an absolute path, percent-encoding everything but unreserved
/// characters and `/` (the inverse of [`resource_path`]; used by tests and tools).
pub fn path_to_uri(path: &std::path::Path) -> String {
    let s = path.to_string_lossy().replace('\\', "/");
    let mut out = String::from("file://");
    if !s.starts_with('/') {
        out.push('/');
    }
    for b in s.bytes() {
        if b.is_ascii_alphanumeric() || b"/-._~:".contains(&b) {
            out.push(b as char);
        } else {
            out.push_str(&format!("%{b:02X}"));
        }
    }
    out
}

fn strip_prefix_ci<'a>(s: &'a str, prefix: &str) -> Option<&'a str> {
    let head = s.get(..prefix.len())?;
    if head.eq_ignore_ascii_case(prefix) {
        s.get(prefix.len()..)
    } else {
        None
    }
}

fn percent_decode(s: &str) -> Result<Vec<u8>, String> {
    let b = s.as_bytes();
    let mut out = Vec::with_capacity(b.len());
    let mut i = 0;
    while let Some(&c) = b.get(i) {
        if c == b'%' {
            let hex = |j: usize| b.get(j).and_then(|h| (*h as char).to_digit(16));
            match (hex(i + 1), hex(i + 2)) {
                (Some(h), Some(l)) => out.push((h * 16 + l) as u8),
                _ => return Err(format!("bad percent escape at byte {i}")),
            }
            i += 3;
        } else {
            out.push(c);
            i += 1;
        }
    }
    Ok(out)
}

#[cfg(unix)]
fn bytes_to_path(bytes: Vec<u8>, _uri: &str) -> Result<PathBuf, String> {
    use std::os::unix::ffi::OsStringExt;
    Ok(PathBuf::from(std::ffi::OsString::from_vec(bytes)))
}

#[cfg(not(unix))]
fn bytes_to_path(bytes: Vec<u8>, uri: &str) -> Result<PathBuf, String> {
    let s = String::from_utf8(bytes)
        .map_err(|_| format!("fmuResourceLocation \"{uri}\": path is not UTF-8"))?;
    // "/C:/dir" -> "C:/dir"
    let s = match s.as_bytes() {
        [b'/', d, b':', ..] if d.is_ascii_alphabetic() => s[1..].to_string(),
        _ => s,
    };
    Ok(PathBuf::from(s))
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::path::Path;

    #[test]
    fn accepts_the_three_file_forms() {
        for u in [
            "file:/tmp/a%20b/res",
            "file:///tmp/a%20b/res",
            "file://localhost/tmp/a%20b/res",
            "FILE:///tmp/a b/res",
        ] {
            assert_eq!(resource_path(u).unwrap(), Path::new("/tmp/a b/res"), "{u}");
        }
    }

    #[test]
    fn rejects_other_schemes_hosts_and_bad_escapes() {
        assert!(resource_path("http://x/y")
            .unwrap_err()
            .contains("only file:"));
        assert!(resource_path("file://server/share")
            .unwrap_err()
            .contains("remote host"));
        assert!(resource_path("file:///a%2")
            .unwrap_err()
            .contains("percent"));
        assert!(resource_path("file:relative")
            .unwrap_err()
            .contains("absolute"));
    }

    #[test]
    fn uri_round_trip() {
        let p = Path::new("/tmp/dir with %/ü");
        assert_eq!(resource_path(&path_to_uri(p)).unwrap(), p);
    }
}
