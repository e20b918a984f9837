"""`tessera health` against a real master and worker: exit 0 only when SERVING, and a worker
whose master cannot be reached is NOT_SERVING (ready) while still SERVING "liveness"."""

import argparse
import sys
import unittest

import tessera_processes as tp

BINARY = None


class HealthVerb(unittest.TestCase):
    def test_master_serving_and_unknown_service(self):
        with tp.Farm(BINARY) as farm:
            _, address = farm.start_master()
            self.assertEqual(tp.health(BINARY, address), (0, "SERVING"))
            status, line = tp.health(BINARY, address, "no.such.Service")
            self.assertEqual(status, 1)
            self.assertTrue(line.startswith("SERVICE_UNKNOWN"), line)

    def test_nothing_listening_is_unreachable(self):
        status, line = tp.health(BINARY, f"127.0.0.1:{tp.free_port()}", timeout=1)
        self.assertEqual(status, 1)
        self.assertTrue(line.startswith("UNREACHABLE"), line)

    def test_worker_without_master_is_alive_but_not_ready(self):
        with tp.Farm(BINARY) as farm:
            _, health = farm.start_worker(f"127.0.0.1:{tp.free_port()}")
            self.assertEqual(tp.wait_health(BINARY, health, "liveness", "SERVING"), (0, "SERVING"))
            self.assertEqual(tp.health(BINARY, health, "readiness"), (1, "NOT_SERVING"))
            self.assertEqual(tp.health(BINARY, health, ""), (1, "NOT_SERVING"))

    def test_worker_readiness_follows_its_master(self):
        with tp.Farm(BINARY) as farm:
            master, address = farm.start_master()
            _, health = farm.start_worker(address)
            self.assertEqual(tp.wait_health(BINARY, health, "readiness", "SERVING"),
                             (0, "SERVING"), farm.log("worker"))
            self.assertEqual(tp.health(BINARY, health, ""), (0, "SERVING"))
            farm.stop(master)
            self.assertEqual(tp.wait_health(BINARY, health, "readiness", "NOT_SERVING"),
                             (1, "NOT_SERVING"), farm.log("worker"))
            self.assertEqual(tp.health(BINARY, health, "liveness"), (0, "SERVING"))


if __name__ == "__main__":
    parser = argparse.ArgumentParser()
    parser.add_argument("--binary", required=True)
    args, rest = parser.parse_known_args()
    BINARY = args.binary
    unittest.main(argv=[sys.argv[0]] + rest, verbosity=2)
