//! The HTTP/1.1 layer: a listening socket, a thread per open connection (at most
//! [`MAX_CONNECTIONS`]), a bound on the requests answered at once, and one bounded buffer per
//! connection that [`httparse`] parses in place.
//!
//! Why a thread per connection: a connection that is idle or sends its head a byte at a time
//! holds only its own thread (a stack's address space and a 17 KiB buffer, no CPU), never one of
//! the few that compute answers; a request that has arrived is answered as soon as one of the
//! `workers` permits is free, however many other connections wait. This is what an event loop
//! gives, without one: the viewer serves a handful of browser tabs, the thread count stays in
//! the hundreds at most, and the handlers are blocking computations that would need threads of
//! their own behind an event loop anyway.
//!
//! Every request is bounded before it is read: its head (request line and headers) must fit in
//! [`MAX_HEAD`] bytes (else 431, or 414 when the request line alone does not fit in
//! [`MAX_TARGET`]), at most [`MAX_HEADERS`] headers, a body of at most [`MAX_BODY`] bytes (GET
//! and HEAD need none; more is 413, a chunked body 411 — the viewer takes no uploads). A
//! connection that sends nothing for [`KEEP_ALIVE`] is closed, and a head must be complete
//! within [`HEAD_TIMEOUT`] of its first byte (slow clients cannot hold a worker).
//! `Content-Length` is read strictly: digits only, one field (else 400; RFC 9110 section 8.6,
//! RFC 9112 section 6.3). The connection persists as RFC 9112 section 9.3 says: HTTP/1.1 unless
//! a `close` option, HTTP/1.0 only with a `keep-alive` option. A handler that
//! panics is caught ([`std::panic::catch_unwind`]) and answered 500: the worker and the server
//! go on.

use std::io::{ErrorKind, Read, Write};
use std::net::{SocketAddr, TcpListener, TcpStream};
use std::panic::AssertUnwindSafe;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::{Arc, Condvar, Mutex};
use std::time::{Duration, Instant};

/// Most bytes of a request head (request line and headers).
pub const MAX_HEAD: usize = 16 * 1024;
/// Most bytes of a request target (path and query).
pub const MAX_TARGET: usize = 8 * 1024;
/// Most header fields of a request.
pub const MAX_HEADERS: usize = 48;
/// Most bytes of a request body (read and dropped: no endpoint takes one).
pub const MAX_BODY: usize = 1024;
/// An idle keep-alive connection is closed after this long.
pub const KEEP_ALIVE: Duration = Duration::from_secs(5);
/// A request head must arrive within this time of its first byte.
pub const HEAD_TIMEOUT: Duration = Duration::from_secs(10);
/// How often a waiting connection looks at the stop flag.
const POLL: Duration = Duration::from_millis(200);
/// Most connections open at once; a further one is answered 503 and closed.
pub const MAX_CONNECTIONS: usize = 512;
/// The stack of a connection's thread: what a handler needs (rayon's threads do the wide work,
/// on stacks of their own), far below the platform's default of 2-8 MiB.
const CONNECTION_STACK: usize = 1 << 20;

/// A parsed request: method, path (still percent-encoded), decoded query pairs in order, and the
/// headers (names in lower case).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Request {
    /// `GET`, `HEAD`, ...
    pub method: String,
    /// The path, without the query, as sent.
    pub path: String,
    /// The raw query string (after `?`), as sent; empty when none.
    pub query: String,
    /// Header fields, names in lower case, in order.
    pub headers: Vec<(String, String)>,
}

impl Request {
    /// The first header of that (lower-case) name.
    pub fn header(&self, name: &str) -> Option<&str> {
        self.headers
            .iter()
            .find(|(n, _)| n == name)
            .map(|(_, v)| v.as_str())
    }

    /// How many headers of that (lower-case) name.
    pub fn header_count(&self, name: &str) -> usize {
        self.headers.iter().filter(|(n, _)| n == name).count()
    }
}

/// A response: status, content type, body and extra header fields.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Response {
    /// HTTP status code.
    pub status: u16,
    /// `Content-Type`.
    pub content_type: String,
    /// The body (for HEAD, only its length is sent).
    pub body: Vec<u8>,
    /// Further header fields.
    pub headers: Vec<(String, String)>,
}

