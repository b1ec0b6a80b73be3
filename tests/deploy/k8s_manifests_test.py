#!/usr/bin/python3
"""Structural test of the Kubernetes manifests in deploy/k8s (no cluster runs here).

It renders the overlay (default deploy/k8s/overlays/lab, or $UAVRECON_K8S_OVERLAY) with a small
renderer of the kustomize subset the manifests use (resources, namespace, labels,
configMapGenerator without name hashes, strategic-merge patches); anything outside that subset
is refused, not guessed. When kubectl is installed, `kubectl kustomize` must render the same
objects. Then it checks what a cluster would only tell at run time: one Recreate server with
probes that reach it (gRPC health, or HTTPS /healthz when TLS is on), tokens and
TLS files on Secret mounts, mounts and claims that exist, Service ports that reach container
ports, flags and ports that agree, an Indexed sweep Job whose completions equal
`uavrecon sweep count` of the sweep file it ships, limits, non-root, explicit pull policies.

The mutation tests break copies of the manifests on purpose and require each check to fail.

Run: /usr/bin/python3 tests/deploy/k8s_manifests_test.py   (CTest: k8s_manifests_test)
The CLI for `sweep count` is $UAVRECON_CLI, else build/client/uavrecon; when it has no `sweep`
command the sweep file is counted here. The server that must accept the Deployment's arguments
is $UAVRECON_SERVER_BIN, else build/server/uavrecon-server (skipped when missing).
"""

import copy
import functools
import itertools
import json
import os
import re
import shutil
import signal
import subprocess
import sys
import tempfile
import time
import unittest

import yaml

REPO = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
K8S_DIR = os.path.join(REPO, "deploy", "k8s")
DEFAULT_OVERLAY = os.path.join(K8S_DIR, "overlays", "lab")
OVERLAY = os.environ.get("UAVRECON_K8S_OVERLAY", DEFAULT_OVERLAY)
CLI = os.environ.get("UAVRECON_CLI", os.path.join(REPO, "build", "client", "uavrecon"))
SERVER = os.environ.get("UAVRECON_SERVER_BIN",
                        os.path.join(REPO, "build", "server", "uavrecon-server"))

TLS_TESTDATA = os.path.join(REPO, "tests", "server", "auth", "testdata")

CLUSTER_SCOPED = {"Namespace", "PersistentVolume", "StorageClass", "ClusterRole",
                  "ClusterRoleBinding", "CustomResourceDefinition", "PriorityClass"}


class KustomizeSubsetError(Exception):
    pass


# ---------------------------------------------------------------------------------------------
# The renderer: the kustomize subset used by deploy/k8s.

KUSTOMIZATION_KEYS = {"apiVersion", "kind", "resources", "namespace", "labels", "patches",
                      "configMapGenerator", "generatorOptions"}
# Strategic-merge keys of the lists the manifests may patch (from the Kubernetes OpenAPI).
MERGE_KEYS = {"containers": "name", "initContainers": "name", "volumes": "name", "env": "name",
              "envFrom": None, "volumeMounts": "mountPath", "imagePullSecrets": "name"}


def _load_yaml_docs(path):
    with open(path, encoding="utf-8") as f:
        return [d for d in yaml.safe_load_all(f) if d is not None]


def _kustomization_file(directory):
    for name in ("kustomization.yaml", "kustomization.yml", "Kustomization"):
        path = os.path.join(directory, name)
        if os.path.isfile(path):
            return path
    raise KustomizeSubsetError(f"no kustomization file in {directory}")


def _key(obj):
    meta = obj.get("metadata", {})
    return (obj.get("kind"), meta.get("namespace"), meta.get("name"))


def _merge_list(base, patch, field):
    merge_key = MERGE_KEYS.get(field)
    if field == "ports":
        merge_key = "containerPort" if all("containerPort" in p for p in patch) else "port"
    if merge_key is None:
        return copy.deepcopy(patch)
    out = copy.deepcopy(base)
    for item in patch:
        if not isinstance(item, dict) or merge_key not in item:
            raise KustomizeSubsetError(f"patch list {field} item without merge key {merge_key}")
        for i, existing in enumerate(out):
            if existing.get(merge_key) == item[merge_key]:
                out[i] = strategic_merge(existing, item)
                break
        else:
            out.append(copy.deepcopy(item))
    return out


def strategic_merge(base, patch, field=None):
    """Strategic merge patch without $patch directives (refused)."""
    if isinstance(base, dict) and isinstance(patch, dict):
        out = copy.deepcopy(base)
        for k, v in patch.items():
            if k.startswith("$"):
                raise KustomizeSubsetError(f"patch directive {k} is not in the subset")
            if v is None:
                out.pop(k, None)
            elif k in out and isinstance(out[k], list) and isinstance(v, list):
                out[k] = _merge_list(out[k], v, k)
            elif k in out:
                out[k] = strategic_merge(out[k], v, k)
            else:
                out[k] = copy.deepcopy(v)
        return out
    return copy.deepcopy(patch)


