//! The simulation box: bounds, boundary conditions, periodic wrapping and image flags.
//!
//! Room: owns box geometry only. Atoms are passed in; regions and lattices live beside it.
use crate::error::Result;
use crate::{bail, err};

/// One face's boundary letter: `p`, `f`, `s`, `m`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Face {
    P,
    F,
    S,
    M,
}

impl Face {
    pub fn letter(self) -> char {
        match self {
            Face::P => 'p',
            Face::F => 'f',
            Face::S => 's',
            Face::M => 'm',
        }
    }
}

#[derive(Debug, Clone)]
pub struct Domain {
    pub box_exist: bool,
    pub dimension: usize,
    pub boundary: [[Face; 2]; 3],
    pub periodic: [bool; 3],
    pub boxlo: [f64; 3],
    pub boxhi: [f64; 3],
    pub prd: [f64; 3],
    pub triclinic: bool,
    pub xy: f64,
    pub xz: f64,
    pub yz: f64,
    /// Initial extent of `m` faces (shrink-wrap never goes inside it).
    pub minlo: [f64; 3],
    pub minhi: [f64; 3],
    /// LAMMPS `small`: the shrink-wrap margin, 1e-4 of the box length when the box was last
    /// set up (`set_initial_box`), not of the current length.
    pub small: [f64; 3],
}

impl Default for Domain {
    fn default() -> Self {
        Domain {
            box_exist: false,
            dimension: 3,
            boundary: [[Face::P; 2]; 3],
            periodic: [true; 3],
            boxlo: [-0.5; 3],
            boxhi: [0.5; 3],
            prd: [1.0; 3],
            triclinic: false,
            xy: 0.0,
            xz: 0.0,
            yz: 0.0,
            minlo: [0.0; 3],
            minhi: [0.0; 3],
            small: [0.0; 3],
        }
    }
}

/// Parse one `boundary` argument (`p`, `f`, `fm`, ...).
pub fn parse_boundary_arg(s: &str) -> Result<[Face; 2]> {
    fn one(c: char) -> Option<Face> {
        Some(match c {
            'p' => Face::P,
            'f' => Face::F,
            's' => Face::S,
            'm' => Face::M,
            _ => return None,
        })
    }
    let cs: Vec<char> = s.chars().collect();
    let faces = match cs.len() {
        1 => one(cs[0]).map(|f| [f, f]),
        2 => match (one(cs[0]), one(cs[1])) {
            (Some(a), Some(b)) => Some([a, b]),
            _ => None,
        },
        _ => None,
    };
    let faces = faces.ok_or_else(|| err!("Illegal boundary command: {}", s))?;
    if (faces[0] == Face::P) != (faces[1] == Face::P) {
        bail!("Both sides of boundary must be periodic");
    }
    Ok(faces)
}

impl Domain {
    pub fn set_boundary(&mut self, b: [[Face; 2]; 3]) {
        self.boundary = b;
        for d in 0..3 {
            self.periodic[d] = b[d][0] == Face::P;
        }
    }

    pub fn set_global_box(&mut self) {
        for d in 0..3 {
            self.prd[d] = self.boxhi[d] - self.boxlo[d];
        }
    }

    pub fn nonperiodic_any(&self) -> bool {
        self.periodic.iter().any(|p| !p)
    }

    pub fn shrinkwrap_any(&self) -> bool {
        self.boundary
            .iter()
            .any(|f| matches!(f[0], Face::S | Face::M) || matches!(f[1], Face::S | Face::M))
    }

    /// Boundary codes as dumps print them: `pp pp ff`.
    pub fn boundary_string(&self) -> [String; 3] {
        let mut out: [String; 3] = Default::default();
        for d in 0..3 {
            out[d] = format!(
                "{}{}",
                self.boundary[d][0].letter(),
                self.boundary[d][1].letter()
            );
        }
        out
    }

    /// Wrap a point into the periodic box, updating the image flags
    /// (LAMMPS `Domain::remap` for orthogonal boxes: loops until inside).
    pub fn remap(&self, x: &mut [f64; 3], image: &mut [i32; 3]) {
        for d in 0..3 {
            if self.periodic[d] {
                let lo = self.boxlo[d];
                let hi = self.boxhi[d];
                let period = self.prd[d];
                while x[d] < lo {
                    x[d] += period;
                    image[d] -= 1;
                }
                while x[d] >= hi {
                    x[d] -= period;
                    image[d] += 1;
                }
                x[d] = x[d].max(lo);
            }
        }
    }

