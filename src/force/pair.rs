//! Pair styles: `granular`, the classic `gran/hooke`, `gran/hooke/history`,
//! `gran/hertz/history`, and `zero`. Parsing of `pair_style`/`pair_coeff`, init-time mixing
//! and cutoffs (LAMMPS `init_one`), and the force loop over the neighbor list.
use crate::error::Result;
use crate::force::granular::{
    self, ClassicPair, ContactInput, ContactKind, GranularModel, ModelSpec,
};
use crate::lammps::Lammps;
use crate::{args, bail, err};

#[derive(Debug, Clone, PartialEq)]
pub enum Style {
    Granular,
    /// `gran/hooke` etc.: one model for all type pairs, given on the pair_style line.
    Classic(String),
    Zero,
}

#[derive(Debug, Clone)]
pub struct Pair {
    pub style: Style,
    pub style_name: String,
    pub global_cutoff: Option<f64>,
    pub ntypes: usize,
    /// Explicit `pair_coeff` specs, indexed [i][j] with i <= j (1-based, (n+1)^2 table).
    pub spec: Vec<Option<ModelSpec>>,
    /// Zero style: which pairs were set.
    pub set: Vec<bool>,
    /// Derived models for every ordered type pair (filled at init).
    pub models: Vec<Option<GranularModel>>,
    pub hsize: usize,
    pub transfer: Vec<f64>,
    pub freeze_bit: u32,
    pub virial: [f64; 6],
    /// Per-atom virial (LAMMPS `vatom`: ½ of each contact's dx⊗F on both atoms, ghosts
    /// after the local atoms), tallied while a `compute stress/atom` exists, and its step.
    pub vatom: Vec<[f64; 6]>,
    pub vatom_step: i64,
    /// Per-type-pair cutoffs from init (for the master neighbor cutoff).
    pub cut: Vec<f64>,
    /// Classic styles: LAMMPS's own kernel parameters (`models` then only give the
    /// history layout).
    pub classic: Option<ClassicPair>,
    /// Per-pair scratch of the force loop.
    pub scratch: Scratch,
    /// The one model of a classic `gran/*` style (every type pair uses it).
    pub classic_spec: Option<ModelSpec>,
}

impl Pair {
    fn idx(&self, i: usize, j: usize) -> usize {
        i * (self.ntypes + 1) + j
    }

    pub fn history_size(&self) -> usize {
        self.hsize
    }

    pub fn transfer_factors(&self) -> Vec<f64> {
        self.transfer.clone()
    }

    fn fill_classic(&mut self) {
        let n = self.ntypes;
        if let Some(spec) = self.classic_spec {
            for i in 1..=n {
                for j in i..=n {
                    self.spec[i * (n + 1) + j] = Some(spec);
                }
            }
        }
    }

    /// Size the tables for `ntypes` atom types: a pair style may be defined before the box
    /// (LAMMPS allows it); its coefficients can only be given once the box exists.
    pub fn fit_to_ntypes(&mut self, ntypes: usize) -> Result<()> {
        if self.ntypes == ntypes {
            return Ok(());
        }
        let explicit = self.classic_spec.is_none()
            && (self.set.iter().any(|&s| s) || self.spec.iter().any(|s| s.is_some()));
        if explicit {
            bail!(
                "pair_style {} has coefficients for {} atom types but the box has {}",
                self.style_name,
                self.ntypes,
                ntypes
            );
        }
        let n2 = table_len(ntypes)?;
        self.ntypes = ntypes;
        self.spec = vec![None; n2];
        self.set = vec![false; n2];
        self.models = vec![None; n2];
        self.cut = vec![0.0; n2];
        self.fill_classic();
        Ok(())
    }

    pub fn model(&self, i: usize, j: usize) -> Option<&GranularModel> {
        self.models[self.idx(i, j)].as_ref()
    }
}

