//! Shared by the viewer's tests: a `penumbra view` server on a free
//! loopback port, and a minimal HTTP/1.1 client (std only) for it and for
//! ChromeDriver.

#![allow(dead_code)]

use std::io::{BufRead, BufReader, Read, Write};
use std::net::TcpStream;
use std::process::{Child, Command, Stdio};
use std::sync::mpsc;
use std::time::Duration;

use serde_json::Value;

/// A running `penumbra view`, killed when dropped.
pub struct ViewServer {
    child: Child,
    /// Its port on 127.0.0.1.
    pub port: u16,
    /// Its URL, `http://127.0.0.1:PORT/`.
    pub url: String,
}

impl ViewServer {
    /// Start `penumbra view ARGS --port 0` and wait (up to `timeout`) for the
    /// line that announces its URL.
    pub fn start(args: &[&str], timeout: Duration) -> ViewServer {
        let mut child = Command::new(env!("CARGO_BIN_EXE_penumbra"))
            .arg("view")
            .args(args)
            .args(["--port", "0"])
            .stdout(Stdio::piped())
            .stderr(Stdio::inherit())
            .spawn()
            .expect("penumbra view starts");
        let stdout = child.stdout.take().expect("piped stdout");
        let (tx, rx) = mpsc::channel();
        std::thread::spawn(move || {
            for line in BufReader::new(stdout).lines() {
                let Ok(line) = line else { break };
                let _ = tx.send(line);
            }
        });
        let line = match rx.recv_timeout(timeout) {
            Ok(line) => line,
            Err(e) => {
                let _ = child.kill();
                panic!("penumbra view {args:?} printed no URL within {timeout:?}: {e}");
            }
        };
        let url = line
            .split_whitespace()
            .find(|w| w.starts_with("http://"))
            .unwrap_or_else(|| panic!("no URL in {line:?}"))
            .to_string();
        let port = url
            .trim_start_matches("http://127.0.0.1:")
            .trim_end_matches('/')
            .parse()
            .unwrap_or_else(|_| panic!("no port in {url}"));
        ViewServer { child, port, url }
    }

    /// `GET path`: status and body.
    pub fn get(&self, path: &str) -> (u16, Vec<u8>) {
        request(self.port, "GET", path, None)
    }

    /// `POST path` with a body: status and body.
    pub fn post(&self, path: &str, body: &str) -> (u16, Vec<u8>) {
        request(self.port, "POST", path, Some(body.as_bytes()))
    }

    /// `GET path` answered with JSON.
    pub fn get_json(&self, path: &str) -> (u16, Value) {
        let (status, body) = self.get(path);
        (status, parse(path, &body))
    }

    /// `POST path` answered with JSON.
    pub fn post_json(&self, path: &str, body: &Value) -> (u16, Value) {
        let (status, bytes) = self.post(path, &body.to_string());
        (status, parse(path, &bytes))
    }

    /// The child process, to signal or wait for.
    pub fn child(&mut self) -> &mut Child {
        &mut self.child
    }

    /// Send Ctrl-C (SIGINT) and wait up to `within` for the server to exit.
    #[cfg(unix)]
    pub fn interrupt(&mut self, within: Duration) -> std::process::ExitStatus {
        let pid = self.child.id() as i32;
        // SAFETY: sending a signal to our own child process.
        assert_eq!(unsafe { libc::kill(pid, libc::SIGINT) }, 0);
        let start = std::time::Instant::now();
        loop {
            if let Some(status) = self.child.try_wait().expect("child state") {
                return status;
            }
            assert!(
                start.elapsed() < within,
                "still running {within:?} after Ctrl-C"
            );
            std::thread::sleep(Duration::from_millis(50));
        }
    }
}

/// The numbers of a JSON array.
pub fn numbers(v: &Value) -> Vec<f64> {
    v.as_array()
        .expect("an array")
        .iter()
        .map(|x| x.as_f64().expect("a number"))
        .collect()
}

