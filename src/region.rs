//! Geometric regions (`region ID style args [side in|out] [units box|lattice] [move ...]
//! [rotate ...] [open N]`), LAMMPS's `Region` and its styles.
//!
//! Room: shape definition, point membership (`match`), the surface contact points that
//! `fix wall/gran/region` uses (`surface`), and the motion state of a moving or rotating
//! region. The styles are rows of [`REGION_STYLES`] (name, summary, constructor), one file
//! per style under `region/`. Units are resolved at definition time with the lattice
//! spacings, as LAMMPS does. Displacement and angle variables are evaluated above this layer
//! (`env::region_prematch`), which stores them with [`Region::set_transform`].
use crate::error::Result;
use crate::{bail, err};

mod block;
mod cone;
mod cylinder;
mod plane;
mod prism;
mod sphere;
mod union;

pub use prism::prism_abc;

#[derive(Debug, Clone)]
pub enum Shape {
    Block {
        lo: [f64; 3],
        hi: [f64; 3],
    },
    Sphere {
        c: [f64; 3],
        r: f64,
    },
    /// axis 0/1/2; c1, c2 the other two coordinates (in axis order y,z / x,z / x,y).
    Cylinder {
        axis: usize,
        c1: f64,
        c2: f64,
        r: f64,
        lo: f64,
        hi: f64,
    },
    Prism {
        lo: [f64; 3],
        hi: [f64; 3],
        xy: f64,
        xz: f64,
        yz: f64,
    },
    /// point and unit normal; inside = the normal side.
    Plane {
        p: [f64; 3],
        normal: [f64; 3],
    },
    /// axis 0/1/2; c1, c2 as for the cylinder; radius rlo at lo, rhi at hi.
    Cone {
        axis: usize,
        c1: f64,
        c2: f64,
        rlo: f64,
        rhi: f64,
        lo: f64,
        hi: f64,
    },
    /// the sub-regions as they were when the union was defined (LAMMPS keeps pointers)
    Union(Vec<Region>),
    Intersect(Vec<Region>),
}

/// `rotate v_theta Px Py Pz Rx Ry Rz`.
#[derive(Debug, Clone)]
pub struct Rotation {
    pub var: String,
    pub point: [f64; 3],
    pub axis: [f64; 3],
    pub runit: [f64; 3],
}

/// One point of contact with a region surface (LAMMPS `Region::Contact`), with the wall
/// velocity at it (LAMMPS `velocity_contact`, zero for a static region).
#[derive(Clone, Copy, Default, Debug)]
pub struct Contact {
    pub r: f64,
    pub del: [f64; 3],
    pub radius: f64,
    pub iwall: i32,
    pub vwall: [f64; 3],
}

#[derive(Debug, Clone)]
pub struct Region {
    pub id: String,
    pub style: String,
    pub shape: Shape,
    pub inside: bool,
    pub open_faces: [bool; 6],
    pub openflag: bool,
    /// `move` variables (without `v_`), NULL = None
    pub move_vars: Option<[Option<String>; 3]>,
    pub rotate: Option<Rotation>,
    /// union/intersect: a sub-region moves/rotates
    pub moveflag: bool,
    pub rotateflag: bool,
    pub dynamic: bool,
    /// current displacement and angle (LAMMPS `dx dy dz theta`)
    pub disp: [f64; 3],
    pub theta: f64,
    prev: [f64; 4],
    v: [f64; 3],
    omega: [f64; 3],
    rpoint: [f64; 3],
    vel_timestep: i64,
    /// LAMMPS `cmax`: contacts a particle may be near; `tmax`: touching at once
    pub cmax: usize,
    pub tmax: usize,
    /// distinct for every region definition (a redefined region is a new one)
    pub serial: u64,
}

/// Context for resolving region arguments.
pub struct RegionCtx<'a> {
    pub box_exist: bool,
    pub boxlo: [f64; 3],
    pub boxhi: [f64; 3],
    pub lattice: [f64; 3],
    /// the regions defined so far (union/intersect sub-regions)
    pub regions: &'a [Region],
}

