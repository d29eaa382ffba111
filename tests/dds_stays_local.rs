//! Proof by packet capture that participants restricted to loopback send no
//! DDS packet on any other interface. The test builds its own pair of network
//! namespaces joined by a veth link (a stand-in for a ship's or an office's
//! network), runs the nodes in one of them with the restriction, and captures
//! RTPS on the veth. A control run without the restriction must show traffic
//! there, or the capture proves nothing.

use std::process::Command;
use std::time::Duration;
use usv_nav_tests::*;

struct NetnsPair {
    a: String,
    b: String,
}

impl NetnsPair {
    fn create() -> Option<NetnsPair> {
        let id = std::process::id() % 10000;
        let (a, b) = (format!("usvcapa{id}"), format!("usvcapb{id}"));
        let (va, vb) = (format!("vcapa{id}"), format!("vcapb{id}"));
        let run = |args: &[&str]| Command::new("ip").args(args).status().map(|s| s.success()).unwrap_or(false);
        let _ = run(&["netns", "del", &a]);
        let _ = run(&["netns", "del", &b]);
        if !run(&["netns", "add", &a]) {
            return None;
        }
        let ok = run(&["netns", "add", &b])
            && run(&["link", "add", &va, "netns", &a, "type", "veth", "peer", "name", &vb, "netns", &b])
            && run(&["-n", &a, "link", "set", "lo", "up"])
            && run(&["-n", &a, "link", "set", "lo", "multicast", "on"])
            && run(&["-n", &a, "addr", "add", "10.201.0.1/30", "dev", &va])
            && run(&["-n", &b, "addr", "add", "10.201.0.2/30", "dev", &vb])
            && run(&["-n", &a, "link", "set", &va, "up", "multicast", "on"])
            && run(&["-n", &b, "link", "set", &vb, "up", "multicast", "on"])
            && run(&["-n", &a, "route", "add", "224.0.0.0/4", "dev", &va]);
        let pair = NetnsPair { a, b };
        if ok { Some(pair) } else { None }
    }
}

impl Drop for NetnsPair {
    fn drop(&mut self) {
        for ns in [&self.a, &self.b] {
            let _ = Command::new("ip").args(["netns", "del", ns]).status();
        }
    }
}

/// Runs the bridge and the reducer in namespace `ns` for a few seconds while
/// capturing on its veth; returns the number of RTPS packets seen there.
fn rtps_packets_on_veth(ns: &str, restrict: bool, dir: &std::path::Path, tag: &str) -> usize {
    let id = std::process::id() % 10000;
    let veth = format!("vcapa{id}");
    let pcap = dir.join(format!("{tag}.pcap"));
    let mut tcpdump = Command::new("ip")
        .args(["netns", "exec", ns, "tcpdump", "-i", &veth, "-U", "-n", "-w"])
        .arg(&pcap)
        .arg("udp")
        .stderr(std::process::Stdio::null())
        .spawn()
        .expect("tcpdump (apt-get install tcpdump)");
    std::thread::sleep(Duration::from_millis(800));
    let env: Vec<(&str, &str)> =
        vec![("USV_DDS_INTERFACES", if restrict { "127.0.0.1" } else { "<unset>" }), ("USV_TEST_TAG", tag)];
    let domain = unique_domain();
    {
        let _bridge =
            NodeProcess::start_in(Some(ns), "sensor-bridge", &["--input", "udp://127.0.0.1:0"], domain, dir, &env);
        let _reducer = NodeProcess::start_in(Some(ns), "cg-reducer", &[], domain, dir, &env);
        std::thread::sleep(Duration::from_secs(5));
    }
    std::thread::sleep(Duration::from_millis(500));
    let _ = Command::new("kill").arg("-INT").arg(tcpdump.id().to_string()).status();
    let _ = tcpdump.wait();
    // RTPS messages start with the magic "RTPS" right after the UDP header.
    let out = Command::new("tcpdump")
        .args(["-r"])
        .arg(&pcap)
        .args(["-n", "udp[8:4] = 0x52545053"])
        .stderr(std::process::Stdio::null())
        .output()
        .expect("tcpdump -r");
    String::from_utf8_lossy(&out.stdout).lines().count()
}

#[test]
fn participants_restricted_to_loopback_send_nothing_on_other_interfaces() {
    let Some(pair) = NetnsPair::create() else {
        eprintln!("SKIPPED: this machine does not allow creating network namespaces (needs root and iproute2)");
        return;
    };
    let dir = test_dir("dds_stays_local");

    let leaked = rtps_packets_on_veth(&pair.a, false, &dir, "unrestricted");
    assert!(
        leaked > 0,
        "control run: an unrestricted participant should announce itself on the veth; the capture saw nothing, so it proves nothing"
    );

    let restricted = rtps_packets_on_veth(&pair.a, true, &dir, "restricted");
    assert_eq!(restricted, 0, "participants restricted to 127.0.0.1 sent {restricted} RTPS packets on the veth");
    eprintln!("RTPS packets on the veth: unrestricted {leaked}, restricted to loopback {restricted}");
}
