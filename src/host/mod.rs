//! What the machine and the process allow: resource limits (`ulimit`), the L3 cache
//! size (which sizes a dependency's per-thread buffers), and reading user files with
//! a size cap. Linux reports these under `/proc` and `/sys`; elsewhere every query
//! answers "unknown" (`None`) and nothing is capped by them.

use std::io::Read;
use std::path::Path;

/// A per-process resource limit, as `/proc/self/limits` names it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Limit {
    /// `ulimit -v`: the virtual address space [bytes].
    AddressSpace,
    /// `ulimit -f`: the largest file the process may write [bytes].
    FileSize,
}

impl Limit {
    fn row(&self) -> &'static str {
        match self {
            Limit::AddressSpace => "Max address space",
            Limit::FileSize => "Max file size",
        }
    }
}

/// The soft limit [bytes]; `None` if unlimited or unknown.
pub fn soft_limit(limit: Limit) -> Option<u64> {
    let text = std::fs::read_to_string("/proc/self/limits").ok()?;
    parse_soft_limit(&text, limit.row())
}

fn parse_soft_limit(text: &str, row: &str) -> Option<u64> {
    let line = text.lines().find(|l| l.starts_with(row))?;
    let soft = line[row.len()..].split_whitespace().next()?;
    soft.parse().ok()
}

/// Size of the L3 cache the kernel reports for CPU 0 [bytes]; `None` if unknown.
///
/// faer's x86 matrix-product kernels (crate `private-gemm-x86`) reserve a
/// thread-local packing buffer of about twice this size in every thread that runs a
/// large enough dense product; the buffer is virtual memory (never touched), but it
/// counts against `ulimit -v`. [`crate::host`]'s callers size their thread pools
/// with it (see `run::pool`).
pub fn l3_cache_bytes() -> Option<u64> {
    let dir = Path::new("/sys/devices/system/cpu/cpu0/cache");
    for k in 0..8 {
        let idx = dir.join(format!("index{k}"));
        let level = std::fs::read_to_string(idx.join("level")).ok();
        if level.as_deref().map(str::trim) != Some("3") {
            continue;
        }
        let size = std::fs::read_to_string(idx.join("size")).ok()?;
        return parse_cache_size(size.trim());
    }
    None
}

fn parse_cache_size(s: &str) -> Option<u64> {
    let (digits, unit) = match s.find(|c: char| !c.is_ascii_digit()) {
        Some(i) => s.split_at(i),
        None => (s, ""),
    };
    let n: u64 = digits.parse().ok()?;
    let scale = match unit {
        "" => 1,
        "K" => 1 << 10,
        "M" => 1 << 20,
        "G" => 1 << 30,
        _ => return None,
    };
    n.checked_mul(scale)
}

/// Errors reading a user file.
#[derive(Debug, thiserror::Error)]
pub enum ReadError {
    #[error("{path}: {source}")]
    Io {
        path: String,
        source: std::io::Error,
    },
    #[error(
        "{path}: not a regular file (a directory, device or pipe); give the path of a text file"
    )]
    NotAFile { path: String },
    #[error("{path}: the file is larger than {cap} bytes, the largest input file read (a study file is a few kB)")]
    TooLarge { path: String, cap: u64 },
    #[error("{path}: not UTF-8 text ({source})")]
    NotText {
        path: String,
        source: std::string::FromUtf8Error,
    },
}

