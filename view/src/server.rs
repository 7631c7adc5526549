//! The viewer's web server: the page's files (embedded in the binary) over HTTP, and a
//! WebSocket at `/ws` that sends every page the newest frame and passes what pages send to the
//! driver. One thread accepts, one thread a page; a page that falls behind is sent only the
//! newest frame, one that stalls is dropped.

use std::io::{Read, Write};
use std::net::{SocketAddr, TcpListener, TcpStream};
use std::sync::atomic::{AtomicBool, AtomicU64, AtomicUsize, Ordering};
use std::sync::mpsc::Sender;
use std::sync::{Arc, Condvar, Mutex};
use std::time::{Duration, Instant};

use tracing::{debug, info, warn};
use tungstenite::{Message, WebSocket};

use crate::protocol::Request;

/// The most pages served at once.
pub const MAX_CLIENTS: usize = 16;
/// The longest request head, bytes.
const MAX_HEAD: usize = 8192;
/// How long a request head or a WebSocket handshake may take.
const HANDSHAKE_TIMEOUT: Duration = Duration::from_secs(2);
/// How long a page may keep a frame from being written before it is dropped.
const WRITE_TIMEOUT: Duration = Duration::from_secs(2);

/// The page's files.
const FILES: [(&str, &str, &str); 3] = [
    (
        "/",
        "text/html; charset=utf-8",
        include_str!("../page/index.html"),
    ),
    (
        "/view.js",
        "text/javascript; charset=utf-8",
        include_str!("../page/view.js"),
    ),
    (
        "/view.css",
        "text/css; charset=utf-8",
        include_str!("../page/view.css"),
    ),
];

/// A page's message, with the page that sent it.
#[derive(Debug, Clone, PartialEq)]
pub struct Incoming {
    pub client: u64,
    pub request: Request,
}

/// Counters of the server, for the page and the logs.
#[derive(Debug, Default)]
pub struct ServerStats {
    pub connections: AtomicU64,
    pub refused_requests: AtomicU64,
    pub refused_connections: AtomicU64,
    pub frames_sent: AtomicU64,
    pub bytes_sent: AtomicU64,
}

/// What the driver publishes and the pages' threads send.
pub struct Hub {
    frame: Mutex<(u64, Arc<String>)>,
    new_frame: Condvar,
    hello: Mutex<Arc<str>>,
    /// Replies for one page (an error it caused), by client id.
    replies: Mutex<Vec<(u64, Arc<str>)>>,
    clients: AtomicUsize,
    next_client: AtomicU64,
    pub stats: ServerStats,
    stop: AtomicBool,
}

impl Hub {
    fn new() -> Hub {
        Hub {
            frame: Mutex::new((0, Arc::new(String::new()))),
            new_frame: Condvar::new(),
            hello: Mutex::new(Arc::from("")),
            replies: Mutex::new(Vec::new()),
            clients: AtomicUsize::new(0),
            next_client: AtomicU64::new(1),
            stats: ServerStats::default(),
            stop: AtomicBool::new(false),
        }
    }

    /// The frame every page is sent next.
    pub fn publish(&self, text: String) {
        if let Ok(mut frame) = self.frame.lock() {
            frame.0 += 1;
            frame.1 = Arc::new(text);
        }
        self.new_frame.notify_all();
    }

    /// What a page is sent first (and again when it changes, to every page).
    pub fn set_hello(&self, text: String) {
        if let Ok(mut hello) = self.hello.lock() {
            *hello = Arc::from(text);
        }
    }

    /// A message for one page only.
    pub fn reply(&self, client: u64, text: String) {
        if let Ok(mut replies) = self.replies.lock() {
            if replies.len() < 256 {
                replies.push((client, Arc::from(text)));
            }
        }
    }

    pub fn clients(&self) -> usize {
        self.clients.load(Ordering::Relaxed)
    }

    fn take_replies(&self, client: u64) -> Vec<Arc<str>> {
        let Ok(mut replies) = self.replies.lock() else {
            return Vec::new();
        };
        let (mine, rest): (Vec<_>, Vec<_>) = replies.drain(..).partition(|(c, _)| *c == client);
        *replies = rest;
        mine.into_iter().map(|(_, t)| t).collect()
    }
}

/// A running server; dropping it stops accepting (pages already open end with the process).
pub struct Server {
    pub hub: Arc<Hub>,
    addr: SocketAddr,
}

impl Server {
    /// Listens on `addr`; what pages send goes to `inbox`.
    pub fn start(addr: SocketAddr, inbox: Sender<Incoming>) -> std::io::Result<Server> {
        let listener = TcpListener::bind(addr)?;
        let addr = listener.local_addr()?;
        let hub = Arc::new(Hub::new());
        let accept_hub = hub.clone();
        std::thread::Builder::new()
            .name("view-accept".into())
            .spawn(move || accept_loop(listener, accept_hub, inbox))?;
        info!("stp view: serving http://{addr}/");
        Ok(Server { hub, addr })
    }

