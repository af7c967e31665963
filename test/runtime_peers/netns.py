"""Network namespaces for the wire tests: "a host with a network interface", and loopback only.

A namespace is created per test (``ip netns add``), with ``lo`` up and, for the
network-interface case, a veth pair whose two ends both live inside the namespace with
private addresses (10.213.7.1/24 and 10.213.7.2/24): to Cyclone DDS that is a host with
non-loopback interfaces, which it prefers over ``lo``, exactly the situation of a robot
computer with an Ethernet port. Nothing is added outside the namespace and nothing leaves
it. Processes run inside with ``ip netns exec``. Needs root (CAP_SYS_ADMIN); where that is
not permitted the tests skip with the reason. ``private_shm`` gives a namespace its own
``/dev/shm`` too (``unshare --mount``), for a remote host that must not share Fast DDS's
shared-memory segments with this one; ``shared_shm`` one fresh ``/dev/shm`` (a directory of
the machine's, bind-mounted) that every process of the namespace shares, removed at the end.
"""

import contextlib
import itertools
import os
import shutil
import signal
import subprocess
import sys
import tempfile
from collections.abc import Iterator
from pathlib import Path

from runtime_peers.harness import REPO

from loglo_ros.nodes import node_module

_ids = itertools.count()
VETH_ADDRESSES = ("10.213.7.1/24", "10.213.7.2/24")