def _generate_config_map(directory, spec, options):
    unknown = set(spec) - {"name", "files", "literals", "behavior"}
    if unknown or spec.get("behavior", "create") != "create":
        raise KustomizeSubsetError(f"configMapGenerator {spec.get('name')}: {sorted(unknown)}")
    if not options.get("disableNameSuffixHash"):
        raise KustomizeSubsetError("configMapGenerator with a name hash is not in the subset")
    data = {}
    for entry in spec.get("files", []):
        key, _, path = entry.rpartition("=") if "=" in entry else (os.path.basename(entry), "", entry)
        with open(os.path.join(directory, path), encoding="utf-8") as f:
            data[key] = f.read()
    for entry in spec.get("literals", []):
        key, _, value = entry.partition("=")
        data[key] = value
    return {"apiVersion": "v1", "kind": "ConfigMap", "metadata": {"name": spec["name"]},
            "data": data}


def render(directory):
    """The objects `kubectl kustomize directory` prints, for the subset; raises otherwise."""
    directory = os.path.abspath(directory)
    kust = _load_yaml_docs(_kustomization_file(directory))[0]
    unknown = set(kust) - KUSTOMIZATION_KEYS
    if unknown:
        raise KustomizeSubsetError(f"{directory}: kustomization keys not in the subset: {sorted(unknown)}")
    objects = []
    for res in kust.get("resources", []):
        path = os.path.join(directory, res)
        objects.extend(render(path) if os.path.isdir(path) else _load_yaml_docs(path))
    options = kust.get("generatorOptions", {})
    if set(options) - {"disableNameSuffixHash"}:
        raise KustomizeSubsetError(f"generatorOptions not in the subset: {sorted(options)}")
    for spec in kust.get("configMapGenerator", []):
        objects.append(_generate_config_map(directory, spec, options))
    # kustomize's order: patches, then namespace, then labels.
    for patch in kust.get("patches", []):
        if set(patch) != {"path"}:
            raise KustomizeSubsetError(f"patch {patch}: only `path:` patches are in the subset")
        for doc in _load_yaml_docs(os.path.join(directory, patch["path"])):
            matches = [i for i, o in enumerate(objects)
                       if o.get("kind") == doc.get("kind")
                       and o["metadata"]["name"] == doc["metadata"]["name"]]
            if len(matches) != 1:
                raise KustomizeSubsetError(f"patch {patch['path']} matches {len(matches)} objects")
            objects[matches[0]] = strategic_merge(objects[matches[0]], doc)
    namespace = kust.get("namespace")
    if namespace:
        for o in objects:
            if o.get("kind") not in CLUSTER_SCOPED:
                o.setdefault("metadata", {})["namespace"] = namespace
    for entry in kust.get("labels", []):
        if set(entry) - {"pairs", "includeSelectors"} or entry.get("includeSelectors"):
            raise KustomizeSubsetError(f"labels entry {entry}: only pairs without selectors")
        for o in objects:
            o.setdefault("metadata", {}).setdefault("labels", {}).update(entry["pairs"])
    return objects


def kubectl_render(directory):
    kubectl = shutil.which("kubectl")
    if not kubectl:
        return None
    out = subprocess.run([kubectl, "kustomize", directory], check=True, capture_output=True,
                         text=True).stdout
    return [d for d in yaml.safe_load_all(out) if d is not None]


# ---------------------------------------------------------------------------------------------
# Sweep size.

def count_sweep_here(sweep_path):
    """Missions of a sweep file: trials x cases (at least one) x grid points."""
    with open(sweep_path, encoding="utf-8") as f:
        sweep = json.load(f)
    trials = int(sweep.get("trials", 1))
    cases = max(1, len(sweep.get("cases", [])))
    points = 1
    for values in sweep.get("grid", {}).values():
        points *= len(values)
    return trials * cases * points


@functools.lru_cache(maxsize=None)
def cli_has_sweep():
    """Whether the CLI lists a `sweep` command with `count` (`X --help` exits 0 for any X)."""
    if not os.access(CLI, os.X_OK):
        return False
    top = subprocess.run([CLI, "--help"], capture_output=True, text=True).stdout
    if not re.search(r"^\s+sweep\s", top, re.M):
        return False
    sub = subprocess.run([CLI, "sweep", "--help"], capture_output=True, text=True).stdout
    return re.search(r"^\s+count\s", sub, re.M) is not None


def count_sweep(sweep_path):
    """`uavrecon sweep count` when the CLI has it, else counted here. Returns (n, how)."""
    if cli_has_sweep():
        r = subprocess.run([CLI, "sweep", "count", sweep_path], capture_output=True, text=True)
        if r.returncode != 0:
            raise AssertionError(f"uavrecon sweep count {sweep_path} exit {r.returncode}: {r.stderr}")
        return int(r.stdout.strip()), "uavrecon sweep count"
    return count_sweep_here(sweep_path), "counted by the test (CLI without `sweep`)"


# ---------------------------------------------------------------------------------------------
# The checks: each returns the problems found, as sentences.

def _by_kind(objects, kind):
    return [o for o in objects if o.get("kind") == kind]


def _find(objects, kind, name):
    for o in objects:
        if o.get("kind") == kind and o["metadata"].get("name") == name:
            return o
    return None


def _pod_templates(objects):
    for o in objects:
        if o.get("kind") in ("Deployment", "Job", "StatefulSet", "DaemonSet"):
            yield o, o["spec"]["template"]["spec"]


def _containers(pod):
    return pod.get("initContainers", []) + pod.get("containers", [])


def _port_of(address):
    m = re.fullmatch(r"(.*):(\d+)", str(address))
    return (m.group(1), int(m.group(2))) if m else (None, None)


