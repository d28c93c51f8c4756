#!/bin/sh
# Regenerates the realistic floors and their scenarios used by experiments/realistic.toml:
# ten floors (offices and halls of several sizes), seeds FIRST to FIRST+9, one scenario on
# each whose minimal chain needs 3 to 5 robots, with a team of 5 to 8.
#
#   sh experiments/realistic-family.sh [FIRST] [MAPS_DIR] [SCENARIOS_DIR] [MRBP] [GOALS]
#
# With GOALS > 1, each scenario has that many goals, each one's own minimal chain needing 2
# to 4 robots, and a team of 3 * GOALS to 4 * GOALS that can span the tree to them all.
#
# The shipped family is FIRST = 1 into maps/realistic and scenarios/realistic. Tune on
# another FIRST (for instance 101) into a scratch folder, never on the shipped seeds.
set -eu
first=${1:-1}
maps=${2:-maps/realistic}
scenarios=${3:-scenarios/realistic}
mrbp=${4:-target/release/mrbp}
goals=${5:-1}
if [ "$goals" -gt 1 ]; then
    chain=2-4
    team=$((3 * goals))-$((4 * goals))
else
    chain=3-5
    team=5-8
fi
mkdir -p "$maps" "$scenarios"
i=0
while [ $i -lt 10 ]; do
    seed=$((first + i))
    case $((i % 5)) in
        0) kind=office; w=30; h=20 ;;
        1) kind=office; w=36; h=22 ;;
        2) kind=hall; w=28; h=22 ;;
        3) kind=office; w=46; h=26 ;;
        4) kind=hall; w=36; h=26 ;;
    esac
    name="$kind-$w-$h-s$seed"
    "$mrbp" map generate --kind $kind --width $w --height $h --seed $seed --out "$maps/$name.yaml"
    "$mrbp" scenario draw --map "$maps/$name.yaml" --chain $chain --team $team --goals "$goals" \
        --seed $seed --out "$scenarios/$name.toml"
    i=$((i + 1))
done
