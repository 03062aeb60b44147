//! Parse → mix → derive for one granular contact model (spec §1).
//!
//! Room: the raw [`ModelSpec`] produced from the words of `pair_coeff I J ...` or
//! `fix wall/gran granular ...`, the mixing rule for I-J pairs (spec §1.2), and the
//! derived `Copy` [`GranularModel`] the kernel evaluates. Nothing here touches atoms.

use super::damping::{DampingLaw, DampingSpec};
use super::normal::{NormalLaw, NormalSpec};
use super::rolling::{RollingLaw, RollingSpec};
use super::tangential::{TangentialLaw, TangentialSpec};
use super::twisting::{TwistingLaw, TwistingSpec};

/// Pair contact (two spheres) or a contact with a `fix wall/gran` wall.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ContactKind {
    Pair,
    Wall,
}

/// Raw model words, as parsed; `None` coefficients are `NULL`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ModelSpec {
    pub normal: NormalSpec,
    /// Defaults to `Viscoelastic` when the `damping` keyword is omitted (spec §1.1).
    pub damping: DampingSpec,
    /// Required; its absence is reported at derive time, like LAMMPS's init.
    pub tangential: Option<TangentialSpec>,
    pub rolling: RollingSpec,
    pub twisting: TwistingSpec,
    pub limit_damping: bool,
    pub synchronized_verlet: bool,
    /// Per-pair `cutoff` (only affects neighbor/bin sizes).
    pub cutoff: Option<f64>,
}

/// Maximum history length of any supported combination (4 + 3 + 3).
pub const MAX_HISTORY: usize = 10;

/// Positions of each sub-model's values in a contact's history record (spec §7.2):
/// tangential first, then rolling, then twisting.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct HistoryLayout {
    pub size: usize,
    pub tangential_size: usize,
    /// Whether slot 3 holds the previous contact radius (rescale variants).
    pub rescale_radius_slot: bool,
    pub rolling: Option<usize>,
    pub twisting: Option<usize>,
}

/// One derived contact model: plain numbers, evaluated by [`super::compute_contact`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GranularModel {
    pub kind: ContactKind,
    pub normal: NormalLaw,
    pub kn: f64,
    pub damping: DampingLaw,
    /// Damping coefficient (for coeff_restitution the derived `dampc`, spec §5.1).
    pub damp: f64,
    pub tangential: TangentialLaw,
    /// Tangential stiffness after NULL resolution (not multiplied by a).
    pub kt: f64,
    pub xt: f64,
    pub mu: f64,
    pub rolling: RollingLaw,
    pub twisting: TwistingLaw,
    pub limit_damping: bool,
    pub sync: bool,
    pub history: HistoryLayout,
    pub cutoff: Option<f64>,
}

impl GranularModel {
    /// Number of history values per contact.
    pub fn history_size(&self) -> usize {
        self.history.size
    }

    /// Factors applied to the partner's copy at a neighbor rebuild, lmp-rs default:
    /// −1, except +1 for the rescale variants' radius slot and +1 for the twisting slot.
    /// The twist rate dot(ωi−ωj, n) is symmetric under i↔j, so its history must not change
    /// sign; spec §7.3 asks for this physically consistent default.
    pub fn history_transfer_factors(&self) -> Vec<f64> {
        let mut f = self.history_transfer_factors_lammps();
        if let Some(t) = self.history.twisting {
            f[t] = 1.0;
        }
        f
    }

    /// LAMMPS 22Jul2025 compatibility: −1 everywhere except +1 for the rescale radius
    /// slot (spec §7.3). This REPRODUCES A LAMMPS DEFECT: the twist history is negated
    /// when a pair's i/j order flips at a rebuild.
    pub fn history_transfer_factors_lammps(&self) -> Vec<f64> {
        let mut f = vec![-1.0; self.history.size];
        if self.history.rescale_radius_slot {
            f[3] = 1.0;
        }
        f
    }
}

fn parse_coeff(w: &str) -> Result<Option<f64>, String> {
    if w == "NULL" {
        return Ok(None);
    }
    parse_number(w).map(Some)
}

/// Floating-point number as LAMMPS's `utils::numeric` accepts it.
fn parse_number(w: &str) -> Result<f64, String> {
    crate::args::numeric(w).map_err(|e| e.msg)
}

/// Reads `name c1 .. cn` at `words[i..]`; returns (name, coeffs, next index).
fn take_coeffs<'a>(
    words: &[&'a str],
    i: usize,
    num: impl Fn(&str) -> Option<usize>,
) -> Result<(&'a str, Vec<Option<f64>>, usize), String> {
    let Some(&name) = words.get(i) else {
        return Err("Must specify granular sub model name".into());
    };
    let Some(n) = num(name) else {
        return Err(format!("Illegal model type {name}"));
    };
    if i + 1 + n > words.len() {
        return Err(format!("Insufficient arguments provided for {name} model"));
    }
    let co = words[i + 1..i + 1 + n]
        .iter()
        .map(|w| parse_coeff(w))
        .collect::<Result<Vec<_>, _>>()?;
    Ok((name, co, i + 1 + n))
}