_QUANTITY = re.compile(r"^(\d+(?:\.\d+)?)(m|Ki|Mi|Gi|Ti|k|M|G|T)?$")
_FACTORS = {None: 1, "m": 1e-3, "k": 1e3, "M": 1e6, "G": 1e9, "T": 1e12,
            "Ki": 2**10, "Mi": 2**20, "Gi": 2**30, "Ti": 2**40}


def _quantity(q):
    m = _QUANTITY.match(str(q))
    if not m:
        raise ValueError(f"bad quantity {q}")
    return float(m.group(1)) * _FACTORS[m.group(2)]


def check_kinds(objects):
    problems = []
    want = {"Namespace": 1, "ConfigMap": 2, "PersistentVolumeClaim": 2, "Deployment": 1,
            "Service": 1, "Job": 2}
    for kind, n in want.items():
        if len(_by_kind(objects, kind)) < n:
            problems.append(f"expected at least {n} {kind}, found {len(_by_kind(objects, kind))}")
    namespaces = {o["metadata"]["name"] for o in _by_kind(objects, "Namespace")}
    for o in objects:
        if o.get("kind") in CLUSTER_SCOPED:
            continue
        ns = o["metadata"].get("namespace")
        if ns not in namespaces:
            problems.append(f"{o['kind']}/{o['metadata']['name']} in namespace {ns}, not one the overlay creates")
    return problems


def check_containers(objects):
    """Images, pull policy, resources, non-root, mounts and references of every pod."""
    problems = []
    config_maps = {o["metadata"]["name"]: o for o in _by_kind(objects, "ConfigMap")}
    claims = {o["metadata"]["name"] for o in _by_kind(objects, "PersistentVolumeClaim")}
    for owner, pod in _pod_templates(objects):
        where = f"{owner['kind']}/{owner['metadata']['name']}"
        pod_sc = pod.get("securityContext", {})
        volumes = {v["name"]: v for v in pod.get("volumes", [])}
        for v in volumes.values():
            if "persistentVolumeClaim" in v and v["persistentVolumeClaim"]["claimName"] not in claims:
                problems.append(f"{where}: volume {v['name']} claims "
                                f"{v['persistentVolumeClaim']['claimName']}, which no PVC declares")
            if "configMap" in v and v["configMap"]["name"] not in config_maps:
                problems.append(f"{where}: volume {v['name']} names missing ConfigMap {v['configMap']['name']}")
        for c in _containers(pod):
            cw = f"{where} container {c['name']}"
            image = c.get("image", "")
            if not image:
                problems.append(f"{cw}: no image")
            if c.get("imagePullPolicy") not in ("IfNotPresent", "Never", "Always"):
                problems.append(f"{cw}: imagePullPolicy not explicit (image {image}: "
                                "`latest` or no tag defaults to Always)")
            res = c.get("resources", {})
            for part in ("requests", "limits"):
                for r in ("cpu", "memory"):
                    if r not in res.get(part, {}):
                        problems.append(f"{cw}: no resources.{part}.{r}")
            for r in ("cpu", "memory"):
                try:
                    if (r in res.get("requests", {}) and r in res.get("limits", {}) and
                            _quantity(res["requests"][r]) > _quantity(res["limits"][r])):
                        problems.append(f"{cw}: {r} request above its limit")
                except ValueError as e:
                    problems.append(f"{cw}: {e}")
            sc = {**pod_sc, **c.get("securityContext", {})}
            if sc.get("runAsNonRoot") is not True:
                problems.append(f"{cw}: runAsNonRoot is not true")
            if sc.get("runAsUser", 1) == 0:
                problems.append(f"{cw}: runAsUser 0")
            if c.get("securityContext", {}).get("allowPrivilegeEscalation") is not False:
                problems.append(f"{cw}: allowPrivilegeEscalation is not false")
            for m in c.get("volumeMounts", []):
                if m["name"] not in volumes:
                    problems.append(f"{cw}: mounts volume {m['name']}, which the pod does not declare")
            # Every $(VAR) in command/args must be defined, or Kubernetes passes it literally.
            defined = set()
            for e in c.get("env", []):
                defined.add(e["name"])
                ref = e.get("valueFrom", {}).get("configMapKeyRef")
                if ref:
                    cm = config_maps.get(ref["name"])
                    if cm is None or ref["key"] not in cm.get("data", {}):
                        problems.append(f"{cw}: env {e['name']} from missing ConfigMap key "
                                        f"{ref['name']}/{ref['key']}")
            for src in c.get("envFrom", []):
                name = src.get("configMapRef", {}).get("name")
                if name not in config_maps:
                    problems.append(f"{cw}: envFrom missing ConfigMap {name}")
                else:
                    defined |= set(config_maps[name].get("data", {}))
            for arg in c.get("command", []) + c.get("args", []):
                for var in re.findall(r"\$\(([A-Za-z_][A-Za-z0-9_]*)\)", arg):
                    if var not in defined:
                        problems.append(f"{cw}: $({var}) in command/args is not defined in its env")
    return problems


def _server(objects):
    deps = _by_kind(objects, "Deployment")
    dep = deps[0] if deps else None
    if dep is None:
        return None, None
    for c in dep["spec"]["template"]["spec"]["containers"]:
        if "uavrecon-server" in " ".join(c.get("command", []) + [c.get("image", "")]):
            return dep, c
    return dep, dep["spec"]["template"]["spec"]["containers"][0]