/// Reads a regular file of at most `cap` bytes as UTF-8 text. Devices, pipes and
/// directories are refused before anything is read, and at most `cap + 1` bytes are
/// ever read (so a file that grows while it is read is caught as well).
pub fn read_text_capped(path: &Path, cap: u64) -> Result<String, ReadError> {
    let shown = || path.display().to_string();
    let io = |source| ReadError::Io {
        path: shown(),
        source,
    };
    let meta = std::fs::metadata(path).map_err(io)?;
    if !meta.is_file() {
        return Err(ReadError::NotAFile { path: shown() });
    }
    if meta.len() > cap {
        return Err(ReadError::TooLarge { path: shown(), cap });
    }
    let file = std::fs::File::open(path).map_err(io)?;
    let mut bytes = Vec::with_capacity(meta.len() as usize);
    file.take(cap + 1).read_to_end(&mut bytes).map_err(io)?;
    if bytes.len() as u64 > cap {
        return Err(ReadError::TooLarge { path: shown(), cap });
    }
    String::from_utf8(bytes).map_err(|source| ReadError::NotText {
        path: shown(),
        source,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn soft_limits_are_read_from_the_proc_table() {
        let text = "Limit                     Soft Limit           Hard Limit           Units\n\
                    Max file size             51200                unlimited            bytes\n\
                    Max address space         unlimited            unlimited            bytes\n";
        assert_eq!(parse_soft_limit(text, "Max file size"), Some(51200));
        assert_eq!(parse_soft_limit(text, "Max address space"), None);
        assert_eq!(parse_soft_limit(text, "Max open files"), None);
    }

    #[test]
    fn cache_sizes_parse_with_their_units() {
        assert_eq!(parse_cache_size("491520K"), Some(491_520 * 1024));
        assert_eq!(parse_cache_size("32M"), Some(32 << 20));
        assert_eq!(parse_cache_size("1024"), Some(1024));
        assert_eq!(parse_cache_size("12X"), None);
    }

    #[test]
    fn devices_directories_and_large_files_are_refused() {
        assert!(matches!(
            read_text_capped(Path::new("/dev/zero"), 1 << 20),
            Err(ReadError::NotAFile { .. })
        ));
        let dir = std::env::temp_dir();
        assert!(matches!(
            read_text_capped(&dir, 1 << 20),
            Err(ReadError::NotAFile { .. })
        ));
        let f = dir.join(format!("rotorfrm-host-{}.txt", std::process::id()));
        std::fs::write(&f, "x".repeat(100)).unwrap();
        assert!(matches!(
            read_text_capped(&f, 99),
            Err(ReadError::TooLarge { cap: 99, .. })
        ));
        assert_eq!(read_text_capped(&f, 100).unwrap().len(), 100);
        std::fs::remove_file(&f).unwrap();
    }
}

/// CPU time of this process so far, `(user, system)` [s], summed over its threads;
/// `None` if unknown. From `/proc/self/stat` (fields 14 and 15, in the kernel's
/// `USER_HZ` ticks of 1/100 s on every Linux architecture: a 10 ms resolution).
pub fn process_cpu_seconds() -> Option<(f64, f64)> {
    parse_cpu_seconds(&std::fs::read_to_string("/proc/self/stat").ok()?)
}

/// `/proc/<pid>/stat` ticks of user and system time, in seconds.
fn parse_cpu_seconds(stat: &str) -> Option<(f64, f64)> {
    // the command name (field 2) may hold spaces and parentheses: count from the
    // last ')'; after it come field 3 (state) onwards
    let rest = &stat[stat.rfind(')')? + 1..];
    let f: Vec<&str> = rest.split_whitespace().collect();
    let tick = |i: usize| -> Option<f64> { Some(f.get(i)?.parse::<u64>().ok()? as f64 / 100.0) };
    Some((tick(11)?, tick(12)?))
}

#[cfg(test)]
mod cpu_tests {
    use super::*;

    #[test]
    fn cpu_seconds_are_read_after_the_command_name() {
        let stat = "1234 (a b) c) R 1 2 3 4 5 6 7 8 9 10 250 31 0 0 20 0 3 0";
        assert_eq!(parse_cpu_seconds(stat), Some((2.5, 0.31)));
        assert_eq!(parse_cpu_seconds("1234 (x) R 1 2"), None);
        if cfg!(target_os = "linux") {
            let (u, s) = process_cpu_seconds().expect("Linux has /proc/self/stat");
            assert!(u >= 0.0 && s >= 0.0);
        }
    }
}
