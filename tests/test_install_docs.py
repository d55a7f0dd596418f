"""What the README and the docs say about the install and the specs is true: the README's table of
install parts is pyproject's, the learning path names the extra each command it shows needs, and
docs/index.md lists every spec in specs/."""

from __future__ import annotations

import re
import sys
from pathlib import Path

if sys.version_info >= (3, 11):
    import tomllib
else:  # a base dependency there
    import tomli as tomllib

ROOT = Path(__file__).resolve().parents[1]
PYPROJECT = tomllib.loads((ROOT / "pyproject.toml").read_text(encoding="utf-8"))["project"]
README = (ROOT / "README.md").read_text(encoding="utf-8")
# a command's feature -> the extra that installs what it needs
NEEDS = {"--render": "pictures", "--engine python": "pictures", "--engine symbolic": "symbolic",
         "fsmlang sweep": "sweep", "fsmlang studio": "studio", "fsmlang lsp": "lsp"}


def _names(requirements: list[str]) -> set[str]:
    """The distribution names of requirement strings (versions and markers dropped)."""
    return {re.match(r"[A-Za-z0-9_.-]+", r).group(0).lower() for r in requirements}


def _readme_table() -> dict[str, set[str]]:
    """The README's install table: part (`base` or an extra) -> the names it brings."""
    rows = {}
    for line in README.splitlines():
        m = re.match(r"\| (`pip install fsmlang`|`fsmlang\[(\w+)\]`)[^|]*\| ([^|]+) \|", line)
        if m:
            text = re.sub(r"\((and )?(\w+) on Python [\d.]+\)", r", \2", m.group(3))
            rows[m.group(2) or "base"] = {n.strip().lower() for n in text.split(",") if n.strip()}
    return rows


def test_the_readmes_install_table_is_pyprojects():
    table = _readme_table()
    extras = PYPROJECT["optional-dependencies"]
    assert table.pop("base") == _names(PYPROJECT["dependencies"])
    assert table.pop("all") == {"all of the above"}
    assert _names(extras["all"]) == set().union(*table.values())
    for extra, names in table.items():
        assert names == _names(extras[extra]), extra


def test_every_doc_that_lists_the_light_install_lists_pyprojects():
    base = _names(PYPROJECT["dependencies"]) - {"tomli"}  # (Python 3.10 only)
    for doc in [ROOT / "README.md", *sorted((ROOT / "docs").glob("*.md"))]:
        text = " ".join(doc.read_text(encoding="utf-8").split())
        for listed in re.findall(r"\(([a-z, ]+): what `pip install fsmlang\[check\]` installs\)", text):
            assert {n.strip() for n in listed.split(",")} == base, doc.name


def test_no_extra_is_called_an_ordinary_dependency():
    base = _names(PYPROJECT["dependencies"])
    for bullet in re.findall(r"^- \*\*(.+?)\n(?=- |\n)", README, re.M | re.S):
        if "ordinary dependenc" in bullet:
            named = {n.lower() for n in re.findall(r"\*\*([\w.-]+)\*\*", "**" + bullet)}
            assert named <= base, f"{named - base} are extras, not ordinary dependencies"


def test_the_learning_path_names_the_extra_each_command_needs():
    for doc in (ROOT / "README.md", ROOT / "docs" / "tutorial.md"):
        sections = re.split(r"^## ", doc.read_text(encoding="utf-8"), flags=re.M)
        for section in sections:
            for command in re.findall(r"^\s*\$ (fsmlang .*)$", section, re.M):
                for feature, extra in NEEDS.items():
                    if feature in command:
                        assert f"fsmlang[{extra}]" in section, \
                            f"{doc.name}: `{command}` needs fsmlang[{extra}], which its section never names"


def test_docs_index_lists_every_spec():
    index = (ROOT / "docs" / "index.md").read_text(encoding="utf-8")
    missing = [p.name for p in sorted((ROOT / "specs").glob("*.fsp")) if f"`{p.name}`" not in index]
    assert missing == []
