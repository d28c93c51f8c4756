//! `mrbp view RUN_DIR` and the live view of `mrbp sim --view`: a web page served by the
//! binary itself (its HTML, script and style are compiled in; no build step, no network)
//! that draws a run: the map, the robots with their ids and headings, their paths, each
//! robot's allocation, the chain when it stands, who hears whom, and for a selected robot its
//! belief, local evidence and each incoming advice as heat maps (the paper's Fig. 4 at every
//! moment), on a timeline with play, pause, speed, scrubbing and the run's events marked.
//!
//! ```text
//! mrbp sim scenarios/paper-3.toml --out runs/p3
//! mrbp view runs/p3                # then open http://127.0.0.1:8765/
//! mrbp sim scenarios/paper-3.toml --view --speed 2   # watch it as it runs
//! ```
//!
//! The page reads one document, `/data` ([`data`]); a live page then follows `/live`, a
//! stream of server-sent events whose chunks have the document's `frames`, `events` and
//! `beliefs` as they are recorded.

mod data;
mod http;
mod live;

use std::net::SocketAddr;
use std::path::PathBuf;
use std::process::ExitCode;
use std::sync::Arc;

use mrbp_cos::{ChainOfSight, Point};
use mrbp_sim::trial::Progress;
use mrbp_sim::Scenario;
use serde_json::{json, Value};

use crate::run_dir::belief_json;
use http::{Reply, Router, Server};
use live::LiveFeed;

/// Where the viewer listens unless told otherwise.
pub const DEFAULT_ADDRESS: &str = "127.0.0.1:8765";

const INDEX_HTML: &str = include_str!("assets/index.html");
const VIEW_JS: &str = include_str!("assets/view.js");
const VIEW_CSS: &str = include_str!("assets/view.css");

/// Arguments of `mrbp view`.
#[derive(Debug, clap::Args)]
pub struct ViewArgs {
    /// A run folder written by `mrbp sim` or `mrbp launch` (or a trial's, under an
    /// experiment's `trials/`).
    pub run_dir: PathBuf,
    /// The address to serve on; port 0 picks a free one (printed on standard error).
    #[arg(long, default_value = DEFAULT_ADDRESS)]
    pub address: SocketAddr,
}

/// Runs `mrbp view`: serves the run until the process is stopped.
pub fn run(args: ViewArgs) -> anyhow::Result<ExitCode> {
    let document = serde_json::to_string(&data::replay(&args.run_dir)?)?;
    let server = Server::bind(args.address)?;
    announce(&server)?;
    server.serve(router(document, None));
    Ok(ExitCode::SUCCESS)
}

/// The live view's flags, the same for `sim`, `world` and `launch`.
#[derive(Debug, Clone, clap::Args)]
pub struct LiveArgs {
    /// Serve the live view (see `mrbp view`) while the run goes.
    #[arg(long)]
    pub view: bool,
    /// Where the live view listens; port 0 picks a free one (printed on standard error).
    #[arg(long, default_value = DEFAULT_ADDRESS)]
    pub view_address: SocketAddr,
}

impl LiveArgs {
    /// No live view.
    pub fn off() -> anyhow::Result<Self> {
        Ok(Self {
            view: false,
            view_address: DEFAULT_ADDRESS.parse()?,
        })
    }

    /// The live view of `scenario` on `model`'s lattice if asked for, titled.
    pub fn start(
        &self,
        scenario: &Scenario,
        model: &ChainOfSight,
        title: &str,
    ) -> anyhow::Result<Option<LiveView>> {
        if !self.view {
            return Ok(None);
        }
        let points = model.lattice().points();
        LiveView::start(self.view_address, scenario, title, points).map(Some)
    }
}

/// The live view of a simulation: a server in the background and the feed it streams.
pub struct LiveView {
    feed: Arc<LiveFeed>,
    sent: Sent,
}

/// How much of the trial's records the feed has.
#[derive(Debug, Default)]
struct Sent {
    frames: usize,
    events: usize,
    beliefs: usize,
}

impl LiveView {
    /// Serves the scene of `scenario` on `address` in a background thread.
    pub fn start(
        address: SocketAddr,
        scenario: &Scenario,
        title: &str,
        locations: &[Point],
    ) -> anyhow::Result<Self> {
        let scene = data::Scene::new(scenario, title, locations, true).into_document();
        let scene = serde_json::to_string(&scene)?;
        let feed = Arc::new(LiveFeed::default());
        let server = Server::bind(address)?;
        announce(&server)?;
        let routes = router(scene, Some(feed.clone()));
        std::thread::spawn(move || server.serve(routes));
        Ok(Self {
            feed,
            sent: Sent::default(),
        })
    }

    /// Streams what the trial recorded since the last call, if anything.
    pub fn update(&mut self, progress: &Progress<'_>) {
        let frames: Vec<Value> = progress.frames[self.sent.frames..]
            .iter()
            .map(data::sim_frame)
            .collect();
        let events = &progress.events[self.sent.events..];
        let beliefs: Vec<Value> = progress.beliefs[self.sent.beliefs..]
            .iter()
            .map(belief_json)
            .collect();
        if frames.is_empty() && events.is_empty() && beliefs.is_empty() {
            return;
        }
        let chunk = json!({ "frames": frames, "events": events, "beliefs": beliefs });
        self.feed.push(chunk.to_string());
        self.sent = Sent {
            frames: progress.frames.len(),
            events: progress.events.len(),
            beliefs: progress.beliefs.len(),
        };
    }

    /// The run is over: pages get the end of the stream (and keep what they have).
    pub fn end(&self) {
        self.feed.end();
    }
}

/// Tells the user (and a test) where to point the browser.
fn announce(server: &Server) -> anyhow::Result<()> {
    eprintln!("viewer: http://{}/", server.local_addr()?);
    Ok(())
}

/// The page, its assets, the document and, for a live view, the stream.
fn router(document: String, feed: Option<Arc<LiveFeed>>) -> Arc<Router> {
    let document: Arc<[u8]> = document.into_bytes().into();
    let body = |content_type: &'static str, text: &'static str| Reply::Body {
        content_type,
        body: text.as_bytes().into(),
    };
    Arc::new(move |path: &str| match path {
        "/" | "/index.html" => body("text/html; charset=utf-8", INDEX_HTML),
        "/view.js" => body("text/javascript; charset=utf-8", VIEW_JS),
        "/view.css" => body("text/css; charset=utf-8", VIEW_CSS),
        "/data" => Reply::Body {
            content_type: "application/json",
            body: document.clone(),
        },
        "/live" => match &feed {
            Some(feed) => Reply::Events(feed.clone()),
            None => Reply::NotFound,
        },
        _ => Reply::NotFound,
    })
}
