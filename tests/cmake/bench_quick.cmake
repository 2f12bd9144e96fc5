# ctest: run the benchmark on its tiny setting and check that the JSON holds the keys the issue's
# checks read, each a finite number > 0 (the values themselves are not checked: timings are never
# asserted). Invoked as: cmake -DBENCH=<tetraj_bench> -DOUT=<file.json> -P bench_quick.cmake
execute_process(COMMAND "${BENCH}" --quick --json "${OUT}" RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "tetraj_bench --quick failed (${rc}):\n${out}\n${err}")
endif()
file(READ "${OUT}" json)
foreach(key grid_ms eval_direct_us eval_structured_us optimize_ms_1_thread optimize_ms_2_threads samples
            peak_rss_mb speedup_swarm ratio_direct_structured eval_structured_swarm_cpu_us eval_sampled_cpu_us
            sweep_length_1_m sweep_length_1_segments sweep_length_1_grid_ms sweep_length_1_closed_form_cpu_us
            sweep_length_1_sampled_cpu_us jacobian_us jacobian_kdl_us rnea_us rnea_kdl_us
            cam_602_nodes cam_602_peak_mb cam_602_setup_s cam_602_joined_nodes cam_602_joined_total_s)
  string(JSON value ERROR_VARIABLE missing GET "${json}" ${key})
  if(missing)
    message(FATAL_ERROR "${OUT}: key ${key} missing (${missing})")
  endif()
  if(NOT value MATCHES "^[0-9.eE+-]+$" OR value LESS_EQUAL 0)
    message(FATAL_ERROR "${OUT}: ${key} = ${value}, expected a number > 0")
  endif()
endforeach()
string(JSON deterministic GET "${json}" deterministic)
if(NOT deterministic EQUAL 1)
  message(FATAL_ERROR "tetraj_bench: 1 and 2 threads gave different results")
endif()
message(STATUS "tetraj_bench --quick: JSON keys present")