def _env_value(objects, container, name):
    for e in container.get("env", []):
        if e["name"] == name:
            return e.get("value")
    for src in container.get("envFrom", []):
        cm = _find(objects, "ConfigMap", src.get("configMapRef", {}).get("name"))
        if cm and name in cm.get("data", {}):
            return cm["data"][name]
    return None


def _flag(objects, container, flag):
    """The value a container passes for --flag, with $(VAR) expanded from its env."""
    args = container.get("command", []) + container.get("args", [])
    for i, a in enumerate(args):
        value = None
        if a.startswith(flag + "="):
            value = a[len(flag) + 1:]
        elif a == flag and i + 1 < len(args):
            value = args[i + 1]
        if value is not None:
            return re.sub(r"\$\(([A-Za-z_][A-Za-z0-9_]*)\)",
                          lambda m: str(_env_value(objects, container, m.group(1))), value)
    return None


def check_server(objects):
    problems = []
    dep, c = _server(objects)
    if dep is None:
        return ["no Deployment"]
    spec = dep["spec"]
    if spec.get("replicas") != 1:
        problems.append(f"Deployment replicas {spec.get('replicas')}, must be 1 (SQLite WAL: one host)")
    if spec.get("strategy", {}).get("type") != "Recreate":
        problems.append(f"Deployment strategy {spec.get('strategy')}, must be Recreate "
                        "(a rolling update runs two servers on one database)")
    template_labels = spec["template"].get("metadata", {}).get("labels", {})
    for k, v in spec.get("selector", {}).get("matchLabels", {}).items():
        if template_labels.get(k) != v:
            problems.append(f"Deployment selector {k}={v} does not match its pod template")
    ports = {p.get("name"): p["containerPort"] for p in c.get("ports", [])}
    if "grpc" not in ports or "http" not in ports:
        problems.append(f"server container ports {ports}: needs ports named grpc and http")
        return problems
    grpc_host, grpc_port = _port_of(_flag(objects, c, "--grpc-address"))
    http_host, http_port = _port_of(_flag(objects, c, "--http-address"))
    if grpc_port != ports["grpc"]:
        problems.append(f"--grpc-address port {grpc_port} is not the container's grpc port {ports['grpc']}")
    if http_port != ports["http"]:
        problems.append(f"--http-address port {http_port} is not the container's http port {ports['http']}")
    for host, what in ((grpc_host, "--grpc-address"), (http_host, "--http-address")):
        if host not in ("0.0.0.0", "[::]"):
            problems.append(f"{what} binds {host}: must be 0.0.0.0 in a pod, or the Service cannot reach it")
    if not _flag(objects, c, "--data-dir"):
        problems.append("server has no --data-dir")
    else:
        data_dir = _flag(objects, c, "--data-dir")
        mounts = {m["mountPath"]: m["name"] for m in c.get("volumeMounts", [])}
        vols = {v["name"]: v for v in spec["template"]["spec"].get("volumes", [])}
        vol = vols.get(mounts.get(data_dir), {})
        claim = vol.get("persistentVolumeClaim", {}).get("claimName")
        pvc = _find(objects, "PersistentVolumeClaim", claim)
        if pvc is None:
            problems.append(f"--data-dir {data_dir} is not on a PersistentVolumeClaim mount")
        elif "ReadWriteOnce" not in pvc["spec"].get("accessModes", []) and \
                "ReadWriteOncePod" not in pvc["spec"].get("accessModes", []):
            problems.append(f"data PVC {claim} is not ReadWriteOnce (SQLite WAL must stay on one host)")
    tls = _flag(objects, c, "--tls-cert") is not None
    for probe in ("startupProbe", "livenessProbe", "readinessProbe"):
        p = c.get(probe)
        if not p:
            if probe != "startupProbe":
                problems.append(f"server has no {probe}")
            continue
        problems += _probe_problems(probe, p, ports, tls)
    problems += _secret_file_problems(objects, dep, c)
    grace = _flag(objects, c, "--grace-period-s")
    kill_after = spec["template"]["spec"].get("terminationGracePeriodSeconds", 30)
    if grace is not None and float(grace) >= kill_after:
        problems.append(f"--grace-period-s {grace} is not below terminationGracePeriodSeconds "
                        f"{kill_after}: the kubelet would kill missions before they are recorded")
    return problems


def _probe_problems(probe, p, ports, tls):
    """A server probe: grpc.health.v1 on the gRPC port, or with TLS (which the kubelet's gRPC
    probe cannot speak) GET /healthz over HTTPS on the HTTP port with a loopback Host."""
    kinds = sorted(k for k in ("grpc", "httpGet", "tcpSocket", "exec") if k in p)
    want = "httpGet" if tls else "grpc"
    if kinds != [want]:
        return [f"server {probe} is {kinds}, want a {want} probe" + (" (TLS is on)" if tls else "")]
    if not tls:
        problems = []
        if p["grpc"].get("port") != ports["grpc"]:
            problems.append(f"server {probe} grpc port {p['grpc'].get('port')} is not the "
                            f"container's grpc port {ports['grpc']}")
        if p["grpc"].get("service", "") != "":
            problems.append(f"server {probe} asks service {p['grpc']['service']!r}; "
                            "the server answers the empty name")
        return problems
    get = p["httpGet"]
    problems = []
    if get.get("port") not in (ports["http"], "http"):
        problems.append(f"server {probe} httpGet port {get.get('port')} is not the container's "
                        f"http port {ports['http']}")
    if get.get("path") != "/healthz":
        problems.append(f"server {probe} path {get.get('path')}: only /healthz needs no token")
    if get.get("scheme") != "HTTPS":
        problems.append(f"server {probe} scheme {get.get('scheme', 'HTTP')}: the server speaks HTTPS")
    hosts = [h["value"] for h in get.get("httpHeaders", []) if h["name"].lower() == "host"]
    if hosts != ["localhost"]:
        problems.append(f"server {probe} sends Host {hosts or 'the pod IP'}, not localhost "
                        "(--http-allowed-host may refuse other names)")
    return problems


