#!/usr/bin/env python3
"""dbc2c_check.py XCHECK SRCDIR WORKDIR - the DBC importer tools/dbc/hk_dbc2c.py.

  - its output for layouts.dbc and for servo_ctl.dbc (mapped to the servo plant with a rename,
    the plant's signals from `hilkit dbc servo --json`) is byte for byte the headers checked in
    beside this script, which test_p_cansig (every build) and cansig_xcheck (against cantools)
    compile: the tables the tool writes are the tables that pack exactly as cantools;
  - every construct hilkit cannot carry is refused: exit status 1, no header written, and the
    message names the message and the signal (or the option) concerned.
"""
import json
import os
import subprocess
import sys

XCHECK, SRC, WORK = sys.argv[1], sys.argv[2], sys.argv[3]
TOOL = os.path.join(SRC, "..", "..", "tools", "dbc", "hk_dbc2c.py")
fails = 0


def tool(*args):
    return subprocess.run([sys.executable, TOOL] + list(args), capture_output=True, text=True)


def same(generated, checked_in):
    global fails
    a, b = open(generated).read(), open(os.path.join(SRC, checked_in)).read()
    if a != b:
        print(f"MISMATCH {checked_in}: the tool writes something else now (regenerate it: "
              f"see tests/p_cansig/CMakeLists.txt)")
        fails += 1
    else:
        print(f"{checked_in}: identical to the tool's output ({len(a)} bytes)")


plant = os.path.join(WORK, "servo.json")
with open(plant, "w") as f:
    f.write(subprocess.run([XCHECK, "dbc", "servo", "--json"], capture_output=True, text=True, check=True).stdout)
json.load(open(plant))

out = os.path.join(WORK, "layouts_gen.h")
r = tool(os.path.join(SRC, "layouts.dbc"), "--name", "hk_layouts", "--out", out)
if r.returncode:
    sys.exit(r.stderr)
same(out, "layouts_gen.h")
out = os.path.join(WORK, "servo_ctl_gen.h")
r = tool(os.path.join(SRC, "servo_ctl.dbc"), "--plant", plant, "--rename", "voltage_cmd=u_a", "--node", "SERVO",
         "--name", "hk_servo_ctl", "--out", out)
if r.returncode:
    sys.exit(r.stderr)
same(out, "servo_ctl_gen.h")