    /// The address bound (the port the system chose, for port 0).
    pub fn addr(&self) -> SocketAddr {
        self.addr
    }
}

impl Drop for Server {
    fn drop(&mut self) {
        self.hub.stop.store(true, Ordering::Relaxed);
        self.hub.new_frame.notify_all();
        // Wake the accepting thread so it sees the flag.
        let _ = TcpStream::connect_timeout(&self.addr, Duration::from_millis(100));
    }
}

fn accept_loop(listener: TcpListener, hub: Arc<Hub>, inbox: Sender<Incoming>) {
    for stream in listener.incoming() {
        if hub.stop.load(Ordering::Relaxed) {
            return;
        }
        let Ok(stream) = stream else {
            continue;
        };
        let hub = hub.clone();
        let inbox = inbox.clone();
        let spawned = std::thread::Builder::new()
            .name("view-page".into())
            .spawn(move || {
                let peer = stream
                    .peer_addr()
                    .map_or_else(|_| "?".to_string(), |a| a.to_string());
                if let Err(e) = serve(stream, &hub, &inbox) {
                    debug!("page {peer}: {e}");
                }
            });
        if let Err(e) = spawned {
            warn!("stp view: no thread for a page: {e}");
        }
    }
}

/// The request head of `stream`, read without taking it off the stream.
fn peek_head(stream: &TcpStream) -> std::io::Result<String> {
    let deadline = Instant::now() + HANDSHAKE_TIMEOUT;
    let mut buf = vec![0u8; MAX_HEAD];
    loop {
        let n = stream.peek(&mut buf)?;
        if n == 0 {
            return Err(std::io::Error::other("closed before a request"));
        }
        if let Some(end) = buf[..n].windows(4).position(|w| w == b"\r\n\r\n") {
            return Ok(String::from_utf8_lossy(&buf[..end + 4]).into_owned());
        }
        if n == MAX_HEAD {
            return Err(std::io::Error::other("request head too long"));
        }
        if Instant::now() > deadline {
            return Err(std::io::Error::other("request head too slow"));
        }
        std::thread::sleep(Duration::from_millis(5));
    }
}

fn header<'a>(head: &'a str, name: &str) -> Option<&'a str> {
    head.lines().skip(1).find_map(|line| {
        let (k, v) = line.split_once(':')?;
        k.trim().eq_ignore_ascii_case(name).then(|| v.trim())
    })
}

/// Whether an `Origin` (when a browser sends one) is a page of this machine: a page of another
/// site must not drive the viewer.
fn origin_is_local(origin: Option<&str>) -> bool {
    let Some(origin) = origin else {
        return true;
    };
    let host = origin
        .split_once("://")
        .map_or(origin, |(_, rest)| rest)
        .trim_end_matches('/');
    let host = match host.rsplit_once(':') {
        Some((h, port)) if port.bytes().all(|b| b.is_ascii_digit()) => h,
        _ => host,
    };
    matches!(host, "localhost" | "127.0.0.1" | "[::1]") || host.starts_with("127.")
}

fn respond(mut stream: &TcpStream, status: &str, kind: &str, body: &[u8]) -> std::io::Result<()> {
    let head = format!(
        "HTTP/1.1 {status}\r\nContent-Type: {kind}\r\nContent-Length: {}\r\n\
         Cache-Control: no-store\r\nX-Content-Type-Options: nosniff\r\nConnection: close\r\n\r\n",
        body.len()
    );
    stream.write_all(head.as_bytes())?;
    stream.write_all(body)?;
    stream.flush()
}

fn serve(stream: TcpStream, hub: &Hub, inbox: &Sender<Incoming>) -> std::io::Result<()> {
    stream.set_read_timeout(Some(HANDSHAKE_TIMEOUT))?;
    stream.set_write_timeout(Some(WRITE_TIMEOUT))?;
    let head = peek_head(&stream)?;
    let mut request_line = head.lines().next().unwrap_or("").split_whitespace();
    let (method, target) = (request_line.next(), request_line.next().unwrap_or(""));
    let path = target.split('?').next().unwrap_or("");
    let upgrade = header(&head, "upgrade").is_some_and(|v| v.eq_ignore_ascii_case("websocket"));
    if method == Some("GET") && path == "/ws" && upgrade {
        if !origin_is_local(header(&head, "origin")) {
            hub.stats
                .refused_connections
                .fetch_add(1, Ordering::Relaxed);
            warn!(
                "stp view: refused a WebSocket from origin {:?}",
                header(&head, "origin")
            );
            consume(&stream, head.len())?;
            return respond(
                &stream,
                "403 Forbidden",
                "text/plain",
                b"not a local page\n",
            );
        }
        return websocket(stream, hub, inbox);
    }
    consume(&stream, head.len())?;
    if method != Some("GET") && method != Some("HEAD") {
        return respond(
            &stream,
            "405 Method Not Allowed",
            "text/plain",
            b"GET only\n",
        );
    }
    let path = if path == "/index.html" { "/" } else { path };
    match FILES.iter().find(|(p, _, _)| *p == path) {
        Some((_, kind, body)) => respond(&stream, "200 OK", kind, body.as_bytes()),
        None => respond(&stream, "404 Not Found", "text/plain", b"no such file\n"),
    }
}

