//! LAMMPS's random number generators, bit for bit (spec §12).
//!
//! Room: the two generator states and their draws. Callers (fix langevin, velocity,
//! create_atoms) own the order in which numbers are drawn (spec §12.3, §11.4).

/// Marsaglia–Zaman–Tsang RANMAR generator, as LAMMPS's `RanMars` (spec §12.1).
#[derive(Debug, Clone)]
pub struct RanMars {
    u: [f64; 98],
    i97: usize,
    j97: usize,
    c: f64,
    cd: f64,
    cm: f64,
    second: Option<f64>,
}

impl RanMars {
    /// Seeds the generator. Errors unless `1 <= seed <= 900000000` (LAMMPS's range).
    pub fn new(seed: i64) -> Result<Self, String> {
        if !(1..=900_000_000).contains(&seed) {
            return Err("Invalid seed for Marsaglia random # generator".to_string());
        }
        let ij = (seed - 1) / 30082;
        let kl = (seed - 1) - 30082 * ij;
        let mut i = (ij / 177) % 177 + 2;
        let mut j = ij % 177 + 2;
        let mut k = (kl / 169) % 178 + 1;
        let mut l = kl % 169;
        let mut u = [0.0f64; 98];
        for slot in u.iter_mut().skip(1) {
            let mut s = 0.0;
            let mut t = 0.5;
            for _ in 0..24 {
                let m = ((i * j) % 179) * k % 179;
                i = j;
                j = k;
                k = m;
                l = (53 * l + 1) % 169;
                if (l * m) % 64 >= 32 {
                    s += t;
                }
                t *= 0.5;
            }
            *slot = s;
        }
        let mut r = RanMars {
            u,
            i97: 97,
            j97: 33,
            c: 362436.0 / 16777216.0,
            cd: 7654321.0 / 16777216.0,
            cm: 16777213.0 / 16777216.0,
            second: None,
        };
        r.uniform();
        Ok(r)
    }

    /// Uniform deviate in [0, 1).
    pub fn uniform(&mut self) -> f64 {
        let mut uni = self.u[self.i97] - self.u[self.j97];
        if uni < 0.0 {
            uni += 1.0;
        }
        self.u[self.i97] = uni;
        self.i97 -= 1;
        if self.i97 == 0 {
            self.i97 = 97;
        }
        self.j97 -= 1;
        if self.j97 == 0 {
            self.j97 = 97;
        }
        self.c -= self.cd;
        if self.c < 0.0 {
            self.c += self.cm;
        }
        uni -= self.c;
        if uni < 0.0 {
            uni += 1.0;
        }
        uni
    }

    /// Gaussian deviate (polar method; the second value of each pair is cached).
    pub fn gaussian(&mut self) -> f64 {
        if let Some(v) = self.second.take() {
            return v;
        }
        let (v2, second) = polar(|| self.uniform());
        self.second = Some(second);
        v2
    }
}

/// Polar Box–Muller shared by both generators: returns (returned value, cached value).
fn polar(mut uniform: impl FnMut() -> f64) -> (f64, f64) {
    loop {
        let v1 = 2.0 * uniform() - 1.0;
        let v2 = 2.0 * uniform() - 1.0;
        let rsq = v1 * v1 + v2 * v2;
        if rsq < 1.0 && rsq != 0.0 {
            let fac = (-2.0 * rsq.ln() / rsq).sqrt();
            return (v2 * fac, v1 * fac);
        }
    }
}

const IA: i32 = 16807;
const IM: i32 = 2147483647;
const AM: f64 = 1.0 / IM as f64;
const IQ: i32 = 127773;
const IR: i32 = 2836;

/// Park–Miller minimal standard generator with Schrage's trick, as LAMMPS's `RanPark`
/// (spec §12.2).
#[derive(Debug, Clone)]
pub struct RanPark {
    seed: i32,
    second: Option<f64>,
}

impl RanPark {
    /// Seeds the generator; LAMMPS requires `seed > 0`.
    pub fn new(seed: i32) -> Result<Self, String> {
        if seed <= 0 {
            return Err("Invalid seed for Park random # generator".to_string());
        }
        Ok(RanPark { seed, second: None })
    }

    /// The current internal state (for tests and restarts).
    pub fn state(&self) -> i32 {
        self.seed
    }

    /// Uniform deviate in (0, 1).
    pub fn uniform(&mut self) -> f64 {
        let k = self.seed / IQ;
        self.seed = IA * (self.seed - k * IQ) - IR * k;
        if self.seed < 0 {
            self.seed += IM;
        }
        AM * self.seed as f64
    }

