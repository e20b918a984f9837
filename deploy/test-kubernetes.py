#!/usr/bin/python3
"""The pods of deploy/kubernetes as podman containers, read from the manifests themselves: with
no cluster here, this is the nearest run of what a kubelet would start. Each container gets its
manifest's image, args ($(VAR) filled in as Kubernetes does, --threads from limits.cpu the way
the downward API rounds it), env (secretKeyRef values from secret.example.yaml), user and group,
read-only root, dropped capabilities, no privilege escalation, CPU and memory limits, and its
volumes: an emptyDir as a root-owned host folder of mode 0777, the master's claim as a volume owned by root with
its fsGroup (as a kubelet leaves them). The worker shares the master's network namespace (two
pods on one loopback, the master's pod name resolving to it). Then each probe is asked as the
kubelet would (grpc port and service), a job is submitted through the client Service name and
must end DONE with its frames on the master's volume.
  sudo python3 deploy/test-kubernetes.py    (needs $TESSERA_IMAGE, made by deploy/test-compose.sh)
Not part of CI (it needs podman); tests/deploy/check_kubernetes.py checks the manifests in CI."""

import math
import os
import re
import shutil
import subprocess
import sys
import tempfile
import time

import yaml

REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
MANIFESTS = os.path.join(REPO, "deploy", "kubernetes")
PREFIX = "tessera-kube-test"
SCRATCH = tempfile.mkdtemp(prefix="tessera-kube-test.", dir="/var/tmp")
START = time.time()


def say(message):
    print(f"[test-kubernetes {time.time() - START:4.0f}s] {message}", flush=True)


def podman(*arguments, check=True):
    result = subprocess.run(["podman", *arguments], capture_output=True, text=True, timeout=300)
    if check and result.returncode != 0:
        raise SystemExit(f"FAIL: podman {' '.join(arguments)}: "
                         f"{(result.stdout + result.stderr).strip()}")
    return result.stdout.strip()


def load(name):
    with open(os.path.join(MANIFESTS, name)) as text:
        return [d for d in yaml.safe_load_all(text) if d]


def cores(quantity):
    """A CPU quantity in whole cores, rounded up (the downward API with divisor 1)."""
    text = str(quantity)
    return math.ceil(int(text[:-1]) / 1000) if text.endswith("m") else math.ceil(float(text))


def env_of(container, secrets):
    values = {}
    for variable in container.get("env", []):
        source = variable.get("valueFrom", {})
        if "secretKeyRef" in source:
            reference = source["secretKeyRef"]
            values[variable["name"]] = secrets[reference["name"]]["stringData"][reference["key"]]
        elif "resourceFieldRef" in source:
            field = source["resourceFieldRef"]
            kind, resource = field["resource"].split(".")
            assert resource == "cpu" and str(field.get("divisor", "1")) == "1", field
            values[variable["name"]] = str(cores(container["resources"][kind]["cpu"]))
        else:
            values[variable["name"]] = variable["value"]
    return values


def options(pod, container, secrets, name):
    """podman run options for one container of a pod spec, and its environment."""
    env = env_of(container, secrets)
    context = {**pod.get("securityContext", {}), **container.get("securityContext", {})}
    command = ["--name", name, "--image-volume", "ignore",
               "--user", f"{context['runAsUser']}:{context['runAsGroup']}",
               "--cpus", str(cores(container["resources"]["limits"]["cpu"])),
               "--memory", container["resources"]["limits"]["memory"].replace("Gi", "g")
               .replace("Mi", "m")]
    if "fsGroup" in context:
        command += ["--group-add", str(context["fsGroup"])]
    if context.get("readOnlyRootFilesystem"):
        command.append("--read-only")
    if context.get("allowPrivilegeEscalation") is False:
        command += ["--security-opt", "no-new-privileges"]
    for capability in context.get("capabilities", {}).get("drop", []):
        command += ["--cap-drop", capability]
    for key, value in env.items():
        command += ["-e", f"{key}={value}"]
    volumes = {v["name"]: v for v in pod.get("volumes", [])}
    for mount in container.get("volumeMounts", []):
        if mount["name"] in volumes and "emptyDir" in volumes[mount["name"]]:
            # What a kubelet makes for an emptyDir: a host folder of root's, mode 0777.
            folder = tempfile.mkdtemp(prefix=f"{name}-{mount['name']}-", dir=SCRATCH)
            os.chmod(folder, 0o777)
            command += ["-v", f"{folder}:{mount['mountPath']}"]
        else:  # a claim from volumeClaimTemplates, new and empty the first time
            volume = f"{PREFIX}-{mount['name']}"
            if subprocess.run(["podman", "volume", "exists", volume]).returncode != 0:
                podman("volume", "create", volume)
                path = podman("volume", "inspect", volume, "--format", "{{.Mountpoint}}")
                os.chown(path, 0, context.get("fsGroup", 0))
                os.chmod(path, 0o2775)
            # nocopy: no copy-up of the image's /data (which would hand the volume to its owner).
            command += ["-v", f"{volume}:{mount['mountPath']}:nocopy"]
    return command, env


def run_pod(workload, secrets, network, extra):
    """The workload's init containers to their end, then its one container, as its pod spec
    says."""
    pod = workload["spec"]["template"]["spec"]
    for init in pod.get("initContainers", []):
        name = f"{PREFIX}-{init['name']}"
        command, _ = options(pod, init, secrets, name)
        podman("run", "--rm", "--network", "none", *command, "--entrypoint", init["command"][0],
               init["image"], *init["command"][1:])
        say(f"init container {init['name']}: {' '.join(init['command'])}")
    (container,) = pod["containers"]
    name = f"{PREFIX}-{container['name']}"
    command, env = options(pod, container, secrets, name)
    args = [re.sub(r"\$\((\w+)\)", lambda m: env[m.group(1)], a) for a in container["args"]]
    podman("run", "-d", "--network", network, *command, *extra, container["image"], *args)
    say(f"{name}: {' '.join(args)}")
    return name, container, env


