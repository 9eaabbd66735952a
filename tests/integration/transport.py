"""The TCP transport: the fluidisation scene (a poured bed of 1000 grains, then upward
flow through it) run with shared memory, with `transport.kind: tcp` on loopback, and
with dem_proc and cfd_native on two "hosts": network namespaces joined to the coupler's
by veth pairs, reachable only through the coupler's address (10.201.0.1), the children
started through `processes.*.launcher: [ip, netns, exec, ...]`.
Known answers: the arrays that travel inside the messages are the arrays shared memory
holds, so every time series and every snapshot (particles, contacts, fluid cells) is
the same, bit for bit; each child really runs in its own namespace; children that cannot
reach the coupler's loopback endpoint from another namespace end the run with a message
naming the endpoint's peer, no process left. With TCP the connections are CURVE's: each
child's keys are in a file only its owner can read, and strangers that connect to the
endpoints during the loopback run (in the clear, or with keys of their own) are handed no
request while the run goes on to the same results. Needs root and `ip netns`; where namespaces
cannot be made the test passes or fails on the loopback part and says the two-host part
was skipped."""
import json
import os
import shutil
import subprocess
import time

import h5py
import numpy as np
import harness

args = harness.arguments()
checks = harness.Checks()
case = "cases/validation/fluidisation.yaml"
# The pour and one stage of flow through the bed.
scene = ["stages[1].duration=0.05"] + [f"stages[{i}].skip=true" for i in range(2, 7)]
tcp = ["transport.kind=tcp"]
tag = str(os.getpid())
spaces = {"coupler": f"cfddem_c{tag}", "dem": f"cfddem_d{tag}", "fluid": f"cfddem_f{tag}"}


def folder(name):
    path = os.path.join(args.work, name)
    shutil.rmtree(path, ignore_errors=True)
    return path


def datasets(path):
    """Every dataset of a results file but the wall times, as arrays by name."""
    out = {}
    with h5py.File(os.path.join(path, "results.h5"), "r") as f:
        f.visititems(lambda name, obj: out.__setitem__(name, obj[()]) if isinstance(obj, h5py.Dataset)
                     and "wall_time" not in name else None)
    return out


def same_results(label, path, reference):
    a, b = datasets(reference), datasets(path)
    checks.true(f"{label}: the same datasets as with shared memory", sorted(a) == sorted(b),
                f"({len(a)} vs {len(b)})")
    differ = [n for n in a if n in b and (a[n].shape != b[n].shape or not np.array_equal(a[n], b[n], equal_nan=True))]
    snapshots = sum(1 for n in a if "/snapshots/" in n and n.endswith("contacts/normal_force"))
    checks.true(f"{label}: every series and snapshot bit for bit the same ({len(a)} datasets, "
                f"{snapshots} snapshots with contacts)", not differ, f"(differ: {differ[:5]})")


def ip(*words, space=None):
    command = (["ip", "netns", "exec", space] if space else []) + ["ip", *words]
    subprocess.run(command, check=True, capture_output=True, text=True)


def make_hosts():
    """The coupler's namespace, joined by a veth pair to each child's; the coupler's
    address 10.201.0.1 sits on its loopback, the children route to it through their pair."""
    for space in spaces.values():
        ip("netns", "add", space)
        ip("link", "set", "lo", "up", space=space)
    ip("addr", "add", "10.201.0.1/32", "dev", "lo", space=spaces["coupler"])
    for n, child in enumerate(("dem", "fluid"), start=1):
        outer, inner = f"cfc{n}{tag}"[-15:], f"cfh{n}{tag}"[-15:]
        ip("link", "add", outer, "type", "veth", "peer", "name", inner)
        ip("link", "set", outer, "netns", spaces["coupler"])
        ip("link", "set", inner, "netns", spaces[child])
        ip("addr", "add", f"10.201.{n}.1/24", "dev", outer, space=spaces["coupler"])
        ip("link", "set", outer, "up", space=spaces["coupler"])
        ip("addr", "add", f"10.201.{n}.2/24", "dev", inner, space=spaces[child])
        ip("link", "set", inner, "up", space=spaces[child])
        ip("route", "add", "default", "via", f"10.201.{n}.1", space=spaces[child])


def remove_hosts():
    for space in spaces.values():
        subprocess.run(["ip", "netns", "delete", space], capture_output=True)


def in_hosts(out, *overrides, timeout=280):
    """cfddem run inside the coupler's namespace, its children in theirs."""
    command = ["ip", "netns", "exec", spaces["coupler"], args.cfddem, "run", os.path.join(args.root, case),
               "--out", out, "--set", f"processes.dem.launcher=[ip, netns, exec, {spaces['dem']}]",
               "--set", f"processes.fluid.launcher=[ip, netns, exec, {spaces['fluid']}]"]
    for o in scene + list(overrides):
        command += ["--set", o]
    return subprocess.Popen(command, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)