def _secret_file_problems(objects, dep, c):
    """--auth-tokens (required: the server binds 0.0.0.0) and the TLS files must be files of
    mounted Secret volumes."""
    problems = []
    if _flag(objects, c, "--auth-tokens") is None:
        problems.append("server has no --auth-tokens: it refuses to bind 0.0.0.0 without tokens")
    volumes = {v["name"]: v for v in dep["spec"]["template"]["spec"].get("volumes", [])}
    secret_dirs = {m["mountPath"]: volumes.get(m["name"], {}).get("secret", {})
                   for m in c.get("volumeMounts", []) if "secret" in volumes.get(m["name"], {})}
    for flag in ("--auth-tokens", "--tls-cert", "--tls-key"):
        path = _flag(objects, c, flag)
        if path is None:
            continue
        directory, name = os.path.split(path)
        secret = secret_dirs.get(directory)
        if secret is None:
            problems.append(f"{flag} {path} is not on a Secret mount")
        elif "items" in secret and name not in [i["path"] for i in secret["items"]]:
            problems.append(f"{flag} {path}: Secret {secret.get('secretName')} mounts no {name}")
    return problems


def check_service(objects):
    problems = []
    dep, c = _server(objects)
    services = _by_kind(objects, "Service")
    if not services or dep is None:
        return ["no Service or no Deployment"]
    svc = services[0]
    labels = dep["spec"]["template"]["metadata"].get("labels", {})
    selector = svc["spec"].get("selector", {})
    if not selector or any(labels.get(k) != v for k, v in selector.items()):
        problems.append(f"Service selector {selector} does not select the server's pods {labels}")
    by_name = {p.get("name"): p["containerPort"] for p in c.get("ports", [])}
    numbers = set(by_name.values())
    seen = {}
    for p in svc["spec"].get("ports", []):
        target = p.get("targetPort", p["port"])
        number = by_name.get(target) if isinstance(target, str) else target
        if number not in numbers:
            problems.append(f"Service port {p.get('name')} targets {target}, not a container port")
            continue
        if p["port"] != number:
            problems.append(f"Service port {p.get('name')} is {p['port']} but reaches container port {number}")
        seen[p.get("name")] = p["port"]
    for name in ("grpc", "http"):
        if name not in seen:
            problems.append(f"Service has no {name} port")
    return problems


def _sweep_job(objects):
    for job in _by_kind(objects, "Job"):
        for c in job["spec"]["template"]["spec"]["containers"]:
            if "run-index" in c.get("command", []) + c.get("args", []):
                return job, c
    return None, None


def check_sweep_job(objects, count=count_sweep):
    problems = []
    job, c = _sweep_job(objects)
    if job is None:
        return ["no Job runs `uavrecon sweep run-index`"]
    spec = job["spec"]
    pod = spec["template"]["spec"]
    if spec.get("completionMode") != "Indexed":
        problems.append(f"sweep Job completionMode {spec.get('completionMode')}, must be Indexed")
    if "backoffLimit" not in spec:
        problems.append("sweep Job has no backoffLimit")
    if pod.get("restartPolicy") != "Never":
        problems.append("sweep Job restartPolicy must be Never (podFailurePolicy, per-index backoff)")
    argv = c.get("command", []) + c.get("args", [])
    words = [os.path.basename(a) for a in argv]
    try:
        at = words.index("sweep")
        if words[at + 1] != "run-index" or os.path.basename(argv[0]) != "uavrecon":
            raise ValueError
    except (ValueError, IndexError):
        problems.append(f"sweep Job does not run `uavrecon sweep run-index`: {argv}")
        return problems
    sweep_path = argv[at + 2]
    index = argv[argv.index("--index") + 1] if "--index" in argv else None
    if index != "$(JOB_COMPLETION_INDEX)":
        problems.append(f"sweep Job passes --index {index}, not $(JOB_COMPLETION_INDEX)")
    out = argv[argv.index("--out") + 1] if "--out" in argv else None
    mounts = {m["mountPath"]: m for m in c.get("volumeMounts", [])}
    vols = {v["name"]: v for v in pod.get("volumes", [])}
    out_vol = vols.get(mounts.get(out, {}).get("name"), {})
    claim = out_vol.get("persistentVolumeClaim", {}).get("claimName")
    pvc = _find(objects, "PersistentVolumeClaim", claim)
    if pvc is None:
        problems.append(f"sweep Job --out {out} is not a PVC mount")
    elif "ReadWriteMany" not in pvc["spec"].get("accessModes", []):
        problems.append(f"results PVC {claim} is not ReadWriteMany (pods on many nodes write it)")
    sweep_dir, sweep_file = os.path.split(sweep_path)
    cm_vol = vols.get(mounts.get(sweep_dir, {}).get("name"), {})
    cm = _find(objects, "ConfigMap", cm_vol.get("configMap", {}).get("name"))
    if cm is None or sweep_file not in cm.get("data", {}):
        problems.append(f"sweep file {sweep_path} is not a key of a ConfigMap mounted at {sweep_dir}")
        return problems
    # The pod's /sweeps, written out: every key of the ConfigMap (a base_spec file beside it).
    with tempfile.TemporaryDirectory() as tmp:
        for key, text in cm["data"].items():
            with open(os.path.join(tmp, key), "w", encoding="utf-8") as f:
                f.write(text)
        n, how = count(os.path.join(tmp, sweep_file))
    if spec.get("completions") != n:
        problems.append(f"sweep Job completions {spec.get('completions')} != {n} missions in "
                        f"{sweep_file} ({how})")
    parallelism = spec.get("parallelism", 1)
    if not 1 <= parallelism <= n:
        problems.append(f"sweep Job parallelism {parallelism} not in 1..{n}")
    return problems


