"""Checks of the release artifacts of scripts/dist, by reading the binaries
themselves (ELF through pyelftools, PE through pefile), not by loading them:

- every FMU binary is the platform its folder names (ELF x86_64 / AArch64,
  PE x86-64), exports the same fmi2* and fmi3* functions as the reference
  library (the host build, whose exports the Rust tests check one by one),
  needs no GLIBC symbol version newer than 2.17 (Linux) and imports only
  functions of the list of what Windows ships (WINDOWS_IMPORTS), none newer
  than the Windows the README promises (Windows 10);
- the wheel is tagged manylinux 2.17 and its extension module needs no
  GLIBC symbol newer than 2.17;
- SHA256SUMS lists every artifact with its digest.

Usage: python scripts/artifacts.py [--no-wheel] DIST_DIR REFERENCE_LIB.so
(exit status 1 and one line per problem when anything fails). The tests
(tests/test_dist.py) import the functions.
"""

from __future__ import annotations

import hashlib
import io
import re
import sys
import zipfile
from dataclasses import dataclass, field
from pathlib import Path

# manylinux2014: the oldest glibc the Linux binaries may need
GLIBC_BASELINE = (2, 17)

# FMI 3.0 platform tuple or FMI 2.0 folder -> (binary format, machine)
PLATFORM_MACHINE = {
    "x86_64-linux": ("ELF", "EM_X86_64"),
    "linux64": ("ELF", "EM_X86_64"),
    "aarch64-linux": ("ELF", "EM_AARCH64"),
    "x86_64-windows": ("PE", "AMD64"),
    "win64": ("PE", "AMD64"),
}

# Windows versions, as (major, minor): what the imports below need.
WINDOWS_7, WINDOWS_8, WINDOWS_10 = (6, 1), (6, 2), (10, 0)
WINDOWS_NAMES = {WINDOWS_7: "Windows 7", WINDOWS_8: "Windows 8", WINDOWS_10: "Windows 10"}
# The oldest Windows the binaries must run on: what README.md says of them
# (x86_64 Windows 10 or newer, the minimum of Rust's x86_64-pc-windows-gnu
# target).
WINDOWS_MINIMUM = WINDOWS_10

