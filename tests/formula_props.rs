//! Issue 16: structure-aware property tests (proptest) over the formula evaluator.
//!
//! Random expression trees of numbers, the unary operators `-` `!`, all fifteen binary
//! operators and the one-argument math functions are rendered as formula text and evaluated
//! by lmp-rs (`Variables::evaluate`, no simulation). An independent model here evaluates the
//! same tree with LAMMPS's rules (Variable::evaluate of 22 Jul 2025: unary above `^`, every
//! binary operator left-associative, `x^0 = 1`, its errors for /0, %0, 0^-y, sqrt/ln/log/
//! asin/acos out of domain); the value must be the same bits (or both NaN) and an error the
//! same message. The text is rendered two ways: every operation parenthesized, and with only
//! the parentheses precedence and associativity need (with random blanks), so the parser's
//! precedence table is tested too. A third property feeds token soup (unbalanced, unknown
//! names, huge numbers): an `ERROR` or a value, never a panic. Fixed seeds (deterministic);
//! `PROPTEST_CASES` raises the case counts.
use lmp_rs::input::env::NoSim;
use lmp_rs::input::variable::Variables;
use proptest::prelude::*;
use proptest::test_runner::{Config, FileFailurePersistence, RngAlgorithm, TestRng, TestRunner};

#[derive(Clone, Debug)]
enum E {
    Num(&'static str),
    Neg(Box<E>),
    Not(Box<E>),
    Bin(&'static str, Box<E>, Box<E>),
    Fun(&'static str, Box<E>),
}

/// Literals as LAMMPS reads them (atof of the text), chosen to hit the special cases.
const NUMS: &[&str] = &[
    "0", "1", "2", "3", "7", "10", "0.5", "2.5", "0.1", "1e3", "2.5e-3", "1.0e10", "3.0E-2", "100",
    "0.0", "1e308",
];
const BINOPS: &[&str] = &[
    "^", "*", "/", "%", "+", "-", "<", "<=", ">", ">=", "==", "!=", "&&", "||", "|^",
];
const FUNS: &[&str] = &[
    "sqrt", "exp", "ln", "log", "abs", "sin", "cos", "tan", "asin", "acos", "atan", "ceil",
    "floor", "round",
];

fn prec(op: &str) -> u8 {
    match op {
        "||" | "|^" => 1,
        "&&" => 2,
        "==" | "!=" => 3,
        "<" | "<=" | ">" | ">=" => 4,
        "+" | "-" => 5,
        "*" | "/" | "%" => 6,
        "^" => 7,
        _ => unreachable!(),
    }
}

fn tree() -> impl Strategy<Value = E> {
    let leaf = prop::sample::select(NUMS).prop_map(E::Num);
    leaf.prop_recursive(6, 48, 2, |inner| {
        prop_oneof![
            1 => inner.clone().prop_map(|e| E::Neg(Box::new(e))),
            1 => inner.clone().prop_map(|e| E::Not(Box::new(e))),
            5 => (prop::sample::select(BINOPS), inner.clone(), inner.clone())
                .prop_map(|(o, a, b)| E::Bin(o, Box::new(a), Box::new(b))),
            2 => (prop::sample::select(FUNS), inner).prop_map(|(f, a)| E::Fun(f, Box::new(a))),
        ]
    })
}

/// LAMMPS's value of the tree, or its error message.
fn model(e: &E) -> Result<f64, &'static str> {
    let b = |c: bool| if c { 1.0 } else { 0.0 };
    Ok(match e {
        E::Num(t) => t.parse::<f64>().unwrap(),
        E::Neg(a) => -model(a)?,
        E::Not(a) => b(model(a)? == 0.0),
        E::Bin(op, l, r) => {
            // both sides are evaluated, left first (no short circuit)
            let x = model(l)?;
            let y = model(r)?;
            match *op {
                "+" => x + y,
                "-" => x - y,
                "*" => x * y,
                "/" => {
                    if y == 0.0 {
                        return Err("Divide by 0 in variable formula");
                    }
                    x / y
                }
                "%" => {
                    if y == 0.0 {
                        return Err("Modulo 0 in variable formula");
                    }
                    x % y // C's fmod (Rust's f64 `%` is fmod)
                }
                "^" => {
                    if y == 0.0 {
                        1.0
                    } else if x == 0.0 && y < 0.0 {
                        return Err("Invalid power expression in variable formula");
                    } else {
                        x.powf(y)
                    }
                }
                "<" => b(x < y),
                "<=" => b(x <= y),
                ">" => b(x > y),
                ">=" => b(x >= y),
                "==" => b(x == y),
                "!=" => b(x != y),
                "&&" => b(x != 0.0 && y != 0.0),
                "||" => b(x != 0.0 || y != 0.0),
                "|^" => b((x == 0.0 && y != 0.0) || (x != 0.0 && y == 0.0)),
                _ => unreachable!(),
            }
        }
        E::Fun(f, a) => {
            let x = model(a)?;
            match *f {
                "sqrt" => {
                    if x < 0.0 {
                        return Err("Sqrt of negative value in variable formula");
                    }
                    x.sqrt()
                }
                "exp" => x.exp(),
                "ln" | "log" => {
                    if x <= 0.0 {
                        return Err("Log of zero/negative value in variable formula");
                    }
                    if *f == "ln" {
                        x.ln()
                    } else {
                        x.log10()
                    }
                }
                "abs" => x.abs(),
                "sin" => x.sin(),
                "cos" => x.cos(),
                "tan" => x.tan(),
                "asin" | "acos" => {
                    if !(-1.0..=1.0).contains(&x) {
                        return Err(if *f == "asin" {
                            "Arcsin of invalid value in variable formula"
                        } else {
                            "Arccos of invalid value in variable formula"
                        });
                    }
                    if *f == "asin" {
                        x.asin()
                    } else {
                        x.acos()
                    }
                }
                "atan" => x.atan(),
                "ceil" => x.ceil(),
                "floor" => x.floor(),
                // LAMMPS: MYROUND(a) = (a + 0.5) floored
                "round" => (x + 0.5).floor(),
                _ => unreachable!(),
            }
        }
    })
}

/// Every operation in parentheses.
fn full(e: &E) -> String {
    match e {
        E::Num(t) => t.to_string(),
        E::Neg(a) => format!("-({})", full(a)),
        E::Not(a) => format!("!({})", full(a)),
        E::Bin(o, l, r) => format!("({}{}{})", full(l), o, full(r)),
        E::Fun(f, a) => format!("{}({})", f, full(a)),
    }
}

/// Only the parentheses LAMMPS's grammar needs; `gap` picks blanks around operators.
fn minimal(e: &E, gap: &mut impl FnMut() -> &'static str) -> String {
    match e {
        E::Num(t) => t.to_string(),
        // unary binds tighter than every binary operator: a binary operand needs parentheses;
        // a unary operand of a unary operator does not (`--2`, `-!0`)
        E::Neg(a) | E::Not(a) => {
            let s = match **a {
                E::Bin(..) => format!("({})", minimal(a, gap)),
                _ => minimal(a, gap),
            };
            let op = if matches!(e, E::Neg(_)) { "-" } else { "!" };
            format!("{}{}", op, s)
        }
        E::Bin(o, l, r) => {
            let p = prec(o);
            let ls = match &**l {
                E::Bin(lo, ..) if prec(lo) < p => format!("({})", minimal(l, gap)),
                _ => minimal(l, gap),
            };
            // left-associative: an equal-precedence right operand keeps its parentheses
            let rs = match &**r {
                E::Bin(ro, ..) if prec(ro) <= p => format!("({})", minimal(r, gap)),
                _ => minimal(r, gap),
            };
            // `a - -b` may come out as `a--b`: LAMMPS reads it as a - (-b) too
            format!("{}{}{}{}{}", ls, gap(), o, gap(), rs)
        }
        E::Fun(f, a) => format!("{}({}{}{})", f, gap(), minimal(a, gap), gap()),
    }
}

fn same(a: f64, b: f64) -> bool {
    a.to_bits() == b.to_bits() || (a.is_nan() && b.is_nan())
}

fn check(text: &str, want: &Result<f64, &'static str>) -> Result<(), TestCaseError> {
    let vars = Variables::new();
    let got = vars.evaluate(text, None, &NoSim);
    match (want, &got) {
        (Ok(w), Ok(g)) => prop_assert!(same(*w, *g), "{text}: lmp-rs {g:e}, LAMMPS's rules {w:e}"),
        (Err(w), Err(g)) => {
            prop_assert!(g.msg.contains(w), "{text}: lmp-rs '{}', want '{w}'", g.msg)
        }
        _ => prop_assert!(false, "{text}: lmp-rs {got:?}, LAMMPS's rules {want:?}"),
    }
    Ok(())
}

fn runner(seed: u8, cases: u32) -> TestRunner {
    let cases = std::env::var("PROPTEST_CASES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(cases);
    TestRunner::new_with_rng(
        Config {
            cases,
            failure_persistence: Some(Box::new(FileFailurePersistence::Off)),
            ..Config::default()
        },
        TestRng::from_seed(RngAlgorithm::ChaCha, &[seed; 32]),
    )
}

#[test]
fn formulas_follow_lammps_rules() {
    runner(16, 3000)
        .run(&(tree(), any::<u64>()), |(e, blanks)| {
            let want = model(&e);
            check(&full(&e), &want)?;
            let mut bits = blanks;
            let mut gap = move || {
                bits = bits.rotate_left(1);
                if bits & 1 == 1 {
                    " "
                } else {
                    ""
                }
            };
            check(&minimal(&e, &mut gap), &want)
        })
        .unwrap();
}

/// Token soup: whatever the text, an ERROR or a value, no panic.
#[test]
fn token_soup_never_panics() {
    const TOKENS: &[&str] = &[
        "(",
        ")",
        "(",
        ")",
        "+",
        "-",
        "*",
        "/",
        "^",
        "%",
        "!",
        "&&",
        "||",
        "|^",
        "<",
        "==",
        "1",
        "2.5",
        "1e999",
        "-1e-999",
        "0",
        "nan",
        "inf",
        "sqrt(",
        "atan2(",
        "ternary(",
        ",",
        "v_a",
        "v_a[1]",
        "c_x",
        "f_y[2]",
        "count(all)",
        "PI",
        "step",
        "$",
        "\"",
        "[",
        "]",
        " ",
        "\t",
        "e",
        ".",
        "..",
        "1.2.3",
        "is_file(",
        "extract_setting(",
        "ramp(",
        "vdisplace(",
    ];
    runner(18, 3000)
        .run(
            &prop::collection::vec(prop::sample::select(TOKENS), 0..40),
            |toks| {
                let text = toks.concat();
                let vars = Variables::new();
                let r = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
                    vars.evaluate(&text, Some("soup"), &NoSim)
                        .map_err(|e| e.to_string())
                }));
                prop_assert!(r.is_ok(), "panicked on {text:?}");
                if let Ok(Err(m)) = r {
                    prop_assert!(m.starts_with("ERROR"), "{text:?}: {m}");
                }
                Ok(())
            },
        )
        .unwrap();
}

