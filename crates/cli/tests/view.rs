//! The viewer: `mrbp view` drives a real headless Chromium through ChromeDriver (the
//! WebDriver protocol, plain HTTP) and checks the page against the run's files; the live view
//! of `mrbp sim --view` streams frames that agree with the run's poses.csv.

use std::io::{BufRead, BufReader, Read, Write};
use std::net::{TcpListener, TcpStream};
use std::path::{Path, PathBuf};
use std::process::{Child, ChildStderr, Command, Stdio};
use std::time::{Duration, Instant};

use serde_json::{json, Value};

fn project_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// Kills the process when the test ends, however it ends.
struct Reaped(Child);

impl Drop for Reaped {
    fn drop(&mut self) {
        let _ = self.0.kill();
        let _ = self.0.wait();
    }
}

/// `mrbp sim` of paper-1 for 70 s (the chain forms at about 51 s) into `out`.
fn simulate(out: &Path, extra: &[&str]) -> Command {
    simulate_scenario("paper-1.toml", "70", out, extra)
}

/// `mrbp sim` of the shipped scenario `name` for `duration` seconds into `out`.
fn simulate_scenario(name: &str, duration: &str, out: &Path, extra: &[&str]) -> Command {
    let mut cmd = Command::new(env!("CARGO_BIN_EXE_mrbp"));
    cmd.arg("sim")
        .arg(project_root().join("scenarios").join(name))
        .args(["--duration", duration, "--out"])
        .arg(out)
        .args(extra)
        .env("MRBP_CACHE_DIR", out.join("cache"));
    cmd
}

/// Reads standard error until the viewer says where it listens.
fn viewer_address(stderr: ChildStderr) -> String {
    let mut lines = BufReader::new(stderr).lines();
    for line in lines.by_ref() {
        let line = line.expect("the viewer's standard error");
        if let Some(url) = line.strip_prefix("viewer: http://") {
            let address = url.trim_end_matches('/').to_owned();
            // Keep draining, so that the process never blocks on a full pipe.
            std::thread::spawn(move || lines.for_each(drop));
            return address;
        }
    }
    panic!("the process ended without serving the viewer");
}

/// One HTTP/1.1 request with `Connection: close`; the status and the body.
fn http(address: &str, method: &str, path: &str, body: Option<&Value>) -> (u16, Vec<u8>) {
    let mut stream = TcpStream::connect(address).expect("connect");
    let payload = body.map(Value::to_string).unwrap_or_default();
    write!(
        stream,
        "{method} {path} HTTP/1.1\r\nHost: {address}\r\nContent-Type: application/json\r\nContent-Length: {}\r\nConnection: close\r\n\r\n{payload}",
        payload.len()
    )
    .unwrap();
    // Read the head, then the body by its length: a server may keep the socket open.
    let mut reader = BufReader::new(stream);
    let mut head = String::new();
    loop {
        let mut line = String::new();
        reader.read_line(&mut line).unwrap();
        if line == "\r\n" || line.is_empty() {
            break;
        }
        head.push_str(&line.to_lowercase());
    }
    let status = head.split_whitespace().nth(1).unwrap().parse().unwrap();
    let length = head
        .lines()
        .find_map(|h| h.strip_prefix("content-length:"))
        .map(|v| v.trim().parse::<usize>().unwrap());
    let mut body = Vec::new();
    match length {
        Some(n) => {
            body.resize(n, 0);
            reader.read_exact(&mut body).unwrap();
        }
        None => {
            reader.read_to_end(&mut body).unwrap();
            if head.contains("transfer-encoding: chunked") {
                body = dechunk(&body);
            }
        }
    }
    (status, body)
}

fn dechunk(mut data: &[u8]) -> Vec<u8> {
    let mut out = Vec::new();
    loop {
        let line_end = data.windows(2).position(|w| w == b"\r\n").unwrap();
        let size =
            usize::from_str_radix(std::str::from_utf8(&data[..line_end]).unwrap().trim(), 16)
                .unwrap();
        if size == 0 {
            return out;
        }
        out.extend_from_slice(&data[line_end + 2..line_end + 2 + size]);
        data = &data[line_end + 4 + size..];
    }
}

