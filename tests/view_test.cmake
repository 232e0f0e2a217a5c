# `relume view SCENE --frames 5 --screenshot` under Xvfb against `relume render SCENE` (frame 0):
# -DRELUME=... -DCHECK=relume_view_check -DXVFB_RUN=... -DSCENE=... -DOUT=<dir> -DMODE=paused|moving.
# Validation is on through RELUME_VALIDATION=1 in the test's environment: any message makes relume
# exit 3, and the stderr check below catches it too.
file(REMOVE_RECURSE "${OUT}")
file(MAKE_DIRECTORY "${OUT}")

function(run what)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  message(STATUS "${what}:\n${out}${err}")
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${what} failed (exit code ${rc})")
  endif()
  if(err MATCHES "validation (error|warning)")
    message(FATAL_ERROR "${what}: validation messages")
  endif()
  set(last_err "${err}" PARENT_SCOPE)
endfunction()

run("relume render" "${RELUME}" render "${SCENE}" --out "${OUT}/render.png")

set(view_args view "${SCENE}" --frames 5 --screenshot "${OUT}/view.png")
if(MODE STREQUAL "paused")
  list(APPEND view_args --paused)
  set(tolerance --max-mean-diff 0.5 --min-match 0.99)
else()
  # Lights orbit with wall time (about a second for 5 frames on lavapipe): the lit areas move. Over
  # whole orbits against frame 0 the middle rows stay within a mean of 5 and 55% of pixels match.
  set(tolerance --max-mean-diff 8 --min-match 0.45)
endif()
run("relume view" "${XVFB_RUN}" -a -s "-screen 0 1280x1024x24" "${RELUME}" ${view_args})
if(NOT last_err MATCHES "presented 5 frames of 1024x768 on .*mean frame time [0-9.]+ ms")
  message(FATAL_ERROR "relume view did not report 5 presented frames with their mean frame time")
endif()

run("relume_view_check" "${CHECK}" "${OUT}/view.png" "${OUT}/render.png" ${tolerance})
