#!/usr/bin/env python3
"""deploy.manifests: structural checks of the container files that no cluster
or container engine here runs on every test: the Kubernetes manifests and
kustomizations in docker/k8s/, docker/compose.yaml and docker/Dockerfile.

What is checked is what a deployment relies on: images named as the
kustomizations rename them and never pulled "always"; the "restricted" Pod
Security level; probes on declared ports; the Service selecting the
Deployment; the autoscaler owning the replica count; the Indexed Job's shard
count and index; writable paths under a read-only root file system; the
user and group ids the image creates; and the compose file's shape that
both Docker Compose and podman-compose 1.0.3 accept.

Usage: manifests_test.py SOURCE_DIR
"""
import pathlib
import re
import sys
import unittest

import yaml

ROOT = pathlib.Path(sys.argv.pop(1) if len(sys.argv) > 1 else ".").resolve()
K8S = ROOT / "docker" / "k8s"


def load_all(path):
    return [doc for doc in yaml.safe_load_all(path.read_text()) if doc]


def manifests():
    """(file, object) for every manifest a kustomization lists."""
    out = []
    for kustomization in sorted(K8S.rglob("kustomization.yaml")):
        k = yaml.safe_load(kustomization.read_text())
        for resource in k["resources"]:
            path = kustomization.parent / resource
            out += [(path, doc) for doc in load_all(path)]
    return out


def pod_specs():
    """(file, kind, name, pod spec) for every workload."""
    for path, doc in manifests():
        if doc["kind"] in ("Deployment", "Job"):
            yield path, doc["kind"], doc["metadata"]["name"], doc["spec"]["template"]["spec"]


def image_user_ids():
    """The uid and gid the Dockerfile's runtime stage creates."""
    text = (ROOT / "docker" / "Dockerfile").read_text()
    uid = re.search(r"useradd [^\n]*--uid (\d+)", text)
    gid = re.search(r"groupadd [^\n]*--gid (\d+)", text)
    return int(uid.group(1)), int(gid.group(1))


