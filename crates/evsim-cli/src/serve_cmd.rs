//! `evsim serve`: a folder of static files over HTTP, for the browser page that `web/build.sh`
//! builds into `web/dist`. It is a server for one person's browser on this machine, not for
//! the internet: GET and HEAD only, one thread per connection, each connection closed after its
//! response, and every response marked `no-cache` so that a rebuilt page is seen on reload.
//! Nothing outside the folder is served, whatever the path asks for.

use std::fs::File;
use std::io::{BufRead, BufReader, BufWriter, Read, Write};
use std::net::{Shutdown, TcpListener, TcpStream};
use std::path::{Component, Path, PathBuf};
use std::time::Duration;

use anyhow::Context;

use crate::args::{ServeArgs, UsageError};

/// The longest request head (request line and headers) read; a longer one drops the connection.
const MAX_HEAD: u64 = 16 * 1024;

/// How long a connection may wait on its client, reading or writing, before it is dropped.
const TIMEOUT: Duration = Duration::from_secs(30);

/// The most of a request's unread remainder (a body, say) read and thrown away after the
/// response, so that closing the connection does not reset it before the client has read.
const MAX_DRAIN: u64 = 1024 * 1024;

/// The headers of every response.
const COMMON: &str =
    "Cache-Control: no-cache\r\nX-Content-Type-Options: nosniff\r\nConnection: close\r\n";

pub fn serve(args: ServeArgs) -> anyhow::Result<()> {
    let dir = &args.dir;
    if !dir.join("index.html").is_file() {
        let what = if dir.is_dir() {
            "has no index.html"
        } else {
            "does not exist"
        };
        anyhow::bail!(UsageError(format!(
            "{}: {what}; build the page first with `web/build.sh`",
            dir.display()
        )));
    }
    let root = dir
        .canonicalize()
        .with_context(|| dir.display().to_string())?;
    let listener = TcpListener::bind((args.host.as_str(), args.port))
        .with_context(|| format!("cannot listen on {}:{}", args.host, args.port))?;
    let addr = listener.local_addr()?;
    let mut out = std::io::stdout().lock();
    writeln!(out, "serving {} at http://{addr}/", dir.display())?;
    out.flush()?;
    drop(out);
    for stream in listener.incoming() {
        match stream {
            Ok(stream) => {
                let root = root.clone();
                // A thread that cannot be made drops its connection, as a failed request does.
                let _ = std::thread::Builder::new().spawn(move || {
                    let _ = handle(stream, &root);
                });
            }
            // A connection lost before it was accepted, or too many open files: wait a moment
            // rather than spin, and go on.
            Err(_) => std::thread::sleep(Duration::from_millis(10)),
        }
    }
    Ok(())
}

/// What a request is answered with.
enum Reply {
    /// A file's bytes.
    File {
        file: File,
        len: u64,
        content_type: &'static str,
    },
    /// A folder asked for without its trailing slash: the same path with it, so that the
    /// links of its index.html resolve inside the folder.
    Redirect(String),
    /// An error status, with its reason as a short text body.
    Status(u16),
}

/// Answers one request on `stream` and closes it. A malformed request or a client that went
/// away drops the connection without a word: there is no one to tell.
fn handle(stream: TcpStream, root: &Path) -> std::io::Result<()> {
    stream.set_read_timeout(Some(TIMEOUT))?;
    stream.set_write_timeout(Some(TIMEOUT))?;
    let mut reader = BufReader::new((&stream).take(MAX_HEAD));
    let Some((method, target)) = read_head(&mut reader)? else {
        return Ok(());
    };
    let mut out = BufWriter::new(&stream);
    let reply = route(&method, &target, root).unwrap_or_else(Reply::Status);
    write_reply(&mut out, reply, method == "HEAD")?;
    drop(out);
    stream.shutdown(Shutdown::Write)?;
    stream.set_read_timeout(Some(Duration::from_secs(1)))?;
    std::io::copy(&mut (&stream).take(MAX_DRAIN), &mut std::io::sink())?;
    Ok(())
}

/// The method and target of a request's head, its headers read and left unused; `None` for a
/// head that is not HTTP/1, is cut short or is too long.
fn read_head(reader: &mut impl BufRead) -> std::io::Result<Option<(String, String)>> {
    let mut line = Vec::new();
    reader.read_until(b'\n', &mut line)?;
    let Ok(text) = std::str::from_utf8(&line) else {
        return Ok(None);
    };
    let parts: Vec<&str> = text.split_ascii_whitespace().collect();
    let [method, target, version] = parts[..] else {
        return Ok(None);
    };
    if !version.starts_with("HTTP/1.") || !text.ends_with('\n') {
        return Ok(None);
    }
    let request = (method.to_string(), target.to_string());
    loop {
        line.clear();
        if reader.read_until(b'\n', &mut line)? == 0 || !line.ends_with(b"\n") {
            return Ok(None);
        }
        if line == b"\r\n" || line == b"\n" {
            return Ok(Some(request));
        }
    }
}

