//! Per-atom data of `atom_style sphere` (and the attribute-poor `atom_style atomic`, LAMMPS's
//! default), stored as structure of arrays.
//!
//! Room: owns the atom arrays and the tag → index map. It knows nothing about forces,
//! neighbor lists or output; those borrow the fields they need.
use std::collections::HashMap;

/// Which per-atom fields exist: `sphere` (radius, rmass, omega, torque) or `atomic` (per-type
/// masses only; LAMMPS's default style).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum AtomStyle {
    Sphere { dynamic: bool },
    Atomic,
}

#[derive(Debug, Clone)]
pub struct Atom {
    pub style: Option<AtomStyle>,
    pub ntypes: usize,
    pub tag: Vec<i64>,
    /// 1-based atom type, as in LAMMPS.
    pub type_: Vec<usize>,
    /// Group membership bits (bit 0 = group `all`).
    pub mask: Vec<u32>,
    pub image: Vec<[i32; 3]>,
    pub x: Vec<[f64; 3]>,
    pub v: Vec<[f64; 3]>,
    pub f: Vec<[f64; 3]>,
    pub omega: Vec<[f64; 3]>,
    pub torque: Vec<[f64; 3]>,
    pub radius: Vec<f64>,
    /// Per-atom mass. For `atom_style atomic` it mirrors the per-type mass of each atom's type
    /// (LAMMPS's `mass[type[i]]`), kept current by [`Atom::sync_type_mass`].
    pub rmass: Vec<f64>,
    /// Per-type masses of `atom_style atomic` (index = type, 0 unused), 0 until set.
    pub type_mass: Vec<f64>,
    pub type_mass_set: Vec<bool>,
    /// `atom_modify map` was requested (needed for `x[ID]` references in formulas).
    pub map_user: bool,
    /// The `atom_modify map` style as given (`array`, `hash`, `yes`; `none` without it).
    pub map_style: &'static str,
    /// `atom_modify sort Nfreq binsize`.
    pub sortfreq: i64,
    pub sortbin: f64,
    /// Next step at which a spatial sort is due.
    pub nextsort: i64,
    /// The atom count LAMMPS keeps (`atom->natoms`); thermo compares it with the live count
    /// to detect lost atoms.
    pub natoms_total: u64,
    /// Bumped whenever atoms are added, removed or reordered or group masks change, so that
    /// cached per-group index lists know to rebuild.
    pub generation: u64,
    map: HashMap<i64, usize>,
}

impl Default for Atom {
    fn default() -> Self {
        Atom {
            style: None,
            ntypes: 0,
            tag: vec![],
            type_: vec![],
            mask: vec![],
            image: vec![],
            x: vec![],
            v: vec![],
            f: vec![],
            omega: vec![],
            torque: vec![],
            radius: vec![],
            rmass: vec![],
            type_mass: vec![],
            type_mass_set: vec![],
            map_user: false,
            map_style: "none",
            sortfreq: 1000,
            sortbin: 0.0,
            nextsort: 0,
            natoms_total: 0,
            generation: 0,
            map: HashMap::new(),
        }
    }
}

