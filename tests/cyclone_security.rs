//! An independent implementation of DDS Security, Eclipse Cyclone DDS 0.10.2
//! (Debian's libddsc0debian with its security plugins), joins the secured
//! graph: a C subscriber (tests/cyclone/secure_listen.c, types from
//! tests/cyclone/NavSatFix.idl by Cyclone's idlc, both built here) with the
//! identity, permissions and governance of an observer enclave made by
//! launch-scripts/make-keystore.sh subscribes rt/usv/nav/cg/fix by its ROS 2
//! type name and must receive what the secured sensor-bridge and cg-reducer
//! (release binaries, --keystore) publish, with the values a secured Rust
//! subscriber receives. No unauthenticated participant is admitted and
//! both sides match endpoints only after the security handshake, so a
//! sample means that Cyclone and RustDDS authenticated each other
//! (certificates of the keystore's CA, the signed ECDH handshake) and
//! passed each other's access control (join, and Cyclone's reader against
//! its permissions). The control: the same program and configuration with an
//! identity from another CA (a second keystore) receives nothing in a wait
//! many times longer than the first one needed, and the vessel side (the
//! test's own RustDDS participant) records the refusal of exactly that
//! participant, while the first one is never refused (a stalled key
//! exchange with the test's participant aside: see the assertion).
//!
//! The governance of this test is weaker than the stack's
//! (make-keystore.sh's default), through its USV_KEYSTORE_*_PROTECTION
//! overrides: what both implementations accept (each kind tried against
//! the other) and what works in every run:
//! - kept: no unauthenticated participants, join access control, read and
//!   write access control on every topic;
//! - discovery_protection_kind, liveliness_protection_kind and
//!   metadata_protection_kind NONE (the stack: ENCRYPT): for an endpoint
//!   whose payload is not protected RustDDS 0.15.1 sends a second writer
//!   crypto token of transformation kind NONE, and Cyclone 0.10.2 refuses
//!   every token set with such a token unless the writer is not protected
//!   at all ("set_remote_datawriter_crypto_tokens: Invalid Crypto token");
//!   the secure builtin endpoints (discovery, liveliness) never protect the
//!   payload, so any of the three at SIGN or ENCRYPT leaves Cyclone without
//!   discovery or without the topic;
//! - data_protection_kind NONE (as the stack): RustDDS 0.15.1 cannot decode
//!   its own payload encryption (README);
//! - rtps_protection_kind NONE (the stack: ENCRYPT): with ENCRYPT (or SIGN)
//!   Cyclone received the samples in only about half of the runs: in the
//!   others it could not decode anything from the RustDDS participants after
//!   the handshake ("decoding rtps message ... failed", the key-exchange
//!   messages "EVP_DecryptFinal_ex ... failed"), never got their
//!   participant keys, and matched nothing.
//!
//! So in this test the topic data and discovery travel in plaintext on the
//! namespace's loopback. What is shown is authentication and access
//! control across the two implementations, not confidentiality between
//! them.
//!
//! Authentication itself needs vendor/rustdds (PATCHED.md): Cyclone writes
//! the handshake's algorithm names with their C string terminator, which
//! RustDDS 0.15.1 rejected. Cyclone's `IncludeOptionalFields` must be on:
//! RustDDS needs the optional dh1/dh2 and hashes in the handshake reply and
//! final messages.

use std::net::UdpSocket;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};
use usv_msgs::topics;
use usv_nav_tests::*;

const TEST: &str = "cyclone_dds_security_peer_reads_the_secured_graph_and_a_foreign_ca_peer_reads_nothing";
const TOPIC: &str = "rt/usv/nav/cg/fix";
/// The strongest governance both implementations accept in every run (see the top).
const GOVERNANCE: [(&str, &str); 5] = [
    ("USV_KEYSTORE_DISCOVERY_PROTECTION", "NONE"),
    ("USV_KEYSTORE_LIVELINESS_PROTECTION", "NONE"),
    ("USV_KEYSTORE_RTPS_PROTECTION", "NONE"),
    ("USV_KEYSTORE_METADATA_PROTECTION", "NONE"),
    ("USV_KEYSTORE_DATA_PROTECTION", "NONE"),
];
/// How long the foreign-CA peer is given: the permissioned one needed
/// 0.2–1.1 s on a quiet machine, 3.9 s beside the other test groups of
/// launch-scripts/run-tests.sh.
const FOREIGN_WAIT_S: f64 = 20.0;
/// The foreign peer's silence must last this many times what the
/// permissioned peer needed to its first sample, or it proves little.
const SILENCE_OVER_FIRST_SAMPLE: f64 = 3.0;

