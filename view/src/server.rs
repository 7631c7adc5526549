//! The viewer's web server: the page's files (embedded in the binary) over HTTP, and a
//! WebSocket at `/ws` that sends every page the newest frame and passes what pages send to the
//! driver. One thread accepts, one thread a page; a page that falls behind is sent only the
//! newest frame, one that stalls is dropped.

use std::io::{Read, Write};
use std::net::{SocketAddr, TcpListener, TcpStream};
use std::sync::atomic::{AtomicBool, AtomicU64, AtomicUsize, Ordering};
use std::sync::mpsc::SyncSender;
use std::sync::{Arc, Condvar, Mutex};
use std::time::{Duration, Instant};

use tracing::{debug, info, warn};
use tungstenite::protocol::WebSocketConfig;
use tungstenite::{Message, Utf8Bytes, WebSocket};

use crate::protocol::{Request, MAX_MESSAGE};

/// The most pages served at once.
pub const MAX_CLIENTS: usize = 16;
/// Replies waiting for one page at most (more are dropped: the page is not reading).
const MAX_REPLIES_PER_PAGE: usize = 16;
/// Requests from pages waiting for the driver at most; a page sending more waits.
pub const INBOX: usize = 256;
/// Connections served at once (pages, file requests and heads still arriving); more are
/// closed at once.
pub const MAX_CONNECTIONS: usize = 64;
/// Messages read from a page between two frames sent to it at most.
const MAX_READS_PER_TURN: usize = 512;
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
    /// Shared by every page's thread without a copy (`Utf8Bytes` is reference counted).
    frame: Mutex<(u64, Utf8Bytes)>,
    new_frame: Condvar,
    hello: Mutex<Arc<str>>,
    /// Replies for one page (an error it caused), by client id.
    replies: Mutex<Vec<(u64, Arc<str>)>>,
    clients: AtomicUsize,
    connections: AtomicUsize,
    next_client: AtomicU64,
    pub stats: ServerStats,
    stop: AtomicBool,
}

impl Hub {
    fn new() -> Hub {
        Hub {
            frame: Mutex::new((0, Utf8Bytes::default())),
            new_frame: Condvar::new(),
            hello: Mutex::new(Arc::from("")),
            replies: Mutex::new(Vec::new()),
            clients: AtomicUsize::new(0),
            connections: AtomicUsize::new(0),
            next_client: AtomicU64::new(1),
            stats: ServerStats::default(),
            stop: AtomicBool::new(false),
        }
    }

