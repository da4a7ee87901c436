# Restart through hemo-solve: a run continued from a checkpoint must write the same fields.h5 (every dataset and
# attribute, bit for bit: hemo-test-h5-equal), timeseries.csv, fields.xdmf and case.resolved.json (byte for byte)
# and summary.json (but for the wall clock's mlups, wall_time_s and timing) as the uninterrupted run, in double
# and float, and in double with an sph block added (coupled LBM + SPH: the particles of every snapshot and of the
# final fields, /.../sph, must match too, and fields.xdmf must list the particle grids of the snapshots written
# before the checkpoint). Two ways in:
#   extended:  --steps 600 --checkpoint-every 300, then --restart <its checkpoint> --steps 1200 into the same
#              directory, which holds that run's results: no --force needed.
#   recovered: a full run with --checkpoint-every 700 (checkpoint at step 700), its results removed as if it had
#              been killed after step 700, then --restart with no --steps: it runs to the original end.
# Then bad inputs, each exit 2 with one line on stderr: a missing checkpoint, a checkpoint of another case (and of
# another precision), files that are not checkpoints, nothing left to run, another run's results without --force.
# Usage: cmake -DSOLVER=<hemo-solve> -DEQUAL=<hemo-test-h5-equal> -DCASE=<case.json> -DWORK=<dir> -P check_restart.cmake
file(REMOVE_RECURSE "${WORK}")
file(MAKE_DIRECTORY "${WORK}")
set(failures 0)

function(solve expect_code)
  execute_process(COMMAND "${SOLVER}" ${ARGN} --quiet RESULT_VARIABLE code OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT code EQUAL expect_code)
    message(FATAL_ERROR "hemo-solve ${ARGN}: exit ${code}, expected ${expect_code}: ${err}")
  endif()
  set(solve_err "${err}" PARENT_SCOPE)
  set(solve_out "${out}" PARENT_SCOPE)
endfunction()

function(same_outputs a b what)
  execute_process(COMMAND "${EQUAL}" "${a}/fields.h5" "${b}/fields.h5" RESULT_VARIABLE code OUTPUT_VARIABLE out
                  ERROR_VARIABLE err)
  set(csv 0)
  foreach(f timeseries.csv fields.xdmf case.resolved.json)
    execute_process(COMMAND ${CMAKE_COMMAND} -E compare_files "${a}/${f}" "${b}/${f}" RESULT_VARIABLE differs)
    if(differs)
      set(csv "${f}")
    endif()
  endforeach()
  # summary.json without what the wall clock sets.
  foreach(side a b)
    file(READ "${${side}}/summary.json" s_${side})
    foreach(key mlups wall_time_s timing)
      string(JSON s_${side} REMOVE "${s_${side}}" ${key})
    endforeach()
    # and the SPH team-size record (measured on the wall clock: coupling/team_size_tuner.hpp).
    string(JSON team ERROR_VARIABLE no_team GET "${s_${side}}" sph threads)
    if(NOT no_team)
      string(JSON s_${side} REMOVE "${s_${side}}" sph threads)
    endif()
  endforeach()
  file(GLOB parts "${b}/*.part")
  if(NOT code EQUAL 0 OR NOT csv EQUAL 0 OR NOT s_a STREQUAL s_b OR parts)
    message(SEND_ERROR "${what}: fields.h5 [${err}], text file that differs: ${csv}, summary.json differs: "
                       "${s_a} vs ${s_b}, left behind: ${parts}")
    math(EXPR failures "${failures} + 1")
    set(failures ${failures} PARENT_SCOPE)
  else()
    string(STRIP "${out}" out)
    message(STATUS "ok ${what}: ${out}; timeseries.csv, fields.xdmf, case.resolved.json, summary.json identical")
  endif()
endfunction()