class Kubernetes(unittest.TestCase):
    def test_every_manifest_is_in_a_kustomization(self):
        listed = {path.resolve() for path, _ in manifests()}
        files = {p.resolve() for p in K8S.rglob("*.yaml") if p.name != "kustomization.yaml"}
        self.assertEqual(files, listed)

    def test_images_named_by_the_kustomizations_and_not_always_pulled(self):
        for kustomization in K8S.rglob("kustomization.yaml"):
            k = yaml.safe_load(kustomization.read_text())
            self.assertEqual([i["name"] for i in k["images"]], ["selp"], kustomization)
            self.assertTrue(k["images"][0].get("newTag"), kustomization)
        for path, kind, name, spec in pod_specs():
            for c in spec["containers"]:
                repo, _, tag = c["image"].partition(":")
                self.assertEqual(repo, "selp", (path, name))
                self.assertNotIn(tag, ("", "latest"), (path, name))
                self.assertEqual(c.get("imagePullPolicy"), "IfNotPresent", (path, name))

    def test_restricted_pod_security(self):
        uid, gid = image_user_ids()
        for path, kind, name, spec in pod_specs():
            where = (path.name, name)
            for key in ("hostNetwork", "hostPID", "hostIPC"):
                self.assertFalse(spec.get(key, False), where)
            for volume in spec.get("volumes", []):
                self.assertNotIn("hostPath", volume, where)
            pod = spec["securityContext"]
            self.assertTrue(pod["runAsNonRoot"], where)
            self.assertEqual((pod["runAsUser"], pod["runAsGroup"]), (uid, gid), where)
            self.assertEqual(pod.get("fsGroup"), gid, where)
            self.assertEqual(pod["seccompProfile"]["type"], "RuntimeDefault", where)
            for c in spec["containers"]:
                sc = c["securityContext"]
                self.assertIs(sc["allowPrivilegeEscalation"], False, where)
                self.assertFalse(sc.get("privileged", False), where)
                self.assertIn("ALL", sc["capabilities"]["drop"], where)
                self.assertFalse(set(sc["capabilities"].get("add", [])) - {"NET_BIND_SERVICE"}, where)
                self.assertIs(sc["readOnlyRootFilesystem"], True, where)

    def test_written_paths_are_mounted(self):
        # The root file system is read-only: every directory a command writes
        # to must be a volume.
        for path, kind, name, spec in pod_specs():
            for c in spec["containers"]:
                script = " ".join(c.get("command", []) + c.get("args", []))
                written = re.findall(r"--out\s+\"?(/[^/\s\"]+)", script)
                mounts = {m["mountPath"] for m in c.get("volumeMounts", [])}
                for directory in written:
                    self.assertIn(directory, mounts, (path.name, name, directory))
                volumes = {v["name"] for v in spec.get("volumes", [])}
                for m in c.get("volumeMounts", []):
                    self.assertIn(m["name"], volumes, (path.name, name))

    def test_deployment_service_probes_and_autoscaler(self):
        objs = {(d["kind"], d["metadata"]["name"]): d for _, d in manifests()}
        deployment = objs[("Deployment", "selpd")]
        self.assertNotIn("replicas", deployment["spec"], "the autoscaler owns the count")
        hpa = objs[("HorizontalPodAutoscaler", "selpd")]
        self.assertEqual(hpa["spec"]["scaleTargetRef"]["kind"], "Deployment")
        self.assertEqual(hpa["spec"]["scaleTargetRef"]["name"], "selpd")
        self.assertLessEqual(hpa["spec"]["minReplicas"], hpa["spec"]["maxReplicas"])
        template = deployment["spec"]["template"]
        labels = template["metadata"]["labels"]
        self.assertEqual(deployment["spec"]["selector"]["matchLabels"], labels)
        service = objs[("Service", "selpd")]
        self.assertTrue(set(service["spec"]["selector"].items()) <= set(labels.items()))
        container = template["spec"]["containers"][0]
        ports = {p["name"]: p["containerPort"] for p in container["ports"]}
        self.assertIn(service["spec"]["ports"][0]["targetPort"], ports)
        self.assertEqual(container["readinessProbe"]["httpGet"]["path"], "/readyz")
        self.assertEqual(container["livenessProbe"]["httpGet"]["path"], "/healthz")
        for probe in ("readinessProbe", "livenessProbe"):
            self.assertIn(container[probe]["httpGet"]["port"], ports)
        port = container["command"][container["command"].index("--port") + 1]
        self.assertEqual(int(port), ports["http"])
        resources = container["resources"]
        self.assertIn("memory", resources["limits"])

    def test_indexed_job_shards_and_merge(self):
        objs = {(d["kind"], d["metadata"]["name"]): d for _, d in manifests()}
        job = objs[("Job", "selp-eval")]
        spec = job["spec"]
        self.assertEqual(spec["completionMode"], "Indexed")
        container = spec["template"]["spec"]["containers"][0]
        env = {e["name"]: e["value"] for e in container["env"]}
        self.assertEqual(int(env["SHARDS"]), spec["completions"])
        self.assertLessEqual(spec["parallelism"], spec["completions"])
        script = " ".join(container["args"])
        self.assertIn('--shard "$JOB_COMPLETION_INDEX/$SHARDS"', script)
        self.assertIn('/reports/shard-$JOB_COMPLETION_INDEX', script)
        service = objs[("Service", "selpd")]
        self.assertIn(f"http://{service['metadata']['name']}:{service['spec']['ports'][0]['port']}",
                      script)
        claim = spec["template"]["spec"]["volumes"][0]["persistentVolumeClaim"]["claimName"]
        self.assertIn(("PersistentVolumeClaim", claim), objs)
        merge = objs[("Job", "selp-eval-merge")]
        merge_script = " ".join(merge["spec"]["template"]["spec"]["containers"][0]["args"])
        self.assertIn("selp eval merge /reports/shard-*/report.json", merge_script)
        self.assertNotIn("--allow-partial", merge_script, "a missing shard must fail the merge")
        merge_claim = merge["spec"]["template"]["spec"]["volumes"][0]
        self.assertEqual(merge_claim["persistentVolumeClaim"]["claimName"], claim)
        for j in (job, merge):
            self.assertEqual(j["spec"]["template"]["spec"]["restartPolicy"], "Never")


class Compose(unittest.TestCase):
    def setUp(self):
        self.compose = yaml.safe_load((ROOT / "docker" / "compose.yaml").read_text())
        self.services = self.compose["services"]

    def test_healthchecks_in_forms_podman_compose_accepts(self):
        for name, service in self.services.items():
            test = service.get("healthcheck", {}).get("test")
            if test is None:
                continue
            # podman-compose 1.0.3 reads a string (CMD-SHELL) or ["NONE"].
            self.assertTrue(isinstance(test, str) or test == ["NONE"], (name, test))
        self.assertEqual(self.services["eval"]["healthcheck"]["test"], ["NONE"])

    def test_replicas_lb_and_eval(self):
        self.assertIn("replicas", self.services["selpd"]["deploy"])
        self.assertEqual(self.services["lb"]["depends_on"]["selpd"]["condition"], "service_healthy")
        upstream = (ROOT / "docker" / "nginx.conf").read_text()
        self.assertRegex(upstream, r"server selpd:8080")
        script = " ".join(self.services["eval"]["command"])
        self.assertIn("http://lb:8080/readyz", script, "eval waits for the load balancer itself")
        self.assertIn("--server http://lb:8080", script)
        self.assertIn("reports:/reports", self.services["eval"]["volumes"])
        self.assertIn("reports", self.compose["volumes"])

    def test_image_reports_directory_belongs_to_the_user(self):
        text = (ROOT / "docker" / "Dockerfile").read_text()
        uid, gid = image_user_ids()
        self.assertEqual(uid, gid)
        self.assertRegex(text, rf"install -d -o {uid} -g {gid} [^\n]*/reports")
        self.assertRegex(text, rf"USER {uid}:{gid}")
        self.assertRegex(text, r"ARG BASE_IMAGE=")


if __name__ == "__main__":
    unittest.main(verbosity=2)
