#!/usr/bin/env bash
# Run time against force error of the self-gravity kernels (bench/gravity_tree.cpp): direct sum
# and octree, N = 1e3 to 1e6 (or up to the N given), one core; writes bench/out/gravity_tree.txt.
exec bash "$(dirname "$0")/kernel.sh" gravity_tree "${1:-1000000}"