/// Entries of the per-type-pair tables, refused (as LAMMPS's memory->create fails) when
/// they would take more than 4 GiB: 100,000 atom types would ask for terabytes.
fn table_len(ntypes: usize) -> Result<usize> {
    let n2 = (ntypes as f64 + 1.0) * (ntypes as f64 + 1.0);
    let per = (std::mem::size_of::<Option<ModelSpec>>()
        + std::mem::size_of::<bool>()
        + std::mem::size_of::<Option<GranularModel>>()
        + std::mem::size_of::<f64>()) as f64;
    if n2 * per > (1u64 << 32) as f64 {
        bail!(
            "Failed to allocate {:.0} bytes for array pair:coefficients",
            n2 * per
        );
    }
    Ok(n2 as usize)
}

/// The pair styles [`pair_style`] knows (for `-help` and "Did you mean").
pub const STYLES: &[&str] = &[
    "granular",
    "gran/hertz/history",
    "gran/hooke",
    "gran/hooke/history",
    "zero",
];

/// `pair_style STYLE args`.
pub fn pair_style(lmp: &mut Lammps, words: &[String]) -> Result<()> {
    if words.is_empty() {
        bail!("Illegal pair_style command");
    }
    // LAMMPS allows pair_style before the box; coefficients need the box (ntypes).
    let name = words[0].as_str();
    let ntypes = lmp.atom.ntypes;
    let n2 = table_len(ntypes)?;
    let mut p = Pair {
        style: Style::Granular,
        style_name: name.to_string(),
        global_cutoff: None,
        ntypes,
        spec: vec![None; n2],
        set: vec![false; n2],
        models: vec![None; n2],
        hsize: 0,
        transfer: vec![],
        freeze_bit: 0,
        virial: [0.0; 6],
        vatom: vec![],
        vatom_step: -1,
        cut: vec![0.0; n2],
        classic: None,
        scratch: Scratch::default(),
        classic_spec: None,
    };
    match name {
        "granular" => {
            if words.len() > 2 {
                bail!("Illegal pair_style command");
            }
            if words.len() == 2 {
                p.global_cutoff = Some(args::numeric(&words[1])?);
            }
            // A new pair_style of the same style keeps coefficients in LAMMPS.
            if let Some(old) = &lmp.pair {
                if old.style == Style::Granular && old.ntypes == ntypes {
                    p.spec = old.spec.clone();
                }
            }
        }
        "gran/hooke" | "gran/hooke/history" | "gran/hertz/history" => {
            let rest: Vec<&str> = words[1..].iter().map(|s| s.as_str()).collect();
            p.classic = Some(ClassicPair::parse(name, &rest).map_err(|e| err!("{}", e))?);
            let spec = granular::classic_model(name, &rest).map_err(|e| err!("{}", e))?;
            p.style = Style::Classic(name.to_string());
            p.classic_spec = Some(spec);
            p.fill_classic();
        }
        "zero" => {
            if words.len() < 2 {
                bail!("Illegal pair_style command");
            }
            p.style = Style::Zero;
            p.global_cutoff = Some(args::numeric(&words[1])?);
        }
        _ => return Err(err!("Unrecognized pair style '{}'", name).suggest(name, STYLES.to_vec())),
    }
    lmp.pair = Some(p);
    Ok(())
}