impl Response {
    /// A response with a body.
    pub fn new(status: u16, content_type: &str, body: Vec<u8>) -> Self {
        Self {
            status,
            content_type: content_type.to_string(),
            body,
            headers: Vec::new(),
        }
    }

    /// A JSON body.
    pub fn json(status: u16, value: &serde_json::Value) -> Self {
        // Serialising a `Value` cannot fail (its map keys are strings).
        let mut text = serde_json::to_string(value).unwrap_or_default();
        text.push('\n');
        Self::new(status, "application/json", text.into_bytes())
    }

    /// A JSON error `{"error": message}`.
    pub fn error(status: u16, message: &str) -> Self {
        Self::json(status, &serde_json::json!({ "error": message }))
    }

    /// Adds a header field.
    pub fn with_header(mut self, name: &str, value: impl Into<String>) -> Self {
        self.headers.push((name.to_string(), value.into()));
        self
    }
}

/// The reason phrase of a status.
pub fn reason(status: u16) -> &'static str {
    match status {
        200 => "OK",
        400 => "Bad Request",
        403 => "Forbidden",
        404 => "Not Found",
        405 => "Method Not Allowed",
        409 => "Conflict",
        411 => "Length Required",
        413 => "Content Too Large",
        414 => "URI Too Long",
        431 => "Request Header Fields Too Large",
        500 => "Internal Server Error",
        503 => "Service Unavailable",
        _ => "Unknown",
    }
}

/// What answers requests: called on a worker thread, for every request, with nothing shared
/// but `&self`.
pub trait Handler: Send + Sync + 'static {
    /// The response to `request`.
    fn handle(&self, request: &Request) -> Response;
}

/// Stops a running server: the acceptor stops taking connections, the workers finish the
/// request they are answering and close their connections.
#[derive(Debug, Clone)]
pub struct ShutdownHandle {
    stop: Arc<AtomicBool>,
    wake: SocketAddr,
}

impl ShutdownHandle {
    /// Asks the server to stop (returns at once; [`serve`] returns when it has stopped).
    pub fn shutdown(&self) {
        self.stop.store(true, Ordering::SeqCst);
        // The acceptor is blocked in accept(): a connection of our own wakes it up.
        let _ = TcpStream::connect_timeout(&self.wake, Duration::from_secs(1));
    }

    /// Whether a stop was asked for.
    pub fn is_stopping(&self) -> bool {
        self.stop.load(Ordering::SeqCst)
    }
}

/// A handle for `listener` (call before [`serve`]).
pub fn shutdown_handle(listener: &TcpListener) -> std::io::Result<ShutdownHandle> {
    let mut wake = listener.local_addr()?;
    if wake.ip().is_unspecified() {
        wake.set_ip(if wake.is_ipv4() {
            std::net::Ipv4Addr::LOCALHOST.into()
        } else {
            std::net::Ipv6Addr::LOCALHOST.into()
        });
    }
    Ok(ShutdownHandle {
        stop: Arc::new(AtomicBool::new(false)),
        wake,
    })
}

/// Serves `listener` until `stop`: each connection on a thread of its own (at most
/// `max_connections` at once, [`MAX_CONNECTIONS`] by default; a further one is answered 503 and
/// closed), at most `workers` requests answered at once. Returns when the server stops, after
/// every connection has ended.
pub fn serve(
    listener: TcpListener,
    handler: Arc<dyn Handler>,
    workers: usize,
    max_connections: usize,
    stop: &ShutdownHandle,
) -> std::io::Result<()> {
    let permits = Arc::new(Permits::new(workers.max(1)));
    let open = Arc::new(AtomicUsize::new(0));
    let mut threads: Vec<std::thread::JoinHandle<()>> = Vec::new();
    for conn in listener.incoming() {
        if stop.is_stopping() {
            break;
        }
        threads.retain(|t| !t.is_finished());
        match conn {
            Ok(mut stream) => {
                if open.load(Ordering::SeqCst) >= max_connections.max(1) {
                    refuse_busy(&mut stream, max_connections);
                    continue;
                }
                let slot = OpenSlot::take(&open);
                let (handler, stop, permits) =
                    (Arc::clone(&handler), stop.clone(), Arc::clone(&permits));
                let spawned = std::thread::Builder::new()
                    .name("skylum-view-conn".into())
                    .stack_size(CONNECTION_STACK)
                    .spawn(move || {
                        let _slot = slot;
                        serve_connection(stream, handler.as_ref(), &stop, &permits);
                    });
                match spawned {
                    Ok(t) => threads.push(t),
                    // No thread to be had (the system's limit): the connection is dropped, its
                    // slot freed with the closure; the server goes on.
                    Err(_) => std::thread::sleep(Duration::from_millis(10)),
                }
            }
            // A connection that failed before it was accepted (reset, out of descriptors for a
            // moment): wait a little and go on.
            Err(_) => std::thread::sleep(Duration::from_millis(10)),
        }
    }
    for t in threads {
        let _ = t.join();
    }
    Ok(())
}

