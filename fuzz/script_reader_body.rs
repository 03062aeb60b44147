// The body of the `script_reader` fuzz target, shared (by `include!`) with
// tests/fuzz_readers.rs, which runs it on stable inside `cargo test`.
/// The script reader (logical lines: `&` continuation, `"""` blocks, comments, a label
/// search) and word splitting (quotes) on arbitrary bytes; a panic is a bug.
pub fn script_reader_case(data: &[u8]) {
    use lmp_rs::input::reader::ScriptReader;
    use lmp_rs::input::words;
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
}
