//! Fuzz target: the script reader (logical lines: `&` continuation, `"""` blocks, comments)
//! and word splitting (quotes), on arbitrary bytes. Any panic is a bug: user input must only
//! ever produce an `ERROR`.
#![no_main]
use libfuzzer_sys::fuzz_target;
use lmp_rs::input::reader::ScriptReader;
use lmp_rs::input::words;

fuzz_target!(|data: &[u8]| {
    let text = String::from_utf8_lossy(data);
    let mut r = ScriptReader::new();
    r.push_text("fuzz", &text);
    // a label search over the whole text, then plain reading after a rewind
    r.start_label_search("nowhere");
    let _ = r.next_line();
    let mut r = ScriptReader::new();
    r.push_text("fuzz", &text);
    while let Ok(Some(line)) = r.next_line() {
        let stripped = words::strip_comment(&line.text);
        let _ = words::split_words(stripped);
        let _ = words::split_words_spans(stripped);
        let _ = words::count_triple(&line.text);
    }
});
