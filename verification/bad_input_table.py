#!/usr/bin/python3
"""Runs every class of bad input against `simulate` and writes verification/BAD_INPUT.md.

  /usr/bin/python3 verification/bad_input_table.py [--simulate PATH] [--out FILE]

Run from anywhere; it works in the repository root, in the scratch folder build/bad_input
(removed and made afresh). The rule it checks: a bad input gives one clear line on stderr and
exit 2 (3 for internal and simulation errors), never a crash, a hang or a half-written output
folder. Each case is a shell command (bash, with $S the simulate binary, $W the scratch folder,
$R the scene reference_engine/scenes/r1_small.toml) and its expected exit code. Cases that need
root (tmpfs mounts, another user) are skipped without it, and say so in the table.
"""
import argparse
import json
import os
import shutil
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SCRATCH = "build/bad_input"  # relative to ROOT

# Rewrites a granular-fdr checkpoint of format 3 (the fuzz corpus' inelastic_small_n10.bin) and
# reseals its FNV-1a checksum: a valid checksum over hostile content, what a buggy writer or an
# adversary could produce (random damage is caught by the checksum).
# EDIT: version=V (header only, checksum kept)  n=V (disk count and x-array length)
#       zero (no disks at all)  cell0=V (cell index of disk 0)  overlap (disk 1 := disk 0)
#       below (disk 0 at z = 0.2)
CKPT_PY = r"""
import struct, sys
src, dst, edit = sys.argv[1], sys.argv[2], sys.argv[3]
b = bytearray(open(src, 'rb').read())
def fnv(data):
    h = 0xcbf29ce484222325
    for c in data:
        h ^= c
        h = (h * 0x100000001b3) & 0xffffffffffffffff
    return h
L = struct.unpack_from('<Q', b, 12)[0]
o = 20 + L + 8                          # the disk count n, after the scene text and next_sample
n = struct.unpack_from('<Q', b, o)[0]
arr = lambda k: o + 8 + k * (8 + 8 * n)  # k-th per-disk array (x z vx vz local_time last_collision
                                         # counter wall_draws rapid_collisions): size, then n values
cell = arr(9)
tail = cell + 8 + 4 * n + 2 * 21 * n     # after the cell indices and the two event arrays
key, _, val = edit.partition('=')
if key == 'version': struct.pack_into('<I', b, 8, int(val))
elif key == 'n':
    struct.pack_into('<Q', b, o, int(val, 0))
    struct.pack_into('<Q', b, arr(0), int(val, 0))
elif key == 'zero':
    b = b[:o] + struct.pack('<Q', 0) + struct.pack('<Q', 0) * 10 + b[tail:]
elif key == 'cell0': struct.pack_into('<I', b, cell + 8, int(val))
elif key == 'overlap':
    for k in range(5):                  # x z vx vz local_time of disk 1 := those of disk 0
        struct.pack_into('<d', b, arr(k) + 16, struct.unpack_from('<d', b, arr(k) + 8)[0])
elif key == 'below': struct.pack_into('<d', b, arr(1) + 8, 0.2)
if key != 'version': struct.pack_into('<Q', b, len(b) - 8, fnv(b[:-8]))
open(dst, 'wb').write(b)
"""

# Run once before the cases.
SETUP = """\
S=build/release/tools/simulate   # or --simulate PATH
W=build/bad_input
R=reference_engine/scenes/r1_small.toml
mkdir -p $W
cp reference_engine/fuzz/corpus/checkpoint/inelastic_small_n10.bin $W/ck.bin   # 10 disks, format 3
$S $R --set run.duration=10.0 --out $W/big --quiet                             # 200 disks, complete run
# ckpt.py (from verification/bad_input_table.py) as $W/ckpt.py; before each case: rm -rf $W/out
"""

