//! `units` styles: physical constants and defaults (LAMMPS `Update::set_units`).
use crate::bail;
use crate::error::Result;

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Units {
    pub style: &'static str,
    pub boltz: f64,
    pub mvv2e: f64,
    pub ftm2v: f64,
    pub nktv2p: f64,
    pub dt: f64,
    pub skin: f64,
}

impl Units {
    pub fn new(style: &str) -> Result<Units> {
        Ok(match style {
            "si" => Units {
                style: "si",
                boltz: 1.3806504e-23,
                mvv2e: 1.0,
                ftm2v: 1.0,
                nktv2p: 1.0,
                dt: 1.0e-8,
                skin: 0.001,
            },
            "cgs" => Units {
                style: "cgs",
                boltz: 1.3806504e-16,
                mvv2e: 1.0,
                ftm2v: 1.0,
                nktv2p: 1.0,
                dt: 1.0e-8,
                skin: 0.1,
            },
            "lj" => Units {
                style: "lj",
                boltz: 1.0,
                mvv2e: 1.0,
                ftm2v: 1.0,
                nktv2p: 1.0,
                dt: 0.005,
                skin: 0.3,
            },
            "real" | "metal" | "electron" | "micro" | "nano" => {
                bail!("units style {} is not yet implemented in lmp-rs", style)
            }
            _ => bail!("Unknown units style {}", style),
        })
    }
}

impl Default for Units {
    fn default() -> Self {
        Units::new("lj").expect("lj units exist")
    }
}