/// What a style's constructor gets: the style arguments (after the style name), the
/// scale of each dimension, the context.
pub struct StyleArgs<'a> {
    pub a: &'a [String],
    pub sc: [f64; 3],
    pub ctx: &'a RegionCtx<'a>,
    pub inside: bool,
    pub open_faces: [bool; 6],
}

/// A style's constructor: the shape, cmax, tmax.
type Ctor = fn(&StyleArgs) -> Result<(Shape, usize, usize)>;

/// One region style: name, summary, number of style arguments before the keywords (None:
/// the style counts them itself, union/intersect), constructor.
pub struct RegionStyle {
    pub name: &'static str,
    pub summary: &'static str,
    pub nargs: Option<usize>,
    pub new: Ctor,
}

/// Every region style lmp-rs has.
pub const REGION_STYLES: &[RegionStyle] = &[
    RegionStyle {
        name: "block",
        summary: "axis-aligned box xlo xhi ylo yhi zlo zhi",
        nargs: Some(6),
        new: block::new,
    },
    RegionStyle {
        name: "cone",
        summary: "truncated cone along x/y/z: c1 c2 radlo radhi lo hi",
        nargs: Some(7),
        new: cone::new,
    },
    RegionStyle {
        name: "cylinder",
        summary: "cylinder along x/y/z: c1 c2 radius lo hi",
        nargs: Some(6),
        new: cylinder::new,
    },
    RegionStyle {
        name: "intersect",
        summary: "points in all of N regions",
        nargs: None,
        new: union::new_intersect,
    },
    RegionStyle {
        name: "plane",
        summary: "half-space on the normal side of a plane: px py pz nx ny nz",
        nargs: Some(6),
        new: plane::new,
    },
    RegionStyle {
        name: "prism",
        summary: "parallelepiped xlo xhi ylo yhi zlo zhi xy xz yz",
        nargs: Some(9),
        new: prism::new,
    },
    RegionStyle {
        name: "sphere",
        summary: "sphere xc yc zc radius",
        nargs: Some(4),
        new: sphere::new,
    },
    RegionStyle {
        name: "union",
        summary: "points in any of N regions",
        nargs: None,
        new: union::new_union,
    },
];

/// The region style names (for `-help` and "Did you mean").
pub const STYLES: &[&str] = &[
    "block",
    "cone",
    "cylinder",
    "intersect",
    "plane",
    "prism",
    "sphere",
    "union",
];

/// Serial numbers of region definitions.
static SERIAL: std::sync::atomic::AtomicU64 = std::sync::atomic::AtomicU64::new(1);

pub(crate) fn bound(
    word: &str,
    dim: usize,
    is_lo: bool,
    ctx: &RegionCtx,
    scale: f64,
) -> Result<f64> {
    match word {
        "INF" | "+INF" if !is_lo => Ok(f64::MAX),
        "INF" | "-INF" if is_lo => Ok(-f64::MAX),
        "INF" | "-INF" | "+INF" => Ok(if is_lo { -f64::MAX } else { f64::MAX }),
        "EDGE" => {
            if !ctx.box_exist {
                bail!("Cannot use region INF or EDGE when box does not exist");
            }
            Ok(if is_lo {
                ctx.boxlo[dim]
            } else {
                ctx.boxhi[dim]
            })
        }
        _ => Ok(crate::args::numeric(word)? * scale),
    }
}

/// A style argument that LAMMPS would take as a variable (`v_name`): not in lmp-rs.
pub(crate) fn number(word: &str, style: &str) -> Result<f64> {
    if word.starts_with("v_") {
        bail!(
            "region {} with a variable argument ({}) is not yet implemented in lmp-rs",
            style,
            word
        );
    }
    crate::args::numeric(word)
}

pub(crate) fn axis_index(w: &str, style: &str) -> Result<usize> {
    match w {
        "x" => Ok(0),
        "y" => Ok(1),
        "z" => Ok(2),
        _ => bail!("Illegal region {} axis: {}", style, w),
    }
}

