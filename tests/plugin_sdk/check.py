"""Checks of the ctest plugin_sdk (run.cmake): the example plugin built against a scratch install
finds the simplest walker's cycle as the built-in model does, to 1e-10, through the installed
command line (--plugin), a study (plugins = [...]) and Python (hybridgait.load_plugin); a plugin
built against another hybridgait version is refused, exit 2 with one line; and the plugin built
from a model file (hybridgait_add_model(TARGET FILE.toml), generated C++) walks as the file read at
run time: one stride, the cycle and its exact multipliers to 1e-10. The model contract
(hybridgait check-model) passes on the example plugin and on the model file's plugin, and fails,
exit 3, on a plugin whose hand-written flow Jacobian is wrong, naming the check, the entry and
the fix."""

import glob
import json
import os
import subprocess
import sys

scratch = sys.argv[1]
prefix = os.path.join(scratch, "prefix")
cli = os.path.join(prefix, "bin", "hybridgait")
plugin = os.path.join(scratch, "plugin", "build", "plugin_walker.so")
other = os.path.join(scratch, "other_version", "build", "plugin_walker.so")
guess = ["--init", "theta=0.1939", "--init", "dtheta=-0.2039", "--floquet", "exact"]
failures = []


def run(args, **kwargs):
    return subprocess.run(args, capture_output=True, text=True, **kwargs)


def check(condition, what):
    if not condition:
        failures.append(what)
        print("FAILED:", what)


def same_cycle(doc, twin, where):
    check(doc["converged"], f"{where}: converged")
    for name, value in twin["state"].items():
        check(abs(doc["state"][name] - value) <= 1e-10, f"{where}: state {name}")
    check(abs(doc["stride_time"] - twin["stride_time"]) <= 1e-10, f"{where}: stride time")
    a, b = doc["floquet"]["multipliers"], twin["floquet"]["multipliers"]
    check(len(a) == len(b) and all(abs(x - y) <= 1e-10 for p, q in zip(a, b) for x, y in zip(p, q)),
          f"{where}: multipliers {a} against {b}")


builtin = run([cli, "find-cycle", "simplest_walker", *guess, "--json"])
check(builtin.returncode == 0, "the built-in twin's cycle: " + builtin.stderr)
twin = json.loads(builtin.stdout)

# The command line.
r = run([cli, "find-cycle", "plugin_walker", "--plugin", plugin, *guess, "--json"])
check(r.returncode == 0, "find-cycle --plugin: " + r.stderr)
if r.returncode == 0:
    same_cycle(json.loads(r.stdout), twin, "find-cycle --plugin")
r = run([cli, "models", "--json"], env=dict(os.environ, HYBRIDGAIT_PLUGIN_PATH=plugin))
check(r.returncode == 0 and "plugin_walker" in [m["name"] for m in json.loads(r.stdout)["models"]],
      "models lists the plugin's model (HYBRIDGAIT_PLUGIN_PATH): " + r.stderr)

# A study naming the plugin relative to its own file.
os.makedirs(os.path.join(scratch, "study"))
with open(os.path.join(scratch, "study", "walk.toml"), "w") as f:
    f.write('model = "plugin_walker"\nplugins = ["../plugin/build/plugin_walker.so"]\n'
            '[init]\ntheta = 0.1939\ndtheta = -0.2039\n'
            '[[jobs]]\nkind = "find_cycle"\nfloquet = "exact"\n')
out = os.path.join(scratch, "study", "out")
r = run([cli, "study", os.path.join(scratch, "study", "walk.toml"), "--out", out, "--quiet"])
check(r.returncode == 0, "study with plugins: " + r.stderr)
if r.returncode == 0:
    with open(os.path.join(out, "find_cycle.json")) as f:
        same_cycle(json.load(f), twin, "study")

# Python, where the module was built and installed.
site = glob.glob(os.path.join(prefix, "lib", "python3*", "*-packages"))
if site and os.path.isdir(os.path.join(site[0], "hybridgait")):
    code = f"""
import json, hybridgait
assert hybridgait.load_plugin({plugin!r}) == ["plugin_walker"]
c = hybridgait.find_cycle("plugin_walker", init={{"theta": 0.1939, "dtheta": -0.2039}}, floquet="exact")
assert "plugin_walker" in [m.name for m in hybridgait.models()]
try:
    hybridgait.load_plugin({other!r})
    raise SystemExit("the plugin of another version was loaded")
except hybridgait.InvalidArgumentError as e:
    assert "built against hybridgait 0.0.0-other" in str(e), str(e)
print(json.dumps(c.to_dict()))
"""
    r = run(["/usr/bin/python3", "-c", code], env=dict(os.environ, PYTHONPATH=site[0]))
    check(r.returncode == 0, "Python load_plugin: " + r.stderr)
    if r.returncode == 0:
        same_cycle(json.loads(r.stdout), twin, "Python")
