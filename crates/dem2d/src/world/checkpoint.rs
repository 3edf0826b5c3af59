//! Whole-world checkpoints: a magic tag, a format version, then the postcard encoding of the
//! world. Written atomically (temporary file, fsync, rename, fsync of the directory) so that a
//! run killed at any moment leaves either the old or the new checkpoint, never a torn one.

use std::fs::{self, File};
use std::io::Write;
use std::path::Path;

use super::World;
use crate::error::{Error, Result};

const MAGIC: &[u8; 8] = b"DEM2DCKP";
/// Bump whenever the serialized layout of [`World`], or the meaning of a stored field, changes
/// (7: the laws hold their angles in radians; 8: joints keep a reference, smooth-joint contacts
/// their offset and lateral place there; 9: servos carry an integral gain and velocity).
pub const FORMAT_VERSION: u32 = 9;

fn ckpt_err(path: &Path, reason: impl std::fmt::Display) -> Error {
    Error::Checkpoint {
        path: path.display().to_string(),
        reason: reason.to_string(),
    }
}

impl World {
    /// Serialize the whole world to bytes (header included).
    pub fn to_bytes(&self) -> Result<Vec<u8>> {
        let mut out = Vec::with_capacity(1 << 16);
        out.extend_from_slice(MAGIC);
        out.extend_from_slice(&FORMAT_VERSION.to_le_bytes());
        let body = postcard::to_stdvec(self).map_err(|e| Error::Checkpoint {
            path: "<memory>".into(),
            reason: e.to_string(),
        })?;
        out.extend_from_slice(&body);
        Ok(out)
    }

    /// Rebuild a world from [`World::to_bytes`] output.
    pub fn from_bytes(bytes: &[u8]) -> Result<World> {
        Self::decode(bytes, Path::new("<memory>"))
    }

    fn decode(bytes: &[u8], path: &Path) -> Result<World> {
        if bytes.len() < 12 || &bytes[..8] != MAGIC {
            return Err(ckpt_err(path, "not a dem2d checkpoint (bad magic)"));
        }
        let version = u32::from_le_bytes([bytes[8], bytes[9], bytes[10], bytes[11]]);
        if version != FORMAT_VERSION {
            return Err(ckpt_err(
                path,
                format!("format version {version}, this engine reads {FORMAT_VERSION}"),
            ));
        }
        let world: World = postcard::from_bytes(&bytes[12..])
            .map_err(|e| ckpt_err(path, format!("corrupt: {e}")))?;
        world
            .check_consistency()
            .map_err(|e| ckpt_err(path, format!("inconsistent: {e}")))?;
        Ok(world)
    }

    /// Write a checkpoint atomically.
    pub fn save(&self, path: impl AsRef<Path>) -> Result<()> {
        let path = path.as_ref();
        let bytes = self.to_bytes()?;
        let tmp = path.with_extension("ckpt.tmp");
        let write = || -> std::io::Result<()> {
            let mut f = File::create(&tmp)?;
            f.write_all(&bytes)?;
            f.sync_all()?;
            fs::rename(&tmp, path)?;
            if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
                // Make the rename itself durable.
                File::open(dir)?.sync_all()?;
            }
            Ok(())
        };
        write().map_err(|e| ckpt_err(path, e))
    }

    /// Read a checkpoint written by [`World::save`].
    pub fn load(path: impl AsRef<Path>) -> Result<World> {
        let path = path.as_ref();
        let bytes = fs::read(path).map_err(|e| ckpt_err(path, e))?;
        Self::decode(&bytes, path)
    }

    /// index points at something that exists.
    pub(crate) fn check_consistency(&self) -> Result<()> {
        let p = &self.particles;
        let n = p.len();
        let lens = [
            p.y.len(),
            p.vx.len(),
            p.vy.len(),
            p.w.len(),
            p.theta.len(),
            p.r.len(),
            p.m.len(),
            p.inertia.len(),
            p.inv_m.len(),
            p.inv_i.len(),
            p.fx.len(),
            p.fy.len(),
            p.moment.len(),
            p.ax.len(),
            p.ay.len(),
            p.am.len(),
            p.group.len(),
            p.flags.len(),
            p.fixity.len(),
            p.x_ref.len(),
            p.y_ref.len(),
        ];
        if lens.iter().any(|&l| l != n) {
            return Err(Error::invalid("particles", "arrays of different lengths"));
        }
        if self.laws.len() != self.law_names.len() || self.wall_ref.len() != self.walls.len() {
            return Err(Error::invalid(
                "world",
                "law or wall tables of different lengths",
            ));
        }
        self.joints.check(n, &self.laws)?;
        for (list, bound_a) in [(&self.pp, n), (&self.pw, self.walls.len())] {
            let m = list.ids.len();
            if list.law.len() != m || list.state.len() != m || list.out.len() != m {
                return Err(Error::invalid("contacts", "arrays of different lengths"));
            }
            for (c, id) in list.ids.iter().enumerate() {
                if id[0] as usize >= bound_a
                    || id[1] as usize >= n
                    || list.law[c] as usize >= self.laws.len()
                    || !self.laws[list.law[c] as usize].owns(&list.state[c])
                {
                    return Err(Error::invalid(
                        "contacts",
                        format!("contact {c} refers to a missing body or law"),
                    ));
                }
            }
        }
        Ok(())
    }
}
