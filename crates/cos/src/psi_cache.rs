//! The on-disk cache of `psi`, keyed by a SHA-256 of the map cells, the start and every
//! parameter.
//!
//! File layout (little endian): magic `MRBPPSI1`, the 32-byte key, rows, columns and nonzeros
//! as `u64`, the row starts (`u32`, rows + 1), the columns (`u32`) and weights (`f32`), then a
//! SHA-256 of everything before it. A file that is short, long, fails its checksum, carries
//! another key or does not form a valid kernel is never trusted: loading returns `None` and the
//! caller rebuilds. Files are written to a temporary name and renamed, so a crash mid-write
//! leaves no damaged file under the real name.

use std::fs;
use std::io;
use std::path::{Path, PathBuf};

use mrbp_bp::SparseKernel;
use sha2::{Digest, Sha256};

use crate::{CosParams, GridMap, Point, PsiRule, PsiTarget, PSI_VERSION};

const MAGIC: &[u8; 8] = b"MRBPPSI3";

/// The cache key of a `psi`: every input it depends on.
pub fn cache_key(map: &GridMap, start: Point, params: &CosParams) -> [u8; 32] {
    let mut h = Sha256::new();
    h.update(b"mrbp-cos psi");
    h.update(PSI_VERSION.to_le_bytes());
    h.update((map.width() as u64).to_le_bytes());
    h.update((map.height() as u64).to_le_bytes());
    h.update(map.resolution().to_le_bytes());
    h.update(map.origin().x.to_le_bytes());
    h.update(map.origin().y.to_le_bytes());
    let mut packed = vec![0u8; map.len().div_ceil(8)];
    for (i, &occ) in map.cells().iter().enumerate() {
        if occ {
            packed[i / 8] |= 1 << (i % 8);
        }
    }
    h.update(&packed);
    for v in [
        start.x,
        start.y,
        params.spacing_m,
        params.sight_range_m,
        params.link_margin_m,
        params.robot_radius_m,
        params.sigma_psi_m,
    ] {
        h.update(v.to_le_bytes());
    }
    h.update([match params.psi_rule {
        PsiRule::SeesStartUniform => 0u8,
        PsiRule::Paper => 1u8,
    }]);
    h.update([match params.psi_target {
        PsiTarget::Geodesic => 0u8,
        PsiTarget::FewestLinks => 1u8,
    }]);
    h.update(params.psi_backward.to_le_bytes());
    h.finalize().into()
}

/// The file a key is stored under in a cache directory.
pub fn cache_path(dir: &Path, key: &[u8; 32]) -> PathBuf {
    let hex: String = key[..16].iter().map(|b| format!("{b:02x}")).collect();
    dir.join(format!("psi-{hex}.bin"))
}

/// Writes a kernel under its key.
pub fn store(path: &Path, key: &[u8; 32], kernel: &SparseKernel) -> io::Result<()> {
    let rows = kernel.rows();
    let mut buf = Vec::with_capacity(64 + kernel.memory_bytes() + 32);
    buf.extend_from_slice(MAGIC);
    buf.extend_from_slice(key);
    let uniform = kernel.uniform_parts();
    for v in [rows, kernel.columns(), kernel.nonzeros(), uniform.len()] {
        buf.extend_from_slice(&(v as u64).to_le_bytes());
    }
    let mut start = 0u32;
    buf.extend_from_slice(&start.to_le_bytes());
    for r in 0..rows {
        start += kernel.row(r).0.len() as u32;
        buf.extend_from_slice(&start.to_le_bytes());
    }
    for r in 0..rows {
        for c in kernel.row(r).0 {
            buf.extend_from_slice(&c.to_le_bytes());
        }
    }
    for r in 0..rows {
        for w in kernel.row(r).1 {
            buf.extend_from_slice(&w.to_le_bytes());
        }
    }
    for (r, w) in uniform {
        buf.extend_from_slice(&r.to_le_bytes());
        buf.extend_from_slice(&w.to_le_bytes());
    }
    let sum = Sha256::digest(&buf);
    buf.extend_from_slice(&sum);
    if let Some(dir) = path.parent() {
        fs::create_dir_all(dir)?;
    }
    let tmp = path.with_extension("tmp");
    fs::write(&tmp, &buf)?;
    fs::rename(&tmp, path)
}

/// Reads a kernel stored under `key`; `None` when the file is missing or cannot be trusted.
pub fn load(path: &Path, key: &[u8; 32]) -> Option<SparseKernel> {
    let bytes = fs::read(path).ok()?;
    parse(&bytes, key)
}

