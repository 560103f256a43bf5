"""The PEP 517 build backend of `pip install .` (pyproject.toml: backend-path = ["scripts"]).

It drives CMake, then packs the wheel with the standard library (a wheel is a zip: the package,
NAME.dist-info/METADATA, WHEEL and RECORD):

1. configure a build folder if it is not configured yet (Release, Ninja, the tests and the
   benchmarks off, the module for the interpreter running pip), and build the module and the
   shipped plant plugins (a no-op on a folder already built);
2. `cmake --install BUILD --component smc_wheel --prefix STAGE`: the self-contained package
   STAGE/smc (framework/python/CMakeLists.txt): the module, its Python files, the two shared
   libraries it links beside it (RUNPATH $ORIGIN) and the shipped plants in smc/plugins,
   where the package's _location.py points the plugin loader;
3. zip STAGE with the metadata.

The build folder is, in this order: the config setting build-dir (`pip install
--config-settings build-dir=build .`), the environment variable SMC_WHEEL_BUILD_DIR, or
build-wheel in the source tree (kept, so that a second install builds only what changed).
Reusing the folder of `scripts/build.sh` (build) costs no second build; its module must be
for the interpreter pip runs (the same extension suffix), which is checked.

Metadata comes from pyproject.toml's [project] table, the version from CMakeLists.txt's
project(VERSION). No dependency beyond CMake, Ninja and what the C++ build needs.
"""
import base64
import hashlib
import importlib.machinery
import os
import pathlib
import re
import subprocess
import sys
import sysconfig
import tarfile
import tempfile
import zipfile

try:
    import tomllib
except ImportError:  # Python < 3.11
    tomllib = None

ROOT = pathlib.Path(__file__).resolve().parent.parent
PLANTS = ["aircraft_longitudinal", "linear", "inverted_pendulum", "maglev", "flexible_joint"]


# --- metadata -------------------------------------------------------------------------------

def _project():
    text = (ROOT / "pyproject.toml").read_text()
    if tomllib is None:
        raise RuntimeError("the smc build backend reads pyproject.toml with tomllib (Python >= 3.11)")
    project = tomllib.loads(text)["project"]
    match = re.search(r"project\(\s*smc\s+VERSION\s+([0-9.]+)", (ROOT / "CMakeLists.txt").read_text())
    if not match:
        raise RuntimeError("no project(smc VERSION ...) in CMakeLists.txt")
    return dict(project, version=match.group(1))


def _dist_name(project):
    return re.sub(r"[-_.]+", "_", project["name"]).lower()


def _metadata(project):
    lines = ["Metadata-Version: 2.1", f"Name: {project['name']}", f"Version: {project['version']}",
             f"Summary: {project.get('description', '')}"]
    if "requires-python" in project:
        lines.append(f"Requires-Python: {project['requires-python']}")
    lines += [f"Requires-Dist: {d}" for d in project.get("dependencies", [])]
    license_ = project.get("license", {})
    if isinstance(license_, dict) and "text" in license_:
        lines.append(f"License: {license_['text']}")
    for label, url in project.get("urls", {}).items():
        lines.append(f"Project-URL: {label}, {url}")
    body = ""
    readme = project.get("readme")
    if isinstance(readme, str) and (ROOT / readme).is_file():
        lines.append("Description-Content-Type: text/markdown")
        body = "\n" + (ROOT / readme).read_text()
    return "\n".join(lines) + "\n" + body


def _tag():
    interpreter = f"cp{sys.version_info.major}{sys.version_info.minor}"
    abi = interpreter + getattr(sys, "abiflags", "")
    platform = re.sub(r"[-.]", "_", sysconfig.get_platform())
    return f"{interpreter}-{abi}-{platform}"


def _wheel_file():
    return (f"Wheel-Version: 1.0\nGenerator: smc scripts/wheel_backend.py\n"
            f"Root-Is-Purelib: false\nTag: {_tag()}\n")


def _write_dist_info(folder, project):
    dist_info = pathlib.Path(folder) / f"{_dist_name(project)}-{project['version']}.dist-info"
    dist_info.mkdir(parents=True, exist_ok=True)
    (dist_info / "METADATA").write_text(_metadata(project))
    (dist_info / "WHEEL").write_text(_wheel_file())
    return dist_info.name


# --- the build ------------------------------------------------------------------------------

def _run(command):
    print("smc wheel:", " ".join(str(c) for c in command), flush=True)
    subprocess.run([str(c) for c in command], check=True, stdout=sys.stderr)


def _build_dir(config_settings):
    given = (config_settings or {}).get("build-dir") or os.environ.get("SMC_WHEEL_BUILD_DIR")
    path = pathlib.Path(given) if given else ROOT / "build-wheel"
    return path if path.is_absolute() else (ROOT / path)


