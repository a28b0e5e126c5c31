//! Idle and slow connections do not delay a request that has arrived: with many connections
//! open that send nothing, and many that send their head a byte at a time, `GET /api/info` and
//! a 512 px map are answered at once (before, each such connection held one of 12 workers
//! until its timeout: 100 idle sockets delayed `/api/info` by 40 s). The times are printed
//! (`-- --nocapture`); the bound asserted is loose on purpose (a test, not a benchmark): far
//! below what the old design took, far above what the new one needs.

use skylum_view::{Config, Server};
use std::io::{Read, Write};
use std::net::TcpStream;
use std::time::{Duration, Instant};

fn request(port: u16, target: &str) -> (u16, usize) {
    let mut s = TcpStream::connect(("127.0.0.1", port)).unwrap();
    s.set_read_timeout(Some(Duration::from_secs(60))).unwrap();
    write!(
        s,
        "GET {target} HTTP/1.1\r\nHost: 127.0.0.1:{port}\r\nConnection: close\r\n\r\n"
    )
    .unwrap();
    let mut buf = Vec::new();
    s.read_to_end(&mut buf).unwrap();
    let text = String::from_utf8_lossy(&buf);
    let status = text
        .split_whitespace()
        .nth(1)
        .and_then(|c| c.parse().ok())
        .unwrap_or(0);
    (status, buf.len())
}

#[test]
fn idle_and_dripping_connections_do_not_delay_a_request() {
    let server = Server::bind(Config::default()).unwrap();
    let port = server.local_addr().port();
    let (stop, join) = server.spawn();
    // A warm-up: the first map computes what later ones reuse.
    assert_eq!(request(port, "/api/info").0, 200);
    let idle: Vec<TcpStream> = (0..100)
        .map(|_| TcpStream::connect(("127.0.0.1", port)).unwrap())
        .collect();
    let dripping = std::sync::Arc::new(std::sync::atomic::AtomicBool::new(true));
    let drips: Vec<_> = (0..50)
        .map(|_| {
            let go = std::sync::Arc::clone(&dripping);
            std::thread::spawn(move || {
                let mut s = TcpStream::connect(("127.0.0.1", port)).unwrap();
                for b in b"GET /api/info HTTP/1.1\r\nHost: 127.0.0.1\r\nX-Slow: " {
                    if !go.load(std::sync::atomic::Ordering::SeqCst) || s.write_all(&[*b]).is_err()
                    {
                        return;
                    }
                    std::thread::sleep(Duration::from_millis(100));
                }
            })
        })
        .collect();
    // Let every connection be accepted and start waiting.
    std::thread::sleep(Duration::from_millis(500));
    let t = Instant::now();
    let (status, _) = request(port, "/api/info");
    let info = t.elapsed();
    assert_eq!(status, 200);
    let t = Instant::now();
    let (status, bytes) = request(
        port,
        "/api/map.png?spec=preetham:T=2.4&sun_zenith=40&sun_azimuth=0&size=512",
    );
    let map = t.elapsed();
    assert_eq!(status, 200, "{bytes} bytes");
    println!(
        "with 100 idle and 50 dripping connections: /api/info in {:.1} ms, a 512 px map in {:.1} ms",
        info.as_secs_f64() * 1e3,
        map.as_secs_f64() * 1e3
    );
    assert!(info < Duration::from_secs(3), "/api/info took {info:?}");
    assert!(map < Duration::from_secs(10), "the map took {map:?}");
    dripping.store(false, std::sync::atomic::Ordering::SeqCst);
    drop(idle);
    for d in drips {
        d.join().unwrap();
    }
    stop.shutdown();
    join.join().unwrap().unwrap();
}

#[test]
fn connections_beyond_the_bound_are_refused_with_503_not_left_waiting() {
    let server = Server::bind(Config {
        max_connections: 40,
        ..Config::default()
    })
    .unwrap();
    let port = server.local_addr().port();
    let (stop, join) = server.spawn();
    let held: Vec<TcpStream> = (0..40)
        .map(|_| TcpStream::connect(("127.0.0.1", port)).unwrap())
        .collect();
    std::thread::sleep(Duration::from_millis(500));
    // The answer comes at once, before any request is sent.
    let t = Instant::now();
    let mut s = TcpStream::connect(("127.0.0.1", port)).unwrap();
    s.set_read_timeout(Some(Duration::from_secs(10))).unwrap();
    let mut buf = Vec::new();
    let _ = s.read_to_end(&mut buf);
    let text = String::from_utf8_lossy(&buf);
    assert!(text.starts_with("HTTP/1.1 503"), "{text}");
    assert!(text.contains("at most 40 open at once"), "{text}");
    assert!(t.elapsed() < Duration::from_secs(3));
    drop(held);
    // Once they close, the server answers again.
    let mut ok = false;
    for _ in 0..50 {
        std::thread::sleep(Duration::from_millis(100));
        if request(port, "/api/info").0 == 200 {
            ok = true;
            break;
        }
    }
    assert!(
        ok,
        "the server did not recover after the connections closed"
    );
    stop.shutdown();
    join.join().unwrap().unwrap();
}