file(READ "${CASE}" case_text)
foreach(precision double float sph)
  if(precision STREQUAL "sph")
    # Particles at 2 lattice cells, compliant walls, the omega ramp over the first 200 steps.
    string(JSON text SET "${case_text}" sph
           "{\"particle_spacing_m\": 2e-4, \"distensibility_1_Pa\": 2e-5, \"omega_ramp_s\": 0.004}")
    string(JSON text SET "${text}" lbm precision "\"double\"")
  else()
    string(JSON text SET "${case_text}" lbm precision "\"${precision}\"")
  endif()
  set(case "${WORK}/${precision}.json")
  file(WRITE "${case}" "${text}")
  set(dir "${WORK}/${precision}")
  solve(0 "${case}" --out "${dir}/straight")

  solve(0 "${case}" --out "${dir}/extended" --steps 600 --checkpoint-every 300)
  if(NOT EXISTS "${dir}/extended/checkpoint.h5" OR EXISTS "${dir}/extended/checkpoint.h5.part")
    message(FATAL_ERROR "${precision}: no checkpoint.h5 (or a checkpoint.h5.part left behind)")
  endif()
  solve(0 "${case}" --restart "${dir}/extended/checkpoint.h5" --steps 1200)
  same_outputs("${dir}/straight" "${dir}/extended" "${precision}: 600 steps + restart to 1200")

  solve(0 "${case}" --out "${dir}/recovered" --checkpoint-every 700)
  file(REMOVE "${dir}/recovered/summary.json" "${dir}/recovered/fields.h5" "${dir}/recovered/timeseries.csv"
       "${dir}/recovered/fields.xdmf" "${dir}/recovered/case.resolved.json")
  solve(0 "${case}" --restart "${dir}/recovered/checkpoint.h5")
  same_outputs("${dir}/straight" "${dir}/recovered" "${precision}: killed after step 700 + restart")
endforeach()

# The restarted SPH run's fields.xdmf lists the particle grid of a snapshot written before its checkpoint (step
# 200 < 300): the equality with the straight run's above would also pass if both lacked it.
file(READ "${WORK}/sph/extended/fields.xdmf" xdmf)
string(FIND "${xdmf}" "/snapshots/200/sph/positions" at)
if(at EQUAL -1)
  message(SEND_ERROR "sph: the restarted run's fields.xdmf has no particle grid for /snapshots/200/sph")
  math(EXPR failures "${failures} + 1")
else()
  message(STATUS "ok sph: the restarted fields.xdmf lists /snapshots/200/sph")
endif()

# Bad inputs: exit 2, one line containing the expected text, nothing on stdout.
string(JSON other SET "${case_text}" lbm dt_s "2.5e-5")
file(WRITE "${WORK}/other_dt.json" "${other}")
set(ck "${WORK}/double/extended/checkpoint.h5")
set(rows
    "no such checkpoint file|${CASE}|--restart|${WORK}/nowhere/checkpoint.h5"
    "checkpoint of another case: /lbm/dt_s is 2e-05 there, 2.5e-05 in|${WORK}/other_dt.json|--restart|${ck}"
    "checkpoint of another case: /lbm/precision is \"float\" there, \"double\" in|${WORK}/double.json|--restart|${WORK}/float/extended/checkpoint.h5"
    "not a checkpoint (not an HDF5 file)|${CASE}|--restart|${CASE}"
    "not a hemo checkpoint (no /hemo/format)|${CASE}|--restart|${WORK}/double/straight/fields.h5"
    "the checkpoint is at step 600 and the run ends at step 600: nothing to continue|${CASE}|--restart|${ck}|--steps|600"
    "already holds results (use --force to overwrite)|${CASE}|--restart|${ck}|--out|${WORK}/double/straight")
set(count 0)
foreach(row IN LISTS rows)
  string(REPLACE "|" ";" args "${row}")
  list(POP_FRONT args expected)
  execute_process(COMMAND "${SOLVER}" ${args} --quiet RESULT_VARIABLE code OUTPUT_VARIABLE out ERROR_VARIABLE err)
  string(STRIP "${err}" err)
  string(FIND "${err}" "${expected}" found)
  string(FIND "${err}" "\n" newline)
  math(EXPR count "${count} + 1")
  if(NOT code EQUAL 2 OR found EQUAL -1 OR NOT newline EQUAL -1 OR NOT out STREQUAL "")
    message(SEND_ERROR "${args}: exit ${code}, message [${err}], expected [${expected}], stdout [${out}]")
    math(EXPR failures "${failures} + 1")
  else()
    message(STATUS "ok exit 2: ${err}")
  endif()
endforeach()
if(EXISTS "${WORK}/nowhere")
  message(SEND_ERROR "a failed restart left ${WORK}/nowhere behind")
  math(EXPR failures "${failures} + 1")
endif()
math(EXPR total "${count} + 7")
math(EXPR passed "${total} - ${failures}")
message(STATUS "${passed} passed, ${failures} failed")