def _build(build_dir):
    if not (build_dir / "CMakeCache.txt").is_file():
        _run(["cmake", "-S", ROOT, "-B", build_dir, "-G", "Ninja", "-DCMAKE_BUILD_TYPE=Release",
              "-DSMC_PYTHON=ON", "-DSMC_BUILD_TESTS=OFF", "-DSMC_BUILD_BENCHMARKS=OFF",
              f"-DPython_EXECUTABLE={sys.executable}"])
    jobs = os.environ.get("CMAKE_BUILD_PARALLEL_LEVEL", str(os.cpu_count() or 1))
    _run(["cmake", "--build", build_dir, "-j", jobs, "--target", "smc_python", *PLANTS])


def _stage(build_dir, stage):
    _run(["cmake", "--install", build_dir, "--component", "smc_wheel", "--prefix", stage])
    package = stage / "smc"
    modules = list(package.glob("_smc*.so"))
    if not modules:
        raise RuntimeError(f"{build_dir}: no Python module installed (is SMC_PYTHON off there?)")
    suffix = modules[0].name[len("_smc"):]
    if suffix not in importlib.machinery.EXTENSION_SUFFIXES:
        raise RuntimeError(f"{build_dir} holds the module {modules[0].name}, built for another "
                           f"interpreter than {sys.executable} (suffixes "
                           f"{importlib.machinery.EXTENSION_SUFFIXES}); configure it with "
                           f"-DPython_EXECUTABLE={sys.executable} or use another build-dir")
    # A zip holds no symbolic links: each library is kept once, under the name the loader asks
    # for (its soname, libsmc_base.so.0, the link's name).
    for link in sorted(p for p in stage.rglob("*") if p.is_symlink()):
        target = link.resolve()
        link.unlink()
        if target.is_file() and target.parent == link.parent and not target.is_symlink():
            target.rename(link)
    return package


def _record_line(name, data):
    digest = base64.urlsafe_b64encode(hashlib.sha256(data).digest()).rstrip(b"=").decode()
    return f"{name},sha256={digest},{len(data)}"


def _zip(wheel_path, stage, dist_info):
    record = []
    files = sorted(p for p in stage.rglob("*") if p.is_file() and "__pycache__" not in p.parts)
    with zipfile.ZipFile(wheel_path, "w", zipfile.ZIP_DEFLATED) as wheel:
        for path in files:
            name = path.relative_to(stage).as_posix()
            if name == f"{dist_info}/RECORD":
                continue
            data = path.read_bytes()
            info = zipfile.ZipInfo(name, date_time=(1980, 1, 1, 0, 0, 0))
            info.external_attr = ((0o755 if os.access(path, os.X_OK) else 0o644) | 0o100000) << 16
            info.compress_type = zipfile.ZIP_DEFLATED
            wheel.writestr(info, data)
            record.append(_record_line(name, data))
        record.append(f"{dist_info}/RECORD,,")
        info = zipfile.ZipInfo(f"{dist_info}/RECORD", date_time=(1980, 1, 1, 0, 0, 0))
        info.external_attr = 0o100644 << 16
        wheel.writestr(info, "\n".join(record) + "\n")


# --- the PEP 517 hooks ----------------------------------------------------------------------

def get_requires_for_build_wheel(config_settings=None):
    return []


def get_requires_for_build_sdist(config_settings=None):
    return []


def prepare_metadata_for_build_wheel(metadata_directory, config_settings=None):
    return _write_dist_info(metadata_directory, _project())


def build_wheel(wheel_directory, config_settings=None, metadata_directory=None):
    project = _project()
    build_dir = _build_dir(config_settings)
    _build(build_dir)
    with tempfile.TemporaryDirectory(prefix="smc-wheel-") as tmp:
        stage = pathlib.Path(tmp) / "stage"
        _stage(build_dir.resolve(), stage)
        dist_info = _write_dist_info(stage, project)
        name = f"{_dist_name(project)}-{project['version']}-{_tag()}.whl"
        _zip(pathlib.Path(wheel_directory) / name, stage, dist_info)
    print(f"smc wheel: {name} from {build_dir}", file=sys.stderr)
    return name


def build_sdist(sdist_directory, config_settings=None):
    """The tracked files of the git checkout (git ls-files) and PKG-INFO."""
    project = _project()
    base = f"{_dist_name(project)}-{project['version']}"
    listed = subprocess.run(["git", "-C", ROOT, "ls-files", "-z"], check=True,
                            capture_output=True).stdout.decode().split("\0")
    name = f"{base}.tar.gz"
    with tarfile.open(pathlib.Path(sdist_directory) / name, "w:gz") as sdist:
        for file in sorted(f for f in listed if f and (ROOT / f).is_file()):
            sdist.add(ROOT / file, arcname=f"{base}/{file}", recursive=False)
        with tempfile.NamedTemporaryFile("w", delete=False) as info:
            info.write(_metadata(project))
        try:
            sdist.add(info.name, arcname=f"{base}/PKG-INFO")
        finally:
            os.unlink(info.name)
    return name


__all__ = ["get_requires_for_build_wheel", "get_requires_for_build_sdist",
           "prepare_metadata_for_build_wheel", "build_wheel", "build_sdist"]

if __name__ == "__main__":  # scripts/wheel_backend.py OUT_DIR [BUILD_DIR]: a wheel without pip
    print(build_wheel(sys.argv[1], {"build-dir": sys.argv[2]} if len(sys.argv) > 2 else None))
