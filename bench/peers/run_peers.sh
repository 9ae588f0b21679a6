#!/bin/bash
# Installs LAMMPS, LIGGGHTS and YADE from Debian 12's packages (as root) when missing, then runs
# RockLab's bench cases and the same cases in each code, interleaved, one thread each
# (run_peers.py). Usage, from the repository root after building:
#   bash bench/peers/run_peers.sh [--rounds 5] [--case granular-dense-20k] [--codes rocklab,lammps-gran,...]
# Prints a markdown table (CPU ns per particle-step, min / median, contacts per particle) and
# writes peers.json with every run. See bench/peers/README.md.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$(cd "$here/../.." && pwd)"
need=()
command -v lmp >/dev/null || need+=(lammps)
command -v liggghts >/dev/null || need+=(liggghts)
command -v yade >/dev/null || need+=(yade)
if [ ${#need[@]} -gt 0 ]; then
  echo "installing ${need[*]} (Debian packages)"
  apt-get update -qq
  DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends "${need[@]}"
fi
echo "LAMMPS:   $(dpkg-query -W -f='${Version}' lammps 2>/dev/null)"
echo "LIGGGHTS: $(dpkg-query -W -f='${Version}' liggghts 2>/dev/null)"
echo "YADE:     $(dpkg-query -W -f='${Version}' yade 2>/dev/null)"
rocklab="${ROCKLAB:-$root/build/app/rocklab}"
[ -x "$rocklab" ] || { echo "build RockLab first ($rocklab not found)"; exit 1; }
exec python3 "$here/run_peers.py" --rocklab "$rocklab" "$@"
