# Fuzz harnesses of every loader. Each harness is built two ways:
#  - always, as `replay_<name>`: a plain program that runs the seed corpus and the kept
#    crashing inputs (tests/fuzz/{corpus,regressions}/<name>) through the harness, registered
#    as a ctest test (so every build, sanitized or not, re-checks them);
#  - with -DGRASPGA_FUZZ=ON and clang, as `fuzz_<name>`, a libFuzzer program
#    (scripts/fuzz.sh runs them).
set(GRASPGA_FUZZ_HARNESSES pcd ply mesh depth camera_info hand config)
foreach(name ${GRASPGA_FUZZ_HARNESSES})
  set(libs graspga_perception)
  if(name STREQUAL "hand")
    set(libs graspga_planner)
  elseif(name STREQUAL "config")
    set(libs graspga_cli)
  endif()
  add_executable(replay_${name} fuzz_${name}.cpp replay_main.cpp)
  target_link_libraries(replay_${name} PRIVATE ${libs})
  set(dirs ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name})
  if(IS_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${name})
    list(APPEND dirs ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${name})
  endif()
  add_test(NAME Fuzz.replay_${name} COMMAND replay_${name} ${dirs})
  set_tests_properties(Fuzz.replay_${name} PROPERTIES TIMEOUT 300)
  if(GRASPGA_FUZZ)
    add_executable(fuzz_${name} fuzz_${name}.cpp)
    target_link_libraries(fuzz_${name} PRIVATE ${libs})
    target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  endif()
endforeach()
