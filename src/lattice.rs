//! `lattice style scale`: spacings for `units lattice` and sites for `create_atoms box|region`.
use crate::error::Result;
use crate::{args, bail};

#[derive(Debug, Clone)]
pub struct Lattice {
    pub style: String,
    /// Spacings xlattice, ylattice, zlattice (what `units lattice` scales by; the
    /// `spacing` keyword sets them apart from the unit cell).
    pub spacing: [f64; 3],
    /// The lattice constant: the unit cell's edge, which places the sites.
    pub scale: f64,
    /// Basis atoms in fractional coordinates.
    pub basis: Vec<[f64; 3]>,
    pub origin: [f64; 3],
}

impl Default for Lattice {
    fn default() -> Self {
        Lattice {
            style: "none".into(),
            spacing: [1.0; 3],
            scale: 1.0,
            basis: vec![],
            origin: [0.0; 3],
        }
    }
}

impl Lattice {
    /// `lattice` command arguments (style scale [keywords]). With `lj` units the scale is the
    /// reduced density (style `none`: the spacing itself), otherwise the lattice constant.
    pub fn parse(words: &[String], units_lj: bool, dimension: usize) -> Result<Lattice> {
        if words.len() < 2 {
            bail!("Illegal lattice command: missing argument(s)");
        }
        let style = words[0].as_str();
        let scale = args::numeric(&words[1])?;
        if scale <= 0.0 {
            bail!("Illegal lattice command: scale must be > 0");
        }
        if style == "none" {
            return Ok(Lattice {
                style: "none".into(),
                spacing: [scale; 3],
                scale,
                basis: vec![],
                origin: [0.0; 3],
            });
        }
        let basis: Vec<[f64; 3]> = match style {
            "sc" => vec![[0.0, 0.0, 0.0]],
            "bcc" => vec![[0.0, 0.0, 0.0], [0.5, 0.5, 0.5]],
            "fcc" => vec![
                [0.0, 0.0, 0.0],
                [0.5, 0.5, 0.0],
                [0.5, 0.0, 0.5],
                [0.0, 0.5, 0.5],
            ],
            "sq" if dimension == 2 => vec![[0.0, 0.0, 0.0]],
            "sq2" if dimension == 2 => vec![[0.0, 0.0, 0.0], [0.5, 0.5, 0.0]],
            _ => bail!("lattice style '{}' is not yet implemented in lmp-rs", style),
        };
        // units lj: the scale is a reduced density; the lattice constant follows from the
        // basis atoms per unit cell (volume 1 for the cubic and square cells here), LAMMPS's
        // pow(nbasis/volume/scale, 1/dimension)
        let scale = if units_lj {
            let volume = 1.0;
            (basis.len() as f64 / volume / scale).powf(1.0 / dimension as f64)
        } else {
            scale
        };
        let mut lat = Lattice {
            style: style.into(),
            spacing: [scale; 3],
            scale,
            basis,
            origin: [0.0; 3],
        };
        let mut i = 2;
        while i < words.len() {
            match words[i].as_str() {
                "origin" => {
                    if i + 3 >= words.len() {
                        bail!("Illegal lattice origin command: missing argument(s)");
                    }
                    for d in 0..3 {
                        lat.origin[d] = args::numeric(&words[i + 1 + d])?;
                    }
                    i += 4;
                }
                "spacing" => {
                    if i + 3 >= words.len() {
                        bail!("Illegal lattice spacing command: missing argument(s)");
                    }
                    for d in 0..3 {
                        lat.spacing[d] = args::numeric(&words[i + 1 + d])? * scale;
                    }
                    i += 4;
                }
                w => bail!("lattice keyword '{}' is not yet implemented in lmp-rs", w),
            }
        }
        Ok(lat)
    }
}