/// One of the connection places, given back when the connection's thread ends.
struct OpenSlot(Arc<AtomicUsize>);

impl OpenSlot {
    fn take(open: &Arc<AtomicUsize>) -> Self {
        open.fetch_add(1, Ordering::SeqCst);
        Self(Arc::clone(open))
    }
}

impl Drop for OpenSlot {
    fn drop(&mut self) {
        self.0.fetch_sub(1, Ordering::SeqCst);
    }
}

/// A connection beyond the bound: 503 with `Retry-After`, then closed (RFC 9110
/// section 15.6.4). The write is tiny and the socket new, so it does not block the acceptor.
fn refuse_busy(stream: &mut TcpStream, max: usize) {
    let _ = stream.set_write_timeout(Some(Duration::from_millis(200)));
    let body = format!("{{\"error\":\"too many connections: at most {max} open at once\"}}");
    let _ = write!(
        stream,
        "HTTP/1.1 503 Service Unavailable\r\nContent-Type: application/json\r\n\
         Content-Length: {}\r\nRetry-After: 1\r\nConnection: close\r\n\r\n{body}",
        body.len()
    );
}

/// At most `n` requests answered at once (a counting semaphore).
struct Permits {
    free: Mutex<usize>,
    freed: Condvar,
}

impl Permits {
    fn new(n: usize) -> Self {
        Self {
            free: Mutex::new(n),
            freed: Condvar::new(),
        }
    }

    /// Waits for a free permit; it is given back when the guard drops.
    fn acquire(&self) -> Permit<'_> {
        // A poisoned lock means a thread panicked while holding it, which only these few lines
        // do not: go on with the count.
        let mut free = self.free.lock().unwrap_or_else(|p| p.into_inner());
        while *free == 0 {
            free = self.freed.wait(free).unwrap_or_else(|p| p.into_inner());
        }
        *free -= 1;
        Permit(self)
    }
}

struct Permit<'a>(&'a Permits);

impl Drop for Permit<'_> {
    fn drop(&mut self) {
        *self.0.free.lock().unwrap_or_else(|p| p.into_inner()) += 1;
        self.0.freed.notify_one();
    }
}