# What Windows ships of what the Windows binary imports: DLL -> {the first
# Windows that has them: functions}, after Microsoft's "minimum supported
# client" of each function. Only the functions the release binary imports
# are listed (all those of Windows 7 or older under WINDOWS_7): an import
# missing here is reported, to be looked up and added, so that no new
# requirement (a Rust release that calls a newer function) goes unseen.
# The MinGW target of zig links the Universal C Runtime through its API
# sets, part of Windows since Windows 10 (older versions need an update).
WINDOWS_IMPORTS: dict[str, dict[tuple[int, int], str]] = {
    "kernel32.dll": {
        WINDOWS_7: """
            AddVectoredExceptionHandler CancelIo CloseHandle CompareStringOrdinal CopyFileExW CreateDirectoryW
            CreateEventW CreateFileMappingA CreateFileW CreateHardLinkW CreatePipe CreateProcessW
            CreateSymbolicLinkW CreateThread CreateToolhelp32Snapshot CreateWaitableTimerExW DeleteCriticalSection
            DeleteFileW DeleteProcThreadAttributeList DeviceIoControl DuplicateHandle EnterCriticalSection
            ExitProcess FindClose FindFirstFileExW FindNextFileW FlushFileBuffers FormatMessageW
            FreeEnvironmentStringsW GetCommandLineW GetConsoleMode GetConsoleOutputCP GetCurrentDirectoryW
            GetCurrentProcess GetCurrentProcessId GetCurrentThread GetCurrentThreadId GetEnvironmentStringsW
            GetEnvironmentVariableW GetExitCodeProcess GetFileAttributesW GetFileInformationByHandle
            GetFileInformationByHandleEx GetFileSizeEx GetFileType GetFinalPathNameByHandleW GetFullPathNameW
            GetLastError GetModuleFileNameW GetModuleHandleA GetModuleHandleW GetOverlappedResult GetProcAddress
            GetProcessHeap GetProcessId GetStdHandle GetSystemDirectoryW GetSystemInfo GetTempPathW
            GetTimeZoneInformationForYear GetWindowsDirectoryW HeapAlloc HeapFree HeapReAlloc
            InitOnceBeginInitialize InitOnceComplete InitializeCriticalSection InitializeProcThreadAttributeList
            LeaveCriticalSection LockFileEx MapViewOfFile Module32FirstW Module32NextW MoveFileExW
            MultiByteToWideChar QueryPerformanceCounter QueryPerformanceFrequency RaiseException ReadConsoleW
            ReadFile ReadFileEx RemoveDirectoryW RtlCaptureContext RtlLookupFunctionEntry RtlRestoreContext
            RtlUnwindEx RtlVirtualUnwind SetCurrentDirectoryW SetEnvironmentVariableW SetFileAttributesW
            SetFileInformationByHandle SetFilePointerEx SetFileTime SetHandleInformation SetLastError
            SetThreadStackGuarantee SetWaitableTimer Sleep SleepEx SwitchToThread TerminateProcess TlsAlloc
            TlsFree TlsGetValue TlsSetValue UnlockFile UnmapViewOfFile UpdateProcThreadAttribute VirtualProtect
            VirtualQuery WaitForMultipleObjects WaitForSingleObject WideCharToMultiByte WriteConsoleW WriteFileEx
            lstrlenW
        """,
        WINDOWS_8: "GetSystemTimePreciseAsFileTime",
    },
    "ntdll.dll": {
        WINDOWS_7: "NtCreateFile NtCreateNamedPipeFile NtOpenFile NtReadFile NtWriteFile RtlNtStatusToDosError",
    },
    "ws2_32.dll": {
        WINDOWS_7: """
            WSACleanup WSADuplicateSocketW WSAGetLastError WSARecv WSASend WSASocketW WSAStartup accept bind
            closesocket connect freeaddrinfo getaddrinfo getpeername getsockname getsockopt ioctlsocket listen recv
            recvfrom select send sendto setsockopt shutdown
        """,
        WINDOWS_8: "GetHostNameW",
    },
    "userenv.dll": {WINDOWS_7: "GetUserProfileDirectoryW"},
    "api-ms-win-core-synch-l1-2-0.dll": {WINDOWS_8: "WaitOnAddress WakeByAddressAll WakeByAddressSingle"},
    # Rust's random keys (HashMap): absent from Windows 7, whose Rust target
    # (x86_64-win7-windows-gnu) calls RtlGenRandom instead.
    "bcryptprimitives.dll": {WINDOWS_10: "ProcessPrng"},
    "api-ms-win-crt-runtime-l1-1-0.dll": {
        WINDOWS_10: "_execute_onexit_table _exit _initialize_onexit_table _initterm _initterm_e _register_onexit_function abort",
    },
    "api-ms-win-crt-string-l1-1-0.dll": {WINDOWS_10: "strlen strncmp"},
    "api-ms-win-crt-math-l1-1-0.dll": {WINDOWS_10: "pow"},
    "api-ms-win-crt-stdio-l1-1-0.dll": {WINDOWS_10: "__acrt_iob_func __stdio_common_vfprintf fflush fwrite"},
    "api-ms-win-crt-heap-l1-1-0.dll": {WINDOWS_10: "calloc free"},
}


def windows_version_of(dll: str, function: str) -> tuple[int, int] | None:
    """The first Windows that ships `function` of `dll` (WINDOWS_IMPORTS),
    or None when the list does not know it."""
    for version, names in WINDOWS_IMPORTS.get(dll.lower(), {}).items():
        if function in names.split():
            return version
    return None


@dataclass
class Binary:
    """What the checks need of one shared library."""

    format: str  # "ELF" or "PE"
    machine: str  # EM_X86_64, EM_AARCH64, AMD64
    exports: set[str] = field(default_factory=set)
    glibc: list[tuple[int, ...]] = field(default_factory=list)  # GLIBC_x.y versions needed
    imports: set[str] = field(default_factory=set)  # DLLs (PE) or DT_NEEDED (ELF)
    functions: set[tuple[str, str]] = field(default_factory=set)  # (DLL, function) imported (PE)

    def fmi_exports(self) -> set[str]:
        return {s for s in self.exports if s.startswith(("fmi2", "fmi3"))}

    def newest_glibc(self) -> tuple[int, ...] | None:
        return max(self.glibc) if self.glibc else None


def read_binary(data: bytes) -> Binary:
    """Reads an ELF or PE shared library from its bytes."""
    if data[:4] == b"\x7fELF":
        return _read_elf(data)
    if data[:2] == b"MZ":
        return _read_pe(data)
    raise ValueError("neither ELF nor PE")


def _read_elf(data: bytes) -> Binary:
    from elftools.elf.dynamic import DynamicSection
    from elftools.elf.elffile import ELFFile
    from elftools.elf.gnuversions import GNUVerNeedSection

    elf = ELFFile(io.BytesIO(data))
    b = Binary("ELF", elf["e_machine"])
    dynsym = elf.get_section_by_name(".dynsym")
    for s in dynsym.iter_symbols() if dynsym is not None else []:
        if (
            s["st_shndx"] != "SHN_UNDEF"
            and s["st_info"]["bind"] in ("STB_GLOBAL", "STB_WEAK")
            and s["st_info"]["type"] == "STT_FUNC"
        ):
            b.exports.add(s.name)
    for sec in elf.iter_sections():
        if isinstance(sec, GNUVerNeedSection):
            for _, auxes in sec.iter_versions():
                for aux in auxes:
                    m = re.fullmatch(r"GLIBC_(\d+(?:\.\d+)*)", aux.name)
                    if m:
                        b.glibc.append(tuple(int(x) for x in m.group(1).split(".")))
        elif isinstance(sec, DynamicSection):
            b.imports.update(t.needed for t in sec.iter_tags() if t.entry.d_tag == "DT_NEEDED")
    return b