/// `pair_coeff I J args`.
pub fn pair_coeff(lmp: &mut Lammps, words: &[String]) -> Result<()> {
    if !lmp.domain.box_exist {
        bail!("Pair_coeff command before simulation box is defined");
    }
    let ntypes = lmp.atom.ntypes;
    let p = lmp
        .pair
        .as_mut()
        .ok_or_else(|| err!("Pair_coeff command without a pair style"))?;
    if p.ntypes != ntypes {
        // LAMMPS allows pair_style before the box; lmp-rs sizes its tables at pair_style
        bail!(
            "lmp-rs needs pair_style after the simulation box is defined (create_box or read_data)"
        );
    }
    if words.len() < 2 {
        bail!("Incorrect args for pair coefficients");
    }
    // LAMMPS Input::pair_coeff: two plain numbers I > J are swapped (no wildcards)
    let plain = |w: &str| !w.is_empty() && w.bytes().all(|b| b.is_ascii_digit());
    let (wi, wj) = match (words[0].parse::<i64>(), words[1].parse::<i64>()) {
        (Ok(a), Ok(b)) if plain(&words[0]) && plain(&words[1]) && a > b => (&words[1], &words[0]),
        _ => (&words[0], &words[1]),
    };
    let (ilo, ihi) = args::bounds(wi, 1, ntypes as i64)?;
    let (jlo, jhi) = args::bounds(wj, 1, ntypes as i64)?;
    let rest: Vec<&str> = words[2..].iter().map(|s| s.as_str()).collect();
    let spec = match &p.style {
        Style::Granular => Some(granular::parse_pair_coeff(&rest).map_err(|e| err!("{}", e))?),
        Style::Classic(_) => {
            if !rest.is_empty() {
                bail!("Incorrect args for pair coefficients");
            }
            None
        }
        Style::Zero => {
            if rest.len() > 1 {
                bail!("Incorrect args for pair coefficients");
            }
            None
        }
    };
    let mut count = 0;
    for i in ilo..=ihi {
        for j in jlo.max(i)..=jhi {
            let k = p.idx(i as usize, j as usize);
            if let Some(s) = spec {
                p.spec[k] = Some(s);
            }
            p.set[k] = true;
            count += 1;
        }
    }
    if count == 0 {
        bail!("Incorrect args for pair coefficients");
    }
    Ok(())
}

/// One type pair's neighbor cutoff as LAMMPS `Neighbor::init` forms it from the pair's
/// `cutsq = cut*cut`: `sqrt(cutsq) + skin`, no skin for a zero cutoff.
fn neigh_cutoff(cut: f64, skin: f64) -> f64 {
    let c = (cut * cut).sqrt();
    if c > 0.0 {
        c + skin
    } else {
        c
    }
}

