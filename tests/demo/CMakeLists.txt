# `ramanbench demo`, the README's main job, end to end on simulated instruments: the files it
# promises exist, the batch wrote every planned spectrum exactly once, the calibration found
# the scenario's k_eff, and the sweep report covers the four excitations.
add_test(NAME demo.full_job
         COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:ramanbench> -DOUT=${CMAKE_CURRENT_BINARY_DIR}/out
                 -DSCENARIO=${CMAKE_SOURCE_DIR}/assets/scenarios/butterfly_drive0708.toml
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/check_demo.cmake)
set_tests_properties(demo.full_job PROPERTIES LABELS "demo;cli" TIMEOUT 300)
