//! The libraries an FMU carries, one per platform (`--lib PLATFORM=PATH`, PLATFORM one of
//! [`Platform::ALL`]'s `arg()` names). Each file is refused unless it exists, is the kind of
//! binary that platform loads, and is not older than the library's sources: a missing or stale
//! binary must stop the packer, not end up in an FMU.
//!
//! Which standard gets which file (docs/platforms.md): the universal Mach-O goes only into FMI
//! 2.0's `darwin64`, the two thin ones only into FMI 3.0's `x86_64-darwin` and `aarch64-darwin`
//! (FMI 3.0 wants one architecture per folder); the Arm Linux library goes into both, under the
//! FMI 3.0 platform tuple `aarch64-linux`, which FMI 2.0.4 §2.3 names for platforms beyond its
//! own six.

use std::path::{Path, PathBuf};
use std::time::SystemTime;

#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Platform {
    Linux64,
    LinuxAarch64,
    Win64,
    Darwin64,
    DarwinX86_64,
    DarwinAarch64,
}

const ELF_X86_64: u16 = 0x3e;
const ELF_AARCH64: u16 = 0xb7;
const MACHO_X86_64: u32 = 0x0100_0007;
const MACHO_ARM64: u32 = 0x0100_000c;

impl Platform {
    pub const ALL: [Platform; 6] = [
        Platform::Linux64,
        Platform::LinuxAarch64,
        Platform::Win64,
        Platform::Darwin64,
        Platform::DarwinX86_64,
        Platform::DarwinAarch64,
    ];

    /// The name `--lib NAME=PATH` takes: the FMI 2.0 folder where there is one, else the FMI
    /// 3.0 platform tuple.
    pub fn arg(self) -> &'static str {
        match self {
            Platform::Linux64 => "linux64",
            Platform::LinuxAarch64 => "aarch64-linux",
            Platform::Win64 => "win64",
            Platform::Darwin64 => "darwin64",
            Platform::DarwinX86_64 => "x86_64-darwin",
            Platform::DarwinAarch64 => "aarch64-darwin",
        }
    }

    /// The folder under `binaries/` in an FMI 2.0 FMU (FMI 2.0 §2.3 names win32/64, linux32/64,
    /// darwin32/64; FMI 2.0.4 adds FMI 3.0's platform tuples for any other platform). The thin
    /// Mach-O files have none: FMI 2.0's `darwin64` holds the universal one.
    pub fn fmi2_name(self) -> Option<&'static str> {
        match self {
            Platform::Linux64 => Some("linux64"),
            Platform::LinuxAarch64 => Some("aarch64-linux"),
            Platform::Win64 => Some("win64"),
            Platform::Darwin64 => Some("darwin64"),
            Platform::DarwinX86_64 | Platform::DarwinAarch64 => None,
        }
    }

    /// The folder under `binaries/` in an FMI 3.0 FMU (FMI 3.0 §2.5.1.4.1: `<arch>-<os>`, one
    /// architecture each). The universal Mach-O has none: its slices come as the thin files.
    pub fn fmi3_name(self) -> Option<&'static str> {
        match self {
            Platform::Linux64 => Some("x86_64-linux"),
            Platform::LinuxAarch64 => Some("aarch64-linux"),
            Platform::Win64 => Some("x86_64-windows"),
            Platform::Darwin64 => None,
            Platform::DarwinX86_64 => Some("x86_64-darwin"),
            Platform::DarwinAarch64 => Some("aarch64-darwin"),
        }
    }

    pub fn extension(self) -> &'static str {
        match self {
            Platform::Linux64 | Platform::LinuxAarch64 => "so",
            Platform::Win64 => "dll",
            Platform::Darwin64 | Platform::DarwinX86_64 | Platform::DarwinAarch64 => "dylib",
        }
    }

    /// What a host of this platform can load: a 64-bit little-endian ELF of its architecture,
    /// an x86-64 PE, a universal Mach-O with both Mac architectures (an Intel-only file would
    /// fail on Apple silicon), or a thin 64-bit Mach-O dylib of the folder's one architecture.
    fn check_format(self, b: &[u8]) -> Result<(), &'static str> {
        let u16le = |at: usize| b.get(at..at + 2).map(|s| u16::from_le_bytes([s[0], s[1]]));
        let u32le = |at: usize| {
            b.get(at..at + 4)
                .map(|s| u32::from_le_bytes(s.try_into().unwrap()))
        };
        let u32be = |at: usize| {
            b.get(at..at + 4)
                .map(|s| u32::from_be_bytes(s.try_into().unwrap()))
        };
        let elf = |machine: u16| b.starts_with(b"\x7fELF\x02\x01") && u16le(18) == Some(machine);
        // MH_MAGIC_64 and MH_DYLIB (mach-o/loader.h); the CPU type sits between them.
        let thin = |cpu: u32| {
            u32le(0) == Some(0xfeed_facf) && u32le(4) == Some(cpu) && u32le(12) == Some(6)
        };
        match self {
            Platform::Linux64 if elf(ELF_X86_64) => Ok(()),
            Platform::Linux64 => Err("not a 64-bit little-endian x86-64 ELF file"),
            Platform::LinuxAarch64 if elf(ELF_AARCH64) => Ok(()),
            Platform::LinuxAarch64 => Err("not a 64-bit little-endian AArch64 ELF file"),
            Platform::Win64 => {
                let pe = u32le(0x3c).map(|o| o as usize);
                let ok = b.starts_with(b"MZ")
                    && pe.is_some_and(|o| {
                        b.get(o..o + 4) == Some(b"PE\0\0") && u16le(o + 4) == Some(0x8664)
                    });
                if ok {
                    return Ok(());
                }
                Err("not an x86-64 PE (Windows) file")
            }
            Platform::Darwin64 => {
                const FAT_MAGIC: u32 = 0xcafe_babe;
                if u32be(0) != Some(FAT_MAGIC) {
                    return Err("not a universal Mach-O file (llvm-lipo -create makes one)");
                }
                let n = u32be(4).unwrap_or(0) as usize;
                let cpus: Vec<u32> = (0..n.min(16)).filter_map(|i| u32be(8 + 20 * i)).collect();
                if cpus.contains(&MACHO_X86_64) && cpus.contains(&MACHO_ARM64) {
                    return Ok(());
                }
                Err("a universal Mach-O file without both x86_64 and arm64")
            }
            Platform::DarwinX86_64 if thin(MACHO_X86_64) => Ok(()),
            Platform::DarwinX86_64 => Err("not a thin x86_64 Mach-O dylib"),
            Platform::DarwinAarch64 if thin(MACHO_ARM64) => Ok(()),
            Platform::DarwinAarch64 => Err("not a thin arm64 Mach-O dylib"),
        }
    }
}