/// Init-time work (LAMMPS `Pair::init` / `init_one`): mixing, derivation, history layout,
/// and the per-type cutoffs that set the master neighbor cutoff.
pub fn init(lmp: &mut Lammps) -> Result<()> {
    let freeze_bit = {
        let mut bit = 0;
        let mut n = 0;
        for f in &lmp.modify.fixes {
            let b = f.borrow();
            if b.is_freeze() {
                bit = b.base().groupbit;
                n += 1;
            }
        }
        if n > 1 {
            bail!("Only one fix freeze command at a time allowed");
        }
        bit
    };
    let skin = lmp.neighbor.skin;
    let ntypes_now = lmp.atom.ntypes;
    let lmp_twist_flip = lmp.compat_twist_flip;
    let sphere = lmp.atom.has_attr("radius");
    let Some(p) = lmp.pair.as_mut() else {
        lmp.neighbor.cutneighmax = 0.0;
        return Ok(());
    };
    if !sphere {
        match p.style {
            Style::Granular => bail!("Pair granular requires atom attributes radius, rmass, omega"),
            Style::Classic(_) => {
                bail!("Pair gran/h* requires atom attributes radius, rmass, omega")
            }
            Style::Zero => {}
        }
    }
    let nt = p.ntypes;
    if nt != ntypes_now {
        bail!(
            "lmp-rs needs pair_style after the simulation box is defined (create_box or read_data)"
        );
    }
    p.freeze_bit = freeze_bit;
    if p.style == Style::Zero {
        for i in 1..=nt {
            for j in i..=nt {
                if !p.set[p.idx(i, j)] && !(p.set[p.idx(i, i)] && p.set[p.idx(j, j)]) {
                    bail!("All pair coeffs are not set");
                }
            }
        }
        let cutmax = p.global_cutoff.unwrap_or(0.0);
        lmp.console.println(&format!(
            "Generated 0 of {} mixed pair_coeff terms from geometric mixing rule",
            nt * (nt - 1) / 2
        ));
        lmp.neighbor.cutneighmax = neigh_cutoff(cutmax, skin);
        let c = neigh_cutoff(cutmax, skin);
        lmp.neighbor.cutneighsq = vec![c * c; (nt + 1) * (nt + 1)];
        lmp.neighbor.finitecut = false;
        return Ok(());
    }
    if !lmp.comm.ghost_velocity {
        bail!("Pair granular requires ghost atoms store velocity");
    }
    let mut cutneighmax: f64 = 0.0;
    let mut cutneighsq = vec![0.0; (nt + 1) * (nt + 1)];
    let mut nmixed = 0;
    let mut hsize = 0;
    let mut transfer = vec![];
    // per-type maximum radii, dynamic and frozen (LAMMPS init_style)
    let mut maxrad_dyn = vec![0.0f64; nt + 1];
    let mut maxrad_frz = vec![0.0f64; nt + 1];
    // fix pour's largest radius counts for the type it inserts (LAMMPS extract("radius"))
    for f in &lmp.modify.fixes {
        let f = f.borrow();
        for (t, r) in maxrad_dyn.iter_mut().enumerate() {
            let maxrad = f.extract_radius(t);
            if maxrad > 0.0 {
                *r = maxrad;
            }
        }
    }
    for i in 0..lmp.atom.nlocal() {
        let t = lmp.atom.type_[i];
        if lmp.atom.mask[i] & freeze_bit != 0 {
            maxrad_frz[t] = maxrad_frz[t].max(lmp.atom.radius[i]);
        } else {
            maxrad_dyn[t] = maxrad_dyn[t].max(lmp.atom.radius[i]);
        }
    }
    for i in 1..=nt {
        for j in i..=nt {
            let k = p.idx(i, j);
            let spec = match p.spec[k] {
                Some(s) => s,
                None => {
                    let (a, b) = (p.spec[p.idx(i, i)], p.spec[p.idx(j, j)]);
                    match (a, b) {
                        (Some(a), Some(b)) => {
                            nmixed += 1;
                            granular::mix(&a, &b).map_err(|e| err!("{}", e))?
                        }
                        _ => bail!("All pair coeffs are not set"),
                    }
                }
            };
            let m = spec.derive(ContactKind::Pair).map_err(|e| err!("{}", e))?;
            if m.history_size() > hsize {
                hsize = m.history_size();
                // +1 on the twist slot: it is symmetric under i<->j. LAMMPS negates it, a
                // defect (spec granular.md §7.3) reproduced only with `-twist-flip`.
                transfer = if lmp_twist_flip {
                    m.history_transfer_factors_lammps()
                } else {
                    m.history_transfer_factors()
                };
            }
            // LAMMPS init_one (spec neighbor.md §5.2): the explicit cutoff, else the largest
            // dynamic-dynamic or dynamic-frozen sum of the two types' maximum radii (never
            // frozen-frozen), else, when neither combination has radius data, the largest
            // diameter of any type.
            let known = (maxrad_dyn[i] > 0.0 && maxrad_dyn[j] > 0.0)
                || (maxrad_dyn[i] > 0.0 && maxrad_frz[j] > 0.0)
                || (maxrad_frz[i] > 0.0 && maxrad_dyn[j] > 0.0);
            let cut = if let Some(c) = spec.cutoff {
                c
            } else if let Some(c) = p.global_cutoff {
                c
            } else if known {
                (maxrad_dyn[i] + maxrad_dyn[j])
                    .max(maxrad_frz[i] + maxrad_dyn[j])
                    .max(maxrad_dyn[i] + maxrad_frz[j])
            } else {
                let mut c: f64 = 0.0;
                for t in 1..=nt {
                    c = c.max(2.0 * maxrad_dyn[t]).max(2.0 * maxrad_frz[t]);
                }
                c
            };
            let kji = p.idx(j, i);
            p.models[k] = Some(m);
            p.models[kji] = Some(m);
            p.cut[k] = cut;
            p.cut[kji] = cut;
            let cn = neigh_cutoff(cut, skin);
            cutneighmax = cutneighmax.max(cn);
            cutneighsq[i * (nt + 1) + j] = cn * cn;
            cutneighsq[j * (nt + 1) + i] = cn * cn;
        }
    }
    p.hsize = hsize;
    p.transfer = transfer;
    lmp.console.println(&format!(
        "Generated {} of {} mixed pair_coeff terms from geometric mixing rule",
        nmixed,
        nt * (nt - 1) / 2
    ));
    lmp.neighbor.cutneighmax = cutneighmax;
    lmp.neighbor.cutneighsq = cutneighsq;
    lmp.neighbor.finitecut = true;
    // A changed history layout invalidates stored history.
    if lmp.neighbor.list.hsize != hsize {
        lmp.neighbor.list = Default::default();
    }
    Ok(())
}

