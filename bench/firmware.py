"""The firmware core's control ticks in CPU cycles: bench/core_ticks.c built with avr-gcc for
an ATmega1284P (16-bit int, 16 MHz) and run in simavr, against today's core and a baseline
core from git (0.29.0's, whose ALIGN scored its sector fit by counting every reading of the
sweep for each candidate way), in the same run. Per phase of one MOVE and one ALIGN among
rough cubes: ticks, the most cycles a tick took and the mean, with the ratio to the baseline.
The control period is 10 ms: 160,000 cycles at 16 MHz.
Run: python -m bench.firmware [--baseline REV]"""

from __future__ import annotations

import argparse
import re
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

from bench.common import machine

REPO = Path(__file__).resolve().parent.parent
CORE = REPO / "hardware" / "firmware" / "core"
PROGRAM = Path(__file__).resolve().parent / "core_ticks.c"
HARNESS = REPO / "tests" / "hardware"  # harness_out.h: the programs' output over USART0
BASELINE_COMMIT = "a2f2945"  # 0.29.0: firmware core c7
CLOCK_HZ = 16_000_000
PERIOD_CYCLES = CLOCK_HZ // 100  # the control period, 10 ms
PHASES = {1: "start", 2: "turn", 3: "settle", 5: "drive", 6: "run-in", 9: "sweep", 10: "turn back"}
Row = tuple[int, int, int]  # ticks, most cycles a tick, cycles in all


def baseline_core(revision: str, into: Path) -> Path | None:
    """The core's C files at `revision`, written under `into`; None without the history."""
    into.mkdir()
    for source in sorted(CORE.glob("*.c")):
        try:
            text = subprocess.run(
                ["git", "show", f"{revision}:hardware/firmware/core/{source.name}"],
                capture_output=True, text=True, check=True, cwd=REPO,
            ).stdout  # fmt: skip
        except (OSError, subprocess.CalledProcessError):
            return None
        (into / source.name).write_text(text, encoding="utf-8")
    return into


def tick_cycles(core: Path, work: Path) -> dict[tuple[str, int], Row]:
    """(job, phase) -> (ticks, most cycles, cycles in all) for the core in `core`."""
    elf = work / f"{core.name}.elf"
    subprocess.run(
        ["avr-gcc", "-mmcu=atmega1284p", "-Os", "-fwrapv", "-std=gnu99", f"-I{core}",
         f"-I{HARNESS}", "-o", str(elf), str(PROGRAM)],
        check=True,
    )  # fmt: skip
    done = subprocess.run(
        ["simavr", "-m", "atmega1284p", "-f", str(CLOCK_HZ), str(elf)],
        capture_output=True, text=True, timeout=300, check=False,
    )  # fmt: skip
    rows: dict[tuple[str, int], Row] = {}
    for raw in (done.stdout + done.stderr).splitlines():
        words = re.sub(r"\x1b\[[0-9;]*m", "", raw).rstrip(".").split()
        if len(words) == 5 and words[0] in ("move", "align"):
            job, phase, ticks, most, spent = words[0], *(int(w) for w in words[1:])
            rows[(job, phase)] = (ticks, most, spent)
    if not rows:
        raise SystemExit(f"bench.firmware: {elf.name} printed no ticks in simavr")
    return rows


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument(
        "--baseline", default=BASELINE_COMMIT, help="git revision of the baseline core"
    )
    args = parser.parse_args()
    missing = [tool for tool in ("avr-gcc", "simavr") if shutil.which(tool) is None]
    if missing:
        sys.exit(f"bench.firmware: {' and '.join(missing)} not installed "
                 "(apt-get install gcc-avr avr-libc simavr)")  # fmt: skip
    print(f"machine: {machine()}; the core on a simulated ATmega1284P at 16 MHz (simavr)")
    with tempfile.TemporaryDirectory() as tmp:
        work = Path(tmp)
        today = tick_cycles(CORE, work)
        old_core = baseline_core(args.baseline, work / "baseline")
        before = tick_cycles(old_core, work) if old_core is not None else {}
    if old_core is None:
        print(f"baseline {args.baseline}: not in this checkout's history; today's core alone")
    print(f"{'job':6} {'phase':10} {'ticks':>6} {'most cycles':>12} {'mean':>7}   baseline")
    for (job, phase), (ticks, most, spent) in today.items():
        was = before.get((job, phase))
        then = "" if was is None else (
            f"most {was[1]:>7,}, mean {was[2] // max(was[0], 1):>6,} (x{most / max(was[1], 1):.2f})"
        )  # fmt: skip
        name = PHASES.get(phase, str(phase))
        print(f"{job:6} {name:10} {ticks:>6} {most:>12,} {spent // max(ticks, 1):>7,}   {then}")
    worst = max(row[1] for row in today.values())
    print(f"the longest tick: {worst:,} cycles, {worst / CLOCK_HZ * 1e3:.2f} ms at 16 MHz "
          f"({worst / PERIOD_CYCLES:.0%} of the 10 ms control period)")  # fmt: skip
    if before:
        old = max(row[1] for row in before.values())
        print(f"baseline's longest tick: {old:,} cycles, {old / CLOCK_HZ * 1e3:.2f} ms "
              f"({old / PERIOD_CYCLES:.0%} of the period); today x{worst / old:.2f}")  # fmt: skip


if __name__ == "__main__":
    main()