/// poses.csv as `(t, robot, x, y)` rows.
fn poses(dir: &Path) -> Vec<(f64, usize, f64, f64)> {
    std::fs::read_to_string(dir.join("poses.csv"))
        .unwrap()
        .lines()
        .skip(1)
        .map(|line| {
            let f: Vec<&str> = line.split(',').collect();
            (
                f[0].parse().unwrap(),
                f[1].parse().unwrap(),
                f[2].parse().unwrap(),
                f[3].parse().unwrap(),
            )
        })
        .collect()
}

/// Where poses.csv puts robot `robot` at time `t`.
fn pose_at(rows: &[(f64, usize, f64, f64)], t: f64, robot: usize) -> (f64, f64) {
    let row = rows
        .iter()
        .find(|r| (r.0 - t).abs() < 1e-6 && r.1 == robot)
        .unwrap_or_else(|| panic!("poses.csv has no row for robot {robot} at {t}"));
    (row.2, row.3)
}

fn free_port() -> u16 {
    TcpListener::bind("127.0.0.1:0")
        .unwrap()
        .local_addr()
        .unwrap()
        .port()
}

/// ChromeDriver and Chromium as the distribution installs them (`.ci/run` installs them).
fn browser() -> Option<(PathBuf, PathBuf)> {
    let find = |env: &str, names: &[&str]| {
        std::env::var_os(env)
            .map(PathBuf::from)
            .or_else(|| names.iter().map(PathBuf::from).find(|path| path.exists()))
    };
    let driver = find("CHROMEDRIVER", &["/usr/bin/chromedriver"])?;
    let chromium = find(
        "CHROMIUM",
        &["/usr/bin/chromium", "/usr/bin/chromium-browser"],
    )?;
    Some((driver, chromium))
}

/// [`browser`], or `None` after saying on standard error that the test skips and why.
fn browser_or_skip() -> Option<(PathBuf, PathBuf)> {
    let found = browser();
    if found.is_none() {
        eprintln!(
            "skipped: no Chromium and ChromeDriver here (install the distribution's chromium and chromium-driver packages, as .ci/run does)"
        );
    }
    found
}

/// A WebDriver session.
struct Browser {
    driver: String,
    session: String,
    _process: Reaped,
}

impl Browser {
    fn start(driver: &Path, chromium: &Path) -> Self {
        let port = free_port();
        let process = Command::new(driver)
            .arg(format!("--port={port}"))
            .stdout(Stdio::null())
            .stderr(Stdio::null())
            .spawn()
            .expect("start chromedriver");
        let address = format!("127.0.0.1:{port}");
        let started = Instant::now();
        while TcpStream::connect(&address).is_err() {
            assert!(
                started.elapsed() < Duration::from_secs(30),
                "chromedriver did not listen"
            );
            std::thread::sleep(Duration::from_millis(100));
        }
        let capabilities = json!({ "capabilities": { "alwaysMatch": {
            "browserName": "chrome",
            "goog:chromeOptions": {
                "binary": chromium,
                "args": ["--headless=new", "--no-sandbox", "--disable-gpu", "--disable-dev-shm-usage", "--window-size=1400,900"],
            },
            "goog:loggingPrefs": { "browser": "ALL" },
        }}});
        let (status, body) = http(&address, "POST", "/session", Some(&capabilities));
        let reply: Value = serde_json::from_slice(&body).unwrap();
        assert_eq!(status, 200, "new session: {reply}");
        Self {
            session: reply["value"]["sessionId"].as_str().unwrap().to_owned(),
            driver: address,
            _process: Reaped(process),
        }
    }

    fn command(&self, method: &str, path: &str, body: Option<Value>) -> Value {
        let path = format!("/session/{}{path}", self.session);
        let (status, reply) = http(&self.driver, method, &path, body.as_ref());
        let reply: Value = serde_json::from_slice(&reply).unwrap();
        assert_eq!(status, 200, "{method} {path}: {reply}");
        reply["value"].clone()
    }