/// The model itself, on cases checked against LAMMPS 22 Jul 2025 by hand (`print $(...)`).
#[test]
fn model_known_values() {
    let n = |t: &'static str| Box::new(E::Num(t));
    // -2^2 = 4 (unary first); 2^3^2 = 64 (left-associative); 7%2.5 = 2
    assert_eq!(
        model(&E::Bin("^", Box::new(E::Neg(n("2"))), n("2"))),
        Ok(4.0)
    );
    assert_eq!(
        model(&E::Bin("^", Box::new(E::Bin("^", n("2"), n("3"))), n("2"))),
        Ok(64.0)
    );
    assert_eq!(model(&E::Bin("%", n("7"), n("2.5"))), Ok(2.0));
    assert_eq!(model(&E::Bin("^", n("0"), n("0"))), Ok(1.0));
    let mut none = || "";
    let e = E::Bin("-", n("1"), Box::new(E::Bin("-", n("2"), n("3"))));
    assert_eq!(minimal(&e, &mut none), "1-(2-3)");
    for (t, v) in [
        ("-2^2", 4.0),
        ("2^3^2", 64.0),
        ("1-2-3", -4.0),
        ("2*3%4", 2.0),
    ] {
        assert_eq!(
            Variables::new().evaluate(t, None, &NoSim).unwrap(),
            v,
            "{t}"
        );
    }
}
