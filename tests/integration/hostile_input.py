"""Bad input at scale: hundreds of malformed or hostile variants of the quick specimen
and the settling scene (every number made a word, a list, a map, NaN or infinite; every
choice a wrong name; required keys removed; unknown keys added; huge counts; the file
cut at many points; binary garbage). Each must be refused before anything starts: exit
code 2, a message that starts with 'error:' and names the file and, where the variant
changed one key, that key as the case writes it (stages[3].seepage.hydraulic_gradient), no
crash, no process left, nothing written. `cfddem check` reads a case exactly as `run` does; a sample also
goes through `run` to show that no run folder appears."""
import copy
import os
import random
import subprocess

import yaml
import harness

args = harness.arguments()
checks = harness.Checks()
os.makedirs(args.work, exist_ok=True)
CHOICES = {"solver", "drag", "force_treatment", "walls", "controller", "axis", "face", "flow_direction", "type"}
# Keys the reader requires (removing them must be an error), by where they sit.
REQUIRED = ["dem", "dem.timestep", "dem.domain", "dem.contact", "dem.particles", "dem.contact.youngs_modulus",
            "dem.particles.0.diameter", "dem.particles.0.density", "fluid.cells", "fluid.timestep", "stages",
            "stages.0.name", "stages.0.duration", "stages.4.servo.target_stress", "stages.5.loading.strain_rate"]


def leaves(node, path=()):
    if isinstance(node, dict):
        for k, v in node.items():
            yield from leaves(v, path + (k,))
    elif isinstance(node, list):
        for i, v in enumerate(node):
            yield from leaves(v, path + (i,))
    else:
        yield path, node


def replaced(tree, path, value):
    out = copy.deepcopy(tree)
    node = out
    for k in path[:-1]:
        node = node[k]
    node[path[-1]] = value
    return out


def removed(tree, dotted):
    out = copy.deepcopy(tree)
    node = out
    keys = [int(k) if k.isdigit() else k for k in dotted.split(".")]
    for k in keys[:-1]:
        node = node[k]
    del node[keys[-1]]
    return out


def key_name(path):
    """A key as the case reader names it: stages[3].seepage.hydraulic_gradient; a number in a
    list of numbers (or of lists of numbers, as positions) is named by the outer list."""
    while path and isinstance(path[-1], int):
        path = path[:-1]
    name = ""
    for k in path:
        name += f"[{k}]" if isinstance(k, int) else (f".{k}" if name else k)
    return name


def variants(base, structural=True):
    """(label, case tree, what the message must name) for each hostile variant of `base`."""
    for path, value in leaves(base):
        key = next((k for k in reversed(path) if isinstance(k, str)), "")
        where = ".".join(map(str, path))
        if isinstance(value, bool):
            yield f"{where}=word", replaced(base, path, "maybe not"), key_name(path)
        elif isinstance(value, (int, float)):
            for label, bad in (("word", "twelve"), ("list", [1, 2]), ("map", {"a": 1}), ("nan", float("nan")),
                               ("inf", float("inf")), ("-inf", float("-inf"))):
                yield f"{where}={label}", replaced(base, path, bad), key_name(path)
        elif isinstance(value, str) and key in CHOICES:
            yield f"{where}=unknown choice", replaced(base, path, "no_such_" + value), key_name(path)
    if not structural:
        return
    for dotted in REQUIRED:
        path = tuple(int(k) if k.isdigit() else k for k in dotted.split("."))
        yield f"without {dotted}", removed(base, dotted), key_name(path)
    for section in ("", "dem", "dem.contact", "fluid", "stages.3"):
        tree = copy.deepcopy(base)
        node = tree
        for k in filter(None, section.split(".")):
            node = node[int(k) if k.isdigit() else k]
        node["surprise_key"] = 1
        yield f"unknown key in {section or 'top level'}", tree, "surprise_key"
    for count in (10**12, -5, 0):
        yield f"count {count}", with_count(base, count), "dem.particles[0].count"


def with_count(base, count):
    tree = copy.deepcopy(base)
    group = tree["dem"]["particles"][0]
    group.pop("fills", None)
    group["count"] = count
    return tree


def attempt(label, text, names="", via_run=False):
    path = os.path.join(args.work, "case.yaml")
    with open(path, "wb" if isinstance(text, bytes) else "w") as f:
        f.write(text)
    out = os.path.join(args.work, "run")
    cmd = [args.cfddem, "run", path, "--out", out] if via_run else [args.cfddem, "check", path]
    before = set(os.listdir(args.work))
    p = subprocess.run(cmd, capture_output=True, text=True, errors="replace", timeout=60)
    said = p.stderr.strip()
    ok = p.returncode == 2 and said.startswith("error:") and "case.yaml" in said and names in said
    ok = ok and set(os.listdir(args.work)) == before and not os.path.exists(out)
    if not ok:
        checks.true(f"{label}: refused with a clear error naming '{names}', nothing written", False,
                    f"(exit {p.returncode}: {said[:300]})")
    return ok


quick = yaml.safe_load(open(os.path.join(args.root, "cases/quick/specimen.yaml")))
settling = yaml.safe_load(open(os.path.join(args.root, "cases/validation/settling.yaml")))
cases = list(variants(quick))
cases += [(f"settling {label}", tree, names) for label, tree, names in variants(settling, structural=False)]
texts = [(label, yaml.safe_dump(tree), names) for label, tree, names in cases]
source = open(os.path.join(args.root, "cases/quick/specimen.yaml")).read()
rng = random.Random(20261214)
for cut in sorted(rng.sample(range(10, len(source) - 10), 40)):
    texts.append((f"cut at character {cut}", source[:cut] + "\n  - [unclosed", ""))
for n in range(10):
    texts.append((f"binary garbage {n}", bytes(rng.randrange(256) for _ in range(200 + 50 * n)), ""))
texts.append(("nested to depth 10000", "a: " + "[" * 10000, ""))
texts.append(("a huge number", source.replace("youngs_modulus: 2.0e8", "youngs_modulus: 1e400"),
              "dem.contact.youngs_modulus"))

refused = sum(attempt(*text) for text in texts)
sample = texts[:: max(1, len(texts) // 20)]
refused_by_run = sum(attempt(*text, via_run=True) for text in sample)
checks.true(f"all {len(texts)} hostile cases refused by check", refused == len(texts), f"({refused} refused)")
checks.true(f"a sample of {len(sample)} refused by run, no run folder", refused_by_run == len(sample))
checks.true("at least 200 of them", len(texts) >= 200, f"({len(texts)})")
leftover = subprocess.run(["pgrep", "-f", os.path.join(args.work, "run")], capture_output=True, text=True).stdout
checks.true("no process left", not leftover.strip(), f"({leftover.strip()})")
checks.finish()
