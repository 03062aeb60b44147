//! Does a run qualify for the frozen-bed engine, and with which plain-data actions?
//!
//! A run qualifies when every atom that moves is integrated by one `fix nve/sphere`, every
//! pair it could form with another moving atom (or with an atom that neither moves nor is
//! frozen) is excluded, the atoms it may touch are held by `fix freeze`, and every other fix
//! has a plain form ([`MobileForm`]). The first condition that fails is the reason given in
//! the log; the exact engine then runs.
use crate::engine::forms::MobileForm;
use crate::force::granular::twisting::TwistingLaw;
use crate::force::granular::{rolling::RollingLaw, GranularModel, MAX_HISTORY};
use crate::force::pair::Style;
use crate::lammps::Lammps;
use crate::modify::POST_FORCE;

/// Flat walls one run may have.
pub const NWALL: usize = 2;

/// One post-force action on the moving atoms, in fix definition order.
#[derive(Debug, Clone)]
pub enum Action {
    Gravity {
        bit: u32,
        acc: [f64; 3],
    },
    Viscous {
        bit: u32,
        gamma: Vec<f64>,
    },
    /// Wall `slot` (0-based among the run's walls) of fix index `fix`.
    Wall {
        bit: u32,
        slot: usize,
        fix: usize,
        model: GranularModel,
        dim: usize,
        lo: f64,
        hi: f64,
    },
}

impl Action {
    pub fn bit(&self) -> u32 {
        match self {
            Action::Gravity { bit, .. }
            | Action::Viscous { bit, .. }
            | Action::Wall { bit, .. } => *bit,
        }
    }
}

/// What the engine needs to know about a qualifying run.
#[derive(Debug, Clone)]
pub struct Plan {
    /// Group bit of the integrator (the moving atoms).
    pub mobile_bit: u32,
    pub inertia: f64,
    pub freeze_bit: u32,
    pub actions: Vec<Action>,
    /// Fix indices of the walls, by slot.
    pub walls: Vec<usize>,
    /// Largest radius of a moving and of a frozen atom.
    pub rmax_mobile: f64,
    pub rmax_frozen: f64,
    pub nmobile: usize,
    pub nfrozen: usize,
    /// `fix ID style` of each fix, for the log line.
    pub described: Vec<String>,
}

/// Sub-models whose contact arithmetic is exactly antisymmetric under i↔j with the history
/// transfer of a rebuild (tested in `tests` below): the engine always evaluates a contact
/// with the moving atom as i, the exact engine in whatever order its list has, so only
/// such models give the same bits in both.
fn symmetric(m: &GranularModel, twist_flip: bool) -> Result<(), String> {
    if !matches!(m.rolling, RollingLaw::None) {
        return Err(
            "a rolling model (its history does not change sign with the pair order)".into(),
        );
    }
    match m.twisting {
        TwistingLaw::None => {}
        TwistingLaw::Marshall { .. } if !twist_flip => {}
        TwistingLaw::Marshall { .. } => {
            return Err(
                "-twist-flip (LAMMPS's twist-history sign flip depends on the pair order)".into(),
            )
        }
        TwistingLaw::Sds { .. } => {
            return Err(
                "twisting sds (its history does not change sign with the pair order)".into(),
            )
        }
    }
    Ok(())
}

