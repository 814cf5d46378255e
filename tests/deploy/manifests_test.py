#!/usr/bin/env python3
"""Checks the deployment files that cannot be exercised here (no Docker engine, no cluster).

Every YAML file under deploy/ must parse; the Kubernetes set must hold a Deployment, Services, a
HorizontalPodAutoscaler, the PostgreSQL StatefulSet with a PVC and the Secret, wired together
(probes on /healthz at the container port, SRBLAB_STORE from the Secret's key, the Service and
the HPA naming the Deployment, runAsNonRoot); compose.yaml must run srblab on PostgreSQL and,
under a profile, alone on SQLite with a volume; the Dockerfile must agree on port, data directory and health check.
The front (deploy/nginx/srblab.conf.template, the one source of its settings): compose runs it in
front of the replicas with that template, and the Kubernetes Ingress annotations and the
ingress-nginx controller keys carry the same values.
Usage: manifests_test.py DEPLOY_DIR DOCKERFILE
"""
import glob
import os
import re
import sys

import yaml

failures = []


def check(cond, what):
    print(("ok:   " if cond else "FAIL: ") + what)
    if not cond:
        failures.append(what)


def load_all(deploy_dir):
    docs = {}
    for path in sorted(glob.glob(os.path.join(deploy_dir, "**", "*.y*ml"), recursive=True)):
        try:
            with open(path, encoding="utf-8") as f:
                docs[path] = [d for d in yaml.safe_load_all(f) if d is not None]
            check(bool(docs[path]), f"{os.path.relpath(path, deploy_dir)} parses")
        except yaml.YAMLError as e:
            check(False, f"{path} parses: {e}")
    return docs


def only(objs, kind, name=None):
    found = [o for o in objs if o.get("kind") == kind and (name is None or
                                                          o["metadata"]["name"] == name)]
    check(len(found) == 1, f"one {kind}{' ' + name if name else ''}")
    return found[0] if found else {}


