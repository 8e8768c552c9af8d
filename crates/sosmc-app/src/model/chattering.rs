//! A side's chattering, measured and predicted, for the lab's chattering
//! plots: the run flown again with every step recorded (the lab's own runs
//! keep every 10th sample, and a spectrum of those would fold the 500 Hz
//! flip of the pure sign onto lower lines), analysed as `sosmc run --json`
//! analyses it (`sosmc::record::every_step`, `sosmc::spectrum::analyse`),
//! plus the Welch densities of u2 and u3 to draw.
//!
//! The describing function's limit cycle comes with the analysis
//! (`ChatteringSpectrum::predicted`): the lab and the command line show one
//! prediction, from one function of the core.
//!
//! May import: the core, and the firmware's run ([`super::firmware`]).

use sosmc::Scenario;
use sosmc::spectrum::{ChatteringSpectrum, Psd};

/// What the chattering plots show for one side.
#[derive(Clone, Debug)]
pub struct Chatter {
    /// The figures of `sosmc run --json`'s `metrics.chattering_spectrum`.
    pub spectrum: ChatteringSpectrum,
    /// The one-sided densities of the commanded u2 and u3 (None: the run is
    /// shorter than one segment).
    pub psd: Option<[Psd; 2]>,
}

/// Flies `sc` (by the firmware's build of its law when `firmware`) with every
/// step recorded and analyses its chattering.
pub fn analyse(sc: &Scenario, firmware: bool) -> Result<Chatter, String> {
    let every = sosmc::record::every_step(sc);
    let r = if firmware {
        super::firmware::run(&every)?.0
    } else {
        sosmc::run(&every).map_err(|e| e.to_string())?
    };
    let spectrum = sosmc::spectrum::analyse(&every, &r, &Default::default());
    let fs = spectrum.sample_rate;
    let psd = (spectrum.segment > 0)
        .then(|| sosmc::spectrum::psds(sosmc::spectrum::controls(&r), fs, spectrum.segment))
        .flatten()
        .map(|[u2, u3, ..]| [u2, u3]);
    Ok(Chatter { spectrum, psd })
}