/// The force loop (LAMMPS `PairGranular::compute` + the reverse communication that
/// follows it). Pairs are visited in list order; forces on ghost partners are summed per
/// ghost and then added to their atoms last swap first, so every atom's force is the same
/// sequence of additions as in LAMMPS. `history_update` is false during setup (spec §2).
/// The global virial is tallied when `lmp.update.vflag` is set (else `virial` keeps the
/// value of the step `lmp.update.vflag_global`).
pub fn compute(lmp: &mut Lammps, history_update: bool) -> Result<()> {
    let Some(p) = lmp.pair.as_mut() else {
        return Ok(());
    };
    let vflag = lmp.update.vflag;
    if vflag {
        p.virial = [0.0; 6];
        lmp.update.vflag_global = lmp.update.ntimestep;
    }
    // the per-atom virial, on every step while a compute stress/atom may read it
    let vatom_on = lmp
        .modify
        .computes
        .iter()
        .any(|c| c.style() == "stress/atom");
    if vatom_on {
        p.vatom.clear();
        p.vatom_step = lmp.update.ntimestep;
    }
    if p.style == Style::Zero {
        if vatom_on {
            p.vatom.resize(lmp.atom.nlocal(), [0.0; 6]);
        }
        return Ok(());
    }
    let dt = lmp.update.dt;
    let atom = &mut lmp.atom;
    let nlocal = atom.nlocal();
    let nb = &mut lmp.neighbor;
    if !nb.list.fits(nlocal) || (nb.ghosts.nghost() > 0 && nb.ghosts.nlocal != nlocal) {
        bail!("Pair compute with an out-of-date neighbor list");
    }
    let list = &mut nb.list;
    let gh = &mut nb.ghosts;
    // forward communication: ghost positions follow their atoms
    if gh.nlocal == nlocal {
        gh.forward(&atom.x);
    }
    // fix deform remap v: ghost images carry the box's shear velocity. compute pair/local
    // evaluates contacts at output time, after final_integrate, with the ghost velocities
    // of this step's forward communication (LAMMPS keeps them in the ghost atoms): keep
    // a copy for it.
    let d = &lmp.domain;
    let keep_v = lmp
        .modify
        .computes
        .iter()
        .any(|c| c.style() == "pair/local");
    if (d.deform_vremap || keep_v) && gh.nlocal == nlocal {
        let rate = if d.deform_vremap { d.h_rate } else { [0.0; 6] };
        gh.forward_vel(&atom.v, &atom.mask, d.deform_groupbit, &rate, d.triclinic);
    } else {
        gh.v.clear();
    }
    gh.omega.clear();
    if keep_v && gh.nlocal == nlocal {
        gh.omega
            .extend(gh.owner.iter().map(|&o| atom.omega[o as usize]));
    }
    let ng = gh.nghost();
    // ghost force buffers: all zero between steps (only written entries are cleared)
    if gh.f.len() != ng {
        gh.f.clear();
        gh.f.resize(ng, [0.0; 3]);
        gh.torque.clear();
        gh.torque.resize(ng, [0.0; 3]);
        gh.dirty.clear();
        gh.dirty.resize(ng, false);
        gh.dirty_list.clear();
    }
    let newton = list.newton;
    let hs = list.hsize;
    let fb = p.freeze_bit;
    let nt1 = p.ntypes + 1;
    // Serial (the usual case): one pass over the list, each touching pair's force and torques
    // summed in list order — LAMMPS's order. Parallel (large lists): phase 1 evaluates every
    // pair's contact in blocks of atoms (each pair owns its history record and output slot),
    // phase 2 sums them in the same list order; results are bitwise the same either way.
    let npairs = list.pairs.len();
    let mut vir = [0.0; 6];
    let mut vatom = std::mem::take(&mut p.vatom);
    if vatom_on {
        vatom.resize(nlocal + ng, [0.0; 6]);
    }
    let ctx = Phase1 {
        x: &atom.x,
        v: &atom.v,
        omega: &atom.omega,
        radius: &atom.radius,
        rmass: &atom.rmass,
        mask: &atom.mask,
        type_: &atom.type_,
        gx: &gh.x,
        gowner: &gh.owner,
        gv: &gh.v,
        nlocal,
        firstneigh: &list.firstneigh,
        pairs: &list.pairs,
        hs,
        fb,
        nt1,
        models: &p.models,
        classic: p.classic.as_ref(),
        dt,
        history_update,
    };
    let mut acc = Accumulate {
        f: &mut atom.f,
        torque: &mut atom.torque,
        gf: &mut gh.f,
        gtorque: &mut gh.torque,
        gdirty: &mut gh.dirty,
        gdirty_list: &mut gh.dirty_list,
        nlocal,
        newton,
        vflag,
        vir: &mut vir,
        vatom: if vatom_on { Some(&mut vatom) } else { None },
    };
    let nthreads = rayon::current_num_threads().max(1);
    if nthreads == 1 || npairs < parallel_min_pairs() {
        ctx.run(
            0,
            nlocal,
            &mut list.history,
            &mut list.touch,
            &mut |_, i, j, dx, o| acc.add(i, j, dx, o.f, o.torque_i, o.torque_j),
        );
    } else {
        let scratch = &mut p.scratch;
        scratch.out.resize(npairs, PairOut::default());
        scratch.state.clear();
        scratch.state.resize(npairs, 0);
        // split at atom boundaries into blocks of about equal pair counts
        let mut bounds = vec![0usize];
        for t in 1..nthreads {
            let target = npairs * t / nthreads;
            let last = *bounds.last().expect("starts with 0");
            let mut a = last;
            while a < nlocal && (list.firstneigh[a] as usize) < target {
                a += 1;
            }
            bounds.push(a);
        }
        bounds.push(nlocal);
        scratch.threads_used = scratch.threads_used.max(bounds.len() - 1);
        {
            let mut hist: &mut [f64] = &mut list.history;
            let mut touch: &mut [bool] = &mut list.touch;
            let mut out: &mut [PairOut] = &mut scratch.out;
            let mut state: &mut [u8] = &mut scratch.state;
            let ctx = &ctx;
            rayon::scope(|sc| {
                for w in bounds.windows(2) {
                    let (a0, a1) = (w[0], w[1]);
                    let n = (list.firstneigh[a1] - list.firstneigh[a0]) as usize;
                    let (h, hr) = std::mem::take(&mut hist).split_at_mut(n * hs);
                    let (tc, tr) = std::mem::take(&mut touch).split_at_mut(n);
                    let (o, or) = std::mem::take(&mut out).split_at_mut(n);
                    let (st, sr) = std::mem::take(&mut state).split_at_mut(n);
                    hist = hr;
                    touch = tr;
                    out = or;
                    state = sr;
                    sc.spawn(move |_| {
                        ctx.run(a0, a1, h, tc, &mut |kl, _, _, dx, c| {
                            o[kl] = PairOut {
                                f: c.f,
                                ti: c.torque_i,
                                tj: c.torque_j,
                                dx,
                            };
                            st[kl] = 1;
                        })
                    });
                }
            });
        }
        for i in 0..nlocal {
            for k in list.range(i) {
                if scratch.state[k] != 0 {
                    let o = &scratch.out[k];
                    acc.add(i, list.pairs[k] as usize, o.dx, o.f, o.ti, o.tj);
                }
            }
        }
    }
    if newton && ng > 0 {
        gh.reverse_dirty(&mut atom.f, &mut atom.torque);
    }
    if vflag {
        p.virial = vir;
    }
    p.vatom = vatom;
    Ok(())
}

