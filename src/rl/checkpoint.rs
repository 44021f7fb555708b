//! Checkpoints: a trainer's whole state in one file, written atomically
//! (temporary file, fsync, rename), so a killed run never leaves a torn
//! checkpoint behind.

use std::io::Write;
use std::path::Path;

use super::trainer::Trainer;
use super::RlError;

/// The first bytes of every checkpoint; the last byte is the format
/// version.
const MAGIC: &[u8; 9] = b"LINGO-RL\x02";

impl Trainer {
    /// Write the whole state to `path` atomically.
    pub fn save(&self, path: &Path) -> Result<(), RlError> {
        let io = |source| RlError::Io {
            path: path.display().to_string(),
            source,
        };
        let body = postcard::to_stdvec(self).map_err(|e| RlError::Format {
            path: path.display().to_string(),
            why: e.to_string(),
        })?;
        let dir = path.parent().filter(|p| !p.as_os_str().is_empty());
        let tmp = path.with_extension("tmp");
        {
            let mut f = std::fs::File::create(&tmp).map_err(io)?;
            f.write_all(MAGIC).map_err(io)?;
            f.write_all(&body).map_err(io)?;
            f.sync_all().map_err(io)?;
        }
        std::fs::rename(&tmp, path).map_err(io)?;
        if let Some(dir) = dir {
            // The rename itself is durable only once the directory is synced.
            if let Ok(d) = std::fs::File::open(dir) {
                let _ = d.sync_all();
            }
        }
        Ok(())
    }

    /// Read a state written by [`Trainer::save`].
    pub fn load(path: &Path) -> Result<Trainer, RlError> {
        let name = path.display().to_string();
        let bytes = std::fs::read(path).map_err(|source| RlError::Io {
            path: name.clone(),
            source,
        })?;
        let body = bytes.strip_prefix(MAGIC).ok_or_else(|| RlError::Format {
            path: name.clone(),
            why: "not a lingo training checkpoint (or one of another format version)".into(),
        })?;
        postcard::from_bytes(body).map_err(|e| RlError::Format {
            path: name,
            why: format!(
                "damaged, or written by a lingo whose training state differs from this one's ({e}); \
                 checkpoints are read only by the version that wrote them"
            ),
        })
    }
}
