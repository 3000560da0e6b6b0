"""deploy/k8s: the kustomize base and overlays render, validate against the pinned Kubernetes
schema, and run what the code serves.

Rendering uses `kubectl kustomize` (Kustomize v5 inside kubectl), where kubectl is installed; the
validation is `kubernetes-validate` (PyPI, with the schemas bundled, so offline) in strict mode
against KUBERNETES_VERSION, on the rendered overlays or, without kubectl, on every complete
manifest file of the tree.
"""

from __future__ import annotations

import re
import shutil
import subprocess
from collections.abc import Iterator
from pathlib import Path
from typing import Any
from urllib.parse import urlsplit

import kubernetes_validate
import pytest
import yaml

from animator.settings import AnimatorSettings
from nova.jobs.settings import JobSettings
from nova.settings import NovaSettings

from .settings_env import env_names

REPO_ROOT = Path(__file__).resolve().parents[1]
K8S = REPO_ROOT / "deploy" / "k8s"
KUBERNETES_VERSION = "1.32.0"
OVERLAYS = ("base", "overlays/production", "overlays/dev")
SERVICE_DEPLOYMENTS = ("nova", "animator", "worker")
COMPOSE_DEFAULT = re.compile(r"\$\{(\w+):-([^}]*)\}")


def _kubectl() -> str:
    kubectl = shutil.which("kubectl")
    if kubectl is None:
        pytest.skip("kubectl is not installed, so the kustomizations cannot be rendered here")
    return kubectl


def render(path: str) -> list[dict[str, Any]]:
    result = subprocess.run(
        [_kubectl(), "kustomize", str(K8S / path)],
        capture_output=True,
        text=True,
        timeout=120,
        check=False,
    )
    assert result.returncode == 0, result.stderr
    return [doc for doc in yaml.safe_load_all(result.stdout) if doc]


@pytest.fixture(scope="module", params=OVERLAYS)
def rendered(request: pytest.FixtureRequest) -> list[dict[str, Any]]:
    return render(str(request.param))


def by_kind(documents: list[dict[str, Any]], kind: str) -> dict[str, dict[str, Any]]:
    return {doc["metadata"]["name"]: doc for doc in documents if doc["kind"] == kind}


def validate(document: dict[str, Any]) -> None:
    kubernetes_validate.validate(document, KUBERNETES_VERSION, strict=True)


def complete_manifest_files() -> Iterator[Path]:
    """Every YAML file of the tree that holds whole objects (kustomizations and patches are not)."""
    for path in sorted(K8S.rglob("*.yaml")):
        if path.name == "kustomization.yaml":
            continue
        kustomization = yaml.safe_load((path.parent / "kustomization.yaml").read_text())
        if path.name in kustomization.get("resources", []):
            yield path


@pytest.mark.parametrize("path", list(complete_manifest_files()), ids=lambda p: p.name)
def test_every_manifest_file_validates_against_the_pinned_schema(path: Path) -> None:
    for document in yaml.safe_load_all(path.read_text()):
        validate(document)


def test_every_rendered_object_validates(rendered: list[dict[str, Any]]) -> None:
    assert rendered
    for document in rendered:
        validate(document)


def test_each_service_has_probes_limits_and_a_locked_down_container(
    rendered: list[dict[str, Any]],
) -> None:
    deployments = by_kind(rendered, "Deployment")
    assert set(SERVICE_DEPLOYMENTS) <= set(deployments)
    for name in SERVICE_DEPLOYMENTS:
        pod = deployments[name]["spec"]["template"]["spec"]
        assert pod["securityContext"]["runAsNonRoot"] is True
        assert pod["automountServiceAccountToken"] is False
        [container] = pod["containers"]
        assert container["readinessProbe"]["httpGet"]["path"] == "/readyz", name
        assert container["livenessProbe"]["httpGet"]["path"] == "/healthz", name
        for bound in ("requests", "limits"):
            assert {"cpu", "memory"} <= set(container["resources"][bound]), (name, bound)
        security = container["securityContext"]
        assert security["readOnlyRootFilesystem"] is True
        assert security["allowPrivilegeEscalation"] is False
        assert security["capabilities"]["drop"] == ["ALL"]
        mounts = {mount["mountPath"] for mount in container["volumeMounts"]}
        assert "/tmp" in mounts, f"{name}: a read-only root needs a writable /tmp"


def test_autoscalers_and_disruption_budgets_cover_the_right_deployments(
    rendered: list[dict[str, Any]],
) -> None:
    deployments = by_kind(rendered, "Deployment")
    autoscaled = {
        hpa["spec"]["scaleTargetRef"]["name"]
        for hpa in by_kind(rendered, "HorizontalPodAutoscaler").values()
    }
    assert autoscaled == {"animator", "worker"}
    protected = set()
    for pdb in by_kind(rendered, "PodDisruptionBudget").values():
        selector = pdb["spec"]["selector"]["matchLabels"]
        protected |= {
            name
            for name, deployment in deployments.items()
            if deployment["spec"]["selector"]["matchLabels"] == selector
        }
    assert set(SERVICE_DEPLOYMENTS) <= protected