/// The plan of the run about to start (after `init`), or the reason it does not qualify.
pub fn plan(lmp: &Lammps) -> Result<Plan, String> {
    let Some(pair) = lmp.pair.as_ref() else {
        return Err("no pair style".into());
    };
    match &pair.style {
        Style::Granular => {}
        Style::Classic(name) => return Err(format!("pair style {name} (only granular)")),
        Style::Zero => return Err("pair style zero".into()),
    }
    if pair.hsize > MAX_HISTORY {
        return Err("contact history too long".into());
    }
    let d = &lmp.domain;
    if d.triclinic {
        return Err("triclinic box".into());
    }
    if d.dimension != 3 {
        return Err("2d simulation".into());
    }
    if lmp.neighbor.boxcheck {
        return Err("a fix changes the box".into());
    }
    // the fixes, each through its plain form
    let mut integrator: Option<(u32, f64)> = None;
    let mut freeze: Option<u32> = None;
    let mut actions = vec![];
    let mut walls = vec![];
    let mut described = vec![];
    for (k, f) in lmp.modify.fixes.iter().enumerate() {
        let f = f.borrow();
        let b = f.base();
        described.push(format!("{} {}", b.id, b.style));
        match f.mobile_form(lmp) {
            MobileForm::Integrator { inertia } => {
                if integrator.is_some() {
                    return Err("more than one integrator fix".into());
                }
                integrator = Some((b.groupbit, inertia));
            }
            MobileForm::Freeze => freeze = Some(b.groupbit),
            MobileForm::Gravity { acc } => actions.push(Action::Gravity {
                bit: b.groupbit,
                acc,
            }),
            MobileForm::Viscous { gamma } => actions.push(Action::Viscous {
                bit: b.groupbit,
                gamma,
            }),
            MobileForm::FlatWall { model, dim, lo, hi } => {
                if walls.len() == NWALL {
                    return Err(format!("more than {NWALL} walls"));
                }
                actions.push(Action::Wall {
                    bit: b.groupbit,
                    slot: walls.len(),
                    fix: k,
                    model,
                    dim,
                    lo,
                    hi,
                });
                walls.push(k);
            }
            MobileForm::EndOfStep => {
                if f.mask() & POST_FORCE != 0 {
                    return Err(format!("fix {} ({}) acts on forces", b.id, b.style));
                }
            }
            MobileForm::Unsupported(why) => return Err(why),
        }
    }
    let Some((mobile_bit, inertia)) = integrator else {
        return Err("no nve/sphere integrator".into());
    };
    let Some(freeze_bit) = freeze else {
        return Err("no fix freeze".into());
    };
    // nobody reads what fix freeze measures (the force on the frozen atoms)
    let freeze_id = lmp
        .modify
        .fixes
        .iter()
        .map(|f| f.borrow())
        .find(|f| f.is_freeze())
        .map(|f| f.base().id.clone())
        .unwrap_or_default();
    let thermo_refs = lmp.output.thermo.words.iter().any(|w| {
        let w = w.to_ascii_lowercase();
        w.starts_with(&format!("f_{}", freeze_id.to_ascii_lowercase()))
    });
    if lmp.update.virial_readers.fix_refs.contains(&freeze_id) || thermo_refs {
        return Err(format!("the output of fix {freeze_id} (freeze) is read"));
    }
    for c in &lmp.modify.computes {
        if matches!(c.style(), "pair/local" | "contact/atom") {
            return Err(format!(
                "compute {} ({}) reads the neighbor list",
                c.id(),
                c.style()
            ));
        }
    }
    // the atoms: moving (integrated), frozen, and the others
    let a = &lmp.atom;
    let nlocal = a.nlocal();
    let mut classes: [Vec<(usize, u32)>; 3] = [vec![], vec![], vec![]];
    let (mut rmax_mobile, mut rmax_frozen) = (0.0f64, 0.0f64);
    let (mut nmobile, mut nfrozen) = (0, 0);
    for i in 0..nlocal {
        let (m, t) = (a.mask[i], a.type_[i]);
        let mobile = m & mobile_bit != 0;
        let frozen = m & freeze_bit != 0;
        let c = match (mobile, frozen) {
            (true, true) => return Err("an atom is both integrated and frozen".into()),
            (true, false) => {
                nmobile += 1;
                rmax_mobile = rmax_mobile.max(a.radius[i]);
                0
            }
            (false, true) => {
                nfrozen += 1;
                rmax_frozen = rmax_frozen.max(a.radius[i]);
                1
            }
            (false, false) => 2,
        };
        if !classes[c].contains(&(t, m)) {
            classes[c].push((t, m));
        }
        for act in &actions {
            if m & act.bit() != 0 && !mobile {
                return Err("a force fix acts on atoms that are not integrated".into());
            }
        }
    }
    if nmobile == 0 {
        return Err("no moving atoms".into());
    }
    // which pairs may interact: only moving-frozen
    let nb = &lmp.neighbor;
    let must_exclude = [(0, 0), (0, 2), (2, 2), (1, 2)];
    for (ca, cb) in must_exclude {
        for &(ti, mi) in &classes[ca] {
            for &(tj, mj) in &classes[cb] {
                if !nb.excluded(ti, tj, mi, mj) {
                    let what = match (ca, cb) {
                        (0, 0) => "pairs of moving atoms",
                        (0, 2) | (2, 0) => "pairs of moving and unfrozen resting atoms",
                        _ => "pairs with unfrozen resting atoms",
                    };
                    return Err(format!("{what} are not excluded (types {ti} {tj})"));
                }
            }
        }
    }
    for &(ti, mi) in &classes[0] {
        for &(tj, mj) in &classes[1] {
            if nb.excluded(ti, tj, mi, mj) {
                continue;
            }
            let m = pair
                .model(ti, tj)
                .ok_or_else(|| format!("no contact model for types {ti} {tj}"))?;
            symmetric(m, lmp.compat_twist_flip)?;
        }
    }
    // one image of a frozen atom within reach of a moving one
    let reach = rmax_mobile + rmax_frozen + lmp.neighbor.skin;
    for k in 0..3 {
        if d.periodic[k] && d.prd[k] <= 4.0 * reach {
            return Err("periodic box too small for the contact reach".into());
        }
    }
    Ok(Plan {
        mobile_bit,
        inertia,
        freeze_bit,
        actions,
        walls,
        rmax_mobile,
        rmax_frozen,
        nmobile,
        nfrozen,
        described,
    })
}