impl Atom {
    /// The style name as LAMMPS prints it.
    pub fn style_name(&self) -> &'static str {
        match self.style {
            Some(AtomStyle::Sphere { .. }) => "sphere",
            _ => "atomic",
        }
    }

    /// Whether the style carries the per-atom attribute `name` (`radius`, `rmass`, `omega`,
    /// `torque`: sphere only).
    pub fn has_attr(&self, name: &str) -> bool {
        match name {
            "radius" | "rmass" | "omega" | "torque" => {
                matches!(self.style, Some(AtomStyle::Sphere { .. }))
            }
            _ => true,
        }
    }

    /// `atom_style atomic`: per-atom mass = its type's mass (after `mass` or a type change).
    pub fn sync_type_mass(&mut self) {
        if self.style != Some(AtomStyle::Atomic) {
            return;
        }
        for i in 0..self.tag.len() {
            self.rmass[i] = self.type_mass.get(self.type_[i]).copied().unwrap_or(0.0);
        }
    }

    /// `atom_style atomic`: every type needs a mass before a run (LAMMPS's `Atom::check_mass`).
    pub fn check_mass(&self) -> crate::error::Result<()> {
        if self.style != Some(AtomStyle::Atomic) {
            return Ok(());
        }
        for t in 1..=self.ntypes {
            if !self.type_mass_set.get(t).copied().unwrap_or(false) {
                crate::bail!("Not all per-type masses are set. Type {} is missing.", t);
            }
        }
        Ok(())
    }

    pub fn nlocal(&self) -> usize {
        self.tag.len()
    }

    pub fn natoms(&self) -> u64 {
        self.tag.len() as u64
    }

    /// Append an atom with LAMMPS's `create_atoms` defaults (diameter 1, density 1).
    pub fn add(&mut self, tag: i64, itype: usize, x: [f64; 3], image: [i32; 3]) {
        self.tag.push(tag);
        self.type_.push(itype);
        self.mask.push(1);
        self.image.push(image);
        self.x.push(x);
        self.v.push([0.0; 3]);
        self.f.push([0.0; 3]);
        self.omega.push([0.0; 3]);
        self.torque.push([0.0; 3]);
        self.radius.push(0.5);
        if self.style == Some(AtomStyle::Atomic) {
            self.rmass
                .push(self.type_mass.get(itype).copied().unwrap_or(0.0));
        } else {
            self.rmass
                .push(4.0 * std::f64::consts::PI / 3.0 * 0.5 * 0.5 * 0.5);
        }
        self.map.insert(tag, self.tag.len() - 1);
        self.generation += 1;
    }

    /// Group masks changed (the `group` command).
    pub fn masks_changed(&mut self) {
        self.generation += 1;
    }

    /// Local indices of the atoms in a group, cached in `cache` until atoms change.
    pub fn group_members<'c>(&self, groupbit: u32, cache: &'c mut GroupCache) -> &'c [u32] {
        if cache.generation != self.generation || cache.groupbit != groupbit || !cache.valid {
            cache.members.clear();
            cache.members.extend(
                (0..self.tag.len() as u32).filter(|&i| self.mask[i as usize] & groupbit != 0),
            );
            cache.generation = self.generation;
            cache.groupbit = groupbit;
            cache.valid = true;
        }
        &cache.members
    }

    pub fn max_tag(&self) -> i64 {
        self.tag.iter().copied().max().unwrap_or(0)
    }

    /// Local index of the atom with this tag.
    pub fn map(&self, tag: i64) -> Option<usize> {
        self.map.get(&tag).copied()
    }

    pub fn rebuild_map(&mut self) {
        self.generation += 1;
        self.map.clear();
        for (i, &t) in self.tag.iter().enumerate() {
            self.map.insert(t, i);
        }
    }

    /// Keep only atoms for which `keep[i]` is true, preserving LAMMPS's deletion order
    /// semantics: LAMMPS copies the last atom into a deleted slot. We reproduce that so
    /// that storage order (which decides RNG assignment and unsorted output) matches.
    pub fn delete_where(&mut self, delete: &[bool]) {
        let mut n = self.nlocal();
        let mut i = 0;
        // LAMMPS loops i over atoms; when atom i is deleted, copies atom nlocal-1 into i and
        // re-tests i (the flag moves along).
        let mut flags = delete.to_vec();
        while i < n {
            if flags[i] {
                let last = n - 1;
                self.copy_atom(last, i);
                flags[i] = flags[last];
                n -= 1;
            } else {
                i += 1;
            }
        }
        self.truncate(n);
        self.rebuild_map();
    }

    fn copy_atom(&mut self, from: usize, to: usize) {
        if from == to {
            return;
        }
        self.tag[to] = self.tag[from];
        self.type_[to] = self.type_[from];
        self.mask[to] = self.mask[from];
        self.image[to] = self.image[from];
        self.x[to] = self.x[from];
        self.v[to] = self.v[from];
        self.f[to] = self.f[from];
        self.omega[to] = self.omega[from];
        self.torque[to] = self.torque[from];
        self.radius[to] = self.radius[from];
        self.rmass[to] = self.rmass[from];
    }

    fn truncate(&mut self, n: usize) {
        self.tag.truncate(n);
        self.type_.truncate(n);
        self.mask.truncate(n);
        self.image.truncate(n);
        self.x.truncate(n);
        self.v.truncate(n);
        self.f.truncate(n);
        self.omega.truncate(n);
        self.torque.truncate(n);
        self.radius.truncate(n);
        self.rmass.truncate(n);
    }

    /// Reorder atoms: new index k holds old atom `perm[k]`.
    pub fn permute(&mut self, perm: &[usize]) {
        fn p<T: Copy>(v: &mut Vec<T>, perm: &[usize]) {
            let old = std::mem::take(v);
            *v = perm.iter().map(|&k| old[k]).collect();
        }
        p(&mut self.tag, perm);
        p(&mut self.type_, perm);
        p(&mut self.mask, perm);
        p(&mut self.image, perm);
        p(&mut self.x, perm);
        p(&mut self.v, perm);
        p(&mut self.f, perm);
        p(&mut self.omega, perm);
        p(&mut self.torque, perm);
        p(&mut self.radius, perm);
        p(&mut self.rmass, perm);
        self.rebuild_map();
    }

    /// Renumber tags 1..N in storage order (delete_atoms `compress yes`).
    pub fn compress_tags(&mut self) {
        for (i, t) in self.tag.iter_mut().enumerate() {
            *t = i as i64 + 1;
        }
        self.rebuild_map();
    }

    pub fn clear_forces(&mut self) {
        for f in self.f.iter_mut() {
            *f = [0.0; 3];
        }
        for t in self.torque.iter_mut() {
            *t = [0.0; 3];
        }
    }
}