    /// Periodic wrap applied on reneighbor steps (LAMMPS `Domain::pbc`): at most one period
    /// per call in each direction.
    pub fn pbc(&self, x: &mut [[f64; 3]], image: &mut [[i32; 3]]) {
        for d in 0..3 {
            if !self.periodic[d] {
                continue;
            }
            let lo = self.boxlo[d];
            let hi = self.boxhi[d];
            let period = self.prd[d];
            for (xi, im) in x.iter_mut().zip(image.iter_mut()) {
                if xi[d] < lo {
                    xi[d] += period;
                    im[d] -= 1;
                }
                if xi[d] >= hi {
                    xi[d] -= period;
                    xi[d] = xi[d].max(lo);
                    im[d] += 1;
                }
            }
        }
    }

    /// Unwrapped coordinate: x + image*prd.
    pub fn unmap(&self, x: &[f64; 3], image: &[i32; 3]) -> [f64; 3] {
        [
            x[0] + image[0] as f64 * self.prd[0],
            x[1] + image[1] as f64 * self.prd[1],
            x[2] + image[2] as f64 * self.prd[2],
        ]
    }

    /// Minimum-image convention applied to a separation vector (orthogonal box).
    pub fn minimum_image(&self, dx: &mut [f64; 3]) {
        for d in 0..3 {
            if self.periodic[d] {
                let p = self.prd[d];
                if dx[d].abs() > 0.5 * p {
                    if dx[d] < 0.0 {
                        while dx[d] < 0.0 {
                            dx[d] += p;
                        }
                    } else {
                        while dx[d] > 0.0 {
                            dx[d] -= p;
                        }
                    }
                    if dx[d].abs() > 0.5 * p {
                        dx[d] = dx[d].abs() - p; // unreachable in practice; keeps |dx| <= p/2
                    }
                }
            }
        }
    }

    /// Is the point inside the box (lo inclusive, hi exclusive), per LAMMPS sub-domain tests.
    pub fn inside(&self, x: &[f64; 3]) -> bool {
        (0..3).all(|d| x[d] >= self.boxlo[d] && x[d] < self.boxhi[d])
    }

    /// LAMMPS `Domain::set_initial_box`: fixes the shrink-wrap margin `small` at 1e-4 of the
    /// box length; with `expand`, `s` faces move out by it and `m` faces remember their bound.
    pub fn set_initial_box(&mut self, expand: bool) {
        const SMALL: f64 = 1.0e-4;
        for k in 0..3 {
            self.small[k] = SMALL * (self.boxhi[k] - self.boxlo[k]);
        }
        if expand {
            for k in 0..3 {
                match self.boundary[k][0] {
                    Face::S => self.boxlo[k] -= self.small[k],
                    Face::M => self.minlo[k] = self.boxlo[k],
                    _ => {}
                }
                match self.boundary[k][1] {
                    Face::S => self.boxhi[k] += self.small[k],
                    Face::M => self.minhi[k] = self.boxhi[k],
                    _ => {}
                }
            }
        }
        self.set_global_box();
    }

    /// Shrink-wrap `s`/`m` faces to the atom extent (LAMMPS `Domain::reset_box`): `s` faces
    /// wrap the atoms with the `small` margin, `m` faces never move inside their bound.
    pub fn shrink_wrap(&mut self, x: &[[f64; 3]]) {
        if !self.shrinkwrap_any() || x.is_empty() {
            return;
        }
        for d in 0..3 {
            if self.periodic[d] {
                continue;
            }
            let mut mn = f64::INFINITY;
            let mut mx = f64::NEG_INFINITY;
            for p in x {
                mn = mn.min(p[d]);
                mx = mx.max(p[d]);
            }
            match self.boundary[d][0] {
                Face::S => self.boxlo[d] = mn - self.small[d],
                Face::M => self.boxlo[d] = (mn - self.small[d]).min(self.minlo[d]),
                _ => {}
            }
            match self.boundary[d][1] {
                Face::S => self.boxhi[d] = mx + self.small[d],
                Face::M => self.boxhi[d] = (mx + self.small[d]).max(self.minhi[d]),
                _ => {}
            }
        }
        self.set_global_box();
    }

    pub fn volume(&self) -> f64 {
        if self.dimension == 3 {
            self.prd[0] * self.prd[1] * self.prd[2]
        } else {
            self.prd[0] * self.prd[1]
        }
    }
}
