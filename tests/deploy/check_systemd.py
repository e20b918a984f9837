"""The units in deploy/systemd as systemd itself reads them: `systemd-analyze verify` finds no
problem, `systemd-analyze security --offline=true` rates each at most 4.0, ExecStart uses only
flags the built binary has, the user and folders the units need are made by the sysusers.d
and tmpfiles.d files (run for real into a scratch root), master and worker read separate token
files, and workers run at Nice 19. The systemd parts are skipped (with the reason) only when the
systemd tools are not installed."""

import argparse
import glob
import os
import re
import shutil
import stat
import subprocess
import sys
import tempfile
import unittest

import tessera_processes as tp

ARGS = None
MAX_EXPOSURE = 4.0
INSTALLED_BINARY = "/usr/local/bin/tessera"
ANALYZE = shutil.which("systemd-analyze")
SYSUSERS = shutil.which("systemd-sysusers")
TMPFILES = shutil.which("systemd-tmpfiles")


def read_unit(path):
    """{key: [values]} of the [Service] and [Unit] sections, continuation lines joined."""
    with open(path) as text:
        joined = re.sub(r"\\\n\s*", " ", text.read())
    values = {}
    for line in joined.splitlines():
        line = line.strip()
        if not line or line.startswith(("#", ";", "[")):
            continue
        key, _, value = line.partition("=")
        values.setdefault(key, []).append(value)
    return values


def units():
    return sorted(glob.glob(os.path.join(ARGS.units, "*.service")))


