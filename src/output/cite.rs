//! Citation reminders (LAMMPS `CiteMe`): once per process for each feature that asks for it,
//! unless `-nocite`. The screen gets the short notice, the log the BibTeX entries; the texts
//! are those LAMMPS 22 Jul 2025 prints.
use crate::console::Console;

const RULE: &str = "CITE-CITE-CITE-CITE-CITE-CITE-CITE-CITE-CITE-CITE-CITE-CITE-CITE";

/// `neighbor multi`: the DOI line and the BibTeX entries LAMMPS cites for it.
const MULTI_LINE: &str =
    "- neighbor multi command: doi:10.1016/j.cpc.2008.03.005, doi:10.1007/s40571-020-00361-2";
const MULTI_ENTRIES: &str = r#"@Article{Intveld08,
 author =  {in 't Veld, P. J. and S. J.~Plimpton and G. S. Grest},
 title =   {Accurate and Efficient Methods for Modeling Colloidal
            Mixtures in an Explicit Solvent using Molecular Dynamics},
 journal = {Comput.\ Phys.\ Commut.},
 year =    2008,
 volume =  179,
 pages =   {320--329}
}

@article{Shire2020,
 author = {Shire, Tom and Hanley, Kevin J. and Stratford, Kevin},
 title = {{DEM} Simulations of Polydisperse Media: Efficient Contact
          Detection Applied to Investigate the Quasi-Static Limit},
 journal = {Computational Particle Mechanics},
 year = {2020}
@article{Monti2022,
 author = {Monti, Joseph M. and Clemmer, Joel T. and Srivastava, 
           Ishan and Silbert, Leonardo E. and Grest, Gary S. 
           and Lechman, Jeremy B.},
 title = {Large-scale frictionless jamming with power-law particle 
          size distributions},
 journal = {Phys. Rev. E},
 volume = {106}
 issue = {3}
 year = {2022}
}
"#;

/// Print the reminder for `key` the first time it is asked for (`nocite` and `cited` are
/// `Output`'s `-nocite` flag and the reminders already printed).
pub fn cite(nocite: bool, cited: &mut Vec<&'static str>, console: &mut Console, key: &'static str) {
    if nocite || cited.contains(&key) {
        return;
    }
    cited.push(key);
    let (line, bib) = match key {
        "neighbor multi" => (MULTI_LINE, MULTI_ENTRIES),
        _ => return,
    };
    console.screen(&format!(
        "\n{RULE}\n\nYour simulation uses code contributions which should be cited:\n{line}\nThe log file lists these citations in BibTeX format.\n\n{RULE}\n\n"
    ));
    console.log(&format!(
        "\n{RULE}\n\nYour simulation uses code contributions which should be cited:\n\n{line}\n\n{bib}\n{RULE}\n\n"
    ));
}
