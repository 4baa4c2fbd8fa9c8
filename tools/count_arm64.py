#!/usr/bin/python3
"""Counts the aarch64 instructions of each policy call (docs/arm64.md, "Cost on the device").

Runs the cross-built cdds_replay under qemu-aarch64 with its translation and execution logs
(-d in_asm,exec,nochain: every translated block once with its instructions, then one line per
block executed, chaining off so that none is skipped) streamed through a pipe, and adds up the
instructions executed between two entries into Policy::act_scan: one interval per control call
(the call and the replay loop's bookkeeping around it; the first and the last interval, loading
and writing, are dropped). Attributes them to the functions of cdds_replay (inlined code counts
to its caller; code of the shared libraries, libc, libm and libstdc++, as one entry).
This counts instructions; it times nothing (a time under emulation is no device time).

  tools/count_arm64.py ARM64_BUILD_DIR POLICY.h5 RECORDING.cddsrec [--top N] [--calls N]

--calls N counts the first N calls of the recording only (counting takes about 2 s of this
machine per call).
"""
import bisect
import os
import statistics
import subprocess
import sys
import tempfile


def fail(message):
    print("count_arm64: " + message, file=sys.stderr)
    sys.exit(1)


def first_calls(path, n, out):
    """Writes the header and the first n calls of a recording (docs/formats.md) to out."""
    with open(path, "rb") as f:
        data = f.read()
    if data[:8] != b"cddsrec\0":
        fail(path + ": not a cdds recording")
    beams = int.from_bytes(data[12:16], "little")
    at, calls = 16, 0
    while at < len(data) and calls < n:
        at += 1 + {1: 4 * beams + 57, 4: 8}.get(data[at], 0)
        calls += 1
    with open(out, "wb") as f:
        f.write(data[:at])
    return out


def symbols(binary):
    """(start addresses, names) of the binary's functions, sorted, demangled."""
    out = subprocess.run(["aarch64-linux-gnu-nm", "-C", "--defined-only", "-n", binary],
                         check=True, capture_output=True, text=True).stdout
    starts, names = [], []
    for line in out.splitlines():
        parts = line.split(" ", 2)
        if len(parts) == 3 and parts[1] in "tTwW":
            starts.append(int(parts[0], 16))
            names.append(parts[2])
    return starts, names


# The parts of a call, by function name (inlined code counts to its caller).
GROUPS = [
    # FootprintGuard and its parts (footprint_guard.hpp lists them), the candidates' sort.
    ("guard (FootprintGuard, FreeSpace)", ("cdds::deploy::FootprintGuard", "cdds::deploy::FreeSpace",
                                            "cdds::deploy::GuardOdometry", "cdds::deploy::ScanReturns",
                                            "cdds::deploy::PointMemory", "cdds::deploy::Clearance",
                                            "cdds::deploy::PredictedPath", "cdds::deploy::SeenSpace",
                                            "cdds::deploy::BackUp", "cdds::deploy::MotorStep",
                                            "cdds::deploy::command_candidates",
                                            "void std::__introsort_loop<cdds::deploy::CommandCandidate",
                                            "void std::__insertion_sort<cdds::deploy::CommandCandidate")),
    ("actor (Policy::forward, Eigen)", ("cdds::deploy::Policy::forward", "cdds::deploy::Policy::activate",
                                        "Eigen::", "float Eigen::")),
    ("observation, filter, arbitration (Policy::act_scan, finish, bin_scan, ...)",
     ("cdds::deploy::Policy::", "cdds::deploy::bin_scan", "cdds::deploy::fill_observation",
      "cdds::deploy::BinHistory", "cdds::deploy::nearest_range")),
    ("replay loop (record_step, copies)", ("cdds::deploy::record_step", "cdds::deploy::replay",
                                           "std::", "void std::", "cdds::deploy::RecordedCall")),
    ("shared libraries (libc, libm, libstdc++)", ("(shared libraries)",)),
]


def group(name):
    for g, prefixes in GROUPS:
        if name.startswith(prefixes):
            return g
    return "other"


