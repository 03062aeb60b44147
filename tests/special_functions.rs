//! next(filevar) where LAMMPS cannot be compared: at the end of the file LAMMPS 22 Jul 2025
//! crashes (segmentation fault after deleting the variable mid-evaluation); lmp-rs returns the
//! last value and deletes the variable, as its `next` command does. The comparable parts are
//! the validation case `interp_special_next_isos` and the `inputs/bad/formula_*` scripts.
mod common;
use common::*;

#[test]
fn next_at_end_of_file_returns_last_value_and_deletes() {
    let dir = scratch("nextend");
    std::fs::write(dir.join("v.txt"), "4\n# c\n5.5\n").unwrap();
    std::fs::write(
        dir.join("in.t"),
        "variable f file v.txt\nprint \"$(next(f)) $(next(f)) $(is_defined(variable,f))\"\n\
         print \"${f}\"\n",
    )
    .unwrap();
    let r = run_lmp(&dir, &["-in", "in.t", "-log", "none", "-echo", "none"]);
    let lines: Vec<&str> = r.stdout.lines().collect();
    assert_eq!(lines[1], "4 5.5 0", "{}", r.stdout);
    assert!(lines[2].starts_with("ERROR on proc 0: Substitution for illegal variable f"));
    assert_eq!(r.code, 1);
    let _ = std::fs::remove_dir_all(&dir);
}
