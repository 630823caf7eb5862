#!/usr/bin/env bash
# Time the all-origins MSD kernel (bench/msd_speed.cpp); writes bench/out/msd_speed.txt.
exec bash "$(dirname "$0")/kernel.sh" msd_speed "$@"
