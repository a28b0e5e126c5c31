//! Large outputs written past the page cache (`O_DIRECT`, Linux), for `skylum daymtx`.
//!
//! Why: a buffered write copies every byte into page-cache pages the kernel allocates for the
//! file. On this project's machine (a Firecracker virtual machine whose kernel reports free
//! pages to the host, `page_reporting.page_reporting_order=11`) those pages are often ones the
//! host has taken back, and each first touch costs the host a fault: a year at MF:4 (242 MB)
//! then spent 0.5-0.7 s of system time in `copy_folio_from_iter_atomic`, and `dd` of the same
//! bytes took 0.62-0.64 s buffered against 0.15 s with `oflag=direct` (December 2026). With
//! `O_DIRECT` the bytes go from one reused, aligned buffer of ours to the device; the file's
//! pages are never cached (a reader that follows, such as `dctimestep`, reads it from the disk).
//!
//! [`IoMode::Auto`] (the default) writes a matrix of [`DIRECT_FROM`] bytes or more so, and
//! anything smaller, standard output and special files (devices, pipes: `O_DIRECT` on a pipe
//! changes how readers see it) through the page cache. Where the file system refuses
//! `O_DIRECT` (tmpfs, some FUSE and network file systems: `EINVAL` at the open or the first
//! write) the writer falls back to a buffered write of the same bytes.

use std::fs::File;
use std::io::{self, Write};
use std::path::Path;

/// How `daymtx` writes its matrix file (`--io`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum IoMode {
    /// `O_DIRECT` from [`DIRECT_FROM`] bytes, buffered below.
    Auto,
    /// `O_DIRECT` whatever the size (where the file system allows it).
    Direct,
    /// Through the page cache.
    Buffered,
}

impl IoMode {
    /// `auto`, `direct` or `buffered`; anything else names the valid values.
    pub fn parse(text: &str) -> Result<Self, String> {
        match text {
            "auto" => Ok(Self::Auto),
            "direct" => Ok(Self::Direct),
            "buffered" => Ok(Self::Buffered),
            t => Err(format!("--io {t}: expected auto, direct or buffered")),
        }
    }

    /// Whether a regular file of about `bytes` is written with `O_DIRECT`.
    pub fn direct_for(self, bytes: u64) -> bool {
        match self {
            Self::Auto => bytes >= DIRECT_FROM,
            Self::Direct => true,
            Self::Buffered => false,
        }
    }
}

/// The size from which [`IoMode::Auto`] writes past the page cache: 64 MiB (a Reinhart MF:2
/// year in float is 60 MB, MF:4 242 MB; a Tregenza year 15 MB).
pub const DIRECT_FROM: u64 = 64 << 20;

/// Alignment of the buffer, of each write's length and of the file offsets (the largest
/// logical block size in common use).
const ALIGN: usize = 4096;

/// Bytes per write.
const CHUNK: usize = 4 << 20;

/// A file written in chunks of [`CHUNK`] bytes through an aligned buffer, with `O_DIRECT` where
/// the file system takes it; [`DirectWriter::finish`] writes the last part (padded to
/// [`ALIGN`], then the file cut to its length). `flush` does nothing: the bytes of the last,
/// partial chunk are only written by `finish`.
pub struct DirectWriter {
    file: File,
    /// `CHUNK + ALIGN` bytes, of which `off..off + CHUNK` are aligned.
    buf: Vec<u8>,
    off: usize,
    /// Bytes waiting in the chunk.
    len: usize,
    /// Bytes already in the file.
    total: u64,
    direct: bool,
}

impl DirectWriter {
    /// Creates (or truncates) `path`, with `O_DIRECT` when `direct` and the file system allows
    /// it.
    pub fn create(path: &Path, direct: bool) -> io::Result<Self> {
        #[cfg(target_os = "linux")]
        if direct {
            use std::os::unix::fs::OpenOptionsExt;
            match std::fs::OpenOptions::new()
                .write(true)
                .create(true)
                .truncate(true)
                .custom_flags(libc::O_DIRECT)
                .open(path)
            {
                Ok(f) => return Ok(Self::new(f, true)),
                Err(e) if e.raw_os_error() == Some(libc::EINVAL) => {}
                Err(e) => return Err(e),
            }
        }
        #[cfg(not(target_os = "linux"))]
        let _ = direct;
        Ok(Self::new(File::create(path)?, false))
    }

    fn new(file: File, direct: bool) -> Self {
        let buf = vec![0u8; CHUNK + ALIGN];
        let off = buf.as_ptr().align_offset(ALIGN);
        Self {
            file,
            buf,
            off,
            len: 0,
            total: 0,
            direct,
        }
    }

