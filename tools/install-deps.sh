#!/bin/sh
# Installs Tessera's build and test dependencies from Debian 12's packages.
# Run as root (or through sudo). Nothing is downloaded from anywhere else.
set -eu
export DEBIAN_FRONTEND=noninteractive
apt-get update
apt-get install -y --no-install-recommends \
  build-essential cmake ninja-build pkg-config \
  libglm-dev libopenimageio-dev libtbb-dev libgtest-dev libbenchmark-dev \
  nlohmann-json3-dev libassimp-dev \
  libosmesa6-dev glmark2-data assimp-testmodels
