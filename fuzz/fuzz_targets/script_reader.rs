//! Fuzz target: the script reader (logical lines: `&` continuation, `"""` blocks, comments)
//! and word splitting (quotes), on arbitrary bytes. Any panic is a bug: user input must only
//! ever produce an `ERROR`. The body is `fuzz/script_reader_body.rs`, which
//! `tests/fuzz_readers.rs` also runs (mutations of the corpus, on stable, in `cargo test`).
#![no_main]
use libfuzzer_sys::fuzz_target;

include!("../script_reader_body.rs");

fuzz_target!(|data: &[u8]| {
    script_reader_case(data);
});