/// LAMMPS `Domain::init` of the regions: every region's `init`; a union/intersect looks
/// its sub-regions up again by ID (a sub-region redefined since is used from now on).
pub fn init_all(regions: &mut [Region]) -> Result<()> {
    for i in 0..regions.len() {
        regions[i].init();
        let ids: Vec<String> = match &regions[i].shape {
            Shape::Union(s) | Shape::Intersect(s) => s.iter().map(|r| r.id.clone()).collect(),
            _ => continue,
        };
        let style = regions[i].style.clone();
        let mut subs = Vec::with_capacity(ids.len());
        for id in ids {
            let r = regions
                .iter()
                .find(|r| r.id == id)
                .ok_or_else(|| err!("Region {} region {} does not exist", style, id))?;
            let mut r = r.clone();
            r.init();
            subs.push(r);
        }
        if let Shape::Union(s) | Shape::Intersect(s) = &mut regions[i].shape {
            *s = subs;
        }
    }
    Ok(())
}

/// Build a region from `region ID style args...` (args after ID).
pub fn parse_region(id: &str, args: &[String], ctx: &RegionCtx) -> Result<Region> {
    if args.is_empty() {
        bail!("Illegal region command: missing argument(s)");
    }
    let style = args[0].as_str();
    let Some(row) = REGION_STYLES.iter().find(|s| s.name == style) else {
        return Err(err!("Unrecognized region style '{}'", style).suggest(style, STYLES.to_vec()));
    };
    // LAMMPS: the style's own argument count first (union/intersect: N then N IDs)
    let nstyle = match row.nargs {
        Some(n) => n,
        None => {
            if args.len() < 4 {
                bail!("Illegal region {} command: missing argument(s)", style);
            }
            let n = crate::args::inumeric(&args[1])?;
            if n < 2 {
                bail!("Illegal region {} n: {}", style, n);
            }
            1 + n as usize
        }
    };
    if args.len() < 1 + nstyle {
        bail!("Illegal region command: missing argument(s)");
    }
    let mut r = Region {
        id: id.to_string(),
        style: style.to_string(),
        shape: Shape::Sphere {
            c: [0.0; 3],
            r: 0.0,
        },
        inside: true,
        open_faces: [false; 6],
        openflag: false,
        move_vars: None,
        rotate: None,
        moveflag: false,
        rotateflag: false,
        dynamic: false,
        disp: [0.0; 3],
        theta: 0.0,
        prev: [0.0; 4],
        v: [0.0; 3],
        omega: [0.0; 3],
        rpoint: [0.0; 3],
        vel_timestep: -1,
        cmax: 0,
        tmax: 0,
        serial: SERIAL.fetch_add(1, std::sync::atomic::Ordering::Relaxed),
    };
    let lattice_units = r.options(&args[1 + nstyle..])?;
    if (r.move_vars.is_some() || r.rotate.is_some()) && row.nargs.is_none() {
        bail!("Region union or intersect cannot be dynamic");
    }
    let sc = if lattice_units { ctx.lattice } else { [1.0; 3] };
    if let Some(rot) = r.rotate.as_mut() {
        for (p, s) in rot.point.iter_mut().zip(sc) {
            *p *= s;
        }
        let a = rot.axis;
        let len = (a[0] * a[0] + a[1] * a[1] + a[2] * a[2]).sqrt();
        if len == 0.0 {
            bail!("Region cannot have 0 length rotation vector");
        }
        rot.runit = [a[0] / len, a[1] / len, a[2] / len];
    }
    r.moveflag = r.move_vars.is_some();
    r.rotateflag = r.rotate.is_some();
    r.dynamic = r.moveflag || r.rotateflag;
    let sa = StyleArgs {
        a: &args[1..],
        sc,
        ctx,
        inside: r.inside,
        open_faces: r.open_faces,
    };
    let (shape, cmax, tmax) = (row.new)(&sa)?;
    if let Shape::Union(subs) | Shape::Intersect(subs) = &shape {
        for s in subs {
            r.moveflag |= s.moveflag;
            r.rotateflag |= s.rotateflag;
            r.dynamic |= s.dynamic;
        }
    }
    r.shape = shape;
    r.cmax = cmax;
    r.tmax = tmax;
    Ok(r)
}