def health(container_name, port, service):
    command = ["exec", container_name, "tessera", "health", f"127.0.0.1:{port}", "--timeout", "2"]
    if service:
        command += ["--service", service]
    result = subprocess.run(["podman", *command], capture_output=True, text=True, timeout=60)
    return result.returncode, result.stdout.strip()


def wait_health(container_name, port, service, seconds=60):
    deadline = time.time() + seconds
    while True:
        status = health(container_name, port, service)
        if status[0] == 0 or time.time() > deadline:
            return status
        time.sleep(1)


def main():
    # This machine's kernel needs runc (crun refuses its cgroup set-up) and these ulimits.
    conf = open(os.path.join(SCRATCH, "containers.conf"), "w")
    conf.write('[containers]\ndefault_ulimits = ["nofile=1024:1024", "nproc=1024:1024"]\n'
               '[engine]\nruntime = "runc"\n')
    conf.close()
    os.environ["CONTAINERS_CONF"] = conf.name
    image = os.environ.get("TESSERA_IMAGE", "localhost/tessera:0.1.0")
    if subprocess.run(["podman", "image", "exists", image]).returncode != 0:
        raise SystemExit(f"FAIL: no image {image} (run sh deploy/test-compose.sh first)")
    secrets = {s["metadata"]["name"]: s for s in load("secret.example.yaml")}
    master_docs, worker_docs = load("master.yaml"), load("worker.yaml")
    (master_set,) = [d for d in master_docs if d["kind"] == "StatefulSet"]
    (worker_set,) = [d for d in worker_docs if d["kind"] == "Deployment"]
    services = [d["metadata"]["name"] for d in master_docs if d["kind"] == "Service"]
    (api_service,) = [d["metadata"]["name"] for d in master_docs
                      if d["kind"] == "Service" and d["spec"].get("clusterIP") != "None"]
    pod_name = f"{master_set['metadata']['name']}-0.{master_set['spec']['serviceName']}"
    for document in (master_set, worker_set):
        document["spec"]["template"]["spec"]["containers"][0]["image"] = image

    # Cluster DNS for the pod name and the Services: both containers share one loopback.
    hosts = os.path.join(SCRATCH, "hosts")
    with open(hosts, "w") as text:
        text.write("127.0.0.1 localhost " + " ".join([pod_name] + services) + "\n")
    os.chmod(hosts, 0o644)
    master, master_container, master_env = run_pod(
        master_set, secrets, "none",
        ["-v", f"{hosts}:/etc/hosts:ro", "-v", f"{REPO}/scenes:/scenes:ro"])
    worker, worker_container, worker_env = run_pod(worker_set, secrets, f"container:{master}",
                                                   ["-v", f"{hosts}:/etc/hosts:ro"])
    say(f"{worker}: --threads {worker_env['TESSERA_THREADS']} from limits.cpu "
        f"{worker_container['resources']['limits']['cpu']}")

    for name, container in ((master, master_container), (worker, worker_container)):
        for kind in ("readinessProbe", "livenessProbe"):
            probe = container[kind]["grpc"]
            status = wait_health(master, probe["port"], probe.get("service", ""))
            if status[0] != 0:
                logs = podman("logs", "--tail", "10", name, check=False)
                raise SystemExit(f"FAIL: {name} {kind} (port {probe['port']}, service "
                                 f"{probe.get('service', '')!r}): {status[1]}\n{logs}")
            say(f"{name} {kind}: grpc port {probe['port']} service "
                f"{probe.get('service', '')!r} {status[1]}")
    uid = podman("exec", worker, "id", "-u")
    touch = subprocess.run(["podman", "exec", worker, "touch", "/probe"], capture_output=True)
    if uid != str(worker_set["spec"]["template"]["spec"]["securityContext"]["runAsUser"]) or \
            touch.returncode == 0:
        raise SystemExit(f"FAIL: worker uid {uid}, root writable: {touch.returncode == 0}")
    say(f"the worker runs as uid {uid} on a read-only root")

    client = ["exec", "-e", f"TESSERA_CLIENT_TOKEN={master_env['TESSERA_CLIENT_TOKEN']}", master,
              "tessera"]
    api = f"{api_service}:7070"
    job = podman(*client, "submit", "/scenes/motion-blur.txtpb", "--master", api,
                 "-o", "kube/ball.####.exr")
    final = podman(*client, "watch", job, "--master", api).splitlines()[-1]
    if "DONE" not in final:
        raise SystemExit(f"FAIL: {final}")
    frames = podman("exec", master, "sh", "-c", "ls /data/output/kube | grep -c 'exr$'")
    if frames != "12":
        raise SystemExit(f"FAIL: {frames} of 12 frames in /data/output/kube")
    say(f"submitted through {api}: {final}; 12 frames on the master's volume")
    say(f"PASS in {time.time() - START:.0f} s")


if __name__ == "__main__":
    try:
        main()
    finally:
        for name in ("worker", "master"):
            subprocess.run(["podman", "rm", "-f", "-v", f"{PREFIX}-{name}"], capture_output=True)
        subprocess.run(["podman", "volume", "rm", "-f", f"{PREFIX}-data"], capture_output=True)
        shutil.rmtree(SCRATCH, ignore_errors=True)
        say("torn down")
