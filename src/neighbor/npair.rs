//! Half "size" neighbor lists from bins (LAMMPS `NPairBin<HALF=1, NEWTON, TRI=0, SIZE=1>`).
//!
//! Room: given binned owned + ghost atoms and a stencil, produce each owned atom's neighbors
//! in LAMMPS's order, which is the order its contact forces are summed in:
//! * newton on (half stencil, central bin first): the rest of i's own bin after i (owned
//!   atoms, then ghosts that lie "above" i: larger z, then y, then x), then every atom of the
//!   other stencil bins;
//! * newton off (full stencil): every atom j > i (by index) of every stencil bin, so a pair
//!   with an image is kept by both atoms.
//!
//! Within a bin atoms come in increasing index order (owned before ghosts). The exclusion
//! test comes before the distance test; a pair is kept when `rsq <= (ri + rj + skin)²` and is
//! flagged "touching" (the history bit) when `rsq < (ri + rj)²`.
use super::bin::{BinGrid, Binned};
use crate::bail;
use crate::error::Result;

/// Per-atom data over owned + ghost atoms (ghost attributes are their owner's).
pub struct AllAtoms<'a> {
    pub nlocal: usize,
    pub x: &'a [[f64; 3]],
    pub radius: &'a [f64],
    pub type_: &'a [usize],
    pub mask: &'a [u32],
}

/// Which pairs are never listed (`neigh_modify exclude`), as LAMMPS `NPair::exclusion`.
pub struct Exclusion<'a> {
    /// `(ntypes+1)²` table, `true` = excluded.
    pub types: &'a [bool],
    pub ntypes1: usize,
    pub groups: &'a [(u32, u32)],
    pub any: bool,
}

impl Exclusion<'_> {
    #[inline]
    pub fn excluded(&self, ti: usize, tj: usize, mi: u32, mj: u32) -> bool {
        if self.types[ti * self.ntypes1 + tj] {
            return true;
        }
        for &(g1, g2) in self.groups {
            if (mi & g1 != 0 && mj & g2 != 0) || (mi & g2 != 0 && mj & g1 != 0) {
                return true;
            }
        }
        false
    }
}

/// The list being built: `first[i]..first[i+1]` are i's entries in `j` (and `touch`).
#[derive(Debug, Clone, Default)]
pub struct Built {
    pub first: Vec<u32>,
    pub j: Vec<u32>,
    pub touch: Vec<bool>,
}

impl Built {
    pub fn clear(&mut self) {
        self.first.clear();
        self.j.clear();
        self.touch.clear();
        self.first.push(0);
    }

    /// Closes the list of the atom just scanned; LAMMPS's per-atom page limit.
    #[inline]
    pub fn close_atom(&mut self, one: usize) -> Result<()> {
        let start = *self.first.last().expect("invariant: first starts with 0") as usize;
        if self.j.len() - start > one {
            bail!("Neighbor list overflow, boost neigh_modify one");
        }
        self.first.push(self.j.len() as u32);
        Ok(())
    }

    /// Distance test of one candidate pair; appends it when within `ri + rj + skin`.
    #[inline]
    pub fn test(&mut self, a: &AllAtoms, i: usize, j: usize, skin: f64) {
        let xi = a.x[i];
        let xj = a.x[j];
        let delx = xi[0] - xj[0];
        let dely = xi[1] - xj[1];
        let delz = xi[2] - xj[2];
        let rsq = delx * delx + dely * dely + delz * delz;
        let radsum = a.radius[i] + a.radius[j];
        let cut = radsum + skin;
        if rsq <= cut * cut {
            self.j.push(j as u32);
            self.touch.push(rsq < radsum * radsum);
        }
    }
}

/// Builds the half size list of style bin.
#[allow(clippy::too_many_arguments)]
pub fn half_size_bin(
    out: &mut Built,
    a: &AllAtoms,
    grid: &BinGrid,
    bins: &Binned,
    stencil: &[isize],
    newton: bool,
    ex: &Exclusion,
    skin: f64,
    one: usize,
) -> Result<()> {
    debug_assert!(grid.mbins > 0);
    out.clear();
    let head = &bins.head[0];
    let next = &bins.next;
    for i in 0..a.nlocal {
        let ibin = bins.atom2bin[i] as isize;
        let xi = a.x[i];
        let (ti, mi) = (a.type_[i], a.mask[i]);
        for (k, &s) in stencil.iter().enumerate() {
            let home = newton && k == 0;
            let mut j = if home {
                next[i]
            } else {
                head[(ibin + s) as usize]
            };
            while j >= 0 {
                let ju = j as usize;
                j = next[ju];
                if !newton {
                    if ju <= i {
                        continue;
                    }
                } else if home && ju >= a.nlocal && !above(&xi, &a.x[ju], None) {
                    continue;
                }
                if ex.any && ex.excluded(ti, a.type_[ju], mi, a.mask[ju]) {
                    continue;
                }
                out.test(a, i, ju, skin);
            }
        }
        out.close_atom(one)?;
    }
    Ok(())
}

