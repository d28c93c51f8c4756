//! Both links under attack. MRBP datagrams: malformed, forged (wrong key, no key), replayed
//! and old-epoch ones sent at a robot's port during a run are dropped and counted, and the
//! robot keeps working. The world link: the same at the world's port and at a robot's, each
//! refusal counted by its reason. The world and robots are started one by one (`mrbp world`,
//! `mrbp robot`), as on a LAN; every child is killed if the test fails.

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
fn malformed_forged_and_replayed_datagrams_at_a_robot_and_the_world_are_counted_and_they_keep_working(
) {
    use mrbp_net::protocol::{encode as seal_world, RobotStatus, Seal, ToWorld};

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
        .arg("--key-file")
        .arg(&key_file)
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

    // The test plays robot 4 itself, so that it can replay its own world datagrams.
    let world_key = TeamKey::new(KEY);
    let me = UdpSocket::bind("127.0.0.1:0").expect("robot 4's socket");
    let as_robot_4 = |m: &ToWorld, epoch: u32, sequence: u64| {
        let bytes = seal_world(m, Seal { epoch, sequence }, Some(&world_key));
        me.send_to(&bytes, world_addr).expect("sent");
    };
    as_robot_4(&ToWorld::Hello { id: 4 }, 9, 0);
    let target = free_addr();
    let mut robots = Vec::new();
    for id in 0..4 {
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
    // At the world: junk too short for a header, another key, no key, a stranger with the key, a second claim to a
    // live id; and from robot 4's own address a replay and an older epoch.
    let status = ToWorld::Status(RobotStatus::default());
    for round in 0..3u64 {
        attacker.send_to(&[0xA5; 10], world_addr).expect("sent");
        let from_attacker = |m: &ToWorld, epoch: u32, key: Option<&TeamKey>| {
            let bytes = seal_world(m, Seal { epoch, sequence: 1 }, key);
            attacker.send_to(&bytes, world_addr).expect("sent");
        };
        from_attacker(&status, 9, Some(&TeamKey::new([0x11; 32]))); // forged: another key
        from_attacker(&status, 9, None); // forged: no key
        from_attacker(&status, 9, Some(&world_key)); // a stranger with the key
        from_attacker(&ToWorld::Hello { id: 0 }, u32::MAX, Some(&world_key)); // a live id
        as_robot_4(&status, 9, 1 + round);
        as_robot_4(&status, 9, 1 + round);
        as_robot_4(&status, 8, 100);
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
    // Still working: it beaconed twice a second for the 30 s, and at every message period
    // (1 s) it either sent its team what they had not heard or withheld what they
    // acknowledged (acknowledged quiet): a settled root sends little.
    let count = |field: &str| net[field].as_u64().unwrap_or(0);
    let sent = count("advice_sent") + count("shares_sent");
    assert!(sent >= 1, "{net:#}");
    assert!(sent + count("messages_withheld") >= 20, "{net:#}");
    assert!(count("beacons_sent") >= 50, "{net:#}");
    // Robot 0 sees the goal: a root takes no advice, but its team shares beliefs with it.
    let heard =
        net["advice_received"].as_u64().unwrap_or(0) + net["shares_received"].as_u64().unwrap_or(0);
    assert!(heard > 0, "{net:#}");
    let team_bad_tags: u64 = (1..4)
        .map(|i| {
            run["robots"][i]["net"]["dropped"]["BadTag"]
                .as_u64()
                .unwrap_or(0)
        })
        .sum();
    assert_eq!(team_bad_tags, 0, "the keyed team hears each other");
    let world_net = &run["net"];
    let rejected = |reason: &str| world_net["rejected"][reason].as_u64().unwrap_or(0);
    assert_eq!(rejected("replayed"), 3, "{world_net:#}");
    assert_eq!(rejected("old_epoch"), 3, "{world_net:#}");
    assert_eq!(rejected("bad_tag"), 6, "{world_net:#}");
    assert_eq!(rejected("malformed"), 3, "{world_net:#}");
    assert!(
        world_net["stranger_datagrams"].as_u64().unwrap_or(0) >= 3,
        "{world_net:#}"
    );
    assert!(
        world_net["refused_hellos"].as_u64().unwrap_or(0) >= 3,
        "{world_net:#}"
    );
    for i in 0..4 {
        let refused = &run["robots"][i]["net"]["world_rejected"];
        assert_eq!(
            refused["bad_tag"].as_u64().unwrap_or(0) + refused["malformed"].as_u64().unwrap_or(0),
            0,
            "the keyed world and robots hear each other: {refused}"
        );
    }
}

/// The test is the world of one robot process: it welcomes it and senses for it over a
/// keyed link, then sends forged (another key, no key), replayed, old-epoch and malformed
/// world datagrams, and shutdowns without the control token. The robot refuses every one,
/// counts each by its reason, keeps driving, and obeys the genuine shutdown.
#[test]
fn a_robot_refuses_every_forged_replayed_and_old_epoch_world_datagram_and_a_tokenless_shutdown() {
    use mrbp_net::protocol::{
        decode, encode, ControlToken, RobotStatus, Scan, Seal, ToRobot, ToWorld, CONTROL_TOKEN_ENV,
    };

    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let scenario_path = root.join("scenarios/paper-1.toml");
    let scenario = mrbp_sim::Scenario::load(&scenario_path, None).expect("the shipped scenario");
    let dir = tempfile::tempdir().expect("temp dir");
    let key_file = dir.path().join("team.key");
    std::fs::write(&key_file, KEY).expect("key written");
    let key = TeamKey::new(KEY);
    let token = ControlToken([0x77; 16]);
    let world = UdpSocket::bind("127.0.0.1:0").expect("the test's world socket");
    world
        .set_read_timeout(Some(Duration::from_millis(200)))
        .expect("timeout set");
    let log = dir.path().join("robot.log");
    let mut children = Children::new();
    let robot = Command::new(env!("CARGO_BIN_EXE_mrbp"))
        .env(CONTROL_TOKEN_ENV, token.to_hex())
        .arg("robot")
        .arg("--scenario")
        .arg(&scenario_path)
        .args(["--id", "0", "--epoch", "5"])
        .args(["--world", &world.local_addr().expect("address").to_string()])
        .arg("--key-file")
        .arg(&key_file)
        .arg("--cache-dir")
        .arg(Path::new(env!("CARGO_TARGET_TMPDIR")).join("psi-cache"))
        .stdout(Stdio::null())
        .stderr(std::fs::File::create(&log).expect("log file"))
        .spawn()
        .expect("the robot starts");
    let r = children.adopt("robot", robot);

    // Receives until a message from the robot satisfies `want`; every one is sealed.
    let mut buf = [0u8; 4096];
    let mut receive = |want: &dyn Fn(&ToWorld) -> bool| -> (SocketAddr, ToWorld) {
        let began = Instant::now();
        loop {
            assert!(
                began.elapsed() < Duration::from_secs(120),
                "the robot did not say what was expected"
            );
            let Ok((n, from)) = world.recv_from(&mut buf) else {
                continue;
            };
            let (seal, m) = decode::<ToWorld>(&buf[..n], Some(&key)).expect("sealed by the robot");
            assert_eq!(seal.epoch, 5, "the robot seals in its epoch");
            if want(&m) {
                return (from, m);
            }
        }
    };
    let (robot_addr, _) = receive(&|m| matches!(m, ToWorld::Hello { id: 0 }));
    let seal = |epoch, sequence| Seal { epoch, sequence };
    let mut sequence = 0;
    let mut send = |m: &ToRobot, key: Option<&TeamKey>, epoch: u32, seq: Option<u64>| {
        let s = seq.unwrap_or_else(|| {
            sequence += 1;
            sequence
        });
        let bytes = encode(m, seal(epoch, s), key);
        world.send_to(&bytes, robot_addr).expect("sent");
        s
    };
    let welcome = ToRobot::Welcome {
        id: 0,
        time_us: 0,
        dt_us: 50_000,
        time_scale: 1.0,
        robots: 5,
    };
    send(&welcome, Some(&key), 100, None);
    let pose = scenario.poses[0];
    let sense = |time_us: u64| ToRobot::Sense {
        time_us,
        pose: [pose.x, pose.y, pose.theta],
        scan: Some(Scan {
            angle_min: -std::f64::consts::FRAC_PI_2,
            angle_increment: std::f64::consts::PI / 180.0,
            range_max: 8.0,
            ranges: vec![8.0; 181],
        }),
        goals_seen: mrbp_cos::GoalsInView::none(),
    };
    let first = send(&sense(50_000), Some(&key), 100, None);
    receive(&|m| matches!(m, ToWorld::Drive { .. }));

    let other = TeamKey::new([0x11; 32]);
    for round in 0..3u64 {
        let t = 100_000 + round * 50_000;
        send(&sense(t), Some(&other), 100, None); // forged: another key
        send(&sense(t), None, 100, None); // forged: no key
        send(&sense(t), Some(&key), 100, Some(first)); // replayed
        send(&sense(t), Some(&key), 99, None); // an older epoch of the world
        world.send_to(&[0xA5; 10], robot_addr).expect("sent"); // junk, too short
        send(&ToRobot::Shutdown { token: None }, Some(&key), 100, None);
        let wrong = Some(ControlToken([0x78; 16]));
        send(&ToRobot::Shutdown { token: wrong }, Some(&key), 100, None);
    }
    // Still working: a genuine sensing is answered with a command.
    send(&sense(300_000), Some(&key), 100, None);
    receive(&|m| matches!(m, ToWorld::Drive { .. }));
    let mut last: Option<RobotStatus> = None;
    let began = Instant::now();
    while children
        .wait_timeout(r, Duration::from_millis(100))
        .expect("waiting works")
        .is_none()
    {
        assert!(began.elapsed() < Duration::from_secs(10), "no shutdown");
        send(
            &ToRobot::Shutdown { token: Some(token) },
            Some(&key),
            100,
            None,
        );
        if let (_, ToWorld::Status(s)) = receive(&|m| matches!(m, ToWorld::Status(_))) {
            last = Some(s);
        }
    }
    let rejected = last.expect("a last status").world_rejected;
    // Every attack refused, by its reason; nothing genuine refused.
    assert_eq!(rejected.bad_tag, 6, "{rejected:?}");
    assert_eq!(rejected.replayed, 3, "{rejected:?}");
    assert_eq!(rejected.old_epoch, 3, "{rejected:?}");
    assert_eq!(rejected.malformed, 3, "{rejected:?}");
    assert_eq!(rejected.no_token, 6, "{rejected:?}");
    let text = std::fs::read_to_string(&log).expect("the robot's log");
    assert!(text.contains("robot 0 done"), "{text}");
}