def _ip(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run(["ip", *args], capture_output=True, text=True, timeout=20)


def unavailable() -> str:
    """Why namespaces cannot be made here ('' when they can)."""
    if shutil.which("ip") is None:
        return "the ip command (iproute2) is not installed"
    probe = f"loglo_probe_{os.getpid()}_{next(_ids)}"
    r = _ip("netns", "add", probe)
    if r.returncode != 0:
        return f"'ip netns add' is not permitted here: {r.stderr.strip()}"
    _ip("netns", "del", probe)
    return ""


def _shm_parent() -> str | None:
    """Where a shared namespace's /dev/shm directory is made: the machine's /dev/shm when it
    is a writable tmpfs (None, the temp dir, otherwise)."""
    shm = Path("/dev/shm")
    try:
        with open("/proc/mounts") as mounts:
            tmpfs = any(f.split()[1:3] == ["/dev/shm", "tmpfs"] for f in mounts)
    except OSError:
        tmpfs = False
    return str(shm) if tmpfs and os.access(shm, os.W_OK) else None


class Namespace:
    """One network namespace; ``prefix`` runs a command inside it.

    ``veth``: a veth pair with both ends inside. ``link_to``: instead, one end of a veth pair
    here (``address``) and the other in the namespace ``link_to`` (``peer_address``): two
    hosts on one wire.
    """

    def __init__(self, veth: bool, link_to: "Namespace | None" = None, address: str = "",
                 peer_address: str = "", private_shm: bool = False,
                 shared_shm: bool = False) -> None:
        self.name = f"loglo_wire_{os.getpid()}_{next(_ids)}"
        self.veth = veth
        self.link_to = link_to
        self.address = address
        self.peer_address = peer_address
        self.prefix: tuple[str, ...] = ("ip", "netns", "exec", self.name)
        self.shm_dir: str | None = None
        if private_shm:
            # a host of its own: a mount namespace with an empty /dev/shm, so Fast DDS's
            # shared-memory transport cannot reach the processes of the other namespaces
            self.prefix += ("unshare", "--mount", "--propagation", "private", "sh", "-c",
                            'mount -t tmpfs tmpfs /dev/shm && exec "$@"', "sh")
        elif shared_shm:
            # one fresh /dev/shm for every process of this namespace (they talk over Fast
            # DDS's shared memory, as on one host), away from the segments that killed
            # processes of earlier tests left in the machine's /dev/shm: a directory of
            # the machine's /dev/shm (tmpfs, as a host's /dev/shm is; under /tmp it was on
            # the disk, ext4 here, and Fast DDS's segments and port mutexes were files
            # written back to it), removed with the namespace
            self.shm_dir = tempfile.mkdtemp(prefix="loglo_shm_", dir=_shm_parent())
            self.prefix += ("unshare", "--mount", "--propagation", "private", "sh", "-c",
                            f'mount --bind {self.shm_dir} /dev/shm && exec "$@"', "sh")

    def __enter__(self) -> "Namespace":
        steps = [("netns", "add", self.name), ("-n", self.name, "link", "set", "lo", "up")]
        if self.link_to is not None:
            other = self.link_to.name
            steps += [("-n", self.name, "link", "add", "lwa", "type", "veth", "peer", "name",
                       "lwb", "netns", other),
                      ("-n", self.name, "addr", "add", self.address, "dev", "lwa"),
                      ("-n", other, "addr", "add", self.peer_address, "dev", "lwb"),
                      ("-n", self.name, "link", "set", "lwa", "up"),
                      ("-n", other, "link", "set", "lwb", "up")]
        if self.veth:
            steps += [("-n", self.name, "link", "add", "lw0", "type", "veth", "peer", "name",
                       "lw1"),
                      ("-n", self.name, "addr", "add", VETH_ADDRESSES[0], "dev", "lw0"),
                      ("-n", self.name, "addr", "add", VETH_ADDRESSES[1], "dev", "lw1"),
                      ("-n", self.name, "link", "set", "lw0", "up"),
                      ("-n", self.name, "link", "set", "lw1", "up")]
        for step in steps:
            r = _ip(*step)
            if r.returncode != 0:
                self.__exit__()
                raise RuntimeError(f"ip {' '.join(step)} failed: {r.stderr.strip()}")
        return self

    def __exit__(self, *exc: object) -> None:
        _ip("netns", "del", self.name)
        if self.shm_dir is not None:  # the processes that used it have ended
            shutil.rmtree(self.shm_dir, ignore_errors=True)

    def interfaces(self) -> str:
        """``ip -br addr`` inside the namespace (for failure messages)."""
        return subprocess.run([*self.prefix, "ip", "-br", "addr"], capture_output=True,
                              text=True, timeout=20).stdout


@contextlib.contextmanager
def node(ns: Namespace, executable: str, domain: int, log: Path,
         params: dict[str, str] | None = None,
         env: dict[str, str] | None = None,
         python: str = sys.executable,
         unset: tuple[str, ...] = ()) -> Iterator[subprocess.Popen]:
    """Run ``loglo_ros.nodes.<executable>`` inside ``ns`` on ``domain`` (the embedded runtime
    unless ``env`` says otherwise; with ``python``); SIGINT at the end."""
    cmd = [*ns.prefix, python, "-m", node_module(executable), "--ros-args"]
    for k, v in (params or {}).items():
        cmd += ["-p", f"{k}:={v}"]
    full = dict(os.environ, ROS_DOMAIN_ID=str(domain), LOGLO_ROS_RUNTIME="embedded",
                PYTHONUNBUFFERED="1")
    full["PYTHONPATH"] = str(REPO) + os.pathsep + full.get("PYTHONPATH", "")
    full.pop("ROS_AUTOMATIC_DISCOVERY_RANGE", None)
    full.pop("LOGLO_ROS_LOOPBACK_ONLY", None)
    for name in unset:
        full.pop(name, None)
    full.update(env or {})
    with open(log, "wb") as out:
        proc = subprocess.Popen(cmd, stdin=subprocess.DEVNULL, stdout=out,
                                stderr=subprocess.STDOUT, env=full, cwd=str(REPO))
    try:
        yield proc
    finally:
        if proc.poll() is None:
            proc.send_signal(signal.SIGINT)
            try:
                proc.wait(timeout=15)
            except subprocess.TimeoutExpired:
                proc.kill()
                proc.wait(timeout=5)