/// Takes the request head (already peeked) off the stream.
fn consume(mut stream: &TcpStream, len: usize) -> std::io::Result<()> {
    let mut buf = vec![0u8; len];
    stream.read_exact(&mut buf)
}

/// Frees a page's place when its thread ends, however it ends.
struct Seat<'a>(&'a Hub);

impl Drop for Seat<'_> {
    fn drop(&mut self) {
        self.0.clients.fetch_sub(1, Ordering::Relaxed);
    }
}

fn websocket(stream: TcpStream, hub: &Hub, inbox: &Sender<Incoming>) -> std::io::Result<()> {
    if hub.clients.fetch_add(1, Ordering::Relaxed) >= MAX_CLIENTS {
        hub.clients.fetch_sub(1, Ordering::Relaxed);
        hub.stats
            .refused_connections
            .fetch_add(1, Ordering::Relaxed);
        warn!("stp view: refused a page: {MAX_CLIENTS} are open");
        let head = peek_head(&stream)?;
        consume(&stream, head.len())?;
        return respond(
            &stream,
            "503 Service Unavailable",
            "text/plain",
            b"too many pages\n",
        );
    }
    let _seat = Seat(hub);
    let mut ws = tungstenite::accept(stream.try_clone()?).map_err(std::io::Error::other)?;
    hub.stats.connections.fetch_add(1, Ordering::Relaxed);
    let client = hub.next_client.fetch_add(1, Ordering::Relaxed);
    // Short reads, so one thread both sends frames and reads requests.
    stream.set_read_timeout(Some(Duration::from_millis(4)))?;
    let mut hello_sent: Arc<str> = Arc::from("");
    let mut sent = 0u64;
    loop {
        if hub.stop.load(Ordering::Relaxed) {
            let _ = ws.close(None);
            return Ok(());
        }
        let hello = hub.hello.lock().map(|h| h.clone()).unwrap_or_default();
        if !hello.is_empty() && !Arc::ptr_eq(&hello, &hello_sent) {
            send(&mut ws, hub, &hello)?;
            hello_sent = hello;
        }
        for reply in hub.take_replies(client) {
            send(&mut ws, hub, &reply)?;
        }
        let next = {
            let guard = hub
                .frame
                .lock()
                .map_err(|_| std::io::Error::other("poisoned"))?;
            let (guard, _) = hub
                .new_frame
                .wait_timeout_while(guard, Duration::from_millis(12), |f| f.0 == sent)
                .map_err(|_| std::io::Error::other("poisoned"))?;
            (guard.0 != sent && !guard.1.is_empty()).then(|| (guard.0, guard.1.clone()))
        };
        if let Some((seq, text)) = next {
            send(&mut ws, hub, text.as_str())?;
            sent = seq;
        }
        match ws.read() {
            Ok(Message::Text(text)) => match Request::parse(text.as_str()) {
                Ok(request) => {
                    if inbox.send(Incoming { client, request }).is_err() {
                        return Ok(());
                    }
                }
                Err(e) => refuse(hub, client, &e),
            },
            Ok(Message::Binary(_)) => refuse(hub, client, "binary messages are not understood"),
            Ok(Message::Close(_)) => return Ok(()),
            Ok(_) => {}
            Err(tungstenite::Error::Io(e))
                if matches!(
                    e.kind(),
                    std::io::ErrorKind::WouldBlock | std::io::ErrorKind::TimedOut
                ) => {}
            Err(tungstenite::Error::Capacity(e)) => refuse(hub, client, &e.to_string()),
            Err(e) => return Err(std::io::Error::other(e)),
        }
    }
}

fn refuse(hub: &Hub, client: u64, reason: &str) {
    hub.stats.refused_requests.fetch_add(1, Ordering::Relaxed);
    warn!("stp view: page {client}: refused a message: {reason}");
    let text = serde_json::json!({ "type": "error", "message": reason }).to_string();
    hub.reply(client, text);
}

fn send(ws: &mut WebSocket<TcpStream>, hub: &Hub, text: &str) -> std::io::Result<()> {
    ws.send(Message::text(text))
        .map_err(std::io::Error::other)?;
    hub.stats.frames_sent.fetch_add(1, Ordering::Relaxed);
    hub.stats
        .bytes_sent
        .fetch_add(text.len() as u64, Ordering::Relaxed);
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn origins_of_this_machine_only() {
        assert!(origin_is_local(None));
        assert!(origin_is_local(Some("http://localhost:8080")));
        assert!(origin_is_local(Some("http://127.0.0.1:9")));
        assert!(origin_is_local(Some("http://[::1]:80")));
        assert!(!origin_is_local(Some("http://evil.example")));
        assert!(!origin_is_local(Some("http://localhost.evil.example:80")));
        assert!(!origin_is_local(Some("null")));
    }
}
