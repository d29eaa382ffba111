//! Shared helpers of the integration tests.
#![allow(dead_code)]

use planner_engine::Ship;
use std::path::PathBuf;

pub fn crate_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// The workspace's shared test data (`tests/data/` at the root).
pub fn workspace_data() -> PathBuf {
    crate_dir().join("../../../tests/data")
}

pub fn example_ship() -> Ship {
    match Ship::load(&crate_dir().join("ships/example_container_2100teu.yaml")) {
        Ok(s) => s,
        Err(e) => panic!("example ship file: {e}"),
    }
}