/// Below this many pairs the contact phase runs on the calling thread (65536; the environment
/// variable `LMP_RS_PARALLEL_MIN_PAIRS` overrides it, so tests can exercise the parallel path
/// on small systems).
fn parallel_min_pairs() -> usize {
    static MIN: std::sync::OnceLock<usize> = std::sync::OnceLock::new();
    *MIN.get_or_init(|| {
        std::env::var("LMP_RS_PARALLEL_MIN_PAIRS")
            .ok()
            .and_then(|v| v.parse().ok())
            .unwrap_or(65536)
    })
}

/// One touching pair's contribution, from phase 1 of [`compute`].
#[derive(Debug, Clone, Copy, Default)]
pub struct PairOut {
    f: [f64; 3],
    ti: [f64; 3],
    tj: [f64; 3],
    dx: [f64; 3],
}

/// Per-pair scratch reused between steps.
#[derive(Debug, Clone, Default)]
pub struct Scratch {
    /// Most threads one force computation used since the last run summary took it
    /// (`threads_used`): the OpenMP-threads figure of `N MPI tasks x M OpenMP threads`.
    pub threads_used: usize,
    out: Vec<PairOut>,
    /// 1: the pair touched and `out` holds its contribution; 0: no contribution.
    state: Vec<u8>,
}