FROM_OVERLAP = (
    "python3 $W/ckpt.py $W/ck.bin $W/overlap.bin overlap; "
    "printf '[initial]\\ncheckpoint = \"overlap.bin\"\\n' > $W/from_overlap.toml; "
    "sed -n '/^\\[system\\]/,/^$/p' $R | sed 's/particles = 200/particles = 10/' "
    ">> $W/from_overlap.toml; printf '[run]\\nduration = 1.0\\n' >> $W/from_overlap.toml; ")
IN_PROGRESS = ("rm -rf $W/inprog; cp -r reference_engine/fuzz/corpus/checkpoint $W/inprog; "
               "mv $W/inprog/inelastic_small_n10_in_progress.bin $W/inprog/checkpoint.bin; ")
ROFS = "mkdir -p $W/rofs; mount -t tmpfs -o size=1m,ro tmpfs $W/rofs; "
FULLFS = ("mkdir -p $W/fullfs; mount -t tmpfs -o size=64k tmpfs $W/fullfs; "
          "head -c 60000 /dev/zero > $W/fullfs/filler; ")
PLAIN = " --out $W/out --quiet"

# (bad input, command, expected exit, options). Options: "root": needs root; "several": one
# line per problem is the intended answer; "left": a folder that must be empty or absent
# afterwards (default $W/out); "note": said in the verdict.
CASES = [
    ("Scene file missing", "$S $W/no_such_scene.toml" + PLAIN, 2, {}),
    ("Scene path is a folder", "$S $W" + PLAIN, 2, {}),
    ("Scene file empty", ": > $W/empty.toml; $S $W/empty.toml" + PLAIN, 2, {"several": True}),
    ("Malformed TOML (unclosed table header)",
     "$S reference_engine/tests/bad_scenes/malformed.toml" + PLAIN, 2, {}),
    ("Malformed TOML (duplicate key)",
     "printf '[system]\\nparticles = 5\\nparticles = 6\\n' > $W/dup.toml; $S $W/dup.toml" + PLAIN,
     2, {}),
    ("Binary garbage instead of TOML",
     "printf '\\x00\\xff\\xfe\\x01GFDR' > $W/binary.toml; $S $W/binary.toml" + PLAIN, 2, {}),
    ("Invalid UTF-8",
     "printf '[system]\\nparticles = 5 # \\xc3\\x28\\n' > $W/utf8.toml; $S $W/utf8.toml" + PLAIN,
     2, {}),
    ("toml++ 3.3.0 UB trigger: U+032A",
     "printf '\\xcc\\xaa' > $W/tomlpp_ub1.toml; $S $W/tomlpp_ub1.toml" + PLAIN, 2,
     {"note": "undefined behaviour inside toml++ 3.3.0 (third party, found by fuzz_scene; "
              "the fuzz target skips these code points)"}),
    ("toml++ 3.3.0 UB trigger: bad table-header key",
     "printf '[~]\\n' > $W/tomlpp_ub2.toml; $S $W/tomlpp_ub2.toml" + PLAIN, 2,
     {"note": "a violated __builtin_assume inside toml++ 3.3.0 (third party, found by "
              "fuzz_scene; visible only with toml++'s asserts on)"}),
    ("Unknown key", "$S reference_engine/tests/bad_scenes/unknown_key.toml" + PLAIN, 2, {}),
    ("Unknown key (override)", "$S $R --set run.sede=2" + PLAIN, 2, {}),
    ("Unknown table",
     "printf '[sytem]\\nparticles = 5\\n' | cat - $R > $W/unknown_table.toml; "
     "$S $W/unknown_table.toml" + PLAIN, 2, {}),
    ("A table given as a value",
     "printf 'run = 5\\n' | cat - $R > $W/table_value.toml; $S $W/table_value.toml" + PLAIN, 2,
     {}),
    ("Wrong type: string for integer",
     "$S reference_engine/tests/bad_scenes/wrong_type.toml" + PLAIN, 2, {}),
    ("Wrong type: float for integer", "$S $R --set system.particles=1.5" + PLAIN, 2, {}),
    ("Wrong type: string for number", "$S $R --set system.width='\"wide\"'" + PLAIN, 2, {}),
    ("Wrong type: bool for number", "$S $R --set system.gravity=true" + PLAIN, 2, {}),
    ("Wrong enum value", "$S $R --set system.bottom_wall=sideways" + PLAIN, 2, {}),
    ("NaN", "$S reference_engine/tests/bad_scenes/nan_gravity.toml" + PLAIN, 2, {}),
    ("+inf", "$S $R --set run.duration=inf" + PLAIN, 2, {}),
    ("-inf", "$S $R --set system.width=-inf" + PLAIN, 2, {}),
    ("Negative duration", "$S reference_engine/tests/bad_scenes/negative_duration.toml" + PLAIN,
     2, {}),
    ("Negative temperature", "$S $R --set system.wall_temperature=-1.0" + PLAIN, 2, {}),
    ("Negative seed", "$S $R --set run.seed=-1" + PLAIN, 2, {}),
    ("Integer beyond int64", "$S $R --set run.seed=99999999999999999999" + PLAIN, 2, {}),
    ("Huge float for an integer field", "$S $R --set system.particles=1e75" + PLAIN, 2, {}),
    ("Unknown key with a huge float value", "$S $R --set run.sede=1e75" + PLAIN, 2, {}),
    ("r > 1", "$S reference_engine/tests/bad_scenes/restitution_above_one.toml" + PLAIN, 2, {}),
    ("r < 0", "$S reference_engine/tests/bad_scenes/restitution_negative.toml" + PLAIN, 2, {}),
    ("r = 0", "$S $R --set system.restitution=0.0" + PLAIN, 2, {}),
    ("r = 1 + 1 ulp", "$S $R --set system.restitution=1.0000000000000002" + PLAIN, 2, {}),
    ("L narrower than 4 cells", "$S reference_engine/tests/bad_scenes/too_narrow.toml" + PLAIN, 2,
     {}),
    ("L narrower than 4 cells of numerics.cell_size", "$S $R --set numerics.cell_size=6.0" + PLAIN,
     2, {}),
    ("N that cannot fit (closed box)",
     "$S reference_engine/tests/bad_scenes/too_many_disks.toml" + PLAIN, 2, {}),
    ("N = 0", "$S $R --set system.particles=0" + PLAIN, 2, {}),
    ("N above the 1e7 limit", "$S $R --set system.particles=20000000" + PLAIN, 2, {}),
    ("g = 0 without a top wall", "$S $R --set system.gravity=0.0" + PLAIN, 2, {}),
    ("Top wall below one diameter", "$S $R --set system.top_wall_height=1.0" + PLAIN, 2, {}),
    ("sample_interval > duration", "$S $R --set run.sample_interval=5000.0" + PLAIN, 2, {}),
    ("gravity_step incomplete",
     "printf '[gravity_step]\\ntime = 1.0\\n' | cat $R - > $W/step.toml; $S $W/step.toml" + PLAIN,
     2, {}),
    ("gravity_step makes g < 0",
     "printf '[gravity_step]\\ntime = 1.0\\ndelta = -1.0\\n' | cat $R - > $W/step2.toml; "
     "$S $W/step2.toml" + PLAIN, 2, {}),
    ("watchdog_collisions below 10", "$S $R --set collapse.watchdog_collisions=3" + PLAIN, 2, {}),
    ("Several problems at once", "$S $R --set system.restitution=2 --set run.duration=-1" + PLAIN,
     2, {"several": True}),
    ("Override without =", "$S $R --set system.restitution" + PLAIN, 2, {}),
    ("Override without table", "$S $R --set restitution=0.5" + PLAIN, 2, {}),
    ("Override of a non-table", "$S $W/table_value.toml --set run.duration=1" + PLAIN, 2, {}),
    ("No arguments", "$S", 2, {}),
    ("No --out", "$S $R --quiet", 2, {}),
    ("Unknown option", "$S $R --out $W/out --frobnicate", 2, {}),
    ("Scene and --restart together", "$S $R --restart $W/ck.bin" + PLAIN, 2, {}),
    ("Too many samples (sample_interval tiny)",
     "(ulimit -v 4000000; timeout 30 $S $R --set run.duration=1000.0 "
     "--set run.sample_interval=1e-7" + PLAIN + ")", 2, {}),
    ("sample_interval so small the sample count overflows",
     "(ulimit -v 4000000; timeout 60 $S $R --set run.duration=1.0 "
     "--set run.sample_interval=1e-300" + PLAIN + ")", 2, {}),
    ("Huge cell grid (numerics.grid_height)",
     "(ulimit -v 4000000; timeout 60 $S $R --set numerics.grid_height=1e9" + PLAIN + ")", 2, {}),
    ("Initial disks overlapping (initial.checkpoint)",
     FROM_OVERLAP + "$S $W/from_overlap.toml" + PLAIN, 2, {}),
    ("Initial disk out of the box (below the floor)",
     "python3 $W/ckpt.py $W/ck.bin $W/below.bin below; "
     "sed 's/overlap.bin/below.bin/' $W/from_overlap.toml > $W/from_below.toml; "
     "$S $W/from_below.toml" + PLAIN, 2, {}),
    ("Initial disks above a top wall",
     "sed 's/^width = 20.0/width = 20.0\\ntop_wall_height = 1.5/' $W/from_overlap.toml "
     "| sed 's/overlap.bin/ck.bin/' > $W/from_high.toml; $S $W/from_high.toml" + PLAIN, 2, {}),
    ("initial.checkpoint missing",
     "$S reference_engine/tests/bad_scenes/missing_checkpoint.toml" + PLAIN, 2, {}),
    ("initial.checkpoint with another N",
     "sed 's/particles = 10/particles = 12/; s/overlap.bin/ck.bin/' $W/from_overlap.toml "
     "> $W/from_other_n.toml; $S $W/from_other_n.toml" + PLAIN, 2, {}),
    ("Checkpoint missing", "$S --restart $W/no_such.bin" + PLAIN, 2, {}),
    ("Checkpoint empty", ": > $W/empty.bin; $S --restart $W/empty.bin" + PLAIN, 2, {}),
    ("Checkpoint path is a folder", "$S --restart $W" + PLAIN, 2, {}),
    ("Not a checkpoint",
     "printf 'this is not a checkpoint' > $W/garbage.bin; $S --restart $W/garbage.bin" + PLAIN, 2,
     {}),
    ("Checkpoint of another format version",
     "python3 $W/ckpt.py $W/ck.bin $W/v1.bin version=1; $S --restart $W/v1.bin" + PLAIN, 2, {}),
    ("Checkpoint truncated",
     "head -c 1000 $W/ck.bin > $W/truncated.bin; $S --restart $W/truncated.bin" + PLAIN, 2, {}),
    ("Checkpoint corrupted (one byte)",
     "cp $W/ck.bin $W/flipped.bin; printf '\\x55' | dd of=$W/flipped.bin bs=1 seek=600 "
     "conv=notrunc status=none; $S --restart $W/flipped.bin" + PLAIN, 2, {}),
    ("Checkpoint with the checksum resealed: disk count 2^61",
     "python3 $W/ckpt.py $W/ck.bin $W/n_huge.bin n=0x2000000000000000; "
     "$S --restart $W/n_huge.bin" + PLAIN, 2, {}),
    ("Checkpoint with the checksum resealed: 0 disks",
     "python3 $W/ckpt.py $W/ck.bin $W/n_zero.bin zero; $S --restart $W/n_zero.bin" + PLAIN, 2,
     {}),
    ("Checkpoint with the checksum resealed: cell index out of the grid",
     "python3 $W/ckpt.py $W/ck.bin $W/cell.bin cell0=4000000000; $S --restart $W/cell.bin" + PLAIN,
     2, {}),
    ("Restart with another N", "$S --restart $W/ck.bin --set system.particles=11" + PLAIN, 2, {}),
    ("Restart (200 disks) with another cell size",
     "$S --restart $W/big/checkpoint.bin --set numerics.cell_size=5.0 --set run.duration=100.0"
     + PLAIN, 2, {}),
    ("Restart (200 disks) with another wall temperature",
     "$S --restart $W/big/checkpoint.bin --set system.wall_temperature=0.01 "
     "--set run.duration=100.0" + PLAIN, 2, {}),
    ("Restart (200 disks) with another width",
     "$S --restart $W/big/checkpoint.bin --set system.width=40.0 --set run.duration=100.0" + PLAIN,
     2, {}),
    ("Restart (200 disks) with another gravity",
     "$S --restart $W/big/checkpoint.bin --set system.gravity=0.5 --set run.duration=10.0" + PLAIN,
     2, {}),
    ("Restart with a bad override", "$S --restart $W/ck.bin --set system.restitution=2" + PLAIN, 2,
     {}),
    ("Resume: folder missing", "$S --resume $W/no_such_run --quiet", 2, {"left": "$W/no_such_run"}),
    ("Resume: the run is complete", "$S --resume $W/big --quiet", 2, {"left": None}),
    ("Resume with an override (bad value)",
     IN_PROGRESS + "timeout 5 $S --resume $W/inprog --set system.restitution=2 --quiet", 2,
     {"left": None}),
    ("Checkpoint interval not positive", "$S $R --checkpoint-every -1" + PLAIN, 2,
     {"note": "CLI11 prints the upper bound, DBL_MAX, with all its 309 digits"}),
    ("In-progress checkpoint into a read-only folder",
     ROFS + "$S $R --set run.duration=100.0 --checkpoint-every 0.001 --out $W/rofs/out --quiet; "
     "s=$?; umount $W/rofs; exit $s", 2, {"root": True, "left": None}),
    ("In-progress checkpoint onto a full disk",
     FULLFS + "$S $R --set run.duration=100.0 --checkpoint-every 0.001 --out $W/fullfs/out "
     "--quiet; s=$?; ls -A $W/fullfs/out > $W/fullfs_ckpt_left.txt 2>&1; umount $W/fullfs; "
     "exit $s", 2, {"root": True, "listing": "$W/fullfs_ckpt_left.txt"}),
    ("Output folder missing (created)",
     "rm -rf $W/new; $S $R --set run.duration=1.0 --out $W/new/deep/out --quiet", 0,
     {"left": None, "created": "$W/new/deep/out/summary.json"}),
    ("Output path is a file", ": > $W/a_file; $S $R --set run.duration=1.0 --out $W/a_file --quiet",
     2, {"left": None}),
    ("Output parent is a file", "$S $R --set run.duration=1.0 --out $W/a_file/out --quiet", 2,
     {"left": None}),
    ("Output folder on a read-only file system",
     ROFS + "$S $R --set run.duration=1.0 --out $W/rofs/out --quiet; s=$?; umount $W/rofs; "
     "exit $s", 2, {"root": True, "left": None}),
    ("Output folder not writable (chmod 555, as a non-root user)",
     "mkdir -p $W/locked; chmod 555 $W/locked; setpriv --reuid=65534 --regid=65534 "
     "--clear-groups $S $R --set run.duration=1.0 --out $W/locked/out --quiet", 2,
     {"root": True, "left": "$W/locked/out"}),
    ("Full disk",
     FULLFS + "$S $R --set run.duration=100.0 --out $W/fullfs/out --quiet; s=$?; "
     "ls -A $W/fullfs/out > $W/fullfs_left.txt 2>&1; umount $W/fullfs; exit $s", 2,
     {"root": True, "listing": "$W/fullfs_left.txt"}),
    ("Simulation error: inelastic collapse, TC model off",
     "$S reference_engine/scenes/inelastic_small.toml --set system.restitution=0.05 "
     "--set collapse.tc_model_time=0.0 --set run.duration=100.0" + PLAIN, 3,
     {"note": "a simulation error"}),
    ("Equilibration negative", "$S $R --set run.equilibration=-1" + PLAIN, 2, {}),
    ("Equilibration not a number", "$S $R --set run.equilibration=nan" + PLAIN, 2, {}),
    ("Equilibration of the wrong type", "$S $R --set 'run.equilibration=\"long\"'" + PLAIN, 2, {}),
    ("Equilibration too long", "$S $R --set run.equilibration=2e10" + PLAIN, 2, {}),
    ("Gravity step after equilibration + duration",
     "$S $R --set run.duration=10 --set gravity_step.time=15 --set gravity_step.delta=0.01"
     + PLAIN, 2, {}),
    ("Restart with a bad equilibration",
     "$S --restart $W/big/checkpoint.bin --set run.equilibration=-3" + PLAIN, 2, {}),
    ("Restart overriding the system (refused)",
     "$S --restart $W/big/checkpoint.bin --set system.gravity=0.5" + PLAIN, 2, {}),
    ("Restart overriding the seed (refused)",
     "$S --restart $W/big/checkpoint.bin --set run.seed=5" + PLAIN, 2, {}),
    ("Restart overriding the numerics (refused)",
     "$S --restart $W/big/checkpoint.bin --set numerics.cell_size=5" + PLAIN, 2, {}),
    ("Resume of an in-progress checkpoint of format 3 or 4",
     IN_PROGRESS + "$S --resume $W/inprog --quiet", 2, {"left": None}),
]