def check_import_job(objects):
    problems = []
    sweep_job, _ = _sweep_job(objects)
    imports = [j for j in _by_kind(objects, "Job") if j is not sweep_job]
    if not imports:
        return ["no import Job"]
    job = imports[0]
    c = job["spec"]["template"]["spec"]["containers"][0]
    text = "\n".join(c.get("command", []) + c.get("args", []))
    if not re.search(r"uavrecon import\b", text):
        problems.append("import Job does not run `uavrecon import`")
    if "--server" not in text:
        problems.append("import Job passes no --server")
    server = _env_value(objects, c, "UAVRECON_SERVER")
    host, port = _port_of(server)
    svc = _find(objects, "Service", host)
    if svc is None or port not in [p["port"] for p in svc["spec"]["ports"] if p.get("name") == "grpc"]:
        problems.append(f"import Job server {server} is not the Service's gRPC port")
    if job["spec"].get("suspend") is not True:
        problems.append("import Job must be created suspended (resumed once the sweep has ended)")
    token = [e for e in c.get("env", []) if e["name"] == "UAVRECON_TOKEN"]
    if not token or "secretKeyRef" not in token[0].get("valueFrom", {}):
        problems.append("import Job sends no UAVRECON_TOKEN from a Secret (the server has --auth-tokens)")
    _, run = _sweep_job(objects)
    if run is not None:
        run_mounts = {m["mountPath"] for m in run.get("volumeMounts", [])}
        volumes = {v["name"]: v for v in job["spec"]["template"]["spec"].get("volumes", [])}
        for m in c.get("volumeMounts", []):
            if "persistentVolumeClaim" in volumes.get(m["name"], {}) and m["mountPath"] not in run_mounts:
                problems.append(f"import Job mounts {m['mountPath']}, which the sweep Job does not write")
    return problems


ALL_CHECKS = (check_kinds, check_containers, check_server, check_service, check_sweep_job,
              check_import_job)


def all_problems(objects):
    return [p for check in ALL_CHECKS for p in check(objects)]


# ---------------------------------------------------------------------------------------------

def _canonical(objects):
    return sorted((json.dumps(o, sort_keys=True) for o in objects))


class RenderTest(unittest.TestCase):
    def test_renderer_matches_kubectl_kustomize(self):
        ours = render(OVERLAY)
        theirs = kubectl_render(OVERLAY)
        if theirs is None:
            self.skipTest("kubectl not installed: the subset renderer alone is used")
        self.assertEqual(_canonical(ours), _canonical(theirs))

    def test_renderer_refuses_what_it_does_not_implement(self):
        with tempfile.TemporaryDirectory() as tmp:
            with open(os.path.join(tmp, "kustomization.yaml"), "w") as f:
                f.write("resources: []\nimages:\n  - name: uavrecon\n    newTag: v2\n")
            with self.assertRaises(KustomizeSubsetError):
                render(tmp)


class ManifestTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.objects = render(OVERLAY)

    def assertNoProblems(self, problems):
        self.assertFalse(problems, "\n  " + "\n  ".join(problems))

    def test_kinds_and_namespace(self):
        self.assertNoProblems(check_kinds(self.objects))

    def test_containers_images_resources_mounts_non_root(self):
        self.assertNoProblems(check_containers(self.objects))

    def test_server_deployment(self):
        self.assertNoProblems(check_server(self.objects))

    def test_service_ports(self):
        self.assertNoProblems(check_service(self.objects))

    def test_sweep_job(self):
        self.assertNoProblems(check_sweep_job(self.objects))

    def test_import_job(self):
        self.assertNoProblems(check_import_job(self.objects))

    # The built server starts with the Deployment's arguments, $(VAR)s expanded from the
    # ConfigMap (a renamed flag or a bad value fails here); only what cannot exist here is
    # replaced: the folders, the Secrets' files (a tokens file, the test certificate), and
    # 0.0.0.0:port by 127.0.0.1:0.
    def test_server_accepts_the_deployment_arguments(self):
        if not os.access(SERVER, os.X_OK):
            self.skipTest(f"no server at {SERVER}")
        _, c = _server(self.objects)
        with tempfile.TemporaryDirectory() as tmp:
            argv = [SERVER]
            for a in c.get("args", []):
                flag, _, value = a.partition("=")
                value = re.sub(r"\$\(([A-Za-z_][A-Za-z0-9_]*)\)",
                               lambda m: str(_env_value(self.objects, c, m.group(1))), value)
                if flag in ("--grpc-address", "--http-address"):
                    value = "127.0.0.1:0"
                elif flag == "--data-dir":
                    value = os.path.join(tmp, "data")
                elif flag == "--web-dir":
                    value = os.path.join(REPO, "web")
                elif flag == "--auth-tokens":
                    value = os.path.join(tmp, "tokens")
                    with open(value, "w") as f:
                        f.write("k8s-test-token-0123456789 full\n")
                elif flag in ("--tls-cert", "--tls-key"):
                    value = os.path.join(TLS_TESTDATA, "server_cert.pem" if flag == "--tls-cert"
                                         else "server_key.pem")
                argv.append(f"{flag}={value}" if _ else flag)
            with open(os.path.join(tmp, "server.log"), "w+") as log:
                proc = subprocess.Popen(argv, stdout=log, stderr=subprocess.STDOUT)
                try:
                    for _ in range(300):
                        log.seek(0)
                        text = log.read()
                        if "listening" in text or proc.poll() is not None:
                            break
                        time.sleep(0.1)
                    self.assertIsNone(proc.poll(), f"{argv} exited {proc.returncode}: {text}")
                    self.assertIn("listening", text, f"{argv} did not listen in 30 s: {text}")
                finally:
                    if proc.poll() is None:
                        proc.send_signal(signal.SIGTERM)
                        proc.wait(timeout=60)
                self.assertEqual(proc.returncode, 0, f"SIGTERM exit {proc.returncode}")

    # The import Job's script, run by its own shell with a stand-in CLI that records its
    # calls: every index's folder is imported, a missing one is named and fails the Job.
    def test_import_job_script(self):
        sweep_job, _ = _sweep_job(self.objects)
        job = [j for j in _by_kind(self.objects, "Job") if j is not sweep_job][0]
        c = job["spec"]["template"]["spec"]["containers"][0]
        cm = _find(self.objects, "ConfigMap", "uavrecon-sweep")
        sweep_id = cm["data"]["sweep-id"]
        with tempfile.TemporaryDirectory() as tmp:
            sweeps, results = os.path.join(tmp, "sweeps"), os.path.join(tmp, "results")
            os.makedirs(sweeps)
            for key, text in cm["data"].items():
                with open(os.path.join(sweeps, key), "w", encoding="utf-8") as f:
                    f.write(text)
            n, _ = count_sweep(os.path.join(sweeps, "sweep.json"))
            fake = os.path.join(tmp, "uavrecon")
            with open(fake, "w") as f:
                f.write(f"#!/bin/sh\necho \"$*\" >> {tmp}/calls\n"
                        f"[ \"$1 $2\" = \"sweep count\" ] && echo {n}\nexit 0\n")
            os.chmod(fake, 0o755)
            script = (c["args"][0].replace("/usr/local/bin/uavrecon", fake)
                      .replace("/sweeps/", sweeps + "/").replace("/results/", results + "/"))
            env = {**os.environ, **{e["name"]: e["value"] for e in c["env"] if "value" in e},
                   "SWEEP_ID": sweep_id}
            dirs = [os.path.join(results, "%s-%03d" % (sweep_id, i)) for i in range(n)]
            for d in dirs[:-1]:
                os.makedirs(d)
                open(os.path.join(d, "summary.json"), "w").close()
            r = subprocess.run(c["command"] + [script], env=env, capture_output=True, text=True)
            self.assertNotEqual(r.returncode, 0, "a missing folder must fail the import Job")
            self.assertIn(dirs[-1], r.stderr)
            os.makedirs(dirs[-1])
            open(os.path.join(dirs[-1], "summary.json"), "w").close()
            os.remove(os.path.join(tmp, "calls"))
            r = subprocess.run(c["command"] + [script], env=env, capture_output=True, text=True)
            self.assertEqual(r.returncode, 0, r.stderr)
            with open(os.path.join(tmp, "calls")) as f:
                calls = f.read().splitlines()
            server = env["UAVRECON_SERVER"]
            self.assertEqual(calls[0], f"health --server {server}")
            self.assertEqual(calls[-1], "import " + " ".join(dirs) + f" --server {server}")

    def test_sweep_counted_like_the_cli(self):
        if not cli_has_sweep():
            self.skipTest(f"{CLI} has no `sweep count`")
        for sweep in (os.path.join(OVERLAY, "sweep.json"),
                      os.path.join(REPO, "deploy", "slurm", "test-sweep.json")):
            if os.path.isfile(sweep):
                self.assertEqual(count_sweep(sweep)[0], count_sweep_here(sweep), sweep)


