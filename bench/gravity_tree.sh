#!/usr/bin/env bash
# Run time against force error of the self-gravity kernels (bench/gravity_tree.cpp): direct sum
# and octree, N = 1e3 to 1e6 (or up to the N given), one core; writes bench/out/gravity_tree.txt.
# Usage: bench/gravity_tree.sh [Nmax [theta...]]  (thetas of the quadrupole runs; default
# 0.7 0.6 0.5 0.4 0.3; a monopole run at 0.5 always)
exec bash "$(dirname "$0")/kernel.sh" gravity_tree "${1:-1000000}" "${@:2}"
