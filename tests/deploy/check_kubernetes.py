"""No API server runs here, so every manifest in deploy/kubernetes is checked against the built
binary instead: the flags in each container's args exist in `tessera VERB --help`, the ports
agree (listen flags, containerPorts, Services, probes, the workers' --master), the probes are
gRPC probes whose service names the real binary answers SERVING, secrets are referenced by a
key that the example Secret has, and the deploy rules of docs/DEPLOY.md hold (pull policy,
non-root, read-only root, requests and limits, threads from the CPU limit)."""

import argparse
import glob
import os
import re
import sys
import unittest

import yaml

import tessera_processes as tp

ARGS = None


def load_manifests(directory):
    documents = []
    for path in sorted(glob.glob(os.path.join(directory, "*.yaml"))):
        with open(path) as text:
            for document in yaml.safe_load_all(text):
                if document:
                    documents.append((os.path.basename(path), document))
    return documents


def pod_spec(document):
    return document["spec"]["template"]["spec"]


def flag_value(args, flag):
    for index, argument in enumerate(args):
        if argument == flag and index + 1 < len(args):
            return args[index + 1]
        if argument.startswith(flag + "="):
            return argument.split("=", 1)[1]
    return None


def port_of(address):
    return int(address.rsplit(":", 1)[1])


