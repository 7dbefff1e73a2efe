"""A PEP 517 build backend for this pure-Python package, standard library
only, so that `pip install ./clients/python` works without fetching
setuptools from an index (offline machines, CI without network).

It builds a wheel (and an sdist) of selp_client/ with the metadata of
pyproject.toml's [project] table.
"""

import base64
import hashlib
import io
import pathlib
import tarfile
import tomllib
import zipfile

ROOT = pathlib.Path(__file__).resolve().parent.parent
PACKAGE = "selp_client"


def _project():
    return tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]


def _names():
    project = _project()
    return project["name"].replace("-", "_"), project["version"]


def _metadata():
    project = _project()
    lines = ["Metadata-Version: 2.1", f"Name: {project['name']}",
             f"Version: {project['version']}",
             f"Summary: {project['description']}",
             f"Requires-Python: {project['requires-python']}",
             "Description-Content-Type: text/markdown", ""]
    return "\n".join(lines) + "\n" + (ROOT / project["readme"]).read_text()


def _sources():
    return sorted(p for p in (ROOT / PACKAGE).rglob("*.py"))


def get_requires_for_build_wheel(config_settings=None):
    return []


def get_requires_for_build_sdist(config_settings=None):
    return []


def prepare_metadata_for_build_wheel(metadata_directory, config_settings=None):
    name, version = _names()
    info = pathlib.Path(metadata_directory) / f"{name}-{version}.dist-info"
    info.mkdir(parents=True, exist_ok=True)
    (info / "METADATA").write_text(_metadata())
    return info.name


def build_wheel(wheel_directory, config_settings=None,
                metadata_directory=None):
    name, version = _names()
    wheel = f"{name}-{version}-py3-none-any.whl"
    info = f"{name}-{version}.dist-info"
    files = {str(p.relative_to(ROOT)): p.read_bytes() for p in _sources()}
    files[f"{info}/METADATA"] = _metadata().encode()
    files[f"{info}/WHEEL"] = (b"Wheel-Version: 1.0\nGenerator: selp_build\n"
                              b"Root-Is-Purelib: true\nTag: py3-none-any\n")
    record = io.StringIO()
    for path, data in files.items():
        digest = base64.urlsafe_b64encode(
            hashlib.sha256(data).digest()).rstrip(b"=").decode()
        record.write(f"{path},sha256={digest},{len(data)}\n")
    record.write(f"{info}/RECORD,,\n")
    files[f"{info}/RECORD"] = record.getvalue().encode()
    with zipfile.ZipFile(pathlib.Path(wheel_directory) / wheel, "w",
                         zipfile.ZIP_DEFLATED) as archive:
        for path, data in files.items():
            archive.writestr(path, data)
    return wheel


def build_sdist(sdist_directory, config_settings=None):
    name, version = _names()
    base = f"{name}-{version}"
    sdist = f"{base}.tar.gz"
    paths = [ROOT / "pyproject.toml", ROOT / "README.md",
             *sorted((ROOT / "pep517").glob("*.py")), *_sources()]
    with tarfile.open(pathlib.Path(sdist_directory) / sdist, "w:gz") as tar:
        for path in paths:
            tar.add(path, arcname=f"{base}/{path.relative_to(ROOT)}")
        data = _metadata().encode()
        info = tarfile.TarInfo(f"{base}/PKG-INFO")
        info.size = len(data)
        tar.addfile(info, io.BytesIO(data))
    return sdist