impl Region {
    /// LAMMPS `Region::options`: the keywords after the style arguments; returns whether
    /// the units are lattice units.
    fn options(&mut self, w: &[String]) -> Result<bool> {
        let mut lattice_units = true;
        let mut i = 0;
        let need = |i: usize, n: usize, what: &str| -> Result<()> {
            if i + n > w.len() {
                bail!("Illegal region {} command: missing argument(s)", what);
            }
            Ok(())
        };
        while i < w.len() {
            match w[i].as_str() {
                "units" => {
                    need(i, 2, "units")?;
                    lattice_units = match w[i + 1].as_str() {
                        "box" => false,
                        "lattice" => true,
                        v => bail!("Unknown region units: {}", v),
                    };
                    i += 2;
                }
                "side" => {
                    need(i, 2, "side")?;
                    self.inside = match w[i + 1].as_str() {
                        "in" => true,
                        "out" => false,
                        v => bail!("Unknown region side setting: {}", v),
                    };
                    i += 2;
                }
                "move" => {
                    need(i, 4, "move")?;
                    let mut vars: [Option<String>; 3] = Default::default();
                    for (k, c) in ['x', 'y', 'z'].iter().enumerate() {
                        let a = &w[i + 1 + k];
                        if a != "NULL" {
                            match a.strip_prefix("v_") {
                                Some(n) => vars[k] = Some(n.to_string()),
                                None => {
                                    bail!("Illegal region move {} displacement variable: {}", c, a)
                                }
                            }
                        }
                    }
                    self.move_vars = Some(vars);
                    i += 4;
                }
                "rotate" => {
                    need(i, 8, "rotate")?;
                    let Some(var) = w[i + 1].strip_prefix("v_") else {
                        bail!("Illegal region command");
                    };
                    let mut v = [0.0; 6];
                    for k in 0..6 {
                        v[k] = crate::args::numeric(&w[i + 2 + k])?;
                    }
                    self.rotate = Some(Rotation {
                        var: var.to_string(),
                        point: [v[0], v[1], v[2]],
                        axis: [v[3], v[4], v[5]],
                        runit: [0.0; 3],
                    });
                    i += 8;
                }
                "open" => {
                    need(i, 2, "open")?;
                    let f = crate::args::inumeric(&w[i + 1])?;
                    if !(1..=6).contains(&f) {
                        bail!("Illegal region open face index: {}", f);
                    }
                    self.open_faces[f as usize - 1] = true;
                    self.openflag = true;
                    i += 2;
                }
                a => bail!("Unknown region command argument: {}", a),
            }
        }
        Ok(lattice_units)
    }

    /// The names of the equal-style variables this region (and its sub-regions) reads.
    pub fn variables(&self) -> Vec<String> {
        let mut out = vec![];
        if let Some(m) = &self.move_vars {
            out.extend(m.iter().flatten().cloned());
        }
        if let Some(r) = &self.rotate {
            out.push(r.var.clone());
        }
        if let Shape::Union(s) | Shape::Intersect(s) = &self.shape {
            for r in s {
                out.extend(r.variables());
            }
        }
        out
    }

    /// LAMMPS `pretransform` (with the sub-regions': union/intersect): take the current
    /// displacement and angle from `value(variable name)`.
    pub fn pretransform(&mut self, value: &mut dyn FnMut(&str) -> Result<f64>) -> Result<()> {
        if let Shape::Union(s) | Shape::Intersect(s) = &mut self.shape {
            for r in s {
                r.pretransform(value)?;
            }
            return Ok(());
        }
        if let Some(m) = &self.move_vars {
            for (d, n) in self.disp.iter_mut().zip(m) {
                if let Some(n) = n {
                    *d = value(n)?;
                }
            }
        }
        if let Some(r) = &self.rotate {
            self.theta = value(&r.var)?;
        }
        Ok(())
    }