/// Answers the requests of one connection, one after another, until it closes, stays idle for
/// [`KEEP_ALIVE`], breaks a bound, or the server stops.
fn serve_connection(
    mut stream: TcpStream,
    handler: &dyn Handler,
    stop: &ShutdownHandle,
    permits: &Permits,
) {
    let _ = stream.set_nodelay(true);
    let _ = stream.set_read_timeout(Some(POLL));
    let _ = stream.set_write_timeout(Some(Duration::from_secs(30)));
    let mut buf = vec![0u8; MAX_HEAD + MAX_BODY];
    let mut filled = 0usize;
    let mut waiting_since = Instant::now();
    loop {
        if filled > 0 {
            match parse_head(&buf[..filled]) {
                Head::Complete(request, head_len, body_len, persistent) => {
                    // Read (and drop) the body, which is bounded by MAX_BODY < MAX_HEAD.
                    let total = head_len + body_len;
                    while filled < total {
                        match stream.read(&mut buf[filled..total]) {
                            Ok(0) => return,
                            Ok(k) => filled += k,
                            Err(e) if is_timeout(&e) => {
                                if stop.is_stopping() || waiting_since.elapsed() > HEAD_TIMEOUT {
                                    return;
                                }
                            }
                            Err(_) => return,
                        }
                    }
                    let keep_alive = persistent && !stop.is_stopping();
                    let response = {
                        let _permit = permits.acquire();
                        answer(handler, &request)
                    };
                    // A refused request (another site, a wrong method) gets no second chance on
                    // the same connection.
                    let keep_alive = keep_alive && !matches!(response.status, 403 | 405);
                    if write_response(&mut stream, &request, &response, keep_alive).is_err()
                        || !keep_alive
                    {
                        return;
                    }
                    buf.copy_within(total..filled, 0);
                    filled -= total;
                    waiting_since = Instant::now();
                    continue;
                }
                Head::Refused(status, message) => {
                    let r = Response::error(status, &message);
                    let _ = write_raw(&mut stream, &r, false, false);
                    return;
                }
                Head::Partial => {}
            }
        }
        match stream.read(&mut buf[filled..]) {
            Ok(0) => return,
            Ok(k) => {
                if filled == 0 {
                    waiting_since = Instant::now();
                }
                filled += k;
            }
            Err(e) if is_timeout(&e) => {
                let limit = if filled == 0 {
                    KEEP_ALIVE
                } else {
                    HEAD_TIMEOUT
                };
                if stop.is_stopping() || waiting_since.elapsed() > limit {
                    return;
                }
            }
            Err(_) => return,
        }
    }
}

fn is_timeout(e: &std::io::Error) -> bool {
    matches!(e.kind(), ErrorKind::WouldBlock | ErrorKind::TimedOut)
}

/// The handler's response, or 500 when it panicked.
fn answer(handler: &dyn Handler, request: &Request) -> Response {
    std::panic::catch_unwind(AssertUnwindSafe(|| handler.handle(request))).unwrap_or_else(|_| {
        Response::error(
            500,
            "internal error: the request failed inside the server (a bug; the server goes on)",
        )
    })
}

/// What the bytes so far hold.
#[derive(Debug)]
pub enum Head {
    /// A whole head: the request, the head's length, the body's length, and whether the
    /// connection persists after the response (RFC 9112 section 9.3).
    Complete(Request, usize, usize, bool),
    /// More bytes are needed.
    Partial,
    /// A request that is refused before it is handled: status and message.
    Refused(u16, String),
}

/// Parses a request head from the start of `bytes` (all of the buffer read so far). Public for
/// the fuzz tests (`crates/skylum-cli/tests/fuzz.rs`), which feed it mutated requests.
pub fn parse_head(bytes: &[u8]) -> Head {
    let mut headers = [httparse::EMPTY_HEADER; MAX_HEADERS];
    let mut req = httparse::Request::new(&mut headers);
    let status = match req.parse(bytes) {
        Ok(s) => s,
        Err(httparse::Error::TooManyHeaders) => {
            return Head::Refused(
                431,
                format!("too many header fields: at most {MAX_HEADERS}"),
            )
        }
        Err(e) => return Head::Refused(400, format!("malformed request: {e}")),
    };
    let line_end = bytes.iter().position(|&b| b == b'\n');
    let target_too_long = match (req.path, line_end) {
        (Some(p), _) => p.len() > MAX_TARGET,
        (None, Some(_)) => false,
        (None, None) => bytes.len() > MAX_TARGET + 32,
    };
    if target_too_long {
        return Head::Refused(
            414,
            format!("request target too long: at most {MAX_TARGET} bytes"),
        );
    }
    let head_len = match status {
        httparse::Status::Complete(n) if n > MAX_HEAD => {
            return Head::Refused(
                431,
                format!("request head too large: at most {MAX_HEAD} bytes"),
            )
        }
        httparse::Status::Complete(n) => n,
        httparse::Status::Partial => {
            return if bytes.len() >= MAX_HEAD {
                Head::Refused(
                    431,
                    format!("request head too large: at most {MAX_HEAD} bytes"),
                )
            } else {
                Head::Partial
            };
        }
    };
    let target = req.path.unwrap_or("/");
    let (path, query) = match target.split_once('?') {
        Some((p, q)) => (p, q),
        None => (target, ""),
    };
    let mut fields = Vec::with_capacity(req.headers.len());
    for h in req.headers.iter() {
        let Ok(value) = std::str::from_utf8(h.value) else {
            return Head::Refused(400, format!("header {} is not UTF-8", h.name));
        };
        fields.push((h.name.to_ascii_lowercase(), value.trim().to_string()));
    }
    let request = Request {
        method: req.method.unwrap_or("").to_string(),
        path: path.to_string(),
        query: query.to_string(),
        headers: fields,
    };
    if request.header("transfer-encoding").is_some() {
        return Head::Refused(
            411,
            "a request body is not accepted (no chunked transfer); send Content-Length".into(),
        );
    }
    let body_len = match content_length(&request) {
        Ok(n) => n,
        Err((status, message)) => return Head::Refused(status, message),
    };
    let persistent = persists(&request, req.version.unwrap_or(1));
    Head::Complete(request, head_len, body_len, persistent)
}

