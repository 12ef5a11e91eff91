"""The release files at the repository's root: one version across the crates,
the Python packages, the committed model descriptions, CITATION.cff and
CHANGELOG.md; the licence texts the metadata names; a CITATION.cff that
validates against CFF 1.2.0 (cffconvert), names the newest release of the
changelog and cites the paper the method comes from; a changelog whose
version headings are link references."""

import re
import subprocess
import sys
import tomllib
import xml.etree.ElementTree as ET
from pathlib import Path

import pytest
import yaml

ROOT = Path(__file__).resolve().parent.parent
LICENSE = "MIT OR Apache-2.0"


def toml(path):
    with open(ROOT / path, "rb") as f:
        return tomllib.load(f)


def workspace_version():
    return toml("Cargo.toml")["workspace"]["package"]["version"]


def member_manifests():
    """The Cargo.toml of every workspace member (fuzz/ is outside the
    workspace, unpublished, and keeps cargo-fuzz's 0.0.0)."""
    members = toml("Cargo.toml")["workspace"]["members"]
    assert members, "the workspace lists no members"
    return [f"{m}/Cargo.toml" for m in members]


def crate_version(path):
    """A crate's version: the workspace's when it inherits it."""
    version = toml(path)["package"]["version"]
    if version == {"workspace": True}:
        return workspace_version()
    return version


def test_workspace_version_is_semver():
    assert re.fullmatch(r"\d+\.\d+\.\d+(-[0-9A-Za-z.-]+)?", workspace_version())


@pytest.mark.parametrize("manifest", member_manifests())
def test_every_crate_has_the_workspace_version(manifest):
    assert crate_version(manifest) == workspace_version(), manifest


def test_python_package_version_is_the_crates():
    project = toml("python/pyproject.toml")["project"]
    # The distribution is awe-altitude (`awe` on the public index is another
    # project); the package reads its version from that distribution's metadata.
    assert project["name"] == "awe-altitude"
    version = (ROOT / "python" / "awe" / "_version.py").read_text()
    assert '_metadata.version("awe-altitude")' in version
    init = (ROOT / "python" / "awe" / "__init__.py").read_text()
    assert "from ._version import __version__" in init
    if "version" in project.get("dynamic", []):
        # maturin takes the version of the crate it builds.
        assert toml("python/pyproject.toml")["tool"]["maturin"]["module-name"] == "awe._awe"
        assert crate_version("python/Cargo.toml") == workspace_version()
    else:
        assert project["version"] == workspace_version()


def test_grid_package_version_is_the_crates():
    assert toml("grid/pyproject.toml")["project"]["version"] == workspace_version()
    init = (ROOT / "grid" / "src" / "awe_grid" / "__init__.py").read_text()
    m = re.search(r'^__version__ = "([^"]+)"', init, re.M)
    assert m, "awe_grid/__init__.py sets no __version__"
    assert m.group(1) == workspace_version()


@pytest.mark.parametrize("path", ["modelDescription/modelDescription.xml", "modelDescription/fmi3/modelDescription.xml"])
def test_committed_model_descriptions_have_the_version(path):
    root = ET.parse(ROOT / path).getroot()
    assert root.get("version") == workspace_version(), path
    assert root.get("generationTool") == f"awe-fmu {workspace_version()}", path


@pytest.mark.parametrize("path", ["modelDescription/modelDescription.xml", "modelDescription/fmi3/modelDescription.xml"])
def test_model_descriptions_name_author_copyright_and_licence_of_the_project(path):
    root = ET.parse(ROOT / path).getroot()
    assert root.get("license") == LICENSE, path
    # the copyright notice of LICENSE-MIT, word for word
    notice = next(line for line in (ROOT / "LICENSE-MIT").read_text().splitlines() if line.startswith("Copyright"))
    assert root.get("copyright") == notice, path
    assert root.get("author") == citation()["authors"][0]["name"], path
    # the packager adds the commit's date; the committed files carry none,
    # so that they do not change from commit to commit
    assert root.get("generationDateAndTime") is None, path


def test_licences_match_the_metadata():
    assert toml("Cargo.toml")["workspace"]["package"]["license"] == LICENSE
    for manifest in member_manifests():
        assert toml(manifest)["package"]["license"] in ({"workspace": True}, LICENSE), manifest
    project = toml("python/pyproject.toml")["project"]
    # PEP 639: the SPDX expression and the licence texts the wheel carries
    # (python/tests/test_wheel.py finds them in its .dist-info/licenses/)
    assert project["license"] == LICENSE
    assert project["license-files"] == ["LICENSE-MIT", "LICENSE-APACHE"]
    for name in project["license-files"]:
        assert (ROOT / "python" / name).read_bytes() == (ROOT / name).read_bytes(), name
    mit = (ROOT / "LICENSE-MIT").read_text()
    assert "Copyright (c)" in mit and "the awe-altitude contributors" in mit
    assert "Permission is hereby granted, free of charge" in mit
    apache = (ROOT / "LICENSE-APACHE").read_text()
    assert "Apache License" in apache and "Version 2.0, January 2004" in apache
    assert "END OF TERMS AND CONDITIONS" in apache


