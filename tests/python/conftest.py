"""A real farm for the Python client's tests: the built `tessera master` on 127.0.0.1 (any free
port, written to its port file) with one `tessera worker`, started once for the session and
stopped with SIGTERM at its end. Tokens reach both through the environment, never argv."""

import contextlib
import os
import shutil
import signal
import subprocess
import tempfile
import time

import pytest

CLIENT_TOKEN = "python-test-client-token"
WORKER_TOKEN = "python-test-worker-token"


class ProcessFarm:
    """`tls`: (certificate, key) PEM files the master serves TLS with. `worker`: start one."""

    def __init__(self, binary, root, tls=None, worker=True):
        self.binary = binary
        self.root = root
        self.assets = os.path.join(root, "master-assets")  # empty: scenes come by upload
        self.output_root = os.path.join(root, "master-out")
        os.makedirs(self.assets)
        self.environment = dict(os.environ, TESSERA_CLIENT_TOKEN=CLIENT_TOKEN,
                                TESSERA_WORKER_TOKEN=WORKER_TOKEN)
        self.processes = []
        port_file = os.path.join(root, "port")
        tls_args = ["--tls-cert", tls[0], "--tls-key", tls[1]] if tls else []
        try:
            self._start("master", ["master", "--listen", "127.0.0.1:0", "--data",
                                   os.path.join(root, "data"), "--output-root", self.output_root,
                                   "--asset-root", self.assets, "--port-file", port_file] +
                        tls_args)
            self.address = "127.0.0.1:" + self._wait_for(port_file)
            if worker:
                self._start("worker", ["worker", "--master", self.address, "--threads", "1",
                                       "--cache", os.path.join(root, "cache")])
        except BaseException:
            self.stop()
            raise

    def _start(self, name, args):
        log = open(os.path.join(self.root, name + ".log"), "wb")
        self.processes.append(subprocess.Popen([self.binary] + args, stdout=log,
                                               stderr=subprocess.STDOUT, env=self.environment))

    def _wait_for(self, port_file, seconds=30):
        deadline = time.monotonic() + seconds
        while time.monotonic() < deadline:
            if os.path.exists(port_file):
                with open(port_file) as stream:
                    return stream.read().strip()
            if self.processes[0].poll() is not None:
                break
            time.sleep(0.05)
        raise RuntimeError(f"the master wrote no port file; its log:\n{self.log('master')}")

    def log(self, name):
        with open(os.path.join(self.root, name + ".log"), errors="replace") as stream:
            return stream.read()

    def tessera(self, *args, timeout=120):
        """Runs a client verb against this master with the client token from the environment."""
        return subprocess.run([self.binary, *args, "--master", self.address], env=self.environment,
                              capture_output=True, text=True, timeout=timeout)

    def stop(self):
        for process in reversed(self.processes):
            process.send_signal(signal.SIGTERM)
            try:
                process.wait(timeout=20)
            except subprocess.TimeoutExpired:
                process.kill()
                process.wait()


def tessera_binary():
    binary = os.environ.get("TESSERA_BINARY")
    if not binary or not os.access(binary, os.X_OK):
        pytest.fail("TESSERA_BINARY must name the built tessera binary (ctest sets it)")
    return binary


@contextlib.contextmanager
def process_farm(**options):
    root = tempfile.mkdtemp(prefix="tessera-python-")
    farm = None
    try:
        farm = ProcessFarm(tessera_binary(), root, **options)
        yield farm
    finally:
        if farm:
            farm.stop()
        if not os.environ.get("TESSERA_KEEP_TEST_DIR"):  # set it to read the logs afterwards
            shutil.rmtree(root, ignore_errors=True)


@pytest.fixture(scope="session")
def farm_processes():
    with process_farm() as farm:
        yield farm


@pytest.fixture
def tls_farm(tmp_path):
    """A master alone serving TLS with a self-signed certificate for 127.0.0.1 (made with the
    openssl command, as tests/farm/farm_tls_test.cpp makes it); yields it and the certificate."""
    cert, key = str(tmp_path / "cert.pem"), str(tmp_path / "key.pem")
    subprocess.run(["openssl", "req", "-x509", "-newkey", "rsa:2048", "-nodes", "-days", "1",
                    "-subj", "/CN=localhost", "-addext",
                    "subjectAltName=DNS:localhost,IP:127.0.0.1", "-keyout", key, "-out", cert],
                   check=True, capture_output=True, timeout=60)
    with process_farm(tls=(cert, key), worker=False) as farm:
        yield farm, cert


@pytest.fixture
def source_dir():
    return os.environ.get("TESSERA_SOURCE_DIR",
                          os.path.dirname(os.path.dirname(os.path.dirname(__file__))))