    fn script(&self, script: &str) -> Value {
        let body = json!({ "script": script, "args": [] });
        self.command("POST", "/execute/sync", Some(body))
    }

    fn state(&self) -> Value {
        self.script("return window.mrbpViewer.state();")
    }

    fn click(&self, css: &str) {
        let found = json!({ "using": "css selector", "value": css });
        let element = self.command("POST", "/element", Some(found));
        let id = element
            .as_object()
            .and_then(|o| o.values().next())
            .and_then(Value::as_str)
            .unwrap()
            .to_owned();
        self.command("POST", &format!("/element/{id}/click"), Some(json!({})));
    }
}

impl Drop for Browser {
    fn drop(&mut self) {
        let path = format!("/session/{}", self.session);
        let _ = http(&self.driver, "DELETE", &path, None);
    }
}

fn team_size(rows: &[(f64, usize, f64, f64)]) -> usize {
    rows.iter().map(|r| r.1).max().unwrap() + 1
}

/// The neighbours whose advice robot `robot` had at its last belief sample at or before `t`.
fn advice_senders(dir: &Path, robot: u64, t: f64) -> Vec<u64> {
    let text = std::fs::read_to_string(dir.join("beliefs.jsonl")).unwrap();
    let sample = text
        .lines()
        .map(|line| serde_json::from_str::<Value>(line).unwrap())
        .rfind(|b| b["robot"] == robot && b["t"].as_f64().unwrap() <= t + 1e-9)
        .expect("a belief sample before formation");
    let mut senders: Vec<u64> = sample["advice"]
        .as_object()
        .unwrap()
        .keys()
        .map(|k| k.parse().unwrap())
        .collect();
    senders.sort_unstable();
    senders
}

/// The robots of the chain when it first stood, from the start side.
fn formed_chain(dir: &Path) -> Vec<u64> {
    std::fs::read_to_string(dir.join("events.jsonl"))
        .unwrap()
        .lines()
        .map(|line| serde_json::from_str::<Value>(line).unwrap())
        .find(|e| e["event"] == "chain_formed")
        .and_then(|e| e["chain"].as_array().cloned())
        .unwrap_or_else(|| panic!("{}: no chain_formed event", dir.display()))
        .iter()
        .map(|r| r.as_u64().expect("a robot id"))
        .collect()
}

fn chain_formed_at(dir: &Path) -> f64 {
    std::fs::read_to_string(dir.join("events.jsonl"))
        .unwrap()
        .lines()
        .map(|line| serde_json::from_str::<Value>(line).unwrap())
        .find(|e| e["event"] == "chain_formed")
        .and_then(|e| e["t"].as_f64())
        .unwrap_or_else(|| panic!("{}: no chain_formed event", dir.display()))
}