    /// Gaussian deviate (same polar method as [`RanMars::gaussian`]).
    pub fn gaussian(&mut self) -> f64 {
        if let Some(v) = self.second.take() {
            return v;
        }
        let (v2, second) = polar(|| self.uniform());
        self.second = Some(second);
        v2
    }

    /// Reseeds from a base integer and a coordinate (`velocity ... loop geom`).
    ///
    /// Jenkins one-at-a-time hash over the 4 little-endian bytes of `ibase` and the 24
    /// bytes of `x`, each byte sign-extended as a C `char` (spec §12.2, §15.9); the seed
    /// keeps 27 bits, then 5 draws are discarded and the gaussian cache cleared.
    pub fn reset(&mut self, ibase: i32, x: [f64; 3]) {
        let mut bytes = Vec::with_capacity(28);
        bytes.extend_from_slice(&ibase.to_le_bytes());
        for v in x {
            bytes.extend_from_slice(&v.to_le_bytes());
        }
        let mut h: u32 = 0;
        for b in bytes {
            h = h.wrapping_add(b as i8 as i32 as u32);
            h = h.wrapping_add(h << 10);
            h ^= h >> 6;
        }
        h = h.wrapping_add(h << 3);
        h ^= h >> 11;
        h = h.wrapping_add(h << 15);
        self.seed = (h & 0x7ffffff) as i32;
        if self.seed == 0 {
            self.seed = 1;
        }
        for _ in 0..5 {
            self.uniform();
        }
        self.second = None;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ranmars_seed_range() {
        assert!(RanMars::new(0).is_err());
        assert!(RanMars::new(900_000_001).is_err());
        assert!(RanMars::new(900_000_000).is_ok());
    }

    #[test]
    fn ranmars_first_values() {
        // spec §14
        let mut r = RanMars::new(1).unwrap();
        assert_eq!(r.uniform(), 0.08014267683029175);
        assert_eq!(r.uniform(), 0.17824393510818481);
        assert_eq!(r.uniform(), 0.6610989570617676);
    }
}

/// LAMMPS's `RanMars::select_subset` on one process: marks exactly `ntarget` of `n` items.
/// Passes over an active set (unmarked items when adding, marked ones when removing) flip
/// each item with probability `thresh` = wanted flips / active size (bounded to
/// [0.01, 0.99]); after each pass only the items visited in it form the two active sets.
pub fn select_subset(rng: &mut RanMars, ntarget: i64, n: usize) -> Vec<bool> {
    let mut mark = vec![false; n];
    // linked lists of the two active sets through `next` (-1 ends a list)
    let mut next: Vec<i64> = (1..=n as i64).collect();
    if n > 0 {
        next[n - 1] = -1;
    }
    let mut first: [i64; 2] = [0, -1];
    let mut active: [i64; 2] = [n as i64, 0];
    let mut nmark: i64 = 0;
    if n == 0 {
        first[0] = -1;
    }
    while nmark != ntarget {
        let add = ntarget - nmark > 0;
        let mode = if add { 0 } else { 1 };
        let want = if add {
            ntarget - nmark
        } else {
            nmark - ntarget
        };
        let mut thresh = 1.0 * want as f64 / active[mode] as f64;
        thresh = thresh.max(0.01);
        thresh = thresh.min(0.99);
        let mut newactive = [0i64; 2];
        let mut newfirst = [-1i64; 2];
        let mut newlast = [-1i64; 2];
        let mut index = first[mode];
        let mut nflip = 0;
        let visited = n > 0 && index >= 0;
        while n > 0 && index >= 0 {
            let k = index as usize;
            if rng.uniform() < thresh {
                mark[k] = add;
                nflip += 1;
            }
            index = next[k];
            let which = mark[k] as usize;
            newactive[which] += 1;
            if newfirst[which] < 0 {
                newfirst[which] = k as i64;
            }
            if newlast[which] >= 0 {
                next[newlast[which] as usize] = k as i64;
            }
            newlast[which] = k as i64;
            next[k] = -1;
        }
        if visited {
            active = newactive;
            first = newfirst;
        }
        if add {
            nmark += nflip;
        } else {
            nmark -= nflip;
        }
        if !visited {
            // an empty active set: LAMMPS would loop for ever; callers never ask for more
            // than n items
            break;
        }
    }
    mark
}