def check_kubernetes(objs):
    secret = only(objs, "Secret", "srblab-store")
    secret_keys = set(secret.get("stringData", {})) | set(secret.get("data", {}))
    deploy = only(objs, "Deployment", "srblab")
    pod = deploy.get("spec", {}).get("template", {})
    spec = pod.get("spec", {})
    labels = pod.get("metadata", {}).get("labels", {})
    check(deploy.get("spec", {}).get("selector", {}).get("matchLabels", {}).items() <= labels.items(),
          "Deployment selector matches its pod labels")
    check(spec.get("securityContext", {}).get("runAsNonRoot") is True, "pods runAsNonRoot")
    [c] = spec.get("containers", [{}])
    cmd = c.get("command", []) + c.get("args", [])
    check(cmd[:2] == ["srblab", "serve"] and "--host" in cmd and
          cmd[cmd.index("--host") + 1] == "0.0.0.0", "container runs srblab serve --host 0.0.0.0")
    ports = {p.get("name"): p["containerPort"] for p in c.get("ports", [])}
    port = cmd[cmd.index("--port") + 1] if "--port" in cmd else "8080"
    check(ports.get("http") == int(port) == 8080, f"container port http = --port = 8080")
    for probe in ("readinessProbe", "livenessProbe"):
        get = c.get(probe, {}).get("httpGet", {})
        check(get.get("path") == "/healthz" and get.get("port") in ("http", 8080),
              f"{probe} GET /healthz on the http port")
    res = c.get("resources", {})
    check({"cpu", "memory"} <= set(res.get("requests", {})) and
          {"cpu", "memory"} <= set(res.get("limits", {})), "resource requests and limits")
    env = {e["name"]: e for e in c.get("env", [])}
    ref = env.get("SRBLAB_STORE", {}).get("valueFrom", {}).get("secretKeyRef", {})
    check(ref.get("name") == "srblab-store" and ref.get("key") in secret_keys,
          "SRBLAB_STORE comes from a key of the srblab-store Secret")
    check("SRBLAB_INSTANCE" in env, "each pod names its instance (SRBLAB_INSTANCE)")
    url = secret.get("stringData", {}).get("url", "")
    check(url.startswith("postgresql://"), "the Secret's url is a postgresql:// URL")

    services = {o["metadata"]["name"]: o for o in objs if o.get("kind") == "Service"}
    svc = services.get("srblab", {})
    check(svc.get("spec", {}).get("selector", {}).items() <= labels.items() and
          svc.get("spec", {}).get("selector"), "Service srblab selects the pods")
    check(any(p.get("targetPort") in ("http", 8080) for p in svc.get("spec", {}).get("ports", [])),
          "Service targets the http port")

    hpa = only(objs, "HorizontalPodAutoscaler", "srblab")
    ref = hpa.get("spec", {}).get("scaleTargetRef", {})
    check(ref.get("kind") == "Deployment" and ref.get("name") == "srblab", "HPA scales srblab")
    check(any(m.get("resource", {}).get("name") == "cpu" for m in hpa.get("spec", {}).get("metrics", [])),
          "HPA on CPU")
    check(hpa.get("spec", {}).get("minReplicas", 0) >= 2, "HPA keeps at least 2 replicas")

    sts = only(objs, "StatefulSet", "srblab-postgres")
    check(bool(sts.get("spec", {}).get("volumeClaimTemplates")), "PostgreSQL StatefulSet has a PVC")
    host = re.match(r"postgresql://[^@]*@([^:/]+)", url)
    check(host is not None and host.group(1) == sts.get("spec", {}).get("serviceName")
          and host.group(1) in services, "the store URL's host is the PostgreSQL Service")
    pg_env = {e["name"]: e for e in sts["spec"]["template"]["spec"]["containers"][0]["env"]}
    pw = pg_env.get("POSTGRES_PASSWORD", {}).get("valueFrom", {}).get("secretKeyRef", {})
    check(pw.get("name") == "srblab-store" and pw.get("key") in secret_keys,
          "PostgreSQL's password comes from the same Secret")


def nginx_directives(path):
    """{directive: value} of the template's simple directives (the first of each name)."""
    found = {}
    with open(path, encoding="utf-8") as f:
        for line in f:
            m = re.match(r"\s*([a-z_]+)\s+([^;{]+);", line)
            if m and m.group(1) not in found:
                found[m.group(1)] = m.group(2).strip()
    return found


def seconds(value):
    return str(int(value[:-1])) if value.endswith("s") else value


# ingress-nginx's name for each template directive: (where, key, how the value is written).
INGRESS_ANNOTATIONS = {
    "client_max_body_size": "proxy-body-size",
    "client_body_buffer_size": "client-body-buffer-size",
    "proxy_request_buffering": "proxy-request-buffering",
    "proxy_buffering": "proxy-buffering",
    "proxy_connect_timeout": "proxy-connect-timeout",
    "proxy_send_timeout": "proxy-send-timeout",
    "proxy_read_timeout": "proxy-read-timeout",
}
CONTROLLER_KEYS = {
    "client_header_timeout": "client-header-timeout",
    "client_body_timeout": "client-body-timeout",
    "keepalive_timeout": "keep-alive",
    "keepalive_requests": "keep-alive-requests",
    "large_client_header_buffers": "large-client-header-buffers",
}