/// The body's length from `Content-Length`, or the refusal (status, message).
///
/// RFC 9110 section 8.6: `Content-Length = 1*DIGIT`, so a sign (`+5`), a space inside, a
/// fraction or an empty value is refused with 400 (Rust's `parse` would take `+5`). RFC 9112
/// section 6.3 (item 5): a repeated field or a list of values is an unrecoverable framing error,
/// so two fields, even `0` and `0`, are refused with 400 (a recipient MAY accept identical
/// values; this server, the front of nothing, takes the strict reading). Digits worth more than
/// [`MAX_BODY`] are 413.
fn content_length(request: &Request) -> Result<usize, (u16, String)> {
    let Some(v) = request.header("content-length") else {
        return Ok(0);
    };
    let count = request.header_count("content-length");
    if count > 1 {
        return Err((
            400,
            format!("{count} Content-Length fields: exactly one is allowed (RFC 9112 section 6.3)"),
        ));
    }
    if v.is_empty() || !v.bytes().all(|b| b.is_ascii_digit()) {
        return Err((
            400,
            format!("bad Content-Length '{v}': expected digits only (RFC 9110 section 8.6)"),
        ));
    }
    // Digits only: a failure here is an overflow, a body far too large.
    match v.parse::<usize>() {
        Ok(n) if n <= MAX_BODY => Ok(n),
        _ => Err((
            413,
            format!("request body too large: at most {MAX_BODY} bytes"),
        )),
    }
}

/// Whether the connection stays open after the response (RFC 9112 section 9.3): a `close`
/// option in any `Connection` field (a comma-separated list of case-insensitive options, RFC
/// 9110 section 7.6.1) closes it; otherwise HTTP/1.1 persists, and HTTP/1.0 persists only with
/// a `keep-alive` option (HTTP/1.0 closes by default).
fn persists(request: &Request, minor_version: u8) -> bool {
    let has = |option: &str| {
        request
            .headers
            .iter()
            .filter(|(n, _)| n == "connection")
            .flat_map(|(_, v)| v.split(','))
            .any(|o| o.trim().eq_ignore_ascii_case(option))
    };
    if has("close") {
        return false;
    }
    minor_version >= 1 || has("keep-alive")
}

fn write_response(
    stream: &mut TcpStream,
    request: &Request,
    response: &Response,
    keep_alive: bool,
) -> std::io::Result<()> {
    write_raw(stream, response, keep_alive, request.method == "HEAD")
}