fn release_bin(name: &str) -> String {
    let dir = std::env::var_os("USV_RELEASE_BIN_DIR").map(PathBuf::from).unwrap_or_else(|| {
        std::env::var_os("CARGO_TARGET_DIR")
            .map(PathBuf::from)
            .unwrap_or_else(|| repo_root().join("target"))
            .join("release")
    });
    let p = dir.join(name);
    assert!(
        p.exists(),
        "{} not built: this test runs the release binaries (`cargo build --release --workspace --bins`; \
         launch-scripts/test-all.sh does it)",
        p.display()
    );
    p.to_str().expect("UTF-8 path").to_owned()
}

fn runs(tool: &str, arg: &str) -> bool {
    Command::new(tool).arg(arg).stdout(Stdio::null()).stderr(Stdio::null()).status().is_ok()
}

/// Where Debian installs Cyclone's security plugins (multiarch directory).
fn security_plugin_dir() -> Option<PathBuf> {
    std::fs::read_dir("/usr/lib")
        .ok()?
        .filter_map(Result::ok)
        .map(|e| e.path().join("libddsc0debian"))
        .find(|d| ["auth", "ac", "crypto"].iter().all(|p| d.join(format!("libdds_security_{p}.so")).exists()))
}

/// The Cyclone DDS security plugins, headers and idlc, or why not.
fn cyclone_or_skip() -> Option<PathBuf> {
    const HOW: &str = "apt-get install libddsc0debian cyclonedds-dev cyclonedds-tools \
                       (launch-scripts/test-all.sh does, as root)";
    if std::env::var_os("USV_NETNS").is_none() {
        skip(
            TEST,
            "needs the network namespace of launch-scripts/test-all.sh (Cyclone is given only lo, but DDS stays inside the namespace whatever it is configured to do)",
        );
        return None;
    }
    let missing: Vec<&str> = [
        ("openssl", runs("openssl", "version")),
        ("a C compiler (cc)", runs("cc", "--version")),
        ("Cyclone DDS's idlc (cyclonedds-tools)", runs("idlc", "-v")),
        ("Cyclone DDS's headers (cyclonedds-dev)", Path::new("/usr/include/dds/dds.h").exists()),
    ]
    .iter()
    .filter(|(_, ok)| !ok)
    .map(|(what, _)| *what)
    .collect();
    let plugins = security_plugin_dir();
    if !missing.is_empty() || plugins.is_none() {
        let mut what = missing.join(", ");
        if plugins.is_none() {
            what = [what, "Cyclone DDS's security plugins (libddsc0debian)".to_owned()]
                .into_iter()
                .filter(|s| !s.is_empty())
                .collect::<Vec<_>>()
                .join(", ");
        }
        skip(TEST, &format!("not installed: {what} — {HOW}"));
        // Written to the process's stderr, past the test harness's capture
        // (which swallows eprintln! of a passing test): a skip must be seen.
        let _ = std::io::Write::write_all(
            &mut std::io::stderr(),
            format!("!!!!! {TEST} SKIPPED: Cyclone DDS security interop NOT tested: {what} — {HOW}\n").as_bytes(),
        );
        return None;
    }
    plugins
}

/// The C subscriber, built against the installed libddsc.
fn build_listener(dir: &Path) -> PathBuf {
    let src = repo_root().join("tests/cyclone");
    let out = Command::new("idlc").arg("-o").arg(dir).arg(src.join("NavSatFix.idl")).output().expect("idlc");
    assert!(out.status.success(), "idlc failed:\n{}", String::from_utf8_lossy(&out.stderr));
    let exe = dir.join("secure_listen");
    let out = Command::new("cc")
        .args(["-O1", "-Wall", "-o"])
        .arg(&exe)
        .arg(src.join("secure_listen.c"))
        .arg(dir.join("NavSatFix.c"))
        .arg("-I")
        .arg(dir)
        .args(["-lddsc", "-lm"])
        .output()
        .expect("cc");
    assert!(out.status.success(), "cc failed:\n{}", String::from_utf8_lossy(&out.stderr));
    exe
}

fn make_keystore(dir: &Path, args: &[&str]) {
    let out = Command::new("bash")
        .arg(repo_root().join("launch-scripts/make-keystore.sh"))
        .arg(dir)
        .args(args)
        .envs(GOVERNANCE)
        .output()
        .expect("make-keystore.sh");
    assert!(out.status.success(), "make-keystore.sh failed:\n{}", String::from_utf8_lossy(&out.stderr));
}

