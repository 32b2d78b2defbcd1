#!/bin/sh
# Installs Tessera's build and test dependencies (tools/debian-packages.txt)
# from Debian 12's packages. Run as root (or through sudo). Nothing is
# downloaded from anywhere else.
set -eu
cd "$(dirname "$0")"
export DEBIAN_FRONTEND=noninteractive
apt-get update
apt-get install -y --no-install-recommends $(cat debian-packages.txt)