# Each mutation: (file under deploy/k8s, text, replacement, words one problem must contain).
MUTATIONS = [
    ("base/server-deployment.yaml", "replicas: 1", "replicas: 2", "replicas 2"),
    ("base/server-deployment.yaml", "type: Recreate", "type: RollingUpdate", "must be Recreate"),
    ("base/server-deployment.yaml", "livenessProbe:\n            httpGet:\n              path: /healthz\n              port: 8080",
     "livenessProbe:\n            httpGet:\n              path: /healthz\n              port: 8081", "httpGet port 8081"),
    ("base/server-deployment.yaml", "readinessProbe:\n            httpGet:",
     "readinessProbe:\n            tcpSocket:", "want a httpGet probe (TLS is on)"),
    ("base/server-deployment.yaml", "scheme: HTTPS", "scheme: HTTP", "scheme HTTP"),
    ("base/server-deployment.yaml", "                  value: localhost", "                  value: uavrecon",
     "not localhost"),
    ("base/server-deployment.yaml", "            - --auth-tokens=/etc/uavrecon/auth/tokens\n", "",
     "no --auth-tokens"),
    ("base/server-deployment.yaml", "              mountPath: /etc/uavrecon/auth\n",
     "              mountPath: /etc/uavrecon/auth-x\n", "is not on a Secret mount"),
    ("base/server-deployment.yaml", "                path: tokens", "                path: token",
     "mounts no tokens"),
    ("base/sweep-import-job.yaml", "            - name: UAVRECON_TOKEN\n", "            - name: UAVRECON_TOKEN_X\n",
     "sends no UAVRECON_TOKEN"),
    ("base/server-deployment.yaml", "containerPort: 50051", "containerPort: 50061", "grpc port 50061"),
    ("base/server-deployment.yaml", "              mountPath: /var/lib/uavrecon",
     "              mountPath: /var/lib/uavrecon-x", "not on a PersistentVolumeClaim"),
    ("base/server-deployment.yaml", "claimName: uavrecon-data", "claimName: uavrecon-db",
     "which no PVC declares"),
    ("base/server-deployment.yaml", "terminationGracePeriodSeconds: 45",
     "terminationGracePeriodSeconds: 20", "terminationGracePeriodSeconds 20"),
    ("base/server-deployment.yaml", "runAsNonRoot: true", "runAsNonRoot: false", "runAsNonRoot"),
    ("base/server-config.yaml", '"0.0.0.0:50051"', '"127.0.0.1:50051"', "binds 127.0.0.1"),
    ("base/server-config.yaml", '"0.0.0.0:8080"', '"0.0.0.0:8081"', "http port 8080"),
    ("base/server-service.yaml", "targetPort: grpc", "targetPort: grpcs", "not a container port"),
    ("base/server-service.yaml", "port: 8080\n", "port: 80\n", "is 80 but reaches"),
    ("base/server-data-pvc.yaml", "[ReadWriteOnce]", "[ReadWriteMany]", "not ReadWriteOnce"),
    ("base/results-pvc.yaml", "[ReadWriteMany]", "[ReadWriteOnce]", "not ReadWriteMany"),
    ("base/sweep-job.yaml", "completionMode: Indexed", "completionMode: NonIndexed", "must be Indexed"),
    ("base/sweep-job.yaml", "- $(JOB_COMPLETION_INDEX)", '- "0"', "not $(JOB_COMPLETION_INDEX)"),
    ("base/sweep-job.yaml", "  backoffLimit: 10\n", "", "no backoffLimit"),
    ("base/sweep-job.yaml", "          imagePullPolicy: IfNotPresent\n", "", "imagePullPolicy not explicit"),
    ("base/sweep-job.yaml", "            limits:\n              cpu: \"2\"\n", "            limits:\n",
     "no resources.limits.cpu"),
    ("base/sweep-job.yaml", "            - name: results\n              mountPath: /results",
     "            - name: result\n              mountPath: /results", "does not declare"),
    ("base/sweep-job.yaml", "key: sweep-id", "key: sweep-name", "missing ConfigMap key"),
    ("base/sweep-job.yaml", "            - --sweep-id\n            - $(SWEEP_ID)\n",
     "            - --sweep-id\n            - $(SWEEP_NAME)\n", "$(SWEEP_NAME)"),
    ("base/sweep-import-job.yaml", "value: uavrecon:50051", "value: uavrecon:8080",
     "not the Service's gRPC port"),
    ("base/sweep-import-job.yaml", "suspend: true", "suspend: false", "created suspended"),
    ("overlays/lab/sweep-job-patch.yaml", "completions: 9", "completions: 8", "completions 8 != 9"),
    ("overlays/lab/sweep.json", "[0.2, 0.4, 0.8]", "[0.2, 0.4, 0.8, 1.6]", "completions 9 != 12"),
    ("overlays/lab/kustomization.yaml", "  - namespace.yaml\n", "", "not one the overlay creates"),
]


class MutationTest(unittest.TestCase):
    """The checks must fail on broken copies of the manifests (always the repository's)."""

    def test_every_mutation_is_caught(self):
        rel_overlay = os.path.relpath(DEFAULT_OVERLAY, K8S_DIR)
        for path, old, new, expected in MUTATIONS:
            with self.subTest(path=path, broken=new.strip() or f"removed {old.strip()}"):
                with tempfile.TemporaryDirectory() as tmp:
                    copy_dir = os.path.join(tmp, "k8s")
                    shutil.copytree(K8S_DIR, copy_dir)
                    target = os.path.join(copy_dir, path)
                    with open(target, encoding="utf-8") as f:
                        text = f.read()
                    self.assertIn(old, text, f"mutation no longer applies to {path}")
                    with open(target, "w", encoding="utf-8") as f:
                        f.write(text.replace(old, new, 1))
                    problems = all_problems(render(os.path.join(copy_dir, rel_overlay)))
                    self.assertTrue(any(expected in p for p in problems),
                                    f"no problem mentions {expected!r}; problems: {problems}")


if __name__ == "__main__":
    print(f"overlay {OVERLAY}; CLI {CLI} ({'has' if cli_has_sweep() else 'no'} `sweep count`); "
          f"kubectl {shutil.which('kubectl') or 'not installed'}", file=sys.stderr)
    unittest.main(verbosity=2)