/// The reply to `method` on `target` (the request line's path, query and all) from `root`: a
/// file or a redirect, else the error status.
fn route(method: &str, target: &str, root: &Path) -> Result<Reply, u16> {
    if method != "GET" && method != "HEAD" {
        return Err(405);
    }
    let target = target.split('#').next().unwrap_or_default();
    let (path, query) = match target.split_once('?') {
        Some((path, query)) => (path, Some(query)),
        None => (target, None),
    };
    if !path.starts_with('/') {
        return Err(400);
    }
    let decoded = percent_decode(path).ok_or(400u16)?;
    let decoded = String::from_utf8(decoded).map_err(|_| 404u16)?;
    let relative = relative_path(&decoded)?;
    let mut found = inside(root, &relative)?;
    if found.is_dir() {
        if !path.ends_with('/') {
            let query = query.map(|q| format!("?{q}")).unwrap_or_default();
            return Ok(Reply::Redirect(format!("{path}/{query}")));
        }
        found = inside(root, &relative.join("index.html"))?;
    }
    let file = File::open(&found).map_err(|_| 404u16)?;
    match file.metadata() {
        Ok(meta) if meta.is_file() => Ok(Reply::File {
            file,
            len: meta.len(),
            content_type: content_type(&found),
        }),
        _ => Err(404),
    }
}

/// The bytes of a percent-encoded path; `None` where a `%` is not followed by two hex digits.
fn percent_decode(s: &str) -> Option<Vec<u8>> {
    let hex = |b: u8| (b as char).to_digit(16);
    let bytes = s.as_bytes();
    let mut out = Vec::with_capacity(bytes.len());
    let mut i = 0;
    while i < bytes.len() {
        if bytes[i] == b'%' {
            let high = hex(*bytes.get(i + 1)?)?;
            let low = hex(*bytes.get(i + 2)?)?;
            out.push((high * 16 + low) as u8);
            i += 3;
        } else {
            out.push(bytes[i]);
            i += 1;
        }
    }
    Some(out)
}

/// A decoded URL path as a path relative to the served folder, each segment a plain name;
/// 403 for one that would climb out of it (`..`) or name a root, drive or other separator.
fn relative_path(decoded: &str) -> Result<PathBuf, u16> {
    let mut relative = PathBuf::new();
    for segment in decoded.split('/') {
        if segment.is_empty() || segment == "." {
            continue;
        }
        if segment.contains(['\\', '\0']) {
            return Err(403);
        }
        let mut parts = Path::new(segment).components();
        match (parts.next(), parts.next()) {
            (Some(Component::Normal(_)), None) => relative.push(segment),
            _ => return Err(403),
        }
    }
    Ok(relative)
}

/// `relative` under `root` with its links followed: 404 where nothing is there, 403 where a
/// link leads out of `root` (itself with its links followed).
fn inside(root: &Path, relative: &Path) -> Result<PathBuf, u16> {
    let found = root.join(relative).canonicalize().map_err(|_| 404u16)?;
    if found.starts_with(root) {
        Ok(found)
    } else {
        Err(403)
    }
}

/// The media type a file is sent as, by its extension. A browser compiles WebAssembly as it
/// arrives (`WebAssembly.instantiateStreaming`) only when it is sent as application/wasm.
fn content_type(path: &Path) -> &'static str {
    let extension = path.extension().and_then(|e| e.to_str()).unwrap_or("");
    match extension.to_ascii_lowercase().as_str() {
        "html" | "htm" => "text/html; charset=utf-8",
        "js" | "mjs" => "text/javascript; charset=utf-8",
        "wasm" => "application/wasm",
        "css" => "text/css; charset=utf-8",
        "json" | "map" => "application/json",
        "csv" => "text/csv; charset=utf-8",
        "toml" | "txt" => "text/plain; charset=utf-8",
        "svg" => "image/svg+xml",
        "png" => "image/png",
        "ico" => "image/x-icon",
        _ => "application/octet-stream",
    }
}

/// The reason phrase of a status this server sends.
fn reason(status: u16) -> &'static str {
    match status {
        200 => "OK",
        301 => "Moved Permanently",
        400 => "Bad Request",
        403 => "Forbidden",
        404 => "Not Found",
        405 => "Method Not Allowed",
        _ => "Error",
    }
}

/// Writes `reply` as an HTTP/1.1 response; without its body for a HEAD request.
fn write_reply(out: &mut impl Write, reply: Reply, head_only: bool) -> std::io::Result<()> {
    match reply {
        Reply::File {
            file,
            len,
            content_type,
        } => {
            write!(
                out,
                "HTTP/1.1 200 OK\r\nContent-Type: {content_type}\r\nContent-Length: {len}\r\n{COMMON}\r\n"
            )?;
            if !head_only {
                std::io::copy(&mut file.take(len), out)?;
            }
        }
        Reply::Redirect(location) => write!(
            out,
            "HTTP/1.1 301 {}\r\nLocation: {location}\r\nContent-Length: 0\r\n{COMMON}\r\n",
            reason(301)
        )?,
        Reply::Status(status) => {
            let body = format!("{status} {}\n", reason(status));
            let allow = if status == 405 {
                "Allow: GET, HEAD\r\n"
            } else {
                ""
            };
            write!(
                out,
                "HTTP/1.1 {status} {}\r\nContent-Type: text/plain; charset=utf-8\r\nContent-Length: {}\r\n{allow}{COMMON}\r\n",
                reason(status),
                body.len()
            )?;
            if !head_only {
                out.write_all(body.as_bytes())?;
            }
        }
    }
    out.flush()
}
