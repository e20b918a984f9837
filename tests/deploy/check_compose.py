"""deploy/compose.yaml read with its defaults filled in, against the built binary: every flag of
every command exists in `tessera VERB --help`, each service's health check runs `tessera health`
on the address that service listens on, workers point at the master's address, workers read
only the worker token file, the master's store is on a named volume, and every service has a
restart policy; and deploy/podman-host-network.sh (the podman wrapper that lets Debian 12's
podman-compose start host-network containers) drops only the project network it should.
(deploy/test-compose.sh runs the farm itself; it needs podman, so it is not a ctest.)"""

import argparse
import json
import os
import re
import subprocess
import sys
import tempfile
import unittest

import yaml

import tessera_processes as tp

ARGS = None


def with_defaults(text):
    return re.sub(r"\$\{(\w+):-([^}]*)\}", lambda match: match.group(2), text)


class Compose(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        with open(ARGS.compose) as text:
            cls.compose = yaml.safe_load(with_defaults(text.read()))
        cls.services = cls.compose["services"]
        cls.workers = {n: s for n, s in cls.services.items() if s["command"][0] == "worker"}

    def flag(self, command, name):
        self.assertIn(name, command)
        return command[command.index(name) + 1]

    def test_a_master_and_three_workers(self):
        self.assertEqual(self.services["master"]["command"][0], "master")
        self.assertEqual(len(self.workers), 3)

    def test_flags_exist_in_the_binary(self):
        for name, service in self.services.items():
            command = service["command"]
            known = tp.options_of(ARGS.binary, command[0])
            for argument in command[1:]:
                if argument.startswith("-"):
                    self.assertIn(argument, known, f"{name}: tessera {command[0]} {argument}")

    def test_health_checks_ask_the_address_each_service_listens_on(self):
        for name, service in self.services.items():
            command = service["command"]
            listen = self.flag(command, "--listen" if command[0] == "master" else "--health-listen")
            test = service["healthcheck"]["test"]
            self.assertEqual(test[:3], ["CMD", "/usr/local/bin/tessera", "health"], name)
            self.assertEqual(test[3], listen, name)
            self.assertEqual(service["environment"]["TESSERA_HEALTH"], listen, name)
        ports = [self.flag(w["command"], "--health-listen") for w in self.workers.values()]
        self.assertEqual(len(ports), len(set(ports)), "each worker its own health port")

    def test_every_listener_on_the_host_network_has_its_own_port(self):
        master = self.services["master"]["command"]
        addresses = [self.flag(master, flag)
                     for flag in ("--listen", "--monitor-listen", "--metrics-listen")]
        self.assertNotIn(None, addresses, "the master serves the API, the monitor and metrics")
        addresses += [self.flag(w["command"], "--health-listen") for w in self.workers.values()]
        ports = [address.rsplit(":", 1)[1] for address in addresses]
        self.assertEqual(len(ports), len(set(ports)), addresses)

    def test_workers_reach_the_master(self):
        master = self.flag(self.services["master"]["command"], "--listen")
        for name, worker in self.workers.items():
            self.assertEqual(self.flag(worker["command"], "--master"), master, name)

    def test_tokens_from_files_and_split(self):
        master_files = self.services["master"]["env_file"]
        self.assertTrue(any(f.endswith("/client.env") for f in master_files))
        self.assertTrue(any(f.endswith("/worker.env") for f in master_files))
        for name, worker in self.workers.items():
            self.assertTrue(all(f.endswith("/worker.env") for f in worker["env_file"]), name)
        for service in self.services.values():
            self.assertNotIn("TOKEN", " ".join(service["command"]))
            self.assertFalse(any("TOKEN" in key for key in service.get("environment", {})))

    def test_persistent_store_restart_policies_and_read_only_roots(self):
        master = self.services["master"]
        self.assertIn("tessera-data:/data", master["volumes"])
        self.assertIn("tessera-data", self.compose["volumes"])
        for name, service in self.services.items():
            self.assertIn(service["restart"], ("always", "unless-stopped", "on-failure"), name)
            self.assertTrue(service["read_only"], name)
            self.assertEqual(service["network_mode"], "host", name)



class HostNetworkWrapper(unittest.TestCase):
    """The wrapper runs $PODMAN with the arguments it keeps; a stand-in prints them as JSON."""

    def run_wrapper(self, *arguments):
        wrapper = os.path.join(os.path.dirname(os.path.abspath(ARGS.compose)),
                               "podman-host-network.sh")
        with tempfile.TemporaryDirectory() as scratch:
            stand_in = os.path.join(scratch, "podman")
            with open(stand_in, "w") as text:
                text.write(f"#!{sys.executable}\nimport json, sys\n"
                           "print(json.dumps(sys.argv[1:]))\n")
            os.chmod(stand_in, 0o755)
            result = subprocess.run(["sh", wrapper, *arguments], capture_output=True, text=True,
                                    timeout=30, env=dict(os.environ, PODMAN=stand_in))
        self.assertEqual(result.returncode, 0, result.stderr)
        return json.loads(result.stdout)

    def test_host_network_run_loses_the_project_network_and_alias_only(self):
        # What podman-compose 1.0.3 runs for a service with network_mode: host.
        kept = self.run_wrapper("run", "--name=p_master_1", "-d", "--network", "host",
                                "-e", "A=b c", "--net", "p_default", "--network-alias", "master",
                                "--restart", "unless-stopped", "image", "master", "--listen",
                                "127.0.0.1:7070")
        self.assertEqual(kept, ["run", "--name=p_master_1", "-d", "--network", "host", "-e",
                                "A=b c", "--restart", "unless-stopped", "image", "master",
                                "--listen", "127.0.0.1:7070"])
        self.assertEqual(self.run_wrapper("create", "--network=host", "--net", "p_default",
                                          "--network-alias=w", "image"),
                         ["create", "--network=host", "image"])

    def test_everything_else_passes_through_unchanged(self):
        for arguments in (["run", "--net", "p_default", "--network-alias", "m", "image"],
                          ["volume", "create", "p_data"], ["network", "exists", "p_default"],
                          ["ps", "-a", "--format", "{{ index .Labels \"x\"}}"]):
            self.assertEqual(self.run_wrapper(*arguments), arguments)


if __name__ == "__main__":
    parser = argparse.ArgumentParser()
    parser.add_argument("--binary", required=True)
    parser.add_argument("--compose", required=True)
    ARGS, rest = parser.parse_known_args()
    unittest.main(argv=[sys.argv[0]] + rest, verbosity=2)