    /// The first `n` bytes of the chunk into the file.
    fn put(&mut self, n: usize) -> io::Result<()> {
        let mut done = 0;
        while done < n {
            match (&self.file).write(&self.buf[self.off + done..self.off + n]) {
                Ok(0) => return Err(io::ErrorKind::WriteZero.into()),
                Ok(k) => done += k,
                Err(e) if e.kind() == io::ErrorKind::Interrupted => {}
                Err(e) if self.refused(&e) && done == 0 && self.total == 0 => self.buffered()?,
                Err(e) => return Err(e),
            }
        }
        Ok(())
    }

    /// Whether `e` is a file system's refusal of `O_DIRECT`.
    fn refused(&self, e: &io::Error) -> bool {
        #[cfg(target_os = "linux")]
        return self.direct && e.raw_os_error() == Some(libc::EINVAL);
        #[cfg(not(target_os = "linux"))]
        {
            let _ = e;
            false
        }
    }

    /// Turns `O_DIRECT` off for the rest of the file.
    fn buffered(&mut self) -> io::Result<()> {
        #[cfg(target_os = "linux")]
        {
            use std::os::fd::AsRawFd;
            let fd = self.file.as_raw_fd();
            // SAFETY: `fd` is this writer's open file; F_GETFL/F_SETFL read and set its status
            // flags and touch no memory of ours.
            let ok = unsafe {
                let flags = libc::fcntl(fd, libc::F_GETFL);
                flags >= 0 && libc::fcntl(fd, libc::F_SETFL, flags & !libc::O_DIRECT) == 0
            };
            if !ok {
                return Err(io::Error::last_os_error());
            }
        }
        self.direct = false;
        Ok(())
    }

    /// Writes what is left and gives the file its length.
    pub fn finish(mut self) -> io::Result<()> {
        let n = self.len;
        if n == 0 {
            return Ok(());
        }
        if self.direct {
            let padded = n.div_ceil(ALIGN) * ALIGN;
            let off = self.off;
            self.buf[off + n..off + padded].fill(0);
            self.put(padded)?;
            self.total += n as u64;
            self.file.set_len(self.total)
        } else {
            self.put(n)
        }
    }
}

impl Write for DirectWriter {
    fn write(&mut self, b: &[u8]) -> io::Result<usize> {
        let k = b.len().min(CHUNK - self.len);
        let at = self.off + self.len;
        self.buf[at..at + k].copy_from_slice(&b[..k]);
        self.len += k;
        if self.len == CHUNK {
            self.put(CHUNK)?;
            self.total += CHUNK as u64;
            self.len = 0;
        }
        Ok(k)
    }

    fn flush(&mut self) -> io::Result<()> {
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn bytes(n: usize) -> Vec<u8> {
        (0..n).map(|i| (i * 7 + i / 4099) as u8).collect()
    }

    #[test]
    fn every_size_reads_back_the_same_bytes() {
        // Lengths around the alignment and the chunk, written in pieces of awkward sizes, both
        // ways; the file has exactly the bytes written (the padding of the last chunk cut off).
        let dir = std::env::temp_dir().join(format!("skylum-direct-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        for n in [
            0,
            1,
            ALIGN - 1,
            ALIGN,
            ALIGN + 1,
            CHUNK - 1,
            CHUNK,
            CHUNK + 5,
            2 * CHUNK + 4097,
        ] {
            for direct in [true, false] {
                let path = dir.join(format!("m{n}-{direct}"));
                let want = bytes(n);
                let mut w = DirectWriter::create(&path, direct).unwrap();
                for piece in want.chunks(1_000_003) {
                    w.write_all(piece).unwrap();
                }
                w.finish().unwrap();
                let got = std::fs::read(&path).unwrap();
                assert!(
                    got == want,
                    "{n} bytes, direct {direct}: {} read back",
                    got.len()
                );
            }
        }
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn the_fallback_to_buffered_keeps_the_bytes() {
        // What a refusal of O_DIRECT at the first write leads to (`DirectWriter::buffered`),
        // here forced after the first chunk: the rest goes through the page cache, unpadded.
        let path = std::env::temp_dir().join(format!("skylum-direct-fb-{}", std::process::id()));
        let want = bytes(CHUNK + 12_345);
        let mut w = DirectWriter::create(&path, true).unwrap();
        w.write_all(&want[..CHUNK]).unwrap();
        w.buffered().unwrap();
        assert!(!w.direct);
        w.write_all(&want[CHUNK..]).unwrap();
        w.finish().unwrap();
        assert!(std::fs::read(&path).unwrap() == want);
        std::fs::remove_file(&path).unwrap();
    }

    #[test]
    fn io_modes_parse_and_choose() {
        assert_eq!(IoMode::parse("auto"), Ok(IoMode::Auto));
        assert!(IoMode::parse("fast")
            .unwrap_err()
            .contains("auto, direct or buffered"));
        assert!(IoMode::Auto.direct_for(DIRECT_FROM));
        assert!(!IoMode::Auto.direct_for(DIRECT_FROM - 1));
        assert!(IoMode::Direct.direct_for(1));
        assert!(!IoMode::Buffered.direct_for(u64::MAX));
    }
}