/// A fix's cached list of its group's local indices (see [`Atom::group_members`]).
#[derive(Debug, Clone, Default)]
pub struct GroupCache {
    members: Vec<u32>,
    generation: u64,
    groupbit: u32,
    valid: bool,
}

/// LAMMPS's spatial sort (`Atom::sort`, spec granular.md §11.4).
pub fn sort(
    a: &mut Atom,
    d: &crate::domain::Domain,
    ts: i64,
    cutneighmax: f64,
) -> crate::error::Result<()> {
    a.nextsort = (ts / a.sortfreq) * a.sortfreq + a.sortfreq;
    let n = a.nlocal();
    if n == 0 {
        return Ok(());
    }
    let binsize = if a.sortbin > 0.0 {
        a.sortbin
    } else {
        0.5 * cutneighmax
    };
    if binsize == 0.0 {
        return Ok(());
    }
    // LAMMPS `Atom::setup_sort_bins`: a triclinic box sorts over its bounding box
    let (blo, bhi) = if d.triclinic {
        d.bbox(
            &crate::domain::Domain::SUBLO_LAMDA,
            &crate::domain::Domain::SUBHI_LAMDA,
        )
    } else {
        (d.boxlo, d.boxhi)
    };
    let mut nb = [1usize; 3];
    let mut inv = [0.0; 3];
    for k in 0..3 {
        let len = bhi[k] - blo[k];
        nb[k] = ((len / binsize) as usize).max(1);
        if d.dimension == 2 && k == 2 {
            nb[k] = 1;
        }
        inv[k] = nb[k] as f64 / len;
    }
    if nb.iter().map(|&b| b as f64).product::<f64>() > i32::MAX as f64 {
        crate::bail!("Too many atom sorting bins");
    }
    if nb[0] * nb[1] * nb[2] == 1 {
        return Ok(());
    }
    let bin = |x: &[f64; 3]| -> usize {
        let mut c = [0usize; 3];
        for k in 0..3 {
            let v = ((x[k] - blo[k]) * inv[k]) as i64;
            c[k] = v.clamp(0, nb[k] as i64 - 1) as usize;
        }
        c[2] * nb[1] * nb[0] + c[1] * nb[0] + c[0]
    };
    // LAMMPS `Atom::sort`, triclinic: the atoms (in lamda coordinates here) are binned in
    // box coordinates against the bounding box, then converted back to lamda: one
    // lamda2x/x2lamda round trip on every sort, which shows in the last bits of positions
    let tri = d.triclinic;
    if tri {
        d.lamda2x_all(&mut a.x);
    }
    let mut keys: Vec<(usize, usize)> = (0..n).map(|i| (bin(&a.x[i]), i)).collect();
    if tri {
        d.x2lamda_all(&mut a.x);
    }
    keys.sort();
    let perm: Vec<usize> = keys.into_iter().map(|(_, i)| i).collect();
    if perm.iter().enumerate().all(|(k, &i)| k == i) {
        return Ok(());
    }
    a.permute(&perm);
    // pair history is keyed by tags at the rebuild that follows every sort
    Ok(())
}

/// `domain->pbc()`, `reset_box()` and a serial `comm->exchange()`: atoms outside the box in
/// a dimension are dropped, one dimension after the other, the last atom filling each hole.
pub fn wrap_and_exchange(a: &mut Atom, d: &mut crate::domain::Domain) {
    if d.triclinic {
        // the same in lamda coordinates, between x2lamda and lamda2x
        d.x2lamda_all(&mut a.x);
        d.pbc_lamda(&mut a.x, &mut a.image);
        d.reset_box_lamda(&mut a.x, &mut a.image);
        for k in 0..3 {
            let out: Vec<bool> = a.x.iter().map(|l| l[k] < 0.0 || l[k] >= 1.0).collect();
            if out.iter().any(|&b| b) {
                a.delete_where(&out);
            }
        }
        d.lamda2x_all(&mut a.x);
        return;
    }
    d.pbc(&mut a.x, &mut a.image);
    if d.shrinkwrap_any() {
        d.shrink_wrap(&a.x);
    }
    for k in 0..3 {
        let (lo, hi) = (d.boxlo[k], d.boxhi[k]);
        let out: Vec<bool> = a.x.iter().map(|x| x[k] < lo || x[k] >= hi).collect();
        if out.iter().any(|&b| b) {
            a.delete_where(&out);
        }
    }
}