def test_services_route_to_the_ports_the_containers_serve(rendered: list[dict[str, Any]]) -> None:
    deployments = by_kind(rendered, "Deployment")
    for name, service in by_kind(rendered, "Service").items():
        [container] = deployments[name]["spec"]["template"]["spec"]["containers"]
        named_ports = {port["name"]: port["containerPort"] for port in container["ports"]}
        for port in service["spec"]["ports"]:
            assert port["targetPort"] in named_ports, (name, port)


def test_every_setting_named_is_one_the_services_read(rendered: list[dict[str, Any]]) -> None:
    """A misspelt variable would be ignored silently by pydantic-settings; here it fails."""
    known = env_names(NovaSettings) | env_names(AnimatorSettings) | env_names(JobSettings)
    named: set[str] = set()
    for configmap in by_kind(rendered, "ConfigMap").values():
        named |= set(configmap.get("data", {}))
    for deployment in by_kind(rendered, "Deployment").values():
        for container in deployment["spec"]["template"]["spec"]["containers"]:
            named |= {variable["name"] for variable in container.get("env", [])}
    ours = {name for name in named if name.startswith(("NOVA_", "ANIMATOR_"))}
    assert ours - known == set()


def test_the_images_are_the_ones_compose_builds() -> None:
    text = (REPO_ROOT / "docker-compose.yml").read_text()
    compose = yaml.safe_load(COMPOSE_DEFAULT.sub(lambda match: match.group(2), text))
    built = {spec["image"] for spec in compose["services"].values() if "build" in spec}
    used = set()
    for deployment in by_kind(render("base"), "Deployment").values():
        used |= {c["image"] for c in deployment["spec"]["template"]["spec"]["containers"]}
    assert used == built


def _settings(rendered: list[dict[str, Any]]) -> dict[str, str]:
    """Every ConfigMap's data, merged (all pods read `gesture-settings` whole)."""
    merged: dict[str, str] = {}
    for configmap in by_kind(rendered, "ConfigMap").values():
        merged.update(configmap.get("data", {}))
    return merged


def _secret_refs(container: dict[str, Any]) -> dict[str, str]:
    """Variable name -> the key of the Secret `gesture-secrets` it is read from."""
    refs = {}
    for variable in container.get("env", []):
        ref = variable.get("valueFrom", {}).get("secretKeyRef")
        if ref is not None:
            assert ref["name"].startswith("gesture-secrets"), variable
            refs[variable["name"]] = ref["key"]
    return refs


def _container(rendered: list[dict[str, Any]], name: str) -> dict[str, Any]:
    [container] = by_kind(rendered, "Deployment")[name]["spec"]["template"]["spec"]["containers"]
    return container


def test_every_write_needs_an_api_key_from_the_secret(rendered: list[dict[str, Any]]) -> None:
    """NOVA's keys, the key NOVA presents to the animator and the one the animator accepts,
    and the worker's key to NOVA: all from the Secret, none in a ConfigMap."""
    settings = _settings(rendered)
    assert not {name for name in settings if "API_KEY" in name}
    nova = _secret_refs(_container(rendered, "nova"))
    animator = _secret_refs(_container(rendered, "animator"))
    worker = _secret_refs(_container(rendered, "worker"))
    assert nova["NOVA_API_KEYS"] == "nova-api-keys"
    assert nova["NOVA_ANIMATOR_API_KEY"] == animator["ANIMATOR_API_KEYS"] == "animator-api-key"
    assert worker["NOVA_WORKER_API_KEY"] == "worker-api-key"


def test_the_dev_secret_lets_the_worker_and_nova_in() -> None:
    """NOVA's accepted keys include the worker's (it calls NOVA's public API for each item)."""
    kustomization = yaml.safe_load((K8S / "overlays/dev/kustomization.yaml").read_text())
    [generator] = [g for g in kustomization["secretGenerator"] if g["name"] == "gesture-secrets"]
    literals = dict(literal.split("=", 1) for literal in generator["literals"])
    assert literals["worker-api-key"] in literals["nova-api-keys"].split(",")
    assert literals["animator-api-key"]


def test_each_service_answers_its_in_cluster_name_and_its_probes(
    rendered: list[dict[str, Any]],
) -> None:
    """The Host allow-list names the Service each caller uses (NOVA_URL for the worker,
    ANIMATOR_URL for NOVA) and the Host the probes send; workers follow the CPU limit."""
    settings = _settings(rendered)
    for name, url_setting in (("nova", "NOVA_URL"), ("animator", "ANIMATOR_URL")):
        allowed = settings[f"{name.upper()}_ALLOWED_HOSTS"].split(",")
        assert "*" not in allowed
        assert urlsplit(settings[url_setting]).hostname in allowed
        container = _container(rendered, name)
        for probe in ("readinessProbe", "livenessProbe", "startupProbe"):
            headers = container.get(probe, {}).get("httpGet", {}).get("httpHeaders", [])
            assert {h["value"] for h in headers if h["name"] == "Host"} <= set(allowed)
        cpu_limit = container["resources"]["limits"]["cpu"]
        assert settings[f"{name.upper()}_WORKERS"] == str(cpu_limit)
