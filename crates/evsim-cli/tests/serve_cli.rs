//! `evsim serve`: a folder's files over HTTP with their media types, nothing outside it, and a
//! server that outlives its clients' mistakes. Requests are written by hand on a raw socket,
//! so that paths reach the server exactly as written (`..` included).

use std::io::{BufRead, BufReader, Read, Write};
use std::net::{Shutdown, TcpStream};
use std::path::Path;
use std::process::{Child, Command, Stdio};
use std::time::Duration;

/// The running server, killed when the test ends, passing or not.
struct Server {
    child: Child,
    port: u16,
}

impl Server {
    /// Starts `evsim serve DIR --port 0` and reads the port from the line it prints.
    fn start(dir: &Path) -> Server {
        let mut child = Command::new(env!("CARGO_BIN_EXE_evsim"))
            .arg("serve")
            .arg(dir)
            .args(["--port", "0"])
            .stdout(Stdio::piped())
            .stderr(Stdio::null())
            .spawn()
            .unwrap();
        let stdout = child.stdout.take().unwrap();
        // The guard exists before the first assertion, so that a failure still kills the child.
        let mut server = Server { child, port: 0 };
        let mut line = String::new();
        BufReader::new(stdout).read_line(&mut line).unwrap();
        let expected = format!("serving {} at http://127.0.0.1:", dir.display());
        assert!(line.starts_with(&expected), "{line:?}");
        let port = line[expected.len()..].trim_end().trim_end_matches('/');
        server.port = port.parse().unwrap_or_else(|_| panic!("{line:?}"));
        server
    }

    /// Sends `request` as written, says it is all there is, and reads the response to the end
    /// (the server closes).
    fn send(&self, request: &[u8]) -> std::io::Result<Vec<u8>> {
        let mut stream = TcpStream::connect(("127.0.0.1", self.port))?;
        stream.set_read_timeout(Some(Duration::from_secs(10)))?;
        stream.write_all(request)?;
        stream.shutdown(Shutdown::Write)?;
        let mut response = Vec::new();
        stream.read_to_end(&mut response)?;
        Ok(response)
    }

    /// `METHOD TARGET` as an HTTP/1.1 request, its response split up.
    fn request(&self, method: &str, target: &str) -> Response {
        let request = format!("{method} {target} HTTP/1.1\r\nHost: localhost\r\n\r\n");
        Response::parse(&self.send(request.as_bytes()).unwrap())
    }
}

impl Drop for Server {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

struct Response {
    status: u16,
    headers: Vec<(String, String)>,
    body: Vec<u8>,
}

impl Response {
    fn parse(raw: &[u8]) -> Response {
        let end = raw
            .windows(4)
            .position(|w| w == b"\r\n\r\n")
            .unwrap_or_else(|| panic!("no end of head in {:?}", String::from_utf8_lossy(raw)));
        let head = std::str::from_utf8(&raw[..end]).unwrap();
        let mut lines = head.split("\r\n");
        let status_line = lines.next().unwrap();
        let status = status_line.split(' ').nth(1).unwrap().parse().unwrap();
        let headers = lines
            .map(|l| {
                let (name, value) = l.split_once(':').unwrap();
                (name.to_ascii_lowercase(), value.trim().to_string())
            })
            .collect();
        Response {
            status,
            headers,
            body: raw[end + 4..].to_vec(),
        }
    }

