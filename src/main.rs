fn main() {
    eprintln!("lmp-rs: under construction");
    std::process::exit(1);
}
