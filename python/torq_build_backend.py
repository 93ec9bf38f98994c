"""The PEP 517 build backend of `pip install .` (pyproject.toml names it): it builds the
module `torq` with torq's own CMake build and packs it into a wheel, with nothing but the
standard library. No setuptools, scikit-build or wheel package is needed, so an isolated
build has nothing to download and `pip install --no-build-isolation .` works offline.

The CMake build is the one `make build` makes (the folder `build` at the root unless told
otherwise), so that an install after `make build` only packs what is built. Another folder:
`pip install --config-settings build-dir=DIR .` or the variable TORQ_BUILD_DIR.
"""
import base64
import hashlib
import io
import os
import pathlib
import re
import subprocess
import sys
import sysconfig
import tarfile
import zipfile

SOURCE_DIR = pathlib.Path(__file__).resolve().parents[1]
NAME = "torq"
SUMMARY = "Robot trajectory optimization by direct transcription, for robots with rigid contacts"


class BuildError(RuntimeError):
    """What pip shows when the wheel cannot be built: the reason, and what to do."""


def _version():
    text = (SOURCE_DIR / "CMakeLists.txt").read_text()
    match = re.search(r"project\(\s*torq\s+VERSION\s+([0-9.]+)", text)
    if not match:
        raise BuildError(f"{SOURCE_DIR / 'CMakeLists.txt'}: no `project(torq VERSION ...)`")
    return match.group(1)


def _build_dir(config_settings):
    given = (config_settings or {}).get("build-dir") or os.environ.get("TORQ_BUILD_DIR")
    return pathlib.Path(given).resolve() if given else SOURCE_DIR / "build"


def _cache_value(cache, key):
    match = re.search(rf"(?m)^{re.escape(key)}:[A-Z]+=(.*)$", cache)
    return match.group(1) if match else None


def _run(command):
    print("torq build backend:", " ".join(map(str, command)), file=sys.stderr, flush=True)
    result = subprocess.run([str(part) for part in command], stdout=sys.stderr)
    if result.returncode != 0:
        raise BuildError(f"`{' '.join(map(str, command))}` failed (exit {result.returncode})")


def _build_module(build_dir):
    """Configures build_dir if it is new, builds the module target, returns the module file.
    A folder configured before keeps its settings: its Python must be this interpreter's ABI."""
    cache_file = build_dir / "CMakeCache.txt"
    suffix = sysconfig.get_config_var("EXT_SUFFIX")
    if cache_file.exists():
        cache = cache_file.read_text()
        home = _cache_value(cache, "CMAKE_HOME_DIRECTORY")
        if home and pathlib.Path(home).resolve() != SOURCE_DIR:
            raise BuildError(f"build-dir {build_dir} is the build of {home}, not of {SOURCE_DIR}; "
                             "give another build-dir (--config-settings build-dir=DIR)")
        # Refused before building: a module for another ABI would not import here.
        python = _cache_value(cache, "Python_EXECUTABLE")
        if python and _extension_suffix(python) != suffix:
            raise BuildError(
                f"build-dir {build_dir} builds the module for {python} "
                f"({NAME}{_extension_suffix(python)}), not for this Python ({sys.executable}, "
                f"{NAME}{suffix}); install with that Python's pip, or give another build-dir "
                "(--config-settings build-dir=DIR)")
    else:
        # The interpreter behind a virtual environment: Debian's pybind11 and NumPy belong to it.
        python = getattr(sys, "_base_executable", sys.executable)
        _run(["cmake", "-S", SOURCE_DIR, "-B", build_dir, "-DCMAKE_BUILD_TYPE=Release",
              f"-DPython_EXECUTABLE={python}"])
    _run(["cmake", "--build", build_dir, "--target", "torq_python", f"-j{os.cpu_count() or 1}"])
    module = build_dir / "python" / f"{NAME}{suffix}"
    if not module.exists():
        built = sorted(path.name for path in (build_dir / "python").glob(f"{NAME}.*"))
        raise BuildError(f"{build_dir}: the build made {', '.join(built) or 'no module'}, not "
                         f"{module.name} for this Python ({sys.executable})")
    return module


def _extension_suffix(python):
    """The file name ending of `python`'s extension modules (".cpython-311-x86_64-linux-gnu.so")."""
    asked = subprocess.run([python, "-c", "import sysconfig; "
                            "print(sysconfig.get_config_var('EXT_SUFFIX'))"],
                           capture_output=True, text=True)
    if asked.returncode != 0:
        raise BuildError(f"the build's Python {python} does not run: {asked.stderr.strip()}")
    return asked.stdout.strip()


def _wheel_tag():
    interpreter = f"cp{sys.version_info.major}{sys.version_info.minor}"
    abi = interpreter + getattr(sys, "abiflags", "")
    platform = re.sub(r"[-.]", "_", sysconfig.get_platform())
    return f"{interpreter}-{abi}-{platform}"


def _metadata(version):
    return (f"Metadata-Version: 2.1\nName: {NAME}\nVersion: {version}\nSummary: {SUMMARY}\n"
            "Requires-Python: >=3.8\nRequires-Dist: numpy\n")


def _record_line(name, data):
    digest = base64.urlsafe_b64encode(hashlib.sha256(data).digest()).rstrip(b"=").decode()
    return f"{name},sha256={digest},{len(data)}\n"


# --- the PEP 517 hooks ----------------------------------------------------------------------


def get_requires_for_build_wheel(config_settings=None):
    return []


def get_requires_for_build_sdist(config_settings=None):
    return []


def build_wheel(wheel_directory, config_settings=None, metadata_directory=None):
    version = _version()
    module = _build_module(_build_dir(config_settings))
    tag = _wheel_tag()
    dist_info = f"{NAME}-{version}.dist-info"
    files = {
        module.name: module.read_bytes(),
        f"{NAME}.pyi": (SOURCE_DIR / "python" / f"{NAME}.pyi").read_bytes(),
        f"{dist_info}/METADATA": _metadata(version).encode(),
        f"{dist_info}/WHEEL": (f"Wheel-Version: 1.0\nGenerator: torq_build_backend\n"
                               f"Root-Is-Purelib: false\nTag: {tag}\n").encode(),
    }
    record = "".join(_record_line(name, data) for name, data in files.items())
    record += f"{dist_info}/RECORD,,\n"
    wheel_name = f"{NAME}-{version}-{tag}.whl"
    with zipfile.ZipFile(pathlib.Path(wheel_directory) / wheel_name, "w",
                         zipfile.ZIP_DEFLATED) as wheel:
        for name, data in files.items():
            wheel.writestr(name, data)
        wheel.writestr(f"{dist_info}/RECORD", record)
    return wheel_name


def build_sdist(sdist_directory, config_settings=None):
    """The files git tracks (an sdist is the source tree as committed, never a build)."""
    listed = subprocess.run(["git", "-C", SOURCE_DIR, "ls-files", "-z"], capture_output=True)
    if listed.returncode != 0:
        raise BuildError(f"an sdist lists the files git tracks, and {SOURCE_DIR} is no git "
                         "checkout")
    version = _version()
    base = f"{NAME}-{version}"
    with tarfile.open(pathlib.Path(sdist_directory) / f"{base}.tar.gz", "w:gz") as sdist:
        for name in filter(None, listed.stdout.decode().split("\0")):
            sdist.add(SOURCE_DIR / name, arcname=f"{base}/{name}", recursive=False)
        info = tarfile.TarInfo(f"{base}/PKG-INFO")
        data = _metadata(version).encode()
        info.size = len(data)
        sdist.addfile(info, io.BytesIO(data))
    return f"{base}.tar.gz"
