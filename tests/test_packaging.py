"""The package data is declared so that setuptools installs it without warnings.

setuptools warns, for every data folder under a package that is not itself listed as a
package, that it "would be ignored" (issue 23 item 6: pages of warnings on a fresh
install). Each folder that holds installed data is therefore a listed package with its
own package-data patterns, and every pattern matches files that exist.
"""

from __future__ import annotations

from pathlib import Path

try:
    import tomllib
except ModuleNotFoundError:  # Python 3.10: pytest's own dependency
    import tomli as tomllib

ROOT = Path(__file__).resolve().parents[1]
DATA_FOLDERS = {
    "thermalsoar.aircraft.systems": "aircraft/systems",
    "thermalsoar.aircraft.vulture": "aircraft/vulture",
    "thermalsoar.training.configs": "training/configs",
}


def _setuptools() -> dict:
    return tomllib.loads((ROOT / "pyproject.toml").read_text())["tool"]["setuptools"]


def _folder(package: str, package_dir: dict[str, str]) -> Path:
    for prefix in sorted(package_dir, key=len, reverse=True):
        if package == prefix or package.startswith(prefix + "."):
            return ROOT / package_dir[prefix] / Path(*package[len(prefix) :].strip(".").split(".") or [""])
    raise AssertionError(f"{package} has no package-dir")


def test_every_data_folder_is_a_package_with_its_own_data():
    config = _setuptools()
    for package, folder in DATA_FOLDERS.items():
        assert package in config["packages"], package
        assert _folder(package, config["package-dir"]) == ROOT / folder
    for package, patterns in config["package-data"].items():
        folder = _folder(package, config["package-dir"])
        for pattern in patterns:
            assert "/" not in pattern, f"{package}: {pattern} reaches into a sub-folder that is not a package"
            assert list(folder.glob(pattern)), f"{package}: {pattern} matches nothing in {folder}"
