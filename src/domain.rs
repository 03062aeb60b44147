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
    /// LAMMPS `h` / `h_inv`: the box matrix (xprd yprd zprd yz xz xy) and its inverse, set by
    /// `set_global_box` (tilt entries only for triclinic boxes).
    pub h: [f64; 6],
    pub h_inv: [f64; 6],
    /// Bounding box of a triclinic box (`boxlo_bound`/`boxhi_bound`).
    pub boxlo_bound: [f64; 3],
    pub boxhi_bound: [f64; 3],
    /// LAMMPS `h_rate` (rates of xprd yprd zprd yz xz xy) and `h_ratelo` (rates of the lower
    /// bounds), set by fix deform for `remap v` and read by the ghost velocity shifts.
    pub h_rate: [f64; 6],
    pub h_ratelo: [f64; 3],
    /// LAMMPS `deform_vremap` / `deform_groupbit`: a fix deform with `remap v` exists (set at
    /// init): atoms of its group crossing a periodic face and their ghost images get their
    /// velocity shifted by the box rate.
    pub deform_vremap: bool,
    pub deform_groupbit: u32,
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
            h: [1.0, 1.0, 1.0, 0.0, 0.0, 0.0],
            h_inv: [1.0, 1.0, 1.0, 0.0, 0.0, 0.0],
            boxlo_bound: [-0.5; 3],
            boxhi_bound: [0.5; 3],
            h_rate: [0.0; 6],
            h_ratelo: [0.0; 3],
            deform_vremap: false,
            deform_groupbit: 0,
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

    /// LAMMPS `Domain::set_global_box`: lengths, `h`, `h_inv` and (triclinic) the bounding box.
    pub fn set_global_box(&mut self) {
        for d in 0..3 {
            self.prd[d] = self.boxhi[d] - self.boxlo[d];
            self.h[d] = self.prd[d];
            self.h_inv[d] = 1.0 / self.h[d];
        }
        if self.triclinic {
            let h = &mut self.h;
            h[3] = self.yz;
            h[4] = self.xz;
            h[5] = self.xy;
            self.h_inv[3] = -h[3] / (h[1] * h[2]);
            self.h_inv[4] = (h[3] * h[5] - h[1] * h[4]) / (h[0] * h[1] * h[2]);
            self.h_inv[5] = -h[5] / (h[0] * h[1]);
            let (lo, hi) = (self.boxlo, self.boxhi);
            let mut l0 = lo[0].min(lo[0] + self.xy);
            l0 = l0.min(l0 + self.xz);
            let mut h0 = hi[0].max(hi[0] + self.xy);
            h0 = h0.max(h0 + self.xz);
            self.boxlo_bound = [l0, lo[1].min(lo[1] + self.yz), lo[2]];
            self.boxhi_bound = [h0, hi[1].max(hi[1] + self.yz), hi[2]];
        } else {
            self.boxlo_bound = self.boxlo;
            self.boxhi_bound = self.boxhi;
        }
    }

    /// Box coordinates to lamda (fractional) coordinates, `lamda = H^-1 (x - boxlo)`.
    #[inline]
    pub fn x2lamda(&self, x: &[f64; 3]) -> [f64; 3] {
        let hi = &self.h_inv;
        let d0 = x[0] - self.boxlo[0];
        let d1 = x[1] - self.boxlo[1];
        let d2 = x[2] - self.boxlo[2];
        [
            hi[0] * d0 + hi[5] * d1 + hi[4] * d2,
            hi[1] * d1 + hi[3] * d2,
            hi[2] * d2,
        ]
    }

    /// Lamda coordinates to box coordinates, `x = H lamda + boxlo`.
    #[inline]
    pub fn lamda2x(&self, l: &[f64; 3]) -> [f64; 3] {
        let h = &self.h;
        [
            h[0] * l[0] + h[5] * l[1] + h[4] * l[2] + self.boxlo[0],
            h[1] * l[1] + h[3] * l[2] + self.boxlo[1],
            h[2] * l[2] + self.boxlo[2],
        ]
    }

    pub fn x2lamda_all(&self, x: &mut [[f64; 3]]) {
        for p in x.iter_mut() {
            *p = self.x2lamda(p);
        }
    }

    pub fn lamda2x_all(&self, x: &mut [[f64; 3]]) {
        for p in x.iter_mut() {
            *p = self.lamda2x(p);
        }
    }

    /// LAMMPS `Domain::bbox`: bounding box in box coordinates of the lamda box `lo..hi`
    /// (its 8 corners, x fastest).
    pub fn bbox(&self, lo: &[f64; 3], hi: &[f64; 3]) -> ([f64; 3], [f64; 3]) {
        const BIG: f64 = 1.0e20;
        let mut blo = [BIG; 3];
        let mut bhi = [-BIG; 3];
        for k in 0..2 {
            for j in 0..2 {
                for i in 0..2 {
                    let c = [
                        if i == 0 { lo[0] } else { hi[0] },
                        if j == 0 { lo[1] } else { hi[1] },
                        if k == 0 { lo[2] } else { hi[2] },
                    ];
                    let x = self.lamda2x(&c);
                    for d in 0..3 {
                        blo[d] = blo[d].min(x[d]);
                        bhi[d] = bhi[d].max(x[d]);
                    }
                }
            }
        }
        (blo, bhi)
    }

    /// Shift of a periodic image in box coordinates: `pbc` = image offsets in x, y, z
    /// (LAMMPS `pack_comm` with tilt terms for triclinic boxes).
    pub fn image_shift(&self, pbc: [i32; 3]) -> [f64; 3] {
        let [a, b, c] = [pbc[0] as f64, pbc[1] as f64, pbc[2] as f64];
        if self.triclinic {
            [
                a * self.prd[0] + b * self.xy + c * self.xz,
                b * self.prd[1] + c * self.yz,
                c * self.prd[2],
            ]
        } else {
            [a * self.prd[0], b * self.prd[1], c * self.prd[2]]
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

    /// Wrap a point into the periodic box, updating the image flags (LAMMPS
    /// `Domain::remap`: loops until inside; triclinic boxes wrap in lamda coordinates).
    pub fn remap(&self, x: &mut [f64; 3], image: &mut [i32; 3]) {
        if self.triclinic {
            let mut l = self.x2lamda(x);
            Self::wrap_loop(
                &mut l,
                image,
                &[0.0; 3],
                &[1.0; 3],
                &[1.0; 3],
                self.periodic,
            );
            *x = self.lamda2x(&l);
        } else {
            Self::wrap_loop(x, image, &self.boxlo, &self.boxhi, &self.prd, self.periodic);
        }
    }

    fn wrap_loop(
        x: &mut [f64; 3],
        image: &mut [i32; 3],
        lo: &[f64; 3],
        hi: &[f64; 3],
        prd: &[f64; 3],
        periodic: [bool; 3],
    ) {
        for d in 0..3 {
            if periodic[d] {
                let (lo, hi, period) = (lo[d], hi[d], prd[d]);
                // LAMMPS loops forever on an infinite coordinate, a coordinate so far out
                // that adding the period no longer changes it, or an inverted box: such a
                // point stays where it is (outside the box, so it is dropped or reported)
                if !(x[d].is_finite() && period > 0.0 && ((x[d] - lo) / period).abs() < 1.0e9) {
                    continue;
                }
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

    /// LAMMPS `Domain::pbc` on lamda coordinates (triclinic boxes: lo 0, hi 1, period 1).
    pub fn pbc_lamda(&self, x: &mut [[f64; 3]], image: &mut [[i32; 3]]) {
        self.pbc_with(x, image, &[0.0; 3], &[1.0; 3], &[1.0; 3]);
    }

    /// `Domain::pbc` as a run's reneighboring does it: with `deform_vremap` the velocities of
    /// the deform group's atoms that cross a periodic face change by the box rate (x face:
    /// `h_rate[0]`; y face: `h_rate[5]`, `h_rate[1]`; z face: `h_rate[4]`, `h_rate[3]`,
    /// `h_rate[2]`), added on the lower face and subtracted on the upper, in LAMMPS's order.
    /// `lamda`: the atoms are in lamda coordinates (triclinic box).
    pub fn pbc_vremap(
        &self,
        x: &mut [[f64; 3]],
        image: &mut [[i32; 3]],
        v: &mut [[f64; 3]],
        mask: &[u32],
        lamda: bool,
    ) {
        if !self.deform_vremap {
            if lamda {
                self.pbc_lamda(x, image);
            } else {
                self.pbc(x, image);
            }
            return;
        }
        let (lo, hi, prd) = if lamda {
            ([0.0; 3], [1.0; 3], [1.0; 3])
        } else {
            (self.boxlo, self.boxhi, self.prd)
        };
        let hr = &self.h_rate;
        let bit = self.deform_groupbit;
        for i in 0..x.len() {
            let shift = mask[i] & bit != 0;
            for d in 0..3 {
                if !self.periodic[d] {
                    continue;
                }
                let xi = &mut x[i];
                let vi = &mut v[i];
                if xi[d] < lo[d] {
                    xi[d] += prd[d];
                    if shift {
                        match d {
                            0 => vi[0] += hr[0],
                            1 => {
                                vi[0] += hr[5];
                                vi[1] += hr[1];
                            }
                            _ => {
                                vi[0] += hr[4];
                                vi[1] += hr[3];
                                vi[2] += hr[2];
                            }
                        }
                    }
                    image[i][d] -= 1;
                }
                if xi[d] >= hi[d] {
                    xi[d] -= prd[d];
                    xi[d] = xi[d].max(lo[d]);
                    if shift {
                        match d {
                            0 => vi[0] -= hr[0],
                            1 => {
                                vi[0] -= hr[5];
                                vi[1] -= hr[1];
                            }
                            _ => {
                                vi[0] -= hr[4];
                                vi[1] -= hr[3];
                                vi[2] -= hr[2];
                            }
                        }
                    }
                    image[i][d] += 1;
                }
            }
        }
    }

    /// LAMMPS `Domain::image_flip(m, n, p)`: image flags after a box flip that shifted B by
    /// `m` A (xy), C by `n` A (xz) and by `p` B (yz), so unwrapped positions are unchanged.
    pub fn image_flip(image: &mut [[i32; 3]], m: i32, n: i32, p: i32) {
        for im in image.iter_mut() {
            im[1] -= p * im[2];
            im[0] -= m * im[1] + n * im[2];
        }
    }

    /// LAMMPS `Domain::box_corners`: the 8 corners of the (tilted) box, x fastest.
    pub fn box_corners(&self) -> [[f64; 3]; 8] {
        let mut c = [[0.0; 3]; 8];
        for (k, cc) in c.iter_mut().enumerate() {
            let l = [(k & 1) as f64, ((k >> 1) & 1) as f64, ((k >> 2) & 1) as f64];
            *cc = self.lamda2x(&l);
        }
        c
    }

    /// Periodic wrap applied on reneighbor steps (LAMMPS `Domain::pbc`): at most one period
    /// per call in each direction.
    /// Triclinic boxes: converted to lamda coordinates, wrapped and converted back.
    pub fn pbc(&self, x: &mut [[f64; 3]], image: &mut [[i32; 3]]) {
        if self.triclinic {
            self.x2lamda_all(x);
            self.pbc_lamda(x, image);
            self.lamda2x_all(x);
            return;
        }
        let (lo, hi, prd) = (self.boxlo, self.boxhi, self.prd);
        self.pbc_with(x, image, &lo, &hi, &prd);
    }

    fn pbc_with(
        &self,
        x: &mut [[f64; 3]],
        image: &mut [[i32; 3]],
        lo: &[f64; 3],
        hi: &[f64; 3],
        prd: &[f64; 3],
    ) {
        // LAMMPS wraps atom by atom, x then y then z; the dimensions are independent
        for d in 0..3 {
            if !self.periodic[d] {
                continue;
            }
            let lo = lo[d];
            let hi = hi[d];
            let period = prd[d];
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
        if self.triclinic {
            let h = &self.h;
            let [xb, yb, zb] = [image[0] as f64, image[1] as f64, image[2] as f64];
            return [
                x[0] + h[0] * xb + h[5] * yb + h[4] * zb,
                x[1] + h[1] * yb + h[3] * zb,
                x[2] + h[2] * zb,
            ];
        }
        [
            x[0] + image[0] as f64 * self.prd[0],
            x[1] + image[1] as f64 * self.prd[1],
            x[2] + image[2] as f64 * self.prd[2],
        ]
    }

    /// Minimum-image convention applied to a separation vector (orthogonal box).
    pub fn minimum_image(&self, dx: &mut [f64; 3]) {
        if self.triclinic {
            let half = [0.5 * self.prd[0], 0.5 * self.prd[1], 0.5 * self.prd[2]];
            if self.periodic[2] {
                while dx[2].abs() > half[2] {
                    if dx[2] < 0.0 {
                        dx[2] += self.prd[2];
                        dx[1] += self.yz;
                        dx[0] += self.xz;
                    } else {
                        dx[2] -= self.prd[2];
                        dx[1] -= self.yz;
                        dx[0] -= self.xz;
                    }
                }
            }
            if self.periodic[1] {
                while dx[1].abs() > half[1] {
                    if dx[1] < 0.0 {
                        dx[1] += self.prd[1];
                        dx[0] += self.xy;
                    } else {
                        dx[1] -= self.prd[1];
                        dx[0] -= self.xy;
                    }
                }
            }
            if self.periodic[0] {
                while dx[0].abs() > half[0] {
                    if dx[0] < 0.0 {
                        dx[0] += self.prd[0];
                    } else {
                        dx[0] -= self.prd[0];
                    }
                }
            }
            return;
        }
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
        if self.triclinic {
            let l = self.x2lamda(x);
            return (0..3).all(|d| l[d] >= 0.0 && l[d] < 1.0);
        }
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
        if self.triclinic {
            let mut l: Vec<[f64; 3]> = x.iter().map(|p| self.x2lamda(p)).collect();
            let mut im = vec![[0i32; 3]; l.len()];
            self.reset_box_lamda(&mut l, &mut im);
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

    /// LAMMPS `Domain::reset_box` for a triclinic box with the atoms in lamda coordinates:
    /// the lamda extent of the atoms sets the shrink-wrapped faces (converted to box
    /// coordinates along each axis), then the atoms are converted back to box coordinates
    /// with the old box, to lamda with the new one, and wrapped again.
    pub fn reset_box_lamda(&mut self, x: &mut [[f64; 3]], image: &mut [[i32; 3]]) {
        if x.is_empty() {
            return;
        }
        if !self.shrinkwrap_any() {
            self.set_global_box();
            return;
        }
        const BIG: f64 = 1.0e20;
        let mut mn = [BIG; 3];
        let mut mx = [-BIG; 3];
        for p in x.iter() {
            for d in 0..3 {
                mn[d] = mn[d].min(p[d]);
                mx[d] = mx[d].max(p[d]);
            }
        }
        self.lamda2x_all(x);
        for d in 0..3 {
            if self.periodic[d] {
                continue;
            }
            let mut lo = [0.0; 3];
            let mut hi = [0.0; 3];
            lo[d] = mn[d];
            hi[d] = mx[d];
            let lo = self.lamda2x(&lo)[d];
            let hi = self.lamda2x(&hi)[d];
            match self.boundary[d][0] {
                Face::S => self.boxlo[d] = lo - self.small[d],
                Face::M => self.boxlo[d] = (lo - self.small[d]).min(self.minlo[d]),
                _ => {}
            }
            match self.boundary[d][1] {
                Face::S => self.boxhi[d] = hi + self.small[d],
                Face::M => self.boxhi[d] = (hi + self.small[d]).max(self.minhi[d]),
                _ => {}
            }
        }
        self.set_global_box();
        self.x2lamda_all(x);
        self.pbc_lamda(x, image);
    }

    /// What LAMMPS commands do before touching atoms (`x2lamda`, `pbc`, `reset_box`,
    /// `lamda2x` for triclinic boxes): wrap into the periodic box, shrink-wrap.
    pub fn pbc_reset_box(&mut self, x: &mut [[f64; 3]], image: &mut [[i32; 3]]) {
        if self.triclinic {
            self.x2lamda_all(x);
            self.pbc_lamda(x, image);
            self.reset_box_lamda(x, image);
            self.lamda2x_all(x);
        } else {
            self.pbc(x, image);
            self.shrink_wrap(x);
        }
    }

    /// Lamda coordinates of the tilted box's sub-domain (one rank: the unit cube).
    pub const SUBLO_LAMDA: [f64; 3] = [0.0; 3];
    pub const SUBHI_LAMDA: [f64; 3] = [1.0; 3];

    /// LAMMPS `Comm::setup` ghost cutoff per dimension: `cut` itself for orthogonal boxes,
    /// `cut` times the lengths of the rows of `h_inv` (in lamda units) for triclinic ones.
    pub fn cutghost_dims(&self, cut: f64) -> [f64; 3] {
        if !self.triclinic {
            return [cut; 3];
        }
        let [lx, ly, lz] = self.lamda_lengths();
        [cut * lx, cut * ly, cut * lz]
    }

    /// The `length0..2` factors of `cutghost_dims`.
    pub fn lamda_lengths(&self) -> [f64; 3] {
        let hi = &self.h_inv;
        [
            (hi[0] * hi[0] + hi[5] * hi[5] + hi[4] * hi[4]).sqrt(),
            (hi[1] * hi[1] + hi[3] * hi[3]).sqrt(),
            hi[2],
        ]
    }

    pub fn volume(&self) -> f64 {
        if self.dimension == 3 {
            self.prd[0] * self.prd[1] * self.prd[2]
        } else {
            self.prd[0] * self.prd[1]
        }
    }
}

/// LAMMPS `Domain::print_box`'s text.
impl Domain {
    pub fn box_text(&self) -> String {
        let d = self;
        format!(
            "({} {} {}) to ({} {} {})",
            crate::fmt::fmt_g(d.boxlo[0], 8),
            crate::fmt::fmt_g(d.boxlo[1], 8),
            crate::fmt::fmt_g(d.boxlo[2], 8),
            crate::fmt::fmt_g(d.boxhi[0], 8),
            crate::fmt::fmt_g(d.boxhi[1], 8),
            crate::fmt::fmt_g(d.boxhi[2], 8)
        )
    }

    /// LAMMPS `Domain::print_box` text after its prefix: `orthogonal box = (..) to (..)` or
    /// `triclinic box = (..) to (..) with tilt (xy xz yz)`.
    pub fn box_line(&self) -> String {
        let d = self;
        if d.triclinic {
            format!(
                "triclinic box = {} with tilt ({} {} {})",
                self.box_text(),
                crate::fmt::fmt_g(d.xy, 8),
                crate::fmt::fmt_g(d.xz, 8),
                crate::fmt::fmt_g(d.yz, 8)
            )
        } else {
            format!("orthogonal box = {}", self.box_text())
        }
    }
}