#[test]
fn the_page_in_chromium_draws_the_run_as_its_files_have_it() {
    let Some((driver, chromium)) = browser_or_skip() else {
        return;
    };
    let dir = tempfile::tempdir().unwrap();
    let run = dir.path().join("run");
    let status = simulate(&run, &[]).status().unwrap();
    assert!(status.success(), "the chain forms in paper-1 within 70 s");
    let (browser, _view) = open_replay(&run, &driver, &chromium);

    // The scrubber moves time: set it as a user's drag does, by its input event.
    let formed = chain_formed_at(&run);
    browser.script(&format!(
        "const s = document.getElementById('scrubber'); s.value = '{formed}'; s.dispatchEvent(new Event('input')); return null;"
    ));
    let state = browser.state();
    assert!(
        (state["t"].as_f64().unwrap() - formed).abs() < 0.051,
        "{state}"
    );
    let frame_t = state["frameT"].as_f64().unwrap();
    assert!(
        frame_t <= formed + 1e-9 && formed - frame_t < 0.1 + 1e-9,
        "{state}"
    );
    assert!(
        state["chain"].is_array(),
        "the chain stands when it formed: {state}"
    );

    // The robots are drawn where poses.csv puts them then.
    let rows = poses(&run);
    let robots = state["robots"].as_array().unwrap();
    assert_eq!(robots.len(), team_size(&rows), "{state}");
    for r in robots {
        let id = r["id"].as_u64().unwrap() as usize;
        let (x, y) = pose_at(&rows, frame_t, id);
        assert!(
            (r["x"].as_f64().unwrap() - x).abs() < 1e-3,
            "{r} vs ({x}, {y})"
        );
        assert!(
            (r["y"].as_f64().unwrap() - y).abs() < 1e-3,
            "{r} vs ({x}, {y})"
        );
    }
    let earlier =
        browser.script("window.mrbpViewer.setTime(5); return window.mrbpViewer.state().robots;");
    let (x5, _) = pose_at(&rows, 5.0, 1);
    assert!(
        (earlier[1]["x"].as_f64().unwrap() - x5).abs() < 1e-3,
        "{earlier}"
    );
    browser.script(&format!(
        "window.mrbpViewer.setTime({formed}); return null;"
    ));

    // Selecting a robot shows its belief, its evidence and its neighbour's advice: the first
    // robot of the formed chain (from the start side) that holds advice, a recruit.
    let recruit = formed_chain(&run)
        .into_iter()
        .find(|&r| !advice_senders(&run, r, formed).is_empty())
        .expect("a robot of the formed chain holds advice");
    browser.click(&format!("#robots button[data-robot='{recruit}']"));
    let state = browser.state();
    assert_eq!(state["selected"], recruit, "{state}");
    let names: Vec<&str> = state["heatmaps"]
        .as_array()
        .unwrap()
        .iter()
        .map(|h| h["name"].as_str().unwrap())
        .collect();
    let heard = advice_senders(&run, recruit, formed);
    let mut expected = vec!["belief".to_owned(), "local evidence".to_owned()];
    expected.extend(heard.iter().map(|j| format!("advice from {j}")));
    assert_eq!(names, expected, "{state}");
    for heat in state["heatmaps"].as_array().unwrap() {
        assert!(
            heat["nonzero"].as_u64().unwrap() > 0,
            "an empty heat map: {heat}"
        );
    }
    let marks = state["marks"].as_array().unwrap();
    assert!(marks.iter().any(|m| m["kind"] == "chain_formed"), "{state}");
    assert_eq!(state["sites"], json!([]), "paper-1 has no task sites");
    assert_no_errors(&browser, &state);

    // The page at the moment of formation.
    let png = browser.command("GET", "/screenshot", None);
    let bytes = base64_decode(png.as_str().unwrap());
    let picture = image::load_from_memory(&bytes).expect("the screenshot is a PNG");
    assert!(picture.width() >= 800 && picture.height() >= 500);
    let shot = Path::new(env!("CARGO_TARGET_TMPDIR")).join("viewer-at-formation.png");
    std::fs::write(&shot, &bytes).unwrap();
    eprintln!("screenshot: {}", shot.display());
}

/// `mrbp view` of the run folder `run`, and a browser on its page once the page is ready.
fn open_replay(run: &Path, driver: &Path, chromium: &Path) -> (Browser, Reaped) {
    let mut view = Command::new(env!("CARGO_BIN_EXE_mrbp"))
        .arg("view")
        .arg(run)
        .args(["--address", "127.0.0.1:0"])
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let address = viewer_address(view.stderr.take().unwrap());
    let view = Reaped(view);
    eprintln!("viewer at {address}");
    let browser = Browser::start(driver, chromium);
    browser.command(
        "POST",
        "/url",
        Some(json!({ "url": format!("http://{address}/") })),
    );
    let started = Instant::now();
    while browser.script("return !!(window.mrbpViewer && window.mrbpViewer.ready);") != true {
        let errors = browser.script("return window.mrbpViewer ? window.mrbpViewer.errors : [];");
        assert!(
            started.elapsed() < Duration::from_secs(30),
            "the page never got ready: {errors}"
        );
        std::thread::sleep(Duration::from_millis(100));
    }
    (browser, view)
}

