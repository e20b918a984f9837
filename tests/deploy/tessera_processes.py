"""Runs the built tessera binary for the deploy and web monitor tests: its --help, a master and
workers on loopback, client verbs, and `tessera health`. Every process is bounded in time and
stopped on exit."""

import contextlib
import os
import re
import signal
import socket
import subprocess
import tempfile
import time

CLIENT_TOKEN = "deploy-test-client-token"
WORKER_TOKEN = "deploy-test-worker-token"


def options_of(binary, verb):
    """The long and short options `tessera VERB --help` lists."""
    result = subprocess.run([binary, verb, "--help"], capture_output=True, text=True, timeout=30)
    if result.returncode != 0:
        raise AssertionError(f"`tessera {verb} --help` failed: {result.stderr}")
    return set(re.findall(r"(?<![\w-])(--?[A-Za-z][\w-]*)", result.stdout))


def free_port():
    with socket.socket() as probe:
        probe.bind(("127.0.0.1", 0))
        return probe.getsockname()[1]


def health(binary, address, service="", timeout=2.0):
    """(exit status, printed line) of `tessera health`."""
    command = [binary, "health", address, "--timeout", str(timeout)]
    if service:
        command += ["--service", service]
    result = subprocess.run(command, capture_output=True, text=True, timeout=timeout + 30)
    return result.returncode, result.stdout.strip()


def wait_health(binary, address, service, want, seconds=60):
    """Polls until `tessera health` prints `want`; returns the last answer."""
    deadline = time.monotonic() + seconds
    answer = None
    while time.monotonic() < deadline:
        answer = health(binary, address, service)
        if answer[1].split(":")[0] == want:
            return answer
        time.sleep(0.2)
    return answer


def environment():
    env = dict(os.environ)
    env["TESSERA_CLIENT_TOKEN"] = CLIENT_TOKEN
    env["TESSERA_WORKER_TOKEN"] = WORKER_TOKEN
    return env


class Farm(contextlib.ExitStack):
    """A scratch directory with a master and workers started on 127.0.0.1."""

    def __init__(self, binary):
        super().__init__()
        self.binary = binary
        self.root = self.enter_context(tempfile.TemporaryDirectory(prefix="tessera-deploy-"))

    def _start(self, name, arguments):
        log = open(os.path.join(self.root, name + ".log"), "w")
        self.callback(log.close)
        process = subprocess.Popen([self.binary] + arguments, stdout=log, stderr=subprocess.STDOUT,
                                   env=environment())
        self.callback(self._stop, process)
        return process

    @staticmethod
    def _stop(process):
        if process.poll() is None:
            process.send_signal(signal.SIGTERM)
            try:
                process.wait(timeout=20)
            except subprocess.TimeoutExpired:
                process.kill()
                process.wait()

    def log(self, name):
        with open(os.path.join(self.root, name + ".log")) as text:
            return text.read()

    def start_master(self, name="master", extra=()):
        """Starts a master (with the `extra` arguments); returns (process, "127.0.0.1:PORT") once
        it listens."""
        port_file = os.path.join(self.root, name + ".port")
        process = self._start(name, [
            "master", "--listen", "127.0.0.1:0", "--port-file", port_file,
            "--data", os.path.join(self.root, name + "-data"),
            "--output-root", os.path.join(self.root, "out"),
            "--asset-root", self.root, *extra])
        deadline = time.monotonic() + 60
        while not os.path.exists(port_file):
            if process.poll() is not None or time.monotonic() > deadline:
                raise AssertionError("master did not start:\n" + self.log(name))
            time.sleep(0.05)
        with open(port_file) as text:
            return process, "127.0.0.1:" + text.read().strip()

    def start_worker(self, master_address, name="worker"):
        """Starts a worker with a health server; returns (process, health address)."""
        address = f"127.0.0.1:{free_port()}"
        process = self._start(name, [
            "worker", "--master", master_address, "--threads", "1",
            "--cache", os.path.join(self.root, name + "-cache"), "--health-listen", address])
        return process, address

    def stop(self, process):
        self._stop(process)

    def run(self, arguments, timeout=120):
        """A client verb with the client token; its standard output, or AssertionError."""
        result = subprocess.run([self.binary] + arguments, capture_output=True, text=True,
                                env=environment(), timeout=timeout)
        if result.returncode != 0:
            raise AssertionError(f"tessera {' '.join(arguments)}: {result.stderr}")
        return result.stdout
