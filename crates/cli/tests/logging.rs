//! `RUST_LOG` reaches the crates' logs: a world server started with
//! `RUST_LOG=mrbp_net=debug` says on standard error that it dropped a malformed datagram, and
//! says nothing of it without.

use std::io::{BufRead, BufReader, Read};
use std::net::UdpSocket;
use std::path::Path;
use std::process::{Command, Stdio};
use std::time::Duration;

use mrbp_net::progress::WorldLine;

/// Starts a world server with `rust_log`, sends it one malformed datagram, stops it and
/// returns what it wrote to standard error.
fn world_stderr_after_a_bad_datagram(rust_log: Option<&str>) -> String {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let out = tempfile::tempdir().expect("temp dir");
    let cache = Path::new(env!("CARGO_TARGET_TMPDIR")).join("psi-cache");
    let mut cmd = Command::new(env!("CARGO_BIN_EXE_mrbp"));
    cmd.arg("world")
        .arg(root.join("scenarios/paper-1.toml"))
        .args(["--time-scale", "10", "--duration", "5", "--no-render"])
        .arg("--out")
        .arg(out.path())
        .arg("--cache-dir")
        .arg(&cache)
        .env_remove("RUST_LOG")
        .stdout(Stdio::piped())
        .stderr(Stdio::piped());
    if let Some(filter) = rust_log {
        cmd.env("RUST_LOG", filter);
    }
    let mut world = cmd.spawn().expect("the world starts");
    let stdout = world.stdout.take().expect("piped stdout");
    let addr = BufReader::new(stdout)
        .lines()
        .map_while(Result::ok)
        .find_map(|l| match WorldLine::parse(&l) {
            Some(WorldLine::Listening { addr }) => Some(addr),
            _ => None,
        })
        .expect("the world says where it listens");
    let socket = UdpSocket::bind("127.0.0.1:0").expect("a socket");
    socket.send_to(b"not a world datagram", addr).expect("sent");
    std::thread::sleep(Duration::from_millis(500));
    world.kill().expect("the world stops");
    let mut stderr = String::new();
    world
        .stderr
        .take()
        .expect("piped stderr")
        .read_to_string(&mut stderr)
        .expect("stderr read");
    let _ = world.wait();
    stderr
}

#[test]
fn rust_log_turns_on_the_network_crate_s_debug_log() {
    let with = world_stderr_after_a_bad_datagram(Some("mrbp_net=debug"));
    assert!(with.contains("bad datagram from"), "stderr: {with}");
    let without = world_stderr_after_a_bad_datagram(None);
    assert!(!without.contains("bad datagram from"), "stderr: {without}");
}