/// No error on the browser's console, nor caught by the page (`state`, the page's own).
fn assert_no_errors(browser: &Browser, state: &Value) {
    let logs = browser.command("POST", "/se/log", Some(json!({ "type": "browser" })));
    let severe: Vec<&Value> = logs
        .as_array()
        .unwrap()
        .iter()
        .filter(|entry| entry["level"] == "SEVERE")
        .collect();
    assert!(severe.is_empty(), "console errors: {severe:?}");
    assert_eq!(state["errors"], json!([]), "{state}");
}

/// A run of task sites: the page draws each site where the scenario puts it, rings the robots
/// staffing them once every site is staffed, and its legend speaks of staffing, not chains.
#[test]
fn the_page_draws_the_task_sites_of_a_run_and_who_staffs_them() {
    let Some((driver, chromium)) = browser_or_skip() else {
        return;
    };
    let dir = tempfile::tempdir().unwrap();
    let run = dir.path().join("run");
    let status = simulate_scenario("sites/four-sites.toml", "130", &run, &["--no-render"])
        .status()
        .unwrap();
    assert!(status.success(), "four-sites is staffed within 130 s");
    let (browser, _view) = open_replay(&run, &driver, &chromium);

    let text = std::fs::read_to_string(run.join("scenario.toml")).unwrap();
    let scenario: toml::Table = toml::from_str(&text).unwrap();
    let expected: Vec<(f64, f64, i64)> = scenario["site"]
        .as_array()
        .unwrap()
        .iter()
        .map(|site| {
            let at = site["at"].as_array().unwrap();
            let coordinate = |v: &toml::Value| v.as_float().unwrap();
            let need = site["robots"].as_integer().unwrap();
            (coordinate(&at[0]), coordinate(&at[1]), need)
        })
        .collect();
    assert_eq!(expected.len(), 4, "{text}");

    let staffed = chain_formed_at(&run);
    browser.script(&format!(
        "window.mrbpViewer.setTime({staffed}); return null;"
    ));
    let state = browser.state();
    let drawn = state["sites"].as_array().unwrap();
    assert_eq!(drawn.len(), expected.len(), "{state}");
    for (site, &(x, y, need)) in drawn.iter().zip(&expected) {
        assert_eq!(site["x"].as_f64(), Some(x), "{site}");
        assert_eq!(site["y"].as_f64(), Some(y), "{site}");
        assert_eq!(site["robots"].as_i64(), Some(need), "{site}");
        // The hexagon's red at its centre's left, clear of the white T.
        let (px, py) = (site["px"].as_f64().unwrap(), site["py"].as_f64().unwrap());
        let pixel = browser.script(&format!(
            "return Array.from(document.getElementById('map').getContext('2d').getImageData({}, {}, 1, 1).data);",
            (px - 6.0).round(),
            py.round()
        ));
        assert_eq!(pixel, json!([198, 40, 40, 255]), "site at ({x}, {y})");
    }
    let staffing = state["chain"].as_array().expect("every site staffed then");
    let needed: i64 = expected.iter().map(|s| s.2).sum();
    assert_eq!(staffing.len() as i64, needed, "{state}");
    // A ring round each of them, in the chain's blue on the canvas at the four points of
    // the compass (the rings are drawn last, over everything).
    let rings = state["rings"].as_array().unwrap();
    let mut ringed: Vec<&Value> = rings.iter().map(|r| &r["id"]).collect();
    let mut staff: Vec<&Value> = staffing.iter().collect();
    ringed.sort_by_key(|v| v.as_u64());
    staff.sort_by_key(|v| v.as_u64());
    assert_eq!(ringed, staff, "{state}");
    for ring in rings {
        let at = |k: &str| ring[k].as_f64().unwrap();
        let (px, py, r) = (at("px"), at("py"), at("r"));
        let blue = [(r, 0.0), (-r, 0.0), (0.0, r), (0.0, -r)]
            .iter()
            .filter(|(dx, dy)| {
                let pixel = browser.script(&format!(
                    "return Array.from(document.getElementById('map').getContext('2d').getImageData({}, {}, 1, 1).data);",
                    (px + dx).round(),
                    (py + dy).round()
                ));
                pixel == json!([21, 101, 192, 255])
            })
            .count();
        assert_eq!(blue, 4, "ring {ring}: {blue} of 4 points blue");
    }
    let legend: Vec<&str> = state["legend"]
        .as_array()
        .unwrap()
        .iter()
        .map(|item| item.as_str().unwrap())
        .collect();
    assert!(legend.contains(&"staffing a site"), "{legend:?}");
    assert!(legend.contains(&"every site staffed"), "{legend:?}");
    assert!(
        !legend.iter().any(|item| item.contains("chain")),
        "{legend:?}"
    );
    assert_no_errors(&browser, &state);
}