    /// The frame every page is sent next.
    pub fn publish(&self, text: String) {
        if let Ok(mut frame) = self.frame.lock() {
            frame.0 += 1;
            frame.1 = Utf8Bytes::from(text);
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
            let pending = replies.iter().filter(|(c, _)| *c == client).count();
            if pending < MAX_REPLIES_PER_PAGE {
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
    pub fn start(addr: SocketAddr, inbox: SyncSender<Incoming>) -> std::io::Result<Server> {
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

fn accept_loop(listener: TcpListener, hub: Arc<Hub>, inbox: SyncSender<Incoming>) {
    for stream in listener.incoming() {
        if hub.stop.load(Ordering::Relaxed) {
            return;
        }
        let Ok(stream) = stream else {
            continue;
        };
        if hub.connections.fetch_add(1, Ordering::Relaxed) >= MAX_CONNECTIONS {
            hub.connections.fetch_sub(1, Ordering::Relaxed);
            hub.stats
                .refused_connections
                .fetch_add(1, Ordering::Relaxed);
            drop(stream);
            continue;
        }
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
                hub.connections.fetch_sub(1, Ordering::Relaxed);
            });
        if let Err(e) = spawned {
            warn!("stp view: no thread for a page: {e}");
        }
    }
}

/// The request head of `stream` (as text, and its length in bytes), read without taking it
/// off the stream.
fn peek_head(stream: &TcpStream) -> std::io::Result<(String, usize)> {
    let deadline = Instant::now() + HANDSHAKE_TIMEOUT;
    let mut buf = vec![0u8; MAX_HEAD];
    loop {
        let n = stream.peek(&mut buf)?;
        if n == 0 {
            return Err(std::io::Error::other("closed before a request"));
        }
        if let Some(end) = buf[..n].windows(4).position(|w| w == b"\r\n\r\n") {
            let head = &buf[..end + 4];
            return Ok((String::from_utf8_lossy(head).into_owned(), head.len()));
        }
        if n == MAX_HEAD {
            let _ = respond(
                stream,
                "431 Request Header Fields Too Large",
                "text/plain",
                b"request head too long\n",
                true,
            );
            return Err(std::io::Error::other("request head too long"));
        }
        if Instant::now() > deadline {
            return Err(std::io::Error::other("request head too slow"));
        }
        std::thread::sleep(Duration::from_millis(20));
    }
}

fn header<'a>(head: &'a str, name: &'a str) -> Option<&'a str> {
    headers(head, name).next()
}

/// Every value of header `name` (a request may repeat one).
fn headers<'a>(head: &'a str, name: &'a str) -> impl Iterator<Item = &'a str> + 'a {
    head.lines().skip(1).filter_map(move |line| {
        let (k, v) = line.split_once(':')?;
        k.trim().eq_ignore_ascii_case(name).then(|| v.trim())
    })
}

/// Whether an `Origin` is a page of this machine: `localhost`, `[::1]` or a literal address in
/// 127.0.0.0/8, any port. A page of another site must not drive the viewer.
fn origin_is_local(origin: &str) -> bool {
    let Some(("http" | "https", rest)) = origin.split_once("://") else {
        return false;
    };
    let authority = rest.trim_end_matches('/');
    let host = match authority.rsplit_once(':') {
        Some((h, port)) if !port.is_empty() && port.bytes().all(|b| b.is_ascii_digit()) => h,
        _ => authority,
    };
    host == "localhost"
        || host == "[::1]"
        || host
            .parse::<std::net::Ipv4Addr>()
            .is_ok_and(|a| a.is_loopback())
}

/// Whether every `Origin` of a request is local (a request without one, from a program
/// rather than a browser, is).
fn origins_are_local(head: &str) -> bool {
    headers(head, "origin").all(origin_is_local)
}

fn respond(
    mut stream: &TcpStream,
    status: &str,
    kind: &str,
    body: &[u8],
    with_body: bool,
) -> std::io::Result<()> {
    let head = format!(
        "HTTP/1.1 {status}\r\nContent-Type: {kind}\r\nContent-Length: {}\r\n\
         Cache-Control: no-store\r\nX-Content-Type-Options: nosniff\r\nConnection: close\r\n\r\n",
        body.len()
    );
    stream.write_all(head.as_bytes())?;
    if with_body {
        stream.write_all(body)?;
    }
    stream.flush()
}

fn serve(stream: TcpStream, hub: &Hub, inbox: &SyncSender<Incoming>) -> std::io::Result<()> {
    stream.set_read_timeout(Some(HANDSHAKE_TIMEOUT))?;
    stream.set_write_timeout(Some(WRITE_TIMEOUT))?;
    let (head, head_len) = peek_head(&stream)?;
    let mut request_line = head.lines().next().unwrap_or("").split_whitespace();
    let (method, target) = (request_line.next(), request_line.next().unwrap_or(""));
    let path = target.split('?').next().unwrap_or("");
    let upgrade = header(&head, "upgrade").is_some_and(|v| v.eq_ignore_ascii_case("websocket"));
    if method == Some("GET") && path == "/ws" && upgrade {
        if !origins_are_local(&head) {
            hub.stats
                .refused_connections
                .fetch_add(1, Ordering::Relaxed);
            warn!(
                "stp view: refused a WebSocket from origin {:?}",
                headers(&head, "origin").collect::<Vec<_>>()
            );
            consume(&stream, head_len)?;
            return respond(
                &stream,
                "403 Forbidden",
                "text/plain",
                b"not a local page\n",
                true,
            );
        }
        return websocket(stream, head_len, hub, inbox);
    }
    consume(&stream, head_len)?;
    let with_body = method != Some("HEAD");
    if method != Some("GET") && method != Some("HEAD") {
        return respond(
            &stream,
            "405 Method Not Allowed",
            "text/plain",
            b"GET only\n",
            true,
        );
    }
    let path = if path == "/index.html" { "/" } else { path };
    match FILES.iter().find(|(p, _, _)| *p == path) {
        Some((_, kind, body)) => respond(&stream, "200 OK", kind, body.as_bytes(), with_body),
        None => respond(
            &stream,
            "404 Not Found",
            "text/plain",
            b"no such file\n",
            with_body,
        ),
    }
}

/// Takes the request head (already peeked) off the stream.
fn consume(mut stream: &TcpStream, len: usize) -> std::io::Result<()> {
    let mut buf = vec![0u8; len];
    stream.read_exact(&mut buf)
}

/// Frees a page's place, and drops the replies still waiting for it, when its thread ends,
/// however it ends.
struct Seat<'a>(&'a Hub, u64);

impl Drop for Seat<'_> {
    fn drop(&mut self) {
        self.0.clients.fetch_sub(1, Ordering::Relaxed);
        self.0.take_replies(self.1);
    }
}