def _read_pe(data: bytes) -> Binary:
    import pefile

    pe = pefile.PE(data=data)
    machine = pefile.MACHINE_TYPE.get(pe.FILE_HEADER.Machine, hex(pe.FILE_HEADER.Machine))
    b = Binary("PE", machine.removeprefix("IMAGE_FILE_MACHINE_"))
    exports = getattr(pe, "DIRECTORY_ENTRY_EXPORT", None)
    for s in exports.symbols if exports is not None else []:
        if s.name:
            b.exports.add(s.name.decode())
    for entry in getattr(pe, "DIRECTORY_ENTRY_IMPORT", []):
        dll = entry.dll.decode().lower()
        b.imports.add(dll)
        # by name, or by ordinal (`#N`, which no list names)
        b.functions.update((dll, i.name.decode() if i.name else f"#{i.ordinal}") for i in entry.imports)
    return b


def windows_needed(b: Binary) -> tuple[tuple[int, int], list[str], list[str]]:
    """What a Windows binary needs: the newest Windows version of its
    imports, the DLLs whose imports need it (`dll!function` for one
    function), and the imports (`dll!function`) the list of what Windows
    ships does not know."""
    newest, needing, unknown = WINDOWS_7, {}, []
    for dll, function in sorted(b.functions):
        version = windows_version_of(dll, function)
        if version is None:
            unknown.append(f"{dll}!{function}")
            continue
        if version > newest:
            newest, needing = version, {}
        if version == newest:
            needing.setdefault(dll, []).append(function)
    why = [f"{d}!{f[0]}" if len(f) == 1 else f"{d} ({len(f)} functions)" for d, f in sorted(needing.items())]
    return newest, why if newest > WINDOWS_7 else [], unknown


def check_binary(where: str, folder: str, b: Binary, reference: set[str]) -> list[str]:
    """Problems of library `b` found at `where` in platform folder `folder`."""
    problems = []
    want = PLATFORM_MACHINE.get(folder)
    if want is None:
        return [f"{where}: unknown platform folder {folder}"]
    if (b.format, b.machine) != want:
        problems.append(f"{where}: is {b.format} {b.machine}, {folder} needs {want[0]} {want[1]}")
    fmi = b.fmi_exports()
    if not reference:
        problems.append(f"{where}: the reference library exports no fmi2*/fmi3* function")
    if fmi != reference:
        missing, extra = sorted(reference - fmi), sorted(fmi - reference)
        problems.append(f"{where}: exports differ from the reference: missing {missing[:8]}, extra {extra[:8]}")
    newest = b.newest_glibc()
    if newest is not None and newest > GLIBC_BASELINE:
        problems.append(
            f"{where}: needs GLIBC_{'.'.join(map(str, newest))}, newer than the baseline "
            f"GLIBC_{'.'.join(map(str, GLIBC_BASELINE))}"
        )
    if b.format == "PE":
        foreign = sorted(d for d in b.imports if d not in WINDOWS_IMPORTS)
        if foreign:
            problems.append(f"{where}: imports DLLs that Windows does not ship: {foreign}")
        newest, why, unknown = windows_needed(b)
        unknown = [u for u in unknown if u.split("!")[0] in WINDOWS_IMPORTS]
        if unknown:
            problems.append(
                f"{where}: imports functions the list of what Windows ships does not know (look up the first "
                f"Windows that has each, add it to WINDOWS_IMPORTS in scripts/artifacts.py): {unknown[:8]}"
            )
        if newest > WINDOWS_MINIMUM:
            problems.append(
                f"{where}: needs {WINDOWS_NAMES[newest]} ({', '.join(why[:4])}), newer than the "
                f"{WINDOWS_NAMES[WINDOWS_MINIMUM]} the README promises"
            )
    return problems


def fmu_binaries(fmu: Path) -> dict[str, bytes]:
    """binaries/<folder>/<file> entries of an FMU: folder -> bytes."""
    with zipfile.ZipFile(fmu) as z:
        return {
            n.split("/")[1]: z.read(n)
            for n in z.namelist()
            if n.startswith("binaries/") and n.count("/") == 2 and not n.endswith("/")
        }


