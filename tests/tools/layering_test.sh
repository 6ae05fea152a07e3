#!/usr/bin/env bash
# The include layering of docs/architecture.md, checked on the sources:
#   evorof/   includes no robot3d/ or experiments/ header, no ODE (<ode/...>), no GL/OSMesa
#             (the Python module evorof, which registers the experiments' environments as
#             build/bin/evorof does, sits above both libraries in experiments/python/);
#   robot3d/  includes no experiments/ header; GL/OSMesa only in robot3d/render/ and robot3d/app/;
#             inside it the layers below the world model stay below it: model/ includes none of
#             robot3d's other folders but common/, world/ only comm/ and common/, physics/ (the
#             engines) only model/, world/, common/ and comm/ -- never sim/, sensors/,
#             actuation/ or render/; comm/ (the message bus) only common/; actuation/ and
#             sensors/ (parts of a world) sit below sim/ and beside each other: neither
#             includes sim/, render/, app/ or the other;
#   evorof/   inside it the layers run common/ < genome/ < network/ < control/ < wrapper/ and
#             tasks/ (the environment contract and the built-in tasks, one layer) < fitness/ <
#             engine/ < app/, and statistics/ stands on common/ alone: no folder includes one
#             above it (common/options.cc, compiled into the evorof library, reads genome
#             settings and is the one exception).
# Every offending include is printed as FILE:LINE: INCLUDE-LINE (why); any one fails the test.
#
#   layering_test.sh ROOT [SKIP-PREFIX...]   check the tree at ROOT, skipping files whose path
#                                            (relative to ROOT) starts with a SKIP-PREFIX
#   layering_test.sh --self-check            plant forbidden includes in temporary trees and
#                                            check that each is caught (and a clean tree passes)
set -u
exts=(--include='*.h' --include='*.hh' --include='*.hpp' --include='*.inc' --include='*.c'
      --include='*.cc' --include='*.cpp' --include='*.cxx')
include_of='^[[:space:]]*#[[:space:]]*include[[:space:]]*[<"](\.\./)*'
project_headers='(robot3d|experiments)/'
ode_headers='ode/'
gl_headers='(GL|GLES[0-9]*|EGL|KHR)/|[^">]*[Oo][Ss][Mm]esa'

check() {  # check ROOT [SKIP-PREFIX...]: prints offences, returns 1 when there are any
  local root=$1; shift
  local skip=("$@") found=0
  for s in "${skip[@]}"; do echo "layering: not checking $s (skipped by the caller)"; done
  # rule FOLDER PATTERN WHY [EXEMPT-PREFIX...]
  rule() {
    local folder=$1 pattern=$2 why=$3; shift 3
    local exempt=("$@" "${skip[@]}") line file p
    [ -d "$root/$folder" ] || return 0
    while IFS= read -r line; do
      file=${line%%:*}
      for p in "${exempt[@]}"; do [[ $file == "$p"* ]] && continue 2; done
      echo "$line   ($why)"; found=1
    done < <(cd "$root" && grep -rnE "${exts[@]}" "$include_of($pattern)" "$folder" | sort)
  }
  rule evorof "$project_headers" "evorof must not include robot3d or experiments"
  rule evorof "$ode_headers" "evorof must not include ODE"
  rule evorof "$gl_headers" "evorof must not include GL or OSMesa"
  rule robot3d 'experiments/' "robot3d must not include experiments"
  rule robot3d "$gl_headers" "GL/OSMesa only in robot3d/render/ and robot3d/app/" \
       robot3d/render/ robot3d/app/
  rule robot3d/model 'robot3d/(sim|physics|world|sensors|actuation|comm|render|app)/' \
       "robot3d/model is below every other robot3d folder but common/"
  rule robot3d/world 'robot3d/(sim|physics|model|sensors|actuation|render|app)/' \
       "robot3d/world (arenas, options) includes only comm/ and common/"
  rule robot3d/physics 'robot3d/(sim|sensors|actuation|render|app)/' \
       "the physics engines sit below the world model (sim/, sensors/, actuation/)"
  rule robot3d/comm 'robot3d/(sim|physics|model|world|sensors|actuation|render|app)/' \
       "robot3d/comm (the message bus) includes only common/"
  rule robot3d/actuation 'robot3d/(sim|sensors|render|app)/' \
       "the actuators are a part of the world below sim/, beside the sensors"
  rule robot3d/sensors 'robot3d/(sim|actuation|render|app)/' \
       "the sensors are a part of the world below sim/, beside the actuators"
  local ev=evorof
  rule $ev/common "$ev/(genome|network|control|wrapper|tasks|fitness|engine|app|statistics)/" \
       "evorof/common is below every other evorof folder" $ev/common/options.cc
  rule $ev/genome "$ev/(network|control|wrapper|tasks|fitness|engine|app|statistics)/" \
       "evorof/genome stands on common/ alone"
  rule $ev/network "$ev/(control|wrapper|tasks|fitness|engine|app|statistics)/" \
       "evorof/network (the networks of a genome) is below the controllers"
  rule $ev/control "$ev/(wrapper|tasks|fitness|engine|app|statistics)/" \
       "evorof/control (controllers) is below the environments"
  rule $ev/wrapper "$ev/(fitness|engine|app)/" "evorof/wrapper (environments) is below fitness/"
  rule $ev/tasks "$ev/(fitness|engine|app)/" "evorof/tasks (built-in tasks) is below fitness/"
  rule $ev/fitness "$ev/(engine|app)/" "evorof/fitness is below the evolution engine"
  rule $ev/engine "$ev/app/" "evorof/engine is below the command line (app/)"
  rule $ev/statistics "$ev/(genome|network|control|wrapper|tasks|fitness|engine|app)/" \
       "evorof/statistics stands on common/ alone"
  return $found
}