class Manifests(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.documents = load_manifests(ARGS.manifests)
        cls.by_kind = {}
        for name, document in cls.documents:
            cls.by_kind.setdefault(document["kind"], []).append(document)
        cls.workloads = cls.by_kind.get("StatefulSet", []) + cls.by_kind.get("Deployment", [])
        cls.containers = [(w, c) for w in cls.workloads for c in pod_spec(w)["containers"]]
        cls.roles = {c["args"][0]: (w, c) for w, c in cls.containers}

    def test_every_document_is_a_known_kind_with_a_name(self):
        kinds = {"Service", "StatefulSet", "Deployment", "Secret", "PodDisruptionBudget",
                 "Kustomization"}
        for name, document in self.documents:
            self.assertIn(document.get("kind"), kinds, name)
            if document["kind"] != "Kustomization":
                self.assertTrue(document["metadata"]["name"], name)
        self.assertEqual(set(self.roles), {"master", "worker"})

    def test_kustomization_lists_every_workload_file_but_not_the_example_secret(self):
        (kustomization,) = self.by_kind["Kustomization"]
        listed = set(kustomization["resources"])
        files = {os.path.basename(p) for p in glob.glob(os.path.join(ARGS.manifests, "*.yaml"))}
        self.assertEqual(listed, files - {"kustomization.yaml", "secret.example.yaml"})

    def test_flags_exist_in_the_binary(self):
        for workload, container in self.containers:
            args = container["args"]
            known = tp.options_of(ARGS.binary, args[0])
            for argument in args[1:]:
                if argument.startswith("-"):
                    self.assertIn(argument.split("=", 1)[0], known,
                                  f"{workload['metadata']['name']}: tessera {args[0]} has no "
                                  f"{argument}")

    def test_variables_in_args_are_defined(self):
        for _, container in self.containers:
            defined = {e["name"] for e in container.get("env", [])}
            for argument in container["args"]:
                for variable in re.findall(r"\$\((\w+)\)", argument):
                    self.assertIn(variable, defined, container["name"])

    def test_image_is_documented_and_never_pulled_when_present(self):
        with open(ARGS.docs) as text:
            docs = text.read()
        for _, container in self.containers:
            self.assertEqual(container.get("imagePullPolicy"), "IfNotPresent", container["name"])
            self.assertIn(container["image"], docs, "the image name is documented")
            self.assertNotIn(":latest", container["image"])

    def test_requests_and_limits_on_every_container(self):
        for _, container in self.containers:
            for kind in ("requests", "limits"):
                for resource in ("cpu", "memory"):
                    self.assertIn(resource, container["resources"][kind], container["name"])

    def test_non_root_with_a_read_only_root_and_writable_mounts_for_every_path(self):
        for workload, container in self.containers:
            pod = pod_spec(workload).get("securityContext", {})
            own = container.get("securityContext", {})
            self.assertTrue(own.get("runAsNonRoot", pod.get("runAsNonRoot")), container["name"])
            self.assertNotEqual(own.get("runAsUser", pod.get("runAsUser")), 0)
            self.assertTrue(own.get("readOnlyRootFilesystem"), container["name"])
            self.assertFalse(own.get("allowPrivilegeEscalation", True), container["name"])
            volumes = {v["name"] for v in pod_spec(workload).get("volumes", [])}
            volumes |= {t["metadata"]["name"]
                        for t in workload["spec"].get("volumeClaimTemplates", [])}
            mounts = [m["mountPath"] for m in container.get("volumeMounts", [])]
            for mount in container.get("volumeMounts", []):
                self.assertIn(mount["name"], volumes, container["name"])
            self.assertIn("/tmp", mounts, "a read-only root needs a scratch /tmp")
            for flag in ("--data", "--output-root", "--asset-root", "--cache"):
                path = flag_value(container["args"], flag)
                if path:
                    self.assertTrue(any(path == m or path.startswith(m.rstrip("/") + "/")
                                        for m in mounts), f"{flag} {path} is on no volume")
            # The worker makes its cache folder and refuses one another user owns (it holds
            # other jobs' assets); a volume's root is root's, so the cache must lie inside one.
            cache = flag_value(container["args"], "--cache")
            if cache:
                self.assertNotIn(cache.rstrip("/"), [m.rstrip("/") for m in mounts],
                                 f"--cache {cache} is a volume's root, owned by root")

    def test_init_containers_follow_the_same_rules(self):
        for workload in self.workloads:
            for init in pod_spec(workload).get("initContainers", []):
                self.assertEqual(init.get("imagePullPolicy"), "IfNotPresent", init["name"])
                self.assertEqual(init["image"], pod_spec(workload)["containers"][0]["image"])
                own = init.get("securityContext", {})
                self.assertTrue(own.get("readOnlyRootFilesystem"), init["name"])
                self.assertFalse(own.get("allowPrivilegeEscalation", True), init["name"])
                for kind in ("requests", "limits"):
                    self.assertIn("cpu", init["resources"][kind], init["name"])

    def test_an_asset_root_on_a_claim_is_made_before_the_master_starts(self):
        # The master refuses every job while its --asset-root is missing, and a new claim is
        # empty: an init container with the claim mounted must make the folder.
        master_set, master = self.roles["master"]
        root = flag_value(master["args"], "--asset-root")
        claims = {t["metadata"]["name"] for t in master_set["spec"].get("volumeClaimTemplates", [])}
        (mount,) = [m for m in master["volumeMounts"]
                    if root.startswith(m["mountPath"].rstrip("/") + "/")]
        if mount["name"] not in claims:
            return
        made = [i for i in pod_spec(master_set).get("initContainers", [])
                if i.get("command", [])[:2] == ["/bin/mkdir", "-p"] and root in i["command"]
                and any(m["name"] == mount["name"] and m["mountPath"] == mount["mountPath"]
                        for m in i.get("volumeMounts", []))]
        self.assertTrue(made, f"nothing makes --asset-root {root} on the claim {mount['name']}")

    def test_secrets_are_referenced_by_existing_keys_and_tokens_are_split(self):
        secrets = {s["metadata"]["name"]: s for s in self.by_kind["Secret"]}
        for _, container in self.containers:
            for variable in container.get("env", []):
                reference = variable.get("valueFrom", {}).get("secretKeyRef")
                if not reference:
                    continue
                secret = secrets[reference["name"]]
                keys = set(secret.get("stringData", {})) | set(secret.get("data", {}))
                self.assertIn(reference["key"], keys, variable["name"])
        (secret,) = self.by_kind["Secret"]
        values = list(secret["stringData"].values())
        self.assertEqual(len(values), len(set(values)), "client and worker tokens differ")
        worker_env = {e["name"] for e in self.roles["worker"][1].get("env", [])}
        self.assertNotIn("TESSERA_CLIENT_TOKEN", worker_env, "workers never get the client token")
        master_env = {e["name"] for e in self.roles["master"][1].get("env", [])}
        self.assertTrue({"TESSERA_CLIENT_TOKEN", "TESSERA_WORKER_TOKEN"} <= master_env)

    def test_worker_threads_come_from_its_cpu_limit(self):
        _, worker = self.roles["worker"]
        threads = flag_value(worker["args"], "--threads")
        (variable,) = re.fullmatch(r"\$\((\w+)\)", threads).groups()
        (definition,) = [e for e in worker["env"] if e["name"] == variable]
        field = definition["valueFrom"]["resourceFieldRef"]
        self.assertEqual(field["resource"], "limits.cpu")
        self.assertEqual(field["containerName"], worker["name"])
        self.assertEqual(str(field.get("divisor", "1")), "1")

    def test_services_ports_and_the_workers_master_address_agree(self):
        master_set, master = self.roles["master"]
        listen = port_of(flag_value(master["args"], "--listen"))
        ports = {p["name"]: p["containerPort"] for p in master["ports"]}
        self.assertIn(listen, ports.values())
        # The gRPC API, and the web monitor and metrics when the master serves them.
        served = {listen}
        for flag in ("--monitor-listen", "--metrics-listen"):
            if flag_value(master["args"], flag) is not None:
                served.add(port_of(flag_value(master["args"], flag)))
        self.assertEqual(served, set(ports.values()), "a containerPort for each listen flag")
        labels = master_set["spec"]["template"]["metadata"]["labels"]
        services = {s["metadata"]["name"]: s for s in self.by_kind["Service"]}
        headless = services[master_set["spec"]["serviceName"]]
        self.assertEqual(headless["spec"].get("clusterIP"), "None", "the StatefulSet's is headless")
        cluster_ips = [s for s in services.values() if s["spec"].get("clusterIP") != "None"]
        self.assertTrue(cluster_ips, "a ClusterIP Service for clients")
        for service in services.values():
            self.assertTrue(set(service["spec"]["selector"].items()) <= set(labels.items()))
            for port in service["spec"]["ports"]:
                target = port.get("targetPort", port["port"])
                self.assertIn(ports.get(target, target), served, service["metadata"]["name"])
            self.assertIn(listen, [ports.get(p.get("targetPort", p["port"]), p.get("targetPort"))
                                   for p in service["spec"]["ports"]], service["metadata"]["name"])
        worker_set, worker = self.roles["worker"]
        host, port = flag_value(worker["args"], "--master").rsplit(":", 1)
        first_pod = f"{master_set['metadata']['name']}-0.{headless['metadata']['name']}"
        self.assertIn(host, [first_pod] + list(services), "--master names a Service or the pod")
        service = headless if host == first_pod else services[host]
        self.assertIn(int(port), [p["port"] for p in service["spec"]["ports"]])
        budgets = self.by_kind["PodDisruptionBudget"]
        worker_labels = worker_set["spec"]["template"]["metadata"]["labels"]
        self.assertTrue(any(set(b["spec"]["selector"]["matchLabels"].items())
                            <= set(worker_labels.items()) for b in budgets))

    def test_probes_are_grpc_on_the_health_port_and_the_binary_serves_them(self):
        for role in ("master", "worker"):
            _, container = self.roles[role]
            flag = "--listen" if role == "master" else "--health-listen"
            health_port = port_of(flag_value(container["args"], flag))
            self.assertIn(health_port, [p["containerPort"] for p in container["ports"]])
            for kind in ("livenessProbe", "readinessProbe"):
                self.assertEqual(container[kind]["grpc"]["port"], health_port, f"{role} {kind}")
        # The names the probes ask for, asked of a real master and a worker connected to it.
        with tp.Farm(ARGS.binary) as farm:
            _, master_address = farm.start_master()
            _, worker_health = farm.start_worker(master_address)
            for role, address in (("master", master_address), ("worker", worker_health)):
                for kind in ("readinessProbe", "livenessProbe"):
                    service = self.roles[role][1][kind]["grpc"].get("service", "")
                    self.assertEqual(tp.wait_health(ARGS.binary, address, service, "SERVING"),
                                     (0, "SERVING"), f"{role} {kind} service {service!r}")


if __name__ == "__main__":
    parser = argparse.ArgumentParser()
    parser.add_argument("--binary", required=True)
    parser.add_argument("--manifests", required=True)
    parser.add_argument("--docs", required=True)
    ARGS, rest = parser.parse_known_args()
    unittest.main(argv=[sys.argv[0]] + rest, verbosity=2)
