//! Golden replays of the input-language scripts that need no simulation
//! (`shared/golden/formats/parse`, constant and mock-atom parts of `formulas`), driven by a
//! tiny dispatcher over the reader, substitution, splitting, variables and `if`.
#![allow(clippy::excessive_precision)]
use lmp_rs::error::Result;
use lmp_rs::input::env::{Env, StepInfo};
use lmp_rs::input::ifexpr;
use lmp_rs::input::reader::ScriptReader;
use lmp_rs::input::subst::substitute;
use lmp_rs::input::variable::Variables;
use lmp_rs::input::words::{split_words, strip_comment};
use std::path::PathBuf;

fn golden(rel: &str) -> PathBuf {
    let mut p = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    p.push("../../shared/golden/formats");
    if !p.exists() {
        p = PathBuf::from("/work/shared/golden/formats");
    }
    p.join(rel)
}

/// A simulation stand-in: the three atoms and box of `formulas/in.formulas`.
#[derive(Default)]
struct MockEnv {
    step: i64,
    box_exists: bool,
}

impl Env for MockEnv {
    fn step_info(&self) -> StepInfo {
        StepInfo {
            ntimestep: self.step,
            beginstep: 0,
            endstep: self.step,
            dt: 1e-5,
            box_exists: self.box_exists,
            ..Default::default()
        }
    }
    fn thermo_keyword(&self, w: &str) -> Option<Result<f64>> {
        let l = 0.01f64;
        Some(Ok(match w {
            "step" => self.step as f64,
            "dt" => 1e-5,
            "time" => self.step as f64 * 1e-5,
            "atoms" => 3.0,
            "vol" => l * l * l,
            "lx" | "zhi" => l,
            _ => return None,
        }))
    }
    fn nlocal(&self) -> usize {
        3
    }
    fn atom_index(&self, id: i64) -> Result<Option<usize>> {
        if id > 3 {
            return Err(lmp_rs::err!("Variable atom ID is too large"));
        }
        Ok(Some(id as usize - 1))
    }
    fn atom_vector(&self, name: &str) -> Result<Vec<f64>> {
        Ok(match name {
            "x" => vec![0.002, 0.004, 0.008],
            "z" => vec![
                0.002,
                0.002,
                if self.step == 0 {
                    0.008
                } else {
                    0.006000000000000002727
                },
            ],
            "vx" => vec![1.0, 0.0, 0.0],
            "mass" => vec![0.0, 0.0, 1.3089969389957471491e-06],
            "type" => vec![1.0, 1.0, 2.0],
            "id" => vec![1.0, 2.0, 3.0],
            "radius" => vec![0.001, 0.001, 0.0005],
            _ => return Err(lmp_rs::err!("no {}", name)),
        })
    }
}

struct Driver {
    reader: ScriptReader,
    vars: Variables,
    env: MockEnv,
    out: Vec<String>,
    echo_screen: bool,
}

impl Driver {
    fn new() -> Driver {
        Driver {
            reader: ScriptReader::new(),
            vars: Variables::new(),
            env: MockEnv::default(),
            out: Vec::new(),
            echo_screen: false,
        }
    }

    /// Input::file(): read, echo, execute until the end or the first error.
    fn run(&mut self) -> Result<()> {
        while let Some(line) = self.reader.next_line()? {
            if self.echo_screen {
                self.out.push(line.text.clone());
            }
            self.one(&line.text)?;
        }
        Ok(())
    }

    fn one(&mut self, text: &str) -> Result<()> {
        let stripped = strip_comment(text);
        let mut progress = Vec::new();
        let echo = self.echo_screen;
        let mut cb = |s: &str| {
            if echo {
                progress.push(s.to_string())
            }
        };
        let substituted = substitute(stripped, &self.vars, &self.env, Some(&mut cb))?;
        self.out.extend(progress);
        let words = split_words(&substituted)?;
        if words.is_empty() {
            return Ok(());
        }
        self.execute(&words[0], &words[1..])
    }

