//! What an archive is built for: the FMI version and the platforms whose
//! binaries it carries.

/// The FMI version of an archive.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Version {
    /// FMI 2.0: Co-Simulation and Model Exchange.
    Fmi2,
    /// FMI 3.0: Co-Simulation.
    Fmi3,
}

impl Version {
    /// Both versions.
    pub const ALL: [Version; 2] = [Version::Fmi2, Version::Fmi3];

    /// The folder of its model descriptions and archives (`fmi2`, `fmi3`).
    pub fn dir(self) -> &'static str {
        match self {
            Version::Fmi2 => "fmi2",
            Version::Fmi3 => "fmi3",
        }
    }
}

/// A platform an archive carries a binary for.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Platform {
    /// Linux x86-64 (glibc).
    Linux64,
    /// Windows x86-64.
    Win64,
    /// Linux ARM64 (AArch64, glibc).
    Aarch64Linux,
    /// macOS x86-64.
    Darwin64,
    /// macOS ARM64 (Apple silicon).
    Aarch64Darwin,
}

impl Platform {
    /// Every platform, in the order of the archives' binaries.
    pub const ALL: [Platform; 5] = [
        Platform::Linux64,
        Platform::Win64,
        Platform::Aarch64Linux,
        Platform::Darwin64,
        Platform::Aarch64Darwin,
    ];

