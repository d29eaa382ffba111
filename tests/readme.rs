//! The README is part of the interface: its topic table and its commands
//! must be the real ones.

use usv_nav_tests::repo_root;

fn readme() -> String {
    std::fs::read_to_string(repo_root().join("README.md")).expect("README.md")
}

#[test]
fn readme_topic_table_is_the_topic_table() {
    let table = usv_msgs::topics::markdown_table();
    assert!(readme().contains(&table), "README.md's topic table is out of date; replace it with:\n{table}");
}

#[test]
fn ci_runs_the_readme_test_command() {
    let ci = std::fs::read_to_string(repo_root().join(".ci/run")).expect(".ci/run");
    let cmd = "launch-scripts/test-all.sh";
    assert!(readme().contains(&format!("bash {cmd}")), "README must give `bash {cmd}`");
    assert!(ci.lines().any(|l| !l.trim_start().starts_with('#') && l.contains(cmd)), ".ci/run must call {cmd}");
}