def check_fmu(fmu: Path, reference: set[str]) -> list[str]:
    """Problems of every binary of FMU `fmu`."""
    bins = fmu_binaries(fmu)
    if not bins:
        return [f"{fmu.name}: no binaries"]
    problems = []
    for folder, data in sorted(bins.items()):
        try:
            b = read_binary(data)
        except ValueError as e:
            problems.append(f"{fmu.name}: binaries/{folder}: {e}")
            continue
        problems += check_binary(f"{fmu.name}: binaries/{folder}", folder, b, reference)
    return problems


def check_wheel(wheel: Path) -> list[str]:
    """Problems of a manylinux wheel: its tag and its extension modules."""
    problems = []
    # the platform tags: the last dash-separated field, dot-separated
    tags = set(wheel.name.removesuffix(".whl").rsplit("-", 1)[-1].split("."))
    if "manylinux_2_17_x86_64" not in tags:
        problems.append(f"{wheel.name}: not tagged manylinux_2_17_x86_64 (tags {sorted(tags)})")
    with zipfile.ZipFile(wheel) as z:
        exts = [n for n in z.namelist() if re.search(r"\.so(\.\d+)*$", n)]
        if not exts:
            problems.append(f"{wheel.name}: no extension module")
        for n in exts:
            b = read_binary(z.read(n))
            newest = b.newest_glibc()
            if (b.format, b.machine) != ("ELF", "EM_X86_64"):
                problems.append(f"{wheel.name}: {n} is {b.format} {b.machine}")
            if newest is not None and newest > GLIBC_BASELINE:
                problems.append(f"{wheel.name}: {n} needs GLIBC_{'.'.join(map(str, newest))}, newer than 2.17")
    return problems


def check_sums(dist: Path) -> list[str]:
    """Problems of dist/SHA256SUMS: every other file listed, digests right."""
    sums = dist / "SHA256SUMS"
    if not sums.is_file():
        return ["SHA256SUMS is missing"]
    listed = {}
    for line in sums.read_text().splitlines():
        digest, name = line.split(maxsplit=1)
        listed[name.lstrip("*")] = digest
    files = {p.name for p in dist.iterdir() if p.is_file() and p.name != "SHA256SUMS"}
    problems = [f"SHA256SUMS does not list {n}" for n in sorted(files - set(listed))]
    problems += [f"SHA256SUMS lists {n}, which is missing" for n in sorted(set(listed) - files)]
    for n in sorted(files & set(listed)):
        if hashlib.sha256((dist / n).read_bytes()).hexdigest() != listed[n]:
            problems.append(f"SHA256SUMS: wrong digest of {n}")
    return problems


def windows_summary(dist: Path) -> list[str]:
    """One line per Windows binary of the FMUs in `dist`: the Windows it
    needs and the imports that need it."""
    lines = []
    for fmu in sorted(dist.glob("*.fmu")):
        for folder, data in sorted(fmu_binaries(fmu).items()):
            b = read_binary(data)
            if b.format == "PE":
                newest, why, _ = windows_needed(b)
                lines.append(f"{fmu.name}: binaries/{folder} needs {WINDOWS_NAMES[newest]} ({', '.join(why)})")
    return lines


def check_dist(dist: Path, reference_lib: Path, wheel: bool = True) -> list[str]:
    """Every check of a dist/ folder; `reference_lib` is the host build;
    `wheel`: whether a wheel must be there."""
    reference = read_binary(reference_lib.read_bytes()).fmi_exports()
    problems = []
    fmus = sorted(dist.glob("*.fmu"))
    wheels = sorted(dist.glob("*.whl"))
    if not fmus:
        problems.append(f"{dist}: no FMU")
    if wheel and not wheels:
        problems.append(f"{dist}: no wheel")
    for fmu in fmus:
        problems += check_fmu(fmu, reference)
    for wheel in wheels:
        problems += check_wheel(wheel)
    return problems + check_sums(dist)


def main(argv: list[str]) -> int:
    args = argv[1:]
    if args == ["--glibc-baseline"]:
        print(".".join(map(str, GLIBC_BASELINE)))
        return 0
    wheel = "--no-wheel" not in args
    args = [a for a in args if a != "--no-wheel"]
    if len(args) != 2:
        print("usage: " + __doc__.split("Usage: ")[1].split("\n")[0], file=sys.stderr)
        return 2
    problems = check_dist(Path(args[0]), Path(args[1]), wheel=wheel)
    for p in problems:
        print(f"artifacts: {p}", file=sys.stderr)
    for line in windows_summary(Path(args[0])):
        print(f"artifacts: {line}")
    if not problems:
        print(
            f"artifacts: {args[0]} checked: binaries, exports, GLIBC <= 2.17, Windows imports, "
            f"{'wheel tag, ' if wheel else ''}SHA256SUMS"
        )
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
