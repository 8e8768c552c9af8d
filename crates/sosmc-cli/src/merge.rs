//! `sosmc merge -o PATH PART...`: the shard parts of one batch joined into the
//! file the whole batch gives, byte for byte; refused, with nothing written,
//! when the parts are not exactly the shards of one batch. A CSV part's batch
//! is named by its sidecar `PART.json` beside it; the merged CSV gets its own.

use crate::args::MergeArgs;
use crate::exit::BadInput;
use crate::study::{sidecar_path, write_all_whole};
use sosmc::batch::{Format, PartFile};

pub fn merge(a: &MergeArgs) -> Result<u8, BadInput> {
    let mut files = Vec::with_capacity(a.parts.len());
    for p in &a.parts {
        let text = std::fs::read_to_string(p)
            .map_err(|e| BadInput::new(format!("cannot read part `{}`: {e}", p.display())))?;
        let sidecar = if Format::of(&text) == Some(Format::Csv) {
            let side = sidecar_path(p);
            Some(std::fs::read_to_string(&side).map_err(|e| {
                BadInput::new(format!(
                    "cannot read `{}`, the sidecar beside part `{}` that names its batch: {e}",
                    side.display(),
                    p.display()
                ))
            })?)
        } else {
            None
        };
        files.push(PartFile {
            name: format!("`{}`", p.display()),
            text,
            sidecar,
        });
    }
    let whole = sosmc::batch::merge_files(&files).map_err(BadInput::new)?;
    match &whole.sidecar {
        Some(side) => {
            let side_path = sidecar_path(&a.output);
            write_all_whole(&[
                (a.output.as_path(), &whole.text),
                (side_path.as_path(), side),
            ])?;
        }
        None => write_all_whole(&[(a.output.as_path(), &whole.text)])?,
    }
    Ok(0)
}