# reproduce ($P), after the setup line REPRODUCE_SETUP; expected exits as for simulate.
REPRODUCE_SETUP = ("$P --scale tiny --figure 1 --threads 1 --no-plots --quiet --out $W/camp"
                   "   # a tiny campaign (seconds)")
REPRODUCE_CASES = [
    ("Unknown scale", "$P --scale bogus --out $W/out", 2, {}),
    ("Figure out of range", "$P --figure 12 --out $W/out", 2, {}),
    ("No threads", "$P --threads 0 --out $W/out", 2, {}),
    ("Campaign folder cannot be created",
     ": > $W/r_file; $P --scale tiny --figure 1 --quiet --out $W/r_file/camp", 2, {"left": None}),
    ("A campaign of another scale in --out", "$P --scale preview --figure 1 --out $W/camp", 2,
     {"left": None}),
    ("A campaign of another seed in --out", "$P --scale tiny --seed 2 --figure 1 --out $W/camp", 2,
     {"left": None}),
    ("A damaged campaign.json",
     "mkdir -p $W/out; printf 'garbage' > $W/out/campaign.json; $P --scale tiny --status "
     "--out $W/out", 2, {"left": None}),
    ("--status without a campaign", "$P --scale tiny --status --out $W/out", 2, {}),
    ("--status with --report-only", "$P --scale tiny --status --report-only --out $W/camp", 2,
     {"left": None}),
    ("--keep-earlier without --report-only",
     "$P --scale tiny --figure 1 --keep-earlier --out $W/out", 2, {}),
    ("A damaged file in the campaign (not an error: it counts as missing and is run again)",
     "printf 'garbage' > $(ls $W/camp/scenes/*/rung_1.bin | head -1); "
     "$P --scale tiny --figure 1 --status --out $W/camp | grep 'master to run'", 0,
     {"left": None, "stdout": True}),
]


