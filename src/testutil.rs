//! Test-only helpers shared by unit and integration tests.
//!
//! Room: locating the shared golden data; nothing here is used by the simulator itself.
use std::path::PathBuf;

/// The `shared/` folder holding `spec/` and `golden/`.
///
/// The `LMP_SHARED` environment variable, else `<manifest>/../shared` (where CI puts it).
pub fn shared_dir() -> PathBuf {
    if let Ok(p) = std::env::var("LMP_SHARED") {
        return PathBuf::from(p);
    }
    PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/../shared"))
}

/// `shared/golden/granular_cases.json`.
pub fn granular_cases_path() -> PathBuf {
    shared_dir().join("golden").join("granular_cases.json")
}
