"""The VS Code extension's manifest: pinned packages, files that exist, commands the code registers."""

from __future__ import annotations

import json
import re
import shutil
import subprocess
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
EXT = ROOT / "editors" / "vscode"


def manifest() -> dict:
    return json.loads((EXT / "package.json").read_text())


def test_every_package_is_pinned_and_locked():
    m = manifest()
    lock = json.loads((EXT / "package-lock.json").read_text())
    for section in ("dependencies", "devDependencies"):
        for name, version in m[section].items():
            assert re.fullmatch(r"\d+\.\d+\.\d+", version), (name, version)
            assert lock["packages"][f"node_modules/{name}"]["version"] == version


def test_the_grammar_is_the_shared_one_copied_by_the_build():
    [grammar] = manifest()["contributes"]["grammars"]
    assert grammar["path"] == "./syntaxes/fsp.tmLanguage.json"
    build = (EXT / "build.sh").read_text()
    assert "cp ../fsp.tmLanguage.json syntaxes/fsp.tmLanguage.json" in build
    assert json.loads((ROOT / "editors" / "fsp.tmLanguage.json").read_text())["scopeName"] == \
        grammar["scopeName"]
    [language] = manifest()["contributes"]["languages"]
    assert (EXT / language["configuration"]).is_file()
    json.loads((EXT / language["configuration"]).read_text())


def test_the_extension_registers_every_command_it_declares_and_starts_the_server():
    code = (EXT / "extension.js").read_text()
    for command in manifest()["contributes"]["commands"]:
        assert f'registerCommand("{command["command"]}"' in code
    assert 'args: ["lsp", "--stdio"]' in code
    for key in manifest()["contributes"]["configuration"]["properties"]:
        assert f'get("{key.split(".", 1)[1]}"' in code


def test_the_extension_is_valid_javascript():
    node = shutil.which("node")
    assert node, "Node.js is part of the machine (the .vsix build needs it)"
    subprocess.run([node, "--check", str(EXT / "extension.js")], check=True)