#[cfg(test)]
mod tests {
    //! The engine's premise: for the whitelisted sub-models, evaluating a contact as (j, i)
    //! with the history a rebuild would hand over gives exactly the negated force, the same
    //! torque on each atom and the transferred history.
    use crate::force::granular::{
        compute_contact, parse_pair_coeff, ContactInput, ContactKind, GranularModel,
    };

    fn model(words: &str) -> GranularModel {
        let w: Vec<&str> = words.split_whitespace().collect();
        parse_pair_coeff(&w)
            .unwrap()
            .derive(ContactKind::Pair)
            .unwrap()
    }

    fn check(m: &GranularModel) {
        let hs = m.history_size();
        let transfer = m.history_transfer_factors();
        let mut seed = 12345u64;
        let mut rnd = || {
            seed = seed
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            ((seed >> 11) as f64 / (1u64 << 53) as f64) - 0.5
        };
        for _ in 0..200 {
            let ri = 2e-4 * (1.0 + rnd());
            let rj = 2e-3 * (1.0 + 0.2 * rnd());
            let dir = [rnd(), rnd(), rnd()];
            let len = (dir[0] * dir[0] + dir[1] * dir[1] + dir[2] * dir[2]).sqrt();
            let r = (ri + rj) * (1.0 - 0.01 * (0.5 + rnd()));
            let dx = [dir[0] / len * r, dir[1] / len * r, dir[2] / len * r];
            let vi = [rnd(), rnd(), rnd()];
            let vj = [0.1 * rnd(), 0.0, 0.1 * rnd()];
            let wi = [100.0 * rnd(), 100.0 * rnd(), 100.0 * rnd()];
            let wj = [10.0 * rnd(), 0.0, 0.0];
            let mut hi: Vec<f64> = (0..hs).map(|_| 1e-6 * rnd()).collect();
            let mut hj: Vec<f64> = hi.iter().zip(&transfer).map(|(h, t)| h * t).collect();
            for hu in [true, false] {
                let a = ContactInput {
                    dx,
                    vi,
                    vj,
                    omegai: wi,
                    omegaj: wj,
                    ri,
                    rj,
                    meff: 1e-7,
                    dt: 2e-7,
                    history_update: hu,
                };
                let b = ContactInput {
                    dx: [-dx[0], -dx[1], -dx[2]],
                    vi: vj,
                    vj: vi,
                    omegai: wj,
                    omegaj: wi,
                    ri: rj,
                    rj: ri,
                    ..a
                };
                let oa = compute_contact(m, &a, &mut hi).unwrap();
                let ob = compute_contact(m, &b, &mut hj).unwrap();
                for k in 0..3 {
                    assert_eq!(oa.f[k].to_bits(), (-ob.f[k]).to_bits(), "force");
                    assert_eq!(
                        oa.torque_i[k].to_bits(),
                        ob.torque_j[k].to_bits(),
                        "torque i"
                    );
                    assert_eq!(
                        oa.torque_j[k].to_bits(),
                        ob.torque_i[k].to_bits(),
                        "torque j"
                    );
                }
                for k in 0..hs {
                    assert_eq!(
                        (hi[k] * transfer[k]).to_bits(),
                        hj[k].to_bits(),
                        "history slot {k}"
                    );
                }
            }
        }
    }

    #[test]
    fn whitelisted_models_are_antisymmetric() {
        for w in [
            "hertz/material 7e7 0.5 0.3 damping coeff_restitution tangential mindlin NULL 1.0 0.3 twisting marshall synchronized_verlet",
            "hertz/material 7e7 0.5 0.3 damping coeff_restitution tangential mindlin NULL 1.0 0.3 twisting marshall",
            "hertz/material 7e7 0.3 0.3 damping coeff_restitution tangential mindlin NULL 1.0 0.0 synchronized_verlet",
            "hertz/material 7e7 0.5 0.3 damping tsuji tangential mindlin_rescale NULL 1.0 0.3",
            "hertz/material 7e7 0.5 0.3 damping viscoelastic tangential mindlin/force NULL 1.0 0.3",
            "hertz 1e5 20 tangential linear_history 1e4 0.5 0.4",
            "hooke 1e5 20 tangential linear_nohistory 0.5 0.4 limit_damping",
        ] {
            check(&model(w));
        }
    }
}
