# `vf2hil plot` of a site recording (tools/vf2hil/cmd_plot.cpp).
#   cmake -DRECORD=vf2_site_recording -DVF2HIL=vf2hil -DOUT=dir -P check_site_plot.cmake
# RECORD writes two bridge_pc-like sessions through the site's rotating writer (OUT/rec, one segment of
# session-2 gzip-compressed). Then:
#   - session-2 plotted: exit 0; its telemetry.csv holds exactly the session's records (summary.json),
#     the blasting spot moved (ee_position_x spans > 5 cm: not a flat line); the HIL plots a run of the
#     ControlApp's telemetry gets (joints_run, haptic_force, ee_speed, ee_trajectory) exist, each > 10 kB;
#   - the telemetry folder plotted (every indexed segment, both sessions): exit 0, 4500 rows;
#   - negative controls: a session whose segment was deleted (by the rotation, say) fails naming it; a
#     folder without any recording fails saying what it expected.
# Needs /usr/bin/python3 with matplotlib (else: skipped, as tests/hil/check_plots.cmake).
execute_process(COMMAND /usr/bin/python3 -c "import matplotlib" RESULT_VARIABLE no_matplotlib OUTPUT_QUIET ERROR_QUIET)
if(NOT no_matplotlib EQUAL 0)
  message(STATUS "python3-matplotlib missing: skipped")
  return()
endif()
file(REMOVE_RECURSE "${OUT}")
execute_process(COMMAND ${RECORD} ${OUT}/rec RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "vf2_site_recording failed (${rc})\n${out}\n${err}")
endif()
file(GLOB gz "${OUT}/rec/telemetry-*.csv.gz")
list(LENGTH gz n_gz)
if(NOT n_gz EQUAL 1)
  message(FATAL_ERROR "expected one compressed segment, found ${n_gz}")
endif()

execute_process(COMMAND ${VF2HIL} plot ${OUT}/rec/session-2 --out ${OUT}/session-2
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "vf2hil plot SESSION: exit ${rc}\n${out}\n${err}")
endif()
if(NOT out MATCHES "3000 rows joined")
  message(FATAL_ERROR "session-2 (3000 records) not joined whole:\n${out}")
endif()
foreach(png IN ITEMS joints_run haptic_force ee_speed ee_trajectory)
  set(f "${OUT}/session-2/${png}.png")
  if(NOT EXISTS "${f}")
    message(FATAL_ERROR "${png}.png was not written\n${out}\n${err}")
  endif()
  file(SIZE "${f}" size)
  if(size LESS 10000)
    message(FATAL_ERROR "${png}.png is only ${size} bytes: an empty plot")
  endif()
endforeach()
# The data plotted is the session's, and it moves.
execute_process(COMMAND /usr/bin/python3 -c "
import csv, json, sys
rows = list(csv.DictReader(open(sys.argv[1])))
want = json.load(open(sys.argv[2]))['telemetry_records']
xs = [float(r['ee_position_x']) for r in rows]
span = max(xs) - min(xs)
print(f'{len(rows)} rows (summary: {want}), ee_position_x spans {span:.3f} m')
sys.exit(0 if len(rows) == want and span > 0.05 else 1)
" ${OUT}/session-2/telemetry.csv ${OUT}/rec/session-2/summary.json RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "the joined session is not the recording, or flat: ${out}${err}")
endif()
message(STATUS "session-2: ${out}")

execute_process(COMMAND ${VF2HIL} plot ${OUT}/rec --out ${OUT}/all RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
# The segment count follows the record's size (every new telemetry column changes it): more than one, all rows joined.
if(NOT rc EQUAL 0 OR NOT out MATCHES "\\(([0-9]+) segments\\): 4500 rows joined" OR CMAKE_MATCH_1 LESS 2)
  message(FATAL_ERROR "vf2hil plot TELEMETRY_DIR: exit ${rc}\n${out}\n${err}")
endif()

# Negative controls.
file(READ "${OUT}/rec/session-1/summary.json" s1)
string(REGEX MATCH "telemetry-[0-9]+\\.csv" first_seg "${s1}")
file(REMOVE "${OUT}/rec/${first_seg}")
execute_process(COMMAND ${VF2HIL} plot ${OUT}/rec/session-1 --out ${OUT}/session-1 RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(rc EQUAL 0 OR NOT err MATCHES "${first_seg}.*missing")
  message(FATAL_ERROR "a session with a deleted segment: expected a failure naming ${first_seg}, got ${rc}\n${out}\n${err}")
endif()
file(MAKE_DIRECTORY "${OUT}/empty")
execute_process(COMMAND ${VF2HIL} plot ${OUT}/empty RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 1 OR NOT err MATCHES "no recording here")
  message(FATAL_ERROR "a folder without a recording: expected exit 1 'no recording here', got ${rc}\n${out}\n${err}")
endif()
message(STATUS "session and telemetry folder plotted; a missing segment and an empty folder refused")