/// Read-only inputs of phase 1.
struct Phase1<'a> {
    x: &'a [[f64; 3]],
    v: &'a [[f64; 3]],
    omega: &'a [[f64; 3]],
    radius: &'a [f64],
    rmass: &'a [f64],
    mask: &'a [u32],
    type_: &'a [usize],
    gx: &'a [[f64; 3]],
    gowner: &'a [u32],
    /// Ghost velocities when they differ from their owners' (fix deform remap v), else empty.
    gv: &'a [[f64; 3]],
    nlocal: usize,
    firstneigh: &'a [u32],
    pairs: &'a [u32],
    hs: usize,
    fb: u32,
    nt1: usize,
    models: &'a [Option<GranularModel>],
    classic: Option<&'a ClassicPair>,
    dt: f64,
    history_update: bool,
}

impl Phase1<'_> {
    /// Contacts of the pairs of atoms a0..a1 (the slices start at pair firstneigh[a0]);
    /// `sink(kl, i, j, dx, out)` receives each touching pair in list order.
    fn run<S: FnMut(usize, usize, usize, [f64; 3], &granular::ContactOutput)>(
        &self,
        a0: usize,
        a1: usize,
        hist: &mut [f64],
        touch: &mut [bool],
        sink: &mut S,
    ) {
        let nlocal = self.nlocal;
        let hs = self.hs;
        let base = self.firstneigh[a0] as usize;
        let x = &self.x[..nlocal];
        for (i, w) in (a0..a1).zip(self.firstneigh[a0..a1 + 1].windows(2)) {
            let (k0, k1) = (w[0] as usize, w[1] as usize);
            if k0 >= k1 {
                // no neighbors (most frozen atoms, and every excluded one)
                continue;
            }
            let xi = x[i];
            let ri = self.radius[i];
            let ti = self.type_[i];
            // i's slices of the list and its touch flags: no index tests in the loop
            let touch_i = &mut touch[k0 - base..k1 - base];
            for (kk, (&j, touched)) in self.pairs[k0..k1].iter().zip(touch_i).enumerate() {
                let kl = k0 - base + kk;
                let j = j as usize;
                let (xj, jo) = if j < nlocal {
                    (x[j], j)
                } else {
                    (self.gx[j - nlocal], self.gowner[j - nlocal] as usize)
                };
                let dx = [xi[0] - xj[0], xi[1] - xj[1], xi[2] - xj[2]];
                let rj = self.radius[jo];
                let rsq = dx[0] * dx[0] + dx[1] * dx[1] + dx[2] * dx[2];
                let radsum = ri + rj;
                if rsq >= radsum * radsum {
                    if *touched {
                        hist[kl * hs..(kl + 1) * hs]
                            .iter_mut()
                            .for_each(|v| *v = 0.0);
                        *touched = false;
                    }
                    continue;
                }
                let m = self.models[ti * self.nt1 + self.type_[jo]]
                    .as_ref()
                    .expect("models derived at init");
                let mi = self.rmass[i];
                let mj = self.rmass[jo];
                let mut meff = mi * mj / (mi + mj);
                if self.mask[i] & self.fb != 0 {
                    meff = mj;
                }
                if self.mask[jo] & self.fb != 0 {
                    meff = mi;
                }
                let inp = ContactInput {
                    dx,
                    vi: self.v[i],
                    vj: if j >= nlocal && !self.gv.is_empty() {
                        self.gv[j - nlocal]
                    } else {
                        self.v[jo]
                    },
                    omegai: self.omega[i],
                    omegaj: self.omega[jo],
                    ri,
                    rj,
                    meff,
                    dt: self.dt,
                    history_update: self.history_update,
                };
                let msize = m.history_size();
                let h = &mut hist[kl * hs..kl * hs + msize];
                let o = granular::pair_contact(m, self.classic, &inp, h);
                *touched = true;
                if let Some(o) = &o {
                    sink(kl, i, j, dx, o);
                }
            }
        }
    }
}

