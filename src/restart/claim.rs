//! Restart information claimed after `read_restart`: a fix of the same ID and style takes its
//! per-atom data when defined (LAMMPS `Modify::add_fix`), the pair its history at init.
use crate::force::granular::ContactKind;
use crate::force::pair::Style;
use crate::lammps::Lammps;
use crate::restart::NEIGH_ID;
use crate::restart::NEIGH_STYLE;

// --------------------------------------------------- claiming fix information after reading

fn reset_message(lmp: &mut Lammps, kind: &str, style: &str, id: &str) {
    lmp.console.println(&format!(
        "Resetting {} fix info from restart file:\n  fix style: {}, fix ID: {}",
        kind, style, id
    ));
}

/// A fix was just defined (LAMMPS `Modify::add_fix`): hand it its restart data.
pub fn fix_created(lmp: &mut Lammps, id: &str) {
    let Some(k) = lmp.modify.find_fix(id) else {
        return;
    };
    let fx = lmp.modify.fixes[k].clone();
    let style = fx.borrow().base().style.clone();
    if let Some(g) = lmp
        .restart
        .global
        .iter_mut()
        .find(|g| g.id == id && g.style == style)
    {
        g.used = true;
        reset_message(lmp, "global", &style, id);
    }
    let Some(p) = lmp
        .restart
        .peratom
        .iter()
        .position(|p| p.id == id && p.style == style)
    else {
        return;
    };
    lmp.restart.peratom[p].used = true;
    {
        let data = &lmp.restart.peratom[p].peratom;
        let mut b = fx.borrow_mut();
        for i in 0..lmp.atom.nlocal() {
            let t = lmp.atom.tag[i];
            if let Some(v) = data.get(&t) {
                b.unpack_restart(t, v);
            }
        }
    }
    reset_message(lmp, "peratom", &style, id);
}

/// Start of `init` (LAMMPS `PairGranular::init_style` creating its history fix): the
/// pair's history fix claims its restart data.
pub fn before_pair_init(lmp: &mut Lammps) {
    let history = match lmp.pair.as_ref() {
        Some(p) if p.style == Style::Granular => p.spec.iter().flatten().any(|s| {
            s.derive(ContactKind::Pair)
                .map(|m| m.history_size() > 0)
                .unwrap_or(false)
        }),
        _ => false,
    };
    if !history {
        return;
    }
    if let Some(g) = lmp
        .restart
        .global
        .iter_mut()
        .find(|g| g.id == NEIGH_ID && !g.used)
    {
        g.used = true;
        reset_message(lmp, "global", NEIGH_STYLE, NEIGH_ID);
    }
    if let Some(g) = lmp
        .restart
        .peratom
        .iter_mut()
        .find(|g| g.id == NEIGH_ID && !g.used)
    {
        g.used = true;
        reset_message(lmp, "peratom", NEIGH_STYLE, NEIGH_ID);
    }
}

/// After the pair's init (LAMMPS `Modify::init` on the first init after read_restart):
/// which restart fix information was claimed; the rest is dropped.
pub fn after_pair_init(lmp: &mut Lammps) {
    if !lmp.restart.report_due {
        return;
    }
    lmp.restart.report_due = false;
    if !lmp
        .restart
        .peratom
        .iter()
        .any(|f| f.id == NEIGH_ID && f.used)
    {
        // an unclaimed pair history is dropped
        lmp.neighbor.restart_history.clear();
    }
    for (kind, list) in [
        ("global", std::mem::take(&mut lmp.restart.global)),
        ("peratom", std::mem::take(&mut lmp.restart.peratom)),
    ] {
        if list.is_empty() {
            continue;
        }
        if list.iter().all(|f| f.used) {
            lmp.console.println(&format!(
                "All restart file {} fix info was re-assigned",
                kind
            ));
        } else {
            lmp.console
                .println(&format!("Unused restart file {} fix info:", kind));
            for f in list.iter().filter(|f| !f.used) {
                lmp.console
                    .println(&format!("  fix style: {}, fix ID: {}", f.style, f.id));
            }
        }
    }
}