def citation():
    return yaml.safe_load((ROOT / "CITATION.cff").read_text(encoding="utf-8"))


def test_citation_is_cff_1_2_0_with_its_required_keys():
    cff = citation()
    assert isinstance(cff, dict), "CITATION.cff is not a YAML mapping"
    assert cff["cff-version"] == "1.2.0"
    for key in ("message", "title", "authors"):
        assert cff.get(key), f"CITATION.cff lacks {key}"
    assert all(isinstance(a, dict) and (a.get("name") or a.get("family-names")) for a in cff["authors"])
    assert cff["type"] == "software"
    # CFF takes SPDX identifiers, a list for "either of them"
    assert cff["license"] == LICENSE.split(" OR ")
    # YAML would read an unquoted 1.0 as a number: the version is a string.
    assert cff["version"] == workspace_version()


def cffconvert(path):
    """`cffconvert --validate` of the test environment on `path`."""
    exe = Path(sys.executable).parent / "cffconvert"
    return subprocess.run([str(exe), "--validate", "-i", str(path)], capture_output=True, text=True)


def test_citation_validates_against_cff_1_2_0(tmp_path):
    done = cffconvert(ROOT / "CITATION.cff")
    assert done.returncode == 0, done.stdout + done.stderr
    assert "valid according to schema version 1.2.0" in done.stdout
    # the validator is strict: the licence as an SPDX expression (as it was)
    # is refused
    text = (ROOT / "CITATION.cff").read_text(encoding="utf-8")
    bad = re.sub(r"^license:\n(  - .*\n)+", f'license: "{LICENSE}"\n', text, flags=re.M)
    assert bad != text
    (tmp_path / "CITATION.cff").write_text(bad, encoding="utf-8")
    done = cffconvert(tmp_path / "CITATION.cff")
    assert done.returncode != 0 and f"'{LICENSE}' is not one of" in done.stderr, done.stderr[-500:]


def newest_release():
    """(version, date) of the changelog's newest release heading."""
    text = (ROOT / "CHANGELOG.md").read_text(encoding="utf-8")
    releases = re.findall(r"^## \[(\d[^\]]*)\] - (\d{4}-\d{2}-\d{2})$", text, re.M)
    assert releases, "CHANGELOG.md has no release"
    return releases[0]


def test_citation_names_the_newest_release_of_the_changelog():
    version, date = newest_release()
    cff = citation()
    assert (cff["version"], cff["date-released"]) == (version, date)
    assert version == workspace_version()


def test_changelog_headings_are_link_references_to_sections():
    # Keep a Changelog's `## [version]` headings are link references; with no
    # published repository (no compare view to link yet) each one names its
    # own section, by the anchor a Markdown renderer gives the heading.
    text = (ROOT / "CHANGELOG.md").read_text(encoding="utf-8")
    headings = re.findall(r"^## (\[([^\]]+)\].*)$", text, re.M)
    anchors = {re.sub(r"[^a-z0-9 -]", "", h.lower()).replace(" ", "-") for h, _ in headings}
    definitions = dict(re.findall(r"^\[([^\]]+)\]: (\S+)$", text, re.M))
    assert [name for _, name in headings] == list(definitions), definitions
    for _, name in headings:
        target = definitions[name]
        assert target.startswith("#") and target[1:] in anchors, (name, target)
    assert definitions["Unreleased"] == "#unreleased"


def test_citation_references_the_paper():
    refs = citation()["references"]
    paper = [r for r in refs if "2001.07591" in str(r.get("identifiers", "")) + str(r.get("url", ""))]
    assert len(paper) == 1, refs
    paper = paper[0]
    assert paper["type"] == "article"
    assert paper["title"] == "On Wind Speed Sensor Configurations and Altitude Control in Airborne Wind Energy Systems"
    assert [a["family-names"] for a in paper["authors"]] == ["Dunn", "Vermillion", "Chow", "Moura"]
    assert paper["doi"] == "10.48550/arXiv.2001.07591"


def test_changelog_names_the_version():
    text = (ROOT / "CHANGELOG.md").read_text(encoding="utf-8")
    assert "keepachangelog.com" in text
    headings = re.findall(r"^## \[([^\]]+)\]", text, re.M)
    assert headings and headings[0] == "Unreleased", headings
    released = headings[1:]
    if released:
        # The newest release on top is the version the crates carry.
        assert released[0] == workspace_version(), released
    else:
        unreleased = text.split("## [Unreleased]", 1)[1].split("\n### ", 1)[0]
        assert f"will be {workspace_version()}" in unreleased
    for section in re.findall(r"^### (.+)$", text, re.M):
        assert section in {"Added", "Changed", "Deprecated", "Removed", "Fixed", "Security"}, section