def namespace_of(pid):
    return os.readlink(f"/proc/{pid}/ns/net")


reference = folder("shared_memory")
rc, err, _ = harness.run(args, case, reference, *scene)
checks.true("shared memory: run completed", rc == 0, err[-800:])
loopback = folder("tcp_loopback")
run = subprocess.Popen([args.cfddem, "run", os.path.join(args.root, case), "--out", loopback]
                       + [w for o in scene + tcp + ["supervision.reply_timeout=30"] for w in ("--set", o)],
                       stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
children, deadline = {}, time.time() + 60
while len(children) < 2 and time.time() < deadline and run.poll() is None:
    children = {k: v[0] for k, v in harness.processes_of(loopback).items() if k in ("dem_proc", "cfd_native")}
    time.sleep(0.05)
# Strangers at each child's endpoint: in the clear, and with keys of their own and the
# coupler's public key (the test is root: it reads it from the dem's key file).
key_files = {name: os.path.join(loopback, work, "keys.json") for name, work in (("dem_proc", "dem"), ("cfd_native", "cfd"))}
modes = {name: os.stat(path).st_mode & 0o777 if os.path.exists(path) else None for name, path in key_files.items()}
with open(key_files["dem_proc"]) as f:
    coupler_key = json.load(f)["coupler_public"]
strangers = []
for name, pid in children.items():
    with open(f"/proc/{pid}/cmdline") as f:
        words = f.read().split("\0")
    endpoint = words[words.index("--endpoint") + 1]
    for extra in ([], ["--coupler-key", coupler_key]):
        strangers.append(subprocess.Popen([os.path.join(os.path.dirname(args.cfddem), "stranger"), endpoint,
                                           "--seconds", "2"] + extra, stdout=subprocess.PIPE, text=True))
received = [p.communicate(timeout=30)[0].strip() for p in strangers]
listened_while_running = run.poll() is None
_, err = run.communicate(timeout=280)
checks.true("tcp on loopback: run completed", run.returncode == 0, err[-800:])
checks.true("tcp on loopback: each child's CURVE keys in a file only its owner may read",
            modes == {"dem_proc": 0o600, "cfd_native": 0o600}, f"({modes})")
checks.true("tcp on loopback: no key file left after the run", not any(os.path.exists(p) for p in key_files.values()))
checks.true("tcp on loopback: four strangers at the two endpoints (two in the clear, two with keys of their own) "
            "were handed no request while the run exchanged", listened_while_running and len(received) == 4
            and all(r == "received 0" for r in received), f"({received}; run still going: {listened_while_running})")
checks.true("tcp on loopback: the coupler's log counts the strangers' refused keys",
            "came with CURVE keys not of this run and were refused" in err, err[-400:])
same_results("tcp on loopback, strangers at its endpoints", loopback, reference)
if checks.failed:
    checks.finish()

try:
    make_hosts()
except (subprocess.CalledProcessError, FileNotFoundError) as e:
    remove_hosts()
    checks.skip("the two-host part", f"network namespaces cannot be made here ({getattr(e, 'stderr', '') or e})")
    checks.finish()

try:
    hosts = folder("tcp_hosts")
    run = in_hosts(hosts, *tcp, "transport.interface=10.201.0.1")
    seen, deadline = {}, time.time() + 60
    while len(seen) < 3 and time.time() < deadline and run.poll() is None:
        seen = {k: v[0] for k, v in harness.processes_of(hosts).items() if k in ("cfddem", "dem_proc", "cfd_native")}
        time.sleep(0.2)
    spaces_seen = {name: namespace_of(pid) for name, pid in seen.items()}
    _, err = run.communicate(timeout=280)
    checks.true("two hosts: run completed", run.returncode == 0, err[-1500:])
    checks.true("two hosts: coupler, dem_proc and cfd_native each in a namespace of its own",
                len(spaces_seen) == 3 and len(set(spaces_seen.values())) == 3
                and namespace_of(os.getpid()) not in spaces_seen.values(), f"({spaces_seen})")
    same_results("two hosts", hosts, reference)

    # The default interface is loopback: children on other hosts cannot reach it.
    unreachable = folder("tcp_unreachable")
    run = in_hosts(unreachable, *tcp, "supervision.reply_timeout=3")
    _, err = run.communicate(timeout=120)
    checks.true("loopback endpoint, children elsewhere: exit 1 naming the peer that never connected",
                run.returncode == 1 and "dem_proc did not connect" in err, f"({run.returncode}: {err[-400:]})")
    time.sleep(0.5)
    checks.true("loopback endpoint, children elsewhere: no process left", not harness.processes_of(unreachable),
                f"({harness.processes_of(unreachable)})")
finally:
    remove_hosts()
checks.true("namespaces removed", not any(s in subprocess.run(["ip", "netns", "list"], capture_output=True,
                                                                text=True).stdout for s in spaces.values()))
checks.finish()
