//! Accelerator packages: the `-suffix`/`-sf`, `-package`/`-pk` and `-kokkos`/`-k` switches and
//! the `suffix` and `package` commands. lmp-rs is a LAMMPS built without the GPU, INTEL,
//! KOKKOS and OPENMP packages (its own threads are rayon's, chosen with `RAYON_NUM_THREADS`),
//! so it gives LAMMPS's errors for them: `-sf gpu|intel|kk|omp` and `package
//! gpu|intel|kokkos|omp` stop with the message LAMMPS has for a missing package. A suffix
//! without a package check (`opt`, or any other word) is accepted, and the base styles run, as
//! LAMMPS does for styles that have no suffixed variant.
use crate::bail;
use crate::error::Result;
use crate::lammps::Lammps;

/// The `suffix` state (LAMMPS `lmp->suffix`, `suffix2`, `suffix_enable`); it survives `clear`.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Accel {
    pub suffix: Option<String>,
    pub suffix2: Option<String>,
    pub enabled: bool,
}

/// `suffix off|on|STYLE|hybrid S1 S2` (LAMMPS `Input::suffix`).
pub fn suffix(lmp: &mut Lammps, args: &[String]) -> Result<()> {
    let Some(first) = args.first() else {
        bail!("Illegal suffix command");
    };
    match first.as_str() {
        "off" => lmp.accel.enabled = false,
        "on" => {
            if lmp.accel.suffix.is_none() {
                bail!("May only enable suffixes after defining one");
            }
            lmp.accel.enabled = true;
        }
        "hybrid" => {
            if args.len() != 3 {
                bail!("Illegal suffix command");
            }
            lmp.accel = Accel {
                suffix: Some(args[1].clone()),
                suffix2: Some(args[2].clone()),
                enabled: true,
            };
        }
        s => {
            if args.len() != 1 {
                bail!("Illegal suffix command");
            }
            lmp.accel = Accel {
                suffix: Some(s.to_string()),
                suffix2: None,
                enabled: true,
            };
        }
    }
    Ok(())
}

/// `package STYLE args...` (LAMMPS `Input::package`): every accelerator package is missing.
pub fn package(lmp: &mut Lammps, args: &[String]) -> Result<()> {
    if lmp.domain.box_exist {
        bail!("Package command after simulation box is defined");
    }
    let Some(style) = args.first() else {
        bail!("Illegal package command: missing argument(s)");
    };
    match style.as_str() {
        "gpu" => bail!("Package gpu command without GPU package installed"),
        "kokkos" => bail!("Package kokkos command without KOKKOS package enabled"),
        "omp" => bail!("Package omp command without OPENMP package installed"),
        "intel" => bail!("Package intel command without INTEL package installed"),
        s => bail!("Unknown package keyword: {}", s),
    }
}

/// The checks LAMMPS makes once the input exists, before the script (`LAMMPS::post_create`):
/// a `-suffix` needing a missing package is an error; each `-package` runs as a `package`
/// command (so its errors name it as the last input line).
pub fn post_create(lmp: &mut Lammps, suffix: &[String], packages: &[Vec<String>]) -> Result<()> {
    if let Some(s) = suffix.first() {
        let (s1, s2) = match s.as_str() {
            "hybrid" => (suffix.get(1).cloned(), suffix.get(2).cloned()),
            _ => (Some(s.clone()), None),
        };
        lmp.accel = Accel {
            suffix: s1.clone(),
            suffix2: s2.clone(),
            enabled: true,
        };
        match s1.as_deref() {
            Some("gpu") => bail!("Using suffix gpu without GPU package installed"),
            Some("intel") => bail!("Using suffix intel without INTEL package installed"),
            Some("kk") => bail!("Using suffix kk without KOKKOS package enabled"),
            Some("omp") => bail!("Using suffix omp without OPENMP package installed"),
            _ => {}
        }
        // the second suffix of `hybrid` issues its package's default command
        let default = match s2.as_deref() {
            Some("gpu") => Some("package gpu 0"),
            Some("intel") => Some("package intel 1"),
            Some("omp") => Some("package omp 0"),
            _ => None,
        };
        if let Some(cmd) = default {
            lmp.last_line = cmd.to_string();
            let words: Vec<String> = cmd.split(' ').skip(1).map(String::from).collect();
            package(lmp, &words)?;
        }
    }
    for p in packages {
        lmp.last_line = format!("package {}", p.join(" "));
        package(lmp, p)?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn w(s: &str) -> Vec<String> {
        s.split_whitespace().map(String::from).collect()
    }

    #[test]
    fn suffix_command() {
        let mut lmp = Lammps::new();
        assert_eq!(
            suffix(&mut lmp, &w("on")).unwrap_err().msg,
            "May only enable suffixes after defining one"
        );
        assert_eq!(
            suffix(&mut lmp, &w("hybrid gpu")).unwrap_err().msg,
            "Illegal suffix command"
        );
        assert_eq!(
            suffix(&mut lmp, &[]).unwrap_err().msg,
            "Illegal suffix command"
        );
        suffix(&mut lmp, &w("gpu")).unwrap();
        suffix(&mut lmp, &w("off")).unwrap();
        assert!(!lmp.accel.enabled);
        suffix(&mut lmp, &w("on")).unwrap();
        assert_eq!(lmp.accel.suffix.as_deref(), Some("gpu"));
    }

    #[test]
    fn packages_are_missing() {
        let mut lmp = Lammps::new();
        for (p, want) in [
            ("gpu 1", "Package gpu command without GPU package installed"),
            (
                "omp 2",
                "Package omp command without OPENMP package installed",
            ),
            (
                "kokkos",
                "Package kokkos command without KOKKOS package enabled",
            ),
            (
                "intel 0",
                "Package intel command without INTEL package installed",
            ),
            ("foo", "Unknown package keyword: foo"),
            ("", "Illegal package command: missing argument(s)"),
        ] {
            assert_eq!(package(&mut lmp, &w(p)).unwrap_err().msg, want);
        }
        assert!(post_create(&mut lmp, &w("opt"), &[]).is_ok());
        assert_eq!(
            post_create(&mut lmp, &w("kk"), &[]).unwrap_err().msg,
            "Using suffix kk without KOKKOS package enabled"
        );
        assert_eq!(
            post_create(&mut lmp, &w("hybrid opt omp"), &[])
                .unwrap_err()
                .msg,
            "Package omp command without OPENMP package installed"
        );
    }
}