/// LAMMPS's "above" rule of half lists with newton on: of a pair of i with an image of an
/// atom at the same tag (or in i's own bin), the copy j that lies above i is kept — larger
/// z, then y, then x. Orthogonal boxes compare exactly (`delta` None); triclinic ones
/// compare a coordinate only when the two differ by more than `delta`.
#[inline]
pub fn above(xi: &[f64; 3], xj: &[f64; 3], delta: Option<f64>) -> bool {
    match delta {
        None => {
            !(xj[2] < xi[2]
                || (xj[2] == xi[2] && (xj[1] < xi[1] || (xj[1] == xi[1] && xj[0] < xi[0]))))
        }
        Some(delta) => {
            if (xj[2] - xi[2]).abs() > delta {
                xj[2] >= xi[2]
            } else if (xj[1] - xi[1]).abs() > delta {
                xj[1] >= xi[1]
            } else {
                xj[0] >= xi[0]
            }
        }
    }
}

/// Whether a half list with newton on keeps the pair of owned atom i with ghost j: by tag
/// parity (the smaller tag keeps it when the tag sum is odd, the larger when even), and for
/// an image of i itself by the [`above`] rule.
#[inline]
pub fn ghost_pair_kept(
    itag: i64,
    jtag: i64,
    xi: &[f64; 3],
    xj: &[f64; 3],
    delta: Option<f64>,
) -> bool {
    if itag > jtag {
        (itag + jtag) % 2 != 0
    } else if itag < jtag {
        (itag + jtag) % 2 != 1
    } else {
        above(xi, xj, delta)
    }
}

/// `NPairBin<HALF=1, NEWTON=1, TRI=1, SIZE=1>`: triclinic half list with newton on. The
/// stencil is full (no home bin first), so every atom j > i of every stencil bin is a
/// candidate; a ghost j is kept by the tag-parity rule, or for an image of i itself when it
/// lies above i (z, then y, then x, each compared only when the coordinates differ by more
/// than `delta` = 0.01 Angstrom... in the unit of length: LAMMPS `0.01 * force->angstrom`).
#[allow(clippy::too_many_arguments)]
pub fn half_size_bin_tri(
    out: &mut Built,
    a: &AllAtoms,
    tag: &dyn Fn(usize) -> i64,
    bins: &Binned,
    stencil: &[isize],
    ex: &Exclusion,
    skin: f64,
    one: usize,
    delta: f64,
) -> Result<()> {
    out.clear();
    let head = &bins.head[0];
    let next = &bins.next;
    for i in 0..a.nlocal {
        let ibin = bins.atom2bin[i] as isize;
        let xi = a.x[i];
        let itag = tag(i);
        let (ti, mi) = (a.type_[i], a.mask[i]);
        for &s in stencil {
            let mut j = head[(ibin + s) as usize];
            while j >= 0 {
                let ju = j as usize;
                j = next[ju];
                if ju <= i {
                    continue;
                }
                if ju >= a.nlocal && !ghost_pair_kept(itag, tag(ju), &xi, &a.x[ju], Some(delta)) {
                    continue;
                }
                if ex.any && ex.excluded(ti, a.type_[ju], mi, a.mask[ju]) {
                    continue;
                }
                out.test(a, i, ju, skin);
            }
        }
        out.close_atom(one)?;
    }
    Ok(())
}

/// LAMMPS `NPairNsq` half/size (newton on or off): each owned i against every later atom,
/// owned or ghost, in index order. With newton on a ghost pair is kept by the tag-parity
/// rule (and for an image of i itself, by the "above" rule: exact comparisons in an
/// orthogonal box, comparisons beyond `tri_delta` in a triclinic one, `NPairNsq<.., TRI=1>`);
/// with newton off every ghost pair is kept.
#[allow(clippy::too_many_arguments)]
pub fn half_size_nsq(
    out: &mut Built,
    a: &AllAtoms,
    tag: &dyn Fn(usize) -> i64,
    newton: bool,
    ex: &Exclusion,
    skin: f64,
    one: usize,
    tri_delta: Option<f64>,
) -> Result<()> {
    out.clear();
    let nall = a.x.len();
    for i in 0..a.nlocal {
        let xi = a.x[i];
        let itag = tag(i);
        let (ti, mi) = (a.type_[i], a.mask[i]);
        for j in i + 1..nall {
            if newton && j >= a.nlocal && !ghost_pair_kept(itag, tag(j), &xi, &a.x[j], tri_delta) {
                continue;
            }
            if ex.any && ex.excluded(ti, a.type_[j], mi, a.mask[j]) {
                continue;
            }
            out.test(a, i, j, skin);
        }
        out.close_atom(one)?;
    }
    Ok(())
}