fn write_raw(
    stream: &mut TcpStream,
    r: &Response,
    keep_alive: bool,
    head_only: bool,
) -> std::io::Result<()> {
    let mut head = format!(
        "HTTP/1.1 {} {}\r\nContent-Type: {}\r\nContent-Length: {}\r\nX-Content-Type-Options: nosniff\r\nReferrer-Policy: no-referrer\r\nConnection: {}\r\n",
        r.status,
        reason(r.status),
        r.content_type,
        r.body.len(),
        if keep_alive { "keep-alive" } else { "close" }
    );
    for (n, v) in &r.headers {
        head.push_str(n);
        head.push_str(": ");
        head.push_str(v);
        head.push_str("\r\n");
    }
    head.push_str("\r\n");
    if head_only || r.body.len() < 64 * 1024 {
        let mut all = head.into_bytes();
        if !head_only {
            all.extend_from_slice(&r.body);
        }
        stream.write_all(&all)?;
    } else {
        stream.write_all(head.as_bytes())?;
        stream.write_all(&r.body)?;
    }
    stream.flush()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn heads_are_parsed_and_bounded() {
        let Head::Complete(r, n, 0, true) =
            parse_head(b"GET /api/sky?spec=a%20b HTTP/1.1\r\nHost: x\r\n\r\nrest")
        else {
            panic!("expected a whole head")
        };
        assert_eq!(
            (r.path.as_str(), r.query.as_str()),
            ("/api/sky", "spec=a%20b")
        );
        assert_eq!(r.header("host"), Some("x"));
        assert_eq!(n, 45);
        assert!(matches!(parse_head(b"GET / HTTP/1.1\r\nHo"), Head::Partial));
        let long = format!("GET /{} HTTP/1.1\r\n\r\n", "a".repeat(MAX_TARGET + 1));
        assert!(matches!(parse_head(long.as_bytes()), Head::Refused(414, _)));
        let big = format!("GET / HTTP/1.1\r\nX: {}", "a".repeat(MAX_HEAD));
        assert!(matches!(parse_head(big.as_bytes()), Head::Refused(431, _)));
        let body = b"GET / HTTP/1.1\r\nContent-Length: 5000\r\n\r\n";
        assert!(matches!(parse_head(body), Head::Refused(413, _)));
        assert!(matches!(
            parse_head(b"\x01\x02 / HTTP/1.1\r\n\r\n"),
            Head::Refused(400, _)
        ));
    }

    fn status_of(head: &str) -> Option<u16> {
        match parse_head(head.as_bytes()) {
            Head::Refused(s, _) => Some(s),
            Head::Complete(..) => None,
            Head::Partial => Some(0),
        }
    }

    #[test]
    fn content_length_is_digits_only_and_said_once() {
        let with = |fields: &str| format!("GET / HTTP/1.1\r\nHost: x\r\n{fields}\r\n");
        for bad in ["+5", "-0", " 5 5", "5.0", "0x5", "5,5", "0, 0", ""] {
            assert_eq!(
                status_of(&with(&format!("Content-Length: {bad}\r\n"))),
                Some(400),
                "{bad:?}"
            );
        }
        assert_eq!(
            status_of(&with("Content-Length: 0\r\nContent-Length: 0\r\n")),
            Some(400)
        );
        assert_eq!(
            status_of(&with("Content-Length: 3\r\ncontent-length: 5000\r\n")),
            Some(400)
        );
        assert_eq!(
            status_of(&with("Content-Length: 99999999999999999999999\r\n")),
            Some(413)
        );
        let Head::Complete(_, _, 5, _) = parse_head(with("Content-Length: 5\r\n").as_bytes())
        else {
            panic!("Content-Length: 5 is a body of 5")
        };
    }

    #[test]
    fn http_1_0_closes_unless_asked_to_keep_alive() {
        let persistent = |head: &str| match parse_head(head.as_bytes()) {
            Head::Complete(_, _, _, p) => p,
            other => panic!("{other:?}"),
        };
        assert!(!persistent("GET / HTTP/1.0\r\nHost: x\r\n\r\n"));
        assert!(persistent(
            "GET / HTTP/1.0\r\nHost: x\r\nConnection: Keep-Alive\r\n\r\n"
        ));
        assert!(persistent("GET / HTTP/1.1\r\nHost: x\r\n\r\n"));
        assert!(!persistent(
            "GET / HTTP/1.1\r\nHost: x\r\nConnection: close\r\n\r\n"
        ));
        assert!(!persistent(
            "GET / HTTP/1.1\r\nHost: x\r\nConnection: keep-alive, Close\r\n\r\n"
        ));
        assert!(!persistent(
            "GET / HTTP/1.0\r\nHost: x\r\nConnection: keep-alive\r\nConnection: close\r\n\r\n"
        ));
    }
}