    fn header(&self, name: &str) -> &str {
        self.headers
            .iter()
            .find(|(n, _)| n == name)
            .map(|(_, v)| v.as_str())
            .unwrap_or_else(|| panic!("no {name} in {:?}", self.headers))
    }
}

#[test]
fn serves_the_folder_and_nothing_outside_it() {
    let temp = tempfile::tempdir().unwrap();
    // The served folder sits inside the temporary one, next to files it must not serve.
    let site = temp.path().join("site");
    std::fs::create_dir_all(site.join("sub")).unwrap();
    let index = b"<!doctype html><title>evsim</title>\n";
    let wasm = b"\0asm\x01\0\0\0 some bytes";
    std::fs::write(site.join("index.html"), index).unwrap();
    std::fs::write(site.join("a.wasm"), wasm).unwrap();
    std::fs::write(site.join("sub/x.js"), "export const x = 1;\n").unwrap();
    std::fs::write(temp.path().join("Cargo.toml"), "[package]\n").unwrap();
    std::fs::write(temp.path().join("secret"), "secret\n").unwrap();
    let server = Server::start(&site);

    let r = server.request("GET", "/");
    assert_eq!(r.status, 200);
    assert_eq!(r.body, index);
    assert!(r.header("content-type").starts_with("text/html"));
    assert_eq!(r.header("cache-control"), "no-cache");

    let r = server.request("GET", "/a.wasm");
    assert_eq!(r.status, 200);
    assert_eq!(r.header("content-type"), "application/wasm");
    assert_eq!(r.header("content-length"), wasm.len().to_string());
    assert_eq!(r.body, wasm);

    let r = server.request("GET", "/sub/x.js?v=1");
    assert_eq!(r.status, 200);
    assert!(r.header("content-type").starts_with("text/javascript"));
    assert_eq!(r.body, b"export const x = 1;\n");

    // HEAD: the headers of a GET, no body.
    let r = server.request("HEAD", "/a.wasm");
    assert_eq!(r.status, 200);
    assert_eq!(r.header("content-length"), wasm.len().to_string());
    assert!(r.body.is_empty());

    // A folder asked for without its slash is sent to it with one.
    let r = server.request("GET", "/sub");
    assert_eq!(r.status, 301);
    assert_eq!(r.header("location"), "/sub/");

    for target in [
        "/../Cargo.toml",
        "/%2e%2e/secret",
        "/sub/../../secret",
        "/%2E%2E%2Fsecret",
        "//etc/passwd",
    ] {
        let r = server.request("GET", target);
        assert!([403, 404].contains(&r.status), "{target}: {}", r.status);
        assert!(!String::from_utf8_lossy(&r.body).contains("secret\n"));
    }

    assert_eq!(server.request("GET", "/missing").status, 404);
    let r = server.request("POST", "/");
    assert_eq!(r.status, 405);
    assert_eq!(r.header("allow"), "GET, HEAD");

    // Garbage, a head cut short and a bad escape do not stop the server.
    let _ = server.send(b"garbage\r\n\r\n");
    let _ = server.send(b"GET / HTTP/1.1\r\nHost:");
    let _ = server.send(b"\xff\xfe / HTTP/1.1\r\n\r\n");
    assert_eq!(server.request("GET", "/%zz").status, 400);
    let r = server.request("GET", "/");
    assert_eq!(r.status, 200);
    assert_eq!(r.body, index);

    // A client that keeps its side open, as a browser does, still gets the whole response.
    let mut stream = TcpStream::connect(("127.0.0.1", server.port)).unwrap();
    stream
        .set_read_timeout(Some(Duration::from_secs(10)))
        .unwrap();
    stream
        .write_all(b"GET /a.wasm HTTP/1.1\r\nHost: localhost\r\n\r\n")
        .unwrap();
    let mut raw = Vec::new();
    stream.read_to_end(&mut raw).unwrap();
    assert_eq!(Response::parse(&raw).body, wasm);
}

#[test]
fn a_folder_without_an_index_is_refused_with_how_to_build_it() {
    let temp = tempfile::tempdir().unwrap();
    for dir in [temp.path().to_path_buf(), temp.path().join("missing")] {
        let o = Command::new(env!("CARGO_BIN_EXE_evsim"))
            .arg("serve")
            .arg(&dir)
            .args(["--port", "0"])
            .output()
            .unwrap();
        assert_eq!(o.status.code(), Some(2));
        let stderr = String::from_utf8_lossy(&o.stderr);
        assert!(stderr.contains("web/build.sh"), "{stderr}");
        assert!(o.stdout.is_empty());
    }
}