    /// LAMMPS `set_velocity`: the region's velocity and angular velocity by differencing
    /// the displacement and angle with the previous step's (`omega` is the angular speed
    /// times the rotation vector as given, not its unit vector, as LAMMPS computes it).
    pub fn set_velocity(&mut self, ntimestep: i64, dt: f64) {
        if let Shape::Union(s) | Shape::Intersect(s) = &mut self.shape {
            for r in s {
                r.set_velocity(ntimestep, dt);
            }
            return;
        }
        if self.vel_timestep == ntimestep {
            return;
        }
        self.vel_timestep = ntimestep;
        if self.move_vars.is_some() {
            if ntimestep > 0 {
                for k in 0..3 {
                    self.v[k] = (self.disp[k] - self.prev[k]) / dt;
                }
            } else {
                self.v = [0.0; 3];
            }
            self.prev[..3].copy_from_slice(&self.disp);
        }
        if let Some(rot) = &self.rotate {
            for k in 0..3 {
                self.rpoint[k] = rot.point[k] + self.disp[k];
            }
            if ntimestep > 0 {
                let angvel = (self.theta - self.prev[3]) / dt;
                for k in 0..3 {
                    self.omega[k] = angvel * rot.axis[k];
                }
            } else {
                self.omega = [0.0; 3];
            }
            self.prev[3] = self.theta;
        }
    }

    /// LAMMPS `reset_vel`: forget the previous step's displacement and angle.
    pub fn reset_vel(&mut self) {
        if let Shape::Union(s) | Shape::Intersect(s) = &mut self.shape {
            for r in s {
                r.reset_vel();
            }
            return;
        }
        self.prev = [0.0; 4];
    }

    /// LAMMPS `init` of a region: velocity differencing restarts.
    pub fn init(&mut self) {
        self.vel_timestep = -1;
        if let Shape::Union(s) | Shape::Intersect(s) = &mut self.shape {
            for r in s {
                r.init();
            }
        }
    }

    fn rotate_point(&self, x: &mut [f64; 3], angle: f64) {
        let rot = self.rotate.as_ref().expect("rotating region");
        let (p, ru) = (rot.point, rot.runit);
        let sine = angle.sin();
        let cosine = angle.cos();
        let d = [x[0] - p[0], x[1] - p[1], x[2] - p[2]];
        let x0dotr = d[0] * ru[0] + d[1] * ru[1] + d[2] * ru[2];
        let c = [x0dotr * ru[0], x0dotr * ru[1], x0dotr * ru[2]];
        let a = [d[0] - c[0], d[1] - c[1], d[2] - c[2]];
        let b = [
            ru[1] * a[2] - ru[2] * a[1],
            ru[2] * a[0] - ru[0] * a[2],
            ru[0] * a[1] - ru[1] * a[0],
        ];
        for k in 0..3 {
            let disp = a[k] * cosine + b[k] * sine;
            x[k] = p[k] + c[k] + disp;
        }
    }

    /// Region space to moved space: rotate (around the original point), then displace.
    fn forward_transform(&self, x: &mut [f64; 3]) {
        if self.rotate.is_some() {
            self.rotate_point(x, self.theta);
        }
        if self.move_vars.is_some() {
            for (x, d) in x.iter_mut().zip(self.disp) {
                *x += d;
            }
        }
    }

    /// Moved space back to region space: undisplace, then unrotate.
    fn inverse_transform(&self, x: &mut [f64; 3]) {
        if self.move_vars.is_some() {
            for (x, d) in x.iter_mut().zip(self.disp) {
                *x -= d;
            }
        }
        if self.rotate.is_some() {
            self.rotate_point(x, -self.theta);
        }
    }

    /// LAMMPS `inside` of the untransformed shape (points on the surface are inside).
    fn inside_shape(&self, x: &[f64; 3]) -> bool {
        match &self.shape {
            Shape::Block { lo, hi } => block::inside(lo, hi, x),
            Shape::Sphere { c, r } => sphere::inside(c, *r, x),
            Shape::Cylinder { .. } => cylinder::inside(&self.shape, x),
            Shape::Prism { lo, hi, xy, xz, yz } => prism::inside(lo, hi, *xy, *xz, *yz, x),
            Shape::Plane { p, normal } => plane::inside(p, normal, x),
            Shape::Cone { .. } => cone::inside(&self.shape, x),
            Shape::Union(s) => s.iter().any(|r| r.contains(x)),
            Shape::Intersect(s) => s.iter().all(|r| r.contains(x)),
        }
    }

    /// LAMMPS `match`: membership of a point at the region's current displacement and
    /// angle (set by `env::region_prematch`); points on the surface count as inside; a
    /// region with open faces matches every point.
    pub fn contains(&self, x: &[f64; 3]) -> bool {
        self.contains_side(x, false)
    }