def check_front(objs, controller, template):
    nginx = nginx_directives(template)
    for directive in ("client_header_timeout", "client_body_timeout", "send_timeout",
                      "keepalive_timeout", "proxy_request_buffering", "proxy_buffering"):
        check(directive in nginx, f"front template sets {directive}")
    check(nginx.get("proxy_request_buffering") == "on" and nginx.get("proxy_buffering") == "on",
          "front template buffers requests and responses")
    limit = nginx.get("limit_conn", "").split()
    check(len(limit) == 2 and limit[1].isdigit(), "front template limits connections per address")
    check(nginx.get("client_max_body_size") == "16m", "front template: 16 MiB bodies, as srblab")

    ingress = only(objs, "Ingress", "srblab")
    notes = ingress.get("metadata", {}).get("annotations", {})
    prefix = "nginx.ingress.kubernetes.io/"
    for directive, key in INGRESS_ANNOTATIONS.items():
        check(notes.get(prefix + key) == seconds(nginx.get(directive, "?")),
              f"Ingress annotation {key} = template {directive} ({nginx.get(directive)})")
    check(len(limit) == 2 and notes.get(prefix + "limit-connections") == limit[1],
          "Ingress limit-connections = template limit_conn")
    check(ingress.get("spec", {}).get("ingressClassName") == "nginx", "Ingress class nginx")
    backends = [p["backend"]["service"] for r in ingress.get("spec", {}).get("rules", [])
                for p in r.get("http", {}).get("paths", [])]
    check(bool(backends) and all(b.get("name") == "srblab" and
                                 b.get("port", {}).get("name") == "http" for b in backends),
          "Ingress routes to the srblab Service's http port")
    data = controller.get("data", {})
    for directive, key in CONTROLLER_KEYS.items():
        check(data.get(key) == seconds(nginx.get(directive, "?")),
              f"controller key {key} = template {directive} ({nginx.get(directive)})")


def check_compose(compose):
    services = compose.get("services", {})
    pg, main, lite = services.get("postgres", {}), services.get("srblab", {}), \
        services.get("srblab-sqlite", {})
    check(bool(pg) and bool(main) and bool(lite), "compose: postgres, srblab, srblab-sqlite")
    store = main.get("environment", {}).get("SRBLAB_STORE", "")
    check(store.startswith("postgresql://") and "@postgres:5432/" in store,
          "compose: srblab stores runs in the postgres service")
    check(main.get("depends_on", {}).get("postgres", {}).get("condition") == "service_healthy",
          "compose: srblab waits for a healthy postgres")
    for name, svc in (("srblab", main), ("srblab-sqlite", lite)):
        cmd = svc.get("command", [])
        check(cmd[:2] == ["srblab", "serve"] and "0.0.0.0" in cmd, f"compose: {name} serves on 0.0.0.0")
    check(lite.get("profiles") == ["sqlite"] and "SRBLAB_STORE" not in lite.get("environment", {}),
          "compose: srblab-sqlite is the sqlite profile, on the default store")
    front = services.get("nginx", {})
    check(any(str(v).startswith("./nginx/srblab.conf.template:/etc/nginx/templates/")
              for v in front.get("volumes", [])), "compose: nginx runs the front template")
    check(front.get("environment", {}).get("SRBLAB_UPSTREAM") == "srblab:8080",
          "compose: nginx's upstream is the srblab service")
    check("127.0.0.1:8080:8080" in front.get("ports", []) and not main.get("ports"),
          "compose: only the front is published; the replicas are reached through it")
    check(main.get("deploy", {}).get("replicas", 1) >= 2, "compose: two or more replicas")
    check(str(main.get("environment", {}).get("SRBLAB_MAX_CONNECTIONS_PER_ADDRESS")) == "0",
          "compose: replicas behind the front have no per-address cap (nginx's limit_conn is)")
    check(any(str(v).endswith(":/data") for v in lite.get("volumes", [])) and
          any(str(v).split(":")[0] in compose.get("volumes", {}) for v in lite.get("volumes", [])),
          "compose: srblab-sqlite keeps /data in a named volume")


def dockerfile_instructions(text):
    """(INSTRUCTION, arguments) of each Dockerfile line, continuation lines joined."""
    joined = re.sub(r"\\\n\s*", " ", text)
    return [(m.group(1).upper(), m.group(2).strip())
            for m in re.finditer(r"^\s*([A-Za-z]+)\s+(.*)$", joined, re.M)]