/// Cyclone's configuration for one enclave: loopback only, its security
/// plugins and the enclave's files. Discovery by multicast on lo (the
/// namespace's lo has it) and no participant index: an index makes Cyclone
/// take the unicast port of that participant id, which a RustDDS
/// participant may hold already (both bind with address reuse, and the
/// kernel then hands each datagram to either, so discovery failed in about
/// half the runs); without one its unicast ports are ephemeral.
fn cyclone_config(enclave: &Path, plugins: &Path) -> String {
    let f = |name: &str| format!("file:{}", enclave.join(name).display());
    let lib = |name: &str| plugins.join(format!("libdds_security_{name}.so")).display().to_string();
    format!(
        r#"<CycloneDDS><Domain Id="any">
  <General>
    <Interfaces><NetworkInterface name="lo" multicast="true"/></Interfaces>
    <AllowMulticast>true</AllowMulticast>
  </General>
  <Discovery><ParticipantIndex>none</ParticipantIndex></Discovery>
  <Security>
    <Authentication>
      <Library path="{auth}" initFunction="init_authentication" finalizeFunction="finalize_authentication"/>
      <IdentityCertificate>{cert}</IdentityCertificate>
      <IdentityCA>{ca}</IdentityCA>
      <PrivateKey>{key}</PrivateKey>
      <IncludeOptionalFields>true</IncludeOptionalFields>
    </Authentication>
    <AccessControl>
      <Library path="{ac}" initFunction="init_access_control" finalizeFunction="finalize_access_control"/>
      <Governance>{gov}</Governance>
      <PermissionsCA>{pca}</PermissionsCA>
      <Permissions>{perm}</Permissions>
    </AccessControl>
    <Cryptographic>
      <Library path="{crypto}" initFunction="init_crypto" finalizeFunction="finalize_crypto"/>
    </Cryptographic>
  </Security>
  <Tracing><Verbosity>warning</Verbosity><OutputFile>stderr</OutputFile></Tracing>
</Domain></CycloneDDS>
"#,
        auth = lib("auth"),
        ac = lib("ac"),
        crypto = lib("crypto"),
        cert = f("cert.pem"),
        ca = f("identity_ca.cert.pem"),
        key = f("key.pem"),
        gov = f("governance.p7s"),
        pca = f("permissions_ca.cert.pem"),
        perm = f("permissions.p7s"),
    )
}

/// What one Cyclone run printed: its GUID prefix, the samples, its progress.
struct Peer {
    status: Option<i32>,
    guid: String,
    samples: Vec<serde_json::Value>,
    stderr: String,
}

fn spawn_peer(exe: &Path, config: &Path, domain: u16, count: u32, timeout_s: f64) -> std::process::Child {
    Command::new(exe)
        .args([TOPIC, &domain.to_string(), &count.to_string(), &timeout_s.to_string()])
        .env("CYCLONEDDS_URI", format!("file://{}", config.display()))
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("Cyclone listener")
}

fn finish(child: std::process::Child) -> Peer {
    let out = child.wait_with_output().expect("Cyclone listener output");
    let lines: Vec<serde_json::Value> =
        String::from_utf8_lossy(&out.stdout).lines().filter_map(|l| serde_json::from_str(l).ok()).collect();
    let guid = lines.iter().find_map(|v| v["guid"].as_str().map(str::to_owned)).unwrap_or_default();
    Peer {
        status: out.status.code(),
        guid,
        samples: lines.into_iter().filter(|v| v.get("header").is_some()).collect(),
        stderr: String::from_utf8_lossy(&out.stderr).into_owned(),
    }
}

/// Seconds from the peer's start to its first sample, from its progress line.
fn first_sample_s(stderr: &str) -> Option<f64> {
    stderr.lines().find_map(|l| l.strip_prefix("secure_listen: first sample after ")?.strip_suffix(" s")?.parse().ok())
}