/// `linux64=PATH` (see [`Platform::arg`]); a bare `PATH` is the Linux library (the packer's one option before there
/// were other platforms).
pub fn parse_lib(arg: &str) -> Result<(Platform, PathBuf), String> {
    match arg.split_once('=') {
        Some((name, path)) => Platform::ALL
            .into_iter()
            .find(|p| p.arg() == name)
            .map(|p| (p, PathBuf::from(path)))
            .ok_or_else(|| {
                let known: Vec<&str> = Platform::ALL.iter().map(|p| p.arg()).collect();
                format!(
                    "--lib {arg}: unknown platform {name} ({})",
                    known.join(", ")
                )
            }),
        None => Ok((Platform::Linux64, PathBuf::from(arg))),
    }
}

/// The library's bytes, if the file is there, of the right kind, and not stale.
pub fn load(platform: Platform, path: &Path, sources: &Path) -> Result<Vec<u8>, String> {
    let bytes = std::fs::read(path).map_err(|e| {
        format!(
            "{} library {}: {e} (build it with `make fmu`)",
            platform.arg(),
            path.display()
        )
    })?;
    platform
        .check_format(&bytes)
        .map_err(|e| format!("{} library {}: {e}", platform.arg(), path.display()))?;
    let built = modified(path)?;
    if let Some((newest, when)) = newest_source(sources)?
        && when > built
    {
        return Err(format!(
            "{} library {} is stale: {} changed after it was built (rebuild: `make fmu`)",
            platform.arg(),
            path.display(),
            newest.display()
        ));
    }
    Ok(bytes)
}

fn modified(path: &Path) -> Result<SystemTime, String> {
    std::fs::metadata(path)
        .and_then(|m| m.modified())
        .map_err(|e| format!("{}: {e}", path.display()))
}