def main():
    args = sys.argv[1:]
    top, first = 15, 0
    for flag in ("--top", "--calls"):
        if flag in args:
            i = args.index(flag)
            if i + 1 >= len(args) or not args[i + 1].isdigit():
                fail(flag + ": expected a count")
            if flag == "--top":
                top = int(args[i + 1])
            else:
                first = int(args[i + 1])
            del args[i:i + 2]
    if len(args) != 3:
        fail("usage: tools/count_arm64.py ARM64_BUILD_DIR POLICY.h5 RECORDING.cddsrec "
             "[--top N] [--calls N]")
    build, policy, recording = args
    binary = os.path.join(build, "cdds_replay")
    if not os.path.exists(binary):
        fail(binary + ": not found (tools/build_arm64.sh builds it)")
    root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    sysroot = subprocess.run([os.path.join(root, "tools/arm64_sysroot.sh"), "--path"],
                             check=True, capture_output=True, text=True).stdout.strip()
    starts, names = symbols(binary)
    act = [s for s, n in zip(starts, names) if n.startswith("cdds::deploy::Policy::act_scan(")]
    if len(act) != 1:
        fail(binary + ": no single Policy::act_scan symbol")

    tmp = tempfile.mkdtemp()
    if first > 0:
        recording = first_calls(recording, first, os.path.join(tmp, "first.cddsrec"))
    fifo = os.path.join(tmp, "log")
    os.mkfifo(fifo)
    qemu = subprocess.Popen(["qemu-aarch64", "-L", sysroot, "-d", "page,in_asm,exec,nochain", "-D",
                             fifo, binary, policy, recording, os.path.join(tmp, "out.cddsrec")])
    insns = {}     # block start pc (16 hex digits) -> instructions in it (last translation)
    executed = {}  # block start pc -> times executed within the counted calls
    calls = []     # instructions per interval between two act_scan entries
    base = end = act_key = None
    interval = {}  # block start pc -> times executed in the interval under way
    block_pc, block_n = None, 0
    with open(fifo, "r", errors="replace") as log:
        for line in log:
            if line.startswith("Trace "):
                # Trace 0: HOSTPTR [CS_BASE/PC/FLAGS/CFLAGS]: 16 hex digits of pc after cs_base.
                i = line.index("[") + 18
                key = line[i:i + 16]
                if key == act_key:
                    # An interval closes: [0] is start-up, [1] the first call (lazy binding
                    # of the shared libraries' functions): both left out.
                    calls.append(sum(insns.get(k, 0) * v for k, v in interval.items()))
                    if len(calls) >= 3:
                        for k, v in interval.items():
                            executed[k] = executed.get(k, 0) + v
                    interval = {}
                interval[key] = interval.get(key, 0) + 1
            elif line.startswith("0x"):
                if block_pc is None:
                    block_pc = "%016x" % int(line[2:line.index(":")], 16)
                block_n += 1
            elif block_pc is not None:
                insns[block_pc] = block_n
                block_pc, block_n = None, 0
            elif line.startswith("start_code"):
                base = int(line.split()[1], 16)  # where qemu loaded the (PIE) binary
                act_key = "%016x" % (base + act[0])
            elif line.startswith("end_code"):
                end = int(line.split()[1], 16)
    if qemu.wait() != 0:
        fail("cdds_replay failed under qemu")
    os.unlink(fifo)
    # The last interval (the last call, writing, exit) never closed: left out too.
    if len(calls) < 4:
        fail(recording + ": fewer than 2 calls counted")
    counted = calls[2:]
    by_function = {}
    total = 0
    for key, times in executed.items():
        pc = int(key, 16)
        n = insns.get(key, 0) * times
        total += n
        i = bisect.bisect_right(starts, pc - base) - 1
        name = names[i] if base <= pc < end and i >= 0 else "(shared libraries)"
        by_function[name] = by_function.get(name, 0) + n
    groups = {}
    for name, n in by_function.items():
        g = group(name)
        groups[g] = groups.get(g, 0) + n
    counted.sort()
    print(f"{os.path.basename(recording)}: {len(counted)} calls; aarch64 instructions per call: "
          f"median {statistics.median(counted):.0f}, mean {statistics.mean(counted):.0f}, "
          f"p90 {counted[int(0.9 * (len(counted) - 1))]}, max {counted[-1]}, min {counted[0]}")
    print("per call, by part (mean):")
    for g, n in sorted(groups.items(), key=lambda x: -x[1]):
        print(f"  {n / len(counted):10.0f}  {g}")
    print(f"profile over {total} instructions (share, function):")
    for name, n in sorted(by_function.items(), key=lambda x: -x[1])[:top]:
        print(f"  {100.0 * n / total:5.1f} %  {name[:110]}")


if __name__ == "__main__":
    main()