/// Shared parser. `wall` stops at `cutoff`/`synchronized_verlet` too (the wall fix does not
/// know them in 22Jul2025, spec §8.4).
fn parse_words(words: &[&str], wall: bool) -> Result<(ModelSpec, usize), String> {
    let (name, co, mut i) = take_coeffs(words, 0, NormalSpec::num_coeffs)?;
    let Some(normal) = NormalSpec::from_name(name, &co) else {
        return Err(format!(
            "Normal model {name} is not yet implemented in lmp-rs"
        ));
    };
    normal.validate()?;
    let mut spec = ModelSpec {
        normal,
        damping: DampingSpec::Viscoelastic,
        tangential: None,
        rolling: RollingSpec::None,
        twisting: TwistingSpec::None,
        limit_damping: false,
        synchronized_verlet: false,
        cutoff: None,
    };
    while i < words.len() {
        match words[i] {
            "tangential" => {
                let (name, co, next) = take_coeffs(words, i + 1, TangentialSpec::num_coeffs)?;
                let t = TangentialSpec::from_name(name, &co).expect("invariant: known name");
                // LAMMPS validates (and resolves NULL kt) as soon as the model is read
                t.derive(&spec.normal, wall)?;
                spec.tangential = Some(t);
                i = next;
            }
            "damping" => {
                let (name, _, next) = take_coeffs(words, i + 1, DampingSpec::num_coeffs)?;
                spec.damping = DampingSpec::from_name(name).ok_or_else(|| {
                    format!("Damping model {name} is not yet implemented in lmp-rs")
                })?;
                i = next;
            }
            "rolling" => {
                let (name, co, next) = take_coeffs(words, i + 1, RollingSpec::num_coeffs)?;
                spec.rolling = RollingSpec::from_name(name, &co).expect("invariant: known name");
                spec.rolling.derive()?;
                i = next;
            }
            "twisting" => {
                let (name, co, next) = take_coeffs(words, i + 1, TwistingSpec::num_coeffs)?;
                spec.twisting = TwistingSpec::from_name(name, &co).expect("invariant: known name");
                spec.twisting.derive(0.0, 0.0)?;
                i = next;
            }
            "heat" => return Err("Heat models are not yet implemented in lmp-rs".into()),
            "cutoff" if !wall => {
                let Some(w) = words.get(i + 1) else {
                    return Err(
                        "Illegal pair_coeff command, not enough parameters for cutoff keyword"
                            .into(),
                    );
                };
                spec.cutoff = Some(parse_number(w)?);
                i += 2;
            }
            "limit_damping" => {
                spec.limit_damping = true;
                i += 1;
            }
            "synchronized_verlet" if !wall => {
                spec.synchronized_verlet = true;
                i += 1;
            }
            _ => break,
        }
    }
    Ok((spec, i))
}

/// Parses the model words after `pair_coeff I J`. Stops at the first word that is not a
/// model keyword and returns how many words were consumed; `pair_coeff` must then report
/// leftovers (see [`parse_pair_coeff`]).
pub fn parse_model(words: &[&str]) -> Result<(ModelSpec, usize), String> {
    parse_words(words, false)
}

/// Parses the model words of `fix wall/gran ID group granular <words>`; stops at the wall
/// geometry (`zplane`, ...) or any other unknown word, which the fix then reads.
/// `cutoff` and `synchronized_verlet` are not model keywords here (spec §8.4).
pub fn parse_wall_model(words: &[&str]) -> Result<(ModelSpec, usize), String> {
    parse_words(words, true)
}

/// Parses the words after `pair_coeff I J` completely:
/// "Illegal pair_coeff command <word>" for a leftover word (spec §1.1).
pub fn parse_pair_coeff(words: &[&str]) -> Result<ModelSpec, String> {
    let (spec, n) = parse_model(words)?;
    if n < words.len() {
        return Err(format!("Illegal pair_coeff command {}", words[n]));
    }
    Ok(spec)
}