else:
    print("plugin_sdk: no Python module installed (HYBRIDGAIT_PYTHON off); Python not checked")

# Built against another version: refused, one line naming both versions and the fix.
r = run([cli, "find-cycle", "plugin_walker", "--plugin", other])
lines = r.stderr.splitlines()
check(r.returncode == 2 and len(lines) == 1, f"another version: exit {r.returncode}, {r.stderr!r}")
check("built against hybridgait 0.0.0-other" in r.stderr and "this is hybridgait " in r.stderr
      and "rebuild the plugin against this installation" in r.stderr,
      "another version's message: " + r.stderr)

# The plugin generated from compass_gait.toml against the same file read at run time.
model_file = os.path.join(scratch, "from_file", "compass_gait.toml")
generated = os.path.join(scratch, "from_file", "build", "compass_gait_generated.so")
r = run([cli, "find-cycle", model_file, "--floquet", "exact", "--json"])
check(r.returncode == 0, "find-cycle of the model file: " + r.stderr)
file_cycle = json.loads(r.stdout) if r.returncode == 0 else None
r = run([cli, "find-cycle", "compass_gait_file", "--plugin", generated, "--floquet", "exact", "--json"])
check(r.returncode == 0, "find-cycle of the generated plugin: " + r.stderr)
if r.returncode == 0 and file_cycle:
    same_cycle(json.loads(r.stdout), file_cycle, "generated plugin")


def same_strides(file_args, plugin_args, count, where):
    """`simulate --strides count` of the file and of its generated plugin agree to 1e-10."""
    strides = []
    for args in (file_args, plugin_args):
        r = run([cli, "simulate", *args, "--strides", str(count), "--json"])
        check(r.returncode == 0, "simulate " + " ".join(args) + ": " + r.stderr)
        strides.append(json.loads(r.stdout) if r.returncode == 0 else None)
    if all(strides):
        a, b = strides
        check(abs(a["t_final"] - b["t_final"]) <= 1e-10, f"{where}: stride time")
        check(all(abs(a["final_state"][k] - b["final_state"][k]) <= 1e-10 for k in a["final_state"]),
              f"{where}: stride end {b['final_state']} against {a['final_state']}")


same_strides([model_file], ["compass_gait_file", "--plugin", generated], 1, "generated plugin")

# The SLIP runner's plugin (its flow's solve emitted without the diagonal mass matrix's zeros):
# two strides as the file's, to 1e-10.
slip_file = os.path.join(scratch, "from_file", "slip_runner.toml")
slip = os.path.join(scratch, "from_file", "build", "slip_generated.so")
same_strides([slip_file], ["slip_runner", "--plugin", slip], 2, "SLIP plugin")

# The model contract on the plugins' models: the example's and the generated one pass, every check.
for args in (["plugin_walker", "--plugin", plugin], ["compass_gait_file", "--plugin", generated],
             ["slip_runner", "--plugin", slip]):
    r = run([cli, "check-model", *args, "--json"])
    check(r.returncode == 0, "check-model " + " ".join(args) + ": " + r.stdout + r.stderr)
    if r.returncode == 0:
        doc = json.loads(r.stdout)
        check(doc["passed"] and all(c["status"] == "passed" for c in doc["checks"])
              and len(doc["checks"]) >= 9, f"check-model {args[0]}: {doc}")

# A wrong hand-written Jacobian: exit 3, only flow_jacobian fails, naming the entry and the fix.
hand = os.path.join(scratch, "broken", "build", "hand_walker.so")
r = run([cli, "check-model", "hand_walker", "--plugin", hand, "--json"])
check(r.returncode == 3, f"check-model of a wrong Jacobian: exit {r.returncode}, {r.stderr!r}")
if r.stdout:
    doc = json.loads(r.stdout)
    failed = [c for c in doc["checks"] if c["status"] == "failed"]
    check(not doc["passed"] and [c["name"] for c in failed] == ["flow_jacobian"],
          f"check-model of a wrong Jacobian: failed checks {failed}")
    if failed:
        check("d dphi / d theta is " in failed[0]["message"]
              and "central differences give" in failed[0]["message"]
              and "FlowJacobian must be the derivative of FlowMap" in failed[0]["fix"],
              "check-model of a wrong Jacobian: message " + json.dumps(failed[0]))
check("1 of 9 checks failed for hand_walker: flow_jacobian" in r.stderr,
      "check-model of a wrong Jacobian: stderr " + r.stderr)
r = run([cli, "check-model", "hand_walker", "--plugin", hand])
check(r.returncode == 3 and "flow_jacobian failed: " in r.stdout and "  fix: " in r.stdout,
      "check-model's table for a wrong Jacobian: " + r.stdout)

print("plugin_sdk:", "FAILED" if failures else "all checks passed")
sys.exit(1 if failures else 0)