impl Drop for ViewServer {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

fn parse(what: &str, body: &[u8]) -> Value {
    serde_json::from_slice(body).unwrap_or_else(|e| {
        panic!(
            "{what}: not JSON ({e}): {}",
            String::from_utf8_lossy(&body[..body.len().min(300)])
        )
    })
}

/// One HTTP/1.1 request to 127.0.0.1:`port` (connection closed after it):
/// the status and the body (chunked bodies decoded).
pub fn request(port: u16, method: &str, path: &str, body: Option<&[u8]>) -> (u16, Vec<u8>) {
    request_with(port, method, path, body, &[])
}

/// [`request`] with `headers` added, or replacing the default `Host` and
/// `Content-Type` (an empty value leaves the header out).
pub fn request_with(
    port: u16,
    method: &str,
    path: &str,
    body: Option<&[u8]>,
    headers: &[(&str, &str)],
) -> (u16, Vec<u8>) {
    let mut stream = TcpStream::connect(("127.0.0.1", port)).expect("connects");
    stream
        .set_read_timeout(Some(Duration::from_secs(600)))
        .expect("timeout set");
    let body = body.unwrap_or(b"");
    let host = format!("127.0.0.1:{port}");
    let mut fields: Vec<(String, String)> = vec![
        ("Host".into(), host),
        ("Connection".into(), "close".into()),
        ("Content-Type".into(), "application/json".into()),
        ("Content-Length".into(), body.len().to_string()),
    ];
    for (name, value) in headers {
        fields.retain(|(n, _)| !n.eq_ignore_ascii_case(name));
        if !value.is_empty() {
            fields.push((name.to_string(), value.to_string()));
        }
    }
    let mut head = format!("{method} {path} HTTP/1.1\r\n");
    for (name, value) in fields {
        head.push_str(&format!("{name}: {value}\r\n"));
    }
    head.push_str("\r\n");
    stream.write_all(head.as_bytes()).expect("request sent");
    stream.write_all(body).expect("body sent");
    // Read the head, then exactly the body it announces: a server may keep
    // the connection open despite `Connection: close` (ChromeDriver does).
    let mut raw = Vec::new();
    let mut buf = [0u8; 65536];
    let split = loop {
        if let Some(k) = raw.windows(4).position(|w| w == b"\r\n\r\n") {
            break k;
        }
        let n = stream.read(&mut buf).expect("response read");
        assert!(
            n > 0,
            "{method} {path}: connection closed before the response's head ended"
        );
        raw.extend_from_slice(&buf[..n]);
    };
    let head = String::from_utf8_lossy(&raw[..split]).to_ascii_lowercase();
    let status: u16 = head
        .split_whitespace()
        .nth(1)
        .and_then(|s| s.parse().ok())
        .unwrap_or_else(|| panic!("{method} {path}: bad status line in {head:?}"));
    let header = |name: &str| {
        head.lines()
            .find_map(|l| l.strip_prefix(name).map(|v| v.trim().to_string()))
    };
    let mut body = raw[split + 4..].to_vec();
    if let Some(len) = header("content-length:").and_then(|v| v.parse::<usize>().ok()) {
        while body.len() < len {
            let n = stream.read(&mut buf).expect("response body read");
            assert!(
                n > 0,
                "{method} {path}: body shorter than its Content-Length"
            );
            body.extend_from_slice(&buf[..n]);
        }
        body.truncate(len);
        return (status, body);
    }
    if header("transfer-encoding:").is_some_and(|v| v.contains("chunked")) {
        while !body.ends_with(b"0\r\n\r\n") {
            let n = stream.read(&mut buf).expect("response body read");
            if n == 0 {
                break;
            }
            body.extend_from_slice(&buf[..n]);
        }
        return (status, dechunk(&body));
    }
    stream.read_to_end(&mut body).expect("response body read");
    (status, body)
}

fn dechunk(mut data: &[u8]) -> Vec<u8> {
    let mut out = Vec::new();
    loop {
        let Some(eol) = data.windows(2).position(|w| w == b"\r\n") else {
            return out;
        };
        let size = usize::from_str_radix(
            String::from_utf8_lossy(&data[..eol])
                .split(';')
                .next()
                .unwrap_or("0")
                .trim(),
            16,
        )
        .unwrap_or(0);
        if size == 0 {
            return out;
        }
        out.extend_from_slice(&data[eol + 2..eol + 2 + size]);
        data = &data[eol + 4 + size..];
    }
}