    /// `contains` with the side flipped when `flip` (a union/intersect's exterior).
    pub fn contains_side(&self, x: &[f64; 3], flip: bool) -> bool {
        let inside = self.inside != flip;
        if matches!(self.shape, Shape::Union(_) | Shape::Intersect(_)) {
            return self.inside_shape(x) == inside;
        }
        let mut y = *x;
        if self.dynamic {
            self.inverse_transform(&mut y);
        }
        if self.openflag {
            return true;
        }
        self.inside_shape(&y) == inside
    }

    fn surface_interior(&self, x: &[f64; 3], cutoff: f64, out: &mut Vec<Contact>) {
        match &self.shape {
            Shape::Block { lo, hi } => {
                block::surface_interior(lo, hi, &self.open_faces, x, cutoff, out)
            }
            Shape::Sphere { c, r } => sphere::surface_interior(c, *r, x, cutoff, out),
            Shape::Cylinder { .. } => {
                cylinder::surface_interior(&self.shape, &self.open_faces, x, cutoff, out)
            }
            Shape::Plane { p, normal } => plane::surface_interior(p, normal, x, cutoff, out),
            Shape::Cone { .. } => {
                cone::surface_interior(&self.shape, &self.open_faces, x, cutoff, out)
            }
            Shape::Union(s) => union::union_interior(s, x, cutoff, out),
            Shape::Intersect(s) => union::intersect_interior(s, x, cutoff, out),
            Shape::Prism { .. } => {
                prism::surface_interior(&self.shape, &self.open_faces, x, cutoff, out)
            }
        }
    }

    fn surface_exterior(&self, x: &[f64; 3], cutoff: f64, out: &mut Vec<Contact>) {
        match &self.shape {
            Shape::Block { lo, hi } => {
                block::surface_exterior(lo, hi, self.openflag, &self.open_faces, x, cutoff, out)
            }
            Shape::Sphere { c, r } => sphere::surface_exterior(c, *r, x, cutoff, out),
            Shape::Plane { p, normal } => plane::surface_exterior(p, normal, x, cutoff, out),
            Shape::Cone { .. } => {
                cone::surface_exterior(&self.shape, &self.open_faces, x, cutoff, out)
            }
            Shape::Union(s) => union::union_exterior(s, x, cutoff, out),
            Shape::Intersect(s) => union::intersect_exterior(s, x, cutoff, out),
            Shape::Cylinder { .. } => cylinder::surface_exterior(
                &self.shape,
                self.openflag,
                &self.open_faces,
                x,
                cutoff,
                out,
            ),
            Shape::Prism { .. } => {
                prism::surface_exterior(&self.shape, &self.open_faces, x, cutoff, out)
            }
        }
    }

    /// LAMMPS `Region::surface`: the contact points within `cutoff` of `x` (appended to
    /// `out`, which is cleared first), each with the wall velocity at it.
    pub fn surface(&self, x: &[f64; 3], cutoff: f64, out: &mut Vec<Contact>) {
        self.surface_side(x, cutoff, out, false);
    }

    /// `surface` with the side flipped when `flip` (`out` cleared first).
    pub(crate) fn surface_side(
        &self,
        x: &[f64; 3],
        cutoff: f64,
        out: &mut Vec<Contact>,
        flip: bool,
    ) {
        out.clear();
        let composite = matches!(self.shape, Shape::Union(_) | Shape::Intersect(_));
        let mut xnear = *x;
        if self.dynamic && !composite {
            self.inverse_transform(&mut xnear);
        }
        if !self.openflag {
            if self.inside != flip {
                self.surface_interior(&xnear, cutoff, out);
            } else {
                self.surface_exterior(&xnear, cutoff, out);
            }
        } else {
            self.surface_exterior(&xnear, cutoff, out);
            self.surface_interior(&xnear, cutoff, out);
        }
        if composite {
            return;
        }
        if self.rotate.is_some() {
            for c in out.iter_mut() {
                let mut xs = [
                    xnear[0] - c.del[0],
                    xnear[1] - c.del[1],
                    xnear[2] - c.del[2],
                ];
                self.forward_transform(&mut xs);
                c.del = [x[0] - xs[0], x[1] - xs[1], x[2] - xs[2]];
            }
        }
        // LAMMPS velocity_contact: wall velocity at the contact point x - del
        for c in out.iter_mut() {
            c.vwall = [0.0; 3];
            if self.move_vars.is_some() {
                c.vwall = self.v;
            }
            if self.rotate.is_some() {
                let xc = [x[0] - c.del[0], x[1] - c.del[1], x[2] - c.del[2]];
                let (w, rp) = (self.omega, self.rpoint);
                c.vwall[0] += w[1] * (xc[2] - rp[2]) - w[2] * (xc[1] - rp[1]);
                c.vwall[1] += w[2] * (xc[0] - rp[0]) - w[0] * (xc[2] - rp[2]);
                c.vwall[2] += w[0] * (xc[1] - rp[1]) - w[1] * (xc[0] - rp[0]);
            }
        }
    }