self_check() {
  local fail=0
  tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT  # global: the trap runs after we return
  tree() {  # tree NAME: a clean little tree
    local t=$tmp/$1
    mkdir -p "$t"/evorof/genome "$t"/evorof/app "$t"/robot3d/sim "$t"/robot3d/render \
             "$t"/robot3d/app "$t"/experiments
    printf '#include "evorof/genome/genome.h"\n#include <vector>\n' >"$t"/evorof/genome/genome.cc
    printf '#include "evorof/common/error.h"\n#include <ode/ode.h>\n' >"$t"/robot3d/sim/state.cc
    printf '#include <GL/osmesa.h>\n#include <GL/gl.h>\n' >"$t"/robot3d/render/renderer.cc
    printf '#include <GL/gl.h>\n' >"$t"/robot3d/app/main.cc
    printf '#include "robot3d/sim/state.h"\n#include "evorof/control/evolvable.h"\n' \
           >"$t"/experiments/task.cc
    echo "$t"
  }
  expect_clean() {  # expect_clean ROOT [SKIP...]
    local out
    if ! out=$(check "$@"); then echo "self-check: a clean tree failed:"; echo "$out"; fail=1; fi
  }
  expect_caught() {  # expect_caught NAME FILE LINE-TEXT [SKIP...]: plant LINE-TEXT as line 3 of FILE
    local name=$1 file=$2 text=$3; shift 3
    local t out; t=$(tree "$name")
    mkdir -p "$(dirname "$t/$file")"
    printf '// planted\n#include <string>\n%s\n' "$text" >"$t/$file"
    if out=$(check "$t" "$@"); then
      echo "self-check: '$text' in $file was not caught"; fail=1
    elif ! grep -qF "$file:3:$text" <<<"$out"; then
      echo "self-check: '$text' in $file was caught without naming $file:3:"; echo "$out"; fail=1
    fi
  }
  expect_clean "$(tree clean)"
  expect_caught a evorof/genome/genome.cc '#include "robot3d/sim/state.h"'
  expect_caught b evorof/engine/engine.h '#include "experiments/locomotion/organism.h"'
  expect_caught c evorof/network/rate_network.cc '#include <ode/ode.h>'
  expect_caught d evorof/common/log.cc '#include <GL/osmesa.h>'
  expect_caught e evorof/tasks/xor_task.h '#  include <GL/gl.h>'
  expect_caught f robot3d/sim/step.cc '#include "experiments/organism_commands.h"'
  expect_caught g robot3d/render/recorder.cc '#include "experiments/organism_commands.h"'
  expect_caught h robot3d/sim/scene.cc '#include <GL/gl.h>'
  expect_caught i robot3d/model/model.h '#include <GL/osmesa.h>'
  expect_caught l robot3d/physics/ode/ode_engine.cc '#include "robot3d/sim/state.h"'
  expect_caught m robot3d/world/arena.h '#include "robot3d/physics/physics_engine.h"'
  expect_caught n robot3d/model/model.cc '#include "robot3d/world/arena.h"'
  expect_caught o robot3d/actuation/wheels.cc '#include "robot3d/sim/state.h"'
  expect_caught p robot3d/sensors/sensors.h '#include "robot3d/actuation/actuators.h"'
  expect_caught q robot3d/actuation/actuators.cc '#include "robot3d/sensors/sensors.h"'
  expect_caught r robot3d/comm/message_bus.h '#include "robot3d/world/sim_options.h"'
  expect_caught s evorof/genome/genome.h '#include "evorof/network/rate_network.h"'
  expect_caught t evorof/control/evolvable.h '#include "evorof/wrapper/environment.h"'
  expect_caught u evorof/engine/engine.cc '#include "evorof/app/commands.h"'
  expect_caught v evorof/common/rng.h '#include "evorof/genome/genome.h"'
  expect_caught w evorof/tasks/xor_task.cc '#include "evorof/engine/engine.h"'
  # a skip prefix skips only the files under it
  expect_caught j evorof/genome/genome.cc '#include "experiments/task.h"' evorof/app/
  local t; t=$(tree k)
  printf '#include "experiments/organism_commands.h"\n' >"$t"/evorof/app/main.cc
  expect_clean "$t" evorof/app/
  [ $fail -eq 0 ] && echo "layering self-check: every planted include was caught"
  return $fail
}

if [ "${1:-}" = "--self-check" ]; then
  self_check
else
  [ $# -ge 1 ] || { echo "usage: layering_test.sh ROOT [SKIP-PREFIX...] | --self-check" >&2; exit 2; }
  if check "$@"; then echo "layering: no forbidden includes"; else exit 1; fi
fi