/// The most recently modified file of the library's sources, `src/` (the tools live in
/// `tools/`, so editing them does not make every library look stale). None when the sources are
/// not there, as for a packer run outside the repository.
fn newest_source(src: &Path) -> Result<Option<(PathBuf, SystemTime)>, String> {
    let mut newest: Option<(PathBuf, SystemTime)> = None;
    let mut dirs = vec![src.to_path_buf()];
    while let Some(dir) = dirs.pop() {
        let Ok(entries) = std::fs::read_dir(&dir) else {
            continue;
        };
        for entry in entries {
            let path = entry.map_err(|e| format!("{}: {e}", dir.display()))?.path();
            if path.is_dir() {
                dirs.push(path);
            } else if path.extension().is_some_and(|e| e == "rs") {
                let when = modified(&path)?;
                if newest.as_ref().is_none_or(|(_, t)| when > *t) {
                    newest = Some((path, when));
                }
            }
        }
    }
    Ok(newest)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn elf(machine: u16) -> Vec<u8> {
        let mut b = b"\x7fELF\x02\x01\x01".to_vec();
        b.resize(64, 0);
        b[18..20].copy_from_slice(&machine.to_le_bytes());
        b
    }

    fn thin(cpu: u32, filetype: u32) -> Vec<u8> {
        let mut b = 0xfeed_facf_u32.to_le_bytes().to_vec();
        b.extend(cpu.to_le_bytes());
        b.extend(0_u32.to_le_bytes());
        b.extend(filetype.to_le_bytes());
        b.resize(32, 0);
        b
    }

    fn pe(machine: u16) -> Vec<u8> {
        let mut b = b"MZ".to_vec();
        b.resize(0x80, 0);
        b[0x3c] = 0x40;
        b[0x40..0x44].copy_from_slice(b"PE\0\0");
        b[0x44..0x46].copy_from_slice(&machine.to_le_bytes());
        b
    }

    fn fat(cpus: &[u32]) -> Vec<u8> {
        let mut b = 0xcafe_babe_u32.to_be_bytes().to_vec();
        b.extend((cpus.len() as u32).to_be_bytes());
        for c in cpus {
            b.extend(c.to_be_bytes());
            b.extend([0; 16]);
        }
        b
    }

    #[test]
    fn each_platform_takes_only_its_own_kind_of_binary() {
        // In the order of Platform::ALL.
        let files = [
            elf(ELF_X86_64),
            elf(ELF_AARCH64),
            pe(0x8664),
            fat(&[MACHO_X86_64, MACHO_ARM64]),
            thin(MACHO_X86_64, 6),
            thin(MACHO_ARM64, 6),
        ];
        for (i, p) in Platform::ALL.into_iter().enumerate() {
            for (j, f) in files.iter().enumerate() {
                assert_eq!(p.check_format(f).is_ok(), i == j, "{} vs file {j}", p.arg());
            }
        }
        assert!(
            Platform::Win64.check_format(&pe(0xaa64)).is_err(),
            "arm64 PE"
        );
        assert!(
            Platform::Darwin64
                .check_format(&fat(&[MACHO_X86_64]))
                .is_err(),
            "Intel only"
        );
        assert!(
            Platform::DarwinAarch64
                .check_format(&thin(MACHO_ARM64, 1))
                .is_err(),
            "an object file, not a dylib"
        );
        assert!(
            Platform::Linux64.check_format(b"\x7fEL").is_err(),
            "truncated"
        );
    }

    #[test]
    fn each_file_goes_to_the_folders_of_its_standard() {
        let folders = |f: fn(Platform) -> Option<&'static str>| -> Vec<&str> {
            Platform::ALL.into_iter().filter_map(f).collect()
        };
        assert_eq!(
            folders(Platform::fmi2_name),
            ["linux64", "aarch64-linux", "win64", "darwin64"]
        );
        assert_eq!(
            folders(Platform::fmi3_name),
            [
                "x86_64-linux",
                "aarch64-linux",
                "x86_64-windows",
                "x86_64-darwin",
                "aarch64-darwin"
            ]
        );
        for p in Platform::ALL {
            assert_eq!(parse_lib(&format!("{}=x", p.arg())).unwrap().0, p);
        }
    }

    #[test]
    fn lib_arguments() {
        assert_eq!(
            parse_lib("win64=a.dll").unwrap(),
            (Platform::Win64, "a.dll".into())
        );
        assert_eq!(
            parse_lib("x/libcrf.so").unwrap(),
            (Platform::Linux64, "x/libcrf.so".into())
        );
        assert!(
            parse_lib("win32=a.dll")
                .unwrap_err()
                .contains("unknown platform win32")
        );
    }

    #[test]
    fn a_missing_or_stale_library_is_refused() {
        let dir = std::env::temp_dir().join(format!("crf-fmu-platforms-{}", std::process::id()));
        let src = dir.join("src");
        std::fs::create_dir_all(src.join("robot")).unwrap();
        let lib = dir.join("libcrf.so");
        assert!(
            load(Platform::Linux64, &lib, &src)
                .unwrap_err()
                .contains("make fmu")
        );
        std::fs::write(&lib, elf(ELF_X86_64)).unwrap();
        assert!(
            load(Platform::Linux64, &lib, &src).is_ok(),
            "no sources: nothing to be stale"
        );
        let later = SystemTime::now() + std::time::Duration::from_secs(60);
        let touch = |p: &Path| {
            std::fs::write(p, "").unwrap();
            File::options()
                .write(true)
                .open(p)
                .unwrap()
                .set_modified(later)
                .unwrap();
        };
        std::fs::write(src.join("notes.txt"), "").unwrap();
        assert!(
            load(Platform::Linux64, &lib, &src).is_ok(),
            "only Rust sources count"
        );
        touch(&src.join("robot/plant.rs"));
        let e = load(Platform::Linux64, &lib, &src).unwrap_err();
        assert!(e.contains("is stale") && e.contains("plant.rs"), "{e}");
        std::fs::remove_dir_all(&dir).unwrap();
    }

    use std::fs::File;
}