    /// The name in `--lib NAME=PATH` (and `scripts/build_fmus.sh --platforms`).
    pub fn name(self) -> &'static str {
        match self {
            Platform::Linux64 => "linux64",
            Platform::Win64 => "win64",
            Platform::Aarch64Linux => "aarch64-linux",
            Platform::Darwin64 => "darwin64",
            Platform::Aarch64Darwin => "aarch64-darwin",
        }
    }

    /// The platform named `name` (see [`Platform::name`]).
    pub fn from_name(name: &str) -> Option<Platform> {
        Platform::ALL.into_iter().find(|p| p.name() == name)
    }

    /// The folder under `binaries/`. FMI 3.0: the platform tuples of the
    /// standard. FMI 2.0 standardises `linux64` and `win64` (x86-64) and no
    /// name for ARM64 ("further names can be introduced by vendors"), so the
    /// ARM64 binary goes where the FMI 3.0 tuple puts it, `aarch64-linux`,
    /// the name FMI 2.0 importers that support ARM64 Linux use; `linux64`
    /// stays the x86-64 one, which FMI 2.0 importers on x86-64 Linux load.
    /// (fmpy's FMI 2.0 loader looks in `linux64` on any Linux machine, so
    /// on ARM64 fmpy takes the FMI 3.0 archive: docs/platforms.md.) macOS
    /// alike: `darwin64` is FMI 2.0's name, which every FMI 2.0 importer on
    /// a Mac loads whatever its processor (which is why the packager makes
    /// the FMI 2.0 `darwin64` binary a universal one when it has both macOS
    /// libraries), and the ARM64 one is also in `aarch64-darwin`.
    pub fn folder(self, version: Version) -> &'static str {
        match (self, version) {
            (Platform::Linux64, Version::Fmi2) => "linux64",
            (Platform::Linux64, Version::Fmi3) => "x86_64-linux",
            (Platform::Win64, Version::Fmi2) => "win64",
            (Platform::Win64, Version::Fmi3) => "x86_64-windows",
            (Platform::Aarch64Linux, _) => "aarch64-linux",
            (Platform::Darwin64, Version::Fmi2) => "darwin64",
            (Platform::Darwin64, Version::Fmi3) => "x86_64-darwin",
            (Platform::Aarch64Darwin, _) => "aarch64-darwin",
        }
    }

    /// The file extension of the shared library.
    pub fn extension(self) -> &'static str {
        match self {
            Platform::Win64 => "dll",
            Platform::Linux64 | Platform::Aarch64Linux => "so",
            Platform::Darwin64 | Platform::Aarch64Darwin => "dylib",
        }
    }

    /// The Mach-O CPU type (`cputype` of `<mach-o/machine.h>`) of a macOS
    /// platform: `CPU_TYPE_X86_64`, `CPU_TYPE_ARM64`.
    pub fn macho_cpu(self) -> Option<u32> {
        match self {
            Platform::Darwin64 => Some(0x0100_0007),
            Platform::Aarch64Darwin => Some(0x0100_000c),
            _ => None,
        }
    }

    /// Whether `bytes` look like a shared library of this platform: an ELF,
    /// PE or 64-bit Mach-O file, of this machine where the header is long
    /// enough to say (and a Mach-O one a dylib).
    pub fn check(self, bytes: &[u8]) -> Result<(), String> {
        let u16_at = |i: usize| {
            bytes
                .get(i..i + 2)
                .map(|b| u16::from_le_bytes([b[0], b[1]]))
        };
        let u32_at = |i: usize| {
            bytes
                .get(i..i + 4)
                .map(|b| u32::from_le_bytes([b[0], b[1], b[2], b[3]]))
        };
        match self {
            Platform::Darwin64 | Platform::Aarch64Darwin => {
                // mach_header_64: magic MH_MAGIC_64, cputype, cpusubtype, filetype.
                const MH_MAGIC_64: u32 = 0xfeed_facf;
                const MH_DYLIB: u32 = 6;
                if u32_at(0) != Some(MH_MAGIC_64) {
                    return Err("not a 64-bit Mach-O (macOS) file".into());
                }
                let want = self.macho_cpu();
                match (u32_at(4), u32_at(12)) {
                    (Some(cpu), _) if Some(cpu) != want => Err(format!(
                        "a Mach-O file for CPU type {cpu:#x}, not {:#x}",
                        want.unwrap_or_default()
                    )),
                    (Some(_), Some(MH_DYLIB)) => Ok(()),
                    (Some(_), Some(kind)) => {
                        Err(format!("a Mach-O file of type {kind}, not a dylib"))
                    }
                    _ => Err("a truncated Mach-O file".into()),
                }
            }
            Platform::Linux64 | Platform::Aarch64Linux => {
                if !bytes.starts_with(b"\x7fELF") {
                    return Err("not an ELF file".into());
                }
                // e_machine: EM_X86_64 = 62, EM_AARCH64 = 183.
                let want = if self == Platform::Linux64 { 62 } else { 183 };
                match u16_at(18) {
                    Some(m) if bytes.len() >= 64 && m != want => {
                        Err(format!("an ELF file for machine {m}, not {want}"))
                    }
                    _ => Ok(()),
                }
            }
            Platform::Win64 => {
                if !bytes.starts_with(b"MZ") {
                    return Err("not a PE (Windows) file".into());
                }
                // IMAGE_FILE_MACHINE_AMD64 = 0x8664, after "PE\0\0" at e_lfanew.
                let pe = bytes
                    .get(0x3c..0x40)
                    .map(|b| u32::from_le_bytes([b[0], b[1], b[2], b[3]]) as usize);
                match pe.and_then(|o| u16_at(o + 4)) {
                    Some(0x8664) => Ok(()),
                    Some(m) => Err(format!("a PE file for machine {m:#x}, not 0x8664")),
                    None => Err("a truncated PE file".into()),
                }
            }
        }
    }
}

/// The CPU types of the slices of a universal ("fat") Mach-O file (`fat_header`
/// and `fat_arch` of `<mach-o/fat.h>`, big-endian), or `None` if `bytes` is
/// not one.
pub fn universal_cpus(bytes: &[u8]) -> Option<Vec<u32>> {
    const FAT_MAGIC: u32 = 0xcafe_babe;
    let u32_at = |i: usize| {
        bytes
            .get(i..i + 4)
            .map(|b| u32::from_be_bytes([b[0], b[1], b[2], b[3]]))
    };
    if u32_at(0)? != FAT_MAGIC {
        return None;
    }
    // Each fat_arch: cputype, cpusubtype, offset, size, align (20 bytes).
    (0..u32_at(4)? as usize)
        .map(|i| u32_at(8 + 20 * i))
        .collect()
}
