//! The server's strict readings of HTTP over real sockets (issue 24, item 5): `Content-Length`
//! is digits only and said once (RFC 9110 section 8.6, RFC 9112 section 6.3), an HTTP/1.0
//! request closes its connection unless it asks for keep-alive (RFC 9112 section 9.3), and a
//! `client` or `slot` longer than 64 bytes is refused with or without `seq` (API.md).

use skylum_view::{Config, Server, ShutdownHandle};
use std::io::{Read, Write};
use std::net::TcpStream;
use std::thread::JoinHandle;
use std::time::{Duration, Instant};

/// A running server; stopped (and joined) when dropped.
struct Running {
    port: u16,
    stop: ShutdownHandle,
    join: Option<JoinHandle<std::io::Result<()>>>,
}

impl Drop for Running {
    fn drop(&mut self) {
        self.stop.shutdown();
        if let Some(j) = self.join.take() {
            j.join().unwrap().unwrap();
        }
    }
}

fn start() -> Running {
    let server = Server::bind(Config::default()).unwrap();
    let port = server.local_addr().port();
    let (stop, join) = server.spawn();
    Running {
        port,
        stop,
        join: Some(join),
    }
}

/// The status line's code and the head's lines (lower case) of the first response in `bytes`.
fn head_of(bytes: &[u8]) -> (u16, String) {
    let text = String::from_utf8_lossy(bytes);
    let end = text.find("\r\n\r\n").expect("a whole response head");
    let head = text[..end].to_ascii_lowercase();
    let status = head
        .split(' ')
        .nth(1)
        .and_then(|s| s.parse().ok())
        .expect("a status code");
    (status, head)
}

/// Sends `bytes` on a new connection and reads until the server closes it (or 3 s pass);
/// returns the status, the lower-case head, and how long the server took to close.
fn exchange(port: u16, bytes: &[u8]) -> (u16, String, Duration) {
    let mut s = TcpStream::connect(("127.0.0.1", port)).unwrap();
    s.set_read_timeout(Some(Duration::from_secs(3))).unwrap();
    let _ = s.write_all(bytes);
    let t = Instant::now();
    let mut out = Vec::new();
    let mut chunk = [0u8; 4096];
    loop {
        match s.read(&mut chunk) {
            Ok(0) => break,
            Ok(k) => out.extend_from_slice(&chunk[..k]),
            Err(_) => break,
        }
    }
    let (status, head) = head_of(&out);
    (status, head, t.elapsed())
}

fn request(port: u16, version: &str, fields: &str) -> Vec<u8> {
    format!("GET /api/info HTTP/{version}\r\nHost: 127.0.0.1:{port}\r\n{fields}\r\n").into_bytes()
}

#[test]
fn content_length_with_a_sign_is_refused() {
    let s = start();
    let p = s.port;
    for v in ["+5", "+0", "-0", "5 5", "0x5"] {
        let body = format!("Content-Length: {v}\r\nConnection: close\r\n");
        let (status, _, _) = exchange(p, &request(p, "1.1", &body));
        assert_eq!(status, 400, "Content-Length: {v}");
    }
    let (status, _, _) = exchange(
        p,
        &request(p, "1.1", "Content-Length: 0\r\nConnection: close\r\n"),
    );
    assert_eq!(status, 200);
}

#[test]
fn two_content_lengths_are_400_not_413() {
    let s = start();
    let p = s.port;
    for (a, b) in [("0", "0"), ("3", "3"), ("0", "5000")] {
        let fields = format!("Content-Length: {a}\r\nContent-Length: {b}\r\nConnection: close\r\n");
        let (status, _, _) = exchange(p, &request(p, "1.1", &fields));
        assert_eq!(status, 400, "Content-Length {a} and {b}");
    }
}

#[test]
fn http_1_0_without_keep_alive_is_answered_close_and_closed() {
    let s = start();
    let p = s.port;
    let (status, head, took) = exchange(p, &request(p, "1.0", ""));
    assert_eq!(status, 200);
    assert!(head.contains("\r\nconnection: close"), "{head}");
    // Closed after the response, not after the 5 s keep-alive.
    assert!(took < Duration::from_secs(2), "closed after {took:?}");
}

#[test]
fn http_1_0_with_keep_alive_keeps_the_connection() {
    let s = start();
    let p = s.port;
    let mut c = TcpStream::connect(("127.0.0.1", p)).unwrap();
    c.set_read_timeout(Some(Duration::from_secs(3))).unwrap();
    let first = request(p, "1.0", "Connection: keep-alive\r\n");
    let last = request(p, "1.0", "");
    c.write_all(&[first, last].concat()).unwrap();
    let mut out = Vec::new();
    let _ = c.read_to_end(&mut out);
    let text = String::from_utf8_lossy(&out).to_ascii_lowercase();
    assert_eq!(text.matches("http/1.1 200").count(), 2, "{text}");
    assert!(text.contains("connection: keep-alive"), "{text}");
    assert!(text.contains("connection: close"), "{text}");
}

#[test]
fn a_client_of_65_bytes_is_refused() {
    let s = start();
    let p = s.port;
    let target = |client: &str, extra: &str| {
        format!(
            "GET /api/map.png?spec=cie:type=12&sun_zenith=60&sun_azimuth=30&bare=1&size=16&client={client}{extra} HTTP/1.1\r\nHost: 127.0.0.1:{p}\r\nConnection: close\r\n\r\n"
        )
        .into_bytes()
    };
    let c64 = "c".repeat(64);
    let c65 = "c".repeat(65);
    assert_eq!(exchange(p, &target(&c64, "")).0, 200);
    assert_eq!(exchange(p, &target(&c64, "&slot=a&seq=1")).0, 200);
    assert_eq!(exchange(p, &target(&c65, "")).0, 400);
    assert_eq!(exchange(p, &target(&c65, "&slot=a&seq=1")).0, 400);
    assert_eq!(
        exchange(p, &target("c", &format!("&slot={c65}"))).0,
        400,
        "a slot of 65 bytes"
    );
}