/// Sums one touching pair's force and torques into atoms and ghosts, and its virial, exactly
/// as LAMMPS's pair loop does (f[i] += F, f[j] -= F, ghosts summed back later).
struct Accumulate<'a> {
    f: &'a mut [[f64; 3]],
    torque: &'a mut [[f64; 3]],
    gf: &'a mut [[f64; 3]],
    gtorque: &'a mut [[f64; 3]],
    gdirty: &'a mut [bool],
    gdirty_list: &'a mut Vec<u32>,
    nlocal: usize,
    newton: bool,
    /// Tally the virial (LAMMPS `vflag_global`).
    vflag: bool,
    vir: &'a mut [f64; 6],
    /// Tally the per-atom virial (LAMMPS `vflag_atom`).
    vatom: Option<&'a mut Vec<[f64; 6]>>,
}

impl Accumulate<'_> {
    #[inline]
    fn add(&mut self, i: usize, j: usize, dx: [f64; 3], f: [f64; 3], ti: [f64; 3], tj: [f64; 3]) {
        for d in 0..3 {
            self.f[i][d] += f[d];
            self.torque[i][d] += ti[d];
        }
        if j < self.nlocal {
            for d in 0..3 {
                self.f[j][d] -= f[d];
                self.torque[j][d] += tj[d];
            }
        } else if self.newton {
            let g = j - self.nlocal;
            for d in 0..3 {
                self.gf[g][d] -= f[d];
                self.gtorque[g][d] += tj[d];
            }
            if !self.gdirty[g] {
                self.gdirty[g] = true;
                self.gdirty_list.push(g as u32);
            }
        }
        if let Some(va) = self.vatom.as_deref_mut() {
            // LAMMPS ev_tally_xyz: half of dx⊗F on each atom (a ghost's half goes to its
            // atom through compute stress/atom's reverse communication, with newton on)
            let v = crate::physics::virial_terms(dx, f);
            for n in 0..6 {
                va[i][n] += 0.5 * v[n];
            }
            if self.newton || j < self.nlocal {
                for n in 0..6 {
                    va[j][n] += 0.5 * v[n];
                }
            }
        }
        if !self.vflag {
            return;
        }
        // LAMMPS ev_tally_xyz: half a ghost pair's virial per side with newton off
        let v = crate::physics::virial_terms(dx, f);
        if self.newton {
            for n in 0..6 {
                self.vir[n] += v[n];
            }
        } else {
            for n in 0..6 {
                self.vir[n] += 0.5 * v[n];
            }
            if j < self.nlocal {
                for n in 0..6 {
                    self.vir[n] += 0.5 * v[n];
                }
            }
        }
    }
}
