//! The viewer's web server: plain HTTP/1.1 `GET` on a local socket, one thread per
//! connection, `Connection: close` after each reply. A page, a few assets, one JSON document
//! and one server-sent event stream are all it serves, so the standard library is enough.

use std::io::{BufRead, BufReader, Write};
use std::net::{SocketAddr, TcpListener, TcpStream};
use std::sync::Arc;
use std::time::Duration;

use anyhow::Context;

use super::live::LiveFeed;

/// The longest request head read; the page never sends more than a few hundred bytes.
const MAX_HEAD_BYTES: usize = 16 * 1024;

/// What the server answers to one path.
pub enum Reply {
    /// A whole body of this content type.
    Body {
        /// The `Content-Type` header.
        content_type: &'static str,
        /// The body.
        body: Arc<[u8]>,
    },
    /// Server-sent events from a feed, from its first chunk, until it ends.
    Events(Arc<LiveFeed>),
    /// No such path.
    NotFound,
}

/// Answers a path (without its query).
pub type Router = dyn Fn(&str) -> Reply + Send + Sync;

/// A bound listener.
pub struct Server {
    listener: TcpListener,
}

impl Server {
    /// Binds `address` (port 0 picks a free one).
    pub fn bind(address: SocketAddr) -> anyhow::Result<Self> {
        let listener = TcpListener::bind(address)
            .with_context(|| format!("cannot listen on {address} for the viewer"))?;
        Ok(Self { listener })
    }

    /// The address it listens on, with the port picked.
    pub fn local_addr(&self) -> anyhow::Result<SocketAddr> {
        Ok(self.listener.local_addr()?)
    }

    /// Serves until the process ends; a failed connection is dropped, not fatal.
    pub fn serve(self, router: Arc<Router>) {
        for stream in self.listener.incoming().flatten() {
            let router = router.clone();
            std::thread::spawn(move || {
                if let Err(e) = answer(stream, router.as_ref()) {
                    tracing::debug!("viewer connection: {e:#}");
                }
            });
        }
    }
}

/// Reads one request and writes its reply.
fn answer(stream: TcpStream, router: &Router) -> anyhow::Result<()> {
    stream.set_read_timeout(Some(Duration::from_secs(10)))?;
    let mut reader = BufReader::new(stream.try_clone()?);
    let mut request_line = String::new();
    let mut read = reader.read_line(&mut request_line)?;
    // Skip the headers: nothing here depends on them.
    let mut header = String::new();
    loop {
        header.clear();
        let n = reader.read_line(&mut header)?;
        read += n;
        if n == 0 || header == "\r\n" || header == "\n" {
            break;
        }
        if read > MAX_HEAD_BYTES {
            anyhow::bail!("request head longer than {MAX_HEAD_BYTES} bytes");
        }
    }
    let mut out = stream;
    let mut parts = request_line.split_whitespace();
    let (Some(method), Some(target)) = (parts.next(), parts.next()) else {
        return write_status(
            &mut out,
            "400 Bad Request",
            "a request line is METHOD PATH VERSION",
        );
    };
    if method != "GET" {
        return write_status(&mut out, "405 Method Not Allowed", "only GET is served");
    }
    let path = target.split(['?', '#']).next().unwrap_or("/");
    match router(path) {
        Reply::Body { content_type, body } => {
            write!(
                out,
                "HTTP/1.1 200 OK\r\nContent-Type: {content_type}\r\nContent-Length: {}\r\nCache-Control: no-store\r\nConnection: close\r\n\r\n",
                body.len()
            )?;
            out.write_all(&body)?;
            Ok(())
        }
        Reply::Events(feed) => stream_events(&mut out, &feed),
        Reply::NotFound => write_status(&mut out, "404 Not Found", "no such page"),
    }
}

fn write_status(out: &mut TcpStream, status: &str, text: &str) -> anyhow::Result<()> {
    write!(
        out,
        "HTTP/1.1 {status}\r\nContent-Type: text/plain; charset=utf-8\r\nContent-Length: {}\r\nConnection: close\r\n\r\n{text}",
        text.len()
    )?;
    Ok(())
}

/// Every chunk of the feed as a `data:` event, then an `end` event when the feed ends.
fn stream_events(out: &mut TcpStream, feed: &LiveFeed) -> anyhow::Result<()> {
    write!(
        out,
        "HTTP/1.1 200 OK\r\nContent-Type: text/event-stream\r\nCache-Control: no-store\r\nConnection: close\r\n\r\n"
    )?;
    let mut next = 0;
    while let Some(chunk) = feed.wait_for(next) {
        // A chunk is one line of JSON: it needs no splitting into several `data:` lines.
        write!(out, "data: {chunk}\n\n")?;
        out.flush()?;
        next += 1;
    }
    write!(out, "event: end\ndata: {{}}\n\n")?;
    out.flush()?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use std::io::Read;

    use super::*;

    fn ask(address: SocketAddr, request: &str) -> String {
        let mut stream = TcpStream::connect(address).unwrap();
        stream.write_all(request.as_bytes()).unwrap();
        let mut reply = String::new();
        stream.read_to_string(&mut reply).unwrap();
        reply
    }

    #[test]
    fn it_serves_its_paths_and_refuses_the_rest() {
        let server = Server::bind("127.0.0.1:0".parse().unwrap()).unwrap();
        let address = server.local_addr().unwrap();
        let router: Arc<Router> = Arc::new(|path: &str| match path {
            "/hello" => Reply::Body {
                content_type: "text/plain",
                body: b"hi".as_slice().into(),
            },
            _ => Reply::NotFound,
        });
        std::thread::spawn(move || server.serve(router));
        let ok = ask(address, "GET /hello?x=1 HTTP/1.1\r\nHost: here\r\n\r\n");
        assert!(ok.starts_with("HTTP/1.1 200 OK\r\n"), "{ok}");
        assert!(
            ok.contains("Content-Length: 2\r\n") && ok.ends_with("\r\n\r\nhi"),
            "{ok}"
        );
        let missing = ask(address, "GET /nothing HTTP/1.1\r\n\r\n");
        assert!(missing.starts_with("HTTP/1.1 404 Not Found"), "{missing}");
        let post = ask(address, "POST /hello HTTP/1.1\r\n\r\n");
        assert!(post.starts_with("HTTP/1.1 405"), "{post}");
        let garbage = ask(address, "\r\n\r\n");
        assert!(garbage.starts_with("HTTP/1.1 400"), "{garbage}");
    }
}
