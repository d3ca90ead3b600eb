"""Start a private ROS 1 master and hybridtrav nodes as subprocesses (tests, benchmarks, demos).

`RosMaster` runs `rosmaster --core` on a free loopback port and waits until it answers;
`NodeProcess` runs `python -m hybridtrav.ros` against it with the given private parameters (set on
the master before the node starts, so any YAML value works) and stops it with SIGINT, the way
a user's Ctrl-C does. Their environment (ROS_MASTER_URI, ROS_IP, ROS_HOME) stays in the
subprocesses; `env` gives it to the caller for its own rospy client.
"""

from __future__ import annotations

import os
import shutil
import signal
import socket
import subprocess
import sys
import tempfile
import time
from pathlib import Path
from typing import Any, Self


def free_port() -> int:
    """A TCP port on 127.0.0.1 that nothing listens on right now."""
    with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as sock:
        sock.bind(("127.0.0.1", 0))
        return int(sock.getsockname()[1])


class RosMaster:
    """`rosmaster --core -p <free port>` on loopback, stopped on exit."""

    def __init__(self, home: Path | None = None, timeout: float = 20.0) -> None:
        executable = shutil.which("rosmaster")
        if executable is None:
            raise FileNotFoundError("rosmaster not found: apt-get install python3-rosmaster")
        self.port = free_port()
        self.uri = f"http://127.0.0.1:{self.port}"
        self.home = Path(home or tempfile.mkdtemp(prefix="hybridtrav-ros-"))
        self.env = {
            **os.environ,
            "ROS_MASTER_URI": self.uri,
            "ROS_IP": "127.0.0.1",
            "ROS_HOSTNAME": "127.0.0.1",
            "ROS_HOME": str(self.home),
            "ROS_LOG_DIR": str(self.home / "log"),
        }
        self.env.pop("ROS_NAMESPACE", None)
        self._log = open(self.home / "rosmaster.log", "wb")  # noqa: SIM115  (the master's lifetime)
        self.process = subprocess.Popen(
            [executable, "--core", "-p", str(self.port)],
            env=self.env,
            stdout=self._log,
            stderr=subprocess.STDOUT,
        )
        self._wait(timeout)

    def _wait(self, timeout: float) -> None:
        import xmlrpc.client

        deadline = time.monotonic() + timeout
        while True:
            if self.process.poll() is not None:
                raise RuntimeError(
                    f"rosmaster exited with {self.process.returncode}: "
                    f"{(self.home / 'rosmaster.log').read_text(errors='replace')}"
                )
            try:
                code, _, _ = xmlrpc.client.ServerProxy(self.uri).getPid("/hybridtrav_launcher")
                if code == 1:
                    return
            except OSError:
                pass
            if time.monotonic() > deadline:
                self.stop()
                raise TimeoutError(
                    f"rosmaster on port {self.port} did not answer within {timeout} s"
                )
            time.sleep(0.05)

    def set_params(self, namespace: str, params: dict[str, Any]) -> None:
        """Set `namespace/name` = value on the master for every entry (dicts become nested params)."""
        import xmlrpc.client

        proxy = xmlrpc.client.ServerProxy(self.uri)
        for name, value in params.items():
            code, message, _ = proxy.setParam(
                "/hybridtrav_launcher", f"{namespace.rstrip('/')}/{name}", value
            )
            if code != 1:
                raise ValueError(f"cannot set parameter {name}: {message}")

    def stop(self) -> None:
        if self.process.poll() is None:
            self.process.terminate()
            try:
                self.process.wait(10)
            except subprocess.TimeoutExpired:
                self.process.kill()
                self.process.wait()
        self._log.close()

    def __enter__(self) -> Self:
        return self

    def __exit__(self, *exc) -> None:
        self.stop()


class NodeProcess:
    """`python -m hybridtrav.ros __name:=<name>` (or `python -m hybridtrav ros-node ...` with
    `via_cli`) with private parameters, against `master`."""

    def __init__(
        self,
        master: RosMaster,
        name: str,
        params: dict[str, Any],
        pythonpath: str | None = None,
        via_cli: bool = False,
    ):
        self.master, self.name = master, name
        master.set_params(f"/{name}", params)
        env = dict(master.env)
        if pythonpath:
            env["PYTHONPATH"] = pythonpath + os.pathsep + env.get("PYTHONPATH", "")
        self.log_path = master.home / f"{name}.log"
        self._log = open(self.log_path, "wb")  # noqa: SIM115  (the node's lifetime)
        entry = ["hybridtrav", "ros-node"] if via_cli else ["hybridtrav.ros"]
        self.process = subprocess.Popen(
            [sys.executable, "-m", *entry, f"__name:={name}"],
            env=env,
            stdout=self._log,
            stderr=subprocess.STDOUT,
        )

    def topic(self, output: str) -> str:
        """The resolved name of one of the node's outputs (`cost_map` -> `/<name>/cost_map`)."""
        return f"/{self.name}/{output}"

    def log(self) -> str:
        """Everything the node printed so far."""
        if not self._log.closed:
            self._log.flush()
        return self.log_path.read_text(errors="replace")

    def alive(self) -> bool:
        return self.process.poll() is None

    def interrupt(self, timeout: float = 15.0) -> int:
        """SIGINT, as Ctrl-C; returns the exit code (killed after `timeout` s: then -9)."""
        if self.process.poll() is None:
            self.process.send_signal(signal.SIGINT)
            try:
                self.process.wait(timeout)
            except subprocess.TimeoutExpired:
                self.process.kill()
                self.process.wait()
                self._log.close()
                return -9
        self._log.close()
        return self.process.returncode