    fn execute(&mut self, cmd: &str, args: &[String]) -> Result<()> {
        match cmd {
            "print" => {
                let text = substitute(&args[0], &self.vars, &self.env, None)?;
                let mut screen = true;
                let mut k = 1;
                while k < args.len() {
                    match args[k].as_str() {
                        "file" | "append" | "universe" => {}
                        "screen" => screen = args[k + 1] == "yes",
                        w => lmp_rs::bail!("Unknown print keyword: {}", w),
                    }
                    k += 2;
                }
                if screen {
                    self.out.extend(text.split('\n').map(String::from));
                }
            }
            "variable" => {
                let echo = self.echo_screen;
                let mut progress = Vec::new();
                let mut cb = |s: &str| {
                    if echo {
                        progress.push(s.to_string())
                    }
                };
                self.vars.command(args, &self.env, &mut cb)?;
                self.out.extend(progress);
            }
            "next" => {
                if self.vars.next(args)? {
                    self.reader.set_skip_next_jump();
                }
            }
            "jump" => {
                if self.reader.take_skip_next_jump() {
                    return Ok(());
                }
                if args[0] == "SELF" {
                    self.reader.rewind();
                } else {
                    self.reader.jump_file(&args[0])?;
                }
                if let Some(l) = args.get(1) {
                    self.reader.start_label_search(l);
                }
            }
            "label" | "log" | "units" | "region" => {}
            "include" => {
                let p = golden("parse").join(&args[0]);
                self.reader.push_file(p.to_str().unwrap())?;
            }
            "echo" => self.echo_screen = matches!(args[0].as_str(), "screen" | "both"),
            "if" => {
                let (vars, env) = (&self.vars, &self.env);
                let cmds = ifexpr::select_branch(args, |b| {
                    ifexpr::evaluate_boolean(&substitute(b, vars, env, None)?)
                })?;
                for c in cmds {
                    if self.echo_screen {
                        self.out.push(c.clone());
                    }
                    self.one(&c)?;
                }
            }
            other => lmp_rs::bail!("Unknown command: {}", other),
        }
        Ok(())
    }
}

/// Golden screen output without the banner, the OpenMP line and the wall-time line; an
/// ERROR line is cut before its source location.
fn golden_out(name: &str) -> Vec<String> {
    let text = std::fs::read_to_string(golden(name)).unwrap();
    text.lines()
        .skip(2)
        .filter(|l| !l.starts_with("Total wall time"))
        .map(|l| {
            if l.starts_with("ERROR") {
                l.split(" (src/").next().unwrap().to_string()
            } else {
                l.to_string()
            }
        })
        .collect()
}

fn run_script(script: &str, setup: impl FnOnce(&mut Driver)) -> Vec<String> {
    let mut d = Driver::new();
    setup(&mut d);
    d.reader.push_text("in", script);
    if let Err(e) = d.run() {
        d.out
            .push(e.msg_line().split(" (").next().unwrap().to_string());
    }
    d.out
}

#[test]
fn quoting() {
    let script = std::fs::read_to_string(golden("parse/in.quoting")).unwrap();
    assert_eq!(run_script(&script, |_| {}), golden_out("parse/out.quoting"));
}

#[test]
fn quoting2_up_to_the_box() {
    let script = std::fs::read_to_string(golden("parse/in.quoting2")).unwrap();
    let head: String = script
        .split_inclusive('\n')
        .take_while(|l| !l.starts_with("region"))
        .collect();
    let want: Vec<String> = golden_out("parse/out.quoting2")
        .into_iter()
        .take_while(|l| !l.starts_with("Created"))
        .collect();
    assert_eq!(run_script(&head, |_| {}), want);
}

#[test]
fn substitution() {
    let script = std::fs::read_to_string(golden("parse/in.substitution")).unwrap();
    assert_eq!(
        run_script(&script, |_| {}),
        golden_out("parse/out.substitution")
    );
}

#[test]
fn control_flow() {
    let script = std::fs::read_to_string(golden("parse/in.control")).unwrap();
    let got = run_script(&script, |d| {
        d.vars.define_index("T", &["500".to_string()]).unwrap()
    });
    assert_eq!(got, golden_out("parse/out.control"));
}

