//! The `write_dump` command (LAMMPS `WriteDump`): one dump snapshot now.
use crate::error::Result;
use crate::lammps::Lammps;
use crate::{bail, err};

/// `write_dump group style file args ... [modify dump_modify-args ...]`: one snapshot now.
pub fn write_dump(lmp: &mut Lammps, w: &[String]) -> Result<()> {
    if w.len() < 3 {
        bail!("Illegal write_dump command: missing argument(s)");
    }
    let modindex = w.iter().position(|s| s == "modify").unwrap_or(w.len());
    let mut dargs: Vec<String> = vec![
        "WRITE_DUMP".into(),
        w[0].clone(),
        w[1].clone(),
        lmp.update.ntimestep.max(1).to_string(),
    ];
    dargs.extend_from_slice(&w[2..modindex]);
    crate::output::dump::dump_command(lmp, &dargs)?;
    let k = lmp.output.dumps.len() - 1;
    let r = (|| -> Result<()> {
        if modindex < w.len() {
            let mut margs = vec!["WRITE_DUMP".to_string()];
            margs.extend_from_slice(&w[modindex + 1..]);
            crate::output::dump::dump_modify(lmp, &margs)?;
        }
        if !lmp.update.first_run_done {
            crate::warning!(lmp.console, "Calling write_dump before a full system init");
        }
        crate::output::dump::write_snapshot(lmp, k)
    })();
    let d = lmp.output.dumps.remove(k);
    if let Some(wr) = d.writer {
        wr.finish()
            .map_err(|e| err!("Error closing dump file {}: {}", d.file, e))?;
    }
    r
}