fn base64_decode(text: &str) -> Vec<u8> {
    let value = |c: u8| match c {
        b'A'..=b'Z' => c - b'A',
        b'a'..=b'z' => c - b'a' + 26,
        b'0'..=b'9' => c - b'0' + 52,
        b'+' => 62,
        b'/' => 63,
        _ => panic!("not base64: {c}"),
    };
    let digits: Vec<u8> = text
        .bytes()
        .filter(|&c| c != b'=' && c != b'\n')
        .map(value)
        .collect();
    digits
        .chunks(4)
        .flat_map(|chunk| {
            let n = chunk
                .iter()
                .enumerate()
                .fold(0u32, |n, (k, &d)| n | (u32::from(d) << (18 - 6 * k)));
            let bytes = [(n >> 16) as u8, (n >> 8) as u8, n as u8];
            bytes.into_iter().take(chunk.len() - 1)
        })
        .collect()
}

#[test]
fn the_live_view_streams_the_frames_of_the_run_as_it_goes() {
    let dir = tempfile::tempdir().unwrap();
    let run = dir.path().join("live");
    let mut sim = simulate(
        &run,
        &["--view", "--view-address", "127.0.0.1:0", "--no-render"],
    )
    .stderr(Stdio::piped())
    .spawn()
    .unwrap();
    let address = viewer_address(sim.stderr.take().unwrap());
    let _sim = Reaped(sim);

    let (status, scene) = http(&address, "GET", "/data", None);
    assert_eq!(status, 200);
    let scene: Value = serde_json::from_slice(&scene).unwrap();
    assert_eq!(scene["live"], true);
    assert_eq!(scene["robots"], 5, "paper-1 has five robots");

    // Server-sent events until the end of the run.
    let mut stream = TcpStream::connect(&address).unwrap();
    write!(stream, "GET /live HTTP/1.1\r\nHost: {address}\r\n\r\n").unwrap();
    let mut frames = Vec::new();
    let mut beliefs = 0;
    let mut ended = false;
    for line in BufReader::new(stream).lines() {
        let line = line.unwrap();
        if line == "event: end" {
            ended = true;
            break;
        }
        if let Some(data) = line.strip_prefix("data: ") {
            let chunk: Value = serde_json::from_str(data).unwrap();
            frames.extend(chunk["frames"].as_array().unwrap().iter().cloned());
            beliefs += chunk["beliefs"].as_array().unwrap().len();
        }
    }
    assert!(ended, "the stream ends with the run");
    // The run folder is written before the stream ends.
    let rows = poses(&run);
    assert_eq!(frames.len(), rows.len() / 5, "one frame per pose sample");
    for frame in &frames {
        let t = frame["t"].as_f64().unwrap();
        for (robot, pose) in frame["poses"].as_array().unwrap().iter().enumerate() {
            let (x, y) = pose_at(&rows, t, robot);
            assert!(
                (pose[0].as_f64().unwrap() - x).abs() < 1e-3,
                "{t}: {pose} vs {x}"
            );
            assert!(
                (pose[1].as_f64().unwrap() - y).abs() < 1e-3,
                "{t}: {pose} vs {y}"
            );
        }
    }
    assert_eq!(beliefs, 5 * 70, "every robot's beliefs once a second");
    let written = std::fs::read_to_string(run.join("beliefs.jsonl")).unwrap();
    assert_eq!(written.lines().count(), beliefs);
}