fn websocket(
    stream: TcpStream,
    head_len: usize,
    hub: &Hub,
    inbox: &SyncSender<Incoming>,
) -> std::io::Result<()> {
    if hub.clients.fetch_add(1, Ordering::Relaxed) >= MAX_CLIENTS {
        hub.clients.fetch_sub(1, Ordering::Relaxed);
        hub.stats
            .refused_connections
            .fetch_add(1, Ordering::Relaxed);
        warn!("stp view: refused a page: {MAX_CLIENTS} are open");
        consume(&stream, head_len)?;
        return respond(
            &stream,
            "503 Service Unavailable",
            "text/plain",
            b"too many pages\n",
            true,
        );
    }
    let client = hub.next_client.fetch_add(1, Ordering::Relaxed);
    let _seat = Seat(hub, client);
    // A page's messages are small: refuse big ones while they arrive, not once buffered.
    let config = WebSocketConfig::default()
        .max_message_size(Some(2 * MAX_MESSAGE))
        .max_frame_size(Some(2 * MAX_MESSAGE));
    let mut ws = tungstenite::accept_with_config(stream.try_clone()?, Some(config))
        .map_err(std::io::Error::other)?;
    hub.stats.connections.fetch_add(1, Ordering::Relaxed);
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
            send(&mut ws, hub, Utf8Bytes::from(hello.to_string()))?;
            hello_sent = hello;
        }
        for reply in hub.take_replies(client) {
            send(&mut ws, hub, Utf8Bytes::from(reply.to_string()))?;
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
            send(&mut ws, hub, text)?;
            sent = seq;
        }
        // Everything the page sent meanwhile (up to a bound, so its frames still go out).
        for _ in 0..MAX_READS_PER_TURN {
            match ws.read() {
                Ok(Message::Text(text)) => match Request::parse(text.as_str()) {
                    // The queue is bounded: a page sending faster than the driver takes
                    // requests waits here, and so (its socket unread) is slowed down itself.
                    Ok(request) => {
                        if inbox.send(Incoming { client, request }).is_err() {
                            return Ok(());
                        }
                    }
                    Err(e) => refuse(hub, client, &e),
                },
                Ok(Message::Binary(_)) => refuse(hub, client, "binary messages are not understood"),
                Ok(Message::Close(_)) => {
                    // tungstenite queued the answering close frame: send it.
                    let _ = ws.flush();
                    return Ok(());
                }
                Ok(_) => {}
                Err(tungstenite::Error::Io(e))
                    if matches!(
                        e.kind(),
                        std::io::ErrorKind::WouldBlock | std::io::ErrorKind::TimedOut
                    ) =>
                {
                    break
                }
                Err(tungstenite::Error::Capacity(e)) => {
                    // The stream is not at a message boundary any more: say why, then close.
                    refuse(hub, client, &e.to_string());
                    for reply in hub.take_replies(client) {
                        let _ = send(&mut ws, hub, Utf8Bytes::from(reply.to_string()));
                    }
                    let _ = ws.close(None);
                    let _ = ws.flush();
                    return Ok(());
                }
                Err(e) => return Err(std::io::Error::other(e)),
            }
        }
    }
}

fn refuse(hub: &Hub, client: u64, reason: &str) {
    hub.stats.refused_requests.fetch_add(1, Ordering::Relaxed);
    warn!("stp view: page {client}: refused a message: {reason}");
    let text = serde_json::json!({ "type": "error", "message": reason }).to_string();
    hub.reply(client, text);
}

fn send(ws: &mut WebSocket<TcpStream>, hub: &Hub, text: Utf8Bytes) -> std::io::Result<()> {
    let bytes = text.len() as u64;
    ws.send(Message::Text(text))
        .map_err(std::io::Error::other)?;
    hub.stats.frames_sent.fetch_add(1, Ordering::Relaxed);
    hub.stats.bytes_sent.fetch_add(bytes, Ordering::Relaxed);
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn origins_of_this_machine_only() {
        for local in [
            "http://localhost:8080",
            "http://127.0.0.1:9",
            "http://127.3.2.1",
            "https://[::1]:80",
            "http://localhost/",
        ] {
            assert!(origin_is_local(local), "{local}");
        }
        for foreign in [
            "http://evil.example",
            "http://localhost.evil.example:80",
            "http://127.0.0.1.evil.example",
            "http://127.evil.example",
            "https://127.0.0.1.nip.io",
            "null",
            "file://",
            "http://0.0.0.0:8080",
            "ftp://127.0.0.1",
        ] {
            assert!(!origin_is_local(foreign), "{foreign}");
        }
        assert!(origins_are_local("GET / HTTP/1.1\r\nHost: x\r\n\r\n"));
        assert!(!origins_are_local(
            "GET / HTTP/1.1\r\nOrigin: http://localhost\r\nOrigin: http://evil.example\r\n\r\n"
        ));
    }
}