def check_dockerfile(path):
    text = open(path, encoding="utf-8").read()
    instructions = dockerfile_instructions(text)
    last = {}
    for kind, args in instructions:
        last[kind] = args
    check("FROM debian:bookworm AS build" in text and "FROM debian:bookworm AS runtime" in text,
          "Dockerfile: bookworm build and runtime stages")
    env = dict(re.findall(r"(\w+)=(\S+)", " ".join(a for k, a in instructions if k == "ENV")))
    check(last.get("EXPOSE") == env.get("SRBLAB_PORT") == "8080",
          "Dockerfile: EXPOSE 8080 = ENV SRBLAB_PORT")
    check(last.get("VOLUME") == env.get("SRBLAB_DATA_DIR") == "/data",
          "Dockerfile: VOLUME /data = ENV SRBLAB_DATA_DIR")
    check(env.get("SRBLAB_HOST") == "0.0.0.0", "Dockerfile: serves on SRBLAB_HOST=0.0.0.0")
    health = last.get("HEALTHCHECK", "")
    check(re.search(r"127\.0\.0\.1:\$\{SRBLAB_PORT(:-8080)?\}/healthz", health) is not None,
          "Dockerfile: HEALTHCHECK on /healthz at $SRBLAB_PORT")
    cmd = last.get("CMD", "")
    check(cmd.startswith('["srblab", "serve"') and "--port" not in cmd and "--host" not in cmd,
          "Dockerfile: CMD srblab serve, configured by the environment (the health check follows)")
    user = re.findall(r"^USER (\S+)", text, re.M)
    check(bool(user) and user[-1].split(":")[0] not in ("root", "0"), "Dockerfile: non-root USER")
    check("install-deps.sh --runtime" in text, "Dockerfile: runtime stage uses install-deps --runtime")


def check_dataset_job(objs):
    """The dataset Indexed Job: one shard per completion index, N in --shard = completions."""
    job = only(objs, "Job", "srblab-dataset")
    if not job:
        return
    spec = job["spec"]
    check(spec.get("completionMode") == "Indexed", "dataset Job is an Indexed Job")
    args = spec["template"]["spec"]["containers"][0].get("args", [])
    shard = args[args.index("--shard") + 1] if "--shard" in args else ""
    check(shard == f"$(JOB_COMPLETION_INDEX)/{spec.get('completions')}",
          "dataset Job: --shard $(JOB_COMPLETION_INDEX)/completions")
    check("--dataset" in args and "--store" in args, "dataset Job: --dataset and --store")


def main():
    deploy_dir, dockerfile = sys.argv[1], sys.argv[2]
    docs = load_all(deploy_dir)
    k8s_dir = os.path.join(deploy_dir, "kubernetes")
    top = {p: ds for p, ds in docs.items() if os.path.dirname(p) == k8s_dir}
    k8s = [d for ds in top.values() for d in ds]
    check_kubernetes([o for o in k8s if "kind" in o and o["kind"] != "Kustomization"])
    kustomize = [o for o in k8s if o.get("kind") == "Kustomization"]
    if kustomize:
        listed = set(kustomize[0].get("resources", []))
        files = {os.path.basename(p) for p in top} - {"kustomization.yaml"}
        check(listed == files, "kustomization.yaml lists every manifest of deploy/kubernetes/")
    check_dataset_job(docs.get(os.path.join(k8s_dir, "datasets", "dataset-job.yaml"), []))
    controller = docs.get(os.path.join(k8s_dir, "ingress-nginx", "controller-configmap.yaml"), [{}])
    check_front(k8s, controller[0], os.path.join(deploy_dir, "nginx", "srblab.conf.template"))
    compose = docs.get(os.path.join(deploy_dir, "compose.yaml"), [{}])[0]
    check_compose(compose)
    check_dockerfile(dockerfile)
    print(f"{len(docs)} YAML files, {len(failures)} failure(s)")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
