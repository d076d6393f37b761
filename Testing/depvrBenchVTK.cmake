# depvr bench --vtk under xvfb-run: VTK's ray caster runs side by side and lands in the JSON.
set(dir ${WORK}/benchvtk)
file(REMOVE_RECURSE ${dir})
file(MAKE_DIRECTORY ${dir})
execute_process(COMMAND ${DEPVR} phantom pots --output-dir ${dir} --size 16 --tolerance 1e-3
  RESULT_VARIABLE status OUTPUT_QUIET ERROR_QUIET)
if(NOT status EQUAL 0)
  message(FATAL_ERROR "phantom failed: ${status}")
endif()
# Without a display, --vtk is refused before the turntable runs (it used to fail after it).
execute_process(COMMAND env -u DISPLAY ${DEPVR} bench --reference ${dir}/reference.nii.gz
  --dependent ${dir}/dependent.nii.gz --ref-opacity 0.3:0,1:0.8 --size 24x24 --frames 3 --vtk
  RESULT_VARIABLE status OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT status EQUAL 2 OR NOT err MATCHES "^depvr: error: --vtk: .*X display" OR out MATCHES "frame ms")
  message(FATAL_ERROR "bench --vtk without a display: status ${status}, stderr '${err}', stdout '${out}'")
endif()
# Xvfb under heavy load sometimes refuses the first connection ("bad X server connection") or
# fails to start: up to three attempts, each from a random first display number (concurrent xvfb-run -a calls all
# start probing at :99).
foreach(attempt 1 2 3)
  string(RANDOM LENGTH 3 ALPHABET 0123456789 display)
  math(EXPR display "200 + ${display}")
  execute_process(COMMAND xvfb-run -a -n ${display} ${DEPVR} bench --reference ${dir}/reference.nii.gz
    --dependent ${dir}/dependent.nii.gz --ref-opacity 0.3:0,1:0.8 --size 24x24 --frames 3 --vtk
    --accuracy --accuracy-size 12x12 --accuracy-repeats 1 --truth-min-step 0.06 --json ${dir}/b.json
    --accuracy-plot ${dir}/plot.png --vtk-picture ${dir}/vtk.png
    RESULT_VARIABLE status OUTPUT_VARIABLE out ERROR_VARIABLE err)

  if(status EQUAL 0 OR NOT err MATCHES "X server|Xvfb|xvfb-run|display")
    break()
  endif()
endforeach()
if(NOT status EQUAL 0)
  message(FATAL_ERROR "bench --vtk failed (${status}): ${err}")
endif()
file(READ ${dir}/b.json json)
string(JSON vtkms GET "${json}" vtk_reference_median_ms)
if(NOT vtkms GREATER 0)
  message(FATAL_ERROR "no VTK timing: ${vtkms}")
endif()
string(JSON rows LENGTH "${json}" accuracy rows)
if(NOT rows EQUAL 35) # 30 depvr rows + 5 VTK sample distances
  message(FATAL_ERROR "expected 35 accuracy rows, got ${rows}")
endif()
string(JSON last GET "${json}" accuracy rows 34 renderer)
if(NOT last STREQUAL "vtk")
  message(FATAL_ERROR "last row is ${last}, expected vtk")
endif()
foreach(f plot.png vtk.png)
  if(NOT EXISTS ${dir}/${f})
    message(FATAL_ERROR "missing ${f}")
  endif()
endforeach()
