//! Ctrl-C for the long commands (`train`, `mpc`): the first press asks
//! the loop to stop at its next safe point and save what it has; a second
//! press exits at once (130), which loses nothing already on disk, since
//! every file is written whole.

use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::OnceLock;

/// Exit status after an interruption, as shells report SIGINT.
pub const EXIT: u8 = 130;

static REQUESTED: AtomicBool = AtomicBool::new(false);

/// Install the handler (once per process).
pub fn install() {
    static ONCE: OnceLock<()> = OnceLock::new();
    ONCE.get_or_init(|| {
        let _ = ctrlc::set_handler(|| {
            if REQUESTED.swap(true, Ordering::SeqCst) {
                std::process::exit(i32::from(EXIT));
            }
        });
    });
}

/// Whether Ctrl-C was pressed.
pub fn requested() -> bool {
    REQUESTED.load(Ordering::SeqCst)
}
