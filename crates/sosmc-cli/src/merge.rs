//! `sosmc merge -o PATH PART...`: the shard parts of one batch joined into the
//! file the whole batch gives, byte for byte; refused, with nothing written,
//! when the parts are not exactly the shards of one batch.

use crate::args::MergeArgs;
use crate::exit::BadInput;
use crate::study::write_whole;

pub fn merge(a: &MergeArgs) -> Result<u8, BadInput> {
    let mut texts = Vec::with_capacity(a.parts.len());
    for p in &a.parts {
        let text = std::fs::read_to_string(p)
            .map_err(|e| BadInput::new(format!("cannot read part `{}`: {e}", p.display())))?;
        texts.push((format!("`{}`", p.display()), text));
    }
    let whole = sosmc::batch::merge_texts(&texts).map_err(BadInput::new)?;
    write_whole(&a.output, &whole)?;
    Ok(0)
}