/// Mixes the I I and J J models into an I-J model (spec §1.2). Sub-model names must
/// match slot by slot; `limit_damping` is OR-ed, `synchronized_verlet` dropped.
pub fn mix(a: &ModelSpec, b: &ModelSpec) -> Result<ModelSpec, String> {
    let differ = a.normal.name() != b.normal.name()
        || a.damping != b.damping
        || a.tangential.map(|t| t.name()) != b.tangential.map(|t| t.name())
        || a.rolling.name() != b.rolling.name()
        || a.twisting.name() != b.twisting.name();
    if differ {
        return Err("Granular pair style functional forms are different, cannot mix".into());
    }
    let tangential = match (a.tangential, b.tangential) {
        (Some(x), Some(y)) => Some(x.mix(&y)),
        _ => None,
    };
    Ok(ModelSpec {
        normal: a.normal.mix(&b.normal),
        damping: a.damping,
        tangential,
        rolling: a.rolling.mix(&b.rolling),
        twisting: a.twisting.mix(&b.twisting),
        limit_damping: a.limit_damping || b.limit_damping,
        synchronized_verlet: false,
        cutoff: match (a.cutoff, b.cutoff) {
            (Some(x), Some(y)) => Some(x.max(y)),
            _ => None,
        },
    })
}

