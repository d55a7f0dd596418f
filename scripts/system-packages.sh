#!/usr/bin/env sh
# The Debian packages fsmlang's tests drive for real (Graphviz renders drawings, tmux runs the animator
# in a terminal, Chromium runs the studio's page), and a C compiler with Python's headers (pip builds the
# compiled parser with them: setup.py); installed only when missing. Needs root or sudo.
set -eu
need=""
command -v dot >/dev/null 2>&1 || need="$need graphviz"
command -v tmux >/dev/null 2>&1 || need="$need tmux"
command -v chromium >/dev/null 2>&1 || need="$need chromium"
command -v gcc >/dev/null 2>&1 || need="$need gcc"
python3 -c 'import os, sysconfig; assert os.path.exists(sysconfig.get_paths()["include"] + "/Python.h")' \
    2>/dev/null || need="$need python3-dev"
[ -z "$need" ] && exit 0
as_root=""
[ "$(id -u)" -eq 0 ] || as_root="sudo"
$as_root apt-get update -qq
# shellcheck disable=SC2086 # the list is meant to split into package names
DEBIAN_FRONTEND=noninteractive $as_root apt-get install -y -qq --no-install-recommends $need >/dev/null