    /// LAMMPS `bboxflag`: whether the region has a bounding box (a bounded shape, side in,
    /// not moving; a union when all its sub-regions have one, an intersect when any has).
    pub fn bboxflag(&self) -> bool {
        if !self.inside {
            return false;
        }
        match &self.shape {
            Shape::Plane { .. } => false,
            Shape::Union(s) => s.iter().all(|r| r.bboxflag()),
            Shape::Intersect(s) => s.iter().any(|r| r.bboxflag()),
            _ => !self.dynamic,
        }
    }

    /// Bounding box of a bounded region with `side in`; None if unbounded.
    pub fn extent(&self) -> Option<([f64; 3], [f64; 3])> {
        if !self.inside {
            return None;
        }
        match &self.shape {
            Shape::Block { lo, hi } => Some((*lo, *hi)),
            Shape::Sphere { c, r } => Some((
                [c[0] - r, c[1] - r, c[2] - r],
                [c[0] + r, c[1] + r, c[2] + r],
            )),
            Shape::Cylinder {
                axis,
                c1,
                c2,
                r,
                lo,
                hi,
            }
            | Shape::Cone {
                axis,
                c1,
                c2,
                rlo: r,
                rhi: _,
                lo,
                hi,
            } => {
                let r = match &self.shape {
                    Shape::Cone { rlo, rhi, .. } => rlo.max(*rhi),
                    _ => *r,
                };
                let mut l = [0.0; 3];
                let mut h = [0.0; 3];
                let others: [usize; 2] = match axis {
                    0 => [1, 2],
                    1 => [0, 2],
                    _ => [0, 1],
                };
                l[others[0]] = c1 - r;
                h[others[0]] = c1 + r;
                l[others[1]] = c2 - r;
                h[others[1]] = c2 + r;
                l[*axis] = *lo;
                h[*axis] = *hi;
                Some((l, h))
            }
            Shape::Prism { lo, hi, xy, xz, yz } => {
                let mut xl = lo[0].min(lo[0] + xy);
                xl = xl.min(xl + xz);
                let mut xh = hi[0].max(hi[0] + xy);
                xh = xh.max(xh + xz);
                let yl = lo[1].min(lo[1] + yz);
                let yh = hi[1].max(hi[1] + yz);
                Some(([xl, yl, lo[2]], [xh, yh, hi[2]]))
            }
            Shape::Plane { .. } => None,
            Shape::Union(s) => {
                let mut lo = [1.0e20f64; 3];
                let mut hi = [-1.0e20f64; 3];
                for r in s {
                    let (l, h) = r.extent()?;
                    for d in 0..3 {
                        lo[d] = lo[d].min(l[d]);
                        hi[d] = hi[d].max(h[d]);
                    }
                }
                Some((lo, hi))
            }
            Shape::Intersect(s) => {
                let mut out: Option<([f64; 3], [f64; 3])> = None;
                for r in s {
                    let Some((l, h)) = r.extent() else { continue };
                    out = Some(match out {
                        None => (l, h),
                        Some((lo, hi)) => {
                            let mut lo2 = lo;
                            let mut hi2 = hi;
                            for d in 0..3 {
                                lo2[d] = lo[d].max(l[d]);
                                hi2[d] = hi[d].min(h[d]);
                            }
                            (lo2, hi2)
                        }
                    });
                }
                out
            }
        }
    }
}