HEAD = 'VERSION ""\n\nNS_ :\n\tCM_\n\tBA_DEF_\n\tBA_\n\tSIG_VALTYPE_\n\tSG_MUL_VAL_\n\nBS_:\n\nBU_: CTRL SERVO\n\n'
CASES = [
    ("extended multiplexing (SG_MUL_VAL_)",
     'BO_ 100 EXTMUX: 8 CTRL\n SG_ sel M : 0|8@1+ (1,0) [0|0] "" SERVO\n SG_ a m1 : 8|8@1+ (1,0) [0|0] "" SERVO\n'
     ' SG_ b m2 : 8|8@1+ (1,0) [0|0] "" SERVO\n\nSG_MUL_VAL_ 100 a sel 1-1, 3-4;\n', [], ["EXTMUX", "SG_MUL_VAL_"]),
    ("a multiplexed switch (nested multiplexing)",
     'BO_ 101 NESTED: 8 CTRL\n SG_ sel M : 0|8@1+ (1,0) [0|0] "" SERVO\n SG_ sub m1M : 8|8@1+ (1,0) [0|0] "" SERVO\n'
     ' SG_ x m2 : 16|8@1+ (1,0) [0|0] "" SERVO\n', [], ["NESTED", "sub"]),
    ("a switch with a scale",
     'BO_ 102 SCALEDMUX: 8 CTRL\n SG_ sel M : 0|8@1+ (2,0) [0|0] "" SERVO\n SG_ a m2 : 8|8@1+ (1,0) [0|0] "" SERVO\n',
     [], ["SCALEDMUX", "sel", "scale 1"]),
    ("a signed switch",
     'BO_ 103 SIGNEDMUX: 8 CTRL\n SG_ sel M : 0|8@1- (1,0) [0|0] "" SERVO\n SG_ a m2 : 8|8@1+ (1,0) [0|0] "" SERVO\n',
     [], ["SIGNEDMUX", "sel", "unsigned"]),
    ("a signal longer than 64 bits",
     'BO_ 104 LONG: 16 CTRL\n SG_ wide : 0|80@1+ (1,0) [0|0] "" SERVO\n', [], ["LONG", "wide"]),
    ("a zero scale",
     'BO_ 105 ZEROSCALE: 8 CTRL\n SG_ z : 0|8@1+ (0,0) [0|0] "" SERVO\n', [], ["ZEROSCALE", "z", "scale"]),
    ("a negative scale",
     'BO_ 106 NEGSCALE: 8 CTRL\n SG_ n : 0|8@1+ (-0.5,0) [0|0] "" SERVO\n', [], ["NEGSCALE", "n", "scale"]),
    ("more than 64 bytes",
     'BO_ 107 HUGE: 65 CTRL\n SG_ h : 0|8@1+ (1,0) [0|0] "" SERVO\n', [], ["HUGE"]),
    ("a frame mixing plant inputs and outputs",
     'BO_ 108 MIXED: 8 CTRL\n SG_ u_a : 0|16@1- (0.001,0) [0|0] "" SERVO\n SG_ theta_enc : 16|16@1- (0.001,0) [0|0] "" SERVO\n',
     ["--plant", plant], ["MIXED", "u_a", "theta_enc"]),
    ("a plant input fed twice",
     'BO_ 109 ONE: 8 CTRL\n SG_ u_a : 0|16@1- (0.001,0) [0|0] "" SERVO\n\nBO_ 110 TWO: 8 CTRL\n'
     ' SG_ volts : 0|16@1- (0.001,0) [0|0] "" SERVO\n', ["--plant", plant, "--rename", "volts=u_a"], ["TWO", "volts", "u_a", "ONE"]),
    ("--strict: a signal matching no plant signal",
     'BO_ 111 CMD: 8 CTRL\n SG_ u_a : 0|16@1- (0.001,0) [0|0] "" SERVO\n SG_ mode : 16|8@1+ (1,0) [0|0] "" SERVO\n',
     ["--plant", plant, "--strict"], ["CMD", "mode", "--strict"]),
    ("--rename: a DBC signal that is missing",
     'BO_ 112 CMD: 8 CTRL\n SG_ u_a : 0|16@1- (0.001,0) [0|0] "" SERVO\n', ["--plant", plant, "--rename", "volts=u_a"],
     ["volts", "no DBC signal"]),
    ("--rename: a plant signal that is missing",
     'BO_ 113 CMD: 8 CTRL\n SG_ volts : 0|16@1- (0.001,0) [0|0] "" SERVO\n', ["--plant", plant, "--rename", "volts=u_b"],
     ["volts", "u_b", "servo"]),
    ("--all-inputs: a plant input no signal feeds",
     'BO_ 114 FB: 8 SERVO\n SG_ theta_enc : 0|16@1- (0.001,0) [0|0] "" CTRL\n', ["--plant", plant, "--all-inputs"],
     ["u_a", "--all-inputs"]),
    ("a name that fits an input and an output without --node",
     'BO_ 115 AMBIG: 8 CTRL\n SG_ both : 0|16@1- (0.001,0) [0|0] "" SERVO\n', ["--plant", "AMBIG_JSON"],
     ["AMBIG", "both", "--node"]),
    ("cantools' own refusal (overlapping signals) passed on",
     'BO_ 116 OVERLAP: 8 CTRL\n SG_ a : 0|16@1+ (1,0) [0|0] "" SERVO\n SG_ b : 8|16@1+ (1,0) [0|0] "" SERVO\n',
     [], ["OVERLAP", "cantools"]),
]
ambig = os.path.join(WORK, "ambig.json")
with open(ambig, "w") as f:
    json.dump({"plant": "p", "inputs": [{"name": "both", "unit": "", "min": -1, "max": 1}],
               "outputs": [{"name": "both", "unit": "", "min": -1, "max": 1}]}, f)
for what, body, args, words in CASES:
    dbc = os.path.join(WORK, "refuse.dbc")
    with open(dbc, "w") as f:
        f.write(HEAD + body)
    hdr = os.path.join(WORK, "refuse.h")
    if os.path.exists(hdr):
        os.remove(hdr)
    args = [ambig if a == "AMBIG_JSON" else a for a in args]
    r = tool(dbc, "--out", hdr, *args)
    missing = [w for w in words if w not in r.stderr]
    if r.returncode != 1 or missing or os.path.exists(hdr):
        print(f"MISMATCH refusal of {what}: exit {r.returncode}, header written {os.path.exists(hdr)}, "
              f"missing {missing} in: {r.stderr.strip()}")
        fails += 1
    else:
        print(f"refused {what}: {r.stderr.strip()}")
print(f"{len(CASES)} refusal cases, {fails} mismatches")
sys.exit(1 if fails else 0)
