//! Does a run qualify for the frozen-bed engine, and with which plain-data actions?
//!
//! A run qualifies when every atom that moves is integrated by one `fix nve/sphere`, every
//! pair it could form with another moving atom (or with an atom that neither moves nor is
//! frozen) is excluded, the atoms it may touch are held by `fix freeze`, and every other fix
//! has a plain form ([`MobileForm`]). The first condition that fails is the reason given in
//! the log; the exact engine then runs.
use crate::engine::forms::MobileForm;
use crate::force::granular::{GranularModel, MAX_HISTORY};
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

/// Whether the run has the frozen-bed shape: one `fix nve/sphere`, a `fix freeze`, and every
/// pair of integrated atoms excluded. Only then does the log say why the engine is not used
/// (other runs' logs stay LAMMPS's own).
pub fn shaped(lmp: &Lammps) -> bool {
    let mut integ = vec![];
    let mut freeze = false;
    for f in &lmp.modify.fixes {
        let f = f.borrow();
        if f.is_freeze() {
            freeze = true;
        }
        if let MobileForm::Integrator { .. } = f.mobile_form(lmp) {
            integ.push(f.base().groupbit);
        } else if f.mask() & crate::modify::INITIAL_INTEGRATE != 0 {
            return false;
        }
    }
    if !freeze || integ.len() != 1 {
        return false;
    }
    let a = &lmp.atom;
    let mut kinds: Vec<(usize, u32)> = vec![];
    for i in 0..a.nlocal() {
        if a.mask[i] & integ[0] != 0 && !kinds.contains(&(a.type_[i], a.mask[i])) {
            kinds.push((a.type_[i], a.mask[i]));
        }
    }
    kinds.iter().all(|&(ti, mi)| {
        kinds
            .iter()
            .all(|&(tj, mj)| lmp.neighbor.excluded(ti, tj, mi, mj))
    })
}

/// The plan of the run about to start (after `init`), or the reason it does not qualify.
pub fn plan(lmp: &Lammps) -> Result<Plan, String> {
    let Some(pair) = lmp.pair.as_ref() else {
        return Err("no pair style".into());
    };
    if pair.style == Style::Zero {
        return Err("pair style zero".into());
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
    if lmp.output.thermo.lost != crate::output::thermo::Lost::Error {
        // the engine stops at a lost atom (`Lost atoms: ...`) instead of carrying on without it
        return Err("thermo_modify lost warn/ignore".into());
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
        if matches!(
            c.style(),
            "pair/local" | "contact/atom" | "coord/atom" | "stress/atom"
        ) {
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
    for &(ti, _) in &classes[0] {
        for &(tj, _) in &classes[1] {
            if pair.model(ti, tj).is_none() {
                return Err(format!("no contact model for types {ti} {tj}"));
            }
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