def cell(text):
    """Markdown table cell: pipes escaped, lines joined with <br>."""
    return "<br>".join(text.replace("|", "\\|").splitlines())


def shell(command, env):
    return subprocess.run(["bash", "-c", command], cwd=ROOT, env=env, capture_output=True,
                          text=True, errors="replace")


def run_cases(cases, env, scratch, is_root):
    """The table's rows and the number of unexpected answers."""
    rows, failures = [], 0
    for number, (what, command, expected, options) in enumerate(cases, 1):
        if options.get("root") and not is_root:
            rows.append(f"| {number} | {cell(what)} | `{cell(command)}` | (not run: needs root) | "
                        f"- | {expected} | **not run** |")
            continue
        shutil.rmtree(os.path.join(scratch, "out"), ignore_errors=True)
        result = shell(command, env)
        printed = (result.stderr + result.stdout).replace(ROOT + "/", "").rstrip("\n")
        lines = [line for line in printed.splitlines() if line.strip()]
        problems = []
        if result.returncode != expected:
            problems.append(f"exit {result.returncode}, expected {expected}")
        if expected != 0:
            if not lines:
                problems.append("nothing printed")
            elif len(lines) > 1 and not options.get("several"):
                problems.append(f"{len(lines)} lines")
        left = options.get("left", "$W/out")
        if left:
            path = os.path.join(ROOT, left.replace("$W", SCRATCH))
            if os.path.isdir(path) and os.listdir(path):
                problems.append(f"{left} left behind: " + " ".join(sorted(os.listdir(path))))
        if "listing" in options:
            with open(os.path.join(ROOT, options["listing"].replace("$W", SCRATCH))) as f:
                listing = f.read()
            if listing.strip() and "No such file" not in listing:
                problems.append("left behind in the output folder: " + " ".join(listing.split()))
        if "created" in options:
            if not os.path.isfile(os.path.join(ROOT, options["created"].replace("$W", SCRATCH))):
                problems.append("no summary.json written")
        if problems:
            failures += 1
            verdict = "**UNEXPECTED**: " + "; ".join(problems)
        else:
            verdict = "**OK**"
            if options.get("several"):
                verdict += ": one line per problem (parse_scene reports all problems at once)"
        if options.get("note"):
            verdict += f"; {options['note']}"
        rows.append(f"| {number} | {cell(what)} | `{cell(command)}` | {cell(printed) or '(nothing)'} "
                    f"| {result.returncode} | {expected} | {verdict} |")
    return rows, failures


