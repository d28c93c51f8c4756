//! A robot process under attack: malformed, forged (wrong key, no key), replayed and
//! old-epoch datagrams sent at its port during a run are dropped and counted, and the robot
//! keeps working. The world and robots are started one by one (`mrbp world`, `mrbp robot`),
//! as on a LAN; every child is killed if the test fails.

use std::io::{BufRead, BufReader};
use std::net::{SocketAddr, UdpSocket};
use std::path::Path;
use std::process::{Command, Stdio};
use std::sync::mpsc;
use std::time::{Duration, Instant};

use mrbp_net::progress::WorldLine;
use mrbp_net::Children;
use mrbp_node::wire::{encode, BeaconMessage, Outgoing, Stamp, TeamKey};
use mrbp_node::RobotId;
use serde_json::Value;

const KEY: [u8; 32] = [0x5A; 32];

fn datagram(sender: u32, epoch: u32, sequence: u64, key: Option<[u8; 32]>) -> Vec<u8> {
    let key = key.map(TeamKey::new);
    let stamp = Stamp {
        sender: RobotId(sender),
        epoch,
        sequence,
    };
    encode(
        stamp,
        &Outgoing::Beacon(BeaconMessage::default()),
        key.as_ref(),
        1200,
    )
    .expect("a beacon fits")
    .bytes
}

fn free_addr() -> SocketAddr {
    let probe = UdpSocket::bind("127.0.0.1:0").expect("a free port");
    probe.local_addr().expect("its address")
}

#[test]
fn malformed_forged_and_replayed_datagrams_at_a_robot_are_counted_and_it_keeps_working() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let scenario = root.join("scenarios/paper-1.toml");
    let out = tempfile::tempdir().expect("temp dir");
    let key_file = out.path().join("team.key");
    let hex: String = KEY.iter().map(|b| format!("{b:02x}")).collect();
    std::fs::write(&key_file, hex).expect("key written");
    let cache = Path::new(env!("CARGO_TARGET_TMPDIR")).join("psi-cache");
    let exe = env!("CARGO_BIN_EXE_mrbp");
    let mut children = Children::new();

    let world = Command::new(exe)
        .arg("world")
        .arg(&scenario)
        .args(["--time-scale", "10", "--duration", "30", "--no-render"])
        .arg("--out")
        .arg(out.path())
        .arg("--cache-dir")
        .arg(&cache)
        .stdout(Stdio::piped())
        .stderr(Stdio::inherit())
        .spawn()
        .expect("the world starts");
    let w = children.adopt("world", world);
    let stdout = children.child_mut(w).stdout.take().expect("piped stdout");
    let (tx, lines) = mpsc::channel();
    std::thread::spawn(move || {
        for line in BufReader::new(stdout).lines().map_while(Result::ok) {
            if let Some(l) = WorldLine::parse(&line) {
                if tx.send(l).is_err() {
                    break;
                }
            }
        }
    });
    let Ok(WorldLine::Listening { addr: world_addr }) =
        lines.recv_timeout(Duration::from_secs(120))
    else {
        panic!("the world did not say where it listens");
    };

    let target = free_addr();
    let mut robots = Vec::new();
    for id in 0..5 {
        let mut robot = Command::new(exe);
        robot
            .arg("robot")
            .arg("--scenario")
            .arg(&scenario)
            .args(["--id", &id.to_string(), "--world", &world_addr.to_string()])
            .arg("--key-file")
            .arg(&key_file)
            .arg("--cache-dir")
            .arg(&cache)
            .stdout(Stdio::null())
            .stderr(Stdio::null());
        if id == 0 {
            robot.args(["--bind", &target.to_string()]);
        }
        robots.push(children.adopt(format!("robot {id}"), robot.spawn().expect("robot starts")));
    }

    // Wait until the run is under way, then attack robot 0 for a while.
    let began = Instant::now();
    let mut ticks = 0;
    while ticks < 10 {
        assert!(
            began.elapsed() < Duration::from_secs(120),
            "the run did not start"
        );
        if let Ok(WorldLine::Tick(_)) = lines.recv_timeout(Duration::from_secs(1)) {
            ticks += 1;
        }
    }
    let attacker = UdpSocket::bind("127.0.0.1:0").expect("attacker socket");
    let genuine = datagram(7, 5, 100, Some(KEY));
    let mut attacks: Vec<Vec<u8>> = vec![
        b"hello robot".to_vec(),
        vec![0u8; 3],
        vec![0xA5; 200],
        datagram(1, u32::MAX, 0, Some([0x11; 32])), // forged: another key
        datagram(2, u32::MAX, 0, None),             // a robot without the key
    ];
    attacks.push(genuine.clone()); // accepted once ...
    attacks.push(genuine); // ... then a replay
    attacks.push(datagram(7, 4, 200, Some(KEY))); // an older epoch than seen
    for _ in 0..3 {
        for a in &attacks {
            attacker.send_to(a, target).expect("sent");
        }
        std::thread::sleep(Duration::from_millis(100));
    }

    let status = children
        .wait_timeout(w, Duration::from_secs(120))
        .expect("waiting works")
        .expect("the world finishes");
    assert!(status.code().is_some(), "the world ran to its end");
    for &k in &robots {
        let s = children
            .wait_timeout(k, Duration::from_secs(10))
            .expect("waiting works")
            .expect("every robot exits when the world ends");
        assert!(s.success(), "a robot failed: {s:?}");
    }
    let text = std::fs::read_to_string(out.path().join("run.json")).expect("run.json");
    let run: Value = serde_json::from_str(&text).expect("JSON");
    let net = &run["robots"][0]["net"];
    let dropped = |reason: &str| net["dropped"][reason].as_u64().unwrap_or(0);
    // With a team key the tag is checked before anything is parsed: the short junk, the
    // zeros and the keyless beacon (no room for a tag) are too short for one, the long junk
    // and the forged beacon fail it. The genuine beacon repeated is a replay (twice a round
    // after the first).
    assert!(dropped("Truncated") >= 9, "{net:#}");
    assert!(dropped("BadTag") >= 6, "{net:#}");
    assert!(dropped("Replayed") >= 5, "{net:#}");
    assert!(dropped("OldEpoch") >= 3, "{net:#}");
    // Still working: it kept talking with its team, which heard it.
    let sent = net["advice_sent"].as_u64().unwrap_or(0) + net["shares_sent"].as_u64().unwrap_or(0);
    assert!(sent > 5, "{net:#}");
    // Robot 0 sees the goal: a root takes no advice, but its team shares beliefs with it.
    let heard =
        net["advice_received"].as_u64().unwrap_or(0) + net["shares_received"].as_u64().unwrap_or(0);
    assert!(heard > 0, "{net:#}");
    let team_bad_tags: u64 = (1..5)
        .map(|i| {
            run["robots"][i]["net"]["dropped"]["BadTag"]
                .as_u64()
                .unwrap_or(0)
        })
        .sum();
    assert_eq!(team_bad_tags, 0, "the keyed team hears each other");
}