/// The print lines of in.formulas that need only constants, atom values, thermo keywords and
/// step functions (group functions and computes belong to the engine).
#[test]
fn formulas_constant_and_mock_parts() {
    let script = std::fs::read_to_string(golden("formulas/in.formulas")).unwrap();
    let out = std::fs::read_to_string(golden("formulas/out.formulas")).unwrap();
    for tag in [
        "P1 ", "P2 ", "P3 ", "P4 ", "P5 ", "P8 ", "P9 ", "P11 ", "P12 ", "P13 ", "P14 ", "P16 ",
    ] {
        let mut lines: Vec<&str> = script
            .lines()
            .filter(|l| {
                l.starts_with("variable        idx") || l.starts_with("variable        str")
            })
            .collect();
        let pl = script
            .lines()
            .find(|l| l.contains(&format!("\"{}", tag)))
            .unwrap();
        lines.push(pl);
        let s = lines.join("\n") + "\n";
        let step = if tag == "P13 " { 100 } else { 0 };
        let got = run_script(&s, |d| {
            d.env.box_exists = true;
            d.env.step = step;
        });
        let want = out.lines().find(|l| l.starts_with(tag)).unwrap();
        assert_eq!(got, [want], "{}", tag);
    }
}

#[test]
fn error_texts() {
    let cases = [
        (
            "variable x equal 1+\nprint \"$x\"\n",
            "ERROR: Variable x: Invalid syntax in variable formula",
        ),
        (
            "variable d equal 1/0\nprint \"$d\"\n",
            "ERROR on proc 0: Variable d: Divide by 0 in variable formula",
        ),
        (
            "print \"x=${undefinedvar}\"\n",
            "ERROR on proc 0: Substitution for illegal variable undefinedvar",
        ),
        (
            "print \"quote\"not_space\n",
            "ERROR: Input line quote not followed by white-space",
        ),
        (
            "print \"unbalanced\n",
            "ERROR: Unmatched double quote in command",
        ),
        (
            "label a\njump SELF nolabel\n",
            "ERROR: Label wasn't found in input script",
        ),
        (
            "print $$a\n",
            "ERROR on proc 0: Substitution for illegal variable $",
        ),
        (
            "print $(1:%g)\n",
            "ERROR: Incorrect conversion in format string",
        ),
        (
            "print $(dt)\n",
            "ERROR: Variable evaluation before simulation box is defined",
        ),
        (
            "variable m string \"x y\"\nprint ${m}\n",
            "ERROR: Unknown print keyword: y",
        ),
    ];
    for (script, want) in cases {
        let got = run_script(script, |_| {});
        assert_eq!(got.last().map(String::as_str), Some(want), "{}", script);
    }
}

#[test]
fn atom_style_with_mask_and_round_trip() {
    let mut v = Variables::new();
    let env = MockEnv {
        step: 0,
        box_exists: true,
    };
    for d in [
        "inv atom 1/(x-0.004)",
        "r atom 4.0/3.0*PI*radius^3",
        "c equal 2",
        "t atom v_c*type",
    ] {
        let a: Vec<String> = d.split_whitespace().map(String::from).collect();
        v.command(&a, &env, &mut |_| {}).unwrap();
    }
    // Atom 2 sits at x = 0.004: excluded by the mask, so no divide-by-zero error.
    let got = v
        .compute_atom("inv", &env, Some(&[true, false, true]))
        .unwrap();
    assert_eq!(got[1], 0.0);
    assert_eq!(
        v.compute_atom("inv", &env, None).unwrap_err().msg,
        "Variable inv: Divide by 0 in variable formula"
    );
    let r = v.compute_atom("r", &env, None).unwrap();
    assert_eq!(r[2], 4.0 / 3.0 * std::f64::consts::PI * 0.0005f64.powf(3.0));
    assert_eq!(v.compute_atom("t", &env, None).unwrap(), [2.0, 2.0, 4.0]);
    assert_eq!(
        v.evaluate("x", Some("e"), &env).unwrap_err().msg,
        "Variable e: Atom vector in equal-style variable formula"
    );
}
