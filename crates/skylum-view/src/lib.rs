//! # skylum-view: the models side by side, live, in the browser
//!
//! `skylum view` starts the server of this crate: a page (embedded in the binary: no network,
//! no CDN, no system fonts) and an HTTP API that draws skies with the same code as the command
//! line — the false-colour maps of `skylum map`, the split circle, the ratio map of
//! `skylum compare --map`, the solar-vertical cut of `skylum figures`, the CSV of `skylum eval`
//! and the EXR of `skylum envmap`. Every parameter is validated by the same functions
//! ([`skylum_render::options`]), so a bad spec answers HTTP 400 with the command line's message.
//! The endpoints are listed in `crates/skylum-view/API.md`.
//!
//! Safety: the server listens on 127.0.0.1 unless told otherwise ([`Config::bind`]); it refuses
//! (403) a request whose `Host` is not its own address or whose `Origin` is another site's (DNS
//! rebinding); it serves only its embedded files and what it computes, never a path from a
//! request; every request is bounded ([`http`]); a failing handler is answered 500 and the
//! server goes on.
//!
//! ```no_run
//! let server = skylum_view::Server::bind(skylum_view::Config::default())?;
//! println!("{}", server.url());
//! server.run()?; // until server.shutdown_handle().shutdown() is called from elsewhere
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

pub mod api;
pub mod assets;
pub mod fields;
pub mod http;
pub mod query;
pub mod supersede;

use std::net::{IpAddr, Ipv4Addr, SocketAddr, TcpListener};
use std::sync::Arc;

pub use http::ShutdownHandle;

/// How to start the server.
#[derive(Debug, Clone)]
pub struct Config {
    /// The address to listen on: 127.0.0.1 by default (this machine only).
    pub bind: IpAddr,
    /// The port; 0 takes a free one.
    pub port: u16,
    /// A measured capture to show (read once, at start).
    pub measured: Option<skylum::measured::MeasuredSky>,
    /// Requests answered at once (each open connection has a thread of its own, see
    /// [`http::serve`]; this bounds the work, not the connections).
    pub workers: usize,
    /// Connections open at once (default [`http::MAX_CONNECTIONS`]); a further one gets 503.
    pub max_connections: usize,
    /// Responses kept for repeated identical requests (0: none).
    pub cache_entries: usize,
}

impl Default for Config {
    fn default() -> Self {
        Self {
            bind: IpAddr::V4(Ipv4Addr::LOCALHOST),
            port: 0,
            measured: None,
            workers: 12,
            max_connections: http::MAX_CONNECTIONS,
            cache_entries: 32,
        }
    }
}

/// Why the server could not start.
#[derive(Debug)]
pub struct BindError {
    /// The address tried.
    pub addr: SocketAddr,
    /// What the system said.
    pub source: std::io::Error,
}

impl std::fmt::Display for BindError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let why = match self.source.kind() {
            std::io::ErrorKind::AddrInUse => "the port is in use".to_string(),
            std::io::ErrorKind::AddrNotAvailable => {
                "the address is not one of this machine's".to_string()
            }
            std::io::ErrorKind::PermissionDenied => {
                "permission denied (ports below 1024 need privileges)".to_string()
            }
            _ => self.source.to_string(),
        };
        write!(f, "cannot listen on {}: {why}", self.addr)
    }
}

impl std::error::Error for BindError {}

/// A bound server, not yet serving.
pub struct Server {
    listener: TcpListener,
    addr: SocketAddr,
    app: Arc<api::App>,
    workers: usize,
    max_connections: usize,
    stop: ShutdownHandle,
}

impl Server {
    /// Binds the listening socket (a busy port or an address that is not this machine's is an
    /// error here, before anything is served).
    pub fn bind(config: Config) -> Result<Self, BindError> {
        let want = SocketAddr::new(config.bind, config.port);
        let listener =
            TcpListener::bind(want).map_err(|source| BindError { addr: want, source })?;
        let addr = listener
            .local_addr()
            .map_err(|source| BindError { addr: want, source })?;
        let stop =
            http::shutdown_handle(&listener).map_err(|source| BindError { addr: want, source })?;
        let app = Arc::new(api::App::new(addr, config.measured, config.cache_entries));
        Ok(Self {
            listener,
            addr,
            app,
            workers: config.workers,
            max_connections: config.max_connections,
            stop,
        })
    }

    /// The address listened on (with the port chosen when 0 was asked for).
    pub fn local_addr(&self) -> SocketAddr {
        self.addr
    }

    /// The page's address: `http://127.0.0.1:PORT/` (or the bound address when it is another
    /// one that can be reached).
    pub fn url(&self) -> String {
        let ip = self.addr.ip();
        let host = if ip.is_unspecified() || ip.is_loopback() {
            "127.0.0.1".to_string()
        } else if ip.is_ipv6() {
            format!("[{ip}]")
        } else {
            ip.to_string()
        };
        format!("http://{host}:{}/", self.addr.port())
    }

    /// A handle that stops the server from another thread (or a signal handler's thread).
    pub fn shutdown_handle(&self) -> ShutdownHandle {
        self.stop.clone()
    }

    /// Serves until [`ShutdownHandle::shutdown`]; returns when every connection has ended.
    pub fn run(self) -> std::io::Result<()> {
        let handler: Arc<dyn http::Handler> = self.app;
        http::serve(
            self.listener,
            handler,
            self.workers,
            self.max_connections,
            &self.stop,
        )
    }

    /// Serves on a thread of its own (for tests and embedding): the handle stops it, the join
    /// handle waits for it.
    pub fn spawn(self) -> (ShutdownHandle, std::thread::JoinHandle<std::io::Result<()>>) {
        let stop = self.shutdown_handle();
        (stop, std::thread::spawn(move || self.run()))
    }
}