fn parse(bytes: &[u8], key: &[u8; 32]) -> Option<SparseKernel> {
    let body_len = bytes.len().checked_sub(32)?;
    let (body, sum) = bytes.split_at(body_len);
    if Sha256::digest(body).as_slice() != sum {
        return None;
    }
    let mut r = Reader { bytes: body, at: 0 };
    if r.take(8)? != MAGIC || r.take(32)? != key {
        return None;
    }
    let rows = usize::try_from(r.u64()?).ok()?;
    let columns = usize::try_from(r.u64()?).ok()?;
    let nnz = usize::try_from(r.u64()?).ok()?;
    let uniform = usize::try_from(r.u64()?).ok()?;
    let expected = (8 + 32 + 32 + 4 * (rows.checked_add(1)?))
        .checked_add(nnz.checked_mul(8)?)?
        .checked_add(uniform.checked_mul(8)?)?;
    if body.len() != expected {
        return None;
    }
    let starts: Vec<u32> = (0..=rows).map(|_| r.u32()).collect::<Option<_>>()?;
    let cols: Vec<u32> = (0..nnz).map(|_| r.u32()).collect::<Option<_>>()?;
    let weights: Vec<f32> = (0..nnz)
        .map(|_| r.u32().map(f32::from_bits))
        .collect::<Option<_>>()?;
    let uniform_parts: Vec<(usize, f32)> = (0..uniform)
        .map(|_| Some((r.u32()? as usize, f32::from_bits(r.u32()?))))
        .collect::<Option<_>>()?;
    if starts.first() != Some(&0) || starts.last() != Some(&(nnz as u32)) {
        return None;
    }
    if starts.windows(2).any(|w| w[0] > w[1]) {
        return None;
    }
    let rows_iter = starts.windows(2).map(|w| {
        let (a, b) = (w[0] as usize, w[1] as usize);
        cols[a..b]
            .iter()
            .copied()
            .zip(weights[a..b].iter().copied())
    });
    let kernel = SparseKernel::from_rows(columns, rows_iter)
        .ok()?
        .with_uniform_parts(uniform_parts)
        .ok()?;
    (kernel.nonzeros() == nnz).then_some(kernel)
}

struct Reader<'a> {
    bytes: &'a [u8],
    at: usize,
}

impl<'a> Reader<'a> {
    fn take(&mut self, n: usize) -> Option<&'a [u8]> {
        let end = self.at.checked_add(n)?;
        let out = self.bytes.get(self.at..end)?;
        self.at = end;
        Some(out)
    }

    fn u32(&mut self) -> Option<u32> {
        Some(u32::from_le_bytes(self.take(4)?.try_into().ok()?))
    }

    fn u64(&mut self) -> Option<u64> {
        Some(u64::from_le_bytes(self.take(8)?.try_into().ok()?))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn kernel() -> SparseKernel {
        SparseKernel::from_rows(3, vec![vec![(0, 0.5), (2, 0.5)], vec![], vec![(1, 1.0)]]).unwrap()
    }

    #[test]
    fn round_trips_and_rejects_every_truncation_and_any_flipped_byte() {
        let dir = tempfile::tempdir().unwrap();
        let key = [7u8; 32];
        let path = cache_path(dir.path(), &key);
        store(&path, &key, &kernel()).unwrap();
        assert_eq!(load(&path, &key), Some(kernel()));
        assert_eq!(load(&path, &[8u8; 32]), None, "another key");
        let bytes = fs::read(&path).unwrap();
        for cut in 0..bytes.len() {
            assert_eq!(parse(&bytes[..cut], &key), None, "cut at {cut}");
        }
        for i in 0..bytes.len() {
            let mut bad = bytes.clone();
            bad[i] ^= 0x10;
            assert_eq!(parse(&bad, &key), None, "flipped byte {i}");
        }
    }

    #[test]
    fn the_key_changes_with_every_input() {
        let map = GridMap::new(4, 4, 0.1, Point::default(), vec![false; 16]).unwrap();
        let p = CosParams::default();
        let k = cache_key(&map, Point::new(0.2, 0.2), &p);
        assert_ne!(k, cache_key(&map, Point::new(0.2, 0.3), &p));
        let q = CosParams {
            psi_rule: PsiRule::Paper,
            ..p
        };
        assert_ne!(k, cache_key(&map, Point::new(0.2, 0.2), &q));
        let mut cells = vec![false; 16];
        cells[5] = true;
        let other = GridMap::new(4, 4, 0.1, Point::default(), cells).unwrap();
        assert_ne!(k, cache_key(&other, Point::new(0.2, 0.2), &p));
    }
}