#[test]
fn cyclone_dds_security_peer_reads_the_secured_graph_and_a_foreign_ca_peer_reads_nothing() {
    let Some(plugins) = cyclone_or_skip() else {
        return;
    };
    let started = Instant::now();
    let dir = test_dir("cyclone_security");
    let domain = unique_domain();
    let d = domain.to_string();
    let exe = build_listener(&dir);
    let keystore = dir.join("keystore");
    let foreign = dir.join("foreign-keystore");
    std::thread::scope(|s| {
        s.spawn(|| {
            make_keystore(
                &keystore,
                &["--vessel", "/usv", "--observer", "cyclone", "--observer", "monitor", "--domain", &d],
            )
        });
        // The same enclave name from another CA: a stranger's "cyclone".
        s.spawn(|| {
            make_keystore(&foreign, &["--vessel", "/usv", "--observer", "cyclone", "--shore-only", "--domain", &d])
        });
    });
    let governance = std::fs::read_to_string(keystore.join("enclaves/governance.xml")).expect("governance.xml");
    for (var, kind) in GOVERNANCE {
        let element = var.trim_start_matches("USV_KEYSTORE_").trim_end_matches("_PROTECTION").to_lowercase();
        assert!(
            governance.contains(&format!("<{element}_protection_kind>{kind}<")),
            "{var}={kind} not in the governance:\n{governance}"
        );
    }
    let config = dir.join("cyclone.xml");
    let foreign_config = dir.join("cyclone-foreign.xml");
    std::fs::write(&config, cyclone_config(&keystore.join("enclaves/shore/cyclone"), &plugins)).expect("config");
    std::fs::write(&foreign_config, cyclone_config(&foreign.join("enclaves/shore/cyclone"), &plugins)).expect("config");
    let setup_s = started.elapsed().as_secs_f64();

    // The vessel side's own participant: its RustDDS log records feed the
    // security watch, which names every participant refused.
    usv_node::logging::init_to_file("cyclone_security_monitor", &dir.join("monitor.log")).expect("monitor log");
    let rust_view = Listener::start_secured(topics::NAV_CG_FIX, domain, "/usv", &keystore, "/shore/monitor");
    let ks = keystore.to_str().expect("UTF-8");
    let port = free_udp_port();
    let input = format!("udp://127.0.0.1:{port}");
    let reducer = NodeProcess::start(&release_bin("cg-reducer"), &["--keystore", ks], domain, &dir);
    let bridge =
        NodeProcess::start(&release_bin("sensor-bridge"), &["--keystore", ks, "--input", &input], domain, &dir);

    // The NMEA feed runs for the whole test; the Cyclone peers start once
    // the secured graph delivers to the Rust subscriber, as a peer joining
    // a running vessel would.
    let feeding = std::sync::atomic::AtomicBool::new(true);
    let lines: Vec<String> = std::fs::read_to_string(test_data("gpsd/daemon/skytraq-PX1172RH_DS.log"))
        .expect("NMEA log")
        .lines()
        .filter(|l| l.starts_with('$'))
        .map(|l| format!("{l}\r\n"))
        .collect();
    let (done, peers_s) = std::thread::scope(|s| {
        s.spawn(|| {
            let tx = UdpSocket::bind("127.0.0.1:0").expect("udp");
            while feeding.load(std::sync::atomic::Ordering::Relaxed) {
                for line in &lines {
                    let _ = tx.send_to(line.as_bytes(), ("127.0.0.1", port));
                    std::thread::sleep(Duration::from_millis(2));
                }
            }
        });
        let graph_up = wait_until(Duration::from_secs(30), || rust_view.count() > 0);
        let t_peers = Instant::now();
        let mut done = (None, None);
        if graph_up {
            let mut peer = Some(spawn_peer(&exe, &config, domain, 10, 30.0));
            let mut stranger = Some(spawn_peer(&exe, &foreign_config, domain, 1, FOREIGN_WAIT_S));
            // Each peer ends by itself (count or timeout); the bound is a backstop.
            while (peer.is_some() || stranger.is_some()) && t_peers.elapsed() < Duration::from_secs(45) {
                if let Some(c) = peer.take_if(|c| matches!(c.try_wait(), Ok(Some(_)))) {
                    done.0 = Some(finish(c));
                }
                if let Some(c) = stranger.take_if(|c| matches!(c.try_wait(), Ok(Some(_)))) {
                    done.1 = Some(finish(c));
                }
                std::thread::sleep(Duration::from_millis(50));
            }
            for mut c in peer.into_iter().chain(stranger) {
                let _ = c.kill();
                let _ = c.wait();
            }
        }
        feeding.store(false, std::sync::atomic::Ordering::Relaxed);
        (done, t_peers.elapsed().as_secs_f64())
    });
    let logs = || format!("--- cg-reducer\n{}\n--- sensor-bridge\n{}", reducer.log_plain(), bridge.log_plain());
    assert!(
        rust_view.count() > 0,
        "the secured graph delivered no nav/cg/fix to the Rust subscriber in 30 s\n{}",
        logs()
    );
    let (Some(ok), Some(refused)) = done else {
        panic!("a Cyclone listener did not end within 45 s (it has its own timeout)\n{}", logs());
    };

    // The permissioned peer: authenticated, admitted, decrypted.
    assert_eq!(
        ok.status,
        Some(0),
        "the permissioned Cyclone peer did not receive 10 samples:\n{}\n{}",
        ok.stderr,
        logs()
    );
    assert_eq!(ok.samples.len(), 10, "{}", ok.stderr);
    let rust = rust_view.snapshot();
    let mut matched = 0;
    for s in &ok.samples {
        let sec = s["header"]["stamp"]["sec"].as_i64().expect("sec");
        let nsec = s["header"]["stamp"]["nanosec"].as_i64().expect("nanosec");
        let Some(r) =
            rust.iter().find(|r| i64::from(r.header.stamp.sec) == sec && i64::from(r.header.stamp.nanosec) == nsec)
        else {
            continue;
        };
        matched += 1;
        assert_eq!(Some(r.latitude), s["latitude"].as_f64(), "Cyclone and RustDDS disagree: {s}");
        assert_eq!(Some(r.longitude), s["longitude"].as_f64(), "{s}");
        assert_eq!(Some(r.altitude), s["altitude"].as_f64(), "{s}");
        assert_eq!(s["header"]["frame_id"].as_str(), Some(r.header.frame_id.as_str()), "{s}");
        assert_eq!(s["status"]["status"].as_i64(), Some(i64::from(r.status.status)), "{s}");
        assert_eq!(s["status"]["service"].as_i64(), Some(i64::from(r.status.service)), "{s}");
        let cov: Vec<f64> =
            s["position_covariance"].as_array().expect("cov").iter().filter_map(|v| v.as_f64()).collect();
        assert_eq!(cov, r.position_covariance.to_vec(), "{s}");
        assert_eq!(s["position_covariance_type"].as_i64(), Some(i64::from(r.position_covariance_type)), "{s}");
    }
    assert!(
        matched >= 5,
        "only {matched} of the Cyclone peer's samples were also received by the Rust subscriber ({} samples)",
        rust.len()
    );
    let first_s = first_sample_s(&ok.stderr).expect("the peer's first-sample line");

    // The control: a stranger, refused.
    assert_eq!(refused.status, Some(3), "the foreign-CA peer did not time out:\n{}", refused.stderr);
    assert!(refused.samples.is_empty(), "the foreign-CA peer received {:?}", refused.samples);
    assert!(refused.stderr.contains("no publisher matched"), "{}", refused.stderr);
    assert!(
        FOREIGN_WAIT_S >= SILENCE_OVER_FIRST_SAMPLE * first_s,
        "the permissioned peer needed {first_s:.1} s to its first sample: {FOREIGN_WAIT_S} s of silence prove little"
    );
    assert_eq!(refused.guid.len(), 24, "no GUID prefix from the foreign-CA peer");
    assert_ne!(refused.guid, ok.guid);
    let watch = usv_node::security::watch().snapshot();
    use usv_node::security::AttemptKind::{AuthenticationFailed, AuthenticationStalled};
    let of = |guid: &str| -> Vec<String> {
        watch
            .recent
            .iter()
            .filter(|a| a.participant.eq_ignore_ascii_case(guid))
            .map(|a| a.kind.name().to_owned())
            .collect()
    };
    let stranger_refusals = of(&refused.guid);
    assert!(
        stranger_refusals.iter().any(|k| k == AuthenticationFailed.name() || k == AuthenticationStalled.name()),
        "the vessel side did not record the foreign-CA peer {} as refused: {:?}",
        refused.guid,
        watch.recent
    );
    // A stall is no refusal: RustDDS 0.15.1 drops a key-exchange message to
    // a Cyclone reader it has not made a proxy for yet ("Data is meant for
    // the single reader ... but a proxy for this reader was not provided"),
    // so the test's own participant and the permissioned peer sometimes
    // never finish their key exchange; the graph's nodes did, as the
    // samples show. Every other kind is a verdict against the peer.
    let ok_records = of(&ok.guid);
    assert!(
        ok_records.iter().all(|k| k == AuthenticationStalled.name()),
        "the permissioned peer {} was refused: {:?}",
        ok.guid,
        watch.recent
    );

    eprintln!(
        "Cyclone DDS 0.10.2 secured peer {}: 10 samples of {TOPIC}, first after {first_s:.2} s, {matched} matched \
         the Rust subscriber's bit for bit; foreign-CA peer {}: 0 samples in {FOREIGN_WAIT_S} s, refused on the \
         vessel side ({}); the permissioned peer's records there: {:?}; setup {setup_s:.1} s, peers \
         {peers_s:.1} s, test {:.1} s",
        ok.guid,
        refused.guid,
        stranger_refusals.join(", "),
        ok_records,
        started.elapsed().as_secs_f64()
    );
}