impl ModelSpec {
    /// Derives the plain-number model for a pair or a wall contact (spec §4–§6, §10).
    pub fn derive(&self, kind: ContactKind) -> Result<GranularModel, String> {
        let wall = kind == ContactKind::Wall;
        self.normal.validate()?;
        let Some(tang) = self.tangential else {
            return Err("Must specify tangential granular model".into());
        };
        if self.synchronized_verlet && !tang.allows_sync() {
            return Err(format!(
                "Cannot use synchronized verlet with a non-synchronized tangential model, {}",
                tang.name()
            ));
        }
        let (normal, kn) = self.normal.derive(wall);
        let (damping, damp) = self.damping.derive(self.normal.damp(), normal);
        let (tangential, kt, xt, mu) = tang.derive(&self.normal, wall)?;
        let rolling = self.rolling.derive()?;
        let twisting = self.twisting.derive(kt, mu)?;
        let ts = tang.history_size();
        let rs = self.rolling.history_size();
        let ws = self.twisting.history_size();
        let history = HistoryLayout {
            size: ts + rs + ws,
            tangential_size: ts,
            rescale_radius_slot: ts == 4,
            rolling: (rs > 0).then_some(ts),
            twisting: (ws > 0).then_some(ts + rs),
        };
        Ok(GranularModel {
            kind,
            normal,
            kn,
            damping,
            damp,
            tangential,
            kt,
            xt,
            mu,
            rolling,
            twisting,
            limit_damping: self.limit_damping,
            sync: self.synchronized_verlet,
            history,
            cutoff: self.cutoff,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn w(s: &str) -> Vec<&str> {
        s.split_whitespace().collect()
    }
    fn pair(s: &str) -> Result<ModelSpec, String> {
        parse_pair_coeff(&w(s))
    }
    const BASE: &str = "hertz/material 7e7 0.5 0.3 tangential mindlin NULL 1.0 0.3";

    #[test]
    fn errors_match_lammps() {
        let e = |s: &str| pair(s).unwrap_err();
        assert_eq!(e(&format!("{BASE} foo")), "Illegal pair_coeff command foo");
        assert_eq!(e("hurtz 1 2"), "Illegal model type hurtz");
        assert_eq!(
            e(&format!("{BASE} damping bogus")),
            "Illegal model type bogus"
        );
        assert_eq!(
            e("hertz/material 7e7 0.5"),
            "Insufficient arguments provided for hertz/material model"
        );
        assert_eq!(
            e("hertz/material -7e7 0.5 0.3"),
            "Illegal Hertz material normal model"
        );
        assert_eq!(
            e("hertz/material NULL 0.5 0.3"),
            "Illegal Hertz material normal model"
        );
        assert_eq!(
            e("hertz/material 7e7 0.5 0.3 tangential mindlin NULL 1.0 -0.3"),
            "Illegal Mindlin tangential model"
        );
        assert!(e("hertz 1e5 0.5 tangential mindlin NULL 1.0 0.3")
            .starts_with("Must either specify tangential stiffness"));
        assert!(e("jkr 1 2 3 4").contains("not yet implemented in lmp-rs"));
        let no_tang = pair("hertz/material 7e7 0.5 0.3").unwrap();
        assert_eq!(
            no_tang.derive(ContactKind::Pair).unwrap_err(),
            "Must specify tangential granular model"
        );
        let s = pair(
            "hertz/material 7e7 0.5 0.3 tangential linear_nohistory 1.0 0.3 synchronized_verlet",
        )
        .unwrap();
        assert_eq!(
            s.derive(ContactKind::Pair).unwrap_err(),
            "Cannot use synchronized verlet with a non-synchronized tangential model, linear_nohistory"
        );
    }

    #[test]
    fn defaults_and_keywords() {
        let s = pair(&format!(
            "{BASE} limit_damping cutoff 0.01 synchronized_verlet twisting marshall"
        ))
        .unwrap();
        assert_eq!(s.damping, DampingSpec::Viscoelastic); // spec §1.1: omitted = viscoelastic
        assert!(s.limit_damping && s.synchronized_verlet);
        assert_eq!(s.cutoff, Some(0.01));
        assert_eq!(s.twisting, TwistingSpec::Marshall);
    }

    #[test]
    fn wall_parse_stops_at_geometry() {
        let words = w("hertz/material 7e7 0.5 0.3 tangential mindlin NULL 1.0 0.3 damping coeff_restitution zplane 0.0 NULL");
        let (spec, used) = parse_wall_model(&words).unwrap();
        assert_eq!(words[used], "zplane");
        assert_eq!(spec.damping, DampingSpec::CoeffRestitution);
        let words = w("hertz/material 7e7 0.5 0.3 tangential mindlin NULL 1.0 0.3 synchronized_verlet zplane 0 NULL");
        let (_, used) = parse_wall_model(&words).unwrap();
        assert_eq!(words[used], "synchronized_verlet");
    }

    #[test]
    fn history_layout_and_transfer() {
        let s = pair(
            "hertz/material 7e7 0.5 0.3 tangential mindlin_rescale NULL 1.0 0.3 twisting marshall",
        )
        .unwrap();
        let m = s.derive(ContactKind::Pair).unwrap();
        assert_eq!(m.history_size(), 7);
        assert_eq!(m.history.twisting, Some(4));
        assert_eq!(
            m.history_transfer_factors_lammps(),
            vec![-1.0, -1.0, -1.0, 1.0, -1.0, -1.0, -1.0]
        );
        assert_eq!(
            m.history_transfer_factors(),
            vec![-1.0, -1.0, -1.0, 1.0, 1.0, -1.0, -1.0]
        );
        let s = pair(&format!("{BASE} rolling sds 1e3 0.1 0.2 twisting marshall")).unwrap();
        let m = s.derive(ContactKind::Pair).unwrap();
        assert_eq!(
            (m.history_size(), m.history.rolling, m.history.twisting),
            (9, Some(3), Some(6))
        );
    }

    #[test]
    fn mixing_rules() {
        let a = pair(&format!(
            "{BASE} damping coeff_restitution limit_damping synchronized_verlet"
        ))
        .unwrap();
        let b = pair("hertz/material 2e8 0.8 0.25 tangential mindlin NULL 0.5 0.5 damping coeff_restitution synchronized_verlet").unwrap();
        let m = mix(&a, &b).unwrap();
        assert!(m.limit_damping && !m.synchronized_verlet);
        let Some(TangentialSpec::Mindlin { kt, xt, .. }) = m.tangential else {
            panic!()
        };
        assert_eq!(kt, None);
        assert_eq!(xt, Some((1.0f64 * 0.5).sqrt()));
        let c = pair(&format!("{BASE} damping viscoelastic")).unwrap();
        let d = pair(&format!("{BASE} damping coeff_restitution")).unwrap();
        assert_eq!(
            mix(&c, &d).unwrap_err(),
            "Granular pair style functional forms are different, cannot mix"
        );
        // NULL kt resolved from the mixed E*, nu (the LAMMPS quirk, spec §1.2)
        let g = m.derive(ContactKind::Pair).unwrap();
        let NormalSpec::HertzMaterial { e, nu, .. } = m.normal else {
            panic!()
        };
        let (e, nu) = (e.unwrap(), nu.unwrap());
        assert_eq!(g.kn, (4.0 / 3.0) * e);
        assert_eq!(
            g.kt,
            8.0 * super::super::normal::mix_stiffness_g(e, e, nu, nu)
        );
    }

    #[test]
    fn classic_mapping() {
        use super::super::classic_model;
        let s = classic_model("gran/hooke/history", &w("2e5 NULL 50 NULL 0.5 1")).unwrap();
        let m = s.derive(ContactKind::Pair).unwrap();
        assert_eq!(m.kn, 2e5);
        assert_eq!(m.kt, 2e5 * 2.0 / 7.0);
        assert_eq!(m.xt, 25.0 / 50.0);
        assert_eq!(m.damping, DampingLaw::MassVelocity);
        assert_eq!(m.history_size(), 3);
        let s = classic_model(
            "gran/hertz/history",
            &w("2e5 NULL 50 NULL 0.5 0 limit_damping"),
        )
        .unwrap();
        let m = s.derive(ContactKind::Pair).unwrap();
        assert_eq!(
            (m.xt, m.limit_damping, m.damping),
            (0.0, true, DampingLaw::Viscoelastic)
        );
        let m = classic_model("gran/hooke", &w("2e5 NULL 50 NULL 0.5 1")).unwrap();
        assert_eq!(m.derive(ContactKind::Pair).unwrap().history_size(), 0);
        assert!(classic_model("gran/hooke", &w("2e5 NULL 50 NULL 0.5 2")).is_err());
    }
}