def binary(path):
    """The path relative to the repository root (as the table shows it), or None if absent."""
    relative = os.path.relpath(os.path.abspath(path), ROOT) if os.path.isabs(path) else path
    return relative if os.access(os.path.join(ROOT, relative), os.X_OK) else None


def setup_commands(text):
    """The shell lines of a setup block, without comments."""
    return "\n".join(line.split("#")[0] for line in text.splitlines() if not line.startswith("#"))


TABLE_HEAD = ["| # | Bad input | Command | Printed | Exit | Expected | Verdict |",
              "|---|---|---|---|---|---|---|"]


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--simulate", default="build/release/tools/simulate",
                        help="the binary (relative to the repository root or absolute)")
    parser.add_argument("--reproduce", default="build/release/tools/reproduce/reproduce",
                        help="its cases are skipped if this binary is absent")
    parser.add_argument("--out", default="verification/BAD_INPUT.md")
    args = parser.parse_args()
    simulate, reproduce = binary(args.simulate), binary(args.reproduce)
    if not simulate:
        sys.exit(f"bad_input_table: {args.simulate}: no such binary (build it: "
                 "cmake --build build/release --target simulate)")
    is_root = os.geteuid() == 0
    scratch = os.path.join(ROOT, SCRATCH)
    for mount in ("rofs", "fullfs"):  # left mounted by an interrupted run
        subprocess.run(["umount", os.path.join(scratch, mount)], capture_output=True)
    shutil.rmtree(scratch, ignore_errors=True)
    os.makedirs(scratch)
    env = dict(os.environ, S=simulate, P=reproduce or "false", W=SCRATCH,
               R="reference_engine/scenes/r1_small.toml", LC_ALL="C")
    with open(os.path.join(scratch, "ckpt.py"), "w") as f:
        f.write(CKPT_PY)
    setup = shell(setup_commands(SETUP.split("\n", 1)[1]), env)  # S comes from env
    if setup.returncode != 0:
        sys.exit("bad_input_table: setup failed:\n" + setup.stderr)
    with open(os.path.join(scratch, "big", "summary.json")) as f:
        version = json.load(f)["version"]
    reproduce_version = None
    try:
        rows, failures = run_cases(CASES, env, scratch, is_root)
        if reproduce:
            setup = shell(setup_commands(REPRODUCE_SETUP), env)
            if setup.returncode != 0:
                sys.exit("bad_input_table: reproduce setup failed:\n" + setup.stderr)
            with open(os.path.join(scratch, "camp", "versions.json")) as f:
                reproduce_version = json.load(f)[-1]
            reproduce_rows, reproduce_failures = run_cases(REPRODUCE_CASES, env, scratch, is_root)
            failures += reproduce_failures
    finally:
        for mount in ("rofs", "fullfs"):
            subprocess.run(["umount", os.path.join(scratch, mount)], capture_output=True)
        shutil.rmtree(scratch, ignore_errors=True)

    skipped = 0 if is_root else sum(1 for case in CASES if case[3].get("root"))
    out = [
        "# Bad input: every class, and what `simulate` and `reproduce` answer",
        "",
        f"Generated by `verification/bad_input_table.py` from `simulate` version {version}"
        + (f" and `reproduce` version {reproduce_version}" if reproduce_version else "")
        + ("" if is_root else ", not as root (the cases that need root were not run)")
        + ". Do not edit by hand; rerun it:",
        "",
        "```sh",
        "cmake --build build/release --target simulate reproduce",
        "/usr/bin/python3 verification/bad_input_table.py   # as root for the tmpfs and other-user cases",
        "```",
        "",
        "The rule: every bad input gives **one clear line and exit 2** (3 for internal and",
        "simulation errors): never a crash, a hang or a half-written output folder. A scene with",
        "several problems prints one line per problem (each naming the file, the field, the value",
        "and the valid range), so that a user fixing it sees them all at once. The fuzz targets",
        "(`reference_engine/fuzz/`, `tools/run_fuzz.sh`) cover the scene and checkpoint readers",
        "beyond these hand-made cases; CTest's `simulate_bad_input` runs a selection.",
        "",
        "Each command runs in bash from the repository root after the setup; \"Printed\" is",
        "everything it wrote (stderr, then stdout), \"Exit\" its `$?` (128 + signal for a crash;",
        "124 when `timeout` stopped it). **OK** = the expected exit, one line (or one per problem",
        "where that is the answer), and nothing left behind (the folder `$W/out` absent or empty",
        "after the case, nothing left on a full disk).",
        "",
        f"{len(CASES) + (len(REPRODUCE_CASES) if reproduce else 0)} cases, {failures} unexpected"
        + (f", {skipped} not run" if skipped else "") + ".",
        "",
        "## simulate",
        "",
        "```sh",
        SETUP.rstrip("\n"),
        "```",
        "",
        "`ckpt.py IN OUT EDIT` rewrites a checkpoint of format 3 and reseals its checksum (a valid",
        "checksum over hostile content: what a buggy writer or an adversary could produce; random",
        "damage is caught by the checksum); EDIT is `version=V`, `n=V` (disk count), `zero`,",
        "`cell0=V` (cell index of disk 0), `overlap` (disk 1 := disk 0) or `below` (disk 0 at",
        "z = 0.2). Its text is in the script.",
        "",
    ] + TABLE_HEAD + rows + ["", "## reproduce", ""]
    if reproduce:
        out += ["```sh", "P=build/release/tools/reproduce/reproduce   # or --reproduce PATH",
                REPRODUCE_SETUP, "```", ""] + TABLE_HEAD + reproduce_rows
    else:
        out += [f"Not run: {args.reproduce} was not built."]
    with open(os.path.join(ROOT, args.out), "w") as f:
        f.write("\n".join(out) + "\n")
    print(f"bad_input_table: {failures} unexpected -> {args.out}")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
