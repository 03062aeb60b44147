//! Test-only helpers shared by unit and integration tests.
//!
//! Room: locating the shared golden data; nothing here is used by the simulator itself.
use std::path::PathBuf;

/// The `shared/` folder holding `spec/` and `golden/`.
///
/// Looked up, in order: the `LMP_SHARED` environment variable, `<manifest>/../shared`,
/// then `/work/shared`.
pub fn shared_dir() -> PathBuf {
    if let Ok(p) = std::env::var("LMP_SHARED") {
        return PathBuf::from(p);
    }
    let beside = PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/../shared"));
    if beside.join("golden").is_dir() {
        return beside;
    }
    PathBuf::from("/work/shared")
}

/// `shared/golden/granular_cases.json`.
pub fn granular_cases_path() -> PathBuf {
    shared_dir().join("golden").join("granular_cases.json")
}