class SystemdUnits(unittest.TestCase):
    def test_units_exist(self):
        names = [os.path.basename(u) for u in units()]
        self.assertIn("tessera-master.service", names)
        self.assertIn("tessera-worker@.service", names)

    @unittest.skipUnless(ANALYZE, "systemd-analyze is not installed (Debian package systemd)")
    def test_systemd_analyze_verify(self):
        # verify checks that ExecStart's binary exists: point the units at the built one.
        with tempfile.TemporaryDirectory() as scratch:
            paths = []
            for unit in units():
                with open(unit) as text:
                    content = text.read()
                self.assertIn(INSTALLED_BINARY, content)
                # A template is verified as the template: systemd 252 cannot verify an
                # instance loaded from a file path.
                path = os.path.join(scratch, os.path.basename(unit))
                with open(path, "w") as text:
                    text.write(content.replace(INSTALLED_BINARY, os.path.abspath(ARGS.binary)))
                paths.append(path)
            result = subprocess.run([ANALYZE, "verify"] + paths, capture_output=True, text=True,
                                    timeout=120)
            # Lines about units of the host (not ours) are not the units' problem.
            ours = [line for line in (result.stdout + result.stderr).splitlines()
                    if "tessera" in line]
            self.assertEqual(ours, [], "\n".join(ours))
            self.assertEqual(result.returncode, 0, result.stdout + result.stderr)

    @unittest.skipUnless(ANALYZE, "systemd-analyze is not installed (Debian package systemd)")
    def test_security_exposure_at_most_4(self):
        for unit in units():
            result = subprocess.run([ANALYZE, "security", "--offline=true", unit],
                                    capture_output=True, text=True, timeout=120)
            found = re.search(r"Overall exposure level for \S+: ([0-9.]+)", result.stdout)
            self.assertIsNotNone(found, result.stdout + result.stderr)
            exposure = float(found.group(1))
            print(f"{os.path.basename(unit)}: exposure {exposure}", file=sys.stderr)
            self.assertLessEqual(exposure, MAX_EXPOSURE, result.stdout)

    def test_exec_start_flags_exist_in_the_binary(self):
        for unit in units():
            command = read_unit(unit)["ExecStart"][0].split()
            self.assertEqual(command[0], INSTALLED_BINARY)
            known = tp.options_of(ARGS.binary, command[1])
            for argument in command[2:]:
                if argument.startswith("-"):
                    self.assertIn(argument.split("=", 1)[0], known, f"{unit}: {argument}")

    def test_sysusers_and_tmpfiles_make_what_the_units_use(self):
        with open(os.path.join(ARGS.units, "tessera.sysusers.conf")) as text:
            users = {line.split()[1] for line in text if line.startswith("u ")}
        with open(os.path.join(ARGS.units, "tessera.tmpfiles.conf")) as text:
            folders = {line.split()[1]: line.split() for line in text if line.startswith("d ")}
        for unit in units():
            service = read_unit(unit)
            self.assertIn(service["User"][0], users, unit)
            for path in " ".join(service.get("ReadWritePaths", [])).split():
                self.assertIn(path, folders, f"{unit}: ReadWritePaths {path}")
                self.assertEqual(folders[path][3], service["User"][0], f"{path} owner")
            command = service["ExecStart"][0].split()
            for flag in ("--output-root", "--asset-root"):
                if flag in command:
                    self.assertIn(command[command.index(flag) + 1], folders, flag)
            for env_file in service["EnvironmentFile"]:
                self.assertIn(os.path.dirname(env_file.lstrip("-")), folders, env_file)

    @unittest.skipUnless(SYSUSERS and TMPFILES,
                         "systemd-sysusers or systemd-tmpfiles is not installed (Debian package "
                         "systemd)")
    def test_sysusers_and_tmpfiles_create_them_in_a_scratch_root(self):
        # What the install steps do, into an empty root: the user exists afterwards, and each
        # folder a unit writes or reads its tokens from exists with the owner and mode it needs.
        with tempfile.TemporaryDirectory() as root:
            for kind, name in (("sysusers.d", "tessera.sysusers.conf"),
                               ("tmpfiles.d", "tessera.tmpfiles.conf")):
                os.makedirs(os.path.join(root, "etc", kind))
                shutil.copy(os.path.join(ARGS.units, name),
                            os.path.join(root, "etc", kind, "tessera.conf"))
            for command in ([SYSUSERS, f"--root={root}"], [TMPFILES, f"--root={root}", "--create"]):
                result = subprocess.run(command, capture_output=True, text=True, timeout=60)
                self.assertEqual(result.returncode, 0, result.stdout + result.stderr)
            with open(os.path.join(root, "etc", "passwd")) as text:
                users = {f[0]: int(f[2]) for f in (line.split(":") for line in text)}
            with open(os.path.join(root, "etc", "group")) as text:
                groups = {f[0]: int(f[2]) for f in (line.split(":") for line in text)}
            for unit in units():
                service = read_unit(unit)
                user, group = service["User"][0], service["Group"][0]
                self.assertIn(user, users, unit)
                self.assertIn(group, groups, unit)
                command = service["ExecStart"][0].split()
                written = " ".join(service.get("ReadWritePaths", [])).split()
                if "--output-root" in command:
                    written.append(command[command.index("--output-root") + 1])
                for path in written:
                    info = os.stat(root + path)
                    self.assertEqual(info.st_uid, users[user], f"{unit}: {path} owner")
                    self.assertTrue(info.st_mode & stat.S_IWUSR, f"{unit}: {path} writable")
                if "--asset-root" in command:
                    info = os.stat(root + command[command.index("--asset-root") + 1])
                    self.assertTrue(info.st_gid == groups[group] or info.st_mode & stat.S_IROTH)
                for env_file in service["EnvironmentFile"]:
                    info = os.stat(root + os.path.dirname(env_file.lstrip("-")))
                    self.assertEqual(info.st_gid, groups[group], f"{env_file}: folder group")
                    self.assertEqual(info.st_mode & 0o007, 0, f"{env_file}: others get nothing")

    def test_separate_token_files_and_a_niced_worker(self):
        master = read_unit(os.path.join(ARGS.units, "tessera-master.service"))
        worker = read_unit(os.path.join(ARGS.units, "tessera-worker@.service"))
        self.assertTrue(set(master["EnvironmentFile"]).isdisjoint(worker["EnvironmentFile"]))
        self.assertEqual(worker["Nice"], ["19"])


if __name__ == "__main__":
    parser = argparse.ArgumentParser()
    parser.add_argument("--binary", required=True)
    parser.add_argument("--units", required=True)
    ARGS, rest = parser.parse_known_args()
    unittest.main(argv=[sys.argv[0]] + rest, verbosity=2)
